//! DXF for cutter software (Silhouette Studio's basic edition, LightBurn, RDWorks, laser
//! bureaus, CAD): the flat pattern as AutoCAD R12 (`AC1009`) text, the oldest and most widely
//! read DXF, written by hand (LINE and POLYLINE entities, a LAYER and an LTYPE table: about
//! 200 lines here, where the `dxf` crate would add its dependencies to every build).
//!
//! - **Units**: millimetres, `$INSUNITS` 4 (and `$MEASUREMENT` 1, metric).
//! - **Axes**: DXF is y up; a design point `(x, y)` (y down, origin top-left) is written
//!   `(x, H − y)`, as the FOLD crease pattern is, so the sheet spans `(0, 0)`–`(W, H)` upright.
//! - **Layers** ([`LAYERS`]): `CUT` colour 1 (red), `MOUNTAIN` colour 5 (blue), `VALLEY` colour 4
//!   (cyan): red cuts and blue scores are the laser convention, and mountain and valley are the
//!   two blues of the laser SVG (`#0000FF`, `#00A0FF`; cyan is the nearest of the seven
//!   standard colours every program maps the same way). Each entity also carries its layer's
//!   colour, for programs that sort by colour and ignore layers (Silhouette Studio).
//! - **Lines**: cuts (with the sheet's outline) are chained into polylines through the points
//!   where exactly two cuts meet, so every closed cut (a hole, the outline) is one closed
//!   POLYLINE, cut in one pass; straight open pieces are LINEs. Curves are flattened within
//!   [`foldlings_core::geom::FLATTEN_TOL`] (0.05 mm, the FOLD file's points), finer than every profile's
//!   kerf. Folds are solid for [`Flavor::Print`]; for the laser and plotter flavours each fold is
//!   perforated as the cutter SVG draws it ([`fabrication::perforation`]: the profile's dashes,
//!   stopped short of the cuts), every dash its own LINE, since cutter software does not
//!   perforate by DXF linetypes.

use crate::{Flavor, write_num};
use foldlings_core::fabrication::{self, Line};
use foldlings_core::geom::FLATTEN_TOL;
use foldlings_core::model::Model;
use foldlings_core::sketch::Sense;
use kurbo::{PathSeg, Point};

/// The layers: name and AutoCAD colour index (ACI).
pub const LAYERS: [(&str, u8); 3] = [("CUT", 1), ("MOUNTAIN", 5), ("VALLEY", 4)];

/// DXF group-code text: each pair a code (right-aligned in three columns, as AutoCAD writes it)
/// and a value, lines ended by CR LF.
struct Dxf {
    out: String,
    height: f64,
}

impl Dxf {
    fn pair(&mut self, code: u16, value: &str) {
        use std::fmt::Write;
        let _ = write!(self.out, "{code:>3}\r\n{value}\r\n");
    }

    fn num(&mut self, code: u16, v: f64) {
        use std::fmt::Write;
        let _ = write!(self.out, "{code:>3}\r\n");
        write_num(&mut self.out, v);
        self.out.push_str("\r\n");
    }

    /// A point of the design (y down), written y up.
    fn point(&mut self, code: u16, p: Point) {
        self.num(code, p.x);
        self.num(code + 10, self.height - p.y);
        self.num(code + 20, 0.0);
    }

    fn entity(&mut self, kind: &str, layer: usize) {
        self.pair(0, kind);
        self.pair(8, LAYERS[layer].0);
        self.pair(62, &LAYERS[layer].1.to_string());
    }

    /// A LINE for two points, else a POLYLINE (closed: the last point joins the first).
    fn polyline(&mut self, layer: usize, pts: &[Point], closed: bool) {
        if pts.len() == 2 && !closed {
            self.entity("LINE", layer);
            self.point(10, pts[0]);
            self.point(11, pts[1]);
            return;
        }
        self.entity("POLYLINE", layer);
        self.pair(66, "1");
        self.point(10, Point::ZERO);
        self.pair(70, if closed { "1" } else { "0" });
        for &p in pts {
            self.pair(0, "VERTEX");
            self.pair(8, LAYERS[layer].0);
            self.point(10, p);
        }
        self.pair(0, "SEQEND");
        self.pair(8, LAYERS[layer].0);
    }
}

/// The flat pattern as DXF R12 text in millimetres, folds as `flavor` makes them (see the
/// module's documentation).
pub fn dxf(m: &Model, flavor: Flavor) -> String {
    let (w, h) = (m.sketch.card.width, m.sketch.card.height);
    let mut d = Dxf { out: String::with_capacity(64 * m.graph.edges.len() + 2048), height: h };
    d.pair(0, "SECTION");
    d.pair(2, "HEADER");
    d.pair(9, "$ACADVER");
    d.pair(1, "AC1009");
    d.pair(9, "$INSUNITS");
    d.pair(70, "4");
    d.pair(9, "$MEASUREMENT");
    d.pair(70, "1");
    d.pair(9, "$EXTMIN");
    d.point(10, Point::new(0.0, h));
    d.pair(9, "$EXTMAX");
    d.point(10, Point::new(w, 0.0));
    d.pair(9, "$LIMMIN");
    d.num(10, 0.0);
    d.num(20, 0.0);
    d.pair(9, "$LIMMAX");
    d.num(10, w);
    d.num(20, h);
    d.pair(0, "ENDSEC");
    d.pair(0, "SECTION");
    d.pair(2, "TABLES");
    d.pair(0, "TABLE");
    d.pair(2, "LTYPE");
    d.pair(70, "1");
    d.pair(0, "LTYPE");
    d.pair(2, "CONTINUOUS");
    d.pair(70, "0");
    d.pair(3, "Solid line");
    d.pair(72, "65");
    d.pair(73, "0");
    d.num(40, 0.0);
    d.pair(0, "ENDTAB");
    d.pair(0, "TABLE");
    d.pair(2, "LAYER");
    d.pair(70, &LAYERS.len().to_string());
    for (name, colour) in LAYERS {
        d.pair(0, "LAYER");
        d.pair(2, name);
        d.pair(70, "0");
        d.pair(62, &colour.to_string());
        d.pair(6, "CONTINUOUS");
    }
    d.pair(0, "ENDTAB");
    d.pair(0, "ENDSEC");
    d.pair(0, "SECTION");
    d.pair(2, "ENTITIES");
    for (pts, closed) in cut_chains(m) {
        d.polyline(0, &pts, closed);
    }
    let profile = flavor.profile();
    for e in 0..m.graph.edges.len() {
        let (layer, sense) = match fabrication::line_of(m, e) {
            Some(Line::Mountain) => (1, Sense::Mountain),
            Some(Line::Valley) => (2, Sense::Valley),
            _ => continue,
        };
        match profile {
            None => d.polyline(layer, m.graph.half_points(2 * e), false),
            Some(p) => {
                for dash in fabrication::perforation(m, e, p, sense) {
                    d.polyline(layer, &flat(&dash), false);
                }
            }
        }
    }
    d.pair(0, "ENDSEC");
    d.pair(0, "EOF");
    d.out
}

fn flat(seg: &PathSeg) -> Vec<Point> {
    foldlings_core::geom::flatten(seg, FLATTEN_TOL)
}

/// The cut lines (edges made as [`Line::Cut`], the sheet's outline included) joined into
/// chains through the vertices where exactly two of them meet: open chains from junction to
/// junction (or a free end), then closed loops. Points flattened within `FLATTEN_TOL`.
fn cut_chains(m: &Model) -> Vec<(Vec<Point>, bool)> {
    let g = &m.graph;
    let is_cut: Vec<bool> = (0..g.edges.len()).map(|e| fabrication::line_of(m, e) == Some(Line::Cut)).collect();
    // The cut half-edges leaving each vertex.
    let mut out_halves: Vec<Vec<usize>> = vec![vec![]; g.vertices.len()];
    for (e, edge) in g.edges.iter().enumerate() {
        if is_cut[e] {
            out_halves[edge.u].push(2 * e);
            out_halves[edge.v].push(2 * e + 1);
        }
    }
    let origin = |h: usize| if h.is_multiple_of(2) { g.edges[h / 2].u } else { g.edges[h / 2].v };
    let target = |h: usize| origin(h ^ 1);
    let mut used = vec![false; g.edges.len()];
    let mut chains = vec![];
    // From `h` on, through vertices of two cuts, until a junction, a free end or `h` again.
    let walk = |start: usize, used: &mut Vec<bool>| -> (Vec<Point>, bool) {
        let mut pts: Vec<Point> = vec![];
        let mut h = start;
        loop {
            used[h / 2] = true;
            let f = g.half_points(h);
            pts.extend_from_slice(if pts.is_empty() { f } else { &f[1..] });
            let v = target(h);
            if out_halves[v].len() != 2 {
                return (pts, false);
            }
            // The other cut leaving `v` (not `h` back; a loop of one edge comes back as itself).
            let next = if out_halves[v][0] == h ^ 1 { out_halves[v][1] } else { out_halves[v][0] };
            if next == start {
                pts.pop();
                return (pts, true);
            }
            if used[next / 2] {
                return (pts, false);
            }
            h = next;
        }
    };
    for halves in &out_halves {
        if halves.len() == 2 {
            continue;
        }
        for &h in halves {
            if !used[h / 2] {
                chains.push(walk(h, &mut used));
            }
        }
    }
    for e in 0..g.edges.len() {
        if is_cut[e] && !used[e] {
            chains.push(walk(2 * e, &mut used));
        }
    }
    chains
}

#[cfg(test)]
mod tests {
    use super::*;
    use foldlings_core::design::{Design, FeatureSpec};

    fn model(boxes: &[([f64; 2], [f64; 2])]) -> Model {
        let mut d = Design::new(148.0, 210.0);
        for (a, b) in boxes {
            d.features.push(FeatureSpec::Box { from: *a, to: *b });
        }
        Model::solve(&d).expect("the test design folds")
    }

    /// Every entity: (layer, kind, points, closed), read back from the group codes.
    fn entities(text: &str) -> Vec<(String, String, Vec<(f64, f64)>, bool)> {
        let lines: Vec<&str> = text.split("\r\n").collect();
        let pairs: Vec<(&str, &str)> = lines.chunks(2).filter(|c| c.len() == 2).map(|c| (c[0].trim(), c[1])).collect();
        let start = pairs.iter().position(|p| *p == ("2", "ENTITIES")).expect("an ENTITIES section");
        let mut out: Vec<(String, String, Vec<(f64, f64)>, bool)> = vec![];
        let (mut x, mut collect, mut header) = (0.0, false, false);
        for &(code, value) in &pairs[start + 1..] {
            match (code, value) {
                ("0", "LINE" | "POLYLINE") => {
                    out.push((String::new(), value.into(), vec![], false));
                    (collect, header) = (value == "LINE", true);
                }
                ("0", "VERTEX") => (collect, header) = (true, false),
                ("0", _) => (collect, header) = (false, false),
                ("8", _) if header => out.last_mut().unwrap().0 = value.into(),
                ("70", _) if header => out.last_mut().unwrap().3 = value == "1",
                ("10" | "11", _) => x = value.parse().expect("a number"),
                ("20" | "21", _) if collect => out.last_mut().unwrap().2.push((x, value.parse().expect("a number"))),
                _ => {}
            }
        }
        out
    }

    #[test]
    fn header_units_layers_and_the_sheet_outline_as_one_closed_loop() {
        let m = model(&[]);
        let t = dxf(&m, Flavor::Print);
        assert!(
            t.starts_with("  0\r\nSECTION\r\n  2\r\nHEADER\r\n  9\r\n$ACADVER\r\n  1\r\nAC1009\r\n"),
            "R12 header: {}",
            &t[..80]
        );
        assert!(t.contains("  9\r\n$INSUNITS\r\n 70\r\n4\r\n"), "millimetres");
        assert!(t.ends_with("  0\r\nENDSEC\r\n  0\r\nEOF\r\n"), "ends with EOF");
        for (name, colour) in LAYERS {
            assert!(
                t.contains(&format!("  0\r\nLAYER\r\n  2\r\n{name}\r\n 70\r\n0\r\n 62\r\n{colour}\r\n")),
                "layer {name} colour {colour}"
            );
        }
        let es = entities(&t);
        let cuts: Vec<_> = es.iter().filter(|e| e.0 == "CUT").collect();
        assert_eq!(cuts.len(), 1, "the outline is one entity: {es:?}");
        assert!(cuts[0].3 && cuts[0].1 == "POLYLINE", "a closed polyline: {:?}", cuts[0]);
        let mut corners = cuts[0].2.clone();
        corners.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let want = vec![(0.0, 0.0), (0.0, 105.0), (0.0, 210.0), (148.0, 0.0), (148.0, 105.0), (148.0, 210.0)];
        assert_eq!(corners, want, "the four corners and the master fold's ends, through which the outline runs");
        let folds: Vec<_> = es.iter().filter(|e| e.0 != "CUT").collect();
        assert_eq!(folds.len(), 1, "the master fold: {folds:?}");
        assert_eq!(
            (folds[0].0.as_str(), folds[0].2.clone()),
            ("VALLEY", vec![(0.0, 105.0), (148.0, 105.0)]),
            "a valley across the middle"
        );
    }

    #[test]
    fn box_cuts_are_open_chains_and_laser_folds_are_the_svg_dashes() {
        // A box 80..120 (asymmetric about the fold at 105): y up puts its top cut end at 130.
        let m = model(&[([44., 80.], [104., 120.])]);
        let es = entities(&dxf(&m, Flavor::Print));
        let sides: Vec<_> = es.iter().filter(|e| e.0 == "CUT" && !e.3).collect();
        assert_eq!(sides.len(), 2, "two side cuts, each one chain through the master fold: {es:?}");
        for s in &sides {
            let ys: Vec<f64> = s.2.iter().map(|p| p.1).collect();
            assert_eq!(
                (ys.first().unwrap().max(*ys.last().unwrap()), ys.first().unwrap().min(*ys.last().unwrap())),
                (130.0, 90.0),
                "from y 130 down to 90: {s:?}"
            );
        }
        let laser = fabrication::profile("laser").unwrap();
        let t = dxf(&m, Flavor::Laser);
        let es = entities(&t);
        let (mut want, mut count) = ([0.0; 2], [0usize; 2]);
        for e in 0..m.graph.edges.len() {
            let k = match fabrication::line_of(&m, e) {
                Some(Line::Mountain) => 0,
                Some(Line::Valley) => 1,
                _ => continue,
            };
            let piece = fabrication::fold_piece(&m, e, laser);
            let sense = if k == 0 { Sense::Mountain } else { Sense::Valley };
            let (dashes, _) = fabrication::drawn(
                &fabrication::fold_dash_array(fabrication::length(&piece), laser, sense),
                fabrication::length(&piece),
            );
            want[k] += dashes.iter().sum::<f64>();
            count[k] += dashes.len();
        }
        for (k, layer) in ["MOUNTAIN", "VALLEY"].into_iter().enumerate() {
            let dashes: Vec<_> = es.iter().filter(|e| e.0 == layer).collect();
            let total: f64 = dashes.iter().map(|e| (e.2[1].0 - e.2[0].0).hypot(e.2[1].1 - e.2[0].1)).sum();
            assert_eq!(dashes.len(), count[k], "{layer}: one LINE per dash");
            assert!((total - want[k]).abs() < 1e-3, "{layer}: {total} mm of dashes, the SVG draws {}", want[k]);
            assert!(dashes.iter().all(|e| e.1 == "LINE" && e.2.len() == 2), "{layer}: straight dashes");
        }
        assert!(count[0] > 3 && count[1] > 3, "the folds are perforated: {count:?}");
    }
}
