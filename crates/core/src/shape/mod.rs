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
//!
//! The module's files: `stroke` (stroke samples and splines), `path` (closed paths and the
//! refusal types), `loops` (self-intersections), `section` (horizontal cross-sections) and
//! `truncate` (the truncation, tested in `truncate_tests`). Everything public is re-exported
//! here: `shape::X` is the path to use.

mod loops;
mod path;
mod section;
mod stroke;
#[cfg(test)]
mod test_shapes;
mod truncate;
#[cfg(test)]
mod truncate_tests;

pub use loops::*;
pub use path::*;
use section::*;
pub use stroke::*;
pub use truncate::*;

use crate::geom::{self, EPS};
use kurbo::{Affine, BezPath, ParamCurve, ParamCurveArclen, ParamCurveArea, ParamCurveExtrema, PathEl, PathSeg, Point};

/// Heights closer than this are the same height (mm).
pub(super) const Y_TOL: f64 = 1e-9;
