//! Partial frames (issue 17): while only the 3D card moves, the window keeps its last picture
//! and only the preview's area is drawn again.
//!
//! The cameras draw into one picture of the window (Bevy's main texture of the window target,
//! the same texture from frame to frame while the window keeps its size), which the UI camera
//! copies to the screen. The sketch camera clears all of it and draws the sketch; the preview
//! camera draws the card over it in its viewport; egui draws last. When, since the last frame,
//! nothing drawn in the sketch changed (its meshes, materials, visibility, transforms, camera),
//! egui's output is the same, the window has its size and no pipeline is compiling, then the
//! pixels outside the preview would be drawn exactly as they are: on such a frame
//!
//! - the sketch camera is off (no clear, no sketch);
//! - the background the sketch's clear would have left ([`BACKGROUND`]) is painted again over
//!   the areas drawn again: where the card is and where it was the frame before (the tiles that
//!   its planes' bounds, seen by the preview camera, meet: [`card_area`], [`super::tiles`]; a
//!   slanted card is a diagonal strip, of half the pixels of the box around it), and where
//!   egui's shapes changed (the status bar's frame time, the toolbar's angle while the card
//!   moves), if none of these is in the sketch's viewport. The areas inside the preview's
//!   viewport are painted by the preview camera itself, after the card, only where the card left
//!   no paper ([`super::backdrop`]); the others, and all of them when the card is left as it is,
//!   by the UI camera, as opaque quads before egui's shapes (none of these areas has any of the
//!   card in it: outside the preview there is none, and a still card is left as it is only where
//!   no area meets it). A camera of their own would run its own passes for them (every active
//!   2D camera clears the window's depth in its transparent pass, even an empty one);
//! - the preview camera draws the card as always (all of it is in those areas), unless the card
//!   is still: nothing of it and of the preview camera changed since the frame before (its
//!   meshes, materials, visibility, transforms, the camera's view and viewport) and no other
//!   area meets it; then the preview camera is off too and the card's area is not drawn again
//!   (a still card drawn again over its own pixels would cover egui's shapes over it, which are
//!   drawn again only in the areas);
//! - egui's shapes are clipped to those areas (those outside them dropped), so egui is drawn
//!   again only over the pixels drawn again.
//!
//! Every pixel drawn again gets what a whole frame gives it: the same background, card and egui
//! shapes in the same order; every other pixel would have been drawn as it is. Egui's changes are
//! found job by job and, by a diff of their triangles, change by change ([`changed_area`]: a
//! hovered button and the status bar's text are two small areas, not one box over the panels
//! drawn between them); a frame that changes a texture of egui's where it was drawn (an image,
//! the whole font atlas: [`changes_drawn_texels`]) is whole, and so are the frames after it; new
//! glyphs in the font atlas (the status bar's first "7") change no pixel drawn before them, and
//! the text that uses them is a change of egui's shapes. Where they cannot be drawn
//! again apart (in the sketch's viewport) the frame is whole. Any other change makes the frame
//! whole, and so do the [`SETTLE`]` - 1` frames after it (a mesh or a pipeline may be ready a frame or two
//! after the change that asked for it). On a software renderer the pixels are the frame's cost:
//! a frame of the opening card shades the preview's area instead of the whole window.
//! `FOLDLINGS_PARTIAL=0` draws every frame whole.
//!
//! Only when the sketch and the preview are both shown, side by side (with the sketch hidden the
//! preview clears the picture itself), and without multisampling (a pass's resolve rewrites all
//! of the picture): on a software renderer, where multisampling is off (`software_msaa`), not on
//! a GPU drawing 4× (the desktop's and the browser's default).

use super::backdrop::{BackdropMaterial, BackdropQuad};
use super::input::{Layout, SketchView};
use super::preview::{PaperBounds, PaperMaterial};
use super::sketch::{BACKGROUND, SketchCamera};
use bevy::asset::AssetEventSystems;
use bevy::camera::Viewport;
use bevy::camera::visibility::{RenderLayers, VisibilitySystems};
use bevy::math::Affine3A;
use bevy::prelude::*;
use bevy_egui::{EguiContext, EguiPostUpdateSet, EguiRenderOutput, PrimaryEguiContext, egui};

/// The patch's render layer (its background quads only), drawn by the UI camera.
pub const PATCH_LAYER: usize = 2;

/// Whole frames drawn for a change (its frame and the next ones) before frames are partial
/// again; one for a change of egui's shapes alone.
pub const SETTLE: u32 = 3;

/// One of the patch's background quads (a unit square scaled over an area, or hidden).
#[derive(Component)]
pub struct PatchQuad;

/// The most areas a partial frame draws again (more: a whole frame): the card's rectangles and
/// a few of egui's.
pub const MAX_AREAS: usize = 48;

/// The most rectangles the card's tiles are drawn again as (more: the box around them).
pub const MAX_CARD_RECTS: usize = 40;

/// The frames drawn whole and partial, and what the last frame drew (to compare with).
#[derive(Resource, Default)]
pub struct PartialFrames {
    pub whole: u64,
    pub partial: u64,
    /// Whole frames still to draw before a partial one.
    settle: u32,
    last_egui: Vec<egui::ClippedPrimitive>,
    last_view: Option<ViewState>,
    /// Where the card was drawn in the last frame (its tiles' rectangles).
    last_card: Option<Vec<PxRect>>,
    /// The preview camera's view (clip from world) and viewport in the last frame.
    last_preview: Option<(Mat4, PxRect)>,
    /// Frames still to draw the card in after a change of it (see [`SETTLE`]).
    card_settle: u32,
    /// Partial frames with the card still (the preview camera off).
    pub still: u64,
    /// Why frames were whole: the view, sketch meshes, removals, mesh assets, material
    /// assets, compiling pipelines, egui's textures, egui's shapes (`FOLDLINGS_FRAME_LOG`).
    pub causes: [u64; 8],
    /// Window pixels the partial frames drew again (their areas), in all, and those of them in
    /// the backdrop's areas.
    pub patched_px: u64,
    pub backdrop_px: u64,
}

/// What the sketch camera and the window were when last compared.
#[derive(Clone, PartialEq)]
struct ViewState {
    layout: Layout,
    window_px: UVec2,
    scale: f32,
    sketch_active: bool,
    sketch_viewport: Option<(UVec2, UVec2)>,
    sketch_projection: Option<(f32, Vec2)>,
    sketch_translation: Vec3,
}

pub fn plugin(app: &mut App) {
    if matches!(std::env::var("FOLDLINGS_PARTIAL").as_deref(), Ok("0") | Ok("off")) {
        info!("partial frames off (FOLDLINGS_PARTIAL)");
        return;
    }
    app.add_plugins(super::backdrop::plugin);
    app.init_resource::<PartialFrames>().add_systems(Startup, setup).add_systems(
        PostUpdate,
        plan_frame
            .after(EguiPostUpdateSet::ProcessOutput)
            // Before bevy_egui's texture update drains the frame's texture changes (new glyphs
            // in the font atlas), which make the frame whole.
            .before(EguiPostUpdateSet::PostProcessOutput)
            .after(AssetEventSystems)
            .after(bevy::transform::TransformSystems::Propagate)
            .after(VisibilitySystems::VisibilityPropagate)
            .before(VisibilitySystems::CheckVisibility),
    );
    // (In a browser: `?frame_log`.)
    if std::env::var_os("FOLDLINGS_FRAME_LOG").is_some() || super::store::page_param("frame_log").is_some() {
        app.add_systems(Last, log_frames);
    }
}

fn setup(
    mut commands: Commands,
    mut meshes: Option<ResMut<Assets<Mesh>>>,
    mut materials: Option<ResMut<Assets<ColorMaterial>>>,
    mut backdrops: Option<ResMut<Assets<BackdropMaterial>>>,
) {
    let (Some(meshes), Some(materials), Some(backdrops)) = (meshes.as_mut(), materials.as_mut(), backdrops.as_mut())
    else {
        return;
    };
    let mesh = meshes.add(Rectangle::new(1.0, 1.0));
    let material = materials.add(ColorMaterial {
        color: background_u8(),
        alpha_mode: bevy::sprite_render::AlphaMode2d::Opaque,
        ..default()
    });
    for _ in 0..MAX_AREAS {
        commands.spawn((
            Mesh2d(mesh.clone()),
            MeshMaterial2d(material.clone()),
            Transform::from_scale(Vec3::ZERO),
            RenderLayers::layer(PATCH_LAYER),
            PatchQuad,
            // Hidden when not in use (not drawn), never culled ([`show_quad`]).
            Visibility::Hidden,
            bevy::camera::visibility::NoFrustumCulling,
        ));
    }
    // The card's backdrop, drawn by the preview camera (its render layer) after the card.
    let backdrop = backdrops.add(BackdropMaterial { color: background_u8().to_linear() });
    for _ in 0..MAX_AREAS {
        commands.spawn((
            Mesh3d(mesh.clone()),
            MeshMaterial3d(backdrop.clone()),
            Transform::from_scale(Vec3::ZERO),
            BackdropQuad,
            Visibility::Hidden,
            bevy::camera::visibility::NoFrustumCulling,
            Name::new("backdrop quad"),
        ));
    }
}

/// [`BACKGROUND`] as the sketch's clear stores it, in whole steps of 8-bit sRGB. A shader's
/// colour converted to sRGB as it is written can round the other way than the clear (llvmpipe:
/// blue 49 against the clear's 48, the colour being 48.45): a colour on the step is converted
/// the same way by both.
pub fn background_u8() -> Color {
    let c = bevy::color::Srgba::from(BACKGROUND);
    let q = |v: f32| (v * 255.0).round() as u8;
    Color::srgb_u8(q(c.red), q(c.green), q(c.blue))
}

pub use super::tiles::PxRect;
use super::tiles::Tiles;

trait PxRectExt {
    fn of_viewport(v: &Viewport) -> PxRect;
    fn around(r: egui::Rect, ppp: f32, window: UVec2) -> PxRect;
    fn points(&self, ppp: f32) -> egui::Rect;
}

impl PxRectExt for PxRect {
    fn of_viewport(v: &Viewport) -> PxRect {
        PxRect { min: v.physical_position, max: v.physical_position + v.physical_size }
    }
    /// The pixels a rectangle of egui points can touch (rounded out), within `window`.
    fn around(r: egui::Rect, ppp: f32, window: UVec2) -> PxRect {
        let min = Vec2::new(r.min.x * ppp, r.min.y * ppp).floor().max(Vec2::ZERO);
        let max = Vec2::new(r.max.x * ppp, r.max.y * ppp).ceil().max(Vec2::ZERO);
        PxRect { min: min.as_uvec2().min(window), max: max.as_uvec2().min(window) }
    }
    fn points(&self, ppp: f32) -> egui::Rect {
        egui::Rect::from_min_max(
            egui::pos2(self.min.x as f32 / ppp, self.min.y as f32 / ppp),
            egui::pos2(self.max.x as f32 / ppp, self.max.y as f32 / ppp),
        )
    }
}

/// Whether a change of egui's textures can change pixels drawn before it (the frame must be
/// whole). New glyphs in the font atlas cannot: egui writes them to places no glyph had, as a
/// part of the atlas (the part may take in glyphs around them, written again as they were), and
/// every other pixel of the atlas stays as it was. A whole atlas, another texture (an image, a
/// gallery's thumbnail) and a freed one can; so can the atlas placed anew (on a change of fonts
/// or scale), but then every text's triangles change too (their texture coordinates).
pub fn changes_drawn_texels(delta: &egui::TexturesDelta) -> bool {
    !delta.free.is_empty()
        || delta
            .set
            .iter()
            .any(|(id, parts)| *id != egui::TextureId::default() || parts.iter().any(|d| d.pos.is_none()))
}

/// The triangles of a mesh, by their vertices' values.
fn triangles(m: &egui::epaint::Mesh) -> Vec<[egui::epaint::Vertex; 3]> {
    m.indices
        .chunks_exact(3)
        .map(|t| [m.vertices[t[0] as usize], m.vertices[t[1] as usize], m.vertices[t[2] as usize]])
        .collect()
}

fn bounds(tris: &[[egui::epaint::Vertex; 3]]) -> egui::Rect {
    let mut r = egui::Rect::NOTHING;
    for v in tris.iter().flatten() {
        r.extend_with(v.pos);
    }
    r
}

/// The longest a diff of one job's triangles may take ([`changed_area`]); past it the rest of
/// the job counts as changed (a longer list of areas, never a wrong one).
const DIFF_DEADLINE: std::time::Duration = std::time::Duration::from_millis(1);

/// Where egui's output `new` draws differently from `old` (rectangles in points, perhaps
/// overlapping; none: nowhere), or `None` when that is not known (a paint callback). The paint
/// jobs both draw first and last are the same; of those between, if as many, each pair's
/// triangles are compared by Myers' diff (`similar`): the triangles one draws and the other does
/// not, in each run of such triangles, give one rectangle (their bounds within the job's clip).
/// The triangles both draw keep their order, so every pixel outside those rectangles is covered
/// by the same triangles in the same order: it is drawn the same. Jobs not paired (another
/// number of them) give one rectangle each.
pub fn changed_area(new: &[egui::ClippedPrimitive], old: &[egui::ClippedPrimitive]) -> Option<Vec<egui::Rect>> {
    fn mesh(j: &egui::ClippedPrimitive) -> Option<&egui::epaint::Mesh> {
        match &j.primitive {
            egui::epaint::Primitive::Mesh(m) => Some(m),
            egui::epaint::Primitive::Callback(_) => None,
        }
    }
    if new.iter().chain(old).any(|j| mesh(j).is_none()) {
        return None;
    }
    let same =
        |n: &egui::ClippedPrimitive, o: &egui::ClippedPrimitive| n.clip_rect == o.clip_rect && mesh(n) == mesh(o);
    let first = new.iter().zip(old).take_while(|(n, o)| same(n, o)).count();
    let (new, old) = (&new[first..], &old[first..]);
    let last = new.iter().rev().zip(old.iter().rev()).take_while(|(n, o)| same(n, o)).count();
    let (new, old) = (&new[..new.len() - last], &old[..old.len() - last]);
    let mut areas = vec![];
    let mut push = |r: egui::Rect| {
        if r.is_positive() {
            areas.push(r);
        }
    };
    if new.len() != old.len() {
        for j in new.iter().chain(old) {
            push(mesh(j)?.calc_bounds().intersect(j.clip_rect));
        }
        return Some(areas);
    }
    for (n, o) in new.iter().zip(old) {
        let (Some(nm), Some(om)) = (mesh(n), mesh(o)) else { return None };
        if same(n, o) {
            continue;
        }
        let (nt, ot) = (triangles(nm), triangles(om));
        if n.clip_rect != o.clip_rect || nm.texture_id != om.texture_id {
            push(bounds(&nt).intersect(n.clip_rect));
            push(bounds(&ot).intersect(o.clip_rect));
            continue;
        }
        let mut runs = Runs::default();
        let deadline = similar::Instant::now().checked_add(DIFF_DEADLINE);
        let Ok(()) = similar::algorithms::myers::diff_deadline(&mut runs, &ot, 0..ot.len(), &nt, 0..nt.len(), deadline);
        for (olds, news) in runs.0 {
            push(bounds(&ot[olds]).union(bounds(&nt[news])).intersect(n.clip_rect));
        }
    }
    Some(areas)
}

/// The runs of a diff's edit script: for each, the old triangles it drops and the new ones it
/// draws instead (either may be empty), a deletion and an insertion at one place being one run.
#[derive(Default)]
struct Runs(Vec<(std::ops::Range<usize>, std::ops::Range<usize>)>);

impl similar::algorithms::DiffHook for Runs {
    type Error = std::convert::Infallible;
    fn delete(&mut self, old: usize, len: usize, new: usize) -> Result<(), Self::Error> {
        self.edit(old..old + len, new..new);
        Ok(())
    }
    fn insert(&mut self, old: usize, new: usize, len: usize) -> Result<(), Self::Error> {
        self.edit(old..old, new..new + len);
        Ok(())
    }
}

impl Runs {
    fn edit(&mut self, olds: std::ops::Range<usize>, news: std::ops::Range<usize>) {
        match self.0.last_mut() {
            Some((o, n)) if o.end == olds.start && n.end == news.start => {
                (o.end, n.end) = (olds.end, news.end);
            }
            _ => self.0.push((olds, news)),
        }
    }
}

/// Egui's shapes clipped to each of `areas` (disjoint), in egui's order: for each job and area,
/// the job's triangles whose bounds overlap the area, in their order, with
/// their vertices; jobs with none there left out. So a job is drawn again only where it is drawn
/// again (the toolbar's and the panels' job, which spans the window, is not drawn whole for each
/// small area), and bevy_egui, which rounds a clip rectangle to pixels, never gets an empty one
/// (bevy_egui 0.42 skips such a command without moving past its indices).
pub fn clip_shapes(jobs: &[egui::ClippedPrimitive], areas: &[PxRect], ppp: f32) -> Vec<egui::ClippedPrimitive> {
    let mut out = vec![];
    let mut remap: Vec<u32> = vec![];
    for job in jobs {
        let egui::epaint::Primitive::Mesh(mesh) = &job.primitive else { continue };
        let mut reach = egui::Rect::NOTHING;
        for v in &mesh.vertices {
            reach.extend_with(v.pos);
        }
        for a in areas {
            let clip = job.clip_rect.intersect(a.points(ppp));
            if !clip.intersect(reach).is_positive() {
                continue;
            }
            let px = |v: f32| (v * ppp).round();
            if !(px(clip.min.x) < px(clip.max.x) && px(clip.min.y) < px(clip.max.y)) {
                continue;
            }
            let mut part = egui::epaint::Mesh::with_texture(mesh.texture_id);
            remap.clear();
            remap.resize(mesh.vertices.len(), u32::MAX);
            for t in mesh.indices.chunks_exact(3) {
                let v = [t[0], t[1], t[2]].map(|i| mesh.vertices[i as usize]);
                let meets = egui::Rect::from_points(&[v[0].pos, v[1].pos, v[2].pos]).intersect(clip);
                if !meets.is_positive() {
                    continue;
                }
                for (&i, vertex) in t.iter().zip(v) {
                    let slot = &mut remap[i as usize];
                    if *slot == u32::MAX {
                        *slot = part.vertices.len() as u32;
                        part.vertices.push(vertex);
                    }
                    part.indices.push(*slot);
                }
            }
            if !part.indices.is_empty() {
                out.push(egui::ClippedPrimitive { clip_rect: clip, primitive: egui::epaint::Primitive::Mesh(part) });
            }
        }
    }
    out
}

/// The areas a partial frame draws again: each of `rects` (pixels), merged where they meet;
/// `None` if one is in the sketch's viewport, or more than [`MAX_AREAS`].
pub fn areas(sketch: PxRect, rects: &[PxRect]) -> Option<Vec<PxRect>> {
    let mut out: Vec<PxRect> = vec![];
    for e in rects.iter().filter(|e| !e.is_empty()) {
        let mut r = *e;
        // Merge with every area it meets until it meets none.
        while let Some(i) = out.iter().position(|o| o.intersects(&r)) {
            r = r.union(&out.swap_remove(i));
        }
        out.push(r);
    }
    (out.iter().all(|r| !r.intersects(&sketch)) && out.len() <= MAX_AREAS).then_some(out)
}

/// The tiles the preview camera can draw in ([`super::tiles`]): each of its meshes' bounds
/// (`boxes`: world transform and box) seen by the camera, the hull of its corners two pixels more
/// on every side, within its viewport; all the viewport when a box is not wholly in front of the
/// camera.
pub fn card_area(
    clip_from_world: Mat4,
    viewport: PxRect,
    boxes: impl IntoIterator<Item = (Affine3A, Vec3, Vec3)>,
) -> Tiles {
    let (vmin, size) = (viewport.min.as_vec2(), (viewport.max - viewport.min).as_vec2());
    let mut tiles = Tiles::new(viewport);
    for (tf, center, half) in boxes {
        let mut corners = [Vec2::ZERO; 8];
        for (i, p) in corners.iter_mut().enumerate() {
            let corner = center + half * Vec3::new([-1.0, 1.0][i & 1], [-1.0, 1.0][(i >> 1) & 1], [-1.0, 1.0][i >> 2]);
            let clip = clip_from_world * tf.transform_point3(corner).extend(1.0);
            if clip.w < 1e-3 {
                return Tiles::all(viewport);
            }
            let ndc = clip.truncate().truncate() / clip.w;
            *p = vmin + Vec2::new((ndc.x + 1.0) / 2.0, (1.0 - ndc.y) / 2.0) * size;
        }
        tiles.cover_hull(&corners, 2.0);
    }
    tiles
}

/// What changes the preview's picture of the card: its meshes (which, their visibility), their
/// materials, a mesh gone, a plane turned or moved (the planes are the meshes' joints), a plane's
/// bounds. (New mesh assets, and the preview camera's view, are watched beside it.)
#[derive(bevy::ecs::system::SystemParam)]
pub struct CardChanges<'w, 's> {
    #[allow(clippy::type_complexity)]
    meshes: Query<
        'w,
        's,
        (),
        (
            With<Mesh3d>,
            Without<PatchQuad>,
            Without<BackdropQuad>,
            Or<(
                Changed<Mesh3d>,
                Changed<MeshMaterial3d<PaperMaterial>>,
                Changed<InheritedVisibility>,
                Changed<GlobalTransform>,
            )>,
        ),
    >,
    #[allow(clippy::type_complexity)]
    planes: Query<
        'w,
        's,
        (),
        (
            Or<(Changed<GlobalTransform>, Changed<PaperBounds>)>,
            With<PaperBounds>,
            Without<PatchQuad>,
            Without<BackdropQuad>,
        ),
    >,
    removed: RemovedComponents<'w, 's, Mesh3d>,
    materials: MessageReader<'w, 's, AssetEvent<PaperMaterial>>,
}

impl CardChanges<'_, '_> {
    /// Whether the card changed since the last call (every reader drained).
    fn any(&mut self) -> bool {
        let removed = self.removed.read().count() > 0;
        let materials = self.materials.read().count() > 0;
        !self.meshes.is_empty() || !self.planes.is_empty() || removed || materials
    }
}

/// Where a patch quad (a unit square) covers `r` (window pixels) for the UI camera, whose world
/// units are the window's logical pixels (`scale` physical pixels each), its origin the window's
/// centre, y up.
pub fn patch_place(r: PxRect, window_px: UVec2, scale: f32) -> Transform {
    let scale = if scale > 0.0 { scale } else { 1.0 };
    let (min, max) = (r.min.as_vec2(), r.max.as_vec2());
    let c = ((min + max) / 2.0 - window_px.as_vec2() / 2.0) / scale;
    Transform::from_xyz(c.x, -c.y, 0.0).with_scale(((max - min) / scale).extend(1.0))
}

/// A quad's place, visibility and their values as Bevy propagated them.
type QuadParts =
    (&'static mut Transform, &'static mut GlobalTransform, &'static mut Visibility, &'static mut InheritedVisibility);

/// The patch's quads and the backdrop's.
#[derive(bevy::ecs::system::SystemParam)]
pub struct Quads<'w, 's> {
    patch: Query<'w, 's, QuadParts, (With<PatchQuad>, Without<SketchCamera>)>,
    backdrop: Query<'w, 's, QuadParts, (With<BackdropQuad>, Without<PatchQuad>, Without<SketchCamera>)>,
}

/// Put a quad at `place`, or hide it (`None`: not drawn at all). Transforms and visibility were
/// propagated already this frame, so their propagated values are set too (Bevy's visibility
/// check, after this, reads them); next frame's propagation gives them the same values.
fn show_quad(
    (mut tf, mut gt, mut vis, mut inherited): (
        Mut<Transform>,
        Mut<GlobalTransform>,
        Mut<Visibility>,
        Mut<InheritedVisibility>,
    ),
    place: Option<Transform>,
) {
    let shown = place.is_some();
    if let Some(place) = place
        && *tf != place
    {
        *tf = place;
        *gt = GlobalTransform::from(place);
    }
    let want = if shown { Visibility::Inherited } else { Visibility::Hidden };
    if *vis != want {
        *vis = want;
        *inherited = if shown { InheritedVisibility::VISIBLE } else { InheritedVisibility::HIDDEN };
    }
}

#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn plan_frame(
    mut frames: ResMut<PartialFrames>,
    layout: Res<Layout>,
    doc: Res<super::doc::Doc>,
    windows: Query<&Window, With<bevy::window::PrimaryWindow>>,
    mut sketch_cam: Query<(&mut Camera, &Projection, &Transform, &Msaa), With<SketchCamera>>,
    mut preview_cam: Query<
        (&mut Camera, &GlobalTransform),
        (With<super::preview::PreviewCamera>, Without<SketchCamera>, Without<PatchQuad>, Without<BackdropQuad>),
    >,
    mut card_changes: CardChanges,
    card: Query<(&GlobalTransform, &PaperBounds), (Without<PatchQuad>, Without<BackdropQuad>)>,
    mut quads: Quads,
    mut egui_out: Query<(&mut EguiRenderOutput, &mut EguiContext), With<PrimaryEguiContext>>,
    changed: Query<
        (),
        (
            With<Mesh2d>,
            Without<PatchQuad>,
            Without<BackdropQuad>,
            Or<(
                Changed<Mesh2d>,
                Changed<MeshMaterial2d<ColorMaterial>>,
                Changed<Visibility>,
                Changed<GlobalTransform>,
                Changed<RenderLayers>,
            )>,
        ),
    >,
    mut removed: RemovedComponents<Mesh2d>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    mut material_events: MessageReader<AssetEvent<ColorMaterial>>,
    waiting: Option<Res<super::render::Waiting>>,
) {
    let (Ok(w), Ok((mut sketch, projection, sketch_tf, msaa))) = (windows.single(), sketch_cam.single_mut()) else {
        return;
    };
    let sketch_active = SketchView::of(&layout, &doc).is_some();
    let view = ViewState {
        layout: *layout,
        window_px: w.physical_size(),
        scale: w.scale_factor(),
        sketch_active,
        sketch_viewport: sketch.viewport.as_ref().map(|v| (v.physical_position, v.physical_size)),
        sketch_projection: match projection {
            Projection::Orthographic(o) => Some((o.scale, o.area.size())),
            _ => None,
        },
        sketch_translation: sketch_tf.translation,
    };
    let view_changed = frames.last_view.as_ref() != Some(&view);
    frames.last_view = Some(view);
    // (Every reader drained, whatever the answer.)
    let mut causes = [
        view_changed,
        !changed.is_empty(),
        removed.read().count() > 0,
        mesh_events.read().count() > 0,
        material_events.read().count() > 0,
        waiting.is_some_and(|w| w.count() > 0),
        false,
        false,
    ];
    let mut egui = egui_out.single_mut().ok();
    let ppp = egui.as_mut().map_or(1.0, |(_, ctx)| ctx.get_mut().pixels_per_point());
    let window = w.physical_size();
    let mut extra = vec![];
    if let Some((out, _)) = &egui {
        causes[6] = changes_drawn_texels(&out.textures_delta);
        match changed_area(&out.paint_jobs, &frames.last_egui) {
            Some(rects) => extra.extend(rects.into_iter().map(|a| PxRect::around(a, ppp, window))),
            None => causes[7] = true,
        }
        frames.last_egui.clone_from(&out.paint_jobs);
    }
    // Side by side (the sketch's meshes stay in its viewport, the card in the preview's).
    let mut preview = preview_cam.single_mut().ok().filter(|(c, _)| c.is_active);
    let view_now = preview.as_ref().and_then(|(c, gt)| {
        Some((c.clip_from_view() * gt.affine().inverse(), PxRect::of_viewport(c.viewport.as_ref()?)))
    });
    let card_now = view_now.map(|(clip_from_world, vp)| {
        let boxes = card.iter().map(|(tf, b)| (tf.affine(), Vec3::from(b.0.center), Vec3::from(b.0.half_extents)));
        card_area(clip_from_world, vp, boxes)
    });
    let card_before = std::mem::replace(&mut frames.last_card, card_now.as_ref().map(Tiles::rects));
    // The card is still when nothing of it or of the preview's view changed, in this frame and
    // the [`SETTLE`]` - 1` before it (a changed mesh or material may be drawn a frame late).
    let card_changed = card_changes.any() || causes[3] || frames.last_preview != view_now;
    frames.last_preview = view_now;
    if card_changed {
        frames.card_settle = SETTLE;
    }
    let card_still = frames.card_settle == 0;
    frames.card_settle = frames.card_settle.saturating_sub(1);
    let mut drawn_still = false;
    let sketch_vp = sketch.viewport.clone().filter(|_| sketch_active && layout.sketch().is_some());
    // With multisampling every pass resolves the samples into all of the picture, wiping egui's
    // pixels (egui draws on the resolved picture): whole frames only (the cameras share one
    // setting).
    let planned = match (card_now, card_before, sketch_vp) {
        (Some(now), Some(before), Some(s)) if *msaa == Msaa::Off => {
            // Where the card is and was: both frames' tiles, or the box around them if they are
            // more rectangles than the patch has quads for.
            let mut both = now;
            for r in &before {
                both.cover_rect(*r);
            }
            let mut card = both.rects();
            if card.len() > MAX_CARD_RECTS {
                card = vec![both.bounds()];
            }
            // A still card met by no other area is left as it is (the preview camera off).
            drawn_still = card_still && !extra.iter().any(|e| card.iter().any(|c| e.intersects(c)));
            if !drawn_still {
                extra.extend(card);
            }
            areas(PxRect::of_viewport(&s), &extra)
        }
        _ => None,
    };
    if planned.is_none() {
        causes[7] = true;
    }
    for (n, c) in frames.causes.iter_mut().zip(causes) {
        *n += c as u64;
    }
    // A change of egui's shapes alone needs no frames after it (nothing is prepared for it later).
    if causes[..7].iter().any(|&c| c) {
        frames.settle = SETTLE;
    } else if causes[7] {
        frames.settle = frames.settle.max(1);
    }
    let planned = planned.filter(|_| frames.settle == 0);
    frames.settle = frames.settle.saturating_sub(1);
    let partial = planned.is_some();
    // Where the preview camera draws the card, it paints the background itself, after the card
    // and only where the card left no paper (the backdrop); the UI camera paints the rest (the
    // patch), before egui's shapes.
    let preview_vp = view_now.map(|(_, vp)| vp).filter(|_| !drawn_still);
    let (inside, outside): (Vec<PxRect>, Vec<PxRect>) =
        planned.iter().flatten().partition(|r| preview_vp.is_some_and(|vp| vp.contains(r)));
    // The sketch camera's own system sets whether it is active (on a change of view); turning it
    // off for a partial frame is not a change of the sketch's (so not seen above).
    if sketch.is_active != (sketch_active && !partial) {
        sketch.bypass_change_detection().is_active = sketch_active && !partial;
    }
    // The preview camera's own system turns it on in every frame it is shown; off for this
    // frame only when the card is left as it is.
    if let Some((camera, _)) = preview.as_mut()
        && partial
        && drawn_still
    {
        camera.bypass_change_detection().is_active = false;
    }
    let mut rects = outside.iter();
    for q in &mut quads.patch {
        show_quad(q, rects.next().map(|r| patch_place(*r, window, w.scale_factor())));
    }
    // (None in a whole frame, whose sketch camera clears the window.)
    let mut rects = inside.iter();
    for q in &mut quads.backdrop {
        show_quad(q, rects.next().zip(preview_vp).map(|(r, vp)| super::backdrop::place(*r, vp)));
    }
    let Some(areas) = planned else {
        frames.whole += 1;
        return;
    };
    frames.partial += 1;
    frames.still += drawn_still as u64;
    frames.patched_px += areas.iter().map(PxRect::area).sum::<u64>();
    frames.backdrop_px += inside.iter().map(PxRect::area).sum::<u64>();
    if let Some((out, _)) = egui.as_mut() {
        out.paint_jobs = clip_shapes(&out.paint_jobs, &areas, ppp);
    }
}

fn log_frames(frames: Res<PartialFrames>, time: Res<Time<Real>>, mut next: Local<f32>) {
    let now = time.elapsed_secs();
    if now >= *next {
        *next = now + 1.0;
        info!(
            "frames drawn whole {}, partial {} ({} with the card still); {} pixels drawn again in each, on average, {} of them behind the card; whole for {:?}",
            frames.whole,
            frames.partial,
            frames.still,
            frames.patched_px / frames.partial.max(1),
            frames.backdrop_px / frames.partial.max(1),
            frames.causes
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::camera::CameraProjection;
    use egui::epaint::{Mesh, Primitive};

    fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> egui::Rect {
        egui::Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1))
    }
    fn px(x0: u32, y0: u32, x1: u32, y1: u32) -> PxRect {
        PxRect { min: UVec2::new(x0, y0), max: UVec2::new(x1, y1) }
    }
    /// One job of filled rectangles (points).
    fn job(clip: egui::Rect, rects: &[egui::Rect]) -> egui::ClippedPrimitive {
        let mut m = Mesh::default();
        for r in rects {
            m.add_colored_rect(*r, egui::Color32::WHITE);
        }
        egui::ClippedPrimitive { clip_rect: clip, primitive: Primitive::Mesh(m) }
    }
    const SCREEN: egui::Rect = egui::Rect { min: egui::pos2(0.0, 0.0), max: egui::pos2(1280.0, 800.0) };

    #[test]
    fn the_same_shapes_change_nothing() {
        let a = vec![job(SCREEN, &[rect(0.0, 0.0, 1280.0, 48.0), rect(10.0, 10.0, 40.0, 30.0)])];
        assert_eq!(changed_area(&a, &a.clone()), Some(vec![]), "the same shapes: no area");
    }

    #[test]
    fn a_change_is_bounded_by_the_triangles_that_differ() {
        let bar = rect(0.0, 772.0, 1280.0, 800.0);
        let old = vec![job(SCREEN, &[bar, rect(550.0, 780.0, 560.0, 790.0), rect(1000.0, 780.0, 1010.0, 790.0)])];
        // Two rectangles where there was one, between the same first and last ones.
        let new = vec![job(
            SCREEN,
            &[
                bar,
                rect(552.0, 780.0, 556.0, 790.0),
                rect(557.0, 780.0, 566.0, 790.0),
                rect(1000.0, 780.0, 1010.0, 790.0),
            ],
        )];
        assert_eq!(
            changed_area(&new, &old),
            Some(vec![rect(550.0, 780.0, 566.0, 790.0)]),
            "the rectangles that differ"
        );
        // The old shapes' place counts as well as the new ones'.
        let moved = vec![job(SCREEN, &[bar, rect(600.0, 780.0, 610.0, 790.0), rect(1000.0, 780.0, 1010.0, 790.0)])];
        assert_eq!(changed_area(&moved, &old), Some(vec![rect(550.0, 780.0, 610.0, 790.0)]), "old and new places");
    }

    #[test]
    fn changes_far_apart_in_one_job_are_apart_and_reordered_shapes_count() {
        // A toolbar button's fill and the status bar's text change; a panel between them does not.
        let (button, panel, text) =
            (rect(10.0, 5.0, 60.0, 30.0), rect(0.0, 48.0, 640.0, 772.0), rect(550.0, 780.0, 560.0, 790.0));
        let old = vec![job(SCREEN, &[button, panel, text])];
        let mut new = vec![job(SCREEN, &[button, panel, rect(552.0, 780.0, 562.0, 790.0)])];
        let egui::epaint::Primitive::Mesh(m) = &mut new[0].primitive else { unreachable!() };
        m.vertices[0].color = egui::Color32::RED;
        let got = changed_area(&new, &old).expect("meshes only");
        // The button's first triangle (its top-left half) and the text's place, old and new.
        assert_eq!(got.len(), 2, "two areas, not one box over the panel between: {got:?}");
        assert!(got[0].max.y <= 30.0 && got[0].min.x >= 10.0, "the button's area: {:?}", got[0]);
        assert_eq!(got[1], rect(550.0, 780.0, 562.0, 790.0), "the text's area, old and new");
        // Two shapes swapped: both places count (their order changed where they overlap).
        let (a, b) = (rect(100.0, 100.0, 200.0, 200.0), rect(150.0, 150.0, 250.0, 250.0));
        let swapped = changed_area(&[job(SCREEN, &[b, a])], &[job(SCREEN, &[a, b])]).expect("meshes only");
        let cover = swapped.iter().fold(egui::Rect::NOTHING, |u, r| u.union(*r));
        assert!(cover.contains_rect(a.intersect(b)), "the overlap of swapped shapes is in an area: {swapped:?}");
    }

    #[test]
    fn another_number_of_jobs_or_a_new_clip_changes_all_of_those_jobs() {
        let a = vec![job(SCREEN, &[rect(0.0, 0.0, 10.0, 10.0)])];
        // One job more (a tooltip's), after the same one: its shapes only.
        let b = vec![a[0].clone(), job(SCREEN, &[rect(20.0, 20.0, 30.0, 40.0)])];
        assert_eq!(changed_area(&b, &a), Some(vec![rect(20.0, 20.0, 30.0, 40.0)]), "a job more");
        assert_eq!(changed_area(&a, &b), Some(vec![rect(20.0, 20.0, 30.0, 40.0)]), "a job fewer");
        // One job fewer between the same first and last: the one gone and the one changed.
        let c = vec![a[0].clone(), job(SCREEN, &[rect(50.0, 50.0, 60.0, 60.0)]), b[1].clone()];
        let d = vec![a[0].clone(), b[1].clone()];
        assert_eq!(changed_area(&d, &c), Some(vec![rect(50.0, 50.0, 60.0, 60.0)]), "the job gone between");
        // A new clip rectangle: all of the job's shapes, old and new, within their clips.
        let clipped = vec![job(rect(0.0, 0.0, 5.0, 5.0), &[rect(0.0, 0.0, 10.0, 10.0)])];
        assert_eq!(
            changed_area(&clipped, &a),
            Some(vec![rect(0.0, 0.0, 5.0, 5.0), rect(0.0, 0.0, 10.0, 10.0)]),
            "a new clip: old and new shapes within their clips"
        );
    }

    #[test]
    fn areas_merge_where_they_meet_and_keep_out_of_the_sketch() {
        let sketch = px(0, 48, 640, 772);
        let (card, card_before) = (px(700, 300, 1200, 600), px(710, 310, 1210, 590));
        assert_eq!(areas(sketch, &[card, card_before]), Some(vec![px(700, 300, 1210, 600)]));
        // In the status bar, twice, touching: one area more; inside the card's: none.
        let mut got =
            areas(sketch, &[card, px(550, 780, 560, 790), px(559, 781, 570, 791), px(800, 400, 900, 500)]).unwrap();
        got.sort_by_key(|r| (r.min.x, r.min.y));
        assert_eq!(got, vec![px(550, 780, 570, 791), card]);
        // Partly over the preview's viewport is fine (the card is drawn wherever it is), in the
        // sketch's not: a whole frame.
        assert_eq!(areas(sketch, &[px(900, 20, 1000, 60)]), Some(vec![px(900, 20, 1000, 60)]));
        assert_eq!(areas(sketch, &[card, px(100, 100, 120, 120)]), None);
        assert_eq!(areas(sketch, &[card, px(600, 20, 700, 60)]), None);
        // Too many apart.
        let many: Vec<PxRect> = (0..=MAX_AREAS as u32).map(|i| px(i * 20, 0, i * 20 + 10, 10)).collect();
        assert_eq!(areas(sketch, &many), None);
    }

    #[test]
    fn the_card_area_covers_its_boxes_on_screen() {
        let vp = px(640, 48, 1280, 772);
        let cam = Transform::from_xyz(0.0, 0.0, 10.0).looking_at(Vec3::ZERO, Vec3::Y);
        let proj = PerspectiveProjection { aspect_ratio: 640.0 / 724.0, ..default() };
        let clip_from_world = proj.get_clip_from_view() * cam.to_matrix().inverse();
        // A unit box at the origin: around the viewport's centre, symmetric within a tile, and
        // inside the viewport.
        let a = card_area(clip_from_world, vp, [(Affine3A::IDENTITY, Vec3::ZERO, Vec3::splat(0.5))]).bounds();
        let c = (vp.min + vp.max) / 2;
        assert!(a.min.x < c.x && c.x < a.max.x && a.min.y < c.y && c.y < a.max.y, "{a:?} around the centre");
        assert!(vp.contains(&a) && a != vp, "{a:?} inside the viewport, not all of it");
        let tile = super::super::tiles::TILE;
        assert!(
            (a.min.x + a.max.x).abs_diff(2 * c.x) <= tile && (a.min.y + a.max.y).abs_diff(2 * c.y) <= tile,
            "{a:?} symmetric about the centre within a tile"
        );
        // Moved right: the area too; nothing: no area; behind the camera: the whole viewport.
        let right =
            card_area(clip_from_world, vp, [(Affine3A::from_translation(Vec3::X), Vec3::ZERO, Vec3::splat(0.5))])
                .bounds();
        assert!(right.min.x > a.min.x && right.max.x > a.max.x, "{right:?} right of {a:?}");
        assert!(card_area(clip_from_world, vp, []).is_empty(), "no boxes: no tiles");
        let behind = Affine3A::from_translation(Vec3::new(0.0, 0.0, 20.0));
        assert_eq!(card_area(clip_from_world, vp, [(behind, Vec3::ZERO, Vec3::splat(0.5))]).rects(), vec![vp]);
        // A flat square turned 45° about the view axis (a diamond on screen): its corners
        // covered, and the tiles well under the box around them.
        let turned = Affine3A::from_rotation_z(std::f32::consts::FRAC_PI_4);
        let flat = (turned, Vec3::ZERO, Vec3::new(2.0, 2.0, 0.0));
        let tiles = card_area(clip_from_world, vp, [flat]);
        let rects = tiles.rects();
        let in_rects = |p: Vec2| rects.iter().any(|r| r.min.as_vec2().cmple(p).all() && p.cmplt(r.max.as_vec2()).all());
        for corner in [Vec3::new(2.0, 2.0, 0.0), Vec3::new(-2.0, 2.0, 0.0), Vec3::new(2.0, -2.0, 0.0)] {
            let clip = clip_from_world * turned.transform_point3(corner).extend(1.0);
            let ndc = clip.truncate().truncate() / clip.w;
            let p =
                vp.min.as_vec2() + Vec2::new((ndc.x + 1.0) / 2.0, (1.0 - ndc.y) / 2.0) * (vp.max - vp.min).as_vec2();
            assert!(in_rects(p), "the diamond's corner {p} is covered by {rects:?}");
        }
        let (area, bbox) = (rects.iter().map(PxRect::area).sum::<u64>(), tiles.bounds().area());
        assert!(area * 10 < bbox * 7, "a diamond's tiles ({area} px) are well under its box ({bbox} px)");
    }

    #[test]
    fn shapes_are_clipped_to_each_area_in_order_and_dropped_outside() {
        let jobs = vec![
            job(SCREEN, &[rect(0.0, 772.0, 1280.0, 800.0)]),
            job(SCREEN, &[rect(100.0, 100.0, 200.0, 200.0)]),
            job(SCREEN, &[rect(700.0, 100.0, 800.0, 200.0), rect(0.0, 0.0, 1.0, 1.0)]),
        ];
        let areas = [px(640, 48, 1280, 772), px(550, 780, 570, 791)];
        let out = clip_shapes(&jobs, &areas, 1.0);
        let clips: Vec<egui::Rect> = out.iter().map(|j| j.clip_rect).collect();
        // The bar's job touches the status area only (its clip meets the preview's in a line of
        // no pixels); the sketch's rectangle is nowhere; the third job is in the preview.
        assert_eq!(clips, vec![rect(550.0, 780.0, 570.0, 791.0), rect(640.0, 48.0, 1280.0, 772.0)]);
        // Only the triangles there: the third job's two in the preview's area, not the one at the
        // window's corner.
        let egui::epaint::Primitive::Mesh(m) = &out[1].primitive else { unreachable!() };
        assert_eq!((m.indices.len(), m.vertices.len()), (6, 4), "one rectangle's two triangles and four vertices");
        assert!(m.vertices.iter().all(|v| v.pos.x >= 700.0), "the corner's rectangle is left out: {:?}", m.vertices);
        // At 1.5 pixels a point, clips stay whole pixels.
        let out = clip_shapes(&jobs, &[px(825, 1170, 856, 1187)], 1.5);
        assert_eq!(out.len(), 1);
        let c = out[0].clip_rect;
        assert_eq!(((c.min.x * 1.5).round(), (c.max.x * 1.5).round()), (825.0, 856.0));
    }

    #[test]
    fn a_patch_quad_covers_its_pixels_through_the_ui_cameras_projection() {
        // The UI camera's projection as Bevy sets it: the window's logical size, origin at the centre.
        for (window, scale) in
            [(UVec2::new(1280, 800), 1.0), (UVec2::new(780, 1688), 2.0), (UVec2::new(1170, 2532), 3.0)]
        {
            let mut proj = OrthographicProjection::default_2d();
            let logical = window.as_vec2() / scale;
            proj.update(logical.x, logical.y);
            let clip_from_world = proj.get_clip_from_view();
            let r = px(100, 40, 260, 71);
            let tf = patch_place(r, window, scale);
            let to_px = |corner: Vec3| {
                let c = clip_from_world * tf.transform_point(corner).extend(1.0);
                let ndc = c.truncate().truncate() / c.w;
                Vec2::new((ndc.x + 1.0) / 2.0, (1.0 - ndc.y) / 2.0) * window.as_vec2()
            };
            let (lo, hi) = (to_px(Vec3::new(-0.5, 0.5, 0.0)), to_px(Vec3::new(0.5, -0.5, 0.0)));
            assert!(
                lo.abs_diff_eq(r.min.as_vec2(), 1e-3) && hi.abs_diff_eq(r.max.as_vec2(), 1e-3),
                "scale {scale}: the quad covers {lo}..{hi}, not the area {:?}..{:?}",
                r.min,
                r.max
            );
        }
    }

    #[test]
    fn new_glyphs_in_the_font_atlas_leave_the_frame_partial_and_other_textures_do_not() {
        use egui::{ColorImage, ImageData, TextureId, TextureOptions, epaint::ImageDelta};
        let image = || ImageData::Color(std::sync::Arc::new(ColorImage::filled([4, 4], egui::Color32::WHITE)));
        let part = || ImageDelta::partial([8, 16], image(), TextureOptions::LINEAR);
        let full = || ImageDelta::full(image(), TextureOptions::LINEAR);
        // (A delta must be cleared before it is dropped: egui checks that each was applied.)
        let judge = |set: Option<(TextureId, ImageDelta)>, free: Option<TextureId>| {
            let mut t = egui::TexturesDelta::default();
            if let Some((id, d)) = set {
                t.set.insert(id, [d].into_iter().collect());
            }
            t.free.extend(free);
            let whole = changes_drawn_texels(&t);
            t.clear();
            whole
        };
        assert!(!judge(None, None), "no change");
        assert!(!judge(Some((TextureId::default(), part())), None), "new glyphs in the font atlas");
        assert!(judge(Some((TextureId::default(), full())), None), "the whole font atlas");
        assert!(judge(Some((TextureId::Managed(3), part())), None), "part of another texture (an image)");
        assert!(judge(None, Some(TextureId::Managed(3))), "a texture freed");
    }

    #[test]
    fn the_quads_colour_is_the_background_on_an_8_bit_step() {
        let (a, b) = (bevy::color::Srgba::from(background_u8()), bevy::color::Srgba::from(BACKGROUND));
        for (x, y) in [(a.red, b.red), (a.green, b.green), (a.blue, b.blue)] {
            assert!((x * 255.0 - (x * 255.0).round()).abs() < 1e-3 && (x - y).abs() <= 0.5 / 255.0);
        }
    }
}
