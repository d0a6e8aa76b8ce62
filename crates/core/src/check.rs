//! The invariant check every test runs on every design it builds: at an opening angle, every
//! plane is a rigid (unstretched, unmirrored, flat) copy of its 2D shape, planes joined by a fold
//! agree where that fold is in 3D, and no plane passes through the base or the backdrop.

use crate::folded::{self, Assign, Mesh};
use crate::kinematics;
use crate::model::Model;
use glam::DVec3;

/// Tolerance of the invariant check (mm).
pub const TOL: f64 = 1e-6;
/// A face's folded area may differ from its flat area by this share of it (unitless, of at least
/// 1 mm²): rounding in the poses, far under a real stretch.
pub const AREA_SHARE: f64 = 1e-6;
/// A fold may turn past 180° by this much (degrees): rounding in the single-slit formula.
pub const ANGLE_SLACK: f64 = 1e-9;

/// One broken invariant.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub what: &'static str,
    pub detail: String,
}

/// All violations at opening angle `theta` (empty when the design folds).
pub fn invariants(m: &Model, theta: f64) -> Vec<Violation> {
    let pose = kinematics::pose(m, theta);
    let mesh = folded::mesh_with_pose(m, &pose, crate::geom::FLATTEN_TOL);
    let mut out = mesh_invariants(&mesh);
    // Shared folds agree: each plane beside a fold puts its ends in the same place.
    if let Some((e, gap)) = kinematics::worst_fold_gap(m, &pose)
        && gap > TOL
    {
        out.push(Violation { what: "fold", detail: format!("fold piece {e} is {gap} mm apart in its two planes") });
    }
    // Fold vertices shared in the mesh really are where every plane around them puts them.
    for (f, ring) in mesh.faces.iter().enumerate() {
        let p = mesh.face_plane[f];
        for &v in ring {
            let d = (pose.world(p, mesh.v2[v]) - mesh.v3[v]).length();
            if d > TOL {
                out.push(Violation { what: "shared", detail: format!("vertex {v} of plane {p} is {d} mm off") });
                break;
            }
        }
    }
    out
}

/// Checks that need only the mesh: rigid faces, nothing through the card.
pub fn mesh_invariants(mesh: &Mesh) -> Vec<Violation> {
    let mut out = vec![];
    for (f, ring) in mesh.faces.iter().enumerate() {
        let n = ring.len();
        if n < 3 {
            out.push(Violation { what: "face", detail: format!("face {f} has {n} vertices") });
            continue;
        }
        // Isometry on the ring and on chords from the first vertex.
        let mut worst: f64 = 0.0;
        for i in 0..n {
            for j in [(i + 1) % n, (i + n / 2) % n] {
                let d2 = (mesh.v2[ring[i]] - mesh.v2[ring[j]]).hypot();
                let d3 = (mesh.v3[ring[i]] - mesh.v3[ring[j]]).length();
                worst = worst.max((d2 - d3).abs());
            }
        }
        if worst > TOL {
            out.push(Violation { what: "rigid", detail: format!("face {f} stretches by {worst} mm") });
        }
        // Flat and not mirrored: 2D and 3D agree on signed area about the face normal.
        let o2 = mesh.v2[ring[0]];
        let o3 = mesh.v3[ring[0]];
        let mut area2 = 0.0;
        let mut area3 = DVec3::ZERO;
        for i in 1..n - 1 {
            let (a, b) = (mesh.v2[ring[i]] - o2, mesh.v2[ring[i + 1]] - o2);
            area2 += a.cross(b) / 2.0;
            area3 += (mesh.v3[ring[i]] - o3).cross(mesh.v3[ring[i + 1]] - o3) / 2.0;
        }
        if (area3.length() - area2.abs()).abs() > AREA_SHARE * area2.abs().max(1.0) {
            out.push(Violation {
                what: "flat",
                detail: format!("face {f}: area {area2} flat, {} folded", area3.length()),
            });
        }
    }
    // Nothing through the card: the base is the plane Y = 0 (design side up), the backdrop the
    // plane through the spine at the opening angle.
    let t = mesh.theta.to_radians();
    let back_n = DVec3::new(0.0, -t.cos(), t.sin());
    let mut through = 0;
    let mut depth: f64 = 0.0;
    for q in &mesh.v3 {
        let d = (-q.y).max(-q.dot(back_n));
        if d > TOL {
            through += 1;
            depth = depth.max(d);
        }
    }
    if through > 0 {
        out.push(Violation {
            what: "wedge",
            detail: format!("{through} vertices pass through the card, by up to {depth} mm"),
        });
    }
    for e in &mesh.edges {
        if matches!(e.assign, Assign::Mountain | Assign::Valley) && e.angle.abs() > 180.0 + ANGLE_SLACK {
            out.push(Violation { what: "angle", detail: format!("fold angle {} out of range", e.angle) });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, FeatureSpec};

    #[test]
    fn a_good_box_passes_and_a_broken_pose_fails() {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 130.] });
        let m = Model::solve(&d).unwrap();
        for theta in crate::model::CHECK_ANGLES {
            let v = invariants(&m, theta);
            assert!(v.is_empty(), "θ {theta}: {v:?}");
        }
        // Stretch one face of a real mesh: the check must see it.
        let mut mesh = folded::mesh(&m, 90.0, 0.05);
        let v = mesh.faces[0][0];
        mesh.v3[v].x += 0.01;
        let found = mesh_invariants(&mesh);
        assert!(found.iter().any(|x| x.what == "rigid"), "stretch is caught: {found:?}");
        // Push a vertex through the base.
        let mut mesh = folded::mesh(&m, 90.0, 0.05);
        mesh.v3[0].y = -0.5;
        assert!(mesh_invariants(&mesh).iter().any(|x| x.what == "wedge"), "through the base is caught");
    }
}
