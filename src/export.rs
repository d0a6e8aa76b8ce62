//! Exporters: SVG for cutters and printers (real millimetres, cut / mountain / valley groups),
//! FOLD 1.2 for origami tools (crease pattern plus the folded form at an opening angle).

use crate::folded::{self, Assign};
use crate::geom::FLATTEN_TOL;
use crate::model::{EdgeKind, Model};
use crate::sketch::Sense;
use kurbo::{ParamCurve, PathSeg};
use serde_json::{Value, json};
use std::fmt::Write;

/// Dash patterns (mm): mountain dotted, valley dot-dash, as the seed prescribes. No dash is
/// shorter than the shortest cuttable edge, so a cutter scoring them does not burn them away.
pub const MOUNTAIN_DASH: &str = "1,2";
pub const VALLEY_DASH: &str = "5,2,1,2";

/// A coordinate in mm, rounded to 0.1 µm and written in its shortest form.
fn num(v: f64) -> String {
    let r = (v * 1e4).round() / 1e4;
    if r == 0.0 { "0".into() } else { r.to_string() }
}

fn path_d(seg: &PathSeg) -> String {
    let p0 = seg.start();
    match seg {
        PathSeg::Line(l) => format!("M{} {} L{} {}", num(p0.x), num(p0.y), num(l.p1.x), num(l.p1.y)),
        PathSeg::Quad(q) => format!("M{} {} Q{} {} {} {}", num(p0.x), num(p0.y), num(q.p1.x), num(q.p1.y), num(q.p2.x), num(q.p2.y)),
        PathSeg::Cubic(c) => format!(
            "M{} {} C{} {} {} {} {} {}",
            num(p0.x), num(p0.y), num(c.p1.x), num(c.p1.y), num(c.p2.x), num(c.p2.y), num(c.p3.x), num(c.p3.y)
        ),
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// SVG of the flat pattern. Cuts (with the sheet outline) solid, mountain folds dotted, valley
/// folds dot-dash; curves stay curves.
pub fn svg(m: &Model, title: Option<&str>) -> String {
    let (w, h) = (m.sketch.card.width, m.sketch.card.height);
    let mut groups: [(&str, &str, String); 3] = [
        ("cut", "none", String::new()),
        ("mountain", MOUNTAIN_DASH, String::new()),
        ("valley", VALLEY_DASH, String::new()),
    ];
    for (e, edge) in m.graph.edges.iter().enumerate() {
        let (a, b) = m.sides(e);
        if a.is_none() && b.is_none() {
            continue; // inside a hole: nothing left to cut
        }
        let g = match edge.tag.kind {
            EdgeKind::Border | EdgeKind::Cut => 0,
            EdgeKind::Fold(f) => match (a.is_some() && b.is_some(), m.sketch.folds[f].sense) {
                (false, _) => 0,
                (true, Sense::Mountain) => 1,
                (true, Sense::Valley) => 2,
            },
        };
        let _ = writeln!(groups[g].2, "    <path d=\"{}\"/>", path_d(&edge.seg));
    }
    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" \
         width=\"{}mm\" height=\"{}mm\" viewBox=\"0 0 {} {}\">",
        num(w), num(h), num(w), num(h)
    );
    let _ = writeln!(out, "  <title>{}</title>", xml_escape(title.unwrap_or("Foldlings pop-up card")));
    for (id, dash, body) in &groups {
        let dash_attr = if *dash == "none" { String::new() } else { format!(" stroke-dasharray=\"{dash}\"") };
        let _ = writeln!(
            out,
            "  <g id=\"{id}\" inkscape:groupmode=\"layer\" inkscape:label=\"{id}\" fill=\"none\" stroke=\"#000000\" \
             stroke-width=\"0.25\" stroke-linecap=\"round\"{dash_attr}>"
        );
        out.push_str(body);
        let _ = writeln!(out, "  </g>");
    }
    out.push_str("</svg>\n");
    out
}

/// FOLD 1.2: the crease pattern as the top-level frame and the folded form at `theta` degrees
/// as `file_frames[0]`.
pub fn fold(m: &Model, theta: f64, title: Option<&str>) -> Value {
    let mesh = folded::mesh(m, theta, FLATTEN_TOL);
    let r = |v: f64| (v * 1e6).round() / 1e6;
    let v2: Vec<Value> = mesh.v2.iter().map(|p| json!([r(p.x), r(p.y)])).collect();
    let v3: Vec<Value> = mesh.v3.iter().map(|p| json!([r(p.x), r(p.y), r(p.z)])).collect();
    let ev: Vec<Value> = mesh.edges.iter().map(|e| json!([e.a, e.b])).collect();
    let ea: Vec<&str> = mesh.edges.iter().map(|e| e.assign.letter()).collect();
    let fa: Vec<Value> = mesh.edges.iter().map(|e| json!(r(e.angle))).collect();
    let faces: Vec<Value> = mesh.faces.iter().map(|f| json!(f)).collect();
    let cuts = mesh.edges.iter().any(|e| e.assign == Assign::Cut);
    let mut attrs = vec!["2D"];
    if cuts {
        attrs.push("cuts");
    }
    json!({
        "file_spec": 1.2,
        "file_creator": concat!("Foldlings ", env!("CARGO_PKG_VERSION")),
        "file_title": title.unwrap_or("Foldlings pop-up card"),
        "file_classes": ["singleModel"],
        "frame_title": "crease pattern",
        "frame_classes": ["creasePattern"],
        "frame_attributes": attrs,
        "frame_unit": "mm",
        "vertices_coords": v2,
        "edges_vertices": ev,
        "edges_assignment": ea,
        "edges_foldAngle": fa,
        "faces_vertices": faces,
        "foldlings:openingAngle": theta,
        "file_frames": [{
            "frame_title": format!("folded form at {theta}°"),
            "frame_classes": ["foldedForm"],
            "frame_attributes": ["3D"],
            "frame_parent": 0,
            "frame_inherit": true,
            "frame_unit": "mm",
            "vertices_coords": v3,
        }],
    })
}

/// Write `contents` to `path` atomically: a temporary file beside it, then a rename, so a
/// reader never sees a half-written file.
pub fn write_atomic(path: &std::path::Path, contents: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let name = path.file_name().ok_or_else(|| std::io::Error::other("no file name"))?;
    let tmp = dir.join(format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, FeatureSpec};

    fn model() -> Model {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 130.] });
        Model::solve(&d).unwrap()
    }

    #[test]
    fn svg_has_mm_units_groups_and_patterns() {
        let s = svg(&model(), Some("a <b>"));
        assert!(s.contains("width=\"148mm\" height=\"210mm\" viewBox=\"0 0 148 210\""), "{s}");
        for id in ["cut", "mountain", "valley"] {
            assert!(s.contains(&format!("<g id=\"{id}\"")), "group {id}");
        }
        assert!(s.contains(&format!("stroke-dasharray=\"{MOUNTAIN_DASH}\"")) && s.contains(&format!("stroke-dasharray=\"{VALLEY_DASH}\"")));
        assert!(s.contains("a &lt;b&gt;"), "title escaped");
        let mountain = s.split("<g id=\"mountain\"").nth(1).unwrap().split("</g>").next().unwrap();
        assert_eq!(mountain.matches("<path").count(), 1, "one mountain fold (the middle)");
    }

    #[test]
    fn fold_has_the_spec_fields() {
        let f = fold(&model(), 90.0, None);
        assert_eq!(f["file_spec"], json!(1.2));
        assert_eq!(f["frame_unit"], "mm");
        assert_eq!(f["frame_classes"], json!(["creasePattern"]));
        assert_eq!(f["file_frames"][0]["frame_classes"], json!(["foldedForm"]));
        assert_eq!(f["file_frames"][0]["frame_parent"], 0);
        let n = f["vertices_coords"].as_array().unwrap().len();
        assert_eq!(f["file_frames"][0]["vertices_coords"].as_array().unwrap().len(), n, "3D per vertex");
        assert_eq!(f["edges_vertices"].as_array().unwrap().len(), f["edges_assignment"].as_array().unwrap().len());
        assert_eq!(f["faces_vertices"].as_array().unwrap().len(), 4);
    }

    #[test]
    fn atomic_write_replaces_whole_files() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.svg");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary left behind");
        assert!(write_atomic(&dir.path().join("missing/x.svg"), b"x").is_err(), "missing folder is an error");
    }
}
