//! The interactive app: one Bevy world holding the design, its solved model as entities, a 2D
//! sketch camera and a 3D fold-preview camera.
//!
//! # Frame order
//!
//! Every frame's `Update` runs the sets of [`schedule::AppSet`] in their order (Input, Gestures,
//! Tools, Solve, Orientation, Animation, Visuals; each documented there, with what it may
//! assume).
//!
//! [`logic_plugin`] is everything except rendering and windows, so tests run it headless with
//! `MinimalPlugins`.
//!
//! # Redrawing
//!
//! The window app draws only when something changes; see [`redraw`]. A frame in which only the
//! 3D card moved draws only where the card is and was, and where egui's shapes changed; the rest
//! of the window's picture is kept from the frame before ([`partial`]).

pub mod backdrop;
pub mod camera;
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
pub mod redraw;
pub mod render;
pub mod schedule;
pub mod share;
pub mod sketch;
pub mod skin;
pub mod store;
pub mod tiles;
pub mod ui;

use bevy::prelude::*;
use std::path::PathBuf;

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
/// every set up to [`schedule::AppSet::Animation`]. Needs `TransformPlugin`, `InputPlugin` and time
/// (`MinimalPlugins` gives time); [`doc::Doc`] must be inserted (see [`doc::Doc::new`]).
pub fn logic_plugin(app: &mut App) {
    app.add_plugins((
        schedule::plugin,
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
    let continuous = options.render.is_some() || redraw::continuous_from_env()?;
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
        app.add_plugins(redraw::redraw_plugin);
    } else {
        app.insert_resource(bevy::winit::WinitSettings::continuous());
    }
    app.add_plugins(bevy::diagnostic::FrameTimeDiagnosticsPlugin::default());
    // (In a browser: `index.html?redraw_log`.)
    if std::env::var_os("FOLDLINGS_REDRAW_LOG").is_some() || store::page_param("redraw_log").is_some() {
        app.add_plugins(redraw::redraw_log_plugin);
    }
    app.insert_resource(doc);
    app.insert_resource(doc::DataDir(data_dir.clone()));
    if let Some(n) = notice {
        app.insert_resource(doc::StartNotice(n));
    }
    app.add_plugins(logic_plugin);
    app.add_plugins((sketch::plugin, preview::plugin));
    app.add_systems(
        Update,
        camera::software_msaa.run_if(not(resource_exists::<render::RenderJob>)).in_set(schedule::AppSet::Visuals),
    );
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
