//! Freehand shapes: from stroke samples to a closed spline, repair of self-intersections, and the
//! truncation of a shape that spans a fold into a pop-up (top, middle and bottom folds and the two
//! side cuts).
//!
//! Sheet coordinates in millimetres, origin top-left, x right, y DOWN. "Above" means smaller y.
//!
//! Strokes as hands draw them ([`crate::sketch::freeform_path`] puts these together). A closed
//! stroke ends short of its start or past it: [`close_stroke`] cuts it where its ends meet. A hand
//! trembles and a pointer jitters: [`stroke_tremor`] estimates the deviation of the samples about
//! a smooth curve (each sample against the cubic through its two neighbours on either side, so
//! curvature is not counted), and the **fit tolerance** follows it: 2.5 times that deviation, at
//! least 0.02 mm (`sketch::SIMPLIFY_TOL`, a stroke without tremor is fitted as before), at most
//! 0.25 mm (`sketch::MAX_FIT_TOL`) and at most 2% of the stroke's smaller side.
//! [`smooth_stroke`] then moves the samples across the stroke (Taubin smoothing, no shrinking),
//! none further than the fit tolerance, and the spline through them is refitted within the fit
//! tolerance: the outline stays within twice the fit tolerance, at most the **drawing
//! tolerance** of 0.5 mm (`sketch::DRAW_TOL`: a mouse or a finger on a card at its real size lands
//! within about 2 px, half a millimetre), of what was drawn. Where the stroke comes within the
//! clearance of itself (a narrow neck, a cusp, two wobbles that nearly touch) [`widen_pinches`]
//! pushes it apart to 1.2 mm instead of the design being refused; that repair may move a sample
//! further (by half of what the neck lacks).
//!
//! Hinges that hold: [`truncate_hinged`] chooses top and bottom folds at least
//! `max(5 mm, 0.4 × the shape's widest chord)` long where the shape allows ([`MIN_HINGE`],
//! [`HINGE_SHARE`]), else the widest the shape gives, instead of the shortest paper allows
//! ([`truncate`]'s 1 mm).
//!
//! Orientation convention: a path is *positively oriented* when its signed area
//! ([`kurbo::Shape::area`], the same sign as [`geom::ring_area`]'s shoelace sum) is positive. In
//! these y-down coordinates that is the mathematical counter-clockwise of the formula, which looks
//! *clockwise* on screen. [`orient_ccw`] makes a path positively oriented; [`Truncation::outline`]
//! is positively oriented.

use crate::geom::{self, EPS};
use kurbo::{Affine, BezPath, ParamCurve, ParamCurveArclen, ParamCurveArea, ParamCurveExtrema, PathEl, PathSeg, Point};

/// Heights closer than this are the same height (mm).
const Y_TOL: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// Stroke samples and splines
// ---------------------------------------------------------------------------------------------

/// Thins raw stroke samples: drops non-finite points, drops every sample closer than
/// `min_spacing` to the previously kept one, and drops a last sample that comes back closer than
/// `min_spacing` to the first (the stroke is closed anyway). A `min_spacing` below [`EPS`] (or not
/// finite) counts as [`EPS`], so exact repeats always go.
pub fn thin_samples(samples: &[Point], min_spacing: f64) -> Vec<Point> {
    let spacing = if min_spacing.is_finite() { min_spacing.max(EPS) } else { EPS };
    let mut kept: Vec<Point> = Vec::with_capacity(samples.len());
    for &p in samples {
        if !(p.x.is_finite() && p.y.is_finite()) {
            continue;
        }
        match kept.last() {
            Some(&q) if (p - q).hypot() < spacing => {}
            _ => kept.push(p),
        }
    }
    if kept.len() >= 2
        && let (Some(&first), Some(&last)) = (kept.first(), kept.last())
        && (last - first).hypot() < spacing
    {
        kept.pop();
    }
    kept
}

/// Where a closed stroke closes: a hand ends a closed stroke a little short of its start (a gap)
/// or a little past it (an overshoot, running back along its start). Among the samples of the
/// stroke's first and last stretches (a fifth of its length each, at most `window` mm), the
/// closest pair of a first-stretch sample and a last-stretch sample no more than `reach` mm
/// apart is where it closes: the samples before the first one and after the last one are
/// dropped (an overshoot's doubled stretch goes; a gap is left for the spline to close), and the
/// first sample kept is the first one past the last (so that the closing step never runs back).
/// A stroke
/// whose ends never come within `reach` comes back as it is, as does one of fewer than 8 samples.
pub fn close_stroke(points: &[Point], window: f64, reach: f64) -> Vec<Point> {
    let n = points.len();
    if n < 8 || !(window > 0.0 && reach > 0.0) {
        return points.to_vec();
    }
    let mut along = vec![0.0; n];
    for i in 1..n {
        along[i] = along[i - 1] + (points[i] - points[i - 1]).hypot();
    }
    let total = along[n - 1];
    let stretch = (0.2 * total).min(window);
    let head = along.partition_point(|s| *s <= stretch).clamp(1, n / 3);
    let tail = along.partition_point(|s| *s < total - stretch).clamp(n - n / 3, n - 1);
    let mut best: Option<(f64, usize, usize)> = None;
    for i in 0..head {
        for j in tail..n {
            let d = (points[i] - points[j]).hypot();
            if d <= reach && best.is_none_or(|b| d < b.0) {
                best = Some((d, i, j));
            }
        }
    }
    let Some((_, mut i, j)) = best else { return points.to_vec() };
    // The closing step runs from the last sample kept to the first: start where the stroke is
    // past the last sample, so that it does not step back (a hook the spline would tie into a
    // loop).
    while i + 3 < j && (points[i] - points[j]).dot(points[i + 1] - points[i]) <= 0.0 {
        i += 1;
    }
    if j > i + 2 { points[i..=j].to_vec() } else { points.to_vec() }
}

/// The tremor of a closed stroke's samples (mm): a robust estimate of the standard deviation of
/// the samples across the stroke about a smooth curve. Each sample is predicted from its two
/// neighbours on either side (the cubic through them, in chord length), which follows the
/// stroke's own curvature, and the part of the miss across the stroke is taken; the median of
/// those, divided by 0.94 (the median of |N(0, 1.394²)|: the prediction's own noise included),
/// estimates the deviation of white noise. Slow wobbles (several samples long) count as shape,
/// not tremor. Zero for fewer than 8 samples.
pub fn stroke_tremor(points: &[Point]) -> f64 {
    let n = points.len();
    if n < 8 {
        return 0.0;
    }
    let mut misses: Vec<f64> = (0..n)
        .filter_map(|i| {
            let p = |k: isize| points[(i as isize + k).rem_euclid(n as isize) as usize];
            let (a, b, c, d, e) = (p(-2), p(-1), p(0), p(1), p(2));
            // Chord-length positions of the neighbours relative to the sample.
            let (sb, sa) = (-(c - b).hypot(), -(c - b).hypot() - (b - a).hypot());
            let (sd, se) = ((d - c).hypot(), (d - c).hypot() + (e - d).hypot());
            let knots = [sa, sb, sd, se];
            let pts = [a, b, d, e];
            let mut pred = kurbo::Vec2::ZERO;
            for k in 0..4 {
                let mut w = 1.0;
                for m in 0..4 {
                    if m != k {
                        w *= (0.0 - knots[m]) / (knots[k] - knots[m]);
                    }
                }
                pred += pts[k].to_vec2() * w;
            }
            let tangent = d - b;
            let len = tangent.hypot();
            let miss = c.to_vec2() - pred;
            (len > 1e-9 && pred.x.is_finite() && pred.y.is_finite()).then(|| (miss.cross(tangent) / len).abs())
        })
        .collect();
    if misses.is_empty() {
        return 0.0;
    }
    let mid = misses.len() / 2;
    let (_, median, _) = misses.select_nth_unstable_by(mid, f64::total_cmp);
    *median / 0.94
}

/// Smooths a closed stroke's samples across the stroke: Taubin's λ|μ smoothing (λ = 0.5,
/// μ = −0.53, `rounds` pairs of steps, which takes out wobbles a few samples long without
/// shrinking the shape), each step moving a sample only along the stroke's normal there, and no
/// sample ever further than `limit` mm from where it was drawn.
pub fn smooth_stroke(points: &[Point], rounds: usize, limit: f64) -> Vec<Point> {
    let n = points.len();
    if n < 5 || !(limit > 0.0) {
        return points.to_vec();
    }
    let mut cur = points.to_vec();
    let mut next = cur.clone();
    for step in 0..2 * rounds {
        let factor = if step % 2 == 0 { 0.5 } else { -0.53 };
        for i in 0..n {
            let (b, c, d) = (cur[(i + n - 1) % n], cur[i], cur[(i + 1) % n]);
            let tangent = d - b;
            let len = tangent.hypot();
            if len < 1e-9 {
                next[i] = c;
                continue;
            }
            let normal = kurbo::Vec2::new(-tangent.y, tangent.x) / len;
            let lap = (b.midpoint(d) - c).dot(normal);
            let moved = c + normal * (factor * lap);
            let off = moved - points[i];
            let off_len = off.hypot();
            next[i] = if off_len > limit { points[i] + off * (limit / off_len) } else { moved };
        }
        std::mem::swap(&mut cur, &mut next);
    }
    cur
}

/// The most samples [`widen_pinches`] looks at (a thinned stroke drawn round a whole card has a
/// few thousand).
pub const MAX_PINCH_SAMPLES: usize = 8192;

/// Widens where a closed stroke comes within `clearance` of itself (a narrow neck, a cusp, two
/// wobbles that nearly touch): every pair of samples closer than `clearance` whose way round the
/// stroke between them is more than `ratio` times their distance (so not neighbours, nor the two
/// sides of a point or notch wider than a wedge of `2·atan(1/ratio)`) is pushed apart, each by
/// half of what they lack of `min(clearance, way / ratio)`, the pushes spread over the
/// neighbouring samples (weights ½, 1, ½) so that the outline stays smooth; up to 8 rounds, until
/// no pair is too close. Returns the samples and whether any moved. The pairs are found by a
/// sweep over x, so the work grows with the number of samples close together; a stroke of more
/// than [`MAX_PINCH_SAMPLES`] samples (a scribble, once thinned) is left as it is.
pub fn widen_pinches(points: &[Point], clearance: f64, ratio: f64) -> (Vec<Point>, bool) {
    let n = points.len();
    let mut pts = points.to_vec();
    if !(6..=MAX_PINCH_SAMPLES).contains(&n) || !(clearance > 0.0 && ratio > 0.0) {
        return (pts, false);
    }
    let mut moved = false;
    for _ in 0..8 {
        let mut along = vec![0.0; n];
        for i in 1..n {
            along[i] = along[i - 1] + (pts[i] - pts[i - 1]).hypot();
        }
        let total = along[n - 1] + (pts[0] - pts[n - 1]).hypot();
        // The largest push each sample needs. Pairs closer than the clearance, found by a sweep
        // over x (samples in order of x; each against the next ones less than the clearance
        // further right).
        let mut push = vec![kurbo::Vec2::ZERO; n];
        let mut any = false;
        let mut by_x: Vec<usize> = (0..n).collect();
        by_x.sort_by(|a, b| pts[*a].x.total_cmp(&pts[*b].x));
        for (k, &a) in by_x.iter().enumerate() {
            for &b in &by_x[k + 1..] {
                if pts[b].x - pts[a].x >= clearance {
                    break;
                }
                let (i, j) = (a.min(b), a.max(b));
                let gap = pts[i] - pts[j];
                if gap.hypot2() >= clearance * clearance {
                    continue;
                }
                let d = gap.hypot();
                let way = (along[j] - along[i]).min(total - (along[j] - along[i]));
                if way <= ratio * d {
                    continue;
                }
                let want = clearance.min(way / ratio);
                let dir = if d > 1e-9 {
                    gap / d
                } else {
                    let t = pts[(i + 1) % n] - pts[(i + n - 1) % n];
                    let l = t.hypot().max(1e-12);
                    kurbo::Vec2::new(-t.y, t.x) / l
                };
                let half = 0.5 * (want - d) * 1.05;
                any = true;
                if half > push[i].hypot() {
                    push[i] = dir * half;
                }
                if half > push[j].hypot() {
                    push[j] = -dir * half;
                }
            }
        }
        if !any {
            break;
        }
        moved = true;
        let spread: Vec<kurbo::Vec2> = (0..n)
            .map(|i| {
                let (a, b, c) = (push[(i + n - 1) % n], push[i], push[(i + 1) % n]);
                let s = (a + c) * 0.5;
                if s.hypot() > b.hypot() { s } else { b }
            })
            .collect();
        for i in 0..n {
            pts[i] += spread[i];
        }
    }
    (pts, moved)
}

/// Closed Catmull-Rom spline through `points` as cubic Béziers, one per span `P_i → P_{i+1}`
/// (the last span returns to the first point). `alpha` is the knot exponent: 0 uniform, 0.5
/// centripetal (no cusps or self-intersections within a span), 1 chordal; it must lie in
/// `[0, 1]`. Consecutive repeated points (closer than [`EPS`]) are merged. The joins are G1: the
/// tangent directions on both sides of every point agree.
///
/// Returns `None` for fewer than three distinct points, a non-finite point or a bad `alpha`.
pub fn catmull_rom_closed(points: &[Point], alpha: f64) -> Option<BezPath> {
    if !alpha.is_finite() || !(0.0..=1.0).contains(&alpha) {
        return None;
    }
    let mut pts: Vec<Point> = Vec::with_capacity(points.len());
    for &p in points {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        if pts.last().is_none_or(|q| (p - *q).hypot() >= EPS) {
            pts.push(p);
        }
    }
    while pts.len() >= 2 && pts.first().zip(pts.last()).is_some_and(|(a, b)| (*a - *b).hypot() < EPS) {
        pts.pop();
    }
    // At least three pairwise distinct points.
    let first = *pts.first()?;
    let second = *pts.iter().find(|p| (**p - first).hypot() >= EPS)?;
    pts.iter().find(|p| (**p - first).hypot() >= EPS && (**p - second).hypot() >= EPS)?;
    let n = pts.len();
    // The knot interval of each chord `pts[i] → pts[i + 1]`, |chord|^alpha, once per chord (each
    // enters three spans); for the centripetal spline the exact square root (`powf(0.5)` is
    // within about half an ulp of it).
    let knots: Vec<f64> = (0..n)
        .map(|i| {
            let d = (pts[(i + 1) % n] - pts[i]).hypot().max(EPS);
            if alpha == 0.5 { d.sqrt() } else { d.powf(alpha) }
        })
        .collect();
    let mut path = BezPath::with_capacity(n + 2);
    path.move_to(first);
    for i in 0..n {
        let p0 = pts[(i + n - 1) % n];
        let p1 = pts[i];
        let p2 = pts[(i + 1) % n];
        let p3 = pts[(i + 2) % n];
        let (b1, b2) = catmull_rom_controls([p0, p1, p2, p3], [knots[(i + n - 1) % n], knots[i], knots[(i + 1) % n]]);
        path.curve_to(b1, b2, p2);
    }
    path.close_path();
    Some(path)
}

/// Inner control points of the Catmull-Rom span `p1 → p2` (Yuksel, Schaefer and Keyser's
/// Bézier form of the parametrised Catmull-Rom spline), given the knot intervals of the chords
/// `p0 → p1`, `p1 → p2` and `p2 → p3`.
fn catmull_rom_controls([p0, p1, p2, p3]: [Point; 4], [a1, a2, a3]: [f64; 3]) -> (Point, Point) {
    let (s1, s2, s3) = (a1 * a1, a2 * a2, a3 * a3);
    let (v0, v1, v2, v3) = (p0.to_vec2(), p1.to_vec2(), p2.to_vec2(), p3.to_vec2());
    let b1 = (v2 * s1 - v0 * s2 + v1 * (2.0 * s1 + 3.0 * a1 * a2 + s2)) / (3.0 * a1 * (a1 + a2));
    let b2 = (v1 * s3 - v3 * s2 + v2 * (2.0 * s3 + 3.0 * a3 * a2 + s2)) / (3.0 * a3 * (a3 + a2));
    (b1.to_point(), b2.to_point())
}

// ---------------------------------------------------------------------------------------------
// Closed paths
// ---------------------------------------------------------------------------------------------

/// The top or the bottom fold (or edge) of a feature.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Top,
    Bottom,
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Side::Top => "top",
            Side::Bottom => "bottom",
        })
    }
}

/// Where across a shape a fold is too narrow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Across {
    AboveFold,
    BelowFold,
    AtFold,
    AtMiddleFold,
}

impl std::fmt::Display for Across {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Across::AboveFold => "above the fold",
            Across::BelowFold => "below the fold",
            Across::AtFold => "at the fold",
            Across::AtMiddleFold => "at the middle fold",
        })
    }
}

/// Why an outline is not a single closed shape, or cannot be truncated into a pop-up
/// ([`truncate`]). Heights `y` and lengths in mm; `Display` gives the words a designer reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeError {
    /// More than one closed piece.
    ManyPieces,
    /// A point that is not a number.
    InvalidPoint,
    /// Drawing starts before a first point.
    NoStart,
    Empty,
    /// The fold, the shortest fold length or the clearance is not a number ≥ 0.
    BadNumbers,
    /// A dragged fold's height is not a number.
    BadFold { side: Side },
    /// The shape does not reach both sides of the fold.
    NotSpanning,
    /// The shape reaches less than `clearance` above or below the fold.
    NotReaching { clearance: f64 },
    /// The widest chord `across` is `width` mm, shorter than `needs`.
    TooNarrow { across: Across, width: f64, needs: f64 },
    /// Every horizontal line above (below) the fold crosses the outline more than twice.
    NoChord { across: Across },
    /// The driving fold crosses the shape in more than one piece.
    SplitAtFold,
    /// No top or bottom fold keeps the middle fold clear of the side cuts' corners.
    CornerEverywhere { dist: f64, mid: f64, corner: f64, clearance: f64 },
    /// The middle fold `dist` mm from the driving fold (`dragged`: a fold was dragged).
    MiddleNearFold { dist: f64, clearance: f64, dragged: bool },
    /// The middle fold too close to the top or bottom fold.
    MiddleNearEnds { clearance: f64 },
    /// The middle fold's height crosses the shape in more than one piece.
    MiddleSplit,
    /// The middle fold `dist` mm from a corner of the side cuts.
    MiddleNearCorner { mid: f64, corner: f64, dist: f64, clearance: f64 },
    /// The outline cannot be cut at a fold: it is not simple.
    NotSimple { at: FoldAt },
    /// The outline reaches `past` mm past the top or bottom fold beside it.
    PastFold { past: f64 },
    /// A side cut comes back to the top or bottom fold's line.
    SideCutBack,
    /// The side cuts cannot be found.
    Tangled,
    /// A dragged fold at `y` above the shape's top.
    FoldAboveShape { side: Side, y: f64, top: f64 },
    /// A dragged fold at `y` below the shape's bottom.
    FoldBelowShape { side: Side, y: f64, bottom: f64 },
    /// A dragged fold at `y` on the wrong side of the driving fold at `fold`.
    FoldWrongSide { side: Side, y: f64, fold: f64 },
    /// A dragged fold only `gap` mm from the driving fold.
    FoldNearFold { side: Side, y: f64, gap: f64, clearance: f64 },
    /// A dragged fold crossing the shape in more than one piece.
    FoldSplit { side: Side, y: f64 },
    /// A dragged fold only `length` mm long.
    FoldShort { side: Side, y: f64, length: f64, needs: f64 },
}

/// Which fold [`ShapeError::NotSimple`] could not cut the shape at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FoldAt {
    Top,
    Middle,
    Bottom,
}

impl std::fmt::Display for ShapeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let side_word = |side: &Side| if *side == Side::Top { "above" } else { "below" };
        match self {
            ShapeError::ManyPieces => f.write_str("the outline has more than one piece: draw a single closed shape"),
            ShapeError::InvalidPoint => f.write_str("the outline has a point at an invalid position"),
            ShapeError::NoStart => f.write_str("the outline does not start with a point"),
            ShapeError::Empty => f.write_str("the outline is empty"),
            ShapeError::BadNumbers => {
                f.write_str("the fold position, the shortest fold length and the clearance must be valid numbers ≥ 0")
            }
            ShapeError::BadFold { side } => write!(f, "the {side} fold's position must be a valid number"),
            ShapeError::NotSpanning => f.write_str("the shape does not span the fold: it must reach both above and below it"),
            ShapeError::NotReaching { clearance } => write!(
                f,
                "the shape must reach at least {clearance:.2} mm above and below the fold to get top and bottom folds"
            ),
            ShapeError::TooNarrow { across: a @ (Across::AboveFold | Across::BelowFold), width, needs } => write!(
                f,
                "the shape is too narrow {a}: the widest horizontal fold there is {width:.2} mm, it needs {needs:.2} mm"
            ),
            ShapeError::TooNarrow { across, width, needs } => {
                write!(f, "the shape is too narrow {across}: {width:.2} mm wide, it needs {needs:.2} mm")
            }
            ShapeError::NoChord { across } => write!(
                f,
                "no horizontal fold fits {across}: every horizontal line there crosses the outline more than twice"
            ),
            ShapeError::SplitAtFold => {
                f.write_str("the shape is split in two at the fold: the driving fold must cross it in one piece")
            }
            ShapeError::CornerEverywhere { dist, mid, corner, clearance } => write!(
                f,
                "the middle fold would land {dist:.2} mm from a corner of the side cuts (the middle fold at \
                 y = {mid:.1}, the corner at y = {corner:.1}; it needs {clearance:.2} mm, or exactly level with \
                 it), and no lower top fold or higher bottom fold avoids every corner: smooth the shape's sides \
                 near the middle fold"
            ),
            ShapeError::MiddleNearFold { dist, clearance, dragged } => {
                let advice = if *dragged {
                    "move the top or bottom fold"
                } else {
                    "make the shape's top and bottom more even about the fold, or clearly uneven"
                };
                write!(
                    f,
                    "the middle fold would land {dist:.2} mm from the fold (it needs {clearance:.2} mm, or exactly on it): {advice}"
                )
            }
            ShapeError::MiddleNearEnds { clearance } => write!(
                f,
                "the middle fold would land too close to the top or bottom fold (it needs {clearance:.2} mm): \
                 the shape reaches much further on one side of the fold than the other"
            ),
            ShapeError::MiddleSplit => f.write_str(
                "the shape is split in two at the middle fold's height: the middle fold must cross it in one piece",
            ),
            ShapeError::MiddleNearCorner { mid, corner, dist, clearance } => write!(
                f,
                "the middle fold at y = {mid:.1} would land {dist:.2} mm from a corner of the side cuts at \
                 y = {corner:.1} (it needs {clearance:.2} mm, or exactly level with it): move the top or bottom fold"
            ),
            ShapeError::NotSimple { at } => {
                let what = match at {
                    FoldAt::Top => "top fold",
                    FoldAt::Middle => "middle fold",
                    FoldAt::Bottom => "bottom fold",
                };
                write!(f, "could not cut the shape at its {what}: the outline is not a simple closed shape")
            }
            ShapeError::PastFold { past } => write!(
                f,
                "the outline reaches {past:.3} mm past the top or bottom fold beside it: a fold must cross the shape in one piece"
            ),
            ShapeError::SideCutBack => f.write_str("a side cut comes back to the top or bottom fold's line beside the fold"),
            ShapeError::Tangled => {
                f.write_str("could not find the side cuts: the outline between the top and bottom folds is tangled")
            }
            ShapeError::FoldAboveShape { side, y, top } => {
                write!(f, "the {side} fold at y = {y:.1} lies above the shape (its top is at y = {top:.1})")
            }
            ShapeError::FoldBelowShape { side, y, bottom } => {
                write!(f, "the {side} fold at y = {y:.1} lies below the shape (its bottom is at y = {bottom:.1})")
            }
            ShapeError::FoldWrongSide { side, y, fold } => {
                write!(f, "the {side} fold at y = {y:.1} is not {} the fold at y = {fold:.1}", side_word(side))
            }
            ShapeError::FoldNearFold { side, y, gap, clearance } => write!(
                f,
                "the {side} fold at y = {y:.1} is only {gap:.2} mm {} the fold (it needs {clearance:.2} mm)",
                side_word(side)
            ),
            ShapeError::FoldSplit { side, y } => write!(
                f,
                "the {side} fold at y = {y:.1} crosses the shape in more than one piece: a fold must cross it in one piece"
            ),
            ShapeError::FoldShort { side, y, length, needs } => {
                write!(f, "the {side} fold at y = {y:.1} is only {length:.2} mm long (it needs {needs:.2} mm)")
            }
        }
    }
}

impl std::error::Error for ShapeError {}

/// The segments of a single closed outline, in order. An outline that stops short of its start is
/// closed with a line. Zero-length segments are dropped.
fn closed_segments(path: &BezPath) -> Result<Vec<PathSeg>, ShapeError> {
    let mut segs: Vec<PathSeg> = vec![];
    let mut start: Option<Point> = None;
    let mut last: Option<Point> = None;
    let mut closed = false;
    let finite = |p: Point| p.x.is_finite() && p.y.is_finite();
    for el in path.elements() {
        if closed {
            return Err(ShapeError::ManyPieces);
        }
        let seg = match *el {
            PathEl::MoveTo(p) => {
                if start.is_some() {
                    return Err(ShapeError::ManyPieces);
                }
                if !finite(p) {
                    return Err(ShapeError::InvalidPoint);
                }
                start = Some(p);
                last = Some(p);
                continue;
            }
            PathEl::LineTo(p) => last.map(|a| PathSeg::Line(kurbo::Line::new(a, p))),
            PathEl::QuadTo(p1, p2) => last.map(|a| PathSeg::Quad(kurbo::QuadBez::new(a, p1, p2))),
            PathEl::CurveTo(p1, p2, p3) => last.map(|a| PathSeg::Cubic(kurbo::CubicBez::new(a, p1, p2, p3))),
            PathEl::ClosePath => {
                closed = true;
                match (start, last) {
                    (Some(s), Some(l)) if s != l => Some(PathSeg::Line(kurbo::Line::new(l, s))),
                    _ => continue,
                }
            }
        };
        let Some(seg) = seg else {
            return Err(ShapeError::NoStart);
        };
        if !control_points(&seg).all(finite) {
            return Err(ShapeError::InvalidPoint);
        }
        last = Some(seg.end());
        if control_points(&seg).any(|p| (p - seg.start()).hypot() >= EPS) {
            segs.push(seg);
        }
    }
    if let (Some(s), Some(l)) = (start, last)
        && !closed
        && (s - l).hypot() >= EPS
    {
        segs.push(PathSeg::Line(kurbo::Line::new(l, s)));
    }
    if segs.is_empty() {
        return Err(ShapeError::Empty);
    }
    // Close exactly: dropped tiny segments may leave sub-EPS gaps.
    let n = segs.len();
    for i in 0..n {
        let next_start = segs[(i + 1) % n].start();
        segs[i] = geom::with_ends(segs[i], segs[i].start(), next_start);
    }
    Ok(segs)
}

fn control_points(seg: &PathSeg) -> impl Iterator<Item = Point> {
    let (pts, n) = match *seg {
        PathSeg::Line(l) => ([l.p0, l.p1, l.p1, l.p1], 2),
        PathSeg::Quad(q) => ([q.p0, q.p1, q.p2, q.p2], 3),
        PathSeg::Cubic(c) => ([c.p0, c.p1, c.p2, c.p3], 4),
    };
    pts.into_iter().take(n)
}

/// A closed path from consecutive segments (the first start is the move-to).
fn path_of(segs: &[PathSeg]) -> BezPath {
    let mut path = BezPath::new();
    if let Some(first) = segs.first() {
        path.move_to(first.start());
        for s in segs {
            path.push(s.as_path_el());
        }
        path.close_path();
    }
    path
}

fn signed_area(segs: &[PathSeg]) -> f64 {
    segs.iter().map(|s| s.signed_area()).sum()
}

/// The path oriented so that its signed area ([`kurbo::Shape::area`]) is positive: clockwise as
/// seen on the y-down sheet (counter-clockwise in the mathematical sense of the area formula). A
/// path that already is comes back unchanged; an invalid path comes back as it is.
pub fn orient_ccw(path: &BezPath) -> BezPath {
    match closed_segments(path) {
        Ok(segs) if signed_area(&segs) < 0.0 => {
            let rev: Vec<PathSeg> = segs.iter().rev().map(|s| s.reverse()).collect();
            path_of(&rev)
        }
        _ => path.clone(),
    }
}

/// Whether the shape reaches strictly above and strictly below the fold at `y = fold_y`.
pub fn spans(shape: &BezPath, fold_y: f64) -> bool {
    let Ok(segs) = closed_segments(shape) else {
        return false;
    };
    let (mut top, mut bottom) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &segs {
        let b = ParamCurveExtrema::bounding_box(s);
        top = top.min(b.y0);
        bottom = bottom.max(b.y1);
    }
    fold_y.is_finite() && top < fold_y && bottom > fold_y
}

// ---------------------------------------------------------------------------------------------
// Self-intersections
// ---------------------------------------------------------------------------------------------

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
        let mut ex: Vec<f64> = seg.extrema().into_iter().filter(|t| *t > 1e-6 && *t < 1.0 - 1e-6).collect();
        ex.sort_by(f64::total_cmp);
        ts.extend(ex);
        ts.push(1.0);
        ts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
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
    let boxes: Vec<kurbo::Rect> = exact.iter().map(|b| b.inflate(1e-6, 1e-6)).collect();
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
            let apart = |lo: f64, hi: f64, lo2: f64, hi2: f64, at: f64| (hi <= at && lo2 >= at) || (lo >= at && hi2 <= at);
            if s == atoms[second].sub.start() && apart(f.x0, f.x1, g.x0, g.x1, s.x) && apart(f.y0, f.y1, g.y0, g.y1, s.y) {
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
            let radius = 0.05_f64.min(0.25 * a.arclen(1e-3).min(b.arclen(1e-3)));
            for (u, v) in geom::intersections(a, b) {
                let p = a.eval(u);
                if shared.iter().any(|s| (p - *s).hypot() < radius.max(1e-5)) {
                    continue;
                }
                hits.push((i as f64 + u, j as f64 + v, p));
            }
        }
    }
    if hits.is_empty() {
        let area = signed_area(&segs);
        return (area.abs() > 1e-9).then(|| path.clone());
    }
    // Nodes: crossings clustered by position.
    let mut nodes: Vec<Point> = vec![];
    let mut cuts: Vec<(f64, usize)> = vec![];
    for &(sa, sb, p) in &hits {
        let id = match nodes.iter().position(|q| (*q - p).hypot() < 1e-5) {
            Some(k) => k,
            None => {
                nodes.push(p);
                nodes.len() - 1
            }
        };
        for s in [sa, sb] {
            let s = if s >= m as f64 - 1e-12 { 0.0 } else { s.max(0.0) };
            cuts.push((s, id));
        }
    }
    cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
    cuts.dedup_by(|x, y| x.1 == y.1 && (x.0 - y.0).abs() < 1e-6);
    if cuts.len() >= 2
        && let (Some(f), Some(l)) = (cuts.first(), cuts.last())
        && f.1 == l.1
        && (f.0 + m as f64 - l.0) < 1e-6
    {
        cuts.pop();
    }
    let k = cuts.len();
    if k < 2 {
        let area = signed_area(&segs);
        return (area.abs() > 1e-9).then(|| path.clone());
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
    (area > 1e-9).then(|| path_of(&segs))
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
        while s < s1 - 1e-12 {
            let ai = (s.floor() as usize).min(2 * m);
            let next = ((ai + 1) as f64).min(s1);
            let atom = atoms.get(ai % m)?;
            let (u0, u1) = (s - ai as f64, next - ai as f64);
            let t0 = atom.t0 + u0 * (atom.t1 - atom.t0);
            let t1 = atom.t0 + u1.min(1.0) * (atom.t1 - atom.t0);
            if t1 > t0 {
                match ranges.last_mut() {
                    Some(r) if r.0 == atom.seg && (r.2 - t0).abs() < 1e-12 && r.3.is_none() => r.2 = t1,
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

// ---------------------------------------------------------------------------------------------
// Horizontal cross-sections
// ---------------------------------------------------------------------------------------------

/// A piece of an outline segment on which y is monotone.
#[derive(Clone, Copy, Debug)]
struct Piece {
    seg: usize,
    t0: f64,
    t1: f64,
    /// End points (exact evaluations).
    p0: Point,
    p1: Point,
    /// End heights snapped to the outline's critical heights (equal: a horizontal piece).
    y0: f64,
    y1: f64,
}

impl Piece {
    fn ymin(&self) -> f64 {
        self.y0.min(self.y1)
    }
    fn ymax(&self) -> f64 {
        self.y0.max(self.y1)
    }
    fn horizontal(&self) -> bool {
        self.y0 == self.y1
    }
}

/// The outline cut into y-monotone pieces, with its critical heights: the heights of the piece
/// ends (vertices and the points where dy/dt = 0). Between two consecutive critical heights the
/// set of pieces a horizontal line crosses does not change.
struct Section {
    segs: Vec<PathSeg>,
    pieces: Vec<Piece>,
    levels: Vec<f64>,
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
    ts.retain(|t| *t > 1e-9 && *t < 1.0 - 1e-9);
    ts.sort_by(f64::total_cmp);
    ts
}

impl Section {
    fn new(segs: Vec<PathSeg>) -> Section {
        let mut pieces = Vec::with_capacity(2 * segs.len());
        for (i, seg) in segs.iter().enumerate() {
            let mut ts = vec![0.0];
            ts.extend(y_turns(seg));
            ts.push(1.0);
            ts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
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

    fn top(&self) -> f64 {
        self.levels.first().copied().unwrap_or(f64::NAN)
    }
    fn bottom(&self) -> f64 {
        self.levels.last().copied().unwrap_or(f64::NAN)
    }

    /// `y` snapped to a critical height within [`Y_TOL`].
    fn snap(&self, y: f64) -> f64 {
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
    fn t_at(&self, pc: &Piece, y: f64) -> f64 {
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
            if dy.abs() < 1e-300 {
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
            if (next - t).abs() <= 1e-14 || next <= lo || next >= hi {
                return next.clamp(lo, hi);
            }
            t = next;
        }
        t
    }

    fn point_at(&self, pc: &Piece, y: f64) -> Point {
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
    fn section(&self, y: f64) -> Option<Vec<(f64, f64)>> {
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
    fn chord(&self, y: f64) -> Option<(f64, f64)> {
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
    fn first_chord(&self, y_lim: f64, min_len: f64) -> Result<f64, ChordMiss> {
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
    fn chord_search(&self, y_from: f64, y_lim: f64, min_len: f64, quick: bool) -> Result<f64, ChordMiss> {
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
            } else if quick && self.at_most_apart(left, right, c, hi) < min_len - 1e-9 {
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
                        found = Some(refine_crossing(|y| width(y) - min_len, (prev, wprev - min_len), (y, w - min_len), 1e-12));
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
            Some((xs.iter().copied().fold(f64::INFINITY, f64::min), xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)))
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
fn refine_crossing(f: impl Fn(f64) -> f64, (mut lo, mut flo): (f64, f64), (mut up, mut fup): (f64, f64), tol: f64) -> f64 {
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
struct ChordMiss {
    widest: Option<f64>,
}

// ---------------------------------------------------------------------------------------------
// Truncation
// ---------------------------------------------------------------------------------------------

/// A shape spanning a fold, cut down to a pop-up: its top, driving, middle and bottom folds and
/// its two side cuts.
#[derive(Clone, Debug)]
pub struct Truncation {
    /// y of the top and bottom fold chords, and their x extents [x0, x1].
    pub top: (f64, f64, f64),
    pub bottom: (f64, f64, f64),
    /// The driving fold's chord through the shape at y = fold_y: [x0, x1].
    pub driving: (f64, f64),
    /// Middle fold by the parallelogram rule after truncation: y = top.y + (bottom.y − fold_y)
    /// (set exactly onto the driving fold or onto the height of a corner of the side cuts when
    /// within 1e-9 mm of it), with its chord [x0, x1].
    pub middle: (f64, f64, f64),
    /// The two side cut paths of the truncated shape: the boundary between the top chord and the
    /// bottom chord, left side and right side, as segments (curves stay curves), each running from
    /// the top chord end to the bottom chord end.
    pub left: Vec<PathSeg>,
    pub right: Vec<PathSeg>,
    /// The closed outline of the truncated region (top chord, right side, bottom chord reversed,
    /// left side reversed); positively oriented (see the module documentation).
    pub outline: BezPath,
}

/// Truncates a closed simple shape spanning the horizontal fold at `y = fold_y` into a pop-up,
/// choosing all its folds: [`truncate_at`] with no fold overrides.
///
/// The rule. A horizontal line at height `y` gives a *chord* when the shape's cross-section there
/// (the closed region, boundary included) is a single interval, i.e. the line meets the outline
/// in exactly two points or along one horizontal edge: tangent touches inside the interval (the
/// valley of a "W" top touching the line from above) and a horizontal edge lying on the line (a
/// flat top or bottom) are allowed.
/// - The **top fold** is the highest line (smallest `y ≥` the shape's top) whose chord is at
///   least `min_len` long and which lies at least `clearance` above the fold
///   (`y ≤ fold_y − clearance`).
/// - The **bottom fold** is the lowest such line at least `clearance` below the fold
///   (`y ≥ fold_y + clearance`).
/// - The **driving chord** at `fold_y` must be a single interval at least `min_len` long.
/// - The **middle fold** is at `y_m = top + (bottom − fold_y)` (the parallelogram rule; the
///   middle fold of a box at the top plus the depth below the fold). It must be a chord at
///   least `min_len` long, lie at least `clearance` below the top fold and above the bottom fold,
///   and be either on the driving fold (within 1e-9 mm, then it is set to `fold_y` exactly) or at
///   least `clearance` away from it.
/// - **Corner rule.** The middle fold must also be either level with a *corner* of the side cuts
///   (within 1e-9 mm, then it is set to that height exactly) or at least `clearance` away from
///   the height of every corner. The corners are the vertices (segment joins) of the left and
///   right side cuts where the outline turns (by more than 1e-3 rad), not counting the chord
///   ends: the outline's corners strictly between the top and bottom folds. A middle fold just
///   short of a corner would leave a stub of side cut between the corner and the fold too short
///   to cut (the house's shoulders). The knots of a spline are joins where the outline does not
///   turn: the cut runs smoothly through them and leaves no stub, so they are not corners (a
///   freehand stroke has a knot every half millimetre or so, which would leave the middle fold
///   nowhere to go).
///
///   When the first choice of folds passes every other rule but breaks the corner rule, the
///   bottom fold is kept and the top fold moves down (larger y) to the smallest height at or below
///   its first choice at which the top chord and the middle fold pass every rule (the middle fold
///   moves down with it); if no such top fold exists (the top fold may go down to
///   `fold_y − clearance`), the top fold is kept and the bottom fold moves up instead, to the
///   largest height at or above its first choice that passes (the middle fold moves up with it);
///   if that fails too, an error. A first choice that breaks one of the other rules is an error
///   as before: it tells the designer the shape is nearly even about the fold, or too narrow.
///
/// The heights are exact, not scanned: the cross-section only changes its structure at the
/// critical heights (vertex heights and, for curves, the heights where dy/dt = 0, found as exact
/// roots of the derivative). Critical heights are tried as they are (so a flat bottom edge is the
/// bottom fold exactly at its height). Between two critical heights the two crossing pieces are
/// fixed: for straight edges the width is linear in y and solved exactly for `min_len`; for curves
/// the first wide-enough height of a 0.02 mm scan is refined by bisection to 1e-12 mm. When a
/// critical height itself fails but the heights just past it are wide enough (the best is not
/// attained), the fold goes [`EPS`] inside. The corner rule's moves are exact too: the top fold
/// jumps straight to the next height where the failing rule can hold (the middle fold level with
/// the corner, or `clearance` past it; on the fold or `clearance` past it; the next height with a
/// long enough chord) until every rule holds. Lengths and clearances are met to 1e-9 mm.
///
/// The side cuts are the outline between the two chords, split exactly at the chord heights;
/// they run from the top chord's ends to the bottom chord's ends, left from x0 and right from x1.
///
/// Errors (in words a designer understands) when the shape does not span the fold, is too narrow
/// or split near its top or bottom, the middle fold would land too close to another fold or to a
/// corner of the side cuts, or the outline is not a single closed simple shape (repair it with
/// [`largest_simple_loop`] first).
pub fn truncate(shape: &BezPath, fold_y: f64, min_len: f64, clearance: f64) -> Result<Truncation, ShapeError> {
    truncate_at(shape, fold_y, None, None, min_len, clearance)
}

/// Lengths and clearances may fall short of their minimum by this much (mm): rounding in
/// `top + (bottom − fold_y)` and in the chord ends.
const SLACK: f64 = 1e-9;

/// [`truncate`] with fold overrides, for dragging folds: `top` and `bottom`, when given, are the
/// heights the user dragged the top and bottom folds to. Each must be a chord of the shape (a
/// single interval at least `min_len` long, within the shape) at least `clearance` from the
/// driving fold on its own side, else an error naming the fold and why. A fold not given is
/// chosen by [`truncate`]'s rule (the highest or lowest valid chord). The middle fold follows
/// the parallelogram rule and must pass every middle fold rule of [`truncate`], the corner rule
/// included; when either fold is overridden nothing is moved to make it pass (the user's fold
/// stays where it was dragged, and the free fold stays at its first choice so it does not jump
/// about during a drag): a middle fold that breaks a rule is an error.
pub fn truncate_at(
    shape: &BezPath,
    fold_y: f64,
    top: Option<f64>,
    bottom: Option<f64>,
    min_len: f64,
    clearance: f64,
) -> Result<Truncation, ShapeError> {
    truncate_rule(shape, fold_y, top, bottom, [min_len; 2], min_len, clearance, false)
}

/// How far (mm) the side cuts of a truncation [`truncate_hinged`] searches for keep from the top
/// and bottom folds' lines away from the chord ends: a fifth more than the 0.05 mm within which
/// curves are drawn as polylines ([`geom::FLATTEN_TOL`]), so that no point of the polyline
/// reaches the line.
const FOLD_LINE_MARGIN: f64 = 1.2 * geom::FLATTEN_TOL;

/// The shortest top or bottom fold [`truncate_hinged`] aims for (mm): a hinge of card stock
/// narrower than this tears the first time the card is folded.
pub const MIN_HINGE: f64 = 5.0;

/// The share of the shape's widest chord [`truncate_hinged`] aims for in a top or bottom fold: a
/// little more than the third a hinge needs at least, so that a fold the corner rule moves
/// still has it.
pub const HINGE_SHARE: f64 = 0.4;

/// The hinge length [`truncate_hinged`] aims for: `max(MIN_HINGE, HINGE_SHARE · W)`, with `W` the
/// shape's widest horizontal chord (the longest interval of any horizontal cross-section: sampled
/// at 24 heights between top and bottom and refined near the widest). `None` for an outline
/// that is not a single closed shape.
pub fn hinge_target(shape: &BezPath) -> Option<f64> {
    let sec = Section::new(closed_segments(shape).ok()?);
    Some(MIN_HINGE.max(HINGE_SHARE * widest_interval(&sec)))
}

/// The longest interval of the shape's horizontal cross-sections (mm): the longest at 24 heights
/// evenly between the shape's top and bottom, then refined by a golden-section search (16 steps)
/// within a twenty-fourth of the height on either side of the best (to the critical height of a corner, or
/// the widest height of a curve, when that is where the width peaks).
fn widest_interval(sec: &Section) -> f64 {
    let (top, bottom) = (sec.top(), sec.bottom());
    let widest_at = |y: f64| sec.section(y).map_or(0.0, |ivs| ivs.iter().map(|(a, b)| b - a).fold(0.0, f64::max));
    let n = 24;
    let step = (bottom - top) / n as f64;
    let (mut best_y, mut best) = (top, 0.0);
    for y in (1..n).map(|k| top + step * k as f64) {
        let w = widest_at(y);
        if w > best {
            (best_y, best) = (y, w);
        }
    }
    // The width is smooth between critical heights: a golden-section search near the best.
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = ((best_y - step).max(top), (best_y + step).min(bottom));
    let (mut a, mut b) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut wa, mut wb) = (widest_at(a), widest_at(b));
    for _ in 0..16 {
        best = best.max(wa).max(wb);
        if wa >= wb {
            (hi, b, wb) = (b, a, wa);
            a = hi - g * (hi - lo);
            wa = widest_at(a);
        } else {
            (lo, a, wa) = (a, b, wb);
            b = lo + g * (hi - lo);
            wb = widest_at(b);
        }
    }
    best.max(wa).max(wb)
}

/// The truncation for pop-ups that hold ([`truncate_at`]'s rules, with hinges a card survives
/// instead of the shortest fold paper allows). A top or bottom fold that is not dragged is the
/// highest (lowest) chord at least [`hinge_target`] long, `max(5 mm, a third of the shape's
/// widest chord)`; where the shape gives no chord that long on that side of the fold (a thin
/// spike), it is the highest (lowest) of the widest chords that side has. When those folds fail
/// a middle fold rule that no move of [`truncate_at`] repairs, hinges of 0.95, 0.9, 0.85, 0.8,
/// 0.75, 0.7, 0.6, a half and a quarter of that length are tried, then [`truncate_at`]'s own rule (chords `min_len` long),
/// whose refusal is the answer when every try fails. So every shape [`truncate_at`] accepts is
/// accepted (and in the random shapes the tests try, the shorter of its hinges is never
/// shorter). Dragged folds (`top`, `bottom`) need only `min_len`, as in
/// [`truncate_at`]: a dragged fold shorter than [`MIN_HINGE`] is a warning for the caller to give
/// (see [`crate::fabrication::warnings`]), not a refusal.
pub fn truncate_hinged(
    shape: &BezPath,
    fold_y: f64,
    top: Option<f64>,
    bottom: Option<f64>,
    min_len: f64,
    clearance: f64,
) -> Result<Truncation, ShapeError> {
    let floor = || truncate_rule(shape, fold_y, top, bottom, [min_len; 2], min_len, clearance, false);
    let Ok(segs) = closed_segments(shape) else { return floor() };
    let numbers = fold_y.is_finite() && min_len.is_finite() && clearance.is_finite() && min_len >= 0.0 && clearance >= 0.0;
    let dragged = top.into_iter().chain(bottom).count();
    if !numbers || dragged == 2 || top.is_some_and(|y| !y.is_finite()) || bottom.is_some_and(|y| !y.is_finite()) || !spans(shape, fold_y) {
        return floor();
    }
    let sec = Section::new(segs.clone());
    let flipped = Section::new(segs.iter().map(|s| Affine::FLIP_Y * *s).collect());
    let target = MIN_HINGE.max(HINGE_SHARE * widest_interval(&sec)).max(min_len);
    // The longest hinge each side gives, up to the target.
    let side = |sec: &Section, y_lim: f64| -> f64 {
        if sec.chord_search(sec.top(), y_lim, target, true).is_ok() {
            return target;
        }
        match sec.chord_search(sec.top(), y_lim, target, false) {
            Ok(_) => target,
            // Just under the widest chord seen, so that the search finds where it was seen.
            Err(ChordMiss { widest: Some(w) }) => (w - 1e-7).max(min_len),
            Err(ChordMiss { widest: None }) => min_len,
        }
    };
    let hinge = [side(&sec, fold_y - clearance), side(&flipped, -(fold_y + clearance))];
    for share in [1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7, 0.6, 0.5, 0.25] {
        let h = hinge.map(|h| (h * share).max(min_len));
        if share < 1.0 && h.iter().all(|h| *h <= min_len) {
            break;
        }
        if let Ok(t) = truncate_in(&segs, &sec, &flipped, fold_y, top, bottom, h, min_len, clearance, true) {
            return Ok(t);
        }
    }
    floor()
}

/// [`truncate_at`] with the shortest top and bottom folds it may choose (`hinge`, top and bottom;
/// each raised to `min_len`): a fold that is not dragged is the highest (lowest) chord at least
/// that long, and when the corner rule or the driving fold moves it, it moves to chords at least
/// that long. Dragged folds need `min_len` only, and the middle and driving folds too. With
/// `search`, a middle fold that would cross the shape in two pieces, too narrowly or too near the
/// driving fold (beyond the hair [`truncate_at`] levels) moves the top fold down or the bottom
/// fold up as the corner rule does, instead of refusing.
#[allow(clippy::too_many_arguments)]
fn truncate_rule(
    shape: &BezPath,
    fold_y: f64,
    top: Option<f64>,
    bottom: Option<f64>,
    hinge: [f64; 2],
    min_len: f64,
    clearance: f64,
    search: bool,
) -> Result<Truncation, ShapeError> {
    if !fold_y.is_finite() || !min_len.is_finite() || !clearance.is_finite() || min_len < 0.0 || clearance < 0.0 {
        return Err(ShapeError::BadNumbers);
    }
    for (side, y) in [(Side::Top, top), (Side::Bottom, bottom)] {
        if y.is_some_and(|y| !y.is_finite()) {
            return Err(ShapeError::BadFold { side });
        }
    }
    let segs = closed_segments(shape)?;
    if !spans(shape, fold_y) {
        return Err(ShapeError::NotSpanning);
    }
    let sec = Section::new(segs.clone());
    let flipped = Section::new(segs.iter().map(|s| Affine::FLIP_Y * *s).collect());
    truncate_in(&segs, &sec, &flipped, fold_y, top, bottom, hinge, min_len, clearance, search)
}

/// [`truncate_rule`] on the outline's segments and its sections as they are and flipped
/// (y → −y), for numbers already checked and a shape that spans the fold.
#[allow(clippy::too_many_arguments)]
fn truncate_in(
    segs: &[PathSeg],
    sec: &Section,
    flipped: &Section,
    fold_y: f64,
    top: Option<f64>,
    bottom: Option<f64>,
    hinge: [f64; 2],
    min_len: f64,
    clearance: f64,
    search: bool,
) -> Result<Truncation, ShapeError> {
    let min_len = min_len.max(EPS);
    let hinge = hinge.map(|h| if h.is_finite() { h.max(min_len) } else { min_len });
    let (shape_top, shape_bottom) = (sec.top(), sec.bottom());
    if shape_top.is_nan()
        || shape_bottom.is_nan()
        || shape_top > fold_y - clearance
        || shape_bottom < fold_y + clearance
    {
        return Err(ShapeError::NotReaching { clearance });
    }
    let miss = |m: ChordMiss, across: Across| match m.widest {
        Some(width) => ShapeError::TooNarrow { across, width, needs: min_len },
        None => ShapeError::NoChord { across },
    };
    let top_y = match top {
        Some(y) => override_fold(&sec, true, y, fold_y, min_len, clearance)?,
        None => sec.first_chord(fold_y - clearance, hinge[0]).map_err(|m| miss(m, Across::AboveFold))?,
    };
    let bottom_y = match bottom {
        Some(y) => override_fold(&sec, false, y, fold_y, min_len, clearance)?,
        None => -flipped.first_chord(-(fold_y + clearance), hinge[1]).map_err(|m| miss(m, Across::BelowFold))?,
    };
    let (dx0, dx1) = sec.chord(fold_y).ok_or(ShapeError::SplitAtFold)?;
    if dx1 - dx0 < min_len {
        return Err(ShapeError::TooNarrow { across: Across::AtFold, width: dx1 - dx0, needs: min_len });
    }
    let corners = corner_heights(&sec, &segs);
    let split_margin = if search { clearance } else { 0.0 };
    let rules = MiddleRules { sec: &sec, fold: fold_y, min_len, hinge: hinge[0], clearance, split_margin, corners: corners.clone() };
    let overridden = top.is_some() || bottom.is_some();
    let flipped_rules = || MiddleRules {
        sec: &flipped,
        fold: -fold_y,
        min_len,
        hinge: hinge[1],
        clearance,
        split_margin,
        corners: corners.iter().rev().map(|h| -h).collect(),
    };
    // The search of the corner rule, for any rule (when `search`): a lower top fold, else a
    // higher bottom fold, that passes every rule.
    let moved = |top_y: f64, bottom_y: f64| {
        rules
            .lower_top(top_y, bottom_y)
            .map(|(t, m)| (t, bottom_y, m))
            .or_else(|| flipped_rules().lower_top(-bottom_y, -top_y).map(|(b, m)| (top_y, -b, -m)))
    };
    let (top_y, bottom_y, mid_y) = match rules.middle(top_y, bottom_y) {
        Ok(m) => (top_y, bottom_y, m),
        Err(MidFail::Split | MidFail::Narrow(_)) if !overridden && search && let Some(found) = moved(top_y, bottom_y) => found,
        Err(MidFail::Corner { mid, corner, dist }) if !overridden => {
            let flipped_rules = flipped_rules();
            if let Some((t, m)) = rules.lower_top(top_y, bottom_y) {
                (t, bottom_y, m)
            } else if let Some((b, m)) = flipped_rules.lower_top(-bottom_y, -top_y) {
                (top_y, -b, -m)
            } else {
                return Err(ShapeError::CornerEverywhere { dist, mid, corner, clearance });
            }
        }
        // A middle fold a hair off the driving fold (a shape drawn nearly symmetric about it)
        // would leave an uncuttable sliver: move the bottom fold up, or the top fold down, by
        // that hair so that the middle fold lands exactly on the driving fold.
        Err(MidFail::Fold(_)) if !overridden => {
            let level = [(top_y, 2.0 * fold_y - top_y), (2.0 * fold_y - bottom_y, bottom_y)]
                .into_iter()
                .find_map(|(t, b)| {
                    let t = override_fold(&sec, true, t, fold_y, hinge[0], clearance).ok()?;
                    let b = override_fold(&sec, false, b, fold_y, hinge[1], clearance).ok()?;
                    rules.middle(t, b).ok().map(|m| (t, b, m))
                });
            match level.or_else(|| if search { moved(top_y, bottom_y) } else { None }) {
                Some(found) => found,
                None => return Err(MidFail::Fold((top_y + bottom_y - 2.0 * fold_y).abs()).message(clearance, min_len, false)),
            }
        }
        Err(e) => return Err(e.message(clearance, min_len, overridden)),
    };
    let internal = |at: FoldAt| ShapeError::NotSimple { at };
    let (tx0, tx1) = sec.chord(top_y).ok_or(internal(FoldAt::Top))?;
    let (bx0, bx1) = sec.chord(bottom_y).ok_or(internal(FoldAt::Bottom))?;
    let (mx0, mx1) = sec.chord(mid_y).ok_or(internal(FoldAt::Middle))?;
    let (left, right) = side_cuts(&sec, top_y, bottom_y, [tx0, tx1, bx0, bx1])?;
    // The side cuts stay between the top and bottom folds (a cut rising past the top fold would
    // put paper behind the backdrop): a bump that reaches past a fold's line beside the fold's
    // chord, by less than the cross-section's tolerances tell, is caught here.
    let past = left.iter().chain(&right).map(ParamCurveExtrema::bounding_box).fold(0.0f64, |worst, b| {
        worst.max(top_y - b.y0).max(b.y1 - bottom_y)
    });
    if past > EPS {
        return Err(ShapeError::PastFold { past });
    }
    // A search must not stop at a height where the curved side cuts come back to the top or
    // bottom fold's line beside the fold (a bump touching it from below: drawn as a polyline, its
    // tip would pass behind the backdrop): a curved piece of side cut (running from the top chord
    // to the bottom chord) turns back toward the top fold's line only further than
    // [`FOLD_LINE_MARGIN`] from it, and toward the bottom fold's line likewise. Straight pieces
    // are drawn exactly: the check above holds them.
    if search {
        for seg in left.iter().chain(&right).filter(|s| !matches!(s, PathSeg::Line(_))) {
            let b = ParamCurveExtrema::bounding_box(seg);
            let up = b.y0 < seg.start().y - 1e-9 && b.y0 < top_y + FOLD_LINE_MARGIN;
            let down = b.y1 > seg.end().y + 1e-9 && b.y1 > bottom_y - FOLD_LINE_MARGIN;
            if up || down {
                return Err(ShapeError::SideCutBack);
            }
        }
    }
    let a = Point::new(tx0, top_y);
    let b = Point::new(tx1, top_y);
    let c = Point::new(bx0, bottom_y);
    let mut outline = BezPath::new();
    outline.move_to(a);
    outline.line_to(b);
    for s in &right {
        outline.push(s.as_path_el());
    }
    outline.line_to(c);
    for s in left.iter().rev() {
        outline.push(s.reverse().as_path_el());
    }
    outline.close_path();
    Ok(Truncation {
        top: (top_y, tx0, tx1),
        bottom: (bottom_y, bx0, bx1),
        driving: (dx0, dx1),
        middle: (mid_y, mx0, mx1),
        left,
        right,
        outline,
    })
}

/// Segment joins where the outline turns by more than this (radians) are corners; smoother joins
/// (the knots of a spline, where both segments share one tangent) are not.
const CORNER_ANGLE: f64 = 1e-3;

/// The heights of the outline's corners (segment joins where it turns by more than
/// [`CORNER_ANGLE`]), snapped to the section's critical heights, sorted. Those strictly between
/// the top and bottom folds are the corners of the side cuts (see
/// [`MiddleRules::corners_between`]).
fn corner_heights(sec: &Section, segs: &[PathSeg]) -> Vec<f64> {
    let n = segs.len();
    let mut hs: Vec<f64> = (0..n)
        .filter_map(|i| {
            let (a, b) = (&segs[i], &segs[(i + 1) % n]);
            let out = -geom::start_tangent(&a.reverse());
            let inn = geom::start_tangent(b);
            let turn = out.cross(inn).atan2(out.dot(inn)).abs();
            // A NaN turn (a degenerate tangent) counts as a corner.
            (turn > CORNER_ANGLE || turn.is_nan()).then(|| sec.snap(b.start().y))
        })
        .collect();
    hs.sort_by(f64::total_cmp);
    hs.dedup();
    hs
}

/// Checks a dragged top (`is_top`) or bottom fold at `y`: within the shape, at least `clearance`
/// from the fold on its own side, a single chord at least `min_len` long. Returns `y` snapped to
/// a critical height within [`Y_TOL`].
fn override_fold(sec: &Section, is_top: bool, y: f64, fold: f64, min_len: f64, clearance: f64) -> Result<f64, ShapeError> {
    let side = if is_top { Side::Top } else { Side::Bottom };
    let y = sec.snap(y);
    if y < sec.top() {
        return Err(ShapeError::FoldAboveShape { side, y, top: sec.top() });
    }
    if y > sec.bottom() {
        return Err(ShapeError::FoldBelowShape { side, y, bottom: sec.bottom() });
    }
    // Distance from the fold on the fold's own side (negative: on the wrong side).
    let gap = if is_top { fold - y } else { y - fold };
    if gap <= 0.0 {
        return Err(ShapeError::FoldWrongSide { side, y, fold });
    }
    if gap < clearance - SLACK {
        return Err(ShapeError::FoldNearFold { side, y, gap, clearance });
    }
    let (x0, x1) = sec.chord(y).ok_or(ShapeError::FoldSplit { side, y })?;
    if x1 - x0 < min_len - SLACK {
        return Err(ShapeError::FoldShort { side, y, length: x1 - x0, needs: min_len });
    }
    Ok(y)
}

/// Why a middle fold is refused.
#[derive(Clone, Copy, Debug)]
enum MidFail {
    /// Closer than the clearance to the driving fold, but not on it (the distance).
    Fold(f64),
    /// Closer than the clearance to the top or bottom fold.
    Ends,
    /// The cross-section there is not one interval.
    Split,
    /// The chord there is too short (its width).
    Narrow(f64),
    /// Closer than the clearance to the height of a corner of the side cuts, but not level with
    /// it (the middle fold's height, the nearest such corner's height, the distance).
    Corner { mid: f64, corner: f64, dist: f64 },
}

impl MidFail {
    fn message(self, clearance: f64, min_len: f64, overridden: bool) -> ShapeError {
        match self {
            MidFail::Fold(dist) => ShapeError::MiddleNearFold { dist, clearance, dragged: overridden },
            MidFail::Ends => ShapeError::MiddleNearEnds { clearance },
            MidFail::Split => ShapeError::MiddleSplit,
            MidFail::Narrow(width) => ShapeError::TooNarrow { across: Across::AtMiddleFold, width, needs: min_len },
            MidFail::Corner { mid, corner, dist } => ShapeError::MiddleNearCorner { mid, corner, dist, clearance },
        }
    }
}

/// The middle fold's rules in one orientation of the sheet (the flipped one, y → −y, moves the
/// bottom fold by the same code that moves the top fold: there `y_m = top + (bottom − fold)`
/// holds as well).
struct MiddleRules<'a> {
    sec: &'a Section,
    fold: f64,
    min_len: f64,
    /// The shortest top fold (in this orientation) the rules accept: at least `min_len`.
    hinge: f64,
    clearance: f64,
    /// How far past the end of a stretch where the cross-section is split the search puts the
    /// middle fold (0: right at it, where the outline touches the fold's line; the clearance for
    /// [`truncate_hinged`], so that the middle fold clears the cusp or dip that ends it).
    split_margin: f64,
    /// Heights of the outline's corners ([`corner_heights`]), sorted.
    corners: Vec<f64>,
}

impl MiddleRules<'_> {
    /// The corner heights of the side cuts between the top fold at `t` and the bottom fold at
    /// `b`: the outline's corners strictly between the two chords. (For a simple outline whose
    /// cross-sections at `t` and `b` are single intervals, the outline above `t` and below `b`
    /// never reaches between them, so every such corner is on a side cut.)
    fn corners_between(&self, t: f64, b: f64) -> impl Iterator<Item = f64> + '_ {
        self.corners.iter().copied().filter(move |h| *h > t + Y_TOL && *h < b - Y_TOL)
    }

    /// Whether the chord at `y` is a single interval at least `hinge` long (a valid top fold).
    fn chord_ok(&self, y: f64) -> bool {
        self.sec.chord(y).is_some_and(|(x0, x1)| x1 - x0 >= self.hinge - SLACK)
    }

    /// The middle fold for the top fold at `t` and the bottom fold at `b`, or why it is refused
    /// (the reasons in order: the driving fold, the top and bottom folds, the chord, the corners).
    fn middle(&self, t: f64, b: f64) -> Result<f64, MidFail> {
        let c = self.clearance;
        let mut m = t + (b - self.fold);
        let on_fold = (m - self.fold).abs() <= Y_TOL;
        if on_fold {
            m = self.fold;
        } else if (m - self.fold).abs() < c - SLACK {
            return Err(MidFail::Fold((m - self.fold).abs()));
        }
        let gap = c.max(EPS) - SLACK;
        if m - t < gap || b - m < gap {
            return Err(MidFail::Ends);
        }
        if !on_fold
            && let Some(h) = self
                .corners_between(t, b)
                .filter(|h| (m - h).abs() <= Y_TOL)
                .min_by(|x, y| (m - x).abs().total_cmp(&(m - y).abs()))
        {
            m = h;
        }
        let (x0, x1) = self.sec.chord(m).ok_or(MidFail::Split)?;
        if x1 - x0 < self.min_len - SLACK {
            return Err(MidFail::Narrow(x1 - x0));
        }
        if let Some((h, d)) = self
            .corner_offenders(t, b, m)
            .map(|h| (h, (m - h).abs()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
        {
            return Err(MidFail::Corner { mid: m, corner: h, dist: d });
        }
        Ok(m)
    }

    /// The corners of the side cuts that the middle fold at `m` is too close to (but not level
    /// with).
    fn corner_offenders(&self, t: f64, b: f64, m: f64) -> impl Iterator<Item = f64> + '_ {
        let c = self.clearance;
        self.corners_between(t, b).filter(move |h| {
            let d = (m - h).abs();
            d > Y_TOL && d < c - SLACK
        })
    }

    /// The smallest top fold `t ≥ t0` (no lower than `fold − clearance`) whose chord is valid and
    /// whose middle fold with the bottom fold at `b` passes every rule, with that middle fold.
    ///
    /// Each step jumps to the smallest height at which the first failing rule can hold (a lower
    /// bound on any answer, so none is skipped): the next valid top chord; the middle fold on the
    /// driving fold or `clearance` below it; level with the farthest corner it lies just above,
    /// or `clearance` below the corners it lies just below; the next valid middle chord.
    fn lower_top(&self, t0: f64, b: f64) -> Option<(f64, f64)> {
        let (fold, c) = (self.fold, self.clearance);
        let d = b - fold;
        let lim = fold - c;
        let mut t = t0;
        let budget = 4 * (self.corners.len() + self.sec.levels.len()) + 64;
        for _ in 0..budget {
            if t > lim + SLACK {
                return None;
            }
            let next = if !self.chord_ok(t) {
                self.sec.chord_search(t, lim, self.hinge, true).ok()?
            } else {
                match self.middle(t, b) {
                    Ok(m) => return Some((t, m)),
                    Err(MidFail::Ends) => return None,
                    Err(MidFail::Fold(_)) => (if t + d < fold { fold } else { fold + c }) - d,
                    Err(MidFail::Split | MidFail::Narrow(_)) => {
                        self.sec.chord_search(t + d, b - c, self.min_len, true).ok()? - d + self.split_margin
                    }
                    Err(MidFail::Corner { .. }) => {
                        let m = t + d;
                        self.corner_offenders(t, b, m).map(|h| if m < h { h } else { h + c }).fold(m, f64::max) - d
                    }
                }
            };
            t = if next > t { next } else { t.next_up() };
        }
        None
    }
}

/// A piece of the outline after splitting at the chord heights: (segment, t0, t1, start, end).
type Cut = (usize, f64, f64, Point, Point);

/// The outline between the top and bottom chords: left from (x0, top) to (x0', bottom), right
/// from (x1, top) to (x1', bottom).
fn side_cuts(sec: &Section, top: f64, bottom: f64, xs: [f64; 4]) -> Result<(Vec<PathSeg>, Vec<PathSeg>), ShapeError> {
    let tangled = || ShapeError::Tangled;
    let (top_s, bottom_s) = (sec.snap(top), sec.snap(bottom));
    let mut cuts: Vec<Cut> = vec![];
    for pc in &sec.pieces {
        let mut splits: Vec<(f64, Point)> = vec![];
        for y in [top_s, bottom_s] {
            if !pc.horizontal() && pc.ymin() < y && y < pc.ymax() {
                let t = sec.t_at(pc, y);
                let p = sec.point_at(pc, y);
                splits.push((t, Point::new(p.x, y)));
            }
        }
        splits.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut from = (pc.t0, pc.p0);
        for (t, p) in splits {
            if t > from.0 && t < pc.t1 {
                cuts.push((pc.seg, from.0, t, from.1, p));
                from = (t, p);
            }
        }
        cuts.push((pc.seg, from.0, pc.t1, from.1, pc.p1));
    }
    let m = cuts.len();
    let targets = [
        Point::new(xs[0], top),
        Point::new(xs[1], top),
        Point::new(xs[2], bottom),
        Point::new(xs[3], bottom),
    ];
    let mut idx = [0usize; 4];
    for (k, t) in targets.iter().enumerate() {
        let (i, d) = cuts
            .iter()
            .enumerate()
            .map(|(i, c)| (i, (c.3 - *t).hypot()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .ok_or_else(tangled)?;
        if d > 1e-6 {
            return Err(tangled());
        }
        idx[k] = i;
    }
    let [ia, ib, ic, id] = idx;
    if ia == ib || ic == id || ia == ic || ib == id || ia == id || ib == ic {
        return Err(tangled());
    }
    let pos = |i: usize| (i + m - ia) % m;
    let arc = |from: usize, to: usize| -> Vec<Cut> {
        let mut v = vec![];
        let mut i = from;
        while i != to {
            if let Some(c) = cuts.get(i) {
                v.push(*c);
            }
            i = (i + 1) % m;
        }
        v
    };
    let reversed = |v: Vec<Cut>| -> Vec<Cut> { v.into_iter().rev().map(|(s, t0, t1, p, q)| (s, t1, t0, q, p)).collect() };
    let (left, right) = if pos(ib) < pos(id) && pos(id) < pos(ic) {
        (reversed(arc(ic, ia)), arc(ib, id))
    } else if pos(ic) < pos(id) && pos(id) < pos(ib) {
        (arc(ia, ic), reversed(arc(id, ib)))
    } else {
        return Err(tangled());
    };
    let build = |v: Vec<Cut>, from: Point, to: Point| -> Result<Vec<PathSeg>, ShapeError> {
        // Merge consecutive ranges of one segment, then cut the segments out.
        let mut merged: Vec<Cut> = vec![];
        for c in v {
            match merged.last_mut() {
                Some(l) if l.0 == c.0 && l.2 == c.1 => {
                    l.2 = c.2;
                    l.4 = c.4;
                }
                _ => merged.push(c),
            }
        }
        let n = merged.len();
        let mut out = vec![];
        for (k, (s, t0, t1, p, q)) in merged.into_iter().enumerate() {
            let seg = sec.segs.get(s).ok_or_else(tangled)?;
            let mid = seg.eval(0.5 * (t0 + t1)).y;
            if mid < top - 1e-7 || mid > bottom + 1e-7 {
                return Err(tangled());
            }
            let sub = if t0 == 0.0 && t1 == 1.0 {
                *seg
            } else if t0 == 1.0 && t1 == 0.0 {
                seg.reverse()
            } else {
                seg.subsegment(t0..t1)
            };
            let p = if k == 0 { from } else { p };
            let q = if k + 1 == n { to } else { q };
            out.push(geom::with_ends(sub, p, q));
        }
        if out.is_empty() { Err(tangled()) } else { Ok(out) }
    };
    Ok((build(left, targets[0], targets[2])?, build(right, targets[1], targets[3])?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{Line, Shape};

    fn poly(pts: &[(f64, f64)]) -> BezPath {
        let mut p = BezPath::new();
        if let Some(&first) = pts.first() {
            p.move_to(first);
            for &q in &pts[1..] {
                p.line_to(q);
            }
            p.close_path();
        }
        p
    }

    fn circle_spline(cx: f64, cy: f64, r: f64, n: usize) -> BezPath {
        let pts: Vec<Point> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point::new(cx + r * a.cos(), cy + r * a.sin())
            })
            .collect();
        catmull_rom_closed(&pts, 0.5).expect("a circle of points makes a spline")
    }

    fn segments(p: &BezPath) -> Vec<PathSeg> {
        p.segments().collect()
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// All self-intersections of a closed path, ignoring neighbours meeting at their shared end.
    fn self_hits(p: &BezPath) -> Vec<(usize, usize, Point)> {
        let segs = segments(p);
        let n = segs.len();
        let mut out = vec![];
        for i in 0..n {
            for j in (i + 1)..n {
                for (u, _) in geom::intersections(&segs[i], &segs[j]) {
                    let q = segs[i].eval(u);
                    let neighbour_end = (j == i + 1 && (q - segs[i].end()).hypot() < 1e-6)
                        || (i == 0 && j == n - 1 && (q - segs[i].start()).hypot() < 1e-6);
                    if !neighbour_end {
                        out.push((i, j, q));
                    }
                }
            }
        }
        out
    }

    // --- thin_samples ---

    #[test]
    fn thinning_drops_close_samples_the_closing_repeat_and_nan() {
        let s = [
            Point::new(0., 0.),
            Point::new(0.5, 0.),
            Point::new(2., 0.),
            Point::new(f64::NAN, 1.),
            Point::new(2., 1.),
            Point::new(2., 3.),
            Point::new(0.3, 0.2),
        ];
        let t = thin_samples(&s, 1.0);
        assert_eq!(t, vec![Point::new(0., 0.), Point::new(2., 0.), Point::new(2., 1.), Point::new(2., 3.)], "thinned");
        let t = thin_samples(&[Point::new(1., 1.), Point::new(1., 1.), Point::new(1., 1.)], 0.0);
        assert_eq!(t, vec![Point::new(1., 1.)], "exact repeats go even with zero spacing");
        assert!(thin_samples(&[], 1.0).is_empty(), "no samples");
    }

    // --- catmull_rom_closed ---

    #[test]
    fn catmull_rom_passes_through_every_point_with_smooth_joins() {
        let pts = [
            Point::new(10., 10.),
            Point::new(40., 12.),
            Point::new(55., 35.),
            Point::new(30., 60.),
            Point::new(12., 40.),
        ];
        for alpha in [0.0, 0.5, 1.0] {
            let p = catmull_rom_closed(&pts, alpha).expect("five points");
            let segs = segments(&p);
            assert_eq!(segs.len(), 5, "one cubic per span (alpha {alpha})");
            for (i, s) in segs.iter().enumerate() {
                assert!(matches!(s, PathSeg::Cubic(_)), "span {i} is a cubic");
                assert!((s.start() - pts[i]).hypot() < 1e-12, "span {i} starts at P{i}");
                assert!((s.end() - pts[(i + 1) % 5]).hypot() < 1e-12, "span {i} ends at P{}", (i + 1) % 5);
                let next = &segs[(i + 1) % 5];
                let t_out = geom::deriv_at(s, 1.0);
                let t_in = geom::deriv_at(next, 0.0);
                let cos = t_out.dot(t_in) / (t_out.hypot() * t_in.hypot());
                assert!(cos > 1.0 - 1e-12, "join {} is G1 (alpha {alpha}): cos {cos}", (i + 1) % 5);
            }
        }
    }

    #[test]
    fn uniform_catmull_rom_has_the_textbook_controls() {
        // alpha = 0: b1 = P1 + (P2 - P0) / 6, b2 = P2 - (P3 - P1) / 6.
        let pts = [Point::new(0., 0.), Point::new(12., 0.), Point::new(12., 6.), Point::new(0., 6.)];
        let p = catmull_rom_closed(&pts, 0.0).expect("four points");
        let Some(PathSeg::Cubic(c)) = p.segments().next() else { panic!("first span is a cubic") };
        assert!((c.p1 - Point::new(2., -1.)).hypot() < 1e-12, "b1 = (0,0) + ((12,0) - (0,6))/6: {:?}", c.p1);
        assert!((c.p2 - Point::new(10., -1.)).hypot() < 1e-12, "b2 = (12,0) - ((12,6) - (0,0))/6: {:?}", c.p2);
    }

    #[test]
    fn catmull_rom_refuses_too_few_points() {
        let a = Point::new(0., 0.);
        let b = Point::new(5., 0.);
        assert!(catmull_rom_closed(&[a, b], 0.5).is_none(), "two points");
        assert!(catmull_rom_closed(&[a, b, a, b, b], 0.5).is_none(), "two distinct points repeated");
        assert!(catmull_rom_closed(&[a, b, Point::new(1., 1.)], f64::NAN).is_none(), "bad alpha");
        assert!(catmull_rom_closed(&[a, b, Point::new(1., 1.), a], 0.5).is_some(), "three distinct points");
    }

    // --- orientation ---

    #[test]
    fn orientation_makes_the_area_positive() {
        let cw = poly(&[(0., 0.), (0., 10.), (10., 10.), (10., 0.)]);
        assert!(cw.area() < 0.0, "this square starts negative: {}", cw.area());
        let o = orient_ccw(&cw);
        assert!(close(o.area(), 100.0, 1e-9), "reversed to +100: {}", o.area());
        let again = orient_ccw(&o);
        assert_eq!(segments(&again), segments(&o), "already positive: unchanged");
    }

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

    // --- spans and truncate ---

    #[test]
    fn spanning() {
        let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
        assert!(spans(&r, 100.), "spans 100");
        assert!(!spans(&r, 60.), "touching the top is not spanning");
        assert!(!spans(&r, 150.), "below");
    }

    fn check_sides(t: &Truncation) {
        let (ty, tx0, tx1) = t.top;
        let (by, bx0, bx1) = t.bottom;
        for (name, side, x0, x1) in [("left", &t.left, tx0, bx0), ("right", &t.right, tx1, bx1)] {
            let first = side.first().expect("a side has segments");
            let last = side.last().expect("a side has segments");
            assert!((first.start() - Point::new(x0, ty)).hypot() < 1e-12, "{name} starts at the top chord end");
            assert!((last.end() - Point::new(x1, by)).hypot() < 1e-12, "{name} ends at the bottom chord end");
            for w in side.windows(2) {
                assert!((w[0].end() - w[1].start()).hypot() < 1e-12, "{name} is continuous");
            }
        }
    }

    #[test]
    fn a_rectangle_keeps_its_edges() {
        let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
        let t = truncate(&r, 100., 4., 2.).expect("a rectangle truncates");
        assert_eq!(t.top, (60., 10., 50.), "top chord is the top edge");
        assert_eq!(t.bottom, (140., 10., 50.), "bottom chord is the bottom edge");
        assert_eq!(t.driving, (10., 50.), "driving chord");
        assert_eq!(t.middle, (100., 10., 50.), "symmetric: the middle fold is on the fold");
        assert_eq!(t.left, vec![PathSeg::Line(Line::new((10., 60.), (10., 140.)))], "left side");
        assert_eq!(t.right, vec![PathSeg::Line(Line::new((50., 60.), (50., 140.)))], "right side");
        assert!(close(t.outline.area(), 3200., 1e-9), "outline area {}", t.outline.area());
    }

    #[test]
    fn a_diamond_is_cut_where_it_is_four_wide() {
        let d = poly(&[(30., 60.), (50., 100.), (30., 140.), (10., 100.)]);
        let t = truncate(&d, 100., 4., 2.).expect("a diamond truncates");
        // width(y) = y - 60 above the fold, 140 - y below.
        assert!(close(t.top.0, 64., 1e-9), "top y {}", t.top.0);
        assert!(close(t.top.1, 28., 1e-9) && close(t.top.2, 32., 1e-9), "top chord {:?}", t.top);
        assert!(close(t.bottom.0, 136., 1e-9), "bottom y {}", t.bottom.0);
        assert!(close(t.bottom.1, 28., 1e-9) && close(t.bottom.2, 32., 1e-9), "bottom chord {:?}", t.bottom);
        assert_eq!(t.middle.0, 100., "64 + (136 - 100) = 100, snapped onto the fold");
        assert!(close(t.middle.1, 10., 1e-9) && close(t.middle.2, 50., 1e-9), "middle chord {:?}", t.middle);
        assert!(close(t.driving.0, 10., 1e-9) && close(t.driving.1, 50., 1e-9), "driving {:?}", t.driving);
        assert_eq!(t.left.len(), 2, "left: two edge pieces through (10,100): {:?}", t.left);
        assert!((t.left[0].end() - Point::new(10., 100.)).hypot() < 1e-12, "left corner");
        assert!((t.right[0].end() - Point::new(50., 100.)).hypot() < 1e-12, "right corner");
        check_sides(&t);
        // 1600 minus two corner triangles of base 4 and height 4.
        assert!(close(t.outline.area(), 1584., 1e-6), "outline area {}", t.outline.area());
        assert!(self_hits(&t.outline).is_empty(), "the outline is simple");
    }

    #[test]
    fn a_house_uses_its_flat_bottom_edge() {
        let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
        let t = truncate(&h, 105., 1., 2.).expect("a house truncates");
        // Near the apex width = 60 (y - 60) / 25: the first 1 mm chord is at 60 + 25/60 ≈ 60.42,
        // which puts the middle fold at 85.42, only 0.42 mm below the shoulders (the side cuts'
        // corners at y = 85). With 2 mm of clearance the top fold moves down until the middle fold
        // is 2 mm below them: middle 87, top 87 - (130 - 105) = 62, a 60·2/25 = 4.8 mm chord.
        assert!(close(t.top.0, 62., 1e-9), "top y {} vs 62", t.top.0);
        assert!(close(t.top.1, 71.6, 1e-9) && close(t.top.2, 76.4, 1e-9), "top chord is 4.8 mm: {:?}", t.top);
        assert_eq!(t.bottom, (130., 44., 104.), "the bottom edge itself");
        assert!(close(t.middle.0, 87., 1e-9), "middle y {} vs 87", t.middle.0);
        assert!(close(t.middle.1, 44., 1e-9) && close(t.middle.2, 104., 1e-9), "middle chord {:?}", t.middle);
        assert_eq!(t.left.len(), 2, "left: roof piece and wall {:?}", t.left);
        assert_eq!(t.left[1], PathSeg::Line(Line::new((44., 85.), (44., 130.))), "left wall unchanged");
        check_sides(&t);
        // Area: walls 60 x 45 plus the roof triangle above y = 85 minus its tip above the top chord.
        let roof = 0.5 * 60. * 25.;
        let tip = 0.5 * 4.8 * 2.;
        assert!(close(t.outline.area(), 2700. + roof - tip, 1e-6), "outline area {}", t.outline.area());
    }

    /// How much the outline turns from `a` into `b` at their join (radians), from the chords of
    /// the last and first millionth of their parameter ranges.
    fn turn(a: &PathSeg, b: &PathSeg) -> f64 {
        let (u, v) = (a.end() - a.eval(1.0 - 1e-6), b.eval(1e-6) - b.start());
        u.cross(v).atan2(u.dot(v)).abs()
    }

    /// The heights of the joins between consecutive segments of the side cuts that turn by more
    /// than `min_turn` (the corners; the chord ends are not joins).
    fn side_corners(t: &Truncation, min_turn: f64) -> Vec<f64> {
        [&t.left, &t.right]
            .iter()
            .flat_map(|side| side.windows(2).filter(|w| turn(&w[0], &w[1]) > min_turn).map(|w| w[0].end().y))
            .collect()
    }

    #[test]
    fn a_nearly_symmetric_shape_gets_its_middle_fold_on_the_driving_fold() {
        // A diamond 0.3 mm taller below the fold than above: the middle fold would land 0.3 mm
        // below the driving fold; the bottom fold moves up 0.3 mm instead.
        let d = poly(&[(30.0, 60.0), (50.0, 100.0), (30.0, 140.3), (10.0, 100.0)]);
        let t = truncate(&d, 100.0, 4.0, 1.0).expect("nearly symmetric diamond truncates");
        assert!((t.middle.0 - 100.0).abs() < 1e-9, "middle on the driving fold: {}", t.middle.0);
        assert!((t.top.0 + t.bottom.0 - 200.0).abs() < 1e-9, "top and bottom even about it: {} {}", t.top.0, t.bottom.0);
        assert!((t.top.0 - 64.0).abs() < 1e-9, "top stays where the rule put it: {}", t.top.0);
    }

    #[test]
    fn a_house_middle_fold_clears_its_shoulders() {
        // The case the fabrication check refused ("a fold comes 0.42 mm from a cut"): 1 mm folds
        // and 1 mm clearance. The first choice, top = 60 + 25/60, gives middle 85.42, 0.42 mm
        // below the shoulders at y = 85. Level with them would need top = 60 (the apex, no
        // chord), so the middle goes 1 mm below them: middle 86, top 86 - 25 = 61, with a
        // 60·1/25 = 2.4 mm chord centred on x = 74; the bottom stays the flat bottom edge.
        let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
        let t = truncate(&h, 105., 1., 1.).expect("a house truncates");
        assert!(close(t.top.0, 61., 1e-9), "top y {} vs 61", t.top.0);
        assert!(close(t.top.1, 72.8, 1e-9) && close(t.top.2, 75.2, 1e-9), "top chord 2.4 mm: {:?}", t.top);
        assert_eq!(t.bottom, (130., 44., 104.), "the bottom edge, as first chosen");
        assert!(close(t.middle.0, 86., 1e-9), "middle y {} vs 86", t.middle.0);
        assert!(close(t.middle.1, 44., 1e-9) && close(t.middle.2, 104., 1e-9), "middle chord {:?}", t.middle);
        let corners = side_corners(&t, 1e-2);
        assert_eq!(corners.len(), 2, "one shoulder on each side: {corners:?}");
        assert!(corners.iter().all(|h| close(*h, 85., 1e-12)), "the shoulders: {corners:?}");
        assert!(corners.iter().all(|h| (t.middle.0 - h).abs() >= 1. - 1e-9), "1 mm clear: {corners:?}");
        check_sides(&t);
        let area = 2700. + 750. - 0.5 * 2.4 * 1.;
        assert!(close(t.outline.area(), area, 1e-6), "outline area {} vs {area}", t.outline.area());
    }

    #[test]
    fn a_join_without_a_turn_is_not_a_corner() {
        // A rectangle whose right side is two collinear edges joined at y = 100.5: the middle fold
        // (60 + 40 = 100, on the fold) is 0.5 mm from the join, but the cut does not turn there.
        let straight = poly(&[(10., 60.), (50., 60.), (50., 100.5), (50., 140.), (10., 140.)]);
        let t = truncate(&straight, 100., 4., 2.).expect("truncates");
        assert_eq!((t.top.0, t.middle.0, t.bottom.0), (60., 100., 140.), "nothing moves");
        assert_eq!(t.right.len(), 2, "the join is still there: {:?}", t.right);
        // Bent by 1 mm there, the join is a corner: the middle fold must be level with it (0.5 mm
        // from the fold: refused) or 2 mm from it, so the top fold moves down to 102.5 - 40 = 62.5.
        let bent = poly(&[(10., 60.), (50., 60.), (51., 100.5), (50., 140.), (10., 140.)]);
        let t = truncate(&bent, 100., 4., 2.).expect("truncates");
        assert!(close(t.top.0, 62.5, 1e-9) && close(t.middle.0, 102.5, 1e-9), "top {:?} middle {:?}", t.top, t.middle);
        assert_eq!(t.bottom.0, 140., "the bottom stays");
    }

    #[test]
    fn when_no_top_fold_clears_the_corners_the_bottom_fold_moves_up() {
        // Flat top at 97 and flat bottom at 140 about the fold at 100 (1 mm folds, 1 mm
        // clearance); the right side has corners at 137.5 and 138.2. First choice: middle
        // 97 + 40 = 137, 0.5 mm above the corner at 137.5. The top fold can only go down to 99,
        // moving the middle over [137, 139], and every height there is within 1 mm of one corner
        // while level with neither or level with one and 0.7 mm from the other. So the top stays
        // and the bottom fold moves up: the middle must come 1 mm above 137.5, to 136.5, so the
        // bottom goes to 136.5 - 97 + 100 = 139.5 (between 138.2 and 140 the right side is x = 51).
        let s = poly(&[(10., 97.), (50., 97.), (50., 137.5), (51., 138.2), (51., 140.), (10., 140.)]);
        let t = truncate(&s, 100., 1., 1.).expect("truncates");
        assert_eq!(t.top, (97., 10., 50.), "the top edge, as first chosen");
        assert!(close(t.bottom.0, 139.5, 1e-9), "bottom y {} vs 139.5", t.bottom.0);
        assert!(close(t.bottom.1, 10., 1e-12) && close(t.bottom.2, 51., 1e-12), "bottom chord {:?}", t.bottom);
        assert!(close(t.middle.0, 136.5, 1e-9), "middle y {} vs 136.5", t.middle.0);
        assert!(close(t.middle.1, 10., 1e-12) && close(t.middle.2, 50., 1e-12), "middle chord {:?}", t.middle);
        let mut corners = side_corners(&t, 1e-2);
        corners.sort_by(f64::total_cmp);
        assert!(corners.len() == 2 && close(corners[0], 137.5, 1e-12) && close(corners[1], 138.2, 1e-12), "{corners:?}");
        check_sides(&t);
        // 40 wide from 97 to 137.5, 40 → 41 over the slanted 0.7 mm, 41 wide over the last 1.3 mm.
        let area = 40. * 40.5 + 40.5 * 0.7 + 41. * 1.3;
        assert!(close(t.outline.area(), area, 1e-9), "outline area {} vs {area}", t.outline.area());
    }
    #[test]
    fn when_no_fold_clears_the_corners_it_is_refused() {
        // Flat top at 96 and bottom at 103 about the fold at 100 (1 mm folds and clearance); the
        // right side has corners at 97.6, 98, 99.4, 101.5 and 102. First choice: middle 96 + 3 = 99,
        // 0.4 mm above the corner at 99.4. Moving the top down (to at most 99) moves the middle
        // over [99, 102]: level with 99.4 is 0.6 mm from the fold, on the fold is 0.6 mm from 99.4,
        // 101 is 0.5 mm from 101.5, level with 101.5 is 0.5 mm from 102, and 103 is out of reach.
        // Moving the bottom up (to at least 101) moves the middle over [97, 99]: 98.4 is 0.4 mm from
        // 98, level with 98 is 0.4 mm from 97.6, level with 97.6 is 0.4 mm from 98, and 97 (the
        // bottom at 101) is 0.6 mm from 97.6.
        let s = poly(&[
            (10., 96.),
            (50., 96.),
            (50., 97.6),
            (51., 98.),
            (51., 99.4),
            (52., 101.5),
            (52., 102.),
            (53., 103.),
            (10., 103.),
        ]);
        let e = truncate(&s, 100., 1., 1.).expect_err("no fold clears the corners");
        assert!(
            matches!(e, ShapeError::CornerEverywhere { dist, mid, corner, .. } if close(dist, 0.4, 1e-9) && close(mid, 99.0, 1e-9) && close(corner, 99.4, 1e-9)),
            "names the middle fold and the corner: {e:?}"
        );
        assert!(e.to_string().contains("0.40 mm from a corner of the side cuts"), "plain words: {e}");
        // With the bottom dragged to 102.5 the middle is at 96 + 2.5 = 98.5, 0.5 mm from the
        // corner at 98 (and 0.9 mm from 97.6 and 99.4): refused, nothing is moved.
        let e = truncate_at(&s, 100., None, Some(102.5), 1., 1.).expect_err("0.5 mm from the corner at 98");
        assert!(matches!(e, ShapeError::MiddleNearCorner { dist, corner, .. } if close(dist, 0.5, 1e-9) && close(corner, 98.0, 1e-9)), "{e:?}");
        // With no clearance needed every fold is clear: the first choice stands.
        let t = truncate(&s, 100., 1., 0.).expect("no clearance");
        assert_eq!((t.top.0, t.bottom.0, t.middle.0), (96., 103., 99.), "first choice with 0 clearance");
    }

    #[test]
    fn dragged_folds_of_a_rectangle_set_the_middle_fold() {
        let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
        let t = truncate_at(&r, 100., Some(70.), Some(130.), 4., 2.).expect("both folds dragged");
        assert_eq!(t.top, (70., 10., 50.), "the dragged top fold");
        assert_eq!(t.bottom, (130., 10., 50.), "the dragged bottom fold");
        assert_eq!(t.middle, (100., 10., 50.), "70 + (130 - 100) = 100, on the fold");
        assert_eq!(t.left, vec![PathSeg::Line(Line::new((10., 70.), (10., 130.)))], "left side between the folds");
        assert_eq!(t.right, vec![PathSeg::Line(Line::new((50., 70.), (50., 130.)))], "right side between the folds");
        assert!(close(t.outline.area(), 40. * 60., 1e-9), "40 x 60: {}", t.outline.area());
        // One fold dragged: the other is the shape's edge, as truncate picks it.
        let t = truncate_at(&r, 100., Some(70.), None, 4., 2.).expect("top dragged");
        assert_eq!((t.top.0, t.bottom.0, t.middle.0), (70., 140., 110.), "70 + (140 - 100) = 110");
        let t = truncate_at(&r, 100., None, Some(130.), 4., 2.).expect("bottom dragged");
        assert_eq!((t.top.0, t.bottom.0, t.middle.0), (60., 130., 90.), "60 + (130 - 100) = 90");
        // No overrides is truncate.
        let (a, b) = (truncate_at(&r, 100., None, None, 4., 2.).expect("a"), truncate(&r, 100., 4., 2.).expect("b"));
        assert_eq!((a.top, a.middle, a.bottom), (b.top, b.middle, b.bottom), "truncate = truncate_at without overrides");
    }

    #[test]
    fn dragged_folds_outside_the_shape_or_too_narrow_are_refused() {
        let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
        let e = truncate_at(&r, 100., Some(58.), None, 4., 2.).expect_err("above the shape");
        assert_eq!(e, ShapeError::FoldAboveShape { side: Side::Top, y: 58.0, top: 60.0 }, "{e}");
        assert_eq!(e.to_string(), "the top fold at y = 58.0 lies above the shape (its top is at y = 60.0)", "plain words");
        let e = truncate_at(&r, 100., None, Some(150.), 4., 2.).expect_err("below the shape");
        assert_eq!(e, ShapeError::FoldBelowShape { side: Side::Bottom, y: 150.0, bottom: 140.0 }, "{e}");
        let e = truncate_at(&r, 100., Some(99.5), None, 4., 2.).expect_err("too close to the fold");
        assert!(matches!(e, ShapeError::FoldNearFold { side: Side::Top, y, gap, .. } if y == 99.5 && close(gap, 0.5, 1e-9)), "{e}");
        let e = truncate_at(&r, 100., None, Some(95.), 4., 2.).expect_err("on the wrong side");
        assert_eq!(e, ShapeError::FoldWrongSide { side: Side::Bottom, y: 95.0, fold: 100.0 }, "{e}");
        let e = truncate_at(&r, 100., Some(f64::NAN), None, 4., 2.).expect_err("not a number");
        assert_eq!(e, ShapeError::BadFold { side: Side::Top }, "{e}");
        // The house roof is 60 (y - 60) / 25 wide: 0.4 mm at y = 60 + 1/6.
        let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
        let e = truncate_at(&h, 105., Some(60. + 1. / 6.), None, 1., 1.).expect_err("too narrow");
        assert!(matches!(e, ShapeError::FoldShort { side: Side::Top, length, needs, .. } if close(length, 0.4, 1e-6) && needs == 1.0), "{e}");
        // The diamond is 140 - y wide below its waist: 2 mm at y = 138.
        let d = poly(&[(30., 60.), (50., 100.), (30., 140.), (10., 100.)]);
        let e = truncate_at(&d, 100., None, Some(138.), 4., 2.).expect_err("too narrow");
        assert!(matches!(e, ShapeError::FoldShort { side: Side::Bottom, y, length, .. } if y == 138.0 && close(length, 2.0, 1e-6)), "{e}");
        // The W's two peaks: at y = 55 the line crosses it twice.
        let w = poly(&[(10., 140.), (10., 70.), (20., 50.), (30., 65.), (40., 50.), (50., 70.), (50., 140.)]);
        let e = truncate_at(&w, 100., Some(55.), None, 4., 2.).expect_err("split");
        assert_eq!(e, ShapeError::FoldSplit { side: Side::Top, y: 55.0 }, "{e}");
    }

    #[test]
    fn a_dragged_fold_that_puts_the_middle_fold_near_a_corner_is_refused() {
        let h = poly(&[(44., 130.), (104., 130.), (104., 85.), (74., 60.), (44., 85.)]);
        // Top dragged to 60.5 (a 1.2 mm chord): middle 60.5 + 25 = 85.5, 0.5 mm below the shoulders.
        let e = truncate_at(&h, 105., Some(60.5), None, 1., 1.).expect_err("0.5 mm from the shoulders");
        assert!(
            matches!(e, ShapeError::MiddleNearCorner { mid, corner, dist, .. } if close(mid, 85.5, 1e-9) && close(corner, 85.0, 1e-9) && close(dist, 0.5, 1e-9)),
            "{e:?}"
        );
        let want = "the middle fold at y = 85.5 would land 0.50 mm from a corner of the side cuts at y = 85.0";
        assert!(e.to_string().contains(want), "plain words: {e}");
        // Dragged to 62: middle 87, clear; the bottom stays the flat edge.
        let t = truncate_at(&h, 105., Some(62.), None, 1., 1.).expect("2 mm below the shoulders");
        assert_eq!((t.top.0, t.bottom.0, t.middle.0), (62., 130., 87.), "62 + 25 = 87");
        // Bottom dragged so the middle lands level with the shoulders (top 60 + 25/60 as chosen,
        // bottom 105 + 85 - top): within 1e-9 it is set exactly to 85, where the chord is 44..104.
        let top = 60. + 25. / 60.;
        let t = truncate_at(&h, 105., None, Some(105. + 85. - top), 1., 1.).expect("level with the shoulders");
        assert!(close(t.top.0, top, 1e-9), "the top fold as truncate picks it: {:?}", t.top);
        assert_eq!(t.middle.0, 85., "snapped onto the shoulders");
        assert!(close(t.middle.1, 44., 1e-12) && close(t.middle.2, 104., 1e-12), "middle chord {:?}", t.middle);
        // Bottom dragged to 129.5: middle 84.92, 0.08 mm above the shoulders.
        let e = truncate_at(&h, 105., None, Some(129.5), 1., 1.).expect_err("just above the shoulders");
        assert!(matches!(e, ShapeError::MiddleNearCorner { dist, .. } if (dist - 0.08).abs() < 0.005), "{e:?}");
    }

    #[test]
    fn a_w_top_folds_where_it_becomes_one_piece() {
        // Peaks at (20,50) and (40,50), valley at (30,65): one interval from y = 65 on.
        let w = poly(&[(10., 140.), (10., 70.), (20., 50.), (30., 65.), (40., 50.), (50., 70.), (50., 140.)]);
        let t = truncate(&w, 100., 4., 2.).expect("a W truncates");
        assert_eq!(t.top.0, 65., "the valley height");
        assert!(close(t.top.1, 12.5, 1e-12) && close(t.top.2, 47.5, 1e-12), "top chord {:?}", t.top);
        assert_eq!(t.bottom, (140., 10., 50.), "flat bottom");
        assert!(close(t.middle.0, 105., 1e-12), "65 + 40 = 105: {:?}", t.middle);
        check_sides(&t);
        assert_eq!(t.left.len(), 2, "left: the shoulder piece and the wall: {:?}", t.left);
        // 40 x 70 below y = 70 plus the two shoulder trapezoids between 65 and 70 (widths 17.5 + 20)/2·5 each.
        let area = 40. * 70. + 2. * (17.5 + 20.) / 2. * 5.;
        assert!(close(t.outline.area(), area, 1e-9), "outline area {} vs {area}", t.outline.area());
    }

    #[test]
    fn a_narrow_chimney_is_cut_off_at_the_shoulder() {
        // A 2 mm chimney x ∈ [10,12] on top of a body x ∈ [10,30]: the shoulder edge at y = 60
        // lies on the top fold, which is the first chord at least 4 mm long.
        let s = poly(&[(10., 40.), (12., 40.), (12., 60.), (30., 60.), (30., 140.), (10., 140.)]);
        let t = truncate(&s, 100., 4., 2.).expect("truncates");
        assert_eq!(t.top, (60., 10., 30.), "the shoulder");
        assert_eq!(t.bottom, (140., 10., 30.), "the base");
        assert_eq!(t.middle, (100., 10., 30.), "60 + 40 = 100: on the fold");
        assert_eq!(t.right, vec![PathSeg::Line(Line::new((30., 60.), (30., 140.)))], "right wall");
        assert_eq!(t.left, vec![PathSeg::Line(Line::new((10., 60.), (10., 140.)))], "left wall, cut at 60");
        assert!(close(t.outline.area(), 1600., 1e-9), "20 x 80: {}", t.outline.area());
        let e = truncate(&s, 100., 25., 2.).expect_err("never 25 mm wide");
        assert!(matches!(e, ShapeError::TooNarrow { across: Across::AboveFold | Across::BelowFold, width, needs } if close(width, 20.0, 1e-6) && needs == 25.0), "{e:?}");
    }

    #[test]
    fn a_round_spline_is_cut_where_its_chord_reaches_the_minimum() {
        let c = circle_spline(74., 105., 20., 16);
        let t = truncate(&c, 105., 4., 2.).expect("a round shape truncates");
        let half = (20.0_f64 * 20. - 2. * 2.).sqrt();
        assert!(close(t.top.0, 105. - half, 0.3), "top y {} vs circle {}", t.top.0, 105. - half);
        assert!(close(t.bottom.0, 105. + half, 0.3), "bottom y {} vs circle {}", t.bottom.0, 105. + half);
        assert!(close(t.top.2 - t.top.1, 4.0, 1e-6), "top chord is exactly min_len: {:?}", t.top);
        assert!(close(t.bottom.2 - t.bottom.1, 4.0, 1e-6), "bottom chord is exactly min_len: {:?}", t.bottom);
        assert!(close(t.top.1 + t.top.2, 2. * 74., 1e-6), "centred: {:?}", t.top);
        assert_eq!(t.middle.0, 105., "symmetric: middle on the fold");
        assert!(close(t.middle.2 - t.middle.1, 40., 0.3), "middle chord is the diameter: {:?}", t.middle);
        assert!(t.left.iter().chain(&t.right).all(|s| matches!(s, PathSeg::Cubic(_))), "curves stay curves");
        check_sides(&t);
        assert!(self_hits(&t.outline).is_empty(), "the outline is simple");
        // Just a hair above the top chord the spline is narrower than 4 mm.
        let sec = Section::new(segments(&c));
        let (x0, x1) = sec.chord(t.top.0 - 1e-6).expect("one chord just above");
        assert!(x1 - x0 < 4.0, "narrower just above: {}", x1 - x0);
    }

    #[test]
    fn an_arch_is_cut_exactly_on_its_curve() {
        // One cubic arch (10,120) (10,60) (50,60) (50,120), closed by its flat base:
        // x(t) = 10 + 40 (3t² − 2t³), y(t) = 120 − 180 t (1 − t); the top (t = 1/2, y = 75) is
        // inside the segment (dy/dt = 0 there).
        let mut arch = BezPath::new();
        arch.move_to((10., 120.));
        arch.curve_to((10., 60.), (50., 60.), (50., 120.));
        arch.close_path();
        let t = truncate(&arch, 100., 4., 2.).expect("an arch truncates");
        // The chord is 4 mm where x(t) = 28: 3t² − 2t³ = 0.45, solved here independently.
        let (mut lo, mut hi) = (0.0_f64, 0.5_f64);
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if 3. * m * m - 2. * m * m * m < 0.45 { lo = m } else { hi = m }
        }
        let top = 120. - 180. * lo * (1. - lo);
        assert!(close(t.top.0, top, 1e-9), "top y {} vs {top}", t.top.0);
        assert!(close(t.top.1, 28., 1e-9) && close(t.top.2, 32., 1e-9), "top chord {:?}", t.top);
        assert_eq!(t.bottom, (120., 10., 50.), "the flat base");
        assert!(close(t.middle.0, top + 20., 1e-9), "middle {:?}", t.middle);
        assert!(matches!(t.left.as_slice(), [PathSeg::Cubic(_)]), "the left side is one piece of the arch: {:?}", t.left);
        assert!(matches!(t.right.as_slice(), [PathSeg::Cubic(_)]), "the right side too: {:?}", t.right);
        check_sides(&t);
        // The left side is the arch's own curve: its midpoint lies on the original cubic.
        let arch_seg = segments(&arch)[0];
        let mid = t.left[0].eval(0.5);
        let n = kurbo::ParamCurveNearest::nearest(&arch_seg, mid, 1e-12);
        assert!(n.distance_sq.sqrt() < 1e-9, "on the arch: {}", n.distance_sq.sqrt());
    }

    /// Deterministic pseudo-random numbers in [0, 1).
    fn lcg(state: &mut u64) -> f64 {
        *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn the_quick_chord_search_finds_what_the_full_scan_finds() {
        // Random star splines, chords of several lengths from several starting heights: skipping
        // the stretches where the sides cannot be min_len apart must not change the height found.
        let mut seed = 11u64;
        let (mut compared, mut found) = (0, 0);
        for case in 0..40 {
            let n = 5 + (lcg(&mut seed) * 12.0) as usize;
            let pts: Vec<Point> = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * (k as f64 + 0.8 * lcg(&mut seed)) / n as f64;
                    let r = 10.0 + 30.0 * lcg(&mut seed);
                    Point::new(70.0 + r * a.cos(), 100.0 + r * a.sin())
                })
                .collect();
            let Some(shape) = catmull_rom_closed(&pts, 0.5).and_then(|s| largest_simple_loop(&s)) else { continue };
            let sec = Section::new(segments(&shape));
            for min_len in [0.5, 2.0, 6.0, 15.0] {
                for from in [sec.top(), 0.5 * (sec.top() + 100.0), 100.0] {
                    let lim = sec.bottom();
                    let quick = sec.chord_search(from, lim, min_len, true).ok();
                    let full = sec.chord_search(from, lim, min_len, false).ok();
                    compared += 1;
                    found += usize::from(full.is_some());
                    match (quick, full) {
                        (Some(q), Some(f)) => assert!((q - f).abs() <= 1e-12, "case {case}, min_len {min_len}: quick {q} vs full {f}"),
                        (None, None) => {}
                        _ => panic!("case {case}, min_len {min_len}, from {from}: quick {quick:?} vs full {full:?}"),
                    }
                }
            }
        }
        assert!(compared > 300 && found > 200, "enough searches compared ({compared}) and found ({found})");
    }

    #[test]
    fn random_star_shapes_get_the_highest_and_lowest_valid_chords() {
        let mut seed = 7u64;
        let (fold, min_len, clearance) = (100.0, 3.0, 2.0);
        let (mut ok, mut moved_top, mut moved_bottom) = (0, 0, 0);
        for case in 0..60 {
            let n = 5 + (lcg(&mut seed) * 12.0) as usize;
            let pts: Vec<Point> = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * (k as f64 + 0.8 * lcg(&mut seed)) / n as f64;
                    let r = 10.0 + 30.0 * lcg(&mut seed);
                    Point::new(70.0 + r * a.cos(), 100.0 + 10.0 * (lcg(&mut seed) - 0.5) + r * a.sin())
                })
                .collect();
            let shape = if case % 2 == 0 {
                poly(&pts.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>())
            } else {
                catmull_rom_closed(&pts, 0.5).expect("spline")
            };
            let Some(shape) = largest_simple_loop(&shape) else { continue };
            let Ok(t) = truncate(&shape, fold, min_len, clearance) else { continue };
            ok += 1;
            let sec = Section::new(segments(&shape));
            let valid = |y: f64| sec.chord(y).is_some_and(|(a, b)| b - a >= min_len + 1e-7);
            assert!(t.top.0 <= fold - clearance && t.bottom.0 >= fold + clearance, "case {case}: clearances {t:?}");
            assert!(t.top.2 - t.top.1 >= min_len - 1e-9, "case {case}: top chord long enough {:?}", t.top);
            assert!(t.bottom.2 - t.bottom.1 >= min_len - 1e-9, "case {case}: bottom chord long enough {:?}", t.bottom);
            // The corner rule, on the side cuts as returned (clear turns only: fewer corners than
            // truncate counts).
            let m = t.middle.0;
            for h in side_corners(&t, 1e-2) {
                let d = (m - h).abs();
                assert!(d <= 1e-9 || d >= clearance - 1e-9, "case {case}: middle {m} is {d} mm from a corner at {h}");
            }
            // Whether top `a` and bottom `b` would give a middle fold clearly passing every rule
            // (a margin over the clearances, so heights refused by a hair do not count): a long
            // enough chord, clear of the fold and of every corner strictly between a and b (the
            // slightest turns too: more corners than truncate counts).
            let segs = segments(&shape);
            let knots: Vec<f64> = (0..segs.len())
                .filter(|&i| turn(&segs[i], &segs[(i + 1) % segs.len()]) > 1e-4)
                .map(|i| segs[i].end().y)
                .collect();
            let passes = |a: f64, b: f64| {
                let m = a + (b - fold);
                let clear = |h: f64| (m - h).abs() >= clearance + 1e-7;
                clear(fold) && valid(m) && knots.iter().filter(|h| **h > a && **h < b).all(|h| clear(*h))
            };
            // Sampled heights above the top fold and below the bottom fold.
            let above = |k: usize| sec.top() + k as f64 / 400.0 * (t.top.0 - sec.top());
            let below = |k: usize| sec.bottom() - k as f64 / 400.0 * (sec.bottom() - t.bottom.0);
            let top_first = (0..400).map(above).all(|y| y >= t.top.0 - 1e-9 || !valid(y));
            let bottom_first = (0..400).map(below).all(|y| y <= t.bottom.0 + 1e-9 || !valid(y));
            if bottom_first {
                // The bottom fold is the lowest chord; the top fold is the highest chord whose
                // middle fold passes.
                for y in (0..400).map(above).filter(|y| *y < t.top.0 - 1e-9) {
                    assert!(!(valid(y) && passes(y, t.bottom.0)), "case {case}: top fold {y} above {} would do", t.top.0);
                }
                moved_top += usize::from(!top_first);
            } else {
                // The bottom fold moved up: only when the top fold is its first choice, and to the
                // lowest height whose middle fold passes.
                assert!(top_first, "case {case}: the top fold and the bottom fold both moved: {t:?}");
                for y in (0..400).map(below).filter(|y| *y > t.bottom.0 + 1e-9) {
                    assert!(!(valid(y) && passes(t.top.0, y)), "case {case}: bottom fold {y} below {} would do", t.bottom.0);
                }
                moved_bottom += 1;
            }
            check_sides(&t);
            assert!(self_hits(&t.outline).is_empty(), "case {case}: the truncated outline is simple");
            let inside = shape.area().abs() + 1e-6;
            assert!(t.outline.area() > 0.0 && t.outline.area() <= inside, "case {case}: area {} within {inside}", t.outline.area());
        }
        assert!(ok >= 30, "most random stars truncate: {ok} of 60");
        // The seed is fixed: 12 of the 48 stars that truncate need the top fold moved for the corner
        // rule (none needs the bottom fold moved; that case has its own test).
        assert!(moved_top >= 6, "the corner rule moves the top fold of many stars: {moved_top} ({moved_bottom} bottoms)");
    }

    #[test]
    fn a_stroke_with_an_overshoot_is_repaired_and_truncated() {
        // A rounded stroke around (74,105), r = 20, that runs on past its start, crossing itself.
        let mut samples: Vec<Point> = (0..=70)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 64.0;
                Point::new(74. + 20. * a.cos(), 105. + 20. * a.sin() + 0.05 * k as f64)
            })
            .collect();
        samples.insert(3, Point::new(f64::NAN, 0.));
        // Samples are 1.96 mm apart: a 3 mm spacing keeps every other one (36 of 71).
        let thin = thin_samples(&samples, 3.0);
        assert_eq!(thin.len(), 36, "thinned to every other sample");
        let spline = catmull_rom_closed(&thin, 0.5).expect("spline");
        assert!(!self_hits(&spline).is_empty(), "the overshoot crosses the start");
        let repaired = largest_simple_loop(&spline).expect("repaired");
        assert!(self_hits(&repaired).is_empty(), "repaired outline is simple");
        // Thinning keeps the even samples as spline knots; sample k sits at
        // y = 105 + 20 sin(2πk/64) + 0.05 k, so knots 32 and 64 are at y = 106.6 and 108.2, both on
        // the sides, 1.6 mm apart. The middle fold lands level with knot 64 (to 1e-9 mm), 1.6 mm
        // from knot 32: closer than the 2 mm clearance, but a spline's knots are smooth joins, not
        // corners (the cut runs through them without a turn), so nothing moves.
        let t = truncate(&repaired, 105., 4., 2.).expect("truncates");
        assert!(close(t.middle.0, 108.2, 1e-9), "level with knot 64: {:?}", t.middle);
        let near = |t: &Truncation| t.left.iter().chain(&t.right).any(|s| close(s.end().y, 106.6, 1e-9));
        assert!(near(&t), "knot 32 is a join on a side cut: {:?}", t.left);
        assert!(side_corners(&t, 1e-4).iter().all(|h| (t.middle.0 - h).abs() >= 2.), "no corner near the middle");
        assert!(close(t.top.2 - t.top.1, 4., 1e-6), "top chord {:?}", t.top);
        // The stroke drifts down 0.05 mm a sample: its top (sample 48) sits 2.4 mm low.
        let top = 105. + 2.4 - (400.0_f64 - 4.).sqrt();
        assert!(close(t.top.0, top, 0.3), "top {:?} near the drifted circle's {top}", t.top);
        check_sides(&t);
    }

    #[test]
    fn bad_input_is_refused_without_panicking() {
        let e = truncate(&BezPath::new(), 100., 4., 2.).expect_err("empty");
        assert_eq!(e, ShapeError::Empty, "{e}");
        let mut two = poly(&[(0., 0.), (10., 0.), (10., 200.)]);
        two.move_to((50., 50.));
        two.line_to((60., 50.));
        let e = truncate(&two, 100., 4., 2.).expect_err("two pieces");
        assert_eq!(e, ShapeError::ManyPieces, "{e}");
        let nan = poly(&[(0., 0.), (f64::NAN, 0.), (10., 200.)]);
        assert!(truncate(&nan, 100., 4., 2.).is_err(), "NaN point");
        let r = poly(&[(10., 60.), (50., 60.), (50., 140.), (10., 140.)]);
        assert!(truncate(&r, f64::NAN, 4., 2.).is_err(), "NaN fold");
        assert!(truncate(&r, 100., -1., 2.).is_err(), "negative length");
        // A bowtie spanning the fold: refused or truncated, never a panic.
        let bow = poly(&[(10., 60.), (50., 140.), (50., 60.), (10., 140.)]);
        let _ = truncate(&bow, 100., 4., 2.);
        assert!(!spans(&BezPath::new(), 100.), "an empty path spans nothing");
    }

    #[test]
    fn refusals() {
        let below = poly(&[(10., 110.), (50., 110.), (50., 140.), (10., 140.)]);
        let e = truncate(&below, 100., 4., 2.).expect_err("does not span");
        assert_eq!(e, ShapeError::NotSpanning, "{e}");
        let thin = poly(&[(10., 60.), (10.5, 60.), (10.5, 140.), (10., 140.)]);
        let e = truncate(&thin, 100., 1., 2.).expect_err("too narrow");
        assert!(matches!(e, ShapeError::TooNarrow { width, .. } if width < 1.0), "{e}");
        // Top 60, bottom 142: middle at 102, 2 mm from the fold, clearance 5.
        let uneven = poly(&[(10., 60.), (50., 60.), (50., 142.), (10., 142.)]);
        // The rule moves the bottom fold up by those 2 mm so the middle lands on the fold...
        let t = truncate(&uneven, 100., 4., 5.).expect("the bottom fold moves up instead");
        assert!((t.bottom.0 - 140.0).abs() < 1e-9 && (t.middle.0 - 100.0).abs() < 1e-9, "{:?} {:?}", t.bottom, t.middle);
        // ...but folds the user dragged there stay, and are refused.
        let e = truncate_at(&uneven, 100., Some(60.), Some(142.), 4., 5.).expect_err("middle too close");
        assert!(matches!(e, ShapeError::MiddleNearFold { dist, clearance, dragged: true } if close(dist, 2.0, 1e-9) && clearance == 5.0), "{e:?}");
        assert!(truncate(&uneven, 100., 4., 1.).is_ok(), "with 1 mm clearance it fits");
        let tall_top = poly(&[(10., 10.), (50., 10.), (50., 101.), (10., 101.)]);
        let e = truncate(&tall_top, 100., 4., 2.).expect_err("bottom too close to the fold");
        assert_eq!(e, ShapeError::NotReaching { clearance: 2.0 }, "the bottom reaches 1 mm below the fold: {e}");
        // An hourglass pinched at the fold.
        let pinch = poly(&[(10., 60.), (50., 60.), (30.5, 100.), (50., 140.), (10., 140.), (29.5, 100.)]);
        let e = truncate(&pinch, 100., 4., 2.).expect_err("pinched at the fold");
        assert!(matches!(e, ShapeError::TooNarrow { across: Across::AtFold, width, .. } if close(width, 1.0, 1e-6)), "{e:?}");
    }

    // --- hand-drawn strokes: closing, tremor, pinches; hinges that hold ---

    fn ring(cx: f64, cy: f64, rx: f64, ry: f64, n: usize, turns: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * turns * k as f64 / n as f64;
                Point::new(cx + rx * a.cos(), cy + ry * a.sin())
            })
            .collect()
    }

    #[test]
    fn an_overshooting_stroke_is_closed_where_it_passes_its_start() {
        // 1.1 turns: the last tenth runs back along the start, 0.2 mm outside it.
        let mut pts = ring(50.0, 50.0, 10.0, 10.0, 110, 1.1);
        for p in pts.iter_mut().skip(100) {
            *p = Point::new(50.0 + (p.x - 50.0) * 1.02, 50.0 + (p.y - 50.0) * 1.02);
        }
        let closed = close_stroke(&pts, 15.0, 3.0);
        assert!(closed.len() < pts.len() && closed.len() >= 95, "about one turn is kept: {} of {}", closed.len(), pts.len());
        let (first, last) = (closed[0], closed[closed.len() - 1]);
        assert!((first - last).hypot() < 1.0, "it closes where its ends meet: {first:?} {last:?}");
        // The first sample kept lies past the last one along the stroke: no step back.
        let ahead = (first - last).dot(closed[1] - first);
        assert!(ahead > 0.0, "the closing step runs forward ({ahead})");
        // A stroke with a 2 mm gap is left as it is.
        let gap = ring(50.0, 50.0, 10.0, 10.0, 100, 0.97);
        assert_eq!(close_stroke(&gap, 15.0, 3.0).len(), gap.len(), "a gap is left for the spline to close");
        // Too few samples or bad limits: unchanged, no panic.
        assert_eq!(close_stroke(&gap[..5], 15.0, 3.0).len(), 5, "short strokes are left alone");
        assert_eq!(close_stroke(&gap, f64::NAN, 3.0).len(), gap.len(), "a NaN window leaves it alone");
    }

    #[test]
    fn the_tremor_estimate_follows_the_jitter_and_not_the_curvature() {
        let clean = ring(60.0, 60.0, 20.0, 12.0, 120, 1.0);
        let t0 = stroke_tremor(&clean);
        assert!(t0 < 0.005, "a clean ellipse has no tremor: {t0}");
        // Sparse samples of a tight curve are still no tremor (the prediction follows curvature).
        let sparse = ring(60.0, 60.0, 8.0, 8.0, 30, 1.0);
        assert!(stroke_tremor(&sparse) < 0.02, "sparse samples of a circle: {}", stroke_tremor(&sparse));
        let mut rng = crate::testing::Rng::new(7);
        for sigma in [0.05, 0.15, 0.3] {
            let noisy: Vec<Point> = clean
                .iter()
                .map(|p| {
                    // Roughly normal: the sum of four uniforms, scaled to deviation sigma.
                    let mut g = || (0..4).map(|_| rng.range(-1.0, 1.0)).sum::<f64>() * (0.75f64).sqrt() * sigma;
                    Point::new(p.x + g(), p.y + g())
                })
                .collect();
            let t = stroke_tremor(&noisy);
            assert!(t > 0.6 * sigma && t < 1.5 * sigma, "jitter of deviation {sigma}: estimated {t}");
        }
        assert_eq!(stroke_tremor(&clean[..5]), 0.0, "too few samples: none");
    }

    #[test]
    fn smoothing_takes_the_jitter_out_and_moves_no_sample_past_its_limit() {
        let clean = ring(60.0, 60.0, 20.0, 12.0, 150, 1.0);
        let mut rng = crate::testing::Rng::new(3);
        let noisy: Vec<Point> = clean.iter().map(|p| Point::new(p.x + rng.range(-0.3, 0.3), p.y + rng.range(-0.3, 0.3))).collect();
        let smooth = smooth_stroke(&noisy, 3, 0.25);
        let moved = smooth.iter().zip(&noisy).map(|(a, b)| (*a - *b).hypot()).fold(0.0, f64::max);
        assert!(moved <= 0.25 + 1e-12, "no sample moves more than the limit: {moved}");
        let (before, after) = (stroke_tremor(&noisy), stroke_tremor(&smooth));
        assert!(after < 0.5 * before, "the tremor is at least halved: {before} -> {after}");
        // The shape does not shrink: the area stays within 1%.
        let area = |pts: &[Point]| geom::ring_area(pts).abs();
        let (a0, a1) = (area(&clean), area(&smooth));
        assert!((a1 - a0).abs() < 0.01 * a0, "area {a0} -> {a1}");
    }

    #[test]
    fn a_narrow_neck_is_widened_and_a_round_stroke_is_left_alone() {
        // An hourglass of samples whose waist is 0.4 mm wide.
        let mut pts = vec![];
        for k in 0..=40 {
            let y = 40.0 + k as f64;
            let half = 0.2 + 0.02 * (y - 60.0).powi(2);
            pts.push(Point::new(50.0 + half, y));
        }
        for k in (0..=40).rev() {
            let y = 40.0 + k as f64;
            let half = 0.2 + 0.02 * (y - 60.0).powi(2);
            pts.push(Point::new(50.0 - half, y));
        }
        let (wide, moved) = widen_pinches(&pts, 1.2, 2.41);
        assert!(moved, "the neck is widened");
        let waist = wide
            .iter()
            .take(41)
            .map(|p| wide.iter().skip(41).map(|q| (*p - *q).hypot()).fold(f64::INFINITY, f64::min))
            .fold(f64::INFINITY, f64::min);
        assert!(waist >= 1.0, "the two sides end up at least the clearance apart: {waist}");
        let far = wide.iter().zip(&pts).map(|(a, b)| (*a - *b).hypot()).fold(0.0, f64::max);
        assert!(far < 0.8, "no sample moves much more than the neck lacked: {far}");
        let round = ring(60.0, 60.0, 10.0, 10.0, 100, 1.0);
        let (same, moved) = widen_pinches(&round, 1.2, 2.41);
        assert!(!moved && same == round, "a round stroke has nothing to widen");
    }

    fn hinges(t: &Truncation) -> (f64, f64) {
        (t.top.2 - t.top.1, t.bottom.2 - t.bottom.1)
    }

    #[test]
    fn hinges_are_a_good_share_of_the_width_where_the_shape_allows() {
        // A 20 × 30 mm ellipse across the fold: the old rule's hinges are 1 mm.
        let e = circle_spline(0.0, 0.0, 1.0, 48);
        let e = Affine::new([10.0, 0.0, 0.0, 15.0, 74.0, 105.0]) * e;
        let old = truncate(&e, 105.0, 1.0, 1.0).expect("the old rule cuts it");
        assert!(close(hinges(&old).0, 1.0, 1e-6), "the old rule: 1 mm hinges {:?}", hinges(&old));
        let t = truncate_hinged(&e, 105.0, None, None, 1.0, 1.0).expect("it folds");
        let w = 2.0 * 10.0;
        let target = hinge_target(&e).expect("a closed shape");
        assert!(close(target, HINGE_SHARE * w, 0.05), "the target is {HINGE_SHARE} of the width: {target}");
        let (top, bottom) = hinges(&t);
        assert!(close(top, target, 1e-6) && close(bottom, target, 1e-6), "both hinges {top} {bottom} are the target {target}");
        assert!(top >= (w / 3.0).max(MIN_HINGE), "at least a third of the width and 5 mm: {top}");
        // The middle fold follows the parallelogram rule.
        assert!(close(t.middle.0, t.top.0 + (t.bottom.0 - 105.0), 1e-9), "parallelogram rule");
        // A small shape: 5 mm hinges where 0.4 of it would be less.
        let small = Affine::new([4.0, 0.0, 0.0, 6.0, 74.0, 105.0]) * circle_spline(0.0, 0.0, 1.0, 48);
        let t = truncate_hinged(&small, 105.0, None, None, 1.0, 1.0).expect("a small ellipse folds");
        assert!(hinges(&t).0 >= MIN_HINGE - 1e-6 && hinges(&t).1 >= MIN_HINGE - 1e-6, "5 mm hinges: {:?}", hinges(&t));
    }

    #[test]
    fn a_thin_spike_gets_the_widest_hinge_it_has() {
        // A 40 mm body below the fold with a 3 mm chimney rising above it: above the fold the
        // widest chord is the chimney's 3 mm.
        let shape = poly(&[(40.0, 130.0), (80.0, 130.0), (80.0, 106.0), (61.5, 106.0), (61.5, 80.0), (58.5, 80.0), (58.5, 106.0), (40.0, 106.0)]);
        let t = truncate_hinged(&shape, 105.0, None, None, 1.0, 1.0).expect("it folds");
        let (top, bottom) = hinges(&t);
        assert!(close(top, 3.0, 1e-6), "the top hinge is the chimney's whole width: {top}");
        assert!(close(t.top.0, 80.0, 1e-6), "as high as it has that width: {}", t.top.0);
        assert!(bottom >= HINGE_SHARE * 40.0 - 1e-6, "the bottom hinge is the target: {bottom}");
    }

    #[test]
    fn every_shape_the_old_rule_accepts_is_accepted_with_a_shorter_hinge_no_shorter() {
        let mut rng = crate::testing::Rng::new(11);
        let mut both = 0;
        for _ in 0..200 {
            let n = 5 + rng.below(8);
            let pts: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    let r = rng.range(5.0, 30.0);
                    (74.0 + r * a.cos(), 100.0 + rng.range(-3.0, 10.0) + r * a.sin())
                })
                .collect();
            let shape = poly(&pts);
            let Ok(old) = truncate(&shape, 105.0, 1.0, 1.0) else { continue };
            let new = truncate_hinged(&shape, 105.0, None, None, 1.0, 1.0);
            let new = new.unwrap_or_else(|e| panic!("the old rule accepts {pts:?}, the new refuses: {e}"));
            let (a, b) = (hinges(&old), hinges(&new));
            assert!(b.0.min(b.1) >= a.0.min(a.1) - 1e-9, "the shorter hinge is no shorter: {a:?} -> {b:?} for {pts:?}");
            both += 1;
        }
        assert!(both > 50, "enough random shapes were tried: {both}");
    }

    #[test]
    fn dragged_folds_override_the_hinge_rule() {
        let e = Affine::new([10.0, 0.0, 0.0, 15.0, 74.0, 105.0]) * circle_spline(0.0, 0.0, 1.0, 48);
        // A top fold dragged near the top, where the chord is about 3 mm (the free bottom fold
        // puts the middle fold 1.05 mm above the driving fold): accepted as dragged.
        let t = truncate_hinged(&e, 105.0, Some(90.2), None, 1.0, 1.0).expect("a short dragged fold is no refusal");
        assert!(close(t.top.0, 90.2, 1e-9), "the dragged top fold stays where it was dragged: {}", t.top.0);
        assert!(hinges(&t).0 < MIN_HINGE, "and is short: {}", hinges(&t).0);
        // Where the chord is under 1 mm it is still refused.
        let e2 = truncate_hinged(&e, 105.0, Some(90.0 + 1e-4), None, 1.0, 1.0);
        assert!(e2.is_err_and(|e| matches!(e, ShapeError::FoldShort { side: Side::Top, .. })), "a dragged fold shorter than paper allows is refused");
    }

    #[test]
    fn a_bump_touching_the_top_folds_line_beside_a_spike_moves_the_fold() {
        // Found by the property test: a wobbly star whose part above the fold is a thin spike and
        // a bump; the spike's widest chord was level with the bump's tip, which then touched the
        // top fold's line from below (drawn as a polyline, 1.7 µm behind the backdrop at 90°).
        let points: Vec<[f64; 2]> = vec![[142.5549310931878, 112.58897360266619], [142.31627829831953, 114.55445619926823], [141.6141895466849, 116.4057120915943], [140.4894676845401, 118.0351530162238], [139.00747745831538, 119.34808178939404], [137.2543467531436, 120.26819576311027], [135.33196115323855, 120.74202125769831], [133.35204272207935, 120.74202125769831], [131.4296571221743, 120.26819576311027], [129.67652641700252, 119.34808178939404], [128.1945361907778, 118.0351530162238], [127.069814328633, 116.40571209159431], [126.36772557699835, 114.55445619926823], [122.33434557710825, 112.58897360266619], [126.36772557699835, 110.62349100606416], [127.069814328633, 108.77223511373808], [128.1945361907778, 107.14279418910857], [129.67652641700252, 105.82986541593833], [131.4296571221743, 104.9097514422221], [132.95877659142178, 101.19708796936047], [135.33196115323855, 104.43592594763406], [137.46079335600552, 104.36539648836622], [140.56396394829952, 103.5749054380317], [141.119194124699, 106.5849052449845], [141.6141895466849, 108.77223511373808], [142.31627829831953, 110.62349100606414]];
        let path = crate::sketch::freeform_path(&points).expect("the stroke fits");
        let t = truncate_hinged(&path, 105.0, None, None, 1.0, 1.0).expect("it is truncated");
        for seg in t.left.iter().chain(&t.right) {
            let b = ParamCurveExtrema::bounding_box(seg);
            let turns_up = b.y0 < seg.start().y - 1e-9;
            assert!(!turns_up || b.y0 >= t.top.0 + FOLD_LINE_MARGIN - 1e-9, "a side cut comes back to the top fold's line: {b:?}, top {}", t.top.0);
        }
        let mut d = crate::design::Design::new(148.0, 210.0);
        d.features.push(crate::design::FeatureSpec::Freeform { points });
        if let Ok(m) = crate::model::Model::solve(&d) {
            for theta in crate::model::CHECK_ANGLES {
                let v = crate::check::invariants(&m, theta);
                assert!(v.is_empty(), "at {theta}°: {v:?}");
            }
        }
    }
}
