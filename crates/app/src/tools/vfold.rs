//! The V-fold tool: drag the cut (crossing a fold), then tap the point on the fold.

use super::{Ctx, Effect, P, ToolEvent, ToolMachine, ToolPreview, sample};
use crate::doc::Doc;
use foldlings_core::design::FeatureSpec;
use foldlings_core::geom;
use foldlings_core::sketch::FoldRole;

/// V-fold: drag the cut (crossing a fold), then tap the point on the fold.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum VfoldTool {
    #[default]
    Idle,
    Cutting(Vec<P>),
    /// The cut is drawn; waiting for the tap on the fold. The second field is where the
    /// mouse hovers or the finger rests (the preview marks the point there, snapped to the fold).
    Point(Vec<P>, Option<P>),
}

impl ToolMachine for VfoldTool {
    fn step(self, ev: ToolEvent, _ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (VfoldTool::Idle, Down(p)) => (VfoldTool::Cutting(vec![p]), None),
            (VfoldTool::Cutting(mut c), Move(p)) => {
                sample(&mut c, p);
                (VfoldTool::Cutting(c), None)
            }
            (VfoldTool::Cutting(mut c), Up(p)) => {
                sample(&mut c, p);
                if c.len() >= 2 { (VfoldTool::Point(c, None), None) } else { (VfoldTool::Idle, None) }
            }
            (VfoldTool::Point(c, _), Hover(p) | Down(p) | Move(p)) => (VfoldTool::Point(c, Some(p)), None),
            (VfoldTool::Point(c, _), Up(p)) => {
                (VfoldTool::Idle, Some(Effect::Commit(FeatureSpec::Vfold { cut: c, point: p })))
            }
            (_, Cancel) => (VfoldTool::Idle, None),
            (s, _) => (s, None),
        }
    }

    /// The cut as it is drawn; once drawn, the point where the pointer is (the sketch snaps it
    /// onto the fold, [`vfold_apex`]).
    fn preview(&self) -> ToolPreview {
        let mut p = ToolPreview::default();
        match self {
            VfoldTool::Idle => {}
            VfoldTool::Cutting(c) => p.cuts.push(c.clone()),
            VfoldTool::Point(c, at) => {
                p.cuts.push(c.clone());
                p.apex = at.map(|a| (c.clone(), a));
            }
        }
        p
    }
}

/// Where a V-fold's point would land for a pointer at `at`: its foot on the visible fold that
/// the cut crosses, nearest to `at` (`None`: the cut crosses no fold, or the foot is off it).
pub fn vfold_apex(doc: &Doc, cut: &[P], at: P) -> Option<P> {
    use kurbo::{Line, ParamCurve, ParamCurveNearest, Point};
    let pt = |p: &P| Point::new(p[0], p[1]);
    let pieces: Vec<Line> = cut.windows(2).map(|w| Line::new(pt(&w[0]), pt(&w[1]))).collect();
    let crosses = |l: &Line| pieces.iter().any(|c| !kurbo::PathSeg::Line(*c).intersect_line(*l).is_empty());
    doc.model
        .sketch
        .folds
        .iter()
        .filter(|f| matches!(f.role, FoldRole::Master | FoldRole::Top | FoldRole::Middle | FoldRole::Bottom))
        .flat_map(|f| f.visible.iter().map(move |&(a, b)| Line::new(f.line.eval(a), f.line.eval(b))))
        .filter(|l| crosses(l))
        .map(|l| {
            let n = l.nearest(pt(&at), geom::NEAREST_ACC);
            (n.distance_sq, l.eval(n.t))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, p)| [p.x, p.y])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tools::Tool;
    const CTX: Ctx = Ctx { tap: 4.0 };

    #[test]
    fn vfold_needs_the_tap_after_its_cut() {
        let v = VfoldTool::Idle.step(ToolEvent::Down([50., 70.]), &CTX).0;
        let v = v.step(ToolEvent::Move([50., 140.]), &CTX).0;
        let (v, e) = v.step(ToolEvent::Up([50., 140.]), &CTX);
        assert!(e.is_none(), "cut alone does not commit");
        assert_eq!(v, VfoldTool::Point(vec![[50., 70.], [50., 140.]], None));
        let v = v.step(ToolEvent::Down([80., 105.]), &CTX).0;
        let (_, e) = v.step(ToolEvent::Up([80., 105.]), &CTX);
        assert_eq!(
            e,
            Some(Effect::Commit(FeatureSpec::Vfold { cut: vec![[50., 70.], [50., 140.]], point: [80., 105.] }))
        );
    }

    #[test]
    fn vfold_point_is_previewed_on_the_fold_with_its_diagonals() {
        let doc = Doc::new(foldlings_core::design::Design::new(148.0, 210.0)).expect("a blank card solves");
        let cut = vec![[50., 70.], [50., 140.]];
        let t = Tool::Vfold(VfoldTool::Point(cut.clone(), None));
        assert_eq!(t.preview().apex, None, "no marker before the pointer is seen");
        let (t, e) = t.step(ToolEvent::Hover([80., 99.]), &CTX);
        assert!(e.is_none(), "hovering commits nothing");
        let (c, at) = t.preview().apex.expect("a marker follows the pointer");
        assert_eq!((c, at), (cut.clone(), [80., 99.]));
        let apex = vfold_apex(&doc, &cut, at).expect("the cut crosses the master fold");
        assert!(
            (apex[0] - 80.0).abs() < 1e-9 && (apex[1] - 105.0).abs() < 1e-9,
            "snapped onto the fold at y = 105: {apex:?}"
        );
        assert_eq!(vfold_apex(&doc, &[[50., 20.], [50., 60.]], at), None, "a cut that crosses no fold has no point");
        // A finger resting before lifting moves the marker too.
        let (t, _) = t.step(ToolEvent::Down([90., 110.]), &CTX);
        assert_eq!(t.preview().apex.map(|a| a.1), Some([90., 110.]));
    }
}
