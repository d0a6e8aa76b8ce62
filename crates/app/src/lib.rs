//! The interactive app: one Bevy world holding the design, its solved model as entities, a 2D
//! sketch camera and a 3D fold-preview camera.
//!
//! # Frame order
//!
//! Every frame's `Update` runs these sets in this order ([`AppSet`]):
//!
//! 1. [`AppSet::Input`] — raw mouse, touch, wheel and keys become [`input::PointerMsg`],
//!    [`input::WheelMsg`] and [`doc::Action`] messages (window pixels, nothing interpreted).
//! 2. [`AppSet::Gestures`] — pointers are routed by where they went down: the sketch (tool
//!    input in sheet millimetres), the preview (orbit), two fingers anywhere (pinch: angle).
//! 3. [`AppSet::Tools`] — the current tool's state machine steps and may emit [`doc::Edit`]s.
//! 4. [`AppSet::Solve`] — edits are applied to the design and the core solves it; a refusal
//!    leaves the design alone and shows why. Only when the design changed are the feature,
//!    plane, joint and edge entities rebuilt, and the design autosaved.
//! 5. [`AppSet::Orientation`] — each plane's orientation is propagated down the plane tree.
//! 6. [`AppSet::Animation`] — the opening angle eases to its target and every joint entity is
//!    turned about its fold; Bevy's transform hierarchy then places the planes.
//! 7. [`AppSet::Visuals`] — sketch shapes, meshes, cameras (only with the render plugins).
//!
//! [`logic_plugin`] is everything except rendering and windows, so tests run it headless with
//! `MinimalPlugins`.
//!
//! # Redrawing
//!
//! The window app draws only when something changes ([`redraw_plugin`]): it sleeps until input
//! or a window event, and draws continuously while the card animates, while a button, finger or
//! key is held (dragging), while shaders compile, and on the kiosk's attract screen. Otherwise it
//! wakes once every [`IDLE_WAIT`] (clocks, idle timers) or when a notice is due to disappear.
//! `FOLDLINGS_REDRAW=continuous` draws every frame (frame-time measurements); `foldlings render`
//! always does. `FOLDLINGS_REDRAW_LOG=1` logs what asked for frames ([`redraw_log_plugin`]).
//! Egui asks for a frame after any input it gets, so the UI passes it only changes of the
//! modifier keys (`ui::quiet_modifiers`: bevy_egui sends them every frame).
//!
//! A frame in which only the 3D card moved draws only where the card is and was, and where egui's
//! shapes changed; the rest of the window's picture is kept from the frame before ([`partial`]).

pub mod card;
pub mod doc;
pub mod entities;
pub mod floor;
pub mod folder;
pub mod gallery;
#[cfg(not(target_arch = "wasm32"))]
pub mod gpu;
pub mod guide;
pub mod input;
pub mod keys;
pub mod kiosk;
#[cfg(test)]
mod layers;
pub mod mode;
pub mod opening;
pub mod partial;
#[cfg(target_os = "linux")]
pub mod plain_screen;
pub mod tools;
pub mod triangulate;

pub mod kiosk_ui;
pub mod preview;
pub mod render;
pub mod share;
pub mod sketch;
pub mod store;
pub mod ui;

use bevy::prelude::*;
use std::path::PathBuf;

/// The ordered stages of a frame; see the module documentation.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AppSet {
    Input,
    Gestures,
    Tools,
    Solve,
    Orientation,
    Animation,
    Visuals,
}

/// A 2D camera that draws flat colours as given (no tonemapping or dithering pass), in the
/// shared window's multisampling, at draw order `order`.
pub fn flat_camera(order: isize, clear_color: bevy::camera::ClearColorConfig) -> impl Bundle {
    (
        Camera2d,
        msaa(),
        bevy::core_pipeline::tonemapping::Tonemapping::None,
        bevy::core_pipeline::tonemapping::DebandDither::Disabled,
        Camera { order, clear_color, ..default() },
    )
}

/// Multisampling for every camera (they share the window's textures, so they must agree):
/// 4× by default, `FOLDLINGS_MSAA=1` turns it off (software renderers: much faster).
pub fn msaa() -> Msaa {
    match std::env::var("FOLDLINGS_MSAA").as_deref() {
        Ok("1") | Ok("off") => Msaa::Off,
        Ok("2") => Msaa::Sample2,
        _ => Msaa::Sample4,
    }
}

/// Whether Bevy renders on the CPU (Mesa's llvmpipe, SwiftShader).
pub fn software_renderer(info: Option<&bevy::render::renderer::RenderAdapterInfo>) -> bool {
    info.is_some_and(|i| format!("{:?}", i.0.device_type) == "Cpu")
}

/// On a software renderer (llvmpipe) multisampling costs about half the frame: turn it off
/// unless `FOLDLINGS_MSAA` asks for it.
pub(crate) fn software_msaa(
    info: Option<Res<bevy::render::renderer::RenderAdapterInfo>>,
    mut cams: Query<&mut Msaa, With<Camera>>,
    mut done: Local<bool>,
) {
    if *done {
        return;
    }
    *done = true;
    if software_renderer(info.as_deref()) && std::env::var_os("FOLDLINGS_MSAA").is_none() {
        info!("software renderer: multisampling off (FOLDLINGS_MSAA=4 turns it on)");
        for mut m in &mut cams {
            *m = Msaa::Off;
        }
    }
}

/// Longest sleep of the idle window app between two frames (see *Redrawing* above): the
/// kiosk's idle timer and clock move on this often without input.
pub const IDLE_WAIT: std::time::Duration = std::time::Duration::from_secs(1);

/// Whether the window app draws every frame (`FOLDLINGS_REDRAW=continuous`) or only on change
/// (the default; `reactive`).
pub fn continuous_from_env() -> Result<bool, String> {
    match std::env::var("FOLDLINGS_REDRAW").as_deref().map(str::trim) {
        Err(_) | Ok("") | Ok("reactive") => Ok(false),
        Ok("continuous") => Ok(true),
        Ok(other) => Err(format!("FOLDLINGS_REDRAW must be reactive or continuous, got {other:?}")),
    }
}

/// Why the app must draw the next frame now, if it must (see *Redrawing* above).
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

/// No graphics adapter: the paragraph for the terminal (gpu.rs). The kiosk also shows it on its
/// screen where it can (plain_screen.rs), until a key is pressed there; it prints the paragraph
/// first, and then the message returned is empty (said already).
#[cfg(not(target_arch = "wasm32"))]
fn no_adapter(mut none: gpu::NoGpu, kiosk: bool) -> String {
    if !kiosk {
        return none.to_string();
    }
    #[cfg(target_os = "linux")]
    match plain_screen::PlainScreen::open() {
        Ok(screen) => {
            none.kiosk = gpu::KioskScreen::Shown;
            eprintln!("{none}");
            return match screen.show(&none.to_string()) {
                Ok(()) => String::new(),
                Err(e) => format!("foldlings: the kiosk could not show it on its screen after all: {e}"),
            };
        }
        Err(why) => none.kiosk = gpu::KioskScreen::Dark(why),
    }
    #[cfg(not(target_os = "linux"))]
    {
        none.kiosk = gpu::KioskScreen::Dark("it can only on Linux's X11 display".into());
    }
    none.to_string()
}

/// How the app starts.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Open this design file instead of the autosaved one.
    pub design: Option<PathBuf>,
    /// A one-shot render (`foldlings render`): draw, save the PNG, exit.
    pub render: Option<render::RenderJob>,
    /// Exhibition kiosk mode (`--kiosk`): fullscreen, no way out without the operator's chord.
    pub kiosk: Option<kiosk::KioskOptions>,
    /// A design link to open as a new gallery entry (`foldlings 'https://…#d=…'`; in a browser
    /// the page's own `#d=` address).
    pub link: Option<String>,
}

/// The app's logic, without windows or rendering: messages, resources, and the systems of
/// every set up to [`AppSet::Animation`]. Needs `TransformPlugin`, `InputPlugin` and time
/// (`MinimalPlugins` gives time); [`doc::Doc`] must be inserted (see [`doc::Doc::new`]).
pub fn logic_plugin(app: &mut App) {
    app.configure_sets(
        Update,
        (
            AppSet::Input,
            AppSet::Gestures,
            AppSet::Tools,
            AppSet::Solve,
            AppSet::Orientation,
            AppSet::Animation,
            AppSet::Visuals,
        )
            .chain(),
    );
    app.add_plugins((
        mode::plugin,
        doc::plugin,
        input::plugin,
        tools::plugin,
        entities::plugin,
        opening::plugin,
        guide::plugin,
        share::plugin,
    ));
}

/// The log's filter: Bevy's own messages at `info`, the renderer's only when they matter.
pub const LOG_FILTER: &str = "wgpu=error,naga=warn,bevy_render=warn";

/// Start the window app (blocks until it exits). Errors are clear messages for the terminal (an
/// empty one was printed already: the kiosk without graphics, `no_adapter`).
pub fn run(options: Options) -> Result<(), String> {
    let kiosk = options.kiosk.clone();
    // The kiosk keeps its autosave apart from the user's and starts every visitor on a blank card.
    let data_dir = if kiosk.is_some() { doc::data_dir().join("kiosk") } else { doc::data_dir() };
    // First run (nothing autosaved, no file given): start on the gallery, over the example.
    let first_run = options.design.is_none() && !store::exists(&doc::autosave_path(&data_dir));
    let (doc, notice) = if kiosk.is_some() {
        (doc::Doc::new(kiosk::blank()).map_err(|r| r.to_string())?, None)
    } else {
        doc::Doc::open(options.design.as_deref(), &data_dir).map_err(|e| e.to_string())?
    };
    // A browser without usable storage: say so (the design still works, unsaved).
    let notice = notice.or_else(|| store::available().err());
    // FOLDLINGS_WINDOW_SIZE=WxH sets the window (tests of narrow, phone-like windows).
    let window = match std::env::var("FOLDLINGS_WINDOW_SIZE") {
        Ok(s) if !s.is_empty() => render::parse_size(&s).map_err(|e| format!("FOLDLINGS_WINDOW_SIZE: {e}"))?,
        _ => UVec2::new(1280, 800),
    };
    let size = options.render.as_ref().map_or(window, |r| r.size);
    // Pictures are exactly --size pixels; the interactive window follows the screen's scale.
    let resolution = bevy::window::WindowResolution::new(size.x, size.y);
    let resolution = if options.render.is_some() { resolution.with_scale_factor_override(1.0) } else { resolution };
    // In a browser: draw into index.html's canvas, sized to the page (no effect elsewhere).
    let mut window = Window {
        title: "Foldlings".into(),
        resolution,
        canvas: Some("#foldlings".into()),
        fit_canvas_to_parent: true,
        ..default()
    };
    let mut window_plugin = WindowPlugin::default();
    if kiosk.is_some() {
        // Fullscreen (kiosk_ui::fill_monitor, once the monitor is known), and closing the
        // window (Alt+F4, the close button) does nothing.
        window.decorations = false;
        window_plugin.close_when_requested = false;
        window_plugin.exit_condition = bevy::window::ExitCondition::DontExit;
    }
    let continuous = options.render.is_some() || continuous_from_env()?;
    let plugins = DefaultPlugins
        .set(WindowPlugin { primary_window: Some(window), ..window_plugin })
        .set(bevy::log::LogPlugin { filter: LOG_FILTER.into(), ..default() });
    // The backend and adapter are chosen before Bevy starts (gpu.rs): no adapter is a clear
    // paragraph and exit status 2, never Bevy's panic.
    #[cfg(not(target_arch = "wasm32"))]
    let (plugins, chosen) = match gpu::select() {
        Ok(chosen) => (gpu::with_renderer(plugins, &chosen, default()), chosen),
        Err(Err(bad_request)) => return Err(bad_request),
        Err(Ok(none)) => return Err(no_adapter(none, kiosk.is_some())),
    };
    let mut app = App::new();
    app.add_plugins(plugins);
    #[cfg(not(target_arch = "wasm32"))]
    app.add_systems(Startup, move |info: Option<Res<bevy::render::renderer::RenderAdapterInfo>>| match info {
        Some(i) => info!("graphics: {:?} on {} ({}), chosen from {chosen}", i.backend, i.name, i.driver),
        None => warn!("graphics: no renderer (chosen {chosen})"),
    });
    app.add_plugins(render::waiting_plugin);
    if !continuous {
        app.add_plugins(redraw_plugin);
    } else {
        app.insert_resource(bevy::winit::WinitSettings::continuous());
    }
    app.add_plugins(bevy::diagnostic::FrameTimeDiagnosticsPlugin::default());
    if std::env::var_os("FOLDLINGS_REDRAW_LOG").is_some() {
        app.add_plugins(redraw_log_plugin);
    }
    app.insert_resource(doc);
    app.insert_resource(doc::DataDir(data_dir.clone()));
    if let Some(n) = notice {
        app.insert_resource(doc::StartNotice(n));
    }
    app.add_plugins(logic_plugin);
    app.add_plugins((sketch::plugin, preview::plugin));
    app.add_systems(Update, software_msaa.run_if(not(resource_exists::<render::RenderJob>)).in_set(AppSet::Visuals));
    if let Some(job) = options.render {
        app.insert_resource(job);
        app.add_plugins(render::plugin);
    } else {
        app.add_plugins((ui::plugin, render::frame_time_plugin, guide::ui_plugin, share::ui_plugin, partial::plugin));
        app.insert_resource(guide::Guide::at_start(&data_dir, kiosk.is_some()));
        match kiosk {
            Some(k) => {
                app.add_plugins((kiosk::KioskPlugin(k), kiosk_ui::plugin));
            }
            None => {
                let link = options.link.clone().or_else(share::page_link);
                if let Some(l) = &link {
                    app.insert_resource(share::StartLink(l.clone()));
                }
                app.init_resource::<gallery::Gallery>();
                if first_run && link.is_none() {
                    app.world_mut().resource_mut::<NextState<mode::Screen>>().set(mode::Screen::Gallery);
                }
            }
        }
    }
    match app.run() {
        AppExit::Success => Ok(()),
        AppExit::Error(c) => Err(format!("foldlings stopped with an error (code {c})")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::window::RequestRedraw;
    use bevy::winit::{UpdateMode, WinitSettings};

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
