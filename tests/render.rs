//! Every SVG flavour of the built-in examples, rendered by a real SVG renderer (resvg, the
//! renderer of Inkscape-free pipelines and many cutter front ends): the picture is not blank,
//! every cut the FOLD file holds is drawn where the FOLD file puts it, and nothing is drawn
//! far from every line of the FOLD file. And `render --gif`: the card opening as a looping GIF
//! of every example (frames, size, closed first and flat in the middle, at most 2 MiB).

use std::path::Path;
use std::process::Command;

/// Pixels per millimetre of the rendered picture.
const PX_PER_MM: f64 = 4.0;

fn export(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_foldlings")).args(args).output().expect("the binary runs");
    assert!(
        o.status.success(),
        "export {args:?}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The FOLD file's edges as (assignment, a, b) in the design's coordinates (y down: the
/// FOLD crease pattern is written y up, `(x, H − y)`).
fn fold_edges(fold: &Path, h: f64) -> Vec<(String, [f64; 2], [f64; 2])> {
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(fold).unwrap()).unwrap();
    let xy: Vec<[f64; 2]> = serde_json::from_value(v["vertices_coords"].clone()).unwrap();
    let ev: Vec<[usize; 2]> = serde_json::from_value(v["edges_vertices"].clone()).unwrap();
    let ea: Vec<String> = serde_json::from_value(v["edges_assignment"].clone()).unwrap();
    let down = |p: [f64; 2]| [p[0], h - p[1]];
    ev.iter().zip(ea).map(|(e, a)| (a, down(xy[e[0]]), down(xy[e[1]]))).collect()
}

fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// The SVG rendered at [`PX_PER_MM`]: (width, height, alpha of every pixel).
fn render(svg: &Path, w_mm: f64, h_mm: f64) -> (u32, u32, Vec<u8>) {
    let data = std::fs::read(svg).unwrap();
    let tree =
        resvg::usvg::Tree::from_data(&data, &resvg::usvg::Options::default(), &resvg::usvg::Resolvers::default())
            .unwrap_or_else(|e| panic!("{}: resvg cannot parse it: {e}", svg.display()));
    let size = tree.size();
    let (w, h) = ((w_mm * PX_PER_MM).round() as u32, (h_mm * PX_PER_MM).round() as u32);
    // The root is sized in mm: resvg's size is in CSS pixels (96 per inch); scale to ours.
    let scale = (w as f32 / size.width(), h as f32 / size.height());
    assert!(
        (scale.0 - scale.1).abs() < 1e-3 * scale.0,
        "{}: the SVG's aspect ratio is the card's ({} × {} px for {w_mm} × {h_mm} mm)",
        svg.display(),
        size.width(),
        size.height()
    );
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h).expect("a pixmap");
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale.0, scale.1), &mut pixmap.as_mut());
    (w, h, pixmap.pixels().iter().map(|p| p.alpha()).collect())
}

/// Whether anything is drawn within `r` pixels of the point (mm).
fn ink_near(img: &(u32, u32, Vec<u8>), p: [f64; 2], r: i64) -> bool {
    let (w, h, a) = img;
    let (cx, cy) = ((p[0] * PX_PER_MM) as i64, (p[1] * PX_PER_MM) as i64);
    (-r..=r).any(|dy| {
        (-r..=r).any(|dx| {
            let (x, y) = (cx + dx, cy + dy);
            x >= 0 && y >= 0 && x < *w as i64 && y < *h as i64 && a[(y * *w as i64 + x) as usize] > 0
        })
    })
}

#[test]
fn every_svg_flavour_of_the_examples_renders_with_cuts_where_the_fold_file_says() {
    let dir = tempfile::tempdir().unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples");
    for name in ["city", "garden", "towers"] {
        let design = examples.join(format!("{name}.json"));
        let d = foldlings_core::design::Design::load(&design).expect("the example loads");
        let (w_mm, h_mm) = (d.card.width, d.card.height);
        let fold = dir.path().join(format!("{name}.fold"));
        export(&["export", design.to_str().unwrap(), "--fold", fold.to_str().unwrap(), "--fold-cuts", "cut"]);
        let edges = fold_edges(&fold, h_mm);
        let cuts: Vec<_> = edges.iter().filter(|(a, _, _)| a == "C" || a == "B").collect();
        assert!(cuts.iter().any(|(a, _, _)| a == "C"), "{name}: the example has cuts");
        for flavor in ["print", "laser", "plotter"] {
            let svg = dir.path().join(format!("{name}.{flavor}.svg"));
            export(&["export", design.to_str().unwrap(), "--svg", svg.to_str().unwrap(), "--svg-flavor", flavor]);
            let img = render(&svg, w_mm, h_mm);
            let inked = img.2.iter().filter(|&&a| a > 0).count();
            let cut_mm: f64 = cuts.iter().map(|(_, a, b)| (b[0] - a[0]).hypot(b[1] - a[1])).sum();
            // A line covers at least one pixel per pixel of its length.
            assert!(
                inked as f64 >= 0.5 * cut_mm * PX_PER_MM,
                "{name} {flavor}: {inked} pixels drawn, fewer than the {cut_mm:.0} mm of cuts and outline need"
            );
            // Every cut and outline edge is drawn along its length (ends, middle, quarters),
            // within a pixel and a half of where the FOLD file puts it.
            let mut missing = vec![];
            let mut samples = 0;
            for (a, p, q) in &cuts {
                for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
                    let s = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                    samples += 1;
                    if !ink_near(&img, s, 1) {
                        missing.push((a.clone(), s));
                    }
                }
            }
            assert!(
                missing.is_empty(),
                "{name} {flavor}: {} of {samples} points on the FOLD file's cuts are blank: {:?}",
                missing.len(),
                &missing[..missing.len().min(5)]
            );
            // Nothing is drawn 1 mm or more from every line of the FOLD file (grid of 2 mm).
            let mut stray = vec![];
            let mut clear = 0;
            for i in 1..(w_mm / 2.0) as usize {
                for j in 1..(h_mm / 2.0) as usize {
                    let p = [2.0 * i as f64 + 0.3, 2.0 * j as f64 + 0.3];
                    if edges.iter().all(|(_, a, b)| distance_to_segment(p, *a, *b) > 1.0) {
                        clear += 1;
                        if ink_near(&img, p, 0) {
                            stray.push(p);
                        }
                    }
                }
            }
            assert!(clear > 1000, "{name} {flavor}: the grid found {clear} points clear of every line");
            assert!(
                stray.is_empty(),
                "{name} {flavor}: {} of {clear} points far from every line are drawn: {:?}",
                stray.len(),
                &stray[..stray.len().min(5)]
            );
        }
    }
}

/// `foldlings render FILE --gif`: the app's renderer needs a window; under `xvfb-run` when no
/// display is set (as tests/smoke.sh runs it).
fn render_gif(design: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let bin = env!("CARGO_BIN_EXE_foldlings");
    let mut args: Vec<String> =
        vec!["render".into(), design.display().to_string(), "--gif".into(), out.display().to_string()];
    args.extend(extra.iter().map(|s| s.to_string()));
    let mut cmd = if std::env::var_os("DISPLAY").is_some() {
        Command::new(bin)
    } else {
        let mut c = Command::new("xvfb-run");
        c.args(["-a", "-s", "-screen 0 1280x800x24", bin]);
        c
    };
    // Software rendering: multisampling off, as the app does on llvmpipe.
    cmd.args(&args).env("FOLDLINGS_MSAA", "1").output().expect("the binary runs (xvfb-run is needed without a display)")
}

/// The frames of a GIF as shown (each composited over the last), with its size and delays.
fn gif_frames(path: &Path) -> (u32, u32, Vec<Vec<[u8; 4]>>, Vec<u16>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts
        .read_info(std::fs::File::open(path).unwrap())
        .unwrap_or_else(|e| panic!("{}: not a GIF: {e}", path.display()));
    let (w, h) = (u32::from(d.width()), u32::from(d.height()));
    let mut canvas = vec![[0u8; 4]; (w * h) as usize];
    let (mut frames, mut delays) = (vec![], vec![]);
    while let Some(f) = d.read_next_frame().unwrap_or_else(|e| panic!("{}: a damaged frame: {e}", path.display())) {
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let i = (y * f.width as usize + x) * 4;
                if f.buffer[i + 3] > 0 {
                    canvas[(f.top as usize + y) * w as usize + f.left as usize + x] =
                        [f.buffer[i], f.buffer[i + 1], f.buffer[i + 2], 255];
                }
            }
        }
        frames.push(canvas.clone());
        delays.push(f.delay);
    }
    (w, h, frames, delays)
}

#[test]
fn render_gif_of_every_example_opens_and_closes_looping_within_two_mib() {
    let dir = tempfile::tempdir().unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/examples");
    let mut names: Vec<String> = std::fs::read_dir(&examples)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(names.len() >= 4, "the examples are found: {names:?}");
    for name in &names {
        let out = dir.path().join(format!("{name}.gif"));
        let t = std::time::Instant::now();
        let o = render_gif(&examples.join(format!("{name}.json")), &out, &["--size", "480x480", "--seconds", "2"]);
        assert!(
            o.status.success(),
            "{name}: render --gif failed: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        let bytes = std::fs::metadata(&out).unwrap().len();
        let (w, h, frames, delays) = gif_frames(&out);
        println!(
            "gif: {name}: {bytes} bytes, {} frames, {w}x{h}, {:.1} s to render",
            frames.len(),
            t.elapsed().as_secs_f64()
        );
        assert_eq!((w, h), (480, 480), "{name}: the size asked for");
        assert_eq!(frames.len(), 50, "{name}: 2 s at 25 frames a second");
        assert!(delays.iter().all(|&d| d == 4), "{name}: 4/100 s a frame: {delays:?}");
        assert!(bytes <= 2 * 1024 * 1024, "{name}: {bytes} bytes, more than the 2 MiB goal");
        let differ =
            |a: &[[u8; 4]], b: &[[u8; 4]]| a.iter().zip(b).filter(|(p, q)| p != q).count() as f64 / a.len() as f64;
        // Closed first, flat (open) in the middle: they differ as a closed and an open card do.
        let open = differ(&frames[0], &frames[25]);
        assert!(
            open > 0.05,
            "{name}: the flat card (frame 25) differs from the closed one in only {:.1}% of the pixels",
            100.0 * open
        );
        // The loop's seam: the last frame is the card at the second frame's angle (one step
        // before closed), so it is drawn the same.
        let seam = differ(&frames[49], &frames[1]);
        assert!(seam < 0.005, "{name}: the last frame is the second one's picture ({:.2}% differs)", 100.0 * seam);
        // It moves every frame (no frozen stretch).
        for k in 1..50 {
            assert!(differ(&frames[k - 1], &frames[k]) > 0.0, "{name}: frame {k} is the same as frame {}", k - 1);
        }
        let colours: std::collections::HashSet<[u8; 4]> = frames[25].iter().copied().collect();
        // The paper is drawn flat (the app's own shader): the background, both sides of the
        // paper and the cut lines.
        assert!(
            colours.len() >= 3,
            "{name}: the open card shows the background and both sides of the paper ({} colours)",
            colours.len()
        );
        let background = frames[25][0];
        let paper = frames[25].iter().filter(|p| **p != background).count() as f64 / frames[25].len() as f64;
        assert!(paper > 0.1, "{name}: the open card covers {:.1}% of the picture", 100.0 * paper);
    }
    // Bad arguments say so before any window opens.
    let o = render_gif(&examples.join("city.json"), &dir.path().join("x.gif"), &["--seconds", "-1"]);
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--seconds"),
        "a negative duration is refused: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = render_gif(&examples.join("city.json"), &dir.path().join("y.gif"), &["--size", "0x480"]);
    assert!(
        !o.status.success() && !dir.path().join("y.gif").exists(),
        "a zero size is refused and writes nothing: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}
