//! The solved card: the planar graph of all cuts and folds, its faces as planes, the plane tree,
//! and the checks of the flat sheet that refuse a design that cannot fold (clearance, planes,
//! tree). The checks that need the card posed in 3D (folds closing up, collisions) and
//! [`Model::solve`] itself are in [`crate::solve`], the layer above the kinematics and the
//! collisions, so that this module reads neither. Lengths in mm, angles in degrees.
//!
//! Length: about 578 lines of code and 325 of tests beside them (over the ~800-line
//! guide only with its tests, which exercise this module's rules on whole designs).

use crate::design::{Design, FeatureSpec};
use crate::geom::{self, EPS, MIN_EDGE};
use crate::graph::{self, Graph, Input};
use crate::refusal::{EdgeName, FeatureRef, Reason};
use crate::sketch::{Feature, Refusal, Sketch};
use kurbo::{Line, ParamCurveArclen, PathSeg, Point, Rect, Shape};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// The edge of the sheet.
    Border,
    Cut,
    /// A piece of fold line `n` of [`Sketch::folds`].
    Fold(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeTag {
    pub kind: EdgeKind,
    /// The feature the edge belongs to (`None`: the master card).
    pub owner: Option<usize>,
}

/// Vertical or horizontal when the card stands open at 90°.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    Vertical,
    Horizontal,
}

impl Orientation {
    pub fn flip(self) -> Orientation {
        match self {
            Orientation::Vertical => Orientation::Horizontal,
            Orientation::Horizontal => Orientation::Vertical,
        }
    }
}

/// A face of the planar graph: a rigid piece of paper, or a hole.
#[derive(Clone, Debug)]
pub struct Plane {
    /// Cut away (no paper).
    pub hole: bool,
    /// The feature whose region this is (`None`: the master card's backdrop or base).
    pub feature: Option<usize>,
    /// Across its top fold (paper), or the plane holding it (holes). `None` for the backdrop.
    pub parent: Option<usize>,
    /// The graph edge joining it to its parent (paper planes).
    pub parent_edge: Option<usize>,
    pub orientation: Orientation,
    /// A point well inside the plane.
    pub interior: Point,
    pub area: f64,
    /// Highest point (smallest y) of its outline.
    pub top: f64,
}

#[derive(Clone, Debug)]
pub struct Model {
    pub sketch: Sketch,
    pub graph: Graph<EdgeTag>,
    /// One plane per graph face, same index.
    pub planes: Vec<Plane>,
    /// The backdrop (root of the plane tree) and the base.
    pub backdrop: usize,
    pub base: usize,
    /// Paper planes in tree order (every plane after its parent).
    pub order: Vec<usize>,
    /// For each solved feature (index into `sketch.features`): the design's feature it comes
    /// from, and whether it is that feature's mirror twin.
    pub origin: Vec<(usize, bool)>,
}

/// Make the calling thread one of the threads that solve designs (rayon's global pool), for a
/// program that solves on one thread of its own, like the command line. Solving hands some of
/// its work (fitting strokes, intersections, checks) to another thread; from a thread outside
/// the pool, each hand-over wakes pool threads while the caller waits, and on a busy machine a
/// wake-up can take milliseconds. From a thread in the pool, the work is shared with the other
/// thread when it is free and done here when it is not. Call it once, before anything else uses
/// rayon; when the pool is already running it does nothing, and solving works either way.
#[cfg(not(target_arch = "wasm32"))]
pub fn solve_on_this_thread() {
    let _ = rayon::ThreadPoolBuilder::new().use_current_thread().build_global();
}

/// Angles at which a design is checked for folding before it is accepted (degrees).
pub const CHECK_ANGLES: [f64; 5] = [0.0, 45.0, 90.0, 135.0, 180.0];

impl Model {
    pub fn features(&self) -> &[Feature] {
        &self.sketch.features
    }

    pub fn paper(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.planes.len()).filter(|&p| !self.planes[p].hole)
    }

    /// The latest feature that touches a plane's area: a later feature drawn over or beside an
    /// earlier one is what changed it (only used to word a refusal).
    pub(crate) fn blame_plane(&self, p: usize) -> Option<usize> {
        let r = plane_bbox(self, p).inflate(EPS, EPS);
        self.sketch.features.iter().rev().find(|f| f.bbox.overlaps(r)).map(|f| f.index)
    }

    /// The latest feature involved with an edge: one touching a plane beside it, or its owner.
    pub(crate) fn blame_edge(&self, e: usize) -> Option<usize> {
        let (a, b) = (self.graph.halves[2 * e].face, self.graph.halves[2 * e + 1].face);
        [a, b].into_iter().flatten().filter_map(|p| self.blame_plane(p)).chain(self.graph.edges[e].tag.owner).max()
    }

    pub(crate) fn refuse(&self, feature: Option<usize>, reason: Reason) -> Refusal {
        let feature = feature.unwrap_or(0);
        let kind = self.sketch.features.get(feature).map_or("card", |f| kind_name(f));
        let mut r = Refusal::new(feature, kind, reason);
        if let Some(f) = self.sketch.features.get(feature) {
            r.drawn_over = f.over.iter().map(|&i| FeatureRef::new(i)).collect();
        }
        r
    }

    pub(crate) fn classify_planes(&mut self) -> Result<(), Refusal> {
        let feats = &self.sketch.features;
        for (fi, face) in self.graph.faces.iter().enumerate() {
            let rings = self.graph.face_rings(fi, geom::FLATTEN_TOL);
            let interior = geom::interior_point(&rings)
                .unwrap_or_else(|| self.graph.vertices[self.graph.halves[face.outer].origin]);
            // The topmost (latest) feature holding the point decides what the region is. It is
            // the owner of one of the face's edges, or the parent of one: a region of feature f
            // is bounded by f's own edges and by the outlines of features drawn inside f.
            let mut candidates: Vec<usize> = vec![];
            for start in std::iter::once(face.outer).chain(face.holes.iter().copied()) {
                for h in self.graph.ring(start) {
                    if let Some(o) = self.graph.edges[h / 2].tag.owner {
                        candidates.push(o);
                        candidates.extend(feats[o].parent);
                    }
                }
            }
            candidates.sort_unstable_by(|a, b| b.cmp(a));
            candidates.dedup();
            let top_feature = candidates.into_iter().find(|&i| feats[i].outline.winding(interior) != 0);
            let hole = top_feature.is_some_and(|i| feats[i].hole);
            let top = rings[0].iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
            self.planes.push(Plane {
                hole,
                feature: top_feature,
                parent: None,
                parent_edge: None,
                orientation: Orientation::Vertical,
                interior,
                area: face.area,
                top,
            });
        }
        let sheet = self.sketch.sheet();
        let find = |p: Point| {
            self.paper().find(|&i| {
                let rings = self.graph.face_rings(i, geom::FLATTEN_TOL);
                geom::inside_rings(p, &rings)
            })
        };
        let m = MIN_EDGE / 2.0;
        let backdrop = find(Point::new(m, m));
        let base = find(Point::new(m, sheet.y1 - m));
        match (backdrop, base) {
            (Some(a), Some(b)) if a != b => {
                self.backdrop = a;
                self.base = b;
                Ok(())
            }
            _ => Err(self.refuse(None, Reason::NoBackdrop)),
        }
    }

    /// Plane tree: visiting paper planes from the top of the sheet down, each plane's parent is
    /// the plane across the fold through which it is first reached — its top fold.
    pub(crate) fn build_tree(&mut self) -> Result<(), Refusal> {
        let n = self.planes.len();
        let mut seen = vec![false; n];
        let mut heap = BinaryHeap::new();
        let key = |p: &Plane| Reverse(((p.top * 1e6).round() as i64, 0usize));
        heap.push((key(&self.planes[self.backdrop]), self.backdrop));
        seen[self.backdrop] = true;
        self.planes[self.backdrop].orientation = Orientation::Vertical;
        while let Some((_, f)) = heap.pop() {
            self.order.push(f);
            let face = &self.graph.faces[f];
            let rings: Vec<usize> = std::iter::once(face.outer).chain(face.holes.iter().copied()).collect();
            for start in rings {
                for h in self.graph.ring(start) {
                    let e = h / 2;
                    if !matches!(self.graph.edges[e].tag.kind, EdgeKind::Fold(_)) {
                        continue;
                    }
                    let Some(g) = self.graph.halves[h ^ 1].face else { continue };
                    if seen[g] || self.planes[g].hole {
                        continue;
                    }
                    seen[g] = true;
                    let o = self.planes[f].orientation.flip();
                    let p = &mut self.planes[g];
                    p.parent = Some(f);
                    p.parent_edge = Some(e);
                    p.orientation = o;
                    heap.push((Reverse(((p.top * 1e6).round() as i64, g)), g));
                }
            }
        }
        for (g, &reached) in seen.iter().enumerate() {
            if self.planes[g].hole {
                // Held by the paper plane across its outline.
                let face = &self.graph.faces[g];
                let holder = self
                    .graph
                    .ring(face.outer)
                    .into_iter()
                    .find_map(|h| self.graph.halves[h ^ 1].face.filter(|&o| !self.planes[o].hole));
                self.planes[g].parent = holder;
                if let Some(hp) = holder {
                    self.planes[g].orientation = self.planes[hp].orientation;
                }
            } else if !reached {
                let inside = self.planes[g].interior;
                return Err(self.refuse(self.blame_plane(g), Reason::FallsOut { inside }).at(vec![inside]));
            }
        }
        // Orientation alternates across every fold, not only tree folds.
        for (e, edge) in self.graph.edges.iter().enumerate() {
            if let EdgeKind::Fold(_) = edge.tag.kind
                && let (Some(a), Some(b)) = (self.graph.halves[2 * e].face, self.graph.halves[2 * e + 1].face)
                && !self.planes[a].hole
                && !self.planes[b].hole
                && self.planes[a].orientation == self.planes[b].orientation
            {
                let seg = self.graph.edges[e].seg;
                return Err(self
                    .refuse(self.blame_edge(e), Reason::NoAlternation)
                    .at(vec![kurbo::ParamCurve::eval(&seg, 0.5)]));
            }
        }
        Ok(())
    }

    /// The graph edge's segment.
    pub fn edge_seg(&self, e: usize) -> PathSeg {
        self.graph.edges[e].seg
    }

    /// Paper planes on either side of graph edge `e`.
    pub fn sides(&self, e: usize) -> (Option<usize>, Option<usize>) {
        let paper = |f: Option<usize>| f.filter(|&f| !self.planes[f].hole);
        (paper(self.graph.halves[2 * e].face), paper(self.graph.halves[2 * e + 1].face))
    }

    pub fn count_holes(&self) -> usize {
        self.planes.iter().filter(|p| p.hole).count()
    }
}

/// The design with each mirrored feature followed by its twin across the card's vertical centre
/// line, and where each feature came from. A feature symmetric about the centre line is its own
/// twin and is not doubled.
pub fn expand_mirrors(design: &Design) -> (Design, Vec<(usize, bool)>) {
    let w = design.card.width;
    let mut out = Design { features: vec![], options: vec![], ..design.clone() };
    let mut origin = vec![];
    for (i, f) in design.features.iter().enumerate() {
        let mut o = design.options(i);
        let mirror = std::mem::take(&mut o.mirror);
        out.features.push(f.clone());
        out.set_options(out.features.len() - 1, o);
        origin.push((i, false));
        if mirror {
            let twin = mirrored(f, w);
            if !same_points(f, &twin) {
                out.features.push(twin);
                out.set_options(out.features.len() - 1, o);
                origin.push((i, true));
            }
        }
    }
    (out, origin)
}

fn mirrored(f: &FeatureSpec, w: f64) -> FeatureSpec {
    let m = |p: &[f64; 2]| [w - p[0], p[1]];
    match f {
        FeatureSpec::Box { from, to } => FeatureSpec::Box { from: m(from), to: m(to) },
        FeatureSpec::Polygon { points } => FeatureSpec::Polygon { points: points.iter().rev().map(m).collect() },
        FeatureSpec::Freeform { points } => FeatureSpec::Freeform { points: points.iter().rev().map(m).collect() },
        FeatureSpec::Vfold { cut, point } => FeatureSpec::Vfold { cut: cut.iter().map(m).collect(), point: m(point) },
    }
}

/// Whether two features describe the same outline (as point sets).
fn same_points(a: &FeatureSpec, b: &FeatureSpec) -> bool {
    let pts = |f: &FeatureSpec| -> Vec<[f64; 2]> {
        let mut v = match f {
            FeatureSpec::Box { from, to } => {
                let (x0, x1) = (from[0].min(to[0]), from[0].max(to[0]));
                let (y0, y1) = (from[1].min(to[1]), from[1].max(to[1]));
                vec![[x0, y0], [x1, y1]]
            }
            FeatureSpec::Polygon { points } | FeatureSpec::Freeform { points } => points.clone(),
            FeatureSpec::Vfold { cut, point } => cut.iter().chain(std::iter::once(point)).copied().collect(),
        };
        v.sort_by(|p, q| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])));
        v
    };
    let (pa, pb) = (pts(a), pts(b));
    pa.len() == pb.len() && pa.iter().zip(&pb).all(|(p, q)| (p[0] - q[0]).abs() < EPS && (p[1] - q[1]).abs() < EPS)
}

pub fn kind_name(f: &Feature) -> &'static str {
    match f.kind {
        crate::sketch::Kind::Box => "box",
        crate::sketch::Kind::Polygon => "polygon",
        crate::sketch::Kind::Freeform => "freeform",
        crate::sketch::Kind::VFold => "vfold",
    }
}

pub(crate) fn build_graph(s: &Sketch) -> Graph<EdgeTag> {
    let sheet = s.sheet();
    let mut inputs = vec![];
    let corners = [
        Point::new(sheet.x0, sheet.y0),
        Point::new(sheet.x1, sheet.y0),
        Point::new(sheet.x1, sheet.y1),
        Point::new(sheet.x0, sheet.y1),
    ];
    for k in 0..4 {
        inputs.push(Input {
            seg: PathSeg::Line(Line::new(corners[k], corners[(k + 1) % 4])),
            tag: EdgeTag { kind: EdgeKind::Border, owner: None },
        });
    }
    for (i, f) in s.folds.iter().enumerate() {
        for p in f.pieces() {
            if (p.p1 - p.p0).hypot() > EPS {
                inputs.push(Input { seg: PathSeg::Line(p), tag: EdgeTag { kind: EdgeKind::Fold(i), owner: f.owner } });
            }
        }
    }
    for f in &s.features {
        for c in &f.cuts {
            inputs.push(Input { seg: *c, tag: EdgeTag { kind: EdgeKind::Cut, owner: Some(f.index) } });
        }
    }
    Graph::build(&inputs)
}

/// A graph edge as a refusal names it.
fn edge_name(tag: &EdgeTag) -> EdgeName {
    let owner = tag.owner.map(FeatureRef::new);
    match tag.kind {
        EdgeKind::Border => EdgeName::Border,
        EdgeKind::Cut => EdgeName::Cut { owner },
        EdgeKind::Fold(_) => EdgeName::Fold { owner },
    }
}

/// Two edges that do not meet must stay at least [`MIN_EDGE`] apart, or the paper between them
/// tears or burns away.
pub(crate) fn check_clearance(s: &Sketch, g: &Graph<EdgeTag>) -> Result<(), Refusal> {
    let segs: Vec<PathSeg> = g.edges.iter().map(|e| e.seg).collect();
    let lengths: Vec<f64> = segs.iter().map(|seg| seg.arclen(geom::ARCLEN_ACC)).collect();
    // A piece between two junctions (vertices where three or more edges meet) must be long
    // enough to cut or fold: a sliver of a cut or fold between two others tears or burns away.
    for (e, edge) in g.edges.iter().enumerate() {
        if !short_between_junctions(g, e, &lengths, MIN_EDGE) {
            continue;
        }
        let f = latest_owner_at_ends(g, e).unwrap_or(0);
        return Err(Refusal::new(
            f,
            s.features.get(f).map_or("card", kind_name),
            Reason::ShortPiece { edge: edge_name(&edge.tag), length: lengths[e] },
        )
        .at(vec![kurbo::ParamCurve::start(&edge.seg), kurbo::ParamCurve::end(&edge.seg)]));
    }
    let mut worst: Option<(f64, usize, usize)> = None;
    for (a, b) in graph::candidate_pairs(&segs, MIN_EDGE) {
        let (ea, eb) = (&g.edges[a], &g.edges[b]);
        if ea.u == eb.u || ea.u == eb.v || ea.v == eb.u || ea.v == eb.v {
            continue;
        }
        if ea.tag.owner.is_none() && eb.tag.owner.is_none() {
            continue;
        }
        let d = geom::distance(&segs[a], &segs[b]);
        if d < MIN_EDGE - EPS
            && !linked(g, a, b, MIN_EDGE, &lengths)
            && !wedge(g, a, b, MIN_EDGE, &lengths)
            && worst.is_none_or(|w| later(ea, eb) > later(&g.edges[w.1], &g.edges[w.2]) || d < w.0)
        {
            worst = Some((d, a, b));
        }
    }
    if let Some((d, a, b)) = worst {
        let (ea, eb) = (&g.edges[a], &g.edges[b]);
        let (mine, other) = if ea.tag.owner.map_or(-1, |o| o as i64) >= eb.tag.owner.map_or(-1, |o| o as i64) {
            (ea, eb)
        } else {
            (eb, ea)
        };
        let f = mine.tag.owner.unwrap_or(0);
        let kind = s.features.get(f).map_or("card", kind_name);
        let (p, q) = geom::closest_points(&mine.seg, &other.seg);
        return Err(Refusal::new(
            f,
            kind,
            Reason::Clearance { mine: edge_name(&mine.tag), other: edge_name(&other.tag), gap: d },
        )
        .at(vec![p, q]));
    }
    Ok(())
}

/// Whether edge `e` is shorter than `limit` (less [`EPS`]) with three or more edges meeting at
/// each of its ends: a sliver between junctions.
pub(crate) fn short_between_junctions(g: &Graph<EdgeTag>, e: usize, lengths: &[f64], limit: f64) -> bool {
    let edge = &g.edges[e];
    lengths[e] < limit - EPS && g.around[edge.u].len() >= 3 && g.around[edge.v].len() >= 3
}

/// The latest feature owning an edge that meets edge `e` at either end (`None`: only the
/// master card's edges meet there).
pub(crate) fn latest_owner_at_ends(g: &Graph<EdgeTag>, e: usize) -> Option<usize> {
    let edge = &g.edges[e];
    [edge.u, edge.v].iter().flat_map(|&v| g.around[v].iter().filter_map(|&h| g.edges[h / 2].tag.owner)).max()
}

/// One step of a shortest-way search through the graph from vertex `v`, reached `d` mm along
/// (what [`linked`] and [`wedge`] share): each edge at `v` but those in `skip` leads to its far
/// vertex `d + length` along; where `within` takes that distance and it is shorter than the
/// vertex's best so far in `dist`, it is recorded there and pushed on `frontier`.
fn relax(
    g: &Graph<EdgeTag>,
    v: usize,
    d: f64,
    skip: &[usize],
    lengths: &[f64],
    within: impl Fn(f64) -> bool,
    dist: &mut Vec<(usize, f64)>,
    frontier: &mut Vec<(usize, f64)>,
) {
    for &h in &g.around[v] {
        let e = h / 2;
        if skip.contains(&e) {
            continue;
        }
        let nd = d + lengths[e];
        if !within(nd) {
            continue;
        }
        let w = if g.edges[e].u == v { g.edges[e].v } else { g.edges[e].u };
        match dist.iter_mut().find(|(x, _)| *x == w) {
            Some(entry) if entry.1 <= nd => {}
            Some(entry) => {
                entry.1 = nd;
                frontier.push((w, nd));
            }
            None => {
                dist.push((w, nd));
                frontier.push((w, nd));
            }
        }
    }
}

/// Whether edges `a` and `b` are joined within `reach` of paper edges (graph distance between
/// their ends): then they meet, they are not two edges too close together. Short pieces between
/// junctions, which such a path might pass through, are refused on their own.
pub(crate) fn linked(g: &Graph<EdgeTag>, a: usize, b: usize, reach: f64, lengths: &[f64]) -> bool {
    let targets = [g.edges[b].u, g.edges[b].v];
    let mut dist: Vec<(usize, f64)> = vec![(g.edges[a].u, 0.0), (g.edges[a].v, 0.0)];
    let mut frontier = dist.clone();
    while let Some((v, d)) = frontier.pop() {
        if targets.contains(&v) {
            return true;
        }
        relax(g, v, d, &[a], lengths, |nd| nd < reach, &mut dist, &mut frontier);
    }
    false
}

/// The narrowest wedge of paper the clearance check lets by (degrees): `wedge`. It lives in
/// [`geom`] because the outlines below the model keep it too ([`crate::sketch`]'s pinch widening).
pub use crate::geom::WEDGE_ANGLE;

/// Whether edges `a` and `b` come closer than `reach` only where they close in on a junction
/// they both lead to, as the two sides of a wedge of paper at least [`WEDGE_ANGLE`] wide do: for
/// every point of `a` closer than `reach` to `b` (flattened within 0.01 mm), the way from it
/// along `a` to a junction and on through the graph and along `b` to the nearest point of `b`
/// is at most `cot(WEDGE_ANGLE / 2)` times their distance (what it is for straight sides meeting
/// at that angle). Two sides that meet at a shallow angle come within the clearance of each other
/// some way from the junction whichever way the outline happens to be split into edges;
/// [`linked`] alone, which measures from the edges' ends, let such a pair by or refused it by
/// where an edge happened to end. A neck, a hairpin or a fold passing a cut's bulge is no wedge:
/// the way round is long for how close they come.
pub(crate) fn wedge(g: &Graph<EdgeTag>, a: usize, b: usize, reach: f64, lengths: &[f64]) -> bool {
    let ratio = 1.0 / (0.5 * WEDGE_ANGLE.to_radians()).tan();
    let (ea, eb) = (&g.edges[a], &g.edges[b]);
    // Points with their distance along the edge from its start (u) end.
    let walk = |seg: &PathSeg| -> Vec<(Point, f64)> {
        let pts = geom::flatten(seg, 0.01);
        let mut out = Vec::with_capacity(pts.len());
        let mut s = 0.0;
        for (i, p) in pts.iter().enumerate() {
            if i > 0 {
                s += (*p - pts[i - 1]).hypot();
            }
            out.push((*p, s));
        }
        out
    };
    let (pa, pb) = (walk(&ea.seg), walk(&eb.seg));
    let (la, lb) = (pa.last().map_or(0.0, |p| p.1), pb.last().map_or(0.0, |p| p.1));
    // Shortest ways through the graph (not along a or b) from a's ends to b's ends, up to the
    // longest way that could count.
    let limit = ratio * reach + la + lb;
    let through = |from: usize| -> [f64; 2] {
        let mut dist: Vec<(usize, f64)> = vec![(from, 0.0)];
        let mut frontier = vec![(from, 0.0)];
        while let Some((v, d)) = frontier.pop() {
            if dist.iter().any(|(x, e)| *x == v && *e < d) {
                continue;
            }
            relax(g, v, d, &[a, b], lengths, |nd| nd <= limit, &mut dist, &mut frontier);
        }
        let at = |v: usize| dist.iter().find(|(x, _)| *x == v).map_or(f64::INFINITY, |e| e.1);
        [at(eb.u), at(eb.v)]
    };
    let (from_u, from_v) = (through(ea.u), through(ea.v));
    if from_u.iter().chain(from_v.iter()).all(|d| d.is_infinite()) {
        return false;
    }
    for &(p, s) in &pa {
        // The nearest point of b, with its distance along b.
        let mut best = (f64::INFINITY, 0.0);
        for w in pb.windows(2) {
            let (q0, q1) = (w[0].0, w[1].0);
            let dq = q1 - q0;
            let t = if dq.hypot2() > 0.0 { ((p - q0).dot(dq) / dq.hypot2()).clamp(0.0, 1.0) } else { 0.0 };
            let d = (p - (q0 + dq * t)).hypot();
            if d < best.0 {
                best = (d, w[0].1 + t * (w[1].1 - w[0].1));
            }
        }
        let (d, sb) = best;
        if d >= reach - EPS {
            continue;
        }
        let way = [
            s + from_u[0] + sb,
            s + from_u[1] + (lb - sb),
            (la - s) + from_v[0] + sb,
            (la - s) + from_v[1] + (lb - sb),
        ]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
        if way > ratio * d {
            return false;
        }
    }
    true
}

fn later(a: &graph::Edge<EdgeTag>, b: &graph::Edge<EdgeTag>) -> i64 {
    a.tag.owner.map_or(-1, |o| o as i64).max(b.tag.owner.map_or(-1, |o| o as i64))
}

/// The bounding box of a plane's outline.
pub fn plane_bbox(m: &Model, p: usize) -> Rect {
    let ring = m.graph.ring_points(m.graph.faces[p].outer, geom::FLATTEN_TOL);
    let mut r = Rect::from_points(ring[0], ring[0]);
    for q in &ring {
        r = r.union_pt(*q);
    }
    r
}

#[cfg(test)]
#[path = "model_tests.rs"]
mod tests;
