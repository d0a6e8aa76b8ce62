//! The 3D fold preview: each paper plane, double-sided, in its flat frame (`(x, 0, y − H/2)`),
//! is turned by its plane entity, and the joint entities above it turn that about its folds, so
//! the transform hierarchy folds the card. The planes are drawn as a few skinned meshes, each
//! plane entity a joint ([`super::skin`]: three draws for the card, not two a plane). Shaded
//! by orientation, soft light; the camera orbits the card ([`Orbit`]).
//!
//! The light is a small sum ([`PaperUniform::shade`]: ambient plus two soft directional lights on the side of
//! the paper the camera sees), computed by `paper.wgsl` from the plane's normal, with no
//! tonemapping pass. Bevy's PBR lighting and its tonemapping pass were most of the frame on a
//! software renderer (llvmpipe). The light lives in the shader, not in per-plane colours set
//! each frame: every plane of one orientation shares one material, so an opening card changes
//! no asset (42 materials changed a frame cost more than the drawing).

use super::doc::Doc;
use super::entities::{Facing, PlaneNode, Spawned};
use super::input::{Layout, Orbit};
use super::schedule::AppSet;
use super::sketch::{HORIZONTAL, VERTICAL, viewport};
use super::skin::{Kind, MAX_JOINTS, PlanePaper, groups};
use bevy::camera::ClearColorConfig;
use bevy::prelude::*;
use foldlings_core::geom;
use foldlings_core::model::{Model, Orientation};

pub const PREVIEW_BACKGROUND: Color = Color::srgb(0.22, 0.24, 0.27);

#[derive(Component)]
pub struct PreviewCamera;

/// The card's three materials (`Default`: handles to nothing, for tests without a renderer).
#[derive(Resource, Default)]
pub struct PlaneMaterials {
    edge: Handle<PaperMaterial>,
    vertical: Handle<PaperMaterial>,
    horizontal: Handle<PaperMaterial>,
}

impl PlaneMaterials {
    fn of(&self, f: Orientation) -> Handle<PaperMaterial> {
        match f {
            Orientation::Vertical => self.vertical.clone(),
            Orientation::Horizontal => self.horizontal.clone(),
        }
    }
}

/// Paper lit as [`PaperUniform::shade`] says (or, `lit` off, a colour as it is), on both faces, nothing else
/// (`paper.wgsl`). Bevy's `StandardMaterial`, even unlit, cost about 250 ns a pixel on llvmpipe.
#[derive(Asset, TypePath, bevy::render::render_resource::AsBindGroup, Debug, Clone)]
pub struct PaperMaterial {
    #[uniform(0)]
    pub paper: PaperUniform,
}

/// `paper.wgsl`'s `Paper`.
#[derive(bevy::render::render_resource::ShaderType, Debug, Clone, Copy)]
pub struct PaperUniform {
    pub color: Vec4,
    pub key: Vec4,
    pub fill: Vec4,
    pub ambient: Vec4,
}

impl PaperMaterial {
    pub fn new(color: Color, lit: bool) -> PaperMaterial {
        let c = color.to_linear();
        let light = |(d, k): (Vec3, f32)| d.normalize().extend(k);
        PaperMaterial {
            paper: PaperUniform {
                color: Vec4::new(c.red, c.green, c.blue, c.alpha),
                key: light(KEY),
                fill: light(FILL),
                ambient: Vec4::new(AMBIENT, if lit { 1.0 } else { 0.0 }, 0.0, 0.0),
            },
        }
    }
}

impl Material for PaperMaterial {
    fn fragment_shader() -> bevy::shader::ShaderRef {
        "embedded://foldlings_app/paper.wgsl".into()
    }

    fn enable_prepass() -> bool {
        false
    }

    fn enable_shadows() -> bool {
        false
    }

    fn specialize(
        _pipeline: &bevy::pbr::MaterialPipeline,
        descriptor: &mut bevy::render::render_resource::RenderPipelineDescriptor,
        _layout: &bevy::mesh::MeshVertexBufferLayoutRef,
        _key: bevy::pbr::MaterialPipelineKey<Self>,
    ) -> Result<(), bevy::render::render_resource::SpecializedMeshPipelineError> {
        // Paper has two faces.
        descriptor.primitive.cull_mode = None;
        Ok(())
    }
}

/// Light falling on a plane: ambient plus two directional lights, key and fill.
pub const AMBIENT: f32 = 0.58;
pub const KEY: (Vec3, f32) = (Vec3::new(-0.4, 1.0, 0.8), 0.42);
pub const FILL: (Vec3, f32) = (Vec3::new(0.6, 0.3, -1.0), 0.12);

impl PaperUniform {
    /// The linear colour `paper.wgsl` draws with this uniform where the surface normal is
    /// `normal`, seen from direction `to_eye` (both world space): the side the eye sees is lit, so
    /// both faces of the card look alike. The shader's twin, for tests.
    pub fn shade(&self, normal: Vec3, to_eye: Vec3) -> Vec3 {
        let c = self.color.truncate();
        if self.ambient.y == 0.0 {
            return c;
        }
        let n = normal.normalize_or_zero();
        let n = if n.dot(to_eye) < 0.0 { -n } else { n };
        let k = self.ambient.x
            + self.key.w * n.dot(self.key.truncate()).max(0.0)
            + self.fill.w * n.dot(self.fill.truncate()).max(0.0);
        (c * k).min(Vec3::ONE)
    }
}

/// Outline lines sit this far off the paper on both sides (mm), so they are not hidden in it.
const OUTLINE_LIFT: f32 = 0.25;

/// One plane's paper and outline in its flat frame (`(x, 0, y − H/2)`; `None`: a hole, or
/// nothing to fill): triangles counter-clockwise seen from the design side (+Y, the front face),
/// outline segments just off both faces.
pub fn plane_paper(m: &Model, plane: usize) -> Option<PlanePaper> {
    if m.planes[plane].hole {
        return None;
    }
    let hh = m.sketch.card.height as f32 / 2.0;
    let rings = m.graph.face_rings(plane, geom::FLATTEN_TOL);
    let (verts, indices) = triangulate(&rings)?;
    let positions: Vec<[f32; 3]> = verts.iter().map(|p| [p[0], 0.0, p[1] - hh]).collect();
    let mut triangles: Vec<u32> = vec![];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
        let (pa, pb, pc) = (Vec3::from(positions[a]), Vec3::from(positions[b]), Vec3::from(positions[c]));
        if (pb - pa).cross(pc - pa).y >= 0.0 {
            triangles.extend([a as u32, b as u32, c as u32]);
        } else {
            triangles.extend([a as u32, c as u32, b as u32]);
        }
    }
    let mut outline: Vec<[f32; 3]> = vec![];
    for r in &rings {
        for i in 0..r.len() {
            let (a, b) = (r[i], r[(i + 1) % r.len()]);
            for y in [OUTLINE_LIFT, -OUTLINE_LIFT] {
                outline.push([a.x as f32, y, a.y as f32 - hh]);
                outline.push([b.x as f32, y, b.y as f32 - hh]);
            }
        }
    }
    Some(PlanePaper { positions, triangles, outline })
}

/// The box around a plane's paper and outline in its flat frame (what the preview draws of it,
/// turned by its joints; partial frames find the card's area from it).
#[derive(Component, Debug, Clone, Copy)]
pub struct PaperBounds(pub bevy::camera::primitives::Aabb);

/// One of the card's skinned meshes ([`super::skin`]): the paper of one orientation's planes, or
/// their outlines.
#[derive(Component)]
pub struct CardMesh;

pub fn plugin(app: &mut App) {
    bevy::asset::embedded_asset!(app, "paper.wgsl");
    app.add_plugins(MaterialPlugin::<PaperMaterial>::default())
        .add_systems(Startup, setup)
        .add_systems(Update, (card_meshes, preview_camera).in_set(AppSet::Visuals));
}

fn base_colour(f: Orientation) -> Color {
    match f {
        Orientation::Vertical => VERTICAL,
        Orientation::Horizontal => HORIZONTAL,
    }
}

fn setup(
    mut commands: Commands,
    mut materials: ResMut<Assets<PaperMaterial>>,
    doc: Res<Doc>,
    mut orbit: ResMut<Orbit>,
    adapter: Option<Res<bevy::render::renderer::RenderAdapterInfo>>,
) {
    let c = doc.design.card;
    orbit.distance = 1.9 * c.width.max(c.height) as f32;
    commands.insert_resource(PlaneMaterials {
        edge: materials.add(PaperMaterial::new(Color::srgb(0.25, 0.27, 0.32), false)),
        vertical: materials.add(PaperMaterial::new(base_colour(Orientation::Vertical), true)),
        horizontal: materials.add(PaperMaterial::new(base_colour(Orientation::Horizontal), true)),
    });
    let mut camera = commands.spawn((
        Camera3d::default(),
        super::camera::msaa(),
        // Colours are final (see `PaperUniform::shade`): no tonemapping or dithering pass.
        bevy::core_pipeline::tonemapping::Tonemapping::None,
        bevy::core_pipeline::tonemapping::DebandDither::Disabled,
        // A clear wipes the whole shared window texture, not just the viewport: the preview only
        // clears when the sketch (which clears first) is hidden.
        Camera { order: 1, clear_color: ClearColorConfig::None, ..default() },
        Transform::from_xyz(0.0, 200.0, 400.0).looking_at(Vec3::ZERO, Vec3::Y),
        PreviewCamera,
        Name::new("preview camera"),
        // The paper's light is paper.wgsl's own sum and the scene has no Bevy lights: one light
        // cluster, not Bevy's default grid (its GPU clustering passes cost 1–2 ms a frame on
        // llvmpipe).
        bevy::light::cluster::ClusterConfig::Single,
    ));
    // On a software renderer, draw the card's few meshes directly: GPU-driven indirect drawing
    // adds compute passes (mesh preprocessing, bin unpacking: 1–2 ms a frame there).
    if super::camera::software_renderer(adapter.as_deref()) {
        camera.insert(bevy::render::view::NoIndirectDrawing);
    }
}

pub use super::triangulate::triangulate;

/// When planes were spawned (a new revision) or turned to another orientation: the card's
/// skinned meshes built again, each plane a joint, and each plane's [`PaperBounds`].
#[allow(clippy::too_many_arguments)]
pub fn card_meshes(
    mut commands: Commands,
    doc: Res<Doc>,
    added: Query<(), Added<PlaneNode>>,
    turned: Query<(), (With<PlaneNode>, Changed<Facing>)>,
    planes: Query<(Entity, &PlaneNode, &Facing)>,
    old: Query<Entity, With<CardMesh>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut bindposes: ResMut<Assets<bevy::mesh::skinning::SkinnedMeshInverseBindposes>>,
    mats: Res<PlaneMaterials>,
) {
    if added.is_empty() && turned.is_empty() {
        return;
    }
    for e in &old {
        commands.entity(e).try_despawn();
    }
    let mut list: Vec<(Entity, usize, Orientation)> = planes.iter().map(|(e, p, f)| (e, p.index, f.0)).collect();
    list.sort_by_key(|&(_, index, _)| index);
    let mut papers: Vec<(Entity, Orientation, PlanePaper)> = vec![];
    for (e, index, facing) in list {
        let Some(paper) = plane_paper(&doc.model, index) else { continue };
        if let Some((lo, hi)) = paper.bounds() {
            let aabb = bevy::camera::primitives::Aabb::from_min_max(Vec3::from(lo), Vec3::from(hi));
            commands.entity(e).insert(PaperBounds(aabb));
        }
        papers.push((e, facing, paper));
    }
    let input: Vec<(Orientation, &PlanePaper)> = papers.iter().map(|(_, o, p)| (*o, p)).collect();
    // Every vertex is already in its joint's frame: the bind poses are the identity.
    let identity = bindposes.add(vec![Mat4::IDENTITY; MAX_JOINTS]);
    for g in groups(&input, MAX_JOINTS) {
        let material = match g.kind {
            Kind::Paper(o) => mats.of(o),
            Kind::Outline => mats.edge.clone(),
        };
        commands.spawn((
            Mesh3d(meshes.add(g.mesh())),
            MeshMaterial3d(material),
            bevy::mesh::skinning::SkinnedMesh {
                inverse_bindposes: identity.clone(),
                joints: g.joints.iter().map(|&i| papers[i].0).collect(),
            },
            // Its vertices are in the planes' frames, so the mesh's own bounds say nothing of
            // where it is drawn; the card is always in view.
            bevy::camera::visibility::NoFrustumCulling,
            Transform::IDENTITY,
            CardMesh,
            Spawned,
            Name::new("card mesh"),
        ));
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
                camera.clear_color =
                    if clears { ClearColorConfig::Custom(PREVIEW_BACKGROUND) } else { ClearColorConfig::None };
            }
            let vp = viewport(r, w.scale_factor(), w.physical_size());
            let same = camera
                .viewport
                .as_ref()
                .is_some_and(|v| v.physical_position == vp.physical_position && v.physical_size == vp.physical_size);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_faces_of_a_plane_are_lit_alike_and_the_key_light_brightens() {
        let base = Color::linear_rgb(0.5, 0.4, 0.3);
        let paper = PaperMaterial::new(base, true).paper;
        let shade = |n: Vec3, to_eye: Vec3| paper.shade(n, to_eye);
        let up = Vec3::Y;
        let front = shade(up, Vec3::new(0.0, 1.0, 0.2));
        let back = shade(-up, Vec3::new(0.0, 1.0, 0.2));
        assert!(
            (front - back).length() < 1e-6,
            "the side the eye sees is lit whichever way the normal points: {front} {back}"
        );
        let toward_key = shade(KEY.0, KEY.0);
        let away = shade(Vec3::new(0.4, -1.0, -0.8).cross(Vec3::X).normalize(), Vec3::Z);
        assert!(
            toward_key.x > front.x && toward_key.x > away.x,
            "facing the key light is brightest: {toward_key} {front} {away}"
        );
        let dark = shade(Vec3::new(1.0, -0.3, 0.2), Vec3::new(1.0, 0.0, 0.0));
        assert!(dark.x >= 0.5 * AMBIENT - 1e-6, "never darker than the ambient light: {dark}");
        let white = PaperMaterial::new(Color::WHITE, true).paper.shade(KEY.0, KEY.0);
        assert!(white.max_element() <= 1.0 + 1e-6, "clamped to white: {white}");
        let edge = PaperMaterial::new(base, false).paper.shade(KEY.0, KEY.0);
        assert!((edge - Vec3::new(0.5, 0.4, 0.3)).length() < 1e-6, "an unlit material is its colour as it is: {edge}");
    }
}
