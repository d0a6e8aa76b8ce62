//! The spread of solve-and-export times of one benchmark design, in one process: what the
//! benchmark goals are about (`Model::solve`, then the SVG and the FOLD at 90°), timed many
//! times over. `cargo run --release --no-default-features --example spread -- [N] [REPS]`
//! (mixed(N), default 100 features and 200 repetitions) prints the best, the 10th percentile,
//! the median and the 90th percentile in ms, and the 10th percentiles of each step. On a
//! shared machine the median and above move with the neighbours' load; compare builds by
//! running them in turn, several times.

/// The program's allocator (as in src/main.rs), so the numbers are the program's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    // As the command line does.
    foldlings_core::model::solve_on_this_thread();
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(100);
    let reps: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(200).max(10);
    let d = foldlings_core::testing::mixed(n);
    let mut t: Vec<[f64; 4]> = Vec::with_capacity(reps);
    for _ in 0..reps {
        let s0 = std::time::Instant::now();
        let m = foldlings_core::Model::solve(&d).expect("the benchmark design folds");
        let s1 = std::time::Instant::now();
        let svg = foldlings_export::svg(&m, None);
        let s2 = std::time::Instant::now();
        let fold = foldlings_export::fold_text(&m, 90.0, None);
        let s3 = std::time::Instant::now();
        std::hint::black_box((svg, fold));
        let ms = |a: std::time::Instant, b: std::time::Instant| (b - a).as_secs_f64() * 1e3;
        t.push([ms(s0, s3), ms(s0, s1), ms(s1, s2), ms(s2, s3)]);
    }
    let q = |k: usize, p: f64| {
        let mut s: Vec<f64> = t.iter().map(|x| x[k]).collect();
        s.sort_by(f64::total_cmp);
        s[((s.len() - 1) as f64 * p).round() as usize]
    };
    println!(
        "mixed({n}), {reps} runs: best {:.2} ms, p10 {:.2}, median {:.2}, p90 {:.2} | p10 of solve {:.2}, svg {:.2}, fold {:.2}",
        q(0, 0.0),
        q(0, 0.1),
        q(0, 0.5),
        q(0, 0.9),
        q(1, 0.1),
        q(2, 0.1),
        q(3, 0.1)
    );
}
