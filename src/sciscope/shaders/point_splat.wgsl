// point_splat: big opaque point clouds splatted by compute shaders (snippets/splat.wgsl):
// the point cloud shader, its spheres' footprints and ray hits, the listed points'
// vertex stage (rasterized as in point_cloud.wgsl) and the resolve's shading.
#include "point_cloud.wgsl"
#include "snippets/splat.wgsl"

const LISTED_VERTICES = 3u;

fn splat_footprint(point: u32) -> Footprint {
    let c = point_center(point);
    let r = point_radius(point);
    // Slice planes cull whole points by their center, as in the raster path.
    return sphere_footprint(c, r, slice_discard_view(c, u_structure.slice_ignore_mask));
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
    let hit = sphere_pixel_hit(frag, center, point_radius(point));
    var out: ImpostorOut;
    out.color = scene_output(shade_point(point, normalize(hit - center)));
    out.depth = depth_of_view_point(hit);
    return out;
}
