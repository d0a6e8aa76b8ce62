//! Integration tests: the real `foldlings` binary on real files, checked by the project's
//! independent FOLD and SVG checkers (../shared/tools), and the core's invariant check on every
//! design built here.

use foldlings_core::check;
use foldlings_core::design::{Design, FeatureSpec};
use foldlings_core::model::{CHECK_ANGLES, Model};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_foldlings"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn tools() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools");
    p.join("foldcheck.py").exists().then_some(p)
}

fn write(dir: &Path, name: &str, contents: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, contents).expect("temp file");
    p
}

fn boxes(card: (f64, f64), list: &[([f64; 2], [f64; 2])]) -> Design {
    let mut d = Design::new(card.0, card.1);
    d.name = Some("test".into());
    for (a, b) in list {
        d.features.push(FeatureSpec::Box { from: *a, to: *b });
    }
    d
}

/// Every accepted design passes the invariant check at every checked angle.
fn assert_folds(name: &str, d: &Design) -> Model {
    let m = Model::solve(d).unwrap_or_else(|e| panic!("{name}: should fold, refused: {e}"));
    for theta in CHECK_ANGLES {
        let v = check::invariants(&m, theta);
        assert!(v.is_empty(), "{name} at {theta}°: {v:?}");
    }
    m
}

/// Export through the binary and run the independent checkers on the result.
fn export_and_check(dir: &Path, name: &str, d: &Design, angle: f64) {
    let design = write(dir, &format!("{name}.json"), &d.to_json());
    let svg = dir.join(format!("{name}.svg"));
    let fold = dir.join(format!("{name}.fold"));
    let fold_c = dir.join(format!("{name}.c.fold"));
    let a = angle.to_string();
    let o = run(&[
        "export",
        design.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--fold",
        fold.to_str().unwrap(),
        "--angle",
        &a,
    ]);
    assert!(o.status.success(), "{name}: export failed: {}", text(&o));
    let o = run(&[
        "export",
        design.to_str().unwrap(),
        "--fold",
        fold_c.to_str().unwrap(),
        "--angle",
        &a,
        "--fold-cuts",
        "cut",
    ]);
    assert!(o.status.success(), "{name}: export with C cuts failed: {}", text(&o));
    let Some(tools) = tools() else {
        eprintln!("../shared/tools not found: skipping the independent checkers");
        return;
    };
    let parallel = !d.features.iter().any(|f| matches!(f, FeatureSpec::Vfold { .. }));
    let mut args = vec![fold.to_str().unwrap().to_string(), "--angle".into(), a.clone()];
    if parallel {
        args.push("--parallel".into());
    }
    for f in [&fold, &fold_c] {
        args[0] = f.to_str().unwrap().to_string();
        let fc = Command::new("python3").arg(tools.join("foldcheck.py")).args(&args).output().expect("python3 runs");
        assert!(fc.status.success(), "{name} at {angle}° ({}): foldcheck: {}", f.display(), text(&fc));
    }
    // svgcheck compares the SVG's cut length with the FOLD's C edges: the file that has them.
    let sc = Command::new("python3")
        .arg(tools.join("svgcheck.py"))
        .args([svg.to_str().unwrap(), &d.card.width.to_string(), &d.card.height.to_string(), fold_c.to_str().unwrap()])
        .output()
        .expect("python3 runs");
    assert!(sc.status.success(), "{name}: svgcheck: {}", text(&sc));
}

fn design_json(features: &str) -> Design {
    Design::from_json(&format!(
        r#"{{"foldlings":1,"name":"test","card":{{"width":148,"height":210}},"features":{features}}}"#
    ))
    .expect("test design parses")
}

/// Stroke samples around an ellipse, as JSON.
fn circle(cx: f64, cy: f64, rx: f64, ry: f64, n: usize) -> String {
    let pts: Vec<String> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            format!("[{:.3},{:.3}]", cx + rx * a.cos(), cy + ry * a.sin())
        })
        .collect();
    format!("[{}]", pts.join(","))
}

fn designs() -> Vec<(&'static str, Design)> {
    let a5 = (148.0, 210.0);
    vec![
        ("empty", boxes(a5, &[])),
        ("single", boxes(a5, &[([44., 80.], [104., 130.])])),
        ("asymmetric", boxes(a5, &[([44., 60.], [104., 120.])])),
        ("reversed", boxes(a5, &[([104., 120.], [44., 60.])])),
        (
            "side_by_side",
            boxes(a5, &[([10., 80.], [40., 130.]), ([50., 70.], [90., 115.]), ([100., 95.], [138., 150.])]),
        ),
        ("nested3", boxes(a5, &[([20., 50.], [128., 150.]), ([35., 70.], [113., 110.]), ([50., 80.], [98., 96.])])),
        (
            "holes",
            boxes(
                a5,
                &[
                    ([10., 10.], [30., 30.]),
                    ([44., 80.], [104., 130.]),
                    ([60., 85.], [80., 95.]),
                    ([60., 140.], [80., 160.]),
                ],
            ),
        ),
        ("house", design_json(r#"[{"kind":"polygon","points":[[44,130],[104,130],[104,85],[74,60],[44,85]]}]"#)),
        (
            "house_dragged",
            design_json(
                r#"[{"kind":"polygon","points":[[44,130],[104,130],[104,85],[74,60],[44,85]],"top_fold":70,"bottom_fold":125}]"#,
            ),
        ),
        ("polygon", design_json(r#"[{"kind":"polygon","points":[[44,130],[104,130],[104,90],[74,70],[44,90]]}]"#)),
        ("diamond", design_json(r#"[{"kind":"polygon","points":[[74,60],[104,105],[74,150],[44,105]]}]"#)),
        (
            "freeform",
            design_json(&format!(r#"[{{"kind":"freeform","points":{}}}]"#, circle(74.0, 105.0, 22.0, 28.0, 48))),
        ),
        (
            "freeform_hole",
            design_json(&format!(r#"[{{"kind":"freeform","points":{}}}]"#, circle(30.0, 40.0, 8.0, 6.0, 30))),
        ),
        ("polygon_hole", design_json(r#"[{"kind":"polygon","points":[[10,30],[25,30],[18,20]]}]"#)),
        ("vfold", design_json(r#"[{"kind":"vfold","cut":[[50,70],[50,140]],"point":[80,105]}]"#)),
        ("vfold_asym", design_json(r#"[{"kind":"vfold","cut":[[60,80],[72,100],[66,135]],"point":[100,105]}]"#)),
        (
            "mixed",
            design_json(
                r#"[{"kind":"box","from":[30,60],"to":[118,150]},
                   {"kind":"vfold","cut":[[60,90],[70,125]],"point":[90,105]},
                   {"kind":"polygon","points":[[10,30],[25,30],[18,20]]},
                   {"kind":"vfold","cut":[[125,80],[140,130]],"point":[130,105]},
                   {"kind":"polygon","points":[[5,120],[25,120],[25,95],[15,85],[5,95]]}]"#,
            ),
        ),
        ("overlap_joined", boxes(a5, &[([30., 80.], [70., 125.]), ([60., 80.], [100., 125.])])),
        (
            "overlap_hole",
            design_json(
                r#"[{"kind":"box","from":[30,70],"to":[110,140]},{"kind":"polygon","points":[[100,75],[120,75],[120,95],[100,95]]}]"#,
            ),
        ),
        (
            "city",
            Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/city.json"))
                .expect("example loads"),
        ),
        (
            "garden",
            Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/garden.json"))
                .expect("example loads"),
        ),
        // Nested V-folds (each on the one before's diagonal A) and a box standing square to a diagonal.
        (
            "vfold_nested2",
            design_json(
                r#"[{"kind":"vfold","cut":[[100,30],[100,190]],"point":[20,105]},
                   {"kind":"vfold","cut":[[54.3,45.4],[76.2,68.75]],"point":[40,86.25]}]"#,
            ),
        ),
        (
            "vfold_nested3",
            design_json(
                r#"[{"kind":"vfold","cut":[[100,30],[100,190]],"point":[20,105]},
                   {"kind":"vfold","cut":[[54.3,45.4],[76.2,68.75]],"point":[40,86.25]},
                   {"kind":"vfold","cut":[[42.46,55.0],[55.66,59.6]],"point":[44.3,74.0]}]"#,
            ),
        ),
        (
            "slanted_box",
            design_json(
                r#"[{"kind":"vfold","cut":[[100,30],[100,190]],"point":[20,105]},
                   {"kind":"box","from":[40.974,68.888],"to":[77.907,64.419]}]"#,
            ),
        ),
        (
            "butterfly",
            Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/butterfly.json"))
                .expect("example loads"),
        ),
    ]
}

/// The butterfly example: wings of V-folds with nested V-folds three deep, leaves standing square
/// to the wings' diagonals; `foldlings check` accepts it with nothing to warn about.
#[test]
fn the_butterfly_example_stands_on_nested_v_folds() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/butterfly.json");
    let d = Design::load(&path).expect("example loads");
    let m = assert_folds("butterfly", &d);
    let deepest = m.features().iter().filter(|f| f.kind == foldlings_core::sketch::Kind::VFold).map(|f| f.depth).max();
    assert_eq!(deepest, Some(3), "V-folds on V-folds on V-folds");
    let slanted = m.features().iter().filter(|f| f.kind == foldlings_core::sketch::Kind::Box && f.depth == 2).count();
    assert_eq!(slanted, 2, "a leaf on each wing's diagonal, mirrored");
    let o = run(&["check", path.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(0), "{t}");
    assert!(t.contains("deepest nesting 3") && t.contains("warnings: 0") && t.contains("collisions: 0 ("), "{t}");
    assert!(t.contains("ok: the design folds") && !t.contains("collision: "), "{t}");
}

#[test]
fn every_test_design_folds_and_exports_cleanly_at_every_angle() {
    let dir = tempfile::tempdir().unwrap();
    for (name, d) in designs() {
        assert_folds(name, &d);
        for angle in CHECK_ANGLES {
            if name == "empty" && angle == 180.0 {
                continue; // a flat empty sheet has no turn to calibrate mountain/valley on
            }
            export_and_check(dir.path(), &format!("{name}_{angle}"), &d, angle);
        }
    }
}

#[test]
fn nested_boxes_alternate_in_and_out() {
    let (_, d) = designs().into_iter().find(|(n, _)| *n == "nested3").unwrap();
    let m = assert_folds("nested3", &d);
    let depths: Vec<usize> = m.features().iter().map(|f| f.depth).collect();
    assert_eq!(depths, vec![1, 2, 3], "three levels");
    // Middle folds alternate: mountain, valley, mountain.
    let middles: Vec<_> = m.features().iter().map(|f| m.sketch.folds[f.folds[1]].sense).collect();
    use foldlings_core::sketch::Sense::*;
    assert_eq!(middles, vec![Mountain, Valley, Mountain]);
    // In 3D at 90°, the innermost box's roof is horizontal and sits inside the card wedge.
    let pose = foldlings_core::kinematics::pose(&m, 90.0);
    for p in m.paper() {
        let n = pose.planes[p].rot * glam::DVec3::Y;
        let expect_h = m.planes[p].orientation == foldlings_core::model::Orientation::Horizontal;
        assert!(
            (n.y.abs() - if expect_h { 1.0 } else { 0.0 }).abs() < 1e-9,
            "plane {p}: orientation matches the normal {n}"
        );
    }
}

#[test]
fn check_prints_a_summary_and_exits_0() {
    let dir = tempfile::tempdir().unwrap();
    let (_, d) = designs().into_iter().find(|(n, _)| *n == "holes").unwrap();
    let p = write(dir.path(), "d.json", &d.to_json());
    let o = run(&["check", p.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(0), "{t}");
    assert!(t.contains("features: 4 (1 pop-up, 3 hole)"), "two holes on the card, one in the box roof: {t}");
    assert!(t.contains("planes:") && t.contains("warnings: 0"), "{t}");
}

#[test]
fn mirror_and_dragged_folds_from_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = design_json(
        r#"[{"kind":"box","from":[20,80],"to":[50,130],"mirror":true},
            {"kind":"box","from":[60,70],"to":[88,140],"top_fold":75,"bottom_fold":135}]"#,
    );
    let p = write(dir.path(), "m.json", &d.to_json());
    let o = run(&["check", p.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(0), "{t}");
    assert!(t.contains("features: 3 (3 pop-up, 0 hole, 1 of them mirror twins)"), "{t}");
    let m = assert_folds("mirror_drag", &d);
    let ys: Vec<f64> = m.features()[2].folds.iter().map(|&f| m.sketch.folds[f].line.p0.y).collect();
    assert_eq!(ys, vec![75.0, 105.0, 135.0], "dragged folds, middle by the parallelogram rule");
    export_and_check(dir.path(), "mirror_drag", &d, 90.0);
}

#[test]
fn check_flags_collisions_and_refuses_them_when_the_card_stands_open() {
    let dir = tempfile::tempdir().unwrap();
    // A V-fold beside a box: they pass through each other only while the card is nearly closed.
    let flagged = design_json(
        r#"[{"kind":"box","from":[45,80],"to":[57,112]},{"kind":"vfold","cut":[[16,50],[17,131]],"point":[37,105]}]"#,
    );
    let p = write(dir.path(), "flagged.json", &flagged.to_json());
    let o = run(&["check", p.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(0), "flagged, not refused: {t}");
    assert!(t.contains("collisions: 1 (opening sampled every 2° from 2° to 178°)"), "{t}");
    let line = t.lines().find(|l| l.starts_with("collision: ")).unwrap_or_else(|| panic!("a collision line: {t}"));
    assert!(
        line.starts_with("collision: feature 1 (vfold) and feature 0 (box) pass through each other from 2° to "),
        "names both features and the first angle: {line}"
    );
    assert!(line.contains("nearly closed"), "{line}");
    // Nearer the box's side, the V-fold swings through it at 45° too: refused, exit 1.
    let refused = design_json(
        r#"[{"kind":"box","from":[38,40],"to":[54,113]},{"kind":"vfold","cut":[[70,40],[137,163]],"point":[58,105]}]"#,
    );
    let p = write(dir.path(), "refused.json", &refused.to_json());
    let svg = dir.path().join("refused.svg");
    let o = run(&["check", p.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("feature 1 (vfold) refused: it would pass through feature 0 (box) at an opening of 45°"), "{t}");
    let o = run(&["export", p.to_str().unwrap(), "--svg", svg.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "export refuses it too: {}", text(&o));
    assert!(!svg.exists(), "nothing written");
}

#[test]
fn every_test_design_and_example_is_collision_free() {
    let dir = tempfile::tempdir().unwrap();
    let mut all = designs();
    let towers = Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/towers.json"))
        .expect("example loads");
    all.push(("towers", towers));
    for (name, d) in all {
        let m = assert_folds(name, &d);
        let found = foldlings_core::collision::sweep(&m);
        assert!(found.is_empty(), "{name}: {:?}", foldlings_core::collision::report(&m, &found));
        let p = write(dir.path(), &format!("{name}.json"), &d.to_json());
        let o = run(&["check", p.to_str().unwrap()]);
        let t = text(&o);
        assert!(t.contains("collisions: 0 (") && !t.contains("collision: "), "{name}: {t}");
    }
}

#[test]
fn resize_keeps_features_in_place_and_refuses_what_would_leave_the_card() {
    let dir = tempfile::tempdir().unwrap();
    let city = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/city.json");
    let out = dir.path().join("big.json");
    let o = run(&["resize", city.to_str().unwrap(), "--size", "200x300", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("wrote") && text(&o).contains("200 × 300 mm"), "{}", text(&o));
    let big = Design::load(&out).expect("the resized file loads");
    assert_eq!((big.card.width, big.card.height), (200.0, 300.0), "new size");
    let before = Design::load(&city).unwrap();
    let (FeatureSpec::Box { from: a, .. }, FeatureSpec::Box { from: b, .. }) = (&before.features[0], &big.features[0])
    else {
        panic!("city's first feature is a box")
    };
    assert!(
        (b[0] - a[0] - 26.0).abs() < 1e-9 && (b[1] - a[1] - 45.0).abs() < 1e-9,
        "moved by half the growth: {a:?} → {b:?}"
    );
    assert_folds("city_resized", &big);
    export_and_check(dir.path(), "city_resized", &big, 90.0);
    let o = run(&["check", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "the resized card checks: {}", text(&o));
    // Without -o the design is printed; a preset name is a size.
    let o = run(&["resize", city.to_str().unwrap(), "--size", "a5"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let printed = Design::from_json(&String::from_utf8_lossy(&o.stdout)).expect("stdout is the design");
    assert_eq!((printed.card.width, printed.card.height), (148.0, 420.0), "A5 folded is 148 × 420 open");
    // Too small: refused naming the feature, exit 1, nothing written.
    let small = dir.path().join("small.json");
    let o = run(&["resize", city.to_str().unwrap(), "--size", "100x150", "-o", small.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(
        t.contains("feature 1 (box) refused: at 100 × 150 mm it would"),
        "names the first feature that does not fit: {t}"
    );
    assert!(!small.exists(), "nothing written on failure");
    // Bad input: exit 2, nothing written.
    for size in ["abc", "0x100", "NaNx100", "100x1e6", "100"] {
        let o = run(&["resize", city.to_str().unwrap(), "--size", size, "-o", small.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{size}: {}", text(&o));
        assert!(!small.exists(), "{size}: nothing written");
    }
    let o = run(&["resize", dir.path().join("missing.json").to_str().unwrap(), "--size", "200x300"]);
    assert_eq!(o.status.code(), Some(2), "a missing file is bad input: {}", text(&o));
}

#[test]
fn safe_area_warning_is_printed() {
    let dir = tempfile::tempdir().unwrap();
    let d = boxes((148.0, 210.0), &[([40., 10.], [100., 200.])]);
    let p = write(dir.path(), "tall.json", &d.to_json());
    let o = run(&["check", p.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(0), "a warning is not a refusal: {t}");
    assert!(t.contains("safe area") && t.contains("feature 0"), "{t}");
}

#[test]
fn refusals_exit_1_and_name_the_feature() {
    let dir = tempfile::tempdir().unwrap();
    let a5 = (148.0, 210.0);
    let cases: Vec<(&str, Design, &str)> = vec![
        (
            "past the sheet",
            boxes(a5, &[([44., 80.], [104., 130.]), ([120., 80.], [160., 130.])]),
            "feature 1 (box) refused: the box",
        ),
        ("tiny", boxes(a5, &[([44., 80.], [44.5, 130.])]), "shortest cuttable edge"),
        ("degenerate", boxes(a5, &[([44., 80.], [44., 130.])]), "degenerate"),
        ("too close", boxes(a5, &[([20., 80.], [50., 130.]), ([50.4, 80.], [80., 130.])]), "0.40 mm"),
        ("overlap", boxes(a5, &[([20., 80.], [50., 130.]), ([40., 90.], [80., 120.])]), "drawn over feature 0"),
        ("two folds", boxes(a5, &[([20., 60.], [128., 150.]), ([30., 50.], [40., 120.])]), "feature 1"),
        ("middle near driving", boxes(a5, &[([20., 90.], [50., 119.5])]), "0.50 mm"),
    ];
    for (name, d, want) in cases {
        let p = write(dir.path(), "r.json", &d.to_json());
        let svg = dir.path().join("r.svg");
        let o = run(&["check", p.to_str().unwrap()]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: exit 1: {t}");
        assert!(t.contains(want), "{name}: want {want:?} in {t}");
        let o = run(&["export", p.to_str().unwrap(), "--svg", svg.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(1), "{name}: export exits 1 too");
        assert!(!svg.exists(), "{name}: nothing written on failure");
    }
}

#[test]
fn malformed_files_exit_2_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("{\n  \"foldlings\": 1,\n  \"card\": {\"width\": 10 \"height\": 5}\n}", "line 3 column"),
        (r#"{"foldlings": 1, "card": {"width": 100, "height": 100}, "features": [{"kind": "spiral"}]}"#, "spiral"),
        (r#"{"foldlings": 7, "card": {"width": 100, "height": 100}}"#, "newer"),
        (r#"{"foldlings": 1, "card": {"width": -100, "height": 100}}"#, "positive"),
        (r#"{"foldlings": 1, "card": {"width": 0, "height": 100}}"#, "positive"),
        (r#"{"card": {"width": 10, "height": 10}}"#, "foldlings"),
        (r#"[1, 2, 3]"#, "foldlings"),
        ("", "EOF"),
        ("\u{0}\u{1}garbage", "valid"),
        (
            r#"{"foldlings": 1, "card": {"width": 100, "height": 100}, "features": [{"kind": "box", "from": [1], "to": [2, 3]}]}"#,
            "line 1",
        ),
    ];
    for (body, want) in cases {
        let p = write(dir.path(), "bad.json", body);
        let out = dir.path().join("bad.fold");
        for args in
            [vec!["check", p.to_str().unwrap()], vec!["export", p.to_str().unwrap(), "--fold", out.to_str().unwrap()]]
        {
            let o = run(&args);
            let t = text(&o);
            assert_eq!(o.status.code(), Some(2), "{body:?}: exit 2: {t}");
            assert!(t.contains(want), "{body:?}: want {want:?} in {t}");
            assert!(!t.contains("panicked"), "{body:?}: no panic: {t}");
        }
        assert!(!out.exists(), "nothing written");
    }
    let o = run(&["check", dir.path().join("missing.json").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "missing file: {}", text(&o));
    assert!(text(&o).contains("cannot read"), "{}", text(&o));
}

#[test]
fn every_kind_is_refused_with_a_reason_when_it_cannot_fold() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (r#"[{"kind":"vfold","cut":[[50,70],[50,90]],"point":[80,105]}]"#, "crosses none"),
        (r#"[{"kind":"vfold","cut":[[50,70],[50,140]],"point":[50,105]}]"#, "feature 0 (vfold)"),
        (r#"[{"kind":"vfold","cut":[[50,70],[50,140]],"point":[170,105]}]"#, "past the sheet"),
        // Both cut ends lie behind the point: the diagonals' angles sum past 180°.
        (r#"[{"kind":"vfold","cut":[[20,60],[62,100],[62,110],[20,150]],"point":[50,105]}]"#, "180"),
        (r#"[{"kind":"vfold","cut":[[50,70]],"point":[80,105]}]"#, "at least two points"),
        (r#"[{"kind":"polygon","points":[[10,10],[20,20]]}]"#, "at least 3"),
        (r#"[{"kind":"polygon","points":[[10,10],[20,20],[30,30]]}]"#, "one line"),
        (r#"[{"kind":"polygon","points":[[50,100],[50.5,100],[50.2,110]]}]"#, "shortest cuttable edge"),
        (r#"[{"kind":"freeform","points":[[10,10],[10.1,10.1]]}]"#, "too short"),
        (r#"[{"kind":"freeform","points":[[10,100],[20,100],[30,100],[40,100],[50,100]]}]"#, "encloses no paper"),
        (r#"[{"kind":"polygon","points":[[40,104.6],[100,104.6],[70,180]]}]"#, "feature 0 (polygon)"),
        (
            r#"[{"kind":"box","from":[30,60],"to":[118,150]},{"kind":"polygon","points":[[20,100],[60,100],[40,120]]}]"#,
            "feature 1 (polygon)",
        ),
        (
            r#"[{"kind":"vfold","cut":[[50,70],[50,140]],"point":[80,105]},{"kind":"box","from":[55,80],"to":[70,95]}]"#,
            "meets a slanted fold without standing on it",
        ),
        (
            r#"[{"kind":"vfold","cut":[[50,70],[50,140]],"point":[80,105]},{"kind":"vfold","cut":[[60,85],[70,90]],"point":[65,92]}]"#,
            "feature 1 (vfold)",
        ),
    ];
    for (features, want) in cases {
        let p = write(dir.path(), "k.json", &design_json(features).to_json());
        let o = run(&["check", p.to_str().unwrap()]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(1), "{features}: exit 1: {t}");
        assert!(t.contains(want), "{features}: want {want:?} in {t}");
    }
}

#[test]
fn export_arguments_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "d.json", &boxes((148.0, 210.0), &[]).to_json());
    let o = run(&["export", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "nothing to export: {}", text(&o));
    let f = dir.path().join("x.fold");
    let o = run(&["export", p.to_str().unwrap(), "--fold", f.to_str().unwrap(), "--angle", "200"]);
    assert_eq!(o.status.code(), Some(2), "angle out of range: {}", text(&o));
    let o = run(&["export", p.to_str().unwrap(), "--fold", dir.path().join("no/such/dir/x.fold").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "unwritable output: {}", text(&o));
    assert!(text(&o).contains("cannot write"), "{}", text(&o));
    // Default angle is 90: the folded form's backdrop stands straight up.
    let o = run(&["export", p.to_str().unwrap(), "--fold", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&f).unwrap()).unwrap();
    assert_eq!(v["foldlings:openingAngle"], 90.0);
    // The crease pattern is written y up: the sheet's top-left corner is at (0, 210).
    let top_left = v["vertices_coords"]
        .as_array()
        .unwrap()
        .iter()
        .position(|p| p[0] == 0.0 && p[1] == 210.0)
        .expect("corner vertex at (0, 210)");
    let y = v["file_frames"][0]["vertices_coords"][top_left][1].as_f64().unwrap();
    assert!((y - 105.0).abs() < 1e-6, "backdrop corner is 105 mm up at 90°: {y}");
    let o = run(&["export", p.to_str().unwrap(), "--fold", f.to_str().unwrap(), "--fold-cuts", "slit"]);
    assert_eq!(o.status.code(), Some(2), "unknown --fold-cuts: {}", text(&o));
    assert!(text(&o).contains("border, cut"), "the known kinds are named: {}", text(&o));
}

#[test]
fn random_bytes_never_panic() {
    let dir = tempfile::tempdir().unwrap();
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in 0..20 {
        let len = 1 + (i * 37) % 300;
        let bytes: Vec<u8> = (0..len)
            .map(|_| {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                // Mostly JSON-ish characters so that some inputs get deep into the parser.
                const CHARS: &[u8] = b"{}[]\":,0123456789.-e foldlingscardwidthheightboxfromto";
                CHARS[(seed % CHARS.len() as u64) as usize]
            })
            .collect();
        let p = dir.path().join("r.json");
        std::fs::write(&p, &bytes).unwrap();
        let o = run(&["check", p.to_str().unwrap()]);
        assert!(
            matches!(o.status.code(), Some(0..=2)),
            "exit code in 0..=2 for {:?}: {}",
            String::from_utf8_lossy(&bytes),
            text(&o)
        );
        assert!(!text(&o).contains("panicked"), "no panic");
    }
}

/// The attribute `name` of the first element of `tag` whose text starts `start`.
fn attr(svg: &str, start: &str, name: &str) -> Option<String> {
    let el = svg.split(start).nth(1)?.split('>').next()?;
    Some(el.split(&format!(" {name}=\"")).nth(1)?.split('"').next()?.to_string())
}

/// The `<g id="...">` groups of an SVG, in order.
fn group_ids(svg: &str) -> Vec<String> {
    svg.split("<g id=\"").skip(1).map(|s| s.split('"').next().unwrap().to_string()).collect()
}

fn svgcheck(svg: &Path, d: &Design, fold: &Path) -> Option<Output> {
    let tools = tools()?;
    Some(
        Command::new("python3")
            .arg(tools.join("svgcheck.py"))
            .args([
                svg.to_str().unwrap(),
                &d.card.width.to_string(),
                &d.card.height.to_string(),
                fold.to_str().unwrap(),
            ])
            .output()
            .expect("python3 runs"),
    )
}

fn svgcheck_structure(svg: &Path, d: &Design) -> Option<Output> {
    let tools = tools()?;
    Some(
        Command::new("python3")
            .arg(tools.join("svgcheck.py"))
            .args([svg.to_str().unwrap(), &d.card.width.to_string(), &d.card.height.to_string()])
            .output()
            .expect("python3 runs"),
    )
}

/// The total length of the straight `M x y L x y` paths of group `id` (folds are straight).
fn fold_total(svg: &str, id: &str) -> f64 {
    let body = svg.split(&format!("<g id=\"{id}\"")).nth(1).unwrap().split("</g>").next().unwrap();
    body.split("<path d=\"M")
        .skip(1)
        .map(|p| {
            let d = p.split('"').next().unwrap();
            let n: Vec<f64> =
                d.replace('L', " ").split_whitespace().map(|v| v.parse().expect("a straight fold")).collect();
            assert_eq!(n.len(), 4, "one straight line: {d}");
            (n[2] - n[0]).hypot(n[3] - n[1])
        })
        .sum()
}

/// Mountain and valley lengths of a cutter SVG are the FOLD file's less the profile's
/// cut-to-fold distance at every fold end on a cut (counted on the solved model).
fn assert_fold_lengths(name: &str, flavor: &str, svg: &str, fold: &Path, d: &Design, ids: [&str; 2]) {
    use foldlings_core::fabrication::{self, Line};
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(fold).unwrap()).unwrap();
    let xy = v["vertices_coords"].as_array().unwrap();
    let mut want = [0.0, 0.0];
    for (e, a) in v["edges_vertices"].as_array().unwrap().iter().zip(v["edges_assignment"].as_array().unwrap()) {
        let (p, q) = (&xy[e[0].as_u64().unwrap() as usize], &xy[e[1].as_u64().unwrap() as usize]);
        let len =
            (p[0].as_f64().unwrap() - q[0].as_f64().unwrap()).hypot(p[1].as_f64().unwrap() - q[1].as_f64().unwrap());
        match a.as_str().unwrap() {
            "M" => want[0] += len,
            "V" => want[1] += len,
            _ => {}
        }
    }
    let m = Model::solve(d).unwrap();
    let p = fabrication::profile(flavor).unwrap();
    for (e, edge) in m.graph.edges.iter().enumerate() {
        let k = match fabrication::line_of(&m, e) {
            Some(Line::Mountain) => 0,
            Some(Line::Valley) => 1,
            _ => continue,
        };
        let ends = [edge.u, edge.v].iter().filter(|&&v| fabrication::on_cut(&m, v)).count() as f64;
        let len = fabrication::length(&edge.seg);
        if len - ends * p.cut_fold >= p.min_edge {
            want[k] -= ends * p.cut_fold;
        }
    }
    for (k, id) in ids.iter().enumerate() {
        let got = fold_total(svg, id);
        assert!((got - want[k]).abs() < 2e-3, "{name} {flavor} {id}: {got:.4} mm drawn, {:.4} mm expected", want[k]);
    }
}

/// The design written to `dir` and its FOLD file exported with cuts as C edges (what svgcheck
/// and the DXF read-back compare lengths with): their paths.
fn design_and_c_fold(dir: &Path, name: &str, d: &Design) -> (PathBuf, PathBuf) {
    let design = write(dir, &format!("{name}.json"), &d.to_json());
    let fold = dir.join(format!("{name}.fold"));
    let o = run(&["export", design.to_str().unwrap(), "--fold", fold.to_str().unwrap(), "--fold-cuts", "cut"]);
    assert!(o.status.success(), "{name}: {}", text(&o));
    (design, fold)
}

#[test]
fn every_svg_flavour_of_every_design_passes_svgcheck() {
    let dir = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for (name, d) in designs() {
        // With cuts as C edges: svgcheck counts the FOLD's cut length from them.
        let (design, fold) = design_and_c_fold(dir.path(), name, &d);
        let plain = dir.path().join(format!("{name}.svg"));
        let o = run(&["export", design.to_str().unwrap(), "--svg", plain.to_str().unwrap()]);
        assert!(o.status.success(), "{name}: {}", text(&o));
        for (flavor, ids, cut_colour) in [
            ("print", ["cut", "mountain", "valley"], "#000000"),
            ("laser", ["cut", "mountain", "valley"], "#FF0000"),
            ("plotter", ["cut", "score-mountain", "score-valley"], "#000000"),
        ] {
            let svg = dir.path().join(format!("{name}-{flavor}.svg"));
            let o = run(&["export", design.to_str().unwrap(), "--svg", svg.to_str().unwrap(), "--svg-flavor", flavor]);
            assert!(o.status.success(), "{name} {flavor}: {}", text(&o));
            let s = std::fs::read_to_string(&svg).unwrap();
            let (w, h) = (d.card.width.to_string(), d.card.height.to_string());
            assert_eq!(attr(&s, "<svg", "width"), Some(format!("{w}mm")), "{name} {flavor}");
            assert_eq!(attr(&s, "<svg", "height"), Some(format!("{h}mm")), "{name} {flavor}");
            assert_eq!(attr(&s, "<svg", "viewBox"), Some(format!("0 0 {w} {h}")), "{name} {flavor}");
            assert_eq!(group_ids(&s), ids, "{name} {flavor}: one group per kind of line");
            assert_eq!(attr(&s, "<g id=\"cut\"", "stroke").as_deref(), Some(cut_colour), "{name} {flavor}");
            assert_eq!(s.matches("<g ").count(), s.matches("</g>").count(), "{name} {flavor}: groups closed");
            match flavor {
                "print" => assert_eq!(s, std::fs::read_to_string(&plain).unwrap(), "{name}: print is the default SVG"),
                "laser" => {
                    assert_eq!(attr(&s, "<g id=\"mountain\"", "stroke").as_deref(), Some("#0000FF"), "{name}");
                    assert_eq!(attr(&s, "<g id=\"valley\"", "stroke").as_deref(), Some("#00A0FF"), "{name}");
                    for id in ids {
                        assert_eq!(
                            attr(&s, &format!("<g id=\"{id}\""), "stroke-width").as_deref(),
                            Some("0.01"),
                            "{name}: hairline {id}"
                        );
                    }
                }
                _ => {
                    for id in &ids[1..] {
                        assert!(
                            attr(&s, &format!("<g id=\"{id}\""), "inkscape:groupmode").as_deref() == Some("layer"),
                            "{name}: {id} is a layer"
                        );
                    }
                }
            }
            if flavor != "print" {
                // Each fold has its own perforation: two numbers for mountains, four for valleys.
                for (id, n) in [(ids[1], 2), (ids[2], 4)] {
                    let body = s.split(&format!("<g id=\"{id}\"")).nth(1).unwrap().split("</g>").next().unwrap();
                    for path in body.split("<path").skip(1) {
                        let dash = path.split("stroke-dasharray=\"").nth(1).expect("dashed").split('"').next().unwrap();
                        assert_eq!(dash.split(',').count(), n, "{name} {flavor} {id}: {dash}");
                    }
                }
            }
            if flavor != "print" {
                // Cuts are the print SVG's cuts, path for path.
                let paths = |svg: &str, id: &str| -> Vec<String> {
                    let body = svg.split(&format!("<g id=\"{id}\"")).nth(1).unwrap().split("</g>").next().unwrap();
                    let mut v: Vec<String> =
                        body.split("<path d=\"").skip(1).map(|p| p.split('"').next().unwrap().to_string()).collect();
                    v.sort();
                    v
                };
                assert_eq!(
                    paths(&s, "cut"),
                    paths(&std::fs::read_to_string(&plain).unwrap(), "cut"),
                    "{name} {flavor}: the same cuts"
                );
                // Folds are the FOLD file's, less what stops short of the cuts.
                assert_fold_lengths(name, flavor, &s, &fold, &d, [ids[1], ids[2]]);
            }
            if let Some(sc) = svgcheck(&svg, &d, &fold) {
                if flavor == "print" {
                    assert!(sc.status.success(), "{name} {flavor}: svgcheck: {}", text(&sc));
                } else {
                    // Shortened folds are shorter than the crease pattern's (checked above, to
                    // the 0.001 mm); everything else svgcheck checks must pass.
                    let t = text(&sc);
                    let other: Vec<&str> = t
                        .lines()
                        .filter(|l| {
                            !l.starts_with("svgcheck:") && !l.starts_with("mountain:") && !l.starts_with("valley:")
                        })
                        .collect();
                    assert!(other.is_empty(), "{name} {flavor}: svgcheck: {t}");
                    let sc = svgcheck_structure(&svg, &d).unwrap();
                    assert!(sc.status.success(), "{name} {flavor}: svgcheck without the FOLD file: {}", text(&sc));
                }
                checked += 1;
            }
        }
    }
    if tools().is_some() {
        assert_eq!(checked, 3 * designs().len(), "every flavour of every design was checked");
    } else {
        eprintln!("../shared/tools not found: skipping the independent checkers");
    }
}

#[test]
fn export_flavour_and_scale_bar_arguments_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let (_, d) = designs().into_iter().find(|(n, _)| *n == "single").unwrap();
    let p = write(dir.path(), "d.json", &d.to_json());
    let svg = dir.path().join("x.svg");
    let o = run(&["export", p.to_str().unwrap(), "--svg", svg.to_str().unwrap(), "--svg-flavor", "pdf"]);
    assert_eq!(o.status.code(), Some(2), "unknown flavour: {}", text(&o));
    assert!(text(&o).contains("known flavours: print, laser, plotter"), "{}", text(&o));
    let o =
        run(&["export", p.to_str().unwrap(), "--svg", svg.to_str().unwrap(), "--svg-flavor", "laser", "--scale-bar"]);
    assert_eq!(o.status.code(), Some(2), "a laser would cut the scale bar: {}", text(&o));
    assert!(!svg.exists(), "nothing written");
    let o = run(&[
        "export",
        p.to_str().unwrap(),
        "--fold",
        dir.path().join("x.fold").to_str().unwrap(),
        "--svg-flavor",
        "laser",
    ]);
    assert_eq!(o.status.code(), Some(2), "a flavour without --svg: {}", text(&o));
    let o = run(&["export", p.to_str().unwrap(), "--svg", svg.to_str().unwrap(), "--scale-bar"]);
    assert!(o.status.success(), "{}", text(&o));
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(group_ids(&s).contains(&"scale".to_string()), "{s}");
    assert!(s.contains("M5 205 L55 205"), "a 50 mm bar 5 mm above the bottom edge: {s}");
    // As documented, the scale bar is no cut, mountain or valley line: svgcheck refuses it.
    let fold = dir.path().join("x.fold");
    assert!(run(&["export", p.to_str().unwrap(), "--fold", fold.to_str().unwrap()]).status.success());
    if let Some(sc) = svgcheck(&svg, &d, &fold) {
        assert!(!sc.status.success() && text(&sc).contains("not in a cut, mountain or valley group"), "{}", text(&sc));
    }
}

#[test]
fn check_reports_the_profile_and_strict_fails_on_violations() {
    let dir = tempfile::tempdir().unwrap();
    // Two boxes 1.5 mm apart: the solver's 1 mm is met, a hand cutter's 2 mm is not.
    let close = boxes((148.0, 210.0), &[([20., 80.], [50., 130.]), ([51.5, 80.], [80., 130.])]);
    let p = write(dir.path(), "close.json", &close.to_json());
    let f = p.to_str().unwrap();
    let o = run(&["check", f]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(0), "violations are warnings: {t}");
    assert!(t.contains("ok: the design folds"), "{t}");
    let lines: Vec<&str> = t.lines().filter(|l| l.starts_with("profile hand:")).collect();
    assert!(lines.len() >= 3, "header and violations, hand by default: {t}");
    assert!(lines[0].contains("violations") && lines[0].contains("shortest edge 2 mm"), "{t}");
    assert!(
        lines[1..]
            .iter()
            .all(|l| l.contains("feature 1 (box)") && l.contains("1.50 mm") && l.contains("the limit is 2 mm")),
        "{t}"
    );
    assert!(lines.iter().any(|l| l.contains("between two junctions")), "the 1.5 mm piece of the master fold: {t}");
    let o = run(&["check", f, "--strict"]);
    assert_eq!(o.status.code(), Some(1), "strict: {}", text(&o));
    let o = run(&["check", f, "--profile", "laser", "--strict"]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(0), "laser makes it: {t}");
    assert!(t.contains("profile laser: ") && t.contains("no violations") && !t.contains("profile hand"), "{t}");
    // The design's own profile is the default; the flag overrides it.
    let mut laser = close.clone();
    laser.profile = foldlings_core::design::ProfileName::Laser.into();
    let p2 = write(dir.path(), "laser.json", &laser.to_json());
    assert!(std::fs::read_to_string(&p2).unwrap().contains("\"profile\": \"laser\""));
    let o = run(&["check", p2.to_str().unwrap(), "--strict"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("profile laser: "), "{}", text(&o));
    let o = run(&["check", p2.to_str().unwrap(), "--profile", "plotter"]);
    assert!(text(&o).contains("profile plotter: "), "{}", text(&o));
    // Unknown names exit 2 with the known ones.
    let o = run(&["check", f, "--profile", "waterjet"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("unknown profile \"waterjet\"; known profiles: hand, laser, plotter"), "{}", text(&o));
    let mut odd = close.clone();
    odd.profile = foldlings_core::design::DesignProfile::Unknown("waterjet".into());
    let p3 = write(dir.path(), "odd.json", &odd.to_json());
    let o = run(&["check", p3.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("the design's \"profile\": unknown profile \"waterjet\"") && !text(&o).contains("panicked"),
        "{}",
        text(&o)
    );
    // A roomy design has none in any profile.
    let (_, single) = designs().into_iter().find(|(n, _)| *n == "single").unwrap();
    let p4 = write(dir.path(), "single.json", &single.to_json());
    for profile in ["hand", "laser", "plotter"] {
        let o = run(&["check", p4.to_str().unwrap(), "--profile", profile, "--strict"]);
        assert_eq!(o.status.code(), Some(0), "{profile}: {}", text(&o));
        assert!(
            text(&o).contains(&format!("profile {profile}: ")) && text(&o).contains("no violations"),
            "{}",
            text(&o)
        );
    }
}

#[test]
fn a_printable_pdf_at_one_to_one() {
    let dir = tempfile::tempdir().unwrap();
    let garden = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/garden.json");
    for paper in ["a4", "letter"] {
        let out = dir.path().join(format!("g-{paper}.pdf"));
        let o = run(&["export", garden.to_str().unwrap(), "--pdf", out.to_str().unwrap(), "--paper", paper]);
        assert!(o.status.success(), "{paper}: {}", text(&o));
        let bytes = std::fs::read(&out).unwrap();
        let s = String::from_utf8_lossy(&bytes);
        assert!(s.starts_with("%PDF-") && s.contains("/Count 2"), "{paper}: a two-page PDF");
        assert!(s.contains("(Garden) Tj") && s.contains("(Folding guide) Tj"), "{paper}: title and guide");
    }
    let big = write(dir.path(), "big.json", &boxes((200.0, 280.0), &[]).to_json());
    let out = dir.path().join("big.pdf");
    let o = run(&["export", big.to_str().unwrap(), "--pdf", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "too big for A4 at 1:1: {}", text(&o));
    assert!(text(&o).contains("does not fit"), "{}", text(&o));
    assert!(!out.exists(), "nothing written");
    let o = run(&["export", garden.to_str().unwrap(), "--pdf", out.to_str().unwrap(), "--paper", "a3"]);
    assert_eq!(o.status.code(), Some(2), "unknown paper: {}", text(&o));
}

#[test]
fn several_designs_go_on_one_cutter_sheet() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples");
    let files: Vec<String> = ["city.json", "garden.json", "towers.json"]
        .iter()
        .map(|f| root.join(f).to_string_lossy().into_owned())
        .collect();
    for flavor in ["print", "laser", "plotter"] {
        let out = dir.path().join(format!("sheet-{flavor}.svg"));
        let mut args: Vec<&str> = vec!["export"];
        args.extend(files.iter().map(|s| s.as_str()));
        // city and garden (148 × 210) share the first row; towers (300 × 210) takes the second.
        args.extend(["--sheet", "600x500", "--svg", out.to_str().unwrap(), "--svg-flavor", flavor]);
        let o = run(&args);
        assert!(o.status.success(), "{flavor}: {}", text(&o));
        let svg = std::fs::read_to_string(&out).unwrap();
        assert!(svg.contains("width=\"600mm\" height=\"500mm\""), "{flavor}: sheet size in mm");
        for place in ["translate(10 10)", "translate(163 10)", "translate(10 225)"] {
            assert!(svg.contains(place), "{flavor}: a design at {place}");
        }
        if let Some(tools) = tools() {
            let sc = Command::new("python3")
                .arg(tools.join("svgcheck.py"))
                .args([out.to_str().unwrap(), "600", "500"])
                .output()
                .unwrap();
            assert!(sc.status.success(), "{flavor}: svgcheck on the sheet: {}", text(&sc));
        }
    }
    // Too small a sheet, a bad size, and a FOLD asked for a sheet are refused with exit 2.
    let out = dir.path().join("small.svg");
    let mut args: Vec<&str> = vec!["export"];
    args.extend(files.iter().map(|s| s.as_str()));
    for (sheet, extra, want) in [
        ("200x250", None, "does not fit"),
        ("600by400", None, "WIDTHxHEIGHT"),
        ("600x400", Some("--fold"), "one design"),
    ] {
        let mut a = args.clone();
        a.extend(["--sheet", sheet, "--svg", out.to_str().unwrap()]);
        let f = dir.path().join("x.fold");
        if let Some(flag) = extra {
            a.extend([flag, f.to_str().unwrap()]);
        }
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{sheet}: {}", text(&o));
        assert!(text(&o).contains(want), "{sheet}: want {want:?} in {}", text(&o));
        assert!(!out.exists(), "nothing written");
    }
    let o = run(&["export", &files[0], &files[1], "--svg", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "several designs need --sheet: {}", text(&o));
}

/// Whether tests/dxfcheck.py can run: python3 with ezdxf (PyPI), the independent DXF reader.
/// Without it the DXF read-back is skipped, unless `FOLDLINGS_REQUIRE_EZDXF` is set (as
/// `scripts/test` does, after installing ezdxf), when a missing ezdxf fails the test.
fn ezdxf() -> bool {
    let ok = Command::new("python3").args(["-c", "import ezdxf"]).output().is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("FOLDLINGS_REQUIRE_EZDXF").is_none(),
            "FOLDLINGS_REQUIRE_EZDXF is set but python3 cannot import ezdxf (pip install ezdxf)"
        );
        eprintln!("python3 with ezdxf not found: skipping the DXF read-back");
    }
    ok
}

/// tests/dxfcheck.py's JSON for a DXF file: what ezdxf reads in it.
fn dxfcheck(dxf: &Path) -> serde_json::Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/dxfcheck.py");
    let o = Command::new("python3").arg(script).arg(dxf).output().expect("python3 runs");
    assert!(o.status.success(), "dxfcheck.py on {}: {}", dxf.display(), text(&o));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("dxfcheck.py prints JSON ({e}): {}", text(&o)))
}

type Seg2 = ([f64; 2], [f64; 2]);

/// The FOLD crease pattern's lines (y up, as the DXF): the cut lines (B edges, and one side of
/// each cut's two C edges), mountains and valleys, their lengths, and the closed cut loops
/// (connected pieces of the cut lines, joined where they meet, in which every point joins
/// exactly two lines).
struct FoldLines {
    segs: [Vec<Seg2>; 3],
    length: [f64; 3],
    loops: usize,
}

fn fold_lines(fold: &Path) -> FoldLines {
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(fold).unwrap()).unwrap();
    let xy: Vec<[f64; 2]> = serde_json::from_value(v["vertices_coords"].clone()).expect("2D vertices");
    let ev: Vec<[usize; 2]> = serde_json::from_value(v["edges_vertices"].clone()).expect("edges");
    let ea: Vec<String> = serde_json::from_value(v["edges_assignment"].clone()).expect("assignments");
    let key = |p: [f64; 2]| ((p[0] * 1e3).round() as i64, (p[1] * 1e3).round() as i64);
    let mut out = FoldLines { segs: Default::default(), length: [0.0; 3], loops: 0 };
    let mut cut_edges = std::collections::BTreeSet::new();
    for (e, a) in ev.iter().zip(&ea) {
        let (p, q) = (xy[e[0]], xy[e[1]]);
        let k = match a.as_str() {
            "B" | "C" => 0,
            "M" => 1,
            "V" => 2,
            other => panic!("{}: unexpected assignment {other}", fold.display()),
        };
        let len = (p[0] - q[0]).hypot(p[1] - q[1]);
        // Each side of a cut is a C edge: the cut is half their length.
        out.length[k] += if a == "C" { len / 2.0 } else { len };
        out.segs[k].push((p, q));
        if k == 0 {
            let (a, b) = (key(p), key(q));
            cut_edges.insert((a.min(b), a.max(b)));
        }
    }
    let mut adj: std::collections::BTreeMap<(i64, i64), Vec<(i64, i64)>> = Default::default();
    for &(a, b) in &cut_edges {
        adj.entry(a).or_default().push(b);
        adj.entry(b).or_default().push(a);
    }
    let mut seen = std::collections::BTreeSet::new();
    for &start in adj.keys() {
        if !seen.insert(start) {
            continue;
        }
        let (mut stack, mut simple) = (vec![start], true);
        while let Some(p) = stack.pop() {
            simple &= adj[&p].len() == 2;
            for &q in &adj[&p] {
                if seen.insert(q) {
                    stack.push(q);
                }
            }
        }
        out.loops += usize::from(simple);
    }
    out
}

/// Distance from `p` to the nearest of `segs`.
fn distance_to(p: [f64; 2], segs: &[Seg2]) -> f64 {
    segs.iter()
        .map(|(a, b)| {
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l2 = dx * dx + dy * dy;
            let t = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
            (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The dashes an SVG renderer draws of the straight fold paths of group `id` (their
/// `stroke-dasharray` repeated from each path's start), each dash's length.
fn svg_dashes(svg: &str, id: &str) -> Vec<f64> {
    let body = svg.split(&format!("<g id=\"{id}\"")).nth(1).expect("the group").split("</g>").next().unwrap();
    let mut out = vec![];
    for path in body.split("<path d=\"M").skip(1) {
        let d = path.split('"').next().unwrap();
        let n: Vec<f64> = d.replace('L', " ").split_whitespace().map(|v| v.parse().expect("a straight fold")).collect();
        let len = (n[2] - n[0]).hypot(n[3] - n[1]);
        let dash: Vec<f64> = path
            .split("stroke-dasharray=\"")
            .nth(1)
            .expect("dashed")
            .split('"')
            .next()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        let (mut at, mut i) = (0.0, 0);
        while at < len - 1e-9 {
            let step = dash[i % dash.len()].min(len - at);
            if i % 2 == 0 {
                out.push(step);
            }
            at += step;
            i += 1;
        }
    }
    out
}

/// Every test design as DXF in every flavour, read back by ezdxf (tests/dxfcheck.py) and
/// compared with the FOLD file of the same design (cuts as C edges): layers and colours,
/// millimetres, every line where the FOLD file has it (y up), the cut length and its closed
/// loops (each one closed polyline), and the folds — whole in print, for laser and plotter the
/// dashes the cutter SVG of the same flavour draws, one entity each.
#[test]
fn every_dxf_reads_back_in_ezdxf_as_the_fold_file_has_it() {
    if !ezdxf() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for (name, d) in designs() {
        let (design, fold) = design_and_c_fold(dir.path(), name, &d);
        let f = fold_lines(&fold);
        for (flavor, ids) in [
            ("print", ["mountain", "valley"]),
            ("laser", ["mountain", "valley"]),
            ("plotter", ["score-mountain", "score-valley"]),
        ] {
            let (dxf, svg) =
                (dir.path().join(format!("{name}-{flavor}.dxf")), dir.path().join(format!("{name}-{flavor}.svg")));
            let o = run(&[
                "export",
                design.to_str().unwrap(),
                "--dxf",
                dxf.to_str().unwrap(),
                "--svg",
                svg.to_str().unwrap(),
                "--svg-flavor",
                flavor,
            ]);
            assert!(
                o.status.success() && text(&o).contains(&format!("wrote {}", dxf.display())),
                "{name} {flavor}: {}",
                text(&o)
            );
            let r = dxfcheck(&dxf);
            let what = format!("{name} {flavor}");
            assert_eq!(r["version"], "AC1009", "{what}: DXF R12");
            assert_eq!(r["insunits"], 4, "{what}: $INSUNITS 4, millimetres");
            assert_eq!(r["audit"], serde_json::json!([]), "{what}: ezdxf's audit finds nothing");
            assert_eq!(r["other"], serde_json::json!([]), "{what}: only lines and polylines");
            for (layer, colour) in [("CUT", 1), ("MOUNTAIN", 5), ("VALLEY", 4)] {
                assert_eq!(r["layers"][layer]["color"], colour, "{what}: layer {layer}'s colour");
            }
            let layers: Vec<&String> = r["entities"].as_object().unwrap().keys().collect();
            assert!(
                layers.iter().all(|l| ["CUT", "MOUNTAIN", "VALLEY"].contains(&l.as_str())),
                "{what}: entities on the three layers only: {layers:?}"
            );
            let layer = |k: usize| &r["entities"][["CUT", "MOUNTAIN", "VALLEY"][k]];
            let num = |v: &serde_json::Value| v.as_f64().unwrap_or(0.0);
            let points =
                |k: usize| -> Vec<[f64; 2]> { serde_json::from_value(layer(k)["points"].clone()).unwrap_or_default() };
            // Cuts: every point on the FOLD file's cut lines (a missing y flip puts them tens of
            // mm off), the same length (both flattened within 0.05 mm), the same closed loops.
            let cut = layer(0);
            assert_eq!(cut["colors"], serde_json::json!([1]), "{what}: cut entities red");
            for p in points(0) {
                let off = distance_to(p, &f.segs[0]);
                assert!(off < 1e-3, "{what}: cut point {p:?} is {off} mm from the FOLD file's cut lines");
            }
            let (got, want) = (num(&cut["length"]), f.length[0]);
            assert!(
                (got - want).abs() < 1e-3 + 1e-6 * want,
                "{what}: {got:.4} mm of cut lines, the FOLD file has {want:.4}"
            );
            assert!(f.loops >= 1, "{what}: the FOLD file's sheet outline is a closed loop");
            assert_eq!(cut["loops"], f.loops, "{what}: closed cut loops (the FOLD file has {})", f.loops);
            assert_eq!(cut["closed"], f.loops, "{what}: each closed loop is one closed polyline");
            for k in 1..3 {
                let l = layer(k);
                let kind = ["", "mountain", "valley"][k];
                let colour = [0, 5, 4][k];
                if f.length[k] == 0.0 {
                    assert!(l.is_null(), "{what}: no {kind} in the FOLD file, none in the DXF");
                    continue;
                }
                assert_eq!(l["colors"], serde_json::json!([colour]), "{what}: {kind} colour");
                for p in points(k) {
                    let off = distance_to(p, &f.segs[k]);
                    assert!(off < 1e-3, "{what}: {kind} point {p:?} is {off} mm from the FOLD file's {kind} folds");
                }
                let got = num(&l["length"]);
                if flavor == "print" {
                    assert!(
                        (got - f.length[k]).abs() < 1e-3,
                        "{what}: {got:.4} mm of {kind}, the FOLD file has {:.4}",
                        f.length[k]
                    );
                } else {
                    // The dashes the SVG of this flavour draws, one to one; the SVG's folds are
                    // the FOLD file's less the stop short of the cuts (assert_fold_lengths).
                    let mut want = svg_dashes(&std::fs::read_to_string(&svg).unwrap(), ids[k - 1]);
                    want.sort_by(f64::total_cmp);
                    let pieces: Vec<f64> = serde_json::from_value(l["pieces"].clone()).unwrap();
                    assert_eq!(
                        pieces.len(),
                        want.len(),
                        "{what}: one entity per dash of the {flavor} SVG's {kind} folds"
                    );
                    let worst = pieces.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                    // The SVG writes its dash array to 0.1 µm; repeated tens of times along a
                    // fold, the rounding piles up on the fold's last dash (a few µm).
                    assert!(worst < 5e-3, "{what}: {kind} dashes differ from the SVG's by up to {worst} mm");
                    assert!(
                        got < f.length[k] - 1e-3,
                        "{what}: {got:.4} mm of {kind} dashes is less than the {:.4} mm of folds",
                        f.length[k]
                    );
                }
            }
            if flavor != "print" {
                assert_fold_lengths(name, flavor, &std::fs::read_to_string(&svg).unwrap(), &fold, &d, ids);
            }
            eprintln!(
                "dxf: {what}: cut {:.3} mm (FOLD {:.3}) in {} entities, {} closed loops; mountain {:.3} mm in {}, valley {:.3} mm in {} (FOLD {:.3}, {:.3})",
                num(&cut["length"]),
                f.length[0],
                cut["count"],
                f.loops,
                num(&layer(1)["length"]),
                layer(1)["count"],
                num(&layer(2)["length"]),
                layer(2)["count"],
                f.length[1],
                f.length[2]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 3 * designs().len(), "every flavour of every design was read back");
}

#[test]
fn dxf_arguments_are_checked_and_nothing_is_written_on_failure() {
    let dir = tempfile::tempdir().unwrap();
    let (_, d) = designs().into_iter().find(|(n, _)| *n == "single").unwrap();
    let p = write(dir.path(), "d.json", &d.to_json());
    let (dxf, fold, svg) = (dir.path().join("x.dxf"), dir.path().join("x.fold"), dir.path().join("x.svg"));
    let missing = dir.path().join("no/such/dir/x.dxf");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--dxf", missing.to_str().unwrap()], "cannot write"),
        (
            vec!["--svg", svg.to_str().unwrap(), "--fold", fold.to_str().unwrap(), "--dxf", missing.to_str().unwrap()],
            "cannot write",
        ),
        (vec!["--dxf", dxf.to_str().unwrap(), "--svg-flavor", "waterjet"], "known flavours: print, laser, plotter"),
        (vec!["--dxf", dxf.to_str().unwrap(), "--scale-bar"], "--scale-bar"),
        (vec!["--dxf", dxf.to_str().unwrap(), "--angle", "200"], "--angle"),
        (vec!["--dxf", dxf.to_str().unwrap(), "--sheet", "600x400"], "--dxf, --pdf and --scale-bar take one design"),
    ];
    for (args, want) in cases {
        let mut a = vec!["export", p.to_str().unwrap()];
        a.extend(&args);
        let o = run(&a);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: exit 2: {t}");
        assert!(t.contains(want) && !t.contains("panicked"), "{args:?}: want {want:?} in {t}");
        for out in [&dxf, &fold, &svg, &missing] {
            assert!(!out.exists(), "{args:?}: {} not written", out.display());
        }
    }
    // A refused design writes no DXF either (exit 1).
    let refused = write(dir.path(), "r.json", &boxes((148.0, 210.0), &[([44., 80.], [44.5, 130.])]).to_json());
    let o = run(&["export", refused.to_str().unwrap(), "--dxf", dxf.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(!dxf.exists(), "nothing written for a refused design");
    // The flavour alone is enough with --dxf (no --svg needed).
    let o = run(&["export", p.to_str().unwrap(), "--dxf", dxf.to_str().unwrap(), "--svg-flavor", "laser"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(std::fs::read_to_string(&dxf).unwrap().contains("AC1009"), "an R12 DXF was written");
}

/// The real Origami Simulator, headless (`../shared/tools/origami-sim`, which drives
/// `../shared/peers/origami-simulator` in Chromium through playwright-core): its folder and the
/// folder where playwright-core is installed (`PW_DIR`, default
/// `~/.cache/foldlings/playwright`, where `scripts/test` installs it). `None` when either is
/// missing, unless `FOLDLINGS_REQUIRE_ORIGAMI_SIM` is set (as `scripts/test` does), when a
/// missing piece fails the test instead of skipping it.
fn origami_sim() -> Option<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/origami-sim");
    let pw = std::env::var("PW_DIR")
        .unwrap_or_else(|_| format!("{}/.cache/foldlings/playwright", std::env::var("HOME").unwrap_or_default()));
    let ok = dir.join("simulate.mjs").exists()
        && Path::new(&pw).join("node_modules/playwright-core").exists()
        && Command::new("node").arg("--version").output().is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("FOLDLINGS_REQUIRE_ORIGAMI_SIM").is_none(),
            "FOLDLINGS_REQUIRE_ORIGAMI_SIM is set but Origami Simulator's harness ({}), node or playwright-core ({pw}) is missing",
            dir.display()
        );
        eprintln!("Origami Simulator's harness, node or playwright-core not found: skipping");
        return None;
    }
    Some((dir, pw))
}

/// The other angle, besides 90°, at which Origami Simulator must fold each file to its folded
/// form: half open, where every fold is mid-turn (a mirror image or a wrong sign shows most).
const SIM_OTHER_ANGLE: f64 = 45.0;

/// Origami Simulator's solver with creases and panels stiffer than its defaults (0.7 each):
/// on curved cuts (freeforms, the garden) the defaults are still creeping after 50 000 steps
/// (0.3–2.8 mm from any shape, the script's verdict INCONCLUSIVE), while these settle in 20–90
/// thousand. They change how fast it gets there, not where: the verdict compares the shape it
/// settles in with the file's folded form (≤ 0.1 mm RMS) and fits the mirror image too.
const SIM_SOLVER: [&str; 6] = ["--crease", "2", "--panel", "2", "--steps", "150000"];

/// What Origami Simulator made of one design: the RMS (mm) between its physics and the file's
/// folded form at 90° and at [`SIM_OTHER_ANGLE`].
fn origami_sim_check(sim: &(PathBuf, String), dir: &Path, name: &str, d: &Design) -> [f64; 2] {
    let (tools, pw) = sim;
    let design = write(dir, &format!("{name}.json"), &d.to_json());
    let mut rms = [f64::NAN; 2];
    for (k, angle) in [90.0, SIM_OTHER_ANGLE].into_iter().enumerate() {
        let fold = dir.join(format!("{name}_{angle}.fold"));
        let o =
            run(&["export", design.to_str().unwrap(), "--fold", fold.to_str().unwrap(), "--angle", &angle.to_string()]);
        assert!(o.status.success(), "{name}: export at {angle}°: {}", text(&o));
        if k == 0 {
            // File › Import, as a person opens it.
            let o = sim_run(
                || {
                    Command::new("node")
                        .arg(tools.join("ui_import_check.mjs"))
                        .arg(&fold)
                        .env("PW_DIR", pw)
                        .output()
                        .expect("node runs")
                },
                |o| text(o).contains("\"opened\":"),
            );
            let out = text(&o);
            assert!(
                o.status.success() && out.contains("\"opened\":true"),
                "{name}: Origami Simulator's File › Import did not open it: {out}"
            );
        }
        let json = dir.join(format!("{name}_{angle}.sim.json"));
        let o = sim_run(
            || {
                let _ = std::fs::remove_file(&json);
                Command::new("node")
                    .arg(tools.join("simulate.mjs"))
                    .arg(&fold)
                    .args(["--json", json.to_str().unwrap()])
                    .args(SIM_SOLVER)
                    .env("PW_DIR", pw)
                    .output()
                    .expect("node runs")
            },
            |_| json.exists(),
        );
        assert!(o.status.success(), "{name} at {angle}°: simulate.mjs failed: {}", text(&o));
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).expect("simulate.mjs wrote its JSON"))
            .expect("its JSON parses");
        let r = v["rmsMm"].as_f64().unwrap_or(f64::NAN);
        assert!(
            v["verdict"] == "AGREES" && r <= 0.1,
            "{name} at {angle}°: Origami Simulator folds the crease pattern {r} mm RMS from the file's folded form (mirror image {} mm), verdict {}",
            v["mirrorRmsMm"],
            v["verdict"]
        );
        rms[k] = r;
    }
    rms
}

/// Runs a harness script up to three times while `answered` says it gave no answer at all (the
/// browser or its local page server did not come up: "net::ERR_CONNECTION_REFUSED" was seen
/// once in 40 runs on a loaded machine). An answer, whatever it says, is final.
fn sim_run(run: impl Fn() -> Output, answered: impl Fn(&Output) -> bool) -> Output {
    let mut o = run();
    for _ in 0..2 {
        if answered(&o) {
            break;
        }
        eprintln!(
            "origami simulator's harness gave no answer, trying again: {}",
            text(&o).lines().take(4).collect::<Vec<_>>().join(" / ")
        );
        o = run();
    }
    o
}

/// Runs the check on `names` two at a time (each is a browser) and prints each RMS.
fn origami_sim_on(names: &[&str]) {
    let Some(sim) = origami_sim() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut all = designs();
    all.push((
        "towers",
        Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples/towers.json"))
            .expect("example loads"),
    ));
    let chosen: Vec<(&str, Design)> = all.into_iter().filter(|(n, _)| names.is_empty() || names.contains(n)).collect();
    assert!(names.is_empty() || chosen.len() == names.len(), "every named design exists");
    let (a, b) = chosen.split_at(chosen.len() / 2);
    std::thread::scope(|s| {
        for half in [a, b] {
            let (sim, dir) = (&sim, dir.path());
            s.spawn(move || {
                for (name, d) in half {
                    let [r90, r] = origami_sim_check(sim, dir, name, d);
                    eprintln!("origami simulator: {name}: RMS {r90:.4} mm at 90°, {r:.4} mm at {SIM_OTHER_ANGLE}°");
                }
            });
        }
    });
}

/// The three built-in examples and one design of each other kind (freeform, V-folds, and a
/// design with holes, polygons and V-folds together) open in Origami Simulator and fold to
/// their own folded form. All of them: `origami_simulator_folds_every_test_design`.
#[test]
fn origami_simulator_opens_and_folds_the_examples() {
    origami_sim_on(&["city", "garden", "towers", "freeform", "vfold_asym", "mixed"]);
}

/// Every test design and example in Origami Simulator (about 3 minutes):
/// `cargo test --test cli -- --ignored origami_simulator_folds_every_test_design`.
#[test]
#[ignore = "slow: about 3 minutes of headless Origami Simulator"]
fn origami_simulator_folds_every_test_design() {
    origami_sim_on(&[]);
}

/// Rabbit Ear (`tests/rabbitear.mjs`, rabbit-ear from npm in `RABBIT_EAR_DIR`, default
/// `~/.cache/foldlings/rabbit-ear`, installed by `scripts/browser-setup`) reads the FOLD export
/// of every test design and example, with cuts either way, at 90° and 45°: it keeps the file's
/// faces, finds them all counter-clockwise and its edge and face adjacency consistent.
#[test]
fn rabbit_ear_reads_every_fold_export_with_the_same_faces() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let re = std::env::var("RABBIT_EAR_DIR")
        .unwrap_or_else(|_| format!("{}/.cache/foldlings/rabbit-ear", std::env::var("HOME").unwrap_or_default()));
    if !Path::new(&re).join("node_modules/rabbit-ear").exists()
        || Command::new("node").arg("--version").output().is_err()
    {
        assert!(
            std::env::var_os("FOLDLINGS_REQUIRE_ORIGAMI_SIM").is_none(),
            "FOLDLINGS_REQUIRE_ORIGAMI_SIM is set but rabbit-ear ({re}) or node is missing"
        );
        eprintln!("rabbit-ear or node not found: skipping");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let mut all = designs();
    all.push(("towers", Design::load(&dir.join("assets/examples/towers.json")).expect("example loads")));
    for (name, d) in all {
        let design = write(tmp.path(), &format!("{name}.json"), &d.to_json());
        for angle in ["90", "45"] {
            for cuts in ["border", "cut"] {
                let fold = tmp.path().join(format!("{name}_{angle}_{cuts}.fold"));
                let o = run(&[
                    "export",
                    design.to_str().unwrap(),
                    "--fold",
                    fold.to_str().unwrap(),
                    "--angle",
                    angle,
                    "--fold-cuts",
                    cuts,
                ]);
                assert!(o.status.success(), "{name}: export: {}", text(&o));
                let o = Command::new("node")
                    .arg(dir.join("tests/rabbitear.mjs"))
                    .arg(&fold)
                    .env("RABBIT_EAR_DIR", &re)
                    .output()
                    .expect("node runs");
                let out = text(&o);
                assert!(
                    o.status.success() && out.contains("\"agrees\":true"),
                    "{name} at {angle}° (cuts as {cuts}): Rabbit Ear: {out}"
                );
                let faces = serde_json::from_slice::<serde_json::Value>(&std::fs::read(&fold).unwrap()).unwrap()["faces_vertices"].as_array().unwrap().len();
                assert!(
                    out.contains(&format!("\"faces\":{faces},")),
                    "{name}: Rabbit Ear finds the file's {faces} faces: {out}"
                );
            }
        }
    }
}

#[test]
fn check_prints_where_a_refusal_is_in_millimetres() {
    let dir = tempfile::tempdir().unwrap();
    // Two holes 0.8 mm apart: hole 1's left cut (x = 40.8) and hole 0's right cut (x = 40).
    let close = boxes((148.0, 210.0), &[([20., 20.], [40., 40.]), ([40.8, 25.], [60., 40.])]);
    let p = write(dir.path(), "close.json", &close.to_json());
    let o = run(&["check", p.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "refused: {t}");
    let lines: Vec<&str> = t.lines().collect();
    let i = lines
        .iter()
        .position(|l| l.contains("feature 1 (box) refused: a cut of feature 1 comes 0.80 mm from a cut of feature 0"))
        .unwrap_or_else(|| panic!("the refusal as before: {t}"));
    let at = lines.get(i + 1).copied().unwrap_or_default();
    let nums: Vec<f64> = at
        .strip_prefix("at ")
        .unwrap_or_else(|| panic!("the next line says where: {t}"))
        .split(" mm")
        .filter_map(|s| {
            s.trim().trim_start_matches("and").trim().strip_prefix('(')?.strip_suffix(')').map(str::to_string)
        })
        .flat_map(|s| s.split(", ").map(|n| n.parse::<f64>().unwrap_or(f64::NAN)).collect::<Vec<_>>())
        .collect();
    assert_eq!(nums.len(), 4, "two points, x and y in mm: {at:?}");
    let (p, q) = ((nums[0], nums[1]), (nums[2], nums[3]));
    assert!((p.0 - 40.8).abs() < 0.006 && (q.0 - 40.0).abs() < 0.006, "on hole 1's cut, then on hole 0's: {at:?}");
    assert!(
        (p.1 - q.1).abs() < 0.006 && (25.0 - 0.006..=40.006).contains(&p.1),
        "straight across the gap, where both cuts run: {at:?}"
    );
    assert!(at.contains(" mm and (") && at.ends_with(" mm"), "millimetres, two places: {at:?}");
    // A refusal with no single place prints no location line: folds dragged on a hole (a
    // polygon that spans no fold).
    let dragged = design_json(r#"[{"kind":"polygon","points":[[50,30],[90,30],[90,60],[50,60]],"top_fold":40}]"#);
    let p = write(dir.path(), "dragged.json", &dragged.to_json());
    let o = run(&["check", p.to_str().unwrap()]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "refused: {t}");
    assert!(
        t.contains("feature 0 (polygon) refused: it spans no fold, so it is a hole and has no folds to drag"),
        "{t}"
    );
    assert!(!t.lines().any(|l| l.starts_with("at (")), "no place to give: {t}");
}

/// The `at (x, y) mm` line of a `foldlings check` refusal, as points.
fn places_printed(t: &str) -> Vec<(f64, f64)> {
    let Some(at) = t.lines().find_map(|l| l.strip_prefix("at ")) else { return vec![] };
    at.split(" and ")
        .filter_map(|p| {
            let xy = p.trim().strip_prefix('(')?.strip_suffix(" mm")?.strip_suffix(')')?;
            let (x, y) = xy.split_once(", ")?;
            Some((x.parse().ok()?, y.parse().ok()?))
        })
        .collect()
}

#[test]
fn check_prints_where_every_kind_of_placed_refusal_is() {
    let dir = tempfile::tempdir().unwrap();
    // (what, features, the words of the check's line, the spots: each printed place within 0.5 mm)
    let cases: [(&str, &str, &str, &[(f64, f64)]); 6] = [
        (
            "a box's top 0.3 mm below box 0's top fold (y = 50)",
            r#"[{"kind":"box","from":[20,50],"to":[128,150]},{"kind":"box","from":[40,50.3],"to":[100,120]}]"#,
            "feature 1 (box) refused: its top edge is 0.30 mm from a fold at y = 50.00",
            &[(70.0, 50.3), (70.0, 50.0)],
        ),
        (
            "a box across hole 0's right side",
            r#"[{"kind":"box","from":[10,10],"to":[30,30]},{"kind":"box","from":[20,20],"to":[40,40]}]"#,
            "feature 1 (box) refused: it overlaps hole 0",
            &[(30.0, 20.0)],
        ),
        (
            "a box inside hole 0",
            r#"[{"kind":"box","from":[10,10],"to":[30,30]},{"kind":"box","from":[15,15],"to":[20,20]}]"#,
            "it lies inside hole 0",
            &[(15.0, 15.0)],
        ),
        (
            "a box past the sheet's right edge",
            r#"[{"kind":"box","from":[140,100],"to":[150,110]}]"#,
            "extends past the sheet",
            &[(150.0, 105.0), (148.0, 105.0)],
        ),
        (
            "a V-fold's cut ending 0.5 mm from the fold",
            r#"[{"kind":"vfold","cut":[[74,104.5],[74,145]],"point":[34,105]}]"#,
            "feature 0 (vfold) refused: the cut's start (74.0, 104.5) is 0.50 mm from the fold",
            &[(74.0, 104.5)],
        ),
        (
            "a box over a whole hole",
            r#"[{"kind":"box","from":[10,10],"to":[30,30]},{"kind":"box","from":[5,5],"to":[50,50]}]"#,
            "it would hide feature 0 completely",
            &[(10.0, 10.0)],
        ),
    ];
    for (what, features, words, spots) in cases {
        let p = write(dir.path(), "placed.json", &design_json(features).to_json());
        let o = run(&["check", p.to_str().unwrap()]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(1), "{what}: refused: {t}");
        assert!(t.contains(words), "{what}: want {words:?} in {t}");
        let got = places_printed(&t);
        assert_eq!(got.len(), spots.len(), "{what}: one printed place per spot: {t}");
        for (g, s) in got.iter().zip(spots) {
            let off = (g.0 - s.0).hypot(g.1 - s.1);
            assert!(off <= 0.5, "{what}: printed ({}, {}) is {off:.2} mm from ({}, {}): {t}", g.0, g.1, s.0, s.1);
        }
    }
}

/// Hand-drawn input through the real binary and the independent FOLD checker: 24 trembling
/// strokes (four of each kind, up to 0.5 mm of tremor, fixed seeds) and 9 tapped polygons, each
/// on its own card; every one accepted exports a FOLD file that foldcheck passes at five angles.
#[test]
fn hand_drawn_strokes_and_polygons_that_are_accepted_pass_foldcheck_at_five_angles() {
    use foldlings_core::testing::{HandPolygon, HandShape, Rng, hand_polygon, hand_stroke};
    let Some(tools) = tools() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng::new(14);
    let mut shapes: Vec<(String, FeatureSpec)> = vec![];
    for k in 0..4 {
        for kind in HandShape::ALL {
            let tremor = 0.5 * k as f64 / 3.0;
            shapes.push((
                format!("{}_{k}", kind.name()),
                FeatureSpec::Freeform { points: hand_stroke(&mut rng, kind, 148.0, 210.0, tremor) },
            ));
        }
    }
    for k in 0..3 {
        for kind in HandPolygon::ALL {
            shapes.push((
                format!("{}_{k}", kind.name()),
                FeatureSpec::Polygon { points: hand_polygon(&mut rng, kind, 148.0, 210.0, 0.4) },
            ));
        }
    }
    let mut accepted = 0;
    for (name, spec) in &shapes {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(spec.clone());
        if Model::solve(&d).is_err() {
            continue;
        }
        accepted += 1;
        let design = write(dir.path(), &format!("{name}.json"), &d.to_json());
        for angle in CHECK_ANGLES {
            let fold = dir.path().join(format!("{name}_{angle}.fold"));
            let o = run(&[
                "export",
                design.to_str().unwrap(),
                "--fold",
                fold.to_str().unwrap(),
                "--angle",
                &angle.to_string(),
            ]);
            assert!(o.status.success(), "{name} at {angle}°: export: {}", text(&o));
            let fc = Command::new("python3")
                .arg(tools.join("foldcheck.py"))
                .arg(&fold)
                .args(["--angle", &angle.to_string()])
                .output()
                .expect("python3 runs");
            assert!(fc.status.success(), "{name} at {angle}°: foldcheck: {}", text(&fc));
        }
    }
    assert!(accepted * 100 >= shapes.len() * 90, "most hand-drawn shapes are accepted: {accepted} of {}", shapes.len());
}

/// The kiosk's flags (the app's command line) are checked before any window opens.
#[cfg(feature = "app")]
#[test]
fn kiosk_flags_are_checked_before_any_window_opens() {
    let bin = env!("CARGO_BIN_EXE_foldlings");
    let cases: [(&[&str], &str); 5] = [
        (&["--kiosk", "--idle-minutes", "0"], "--idle-minutes must be between 1 and 1440, got 0"),
        (&["--kiosk", "--idle-minutes", "soon"], "whole number of minutes above 0"),
        (&["--kiosk", "--idle-minutes", "-3"], "whole number of minutes above 0"),
        (&["--export-dir", "/tmp/somewhere"], "--kiosk"),
        (&["--idle-minutes", "5"], "--kiosk"),
    ];
    for (args, want) in cases {
        let out = std::process::Command::new(bin)
            .args(args)
            .env("FOLDLINGS_DATA_DIR", std::env::temp_dir())
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?} exits 2: {err}");
        assert!(err.contains(want), "{args:?} says {want:?}: {err}");
    }
}

/// `foldlings 'https://…#d=…'` opens the link's card in the app; a link that would open nothing
/// says why and exits 2 before any window opens (no display is given here: a link that got
/// through would fail differently, without these words). Only the app takes a link.
#[cfg(feature = "app")]
#[test]
fn a_design_link_that_opens_nothing_says_why_before_any_window() {
    let city = Design::from_json(include_str!("../assets/examples/city.json")).unwrap();
    let good = foldlings_core::link::encode(&city).expect("the city's link");
    let mut bad = Design::new(148.0, 210.0);
    bad.features.push(FeatureSpec::Box { from: [-10.0, 50.0], to: [60.0, 150.0] });
    assert!(Model::solve(&bad).is_err(), "precondition: the box across the card's edge does not fold");
    let unfoldable = foldlings_core::link::encode(&bad).unwrap();
    let long = format!("https://foldlings.app/#d={}", "A".repeat(foldlings_core::link::MAX_LINK_CHARS));
    let cases = [
        (good[..good.len() - 30].to_string(), "damaged"),
        (good.replacen("#d=", "#d=%", 1), "character"),
        (long, "characters long"),
        (unfoldable, "does not fold"),
    ];
    for (link, want) in cases {
        let o = bin().arg(&link).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().expect("the binary runs");
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{want}: exit 2: {t}");
        assert!(t.contains("could not open the link") && t.contains(want), "{want}: the reason: {t}");
        assert!(!t.contains("panicked"), "{want}: no panic: {t}");
    }
    let o = bin()
        .args(["--kiosk", &good])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("the binary runs");
    assert!(o.status.code() == Some(2) && text(&o).contains("kiosk"), "no link in kiosk mode: {}", text(&o));
}
