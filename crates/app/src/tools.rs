//! Drawing tools. Each tool is a small state machine with one transition function,
//! `step(self, event, ctx) -> (Self, Option<Effect>)`, in plain Rust (sheet millimetres, no
//! ECS), so it is tested on its own. The [`tool_system`] feeds it [`ToolInput`]s from the
//! gesture layer and turns its effects into [`Edit`]s and selections.

use super::AppSet;
use super::doc::{Action, Doc, Edit, Mirror, Selection};
use super::mode::Screen;
use foldlings_core::design::FeatureSpec;
use foldlings_core::sketch::FoldRole;
use bevy::prelude::*;
use kurbo::Shape as _;

pub type P = [f64; 2];

/// A pointer event on the sketch, in sheet millimetres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToolEvent {
    Down(P),
    Move(P),
    Up(P),
    /// The mouse moved over the sketch with no button down.
    Hover(P),
    /// The gesture was taken over (a second finger: pinch) or Escape.
    Cancel,
}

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
    /// Move the selected feature's folds (leaf features) by this many mm down the sheet.
    DragFold { at: P, dy: f64 },
}

fn dist(a: P, b: P) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Box: drag one diagonal. Commits on release if both sides are at least `MIN_SIDE`.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum BoxTool {
    #[default]
    Idle,
    Dragging { from: P, to: P },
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
                let fx = (pts.len() >= 3).then(|| Effect::Commit(FeatureSpec::Freeform { points: pts }));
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
            (VfoldTool::Point(c, _), Up(p)) => (VfoldTool::Idle, Some(Effect::Commit(FeatureSpec::Vfold { cut: c, point: p }))),
            (_, Cancel) => (VfoldTool::Idle, None),
            (s, _) => (s, None),
        }
    }
}

/// Select: tap a feature to select it; drag vertically to move its fold (the app decides
/// whether the selected feature is a leaf).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum SelectTool {
    #[default]
    Idle,
    Pressed { at: P },
    Dragging { at: P, last: P },
}

impl SelectTool {
    pub fn step(self, ev: ToolEvent, ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (SelectTool::Idle, Down(p)) => (SelectTool::Pressed { at: p }, None),
            (SelectTool::Pressed { at }, Move(p)) if dist(at, p) > ctx.tap => (SelectTool::Dragging { at, last: p }, None),
            (SelectTool::Dragging { at, .. }, Move(p)) => (SelectTool::Dragging { at, last: p }, None),
            (SelectTool::Pressed { at }, Up(_)) => (SelectTool::Idle, Some(Effect::SelectAt(at))),
            // One edit (one undo step) per drag, on release.
            (SelectTool::Dragging { at, .. }, Up(p)) => (SelectTool::Idle, Some(Effect::DragFold { at, dy: p[1] - at[1] })),
            (_, Cancel) => (SelectTool::Idle, None),
            (s, _) => (s, None),
        }
    }
}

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
    pub const ALL: [ToolKind; 5] = [ToolKind::Select, ToolKind::Box, ToolKind::Freeform, ToolKind::Polygon, ToolKind::Vfold];
    pub fn label(self) -> &'static str {
        match self {
            ToolKind::Select => "Select (S)",
            ToolKind::Box => "Box (B)",
            ToolKind::Freeform => "Freeform (F)",
            ToolKind::Polygon => "Polygon (P)",
            ToolKind::Vfold => "V-fold (V)",
        }
    }
}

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


/// Tool input from the gesture layer.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ToolInput {
    pub event: ToolEvent,
    /// Finger tap radius in mm at the current zoom.
    pub tap_mm: f64,
}

pub fn plugin(app: &mut App) {
    app.add_message::<ToolInput>()
        .init_resource::<Tool>()
        .add_systems(Update, (actions, tool_system).chain().in_set(AppSet::Tools));
}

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
            .find(|f| f.bbox.inflate(tap, tap).contains(pt) && {
                let r = f.bbox;
                let dx = (pt.x - r.x0).abs().min((pt.x - r.x1).abs());
                let dy = (pt.y - r.y0).abs().min((pt.y - r.y1).abs());
                dx.min(dy) <= tap
            })
            .map(|f| f.index)
    })
}

fn spec_anchor(spec: &FeatureSpec) -> P {
    match spec {
        FeatureSpec::Box { from, .. } => *from,
        FeatureSpec::Polygon { points } | FeatureSpec::Freeform { points } => points.first().copied().unwrap_or_default(),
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
) {
    for a in actions.read() {
        match *a {
            Action::Tool(k) => {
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
            Some(Effect::SelectAt(p)) => selection.0 = feature_at(&doc, p, input.tap_mm),
            Some(Effect::DragFold { at, dy }) => {
                if let Some(e) = fold_drag(&doc, selection.0, at, dy, input.tap_mm) {
                    edits.write(e);
                }
            }
            None => {}
        }
    }
}

/// The edit a vertical drag by `dy` mm from `at` makes of the selected feature, if it is a
/// leaf (nothing drawn on it) without a mirror twin.
///
/// Grabbed within `tap` mm of its top or bottom fold, that fold moves and the middle fold
/// follows the parallelogram rule; grabbed elsewhere, the whole feature moves. Boxes change
/// their corners; polygons and freeform shapes keep their outline and store the dragged fold
/// heights (`top_fold`/`bottom_fold` in the design file). V-folds have no such folds.
pub fn fold_drag(doc: &Doc, selected: Option<usize>, at: P, dy: f64, tap: f64) -> Option<Edit> {
    let i = selected.filter(|&i| feature_at(doc, at, tap) == Some(i))?;
    if doc.with_descendants(i).len() != 1 || doc.design.options(i).mirror || dy == 0.0 || !dy.is_finite() {
        return None;
    }
    match doc.design.features.get(i)? {
        FeatureSpec::Box { from, to } => {
            let (mut from, mut to) = (*from, *to);
            if (at[1] - from[1]).abs() <= tap {
                from[1] += dy;
            } else if (at[1] - to[1]).abs() <= tap {
                to[1] += dy;
            } else {
                from[1] += dy;
                to[1] += dy;
            }
            let spec = FeatureSpec::Box { from: [from[0], from[1].min(to[1])], to: [to[0], from[1].max(to[1])] };
            Some(Edit::Replace { index: i, spec })
        }
        spec @ (FeatureSpec::Polygon { points } | FeatureSpec::Freeform { points }) => {
            let s = *doc.solved_of(i).first()?;
            let f = doc.model.features().get(s)?;
            let height = |role: FoldRole| {
                f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role).map(|fl| fl.line.p0.y)
            };
            let (top, bottom) = (height(FoldRole::Top), height(FoldRole::Bottom));
            if let Some(y) = top.filter(|y| (at[1] - y).abs() <= tap) {
                return Some(Edit::SetFolds { index: i, top: Some(y + dy), bottom: None });
            }
            if let Some(y) = bottom.filter(|y| (at[1] - y).abs() <= tap) {
                return Some(Edit::SetFolds { index: i, top: None, bottom: Some(y + dy) });
            }
            // The whole shape moves; its folds are chosen afresh.
            let moved: Vec<P> = points.iter().map(|p| [p[0], p[1] + dy]).collect();
            let spec = match spec {
                FeatureSpec::Polygon { .. } => FeatureSpec::Polygon { points: moved },
                _ => FeatureSpec::Freeform { points: moved },
            };
            Some(Edit::Replace { index: i, spec })
        }
        FeatureSpec::Vfold { .. } => None,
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
        assert_eq!(e, Some(Effect::Commit(FeatureSpec::Freeform { points: vec![[0., 0.], [5., 0.], [5., 5.], [0., 5.]] })));

        let v = VfoldTool::Idle.step(ToolEvent::Down([50., 70.]), &CTX).0;
        let v = v.step(ToolEvent::Move([50., 140.]), &CTX).0;
        let (v, e) = v.step(ToolEvent::Up([50., 140.]), &CTX);
        assert!(e.is_none(), "cut alone does not commit");
        assert_eq!(v, VfoldTool::Point(vec![[50., 70.], [50., 140.]], None));
        let v = v.step(ToolEvent::Down([80., 105.]), &CTX).0;
        let (_, e) = v.step(ToolEvent::Up([80., 105.]), &CTX);
        assert_eq!(e, Some(Effect::Commit(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [80., 105.] })));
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
        assert!((apex[0] - 80.0).abs() < 1e-9 && (apex[1] - 105.0).abs() < 1e-9, "snapped onto the fold at y = 105: {apex:?}");
        assert_eq!(vfold_apex(&doc, &[[50., 20.], [50., 60.]], at), None, "a cut that crosses no fold has no point");
        // A finger resting before lifting moves the marker too.
        let (t, _) = t.step(ToolEvent::Down([90., 110.]), &CTX);
        assert_eq!(t.preview().apex.map(|a| a.1), Some([90., 110.]));
    }

    #[test]
    fn dragging_a_polygon_fold_moves_that_fold_only() {
        let mut d = foldlings_core::design::Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.], [30., 150.]] });
        let doc = Doc::new(d).expect("the trapezoid folds");
        let s = doc.solved_of(0)[0];
        let f = &doc.model.features()[s];
        let y = |role| f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role).map(|fl| fl.line.p0.y);
        let (top, bottom) = (y(FoldRole::Top).expect("top fold"), y(FoldRole::Bottom).expect("bottom fold"));
        assert!(top < 105.0 && bottom > 105.0, "folds either side of the card's fold: {top} {bottom}");
        let e = fold_drag(&doc, Some(0), [70., top + 1.0], 8.0, 4.0);
        assert_eq!(e, Some(Edit::SetFolds { index: 0, top: Some(top + 8.0), bottom: None }), "grabbed at the top fold");
        let e = fold_drag(&doc, Some(0), [70., bottom - 1.0], -5.0, 4.0);
        assert_eq!(e, Some(Edit::SetFolds { index: 0, top: None, bottom: Some(bottom - 5.0) }), "grabbed at the bottom fold");
        let e = fold_drag(&doc, Some(0), [70., 125.0], 3.0, 4.0);
        let Some(Edit::Replace { index: 0, spec: FeatureSpec::Polygon { points } }) = e else { panic!("grabbed inside: the shape moves, got {e:?}") };
        assert!((points[0][1] - 63.0).abs() < 1e-9 && (points[2][1] - 153.0).abs() < 1e-9, "moved down by 3 mm: {points:?}");
        assert_eq!(fold_drag(&doc, None, [70., top], 8.0, 4.0), None, "nothing selected, nothing moves");
        assert_eq!(fold_drag(&doc, Some(0), [5., 5.], 8.0, 4.0), None, "a drag that starts off the selected feature");
    }

    #[test]
    fn select_taps_and_drags() {
        let (s, _) = SelectTool::Idle.step(ToolEvent::Down([10., 10.]), &CTX);
        let (_, e) = s.clone().step(ToolEvent::Up([11., 10.]), &CTX);
        assert_eq!(e, Some(Effect::SelectAt([10., 10.])));
        let (s, e) = s.step(ToolEvent::Move([10., 20.]), &CTX);
        assert_eq!(e, None, "the drag commits on release");
        let (s, _) = s.step(ToolEvent::Move([10., 22.]), &CTX);
        assert_eq!(s.step(ToolEvent::Up([10., 22.]), &CTX), (SelectTool::Idle, Some(Effect::DragFold { at: [10., 10.], dy: 12.0 })));
    }
}
