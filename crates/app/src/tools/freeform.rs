//! The Freeform tool: one continuous drag, closed and committed on release.

use super::{Ctx, Effect, P, ToolEvent, ToolMachine, ToolPreview, sample};
use foldlings_core::design::FeatureSpec;

/// Freeform: one continuous drag, closed and committed on release.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum FreeformTool {
    #[default]
    Idle,
    Stroke(Vec<P>),
}

impl ToolMachine for FreeformTool {
    fn step(self, ev: ToolEvent, _ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match (self, ev) {
            (FreeformTool::Idle, Down(p)) => (FreeformTool::Stroke(vec![p]), None),
            (FreeformTool::Stroke(mut pts), Move(p)) => {
                sample(&mut pts, p);
                (FreeformTool::Stroke(pts), None)
            }
            (FreeformTool::Stroke(mut pts), Up(p)) => {
                sample(&mut pts, p);
                let fx = (pts.len() >= 3).then_some(Effect::Commit(FeatureSpec::Freeform { points: pts }));
                (FreeformTool::Idle, fx)
            }
            (_, Cancel) => (FreeformTool::Idle, None),
            (s, _) => (s, None),
        }
    }

    /// The stroke so far, as a cut.
    fn preview(&self) -> ToolPreview {
        let mut p = ToolPreview::default();
        if let FreeformTool::Stroke(pts) = self {
            p.cuts.push(pts.clone());
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const CTX: Ctx = Ctx { tap: 4.0 };

    #[test]
    fn freeform_is_one_drag() {
        let mut f = FreeformTool::Idle.step(ToolEvent::Down([0., 0.]), &CTX).0;
        for p in [[0.1, 0.], [5., 0.], [5., 5.]] {
            f = f.step(ToolEvent::Move(p), &CTX).0;
        }
        let (f, e) = f.step(ToolEvent::Up([0., 5.]), &CTX);
        assert_eq!(f, FreeformTool::Idle);
        assert_eq!(
            e,
            Some(Effect::Commit(FeatureSpec::Freeform { points: vec![[0., 0.], [5., 0.], [5., 5.], [0., 5.]] }))
        );
    }
}
