// ssao: screen-space ambient occlusion, read from the scene depth alone.
// Every structure writes its exact depth (ray-cast points, tubes and arrows included), so
// each pixel's view-space position, and its normal from the neighbouring positions, are
// recovered here; no structure draws anything extra for this pass.
// fs_occlusion: hemisphere samples around the normal, rotated per pixel by a 4x4 ordered
// pattern; fs_blur: a depth-aware 4x4 box that averages exactly one period of that pattern.
// Bind group 0: t_depth, u_ssao (SSAOUniforms); fs_blur also reads t_ao (the raw occlusion).
#struct SSAOUniforms
@group(0) @binding(0) var t_depth: texture_depth_2d;
@group(0) @binding(1) var<uniform> u_ssao: SSAOUniforms;
@group(0) @binding(2) var t_ao: texture_2d<f32>;

const GOLDEN_ANGLE: f32 = 2.39996323;
const TAU: f32 = 6.28318531;
// sin of the smallest elevation above the tangent plane that counts as an occluder
const MIN_ELEVATION: f32 = 0.1;

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((vi << 1u) & 2u), f32(vi & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn clamp_pixel(px: vec2i) -> vec2i {
    return clamp(px, vec2i(0), vec2i(u_ssao.size) - vec2i(1));
}

// The view-space position of the surface seen at pixel px (clamped to the target).
fn view_position(px: vec2i) -> vec3f {
    let p = clamp_pixel(px);
    let depth = textureLoad(t_depth, p, 0);
    let ndc = vec2f((f32(p.x) + 0.5) / u_ssao.size.x * 2.0 - 1.0,
                    1.0 - (f32(p.y) + 0.5) / u_ssao.size.y * 2.0);
    let v = u_ssao.inv_proj * vec4f(ndc, depth, 1.0);
    return v.xyz / v.w;
}

fn is_ortho() -> bool {
    return u_ssao.proj[3][3] == 1.0;
}

// The normal at p from its neighbours; on each axis the side with the smaller depth step
// is used, so silhouettes do not bend the normal towards the background.
fn view_normal(px: vec2i, p: vec3f) -> vec3f {
    let l = view_position(px - vec2i(1, 0));
    let r = view_position(px + vec2i(1, 0));
    let u = view_position(px - vec2i(0, 1));
    let d = view_position(px + vec2i(0, 1));
    let dx = select(p - l, r - p, abs(r.z - p.z) < abs(p.z - l.z));
    let dy = select(p - u, d - p, abs(d.z - p.z) < abs(p.z - u.z));
    var n = normalize(cross(dx, dy));
    let to_eye = select(-p, vec3f(0.0, 0.0, 1.0), is_ortho());
    if (dot(n, to_eye) < 0.0) {
        n = -n;
    }
    return n;
}

fn ordered_rotation(px: vec2i) -> f32 {
    let pattern = array<f32, 16>(0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0,
                                 3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);
    let q = vec2u(px) % vec2u(4u);
    return pattern[q.y * 4u + q.x] / 16.0 * TAU;
}

fn to_pixel(s: vec3f) -> vec2i {
    let clip = u_ssao.proj * vec4f(s, 1.0);
    let ndc = clip.xy / clip.w;
    return vec2i(floor(vec2f((ndc.x * 0.5 + 0.5) * u_ssao.size.x,
                             (0.5 - ndc.y * 0.5) * u_ssao.size.y)));
}

@fragment
fn fs_occlusion(@builtin(position) frag: vec4f) -> @location(0) vec4f {
    let px = vec2i(frag.xy);
    if (textureLoad(t_depth, px, 0) >= 1.0) {
        return vec4f(1.0);  // background
    }
    let p = view_position(px);
    let n = view_normal(px, p);
    let helper = select(vec3f(1.0, 0.0, 0.0), vec3f(0.0, 1.0, 0.0), abs(n.x) > 0.9);
    let t = normalize(cross(helper, n));
    let b = cross(n, t);
    let rotation = ordered_rotation(px);
    let count = max(u_ssao.sample_count, 1u);
    let size = vec2i(u_ssao.size);
    var occlusion = 0.0;
    for (var i = 0u; i < count; i++) {
        // Cosine-weighted directions on a golden-angle spiral; lengths from another
        // low-discrepancy sequence, biased towards the center.
        let f = (f32(i) + 0.5) / f32(count);
        let sin_t = sqrt(f);
        let phi = f32(i) * GOLDEN_ANGLE + rotation;
        let dir = t * (sin_t * cos(phi)) + b * (sin_t * sin(phi)) + n * sqrt(1.0 - f);
        let g = fract(f32(i) * 0.754877666 + 0.5);
        let s = p + dir * (u_ssao.radius * mix(0.1, 1.0, g * g));
        let spx = to_pixel(s);
        if (any(spx < vec2i(0)) || any(spx >= size)) {
            continue;
        }
        // The surface seen where the sample projects occludes when it lies in front of
        // the sample and above p's tangent plane. The plane test keeps flat surfaces from
        // shadowing themselves through the pixel grid's rounding of the sample position.
        let q = view_position(spx);
        let v = q - p;
        let dist = max(length(v), 1e-12);
        let above = dot(n, v) > max(u_ssao.bias, MIN_ELEVATION * dist);
        // Occluders much farther than the radius (a distant wall behind an edge) fade out.
        let in_range = smoothstep(0.0, 1.0, u_ssao.radius / dist);
        occlusion += select(0.0, in_range, above && q.z >= s.z + u_ssao.bias);
    }
    let ao = clamp(1.0 - u_ssao.strength * occlusion / f32(count), 0.0, 1.0);
    return vec4f(ao, ao, ao, 1.0);
}

@fragment
fn fs_blur(@builtin(position) frag: vec4f) -> @location(0) vec4f {
    let px = vec2i(frag.xy);
    if (textureLoad(t_depth, px, 0) >= 1.0) {
        return vec4f(1.0);
    }
    let zc = view_position(px).z;
    var sum = 0.0;
    var weight = 0.0;
    for (var j = -2; j < 2; j++) {
        for (var i = -2; i < 2; i++) {
            let q = clamp_pixel(px + vec2i(i, j));
            let w = select(0.0, 1.0, abs(view_position(q).z - zc) < u_ssao.radius);
            sum += w * textureLoad(t_ao, q, 0).r;
            weight += w;
        }
    }
    let ao = sum / max(weight, 1.0);
    return vec4f(ao, ao, ao, 1.0);
}
