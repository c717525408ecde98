// point_splat: big opaque point clouds splatted by compute shaders (snippets/splat.wgsl):
// the point cloud shader, its spheres' (or QUAD_MODE squares') footprints and ray hits,
// the listed points' vertex stage (rasterized as in point_cloud.wgsl) and the resolve's
// shading.
#include "point_cloud.wgsl"
#include "snippets/splat.wgsl"

const LISTED_VERTICES = 3u;

fn splat_footprint(point: u32) -> Footprint {
    let c = point_center(point);
    let r = point_radius(point);
    // Slice planes cull whole points by their center, as in the raster path.
    let cut = slice_discard_view(c, u_structure.slice_ignore_mask);
    if (QUAD_MODE) {
        return quad_footprint(c, r, cut);
    }
    return sphere_footprint(c, r, cut);
}

// A QUAD_MODE point's footprint: the square of half side r in the plane z = c.z, at one
// depth; listed where that depth is outside the view volume (the rasterizer's case).
fn quad_footprint(c: vec3f, r: f32, cut: bool) -> Footprint {
    var fp: Footprint;
    fp.kind = SPLAT_NONE;
    fp.p0 = vec4f(c, r);
    if (r <= 0.0 || cut || (!SPLAT_ORTHO && c.z >= 0.0)) {
        return fp;
    }
    let depth = depth_of_view_point(c);
    if (depth < 0.0 || depth > 1.0) {
        fp.kind = SPLAT_LISTED;
        return fp;
    }
    fp.near = -c.z;
    return splat_rect(fp, rect_add_quad(empty_rect(), c, r));
}

// Where ray xy meets a QUAD_MODE point's plane (view space).
fn quad_ray_hit(xy: vec2f, c: vec3f) -> vec3f {
    return splat_ray_point(xy, -c.z);
}

fn splat_front(fp: Footprint, xy: vec2f) -> f32 {
    if (QUAD_MODE) {
        let c = fp.p0.xyz;
        let inside = all(abs(quad_ray_hit(xy, c).xy - c.xy) <= vec2f(fp.p0.w));
        return select(SPLAT_MISS, -c.z, inside);
    }
    return sphere_front(xy, fp.p0.xyz, fp.p0.w);
}

@vertex
fn vs_listed(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let slot = vertex / 3u;
    return point_vertex(r_listed[slot], vertex - 3u * slot);
}

@fragment
fn fs_resolve(@builtin(position) frag: vec4f) -> ImpostorOut {
    let point = splat_pixel_element(frag);
    let center = point_center(point);
    var hit: vec3f;
    var normal = vec3f(0.0, 0.0, 1.0);  // a QUAD_MODE square faces the eye
    if (QUAD_MODE) {
        hit = quad_ray_hit(splat_pixel_ray(frag), center);
    } else {
        hit = sphere_pixel_hit(frag, center, point_radius(point));
        normal = normalize(hit - center);
    }
    var out: ImpostorOut;
    out.color = scene_output(shade_point(point, normal));
    out.depth = depth_of_view_point(hit);
    if (PEEL) {
        out.depth = splat_resolve_depth(frag);
    }
    return out;
}
