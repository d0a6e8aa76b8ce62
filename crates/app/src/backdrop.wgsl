// The card's backdrop (backdrop.rs): a quad placed by its transform in the preview camera's
// clip space (x, y: -1 to 1 across the viewport, y up), at the far end of the depth range, so the
// depth test leaves out every pixel the card covers; drawn in one flat colour.
#import bevy_pbr::mesh_functions

struct Backdrop {
    color: vec4<f32>,
}

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> backdrop: Backdrop;

struct Vertex {
    @builtin(instance_index) instance_index: u32,
    @location(0) position: vec3<f32>,
}

// In front of the cleared depth (0, reverse-Z) and behind all paper: the nearest the preview
// lets the card be is 50 mm and the farthest 5 m (input.rs `zoom`), so paper's depth (0.1 / its
// distance) is at least 2e-5.
const FAR: f32 = 1e-6;

@vertex
fn vertex(v: Vertex) -> @builtin(position) vec4<f32> {
    let p = mesh_functions::get_world_from_local(v.instance_index) * vec4(v.position, 1.0);
    return vec4(p.xy, FAR, 1.0);
}

@fragment
fn fragment() -> @location(0) vec4<f32> {
    return backdrop.color;
}
