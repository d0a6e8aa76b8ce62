//! Polygons and smoothed freeforms: a pop-up when the shape spans one fold (truncated to get its
//! folds, [`crate::shape`]), a hole when it spans none. Lengths in mm, y down.

use super::*;

impl Sketch {
    /// A polygon or smoothed freeform: a pop-up when it spans one fold (truncated to get its
    /// folds), a hole when it spans none.
    pub(super) fn add_shape(
        &mut self,
        index: usize,
        kind: Kind,
        shape: BezPath,
        options: FeatureOptions,
    ) -> Result<(), Why> {
        let r = Shape::bounding_box(&shape);
        let what = if kind == Kind::Polygon { What::Polygon } else { What::Shape };
        if r.width() < MIN_EDGE || r.height() < MIN_EDGE {
            return Err(Reason::TooSmall { what, width: r.width(), height: r.height() }.into());
        }
        self.check_on_sheet(r, what)?;
        let segs: Vec<PathSeg> = shape.segments().collect();
        let mut spans: Vec<usize> = vec![];
        let (mut meeting, mut slanted): (Vec<usize>, Vec<usize>) = (vec![], vec![]);
        for (i, piece) in self.pieces_near(r, 0.0) {
            let seg = PathSeg::Line(piece);
            let meets =
                segs.iter().any(|s| !geom::intersections(s, &seg).is_empty()) || shape.winding(piece.eval(0.5)) != 0;
            if !meets {
                continue;
            }
            if !meeting.contains(&i) {
                meeting.push(i);
            }
            if !self.folds[i].is_horizontal() {
                if !slanted.contains(&i) {
                    slanted.push(i);
                }
                continue;
            }
            if shape::spans(&shape, self.folds[i].line.p0.y) && !spans.contains(&i) {
                spans.push(i);
            }
        }
        if let Some(&k) = slanted.first() {
            if meeting.len() > 1 {
                return Err(Reason::Slanted { what, why: Slanted::MeetsOthers { others: meeting.len() - 1 } }.into());
            }
            if options.top_fold.is_some() || options.bottom_fold.is_some() {
                return Err(Reason::Slanted { what, why: Slanted::Dragged }.into());
            }
            return self.add_slanted(index, kind, k, OnSlanted::Shape(shape));
        }
        spans.sort_unstable();
        let spans = self.driving_choice(spans).map_err(|ys| {
            let at = ys.iter().map(|&y| Point::new(r.center().x, y)).collect();
            Why(Reason::SpansFolds { what, ys }, at)
        })?;
        let Some(&driving) = spans.first() else {
            if options.top_fold.is_some() || options.bottom_fold.is_some() {
                return Err(Reason::HoleHasNoFolds.into());
            }
            let over = self.check_overlaps(&shape, r)?;
            let parent = self.innermost_container(r);
            let depth = parent.map_or(0, |p| self.features[p].depth);
            self.occlude_under(&shape, r);
            self.push_feature(Feature {
                index,
                kind,
                outline: shape,
                bbox: r,
                hole: true,
                parent,
                driving: None,
                folds: vec![],
                cuts: segs,
                depth,
                vfold: None,
                over,
            });
            return Ok(());
        };
        let d = &self.folds[driving];
        let yd = d.line.p0.y;
        let t = shape::truncate_hinged(&shape, yd, options.top_fold, options.bottom_fold, MIN_EDGE, MIN_EDGE)?;
        let (t0, t1) = (d.t_of_x(t.driving.0), d.t_of_x(t.driving.1));
        let (t0, t1) = (t0.min(t1), t0.max(t1));
        if d.visible_within(t0, t1).is_empty() {
            return Err(Reason::PastFoldEnd { fold_y: yd }.into());
        }
        let outline = t.outline.clone();
        let tr = Shape::bounding_box(&outline);
        let over = self.check_overlaps(&outline, tr)?;
        let sense = d.sense;
        let parent = d.owner;
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, tr);
        let mut folds = vec![];
        for ((y, x0, x1), role, s) in [
            (t.top, FoldRole::Top, sense),
            (t.middle, FoldRole::Middle, sense.opposite()),
            (t.bottom, FoldRole::Bottom, sense),
        ] {
            let f = FoldLine {
                drive: self.drive_through(driving),
                ..FoldLine::new(Line::new((x0, y), (x1, y)), s, Some(index), role)
            };
            folds.push(self.add_fold(f));
        }
        let mut cuts = t.left.clone();
        cuts.extend(t.right.iter().copied());
        self.push_feature(Feature {
            index,
            kind,
            outline,
            bbox: tr,
            hole: false,
            parent,
            driving: Some(driving),
            folds,
            cuts,
            depth,
            vfold: None,
            over,
        });
        Ok(())
    }
}
