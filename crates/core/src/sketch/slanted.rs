//! Boxes and shapes standing on a slanted fold (a V-fold's diagonal, or a fold of a feature
//! standing on one), worked out in that fold's frame (module header of [`super`]). Lengths in
//! mm, y down.

use super::*;

/// What stands on a slanted fold ([`Sketch::add_slanted`]): a box dragged between two points,
/// or a polygon's or freeform's closed outline.
pub(super) enum OnSlanted {
    Box(Point, Point),
    Shape(BezPath),
}

impl Sketch {
    /// The slanted fold a box dragged from `a` to `b` stands on: the one visible fold piece its
    /// diagonal crosses, when that one is slanted (`None` when it crosses only horizontal folds,
    /// or none). Refused when the diagonal crosses a slanted fold and another fold.
    pub(super) fn slanted_fold_under(&self, a: Point, b: Point) -> Result<Option<usize>, Why> {
        let diag = PathSeg::Line(Line::new(a, b));
        let mut crossed: Vec<usize> = vec![];
        for (i, piece) in self.pieces_near(Rect::from_points(a, b), 0.0) {
            if !geom::intersections(&diag, &PathSeg::Line(piece)).is_empty() && !crossed.contains(&i) {
                crossed.push(i);
            }
        }
        let slanted = crossed.iter().filter(|&&i| !self.folds[i].is_horizontal()).count();
        match (crossed.as_slice(), slanted) {
            (_, 0) => Ok(None),
            ([one], 1) => Ok(Some(*one)),
            (many, _) => {
                Err(Reason::Slanted { what: What::Box, why: Slanted::AcrossFolds { folds: many.len() } }.into())
            }
        }
    }

    /// A box or shape standing on the slanted fold `k` (a V-fold's diagonal, or a fold of a
    /// feature standing on one), worked out in the fold's frame: turned so that the fold is
    /// horizontal (its start at the origin, its direction along +x, +y to its right as on the
    /// sheet), the box is the rectangle with the dragged diagonal and the shape is truncated as on
    /// a horizontal fold; the outline, folds and cuts are turned back onto the sheet. Every fold
    /// is parallel to `k`, so the three of them and `k` form a parallelogram in cross-section and
    /// each turns by as much as `k` does ([`FoldLine::drive`]).
    pub(super) fn add_slanted(&mut self, index: usize, kind: Kind, k: usize, on: OnSlanted) -> Result<(), Why> {
        let d = self.folds[k].clone();
        let len = d.line.length();
        let u = (d.line.p1 - d.line.p0) / len;
        let from_frame = Affine::translate(d.line.p0.to_vec2()) * Affine::rotate(u.y.atan2(u.x));
        let to_frame = from_frame.inverse();
        let name = match kind {
            Kind::Box => What::Box,
            Kind::Polygon => What::Polygon,
            _ => What::Shape,
        };
        let refused = |why: Slanted| Reason::Slanted { what: name, why };
        // In the frame: outline, (y, x0, x1) of the top, middle and bottom folds, side cuts, and
        // the driving fold's chord [x0, x1].
        let (outline_f, chords, cuts_f, chord) = match on {
            OnSlanted::Box(a, b) => {
                let (a, b) = (to_frame * a, to_frame * b);
                let r = Rect::from_points(a, b);
                if r.width() < MIN_EDGE || r.height() < MIN_EDGE {
                    return Err(refused(Slanted::TooSmall { along: r.width(), across: r.height() }).into());
                }
                let near = (-r.y0).min(r.y1);
                if near < MIN_EDGE {
                    let side = if -r.y0 < r.y1 { Side::Top } else { Side::Bottom };
                    let at = from_frame * Point::new(r.center().x, if side == Side::Top { r.y0 } else { r.y1 });
                    return Err(Why(refused(Slanted::NearFold { side, gap: near }), vec![at]));
                }
                let side = |x: f64| PathSeg::Line(Line::new((x, r.y0), (x, r.y1)));
                let chords = [(r.y0, r.x0, r.x1), (r.y0 + r.y1, r.x0, r.x1), (r.y1, r.x0, r.x1)];
                (r.to_path(0.1), chords, vec![side(r.x0), side(r.x1)], (r.x0, r.x1))
            }
            OnSlanted::Shape(shape) => {
                let shape_f = to_frame * shape;
                if !shape::spans(&shape_f, 0.0) {
                    return Err(refused(Slanted::TouchesOnly).into());
                }
                let t = shape::truncate_hinged(&shape_f, 0.0, None, None, MIN_EDGE, MIN_EDGE)?;
                let mut cuts = t.left.clone();
                cuts.extend(t.right.iter().copied());
                (t.outline.clone(), [t.top, t.middle, t.bottom], cuts, t.driving)
            }
        };
        let outline = from_frame * outline_f;
        let bbox = Shape::bounding_box(&outline);
        self.check_on_sheet(bbox, name)?;
        // It stands on one stretch of the fold, clear of its ends.
        let slack = MIN_EDGE / len;
        let (t0, t1) = (chord.0.min(chord.1) / len, chord.0.max(chord.1) / len);
        if !d
            .visible_within(t0, t1)
            .iter()
            .any(|&(a, b)| a + slack <= t0 + geom::T_EXACT && t1 - geom::T_EXACT <= b - slack)
        {
            return Err(refused(Slanted::PastEnd { from: d.line.p0, to: d.line.p1 }).into());
        }
        // And across no other fold.
        let segs: Vec<PathSeg> = outline.segments().collect();
        for (i, piece) in self.pieces_near(bbox, 0.0) {
            if i == k {
                continue;
            }
            let seg = PathSeg::Line(piece);
            if segs.iter().any(|s| !geom::intersections(s, &seg).is_empty()) || outline.winding(piece.eval(0.5)) != 0 {
                return Err(Why(refused(Slanted::MeetsFold { from: piece.p0, to: piece.p1 }), vec![piece.eval(0.5)]));
            }
        }
        let over = self.check_overlaps(&outline, bbox)?;
        let sense = d.sense;
        let parent = d.owner;
        let depth = parent.map_or(0, |p| self.features[p].depth) + 1;
        self.occlude_under(&outline, bbox);
        let drive = self.drive_through(k);
        let mut folds = vec![];
        for ((y, x0, x1), role, s) in [
            (chords[0], FoldRole::Top, sense),
            (chords[1], FoldRole::Middle, sense.opposite()),
            (chords[2], FoldRole::Bottom, sense),
        ] {
            let line = Line::new(from_frame * Point::new(x0, y), from_frame * Point::new(x1, y));
            let f = FoldLine { drive: drive.clone(), ..FoldLine::new(line, s, Some(index), role) };
            folds.push(self.add_fold(f));
        }
        self.push_feature(Feature {
            index,
            kind,
            outline,
            bbox,
            hole: false,
            parent,
            driving: Some(k),
            folds,
            cuts: cuts_f.into_iter().map(|c| from_frame * c).collect(),
            depth,
            vfold: None,
            over,
        });
        Ok(())
    }
}
