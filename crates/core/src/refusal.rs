//! Why a design does not fold, as data: a [`Refusal`] names the feature refused, says what went
//! wrong as a typed [`Reason`] (with its numbers: lengths and heights in design millimetres,
//! angles in degrees), other features by typed reference ([`FeatureRef`]), and the places on the
//! sheet (design mm) where it happened, where the check knows them.
//!
//! Words are made here and only here. A reason's `Display` gives the plain words a person reads
//! in the app, with no internal feature numbers ("these two cuts are 0.80 mm apart; paper needs
//! 1 mm"); [`Refusal`]'s `Display` is the line `foldlings check` prints: the feature refused,
//! then the same words with the other features named ("it overlaps hole 3; …"). Mirror twins are
//! resolved by reference ([`Refusal::map_features`]), never by rewriting text.

use crate::geom::MIN_EDGE;
use crate::outline::OutlineError;
pub use crate::shape::{ShapeError, Side};
use crate::vfold::VFoldError;
use kurbo::{Point, Rect};
use std::fmt;

/// A feature a refusal names: its index (in the solved sketch; in the design once
/// [`crate::model::Model::solve`] has mapped mirror twins) and whether it is that feature's
/// mirror twin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FeatureRef {
    pub index: usize,
    pub twin: bool,
}

impl FeatureRef {
    pub fn new(index: usize) -> FeatureRef {
        FeatureRef { index, twin: false }
    }

    /// "feature 3", "feature 3's mirror twin", with `word` for "feature" ("hole 3").
    fn named(&self, word: &str) -> String {
        let twin = if self.twin { "'s mirror twin" } else { "" };
        format!("{word} {}{twin}", self.index)
    }
}

/// What a shape-level check calls the feature it checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum What {
    Box,
    Polygon,
    /// A freeform stroke's outline.
    Shape,
    VFold,
}

impl fmt::Display for What {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            What::Box => "box",
            What::Polygon => "polygon",
            What::Shape => "shape",
            What::VFold => "V-fold",
        })
    }
}

/// A graph edge a clearance or short-piece refusal names (`owner`: `None` is the master card).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeName {
    /// The sheet's edge.
    Border,
    Cut {
        owner: Option<FeatureRef>,
    },
    Fold {
        owner: Option<FeatureRef>,
    },
}

impl EdgeName {
    /// Plain words, without feature numbers: one, many, and whether there is only the one
    /// ("the"): "cut", "fold", "card's middle fold" (the master card's), "sheet's edge".
    fn plain(&self) -> (&'static str, &'static str, bool) {
        match self {
            EdgeName::Border => ("sheet's edge", "sheet's edges", true),
            EdgeName::Cut { .. } => ("cut", "cuts", false),
            EdgeName::Fold { owner: None } => ("card's middle fold", "card's folds", true),
            EdgeName::Fold { owner: Some(_) } => ("fold", "folds", false),
        }
    }

    /// With the owner named: "a cut of feature 2", "a fold of the master card", "the sheet's edge".
    fn named(&self) -> String {
        let (what, owner) = match self {
            EdgeName::Border => return "the sheet's edge".into(),
            EdgeName::Cut { owner } => ("a cut", owner),
            EdgeName::Fold { owner } => ("a fold", owner),
        };
        match owner {
            None => format!("{what} of the master card"),
            Some(o) => format!("{what} of {}", o.named("feature")),
        }
    }

    fn owner_mut(&mut self) -> Option<&mut FeatureRef> {
        match self {
            EdgeName::Border => None,
            EdgeName::Cut { owner } | EdgeName::Fold { owner } => owner.as_mut(),
        }
    }
}

/// A plane a collision names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneName {
    /// A plane of a feature, and the feature's kind ("box").
    Feature(FeatureRef, &'static str),
    Backdrop,
    Base,
    MasterCard,
}

impl PlaneName {
    fn plain(&self) -> &'static str {
        match self {
            PlaneName::Feature(..) => "another pop-up",
            PlaneName::Backdrop => "the backdrop",
            PlaneName::Base => "the base",
            PlaneName::MasterCard => "the card",
        }
    }

    fn named(&self) -> String {
        match self {
            PlaneName::Feature(r, kind) => format!("{} ({kind})", r.named("feature")),
            PlaneName::Backdrop => "the backdrop".into(),
            PlaneName::Base => "the base".into(),
            PlaneName::MasterCard => "the master card".into(),
        }
    }
}

/// Why a box or shape cannot stand on a slanted fold (a V-fold's diagonal), or a V-fold on
/// another's diagonal where it is. Lengths in mm, measured in the slanted fold's frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Slanted {
    /// Dragged across `folds` folds, at least one of them slanted.
    AcrossFolds { folds: usize },
    /// Meets the slanted fold it stands on and `others` other folds.
    MeetsOthers { others: usize },
    /// Its folds were dragged to heights on the sheet (`top_fold` / `bottom_fold`).
    Dragged,
    /// A box `along` × `across` mm in the fold's frame, below [`MIN_EDGE`].
    TooSmall { along: f64, across: f64 },
    /// Its top or bottom edge `gap` mm from the slanted fold.
    NearFold { side: Side, gap: f64 },
    /// A shape touching the slanted fold without crossing it.
    TouchesOnly,
    /// Reaches past the end of the slanted fold (its ends, mm).
    PastEnd { from: Point, to: Point },
    /// Standing square to its slanted fold, it meets another fold (that fold's piece).
    MeetsFold { from: Point, to: Point },
    /// A nested V-fold's `part` ("point" or "cut") `gap` mm from the point of the V-fold under it.
    NearParentPoint { part: &'static str, gap: f64 },
}

impl Slanted {
    fn words(&self, what: What, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Slanted::AcrossFolds { folds } => write!(
                f,
                "it is dragged across {folds} folds, at least one of them slanted: a {what} on a slanted fold stands square to \
                 that fold, so drag it across that fold only"
            ),
            Slanted::MeetsOthers { others } => write!(
                f,
                "it meets a slanted fold and {others} other fold{}: a {what} on a slanted fold stands square to that fold, so it \
                 must lie across it and no other fold",
                if *others > 1 { "s" } else { "" }
            ),
            Slanted::Dragged => f.write_str(
                "its folds were dragged to heights on the sheet, but it stands on a slanted fold, whose folds are not level: \
                 draw it again across the slanted fold instead",
            ),
            Slanted::TooSmall { along, across } => write!(
                f,
                "the {what} is {along:.2} × {across:.2} mm along and across its slanted fold, smaller than the shortest \
                 cuttable edge ({MIN_EDGE} mm)"
            ),
            Slanted::NearFold { side, gap } => write!(
                f,
                "its {side} edge is {gap:.2} mm from the slanted fold it stands on; keep at least {MIN_EDGE} mm away"
            ),
            Slanted::TouchesOnly => write!(
                f,
                "it touches a slanted fold without crossing it: draw the {what} across the fold (a part on each side), or clear of it"
            ),
            Slanted::PastEnd { from, to } => write!(
                f,
                "it reaches past the end of the slanted fold it stands on (from ({:.1}, {:.1}) to ({:.1}, {:.1})): keep the \
                 {what} at least {MIN_EDGE} mm inside that fold's ends",
                from.x, from.y, to.x, to.y
            ),
            Slanted::MeetsFold { from, to } => write!(
                f,
                "standing square to its slanted fold, the {what} also meets another fold (from ({:.1}, {:.1}) to ({:.1}, {:.1})); \
                 move it along the slanted fold or make it smaller",
                from.x, from.y, to.x, to.y
            ),
            Slanted::NearParentPoint { part, gap } => write!(
                f,
                "the V-fold's {part} is {gap:.2} mm from the point of the V-fold it stands on, where that V-fold's folds meet; \
                 move it at least {MIN_EDGE} mm along the slanted fold"
            ),
        }
    }
}

/// What went wrong, with the numbers (mm, degrees) it needs. `Display`: plain words.
#[derive(Clone, Debug, PartialEq)]
pub enum Reason {
    /// A box's dragged top fold at or below its bottom fold.
    FoldsCrossed {
        top: f64,
        bottom: f64,
    },
    /// Folds dragged on a V-fold, which has no top and bottom folds.
    NoFoldsToDrag,
    /// Folds dragged on a shape that spans no fold (a hole).
    HoleHasNoFolds,
    /// A polygon's or stroke's points make no outline.
    Outline(OutlineError),
    /// A box dragged as a line.
    DegenerateBox {
        width: f64,
        height: f64,
    },
    /// Smaller than the shortest cuttable edge.
    TooSmall {
        what: What,
        width: f64,
        height: f64,
    },
    /// Reaches past the sheet (`rect` is the feature's extent, `sheet` the card's size).
    OffSheet {
        what: What,
        rect: Rect,
        sheet: (f64, f64),
    },
    /// Closer than [`MIN_EDGE`] to the sheet's edge.
    NearSheetEdge {
        what: What,
        margin: f64,
    },
    /// Meets a slanted fold (a V-fold's diagonal) without standing on it.
    SlantedFold {
        what: What,
    },
    /// Standing on a slanted fold is refused: see [`Slanted`].
    Slanted {
        what: What,
        why: Slanted,
    },
    /// A box's top or bottom edge `gap` mm from a fold at `fold_y`.
    NearFold {
        side: Side,
        gap: f64,
        fold_y: f64,
    },
    /// Spans several folds at the same depth (their heights).
    SpansFolds {
        what: What,
        ys: Vec<f64>,
    },
    /// Reaches past the end of the fold it spans (at `fold_y`).
    PastFoldEnd {
        fold_y: f64,
    },
    OverlapsHole {
        hole: FeatureRef,
    },
    HidesFeature {
        other: FeatureRef,
    },
    InsideHole {
        hole: FeatureRef,
    },
    /// The shape's truncation into top, middle and bottom folds fails.
    Truncation(ShapeError),
    /// A V-fold's cut and point do not make a V-fold.
    VFold(VFoldError),
    /// A V-fold's cut with fewer than two points, or no length.
    VFoldCutTooShort,
    /// A V-fold's cut crossing no fold.
    VFoldCrossesNoFold,
    /// A V-fold's cut crossing several folds.
    VFoldCrossesFolds {
        folds: usize,
    },
    /// A V-fold drawn on another V-fold's diagonal fold.
    VFoldOnDiagonal,
    /// A V-fold's point and cut on different stretches of its fold.
    VFoldAcrossStretches,
    /// A piece of an edge between two junctions shorter than [`MIN_EDGE`].
    ShortPiece {
        edge: EdgeName,
        length: f64,
    },
    /// Two edges that do not meet closer than [`MIN_EDGE`] (`mine` belongs to the refused feature).
    Clearance {
        mine: EdgeName,
        other: EdgeName,
        gap: f64,
    },
    NoBackdrop,
    /// A piece of paper joined by no fold (a point inside it, mm).
    FallsOut {
        inside: Point,
    },
    NoAlternation,
    /// Folds that do not close up at `theta`° (by `gap` mm).
    FoldsOpen {
        theta: f64,
        gap: f64,
    },
    /// A plane through the card by `depth` mm at `theta`°.
    ThroughCard {
        theta: f64,
        depth: f64,
    },
    /// Planes through each other at `theta`°, crossing along `crossing` mm (`other`: `None` when
    /// both are the refused feature's own).
    Collision {
        other: Option<PlaneName>,
        theta: f64,
        crossing: f64,
    },
    /// An edit named a feature the design does not have.
    NoSuchFeature {
        count: usize,
    },
    /// Resized to `width` × `height` mm, the feature would come `margin` mm from (negative: past)
    /// the card's `side` edge; the design fits cards from `fits` mm.
    OffResizedCard {
        width: f64,
        height: f64,
        side: &'static str,
        margin: f64,
        fits: (f64, f64),
    },
    /// The refusal of an edit: what the edit could not do, then the solver's reason.
    Edit {
        lead: EditLead,
        inner: Box<Reason>,
    },
}

/// What an edit could not do ([`Reason::Edit`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EditLead {
    /// Deleting a feature leaves a design that does not fold.
    CannotDelete,
    /// The design given to an edit does not fold as it is.
    NotAsItIs,
    /// A fold was moved and what is drawn on the feature cannot follow it there.
    ChildCannotFollow,
}

impl fmt::Display for EditLead {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EditLead::CannotDelete => "cannot delete",
            EditLead::NotAsItIs => "the design does not fold as it is, so it is not edited",
            EditLead::ChildCannotFollow => "what is drawn on it cannot follow the fold there",
        })
    }
}

impl Reason {
    /// This reason behind `lead`.
    pub fn behind(self, lead: EditLead) -> Reason {
        Reason::Edit { lead, inner: Box::new(self) }
    }
}

impl Reason {
    /// The words, with other features named (`named`) or in plain words.
    fn write(&self, f: &mut fmt::Formatter<'_>, named: bool) -> fmt::Result {
        let other = |r: &FeatureRef, word: &str, plain: &str| if named { r.named(word) } else { plain.to_string() };
        match self {
            Reason::FoldsCrossed { top, bottom } => {
                write!(f, "its top fold (y = {top:.1}) must stay above its bottom fold (y = {bottom:.1})")
            }
            Reason::NoFoldsToDrag => {
                f.write_str("a V-fold has no top and bottom folds to drag; move its point or its cut instead")
            }
            Reason::HoleHasNoFolds => f.write_str("it spans no fold, so it is a hole and has no folds to drag"),
            Reason::Outline(e) => fmt::Display::fmt(e, f),
            Reason::DegenerateBox { width, height } => {
                write!(f, "the box is degenerate ({width:.3} × {height:.3} mm): drag a diagonal, not a line")
            }
            Reason::TooSmall { what, width, height } => write!(
                f,
                "the {what} is {width:.2} × {height:.2} mm, smaller than the shortest cuttable edge ({MIN_EDGE} mm)"
            ),
            Reason::OffSheet { what, rect: r, sheet } => write!(
                f,
                "the {what} ({:.1}, {:.1})–({:.1}, {:.1}) extends past the sheet (0, 0)–({}, {})",
                r.x0, r.y0, r.x1, r.y1, sheet.0, sheet.1
            ),
            Reason::NearSheetEdge { what, margin } => write!(
                f,
                "the {what} comes {margin:.2} mm from the sheet's edge; keep at least {MIN_EDGE} mm of paper around it"
            ),
            Reason::SlantedFold { what } => write!(
                f,
                "it meets a slanted fold without standing on it: a {what} on a slanted fold is drawn square to that fold, \
                 by dragging across it (from one side of the fold to the other) and across no other fold"
            ),
            Reason::Slanted { what, why } => why.words(*what, f),
            Reason::NearFold { side, gap, fold_y } => write!(
                f,
                "its {side} edge is {gap:.2} mm from a fold at y = {fold_y:.2}; keep at least {MIN_EDGE} mm away, or cross the fold"
            ),
            Reason::SpansFolds { what, ys } => {
                let ys: Vec<String> = ys.iter().map(|y| format!("{y:.1}")).collect();
                write!(
                    f,
                    "it spans {} folds at the same depth (at y = {}); a {what} must span one fold (drawn over others, the outermost), or none to make a hole",
                    ys.len(),
                    ys.join(", ")
                )
            }
            Reason::PastFoldEnd { fold_y } => {
                write!(f, "it reaches past the end of the fold it spans (y = {fold_y:.1}); keep it on that fold")
            }
            Reason::OverlapsHole { hole } => write!(
                f,
                "it overlaps {}; draw it beside the hole (there is no paper in it to fold)",
                other(hole, "hole", "a hole")
            ),
            Reason::HidesFeature { other: o } => {
                write!(f, "it would hide {} completely; delete that one instead", other(o, "feature", "a shape drawn before it"))
            }
            Reason::InsideHole { hole } => {
                write!(f, "it lies inside {}, where the paper has been cut away", other(hole, "hole", "a hole"))
            }
            Reason::Truncation(e) => fmt::Display::fmt(e, f),
            Reason::VFold(e) => fmt::Display::fmt(e, f),
            Reason::VFoldCutTooShort => f.write_str("a V-fold's cut needs at least two points and some length"),
            Reason::VFoldCrossesNoFold => f.write_str("the V-fold's cut must cross a fold once, and it crosses none"),
            Reason::VFoldCrossesFolds { folds } => {
                write!(f, "the V-fold's cut crosses {folds} folds; it must cross exactly one, once")
            }
            Reason::VFoldOnDiagonal => f.write_str(
                "V-folds on the diagonal fold of another V-fold are not supported: there is no exact 3D solution for them here",
            ),
            Reason::VFoldAcrossStretches => f.write_str(
                "the V-fold's point and cut must sit on one stretch of its fold, inside the feature it is drawn on",
            ),
            Reason::ShortPiece { edge, length } => {
                if named {
                    write!(
                        f,
                        "it leaves a piece of {} only {length:.2} mm long between the edges that meet its ends, \
                         shorter than the {MIN_EDGE} mm paper needs; move its edges apart or make them meet",
                        edge.named()
                    )
                } else {
                    let (name, _, the) = edge.plain();
                    let the = if the { "the " } else { "" };
                    write!(f, "this piece of {the}{name} is only {length:.2} mm long; paper needs {MIN_EDGE} mm")
                }
            }
            Reason::Clearance { mine, other, gap } => {
                if named {
                    write!(
                        f,
                        "{} comes {gap:.2} mm from {}, closer than the {MIN_EDGE} mm paper needs; move it away or make them meet",
                        mine.named(),
                        other.named()
                    )
                } else {
                    let ((m1, ms, _), (o1, _, the)) = (mine.plain(), other.plain());
                    if m1 == o1 {
                        write!(f, "these two {ms} are {gap:.2} mm apart; paper needs {MIN_EDGE} mm")
                    } else {
                        write!(f, "this {m1} is {gap:.2} mm from {} {o1}; paper needs {MIN_EDGE} mm", if the { "the" } else { "a" })
                    }
                }
            }
            Reason::NoBackdrop => f.write_str("the card has no separate backdrop and base"),
            Reason::FallsOut { inside } => write!(
                f,
                "a piece of paper around ({:.1}, {:.1}) is joined to the card by no fold and would fall out",
                inside.x, inside.y
            ),
            Reason::NoAlternation => f.write_str("its planes cannot alternate between vertical and horizontal across its folds"),
            Reason::FoldsOpen { theta, gap } => {
                write!(f, "its folds do not close up when the card opens to {theta}° (off by {gap:.3} mm)")
            }
            Reason::ThroughCard { theta, depth } => {
                write!(f, "it would pass {depth:.2} mm through the card at an opening of {theta}°")
            }
            Reason::Collision { other, theta, crossing } => {
                match other {
                    None => f.write_str("two of its planes would pass through each other")?,
                    Some(p) => write!(f, "it would pass through {}", if named { p.named() } else { p.plain().to_string() })?,
                }
                write!(f, " at an opening of {theta}° (they cross along {crossing:.1} mm); move it clear or make it smaller")
            }
            Reason::NoSuchFeature { count } => write!(f, "there is no such feature (the design has {count})"),
            Reason::Edit { lead, inner } => {
                write!(f, "{lead}: ")?;
                inner.write(f, named)
            }
            Reason::OffResizedCard { width, height, side, margin, fits } => {
                if *margin < 0.0 {
                    write!(f, "at {width} × {height} mm it would reach {:.2} mm past the card's {side} edge", -margin)?;
                } else {
                    write!(
                        f,
                        "at {width} × {height} mm it would come {margin:.2} mm from the card's {side} edge, closer than the {MIN_EDGE} mm of paper it needs"
                    )?;
                }
                write!(
                    f,
                    "; this design fits cards from {:.2} × {:.2} mm (features stay where they are relative to the central fold and the centre line)",
                    fits.0, fits.1
                )
            }
        }
    }

    /// The words with other features named ("it overlaps hole 3"), for `foldlings check`.
    pub fn named(&self) -> impl fmt::Display + '_ {
        struct Named<'a>(&'a Reason);
        impl fmt::Display for Named<'_> {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.write(f, true)
            }
        }
        Named(self)
    }

    /// Every feature the reason names, to renumber ([`Refusal::map_features`]).
    fn refs_mut(&mut self) -> Vec<&mut FeatureRef> {
        match self {
            Reason::OverlapsHole { hole: r } | Reason::HidesFeature { other: r } | Reason::InsideHole { hole: r } => {
                vec![r]
            }
            Reason::ShortPiece { edge, .. } => edge.owner_mut().into_iter().collect(),
            Reason::Clearance { mine, other, .. } => mine.owner_mut().into_iter().chain(other.owner_mut()).collect(),
            Reason::Collision { other: Some(PlaneName::Feature(r, _)), .. } => vec![r],
            Reason::Edit { inner, .. } => inner.refs_mut(),
            _ => vec![],
        }
    }
}

/// Plain words, without internal feature numbers.
impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write(f, false)
    }
}

/// A feature that cannot fold, why, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    /// The feature refused (solved index in a sketch; the design's index from
    /// [`crate::model::Model::solve`]).
    pub feature: usize,
    /// The refused feature is the mirror twin of `feature`.
    pub twin: bool,
    /// Its kind ("box", "polygon", "freeform", "vfold"; "card" for the master card).
    pub kind: &'static str,
    pub reason: Reason,
    /// Where on the sheet (design mm), where the check knows it: the two closest points of
    /// edges too close together, the two ends of a piece too short, a corner of the box too near
    /// a fold and the fold beside it, …; empty where there is no one place.
    pub at: Vec<Point>,
    /// Earlier features it is drawn over, when that is why (overlapping pop-ups fold only where
    /// their folds line up).
    pub drawn_over: Vec<FeatureRef>,
}

impl Refusal {
    /// A refusal of `feature` without a place.
    pub fn new(feature: usize, kind: &'static str, reason: Reason) -> Refusal {
        Refusal { feature, twin: false, kind, reason, at: vec![], drawn_over: vec![] }
    }

    /// The same, at `places` (design mm).
    pub fn at(mut self, places: Vec<Point>) -> Refusal {
        self.at = places;
        self
    }

    /// What the app shows: the reason in plain words, without internal feature numbers.
    pub fn plain_words(&self) -> String {
        let mut s = self.reason.to_string();
        if !self.drawn_over.is_empty() {
            s.push_str(OVER_PLAIN);
        }
        s
    }

    /// Renumber every feature the refusal names (the refused one, and those its reason names)
    /// through `map` (a sketch's feature index to the design's feature and whether it is the twin).
    pub fn map_features(&mut self, map: impl Fn(usize) -> FeatureRef) {
        let me = map(self.feature);
        self.feature = me.index;
        self.twin = me.twin;
        for r in self.reason.refs_mut().into_iter().chain(self.drawn_over.iter_mut()) {
            *r = map(r.index);
        }
    }
}

const OVER_PLAIN: &str = " (it is drawn over another pop-up: overlapping pop-ups fold only where their folds line up, so give them the same top and bottom folds or move it clear)";

/// The line `foldlings check` prints: "feature 2 (box) refused: it overlaps hole 0; …".
impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let twin = if self.twin { "'s mirror twin" } else { "" };
        write!(f, "feature {}{twin} ({}) refused: {}", self.feature, self.kind, self.reason.named())?;
        if !self.drawn_over.is_empty() {
            let list: Vec<String> = self.drawn_over.iter().map(|r| r.named("feature")).collect();
            write!(
                f,
                " (it is drawn over {}: overlapping pop-ups fold only where their folds line up, \
                 so give them the same top and bottom folds or move it clear)",
                list.join(", ")
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for Refusal {}

#[cfg(test)]
#[path = "refusal_tests.rs"]
mod tests;
