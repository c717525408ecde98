// matcap: material lighting from four matcap images (R, G, B, K) blended by the base color.
// Bindings: @group(1) @binding(1) t_matcap (texture_2d_array, 4 layers),
//           @group(1) @binding(2) smp_matcap.
// Overrides: MATERIAL_FLAT skips lighting so the base color shows as given.
//            MATCAP_BAKED: layer 0 already holds the blend for the one base color of the
//            whole draw (SharedResources.baked_matcap_view): one sample instead of four.
//            MATCAP_SEPARABLE: the material's channels are independent (core/materials.py
//            is_separable): layers E and K, and the blend is c * E + K, two samples.
//            MATCAP_PACKED: separable with a gray K, held in the alpha of layer E: one
//            sample.
@group(1) @binding(1) var t_matcap: texture_2d_array<f32>;
@group(1) @binding(2) var smp_matcap: sampler;
override MATERIAL_FLAT: bool = false;
override MATCAP_BAKED: bool = false;
override MATCAP_SEPARABLE: bool = false;
override MATCAP_PACKED: bool = false;

// base: linear color in [0, 1]; n_view: unit normal in view space. Returns linear HDR.
fn light_surface(base: vec3f, n_view: vec3f) -> vec3f {
    if (MATERIAL_FLAT) {
        return inverse_tonemap(base);
    }
    let uv = vec2f(n_view.x, -n_view.y) * 0.49 + vec2f(0.5);
    if (MATCAP_BAKED) {
        return textureSampleLevel(t_matcap, smp_matcap, uv, 0, 0.0).rgb;
    }
    let c = clamp(base, vec3f(0.0), vec3f(1.0));
    if (MATCAP_PACKED) {
        let packed = textureSampleLevel(t_matcap, smp_matcap, uv, 0, 0.0);
        return c * packed.rgb + vec3f(packed.a);
    }
    if (MATCAP_SEPARABLE) {
        let tint = textureSampleLevel(t_matcap, smp_matcap, uv, 0, 0.0).rgb;
        return c * tint + textureSampleLevel(t_matcap, smp_matcap, uv, 1, 0.0).rgb;
    }
    let r = textureSampleLevel(t_matcap, smp_matcap, uv, 0, 0.0).rgb;
    let g = textureSampleLevel(t_matcap, smp_matcap, uv, 1, 0.0).rgb;
    let b = textureSampleLevel(t_matcap, smp_matcap, uv, 2, 0.0).rgb;
    let k = textureSampleLevel(t_matcap, smp_matcap, uv, 3, 0.0).rgb;
    return c.r * r + c.g * g + c.b * b + (1.0 - c.r - c.g - c.b) * k;
}
