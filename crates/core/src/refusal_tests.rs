use super::*;
use crate::design::{Design, FeatureOptions, FeatureSpec};
use crate::model::Model;

fn bx(a: [f64; 2], b: [f64; 2]) -> FeatureSpec {
    FeatureSpec::Box { from: a, to: b }
}

fn design(features: Vec<FeatureSpec>) -> Design {
    let mut d = Design::new(148.0, 210.0);
    d.features = features;
    d
}

/// Whether the plain words name a feature by its internal number ("feature 0 (", "hole 2").
fn internal_numbers(words: &str) -> bool {
    ["feature ", "hole "]
        .iter()
        .any(|w| words.match_indices(w).any(|(i, _)| words[i + w.len()..].starts_with(|c: char| c.is_ascii_digit())))
}

/// Every refusal kind with a place reports it, within 0.5 mm of the real spot (worked out by
/// hand from each design), and its plain words name no feature by number.
#[test]
fn each_refusal_with_a_place_reports_it_within_half_a_millimetre() {
    // (what, design, the reason's kind, the spots the places must be near)
    type Kind = fn(&Reason) -> bool;
    let cases: Vec<(&str, Design, Kind, Vec<[f64; 2]>)> = vec![
        (
            "two holes' cuts 0.8 mm apart",
            design(vec![bx([20., 20.], [40., 40.]), bx([40.8, 25.], [60., 40.])]),
            |r| matches!(r, Reason::Clearance { .. }),
            vec![[40.8, 25.], [40., 25.]],
        ),
        (
            "a piece of the master fold 0.5 mm long between two boxes",
            design(vec![bx([20., 80.], [50., 130.]), bx([50.5, 80.], [80., 130.])]),
            |r| matches!(r, Reason::ShortPiece { .. }),
            vec![[50., 105.], [50.5, 105.]],
        ),
        (
            "a box's top 0.3 mm below a fold at y = 50 (box 0's top)",
            design(vec![bx([20., 50.], [128., 150.]), bx([40., 50.3], [100., 120.])]),
            |r| matches!(r, Reason::NearFold { side: Side::Top, .. }),
            vec![[70., 50.3], [70., 50.]],
        ),
        (
            "a box across two folds at y = 95",
            design(vec![bx([30., 60.], [118., 140.]), bx([10., 60.], [25., 140.]), bx([20., 90.], [40., 100.])]),
            |r| matches!(r, Reason::SpansFolds { .. }),
            vec![[30., 95.], [30., 95.]],
        ),
        (
            "a box across a hole's side (x = 30)",
            design(vec![bx([10., 10.], [30., 30.]), bx([20., 20.], [40., 40.])]),
            |r| matches!(r, Reason::OverlapsHole { .. }),
            vec![[30., 20.]],
        ),
        (
            "a box over a whole hole (its corner at (10, 10))",
            design(vec![bx([10., 10.], [30., 30.]), bx([5., 5.], [50., 50.])]),
            |r| matches!(r, Reason::HidesFeature { .. }),
            vec![[10., 10.]],
        ),
        (
            "a box inside a hole (its corner at (15, 15))",
            design(vec![bx([10., 10.], [30., 30.]), bx([15., 15.], [20., 20.])]),
            |r| matches!(r, Reason::InsideHole { .. }),
            vec![[15., 15.]],
        ),
        (
            "a box past the sheet's right edge",
            design(vec![bx([140., 100.], [150., 110.])]),
            |r| matches!(r, Reason::OffSheet { .. }),
            vec![[150., 105.], [148., 105.]],
        ),
        (
            "a box 0.5 mm from the sheet's left edge",
            design(vec![bx([0.5, 100.], [20., 110.])]),
            |r| matches!(r, Reason::NearSheetEdge { .. }),
            vec![[0.5, 105.], [0., 105.]],
        ),
        (
            "a V-fold whose cut ends 0.5 mm from the fold",
            design(vec![FeatureSpec::Vfold { cut: vec![[74., 104.5], [74., 145.]], point: [34., 105.] }]),
            |r| matches!(r, Reason::VFold(crate::vfold::VFoldError::EndNearFold { .. })),
            vec![[74., 104.5]],
        ),
        (
            "a V-fold whose point is where its cut crosses the fold",
            design(vec![FeatureSpec::Vfold { cut: vec![[74., 65.], [74., 145.]], point: [74.5, 105.] }]),
            |r| matches!(r, Reason::VFold(crate::vfold::VFoldError::PointNearCrossing { .. })),
            vec![[74., 105.]],
        ),
        (
            "a V-fold swinging through a box (the box's and the V-fold's planes)",
            design(vec![
                bx([38., 40.], [54., 113.]),
                FeatureSpec::Vfold { cut: vec![[70., 40.], [137., 163.]], point: [58., 105.] },
            ]),
            |r| matches!(r, Reason::Collision { .. }),
            vec![],
        ),
    ];
    for (what, d, kind, spots) in cases {
        let e = match Model::solve(&d) {
            Err(e) => e,
            Ok(_) => panic!("{what}: refused"),
        };
        assert!(kind(&e.reason), "{what}: the kind of refusal: {e:?}");
        assert!(!e.at.is_empty(), "{what}: has a place: {e:?}");
        for p in &e.at {
            assert!(
                (0.0..=148.0).contains(&p.x) && (0.0..=210.0).contains(&p.y)
                    || matches!(e.reason, Reason::OffSheet { .. }),
                "{what}: on the sheet: {p:?}"
            );
        }
        if spots.is_empty() {
            // A collision's places are on its two planes: inside the features' outlines.
            let m =
                crate::model::Model::without_collision_check(crate::sketch::Sketch::from_design(&d).expect("solves"))
                    .expect("folds but for the collision");
            for p in &e.at {
                let inside = m.features().iter().any(|f| f.bbox.contains(*p));
                assert!(inside, "{what}: a place on one of the colliding features: {p:?} ({e:?})");
            }
            assert_eq!(e.at.len(), 2, "{what}: both planes: {e:?}");
        } else {
            assert_eq!(e.at.len(), spots.len(), "{what}: as many places as spots: {e:?}");
            for (p, s) in e.at.iter().zip(&spots) {
                let off = (*p - Point::new(s[0], s[1])).hypot();
                // Clearance places run along the gap: only the cross-gap coordinate is fixed.
                let off = if matches!(e.reason, Reason::Clearance { .. }) { (p.x - s[0]).abs() } else { off };
                assert!(off <= 0.5, "{what}: a place {off:.3} mm from ({}, {}): {e:?}", s[0], s[1]);
            }
        }
        let words = e.plain_words();
        assert!(!internal_numbers(&words), "{what}: no internal numbers in {words:?}");
    }
}

/// The plain words of every kind of reason name no feature by number; the check's line does.
#[test]
fn plain_words_name_no_feature_by_number() {
    let f = FeatureRef { index: 3, twin: true };
    let edge = EdgeName::Cut { owner: Some(f) };
    let reasons = [
        Reason::OverlapsHole { hole: f },
        Reason::HidesFeature { other: f },
        Reason::InsideHole { hole: f },
        Reason::ShortPiece { edge, length: 0.5 },
        Reason::Clearance { mine: edge, other: EdgeName::Fold { owner: Some(FeatureRef::new(2)) }, gap: 0.8 },
        Reason::Collision { other: Some(PlaneName::Feature(f, "box")), theta: 45.0, crossing: 3.0 },
    ];
    for r in reasons {
        let mut refusal = Refusal::new(4, "box", r.clone());
        refusal.drawn_over = vec![FeatureRef::new(1)];
        let plain = refusal.plain_words();
        assert!(!internal_numbers(&plain), "plain words with a number: {plain:?}");
        let line = refusal.to_string();
        assert!(line.starts_with("feature 4 (box) refused: "), "{line}");
        assert!(
            line.contains("3's mirror twin") && line.contains("drawn over feature 1"),
            "the check's line names them: {line}"
        );
    }
    // The words people read, a few in full.
    let gap =
        Reason::Clearance { mine: EdgeName::Cut { owner: Some(f) }, other: EdgeName::Cut { owner: None }, gap: 0.8 };
    assert_eq!(gap.to_string(), "these two cuts are 0.80 mm apart; paper needs 1 mm");
    let near = Reason::NearFold { side: Side::Top, gap: 0.3, fold_y: 50.0 };
    assert_eq!(
        near.to_string(),
        "its top edge is 0.30 mm from a fold at y = 50.00; keep at least 1 mm away, or cross the fold"
    );
    let hole = Reason::OverlapsHole { hole: f };
    assert_eq!(hole.to_string(), "it overlaps a hole; draw it beside the hole (there is no paper in it to fold)");
}

#[test]
fn a_mirror_twins_refusal_names_the_twin_and_keeps_its_place() {
    // Hole 0 (x 70..73.6) and its twin (x 74.4..78) are 0.8 mm apart across the centre line.
    let mut d = design(vec![bx([70., 20.], [73.6, 40.])]);
    d.set_options(0, FeatureOptions { mirror: true, ..Default::default() });
    let e = Model::solve(&d).expect_err("the twin is 0.8 mm from its original");
    assert_eq!((e.feature, e.twin), (0, true), "{e:?}");
    assert!(e.to_string().starts_with("feature 0's mirror twin (box) refused: a cut of feature 0's mirror twin comes 0.80 mm from a cut of feature 0"), "{e}");
    assert_eq!(e.plain_words(), "these two cuts are 0.80 mm apart; paper needs 1 mm");
    assert!((e.at[0].x - 74.4).abs() < 0.5 && (e.at[1].x - 73.6).abs() < 0.5, "{:?}", e.at);
}
