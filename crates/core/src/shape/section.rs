//! Horizontal cross-sections of a closed outline: its monotone pieces, the chords at a height
//! and the search for the first chord at least so long, used by the truncation. Sheet
//! coordinates in mm, y down (see [`super`]).

use super::*;

/// A line rising by less than this is horizontal (mm): only keeps the division for its t finite.
const FLAT_DY: f64 = 1e-300;

/// A piece of an outline segment on which y is monotone.
#[derive(Clone, Copy, Debug)]
pub(super) struct Piece {
    pub(super) seg: usize,
    pub(super) t0: f64,
    pub(super) t1: f64,
    /// End points (exact evaluations).
    pub(super) p0: Point,
    pub(super) p1: Point,
    /// End heights snapped to the outline's critical heights (equal: a horizontal piece).
    pub(super) y0: f64,
    pub(super) y1: f64,
}

impl Piece {
    pub(super) fn ymin(&self) -> f64 {
        self.y0.min(self.y1)
    }
    pub(super) fn ymax(&self) -> f64 {
        self.y0.max(self.y1)
    }
    pub(super) fn horizontal(&self) -> bool {
        self.y0 == self.y1
    }
}

/// The outline cut into y-monotone pieces, with its critical heights: the heights of the piece
/// ends (vertices and the points where dy/dt = 0). Between two consecutive critical heights the
/// set of pieces a horizontal line crosses does not change.
pub(super) struct Section {
    pub(super) segs: Vec<PathSeg>,
    pub(super) pieces: Vec<Piece>,
    pub(super) levels: Vec<f64>,
    /// The last quick chord search that found a height: (from, limit, length, height). The
    /// hinge rule asks the same question twice (how long a hinge a side gives, then where it
    /// is).
    last_found: std::cell::Cell<Option<[f64; 4]>>,
}

/// Parameters in (0, 1) where dy/dt = 0 (exact roots of the derivative's y component).
fn y_turns(seg: &PathSeg) -> Vec<f64> {
    let mut ts: Vec<f64> = match *seg {
        PathSeg::Line(_) => vec![],
        PathSeg::Quad(q) => {
            let den = q.p0.y - 2.0 * q.p1.y + q.p2.y;
            let t = (q.p0.y - q.p1.y) / den;
            if t.is_finite() { vec![t] } else { vec![] }
        }
        PathSeg::Cubic(c) => {
            let (d0, d1, d2) = (c.p1.y - c.p0.y, c.p2.y - c.p1.y, c.p3.y - c.p2.y);
            kurbo::common::solve_quadratic(d0, 2.0 * (d1 - d0), d0 - 2.0 * d1 + d2).into_iter().collect()
        }
    };
    ts.retain(|t| *t > geom::T_SAME && *t < 1.0 - geom::T_SAME);
    ts.sort_by(f64::total_cmp);
    ts
}

impl Section {
    pub(super) fn new(segs: Vec<PathSeg>) -> Section {
        let mut pieces = Vec::with_capacity(2 * segs.len());
        for (i, seg) in segs.iter().enumerate() {
            let mut ts = vec![0.0];
            ts.extend(y_turns(seg));
            ts.push(1.0);
            ts.dedup_by(|a, b| (*a - *b).abs() < geom::T_EXACT);
            for w in ts.windows(2) {
                let p0 = if w[0] == 0.0 { seg.start() } else { seg.eval(w[0]) };
                let p1 = if w[1] == 1.0 { seg.end() } else { seg.eval(w[1]) };
                pieces.push(Piece { seg: i, t0: w[0], t1: w[1], p0, p1, y0: p0.y, y1: p1.y });
            }
        }
        // Snap nearly equal heights to one critical height (the smallest of its cluster).
        let mut raw: Vec<(f64, usize, bool)> = Vec::with_capacity(2 * pieces.len());
        for (k, p) in pieces.iter().enumerate() {
            raw.push((p.y0, k, false));
            raw.push((p.y1, k, true));
        }
        raw.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut levels: Vec<f64> = vec![];
        let mut prev = f64::NEG_INFINITY;
        for &(y, k, end) in &raw {
            if levels.is_empty() || y - prev > Y_TOL {
                levels.push(y);
            }
            prev = y;
            let rep = levels.last().copied().unwrap_or(y);
            if let Some(p) = pieces.get_mut(k) {
                if end {
                    p.y1 = rep;
                } else {
                    p.y0 = rep;
                }
            }
        }
        Section { segs, pieces, levels, last_found: std::cell::Cell::new(None) }
    }

    pub(super) fn top(&self) -> f64 {
        self.levels.first().copied().unwrap_or(f64::NAN)
    }
    pub(super) fn bottom(&self) -> f64 {
        self.levels.last().copied().unwrap_or(f64::NAN)
    }

    /// `y` snapped to a critical height within [`Y_TOL`].
    pub(super) fn snap(&self, y: f64) -> f64 {
        let i = self.levels.partition_point(|l| *l < y);
        for j in [i.wrapping_sub(1), i] {
            if let Some(&l) = self.levels.get(j)
                && (l - y).abs() <= Y_TOL
            {
                return l;
            }
        }
        y
    }

    /// Parameter on the piece's segment where y equals `y` (within the piece's range).
    pub(super) fn t_at(&self, pc: &Piece, y: f64) -> f64 {
        self.t_near(pc, y, f64::NAN)
    }

    /// [`Section::t_at`] starting from parameter `guess` (a solution at a nearby height; NaN or
    /// outside the piece: start where the piece's chord reaches `y`).
    fn t_near(&self, pc: &Piece, y: f64, guess: f64) -> f64 {
        if y == pc.y0 {
            return pc.t0;
        }
        if y == pc.y1 {
            return pc.t1;
        }
        let Some(seg) = self.segs.get(pc.seg) else {
            return pc.t0;
        };
        if let PathSeg::Line(l) = seg {
            let dy = l.p1.y - l.p0.y;
            if dy.abs() < FLAT_DY {
                return pc.t0;
            }
            return ((y - l.p0.y) / dy).clamp(0.0, 1.0);
        }
        // Newton's method safeguarded by bisection on the monotone piece: y(t) is a polynomial
        // of degree 2 or 3, so Newton converges in a few steps; a step that would leave the
        // bracket (near a turning point at the piece's end, where dy/dt vanishes) bisects instead.
        let ys = match *seg {
            PathSeg::Quad(q) => [q.p0.y, q.p1.y, q.p1.y, q.p2.y],
            PathSeg::Cubic(c) => [c.p0.y, c.p1.y, c.p2.y, c.p3.y],
            PathSeg::Line(_) => return pc.t0,
        };
        let quad = matches!(seg, PathSeg::Quad(_));
        // y(t) − y and dy/dt in Bernstein form (the same evaluation as kurbo's).
        let f = |t: f64| {
            let mt = 1.0 - t;
            if quad {
                let v = mt * mt * ys[0] + 2.0 * mt * t * ys[1] + t * t * ys[3];
                (v - y, 2.0 * (mt * (ys[1] - ys[0]) + t * (ys[3] - ys[1])))
            } else {
                let v = mt * mt * mt * ys[0] + 3.0 * mt * t * (mt * ys[1] + t * ys[2]) + t * t * t * ys[3];
                let d = 3.0 * (mt * mt * (ys[1] - ys[0]) + 2.0 * mt * t * (ys[2] - ys[1]) + t * t * (ys[3] - ys[2]));
                (v - y, d)
            }
        };
        let increasing = pc.p1.y >= pc.p0.y;
        let (mut lo, mut hi) = (pc.t0, pc.t1);
        // Start where the chord of the piece reaches y.
        let span = pc.p1.y - pc.p0.y;
        let mut t = if guess > lo && guess < hi {
            guess
        } else if span.abs() > 0.0 {
            pc.t0 + (pc.t1 - pc.t0) * ((y - pc.p0.y) / span).clamp(0.0, 1.0)
        } else {
            0.5 * (lo + hi)
        };
        for _ in 0..200 {
            let (v, d) = f(t);
            if v == 0.0 {
                return t;
            }
            // Keep the root between lo and hi (y below the target on lo's side).
            if (v < 0.0) == increasing {
                lo = lo.max(t);
            } else {
                hi = hi.min(t);
            }
            let newton = t - v / d;
            let next = if newton.is_finite() && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if (next - t).abs() <= geom::NEWTON_ZERO || next <= lo || next >= hi {
                return next.clamp(lo, hi);
            }
            t = next;
        }
        t
    }

    pub(super) fn point_at(&self, pc: &Piece, y: f64) -> Point {
        self.point_near(pc, y, f64::NAN).0
    }

    /// [`Section::point_at`] starting from parameter `guess` (see [`Section::t_near`]), with the
    /// parameter found.
    fn point_near(&self, pc: &Piece, y: f64, guess: f64) -> (Point, f64) {
        let t = self.t_near(pc, y, guess);
        let p = if t == pc.t0 {
            pc.p0
        } else if t == pc.t1 {
            pc.p1
        } else {
            self.segs.get(pc.seg).map_or(pc.p0, |s| s.eval(t))
        };
        (p, t)
    }

    fn x_at(&self, pc: &Piece, y: f64) -> f64 {
        self.point_at(pc, y).x
    }

    /// The cross-section of the closed region at height `y`: the sorted, disjoint closed
    /// intervals of x with `(x, y)` inside or on the outline. At a critical height it is the union
    /// of the limits from just above and just below and of the horizontal pieces at that height
    /// (so the rectangle's top edge, the house's flat bottom and the W's valley count). `None` if
    /// the crossings do not pair up (not a closed outline).
    pub(super) fn section(&self, y: f64) -> Option<Vec<(f64, f64)>> {
        let y = self.snap(y);
        let mut ivs: Vec<(f64, f64)> = vec![];
        for side in [false, true] {
            let mut xs: Vec<f64> = self
                .pieces
                .iter()
                .filter(|p| !p.horizontal())
                .filter(|p| if side { p.ymin() <= y && y < p.ymax() } else { p.ymin() < y && y <= p.ymax() })
                .map(|p| self.x_at(p, y))
                .collect();
            if !xs.len().is_multiple_of(2) {
                return None;
            }
            xs.sort_by(f64::total_cmp);
            ivs.extend(xs.chunks_exact(2).map(|c| (c[0], c[1])));
        }
        for p in self.pieces.iter().filter(|p| p.horizontal() && p.y0 == y) {
            // A flat curve may bulge sideways beyond its ends: take its x extent.
            let (x0, x1) = match self.segs.get(p.seg) {
                Some(seg @ (PathSeg::Quad(_) | PathSeg::Cubic(_))) => {
                    let b = ParamCurveExtrema::bounding_box(&seg.subsegment(p.t0..p.t1));
                    (b.x0, b.x1)
                }
                _ => (p.p0.x.min(p.p1.x), p.p0.x.max(p.p1.x)),
            };
            ivs.push((x0, x1));
        }
        ivs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut merged: Vec<(f64, f64)> = vec![];
        for iv in ivs {
            match merged.last_mut() {
                Some(last) if iv.0 <= last.1 + Y_TOL => last.1 = last.1.max(iv.1),
                _ => merged.push(iv),
            }
        }
        Some(merged)
    }

    /// The single chord at `y`, if the cross-section is one interval.
    pub(super) fn chord(&self, y: f64) -> Option<(f64, f64)> {
        match self.section(y)?.as_slice() {
            [iv] => Some(*iv),
            _ => None,
        }
    }

    /// The highest (smallest) y in `[top, y_lim]` whose cross-section is a single interval at
    /// least `min_len` long. Exact: critical heights are tried as they are; between two of them
    /// the two crossing pieces are fixed, and the width is solved for `min_len` (linearly for
    /// lines, by bisection to 1e-12 mm for curves after a fine scan for the first height that is
    /// wide enough).
    pub(super) fn first_chord(&self, y_lim: f64, min_len: f64) -> Result<f64, ChordMiss> {
        self.first_chord_from(self.top(), y_lim, min_len)
    }

    /// [`Section::first_chord`] starting at `y_from` instead of the shape's top: the smallest y
    /// in `[y_from, y_lim]` whose cross-section is a single interval at least `min_len` long.
    fn first_chord_from(&self, y_from: f64, y_lim: f64, min_len: f64) -> Result<f64, ChordMiss> {
        // The quick search finds the same height; only a miss needs the full scan, for the
        // widest chord on the way.
        self.chord_search(y_from, y_lim, min_len, true).or_else(|_| self.chord_search(y_from, y_lim, min_len, false))
    }

    /// [`Section::first_chord_from`]; with `quick`, stretches between critical heights where the
    /// two crossing curves cannot be `min_len` apart (by the x extents of their control points
    /// over the stretch) are not scanned, which finds the same height but leaves the widest chord
    /// of a miss unknown.
    pub(super) fn chord_search(&self, y_from: f64, y_lim: f64, min_len: f64, quick: bool) -> Result<f64, ChordMiss> {
        if quick
            && let Some([a, b, c, y]) = self.last_found.get()
            && (a, b, c) == (y_from, y_lim, min_len)
        {
            return Ok(y);
        }
        let found = self.chord_search_in(y_from, y_lim, min_len, quick);
        if quick && let Ok(y) = found {
            self.last_found.set(Some([y_from, y_lim, min_len, y]));
        }
        found
    }

    /// [`Section::chord_search`] without its memory.
    fn chord_search_in(&self, y_from: f64, y_lim: f64, min_len: f64, quick: bool) -> Result<f64, ChordMiss> {
        let mut widest: Option<f64> = None;
        let mut note = |w: f64| widest = Some(widest.map_or(w, |x: f64| x.max(w)));
        let start = self.snap(y_from).max(self.top());
        let mut heights: Vec<f64> = vec![start];
        heights.extend(self.levels.iter().copied().filter(|l| *l > start));
        for (i, &c) in heights.iter().enumerate() {
            if c > y_lim {
                break;
            }
            if let Some((x0, x1)) = self.chord(c) {
                note(x1 - x0);
                if x1 - x0 >= min_len {
                    return Ok(c);
                }
            }
            let Some(&next) = heights.get(i + 1) else {
                break;
            };
            let hi = next.min(y_lim);
            if hi <= c {
                continue;
            }
            let hi_is_level = hi == next;
            let active: Vec<&Piece> =
                self.pieces.iter().filter(|p| !p.horizontal() && p.ymin() <= c && p.ymax() >= next).collect();
            let [a, b] = active.as_slice() else {
                continue;
            };
            let mid = 0.5 * (c + hi);
            let (left, right) = if self.x_at(a, mid) <= self.x_at(b, mid) { (*a, *b) } else { (*b, *a) };
            // Successive heights are close: start each solve from the last one's parameters.
            let last = std::cell::Cell::new((f64::NAN, f64::NAN));
            let width = |y: f64| {
                let (tl, tr) = last.get();
                let (pl, tl) = self.point_near(left, y, tl);
                let (pr, tr) = self.point_near(right, y, tr);
                last.set((tl, tr));
                pr.x - pl.x
            };
            let (wlo, whi) = (width(c), width(hi));
            note(whi);
            if wlo >= min_len {
                // Wide enough right below a critical height whose own section is not one chord:
                // the best is not attained; step the smallest safe amount inside.
                return Ok(c + EPS.min(0.5 * (hi - c)));
            }
            let lines = |p: &Piece| matches!(self.segs.get(p.seg), Some(PathSeg::Line(_)));
            let found = if lines(left) && lines(right) {
                // Both crossings move linearly with y, so does the width.
                (whi >= min_len).then(|| c + (min_len - wlo) / (whi - wlo) * (hi - c))
            } else if quick && self.at_most_apart(left, right, c, hi) < min_len - geom::LEN_ZERO {
                None
            } else {
                let n = (((hi - c) / 0.02).ceil() as usize).clamp(64, 8192);
                let (mut prev, mut wprev) = (c, wlo);
                let mut found = None;
                for k in 1..=n {
                    let y = if k == n { hi } else { c + (hi - c) * k as f64 / n as f64 };
                    let w = width(y);
                    note(w);
                    if w >= min_len {
                        found = Some(refine_crossing(
                            |y| width(y) - min_len,
                            (prev, wprev - min_len),
                            (y, w - min_len),
                            geom::T_EXACT,
                        ));
                        break;
                    }
                    (prev, wprev) = (y, w);
                }
                found
            };
            if let Some(y) = found
                && (y < hi || !hi_is_level)
            {
                return Ok(y.min(hi));
            }
        }
        Err(ChordMiss { widest })
    }
}

impl Section {
    /// An upper bound of the width between the `left` and `right` pieces over heights `[c, hi]`:
    /// the x extents of the control points of the two pieces cut to that range.
    fn at_most_apart(&self, left: &Piece, right: &Piece, c: f64, hi: f64) -> f64 {
        let extent = |pc: &Piece| -> Option<(f64, f64)> {
            let seg = self.segs.get(pc.seg)?;
            let (ta, tb) = (self.t_at(pc, c), self.t_at(pc, hi));
            let sub = seg.subsegment(ta.min(tb)..ta.max(tb));
            let xs: &[f64] = &match sub {
                PathSeg::Line(l) => [l.p0.x, l.p1.x, l.p1.x, l.p1.x],
                PathSeg::Quad(q) => [q.p0.x, q.p1.x, q.p2.x, q.p2.x],
                PathSeg::Cubic(k) => [k.p0.x, k.p1.x, k.p2.x, k.p3.x],
            };
            Some((
                xs.iter().copied().fold(f64::INFINITY, f64::min),
                xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ))
        };
        match (extent(left), extent(right)) {
            (Some((l0, _)), Some((_, r1))) => r1 - l0,
            _ => f64::INFINITY,
        }
    }
}

/// The crossing of `f` from negative to non-negative between `lo` and `up` (`f(lo) < 0 ≤ f(up)`,
/// values given), to within `tol`: the returned height has `f ≥ 0` and lies at most `tol` past a
/// height where `f < 0`. Regula falsi with the Illinois modification (superlinear on smooth `f`, and
/// both ends of the bracket move), falling back to bisection whenever two steps did not halve the
/// bracket; 200 steps at most.
fn refine_crossing(
    f: impl Fn(f64) -> f64,
    (mut lo, mut flo): (f64, f64),
    (mut up, mut fup): (f64, f64),
    tol: f64,
) -> f64 {
    // Which end moved last (-1 lo, +1 up), and the bracket width two steps ago.
    let mut side = 0;
    let mut widths = [up - lo; 2];
    for step in 0..200 {
        if up - lo <= tol {
            break;
        }
        let falsi = lo + (up - lo) * (flo / (flo - fup));
        let bisect = step >= 2 && up - lo > 0.5 * widths[step % 2];
        widths[step % 2] = up - lo;
        let m = if !bisect && falsi > lo && falsi < up { falsi } else { 0.5 * (lo + up) };
        if m <= lo || m >= up {
            break;
        }
        let fm = f(m);
        if fm >= 0.0 {
            (up, fup) = (m, fm);
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        } else {
            (lo, flo) = (m, fm);
            if side == -1 {
                fup *= 0.5;
            }
            side = -1;
        }
    }
    up
}

/// Why no chord was found: the widest single chord seen on the way (`None`: the outline never
/// crossed a line just twice).
pub(super) struct ChordMiss {
    pub(super) widest: Option<f64>,
}
