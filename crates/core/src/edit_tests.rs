use super::*;
use crate::design::FeatureSpec;

#[test]
fn deleting_a_parent_deletes_its_subtree_and_keeps_the_rest() {
    let mut d = Design::new(148.0, 210.0);
    for (a, b) in [
        ([20., 50.], [128., 150.]), // 0
        ([35., 70.], [113., 110.]), // 1 on 0
        ([50., 80.], [98., 96.]),   // 2 on 1
        ([5., 10.], [15., 20.]),    // 3 hole on the backdrop
        ([40., 120.], [60., 140.]), // 4 hole in 0's front
    ] {
        d.features.push(FeatureSpec::Box { from: a, to: b });
    }
    let m = Model::solve(&d).expect("folds");
    assert_eq!(m.features()[4].parent, Some(0), "the hole is held by box 0");
    let (after, removed) = delete(&d, 1).expect("delete works");
    assert_eq!(removed, vec![1, 2], "box 1 and the box on it");
    assert_eq!(after.features.len(), 3);
    Model::solve(&after).expect("what is left still folds");
    let (after, removed) = delete(&d, 0).expect("delete works");
    assert_eq!(removed, vec![0, 1, 2, 4], "everything on box 0, its hole included");
    assert_eq!(after.features, vec![d.features[3].clone()]);
    assert!(delete(&d, 9).is_err(), "no such feature");
}

fn boxes(card: (f64, f64), list: &[([f64; 2], [f64; 2])]) -> Design {
    let mut d = Design::new(card.0, card.1);
    for (a, b) in list {
        d.features.push(FeatureSpec::Box { from: *a, to: *b });
    }
    d
}

/// Each feature's offsets from the central fold and from the centre line, per point.
fn offsets(d: &Design) -> Vec<Vec<[f64; 2]>> {
    d.features
        .iter()
        .map(|f| f.points().iter().map(|p| [p[0] - d.card.width / 2.0, p[1] - d.card.height / 2.0]).collect())
        .collect()
}

fn assert_same_offsets(a: &Design, b: &Design) {
    for (i, (fa, fb)) in offsets(a).iter().zip(offsets(b)).enumerate() {
        for (p, q) in fa.iter().zip(&fb) {
            assert!(
                (p[0] - q[0]).abs() < 1e-9 && (p[1] - q[1]).abs() < 1e-9,
                "feature {i} keeps its place: {p:?} vs {q:?}"
            );
        }
    }
}

#[test]
fn growing_keeps_features_in_place_relative_to_the_fold_and_centre_line() {
    let city =
        Design::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/city.json")))
            .expect("example loads");
    let big = resize(&city, 200.0, 300.0).expect("growing always fits");
    assert_eq!((big.card.width, big.card.height), (200.0, 300.0), "new size");
    assert_eq!(big.features.len(), city.features.len(), "every feature kept");
    assert_same_offsets(&city, &big);
    let m = Model::solve(&big).expect("the grown card folds");
    for theta in crate::model::CHECK_ANGLES {
        let v = crate::check::invariants(&m, theta);
        assert!(v.is_empty(), "{theta}°: {v:?}");
    }
    assert!(crate::collision::sweep(&m).is_empty(), "no collisions");
    // Mirror twins stay mirrored and dragged folds move with their box.
    let mut d = boxes((148.0, 210.0), &[([20., 80.], [50., 130.]), ([60., 70.], [88., 140.])]);
    d.set_options(0, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    d.set_options(
        1,
        crate::design::FeatureOptions { top_fold: Some(75.0), bottom_fold: Some(135.0), ..Default::default() },
    );
    let r = resize(&d, 160.0, 250.0).expect("fits");
    assert!(r.options(0).mirror, "still mirrored");
    assert_eq!(
        (r.options(1).top_fold, r.options(1).bottom_fold),
        (Some(95.0), Some(155.0)),
        "dragged folds follow: +20 mm"
    );
    let (m0, m1) = (Model::solve(&d).unwrap(), Model::solve(&r).unwrap());
    assert_eq!(m0.features().len(), m1.features().len(), "the twin is still there");
    let twin = &m1.features()[1].bbox;
    assert!(
        (twin.x0 - (160.0 - 56.0)).abs() < 1e-9 && (twin.x1 - (160.0 - 26.0)).abs() < 1e-9,
        "twin across the new centre line: {twin:?}"
    );
    // V-folds, polygons and freeform shapes too.
    let mixed = crate::testing::mixed(8);
    let r = resize(&mixed, mixed.card.width + 30.0, 260.0).expect("fits");
    assert_same_offsets(&mixed, &r);
}

#[test]
fn shrinking_to_the_limit_works_and_just_past_it_is_refused() {
    // Box 0 is 20 mm from the left edge and 80 mm from the top and bottom; box 1 is 30 mm
    // from the right. The card fits from 148 − 2·19 = 110 wide and 210 − 2·79 = 52 tall.
    let d = boxes((148.0, 210.0), &[([20., 80.], [50., 130.]), ([60., 90.], [118., 120.])]);
    let original = d.clone();
    let r = resize(&d, 110.0, 52.0).expect("exactly at the limit fits");
    let b = match r.features[0] {
        FeatureSpec::Box { from, .. } => from,
        _ => unreachable!("a box stays a box"),
    };
    assert!((b[0] - 1.0).abs() < 1e-9 && (b[1] - 1.0).abs() < 1e-9, "1 mm of paper left of and above box 0: {b:?}");
    Model::solve(&r).expect("the smallest card still folds");
    let e = resize(&d, 109.9, 52.0).expect_err("0.1 mm narrower does not fit");
    let ResizeError::Refused(e) = e else { panic!("a refusal, not bad input: {e}") };
    assert_eq!(e.feature, 0, "box 0 is the one that no longer fits: {e}");
    assert!(
        matches!(e.reason, Reason::OffResizedCard { side: "left", margin, fits, .. } if (margin - 0.95).abs() < 1e-9 && (fits.0 - 110.0).abs() < 1e-9 && (fits.1 - 52.0).abs() < 1e-9),
        "0.95 mm from the left edge, and the smallest card: {e}"
    );
    assert!(
        e.to_string().contains("0.95 mm from the card's left edge") && e.to_string().contains("from 110.00 × 52.00 mm"),
        "{e}"
    );
    let e = resize(&d, 110.0, 51.9).expect_err("0.1 mm shorter does not fit");
    let t = e.to_string();
    assert!(
        t.contains("at 110 × 51.9 mm it would come 0.95 mm from the card's")
            && (t.contains("top edge") || t.contains("bottom edge")),
        "{t}"
    );
    // Far too small: both boxes leave the card; the first is named.
    let e = resize(&d, 40.0, 52.0).expect_err("far too narrow");
    let ResizeError::Refused(e) = e else { panic!("a refusal: {e}") };
    assert_eq!(e.feature, 0, "{e}");
    assert!(
        matches!(e.reason, Reason::OffResizedCard { side: "left", margin, .. } if margin < 0.0),
        "past the left edge: {e}"
    );
    assert_eq!(d, original, "the design given is untouched");
}

#[test]
fn sizes_that_are_not_sizes_are_bad_input() {
    let d = boxes((148.0, 210.0), &[([20., 80.], [50., 130.])]);
    for (w, h, what) in [
        (f64::NAN, 100.0, "not NaN"),
        (100.0, f64::INFINITY, "not inf"),
        (0.0, 100.0, "outside"),
        (-148.0, 210.0, "outside"),
        (9.99, 210.0, "outside"),
        (148.0, 1e5, "outside"),
    ] {
        let bad =
            if w.is_finite() && (MIN_CARD_SIDE..=MAX_CARD_SIDE).contains(&w) { ("height", h) } else { ("width", w) };
        match resize(&d, w, h) {
            Err(e @ ResizeError::Invalid { side, value }) => {
                assert!(side == bad.0 && (value == bad.1 || value.is_nan() && bad.1.is_nan()), "{w} × {h}: {e:?}");
                assert!(e.to_string().contains(what), "{w} × {h}: {e}");
            }
            other => panic!("{w} × {h} is bad input, got {other:?}"),
        }
    }
    // A design that does not fold is refused as it is, not resized.
    let bad = boxes((148.0, 210.0), &[([20., 80.], [50., 130.]), ([40., 90.], [80., 120.])]);
    let e = resize(&bad, 200.0, 300.0).expect_err("does not fold");
    assert!(matches!(&e, ResizeError::AsItIs(r) if r.feature == 1), "{e}");
    assert!(e.to_string().contains("as it is"), "{e}");
}
/// `check::invariants` at every check angle, and no collisions.
fn folds_cleanly(m: &Model, what: &str) {
    for theta in crate::model::CHECK_ANGLES {
        let v = crate::check::invariants(m, theta);
        assert!(v.is_empty(), "{what} at {theta}°: {v:?}");
    }
    assert!(crate::collision::sweep(m).is_empty(), "{what}: no collisions");
}

fn bx(d: &Design, i: usize) -> ([f64; 2], [f64; 2]) {
    match d.features[i] {
        FeatureSpec::Box { from, to } => (from, to),
        ref f => panic!("feature {i} is a box: {f:?}"),
    }
}

fn near(a: [f64; 2], b: [f64; 2], what: &str) {
    assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9, "{what}: {a:?} vs {b:?}");
}

/// Box 0 on the card's fold, box 1 on box 0's middle fold, box 2 on box 1.
fn tower() -> Design {
    boxes((148.0, 210.0), &[([20., 50.], [128., 150.]), ([35., 70.], [113., 110.]), ([50., 80.], [98., 96.])])
}

#[test]
fn moving_a_feature_moves_what_is_drawn_on_it_and_a_refused_move_changes_nothing() {
    let d = tower();
    let m = Model::solve(&d).expect("the tower folds");
    assert_eq!(drawn_on(&m, 0), vec![(1, false), (2, false)], "boxes 1 and 2 stand on box 0");
    let a = apply_solved(&d, Some(&m), &Edit::Move { index: 0, by: [4.0, 3.0] }).expect("moving the tower folds");
    for i in 0..3 {
        let ((f0, t0), (f1, t1)) = (bx(&d, i), bx(&a.design, i));
        near(f1, [f0[0] + 4.0, f0[1] + 3.0], &format!("box {i} moved with box 0 (from)"));
        near(t1, [t0[0] + 4.0, t0[1] + 3.0], &format!("box {i} moved with box 0 (to)"));
    }
    folds_cleanly(&a.model, "the moved tower");
    assert_eq!(
        apply(&d, &Edit::Move { index: 0, by: [4.0, 3.0] }).expect("the same without a model"),
        a.design,
        "solving the structure here gives the same"
    );
    // Only box 2 moves when it is the one dragged.
    let a = apply(&d, &Edit::Move { index: 2, by: [-2.0, 0.0] }).expect("box 2 moves left");
    assert_eq!((bx(&a, 0), bx(&a, 1)), (bx(&d, 0), bx(&d, 1)), "what box 2 stands on stays");
    // Off the card: refused with the solver's reason; the design given is untouched.
    let before = d.clone();
    let e = apply(&d, &Edit::Move { index: 0, by: [40.0, 0.0] }).expect_err("past the card's edge");
    assert!(matches!(&e, EditError::Refused { refusal, .. } if !refusal.plain_words().is_empty()), "{e}");
    assert_eq!(d, before, "a refused edit changes nothing");
    for bad in [Edit::Move { index: 9, by: [1.0, 0.0] }, Edit::Move { index: 0, by: [f64::NAN, 0.0] }] {
        assert!(matches!(apply(&d, &bad), Err(EditError::Invalid(_))), "{bad:?} is bad input");
    }
}

#[test]
fn a_feature_moved_onto_another_fold_is_driven_by_that_fold() {
    // Box 1 on the card's fold beside box 0; moved onto box 0's middle fold (y = 95).
    let d = boxes((148.0, 210.0), &[([20., 50.], [128., 150.]), ([5., 95.], [15., 115.])]);
    let m = Model::solve(&d).expect("folds");
    assert_eq!(m.features()[1].parent, None, "box 1 stands on the card's fold");
    let a = apply(&d, &Edit::Move { index: 1, by: [35.0, -10.0] }).expect("box 1 moved onto box 0");
    let m = Model::solve(&a).expect("folds");
    assert_eq!(m.features()[1].parent, Some(0), "box 1 now stands on box 0");
    let drive = m.features()[1].driving.map(|k| m.sketch.folds[k].role);
    assert_eq!(drive, Some(FoldRole::Middle), "driven by box 0's middle fold");
    folds_cleanly(&m, "box 1 on box 0");
}

#[test]
fn moving_a_fold_of_a_feature_with_children_moves_them_with_it_or_says_why() {
    let d = boxes((148.0, 210.0), &[([20., 50.], [128., 150.]), ([40., 85.], [60., 105.])]);
    let m = Model::solve(&d).expect("folds");
    assert_eq!(
        fold_heights(&m, 0),
        [Some(50.0), Some(95.0), Some(150.0)],
        "box 0's folds (parallelogram: 50 + 150 − 105)"
    );
    // Bottom fold up 10 mm: the middle fold goes up 10 mm (50 + 140 − 105), box 1 with it.
    let a = apply_solved(&d, Some(&m), &Edit::MoveFold { index: 0, side: Side::Bottom, y: 140.0 }).expect("folds");
    assert_eq!(bx(&a.design, 0), ([20., 50.], [128., 140.]), "box 0's bottom edge moved");
    let (f, t) = bx(&a.design, 1);
    near(f, [40., 75.], "box 1 followed the middle fold (from)");
    near(t, [60., 95.], "box 1 followed the middle fold (to)");
    let h = fold_heights(&a.model, 0);
    assert!(h[1].is_some_and(|y| (y - 85.0).abs() < 1e-9), "middle fold now at 85: {h:?}");
    assert_eq!(a.model.features()[1].parent, Some(0), "box 1 still stands on box 0");
    folds_cleanly(&a.model, "after the fold drag");
    // The top fold 30 mm lower: the middle fold goes to 125 and box 1 would reach past box
    // 0's bottom... it either folds there or is refused naming what cannot follow.
    match apply(&d, &Edit::MoveFold { index: 0, side: Side::Top, y: 70.0 }) {
        Ok(x) => {
            let (f, _) = bx(&x, 1);
            near(f, [40., 105.], "box 1 followed the middle fold 20 mm down");
            folds_cleanly(&Model::solve(&x).unwrap(), "after the top fold drag");
        }
        Err(e) => panic!("a 20 mm lower top fold with room below should fold: {e}"),
    }
    // Bottom fold up to 112: the middle fold at 57, box 1 at 47..67 leaves box 0's top.
    let e = apply(&d, &Edit::MoveFold { index: 0, side: Side::Bottom, y: 112.0 }).expect_err("box 1 cannot follow");
    let EditError::Refused { refusal, .. } = &e else { panic!("a refusal: {e}") };
    assert!(
        refusal.feature != 0 && matches!(refusal.reason, Reason::Edit { lead: EditLead::ChildCannotFollow, .. }),
        "says why the child cannot follow: {e}"
    );
    assert!(refusal.plain_words().starts_with("what is drawn on it cannot follow the fold there: "), "in words: {e}");
    assert!(
        matches!(apply(&d, &Edit::MoveFold { index: 0, side: Side::Top, y: 160.0 }), Err(EditError::Invalid(_))),
        "top below bottom is bad input"
    );
}

/// A polygon's and a freeform's dragged folds carry what is drawn on them, as a box's do.
#[test]
fn dragging_a_fold_of_a_shape_with_a_box_on_it_moves_the_box() {
    let house = vec![[24., 150.], [124., 150.], [124., 80.], [74., 40.], [24., 80.]];
    let round: Vec<[f64; 2]> = (0..24)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 24.0;
            [74.0 + 50.0 * a.cos(), 100.0 + 55.0 * a.sin()]
        })
        .collect();
    for (name, shape) in
        [("polygon", FeatureSpec::Polygon { points: house }), ("freeform", FeatureSpec::Freeform { points: round })]
    {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(shape);
        let m = Model::solve(&d).unwrap_or_else(|e| panic!("the {name} folds: {e}"));
        let [Some(top), Some(mid), Some(bottom)] = fold_heights(&m, 0) else {
            panic!("the {name} has three folds: {:?}", fold_heights(&m, 0))
        };
        // A box standing on the shape's middle fold.
        d.features.push(FeatureSpec::Box { from: [60., mid - 8.0], to: [88., mid + 10.0] });
        let m = Model::solve(&d).unwrap_or_else(|e| panic!("a box on the {name}'s middle fold folds: {e}"));
        assert_eq!(m.features()[1].parent, Some(0), "the box stands on the {name}");
        // The top fold 6 mm lower: the middle fold goes 6 mm lower (parallelogram), the box with it.
        for (step, dy) in [1.0, 2.0, -1.5, -3.0].into_iter().enumerate() {
            let a = apply_solved(&d, Some(&m), &Edit::MoveFold { index: 0, side: Side::Top, y: top + dy })
                .unwrap_or_else(|e| panic!("{name}, step {step}: the top fold {dy} mm lower folds: {e}"));
            let h = fold_heights(&a.model, 0);
            assert!(
                h[0].is_some_and(|y| (y - (top + dy)).abs() < 1e-6),
                "{name}, step {step}: the top fold is where it was dragged: {h:?}"
            );
            let moved = h[1].map(|y| y - mid).unwrap_or(f64::NAN);
            let (f, t) = bx(&a.design, 1);
            near(f, [60., mid - 8.0 + moved], &format!("{name}, step {step}: the box followed the middle fold (from)"));
            near(t, [88., mid + 10.0 + moved], &format!("{name}, step {step}: the box followed the middle fold (to)"));
            assert!(moved.abs() > 0.1, "{name}, step {step}: the middle fold moved ({moved} mm)");
            assert_eq!(a.model.features()[1].parent, Some(0), "{name}, step {step}: the box still stands on it");
            folds_cleanly(&a.model, &format!("{name} after a top fold drag of {dy} mm"));
        }
        // The bottom fold 40 mm up: the middle fold 40 mm up, and the box would cross the
        // top fold. Refused, saying that what is drawn on it cannot follow.
        let e = apply_solved(&d, Some(&m), &Edit::MoveFold { index: 0, side: Side::Bottom, y: bottom - 40.0 })
            .expect_err("the box cannot follow");
        let EditError::Refused { refusal, .. } = &e else { panic!("{name}: a refusal: {e}") };
        assert!(
            matches!(refusal.reason, Reason::Edit { lead: EditLead::ChildCannotFollow, .. }),
            "{name}: says why the box cannot follow: {e}"
        );
    }
}

#[test]
fn polygon_corners_move_insert_and_remove_and_three_must_stay() {
    let mut d = Design::new(148.0, 210.0);
    d.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.], [30., 150.]] });
    let pts = |d: &Design| match &d.features[0] {
        FeatureSpec::Polygon { points } => points.clone(),
        f => panic!("a polygon: {f:?}"),
    };
    let a = apply(&d, &Edit::MoveCorner { index: 0, corner: 1, to: [104., 60.] }).expect("moved corner folds");
    assert_eq!(pts(&a), vec![[40., 60.], [104., 60.], [110., 150.], [30., 150.]]);
    folds_cleanly(&Model::solve(&a).unwrap(), "moved corner");
    let a = apply(&a, &Edit::AddCorner { index: 0, after: 1, at: [115., 100.] }).expect("a fifth corner folds");
    assert_eq!(pts(&a).len(), 5, "five corners");
    assert_eq!(pts(&a)[2], [115., 100.], "inserted after corner 1");
    folds_cleanly(&Model::solve(&a).unwrap(), "five corners");
    let a = apply(&a, &Edit::RemoveCorner { index: 0, corner: 2 }).expect("back to four");
    assert_eq!(pts(&a), vec![[40., 60.], [104., 60.], [110., 150.], [30., 150.]]);
    let a = apply(&a, &Edit::RemoveCorner { index: 0, corner: 3 }).expect("a triangle still folds");
    let e = apply(&a, &Edit::RemoveCorner { index: 0, corner: 0 }).expect_err("three corners must stay");
    assert!(matches!(&e, EditError::Invalid(m) if m.contains("three")), "{e}");
    let e = apply(&d, &Edit::MoveCorner { index: 0, corner: 7, to: [1., 1.] }).expect_err("no corner 7");
    assert!(e.to_string().contains("no corner 7 (it has 4)"), "{e}");
    let boxed = tower();
    assert!(
        matches!(apply(&boxed, &Edit::MoveCorner { index: 0, corner: 0, to: [1., 1.] }), Err(EditError::Invalid(_))),
        "a box has no corners to edit"
    );
    // A corner dragged off the card is refused; the polygon stays.
    let e = apply(&d, &Edit::MoveCorner { index: 0, corner: 1, to: [160., 60.] }).expect_err("off the card");
    assert!(matches!(e, EditError::Refused { .. }), "{e}");
}

#[test]
fn a_vfolds_point_slides_along_its_fold_and_its_cut_ends_move() {
    let mut d = Design::new(148.0, 210.0);
    d.features.push(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [80., 105.] });
    let m = Model::solve(&d).expect("the V-fold folds");
    let a =
        apply_solved(&d, Some(&m), &Edit::MovePoint { index: 0, to: [90., 97.] }).expect("a point further right folds");
    let FeatureSpec::Vfold { point, .. } = &a.design.features[0] else { panic!("a V-fold") };
    near(*point, [90., 105.], "the point stays on the card's fold, at the foot of the pointer");
    folds_cleanly(&a.model, "moved point");
    let a = apply(&d, &Edit::MoveCutEnd { index: 0, end: End::Last, to: [54., 146.] }).expect("a longer cut folds");
    let FeatureSpec::Vfold { cut, .. } = &a.features[0] else { panic!("a V-fold") };
    assert_eq!(cut, &vec![[50., 70.], [54., 146.]], "the last end moved");
    let a = apply(&d, &Edit::MoveCutEnd { index: 0, end: End::First, to: [50., 64.] }).expect("folds");
    assert!(matches!(&a.features[0], FeatureSpec::Vfold { cut, .. } if cut[0] == [50., 64.]), "the first end moved");
    folds_cleanly(&Model::solve(&a).unwrap(), "moved cut end");
    // The point past the card's edge is refused; the V-fold stays.
    let e = apply(&d, &Edit::MovePoint { index: 0, to: [160., 90.] }).expect_err("a point off the card");
    assert!(matches!(e, EditError::Refused { .. } | EditError::Invalid(_)), "{e}");
    assert!(
        matches!(apply(&d, &Edit::MoveFold { index: 0, side: Side::Top, y: 60.0 }), Err(EditError::Invalid(_))),
        "V-folds have no top fold"
    );
}

#[test]
fn mirrored_features_move_with_their_twin_and_adding_is_fitted() {
    let d = Design::new(148.0, 210.0);
    let a = apply_solved(
        &d,
        None,
        &Edit::Add { specs: vec![FeatureSpec::Box { from: [20., 80.], to: [50., 130.] }], mirror: true },
    )
    .expect("a mirrored box folds");
    assert!(a.design.options(0).mirror, "stored mirrored");
    assert_eq!(a.model.features().len(), 2, "with its twin");
    // A box drawn on the twin (right half) stands on it.
    let a = apply(
        &a.design,
        &Edit::Add { specs: vec![FeatureSpec::Box { from: [105., 95.], to: [120., 115.] }], mirror: false },
    )
    .expect("on the twin");
    let m = Model::solve(&a).unwrap();
    assert_eq!(drawn_on(&m, 0), vec![(1, true)], "box 1 stands on box 0's twin");
    let moved = apply(&a, &Edit::Move { index: 0, by: [3.0, 2.0] }).expect("the pair moves");
    let m = Model::solve(&moved).unwrap();
    let twin = m.features()[1].bbox;
    assert!(
        (twin.x0 - (148.0 - 53.0)).abs() < 1e-9 && (twin.y0 - 82.0).abs() < 1e-9,
        "the twin moved mirrored: {twin:?}"
    );
    let (f, t) = bx(&moved, 1);
    near(f, [102., 97.], "what stands on the twin moved as the twin did (from)");
    near(t, [117., 117.], "what stands on the twin moved as the twin did (to)");
    folds_cleanly(&m, "moved pair");
    // Adding a sloppy box nudges it; a refused one offers the smallest move.
    let d = boxes((148.0, 210.0), &[([20., 60.], [50., 150.])]);
    let a = apply_solved(
        &d,
        None,
        &Edit::Add { specs: vec![FeatureSpec::Box { from: [50.5, 70.], to: [80., 140.] }], mirror: false },
    )
    .expect("nudged");
    assert!(a.nudged.is_some_and(|[dx, _]| (dx + 0.5).abs() < 1e-9), "moved onto the neighbour's cut: {:?}", a.nudged);
    let e =
        apply(&d, &Edit::Add { specs: vec![FeatureSpec::Box { from: [0., 0.], to: [f64::NAN, 1.] }], mirror: false })
            .expect_err("not a number");
    assert!(matches!(e, EditError::Invalid(_)), "{e}");
}

#[test]
fn replace_set_folds_delete_and_resize_through_apply() {
    let d = tower();
    let a = apply(&d, &Edit::Replace { index: 2, spec: FeatureSpec::Box { from: [55., 80.], to: [93., 96.] } })
        .expect("narrower box 2");
    assert_eq!(bx(&a, 2), ([55., 80.], [93., 96.]));
    let a = apply_solved(&d, None, &Edit::Delete(1)).expect("delete");
    assert_eq!((a.removed.clone(), a.design.features.len()), (vec![1, 2], 1), "box 1 and what stands on it");
    folds_cleanly(&a.model, "after delete");
    let a = apply(&d, &Edit::Resize { width: 160.0, height: 220.0 }).expect("grows");
    assert_eq!((a.card.width, a.card.height), (160.0, 220.0));
    assert!(
        matches!(apply(&d, &Edit::Resize { width: 1.0, height: 220.0 }), Err(EditError::Invalid(_))),
        "too small a card is bad input"
    );
    let mut p = Design::new(148.0, 210.0);
    p.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.], [30., 150.]] });
    let a =
        apply_solved(&p, None, &Edit::SetFolds { index: 0, top: Some(75.0), bottom: None }).expect("top fold lower");
    assert_eq!(a.design.options(0).top_fold, Some(75.0));
    assert_eq!(fold_heights(&a.model, 0)[0], Some(75.0), "the solved top fold is where it was dragged");
    let a =
        apply_solved(&p, None, &Edit::MoveFold { index: 0, side: Side::Bottom, y: 140.0 }).expect("bottom fold higher");
    assert_eq!(fold_heights(&a.model, 0)[2], Some(140.0), "MoveFold on a polygon stores the height");
    folds_cleanly(&a.model, "dragged polygon fold");
}
