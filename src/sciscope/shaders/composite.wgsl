// composite: resolves the scene target into the output once: SSAA box filter, tone map
// (exposure, extended Reinhard on luminance with a white level, a gamma adjustment relative
// to the sRGB curve), optional SSAO factors, then the background.
// The output target applies the sRGB encoding; ENCODE_SRGB does it here when it cannot.
// Bind groups: 0 t_scene (rgba16float, premultiplied), u_composite (CompositeUniforms).
#include "snippets/srgb.wgsl"
#include "snippets/tonemap.wgsl"
#struct CompositeUniforms
@group(0) @binding(0) var t_scene: texture_2d<f32>;
@group(0) @binding(1) var<uniform> u_composite: CompositeUniforms;
@group(0) @binding(2) var<uniform> u_background: vec4f;
@group(0) @binding(3) var t_occlusion: texture_2d<f32>;  // SSAO factors (render/ssao.py)

override ENCODE_SRGB: bool = false;
override TRANSPARENT_BG: bool = false;
override OCCLUSION: bool = false;
// The SSAA factor and whether a gamma power applies, as constants: a CPU rasterizer runs
// code behind a uniform's branch for every pixel, and loops on a uniform's count.
override SSAA: u32 = 1u;
override GAMMA_POWER: bool = false;

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((vi << 1u) & 2u), f32(vi & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn tonemap(c: vec3f) -> vec3f {
    return tonemap_color(c, u_composite.exposure, u_composite.white_level);
}

@fragment
fn fs_main(@builtin(position) frag: vec4f) -> @location(0) vec4f {
    let n = SSAA;
    let base = vec2u(frag.xy) * n;
    var acc = vec4f(0.0);
    for (var j = 0u; j < n; j++) {
        for (var i = 0u; i < n; i++) {
            let px = base + vec2u(i, j);
            var c = textureLoad(t_scene, px, 0);
            if (OCCLUSION) {
                c = vec4f(c.rgb * textureLoad(t_occlusion, px, 0).r, c.a);
            }
            acc += c;
        }
    }
    acc = acc / f32(n * n);
    let a = clamp(acc.a, 0.0, 1.0);
    var rgb = vec3f(0.0);
    if (a > 0.0) {
        rgb = clamp(tonemap(acc.rgb * (1.0 / a)), vec3f(0.0), vec3f(1.0));
        if (GAMMA_POWER) {
            rgb = pow(rgb, vec3f(u_composite.gamma_power));
        }
    }
    var out: vec4f;
    if (TRANSPARENT_BG) {
        out = vec4f(select(u_background.rgb, rgb, a > 0.0), a);
    } else {
        let bg = u_background.rgb;
        out = vec4f(rgb * a + bg * (1.0 - a), 1.0);
    }
    if (ENCODE_SRGB) {
        out = vec4f(linear_to_srgb(out.rgb), out.a);
    }
    return out;
}
