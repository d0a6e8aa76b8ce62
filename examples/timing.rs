//! Quick timing of the benchmark designs without criterion:
//! `cargo run --release --no-default-features --example timing`.
use foldlings_core::testing::{mixed, nested, side_by_side};
use std::time::Instant;

/// The program's allocator (as in src/main.rs), so the numbers are the program's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    // As the command line does.
    foldlings_core::model::solve_on_this_thread();
    // Optional filter: `timing nested 1000`.
    let args: Vec<String> = std::env::args().skip(1).collect();
    for (name, make) in
        [("side_by_side", side_by_side as fn(usize) -> foldlings_core::Design), ("nested", nested), ("mixed", mixed)]
    {
        for n in [1usize, 10, 100, 1000] {
            if args.first().is_some_and(|a| a != name) || args.get(1).is_some_and(|a| a.parse() != Ok(n)) {
                continue;
            }
            let d = make(n);
            // The best of five runs of each step (the least disturbed by other work).
            let (mut sketch, mut model, mut svg_ms, mut fold_ms) = (f64::MAX, f64::MAX, f64::MAX, f64::MAX);
            let (mut m, mut svg, mut fold) = (None, String::new(), String::new());
            for _ in 0..5 {
                let t = Instant::now();
                let s = foldlings_core::sketch::Sketch::from_design(&d).expect("sketch");
                sketch = sketch.min(ms(t));
                let t = Instant::now();
                let solved = foldlings_core::Model::from_sketch(s).expect("folds");
                model = model.min(ms(t));
                let t = Instant::now();
                svg = foldlings_export::svg(&solved, None);
                svg_ms = svg_ms.min(ms(t));
                let t = Instant::now();
                fold = foldlings_export::fold_text(&solved, 90.0, None);
                fold_ms = fold_ms.min(ms(t));
                m = Some(solved);
            }
            let m = m.expect("ran");
            // The collision check: the solver's part (45°–135°, included in "model" above) and
            // the full sweep `foldlings check` runs (2°–178°).
            let (mut display, mut sweep) = (f64::MAX, f64::MAX);
            for _ in 0..5 {
                let t = Instant::now();
                assert!(
                    foldlings_core::collision::display_collision(&m).is_none(),
                    "benchmark designs are collision-free"
                );
                display = display.min(ms(t));
                let t = Instant::now();
                assert!(foldlings_core::collision::sweep(&m).is_empty(), "benchmark designs are collision-free");
                sweep = sweep.min(ms(t));
            }
            println!(
                "{name:>12} {n:>5}: collision check in solve {display:>8.3} ms, full sweep (check) {sweep:>8.3} ms"
            );
            println!(
                "{name:>12} {n:>5}: sketch {sketch:>8.3} ms, model {model:>8.3} ms, svg {svg_ms:>7.3} ms, fold {fold_ms:>8.3} ms ({} planes, {} candidate pairs, {} + {} bytes)",
                m.planes.len(),
                pairs(&m),
                svg.len(),
                fold.len()
            );
        }
    }
}

#[allow(dead_code)]
fn pairs(m: &foldlings_core::Model) -> usize {
    let segs: Vec<kurbo::PathSeg> = m.graph.edges.iter().map(|e| e.seg).collect();
    foldlings_core::graph::candidate_pairs(&segs, 1e-6).len()
}
