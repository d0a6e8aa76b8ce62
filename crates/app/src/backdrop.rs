//! The card's backdrop (issue 17): in a partial frame, the background behind the card is painted
//! again by the preview camera itself, after the card, and only where the card left no paper.
//!
//! A partial frame paints the background again where the card is and was
//! ([`super::partial`]). Painted first (by a camera before the card), each pixel the card then covers is
//! painted twice, and a slanted card covers about half of the tiles around it. The backdrop's
//! quads are drawn in the preview camera's transparent phase, which comes after the opaque card,
//! at the far end of the depth range, with the depth test on, no blending and no depth written.
//! Where the card is, the test fails before the pixel is shaded. On a software renderer every
//! pixel shaded is the frame's cost.
//!
//! Units: a quad is Bevy's unit square, placed by its transform in the preview camera's clip
//! space: translation and scale in x and y are in the viewport's normalized coordinates (-1 to 1,
//! y up), [`place`]. Its colour is given as it is (linear), as a 2D `ColorMaterial`'s is.

use super::tiles::PxRect;
use bevy::prelude::*;

/// One of the backdrop's quads (placed by [`place`], or scaled to nothing).
#[derive(Component)]
pub struct BackdropQuad;

/// The backdrop's flat colour (`backdrop.wgsl`).
#[derive(Asset, TypePath, bevy::render::render_resource::AsBindGroup, Debug, Clone)]
pub struct BackdropMaterial {
    #[uniform(0)]
    pub color: LinearRgba,
}

impl Material for BackdropMaterial {
    fn vertex_shader() -> bevy::shader::ShaderRef {
        "embedded://foldlings_app/backdrop.wgsl".into()
    }

    fn fragment_shader() -> bevy::shader::ShaderRef {
        "embedded://foldlings_app/backdrop.wgsl".into()
    }

    /// The transparent phase: drawn after the opaque card, so the depth test can leave out the
    /// card's pixels.
    fn alpha_mode(&self) -> AlphaMode {
        AlphaMode::Blend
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
        // Opaque after all: the colour replaces the pixel (no blending to read it first).
        if let Some(fragment) = descriptor.fragment.as_mut() {
            for target in fragment.targets.iter_mut().flatten() {
                target.blend = None;
            }
        }
        descriptor.primitive.cull_mode = None;
        Ok(())
    }
}

pub fn plugin(app: &mut App) {
    bevy::asset::embedded_asset!(app, "backdrop.wgsl");
    app.add_plugins(MaterialPlugin::<BackdropMaterial>::default());
}

/// The transform that puts the unit square over `rect` (window pixels) in `viewport`'s clip
/// space; `rect` is within `viewport`.
pub fn place(rect: PxRect, viewport: PxRect) -> Transform {
    let (origin, size) = (viewport.min.as_vec2(), (viewport.max - viewport.min).as_vec2().max(Vec2::ONE));
    let ndc = |p: UVec2| {
        let f = (p.as_vec2() - origin) / size;
        Vec2::new(f.x * 2.0 - 1.0, 1.0 - f.y * 2.0)
    };
    let (a, b) = (ndc(rect.min), ndc(rect.max));
    let centre = (a + b) / 2.0;
    Transform::from_xyz(centre.x, centre.y, 0.0).with_scale(Vec3::new(b.x - a.x, a.y - b.y, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quad_is_placed_over_its_rectangle_in_clip_space() {
        let vp = PxRect { min: UVec2::new(640, 48), max: UVec2::new(1280, 772) };
        // All of the viewport: the square from -1 to 1.
        let all = place(vp, vp);
        assert!(all.translation.truncate().length() < 1e-6, "centred: {all:?}");
        assert!((all.scale - Vec3::new(2.0, 2.0, 1.0)).length() < 1e-6, "two wide and high: {all:?}");
        // Its top left quarter: corners at (-1, 1) and (0, 0), whatever the viewport's corner.
        let quarter = PxRect { min: vp.min, max: vp.min + (vp.max - vp.min) / 2 };
        let t = place(quarter, vp);
        let corner = |x: f32, y: f32| t.transform_point(Vec3::new(x, y, 0.0)).truncate();
        assert!((corner(-0.5, 0.5) - Vec2::new(-1.0, 1.0)).length() < 1e-6, "top left {}", corner(-0.5, 0.5));
        assert!((corner(0.5, -0.5) - Vec2::ZERO).length() < 1e-6, "bottom right {}", corner(0.5, -0.5));
        // A tile: 16 pixels of 640 are 0.05 across.
        let tile = PxRect { min: UVec2::new(656, 48), max: UVec2::new(672, 64) };
        let t = place(tile, vp);
        assert!((t.scale.x - 0.05).abs() < 1e-6 && (t.scale.y - 2.0 * 16.0 / 724.0).abs() < 1e-6, "{t:?}");
    }
}
