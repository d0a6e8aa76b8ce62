//! Nested V-folds through the whole solver: a V-fold drawn across another V-fold's diagonal
//! (two and three levels) is accepted, every fold closes at every opening, the middle folds sit
//! where the notes' closed form puts them in their driving fold's frame, and the invariant check
//! passes. Angles in degrees (180 flat, 90 standard, 0 closed), lengths in mm.

use foldlings_core::check;
use foldlings_core::design::Design;
use foldlings_core::kinematics::{self, Pose};
use foldlings_core::model::{CHECK_ANGLES, EdgeKind, Model};
use foldlings_core::sketch::{FoldRole, Kind};
use foldlings_core::vfold::{self, Diagonal};

const ANGLES: [f64; 7] = [0.0, 1.0, 30.0, 90.0, 150.0, 179.0, 180.0];

fn design(features: &str) -> Design {
    Design::from_json(&format!(
        r#"{{"foldlings":1,"name":"nested","card":{{"width":148,"height":210}},"features":[{features}]}}"#
    ))
    .expect("test design parses")
}

const LEVEL1: &str = r#"{"kind":"vfold","cut":[[100,30],[100,190]],"point":[20,105]}"#;
const LEVEL2: &str = r#"{"kind":"vfold","cut":[[54.3,45.4],[76.2,68.75]],"point":[40,86.25]}"#;
const LEVEL3: &str = r#"{"kind":"vfold","cut":[[42.46,55.0],[55.66,59.6]],"point":[44.3,74.0]}"#;

/// Closed or flat, the closed form's two roots meet (r = 0) and its square root turns rounding
/// of 1e-15 in r² into about 1e-7; elsewhere it agrees to 1e-9.
fn tol(theta: f64) -> f64 {
    if theta == 0.0 || theta == 180.0 { 1e-6 } else { 1e-9 }
}

fn solved(name: &str, d: &Design) -> Model {
    let m = Model::solve(d).unwrap_or_else(|e| panic!("{name}: should fold, refused: {e}"));
    for theta in CHECK_ANGLES.iter().chain(ANGLES.iter()) {
        let v = check::invariants(&m, *theta);
        assert!(v.is_empty(), "{name} at {theta}°: invariants broken: {v:?}");
    }
    m
}

/// The two paper planes beside the (visible) pieces of fold line `fold`: (the one of feature
/// `fi`, the other one).
fn beside(m: &Model, fold: usize, fi: usize) -> (usize, usize) {
    for (e, edge) in m.graph.edges.iter().enumerate() {
        if edge.tag.kind == EdgeKind::Fold(fold)
            && let (Some(a), Some(b)) = m.sides(e)
        {
            return if m.planes[a].feature == Some(fi) { (a, b) } else { (b, a) };
        }
    }
    panic!("fold {fold} has no visible piece with paper on both sides");
}

/// The world direction of feature `fi`'s middle fold, and the closed form's, at a pose.
fn middle_fold_vs_closed_form(m: &Model, pose: &Pose, fi: usize) -> (glam::DVec3, glam::DVec3) {
    let f = &m.features()[fi];
    let g = f.vfold.as_ref().expect("a V-fold");
    let fold_of = |d: Diagonal| {
        *f.folds.iter().find(|&&k| m.sketch.folds[k].role == FoldRole::Diagonal(d)).expect("the diagonal")
    };
    let (am, side_a) = beside(m, fold_of(Diagonal::A), fi);
    let (_, side_b) = beside(m, fold_of(Diagonal::B), fi);
    let dir = pose.world(am, g.m.p1) - pose.world(am, g.p);
    let closed = vfold::middle_fold_direction(g, &pose.planes[side_a], &pose.planes[side_b])
        .unwrap_or_else(|e| panic!("feature {fi} at {}°: {e}", pose.theta));
    (dir / dir.length(), closed)
}

#[test]
fn two_and_three_level_v_folds_fold_exactly_at_every_opening() {
    for (name, features, levels) in
        [("two levels", format!("{LEVEL1},{LEVEL2}"), 2), ("three levels", format!("{LEVEL1},{LEVEL2},{LEVEL3}"), 3)]
    {
        let m = solved(name, &design(&features));
        let depths: Vec<usize> = m.features().iter().map(|f| f.depth).collect();
        assert_eq!(depths, (1..=levels).collect::<Vec<_>>(), "{name}: each V-fold stands on the one before");
        for (i, f) in m.features().iter().enumerate() {
            assert_eq!(f.kind, Kind::VFold, "{name}: feature {i} is a V-fold");
            let drive = &m.sketch.folds[f.folds[0]].drive;
            assert_eq!(drive.len(), i, "{name}: feature {i} is driven through {i} diagonals");
        }
        for theta in ANGLES {
            let pose = kinematics::pose(&m, theta);
            let (e, gap) = kinematics::worst_fold_gap(&m, &pose).expect("the card has folds");
            assert!(gap < 1e-9, "{name} at {theta}°: fold piece {e} is {gap} mm apart in its two planes");
            for fi in 0..levels {
                let (fk, closed) = middle_fold_vs_closed_form(&m, &pose, fi);
                assert!(
                    (fk - closed).length() < tol(theta),
                    "{name} at {theta}°: feature {fi}'s middle fold {fk} vs closed form {closed}"
                );
            }
        }
        // The deepest V-fold really moves in 3D, and turns by its own angles.
        let pose = kinematics::pose(&m, 90.0);
        let deepest = &m.features()[levels - 1];
        let a = &m.sketch.folds[deepest.folds[0]];
        let parent_a = &m.sketch.folds[m.features()[levels - 2].folds[0]];
        let (ta, tp) = (kinematics::fold_turn(a, 90.0), kinematics::fold_turn(parent_a, 90.0));
        let g = deepest.vfold.as_ref().unwrap();
        let want = vfold::fold_turns_from(g, tp).0;
        assert!(
            (ta - want).abs() < 1e-12,
            "{name}: the deepest A turns by the formula of its driving fold's {tp}°: {ta} vs {want}"
        );
        assert!((ta - vfold::fold_turns(g, 90.0).0).abs() > 1.0, "{name}: and not by the master card's");
        let (am, _) = beside(&m, deepest.folds[0], levels - 1);
        let moved = (pose.world(am, g.q) - pose.lift(g.q)).length();
        assert!(moved > 1.0, "{name}: the deepest V-fold has left the sheet ({moved} mm)");
    }
}

#[test]
fn a_v_fold_on_the_other_diagonal_and_on_a_v_fold_on_a_box_fold_too() {
    // On the B diagonal (from (20, 105) to (100, 190)): the cut crosses it from the base into MB.
    let on_b = design(&format!(r#"{LEVEL1},{{"kind":"vfold","cut":[[55,160],[72,140]],"point":[40,126.25]}}"#));
    let m = solved("on B", &on_b);
    assert_eq!(m.features()[1].depth, 2, "on the first V-fold");
    // A box, a V-fold on its top fold, and a V-fold on that one's diagonal.
    let on_box = design(
        r#"{"kind":"box","from":[14,60],"to":[134,140]},
           {"kind":"vfold","cut":[[90,40],[90,85]],"point":[30,60]},
           {"kind":"vfold","cut":[[58,35],[72,56]],"point":[45,55]}"#,
    );
    let m = solved("on a box", &on_box);
    let depths: Vec<usize> = m.features().iter().map(|f| f.depth).collect();
    assert_eq!(depths, vec![1, 2, 3], "box, V-fold on it, V-fold on that");
    for theta in ANGLES {
        let pose = kinematics::pose(&m, theta);
        let gap = kinematics::worst_fold_gap(&m, &pose).map_or(0.0, |w| w.1);
        assert!(gap < 1e-9, "on a box at {theta}°: folds apart by {gap} mm");
        let (fk, closed) = middle_fold_vs_closed_form(&m, &pose, 2);
        assert!((fk - closed).length() < tol(theta), "on a box at {theta}°: {fk} vs {closed}");
    }
}

#[test]
fn a_nested_point_on_the_parents_point_is_refused_in_words() {
    let d = design(&format!(r#"{LEVEL1},{{"kind":"vfold","cut":[[54.3,45.4],[76.2,68.75]],"point":[20.3,105]}}"#));
    let e = Model::solve(&d).expect_err("a point on the parent's point");
    assert_eq!(e.feature, 1, "{e}");
    assert!(
        matches!(e.reason, foldlings_core::refusal::Reason::Slanted { why: foldlings_core::refusal::Slanted::NearParentPoint { gap, .. }, .. } if gap < 1.0),
        "{e:?}"
    );
    assert!(e.plain_words().contains("from the point of the V-fold it stands on"), "{e}");
    assert_eq!(e.at.len(), 2, "marked at the nested V-fold's point or cut and at the parent's point: {:?}", e.at);
}
