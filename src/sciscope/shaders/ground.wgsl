// ground: polyscope's 'tile' ground plane, a large quad below the scene with a light
// concrete-gray tile grid that fades out with distance from the scene center.
// Modes (MODE): 0 tile; 1 tile + the mirrored scene blended in; 2 shadow only, a
// black plane whose alpha is the shadow (render/ground_effects.py renders both textures).
// Snippets: camera, color, peel (a layer of 'pretty' transparency with PEEL on).
// Bind groups: 0 camera; 1 u_ground (GroundUniforms);
// 2 t_mirror (the mirrored view, x flipped), t_shadow (the light's depth map).
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/peel.wgsl"
#struct GroundUniforms
@group(1) @binding(0) var<uniform> u_ground: GroundUniforms;
@group(2) @binding(0) var t_mirror: texture_2d<f32>;
@group(2) @binding(1) var t_shadow: texture_depth_2d;

// The mode as a constant, not a uniform: lavapipe runs both sides of a branch on a uniform,
// so every tile fragment paid for the shadow taps and the mirror read.
override MODE: u32 = 0u;

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) coord: vec2f,
    @location(1) view_pos: vec3f,
    @location(2) world: vec3f,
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
    out.world = world;
    return out;
}

fn hash2(p: vec2f) -> f32 {
    return fract(sin(dot(p, vec2f(12.9898, 78.233))) * 43758.5453);
}

// Fraction of shadow-map taps around the ground point covered by something above it.
fn shadow_at(world: vec3f) -> f32 {
    let clip = u_ground.light_view_proj * vec4f(world, 1.0);
    let size = vec2f(textureDimensions(t_shadow));
    let uv = vec2f(clip.x * 0.5 + 0.5, 0.5 - clip.y * 0.5);
    let center = vec2i(floor(uv * size));
    let n = i32(u_ground.blur_iters);
    let hi = vec2i(size) - 1;
    var covered = 0.0;
    for (var i = -n; i <= n; i++) {
        for (var j = -n; j <= n; j++) {
            let texel = center + 2 * vec2i(i, j);
            if (all(texel >= vec2i(0)) && all(texel <= hi)) {
                let d = textureLoad(t_shadow, texel, 0);
                covered += select(0.0, 1.0, d < clip.z - 1e-4);
            }
        }
    }
    let taps = f32((2 * n + 1) * (2 * n + 1));
    return covered / taps;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    // Each tile gets a slightly different gray, like poured concrete slabs.
    let cell = floor(in.coord);
    var shade = 0.6 + 0.04 * hash2(cell);
    // Thin dark joints between tiles, anti-aliased over one pixel; they fade where a pixel
    // spans a large part of a tile (far away), instead of flickering.
    let f = abs(in.coord - round(in.coord));
    let aa = max(fwidth(in.coord).x, fwidth(in.coord).y);
    let joint = 1.0 - smoothstep(0.006, 0.006 + aa, min(f.x, f.y));
    shade = mix(shade, shade * 0.35, joint * clamp(1.0 - 6.0 * aa, 0.0, 1.0));
    // Fade out far from the scene center, and when seen from below.
    let radius = length(in.coord);
    var alpha = (1.0 - smoothstep(8.0, 8.5, radius)) * u_ground.view_fade;
    peel_discard(in.clip.xy, in.clip.z);
    if (MODE == 2u) {
        let shadow = shadow_at(in.world);
        alpha = alpha * u_ground.shadow_darkness * sqrt(sqrt(shadow));  // shadow^(1/4), without pow
        if (alpha <= 0.0) {
            discard;
        }
        return vec4f(0.0, 0.0, 0.0, alpha);  // black: the tone map keeps it
    }
    if (alpha <= 0.0) {
        discard;
    }
    var color = srgb_to_linear(vec3f(shade));
    if (MODE == 1u) {
        let dims = vec2i(textureDimensions(t_mirror));
        let p = vec2i(floor(in.clip.xy));
        let mirror = textureLoad(t_mirror, vec2i(dims.x - 1 - p.x, p.y), 0);
        color = mix(color, mirror.rgb, u_ground.reflection_weight * mirror.a);
    }
    return scene_output(vec4f(color, alpha));
}
