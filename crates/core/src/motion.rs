//! Rigid motions of the paper about its fold lines: which way a fold turns ([`Sense`]), a rigid
//! motion ([`Rigid`]), the turn of one plane about a fold ([`joint`]) and Glassner's single-slit
//! formula for a V-fold's outer diagonals ([`v_turn`]). Lengths in mm, angles in degrees unless a
//! name or comment says radians. The lowest layer of the kinematics: [`crate::vfold`] places its
//! diagonals with it, [`crate::kinematics`] poses whole models with it.

use glam::{DMat3, DVec3};
use kurbo::{Line, Point};

/// Mountain or valley, as seen from the design side of the sheet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sense {
    Mountain,
    Valley,
}

impl Sense {
    pub fn opposite(self) -> Sense {
        match self {
            Sense::Mountain => Sense::Valley,
            Sense::Valley => Sense::Mountain,
        }
    }
    /// +1 for valley, −1 for mountain (the sign of FOLD's `edges_foldAngle`).
    pub fn sign(self) -> f64 {
        match self {
            Sense::Mountain => -1.0,
            Sense::Valley => 1.0,
        }
    }
}

/// A rigid motion: `world = rot · p + trans`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    pub rot: DMat3,
    pub trans: DVec3,
}

impl Rigid {
    pub const IDENTITY: Rigid = Rigid { rot: DMat3::IDENTITY, trans: DVec3::ZERO };

    pub fn apply(&self, p: DVec3) -> DVec3 {
        self.rot * p + self.trans
    }

    /// `self ∘ other`: first `other`, then `self`.
    pub fn then(&self, other: &Rigid) -> Rigid {
        Rigid { rot: self.rot * other.rot, trans: self.rot * other.trans + self.trans }
    }

    /// Rotation by `angle` (radians, right-handed) about the line through `a` along `axis`.
    pub fn about(a: DVec3, axis: DVec3, angle: f64) -> Rigid {
        let rot = DMat3::from_axis_angle(axis.normalize(), angle);
        Rigid { rot, trans: a - rot * a }
    }
}

/// How far the outer diagonals of a V-fold turn (degrees, positive) when its driving fold turns
/// by `rho_d` degrees (clamped to 0–180), for diagonal angles `phi` and `theta_b` (radians):
/// Glassner's single slit, `tan(ρ/2) = tan(ρ_D/2)·cos((φ−θ_b)/2)/cos((φ+θ_b)/2)`, computed with
/// `atan2` so that a driving fold turned by 180° gives 180° exactly. The formula is local to the
/// V-fold's vertex: it holds for any driving fold, the master fold or a fold that itself turns
/// by a V-fold's angle (nested V-folds).
pub fn v_turn(rho_d: f64, phi: f64, theta_b: f64) -> f64 {
    let h = (rho_d.clamp(0.0, 180.0) / 2.0).to_radians();
    (2.0 * (h.sin() * ((phi - theta_b) / 2.0).cos()).atan2(h.cos() * ((phi + theta_b) / 2.0).cos())).to_degrees()
}

/// The rotation that carries a child plane (holding `child_point`) about `line` relative to its
/// parent, turning by `turn` degrees in the fold's sense.
pub fn joint(line: Line, child_point: Point, sense: Sense, turn_deg: f64, half_height: f64) -> Rigid {
    let lift = |p: Point| DVec3::new(p.x, 0.0, p.y - half_height);
    let a = lift(line.p0);
    let e = (lift(line.p1) - a).normalize();
    let w = lift(child_point) - a;
    let w_perp = w - e * e.dot(w);
    // Valley: the child's far side turns toward the design side (+Y in the flat frame).
    let axis = if e.cross(w_perp).y > 0.0 { e } else { -e };
    Rigid::about(a, axis, sense.sign() * turn_deg.to_radians())
}
