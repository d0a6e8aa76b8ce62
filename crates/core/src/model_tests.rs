use super::*;
use crate::design::FeatureSpec;
use kurbo::ParamCurve;

fn design(boxes: &[([f64; 2], [f64; 2])]) -> Design {
    let mut d = Design::new(148.0, 210.0);
    for (a, b) in boxes {
        d.features.push(FeatureSpec::Box { from: *a, to: *b });
    }
    d
}

#[test]
fn the_master_card_has_two_planes() {
    let m = Model::solve(&design(&[])).expect("an empty card folds");
    assert_eq!(m.planes.len(), 2, "backdrop and base");
    assert_eq!(m.planes[m.base].parent, Some(m.backdrop), "base hangs from the backdrop");
    assert_eq!(m.planes[m.backdrop].orientation, Orientation::Vertical);
    assert_eq!(m.planes[m.base].orientation, Orientation::Horizontal);
}

#[test]
fn a_box_adds_two_planes_across_its_top_folds() {
    let m = Model::solve(&design(&[([44., 80.], [104., 130.])])).expect("folds");
    assert_eq!(m.planes.len(), 4, "backdrop, base, box top and front");
    let boxed: Vec<usize> = m.paper().filter(|&p| m.planes[p].feature == Some(0)).collect();
    assert_eq!(boxed.len(), 2);
    for p in boxed {
        let plane = &m.planes[p];
        let e = plane.parent_edge.expect("box planes have parents");
        let seg = m.edge_seg(e);
        assert!(
            (seg.start().y - plane.top).abs() < 1e-9,
            "parent across its top fold (y {} vs top {})",
            seg.start().y,
            plane.top
        );
    }
    let top = m.paper().find(|&p| m.planes[p].feature == Some(0) && (m.planes[p].top - 80.0).abs() < 1e-9).unwrap();
    assert_eq!(m.planes[top].orientation, Orientation::Horizontal, "the roof is horizontal");
    assert_eq!(m.planes[top].parent, Some(m.backdrop));
}

#[test]
fn holes_are_planes_parented_by_their_holder() {
    let m = Model::solve(&design(&[([10., 10.], [30., 30.])])).expect("a hole folds");
    assert_eq!(m.count_holes(), 1);
    let h = (0..m.planes.len()).find(|&p| m.planes[p].hole).unwrap();
    assert_eq!(m.planes[h].parent, Some(m.backdrop));
    assert!((m.planes[h].area - 400.0).abs() < 1e-9, "20 × 20: {}", m.planes[h].area);
}

#[test]
fn mirrored_features_get_twins_and_symmetric_ones_do_not() {
    let mut d = design(&[([20., 80.], [50., 130.]), ([54., 70.], [94., 140.])]);
    d.set_options(0, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    d.set_options(1, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    let m = Model::solve(&d).expect("mirrored boxes fold");
    assert_eq!(m.features().len(), 3, "one twin: the centred box is its own mirror image");
    assert_eq!(m.origin, vec![(0, false), (0, true), (1, false)]);
    let twin = &m.features()[1];
    assert!(
        (twin.bbox.x0 - 98.0).abs() < 1e-9 && (twin.bbox.x1 - 128.0).abs() < 1e-9,
        "148 - 50 .. 148 - 20: {:?}",
        twin.bbox
    );
    // A twin overlapping its original at the same heights joins it.
    let mut d = design(&[([60., 80.], [80., 130.])]);
    d.set_options(0, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    Model::solve(&d).expect("the twin joins its original");
    // A twin that cannot fold is refused, naming the design's feature and the twin.
    let mut d = design(&[([10., 80.], [40., 130.]), ([100., 60.], [115., 110.])]);
    d.set_options(0, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    let e = Model::solve(&d).unwrap_err();
    assert_eq!(e.feature, 1, "the box the twin would overlap is drawn later: {e}");
    let mut d = design(&[([100., 60.], [115., 110.]), ([10., 80.], [40., 130.])]);
    d.set_options(1, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    let e = Model::solve(&d).unwrap_err();
    assert_eq!((e.feature, e.twin), (1, true), "the twin is refused: {e}");
    assert!(e.to_string().starts_with("feature 1's mirror twin (box) refused: "), "{e}");
}

#[test]
fn dragged_folds_move_a_box_and_a_polygon_and_carry_what_stands_on_them() {
    let mut d = design(&[([30., 70.], [118., 140.])]);
    d.set_options(0, crate::design::FeatureOptions { top_fold: Some(80.0), ..Default::default() });
    let m = Model::solve(&d).expect("dragged top fold");
    let ys: Vec<f64> = m.features()[0].folds.iter().map(|&f| m.sketch.folds[f].line.p0.y).collect();
    assert_eq!(ys, vec![80.0, 115.0, 140.0], "middle follows: 80 + (140 - 105)");
    // A dragged polygon: folds where the user put them, middle by the rule.
    let mut p = Design::new(148.0, 210.0);
    p.features
        .push(FeatureSpec::Polygon { points: vec![[44., 130.], [104., 130.], [104., 85.], [74., 60.], [44., 85.]] });
    p.set_options(
        0,
        crate::design::FeatureOptions { top_fold: Some(70.0), bottom_fold: Some(125.0), ..Default::default() },
    );
    let m = Model::solve(&p).expect("dragged house folds");
    let ys: Vec<f64> = m.features()[0].folds.iter().map(|&f| m.sketch.folds[f].line.p0.y).collect();
    assert_eq!(ys, vec![70.0, 90.0, 125.0], "70 + (125 - 105) = 90");
    p.set_options(0, crate::design::FeatureOptions { top_fold: Some(50.0), ..Default::default() });
    let e = Model::solve(&p).unwrap_err();
    assert!(
        matches!(
            e.reason,
            Reason::Truncation(crate::shape::ShapeError::FoldAboveShape { side: crate::shape::Side::Top, .. })
        ),
        "a fold dragged off the shape is refused by name: {e}"
    );
    // A box drawn across the dragged box's middle fold (115) stands on it: dragged folds
    // are the feature's folds, children or not.
    d.features.push(FeatureSpec::Box { from: [50., 100.], to: [90., 125.] });
    let m = Model::solve(&d).unwrap_or_else(|e| panic!("a box on a dragged box's middle fold folds: {e}"));
    assert_eq!(m.features()[1].parent, Some(0), "it stands on the dragged box");
    let drive = m.features()[1].driving.map(|k| m.sketch.folds[k].line.p0.y);
    assert_eq!(drive, Some(115.0), "on the middle fold where the drag put it");
}

#[test]
fn messages_name_the_design_features_when_twins_shift_the_numbers() {
    // Renumbering maps every feature a refusal names, not words.
    let origin = [(0, false), (0, true), (1, false), (2, false)];
    let mut r = Refusal::new(3, "box", Reason::OverlapsHole { hole: FeatureRef::new(3) });
    r.drawn_over = vec![FeatureRef::new(1), FeatureRef::new(3)];
    r.map_features(|i| FeatureRef { index: origin[i].0, twin: origin[i].1 });
    assert_eq!((r.feature, r.twin), (2, false), "solved feature 3 is the design's 2");
    assert_eq!(r.reason, Reason::OverlapsHole { hole: FeatureRef::new(2) }, "the hole too");
    assert_eq!(
        r.drawn_over,
        vec![FeatureRef { index: 0, twin: true }, FeatureRef::new(2)],
        "and those it is drawn over"
    );
    assert!(
        r.to_string().contains("it overlaps hole 2;")
            && r.to_string().contains("drawn over feature 0's mirror twin, feature 2"),
        "{r}"
    );
    // Through a solve: box 1's twin... the design's box 2 overlaps the twin of box 0.
    let mut d = design(&[([10., 80.], [40., 130.]), ([60., 20.], [70., 30.]), ([100., 60.], [115., 110.])]);
    d.set_options(0, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    let e = Model::solve(&d).unwrap_err();
    assert_eq!(e.feature, 2, "{e}");
    let named = e.drawn_over.iter().chain(match &e.reason {
        Reason::Clearance {
            other: crate::refusal::EdgeName::Cut { owner: Some(o) } | crate::refusal::EdgeName::Fold { owner: Some(o) },
            ..
        } => Some(o),
        _ => None,
    });
    assert!(
        named.into_iter().any(|r| *r == FeatureRef { index: 0, twin: true }),
        "names the twin by the design's number: {e:?}"
    );
    assert!(e.to_string().contains("feature 0's mirror twin"), "{e}");
}

#[test]
fn a_card_level_refusal_names_the_feature_that_broke_the_design() {
    // Box 1 overlaps box 0 at other heights: the card cannot fold. Box 2, far away, is fine,
    // and the backdrop touches all three: the refusal must still name box 1.
    let d = design(&[([20., 80.], [50., 130.]), ([40., 90.], [80., 120.]), ([100., 70.], [130., 140.])]);
    let e = Model::solve(&d).unwrap_err();
    assert_eq!(e.feature, 1, "{e}");
    assert_eq!(e.drawn_over, vec![FeatureRef::new(0)], "{e}");
    assert!(e.to_string().contains("drawn over feature 0"), "{e}");
}

#[test]
fn checks_side_by_side_refuse_as_one_after_the_other_does() {
    // Each defect beside mixed(60), moved right: the parallel path's refusal is the one of
    // the checks run in order, also when several checks fail.
    let too_close = vec![
        FeatureSpec::Box { from: [20., 80.], to: [50., 130.] },
        FeatureSpec::Box { from: [50.5, 80.], to: [80., 130.] },
    ];
    let collide = vec![
        FeatureSpec::Box { from: [38., 40.], to: [54., 113.] },
        FeatureSpec::Vfold { cut: vec![[70., 40.], [137., 163.]], point: [58., 105.] },
    ];
    let both: Vec<FeatureSpec> = collide
        .iter()
        .cloned()
        .chain(too_close.iter().map(|f| match f {
            FeatureSpec::Box { from, to } => {
                FeatureSpec::Box { from: [from[0], from[1] + 60.0], to: [to[0], to[1] + 40.0] }
            }
            other => other.clone(),
        }))
        .collect();
    for (name, defect, clean) in
        [("clearance", too_close, false), ("collision", collide, false), ("both", both, false), ("none", vec![], true)]
    {
        let mut d = crate::testing::mixed(60);
        d.card.width += 160.0;
        for i in 0..d.features.len() {
            d = crate::snap::translated(&d, i, [160.0, 0.0]).expect("a feature to move");
        }
        let n = defect.len();
        d.features.splice(0..0, defect);
        let Ok(sketch) = Sketch::from_design(&d) else { panic!("{name}: the features solve") };
        let one = Model::checked_in(sketch.clone(), true, false).map(|m| m.planes.len());
        let many = Model::checked_in(sketch, true, true).map(|m| m.planes.len());
        assert_eq!(format!("{many:?}"), format!("{one:?}"), "{name}: the same outcome side by side");
        assert_eq!(one.is_ok(), clean, "{name}: refused when there is a defect: {one:?}");
        if let Err(r) = one {
            assert!(r.feature < n, "{name}: a defect's feature is refused: {r:?}");
            let first = if name == "collision" {
                matches!(r.reason, Reason::Collision { .. })
            } else {
                matches!(r.reason, Reason::Clearance { .. } | Reason::ShortPiece { .. })
            };
            assert!(
                first,
                "{name}: the {} refusal comes first: {r:?}",
                if name == "collision" { "collision" } else { "clearance" }
            );
        }
    }
}

#[test]
fn boxes_too_close_are_refused_by_clearance() {
    let e = Model::solve(&design(&[([20., 80.], [50., 130.]), ([50.5, 80.], [80., 130.])])).unwrap_err();
    assert_eq!(e.feature, 1, "the later box is named: {e}");
    assert!(gap_of(&e).is_some_and(|g| (g - 0.5).abs() < 1e-9), "{e}");
    let e = Model::solve(&design(&[([20., 90.], [50., 119.5])])).unwrap_err();
    assert!(gap_of(&e).is_some_and(|g| (g - 0.5).abs() < 1e-9), "middle fold 0.5 mm from the driving fold: {e}");
    Model::solve(&design(&[([20., 90.], [50., 120.])])).expect("a symmetric box folds (middle on the driving fold)");
}

#[test]
fn a_side_meeting_a_fold_at_45_degrees_passes_wherever_its_edges_end() {
    // The left side crosses the master fold at (60, 105) at 45°, with a corner-free vertex on
    // it 1.2 mm past the crossing: the edge beyond that vertex comes 0.85 mm from the master
    // fold without sharing an end with it, and its end is 1.2 mm from the fold's along the
    // cut, so `linked` alone refused it.
    let v = 60.0 - 1.2 / 2f64.sqrt();
    let mut d = Design::new(148.0, 210.0);
    d.features
        .push(FeatureSpec::Polygon { points: vec![[40., 85.], [100., 85.], [100., 125.], [80., 125.], [v, 45.0 + v]] });
    let m = Model::solve(&d).unwrap_or_else(|e| panic!("a 45° crossing folds: {e}"));
    let g = &m.graph;
    let lengths: Vec<f64> = g.edges.iter().map(|e| e.seg.arclen(1e-4)).collect();
    let at = |p: Point, q: Point| (p - q).hypot() < 1e-6;
    // The side's edge from the extra vertex up (to the middle fold's crossing).
    let vp = Point::new(v, 45.0 + v);
    let side = (0..g.edges.len())
        .find(|&e| {
            matches!(g.edges[e].tag.kind, EdgeKind::Cut) && {
                let s = g.edges[e].seg;
                (at(s.start(), vp) && s.end().y < vp.y - 0.5) || (at(s.end(), vp) && s.start().y < vp.y - 0.5)
            }
        })
        .expect("the side's edge above the extra vertex");
    let fold = (0..g.edges.len())
        .find(|&e| {
            g.edges[e].tag.kind == EdgeKind::Fold(crate::sketch::MASTER_FOLD)
                && g.edges[e].seg.bounding_box().x1 <= 60.0 + 1e-6
        })
        .expect("the master fold left of the shape");
    let dist = geom::distance(&g.edges[side].seg, &g.edges[fold].seg);
    assert!(dist < MIN_EDGE - 0.1, "the side comes {dist:.2} mm from the fold");
    assert!(!linked(g, side, fold, MIN_EDGE, &lengths), "their ends are more than the clearance apart");
    assert!(wedge(g, side, fold, MIN_EDGE, &lengths), "but they close in on their junction at 45°");
    for theta in CHECK_ANGLES {
        let found = crate::check::invariants(&m, theta);
        assert!(found.is_empty(), "at {theta}°: {found:?}");
    }
    // Two boxes' sides 0.5 mm apart are no wedge: still refused.
    let e = Model::solve(&design(&[([20., 80.], [50., 130.]), ([50.5, 80.], [80., 130.])])).unwrap_err();
    assert!(gap_of(&e).is_some_and(|g| (g - 0.5).abs() < 1e-9), "{e}");
}

#[test]
fn a_clearance_refusal_gives_the_two_closest_points_and_plain_words() {
    // Two holes in the backdrop, side by side 0.8 mm apart: hole 1's left cut (x = 40.8)
    // comes 0.8 mm from hole 0's right cut (x = 40), along y 20..40.
    let d = design(&[([20., 20.], [40., 40.]), ([40.8, 25.], [60., 40.])]);
    let e = Model::solve(&d).unwrap_err();
    assert!(matches!(e.reason, Reason::Clearance { gap, .. } if (gap - 0.8).abs() < 1e-9), "a clearance refusal: {e}");
    assert_eq!(e.at.len(), 2, "both places: {e:?}");
    let (p, q) = (e.at[0], e.at[1]);
    assert!(((p - q).hypot() - 0.8).abs() < 1e-6, "the places are the gap apart: {p:?} {q:?}");
    assert!(
        (p.x - 40.8).abs() < 1e-9 && (q.x - 40.0).abs() < 1e-9,
        "on the newer hole's cut, then the older's: {p:?} {q:?}"
    );
    assert!(
        (25.0 - 1e-9..=40.0 + 1e-9).contains(&p.y) && (p.y - q.y).abs() < 1e-9,
        "across the gap where both cuts run: {p:?} {q:?}"
    );
    assert_eq!(e.plain_words(), "these two cuts are 0.80 mm apart; paper needs 1 mm", "{e:?}");
    assert!(!e.plain_words().contains("feature"), "no internal numbers: {}", e.plain_words());
    // A curve: the places are still the closest points, the reported gap apart.
    let mut d = design(&[([20., 20.], [40., 40.])]);
    let circle: Vec<[f64; 2]> = (0..48)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 48.0;
            [48.7 + 8.0 * a.cos(), 30.0 + 8.0 * a.sin()]
        })
        .collect();
    d.features.push(FeatureSpec::Freeform { points: circle });
    let e = Model::solve(&d).unwrap_err();
    let Reason::Clearance { gap, .. } = e.reason else { panic!("a clearance refusal of the round hole: {e}") };
    let gap = (gap * 100.0).round() / 100.0;
    assert!(gap > 0.0 && gap < 1.0, "a clearance refusal of the round hole: {e}");
    assert_eq!(e.at.len(), 2, "{e:?}");
    let apart = (e.at[0] - e.at[1]).hypot();
    assert!(
        (apart - gap).abs() <= 0.005 + 1e-9,
        "the places are {apart:.4} mm apart, the refusal says {gap} mm: {e:?}"
    );
    // The gap the check measured, unrounded: the least distance between the circle's cuts and the box's.
    let g = build_graph(&Sketch::from_design(&d).expect("both features solve"));
    let cuts = |f: usize| {
        g.edges.iter().filter(move |x| x.tag == EdgeTag { kind: EdgeKind::Cut, owner: Some(f) }).map(|x| x.seg)
    };
    let least = cuts(1).flat_map(|a| cuts(0).map(move |b| geom::distance(&a, &b))).fold(f64::INFINITY, f64::min);
    assert!((apart - least).abs() < 1e-6, "the places are {apart} mm apart, the check's gap is {least} mm");
    assert!(
        (e.at[1].x - 40.0).abs() < 1e-9 && e.at[0].x > 40.0 && e.at[0].x < 41.0,
        "on the circle, then on the box's cut: {:?}",
        e.at
    );
    // Computed the way the check measures: exactly the distance it compares.
    let (a, b) =
        (PathSeg::Line(Line::new((40.5, 0.0), (40.5, 10.0))), PathSeg::Line(Line::new((41.0, 12.0), (45.0, 10.5))));
    let (p, q) = geom::closest_points(&a, &b);
    assert!(((p - q).hypot() - geom::distance(&a, &b)).abs() < 1e-9, "{p:?} {q:?}");
}

#[test]
fn a_short_piece_refusal_gives_the_pieces_ends() {
    // Boxes 0.5 mm apart across the master fold: the fold's piece between them is 0.5 mm.
    let e = Model::solve(&design(&[([20., 80.], [50., 130.]), ([50.5, 80.], [80., 130.])])).unwrap_err();
    assert!(
        matches!(e.reason, Reason::ShortPiece { edge: crate::refusal::EdgeName::Fold { owner: None }, length } if (length - 0.5).abs() < 1e-9),
        "a short piece of the master card's fold: {e}"
    );
    assert!(e.to_string().contains("a piece of a fold of the master card only 0.50 mm long"), "{e}");
    let mut ends = e.at.clone();
    ends.sort_by(|a, b| a.x.total_cmp(&b.x));
    assert_eq!(ends.len(), 2, "both ends: {e:?}");
    for (got, want) in ends.iter().zip([Point::new(50.0, 105.0), Point::new(50.5, 105.0)]) {
        assert!((*got - want).hypot() < 1e-9, "the piece's ends are {ends:?}, want (50, 105) and (50.5, 105)");
    }
    assert_eq!(e.plain_words(), "this piece of the card's middle fold is only 0.50 mm long; paper needs 1 mm", "{e:?}");
}

#[test]
fn a_mirror_twins_refusal_keeps_its_places() {
    // Hole 0 (x 70..73.6) and its twin (x 74.4..78) are 0.8 mm apart across the centre line.
    let mut d = design(&[([70., 20.], [73.6, 40.])]);
    d.set_options(0, crate::design::FeatureOptions { mirror: true, ..Default::default() });
    let e = Model::solve(&d).unwrap_err();
    assert!(e.twin && gap_of(&e).is_some_and(|g| (g - 0.8).abs() < 1e-9), "the twin is refused: {e}");
    assert_eq!(e.feature, 0, "named by the design's number: {e}");
    assert!(
        matches!(e.reason, Reason::Clearance { mine: crate::refusal::EdgeName::Cut { owner: Some(m) }, other: crate::refusal::EdgeName::Cut { owner: Some(o) }, .. }
            if m == FeatureRef { index: 0, twin: true } && o == FeatureRef::new(0)),
        "the twin's cut and the hole's, by reference: {e:?}"
    );
    assert_eq!(e.at.len(), 2, "{e:?}");
    let xs = [e.at[0].x, e.at[1].x];
    assert!(
        (xs[0] - 74.4).abs() < 1e-9 && (xs[1] - 73.6).abs() < 1e-9,
        "the twin's cut, then the hole's, in design mm: {xs:?}"
    );
    assert!(e.plain_words().starts_with("these two cuts are 0.80 mm apart"), "{e:?}");
}

/// The gap of a clearance refusal, or the length of a short piece (mm).
fn gap_of(e: &Refusal) -> Option<f64> {
    match e.reason {
        Reason::Clearance { gap, .. } => Some(gap),
        Reason::ShortPiece { length, .. } => Some(length),
        _ => None,
    }
}

#[test]
fn refusals_without_a_known_place_have_none() {
    // The card without a backdrop has no one spot.
    let e = Refusal::new(0, "card", Reason::NoBackdrop);
    assert!(e.at.is_empty(), "no place: {e:?}");
    assert_eq!(e.plain_words(), "the card has no separate backdrop and base", "the reason is the words shown");
    // Box 1 overlaps box 0 at other heights: a plane check, placed on the plane or fold it found.
    let e = Model::solve(&design(&[([20., 80.], [50., 130.]), ([40., 90.], [80., 120.])])).unwrap_err();
    assert_eq!(e.feature, 1, "{e}");
    for p in &e.at {
        assert!((20.0..=80.0).contains(&p.x) && (80.0..=130.0).contains(&p.y), "its place is on the boxes: {e:?}");
    }
}
