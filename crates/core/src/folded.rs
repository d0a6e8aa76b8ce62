//! The card as a mesh of polygons at one opening angle: vertices shared only where the paper
//! joins (along folds), each side of a cut with its own vertices, curves flattened. This is what
//! the FOLD exporter writes and what the invariant check examines.

use crate::geom;
use crate::kinematics::{self, Pose};
use crate::model::{EdgeKind, Model};
use crate::motion::Sense;
use glam::DVec3;
use kurbo::Point;

/// FOLD edge assignment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Assign {
    Border,
    Cut,
    Mountain,
    Valley,
}

impl Assign {
    pub fn letter(self) -> &'static str {
        match self {
            Assign::Border => "B",
            Assign::Cut => "C",
            Assign::Mountain => "M",
            Assign::Valley => "V",
        }
    }
}

#[derive(Clone, Debug)]
pub struct MeshEdge {
    pub a: usize,
    pub b: usize,
    pub assign: Assign,
    /// Degrees, + valley, − mountain; 0 for cuts and borders.
    pub angle: f64,
}

#[derive(Clone, Debug)]
pub struct Mesh {
    pub theta: f64,
    pub v2: Vec<Point>,
    pub v3: Vec<DVec3>,
    pub edges: Vec<MeshEdge>,
    /// Counter-clockwise (in the sheet's y-down coordinates as drawn, positive shoelace area)
    /// rings; a plane with holes is joined to them by bridges (keyhole polygons).
    pub faces: Vec<Vec<usize>>,
    /// The plane each face is.
    pub face_plane: Vec<usize>,
}

/// Build the mesh of a solved model at an opening angle, with curves flattened within `tol`.
pub fn mesh(m: &Model, theta: f64, tol: f64) -> Mesh {
    let pose = kinematics::pose(m, theta);
    mesh_with_pose(m, &pose, tol)
}

pub fn mesh_with_pose(m: &Model, pose: &Pose, tol: f64) -> Mesh {
    let g = &m.graph;
    let paper = |f: Option<usize>| f.is_some_and(|f| !m.planes[f].hole);
    // Capacities: about one corner per half-edge, and as many points again along curves.
    let mut v2: Vec<Point> = Vec::with_capacity(2 * g.halves.len());
    let mut v3: Vec<DVec3> = Vec::with_capacity(2 * g.halves.len());
    // Corner vertex of the face left of each half-edge, at its origin.
    let mut corner = vec![usize::MAX; g.halves.len()];
    for (v, list) in g.around.iter().enumerate() {
        let k = list.len();
        if k == 0 {
            continue;
        }
        let is_fold = |h: usize| matches!(g.edges[h / 2].tag.kind, EdgeKind::Fold(_));
        // Wedge i lies left of outgoing half-edge list[i]; wedges i-1 and i are split by list[i].
        let start = (0..k).find(|&i| !is_fold(list[i])).unwrap_or(0);
        let mut prev: Option<usize> = None;
        for step in 0..k {
            let i = (start + step) % k;
            let h = list[i];
            let face = g.halves[h].face;
            if !paper(face) {
                prev = None;
                continue;
            }
            let joined = step > 0 && is_fold(h) && prev.is_some();
            let id = if joined {
                prev.unwrap()
            } else {
                let id = v2.len();
                v2.push(g.vertices[v]);
                v3.push(pose.world(face.unwrap(), g.vertices[v]));
                id
            };
            corner[h] = id;
            prev = Some(id);
        }
    }

    // Chains of mesh vertices along each half-edge (left side), shared for folds.
    let mut chain: Vec<Vec<usize>> = vec![vec![]; g.halves.len()];
    let mut edges: Vec<MeshEdge> = Vec::with_capacity(2 * g.halves.len());
    for (e, edge) in g.edges.iter().enumerate() {
        let (h0, h1) = (2 * e, 2 * e + 1);
        let (l0, l1) = (paper(g.halves[h0].face), paper(g.halves[h1].face));
        let end0 = |h: usize| (corner[h], corner[g.halves[h].next]);
        match edge.tag.kind {
            EdgeKind::Fold(fl) if l0 && l1 => {
                let fold = &m.sketch.folds[fl];
                let (a, b) = end0(h0);
                chain[h0] = vec![a, b];
                chain[h1] = vec![b, a];
                let assign = if fold.sense == Sense::Valley { Assign::Valley } else { Assign::Mountain };
                edges.push(MeshEdge { a, b, assign, angle: kinematics::fold_angle(fold, pose.theta) });
            }
            _ => {
                let both = l0 && l1 && !matches!(edge.tag.kind, EdgeKind::Border);
                for (h, left) in [(h0, l0), (h1, l1)] {
                    if !left {
                        continue;
                    }
                    let face = g.halves[h].face.unwrap();
                    let (a, b) = end0(h);
                    let pts = g.half_flattened(h, tol);
                    let mut ids = Vec::with_capacity(pts.len());
                    ids.push(a);
                    for p in &pts[1..pts.len() - 1] {
                        ids.push(v2.len());
                        v2.push(*p);
                        v3.push(pose.world(face, *p));
                    }
                    ids.push(b);
                    for w in ids.windows(2) {
                        let assign = if both { Assign::Cut } else { Assign::Border };
                        edges.push(MeshEdge { a: w[0], b: w[1], assign, angle: 0.0 });
                    }
                    chain[h] = ids;
                }
            }
        }
    }

    let mut faces = vec![];
    let mut face_plane = vec![];
    for p in m.paper() {
        let face = &g.faces[p];
        let ring_ids = |start: usize| -> Vec<usize> {
            let mut out = vec![];
            for h in g.ring(start) {
                let c = &chain[h];
                out.extend_from_slice(&c[..c.len() - 1]);
            }
            out
        };
        let mut poly = ring_ids(face.outer);
        for &hole in &face.holes {
            let ring = ring_ids(hole);
            poly = bridge(&v2, poly, ring);
        }
        faces.push(poly);
        face_plane.push(p);
    }
    Mesh { theta: pose.theta, v2, v3, edges, faces, face_plane }
}

/// Join a hole ring into a polygon with a two-way bridge between mutually visible vertices.
fn bridge(v2: &[Point], poly: Vec<usize>, hole: Vec<usize>) -> Vec<usize> {
    let segs: Vec<(Point, Point)> = poly
        .iter()
        .zip(poly.iter().cycle().skip(1))
        .chain(hole.iter().zip(hole.iter().cycle().skip(1)))
        .map(|(&a, &b)| (v2[a], v2[b]))
        .collect();
    let crosses = |a: Point, b: Point| {
        segs.iter().any(|&(p, q)| {
            let shares = [p, q].iter().any(|&x| (x - a).hypot() < geom::LEN_ZERO || (x - b).hypot() < geom::LEN_ZERO);
            !shares && geom::segment_distance(kurbo::Line::new(a, b), kurbo::Line::new(p, q)) < geom::LEN_ZERO
        })
    };
    let mut best: Option<(f64, usize, usize)> = None;
    for (j, &hv) in hole.iter().enumerate() {
        for (i, &pv) in poly.iter().enumerate() {
            let d = (v2[hv] - v2[pv]).hypot();
            if best.is_none_or(|b| d < b.0) && !crosses(v2[pv], v2[hv]) {
                best = Some((d, i, j));
            }
        }
    }
    let (_, i, j) = best.unwrap_or((0.0, 0, 0));
    let mut out = poly[..=i].to_vec();
    out.extend(hole[j..].iter().chain(hole[..=j].iter()));
    out.extend_from_slice(&poly[i..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, FeatureSpec};

    #[test]
    fn cut_sides_get_their_own_vertices_and_folds_share() {
        let mut d = Design::new(148.0, 210.0);
        // top 80, bottom 125: middle at 80 + (125 - 105) = 100, off the driving fold.
        d.features.push(FeatureSpec::Box { from: [44., 80.], to: [104., 125.] });
        let m = Model::solve(&d).unwrap();
        let mesh = mesh(&m, 90.0, 0.05);
        assert_eq!(mesh.faces.len(), 4, "four planes");
        let count = |a: Assign| mesh.edges.iter().filter(|e| e.assign == a).count();
        // Side cuts: each split at the middle and driving folds into 3 pieces, two sides each.
        assert_eq!(count(Assign::Cut), 2 * 2 * 3, "cuts doubled");
        assert_eq!(count(Assign::Valley), 2 + 2, "master fold in two pieces, top and bottom folds");
        assert_eq!(count(Assign::Mountain), 1, "middle fold");
        // The point (44, 105) on the left cut is two vertices: backdrop/base side and box side.
        let at = mesh.v2.iter().filter(|p| (p.x - 44.0).abs() < 1e-9 && (p.y - 105.0).abs() < 1e-9).count();
        assert_eq!(at, 2, "one vertex per side of the cut");
        for e in &mesh.edges {
            if matches!(e.assign, Assign::Mountain | Assign::Valley) {
                assert!((e.angle.abs() - 90.0).abs() < 1e-9, "every fold turns 90° at 90°: {}", e.angle);
            }
        }
    }

    #[test]
    fn a_plane_with_a_hole_is_a_keyhole() {
        let mut d = Design::new(148.0, 210.0);
        d.features.push(FeatureSpec::Box { from: [10., 10.], to: [30., 30.] });
        let m = Model::solve(&d).unwrap();
        let mesh = mesh(&m, 90.0, 0.05);
        assert_eq!(mesh.faces.len(), 2, "the hole is not a face");
        let big = mesh.faces.iter().max_by_key(|f| f.len()).unwrap();
        let area = geom::ring_area(&big.iter().map(|&i| mesh.v2[i]).collect::<Vec<_>>());
        assert!(
            (area.abs() - (148.0 * 105.0 - 400.0)).abs() < 1e-6,
            "keyhole area is the backdrop less the hole: {area}"
        );
    }
}
