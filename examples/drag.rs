//! Time per step of a live drag: the edit solved from the design as it was when the drag began,
//! as the app does on every pointer move (`foldlings_core::edit::apply_solved`, which includes
//! the solve of the edited design and the profile check). For each design, every feature is
//! dragged whole along a scripted path (40 steps out to 6 mm and back, in x and y) and every
//! box, polygon and freeform has its top fold dragged (40 steps, ±6 mm); the median and worst
//! step over all of them are printed, then over the steps that folded, with how many steps were
//! refused (the feature then stays where it last folded), and the plain solve of the design
//! (best of five) beside them; the 99th percentile, the steps over the 8 ms budget, and the
//! slowest step with what it was.
//! Run: `cargo run --release --no-default-features --example drag`.
use foldlings_core::Model;
use foldlings_core::design::{Design, FeatureSpec};
use foldlings_core::edit::{Edit, Side, apply_solved};
use std::time::Instant;

/// The program's allocator (as in src/main.rs), so the numbers are the program's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const STEPS: usize = 40;
/// The solve budget of a drag step (issue 15): steps over it are counted.
const BUDGET_MS: f64 = 8.0;

fn top_fold(m: &Model, i: usize) -> Option<f64> {
    let s = m.origin.iter().position(|&o| o == (i, false))?;
    let f = &m.features()[s];
    f.folds
        .iter()
        .map(|&k| &m.sketch.folds[k])
        .find(|fl| fl.role == foldlings_core::sketch::FoldRole::Top)
        .map(|fl| fl.line.p0.y)
}

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/examples");
    let mut designs: Vec<(String, Design)> = vec![("mixed 20".into(), foldlings_core::testing::mixed(20))];
    for name in ["city", "towers", "garden"] {
        let d = Design::load(&std::path::Path::new(root).join(format!("{name}.json"))).expect("example loads");
        designs.push((name.into(), d));
    }
    println!(
        "{:>10} {:>8} {:>8} | {:>6} {:>9} {:>7} {:>9} {:>6} | {:>8} {:>9} {:>9} | {:>8}",
        "design",
        "features",
        "solve ms",
        "steps",
        "median ms",
        "p99 ms",
        "worst ms",
        "> 8 ms",
        "folded",
        "median ms",
        "worst ms",
        "refused"
    );
    for (name, d) in designs {
        let m = Model::solve(&d).expect("the design folds");
        // The plain solve of the design, best of five, for comparison.
        let solve = (0..5)
            .map(|_| {
                let t = Instant::now();
                Model::solve(&d).expect("folds");
                t.elapsed().as_secs_f64() * 1e3
            })
            .fold(f64::MAX, f64::min);
        let (mut times, mut folded) = (vec![], vec![]);
        let mut refused = 0usize;
        let mut slowest: (f64, String) = (0.0, String::new());
        let mut step = |e: Edit| {
            let t = Instant::now();
            let r = apply_solved(&d, Some(&m), &e);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            if ms > slowest.0 {
                let outcome = match &r {
                    Ok(_) => "folds".to_string(),
                    Err(e) => format!("refused: {e}"),
                };
                slowest = (ms, format!("{e:?}, {outcome}"));
            }
            times.push(ms);
            match r {
                Ok(_) => folded.push(ms),
                Err(_) => refused += 1,
            }
        };
        for i in 0..d.features.len() {
            for k in 1..=STEPS {
                // Out to 6 mm and back, turning through x and y.
                let a = std::f64::consts::TAU * k as f64 / STEPS as f64;
                let r = 6.0 * (std::f64::consts::PI * k as f64 / STEPS as f64).sin();
                step(Edit::Move { index: i, by: [r * a.cos(), r * a.sin()] });
            }
            if matches!(d.features[i], FeatureSpec::Vfold { .. }) {
                continue;
            }
            let Some(y) = top_fold(&m, i) else { continue };
            for k in 1..=STEPS {
                let dy = 6.0 * (std::f64::consts::TAU * k as f64 / STEPS as f64).sin();
                step(Edit::MoveFold { index: i, side: Side::Top, y: y + dy });
            }
        }
        let stats = |t: &mut Vec<f64>| {
            t.sort_by(f64::total_cmp);
            let at = |q: f64| t.get(((t.len() as f64 * q) as usize).min(t.len().saturating_sub(1))).copied();
            (at(0.5).unwrap_or(0.0), at(0.99).unwrap_or(0.0), t.last().copied().unwrap_or(0.0))
        };
        let over = times.iter().filter(|&&t| t > BUDGET_MS).count();
        let ((median, p99, worst), (fmed, _, fworst)) = (stats(&mut times), stats(&mut folded));
        println!(
            "{name:>10} {:>8} {solve:>8.2} | {:>6} {median:>9.2} {p99:>7.2} {worst:>9.2} {over:>6} | {:>8} {fmed:>9.2} {fworst:>9.2} | {refused:>8}",
            d.features.len(),
            times.len(),
            folded.len()
        );
        println!("{:>10} slowest step {:.2} ms: {}", "", slowest.0, slowest.1);
    }
}
