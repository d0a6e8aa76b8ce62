//! Planar graph (half-edge structure) of a card's cuts and folds.
//!
//! Recipe: split every input segment where it meets another, merge end points closer than
//! [`EPS`], sort the outgoing half-edges of each vertex by angle (tangent first, then a point a
//! short way along the curve), and let `next(h)` be the outgoing half-edge just before `twin(h)`
//! in counter-clockwise order. Every cycle of `next` bounds a face on its left; a cycle of
//! positive signed area is a bounded face, a negative one the outer boundary of a connected
//! component, which becomes a hole ring of the smallest face of another component that holds it.

use crate::geom::{self, EPS};
use crate::pairs::CellHasher;
use kurbo::{ParamCurve, ParamCurveArea, PathSeg, Point, Rect};
use std::collections::HashMap;

/// `f` of each item, in order; on rayon's threads when there are enough items to pay for
/// handing work to another thread (each here takes a microsecond or more).
fn par_map<A: Sync, B: Send>(items: &[A], f: impl Fn(&A) -> B + Sync + Send) -> Vec<B> {
    if items.len() < 256 {
        return items.iter().map(f).collect();
    }
    use rayon::prelude::*;
    items.par_iter().with_min_len(64).map(f).collect()
}

/// An input segment with the caller's tag.
#[derive(Clone, Debug)]
pub struct Input<T> {
    pub seg: PathSeg,
    pub tag: T,
}

#[derive(Clone, Debug)]
pub struct Edge<T> {
    /// The piece's geometry, running from vertex `u` to vertex `v`.
    pub seg: PathSeg,
    pub u: usize,
    pub v: usize,
    pub tag: T,
    /// Index of the input segment this piece came from.
    pub source: usize,
}

#[derive(Clone, Copy, Debug)]
pub struct Half {
    pub origin: usize,
    pub next: usize,
    /// The bounded face on this half-edge's left, if any.
    pub face: Option<usize>,
}

#[derive(Clone, Debug)]
pub struct Face {
    /// One half-edge of the outer ring.
    pub outer: usize,
    /// One half-edge of each hole ring (outer rings of components inside this face).
    pub holes: Vec<usize>,
    /// Area of the outer ring less the hole rings (mm²).
    pub area: f64,
}

#[derive(Clone, Debug)]
pub struct Graph<T> {
    pub vertices: Vec<Point>,
    pub edges: Vec<Edge<T>>,
    /// Half-edge `2e` runs along edge `e` from `u` to `v`, `2e + 1` back. `twin(h) = h ^ 1`.
    pub halves: Vec<Half>,
    pub faces: Vec<Face>,
    /// Outgoing half-edges of each vertex in counter-clockwise order.
    pub around: Vec<Vec<usize>>,
    /// Every half-edge flattened within [`geom::FLATTEN_TOL`] (ends included), computed once:
    /// half-edge `h` is `flat[flat_at[h]..flat_at[h + 1]]`. The planes, the collision check and
    /// the exports all flatten at this tolerance, most of them many times over.
    flat: Vec<Point>,
    flat_at: Vec<usize>,
}

/// Pairs of input indices whose bounding boxes, grown by `pad`, overlap (each pair once, i < j).
pub fn candidate_pairs(segs: &[PathSeg], pad: f64) -> Vec<(usize, usize)> {
    let rects: Vec<Rect> = segs.iter().map(|s| geom::bbox(s).inflate(pad / 2.0, pad / 2.0)).collect();
    crate::pairs::overlapping(&rects)
}

/// Two pieces between the same vertices whose midpoints are closer than this are one piece drawn
/// twice (mm): well under any feature's size, well over the vertices' merging ([`EPS`]).
const SAME_PIECE: f64 = 1e-4;

/// Per cell: the last vertex put in it (earlier ones are chained by `VertexMap::next`).
type Cells = HashMap<(i64, i64), usize, std::hash::BuildHasherDefault<CellHasher>>;

/// Merges points closer than [`EPS`] into one vertex.
struct VertexMap {
    cells: Cells,
    points: Vec<Point>,
    /// Per vertex: the vertex put in its cell before it, if any.
    next: Vec<Option<usize>>,
}

impl VertexMap {
    /// Side of the grid cells points are hashed into (mm): far larger than [`EPS`], so that points
    /// within EPS of each other are in the same or a neighbouring cell.
    const CELL: f64 = 1e-4;
    fn new(capacity: usize) -> Self {
        VertexMap {
            cells: Cells::with_capacity_and_hasher(capacity, Default::default()),
            points: Vec::with_capacity(capacity),
            next: Vec::with_capacity(capacity),
        }
    }
    fn key(p: Point) -> (i64, i64) {
        ((p.x / Self::CELL).floor() as i64, (p.y / Self::CELL).floor() as i64)
    }
    /// The vertex within [`EPS`] of `p`, searching its cell and the eight around it in order
    /// (each cell's vertices in the order they came); a new vertex if there is none. A
    /// neighbouring cell is looked in only when `p` lies within 2·EPS of it (a cell is 100 EPS
    /// wide): no vertex farther away can match.
    fn id(&mut self, p: Point) -> usize {
        let (kx, ky) = Self::key(p);
        let near = |v: f64, k: i64| {
            let lo = v - k as f64 * Self::CELL;
            [lo < 2.0 * EPS, true, Self::CELL - lo < 2.0 * EPS]
        };
        let (nx, ny) = (near(p.x, kx), near(p.y, ky));
        for dx in -1..=1 {
            if !nx[(dx + 1) as usize] {
                continue;
            }
            for dy in -1..=1 {
                if !ny[(dy + 1) as usize] {
                    continue;
                }
                let mut first = None;
                let mut at = self.cells.get(&(kx + dx, ky + dy)).copied();
                // The chain runs from the newest vertex back: find the oldest match.
                while let Some(v) = at {
                    if (self.points[v] - p).hypot() < EPS {
                        first = Some(v);
                    }
                    at = self.next[v];
                }
                if let Some(v) = first {
                    return v;
                }
            }
        }
        let v = self.points.len();
        self.points.push(p);
        self.next.push(self.cells.insert((kx, ky), v));
        v
    }
}

impl<T: Clone> Graph<T> {
    /// Build the graph. Where two inputs overlap along a stretch, the later input's piece is kept.
    pub fn build(inputs: &[Input<T>]) -> Graph<T> {
        let segs: Vec<PathSeg> = inputs.iter().map(|i| i.seg).collect();
        // Split parameters and the canonical point at each.
        let mut splits: Vec<Vec<(f64, Point)>> = segs
            .iter()
            .map(|s| {
                let mut v = Vec::with_capacity(4);
                v.extend([(0.0, s.start()), (1.0, s.end())]);
                v
            })
            .collect();
        let pairs = candidate_pairs(&segs, 2.0 * EPS);
        for ((i, j), hits) in
            pairs.iter().copied().zip(par_map(&pairs, |&(i, j)| geom::intersections(&segs[i], &segs[j])))
        {
            for (ti, tj) in hits {
                let p = segs[i].eval(ti);
                splits[i].push((ti, p));
                splits[j].push((tj, p));
            }
        }
        let mut vmap = VertexMap::new(2 * segs.len());
        let mut pieces: Vec<Edge<T>> = Vec::with_capacity(2 * segs.len());
        // Pieces by their end vertices (looked up, never iterated: the hasher does not matter).
        let mut seen: HashMap<(usize, usize), Vec<usize>, std::hash::BuildHasherDefault<CellHasher>> =
            HashMap::with_capacity_and_hasher(2 * segs.len(), Default::default());
        for (src, mut sp) in splits.into_iter().enumerate() {
            sp.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut last: Option<(f64, usize)> = None;
            for (t, p) in sp {
                let v = vmap.id(p);
                if let Some((t0, u)) = last {
                    if u == v {
                        continue;
                    }
                    let seg = geom::with_ends(segs[src].subsegment(t0..t), vmap.points[u], vmap.points[v]);
                    let key = (u.min(v), u.max(v));
                    // Coincident piece from an earlier input: the later input wins.
                    let mid = seg.eval(0.5);
                    let dup = seen.get(&key).and_then(|list| {
                        list.iter().copied().find(|&e| {
                            (pieces[e].seg.eval(0.5) - mid).hypot() < SAME_PIECE
                                || (pieces[e].seg.reverse().eval(0.5) - mid).hypot() < SAME_PIECE
                        })
                    });
                    match dup {
                        Some(e) => {
                            pieces[e] = Edge { seg, u, v, tag: inputs[src].tag.clone(), source: src };
                        }
                        None => {
                            seen.entry(key).or_default().push(pieces.len());
                            pieces.push(Edge { seg, u, v, tag: inputs[src].tag.clone(), source: src });
                        }
                    }
                }
                last = Some((t, v));
            }
        }
        Self::from_pieces(vmap.points, pieces)
    }

    fn from_pieces(vertices: Vec<Point>, edges: Vec<Edge<T>>) -> Graph<T> {
        let nv = vertices.len();
        let mut degree = vec![0usize; nv];
        for edge in &edges {
            degree[edge.u] += 1;
            degree[edge.v] += 1;
        }
        let mut around: Vec<Vec<usize>> = degree.iter().map(|&d| Vec::with_capacity(d)).collect();
        let mut keys: Vec<(f64, f64)> = Vec::with_capacity(edges.len() * 2);
        for (e, edge) in edges.iter().enumerate() {
            for (h, seg, origin) in [(2 * e, edge.seg, edge.u), (2 * e + 1, edge.seg.reverse(), edge.v)] {
                let t = geom::start_tangent(&seg);
                let along = seg.eval(0.05) - seg.start();
                keys.push((t.y.atan2(t.x), along.y.atan2(along.x)));
                debug_assert_eq!(keys.len() - 1, h);
                around[origin].push(h);
            }
        }
        for list in &mut around {
            list.sort_by(|&a, &b| keys[a].0.total_cmp(&keys[b].0).then(keys[a].1.total_cmp(&keys[b].1)));
        }
        let mut pos = vec![0usize; edges.len() * 2];
        for list in &around {
            for (k, &h) in list.iter().enumerate() {
                pos[h] = k;
            }
        }
        let dest = |h: usize| if h.is_multiple_of(2) { edges[h / 2].v } else { edges[h / 2].u };
        let origin = |h: usize| if h.is_multiple_of(2) { edges[h / 2].u } else { edges[h / 2].v };
        let mut halves: Vec<Half> = (0..edges.len() * 2)
            .map(|h| {
                let v = dest(h);
                let list = &around[v];
                let k = pos[h ^ 1];
                let next = list[(k + list.len() - 1) % list.len()];
                Half { origin: origin(h), next, face: None }
            })
            .collect();

        // Cycles and their areas.
        let mut cycle_of = vec![usize::MAX; halves.len()];
        let mut cycles: Vec<(usize, f64)> = vec![];
        for start in 0..halves.len() {
            if cycle_of[start] != usize::MAX {
                continue;
            }
            let c = cycles.len();
            let mut area = 0.0;
            let mut h = start;
            loop {
                cycle_of[h] = c;
                let seg = if h % 2 == 0 { edges[h / 2].seg } else { edges[h / 2].seg.reverse() };
                area += seg.signed_area();
                h = halves[h].next;
                if h == start {
                    break;
                }
            }
            cycles.push((start, area));
        }

        // Connected components (union-find over vertices).
        let mut parent: Vec<usize> = (0..nv).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        for e in &edges {
            let (a, b) = (find(&mut parent, e.u), find(&mut parent, e.v));
            if a != b {
                parent[a] = b;
            }
        }

        let mut faces: Vec<Face> = vec![];
        let mut face_of_cycle = vec![usize::MAX; cycles.len()];
        for (c, &(start, area)) in cycles.iter().enumerate() {
            if area > EPS * EPS {
                face_of_cycle[c] = faces.len();
                faces.push(Face { outer: start, holes: vec![], area });
            }
        }
        let mut g = Graph { vertices, edges, halves: vec![], faces, around, flat: vec![], flat_at: vec![] };
        g.flatten_halves();
        // Place each component's outer ring in the smallest face of another component that holds it.
        let rings: Vec<Vec<Point>> = g.faces.iter().map(|f| g.ring_points_by(&halves, f.outer)).collect();
        let boxes: Vec<Rect> = rings.iter().map(|r| ring_bbox(r)).collect();
        for (c, &(start, area)) in cycles.iter().enumerate() {
            if face_of_cycle[c] != usize::MAX || area > EPS * EPS {
                continue;
            }
            let comp = find(&mut parent, halves[start].origin);
            let p = g.vertices[halves[start].origin];
            let mut best: Option<usize> = None;
            for (f, ring) in rings.iter().enumerate() {
                let fc = find(&mut parent, halves[g.faces[f].outer].origin);
                if fc == comp || !boxes[f].contains(p) {
                    continue;
                }
                if geom::inside_rings(p, std::slice::from_ref(ring))
                    && best.is_none_or(|b| g.faces[b].area > g.faces[f].area)
                {
                    best = Some(f);
                }
            }
            if let Some(f) = best {
                g.faces[f].holes.push(start);
                g.faces[f].area += area;
                face_of_cycle[c] = f;
            }
        }
        for (h, half) in halves.iter_mut().enumerate() {
            let f = face_of_cycle[cycle_of[h]];
            half.face = (f != usize::MAX).then_some(f);
        }
        g.halves = halves;
        g
    }

    /// The segment of half-edge `h`, oriented along it.
    pub fn half_seg(&self, h: usize) -> PathSeg {
        let s = self.edges[h / 2].seg;
        if h.is_multiple_of(2) { s } else { s.reverse() }
    }

    /// Half-edges of the ring that starts at `h`.
    pub fn ring(&self, start: usize) -> Vec<usize> {
        let mut out = Vec::with_capacity(8);
        out.push(start);
        let mut h = self.halves[start].next;
        while h != start {
            out.push(h);
            h = self.halves[h].next;
        }
        out
    }

    /// Fill the cache of every half-edge flattened within [`geom::FLATTEN_TOL`].
    fn flatten_halves(&mut self) {
        let mut flat = Vec::with_capacity(self.edges.len() * 4);
        let mut flat_at = Vec::with_capacity(self.edges.len() * 2 + 1);
        flat_at.push(0);
        let curves: Vec<PathSeg> =
            (0..self.edges.len() * 2).map(|h| self.half_seg(h)).filter(|s| !matches!(s, PathSeg::Line(_))).collect();
        let mut curve_points = par_map(&curves, |s| geom::flatten(s, geom::FLATTEN_TOL)).into_iter();
        for h in 0..self.edges.len() * 2 {
            match self.half_seg(h) {
                PathSeg::Line(l) => flat.extend_from_slice(&[l.p0, l.p1]),
                _ => flat.extend(curve_points.next().expect("one flattening per curved half-edge")),
            }
            flat_at.push(flat.len());
        }
        self.flat = flat;
        self.flat_at = flat_at;
    }

    /// Half-edge `h` flattened within [`geom::FLATTEN_TOL`], both ends included: the same
    /// points as `geom::flatten(&self.half_seg(h), geom::FLATTEN_TOL)`, computed once.
    pub fn half_points(&self, h: usize) -> &[Point] {
        &self.flat[self.flat_at[h]..self.flat_at[h + 1]]
    }

    /// Half-edge `h` flattened within `tol` (both ends included), from the cache when `tol` is
    /// [`geom::FLATTEN_TOL`].
    pub fn half_flattened(&self, h: usize, tol: f64) -> std::borrow::Cow<'_, [Point]> {
        if tol == geom::FLATTEN_TOL {
            std::borrow::Cow::Borrowed(self.half_points(h))
        } else {
            std::borrow::Cow::Owned(geom::flatten(&self.half_seg(h), tol))
        }
    }

    /// The ring starting at `h` as points, curves flattened within `tol`.
    pub fn ring_points(&self, start: usize, tol: f64) -> Vec<Point> {
        let mut pts = vec![];
        let mut h = start;
        loop {
            let f = self.half_flattened(h, tol);
            pts.extend_from_slice(&f[..f.len() - 1]);
            h = self.halves[h].next;
            if h == start {
                break;
            }
        }
        pts
    }

    /// [`Graph::ring_points`] at [`geom::FLATTEN_TOL`] with the `next` links given (while the
    /// graph is being built).
    fn ring_points_by(&self, halves: &[Half], start: usize) -> Vec<Point> {
        let mut pts = vec![];
        let mut h = start;
        loop {
            let f = self.half_points(h);
            pts.extend_from_slice(&f[..f.len() - 1]);
            h = halves[h].next;
            if h == start {
                break;
            }
        }
        pts
    }

    /// All rings of a face (outer first), as points.
    pub fn face_rings(&self, f: usize, tol: f64) -> Vec<Vec<Point>> {
        let face = &self.faces[f];
        std::iter::once(face.outer).chain(face.holes.iter().copied()).map(|h| self.ring_points(h, tol)).collect()
    }
}

fn ring_bbox(r: &[Point]) -> Rect {
    let mut b = Rect::from_points(r[0], r[0]);
    for p in r {
        b = b.union_pt(*p);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::Line;

    fn l(a: (f64, f64), b: (f64, f64), tag: u32) -> Input<u32> {
        Input { seg: PathSeg::Line(Line::new(a, b)), tag }
    }

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64, tag: u32) -> Vec<Input<u32>> {
        vec![
            l((x0, y0), (x1, y0), tag),
            l((x1, y0), (x1, y1), tag),
            l((x1, y1), (x0, y1), tag),
            l((x0, y1), (x0, y0), tag),
        ]
    }

    #[test]
    fn cached_flattening_is_the_flattening_of_each_half_edge() {
        // A square with a curved side split by a curve crossing it: curves both ways along.
        let mut inp = rect(0., 0., 10., 10., 0);
        inp[1] =
            Input { seg: PathSeg::Cubic(kurbo::CubicBez::new((10., 0.), (14., 3.), (6., 7.), (10., 10.))), tag: 0 };
        inp.push(Input {
            seg: PathSeg::Cubic(kurbo::CubicBez::new((-1., 2.), (4., 9.), (8., -3.), (13., 6.))),
            tag: 1,
        });
        let g = Graph::build(&inp);
        assert!(g.edges.iter().any(|e| matches!(e.seg, PathSeg::Cubic(_))), "curved edges are in the graph");
        for h in 0..g.halves.len() {
            let want = geom::flatten(&g.half_seg(h), geom::FLATTEN_TOL);
            assert_eq!(g.half_points(h), &want[..], "half-edge {h}: the cache holds its flattening");
            assert_eq!(
                &g.half_flattened(h, 0.01)[..],
                &geom::flatten(&g.half_seg(h), 0.01)[..],
                "half-edge {h} at another tolerance"
            );
        }
        let most = (0..g.halves.len()).map(|h| g.half_points(h).len()).max().unwrap_or(0);
        assert!(most > 4, "the curves were flattened into several points each: at most {most}");
    }

    #[test]
    fn a_square_cut_by_a_line_has_two_faces() {
        let mut inp = rect(0., 0., 10., 10., 0);
        inp.push(l((0., 5.), (10., 5.), 1));
        let g = Graph::build(&inp);
        assert_eq!(g.vertices.len(), 6, "4 corners and 2 T-junctions");
        assert_eq!(g.edges.len(), 7, "sides split where the line meets them");
        assert_eq!(g.faces.len(), 2, "two halves");
        for f in &g.faces {
            assert!((f.area - 50.0).abs() < 1e-9, "each half is 50 mm²: {}", f.area);
        }
    }

    #[test]
    fn a_loose_square_inside_becomes_a_hole_ring() {
        let mut inp = rect(0., 0., 10., 10., 0);
        inp.extend(rect(3., 3., 6., 6., 1));
        let g = Graph::build(&inp);
        assert_eq!(g.faces.len(), 2, "frame and inner square");
        let frame = g.faces.iter().find(|f| !f.holes.is_empty()).expect("the frame holds a hole ring");
        assert!((frame.area - 91.0).abs() < 1e-9, "100 - 9: {}", frame.area);
        let rings = g.face_rings(0, 0.01);
        assert!(!rings.is_empty());
    }

    #[test]
    fn crossing_lines_and_coincident_pieces() {
        let mut inp = rect(0., 0., 10., 10., 0);
        inp.push(l((5., 0.), (5., 10.), 1));
        inp.push(l((0., 5.), (10., 5.), 2));
        inp.push(l((0., 5.), (5., 5.), 3)); // lies on top of half of the previous one
        let g = Graph::build(&inp);
        assert_eq!(g.faces.len(), 4, "four quarters");
        let centre = g.vertices.iter().filter(|p| (p.x - 5.0).abs() < 1e-9 && (p.y - 5.0).abs() < 1e-9).count();
        assert_eq!(centre, 1, "one centre vertex");
        let later = g.edges.iter().filter(|e| e.tag == 3).count();
        assert_eq!(later, 1, "the later coincident piece replaced the earlier one");
        assert_eq!(g.edges.iter().filter(|e| e.tag == 2).count(), 1, "one piece of line 2 left");
    }

    #[test]
    fn candidate_pairs_finds_only_near_boxes() {
        let segs: Vec<PathSeg> =
            (0..50).map(|i| PathSeg::Line(Line::new((i as f64 * 10.0, 0.0), (i as f64 * 10.0 + 5.0, 0.0)))).collect();
        assert!(candidate_pairs(&segs, 0.1).is_empty(), "disjoint");
        assert_eq!(candidate_pairs(&segs, 6.0).len(), 49, "neighbours only");
    }
}
