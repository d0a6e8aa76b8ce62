//! The Select tool, and what its presses take hold of.
//!
//! Editing in place: a press on a handle of the selected feature grabs it — a polygon's corner,
//! a V-fold's point or an end of its cut, the top or bottom fold of a box, polygon or freeform —
//! and a press elsewhere on a feature grabs the whole feature (and selects it). Every pointer
//! move of the drag is one [`Edit::Live`](crate::doc::Edit::Live) (solved at once, shown if it
//! folds), the release one undo step. Handles are as large as a finger's tap
//! ([`crate::input::TAP_PX`]). Grabbed on a mirror twin, the drag is mirrored onto the feature.
//! A tap on a corner of the selected polygon removes it (three stay), a tap on one of its edges
//! adds a corner there. Arrow keys nudge the selected feature
//! ([`NUDGE_MM`](super::NUDGE_MM), Shift: [`NUDGE_SHIFT_MM`](super::NUDGE_SHIFT_MM)).

use super::{Ctx, Effect, P, ToolEvent, ToolMachine, dist};
use crate::doc::Doc;
use bevy::prelude::Resource;
use foldlings_core::design::FeatureSpec;
use foldlings_core::edit::{Edit as CoreEdit, End, Side};
use foldlings_core::sketch::FoldRole;
use kurbo::Shape as _;

/// A press becomes a drag once the pointer travels this fraction of the tap radius (about 2 mm
/// at the default zoom): a finger's wobble stays a tap, a deliberate drag starts at once.
pub const DRAG_START: f64 = 0.3;

/// Select: tap a feature to select it; drag a handle or a feature to edit it (the app decides
/// what the press grabbed, [`grab_at`]). Every move of a drag is an effect; the release ends it.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum SelectTool {
    #[default]
    Idle,
    Pressed {
        at: P,
    },
    Dragging {
        at: P,
        last: P,
    },
}

impl ToolMachine for SelectTool {
    fn step(self, ev: ToolEvent, ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (SelectTool::Idle, Down(p)) => (SelectTool::Pressed { at: p }, None),
            (SelectTool::Pressed { at }, Move(p)) if dist(at, p) > DRAG_START * ctx.tap => {
                (SelectTool::Dragging { at, last: p }, Some(Effect::Drag { at, to: p }))
            }
            (SelectTool::Dragging { at, last }, Move(p)) if p != last => {
                (SelectTool::Dragging { at, last: p }, Some(Effect::Drag { at, to: p }))
            }
            (SelectTool::Pressed { at }, Up(_)) => (SelectTool::Idle, Some(Effect::SelectAt(at))),
            // One edit (one undo step) per drag, on release.
            (SelectTool::Dragging { at, .. }, Up(p)) => (SelectTool::Idle, Some(Effect::DragEnd { at, to: p })),
            (SelectTool::Dragging { .. }, Cancel) => (SelectTool::Idle, Some(Effect::DragCancel)),
            (_, Cancel) => (SelectTool::Idle, None),
            (s, _) => (s, None),
        }
    }
}

/// What a press of the Select tool took hold of. Positions are where the handle was when the
/// drag began; a drag moves it by the pointer's travel. `twin`: grabbed on the mirror twin
/// (the travel's x is mirrored onto the feature).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grab {
    Body { index: usize, twin: bool },
    Fold { index: usize, side: Side, y: f64 },
    Corner { index: usize, corner: usize, from: P, twin: bool },
    Point { index: usize, from: P, twin: bool },
    CutEnd { index: usize, end: End, from: P, twin: bool },
}

impl Grab {
    pub fn index(&self) -> usize {
        match *self {
            Grab::Body { index, .. }
            | Grab::Fold { index, .. }
            | Grab::Corner { index, .. }
            | Grab::Point { index, .. }
            | Grab::CutEnd { index, .. } => index,
        }
    }

    /// The core edit for a pointer that went down at `at` and is now at `to`.
    pub fn edit(&self, at: P, to: P) -> CoreEdit {
        let d = [to[0] - at[0], to[1] - at[1]];
        let m = |twin: bool| if twin { [-d[0], d[1]] } else { d };
        let plus = |p: P, d: P| [p[0] + d[0], p[1] + d[1]];
        match *self {
            Grab::Body { index, twin } => CoreEdit::Move { index, by: m(twin) },
            Grab::Fold { index, side, y } => CoreEdit::MoveFold { index, side, y: y + d[1] },
            Grab::Corner { index, corner, from, twin } => {
                CoreEdit::MoveCorner { index, corner, to: plus(from, m(twin)) }
            }
            Grab::Point { index, from, twin } => CoreEdit::MovePoint { index, to: plus(from, m(twin)) },
            Grab::CutEnd { index, end, from, twin } => CoreEdit::MoveCutEnd { index, end, to: plus(from, m(twin)) },
        }
    }
}

/// A handle of a selected feature, where it is on the sheet (on a twin: mirrored there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handle {
    pub at: P,
    pub grab: Grab,
}

/// The handles of design feature `i` and of its mirror twin: a polygon's corners, a V-fold's
/// point and cut ends, and the middle of a box's, polygon's or freeform's top and bottom fold
/// (the whole fold line grabs it, see [`grab_at`]).
pub fn handles(doc: &Doc, i: usize) -> Vec<Handle> {
    let Some(spec) = doc.design.features.get(i) else { return vec![] };
    let w = doc.design.card.width;
    let mut out = vec![];
    for s in doc.solved_of(i) {
        let twin = doc.model.origin.get(s).is_some_and(|o| o.1);
        let place = |p: &P| if twin { [w - p[0], p[1]] } else { *p };
        match spec {
            FeatureSpec::Polygon { points } => {
                out.extend(points.iter().enumerate().map(|(corner, p)| Handle {
                    at: place(p),
                    grab: Grab::Corner { index: i, corner, from: *p, twin },
                }));
            }
            FeatureSpec::Vfold { cut, point } => {
                out.push(Handle { at: place(point), grab: Grab::Point { index: i, from: *point, twin } });
                if let (Some(a), Some(b)) = (cut.first(), cut.last()) {
                    out.push(Handle { at: place(a), grab: Grab::CutEnd { index: i, end: End::First, from: *a, twin } });
                    out.push(Handle { at: place(b), grab: Grab::CutEnd { index: i, end: End::Last, from: *b, twin } });
                }
            }
            _ => {}
        }
        if !matches!(spec, FeatureSpec::Vfold { .. })
            && let Some(f) = doc.model.features().get(s)
        {
            for (role, side) in [(FoldRole::Top, Side::Top), (FoldRole::Bottom, Side::Bottom)] {
                if let Some(fl) = f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role) {
                    let mid = fl.line.midpoint();
                    out.push(Handle { at: [mid.x, mid.y], grab: Grab::Fold { index: i, side, y: fl.line.p0.y } });
                }
            }
        }
    }
    out
}

/// What a press at `p` grabs: a handle of the selected feature within `tap` mm (corners and
/// points before folds; a fold anywhere along its line), else the topmost feature under it,
/// whole.
pub fn grab_at(doc: &Doc, selected: Option<usize>, p: P, tap: f64) -> Option<Grab> {
    if let Some(i) = selected {
        let hs = handles(doc, i);
        let point = hs
            .iter()
            .filter(|h| !matches!(h.grab, Grab::Fold { .. }))
            .map(|h| (dist(h.at, p), h.grab))
            .filter(|(d, _)| *d <= tap)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((_, g)) = point {
            return Some(g);
        }
        // A fold: within `tap` of its line, between its ends.
        for s in doc.solved_of(i) {
            let Some(f) = doc.model.features().get(s) else { continue };
            for (role, side) in [(FoldRole::Top, Side::Top), (FoldRole::Bottom, Side::Bottom)] {
                let Some(fl) = f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role) else {
                    continue;
                };
                let (x0, x1) = (fl.line.p0.x.min(fl.line.p1.x), fl.line.p0.x.max(fl.line.p1.x));
                if !matches!(doc.design.features[i], FeatureSpec::Vfold { .. })
                    && (p[1] - fl.line.p0.y).abs() <= tap
                    && p[0] >= x0 - tap
                    && p[0] <= x1 + tap
                {
                    return Some(Grab::Fold { index: i, side, y: fl.line.p0.y });
                }
            }
        }
    }
    let s = solved_at(doc, p, tap)?;
    let twin = doc.model.origin.get(s).is_some_and(|o| o.1);
    Some(Grab::Body { index: doc.design_of(s), twin })
}

/// The corner edit a tap at `p` makes of the selected polygon: on a corner, remove it; on an
/// edge (away from corners), add a corner at the foot of `p` on it. `None`: not on its outline.
pub fn corner_tap(doc: &Doc, selected: Option<usize>, p: P, tap: f64) -> Option<CoreEdit> {
    let i = selected?;
    let FeatureSpec::Polygon { points } = doc.design.features.get(i)? else { return None };
    let w = doc.design.card.width;
    for s in doc.solved_of(i) {
        let twin = doc.model.origin.get(s).is_some_and(|o| o.1);
        let q = if twin { [w - p[0], p[1]] } else { p };
        if let Some(corner) = points.iter().position(|c| dist(*c, q) <= tap) {
            return Some(CoreEdit::RemoveCorner { index: i, corner });
        }
        for k in 0..points.len() {
            let (a, b) = (points[k], points[(k + 1) % points.len()]);
            let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = ux * ux + uy * uy;
            if len2 <= 0.0 {
                continue;
            }
            let t = (((q[0] - a[0]) * ux + (q[1] - a[1]) * uy) / len2).clamp(0.0, 1.0);
            let foot = [a[0] + t * ux, a[1] + t * uy];
            if dist(foot, q) <= tap {
                let r = |v: f64| (v * 100.0).round() / 100.0;
                return Some(CoreEdit::AddCorner { index: i, after: k, at: [r(foot[0]), r(foot[1])] });
            }
        }
    }
    None
}

/// What the Select tool's drag holds (decided on its first move, from the design before it).
#[derive(Resource, Default, Debug, Clone, Copy, PartialEq)]
pub struct DragGrab(pub Option<Grab>);

/// The design feature whose (solved) outline is topmost under `p`, or within `tap` mm of it.
pub fn feature_at(doc: &Doc, p: P, tap: f64) -> Option<usize> {
    solved_at(doc, p, tap).map(|s| doc.design_of(s))
}

fn solved_at(doc: &Doc, p: P, tap: f64) -> Option<usize> {
    let pt = kurbo::Point::new(p[0], p[1]);
    let feats = doc.model.features();
    feats.iter().rev().find(|f| f.outline.winding(pt) != 0).map(|f| f.index).or_else(|| {
        feats
            .iter()
            .rev()
            .find(|f| {
                f.bbox.inflate(tap, tap).contains(pt) && {
                    let r = f.bbox;
                    let dx = (pt.x - r.x0).abs().min((pt.x - r.x1).abs());
                    let dy = (pt.y - r.y0).abs().min((pt.y - r.y1).abs());
                    dx.min(dy) <= tap
                }
            })
            .map(|f| f.index)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    const CTX: Ctx = Ctx { tap: 4.0 };

    #[test]
    fn presses_grab_the_polygons_folds_corners_or_the_whole_shape() {
        let mut d = foldlings_core::design::Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Polygon { points: vec![[40., 60.], [100., 60.], [110., 150.], [30., 150.]] });
        let doc = Doc::new(d).expect("the trapezoid folds");
        let s = doc.solved_of(0)[0];
        let f = &doc.model.features()[s];
        let y = |role| {
            f.folds.iter().map(|&k| &doc.model.sketch.folds[k]).find(|fl| fl.role == role).map(|fl| fl.line.p0.y)
        };
        let (top, bottom) = (y(FoldRole::Top).expect("top fold"), y(FoldRole::Bottom).expect("bottom fold"));
        assert!(top < 105.0 && bottom > 105.0, "folds either side of the card's fold: {top} {bottom}");
        let g = grab_at(&doc, Some(0), [70., top + 1.0], 4.0).expect("a grab");
        assert_eq!(g, Grab::Fold { index: 0, side: Side::Top, y: top }, "grabbed at the top fold");
        assert_eq!(
            g.edit([70., top + 1.0], [71., top + 9.0]),
            CoreEdit::MoveFold { index: 0, side: Side::Top, y: top + 8.0 },
            "follows the pointer's travel down"
        );
        let g = grab_at(&doc, Some(0), [70., bottom - 1.0], 4.0).expect("a grab");
        assert_eq!(g, Grab::Fold { index: 0, side: Side::Bottom, y: bottom }, "grabbed at the bottom fold");
        let g = grab_at(&doc, Some(0), [101., 61.], 4.0).expect("a grab");
        assert_eq!(
            g,
            Grab::Corner { index: 0, corner: 1, from: [100., 60.], twin: false },
            "a corner before the fold near it"
        );
        assert_eq!(g.edit([101., 61.], [104., 59.]), CoreEdit::MoveCorner { index: 0, corner: 1, to: [103., 58.] });
        let g = grab_at(&doc, Some(0), [70., 125.], 4.0).expect("a grab");
        assert_eq!(g, Grab::Body { index: 0, twin: false }, "inside: the whole shape");
        assert_eq!(g.edit([70., 125.], [75., 128.]), CoreEdit::Move { index: 0, by: [5., 3.] }, "in x and y");
        assert_eq!(
            grab_at(&doc, None, [70., top], 4.0),
            Some(Grab::Body { index: 0, twin: false }),
            "unselected: a press on it grabs it whole"
        );
        assert_eq!(grab_at(&doc, Some(0), [5., 5.], 4.0), None, "a drag that starts on bare paper grabs nothing");
        assert_eq!(handles(&doc, 0).len(), 6, "four corners and two folds");
        // Taps: on a corner, remove it; on an edge, add one there; elsewhere, nothing.
        assert_eq!(corner_tap(&doc, Some(0), [40.5, 60.5], 4.0), Some(CoreEdit::RemoveCorner { index: 0, corner: 0 }));
        assert_eq!(
            corner_tap(&doc, Some(0), [70., 61.], 4.0),
            Some(CoreEdit::AddCorner { index: 0, after: 0, at: [70., 60.] })
        );
        assert_eq!(corner_tap(&doc, Some(0), [70., 110.], 4.0), None, "inside is a selection tap");
        assert_eq!(corner_tap(&doc, None, [40., 60.], 4.0), None, "nothing selected");
    }

    #[test]
    fn a_grab_on_a_mirror_twin_mirrors_the_travel() {
        let mut d = foldlings_core::design::Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [30., 105.] });
        d.set_options(0, foldlings_core::design::FeatureOptions { mirror: true, ..Default::default() });
        let doc = Doc::new(d).expect("a mirrored V-fold folds");
        let g = grab_at(&doc, Some(0), [118.5, 105.], 4.0).expect("the twin's point");
        assert_eq!(g, Grab::Point { index: 0, from: [30., 105.], twin: true });
        assert_eq!(
            g.edit([118., 105.], [113., 105.]),
            CoreEdit::MovePoint { index: 0, to: [35., 105.] },
            "5 mm left on the twin is 5 mm right on the feature"
        );
        let g = grab_at(&doc, Some(0), [98., 141.], 4.0).expect("the twin's cut end");
        assert_eq!(g, Grab::CutEnd { index: 0, end: End::Last, from: [50., 140.], twin: true });
    }

    #[test]
    fn select_taps_and_drags() {
        let (s, _) = SelectTool::Idle.step(ToolEvent::Down([10., 10.]), &CTX);
        let (_, e) = s.clone().step(ToolEvent::Up([11., 10.]), &CTX);
        assert_eq!(e, Some(Effect::SelectAt([10., 10.])));
        let (s, e) = s.step(ToolEvent::Move([10., 20.]), &CTX);
        assert_eq!(e, Some(Effect::Drag { at: [10., 10.], to: [10., 20.] }), "every move of the drag is shown");
        let (s, e) = s.step(ToolEvent::Move([10., 22.]), &CTX);
        assert_eq!(e, Some(Effect::Drag { at: [10., 10.], to: [10., 22.] }));
        assert_eq!(
            s.clone().step(ToolEvent::Up([10., 22.]), &CTX),
            (SelectTool::Idle, Some(Effect::DragEnd { at: [10., 10.], to: [10., 22.] }))
        );
        assert_eq!(
            s.step(ToolEvent::Cancel, &CTX),
            (SelectTool::Idle, Some(Effect::DragCancel)),
            "a pinch abandons the drag"
        );
    }
}
