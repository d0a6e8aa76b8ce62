//! Self-intersections: the largest simple loop of a path that crosses itself
//! ([`largest_simple_loop`]), from monotone pieces of its segments. Sheet coordinates in mm,
//! y down (see [`super`]).

use super::*;

/// Turning points this close to a segment's end (t) are its end.
const EXTREMA_END: f64 = 1e-6;
/// Accuracy of the lengths that size the radius around shared ends, a quarter of the shorter
/// piece (mm).
const SHORT_ARCLEN: f64 = 1e-3;
/// Cuts of one node this close along the path (its parameter: piece index + t) are one cut.
const CUT_SAME: f64 = 1e-6;

/// A piece of an original segment, monotone in x and in y (so it cannot cross itself).
#[derive(Clone, Copy, Debug)]
struct Atom {
    seg: usize,
    t0: f64,
    t1: f64,
    sub: PathSeg,
}

/// Repairs a self-intersecting closed outline: cuts it at its self-intersections and keeps the
/// simple loop of largest |area| (the loop the user meant; a small overshoot curl or the small lobe
/// of a figure-eight goes). The result is closed and made of the original segments and
/// sub-segments (curves stay curves, in the original direction). A simple outline comes back
/// unchanged. `None` when the outline is not a single closed path or encloses no area.
///
/// Method: the segments are split into x- and y-monotone pieces, every pair of pieces is
/// intersected ([`geom::intersections`]; neighbours ignore hits within 0.05 mm of their shared
/// end), the loop is cut at every crossing, and for every crossing as a starting point the walk
/// along the outline is loop-erased (a loop is closed off as soon as the walk returns to a
/// crossing it has already passed). Every loop found that way passes each crossing at most once,
/// so it is simple; the largest one wins.
pub fn largest_simple_loop(path: &BezPath) -> Option<BezPath> {
    let segs = closed_segments(path).ok()?;
    let mut atoms: Vec<Atom> = vec![];
    for (i, seg) in segs.iter().enumerate() {
        let mut ts: Vec<f64> = vec![0.0];
        let mut ex: Vec<f64> =
            seg.extrema().into_iter().filter(|t| *t > EXTREMA_END && *t < 1.0 - EXTREMA_END).collect();
        ex.sort_by(f64::total_cmp);
        ts.extend(ex);
        ts.push(1.0);
        ts.dedup_by(|a, b| (*a - *b).abs() < geom::T_SAME);
        for w in ts.windows(2) {
            let sub = if w[0] == 0.0 && w[1] == 1.0 { *seg } else { seg.subsegment(w[0]..w[1]) };
            atoms.push(Atom { seg: i, t0: w[0], t1: w[1], sub });
        }
    }
    let m = atoms.len();
    if m < 2 {
        return None;
    }
    // Crossings: (loop parameter a, loop parameter b, point).
    let mut hits: Vec<(f64, f64, Point)> = vec![];
    // Only pairs whose boxes overlap (an output-sensitive sweep, not all m² pairs).
    let exact: Vec<kurbo::Rect> = atoms.iter().map(|a| ParamCurveExtrema::bounding_box(&a.sub)).collect();
    let boxes: Vec<kurbo::Rect> = exact.iter().map(|b| b.inflate(EPS, EPS)).collect();
    for (i, j) in crate::pairs::overlapping(&boxes) {
        // Neighbours that lie in opposite quadrants around their shared end S (the outline goes
        // on through S in x and in y) are at least as far apart as either point is from S: every
        // hit of theirs (closer than 2·EPS) lies within 2·EPS of S, and hits that close to the
        // shared end are ignored below anyway. Skipping them saves the subdivision's deepest
        // work (two curves meeting end to end, tangent to each other).
        let (next, prev) = (j == i + 1, i == 0 && j == m - 1);
        if next != prev {
            let (first, second) = if next { (i, j) } else { (j, i) };
            let s = atoms[first].sub.end();
            let (f, g) = (exact[first], exact[second]);
            let apart =
                |lo: f64, hi: f64, lo2: f64, hi2: f64, at: f64| (hi <= at && lo2 >= at) || (lo >= at && hi2 <= at);
            if s == atoms[second].sub.start()
                && apart(f.x0, f.x1, g.x0, g.x1, s.x)
                && apart(f.y0, f.y1, g.y0, g.y1, s.y)
            {
                continue;
            }
        }
        {
            let (a, b) = (&atoms[i].sub, &atoms[j].sub);
            let mut shared: Vec<Point> = vec![];
            if j == i + 1 {
                shared.push(a.end());
            }
            if i == 0 && j == m - 1 {
                shared.push(a.start());
            }
            let radius = 0.05_f64.min(0.25 * a.arclen(SHORT_ARCLEN).min(b.arclen(SHORT_ARCLEN)));
            for (u, v) in geom::intersections(a, b) {
                let p = a.eval(u);
                if shared.iter().any(|s| (p - *s).hypot() < radius.max(geom::HIT_MERGE)) {
                    continue;
                }
                hits.push((i as f64 + u, j as f64 + v, p));
            }
        }
    }
    if hits.is_empty() {
        let area = signed_area(&segs);
        return (area.abs() > geom::LEN_ZERO).then(|| path.clone());
    }
    // Nodes: crossings clustered by position.
    let mut nodes: Vec<Point> = vec![];
    let mut cuts: Vec<(f64, usize)> = vec![];
    for &(sa, sb, p) in &hits {
        let id = match nodes.iter().position(|q| (*q - p).hypot() < geom::HIT_MERGE) {
            Some(k) => k,
            None => {
                nodes.push(p);
                nodes.len() - 1
            }
        };
        for s in [sa, sb] {
            let s = if s >= m as f64 - geom::T_EXACT { 0.0 } else { s.max(0.0) };
            cuts.push((s, id));
        }
    }
    cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
    cuts.dedup_by(|x, y| x.1 == y.1 && (x.0 - y.0).abs() < CUT_SAME);
    if cuts.len() >= 2
        && let (Some(f), Some(l)) = (cuts.first(), cuts.last())
        && f.1 == l.1
        && (f.0 + m as f64 - l.0) < CUT_SAME
    {
        cuts.pop();
    }
    let k = cuts.len();
    if k < 2 {
        let area = signed_area(&segs);
        return (area.abs() > geom::LEN_ZERO).then(|| path.clone());
    }
    // Pieces of the loop between consecutive cuts: (from s, to s (may exceed m), end node).
    let pieces: Vec<(f64, f64, usize)> = (0..k)
        .map(|c| {
            let (s0, _) = cuts[c];
            let (s1, n1) = cuts[(c + 1) % k];
            let s1 = if c + 1 == k { s1 + m as f64 } else { s1 };
            (s0, s1, n1)
        })
        .collect();
    let mut best: Option<(f64, Vec<PathSeg>)> = None;
    for (start, &(_, start_node)) in cuts.iter().enumerate() {
        let mut stack_nodes: Vec<usize> = vec![start_node];
        let mut stack_pieces: Vec<usize> = vec![];
        for step in 0..k {
            let p = (start + step) % k;
            let end = pieces[p].2;
            stack_pieces.push(p);
            if let Some(pos) = stack_nodes.iter().position(|&x| x == end) {
                let lp: Vec<usize> = stack_pieces.drain(pos..).collect();
                stack_nodes.truncate(pos + 1);
                let start_node = nodes.get(end).copied();
                if let Some(sp) = start_node
                    && let Some(segs) = loop_segments(&segs, &atoms, &pieces, &lp, &nodes, sp)
                {
                    let area = signed_area(&segs).abs();
                    if best.as_ref().is_none_or(|(a, _)| area > *a) {
                        best = Some((area, segs));
                    }
                }
            } else {
                stack_nodes.push(end);
            }
        }
    }
    let (area, segs) = best?;
    (area > geom::LEN_ZERO).then(|| path_of(&segs))
}

/// The segments of a loop made of `lp` (indices into `pieces`), snapped to the node points so the
/// loop closes exactly. Consecutive parameter ranges of one original segment are merged.
fn loop_segments(
    segs: &[PathSeg],
    atoms: &[Atom],
    pieces: &[(f64, f64, usize)],
    lp: &[usize],
    nodes: &[Point],
    start_point: Point,
) -> Option<Vec<PathSeg>> {
    let m = atoms.len();
    // (original segment, t0, t1, end point forced or None)
    let mut ranges: Vec<(usize, f64, f64, Option<Point>)> = vec![];
    for &pi in lp {
        let &(s0, s1, end_node) = pieces.get(pi)?;
        let mut s = s0;
        while s < s1 - geom::T_EXACT {
            let ai = (s.floor() as usize).min(2 * m);
            let next = ((ai + 1) as f64).min(s1);
            let atom = atoms.get(ai % m)?;
            let (u0, u1) = (s - ai as f64, next - ai as f64);
            let t0 = atom.t0 + u0 * (atom.t1 - atom.t0);
            let t1 = atom.t0 + u1.min(1.0) * (atom.t1 - atom.t0);
            if t1 > t0 {
                match ranges.last_mut() {
                    Some(r) if r.0 == atom.seg && (r.2 - t0).abs() < geom::T_EXACT && r.3.is_none() => r.2 = t1,
                    _ => ranges.push((atom.seg, t0, t1, None)),
                }
            }
            s = next;
        }
        if let Some(r) = ranges.last_mut() {
            r.3 = nodes.get(end_node).copied();
        }
    }
    let mut out = vec![];
    let mut prev = start_point;
    let n = ranges.len();
    for (idx, &(si, t0, t1, forced)) in ranges.iter().enumerate() {
        let seg = segs.get(si)?;
        let sub = if t0 <= 0.0 && t1 >= 1.0 { *seg } else { seg.subsegment(t0..t1) };
        let end = if idx + 1 == n { start_point } else { forced.unwrap_or(sub.end()) };
        out.push(geom::with_ends(sub, prev, end));
        prev = end;
    }
    (!out.is_empty()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::test_shapes::*;
    use kurbo::Shape;

    // --- largest_simple_loop ---

    #[test]
    fn a_bowtie_keeps_its_big_lobe() {
        // A(0,0) -> B(40,20) -> C(40,16) -> D(0,40): AB and CD cross at X = (400/11, 200/11).
        let p = poly(&[(0., 0.), (40., 20.), (40., 16.), (0., 40.)]);
        let x = Point::new(400. / 11., 200. / 11.);
        let r = largest_simple_loop(&p).expect("a loop");
        let segs = segments(&r);
        assert_eq!(segs.len(), 3, "the big lobe is the triangle X, D, A: {segs:?}");
        let big = 0.5 * 40.0 * x.x; // base AD = 40 on x = 0, apex X.
        assert!(close(r.area().abs(), big, 1e-9), "area {} vs {big}", r.area());
        let corners: Vec<Point> = segs.iter().map(|s| s.start()).collect();
        for q in [Point::new(0., 0.), Point::new(0., 40.), x] {
            assert!(corners.iter().any(|c| (*c - q).hypot() < 1e-9), "{q:?} is a corner of {corners:?}");
        }
        assert!(self_hits(&r).is_empty(), "the result is simple");
    }

    #[test]
    fn a_curved_figure_eight_keeps_its_big_lobe_as_curves() {
        // Big lobe on the left (radius ~20), small lobe on the right (radius ~5), crossing near x = 50.
        let mut pts = vec![];
        for k in 0..12 {
            let a = std::f64::consts::TAU * (k as f64 + 0.5) / 12.0;
            let (s, c) = a.sin_cos();
            if c < 0.8 {
                pts.push(Point::new(30. + 20. * c, 50. + 20. * s));
            }
        }
        // Through the waist, around the small lobe in the opposite sense.
        pts.push(Point::new(50., 48.));
        pts.push(Point::new(56., 53.));
        pts.push(Point::new(60., 50.));
        pts.push(Point::new(56., 47.));
        pts.push(Point::new(50., 52.));
        let spline = catmull_rom_closed(&pts, 0.5).expect("spline");
        assert!(!self_hits(&spline).is_empty(), "the input crosses itself");
        let r = largest_simple_loop(&spline).expect("a loop");
        assert!(self_hits(&r).is_empty(), "the result is simple: {:?}", self_hits(&r));
        let bb = r.bounding_box();
        assert!(bb.x1 < 53.0 && bb.x0 < 11.0, "the big lobe stays, the small one goes: {bb:?}");
        assert!(r.area().abs() > 1000.0, "the big lobe's area: {}", r.area());
        assert!(r.segments().all(|s| matches!(s, PathSeg::Cubic(_))), "curves stay curves");
        // The lobes turn in opposite senses: the whole path's signed area is big − small.
        let full = spline.area().abs();
        assert!(r.area().abs() > full, "the big lobe alone exceeds big − small: {} vs {full}", r.area());
    }

    #[test]
    fn a_simple_spline_comes_back_unchanged() {
        let c = circle_spline(74., 105., 20., 12);
        let r = largest_simple_loop(&c).expect("a loop");
        assert_eq!(segments(&r), segments(&c), "same segments");
        assert!(largest_simple_loop(&BezPath::new()).is_none(), "an empty path has no loop");
        assert!(largest_simple_loop(&poly(&[(0., 0.), (10., 0.), (20., 0.)])).is_none(), "no area");
    }
}
