//! Printable PDF at 1:1 for cutting by hand: the pattern centred on A4 or US Letter with a 50 mm
//! scale bar and a legend of the line patterns, then a folding guide: a 3D picture of the card
//! open at 90° and the order of folds. Vector only (pdf-writer), Helvetica from the base fonts.

use crate::{MOUNTAIN_DASH, VALLEY_DASH};
use foldlings_core::folded;
use foldlings_core::model::{EdgeKind, Model, kind_name};
use foldlings_core::sketch::Sense;
use kurbo::{ParamCurve, PathSeg};
use pdf_writer::{Content, Finish, Name, Pdf, Rect, Ref, Str};

/// Paper sizes (mm).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Paper {
    A4,
    Letter,
}

impl Paper {
    pub fn parse(s: &str) -> Option<Paper> {
        match s.to_ascii_lowercase().as_str() {
            "a4" => Some(Paper::A4),
            "letter" | "us-letter" => Some(Paper::Letter),
            _ => None,
        }
    }

    /// Width and height in mm.
    pub fn size(self) -> (f64, f64) {
        match self {
            Paper::A4 => (210.0, 297.0),
            Paper::Letter => (215.9, 279.4),
        }
    }
}

/// Points per millimetre.
const PT: f64 = 72.0 / 25.4;
/// Paper margin and the room kept under the pattern for the scale bar and legend (mm).
const MARGIN: f64 = 10.0;
const BELOW: f64 = 28.0;

fn dashes(s: &str) -> Vec<f32> {
    s.split(',').filter_map(|v| v.trim().parse::<f32>().ok()).collect()
}

/// Text at a point given in mm from the top-left of the page.
fn text(c: &mut Content, page_h: f64, x: f64, y: f64, size: f32, s: &str) {
    // The base fonts' standard encoding covers ASCII; anything else becomes '?'.
    let ascii: Vec<u8> = s.bytes().map(|b| if b.is_ascii() && b >= 32 { b } else { b'?' }).collect();
    c.begin_text();
    c.set_font(Name(b"F1"), size);
    c.next_line((x * PT) as f32, ((page_h - y) * PT) as f32);
    c.show(Str(&ascii));
    c.end_text();
}

/// Draw a segment (sheet mm, under a transform that maps mm to the page).
fn draw(c: &mut Content, seg: &PathSeg, ox: f64, oy: f64) {
    let p = |q: kurbo::Point| ((q.x + ox) as f32, (q.y + oy) as f32);
    let (x0, y0) = p(seg.start());
    c.move_to(x0, y0);
    match seg {
        PathSeg::Line(l) => {
            let (x, y) = p(l.p1);
            c.line_to(x, y);
        }
        PathSeg::Quad(q) => {
            let cu = q.raise();
            let ((a, b), (cc, d), (e, f)) = (p(cu.p1), p(cu.p2), p(cu.p3));
            c.cubic_to(a, b, cc, d, e, f);
        }
        PathSeg::Cubic(cu) => {
            let ((a, b), (cc, d), (e, f)) = (p(cu.p1), p(cu.p2), p(cu.p3));
            c.cubic_to(a, b, cc, d, e, f);
        }
    }
    c.stroke();
}

/// Why [`printable`] refused: the card (width, height in mm) does not fit on the paper at 1:1
/// with its scale bar and legend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TooBig {
    pub card: (f64, f64),
    pub paper: Paper,
}

impl std::fmt::Display for TooBig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let ((w, h), (pw, ph)) = (self.card, self.paper.size());
        write!(
            f,
            "the {w} × {h} mm card does not fit on {} ({pw} × {ph} mm) at 1:1 with its scale bar; \
             print the SVG on a larger sheet",
            if self.paper == Paper::A4 { "A4" } else { "US Letter" }
        )
    }
}

impl std::error::Error for TooBig {}

/// The printable PDF of a solved design.
pub fn printable(m: &Model, title: Option<&str>, paper: Paper) -> Result<Vec<u8>, TooBig> {
    let (pw, ph) = paper.size();
    let (w, h) = (m.sketch.card.width, m.sketch.card.height);
    if w > pw - 2.0 * MARGIN || h > ph - 2.0 * MARGIN - BELOW - 8.0 {
        return Err(TooBig { card: (w, h), paper });
    }
    let (ox, oy) = ((pw - w) / 2.0, MARGIN + 8.0);
    let mm = [PT as f32, 0.0, 0.0, -(PT as f32), 0.0, (ph * PT) as f32];

    // Page 1: the pattern, scale bar and legend.
    let mut c = Content::new();
    text(&mut c, ph, MARGIN, MARGIN + 4.0, 12.0, title.unwrap_or("Foldlings pop-up card"));
    c.save_state();
    c.transform(mm);
    c.set_line_width(0.25);
    for (e, edge) in m.graph.edges.iter().enumerate() {
        let (a, b) = m.sides(e);
        if a.is_none() && b.is_none() {
            continue;
        }
        let dash = match edge.tag.kind {
            EdgeKind::Fold(f) if a.is_some() && b.is_some() => match m.sketch.folds[f].sense {
                Sense::Mountain => dashes(MOUNTAIN_DASH),
                Sense::Valley => dashes(VALLEY_DASH),
            },
            _ => vec![],
        };
        c.set_dash_pattern(dash, 0.0);
        draw(&mut c, &edge.seg, ox, oy);
    }
    // Scale bar: 50 mm with a tick every 10 mm.
    let (sx, sy) = (ox, oy + h + 8.0);
    c.set_dash_pattern(Vec::<f32>::new(), 0.0);
    c.set_line_width(0.3);
    c.move_to(sx as f32, sy as f32);
    c.line_to((sx + 50.0) as f32, sy as f32);
    c.stroke();
    for k in 0..=5 {
        let x = (sx + 10.0 * k as f64) as f32;
        c.move_to(x, sy as f32);
        c.line_to(x, (sy - if k % 5 == 0 { 3.0 } else { 1.5 }) as f32);
        c.stroke();
    }
    // Legend samples.
    let ly = sy + 8.0;
    for (i, dash) in [vec![], dashes(MOUNTAIN_DASH), dashes(VALLEY_DASH)].into_iter().enumerate() {
        let y = (ly + 6.0 * i as f64) as f32;
        c.set_dash_pattern(dash, 0.0);
        c.move_to(sx as f32, y);
        c.line_to((sx + 20.0) as f32, y);
        c.stroke();
    }
    c.restore_state();
    text(&mut c, ph, sx + 53.0, sy + 1.0, 8.0, "50 mm (check this before cutting: printed at 1:1)");
    for (i, label) in
        ["cut (solid)", "mountain fold (dotted): folds away from you", "valley fold (dot-dash): folds toward you"]
            .iter()
            .enumerate()
    {
        text(&mut c, ph, sx + 23.0, ly + 6.0 * i as f64 + 1.0, 8.0, label);
    }
    let page1 = c.finish();

    // Page 2: folding guide.
    let mut c = Content::new();
    text(&mut c, ph, MARGIN, MARGIN + 4.0, 12.0, "Folding guide");
    let mesh = folded::mesh(m, 90.0, foldlings_core::geom::FLATTEN_TOL);
    // Oblique view from the front, above and to the right: nearer points lower and to the left.
    let proj = |v: glam::DVec3| (v.x - 0.45 * v.z, -(v.y - 0.3 * v.z));
    let pts: Vec<(f64, f64)> = mesh.v3.iter().map(|&v| proj(v)).collect();
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for &(x, y) in &pts {
        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
    }
    let box_w = pw - 2.0 * MARGIN;
    let box_h = 0.45 * ph;
    // A drawing narrower than this (mm) is scaled as if this wide: keeps the scale finite.
    const MIN_SPAN: f64 = 1e-9;
    let s = (box_w / (x1 - x0).max(MIN_SPAN)).min(box_h / (y1 - y0).max(MIN_SPAN));
    let place = |(x, y): (f64, f64)| (MARGIN + (x - x0) * s, MARGIN + 10.0 + (y - y0) * s);
    // Far faces first.
    let mut order: Vec<usize> = (0..mesh.faces.len()).collect();
    let depth = |f: usize| mesh.faces[f].iter().map(|&v| mesh.v3[v].z).sum::<f64>() / mesh.faces[f].len() as f64;
    order.sort_by(|&a, &b| depth(a).total_cmp(&depth(b)));
    c.save_state();
    c.transform(mm);
    c.set_line_width(0.2);
    for f in order {
        let ring = &mesh.faces[f];
        let n = mesh.v3.get(ring[0]).map(|_| {
            let p = |i: usize| mesh.v3[ring[i]];
            (p(1) - p(0)).cross(p(ring.len() - 1) - p(0)).normalize_or_zero()
        });
        let vertical = n.is_some_and(|n| n.y.abs() < 0.5);
        if vertical {
            c.set_fill_rgb(0.80, 0.86, 0.95);
        } else {
            c.set_fill_rgb(0.98, 0.88, 0.74);
        }
        for (k, &v) in ring.iter().enumerate() {
            let (x, y) = place(pts[v]);
            if k == 0 {
                c.move_to(x as f32, y as f32);
            } else {
                c.line_to(x as f32, y as f32);
            }
        }
        c.close_path();
        c.fill_nonzero();
    }
    // Outlines from the mesh's edges (a plane with holes is a keyhole face, whose bridge is no
    // edge of the paper and is not drawn).
    for e in &mesh.edges {
        let ((ax, ay), (bx, by)) = (place(pts[e.a]), place(pts[e.b]));
        c.move_to(ax as f32, ay as f32);
        c.line_to(bx as f32, by as f32);
        c.stroke();
    }
    c.restore_state();
    let mut steps = vec![
        "1. Cut every solid line (a craft knife on a cutting mat; keep the card flat).".to_string(),
        "2. Score every fold line lightly, so the paper bends cleanly.".to_string(),
        "3. Fold the card in half along its centre valley fold, design side inside.".to_string(),
    ];
    let mut feats: Vec<_> = m.features().iter().filter(|f| !f.hole).collect();
    feats.sort_by_key(|f| (f.depth, f.index));
    for f in feats {
        let (d, o) = m.origin.get(f.index).copied().unwrap_or((f.index, false));
        steps.push(format!(
            "{}. Feature {d}{} ({}): push it out along its folds, mountains away from you and valleys toward you.",
            steps.len() + 1,
            if o { " (mirror twin)" } else { "" },
            kind_name(f)
        ));
    }
    steps.push(format!("{}. Open and close the card a few times to set the creases.", steps.len() + 1));
    let mut y = MARGIN + 18.0 + box_h;
    for line in &steps {
        text(&mut c, ph, MARGIN, y, 9.0, line);
        y += 5.5;
        if y > ph - MARGIN {
            break;
        }
    }
    let page2 = c.finish();

    let mut pdf = Pdf::new();
    let (catalog, tree, font) = (Ref::new(1), Ref::new(2), Ref::new(3));
    let pages = [(Ref::new(4), Ref::new(5), page1), (Ref::new(6), Ref::new(7), page2)];
    pdf.catalog(catalog).pages(tree);
    pdf.pages(tree).kids(pages.iter().map(|p| p.0)).count(pages.len() as i32);
    for (page_id, content_id, _) in &pages {
        let mut page = pdf.page(*page_id);
        page.media_box(Rect::new(0.0, 0.0, (pw * PT) as f32, (ph * PT) as f32));
        page.parent(tree);
        page.contents(*content_id);
        page.resources().fonts().pair(Name(b"F1"), font);
        page.finish();
    }
    pdf.type1_font(font).base_font(Name(b"Helvetica"));
    for (_, content_id, content) in &pages {
        pdf.stream(*content_id, content);
    }
    Ok(pdf.finish())
}

#[cfg(test)]
mod tests {
    use super::*;
    use foldlings_core::design::{Design, FeatureSpec};

    fn model() -> Model {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 125.] });
        d.features.push(FeatureSpec::Box { from: [10., 10.], to: [30., 30.] });
        Model::solve(&d).unwrap()
    }

    #[test]
    fn a4_and_letter_pdfs_have_two_pages_the_legend_and_the_steps() {
        for (paper, media) in [(Paper::A4, "595.27"), (Paper::Letter, "612")] {
            let bytes = printable(&model(), Some("Test card"), paper).expect("an A5 card fits");
            let s = String::from_utf8_lossy(&bytes);
            assert!(s.starts_with("%PDF-"), "{paper:?}: a PDF");
            assert!(s.contains("/Count 2"), "{paper:?}: two pages");
            assert!(s.contains(&format!("/MediaBox [0 0 {media}")), "{paper:?}: page size");
            for want in [
                "(Test card) Tj",
                "(50 mm",
                "(mountain fold",
                "(valley fold",
                "(Folding guide) Tj",
                "Feature 0 (box)",
                "/Helvetica",
            ] {
                assert!(s.contains(want), "{paper:?}: has {want:?}");
            }
            assert!(!s.contains("Feature 1 (box)"), "holes are not folding steps");
            // 1:1: the transform maps one mm to 72/25.4 pt.
            assert!(s.contains("2.83464"), "{paper:?}: drawn in millimetres at 1:1");
        }
    }

    #[test]
    fn a_card_too_big_for_the_paper_is_refused() {
        let m = Model::solve(&Design::new(200.0, 280.0)).unwrap();
        let e = printable(&m, None, Paper::A4).unwrap_err();
        assert_eq!(e, TooBig { card: (200.0, 280.0), paper: Paper::A4 });
        assert!(e.to_string().contains("does not fit on A4"), "{e}");
        assert_eq!(Paper::parse("Letter"), Some(Paper::Letter));
        assert_eq!(Paper::parse("a3"), None);
    }
}
