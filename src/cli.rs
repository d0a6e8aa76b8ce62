//! The command line: `foldlings check`, `foldlings export`, `foldlings resize`, and (with the
//! app) the app itself.
//!
//! Exit codes: 0 the design folds; 1 a feature is refused (the message names it and why);
//! 2 the file is not a valid design, or the command line or an output file is wrong.

use clap::{Parser, Subcommand};
use foldlings_core::design::{Design, DesignError, DesignProfile, ProfileName};
use foldlings_core::fabrication;
use foldlings_core::model::Model;
use foldlings_core::sketch::Refusal;
use foldlings_export as export;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(name = "foldlings", version, about = "Design single-sheet pop-up cards that always fold.")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check that a design folds; print a short summary.
    Check {
        file: PathBuf,
        /// Fabrication profile to check against: hand, laser or plotter (default: the
        /// design's "profile", else hand). Violations are warnings.
        #[arg(long, value_name = "NAME")]
        profile: Option<String>,
        /// Exit 1 when the profile has violations.
        #[arg(long)]
        strict: bool,
    },
    /// Export a design as SVG (for cutters and printers), DXF (for cutter software), FOLD (for
    /// origami tools) and/or PDF (a printable template).
    Export {
        /// One design, or several with `--sheet` to lay them out on one cutter sheet.
        #[arg(required = true, num_args = 1.., value_name = "FILE")]
        files: Vec<PathBuf>,
        /// Lay the designs out on one sheet of this size in mm (e.g. 600x400), for batches.
        #[arg(long, value_name = "WxH")]
        sheet: Option<String>,
        #[arg(long, value_name = "OUT.svg")]
        svg: Option<PathBuf>,
        #[arg(long, value_name = "OUT.fold")]
        fold: Option<PathBuf>,
        /// DXF R12 in mm for cutter software: layers CUT, MOUNTAIN and VALLEY; folds solid or
        /// perforated as --svg-flavor says.
        #[arg(long, value_name = "OUT.dxf")]
        dxf: Option<PathBuf>,
        /// A printable PDF at 1:1 (pattern, scale bar, legend, folding guide).
        #[arg(long, value_name = "OUT.pdf")]
        pdf: Option<PathBuf>,
        /// Paper of the PDF: a4 or letter.
        #[arg(long, default_value = "a4")]
        paper: String,
        /// Opening angle of the folded form, degrees (0 closed, 90 standard, 180 flat).
        #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
        angle: f64,
        /// Kind of SVG and DXF: print (printed template, folds whole; the default), laser
        /// (laser cutter) or plotter (Cricut, Silhouette), folds perforated for the profile.
        #[arg(long = "svg-flavor", value_name = "FLAVOR", default_value = "print")]
        svg_flavor: String,
        /// Add a 50 mm scale bar to a print SVG (it is not a cut or fold line).
        #[arg(long = "scale-bar")]
        scale_bar: bool,
        /// How the FOLD file writes cuts: border (each side a `B` edge, the default: Origami
        /// Simulator opens it) or cut (each side a FOLD 1.2 `C` edge).
        #[arg(long = "fold-cuts", value_name = "KIND", default_value = "border")]
        fold_cuts: String,
    },
    /// Resize the card, keeping every feature where it is relative to the central fold and the
    /// centre line; refused (exit 1) when a feature would leave the card or come within 1 mm
    /// of its edge. Nothing is written on failure.
    Resize {
        file: PathBuf,
        /// New open-card size in mm, WIDTHxHEIGHT (e.g. 160x240), or a preset (a6, a5, a4,
        /// us-a2, 5x7, square-150).
        #[arg(long, value_name = "WxH")]
        size: String,
        /// Where to write the resized design (default: print it).
        #[arg(short = 'o', long = "out", value_name = "OUT.json")]
        out: Option<PathBuf>,
    },
}

/// The outcome of a command, with the text to print.
pub struct Outcome {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Outcome {
    fn ok(stdout: String) -> Outcome {
        Outcome { code: 0, stdout, stderr: String::new() }
    }
    fn err(code: i32, stderr: String) -> Outcome {
        Outcome { code, stdout: String::new(), stderr }
    }
}

enum Failure {
    Design(DesignError),
    Refused(Refusal),
}

fn load(path: &std::path::Path) -> Result<(Design, Model), Failure> {
    let design = Design::load(path).map_err(Failure::Design)?;
    let model = Model::solve(&design).map_err(Failure::Refused)?;
    Ok((design, model))
}

fn failure(path: &std::path::Path, f: Failure) -> Outcome {
    match f {
        Failure::Design(e) => Outcome::err(2, format!("{}: {e}\n", path.display())),
        Failure::Refused(r) => Outcome::err(1, format!("{}: {r}\n{}", path.display(), places(&r))),
    }
}

/// The line after a refusal that says where it is, in design millimetres: `at (74.00, 103.20)
/// mm and (74.00, 104.02) mm` (nothing when the refusal has no place).
pub fn places(r: &Refusal) -> String {
    if r.at.is_empty() {
        return String::new();
    }
    let each: Vec<String> = r.at.iter().map(|p| format!("({:.2}, {:.2}) mm", p.x, p.y)).collect();
    format!("at {}\n", each.join(" and "))
}

/// Human summary of a solved design, with the warnings and the collisions that are only
/// flagged ([`foldlings_core::collision`]).
pub fn summary(design: &Design, m: &Model) -> String {
    let feats = m.features();
    let holes = feats.iter().filter(|f| f.hole).count();
    let depth = feats.iter().map(|f| f.depth).max().unwrap_or(0);
    let paper = m.paper().count();
    let mut mountains = 0;
    let mut valleys = 0;
    for f in &m.sketch.folds {
        if f.visible.is_empty() {
            continue;
        }
        match f.sense {
            foldlings_core::sketch::Sense::Mountain => mountains += 1,
            foldlings_core::sketch::Sense::Valley => valleys += 1,
        }
    }
    let warnings = foldlings_core::fabrication::warnings(m);
    let mut s = String::new();
    s.push_str(&format!(
        "design: {} ({} × {} mm)\n",
        design.name.as_deref().unwrap_or("untitled"),
        design.card.width,
        design.card.height
    ));
    let twins = m.origin.iter().filter(|o| o.1).count();
    let twins = if twins > 0 { format!(", {twins} of them mirror twins") } else { String::new() };
    s.push_str(&format!(
        "features: {} ({} pop-up, {} hole{twins}), deepest nesting {}\n",
        feats.len(),
        feats.len() - holes,
        holes,
        depth
    ));
    s.push_str(&format!("planes: {} ({} paper, {} holes)\n", m.planes.len(), paper, m.count_holes()));
    s.push_str(&format!("folds: {mountains} mountain, {valleys} valley\n"));
    s.push_str(&format!("warnings: {}\n", warnings.len()));
    for w in &warnings {
        s.push_str(&format!("warning: {w}\n"));
    }
    let collisions = foldlings_core::collision::report(m, &foldlings_core::collision::sweep(m));
    s.push_str(&format!(
        "collisions: {} (opening sampled every {}° from {}° to {}°)\n",
        collisions.len(),
        foldlings_core::collision::STEP,
        foldlings_core::collision::STEP,
        180.0 - foldlings_core::collision::STEP
    ));
    for c in &collisions {
        s.push_str(c);
        s.push('\n');
    }
    s.push_str("ok: the design folds\n");
    s
}

fn unknown_profile(name: &str, source: &str) -> Outcome {
    Outcome::err(2, format!("{source}: unknown profile {name:?}; known profiles: {}\n", fabrication::profile_names()))
}

/// The profile lines of `check`: a header with the limits, then one line per violation, each
/// starting `profile NAME:`.
pub fn profile_report(p: &fabrication::Profile, v: &[fabrication::Violation]) -> String {
    let mut s = format!(
        "profile {}: {} (shortest edge {} mm, cut to fold {} mm, cut to cut {} mm, paper {} mm, kerf {} mm): {}\n",
        p.name,
        p.about,
        p.min_edge,
        p.cut_fold,
        p.cut_cut,
        p.thickness,
        p.kerf,
        match v.len() {
            0 => "no violations".to_string(),
            1 => "1 violation".to_string(),
            n => format!("{n} violations"),
        }
    );
    for x in v {
        s.push_str(&x.line(p));
        s.push('\n');
    }
    s
}

/// `foldlings export a.json b.json … --sheet WxH --svg OUT.svg`: several designs on one sheet.
fn export_sheet(
    files: &[PathBuf],
    sheet: Option<&str>,
    svg: Option<&PathBuf>,
    fold: bool,
    svg_flavor: &str,
    scale_bar: bool,
) -> Outcome {
    let Some(sheet) = sheet else {
        return Outcome::err(
            2,
            "export: several designs go on one sheet: give --sheet WxH (mm), e.g. --sheet 600x400\n".into(),
        );
    };
    let size = sheet
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<f64>().ok()?, h.trim().parse::<f64>().ok()?)));
    let Some(size) =
        size.filter(|(w, h)| w.is_finite() && h.is_finite() && *w > 0.0 && *h > 0.0 && *w <= 1e5 && *h <= 1e5)
    else {
        return Outcome::err(2, format!("export: --sheet wants WIDTHxHEIGHT in mm, like 600x400, not {sheet:?}\n"));
    };
    if fold || scale_bar {
        return Outcome::err(
            2,
            "export: a sheet is an SVG for a cutter: --fold, --dxf, --pdf and --scale-bar take one design\n".into(),
        );
    }
    let Some(out) = svg else {
        return Outcome::err(2, "export: give --svg OUT.svg for the sheet\n".into());
    };
    let Some(flavor) = export::Flavor::parse(svg_flavor) else {
        let known: Vec<&str> = export::Flavor::ALL.iter().map(|f| f.name()).collect();
        return Outcome::err(
            2,
            format!("export: unknown --svg-flavor {svg_flavor:?}; known flavours: {}\n", known.join(", ")),
        );
    };
    let mut solved = vec![];
    for f in files {
        match load(f) {
            Ok(x) => solved.push(x),
            Err(e) => return failure(f, e),
        }
    }
    let parts: Vec<(&Model, Option<&str>)> = solved.iter().map(|(d, m)| (m, d.name.as_deref())).collect();
    let text = match export::svg_sheet(&parts, size, flavor) {
        Ok(t) => t,
        Err(e) => return Outcome::err(2, format!("export: {e}\n")),
    };
    match export::write_atomic(out, text.as_bytes()) {
        Ok(()) => Outcome::ok(format!(
            "wrote {} ({} designs on a {} × {} mm sheet)\n",
            out.display(),
            files.len(),
            size.0,
            size.1
        )),
        Err(e) => Outcome::err(2, format!("cannot write {}: {e}\n", out.display())),
    }
}

/// A card size: `WIDTHxHEIGHT` in mm, or a preset's name. Range checks are `edit::resize`'s.
fn parse_size(text: &str) -> Option<(f64, f64)> {
    if let Some(c) = fabrication::preset(text) {
        return Some((c.width, c.height));
    }
    let (w, h) = text.split_once(['x', 'X', '×'])?;
    Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
}

/// `foldlings resize FILE --size WxH [-o OUT]`.
fn resize(file: &std::path::Path, size: &str, out: Option<&PathBuf>) -> Outcome {
    let Some((w, h)) = parse_size(size) else {
        return Outcome::err(
            2,
            format!(
                "resize: --size wants WIDTHxHEIGHT in mm, like 160x240, or a preset ({}), not {size:?}\n",
                preset_names()
            ),
        );
    };
    let design = match Design::load(file) {
        Ok(d) => d,
        Err(e) => return failure(file, Failure::Design(e)),
    };
    let resized = match foldlings_core::edit::resize(&design, w, h) {
        Ok(d) => d,
        Err(e @ foldlings_core::edit::ResizeError::Invalid { .. }) => return Outcome::err(2, format!("resize: {e}\n")),
        Err(foldlings_core::edit::ResizeError::Refused(r)) => return failure(file, Failure::Refused(r)),
        Err(e) => {
            return Outcome::err(
                1,
                format!("{}: {e}\n{}", file.display(), e.refusal().map(places).unwrap_or_default()),
            );
        }
    };
    let text = resized.to_json() + "\n";
    match out {
        None => Outcome::ok(text),
        Some(p) => match export::write_atomic(p, text.as_bytes()) {
            Ok(()) => Outcome::ok(format!("wrote {} ({} × {} mm)\n", p.display(), w, h)),
            Err(e) => Outcome::err(2, format!("cannot write {}: {e}\n", p.display())),
        },
    }
}

fn preset_names() -> String {
    fabrication::PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

/// Run a command (`None`: the caller starts the app or prints help).
pub fn run(cmd: &Command) -> Outcome {
    match cmd {
        Command::Check { file, profile, strict } => {
            // The flag's name is read first: an unknown one is refused before the file.
            let flag = match profile.as_deref() {
                Some(name) => match ProfileName::parse(name) {
                    Some(k) => Some(k),
                    None => return unknown_profile(name, "--profile"),
                },
                None => None,
            };
            match load(file) {
                Ok((d, m)) => {
                    let p = match (flag, &d.profile) {
                        (Some(k), _) | (None, &DesignProfile::Known(k)) => k.limits(),
                        (None, DesignProfile::Unknown(name)) => {
                            return unknown_profile(name, &format!("{}: the design's \"profile\"", file.display()));
                        }
                    };
                    let mut out = summary(&d, &m);
                    let v = fabrication::violations(&m, p);
                    out.push_str(&profile_report(p, &v));
                    Outcome { code: if *strict && !v.is_empty() { 1 } else { 0 }, stdout: out, stderr: String::new() }
                }
                Err(f) => failure(file, f),
            }
        }
        Command::Resize { file, size, out } => resize(file, size, out.as_ref()),
        Command::Export { files, sheet, svg, fold, dxf, pdf, paper, angle, svg_flavor, scale_bar, fold_cuts } => {
            if sheet.is_some() || files.len() > 1 {
                let single = fold.is_some() || pdf.is_some() || dxf.is_some();
                return export_sheet(files, sheet.as_deref(), svg.as_ref(), single, svg_flavor, *scale_bar);
            }
            let Some(paper) = foldlings_export::pdf::Paper::parse(paper) else {
                return Outcome::err(2, format!("export: unknown --paper {paper:?}; known: a4, letter\n"));
            };
            let file = &files[0];
            let Some(flavor) = export::Flavor::parse(svg_flavor) else {
                let known: Vec<&str> = export::Flavor::ALL.iter().map(|f| f.name()).collect();
                return Outcome::err(
                    2,
                    format!("export: unknown --svg-flavor {svg_flavor:?}; known flavours: {}\n", known.join(", ")),
                );
            };
            let Some(fold_cuts) = export::FoldCuts::parse(fold_cuts) else {
                let known: Vec<&str> = export::FoldCuts::ALL.iter().map(|c| c.name()).collect();
                return Outcome::err(
                    2,
                    format!("export: unknown --fold-cuts {fold_cuts:?}; known: {}\n", known.join(", ")),
                );
            };
            if svg.is_none() && *scale_bar {
                return Outcome::err(2, "export: --scale-bar is drawn on the SVG; give --svg OUT.svg\n".into());
            }
            if svg.is_none() && dxf.is_none() && flavor != export::Flavor::Print {
                return Outcome::err(
                    2,
                    "export: --svg-flavor shapes the SVG and the DXF; give --svg OUT.svg or --dxf OUT.dxf\n".into(),
                );
            }
            if svg.is_none() && fold.is_none() && pdf.is_none() && dxf.is_none() {
                return Outcome::err(
                    2,
                    "export: nothing to write; give --svg OUT.svg, --dxf OUT.dxf, --fold OUT.fold and/or --pdf OUT.pdf\n".into(),
                );
            }
            if !angle.is_finite() || !(0.0..=180.0).contains(angle) {
                return Outcome::err(2, format!("export: --angle must be between 0 and 180 degrees, got {angle}\n"));
            }
            let (d, m) = match load(file) {
                Ok(x) => x,
                Err(f) => return failure(file, f),
            };
            // Everything is generated before anything is written.
            let mut outputs: Vec<(&PathBuf, Vec<u8>)> = vec![];
            if let Some(p) = svg {
                match export::svg_flavored(&m, d.name.as_deref(), flavor, *scale_bar) {
                    Ok(s) => outputs.push((p, s.into_bytes())),
                    Err(e) => return Outcome::err(2, format!("export: {e}\n")),
                }
            }
            if let Some(p) = dxf {
                outputs.push((p, foldlings_export::dxf::dxf(&m, flavor).into_bytes()));
            }
            if let Some(p) = fold {
                let v = export::fold_file_with(&m, *angle, d.name.as_deref(), fold_cuts);
                outputs.push((p, serde_json::to_vec_pretty(&v).expect("FOLD files serialise")));
            }
            if let Some(p) = pdf {
                match foldlings_export::pdf::printable(&m, d.name.as_deref(), paper) {
                    Ok(bytes) => outputs.push((p, bytes)),
                    Err(e) => return Outcome::err(2, format!("export: {e}\n")),
                }
            }
            // An output whose folder is missing fails before anything is written.
            for (p, _) in &outputs {
                let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
                if !dir.is_dir() {
                    return Outcome::err(2, format!("cannot write {}: no folder {}\n", p.display(), dir.display()));
                }
            }
            let mut said = String::new();
            for (p, bytes) in outputs {
                if let Err(e) = export::write_atomic(p, &bytes) {
                    return Outcome::err(2, format!("{said}cannot write {}: {e}\n", p.display()));
                }
                said.push_str(&format!("wrote {}\n", p.display()));
            }
            Outcome::ok(said)
        }
    }
}
