//! Exporters: SVG for cutters and printers (real millimetres, cut / mountain / valley groups),
//! FOLD 1.2 for origami tools (crease pattern plus the folded form at an opening angle), and in
//! [`pdf`] printable sheets, in [`dxf`] DXF for cutter software, and in [`tickets`] the kiosk's
//! export folder (tickets, safe names, the queue, the operator's settings). Everything here reads a
//! solved `foldlings_core::model::Model`; nothing here solves.

pub mod dxf;
pub mod pdf;
pub mod tickets;

use foldlings_core::design::DesignProfile;
use foldlings_core::fabrication::{self, Line, Profile, ProfileName};
use foldlings_core::folded::{self, Assign};
use foldlings_core::geom::FLATTEN_TOL;
use foldlings_core::model::{EdgeKind, Model};
use foldlings_core::sketch::Sense;
use kurbo::PathSeg;
use serde_json::Value;
use std::fmt::Write;

/// Dash patterns (mm): mountain dotted, valley dot-dash, as the seed prescribes. No dash is
/// shorter than the shortest cuttable edge, so a cutter scoring them does not burn them away.
pub const MOUNTAIN_DASH: &str = "1,2";
pub const VALLEY_DASH: &str = "5,2,1,2";

/// A coordinate in mm, rounded to 0.1 µm and written in its shortest form.
pub(crate) fn num(v: f64) -> String {
    let mut out = String::new();
    write_num(&mut out, v);
    out
}

/// [`num`] appended to `out`, without going through float formatting: `v` rounded to 0.1 µm is
/// an integer number `k` of 0.1 µm, and below 10⁹ mm (where doubles are spaced far closer than
/// 0.1 µm) the shortest decimal of `k / 10⁴` is `k` written with four decimals, trailing zeros
/// dropped. Larger or non-finite values take the general path.
pub(crate) fn write_num(out: &mut String, v: f64) {
    let k = (v * 1e4).round();
    if k == 0.0 {
        out.push('0');
        return;
    }
    if !(k.abs() < 1e13) {
        let _ = write!(out, "{}", k / 1e4);
        return;
    }
    let k = k as i64;
    if k < 0 {
        out.push('-');
    }
    let mut buf = [0u8; 32];
    out.push_str(std::str::from_utf8(decimal(&mut buf, k.unsigned_abs(), 4, false)).unwrap_or("0"));
}

/// `m / 10^places` in decimal, at the end of `buf`: the whole part, then a point and the
/// decimals without their trailing zeros. With no decimals left that is the whole part alone,
/// or with `point_zero` the whole part and ".0" (as serde_json writes a whole number).
fn decimal(buf: &mut [u8; 32], m: u64, places: u32, point_zero: bool) -> &[u8] {
    let scale = 10u64.pow(places);
    let (int, frac) = (m / scale, m % scale);
    let (mut point, mut end) = (buf.len(), buf.len());
    if frac != 0 || point_zero {
        // The decimals with their leading zeros: those of `frac + scale` but its leading 1.
        let first = digits(buf, frac + scale) + 1;
        while end > first + 1 && buf[end - 1] == b'0' {
            end -= 1;
        }
        point = first - 1;
        buf[point] = b'.';
    }
    let start = digits(&mut buf[..point], int);
    &buf[start..end]
}

/// An SVG path's `d` for one segment.
fn path_d(seg: &PathSeg) -> String {
    let mut out = String::with_capacity(64);
    let pts: &[kurbo::Point] = &match seg {
        PathSeg::Line(l) => [l.p0, l.p1, l.p1, l.p1],
        PathSeg::Quad(q) => [q.p0, q.p1, q.p2, q.p2],
        PathSeg::Cubic(c) => [c.p0, c.p1, c.p2, c.p3],
    };
    let (letter, n) = match seg {
        PathSeg::Line(_) => ('L', 2),
        PathSeg::Quad(_) => ('Q', 3),
        PathSeg::Cubic(_) => ('C', 4),
    };
    for (i, p) in pts[..n].iter().enumerate() {
        out.push(match i {
            0 => 'M',
            1 => letter,
            _ => ' ',
        });
        write_num(&mut out, p.x);
        out.push(' ');
        write_num(&mut out, p.y);
        if i == 0 {
            out.push(' ');
        }
    }
    out
}

/// One layer of an SVG export: an Inkscape layer (a top-level group whose `id` and label are
/// the layer's name), its style attributes, and its elements, written one per line.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    pub id: &'static str,
    /// Attributes after the label, each with its leading space (` fill="none" …`).
    pub style: String,
    /// The elements, each a line indented four spaces.
    pub body: String,
}

/// An SVG export before it is written: the sheet in real millimetres, its title and
/// description, and its layers in drawing order. Every SVG this crate makes is one of these,
/// written by [`SvgDoc::write`] (the only place that writes the SVG root and its groups).
#[derive(Clone, Debug, PartialEq)]
pub struct SvgDoc {
    /// Width and height (mm).
    pub size: (f64, f64),
    pub title: String,
    pub desc: Option<String>,
    pub layers: Vec<Layer>,
}

impl SvgDoc {
    fn new(size: (f64, f64), title: Option<&str>) -> SvgDoc {
        SvgDoc { size, title: title.unwrap_or("Foldlings pop-up card").to_string(), desc: None, layers: vec![] }
    }

    /// The layer named `id`, if there is one.
    pub fn layer(&self, id: &str) -> Option<&Layer> {
        self.layers.iter().find(|l| l.id == id)
    }

    pub fn write(&self) -> String {
        let (w, h) = self.size;
        let mut out = String::new();
        let _ = writeln!(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" \
             width=\"{}mm\" height=\"{}mm\" viewBox=\"0 0 {} {}\">",
            num(w),
            num(h),
            num(w),
            num(h)
        );
        let _ = writeln!(out, "  <title>{}</title>", xml_escape(&self.title));
        if let Some(d) = &self.desc {
            let _ = writeln!(out, "  <desc>{d}</desc>");
        }
        for l in &self.layers {
            let _ = writeln!(
                out,
                "  <g id=\"{id}\" inkscape:groupmode=\"layer\" inkscape:label=\"{id}\"{}>",
                l.style,
                id = l.id
            );
            out.push_str(&l.body);
            let _ = writeln!(out, "  </g>");
        }
        out.push_str("</svg>\n");
        out
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// SVG of the flat pattern. Cuts (with the sheet outline) solid, mountain folds dotted, valley
/// folds dot-dash; curves stay curves.
pub fn svg(m: &Model, title: Option<&str>) -> String {
    print_doc(m, title).write()
}

/// [`svg`] before it is written.
fn print_doc(m: &Model, title: Option<&str>) -> SvgDoc {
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
    let mut doc = SvgDoc::new((m.sketch.card.width, m.sketch.card.height), title);
    for (id, dash, body) in groups {
        let dash_attr = if dash == "none" { String::new() } else { format!(" stroke-dasharray=\"{dash}\"") };
        let style =
            format!(" fill=\"none\" stroke=\"#000000\" stroke-width=\"0.25\" stroke-linecap=\"round\"{dash_attr}");
        doc.layers.push(Layer { id, style, body });
    }
    doc
}

/// The kinds of SVG `foldlings export --svg-flavor` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flavor {
    /// A printed template ([`svg`]): black lines, mountain dotted, valley dot-dash, folds whole.
    Print,
    /// A laser cutter: hairline strokes, cuts red, mountain folds blue and valley folds light
    /// blue, folds as perforations stopped short of the cuts (laser profile).
    Laser,
    /// A cutting plotter (Cricut Design Space, Silhouette Studio): layers `cut`,
    /// `score-mountain` and `score-valley`, folds as perforations stopped short of the cuts
    /// (plotter profile).
    Plotter,
}

impl Flavor {
    pub const ALL: [Flavor; 3] = [Flavor::Print, Flavor::Laser, Flavor::Plotter];

    pub fn name(self) -> &'static str {
        match self {
            Flavor::Print => "print",
            Flavor::Laser => "laser",
            Flavor::Plotter => "plotter",
        }
    }

    /// A flavour by name (case-insensitive).
    pub fn parse(name: &str) -> Option<Flavor> {
        Flavor::ALL.into_iter().find(|f| f.name().eq_ignore_ascii_case(name.trim()))
    }

    /// The fabrication profile whose limits shape the folds (none for print: folds are drawn
    /// whole, as the crease pattern has them).
    pub fn profile(self) -> Option<&'static Profile> {
        match self {
            Flavor::Print => None,
            Flavor::Laser => Some(ProfileName::Laser.limits()),
            Flavor::Plotter => Some(ProfileName::Plotter.limits()),
        }
    }

    /// The cutter flavour a design's profile makes (the DXF's folds): laser and plotter their
    /// own, print for hand and for a profile this version does not know.
    pub fn of_profile(p: &DesignProfile) -> Flavor {
        match p.known() {
            Some(ProfileName::Laser) => Flavor::Laser,
            Some(ProfileName::Plotter) => Flavor::Plotter,
            Some(ProfileName::Hand) | None => Flavor::Print,
        }
    }
}

impl std::fmt::Display for Flavor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Written as its name (the kiosk's `kiosk.json`).
impl serde::Serialize for Flavor {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Laser colours (RGB, the convention of laser-cutting services): cut red, score blue; valleys
/// a second blue so the operator can give them their own power or send them to the back.
pub const LASER_CUT: &str = "#FF0000";
pub const LASER_MOUNTAIN: &str = "#0000FF";
pub const LASER_VALLEY: &str = "#00A0FF";
/// A laser's hairline: thin enough that every driver treats it as a vector line (mm).
pub const LASER_STROKE: f64 = 0.01;
/// Plotter layer colours (Cricut Design Space and Silhouette Studio sort by layer and colour).
pub const PLOTTER_CUT: &str = "#000000";
pub const PLOTTER_MOUNTAIN: &str = "#0000FF";
pub const PLOTTER_VALLEY: &str = "#00A0FF";
pub const PLOTTER_STROKE: f64 = 0.1;
/// The print flavour's optional scale bar: its length and where it starts (mm from the
/// bottom-left corner of the sheet).
pub const SCALE_BAR: f64 = 50.0;
pub const SCALE_BAR_MARGIN: f64 = 5.0;

/// Why an SVG could not be made ([`svg_flavored`], [`svg_doc`], [`svg_sheet`]); its words are
/// the command line's and the app's message.
#[derive(Clone, Debug, PartialEq)]
pub enum SvgError {
    /// A scale bar was asked of a cutting flavour (which would cut it).
    ScaleBarFlavor(Flavor),
    /// The card (width, height in mm) is too small to hold the scale bar.
    ScaleBarTooSmall { width: f64, height: f64 },
    /// Design `index` (from 0) of a sheet, `card` (width, height in mm), does not fit on the
    /// `sheet` after the ones before it.
    SheetFull { index: usize, card: (f64, f64), sheet: (f64, f64) },
}

impl std::fmt::Display for SvgError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            SvgError::ScaleBarFlavor(flavor) => write!(
                f,
                "a scale bar is only for --svg-flavor print: a {} would cut it",
                if flavor == Flavor::Laser { "laser" } else { "plotter" }
            ),
            SvgError::ScaleBarTooSmall { width, height } => write!(
                f,
                "the card ({} × {} mm) is too small for the {} mm scale bar (it needs {} × {} mm)",
                num(width),
                num(height),
                num(SCALE_BAR),
                num(SCALE_BAR + 2.0 * SCALE_BAR_MARGIN),
                num(4.0 * SCALE_BAR_MARGIN)
            ),
            SvgError::SheetFull { index, card, sheet } => write!(
                f,
                "design {} ({} × {} mm) does not fit on the {} × {} mm sheet after the ones before it",
                index + 1,
                card.0,
                card.1,
                sheet.0,
                sheet.1
            ),
        }
    }
}

impl std::error::Error for SvgError {}

/// SVG of the flat pattern in a flavour. `Print` without a scale bar is exactly [`svg`]. The
/// scale bar (print only; a 50 mm line with end ticks in a group `scale`, 5 mm from the
/// bottom-left corner) is for checking a print's size; it is not a cut, mountain or valley
/// line, so a checker that wants every line to be one refuses it, and a cutter would cut it.
/// Errors: a scale bar on another flavour, or on a card too small to hold it.
pub fn svg_flavored(m: &Model, title: Option<&str>, flavor: Flavor, scale_bar: bool) -> Result<String, SvgError> {
    Ok(svg_doc(m, title, flavor, scale_bar)?.write())
}

/// [`svg_flavored`] before it is written: its layers, for a sheet of several designs or a test.
pub fn svg_doc(m: &Model, title: Option<&str>, flavor: Flavor, scale_bar: bool) -> Result<SvgDoc, SvgError> {
    let (w, h) = (m.sketch.card.width, m.sketch.card.height);
    match (flavor, scale_bar) {
        (Flavor::Print, false) => return Ok(print_doc(m, title)),
        (Flavor::Print, true) => {
            if w < SCALE_BAR + 2.0 * SCALE_BAR_MARGIN || h < 4.0 * SCALE_BAR_MARGIN {
                return Err(SvgError::ScaleBarTooSmall { width: w, height: h });
            }
            let mut doc = print_doc(m, title);
            let (x0, x1, y) = (SCALE_BAR_MARGIN, SCALE_BAR_MARGIN + SCALE_BAR, h - SCALE_BAR_MARGIN);
            let tick = 1.5;
            let body = format!(
                "    <path d=\"M{a} {y} L{b} {y} M{a} {t0} L{a} {t1} M{b} {t0} L{b} {t1}\"/>\n\
                 \x20   <text x=\"{a}\" y=\"{ty}\" font-family=\"sans-serif\" font-size=\"3\" fill=\"#000000\" stroke=\"none\">{len} mm</text>\n",
                a = num(x0),
                b = num(x1),
                y = num(y),
                t0 = num(y - tick),
                t1 = num(y + tick),
                ty = num(y - 2.0 * tick),
                len = num(SCALE_BAR)
            );
            doc.layers.push(Layer {
                id: "scale",
                style: " fill=\"none\" stroke=\"#000000\" stroke-width=\"0.25\"".into(),
                body,
            });
            return Ok(doc);
        }
        (_, true) => {
            return Err(SvgError::ScaleBarFlavor(flavor));
        }
        _ => {}
    }
    let p = flavor.profile().expect("cutting flavours have a profile");
    let (ids, colours, stroke) = match flavor {
        Flavor::Laser => (["cut", "mountain", "valley"], [LASER_CUT, LASER_MOUNTAIN, LASER_VALLEY], LASER_STROKE),
        _ => {
            (["cut", "score-mountain", "score-valley"], [PLOTTER_CUT, PLOTTER_MOUNTAIN, PLOTTER_VALLEY], PLOTTER_STROKE)
        }
    };
    let mut bodies: [String; 3] = Default::default();
    for e in 0..m.graph.edges.len() {
        let Some(line) = fabrication::line_of(m, e) else { continue };
        let (g, sense) = match line {
            Line::Cut => {
                let _ = writeln!(bodies[0], "    <path d=\"{}\"/>", path_d(&m.graph.edges[e].seg));
                continue;
            }
            Line::Mountain => (1, Sense::Mountain),
            Line::Valley => (2, Sense::Valley),
        };
        let seg = fabrication::fold_piece(m, e, p);
        let dash = fabrication::fold_dash_array(fabrication::length(&seg), p, sense);
        let dash: Vec<String> = dash.iter().map(|&v| num(v)).collect();
        let _ = writeln!(bodies[g], "    <path d=\"{}\" stroke-dasharray=\"{}\"/>", path_d(&seg), dash.join(","));
    }
    let mut doc = SvgDoc::new((w, h), title);
    doc.desc = Some(format!(
        "Foldlings {} export: folds are perforations for the {} profile (dashes at least {} mm, gaps at least {} mm), \
         stopped {} mm short of the cuts they meet.",
        flavor.name(),
        p.name,
        num(p.min_edge),
        num(fabrication::min_gap(p)),
        num(p.cut_fold)
    ));
    for ((id, colour), body) in ids.into_iter().zip(colours).zip(bodies) {
        let style =
            format!(" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\" stroke-linecap=\"butt\"", num(stroke));
        doc.layers.push(Layer { id, style, body });
    }
    Ok(doc)
}

/// How a FOLD file writes the two sides of a cut. Either way each side has its own vertices
/// (the folded form moves them apart).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FoldCuts {
    /// Each side of a cut is a boundary edge (`B`), as a cut is once made: what Origami
    /// Simulator's File › Import opens (its importer splits `C` edges itself and throws on
    /// already split ones) and what any FOLD reader that knows only B/M/V takes.
    #[default]
    Border,
    /// Each side of a cut is a `C` edge (FOLD 1.2), the frame marked `"cuts"`: for tools that
    /// tell cuts from the sheet's outline.
    Cut,
}

impl FoldCuts {
    pub const ALL: [FoldCuts; 2] = [FoldCuts::Border, FoldCuts::Cut];

    pub fn name(self) -> &'static str {
        match self {
            FoldCuts::Border => "border",
            FoldCuts::Cut => "cut",
        }
    }

    pub fn parse(name: &str) -> Option<FoldCuts> {
        FoldCuts::ALL.into_iter().find(|c| c.name().eq_ignore_ascii_case(name.trim()))
    }
}

/// FOLD 1.2: the crease pattern as the top-level frame and the folded form at `theta` degrees
/// as `file_frames[0]`, cuts as borders ([`FoldCuts::Border`]).
pub fn fold(m: &Model, theta: f64, title: Option<&str>) -> Value {
    serde_json::to_value(fold_file(m, theta, title)).expect("FOLD files serialise")
}

/// The FOLD file of [`fold`] as a value that serialises straight to text, without building a
/// [`Value`] tree first: `serde_json::to_string(&fold_file(..))` (or `to_vec_pretty`) writes
/// the same bytes as [`fold`]'s value does. The fields are declared in the order a `Value`'s
/// map writes them (sorted by key).
pub fn fold_file<'a>(m: &Model, theta: f64, title: Option<&'a str>) -> FoldFile<'a> {
    fold_file_with(m, theta, title, FoldCuts::Border)
}

/// The FOLD file with cuts written as `cuts` says.
///
/// Handedness (FOLD's convention: a right-handed frame, a face's top side is the one its
/// `faces_vertices` run counter-clockwise around, a valley turns top sides together): the
/// crease pattern is written **y up**, `(x, H − y)` for the design's `(x, y)` (y down), so FOLD
/// viewers, which draw y up, show it upright, and faces run counter-clockwise in those
/// coordinates with the design side on top. The folded form is the app's world frame (X along
/// the spine, Y up, Z toward the viewer; right-handed), in which each face is a rigid motion,
/// not a reflection, of its crease-pattern face, and mountain and valley are as seen from the
/// design side.
pub fn fold_file_with<'a>(m: &Model, theta: f64, title: Option<&'a str>, cuts: FoldCuts) -> FoldFile<'a> {
    let mesh = folded::mesh(m, theta, FLATTEN_TOL);
    let r = |v: f64| (v * 1e6).round() / 1e6;
    let h = m.sketch.card.height;
    let has_cuts = cuts == FoldCuts::Cut && mesh.edges.iter().any(|e| e.assign == Assign::Cut);
    let mut attrs = vec!["2D"];
    if has_cuts {
        attrs.push("cuts");
    }
    let letter = |a: Assign| match (a, cuts) {
        (Assign::Cut, FoldCuts::Border) => Assign::Border.letter(),
        (a, _) => a.letter(),
    };
    // The mesh's rings run counter-clockwise in y-down coordinates: reversed, they run
    // counter-clockwise in the y-up ones written here.
    let faces = mesh.faces.into_iter().map(|mut f| {
        f.reverse();
        f
    });
    FoldFile {
        edges_assignment: mesh.edges.iter().map(|e| letter(e.assign)).collect(),
        edges_fold_angle: mesh.edges.iter().map(|e| r(e.angle)).collect(),
        edges_vertices: mesh.edges.iter().map(|e| [e.a, e.b]).collect(),
        faces_vertices: faces.collect(),
        file_classes: ["singleModel"],
        file_creator: concat!("Foldlings ", env!("CARGO_PKG_VERSION")),
        file_frames: [FoldFrame {
            frame_attributes: ["3D"],
            frame_classes: ["foldedForm"],
            frame_inherit: true,
            frame_parent: 0,
            frame_title: format!("folded form at {theta}°"),
            frame_unit: "mm",
            vertices_coords: mesh.v3.iter().map(|p| [r(p.x), r(p.y), r(p.z)]).collect(),
        }],
        file_spec: 1.2,
        file_title: title.unwrap_or("Foldlings pop-up card"),
        opening_angle: theta,
        frame_attributes: attrs,
        frame_classes: ["creasePattern"],
        frame_title: "crease pattern",
        frame_unit: "mm",
        vertices_coords: mesh.v2.iter().map(|p| [r(p.x), r(h - p.y)]).collect(),
    }
}

/// The FOLD file of [`fold`] as compact JSON text (the same text as `fold(..).to_string()`).
pub fn fold_text(m: &Model, theta: f64, title: Option<&str>) -> String {
    fold_file(m, theta, title).to_json()
}

/// `n` in decimal at the end of `buf`; returns where it starts.
fn digits(buf: &mut [u8], mut n: u64) -> usize {
    const PAIRS: &[u8; 200] = b"00010203040506070809101112131415161718192021222324252627282930313233343536373839404142434445464748495051525354555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";
    let pairs = &PAIRS[..];
    let mut i = buf.len();
    while n >= 100 {
        let r = (n % 100) as usize * 2;
        n /= 100;
        i -= 2;
        buf[i..i + 2].copy_from_slice(&pairs[r..r + 2]);
    }
    if n >= 10 {
        let r = n as usize * 2;
        i -= 2;
        buf[i..i + 2].copy_from_slice(&pairs[r..r + 2]);
    } else {
        i -= 1;
        buf[i] = b'0' + n as u8;
    }
    i
}

/// Compact JSON, written by hand: the same text as `serde_json::to_string` of the derived
/// `Serialize` (fields in declaration order), in less time for the numbers, which are most of
/// a FOLD file (tested against serde_json). Bytes, made a string once at the end: everything
/// written is UTF-8.
struct Json(Vec<u8>);

impl Json {
    fn push(&mut self, s: &str) {
        self.0.extend_from_slice(s.as_bytes());
    }

    fn key(&mut self, k: &str) {
        if self.0.last() != Some(&b'{') {
            self.0.push(b',');
        }
        self.str(k);
        self.0.push(b':');
    }

    /// serde_json writes a string as it is, but for `"`, `\\` and control characters.
    fn str(&mut self, s: &str) {
        if s.bytes().all(|b| b >= 0x20 && b != b'"' && b != b'\\') {
            self.0.push(b'"');
            self.push(s);
            self.0.push(b'"');
        } else {
            self.push(&serde_json::to_string(s).expect("a string serialises"));
        }
    }

    fn uint(&mut self, n: usize) {
        let mut buf = [0u8; 20];
        let i = digits(&mut buf, n as u64);
        self.0.extend_from_slice(&buf[i..]);
    }

    /// serde_json's shortest form of `v`. For a number rounded to 10⁻⁶ (`k / 10⁶` for an
    /// integer `k`) between 10⁻⁵ and 10⁹ that is `k` with six decimals, trailing zeros
    /// dropped but one ("90.0"); anything else is left to serde_json.
    fn float(&mut self, v: f64) {
        let k = (v * 1e6).round();
        if v == 0.0 {
            self.push(if v.is_sign_negative() { "-0.0" } else { "0.0" });
            return;
        }
        // The range whose numbers with six decimals are serde_json's shortest form too (unitless):
        // below 1e-5 and from 1e9 serde_json writes an exponent.
        const SIX_DECIMALS: (f64, f64) = (1e-5, 1e9);
        if !(v.abs() >= SIX_DECIMALS.0 && v.abs() < SIX_DECIMALS.1 && k / 1e6 == v) {
            self.push(&serde_json::to_string(&v).expect("a number serialises"));
            return;
        }
        if v < 0.0 {
            self.0.push(b'-');
        }
        let mut buf = [0u8; 32];
        self.0.extend_from_slice(decimal(&mut buf, k.abs() as u64, 6, true));
    }

    fn list<T>(&mut self, items: &[T], mut each: impl FnMut(&mut Self, &T)) {
        self.0.push(b'[');
        for (i, x) in items.iter().enumerate() {
            if i > 0 {
                self.0.push(b',');
            }
            each(self, x);
        }
        self.0.push(b']');
    }

    fn strs(&mut self, items: &[&str]) {
        self.list(items, |j, s| j.str(s));
    }

    fn floats(&mut self, items: &[f64]) {
        self.list(items, |j, &v| j.float(v));
    }
}

impl FoldFile<'_> {
    /// `serde_json::to_string(self)`, faster ([`Json`]).
    pub fn to_json(&self) -> String {
        let coords = 8 * (2 * self.vertices_coords.len() + 3 * self.file_frames[0].vertices_coords.len());
        let mut j = Json(Vec::with_capacity(coords + 16 * self.edges_vertices.len() + 1024));
        j.0.push(b'{');
        j.key("edges_assignment");
        j.strs(&self.edges_assignment);
        j.key("edges_foldAngle");
        j.floats(&self.edges_fold_angle);
        j.key("edges_vertices");
        j.list(&self.edges_vertices, |j, e| j.list(e, |j, &v| j.uint(v)));
        j.key("faces_vertices");
        j.list(&self.faces_vertices, |j, f| j.list(f, |j, &v| j.uint(v)));
        j.key("file_classes");
        j.strs(&self.file_classes);
        j.key("file_creator");
        j.str(self.file_creator);
        j.key("file_frames");
        j.list(&self.file_frames, |j, f| {
            j.0.push(b'{');
            j.key("frame_attributes");
            j.strs(&f.frame_attributes);
            j.key("frame_classes");
            j.strs(&f.frame_classes);
            j.key("frame_inherit");
            j.push(if f.frame_inherit { "true" } else { "false" });
            j.key("frame_parent");
            j.uint(f.frame_parent as usize);
            j.key("frame_title");
            j.str(&f.frame_title);
            j.key("frame_unit");
            j.str(f.frame_unit);
            j.key("vertices_coords");
            j.list(&f.vertices_coords, |j, v| j.floats(v));
            j.0.push(b'}');
        });
        j.key("file_spec");
        j.float(self.file_spec);
        j.key("file_title");
        j.str(self.file_title);
        j.key("foldlings:openingAngle");
        j.float(self.opening_angle);
        j.key("frame_attributes");
        j.strs(&self.frame_attributes);
        j.key("frame_classes");
        j.strs(&self.frame_classes);
        j.key("frame_title");
        j.str(self.frame_title);
        j.key("frame_unit");
        j.str(self.frame_unit);
        j.key("vertices_coords");
        j.list(&self.vertices_coords, |j, v| j.floats(v));
        j.0.push(b'}');
        String::from_utf8(j.0).expect("only UTF-8 is written")
    }
}

/// A FOLD 1.2 file ([`fold_file`]): the crease pattern as the top-level frame, the folded form
/// as `file_frames[0]`.
#[derive(serde::Serialize)]
pub struct FoldFile<'a> {
    edges_assignment: Vec<&'static str>,
    #[serde(rename = "edges_foldAngle")]
    edges_fold_angle: Vec<f64>,
    edges_vertices: Vec<[usize; 2]>,
    faces_vertices: Vec<Vec<usize>>,
    file_classes: [&'static str; 1],
    file_creator: &'static str,
    file_frames: [FoldFrame; 1],
    file_spec: f64,
    file_title: &'a str,
    #[serde(rename = "foldlings:openingAngle")]
    opening_angle: f64,
    frame_attributes: Vec<&'static str>,
    frame_classes: [&'static str; 1],
    frame_title: &'static str,
    frame_unit: &'static str,
    vertices_coords: Vec<[f64; 2]>,
}

#[derive(serde::Serialize)]
struct FoldFrame {
    frame_attributes: [&'static str; 1],
    frame_classes: [&'static str; 1],
    frame_inherit: bool,
    frame_parent: u32,
    frame_title: String,
    frame_unit: &'static str,
    vertices_coords: Vec<[f64; 3]>,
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
#[path = "lib_tests.rs"]
mod tests;

/// Margin around a cutter sheet and gap between the designs laid out on it (mm).
pub const SHEET_MARGIN: f64 = 10.0;
pub const SHEET_GAP: f64 = 5.0;

/// Where each card goes on a `sheet` (width, height) in mm: rows left to right, in the given
/// order, a row as tall as its tallest card ("shelf" packing). `Err(i)` names the first card
/// that does not fit.
pub fn layout(cards: &[(f64, f64)], sheet: (f64, f64)) -> Result<Vec<(f64, f64)>, usize> {
    let (mut x, mut y, mut row) = (SHEET_MARGIN, SHEET_MARGIN, 0.0f64);
    let mut out = vec![];
    for (i, &(w, h)) in cards.iter().enumerate() {
        if x + w > sheet.0 - SHEET_MARGIN + 1e-9 && x > SHEET_MARGIN {
            x = SHEET_MARGIN;
            y += row + SHEET_GAP;
            row = 0.0;
        }
        if x + w > sheet.0 - SHEET_MARGIN + 1e-9 || y + h > sheet.1 - SHEET_MARGIN + 1e-9 {
            return Err(i);
        }
        out.push((x, y));
        x += w + SHEET_GAP;
        row = row.max(h);
    }
    Ok(out)
}

/// Several designs on one cutter sheet: each design's layers (as its flavour draws them) go
/// into the sheet's layers of the same id, moved into place with a translation.
pub fn svg_sheet(parts: &[(&Model, Option<&str>)], sheet: (f64, f64), flavor: Flavor) -> Result<String, SvgError> {
    let cards: Vec<(f64, f64)> = parts.iter().map(|(m, _)| (m.sketch.card.width, m.sketch.card.height)).collect();
    let places = layout(&cards, sheet).map_err(|index| SvgError::SheetFull { index, card: cards[index], sheet })?;
    // Each layer of the sheet holds that layer of every design, moved into place (the style of
    // the first design that has it; a flavour styles a layer the same in every design).
    let mut doc = SvgDoc::new(sheet, Some(&format!("{} Foldlings designs on one sheet", parts.len())));
    for ((m, title), (x, y)) in parts.iter().zip(&places) {
        for layer in svg_doc(m, *title, flavor, false)?.layers {
            let mut moved = format!("    <g transform=\"translate({} {})\">\n", num(*x), num(*y));
            for line in layer.body.lines() {
                let _ = writeln!(moved, "  {line}");
            }
            moved.push_str("    </g>\n");
            match doc.layers.iter_mut().find(|l| l.id == layer.id) {
                Some(l) => l.body.push_str(&moved),
                None => doc.layers.push(Layer { body: moved, ..layer }),
            }
        }
    }
    Ok(doc.write())
}

#[cfg(test)]
#[path = "sheet_tests.rs"]
mod sheet_tests;
