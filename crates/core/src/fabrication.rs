//! Fabrication: checks that warn rather than refuse (safe area, the limits of a way of making
//! the card), fold-line dash patterns for cutters, and card presets.
//!
//! The solver refuses anything finer than [`crate::geom::MIN_EDGE`] (1 mm), the strictest limit paper
//! itself sets. A [`Profile`] describes one way of making the card — by hand from a printed
//! template, on a laser cutter, on a cutting plotter — and [`violations`] checks a solved design
//! against it on top of that. The values and their sources are in `docs/FABRICATION.md`.

use crate::design::Card;
use crate::geom::{self, EPS};
use crate::graph;
use crate::kinematics;
use crate::model::{EdgeKind, EdgeTag, Model, kind_name, latest_owner_at_ends, linked, short_between_junctions};
use crate::motion::Sense;
use kurbo::{ParamCurve, ParamCurveArclen, PathSeg};

/// Warnings for a solved design: features that stick out of the closed card (safe area), and
/// top or bottom folds of polygons and freeforms shorter than a hinge that holds
/// ([`crate::sketch::hinge_warnings`]: a dragged fold, or the widest a thin shape gives).
pub fn warnings(m: &Model) -> Vec<String> {
    let mut out = vec![];
    for (feature, over) in safe_area(m) {
        let f = &m.features()[feature];
        out.push(format!(
            "feature {feature} ({}) sticks out {over:.1} mm past the closed card: outside the safe area, \
             the card will not fit its envelope",
            kind_name(f)
        ));
    }
    out.extend(crate::sketch::hinge_warnings(&m.sketch));
    out
}

/// Features whose paper leaves the closed card's outline, with how far (mm), in feature order.
pub fn safe_area(m: &Model) -> Vec<(usize, f64)> {
    let pose = kinematics::pose(m, 0.0);
    let (w, half) = (m.sketch.card.width, m.sketch.card.height / 2.0);
    let mut worst = vec![0.0f64; m.features().len()];
    for p in m.paper() {
        let Some(f) = m.planes[p].feature else { continue };
        for h in m.graph.ring(m.graph.faces[p].outer) {
            let q = pose.world(p, m.graph.vertices[m.graph.halves[h].origin]);
            let over = (q.z - half).max(-q.z).max(q.x - w).max(-q.x);
            worst[f] = worst[f].max(over);
        }
    }
    worst.into_iter().enumerate().filter(|&(_, o)| o > EPS).collect()
}

/// The safe-area guide for a box drawn across the master fold (the sketch shows it while a box
/// is dragged). Closed, a box whose top fold is `a` above the card's fold and whose bottom fold is
/// `b` below it lies flat with its middle fold `a + b` from the spine, so it stays inside the
/// closed card (half the sheet, `height / 2` tall) exactly when `a + b ≤ height / 2`. For a box
/// from `y_top` to `y_bottom` (sheet mm, the fold at `height / 2`) this returns the lowest bottom
/// its top allows and the highest top its bottom allows; `None` unless it spans the fold.
pub fn box_safe_limits(height: f64, y_top: f64, y_bottom: f64) -> Option<(f64, f64)> {
    let fold = height / 2.0;
    if !(y_top < fold && fold < y_bottom && height.is_finite()) {
        return None;
    }
    let (a, b) = (fold - y_top, y_bottom - fold);
    Some((fold + (height / 2.0 - a), fold - (height / 2.0 - b)))
}

// ---------------------------------------------------------------------------------------------
// Profiles

/// The limits of one way of making a card (all in mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    pub name: &'static str,
    /// What it is, for messages and `--help`.
    pub about: &'static str,
    /// Shortest piece of edge between two junctions that survives (and shortest dash of a
    /// perforated fold).
    pub min_edge: f64,
    /// Closest a cut may come to a fold it does not meet; folds also stop this far short of
    /// the cuts they meet.
    pub cut_fold: f64,
    /// Closest two cuts (or a cut and the sheet's edge) may come where they do not meet.
    pub cut_cut: f64,
    /// Paper thickness the limits assume.
    pub thickness: f64,
    /// Width of paper a cut takes away, or how far its effect spreads (laser: burnt width;
    /// plotter: the drag blade's offset, by which dash ends overshoot; hand: the printed line's
    /// width, within which the knife lands).
    pub kerf: f64,
}

/// A gap of a perforated fold is at least this many kerfs, so that neighbouring dashes do not
/// merge into one cut.
pub const GAP_KERFS: f64 = 5.0;

/// The known profiles; the first is the default.
pub const PROFILES: [Profile; 3] = [
    Profile {
        name: "hand",
        about: "knife or scissors on a printed template",
        min_edge: 2.0,
        cut_fold: 2.0,
        cut_cut: 2.0,
        thickness: 0.3,
        kerf: 0.25,
    },
    Profile {
        name: "laser",
        about: "laser cutter (CO2, paper or cardstock)",
        min_edge: 0.5,
        cut_fold: 0.5,
        cut_cut: 1.0,
        thickness: 0.3,
        kerf: 0.08,
    },
    Profile {
        name: "plotter",
        about: "cutting plotter (Cricut, Silhouette) with a drag blade",
        min_edge: 1.5,
        cut_fold: 0.5,
        cut_cut: 2.0,
        thickness: 0.3,
        kerf: 0.3,
    },
];

/// The profiles by the names the design file gives them (the file format owns the names,
/// [`crate::design::ProfileName`]; the default is the first).
pub use crate::design::ProfileName;

impl ProfileName {
    /// Its limits: its entry of [`PROFILES`].
    pub fn limits(self) -> &'static Profile {
        &PROFILES[self as usize]
    }
}

/// A profile by name (case-insensitive, spaces around it ignored).
pub fn profile(name: &str) -> Option<&'static Profile> {
    ProfileName::parse(name).map(ProfileName::limits)
}

/// The names of the known profiles, for messages: `hand, laser, plotter`.
pub fn profile_names() -> String {
    ProfileName::names()
}

/// How an edge of the solved card is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    /// A cut, the sheet's edge, or a fold with paper on one side only (it is cut).
    Cut,
    Mountain,
    Valley,
}

/// How graph edge `e` is made, `None` inside a hole (nothing left to cut). The same rule as
/// `foldlings_export::svg`.
pub fn line_of(m: &Model, e: usize) -> Option<Line> {
    let (a, b) = m.sides(e);
    if a.is_none() && b.is_none() {
        return None;
    }
    Some(match m.graph.edges[e].tag.kind {
        EdgeKind::Border | EdgeKind::Cut => Line::Cut,
        EdgeKind::Fold(f) => match (a.is_some() && b.is_some(), m.sketch.folds[f].sense) {
            (false, _) => Line::Cut,
            (true, Sense::Mountain) => Line::Mountain,
            (true, Sense::Valley) => Line::Valley,
        },
    })
}

/// What a profile check found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Check {
    /// A piece of edge between two junctions is shorter than [`Profile::min_edge`].
    ShortEdge,
    /// A cut comes closer than [`Profile::cut_fold`] to a fold it does not meet.
    CutFold,
    /// Two cuts come closer than [`Profile::cut_cut`] where they do not meet.
    CutCut,
}

/// One place where a design asks more than a profile can make.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub check: Check,
    /// The design's feature to blame (`None`: the master card).
    pub feature: Option<usize>,
    /// The feature's kind (`card` for the master card).
    pub kind: &'static str,
    /// What and where, e.g. `a cut of feature 1 comes 1.50 mm from a fold of feature 0`.
    pub what: String,
    pub measured: f64,
    pub limit: f64,
}

impl Violation {
    /// The line `foldlings check` prints, e.g. `profile hand: feature 1 (box): a cut of
    /// feature 1 comes 1.50 mm from a cut of feature 0; the limit is 2 mm (cut to cut) for …`.
    pub fn line(&self, profile: &Profile) -> String {
        let who = match self.feature {
            Some(f) => format!("feature {f} ({})", self.kind),
            None => "the master card".to_string(),
        };
        let limit = match self.check {
            Check::ShortEdge => "shortest edge",
            Check::CutFold => "cut to fold",
            Check::CutCut => "cut to cut",
        };
        format!(
            "profile {}: {who}: {}; the limit is {} mm ({limit}) for {}",
            profile.name,
            self.what,
            num(self.limit),
            profile.about
        )
    }
}

fn num(v: f64) -> String {
    let r = (v * 1e4).round() / 1e4;
    r.to_string()
}

fn describe(m: &Model, tag: &EdgeTag, line: Line) -> String {
    let what = match (tag.kind, line) {
        (EdgeKind::Border, _) => return "the sheet's edge".to_string(),
        (_, Line::Cut) => "a cut",
        (_, Line::Mountain) => "a mountain fold",
        (_, Line::Valley) => "a valley fold",
    };
    match tag.owner {
        None => format!("{what} of the master card"),
        Some(i) => format!("{what} of feature {}", design_feature(m, i)),
    }
}

/// The design's feature a solved feature comes from (mirror twins map to their original).
fn design_feature(m: &Model, i: usize) -> usize {
    m.origin.get(i).map_or(i, |o| o.0)
}

fn blame(m: &Model, owner: Option<usize>) -> (Option<usize>, &'static str) {
    match owner {
        None => (None, "card"),
        Some(i) => (Some(design_feature(m, i)), m.features().get(i).map_or("card", kind_name)),
    }
}

fn owner_key(o: Option<usize>) -> i64 {
    o.map_or(-1, |o| o as i64)
}

/// Where a solved design asks more than `p` can make: pieces of edge between junctions shorter
/// than `p.min_edge`, and cuts closer than `p.cut_fold` to a fold or `p.cut_cut` to another cut
/// where they do not meet (edges joined within the limit along the paper's edges meet; see
/// `model::check_clearance`). Each pair of drawn lines is reported once, at its closest;
/// the list is sorted by feature, then by distance.
pub fn violations(m: &Model, p: &Profile) -> Vec<Violation> {
    let g = &m.graph;
    let segs: Vec<PathSeg> = g.edges.iter().map(|e| e.seg).collect();
    let lengths: Vec<f64> = segs.iter().map(|s| s.arclen(geom::ARCLEN_ACC)).collect();
    let lines: Vec<Option<Line>> = (0..g.edges.len()).map(|e| line_of(m, e)).collect();
    let mut out: Vec<Violation> = vec![];
    for (e, edge) in g.edges.iter().enumerate() {
        let Some(line) = lines[e] else { continue };
        if !short_between_junctions(g, e, &lengths, p.min_edge) {
            continue;
        }
        let (feature, kind) = blame(m, latest_owner_at_ends(g, e));
        out.push(Violation {
            check: Check::ShortEdge,
            feature,
            kind,
            what: format!(
                "a piece of {} between two junctions is {:.2} mm long",
                describe(m, &edge.tag, line),
                lengths[e]
            ),
            measured: lengths[e],
            limit: p.min_edge,
        });
    }
    let reach = p.cut_fold.max(p.cut_cut);
    // Closest distance per pair of input segments (a segment split by the graph is one line).
    let mut pairs: Vec<((usize, usize), f64, usize, usize)> = vec![];
    for (a, b) in graph::candidate_pairs(&segs, reach) {
        let (ea, eb) = (&g.edges[a], &g.edges[b]);
        let (Some(la), Some(lb)) = (lines[a], lines[b]) else { continue };
        if ea.u == eb.u || ea.u == eb.v || ea.v == eb.u || ea.v == eb.v {
            continue;
        }
        if ea.tag.owner.is_none() && eb.tag.owner.is_none() {
            continue; // the master card's own edges are as the sheet is
        }
        let limit = match (la == Line::Cut, lb == Line::Cut) {
            (true, true) => p.cut_cut,
            (true, false) | (false, true) => p.cut_fold,
            (false, false) => continue,
        };
        let d = geom::distance(&segs[a], &segs[b]);
        if d >= limit - EPS || linked(g, a, b, limit, &lengths) {
            continue;
        }
        let key = (ea.source.min(eb.source), ea.source.max(eb.source));
        match pairs.iter_mut().find(|x| x.0 == key) {
            Some(x) if x.1 <= d => {}
            Some(x) => *x = (key, d, a, b),
            None => pairs.push((key, d, a, b)),
        }
    }
    for (_, d, a, b) in pairs {
        let (ea, eb) = (&g.edges[a], &g.edges[b]);
        let (la, lb) = (lines[a].unwrap_or(Line::Cut), lines[b].unwrap_or(Line::Cut));
        let ((mine, lm), (other, lo)) = if owner_key(ea.tag.owner) >= owner_key(eb.tag.owner) {
            ((ea, la), (eb, lb))
        } else {
            ((eb, lb), (ea, la))
        };
        let (check, limit) =
            if la == Line::Cut && lb == Line::Cut { (Check::CutCut, p.cut_cut) } else { (Check::CutFold, p.cut_fold) };
        let (feature, kind) = blame(m, mine.tag.owner);
        out.push(Violation {
            check,
            feature,
            kind,
            what: format!("{} comes {d:.2} mm from {}", describe(m, &mine.tag, lm), describe(m, &other.tag, lo)),
            measured: d,
            limit,
        });
    }
    out.sort_by(|x, y| owner_key(x.feature).cmp(&owner_key(y.feature)).then(x.measured.total_cmp(&y.measured)));
    // Pieces of different lines can read the same (the same two features, the same distance).
    let mut seen: Vec<(Check, String)> = vec![];
    out.retain(|v| {
        let key = (v.check, v.what.clone());
        let new = !seen.contains(&key);
        seen.push(key);
        new
    });
    out
}

// ---------------------------------------------------------------------------------------------
// Fold-line patterns

/// Shortest gap of a perforated fold for `p`: [`GAP_KERFS`] kerfs.
pub fn min_gap(p: &Profile) -> f64 {
    GAP_KERFS * p.kerf
}

/// The SVG `stroke-dasharray` (mm) of a fold of length `len` cut as a perforation with profile
/// `p`: mountains as even dashes (`2d, g`), valleys as long and short dashes (`3d, g, d, g`),
/// where `d` is the profile's shortest edge and `g` its [`min_gap`]. The number of repeats is
/// the largest that fits, and the pattern is then stretched evenly so that it starts and ends
/// with a (long) dash exactly at the fold's ends: no dash drawn is shorter than `d` and no gap
/// shorter than `g`. A fold too short for one gap is one dash. `None` if `len` is shorter than
/// `d` (or not a positive finite number): no dash would survive.
pub fn fold_dashes(len: f64, p: &Profile, sense: Sense) -> Option<Vec<f64>> {
    dashes(len, p.min_edge, min_gap(p), sense)
}

/// [`fold_dashes`] with explicit shortest dash `d` and gap `g`.
pub fn dashes(len: f64, d: f64, g: f64, sense: Sense) -> Option<Vec<f64>> {
    if !len.is_finite() || !d.is_finite() || !g.is_finite() || d <= 0.0 || g <= 0.0 || len < d - EPS {
        return None;
    }
    match sense {
        Sense::Mountain => {
            // n dashes of 2d and n - 1 gaps of g: len = n·2d + (n - 1)·g.
            let n = ((len + g) / (2.0 * d + g)).floor().max(1.0);
            if n == 1.0 {
                return Some(vec![len, g]);
            }
            let s = len / (n * 2.0 * d + (n - 1.0) * g);
            Some(vec![2.0 * d * s, g * s])
        }
        Sense::Valley => {
            // n long dashes 3d, n - 1 short dashes d, 2(n - 1) gaps g:
            // len = n·3d + (n - 1)·(d + 2g).
            let n = ((len + d + 2.0 * g) / (4.0 * d + 2.0 * g)).floor().max(1.0);
            if n == 1.0 {
                return Some(vec![len, g, d, g]);
            }
            let s = len / (n * 3.0 * d + (n - 1.0) * (d + 2.0 * g));
            Some(vec![3.0 * d * s, g * s, d * s, g * s])
        }
    }
}

/// The dashes and gaps a dash array draws along `len` (as an SVG renderer does: the array
/// repeats from the start), as `(dashes, gaps)`; the last dash is cut off at `len`.
pub fn drawn(array: &[f64], len: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut dashes, mut gaps) = (vec![], vec![]);
    let mut at = 0.0;
    let mut i = 0;
    while at < len - geom::LEN_ZERO && !array.is_empty() {
        let step = array[i % array.len()].min(len - at);
        if i % 2 == 0 {
            dashes.push(step)
        } else {
            gaps.push(step)
        }
        at += step;
        i += 1;
    }
    (dashes, gaps)
}

/// A fold piece `seg`, shortened by `by` at its start and/or end. `None` when less than
/// `keep` would be left.
pub fn shorten(seg: &PathSeg, start: bool, end: bool, by: f64, keep: f64) -> Option<PathSeg> {
    let len = seg.arclen(geom::ARCLEN_FINE);
    let cut = by * (f64::from(u8::from(start)) + f64::from(u8::from(end)));
    if len - cut < keep - EPS {
        return None;
    }
    let t0 = if start { seg.inv_arclen(by, geom::ARCLEN_FINE) } else { 0.0 };
    let t1 = if end { seg.inv_arclen(len - by, geom::ARCLEN_FINE) } else { 1.0 };
    Some(seg.subsegment(t0..t1))
}

/// Whether vertex `v` of the graph is on a cut (an edge made as [`Line::Cut`] that is not the
/// sheet's edge): folds stop short of such vertices.
pub fn on_cut(m: &Model, v: usize) -> bool {
    m.graph.around[v].iter().any(|&h| {
        let e = h / 2;
        m.graph.edges[e].tag.kind != EdgeKind::Border && line_of(m, e) == Some(Line::Cut)
    })
}

/// A fold piece as a cutter should make it with profile `p`: stopped `p.cut_fold` short of
/// each end on a cut (the sheet's edge does not count), unless less than one shortest dash
/// would be left, then whole.
pub fn fold_piece(m: &Model, e: usize, p: &Profile) -> PathSeg {
    let edge = &m.graph.edges[e];
    let seg = edge.seg;
    let (s, t) = (on_cut(m, edge.u), on_cut(m, edge.v));
    if !(s || t) {
        return seg;
    }
    shorten(&seg, s, t, p.cut_fold, p.min_edge).unwrap_or(seg)
}

/// The dash array (mm) a cutter export draws fold piece `len` long with: [`fold_dashes`], or
/// for a piece shorter than the profile's shortest dash, one dash in the pattern's shape
/// (`check --profile` reports such a piece), so mountains and valleys stay told apart.
pub fn fold_dash_array(len: f64, p: &Profile, sense: Sense) -> Vec<f64> {
    fold_dashes(len, p, sense).unwrap_or_else(|| {
        let g = min_gap(p);
        if sense == Sense::Mountain { vec![len, g] } else { vec![len, g, p.min_edge, g] }
    })
}

/// The perforation a cutter makes of fold edge `e` with profile `p`: the dashes that
/// [`fold_dash_array`] draws along its [`fold_piece`] (as an SVG renderer draws the cutter
/// SVG's `stroke-dasharray`), each as its own piece of the fold, in order along it.
pub fn perforation(m: &Model, e: usize, p: &Profile, sense: Sense) -> Vec<PathSeg> {
    let seg = fold_piece(m, e, p);
    let len = length(&seg);
    let (dashes, gaps) = drawn(&fold_dash_array(len, p, sense), len);
    let mut out = Vec::with_capacity(dashes.len());
    let mut at = 0.0;
    for (i, d) in dashes.iter().enumerate() {
        let t0 = if at <= 0.0 { 0.0 } else { seg.inv_arclen(at, geom::ARCLEN_EXACT) };
        let t1 = if at + d >= len - geom::LEN_ZERO { 1.0 } else { seg.inv_arclen(at + d, geom::ARCLEN_EXACT) };
        out.push(seg.subsegment(t0..t1));
        at += d + gaps.get(i).copied().unwrap_or(0.0);
    }
    out
}

/// The path length of a segment (for callers that pattern it).
pub fn length(seg: &PathSeg) -> f64 {
    seg.arclen(geom::ARCLEN_FINE)
}

#[cfg(test)]
fn ends(seg: &PathSeg) -> (kurbo::Point, kurbo::Point) {
    (seg.start(), seg.end())
}

// ---------------------------------------------------------------------------------------------
// Card presets

/// Millimetres per inch.
pub const MM_PER_INCH: f64 = 25.4;

/// A card size as sold: the size of the *folded* card, `width` along the fold and `height`
/// from the fold, in mm. A design's card is the open sheet with the fold at mid-height, so
/// the preset's card is `width × 2·height` (see [`Preset::card`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Preset {
    pub name: &'static str,
    pub label: &'static str,
    pub folded_width: f64,
    pub folded_height: f64,
}

impl Preset {
    /// The open sheet: as wide as the folded card, twice as tall.
    pub fn card(&self) -> Card {
        Card { width: self.folded_width, height: 2.0 * self.folded_height }
    }
}

/// Card presets by folded size: ISO A6/A5/A4, US A2 (4¼ × 5½ in), 5 × 7 in, 150 mm square.
pub const PRESETS: [Preset; 6] = [
    Preset { name: "a6", label: "A6 (105 × 148 mm folded)", folded_width: 105.0, folded_height: 148.0 },
    Preset { name: "a5", label: "A5 (148 × 210 mm folded)", folded_width: 148.0, folded_height: 210.0 },
    Preset { name: "a4", label: "A4 (210 × 297 mm folded)", folded_width: 210.0, folded_height: 297.0 },
    Preset {
        name: "us-a2",
        label: "US A2 (4¼ × 5½ in folded)",
        folded_width: 4.25 * MM_PER_INCH,
        folded_height: 5.5 * MM_PER_INCH,
    },
    Preset {
        name: "5x7",
        label: "5 × 7 in (folded)",
        folded_width: 5.0 * MM_PER_INCH,
        folded_height: 7.0 * MM_PER_INCH,
    },
    Preset { name: "square-150", label: "square 150 mm (folded)", folded_width: 150.0, folded_height: 150.0 },
];

/// The open card of a preset by name (case-insensitive), e.g. `preset("a6")` is 105 × 296 mm.
pub fn preset(name: &str) -> Option<Card> {
    PRESETS.iter().find(|p| p.name.eq_ignore_ascii_case(name.trim())).map(Preset::card)
}

#[cfg(test)]
#[path = "fabrication_tests.rs"]
mod tests;
