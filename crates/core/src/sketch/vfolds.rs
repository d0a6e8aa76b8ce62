//! V-folds: a cut crossing one straight fold once and a point on that fold ([`crate::vfold`]).
//! Lengths in mm, y down.

use super::*;

impl Sketch {
    /// A V-fold: a cut crossing one fold once and a point on that fold.
    pub(super) fn add_vfold(&mut self, index: usize, cut: &[[f64; 2]], point: [f64; 2]) -> Result<(), Why> {
        let pts: Vec<Point> = cut.iter().map(|p| Point::new(p[0], p[1])).collect();
        if pts.len() < 2 {
            return Err(Reason::VFoldCutTooShort.into());
        }
        let segs: Vec<PathSeg> =
            vfold::polyline(&pts).into_iter().filter(|s| (s.end() - s.start()).hypot() > EPS).collect();
        if segs.is_empty() {
            return Err(Reason::VFoldCutTooShort.into());
        }
        let mut r = Rect::from_points(pts[0], pts[0]);
        for p in &pts {
            r = r.union_pt(*p);
        }
        r = r.union_pt(Point::new(point[0], point[1]));
        self.check_on_sheet(r, What::VFold)?;
        let mut crossed: Vec<usize> = vec![];
        for (i, piece) in self.pieces_near(r, 0.0) {
            let seg = PathSeg::Line(piece);
            if segs.iter().any(|s| !geom::intersections(s, &seg).is_empty()) && !crossed.contains(&i) {
                crossed.push(i);
            }
        }
        let driving = match crossed.as_slice() {
            [] => return Err(Reason::VFoldCrossesNoFold.into()),
            [one] => *one,
            many => {
                return Err(Reason::VFoldCrossesFolds { folds: many.len() }.into());
            }
        };
        let d = &self.folds[driving];
        let g = vfold::solve(d.line, d.sense, &segs, Point::new(point[0], point[1]), MIN_EDGE)?;
        // On another V-fold's diagonal (a nested V-fold), the point and the crossing keep clear
        // of that V-fold's point, where its folds meet.
        if let FoldRole::Diagonal(_) = d.role {
            let apex = d.line.p0;
            for (what, x) in [("point", g.p), ("cut", g.q)] {
                let gap = (x - apex).hypot();
                if gap < MIN_EDGE {
                    let why = Slanted::NearParentPoint { part: what, gap };
                    return Err(Why(Reason::Slanted { what: What::VFold, why }, vec![x, apex]));
                }
            }
        }
        let (tp, tq) = (d.t_of(g.p), d.t_of(g.q));
        let (t0, t1) = (tp.min(tq), tp.max(tq));
        if !d.visible_within(t0, t1).iter().any(|&(a, b)| a <= t0 + geom::T_EXACT && b >= t1 - geom::T_EXACT) {
            return Err(Reason::VFoldAcrossStretches.into());
        }
        let mut outline = BezPath::new();
        outline.move_to(g.p);
        outline.line_to(g.a_end);
        for s in &segs {
            match s {
                PathSeg::Line(l) => outline.line_to(l.p1),
                PathSeg::Quad(q) => outline.quad_to(q.p1, q.p2),
                PathSeg::Cubic(c) => outline.curve_to(c.p1, c.p2, c.p3),
            }
        }
        outline.close_path();
        let br = Shape::bounding_box(&outline);
        let over = self.check_overlaps(&outline, br)?;
        let (sense_a, sense_b, sense_m) = g.senses;
        let parent = d.owner;
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, br);
        let mut folds = vec![];
        let drive = self.drive_through(driving);
        for (line, sense, diag) in
            [(g.a, sense_a, Diagonal::A), (g.b, sense_b, Diagonal::B), (g.m, sense_m, Diagonal::M)]
        {
            let mut f =
                FoldLine { drive: drive.clone(), ..FoldLine::new(line, sense, Some(index), FoldRole::Diagonal(diag)) };
            if diag != Diagonal::M {
                f.joint = Joint::VDiagonal { phi: g.phi, theta_b: g.theta_b };
            }
            folds.push(self.add_fold(f));
        }
        self.push_feature(Feature {
            index,
            kind: Kind::VFold,
            outline,
            bbox: br,
            hole: false,
            parent,
            driving: Some(driving),
            folds,
            cuts: segs,
            depth,
            vfold: Some(Box::new(g)),
            over,
        });
        Ok(())
    }
}
