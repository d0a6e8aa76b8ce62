//! The card's planes drawn as a few skinned meshes (issue 17): each plane entity is a joint, and
//! one mesh holds the paper of every plane of one orientation (another, the outlines of all of
//! them), each vertex bound wholly to its plane's joint. So an opening card is three draws, not
//! two a plane: on a software renderer each draw cost about 40 µs of CPU (measured: the outlines
//! left out, 64 draws fewer, saved 2–3 CPU-ms a frame of Twenty towers).
//!
//! Plain geometry here (no Bevy but its mesh type): a plane's paper and outline in its flat frame
//! (x and z in mm, y = 0 the paper, the design side +Y), grouped by what draws them, at most
//! [`MAX_JOINTS`] planes a mesh (Bevy's limit for one skin: more planes, more meshes).

use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, Mesh, PrimitiveTopology, VertexAttributeValues};
use foldlings_core::model::Orientation;

/// The most joints (planes) one skinned mesh may have (`bevy::pbr::MAX_JOINTS`).
pub const MAX_JOINTS: usize = 256;

/// One plane's paper in its flat frame: triangles (counter-clockwise seen from +Y) and its
/// outline as line segments (pairs of points).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlanePaper {
    pub positions: Vec<[f32; 3]>,
    pub triangles: Vec<u32>,
    pub outline: Vec<[f32; 3]>,
}

impl PlanePaper {
    /// The box around the paper and its outline: (min, max) corners.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let mut it = self.positions.iter().chain(&self.outline);
        let first = *it.next()?;
        Some(it.fold((first, first), |(lo, hi), p| {
            (std::array::from_fn(|i| lo[i].min(p[i])), std::array::from_fn(|i| hi[i].max(p[i])))
        }))
    }
}

/// What one mesh draws: the paper of one orientation's planes, or the outlines.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Paper(Orientation),
    Outline,
}

/// One skinned mesh's contents: its joints (indices into the planes given to [`groups`]), and
/// for each vertex its position in its plane's flat frame and the joint it is bound to (an
/// index into `joints`); triangles for paper, segments (vertex pairs) for outlines.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub kind: Kind,
    pub joints: Vec<usize>,
    pub positions: Vec<[f32; 3]>,
    pub joint_of: Vec<u16>,
    /// Triangles (paper); empty for outlines, whose vertices are the segments' ends in pairs.
    pub triangles: Vec<u32>,
}

/// The planes (each with its orientation) grouped into meshes: the horizontal paper, the vertical
/// paper, then the outlines, each in planes' order, a new group after `max_joints` planes (at least
/// one). Planes with nothing of a kind are not joints of that kind's groups.
pub fn groups(planes: &[(Orientation, &PlanePaper)], max_joints: usize) -> Vec<Group> {
    let max_joints = max_joints.clamp(1, usize::from(u16::MAX));
    let kinds = [Kind::Paper(Orientation::Horizontal), Kind::Paper(Orientation::Vertical), Kind::Outline];
    let mut out: Vec<Group> = vec![];
    for kind in kinds {
        let mut current: Option<Group> = None;
        for (i, (orientation, paper)) in planes.iter().enumerate() {
            let verts = match kind {
                Kind::Paper(o) if o == *orientation && !paper.triangles.is_empty() => &paper.positions,
                Kind::Outline if !paper.outline.is_empty() => &paper.outline,
                _ => continue,
            };
            if current.as_ref().is_some_and(|g| g.joints.len() >= max_joints) {
                out.extend(current.take());
            }
            let g = current.get_or_insert_with(|| Group {
                kind,
                joints: vec![],
                positions: vec![],
                joint_of: vec![],
                triangles: vec![],
            });
            let (base, joint) = (g.positions.len() as u32, g.joints.len() as u16);
            g.joints.push(i);
            g.positions.extend_from_slice(verts);
            g.joint_of.extend(std::iter::repeat_n(joint, verts.len()));
            if matches!(kind, Kind::Paper(_)) {
                g.triangles.extend(paper.triangles.iter().map(|&t| base + t));
            }
        }
        out.extend(current);
    }
    out
}

impl Group {
    /// The group as a mesh skinned to its joints: each vertex wholly bound to its plane's joint,
    /// the normal the flat frame's +Y (the skin turns it with the plane).
    pub fn mesh(&self) -> Mesh {
        let n = self.positions.len();
        let topology = match self.kind {
            Kind::Paper(_) => PrimitiveTopology::TriangleList,
            Kind::Outline => PrimitiveTopology::LineList,
        };
        let mut mesh = Mesh::new(topology, RenderAssetUsages::default())
            .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, self.positions.clone())
            .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[0.0f32, 1.0, 0.0]; n])
            .with_inserted_attribute(
                Mesh::ATTRIBUTE_JOINT_INDEX,
                VertexAttributeValues::Uint16x4(self.joint_of.iter().map(|&j| [j, 0, 0, 0]).collect()),
            )
            .with_inserted_attribute(Mesh::ATTRIBUTE_JOINT_WEIGHT, vec![[1.0f32, 0.0, 0.0, 0.0]; n]);
        if matches!(self.kind, Kind::Paper(_)) {
            mesh.insert_indices(Indices::U32(self.triangles.clone()));
        }
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Orientation::{Horizontal as H, Vertical as V};

    /// A unit square at x0 (two triangles) with its four sides as outline.
    fn square(x0: f32) -> PlanePaper {
        let p = |x: f32, z: f32| [x0 + x, 0.0, z];
        let positions = vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        let outline = (0..4).flat_map(|i| [positions[i], positions[(i + 1) % 4]]).collect();
        PlanePaper { positions, triangles: vec![0, 2, 1, 0, 3, 2], outline }
    }

    #[test]
    fn each_vertex_stays_where_it_was_bound_to_its_own_plane() {
        let papers: Vec<PlanePaper> = (0..5).map(|i| square(10.0 * i as f32)).collect();
        let orient = [H, V, H, V, H];
        let planes: Vec<(Orientation, &PlanePaper)> = orient.iter().copied().zip(&papers).collect();
        let gs = groups(&planes, MAX_JOINTS);
        let kinds: Vec<Kind> = gs.iter().map(|g| g.kind).collect();
        assert_eq!(kinds, [Kind::Paper(H), Kind::Paper(V), Kind::Outline], "one mesh a kind for five planes");
        assert_eq!(gs[0].joints, [0, 2, 4], "the horizontal paper's joints are the horizontal planes");
        assert_eq!(gs[1].joints, [1, 3], "the vertical paper's joints are the vertical planes");
        assert_eq!(gs[2].joints, [0, 1, 2, 3, 4], "every plane has an outline");
        for g in &gs {
            assert_eq!(g.positions.len(), g.joint_of.len(), "{:?}: a joint for each vertex", g.kind);
            for (v, &j) in g.positions.iter().zip(&g.joint_of) {
                let plane = g.joints[usize::from(j)];
                let x0 = 10.0 * plane as f32;
                assert!(
                    (x0 - 1e-6..=x0 + 1.0 + 1e-6).contains(&v[0]),
                    "{:?}: vertex {v:?} is bound to plane {plane}, whose square starts at x = {x0}",
                    g.kind
                );
            }
            if let Kind::Paper(_) = g.kind {
                assert_eq!(g.triangles.len(), 6 * g.joints.len(), "{:?}: every plane's two triangles", g.kind);
                for t in g.triangles.chunks(3) {
                    let js: Vec<u16> = t.iter().map(|&i| g.joint_of[i as usize]).collect();
                    assert!(js.iter().all(|&j| j == js[0]), "a triangle's corners are one plane's: {js:?}");
                }
                let kept: Vec<[f32; 3]> = g.triangles[6..9].iter().map(|&i| g.positions[i as usize]).collect();
                let want: Vec<[f32; 3]> = [0, 2, 1].iter().map(|&i| papers[g.joints[1]].positions[i]).collect();
                assert_eq!(kept, want, "{:?}: the second plane's first triangle, corners in its order", g.kind);
            } else {
                assert!(g.triangles.is_empty() && g.positions.len() == 8 * 5, "outlines: four segments a plane");
            }
        }
    }

    #[test]
    fn more_planes_than_a_skin_holds_make_more_meshes_and_empty_planes_none() {
        let papers: Vec<PlanePaper> = (0..7).map(|i| square(i as f32 * 2.0)).collect();
        let mut planes: Vec<(Orientation, &PlanePaper)> = papers.iter().map(|p| (H, p)).collect();
        let empty = PlanePaper::default();
        planes.insert(3, (H, &empty));
        let gs = groups(&planes, 3);
        let joints: Vec<(Kind, Vec<usize>)> = gs.iter().map(|g| (g.kind, g.joints.clone())).collect();
        assert_eq!(
            joints,
            [
                (Kind::Paper(H), vec![0, 1, 2]),
                (Kind::Paper(H), vec![4, 5, 6]),
                (Kind::Paper(H), vec![7]),
                (Kind::Outline, vec![0, 1, 2]),
                (Kind::Outline, vec![4, 5, 6]),
                (Kind::Outline, vec![7]),
            ],
            "three planes a mesh at most, the empty plane (3) in none"
        );
        for g in &gs {
            assert!(g.joint_of.iter().all(|&j| usize::from(j) < g.joints.len()), "joint indices within the skin");
            assert!(g.triangles.iter().all(|&i| (i as usize) < g.positions.len()), "indices within the mesh");
        }
        assert!(groups(&[], MAX_JOINTS).is_empty(), "no planes, no meshes");
    }

    #[test]
    fn a_mesh_binds_every_vertex_wholly_to_one_joint() {
        let papers = [square(0.0), square(5.0)];
        let gs = groups(&[(V, &papers[0]), (V, &papers[1])], MAX_JOINTS);
        let mesh = gs[0].mesh();
        let Some(VertexAttributeValues::Uint16x4(j)) = mesh.attribute(Mesh::ATTRIBUTE_JOINT_INDEX) else {
            panic!("the paper mesh has joint indices");
        };
        let Some(VertexAttributeValues::Float32x4(w)) = mesh.attribute(Mesh::ATTRIBUTE_JOINT_WEIGHT) else {
            panic!("the paper mesh has joint weights");
        };
        assert_eq!(j.iter().map(|j| j[0]).collect::<Vec<_>>(), [0, 0, 0, 0, 1, 1, 1, 1], "the planes' joints in turn");
        assert!(w.iter().all(|w| *w == [1.0, 0.0, 0.0, 0.0]), "each vertex follows its joint alone");
        assert_eq!(mesh.indices().map(|i| i.len()), Some(12), "both planes' triangles");
        assert_eq!(gs[1].mesh().primitive_topology(), PrimitiveTopology::LineList, "outlines are lines");
        assert_eq!(papers[1].bounds(), Some(([5.0, 0.0, 0.0], [6.0, 0.0, 1.0])), "a plane's box");
    }
}
