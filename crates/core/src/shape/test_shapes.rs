//! Shapes for the tests of [`super`]: polygons, spline circles, segments and self-crossings.

use super::*;

pub(super) fn poly(pts: &[(f64, f64)]) -> BezPath {
    let mut p = BezPath::new();
    if let Some(&first) = pts.first() {
        p.move_to(first);
        for &q in &pts[1..] {
            p.line_to(q);
        }
        p.close_path();
    }
    p
}

pub(super) fn circle_spline(cx: f64, cy: f64, r: f64, n: usize) -> BezPath {
    let pts: Vec<Point> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            Point::new(cx + r * a.cos(), cy + r * a.sin())
        })
        .collect();
    catmull_rom_closed(&pts, 0.5).expect("a circle of points makes a spline")
}

pub(super) fn segments(p: &BezPath) -> Vec<PathSeg> {
    p.segments().collect()
}

pub(super) fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// All self-intersections of a closed path, ignoring neighbours meeting at their shared end.
pub(super) fn self_hits(p: &BezPath) -> Vec<(usize, usize, Point)> {
    let segs = segments(p);
    let n = segs.len();
    let mut out = vec![];
    for i in 0..n {
        for j in (i + 1)..n {
            for (u, _) in geom::intersections(&segs[i], &segs[j]) {
                let q = segs[i].eval(u);
                let neighbour_end = (j == i + 1 && (q - segs[i].end()).hypot() < 1e-6)
                    || (i == 0 && j == n - 1 && (q - segs[i].start()).hypot() < 1e-6);
                if !neighbour_end {
                    out.push((i, j, q));
                }
            }
        }
    }
    out
}
