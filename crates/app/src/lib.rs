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

pub mod card;
pub mod doc;
pub mod entities;
pub mod floor;
pub mod folder;
pub mod gallery;
pub mod guide;
pub mod input;
pub mod keys;
#[cfg(test)]
mod layers;
pub mod kiosk;
pub mod mode;
pub mod opening;
pub mod tools;
pub mod triangulate;

pub mod preview;
pub mod kiosk_ui;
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
pub(crate) fn software_msaa(info: Option<Res<bevy::render::renderer::RenderAdapterInfo>>, mut cams: Query<&mut Msaa, With<Camera>>, mut done: Local<bool>) {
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
    app.add_plugins((mode::plugin, doc::plugin, input::plugin, tools::plugin, entities::plugin, opening::plugin, guide::plugin, share::plugin));
}

/// The log's filter: Bevy's own messages at `info`, the renderer's only when they matter.
pub const LOG_FILTER: &str = "wgpu=error,naga=warn,bevy_render=warn";

/// Start the window app (blocks until it exits). Errors are clear messages for the terminal.
pub fn run(options: Options) -> Result<(), String> {
    let kiosk = options.kiosk.clone();
    // The kiosk keeps its autosave apart from the user's and starts every visitor on a blank card.
    let data_dir = if kiosk.is_some() { doc::data_dir().join("kiosk") } else { doc::data_dir() };
    // First run (nothing autosaved, no file given): start on the gallery, over the example.
    let first_run = options.design.is_none() && !store::exists(&doc::autosave_path(&data_dir));
    let (doc, notice) = if kiosk.is_some() { (doc::Doc::new(kiosk::blank())?, None) } else { doc::Doc::open(options.design.as_deref(), &data_dir)? };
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
    let mut window = Window { title: "Foldlings".into(), resolution, canvas: Some("#foldlings".into()), fit_canvas_to_parent: true, ..default() };
    let mut window_plugin = WindowPlugin::default();
    if kiosk.is_some() {
        // Fullscreen (kiosk_ui::fill_monitor, once the monitor is known), and closing the
        // window (Alt+F4, the close button) does nothing.
        window.decorations = false;
        window_plugin.close_when_requested = false;
        window_plugin.exit_condition = bevy::window::ExitCondition::DontExit;
    }
    let mut app = App::new();
    app.add_plugins(
        DefaultPlugins
            .set(WindowPlugin { primary_window: Some(window), ..window_plugin })
            .set(bevy::log::LogPlugin { filter: LOG_FILTER.into(), ..default() }),
    );
    app.add_plugins(bevy::diagnostic::FrameTimeDiagnosticsPlugin::default());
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
        app.add_plugins((ui::plugin, render::frame_time_plugin, guide::ui_plugin, share::ui_plugin));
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
