//! V-folds (Glassner's single slit): the geometry on the sheet and the fold angles.
//!
//! The designer draws a cut that crosses a straight *driving* fold `D` once, at `q`, and picks a
//! point `p` (the apex) on `D`. Three diagonal folds fan out of `p`:
//!
//! * `A`, from `p` to the cut's **start** (the first point of the cut path), on one side of `D`;
//! * `B`, from `p` to the cut's **end**, on the other side of `D`;
//! * the middle fold `M`, between `A` and `B`, from `p` until it meets the cut.
//!
//! The V-fold region is bounded by `A`, `B` and the cut. `M` splits it into two planes:
//! [`VPlane::AM`] (between `A` and `M`) and [`VPlane::MB`] (between `M` and `B`). The part of `D`
//! strictly between `p` and `q` lies inside the region and is no longer a fold
//! ([`VFoldGeom::occluded`]); the rest of `D` still folds.
//!
//! # The angle rule, and which ray of `D` it is measured from
//!
//! `φ` is the angle between `A` and the ray of `D` that starts at `p` and points **toward the
//! slit** (toward `q`); `θ_b` is the angle between `B` and the same ray. `M` makes angle `θ_b`
//! with `A` and `φ` with `B`, inside the sector from `A` to `B` that holds `q` (whose opening is
//! `φ + θ_b`). So `M` leaves `p` at angle `φ − θ_b` from the ray toward `q`, on `A`'s side when
//! `φ > θ_b` and on `B`'s side when `φ < θ_b` (along `D` when they are equal).
//!
//! Why this ray: the vertex `p` has four folds, in order `D_out` (the ray of `D` away from the
//! slit, which still folds), `A`, `M`, `B`, with sector angles `180° − φ`, `θ_b`, `φ`,
//! `180° − θ_b`. Opposite sectors add up to 180° (Kawasaki), so the vertex folds flat, with one
//! degree of freedom (the card's opening). Measured from the other ray (away from the slit) the
//! same folds would give angles `180° − φ` and `180° − θ_b`, whose sum is above 180° for every
//! V-fold whose diagonals open by less than 180°, so the rule would never hold. `φ + θ_b < 180°`
//! makes the two sectors next to `M` the smallest ones, which makes `M` the odd fold out (the one
//! of opposite sense, below); at 180° the turn formula's denominator `cos((φ+θ_b)/2)` vanishes
//! and `A`, `B` would snap shut as soon as the card moves.
//!
//! # Senses
//!
//! `A` and `B` take the driving fold's sense, `M` the opposite one (like a box's top, bottom and
//! middle folds): a V-fold on a valley pops out toward the viewer, inside the card. By Maekawa a
//! degree-4 vertex has three folds of one sense and one of the other; the opposite pair `A`, `B`
//! turns by the same amount with the same sense, the opposite pair `D_out`, `M` by the same
//! amount with opposite senses. The tests close the kinematic loop with these senses and show
//! that flipped senses do not close it. On a mountain driving fold every sense flips (the loop
//! closes too; the wedge check is only made for the master card's valley).
//!
//! In 3D the notes' closed form for `M` has two roots; for every tested V-fold and opening
//! exactly one lies strictly inside the open card wedge, and it is the one the forward
//! kinematics gives (test `middle_fold_matches_the_closed_form`).
//!
//! # Fold angles
//!
//! At card opening `θ` (180° flat, 90° standard, 0° closed) the driving fold turns by
//! `ρ_D = 180° − θ`, `M` by `ρ_M = ρ_D`, and `A`, `B` by
//! `tan(ρ_A/2) = tan(ρ_B/2) = tan(ρ_D/2)·cos((φ−θ_b)/2)/cos((φ+θ_b)/2)` (computed with `atan2`
//! so that the closed card gives 180° exactly). The notes' formula is confirmed by the
//! forward-kinematics tests below to 1e-9 mm; no correction was needed.
//!
//! # Nested V-folds
//!
//! The driving fold may itself be a diagonal of another V-fold (or a fold of a feature standing
//! on one). The vertex at `p` only sees the dihedral angle of its driving fold, so the same rule
//! holds with `ρ_D` that fold's turn instead of the master card's `180° − θ`
//! ([`fold_turns_from`]; the kinematics follow the chain, [`crate::sketch::FoldLine::drive`]),
//! and the notes' closed form for `M` holds in the frame of the driving fold's two sides
//! wherever they are ([`middle_fold_direction`]). Tests close the loop independently at two and
//! three levels, at 0, 1, 30, 90, 150, 179 and 180°, and show that the master card's turn in
//! place of the driving diagonal's does not close it. A nested V-fold's point and crossing keep
//! at least [`crate::geom::MIN_EDGE`] from the point of the V-fold it stands on.
//!
//! # Plane tree
//!
//! [`VFoldGeom::plane_tree`] hangs `AM` from the driving-fold side its `A` diagonal lies on
//! (through `A`), and `MB` from `AM` (through `M`). The fold `B` ([`VFoldGeom::closing_hinge`])
//! closes the loop onto the other driving-fold side; it is not a tree edge. [`Side::A`] /
//! [`Side::B`] name the two sides of `D` (the sides holding the cut's start and end);
//! [`VFoldGeom::side_sign`] / [`VFoldGeom::side_of`] translate them to sheet geometry.
//!
//! Length: about 715 lines of code (a fifth of it this description) and 480 of tests beside
//! them (over the ~800-line guide only with its tests).

use crate::geom::{self, EPS};
use crate::motion::Sense;
use kurbo::{BezPath, Line, ParamCurve, ParamCurveNearest, PathSeg, Point, Shape, Vec2};
use std::f64::consts::PI;

/// Diagonals whose angles from the slit sum to within this of 180° reach back across it
/// (radians): rounding of the angles, not a V-fold.
const REACH_BACK: f64 = 1e-9;

/// A side of the driving fold: the one holding the cut's start (`A`) or its end (`B`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    A,
    B,
}

impl Side {
    pub fn other(self) -> Side {
        match self {
            Side::A => Side::B,
            Side::B => Side::A,
        }
    }
}

/// One of the two planes of a V-fold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VPlane {
    /// Between the diagonal `A` and the middle fold `M` ("P1").
    AM,
    /// Between the middle fold `M` and the diagonal `B` ("P2").
    MB,
}

/// One of the three diagonal folds of a V-fold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Diagonal {
    A,
    B,
    M,
}

/// What a V-fold plane hangs from in the plane tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parent {
    /// The plane of the driving fold's parent feature on that side of `D`.
    Driving(Side),
    /// The other V-fold plane.
    Plane(VPlane),
}

/// A fold joining a V-fold plane (`child`) to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hinge {
    pub child: VPlane,
    pub parent: Parent,
    pub diagonal: Diagonal,
    pub line: Line,
    pub sense: Sense,
}

/// How far one diagonal turns at an opening angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoldTurn {
    pub diagonal: Diagonal,
    pub line: Line,
    pub sense: Sense,
    /// Positive magnitude, degrees.
    pub turn_deg: f64,
}

impl FoldTurn {
    /// Signed fold angle in FOLD's convention (degrees, + valley, − mountain).
    pub fn signed_deg(&self) -> f64 {
        self.sense.sign() * self.turn_deg
    }
}

/// A solved V-fold, in sheet coordinates (mm, origin top-left, y down).
#[derive(Clone, Debug)]
pub struct VFoldGeom {
    /// Apex on the driving fold.
    pub p: Point,
    /// Where the cut crosses the driving fold.
    pub q: Point,
    /// The cut's start (on side A) and end (on side B).
    pub a_end: Point,
    pub b_end: Point,
    /// The diagonal folds, each from `p`. `m` ends where it meets the cut.
    pub a: Line,
    pub b: Line,
    pub m: Line,
    /// Angles (radians) of `A` and `B` from the ray of `D` from `p` toward `q`.
    pub phi: f64,
    pub theta_b: f64,
    /// The side of `D` the middle fold lies on (`A` when `φ ≥ θ_b`).
    pub m_side: Side,
    /// Senses of `A`, `B`, `M`.
    pub senses: (Sense, Sense, Sense),
    /// The driving fold and its sense, as given.
    pub driving: Line,
    pub driving_sense: Sense,
    /// The cut, as given.
    pub cut: Vec<PathSeg>,
    /// Where `M` meets the cut: (segment index, parameter).
    pub m_hit: (usize, f64),
}

/// Unsigned angle between two vectors, in `[0, π]`.
fn angle_between(u: Vec2, v: Vec2) -> f64 {
    u.cross(v).abs().atan2(u.dot(v))
}

fn rotate(v: Vec2, a: f64) -> Vec2 {
    let (s, c) = a.sin_cos();
    Vec2::new(v.x * c - v.y * s, v.x * s + v.y * c)
}

fn finite(p: Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

/// Which end of a V-fold's cut: its start (diagonal A's) or its end (diagonal B's).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutEnd {
    Start,
    End,
}

/// Why a cut and a point make no V-fold ([`solve`], [`project_onto_fold`]). Lengths in mm,
/// angles in degrees, points in sheet mm; pieces of the cut numbered from 1. `Display` gives the
/// words a designer reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VFoldError {
    /// The fold or the point has a coordinate that is not a number.
    NotANumber,
    /// The driving fold has no length.
    NoFold,
    /// The point's foot lies beyond the fold's ends.
    PointBeyondFold {
        point: Point,
    },
    /// The minimum length is not a number ≥ 0.
    BadMinimum {
        min_len: f64,
    },
    NoCut,
    /// Piece `piece` of the cut has a coordinate that is not a number.
    PieceNotANumber {
        piece: usize,
    },
    /// A gap between pieces `piece` and `piece + 1`.
    Gap {
        piece: usize,
        gap: f64,
    },
    /// Piece `piece` runs along the fold.
    AlongFold {
        piece: usize,
    },
    CrossesNot,
    /// The cut crosses the fold's line `times` times.
    CrossesMany {
        times: usize,
    },
    /// An end of the cut `dist` mm from the fold.
    EndNearFold {
        end: CutEnd,
        at: Point,
        dist: f64,
        min_len: f64,
    },
    /// Both ends on one side of the fold.
    OnlyTouches,
    /// The cut crosses the fold's line beyond its end.
    BeyondFoldEnd,
    /// The point `dist` mm from where the cut crosses the fold (at `crossing`).
    PointNearCrossing {
        dist: f64,
        crossing: Point,
        min_len: f64,
    },
    /// The point `dist` mm from the cut.
    PointOnCut {
        dist: f64,
        point: Point,
    },
    /// The diagonals open by `phi` + `theta_b` ≥ 180°.
    ReachesBack {
        phi: f64,
        theta_b: f64,
    },
    /// Diagonal to `end` only `length` mm long.
    ShortDiagonal {
        end: CutEnd,
        length: f64,
        min_len: f64,
    },
    /// Diagonal to `end` crosses the cut.
    DiagonalCrossesCut {
        end: CutEnd,
    },
    MiddleMissesCut,
    /// The middle fold only `length` mm long.
    ShortMiddle {
        length: f64,
        min_len: f64,
    },
}

impl std::fmt::Display for VFoldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let word = |e: &CutEnd| if *e == CutEnd::Start { "start" } else { "end" };
        match self {
            VFoldError::NotANumber => f.write_str("the fold or the point has a coordinate that is not a number"),
            VFoldError::NoFold => f.write_str("the driving fold has no length"),
            VFoldError::PointBeyondFold { point } => write!(
                f,
                "the V-fold's point ({:.1}, {:.1}) is beyond the end of its fold; pick a point along the fold",
                point.x, point.y
            ),
            VFoldError::BadMinimum { min_len } => {
                write!(f, "the minimum length must be a non-negative number, not {min_len}")
            }
            VFoldError::NoCut => f.write_str("the V-fold has no cut"),
            VFoldError::PieceNotANumber { piece } => {
                write!(f, "piece {piece} of the cut has a coordinate that is not a number")
            }
            VFoldError::Gap { piece, gap } => write!(
                f,
                "the cut has a gap of {gap:.3} mm between its pieces {piece} and {}; draw it as one stroke",
                piece + 1
            ),
            VFoldError::AlongFold { piece } => {
                write!(f, "piece {piece} of the cut runs along the fold; the cut must cross it")
            }
            VFoldError::CrossesNot => {
                f.write_str("the cut does not cross the fold; a V-fold's cut must cross its fold once")
            }
            VFoldError::CrossesMany { times } => write!(
                f,
                "the cut crosses the fold (or its extension) {times} times; a V-fold's cut must cross it exactly once"
            ),
            VFoldError::EndNearFold { end, at, dist, min_len } => write!(
                f,
                "the cut's {} ({:.1}, {:.1}) is {dist:.2} mm from the fold, too close: both ends must be at least {min_len} mm clear of it",
                word(end),
                at.x,
                at.y
            ),
            VFoldError::OnlyTouches => {
                f.write_str("the cut only touches the fold; it must cross from one side to the other")
            }
            VFoldError::BeyondFoldEnd => {
                f.write_str("the cut crosses the line of the fold beyond the fold's end; it must cross the fold itself")
            }
            VFoldError::PointNearCrossing { dist, min_len, .. } => write!(
                f,
                "the V-fold's point is {dist:.2} mm from where the cut crosses the fold; move it at least {min_len} mm away"
            ),
            VFoldError::PointOnCut { dist, .. } => {
                write!(f, "the V-fold's point lies on the cut ({dist:.2} mm away); move it along the fold")
            }
            VFoldError::ReachesBack { phi, theta_b } => write!(
                f,
                "the cut's ends reach back past the V-fold's point: its diagonals open by {phi:.1}° + {theta_b:.1}° = {:.1}°, which must stay under 180°; move the point further from the cut along the fold",
                phi + theta_b
            ),
            VFoldError::ShortDiagonal { end, length, min_len } => {
                let name = if *end == CutEnd::Start { "A (to the cut's start)" } else { "B (to the cut's end)" };
                write!(f, "diagonal fold {name} is {length:.2} mm long, shorter than {min_len} mm")
            }
            VFoldError::DiagonalCrossesCut { end } => write!(
                f,
                "diagonal fold {} from the V-fold's point to the cut's {} crosses the cut; reshape the cut or move the point",
                if *end == CutEnd::Start { "A" } else { "B" },
                word(end)
            ),
            VFoldError::MiddleMissesCut => f.write_str("the middle fold does not meet the cut; reshape the cut"),
            VFoldError::ShortMiddle { length, min_len } => {
                write!(f, "the middle fold is {length:.2} mm long, shorter than {min_len} mm")
            }
        }
    }
}

impl std::error::Error for VFoldError {}

impl VFoldError {
    /// Where on the sheet (mm), where the error has one place.
    pub fn places(&self) -> Vec<Point> {
        match self {
            VFoldError::PointBeyondFold { point } | VFoldError::PointOnCut { point, .. } => vec![*point],
            VFoldError::EndNearFold { at, .. } => vec![*at],
            VFoldError::PointNearCrossing { crossing, .. } => vec![*crossing],
            _ => vec![],
        }
    }
}

/// Signed distance of `pt` from the line through `driving` (positive on the side where
/// `(D.p1 − D.p0) × (pt − D.p0) > 0`; in y-down sheet coordinates, for a fold drawn left to
/// right, that is below it).
fn signed_distance(driving: Line, pt: Point) -> f64 {
    let d = driving.p1 - driving.p0;
    d.cross(pt - driving.p0) / d.hypot()
}

/// The foot of `pt` on the driving fold. Refuses a fold shorter than [`EPS`] and a point whose
/// foot falls beyond the fold's ends.
pub fn project_onto_fold(driving: Line, pt: Point) -> Result<Point, VFoldError> {
    let d = driving.p1 - driving.p0;
    let len2 = d.hypot2();
    if !(finite(driving.p0) && finite(driving.p1) && finite(pt)) {
        return Err(VFoldError::NotANumber);
    }
    if len2 < EPS * EPS {
        return Err(VFoldError::NoFold);
    }
    let t = (pt - driving.p0).dot(d) / len2;
    let slack = EPS / len2.sqrt();
    if t < -slack || t > 1.0 + slack {
        return Err(VFoldError::PointBeyondFold { point: pt });
    }
    Ok(driving.eval(t.clamp(0.0, 1.0)))
}

/// Straight cut pieces through `points` (a polyline).
pub fn polyline(points: &[Point]) -> Vec<PathSeg> {
    points.windows(2).map(|w| PathSeg::Line(Line::new(w[0], w[1]))).collect()
}

/// [`solve`] for a polyline cut.
pub fn solve_polyline(
    driving: Line,
    driving_sense: Sense,
    cut: &[Point],
    p: Point,
    min_len: f64,
) -> Result<VFoldGeom, VFoldError> {
    solve(driving, driving_sense, &polyline(cut), p, min_len)
}

/// Solve a V-fold on the straight fold `driving`, with the cut `cut` (a connected path; its
/// start is the A end, its end the B end) and the apex `p` (projected onto the fold here).
/// `min_len` (mm) is the shortest fold or gap the card can be made with.
pub fn solve(
    driving: Line,
    driving_sense: Sense,
    cut: &[PathSeg],
    p: Point,
    min_len: f64,
) -> Result<VFoldGeom, VFoldError> {
    if !(min_len.is_finite() && min_len >= 0.0) {
        return Err(VFoldError::BadMinimum { min_len });
    }
    let close = min_len.max(EPS);
    let p = project_onto_fold(driving, p)?;
    if cut.is_empty() {
        return Err(VFoldError::NoCut);
    }
    for (i, s) in cut.iter().enumerate() {
        let pts: &[Point] = match s {
            PathSeg::Line(l) => &[l.p0, l.p1],
            PathSeg::Quad(q) => &[q.p0, q.p1, q.p2],
            PathSeg::Cubic(c) => &[c.p0, c.p1, c.p2, c.p3],
        };
        if !pts.iter().all(|&p| finite(p)) {
            return Err(VFoldError::PieceNotANumber { piece: i + 1 });
        }
    }
    for (i, w) in cut.windows(2).enumerate() {
        let gap = (w[0].end() - w[1].start()).hypot();
        if gap > EPS {
            return Err(VFoldError::Gap { piece: i + 1, gap });
        }
    }
    let a_end = cut[0].start();
    let b_end = cut[cut.len() - 1].end();
    let dist = |pt: Point| signed_distance(driving, pt);

    // The cut must cross the whole line of the fold exactly once.
    let mut bbox = cut[0].bounding_box();
    for s in cut {
        bbox = bbox.union(s.bounding_box());
    }
    let bbox = bbox.union_pt(p).union_pt(driving.p0).union_pt(driving.p1);
    let far = bbox.width() + bbox.height() + 1.0;
    let u = (driving.p1 - driving.p0).normalize();
    let long = PathSeg::Line(Line::new(driving.p0 - u * far, driving.p1 + u * far));
    for (i, s) in cut.iter().enumerate() {
        if let PathSeg::Line(l) = s
            && dist(l.p0).abs() < EPS
            && dist(l.p1).abs() < EPS
            && l.length() > EPS
        {
            return Err(VFoldError::AlongFold { piece: i + 1 });
        }
    }
    let mut crossings: Vec<Point> = vec![];
    for s in cut {
        for (ts, _) in geom::intersections(s, &long) {
            let x = s.eval(ts);
            if !crossings.iter().any(|c| (*c - x).hypot() < 10.0 * EPS) {
                crossings.push(x);
            }
        }
    }
    let q = match crossings.as_slice() {
        [] => return Err(VFoldError::CrossesNot),
        [q] => *q,
        more => {
            return Err(VFoldError::CrossesMany { times: more.len() });
        }
    };
    let (da, db) = (dist(a_end), dist(b_end));
    for (end, d, pt) in [(CutEnd::Start, da, a_end), (CutEnd::End, db, b_end)] {
        if d.abs() < close {
            return Err(VFoldError::EndNearFold { end, at: pt, dist: d.abs(), min_len });
        }
    }
    if da.signum() == db.signum() {
        return Err(VFoldError::OnlyTouches);
    }
    let tq = (q - driving.p0).dot(driving.p1 - driving.p0) / (driving.p1 - driving.p0).hypot2();
    if !(-EPS..=1.0 + EPS).contains(&tq) {
        return Err(VFoldError::BeyondFoldEnd);
    }

    // The apex.
    let pq = (q - p).hypot();
    if pq < close {
        return Err(VFoldError::PointNearCrossing { dist: pq, crossing: q, min_len });
    }
    let near = cut.iter().map(|s| s.nearest(p, geom::NEAREST_ACC).distance_sq).fold(f64::INFINITY, f64::min).sqrt();
    if near < close {
        return Err(VFoldError::PointOnCut { dist: near, point: p });
    }

    // Angles from the ray toward the slit.
    let r = (q - p) / pq;
    let (va, vb) = (a_end - p, b_end - p);
    let phi = angle_between(r, va);
    let theta_b = angle_between(r, vb);
    if phi + theta_b >= PI - REACH_BACK {
        return Err(VFoldError::ReachesBack { phi: phi.to_degrees(), theta_b: theta_b.to_degrees() });
    }
    for (end, v) in [(CutEnd::Start, va), (CutEnd::End, vb)] {
        if v.hypot() < close {
            return Err(VFoldError::ShortDiagonal { end, length: v.hypot(), min_len });
        }
    }
    // The diagonals A and B must reach their cut ends without crossing the cut.
    for (name, end) in [(CutEnd::Start, a_end), (CutEnd::End, b_end)] {
        let diag = PathSeg::Line(Line::new(p, end));
        for s in cut {
            for (ts, _) in geom::intersections(s, &diag) {
                if (s.eval(ts) - end).hypot() > 10.0 * EPS {
                    return Err(VFoldError::DiagonalCrossesCut { end: name });
                }
            }
        }
    }

    // The middle fold: at φ − θ_b from the ray toward q, turning toward A when positive.
    let turn_a = r.cross(va).signum();
    let dir = rotate(r, turn_a * (phi - theta_b));
    let ray = PathSeg::Line(Line::new(p, p + dir * far));
    let mut best: Option<(f64, usize, f64)> = None;
    for (i, s) in cut.iter().enumerate() {
        for (ts, tr) in geom::intersections(s, &ray) {
            let d = tr * far;
            if d > EPS && best.is_none_or(|b| d < b.0) {
                best = Some((d, i, ts));
            }
        }
    }
    let Some((m_len, mi, mt)) = best else {
        return Err(VFoldError::MiddleMissesCut);
    };
    let m_end = cut[mi].eval(mt);
    if m_len < close {
        return Err(VFoldError::ShortMiddle { length: m_len, min_len });
    }
    let m_side = if phi >= theta_b { Side::A } else { Side::B };
    Ok(VFoldGeom {
        p,
        q,
        a_end,
        b_end,
        a: Line::new(p, a_end),
        b: Line::new(p, b_end),
        m: Line::new(p, m_end),
        phi,
        theta_b,
        m_side,
        senses: (driving_sense, driving_sense, driving_sense.opposite()),
        driving,
        driving_sense,
        cut: cut.to_vec(),
        m_hit: (mi, mt),
    })
}

/// Turns of `A`, `B`, `M` in degrees (positive magnitudes) at card opening `theta_deg`
/// (clamped to 0–180), for a V-fold on the master fold (or on any fold parallel to it):
/// `ρ_D = 180 − θ`, `ρ_M = ρ_D`,
/// `tan(ρ_A/2) = tan(ρ_B/2) = tan(ρ_D/2)·cos((φ−θ_b)/2)/cos((φ+θ_b)/2)`.
pub fn fold_turns(g: &VFoldGeom, theta_deg: f64) -> (f64, f64, f64) {
    fold_turns_from(g, 180.0 - theta_deg.clamp(0.0, 180.0))
}

/// Turns of `A`, `B`, `M` in degrees when the driving fold turns by `rho_d` degrees (clamped
/// to 0–180): the same formula as [`fold_turns`], for a V-fold whose driving fold is itself a
/// diagonal of another V-fold (nested V-folds: `rho_d` is that diagonal's turn). The vertex at
/// `p` only sees the dihedral angle of its driving fold, so the rule is the same at every level.
pub fn fold_turns_from(g: &VFoldGeom, rho_d: f64) -> (f64, f64, f64) {
    let rho_d = rho_d.clamp(0.0, 180.0);
    let rho_ab = crate::motion::v_turn(rho_d, g.phi, g.theta_b);
    (rho_ab, rho_ab, rho_d)
}

/// The notes' closed form for the middle fold in 3D, applied in the frame of the driving fold's
/// two sides wherever they are (the master card's base and backdrop, or the planes on either side
/// of another V-fold's diagonal): the unit world direction of `M` from `p`, trilaterated from the
/// directions of `A` (which lies in side A's plane, placed by `side_a`) and `B` (in side B's,
/// placed by `side_b`), at angle `θ_b` from `A` and `φ` from `B`. Of the two roots it takes the
/// one on the driving fold's valley side of both side planes (their design sides for a valley,
/// their backs for a mountain), the one inside the open wedge; when the sides lie flat the two
/// roots coincide. Placements map flat-frame points `(x, 0, y − half_height)` to the world.
/// `Err` when the sides have folded onto each other so that `A` and `B` point the same way
/// (the trilateration has no unique answer there).
pub fn middle_fold_direction(
    g: &VFoldGeom,
    side_a: &crate::motion::Rigid,
    side_b: &crate::motion::Rigid,
) -> Result<glam::DVec3, String> {
    use glam::DVec3;
    let dir = |v: Vec2| DVec3::new(v.x, 0.0, v.y).normalize();
    let a3 = side_a.rot * dir(g.a_end - g.p);
    let b3 = side_b.rot * dir(g.b_end - g.p);
    let cg = a3.dot(b3).clamp(-1.0, 1.0);
    let sg2 = 1.0 - cg * cg;
    if sg2 < geom::UNIT_ZERO {
        return Err("the V-fold's diagonals A and B point the same way, so its middle fold has no unique place".into());
    }
    let (beta_a, beta_b) = (g.theta_b, g.phi);
    let pc = (beta_a.cos() - cg * beta_b.cos()) / sg2;
    let qc = (beta_b.cos() - cg * beta_a.cos()) / sg2;
    let rc = (1.0 - pc * pc - qc * qc - 2.0 * pc * qc * cg).max(0.0).sqrt();
    let nrm = a3.cross(b3) / sg2.sqrt();
    let s = g.driving_sense.sign();
    let (na, nb) = (side_a.rot * DVec3::Y, side_b.rot * DVec3::Y);
    let inside = |m: DVec3| (s * m.dot(na)).min(s * m.dot(nb));
    let (plus, minus) = (pc * a3 + qc * b3 + rc * nrm, pc * a3 + qc * b3 - rc * nrm);
    Ok(if inside(plus) >= inside(minus) { plus } else { minus })
}

/// The three diagonals with their lines, senses and turns at card opening `theta_deg`.
pub fn turns_at(g: &VFoldGeom, theta_deg: f64) -> [FoldTurn; 3] {
    let (ta, tb, tm) = fold_turns(g, theta_deg);
    let (sa, sb, sm) = g.senses;
    [
        FoldTurn { diagonal: Diagonal::A, line: g.a, sense: sa, turn_deg: ta },
        FoldTurn { diagonal: Diagonal::B, line: g.b, sense: sb, turn_deg: tb },
        FoldTurn { diagonal: Diagonal::M, line: g.m, sense: sm, turn_deg: tm },
    ]
}

/// The driving-fold side a V-fold plane touches through its outer diagonal (`AM` through `A`,
/// `MB` through `B`).
pub fn hangs_from(_g: &VFoldGeom, plane: VPlane) -> Side {
    match plane {
        VPlane::AM => Side::A,
        VPlane::MB => Side::B,
    }
}

impl VFoldGeom {
    /// +1 when side `s` is where `(D.p1 − D.p0) × (x − D.p0) > 0` (for a fold drawn left to right
    /// in y-down sheet coordinates: below it, i.e. the base of the master card), −1 otherwise.
    pub fn side_sign(&self, s: Side) -> f64 {
        let end = match s {
            Side::A => self.a_end,
            Side::B => self.b_end,
        };
        signed_distance(self.driving, end).signum()
    }

    /// The side of the driving fold a sheet point lies on (`None` within [`EPS`] of its line).
    pub fn side_of(&self, pt: Point) -> Option<Side> {
        let d = signed_distance(self.driving, pt);
        if d.abs() < EPS {
            None
        } else if d.signum() == self.side_sign(Side::A) {
            Some(Side::A)
        } else {
            Some(Side::B)
        }
    }

    /// The V-fold plane that holds the part of `D` between `p` and `q` (the one not on `M`'s
    /// side). When `φ = θ_b`, `M` runs along that part of `D` and this returns `MB`.
    pub fn spans_driving(&self) -> VPlane {
        match self.m_side {
            Side::A => VPlane::MB,
            Side::B => VPlane::AM,
        }
    }

    /// The part of the driving fold inside the V-fold region, which no longer folds.
    pub fn occluded(&self) -> Line {
        Line::new(self.p, self.q)
    }

    /// The tree edges: `AM` from the driving side of `A` through `A`, then `MB` from `AM`
    /// through `M`.
    pub fn plane_tree(&self) -> [Hinge; 2] {
        let (sa, _, sm) = self.senses;
        [
            Hinge {
                child: VPlane::AM,
                parent: Parent::Driving(Side::A),
                diagonal: Diagonal::A,
                line: self.a,
                sense: sa,
            },
            Hinge {
                child: VPlane::MB,
                parent: Parent::Plane(VPlane::AM),
                diagonal: Diagonal::M,
                line: self.m,
                sense: sm,
            },
        ]
    }

    /// The fold that closes the loop: `MB` onto the driving side of `B`, through `B`.
    pub fn closing_hinge(&self) -> Hinge {
        Hinge {
            child: VPlane::MB,
            parent: Parent::Driving(Side::B),
            diagonal: Diagonal::B,
            line: self.b,
            sense: self.senses.1,
        }
    }

    /// The closed outline of a V-fold plane on the sheet, orientation not normalised:
    /// `AM` is p → A end → cut → M end → p, `MB` is p → M end → cut → B end → p.
    pub fn outline(&self, plane: VPlane) -> BezPath {
        let (mi, mt) = self.m_hit;
        let mut pieces: Vec<PathSeg> = vec![];
        match plane {
            VPlane::AM => {
                pieces.extend_from_slice(&self.cut[..mi]);
                pieces.push(self.cut[mi].subsegment(0.0..mt));
            }
            VPlane::MB => {
                pieces.push(self.cut[mi].subsegment(mt..1.0));
                pieces.extend_from_slice(&self.cut[mi + 1..]);
            }
        }
        let mut path = BezPath::new();
        path.move_to(self.p);
        path.line_to(pieces[0].start());
        for s in pieces.iter().filter(|s| (s.end() - s.start()).hypot() > EPS || !matches!(s, PathSeg::Line(_))) {
            match s {
                PathSeg::Line(l) => path.line_to(l.p1),
                PathSeg::Quad(q) => path.quad_to(q.p1, q.p2),
                PathSeg::Cubic(c) => path.curve_to(c.p1, c.p2, c.p3),
            }
        }
        path.close_path();
        path
    }

    /// A point well inside a V-fold plane (for the plane tree's `interior`).
    pub fn interior(&self, plane: VPlane) -> Point {
        let mut ring = vec![];
        kurbo::flatten(self.outline(plane), geom::FLATTEN_TOL, |el| match el {
            kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => ring.push(p),
            _ => {}
        });
        geom::interior_point(&[ring]).unwrap_or_else(|| {
            let far = if plane == VPlane::AM { self.a_end } else { self.b_end };
            let m = self.m.p1;
            Point::new((self.p.x + far.x + m.x) / 3.0, (self.p.y + far.y + m.y) / 3.0)
        })
    }
}

#[cfg(test)]
#[path = "vfold_tests.rs"]
mod tests;
