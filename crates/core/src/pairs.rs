//! Which pairs of boxes overlap: a sweep over x with two structures over y — the active boxes'
//! lower edges in a sorted set (for boxes that start inside the new one's y range) and a
//! segment tree of their y intervals (for boxes whose interval holds the new one's lower edge).
//! O((n + k) log n) for n boxes and k pairs, whatever their shapes: unlike an R-tree it does not
//! slow down where long, nested edges make bounding boxes overlap.

use kurbo::Rect;
use std::collections::BTreeSet;

/// A small fast hasher for grid cells (the default SipHash is built to resist attacks on keys
/// from outside; these keys are our own grid coordinates).
#[derive(Default)]
pub(crate) struct CellHasher(u64);

impl std::hash::Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

/// Total order key for an `f64`.
fn key(v: f64) -> i64 {
    let b = v.to_bits() as i64;
    if b < 0 { b ^ i64::MAX } else { b }
}

/// Segment tree over sorted coordinates (the iterative, bottom-up kind); each node holds the
/// ids of the intervals that cover it.
struct Stabber {
    n: usize,
    nodes: Vec<Vec<u32>>,
    /// For each interval, where it sits: (node, position in that node's list).
    places: Vec<Vec<(u32, u32)>>,
}

impl Stabber {
    fn new(n: usize, ids: usize) -> Stabber {
        let n = n.max(1);
        Stabber { n, nodes: vec![vec![]; 2 * n], places: vec![vec![]; ids] }
    }

    /// Store interval `[lo, hi]` (coordinate indices).
    fn insert(&mut self, id: u32, lo: usize, hi: usize) {
        if lo > hi {
            return;
        }
        let (mut l, mut r) = (lo + self.n, hi + 1 + self.n);
        while l < r {
            if l & 1 == 1 {
                self.put(l, id);
                l += 1;
            }
            if r & 1 == 1 {
                r -= 1;
                self.put(r, id);
            }
            l >>= 1;
            r >>= 1;
        }
    }

    fn put(&mut self, node: usize, id: u32) {
        self.places[id as usize].push((node as u32, self.nodes[node].len() as u32));
        self.nodes[node].push(id);
    }

    fn remove(&mut self, id: u32) {
        for (node, pos) in std::mem::take(&mut self.places[id as usize]) {
            let list = &mut self.nodes[node as usize];
            list.swap_remove(pos as usize);
            if let Some(&moved) = list.get(pos as usize) {
                for p in &mut self.places[moved as usize] {
                    if p.0 == node {
                        p.1 = pos;
                    }
                }
            }
        }
    }

    /// Every stored interval holding coordinate index `i`.
    fn stab(&self, i: usize, out: &mut impl FnMut(u32)) {
        let mut node = i + self.n;
        while node >= 1 {
            for &id in &self.nodes[node] {
                out(id);
            }
            node >>= 1;
        }
    }
}

/// Pairs `(i, j)`, `i < j`, of rectangles that overlap (touching counts), sorted.
pub fn overlapping(rects: &[Rect]) -> Vec<(usize, usize)> {
    // A few boxes (one outline's pieces): testing every pair is cheaper than setting up the sweep.
    if rects.len() <= SMALL {
        let mut out = Vec::with_capacity(2 * rects.len());
        for (i, a) in rects.iter().enumerate() {
            for (j, b) in rects.iter().enumerate().skip(i + 1) {
                if touch(a, b) {
                    out.push((i, j));
                }
            }
        }
        return out;
    }
    // Most designs: a plain sweep over x, each box tested against the boxes still open. Where
    // long, nested boxes keep many open, it gives up and the segment-tree sweep answers.
    sweep_open(rects, OPEN_BUDGET * rects.len()).unwrap_or_else(|| sweep(rects))
}

/// Up to this many boxes, [`overlapping`] tests every pair.
const SMALL: usize = 48;

/// [`sweep_open`] gives up past this many tests per box on average.
const OPEN_BUDGET: usize = 32;

/// [`overlapping`] by a sweep over x keeping the boxes open at the current x in a list: every
/// new box is tested against each of them. `None` once that comes to more than `budget` tests
/// (nested designs, where it would grow with the square of the boxes), or for a box that is
/// not finite.
fn sweep_open(rects: &[Rect], budget: usize) -> Option<Vec<(usize, usize)>> {
    if !rects.iter().all(|r| r.x0.is_finite() && r.x1.is_finite() && r.y0.is_finite() && r.y1.is_finite()) {
        return None;
    }
    let mut order: Vec<u32> = (0..rects.len() as u32).collect();
    order.sort_unstable_by(|&a, &b| rects[a as usize].x0.total_cmp(&rects[b as usize].x0));
    let mut open: Vec<u32> = Vec::with_capacity(64);
    let mut out = Vec::with_capacity(2 * rects.len());
    let mut tests = 0usize;
    for &i in &order {
        let r = rects[i as usize];
        open.retain(|&j| rects[j as usize].x1 >= r.x0);
        tests += open.len();
        if tests > budget {
            return None;
        }
        for &j in &open {
            let q = rects[j as usize];
            if q.y0 <= r.y1 && r.y0 <= q.y1 {
                out.push(pair(i, j));
            }
        }
        open.push(i);
    }
    out.sort_unstable();
    Some(out)
}

/// [`overlapping`] by a sweep over x with a sorted set and a segment tree over y:
/// O((n + k) log n).
fn sweep(rects: &[Rect]) -> Vec<(usize, usize)> {
    let n = rects.len();
    let mut ys: Vec<i64> = rects.iter().flat_map(|r| [key(r.y0), key(r.y1)]).collect();
    ys.sort_unstable();
    ys.dedup();
    let idx = |v: f64| ys.partition_point(|&y| y < key(v));
    // Events: insert at x0 before remove at x1 (closed intervals touch).
    let mut events: Vec<(i64, u8, u32)> = Vec::with_capacity(2 * n);
    for (i, r) in rects.iter().enumerate() {
        events.push((key(r.x0), 0, i as u32));
        events.push((key(r.x1), 1, i as u32));
    }
    events.sort_unstable();
    let mut starts: BTreeSet<(i64, u32)> = BTreeSet::new();
    let mut stab = Stabber::new(ys.len(), n);
    let mut out = Vec::with_capacity(2 * n);
    for (_, kind, id) in events {
        let r = rects[id as usize];
        if kind == 1 {
            starts.remove(&(key(r.y0), id));
            stab.remove(id);
            continue;
        }
        let (lo, hi) = (idx(r.y0), idx(r.y1));
        // Active boxes whose lower edge lies in [y0, y1].
        for &(_, other) in starts.range((key(r.y0), 0)..=(key(r.y1), u32::MAX)) {
            out.push(pair(id, other));
        }
        // Active boxes starting strictly lower whose interval reaches y0.
        stab.stab(lo, &mut |other| out.push(pair(id, other)));
        starts.insert((key(r.y0), id));
        stab.insert(id, lo + 1, hi);
    }
    out.sort_unstable();
    out.dedup();
    out
}

fn pair(a: u32, b: u32) -> (usize, usize) {
    (a.min(b) as usize, a.max(b) as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(rects: &[Rect]) -> Vec<(usize, usize)> {
        let mut out = vec![];
        for i in 0..rects.len() {
            for j in i + 1..rects.len() {
                let (a, b) = (rects[i], rects[j]);
                if a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1 {
                    out.push((i, j));
                }
            }
        }
        out
    }

    #[test]
    fn matches_brute_force_on_random_and_degenerate_boxes() {
        let mut s: u64 = 12345;
        let mut rnd = |m: f64| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * m
        };
        for round in 0..30 {
            let mut rects = vec![];
            for _ in 0..(20 + round * 7) {
                let (x, y) = (rnd(100.0).round(), rnd(100.0).round());
                let (w, h) = match round % 3 {
                    0 => (rnd(30.0), rnd(30.0)),
                    1 => (rnd(80.0), 0.0), // horizontal segments
                    _ => (0.0, rnd(80.0)), // vertical ones
                };
                rects.push(Rect::new(x, y, x + w, y + h));
            }
            if round % 2 == 0 {
                rects.push(Rect::new(0.0, 50.0, 100.0, 50.0));
                rects.push(Rect::new(50.0, 0.0, 50.0, 100.0));
            }
            assert_eq!(sweep(&rects), brute(&rects), "round {round}");
            assert_eq!(sweep_open(&rects, usize::MAX), Some(brute(&rects)), "round {round}: the open-list sweep");
            assert_eq!(sweep_open(&rects, 0), None, "round {round}: over its budget it gives up");
            assert_eq!(overlapping(&rects), brute(&rects), "round {round}");
            let few = &rects[..SMALL.min(rects.len()) - 3];
            assert_eq!(overlapping(few), sweep(few), "round {round}, {} boxes", few.len());
        }
    }

    #[test]
    fn nested_frames_find_only_their_neighbours() {
        // Concentric squares' sides: no two frames' sides overlap.
        let mut rects = vec![];
        for k in 0..200 {
            let a = k as f64;
            let b = 1000.0 - k as f64;
            rects.extend([Rect::new(a, a, b, a), Rect::new(a, b, b, b), Rect::new(a, a, a, b), Rect::new(b, a, b, b)]);
        }
        assert_eq!(
            sweep_open(&rects, OPEN_BUDGET * rects.len()),
            None,
            "nested frames keep too many boxes open: the segment tree answers"
        );
        let p = overlapping(&rects);
        assert_eq!(p.len(), 4 * 200, "each frame's four corners: {}", p.len());
        assert_eq!(p, brute(&rects));
    }
}

/// A dynamic index of segment bounding boxes, tuned for this program's edges: horizontal and
/// vertical segments (most of them) in ordered maps by their constant coordinate and then their
/// far end, the rest in a list. A query jumps from line to line of the query's range and, on
/// each line, walks only the segments that can reach the query (the longest segment on the line
/// bounds how far back one can start), so many short pieces on one line cost log n each.
#[derive(Clone, Debug)]
pub struct SegIndex<T> {
    rows: Lines<T>,
    cols: Lines<T>,
    /// Curves and slanted lines: small boxes, in a grid.
    other: Grid<T>,
    next: u64,
}

impl<T> Default for SegIndex<T> {
    fn default() -> Self {
        SegIndex { rows: Lines::default(), cols: Lines::default(), other: Grid::default(), next: 0 }
    }
}

/// Boxes in a uniform grid of [`Grid::CELL`] mm cells, each box in every cell it touches (a box
/// over more than [`Grid::MAX_CELLS`] cells in a list of its own). Inserting costs a few cells,
/// where an R*-tree reinserts and splits nodes; a query looks in the cells it touches and
/// reports a box from one of them only: the cell of the lower corner of box ∩ query.
#[derive(Clone, Debug)]
struct Grid<T> {
    cells: std::collections::HashMap<(i64, i64), Vec<(u64, Rect, T)>, std::hash::BuildHasherDefault<CellHasher>>,
    big: Vec<(u64, Rect, T)>,
}

impl<T> Default for Grid<T> {
    fn default() -> Self {
        Grid { cells: Default::default(), big: vec![] }
    }
}

/// Whether two closed boxes overlap (touching counts).
fn touch(a: &Rect, b: &Rect) -> bool {
    a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1
}

impl<T: Clone> Grid<T> {
    const CELL: f64 = 8.0;
    const MAX_CELLS: i64 = 64;

    fn cell(v: f64) -> i64 {
        (v / Self::CELL).floor() as i64
    }

    /// The cells `r` touches, or `None` when they are too many (or `r` is not finite).
    fn span(r: &Rect) -> Option<(i64, i64, i64, i64)> {
        (Self::cells_over(r) <= Self::MAX_CELLS as f64)
            .then(|| (Self::cell(r.x0), Self::cell(r.y0), Self::cell(r.x1), Self::cell(r.y1)))
    }

    /// How many cells `r` touches, at least (counted in floating point, so that a box as wide as
    /// the numbers go overflows nothing); infinite, or NaN, for a box that is not finite.
    fn cells_over(r: &Rect) -> f64 {
        if !(r.x0.is_finite() && r.y0.is_finite() && r.x1.is_finite() && r.y1.is_finite()) {
            return f64::INFINITY;
        }
        let along = |lo: f64, hi: f64| (hi / Self::CELL).floor() - (lo / Self::CELL).floor() + 1.0;
        along(r.x0, r.x1) * along(r.y0, r.y1)
    }

    fn insert(&mut self, id: u64, r: Rect, data: T) {
        match Self::span(&r) {
            Some((x0, y0, x1, y1)) => {
                for x in x0..=x1 {
                    for y in y0..=y1 {
                        self.cells.entry((x, y)).or_default().push((id, r, data.clone()));
                    }
                }
            }
            None => self.big.push((id, r, data)),
        }
    }

    fn remove(&mut self, r: Rect, id: u64) {
        match Self::span(&r) {
            Some((x0, y0, x1, y1)) => {
                for x in x0..=x1 {
                    for y in y0..=y1 {
                        if let Some(list) = self.cells.get_mut(&(x, y)) {
                            list.retain(|e| e.0 != id);
                        }
                    }
                }
            }
            None => self.big.retain(|e| e.0 != id),
        }
    }

    fn query(&self, q: Rect, out: &mut Vec<T>) {
        for e in &self.big {
            if touch(&e.1, &q) {
                out.push(e.2.clone());
            }
        }
        let (x0, y0, x1, y1) = (Self::cell(q.x0), Self::cell(q.y0), Self::cell(q.x1), Self::cell(q.y1));
        if !(Self::cells_over(&q) <= 4.0 * Self::MAX_CELLS as f64) {
            // A huge query: walk the boxes instead of the cells.
            let mut seen = std::collections::HashSet::new();
            for list in self.cells.values() {
                for e in list {
                    if touch(&e.1, &q) && seen.insert(e.0) {
                        out.push(e.2.clone());
                    }
                }
            }
            return;
        }
        for x in x0..=x1 {
            for y in y0..=y1 {
                let Some(list) = self.cells.get(&(x, y)) else { continue };
                for e in list {
                    if touch(&e.1, &q) && Self::cell(e.1.x0.max(q.x0)) == x && Self::cell(e.1.y0.max(q.y0)) == y {
                        out.push(e.2.clone());
                    }
                }
            }
        }
    }
}

/// Axis-aligned segments on lines `c = const`, each spanning `[lo, hi]` along the line: per
/// line, the segments by far end, and the longest segment's length.
#[derive(Clone, Debug)]
struct Lines<T> {
    map: std::collections::BTreeMap<i64, Line<T>>,
}

#[derive(Clone, Debug)]
struct Line<T> {
    segs: Segs<T>,
    longest: f64,
}

/// A line's segments by (far end, id): a sorted vector while they are few (most lines hold a
/// handful, where walking a vector beats a tree), a B-tree once there are many.
#[derive(Clone, Debug)]
enum Segs<T> {
    Few(Vec<((i64, u64), (Rect, T))>),
    Many(std::collections::BTreeMap<(i64, u64), (Rect, T)>),
}

impl<T> Segs<T> {
    const FEW: usize = 16;

    fn insert(&mut self, k: (i64, u64), v: (Rect, T)) {
        match self {
            Segs::Few(list) => {
                let at = list.partition_point(|e| e.0 < k);
                list.insert(at, (k, v));
                if list.len() > Self::FEW {
                    *self = Segs::Many(std::mem::take(list).into_iter().collect());
                }
            }
            Segs::Many(map) => {
                map.insert(k, v);
            }
        }
    }

    fn remove(&mut self, k: (i64, u64)) {
        match self {
            Segs::Few(list) => {
                if let Ok(at) = list.binary_search_by(|e| e.0.cmp(&k)) {
                    list.remove(at);
                }
            }
            Segs::Many(map) => {
                map.remove(&k);
            }
        }
    }

    /// The segments from far end `from` on, in order, until `stop` says so.
    fn walk_from(&self, from: (i64, u64), mut each: impl FnMut(i64, &(Rect, T)) -> bool) {
        match self {
            Segs::Few(list) => {
                for (k, v) in &list[list.partition_point(|e| e.0 < from)..] {
                    if !each(k.0, v) {
                        return;
                    }
                }
            }
            Segs::Many(map) => {
                for (k, v) in map.range(from..) {
                    if !each(k.0, v) {
                        return;
                    }
                }
            }
        }
    }
}

impl<T> Default for Lines<T> {
    fn default() -> Self {
        Lines { map: Default::default() }
    }
}

impl<T: Clone> Lines<T> {
    fn insert(&mut self, c: f64, lo: f64, hi: f64, id: u64, v: (Rect, T)) {
        let line = self.map.entry(key(c)).or_insert_with(|| Line { segs: Segs::Few(vec![]), longest: 0.0 });
        line.segs.insert((key(hi), id), v);
        line.longest = line.longest.max(hi - lo);
    }

    fn remove(&mut self, c: f64, hi: f64, id: u64) {
        if let Some(line) = self.map.get_mut(&key(c)) {
            line.segs.remove((key(hi), id));
        }
    }

    /// Segments on lines `c0 ≤ c ≤ c1` that overlap `[lo, hi]` along the line.
    fn query(&self, c0: f64, c1: f64, lo: f64, hi: f64, span: impl Fn(&Rect) -> (f64, f64), out: &mut Vec<T>) {
        let (c0, c1) = (key(c0), key(c1));
        if c0 > c1 {
            return;
        }
        for line in self.map.range(c0..=c1).map(|(_, l)| l) {
            let reach = key(hi + line.longest);
            line.segs.walk_from((key(lo), 0), |h, (r, d)| {
                if h > reach {
                    return false;
                }
                let (a, b) = span(r);
                if a <= hi && b >= lo {
                    out.push(d.clone());
                }
                true
            });
        }
    }
}

impl<T: Clone> SegIndex<T> {
    /// Store a box; returns the handle to remove it with.
    pub fn insert(&mut self, r: Rect, data: T) -> u64 {
        let id = self.next;
        self.next += 1;
        if r.height() == 0.0 {
            self.rows.insert(r.y0, r.x0, r.x1, id, (r, data));
        } else if r.width() == 0.0 {
            self.cols.insert(r.x0, r.y0, r.y1, id, (r, data));
        } else {
            self.other.insert(id, r, data);
        }
        id
    }

    pub fn remove(&mut self, r: Rect, id: u64)
    where
        T: PartialEq,
    {
        if r.height() == 0.0 {
            self.rows.remove(r.y0, r.x1, id);
        } else if r.width() == 0.0 {
            self.cols.remove(r.x0, r.y1, id);
        } else {
            self.other.remove(r, id);
        }
    }

    /// Data of every stored box that touches `q`.
    pub fn query(&self, q: Rect) -> Vec<T> {
        let mut out = vec![];
        self.rows.query(q.y0, q.y1, q.x0, q.x1, |r| (r.x0, r.x1), &mut out);
        self.cols.query(q.x0, q.x1, q.y0, q.y1, |r| (r.y0, r.y1), &mut out);
        self.other.query(q, &mut out);
        out
    }
}

#[cfg(test)]
mod index_tests {
    use super::*;

    #[test]
    fn finds_what_touches_and_forgets_what_is_removed() {
        let mut ix = SegIndex::default();
        let h = Rect::new(0.0, 5.0, 10.0, 5.0);
        let v = Rect::new(3.0, 0.0, 3.0, 10.0);
        let o = Rect::new(20.0, 20.0, 25.0, 30.0);
        let ih = ix.insert(h, 'h');
        ix.insert(v, 'v');
        ix.insert(o, 'o');
        let mut got = ix.query(Rect::new(2.0, 4.0, 4.0, 6.0));
        got.sort();
        assert_eq!(got, vec!['h', 'v'], "both lines cross the query");
        assert_eq!(ix.query(Rect::new(21.0, 21.0, 22.0, 22.0)), vec!['o'], "inside the general box");
        assert!(ix.query(Rect::new(11.0, 11.0, 12.0, 12.0)).is_empty(), "nothing there");
        ix.remove(h, ih);
        assert_eq!(ix.query(Rect::new(2.0, 4.0, 4.0, 6.0)), vec!['v'], "removed");
        // Many short pieces and one long segment on one line.
        let mut ix = SegIndex::default();
        for k in 0..100 {
            ix.insert(Rect::new(k as f64 * 3.0, 7.0, k as f64 * 3.0 + 1.0, 7.0), k);
        }
        ix.insert(Rect::new(-50.0, 7.0, 400.0, 7.0), 1000);
        let mut got = ix.query(Rect::new(30.5, 6.0, 36.2, 8.0));
        got.sort();
        assert_eq!(got, vec![10, 11, 12, 1000], "pieces at 30, 33, 36 and the long one");
    }

    #[test]
    fn slanted_boxes_are_found_once_each_as_by_testing_them_all() {
        // Boxes of every size (a few over more than the grid's cell limit), on and off cell
        // lines, some removed; queries small, large and huge: the grid answers as a brute force.
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = |m: f64| {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng % 1_000_000) as f64 / 1e6 * m
        };
        let mut ix = SegIndex::default();
        let mut live: Vec<(Rect, u64, usize)> = vec![];
        for k in 0..600 {
            let (x, y) = (next(400.0) - 100.0, next(300.0) - 50.0);
            let size = if k % 50 == 0 { 150.0 } else { 12.0 };
            // On a cell line now and then: corners at multiples of 8 mm.
            let (x, y) = if k % 7 == 0 { ((x / 8.0).round() * 8.0, (y / 8.0).round() * 8.0) } else { (x, y) };
            let r = Rect::new(x, y, x + 0.1 + next(size), y + 0.1 + next(size));
            let id = ix.insert(r, k);
            live.push((r, id, k));
        }
        for k in (0..600).step_by(5) {
            let (r, id, _) = live[k];
            ix.remove(r, id);
        }
        let live: Vec<(Rect, u64, usize)> =
            live.into_iter().enumerate().filter(|(i, _)| i % 5 != 0).map(|(_, e)| e).collect();
        // Boxes and queries as wide as the numbers go, or not finite: no overflow, nothing lost.
        let wide = Rect::new(-1e300, 10.0, 1e300, 11.0);
        let wide_id = ix.insert(wide, 9999);
        let mut got = ix.query(Rect::new(-1e308, -1e308, 1e308, 1e308));
        got.sort();
        assert!(
            got.contains(&9999) && got.len() == live.len() + 1,
            "a query over everything finds everything: {}",
            got.len()
        );
        assert_eq!(ix.query(Rect::new(0.0, 10.5, 1.0, 10.6)), vec![9999], "the wide box, from a small query");
        ix.remove(wide, wide_id);
        assert!(ix.query(Rect::new(f64::NAN, 0.0, 1.0, 1.0)).iter().all(|&k| k != 9999), "a NaN query does not panic");
        for q in 0..300 {
            let size = [0.0, 5.0, 40.0, 2000.0][q % 4];
            let (x, y) = (next(400.0) - 100.0, next(300.0) - 50.0);
            let qr = Rect::new(x, y, x + size, y + size * 0.7);
            let mut got = ix.query(qr);
            got.sort();
            let mut want: Vec<usize> = live.iter().filter(|(r, _, _)| touch(r, &qr)).map(|e| e.2).collect();
            want.sort();
            assert_eq!(got, want, "query {q} ({qr:?}): each box touching it, once");
        }
    }
}
