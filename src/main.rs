use clap::Parser;
use foldlings::cli::{self, Cli};

fn main() {
    let args = Cli::parse();
    let Some(cmd) = args.command else {
        start_app();
        return;
    };
    let out = cli::run(&cmd);
    print!("{}", out.stdout);
    eprint!("{}", out.stderr);
    std::process::exit(out.code);
}

#[cfg(feature = "app")]
fn start_app() {
    // The interactive app arrives with its own issue; until then explain what there is.
    use clap::CommandFactory;
    let _ = Cli::command().print_help();
}

#[cfg(not(feature = "app"))]
fn start_app() {
    use clap::CommandFactory;
    let _ = Cli::command().print_help();
    eprintln!("\n(this build has no interactive app: build with the default `app` feature)");
}
