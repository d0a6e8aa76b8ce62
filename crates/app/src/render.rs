//! `foldlings render FILE --png OUT.png`: the real renderer draws the design, one screenshot is
//! saved, the app exits. `--gif OUT.gif`: the card opening from closed (0°) to flat (180°) and
//! back, one screenshot per frame at [`GIF_FPS`], as a looping GIF (the [`Recorder`], also used
//! by the app's Export menu on the preview). Also the frame-time report of the interactive app.
//!
//! Units: angles in degrees (0 closed, 180 flat), sizes in physical pixels, GIF delays in
//! hundredths of a second (the format's unit).

use super::input::{Layout, Views};
use super::opening::Opening;
use super::schedule::AppSet;
use bevy::diagnostic::{DiagnosticsStore, FrameTimeDiagnosticsPlugin};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use std::path::PathBuf;

#[derive(Resource, Clone, Debug)]
pub struct RenderJob {
    /// The picture to write: a PNG, or the GIF when `gif` is set.
    pub png: PathBuf,
    /// `Some(seconds)`: an animated GIF of the opening lasting this long, instead of one picture.
    pub gif: Option<f32>,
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
        render
            .insert_resource(waiting)
            .add_systems(bevy::render::Render, count_waiting.in_set(bevy::render::RenderSystems::Cleanup));
    }
}

/// How long a pipeline may wait for its shader (an asset still loading, an import not yet
/// registered) before it is taken to wait for good: it then no longer counts as compiling, and
/// is named once in a warning. A pipeline the renderer is creating always counts, however long
/// it takes (llvmpipe under load: seconds). Counted for good, a pipeline that never compiles kept
/// the idle browser page drawing every frame (Bevy's sparse buffer update pipeline on WebGL2).
pub const STUCK_AFTER: std::time::Duration = std::time::Duration::from_secs(5);

/// Since when each waiting pipeline has waited, and which were reported as stuck
/// ([`STUCK_AFTER`]). Pure: the render world's `count_waiting` feeds it the cache's queue.
#[derive(Default)]
pub struct WaitClock {
    since: std::collections::HashMap<usize, std::time::Duration>,
    reported: std::collections::HashSet<usize>,
}

impl WaitClock {
    /// Take the waiting pipelines at time `now` (any clock that only goes forward), each with
    /// whether the renderer is creating it. Returns how many count as compiling, and the ones
    /// that became stuck at this call (each once, until it leaves the queue and comes back).
    pub fn update(
        &mut self,
        now: std::time::Duration,
        waiting: impl IntoIterator<Item = (usize, bool)>,
    ) -> (usize, Vec<usize>) {
        let waiting: Vec<(usize, bool)> = waiting.into_iter().collect();
        self.since.retain(|id, _| waiting.iter().any(|(w, _)| w == id));
        self.reported.retain(|id| self.since.contains_key(id));
        let (mut count, mut stuck) = (0, vec![]);
        for (id, creating) in waiting {
            let since = *self.since.entry(id).or_insert(now);
            if creating || now.saturating_sub(since) < STUCK_AFTER {
                count += 1;
            } else if self.reported.insert(id) {
                stuck.push(id);
            }
        }
        stuck.sort_unstable();
        (count, stuck)
    }
}

/// Counts the pipelines still compiling into [`Waiting`]. A compute pipeline on a device without
/// compute shaders (WebGL2: Bevy queues its sparse buffer update pipeline anyway) never compiles
/// and never counts; any other that waits for its shader longer than [`STUCK_AFTER`] stops
/// counting ([`WaitClock`]).
fn count_waiting(
    cache: Res<bevy::render::render_resource::PipelineCache>,
    adapter: Option<Res<bevy::render::renderer::RenderAdapter>>,
    waiting: Res<Waiting>,
    mut clock: Local<WaitClock>,
    mut start: Local<Option<bevy::platform::time::Instant>>,
) {
    use bevy::render::render_resource::{CachedPipelineState, DownlevelFlags, PipelineDescriptor};
    let now = start.get_or_insert_with(bevy::platform::time::Instant::now).elapsed();
    let compute =
        adapter.is_none_or(|a| a.get_downlevel_capabilities().flags.contains(DownlevelFlags::COMPUTE_SHADERS));
    // The queue is empty in nearly every frame: look each waiting pipeline up (no copy of the
    // cache's list).
    let pipeline = |id: usize| cache.pipelines().nth(id);
    let queue = cache.waiting_pipelines().filter_map(|id| {
        let p = pipeline(id)?;
        if !compute && matches!(p.descriptor, PipelineDescriptor::ComputePipelineDescriptor(_)) {
            return None;
        }
        Some((id, matches!(p.state, CachedPipelineState::Creating(_))))
    });
    let (count, stuck) = clock.update(now, queue);
    for id in stuck {
        let Some(p) = pipeline(id) else { continue };
        let label = match &p.descriptor {
            PipelineDescriptor::RenderPipelineDescriptor(d) => d.label.clone(),
            PipelineDescriptor::ComputePipelineDescriptor(d) => d.label.clone(),
        };
        let why = match &p.state {
            CachedPipelineState::Err(e) => e.to_string(),
            CachedPipelineState::Queued => "queued".into(),
            _ => "waiting".into(),
        };
        warn!(
            "pipeline {id} ({}) has waited {} s for its shader ({why}); no longer drawing frames for it",
            label.as_deref().unwrap_or("unnamed"),
            STUCK_AFTER.as_secs()
        );
    }
    waiting.0.store(count, std::sync::atomic::Ordering::Relaxed);
}

/// Frames with nothing compiling before the picture is taken, and the most frames to wait.
const SETTLED_FRAMES: u32 = 5;
const MAX_FRAMES: u32 = 1200;

pub fn plugin(app: &mut App) {
    if !app.world().contains_resource::<Waiting>() {
        app.add_plugins(waiting_plugin);
    }
    app.init_resource::<Progress>()
        .add_systems(Startup, start)
        .add_systems(Update, step.after(AppSet::Visuals))
        .add_plugins(recorder_plugin);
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
        if let Some(seconds) = job.gif {
            commands.insert_resource(Recorder::new(seconds, Deliver::File(job.png.clone()), false, None));
            return;
        }
        let path = job.png.clone();
        commands.spawn(Screenshot::primary_window()).observe(
            move |shot: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>, mut progress: ResMut<Progress>| {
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
            },
        );
    }
}

/// Frames per second of the opening GIF: 25 is the smoothest rate GIF plays exactly (delays are
/// whole hundredths of a second: 4/100 s).
pub const GIF_FPS: u32 = 25;
/// The longest side of the GIF the app's Export menu writes (pixels): small enough to post.
pub const GIF_MAX_SIDE: u32 = 480;
/// The longest animation (seconds): 30 s at 25 frames per second is 750 frames.
pub const GIF_MAX_SECONDS: f32 = 30.0;
/// The most memory the frames of one GIF may take while it is made (bytes, 3 a pixel): 1 GiB,
/// e.g. 1280x1280 for 8 s. The examples' 480x480, 2 s take 33 MiB.
pub const GIF_MAX_FRAME_BYTES: u64 = 1 << 30;

/// The opening angle the GIF shows as closed (degrees): at 0° the two pages lie in one plane
/// and the renderer draws them through each other in stripes (measured: the butterfly's first
/// frame); 1.5° looks closed and draws cleanly.
pub const GIF_CLOSED_DEG: f32 = 1.5;

/// The opening angles of an animation of `frames` frames: closed (0°) to flat (180°) and back,
/// easing in and out (a cosine, so the card slows at both ends). One period over the frames,
/// the first closed ([`GIF_CLOSED_DEG`]) and (with an even count) the middle one flat; the last is one step before
/// closed, so the loop runs on without a repeated frame at its seam. At least two frames.
pub fn opening_angles(frames: usize) -> Vec<f32> {
    let n = frames.max(2);
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            let closed = f64::from(GIF_CLOSED_DEG);
            (closed + (180.0 - closed) / 2.0 * (1.0 - (std::f64::consts::TAU * t).cos())) as f32
        })
        .collect()
}

/// Frames of an animation of `seconds` at [`GIF_FPS`] (at least two).
pub fn gif_frames(seconds: f32) -> usize {
    ((seconds.clamp(0.0, GIF_MAX_SECONDS) * GIF_FPS as f32).round() as usize).max(2)
}

/// Encode frames (all the same size) as a looping GIF, `delay` hundredths of a second each.
///
/// One palette for all frames (NeuQuant over a sample of every frame: 255 colours and one
/// transparent index), so a colour does not flicker from frame to frame; each frame after the
/// first holds only the rectangle that changed, the unchanged pixels in it transparent, which
/// keeps a card opening over a still background small.
pub fn encode_gif(frames: &[image::RgbImage], delay: u16) -> Result<Vec<u8>, String> {
    let first = frames.first().ok_or("no frames to encode")?;
    let (w, h) = first.dimensions();
    if frames.iter().any(|f| f.dimensions() != (w, h)) {
        return Err("the frames differ in size".into());
    }
    let (w16, h16) = (
        u16::try_from(w).map_err(|_| "wider than a GIF can be")?,
        u16::try_from(h).map_err(|_| "taller than a GIF can be")?,
    );
    const CLEAR: u8 = 255;
    // About 40 000 pixels from each frame train the palette.
    let step = ((w as usize * h as usize) / 40_000).max(1);
    let mut sample = Vec::new();
    for f in frames {
        for p in f.pixels().step_by(step) {
            sample.extend_from_slice(&[p[0], p[1], p[2], 255]);
        }
    }
    let quant = color_quant::NeuQuant::new(10, 255, &sample);
    let mut palette = quant.color_map_rgb();
    palette.resize(256 * 3, 0);
    let mut cache: std::collections::HashMap<[u8; 3], u8> = std::collections::HashMap::new();
    let mut index =
        |p: &image::Rgb<u8>| *cache.entry(p.0).or_insert_with(|| quant.index_of(&[p[0], p[1], p[2], 255]) as u8);
    let mut out = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut out, w16, h16, &palette).map_err(|e| e.to_string())?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(|e| e.to_string())?;
        let mut prev: Option<Vec<u8>> = None;
        for f in frames {
            let idx: Vec<u8> = f.pixels().map(&mut index).collect();
            // The rectangle that changed since the previous frame (all of the first frame).
            let (mut x0, mut y0, mut x1, mut y1) = (0, 0, w as usize, h as usize);
            if let Some(p) = &prev {
                let changed = |i: usize| idx[i] != p[i];
                let (wu, hu) = (w as usize, h as usize);
                let rows: Vec<usize> = (0..hu).filter(|&y| (0..wu).any(|x| changed(y * wu + x))).collect();
                match (rows.first(), rows.last()) {
                    (Some(&a), Some(&b)) => {
                        (y0, y1) = (a, b + 1);
                        x0 = (0..wu).find(|&x| (y0..y1).any(|y| changed(y * wu + x))).unwrap_or(0);
                        x1 = (0..wu).rev().find(|&x| (y0..y1).any(|y| changed(y * wu + x))).map_or(wu, |x| x + 1);
                    }
                    // Nothing changed: one transparent pixel.
                    _ => (x0, y0, x1, y1) = (0, 0, 1, 1),
                }
            }
            let mut buf = Vec::with_capacity((x1 - x0) * (y1 - y0));
            for y in y0..y1 {
                for x in x0..x1 {
                    let i = y * w as usize + x;
                    let same = prev.as_ref().is_some_and(|p| p[i] == idx[i]);
                    buf.push(if same { CLEAR } else { idx[i] });
                }
            }
            let frame = gif::Frame {
                delay,
                dispose: gif::DisposalMethod::Keep,
                transparent: prev.is_some().then_some(CLEAR),
                left: x0 as u16,
                top: y0 as u16,
                width: (x1 - x0) as u16,
                height: (y1 - y0) as u16,
                buffer: std::borrow::Cow::Owned(buf),
                ..Default::default()
            };
            enc.write_frame(&frame).map_err(|e| e.to_string())?;
            prev = Some(idx);
        }
        enc.into_inner().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Where a finished GIF goes.
#[derive(Clone, Debug)]
pub enum Deliver {
    /// `foldlings render --gif`: write the file and exit the app.
    File(PathBuf),
    /// The app's Export menu: the export folder (or a download in a browser), news in the status bar.
    Export(PathBuf),
}

/// A GIF being recorded: each frame sets the opening angle, the next takes the screenshot.
#[derive(Resource, Debug)]
pub struct Recorder {
    pub angles: Vec<f32>,
    pub frames: Vec<image::RgbImage>,
    /// Waiting for the screenshot of frame `frames.len()`; frames drawn at its angle.
    waiting: bool,
    drawn: u32,
    pub deliver: Deliver,
    /// Crop each screenshot to the 3D preview and scale it to [`GIF_MAX_SIDE`] (the app);
    /// else the whole window at its size (`render --gif`).
    pub preview_only: bool,
    /// The angle to go back to afterwards (the app).
    pub restore: Option<f32>,
    retries: u32,
}

impl Recorder {
    pub fn new(seconds: f32, deliver: Deliver, preview_only: bool, restore: Option<f32>) -> Recorder {
        Recorder {
            angles: opening_angles(gif_frames(seconds)),
            frames: vec![],
            waiting: false,
            drawn: 0,
            deliver,
            preview_only,
            restore,
            retries: 0,
        }
    }
}

/// Records GIFs: [`Recorder`] present, one frame at a time.
pub fn recorder_plugin(app: &mut App) {
    app.add_systems(Update, record.in_set(AppSet::Solve));
}

fn record(
    mut commands: Commands,
    rec: Option<ResMut<Recorder>>,
    mut opening: ResMut<Opening>,
    mut notice: Option<ResMut<super::doc::Notice>>,
    time: Res<Time>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(mut rec) = rec else { return };
    if rec.waiting {
        return;
    }
    let i = rec.frames.len();
    let unreadable = rec.retries > 2 * RETRIES;
    if i == rec.angles.len() || unreadable {
        let delay = (100 / GIF_FPS) as u16;
        let encoded = if unreadable {
            Err("the renderer's pictures could not be read".to_string())
        } else {
            encode_gif(&rec.frames, delay)
        };
        if let Some(a) = rec.restore {
            opening.set(a, true);
        }
        commands.remove_resource::<Recorder>();
        match (&rec.deliver, encoded) {
            (Deliver::File(path), Ok(bytes)) => match foldlings_export::write_atomic(path, &bytes) {
                Ok(()) => {
                    println!("wrote {} ({} frames, {} bytes)", path.display(), rec.frames.len(), bytes.len());
                    exit.write(AppExit::Success);
                }
                Err(e) => {
                    eprintln!("could not write {}: {e}", path.display());
                    exit.write(AppExit::error());
                }
            },
            (Deliver::File(path), Err(e)) => {
                eprintln!("could not encode {}: {e}", path.display());
                exit.write(AppExit::error());
            }
            (Deliver::Export(path), r) => {
                let text = r
                    .and_then(|b| {
                        let n = b.len();
                        super::store::deliver(path, "image/gif", &b)
                            .map(|t| format!("{t} ({} frames, {n} bytes)", rec.frames.len()))
                    })
                    .unwrap_or_else(|e| e);
                info!("{text}");
                if let Some(n) = notice.as_mut() {
                    **n = super::doc::Notice::status(text, time.elapsed_secs());
                }
            }
        }
        return;
    }
    let angle = rec.angles[i];
    opening.set(angle, true);
    // The frame after the angle is set shows it (joints turn in AppSet::Animation).
    rec.drawn += 1;
    if rec.drawn < 2 {
        return;
    }
    rec.drawn = 0;
    rec.waiting = true;
    if let (Deliver::Export(_), Some(n)) = (&rec.deliver, notice.as_mut()) {
        **n = super::doc::Notice::status(
            format!("recording the opening: frame {} of {}", i + 1, rec.angles.len()),
            time.elapsed_secs(),
        );
    }
    commands.spawn(Screenshot::primary_window()).observe(
        |shot: On<ScreenshotCaptured>,
         rec: Option<ResMut<Recorder>>,
         layout: Res<Layout>,
         windows: Query<&Window, With<bevy::window::PrimaryWindow>>| {
            let Some(mut rec) = rec else { return };
            rec.waiting = false;
            let Ok(img) = shot.image.clone().try_into_dynamic() else {
                rec.retries += 1;
                return;
            };
            let mut img = img.to_rgb8();
            if rec.preview_only {
                let scale = windows.single().map_or(1.0, |w| w.scale_factor());
                let r = layout.preview().unwrap_or(layout.canvas());
                let (x, y) = ((r.min.x * scale) as u32, (r.min.y * scale) as u32);
                let (w, h) = (
                    ((r.width() * scale) as u32).min(img.width().saturating_sub(x)).max(1),
                    ((r.height() * scale) as u32).min(img.height().saturating_sub(y)).max(1),
                );
                img = image::imageops::crop_imm(&img, x, y, w, h).to_image();
                let side = img.width().max(img.height());
                if side > GIF_MAX_SIDE {
                    let k = GIF_MAX_SIDE as f32 / side as f32;
                    let (w, h) = (
                        ((img.width() as f32 * k).round() as u32).max(1),
                        ((img.height() as f32 * k).round() as u32).max(1),
                    );
                    img = image::imageops::resize(&img, w, h, image::imageops::FilterType::Triangle);
                }
            }
            // The first pictures can come before the pipelines are ready: a blank one is retaken.
            let first = img.pixels().next().copied();
            if rec.frames.is_empty() && img.pixels().all(|p| Some(*p) == first) && rec.retries < RETRIES {
                rec.retries += 1;
                return;
            }
            rec.frames.push(img);
        },
    );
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
            filter: Some(
                [FrameTimeDiagnosticsPlugin::FRAME_TIME, FrameTimeDiagnosticsPlugin::FRAME_COUNT].into_iter().collect(),
            ),
            ..default()
        });
    }
    // FOLDLINGS_PASS_TIMES=1: log the time of every render pass each second (profiling).
    if std::env::var_os("FOLDLINGS_PASS_TIMES").is_some() {
        app.add_plugins((
            bevy::render::diagnostic::RenderDiagnosticsPlugin,
            bevy::diagnostic::LogDiagnosticsPlugin::default(),
        ));
    }
}

/// Seconds between two reports of [`report_frame_time`].
const REPORT_EVERY: f64 = 5.0;

/// The frames since the last report ([`report_frame_time`]).
#[derive(Default)]
struct FrameWindow {
    since: f64,
    frames: u32,
}

/// Every [`REPORT_EVERY`] seconds: the mean frame time over the frames since the last report
/// (the time between them divided by their number, so also an idle window's interval), then
/// the last frame's. Bevy's smoothed frame time follows the last frame alone once frames are
/// more than 16 ms apart, which made one slow or fast frame the measurement (the browser test
/// read 24.8 ms in one run and 136.5 ms in another for the same page).
fn report_frame_time(store: Res<DiagnosticsStore>, time: Res<Time<Real>>, mut window: Local<FrameWindow>) {
    let now = time.elapsed_secs_f64();
    window.frames += 1;
    if now - window.since < REPORT_EVERY {
        return;
    }
    let (mean, fps) = mean_frame(now - window.since, window.frames);
    let last = store.get(&FrameTimeDiagnosticsPlugin::FRAME_TIME).and_then(|d| d.value()).unwrap_or(0.0);
    info!(
        "frame time {mean:.1} ms ({fps:.1} fps: {} frames in {:.1} s; the last {last:.1} ms)",
        window.frames,
        now - window.since
    );
    *window = FrameWindow { since: now, frames: 0 };
}

/// The mean frame time (ms) and rate (frames a second) of `frames` frames in `seconds`.
pub fn mean_frame(seconds: f64, frames: u32) -> (f64, f64) {
    if frames == 0 || seconds <= 0.0 {
        return (0.0, 0.0);
    }
    (1000.0 * seconds / frames as f64, frames as f64 / seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_frame_is_the_window_over_its_frames() {
        let (ms, fps) = mean_frame(5.0, 50);
        assert!(
            (ms - 100.0).abs() < 1e-9 && (fps - 10.0).abs() < 1e-9,
            "50 frames in 5 s: 100 ms, 10 fps; got {ms} ms, {fps} fps"
        );
        let (ms, _) = mean_frame(5.2, 5);
        assert!((ms - 1040.0).abs() < 1e-9, "an idle window waking once a second: about 1 s a frame; got {ms} ms");
        assert_eq!(mean_frame(0.0, 0), (0.0, 0.0), "no frames: nothing, not a division by zero");
    }

    #[test]
    fn a_pipeline_waiting_for_a_shader_stops_counting_after_the_grace_and_is_named_once() {
        let s = std::time::Duration::from_secs_f64;
        let mut clock = WaitClock::default();
        assert_eq!(clock.update(s(0.0), [(3, false), (7, true)]), (2, vec![]), "both count while new");
        assert_eq!(clock.update(s(4.9), [(3, false), (7, true)]), (2, vec![]), "inside the grace both count");
        assert_eq!(
            clock.update(s(5.1), [(3, false), (7, true)]),
            (1, vec![3]),
            "after the grace the one waiting for its shader is stuck (named once); the one being created counts"
        );
        assert_eq!(clock.update(s(60.0), [(3, false), (7, true)]), (1, vec![]), "a stuck pipeline is named only once");
        assert_eq!(clock.update(s(61.0), []), (0, vec![]), "an empty queue counts nothing");
        assert_eq!(
            clock.update(s(62.0), [(3, false)]),
            (1, vec![]),
            "a pipeline back in the queue has a new grace (its clock restarted)"
        );
        assert_eq!(clock.update(s(67.5), [(3, false)]), (0, vec![3]), "and is named again when stuck again");
    }

    /// Decode a GIF into its frames as shown (each composited over the last: disposal Keep).
    fn shown(bytes: &[u8]) -> (u32, u32, Vec<Vec<[u8; 4]>>, Vec<u16>) {
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut d = opts.read_info(bytes).expect("a GIF");
        let (w, h) = (u32::from(d.width()), u32::from(d.height()));
        let mut canvas = vec![[0u8; 4]; (w * h) as usize];
        let (mut frames, mut delays) = (vec![], vec![]);
        while let Some(f) = d.read_next_frame().expect("a frame") {
            for y in 0..f.height as usize {
                for x in 0..f.width as usize {
                    let i = (y * f.width as usize + x) * 4;
                    let p = [f.buffer[i], f.buffer[i + 1], f.buffer[i + 2], f.buffer[i + 3]];
                    if p[3] > 0 {
                        canvas[(f.top as usize + y) * w as usize + f.left as usize + x] = p;
                    }
                }
            }
            frames.push(canvas.clone());
            delays.push(f.delay);
        }
        (w, h, frames, delays)
    }

    #[test]
    fn the_opening_goes_from_closed_to_flat_and_back_smoothly() {
        let a = opening_angles(gif_frames(2.0));
        assert_eq!(a.len(), 50, "2 s at 25 frames a second");
        assert!((a[0] - GIF_CLOSED_DEG).abs() < 1e-4, "closed at the start: {}", a[0]);
        assert!((a[25] - 180.0).abs() < 1e-3, "flat in the middle: {}", a[25]);
        assert!(
            a[..=25].windows(2).all(|w| w[1] > w[0]) && a[25..].windows(2).all(|w| w[1] < w[0]),
            "opens, then closes: {a:?}"
        );
        // The loop's seam (last frame to the first) is a step like the others: no repeated frame.
        assert!((a[49] - a[1]).abs() < 1e-3 && a[49] > a[0], "the last frame mirrors the second: {} {}", a[49], a[1]);
        let mut steps: Vec<f32> = a.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        steps.push(a[49] - a[0]);
        assert!(steps.iter().all(|&s| s > 0.0 && s < 12.0), "every step moves, none more than 12°: {steps:?}");
        assert_eq!(gif_frames(0.0), 2, "at least two frames");
        assert_eq!(gif_frames(1000.0), (GIF_MAX_SECONDS * GIF_FPS as f32) as usize, "at most the longest animation");
    }

    #[test]
    fn encoded_frames_decode_to_the_pictures_within_the_palettes_error() {
        // A still background with a moving square in 3 shades, and a gradient strip.
        let (w, h) = (96u32, 64u32);
        let frames: Vec<image::RgbImage> = (0..6)
            .map(|k| {
                image::RgbImage::from_fn(w, h, |x, y| {
                    if (10 + 8 * k..26 + 8 * k).contains(&x) && (20..36).contains(&y) {
                        image::Rgb([200, 40 + 30 * (k as u8 % 3), 40])
                    } else if y > 56 {
                        image::Rgb([(x * 2) as u8, 120, 200])
                    } else {
                        image::Rgb([245, 240, 230])
                    }
                })
            })
            .collect();
        let bytes = encode_gif(&frames, 4).expect("encodes");
        let (dw, dh, shown, delays) = shown(&bytes);
        assert_eq!((dw, dh), (w, h), "the size");
        assert_eq!(shown.len(), frames.len(), "one GIF frame per picture");
        assert!(delays.iter().all(|&d| d == 4), "4/100 s each: {delays:?}");
        for (k, (f, s)) in frames.iter().zip(&shown).enumerate() {
            let worst = f
                .pixels()
                .zip(s)
                .map(|(p, q)| (0..3).map(|c| (p[c] as i32 - q[c] as i32).abs()).max().unwrap())
                .max()
                .unwrap();
            assert!(worst <= 12, "frame {k}: every pixel within 12 levels of the picture (worst {worst})");
            assert!(s.iter().all(|p| p[3] == 255), "frame {k}: no hole where the background was kept");
        }
        // Unchanged frames cost little: the whole is much smaller than six full frames.
        let one = encode_gif(&frames[..1], 4).unwrap().len();
        assert!(bytes.len() < 3 * one, "{} bytes for 6 frames, {one} for one", bytes.len());
        assert!(encode_gif(&[], 4).is_err(), "no frames: an error");
        assert!(
            encode_gif(&[frames[0].clone(), image::RgbImage::new(3, 3)], 4).is_err(),
            "frames of two sizes: an error"
        );
    }
}
