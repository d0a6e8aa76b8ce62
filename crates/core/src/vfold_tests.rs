use super::*;
use crate::motion::{Rigid, joint};
use glam::DVec3;
use kurbo::CubicBez;

const HH: f64 = 105.0;
const THETAS: [f64; 6] = [1.0, 30.0, 45.0, 90.0, 135.0, 179.0];

fn master() -> Line {
    Line::new((0.0, 105.0), (148.0, 105.0))
}

fn lift(p: Point) -> DVec3 {
    DVec3::new(p.x, 0.0, p.y - HH)
}

fn pt(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn deg(a: f64) -> f64 {
    a.to_degrees()
}

/// The asymmetric V-folds on the master card used by the kinematic checks:
/// (cut, apex), with A on the backdrop or on the base, M on either side, p left or right.
fn master_cases() -> Vec<(Vec<PathSeg>, Point)> {
    let cubic = PathSeg::Cubic(CubicBez::new((70., 45.), (95., 80.), (60., 130.), (85., 160.)));
    vec![
        (polyline(&[pt(74., 65.), pt(74., 175.)]), pt(34., 105.)), // φ 45°, θ_b 60.3°: M on B (base)
        (polyline(&[pt(90., 150.), pt(70., 40.)]), pt(30., 105.)), // A on the base
        (polyline(&[pt(40., 60.), pt(60., 160.)]), pt(120., 105.)), // apex right of the slit
        (polyline(&[pt(80., 70.), pt(95., 100.), pt(88., 120.), pt(100., 150.)]), pt(20., 105.)),
        (polyline(&[pt(70., 40.), pt(70., 130.)]), pt(40., 105.)), // φ 65.2°, θ_b 39.8°: M on A (backdrop)
        (vec![cubic], pt(20., 105.)),                              // a curved cut
    ]
}

/// Independent forward kinematics of a V-fold on a fold `D` whose `root` side stays put
/// (the base of the master card) and whose other side turns about `D` by `180 − θ`.
struct Fk {
    side_a: Rigid,
    side_b: Rigid,
    p1: Rigid,
    p2: Rigid,
    /// `P2` placed from the B side through `B` instead of through `A` and `M`.
    p2_via_b: Rigid,
}

fn fk(g: &VFoldGeom, theta: f64, senses: (Sense, Sense, Sense), root: Point) -> Fk {
    let d = g.driving;
    let root_sign = signed_distance(d, root).signum();
    let moving = |end: Point| {
        if signed_distance(d, end).signum() == root_sign {
            Rigid::IDENTITY
        } else {
            joint(d, end, g.driving_sense, 180.0 - theta, HH)
        }
    };
    let (side_a, side_b) = (moving(g.a_end), moving(g.b_end));
    // The driving fold turns by 180° − θ (fold_turns).
    fk_on(g, senses, side_a, side_b, 180.0 - theta.clamp(0.0, 180.0))
}

/// Independent forward kinematics of a V-fold whose driving fold's two sides are placed by
/// `side_a` and `side_b` (wherever they are) and turn against each other by `rho_d`.
fn fk_on(g: &VFoldGeom, senses: (Sense, Sense, Sense), side_a: Rigid, side_b: Rigid, rho_d: f64) -> Fk {
    let (ra, rb, rm) = fold_turns_from(g, rho_d);
    // Points on the right side of each fold: triangle centroids.
    let c = |u: Point, v: Point, w: Point| pt((u.x + v.x + w.x) / 3.0, (u.y + v.y + w.y) / 3.0);
    let in_p1 = c(g.p, g.a_end, g.m.p1);
    let in_p2 = c(g.p, g.m.p1, g.b_end);
    let p1 = side_a.then(&joint(g.a, in_p1, senses.0, ra, HH));
    let p2 = p1.then(&joint(g.m, in_p2, senses.2, rm, HH));
    let p2_via_b = side_b.then(&joint(g.b, in_p2, senses.1, rb, HH));
    Fk { side_a, side_b, p1, p2, p2_via_b }
}

/// The placement of the plane holding sheet point `x` beside the outer diagonal `A` of the
/// posed V-fold `g`: its plane `AM` when `x` lies on `AM`'s side of `A`, else its side A.
fn beside_a(g: &VFoldGeom, f: &Fk, x: Point) -> Rigid {
    let inner = g.interior(VPlane::AM);
    if signed_distance(g.a, x).signum() == signed_distance(g.a, inner).signum() { f.p1 } else { f.side_a }
}

/// The worst disagreement (mm) between the two placements of plane `MB` (through `A`, `M`
/// and through `B`) and between side B and `MB` along `B`: zero when the loop closes.
fn loop_gap(g: &VFoldGeom, f: &Fk) -> f64 {
    let mut worst: f64 = 0.0;
    for x in [g.m.p1, g.q, g.b_end, g.interior(VPlane::MB)] {
        worst = worst.max((f.p2.apply(lift(x)) - f.p2_via_b.apply(lift(x))).length());
    }
    for end in [g.p, g.b_end] {
        worst = worst.max((f.p2.apply(lift(end)) - f.side_b.apply(lift(end))).length());
    }
    worst
}

/// A V-fold on the master card, one on its diagonal `A`, and one on that one's diagonal `A`
/// (asymmetric at every level: φ ≠ θ_b).
fn three_levels() -> [VFoldGeom; 3] {
    let g0 = solve_polyline(master(), Sense::Valley, &[pt(100., 30.), pt(100., 190.)], pt(20., 105.), 1.0).unwrap();
    let g1 = solve_polyline(g0.a, g0.senses.0, &[pt(54.3, 45.4), pt(76.2, 68.75)], pt(40., 86.25), 1.0)
        .unwrap_or_else(|e| panic!("level 2: {e}"));
    let g2 = solve_polyline(g1.a, g1.senses.0, &[pt(42.46, 55.0), pt(55.66, 59.6)], pt(44.3, 74.0), 1.0)
        .unwrap_or_else(|e| panic!("level 3: {e}"));
    [g0, g1, g2]
}

const NESTED_THETAS: [f64; 7] = [0.0, 1.0, 30.0, 90.0, 150.0, 179.0, 180.0];

/// Nested V-folds: each level's driving fold is the level above's diagonal `A`, whose two
/// sides are placed by the level above's kinematics and turn by its `ρ_A`. With the same
/// single-slit rule applied to that turn, every level's loop closes, at every opening.
#[test]
fn nested_v_folds_close_the_loop_at_two_and_three_levels() {
    let [g0, g1, g2] = three_levels();
    for (i, g) in [&g0, &g1, &g2].into_iter().enumerate() {
        assert!(
            (g.phi - g.theta_b).abs() > 0.05,
            "level {}: asymmetric, φ {} θ_b {}",
            i + 1,
            deg(g.phi),
            deg(g.theta_b)
        );
    }
    let root = pt(74., 200.);
    for theta in NESTED_THETAS {
        let f0 = fk(&g0, theta, g0.senses, root);
        assert!(loop_gap(&g0, &f0) < 1e-9, "θ {theta}: level 1 closes");
        let (ra0, _, _) = fold_turns(&g0, theta);
        let f1 = fk_on(&g1, g1.senses, beside_a(&g0, &f0, g1.a_end), beside_a(&g0, &f0, g1.b_end), ra0);
        // The two sides really are the two sides of level 1's A: they agree along it.
        for x in [g1.p, g1.q] {
            let gap = (f1.side_a.apply(lift(x)) - f1.side_b.apply(lift(x))).length();
            assert!(gap < 1e-9, "θ {theta}: level 2's driving fold is shared by its sides ({gap} mm at {x:?})");
        }
        let gap = loop_gap(&g1, &f1);
        assert!(gap < 1e-9, "θ {theta}: the V-fold on a V-fold's diagonal closes its loop, off by {gap} mm");
        let (ra1, _, _) = fold_turns_from(&g1, ra0);
        let f2 = fk_on(&g2, g2.senses, beside_a(&g1, &f1, g2.a_end), beside_a(&g1, &f1, g2.b_end), ra1);
        let gap = loop_gap(&g2, &f2);
        assert!(gap < 1e-9, "θ {theta}: the third level closes its loop, off by {gap} mm");
        // Level 2 moves unless the card is flat: a test that sees the turns.
        if theta < 180.0 {
            let moved = (f2.p2.apply(lift(g2.q)) - lift(g2.q)).length();
            assert!(moved > 1e-3, "θ {theta}: the third level has left the sheet's plane ({moved} mm)");
        }
    }
}

/// The kinematics are not closed by any turn: the master card's turn `180° − θ` used for a
/// nested V-fold (instead of its driving diagonal's), or flipped senses, leave a gap.
#[test]
fn nested_v_folds_need_their_driving_folds_turn_and_senses() {
    let [g0, g1, _] = three_levels();
    let f0 = fk(&g0, 90.0, g0.senses, pt(74., 200.));
    let (ra0, _, _) = fold_turns(&g0, 90.0);
    let (sa, sb) = (beside_a(&g0, &f0, g1.a_end), beside_a(&g0, &f0, g1.b_end));
    let wrong_turn = fk_on(&g1, g1.senses, sa, sb, 90.0);
    assert!((ra0 - 90.0).abs() > 5.0, "ρ_A {ra0} differs from the master's 90°");
    assert!(loop_gap(&g1, &wrong_turn) > 0.5, "the master's turn does not close a nested V-fold");
    let (a, b, m) = g1.senses;
    let flipped = fk_on(&g1, (a, b, m.opposite()), sa, sb, ra0);
    assert!(loop_gap(&g1, &flipped) > 0.5, "flipped senses do not close it");
}

/// The notes' closed form for `M`, applied in the frame of the nested V-fold's driving
/// diagonal (its two sides as the level above places them), gives the middle fold the
/// forward kinematics gives, at every level and opening.
#[test]
fn nested_middle_folds_match_the_closed_form_in_the_parents_frame() {
    let [g0, g1, g2] = three_levels();
    for theta in NESTED_THETAS {
        let f0 = fk(&g0, theta, g0.senses, pt(74., 200.));
        let (ra0, _, _) = fold_turns(&g0, theta);
        let f1 = fk_on(&g1, g1.senses, beside_a(&g0, &f0, g1.a_end), beside_a(&g0, &f0, g1.b_end), ra0);
        let (ra1, _, _) = fold_turns_from(&g1, ra0);
        let f2 = fk_on(&g2, g2.senses, beside_a(&g1, &f1, g2.a_end), beside_a(&g1, &f1, g2.b_end), ra1);
        for (level, g, f) in [(1, &g0, &f0), (2, &g1, &f1), (3, &g2, &f2)] {
            let m = f.p1.rot * (lift(g.m.p1) - lift(g.p));
            let m = m / m.length();
            let c = middle_fold_direction(g, &f.side_a, &f.side_b)
                .unwrap_or_else(|e| panic!("level {level} θ {theta}: {e}"));
            // Closed or flat, the two roots meet (r = 0) and the square root turns rounding
            // of 1e-15 in r² into about 1e-7.
            let tol = if theta == 0.0 || theta == 180.0 { 1e-6 } else { 1e-9 };
            assert!((m - c).length() < tol, "level {level} θ {theta}: FK M {m} vs the closed form {c}");
        }
    }
}

/// Sheet vertices of a V-fold plane: its fold ends and the flattened cut between them.
fn vertices(g: &VFoldGeom, plane: VPlane) -> Vec<Point> {
    let mut ring = vec![];
    kurbo::flatten(g.outline(plane), 0.01, |el| match el {
        kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => ring.push(p),
        _ => {}
    });
    ring
}

#[test]
fn symmetric_slit_by_hand() {
    let g = solve_polyline(master(), Sense::Valley, &[pt(74., 65.), pt(74., 145.)], pt(34., 105.), 1.0).unwrap();
    assert!((g.q - pt(74., 105.)).hypot() < 1e-9, "crossing {:?}", g.q);
    assert!((deg(g.phi) - 45.0).abs() < 1e-9 && (deg(g.theta_b) - 45.0).abs() < 1e-9, "45° each");
    assert!((g.m.p1 - pt(74., 105.)).hypot() < 1e-9, "M runs along D to q: {:?}", g.m);
    assert_eq!(g.senses, (Sense::Valley, Sense::Valley, Sense::Mountain));
    // tan(ρ_A/2) = tan 45°/cos 45° = √2 at the standard opening: the tetrahedral 109.47°.
    let (ra, rb, rm) = fold_turns(&g, 90.0);
    let want = 2.0 * 2f64.sqrt().atan().to_degrees();
    assert!((ra - want).abs() < 1e-9 && (rb - want).abs() < 1e-9, "ρ_A {ra} ρ_B {rb} vs {want}");
    assert!((rm - 90.0).abs() < 1e-12, "ρ_M {rm}");
    let (ra, _, rm) = fold_turns(&g, 0.0);
    assert!((ra - 180.0).abs() < 1e-9 && (rm - 180.0).abs() < 1e-12, "closed card: {ra} {rm}");
    let (ra, _, rm) = fold_turns(&g, 180.0);
    assert!(ra.abs() < 1e-12 && rm.abs() < 1e-12, "flat card: {ra} {rm}");
}

#[test]
fn asymmetric_slit_by_hand() {
    // A to (74, 65): φ = 45°; B to (74, 175): tan θ_b = 70/40. M turns toward B by θ_b − φ,
    // tan(θ_b − φ) = (1.75 − 1)/(1 + 1.75) = 3/11, so it meets the cut at y = 105 + 40·3/11.
    let g = solve_polyline(master(), Sense::Valley, &[pt(74., 65.), pt(74., 175.)], pt(34., 105.), 1.0).unwrap();
    assert!((deg(g.phi) - 45.0).abs() < 1e-9, "φ {}", deg(g.phi));
    assert!((g.theta_b - 1.75f64.atan()).abs() < 1e-12, "θ_b {}", deg(g.theta_b));
    assert_eq!(g.m_side, Side::B, "θ_b > φ puts M on B's side");
    let want = pt(74., 105. + 120. / 11.);
    assert!((g.m.p1 - want).hypot() < 1e-9, "M ends at {:?}, want {want:?}", g.m.p1);
    assert_eq!(g.spans_driving(), VPlane::AM, "the A–M plane holds D between p and q");
    assert!((g.occluded().p1 - pt(74., 105.)).hypot() < 1e-12);
}

#[test]
fn the_angle_rule_holds_for_every_case_and_a_tilted_fold() {
    let tilted = Line::new((10., 20.), (130., 110.));
    let mut all: Vec<(Line, Vec<PathSeg>, Point)> = master_cases().into_iter().map(|(c, p)| (master(), c, p)).collect();
    all.push((tilted, polyline(&[pt(90., 40.), pt(60., 110.)]), pt(30., 35.)));
    for (d, cut, p) in all {
        let g = solve(d, Sense::Valley, &cut, p, 1.0).unwrap_or_else(|e| panic!("{cut:?}: {e}"));
        let (va, vb, vm) = (g.a.p1 - g.p, g.b.p1 - g.p, g.m.p1 - g.p);
        let r = g.q - g.p;
        let am = angle_between(va, vm);
        let mb = angle_between(vm, vb);
        assert!((am - g.theta_b).abs() < 1e-9, "∠(A, M) {} = θ_b {}", deg(am), deg(g.theta_b));
        assert!((mb - g.phi).abs() < 1e-9, "∠(M, B) {} = φ {}", deg(mb), deg(g.phi));
        assert!((angle_between(va, vb) - (g.phi + g.theta_b)).abs() < 1e-9, "M between A and B");
        assert!((angle_between(r, va) - g.phi).abs() < 1e-12 && (angle_between(r, vb) - g.theta_b).abs() < 1e-12);
        // M ends on the cut, on its side of D.
        let on_cut = g.cut.iter().map(|s| s.nearest(g.m.p1, 1e-12).distance_sq).fold(f64::INFINITY, f64::min);
        assert!(on_cut.sqrt() < 1e-7, "M's end is on the cut ({})", on_cut.sqrt());
        let s = signed_distance(d, g.m.p1);
        assert!(s.abs() < 1e-7 || g.side_of(g.m.p1) == Some(g.m_side), "M on its side");
        assert_eq!(g.side_of(g.a_end), Some(Side::A));
        assert_eq!(g.side_of(g.b_end), Some(Side::B));
    }
}

/// The proof of the angle rule, the senses and the turn formula: the loop
/// side A → A → P1 → M → P2 closes onto side B through B, at every opening.
#[test]
fn forward_kinematics_closes_the_loop_on_the_master_card() {
    let root = pt(74., 200.); // the base stays on the table
    for (cut, p) in master_cases() {
        let g = solve(master(), Sense::Valley, &cut, p, 1.0).unwrap();
        assert!((g.phi - g.theta_b).abs() > 1e-3, "asymmetric: φ {} θ_b {}", deg(g.phi), deg(g.theta_b));
        for theta in [0.0, 1.0, 30.0, 45.0, 90.0, 135.0, 179.0, 180.0] {
            let f = fk(&g, theta, g.senses, root);
            for end in [g.p, g.b_end] {
                let gap = (f.p2.apply(lift(end)) - f.side_b.apply(lift(end))).length();
                assert!(gap < 1e-9, "{cut:?} θ {theta}: B's end {end:?} off by {gap} mm");
            }
            for x in [g.m.p1, g.q, g.b_end, g.interior(VPlane::MB)] {
                let gap = (f.p2.apply(lift(x)) - f.p2_via_b.apply(lift(x))).length();
                assert!(gap < 1e-9, "{cut:?} θ {theta}: P2 through B disagrees at {x:?} by {gap} mm");
            }
            let gap = (f.p1.apply(lift(g.a_end)) - f.side_a.apply(lift(g.a_end))).length();
            assert!(gap < 1e-12, "A stays on its side");
        }
    }
}

/// With the turns from the formula, only the derived senses close the loop.
#[test]
fn flipped_senses_do_not_close_the_loop() {
    let root = pt(74., 200.);
    for (cut, p) in master_cases() {
        let g = solve(master(), Sense::Valley, &cut, p, 1.0).unwrap();
        let (sa, sb, sm) = g.senses;
        for wrong in [(sa, sb, sm.opposite()), (sa.opposite(), sb.opposite(), sm), (sa.opposite(), sb, sm)] {
            let f = fk(&g, 90.0, wrong, root);
            let gap = (f.p2.apply(lift(g.b_end)) - f.side_b.apply(lift(g.b_end))).length()
                + (f.p2.apply(lift(g.m.p1)) - f.p2_via_b.apply(lift(g.m.p1))).length();
            assert!(gap > 1.0, "{cut:?}: senses {wrong:?} should not close, gap {gap}");
        }
    }
}

#[test]
fn the_v_fold_stays_inside_the_open_card() {
    let root = pt(74., 200.);
    for (cut, p) in master_cases() {
        let g = solve(master(), Sense::Valley, &cut, p, 1.0).unwrap();
        for theta in THETAS {
            let f = fk(&g, theta, g.senses, root);
            let back = if g.side_sign(Side::A) < 0.0 { f.side_a } else { f.side_b };
            let (n, o) = (back.rot * DVec3::Y, back.trans);
            for (plane, pose) in [(VPlane::AM, f.p1), (VPlane::MB, f.p2)] {
                for v in vertices(&g, plane) {
                    let w = pose.apply(lift(v));
                    let (above, front) = (w.y, (w - o).dot(n));
                    assert!(above > -1e-9 && front > -1e-9, "{cut:?} θ {theta}: {v:?} at {w} leaves the wedge");
                }
            }
            // The fold-free points are strictly inside.
            for (x, pose) in [(g.m.p1, f.p1), (g.q, f.p2)] {
                let w = pose.apply(lift(x));
                assert!(w.y > 1e-6 && (w - o).dot(n) > 1e-6, "{cut:?} θ {theta}: {x:?} at {w} not inside");
            }
        }
    }
}

/// The notes' closed form for M in 3D, checked against the forward kinematics.
#[test]
fn middle_fold_matches_the_closed_form() {
    let root = pt(74., 200.);
    for (cut, p) in master_cases() {
        let g = solve(master(), Sense::Valley, &cut, p, 1.0).unwrap();
        // The notes' A is the backdrop diagonal, B the ground one.
        let (phi_k, phi_g) = if g.side_sign(Side::A) < 0.0 { (g.phi, g.theta_b) } else { (g.theta_b, g.phi) };
        let e_x = lift(g.q) - lift(g.p);
        let e_x = e_x / e_x.length();
        let (u_g, n) = (DVec3::Z, DVec3::Y);
        for theta in THETAS {
            let t = theta.to_radians();
            let u_b = t.cos() * u_g + t.sin() * n;
            let a3 = phi_k.cos() * e_x + phi_k.sin() * u_b;
            let b3 = phi_g.cos() * e_x + phi_g.sin() * u_g;
            let cg = a3.dot(b3);
            let sg2 = 1.0 - cg * cg;
            let (beta_a, beta_b) = (phi_g, phi_k);
            let pc = (beta_a.cos() - cg * beta_b.cos()) / sg2;
            let qc = (beta_b.cos() - cg * beta_a.cos()) / sg2;
            let rc = (1.0 - pc * pc - qc * qc - 2.0 * pc * qc * cg).max(0.0).sqrt();
            let nrm = a3.cross(b3) / sg2.sqrt();
            let roots = [pc * a3 + qc * b3 + rc * nrm, pc * a3 + qc * b3 - rc * nrm];
            let back_n = DVec3::new(0.0, -t.cos(), t.sin()); // backdrop design normal
            let inside = |m: DVec3| m.y > 1e-9 && m.dot(back_n) > 1e-9;
            let ins: Vec<DVec3> = roots.iter().copied().filter(|&m| inside(m)).collect();
            assert_eq!(ins.len(), 1, "{cut:?} θ {theta}: one root inside the wedge: {roots:?}");
            let f = fk(&g, theta, g.senses, root);
            let m = f.p1.rot * (lift(g.m.p1) - lift(g.p));
            let m = m / m.length();
            assert!((m - ins[0]).length() < 1e-9, "{cut:?} θ {theta}: FK M {m} vs closed form {}", ins[0]);
            let back = if g.side_sign(Side::A) < 0.0 { f.side_a } else { f.side_b };
            assert!((back.rot * DVec3::Y - back_n).length() < 1e-12, "backdrop normal");
        }
    }
}

#[test]
fn mountain_driving_fold_and_tilted_fold_close_too() {
    let tilted = Line::new((10., 20.), (130., 110.));
    let cases = [
        (master(), Sense::Mountain, polyline(&[pt(74., 65.), pt(74., 175.)]), pt(34., 105.)),
        (tilted, Sense::Valley, polyline(&[pt(90., 40.), pt(60., 110.)]), pt(30., 35.)),
        (tilted, Sense::Mountain, polyline(&[pt(60., 110.), pt(95., 35.)]), pt(120., 102.)),
    ];
    for (d, sense, cut, p) in cases {
        let g = solve(d, sense, &cut, p, 1.0).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.senses, (sense, sense, sense.opposite()));
        let root = g.a_end; // either side may stay put
        for theta in THETAS {
            let f = fk(&g, theta, g.senses, root);
            for x in [g.b_end, g.m.p1, g.q] {
                let gap = (f.p2.apply(lift(x)) - f.p2_via_b.apply(lift(x))).length();
                assert!(gap < 1e-9, "{d:?} {sense:?} θ {theta}: off by {gap} at {x:?}");
            }
        }
    }
}

#[test]
fn apex_is_projected_and_hierarchy_is_wired() {
    let g = solve_polyline(master(), Sense::Valley, &[pt(74., 65.), pt(74., 175.)], pt(34., 101.), 1.0).unwrap();
    assert!((g.p - pt(34., 105.)).hypot() < 1e-12, "p projected onto D: {:?}", g.p);
    let p = project_onto_fold(Line::new((0., 0.), (10., 10.)), pt(0., 10.)).unwrap();
    assert!((p - pt(5., 5.)).hypot() < 1e-12, "{p:?}");
    assert!(project_onto_fold(master(), pt(160., 105.)).is_err(), "beyond the fold's end");
    let [t1, t2] = g.plane_tree();
    assert_eq!((t1.child, t1.parent, t1.diagonal), (VPlane::AM, Parent::Driving(Side::A), Diagonal::A));
    assert_eq!((t2.child, t2.parent, t2.diagonal), (VPlane::MB, Parent::Plane(VPlane::AM), Diagonal::M));
    let c = g.closing_hinge();
    assert_eq!(
        (c.child, c.parent, c.diagonal, c.sense),
        (VPlane::MB, Parent::Driving(Side::B), Diagonal::B, Sense::Valley)
    );
    assert_eq!(hangs_from(&g, VPlane::AM), Side::A);
    assert_eq!(hangs_from(&g, VPlane::MB), Side::B);
    assert_eq!(g.side_sign(Side::A), -1.0, "the cut starts on the backdrop (above D)");
    assert_eq!(g.side_of(pt(10., 200.)), Some(Side::B));
    let turns = turns_at(&g, 90.0);
    let (ra, rb, rm) = fold_turns(&g, 90.0);
    assert_eq!([turns[0].turn_deg, turns[1].turn_deg, turns[2].turn_deg], [ra, rb, rm]);
    assert_eq!(turns[2].signed_deg(), -90.0, "M is a mountain turning 90°");
    // Interiors lie inside their outlines and on the right sides of M.
    for plane in [VPlane::AM, VPlane::MB] {
        let i = g.interior(plane);
        assert!(g.outline(plane).winding(i) != 0, "{plane:?} interior {i:?}");
        let side = (g.m.p1 - g.p).cross(i - g.p).signum();
        let far = if plane == VPlane::AM { g.a_end } else { g.b_end };
        assert_eq!(side, (g.m.p1 - g.p).cross(far - g.p).signum(), "{plane:?} on its side of M");
    }
}

#[test]
fn a_crossing_at_a_joint_counts_once() {
    let g = solve_polyline(master(), Sense::Valley, &[pt(74., 65.), pt(74., 105.), pt(80., 145.)], pt(34., 105.), 1.0)
        .unwrap();
    assert!((g.q - pt(74., 105.)).hypot() < 1e-9, "q at the joint: {:?}", g.q);
    // φ = 45°, tan θ_b = 40/46: M turns toward B by θ_b − φ and meets the second piece.
    assert!((g.theta_b - (40.0f64 / 46.0).atan()).abs() < 1e-12, "θ_b {}", deg(g.theta_b));
    assert_eq!(g.m_side, Side::A, "φ > θ_b");
    assert_eq!(g.m_hit.0, 0, "M meets the first (upper) piece");
}

#[test]
fn refusals_say_why() {
    let d = master();
    let err = |cut: &[Point], p: Point| solve_polyline(d, Sense::Valley, cut, p, 1.0).unwrap_err();
    let e = err(&[pt(74., 65.), pt(74., 95.)], pt(34., 105.));
    assert_eq!(e, VFoldError::CrossesNot, "{e}");
    assert!(e.to_string().contains("does not cross the fold"), "plain words: {e}");
    let e = err(&[pt(74., 65.), pt(74., 145.), pt(90., 145.), pt(90., 65.)], pt(34., 105.));
    assert_eq!(e, VFoldError::CrossesMany { times: 2 }, "{e}");
    let e = err(&[pt(74., 65.), pt(74., 145.)], pt(74., 105.));
    assert!(matches!(e, VFoldError::PointNearCrossing { dist, .. } if dist < 1e-9), "{e}");
    assert!(
        e.places().iter().all(|p| (*p - pt(74., 105.)).hypot() < 0.5),
        "the place is the crossing: {:?}",
        e.places()
    );
    let e = err(&[pt(74., 65.), pt(74., 145.)], pt(74.5, 105.));
    assert!(
        matches!(e, VFoldError::PointNearCrossing { dist, .. } if (dist - 0.5).abs() < 1e-9),
        "within min_len of q: {e}"
    );
    // A cut that bends back over the apex.
    let e = err(&[pt(30., 80.), pt(30., 104.5), pt(74., 104.5), pt(74., 145.)], pt(30., 105.));
    assert!(matches!(e, VFoldError::PointOnCut { .. }), "{e}");
    // φ + θ_b ≥ 180°: the ends lie behind the apex.
    let e = err(&[pt(20., 65.), pt(74., 65.), pt(74., 145.), pt(20., 145.)], pt(34., 105.));
    assert!(matches!(e, VFoldError::ReachesBack { phi, theta_b } if phi + theta_b >= 180.0 - 1e-6), "{e}");
    let e = err(&[pt(74., 105.), pt(74., 145.)], pt(34., 105.));
    assert!(matches!(e, VFoldError::EndNearFold { end: CutEnd::Start, dist, .. } if dist < 1e-9), "{e}");
    let e = err(&[pt(74., 104.5), pt(74., 145.)], pt(34., 105.));
    assert!(
        matches!(e, VFoldError::EndNearFold { end: CutEnd::Start, dist, .. } if (dist - 0.5).abs() < 1e-9),
        "end within min_len of D: {e}"
    );
    assert!(
        e.places().iter().all(|p| (*p - pt(74., 104.5)).hypot() < 0.5),
        "the place is the cut's end: {:?}",
        e.places()
    );
    let e = solve_polyline(d, Sense::Valley, &[pt(74., 65.), pt(74., 145.)], pt(72., 105.), 3.0).unwrap_err();
    assert!(matches!(e, VFoldError::PointNearCrossing { min_len, .. } if min_len == 3.0), "{e}");
    // Diagonal A would run through the cut's hook.
    let e = err(&[pt(74., 65.), pt(74., 80.), pt(40., 80.), pt(40., 120.), pt(74., 145.)], pt(20., 105.));
    assert_eq!(e, VFoldError::DiagonalCrossesCut { end: CutEnd::Start }, "{e}");
    assert!(e.to_string().contains("diagonal fold A") && e.to_string().contains("crosses the cut"), "plain words: {e}");
    let e = err(&[pt(160., 65.), pt(160., 145.)], pt(34., 105.));
    assert_eq!(e, VFoldError::BeyondFoldEnd, "{e}");
    let e = err(&[pt(74., 65.), pt(74., 145.)], pt(-10., 105.));
    assert!(matches!(e, VFoldError::PointBeyondFold { point } if point == pt(-10., 105.)), "{e}");
    let e = err(&[pt(74., 65.), pt(74., 105.), pt(80., 65.)], pt(34., 105.));
    assert_eq!(e, VFoldError::OnlyTouches, "{e}");
    let e = solve(d, Sense::Valley, &[], pt(34., 105.), 1.0).unwrap_err();
    assert_eq!(e, VFoldError::NoCut, "{e}");
    let gap = [PathSeg::Line(Line::new((74., 65.), (74., 100.))), PathSeg::Line(Line::new((75., 100.), (74., 145.)))];
    let e = solve(d, Sense::Valley, &gap, pt(34., 105.), 1.0).unwrap_err();
    assert!(matches!(e, VFoldError::Gap { piece: 1, gap } if (gap - 1.0).abs() < 1e-9), "{e}");
    let e = solve_polyline(Line::new((5., 5.), (5., 5.)), Sense::Valley, &[pt(0., 0.), pt(1., 1.)], pt(5., 5.), 1.0)
        .unwrap_err();
    assert_eq!(e, VFoldError::NoFold, "{e}");
}
