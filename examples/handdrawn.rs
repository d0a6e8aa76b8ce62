//! Hand-drawn input, as people draw it across the fold of a 148 × 210 mm card: closed freehand
//! strokes (ellipses, blobs, hearts, clouds, leaves, rounded stars; 10 to 80 mm, up to 0.5 mm of
//! tremor, 30 to 300 samples, a gap or an overshoot where the stroke closes) and tapped polygons
//! (houses with a pointed roof, bottles with a narrow neck, kites), from fixed seeds
//! ([`foldlings_core::testing::hand_stroke`], [`foldlings_core::testing::hand_polygon`]).
//!
//! `cargo run --release --no-default-features --example handdrawn [STROKES] [POLYGONS]`
//!
//! Reports the share accepted, the shortest hinge (the shorter of the top and bottom folds) as a
//! share of the shape's width (median, worst), the shortest hinge of shapes at least 15 mm wide,
//! the solve time per stroke, and the solve + export (SVG and FOLD) time of 300-sample strokes.
//! `FOLDLINGS_REFUSED=1` prints every refused input as a design file.

use foldlings_core::Model;
use foldlings_core::design::{Design, FeatureSpec};
use foldlings_core::testing::{HandPolygon, HandShape, Rng, hand_polygon, hand_stroke};
use std::collections::BTreeMap;
use std::time::Instant;

/// The program's allocator (as in src/main.rs), so the numbers are the program's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

struct Stats {
    name: &'static str,
    tried: usize,
    accepted: usize,
    shares: Vec<f64>,
    /// Shortest hinge (mm) of shapes at least 15 mm wide, with the seed.
    worst_wide: Option<(f64, u64)>,
    solve_ms: Vec<f64>,
    reasons: BTreeMap<String, usize>,
}

impl Stats {
    fn new(name: &'static str) -> Stats {
        Stats {
            name,
            tried: 0,
            accepted: 0,
            shares: vec![],
            worst_wide: None,
            solve_ms: vec![],
            reasons: BTreeMap::new(),
        }
    }
}

fn quantile(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    if s.is_empty() {
        return f64::NAN;
    }
    s[((s.len() - 1) as f64 * q).round() as usize]
}

/// Solve a one-feature design; the shortest hinge and the shape's width (mm) when accepted.
fn run(spec: FeatureSpec, seed: u64, st: &mut Stats) {
    let mut d = Design::new(148.0, 210.0);
    d.features.push(spec);
    st.tried += 1;
    let t = Instant::now();
    let solved = Model::solve(&d);
    st.solve_ms.push(t.elapsed().as_secs_f64() * 1e3);
    match solved {
        Ok(m) => {
            let f = &m.features()[0];
            if f.hole || f.folds.len() < 3 {
                *st.reasons.entry("accepted as a hole".into()).or_default() += 1;
                return;
            }
            st.accepted += 1;
            let len = |k: usize| m.sketch.folds[f.folds[k]].line.length();
            let hinge = len(0).min(len(2));
            let width = widest_chord(&d.features[0]);
            st.shares.push(hinge / width);
            if width >= 15.0 && st.worst_wide.is_none_or(|(h, _)| hinge < h) {
                st.worst_wide = Some((hinge, seed));
            }
        }
        Err(e) => {
            // Counted by kind of refusal (the reason's variant, and the one inside it).
            let short: String = format!("{:?}", e.reason).split([' ', '{', ',']).next().unwrap_or("").to_string();
            *st.reasons.entry(short).or_default() += 1;
            if std::env::var("FOLDLINGS_REFUSED").is_ok() {
                println!("refused (seed {seed}): {e}\n{}", d.to_json());
            }
        }
    }
}

/// The widest horizontal chord of the input's outline (before truncation), mm: the largest
/// distance between the outline's first and last crossing of a horizontal line, over lines
/// every 0.1 mm.
fn widest_chord(spec: &FeatureSpec) -> f64 {
    use kurbo::Shape;
    let path = match spec {
        FeatureSpec::Freeform { points } => foldlings_core::sketch::freeform_path(points),
        FeatureSpec::Polygon { points } => foldlings_core::sketch::polygon_path(points),
        _ => return f64::NAN,
    };
    let Ok(path) = path else { return f64::NAN };
    let r = path.bounding_box();
    let pts: Vec<kurbo::Point> = {
        let mut v = vec![];
        kurbo::flatten(path.iter(), 0.01, |el| match el {
            kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => v.push(p),
            _ => {}
        });
        v
    };
    let mut best: f64 = 0.0;
    let mut y = r.y0 + 0.05;
    while y < r.y1 {
        let mut xs = vec![];
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
        if let (Some(lo), Some(hi)) = (xs.iter().copied().reduce(f64::min), xs.iter().copied().reduce(f64::max)) {
            best = best.max(hi - lo);
        }
        y += 0.1;
    }
    best
}

fn report(st: &Stats) {
    let rate = 100.0 * st.accepted as f64 / st.tried.max(1) as f64;
    println!(
        "{:>8}: {:>4}/{:<4} accepted ({rate:5.1}%), hinge/width median {:5.1}%, worst {:5.1}%, shortest hinge where ≥ 15 mm wide {}, solve median {:.3} ms, max {:.3} ms",
        st.name,
        st.accepted,
        st.tried,
        100.0 * quantile(&st.shares, 0.5),
        100.0 * quantile(&st.shares, 0.0),
        st.worst_wide.map_or("-".to_string(), |(h, s)| format!("{h:.2} mm (seed {s})")),
        quantile(&st.solve_ms, 0.5),
        quantile(&st.solve_ms, 1.0),
    );
    for (r, n) in &st.reasons {
        println!("{:>12} refused: {n:>4} × {r}", "");
    }
}

fn main() {
    foldlings_core::model::solve_on_this_thread();
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let strokes = args.first().copied().unwrap_or(600) as u64;
    let polygons = args.get(1).copied().unwrap_or(300) as u64;
    let mut all = Stats::new("strokes");
    let mut by_kind: Vec<Stats> = HandShape::ALL.iter().map(|k| Stats::new(k.name())).collect();
    for seed in 0..strokes {
        let mut rng = Rng::new(seed);
        let k = (seed % HandShape::ALL.len() as u64) as usize;
        let tremor = rng.range(0.0, 0.5);
        let points = hand_stroke(&mut rng, HandShape::ALL[k], 148.0, 210.0, tremor);
        run(FeatureSpec::Freeform { points: points.clone() }, seed, &mut by_kind[k]);
        run(FeatureSpec::Freeform { points }, seed, &mut all);
    }
    for st in &by_kind {
        report(st);
    }
    report(&all);
    let mut polys = Stats::new("polygons");
    let mut poly_kind: Vec<Stats> = HandPolygon::ALL.iter().map(|k| Stats::new(k.name())).collect();
    for seed in 0..polygons {
        let mut rng = Rng::new(1_000_000 + seed);
        let k = (seed % HandPolygon::ALL.len() as u64) as usize;
        let points = hand_polygon(&mut rng, HandPolygon::ALL[k], 148.0, 210.0, 0.5);
        run(FeatureSpec::Polygon { points: points.clone() }, seed, &mut poly_kind[k]);
        run(FeatureSpec::Polygon { points }, seed, &mut polys);
    }
    for st in &poly_kind {
        report(st);
    }
    report(&polys);
    // Solve + export of 300-sample strokes (the best of five runs of each, over 20 strokes).
    let mut times = vec![];
    for seed in 0..20u64 {
        let mut rng = Rng::new(5_000_000 + seed);
        let kind = HandShape::ALL[(seed % 6) as usize];
        let mut points = hand_stroke(&mut rng, kind, 148.0, 210.0, 0.4);
        while points.len() != 300 {
            points = hand_stroke(&mut rng, kind, 148.0, 210.0, 0.4);
        }
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Freeform { points });
        let mut best = f64::MAX;
        for _ in 0..5 {
            let t = Instant::now();
            if let Ok(m) = Model::solve(&d) {
                let svg = foldlings_export::svg(&m, None);
                let fold = foldlings_export::fold_text(&m, 90.0, None);
                std::hint::black_box((svg, fold));
            }
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
        times.push(best);
    }
    println!(
        "solve + export (SVG, FOLD) of a 300-sample stroke: median {:.3} ms, max {:.3} ms (20 strokes, best of 5 each)",
        quantile(&times, 0.5),
        quantile(&times, 1.0)
    );
}
