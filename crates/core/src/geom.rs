//! Small geometric helpers on kurbo segments: intersections, distances, flattening, points
//! inside regions. Tolerances are parameters or named constants, in millimetres.

use kurbo::{BezPath, Line, ParamCurve, ParamCurveDeriv, ParamCurveNearest, PathSeg, Point, Rect, Shape, Vec2};

/// Points closer than this are the same point (mm).
pub const EPS: f64 = 1e-6;
/// The shortest cuttable edge and the closest two unrelated edges may come (mm). A later issue
/// turns this into a per-design fabrication profile.
pub const MIN_EDGE: f64 = 1.0;
/// How closely curves are approximated by lines in exports and distance checks (mm).
pub const FLATTEN_TOL: f64 = 0.05;
/// The narrowest wedge of paper between two edges that meet that the clearance check lets by
/// without the edges' own ends meeting within the clearance (degrees): [`crate::model`]'s wedge
/// test, and the pinches a stroke's outline keeps ([`crate::sketch`]).
pub const WEDGE_ANGLE: f64 = 30.0;

// Numerical tolerances, named once. Each sits far below what a person draws, a cutter cuts or a
// check measures (the finest of those is EPS, 1e-6 mm) and far above f64 rounding at card sizes
// (some 1e-13 mm at 300 mm), so none of them decides whether a design folds.

/// Lengths, gaps, widths and heights at or below this are zero (mm; mm² where an area is
/// compared): what is left of equal values after a few operations.
pub const LEN_ZERO: f64 = 1e-9;
/// Curve parameters (a segment's t, 0–1) closer than this are the same place: a hit or turning
/// point reported twice by kurbo's solvers, which agree to about 1e-12.
pub const T_SAME: f64 = 1e-9;
/// Where a bisection stops and how close parameters must be to meet exactly (t, 0–1; mm for a
/// height): the precision kurbo's own solvers reach.
pub const T_EXACT: f64 = 1e-12;
/// Accuracy asked of kurbo's nearest-point search (mm): well under [`EPS`], which its distance is
/// compared with.
pub const NEAREST_ACC: f64 = 1e-12;
/// Accuracy of edge lengths compared with the fabrication limits and the clearance (mm): those are
/// tenths of a millimetre and up.
pub const ARCLEN_ACC: f64 = 1e-4;
/// Accuracy of the lengths that lay out dashes and shorten folds (mm): far finer than a dash.
pub const ARCLEN_FINE: f64 = 1e-6;
/// Accuracy of the arc-length inversions that put a dash's ends in place (mm).
pub const ARCLEN_EXACT: f64 = 1e-9;
/// Hits closer than this are one crossing (mm): subdivision reports neighbours of one crossing a
/// few 1e-7 mm apart.
pub const HIT_MERGE: f64 = 1e-5;
/// Lengths of cross products and squared sines below this are degenerate (unitless: products of
/// unit vectors, or of directions about 1 mm long).
pub const UNIT_ZERO: f64 = 1e-12;
/// Newton steps on a pair of curves: a determinant below this is singular (mm²) and a step
/// below it has converged (t).
pub const NEWTON_ZERO: f64 = 1e-14;
/// Two lines are parallel when their cross product is under this share of [`EPS`] times the
/// longer one's length (unitless): the shorter one's far end strays from the other's direction
/// by at most 1e-9 mm.
const PARALLEL_SHARE: f64 = 1e-3;
/// How closely a part of a curve is flattened for the first guess of a curve-curve crossing (mm):
/// Newton steps refine the guess to [`NEWTON_ZERO`].
const PART_FLATTEN: f64 = 1e-4;
/// How far along a segment (t) the chord stands in for a derivative that vanishes at its start.
const TANGENT_PROBE: f64 = 1e-3;

pub fn bbox(seg: &PathSeg) -> Rect {
    seg.bounding_box()
}

/// Where two segments meet: pairs of parameters `(t_a, t_b)` in `[0, 1]`. Collinear overlapping
/// lines report the ends of their overlap.
pub fn intersections(a: &PathSeg, b: &PathSeg) -> Vec<(f64, f64)> {
    match (a, b) {
        (PathSeg::Line(la), PathSeg::Line(lb)) => line_line(la, lb),
        (PathSeg::Line(l), other) => other
            .intersect_line(*l)
            .into_iter()
            .map(|i| (i.line_t, i.segment_t))
            .chain(endpoint_touches(a, b))
            .collect::<Vec<_>>()
            .pipe(dedupe_params),
        (other, PathSeg::Line(l)) => other
            .intersect_line(*l)
            .into_iter()
            .map(|i| (i.segment_t, i.line_t))
            .chain(endpoint_touches(a, b))
            .collect::<Vec<_>>()
            .pipe(dedupe_params),
        _ => curve_curve(a, b),
    }
}

trait Pipe: Sized {
    fn pipe<R>(self, f: impl FnOnce(Self) -> R) -> R {
        f(self)
    }
}
impl<T> Pipe for T {}

fn dedupe_params(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|x, y| x.0.total_cmp(&y.0));
    v.dedup_by(|x, y| (x.0 - y.0).abs() < T_SAME && (x.1 - y.1).abs() < T_SAME);
    v
}

/// Endpoints of one segment lying on the other (kurbo's line intersection can miss exact
/// T-junctions at the end of its parameter range).
fn endpoint_touches(a: &PathSeg, b: &PathSeg) -> Vec<(f64, f64)> {
    let mut out = vec![];
    // A segment lies in the box of its control points: a point farther than EPS from that box
    // is farther than EPS from the segment, and its (costly, for a curve) nearest point is not
    // needed.
    let (ha, hb) = (hull_box(a).inflate(EPS, EPS), hull_box(b).inflate(EPS, EPS));
    for (t, p) in [(0.0, a.start()), (1.0, a.end())] {
        if !hb.contains(p) {
            continue;
        }
        let n = b.nearest(p, NEAREST_ACC);
        if n.distance_sq < EPS * EPS {
            out.push((t, n.t));
        }
    }
    for (t, p) in [(0.0, b.start()), (1.0, b.end())] {
        if !ha.contains(p) {
            continue;
        }
        let n = a.nearest(p, NEAREST_ACC);
        if n.distance_sq < EPS * EPS {
            out.push((n.t, t));
        }
    }
    out
}

/// The box of a segment's control points (which holds the segment).
fn hull_box(s: &PathSeg) -> Rect {
    match *s {
        PathSeg::Line(l) => Rect::from_points(l.p0, l.p1),
        PathSeg::Quad(q) => Rect::from_points(q.p0, q.p1).union_pt(q.p2),
        PathSeg::Cubic(c) => Rect::from_points(c.p0, c.p1).union_pt(c.p2).union_pt(c.p3),
    }
}

fn line_line(a: &Line, b: &Line) -> Vec<(f64, f64)> {
    let d1 = a.p1 - a.p0;
    let d2 = b.p1 - b.p0;
    let r = b.p0 - a.p0;
    let den = d1.cross(d2);
    let l1 = d1.hypot();
    let l2 = d2.hypot();
    if l1 < EPS || l2 < EPS {
        return vec![];
    }
    // Parallel (within a tolerance measured as a distance, not an angle).
    if den.abs() <= EPS * l1.max(l2) * PARALLEL_SHARE || (den / (l1 * l2)).abs() < UNIT_ZERO {
        // Collinear? distance of b.p0 from line a.
        if (d1.cross(r) / l1).abs() > EPS {
            return vec![];
        }
        let ta0 = r.dot(d1) / (l1 * l1);
        let ta1 = (b.p1 - a.p0).dot(d1) / (l1 * l1);
        let (lo, hi) = (ta0.min(ta1).max(0.0), ta0.max(ta1).min(1.0));
        if hi < lo - EPS / l1 {
            return vec![];
        }
        let tb = |ta: f64| {
            let p = a.eval(ta);
            ((p - b.p0).dot(d2) / (l2 * l2)).clamp(0.0, 1.0)
        };
        let mut v = vec![(lo, tb(lo))];
        if hi - lo > EPS / l1 {
            v.push((hi, tb(hi)));
        }
        return v;
    }
    let ta = r.cross(d2) / den;
    let tb = r.cross(d1) / den;
    let sa = EPS / l1;
    let sb = EPS / l2;
    if ta < -sa || ta > 1.0 + sa || tb < -sb || tb > 1.0 + sb {
        return vec![];
    }
    vec![(ta.clamp(0.0, 1.0), tb.clamp(0.0, 1.0))]
}

/// Curve–curve intersections by recursive subdivision of both parameter ranges on their
/// bounding boxes, finished by Newton steps on the true curves.
fn curve_curve(a: &PathSeg, b: &PathSeg) -> Vec<(f64, f64)> {
    let mut out = vec![];
    subdivide(a, b, &Part::new(a, (0.0, 1.0)), &Part::new(b, (0.0, 1.0)), 0, &mut out);
    out.extend(endpoint_touches(a, b));
    let mut out = dedupe_params(out);
    // Merge hits that land on the same point (subdivision reports neighbours of one crossing).
    let mut merged: Vec<(f64, f64)> = vec![];
    for h in out.drain(..) {
        if !merged.iter().any(|m| (a.eval(m.0) - a.eval(h.0)).hypot() < HIT_MERGE) {
            merged.push(h);
        }
    }
    merged
}

/// Bounding box of a segment's control points (contains the segment; cheap).
fn hull(seg: &PathSeg) -> Rect {
    match seg {
        PathSeg::Line(l) => Rect::from_points(l.p0, l.p1),
        PathSeg::Quad(q) => Rect::from_points(q.p0, q.p2).union_pt(q.p1),
        PathSeg::Cubic(c) => Rect::from_points(c.p0, c.p3).union_pt(c.p1).union_pt(c.p2),
    }
}

/// The chord of a segment whose control points lie within `tol` of it.
fn flat(seg: &PathSeg, tol: f64) -> Option<Line> {
    let chord = Line::new(seg.start(), seg.end());
    let d = chord.p1 - chord.p0;
    let len = d.hypot();
    let off = |p: Point| if len > 0.0 { (d.cross(p - chord.p0) / len).abs() } else { (p - chord.p0).hypot() };
    let ok = match seg {
        PathSeg::Line(_) => true,
        PathSeg::Quad(q) => off(q.p1) < tol,
        PathSeg::Cubic(c) => off(c.p1) < tol && off(c.p2) < tol,
    };
    ok.then_some(chord)
}

/// A parameter range of a segment being subdivided, with what [`subdivide`] needs of its piece
/// (computed once per range, however many pairs the range takes part in).
struct Part {
    r: (f64, f64),
    hull: Rect,
    flat: Option<Line>,
}

impl Part {
    fn new(seg: &PathSeg, r: (f64, f64)) -> Part {
        let sub = seg.subsegment(r.0..r.1);
        Part { r, hull: hull(&sub).inflate(LEN_ZERO, LEN_ZERO), flat: flat(&sub, PART_FLATTEN) }
    }

    fn halves(&self, seg: &PathSeg) -> [Part; 2] {
        let m = (self.r.0 + self.r.1) / 2.0;
        [Part::new(seg, (self.r.0, m)), Part::new(seg, (m, self.r.1))]
    }
}

fn subdivide(a: &PathSeg, b: &PathSeg, pa: &Part, pb: &Part, depth: u32, out: &mut Vec<(f64, f64)>) {
    let (ra, rb) = (pa.r, pb.r);
    let (ba, bb) = (pa.hull, pb.hull);
    if ba.x1 < bb.x0 || bb.x1 < ba.x0 || ba.y1 < bb.y0 || bb.y1 < ba.y0 {
        return;
    }
    // Once both pieces are flat, their chords stand in for them; Newton steps on the true
    // curves finish the job. Flatness improves fourfold per split, so this ends quickly even
    // for neighbours that meet at a shared end, tangent to each other.
    let chords = (pa.flat, pb.flat);
    if let (Some(la), Some(lb)) = chords {
        for (u, v) in line_line(&la, &lb) {
            let (mut ta, mut tb) = (ra.0 + u * (ra.1 - ra.0), rb.0 + v * (rb.1 - rb.0));
            // Newton on f(ta, tb) = a(ta) - b(tb).
            for _ in 0..20 {
                let f = a.eval(ta) - b.eval(tb);
                let ja = deriv_at(a, ta);
                let jb = -deriv_at(b, tb);
                let det = ja.cross(jb);
                if det.abs() < NEWTON_ZERO {
                    break;
                }
                let dta = f.cross(jb) / det;
                let dtb = ja.cross(f) / det;
                ta = (ta - dta).clamp(0.0, 1.0);
                tb = (tb - dtb).clamp(0.0, 1.0);
                if dta.abs() < NEWTON_ZERO && dtb.abs() < NEWTON_ZERO {
                    break;
                }
            }
            if (a.eval(ta) - b.eval(tb)).hypot() < EPS {
                out.push((ta, tb));
            }
        }
        return;
    }
    if depth > 40 {
        return;
    }
    match chords {
        // Split only what is still curved.
        (Some(_), None) => {
            for y in &pb.halves(b) {
                subdivide(a, b, pa, y, depth + 1, out);
            }
        }
        (None, Some(_)) => {
            for x in &pa.halves(a) {
                subdivide(a, b, x, pb, depth + 1, out);
            }
        }
        _ => {
            let ys = pb.halves(b);
            for x in &pa.halves(a) {
                for y in &ys {
                    subdivide(a, b, x, y, depth + 1, out);
                }
            }
        }
    }
}

/// The points of a segment flattened to lines within `tol` (first point included).
pub fn flatten(seg: &PathSeg, tol: f64) -> Vec<Point> {
    match seg {
        PathSeg::Line(l) => vec![l.p0, l.p1],
        _ => {
            let mut pts = Vec::with_capacity(16);
            let mut path = BezPath::new();
            path.move_to(seg.start());
            match seg {
                PathSeg::Quad(q) => path.quad_to(q.p1, q.p2),
                PathSeg::Cubic(c) => path.curve_to(c.p1, c.p2, c.p3),
                PathSeg::Line(_) => unreachable!(),
            }
            kurbo::flatten(path, tol, |el| match el {
                kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => pts.push(p),
                _ => {}
            });
            // kurbo may put a point within rounding of the previous one or of the end: such a
            // point would become a zero-length edge (FOLD) or a degenerate piece. Ends stay exact.
            let (start, end) = (seg.start(), seg.end());
            let mut out = Vec::with_capacity(pts.len() + 1);
            out.push(start);
            for p in pts.iter().skip(1) {
                if p.distance(*out.last().unwrap_or(&start)) > FLATTEN_MERGE && p.distance(end) > FLATTEN_MERGE {
                    out.push(*p);
                }
            }
            out.push(end);
            out
        }
    }
}

/// Flattened points closer than this (mm) to their neighbour are merged.
pub const FLATTEN_MERGE: f64 = 1e-6;

/// Distance between two points sets of segments given as polylines.
fn polyline_distance(a: &[Point], b: &[Point]) -> f64 {
    let mut best = f64::INFINITY;
    for wa in a.windows(2) {
        for wb in b.windows(2) {
            best = best.min(segment_distance(Line::new(wa[0], wa[1]), Line::new(wb[0], wb[1])));
        }
    }
    best
}

/// Closest distance between two line segments.
pub fn segment_distance(a: Line, b: Line) -> f64 {
    if !line_line(&a, &b).is_empty() {
        return 0.0;
    }
    let pd = |p: Point, l: Line| -> f64 {
        let d = l.p1 - l.p0;
        let len2 = d.hypot2();
        let t = if len2 > 0.0 { ((p - l.p0).dot(d) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (p - (l.p0 + d * t)).hypot()
    };
    pd(a.p0, b).min(pd(a.p1, b)).min(pd(b.p0, a)).min(pd(b.p1, a))
}

/// Closest distance between two segments (curves are flattened within [`FLATTEN_TOL`] / 5).
pub fn distance(a: &PathSeg, b: &PathSeg) -> f64 {
    match (a, b) {
        (PathSeg::Line(la), PathSeg::Line(lb)) => segment_distance(*la, *lb),
        _ => polyline_distance(&flatten(a, FLATTEN_TOL / 5.0), &flatten(b, FLATTEN_TOL / 5.0)),
    }
}

/// The closest points of two line segments (on `a`, on `b`); their distance is
/// [`segment_distance`]. Segments that cross give the crossing twice.
pub fn segment_closest(a: Line, b: Line) -> (Point, Point) {
    if let Some(&(t, _)) = line_line(&a, &b).first() {
        let p = a.eval(t);
        return (p, p);
    }
    let foot = |p: Point, l: Line| -> Point {
        let d = l.p1 - l.p0;
        let len2 = d.hypot2();
        let t = if len2 > 0.0 { ((p - l.p0).dot(d) / len2).clamp(0.0, 1.0) } else { 0.0 };
        l.p0 + d * t
    };
    [(a.p0, foot(a.p0, b)), (a.p1, foot(a.p1, b)), (foot(b.p0, a), b.p0), (foot(b.p1, a), b.p1)]
        .into_iter()
        .min_by(|x, y| (x.0 - x.1).hypot2().total_cmp(&(y.0 - y.1).hypot2()))
        .unwrap_or((a.p0, b.p0))
}

/// The closest points of two segments (on `a`, on `b`), curves flattened as [`distance`]
/// flattens them, so the two points are [`distance`] apart.
pub fn closest_points(a: &PathSeg, b: &PathSeg) -> (Point, Point) {
    let lines = |s: &PathSeg| -> Vec<Line> {
        match s {
            PathSeg::Line(l) => vec![*l],
            _ => flatten(s, FLATTEN_TOL / 5.0).windows(2).map(|w| Line::new(w[0], w[1])).collect(),
        }
    };
    let (la, lb) = (lines(a), lines(b));
    let mut best = (a.start(), b.start());
    let mut best_d = f64::INFINITY;
    for x in &la {
        for y in &lb {
            let d = segment_distance(*x, *y);
            if d < best_d {
                best_d = d;
                best = segment_closest(*x, *y);
            }
        }
    }
    best
}

/// Derivative of a segment with respect to its parameter.
pub fn deriv_at(seg: &PathSeg, t: f64) -> Vec2 {
    match seg {
        PathSeg::Line(l) => l.p1 - l.p0,
        PathSeg::Quad(q) => q.deriv().eval(t).to_vec2(),
        PathSeg::Cubic(c) => c.deriv().eval(t).to_vec2(),
    }
}

/// Unit tangent direction at the start of the segment (falls back to the chord where the
/// derivative vanishes, as for a cubic whose first control point sits on its start).
pub fn start_tangent(seg: &PathSeg) -> Vec2 {
    let d = deriv_at(seg, 0.0);
    if d.hypot() > LEN_ZERO {
        return d.normalize();
    }
    let d = seg.eval(TANGENT_PROBE) - seg.start();
    if d.hypot() > T_EXACT {
        return d.normalize();
    }
    (seg.end() - seg.start()).normalize()
}

/// Replace the end points of a segment, keeping its inner control points.
pub fn with_ends(seg: PathSeg, p0: Point, p1: Point) -> PathSeg {
    match seg {
        PathSeg::Line(_) => PathSeg::Line(Line::new(p0, p1)),
        PathSeg::Quad(mut q) => {
            q.p0 = p0;
            q.p2 = p1;
            PathSeg::Quad(q)
        }
        PathSeg::Cubic(mut c) => {
            c.p0 = p0;
            c.p3 = p1;
            PathSeg::Cubic(c)
        }
    }
}

/// A closed ring of points: signed area (positive for the orientation used by faces here).
pub fn ring_area(ring: &[Point]) -> f64 {
    let n = ring.len();
    (0..n).map(|i| ring[i].to_vec2().cross(ring[(i + 1) % n].to_vec2())).sum::<f64>() / 2.0
}

/// Even-odd point-in-polygon for a set of rings.
pub fn inside_rings(p: Point, rings: &[Vec<Point>]) -> bool {
    let mut inside = false;
    for ring in rings {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if x > p.x {
                    inside = !inside;
                }
            }
        }
    }
    inside
}

/// A point well inside the region bounded by `rings` (outer ring and hole rings): on the
/// horizontal line through the widest gap between vertex heights, the middle of the widest span.
pub fn interior_point(rings: &[Vec<Point>]) -> Option<Point> {
    let mut ys: Vec<f64> = rings.iter().flatten().map(|p| p.y).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup_by(|a, b| (*a - *b).abs() < LEN_ZERO);
    if ys.len() < 2 {
        return None;
    }
    // Try gaps from the widest down, so a sliver never hides a good line.
    let mut gaps: Vec<(f64, f64)> = ys.windows(2).map(|w| (w[1] - w[0], (w[0] + w[1]) / 2.0)).collect();
    gaps.sort_by(|a, b| b.0.total_cmp(&a.0));
    for &(_, y) in gaps.iter().take(8) {
        let mut xs = vec![];
        for ring in rings {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                if (a.y > y) != (b.y > y) {
                    xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
                }
            }
        }
        xs.sort_by(f64::total_cmp);
        let best = xs.chunks_exact(2).map(|c| (c[1] - c[0], (c[0] + c[1]) / 2.0)).max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((w, x)) = best
            && w > LEN_ZERO
        {
            return Some(Point::new(x, y));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::CubicBez;

    fn line(a: (f64, f64), b: (f64, f64)) -> PathSeg {
        PathSeg::Line(Line::new(a, b))
    }

    #[test]
    fn crossing_lines_meet_once_at_the_right_place() {
        let h = intersections(&line((0., 0.), (10., 0.)), &line((4., -5.), (4., 5.)));
        assert_eq!(h.len(), 1, "one crossing: {h:?}");
        assert!((h[0].0 - 0.4).abs() < 1e-12 && (h[0].1 - 0.5).abs() < 1e-12, "{h:?}");
    }

    #[test]
    fn t_junction_and_touching_ends_are_found() {
        let h = intersections(&line((0., 0.), (10., 0.)), &line((3., 0.), (3., 7.)));
        assert_eq!(h, vec![(0.3, 0.0)], "T-junction");
        let h = intersections(&line((0., 0.), (10., 0.)), &line((10., 0.), (10., 7.)));
        assert_eq!(h, vec![(1.0, 0.0)], "shared end");
        assert!(intersections(&line((0., 0.), (10., 0.)), &line((0., 1.), (10., 1.))).is_empty(), "parallel");
    }

    #[test]
    fn collinear_overlap_reports_its_ends() {
        let h = intersections(&line((0., 0.), (10., 0.)), &line((5., 0.), (15., 0.)));
        assert_eq!(h.len(), 2, "{h:?}");
        assert!((h[0].0 - 0.5).abs() < 1e-12 && (h[1].0 - 1.0).abs() < 1e-12, "{h:?}");
    }

    #[test]
    fn curve_meets_line_and_curve() {
        let c = PathSeg::Cubic(CubicBez::new((0., 0.), (0., 10.), (10., 10.), (10., 0.)));
        let h = intersections(&c, &line((-1., 5.), (11., 5.)));
        assert_eq!(h.len(), 2, "an arch crosses a line twice: {h:?}");
        for (tc, _) in &h {
            assert!((c.eval(*tc).y - 5.0).abs() < 1e-9, "on the line");
        }
        let d = PathSeg::Cubic(CubicBez::new((0., 8.), (0., -2.), (10., -2.), (10., 8.)));
        let h = intersections(&c, &d);
        assert_eq!(h.len(), 2, "two arches cross twice: {h:?}");
        for (ta, tb) in &h {
            assert!((c.eval(*ta) - d.eval(*tb)).hypot() < 1e-6, "same point");
        }
    }

    #[test]
    fn distances() {
        let d = distance(&line((0., 0.), (10., 0.)), &line((0., 3.), (10., 3.)));
        assert!((d - 3.0).abs() < 1e-12, "{d}");
        let d = distance(&line((0., 0.), (10., 0.)), &line((12., 0.), (12., 5.)));
        assert!((d - 2.0).abs() < 1e-12, "{d}");
        let c = PathSeg::Cubic(CubicBez::new((0., 0.), (0., 10.), (10., 10.), (10., 0.)));
        let d = distance(&c, &line((0., 9.5), (10., 9.5)));
        assert!((d - 2.0).abs() < 0.02, "the arch tops out at 7.5: {d}");
    }

    #[test]
    fn interior_point_of_a_ring_with_a_hole() {
        let outer = vec![Point::new(0., 0.), Point::new(10., 0.), Point::new(10., 10.), Point::new(0., 10.)];
        let hole = vec![Point::new(2., 2.), Point::new(8., 2.), Point::new(8., 8.), Point::new(2., 8.)];
        let rings = vec![outer, hole];
        let p = interior_point(&rings).expect("has an interior");
        assert!(inside_rings(p, &rings), "{p:?} inside the frame");
        assert!(!(p.x > 2. && p.x < 8. && p.y > 2. && p.y < 8.), "{p:?} not in the hole");
    }

    #[test]
    fn flattening_never_leaves_points_closer_than_the_merge_distance() {
        use kurbo::CubicBez;
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 100.0
        };
        let mut checked = 0;
        for k in 0..400 {
            let p0 = Point::new(rnd(), rnd());
            let p3 = Point::new(rnd(), rnd());
            // Every fourth curve has a control point on an end (zero end tangent), where points bunch up.
            let p1 = if k % 4 == 1 { p0 } else { Point::new(rnd(), rnd()) };
            let p2 = if k % 4 == 2 { p3 } else { Point::new(rnd(), rnd()) };
            let seg = PathSeg::Cubic(CubicBez::new(p0, p1, p2, p3));
            let pts = flatten(&seg, FLATTEN_TOL);
            assert_eq!((pts[0], *pts.last().unwrap()), (p0, p3), "the ends stay exact (curve {k})");
            for w in pts.windows(2) {
                assert!(
                    w[0].distance(w[1]) > FLATTEN_MERGE,
                    "curve {k}: points {:?} and {:?} closer than {FLATTEN_MERGE}",
                    w[0],
                    w[1]
                );
            }
            checked += pts.len();
        }
        assert!(checked > 2000, "the curves were flattened into many points: {checked}");
    }
}
