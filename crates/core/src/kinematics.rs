//! 3D pose of every plane at an opening angle, by forward kinematics over the plane tree.
//!
//! World frame (metres-free, mm): X along the spine to the right, Y up, Z toward the viewer.
//! The base lies on the table (Y = 0) with its design side up; a flat sheet point `(x, y)` sits at
//! `(x, 0, y − H/2)`. The opening angle θ is 180° flat, 90° standard, 0° closed. Each plane's
//! placement is its parent's placement composed with a rotation about the fold that joins them;
//! a valley fold turns the child toward the parent's design side.
//!
//! How far each fold turns: the master fold by `180° − θ`; every fold parallel to its driving
//! fold (a box's or shape's three folds, a V-fold's middle diagonal) by as much as that driving
//! fold; a V-fold's outer diagonals by the single-slit formula ([`v_turn`]) of their driving
//! fold's turn. A feature standing on a V-fold's diagonal (a nested V-fold, or a box or shape
//! drawn in the diagonal's frame) is driven by that diagonal's turn, so its fold angles follow
//! the chain of V-diagonals down from the master fold ([`FoldLine::drive`]).

use crate::model::{EdgeKind, Model};
pub use crate::motion::{Rigid, joint, v_turn};
use crate::sketch::{FoldLine, Joint};
use glam::DVec3;
use kurbo::{ParamCurve, PathSeg, Point};

/// Placement of every plane (index = plane) at one opening angle.
#[derive(Clone, Debug)]
pub struct Pose {
    pub theta: f64,
    pub planes: Vec<Rigid>,
    /// Half the sheet height: the flat frame puts the spine at z = 0.
    pub half_height: f64,
}

impl Pose {
    /// Flat-frame point of a sheet point.
    pub fn lift(&self, p: Point) -> DVec3 {
        DVec3::new(p.x, 0.0, p.y - self.half_height)
    }

    /// World position of sheet point `p` on plane `plane`.
    pub fn world(&self, plane: usize, p: Point) -> DVec3 {
        self.planes[plane].apply(self.lift(p))
    }
}

/// How far the driving fold of `fold`'s feature turns at opening angle `theta` (degrees, positive):
/// the master fold's `180° − θ`, passed through the single-slit formula of every outer V-diagonal
/// in [`FoldLine::drive`], outermost first.
pub fn driving_turn(fold: &FoldLine, theta: f64) -> f64 {
    let rho_master = 180.0 - theta.clamp(0.0, 180.0);
    fold.drive.iter().fold(rho_master, |rho, &(phi, theta_b)| v_turn(rho, phi, theta_b))
}

/// How far a fold turns at opening angle `theta` (degrees), as a positive angle in degrees.
pub fn fold_turn(fold: &FoldLine, theta: f64) -> f64 {
    let rho_d = driving_turn(fold, theta);
    match fold.joint {
        // Parallel folds (and a V-fold's middle diagonal) turn by as much as their driving fold.
        Joint::Parallel => rho_d,
        // Glassner's single slit, applied to the driving fold's turn.
        Joint::VDiagonal { phi, theta_b } => v_turn(rho_d, phi, theta_b),
    }
}

/// Signed fold angle in FOLD's convention (degrees, + valley, − mountain).
pub fn fold_angle(fold: &FoldLine, theta: f64) -> f64 {
    fold.sense.sign() * fold_turn(fold, theta)
}

/// Forward kinematics over the plane tree at opening angle `theta` (degrees, clamped to 0–180).
pub fn pose(m: &Model, theta: f64) -> Pose {
    let theta = theta.clamp(0.0, 180.0);
    let hh = m.sketch.card.height / 2.0;
    let mut planes = vec![Rigid::IDENTITY; m.planes.len()];
    let master = &m.sketch.folds[crate::sketch::MASTER_FOLD];
    // The base stays on the table; the backdrop turns about the master fold.
    planes[m.backdrop] = joint(master.line, m.planes[m.backdrop].interior, master.sense, fold_turn(master, theta), hh);
    for &p in &m.order {
        let plane = &m.planes[p];
        let (Some(parent), Some(e)) = (plane.parent, plane.parent_edge) else { continue };
        let EdgeKind::Fold(fl) = m.graph.edges[e].tag.kind else { continue };
        let fold = &m.sketch.folds[fl];
        let j = joint(fold.line, plane.interior, fold.sense, fold_turn(fold, theta), hh);
        planes[p] = planes[parent].then(&j);
    }
    for (p, plane) in m.planes.iter().enumerate() {
        if plane.hole
            && let Some(h) = plane.parent
        {
            planes[p] = planes[h];
        }
    }
    Pose { theta, planes, half_height: hh }
}

/// The fold piece whose two planes disagree most about where it is, and by how much (mm).
pub fn worst_fold_gap(m: &Model, pose: &Pose) -> Option<(usize, f64)> {
    let mut worst: Option<(usize, f64)> = None;
    for (e, edge) in m.graph.edges.iter().enumerate() {
        if !matches!(edge.tag.kind, EdgeKind::Fold(_)) {
            continue;
        }
        let (Some(a), Some(b)) = m.sides(e) else { continue };
        let gap = [edge.seg.start(), edge.seg.end()]
            .iter()
            .map(|&p| (pose.world(a, p) - pose.world(b, p)).length())
            .fold(0.0, f64::max);
        if worst.is_none_or(|w| gap > w.1) {
            worst = Some((e, gap));
        }
    }
    worst
}

/// Pieces a curved edge is sampled in by [`worst_wedge`]: enough that a cubic between two
/// samples bulges by far less than the meshes' 0.05 mm flattening.
const WEDGE_SAMPLES: usize = 16;

/// The paper plane that reaches furthest through the base or the backdrop (mm), if any does.
pub fn worst_wedge(m: &Model, pose: &Pose) -> Option<(usize, f64)> {
    let (base_n, base_o) = plane_frame(pose, m.base);
    let (back_n, back_o) = plane_frame(pose, m.backdrop);
    let mut worst: Option<(usize, f64)> = None;
    for p in m.paper() {
        for h in m.graph.ring(m.graph.faces[p].outer) {
            // The edge's start and, along a curved edge (a freeform's cut), points between:
            // a curve can bulge through the card between its ends.
            let seg = m.graph.edges[h / 2].seg;
            let inner = if matches!(seg, PathSeg::Line(_)) { 0 } else { WEDGE_SAMPLES };
            let start = std::iter::once(m.graph.vertices[m.graph.halves[h].origin]);
            let along = (1..inner).map(|k| seg.eval(k as f64 / inner as f64));
            for at in start.chain(along) {
                let q = pose.world(p, at);
                let depth = (-(q - base_o).dot(base_n)).max(-(q - back_o).dot(back_n));
                if depth > 0.0 && worst.is_none_or(|w| depth > w.1) {
                    worst = Some((p, depth));
                }
            }
        }
    }
    worst
}

/// Design-side normal and a point of a plane in the world.
pub fn plane_frame(pose: &Pose, p: usize) -> (DVec3, DVec3) {
    let r = &pose.planes[p];
    // The flat frame's plane is Y = 0, so its origin lies on every plane.
    (r.rot * DVec3::Y, r.trans)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, FeatureSpec};

    fn solved(boxes: &[([f64; 2], [f64; 2])]) -> Model {
        let mut d = Design::new(148.0, 210.0);
        for (a, b) in boxes {
            d.features.push(FeatureSpec::Box { from: *a, to: *b });
        }
        Model::solve(&d).expect("folds")
    }

    #[test]
    fn the_backdrop_stands_up_at_90_and_lies_on_the_base_at_0() {
        let m = solved(&[]);
        let top_left = Point::new(0.0, 0.0);
        let p = pose(&m, 90.0).world(m.backdrop, top_left);
        assert!((p - DVec3::new(0.0, 105.0, 0.0)).length() < 1e-9, "straight up at 90°: {p}");
        let p = pose(&m, 180.0).world(m.backdrop, top_left);
        assert!((p - DVec3::new(0.0, 0.0, -105.0)).length() < 1e-9, "flat at 180°: {p}");
        let p = pose(&m, 0.0).world(m.backdrop, top_left);
        assert!((p - DVec3::new(0.0, 0.0, 105.0)).length() < 1e-9, "on top of the base at 0°: {p}");
        let p = pose(&m, 90.0).world(m.base, Point::new(10.0, 210.0));
        assert!((p - DVec3::new(10.0, 0.0, 105.0)).length() < 1e-9, "the base does not move: {p}");
    }

    /// The notes' closed form: at θ a point with 90° coordinates (d, h) sits at
    /// (x, h·sin θ, d + h·cos θ) in this frame (Y up, Z toward the viewer).
    #[test]
    fn box_planes_match_the_shear_closed_form() {
        // top 80 (a = 25 above the fold), bottom 130 (b = 25 below): middle at 105.
        let m = solved(&[([44., 70.], [104., 130.])]); // a = 35, b = 25, middle at 95
        let (a, b) = (35.0, 25.0);
        for theta in [0.0f64, 30.0, 45.0, 90.0, 135.0, 180.0] {
            let pz = pose(&m, theta);
            let t = theta.to_radians();
            let expect = |d: f64, h: f64, x: f64| DVec3::new(x, h * t.sin(), d + h * t.cos());
            // Roof (top plane) corner at the middle fold: (d, h) = (b, a).
            let roof =
                m.paper().find(|&p| m.planes[p].feature == Some(0) && (m.planes[p].top - 70.0).abs() < 1e-9).unwrap();
            let got = pz.world(roof, Point::new(44.0, 95.0));
            assert!((got - expect(b, a, 44.0)).length() < 1e-9, "θ {theta}: roof edge {got} vs {}", expect(b, a, 44.0));
            let got = pz.world(roof, Point::new(104.0, 70.0));
            assert!((got - expect(0.0, a, 104.0)).length() < 1e-9, "θ {theta}: top fold on the backdrop");
            // Front plane bottom at the base: (b, 0).
            let front =
                m.paper().find(|&p| m.planes[p].feature == Some(0) && (m.planes[p].top - 95.0).abs() < 1e-9).unwrap();
            let got = pz.world(front, Point::new(60.0, 130.0));
            assert!((got - expect(b, 0.0, 60.0)).length() < 1e-9, "θ {theta}: bottom fold {got}");
        }
    }

    #[test]
    fn folds_close_up_and_stay_in_the_wedge() {
        let m = solved(&[([30., 70.], [118., 140.]), ([50., 95.], [98., 115.]), ([60., 100.], [80., 108.])]);
        for theta in [0.0, 10.0, 45.0, 90.0, 135.0, 180.0] {
            let pz = pose(&m, theta);
            let gap = worst_fold_gap(&m, &pz).map_or(0.0, |w| w.1);
            assert!(gap < 1e-9, "θ {theta}: folds agree within 1e-9 mm, off by {gap}");
            assert!(worst_wedge(&m, &pz).is_none_or(|w| w.1 < 1e-9), "θ {theta}: nothing through the card");
        }
    }
}
