// image_quad: an image quantity drawn as one textured quad in the scene pass, either over
// the whole viewport (show_fullscreen; drawn just behind the near plane, so it covers the
// scene) or on the image rectangle of a camera view's frustum (show_in_camera_billboard;
// world-space corners, depth-tested with the scene). Colors are shown as given (unlit),
// nearest texel, with alpha = the image's alpha times its transparency.
// Snippets: camera, color, peel (a layer of 'pretty' transparency with PEEL on).
// Bind groups: 0 camera; 1 u_quad (ImageQuadUniforms), t_color (sRGB RGBA, straight alpha,
// row 0 at the top).
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/peel.wgsl"
#struct ImageQuadUniforms
@group(1) @binding(0) var<uniform> u_quad: ImageQuadUniforms;
@group(1) @binding(1) var t_color: texture_2d<f32>;

// NDC depth of a fullscreen image: in front of everything, yet behind "no previous layer"
// (depth 0) when peeling.
const FULLSCREEN_DEPTH: f32 = 1e-6;

struct VertexOut {
    @builtin(position) pos: vec4f,
    @location(0) uv: vec2f,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VertexOut {
    // Corners 0 upper left, 1 upper right, 2 lower left, 3 lower right; two triangles.
    var quad = array<u32, 6>(0u, 2u, 1u, 1u, 2u, 3u);
    let c = quad[vi];
    let p = u_quad.corners[c];
    var out: VertexOut;
    out.uv = vec2f(f32(c & 1u), f32(c >> 1u));
    if (u_quad.fullscreen != 0u) {
        out.pos = vec4f(p.xy, FULLSCREEN_DEPTH, 1.0);
    } else {
        out.pos = u_camera.proj * (u_camera.view * vec4f(p.xyz, 1.0));
    }
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    let size = vec2i(u_quad.image_size);
    let texel = clamp(vec2i(floor(in.uv * u_quad.image_size)), vec2i(0), size - vec2i(1));
    let base = textureLoad(t_color, texel, 0);
    let alpha = base.a * u_quad.alpha;
    if (alpha <= 0.0) {
        discard;
    }
    peel_discard(in.pos.xy, in.pos.z);
    return scene_output(vec4f(inverse_tonemap(srgb_to_linear(base.rgb)), alpha));
}
