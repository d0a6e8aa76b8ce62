//! The 2D sketch view (bevy_prototype_lyon), on render layer [`SKETCH_LAYER`]: the card in true
//! proportions, planes shaded by orientation (cool vertical, warm horizontal), holes cut out,
//! cuts solid, folds dashed by sense (mountain: short dashes; valley: dash-dot), the selected
//! feature outlined, the tool's live preview, and a refused shape in red.
//!
//! World units are millimetres with y up and the card centred on the origin
//! ([`sheet_to_world2d`]); the camera's orthographic scale is the view's mm per pixel.

use super::doc::{Doc, Notice, Selection};
use super::entities::{EdgeNode, Facing, PlaneNode, Spawned};
use super::input::{Layout, SketchView, TAP_PX, sheet_to_world2d};
use super::schedule::AppSet;
use super::tools::Tool;
use bevy::camera::visibility::RenderLayers;
use bevy::camera::{ClearColorConfig, Viewport};
use bevy::prelude::*;
use bevy_prototype_lyon::prelude::*;
use foldlings_core::geom;
use foldlings_core::model::{EdgeKind, Orientation};
use foldlings_core::sketch::Sense;

pub const SKETCH_LAYER: usize = 1;
pub const BACKGROUND: Color = Color::srgb(0.16, 0.17, 0.19);
pub const VERTICAL: Color = Color::srgb(0.70, 0.81, 0.95);
pub const HORIZONTAL: Color = Color::srgb(0.98, 0.84, 0.66);
pub const CUT: Color = Color::srgb(0.08, 0.08, 0.10);
pub const MOUNTAIN: Color = Color::srgb(0.80, 0.18, 0.12);
pub const VALLEY: Color = Color::srgb(0.10, 0.32, 0.85);
pub const SELECTED: Color = Color::srgb(1.0, 0.78, 0.0);
pub const TOOL: Color = Color::srgb(0.05, 0.55, 0.35);
pub const REFUSED: Color = Color::srgb(0.9, 0.1, 0.1);

pub fn orientation_color(o: Orientation) -> Color {
    match o {
        Orientation::Vertical => VERTICAL,
        Orientation::Horizontal => HORIZONTAL,
    }
}

#[derive(Component)]
pub struct SketchCamera;

#[derive(Component)]
struct Highlight;
#[derive(Component)]
struct ToolShape;
#[derive(Component)]
struct RefusedShape;
/// Rings at the places of the refusal shown ([`Notice::places`]).
#[derive(Component)]
struct RefusalMarks;
/// Dashed outlines of the features that stick out of the closed card (outside the safe area).
#[derive(Component)]
struct SafeAreaShape;
/// The safe-area guide while a box is dragged across the card's fold.
#[derive(Component)]
struct GuideShape;

/// Features that stick out of the closed card are outlined in this colour.
pub const OUTSIDE_SAFE_AREA: Color = Color::srgb(0.85, 0.2, 0.75);

pub fn plugin(app: &mut App) {
    app.add_plugins(ShapePlugin).insert_resource(ClearColor(BACKGROUND)).add_systems(Startup, setup).add_systems(
        Update,
        (
            layout_from_window,
            sketch_camera,
            build_sketch,
            highlight,
            safe_area_marks,
            safe_area_guide,
            tool_preview,
            refused_shape,
            refusal_marks,
        )
            .chain()
            .in_set(AppSet::Visuals),
    );
}

/// The sketch's one material: opaque (every colour of the sketch is), so its meshes go through
/// the 2D opaque pass with a depth test instead of the blended transparent pass, which on a
/// software renderer reads every covered pixel back to blend it (issue 17).
/// `FOLDLINGS_SKETCH_BLEND=1` draws them blended as before (measurements).
#[derive(Resource)]
pub struct SketchMaterial(pub Handle<ColorMaterial>);

fn setup(mut commands: Commands, materials: Option<ResMut<Assets<ColorMaterial>>>) {
    let alpha_mode = if std::env::var_os("FOLDLINGS_SKETCH_BLEND").is_some() {
        bevy::sprite_render::AlphaMode2d::Blend
    } else {
        bevy::sprite_render::AlphaMode2d::Opaque
    };
    // (Headless tests have no renderer and no material assets.)
    let material = materials
        .map(|mut m| m.add(ColorMaterial { color: Color::WHITE, alpha_mode, ..default() }))
        .unwrap_or_default();
    commands.insert_resource(SketchMaterial(material.clone()));
    let mat = || MeshMaterial2d(material.clone());
    commands.spawn((
        super::camera::flat_camera(0, ClearColorConfig::Custom(BACKGROUND)),
        RenderLayers::layer(SKETCH_LAYER),
        SketchCamera,
        Name::new("sketch camera"),
    ));
    // The overlays, hidden until there is something to show, each at its depth above the sketch.
    let overlay = |z: f32| {
        (speck(), mat(), Visibility::Hidden, Transform::from_xyz(0.0, 0.0, z), RenderLayers::layer(SKETCH_LAYER))
    };
    commands.spawn((overlay(4.0), Highlight));
    commands.spawn((overlay(4.5), SafeAreaShape));
    commands.spawn((overlay(4.6), GuideShape));
    commands.spawn((overlay(5.0), ToolShape));
    commands.spawn((overlay(6.0), RefusedShape));
    commands.spawn((overlay(6.5), RefusalMarks));
}

/// Keep [`Layout`] in step with the window size.
pub fn layout_from_window(windows: Query<&Window, With<bevy::window::PrimaryWindow>>, mut layout: ResMut<Layout>) {
    let Ok(w) = windows.single() else { return };
    let size = Vec2::new(w.width(), w.height());
    if layout.window != size {
        layout.window = size;
    }
}

/// A camera viewport from a logical rect.
pub fn viewport(rect: Rect, scale: f32, window_px: UVec2) -> Viewport {
    let min = (rect.min * scale).round().max(Vec2::ZERO).as_uvec2().min(window_px.saturating_sub(UVec2::ONE));
    let max = (rect.max * scale).round().as_uvec2().min(window_px);
    Viewport { physical_position: min, physical_size: (max - min).max(UVec2::ONE), ..default() }
}

fn sketch_camera(
    layout: Res<Layout>,
    doc: Res<Doc>,
    windows: Query<&Window, With<bevy::window::PrimaryWindow>>,
    mut cam: Single<(&mut Camera, &mut Projection, &mut Transform), With<SketchCamera>>,
) {
    if !layout.is_changed() && !doc.is_changed() {
        return;
    }
    let Ok(w) = windows.single() else { return };
    let (camera, projection, tf) = &mut *cam;
    let Some(view) = SketchView::of(&layout, &doc) else {
        camera.is_active = false;
        return;
    };
    camera.is_active = true;
    camera.viewport = Some(viewport(view.rect, w.scale_factor(), w.physical_size()));
    if let Projection::Orthographic(o) = &mut **projection {
        o.scale = view.mm_per_px;
    }
    tf.translation = Vec3::new(view.pan.x, -view.pan.y, tf.translation.z);
}

fn poly(points: impl IntoIterator<Item = Vec2>, closed: bool) -> shapes::Polygon {
    shapes::Polygon { points: points.into_iter().collect(), closed }
}

/// Split a polyline into dashes by a pattern of (on, off) lengths.
pub fn dashes(points: &[Vec2], pattern: &[f32]) -> Vec<Vec<Vec2>> {
    let total: f32 = pattern.iter().sum();
    if points.len() < 2 || total <= 0.0 {
        return vec![];
    }
    let mut out = vec![];
    let mut k = 0; // index in pattern
    let mut left = pattern[0];
    let mut cur: Vec<Vec2> = vec![points[0]];
    for w in points.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = a.distance(b);
        while seg > 0.0 {
            let step = left.min(seg);
            let p = a + (b - a).normalize_or_zero() * step;
            if k % 2 == 0 {
                cur.push(p);
            }
            seg -= step;
            left -= step;
            a = p;
            if left <= geom::EPS as f32 {
                if k % 2 == 0 && cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                }
                k = (k + 1) % pattern.len();
                left = pattern[k];
                cur = vec![a];
            }
        }
    }
    if k % 2 == 0 && cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Whether a stroke would produce any geometry (empty meshes upset the renderer).
fn drawable(lines: &[Vec<Vec2>]) -> bool {
    lines.iter().any(|l| l.len() >= 2)
}

/// A tiny placeholder for shapes with nothing to draw (kept hidden).
fn speck() -> Shape {
    ShapeBuilder::with(&shapes::Circle { radius: 0.01, center: Vec2::ZERO }).fill(Color::NONE).build()
}

fn stroke_shape(lines: &[Vec<Vec2>], color: Color, width: f32) -> Shape {
    if !drawable(lines) {
        return speck();
    }
    let mut b = ShapeBuilder::new();
    for l in lines {
        b = b.add(&poly(l.iter().copied(), false));
    }
    let mut s = Stroke::new(color, width);
    s.options = s.options.with_line_cap(LineCap::Round).with_line_join(LineJoin::Round);
    b.stroke(s).build()
}

/// One mesh of the sketch: the fills of one colour, or the strokes of one kind of edge. The plane
/// and edge entities hold the structure; the sketch draws them in a handful of meshes because a
/// mesh per plane and per edge costs a draw call each (on llvmpipe, 6–7 CPU-ms a frame for the
/// 20-feature example's 42 planes and their edges).
#[derive(Component)]
pub struct SketchPaint;

/// The sketch's meshes for the current planes and edges (and again when the zoom changes line
/// widths).
fn build_sketch(
    mut commands: Commands,
    doc: Res<Doc>,
    layout: Res<Layout>,
    planes: Query<(&PlaneNode, &Facing)>,
    new_facing: Query<(), Changed<Facing>>,
    edges: Query<&EdgeNode>,
    new_edges: Query<(), Added<EdgeNode>>,
    old: Query<Entity, With<SketchPaint>>,
    material: Res<SketchMaterial>,
) {
    if new_edges.is_empty() && new_facing.is_empty() && !layout.is_changed() {
        return;
    }
    let Some(view) = SketchView::of(&layout, &doc) else { return };
    for e in &old {
        commands.entity(e).try_despawn();
    }
    let px = view.mm_per_px;
    let m = &doc.model;
    let card = view.card;
    let w2 = |p: kurbo::Point| sheet_to_world2d(card, [p.x, p.y]);
    let paint = |commands: &mut Commands, shape: Shape, z: f32| {
        commands.spawn((
            shape,
            MeshMaterial2d(material.0.clone()),
            Transform::from_xyz(0.0, 0.0, z),
            RenderLayers::layer(SKETCH_LAYER),
            SketchPaint,
            Spawned,
        ));
    };
    // Fills by colour. Planes are faces of one planar graph and never overlap, so the even-odd
    // rule over all the rings of one colour fills exactly those planes. Holes are not filled:
    // no paper covers them, so they show the background the camera clears to (painting them in
    // that colour shaded their pixels twice; `FOLDLINGS_HOLE_FILL=1` does, for measurements).
    let hole_fill = std::env::var_os("FOLDLINGS_HOLE_FILL").is_some();
    let mut fills: Vec<(Option<Orientation>, Vec<Vec<Vec2>>)> = vec![];
    for (plane, facing) in &planes {
        if plane.hole && !hole_fill {
            continue;
        }
        let key = (!plane.hole).then_some(facing.0);
        let rings =
            m.graph.face_rings(plane.index, geom::FLATTEN_TOL).into_iter().map(|r| r.into_iter().map(w2).collect());
        match fills.iter_mut().find(|(k, _)| *k == key) {
            Some((_, all)) => all.extend(rings),
            None => fills.push((key, rings.collect())),
        }
    }
    for (key, rings) in fills {
        let (color, z) = match key {
            Some(o) => (orientation_color(o), 1.0),
            None => (BACKGROUND, 1.5),
        };
        let mut b = ShapeBuilder::new();
        for r in &rings {
            b = b.add(&poly(r.iter().copied(), true));
        }
        paint(&mut commands, b.fill(Fill { options: FillOptions::even_odd(), color }).build(), z);
    }
    // Strokes by kind: borders, cuts, mountain and valley folds (dashed).
    let (mut borders, mut cuts, mut mountains, mut valleys) = (vec![], vec![], vec![], vec![]);
    for edge in &edges {
        let seg = m.graph.edges[edge.index].seg;
        let pts: Vec<Vec2> = geom::flatten(&seg, geom::FLATTEN_TOL).into_iter().map(w2).collect();
        match edge.kind {
            EdgeKind::Border => borders.push(pts),
            EdgeKind::Cut => cuts.push(pts),
            EdgeKind::Fold(f) => {
                let (pattern, out) = match m.sketch.folds[f].sense {
                    Sense::Mountain => (vec![4.0 * px, 4.0 * px], &mut mountains),
                    Sense::Valley => (vec![10.0 * px, 4.0 * px, 2.0 * px, 4.0 * px], &mut valleys),
                };
                let d = dashes(&pts, &pattern);
                // A piece shorter than one dash is drawn whole.
                if drawable(&d) {
                    out.extend(d);
                } else {
                    out.push(pts);
                }
            }
        }
    }
    for (lines, color, width, z) in
        [(borders, CUT, 1.5, 2.0), (valleys, VALLEY, 1.6, 2.5), (mountains, MOUNTAIN, 1.6, 2.5), (cuts, CUT, 2.0, 3.0)]
    {
        if drawable(&lines) {
            paint(&mut commands, stroke_shape(&lines, color, width * px), z);
        }
    }
}

fn bez_points(path: &kurbo::BezPath) -> Vec<Vec<kurbo::Point>> {
    let mut out: Vec<Vec<kurbo::Point>> = vec![];
    for seg in path.segments() {
        let pts = geom::flatten(&seg, geom::FLATTEN_TOL);
        match out.last_mut() {
            Some(l) if l.last().is_some_and(|q| pts.first().is_some_and(|p| p.distance(*q) < geom::LEN_ZERO)) => {
                l.extend(pts.into_iter().skip(1))
            }
            _ => out.push(pts),
        }
    }
    out
}

/// Show or hide an overlay, marking its visibility changed only when it changes (a redraw of
/// the sketch follows any change: `partial`).
fn show(vis: &mut Mut<Visibility>, on: bool) {
    vis.set_if_neq(if on { Visibility::Inherited } else { Visibility::Hidden });
}

/// The selected feature's outline (and its twin's), with its handles: a ring as large as a
/// finger's tap ([`TAP_PX`]) at each corner, V-fold point and cut end, and at the middle of each
/// fold that drags ([`super::tools::handles`]).
fn highlight(
    doc: Res<Doc>,
    layout: Res<Layout>,
    selection: Res<Selection>,
    mut shape: Single<(&mut Shape, &mut Visibility), With<Highlight>>,
) {
    if !selection.is_changed() && !doc.is_changed() && !layout.is_changed() {
        return;
    }
    let Some(view) = SketchView::of(&layout, &doc) else { return };
    // The selected design feature's outline, and its mirror twin's.
    let lines: Vec<Vec<Vec2>> = selection
        .0
        .map(|i| doc.solved_of(i))
        .unwrap_or_default()
        .into_iter()
        .filter_map(|s| doc.model.features().get(s))
        .flat_map(|f| {
            bez_points(&f.outline)
                .into_iter()
                .map(|r| r.into_iter().map(|p| sheet_to_world2d(view.card, [p.x, p.y])).collect::<Vec<_>>())
        })
        .collect();
    let handles = selection.0.map(|i| super::tools::handles(&doc, i)).unwrap_or_default();
    show(&mut shape.1, drawable(&lines));
    if !drawable(&lines) {
        return;
    }
    let mut b = ShapeBuilder::new();
    for l in &lines {
        b = b.add(&poly(l.iter().copied(), false));
    }
    for h in &handles {
        b = b.add(&shapes::Circle { radius: TAP_PX * view.mm_per_px, center: sheet_to_world2d(view.card, h.at) });
    }
    let mut s = Stroke::new(SELECTED, 4.0 * view.mm_per_px);
    s.options = s.options.with_line_cap(LineCap::Round).with_line_join(LineJoin::Round);
    *shape.0 = b.stroke(s).build();
}

/// Mark the features that stick out past the closed card (`fabrication::safe_area`): the card
/// would not fit its envelope. The status bar counts them.
fn safe_area_marks(
    doc: Res<Doc>,
    layout: Res<Layout>,
    mut shape: Single<(&mut Shape, &mut Visibility), With<SafeAreaShape>>,
) {
    if !doc.is_changed() && !layout.is_changed() {
        return;
    }
    let Some(view) = SketchView::of(&layout, &doc) else { return };
    let px = view.mm_per_px;
    let mut lines = vec![];
    for (i, _) in foldlings_core::fabrication::safe_area(&doc.model) {
        let Some(f) = doc.model.features().get(i) else { continue };
        for ring in bez_points(&f.outline) {
            let mut pts: Vec<Vec2> = ring.into_iter().map(|p| sheet_to_world2d(view.card, [p.x, p.y])).collect();
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            lines.extend(dashes(&pts, &[5.0 * px, 3.0 * px]));
        }
    }
    show(&mut shape.1, drawable(&lines));
    *shape.0 = stroke_shape(&lines, OUTSIDE_SAFE_AREA, 3.0 * px);
}

/// While a box is dragged across the card's fold: dashed lines where its bottom (below) and top
/// (above) may reach for it to stay inside the closed card (`fabrication::box_safe_limits`).
fn safe_area_guide(
    doc: Res<Doc>,
    layout: Res<Layout>,
    tool: Res<Tool>,
    mut shape: Single<(&mut Shape, &mut Visibility), With<GuideShape>>,
) {
    if !tool.is_changed() && !layout.is_changed() {
        return;
    }
    let Some(view) = SketchView::of(&layout, &doc) else { return };
    let card = doc.design.card;
    let mut lines = vec![];
    if let Tool::Box(super::tools::BoxTool::Dragging { from, to }) = &*tool
        && let Some((bottom, top)) =
            foldlings_core::fabrication::box_safe_limits(card.height, from[1].min(to[1]), from[1].max(to[1]))
    {
        let (x0, x1) = (from[0].min(to[0]) - 4.0, from[0].max(to[0]) + 4.0);
        for y in [bottom, top] {
            if y > 0.0 && y < card.height {
                let pts = [sheet_to_world2d(view.card, [x0, y]), sheet_to_world2d(view.card, [x1, y])];
                lines.extend(dashes(&pts, &[3.0 * view.mm_per_px, 3.0 * view.mm_per_px]));
            }
        }
    }
    show(&mut shape.1, drawable(&lines));
    *shape.0 = stroke_shape(&lines, OUTSIDE_SAFE_AREA, 2.0 * view.mm_per_px);
}

fn tool_preview(
    doc: Res<Doc>,
    layout: Res<Layout>,
    tool: Res<Tool>,
    mut shape: Single<(&mut Shape, &mut Visibility), With<ToolShape>>,
) {
    if !tool.is_changed() && !layout.is_changed() {
        return;
    }
    let Some(view) = SketchView::of(&layout, &doc) else { return };
    let px = view.mm_per_px;
    let w2 = |p: &[f64; 2]| sheet_to_world2d(view.card, *p);
    let p = tool.preview();
    let mut lines: Vec<Vec<Vec2>> = p.cuts.iter().map(|c| c.iter().map(w2).collect()).collect();
    let mut handles = p.handles.clone();
    let mut folds = p.folds.clone();
    // A V-fold waiting for its point: mark it on the fold, with the diagonals to the cut's ends.
    if let Some((cut, at)) = &p.apex
        && let Some(apex) = super::tools::vfold_apex(&doc, cut, *at)
    {
        handles.push(apex);
        for end in [cut.first(), cut.last()].into_iter().flatten() {
            folds.push((apex, *end));
        }
    }
    for (a, b) in &folds {
        lines.extend(dashes(&[w2(a), w2(b)], &[6.0 * px, 4.0 * px]));
    }
    let on = drawable(&lines) || !handles.is_empty();
    show(&mut shape.1, on);
    if !on {
        return;
    }
    let mut b = ShapeBuilder::new();
    for l in &lines {
        b = b.add(&poly(l.iter().copied(), false));
    }
    for h in &handles {
        b = b.add(&shapes::Circle { radius: TAP_PX * px * 0.6, center: w2(h) });
    }
    let mut s = Stroke::new(TOOL, 2.5 * px);
    s.options = s.options.with_line_cap(LineCap::Round).with_line_join(LineJoin::Round);
    *shape.0 = b.stroke(s).build();
}

fn refused_shape(
    doc: Res<Doc>,
    layout: Res<Layout>,
    notice: Res<Notice>,
    time: Res<Time>,
    mut shape: Single<(&mut Shape, &mut Visibility), With<RefusedShape>>,
) {
    let visible = notice.visible(time.elapsed_secs()) && notice.shape.len() >= 2;
    let (shape, vis) = &mut *shape;
    show(vis, visible);
    if !notice.is_changed() && !layout.is_changed() {
        return;
    }
    let Some(view) = SketchView::of(&layout, &doc) else { return };
    let mut pts: Vec<Vec2> = notice.shape.iter().map(|p| sheet_to_world2d(view.card, *p)).collect();
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    **shape = stroke_shape(&[pts], REFUSED, 3.0 * view.mm_per_px);
}

/// The rings that mark a refusal's places on the sketch: (centre in the sketch's world mm,
/// radius in mm), one per place, as wide as a tap ([`TAP_PX`]) at any zoom.
pub fn refusal_rings(places: &[[f64; 2]], view: &SketchView) -> Vec<(Vec2, f32)> {
    places.iter().map(|p| (sheet_to_world2d(view.card, *p), 0.5 * TAP_PX * view.mm_per_px)).collect()
}

/// Ring the places of the refusal shown, for as long as it is shown.
fn refusal_marks(
    doc: Res<Doc>,
    layout: Res<Layout>,
    notice: Res<Notice>,
    time: Res<Time>,
    mut shape: Single<(&mut Shape, &mut Visibility), With<RefusalMarks>>,
) {
    let visible = notice.visible(time.elapsed_secs()) && !notice.places.is_empty();
    let (shape, vis) = &mut *shape;
    show(vis, visible);
    if !notice.is_changed() && !layout.is_changed() {
        return;
    }
    let Some(view) = SketchView::of(&layout, &doc) else { return };
    let rings = refusal_rings(&notice.places, &view);
    if rings.is_empty() {
        **shape = speck();
        return;
    }
    let mut b = ShapeBuilder::new();
    for (center, radius) in rings {
        b = b.add(&shapes::Circle { radius, center });
    }
    **shape = b.stroke(Stroke::new(REFUSED, 3.0 * view.mm_per_px)).build();
}
