//! The Polygon tool: tap the corners, drag a corner's control circle to move it, tap the first
//! corner to close and commit.

use super::{Ctx, Effect, P, ToolEvent, ToolMachine, ToolPreview, dist};
use foldlings_core::design::FeatureSpec;

/// Polygon: tap points; drag a vertex's control circle to move it; tap the first point to close.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolygonTool {
    pub points: Vec<P>,
    /// The vertex being dragged and where the press began.
    pub grab: Option<(usize, P)>,
    /// A press on empty paper (becomes a vertex on release).
    pub press: Option<P>,
    /// Where the mouse hovers: the preview draws the next edge to it.
    pub hover: Option<P>,
}

impl ToolMachine for PolygonTool {
    fn step(mut self, ev: ToolEvent, ctx: &Ctx) -> (Self, Option<Effect>) {
        use ToolEvent::*;
        match ev {
            Hover(p) => {
                self.hover = Some(p);
                (self, None)
            }
            Down(p) => {
                self.hover = None;
                match self.points.iter().position(|&q| dist(q, p) <= ctx.tap) {
                    Some(i) => self.grab = Some((i, p)),
                    None => self.press = Some(p),
                }
                (self, None)
            }
            Move(p) => {
                if let Some((i, _)) = self.grab {
                    self.points[i] = p;
                }
                (self, None)
            }
            Up(p) => {
                if let Some((i, start)) = self.grab.take() {
                    let tapped = dist(start, p) <= ctx.tap;
                    if i == 0 && tapped && self.points.len() >= 3 {
                        let pts = std::mem::take(&mut self.points);
                        return (PolygonTool::default(), Some(Effect::Commit(FeatureSpec::Polygon { points: pts })));
                    }
                } else if self.press.take().is_some() {
                    self.points.push(p);
                }
                (self, None)
            }
            Cancel => (PolygonTool::default(), None),
        }
    }

    /// The open outline (with the edge to the hovering mouse) as a cut, and a control circle at
    /// every vertex.
    fn preview(&self) -> ToolPreview {
        let mut line = self.points.clone();
        if let (Some(h), false) = (self.hover, self.points.is_empty()) {
            line.push(h);
        }
        ToolPreview { cuts: vec![line], handles: self.points.clone(), ..ToolPreview::default() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tools::{BoxTool, Tool};
    const CTX: Ctx = Ctx { tap: 4.0 };

    #[test]
    fn polygon_closes_by_tapping_first_point_and_vertices_drag() {
        let mut t = PolygonTool::default();
        for p in [[10., 10.], [40., 10.], [40., 40.]] {
            t = t.step(ToolEvent::Down(p), &CTX).0;
            let (n, e) = t.step(ToolEvent::Up(p), &CTX);
            assert!(e.is_none());
            t = n;
        }
        assert_eq!(t.points.len(), 3);
        // Drag vertex 1 to a new place: no new vertex.
        t = t.step(ToolEvent::Down([41., 11.]), &CTX).0;
        t = t.step(ToolEvent::Move([60., 10.]), &CTX).0;
        t = t.step(ToolEvent::Up([60., 10.]), &CTX).0;
        assert_eq!(t.points, vec![[10., 10.], [60., 10.], [40., 40.]]);
        t = t.step(ToolEvent::Down([11., 9.]), &CTX).0;
        let (t, e) = t.step(ToolEvent::Up([11., 9.]), &CTX);
        assert_eq!(e, Some(Effect::Commit(FeatureSpec::Polygon { points: vec![[10., 10.], [60., 10.], [40., 40.]] })));
        assert_eq!(t, PolygonTool::default());
    }

    #[test]
    fn polygon_preview_runs_to_the_hovering_mouse() {
        let t = Tool::Polygon(PolygonTool::default());
        let (t, _) = t.step(ToolEvent::Hover([5., 5.]), &CTX);
        assert_eq!(t.preview().cuts, vec![Vec::<P>::new()], "no edge before the first vertex");
        let (t, _) = t.step(ToolEvent::Down([10., 10.]), &CTX);
        let (t, _) = t.step(ToolEvent::Up([10., 10.]), &CTX);
        let (t, _) = t.step(ToolEvent::Hover([30., 12.]), &CTX);
        assert_eq!(t.preview().cuts, vec![vec![[10., 10.], [30., 12.]]]);
        assert_eq!(t.preview().handles, vec![[10., 10.]], "a control circle at the vertex");
        let b = Tool::Box(BoxTool::Idle);
        assert_eq!(b.clone().step(ToolEvent::Hover([1., 1.]), &CTX), (b, None), "hover does not start a box");
    }
}
