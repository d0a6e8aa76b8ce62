use super::*;
use crate::design::{Design, FeatureSpec};

#[test]
fn a_dragged_fold_shorter_than_a_hinge_is_among_the_warnings() {
    let house = FeatureSpec::Polygon { points: vec![[44., 130.], [104., 130.], [104., 85.], [74., 60.], [44., 85.]] };
    let mut d = Design::new(148.0, 210.0);
    d.features.push(house);
    let m = crate::Model::solve(&d).expect("the house folds");
    assert!(warnings(&m).is_empty(), "its own hinges hold: {:?}", warnings(&m));
    // The top fold dragged to where the roof is 4.8 mm wide.
    d.set_options(0, crate::design::FeatureOptions { top_fold: Some(62.0), ..Default::default() });
    let m = crate::Model::solve(&d).expect("a short dragged fold is no refusal");
    let w = warnings(&m);
    assert_eq!(w.len(), 1, "one warning: {w:?}");
    assert!(w[0].contains("feature 0 (polygon)") && w[0].contains("top fold") && w[0].contains("4.8 mm"), "{w:?}");
}

#[test]
fn the_box_guide_is_where_the_safe_area_check_starts_to_warn() {
    // The card's fold is at 105; a box from 60 (a = 45) may reach down to 105 + 60 = 165.
    let (lowest_bottom, highest_top) = box_safe_limits(210.0, 60.0, 150.0).expect("spans the fold");
    assert!((lowest_bottom - 165.0).abs() < 1e-9 && (highest_top - 45.0).abs() < 1e-9, "{lowest_bottom} {highest_top}");
    for (bottom, sticks) in [(lowest_bottom - 0.5, false), (lowest_bottom + 0.5, true)] {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [40., 60.], to: [80., bottom] });
        let m = Model::solve(&d).expect("folds");
        assert_eq!(
            !safe_area(&m).is_empty(),
            sticks,
            "bottom at {bottom}: the guide at {lowest_bottom} agrees with the check {:?}",
            safe_area(&m)
        );
    }
    assert_eq!(box_safe_limits(210.0, 20.0, 60.0), None, "a box above the fold (a hole) has no guide");
}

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

fn boxes(list: &[([f64; 2], [f64; 2])]) -> Model {
    let mut d = Design::new(148.0, 210.0);
    for (a, b) in list {
        d.features.push(FeatureSpec::Box { from: *a, to: *b });
    }
    Model::solve(&d).expect("test design folds")
}

#[test]
fn profiles_by_name_and_never_below_what_the_solver_allows_for_hand() {
    assert_eq!(profile("hand").unwrap().name, "hand");
    assert_eq!(profile(" LASER ").unwrap().name, "laser", "case and spaces do not matter");
    assert!(profile("waterjet").is_none());
    assert_eq!(profile_names(), "hand, laser, plotter");
    assert_eq!(PROFILES[0].name, ProfileName::default().name(), "the first profile is the default");
    assert_eq!(PROFILES.len(), ProfileName::ALL.len(), "a name for every profile");
    for k in ProfileName::ALL {
        assert_eq!(k.limits().name, k.name(), "{k:?}'s limits are its entry of PROFILES");
        assert_eq!(profile(&k.name().to_uppercase()), Some(k.limits()), "{k:?} by name, in any case");
    }
    for p in &PROFILES {
        assert!(p.min_edge > 0.0 && p.cut_fold > 0.0 && p.cut_cut > 0.0 && p.kerf > 0.0 && p.thickness > 0.0, "{p:?}");
    }
    let laser = profile("laser").unwrap();
    assert_eq!((laser.kerf, laser.min_edge, laser.cut_cut, laser.cut_fold), (0.08, 0.5, 1.0, 0.5));
}

#[test]
fn boxes_1_5_mm_apart_violate_hand_but_not_laser_or_plotter() {
    // Solver limit 1 mm: accepted. Hand wants 2 mm between a cut and a fold, laser 0.5.
    let m = boxes(&[([20., 80.], [50., 130.]), ([51.5, 80.], [80., 130.])]);
    let hand = violations(&m, profile("hand").unwrap());
    let cf: Vec<&Violation> = hand.iter().filter(|v| v.check == Check::CutFold).collect();
    assert!(!cf.is_empty(), "each box's folds run 1.5 mm from the other's side cut: {hand:?}");
    assert!(cf.iter().all(|v| v.feature == Some(1) && v.kind == "box" && (v.measured - 1.5).abs() < 1e-9), "{cf:?}");
    let line = cf[0].line(profile("hand").unwrap());
    assert!(line.starts_with("profile hand: feature 1 (box): a "), "{line}");
    assert!(
        line.contains(" comes 1.50 mm from a ") && line.contains("; the limit is 2 mm (cut to fold) for knife"),
        "{line}"
    );
    let texts: Vec<&String> = hand.iter().map(|v| &v.what).collect();
    let mut unique = texts.clone();
    unique.dedup();
    assert_eq!(texts, unique, "no line twice");
    assert_eq!(violations(&m, profile("plotter").unwrap()), vec![], "plotter: 1 mm cut to fold and 1.5 mm edges, met");
    assert_eq!(violations(&m, profile("laser").unwrap()), vec![], "laser makes 1.5 mm");
}

#[test]
fn cuts_close_to_cuts_and_to_the_sheet_edge_are_cut_cut_violations() {
    // Two holes 1.5 mm apart, the first 1.2 mm from the sheet's left edge.
    let m = boxes(&[([1.2, 20.], [30., 40.]), ([31.5, 20.], [60., 40.])]);
    let v = violations(&m, profile("hand").unwrap());
    assert!(v.iter().all(|v| v.check == Check::CutCut), "{v:?}");
    let between: Vec<&Violation> = v.iter().filter(|v| v.feature == Some(1)).collect();
    assert_eq!(between.len(), 1, "{v:?}");
    assert!(
        (between[0].measured - 1.5).abs() < 1e-9
            && between[0].what == "a cut of feature 1 comes 1.50 mm from a cut of feature 0",
        "{between:?}"
    );
    let edge: Vec<&Violation> = v.iter().filter(|v| v.feature == Some(0)).collect();
    assert_eq!(edge.len(), 1, "{v:?}");
    assert!((edge[0].measured - 1.2).abs() < 1e-9 && edge[0].what.ends_with("from the sheet's edge"), "{edge:?}");
    assert!(edge[0].line(profile("hand").unwrap()).contains("(cut to cut)"));
    let laser = violations(&m, profile("laser").unwrap());
    assert!(laser.is_empty(), "laser: 1 mm between cuts: {laser:?}");
    let plotter = violations(&m, profile("plotter").unwrap());
    assert_eq!(plotter.len(), 2, "plotter: 2 mm between cuts: {plotter:?}");
}

#[test]
fn a_cut_near_a_fold_it_does_not_meet_is_a_cut_fold_violation() {
    // A hole whose bottom cut runs 1.5 mm above the master fold (y = 105).
    let m = boxes(&[([20., 80.], [50., 103.5])]);
    let v = violations(&m, profile("hand").unwrap());
    let cf: Vec<&Violation> = v.iter().filter(|v| v.check == Check::CutFold).collect();
    assert!(!cf.is_empty(), "{v:?}");
    assert!(cf.iter().all(|v| (v.measured - 1.5).abs() < 1e-9 && v.limit == 2.0 && v.feature == Some(0)), "{cf:?}");
    assert!(cf[0].what.contains("valley fold of the master card"), "{}", cf[0].what);
    assert!(v.iter().all(|v| v.check == Check::CutFold), "nothing else: {v:?}");
    assert_eq!(violations(&m, profile("laser").unwrap()), vec![]);
}

#[test]
fn a_short_piece_between_junctions_is_a_short_edge_violation() {
    // Two boxes 1.5 mm apart leave a 1.5 mm piece of the master fold between their side
    // cuts, each end a junction.
    let m = boxes(&[([20., 80.], [50., 130.]), ([51.5, 80.], [80., 130.])]);
    let v = violations(&m, profile("hand").unwrap());
    let short: Vec<&Violation> = v.iter().filter(|v| v.check == Check::ShortEdge).collect();
    assert_eq!(short.len(), 1, "{v:?}");
    assert!((short[0].measured - 1.5).abs() < 1e-6 && short[0].limit == 2.0, "{short:?}");
    assert!(short[0].what.contains("valley fold of the master card"), "{}", short[0].what);
    assert_eq!(short[0].feature, Some(1), "blamed on the later box");
    let plotter = violations(&m, profile("plotter").unwrap());
    assert!(!plotter.iter().any(|v| v.check == Check::ShortEdge), "1.5 mm is exactly the plotter's limit: {plotter:?}");
}

#[test]
fn every_profile_takes_a_design_at_its_limit_and_refuses_one_just_under_it() {
    for p in &PROFILES {
        // Two holes `gap` apart (cut to cut), and a hole whose bottom runs `gap` above the
        // card's fold (cut to fold). Under the solver's own 1 mm the solver refuses first.
        let cases: [(Check, f64, fn(f64) -> Vec<([f64; 2], [f64; 2])>); 2] = [
            (Check::CutCut, p.cut_cut, |g| vec![([20., 20.], [40., 40.]), ([40. + g, 20.], [60., 40.])]),
            (Check::CutFold, p.cut_fold, |g| vec![([20., 80.], [50., 105. - g])]),
        ];
        for (check, limit, design) in cases {
            let at = Model::solve(&{
                let mut d = Design::new(148.0, 210.0);
                d.features.extend(design(limit).into_iter().map(|(from, to)| FeatureSpec::Box { from, to }));
                d
            });
            if let Ok(m) = &at {
                assert!(
                    !violations(m, p).iter().any(|v| v.check == check),
                    "{}: {check:?} exactly at {limit} mm passes: {:?}",
                    p.name,
                    violations(m, p)
                );
            } else {
                assert!(
                    limit < crate::geom::MIN_EDGE,
                    "{}: only a limit under the solver's 1 mm may be refused by the solver",
                    p.name
                );
            }
            let mut d = Design::new(148.0, 210.0);
            d.features.extend(design(limit - 0.05).into_iter().map(|(from, to)| FeatureSpec::Box { from, to }));
            match Model::solve(&d) {
                Ok(m) => assert!(
                    violations(&m, p).iter().any(|v| v.check == check && (v.measured - (limit - 0.05)).abs() < 1e-6),
                    "{}: {check:?} 0.05 mm under {limit} mm is reported: {:?}",
                    p.name,
                    violations(&m, p)
                ),
                Err(r) => assert!(
                    limit - 0.05 < crate::geom::MIN_EDGE,
                    "{}: refused by the solver only under 1 mm: {r}",
                    p.name
                ),
            }
        }
    }
}

#[test]
fn a_roomy_design_has_no_violations_in_any_profile() {
    let m = boxes(&[([44., 80.], [104., 130.])]);
    for p in &PROFILES {
        assert_eq!(violations(&m, p), vec![], "{}", p.name);
    }
}

/// Checks a pattern drawn along `len`: at least `d` per dash, `g` per gap, and the last
/// dash ends at the fold's end and is whole (a full dash of the pattern).
fn assert_fits(array: &[f64], len: f64, d: f64, g: f64, what: &str) {
    let (ds, gs) = drawn(array, len);
    assert_eq!(ds.len(), gs.len() + 1, "{what}: starts and ends with a dash: {ds:?} {gs:?}");
    assert!(ds.iter().all(|&x| x >= d - 1e-9), "{what}: no dash under {d}: {ds:?}");
    assert!(gs.iter().all(|&x| x >= g - 1e-9), "{what}: no gap under {g}: {gs:?}");
    let total: f64 = ds.iter().chain(&gs).sum();
    assert!((total - len).abs() < 1e-9, "{what}: fills the fold: {total} vs {len}");
    let last = *ds.last().unwrap();
    if array[0] <= len {
        assert!(
            (last - array[0]).abs() < 1e-9 || ds.len() == 1,
            "{what}: the last dash is a whole long dash: {last} vs {}",
            array[0]
        );
    }
}

#[test]
fn dash_arithmetic() {
    // Mountain, d = 1, g = 0.5: unit 2 + 0.5. 10 mm: n = floor(10.5 / 2.5) = 4 dashes,
    // 4·2 + 3·0.5 = 9.5, stretched by 10/9.5.
    let a = dashes(10.0, 1.0, 0.5, Sense::Mountain).unwrap();
    let s = 10.0 / 9.5;
    assert!((a[0] - 2.0 * s).abs() < 1e-12 && (a[1] - 0.5 * s).abs() < 1e-12, "{a:?}");
    assert_fits(&a, 10.0, 1.0, 0.5, "mountain 10");
    assert_eq!(drawn(&a, 10.0).0.len(), 4);
    // Exactly fitting: 4·2 + 3·0.5 = 9.5 is not stretched.
    assert_eq!(dashes(9.5, 1.0, 0.5, Sense::Mountain).unwrap(), vec![2.0, 0.5]);
    // Valley, d = 1, g = 0.5: 3 + 0.5 + 1 + 0.5 per repeat; 10 mm: n = floor(12 / 5) = 2
    // long dashes, one short: 2·3 + 1·2 = 8, stretched by 10/8.
    let v = dashes(10.0, 1.0, 0.5, Sense::Valley).unwrap();
    assert!((v[0] - 3.75).abs() < 1e-12 && (v[2] - 1.25).abs() < 1e-12 && (v[1] - 0.625).abs() < 1e-12, "{v:?}");
    assert_fits(&v, 10.0, 1.0, 0.5, "valley 10");
    assert_eq!(drawn(&v, 10.0).0, vec![3.75, 1.25, 3.75]);
    // Too short for a gap: one dash; shorter than a dash: none.
    assert_eq!(dashes(1.5, 1.0, 0.5, Sense::Mountain).unwrap()[0], 1.5);
    assert_eq!(drawn(&dashes(2.9, 1.0, 0.5, Sense::Valley).unwrap(), 2.9).0, vec![2.9]);
    assert_eq!(dashes(0.9, 1.0, 0.5, Sense::Mountain), None);
    assert_eq!(dashes(f64::NAN, 1.0, 0.5, Sense::Valley), None);
    assert_eq!(dashes(5.0, 1.0, 0.0, Sense::Valley), None, "a zero gap is no pattern");
    // Every length and profile: fits, no dash or gap too small.
    for p in &PROFILES {
        for i in 0..400 {
            let len = p.min_edge + i as f64 * 0.37;
            for sense in [Sense::Mountain, Sense::Valley] {
                let a = fold_dashes(len, p, sense).unwrap();
                assert_fits(&a, len, p.min_edge, min_gap(p), &format!("{} {sense:?} {len}", p.name));
                // Mountain and valley are told apart by the number of entries.
                assert_eq!(a.len(), if sense == Sense::Mountain { 2 } else { 4 });
            }
        }
    }
}

#[test]
fn gaps_are_kerfs_wide() {
    assert!((min_gap(profile("laser").unwrap()) - 0.4).abs() < 1e-12, "5 × 0.08 mm");
    for p in &PROFILES {
        assert!(min_gap(p) > 2.0 * p.kerf, "{}: a gap survives the kerf at both dash ends", p.name);
    }
}

#[test]
fn folds_stop_short_of_cuts_but_not_of_the_sheet_edge() {
    let m = boxes(&[([44., 80.], [104., 130.])]);
    let laser = profile("laser").unwrap();
    let mut seen = 0;
    for (e, edge) in m.graph.edges.iter().enumerate() {
        let Some(Line::Mountain | Line::Valley) = line_of(&m, e) else { continue };
        let full = length(&edge.seg);
        let piece = fold_piece(&m, e, laser);
        let (a, b) = ends(&edge.seg);
        let y = a.y;
        if (y - 105.0).abs() < 1e-9 && (a.x == 0.0 || b.x == 0.0 || a.x == 148.0 || b.x == 148.0) {
            // The master fold from the sheet's edge to the box's side cut: one end shortened.
            assert!((length(&piece) - (full - 0.5)).abs() < 1e-6, "{full} → {}", length(&piece));
            let (p0, p1) = ends(&piece);
            assert!(p0.x.min(p1.x) == 0.0 || p0.x.max(p1.x) == 148.0, "still reaches the sheet's edge");
        } else {
            // The box's own folds run from side cut to side cut.
            assert!((length(&piece) - (full - 1.0)).abs() < 1e-6, "fold at {y}: {full} → {}", length(&piece));
        }
        seen += 1;
    }
    assert_eq!(seen, 5, "three box folds and two pieces of the master fold");
    let l = kurbo::Line::new((0.0, 0.0), (1.2, 0.0));
    assert!(shorten(&PathSeg::Line(l), true, true, 0.5, 0.5).is_none(), "0.2 mm would be left");
}

#[test]
fn presets_convert_inches_and_open_to_twice_the_height() {
    assert_eq!(preset("a6"), Some(Card { width: 105.0, height: 296.0 }));
    assert_eq!(preset("A5"), Some(Card { width: 148.0, height: 420.0 }));
    assert_eq!(preset("a4"), Some(Card { width: 210.0, height: 594.0 }));
    let a2 = preset("us-a2").unwrap();
    assert!(
        (a2.width - 107.95).abs() < 1e-9 && (a2.height - 279.4).abs() < 1e-9,
        "4.25 × 25.4, 2 × 5.5 × 25.4: {a2:?}"
    );
    let c = preset("5x7").unwrap();
    assert!((c.width - 127.0).abs() < 1e-9 && (c.height - 355.6).abs() < 1e-9, "{c:?}");
    assert_eq!(preset("square-150"), Some(Card { width: 150.0, height: 300.0 }));
    assert_eq!(preset("letter"), None);
    for p in &PRESETS {
        let d = Design::new(p.card().width, p.card().height);
        d.validate().expect("a preset is a valid card");
        Model::solve(&d).unwrap_or_else(|e| panic!("{}: an empty preset card folds: {e}", p.name));
    }
}
