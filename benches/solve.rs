//! Solving and exporting designs of 1, 10, 100 and 1000 boxes, side by side and nested, and of
//! 10 and 100 mixed features (boxes, polygons, 200-sample freeform strokes, V-folds).
//! Run: `cargo bench --no-default-features --bench solve`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use foldlings_core::Model;
use foldlings_core::testing::{mixed, nested, side_by_side};
use foldlings_export as export;
use std::hint::black_box;

/// The program's allocator (as in src/main.rs), so the numbers are the program's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn bench(c: &mut Criterion) {
    // As the command line does.
    foldlings_core::model::solve_on_this_thread();
    let kinds: [(&str, fn(usize) -> foldlings_core::Design, &[usize]); 3] = [
        ("side_by_side", side_by_side, &[1, 10, 100, 1000]),
        ("nested", nested, &[1, 10, 100, 1000]),
        ("mixed", mixed, &[10, 100]),
    ];
    for (name, make, sizes) in kinds {
        let mut g = c.benchmark_group(format!("solve_{name}"));
        for &n in sizes {
            let d = make(n);
            g.bench_with_input(BenchmarkId::from_parameter(n), &d, |b, d| {
                b.iter(|| Model::solve(black_box(d)).expect("benchmark designs fold"))
            });
        }
        g.finish();
        let mut g = c.benchmark_group(format!("export_{name}"));
        for &n in sizes {
            let m = Model::solve(&make(n)).expect("folds");
            g.bench_with_input(BenchmarkId::from_parameter(n), &m, |b, m| {
                b.iter(|| (export::svg(black_box(m), None), export::fold_text(black_box(m), 90.0, None)))
            });
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
