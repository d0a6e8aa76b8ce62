//! The card's area on screen as tiles (issue 17): a partial frame paints the background again
//! only where the card is or was, and the card seen at a slant is a diagonal strip, not the box
//! around it. Each plane's box, seen by the camera, is a convex polygon; the tiles it meets, both
//! frames' together, are merged into rectangles (runs of tiles in a row, runs alike in rows one
//! under another as one).
//!
//! Units: window pixels, y down; a rectangle's min is inclusive, its max exclusive. [`TILE`]
//! pixels square, counted from the viewport's corner; the last column and row are cut by its
//! edge. Tiles are conservative: a tile within `margin` pixels of a polygon is covered.

use bevy::math::{UVec2, Vec2};

/// The side of a tile (pixels): small enough to follow a slanted edge, large enough that a card
/// is a few dozen rectangles.
pub const TILE: u32 = 16;

/// A rectangle of window pixels (min inclusive, max exclusive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PxRect {
    pub min: UVec2,
    pub max: UVec2,
}

impl PxRect {
    pub fn is_empty(&self) -> bool {
        self.min.x >= self.max.x || self.min.y >= self.max.y
    }
    pub fn intersects(&self, o: &PxRect) -> bool {
        self.min.x < o.max.x && o.min.x < self.max.x && self.min.y < o.max.y && o.min.y < self.max.y
    }
    pub fn contains(&self, o: &PxRect) -> bool {
        self.min.cmple(o.min).all() && o.max.cmple(self.max).all()
    }
    pub fn union(&self, o: &PxRect) -> PxRect {
        PxRect { min: self.min.min(o.min), max: self.max.max(o.max) }
    }
    /// Its pixels.
    pub fn area(&self) -> u64 {
        if self.is_empty() { 0 } else { (self.max.x - self.min.x) as u64 * (self.max.y - self.min.y) as u64 }
    }
}

/// Which tiles of a viewport are covered.
#[derive(Clone, Debug, PartialEq)]
pub struct Tiles {
    viewport: PxRect,
    cols: u32,
    rows: u32,
    on: Vec<bool>,
}

impl Tiles {
    /// None of `viewport`'s tiles.
    pub fn new(viewport: PxRect) -> Tiles {
        let size = if viewport.is_empty() { UVec2::ZERO } else { viewport.max - viewport.min };
        let (cols, rows) = (size.x.div_ceil(TILE), size.y.div_ceil(TILE));
        Tiles { viewport, cols, rows, on: vec![false; (cols * rows) as usize] }
    }

    /// All of `viewport`'s tiles.
    pub fn all(viewport: PxRect) -> Tiles {
        let mut t = Tiles::new(viewport);
        t.on.fill(true);
        t
    }

    pub fn is_empty(&self) -> bool {
        !self.on.contains(&true)
    }

    /// The tile at column `c`, row `r`, cut by the viewport's edge.
    fn tile(&self, c: u32, r: u32) -> PxRect {
        let min = self.viewport.min + UVec2::new(c, r) * TILE;
        PxRect { min, max: (min + UVec2::splat(TILE)).min(self.viewport.max) }
    }

    /// The columns and rows (half-open) whose tiles meet the pixels from `lo` to `hi`.
    fn span(&self, lo: Vec2, hi: Vec2) -> Option<(UVec2, UVec2)> {
        let o = self.viewport.min.as_vec2();
        let first = ((lo - o) / TILE as f32).floor().max(Vec2::ZERO);
        let last = ((hi - o) / TILE as f32).ceil().min(Vec2::new(self.cols as f32, self.rows as f32));
        (first.x < last.x && first.y < last.y).then(|| (first.as_uvec2(), last.as_uvec2()))
    }

    /// Cover every tile that the convex hull of `points`, `margin` pixels more on every side,
    /// meets (a separating-axis test: the tile's axes and each edge's normal).
    pub fn cover_hull(&mut self, points: &[Vec2], margin: f32) {
        let hull = convex_hull(points);
        let Some(&first) = hull.first() else { return };
        let (mut lo, mut hi) = (first, first);
        for &p in &hull {
            (lo, hi) = (lo.min(p), hi.max(p));
        }
        let Some((from, to)) = self.span(lo - margin, hi + margin) else { return };
        // The tiles of that span meet the hull's box (the x and y axes); the hull's own axes are
        // its edges' normals, each with the hull's extent along it.
        let extent = |n: Vec2, pts: &mut dyn Iterator<Item = Vec2>| {
            pts.fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), p| (a.min(n.dot(p)), b.max(n.dot(p))))
        };
        let axes: Vec<(Vec2, (f32, f32))> = (0..hull.len())
            .map(|i| (hull[(i + 1) % hull.len()] - hull[i]).perp())
            .filter(|n| *n != Vec2::ZERO)
            .map(|n| (n, extent(n, &mut hull.iter().copied())))
            .collect();
        for r in from.y..to.y {
            for c in from.x..to.x {
                let t = self.tile(c, r);
                let (tlo, thi) = (t.min.as_vec2() - margin, t.max.as_vec2() + margin);
                let corners = [tlo, Vec2::new(thi.x, tlo.y), thi, Vec2::new(tlo.x, thi.y)];
                let apart = axes.iter().any(|&(n, (pa, pb))| {
                    let (ta, tb) = extent(n, &mut corners.iter().copied());
                    ta > pb || tb < pa
                });
                if !apart {
                    self.on[(r * self.cols + c) as usize] = true;
                }
            }
        }
    }

    /// Cover every tile that `rect` meets.
    pub fn cover_rect(&mut self, rect: PxRect) {
        if rect.is_empty() {
            return;
        }
        let Some((from, to)) = self.span(rect.min.as_vec2(), rect.max.as_vec2()) else { return };
        for r in from.y..to.y {
            for c in from.x..to.x {
                self.on[(r * self.cols + c) as usize] = true;
            }
        }
    }

    /// The covered tiles as disjoint rectangles: each row's runs of covered tiles, a run and the
    /// runs just like it in the rows under it as one rectangle.
    pub fn rects(&self) -> Vec<PxRect> {
        // (first column, last column + 1, first row) of the rectangles still open.
        let mut open: Vec<(u32, u32, u32)> = vec![];
        let mut out = vec![];
        for r in 0..=self.rows {
            let mut runs = vec![];
            if r < self.rows {
                let mut c = 0;
                while c < self.cols {
                    if self.on[(r * self.cols + c) as usize] {
                        let start = c;
                        while c < self.cols && self.on[(r * self.cols + c) as usize] {
                            c += 1;
                        }
                        runs.push((start, c));
                    } else {
                        c += 1;
                    }
                }
            }
            let mut next = vec![];
            for (a, b, top) in open.drain(..) {
                if let Some(i) = runs.iter().position(|&run| run == (a, b)) {
                    runs.remove(i);
                    next.push((a, b, top));
                } else {
                    let (min, max) = (self.tile(a, top).min, self.tile(b - 1, r - 1).max);
                    out.push(PxRect { min, max });
                }
            }
            next.extend(runs.into_iter().map(|(a, b)| (a, b, r)));
            open = next;
        }
        out
    }

    /// The box around the covered tiles (empty if none).
    pub fn bounds(&self) -> PxRect {
        let rects = self.rects();
        let Some(first) = rects.first() else { return PxRect { min: self.viewport.min, max: self.viewport.min } };
        rects.iter().fold(*first, |a, r| a.union(r))
    }
}

/// The convex hull of `points` (Andrew's monotone chain), counter-clockwise in a y-up frame, no
/// point repeated; fewer than three points for a segment or a point.
pub fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut p: Vec<Vec2> = points.iter().copied().filter(|v| v.is_finite()).collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<Vec2> = vec![];
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &v in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], v) <= 0.0 {
                hull.pop();
            }
            hull.push(v);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    fn px(x0: u32, y0: u32, x1: u32, y1: u32) -> PxRect {
        PxRect { min: UVec2::new(x0, y0), max: UVec2::new(x1, y1) }
    }

    /// Whether pixel (x, y) is in one of `rects`.
    fn covered(rects: &[PxRect], x: u32, y: u32) -> bool {
        rects.iter().any(|r| r.min.x <= x && x < r.max.x && r.min.y <= y && y < r.max.y)
    }

    #[test]
    fn the_hull_of_a_square_and_its_middle_is_the_square() {
        let pts = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y, Vec2::splat(0.5), Vec2::X];
        let h = convex_hull(&pts);
        assert_eq!(h.len(), 4, "four corners, the middle and the repeated corner left out: {h:?}");
        for c in [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y] {
            assert!(h.contains(&c), "corner {c} in {h:?}");
        }
        assert_eq!(convex_hull(&[Vec2::ZERO, Vec2::ONE, Vec2::splat(2.0)]).len(), 2, "collinear points: a segment");
        assert!(convex_hull(&[Vec2::NAN]).is_empty(), "a point that is not a number is left out");
    }

    #[test]
    fn a_slanted_strip_covers_its_tiles_and_far_fewer_than_its_box() {
        let vp = px(640, 48, 1280, 772);
        // A strip 40 px wide from (700, 700) to (1200, 200), as a slanted card half looks.
        let d = Vec2::new(500.0, -500.0).normalize().perp() * 20.0;
        let (a, b) = (Vec2::new(700.0, 700.0), Vec2::new(1200.0, 200.0));
        let strip = [a + d, a - d, b - d, b + d];
        let mut t = Tiles::new(vp);
        t.cover_hull(&strip, 2.0);
        let rects = t.rects();
        // Every pixel of the strip (sampled along it and across it) is covered.
        for i in 0..=100 {
            for j in -10..=10 {
                let p = a + (b - a) * (i as f32 / 100.0) + d * (j as f32 / 10.0);
                assert!(covered(&rects, p.x as u32, p.y as u32), "the strip's pixel {p} is in a rectangle");
            }
        }
        // Disjoint, tile-aligned, in the viewport.
        for (i, r) in rects.iter().enumerate() {
            assert!(vp.contains(r), "{r:?} in the viewport");
            assert!((r.min - vp.min) % TILE == UVec2::ZERO, "{r:?} starts on a tile");
            for s in &rects[i + 1..] {
                assert!(!r.intersects(s), "{r:?} and {s:?} are apart");
            }
        }
        let area: u64 = rects.iter().map(PxRect::area).sum();
        let bbox = t.bounds().area();
        assert!(area * 4 < bbox, "the tiles ({area} px) are under a quarter of the strip's box ({bbox} px)");
        // The strip is 40 × 707 px: the tiles are more, by what a staircase of 16 px tiles adds.
        assert!(area > 28_000 && area < 60_000, "the tiles cover {area} px");
        assert!(rects.len() < 48, "{} rectangles", rects.len());
        // Far from the strip: not covered.
        assert!(!covered(&rects, 700, 200) && !covered(&rects, 1200, 700), "the strip's empty corners are left out");
    }

    #[test]
    fn rects_merge_alike_runs_down_and_keep_rows_that_differ_apart() {
        let vp = px(0, 0, 100, 100);
        let mut t = Tiles::new(vp);
        assert!(t.is_empty() && t.rects().is_empty(), "nothing covered: no rectangles");
        // An L: two tiles wide for three rows, then four tiles wide for one row.
        t.cover_rect(px(0, 0, 32, 48));
        t.cover_rect(px(0, 48, 64, 64));
        assert_eq!(t.rects(), vec![px(0, 0, 32, 48), px(0, 48, 64, 64)]);
        // The last column and row are cut by the viewport's edge (100 = 6 × 16 + 4).
        let all = Tiles::all(vp).rects();
        assert_eq!(all, vec![vp], "all tiles: the viewport");
        let mut edge = Tiles::new(vp);
        edge.cover_rect(px(99, 99, 100, 100));
        assert_eq!(edge.rects(), vec![px(96, 96, 100, 100)]);
        // A rectangle met by a pixel covers its tile; outside the viewport, nothing.
        let mut one = Tiles::new(vp);
        one.cover_rect(px(17, 17, 18, 18));
        one.cover_rect(px(200, 200, 210, 210));
        assert_eq!(one.rects(), vec![px(16, 16, 32, 32)]);
        assert_eq!(one.bounds(), px(16, 16, 32, 32));
    }

    #[test]
    fn the_margin_reaches_the_next_tile_and_a_segment_still_covers() {
        let vp = px(0, 0, 64, 64);
        // A point 1 px left of the tile edge at x = 16: with a 2 px margin both tiles.
        let mut t = Tiles::new(vp);
        t.cover_hull(&[Vec2::new(15.0, 8.0)], 2.0);
        assert_eq!(t.rects(), vec![px(0, 0, 32, 16)]);
        let mut t = Tiles::new(vp);
        t.cover_hull(&[Vec2::new(15.0, 8.0)], 0.5);
        assert_eq!(t.rects(), vec![px(0, 0, 16, 16)]);
        // A plane seen edge-on (a segment) along the diagonal: the diagonal's tiles, not the box.
        let mut t = Tiles::new(vp);
        t.cover_hull(&[Vec2::new(1.0, 1.0), Vec2::new(63.0, 63.0)], 1.0);
        let r = t.rects();
        for i in 0..4 {
            assert!(covered(&r, i * 16 + 8, i * 16 + 8), "diagonal tile {i}");
        }
        assert!(!covered(&r, 56, 8) && !covered(&r, 8, 56), "the far corners are not covered: {r:?}");
    }
}
