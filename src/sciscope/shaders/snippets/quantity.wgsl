// quantity: the color a quantity gives an element (scalar through a colormap, or a color).
// Bindings: @group(2) @binding(0) u_quantity (QuantityUniforms),
//           @group(2) @binding(1) b_qvalues (scalars, or 4 floats per element for colors),
//           @group(2) @binding(2) t_cmap, @group(2) @binding(3) smp_cmap.
// Overrides: QUANTITY_KIND 0 = none, 1 = scalar, 2 = color.
#struct QuantityUniforms
@group(2) @binding(0) var<uniform> u_quantity: QuantityUniforms;
@group(2) @binding(1) var<storage, read> b_qvalues: array<f32>;
@group(2) @binding(2) var t_cmap: texture_2d<f32>;
@group(2) @binding(3) var smp_cmap: sampler;
override QUANTITY_KIND: u32 = 0u;

fn scalar_value(index: u32) -> f32 {
    return b_qvalues[index];
}

fn is_nan(v: f32) -> bool {
    // NaN is the only value that is neither below nor at/above zero.
    return !(v < 0.0) && !(v >= 0.0);
}

// Linear RGBA for a scalar value: colormap lookup, missing color for NaN, isoline stripes.
// v_width: fwidth of the value, taken by the caller in uniform control flow (0 if unknown).
fn scalar_color(v: f32, v_width: f32) -> vec4f {
    if (is_nan(v)) {
        return vec4f(srgb_to_linear(u_quantity.missing_color.rgb), 1.0);
    }
    var rgb: vec3f;
    if (u_quantity.categorical != 0u) {
        let n = textureDimensions(t_cmap).x;
        let k = u32(abs(round(v)));
        // Spread consecutive categories over the colormap (van der Corput order).
        let t = fract(0.3333 + f32(reverseBits(k)) / 4294967296.0);
        rgb = textureLoad(t_cmap, vec2u(min(u32(t * f32(n)), n - 1u), 0u), 0).rgb;
        return vec4f(rgb, 1.0);
    }
    let span = u_quantity.vmax - u_quantity.vmin;
    var t = 0.0;
    if (abs(span) > 0.0) {
        t = clamp((v - u_quantity.vmin) / span, 0.0, 1.0);
    }
    rgb = textureSampleLevel(t_cmap, smp_cmap, vec2f(t, 0.5), 0.0).rgb;
    return vec4f(apply_isolines(rgb, v, v_width), 1.0);
}

// Stripes darken every other band of one period; contours draw thin lines at multiples of
// the period, about 3 * thickness pixels wide whatever the zoom.
fn apply_isolines(rgb: vec3f, v: f32, v_width: f32) -> vec3f {
    let period = u_quantity.isoline_period;
    let phase = v / period;
    let width = v_width / period;
    if (u_quantity.isolines_enabled == 0u || period <= 0.0) {
        return rgb;
    }
    if (u_quantity.isoline_style == 0u) {
        let m = phase - 2.0 * floor(phase / 2.0);
        if (m > 1.0) {
            return rgb * u_quantity.isoline_darkness;
        }
        return rgb;
    }
    let dist = abs(phase - round(phase)) / max(width, 1e-8);
    let line = 1.0 - smoothstep(0.0, 3.0 * u_quantity.contour_thickness + 1.0, dist);
    return mix(rgb, rgb * u_quantity.isoline_darkness, line);
}

fn element_rgba(index: u32) -> vec4f {
    let o = 4u * index;
    let c = vec4f(b_qvalues[o], b_qvalues[o + 1u], b_qvalues[o + 2u], b_qvalues[o + 3u]);
    return vec4f(srgb_to_linear(c.rgb), c.a);
}
