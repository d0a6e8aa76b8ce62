//! The design as the world's source of truth: the [`Doc`] resource holds the [`Design`], its
//! solved [`Model`], the undo history and a revision counter. All changes arrive as [`Edit`]
//! messages and are applied in [`AppSet::Solve`](super::schedule::AppSet::Solve) by the core's
//! [`edit::apply`](foldlings_core::edit::apply); the core solves only when an edit arrives, and a
//! refused edit never changes the design. A live drag ([`Edit::Live`]) solves on every pointer
//! move from the design as it was when the drag began, shows each position that folds without
//! an undo step, keeps the last one that folds where a position does not, and becomes one undo
//! step on release ([`Edit::EndDrag`]).

use super::schedule::AppSet;
use super::store;
use bevy::prelude::*;
use foldlings_core::design::{Design, DesignError, FeatureSpec, ProfileName};
use foldlings_core::edit::{self as core_edit, EditError};
use foldlings_core::model::Model;
use foldlings_export as export;
use std::path::{Path, PathBuf};

/// Undo steps kept (the issue asks for at least 200).
pub const UNDO_LIMIT: usize = 500;
/// How long a refusal stays beside the shape (seconds).
pub const NOTICE_SECS: f32 = 4.0;

/// The built-in example designs (name, JSON).
pub const EXAMPLES: &[(&str, &str)] = &[
    ("city", include_str!("../../../assets/examples/city.json")),
    ("towers", include_str!("../../../assets/examples/towers.json")),
    ("garden", include_str!("../../../assets/examples/garden.json")),
];

#[derive(Resource)]
pub struct Doc {
    pub design: Design,
    pub model: Model,
    /// Previous designs, newest last.
    pub undo: Vec<Design>,
    pub redo: Vec<Design>,
    /// Bumped on every change of `design`.
    pub revision: u64,
    /// Times the core solver ran (tests check that it runs only on edits).
    pub solves: u64,
    /// The gallery file this design autosaves to (`None`: `autosave.json`).
    pub file: Option<PathBuf>,
    /// During a live drag: the design (and its model) as it was when the drag began.
    pub drag: Option<(Design, Model)>,
}

/// Why [`Doc::open`] found no design to open: the file given (`None`: the built-in example) does
/// not load or does not fold. Its words are the command line's message.
#[derive(Debug)]
pub enum OpenError {
    Load(Option<PathBuf>, DesignError),
    Refused(Option<PathBuf>, foldlings_core::Refusal),
}

impl std::fmt::Display for OpenError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (OpenError::Load(p, _) | OpenError::Refused(p, _)) = self;
        if let Some(p) = p {
            write!(f, "{}: ", p.display())?;
        }
        match self {
            OpenError::Load(_, e) => e.fmt(f),
            OpenError::Refused(_, r) => r.fmt(f),
        }
    }
}

impl std::error::Error for OpenError {}

impl Doc {
    /// A document for an already valid design. Errors: the core's refusal.
    pub fn new(design: Design) -> Result<Doc, foldlings_core::Refusal> {
        let model = Model::solve(&design)?;
        Ok(Doc { design, model, undo: vec![], redo: vec![], revision: 1, solves: 1, file: None, drag: None })
    }

    /// The design to open: `path` if given, else the autosave in `data_dir`, else the city
    /// example. A broken autosave falls back to the example with a notice (second value).
    pub fn open(path: Option<&Path>, data_dir: &Path) -> Result<(Doc, Option<String>), OpenError> {
        if let Some(p) = path {
            let d = Design::load(p).map_err(|e| OpenError::Load(Some(p.to_path_buf()), e))?;
            return Doc::new(d).map(|d| (d, None)).map_err(|r| OpenError::Refused(Some(p.to_path_buf()), r));
        }
        let auto = autosave_path(data_dir);
        let mut notice = None;
        if store::exists(&auto) {
            match store::load_design(&auto)
                .map_err(|e| e.to_string())
                .and_then(|d| Doc::new(d).map_err(|r| r.to_string()))
            {
                Ok(mut d) => {
                    let link = auto.with_extension("file");
                    d.file = store::read(&link).ok().map(|s| PathBuf::from(s.trim())).filter(|p| store::exists(p));
                    return Ok((d, None));
                }
                Err(e) => notice = Some(format!("could not reopen the autosaved design ({e}); opened the example")),
            }
        }
        let city = Design::from_json(EXAMPLES[0].1).map_err(|e| OpenError::Load(None, e))?;
        Ok((Doc::new(city).map_err(|r| OpenError::Refused(None, r))?, notice))
    }

    /// Try a new design: solved and accepted (undo step recorded), or refused (unchanged).
    pub fn propose(&mut self, design: Design) -> Result<(), foldlings_core::Refusal> {
        let model = Model::solve(&design)?;
        self.accept(design, model);
        Ok(())
    }

    /// Take a new design already solved as `model` (one undo step).
    pub fn accept(&mut self, design: Design, model: Model) {
        self.solves += 1;
        let old = std::mem::replace(&mut self.design, design);
        self.undo.push(old);
        if self.undo.len() > UNDO_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.model = model;
        self.revision += 1;
    }

    /// Show a position of a live drag (already solved as `model`): no undo step; the design
    /// before the drag is kept until [`Doc::end_drag`].
    pub fn live(&mut self, design: Design, model: Model) {
        if self.drag.is_none() {
            self.drag = Some((self.design.clone(), self.model.clone()));
        }
        self.solves += 1;
        if design != self.design {
            self.design = design;
            self.model = model;
            self.revision += 1;
        }
    }

    /// The drag is over: what it reached is one undo step (none if nothing changed).
    pub fn end_drag(&mut self) {
        let Some((base, _)) = self.drag.take() else { return };
        if base != self.design {
            self.undo.push(base);
            if self.undo.len() > UNDO_LIMIT {
                self.undo.remove(0);
            }
            self.redo.clear();
        }
    }

    /// The drag was taken over (a pinch, Escape): back to the design before it.
    pub fn cancel_drag(&mut self) {
        let Some((design, model)) = self.drag.take() else { return };
        if design != self.design {
            self.design = design;
            self.model = model;
            self.revision += 1;
        }
    }

    fn restore(&mut self, design: Design) -> bool {
        self.solves += 1;
        match Model::solve(&design) {
            Ok(m) => {
                self.model = m;
                self.design = design;
                self.revision += 1;
                true
            }
            Err(_) => false,
        }
    }

    pub fn undo(&mut self) -> bool {
        let Some(prev) = self.undo.pop() else { return false };
        let cur = self.design.clone();
        if self.restore(prev.clone()) {
            self.redo.push(cur);
            true
        } else {
            self.undo.push(prev);
            false
        }
    }

    pub fn redo(&mut self) -> bool {
        let Some(next) = self.redo.pop() else { return false };
        let cur = self.design.clone();
        if self.restore(next.clone()) {
            self.undo.push(cur);
            true
        } else {
            self.redo.push(next);
            false
        }
    }

    /// Design feature `i` and every design feature drawn on it (directly or further down,
    /// mirror twins included), ascending.
    pub fn with_descendants(&self, i: usize) -> Vec<usize> {
        let m = &self.model;
        let feats = m.features();
        let origin = |s: usize| m.origin.get(s).map_or(s, |o| o.0);
        let mut out: Vec<usize> = (0..feats.len())
            .filter(|&k| {
                let mut cur = Some(k);
                while let Some(c) = cur {
                    if origin(c) == i {
                        return true;
                    }
                    cur = feats.get(c).and_then(|f| f.parent);
                }
                false
            })
            .map(origin)
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The solved features (indices into `model.features()`) that design feature `i` became:
    /// itself and its mirror twin.
    pub fn solved_of(&self, i: usize) -> Vec<usize> {
        (0..self.model.features().len()).filter(|&s| self.model.origin.get(s).map_or(s, |o| o.0) == i).collect()
    }

    /// The design feature a solved feature comes from.
    pub fn design_of(&self, solved: usize) -> usize {
        self.model.origin.get(solved).map_or(solved, |o| o.0)
    }
}

/// A change to the design.
#[derive(Message, Clone, Debug, PartialEq)]
pub enum Edit {
    /// Add features in one undo step, each with a mirror twin if `mirror`; `at` is where to
    /// show a refusal (sheet mm).
    Add {
        specs: Vec<FeatureSpec>,
        at: [f64; 2],
        mirror: bool,
    },
    /// Move feature `index` to a new spec (dragging folds).
    Replace {
        index: usize,
        spec: FeatureSpec,
    },
    /// Move the top and/or bottom fold of a polygon or freeform feature (`None`: leave it);
    /// the middle fold follows the parallelogram rule.
    SetFolds {
        index: usize,
        top: Option<f64>,
        bottom: Option<f64>,
    },
    /// Delete a feature with its descendants.
    Delete(usize),
    Undo,
    Redo,
    /// Open another design (gallery, new), autosaving to `file` from then on.
    Open {
        design: Design,
        file: Option<PathBuf>,
    },
    /// Rename the design.
    Rename(String),
    /// Resize the card (open sheet, mm); features keep their place about the central fold.
    Resize {
        width: f64,
        height: f64,
    },
    /// Choose the fabrication profile.
    SetProfile(ProfileName),
    /// Any edit of the core's, in one undo step (nudges, corners added or removed).
    Change(core_edit::Edit),
    /// One pointer position of a live drag: the edit from the design as it was when the drag
    /// began, shown if it folds (no undo step); if not, the reason at its place while the
    /// design stays at the last position that folded. Of several in one frame only the last is
    /// solved.
    Live(core_edit::Edit),
    /// The drag is released: what it reached is one undo step.
    EndDrag,
    /// The drag is abandoned: back to the design before it.
    CancelDrag,
}

/// The drawing tools (their state machines are in [`super::tools`]; their keys and labels in
/// [`super::keys`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ToolKind {
    Select,
    #[default]
    Box,
    Freeform,
    Polygon,
    Vfold,
}

impl ToolKind {
    pub const ALL: [ToolKind; 5] =
        [ToolKind::Select, ToolKind::Box, ToolKind::Freeform, ToolKind::Polygon, ToolKind::Vfold];

    /// Its name on a button ("Box").
    pub fn name(self) -> &'static str {
        match self {
            ToolKind::Select => "Select",
            ToolKind::Box => "Box",
            ToolKind::Freeform => "Freeform",
            ToolKind::Polygon => "Polygon",
            ToolKind::Vfold => "V-fold",
        }
    }
}

/// A user command from the toolbar or the keyboard.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Tool(ToolKind),
    Undo,
    Redo,
    DeleteSelected,
    ToggleOpen,
    /// Nudge the opening angle target (degrees).
    Angle(f32),
    /// Set the opening angle directly (slider).
    SetAngle(f32),
    ToggleMirror,
    TogglePreview,
    /// Fit the card in the sketch view again (zoom 1, no pan).
    FitSketch,
    /// Open or close the export folder chooser.
    ChooseFolder,
    /// Zoom the 3D preview by this factor (> 1: closer).
    ZoomPreview(f32),
    ExportSvg,
    ExportFold,
    /// DXF for cutter software, folds as the design's profile makes them (laser, plotter:
    /// perforated; hand: whole).
    ExportDxf,
    /// A PNG picture of the 3D card (handled by the window's UI: it needs the renderer).
    ExportPng,
    /// Open the gallery (ignored where there is none: the kiosk).
    OpenGallery,
    /// Move the selected feature by this much (sheet mm): the arrow keys.
    Nudge([f64; 2]),
}

/// The selected feature (index into the design's features).
#[derive(Resource, Default, Debug, Clone, Copy, PartialEq)]
pub struct Selection(pub Option<usize>);

/// Mirror new features about the card's vertical centre line.
#[derive(Resource, Default, Debug, Clone, Copy, PartialEq)]
pub struct Mirror(pub bool);

/// A message beside the canvas for a few seconds: a refusal (with the refused shape) or news
/// such as "saved city.svg".
#[derive(Resource, Default, Debug, Clone)]
pub struct Notice {
    pub text: String,
    /// Where to show it (sheet mm); `None`: in the status bar.
    pub at: Option<[f64; 2]>,
    /// The refused shape's points, drawn in red.
    pub shape: Vec<[f64; 2]>,
    /// Where the refusal is (sheet mm: both places of edges too close together, the ends of a
    /// piece too short), ringed on the sketch; empty when the solver knows no place.
    pub places: Vec<[f64; 2]>,
    /// A fix offered in one tap beside the words, where the solver knows one.
    pub fix: Option<Fix>,
    /// Seconds of `Time::elapsed` when it disappears.
    pub until: f32,
}

/// A fix the app offers in one tap beside a refusal: its words ("move it 0.75 mm right") and
/// the edit that makes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Fix {
    pub label: String,
    pub edit: Edit,
}

/// What a refused edit shows: the words beside the shape (plain, without the internal feature
/// numbers, where the solver words it so), the places to mark, and the refusal in full for
/// [`LastRefusal`] (as `foldlings check` says it).
#[derive(Clone, Debug, PartialEq)]
pub struct Why {
    pub text: String,
    pub places: Vec<[f64; 2]>,
    pub full: String,
    pub fix: Option<Fix>,
}

impl From<String> for Why {
    fn from(text: String) -> Why {
        Why { full: text.clone(), text, places: vec![], fix: None }
    }
}

impl From<&foldlings_core::Refusal> for Why {
    fn from(r: &foldlings_core::Refusal) -> Why {
        Why::prefixed("", r)
    }
}

impl Why {
    /// A refusal of an edit (`what`: "cannot delete: ", …): its plain words and places, and the
    /// refusal in full.
    pub fn prefixed(what: &str, r: &foldlings_core::Refusal) -> Why {
        Why { text: format!("{what}{}", r.plain_words()), places: places(r), full: format!("{what}{r}"), fix: None }
    }
}

/// A refusal's places as the sketch marks them.
fn places(r: &foldlings_core::Refusal) -> Vec<[f64; 2]> {
    r.at.iter().map(|p| [p.x, p.y]).collect()
}

impl From<foldlings_core::edit::ResizeError> for Why {
    fn from(e: foldlings_core::edit::ResizeError) -> Why {
        Why {
            text: format!("cannot resize: {}", e.plain_words()),
            places: e.refusal().map(places).unwrap_or_default(),
            full: format!("cannot resize: {e}"),
            fix: None,
        }
    }
}

impl From<EditError> for Why {
    fn from(e: EditError) -> Why {
        match e {
            EditError::Refused { refusal, .. } => Why::from(&refusal),
            EditError::Invalid(s) | EditError::Profile(s) => Why::from(s),
        }
    }
}

impl From<foldlings_core::snap::NotFitted> for Why {
    fn from(e: foldlings_core::snap::NotFitted) -> Why {
        match e {
            foldlings_core::snap::NotFitted::Refused(r) => Why::from(&r),
            foldlings_core::snap::NotFitted::Profile(s) => Why::from(s),
        }
    }
}

impl Notice {
    /// A message for the status bar (not beside a shape), shown for [`NOTICE_SECS`] from `now`.
    pub fn status(text: String, now: f32) -> Notice {
        Notice { text, at: None, shape: vec![], places: vec![], fix: None, until: now + NOTICE_SECS }
    }

    pub fn visible(&self, now: f32) -> bool {
        !self.text.is_empty() && now < self.until
    }
}

/// Text of the last refusal, kept for tests and the status line.
#[derive(Resource, Default, Debug, Clone)]
pub struct LastRefusal(pub Option<String>);

/// A notice to show at start (a broken autosave).
#[derive(Resource, Debug, Clone)]
pub struct StartNotice(pub String);

/// Where autosaves and exports go.
#[derive(Resource, Debug, Clone)]
pub struct DataDir(pub PathBuf);

pub use super::store::data_dir;

pub fn autosave_path(data_dir: &Path) -> PathBuf {
    data_dir.join("autosave.json")
}

/// Revision last written to disk.
#[derive(Resource, Default)]
struct Saved(u64);

pub fn plugin(app: &mut App) {
    app.add_message::<Edit>()
        .add_message::<Action>()
        .init_resource::<Selection>()
        .init_resource::<Mirror>()
        .init_resource::<Notice>()
        .init_resource::<LastRefusal>()
        .init_resource::<Saved>()
        .add_systems(Startup, start_notice)
        .init_resource::<LastExport>()
        .add_systems(Update, export_actions.in_set(AppSet::Tools))
        .add_systems(Update, (apply_edits, autosave).chain().in_set(AppSet::Solve));
}

fn start_notice(
    start: Option<Res<StartNotice>>,
    mut notice: ResMut<Notice>,
    time: Res<Time>,
    mut saved: ResMut<Saved>,
    doc: Res<Doc>,
) {
    // The design as opened is on disk already (or is an example): no autosave until it changes.
    saved.0 = doc.revision;
    if let Some(s) = start {
        *notice = Notice {
            text: s.0.clone(),
            at: None,
            shape: vec![],
            places: vec![],
            fix: None,
            until: time.elapsed_secs() + 2.0 * NOTICE_SECS,
        };
    }
}

fn spec_points(s: &FeatureSpec) -> Vec<[f64; 2]> {
    match s {
        FeatureSpec::Box { from, to } => vec![*from, [to[0], from[1]], *to, [from[0], to[1]]],
        FeatureSpec::Polygon { points } | FeatureSpec::Freeform { points } => points.clone(),
        FeatureSpec::Vfold { cut, .. } => cut.clone(),
    }
}

/// Where to show the refusal of a core edit when the solver names no place: the point the
/// edit moves, or the feature's first point.
fn edit_at(d: &Design, e: &core_edit::Edit) -> Option<[f64; 2]> {
    use core_edit::Edit as E;
    let first = |i: usize| d.features.get(i).and_then(|f| spec_points(f).first().copied());
    match e {
        E::MoveCorner { to, .. } | E::MovePoint { to, .. } | E::MoveCutEnd { to, .. } => Some(*to),
        E::AddCorner { at, .. } => Some(*at),
        E::Move { index, by } => first(*index).map(|p| [p[0] + by[0], p[1] + by[1]]),
        E::MoveFold { index, y, .. } => first(*index).map(|p| [p[0], *y]),
        E::Replace { spec, .. } => spec_points(spec).first().copied(),
        E::SetFolds { index, top, bottom } => first(*index).map(|p| [p[0], top.or(*bottom).unwrap_or(p[1])]),
        E::RemoveCorner { index, .. } | E::Delete(index) => first(*index),
        E::Add { specs, .. } => specs.first().and_then(|s| spec_points(s).first().copied()),
        E::Resize { .. } => None,
    }
}

/// Apply edits in order; solve once per edit (of a live drag's moves in one frame, the last).
/// The core makes every edit ([`core_edit::apply_solved`]); here it is recorded (undo, selection)
/// and a refusal is shown beside the shape with its places. A refused edit keeps the design.
pub fn apply_edits(
    mut edits: MessageReader<Edit>,
    mut doc: ResMut<Doc>,
    mut selection: ResMut<Selection>,
    mut notice: ResMut<Notice>,
    mut last: ResMut<LastRefusal>,
    time: Res<Time>,
) {
    let all: Vec<Edit> = edits.read().cloned().collect();
    for (n, edit) in all.iter().enumerate() {
        if matches!(edit, Edit::Live(_)) && matches!(all.get(n + 1), Some(Edit::Live(_))) {
            continue;
        }
        if !matches!(edit, Edit::Live(_) | Edit::EndDrag | Edit::CancelDrag) {
            // Anything else ends a drag first (its positions are one undo step).
            doc.end_drag();
        }
        let now = time.elapsed_secs();
        // A refusal shown before this edit, and the design it was about.
        let (shown, revision) = (notice.until, doc.revision);
        let mut refuse = |why: Why, at: Option<[f64; 2]>, shape: Vec<[f64; 2]>| {
            last.0 = Some(why.full);
            *notice = Notice { text: why.text, at, shape, places: why.places, fix: why.fix, until: now + NOTICE_SECS };
        };
        // A core edit of the current design in one undo step, refused at its place.
        let mut change = |doc: &mut Doc, e: core_edit::Edit, shape: Vec<[f64; 2]>| -> bool {
            match core_edit::apply_solved(&doc.design, Some(&doc.model), &e) {
                Ok(a) => {
                    doc.accept(a.design, a.model);
                    true
                }
                Err(err) => {
                    refuse(err.into(), edit_at(&doc.design, &e), shape);
                    false
                }
            }
        };
        match edit {
            Edit::Add { specs, at, mirror } => {
                let e = core_edit::Edit::Add { specs: specs.clone(), mirror: *mirror };
                match core_edit::apply_solved(&doc.design, Some(&doc.model), &e) {
                    Ok(a) => {
                        let n = a.design.features.len();
                        let nudged = a.nudged;
                        doc.accept(a.design, a.model);
                        selection.0 = Some(n - 1);
                        if let Some([dx, dy]) = nudged {
                            *notice = Notice {
                                text: format!(
                                    "moved {:.2} mm so that it folds within the {} profile's limits",
                                    dx.hypot(dy),
                                    profile_of(&doc.design).name
                                ),
                                at: Some(*at),
                                shape: vec![],
                                places: vec![],
                                fix: None,
                                until: now + NOTICE_SECS,
                            };
                        }
                    }
                    Err(err) => {
                        // One shape refused for a spot: the core offers the smallest move that folds.
                        let fix = match &err {
                            EditError::Refused { fix: Some(s), .. } => Some(Fix {
                                label: format!("move it {:.2} mm", s.by[0].hypot(s.by[1])),
                                edit: Edit::Add {
                                    specs: vec![s.spec.clone()],
                                    at: [at[0] + s.by[0], at[1] + s.by[1]],
                                    mirror: false,
                                },
                            }),
                            _ => None,
                        };
                        let mut why: Why = err.into();
                        why.fix = fix;
                        refuse(why, Some(*at), specs.iter().flat_map(spec_points).collect());
                    }
                }
            }
            Edit::Replace { index, spec } => {
                change(&mut doc, core_edit::Edit::Replace { index: *index, spec: spec.clone() }, spec_points(spec));
            }
            Edit::SetFolds { index, top, bottom } => {
                change(&mut doc, core_edit::Edit::SetFolds { index: *index, top: *top, bottom: *bottom }, vec![]);
            }
            Edit::Change(e) => {
                let delete = matches!(e, core_edit::Edit::Delete(_));
                if change(&mut doc, e.clone(), vec![]) && delete {
                    selection.0 = None;
                }
            }
            Edit::Live(e) => {
                if doc.drag.is_none() {
                    doc.drag = Some((doc.design.clone(), doc.model.clone()));
                }
                let Some((base, model)) = doc.drag.as_ref() else { continue };
                match core_edit::apply_solved(base, Some(model), e) {
                    Ok(a) => {
                        doc.live(a.design, a.model);
                        // It folds here again: the reason shown for an earlier position goes.
                        if notice.visible(now) && notice.at.is_some() && notice.fix.is_none() {
                            *notice = Notice::default();
                        }
                    }
                    Err(err) => {
                        // The feature stays where it last folded; the reason shows at the spot.
                        let at = edit_at(base, e);
                        doc.solves += 1;
                        refuse(err.into(), at, vec![]);
                    }
                }
            }
            Edit::EndDrag => doc.end_drag(),
            Edit::CancelDrag => doc.cancel_drag(),
            Edit::Delete(i) => {
                if *i >= doc.design.features.len() {
                    continue;
                }
                // The core removes the feature with everything drawn on it (and keeps the
                // per-feature options in step).
                match core_edit::apply_solved(&doc.design, Some(&doc.model), &core_edit::Edit::Delete(*i)) {
                    Ok(a) => {
                        doc.accept(a.design, a.model);
                        selection.0 = None;
                    }
                    // The core's refusal says "cannot delete: …" itself.
                    Err(e) => refuse(e.into(), None, vec![]),
                }
            }
            Edit::Undo => {
                if doc.undo() {
                    selection.0 = None;
                }
            }
            Edit::Redo => {
                if doc.redo() {
                    selection.0 = None;
                }
            }
            Edit::Open { design, file } => {
                let design = design.clone();
                match doc.propose(design) {
                    Ok(()) => {
                        selection.0 = None;
                        doc.file = file.clone();
                        // A different design: its history starts here.
                        doc.undo.clear();
                    }
                    Err(r) => refuse(Why::prefixed("cannot open: ", &r), None, vec![]),
                }
            }
            Edit::Resize { width, height } => match core_edit::apply_solved(
                &doc.design,
                Some(&doc.model),
                &core_edit::Edit::Resize { width: *width, height: *height },
            ) {
                Ok(a) => doc.accept(a.design, a.model),
                Err(e) => {
                    let mut why = Why::from(e);
                    why.text = format!("cannot resize: {}", why.text);
                    why.full = format!("cannot resize: {}", why.full);
                    refuse(why, None, vec![]);
                }
            },
            Edit::SetProfile(kind) => {
                let p = kind.limits();
                let mut d = doc.design.clone();
                d.profile = (*kind).into();
                if d != doc.design {
                    // Choosing a profile never refuses: what the design already holds is
                    // reported (as `foldlings check --profile` would), new drawing keeps to it.
                    let m = Model::solve(&d).ok();
                    let n = m.as_ref().map_or(0, |m| foldlings_core::fabrication::violations(m, p).len());
                    if doc.propose(d).is_ok() && n > 0 {
                        refuse(format!("{n} places in this design are finer than the {} profile makes (foldlings check --profile {} lists them)", p.name, p.name).into(), None, vec![]);
                    }
                }
            }
            Edit::Rename(name) => {
                let mut d = doc.design.clone();
                let name = name.trim();
                d.name = (!name.is_empty()).then(|| name.to_string());
                if d != doc.design {
                    let _ = doc.propose(d);
                }
            }
        }
        // The design changed: an earlier refusal no longer applies (its words, shape and rings go).
        if doc.revision != revision && notice.until == shown && (!notice.places.is_empty() || !notice.shape.is_empty())
        {
            *notice = Notice::default();
        }
    }
}

/// The design's fabrication profile (an unknown name falls back to the default).
pub fn profile_of(d: &Design) -> &'static foldlings_core::fabrication::Profile {
    core_edit::profile_of(d)
}

/// Write the design atomically whenever it changed.
fn autosave(
    doc: Res<Doc>,
    mut saved: ResMut<Saved>,
    dir: Option<Res<DataDir>>,
    mut notice: ResMut<Notice>,
    time: Res<Time>,
) {
    if saved.0 == doc.revision {
        return;
    }
    saved.0 = doc.revision;
    let Some(dir) = dir else { return };
    // autosave.json is always the open design (reopened at start); a gallery design is also
    // written to its own file, named in autosave.file.
    let auto = autosave_path(&dir.0);
    let mut result = save_to(&auto, &doc.design);
    let link = auto.with_extension("file");
    if let Some(f) = &doc.file {
        result = result
            .and_then(|()| save_to(f, &doc.design))
            .and_then(|()| store::write(&link, f.to_string_lossy().as_bytes()));
    } else if store::exists(&link) {
        let _ = store::remove(&link);
    }
    if let Err(e) = result {
        *notice = Notice::status(format!("autosave failed: {e}"), time.elapsed_secs());
    }
}

/// Write a design atomically, creating its folder (in a browser: its storage key).
pub fn save_to(path: &Path, design: &Design) -> std::io::Result<()> {
    store::save_design(path, design)
}

/// A file-name-safe version of the design's name.
pub fn slug(design: &Design) -> String {
    let name = design.name.as_deref().unwrap_or("card");
    let s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '-' }).collect();
    let s = s.trim_matches('-').to_string();
    if s.is_empty() { "card".into() } else { s }
}

/// The file the last export wrote.
#[derive(Resource, Default, Debug, Clone)]
pub struct LastExport(pub Option<PathBuf>);

/// Where exports go: `$FOLDLINGS_EXPORT_DIR`, the folder the user picked, the documents
/// folder, or `exports/` in the data folder (see [`super::folder`]).
pub fn export_dir(data_dir: &Path) -> PathBuf {
    super::folder::export_dir(data_dir)
}

/// Write the SVG, FOLD or DXF file of the design to the export folder; name it in the status bar.
fn export_actions(
    mut actions: MessageReader<Action>,
    doc: Res<Doc>,
    dir: Option<Res<DataDir>>,
    mut notice: ResMut<Notice>,
    mut last: ResMut<LastExport>,
    time: Res<Time>,
) {
    for a in actions.read() {
        let (ext, mime, bytes) = match a {
            Action::ExportSvg => {
                ("svg", "image/svg+xml", export::svg(&doc.model, doc.design.name.as_deref()).into_bytes())
            }
            Action::ExportFold => {
                let v = export::fold(&doc.model, 90.0, doc.design.name.as_deref());
                ("fold", "application/json", serde_json::to_vec_pretty(&v).unwrap_or_default())
            }
            Action::ExportDxf => {
                let flavor = export::Flavor::of_profile(&doc.design.profile);
                ("dxf", "image/vnd.dxf", foldlings_export::dxf::dxf(&doc.model, flavor).into_bytes())
            }
            _ => continue,
        };
        let Some(dir) = dir.as_ref() else { continue };
        let folder = export_dir(&dir.0);
        let path = folder.join(format!("{}.{ext}", slug(&doc.design)));
        let text = match store::deliver(&path, mime, &bytes) {
            Ok(t) => {
                last.0 = Some(path.clone());
                t
            }
            Err(t) => t,
        };
        *notice = Notice::status(text, time.elapsed_secs());
    }
}
