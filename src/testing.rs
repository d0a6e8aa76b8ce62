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
