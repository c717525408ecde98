// triangle_cull: keeps the triangles of a big indexed mesh that may cover a pixel center of
// the scene target, for an indirect indexed draw (render/triangle_cull.py).
// Bind group 0: u_cull. Group 1 of cs_project: t_positions (x, y, z per vertex) and
// t_screen_out (each vertex's pixel position, written); of cs_cull: t_indices (3 per
// triangle), t_screen (the same positions, read), b_kept (the kept triangles' indices),
// b_args (draw_indexed_indirect arguments; [0] counts indices).
// Positions, indices and pixel positions are texels of rows of TEXTURE_ROW, read with
// textureLoad: lavapipe fetches texels several times faster than it reads storage buffers.
// A triangle that covers no pixel center makes no fragment, so the picture is the same.
// A triangle whose bounding box holds one pixel center is kept when the center passes its
// three edge tests; a few centers are each tested with SEVERAL_CENTERS; more, it is kept.
// The tests only ever err toward keeping: each comparison allows every vertex to be off by
// u_cull.margin pixels in x and y (the rasterizer snaps vertices to 1/256 pixel).
#struct TriangleCullUniforms
@group(0) @binding(0) var<uniform> u_cull: TriangleCullUniforms;
@group(1) @binding(0) var t_positions: texture_2d<f32>;
@group(1) @binding(1) var t_screen_out: texture_storage_2d<rg32float, write>;
@group(1) @binding(2) var t_indices: texture_2d<u32>;
@group(1) @binding(3) var t_screen: texture_2d<f32>;
@group(1) @binding(4) var<storage, read_write> b_kept: array<u32>;
@group(1) @binding(5) var<storage, read_write> b_args: array<atomic<u32>>;

const TEXTURE_ROW_BITS = 13u;  // rows of 8192 texels (render/triangle_cull.py TEXTURE_ROW)

fn texel(i: u32) -> vec2u {
    return vec2u(i & ((1u << TEXTURE_ROW_BITS) - 1u), i >> TEXTURE_ROW_BITS);
}

fn screen(vertex: u32) -> vec2f {
    return textureLoad(t_screen, texel(vertex), 0).xy;
}

// Whether a box of several pixel centers, up to 3 x 3, has each tested (else the triangle
// is kept): a longer pass, worth it for a list drawn again while the view holds still.
override SEVERAL_CENTERS: bool = true;
const MAX_SPAN = 2.0;  // the most centers a side, minus one, SEVERAL_CENTERS tests

fn thread_index(gid: vec3u) -> u32 {
    return gid.y * u_cull.row_threads + gid.x;
}

// Pass 1, one thread a vertex: its pixel position (y up), or, for a vertex outside the
// view volume's sides, x = -1 and y = its outcode (1 left, 2 right, 4 below, 8 above).
@compute @workgroup_size(128)
fn cs_project(@builtin(global_invocation_id) gid: vec3u) {
    let i = thread_index(gid);
    if (i >= u_cull.vertices) {
        return;
    }
    let p = vec3f(textureLoad(t_positions, texel(3u * i), 0).x,
                  textureLoad(t_positions, texel(3u * i + 1u), 0).x,
                  textureLoad(t_positions, texel(3u * i + 2u), 0).x);
    let clip = u_cull.clip_from_model * vec4f(p, 1.0);
    // Outcodes hold for any w (the planes are half-spaces of clip space); a vertex behind
    // the eye is outside at least one of them.
    let code = select(0u, 1u, clip.x < -clip.w) | select(0u, 2u, clip.x > clip.w)
        | select(0u, 4u, clip.y < -clip.w) | select(0u, 8u, clip.y > clip.w);
    var pixel = (clip.xy / clip.w * 0.5 + 0.5) * u_cull.viewport;
    if (code != 0u || clip.w <= 0.0) {
        pixel = vec2f(-1.0, f32(code));
    }
    textureStore(t_screen_out, texel(i), vec4f(pixel, 0.0, 0.0));
}

fn l1(v: vec2f) -> f32 {
    return abs(v.x) + abs(v.y);
}

fn cross2(a: vec2f, b: vec2f) -> f32 {
    return a.x * b.y - a.y * b.x;
}

// Whether the triangle's edge a -> b may have pixel center p on its inner side (sign: the
// winding's), allowing for each end being off by the margin in x and y.
fn inside_edge(a: vec2f, b: vec2f, p: vec2f, sign: f32) -> bool {
    let m = u_cull.margin;
    return sign * cross2(b - a, p - a) >= -(m * (l1(p - a) + l1(p - b)) + 2.0 * m * m);
}

// Whether pixel center p may lie inside the triangle (sign: its winding's).
fn covers(a: vec2f, b: vec2f, c: vec2f, p: vec2f, sign: f32) -> bool {
    return inside_edge(a, b, p, sign) && inside_edge(b, c, p, sign) &&
        inside_edge(c, a, p, sign);
}

fn kept(a: vec2f, b: vec2f, c: vec2f) -> bool {
    let outside = vec3<bool>(a.x < 0.0, b.x < 0.0, c.x < 0.0);
    if (any(outside)) {
        // Off the view on one side (every vertex out past the same plane), or clipped.
        return !all(outside) || (u32(a.y) & u32(b.y) & u32(c.y) & 15u) == 0u;
    }
    let m = u_cull.margin;
    let area = cross2(b - a, c - a);  // > 0: counter-clockwise, a front face
    let area_error = 2.0 * m * (l1(b - a) + l1(c - b) + l1(a - c)) + 4.0 * m * m;
    if (f32(u_cull.cull_sign) * area < -area_error) {
        return false;  // the draw culls its side
    }
    // The pixel centers (k + 0.5) within the bounding box, grown by the margin.
    let first = ceil(min(min(a, b), c) - m - 0.5);
    let last = floor(max(max(a, b), c) + m - 0.5);
    if (any(first > last)) {
        return false;
    }
    if (abs(area) <= area_error) {
        return true;  // a sliver whose winding is unsure
    }
    let sign = select(-1.0, 1.0, area > 0.0);
    let p0 = first + 0.5;
    if (all(first == last)) {
        return covers(a, b, c, p0, sign);
    }
    let span = last - first;
    if (!SEVERAL_CENTERS || any(span > vec2f(MAX_SPAN))) {
        return true;
    }
    for (var j = 0.0; j <= span.y; j += 1.0) {
        for (var i = 0.0; i <= span.x; i += 1.0) {
            if (covers(a, b, c, p0 + vec2f(i, j), sign)) {
                return true;
            }
        }
    }
    return false;
}

// Pass 2, one thread a triangle: appended to b_kept when it may cover a pixel center, as
// its vertex ids (an indexed draw) or as its corner ids 3t + k (a draw whose vertex stage
// pulls triangle t and corner k from the vertex index).
@compute @workgroup_size(128)
fn cs_cull(@builtin(global_invocation_id) gid: vec3u) {
    let t = thread_index(gid);
    if (t >= u_cull.triangles) {
        return;
    }
    let i0 = textureLoad(t_indices, texel(3u * t), 0).x;
    let i1 = textureLoad(t_indices, texel(3u * t + 1u), 0).x;
    let i2 = textureLoad(t_indices, texel(3u * t + 2u), 0).x;
    if (kept(screen(i0), screen(i1), screen(i2))) {
        let k = atomicAdd(&b_args[0], 3u);
        if (u_cull.emit_corners != 0u) {
            b_kept[k] = 3u * t;
            b_kept[k + 1u] = 3u * t + 1u;
            b_kept[k + 2u] = 3u * t + 2u;
        } else {
            b_kept[k] = i0;
            b_kept[k + 1u] = i1;
            b_kept[k + 2u] = i2;
        }
    }
}
