//! Feature-level solving: turns each feature the user drew into cuts and fold lines, in drawing
//! order, finding its driving fold and parent and applying the constraints (parallelogram rule
//! for box-like features). Produces the input of the planar graph.
//!
//! A box or shape standing on a slanted fold (a V-fold's diagonal) is worked out in that fold's
//! frame, so its folds are parallel to it: a box is the rectangle square to the fold with the
//! dragged diagonal, a shape is truncated as on a level fold (`Sketch::add_slanted`). One that
//! meets a slanted fold and another fold, only touches it, reaches past its ends or has dragged
//! folds is refused in words. V-folds stand on any straight fold, a V-fold's diagonal included
//! (nested V-folds, [`crate::vfold`]).
//!
//! Outlines (tapped polygons, freehand strokes and their tolerances) are [`crate::outline`],
//! re-exported here. Length: about 1050 lines of code and 160 of tests, over the ~800-line
//! guide: the code is one builder, `impl Sketch` (some 740 lines), whose methods for each kind of
//! feature (boxes, shapes, V-folds, features on slanted folds) share its private state — the
//! fold lines and what occludes them, the spatial index of cuts, the parents — and call each
//! other. Splitting it by feature kind into a `sketch/` folder of `impl Sketch` blocks is the next
//! step; it is not done in this change, since other branches edit this file.

use crate::design::{Card, Design, FeatureOptions, FeatureSpec};
use crate::geom::{self, EPS, MIN_EDGE};
use crate::pairs::SegIndex;
use crate::shape;
use crate::vfold::{self, Diagonal, VFoldGeom};
use kurbo::{Affine, BezPath, Line, ParamCurve, PathSeg, Point, Rect, Shape};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{AABB, RTree};

/// Which fold of its feature a fold line is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FoldRole {
    Master,
    Top,
    Middle,
    Bottom,
    /// One of a V-fold's three diagonals.
    Diagonal(Diagonal),
}

/// How far a fold turns as the card opens.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Joint {
    /// Parallel to the master fold, or a V-fold's middle diagonal: turns by `180° − θ`.
    Parallel,
    /// A V-fold's outer diagonal, at angles `phi` and `theta_b` (radians) from its driving fold:
    /// `tan(ρ/2) = tan(ρ_D/2)·cos((φ−θ_b)/2)/cos((φ+θ_b)/2)` (Glassner's single slit).
    VDiagonal { phi: f64, theta_b: f64 },
}

/// A straight fold line and the parts of it that are not occluded by later features.
#[derive(Clone, Debug)]
pub struct FoldLine {
    pub line: Line,
    pub sense: Sense,
    /// The feature that owns the fold (`None`: the master card).
    pub owner: Option<usize>,
    pub role: FoldRole,
    pub joint: Joint,
    /// The outer V-diagonals `(φ, θ_b)` (radians) between the master fold and the fold this
    /// fold's feature stands on, outermost first: that driving fold turns by the master fold's
    /// `180° − θ` passed through each one's single-slit formula in turn
    /// ([`crate::kinematics::driving_turn`]). Empty for features standing (through any number of
    /// parallel folds) on the master fold.
    pub drive: Vec<(f64, f64)>,
    /// Visible parameter intervals along `line`, sorted and disjoint.
    pub visible: Vec<(f64, f64)>,
}

impl FoldLine {
    fn new(line: Line, sense: Sense, owner: Option<usize>, role: FoldRole) -> FoldLine {
        FoldLine { line, sense, owner, role, joint: Joint::Parallel, drive: vec![], visible: vec![(0.0, 1.0)] }
    }

    pub fn is_horizontal(&self) -> bool {
        (self.line.p0.y - self.line.p1.y).abs() < EPS
    }

    /// Removes `[t0, t1]` from the visible intervals (binary search and splice: O(log n + k)).
    fn occlude(&mut self, t0: f64, t1: f64) {
        let first = self.visible.partition_point(|&(_, b)| b <= t0);
        let last = self.visible.partition_point(|&(a, _)| a < t1);
        if first >= last {
            return;
        }
        let (a, _) = self.visible[first];
        let (_, b) = self.visible[last - 1];
        let mut keep = vec![];
        if a < t0 {
            keep.push((a, t0));
        }
        if b > t1 {
            keep.push((t1, b));
        }
        self.visible.splice(first..last, keep);
    }

    /// Visible intervals that overlap parameters `(t0, t1)` (O(log n + k)).
    pub fn visible_within(&self, t0: f64, t1: f64) -> &[(f64, f64)] {
        let first = self.visible.partition_point(|&(_, b)| b <= t0);
        let last = self.visible.partition_point(|&(a, _)| a < t1).max(first);
        &self.visible[first..last]
    }

    /// Parameter interval of the part of the line inside `r`'s x range (horizontal lines), or
    /// the whole line otherwise.
    fn t_range(&self, r: Rect) -> (f64, f64) {
        if self.is_horizontal() {
            let (a, b) = (self.t_of_x(r.x0), self.t_of_x(r.x1));
            (a.min(b), a.max(b))
        } else {
            (0.0, 1.0)
        }
    }

    fn piece(&self, (a, b): (f64, f64)) -> Line {
        Line::new(self.line.eval(a), self.line.eval(b))
    }

    /// Visible pieces as segments.
    pub fn pieces(&self) -> impl Iterator<Item = Line> + '_ {
        self.visible.iter().map(|&(a, b)| Line::new(self.line.eval(a), self.line.eval(b)))
    }

    /// Parameter of the point of the line nearest `p`.
    pub fn t_of(&self, p: Point) -> f64 {
        let d = self.line.p1 - self.line.p0;
        (p - self.line.p0).dot(d) / d.hypot2()
    }

    /// Parameter of x along a horizontal line.
    fn t_of_x(&self, x: f64) -> f64 {
        (x - self.line.p0.x) / (self.line.p1.x - self.line.p0.x)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Box,
    Polygon,
    Freeform,
    VFold,
}

/// One feature after solving.
#[derive(Clone, Debug)]
pub struct Feature {
    pub index: usize,
    pub kind: Kind,
    /// Closed outline on the sheet.
    pub outline: BezPath,
    pub bbox: Rect,
    /// Spans no fold: cut out of its plane.
    pub hole: bool,
    /// The feature it is drawn on (`None`: the master card).
    pub parent: Option<usize>,
    /// The fold it spans (index into [`Sketch::folds`]).
    pub driving: Option<usize>,
    /// Its own fold lines (top, middle, bottom for box-like features).
    pub folds: Vec<usize>,
    /// Its cuts.
    pub cuts: Vec<PathSeg>,
    /// Nesting depth: features on the master fold have depth 1.
    pub depth: usize,
    /// The solved geometry of a V-fold.
    pub vfold: Option<Box<VFoldGeom>>,
    /// Earlier features whose outlines it is drawn over.
    pub over: Vec<usize>,
}

pub use crate::motion::Sense;
use crate::outline::Outlines;
pub use crate::outline::{
    CLOSE_REACH, CLOSE_WINDOW, DRAW_TOL, MAX_FIT_TOL, OutlineError, PINCH_WIDTH, SAMPLE_SPACING, SIMPLIFY_TOL,
    fit_tolerance, freeform_path, polygon_path,
};
use crate::refusal::Side;
pub use crate::refusal::{FeatureRef, Reason, Refusal, Slanted, What};

/// A reason and the places it has (sheet mm), before the refused feature is named.
struct Why(Reason, Vec<Point>);

impl From<Reason> for Why {
    fn from(r: Reason) -> Why {
        Why(r, vec![])
    }
}

impl From<shape::ShapeError> for Why {
    fn from(e: shape::ShapeError) -> Why {
        Why(Reason::Truncation(e), vec![])
    }
}

impl From<vfold::VFoldError> for Why {
    fn from(e: vfold::VFoldError) -> Why {
        Why(Reason::VFold(e), e.places())
    }
}

impl From<OutlineError> for Why {
    fn from(e: OutlineError) -> Why {
        Why(Reason::Outline(e), vec![])
    }
}

/// A top or bottom fold shorter than [`shape::MIN_HINGE`] ([`Sketch::short_hinges`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShortHinge {
    /// The feature (index into [`Sketch::features`]).
    pub feature: usize,
    /// [`FoldRole::Top`] or [`FoldRole::Bottom`].
    pub role: FoldRole,
    /// Its height and length (mm).
    pub y: f64,
    pub length: f64,
}

/// Warnings, in words, for the short hinges of a sketch ([`Sketch::short_hinges`]), e.g.
/// "feature 0 (freeform): its top fold at y = 92.0 is 3.0 mm long; a hinge shorter than 5 mm may
/// tear when the card is folded: move it where the shape is wider". Features are numbered as in
/// the sketch (a model's mirror twins have numbers of their own).
pub fn hinge_warnings(s: &Sketch) -> Vec<String> {
    s.short_hinges()
        .into_iter()
        .map(|h| {
            let kind = match s.features[h.feature].kind {
                Kind::Polygon => "polygon",
                _ => "freeform",
            };
            let which = if h.role == FoldRole::Top { "top" } else { "bottom" };
            format!(
                "feature {} ({kind}): its {which} fold at y = {:.1} is {:.1} mm long; a hinge shorter than {} mm may tear \
                 when the card is folded: move it where the shape is wider",
                h.feature,
                h.y,
                h.length,
                shape::MIN_HINGE
            )
        })
        .collect()
}

/// The card's features and fold lines, in drawing order.
#[derive(Clone, Debug)]
pub struct Sketch {
    pub card: Card,
    pub features: Vec<Feature>,
    pub folds: Vec<FoldLine>,
    index: Index,
}

type Boxed<T> = GeomWithData<Rectangle<[f64; 2]>, T>;

fn boxed<T>(r: Rect, pad: f64, data: T) -> Boxed<T> {
    GeomWithData::new(Rectangle::from_corners([r.x0 - pad, r.y0 - pad], [r.x1 + pad, r.y1 + pad]), data)
}

fn envelope(r: Rect, pad: f64) -> AABB<[f64; 2]> {
    AABB::from_corners([r.x0 - pad, r.y0 - pad], [r.x1 + pad, r.y1 + pad])
}

/// Spatial indices, so that adding a feature costs about log n, not n.
#[derive(Clone, Debug, Default)]
struct Index {
    /// Outline segments: (feature, segment).
    outlines: SegIndex<(usize, usize)>,
    /// One point of each feature's outline.
    corners: RTree<GeomWithData<[f64; 2], usize>>,
    /// Bounding boxes of holes.
    holes: RTree<Boxed<usize>>,
    /// Fold lines (whole; their visible intervals say what is left of them).
    folds: SegIndex<usize>,
}

/// The master card's fold is fold line 0.
pub const MASTER_FOLD: usize = 0;

impl Sketch {
    pub fn new(card: Card) -> Sketch {
        let y = card.height / 2.0;
        let master = FoldLine::new(Line::new((0.0, y), (card.width, y)), Sense::Valley, None, FoldRole::Master);
        let mut s = Sketch { card, features: vec![], folds: vec![master], index: Index::default() };
        s.index
            .folds
            .insert(Rect::from_points(s.folds[MASTER_FOLD].line.p0, s.folds[MASTER_FOLD].line.p1), MASTER_FOLD);
        s
    }

    /// Solve every feature of a design in drawing order (mirror twins are the model's business:
    /// see [`crate::model::Model::solve`]).
    pub fn from_design(design: &Design) -> Result<Sketch, Refusal> {
        let mut s = Sketch::new(design.card);
        Outlines::of(design, |outlines| {
            for (i, f) in design.features.iter().enumerate() {
                s.add_prepared(f, design.options(i), outlines.get(i))?;
            }
            Ok(())
        })?;
        Ok(s)
    }

    /// The top and bottom folds of polygons and freeforms shorter than [`shape::MIN_HINGE`]
    /// (a dragged fold, or the widest a thin shape gives), in feature order: hinges a card may
    /// tear at, for a warning rather than a refusal. See [`hinge_warnings`].
    pub fn short_hinges(&self) -> Vec<ShortHinge> {
        let mut out = vec![];
        for f in &self.features {
            if f.hole || !matches!(f.kind, Kind::Polygon | Kind::Freeform) {
                continue;
            }
            for &k in &f.folds {
                let fold = &self.folds[k];
                let length = fold.line.length();
                if matches!(fold.role, FoldRole::Top | FoldRole::Bottom) && length < shape::MIN_HINGE - geom::LEN_ZERO {
                    out.push(ShortHinge { feature: f.index, role: fold.role, y: fold.line.p0.y, length });
                }
            }
        }
        out
    }

    pub fn sheet(&self) -> Rect {
        Rect::new(0.0, 0.0, self.card.width, self.card.height)
    }

    /// Solve one more feature on top of the others. On refusal the sketch is unchanged.
    pub fn add(&mut self, spec: &FeatureSpec) -> Result<(), Refusal> {
        self.add_with(spec, FeatureOptions::default())
    }

    /// Solve one more feature with its options (dragged folds). On refusal the sketch is unchanged.
    pub fn add_with(&mut self, spec: &FeatureSpec, options: FeatureOptions) -> Result<(), Refusal> {
        self.add_prepared(spec, options, None)
    }

    /// [`Sketch::add_with`], given the freeform's outline if it was computed already
    /// ([`freeform_path`] of its points).
    fn add_prepared(
        &mut self,
        spec: &FeatureSpec,
        options: FeatureOptions,
        outline: Option<Result<BezPath, OutlineError>>,
    ) -> Result<(), Refusal> {
        let index = self.features.len();
        let refuse = |why: Why| Refusal::new(index, spec.kind_name(), why.0).at(why.1);
        let dragged = options.top_fold.is_some() || options.bottom_fold.is_some();
        match spec {
            FeatureSpec::Box { from, to } => {
                let (a, b) = (Point::new(from[0], from[1]), Point::new(to[0], to[1]));
                if let Some(k) = self.slanted_fold_under(a, b).map_err(refuse)? {
                    if dragged {
                        return Err(refuse(Reason::Slanted { what: What::Box, why: Slanted::Dragged }.into()));
                    }
                    return self.add_slanted(index, Kind::Box, k, OnSlanted::Box(a, b)).map_err(refuse);
                }
                let mut r = Rect::from_points((from[0], from[1]), (to[0], to[1]));
                if let Some(y) = options.top_fold {
                    r.y0 = y;
                }
                if let Some(y) = options.bottom_fold {
                    r.y1 = y;
                }
                if r.y0 >= r.y1 {
                    return Err(refuse(Reason::FoldsCrossed { top: r.y0, bottom: r.y1 }.into()));
                }
                self.add_box(index, r).map_err(refuse)
            }
            FeatureSpec::Vfold { .. } if dragged => Err(refuse(Reason::NoFoldsToDrag.into())),
            FeatureSpec::Polygon { points } => {
                let shape = polygon_path(points).map_err(|e| refuse(e.into()))?;
                self.add_shape(index, Kind::Polygon, shape, options).map_err(refuse)
            }
            FeatureSpec::Freeform { points } => {
                let shape = outline.unwrap_or_else(|| freeform_path(points)).map_err(|e| refuse(e.into()))?;
                self.add_shape(index, Kind::Freeform, shape, options).map_err(refuse)
            }
            FeatureSpec::Vfold { cut, point } => self.add_vfold(index, cut, *point).map_err(refuse),
        }
    }

    fn add_box(&mut self, index: usize, r: Rect) -> Result<(), Why> {
        if r.width() < EPS || r.height() < EPS {
            return Err(Reason::DegenerateBox { width: r.width(), height: r.height() }.into());
        }
        if r.width() < MIN_EDGE || r.height() < MIN_EDGE {
            return Err(Reason::TooSmall { what: What::Box, width: r.width(), height: r.height() }.into());
        }
        self.check_on_sheet(r, What::Box)?;
        let outline = r.to_path(0.1);
        let over = self.check_overlaps(&outline, r)?;

        // Folds the box spans: visible horizontal fold pieces strictly between its top and bottom.
        let mut spans: Vec<usize> = vec![];
        for (i, p) in self.pieces_near(r, MIN_EDGE) {
            let f = &self.folds[i];
            if !f.is_horizontal() {
                let seg = PathSeg::Line(p);
                if (0..4).any(|k| !geom::intersections(&seg, &rect_side(r, k)).is_empty()) || r.contains(p.p0) {
                    return Err(Reason::SlantedFold { what: What::Box }.into());
                }
                continue;
            }
            let (a, b) = (p.p0.x.min(p.p1.x), p.p0.x.max(p.p1.x));
            if !(a < r.x1 - EPS && b > r.x0 + EPS) {
                continue;
            }
            let y = f.line.p0.y;
            if y > r.y0 + EPS && y < r.y1 - EPS {
                if !spans.contains(&i) {
                    spans.push(i);
                }
            } else if ((y - r.y0).abs() < MIN_EDGE && (y - r.y0).abs() > EPS)
                || ((y - r.y1).abs() < MIN_EDGE && (y - r.y1).abs() > EPS)
            {
                let (side, edge) =
                    if (y - r.y0).abs() < (y - r.y1).abs() { (Side::Top, r.y0) } else { (Side::Bottom, r.y1) };
                // The place: the middle of the stretch where the edge runs beside the fold.
                let x = 0.5 * (a.max(r.x0) + b.min(r.x1));
                return Err(Why(
                    Reason::NearFold { side, gap: (y - edge).abs(), fold_y: y },
                    vec![Point::new(x, edge), Point::new(x, y)],
                ));
            }
        }
        spans.sort_unstable();
        let spans = self.driving_choice(spans).map_err(|ys| {
            let at = ys.iter().map(|&y| Point::new(r.center().x, y)).collect();
            Why(Reason::SpansFolds { what: What::Box, ys }, at)
        })?;
        let Some(&driving) = spans.first() else {
            // A hole in whatever plane holds it.
            let parent = self.innermost_container(r);
            let depth = parent.map_or(0, |p| self.features[p].depth);
            self.occlude_under(&outline, r);
            self.push_feature(Feature {
                index,
                kind: Kind::Box,
                outline,
                bbox: r,
                hole: true,
                parent,
                driving: None,
                folds: vec![],
                cuts: (0..4).map(|k| rect_side(r, k)).collect(),
                depth,
                vfold: None,
                over,
            });
            return Ok(());
        };
        let d = &self.folds[driving];
        // The box must lie across one visible piece of the fold.
        // Its sides must cross the fold it spans, or rest on earlier features drawn over it.
        let (t0, t1) = d.t_range(r);
        let on_fold = |x: f64| {
            let t = d.t_of_x(x);
            d.visible_within(t - geom::T_EXACT, t + geom::T_EXACT).iter().any(|&(a, b)| a <= t && t <= b)
        };
        let under = |x: f64| {
            let p = Point::new(x, d.line.p0.y);
            self.features.iter().any(|f| f.bbox.contains(p) && f.outline.winding(p) != 0)
        };
        if d.visible_within(t0, t1).is_empty() || !(on_fold(r.x0) || under(r.x0)) || !(on_fold(r.x1) || under(r.x1)) {
            // The place: the side that leaves the fold.
            let x = if on_fold(r.x0) || under(r.x0) { r.x1 } else { r.x0 };
            return Err(Why(Reason::PastFoldEnd { fold_y: d.line.p0.y }, vec![Point::new(x, d.line.p0.y)]));
        }
        let yd = d.line.p0.y;
        let sense = d.sense;
        let parent = d.owner;
        let ym = r.y0 + (r.y1 - yd);
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, r);
        let mut folds = vec![];
        let drive = self.drive_through(driving);
        for (y, role, s) in
            [(r.y0, FoldRole::Top, sense), (ym, FoldRole::Middle, sense.opposite()), (r.y1, FoldRole::Bottom, sense)]
        {
            let f = FoldLine {
                drive: drive.clone(),
                ..FoldLine::new(Line::new((r.x0, y), (r.x1, y)), s, Some(index), role)
            };
            folds.push(self.add_fold(f));
        }
        self.push_feature(Feature {
            index,
            kind: Kind::Box,
            outline,
            bbox: r,
            hole: false,
            parent,
            driving: Some(driving),
            folds,
            cuts: vec![rect_side(r, 1), rect_side(r, 3)],
            depth,
            vfold: None,
            over,
        });
        Ok(())
    }

    /// The driving fold among the folds a new feature spans: drawn over other features, it stands
    /// on the outermost fold (the one least deep in the feature tree) and hides the others inside
    /// its outline. Two at the same depth are ambiguous (their heights are returned).
    fn driving_choice(&self, spans: Vec<usize>) -> Result<Vec<usize>, Vec<f64>> {
        let depth = |f: usize| self.folds[f].owner.map_or(0, |o| self.features[o].depth);
        let Some(best) = spans.iter().map(|&f| depth(f)).min() else { return Ok(spans) };
        let outer: Vec<usize> = spans.iter().copied().filter(|&f| depth(f) == best).collect();
        if outer.len() > 1 {
            return Err(outer.iter().map(|&i| self.folds[i].line.p0.y).collect());
        }
        Ok(outer)
    }

    fn push_feature(&mut self, f: Feature) {
        for (k, seg) in f.outline.segments().enumerate() {
            self.index.outlines.insert(Shape::bounding_box(&seg), (f.index, k));
        }
        if let Some(seg) = f.outline.segments().next() {
            let p = seg.start();
            self.index.corners.insert(GeomWithData::new([p.x, p.y], f.index));
        }
        if f.hole {
            self.index.holes.insert(boxed(f.bbox, 0.0, f.index));
        }
        self.features.push(f);
    }

    fn add_fold(&mut self, f: FoldLine) -> usize {
        let i = self.folds.len();
        self.folds.push(f);
        self.index.folds.insert(Rect::from_points(self.folds[i].line.p0, self.folds[i].line.p1), i);
        i
    }

    fn occlude(&mut self, fold: usize, t0: f64, t1: f64) {
        self.folds[fold].occlude(t0, t1);
    }

    /// A new feature is drawn on top of the others and may overlap them, but not a hole (there
    /// is no paper there to fold), not from inside one, and not so as to hide an earlier feature
    /// completely.
    fn check_overlaps(&self, outline: &BezPath, r: Rect) -> Result<Vec<usize>, Why> {
        let mut crossed: Vec<usize> = vec![];
        for t in outline.segments() {
            for (fi, k) in self.index.outlines.query(Shape::bounding_box(&t).inflate(EPS, EPS)) {
                if crossed.contains(&fi) {
                    continue;
                }
                let Some(s) = self.features[fi].outline.segments().nth(k) else { continue };
                let hits = geom::intersections(&s, &t);
                if let Some(h) = hits.first() {
                    if self.features[fi].hole {
                        return Err(Why(Reason::OverlapsHole { hole: FeatureRef::new(fi) }, vec![s.eval(h.0)]));
                    }
                    crossed.push(fi);
                }
            }
        }
        for e in self.index.corners.locate_in_envelope(envelope(r, EPS)) {
            let c = e.geom();
            if !crossed.contains(&e.data) && outline.winding(Point::new(c[0], c[1])) != 0 {
                return Err(Why(Reason::HidesFeature { other: FeatureRef::new(e.data) }, vec![Point::new(c[0], c[1])]));
            }
        }
        let Some(c) = outline.segments().next().map(|s| s.start()) else { return Ok(crossed) };
        for e in self.index.holes.locate_all_at_point([c.x, c.y]) {
            let f = &self.features[e.data];
            if f.outline.winding(c) != 0 {
                return Err(Why(Reason::InsideHole { hole: FeatureRef::new(f.index) }, vec![c]));
            }
        }
        crossed.sort_unstable();
        Ok(crossed)
    }

    /// Hide what earlier features left inside a new outline: fold pieces and cuts strictly inside
    /// it are occluded (pieces on its boundary stay, to merge with its own edges).
    fn occlude_under(&mut self, outline: &BezPath, r: Rect) {
        let q = r.inflate(EPS, EPS);
        for f in self.index.folds.query(q) {
            // Most folds near the outline have nothing visible under it (nested features hide
            // their parents' folds): a binary search says so before any geometry.
            let (a, b) = self.folds[f].t_range(q);
            if self.folds[f].visible_within(a, b).is_empty() {
                continue;
            }
            for (t0, t1) in inside_intervals(&PathSeg::Line(self.folds[f].line), outline) {
                self.occlude(f, t0, t1);
            }
        }
        let near: Vec<usize> = self
            .index
            .outlines
            .query(q)
            .into_iter()
            .map(|(fi, _)| fi)
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        for fi in near {
            let cuts = std::mem::take(&mut self.features[fi].cuts);
            let mut kept = vec![];
            for c in cuts {
                let mut last = 0.0;
                let mut ts: Vec<f64> =
                    outline.segments().flat_map(|o| geom::intersections(&c, &o).into_iter().map(|h| h.0)).collect();
                ts.push(1.0);
                ts.sort_by(f64::total_cmp);
                for t in ts {
                    if t - last < geom::T_SAME {
                        continue;
                    }
                    let piece = c.subsegment(last..t);
                    if !strictly_inside(piece.eval(0.5), outline) {
                        kept.push(piece);
                    }
                    last = t;
                }
            }
            self.features[fi].cuts = kept;
        }
    }

    fn check_on_sheet(&self, r: Rect, what: What) -> Result<(), Why> {
        let sheet = self.sheet();
        // The place: the middle of the feature's side nearest the sheet's edge, on that edge.
        let near = || {
            let c = r.center();
            let sides = [
                (r.x0 - sheet.x0, Point::new(r.x0, c.y), Point::new(sheet.x0, c.y)),
                (r.y0 - sheet.y0, Point::new(c.x, r.y0), Point::new(c.x, sheet.y0)),
                (sheet.x1 - r.x1, Point::new(r.x1, c.y), Point::new(sheet.x1, c.y)),
                (sheet.y1 - r.y1, Point::new(c.x, r.y1), Point::new(c.x, sheet.y1)),
            ];
            let (_, p, q) = sides.into_iter().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap_or((0.0, c, c));
            vec![p, q]
        };
        if r.x0 < -EPS || r.y0 < -EPS || r.x1 > sheet.x1 + EPS || r.y1 > sheet.y1 + EPS {
            return Err(Why(Reason::OffSheet { what, rect: r, sheet: (sheet.x1, sheet.y1) }, near()));
        }
        let margin = (r.x0 - sheet.x0).min(r.y0 - sheet.y0).min(sheet.x1 - r.x1).min(sheet.y1 - r.y1);
        if margin < MIN_EDGE - EPS {
            return Err(Why(Reason::NearSheetEdge { what, margin: margin.max(0.0) }, near()));
        }
        Ok(())
    }

    /// Visible fold pieces near `r` (grown by `pad`): (fold, piece).
    fn pieces_near(&self, r: Rect, pad: f64) -> Vec<(usize, Line)> {
        let q = r.inflate(pad, pad);
        self.index
            .folds
            .query(q)
            .into_iter()
            .flat_map(|f| {
                let fold = &self.folds[f];
                let (t0, t1) = fold.t_range(q);
                fold.visible_within(t0, t1).iter().map(move |&iv| (f, fold.piece(iv)))
            })
            .collect()
    }

    /// A polygon or smoothed freeform: a pop-up when it spans one fold (truncated to get its
    /// folds), a hole when it spans none.
    fn add_shape(&mut self, index: usize, kind: Kind, shape: BezPath, options: FeatureOptions) -> Result<(), Why> {
        let r = Shape::bounding_box(&shape);
        let what = if kind == Kind::Polygon { What::Polygon } else { What::Shape };
        if r.width() < MIN_EDGE || r.height() < MIN_EDGE {
            return Err(Reason::TooSmall { what, width: r.width(), height: r.height() }.into());
        }
        self.check_on_sheet(r, what)?;
        let segs: Vec<PathSeg> = shape.segments().collect();
        let mut spans: Vec<usize> = vec![];
        let (mut meeting, mut slanted): (Vec<usize>, Vec<usize>) = (vec![], vec![]);
        for (i, piece) in self.pieces_near(r, 0.0) {
            let seg = PathSeg::Line(piece);
            let meets =
                segs.iter().any(|s| !geom::intersections(s, &seg).is_empty()) || shape.winding(piece.eval(0.5)) != 0;
            if !meets {
                continue;
            }
            if !meeting.contains(&i) {
                meeting.push(i);
            }
            if !self.folds[i].is_horizontal() {
                if !slanted.contains(&i) {
                    slanted.push(i);
                }
                continue;
            }
            if shape::spans(&shape, self.folds[i].line.p0.y) && !spans.contains(&i) {
                spans.push(i);
            }
        }
        if let Some(&k) = slanted.first() {
            if meeting.len() > 1 {
                return Err(Reason::Slanted { what, why: Slanted::MeetsOthers { others: meeting.len() - 1 } }.into());
            }
            if options.top_fold.is_some() || options.bottom_fold.is_some() {
                return Err(Reason::Slanted { what, why: Slanted::Dragged }.into());
            }
            return self.add_slanted(index, kind, k, OnSlanted::Shape(shape));
        }
        spans.sort_unstable();
        let spans = self.driving_choice(spans).map_err(|ys| {
            let at = ys.iter().map(|&y| Point::new(r.center().x, y)).collect();
            Why(Reason::SpansFolds { what, ys }, at)
        })?;
        let Some(&driving) = spans.first() else {
            if options.top_fold.is_some() || options.bottom_fold.is_some() {
                return Err(Reason::HoleHasNoFolds.into());
            }
            let over = self.check_overlaps(&shape, r)?;
            let parent = self.innermost_container(r);
            let depth = parent.map_or(0, |p| self.features[p].depth);
            self.occlude_under(&shape, r);
            self.push_feature(Feature {
                index,
                kind,
                outline: shape,
                bbox: r,
                hole: true,
                parent,
                driving: None,
                folds: vec![],
                cuts: segs,
                depth,
                vfold: None,
                over,
            });
            return Ok(());
        };
        let d = &self.folds[driving];
        let yd = d.line.p0.y;
        let t = shape::truncate_hinged(&shape, yd, options.top_fold, options.bottom_fold, MIN_EDGE, MIN_EDGE)?;
        let (t0, t1) = (d.t_of_x(t.driving.0), d.t_of_x(t.driving.1));
        let (t0, t1) = (t0.min(t1), t0.max(t1));
        if d.visible_within(t0, t1).is_empty() {
            return Err(Reason::PastFoldEnd { fold_y: yd }.into());
        }
        let outline = t.outline.clone();
        let tr = Shape::bounding_box(&outline);
        let over = self.check_overlaps(&outline, tr)?;
        let sense = d.sense;
        let parent = d.owner;
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, tr);
        let mut folds = vec![];
        for ((y, x0, x1), role, s) in [
            (t.top, FoldRole::Top, sense),
            (t.middle, FoldRole::Middle, sense.opposite()),
            (t.bottom, FoldRole::Bottom, sense),
        ] {
            let f = FoldLine {
                drive: self.drive_through(driving),
                ..FoldLine::new(Line::new((x0, y), (x1, y)), s, Some(index), role)
            };
            folds.push(self.add_fold(f));
        }
        let mut cuts = t.left.clone();
        cuts.extend(t.right.iter().copied());
        self.push_feature(Feature {
            index,
            kind,
            outline,
            bbox: tr,
            hole: false,
            parent,
            driving: Some(driving),
            folds,
            cuts,
            depth,
            vfold: None,
            over,
        });
        Ok(())
    }

    /// A V-fold: a cut crossing one fold once and a point on that fold.
    fn add_vfold(&mut self, index: usize, cut: &[[f64; 2]], point: [f64; 2]) -> Result<(), Why> {
        let pts: Vec<Point> = cut.iter().map(|p| Point::new(p[0], p[1])).collect();
        if pts.len() < 2 {
            return Err(Reason::VFoldCutTooShort.into());
        }
        let segs: Vec<PathSeg> =
            vfold::polyline(&pts).into_iter().filter(|s| (s.end() - s.start()).hypot() > EPS).collect();
        if segs.is_empty() {
            return Err(Reason::VFoldCutTooShort.into());
        }
        let mut r = Rect::from_points(pts[0], pts[0]);
        for p in &pts {
            r = r.union_pt(*p);
        }
        r = r.union_pt(Point::new(point[0], point[1]));
        self.check_on_sheet(r, What::VFold)?;
        let mut crossed: Vec<usize> = vec![];
        for (i, piece) in self.pieces_near(r, 0.0) {
            let seg = PathSeg::Line(piece);
            if segs.iter().any(|s| !geom::intersections(s, &seg).is_empty()) && !crossed.contains(&i) {
                crossed.push(i);
            }
        }
        let driving = match crossed.as_slice() {
            [] => return Err(Reason::VFoldCrossesNoFold.into()),
            [one] => *one,
            many => {
                return Err(Reason::VFoldCrossesFolds { folds: many.len() }.into());
            }
        };
        let d = &self.folds[driving];
        let g = vfold::solve(d.line, d.sense, &segs, Point::new(point[0], point[1]), MIN_EDGE)?;
        // On another V-fold's diagonal (a nested V-fold), the point and the crossing keep clear
        // of that V-fold's point, where its folds meet.
        if let FoldRole::Diagonal(_) = d.role {
            let apex = d.line.p0;
            for (what, x) in [("point", g.p), ("cut", g.q)] {
                let gap = (x - apex).hypot();
                if gap < MIN_EDGE {
                    let why = Slanted::NearParentPoint { part: what, gap };
                    return Err(Why(Reason::Slanted { what: What::VFold, why }, vec![x, apex]));
                }
            }
        }
        let (tp, tq) = (d.t_of(g.p), d.t_of(g.q));
        let (t0, t1) = (tp.min(tq), tp.max(tq));
        if !d.visible_within(t0, t1).iter().any(|&(a, b)| a <= t0 + geom::T_EXACT && b >= t1 - geom::T_EXACT) {
            return Err(Reason::VFoldAcrossStretches.into());
        }
        let mut outline = BezPath::new();
        outline.move_to(g.p);
        outline.line_to(g.a_end);
        for s in &segs {
            match s {
                PathSeg::Line(l) => outline.line_to(l.p1),
                PathSeg::Quad(q) => outline.quad_to(q.p1, q.p2),
                PathSeg::Cubic(c) => outline.curve_to(c.p1, c.p2, c.p3),
            }
        }
        outline.close_path();
        let br = Shape::bounding_box(&outline);
        let over = self.check_overlaps(&outline, br)?;
        let (sense_a, sense_b, sense_m) = g.senses;
        let parent = d.owner;
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, br);
        let mut folds = vec![];
        let drive = self.drive_through(driving);
        for (line, sense, diag) in
            [(g.a, sense_a, Diagonal::A), (g.b, sense_b, Diagonal::B), (g.m, sense_m, Diagonal::M)]
        {
            let mut f =
                FoldLine { drive: drive.clone(), ..FoldLine::new(line, sense, Some(index), FoldRole::Diagonal(diag)) };
            if diag != Diagonal::M {
                f.joint = Joint::VDiagonal { phi: g.phi, theta_b: g.theta_b };
            }
            folds.push(self.add_fold(f));
        }
        self.push_feature(Feature {
            index,
            kind: Kind::VFold,
            outline,
            bbox: br,
            hole: false,
            parent,
            driving: Some(driving),
            folds,
            cuts: segs,
            depth,
            vfold: Some(Box::new(g)),
            over,
        });
        Ok(())
    }

    /// The slanted fold a box dragged from `a` to `b` stands on: the one visible fold piece its
    /// diagonal crosses, when that one is slanted (`None` when it crosses only horizontal folds,
    /// or none). Refused when the diagonal crosses a slanted fold and another fold.
    fn slanted_fold_under(&self, a: Point, b: Point) -> Result<Option<usize>, Why> {
        let diag = PathSeg::Line(Line::new(a, b));
        let mut crossed: Vec<usize> = vec![];
        for (i, piece) in self.pieces_near(Rect::from_points(a, b), 0.0) {
            if !geom::intersections(&diag, &PathSeg::Line(piece)).is_empty() && !crossed.contains(&i) {
                crossed.push(i);
            }
        }
        let slanted = crossed.iter().filter(|&&i| !self.folds[i].is_horizontal()).count();
        match (crossed.as_slice(), slanted) {
            (_, 0) => Ok(None),
            ([one], 1) => Ok(Some(*one)),
            (many, _) => {
                Err(Reason::Slanted { what: What::Box, why: Slanted::AcrossFolds { folds: many.len() } }.into())
            }
        }
    }

    /// A box or shape standing on the slanted fold `k` (a V-fold's diagonal, or a fold of a
    /// feature standing on one), worked out in the fold's frame: turned so that the fold is
    /// horizontal (its start at the origin, its direction along +x, +y to its right as on the
    /// sheet), the box is the rectangle with the dragged diagonal and the shape is truncated as on
    /// a horizontal fold; the outline, folds and cuts are turned back onto the sheet. Every fold
    /// is parallel to `k`, so the three of them and `k` form a parallelogram in cross-section and
    /// each turns by as much as `k` does ([`FoldLine::drive`]).
    fn add_slanted(&mut self, index: usize, kind: Kind, k: usize, on: OnSlanted) -> Result<(), Why> {
        let d = self.folds[k].clone();
        let len = d.line.length();
        let u = (d.line.p1 - d.line.p0) / len;
        let from_frame = Affine::translate(d.line.p0.to_vec2()) * Affine::rotate(u.y.atan2(u.x));
        let to_frame = from_frame.inverse();
        let name = match kind {
            Kind::Box => What::Box,
            Kind::Polygon => What::Polygon,
            _ => What::Shape,
        };
        let refused = |why: Slanted| Reason::Slanted { what: name, why };
        // In the frame: outline, (y, x0, x1) of the top, middle and bottom folds, side cuts, and
        // the driving fold's chord [x0, x1].
        let (outline_f, chords, cuts_f, chord) = match on {
            OnSlanted::Box(a, b) => {
                let (a, b) = (to_frame * a, to_frame * b);
                let r = Rect::from_points(a, b);
                if r.width() < MIN_EDGE || r.height() < MIN_EDGE {
                    return Err(refused(Slanted::TooSmall { along: r.width(), across: r.height() }).into());
                }
                let near = (-r.y0).min(r.y1);
                if near < MIN_EDGE {
                    let side = if -r.y0 < r.y1 { Side::Top } else { Side::Bottom };
                    let at = from_frame * Point::new(r.center().x, if side == Side::Top { r.y0 } else { r.y1 });
                    return Err(Why(refused(Slanted::NearFold { side, gap: near }), vec![at]));
                }
                let side = |x: f64| PathSeg::Line(Line::new((x, r.y0), (x, r.y1)));
                let chords = [(r.y0, r.x0, r.x1), (r.y0 + r.y1, r.x0, r.x1), (r.y1, r.x0, r.x1)];
                (r.to_path(0.1), chords, vec![side(r.x0), side(r.x1)], (r.x0, r.x1))
            }
            OnSlanted::Shape(shape) => {
                let shape_f = to_frame * shape;
                if !shape::spans(&shape_f, 0.0) {
                    return Err(refused(Slanted::TouchesOnly).into());
                }
                let t = shape::truncate_hinged(&shape_f, 0.0, None, None, MIN_EDGE, MIN_EDGE)?;
                let mut cuts = t.left.clone();
                cuts.extend(t.right.iter().copied());
                (t.outline.clone(), [t.top, t.middle, t.bottom], cuts, t.driving)
            }
        };
        let outline = from_frame * outline_f;
        let bbox = Shape::bounding_box(&outline);
        self.check_on_sheet(bbox, name)?;
        // It stands on one stretch of the fold, clear of its ends.
        let slack = MIN_EDGE / len;
        let (t0, t1) = (chord.0.min(chord.1) / len, chord.0.max(chord.1) / len);
        if !d
            .visible_within(t0, t1)
            .iter()
            .any(|&(a, b)| a + slack <= t0 + geom::T_EXACT && t1 - geom::T_EXACT <= b - slack)
        {
            return Err(refused(Slanted::PastEnd { from: d.line.p0, to: d.line.p1 }).into());
        }
        // And across no other fold.
        let segs: Vec<PathSeg> = outline.segments().collect();
        for (i, piece) in self.pieces_near(bbox, 0.0) {
            if i == k {
                continue;
            }
            let seg = PathSeg::Line(piece);
            if segs.iter().any(|s| !geom::intersections(s, &seg).is_empty()) || outline.winding(piece.eval(0.5)) != 0 {
                return Err(Why(refused(Slanted::MeetsFold { from: piece.p0, to: piece.p1 }), vec![piece.eval(0.5)]));
            }
        }
        let over = self.check_overlaps(&outline, bbox)?;
        let sense = d.sense;
        let parent = d.owner;
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, bbox);
        let drive = self.drive_through(k);
        let mut folds = vec![];
        for ((y, x0, x1), role, s) in [
            (chords[0], FoldRole::Top, sense),
            (chords[1], FoldRole::Middle, sense.opposite()),
            (chords[2], FoldRole::Bottom, sense),
        ] {
            let line = Line::new(from_frame * Point::new(x0, y), from_frame * Point::new(x1, y));
            let f = FoldLine { drive: drive.clone(), ..FoldLine::new(line, s, Some(index), role) };
            folds.push(self.add_fold(f));
        }
        self.push_feature(Feature {
            index,
            kind,
            outline,
            bbox,
            hole: false,
            parent,
            driving: Some(k),
            folds,
            cuts: cuts_f.into_iter().map(|c| from_frame * c).collect(),
            depth,
            vfold: None,
            over,
        });
        Ok(())
    }

    /// The [`FoldLine::drive`] of the folds of a feature standing on fold `driving`: the
    /// driving fold's own chain, and the driving fold itself when it is a V-fold's outer diagonal.
    fn drive_through(&self, driving: usize) -> Vec<(f64, f64)> {
        let d = &self.folds[driving];
        let mut drive = d.drive.clone();
        if let Joint::VDiagonal { phi, theta_b } = d.joint {
            drive.push((phi, theta_b));
        }
        drive
    }

    /// The innermost non-hole feature whose outline holds `r` (`None`: the master card).
    fn innermost_container(&self, r: Rect) -> Option<usize> {
        let c = r.center();
        self.features
            .iter()
            .filter(|f| !f.hole && f.bbox.contains(c) && f.outline.winding(c) != 0)
            .min_by(|a, b| a.bbox.area().total_cmp(&b.bbox.area()))
            .map(|f| f.index)
    }
}

/// What stands on a slanted fold ([`Sketch::add_slanted`]): a box dragged between two points,
/// or a polygon's or freeform's closed outline.
enum OnSlanted {
    Box(Point, Point),
    Shape(BezPath),
}

/// Accuracy of the nearest point in [`strictly_inside`] (mm): its distance is compared with
/// [`EPS`], a thousand times more.
const INSIDE_ACC: f64 = 1e-9;

/// Inside a closed outline and not on its boundary.
fn strictly_inside(p: Point, outline: &BezPath) -> bool {
    use kurbo::ParamCurveNearest;
    outline.winding(p) != 0 && outline.segments().all(|s| s.nearest(p, INSIDE_ACC).distance_sq > EPS * EPS)
}

/// Parameter intervals of `seg` strictly inside `outline`.
fn inside_intervals(seg: &PathSeg, outline: &BezPath) -> Vec<(f64, f64)> {
    let mut ts: Vec<f64> =
        outline.segments().flat_map(|o| geom::intersections(seg, &o).into_iter().map(|h| h.0)).collect();
    ts.push(0.0);
    ts.push(1.0);
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() < geom::T_EXACT);
    ts.windows(2)
        .filter(|w| w[1] - w[0] > geom::T_EXACT && strictly_inside(seg.eval((w[0] + w[1]) / 2.0), outline))
        .map(|w| (w[0], w[1]))
        .collect()
}

/// Side `k` of a rectangle: 0 top (left to right), 1 right (down), 2 bottom (right to left), 3 left (up).
fn rect_side(r: Rect, k: usize) -> PathSeg {
    let (a, b) = match k {
        0 => ((r.x0, r.y0), (r.x1, r.y0)),
        1 => ((r.x1, r.y0), (r.x1, r.y1)),
        2 => ((r.x1, r.y1), (r.x0, r.y1)),
        _ => ((r.x0, r.y1), (r.x0, r.y0)),
    };
    PathSeg::Line(Line::new(a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn card() -> Card {
        Card { width: 148.0, height: 210.0 }
    }

    fn bx(a: [f64; 2], b: [f64; 2]) -> FeatureSpec {
        FeatureSpec::Box { from: a, to: b }
    }

    #[test]
    fn a_box_on_the_master_fold_gets_the_parallelogram_middle_fold() {
        let mut s = Sketch::new(card());
        s.add(&bx([44., 80.], [104., 130.])).expect("a plain box folds");
        let f = &s.features[0];
        assert!(!f.hole && f.parent.is_none() && f.driving == Some(MASTER_FOLD));
        let ys: Vec<f64> = f.folds.iter().map(|&i| s.folds[i].line.p0.y).collect();
        // top 80, driving 105, bottom 130: middle = 80 + (130 - 105) = 105.
        assert_eq!(ys, vec![80.0, 105.0, 130.0], "top, middle, bottom");
        let senses: Vec<Sense> = f.folds.iter().map(|&i| s.folds[i].sense).collect();
        assert_eq!(senses, vec![Sense::Valley, Sense::Mountain, Sense::Valley]);
        assert_eq!(s.folds[MASTER_FOLD].visible.len(), 2, "the master fold is occluded inside the box");
    }

    #[test]
    fn asymmetric_and_reversed_drag() {
        let mut s = Sketch::new(card());
        s.add(&bx([104., 125.], [44., 95.])).expect("reversed drag");
        let f = &s.features[0];
        let ym = s.folds[f.folds[1]].line.p0.y;
        // |top - middle| = |bottom - driving|: 95 + (125 - 105) = 115.
        assert!((ym - 115.0).abs() < 1e-12, "middle at {ym}");
    }

    #[test]
    fn nested_boxes_alternate() {
        let mut s = Sketch::new(card());
        s.add(&bx([30., 70.], [118., 140.])).unwrap(); // middle at 70 + 35 = 105
        s.add(&bx([50., 95.], [98., 115.])).unwrap(); // spans the parent's middle fold (mountain)
        let c = &s.features[1];
        assert_eq!(c.parent, Some(0), "parent is the first box");
        assert_eq!(c.depth, 2);
        assert_eq!(s.folds[c.folds[0]].sense, Sense::Mountain, "takes the driving fold's sense");
        assert_eq!(s.folds[c.folds[1]].sense, Sense::Valley);
    }

    #[test]
    fn holes_and_refusals() {
        let mut s = Sketch::new(card());
        s.add(&bx([10., 10.], [30., 30.])).expect("hole on the backdrop");
        assert!(s.features[0].hole);
        let cases: [(FeatureSpec, &str, fn(&Reason) -> bool); 8] = [
            (
                bx([10., 10.], [10., 50.]),
                "degenerate",
                |r| matches!(r, Reason::DegenerateBox { width, .. } if *width == 0.0),
            ),
            (
                bx([50., 100.], [50.5, 110.]),
                "shortest cuttable",
                |r| matches!(r, Reason::TooSmall { what: What::Box, width, .. } if *width == 0.5),
            ),
            (bx([140., 100.], [150., 110.]), "past the sheet", |r| {
                matches!(r, Reason::OffSheet { what: What::Box, .. })
            }),
            (bx([20., 20.], [40., 40.]), "overlaps hole 0", |r| {
                *r == Reason::OverlapsHole { hole: FeatureRef::new(0) }
            }),
            (bx([5., 5.], [50., 50.]), "hide feature 0", |r| *r == Reason::HidesFeature { other: FeatureRef::new(0) }),
            (bx([15., 15.], [20., 20.]), "inside hole 0", |r| *r == Reason::InsideHole { hole: FeatureRef::new(0) }),
            (
                bx([60., 105.5], [80., 120.]),
                "from a fold",
                |r| matches!(r, Reason::NearFold { side: Side::Top, gap, fold_y } if (gap - 0.5).abs() < 1e-9 && *fold_y == 105.0),
            ),
            (FeatureSpec::Polygon { points: vec![[0., 0.]; 3] }, "at least 3 distinct points", |r| {
                *r == Reason::Outline(OutlineError::TooFewPoints { n: 1 })
            }),
        ];
        for (spec, want, is) in cases {
            let before = s.features.len();
            let e = s.add(&spec).expect_err(want);
            assert!(is(&e.reason), "want {want:?}: {e:?}");
            assert!(e.to_string().contains(want), "the check's line names it ({want:?}): {e}");
            assert!(
                !e.plain_words().contains("feature 0") && !e.plain_words().contains("hole 0"),
                "no internal numbers in the app's words: {}",
                e.plain_words()
            );
            assert_eq!(e.feature, before, "names the new feature");
            assert_eq!(s.features.len(), before, "a refusal changes nothing");
        }
    }

    #[test]
    fn spanning_two_folds_is_refused() {
        let mut s = Sketch::new(card());
        s.add(&bx([30., 60.], [118., 140.])).unwrap(); // middle fold at 95
        // Two features side by side, each with its middle fold at 95: a box spanning both.
        s.add(&bx([10., 60.], [25., 140.])).unwrap();
        let e = s.add(&bx([20., 90.], [40., 100.])).unwrap_err();
        assert!(matches!(&e.reason, Reason::SpansFolds { what: What::Box, ys } if ys == &[95.0, 95.0]), "{e}");
        assert_eq!(e.at.len(), 2, "both folds are places: {e:?}");
        for p in &e.at {
            assert!((p.y - 95.0).abs() < 1e-9 && (20.0..=40.0).contains(&p.x), "on the folds, inside the box: {p:?}");
        }
    }

    #[test]
    fn a_later_feature_occludes_what_lies_under_it() {
        let mut s = Sketch::new(card());
        s.add(&bx([30., 80.], [70., 125.])).unwrap(); // middle fold at 100
        s.add(&bx([60., 80.], [100., 125.])).expect("same heights: the boxes join");
        assert_eq!(s.features[1].driving, Some(MASTER_FOLD), "stands on the outermost fold");
        // Box 0's right cut (x = 70) is inside box 1 and gone; its left cut stays whole.
        let xs: Vec<f64> = s.features[0].cuts.iter().map(|c| c.start().x).collect();
        assert_eq!(xs, vec![30.0], "only the left cut of box 0 is left: {xs:?}");
        // Box 0's middle fold is hidden where box 1 lies: visible only for x in [30, 60].
        let mid = &s.folds[s.features[0].folds[1]];
        let vis: Vec<(f64, f64)> = mid.pieces().map(|l| (l.p0.x, l.p1.x)).collect();
        assert_eq!(vis, vec![(30.0, 60.0)], "middle fold of box 0 under box 1 is occluded");
        assert_eq!(s.folds[s.features[1].folds[1]].line.p0.y, 100.0, "box 1's middle fold lines up with box 0's");
    }

    /// Top and bottom fold lengths of feature `i`.
    fn hinge_lengths(m: &crate::model::Model, i: usize) -> (f64, f64) {
        let f = &m.features()[i];
        (m.sketch.folds[f.folds[0]].line.length(), m.sketch.folds[f.folds[2]].line.length())
    }

    #[test]
    fn a_trembling_ellipse_across_the_fold_is_accepted_with_hinges_that_hold() {
        // The ellipse: about 20 × 30 mm across the fold, the pointer trembling by 0.3 mm,
        // drawn with 40 to 150 samples. Before: refused (a cut 0.82 mm from a cut), or 1 mm hinges.
        let mut rng = crate::testing::Rng::new(14);
        for k in 0..20 {
            let n = 40 + rng.below(111);
            let points: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    [74.0 + 10.0 * a.cos() + rng.range(-0.3, 0.3), 105.0 + 15.0 * a.sin() + rng.range(-0.3, 0.3)]
                })
                .collect();
            let mut d = Design::new(148.0, 210.0);
            d.features.push(FeatureSpec::Freeform { points });
            let m = crate::model::Model::solve(&d).unwrap_or_else(|e| panic!("ellipse {k} ({n} samples) refused: {e}"));
            let (top, bottom) = hinge_lengths(&m, 0);
            assert!(
                top >= 20.0 / 3.0 && bottom >= 20.0 / 3.0,
                "ellipse {k}: hinges {top:.2} and {bottom:.2} mm, at least a third of 20 mm"
            );
            assert!(
                top < 12.0 && bottom < 12.0,
                "ellipse {k}: hinges {top:.2}, {bottom:.2} near 0.4 of the width, not the middle"
            );
            for theta in crate::model::CHECK_ANGLES {
                let v = crate::check::invariants(&m, theta);
                assert!(v.is_empty(), "ellipse {k} at {theta}°: {v:?}");
            }
            assert!(hinge_warnings(&m.sketch).is_empty(), "ellipse {k}: hinges that hold draw no warning");
        }
    }

    #[test]
    fn a_dragged_fold_shorter_than_a_hinge_is_a_warning_not_a_refusal() {
        // The house; its top fold dragged to where the roof is 4.8 mm wide.
        let house =
            FeatureSpec::Polygon { points: vec![[44., 130.], [104., 130.], [104., 85.], [74., 60.], [44., 85.]] };
        let mut d = Design::new(148.0, 210.0);
        d.features.push(house);
        let m = crate::model::Model::solve(&d).expect("the house folds");
        assert!(hinge_warnings(&m.sketch).is_empty(), "its own hinges hold: {:?}", hinge_warnings(&m.sketch));
        let y = 60.0 + 25.0 * 4.8 / 60.0;
        d.set_options(0, crate::design::FeatureOptions { top_fold: Some(y), ..Default::default() });
        let m = crate::model::Model::solve(&d).expect("a dragged 4.8 mm fold is no refusal");
        let (top, _) = hinge_lengths(&m, 0);
        assert!((top - 4.8).abs() < 1e-6, "the fold stays where it was dragged: {top}");
        let short = m.sketch.short_hinges();
        assert_eq!(short.len(), 1, "one short hinge: {short:?}");
        assert_eq!((short[0].feature, short[0].role), (0, FoldRole::Top), "the house's top fold");
        let w = hinge_warnings(&m.sketch);
        assert!(w[0].contains("feature 0 (polygon)") && w[0].contains("top fold") && w[0].contains("4.8 mm"), "{w:?}");
    }
}
