//! The 3D fold preview: one double-sided mesh per paper plane, in the plane's flat frame
//! (`(x, 0, y − H/2)`), on the plane entity; the joint entities above it turn it about its
//! folds, so the transform hierarchy folds the card. Shaded by orientation, soft light; the
//! camera orbits the card ([`Orbit`]).

use super::AppSet;
use super::doc::Doc;
use super::entities::{Facing, PlaneNode};
use super::input::{Layout, Orbit};
use super::sketch::{HORIZONTAL, VERTICAL, viewport};
use crate::geom;
use crate::model::{Model, Orientation};
use bevy::asset::RenderAssetUsages;
use bevy::camera::ClearColorConfig;
use bevy::light::GlobalAmbientLight;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy_prototype_lyon::prelude::tess;

pub const PREVIEW_BACKGROUND: Color = Color::srgb(0.22, 0.24, 0.27);

#[derive(Component)]
pub struct PreviewCamera;

#[derive(Resource)]
struct PlaneMaterials {
    vertical: Handle<StandardMaterial>,
    horizontal: Handle<StandardMaterial>,
    edge: Handle<StandardMaterial>,
}

/// The outline of a plane in 3D (child of the plane entity).
#[derive(Component)]
pub struct PlaneOutline;

/// Outline lines sit this far off the paper on both sides (mm), so they are not hidden in it.
const OUTLINE_LIFT: f32 = 0.25;

/// Line segments around a plane, just off both faces, in its flat frame.
pub fn outline_mesh(m: &Model, plane: usize) -> Option<Mesh> {
    let hh = m.sketch.card.height as f32 / 2.0;
    let mut pos: Vec<[f32; 3]> = vec![];
    for r in m.graph.face_rings(plane, geom::FLATTEN_TOL) {
        for i in 0..r.len() {
            let (a, b) = (r[i], r[(i + 1) % r.len()]);
            for y in [OUTLINE_LIFT, -OUTLINE_LIFT] {
                pos.push([a.x as f32, y, a.y as f32 - hh]);
                pos.push([b.x as f32, y, b.y as f32 - hh]);
            }
        }
    }
    if pos.is_empty() {
        return None;
    }
    let normals = vec![[0.0, 1.0, 0.0]; pos.len()];
    Some(
        Mesh::new(PrimitiveTopology::LineList, RenderAssetUsages::default())
            .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, pos)
            .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals),
    )
}

pub fn plugin(app: &mut App) {
    app.insert_resource(GlobalAmbientLight { color: Color::WHITE, brightness: 600.0, ..default() })
        .add_systems(Startup, setup)
        .add_systems(Update, (plane_meshes, plane_colours, preview_camera).in_set(AppSet::Visuals));
}

fn paper(materials: &mut Assets<StandardMaterial>, c: Color) -> Handle<StandardMaterial> {
    materials.add(StandardMaterial {
        base_color: c,
        perceptual_roughness: 0.95,
        reflectance: 0.2,
        double_sided: true,
        cull_mode: None,
        ..default()
    })
}

fn setup(mut commands: Commands, mut materials: ResMut<Assets<StandardMaterial>>, doc: Res<Doc>, mut orbit: ResMut<Orbit>) {
    let c = doc.design.card;
    orbit.distance = 1.9 * c.width.max(c.height) as f32;
    let edge = materials.add(StandardMaterial { base_color: Color::srgb(0.25, 0.27, 0.32), unlit: true, ..default() });
    commands.insert_resource(PlaneMaterials { vertical: paper(&mut materials, VERTICAL), horizontal: paper(&mut materials, HORIZONTAL), edge });
    commands.spawn((
        Camera3d::default(),
        super::msaa(),
        // A clear wipes the whole shared window texture, not just the viewport: the preview only
        // clears when the sketch (which clears first) is hidden.
        Camera { order: 1, clear_color: ClearColorConfig::None, ..default() },
        Transform::from_xyz(0.0, 200.0, 400.0).looking_at(Vec3::ZERO, Vec3::Y),
        PreviewCamera,
        Name::new("preview camera"),
    ));
    commands.spawn((
        DirectionalLight { illuminance: 6000.0, shadow_maps_enabled: false, ..default() },
        Transform::from_xyz(-0.4, 1.0, 0.8).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        DirectionalLight { illuminance: 1500.0, shadow_maps_enabled: false, ..default() },
        Transform::from_xyz(0.6, 0.3, -1.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
}

/// Triangulate rings (outer first, then holes; even-odd) in the plane: vertices and indices.
pub fn triangulate(rings: &[Vec<kurbo::Point>]) -> Option<(Vec<[f32; 2]>, Vec<u16>)> {
    let mut b = tess::path::Path::builder();
    for r in rings {
        let Some(first) = r.first() else { continue };
        b.begin(tess::math::point(first.x as f32, first.y as f32));
        for p in &r[1..] {
            b.line_to(tess::math::point(p.x as f32, p.y as f32));
        }
        b.end(true);
    }
    let path = b.build();
    let mut buffers: tess::VertexBuffers<tess::math::Point, u16> = tess::VertexBuffers::new();
    tess::FillTessellator::new()
        .tessellate_path(&path, &tess::FillOptions::even_odd().with_tolerance(0.05), &mut tess::geometry_builder::simple_builder(&mut buffers))
        .ok()?;
    if buffers.indices.is_empty() {
        return None;
    }
    Some((buffers.vertices.iter().map(|p| [p.x, p.y]).collect(), buffers.indices))
}

/// Triangulate one plane in its flat frame (`None`: a hole, or nothing to fill).
pub fn plane_mesh(m: &Model, plane: usize) -> Option<Mesh> {
    if m.planes[plane].hole {
        return None;
    }
    let hh = m.sketch.card.height / 2.0;
    let rings = m.graph.face_rings(plane, geom::FLATTEN_TOL);
    let (verts, indices) = triangulate(&rings)?;
    let buffers = (verts, indices);
    let pos: Vec<[f32; 3]> = buffers.0.iter().map(|p| [p[0], 0.0, p[1] - hh as f32]).collect();
    let mut idx: Vec<u32> = vec![];
    for t in buffers.1.chunks_exact(3) {
        let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
        let (pa, pb, pc) = (Vec3::from(pos[a]), Vec3::from(pos[b]), Vec3::from(pos[c]));
        // Counter-clockwise seen from the design side (+Y), so that side is the front face.
        if (pb - pa).cross(pc - pa).y >= 0.0 {
            idx.extend([a as u32, b as u32, c as u32]);
        } else {
            idx.extend([a as u32, c as u32, b as u32]);
        }
    }
    let normals = vec![[0.0, 1.0, 0.0]; pos.len()];
    Some(
        Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::default())
            .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, pos)
            .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
            .with_inserted_indices(Indices::U32(idx)),
    )
}

fn plane_meshes(
    mut commands: Commands,
    doc: Res<Doc>,
    planes: Query<(Entity, &PlaneNode, &Facing), Added<PlaneNode>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mats: Res<PlaneMaterials>,
) {
    for (e, plane, facing) in &planes {
        let Some(mesh) = plane_mesh(&doc.model, plane.index) else { continue };
        let mat = match facing.0 {
            Orientation::Vertical => mats.vertical.clone(),
            Orientation::Horizontal => mats.horizontal.clone(),
        };
        commands.entity(e).insert((Mesh3d(meshes.add(mesh)), MeshMaterial3d(mat)));
        if let Some(lines) = outline_mesh(&doc.model, plane.index) {
            commands.spawn((Mesh3d(meshes.add(lines)), MeshMaterial3d(mats.edge.clone()), Transform::IDENTITY, PlaneOutline, ChildOf(e)));
        }
    }
}

fn plane_colours(mats: Res<PlaneMaterials>, mut planes: Query<(&Facing, &mut MeshMaterial3d<StandardMaterial>), Changed<Facing>>) {
    for (f, mut m) in &mut planes {
        let want = match f.0 {
            Orientation::Vertical => &mats.vertical,
            Orientation::Horizontal => &mats.horizontal,
        };
        if m.0 != *want {
            m.0 = want.clone();
        }
    }
}

fn preview_camera(
    layout: Res<Layout>,
    mut orbit: ResMut<Orbit>,
    mut card_seen: Local<Option<(f64, f64)>>,
    doc: Res<Doc>,
    windows: Query<&Window, With<bevy::window::PrimaryWindow>>,
    mut cam: Single<(&mut Camera, &mut Transform), With<PreviewCamera>>,
) {
    let Ok(w) = windows.single() else { return };
    let (camera, tf) = &mut *cam;
    match layout.preview() {
        Some(r) => {
            if !camera.is_active {
                camera.is_active = true;
            }
            let clears = layout.sketch().is_none();
            if clears != matches!(camera.clear_color, ClearColorConfig::Custom(_)) {
                camera.clear_color = if clears { ClearColorConfig::Custom(PREVIEW_BACKGROUND) } else { ClearColorConfig::None };
            }
            let vp = viewport(r, w.scale_factor(), w.physical_size());
            let same = camera.viewport.as_ref().is_some_and(|v| v.physical_position == vp.physical_position && v.physical_size == vp.physical_size);
            if !same {
                camera.viewport = Some(vp);
            }
        }
        None => {
            if camera.is_active {
                camera.is_active = false;
            }
            return;
        }
    }
    let c = doc.design.card;
    if *card_seen != Some((c.width, c.height)) {
        // Another card size (a design opened): frame it again.
        if card_seen.is_some() {
            orbit.distance = 1.9 * c.width.max(c.height) as f32;
        }
        *card_seen = Some((c.width, c.height));
    }
    if !orbit.is_changed() && !doc.is_changed() && !layout.is_changed() {
        return;
    }
    let target = Vec3::new(c.width as f32 / 2.0, c.height as f32 / 8.0, c.height as f32 / 8.0);
    let dir = Vec3::new(orbit.pitch.cos() * orbit.yaw.sin(), orbit.pitch.sin(), orbit.pitch.cos() * orbit.yaw.cos());
    **tf = Transform::from_translation(target + dir * orbit.distance).looking_at(target, Vec3::Y);
}
