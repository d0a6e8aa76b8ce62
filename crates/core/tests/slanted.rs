//! Boxes and shapes standing on a slanted fold (a V-fold's diagonal): drawn in the fold's frame,
//! their folds are parallel to it, they fold exactly at every opening (a parallelogram in
//! cross-section: each of their planes stays parallel to one side of the slanted fold), and
//! where that cannot be, the refusal says why in words. Lengths in mm, angles in degrees.

use foldlings_core::check;
use foldlings_core::design::Design;
use foldlings_core::kinematics;
use foldlings_core::model::{CHECK_ANGLES, EdgeKind, Model};
use foldlings_core::sketch::{FoldRole, Kind};
use foldlings_core::vfold::Diagonal;
use kurbo::{Point, Vec2};

const ANGLES: [f64; 7] = [0.0, 1.0, 30.0, 90.0, 150.0, 179.0, 180.0];

/// The V-fold whose diagonal A runs from (20, 105) to (100, 30).
const VFOLD: &str = r#"{"kind":"vfold","cut":[[100,30],[100,190]],"point":[20,105]}"#;

fn design(features: &str) -> Design {
    Design::from_json(&format!(
        r#"{{"foldlings":1,"name":"slanted","card":{{"width":148,"height":210}},"features":[{VFOLD},{features}]}}"#
    ))
    .expect("test design parses")
}

fn solved(name: &str, d: &Design) -> Model {
    let m = Model::solve(d).unwrap_or_else(|e| panic!("{name}: should fold, refused: {e}"));
    for theta in CHECK_ANGLES.iter().chain(ANGLES.iter()) {
        let v = check::invariants(&m, *theta);
        assert!(v.is_empty(), "{name} at {theta}°: invariants broken: {v:?}");
        let pose = kinematics::pose(&m, *theta);
        let gap = kinematics::worst_fold_gap(&m, &pose).map_or(0.0, |w| w.1);
        assert!(gap < 1e-9, "{name} at {theta}°: folds apart by {gap} mm");
    }
    m
}

/// The diagonal A of feature 0 (the V-fold), as a unit direction and its start.
fn diagonal_a(m: &Model) -> (usize, Point, Vec2) {
    let f = &m.features()[0];
    let k = *f.folds.iter().find(|&&k| m.sketch.folds[k].role == FoldRole::Diagonal(Diagonal::A)).unwrap();
    let l = m.sketch.folds[k].line;
    (k, l.p0, (l.p1 - l.p0).normalize())
}

/// Signed offset of `p` from the line of A, + to its right (toward the V-fold's plane AM).
fn offset(m: &Model, p: Point) -> f64 {
    let (_, o, u) = diagonal_a(m);
    u.cross(p - o)
}

/// The paper plane holding sheet point `p`.
fn plane_at(m: &Model, p: Point) -> usize {
    m.paper()
        .find(|&i| foldlings_core::geom::inside_rings(p, &m.graph.face_rings(i, foldlings_core::geom::FLATTEN_TOL)))
        .unwrap_or_else(|| panic!("no paper at {p:?}"))
}

#[test]
fn a_box_across_a_diagonal_stands_square_to_it_and_folds_as_a_parallelogram() {
    // Corners at 40 and 70 mm along A, 12 mm before it and 10 mm past it (in A's frame).
    let m = solved("box on A", &design(r#"{"kind":"box","from":[40.974,68.888],"to":[77.907,64.419]}"#));
    let (k, _, u) = diagonal_a(&m);
    let b = &m.features()[1];
    assert_eq!((b.kind, b.driving, b.parent, b.depth), (Kind::Box, Some(k), Some(0), 2), "the box stands on A");
    let want = [(FoldRole::Top, -12.0), (FoldRole::Middle, -2.0), (FoldRole::Bottom, 10.0)];
    for (&f, (role, v)) in b.folds.iter().zip(want) {
        let fold = &m.sketch.folds[f];
        assert_eq!(fold.role, role);
        let dir = (fold.line.p1 - fold.line.p0).normalize();
        assert!(dir.cross(u).abs() < 1e-12, "{role:?} fold parallel to A: {dir:?} vs {u:?}");
        for p in [fold.line.p0, fold.line.p1] {
            assert!((offset(&m, p) - v).abs() < 1e-3, "{role:?} fold {} mm from A, want {v}", offset(&m, p));
        }
        assert!((fold.line.length() - 30.0).abs() < 1e-3, "{role:?} fold 30 mm long: {}", fold.line.length());
        assert_eq!(fold.drive.len(), 1, "{role:?} driven through A");
        let (ta, tf) = (kinematics::fold_turn(&m.sketch.folds[k], 90.0), kinematics::fold_turn(fold, 90.0));
        assert!((ta - tf).abs() < 1e-12, "{role:?} turns by A's {ta}°, not {tf}°");
    }
    // In 3D each box plane stays parallel to one side of A (the backdrop or the V-fold's AM).
    let on = |along: f64, v: f64| {
        let (_, o, u) = diagonal_a(&m);
        o + u * along + Vec2::new(-u.y, u.x) * v
    };
    let (backdrop, am) = (plane_at(&m, on(55.0, -20.0)), plane_at(&m, on(20.0, 5.0)));
    let (roof, front) = (plane_at(&m, on(55.0, -7.0)), plane_at(&m, on(55.0, 4.0)));
    assert!(m.planes[roof].feature == Some(1) && m.planes[front].feature == Some(1), "the box's two planes");
    for theta in [1.0, 30.0, 90.0, 150.0, 179.0] {
        let pose = kinematics::pose(&m, theta);
        let n = |p: usize| kinematics::plane_frame(&pose, p).0;
        let (a, b) = (n(roof).cross(n(am)).length(), n(front).cross(n(backdrop)).length());
        assert!(a < 1e-9 && b < 1e-9, "θ {theta}: roof ∥ AM ({a}), front ∥ backdrop ({b})");
        assert!(n(roof).cross(n(backdrop)).length() > 1e-3, "θ {theta}: and the box really stands up");
    }
}

#[test]
fn a_polygon_across_a_diagonal_is_truncated_in_its_frame() {
    let m = solved(
        "triangle on A",
        &design(r#"{"kind":"polygon","points":[[45.99,66.927],[67.876,46.409],[71.98,72.718]]}"#),
    );
    let (k, _, u) = diagonal_a(&m);
    let t = &m.features()[1];
    assert_eq!((t.kind, t.driving, t.depth), (Kind::Polygon, Some(k), 2), "the triangle stands on A");
    let mut offsets = vec![];
    for &f in &t.folds {
        let fold = &m.sketch.folds[f];
        let dir = (fold.line.p1 - fold.line.p0).normalize();
        assert!(dir.cross(u).abs() < 1e-9, "{:?} fold parallel to A", fold.role);
        let (a, b) = (offset(&m, fold.line.p0), offset(&m, fold.line.p1));
        assert!((a - b).abs() < 1e-9, "{:?}: both ends equally far from A", fold.role);
        offsets.push(a);
    }
    // The parallelogram rule in A's frame: middle = top + bottom (A at 0).
    assert!(offsets[0] < 0.0 && offsets[2] > 0.0, "top before A, bottom past it: {offsets:?}");
    assert!((offsets[1] - (offsets[0] + offsets[2])).abs() < 1e-6, "middle by the parallelogram rule: {offsets:?}");
}

#[test]
fn where_a_box_cannot_stand_on_a_slanted_fold_it_says_why() {
    let refused = |name: &str, f: &str| {
        let e = Model::solve(&design(f)).expect_err(name);
        assert_eq!(e.feature, 1, "{name}: {e}");
        (e.reason.clone(), e.plain_words())
    };
    use foldlings_core::refusal::{Reason, Slanted};
    let (k, r) =
        refused("across A and the master fold", r#"{"kind":"box","from":[7.233,106.003],"to":[40.062,97.157]}"#);
    assert!(matches!(k, Reason::Slanted { why: Slanted::AcrossFolds { folds: 2 }, .. }), "{k:?}");
    assert!(r.contains("dragged across 2 folds") && r.contains("that fold only"), "{r}");
    let (k, r) = refused("past A's end", r#"{"kind":"box","from":[83.835,34.189],"to":[107.18,34.235]}"#);
    assert!(matches!(k, Reason::Slanted { why: Slanted::PastEnd { .. }, .. }), "{k:?}");
    assert!(r.contains("past the end of the slanted fold"), "{r}");
    let (k, r) =
        refused("dragged folds", r#"{"kind":"box","from":[40.974,68.888],"to":[77.907,64.419],"top_fold":60}"#);
    assert!(matches!(k, Reason::Slanted { why: Slanted::Dragged, .. }), "{k:?}");
    assert!(r.contains("stands on a slanted fold") && r.contains("draw it again"), "{r}");
    // A triangle with one corner on A (at (60, 67.5)), the rest 8 mm past it.
    let (k, r) =
        refused("a triangle touching A", r#"{"kind":"polygon","points":[[60,67.5],[76.415,63.077],[54.529,83.595]]}"#);
    assert!(matches!(k, Reason::Slanted { why: Slanted::TouchesOnly, .. }), "{k:?}");
    assert!(r.contains("without crossing it"), "{r}");
    // A box whose corner reaches over A, dragged between two corners on the same side of it.
    let (k, r) = refused("beside A", r#"{"kind":"box","from":[50,60],"to":[75,40]}"#);
    assert!(matches!(k, Reason::SlantedFold { .. }), "{k:?}");
    assert!(r.contains("slanted fold") && r.contains("across it"), "{r}");
}

#[test]
fn a_box_on_a_nested_v_folds_diagonal_folds_too() {
    // The second-level V-fold of the nested tests, and a box across its diagonal A
    // (from (40, 86.25) to (54.3, 45.4)): 20–32 mm along it, from 5 mm before it to 3 mm past it.
    let (o, p) = (Point::new(40.0, 86.25), Point::new(54.3, 45.4));
    let u = (p - o).normalize();
    let n = Vec2::new(-u.y, u.x);
    let (a, b) = (o + u * 20.0 - n * 5.0, o + u * 32.0 + n * 3.0);
    let f = format!(
        r#"{{"kind":"vfold","cut":[[54.3,45.4],[76.2,68.75]],"point":[40,86.25]}},{{"kind":"box","from":[{:.4},{:.4}],"to":[{:.4},{:.4}]}}"#,
        a.x, a.y, b.x, b.y
    );
    let m = solved("box on a nested diagonal", &design(&f));
    let bx = &m.features()[2];
    assert_eq!((bx.depth, bx.parent), (3, Some(1)), "on the second V-fold");
    assert_eq!(m.sketch.folds[bx.folds[0]].drive.len(), 2, "driven through two diagonals");
    let edges =
        m.graph.edges.iter().filter(|e| matches!(e.tag.kind, EdgeKind::Fold(_)) && e.tag.owner == Some(2)).count();
    assert!(edges >= 3, "its three folds are in the graph ({edges} pieces)");
}
