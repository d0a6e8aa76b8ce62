//! The solved model as entities. Rebuilt (in [`AppSet::Solve`](super::schedule::AppSet::Solve), after the
//! edit is applied) only when the design's revision changes.
//!
//! Hierarchy:
//! - [`CardRoot`] — the master card; its [`Parts`] are the backdrop, base and master edges.
//! - Feature entities ([`FeatureNode`]); [`DrawnOn`] points at the feature whose fold drives
//!   it (relationship target [`SubFeatures`]); [`PartOf`] ties planes and edges to their feature
//!   (target [`Parts`]).
//! - 3D: the base is a child of the card root; every other paper plane is a child (`ChildOf`) of
//!   a [`Joint`] entity, itself a child of the parent plane. The joint's `Transform` is the
//!   rotation about the fold the plane hangs from, so Bevy's transform propagation does the
//!   forward kinematics. Holes are children of the plane they are cut from.

use super::doc::Doc;
use super::opening::Opening;
use super::schedule::AppSet;
use bevy::prelude::*;
use foldlings_core::kinematics;
use foldlings_core::model::{EdgeKind, Orientation};
use foldlings_core::sketch::FoldLine;

/// The master card (root of the plane hierarchy).
#[derive(Component, Debug)]
pub struct CardRoot;

#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct FeatureNode {
    pub index: usize,
    pub hole: bool,
    pub depth: usize,
}

/// A feature drawn on another feature (across that feature's fold).
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
#[relationship(relationship_target = SubFeatures)]
pub struct DrawnOn(pub Entity);

#[derive(Component, Debug, Default)]
#[relationship_target(relationship = DrawnOn)]
pub struct SubFeatures(Vec<Entity>);

impl SubFeatures {
    pub fn entities(&self) -> &[Entity] {
        &self.0
    }
}

/// A plane or edge belonging to a feature (or to the card root).
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
#[relationship(relationship_target = Parts)]
pub struct PartOf(pub Entity);

#[derive(Component, Debug, Default)]
#[relationship_target(relationship = PartOf)]
pub struct Parts(Vec<Entity>);

impl Parts {
    pub fn entities(&self) -> &[Entity] {
        &self.0
    }
}

#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct PlaneNode {
    /// Index into `model.planes` (= graph face).
    pub index: usize,
    pub hole: bool,
    pub feature: Option<usize>,
}

/// Orientation at 90°, propagated down the hierarchy in [`AppSet::Orientation`].
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub struct Facing(pub Orientation);

/// The hinge a plane hangs from: a rotation about `fold` relative to the parent plane.
#[derive(Component, Debug, Clone)]
pub struct Joint {
    pub fold: FoldLine,
    pub fold_index: usize,
    /// A point of the child plane (decides which way the fold turns).
    pub child_point: kurbo::Point,
    pub half_height: f64,
}

#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct EdgeNode {
    pub index: usize,
    pub kind: EdgeKind,
}

/// Everything spawned for one revision (despawned on the next).
#[derive(Component, Debug)]
pub struct Spawned;

/// The revision the entities show.
#[derive(Resource, Default, Debug)]
pub struct Shown(pub u64);

pub fn plugin(app: &mut App) {
    app.init_resource::<Shown>()
        .add_systems(Update, sync_entities.in_set(AppSet::Solve).after(super::doc::apply_edits))
        .add_systems(Update, propagate_orientation.in_set(AppSet::Orientation))
        .add_systems(Update, animate_joints.in_set(AppSet::Animation).after(super::opening::ease_angle));
}

/// Rigid motion of the core (f64) as a Bevy transform (f32).
pub fn to_transform(r: &kinematics::Rigid) -> Transform {
    let m = r.rot.as_mat3();
    Transform { translation: r.trans.as_vec3(), rotation: Quat::from_mat3(&m).normalize(), scale: Vec3::ONE }
}

fn joint_transform(j: &Joint, theta: f64) -> Transform {
    let r = kinematics::joint(
        j.fold.line,
        j.child_point,
        j.fold.sense,
        kinematics::fold_turn(&j.fold, theta),
        j.half_height,
    );
    to_transform(&r)
}

/// Rebuild the feature, plane, joint and edge entities when the design changed.
pub fn sync_entities(
    mut commands: Commands,
    doc: Res<Doc>,
    mut shown: ResMut<Shown>,
    old: Query<Entity, With<Spawned>>,
    opening: Res<Opening>,
) {
    if shown.0 == doc.revision {
        return;
    }
    shown.0 = doc.revision;
    for e in &old {
        commands.entity(e).try_despawn();
    }
    let m = &doc.model;
    let theta = f64::from(opening.angle);
    let hh = m.sketch.card.height / 2.0;
    let root = commands.spawn((CardRoot, Spawned, Transform::IDENTITY, Visibility::default(), Name::new("card"))).id();
    let feats: Vec<Entity> = m
        .features()
        .iter()
        .map(|f| {
            commands
                .spawn((
                    FeatureNode { index: f.index, hole: f.hole, depth: f.depth },
                    Spawned,
                    Name::new(format!("feature {}", f.index)),
                ))
                .id()
        })
        .collect();
    for f in m.features() {
        if let Some(p) = f.parent.and_then(|p| feats.get(p)) {
            commands.entity(feats[f.index]).insert(DrawnOn(*p));
        }
    }
    let owner = |o: Option<usize>| o.and_then(|i| feats.get(i).copied()).unwrap_or(root);
    // Planes, in tree order so a parent exists before its children.
    let mut plane_e: Vec<Option<Entity>> = vec![None; m.planes.len()];
    let spawn_plane = |commands: &mut Commands, p: usize| {
        let pl = &m.planes[p];
        commands
            .spawn((
                PlaneNode { index: p, hole: pl.hole, feature: pl.feature },
                Facing(pl.orientation),
                PartOf(owner(pl.feature)),
                Spawned,
                Transform::IDENTITY,
                Visibility::default(),
                Name::new(format!("plane {p}")),
            ))
            .id()
    };
    for &p in &m.order {
        let e = spawn_plane(&mut commands, p);
        plane_e[p] = Some(e);
        let pl = &m.planes[p];
        if p == m.base {
            commands.entity(e).insert(ChildOf(root));
            continue;
        }
        let (fold_index, parent) = if p == m.backdrop {
            (foldlings_core::sketch::MASTER_FOLD, root)
        } else {
            let (Some(parent), Some(edge)) = (pl.parent, pl.parent_edge) else {
                commands.entity(e).insert(ChildOf(root));
                continue;
            };
            let EdgeKind::Fold(fl) = m.graph.edges[edge].tag.kind else {
                commands.entity(e).insert(ChildOf(root));
                continue;
            };
            (fl, plane_e[parent].unwrap_or(root))
        };
        let joint =
            Joint { fold: m.sketch.folds[fold_index].clone(), fold_index, child_point: pl.interior, half_height: hh };
        let tf = joint_transform(&joint, theta);
        let j = commands
            .spawn((
                joint,
                tf,
                Visibility::default(),
                Spawned,
                ChildOf(parent),
                Name::new(format!("joint of plane {p}")),
            ))
            .id();
        commands.entity(e).insert(ChildOf(j));
    }
    for (p, pl) in m.planes.iter().enumerate() {
        if plane_e[p].is_some() {
            continue;
        }
        let e = spawn_plane(&mut commands, p);
        let holder = pl.parent.and_then(|h| plane_e[h]).unwrap_or(root);
        commands.entity(e).insert(ChildOf(holder));
        plane_e[p] = Some(e);
    }
    for (i, edge) in m.graph.edges.iter().enumerate() {
        commands.spawn((
            EdgeNode { index: i, kind: edge.tag.kind },
            PartOf(owner(edge.tag.owner)),
            Spawned,
            Name::new(format!("edge {i}")),
        ));
    }
}

/// Each plane's orientation is its parent plane's, flipped across the joint between them
/// (holes share their holder's). Runs when planes were (re)spawned.
pub fn propagate_orientation(
    added: Query<(), Added<PlaneNode>>,
    roots: Query<&Children, With<CardRoot>>,
    children: Query<&Children>,
    joints: Query<(), With<Joint>>,
    mut planes: Query<(&PlaneNode, &mut Facing)>,
) {
    if added.is_empty() {
        return;
    }
    // (entity, orientation it inherits)
    let mut stack: Vec<(Entity, Orientation)> = vec![];
    for kids in &roots {
        for &k in kids {
            // The base lies on the table: horizontal; the master joint flips that for the backdrop.
            stack.push((k, Orientation::Horizontal));
        }
    }
    while let Some((e, inherited)) = stack.pop() {
        let mine = if joints.contains(e) {
            // A joint flips what it passes on.
            inherited.flip()
        } else {
            if let Ok((_, mut f)) = planes.get_mut(e)
                && f.0 != inherited
            {
                f.0 = inherited;
            }
            inherited
        };
        if let Ok(kids) = children.get(e) {
            for &k in kids {
                stack.push((k, mine));
            }
        }
    }
}

/// Turn every joint about its fold for the current opening angle.
pub fn animate_joints(opening: Res<Opening>, mut joints: Query<(Ref<Joint>, &mut Transform)>) {
    let theta = f64::from(opening.angle);
    for (j, mut tf) in &mut joints {
        if opening.is_changed() || j.is_added() {
            *tf = joint_transform(&j, theta);
        }
    }
}
