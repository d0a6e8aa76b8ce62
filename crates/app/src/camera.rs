//! The cameras' common settings: flat 2D colours, one multisampling for every camera (they
//! share the window's textures), and none on a software renderer.

use bevy::prelude::*;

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
