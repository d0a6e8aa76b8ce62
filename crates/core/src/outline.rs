//! A feature's outline from what was drawn: the closed polygon through tapped points
//! ([`polygon_path`]) and the smoothed, refitted and repaired spline of a freehand stroke
//! ([`freeform_path`]), with the drawing and fit tolerances they keep (mm) and the fitting of a
//! design's strokes ahead of the solver (`Outlines`). Sheet coordinates in mm, y down. The
//! sketch ([`crate::sketch`], which re-exports all of it) places the outlines as features.

use crate::design::{Design, FeatureSpec};
use crate::geom::{EPS, MIN_EDGE};
use crate::shape;
use kurbo::{BezPath, Point, Rect, Shape};
use std::fmt;

/// Why tapped points or a stroke's samples make no outline ([`polygon_path`],
/// [`freeform_path`]). `Display` gives the words a designer reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutlineError {
    /// Fewer than 3 distinct points (`n`).
    TooFewPoints {
        n: usize,
    },
    /// The polygon's points lie (nearly) on one line.
    Collinear,
    PolygonCrossesItself,
    /// Fewer than 3 usable samples (`n`).
    StrokeTooShort {
        n: usize,
    },
    NotSmoothed,
    EnclosesNoPaper,
    StrokeCrossesItself,
}

impl fmt::Display for OutlineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutlineError::TooFewPoints { n } => {
                write!(f, "a polygon needs at least 3 distinct points, this one has {n}")
            }
            OutlineError::Collinear => {
                f.write_str("the polygon's points lie (nearly) on one line: it encloses no paper")
            }
            OutlineError::PolygonCrossesItself => f.write_str("the polygon's outline crosses itself beyond repair"),
            OutlineError::StrokeTooShort { n } => {
                write!(f, "the stroke is too short: {n} usable samples, at least 3 are needed")
            }
            OutlineError::NotSmoothed => f.write_str("the stroke could not be smoothed"),
            OutlineError::EnclosesNoPaper => f.write_str("the stroke encloses no paper"),
            OutlineError::StrokeCrossesItself => f.write_str("the stroke crosses itself beyond repair"),
        }
    }
}

impl std::error::Error for OutlineError {}

/// Spacing below which freeform samples are dropped (mm): about 2 px on a phone, so samples end
/// up spaced by drawing speed.
pub const SAMPLE_SPACING: f64 = 0.5;

/// How far the refitted outline of a freeform stroke may stray from its spline (mm) when the
/// stroke has no tremor: a tenth of the closest a cutter puts two edges, invisible on paper. The
/// smallest fit tolerance ([`fit_tolerance`]).
pub const SIMPLIFY_TOL: f64 = 0.02;

/// The drawing tolerance (mm): how far from the samples a freeform's outline may end up. A
/// mouse or a finger on a card drawn at its real size lands within about 2 px, half a
/// millimetre (the sample spacing, [`SAMPLE_SPACING`], is the same), and a trembling hand
/// strays about as far.
pub const DRAW_TOL: f64 = 0.5;

/// The largest fit tolerance (mm): half the drawing tolerance, since the tremor filter moves a
/// sample at most this far and the refit strays at most this far from the smoothed spline.
pub const MAX_FIT_TOL: f64 = 0.5 * DRAW_TOL;

/// A stroke's ends closer than this (mm) are where it closes ([`shape::close_stroke`]), looked
/// for within its first and last [`CLOSE_WINDOW`] mm.
pub const CLOSE_REACH: f64 = 3.0;
/// See [`CLOSE_REACH`].
pub const CLOSE_WINDOW: f64 = 15.0;

/// How wide a freeform's narrow places are made (mm): where the stroke comes closer than this to
/// itself (a neck, a cusp, wobbles that nearly touch), it is widened to this
/// ([`shape::widen_pinches`]), a fifth more than the clearance paper needs ([`MIN_EDGE`]).
pub const PINCH_WIDTH: f64 = 1.2 * MIN_EDGE;

/// The fit tolerance of a stroke's (thinned) samples (mm), following its tremor: 2.5 times the
/// deviation [`shape::stroke_tremor`] estimates (so that nearly every sample's tremor lies
/// within it), at least [`SIMPLIFY_TOL`], at most [`MAX_FIT_TOL`] and at most 2% of the
/// stroke's smaller side (a 10 mm shape keeps its shape to 0.2 mm).
pub fn fit_tolerance(points: &[Point]) -> f64 {
    let Some(&first) = points.first() else { return SIMPLIFY_TOL };
    let r = points.iter().fold(Rect::from_points(first, first), |r, p| r.union_pt(*p));
    let most = MAX_FIT_TOL.min(0.02 * r.width().min(r.height())).max(SIMPLIFY_TOL);
    let tol = 2.5 * shape::stroke_tremor(points);
    if tol.is_finite() { tol.clamp(SIMPLIFY_TOL, most) } else { SIMPLIFY_TOL }
}

/// The way-round-to-distance ratio below which [`shape::widen_pinches`] leaves two samples be:
/// the sides of a point or notch 1.5 times as wide as the narrowest wedge the clearance check
/// lets by ([`crate::geom::WEDGE_ANGLE`]), so that the spline through them keeps it.
fn pinch_wedge() -> f64 {
    1.0 / (0.75 * crate::geom::WEDGE_ANGLE.to_radians()).tan()
}

/// A closed polygon through tapped points.
pub fn polygon_path(points: &[[f64; 2]]) -> Result<BezPath, OutlineError> {
    let pts: Vec<Point> = points.iter().map(|p| Point::new(p[0], p[1])).collect();
    let pts = shape::thin_samples(&pts, EPS);
    if pts.len() < 3 {
        return Err(OutlineError::TooFewPoints { n: pts.len() });
    }
    // Corners tapped within the clearance of each other across a neck are pushed apart, as a
    // freeform's samples are ([`PINCH_WIDTH`]).
    let (pts, _) = shape::widen_pinches(&pts, PINCH_WIDTH, pinch_wedge());
    let mut path = BezPath::new();
    path.move_to(pts[0]);
    for p in &pts[1..] {
        path.line_to(*p);
    }
    path.close_path();
    if Shape::area(&path).abs() < MIN_EDGE * MIN_EDGE {
        return Err(OutlineError::Collinear);
    }
    let repaired = shape::largest_simple_loop(&path).ok_or(OutlineError::PolygonCrossesItself)?;
    Ok(shape::orient_ccw(&repaired))
}

/// The outlines of a design's freeform features ([`freeform_path`]), fitted ahead on the
/// machine's other cores (rayon's pool) while the features are solved in order. A stroke's outline
/// depends on its own samples only; smoothing and refitting 200-sample strokes is about a third
/// of solving a design of many freeforms. Each stroke is fitted once, by whichever thread claims
/// it first: the solver fits a stroke itself when it gets there before the other thread. In a
/// browser (no threads) the solver fits every stroke itself.
pub(crate) struct Outlines<'a> {
    strokes: Vec<(usize, &'a [[f64; 2]])>,
    /// Stroke `k` of `strokes` is taken by some thread.
    claimed: Vec<std::sync::atomic::AtomicBool>,
    done: Vec<std::sync::OnceLock<Result<BezPath, OutlineError>>>,
    /// Set when solving stops (a refusal): the others fit nothing more.
    stop: std::sync::atomic::AtomicBool,
}

impl<'a> Outlines<'a> {
    /// Run `solve` with the outlines of `design`'s strokes being fitted beside it.
    pub(crate) fn of<R: Send>(design: &'a Design, solve: impl FnOnce(&Outlines<'a>) -> R + Send) -> R {
        let strokes: Vec<(usize, &[[f64; 2]])> = design
            .features
            .iter()
            .enumerate()
            .filter_map(|(i, f)| match f {
                FeatureSpec::Freeform { points } => Some((i, points.as_slice())),
                _ => None,
            })
            .collect();
        let n = strokes.len();
        let o = Outlines {
            strokes,
            claimed: (0..n).map(|_| Default::default()).collect(),
            done: (0..n).map(|_| Default::default()).collect(),
            stop: Default::default(),
        };
        // Waking another thread costs about as much as fitting one or two strokes: fit ahead only
        // when there are several (200-sample strokes take about 0.1 ms each).
        let samples: usize = o.strokes.iter().map(|s| s.1.len()).sum();
        // From a thread of the pool, offering the work costs a few µs (and it comes back here if
        // the other thread is busy); from outside, the pool's threads have to be woken first.
        let min_samples = if rayon::current_thread_index().is_some() { 300 } else { 800 };
        if n < 2 || samples < min_samples {
            return solve(&o);
        }
        // Rayon's pool keeps its threads (starting one costs a few hundred µs here); with no
        // threads (a browser) `join` runs the solver, which fits every stroke, then a no-op.
        rayon::join(
            || {
                let r = solve(&o);
                o.stop.store(true, std::sync::atomic::Ordering::Relaxed);
                r
            },
            || o.fit_ahead(),
        )
        .0
    }

    fn claim(&self, k: usize) -> bool {
        !self.claimed[k].swap(true, std::sync::atomic::Ordering::AcqRel)
    }

    fn fit(&self, k: usize) {
        let _ = self.done[k].set(freeform_path(self.strokes[k].1));
    }

    fn fit_ahead(&self) {
        for k in 0..self.strokes.len() {
            if self.stop.load(std::sync::atomic::Ordering::Relaxed) {
                return;
            }
            if self.claim(k) {
                self.fit(k);
            }
        }
    }

    /// Feature `i`'s outline, if it is a freeform: fitted here if no other thread took it, else
    /// waited for. While it is being fitted elsewhere, this thread fits strokes nobody has taken
    /// yet, from the last one back (the other thread takes them from the first on), rather than
    /// sit idle: it needs them later.
    pub(crate) fn get(&self, i: usize) -> Option<Result<BezPath, OutlineError>> {
        let k = self.strokes.binary_search_by_key(&i, |s| s.0).ok()?;
        if self.claim(k) {
            self.fit(k);
        }
        while self.done[k].get().is_none() {
            let free = (k + 1..self.strokes.len())
                .rev()
                .find(|&j| !self.claimed[j].load(std::sync::atomic::Ordering::Acquire));
            match free {
                Some(j) => {
                    if self.claim(j) {
                        self.fit(j);
                    }
                }
                None => break,
            }
        }
        Some(self.done[k].wait().clone())
    }
}

/// A closed freeform stroke as a hand draws it, to an outline: thinned (samples closer than
/// [`SAMPLE_SPACING`] go), closed where its ends meet ([`shape::close_stroke`]: an overshoot's
/// doubled stretch goes), its tremor filtered (samples moved across the stroke by Taubin
/// smoothing, [`shape::smooth_stroke`], each by at most the fit tolerance, [`fit_tolerance`], which
/// follows the stroke's own tremor and is at most [`MAX_FIT_TOL`]; a stroke without tremor is not
/// moved), widened where it comes within the clearance of itself ([`PINCH_WIDTH`]), smoothed by a
/// centripetal Catmull-Rom spline, refitted within the fit tolerance, and trimmed at its
/// self-intersections to the largest loop. Away from the places widened, the outline stays
/// within twice the fit tolerance, at most [`DRAW_TOL`], of the samples kept.
pub fn freeform_path(points: &[[f64; 2]]) -> Result<BezPath, OutlineError> {
    let pts: Vec<Point> = points.iter().map(|p| Point::new(p[0], p[1])).collect();
    let pts = shape::thin_samples(&pts, SAMPLE_SPACING);
    let pts = shape::close_stroke(&pts, CLOSE_WINDOW, CLOSE_REACH);
    if pts.len() < 3 {
        return Err(OutlineError::StrokeTooShort { n: pts.len() });
    }
    let tol = fit_tolerance(&pts);
    // A trembling stroke, once smoothed, needs no sample closer than a millimetre to the last
    // (twice the spacing a stroke is first thinned to): the spline through them strays from the
    // one through every sample by far less than the tolerance, and the refit of the spline,
    // which costs most, has half as many pieces to fit. A stroke without tremor is left as it is.
    let pts = if tol > SIMPLIFY_TOL {
        shape::thin_samples(&shape::smooth_stroke(&pts, 3, tol), 2.0 * SAMPLE_SPACING)
    } else {
        pts
    };
    if pts.len() < 3 {
        return Err(OutlineError::StrokeTooShort { n: pts.len() });
    }
    // Where the stroke comes within the clearance of itself, widen it (to 1.2 times the
    // clearance, and a point or notch to 1.5 times the narrowest wedge the clearance check lets
    // by, so that the spline through the samples keeps it).
    let (pts, _) = shape::widen_pinches(&pts, PINCH_WIDTH, pinch_wedge());
    let spline = shape::catmull_rom_closed(&pts, 0.5).ok_or(OutlineError::NotSmoothed)?;
    // One cubic per sample is far more than the shape needs: refit it with as few cubics as
    // keep within the fit tolerance of the spline (kurbo's simplifier), which makes every later
    // step (repair, truncation, the planar graph, export) several times cheaper. `fit` gives
    // kurbo's result bit for bit, with less work.
    let simple = crate::fit::simplify_bezpath(spline.elements().iter().copied(), tol);
    let spline = if simple.segments().count() >= 3 { simple } else { spline };
    let repaired = shape::largest_simple_loop(&spline).ok_or_else(|| {
        // A stroke back and forth along a line has nothing to repair: it encloses nothing.
        if Shape::area(&spline).abs() < MIN_EDGE * MIN_EDGE {
            OutlineError::EnclosesNoPaper
        } else {
            OutlineError::StrokeCrossesItself
        }
    })?;
    if Shape::area(&repaired).abs() < MIN_EDGE * MIN_EDGE {
        return Err(OutlineError::EnclosesNoPaper);
    }
    Ok(shape::orient_ccw(&repaired))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sketch::Sketch;

    #[test]
    fn freeform_outlines_fitted_ahead_are_those_fitted_one_by_one() {
        let d = crate::testing::mixed(100);
        let strokes = d.features.iter().filter(|f| matches!(f, FeatureSpec::Freeform { .. })).count();
        assert!(strokes >= 20, "mixed(100) has many strokes ({strokes}): other threads fit some");
        let got: Vec<Option<Result<BezPath, OutlineError>>> =
            Outlines::of(&d, |o| (0..d.features.len()).map(|i| o.get(i)).collect());
        for (i, f) in d.features.iter().enumerate() {
            match f {
                FeatureSpec::Freeform { points } => {
                    let one = freeform_path(points).expect("the benchmark strokes fit");
                    let g = got[i].as_ref().expect("a freeform has its outline").as_ref().expect("and it fitted");
                    assert_eq!(g.elements(), one.elements(), "feature {i}: the same outline, element for element");
                }
                _ => assert!(got[i].is_none(), "feature {i} is no freeform: no outline"),
            }
        }
        // A refused stroke keeps its reason.
        let mut short = Design::new(148.0, 210.0);
        short.features = vec![FeatureSpec::Freeform { points: vec![[10.0, 10.0], [10.5, 10.0]] }; 6];
        let first = Outlines::of(&short, |o| o.get(0));
        assert!(
            first.as_ref().is_some_and(|r| r.as_ref().is_err_and(|e| matches!(e, OutlineError::StrokeTooShort { .. }))),
            "{first:?}"
        );
        // Solving that stops at once (the first feature refused) returns with the others still
        // to fit: the fitting thread stops.
        let mut bad = d.clone();
        bad.features[0] = FeatureSpec::Box { from: [40.0, 80.0], to: [40.0, 80.0] };
        let refused = Sketch::from_design(&bad).expect_err("a degenerate box is refused");
        assert_eq!(refused.feature, 0, "the first feature is the one refused: {refused:?}");
        // And the whole sketch is the same as one solved feature by feature.
        let whole = Sketch::from_design(&d).expect("mixed(100) folds");
        let mut one = Sketch::new(d.card);
        for (i, f) in d.features.iter().enumerate() {
            one.add_with(f, d.options(i)).expect("each feature folds");
        }
        assert_eq!(whole.features.len(), one.features.len(), "as many features");
        assert_eq!(format!("{:?}", whole.folds), format!("{:?}", one.folds), "the same folds");
        assert_eq!(format!("{:?}", whole.features), format!("{:?}", one.features), "the same features, cuts and all");
    }

    #[test]
    fn the_fit_tolerance_follows_the_tremor_within_its_limits() {
        let clean: Vec<Point> = (0..120)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 120.0;
                Point::new(74.0 + 20.0 * a.cos(), 105.0 + 12.0 * a.sin())
            })
            .collect();
        assert_eq!(fit_tolerance(&clean), SIMPLIFY_TOL, "a clean stroke keeps the smallest tolerance");
        let mut rng = crate::testing::Rng::new(5);
        let mut last = 0.0;
        for amp in [0.05, 0.15, 0.3, 2.0] {
            let noisy: Vec<Point> =
                clean.iter().map(|p| Point::new(p.x + rng.range(-amp, amp), p.y + rng.range(-amp, amp))).collect();
            let tol = fit_tolerance(&noisy);
            assert!(
                tol >= last && tol <= MAX_FIT_TOL,
                "tremor {amp}: tolerance {tol} grows with it and stays within {MAX_FIT_TOL}"
            );
            last = tol;
        }
        assert_eq!(last, MAX_FIT_TOL, "2 mm of jitter: the largest tolerance");
        // A 10 mm stroke: at most 2% of it.
        let small: Vec<Point> = clean
            .iter()
            .map(|p| {
                Point::new(
                    74.0 + (p.x - 74.0) / 4.0 + rng.range(-0.5, 0.5),
                    105.0 + (p.y - 105.0) / 2.4 + rng.range(-0.5, 0.5),
                )
            })
            .collect();
        let r = small.iter().fold(Rect::from_points(small[0], small[0]), |r, p| r.union_pt(*p));
        let side = r.width().min(r.height());
        assert!(
            side < 12.0 && fit_tolerance(&small) <= 0.02 * side + 1e-12,
            "a {side:.1} mm stroke: {}",
            fit_tolerance(&small)
        );
        assert_eq!(fit_tolerance(&[]), SIMPLIFY_TOL, "no samples: the smallest tolerance, no panic");
    }

    #[test]
    fn a_freeform_outline_stays_within_the_drawing_tolerance_of_its_samples() {
        use kurbo::ParamCurveNearest;
        let mut rng = crate::testing::Rng::new(21);
        for (k, kind) in crate::testing::HandShape::ALL.iter().enumerate() {
            let points = crate::testing::hand_stroke(&mut rng, *kind, 148.0, 210.0, 0.4);
            let path = freeform_path(&points).unwrap_or_else(|e| panic!("{kind:?}: {e}"));
            let pts: Vec<Point> = points.iter().map(|p| Point::new(p[0], p[1])).collect();
            let kept = shape::close_stroke(&shape::thin_samples(&pts, SAMPLE_SPACING), CLOSE_WINDOW, CLOSE_REACH);
            // Away from the places widened (none in these): every sample kept is near the outline.
            let far = kept
                .iter()
                .map(|p| path.segments().map(|s| s.nearest(*p, 1e-6).distance_sq.sqrt()).fold(f64::INFINITY, f64::min))
                .fold(0.0, f64::max);
            assert!(
                far <= DRAW_TOL + PINCH_WIDTH / 2.0,
                "stroke {k} ({kind:?}): a sample {far:.3} mm from the outline"
            );
        }
    }
}
