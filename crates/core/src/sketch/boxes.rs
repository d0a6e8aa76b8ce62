//! Boxes: a rectangle dragged across one fold (the parallelogram rule gives its middle fold), a
//! hole when it spans none. Lengths in mm, y down.

use super::*;

impl Sketch {
    pub(super) fn add_box(&mut self, index: usize, r: Rect) -> Result<(), Why> {
        if r.width() < EPS || r.height() < EPS {
            return Err(Reason::DegenerateBox { width: r.width(), height: r.height() }.into());
        }
        if r.width() < MIN_EDGE || r.height() < MIN_EDGE {
            return Err(Reason::TooSmall { what: What::Box, width: r.width(), height: r.height() }.into());
        }
        self.check_on_sheet(r, What::Box)?;
        let outline = r.to_path(0.1);
        let over = self.check_overlaps(&outline, r)?;

        // Folds the box spans: visible horizontal fold pieces strictly between its top and bottom.
        let mut spans: Vec<usize> = vec![];
        for (i, p) in self.pieces_near(r, MIN_EDGE) {
            let f = &self.folds[i];
            if !f.is_horizontal() {
                let seg = PathSeg::Line(p);
                if (0..4).any(|k| !geom::intersections(&seg, &rect_side(r, k)).is_empty()) || r.contains(p.p0) {
                    return Err(Reason::SlantedFold { what: What::Box }.into());
                }
                continue;
            }
            let (a, b) = (p.p0.x.min(p.p1.x), p.p0.x.max(p.p1.x));
            if !(a < r.x1 - EPS && b > r.x0 + EPS) {
                continue;
            }
            let y = f.line.p0.y;
            if y > r.y0 + EPS && y < r.y1 - EPS {
                if !spans.contains(&i) {
                    spans.push(i);
                }
            } else if ((y - r.y0).abs() < MIN_EDGE && (y - r.y0).abs() > EPS)
                || ((y - r.y1).abs() < MIN_EDGE && (y - r.y1).abs() > EPS)
            {
                let (side, edge) =
                    if (y - r.y0).abs() < (y - r.y1).abs() { (Side::Top, r.y0) } else { (Side::Bottom, r.y1) };
                // The place: the middle of the stretch where the edge runs beside the fold.
                let x = 0.5 * (a.max(r.x0) + b.min(r.x1));
                return Err(Why(
                    Reason::NearFold { side, gap: (y - edge).abs(), fold_y: y },
                    vec![Point::new(x, edge), Point::new(x, y)],
                ));
            }
        }
        spans.sort_unstable();
        let spans = self.driving_choice(spans).map_err(|ys| {
            let at = ys.iter().map(|&y| Point::new(r.center().x, y)).collect();
            Why(Reason::SpansFolds { what: What::Box, ys }, at)
        })?;
        let Some(&driving) = spans.first() else {
            // A hole in whatever plane holds it.
            let parent = self.innermost_container(r);
            let depth = parent.map_or(0, |p| self.features[p].depth);
            self.occlude_under(&outline, r);
            self.push_feature(Feature {
                index,
                kind: Kind::Box,
                outline,
                bbox: r,
                hole: true,
                parent,
                driving: None,
                folds: vec![],
                cuts: (0..4).map(|k| rect_side(r, k)).collect(),
                depth,
                vfold: None,
                over,
            });
            return Ok(());
        };
        let d = &self.folds[driving];
        // The box must lie across one visible piece of the fold.
        // Its sides must cross the fold it spans, or rest on earlier features drawn over it.
        let (t0, t1) = d.t_range(r);
        let on_fold = |x: f64| {
            let t = d.t_of_x(x);
            d.visible_within(t - geom::T_EXACT, t + geom::T_EXACT).iter().any(|&(a, b)| a <= t && t <= b)
        };
        let under = |x: f64| {
            let p = Point::new(x, d.line.p0.y);
            self.features.iter().any(|f| f.bbox.contains(p) && f.outline.winding(p) != 0)
        };
        if d.visible_within(t0, t1).is_empty() || !(on_fold(r.x0) || under(r.x0)) || !(on_fold(r.x1) || under(r.x1)) {
            // The place: the side that leaves the fold.
            let x = if on_fold(r.x0) || under(r.x0) { r.x1 } else { r.x0 };
            return Err(Why(Reason::PastFoldEnd { fold_y: d.line.p0.y }, vec![Point::new(x, d.line.p0.y)]));
        }
        let yd = d.line.p0.y;
        let sense = d.sense;
        let parent = d.owner;
        let ym = r.y0 + (r.y1 - yd);
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, r);
        let mut folds = vec![];
        let drive = self.drive_through(driving);
        for (y, role, s) in
            [(r.y0, FoldRole::Top, sense), (ym, FoldRole::Middle, sense.opposite()), (r.y1, FoldRole::Bottom, sense)]
        {
            let f = FoldLine {
                drive: drive.clone(),
                ..FoldLine::new(Line::new((r.x0, y), (r.x1, y)), s, Some(index), role)
            };
            folds.push(self.add_fold(f));
        }
        self.push_feature(Feature {
            index,
            kind: Kind::Box,
            outline,
            bbox: r,
            hole: false,
            parent,
            driving: Some(driving),
            folds,
            cuts: vec![rect_side(r, 1), rect_side(r, 3)],
            depth,
            vfold: None,
            over,
        });
        Ok(())
    }
}
