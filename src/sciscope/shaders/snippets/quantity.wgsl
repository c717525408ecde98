// quantity: the color a quantity gives an element (scalar through a colormap, or a color),
// and the image lookups of texture-mapped quantities.
// Bindings: @group(2) @binding(0) u_quantity (QuantityUniforms),
//           @group(2) @binding(1) b_qvalues (scalars, 4 floats per element for colors, or
//                                 2 per element for UVs),
//           @group(2) @binding(2) t_cmap, @group(2) @binding(3) smp_cmap,
//           @group(2) @binding(4) t_qdata (image of texture-mapped kinds; 1x1 otherwise),
//           @group(2) @binding(5) b_qalpha (opacity per element of a transparency quantity).
// Overrides: QUANTITY_KIND 0 = none, 1 = scalar, 2 = color, 3 = parameterization,
//            4 = texture scalar, 5 = texture color (render/quantity.py);
//            ALPHA_LOCATION 0 = no transparency quantity, else the entry shader's
//            location code + 1 of the elements b_qalpha holds.
//            ISOLINES / CATEGORICAL false leave that code out (render/quantity.py sets them
//            from the quantity; true: the uniform decides). lavapipe runs both sides of a
//            branch on a uniform, so code that is switched off still cost every fragment.
#struct QuantityUniforms
@group(2) @binding(0) var<uniform> u_quantity: QuantityUniforms;
@group(2) @binding(1) var<storage, read> b_qvalues: array<f32>;
@group(2) @binding(2) var t_cmap: texture_2d<f32>;
@group(2) @binding(3) var smp_cmap: sampler;
@group(2) @binding(4) var t_qdata: texture_2d<f32>;
@group(2) @binding(5) var<storage, read> b_qalpha: array<f32>;
override QUANTITY_KIND: u32 = 0u;
override ALPHA_LOCATION: u32 = 0u;
override ISOLINES: bool = true;
override CATEGORICAL: bool = true;

// Opacity of one element from the transparency quantity (1 without one).
fn element_alpha(index: u32) -> f32 {
    if (ALPHA_LOCATION == 0u) {
        return 1.0;
    }
    return clamp(b_qalpha[index], 0.0, 1.0);
}

fn scalar_value(index: u32) -> f32 {
    return b_qvalues[index];
}

fn is_nan(v: f32) -> bool {
    // NaN is the only value that is neither below nor at/above zero.
    return !(v < 0.0) && !(v >= 0.0);
}

// Spreads consecutive categories over [0, 1) (van der Corput order, as polyscope);
// negative ones start a third of the way round.
fn distinct_real(k: i32) -> f32 {
    var start = 0.0;
    if (k < 0) {
        start = 1.0 / 3.0;
    }
    return fract(start + f32(reverseBits(u32(abs(k)))) / 4294967296.0);
}

// Linear RGBA for a scalar value: colormap lookup, missing color for NaN, isoline stripes.
// v_width: fwidth of the value, taken by the caller in uniform control flow (0 if unknown).
fn scalar_color(v: f32, v_width: f32) -> vec4f {
    if (is_nan(v)) {
        return vec4f(srgb_to_linear(u_quantity.missing_color.rgb), 1.0);
    }
    var rgb: vec3f;
    if (CATEGORICAL && u_quantity.categorical != 0u) {
        let n = textureDimensions(t_cmap).x;
        let t = distinct_real(i32(round(v)));
        rgb = textureLoad(t_cmap, vec2u(min(u32(t * f32(n)), n - 1u), 0u), 0).rgb;
        return vec4f(rgb, 1.0);
    }
    let t = clamp((v - u_quantity.vmin) * u_quantity.inv_span, 0.0, 1.0);
    rgb = textureSampleLevel(t_cmap, smp_cmap, vec2f(t, 0.5), 0.0).rgb;
    return vec4f(apply_isolines(rgb, v, v_width), 1.0);
}

// Stripes darken every other band of one period; contours draw thin lines at multiples of
// the period, about 3 * thickness pixels wide whatever the zoom.
fn apply_isolines(rgb: vec3f, v: f32, v_width: f32) -> vec3f {
    let period = u_quantity.isoline_period;
    let phase = v / period;
    let width = v_width / period;
    if (!ISOLINES || u_quantity.isolines_enabled == 0u || period <= 0.0) {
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

fn element_uv(index: u32) -> vec2f {
    return vec2f(b_qvalues[2u * index], b_qvalues[2u * index + 1u]);
}

fn load_texel(p: vec2i, size: vec2i) -> vec4f {
    return textureLoad(t_qdata, clamp(p, vec2i(0), size - vec2i(1)), 0);
}

// The texels a lookup at uv reads and their weights: one texel ('nearest'), or the four
// around the point with bilinear weights between texel centers, clamped at the border.
// Filtering is done here so r32float images need no 'float32-filterable' feature.
fn image_taps(uv: vec2f, texels: ptr<function, array<vec4f, 4>>) -> vec4f {
    let size = vec2i(textureDimensions(t_qdata));
    var st = uv;
    if (u_quantity.image_flip_v != 0u) {
        st.y = 1.0 - st.y;  // image row 0 is the top (v = 1)
    }
    let x = st * vec2f(size);
    if (u_quantity.filter_nearest != 0u) {
        (*texels)[0] = load_texel(vec2i(floor(x)), size);
        return vec4f(1.0, 0.0, 0.0, 0.0);
    }
    let p = x - vec2f(0.5);
    let i = vec2i(floor(p));
    let f = p - floor(p);
    (*texels)[0] = load_texel(i, size);
    (*texels)[1] = load_texel(i + vec2i(1, 0), size);
    (*texels)[2] = load_texel(i + vec2i(0, 1), size);
    (*texels)[3] = load_texel(i + vec2i(1, 1), size);
    return vec4f((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
}

// (value, 1) of a scalar image at uv, or (0, 0) where NaN texels carry most of the weight
// (missing values blend with their finite neighbors only).
fn image_scalar(uv: vec2f) -> vec2f {
    var t: array<vec4f, 4>;
    let w = image_taps(uv, &t);
    var acc = 0.0;
    var wsum = 0.0;
    for (var k = 0; k < 4; k++) {
        if (w[k] > 0.0 && !is_nan(t[k].x)) {
            acc += w[k] * t[k].x;
            wsum += w[k];
        }
    }
    if (wsum < 0.5) {
        return vec2f(0.0);
    }
    return vec2f(acc / wsum, 1.0);
}

// Linear RGBA of a color image at uv; texels blend in their sRGB encoding, as polyscope.
fn image_rgba(uv: vec2f) -> vec4f {
    var t: array<vec4f, 4>;
    let w = image_taps(uv, &t);
    let c = w.x * t[0] + w.y * t[1] + w.z * t[2] + w.w * t[3];
    return vec4f(srgb_to_linear(c.rgb), c.a);
}
