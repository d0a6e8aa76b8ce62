//! Drawing tools. Each tool is a small state machine with one transition function,
//! `step(self, event, ctx) -> (Self, Option<Effect>)`, in plain Rust (sheet millimetres, no
//! ECS), so it is tested on its own. The [`tool_system`] feeds it [`ToolInput`]s from the
//! gesture layer and turns its effects into [`Edit`]s and selections.
//!
//! Editing in place (the Select tool): a press on a handle of the selected feature grabs it —
//! a polygon's corner, a V-fold's point or an end of its cut, the top or bottom fold of a box,
//! polygon or freeform — and a press elsewhere on a feature grabs the whole feature (and selects
//! it). Every pointer move of the drag is one [`Edit::Live`] (solved at once, shown if it
//! folds), the release one undo step. Handles are as large as a finger's tap
//! ([`super::input::TAP_PX`]). Grabbed on a mirror twin, the drag is mirrored onto the feature.
//! A tap on a corner of the selected polygon removes it (three stay), a tap on one of its
//! edges adds a corner there. Arrow keys nudge the selected feature ([`NUDGE_MM`], Shift:
//! [`NUDGE_SHIFT_MM`]).

use super::AppSet;
use super::doc::{Action, Doc, Edit, Mirror, Selection};
pub use super::input::{NUDGE_MM, NUDGE_SHIFT_MM, ToolEvent, ToolInput};
use super::mode::Screen;
use bevy::prelude::*;
use foldlings_core::design::FeatureSpec;
use foldlings_core::edit::{Edit as CoreEdit, End, Side};
use foldlings_core::sketch::FoldRole;
use kurbo::Shape as _;

pub type P = [f64; 2];

/// What a machine needs to know about the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ctx {
    /// Radius of a finger-sized tap target, in mm at the current zoom.
    pub tap: f64,
}

/// What a transition asks the app to do.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Add this feature (one undo step).
    Commit(FeatureSpec),
    /// Select whatever is under this point (or nothing).
    SelectAt(P),
    /// A drag that began at `at` is at `to` (solved live).
    Drag { at: P, to: P },
    /// The drag is released at `to` (one undo step).
    DragEnd { at: P, to: P },
    /// The drag was taken over (pinch, Escape).
    DragCancel,
}

/// A press becomes a drag once the pointer travels this fraction of the tap radius (about 2 mm
/// at the default zoom): a finger's wobble stays a tap, a deliberate drag starts at once.
pub const DRAG_START: f64 = 0.3;

fn dist(a: P, b: P) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Box: drag one diagonal. Commits on release if both sides are at least `MIN_SIDE`.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum BoxTool {
    #[default]
    Idle,
    Dragging {
        from: P,
        to: P,
    },
}

pub const MIN_SIDE: f64 = 1.0;

impl BoxTool {
    pub fn step(self, ev: ToolEvent, _ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (BoxTool::Idle, Down(p)) => (BoxTool::Dragging { from: p, to: p }, None),
            (BoxTool::Dragging { from, .. }, Move(p)) => (BoxTool::Dragging { from, to: p }, None),
            (BoxTool::Dragging { from, .. }, Up(to)) => {
                let big = (to[0] - from[0]).abs() >= MIN_SIDE && (to[1] - from[1]).abs() >= MIN_SIDE;
                let fx = [from[0].min(to[0]), from[1].min(to[1])];
                let tx = [from[0].max(to[0]), from[1].max(to[1])];
                (BoxTool::Idle, big.then_some(Effect::Commit(FeatureSpec::Box { from: fx, to: tx })))
            }
            (_, Cancel) => (BoxTool::Idle, None),
            (s, _) => (s, None),
        }
    }
}

/// Freeform: one continuous drag, closed and committed on release.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum FreeformTool {
    #[default]
    Idle,
    Stroke(Vec<P>),
}

/// Samples closer than this to the last one are dropped (mm).
pub const SAMPLE_MM: f64 = 0.5;

impl FreeformTool {
    pub fn step(self, ev: ToolEvent, _ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (FreeformTool::Idle, Down(p)) => (FreeformTool::Stroke(vec![p]), None),
            (FreeformTool::Stroke(mut pts), Move(p) | Up(p)) if !matches!(ev, Up(_)) => {
                if pts.last().is_none_or(|&l| dist(l, p) >= SAMPLE_MM) {
                    pts.push(p);
                }
                (FreeformTool::Stroke(pts), None)
            }
            (FreeformTool::Stroke(mut pts), Up(p)) => {
                if pts.last().is_none_or(|&l| dist(l, p) >= SAMPLE_MM) {
                    pts.push(p);
                }
                let fx = (pts.len() >= 3).then_some(Effect::Commit(FeatureSpec::Freeform { points: pts }));
                (FreeformTool::Idle, fx)
            }
            (_, Cancel) => (FreeformTool::Idle, None),
            (s, _) => (s, None),
        }
    }
}

/// Polygon: tap points; drag a vertex's control circle to move it; tap the first point to close.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolygonTool {
    pub points: Vec<P>,
    /// The vertex being dragged and where the press began.
    pub grab: Option<(usize, P)>,
    /// A press on empty paper (becomes a vertex on release).
    pub press: Option<P>,
    /// Where the mouse hovers: the preview draws the next edge to it.
    pub hover: Option<P>,
}

impl PolygonTool {
    pub fn step(mut self, ev: ToolEvent, ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match ev {
            Hover(p) => {
                self.hover = Some(p);
                (self, None)
            }
            Down(p) => {
                self.hover = None;
                match self.points.iter().position(|&q| dist(q, p) <= ctx.tap) {
                    Some(i) => self.grab = Some((i, p)),
                    None => self.press = Some(p),
                }
                (self, None)
            }
            Move(p) => {
                if let Some((i, _)) = self.grab {
                    self.points[i] = p;
                }
                (self, None)
            }
            Up(p) => {
                if let Some((i, start)) = self.grab.take() {
                    let tapped = dist(start, p) <= ctx.tap;
                    if i == 0 && tapped && self.points.len() >= 3 {
                        let pts = std::mem::take(&mut self.points);
                        return (PolygonTool::default(), Some(Effect::Commit(FeatureSpec::Polygon { points: pts })));
                    }
                } else if self.press.take().is_some() {
                    self.points.push(p);
                }
                (self, None)
            }
            Cancel => (PolygonTool::default(), None),
        }
    }
}

/// V-fold: drag the cut (crossing a fold), then tap the point on the fold.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum VfoldTool {
    #[default]
    Idle,
    Cutting(Vec<P>),
    /// The cut is drawn; waiting for the tap on the fold. The second field is where the
    /// mouse hovers or the finger rests (the preview marks the point there, snapped to the fold).
    Point(Vec<P>, Option<P>),
}

impl VfoldTool {
    pub fn step(self, ev: ToolEvent, _ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (VfoldTool::Idle, Down(p)) => (VfoldTool::Cutting(vec![p]), None),
            (VfoldTool::Cutting(mut c), Move(p)) => {
                if c.last().is_none_or(|&l| dist(l, p) >= SAMPLE_MM) {
                    c.push(p);
                }
                (VfoldTool::Cutting(c), None)
            }
            (VfoldTool::Cutting(mut c), Up(p)) => {
                if c.last().is_none_or(|&l| dist(l, p) >= SAMPLE_MM) {
                    c.push(p);
                }
                if c.len() >= 2 { (VfoldTool::Point(c, None), None) } else { (VfoldTool::Idle, None) }
            }
            (VfoldTool::Point(c, _), Hover(p) | Down(p) | Move(p)) => (VfoldTool::Point(c, Some(p)), None),
            (VfoldTool::Point(c, _), Up(p)) => {
                (VfoldTool::Idle, Some(Effect::Commit(FeatureSpec::Vfold { cut: c, point: p })))
            }
            (_, Cancel) => (VfoldTool::Idle, None),
            (s, _) => (s, None),
        }
    }
}

/// Select: tap a feature to select it; drag a handle or a feature to edit it (the app decides
/// what the press grabbed, [`grab_at`]). Every move of a drag is an effect; the release ends it.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum SelectTool {
    #[default]
    Idle,
    Pressed {
        at: P,
    },
    Dragging {
        at: P,
        last: P,
    },
}

impl SelectTool {
    pub fn step(self, ev: ToolEvent, ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (SelectTool::Idle, Down(p)) => (SelectTool::Pressed { at: p }, None),
            (SelectTool::Pressed { at }, Move(p)) if dist(at, p) > DRAG_START * ctx.tap => {
                (SelectTool::Dragging { at, last: p }, Some(Effect::Drag { at, to: p }))
            }
            (SelectTool::Dragging { at, last }, Move(p)) if p != last => {
                (SelectTool::Dragging { at, last: p }, Some(Effect::Drag { at, to: p }))
            }
            (SelectTool::Pressed { at }, Up(_)) => (SelectTool::Idle, Some(Effect::SelectAt(at))),
            // One edit (one undo step) per drag, on release.
            (SelectTool::Dragging { at, .. }, Up(p)) => (SelectTool::Idle, Some(Effect::DragEnd { at, to: p })),
            (SelectTool::Dragging { .. }, Cancel) => (SelectTool::Idle, Some(Effect::DragCancel)),
            (_, Cancel) => (SelectTool::Idle, None),
            (s, _) => (s, None),
        }
    }
}

/// What a press of the Select tool took hold of. Positions are where the handle was when the
/// drag began; a drag moves it by the pointer's travel. `twin`: grabbed on the mirror twin
/// (the travel's x is mirrored onto the feature).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grab {
    Body { index: usize, twin: bool },
    Fold { index: usize, side: Side, y: f64 },
    Corner { index: usize, corner: usize, from: P, twin: bool },
    Point { index: usize, from: P, twin: bool },
    CutEnd { index: usize, end: End, from: P, twin: bool },
}

impl Grab {
    pub fn index(&self) -> usize {
        match *self {
            Grab::Body { index, .. }
            | Grab::Fold { index, .. }
            | Grab::Corner { index, .. }
            | Grab::Point { index, .. }
            | Grab::CutEnd { index, .. } => index,
        }
    }

    /// The core edit for a pointer that went down at `at` and is now at `to`.
    pub fn edit(&self, at: P, to: P) -> CoreEdit {
        let d = [to[0] - at[0], to[1] - at[1]];
        let m = |twin: bool| if twin { [-d[0], d[1]] } else { d };
        let plus = |p: P, d: P| [p[0] + d[0], p[1] + d[1]];
        match *self {
            Grab::Body { index, twin } => CoreEdit::Move { index, by: m(twin) },
            Grab::Fold { index, side, y } => CoreEdit::MoveFold { index, side, y: y + d[1] },
            Grab::Corner { index, corner, from, twin } => {
                CoreEdit::MoveCorner { index, corner, to: plus(from, m(twin)) }
            }
            Grab::Point { index, from, twin } => CoreEdit::MovePoint { index, to: plus(from, m(twin)) },
            Grab::CutEnd { index, end, from, twin } => CoreEdit::MoveCutEnd { index, end, to: plus(from, m(twin)) },
        }
    }
}

/// A handle of a selected feature, where it is on the sheet (on a twin: mirrored there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handle {
    pub at: P,
    pub grab: Grab,
}

/// The handles of design feature `i` and of its mirror twin: a polygon's corners, a V-fold's
/// point and cut ends, and the middle of a box's, polygon's or freeform's top and bottom fold
/// (the whole fold line grabs it, see [`grab_at`]).
pub fn handles(doc: &Doc, i: usize) -> Vec<Handle> {
    let Some(spec) = doc.design.features.get(i) else { return vec![] };
    let w = doc.design.card.width;
    let mut out = vec![];
    for s in doc.solved_of(i) {
        let twin = doc.model.origin.get(s).is_some_and(|o| o.1);
        let place = |p: &P| if twin { [w - p[0], p[1]] } else { *p };
        match spec {
            FeatureSpec::Polygon { points } => {
                out.extend(points.iter().enumerate().map(|(corner, p)| Handle {
                    at: place(p),
                    grab: Grab::Corner { index: i, corner, from: *p, twin },
                }));
            }
            FeatureSpec::Vfold { cut, point } => {
                out.push(Handle { at: place(point), grab: Grab::Point { index: i, from: *point, twin } });
                if let (Some(a), Some(b)) = (cut.first(), cut.last()) {
                    out.push(Handle { at: place(a), grab: Grab::CutEnd { index: i, end: End::First, from: *a, twin } });
                    out.push(Handle { at: place(b), grab: Grab::CutEnd { index: i, end: End::Last, from: *b, twin } });
                }
            }
            _ => {}
        }
        if !matches!(spec, FeatureSpec::Vfold { .. })
            && let Some(f) = doc.model.features().get(s)
        {
            for (role, side) in [(FoldRole::Top, Side::Top), (FoldRole::Bottom, Side::Bottom)] {
                if let Some(fl) = f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role) {
                    let mid = fl.line.midpoint();
                    out.push(Handle { at: [mid.x, mid.y], grab: Grab::Fold { index: i, side, y: fl.line.p0.y } });
                }
            }
        }
    }
    out
}

/// What a press at `p` grabs: a handle of the selected feature within `tap` mm (corners and
/// points before folds; a fold anywhere along its line), else the topmost feature under it,
/// whole.
pub fn grab_at(doc: &Doc, selected: Option<usize>, p: P, tap: f64) -> Option<Grab> {
    if let Some(i) = selected {
        let hs = handles(doc, i);
        let point = hs
            .iter()
            .filter(|h| !matches!(h.grab, Grab::Fold { .. }))
            .map(|h| (dist(h.at, p), h.grab))
            .filter(|(d, _)| *d <= tap)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((_, g)) = point {
            return Some(g);
        }
        // A fold: within `tap` of its line, between its ends.
        for s in doc.solved_of(i) {
            let Some(f) = doc.model.features().get(s) else { continue };
            for (role, side) in [(FoldRole::Top, Side::Top), (FoldRole::Bottom, Side::Bottom)] {
                let Some(fl) = f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role) else {
                    continue;
                };
                let (x0, x1) = (fl.line.p0.x.min(fl.line.p1.x), fl.line.p0.x.max(fl.line.p1.x));
                if !matches!(doc.design.features[i], FeatureSpec::Vfold { .. })
                    && (p[1] - fl.line.p0.y).abs() <= tap
                    && p[0] >= x0 - tap
                    && p[0] <= x1 + tap
                {
                    return Some(Grab::Fold { index: i, side, y: fl.line.p0.y });
                }
            }
        }
    }
    let s = solved_at(doc, p, tap)?;
    let twin = doc.model.origin.get(s).is_some_and(|o| o.1);
    Some(Grab::Body { index: doc.design_of(s), twin })
}

/// The corner edit a tap at `p` makes of the selected polygon: on a corner, remove it; on an
/// edge (away from corners), add a corner at the foot of `p` on it. `None`: not on its outline.
pub fn corner_tap(doc: &Doc, selected: Option<usize>, p: P, tap: f64) -> Option<CoreEdit> {
    let i = selected?;
    let FeatureSpec::Polygon { points } = doc.design.features.get(i)? else { return None };
    let w = doc.design.card.width;
    for s in doc.solved_of(i) {
        let twin = doc.model.origin.get(s).is_some_and(|o| o.1);
        let q = if twin { [w - p[0], p[1]] } else { p };
        if let Some(corner) = points.iter().position(|c| dist(*c, q) <= tap) {
            return Some(CoreEdit::RemoveCorner { index: i, corner });
        }
        for k in 0..points.len() {
            let (a, b) = (points[k], points[(k + 1) % points.len()]);
            let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = ux * ux + uy * uy;
            if len2 <= 0.0 {
                continue;
            }
            let t = (((q[0] - a[0]) * ux + (q[1] - a[1]) * uy) / len2).clamp(0.0, 1.0);
            let foot = [a[0] + t * ux, a[1] + t * uy];
            if dist(foot, q) <= tap {
                let r = |v: f64| (v * 100.0).round() / 100.0;
                return Some(CoreEdit::AddCorner { index: i, after: k, at: [r(foot[0]), r(foot[1])] });
            }
        }
    }
    None
}

pub use super::doc::ToolKind;

/// The current tool and its state.
#[derive(Resource, Clone, Debug, PartialEq)]
pub enum Tool {
    Select(SelectTool),
    Box(BoxTool),
    Freeform(FreeformTool),
    Polygon(PolygonTool),
    Vfold(VfoldTool),
}

impl Default for Tool {
    fn default() -> Self {
        Tool::new(ToolKind::default())
    }
}

impl Tool {
    pub fn new(kind: ToolKind) -> Tool {
        match kind {
            ToolKind::Select => Tool::Select(default()),
            ToolKind::Box => Tool::Box(default()),
            ToolKind::Freeform => Tool::Freeform(default()),
            ToolKind::Polygon => Tool::Polygon(default()),
            ToolKind::Vfold => Tool::Vfold(default()),
        }
    }

    pub fn kind(&self) -> ToolKind {
        match self {
            Tool::Select(_) => ToolKind::Select,
            Tool::Box(_) => ToolKind::Box,
            Tool::Freeform(_) => ToolKind::Freeform,
            Tool::Polygon(_) => ToolKind::Polygon,
            Tool::Vfold(_) => ToolKind::Vfold,
        }
    }

    pub fn step(self, ev: ToolEvent, ctx: &Ctx) -> (Tool, Option<Effect>) {
        match self {
            Tool::Select(s) => wrap(s.step(ev, ctx), Tool::Select),
            Tool::Box(s) => wrap(s.step(ev, ctx), Tool::Box),
            Tool::Freeform(s) => wrap(s.step(ev, ctx), Tool::Freeform),
            Tool::Polygon(s) => wrap(s.step(ev, ctx), Tool::Polygon),
            Tool::Vfold(s) => wrap(s.step(ev, ctx), Tool::Vfold),
        }
    }

    /// What to draw while the tool works: cut polylines, fold lines, vertex handles.
    pub fn preview(&self) -> ToolPreview {
        let mut p = ToolPreview::default();
        match self {
            Tool::Box(BoxTool::Dragging { from, to }) => {
                let (x0, x1) = (from[0].min(to[0]), from[0].max(to[0]));
                let (y0, y1) = (from[1].min(to[1]), from[1].max(to[1]));
                p.cuts.push(vec![[x0, y0], [x0, y1]]);
                p.cuts.push(vec![[x1, y0], [x1, y1]]);
                p.folds.push(([x0, y0], [x1, y0]));
                p.folds.push(([x0, y1], [x1, y1]));
            }
            Tool::Freeform(FreeformTool::Stroke(pts)) => p.cuts.push(pts.clone()),
            Tool::Polygon(t) => {
                let mut line = t.points.clone();
                if let (Some(h), false) = (t.hover, t.points.is_empty()) {
                    line.push(h);
                }
                p.cuts.push(line);
                p.handles = t.points.clone();
            }
            Tool::Vfold(VfoldTool::Cutting(c)) => p.cuts.push(c.clone()),
            Tool::Vfold(VfoldTool::Point(c, at)) => {
                p.cuts.push(c.clone());
                p.apex = at.map(|a| (c.clone(), a));
            }
            _ => {}
        }
        p
    }
}

fn wrap<S>((s, e): (S, Option<Effect>), f: impl FnOnce(S) -> Tool) -> (Tool, Option<Effect>) {
    (f(s), e)
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ToolPreview {
    pub cuts: Vec<Vec<P>>,
    pub folds: Vec<(P, P)>,
    pub handles: Vec<P>,
    /// A V-fold waiting for its point: the cut and where the pointer is. The sketch snaps the
    /// point onto the fold the cut crosses ([`vfold_apex`]) and previews the two diagonals.
    pub apex: Option<(Vec<P>, P)>,
}

/// Where a V-fold's point would land for a pointer at `at`: its foot on the visible fold that
/// the cut crosses, nearest to `at` (`None`: the cut crosses no fold, or the foot is off it).
pub fn vfold_apex(doc: &Doc, cut: &[P], at: P) -> Option<P> {
    use kurbo::{Line, ParamCurve, ParamCurveNearest, Point};
    let pt = |p: &P| Point::new(p[0], p[1]);
    let pieces: Vec<Line> = cut.windows(2).map(|w| Line::new(pt(&w[0]), pt(&w[1]))).collect();
    let crosses = |l: &Line| pieces.iter().any(|c| !kurbo::PathSeg::Line(*c).intersect_line(*l).is_empty());
    doc.model
        .sketch
        .folds
        .iter()
        .filter(|f| matches!(f.role, FoldRole::Master | FoldRole::Top | FoldRole::Middle | FoldRole::Bottom))
        .flat_map(|f| f.visible.iter().map(move |&(a, b)| Line::new(f.line.eval(a), f.line.eval(b))))
        .filter(|l| crosses(l))
        .map(|l| {
            let n = l.nearest(pt(&at), 1e-9);
            (n.distance_sq, l.eval(n.t))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, p)| [p.x, p.y])
}

pub fn plugin(app: &mut App) {
    app.add_message::<ToolInput>()
        .init_resource::<Tool>()
        .init_resource::<DragGrab>()
        .add_systems(Update, (actions, tool_system).chain().in_set(AppSet::Tools));
}

/// What the Select tool's drag holds (decided on its first move, from the design before it).
#[derive(Resource, Default, Debug, Clone, Copy, PartialEq)]
pub struct DragGrab(pub Option<Grab>);

/// The design feature whose (solved) outline is topmost under `p`, or within `tap` mm of it.
pub fn feature_at(doc: &Doc, p: P, tap: f64) -> Option<usize> {
    solved_at(doc, p, tap).map(|s| doc.design_of(s))
}

fn solved_at(doc: &Doc, p: P, tap: f64) -> Option<usize> {
    let pt = kurbo::Point::new(p[0], p[1]);
    let feats = doc.model.features();
    feats.iter().rev().find(|f| f.outline.winding(pt) != 0).map(|f| f.index).or_else(|| {
        feats
            .iter()
            .rev()
            .find(|f| {
                f.bbox.inflate(tap, tap).contains(pt) && {
                    let r = f.bbox;
                    let dx = (pt.x - r.x0).abs().min((pt.x - r.x1).abs());
                    let dy = (pt.y - r.y0).abs().min((pt.y - r.y1).abs());
                    dx.min(dy) <= tap
                }
            })
            .map(|f| f.index)
    })
}

fn spec_anchor(spec: &FeatureSpec) -> P {
    match spec {
        FeatureSpec::Box { from, .. } => *from,
        FeatureSpec::Polygon { points } | FeatureSpec::Freeform { points } => {
            points.first().copied().unwrap_or_default()
        }
        FeatureSpec::Vfold { point, .. } => *point,
    }
}

/// Toolbar and keyboard commands that concern tools and edits.
fn actions(
    mut actions: MessageReader<Action>,
    mut tool: ResMut<Tool>,
    mut edits: MessageWriter<Edit>,
    selection: Res<Selection>,
    mut mirror: ResMut<Mirror>,
    mut layout: ResMut<super::input::Layout>,
    mut gallery: Option<ResMut<super::gallery::Gallery>>,
    screen: Res<State<Screen>>,
    mut next_screen: ResMut<NextState<Screen>>,
    mut grab: ResMut<DragGrab>,
) {
    for a in actions.read() {
        match *a {
            Action::Tool(k) => {
                // A tool key (Escape too) during a drag abandons it: back to the design before.
                if grab.0.take().is_some() {
                    edits.write(Edit::CancelDrag);
                    *tool = Tool::new(k);
                }
                if tool.kind() != k {
                    *tool = Tool::new(k);
                }
            }
            Action::Undo => {
                edits.write(Edit::Undo);
            }
            Action::Redo => {
                edits.write(Edit::Redo);
            }
            Action::DeleteSelected => {
                if let Some(i) = selection.0 {
                    edits.write(Edit::Delete(i));
                }
            }
            Action::Nudge(by) => {
                if let Some(index) = selection.0 {
                    edits.write(Edit::Change(CoreEdit::Move { index, by }));
                }
            }
            Action::ToggleMirror => mirror.0 = !mirror.0,
            Action::FitSketch => {
                layout.zoom = 1.0;
                layout.pan = Vec2::ZERO;
            }
            Action::TogglePreview => {
                use super::input::Views;
                layout.views = if layout.views == Views::Sketch { Views::Both } else { Views::Sketch };
            }
            Action::OpenGallery => {
                // Only where there is a gallery (not the kiosk), from the design screen.
                if let Some(g) = gallery.as_mut()
                    && *screen.get() == Screen::Design
                {
                    g.entries = None;
                    next_screen.set(Screen::Gallery);
                }
            }
            _ => {}
        }
    }
}

/// Step the current tool with every input; apply its effects.
pub fn tool_system(
    mut inputs: MessageReader<ToolInput>,
    mut tool: ResMut<Tool>,
    mut edits: MessageWriter<Edit>,
    mut selection: ResMut<Selection>,
    mut grab: ResMut<DragGrab>,
    doc: Res<Doc>,
    mirror: Res<Mirror>,
) {
    for input in inputs.read() {
        let ctx = Ctx { tap: input.tap_mm };
        let (next, effect) = tool.clone().step(input.event, &ctx);
        if *tool != next {
            *tool = next;
        }
        match effect {
            Some(Effect::Commit(spec)) => {
                let at = spec_anchor(&spec);
                // With the mirror on, the core keeps a mirrored twin of the feature.
                edits.write(Edit::Add { specs: vec![spec], at, mirror: mirror.0 });
            }
            Some(Effect::SelectAt(p)) => match corner_tap(&doc, selection.0, p, input.tap_mm) {
                Some(e) => {
                    edits.write(Edit::Change(e));
                }
                None => selection.0 = feature_at(&doc, p, input.tap_mm),
            },
            Some(Effect::Drag { at, to }) => {
                if grab.0.is_none() {
                    // The first move: what the press holds, in the design before the drag.
                    grab.0 = grab_at(&doc, selection.0, at, input.tap_mm);
                    if let Some(g) = grab.0
                        && selection.0 != Some(g.index())
                    {
                        selection.0 = Some(g.index());
                    }
                }
                if let Some(g) = grab.0 {
                    edits.write(Edit::Live(g.edit(at, to)));
                }
            }
            Some(Effect::DragEnd { at, to }) => {
                if let Some(g) = grab.0.take() {
                    edits.write(Edit::Live(g.edit(at, to)));
                    edits.write(Edit::EndDrag);
                }
            }
            Some(Effect::DragCancel) if grab.0.take().is_some() => {
                edits.write(Edit::CancelDrag);
            }
            Some(Effect::DragCancel) | None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const CTX: Ctx = Ctx { tap: 4.0 };

    #[test]
    fn box_commits_normalised_diagonal_on_release() {
        let (s, e) = BoxTool::Idle.step(ToolEvent::Down([50., 120.]), &CTX);
        assert!(e.is_none());
        let (s, e) = s.step(ToolEvent::Move([30., 80.]), &CTX);
        assert_eq!(s, BoxTool::Dragging { from: [50., 120.], to: [30., 80.] });
        assert!(e.is_none(), "no commit while dragging");
        let (s, e) = s.step(ToolEvent::Up([30., 80.]), &CTX);
        assert_eq!(s, BoxTool::Idle);
        assert_eq!(e, Some(Effect::Commit(FeatureSpec::Box { from: [30., 80.], to: [50., 120.] })));
    }

    #[test]
    fn box_tap_or_cancel_commits_nothing() {
        let (s, _) = BoxTool::Idle.step(ToolEvent::Down([50., 120.]), &CTX);
        let (_, e) = s.clone().step(ToolEvent::Up([50.2, 120.]), &CTX);
        assert_eq!(e, None, "a tap is not a box");
        let (s, e) = s.step(ToolEvent::Cancel, &CTX);
        assert_eq!((s, e), (BoxTool::Idle, None));
    }

    #[test]
    fn polygon_closes_by_tapping_first_point_and_vertices_drag() {
        let mut t = PolygonTool::default();
        for p in [[10., 10.], [40., 10.], [40., 40.]] {
            t = t.step(ToolEvent::Down(p), &CTX).0;
            let (n, e) = t.step(ToolEvent::Up(p), &CTX);
            assert!(e.is_none());
            t = n;
        }
        assert_eq!(t.points.len(), 3);
        // Drag vertex 1 to a new place: no new vertex.
        t = t.step(ToolEvent::Down([41., 11.]), &CTX).0;
        t = t.step(ToolEvent::Move([60., 10.]), &CTX).0;
        t = t.step(ToolEvent::Up([60., 10.]), &CTX).0;
        assert_eq!(t.points, vec![[10., 10.], [60., 10.], [40., 40.]]);
        t = t.step(ToolEvent::Down([11., 9.]), &CTX).0;
        let (t, e) = t.step(ToolEvent::Up([11., 9.]), &CTX);
        assert_eq!(e, Some(Effect::Commit(FeatureSpec::Polygon { points: vec![[10., 10.], [60., 10.], [40., 40.]] })));
        assert_eq!(t, PolygonTool::default());
    }

    #[test]
    fn polygon_preview_runs_to_the_hovering_mouse() {
        let t = Tool::Polygon(PolygonTool::default());
        let (t, _) = t.step(ToolEvent::Hover([5., 5.]), &CTX);
        assert_eq!(t.preview().cuts, vec![Vec::<P>::new()], "no edge before the first vertex");
        let (t, _) = t.step(ToolEvent::Down([10., 10.]), &CTX);
        let (t, _) = t.step(ToolEvent::Up([10., 10.]), &CTX);
        let (t, _) = t.step(ToolEvent::Hover([30., 12.]), &CTX);
        assert_eq!(t.preview().cuts, vec![vec![[10., 10.], [30., 12.]]]);
        assert_eq!(t.preview().handles, vec![[10., 10.]], "a control circle at the vertex");
        let b = Tool::Box(BoxTool::Idle);
        assert_eq!(b.clone().step(ToolEvent::Hover([1., 1.]), &CTX), (b, None), "hover does not start a box");
    }

    #[test]
    fn freeform_is_one_drag_and_vfold_needs_the_tap() {
        let mut f = FreeformTool::Idle.step(ToolEvent::Down([0., 0.]), &CTX).0;
        for p in [[0.1, 0.], [5., 0.], [5., 5.]] {
            f = f.step(ToolEvent::Move(p), &CTX).0;
        }
        let (f, e) = f.step(ToolEvent::Up([0., 5.]), &CTX);
        assert_eq!(f, FreeformTool::Idle);
        assert_eq!(
            e,
            Some(Effect::Commit(FeatureSpec::Freeform { points: vec![[0., 0.], [5., 0.], [5., 5.], [0., 5.]] }))
        );

        let v = VfoldTool::Idle.step(ToolEvent::Down([50., 70.]), &CTX).0;
        let v = v.step(ToolEvent::Move([50., 140.]), &CTX).0;
        let (v, e) = v.step(ToolEvent::Up([50., 140.]), &CTX);
        assert!(e.is_none(), "cut alone does not commit");
        assert_eq!(v, VfoldTool::Point(vec![[50., 70.], [50., 140.]], None));
        let v = v.step(ToolEvent::Down([80., 105.]), &CTX).0;
        let (_, e) = v.step(ToolEvent::Up([80., 105.]), &CTX);
        assert_eq!(
            e,
            Some(Effect::Commit(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [80., 105.] }))
        );
    }

    #[test]
    fn vfold_point_is_previewed_on_the_fold_with_its_diagonals() {
        let doc = Doc::new(foldlings_core::design::Design::new(148.0, 210.0)).expect("a blank card solves");
        let cut = vec![[50., 70.], [50., 140.]];
        let t = Tool::Vfold(VfoldTool::Point(cut.clone(), None));
        assert_eq!(t.preview().apex, None, "no marker before the pointer is seen");
        let (t, e) = t.step(ToolEvent::Hover([80., 99.]), &CTX);
        assert!(e.is_none(), "hovering commits nothing");
        let (c, at) = t.preview().apex.expect("a marker follows the pointer");
        assert_eq!((c, at), (cut.clone(), [80., 99.]));
        let apex = vfold_apex(&doc, &cut, at).expect("the cut crosses the master fold");
        assert!(
            (apex[0] - 80.0).abs() < 1e-9 && (apex[1] - 105.0).abs() < 1e-9,
            "snapped onto the fold at y = 105: {apex:?}"
        );
        assert_eq!(vfold_apex(&doc, &[[50., 20.], [50., 60.]], at), None, "a cut that crosses no fold has no point");
        // A finger resting before lifting moves the marker too.
        let (t, _) = t.step(ToolEvent::Down([90., 110.]), &CTX);
        assert_eq!(t.preview().apex.map(|a| a.1), Some([90., 110.]));
    }

    #[test]
    fn presses_grab_the_polygons_folds_corners_or_the_whole_shape() {
        let mut d = foldlings_core::design::Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.], [30., 150.]] });
        let doc = Doc::new(d).expect("the trapezoid folds");
        let s = doc.solved_of(0)[0];
        let f = &doc.model.features()[s];
        let y = |role| {
            f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role).map(|fl| fl.line.p0.y)
        };
        let (top, bottom) = (y(FoldRole::Top).expect("top fold"), y(FoldRole::Bottom).expect("bottom fold"));
        assert!(top < 105.0 && bottom > 105.0, "folds either side of the card's fold: {top} {bottom}");
        let g = grab_at(&doc, Some(0), [70., top + 1.0], 4.0).expect("a grab");
        assert_eq!(g, Grab::Fold { index: 0, side: Side::Top, y: top }, "grabbed at the top fold");
        assert_eq!(
            g.edit([70., top + 1.0], [71., top + 9.0]),
            CoreEdit::MoveFold { index: 0, side: Side::Top, y: top + 8.0 },
            "follows the pointer's travel down"
        );
        let g = grab_at(&doc, Some(0), [70., bottom - 1.0], 4.0).expect("a grab");
        assert_eq!(g, Grab::Fold { index: 0, side: Side::Bottom, y: bottom }, "grabbed at the bottom fold");
        let g = grab_at(&doc, Some(0), [101., 61.], 4.0).expect("a grab");
        assert_eq!(
            g,
            Grab::Corner { index: 0, corner: 1, from: [100., 60.], twin: false },
            "a corner before the fold near it"
        );
        assert_eq!(g.edit([101., 61.], [104., 59.]), CoreEdit::MoveCorner { index: 0, corner: 1, to: [103., 58.] });
        let g = grab_at(&doc, Some(0), [70., 125.], 4.0).expect("a grab");
        assert_eq!(g, Grab::Body { index: 0, twin: false }, "inside: the whole shape");
        assert_eq!(g.edit([70., 125.], [75., 128.]), CoreEdit::Move { index: 0, by: [5., 3.] }, "in x and y");
        assert_eq!(
            grab_at(&doc, None, [70., top], 4.0),
            Some(Grab::Body { index: 0, twin: false }),
            "unselected: a press on it grabs it whole"
        );
        assert_eq!(grab_at(&doc, Some(0), [5., 5.], 4.0), None, "a drag that starts on bare paper grabs nothing");
        assert_eq!(handles(&doc, 0).len(), 6, "four corners and two folds");
        // Taps: on a corner, remove it; on an edge, add one there; elsewhere, nothing.
        assert_eq!(corner_tap(&doc, Some(0), [40.5, 60.5], 4.0), Some(CoreEdit::RemoveCorner { index: 0, corner: 0 }));
        assert_eq!(
            corner_tap(&doc, Some(0), [70., 61.], 4.0),
            Some(CoreEdit::AddCorner { index: 0, after: 0, at: [70., 60.] })
        );
        assert_eq!(corner_tap(&doc, Some(0), [70., 110.], 4.0), None, "inside is a selection tap");
        assert_eq!(corner_tap(&doc, None, [40., 60.], 4.0), None, "nothing selected");
    }

    #[test]
    fn a_grab_on_a_mirror_twin_mirrors_the_travel() {
        let mut d = foldlings_core::design::Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [30., 105.] });
        d.set_options(0, foldlings_core::design::FeatureOptions { mirror: true, ..Default::default() });
        let doc = Doc::new(d).expect("a mirrored V-fold folds");
        let g = grab_at(&doc, Some(0), [118.5, 105.], 4.0).expect("the twin's point");
        assert_eq!(g, Grab::Point { index: 0, from: [30., 105.], twin: true });
        assert_eq!(
            g.edit([118., 105.], [113., 105.]),
            CoreEdit::MovePoint { index: 0, to: [35., 105.] },
            "5 mm left on the twin is 5 mm right on the feature"
        );
        let g = grab_at(&doc, Some(0), [98., 141.], 4.0).expect("the twin's cut end");
        assert_eq!(g, Grab::CutEnd { index: 0, end: End::Last, from: [50., 140.], twin: true });
    }

    #[test]
    fn select_taps_and_drags() {
        let (s, _) = SelectTool::Idle.step(ToolEvent::Down([10., 10.]), &CTX);
        let (_, e) = s.clone().step(ToolEvent::Up([11., 10.]), &CTX);
        assert_eq!(e, Some(Effect::SelectAt([10., 10.])));
        let (s, e) = s.step(ToolEvent::Move([10., 20.]), &CTX);
        assert_eq!(e, Some(Effect::Drag { at: [10., 10.], to: [10., 20.] }), "every move of the drag is shown");
        let (s, e) = s.step(ToolEvent::Move([10., 22.]), &CTX);
        assert_eq!(e, Some(Effect::Drag { at: [10., 10.], to: [10., 22.] }));
        assert_eq!(
            s.clone().step(ToolEvent::Up([10., 22.]), &CTX),
            (SelectTool::Idle, Some(Effect::DragEnd { at: [10., 10.], to: [10., 22.] }))
        );
        assert_eq!(
            s.step(ToolEvent::Cancel, &CTX),
            (SelectTool::Idle, Some(Effect::DragCancel)),
            "a pinch abandons the drag"
        );
    }
}
