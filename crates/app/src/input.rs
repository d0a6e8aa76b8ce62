//! Input and gestures.
//!
//! [`AppSet::Input`]: mouse buttons, cursor moves, touches, wheel and keys become
//! [`PointerMsg`], [`WheelMsg`] and [`Action`] messages in logical window pixels (y down).
//! [`AppSet::Gestures`]: a pointer belongs to the view it went down in — the sketch (tool input
//! in sheet mm) or the preview (orbit). Two fingers down anywhere are a pinch: the distance
//! between the fingertips sets the opening angle ([`pinch_angle`]), and the tool's gesture is
//! cancelled. The wheel over the preview turns the opening angle; with Ctrl it zooms, as do a trackpad pinch
//! (macOS/iOS) and the preview's +/− buttons.

use super::doc::{Action, Doc};
use super::opening::Opening;
use super::schedule::AppSet;
use bevy::input::ButtonState;
use bevy::input::mouse::MouseScrollUnit;
use bevy::input::touch::TouchPhase;
use bevy::prelude::*;
use bevy::window::WindowEvent;
use std::collections::HashMap;

/// Height of the egui toolbar at the top of the window (logical px).
pub const TOOLBAR_PX: f32 = 48.0;
/// Height of the status bar at the bottom.
pub const STATUS_PX: f32 = 28.0;
/// Radius of a finger-sized tap target (logical px; about 6 mm on a phone).
pub const TAP_PX: f32 = 22.0;
/// Fingertip distances (px) that map to a closed (0°) and a flat (180°) card.
pub const PINCH_CLOSED_PX: f32 = 40.0;
pub const PINCH_FLAT_PX: f32 = 400.0;
/// Degrees per wheel line over the preview.
pub const WHEEL_DEG: f32 = 5.0;
/// Orbit: radians per pixel dragged.
pub const ORBIT_RAD_PER_PX: f32 = 0.008;

/// The opening angle for a fingertip distance: linear from closed to flat.
pub fn pinch_angle(distance_px: f32) -> f32 {
    ((distance_px - PINCH_CLOSED_PX) / (PINCH_FLAT_PX - PINCH_CLOSED_PX)).clamp(0.0, 1.0) * 180.0
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Down,
    Move,
    /// The mouse moved with no button down.
    Hover,
    Up,
    Cancel,
}

/// A pointer (0: the mouse, n + 1: touch n) in logical window pixels.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct PointerMsg {
    pub id: u64,
    pub phase: Phase,
    pub pos: Vec2,
}

/// Wheel lines (positive: away from the user) at the cursor.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct WheelMsg {
    pub pos: Vec2,
    pub lines: f32,
    pub ctrl: bool,
}

/// Which views are on screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Views {
    Sketch,
    Preview,
    #[default]
    Both,
}

/// Where the views are in the window (logical px, origin top-left).
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    pub window: Vec2,
    pub top: f32,
    pub bottom: f32,
    pub views: Views,
    /// Sketch zoom (1: the card fits the view) and pan (sheet mm of the view centre from the
    /// card centre).
    pub zoom: f32,
    pub pan: Vec2,
}

impl Default for Layout {
    fn default() -> Self {
        Layout {
            window: Vec2::new(1280.0, 800.0),
            top: TOOLBAR_PX,
            bottom: STATUS_PX,
            views: Views::Both,
            zoom: 1.0,
            pan: Vec2::ZERO,
        }
    }
}

/// Sketch zoom limits.
pub const MIN_ZOOM: f32 = 0.5;
pub const MAX_ZOOM: f32 = 20.0;

impl Layout {
    pub fn canvas(&self) -> Rect {
        Rect::new(0.0, self.top, self.window.x, (self.window.y - self.bottom).max(self.top + 1.0))
    }
    fn split(&self) -> (Rect, Rect) {
        let c = self.canvas();
        if c.width() >= c.height() {
            let mid = c.min.x + c.width() / 2.0;
            (Rect::new(c.min.x, c.min.y, mid, c.max.y), Rect::new(mid, c.min.y, c.max.x, c.max.y))
        } else {
            let mid = c.min.y + c.height() / 2.0;
            (Rect::new(c.min.x, c.min.y, c.max.x, mid), Rect::new(c.min.x, mid, c.max.x, c.max.y))
        }
    }
    pub fn sketch(&self) -> Option<Rect> {
        match self.views {
            Views::Sketch => Some(self.canvas()),
            Views::Preview => None,
            Views::Both => Some(self.split().0),
        }
    }
    pub fn preview(&self) -> Option<Rect> {
        match self.views {
            Views::Sketch => None,
            Views::Preview => Some(self.canvas()),
            Views::Both => Some(self.split().1),
        }
    }
}

/// The sketch view's mapping between sheet mm (y down) and window px: the card fits the view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SketchView {
    pub rect: Rect,
    pub mm_per_px: f32,
    pub card: Vec2,
    /// Sheet mm of the view centre, from the card centre.
    pub pan: Vec2,
}

/// Empty space around the card in the sketch (px).
pub const SKETCH_MARGIN_PX: f32 = 24.0;

impl SketchView {
    pub fn new(rect: Rect, card: Vec2) -> SketchView {
        let w = (rect.width() - 2.0 * SKETCH_MARGIN_PX).max(10.0);
        let h = (rect.height() - 2.0 * SKETCH_MARGIN_PX).max(10.0);
        SketchView { rect, mm_per_px: (card.x / w).max(card.y / h), card, pan: Vec2::ZERO }
    }
    pub fn of(layout: &Layout, doc: &Doc) -> Option<SketchView> {
        let c = doc.design.card;
        layout.sketch().map(|r| {
            let mut v = SketchView::new(r, Vec2::new(c.width as f32, c.height as f32));
            v.mm_per_px /= layout.zoom.clamp(MIN_ZOOM, MAX_ZOOM);
            v.pan = layout.pan;
            v
        })
    }
    /// Sheet point under a window point, rounded to 0.01 mm (clean numbers in design files).
    pub fn to_sheet(&self, px: Vec2) -> [f64; 2] {
        let p = (px - self.rect.center()) * self.mm_per_px + self.card / 2.0 + self.pan;
        let r = |v: f32| (f64::from(v) * 100.0).round() / 100.0;
        [r(p.x), r(p.y)]
    }
    pub fn to_screen(&self, mm: [f64; 2]) -> Vec2 {
        (Vec2::new(mm[0] as f32, mm[1] as f32) - self.card / 2.0 - self.pan) / self.mm_per_px + self.rect.center()
    }
}

/// Sheet mm (y down) to 2D world units (mm, y up, card centred on the origin).
pub fn sheet_to_world2d(card: Vec2, p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0] as f32 - card.x / 2.0, card.y / 2.0 - p[1] as f32)
}

/// The preview camera's orbit (radians, mm).
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
}

impl Default for Orbit {
    fn default() -> Self {
        Orbit { yaw: -0.55, pitch: 0.5, distance: 420.0 }
    }
}

/// Set by the UI when egui is using the pointer (so the canvas ignores it).
#[derive(Resource, Default, Clone, Copy, Debug)]
pub struct UiCapture {
    pub pointer: bool,
    pub keyboard: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Target {
    Sketch,
    Preview,
    /// Part of a pinch, or went down outside both views: ignored until lifted.
    Ignored,
}

#[derive(Resource, Default, Debug)]
pub struct Gestures {
    targets: HashMap<u64, (Target, Vec2)>,
    pub pinching: bool,
}

#[derive(Resource, Default, Debug)]
struct MouseState {
    pos: Option<Vec2>,
    down: bool,
}

pub fn plugin(app: &mut App) {
    // Window events come from the window plugin; register them for headless apps too.
    app.add_message::<WindowEvent>()
        .add_message::<PointerMsg>()
        .add_message::<WheelMsg>()
        .init_resource::<Layout>()
        .init_resource::<Orbit>()
        .init_resource::<UiCapture>()
        .init_resource::<Gestures>()
        .init_resource::<MouseState>()
        .add_systems(Update, (window_input, key_input).in_set(AppSet::Input))
        .add_systems(
            Update,
            (pinch, route_pointers, wheel, trackpad_pinch, zoom_actions).chain().in_set(AppSet::Gestures),
        );
}

/// Zoom the preview by `factor` (> 1: closer), within sensible distances.
pub fn zoom_preview(orbit: &mut Orbit, factor: f32) {
    if factor.is_finite() && factor > 0.0 {
        orbit.distance = (orbit.distance / factor).clamp(50.0, 5000.0);
    }
}

/// A trackpad pinch (Bevy reports it on macOS and iOS): over the preview it zooms the 3D view,
/// over the sketch it zooms the sketch about the cursor. (A two-finger pinch on a touch screen
/// opens the card instead; see [`pinch`].)
fn trackpad_pinch(
    mut pinches: MessageReader<bevy::input::gestures::PinchGesture>,
    state: Res<MouseState>,
    mut layout: ResMut<Layout>,
    doc: Res<Doc>,
    mut orbit: ResMut<Orbit>,
) {
    for p in pinches.read() {
        let Some(pos) = state.pos else { continue };
        let factor = (1.0 + p.0).clamp(0.5, 2.0);
        if layout.sketch().is_some_and(|r| r.contains(pos)) {
            zoom_sketch(&mut layout, &doc, pos, factor);
        } else if layout.preview().is_some_and(|r| r.contains(pos)) {
            zoom_preview(&mut orbit, factor);
        }
    }
}

/// The preview's zoom buttons.
fn zoom_actions(mut actions: MessageReader<Action>, mut orbit: ResMut<Orbit>) {
    for a in actions.read() {
        if let Action::ZoomPreview(f) = *a {
            zoom_preview(&mut orbit, f);
        }
    }
}

/// Mouse, wheel and touch in the order they happened (a slow frame can hold a move, a press
/// and more moves; reading each kind separately would lose that order).
fn window_input(
    mut events: MessageReader<WindowEvent>,
    mut state: ResMut<MouseState>,
    ui: Res<UiCapture>,
    keys: Res<ButtonInput<KeyCode>>,
    mut out: MessageWriter<PointerMsg>,
    mut wheel_out: MessageWriter<WheelMsg>,
) {
    let ctrl = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight]);
    for ev in events.read() {
        match ev {
            WindowEvent::CursorMoved(m) => {
                state.pos = Some(m.position);
                let phase = if state.down { Phase::Move } else { Phase::Hover };
                out.write(PointerMsg { id: 0, phase, pos: m.position });
            }
            WindowEvent::MouseButtonInput(b) if b.button == MouseButton::Left => {
                let Some(pos) = state.pos else { continue };
                match b.state {
                    ButtonState::Pressed if !ui.pointer && !state.down => {
                        state.down = true;
                        out.write(PointerMsg { id: 0, phase: Phase::Down, pos });
                    }
                    ButtonState::Released if state.down => {
                        state.down = false;
                        out.write(PointerMsg { id: 0, phase: Phase::Up, pos });
                    }
                    _ => {}
                }
            }
            WindowEvent::MouseWheel(w) => {
                let Some(pos) = state.pos else { continue };
                if ui.pointer {
                    continue;
                }
                let lines = match w.unit {
                    MouseScrollUnit::Line => w.y,
                    MouseScrollUnit::Pixel => w.y / 20.0,
                };
                wheel_out.write(WheelMsg { pos, lines, ctrl });
            }
            WindowEvent::TouchInput(t) => {
                let phase = match t.phase {
                    TouchPhase::Started if ui.pointer => continue,
                    TouchPhase::Started => Phase::Down,
                    TouchPhase::Moved => Phase::Move,
                    TouchPhase::Ended => Phase::Up,
                    TouchPhase::Canceled => Phase::Cancel,
                };
                out.write(PointerMsg { id: t.id + 1, phase, pos: t.position });
            }
            _ => {}
        }
    }
}

/// A pointer event on the sketch, in sheet millimetres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToolEvent {
    Down([f64; 2]),
    Move([f64; 2]),
    Up([f64; 2]),
    /// The mouse moved over the sketch with no button down.
    Hover([f64; 2]),
    /// The gesture was taken over (a second finger: pinch) or Escape.
    Cancel,
}

/// An arrow key's nudge of the selected feature (mm), and with Shift.
pub const NUDGE_MM: f64 = 0.5;
pub const NUDGE_SHIFT_MM: f64 = 5.0;

/// Tool input from the gesture layer.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ToolInput {
    pub event: ToolEvent,
    /// Finger tap radius in mm at the current zoom.
    pub tap_mm: f64,
}

fn key_input(
    keys: Res<ButtonInput<KeyCode>>,
    ui: Res<UiCapture>,
    mut out: MessageWriter<Action>,
    time: Res<Time>,
    kiosk: Option<Res<super::mode::Exhibition>>,
    selection: Option<Res<super::doc::Selection>>,
) {
    if ui.keyboard {
        return;
    }
    let ctrl = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight, KeyCode::SuperLeft, KeyCode::SuperRight]);
    let shift = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    for a in super::keys::pressed(|k| keys.just_pressed(k), ctrl, shift, kiosk.is_some()) {
        out.write(a);
    }
    // With a feature selected the arrows nudge it (Shift: further), one edit per press.
    if selection.is_some_and(|s| s.0.is_some()) {
        let step = if shift { NUDGE_SHIFT_MM } else { NUDGE_MM };
        for (k, by) in [
            (KeyCode::ArrowLeft, [-step, 0.0]),
            (KeyCode::ArrowRight, [step, 0.0]),
            (KeyCode::ArrowUp, [0.0, -step]),
            (KeyCode::ArrowDown, [0.0, step]),
        ] {
            if keys.just_pressed(k) {
                out.write(Action::Nudge(by));
            }
        }
        return;
    }
    // Otherwise held arrows turn the card at 90°/s.
    let rate = 90.0 * time.delta_secs().min(super::opening::MAX_STEP);
    if keys.pressed(KeyCode::ArrowUp) {
        out.write(Action::Angle(rate.max(0.5)));
    }
    if keys.pressed(KeyCode::ArrowDown) {
        out.write(Action::Angle(-rate.max(0.5)));
    }
}

/// Two fingers down: the distance between them sets the opening angle.
fn pinch(
    touches: Res<Touches>,
    mut gestures: ResMut<Gestures>,
    mut opening: ResMut<Opening>,
    mut tools: MessageWriter<ToolInput>,
) {
    let down: Vec<Vec2> = touches.iter().map(|t| t.position()).collect();
    if down.len() >= 2 {
        if !gestures.pinching {
            gestures.pinching = true;
            // A tool gesture begun by the first finger is abandoned.
            if gestures.targets.values().any(|t| t.0 == Target::Sketch) {
                tools.write(ToolInput { event: ToolEvent::Cancel, tap_mm: 1.0 });
            }
            for t in gestures.targets.values_mut() {
                t.0 = Target::Ignored;
            }
        }
        let d = down[0].distance(down[1]);
        let a = pinch_angle(d);
        if opening.target != a || opening.angle != a {
            opening.set(a, true);
        }
    } else if down.is_empty() {
        gestures.pinching = false;
    }
}

fn route_pointers(
    mut msgs: MessageReader<PointerMsg>,
    mut gestures: ResMut<Gestures>,
    layout: Res<Layout>,
    doc: Res<Doc>,
    mut orbit: ResMut<Orbit>,
    mut tools: MessageWriter<ToolInput>,
) {
    let view = SketchView::of(&layout, &doc);
    let tap_mm = f64::from(TAP_PX * view.map_or(1.0, |v| v.mm_per_px));
    for m in msgs.read() {
        match m.phase {
            Phase::Down => {
                let target = if gestures.pinching || gestures.targets.values().any(|t| t.0 != Target::Ignored) {
                    // A second pointer while one is active: the pinch system takes over.
                    Target::Ignored
                } else if view.is_some_and(|v| v.rect.contains(m.pos)) {
                    Target::Sketch
                } else if layout.preview().is_some_and(|r| r.contains(m.pos)) {
                    Target::Preview
                } else {
                    Target::Ignored
                };
                gestures.targets.insert(m.id, (target, m.pos));
                if let (Target::Sketch, Some(v)) = (target, view) {
                    tools.write(ToolInput { event: ToolEvent::Down(v.to_sheet(m.pos)), tap_mm });
                }
            }
            Phase::Hover => {
                if let Some(v) = view.filter(|v| v.rect.contains(m.pos))
                    && gestures.targets.is_empty()
                {
                    tools.write(ToolInput { event: ToolEvent::Hover(v.to_sheet(m.pos)), tap_mm });
                }
            }
            Phase::Move => {
                let Some(&(target, last)) = gestures.targets.get(&m.id) else { continue };
                gestures.targets.insert(m.id, (target, m.pos));
                match (target, view) {
                    (Target::Sketch, Some(v)) => {
                        tools.write(ToolInput { event: ToolEvent::Move(v.to_sheet(m.pos)), tap_mm });
                    }
                    (Target::Preview, _) => {
                        let d = m.pos - last;
                        orbit.yaw -= d.x * ORBIT_RAD_PER_PX;
                        orbit.pitch = (orbit.pitch + d.y * ORBIT_RAD_PER_PX).clamp(-1.4, 1.4);
                    }
                    _ => {}
                }
            }
            Phase::Up | Phase::Cancel => {
                let Some((target, _)) = gestures.targets.remove(&m.id) else { continue };
                if let (Target::Sketch, Some(v)) = (target, view) {
                    let event = if m.phase == Phase::Up { ToolEvent::Up(v.to_sheet(m.pos)) } else { ToolEvent::Cancel };
                    tools.write(ToolInput { event, tap_mm });
                }
            }
        }
    }
}

/// Zoom the sketch by `factor` keeping the sheet point under `px` where it is.
pub fn zoom_sketch(layout: &mut Layout, doc: &Doc, px: Vec2, factor: f32) {
    let Some(before) = SketchView::of(layout, doc) else { return };
    let keep = before.to_sheet(px);
    layout.zoom = (layout.zoom * factor).clamp(MIN_ZOOM, MAX_ZOOM);
    if (layout.zoom - 1.0).abs() < 0.02 {
        // Back at the fit: centre the card again.
        layout.zoom = 1.0;
        layout.pan = Vec2::ZERO;
        return;
    }
    let Some(after) = SketchView::of(layout, doc) else { return };
    let k = Vec2::new(keep[0] as f32, keep[1] as f32);
    layout.pan = k - (px - after.rect.center()) * after.mm_per_px - after.card / 2.0;
}

fn wheel(
    mut wheel: MessageReader<WheelMsg>,
    mut layout: ResMut<Layout>,
    doc: Res<Doc>,
    mut opening: ResMut<Opening>,
    mut orbit: ResMut<Orbit>,
) {
    for w in wheel.read() {
        if layout.sketch().is_some_and(|r| r.contains(w.pos)) {
            // The wheel over the sketch zooms it about the cursor.
            zoom_sketch(&mut layout, &doc, w.pos, 1.15f32.powf(w.lines));
            continue;
        }
        if !layout.preview().is_some_and(|r| r.contains(w.pos)) {
            continue;
        }
        if w.ctrl {
            zoom_preview(&mut orbit, 1.1f32.powf(w.lines));
        } else {
            let t = opening.target + w.lines * WHEEL_DEG;
            opening.set(t, false);
        }
    }
}
