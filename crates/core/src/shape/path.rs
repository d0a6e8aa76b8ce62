//! Closed paths: the side and reason types of a shape's refusal ([`ShapeError`]), closed
//! segment lists, orientation ([`orient_ccw`]) and whether a shape spans a fold ([`spans`]).
//! Sheet coordinates in mm, y down (see [`super`]).

use super::*;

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
    BadFold {
        side: Side,
    },
    /// The shape does not reach both sides of the fold.
    NotSpanning,
    /// The shape reaches less than `clearance` above or below the fold.
    NotReaching {
        clearance: f64,
    },
    /// The widest chord `across` is `width` mm, shorter than `needs`.
    TooNarrow {
        across: Across,
        width: f64,
        needs: f64,
    },
    /// Every horizontal line above (below) the fold crosses the outline more than twice.
    NoChord {
        across: Across,
    },
    /// The driving fold crosses the shape in more than one piece.
    SplitAtFold,
    /// No top or bottom fold keeps the middle fold clear of the side cuts' corners.
    CornerEverywhere {
        dist: f64,
        mid: f64,
        corner: f64,
        clearance: f64,
    },
    /// The middle fold `dist` mm from the driving fold (`dragged`: a fold was dragged).
    MiddleNearFold {
        dist: f64,
        clearance: f64,
        dragged: bool,
    },
    /// The middle fold too close to the top or bottom fold.
    MiddleNearEnds {
        clearance: f64,
    },
    /// The middle fold's height crosses the shape in more than one piece.
    MiddleSplit,
    /// The middle fold `dist` mm from a corner of the side cuts.
    MiddleNearCorner {
        mid: f64,
        corner: f64,
        dist: f64,
        clearance: f64,
    },
    /// The outline cannot be cut at a fold: it is not simple.
    NotSimple {
        at: FoldAt,
    },
    /// The outline reaches `past` mm past the top or bottom fold beside it.
    PastFold {
        past: f64,
    },
    /// A side cut comes back to the top or bottom fold's line.
    SideCutBack,
    /// The side cuts cannot be found.
    Tangled,
    /// A dragged fold at `y` above the shape's top.
    FoldAboveShape {
        side: Side,
        y: f64,
        top: f64,
    },
    /// A dragged fold at `y` below the shape's bottom.
    FoldBelowShape {
        side: Side,
        y: f64,
        bottom: f64,
    },
    /// A dragged fold at `y` on the wrong side of the driving fold at `fold`.
    FoldWrongSide {
        side: Side,
        y: f64,
        fold: f64,
    },
    /// A dragged fold only `gap` mm from the driving fold.
    FoldNearFold {
        side: Side,
        y: f64,
        gap: f64,
        clearance: f64,
    },
    /// A dragged fold crossing the shape in more than one piece.
    FoldSplit {
        side: Side,
        y: f64,
    },
    /// A dragged fold only `length` mm long.
    FoldShort {
        side: Side,
        y: f64,
        length: f64,
        needs: f64,
    },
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
            ShapeError::NotSpanning => {
                f.write_str("the shape does not span the fold: it must reach both above and below it")
            }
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
            ShapeError::SideCutBack => {
                f.write_str("a side cut comes back to the top or bottom fold's line beside the fold")
            }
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
pub(super) fn closed_segments(path: &BezPath) -> Result<Vec<PathSeg>, ShapeError> {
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
pub(super) fn path_of(segs: &[PathSeg]) -> BezPath {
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

pub(super) fn signed_area(segs: &[PathSeg]) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::test_shapes::*;
    use kurbo::Shape;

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
}
