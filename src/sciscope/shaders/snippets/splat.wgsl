// splat: opaque impostors splatted by compute shaders (render/splat.py), for the entry
// shaders point_splat.wgsl, curve_splat.wgsl and vector_splat.wgsl. Each element (a
// point, an edge, a node, an arrow) has a screen footprint, whose pixels' rays are cast
// by the element's thread (or, with SPLAT_TOGETHER, by its workgroup's threads together):
//   cs_depth  keeps each pixel's nearest hit (atomicMax of a key that grows toward the
//             eye, so that the cleared buffer, 0, is the farthest); elements the splat
//             cannot draw exactly (too wide, crossing the near plane) are listed instead.
//             With PACKED_HITS (64-bit atomics) the key and the element's id are one word
//             and this is the only pass
//   cs_id     otherwise, the same rays again: where an element's key is the pixel's, its
//             id is kept
// In a layer of depth peeling (PEEL, render/peel.py) only hits behind the last layer are
// kept, and the depth pass counts each of them as that layer's fragments are counted
// (snippets/peel.wgsl).
// Dense structures take the depth pass in two phases (u_splat.phase): every
// u_splat.sample_stride-th element first, then cs_tiles keeps each tile's farthest held
// key, then the other elements, passing over an element whose nearest possible hit is
// farther than the held key of every tile it covers (keys only grow, so it could not win
// a pixel there). The id pass tests the tiles too.
//   vs_resolve  the splatted pixels' rectangle; the entry's fs_resolve shades each
//             pixel's element (splat_pixel_element) and writes its depth, meeting the
//             other structures
// The entry shader provides:
//   const LISTED_VERTICES: u32        vertices of one listed element in its vs_listed
//   fn splat_footprint(element: u32) -> Footprint   (kind, p0, p1, flags; then splat_rect,
//                                                     or sphere_footprint for a sphere)
//   fn splat_front(fp: Footprint, xy: vec2f) -> f32  the hit's -z on ray xy, or SPLAT_MISS
// Bind group 3 (compute): u_splat, s_hits or s_keys and s_ids, s_listed, s_listed_args,
//              s_tiles;
//              (draw):    u_splat, r_hits or r_ids (and r_keys), r_listed, r_listed_args.
// Includes snippets/camera.wgsl.
#include "snippets/camera.wgsl"
#struct SplatUniforms
@group(3) @binding(0) var<uniform> u_splat: SplatUniforms;
#if PACKED_HITS
// Each pixel's nearest hit as one 64-bit word, its depth key above its id, so that one
// atomicMax keeps both (and the largest id on equal depths: no flicker).
@group(3) @binding(1) var<storage, read_write> s_hits: array<atomic<u64>>;
#else
@group(3) @binding(1) var<storage, read_write> s_keys: array<atomic<u32>>;
@group(3) @binding(2) var<storage, read_write> s_ids: array<atomic<u32>>;
#endif
@group(3) @binding(3) var<storage, read_write> s_listed: array<u32>;
// draw_indirect arguments: vertices (LISTED_VERTICES per element), instances, first
// vertex and first instance; then the bounds of the splatted pixels, for the resolve:
// the first column and row, and the last ones + 1
@group(3) @binding(4) var<storage, read_write> s_listed_args: array<atomic<u32>, 8>;
// The smallest held key of each SPLAT_TILE x SPLAT_TILE pixel tile (0: a pixel holds
// none), rows of u_splat.tiles_x tiles; written by cs_tiles between the two phases.
@group(3) @binding(5) var<storage, read_write> s_tiles: array<u32>;
#if PACKED_HITS
@group(3) @binding(6) var<storage, read> r_hits: array<vec2u>;  // (id, depth key)
#else
@group(3) @binding(6) var<storage, read> r_ids: array<u32>;
#endif
@group(3) @binding(7) var<storage, read> r_listed: array<u32>;
@group(3) @binding(8) var<storage, read> r_listed_args: array<u32, 8>;
#if !PACKED_HITS
@group(3) @binding(9) var<storage, read> r_keys: array<u32>;  // (for splat_resolve_depth)
#endif

// The camera projection, as an override (see point_vertex in point_cloud.wgsl).
override SPLAT_ORTHO: bool = false;
// u_splat.phase, which elements a depth pass takes: 0 all; 1 every sample_stride-th (from
// 0); 2 the others, each tested against s_tiles (render/splat.py's TILE_SAMPLE, TILE_REST).
// A uniform, not an override: one pipeline for every phase (fewer to compile).
// Whether the id pass tests elements against s_tiles (written this frame).
override SPLAT_ID_TILES: bool = false;
const SPLAT_TILE = 8u;  // render/splat.py's TILE

const SPLAT_NONE = 0u;  // culled or off screen
const SPLAT_PIXELS = 1u;  // splatted over the pixels lo..hi (hi exclusive)
const SPLAT_LISTED = 2u;  // rasterized
const SPLAT_MISS = 3.0e38;

struct Footprint {
    kind: u32,
    lo: vec2u,
    hi: vec2u,
    p0: vec4f,  // the entry's element data (e.g. a view-space center and radius)
    p1: vec4f,
    flags: u32,
    // The smallest -z of any hit (0, the default, skips nothing): a pixel already holding
    // a nearer key is passed over without casting its ray.
    near: f32,
};

// Pixel (x, y)'s ray, the one a rasterized fragment at its center casts, is set by the
// pair  pixel * scale + offset: in perspective the ray from the eye through that point of
// the plane z = -1, in ortho the ray down -z from that point of the plane z = 0.
struct PixelRays {
    scale: vec2f,
    offset: vec2f,
};

fn pixel_rays() -> PixelRays {
    let p = u_camera.proj;
    let vp = u_camera.viewport;
    let ndc_scale = vec2f(2.0 * vp.z, -2.0 * vp.w);
    let ndc_offset = vec2f(vp.z - 1.0, 1.0 - vp.w);  // pixel centers
    let shift = select(vec2f(p[2][0], p[2][1]), -vec2f(p[3][0], p[3][1]), SPLAT_ORTHO);
    let inv = 1.0 / vec2f(p[0][0], p[1][1]);
    return PixelRays(ndc_scale * inv, (ndc_offset + shift) * inv);
}

// A view-space point on ray xy, as the rasterized fragments' view_pos (view_ray_origin
// and view_ray_dir give the ray back).
fn ray_view_pos(xy: vec2f) -> vec3f {
    return vec3f(xy, -1.0);
}

// A screen rectangle in pixels (behind: it reaches the eye's plane).
struct Rect {
    lo: vec2f,
    hi: vec2f,
    behind: bool,
};

fn empty_rect() -> Rect {
    return Rect(vec2f(1e30), vec2f(-1e30), false);
}

// The rectangle with a sphere's image. In perspective, per axis, the two planes through
// the eye tangent to the sphere: lines x = s (-z) at distance r from the center (cx, cz)
// give  s = (-cx cz +- r sqrt(cx^2 + cz^2 - r^2)) / (cz^2 - r^2).
fn rect_add_sphere(r: Rect, c: vec3f, radius: f32) -> Rect {
    let p = u_camera.proj;
    let scale = vec2f(p[0][0], p[1][1]);
    var lo: vec2f;  // the image's corners in NDC
    var hi: vec2f;
    if (SPLAT_ORTHO) {
        let shift = vec2f(p[3][0], p[3][1]);
        lo = scale * (c.xy - radius) + shift;
        hi = scale * (c.xy + radius) + shift;
    } else {
        let den = c.z * c.z - radius * radius;
        if (c.z >= 0.0 || den <= 0.0) {  // reaches the eye's plane
            return Rect(r.lo, r.hi, true);
        }
        let root = radius * sqrt(max(c.xy * c.xy + c.z * c.z - radius * radius, vec2f(0.0)));
        let shift = vec2f(p[2][0], p[2][1]);
        lo = scale * (-c.xy * c.z - root) / den - shift;
        hi = scale * (-c.xy * c.z + root) / den - shift;
    }
    return rect_add_ndc(r, lo, hi);
}

// The rectangle with the image of a view-aligned square (center c, half side `half`), as
// point_cloud.wgsl's QUAD_MODE billboards.
fn rect_add_quad(r: Rect, c: vec3f, half: f32) -> Rect {
    let p = u_camera.proj;
    let scale = vec2f(p[0][0], p[1][1]);
    if (SPLAT_ORTHO) {
        let shift = vec2f(p[3][0], p[3][1]);
        return rect_add_ndc(r, scale * (c.xy - half) + shift, scale * (c.xy + half) + shift);
    }
    if (c.z >= 0.0) {
        return Rect(r.lo, r.hi, true);
    }
    let shift = vec2f(p[2][0], p[2][1]);
    return rect_add_ndc(r, scale * (c.xy - half) / -c.z - shift,
                        scale * (c.xy + half) / -c.z - shift);
}

// The rectangle grown by the NDC box lo..hi.
fn rect_add_ndc(r: Rect, lo: vec2f, hi: vec2f) -> Rect {
    let size = vec2f(f32(u_splat.width), f32(u_splat.height));
    // NDC y grows up, pixel rows down.
    let px_lo = vec2f(lo.x + 1.0, 1.0 - hi.y) * 0.5 * size;
    let px_hi = vec2f(hi.x + 1.0, 1.0 - lo.y) * 0.5 * size;
    return Rect(min(r.lo, px_lo), max(r.hi, px_hi), r.behind);
}

// `fp` splatted over the pixels whose centers lie in `r` (clamped to the target): or
// listed, when a corner is behind the eye or a side is wider than u_splat.max_side; or
// none, off screen.
fn splat_rect(fp: Footprint, r: Rect) -> Footprint {
    var out = fp;
    if (r.behind) {
        out.kind = SPLAT_LISTED;
        return out;
    }
    let size = vec2f(f32(u_splat.width), f32(u_splat.height));
    let first = vec2i(ceil(clamp(r.lo - 0.5, vec2f(-1.0), size + 1.0)));
    let last = vec2i(floor(clamp(r.hi - 0.5, vec2f(-1.0), size + 1.0))) + 1;
    let a = max(first, vec2i(0));
    let b = min(last, vec2i(size));
    out.kind = SPLAT_NONE;
    if (any(b <= a)) {
        return out;
    }
    let side = b - a;
    out.kind = select(SPLAT_PIXELS, SPLAT_LISTED, u32(max(side.x, side.y)) > u_splat.max_side);
    out.lo = vec2u(a);
    out.hi = vec2u(b);
    return out;
}

// The sphere's front on ray xy, as -z (the ray parameter with the ray's z step -1).
fn sphere_front(xy: vec2f, c: vec3f, r: f32) -> f32 {
    if (SPLAT_ORTHO) {
        let dxy = xy - c.xy;
        let s = r * r - dot(dxy, dxy);
        return select(-(c.z + sqrt(s)), SPLAT_MISS, s < 0.0);
    }
    let a = dot(xy, xy) + 1.0;
    let dc = dot(xy, c.xy) - c.z;
    let disc = dc * dc - a * (dot(c, c) - r * r);
    return select((dc - sqrt(disc)) / a, SPLAT_MISS, disc < 0.0);
}

// The view-space point where a resolve fragment's ray meets a sphere (at the silhouette,
// where rounding could miss by a hair, the ray's closest approach to the center).
fn sphere_pixel_hit(frag: vec4f, center: vec3f, radius: f32) -> vec3f {
    let xy = splat_pixel_ray(frag);
    var minus_z = sphere_front(xy, center, radius);
    if (minus_z == SPLAT_MISS) {
        minus_z = select((dot(xy, center.xy) - center.z) / (dot(xy, xy) + 1.0), -center.z,
                         SPLAT_ORTHO);
    }
    return splat_ray_point(xy, minus_z);
}

// The view-space point at -z `minus_z` on ray xy.
fn splat_ray_point(xy: vec2f, minus_z: f32) -> vec3f {
    return select(minus_z * vec3f(xy, -1.0), vec3f(xy, -minus_z), SPLAT_ORTHO);
}

// The footprint of a sphere (view-space center c, radius r; p0 = (c, r)), culled where
// `cut` (by a slice plane) or r <= 0, listed where the rasterizer would clip it.
fn sphere_footprint(c: vec3f, r: f32, cut: bool) -> Footprint {
    var fp: Footprint;
    fp.kind = SPLAT_NONE;
    fp.p0 = vec4f(c, r);
    if (r <= 0.0 || cut) {
        return fp;
    }
    if (!SPLAT_ORTHO && c.z + r >= 0.0) {  // reaches the eye's plane
        fp.kind = select(SPLAT_LISTED, SPLAT_NONE, c.z - r >= 0.0);
        return fp;
    }
    let front = depth_of_view_point(vec3f(c.xy, c.z + r));
    if (front > 1.0) {  // wholly beyond the far plane
        return fp;
    }
    if (front < 0.0) {  // crosses the near plane
        fp.kind = SPLAT_LISTED;
        return fp;
    }
    fp.near = -(c.z + r);
    return splat_rect(fp, rect_add_sphere(empty_rect(), c, r));
}

// The depth key of a hit's -z: larger is nearer, never 0 for a hit (the unsigned order
// of floats: flip the sign bit of positives, all bits of negatives).
fn depth_key(minus_z: f32) -> u32 {
    let bits = bitcast<u32>(minus_z);
    return ~select(bits | 0x80000000u, ~bits, (bits & 0x80000000u) != 0u);
}

// What a splat pass needs of one element at each pixel (no pixels: lo == hi).
struct SplatWork {
    p0: vec4f,
    p1: vec4f,
    lo: vec2u,
    hi: vec2u,  // exclusive
    flags: u32,
    bound: u32,  // the largest key of any of the element's hits
    id: u32,
};

fn held_key(i: u32) -> u32 {
#if PACKED_HITS
    return u32(atomicLoad(&s_hits[i]) >> 32u);
#else
    return atomicLoad(&s_keys[i]);
#endif
}

// One pixel of an element: its ray's hit kept where it is the nearest (with the element's
// id, or in the id pass the id alone where its key is the pixel's).
fn splat_pixel(work: SplatWork, pixel: vec2u, rays: PixelRays, ids_pass: bool) {
    let i = pixel.y * u_splat.width + pixel.x;
    // A plain load first: most pixels of a dense cloud already hold a nearer hit.
    let held = held_key(i);
    let nearer_held = held > work.bound;
    // A peeling layer's depth pass counts every hit behind the last layer, held or not.
    let counted = PEEL && !ids_pass;
    if (nearer_held && !counted) {
        return;
    }
    var fp: Footprint;
    fp.p0 = work.p0;
    fp.p1 = work.p1;
    fp.flags = work.flags;
    let xy = vec2f(pixel) * rays.scale + rays.offset;
    let minus_z = splat_front(fp, xy);
    if (minus_z == SPLAT_MISS) {
        return;
    }
    if (PEEL) {
        // Only hits behind the last layer count; one behind a held hit is, as that one
        // is. (The id pass tests them too: it must find the depth pass's keys bit for
        // bit, and the same code gives them.)
        if (!nearer_held &&
            !peel_behind(vec2i(pixel), depth_of_view_point(splat_ray_point(xy, minus_z)))) {
            return;
        }
        if (counted) {
            peel_count(vec2i(pixel));
        }
        if (nearer_held) {
            return;
        }
    }
    let key = depth_key(minus_z);
#if PACKED_HITS
    if (key >= held) {
        atomicMax(&s_hits[i], (u64(key) << 32u) | u64(work.id));
    }
#else
    if (ids_pass) {
        if (key == held) {
            atomicMax(&s_ids[i], work.id);  // the largest id on equal depths: no flicker
        }
    } else if (key > held) {
        atomicMax(&s_keys[i], key);
    }
#endif
}

fn work_pixels(work: SplatWork) -> u32 {
    let side = work.hi - work.lo;
    return side.x * side.y;
}

// The element of a pass's thread (u_splat.elements or more: none).
fn phase_element(thread: u32) -> u32 {
    let stride = u_splat.sample_stride;
    if (u_splat.phase == 1u) {
        return thread * stride;
    }
    if (u_splat.phase == 2u) {
        return thread + thread / (stride - 1u) + 1u;  // skips the multiples of stride
    }
    return thread;
}

// Whether every tile under the pixels lo..hi holds keys larger than `bound`: an element no
// nearer than that cannot win any of its pixels, now or later in the frame.
fn tiles_hide(lo: vec2u, hi: vec2u, bound: u32) -> bool {
    let first = lo / SPLAT_TILE;
    let last = (hi - 1u) / SPLAT_TILE;
    for (var ty = first.y; ty <= last.y; ty = ty + 1u) {
        for (var tx = first.x; tx <= last.x; tx = tx + 1u) {
            if (s_tiles[ty * u_splat.tiles_x + tx] <= bound) {
                return false;
            }
        }
    }
    return true;
}

// The element's footprint and what its pixels need. The depth pass lists what it cannot
// splat.
fn splat_work(element: u32, ids_pass: bool) -> SplatWork {
    var work: SplatWork;
    if (element >= u_splat.elements) {
        return work;
    }
    let fp = splat_footprint(element);
    if (fp.kind == SPLAT_LISTED && !ids_pass) {
        s_listed[atomicAdd(&s_listed_args[0], LISTED_VERTICES) / LISTED_VERTICES] = element;
    }
    if (fp.kind != SPLAT_PIXELS) {
        return work;
    }
    // No hit of the element has a larger key. The margin covers the rounding of the hits:
    // a small sphere's front comes from a difference of near-equal squares, good to about
    // 4e-4 of its distance (0.2% is allowed).
    let bound = depth_key(fp.near - 2e-3 * abs(fp.near));
    let tested = u_splat.phase == 2u || (ids_pass && SPLAT_ID_TILES);
    if (tested && tiles_hide(fp.lo, fp.hi, bound)) {
        return work;
    }
    return SplatWork(fp.p0, fp.p1, fp.lo, fp.hi, fp.flags, bound,
                     u_splat.id_base + element + 1u);
}

// The workgroup's share of the splatted pixels' bounds (lo.x, lo.y, hi.x, hi.y), kept
// by the depth pass: each workgroup adds its own, so that few threads meet on one word.
var<workgroup> w_bounds: array<atomic<u32>, 4>;

fn add_bounds(lid: u32, work: SplatWork, ids_pass: bool) {
    if (ids_pass) {
        return;
    }
    if (lid == 0u) {  // (workgroup memory is not always cleared between workgroups)
        atomicStore(&w_bounds[0], 0xffffffffu);
        atomicStore(&w_bounds[1], 0xffffffffu);
        atomicStore(&w_bounds[2], 0u);
        atomicStore(&w_bounds[3], 0u);
    }
    workgroupBarrier();
    if (work_pixels(work) != 0u) {
        atomicMin(&w_bounds[0], work.lo.x);
        atomicMin(&w_bounds[1], work.lo.y);
        atomicMax(&w_bounds[2], work.hi.x);
        atomicMax(&w_bounds[3], work.hi.y);
    }
    workgroupBarrier();
    if (lid == 0u && atomicLoad(&w_bounds[2]) != 0u) {
        atomicMin(&s_listed_args[4], atomicLoad(&w_bounds[0]));
        atomicMin(&s_listed_args[5], atomicLoad(&w_bounds[1]));
        atomicMax(&s_listed_args[6], atomicLoad(&w_bounds[2]));
        atomicMax(&s_listed_args[7], atomicLoad(&w_bounds[3]));
    }
}

#if SPLAT_TOGETHER
// A workgroup's elements are splatted together: their footprints' pixels are numbered one
// element after another, row by row, and the threads take consecutive pixels, so that
// neighbouring threads read and write neighbouring memory and none waits on a wider
// element. (Meant for GPUs; a CPU renderer runs a thread per element 7x faster.)
const SPLAT_GROUP = 128u;  // render/splat.py's WORKGROUP
var<workgroup> w_work: array<SplatWork, SPLAT_GROUP>;
var<workgroup> w_end: array<u32, SPLAT_GROUP>;  // pixels of the elements up to each one

fn splat_pass(gid: vec3u, lid: u32, ids_pass: bool) {
    let mine = splat_work(phase_element(gid.y * u_splat.row_threads + gid.x), ids_pass);
    add_bounds(lid, mine, ids_pass);
    w_work[lid] = mine;
    // The running sums of the pixel counts (Hillis-Steele).
    w_end[lid] = work_pixels(mine);
    workgroupBarrier();
    for (var step = 1u; step < SPLAT_GROUP; step = step << 1u) {
        let before = select(0u, w_end[max(lid, step) - step], lid >= step);
        workgroupBarrier();
        w_end[lid] = w_end[lid] + before;
        workgroupBarrier();
    }
    let total = w_end[SPLAT_GROUP - 1u];
    let rays = pixel_rays();
    var slot = 0u;
    for (var k = lid; k < total; k = k + SPLAT_GROUP) {
        while (w_end[slot] <= k) {
            slot = slot + 1u;
        }
        let work = w_work[slot];
        let local = k - select(0u, w_end[max(slot, 1u) - 1u], slot > 0u);
        let width = work.hi.x - work.lo.x;
        let row = local / width;
        splat_pixel(work, work.lo + vec2u(local - row * width, row), rays, ids_pass);
    }
}
#else
// One thread per element, over its footprint's pixels.
fn splat_pass(gid: vec3u, lid: u32, ids_pass: bool) {
    let work = splat_work(phase_element(gid.y * u_splat.row_threads + gid.x), ids_pass);
    add_bounds(lid, work, ids_pass);
    let rays = pixel_rays();
    for (var y = work.lo.y; y < work.hi.y; y = y + 1u) {
        for (var x = work.lo.x; x < work.hi.x; x = x + 1u) {
            splat_pixel(work, vec2u(x, y), rays, ids_pass);
        }
    }
}
#endif

@compute @workgroup_size(128)
fn cs_depth(@builtin(global_invocation_id) gid: vec3u,
            @builtin(local_invocation_index) lid: u32) {
    splat_pass(gid, lid, false);
}

// One thread a tile: the smallest key its pixels hold.
@compute @workgroup_size(128)
fn cs_tiles(@builtin(global_invocation_id) gid: vec3u) {
    let tiles_y = (u_splat.height + SPLAT_TILE - 1u) / SPLAT_TILE;
    if (gid.x >= u_splat.tiles_x * tiles_y) {
        return;
    }
    let tile = vec2u(gid.x % u_splat.tiles_x, gid.x / u_splat.tiles_x);
    let lo = tile * SPLAT_TILE;
    let hi = min(lo + SPLAT_TILE, vec2u(u_splat.width, u_splat.height));
    var least = 0xffffffffu;
    for (var y = lo.y; y < hi.y; y = y + 1u) {
        for (var x = lo.x; x < hi.x; x = x + 1u) {
            least = min(least, held_key(y * u_splat.width + x));
        }
    }
    s_tiles[gid.x] = least;
}

#if !PACKED_HITS
@compute @workgroup_size(128)
fn cs_id(@builtin(global_invocation_id) gid: vec3u,
         @builtin(local_invocation_index) lid: u32) {
    splat_pass(gid, lid, true);
}
#endif

// The resolve's two triangles: the rectangle of the splatted pixels (nothing where none
// was splatted).
@vertex
fn vs_resolve(@builtin(vertex_index) vertex: u32) -> @builtin(position) vec4f {
    let lo = vec2f(f32(r_listed_args[4]), f32(r_listed_args[5]));
    let hi = vec2f(f32(r_listed_args[6]), f32(r_listed_args[7]));
    let corner = vec2f(f32((0x32u >> vertex) & 1u), f32((0x2cu >> vertex) & 1u));
    let pixel = select(lo, hi, corner == vec2f(1.0));
    let size = vec2f(f32(u_splat.width), f32(u_splat.height));
    let ndc = vec2f(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
    return select(vec4f(ndc, 0.0, 1.0), vec4f(2.0, 2.0, 0.0, 1.0), any(hi <= lo));
}

// This draw's element at a fragment of the resolve triangle; the fragment is discarded
// where the pixel holds another structure's element, or none.
fn splat_pixel_element(frag: vec4f) -> u32 {
    let pixel = vec2u(frag.xy);
#if PACKED_HITS
    let id = r_hits[pixel.y * u_splat.width + pixel.x].x;
#else
    let id = r_ids[pixel.y * u_splat.width + pixel.x];
#endif
    if (id <= u_splat.id_base || id > u_splat.id_base + u_splat.elements) {
        discard;
    }
    return id - u_splat.id_base - 1u;
}

// The depth a peeling layer's resolve writes: that of the hit its pixel holds, from the -z
// the compute pass kept (in its key), so that the next layer tests the number this one
// tested. (A hit found again by the shading can differ in its last bits, and more where a
// ray grazes its element.)
fn splat_resolve_depth(frag: vec4f) -> f32 {
    let pixel = vec2u(frag.xy);
    let i = pixel.y * u_splat.width + pixel.x;
#if PACKED_HITS
    let key = r_hits[i].y;
#else
    let key = r_keys[i];
#endif
    return depth_of_view_point(splat_ray_point(splat_pixel_ray(frag), key_minus_z(key)));
}

// The -z of a depth key (depth_key's inverse).
fn key_minus_z(key: u32) -> f32 {
    let k = ~key;
    return bitcast<f32>(select(~k, k & 0x7fffffffu, (k & 0x80000000u) != 0u));
}

// The ray of a resolve fragment, as in the compute passes.
fn splat_pixel_ray(frag: vec4f) -> vec2f {
    let rays = pixel_rays();
    return vec2f(vec2u(frag.xy)) * rays.scale + rays.offset;
}
