//! Quick timing of the benchmark designs without criterion:
//! `cargo run --release --no-default-features --example timing`.
use foldlings::testing::{mixed, nested, side_by_side};
use std::time::Instant;

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    // Optional filter: `timing nested 1000`.
    let args: Vec<String> = std::env::args().skip(1).collect();
    for (name, make) in [("side_by_side", side_by_side as fn(usize) -> foldlings::Design), ("nested", nested), ("mixed", mixed)] {
        for n in [1usize, 10, 100, 1000] {
            if args.first().is_some_and(|a| a != name) || args.get(1).is_some_and(|a| a.parse() != Ok(n)) {
                continue;
            }
            let d = make(n);
            let t = Instant::now();
            let s = foldlings::sketch::Sketch::from_design(&d).expect("sketch");
            let sketch = ms(t);
            let t = Instant::now();
            let m = foldlings::Model::from_sketch(s).expect("folds");
            let model = ms(t);
            let t = Instant::now();
            let svg = foldlings::export::svg(&m, None);
            let svg_ms = ms(t);
            let t = Instant::now();
            let fold = foldlings::export::fold(&m, 90.0, None).to_string();
            let fold_ms = ms(t);
            println!(
                "{name:>12} {n:>5}: sketch {sketch:>8.3} ms, model {model:>8.3} ms, svg {svg_ms:>7.3} ms, fold {fold_ms:>8.3} ms ({} planes, {} candidate pairs, {} + {} bytes)",
                m.planes.len(), pairs(&m), svg.len(), fold.len()
            );
        }
    }
}

#[allow(dead_code)]
fn pairs(m: &foldlings::Model) -> usize {
    let segs: Vec<kurbo::PathSeg> = m.graph.edges.iter().map(|e| e.seg).collect();
    foldlings::graph::candidate_pairs(&segs, 1e-6).len()
}
