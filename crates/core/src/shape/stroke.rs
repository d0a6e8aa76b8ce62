//! Stroke samples and splines: thinning, closing, tremor, smoothing and pinch widening of
//! hand-drawn samples, and the closed Catmull-Rom spline through them. Sheet coordinates in mm,
//! y down (see [`super`]).

use super::*;

/// Thins raw stroke samples: drops non-finite points, drops every sample closer than
/// `min_spacing` to the previously kept one, and drops a last sample that comes back closer than
/// `min_spacing` to the first (the stroke is closed anyway). A `min_spacing` below [`EPS`] (or not
/// finite) counts as [`EPS`], so exact repeats always go.
pub fn thin_samples(samples: &[Point], min_spacing: f64) -> Vec<Point> {
    let spacing = if min_spacing.is_finite() { min_spacing.max(EPS) } else { EPS };
    let mut kept: Vec<Point> = Vec::with_capacity(samples.len());
    for &p in samples {
        if !(p.x.is_finite() && p.y.is_finite()) {
            continue;
        }
        match kept.last() {
            Some(&q) if (p - q).hypot() < spacing => {}
            _ => kept.push(p),
        }
    }
    if kept.len() >= 2
        && let (Some(&first), Some(&last)) = (kept.first(), kept.last())
        && (last - first).hypot() < spacing
    {
        kept.pop();
    }
    kept
}

/// Where a closed stroke closes: a hand ends a closed stroke a little short of its start (a gap)
/// or a little past it (an overshoot, running back along its start). Among the samples of the
/// stroke's first and last stretches (a fifth of its length each, at most `window` mm), the
/// closest pair of a first-stretch sample and a last-stretch sample no more than `reach` mm
/// apart is where it closes: the samples before the first one and after the last one are
/// dropped (an overshoot's doubled stretch goes; a gap is left for the spline to close), and the
/// first sample kept is the first one past the last (so that the closing step never runs back).
/// A stroke
/// whose ends never come within `reach` comes back as it is, as does one of fewer than 8 samples.
pub fn close_stroke(points: &[Point], window: f64, reach: f64) -> Vec<Point> {
    let n = points.len();
    if n < 8 || !(window > 0.0 && reach > 0.0) {
        return points.to_vec();
    }
    let mut along = vec![0.0; n];
    for i in 1..n {
        along[i] = along[i - 1] + (points[i] - points[i - 1]).hypot();
    }
    let total = along[n - 1];
    let stretch = (0.2 * total).min(window);
    let head = along.partition_point(|s| *s <= stretch).clamp(1, n / 3);
    let tail = along.partition_point(|s| *s < total - stretch).clamp(n - n / 3, n - 1);
    let mut best: Option<(f64, usize, usize)> = None;
    for i in 0..head {
        for j in tail..n {
            let d = (points[i] - points[j]).hypot();
            if d <= reach && best.is_none_or(|b| d < b.0) {
                best = Some((d, i, j));
            }
        }
    }
    let Some((_, mut i, j)) = best else { return points.to_vec() };
    // The closing step runs from the last sample kept to the first: start where the stroke is
    // past the last sample, so that it does not step back (a hook the spline would tie into a
    // loop).
    while i + 3 < j && (points[i] - points[j]).dot(points[i + 1] - points[i]) <= 0.0 {
        i += 1;
    }
    if j > i + 2 { points[i..=j].to_vec() } else { points.to_vec() }
}

/// The tremor of a closed stroke's samples (mm): a robust estimate of the standard deviation of
/// the samples across the stroke about a smooth curve. Each sample is predicted from its two
/// neighbours on either side (the cubic through them, in chord length), which follows the
/// stroke's own curvature, and the part of the miss across the stroke is taken; the median of
/// those, divided by 0.94 (the median of |N(0, 1.394²)|: the prediction's own noise included),
/// estimates the deviation of white noise. Slow wobbles (several samples long) count as shape,
/// not tremor. Zero for fewer than 8 samples.
pub fn stroke_tremor(points: &[Point]) -> f64 {
    let n = points.len();
    if n < 8 {
        return 0.0;
    }
    let mut misses: Vec<f64> = (0..n)
        .filter_map(|i| {
            let p = |k: isize| points[(i as isize + k).rem_euclid(n as isize) as usize];
            let (a, b, c, d, e) = (p(-2), p(-1), p(0), p(1), p(2));
            // Chord-length positions of the neighbours relative to the sample.
            let (sb, sa) = (-(c - b).hypot(), -(c - b).hypot() - (b - a).hypot());
            let (sd, se) = ((d - c).hypot(), (d - c).hypot() + (e - d).hypot());
            let knots = [sa, sb, sd, se];
            let pts = [a, b, d, e];
            let mut pred = kurbo::Vec2::ZERO;
            for k in 0..4 {
                let mut w = 1.0;
                for m in 0..4 {
                    if m != k {
                        w *= (0.0 - knots[m]) / (knots[k] - knots[m]);
                    }
                }
                pred += pts[k].to_vec2() * w;
            }
            let tangent = d - b;
            let len = tangent.hypot();
            let miss = c.to_vec2() - pred;
            (len > geom::LEN_ZERO && pred.x.is_finite() && pred.y.is_finite())
                .then(|| (miss.cross(tangent) / len).abs())
        })
        .collect();
    if misses.is_empty() {
        return 0.0;
    }
    let mid = misses.len() / 2;
    let (_, median, _) = misses.select_nth_unstable_by(mid, f64::total_cmp);
    *median / 0.94
}

/// Smooths a closed stroke's samples across the stroke: Taubin's λ|μ smoothing (λ = 0.5,
/// μ = −0.53, `rounds` pairs of steps, which takes out wobbles a few samples long without
/// shrinking the shape), each step moving a sample only along the stroke's normal there, and no
/// sample ever further than `limit` mm from where it was drawn.
pub fn smooth_stroke(points: &[Point], rounds: usize, limit: f64) -> Vec<Point> {
    let n = points.len();
    if n < 5 || !(limit > 0.0) {
        return points.to_vec();
    }
    let mut cur = points.to_vec();
    let mut next = cur.clone();
    for step in 0..2 * rounds {
        let factor = if step % 2 == 0 { 0.5 } else { -0.53 };
        for i in 0..n {
            let (b, c, d) = (cur[(i + n - 1) % n], cur[i], cur[(i + 1) % n]);
            let tangent = d - b;
            let len = tangent.hypot();
            if len < geom::LEN_ZERO {
                next[i] = c;
                continue;
            }
            let normal = kurbo::Vec2::new(-tangent.y, tangent.x) / len;
            let lap = (b.midpoint(d) - c).dot(normal);
            let moved = c + normal * (factor * lap);
            let off = moved - points[i];
            let off_len = off.hypot();
            next[i] = if off_len > limit { points[i] + off * (limit / off_len) } else { moved };
        }
        std::mem::swap(&mut cur, &mut next);
    }
    cur
}

/// The most samples [`widen_pinches`] looks at (a thinned stroke drawn round a whole card has a
/// few thousand).
pub const MAX_PINCH_SAMPLES: usize = 8192;

/// Widens where a closed stroke comes within `clearance` of itself (a narrow neck, a cusp, two
/// wobbles that nearly touch): every pair of samples closer than `clearance` whose way round the
/// stroke between them is more than `ratio` times their distance (so not neighbours, nor the two
/// sides of a point or notch wider than a wedge of `2·atan(1/ratio)`) is pushed apart, each by
/// half of what they lack of `min(clearance, way / ratio)`, the pushes spread over the
/// neighbouring samples (weights ½, 1, ½) so that the outline stays smooth; up to 8 rounds, until
/// no pair is too close. Returns the samples and whether any moved. The pairs are found by a
/// sweep over x, so the work grows with the number of samples close together; a stroke of more
/// than [`MAX_PINCH_SAMPLES`] samples (a scribble, once thinned) is left as it is.
pub fn widen_pinches(points: &[Point], clearance: f64, ratio: f64) -> (Vec<Point>, bool) {
    let n = points.len();
    let mut pts = points.to_vec();
    if !((6..=MAX_PINCH_SAMPLES).contains(&n) && clearance > 0.0 && ratio > 0.0) {
        return (pts, false);
    }
    let mut moved = false;
    for _ in 0..8 {
        let mut along = vec![0.0; n];
        for i in 1..n {
            along[i] = along[i - 1] + (pts[i] - pts[i - 1]).hypot();
        }
        let total = along[n - 1] + (pts[0] - pts[n - 1]).hypot();
        // The largest push each sample needs. Pairs closer than the clearance, found by a sweep
        // over x (samples in order of x; each against the next ones less than the clearance
        // further right).
        let mut push = vec![kurbo::Vec2::ZERO; n];
        let mut any = false;
        let mut by_x: Vec<usize> = (0..n).collect();
        by_x.sort_by(|a, b| pts[*a].x.total_cmp(&pts[*b].x));
        for (k, &a) in by_x.iter().enumerate() {
            for &b in &by_x[k + 1..] {
                if pts[b].x - pts[a].x >= clearance {
                    break;
                }
                let (i, j) = (a.min(b), a.max(b));
                let gap = pts[i] - pts[j];
                if gap.hypot2() >= clearance * clearance {
                    continue;
                }
                let d = gap.hypot();
                let way = (along[j] - along[i]).min(total - (along[j] - along[i]));
                if way <= ratio * d {
                    continue;
                }
                let want = clearance.min(way / ratio);
                let dir = if d > geom::LEN_ZERO {
                    gap / d
                } else {
                    let t = pts[(i + 1) % n] - pts[(i + n - 1) % n];
                    let l = t.hypot().max(geom::UNIT_ZERO);
                    kurbo::Vec2::new(-t.y, t.x) / l
                };
                let half = 0.5 * (want - d) * 1.05;
                any = true;
                if half > push[i].hypot() {
                    push[i] = dir * half;
                }
                if half > push[j].hypot() {
                    push[j] = -dir * half;
                }
            }
        }
        if !any {
            break;
        }
        moved = true;
        let spread: Vec<kurbo::Vec2> = (0..n)
            .map(|i| {
                let (a, b, c) = (push[(i + n - 1) % n], push[i], push[(i + 1) % n]);
                let s = (a + c) * 0.5;
                if s.hypot() > b.hypot() { s } else { b }
            })
            .collect();
        for i in 0..n {
            pts[i] += spread[i];
        }
    }
    (pts, moved)
}

/// Closed Catmull-Rom spline through `points` as cubic Béziers, one per span `P_i → P_{i+1}`
/// (the last span returns to the first point). `alpha` is the knot exponent: 0 uniform, 0.5
/// centripetal (no cusps or self-intersections within a span), 1 chordal; it must lie in
/// `[0, 1]`. Consecutive repeated points (closer than [`EPS`]) are merged. The joins are G1: the
/// tangent directions on both sides of every point agree.
///
/// Returns `None` for fewer than three distinct points, a non-finite point or a bad `alpha`.
pub fn catmull_rom_closed(points: &[Point], alpha: f64) -> Option<BezPath> {
    if !alpha.is_finite() || !(0.0..=1.0).contains(&alpha) {
        return None;
    }
    let mut pts: Vec<Point> = Vec::with_capacity(points.len());
    for &p in points {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        if pts.last().is_none_or(|q| (p - *q).hypot() >= EPS) {
            pts.push(p);
        }
    }
    while pts.len() >= 2 && pts.first().zip(pts.last()).is_some_and(|(a, b)| (*a - *b).hypot() < EPS) {
        pts.pop();
    }
    // At least three pairwise distinct points.
    let first = *pts.first()?;
    let second = *pts.iter().find(|p| (**p - first).hypot() >= EPS)?;
    pts.iter().find(|p| (**p - first).hypot() >= EPS && (**p - second).hypot() >= EPS)?;
    let n = pts.len();
    // The knot interval of each chord `pts[i] → pts[i + 1]`, |chord|^alpha, once per chord (each
    // enters three spans); for the centripetal spline the exact square root (`powf(0.5)` is
    // within about half an ulp of it).
    let knots: Vec<f64> = (0..n)
        .map(|i| {
            let d = (pts[(i + 1) % n] - pts[i]).hypot().max(EPS);
            if alpha == 0.5 { d.sqrt() } else { d.powf(alpha) }
        })
        .collect();
    let mut path = BezPath::with_capacity(n + 2);
    path.move_to(first);
    for i in 0..n {
        let p0 = pts[(i + n - 1) % n];
        let p1 = pts[i];
        let p2 = pts[(i + 1) % n];
        let p3 = pts[(i + 2) % n];
        let (b1, b2) = catmull_rom_controls([p0, p1, p2, p3], [knots[(i + n - 1) % n], knots[i], knots[(i + 1) % n]]);
        path.curve_to(b1, b2, p2);
    }
    path.close_path();
    Some(path)
}

/// Inner control points of the Catmull-Rom span `p1 → p2` (Yuksel, Schaefer and Keyser's
/// Bézier form of the parametrised Catmull-Rom spline), given the knot intervals of the chords
/// `p0 → p1`, `p1 → p2` and `p2 → p3`.
fn catmull_rom_controls([p0, p1, p2, p3]: [Point; 4], [a1, a2, a3]: [f64; 3]) -> (Point, Point) {
    let (s1, s2, s3) = (a1 * a1, a2 * a2, a3 * a3);
    let (v0, v1, v2, v3) = (p0.to_vec2(), p1.to_vec2(), p2.to_vec2(), p3.to_vec2());
    let b1 = (v2 * s1 - v0 * s2 + v1 * (2.0 * s1 + 3.0 * a1 * a2 + s2)) / (3.0 * a1 * (a1 + a2));
    let b2 = (v1 * s3 - v3 * s2 + v2 * (2.0 * s3 + 3.0 * a3 * a2 + s2)) / (3.0 * a3 * (a3 + a2));
    (b1.to_point(), b2.to_point())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::test_shapes::*;

    // --- thin_samples ---

    #[test]
    fn thinning_drops_close_samples_the_closing_repeat_and_nan() {
        let s = [
            Point::new(0., 0.),
            Point::new(0.5, 0.),
            Point::new(2., 0.),
            Point::new(f64::NAN, 1.),
            Point::new(2., 1.),
            Point::new(2., 3.),
            Point::new(0.3, 0.2),
        ];
        let t = thin_samples(&s, 1.0);
        assert_eq!(t, vec![Point::new(0., 0.), Point::new(2., 0.), Point::new(2., 1.), Point::new(2., 3.)], "thinned");
        let t = thin_samples(&[Point::new(1., 1.), Point::new(1., 1.), Point::new(1., 1.)], 0.0);
        assert_eq!(t, vec![Point::new(1., 1.)], "exact repeats go even with zero spacing");
        assert!(thin_samples(&[], 1.0).is_empty(), "no samples");
    }

    // --- catmull_rom_closed ---

    #[test]
    fn catmull_rom_passes_through_every_point_with_smooth_joins() {
        let pts = [
            Point::new(10., 10.),
            Point::new(40., 12.),
            Point::new(55., 35.),
            Point::new(30., 60.),
            Point::new(12., 40.),
        ];
        for alpha in [0.0, 0.5, 1.0] {
            let p = catmull_rom_closed(&pts, alpha).expect("five points");
            let segs = segments(&p);
            assert_eq!(segs.len(), 5, "one cubic per span (alpha {alpha})");
            for (i, s) in segs.iter().enumerate() {
                assert!(matches!(s, PathSeg::Cubic(_)), "span {i} is a cubic");
                assert!((s.start() - pts[i]).hypot() < 1e-12, "span {i} starts at P{i}");
                assert!((s.end() - pts[(i + 1) % 5]).hypot() < 1e-12, "span {i} ends at P{}", (i + 1) % 5);
                let next = &segs[(i + 1) % 5];
                let t_out = geom::deriv_at(s, 1.0);
                let t_in = geom::deriv_at(next, 0.0);
                let cos = t_out.dot(t_in) / (t_out.hypot() * t_in.hypot());
                assert!(cos > 1.0 - 1e-12, "join {} is G1 (alpha {alpha}): cos {cos}", (i + 1) % 5);
            }
        }
    }

    #[test]
    fn uniform_catmull_rom_has_the_textbook_controls() {
        // alpha = 0: b1 = P1 + (P2 - P0) / 6, b2 = P2 - (P3 - P1) / 6.
        let pts = [Point::new(0., 0.), Point::new(12., 0.), Point::new(12., 6.), Point::new(0., 6.)];
        let p = catmull_rom_closed(&pts, 0.0).expect("four points");
        let Some(PathSeg::Cubic(c)) = p.segments().next() else { panic!("first span is a cubic") };
        assert!((c.p1 - Point::new(2., -1.)).hypot() < 1e-12, "b1 = (0,0) + ((12,0) - (0,6))/6: {:?}", c.p1);
        assert!((c.p2 - Point::new(10., -1.)).hypot() < 1e-12, "b2 = (12,0) - ((12,6) - (0,0))/6: {:?}", c.p2);
    }

    #[test]
    fn catmull_rom_refuses_too_few_points() {
        let a = Point::new(0., 0.);
        let b = Point::new(5., 0.);
        assert!(catmull_rom_closed(&[a, b], 0.5).is_none(), "two points");
        assert!(catmull_rom_closed(&[a, b, a, b, b], 0.5).is_none(), "two distinct points repeated");
        assert!(catmull_rom_closed(&[a, b, Point::new(1., 1.)], f64::NAN).is_none(), "bad alpha");
        assert!(catmull_rom_closed(&[a, b, Point::new(1., 1.), a], 0.5).is_some(), "three distinct points");
    }
    // --- hand-drawn strokes: closing, tremor, pinches; hinges that hold ---

    fn ring(cx: f64, cy: f64, rx: f64, ry: f64, n: usize, turns: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * turns * k as f64 / n as f64;
                Point::new(cx + rx * a.cos(), cy + ry * a.sin())
            })
            .collect()
    }

    #[test]
    fn an_overshooting_stroke_is_closed_where_it_passes_its_start() {
        // 1.1 turns: the last tenth runs back along the start, 0.2 mm outside it.
        let mut pts = ring(50.0, 50.0, 10.0, 10.0, 110, 1.1);
        for p in pts.iter_mut().skip(100) {
            *p = Point::new(50.0 + (p.x - 50.0) * 1.02, 50.0 + (p.y - 50.0) * 1.02);
        }
        let closed = close_stroke(&pts, 15.0, 3.0);
        assert!(
            closed.len() < pts.len() && closed.len() >= 95,
            "about one turn is kept: {} of {}",
            closed.len(),
            pts.len()
        );
        let (first, last) = (closed[0], closed[closed.len() - 1]);
        assert!((first - last).hypot() < 1.0, "it closes where its ends meet: {first:?} {last:?}");
        // The first sample kept lies past the last one along the stroke: no step back.
        let ahead = (first - last).dot(closed[1] - first);
        assert!(ahead > 0.0, "the closing step runs forward ({ahead})");
        // A stroke with a 2 mm gap is left as it is.
        let gap = ring(50.0, 50.0, 10.0, 10.0, 100, 0.97);
        assert_eq!(close_stroke(&gap, 15.0, 3.0).len(), gap.len(), "a gap is left for the spline to close");
        // Too few samples or bad limits: unchanged, no panic.
        assert_eq!(close_stroke(&gap[..5], 15.0, 3.0).len(), 5, "short strokes are left alone");
        assert_eq!(close_stroke(&gap, f64::NAN, 3.0).len(), gap.len(), "a NaN window leaves it alone");
    }

    #[test]
    fn the_tremor_estimate_follows_the_jitter_and_not_the_curvature() {
        let clean = ring(60.0, 60.0, 20.0, 12.0, 120, 1.0);
        let t0 = stroke_tremor(&clean);
        assert!(t0 < 0.005, "a clean ellipse has no tremor: {t0}");
        // Sparse samples of a tight curve are still no tremor (the prediction follows curvature).
        let sparse = ring(60.0, 60.0, 8.0, 8.0, 30, 1.0);
        assert!(stroke_tremor(&sparse) < 0.02, "sparse samples of a circle: {}", stroke_tremor(&sparse));
        let mut rng = crate::testing::Rng::new(7);
        for sigma in [0.05, 0.15, 0.3] {
            let noisy: Vec<Point> = clean
                .iter()
                .map(|p| {
                    // Roughly normal: the sum of four uniforms, scaled to deviation sigma.
                    let mut g = || (0..4).map(|_| rng.range(-1.0, 1.0)).sum::<f64>() * (0.75f64).sqrt() * sigma;
                    Point::new(p.x + g(), p.y + g())
                })
                .collect();
            let t = stroke_tremor(&noisy);
            assert!(t > 0.6 * sigma && t < 1.5 * sigma, "jitter of deviation {sigma}: estimated {t}");
        }
        assert_eq!(stroke_tremor(&clean[..5]), 0.0, "too few samples: none");
    }

    #[test]
    fn smoothing_takes_the_jitter_out_and_moves_no_sample_past_its_limit() {
        let clean = ring(60.0, 60.0, 20.0, 12.0, 150, 1.0);
        let mut rng = crate::testing::Rng::new(3);
        let noisy: Vec<Point> =
            clean.iter().map(|p| Point::new(p.x + rng.range(-0.3, 0.3), p.y + rng.range(-0.3, 0.3))).collect();
        let smooth = smooth_stroke(&noisy, 3, 0.25);
        let moved = smooth.iter().zip(&noisy).map(|(a, b)| (*a - *b).hypot()).fold(0.0, f64::max);
        assert!(moved <= 0.25 + 1e-12, "no sample moves more than the limit: {moved}");
        let (before, after) = (stroke_tremor(&noisy), stroke_tremor(&smooth));
        assert!(after < 0.5 * before, "the tremor is at least halved: {before} -> {after}");
        // The shape does not shrink: the area stays within 1%.
        let area = |pts: &[Point]| geom::ring_area(pts).abs();
        let (a0, a1) = (area(&clean), area(&smooth));
        assert!((a1 - a0).abs() < 0.01 * a0, "area {a0} -> {a1}");
    }

    #[test]
    fn a_narrow_neck_is_widened_and_a_round_stroke_is_left_alone() {
        // An hourglass of samples whose waist is 0.4 mm wide.
        let mut pts = vec![];
        for k in 0..=40 {
            let y = 40.0 + k as f64;
            let half = 0.2 + 0.02 * (y - 60.0).powi(2);
            pts.push(Point::new(50.0 + half, y));
        }
        for k in (0..=40).rev() {
            let y = 40.0 + k as f64;
            let half = 0.2 + 0.02 * (y - 60.0).powi(2);
            pts.push(Point::new(50.0 - half, y));
        }
        let (wide, moved) = widen_pinches(&pts, 1.2, 2.41);
        assert!(moved, "the neck is widened");
        let waist = wide
            .iter()
            .take(41)
            .map(|p| wide.iter().skip(41).map(|q| (*p - *q).hypot()).fold(f64::INFINITY, f64::min))
            .fold(f64::INFINITY, f64::min);
        assert!(waist >= 1.0, "the two sides end up at least the clearance apart: {waist}");
        let far = wide.iter().zip(&pts).map(|(a, b)| (*a - *b).hypot()).fold(0.0, f64::max);
        assert!(far < 0.8, "no sample moves much more than the neck lacked: {far}");
        let round = ring(60.0, 60.0, 10.0, 10.0, 100, 1.0);
        let (same, moved) = widen_pinches(&round, 1.2, 2.41);
        assert!(!moved && same == round, "a round stroke has nothing to widen");
    }
}
