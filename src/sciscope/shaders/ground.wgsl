// ground: polyscope's 'tile' ground plane, a large quad below the scene with a light
// concrete-gray tile grid that fades out with distance from the scene center.
// Snippets: camera, color. Bind groups: 0 camera; 1 u_ground (GroundUniforms).
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#struct GroundUniforms
@group(1) @binding(0) var<uniform> u_ground: GroundUniforms;

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) coord: vec2f,
    @location(1) view_pos: vec3f,
};

const CORNERS = array<vec2f, 6>(
    vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0),
    vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, 1.0),
);

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VertexOut {
    let c = CORNERS[vi] * u_ground.extent;
    let world = u_ground.center.xyz + c.x * u_ground.axis_u.xyz + c.y * u_ground.axis_v.xyz;
    let view_pos = (u_camera.view * vec4f(world, 1.0)).xyz;
    var out: VertexOut;
    out.clip = view_to_clip(view_pos);
    out.coord = c / u_ground.tile_size;
    out.view_pos = view_pos;
    return out;
}

fn hash2(p: vec2f) -> f32 {
    return fract(sin(dot(p, vec2f(12.9898, 78.233))) * 43758.5453);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    // Each tile gets a slightly different gray, like poured concrete slabs.
    let cell = floor(in.coord);
    let shade = 0.6 + 0.04 * hash2(cell);
    var rgb = vec3f(shade);
    // Thin dark joints between tiles, anti-aliased over one pixel; they fade where a pixel
    // spans a large part of a tile (far away), instead of flickering.
    let f = abs(in.coord - round(in.coord));
    let aa = max(fwidth(in.coord).x, fwidth(in.coord).y);
    let joint = 1.0 - smoothstep(0.006, 0.006 + aa, min(f.x, f.y));
    rgb = mix(rgb, rgb * 0.35, joint * clamp(1.0 - 6.0 * aa, 0.0, 1.0));
    // Fade out far from the scene center, and when seen from below.
    let radius = length(in.coord);
    var alpha = 1.0 - smoothstep(8.0, 8.5, radius);
    let eye_world = u_camera.inv_view[3].xyz;
    let height = dot(eye_world - u_ground.center.xyz, u_ground.normal.xyz);
    alpha = alpha * smoothstep(0.0, 0.1, height / u_camera.length_scale);
    if (alpha <= 0.0) {
        discard;
    }
    return vec4f(srgb_to_linear(rgb), alpha);
}
