#[cfg(not(target_arch = "wasm32"))]
mod cli;

/// The allocator of the program (the command line and the app): solving a design allocates tens
/// of thousands of small vectors, and mimalloc serves them in about a third of the system
/// allocator's instructions. Browsers keep Rust's own allocator.
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[cfg(not(feature = "app"))]
use crate::cli::Cli;
#[cfg(not(target_arch = "wasm32"))]
use clap::Parser;

/// In a browser there is no command line: the app opens on the autosaved design (local
/// storage), else the city example; `index.html?floor` opens an empty Bevy window instead (the
/// floor its frame time is compared with, BENCHMARKS.md). `scripts/web-build` builds this.
#[cfg(all(target_arch = "wasm32", feature = "app"))]
fn main() {
    let run = if foldlings_app::floor::requested() {
        foldlings_app::floor::run()
    } else {
        foldlings_app::run(foldlings_app::Options::default())
    };
    if let Err(e) = run {
        web_sys::console::error_1(&e.into());
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    #[cfg(feature = "app")]
    {
        let args = app_cli::AppCli::parse();
        match args.command {
            None => {
                let (design, link) = app_cli::design_or_link(args.design);
                if let Some(l) = &link {
                    // A link that opens nothing says why here, before a window opens.
                    if let Err(e) = app_cli::check_link(l, args.kiosk) {
                        eprintln!("{e}");
                        std::process::exit(2);
                    }
                }
                start_app(design, args.kiosk.then(|| app_cli::kiosk_options(args.export_dir, args.idle_minutes)), link)
            }
            Some(app_cli::AppCommand::Render(r)) => std::process::exit(app_cli::render(r)),
            Some(app_cli::AppCommand::Core(cmd)) => {
                foldlings_core::model::solve_on_this_thread();
                finish(cli::run(&cmd))
            }
        }
    }
    #[cfg(not(feature = "app"))]
    {
        let args = Cli::parse();
        let Some(cmd) = args.command else {
            start_app();
            return;
        };
        foldlings_core::model::solve_on_this_thread();
        finish(cli::run(&cmd));
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn finish(out: cli::Outcome) -> ! {
    print!("{}", out.stdout);
    eprint!("{}", out.stderr);
    std::process::exit(out.code);
}

/// The app's command line: the core's commands, `render`, and an optional design to open.
#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
mod app_cli {
    use clap::{Args, Parser, Subcommand};
    use foldlings_app::{self as app, render};
    use std::path::PathBuf;

    #[derive(Parser, Debug)]
    #[command(
        name = "foldlings",
        version,
        about = "Design single-sheet pop-up cards that always fold.",
        long_about = "Design single-sheet pop-up cards that always fold.\n\nWith no command the app opens: on DESIGN if given, else on the autosaved design, else on the city example. DESIGN may be a design link (an address with #d=…, as Export ▸ Share copies): its card opens as a new gallery entry.",
        args_conflicts_with_subcommands = true
    )]
    pub struct AppCli {
        #[command(subcommand)]
        pub command: Option<AppCommand>,
        /// A design file to open in the app, or a design link ('https://…#d=…', quoted).
        pub design: Option<PathBuf>,
        /// Exhibition kiosk mode: fullscreen and touch-sized, visitors design one card each and
        /// "Make my card" writes it to the export folder under a ticket number. Nothing quits or
        /// leaves the app but the operator's key chord, Ctrl+Alt+Shift+O.
        #[arg(long, conflicts_with = "design")]
        pub kiosk: bool,
        /// Kiosk: the folder for cutter files, designs and kiosk.json (default: kiosk/ in the
        /// export folder).
        #[arg(long, value_name = "DIR", requires = "kiosk")]
        pub export_dir: Option<PathBuf>,
        /// Kiosk: minutes without input before the design is queued and the attract screen shown
        /// (a whole number above 0; default 3).
        #[arg(long, value_name = "N", requires = "kiosk", allow_negative_numbers = true, value_parser = app::kiosk::parse_idle_minutes)]
        pub idle_minutes: Option<u32>,
    }

    pub fn kiosk_options(export_dir: Option<PathBuf>, idle_minutes: Option<u32>) -> app::kiosk::KioskOptions {
        let export_dir = export_dir.unwrap_or_else(|| app::doc::export_dir(&app::doc::data_dir()).join("kiosk"));
        let minutes = idle_minutes.unwrap_or(app::kiosk::DEFAULT_IDLE_MINUTES);
        app::kiosk::KioskOptions { export_dir, idle: std::time::Duration::from_secs(u64::from(minutes) * 60) }
    }

    /// A `DESIGN` argument that is a design link (it has `#d=`) is a link to open, not a file.
    pub fn design_or_link(design: Option<PathBuf>) -> (Option<PathBuf>, Option<String>) {
        match design {
            Some(p) if p.to_str().is_some_and(foldlings_core::link::is_link) => (None, p.to_str().map(str::to_string)),
            d => (d, None),
        }
    }

    /// Whether a link given on the command line would open a card: its design decodes and
    /// folds, and the app is not in kiosk mode (where visitors start from a fresh card).
    pub fn check_link(link: &str, kiosk: bool) -> Result<(), String> {
        if kiosk {
            return Err("a design link cannot be opened in kiosk mode (visitors start from a fresh card)".into());
        }
        let d = foldlings_core::link::decode(link).map_err(|e| format!("could not open the link: {e}"))?;
        foldlings_core::Model::solve(&d)
            .map_err(|r| format!("could not open the link: its card does not fold ({r})"))?;
        Ok(())
    }

    #[derive(Subcommand, Debug)]
    pub enum AppCommand {
        /// Draw a design with the app's renderer and save a PNG, or a GIF of it opening.
        Render(RenderArgs),
        #[command(flatten)]
        Core(crate::cli::Command),
    }

    #[derive(Args, Debug)]
    #[command(group = clap::ArgGroup::new("out").required(true).args(["png", "gif"]))]
    pub struct RenderArgs {
        file: PathBuf,
        /// One picture at --angle.
        #[arg(long, value_name = "OUT.png")]
        png: Option<PathBuf>,
        /// The card opening from closed to flat and back, looping, at 25 frames a second (GIF:
        /// the animation every chat app and social site plays).
        #[arg(long, value_name = "OUT.gif")]
        gif: Option<PathBuf>,
        /// GIF: how long one opening and closing lasts, seconds (up to 30).
        #[arg(long, default_value_t = 2.0, requires = "gif", allow_negative_numbers = true)]
        seconds: f32,
        /// sketch, preview or both (default: both for --png, preview for --gif).
        #[arg(long)]
        view: Option<String>,
        /// Opening angle, degrees (0 closed, 90 standard, 180 flat); --png only.
        #[arg(long, default_value_t = 90.0, allow_negative_numbers = true, conflicts_with = "gif")]
        angle: f32,
        /// Picture size in pixels, WxH (default: 1280x800 for --png, 480x480 for --gif).
        #[arg(long)]
        size: Option<String>,
        /// Frames to draw before the picture is taken.
        #[arg(long, default_value_t = 20)]
        frames: u32,
    }

    pub fn render(r: RenderArgs) -> i32 {
        let job = (|| -> Result<render::RenderJob, String> {
            if !r.angle.is_finite() || !(0.0..=180.0).contains(&r.angle) {
                return Err(format!("--angle must be between 0 and 180 degrees, got {}", r.angle));
            }
            let gif = r.gif.is_some();
            if gif && (!r.seconds.is_finite() || r.seconds < 0.1 || r.seconds > render::GIF_MAX_SECONDS) {
                return Err(format!(
                    "--seconds must be between 0.1 and {} seconds, got {}",
                    render::GIF_MAX_SECONDS,
                    r.seconds
                ));
            }
            let views = render::parse_views(r.view.as_deref().unwrap_or(if gif { "preview" } else { "both" }))?;
            let size = render::parse_size(r.size.as_deref().unwrap_or(if gif { "480x480" } else { "1280x800" }))?;
            // The frames are held until the GIF's palette is made from all of them.
            let frame_bytes = 3 * u64::from(size.x) * u64::from(size.y) * render::gif_frames(r.seconds) as u64;
            if gif && frame_bytes > render::GIF_MAX_FRAME_BYTES {
                return Err(format!(
                    "a {}x{} GIF of {} s holds {} MB of frames while it is made, more than {} MB: make it smaller or shorter",
                    size.x,
                    size.y,
                    r.seconds,
                    frame_bytes >> 20,
                    render::GIF_MAX_FRAME_BYTES >> 20
                ));
            }
            let out = r.png.or(r.gif).unwrap_or_default();
            if out.as_os_str().is_empty() {
                return Err(format!("--{} needs a file name", if gif { "gif" } else { "png" }));
            }
            let angle = if gif { 0.0 } else { r.angle };
            Ok(render::RenderJob {
                png: out,
                gif: gif.then_some(r.seconds),
                views,
                angle,
                size,
                frames: r.frames.max(1),
            })
        })();
        let job = match job {
            Ok(j) => j,
            Err(e) => {
                eprintln!("render: {e}");
                return 2;
            }
        };
        match app::run(app::Options { design: Some(r.file), render: Some(job), kiosk: None, link: None }) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("{e}");
                2
            }
        }
    }
}

#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
fn start_app(
    design: Option<std::path::PathBuf>,
    kiosk: Option<foldlings_app::kiosk::KioskOptions>,
    link: Option<String>,
) {
    if let Err(e) = foldlings_app::run(foldlings_app::Options { design, render: None, kiosk, link }) {
        // Empty: said already (the kiosk without graphics).
        if !e.is_empty() {
            eprintln!("{e}");
        }
        std::process::exit(2);
    }
}

#[cfg(all(not(feature = "app"), not(target_arch = "wasm32")))]
fn start_app() {
    use clap::CommandFactory;
    let _ = Cli::command().print_help();
    eprintln!("\n(this build has no interactive app: build with the default `app` feature)");
}
