//! A digest of every export of the benchmark designs and the bundled examples, to show that a
//! change meant only to make solving faster changes no output: run it before and after, and
//! compare. `cargo run --release --no-default-features --example digest`. "files" covers the
//! SVG (every flavour, the scale bar, a sheet of two), the FOLD at 0, 45, 90, 135 and 180°, and the collision sweep (or the refusal); "edges"
//! the planar graph's edges written in full precision.
use std::hash::{Hash, Hasher};

fn main() {
    let mut designs: Vec<(String, foldlings_core::Design)> = vec![];
    for n in [1, 10, 100, 1000] {
        designs.push((format!("side_by_side {n}"), foldlings_core::testing::side_by_side(n)));
        designs.push((format!("nested {n}"), foldlings_core::testing::nested(n)));
        designs.push((format!("mixed {n}"), foldlings_core::testing::mixed(n)));
    }
    for f in ["city", "garden", "towers"] {
        let path = format!("{}/assets/examples/{f}.json", env!("CARGO_MANIFEST_DIR"));
        match std::fs::read_to_string(&path)
            .map_err(|e| e.to_string())
            .and_then(|t| foldlings_core::Design::from_json(&t).map_err(|e| e.to_string()))
        {
            Ok(d) => designs.push((f.into(), d)),
            Err(e) => eprintln!("{path}: {e}"),
        }
    }
    for (name, d) in designs {
        let mut files = std::collections::hash_map::DefaultHasher::new();
        let mut edges = std::collections::hash_map::DefaultHasher::new();
        match foldlings_core::Model::solve(&d) {
            Ok(m) => {
                foldlings_export::svg(&m, None).hash(&mut files);
                for a in [0.0, 45.0, 90.0, 135.0, 180.0] {
                    foldlings_export::fold_text(&m, a, None).hash(&mut files);
                }
                format!("{:?}", foldlings_core::collision::sweep(&m)).hash(&mut files);
                // The cutter flavours, the print flavour's scale bar, and a sheet of two copies. An
                // error is hashed as its words (`Err("…")`), as when errors were text.
                let words = |r: Result<String, foldlings_export::SvgError>| r.map_err(|e| e.to_string());
                for flavor in foldlings_export::Flavor::ALL {
                    format!("{:?}", words(foldlings_export::svg_flavored(&m, Some(name.as_str()), flavor, false)))
                        .hash(&mut files);
                    format!(
                        "{:?}",
                        words(foldlings_export::svg_sheet(&[(&m, None), (&m, Some("two"))], (600.0, 400.0), flavor))
                    )
                    .hash(&mut files);
                }
                format!("{:?}", words(foldlings_export::svg_flavored(&m, None, foldlings_export::Flavor::Print, true)))
                    .hash(&mut files);
                for e in &m.graph.edges {
                    format!("{:?}", e.seg).hash(&mut edges);
                }
            }
            Err(e) => format!("{e:?}").hash(&mut files),
        }
        println!("{name:>18} files {:016x} edges {:016x}", files.finish(), edges.finish());
    }
}
