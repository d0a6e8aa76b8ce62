//! The Box tool: drag one diagonal; the box is committed on release.

use super::{Ctx, Effect, P, ToolEvent, ToolMachine, ToolPreview};
use foldlings_core::design::FeatureSpec;

/// Box: drag one diagonal. Commits on release if both sides are at least `MIN_SIDE`.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum BoxTool {
    #[default]
    Idle,
    Dragging {
        from: P,
        to: P,
    },
}

pub const MIN_SIDE: f64 = 1.0;

impl ToolMachine for BoxTool {
    fn step(self, ev: ToolEvent, _ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (BoxTool::Idle, Down(p)) => (BoxTool::Dragging { from: p, to: p }, None),
            (BoxTool::Dragging { from, .. }, Move(p)) => (BoxTool::Dragging { from, to: p }, None),
            (BoxTool::Dragging { from, .. }, Up(to)) => {
                let big = (to[0] - from[0]).abs() >= MIN_SIDE && (to[1] - from[1]).abs() >= MIN_SIDE;
                let fx = [from[0].min(to[0]), from[1].min(to[1])];
                let tx = [from[0].max(to[0]), from[1].max(to[1])];
                (BoxTool::Idle, big.then_some(Effect::Commit(FeatureSpec::Box { from: fx, to: tx })))
            }
            (_, Cancel) => (BoxTool::Idle, None),
            (s, _) => (s, None),
        }
    }

    /// While dragging: the two sides as cuts, the top and bottom as folds.
    fn preview(&self) -> ToolPreview {
        let mut p = ToolPreview::default();
        if let BoxTool::Dragging { from, to } = self {
            let (x0, x1) = (from[0].min(to[0]), from[0].max(to[0]));
            let (y0, y1) = (from[1].min(to[1]), from[1].max(to[1]));
            p.cuts.push(vec![[x0, y0], [x0, y1]]);
            p.cuts.push(vec![[x1, y0], [x1, y1]]);
            p.folds.push(([x0, y0], [x1, y0]));
            p.folds.push(([x0, y1], [x1, y1]));
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const CTX: Ctx = Ctx { tap: 4.0 };

    #[test]
    fn box_commits_normalised_diagonal_on_release() {
        let (s, e) = BoxTool::Idle.step(ToolEvent::Down([50., 120.]), &CTX);
        assert!(e.is_none());
        let (s, e) = s.step(ToolEvent::Move([30., 80.]), &CTX);
        assert_eq!(s, BoxTool::Dragging { from: [50., 120.], to: [30., 80.] });
        assert!(e.is_none(), "no commit while dragging");
        let (s, e) = s.step(ToolEvent::Up([30., 80.]), &CTX);
        assert_eq!(s, BoxTool::Idle);
        assert_eq!(e, Some(Effect::Commit(FeatureSpec::Box { from: [30., 80.], to: [50., 120.] })));
    }

    #[test]
    fn box_tap_or_cancel_commits_nothing() {
        let (s, _) = BoxTool::Idle.step(ToolEvent::Down([50., 120.]), &CTX);
        let (_, e) = s.clone().step(ToolEvent::Up([50.2, 120.]), &CTX);
        assert_eq!(e, None, "a tap is not a box");
        let (s, e) = s.step(ToolEvent::Cancel, &CTX);
        assert_eq!((s, e), (BoxTool::Idle, None));
    }
}
