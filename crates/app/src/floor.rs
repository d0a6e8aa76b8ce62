//! The floor of a frame (issue 17): an empty Bevy window with the app's own plugins, window and
//! camera settings and nothing to draw. Its frame time is the least a frame of this build costs
//! on a machine and renderer; BENCHMARKS.md compares the app's frame time with it, measured in
//! the same run (in a browser: `index.html?floor`, tests/web.mjs). It is the browser's
//! counterpart of `examples/frame_floor bare` (one 2D camera, plain Bevy) on the desktop.
//!
//! Policy: the same `DefaultPlugins`, log filter, canvas and multisampling rule as [`crate::run`],
//! one flat 2D camera clearing the window, and the app's frame-time log (milliseconds, smoothed,
//! every 5 s); no egui, no design, no gallery.

use bevy::prelude::*;

/// Whether the page asked for the empty window: `floor` among the parameters of its address
/// (`index.html?floor`).
#[cfg(target_arch = "wasm32")]
pub fn requested() -> bool {
    let search = web_sys::window().and_then(|w| w.location().search().ok()).unwrap_or_default();
    search.trim_start_matches('?').split('&').any(|p| p == "floor")
}

/// Outside a browser the empty window is only asked for by name (no address to read).
#[cfg(not(target_arch = "wasm32"))]
pub fn requested() -> bool {
    false
}

/// Open the empty window (blocks until it closes, natively).
pub fn run() -> Result<(), String> {
    let window = Window {
        title: "Foldlings: an empty window".into(),
        resolution: bevy::window::WindowResolution::new(1280, 800),
        canvas: Some("#foldlings".into()),
        fit_canvas_to_parent: true,
        ..default()
    };
    let mut app = App::new();
    app.add_plugins(
        DefaultPlugins
            .set(WindowPlugin { primary_window: Some(window), ..default() })
            .set(bevy::log::LogPlugin { filter: crate::LOG_FILTER.into(), ..default() }),
    );
    app.add_plugins((bevy::diagnostic::FrameTimeDiagnosticsPlugin::default(), crate::render::frame_time_plugin));
    app.add_systems(Startup, |mut commands: Commands| {
        commands.spawn(crate::flat_camera(0, bevy::camera::ClearColorConfig::Default));
    });
    app.add_systems(Update, crate::software_msaa);
    info!("an empty window: the floor of a frame");
    match app.run() {
        AppExit::Success => Ok(()),
        AppExit::Error(c) => Err(format!("the empty window stopped with an error (code {c})")),
    }
}
