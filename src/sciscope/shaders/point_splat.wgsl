// point_splat: big opaque point clouds splatted by compute shaders (snippets/splat.wgsl):
// the point cloud shader, its spheres' footprints and ray hits, the listed points'
// vertex stage (rasterized as in point_cloud.wgsl) and the resolve's shading.
#include "point_cloud.wgsl"
#include "snippets/splat.wgsl"

const LISTED_VERTICES = 3u;

// p0: the view-space center and the radius.
fn splat_footprint(point: u32) -> Footprint {
    var fp: Footprint;
    fp.kind = SPLAT_NONE;
    let c = point_center(point);
    let r = point_radius(point);
    fp.p0 = vec4f(c, r);
    // Slice planes cull whole points by their center, as in the raster path.
    if (r <= 0.0 || slice_discard_view(c, u_structure.slice_ignore_mask)) {
        return fp;
    }
    if (!SPLAT_ORTHO && c.z + r >= 0.0) {  // reaches the eye's plane: clipped when rasterized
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
    return splat_rect(fp, rect_add_sphere(empty_rect(), c, r));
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

fn splat_front(fp: Footprint, xy: vec2f) -> f32 {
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
    let radius = point_radius(point);
    let xy = splat_pixel_ray(frag);
    var minus_z = sphere_front(xy, center, radius);
    if (minus_z == SPLAT_MISS) {  // rounding at the silhouette: the closest approach
        minus_z = select((dot(xy, center.xy) - center.z) / (dot(xy, xy) + 1.0), -center.z,
                         SPLAT_ORTHO);
    }
    let hit = select(minus_z * vec3f(xy, -1.0), vec3f(xy, -minus_z), SPLAT_ORTHO);
    var out: ImpostorOut;
    out.color = shade_point(point, normalize(hit - center));
    out.depth = depth_of_view_point(hit);
    return out;
}
