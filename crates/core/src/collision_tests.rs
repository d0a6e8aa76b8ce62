use super::*;
use crate::design::{Design, FeatureSpec};
use crate::sketch::Sketch;

// ---- An independent witness, sharing nothing with `crossing` and `section` ----

/// Even-odd point in polygon, and the distance to the nearest ring edge.
fn inside_by(pt: Point, rings: &[Vec<Point>]) -> (bool, f64) {
    let mut inside = false;
    let mut near = f64::INFINITY;
    for ring in rings {
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            if (a.y > pt.y) != (b.y > pt.y) && pt.x < a.x + (pt.y - a.y) * (b.x - a.x) / (b.y - a.y) {
                inside = !inside;
            }
            let ab = b - a;
            let t = ((pt - a).dot(ab) / ab.hypot2().max(1e-300)).clamp(0.0, 1.0);
            near = near.min((pt - (a + ab * t)).hypot());
        }
    }
    (inside, near)
}

/// Sheet point and off-plane distance of world point `w` in plane `q`'s own frame.
fn into_plane(pose: &Pose, q: usize, w: DVec3) -> (Point, f64) {
    let r = &pose.planes[q];
    let f = r.rot.transpose() * (w - r.trans);
    (Point::new(f.x, f.z + pose.half_height), f.y)
}

/// A point where paper `p` passes through paper `q` at `pose`, found on a grid of `step` mm
/// over `p`'s outline: two neighbouring grid points of `p` on either side of `q`'s plane, the
/// crossing between them more than `margin` inside both outlines (not at a shared fold or
/// vertex). Two planes crossing transversally at a point inside both pass through each other.
fn witness(m: &Model, pose: &Pose, p: usize, q: usize, step: f64, margin: f64) -> Option<DVec3> {
    let (rp, rq) = (m.graph.face_rings(p, 0.01), m.graph.face_rings(q, 0.01));
    let (n, o) = (pose.planes[q].rot * DVec3::Y, pose.planes[q].trans);
    let (x0, x1) = rp.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |b, pt| (b.0.min(pt.x), b.1.max(pt.x)));
    let (y0, y1) = rp.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |b, pt| (b.0.min(pt.y), b.1.max(pt.y)));
    let side = |g: Point| (pose.world(p, g) - o).dot(n);
    let (nx, ny) = (((x1 - x0) / step).ceil() as usize, ((y1 - y0) / step).ceil() as usize);
    for i in 0..=nx {
        for j in 0..=ny {
            let g = Point::new(x0 + i as f64 * step, y0 + j as f64 * step);
            let dg = side(g);
            for h in [Point::new(g.x + step, g.y), Point::new(g.x, g.y + step)] {
                let dh = side(h);
                if dg * dh >= 0.0 {
                    continue;
                }
                let c = g + (h - g) * (dg / (dg - dh));
                let (in_p, near_p) = inside_by(c, &rp);
                if !in_p || near_p < margin {
                    continue;
                }
                let w = pose.world(p, c);
                let (cq, off) = into_plane(pose, q, w);
                let (in_q, near_q) = inside_by(cq, &rq);
                if off.abs() < 1e-6 && in_q && near_q > margin {
                    return Some(w);
                }
            }
        }
    }
    None
}

/// The smallest distance from a grid point of `p` to `q`'s paper, over grid points whose
/// foot on `q`'s plane lies inside `q` (an estimate from above of how close they come).
fn gap(m: &Model, pose: &Pose, p: usize, q: usize, step: f64) -> f64 {
    let (rp, rq) = (m.graph.face_rings(p, 0.01), m.graph.face_rings(q, 0.01));
    let b = rp.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |b, pt| {
        (b.0.min(pt.x), b.1.max(pt.x), b.2.min(pt.y), b.3.max(pt.y))
    });
    let mut best = f64::INFINITY;
    let mut x = b.0;
    while x <= b.1 {
        let mut y = b.2;
        while y <= b.3 {
            let g = Point::new(x, y);
            if inside_by(g, &rp).0 {
                let (cq, off) = into_plane(pose, q, pose.world(p, g));
                if inside_by(cq, &rq).0 {
                    best = best.min(off.abs());
                }
            }
            y += step;
        }
        x += step;
    }
    best
}

fn design(features: Vec<FeatureSpec>) -> Design {
    let mut d = Design::new(148.0, 210.0);
    d.features = features;
    d
}

/// The model without the solver's own collision refusal (to look at a refused design).
fn unchecked(d: &Design) -> Model {
    let sketch = Sketch::from_design(d).expect("the features solve");
    let mut m = Model::without_collision_check(sketch).expect("the card folds but for collisions");
    m.origin = (0..m.features().len()).map(|i| (i, false)).collect();
    m
}

fn planes_of(m: &Model, f: usize) -> Vec<usize> {
    m.paper().filter(|&p| m.planes[p].feature == Some(f)).collect()
}

fn box_v() -> Vec<FeatureSpec> {
    vec![
        FeatureSpec::Box { from: [38., 40.], to: [54., 113.] },
        FeatureSpec::Vfold { cut: vec![[70., 40.], [137., 163.]], point: [58., 105.] },
    ]
}

// ---- The exact test on hand-made polygons ----

fn square(c: DVec3, u: DVec3, v: DVec3, half: f64) -> Vec<DVec3> {
    vec![c - u * half - v * half, c + u * half - v * half, c + u * half + v * half, c - u * half + v * half]
}

fn placed(rings: Vec<Vec<DVec3>>) -> Placed {
    let r = &rings[0];
    let normal = (r[1] - r[0]).cross(r[2] - r[0]).normalize();
    Placed { normal, origin: r[0], rings }
}

#[test]
fn the_exact_test_on_squares_by_hand() {
    let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
    // A 10 mm square in z = 0, and one in y = 0 through its middle: they share the segment
    // x ∈ [-5, 5] of the x axis, 10 mm.
    let a = placed(vec![square(DVec3::ZERO, x, y, 5.0)]);
    let b = placed(vec![square(DVec3::ZERO, x, z, 5.0)]);
    let len = crossing(&a, &b).expect("crossing squares collide");
    assert!((len - 10.0).abs() < 1e-9, "they cross along the whole 10 mm: {len}");
    // Shifted 3 mm along x: the common part is 7 mm.
    let b3 = placed(vec![square(DVec3::new(3.0, 0.0, 0.0), x, z, 5.0)]);
    let len = crossing(&a, &b3).expect("still crossing");
    assert!((len - 7.0).abs() < 1e-9, "7 mm in common: {len}");
    assert!((crossing(&b3, &a).unwrap_or(0.0) - 7.0).abs() < 1e-9, "symmetric in its arguments");
    // Hinged: b's edge on a (a fold), b standing up from it: a touch.
    let hinge = placed(vec![square(DVec3::new(0.0, 0.0, 5.0), x, z, 5.0)]);
    assert_eq!(crossing(&a, &hinge), None, "a plane hinged on another touches it");
    // Edge-on inside a (a T): b's lower edge rests on a's middle. Not a crossing either.
    let tee = placed(vec![vec![
        DVec3::new(-2.0, 0.0, 0.0),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(2.0, 0.0, 4.0),
        DVec3::new(-2.0, 0.0, 4.0),
    ]]);
    assert_eq!(crossing(&a, &tee), None, "paper resting edge-on on paper touches it");
    // Meeting at one corner, b crossing a's plane: the sections meet at the corner only.
    let corner = placed(vec![vec![DVec3::new(5.0, 5.0, 0.0), DVec3::new(9.0, 9.0, 3.0), DVec3::new(9.0, 9.0, -3.0)]]);
    assert_eq!(crossing(&a, &corner), None, "a shared vertex is a touch");
    // A near miss: b above a by 0.5 mm, and b beside a by 0.5 mm.
    let above = placed(vec![square(DVec3::new(0.0, 0.0, 5.5), x, z, 5.0)]);
    assert_eq!(crossing(&a, &above), None, "0.5 mm above is not a collision");
    let beside = placed(vec![square(DVec3::new(10.5, 0.0, 0.0), x, z, 5.0)]);
    assert_eq!(crossing(&a, &beside), None, "0.5 mm beside is not a collision");
    // Coplanar and overlapping: lying on each other, not passing through.
    let flat = placed(vec![square(DVec3::new(2.0, 2.0, 0.0), x, y, 5.0)]);
    assert_eq!(crossing(&a, &flat), None, "coplanar paper does not pass through");
    // A hole: a 10 mm square with a 6 mm hole; b (4 mm wide, through the hole) misses it,
    // b (8 mm wide) cuts the rim on both sides, 1 mm each.
    let holed = placed(vec![square(DVec3::ZERO, x, y, 5.0), square(DVec3::ZERO, x, y, 3.0)]);
    let thin = placed(vec![square(DVec3::ZERO, x, z, 2.0)]);
    assert_eq!(crossing(&holed, &thin), None, "through the hole");
    let wide = placed(vec![square(DVec3::ZERO, x, z, 4.0)]);
    let len = crossing(&holed, &wide).expect("cuts the rim");
    assert!((len - 2.0).abs() < 1e-9, "1 mm of rim on each side: {len}");
    // Slanted, crossing only near a corner: triangle poking 0.2 mm through.
    let poke = placed(vec![vec![DVec3::new(0.0, 0.0, -0.2), DVec3::new(3.0, 0.0, 4.0), DVec3::new(-3.0, 0.0, 4.0)]]);
    let len = crossing(&a, &poke).expect("a poke through is a crossing");
    // At z = 0 the triangle is 6 · 0.2 / 4.2 mm wide.
    assert!((len - 6.0 * 0.2 / 4.2).abs() < 1e-9, "{len}");
}

// ---- Geometry of the kinematics ----

#[test]
fn shear_planes_are_a_shear_of_their_90_degree_pose() {
    let designs = [
        design(vec![
            FeatureSpec::Box { from: [20., 50.], to: [128., 150.] },
            FeatureSpec::Box { from: [35., 70.], to: [113., 110.] },
            FeatureSpec::Box { from: [50., 80.], to: [98., 96.] },
        ]),
        design(vec![
            FeatureSpec::Box { from: [30., 60.], to: [118., 150.] },
            FeatureSpec::Vfold { cut: vec![[60., 90.], [70., 125.]], point: [90., 105.] },
            FeatureSpec::Polygon { points: vec![[5., 120.], [25., 120.], [25., 95.], [15., 85.], [5., 95.]] },
        ]),
    ];
    for d in designs {
        let m = Model::solve(&d).expect("folds");
        let prep = Prepared::new(&m);
        let p90 = kinematics::pose(&m, 90.0);
        let mut moving = 0;
        for p in m.paper() {
            let vfold = m.planes[p].feature.is_some_and(|f| m.features()[f].vfold.is_some());
            assert_eq!(prep.is_shear(p), !vfold, "plane {p}: only V-fold planes move otherwise");
            let mut worst: f64 = 0.0;
            for theta in [10.0f64, 60.0, 135.0, 170.0] {
                let pz = kinematics::pose(&m, theta);
                let (s, c) = theta.to_radians().sin_cos();
                for ring in m.graph.face_rings(p, 0.05) {
                    for q in ring {
                        let w = p90.world(p, q);
                        worst = worst.max((pz.world(p, q) - DVec3::new(w.x, w.y * s, w.z + w.y * c)).length());
                    }
                }
            }
            if prep.is_shear(p) {
                assert!(worst < 1e-9, "plane {p} is the shear of its 90° pose, off by {worst}");
            } else if worst > 1e-3 {
                moving += 1;
            }
        }
        let vplanes = m.paper().filter(|&p| !prep.is_shear(p)).count();
        assert_eq!(moving, vplanes, "and the V-fold planes really are not shears");
    }
}

// ---- Real collisions ----

#[test]
fn a_v_fold_swinging_through_a_box_is_refused_with_its_angle() {
    let d = design(box_v());
    let e = Model::solve(&d).expect_err("the V-fold passes through the box");
    assert_eq!(e.feature, 1, "the newest feature is named: {e}");
    assert!(
        matches!(e.reason, crate::refusal::Reason::Collision { other: Some(crate::refusal::PlaneName::Feature(o, "box")), theta, .. } if o.index == 0 && theta == 45.0),
        "names the box and the angle: {e}"
    );
    assert!(e.to_string().contains("pass through feature 0 (box) at an opening of 45°"), "{e}");
    assert!(
        e.plain_words().starts_with("it would pass through another pop-up at an opening of 45°"),
        "{}",
        e.plain_words()
    );
    assert_eq!(e.at.len(), 2, "a collision is placed on both planes: {e:?}");
    // Independently: at 45° a grid point of a V-fold plane crosses a box plane inside both.
    let m = unchecked(&d);
    let pose = kinematics::pose(&m, 45.0);
    let hit = planes_of(&m, 1)
        .iter()
        .flat_map(|&v| planes_of(&m, 0).into_iter().map(move |b| (v, b)))
        .find_map(|(v, b)| witness(&m, &pose, v, b, 0.5, 0.05));
    assert!(hit.is_some(), "a genuine crossing at 45° (grid witness)");
    // Drawn the other way round, the box is the newest, and it is the one refused.
    let d2 = design(box_v().into_iter().rev().collect());
    let e = Model::solve(&d2).expect_err("still colliding");
    assert_eq!(e.feature, 1, "{e}");
    assert!(
        matches!(e.reason, crate::refusal::Reason::Collision { other: Some(crate::refusal::PlaneName::Feature(o, "vfold")), .. } if o.index == 0),
        "{e}"
    );
    // A later feature far away does not take the blame.
    let mut d3 = design(box_v());
    d3.features.push(FeatureSpec::Box { from: [120., 80.], to: [130., 120.] });
    let e = Model::solve(&d3).expect_err("still colliding");
    assert_eq!(e.feature, 1, "the V-fold, not the box drawn after it: {e}");
}

#[test]
fn the_reported_angles_bracket_the_true_ones() {
    let d = design(box_v());
    let m = unchecked(&d);
    let found = sweep(&m);
    let c = found
        .iter()
        .find(|c| c.features == (Some(0), Some(1)) || c.features == (Some(1), Some(0)))
        .expect("box and V-fold collide");
    assert!(c.theta <= DISPLAY_RANGE.0 && c.last >= DISPLAY_RANGE.0, "the sweep sees the refused angle: {c:?}");
    assert!(c.last + STEP < 178.0, "it stops colliding before the card lies flat: {c:?}");
    // The crossing ends where it slides off the box's edge: a fine grid over the box plane.
    assert_eq!(c.features.0, Some(0), "the box's plane first: {c:?}");
    let pair = |theta: f64| witness(&m, &kinematics::pose(&m, theta), c.planes.0, c.planes.1, 0.05, 1e-3).is_some();
    assert!(pair(c.theta) && pair(c.last), "a witness at the first and the last reported angle");
    assert!(!pair(c.last + STEP), "and none a step later ({}°)", c.last + STEP);
    // Bisection with the witness alone: the true end lies within one step after `last`.
    let (mut lo, mut hi) = (c.last, c.last + STEP);
    while hi - lo > 0.05 {
        let mid = (lo + hi) / 2.0;
        if pair(mid) { lo = mid } else { hi = mid }
    }
    assert!(lo >= c.last && lo < c.last + STEP, "true end {lo:.2}° within {STEP}° after the reported {}°", c.last);
    // The same at the fine scale: the detector agrees with the witness on either side of it.
    let just = Prepared::new(&m).collisions(&[lo - 0.1], false);
    assert!(just.iter().any(|x| x.planes == c.planes), "collides 0.1° before the end ({:.2}°)", lo - 0.1);
    let after = Prepared::new(&m).collisions(&[hi + 0.1], false);
    assert!(!after.iter().any(|x| x.planes == c.planes), "not 0.1° after it ({:.2}°)", hi + 0.1);
}

#[test]
fn angles_measured_side_by_side_find_what_one_thread_finds() {
    // The box and V-fold that collide, beside mixed(60) (15 V-folds: many moving planes).
    let mut d = crate::testing::mixed(60);
    d.card.width += 160.0;
    for i in 0..d.features.len() {
        d = crate::snap::translated(&d, i, [160.0, 0.0]).expect("a feature to move");
    }
    d.features.splice(0..0, box_v());
    let m = unchecked(&d);
    let prepared = Prepared::new(&m);
    let moving = prepared.paper.iter().filter(|&&p| !prepared.shear[p]).count();
    assert!(moving >= 30, "enough moving planes for the parallel path: {moving}");
    for (angles, first) in [(display_angles(), true), (sweep_angles(), false), (display_angles(), false)] {
        let one = prepared.collisions_in(&angles, first, false);
        let many = prepared.collisions_in(&angles, first, true);
        assert!(!one.is_empty(), "the box and the V-fold collide");
        assert_eq!(format!("{many:?}"), format!("{one:?}"), "the same collisions, first = {first}");
    }
    assert_eq!(
        format!("{:?}", prepared.collisions(&display_angles(), true)),
        format!("{:?}", prepared.collisions_in(&display_angles(), true, false))
    );
    let refused = Model::solve(&d).expect_err("the collision is refused");
    assert_eq!(refused.feature, 1, "the V-fold is refused: {refused:?}");
    assert!(matches!(refused.reason, crate::refusal::Reason::Collision { theta, .. } if theta == 45.0), "{refused}");
}

#[test]
fn two_v_folds_side_by_side_collide() {
    let vv = vec![
        FeatureSpec::Vfold { cut: vec![[48., 60.], [58., 158.]], point: [69., 105.] },
        FeatureSpec::Vfold { cut: vec![[51., 63.], [122., 126.]], point: [78., 105.] },
    ];
    let e = Model::solve(&design(vv.clone())).expect_err("they pass through each other");
    assert_eq!(e.feature, 1, "{e}");
    assert!(
        matches!(e.reason, crate::refusal::Reason::Collision { other: Some(crate::refusal::PlaneName::Feature(o, "vfold")), theta, .. } if o.index == 0 && theta == 45.0),
        "{e}"
    );
    let m = unchecked(&design(vv));
    let pose = kinematics::pose(&m, 45.0);
    let hit = planes_of(&m, 1)
        .iter()
        .flat_map(|&v| planes_of(&m, 0).into_iter().map(move |b| (v, b)))
        .find_map(|(v, b)| witness(&m, &pose, v, b, 0.5, 0.05));
    assert!(hit.is_some(), "a genuine crossing (grid witness)");
}

#[test]
fn a_collision_only_near_closed_is_flagged_not_refused() {
    let d = design(vec![
        FeatureSpec::Box { from: [45., 80.], to: [57., 112.] },
        FeatureSpec::Vfold { cut: vec![[16., 50.], [17., 131.]], point: [37., 105.] },
    ]);
    let m = Model::solve(&d).expect("it stands open: accepted");
    let found = sweep(&m);
    assert!(!found.is_empty(), "but it collides while closing");
    for c in &found {
        assert!(c.last < DISPLAY_RANGE.0, "only below {}°: {c:?}", DISPLAY_RANGE.0);
        let pose = kinematics::pose(&m, c.theta);
        let w = witness(&m, &pose, c.planes.0, c.planes.1, 0.25, 0.02)
            .or_else(|| witness(&m, &pose, c.planes.1, c.planes.0, 0.25, 0.02));
        assert!(w.is_some(), "genuine at {}° (grid witness): {c:?}", c.theta);
    }
    let lines = report(&m, &found);
    assert_eq!(lines.len(), 1, "one line per pair of features: {lines:?}");
    assert!(
        lines[0].starts_with("collision: feature 1 (vfold) and feature 0 (box) pass through each other from 2° to"),
        "{}",
        lines[0]
    );
    assert!(lines[0].contains("nearly closed"), "{}", lines[0]);
}

#[test]
fn a_near_miss_is_not_a_collision() {
    // Slide the box of `box_v` left until the sweep finds nothing, in 0.25 mm steps: the
    // first clear position is a near miss (the last collisions go while the card closes).
    let at = |dx: f64| {
        let mut f = box_v();
        f[0] = FeatureSpec::Box { from: [38. - dx, 40.], to: [54. - dx, 113.] };
        design(f)
    };
    let mut dx = 0.0;
    let clear = loop {
        dx += 0.25;
        assert!(dx < 30.0, "the box gets clear of the V-fold somewhere");
        if let Ok(m) = Model::solve(&at(dx))
            && sweep(&m).is_empty()
        {
            break m;
        }
    };
    let (v, b) = (planes_of(&clear, 1), planes_of(&clear, 0));
    let mut closest = f64::INFINITY;
    for theta in sweep_angles() {
        let pose = kinematics::pose(&clear, theta);
        for &p in &v {
            for &q in &b {
                assert!(
                    witness(&clear, &pose, p, q, 0.5, 0.02).is_none(),
                    "no crossing at {theta}° (box moved {dx} mm)"
                );
                if theta <= 10.0 {
                    assert!(
                        witness(&clear, &pose, q, p, 0.05, 1e-3).is_none(),
                        "none on a fine grid either at {theta}°"
                    );
                }
                closest = closest.min(gap(&clear, &pose, p, q, 0.5));
            }
        }
    }
    assert!(closest < 0.05, "a near miss: the planes come within {closest:.3} mm (box moved {dx} mm)");
    // 0.25 mm closer the sweep flags it, and the grid finds the crossing on its own.
    let before = unchecked(&at(dx - 0.25));
    let found = sweep(&before);
    let c = found.first().unwrap_or_else(|| panic!("0.25 mm closer it collides (box moved {} mm)", dx - 0.25));
    let pose = kinematics::pose(&before, c.theta);
    let (p, q) = if c.features.0 == Some(0) { c.planes } else { (c.planes.1, c.planes.0) };
    assert!(witness(&before, &pose, p, q, 0.05, 1e-3).is_some(), "a genuine crossing at {}°: {c:?}", c.theta);
}

#[test]
fn at_one_angle_the_test_resolves_a_tenth_of_a_millimetre() {
    // At 60° the V-fold of `box_v` crosses the box; slid left in 0.1 mm steps, the box gets
    // clear. The detector and the grid witness agree on both sides of that position.
    let at = |dx: f64| {
        let mut f = box_v();
        f[0] = FeatureSpec::Box { from: [38. - dx, 40.], to: [54. - dx, 113.] };
        unchecked(&design(f))
    };
    let hits = |m: &Model| Prepared::new(m).collisions(&[60.0], false).into_iter().find(|c| c.newest() == Some(1));
    assert!(hits(&at(0.0)).is_some(), "colliding at 60° to begin with");
    let mut dx: f64 = 0.0;
    while hits(&at(dx)).is_some() {
        dx += 0.1;
        assert!(dx < 30.0, "gets clear");
    }
    let pose_of = |m: &Model| kinematics::pose(m, 60.0);
    let cross = |m: &Model| {
        let pose = pose_of(m);
        planes_of(m, 0)
            .into_iter()
            .flat_map(|q| planes_of(m, 1).into_iter().map(move |p| (q, p)))
            .any(|(q, p)| witness(m, &pose, q, p, 0.05, 1e-3).is_some())
    };
    let (clear, close) = (at(dx), at(dx - 0.1));
    assert!(!cross(&clear), "clear at {dx:.1} mm: no crossing on a 0.05 mm grid either");
    assert!(cross(&close), "at {:.1} mm the grid finds the crossing the detector found", dx - 0.1);
}

#[test]
fn accepted_generated_designs_are_collision_free() {
    for d in [crate::testing::side_by_side(40), crate::testing::nested(20), crate::testing::mixed(40)] {
        let m = Model::solve(&d).expect("folds");
        let found = sweep(&m);
        assert!(found.is_empty(), "{:?}", report(&m, &found));
    }
}
