//! Tests of the cutter sheets' layout and writer (`lib.rs`).

use super::*;
use foldlings_core::design::{Design, FeatureSpec};

#[test]
fn shelf_layout_fills_rows_and_names_what_does_not_fit() {
    let p = layout(&[(148.0, 210.0), (148.0, 210.0), (148.0, 210.0), (100.0, 100.0)], (600.0, 500.0)).unwrap();
    assert_eq!(p[0], (10.0, 10.0));
    assert_eq!(p[1], (163.0, 10.0), "10 + 148 + 5");
    assert_eq!(p[2], (316.0, 10.0));
    assert_eq!(p[3], (469.0, 10.0), "the small card still fits in the first row");
    let p = layout(&[(300.0, 100.0), (300.0, 100.0)], (600.0, 500.0)).unwrap();
    assert_eq!(p[1], (10.0, 115.0), "a new row below the tallest of the first");
    assert_eq!(layout(&[(300.0, 100.0); 5], (600.0, 300.0)), Err(2), "two rows of one fit, the third card does not");
    assert_eq!(layout(&[(700.0, 100.0)], (600.0, 300.0)), Err(0), "too wide for any row");
}

#[test]
fn every_design_lands_in_its_layer_moved_into_place() {
    let mut a = Design::new(148.0, 210.0);
    a.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 125.] });
    let b = Design::new(100.0, 150.0);
    let (ma, mb) = (Model::solve(&a).unwrap(), Model::solve(&b).unwrap());
    for flavor in Flavor::ALL {
        let s = svg_sheet(&[(&ma, None), (&mb, None)], (600.0, 400.0), flavor).unwrap();
        assert!(s.contains("width=\"600mm\" height=\"400mm\" viewBox=\"0 0 600 400\""), "{flavor:?}");
        assert_eq!(s.matches("translate(").count() % 2, 0, "{flavor:?}: each layer holds both designs");
        assert!(s.contains("translate(10 10)") && s.contains("translate(163 10)"), "{flavor:?}: placed by the layout");
        let single = svg_flavored(&ma, None, flavor, false).unwrap();
        let paths = |t: &str| t.matches("<path").count();
        assert_eq!(
            paths(&s),
            paths(&single) + paths(&svg_flavored(&mb, None, flavor, false).unwrap()),
            "{flavor:?}: nothing lost"
        );
    }
    let e = svg_sheet(&[(&ma, None), (&ma, None)], (300.0, 230.0), Flavor::Print).unwrap_err();
    assert!(matches!(e, SvgError::SheetFull { index: 1, sheet: (300.0, 230.0), .. }), "{e:?}");
    assert!(e.to_string().contains("design 2"), "{e}");
}

#[test]
fn fold_export_has_no_zero_length_edges() {
    for n in [10, 100] {
        let m = Model::solve(&foldlings_core::testing::mixed(n)).expect("the mixed design folds");
        let v = fold(&m, 90.0, None);
        let coords = v["vertices_coords"].as_array().expect("vertices");
        let edges = v["edges_vertices"].as_array().expect("edges");
        let at = |i: &serde_json::Value| {
            let c = &coords[i.as_u64().expect("index") as usize];
            (c[0].as_f64().unwrap(), c[1].as_f64().unwrap())
        };
        for (k, e) in edges.iter().enumerate() {
            let (a, b) = (at(&e[0]), at(&e[1]));
            let len = (a.0 - b.0).hypot(a.1 - b.1);
            assert!(len > 1e-7, "mixed({n}) edge {k} is {len} mm long: {a:?} {b:?}");
        }
    }
}
