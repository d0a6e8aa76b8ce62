//! Collisions: paper planes that would pass through each other while the card opens or closes.
//!
//! Length: about 536 lines of code and 422 of tests beside them (over the ~800-line
//! guide only with its tests, which exercise this module's rules on whole designs).
//!
//! # What is tested
//!
//! The opening angle is sampled and at each sample every paper plane is posed by the forward
//! kinematics ([`kinematics::pose`]); pairs of planes whose 3D bounding boxes overlap (the broad
//! phase, a sweep over X) get the exact test [`crossing`]. The degenerate poses exactly flat
//! (180°) and exactly closed (0°) are never sampled: there every plane lies in one plane and
//! faces legitimately coincide.
//!
//! - [`sweep_angles`]: every [`STEP`] = 2° from 2° to 178° (89 poses), what `foldlings check` runs.
//!   Between two samples the master fold turns by 2° (a point 100 mm from it moves 3.5 mm; a
//!   V-fold's outer diagonals turn by about as much, faster when its two angles sum to nearly
//!   180°). Only a crossing lasting less than 2° of opening can fall between two samples, and
//!   a reported first or last angle is within 2° of the true one (test
//!   `the_reported_angles_bracket_the_true_ones`). The collisions found in accepted designs
//!   last tens of degrees: they start as the card closes.
//! - [`display_angles`]: every 5° from 45° to 135° (19 poses), what [`crate::Model::solve`] runs to
//!   refuse (see the policy below).
//!
//! **Planes parallel to the base or the backdrop** (every plane of boxes, polygons and freeform
//! pop-ups: its folds back to the backdrop are all horizontal and turn by 180° − θ) are a *shear*
//! of their 90° pose: with (X, Y, Z) its position at 90°, a point sits at
//! (X, Y·sin θ, Z + Y·cos θ) at opening θ (`/work/shared/notes/geometry.md`, test
//! `shear_planes_are_a_shear_of_their_90_degree_pose`). That map is linear and invertible for
//! 0° < θ < 180°, so two such planes cross at every open angle or at none: their pair is tested
//! once, at 90°, and a crossing is reported from the first to the last sampled angle. Only pairs
//! involving a V-fold plane (slanted, moving differently) are tested at every sample. This keeps
//! the check of a 100-box design at one pose.
//!
//! # The exact test
//!
//! Two planar polygons (outline and holes, curves flattened within [`geom::FLATTEN_TOL`]) pass
//! through each other when each has paper strictly on both sides of the other's plane (farther
//! than [`TOUCH`]) and the segments in which they cut the line common to both planes overlap by
//! more than [`MIN_CROSSING`]. Planes that share a fold, or meet at a vertex, touch and are not
//! skipped: a plane hinged on another lies on one side of it (its fold is on the other's plane
//! within [`TOUCH`]), and two planes meeting only at a vertex cut the common line in segments that
//! meet only at that vertex. A vertex or edge lying on the other plane is counted once on each
//! side of it ([`section`]), so paper resting edge-on against a plane is a touch, not a crossing.
//! Two coplanar planes lie on each other and do not pass through each other: not a collision.
//!
//! # Policy
//!
//! - **Refused** by [`crate::Model::solve`]: planes that pass through each other at an opening
//!   between 45° and 135° ([`display_angles`]), the range a standing card is opened to and shown in (and
//!   the range the solver's other checks sample at 45°, 90° and 135°). Such a card cannot stand
//!   open without paper passing through paper. The refusal names the newest feature whose
//!   addition makes it collide (as for every card-level refusal, found by the solver's
//!   shortest failing prefix), the other feature or the backdrop or base, and the angle.
//! - **Flagged** by `foldlings check` (a `collision:` line per pair of features, with the first
//!   and last colliding angle of the sweep): planes that pass through each other only while
//!   the card is nearly closed (below 45°) or nearly flat (above 135°). The card stands and is
//!   shown; closing it flat or laying it open bends the paper past the other piece. A designer
//!   may accept that for a display piece (card stock flexes), so it is a warning.

use crate::geom;
use crate::kinematics::{self, Pose};
use crate::model::{EdgeKind, Model, kind_name};
use crate::sketch::Joint;
use glam::DVec3;
use kurbo::Point;

/// Sampling step of the full sweep (degrees).
pub const STEP: f64 = 2.0;
/// Sampling step of the solver's refusal range (degrees).
pub const DISPLAY_STEP: f64 = 5.0;
/// The opening range in which a collision refuses the design (degrees).
pub const DISPLAY_RANGE: (f64, f64) = (45.0, 135.0);
/// Points closer than this to a plane are on it (mm).
pub const TOUCH: f64 = 1e-6;
/// Crossings shorter than this along the line common to both planes are touches (mm).
pub const MIN_CROSSING: f64 = 1e-3;
/// Share of a step lost to rounding in `(to − from) / step` that still counts the last angle
/// (unitless).
const STEP_ROUNDING: f64 = 1e-9;
/// Padding of a sheared box, as a share of its largest coordinate (unitless; the box in mm):
/// rounding of the shear's sine and cosine.
const SHEAR_PAD: f64 = 1e-9;

/// The angles of the full sweep: 2°, 4°, …, 178°.
pub fn sweep_angles() -> Vec<f64> {
    angles(STEP, 180.0 - STEP, STEP)
}

/// The angles the solver refuses at: 45°, 50°, …, 135°.
pub fn display_angles() -> Vec<f64> {
    angles(DISPLAY_RANGE.0, DISPLAY_RANGE.1, DISPLAY_STEP)
}

/// `from`, `from + step`, … up to `to` (inclusive within rounding).
pub fn angles(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step + STEP_ROUNDING).floor().max(0.0) as usize;
    (0..=n).map(|k| from + step * k as f64).collect()
}

/// Two paper planes that pass through each other.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// The two planes (indices into `model.planes`), the lower index first.
    pub planes: (usize, usize),
    /// Their features (solved feature indices; `None`: the master card's backdrop or base).
    pub features: (Option<usize>, Option<usize>),
    /// The first sampled opening angle (ascending, degrees) at which they cross.
    pub theta: f64,
    /// The last sampled angle at which they cross.
    pub last: f64,
    /// At `theta`: the length of the segment along which they pass through each other (mm).
    pub crossing: f64,
    /// The longest such segment over the sampled angles (mm).
    pub worst: f64,
}

impl Collision {
    /// The newest feature involved (the one a refusal names).
    pub fn newest(&self) -> Option<usize> {
        self.features.0.max(self.features.1)
    }
}

/// One plane placed in the world at one pose.
#[derive(Clone, Debug)]
pub struct Placed {
    /// Unit normal and a point of the plane.
    pub normal: DVec3,
    pub origin: DVec3,
    /// Outline first, then holes.
    pub rings: Vec<Vec<DVec3>>,
}

impl Placed {
    fn vertices(&self) -> impl Iterator<Item = &DVec3> {
        self.rings.iter().flatten()
    }
}

/// Whether paper `a` and paper `b` pass through each other, and along how long a segment (mm).
///
/// Each is a planar polygon with holes (`rings`: outline first; orientation does not matter)
/// lying in the plane (`normal`, `origin`).
pub fn crossing(a: &Placed, b: &Placed) -> Option<f64> {
    let da: Vec<f64> = a.vertices().map(|q| (*q - b.origin).dot(b.normal)).collect();
    if !straddles(&da) {
        return None;
    }
    let db: Vec<f64> = b.vertices().map(|q| (*q - a.origin).dot(a.normal)).collect();
    if !straddles(&db) {
        return None;
    }
    let u = a.normal.cross(b.normal);
    if u.length() < geom::UNIT_ZERO {
        return None;
    }
    let u = u.normalize();
    let sa = section(&a.rings, &da, u);
    let sb = section(&b.rings, &db, u);
    let len: f64 = intersect(&sa, &sb).iter().map(|(s, t)| t - s).sum();
    (len > MIN_CROSSING).then_some(len)
}

fn straddles(d: &[f64]) -> bool {
    d.iter().any(|&x| x > TOUCH) && d.iter().any(|&x| x < -TOUCH)
}

/// The parts of the line common to both planes (direction `u`, as parameters along it) that lie
/// inside the polygon `rings`, whose vertices are at signed distances `d` from the other plane.
///
/// Points within [`TOUCH`] of the other plane are put on its positive side, then on its negative
/// side; the section is what lies inside both times. Where the polygon really crosses the plane
/// both agree; where it only touches the plane from one side (an edge or a vertex lying on it)
/// one of the two has nothing there.
pub fn section(rings: &[Vec<DVec3>], d: &[f64], u: DVec3) -> Vec<(f64, f64)> {
    let side = |x: f64, zero: bool| if x.abs() <= TOUCH { zero } else { x > 0.0 };
    let mut out: Option<Vec<(f64, f64)>> = None;
    for zero in [true, false] {
        let mut ts = vec![];
        let mut k = 0;
        for ring in rings {
            let n = ring.len();
            for i in 0..n {
                let j = (i + 1) % n;
                let (x, y) = (d[k + i], d[k + j]);
                if side(x, zero) != side(y, zero) {
                    let t = if x == y { 0.0 } else { (x / (x - y)).clamp(0.0, 1.0) };
                    ts.push((ring[i] + (ring[j] - ring[i]) * t).dot(u));
                }
            }
            k += n;
        }
        ts.sort_by(f64::total_cmp);
        let iv: Vec<(f64, f64)> = ts.chunks_exact(2).map(|w| (w[0], w[1])).collect();
        out = Some(match out {
            None => iv,
            Some(prev) => intersect(&prev, &iv),
        });
    }
    out.unwrap_or_default()
}

/// Intersection of two sorted lists of disjoint intervals.
fn intersect(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let (mut i, mut j) = (0, 0);
    let mut out = vec![];
    while i < a.len() && j < b.len() {
        let (s, t) = (a[i].0.max(b[j].0), a[i].1.min(b[j].1));
        if t > s {
            out.push((s, t));
        }
        if a[i].1 < b[j].1 { i += 1 } else { j += 1 }
    }
    out
}

/// The planes of a solved model prepared for posing: flattened rings, which are shears of
/// their 90° pose, and their 90° placements.
pub struct Prepared<'m> {
    m: &'m Model,
    paper: Vec<usize>,
    rings: Vec<Vec<Vec<Point>>>,
    /// Per plane index: parallel to the base or the backdrop at every opening.
    shear: Vec<bool>,
    /// Per plane index: placed at 90° (paper planes only).
    at90: Vec<Option<Placed>>,
    /// Per plane index: the box of `at90` (computed once: the shear planes' boxes at every
    /// sampled angle are shears of it).
    box90: Vec<Option<Aabb>>,
}

type Aabb = (DVec3, DVec3);

/// Buffers of [`Prepared::moving_pairs`], kept from one sampled angle to the next.
#[derive(Default)]
struct Scratch {
    placed: Vec<Placed>,
    valid: Vec<bool>,
}

fn aabb(pl: &Placed) -> Aabb {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for q in pl.vertices() {
        lo = lo.min(*q);
        hi = hi.max(*q);
    }
    (lo - DVec3::splat(TOUCH), hi + DVec3::splat(TOUCH))
}

/// The box holding the shear image at `theta` of a box at 90°: (X, Y, Z) ↦ (X, Y·sin θ, Z + Y·cos θ).
fn sheared(b: Aabb, theta: f64) -> Aabb {
    let (s, c) = theta.to_radians().sin_cos();
    let (lo, hi) = b;
    let (z0, z1) = ((lo.y * c).min(hi.y * c), (lo.y * c).max(hi.y * c));
    let pad = DVec3::splat(SHEAR_PAD * (1.0 + hi.abs().max(lo.abs()).max_element()));
    (DVec3::new(lo.x, lo.y * s, lo.z + z0) - pad, DVec3::new(hi.x, hi.y * s, hi.z + z1) + pad)
}

/// Pairs of overlapping boxes (`(plane, box)` lists), each pair once, by a sweep over X; `keep`
/// filters pairs before the other axes are compared.
fn overlapping(mut boxes: Vec<(usize, Aabb)>, keep: impl Fn(usize, usize) -> bool) -> Vec<(usize, usize)> {
    boxes.sort_by(|a, b| a.1.0.x.total_cmp(&b.1.0.x));
    let mut out = vec![];
    let mut active: Vec<usize> = vec![];
    for k in 0..boxes.len() {
        let (p, (lo, hi)) = boxes[k];
        active.retain(|&j| boxes[j].1.1.x >= lo.x);
        for &j in &active {
            let (q, (qlo, qhi)) = boxes[j];
            if !keep(p, q) || qlo.y > hi.y || qhi.y < lo.y || qlo.z > hi.z || qhi.z < lo.z {
                continue;
            }
            out.push((p.min(q), p.max(q)));
        }
        active.push(k);
    }
    out.sort_unstable();
    out
}

/// The exact test, the smaller polygon first: most pairs are refused by its side test alone.
fn test(a: &Placed, b: &Placed) -> Option<f64> {
    let size = |p: &Placed| p.rings.iter().map(Vec::len).sum::<usize>();
    if size(a) <= size(b) { crossing(a, b) } else { crossing(b, a) }
}

impl<'m> Prepared<'m> {
    pub fn new(m: &'m Model) -> Prepared<'m> {
        let paper: Vec<usize> = m.paper().collect();
        let mut rings = vec![vec![]; m.planes.len()];
        for &p in &paper {
            rings[p] = m.graph.face_rings(p, geom::FLATTEN_TOL);
        }
        let mut shear = vec![false; m.planes.len()];
        shear[m.backdrop] = true;
        for &p in &m.order {
            let plane = &m.planes[p];
            let (Some(parent), Some(e)) = (plane.parent, plane.parent_edge) else { continue };
            if let EdgeKind::Fold(f) = m.graph.edges[e].tag.kind {
                let fold = &m.sketch.folds[f];
                shear[p] =
                    shear[parent] && fold.is_horizontal() && fold.joint == Joint::Parallel && fold.drive.is_empty();
            }
        }
        let mut prepared = Prepared { m, paper, rings, shear, at90: vec![], box90: vec![] };
        let pose = kinematics::pose(m, 90.0);
        let mut at90 = vec![None; m.planes.len()];
        for &p in &prepared.paper {
            at90[p] = Some(prepared.place(&pose, p));
        }
        prepared.box90 = at90.iter().map(|pl| pl.as_ref().map(aabb)).collect();
        prepared.at90 = at90;
        prepared
    }

    /// Whether plane `p` is a shear of its 90° pose (parallel to the base or the backdrop).
    pub fn is_shear(&self, p: usize) -> bool {
        self.shear[p]
    }

    /// Plane `p` placed at `pose`.
    pub fn place(&self, pose: &Pose, p: usize) -> Placed {
        let (normal, origin) = kinematics::plane_frame(pose, p);
        let rings = self.rings[p].iter().map(|r| r.iter().map(|&q| pose.world(p, q)).collect()).collect();
        Placed { normal, origin, rings }
    }

    /// [`Prepared::place`] into `out`, reusing its buffers.
    fn place_into(&self, pose: &Pose, p: usize, out: &mut Placed) {
        let (normal, origin) = kinematics::plane_frame(pose, p);
        out.normal = normal;
        out.origin = origin;
        let rings = &self.rings[p];
        out.rings.truncate(rings.len());
        out.rings.resize_with(rings.len(), Vec::new);
        for (dst, r) in out.rings.iter_mut().zip(rings) {
            dst.clear();
            dst.extend(r.iter().map(|&q| pose.world(p, q)));
        }
    }

    /// Pairs of shear planes that pass through each other at 90° (hence at every open angle).
    fn shear_pairs(&self) -> Vec<(usize, usize, f64)> {
        let boxes = self.paper.iter().filter(|&&p| self.shear[p]).filter_map(|&p| Some((p, self.box90[p]?))).collect();
        overlapping(boxes, |_, _| true)
            .into_iter()
            .filter_map(|(a, b)| Some((a, b, test(self.at90[a].as_ref()?, self.at90[b].as_ref()?)?)))
            .collect()
    }

    /// Pairs with at least one plane that is not a shear, passing through each other at
    /// `theta`. Shear planes are boxed by the shear of their 90° box and placed only when a
    /// pair needs them.
    fn moving_pairs(&self, theta: f64, scratch: &mut Scratch) -> Vec<(usize, usize, f64)> {
        let pose = kinematics::pose(self.m, theta);
        // The planes placed at this angle, in buffers kept from angle to angle.
        let n = self.m.planes.len();
        scratch.placed.resize_with(n, || Placed { normal: DVec3::ZERO, origin: DVec3::ZERO, rings: vec![] });
        scratch.valid.clear();
        scratch.valid.resize(n, false);
        let (placed, valid) = (&mut scratch.placed, &mut scratch.valid);
        let mut boxes = Vec::with_capacity(self.paper.len());
        for &p in &self.paper {
            if self.shear[p] {
                if let Some(b) = self.box90[p] {
                    boxes.push((p, sheared(b, theta)));
                }
            } else {
                self.place_into(&pose, p, &mut placed[p]);
                valid[p] = true;
                boxes.push((p, aabb(&placed[p])));
            }
        }
        let mut out = vec![];
        for (a, b) in overlapping(boxes, |p, q| !(self.shear[p] && self.shear[q])) {
            for p in [a, b] {
                if !valid[p] {
                    self.place_into(&pose, p, &mut placed[p]);
                    valid[p] = true;
                }
            }
            if let Some(len) = test(&placed[a], &placed[b]) {
                out.push((a, b, len));
            }
        }
        out
    }

    /// [`Prepared::moving_pairs`] at each of `angles`, on rayon's threads when there are
    /// enough moving planes to pay for it. With `first`, angles after one with a collision may be
    /// left out (empty): only the first colliding angle is wanted.
    fn moving_pairs_at(&self, angles: &[f64], first: bool, parallel: bool) -> Vec<Vec<(usize, usize, f64)>> {
        if !parallel || angles.len() < 2 {
            let mut scratch = Scratch::default();
            let mut out = Vec::with_capacity(angles.len());
            for &theta in angles {
                let pairs = self.moving_pairs(theta, &mut scratch);
                let hit = !pairs.is_empty();
                out.push(pairs);
                if first && hit {
                    break;
                }
            }
            return out;
        }
        use rayon::prelude::*;
        use std::sync::atomic::{AtomicUsize, Ordering};
        // The first angle found to collide so far: later ones need not be measured.
        let stop = AtomicUsize::new(usize::MAX);
        angles
            .par_iter()
            .enumerate()
            .map_init(Scratch::default, |scratch, (i, &theta)| {
                if first && i > stop.load(Ordering::Relaxed) {
                    return vec![];
                }
                let pairs = self.moving_pairs(theta, scratch);
                if first && !pairs.is_empty() {
                    stop.fetch_min(i, Ordering::Relaxed);
                }
                pairs
            })
            .collect()
    }

    /// Every pair of planes that passes through each other at one of `angles` (each strictly
    /// between 0° and 180°, ascending), with its first and last colliding angle. With `first`,
    /// stop at the first angle with a collision. Sorted by first angle, then by planes.
    pub fn collisions(&self, angles: &[f64], first: bool) -> Vec<Collision> {
        // Placing and testing 30 moving planes at an angle takes some 20 µs, about what handing
        // work to another thread costs.
        let moving = self.paper.iter().filter(|&&p| !self.shear[p]).count();
        self.collisions_in(angles, first, moving >= 30)
    }

    /// [`Prepared::collisions`], the angles measured side by side on rayon's threads or not.
    fn collisions_in(&self, angles: &[f64], first: bool, parallel: bool) -> Vec<Collision> {
        let mut found: Vec<Collision> = vec![];
        let (Some(&lo), Some(&hi)) = (angles.first(), angles.last()) else { return found };
        let feature = |p: usize| self.m.planes[p].feature;
        // Pairs of shear planes: once at 90°, valid at every open angle.
        for (a, b, len) in self.shear_pairs() {
            found.push(Collision {
                planes: (a, b),
                features: (feature(a), feature(b)),
                theta: lo,
                last: hi,
                crossing: len,
                worst: len,
            });
        }
        if (first && !found.is_empty()) || self.paper.iter().all(|&p| self.shear[p]) {
            return found;
        }
        let per_angle = self.moving_pairs_at(angles, first, parallel);
        for (&theta, pairs) in angles.iter().zip(per_angle) {
            for (a, b, len) in pairs {
                match found.iter_mut().find(|c| c.planes == (a, b)) {
                    Some(c) => {
                        c.last = c.last.max(theta);
                        c.worst = c.worst.max(len);
                    }
                    None => found.push(Collision {
                        planes: (a, b),
                        features: (feature(a), feature(b)),
                        theta,
                        last: theta,
                        crossing: len,
                        worst: len,
                    }),
                }
            }
            if first && !found.is_empty() {
                break;
            }
        }
        found.sort_by(|x, y| x.theta.total_cmp(&y.theta).then(x.planes.cmp(&y.planes)));
        found
    }
}

/// Every collision over the full sweep ([`sweep_angles`]).
pub fn sweep(m: &Model) -> Vec<Collision> {
    Prepared::new(m).collisions(&sweep_angles(), false)
}

/// The first collision in the solver's range ([`display_angles`]), the newest feature's when
/// several collide at that angle.
pub fn display_collision(m: &Model) -> Option<Collision> {
    let found = Prepared::new(m).collisions(&display_angles(), true);
    let theta = found.iter().map(|c| c.theta).fold(f64::INFINITY, f64::min);
    found
        .into_iter()
        .filter(|c| c.theta == theta)
        .max_by_key(|c| (c.newest().map_or(-1, |f| f as i64), std::cmp::Reverse(c.planes)))
}

/// A plane's owner as a phrase: "feature 2 (box)", "the backdrop", "the base".
pub fn plane_name(m: &Model, p: usize) -> String {
    match m.planes[p].feature {
        Some(f) => format!("feature {f} ({})", kind_name(&m.features()[f])),
        None if p == m.backdrop => "the backdrop".into(),
        None if p == m.base => "the base".into(),
        None => "the master card".into(),
    }
}

/// A plane as a refusal names it.
fn plane_ref(m: &Model, p: usize) -> crate::refusal::PlaneName {
    use crate::refusal::{FeatureRef, PlaneName};
    match m.planes[p].feature {
        Some(f) => PlaneName::Feature(FeatureRef::new(f), kind_name(&m.features()[f])),
        None if p == m.backdrop => PlaneName::Backdrop,
        None if p == m.base => PlaneName::Base,
        None => PlaneName::MasterCard,
    }
}

/// The refusal's reason for the newest feature of a collision.
pub fn refusal_reason(m: &Model, c: &Collision) -> crate::refusal::Reason {
    let (a, b) = c.planes;
    let mine_first = m.planes[a].feature.map_or(-1, |f| f as i64) >= m.planes[b].feature.map_or(-1, |f| f as i64);
    let other = if mine_first { b } else { a };
    let other = (m.planes[a].feature != m.planes[b].feature).then(|| plane_ref(m, other));
    crate::refusal::Reason::Collision { other, theta: c.theta, crossing: c.crossing }
}

/// One line per pair of features for `foldlings check`, starting `collision:`.
pub fn report(m: &Model, found: &[Collision]) -> Vec<String> {
    let mut pairs: Vec<(String, String, f64, f64, f64)> = vec![];
    for c in found {
        let (a, b) = c.planes;
        let (fa, fb) = (m.planes[a].feature.map_or(-1, |f| f as i64), m.planes[b].feature.map_or(-1, |f| f as i64));
        let (x, y) = if fa <= fb { (a, b) } else { (b, a) };
        let (nx, ny) = (plane_name(m, x), plane_name(m, y));
        match pairs.iter_mut().find(|p| p.0 == nx && p.1 == ny) {
            Some(p) => {
                p.2 = p.2.min(c.theta);
                p.3 = p.3.max(c.last);
                p.4 = p.4.max(c.worst);
            }
            None => pairs.push((nx, ny, c.theta, c.last, c.worst)),
        }
    }
    pairs
        .into_iter()
        .map(|(x, y, from, to, len)| {
            let who = if x == y { format!("{x}: two of its planes") } else { format!("{y} and {x}") };
            let when = if from == to { format!("at {from}°") } else { format!("from {from}° to {to}°") };
            let (lo, hi) = DISPLAY_RANGE;
            let why = if to < lo {
                format!("only while the card is nearly closed (below {lo}°): it stands open, but closing it bends the paper")
            } else if from > hi {
                format!("only while the card is nearly flat (above {hi}°): it stands open, but laying it flat bends the paper")
            } else {
                format!("between the solver's {DISPLAY_STEP}° samples of {lo}°–{hi}°: it may not stand open")
            };
            format!("collision: {who} pass through each other {when} of opening (crossing up to {len:.1} mm), {why}")
        })
        .collect()
}

#[cfg(test)]
#[path = "collision_tests.rs"]
mod tests;
