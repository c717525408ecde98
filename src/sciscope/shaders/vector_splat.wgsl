// vector_splat: many opaque arrows splatted by compute shaders (snippets/splat.wgsl): the
// vectors shader, its arrows' footprints and ray hits, the listed arrows' vertex stage
// (rasterized as in vectors.wgsl, two triangles of 6 vertices) and the resolve's shading.
#include "vectors.wgsl"
#include "snippets/splat.wgsl"

const LISTED_VERTICES = 6u;
const QUAD_TRIANGLES = array<u32, 6>(0u, 1u, 3u, 0u, 3u, 2u);  // as quad_indices

// p0: the tail and the head radius, p1: the tip.
fn splat_footprint(arrow: u32) -> Footprint {
    var fp: Footprint;
    fp.kind = SPLAT_NONE;
    let a = arrow_of(arrow);
    fp.p0 = vec4f(a.tail, a.radius);
    fp.p1 = vec4f(a.tip, a.radius);
    // The raster path's culls (arrow_vertex).
    let zc = -near_distance();
    if (!(a.radius > 0.0) || (a.tail.z > zc && a.tip.z > zc) ||
        slice_discard_view(a.tail, u_vector.slice_ignore_mask)) {
        return fp;
    }
    let nearest = max(a.tail.z, a.tip.z) + a.radius;  // the end spheres hold the arrow
    if (nearest > zc) {  // crosses the near plane: clipped when rasterized
        fp.kind = SPLAT_LISTED;
        return fp;
    }
    if (depth_of_view_point(vec3f(0.0, 0.0, nearest)) > 1.0) {  // beyond the far plane
        return fp;
    }
    fp.near = -nearest;
    let rect = rect_add_sphere(rect_add_sphere(empty_rect(), a.tail, a.radius), a.tip,
                               a.radius);
    return splat_rect(fp, rect);
}

fn splat_front(fp: Footprint, xy: vec2f) -> f32 {
    let view_pos = ray_view_pos(xy);
    let o = view_ray_origin(view_pos);
    let d = view_ray_dir(view_pos);
    let hit = ray_arrow(o, d, fp.p0.xyz, fp.p1.xyz, fp.p0.w);
    if (hit.t >= RAY_MISS) {
        return SPLAT_MISS;
    }
    return -(o.z + hit.t * d.z);
}

@vertex
fn vs_listed(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let slot = vertex / 6u;
    return arrow_vertex(r_listed[slot], QUAD_TRIANGLES[vertex - 6u * slot]);
}

@fragment
fn fs_resolve(@builtin(position) frag: vec4f) -> FragmentOut {
    let arrow = splat_pixel_element(frag);
    let a = arrow_of(arrow);
    var in: VertexOut;
    in.clip = frag;
    in.view_pos = ray_view_pos(splat_pixel_ray(frag));
    in.tail = a.tail;
    in.tip = a.tip;
    in.radius = a.radius;
    var out = shade_arrow(in);
    if (PEEL) {
        out.depth = splat_resolve_depth(frag);
    }
    return out;
}
