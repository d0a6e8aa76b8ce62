//! The frame time of Foldlings' camera setup with nothing to draw: the floor under the app's own
//! frame time on this machine's renderer (README, *Performance*).
//!
//! ```text
//! xvfb-run -a -s "-screen 0 1280x800x24" cargo run --example frame_floor            # the app's three cameras
//! xvfb-run -a -s "-screen 0 1280x800x24" cargo run --example frame_floor -- two     # sketch and preview only
//! xvfb-run -a -s "-screen 0 1280x800x24" cargo run --example frame_floor -- bare    # one 2D camera
//! ```
//!
//! It opens a 1280×800 window and logs Bevy's frame time every second; it exits after 20 s. The
//! cameras are built as the app builds them: a 2D sketch camera that clears, a 3D preview camera
//! (one light cluster, no GPU-driven drawing, no tonemapping) and a 2D UI camera, the only one
//! that copies the picture to the window; multisampling off.
use bevy::prelude::*;
use std::time::Duration;

fn main() {
    let bare = std::env::args().any(|a| a == "bare");
    // Without the UI camera: the preview camera is the last and copies the picture.
    let two = std::env::args().any(|a| a == "two");
    let mut app = App::new();
    let window =
        Window { resolution: bevy::window::WindowResolution::new(1280, 800), title: "frame floor".into(), ..default() };
    // The backend and adapter as the app chooses them (FOLDLINGS_BACKEND, GL made on X11's
    // display), so the floor is measured on the app's renderer.
    let chosen = match foldlings_app::gpu::select() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{}", e.map_or_else(|bad| bad, |none| none.to_string()));
            std::process::exit(2);
        }
    };
    app.add_plugins(foldlings_app::gpu::with_renderer(
        DefaultPlugins.set(WindowPlugin { primary_window: Some(window), ..default() }),
        &chosen,
        default(),
    ));
    app.add_systems(Startup, |info: Res<bevy::render::renderer::RenderAdapterInfo>| {
        info!("graphics: {:?} on {} ({})", info.backend, info.name, info.driver)
    });
    app.add_plugins(bevy::diagnostic::FrameTimeDiagnosticsPlugin::default());
    app.add_plugins(bevy::diagnostic::LogDiagnosticsPlugin {
        wait_duration: Duration::from_secs(1),
        filter: Some(
            [
                bevy::diagnostic::FrameTimeDiagnosticsPlugin::FRAME_TIME,
                bevy::diagnostic::FrameTimeDiagnosticsPlugin::FRAME_COUNT,
            ]
            .into_iter()
            .collect(),
        ),
        ..default()
    });
    app.add_systems(Startup, move |mut commands: Commands| {
        let flat = (
            Msaa::Off,
            bevy::core_pipeline::tonemapping::Tonemapping::None,
            bevy::core_pipeline::tonemapping::DebandDither::Disabled,
        );
        if bare {
            commands.spawn((Camera2d, flat));
            return;
        }
        let skip = bevy::camera::CameraOutputMode::Skip;
        commands.spawn((Camera2d, flat, Camera { order: 0, output_mode: skip, ..default() }));
        commands.spawn((
            Camera3d::default(),
            flat,
            Camera {
                order: 1,
                clear_color: ClearColorConfig::None,
                output_mode: if two { default() } else { skip },
                ..default()
            },
            bevy::light::cluster::ClusterConfig::Single,
            bevy::render::view::NoIndirectDrawing,
        ));
        if !two {
            commands.spawn((Camera2d, flat, Camera { order: 10, clear_color: ClearColorConfig::None, ..default() }));
        }
    });
    app.add_systems(Update, |time: Res<Time>, mut exit: MessageWriter<AppExit>| {
        if time.elapsed_secs() > 20.0 {
            exit.write(AppExit::Success);
        }
    });
    app.run();
}
