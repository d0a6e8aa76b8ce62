//! Bézier path simplification: kurbo's `simplify_bezpath` (default options, subdivision) with
//! the same results and less work.
//!
//! The algorithm and every computation that decides the result are kurbo 0.13's
//! (`kurbo::simplify` and `kurbo::fit`, © 2018 Raph Levien and the kurbo authors, MIT or
//! Apache-2.0), transcribed so that two pieces of work could be left out:
//!
//! - A candidate cubic is measured only as far as it could still win: kurbo measures each
//!   candidate's error against 20 samples, stopping early only past the tolerance, and then keeps
//!   the candidate with the least (penalised) error. Here the measure also stops as soon as the
//!   error so far, penalised, reaches that of the best candidate yet (a candidate is kept only
//!   when it is strictly better), so the same candidate is kept with the same error. This part
//!   changes nothing.
//! - In the arc-length measure (curves whose tangent turns fast), kurbo's inverse arc length
//!   measures the whole cubic again for each of the 20 samples and brackets the parameter to
//!   `1e-9 / length`; here it walks from sample to sample by Newton's method to 1e-12 (kurbo's
//!   method is the fallback). The parameters differ from kurbo's by less than kurbo's own
//!   tolerance, so a measured error differs by about 1e-9 mm: a different choice needs a
//!   candidate's error within that of the tolerance or of another candidate's, and is then
//!   another fit kurbo's rule accepts (within the tolerance of the source).
//!
//! `simplifies_exactly_as_kurbo_does` checks the output against kurbo's, element for element,
//! on the benchmark strokes and 120 random ones at three tolerances: all the same.

use kurbo::common::{factor_quartic_inner, solve_cubic, solve_itp, solve_quadratic};
use kurbo::simplify::SimplifyBezPath;
use kurbo::{
    Affine, BezPath, CubicBez, Line, ParamCurve, ParamCurveArclen, ParamCurveDeriv, ParamCurveFit, ParamCurveNearest,
    PathEl, PathSeg, Point, QuadBez, Vec2,
};
use std::ops::Range;

/// `kurbo::simplify::simplify_bezpath(path, accuracy, &Default::default())`, bit for bit.
pub fn simplify_bezpath(path: impl IntoIterator<Item = PathEl>, accuracy: f64) -> BezPath {
    // kurbo's SimplifyOptions::default(): angle threshold 1e-3, subdivision.
    const ANGLE_THRESH: f64 = 1e-3;
    let mut last_pt = None;
    let mut last_seg: Option<PathSeg> = None;
    let mut state = State::default();
    for el in path {
        let mut this_seg = None;
        match el {
            PathEl::MoveTo(p) => {
                state.flush(accuracy);
                state.needs_moveto = true;
                last_pt = Some(p);
            }
            PathEl::LineTo(p) => {
                let last = last_pt.unwrap();
                if last == p {
                    continue;
                }
                this_seg = Some(PathSeg::Line(Line::new(last, p)));
            }
            PathEl::QuadTo(p1, p2) => {
                let last = last_pt.unwrap();
                if last == p1 && last == p2 {
                    continue;
                }
                this_seg = Some(PathSeg::Quad(QuadBez::new(last, p1, p2)));
            }
            PathEl::CurveTo(p1, p2, p3) => {
                let last = last_pt.unwrap();
                if last == p1 && last == p2 && last == p3 {
                    continue;
                }
                this_seg = Some(PathSeg::Cubic(CubicBez::new(last, p1, p2, p3)));
            }
            PathEl::ClosePath => {
                state.flush(accuracy);
                state.result.close_path();
                state.needs_moveto = true;
                last_seg = None;
                continue;
            }
        }
        if let Some(seg) = this_seg {
            if let Some(last) = last_seg {
                let last_tan = tangents(&last).1;
                let this_tan = tangents(&seg).0;
                if last_tan.cross(this_tan).abs() > last_tan.dot(this_tan).abs() * ANGLE_THRESH {
                    state.flush(accuracy);
                }
            }
            last_pt = Some(seg.end());
            state.add_seg(seg);
        }
        last_seg = this_seg;
    }
    state.flush(accuracy);
    state.result
}

/// kurbo's (crate-private) `PathSeg::tangents`: end tangents, robust to degenerate control points.
fn tangents(seg: &PathSeg) -> (Vec2, Vec2) {
    /// A control vector shorter than this (mm) is degenerate: the next one gives the tangent (kurbo's value).
    const EPS: f64 = 1e-12;
    match seg {
        PathSeg::Line(l) => {
            let d = l.p1 - l.p0;
            (d, d)
        }
        PathSeg::Quad(q) => {
            let d01 = q.p1 - q.p0;
            let d0 = if d01.hypot2() > EPS { d01 } else { q.p2 - q.p0 };
            let d12 = q.p2 - q.p1;
            let d1 = if d12.hypot2() > EPS { d12 } else { q.p2 - q.p0 };
            (d0, d1)
        }
        PathSeg::Cubic(c) => {
            let d01 = c.p1 - c.p0;
            let d0 = if d01.hypot2() > EPS {
                d01
            } else {
                let d02 = c.p2 - c.p0;
                if d02.hypot2() > EPS { d02 } else { c.p3 - c.p0 }
            };
            let d23 = c.p3 - c.p2;
            let d1 = if d23.hypot2() > EPS {
                d23
            } else {
                let d13 = c.p3 - c.p1;
                if d13.hypot2() > EPS { d13 } else { c.p3 - c.p0 }
            };
            (d0, d1)
        }
    }
}

#[derive(Default)]
struct State {
    queue: BezPath,
    result: BezPath,
    needs_moveto: bool,
}

impl State {
    fn add_seg(&mut self, seg: PathSeg) {
        if self.queue.is_empty() {
            self.queue.move_to(seg.start());
        }
        match seg {
            PathSeg::Line(l) => self.queue.line_to(l.p1),
            PathSeg::Quad(q) => self.queue.quad_to(q.p1, q.p2),
            PathSeg::Cubic(c) => self.queue.curve_to(c.p1, c.p2, c.p3),
        }
    }

    fn flush(&mut self, accuracy: f64) {
        if self.queue.is_empty() {
            return;
        }
        if self.queue.elements().len() == 2 {
            // One segment: nothing to simplify.
            self.result.extend(self.queue.iter().skip(!self.needs_moveto as usize));
        } else {
            let s = SimplifyBezPath::new(&self.queue);
            let mut b = BezPath::new();
            fit_rec(&s, 0.0..1.0, accuracy, &mut b);
            self.result.extend(b.iter().skip(!self.needs_moveto as usize));
        }
        self.needs_moveto = false;
        self.queue.truncate(0);
    }
}

/// kurbo's `fit_to_bezpath_rec` (the source never reports a cusp).
fn fit_rec(source: &SimplifyBezPath, range: Range<f64>, accuracy: f64, path: &mut BezPath) {
    let (start, end) = (range.start, range.end);
    let start_p = ParamCurveFit::sample_pt_tangent(source, start, 1.0).p;
    let end_p = ParamCurveFit::sample_pt_tangent(source, end, -1.0).p;
    if start_p.distance_squared(end_p) <= accuracy * accuracy
        && let Some(c) = try_fit_line(source, accuracy, range.clone(), start_p, end_p)
    {
        if path.is_empty() {
            path.move_to(c.p0);
        }
        path.curve_to(c.p1, c.p2, c.p3);
        return;
    }
    if let Some(c) = fit_to_cubic(source, start..end, accuracy) {
        if path.is_empty() {
            path.move_to(c.p0);
        }
        path.curve_to(c.p1, c.p2, c.p3);
        return;
    }
    let t = 0.5 * (start + end);
    if t == start || t == end {
        // Infinite recursion: a line.
        let p1 = start_p.lerp(end_p, 1.0 / 3.0);
        let p2 = end_p.lerp(start_p, 1.0 / 3.0);
        if path.is_empty() {
            path.move_to(start_p);
        }
        path.curve_to(p1, p2, end_p);
        return;
    }
    fit_rec(source, start..t, accuracy, path);
    fit_rec(source, t..end, accuracy, path);
}

const N_SAMPLE: usize = 20;

/// kurbo's `CurveDist`.
struct CurveDist {
    /// Each sample's point and tangent (kurbo's `CurveFitSample`s).
    samples: [(Point, Vec2); N_SAMPLE],
    arcparams: Option<[f64; N_SAMPLE]>,
    range: Range<f64>,
    /// Potentially extreme curvature variation: measure by arc length.
    spicy: bool,
}

/// kurbo's `CurveFitSample::intersect`: parameters on `c` where the ray through the sample,
/// orthogonal to its tangent, meets it.
fn intersect(&(p, tangent): &(Point, Vec2), c: CubicBez) -> impl Iterator<Item = f64> {
    let p1 = 3.0 * (c.p1 - c.p0);
    let p2 = 3.0 * c.p2.to_vec2() - 6.0 * c.p1.to_vec2() + 3.0 * c.p0.to_vec2();
    let p3 = (c.p3 - c.p0) - 3.0 * (c.p2 - c.p1);
    let c0 = (c.p0 - p).dot(tangent);
    let c1 = p1.dot(tangent);
    let c2 = p2.dot(tangent);
    let c3 = p3.dot(tangent);
    solve_cubic(c0, c1, c2, c3).into_iter().filter(|t| (0.0..=1.0).contains(t))
}

impl CurveDist {
    fn from_curve(source: &SimplifyBezPath, range: Range<f64>) -> Self {
        let step = (range.end - range.start) * (1.0 / (N_SAMPLE + 1) as f64);
        let mut last_tan = None;
        let mut spicy = false;
        const SPICY_THRESH: f64 = 0.2;
        let mut samples = [(Point::ZERO, Vec2::ZERO); N_SAMPLE];
        for i in 0..N_SAMPLE + 2 {
            let sample = ParamCurveFit::sample_pt_tangent(source, range.start + i as f64 * step, 1.0);
            if let Some(last_tan) = last_tan {
                let cross = sample.tangent.cross(last_tan);
                let dot = sample.tangent.dot(last_tan);
                if cross.abs() > SPICY_THRESH * dot.abs() {
                    spicy = true;
                }
            }
            last_tan = Some(sample.tangent);
            if i > 0 && i < N_SAMPLE + 1 {
                samples[i - 1] = (sample.p, sample.tangent);
            }
        }
        CurveDist { samples, arcparams: None, range, spicy }
    }

    fn compute_arc_params(&mut self, source: &SimplifyBezPath) -> [f64; N_SAMPLE] {
        const N_SUBSAMPLE: usize = 10;
        let (start, end) = (self.range.start, self.range.end);
        let dt = (end - start) * (1.0 / ((N_SAMPLE + 1) * N_SUBSAMPLE) as f64);
        let mut arclen = 0.0;
        let mut params = [0.0; N_SAMPLE];
        for i in 0..N_SAMPLE + 1 {
            for j in 0..N_SUBSAMPLE {
                let t = start + dt * ((i * N_SUBSAMPLE + j) as f64 + 0.5);
                let (_, deriv) = ParamCurveFit::sample_pt_deriv(source, t);
                arclen += deriv.hypot();
            }
            if let Some(p) = params.get_mut(i) {
                *p = arclen;
            }
        }
        let arclen_inv = arclen.recip();
        for x in &mut params {
            *x *= arclen_inv;
        }
        params
    }

    /// kurbo's `eval_arc`, also giving up once the error cannot be kept ([`Keep`]).
    fn eval_arc(&self, arcparams: &[f64; N_SAMPLE], c: CubicBez, keep: Keep) -> Option<f64> {
        /// Accuracy of the cubic's arc length (mm), as kurbo's `eval_arc` asks.
        const EPS: f64 = 1e-9;
        let c_arclen = c.arclen(EPS);
        let mut max_err2 = 0.0;
        let mut walk = ArcWalk { t: 0.0, arc: 0.0 };
        for (sample, s) in self.samples.iter().zip(arcparams) {
            let t = walk.inv_arclen(&c, c_arclen * s, c_arclen, EPS);
            let err = sample.0.distance_squared(c.eval(t));
            max_err2 = err.max(max_err2);
            if keep.hopeless(max_err2) {
                return None;
            }
        }
        Some(max_err2)
    }

    /// kurbo's `eval_ray`, also giving up once the error cannot be kept ([`Keep`]).
    fn eval_ray(&self, c: CubicBez, keep: Keep) -> Option<f64> {
        let acc2 = keep.acc2;
        let mut max_err2 = 0.0;
        for sample in &self.samples {
            let mut best = acc2 + 1.0;
            for t in intersect(sample, c) {
                let err = sample.0.distance_squared(c.eval(t));
                best = best.min(err);
            }
            max_err2 = best.max(max_err2);
            if keep.hopeless(max_err2) {
                return None;
            }
        }
        Some(max_err2)
    }

    /// kurbo's `eval_dist`: `None` when the error exceeds the tolerance, and here also when
    /// it cannot be kept ([`Keep`]).
    fn eval_dist(&mut self, source: &SimplifyBezPath, c: CubicBez, keep: Keep) -> Option<f64> {
        if !self.spicy {
            return self.eval_ray(c, keep);
        }
        // The ray distance is only a filter here: it must pass the tolerance alone.
        self.eval_ray(c, Keep { acc2: keep.acc2, scale: 0.0, limit: f64::INFINITY })?;
        let params = match self.arcparams {
            Some(p) => p,
            None => {
                let p = self.compute_arc_params(source);
                self.arcparams = Some(p);
                p
            }
        };
        self.eval_arc(&params, c, keep)
    }
}

/// When a candidate's error can no longer be kept: kurbo's measure gives up past the tolerance
/// `acc2`; a candidate is kept only when its error times `scale` (the penalty) is below `limit`
/// (the tolerance, or the best candidate's penalised error). The error only grows as more
/// samples are measured and rounding is monotonic, so once `err · scale ≥ limit` it is lost.
#[derive(Clone, Copy)]
struct Keep {
    acc2: f64,
    scale: f64,
    limit: f64,
}

impl Keep {
    fn hopeless(self, err2: f64) -> bool {
        err2 > self.acc2 || err2 * self.scale >= self.limit
    }
}

/// The inverse arc length at increasing lengths along one cubic, each found by Newton's method
/// from the previous one (kurbo's bracketing root finder measures the cubic from its start some
/// 30 times for each). It stops within 1e-12 of the parameter, closer than kurbo's, whose
/// tolerance is `accuracy / total_arclen`; where Newton's method does not settle, kurbo's
/// method answers.
struct ArcWalk {
    /// The last parameter found and the arc length up to it.
    t: f64,
    arc: f64,
}

/// A cubic moving slower than this (mm per unit t) has no Newton step: kurbo's method answers.
const SPEED_ZERO: f64 = 1e-9;
/// Accuracy of the arc lengths of the walk's Newton steps (mm), under the 1e-12 it stops at.
const ARC_ACC: f64 = 1e-13;
/// A Newton step shorter than this (t) has settled.
const STEP_DONE: f64 = 1e-12;

impl ArcWalk {
    fn inv_arclen(&mut self, c: &CubicBez, arclen: f64, total_arclen: f64, accuracy: f64) -> f64 {
        if arclen <= 0.0 {
            return 0.0;
        }
        if arclen >= total_arclen {
            return 1.0;
        }
        if arclen < self.arc {
            *self = ArcWalk { t: 0.0, arc: 0.0 };
        }
        let d = c.deriv();
        let speed = |t: f64| d.eval(t).to_vec2().hypot();
        let (t0, a0) = (self.t, self.arc);
        let mut t = t0;
        let mut arc = a0;
        for _ in 0..16 {
            let v = speed(t);
            if !(v > SPEED_ZERO) {
                break;
            }
            let next = (t - (arc - arclen) / v).clamp(t0, 1.0);
            let step = next - t;
            t = next;
            arc = if t > t0 { a0 + c.subsegment(t0..t).arclen(ARC_ACC) } else { a0 };
            if step.abs() < STEP_DONE {
                self.t = t;
                self.arc = arc;
                return t;
            }
        }
        inv_arclen(c, arclen, total_arclen, accuracy)
    }
}

/// kurbo's default `ParamCurveArclen::inv_arclen` for a cubic whose arc length at `accuracy`,
/// `total_arclen`, the caller has measured already (kurbo measures it again on every call).
fn inv_arclen(c: &CubicBez, arclen: f64, total_arclen: f64, accuracy: f64) -> f64 {
    if arclen <= 0.0 {
        return 0.0;
    }
    if arclen >= total_arclen {
        return 1.0;
    }
    let mut t_last = 0.0;
    let mut arclen_last = 0.0;
    let epsilon = accuracy / total_arclen;
    let n = 1.0 - epsilon.log2().ceil().min(0.0);
    let inner_accuracy = accuracy / n;
    let f = |t: f64| {
        let (range, dir) = if t > t_last { (t_last..t, 1.0) } else { (t..t_last, -1.0) };
        let arc = c.subsegment(range).arclen(inner_accuracy);
        arclen_last += arc * dir;
        t_last = t;
        arclen_last - arclen
    };
    solve_itp(f, 0.0, 1.0, epsilon, 1, 0.2, -arclen, total_arclen - arclen)
}

/// As in kurbo: a penalty on long control arms.
const D_PENALTY_ELBOW: f64 = 0.65;
const D_PENALTY_SLOPE: f64 = 2.0;

/// kurbo's `try_fit_line` (the error is not needed).
fn try_fit_line(
    source: &SimplifyBezPath,
    accuracy: f64,
    range: Range<f64>,
    start: Point,
    end: Point,
) -> Option<CubicBez> {
    let acc2 = accuracy * accuracy;
    let chord_l = Line::new(start, end);
    const SHORT_N: usize = 7;
    let dt = (range.end - range.start) / (SHORT_N + 1) as f64;
    for i in 0..SHORT_N {
        let t = range.start + (i + 1) as f64 * dt;
        let p = ParamCurveFit::sample_pt_deriv(source, t).0;
        let err2 = chord_l.nearest(p, accuracy).distance_sq;
        if err2 > acc2 {
            return None;
        }
    }
    let p1 = start.lerp(end, 1.0 / 3.0);
    let p2 = end.lerp(start, 1.0 / 3.0);
    Some(CubicBez::new(start, p1, p2, end))
}

/// kurbo's `fit_to_cubic`: the cubic of least penalised error within `accuracy`, if any.
fn fit_to_cubic(source: &SimplifyBezPath, range: Range<f64>, accuracy: f64) -> Option<CubicBez> {
    let start = ParamCurveFit::sample_pt_tangent(source, range.start, 1.0);
    let end = ParamCurveFit::sample_pt_tangent(source, range.end, -1.0);
    let d = end.p - start.p;
    let chord2 = d.hypot2();
    let acc2 = accuracy * accuracy;
    if chord2 <= acc2 {
        return try_fit_line(source, accuracy, range, start.p, end.p);
    }
    let th = d.atan2();
    fn mod_2pi(th: f64) -> f64 {
        let th_scaled = th * std::f64::consts::FRAC_1_PI * 0.5;
        std::f64::consts::PI * 2.0 * (th_scaled - th_scaled.round())
    }
    let th0 = mod_2pi(start.tangent.atan2() - th);
    let th1 = mod_2pi(th - end.tangent.atan2());

    let (mut area, mut x, mut y) = ParamCurveFit::moment_integrals(source, range.clone());
    let (x0, y0) = (start.p.x, start.p.y);
    let (dx, dy) = (d.x, d.y);
    area -= dx * (y0 + 0.5 * dy);
    let dy_3 = dy * (1. / 3.);
    x -= dx * (x0 * y0 + 0.5 * (x0 * dy + y0 * dx) + dy_3 * dx);
    y -= dx * (y0 * y0 + y0 * dy + dy_3 * dy);
    x -= x0 * area;
    y = 0.5 * y - y0 * area;
    let moment = d.x * x + d.y * y;
    let chord2_inv = chord2.recip();
    let unit_area = area * chord2_inv;
    let mx = moment * chord2_inv.powi(2);
    let chord = chord2.sqrt();
    let aff = Affine::translate(start.p.to_vec2()) * Affine::rotate(th) * Affine::scale(chord);
    let mut curve_dist = CurveDist::from_curve(source, range);
    let mut best: Option<(CubicBez, f64)> = None;
    let (cands, n) = cubic_fit(th0, th1, unit_area, mx);
    for &(cand, d0, d1) in &cands[..n] {
        let c = aff * cand;
        fn scale_f(d: f64) -> f64 {
            1.0 + (d - D_PENALTY_ELBOW).max(0.0) * D_PENALTY_SLOPE
        }
        let scale = scale_f(d0).max(scale_f(d1)).powi(2);
        // kurbo keeps the candidate when err2 · scale < acc2 and < the best so far; an error
        // whose penalised value reaches that limit cannot be kept, so its measure may stop there.
        let limit = best.map_or(acc2, |(_, b)| b.min(acc2));
        if let Some(err2) = curve_dist.eval_dist(source, c, Keep { acc2, scale, limit }) {
            let err2 = err2 * scale;
            if err2 < acc2 && best.is_none_or(|(_, b)| err2 < b) {
                best = Some((c, err2));
            }
        }
    }
    best.map(|(c, _)| c)
}

/// kurbo's `cubic_fit`: curves of unit chord matching the end angles, area and moment.
fn cubic_fit(th0: f64, th1: f64, area: f64, mx: f64) -> ([(CubicBez, f64, f64); 4], usize) {
    let mut out = [(CubicBez::new((0., 0.), (0., 0.), (0., 0.), (0., 0.)), 0.0, 0.0); 4];
    let (s0, c0) = th0.sin_cos();
    let (s1, c1) = th1.sin_cos();
    let a4 = -9. * c0 * (((2. * s1 * c1 * c0 + s0 * (2. * c1 * c1 - 1.)) * c0 - 2. * s1 * c1) * c0 - c1 * c1 * s0);
    let a3 = 12.
        * ((((c1 * (30. * area * c1 - s1) - 15. * area) * c0 + 2. * s0 - c1 * s0 * (c1 + 30. * area * s1)) * c0
            + c1 * (s1 - 15. * area * c1))
            * c0
            - s0 * c1 * c1);
    let a2 = 12.
        * ((((70. * mx + 15. * area) * s1 * s1 + c1 * (9. * s1 - 70. * c1 * mx - 5. * c1 * area)) * c0
            - 5. * s0 * s1 * (3. * s1 - 4. * c1 * (7. * mx + area)))
            * c0
            - c1 * (9. * s1 - 70. * c1 * mx - 5. * c1 * area));
    let a1 = 16.
        * (((12. * s0 - 5. * c0 * (42. * mx - 17. * area)) * s1
            - 70. * c1 * (3. * mx - area) * s0
            - 75. * c0 * c1 * area * area)
            * s1
            - 75. * c1 * c1 * area * area * s0);
    let a0 = 80. * s1 * (42. * s1 * mx - 25. * area * (s1 - c1 * area));
    let mut roots = [0.0f64; 4];
    let mut nr = 0;
    let mut push = |r: f64| {
        if nr < 4 {
            roots[nr] = r;
            nr += 1;
        }
    };
    /// A leading coefficient below this makes the quartic a cubic (kurbo's value).
    const EPS: f64 = 1e-12;
    if a4.abs() > EPS {
        let a = a3 / a4;
        let b = a2 / a4;
        let c = a1 / a4;
        let d = a0 / a4;
        if let Some(quads) = factor_quartic_inner(a, b, c, d, false) {
            for (qc1, qc0) in quads {
                let qroots = solve_quadratic(qc0, qc1, 1.0);
                if qroots.is_empty() {
                    // The real part of a pair of complex roots.
                    push(-0.5 * qc1);
                } else {
                    qroots.into_iter().for_each(&mut push);
                }
            }
        }
    } else if a3.abs() > EPS {
        solve_cubic(a0, a1, a2, a3).into_iter().for_each(&mut push);
    } else if a2.abs() > EPS || a1.abs() > EPS || a0.abs() > EPS {
        solve_quadratic(a0, a1, a2).into_iter().for_each(&mut push);
    } else {
        out[0] = (CubicBez::new((0.0, 0.0), (1. / 3., 0.0), (2. / 3., 0.0), (1., 0.0)), 1f64 / 3., 1f64 / 3.);
        return (out, 1);
    }
    let s01 = s0 * c1 + s1 * c0;
    let mut n = 0;
    for &d0 in &roots[..nr] {
        let (d0, d1) = if d0 > 0.0 {
            let d1 = (d0 * s0 - area * (10. / 3.)) / (0.5 * d0 * s01 - s1);
            if d1 > 0.0 { (d0, d1) } else { (s1 / s01, 0.0) }
        } else {
            (0.0, s0 / s01)
        };
        if d0 >= 0.0 && d1 >= 0.0 {
            out[n] = (CubicBez::new((0.0, 0.0), (d0 * c0, d0 * s0), (1.0 - d1 * c1, d1 * s1), (1.0, 0.0)), d0, d1);
            n += 1;
        }
    }
    (out, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strokes() -> Vec<Vec<Point>> {
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut out = vec![];
        // The benchmark's wobbly ellipses, then random wobbly loops, spirals and scribbles.
        let d = crate::testing::mixed(8);
        for f in &d.features {
            if let crate::design::FeatureSpec::Freeform { points } = f {
                out.push(points.iter().map(|p| Point::new(p[0], p[1])).collect());
            }
        }
        for k in 0..120 {
            let n = 20 + (rnd() * 300.0) as usize;
            let (rx, ry) = (2.0 + rnd() * 40.0, 2.0 + rnd() * 40.0);
            let (w, amp, turns) = (1.0 + (rnd() * 9.0).floor(), rnd() * 0.4, if k % 5 == 0 { 2.0 } else { 1.0 });
            let noise = if k % 3 == 0 { rnd() * 0.5 } else { 0.0 };
            let pts = (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * turns * i as f64 / n as f64;
                    let r = 1.0 + amp * (w * a).sin();
                    Point::new(50.0 + rx * r * a.cos() + noise * rnd(), 50.0 + ry * r * a.sin() + noise * rnd())
                })
                .collect();
            out.push(pts);
        }
        out
    }

    #[test]
    fn simplifies_exactly_as_kurbo_does() {
        let mut segs = 0;
        for (k, pts) in strokes().iter().enumerate() {
            let pts = crate::shape::thin_samples(pts, crate::sketch::SAMPLE_SPACING);
            let Some(spline) = crate::shape::catmull_rom_closed(&pts, 0.5) else { continue };
            for tol in [crate::sketch::SIMPLIFY_TOL, 0.005, 0.1] {
                let want =
                    kurbo::simplify::simplify_bezpath(spline.elements().iter().copied(), tol, &Default::default());
                let got = simplify_bezpath(spline.elements().iter().copied(), tol);
                assert_eq!(got.elements(), want.elements(), "stroke {k} at tolerance {tol}: the same path as kurbo's");
                segs += got.segments().count();
            }
        }
        assert!(segs > 3000, "the strokes were refitted into many cubics: {segs}");
    }

    #[test]
    fn simplifies_lines_and_corners_as_kurbo_does() {
        let mut p = BezPath::new();
        p.move_to((0., 0.));
        p.line_to((10., 0.));
        p.line_to((10., 0.));
        p.quad_to((15., 5.), (10., 10.));
        p.curve_to((5., 12.), (2., 8.), (0., 10.));
        p.close_path();
        p.move_to((20., 20.));
        p.curve_to((25., 20.), (30., 25.), (30., 30.));
        for tol in [0.01, 0.5, 3.0] {
            let want = kurbo::simplify::simplify_bezpath(p.elements().iter().copied(), tol, &Default::default());
            assert_eq!(
                simplify_bezpath(p.elements().iter().copied(), tol).elements(),
                want.elements(),
                "tolerance {tol}"
            );
        }
    }
}
