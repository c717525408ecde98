// triangle_cull: keeps the triangles of a big indexed mesh that may cover a pixel center of
// the scene target, for an indirect indexed draw (render/triangle_cull.py).
// Bind group 0: u_cull. Group 1 of cs_pack: b_index_source (the index buffer) and
// t_indices_out (a texel of vertex ids per triangle, written when the indices change); of
// cs_project: b_positions (x, y, z per vertex), t_screen_out (each vertex's pixel
// position, written; with SPLAT_PIXELS also its depth and view-space z, for the resolve);
// of cs_cull: t_indices (the packed triangles), t_screen
// (the pixel positions, read), b_kept (the kept triangles' indices), b_args
// (draw_indexed_indirect arguments; [0] counts indices) and, with SPLAT_PIXELS, b_hits.
// Triangles and pixel positions are texels of rows of TEXTURE_ROW, read with textureLoad:
// lavapipe fetches a run of texels faster than it reads storage buffers, and one texel
// of a triangle's three ids faster than three.
// A triangle that covers no pixel center makes no fragment, so the picture is the same.
// A triangle whose bounding box holds one pixel center is kept when the center passes its
// three edge tests; a few centers are each tested with SEVERAL_CENTERS; more, it is kept.
// The tests only ever err toward keeping: each comparison allows every vertex to be off by
// u_cull.margin pixels in x and y (the rasterizer snaps vertices to 1/256 pixel).
// With SPLAT_PIXELS a triangle whose box holds up to 4 x 4 centers is not listed but
// splatted: b_hits keeps each pixel's nearest such triangle covering its center (its depth
// key above its id, one 64-bit atomicMax) for the scene pass's resolve (mesh_pixels.wgsl),
// which shades it there.
// With SLICE_CULL, cs_project also writes each vertex's sides of the slice planes cutting
// the mesh (t_cut_out: bit i when plane i surely cuts it, bit 8 + i when it is not surely
// kept), and cs_cull drops a triangle whose three vertices one plane surely cuts (its
// fragments would all be discarded); one that a plane may cut is listed, never splatted,
// so that the draw's per-fragment test cuts it.
#include "snippets/texel_rows.wgsl"
#include "snippets/cross2.wgsl"
#struct TriangleCullUniforms
@group(0) @binding(0) var<uniform> u_cull: TriangleCullUniforms;
@group(1) @binding(8) var<storage, read> b_index_source: array<u32>;
@group(1) @binding(9) var t_indices_out: texture_storage_2d<rgba32uint, write>;
@group(1) @binding(0) var<storage, read> b_positions: array<f32>;
#if SPLAT_PIXELS
@group(1) @binding(1) var t_screen_out: texture_storage_2d<rgba32float, write>;
#else
@group(1) @binding(1) var t_screen_out: texture_storage_2d<rg32float, write>;
#endif
@group(1) @binding(2) var t_indices: texture_2d<u32>;
@group(1) @binding(3) var t_screen: texture_2d<f32>;
@group(1) @binding(4) var<storage, read_write> b_kept: array<u32>;
@group(1) @binding(5) var<storage, read_write> b_args: array<atomic<u32>>;
#if SPLAT_PIXELS
// Rows of the scene target from the top, as the resolve's fragments count them.
@group(1) @binding(6) var<storage, read_write> b_hits: array<atomic<u64>>;
#endif
#if SLICE_CULL
@group(1) @binding(10) var t_cut_out: texture_storage_2d<r32uint, write>;
@group(1) @binding(11) var t_cut: texture_2d<u32>;

// Model-space point p's sides of the slice planes (see t_cut_out).
fn slice_sides(p: vec3f) -> u32 {
    var sides = 0u;
    for (var i = 0u; i < u_cull.slice_count; i++) {
        let plane = u_cull.slice_planes[i];
        let d = dot(plane.xyz, p) - plane.w;  // its world distance from the plane
        sides |= select(0u, 1u << i, d < -u_cull.slice_margin) |
            select(0u, 256u << i, d < u_cull.slice_margin);
    }
    return sides;
}
#endif

// A vertex's pixel position (y up) and, with SPLAT_PIXELS, depth; see cs_project.
fn screen(vertex: u32) -> vec3f {
    return textureLoad(t_screen, texel(vertex), 0).xyz;
}

// Whether a box of several pixel centers, up to 3 x 3, has each tested (else the triangle
// is kept): a longer pass, worth it for a list drawn again while the view holds still.
override SEVERAL_CENTERS: bool = true;
const MAX_SPAN = 2.0;  // the most centers a side, minus one, SEVERAL_CENTERS tests

fn thread_index(gid: vec3u) -> u32 {
    return gid.y * u_cull.row_threads + gid.x;
}

// Pass 0, one thread a triangle, when the indices change: its vertex ids as one texel.
@compute @workgroup_size(128)
fn cs_pack(@builtin(global_invocation_id) gid: vec3u) {
    let t = thread_index(gid);
    if (t >= u_cull.triangles) {
        return;
    }
    textureStore(t_indices_out, texel(t), vec4u(b_index_source[3u * t],
                 b_index_source[3u * t + 1u], b_index_source[3u * t + 2u], 0u));
}

// Pass 1, one thread a vertex: its pixel position (y up) and depth (kept with SPLAT_PIXELS),
// or, for a vertex outside the view volume's sides, x = -1 and y = its outcode (1 left,
// 2 right, 4 below, 8 above). With SPLAT_PIXELS z is its depth and w its view-space z
// (the resolve's corners, mesh_pixels.wgsl).
@compute @workgroup_size(128)
fn cs_project(@builtin(global_invocation_id) gid: vec3u) {
    let i = thread_index(gid);
    if (i >= u_cull.vertices) {
        return;
    }
    let p = vec3f(b_positions[3u * i], b_positions[3u * i + 1u], b_positions[3u * i + 2u]);
    let clip = u_cull.clip_from_model * vec4f(p, 1.0);
    // Outcodes hold for any w (the planes are half-spaces of clip space); a vertex behind
    // the eye is outside at least one of them.
    let code = select(0u, 1u, clip.x < -clip.w) | select(0u, 2u, clip.x > clip.w)
        | select(0u, 4u, clip.y < -clip.w) | select(0u, 8u, clip.y > clip.w);
    var out = vec4f((clip.xy / clip.w * 0.5 + 0.5) * u_cull.viewport, clip.z / clip.w,
                    (u_cull.view_from_model * vec4f(p, 1.0)).z);
    if (code != 0u || clip.w <= 0.0) {
        out = vec4f(-1.0, f32(code), 0.0, 0.0);
    }
    textureStore(t_screen_out, texel(i), out);
#if SLICE_CULL
    textureStore(t_cut_out, texel(i), vec4u(slice_sides(p), 0u, 0u, 0u));
#endif
}

fn l1(v: vec2f) -> f32 {
    return abs(v.x) + abs(v.y);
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

const DROP = 0u;  // covers no pixel center
const LIST = 1u;  // may cover some: drawn from the list
const SPLAT = 2u;  // its box holds a few centers, its winding sure: splatted (SPLAT_PIXELS)

// The most centers a side, minus one, of the boxes whose triangles are splatted.
const SPLAT_SPAN = 3.0;

fn verdict(a: vec2f, b: vec2f, c: vec2f) -> u32 {
    let outside = vec3<bool>(a.x < 0.0, b.x < 0.0, c.x < 0.0);
    if (any(outside)) {
        // Off the view on one side (every vertex out past the same plane), or clipped.
        return select(DROP, LIST,
                      !all(outside) || (u32(a.y) & u32(b.y) & u32(c.y) & 15u) == 0u);
    }
    let m = u_cull.margin;
    let area = cross2(b - a, c - a);  // > 0: counter-clockwise, a front face
    let area_error = 2.0 * m * (l1(b - a) + l1(c - b) + l1(a - c)) + 4.0 * m * m;
    if (f32(u_cull.cull_sign) * area < -area_error) {
        return DROP;  // the draw culls its side
    }
    // The pixel centers (k + 0.5) within the bounding box, grown by the margin.
    let first = ceil(min(min(a, b), c) - m - 0.5);
    let last = floor(max(max(a, b), c) + m - 0.5);
    if (any(first > last)) {
        return DROP;
    }
    if (abs(area) <= area_error) {
        return LIST;  // a sliver whose winding is unsure
    }
    let span = last - first;
#if SPLAT_PIXELS
    if (all(span <= vec2f(SPLAT_SPAN))) {
        return SPLAT;
    }
#endif
    let sign = select(-1.0, 1.0, area > 0.0);
    let p0 = first + 0.5;
    if (all(first == last)) {
        return select(DROP, LIST, covers(a, b, c, p0, sign));
    }
    if (!SEVERAL_CENTERS || any(span > vec2f(MAX_SPAN))) {
        return LIST;
    }
    for (var j = 0.0; j <= span.y; j += 1.0) {
        for (var i = 0.0; i <= span.x; i += 1.0) {
            if (covers(a, b, c, p0 + vec2f(i, j), sign)) {
                return LIST;
            }
        }
    }
    return DROP;
}

#if SPLAT_PIXELS
// The edge function of p on edge a -> b, evaluated from the end with the smaller vertex
// id: the triangles on either side of an edge get the same number, negated, so every
// center on an edge is covered by one of them at least (no pixel falls between).
fn edge_value(a: vec2f, b: vec2f, ia: u32, ib: u32, p: vec2f) -> f32 {
    if (ia < ib) {
        return cross2(b - a, p - a);
    }
    return -cross2(a - b, p - b);
}

// Splats triangle t (vertex ids ids, a verdict of SPLAT) over each pixel center of its
// box that it covers, unless a vertex's depth lies outside the view volume (false: it is
// listed, and the rasterizer clips it). The depth at a center interpolates the vertices'
// as the rasterizer's does, linearly in screen space.
fn splat_centers(t: u32, ids: vec3u, a: vec3f, b: vec3f, c: vec3f) -> bool {
    if (min(min(a.z, b.z), c.z) < 0.0 || max(max(a.z, b.z), c.z) > 1.0) {
        return false;
    }
    let first = ceil(min(min(a.xy, b.xy), c.xy) - 0.5);
    let last = floor(max(max(a.xy, b.xy), c.xy) - 0.5);
    let area = cross2(b.xy - a.xy, c.xy - a.xy);
    let width = u32(u_cull.viewport.x);
    let top = u32(u_cull.viewport.y) - 1u;
    let id = u64(t);
    for (var y = first.y; y <= last.y; y += 1.0) {
        for (var x = first.x; x <= last.x; x += 1.0) {
            let p = vec2f(x, y) + 0.5;
            // Each edge's value on the triangle's inner side is positive (its winding's).
            let e = vec3f(edge_value(b.xy, c.xy, ids.y, ids.z, p),
                          edge_value(c.xy, a.xy, ids.z, ids.x, p),
                          edge_value(a.xy, b.xy, ids.x, ids.y, p)) / area;
            if (any(e < vec3f(0.0))) {
                continue;
            }
            // e: the center's screen-space weights, for its depth.
            let depth = clamp(dot(e, vec3f(a.z, b.z, c.z)), 0.0, 1.0);
            // Larger keys are nearer; a held key is never 0 (the cleared buffer's).
            let key = max(bitcast<u32>(1.0 - depth), 1u);
            atomicMax(&b_hits[(top - u32(y)) * width + u32(x)], (u64(key) << 32u) | id);
        }
    }
    return true;
}
#endif

// Pass 2, one thread a triangle: appended to b_kept when it may cover a pixel center, as
// its vertex ids (an indexed draw) or as its corner ids 3t + k (a draw whose vertex stage
// pulls triangle t and corner k from the vertex index).
@compute @workgroup_size(128)
fn cs_cull(@builtin(global_invocation_id) gid: vec3u) {
    let t = thread_index(gid);
    if (t >= u_cull.triangles) {
        return;
    }
    let ids = textureLoad(t_indices, texel(t), 0).xyz;
    let i0 = ids.x;
    let i1 = ids.y;
    let i2 = ids.z;
    let a = screen(i0);
    let b = screen(i1);
    let c = screen(i2);
    var v = verdict(a.xy, b.xy, c.xy);
#if SLICE_CULL
    let s0 = textureLoad(t_cut, texel(i0), 0).x;
    let s1 = textureLoad(t_cut, texel(i1), 0).x;
    let s2 = textureLoad(t_cut, texel(i2), 0).x;
    if ((s0 & s1 & s2 & 255u) != 0u) {
        return;  // one plane cuts all of it
    }
    if (v == SPLAT && ((s0 | s1 | s2) >> 8u) != 0u) {
        v = LIST;  // a plane may cut it: the draw's fragments are tested
    }
#endif
#if SPLAT_PIXELS
    if (v == SPLAT && splat_centers(t, vec3u(i0, i1, i2), a, b, c)) {
        return;
    }
#endif
    if (v != DROP) {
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
