//! Fabrication checks that warn rather than refuse.

use crate::kinematics;
use crate::model::{kind_name, Model};

/// Warnings for a solved design: features that stick out of the closed card (safe area).
pub fn warnings(m: &Model) -> Vec<String> {
    let mut out = vec![];
    for (feature, over) in safe_area(m) {
        let f = &m.features()[feature];
        out.push(format!(
            "feature {feature} ({}) sticks out {over:.1} mm past the closed card: outside the safe area, \
             the card will not fit its envelope",
            kind_name(f)
        ));
    }
    out
}

/// Features whose paper leaves the closed card's outline, with how far (mm), in feature order.
pub fn safe_area(m: &Model) -> Vec<(usize, f64)> {
    let pose = kinematics::pose(m, 0.0);
    let (w, half) = (m.sketch.card.width, m.sketch.card.height / 2.0);
    let mut worst = vec![0.0f64; m.features().len()];
    for p in m.paper() {
        let Some(f) = m.planes[p].feature else { continue };
        for h in m.graph.ring(m.graph.faces[p].outer) {
            let q = pose.world(p, m.graph.vertices[m.graph.halves[h].origin]);
            let over = (q.z - half).max(-q.z).max(q.x - w).max(-q.x);
            worst[f] = worst[f].max(over);
        }
    }
    worst.into_iter().enumerate().filter(|&(_, o)| o > 1e-6).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, FeatureSpec};

    #[test]
    fn a_tall_box_sticks_out_and_a_small_one_does_not() {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [10., 60.], to: [40., 150.] }); // a 45 + b 45 = 90 < 105
        d.features.push(FeatureSpec::Box { from: [60., 20.], to: [90., 190.] }); // a 85 + b 85 = 170 > 105
        let m = Model::solve(&d).unwrap();
        let s = safe_area(&m);
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].0, 1, "the tall box");
        assert!((s[0].1 - 65.0).abs() < 1e-6, "sticks out 170 - 105 = 65 mm: {}", s[0].1);
        assert!(warnings(&m)[0].contains("safe area"));
    }
}
