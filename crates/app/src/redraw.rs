//! Redrawing: the window app draws only when something changes ([`redraw_plugin`]). It sleeps
//! until input or a window event, and draws continuously while the card animates, while a
//! button, finger or key is held (dragging), while shaders compile, and on the kiosk's attract
//! screen. Otherwise it wakes once every [`IDLE_WAIT`] (clocks, idle timers) or when a notice is
//! due to disappear. `FOLDLINGS_REDRAW=continuous` draws every frame (frame-time measurements);
//! `foldlings render` always does. `FOLDLINGS_REDRAW_LOG=1` (in a browser `?redraw_log`) logs
//! what asked for frames ([`redraw_log_plugin`]). "Compiling" leaves out the pipelines that never
//! compile: compute pipelines where there are no compute shaders (WebGL2), and any pipeline
//! that has waited for its shader longer than `render::STUCK_AFTER` (`render::count_waiting`).
//! Egui asks for a frame after any input it gets, so the UI passes it only changes of the
//! modifier keys (`ui::quiet_modifiers`: bevy_egui sends them every frame).

use super::{doc, mode, opening, render};
use bevy::prelude::*;

/// Longest sleep of the idle window app between two frames (see the module's header): the
/// kiosk's idle timer and clock move on this often without input.
pub const IDLE_WAIT: std::time::Duration = std::time::Duration::from_secs(1);

/// Whether the window app draws every frame (`FOLDLINGS_REDRAW=continuous`) or only on change
/// (the default; `reactive`). In a browser, where there is no environment, the page's address
/// says it (`index.html?redraw=continuous`, for frame-time measurements as on the desktop); a
/// value it does not know there is a warning in the console and the default, not a page that
/// does not start.
pub fn continuous_from_env() -> Result<bool, String> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        redraw_setting("FOLDLINGS_REDRAW", std::env::var("FOLDLINGS_REDRAW").ok().as_deref())
    }
    #[cfg(target_arch = "wasm32")]
    {
        Ok(redraw_setting("the page's redraw parameter", super::store::page_param("redraw").as_deref()).unwrap_or_else(
            |e| {
                warn!("{e}; drawing on change");
                false
            },
        ))
    }
}

/// `reactive` (or nothing) and `continuous`, from `source` (named in the error).
fn redraw_setting(source: &str, value: Option<&str>) -> Result<bool, String> {
    match value.map(str::trim) {
        None | Some("") | Some("reactive") => Ok(false),
        Some("continuous") => Ok(true),
        Some(other) => Err(format!("{source} must be reactive or continuous, got {other:?}")),
    }
}

/// Why the app must draw the next frame now, if it must (see the module's header).
pub fn busy(world: &World) -> Option<&'static str> {
    if world.get_resource::<opening::Opening>().is_some_and(|o| o.angle != o.target) {
        return Some("animating");
    }
    if world.get_resource::<ButtonInput<MouseButton>>().is_some_and(|b| b.get_pressed().next().is_some())
        || world.get_resource::<Touches>().is_some_and(|t| t.iter().next().is_some())
    {
        return Some("dragging");
    }
    if world.get_resource::<ButtonInput<KeyCode>>().is_some_and(|k| k.get_pressed().next().is_some()) {
        return Some("key held");
    }
    if world.get_resource::<State<mode::Screen>>().is_some_and(|s| *s.get() == mode::Screen::Attract) {
        return Some("attract loop");
    }
    if world.get_resource::<render::Waiting>().is_some_and(|w| w.count() > 0) {
        return Some("shaders compiling");
    }
    None
}

/// Draw on change only: [`bevy::winit::WinitSettings`] sleeps up to [`IDLE_WAIT`] (less when a
/// notice is due to go) and [`busy`] asks for the next frame while anything moves.
pub fn redraw_plugin(app: &mut App) {
    let idle = bevy::winit::UpdateMode::reactive_low_power(IDLE_WAIT);
    app.insert_resource(bevy::winit::WinitSettings { focused_mode: idle, unfocused_mode: idle });
    // Timers (notices, the kiosk's idle minutes) keep real time across a sleep: Bevy's virtual
    // clock would otherwise count at most 0.25 s of each. Animations cap their own step
    // (opening::MAX_STEP).
    if let Some(mut virt) = app.world_mut().get_resource_mut::<Time<Virtual>>() {
        virt.set_max_delta(IDLE_WAIT + std::time::Duration::from_millis(250));
    }
    app.add_systems(Last, keep_drawing);
}

/// The notice deadline (in `Time` seconds) the idle wait was last shortened for, if any.
#[derive(Resource, Default)]
struct ShortWait(Option<f32>);

fn keep_drawing(world: &mut World) {
    use bevy::winit::{UpdateMode, WinitSettings};
    let current = world.get_resource::<WinitSettings>().map(|w| w.focused_mode);
    let mode = if busy(world).is_some() {
        // Frame after frame while something moves: continuous until it stops, and a redraw asked
        // for as well. A redraw request alone once stalled under load (two frames of an opening,
        // then none until the next input: tests/smoke.sh).
        world.write_message(bevy::window::RequestRedraw);
        UpdateMode::Continuous
    } else {
        // A notice disappears at its time: wake then, not up to IDLE_WAIT later. The wait is set
        // once for that moment: a wait changed every frame would itself make Bevy draw every
        // frame (it redraws at once when the update mode changes).
        let vnow = world.get_resource::<Time>().map_or(0.0, |t| t.elapsed_secs());
        let due = world
            .get_resource::<doc::Notice>()
            .filter(|n| n.visible(vnow) && n.until - vnow < IDLE_WAIT.as_secs_f32())
            .map(|n| n.until);
        let mut short = world.get_resource_or_init::<ShortWait>();
        if short.0 == due && current != Some(UpdateMode::Continuous) {
            return;
        }
        short.0 = due;
        let wait = due.map_or(IDLE_WAIT, |until| std::time::Duration::from_secs_f32((until - vnow).max(0.016)));
        UpdateMode::reactive_low_power(wait)
    };
    if let Some(mut w) = world.get_resource_mut::<WinitSettings>()
        && w.focused_mode != mode
    {
        w.focused_mode = mode;
        w.unfocused_mode = mode;
    }
}

/// `FOLDLINGS_REDRAW_LOG=1`: log once a second how many frames ran and what asked for them (the
/// frames that wrote a `RequestRedraw`, [`busy`]'s reasons, egui's repaint causes, changes of the
/// update mode). For finding what keeps an idle window drawing.
pub fn redraw_log_plugin(app: &mut App) {
    app.init_resource::<RedrawLog>();
    app.add_systems(Last, (redraw_log_busy, redraw_log).chain().after(keep_drawing));
}

#[derive(Default, Resource)]
struct RedrawLog {
    since: f64,
    frames: u32,
    requested: u32,
    egui: u32,
    reasons: std::collections::BTreeMap<String, u32>,
    mode: Option<bevy::winit::UpdateMode>,
    mode_changes: u32,
}

fn redraw_log(
    mut log: ResMut<RedrawLog>,
    time: Res<Time<Real>>,
    mut redraws: MessageReader<bevy::window::RequestRedraw>,
    mut contexts: Query<&mut bevy_egui::EguiContext>,
    settings: Option<Res<bevy::winit::WinitSettings>>,
) {
    log.frames += 1;
    if redraws.read().count() > 0 {
        log.requested += 1;
    }
    for mut c in &mut contexts {
        let ctx = c.get_mut();
        if ctx.has_requested_repaint() {
            log.egui += 1;
            let (events, delta) = ctx.input(|i| {
                (
                    i.raw
                        .events
                        .iter()
                        .map(|e| format!("{e:?}").chars().take(40).collect::<String>())
                        .collect::<Vec<_>>(),
                    i.pointer.delta(),
                )
            });
            for e in events {
                *log.reasons.entry(format!("egui event {e}")).or_default() += 1;
            }
            if delta != bevy_egui::egui::Vec2::ZERO {
                *log.reasons.entry("egui pointer moved".into()).or_default() += 1;
            }
            for cause in ctx.repaint_causes() {
                *log.reasons.entry(format!("egui {}:{} {}", cause.file, cause.line, cause.reason)).or_default() += 1;
            }
        }
    }
    let mode = settings.map(|s| s.focused_mode);
    if mode != log.mode {
        log.mode_changes += 1;
        log.mode = mode;
    }
    let now = time.elapsed_secs_f64();
    if now - log.since >= 1.0 {
        info!(
            "redraw log: {} frames in {:.2} s, {} wrote RequestRedraw, egui asked in {}, update mode changed {} times; {:?}",
            log.frames,
            now - log.since,
            log.requested,
            log.egui,
            log.mode_changes,
            log.reasons
        );
        *log = RedrawLog { since: now, mode: log.mode, ..default() };
    }
}

/// `busy`'s reason, counted for [`redraw_log`].
fn redraw_log_busy(world: &mut World) {
    if let Some(why) = busy(world) {
        *world.resource_mut::<RedrawLog>().reasons.entry(format!("busy: {why}")).or_default() += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::window::RequestRedraw;
    use bevy::winit::{UpdateMode, WinitSettings};

    #[test]
    fn the_redraw_setting_is_reactive_unless_it_says_continuous() {
        assert_eq!(redraw_setting("X", None), Ok(false), "nothing set: draw on change");
        assert_eq!(redraw_setting("X", Some(" reactive ")), Ok(false), "reactive, spaces around");
        assert_eq!(redraw_setting("X", Some("")), Ok(false), "empty (a bare ?redraw): the default");
        assert_eq!(redraw_setting("X", Some("continuous")), Ok(true), "continuous: every frame");
        let e = redraw_setting("the page's redraw parameter", Some("always")).expect_err("unknown value");
        assert!(e.contains("the page's redraw parameter") && e.contains("\"always\""), "names where and what: {e}");
    }

    /// A world as the window app's `Last` sees it, with nothing moving.
    fn still_world() -> World {
        let mut world = World::new();
        world.insert_resource(opening::Opening::default());
        world.insert_resource(ButtonInput::<MouseButton>::default());
        world.insert_resource(ButtonInput::<KeyCode>::default());
        world.insert_resource(Touches::default());
        world.insert_resource(render::Waiting::default());
        world.insert_resource(Time::<()>::default());
        world.insert_resource(doc::Notice::status(String::new(), 0.0));
        let idle = UpdateMode::reactive_low_power(IDLE_WAIT);
        world.insert_resource(WinitSettings { focused_mode: idle, unfocused_mode: idle });
        world.init_resource::<Messages<RequestRedraw>>();
        world
    }

    fn redraws(world: &mut World) -> usize {
        world.resource_mut::<Messages<RequestRedraw>>().update();
        keep_drawing(world);
        world.resource::<Messages<RequestRedraw>>().len()
    }

    #[test]
    fn nothing_moving_asks_for_no_frame_and_each_motion_does() {
        let mut world = still_world();
        assert_eq!(busy(&world), None, "a still card is not busy");
        assert_eq!(redraws(&mut world), 0, "no redraw requested when nothing moves");
        world.resource_mut::<opening::Opening>().set(0.0, false);
        assert_eq!(busy(&world), Some("animating"), "the card closing animates");
        assert_eq!(redraws(&mut world), 1, "one redraw requested while it animates");
        let mode = || world.resource::<WinitSettings>().focused_mode;
        assert_eq!(mode(), UpdateMode::Continuous, "drawn continuously while it animates");
        world.resource_mut::<opening::Opening>().set(0.0, true);
        assert_eq!(busy(&world), None, "arrived: still again");
        keep_drawing(&mut world);
        assert_eq!(
            world.resource::<WinitSettings>().focused_mode,
            UpdateMode::reactive_low_power(IDLE_WAIT),
            "back to drawing on change, waking every IDLE_WAIT"
        );
        world.resource_mut::<ButtonInput<MouseButton>>().press(MouseButton::Left);
        assert_eq!(busy(&world), Some("dragging"), "a held button is a drag");
        world.resource_mut::<ButtonInput<MouseButton>>().release(MouseButton::Left);
        world.resource_mut::<ButtonInput<KeyCode>>().press(KeyCode::ArrowUp);
        assert_eq!(busy(&world), Some("key held"), "a held arrow turns the card");
        world.resource_mut::<ButtonInput<KeyCode>>().release(KeyCode::ArrowUp);
        assert_eq!(busy(&world), None, "released: still");
        world.insert_resource(State::new(mode::Screen::Attract));
        assert_eq!(busy(&world), Some("attract loop"), "the kiosk's attract loop moves");
        for still in [mode::Screen::Design, mode::Screen::Gallery, mode::Screen::Ticket] {
            world.insert_resource(State::new(still));
            assert_eq!(busy(&world), None, "{still:?} with nothing moving is not busy");
        }
    }

    #[test]
    fn a_notice_wakes_the_app_when_it_is_due_to_go() {
        let mut world = still_world();
        *world.resource_mut::<doc::Notice>() = doc::Notice::status("saved".into(), 0.0);
        world.resource_mut::<Time>().advance_by(std::time::Duration::from_secs_f32(doc::NOTICE_SECS - 0.3));
        assert_eq!(redraws(&mut world), 0, "a notice alone asks for no frame now");
        let UpdateMode::Reactive { wait, .. } = world.resource::<WinitSettings>().focused_mode else {
            panic!("reactive")
        };
        assert!(
            (wait.as_secs_f32() - 0.3).abs() < 0.01,
            "the next frame comes when the notice goes (0.3 s), got {wait:?}"
        );
        world.resource_mut::<Time>().advance_by(std::time::Duration::from_secs(1));
        redraws(&mut world);
        let UpdateMode::Reactive { wait, .. } = world.resource::<WinitSettings>().focused_mode else {
            panic!("reactive")
        };
        assert_eq!(wait, IDLE_WAIT, "gone: back to the idle wait");
    }

    /// Bevy draws a frame at once whenever the update mode changes, so a wait recomputed every
    /// frame (the time left of a notice) drew every frame while a notice showed.
    #[test]
    fn the_wait_for_a_notice_is_set_once_not_every_frame() {
        let mut world = still_world();
        let mode = |w: &World| w.resource::<WinitSettings>().focused_mode;
        *world.resource_mut::<doc::Notice>() = doc::Notice::status("saved".into(), 0.0);
        world.resource_mut::<Time>().advance_by(std::time::Duration::from_secs_f32(0.5));
        redraws(&mut world);
        assert_eq!(mode(&world), UpdateMode::reactive_low_power(IDLE_WAIT), "the notice is far: the idle wait");
        world.resource_mut::<Time>().advance_by(std::time::Duration::from_secs_f32(doc::NOTICE_SECS - 1.3));
        redraws(&mut world);
        let first = mode(&world);
        assert_ne!(first, UpdateMode::reactive_low_power(IDLE_WAIT), "the notice goes in 0.8 s: a shorter wait");
        for _ in 0..5 {
            world.resource_mut::<Time>().advance_by(std::time::Duration::from_millis(30));
            assert_eq!(redraws(&mut world), 0, "no frame asked for");
            assert_eq!(mode(&world), first, "frames before the notice goes leave the update mode alone");
        }
    }
}
