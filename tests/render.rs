//! Every SVG flavour of the built-in examples, rendered by a real SVG renderer (resvg, the
//! renderer of Inkscape-free pipelines and many cutter front ends): the picture is not blank,
//! every cut the FOLD file holds is drawn where the FOLD file puts it, and nothing is drawn
//! far from every line of the FOLD file.

use std::path::Path;
use std::process::Command;

/// Pixels per millimetre of the rendered picture.
const PX_PER_MM: f64 = 4.0;

fn export(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_foldlings")).args(args).output().expect("the binary runs");
    assert!(o.status.success(), "export {args:?}: {}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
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
    let tree = resvg::usvg::Tree::from_data(&data, &resvg::usvg::Options::default(), &resvg::usvg::Resolvers::default())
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
            assert!(missing.is_empty(), "{name} {flavor}: {} of {samples} points on the FOLD file's cuts are blank: {:?}", missing.len(), &missing[..missing.len().min(5)]);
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
            assert!(stray.is_empty(), "{name} {flavor}: {} of {clear} points far from every line are drawn: {:?}", stray.len(), &stray[..stray.len().min(5)]);
        }
    }
}
