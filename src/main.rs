#[cfg(not(target_arch = "wasm32"))]
mod cli;

/// The allocator of the program (the command line and the app): solving a design allocates tens
/// of thousands of small vectors, and mimalloc serves them in about a third of the system
/// allocator's instructions. Browsers keep Rust's own allocator.
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[cfg(not(target_arch = "wasm32"))]
use clap::Parser;
#[cfg(not(feature = "app"))]
use crate::cli::Cli;

/// In a browser there is no command line: the app opens on the autosaved design (local
/// storage), else the city example. `scripts/web-build` builds this.
#[cfg(all(target_arch = "wasm32", feature = "app"))]
fn main() {
    if let Err(e) = foldlings_app::run(foldlings_app::Options::default()) {
        web_sys::console::error_1(&e.into());
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    #[cfg(feature = "app")]
    {
        let args = app_cli::AppCli::parse();
        match args.command {
            None => start_app(args.design, args.kiosk.then(|| app_cli::kiosk_options(args.export_dir, args.idle_minutes))),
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
        long_about = "Design single-sheet pop-up cards that always fold.\n\nWith no command the app opens: on DESIGN if given, else on the autosaved design, else on the city example.",
        args_conflicts_with_subcommands = true
    )]
    pub struct AppCli {
        #[command(subcommand)]
        pub command: Option<AppCommand>,
        /// A design file to open in the app.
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

    #[derive(Subcommand, Debug)]
    pub enum AppCommand {
        /// Draw a design with the app's renderer and save a PNG.
        Render(RenderArgs),
        #[command(flatten)]
        Core(crate::cli::Command),
    }

    #[derive(Args, Debug)]
    pub struct RenderArgs {
        file: PathBuf,
        #[arg(long, value_name = "OUT.png")]
        png: PathBuf,
        /// sketch, preview or both.
        #[arg(long, default_value = "both")]
        view: String,
        /// Opening angle, degrees (0 closed, 90 standard, 180 flat).
        #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
        angle: f32,
        /// Picture size in pixels, WxH.
        #[arg(long, default_value = "1280x800")]
        size: String,
        /// Frames to draw before the picture is taken.
        #[arg(long, default_value_t = 20)]
        frames: u32,
    }

    pub fn render(r: RenderArgs) -> i32 {
        let job = (|| -> Result<render::RenderJob, String> {
            if !r.angle.is_finite() || !(0.0..=180.0).contains(&r.angle) {
                return Err(format!("--angle must be between 0 and 180 degrees, got {}", r.angle));
            }
            let views = render::parse_views(&r.view)?;
            let size = render::parse_size(&r.size)?;
            if r.png.as_os_str().is_empty() {
                return Err("--png needs a file name".into());
            }
            Ok(render::RenderJob { png: r.png, views, angle: r.angle, size, frames: r.frames.max(1) })
        })();
        let job = match job {
            Ok(j) => j,
            Err(e) => {
                eprintln!("render: {e}");
                return 2;
            }
        };
        match app::run(app::Options { design: Some(r.file), render: Some(job), kiosk: None }) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("{e}");
                2
            }
        }
    }
}

#[cfg(all(feature = "app", not(target_arch = "wasm32")))]
fn start_app(design: Option<std::path::PathBuf>, kiosk: Option<foldlings_app::kiosk::KioskOptions>) {
    if let Err(e) = foldlings_app::run(foldlings_app::Options { design, render: None, kiosk }) {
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
