//! Filling flat outlines with triangles (lyon's fill tessellator, even-odd, 0.05 mm tolerance),
//! for the 3D preview's plane meshes and the gallery's thumbnails. Plain geometry: no Bevy.

use bevy_prototype_lyon::prelude::tess;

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
        .tessellate_path(
            &path,
            &tess::FillOptions::even_odd().with_tolerance(0.05),
            &mut tess::geometry_builder::simple_builder(&mut buffers),
        )
        .ok()?;
    if buffers.indices.is_empty() {
        return None;
    }
    Some((buffers.vertices.iter().map(|p| [p.x, p.y]).collect(), buffers.indices))
}
