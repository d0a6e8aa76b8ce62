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
mod tests {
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
        let (x0, x1) =
            rp.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |b, pt| (b.0.min(pt.x), b.1.max(pt.x)));
        let (y0, y1) =
            rp.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |b, pt| (b.0.min(pt.y), b.1.max(pt.y)));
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
        let b =
            rp.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |b, pt| {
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
        let corner =
            placed(vec![vec![DVec3::new(5.0, 5.0, 0.0), DVec3::new(9.0, 9.0, 3.0), DVec3::new(9.0, 9.0, -3.0)]]);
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
        let poke =
            placed(vec![vec![DVec3::new(0.0, 0.0, -0.2), DVec3::new(3.0, 0.0, 4.0), DVec3::new(-3.0, 0.0, 4.0)]]);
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
        assert!(
            matches!(refused.reason, crate::refusal::Reason::Collision { theta, .. } if theta == 45.0),
            "{refused}"
        );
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
}
