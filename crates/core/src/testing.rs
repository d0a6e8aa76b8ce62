//! Design generators shared by the tests and the benchmarks.

use crate::design::{Design, FeatureSpec};

/// `n` boxes side by side across the master fold, each 3 mm wide with 2 mm gaps, alternating
/// between two asymmetric shapes.
pub fn side_by_side(n: usize) -> Design {
    let width = 10.0 + 5.0 * n as f64;
    let mut d = Design::new(width, 210.0);
    for i in 0..n {
        let x = 6.0 + 5.0 * i as f64;
        let (top, bottom) = if i % 2 == 0 { (80.0, 125.0) } else { (90.0, 140.0) };
        d.features.push(FeatureSpec::Box { from: [x, top], to: [x + 3.0, bottom] });
    }
    d
}

/// `n` boxes nested inside each other, each spanning its parent's middle fold. Every box is
/// symmetric about its driving fold, so all middle folds lie on the master fold's line and the
/// nesting can go as deep as the card allows.
pub fn nested(n: usize) -> Design {
    let (w, h) = (20.0 + 4.0 * n as f64, 20.0 + 3.0 * n as f64);
    let mut d = Design::new(w, h);
    let (cx, cy) = (w / 2.0, h / 2.0);
    for k in 0..n {
        let half_w = w / 2.0 - 5.0 - 2.0 * k as f64;
        let half_h = h / 2.0 - 5.0 - 1.5 * k as f64;
        d.features.push(FeatureSpec::Box { from: [cx - half_w, cy - half_h], to: [cx + half_w, cy + half_h] });
    }
    d
}

/// `n` features of all four kinds side by side across the master fold, in 14 mm cells: boxes,
/// pentagon polygons, freeform strokes of 200 samples (wobbly ellipses) and V-folds.
pub fn mixed(n: usize) -> Design {
    let width = 10.0 + 14.0 * n as f64;
    let mut d = Design::new(width, 210.0);
    for i in 0..n {
        let x = 8.0 + 14.0 * i as f64;
        let f = match i % 4 {
            0 => FeatureSpec::Box { from: [x, 85.0], to: [x + 9.0, 130.0] },
            1 => FeatureSpec::Polygon {
                points: vec![[x, 130.0], [x + 9.0, 130.0], [x + 9.0, 95.0], [x + 4.5, 80.0], [x, 95.0]],
            },
            2 => FeatureSpec::Freeform {
                points: (0..200)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / 200.0;
                        let r = 1.0 + 0.05 * (5.0 * a).sin();
                        [x + 4.5 + 4.5 * r * a.cos(), 105.0 + 22.0 * r * a.sin()]
                    })
                    .collect(),
            },
            _ => FeatureSpec::Vfold { cut: vec![[x + 1.0, 80.0], [x + 8.0, 130.0]], point: [x + 12.0, 105.0] },
        };
        d.features.push(f);
    }
    d
}

// ---------------------------------------------------------------------------------------------
// Hand-drawn input
// ---------------------------------------------------------------------------------------------

/// A small, fixed random number generator (SplitMix64), so that the hand-drawn generators give
/// the same strokes for the same seed everywhere (tests, examples, benchmarks).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    /// Uniform in {0, …, n − 1}.
    pub fn below(&mut self, n: usize) -> usize {
        ((self.unit() * n as f64) as usize).min(n.saturating_sub(1))
    }
}

/// The kinds of closed freehand strokes [`hand_stroke`] draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HandShape {
    Ellipse,
    Blob,
    Heart,
    Cloud,
    Leaf,
    Star,
}

impl HandShape {
    pub const ALL: [HandShape; 6] =
        [HandShape::Ellipse, HandShape::Blob, HandShape::Heart, HandShape::Cloud, HandShape::Leaf, HandShape::Star];

    pub fn name(self) -> &'static str {
        match self {
            HandShape::Ellipse => "ellipse",
            HandShape::Blob => "blob",
            HandShape::Heart => "heart",
            HandShape::Cloud => "cloud",
            HandShape::Leaf => "leaf",
            HandShape::Star => "star",
        }
    }

    /// A point of the outline at parameter `t` in [0, 2π), in a unit-ish frame (y down), with
    /// the shape's own random parameters in `p`.
    fn at(self, t: f64, p: &[f64; 8]) -> (f64, f64) {
        use std::f64::consts::PI;
        match self {
            HandShape::Ellipse => (t.cos(), t.sin()),
            HandShape::Blob => {
                let r =
                    1.0 + p[0] * (2.0 * t + p[3]).cos() + p[1] * (3.0 * t + p[4]).cos() + p[2] * (4.0 * t + p[5]).cos();
                (r * t.cos(), r * t.sin())
            }
            HandShape::Heart => {
                let x = 16.0 * t.sin().powi(3);
                let y = 13.0 * t.cos() - 5.0 * (2.0 * t).cos() - 2.0 * (3.0 * t).cos() - (4.0 * t).cos();
                (x / 16.0, -y / 16.0)
            }
            HandShape::Cloud => {
                // Round bumps with dips between them (rounded, not sharp, as a hand draws them).
                let n = p[6].round();
                let bump = ((n * t / 2.0).sin().powi(2) + 0.02).sqrt();
                let r = 1.0 + p[0].abs().max(0.08) * bump;
                (r * t.cos(), r * t.sin())
            }
            HandShape::Leaf => {
                // A lens of two circular arcs with pointed ends at (0, ±1), half width w.
                let w = 0.35 + p[0].abs();
                let rad = (1.0 + w * w) / (2.0 * w);
                let d = rad - w;
                let phi0 = (1.0 / rad).asin();
                // t in [0, π): the right arc top to bottom; [π, 2π): the left arc back up.
                let (side, s) = if t < PI { (1.0, t / PI) } else { (-1.0, (t - PI) / PI) };
                let phi = phi0 - 2.0 * phi0 * s;
                let (x, y) = (-d + rad * phi.cos(), -rad * phi.sin());
                (side * x, side * y)
            }
            HandShape::Star => {
                let n = 5.0 + (p[6] > 0.5) as u8 as f64;
                let r = 1.0 + (0.25 + p[1].abs()) * (n * t + p[3]).cos();
                (r * t.cos(), r * t.sin())
            }
        }
    }
}

/// A closed freehand stroke as a hand draws it across the master fold of a `width × height`
/// card, from `rng`: a shape of kind `kind`, 10 to 80 mm at its largest, stretched and turned at
/// random, with the fold crossing it between 35% and 65% of its height; 30 to 300 samples at an
/// uneven pace; every sample off the true outline by at most `tremor` mm (a wobble of a few
/// samples' period and jitter); and the end either short of the start (a gap up to 2 mm) or
/// past it (an overshoot up to 4 mm along the start).
pub fn hand_stroke(rng: &mut Rng, kind: HandShape, width: f64, height: f64, tremor: f64) -> Vec<[f64; 2]> {
    use std::f64::consts::TAU;
    let mut p = [0.0; 8];
    for v in p.iter_mut() {
        *v = rng.range(-1.0, 1.0);
    }
    // Shape parameters in the ranges each kind reads.
    p[0] *= 0.12;
    p[1] *= 0.12;
    p[2] *= 0.08;
    p[3] *= TAU;
    p[4] *= TAU;
    p[5] *= TAU;
    p[6] = match kind {
        HandShape::Cloud => rng.range(5.0, 9.0),
        _ => rng.unit(),
    };
    if kind == HandShape::Leaf {
        p[0] = rng.range(0.0, 0.25);
    }
    if kind == HandShape::Star {
        p[1] = rng.range(0.0, 0.15);
    }
    // A dense outline to measure the shape's extent, then scale, stretch and turn.
    let aspect = rng.range(0.6, 1.6);
    let turn = match kind {
        HandShape::Heart | HandShape::Leaf => rng.range(-0.3, 0.3),
        _ => rng.range(-0.8, 0.8),
    };
    let (c, s) = (turn.cos(), turn.sin());
    let raw = |t: f64| {
        let (x, y) = kind.at(t.rem_euclid(TAU), &p);
        let (x, y) = (x * aspect, y);
        (c * x - s * y, s * x + c * y)
    };
    let dense: Vec<(f64, f64)> = (0..720).map(|k| raw(TAU * k as f64 / 720.0)).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in &dense {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let size = rng.range(10.0, 80.0);
    let k = size / (x1 - x0).max(y1 - y0);
    let (w, h) = ((x1 - x0) * k, (y1 - y0) * k);
    let fold = height / 2.0;
    let cross = rng.range(0.35, 0.65);
    let top = fold - cross * h;
    let margin = 3.0;
    let left = rng.range(margin, (width - margin - w).max(margin));
    let place = |(x, y): (f64, f64)| (left + (x - x0) * k, top + (y - y0) * k);
    // Samples: an uneven pace (faster and slower stretches), from a random start, once round
    // plus the gap or overshoot.
    let n = 30 + rng.below(271);
    let start = rng.range(0.0, TAU);
    let perimeter: f64 = dense
        .iter()
        .zip(dense.iter().cycle().skip(1))
        .map(|(a, b)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt() * k)
        .sum();
    let end_extra = if rng.unit() < 0.5 { -rng.range(0.0, 2.0) } else { rng.range(0.0, 4.0) };
    let sweep = TAU * (1.0 + end_extra / perimeter.max(1.0));
    let pace = (rng.range(0.0, 0.3), rng.range(1.0, 3.0), rng.range(0.0, TAU));
    let period = rng.range(4.0, 12.0);
    let phase = (rng.range(0.0, TAU), rng.range(0.0, TAU));
    (0..n)
        .map(|i| {
            let u = i as f64 / (n - 1) as f64;
            let u = u + pace.0 * (TAU * pace.1 * u + pace.2).sin() / (TAU * pace.1) * (u * (1.0 - u) * 4.0);
            let (x, y) = place(raw(start + sweep * u));
            // Tremor: a wobble of `period` samples and jitter, within a disc of radius `tremor`.
            let a = TAU * i as f64 / period;
            let mut dx = 0.6 * (a + phase.0).sin() + 0.4 * rng.range(-1.0, 1.0);
            let mut dy = 0.6 * (a + phase.1).cos() + 0.4 * rng.range(-1.0, 1.0);
            let len = (dx * dx + dy * dy).sqrt();
            if len > 1.0 {
                (dx, dy) = (dx / len, dy / len);
            }
            [x + tremor * dx, y + tremor * dy]
        })
        .collect()
}

/// The kinds of tapped polygons [`hand_polygon`] makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HandPolygon {
    /// A house: a body and a pointed roof (apex from 30° to 120°).
    House,
    /// A bottle: a body, a narrow neck (1 to 4 mm) and a wider cap.
    Neck,
    /// A kite or diamond pointed at top and bottom.
    Kite,
}

impl HandPolygon {
    pub const ALL: [HandPolygon; 3] = [HandPolygon::House, HandPolygon::Neck, HandPolygon::Kite];

    pub fn name(self) -> &'static str {
        match self {
            HandPolygon::House => "house",
            HandPolygon::Neck => "neck",
            HandPolygon::Kite => "kite",
        }
    }
}

/// A polygon tapped across the master fold of a `width × height` card: each tap off its
/// intended corner by at most `jitter` mm, 10 to 80 mm at its largest.
pub fn hand_polygon(rng: &mut Rng, kind: HandPolygon, width: f64, height: f64, jitter: f64) -> Vec<[f64; 2]> {
    let fold = height / 2.0;
    let size = rng.range(10.0, 80.0);
    let pts: Vec<(f64, f64)> = match kind {
        HandPolygon::House => {
            let w = size * rng.range(0.4, 1.0);
            let apex = rng.range(30f64, 120.0).to_radians();
            let roof = (w / 2.0) / (apex / 2.0).tan();
            let body = (size - roof).max(0.4 * size);
            vec![(0.0, roof + body), (w, roof + body), (w, roof), (w / 2.0, 0.0), (0.0, roof)]
        }
        HandPolygon::Neck => {
            let w = size * rng.range(0.5, 1.0);
            let neck = rng.range(1.0, 4.0).min(0.3 * w);
            let cap = (neck + rng.range(0.3, 0.8) * (w - neck)).max(neck);
            let (hb, hn, hc) = (0.6 * size, 0.2 * size, 0.2 * size);
            let (cx, n2, c2) = (w / 2.0, neck / 2.0, cap / 2.0);
            vec![
                (0.0, size),
                (w, size),
                (w, size - hb),
                (cx + n2, size - hb - 0.3 * hn),
                (cx + n2, hc),
                (cx + c2, hc),
                (cx + c2, 0.0),
                (cx - c2, 0.0),
                (cx - c2, hc),
                (cx - n2, hc),
                (cx - n2, size - hb - 0.3 * hn),
                (0.0, size - hb),
            ]
        }
        HandPolygon::Kite => {
            let w = size * rng.range(0.4, 1.0);
            let mid = rng.range(0.3, 0.7) * size;
            vec![(w / 2.0, 0.0), (w, mid), (w / 2.0, size), (0.0, mid)]
        }
    };
    let (mut x1, mut y1) = (f64::MIN, f64::MIN);
    for &(x, y) in &pts {
        (x1, y1) = (x1.max(x), y1.max(y));
    }
    // Where the fold crosses the body: between 35% and 65% of its height from the top, and
    // below the neck.
    let cross = match kind {
        HandPolygon::Neck => rng.range(0.55, 0.75),
        _ => rng.range(0.35, 0.65),
    };
    let top = fold - cross * y1;
    let left = rng.range(3.0, (width - 3.0 - x1).max(3.0));
    pts.into_iter()
        .map(|(x, y)| {
            let (a, r) = (rng.range(0.0, std::f64::consts::TAU), jitter * rng.unit().sqrt());
            [left + x + r * a.cos(), top + y + r * a.sin()]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    #[test]
    fn generated_designs_fold() {
        for d in [side_by_side(20), nested(20), mixed(20)] {
            let m = Model::solve(&d).unwrap_or_else(|e| panic!("generated design refused: {e}"));
            assert_eq!(m.features().len(), 20, "every feature accepted");
            assert!(m.features().iter().all(|f| !f.hole), "all pop-ups");
        }
    }
}
