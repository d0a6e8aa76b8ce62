//! Property tests: random sequences of features never panic, and every accepted design passes
//! the invariant check at every checked angle.

use crate::check;
use crate::design::{Design, FeatureSpec};
use crate::model::{CHECK_ANGLES, Model};
use crate::testing::{HandPolygon, HandShape, Rng, hand_polygon, hand_stroke};
use proptest::prelude::*;

fn corner() -> impl Strategy<Value = [f64; 2]> {
    // A little past the sheet on every side, so refusals get exercised too.
    (-10.0f64..160.0, -10.0f64..220.0).prop_map(|(x, y)| [x, y])
}

fn boxes() -> impl Strategy<Value = Vec<([f64; 2], [f64; 2])>> {
    prop::collection::vec((corner(), corner()), 1..12)
}

/// Add features one by one as a user would: a refused one leaves the design unchanged.
fn build(specs: impl IntoIterator<Item = FeatureSpec>) -> (Design, Model) {
    let mut d = Design::new(148.0, 210.0);
    let mut m = Model::solve(&d).expect("an empty card folds");
    for spec in specs {
        d.features.push(spec);
        match Model::solve(&d) {
            Ok(next) => m = next,
            Err(e) => {
                assert_eq!(e.feature, d.features.len() - 1, "a refusal names the new feature: {e}");
                d.features.pop();
            }
        }
    }
    (d, m)
}

fn star(cx: f64, cy: f64, radii: &[f64]) -> Vec<[f64; 2]> {
    let n = radii.len();
    radii
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [cx + r * a.cos(), cy + r * a.sin()]
        })
        .collect()
}

fn feature() -> impl Strategy<Value = FeatureSpec> {
    prop_oneof![
        (corner(), corner()).prop_map(|(from, to)| FeatureSpec::Box { from, to }),
        (corner(), prop::collection::vec(3.0f64..40.0, 3..8))
            .prop_map(|(c, radii)| FeatureSpec::Polygon { points: star(c[0], c[1], &radii) }),
        (corner(), 4.0f64..35.0, prop::collection::vec(0.8f64..1.2, 12..60)).prop_map(|(c, r, wobble)| {
            let radii: Vec<f64> = wobble.iter().map(|w| r * w).collect();
            FeatureSpec::Freeform { points: star(c[0], c[1], &radii) }
        }),
        (corner(), corner(), corner()).prop_map(|(a, b, p)| FeatureSpec::Vfold { cut: vec![a, b], point: p }),
        // V-folds across the master fold, so that many are accepted.
        (10.0f64..138.0, 40.0f64..100.0, 10.0f64..138.0, 110.0f64..170.0, 5.0f64..143.0)
            .prop_map(|(x0, y0, x1, y1, px)| FeatureSpec::Vfold { cut: vec![[x0, y0], [x1, y1]], point: [px, 105.0] }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_boxes_never_panic_and_accepted_designs_fold(list in boxes()) {
        let (d, m) = build(list.into_iter().map(|(from, to)| FeatureSpec::Box { from, to }));
        prop_assert_eq!(m.features().len(), d.features.len());
        for theta in CHECK_ANGLES {
            let v = check::invariants(&m, theta);
            prop_assert!(v.is_empty(), "{} features at {}°: {:?}\n{}", d.features.len(), theta, v, d.to_json());
        }
    }

    #[test]
    fn random_mixed_features_never_panic_and_accepted_designs_fold(list in prop::collection::vec(feature(), 1..10)) {
        let (d, m) = build(list);
        if std::env::var("FOLDLINGS_STATS").is_ok() {
            let kinds: Vec<&str> = d.features.iter().map(|f| f.kind_name()).collect();
            eprintln!("accepted: {kinds:?}");
        }
        for theta in CHECK_ANGLES {
            let v = check::invariants(&m, theta);
            prop_assert!(v.is_empty(), "{} features at {}°: {:?}\n{}", d.features.len(), theta, v, d.to_json());
        }
    }

    #[test]
    fn nested_random_boxes_fold(insets in prop::collection::vec((1.2f64..8.0, 1.2f64..8.0, 1.2f64..8.0, 1.2f64..8.0), 1..6)) {
        // Boxes inside boxes, each spanning its parent's middle fold when it can.
        let mut specs = vec![];
        let (mut x0, mut x1, mut y0, mut y1) = (10.0, 138.0, 30.0, 180.0);
        let mut yd = 105.0;
        for (l, r, t, b) in insets {
            let ym = y0 + (y1 - yd);
            let (nx0, nx1) = (x0 + l, x1 - r);
            let (ny0, ny1) = (y0 + t, y1 - b);
            if nx1 - nx0 < 2.0 || ny0 >= ym || ny1 <= ym {
                break;
            }
            specs.push(FeatureSpec::Box { from: [nx0, ny0], to: [nx1, ny1] });
            (x0, x1, y0, y1, yd) = (nx0, nx1, ny0, ny1, ym);
        }
        let first = FeatureSpec::Box { from: [10.0, 30.0], to: [138.0, 180.0] };
        let (_, m) = build(std::iter::once(first).chain(specs));
        for theta in CHECK_ANGLES {
            let v = check::invariants(&m, theta);
            prop_assert!(v.is_empty(), "at {}°: {:?}", theta, v);
        }
    }

    #[test]
    fn accepted_hand_drawn_strokes_fold_and_refusals_name_them(seed in any::<u64>(), kind in 0usize..6, tremor in 0.0f64..0.5) {
        let mut rng = Rng::new(seed);
        let points = hand_stroke(&mut rng, HandShape::ALL[kind], 148.0, 210.0, tremor);
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Freeform { points });
        match Model::solve(&d) {
            Ok(m) => {
                for theta in CHECK_ANGLES {
                    let v = check::invariants(&m, theta);
                    prop_assert!(v.is_empty(), "at {}°: {:?}\n{}", theta, v, d.to_json());
                }
                let f = &m.features()[0];
                prop_assert!(!f.hole && f.folds.len() == 3, "a stroke across the fold is a pop-up\n{}", d.to_json());
            }
            Err(e) => {
                prop_assert!(e.feature == 0 && !e.plain_words().is_empty(), "a refusal names the stroke: {}", e);
                // Edges too close together or a piece too short: it says where, two places on
                // the sheet less than the clearance apart.
                if matches!(e.reason, crate::refusal::Reason::Clearance { .. } | crate::refusal::Reason::ShortPiece { .. }) {
                    let on_sheet = e.at.iter().all(|p| (0.0..=148.0).contains(&p.x) && (0.0..=210.0).contains(&p.y));
                    prop_assert!(e.at.len() == 2 && on_sheet && (e.at[0] - e.at[1]).hypot() < 1.0, "a refusal names its places: {:?}", e);
                }
            }
        }
    }

    #[test]
    fn accepted_tapped_polygons_fold(seed in any::<u64>(), kind in 0usize..3, jitter in 0.0f64..0.5) {
        let mut rng = Rng::new(seed);
        let points = hand_polygon(&mut rng, HandPolygon::ALL[kind], 148.0, 210.0, jitter);
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Polygon { points });
        if let Ok(m) = Model::solve(&d) {
            for theta in CHECK_ANGLES {
                let v = check::invariants(&m, theta);
                prop_assert!(v.is_empty(), "at {}°: {:?}\n{}", theta, v, d.to_json());
            }
        }
    }

    #[test]
    fn hand_drawn_strokes_among_other_features_fold(seeds in prop::collection::vec((any::<u64>(), 0usize..6), 1..5), list in prop::collection::vec(feature(), 0..4)) {
        // Strokes drawn one after another (over each other, beside boxes and V-folds).
        let strokes = seeds.into_iter().map(|(seed, kind)| {
            let mut rng = Rng::new(seed);
            FeatureSpec::Freeform { points: hand_stroke(&mut rng, HandShape::ALL[kind], 148.0, 210.0, 0.3) }
        });
        let (d, m) = build(list.into_iter().chain(strokes));
        for theta in CHECK_ANGLES {
            let v = check::invariants(&m, theta);
            prop_assert!(v.is_empty(), "{} features at {}°: {:?}\n{}", d.features.len(), theta, v, d.to_json());
        }
    }
}
