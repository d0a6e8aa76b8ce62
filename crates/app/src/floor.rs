//! The floor of a frame (issue 17): an empty Bevy window with the app's own plugins, window and
//! camera settings and nothing to draw. Its frame time is the least a frame of this build costs
//! on a machine and renderer; BENCHMARKS.md compares the app's frame time with it, measured in
//! the same run (in a browser: `index.html?floor`, tests/web.mjs). It is the browser's
//! counterpart of `examples/frame_floor bare` (one 2D camera, plain Bevy) on the desktop.
//!
//! Policy: the same `DefaultPlugins`, log filter, canvas and multisampling rule as [`crate::run`],
//! one flat 2D camera clearing the window, and the app's frame-time log (milliseconds, smoothed,
//! every 5 s); no egui, no design, no gallery.
//!
//! [`stack`] is the other floor, of the browser build's size (issue 16): the libraries the app
//! stands on, each used once (Bevy's plugins, a 3D mesh lit by a light, a 2D lyon shape, an egui
//! window with text in egui's fonts) and nothing of Foldlings. `src/bin/size_floor.rs` runs only
//! it, so the link leaves the app's code out; its wasm beside the app's tells what Foldlings adds.

use bevy::prelude::*;

/// Whether the page asked for the empty window: `floor` among the parameters of its address
/// (`index.html?floor`). Outside a browser the empty window is only asked for by name (no
/// address to read).
pub fn requested() -> bool {
    crate::store::page_param("floor").is_some()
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
        commands.spawn(crate::camera::flat_camera(0, bevy::camera::ClearColorConfig::Default));
    });
    app.add_systems(Update, crate::camera::software_msaa);
    info!("an empty window: the floor of a frame");
    match app.run() {
        AppExit::Success => Ok(()),
        AppExit::Error(c) => Err(format!("the empty window stopped with an error (code {c})")),
    }
}

/// The libraries under the app, with nothing of Foldlings (see the module's header): Bevy's
/// `DefaultPlugins` with the app's features, a lit 3D cube, a lyon circle in 2D and an egui
/// window. Blocks until the window closes, natively.
pub fn stack() {
    use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
    use bevy_prototype_lyon::prelude::*;
    let window = Window {
        title: "Foldlings: the libraries alone".into(),
        canvas: Some("#foldlings".into()),
        fit_canvas_to_parent: true,
        ..default()
    };
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin { primary_window: Some(window), ..default() }));
    app.add_plugins((EguiPlugin::default(), ShapePlugin));
    app.add_systems(
        Startup,
        |mut commands: Commands, mut meshes: ResMut<Assets<Mesh>>, mut materials: ResMut<Assets<StandardMaterial>>| {
            commands.spawn(crate::camera::flat_camera(1, bevy::camera::ClearColorConfig::None));
            commands.spawn((Camera3d::default(), Transform::from_xyz(2.0, 2.0, 4.0).looking_at(Vec3::ZERO, Vec3::Y)));
            commands.spawn((
                DirectionalLight::default(),
                Transform::from_xyz(1.0, 3.0, 2.0).looking_at(Vec3::ZERO, Vec3::Y),
            ));
            commands.spawn((Mesh3d(meshes.add(Cuboid::default())), MeshMaterial3d(materials.add(Color::WHITE))));
            commands.spawn(
                ShapeBuilder::with(&shapes::Circle { radius: 40.0, center: Vec2::ZERO }).fill(Color::BLACK).build(),
            );
        },
    );
    app.add_systems(EguiPrimaryContextPass, |mut contexts: EguiContexts| -> Result {
        egui::Window::new("floor").show(contexts.ctx_mut()?, |ui| ui.label("the libraries alone"));
        Ok(())
    });
    app.run();
}
