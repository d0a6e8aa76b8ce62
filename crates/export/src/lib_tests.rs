//! Tests of the SVG and FOLD writers and the atomic file write (`lib.rs`).

use super::*;
use foldlings_core::design::{Design, FeatureSpec};
use glam::DVec3;
use serde_json::json;

fn model() -> Model {
    let mut d = Design::new(148.0, 210.0);
    d.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 130.] });
    Model::solve(&d).unwrap()
}

/// The old definition of [`num`]: the shortest decimal of the value rounded to 0.1 µm.
fn num_by_formatting(v: f64) -> String {
    let r = (v * 1e4).round() / 1e4;
    if r == 0.0 { "0".into() } else { r.to_string() }
}

#[test]
fn numbers_are_written_as_float_formatting_would() {
    let mut state = 12345u64;
    let mut values = vec![
        0.0,
        -0.0,
        0.00004,
        -0.00004,
        0.00005,
        -0.00005,
        1.0,
        -1.0,
        0.1,
        0.25,
        105.0,
        1e-4,
        123.45678,
        -7.00001,
        9.99995,
        99999.99999,
        1e8 + 0.1234,
        1e9 - 1e-4,
        4e9,
        1e12,
        1e20,
        -3e15,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for _ in 0..20000 {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        let scale = 10f64.powi((state % 12) as i32 - 3);
        values.push((u - 0.3) * scale);
        // Values on and next to the rounding boundaries.
        let k = ((u - 0.5) * 4e6).round();
        values.push((k + 0.5) / 1e4);
        values.push(k / 1e4);
    }
    for v in values {
        let mut s = String::new();
        write_num(&mut s, v);
        assert_eq!(s, num_by_formatting(v), "writing {v:e}");
    }
}

#[test]
fn svg_has_mm_units_groups_and_patterns() {
    let s = svg(&model(), Some("a <b>"));
    assert!(s.contains("width=\"148mm\" height=\"210mm\" viewBox=\"0 0 148 210\""), "{s}");
    for id in ["cut", "mountain", "valley"] {
        assert!(s.contains(&format!("<g id=\"{id}\"")), "group {id}");
    }
    assert!(
        s.contains(&format!("stroke-dasharray=\"{MOUNTAIN_DASH}\""))
            && s.contains(&format!("stroke-dasharray=\"{VALLEY_DASH}\""))
    );
    assert!(s.contains("a &lt;b&gt;"), "title escaped");
    let mountain = s.split("<g id=\"mountain\"").nth(1).unwrap().split("</g>").next().unwrap();
    assert_eq!(mountain.matches("<path").count(), 1, "one mountain fold (the middle)");
}

/// The body of group `id` in an SVG.
fn group<'a>(s: &'a str, id: &str) -> &'a str {
    let open = format!("<g id=\"{id}\"");
    s.split(open.as_str()).nth(1).unwrap_or_else(|| panic!("no group {id} in {s}")).split("</g>").next().unwrap()
}

#[test]
fn print_flavour_is_todays_svg_and_the_scale_bar_is_opt_in() {
    let m = model();
    assert_eq!(svg_flavored(&m, Some("t"), Flavor::Print, false).unwrap(), svg(&m, Some("t")), "print is unchanged");
    let s = svg_flavored(&m, Some("t"), Flavor::Print, true).unwrap();
    let bar = group(&s, "scale");
    assert!(bar.contains("M5 205 L55 205"), "50 mm long, 5 mm from the bottom-left corner: {bar}");
    assert!(bar.contains(">50 mm</text>"), "{bar}");
    assert_eq!(
        s.replace(&s[s.find("  <g id=\"scale\"").unwrap()..s.rfind("</svg>").unwrap()], ""),
        svg(&m, Some("t")),
        "only the bar is added"
    );
    let e = svg_flavored(&m, None, Flavor::Laser, true).unwrap_err();
    assert_eq!(e, SvgError::ScaleBarFlavor(Flavor::Laser));
    assert!(e.to_string().contains("only for --svg-flavor print"), "{e}");
    let small = Model::solve(&Design::new(40.0, 80.0)).unwrap();
    let e = svg_flavored(&small, None, Flavor::Print, true).unwrap_err();
    assert_eq!(e, SvgError::ScaleBarTooSmall { width: 40.0, height: 80.0 });
    assert!(e.to_string().contains("too small"), "{e}");
}

#[test]
fn laser_and_plotter_flavours_have_their_layers_colours_and_perforations() {
    let m = model();
    for (flavor, ids, colours, width) in [
        (Flavor::Laser, ["cut", "mountain", "valley"], [LASER_CUT, LASER_MOUNTAIN, LASER_VALLEY], "0.01"),
        (
            Flavor::Plotter,
            ["cut", "score-mountain", "score-valley"],
            [PLOTTER_CUT, PLOTTER_MOUNTAIN, PLOTTER_VALLEY],
            "0.1",
        ),
    ] {
        let s = svg_flavored(&m, None, flavor, false).unwrap();
        assert!(s.contains("width=\"148mm\" height=\"210mm\" viewBox=\"0 0 148 210\""), "{flavor:?}: mm units");
        let p = flavor.profile().unwrap();
        for (id, colour) in ids.iter().zip(colours) {
            let head = s.split(&format!("<g id=\"{id}\"")).nth(1).unwrap().split('>').next().unwrap();
            assert!(
                head.contains(&format!("stroke=\"{colour}\"")) && head.contains(&format!("stroke-width=\"{width}\"")),
                "{flavor:?} {id}: {head}"
            );
            assert!(head.contains(&format!("inkscape:label=\"{id}\"")), "a layer: {head}");
        }
        let cut = group(&s, "cut");
        assert!(!cut.contains("dasharray"), "{flavor:?}: cuts solid");
        assert_eq!(
            cut.matches("<path").count(),
            4 + 2 + 2 + 2,
            "{flavor:?}: the sheet edge in 6 pieces (split by the master fold), the two sides in 2 each: {cut}"
        );
        let mountain = group(&s, ids[1]);
        assert_eq!(mountain.matches("<path").count(), 1, "{flavor:?}: the middle fold");
        // The middle fold runs 44..104 at y = 105 and stops short of both side cuts.
        let a = num(44.0 + p.cut_fold);
        let b = num(104.0 - p.cut_fold);
        assert!(
            mountain.contains(&format!("M{a} 105 L{b} 105")),
            "{flavor:?}: shortened by {}: {mountain}",
            p.cut_fold
        );
        for (g, sense) in [(ids[1], Sense::Mountain), (ids[2], Sense::Valley)] {
            for path in group(&s, g).split("<path").skip(1) {
                let dash: Vec<f64> = path
                    .split("stroke-dasharray=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .split(',')
                    .map(|v| v.parse().unwrap())
                    .collect();
                assert_eq!(dash.len(), if sense == Sense::Mountain { 2 } else { 4 }, "{flavor:?} {g}: {path}");
                assert!(
                    dash.iter().step_by(2).all(|&d| d >= p.min_edge - 1e-3),
                    "{flavor:?}: dashes ≥ {}: {dash:?}",
                    p.min_edge
                );
                assert!(
                    dash.iter().skip(1).step_by(2).all(|&d| d >= fabrication::min_gap(p) - 1e-3),
                    "{flavor:?}: gaps: {dash:?}"
                );
            }
        }
    }
    assert_eq!(Flavor::parse("Laser"), Some(Flavor::Laser));
    assert_eq!(Flavor::parse("pdf"), None);
    let of = |p: &str| Flavor::of_profile(&serde_json::from_value(serde_json::json!(p)).expect("any name"));
    assert_eq!(
        [of("hand"), of("laser"), of("Plotter"), of("waterjet")],
        [Flavor::Print, Flavor::Laser, Flavor::Plotter, Flavor::Print],
        "a design's profile gives its DXF's flavour"
    );
}

/// The FOLD file as [`fold`] built it before [`fold_file`]: a `Value` tree put together
/// field by field.
fn fold_by_value(m: &Model, theta: f64, title: Option<&str>) -> Value {
    let mesh = folded::mesh(m, theta, FLATTEN_TOL);
    let r = |v: f64| (v * 1e6).round() / 1e6;
    let h = m.sketch.card.height;
    let v2: Vec<Value> = mesh.v2.iter().map(|p| json!([r(p.x), r(h - p.y)])).collect();
    let v3: Vec<Value> = mesh.v3.iter().map(|p| json!([r(p.x), r(p.y), r(p.z)])).collect();
    let ev: Vec<Value> = mesh.edges.iter().map(|e| json!([e.a, e.b])).collect();
    let ea: Vec<&str> =
        mesh.edges.iter().map(|e| if e.assign == Assign::Cut { "B" } else { e.assign.letter() }).collect();
    let fa: Vec<Value> = mesh.edges.iter().map(|e| json!(r(e.angle))).collect();
    let faces: Vec<Value> = mesh.faces.iter().map(|f| json!(f.iter().rev().collect::<Vec<_>>())).collect();
    let attrs = vec!["2D"];
    json!({
        "file_spec": 1.2,
        "file_creator": concat!("Foldlings ", env!("CARGO_PKG_VERSION")),
        "file_title": title.unwrap_or("Foldlings pop-up card"),
        "file_classes": ["singleModel"],
        "frame_title": "crease pattern",
        "frame_classes": ["creasePattern"],
        "frame_attributes": attrs,
        "frame_unit": "mm",
        "vertices_coords": v2,
        "edges_vertices": ev,
        "edges_assignment": ea,
        "edges_foldAngle": fa,
        "faces_vertices": faces,
        "foldlings:openingAngle": theta,
        "file_frames": [{
            "frame_title": format!("folded form at {theta}°"),
            "frame_classes": ["foldedForm"],
            "frame_attributes": ["3D"],
            "frame_parent": 0,
            "frame_inherit": true,
            "frame_unit": "mm",
            "vertices_coords": v3,
        }],
    })
}

#[test]
fn fold_text_is_the_text_of_the_value_built_field_by_field() {
    let designs = [
        foldlings_core::testing::mixed(12),
        foldlings_core::testing::nested(5),
        foldlings_core::testing::side_by_side(3),
    ];
    for (k, d) in designs.iter().enumerate() {
        let m = Model::solve(d).expect("the generated design folds");
        for (theta, title) in [(90.0, None), (0.0, Some("A \"title\" ✓")), (37.5, None), (180.0, Some("x"))] {
            let want = fold_by_value(&m, theta, title);
            let file = fold_file(&m, theta, title);
            assert_eq!(serde_json::to_string(&file).unwrap(), want.to_string(), "design {k} at {theta}°: compact text");
            assert_eq!(fold_text(&m, theta, title), want.to_string(), "design {k} at {theta}°: fold_text");
            assert_eq!(
                serde_json::to_vec_pretty(&file).unwrap(),
                serde_json::to_vec_pretty(&want).unwrap(),
                "design {k} at {theta}°: pretty text"
            );
            assert_eq!(fold(&m, theta, title), want, "design {k} at {theta}°: the value");
        }
    }
}

#[test]
fn json_numbers_and_strings_are_serde_jsons() {
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    let mut values = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        1.2,
        90.0,
        37.5,
        1e-5,
        -1e-5,
        9.99e-6,
        1e-6,
        1e-7,
        123456.789012,
        999_999_999.999_999,
        1e9,
        1e15,
        1e16,
        1e300,
        5e-324,
    ];
    for _ in 0..200_000 {
        let r = next();
        // Rounded to 10⁻⁶ as the FOLD fields are, at every scale, and raw doubles.
        let scale = 10f64.powi((r % 13) as i32 - 6);
        let v = (((r >> 8) % 2_000_000_000) as f64 - 1e9) * scale / 1e3;
        values.push((v * 1e6).round() / 1e6);
        values.push(f64::from_bits(next()));
    }
    for v in values.into_iter().filter(|v| v.is_finite()) {
        let mut j = Json(vec![]);
        j.float(v);
        assert_eq!(
            String::from_utf8(j.0).unwrap(),
            serde_json::to_string(&v).unwrap(),
            "the number {v:e} ({:#x})",
            v.to_bits()
        );
    }
    for s in ["", "plain", "A \"title\" ✓", "back\\slash", "tab\there", "line\nbreak", "\u{1}", "°é漢"] {
        let mut j = Json(vec![]);
        j.str(s);
        assert_eq!(String::from_utf8(j.0).unwrap(), serde_json::to_string(s).unwrap(), "the string {s:?}");
    }
    for n in [0usize, 7, 10, 99, 1_000_000, usize::MAX] {
        let mut j = Json(vec![]);
        j.uint(n);
        assert_eq!(String::from_utf8(j.0).unwrap(), n.to_string(), "the count {n}");
    }
}

#[test]
fn fold_has_the_spec_fields() {
    let f = fold(&model(), 90.0, None);
    assert_eq!(f["file_spec"], json!(1.2));
    assert_eq!(f["frame_unit"], "mm");
    assert_eq!(f["frame_classes"], json!(["creasePattern"]));
    assert_eq!(f["file_frames"][0]["frame_classes"], json!(["foldedForm"]));
    assert_eq!(f["file_frames"][0]["frame_parent"], 0);
    let n = f["vertices_coords"].as_array().unwrap().len();
    assert_eq!(f["file_frames"][0]["vertices_coords"].as_array().unwrap().len(), n, "3D per vertex");
    assert_eq!(f["edges_vertices"].as_array().unwrap().len(), f["edges_assignment"].as_array().unwrap().len());
    assert_eq!(f["faces_vertices"].as_array().unwrap().len(), 4);
}

/// Newell's normal of a ring of 3D points (its length is twice the area).
fn newell(ring: &[[f64; 3]]) -> DVec3 {
    let mut n = DVec3::ZERO;
    for (i, a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        n += DVec3::new((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
    }
    n
}

#[test]
fn fold_is_upright_and_right_handed_by_folds_convention() {
    let d = foldlings_core::design::Design::new(148.0, 210.0);
    let m = Model::solve(&d).expect("an empty card folds");
    for cuts in FoldCuts::ALL {
        let f = serde_json::to_value(fold_file_with(&m, 90.0, None, cuts)).unwrap();
        let v2: Vec<[f64; 2]> = serde_json::from_value(f["vertices_coords"].clone()).unwrap();
        let v3: Vec<[f64; 3]> = serde_json::from_value(f["file_frames"][0]["vertices_coords"].clone()).unwrap();
        let faces: Vec<Vec<usize>> = serde_json::from_value(f["faces_vertices"].clone()).unwrap();
        assert_eq!(faces.len(), 2, "{cuts:?}: backdrop and base");
        // y up: the backdrop (the design's top half, y < 105 there) is above the base here.
        let top_left = v2.iter().position(|p| p[0] == 0.0 && p[1] == 210.0);
        assert!(top_left.is_some(), "{cuts:?}: the sheet's top-left corner is at (0, 210), y up: {v2:?}");
        for ring in &faces {
            let area: f64 = (0..ring.len())
                .map(|i| {
                    let (a, b) = (v2[ring[i]], v2[ring[(i + 1) % ring.len()]]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum::<f64>()
                / 2.0;
            assert!(area > 0.0, "{cuts:?}: face {ring:?} runs counter-clockwise in the file's x, y (area {area})");
            // The face's top side (counter-clockwise) in 3D at 90°: the base's is up (+Y),
            // the backdrop's toward the viewer (+Z), the design side of both.
            let n = newell(&ring.iter().map(|&i| v3[i]).collect::<Vec<_>>()).normalize();
            let backdrop = ring.iter().all(|&i| v2[i][1] >= 105.0 - 1e-9);
            let want = if backdrop { DVec3::Z } else { DVec3::Y };
            assert!(
                (n - want).length() < 1e-9,
                "{cuts:?}: {} top side {n}, want {want}",
                if backdrop { "backdrop" } else { "base" }
            );
        }
        // Those sides turn toward each other: the master fold is a valley, +90° at 90°.
        let a: Vec<String> = serde_json::from_value(f["edges_assignment"].clone()).unwrap();
        let angles: Vec<f64> = serde_json::from_value(f["edges_foldAngle"].clone()).unwrap();
        let master: Vec<usize> = (0..a.len()).filter(|&e| a[e] == "V" || a[e] == "M").collect();
        assert_eq!(master.len(), 1, "{cuts:?}: one fold");
        assert_eq!(
            (a[master[0]].as_str(), angles[master[0]]),
            ("V", 90.0),
            "{cuts:?}: the master fold is a valley of +90°"
        );
    }
}

#[test]
fn cuts_are_borders_by_default_and_c_edges_on_request() {
    let m = model();
    let count = |f: &FoldFile, l: &str| f.edges_assignment.iter().filter(|&&a| a == l).count();
    let (b, c) = (fold_file(&m, 90.0, None), fold_file_with(&m, 90.0, None, FoldCuts::Cut));
    assert_eq!(count(&b, "C"), 0, "no C edge by default");
    assert!(count(&c, "C") > 0, "the test design has cuts");
    assert_eq!(count(&b, "B"), count(&c, "B") + count(&c, "C"), "each side of a cut is a B edge instead");
    assert_eq!(c.frame_attributes, vec!["2D", "cuts"], "the C file says it has cuts");
    assert_eq!(b.frame_attributes, vec!["2D"], "the B file has none");
    assert_eq!(b.vertices_coords, c.vertices_coords, "the same vertices either way");
    assert_eq!(FoldCuts::parse(" Cut "), Some(FoldCuts::Cut));
    assert_eq!(FoldCuts::parse("slit"), None);
}

#[test]
fn atomic_write_replaces_whole_files() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("out.svg");
    write_atomic(&p, b"one").unwrap();
    write_atomic(&p, b"two").unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"two");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary left behind");
    assert!(write_atomic(&dir.path().join("missing/x.svg"), b"x").is_err(), "missing folder is an error");
}
