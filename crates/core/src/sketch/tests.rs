use super::*;

fn card() -> Card {
    Card { width: 148.0, height: 210.0 }
}

fn bx(a: [f64; 2], b: [f64; 2]) -> FeatureSpec {
    FeatureSpec::Box { from: a, to: b }
}

#[test]
fn a_box_on_the_master_fold_gets_the_parallelogram_middle_fold() {
    let mut s = Sketch::new(card());
    s.add(&bx([44., 80.], [104., 130.])).expect("a plain box folds");
    let f = &s.features[0];
    assert!(!f.hole && f.parent.is_none() && f.driving == Some(MASTER_FOLD));
    let ys: Vec<f64> = f.folds.iter().map(|&i| s.folds[i].line.p0.y).collect();
    // top 80, driving 105, bottom 130: middle = 80 + (130 - 105) = 105.
    assert_eq!(ys, vec![80.0, 105.0, 130.0], "top, middle, bottom");
    let senses: Vec<Sense> = f.folds.iter().map(|&i| s.folds[i].sense).collect();
    assert_eq!(senses, vec![Sense::Valley, Sense::Mountain, Sense::Valley]);
    assert_eq!(s.folds[MASTER_FOLD].visible.len(), 2, "the master fold is occluded inside the box");
}

#[test]
fn asymmetric_and_reversed_drag() {
    let mut s = Sketch::new(card());
    s.add(&bx([104., 125.], [44., 95.])).expect("reversed drag");
    let f = &s.features[0];
    let ym = s.folds[f.folds[1]].line.p0.y;
    // |top - middle| = |bottom - driving|: 95 + (125 - 105) = 115.
    assert!((ym - 115.0).abs() < 1e-12, "middle at {ym}");
}

#[test]
fn nested_boxes_alternate() {
    let mut s = Sketch::new(card());
    s.add(&bx([30., 70.], [118., 140.])).unwrap(); // middle at 70 + 35 = 105
    s.add(&bx([50., 95.], [98., 115.])).unwrap(); // spans the parent's middle fold (mountain)
    let c = &s.features[1];
    assert_eq!(c.parent, Some(0), "parent is the first box");
    assert_eq!(c.depth, 2);
    assert_eq!(s.folds[c.folds[0]].sense, Sense::Mountain, "takes the driving fold's sense");
    assert_eq!(s.folds[c.folds[1]].sense, Sense::Valley);
}

#[test]
fn holes_and_refusals() {
    let mut s = Sketch::new(card());
    s.add(&bx([10., 10.], [30., 30.])).expect("hole on the backdrop");
    assert!(s.features[0].hole);
    let cases: [(FeatureSpec, &str, fn(&Reason) -> bool); 8] = [
        (
            bx([10., 10.], [10., 50.]),
            "degenerate",
            |r| matches!(r, Reason::DegenerateBox { width, .. } if *width == 0.0),
        ),
        (
            bx([50., 100.], [50.5, 110.]),
            "shortest cuttable",
            |r| matches!(r, Reason::TooSmall { what: What::Box, width, .. } if *width == 0.5),
        ),
        (bx([140., 100.], [150., 110.]), "past the sheet", |r| matches!(r, Reason::OffSheet { what: What::Box, .. })),
        (bx([20., 20.], [40., 40.]), "overlaps hole 0", |r| *r == Reason::OverlapsHole { hole: FeatureRef::new(0) }),
        (bx([5., 5.], [50., 50.]), "hide feature 0", |r| *r == Reason::HidesFeature { other: FeatureRef::new(0) }),
        (bx([15., 15.], [20., 20.]), "inside hole 0", |r| *r == Reason::InsideHole { hole: FeatureRef::new(0) }),
        (
            bx([60., 105.5], [80., 120.]),
            "from a fold",
            |r| matches!(r, Reason::NearFold { side: Side::Top, gap, fold_y } if (gap - 0.5).abs() < 1e-9 && *fold_y == 105.0),
        ),
        (FeatureSpec::Polygon { points: vec![[0., 0.]; 3] }, "at least 3 distinct points", |r| {
            *r == Reason::Outline(OutlineError::TooFewPoints { n: 1 })
        }),
    ];
    for (spec, want, is) in cases {
        let before = s.features.len();
        let e = s.add(&spec).expect_err(want);
        assert!(is(&e.reason), "want {want:?}: {e:?}");
        assert!(e.to_string().contains(want), "the check's line names it ({want:?}): {e}");
        assert!(
            !e.plain_words().contains("feature 0") && !e.plain_words().contains("hole 0"),
            "no internal numbers in the app's words: {}",
            e.plain_words()
        );
        assert_eq!(e.feature, before, "names the new feature");
        assert_eq!(s.features.len(), before, "a refusal changes nothing");
    }
}

#[test]
fn spanning_two_folds_is_refused() {
    let mut s = Sketch::new(card());
    s.add(&bx([30., 60.], [118., 140.])).unwrap(); // middle fold at 95
    // Two features side by side, each with its middle fold at 95: a box spanning both.
    s.add(&bx([10., 60.], [25., 140.])).unwrap();
    let e = s.add(&bx([20., 90.], [40., 100.])).unwrap_err();
    assert!(matches!(&e.reason, Reason::SpansFolds { what: What::Box, ys } if ys == &[95.0, 95.0]), "{e}");
    assert_eq!(e.at.len(), 2, "both folds are places: {e:?}");
    for p in &e.at {
        assert!((p.y - 95.0).abs() < 1e-9 && (20.0..=40.0).contains(&p.x), "on the folds, inside the box: {p:?}");
    }
}

#[test]
fn a_later_feature_occludes_what_lies_under_it() {
    let mut s = Sketch::new(card());
    s.add(&bx([30., 80.], [70., 125.])).unwrap(); // middle fold at 100
    s.add(&bx([60., 80.], [100., 125.])).expect("same heights: the boxes join");
    assert_eq!(s.features[1].driving, Some(MASTER_FOLD), "stands on the outermost fold");
    // Box 0's right cut (x = 70) is inside box 1 and gone; its left cut stays whole.
    let xs: Vec<f64> = s.features[0].cuts.iter().map(|c| c.start().x).collect();
    assert_eq!(xs, vec![30.0], "only the left cut of box 0 is left: {xs:?}");
    // Box 0's middle fold is hidden where box 1 lies: visible only for x in [30, 60].
    let mid = &s.folds[s.features[0].folds[1]];
    let vis: Vec<(f64, f64)> = mid.pieces().map(|l| (l.p0.x, l.p1.x)).collect();
    assert_eq!(vis, vec![(30.0, 60.0)], "middle fold of box 0 under box 1 is occluded");
    assert_eq!(s.folds[s.features[1].folds[1]].line.p0.y, 100.0, "box 1's middle fold lines up with box 0's");
}

/// Top and bottom fold lengths of feature `i`.
fn hinge_lengths(m: &crate::model::Model, i: usize) -> (f64, f64) {
    let f = &m.features()[i];
    (m.sketch.folds[f.folds[0]].line.length(), m.sketch.folds[f.folds[2]].line.length())
}

#[test]
fn a_trembling_ellipse_across_the_fold_is_accepted_with_hinges_that_hold() {
    // The ellipse: about 20 × 30 mm across the fold, the pointer trembling by 0.3 mm,
    // drawn with 40 to 150 samples. Before: refused (a cut 0.82 mm from a cut), or 1 mm hinges.
    let mut rng = crate::testing::Rng::new(14);
    for k in 0..20 {
        let n = 40 + rng.below(111);
        let points: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [74.0 + 10.0 * a.cos() + rng.range(-0.3, 0.3), 105.0 + 15.0 * a.sin() + rng.range(-0.3, 0.3)]
            })
            .collect();
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Freeform { points });
        let m = crate::model::Model::solve(&d).unwrap_or_else(|e| panic!("ellipse {k} ({n} samples) refused: {e}"));
        let (top, bottom) = hinge_lengths(&m, 0);
        assert!(
            top >= 20.0 / 3.0 && bottom >= 20.0 / 3.0,
            "ellipse {k}: hinges {top:.2} and {bottom:.2} mm, at least a third of 20 mm"
        );
        assert!(
            top < 12.0 && bottom < 12.0,
            "ellipse {k}: hinges {top:.2}, {bottom:.2} near 0.4 of the width, not the middle"
        );
        for theta in crate::model::CHECK_ANGLES {
            let v = crate::check::invariants(&m, theta);
            assert!(v.is_empty(), "ellipse {k} at {theta}°: {v:?}");
        }
        assert!(hinge_warnings(&m.sketch).is_empty(), "ellipse {k}: hinges that hold draw no warning");
    }
}

#[test]
fn a_dragged_fold_shorter_than_a_hinge_is_a_warning_not_a_refusal() {
    // The house; its top fold dragged to where the roof is 4.8 mm wide.
    let house = FeatureSpec::Polygon { points: vec![[44., 130.], [104., 130.], [104., 85.], [74., 60.], [44., 85.]] };
    let mut d = Design::new(148.0, 210.0);
    d.features.push(house);
    let m = crate::model::Model::solve(&d).expect("the house folds");
    assert!(hinge_warnings(&m.sketch).is_empty(), "its own hinges hold: {:?}", hinge_warnings(&m.sketch));
    let y = 60.0 + 25.0 * 4.8 / 60.0;
    d.set_options(0, crate::design::FeatureOptions { top_fold: Some(y), ..Default::default() });
    let m = crate::model::Model::solve(&d).expect("a dragged 4.8 mm fold is no refusal");
    let (top, _) = hinge_lengths(&m, 0);
    assert!((top - 4.8).abs() < 1e-6, "the fold stays where it was dragged: {top}");
    let short = m.sketch.short_hinges();
    assert_eq!(short.len(), 1, "one short hinge: {short:?}");
    assert_eq!((short[0].feature, short[0].role), (0, FoldRole::Top), "the house's top fold");
    let w = hinge_warnings(&m.sketch);
    assert!(w[0].contains("feature 0 (polygon)") && w[0].contains("top fold") && w[0].contains("4.8 mm"), "{w:?}");
}
