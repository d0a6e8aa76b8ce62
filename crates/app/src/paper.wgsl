// Paper in the 3D preview: a flat colour lit by ambient light plus two soft directional lights on
// the side of the paper the camera sees (the same sum as preview.rs `PaperUniform::shade`), or, for outlines,
// the colour as it is. A plane is flat, so its light is the same all over it.
#import bevy_pbr::forward_io::VertexOutput
#import bevy_pbr::mesh_view_bindings::view

struct Paper {
    color: vec4<f32>,
    // xyz: direction towards the light (unit), w: its strength.
    key: vec4<f32>,
    fill: vec4<f32>,
    // x: ambient light, y: 1 lit, 0 the colour as it is.
    ambient: vec4<f32>,
}

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> paper: Paper;

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    if paper.ambient.y == 0.0 {
        return paper.color;
    }
    var n = normalize(in.world_normal);
    // On a plane the sign is the same at every point: the side the eye is on.
    if dot(n, view.world_position - in.world_position.xyz) < 0.0 {
        n = -n;
    }
    let k = paper.ambient.x + paper.key.w * max(dot(n, paper.key.xyz), 0.0) + paper.fill.w * max(dot(n, paper.fill.xyz), 0.0);
    return vec4(min(paper.color.rgb * k, vec3(1.0)), paper.color.a);
}
