//! Drawing tools. Each tool is a small state machine in its own file, implementing
//! [`ToolMachine`]: one transition function, `step(self, event, ctx) -> (Self, Option<Effect>)`,
//! and what to draw while it works, in plain Rust (sheet millimetres, no ECS, no world), so it
//! is tested on its own. The [`Tool`] enum holds the current one and dispatches to it in one
//! place (the `tools!` list below). The [`tool_system`] feeds it [`ToolInput`]s from the gesture
//! layer and turns its effects into [`Edit`]s and selections.
//!
//! A new tool: its file here implementing [`ToolMachine`] (tests beside it), a [`ToolKind`]
//! variant (in `doc`, with its name and its place in `ToolKind::ALL`), its `mod` line and its
//! line in `tools!` here, and its key in the table of `keys.rs`; the toolbars' buttons follow
//! `ToolKind::ALL` and read their labels from the key table.
//!
//! The tools: [`select`] (taps select, drags edit in place, see there), [`boxes`], [`freeform`],
//! [`polygon`], [`vfold`].

use super::doc::{Action, Doc, Edit, Mirror, Selection};
pub use super::input::{NUDGE_MM, NUDGE_SHIFT_MM, ToolEvent, ToolInput};
use super::mode::Screen;
use super::schedule::AppSet;
use bevy::prelude::*;
use foldlings_core::design::FeatureSpec;
use foldlings_core::edit::Edit as CoreEdit;

pub mod boxes;
pub mod freeform;
pub mod polygon;
pub mod select;
pub mod vfold;

pub use super::doc::ToolKind;
pub use boxes::{BoxTool, MIN_SIDE};
pub use freeform::FreeformTool;
pub use polygon::PolygonTool;
pub use select::{DRAG_START, DragGrab, Grab, Handle, SelectTool, corner_tap, feature_at, grab_at, handles};
pub use vfold::{VfoldTool, vfold_apex};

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

fn dist(a: P, b: P) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Samples of a drawn stroke (a freeform outline, a V-fold's cut) closer than this to the last
/// one are dropped (mm).
pub const SAMPLE_MM: f64 = 0.5;

/// Add `p` to a drawn stroke unless it is closer than [`SAMPLE_MM`] to the last sample.
fn sample(stroke: &mut Vec<P>, p: P) {
    if stroke.last().is_none_or(|&l| dist(l, p) >= SAMPLE_MM) {
        stroke.push(p);
    }
}

/// A tool's pure state machine: pointer events in, [`Effect`]s out, nothing of the world.
pub trait ToolMachine: Clone + Default + PartialEq {
    /// One transition: the state after `ev`, and what it asks the app to do.
    fn step(self, ev: ToolEvent, ctx: &Ctx) -> (Self, Option<Effect>);

    /// What to draw while the tool works (nothing, unless the tool says).
    fn preview(&self) -> ToolPreview {
        ToolPreview::default()
    }
}

/// The [`Tool`] enum and its dispatch from one list: each line is a [`ToolKind`] variant and
/// the [`ToolMachine`] that works it (the enum's variant has the kind's name).
macro_rules! tools {
    ($($kind:ident($machine:ty)),+ $(,)?) => {
        /// The current tool and its state.
        #[derive(Resource, Clone, Debug, PartialEq)]
        pub enum Tool {
            $($kind($machine)),+
        }

        impl Tool {
            /// A tool of this kind, at rest.
            pub fn new(kind: ToolKind) -> Tool {
                match kind {
                    $(ToolKind::$kind => Tool::$kind(<$machine>::default())),+
                }
            }

            pub fn kind(&self) -> ToolKind {
                match self {
                    $(Tool::$kind(_) => ToolKind::$kind),+
                }
            }

            /// One transition of the current tool ([`ToolMachine::step`]).
            pub fn step(self, ev: ToolEvent, ctx: &Ctx) -> (Tool, Option<Effect>) {
                match self {
                    $(Tool::$kind(s) => {
                        let (s, effect) = s.step(ev, ctx);
                        (Tool::$kind(s), effect)
                    })+
                }
            }

            /// What to draw while the tool works: cut polylines, fold lines, vertex handles.
            pub fn preview(&self) -> ToolPreview {
                match self {
                    $(Tool::$kind(s) => s.preview()),+
                }
            }
        }
    };
}

tools! {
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

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ToolPreview {
    pub cuts: Vec<Vec<P>>,
    pub folds: Vec<(P, P)>,
    pub handles: Vec<P>,
    /// A V-fold waiting for its point: the cut and where the pointer is. The sketch snaps the
    /// point onto the fold the cut crosses ([`vfold_apex`]) and previews the two diagonals.
    pub apex: Option<(Vec<P>, P)>,
}

pub fn plugin(app: &mut App) {
    app.add_message::<ToolInput>()
        .init_resource::<Tool>()
        .init_resource::<DragGrab>()
        .add_systems(Update, (actions, tool_system).chain().in_set(AppSet::Tools));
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

    #[test]
    fn every_kind_makes_its_own_tool_at_rest_and_has_a_key() {
        for (i, k) in ToolKind::ALL.into_iter().enumerate() {
            let t = Tool::new(k);
            assert_eq!(t.kind(), k, "Tool::new({k:?}) is a {k:?}");
            let p = t.preview();
            assert!(
                p.cuts.iter().all(Vec::is_empty) && p.folds.is_empty() && p.handles.is_empty() && p.apex.is_none(),
                "{k:?} at rest draws nothing: {p:?}"
            );
            assert!(!ToolKind::ALL[..i].contains(&k), "{k:?} is listed once in ToolKind::ALL");
            assert!(
                crate::keys::shortcut(Action::Tool(k)).is_some(),
                "{k:?} has a key in keys::BINDINGS (its button's label shows it)"
            );
        }
        assert_eq!(Tool::default().kind(), ToolKind::Box, "the box tool is the default");
    }

    #[test]
    fn the_enum_steps_the_current_machine_and_keeps_its_kind() {
        let ctx = Ctx { tap: 4.0 };
        let (t, e) = Tool::new(ToolKind::Box).step(ToolEvent::Down([10., 10.]), &ctx);
        assert_eq!(t, Tool::Box(BoxTool::Dragging { from: [10., 10.], to: [10., 10.] }), "the box machine stepped");
        assert_eq!(e, None, "a press alone does nothing");
        let (t, e) = t.step(ToolEvent::Cancel, &ctx);
        assert_eq!((t.kind(), e), (ToolKind::Box, None), "cancelled, still the box tool");
    }
}
