//! Edits of a design that need the solved structure, in sheet millimetres (origin at the open
//! sheet's top-left corner, y down).
//!
//! Policy: every edit takes a design and gives a new one that solves, or an [`EditError`] saying
//! why; the design given is never changed, so a refused edit leaves it as it was. [`apply`] is
//! the one entry point the app calls (one call per undo step, or per pointer move of a live
//! drag, always from the design as it was when the drag began): adding (fitted to the design's
//! fabrication profile), mirroring, replacing, moving a feature with everything drawn on it,
//! moving a fold (what stands on it follows), a polygon's corners, a V-fold's point and the
//! ends of its cut, deleting and resizing.
//!
//! Length: about 674 lines of code and 333 of tests beside them (over the ~800-line
//! guide only with its tests, which exercise this module's rules on whole designs).

use crate::design::{Card, Design, FeatureOptions, FeatureSpec, MAX_CARD_SIDE};
use crate::fabrication::Profile;
use crate::geom::{EPS, MIN_EDGE};
use crate::model::Model;
use crate::refusal::{EditLead, Reason};
use crate::sketch::{self, FoldRole, Refusal};
use crate::snap;
use kurbo::{Rect, Shape};
use std::fmt;

/// Delete feature `index` and everything drawn on it.
///
/// A feature's descendants stand on its folds (their driving folds belong to it or to one of
/// its descendants), so they cannot stay without it: deleting a feature deletes its whole
/// subtree. Holes cut out of its planes go too. Returns the new design and the indices (in the
/// old design) of every feature removed, in order.
pub fn delete(design: &Design, index: usize) -> Result<(Design, Vec<usize>), Refusal> {
    if index >= design.features.len() {
        return Err(Refusal::new(index, "feature", Reason::NoSuchFeature { count: design.features.len() }));
    }
    let m = Model::solve(design)?;
    let feats = m.features();
    // A solved feature belongs to the subtree when its parent chain reaches `index`.
    let mut doomed = vec![false; design.features.len()];
    doomed[index] = true;
    for (e, f) in feats.iter().enumerate() {
        let mut p = f.parent;
        while let Some(q) = p {
            if m.origin[q].0 == index {
                doomed[m.origin[e].0] = true;
                break;
            }
            p = feats[q].parent;
        }
    }
    let removed: Vec<usize> = (0..design.features.len()).filter(|&i| doomed[i]).collect();
    let mut out = Design { features: vec![], options: vec![], ..design.clone() };
    for (i, f) in design.features.iter().enumerate() {
        if !doomed[i] {
            out.features.push(f.clone());
            out.set_options(out.features.len() - 1, design.options(i));
        }
    }
    Ok((out, removed))
}

/// Smallest card side [`resize`] accepts (mm): smaller than any card anyone folds (a business
/// card is 50 mm), and room for a master card's two halves with paper around a feature.
pub const MIN_CARD_SIDE: f64 = 10.0;

/// Why a card cannot be resized.
#[derive(Clone, Debug, PartialEq)]
pub enum ResizeError {
    /// The size is not a size: the card's `side` ("width" or "height") of `value` mm is not a
    /// number, or not from [`MIN_CARD_SIDE`] to [`MAX_CARD_SIDE`] mm. Bad input.
    Invalid { side: &'static str, value: f64 },
    /// A feature would leave the card or come too close to its edge
    /// ([`Reason::OffResizedCard`]): the refusal names the design's feature.
    Refused(Refusal),
    /// The design does not fold as it is, so it is not resized.
    AsItIs(Refusal),
    /// Resized to `width` × `height` mm, the design does not fold (it should not happen).
    Resized { width: f64, height: f64, refusal: Refusal },
}

impl ResizeError {
    /// The solver's refusal, if that is why.
    pub fn refusal(&self) -> Option<&Refusal> {
        match self {
            ResizeError::Invalid { .. } => None,
            ResizeError::Refused(r) | ResizeError::AsItIs(r) | ResizeError::Resized { refusal: r, .. } => Some(r),
        }
    }

    /// The words a person reads, without internal feature numbers.
    pub fn plain_words(&self) -> String {
        match self {
            ResizeError::Invalid { .. } => self.to_string(),
            ResizeError::Refused(r) => r.plain_words(),
            ResizeError::AsItIs(r) => {
                format!("the design does not fold as it is, so it is not resized: {}", r.plain_words())
            }
            ResizeError::Resized { width, height, refusal } => {
                format!("resized to {width} × {height} mm, it does not fold: {}", refusal.plain_words())
            }
        }
    }
}

impl fmt::Display for ResizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ResizeError::Invalid { side, value } if !value.is_finite() => {
                write!(f, "the card's {side} must be a number of millimetres, not {value}")
            }
            ResizeError::Invalid { side, value } => {
                write!(f, "a card {side} of {value} mm is outside {MIN_CARD_SIDE}–{MAX_CARD_SIDE} mm")
            }
            ResizeError::Refused(r) => write!(f, "{r}"),
            ResizeError::AsItIs(r) => write!(f, "the design does not fold as it is, so it is not resized: {r}"),
            ResizeError::Resized { width, height, refusal } => {
                write!(f, "resized to {width} × {height} mm, it does not fold: {refusal}")
            }
        }
    }
}

impl std::error::Error for ResizeError {}

/// What the solver measures against the sheet's edge for feature `i` (its `check_on_sheet`
/// rectangle): a box's rectangle with dragged folds, a polygon's or freeform's shape as
/// solved, a V-fold's cut and point. Mirror twins need no rectangle of their own: resizing keeps
/// the card's centre line, so a twin's margins are its original's, left and right swapped.
fn extent(design: &Design, i: usize) -> Option<Rect> {
    let points = |pts: &[[f64; 2]]| {
        let mut it = pts.iter();
        let first = it.next()?;
        Some(it.fold(Rect::new(first[0], first[1], first[0], first[1]), |r, p| r.union_pt((p[0], p[1]))))
    };
    match &design.features[i] {
        FeatureSpec::Box { from, to } => {
            let o = design.options(i);
            let mut r = Rect::from_points((from[0], from[1]), (to[0], to[1]));
            if let Some(y) = o.top_fold {
                r.y0 = y;
            }
            if let Some(y) = o.bottom_fold {
                r.y1 = y;
            }
            Some(r)
        }
        FeatureSpec::Polygon { points: pts } => {
            Some(sketch::polygon_path(pts).map(|p| p.bounding_box()).ok().or_else(|| points(pts))?)
        }
        FeatureSpec::Freeform { points: pts } => {
            Some(sketch::freeform_path(pts).map(|p| p.bounding_box()).ok().or_else(|| points(pts))?)
        }
        FeatureSpec::Vfold { cut, point } => {
            let mut all = cut.clone();
            all.push(*point);
            points(&all)
        }
    }
}

/// Resize the card to `width` × `height` mm, keeping every feature where it is relative to the
/// central fold and to the card's vertical centre line: every point moves by half the change
/// of each side, `(x, y) ↦ (x + (width − W)/2, y + (height − H)/2)` (dragged fold heights too),
/// so the central fold stays central and mirror twins stay mirrored.
///
/// Refused ([`ResizeError::Refused`], naming the first feature in the design's order) when a
/// feature would leave the card or come closer to its edge than [`MIN_EDGE`] (the solver's
/// margin); the message gives the smallest card this design fits. Also refused when the design
/// does not fold as it is, or (it should not happen) does not fold resized: the result solves
/// whenever it is returned. A size that is not a finite number from [`MIN_CARD_SIDE`] to
/// [`MAX_CARD_SIDE`] mm is [`ResizeError::Invalid`]. The design given is never changed.
pub fn resize(design: &Design, width: f64, height: f64) -> Result<Design, ResizeError> {
    for (name, v) in [("width", width), ("height", height)] {
        if !v.is_finite() || !(MIN_CARD_SIDE..=MAX_CARD_SIDE).contains(&v) {
            return Err(ResizeError::Invalid { side: name, value: v });
        }
    }
    Model::solve(design).map_err(ResizeError::AsItIs)?;
    let Card { width: w0, height: h0 } = design.card;
    let (dx, dy) = ((width - w0) / 2.0, (height - h0) / 2.0);
    // Margins now, per feature: left, top, right, bottom.
    let extents: Vec<Option<Rect>> = (0..design.features.len()).map(|i| extent(design, i)).collect();
    let (mut side_x, mut side_y) = (f64::INFINITY, f64::INFINITY);
    for r in extents.iter().flatten() {
        side_x = side_x.min(r.x0).min(w0 - r.x1);
        side_y = side_y.min(r.y0).min(h0 - r.y1);
    }
    let fits = (w0 - 2.0 * (side_x - MIN_EDGE), h0 - 2.0 * (side_y - MIN_EDGE));
    for (i, r) in extents.iter().enumerate() {
        let Some(r) = r else { continue };
        let margins =
            [(r.x0 + dx, "left"), (r.y0 + dy, "top"), (width - (r.x1 + dx), "right"), (height - (r.y1 + dy), "bottom")];
        let Some(&(m, side)) = margins.iter().min_by(|a, b| a.0.total_cmp(&b.0)) else { continue };
        if m < MIN_EDGE - EPS {
            let reason = Reason::OffResizedCard {
                width,
                height,
                side,
                margin: m,
                fits: (fits.0.max(MIN_CARD_SIDE), fits.1.max(MIN_CARD_SIDE)),
            };
            return Err(ResizeError::Refused(Refusal::new(i, design.features[i].kind_name(), reason)));
        }
    }
    let shift = |p: &[f64; 2]| [p[0] + dx, p[1] + dy];
    let mut out = design.clone();
    out.card = Card { width, height };
    for f in &mut out.features {
        *f = match f {
            FeatureSpec::Box { from, to } => FeatureSpec::Box { from: shift(from), to: shift(to) },
            FeatureSpec::Polygon { points } => FeatureSpec::Polygon { points: points.iter().map(shift).collect() },
            FeatureSpec::Freeform { points } => FeatureSpec::Freeform { points: points.iter().map(shift).collect() },
            FeatureSpec::Vfold { cut, point } => {
                FeatureSpec::Vfold { cut: cut.iter().map(shift).collect(), point: shift(point) }
            }
        };
    }
    for o in &mut out.options {
        o.top_fold = o.top_fold.map(|y| y + dy);
        o.bottom_fold = o.bottom_fold.map(|y| y + dy);
    }
    Model::solve(&out).map_err(|refusal| ResizeError::Resized { width, height, refusal })?;
    Ok(out)
}

/// A point on the sheet (mm).
pub type P = [f64; 2];

/// A feature's top or bottom fold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Top,
    Bottom,
}

/// One end of a V-fold's cut.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    First,
    Last,
}

/// An edit of a design (sheet mm). Indices are the design's feature indices.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Add features in order, each with a mirror twin if `mirror`; each is fitted to the
    /// design's profile (nudged out of a violation, see [`snap::fit_solved`]).
    Add { specs: Vec<FeatureSpec>, mirror: bool },
    /// Feature `index` becomes `spec`; the spec says where its folds are (dragged fold heights
    /// are dropped).
    Replace { index: usize, spec: FeatureSpec },
    /// Store dragged top and/or bottom fold heights of a polygon or freeform feature (`None`:
    /// leave it); the middle fold follows the parallelogram rule.
    SetFolds { index: usize, top: Option<f64>, bottom: Option<f64> },
    /// Move feature `index` by `by` with everything drawn on it (what stands on its mirror
    /// twin moves mirrored). Where it lands decides the fold that drives it, as drawing it
    /// there would.
    Move { index: usize, by: P },
    /// Move the top or bottom fold of a box, polygon or freeform feature to height `y`. What is
    /// drawn on the feature moves with the fold it stands on (by as much as that fold moved).
    MoveFold { index: usize, side: Side, y: f64 },
    /// Move corner `corner` of a polygon to `to`.
    MoveCorner { index: usize, corner: usize, to: P },
    /// Insert a corner into a polygon after corner `after`.
    AddCorner { index: usize, after: usize, at: P },
    /// Remove a polygon's corner (three must stay).
    RemoveCorner { index: usize, corner: usize },
    /// Move a V-fold's point along the fold it stands on: to the foot of `to` on that fold.
    MovePoint { index: usize, to: P },
    /// Move one end of a V-fold's cut to `to`.
    MoveCutEnd { index: usize, end: End, to: P },
    /// Delete a feature with everything drawn on it.
    Delete(usize),
    /// Resize the card (see [`resize`]).
    Resize { width: f64, height: f64 },
}

/// The smallest move of a refused new shape that folds: by how much, and the moved shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Suggestion {
    pub by: P,
    pub spec: FeatureSpec,
}

/// Why an edit is not made.
#[derive(Clone, Debug, PartialEq)]
pub enum EditError {
    /// Not an edit of this design: no such feature or corner, a coordinate that is not a
    /// number, a size out of range (bad input).
    Invalid(String),
    /// The edited design does not fold: the solver's refusal (with its places), and for one new
    /// shape the smallest move that would fold, where one is near.
    Refused { refusal: Refusal, fix: Option<Suggestion> },
    /// It folds, but the design's fabrication profile cannot make the edited feature.
    Profile(String),
}

impl fmt::Display for EditError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EditError::Invalid(m) | EditError::Profile(m) => f.write_str(m),
            EditError::Refused { refusal, .. } => write!(f, "{refusal}"),
        }
    }
}

impl std::error::Error for EditError {}

impl From<Refusal> for EditError {
    fn from(refusal: Refusal) -> EditError {
        EditError::Refused { refusal, fix: None }
    }
}

/// An edit made: the new design, solved, and what else happened.
#[derive(Clone, Debug)]
pub struct Applied {
    pub design: Design,
    pub model: Model,
    /// The last added feature was moved by this much to keep within the profile.
    pub nudged: Option<P>,
    /// Features deleted (indices in the design before the edit).
    pub removed: Vec<usize>,
}

/// The design's fabrication profile (an unknown name falls back to the default).
pub fn profile_of(d: &Design) -> &'static Profile {
    d.profile.or_default().limits()
}

/// Apply `edit` to `design`: the new design, which solves. See [`apply_solved`].
pub fn apply(design: &Design, edit: &Edit) -> Result<Design, EditError> {
    apply_solved(design, None, edit).map(|a| a.design)
}

/// Apply `edit` to `design` whose solved model is `model` (solved here when `None`; edits that
/// need the structure, such as moving a feature with what is drawn on it, read it). The result
/// solves, and the edited feature keeps to the design's profile; else the reason.
pub fn apply_solved(design: &Design, model: Option<&Model>, edit: &Edit) -> Result<Applied, EditError> {
    let mut solved = None;
    match edit {
        Edit::Add { specs, mirror } => add(design, specs, *mirror),
        Edit::Replace { index, spec } => {
            let i = feature(design, *index)?;
            let mut d = design.clone();
            d.features[i] = spec.clone();
            let o = d.options(i);
            d.set_options(i, FeatureOptions { top_fold: None, bottom_fold: None, ..o });
            finish(d, Some(i), model.is_some())
        }
        Edit::SetFolds { index, top, bottom } => {
            let i = feature(design, *index)?;
            finite(&[top.unwrap_or(0.0), bottom.unwrap_or(0.0)])?;
            let mut d = design.clone();
            let o = d.options(i);
            d.set_options(
                i,
                FeatureOptions { top_fold: top.or(o.top_fold), bottom_fold: bottom.or(o.bottom_fold), ..o },
            );
            finish(d, Some(i), model.is_some())
        }
        Edit::Move { index, by } => {
            let i = feature(design, *index)?;
            finite(by)?;
            let m = structure(design, model, &mut solved)?;
            let mut d = snap::translated(design, i, *by).ok_or_else(|| no_feature(design, i))?;
            for (k, on_twin) in drawn_on(m, i) {
                let by = if on_twin { [-by[0], by[1]] } else { *by };
                d = snap::translated(&d, k, by).ok_or_else(|| no_feature(design, k))?;
            }
            finish(d, Some(i), true)
        }
        Edit::MoveFold { index, side, y } => {
            let i = feature(design, *index)?;
            finite(&[*y])?;
            let m = structure(design, model, &mut solved)?;
            move_fold(design, m, i, *side, *y)
        }
        Edit::MoveCorner { index, corner, to } => {
            finite(to)?;
            corners(design, *index, model.is_some(), |pts| {
                let n = pts.len();
                let c =
                    pts.get_mut(*corner).ok_or_else(|| format!("the polygon has no corner {corner} (it has {n})"))?;
                *c = *to;
                Ok(())
            })
        }
        Edit::AddCorner { index, after, at } => {
            finite(at)?;
            corners(design, *index, model.is_some(), |pts| {
                if *after >= pts.len() {
                    return Err(format!("the polygon has no corner {after} to add a corner after"));
                }
                pts.insert(after + 1, *at);
                Ok(())
            })
        }
        Edit::RemoveCorner { index, corner } => corners(design, *index, model.is_some(), |pts| {
            if *corner >= pts.len() {
                return Err(format!("the polygon has no corner {corner}"));
            }
            if pts.len() <= 3 {
                return Err("a polygon needs at least three corners; this one has three".into());
            }
            pts.remove(*corner);
            Ok(())
        }),
        Edit::MovePoint { index, to } => {
            let i = feature(design, *index)?;
            finite(to)?;
            let FeatureSpec::Vfold { cut, .. } = &design.features[i] else {
                return Err(EditError::Invalid(format!(
                    "feature {i} is a {}, not a V-fold: it has no point to move",
                    design.features[i].kind_name()
                )));
            };
            let m = structure(design, model, &mut solved)?;
            let s = solved_of(m, i, false).ok_or_else(|| no_feature(design, i))?;
            let fold = m.features()[s]
                .driving
                .map(|k| m.sketch.folds[k].line)
                .ok_or_else(|| EditError::Invalid("this V-fold stands on no fold".into()))?;
            // The foot of `to` on the fold's line (the solver refuses a point off the paper).
            let (a, b) = (fold.p0, fold.p1);
            let (ux, uy) = (b.x - a.x, b.y - a.y);
            let t = ((to[0] - a.x) * ux + (to[1] - a.y) * uy) / (ux * ux + uy * uy).max(EPS);
            let point = [a.x + t * ux, a.y + t * uy];
            let mut d = design.clone();
            d.features[i] = FeatureSpec::Vfold { cut: cut.clone(), point };
            finish(d, Some(i), true)
        }
        Edit::MoveCutEnd { index, end, to } => {
            let i = feature(design, *index)?;
            finite(to)?;
            let FeatureSpec::Vfold { cut, point } = &design.features[i] else {
                return Err(EditError::Invalid(format!(
                    "feature {i} is a {}, not a V-fold: it has no cut ends to move",
                    design.features[i].kind_name()
                )));
            };
            let mut cut = cut.clone();
            let k = match end {
                End::First => 0,
                End::Last => cut.len().saturating_sub(1),
            };
            let Some(c) = cut.get_mut(k) else { return Err(EditError::Invalid("the V-fold has no cut".into())) };
            *c = *to;
            let mut d = design.clone();
            d.features[i] = FeatureSpec::Vfold { cut, point: *point };
            finish(d, Some(i), model.is_some())
        }
        Edit::Delete(index) => {
            let i = feature(design, *index)?;
            let (d, removed) = delete(design, i).map_err(|mut r| {
                r.reason = r.reason.behind(EditLead::CannotDelete);
                EditError::from(r)
            })?;
            let mut a = finish(d, None, false)?;
            a.removed = removed;
            Ok(a)
        }
        Edit::Resize { width, height } => match resize(design, *width, *height) {
            Ok(d) => finish(d, None, false),
            Err(e @ ResizeError::Invalid { .. }) => Err(EditError::Invalid(e.to_string())),
            Err(ResizeError::Refused(r) | ResizeError::Resized { refusal: r, .. }) => Err(r.into()),
            Err(ResizeError::AsItIs(mut r)) => {
                r.reason = r.reason.behind(EditLead::NotAsItIs);
                Err(r.into())
            }
        },
    }
}

/// `model`, or `design` solved into `slot` (refused: the design does not fold as it is).
fn structure<'a>(
    design: &Design,
    model: Option<&'a Model>,
    slot: &'a mut Option<Model>,
) -> Result<&'a Model, EditError> {
    if let Some(m) = model {
        return Ok(m);
    }
    let m = Model::solve(design).map_err(|mut r| {
        r.reason = r.reason.behind(EditLead::NotAsItIs);
        EditError::from(r)
    })?;
    Ok(slot.insert(m))
}

fn no_feature(design: &Design, i: usize) -> EditError {
    EditError::Invalid(format!("there is no feature {i} (the design has {})", design.features.len()))
}

fn feature(design: &Design, i: usize) -> Result<usize, EditError> {
    if i < design.features.len() { Ok(i) } else { Err(no_feature(design, i)) }
}

fn finite(v: &[f64]) -> Result<(), EditError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(EditError::Invalid(format!("a position must be a number of millimetres, not {x}"))),
        None => Ok(()),
    }
}

/// `d` validated and solved, feature `index` (if any) within the profile.
/// Validate and solve `d`, and check the edited feature `index` against the profile. `folds`:
/// the design before the edit is known to fold, and features before `index` are as they were,
/// so a refusal is looked for from `index` on ([`Model::solve_after`]).
fn finish(d: Design, index: Option<usize>, folds: bool) -> Result<Applied, EditError> {
    d.validate().map_err(|e| EditError::Invalid(e.to_string()))?;
    let model = Model::solve_after(&d, index.filter(|_| folds).unwrap_or(0))?;
    if let Some(i) = index {
        let p = profile_of(&d);
        if let Some(v) = snap::blamed(&model, i, p).first() {
            return Err(EditError::Profile(v.line(p)));
        }
    }
    Ok(Applied { design: d, model, nudged: None, removed: vec![] })
}

fn add(design: &Design, specs: &[FeatureSpec], mirror: bool) -> Result<Applied, EditError> {
    let mut d = design.clone();
    for s in specs {
        d.features.push(s.clone());
        if mirror {
            let k = d.features.len() - 1;
            d.set_options(k, FeatureOptions { mirror: true, ..FeatureOptions::default() });
        }
    }
    d.validate().map_err(|e| EditError::Invalid(e.to_string()))?;
    let n = d.features.len();
    let p = profile_of(&d);
    let (mut model, mut nudged) = (None, None);
    // Each check solves the design it settles on; the last one is what is kept.
    for k in n - specs.len()..n {
        match snap::fit_solved(&d, k, p) {
            Ok((x, m, off)) => {
                d = x;
                model = Some(m);
                nudged = off.or(nudged);
            }
            Err(snap::NotFitted::Profile(s)) => return Err(EditError::Profile(s)),
            Err(snap::NotFitted::Refused(refusal)) => {
                // One shape refused for a spot: the smallest move that folds.
                let fix = (!refusal.at.is_empty() && specs.len() == 1 && !mirror)
                    .then(|| snap::suggest_move(&d, k, p))
                    .flatten()
                    .and_then(|by| {
                        Some(Suggestion { by, spec: snap::translated(&d, k, by)?.features.get(k)?.clone() })
                    });
                return Err(EditError::Refused { refusal, fix });
            }
        }
    }
    let model = match model {
        Some(m) => m,
        None => Model::solve(&d)?,
    };
    Ok(Applied { design: d, model, nudged, removed: vec![] })
}

/// The polygon `index`'s corners changed by `change`; dragged fold heights are kept where the
/// result still folds with them, else chosen afresh.
fn corners(
    design: &Design,
    index: usize,
    folds: bool,
    change: impl FnOnce(&mut Vec<P>) -> Result<(), String>,
) -> Result<Applied, EditError> {
    let i = feature(design, index)?;
    let FeatureSpec::Polygon { points } = &design.features[i] else {
        return Err(EditError::Invalid(format!(
            "feature {i} is a {}, not a polygon: it has no corners to edit",
            design.features[i].kind_name()
        )));
    };
    let mut points = points.clone();
    change(&mut points).map_err(EditError::Invalid)?;
    let mut d = design.clone();
    d.features[i] = FeatureSpec::Polygon { points };
    let o = d.options(i);
    let kept = finish(d.clone(), Some(i), folds);
    if kept.is_ok() || (o.top_fold.is_none() && o.bottom_fold.is_none()) {
        return kept;
    }
    d.set_options(i, FeatureOptions { top_fold: None, bottom_fold: None, ..o });
    finish(d, Some(i), folds)
}

/// The solved feature design feature `i` became (its twin if `twin`).
fn solved_of(m: &Model, i: usize, twin: bool) -> Option<usize> {
    m.origin.iter().position(|&o| o == (i, twin))
}

/// Design features drawn on design feature `i` (directly or further down), each once, with
/// whether it stands on `i`'s mirror twin; ascending. Their own twins follow them.
pub fn drawn_on(m: &Model, i: usize) -> Vec<(usize, bool)> {
    let feats = m.features();
    let origin = |s: usize| m.origin.get(s).copied().unwrap_or((s, false));
    let mut out = vec![];
    for (e, _) in feats.iter().enumerate() {
        let (k, twin) = origin(e);
        if k == i || twin {
            continue;
        }
        let mut cur = feats[e].parent;
        while let Some(q) = cur {
            let (o, t) = origin(q);
            if o == i {
                out.push((k, t));
                break;
            }
            cur = feats[q].parent;
        }
    }
    out.sort_unstable();
    out.dedup_by_key(|x| x.0);
    out
}

/// The heights of solved feature `s`'s top, middle and bottom folds.
fn fold_heights(m: &Model, s: usize) -> [Option<f64>; 3] {
    let f = &m.features()[s];
    let y =
        |role: FoldRole| f.folds.iter().map(|&k| &m.sketch.folds[k]).find(|fl| fl.role == role).map(|fl| fl.line.p0.y);
    [y(FoldRole::Top), y(FoldRole::Middle), y(FoldRole::Bottom)]
}

fn move_fold(design: &Design, m: &Model, i: usize, side: Side, y: f64) -> Result<Applied, EditError> {
    let mut d = design.clone();
    let o = d.options(i);
    match &design.features[i] {
        FeatureSpec::Box { from, to } => {
            let (mut y0, mut y1) = (from[1].min(to[1]), from[1].max(to[1]));
            match side {
                Side::Top => y0 = y,
                Side::Bottom => y1 = y,
            }
            if y0 >= y1 {
                return Err(EditError::Invalid(format!(
                    "the top fold would come below the bottom fold ({y0:.2} mm ≥ {y1:.2} mm)"
                )));
            }
            let (x0, x1) = (from[0].min(to[0]), from[0].max(to[0]));
            d.features[i] = FeatureSpec::Box { from: [x0, y0], to: [x1, y1] };
            d.set_options(i, FeatureOptions { top_fold: None, bottom_fold: None, ..o });
        }
        FeatureSpec::Polygon { .. } | FeatureSpec::Freeform { .. } => {
            let o = match side {
                Side::Top => FeatureOptions { top_fold: Some(y), ..o },
                Side::Bottom => FeatureOptions { bottom_fold: Some(y), ..o },
            };
            d.set_options(i, o);
        }
        FeatureSpec::Vfold { .. } => {
            return Err(EditError::Invalid(
                "a V-fold has no top or bottom fold: drag its point along its fold, or the ends of its cut".into(),
            ));
        }
    }
    let children = drawn_on(m, i);
    if children.is_empty() {
        return finish(d, Some(i), true);
    }
    // Where the feature's folds go without what stands on it, and so how far each moves.
    let gone: Vec<usize> = children.iter().map(|c| c.0).collect();
    let mut alone = Design { features: vec![], options: vec![], ..d.clone() };
    for (k, f) in d.features.iter().enumerate() {
        if !gone.contains(&k) {
            alone.features.push(f.clone());
            alone.set_options(alone.features.len() - 1, d.options(k));
        }
    }
    let j = i - gone.iter().filter(|&&k| k < i).count();
    let ma = finish(alone, Some(j), true)?.model;
    let s = solved_of(m, i, false).ok_or_else(|| no_feature(design, i))?;
    let before = fold_heights(m, s);
    let after = fold_heights(&ma, solved_of(&ma, j, false).ok_or_else(|| no_feature(design, i))?);
    let shift = |r: usize| match (before[r], after[r]) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    let feats = m.features();
    for &(k, _) in &children {
        let Some(e) = solved_of(m, k, false) else { continue };
        // The chain member standing directly on feature i, and the fold it stands on.
        let (mut prev, mut cur) = (e, feats[e].parent);
        while let Some(q) = cur {
            if m.origin[q].0 == i {
                break;
            }
            prev = q;
            cur = feats[q].parent;
        }
        let c = &feats[prev];
        let role = match c.driving.map(|f| m.sketch.folds[f].role) {
            Some(FoldRole::Top) => 0,
            Some(FoldRole::Middle) => 1,
            Some(FoldRole::Bottom) => 2,
            // A hole, or on a slanted fold: with the fold nearest its middle.
            _ => {
                let cy = (c.bbox.y0 + c.bbox.y1) / 2.0;
                (0..3)
                    .filter(|&r| before[r].is_some())
                    .min_by(|&a, &b| {
                        (before[a].unwrap_or(0.0) - cy).abs().total_cmp(&(before[b].unwrap_or(0.0) - cy).abs())
                    })
                    .unwrap_or(1)
            }
        };
        d = snap::translated(&d, k, [0.0, shift(role)]).ok_or_else(|| no_feature(design, k))?;
    }
    finish(d, Some(i), true).map_err(|e| match e {
        EditError::Refused { mut refusal, fix } if refusal.feature != i => {
            refusal.reason = refusal.reason.behind(EditLead::ChildCannotFollow);
            EditError::Refused { refusal, fix }
        }
        e => e,
    })
}

#[cfg(test)]
#[path = "edit_tests.rs"]
mod tests;
