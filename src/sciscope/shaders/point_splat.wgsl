// point_splat: big opaque point clouds splatted by compute shaders (render/point_splat.py).
// The point cloud shader, plus:
//   cs_depth   one thread per point: ray-casts its sphere at every pixel of its screen
//              footprint and keeps each pixel's nearest hit (atomicMax of a key that grows
//              toward the eye, so that the cleared buffer, 0, is the farthest); points
//              the splat cannot draw exactly (too wide, crossing the near plane) are listed
//   cs_id      the same rays again: where a point's key is the pixel's, its id is kept
//   vs_listed  the listed points, rasterized as in point_cloud.wgsl (an indirect draw)
//   vs_resolve / fs_resolve  a full-screen triangle in the scene pass shading each pixel's
//              point and writing its depth, so that it meets the other structures
// Bind group 3 (compute): u_splat, s_keys, s_ids, s_listed, s_listed_args;
//              (draw):    u_splat, r_ids, r_listed.
#include "point_cloud.wgsl"
#struct SplatUniforms
@group(3) @binding(0) var<uniform> u_splat: SplatUniforms;
@group(3) @binding(1) var<storage, read_write> s_keys: array<atomic<u32>>;
@group(3) @binding(2) var<storage, read_write> s_ids: array<atomic<u32>>;
@group(3) @binding(3) var<storage, read_write> s_listed: array<u32>;
// draw_indirect arguments: vertices (3 per listed point), instances, first vertex and instance
@group(3) @binding(4) var<storage, read_write> s_listed_args: array<atomic<u32>, 4>;
@group(3) @binding(6) var<storage, read> r_ids: array<u32>;
@group(3) @binding(7) var<storage, read> r_listed: array<u32>;

const SPLAT_NONE = 0u;  // culled or off screen
const SPLAT_PIXELS = 1u;  // splatted over the pixels lo..hi (hi exclusive)
const SPLAT_LISTED = 2u;  // rasterized

struct Footprint {
    kind: u32,
    center: vec3f,
    radius: f32,
    lo: vec2u,
    hi: vec2u,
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
    let shift = select(vec2f(p[2][0], p[2][1]), -vec2f(p[3][0], p[3][1]), ORTHO);
    let inv = 1.0 / vec2f(p[0][0], p[1][1]);
    return PixelRays(ndc_scale * inv, (ndc_offset + shift) * inv);
}

// The ray parameter of the sphere's front on ray `xy` (its view z is -t), or MISS.
const MISS = 3.0e38;

fn front_t(xy: vec2f, c: vec3f, r: f32) -> f32 {
    if (ORTHO) {
        let dxy = xy - c.xy;
        let s = r * r - dot(dxy, dxy);
        return select(-(c.z + sqrt(s)), MISS, s < 0.0);
    }
    let a = dot(xy, xy) + 1.0;
    let dc = dot(xy, c.xy) - c.z;
    let disc = dc * dc - a * (dot(c, c) - r * r);
    return select((dc - sqrt(disc)) / a, MISS, disc < 0.0);
}

// The view-space point at ray parameter t.
fn ray_point(xy: vec2f, t: f32) -> vec3f {
    if (ORTHO) {
        return vec3f(xy, -t);
    }
    return vec3f(t * xy, -t);
}

fn footprint(point: u32) -> Footprint {
    var fp: Footprint;
    fp.kind = SPLAT_NONE;
    fp.center = point_center(point);
    fp.radius = point_radius(point);
    let c = fp.center;
    let r = fp.radius;
    // Slice planes cull whole points by their center, as in the raster path.
    if (r <= 0.0 || slice_discard_view(c, u_structure.slice_ignore_mask)) {
        return fp;
    }
    if (!ORTHO && c.z + r >= 0.0) {  // reaches the eye's plane: clipped by the rasterizer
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
    // The billboard square holds the silhouette (snippets/sphere_impostor.wgsl).
    let size = vec2f(f32(u_splat.width), f32(u_splat.height));
    var lo = vec2f(1e30);
    var hi = vec2f(-1e30);
    for (var i = 0u; i < 4u; i = i + 1u) {
        let corner = vec2f(select(-1.0, 1.0, (i & 1u) != 0u), select(-1.0, 1.0, (i & 2u) != 0u));
        let clip = view_to_clip(billboard_corner(c, r, corner, !ORTHO));
        if (clip.w <= 0.0) {
            fp.kind = SPLAT_LISTED;
            return fp;
        }
        let ndc = clip.xy / clip.w;
        let px = vec2f(ndc.x + 1.0, 1.0 - ndc.y) * 0.5 * size;
        lo = min(lo, px);
        hi = max(hi, px);
    }
    // Pixels whose centers lie in [lo, hi], clamped to the target.
    let first = vec2i(ceil(clamp(lo - 0.5, vec2f(-1.0), size + 1.0)));
    let last = vec2i(floor(clamp(hi - 0.5, vec2f(-1.0), size + 1.0))) + 1;
    let a = max(first, vec2i(0));
    let b = min(last, vec2i(size));
    if (any(b <= a)) {
        return fp;
    }
    let side = b - a;
    if (u32(max(side.x, side.y)) > u_splat.max_side) {
        fp.kind = SPLAT_LISTED;
        return fp;
    }
    fp.kind = SPLAT_PIXELS;
    fp.lo = vec2u(a);
    fp.hi = vec2u(b);
    return fp;
}

// The depth key of a ray parameter: larger is nearer (the order of view z), never 0
// for a hit (unsigned order of floats: flip the sign bit of positives, all bits of negatives).
fn depth_key(t: f32) -> u32 {
    let bits = bitcast<u32>(t);
    return ~select(bits | 0x80000000u, ~bits, (bits & 0x80000000u) != 0u);
}

fn splat_point(gid: vec3u) -> u32 {
    return gid.y * u_splat.row_threads + gid.x;
}

@compute @workgroup_size(128)
fn cs_depth(@builtin(global_invocation_id) gid: vec3u) {
    let point = splat_point(gid);
    if (point >= u_structure.element_count) {
        return;
    }
    let fp = footprint(point);
    if (fp.kind == SPLAT_LISTED) {
        s_listed[atomicAdd(&s_listed_args[0], 3u) / 3u] = point;
    }
    if (fp.kind != SPLAT_PIXELS) {
        return;
    }
    let rays = pixel_rays();
    for (var y = fp.lo.y; y < fp.hi.y; y = y + 1u) {
        let ray_y = f32(y) * rays.scale.y + rays.offset.y;
        for (var x = fp.lo.x; x < fp.hi.x; x = x + 1u) {
            let t = front_t(vec2f(f32(x) * rays.scale.x + rays.offset.x, ray_y), fp.center,
                            fp.radius);
            let key = depth_key(t);
            let i = y * u_splat.width + x;
            // A plain load first: most pixels of a dense cloud are already nearer.
            if (t != MISS && key > atomicLoad(&s_keys[i])) {
                atomicMax(&s_keys[i], key);
            }
        }
    }
}

@compute @workgroup_size(128)
fn cs_id(@builtin(global_invocation_id) gid: vec3u) {
    let point = splat_point(gid);
    if (point >= u_structure.element_count) {
        return;
    }
    let fp = footprint(point);
    if (fp.kind != SPLAT_PIXELS) {
        return;
    }
    let id = u_splat.id_base + point + 1u;
    let rays = pixel_rays();
    for (var y = fp.lo.y; y < fp.hi.y; y = y + 1u) {
        let ray_y = f32(y) * rays.scale.y + rays.offset.y;
        for (var x = fp.lo.x; x < fp.hi.x; x = x + 1u) {
            let t = front_t(vec2f(f32(x) * rays.scale.x + rays.offset.x, ray_y), fp.center,
                            fp.radius);
            let i = y * u_splat.width + x;
            if (t != MISS && depth_key(t) == atomicLoad(&s_keys[i])) {
                atomicMax(&s_ids[i], id);  // the largest id on equal depths: no flicker
            }
        }
    }
}

@vertex
fn vs_listed(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let slot = vertex / 3u;
    return point_vertex(r_listed[slot], vertex - 3u * slot);
}

@vertex
fn vs_resolve(@builtin(vertex_index) vertex: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((vertex << 1u) & 2u), f32(vertex & 2u));  // (0,0) (2,0) (0,2)
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_resolve(@builtin(position) frag: vec4f) -> ImpostorOut {
    let pixel = vec2u(frag.xy);
    let i = pixel.y * u_splat.width + pixel.x;
    let id = r_ids[i];
    if (id <= u_splat.id_base || id > u_splat.id_base + u_structure.element_count) {
        discard;  // another cloud's pixel, or none
    }
    let point = id - u_splat.id_base - 1u;
    let center = point_center(point);
    let radius = point_radius(point);
    // The splat's ray again, for the normal and the depth (clamped to the silhouette,
    // where rounding could miss by a hair).
    let rays = pixel_rays();
    let xy = vec2f(pixel) * rays.scale + rays.offset;
    var t = front_t(xy, center, radius);
    if (t == MISS) {  // the ray's closest approach to the center
        t = select((dot(xy, center.xy) - center.z) / (dot(xy, xy) + 1.0), -center.z, ORTHO);
    }
    let hit = ray_point(xy, t);
    var out: ImpostorOut;
    out.color = shade_point(point, normalize(hit - center));
    out.depth = depth_of_view_point(hit);
    return out;
}
