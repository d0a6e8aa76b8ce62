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
//! re-exported here. The builder, `impl Sketch`, is one type whose methods share its private
//! state (the fold lines and what occludes them, the spatial index of cuts, the parents), split
//! by kind of feature into `impl Sketch` blocks: [`boxes`], [`shapes`], [`vfolds`] and features
//! on slanted folds ([`slanted`]); this file holds the types, the order of solving and what they
//! share. Tests in `tests.rs`.

use crate::design::{Card, Design, FeatureOptions, FeatureSpec};
use crate::geom::{self, EPS, MIN_EDGE};
use crate::pairs::SegIndex;
use crate::shape;
use crate::vfold::{self, Diagonal, VFoldGeom};
use kurbo::{Affine, BezPath, Line, ParamCurve, PathSeg, Point, Rect, Shape};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{AABB, RTree};

mod boxes;
mod shapes;
mod slanted;
mod vfolds;

use slanted::OnSlanted;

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
mod tests;
