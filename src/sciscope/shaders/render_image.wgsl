// render_image: a depth (+ normal, color) image drawn as one fullscreen triangle in the
// scene pass. Each pixel's depth is a distance along the scene camera's view ray; the
// fragment turns it into a view-space point and writes its frag_depth, so geometry and the
// image occlude each other correctly. The image is resampled to the target (nearest pixel).
// Snippets: camera, color, matcap, peel (a layer of 'pretty' transparency with PEEL on).
// Bind groups: 0 camera; 1 u_image (RenderImageUniforms),
// t_matcap + smp_matcap (matcap.wgsl), t_depth (r32float, < 0: empty), t_normal (world
// normals), t_color (sRGB RGBA, straight alpha).
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/matcap.wgsl"
#include "snippets/peel.wgsl"
#struct RenderImageUniforms
@group(1) @binding(0) var<uniform> u_image: RenderImageUniforms;
@group(1) @binding(3) var t_depth: texture_2d<f32>;
@group(1) @binding(4) var t_normal: texture_2d<f32>;
@group(1) @binding(5) var t_color: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4f {
    // One triangle covering the viewport: (-1, -1), (3, -1), (-1, 3).
    let xy = vec2f(f32((vi << 1u) & 2u), f32(vi & 2u));
    return vec4f(xy * 2.0 - 1.0, 0.0, 1.0);
}

struct FragOut {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_main(@builtin(position) frag: vec4f) -> FragOut {
    let size = vec2i(u_image.image_size);
    let texel = clamp(vec2i(floor(frag.xy * u_image.image_size * u_camera.viewport.zw)),
                      vec2i(0), size - vec2i(1));
    // inf (empty) is uploaded as -1: WGSL may assume floats are finite.
    let d = textureLoad(t_depth, texel, 0).r;
    if (d < 0.0) {
        discard;
    }
    let ndc = vec2f(frag.x * u_camera.viewport.z * 2.0 - 1.0,
                    1.0 - frag.y * u_camera.viewport.w * 2.0);
    let span = vec2f(ndc.x / u_camera.proj[0][0], ndc.y / u_camera.proj[1][1]);
    var p_view: vec3f;
    if (u_camera.is_ortho != 0u) {
        p_view = vec3f(span, -d);
    } else {
        p_view = d * normalize(vec3f(span, -1.0));
    }
    let base = textureLoad(t_color, texel, 0);
    let alpha = base.a * u_image.alpha;
    if (alpha <= 0.0) {
        discard;
    }
    var rgb: vec3f;
    if (u_image.lit != 0u) {
        var n = vec3f(0.0, 0.0, 1.0);
        if (u_image.has_normals != 0u) {
            let nv = (u_camera.view * vec4f(textureLoad(t_normal, texel, 0).xyz, 0.0)).xyz;
            if (dot(nv, nv) > 1e-12) {
                n = normalize(nv);
                // Light the side that faces the camera.
                if (dot(n, p_view) > 0.0) {
                    n = -n;
                }
            }
        }
        rgb = light_surface(srgb_to_linear(base.rgb), n);
    } else {
        rgb = inverse_tonemap(srgb_to_linear(base.rgb));
    }
    var out: FragOut;
    out.color = scene_output(vec4f(rgb, alpha));
    out.depth = clamp(depth_of_view_point(p_view), 0.0, 1.0);
    peel_discard(frag.xy, out.depth);
    return out;
}
