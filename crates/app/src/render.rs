//! `foldlings render FILE --png OUT.png`: the real renderer draws the design, one screenshot is
//! saved, the app exits. Also the frame-time report of the interactive app.

use super::AppSet;
use super::input::{Layout, Views};
use super::opening::Opening;
use bevy::diagnostic::{DiagnosticsStore, FrameTimeDiagnosticsPlugin};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use std::path::PathBuf;

#[derive(Resource, Clone, Debug)]
pub struct RenderJob {
    pub png: PathBuf,
    pub views: Views,
    pub angle: f32,
    pub size: UVec2,
    /// Frames to draw before the screenshot (pipelines compile in the background).
    pub frames: u32,
}

/// Parse `WxH`.
pub fn parse_size(s: &str) -> Result<UVec2, String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("--size must look like 1280x800, got {s:?}"))?;
    let w: u32 = w.trim().parse().map_err(|_| format!("--size width is not a whole number: {w:?}"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("--size height is not a whole number: {h:?}"))?;
    if !(64..=8192).contains(&w) || !(64..=8192).contains(&h) {
        return Err(format!("--size must be between 64x64 and 8192x8192, got {w}x{h}"));
    }
    Ok(UVec2::new(w, h))
}

pub fn parse_views(s: &str) -> Result<Views, String> {
    match s {
        "sketch" => Ok(Views::Sketch),
        "preview" => Ok(Views::Preview),
        "both" => Ok(Views::Both),
        _ => Err(format!("--view must be sketch, preview or both, got {s:?}")),
    }
}

#[derive(Resource, Default)]
struct Progress {
    frames: u32,
    /// Consecutive frames with no pipeline compiling.
    settled: u32,
    shot: bool,
    /// Blank pictures retaken (the first frames can come before the pipelines are ready).
    retries: u32,
}

/// Retakes of a blank picture before giving up.
const RETRIES: u32 = 8;

/// Pipelines still compiling in the render world (shared with the main world; as of the last
/// frame rendered). Inserted by [`waiting_plugin`].
#[derive(Resource, Clone, Default)]
pub struct Waiting(std::sync::Arc<std::sync::atomic::AtomicUsize>);

impl Waiting {
    pub fn count(&self) -> usize {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// Count the pipelines still compiling each frame into [`Waiting`] (the picture waits for them;
/// the window app keeps drawing until they are ready).
pub fn waiting_plugin(app: &mut App) {
    let waiting = Waiting::default();
    app.insert_resource(waiting.clone());
    if let Some(render) = app.get_sub_app_mut(bevy::render::RenderApp) {
        render.insert_resource(waiting).add_systems(bevy::render::Render, count_waiting.in_set(bevy::render::RenderSystems::Cleanup));
    }
}

fn count_waiting(cache: Res<bevy::render::render_resource::PipelineCache>, waiting: Res<Waiting>) {
    waiting.0.store(cache.waiting_pipelines().count(), std::sync::atomic::Ordering::Relaxed);
}

/// Frames with nothing compiling before the picture is taken, and the most frames to wait.
const SETTLED_FRAMES: u32 = 5;
const MAX_FRAMES: u32 = 1200;

pub fn plugin(app: &mut App) {
    if !app.world().contains_resource::<Waiting>() {
        app.add_plugins(waiting_plugin);
    }
    app.init_resource::<Progress>().add_systems(Startup, start).add_systems(Update, step.after(AppSet::Visuals));
}

fn start(job: Res<RenderJob>, mut layout: ResMut<Layout>, mut opening: ResMut<Opening>) {
    layout.views = job.views;
    layout.top = 0.0;
    layout.bottom = 0.0;
    opening.set(job.angle, true);
}

fn step(mut commands: Commands, job: Res<RenderJob>, mut progress: ResMut<Progress>, waiting: Res<Waiting>) {
    progress.frames += 1;
    // Shaders compile in the background (slowly on software renderers): wait until none is
    // compiling for a few frames, so the picture has every pass in it.
    if waiting.count() == 0 {
        progress.settled += 1;
    } else {
        progress.settled = 0;
    }
    let wait = if progress.retries > 0 { 10 } else { job.frames };
    let ready = progress.settled >= SETTLED_FRAMES || progress.frames >= MAX_FRAMES;
    if progress.frames >= wait && ready && !progress.shot {
        progress.shot = true;
        let path = job.png.clone();
        commands.spawn(Screenshot::primary_window()).observe(move |shot: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>, mut progress: ResMut<Progress>| {
            let img = shot.image.clone().try_into_dynamic().map_err(|e| format!("{e:?}")).map(|i| i.to_rgb8());
            if let Ok(rgb) = &img {
                let first = rgb.pixels().next().copied();
                let blank = rgb.pixels().all(|p| Some(*p) == first);
                if blank && progress.retries < RETRIES {
                    progress.retries += 1;
                    progress.shot = false;
                    progress.frames = 0;
                    return;
                }
            }
            let saved = img.and_then(|rgb| rgb.save(&path).map_err(|e| e.to_string()));
            match saved {
                Ok(()) => {
                    println!("wrote {}", path.display());
                    exit.write(AppExit::Success);
                }
                Err(e) => {
                    eprintln!("could not write {}: {e}", path.display());
                    exit.write(AppExit::error());
                }
            }
        });
    }
}

/// Log the smoothed frame time every few seconds. FOLDLINGS_FRAME_LOG=1: also Bevy's frame time
/// and count every second, as `crates/app/examples/frame_floor.rs` logs them (scripts/frame-ratio
/// compares the two).
pub fn frame_time_plugin(app: &mut App) {
    app.add_systems(Update, report_frame_time);
    // (FOLDLINGS_PASS_TIMES adds Bevy's log of every diagnostic instead.)
    if std::env::var_os("FOLDLINGS_FRAME_LOG").is_some() && std::env::var_os("FOLDLINGS_PASS_TIMES").is_none() {
        app.add_plugins(bevy::diagnostic::LogDiagnosticsPlugin {
            wait_duration: std::time::Duration::from_secs(1),
            filter: Some([FrameTimeDiagnosticsPlugin::FRAME_TIME, FrameTimeDiagnosticsPlugin::FRAME_COUNT].into_iter().collect()),
            ..default()
        });
    }
    // FOLDLINGS_PASS_TIMES=1: log the time of every render pass each second (profiling).
    if std::env::var_os("FOLDLINGS_PASS_TIMES").is_some() {
        app.add_plugins((bevy::render::diagnostic::RenderDiagnosticsPlugin, bevy::diagnostic::LogDiagnosticsPlugin::default()));
    }
}

fn report_frame_time(store: Res<DiagnosticsStore>, time: Res<Time<Real>>, mut next: Local<f32>) {
    let now = time.elapsed_secs();
    if now < *next {
        return;
    }
    *next = now + 5.0;
    if let Some(ft) = store.get(&FrameTimeDiagnosticsPlugin::FRAME_TIME).and_then(|d| d.smoothed()) {
        let fps = store.get(&FrameTimeDiagnosticsPlugin::FPS).and_then(|d| d.smoothed()).unwrap_or(0.0);
        info!("frame time {ft:.1} ms ({fps:.0} fps)");
    }
}
