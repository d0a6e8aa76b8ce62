//! Truncation of a shape that spans a fold into a pop-up: top, middle and bottom folds and the
//! two side cuts ([`truncate`], [`truncate_at`], [`truncate_hinged`]), with the hinge rule
//! ([`MIN_HINGE`], [`HINGE_SHARE`]) and the corner rules for the middle fold. Sheet coordinates
//! in mm, y down (see [`super`]); its tests are in `truncate_tests.rs` beside it.

use super::*;

/// The hinge target sits this far under the widest chord seen (mm), so that the search finds
/// where it was seen.
const UNDER_WIDEST: f64 = 1e-7;
/// A side cut's middle may stray this far past its top or bottom fold by rounding (mm).
const MID_SLACK: f64 = 1e-7;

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
pub(super) const FOLD_LINE_MARGIN: f64 = 1.2 * geom::FLATTEN_TOL;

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
    let numbers =
        fold_y.is_finite() && min_len.is_finite() && clearance.is_finite() && min_len >= 0.0 && clearance >= 0.0;
    let dragged = top.into_iter().chain(bottom).count();
    if !numbers
        || dragged == 2
        || top.is_some_and(|y| !y.is_finite())
        || bottom.is_some_and(|y| !y.is_finite())
        || !spans(shape, fold_y)
    {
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
            Err(ChordMiss { widest: Some(w) }) => (w - UNDER_WIDEST).max(min_len),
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
        Some(y) => override_fold(sec, true, y, fold_y, min_len, clearance)?,
        None => sec.first_chord(fold_y - clearance, hinge[0]).map_err(|m| miss(m, Across::AboveFold))?,
    };
    let bottom_y = match bottom {
        Some(y) => override_fold(sec, false, y, fold_y, min_len, clearance)?,
        None => -flipped.first_chord(-(fold_y + clearance), hinge[1]).map_err(|m| miss(m, Across::BelowFold))?,
    };
    let (dx0, dx1) = sec.chord(fold_y).ok_or(ShapeError::SplitAtFold)?;
    if dx1 - dx0 < min_len {
        return Err(ShapeError::TooNarrow { across: Across::AtFold, width: dx1 - dx0, needs: min_len });
    }
    let corners = corner_heights(sec, segs);
    let split_margin = if search { clearance } else { 0.0 };
    let rules =
        MiddleRules { sec, fold: fold_y, min_len, hinge: hinge[0], clearance, split_margin, corners: corners.clone() };
    let overridden = top.is_some() || bottom.is_some();
    let flipped_rules = || MiddleRules {
        sec: flipped,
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
        Err(MidFail::Split | MidFail::Narrow(_))
            if !overridden
                && search
                && let Some(found) = moved(top_y, bottom_y) =>
        {
            found
        }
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
            let level =
                [(top_y, 2.0 * fold_y - top_y), (2.0 * fold_y - bottom_y, bottom_y)].into_iter().find_map(|(t, b)| {
                    let t = override_fold(sec, true, t, fold_y, hinge[0], clearance).ok()?;
                    let b = override_fold(sec, false, b, fold_y, hinge[1], clearance).ok()?;
                    rules.middle(t, b).ok().map(|m| (t, b, m))
                });
            match level.or_else(|| if search { moved(top_y, bottom_y) } else { None }) {
                Some(found) => found,
                None => {
                    return Err(
                        MidFail::Fold((top_y + bottom_y - 2.0 * fold_y).abs()).message(clearance, min_len, false)
                    );
                }
            }
        }
        Err(e) => return Err(e.message(clearance, min_len, overridden)),
    };
    let internal = |at: FoldAt| ShapeError::NotSimple { at };
    let (tx0, tx1) = sec.chord(top_y).ok_or(internal(FoldAt::Top))?;
    let (bx0, bx1) = sec.chord(bottom_y).ok_or(internal(FoldAt::Bottom))?;
    let (mx0, mx1) = sec.chord(mid_y).ok_or(internal(FoldAt::Middle))?;
    let (left, right) = side_cuts(sec, top_y, bottom_y, [tx0, tx1, bx0, bx1])?;
    // The side cuts stay between the top and bottom folds (a cut rising past the top fold would
    // put paper behind the backdrop): a bump that reaches past a fold's line beside the fold's
    // chord, by less than the cross-section's tolerances tell, is caught here.
    let past = left
        .iter()
        .chain(&right)
        .map(ParamCurveExtrema::bounding_box)
        .fold(0.0f64, |worst, b| worst.max(top_y - b.y0).max(b.y1 - bottom_y));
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
            let up = b.y0 < seg.start().y - geom::LEN_ZERO && b.y0 < top_y + FOLD_LINE_MARGIN;
            let down = b.y1 > seg.end().y + geom::LEN_ZERO && b.y1 > bottom_y - FOLD_LINE_MARGIN;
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
fn override_fold(
    sec: &Section,
    is_top: bool,
    y: f64,
    fold: f64,
    min_len: f64,
    clearance: f64,
) -> Result<f64, ShapeError> {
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
        if let Some((h, d)) =
            self.corner_offenders(t, b, m).map(|h| (h, (m - h).abs())).min_by(|x, y| x.1.total_cmp(&y.1))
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
    let targets =
        [Point::new(xs[0], top), Point::new(xs[1], top), Point::new(xs[2], bottom), Point::new(xs[3], bottom)];
    let mut idx = [0usize; 4];
    for (k, t) in targets.iter().enumerate() {
        let (i, d) = cuts
            .iter()
            .enumerate()
            .map(|(i, c)| (i, (c.3 - *t).hypot()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .ok_or_else(tangled)?;
        if d > EPS {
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
    let reversed =
        |v: Vec<Cut>| -> Vec<Cut> { v.into_iter().rev().map(|(s, t0, t1, p, q)| (s, t1, t0, q, p)).collect() };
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
            if mid < top - MID_SLACK || mid > bottom + MID_SLACK {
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
