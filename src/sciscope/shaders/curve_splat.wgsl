// curve_splat: big opaque tube networks splatted by compute shaders (snippets/splat.wgsl):
// the curve network shader, its tubes' and node spheres' footprints and ray hits, the
// listed elements' vertex stage (rasterized as in curve_network.wgsl) and the resolve's
// shading. Elements are numbered as there: the E edges, then the nodes.
#include "curve_network.wgsl"
#include "snippets/splat.wgsl"

const LISTED_VERTICES = 6u;  // an edge's quad; a node uses the first three

// p0, p1: the two nodes' view-space centers and radii; flags: 1 for a node sphere.
fn splat_footprint(inst: u32) -> Footprint {
    var fp: Footprint;
    fp.kind = SPLAT_NONE;
    let element = element_of(inst);
    let a = node_view(element.ids.y);
    let b = node_view(element.ids.z);
    let r = element.radii;
    fp.p0 = vec4f(a, r.x);
    fp.p1 = vec4f(b, r.y);
    fp.flags = element.ids.w;
    // The raster path's culls (element_vertex).
    let zc = -near_distance();
    if ((a.z > zc && b.z > zc) || max(r.x, r.y) <= 0.0 ||
        slice_discard_view(0.5 * (a + b), u_structure.slice_ignore_mask)) {
        return fp;
    }
    let nearest = max(a.z + r.x, b.z + r.y);  // no point of a frustum is nearer
    if (nearest > zc) {  // crosses the near plane: clipped when rasterized
        fp.kind = SPLAT_LISTED;
        return fp;
    }
    if (depth_of_view_point(vec3f(0.0, 0.0, nearest)) > 1.0) {  // beyond the far plane
        return fp;
    }
    fp.near = -nearest;
    // A frustum lies in the hull of its end spheres.
    var rect = rect_add_sphere(empty_rect(), a, r.x);
    if (element.ids.w == 0u) {
        rect = rect_add_sphere(rect, b, r.y);
    }
    return splat_rect(fp, rect);
}

fn splat_front(fp: Footprint, xy: vec2f) -> f32 {
    let view_pos = ray_view_pos(xy);
    let origin = view_ray_origin(view_pos);
    let dir = view_ray_dir(view_pos);
    let a = fp.p0.xyz;
    let b = fp.p1.xyz;
    // As element_hit: the ray starts abreast of the element.
    let t_start = dot(0.5 * (a + b) - origin, dir);
    let o = origin + t_start * dir;
    var hit: Hit;
    if (fp.flags == 1u) {
        hit = hit_sphere(o, dir, a, fp.p0.w);
    } else {
        hit = hit_frustum(o, dir, a, b, fp.p0.w, fp.p1.w);
    }
    if (hit.t == MISS || hit.t + t_start < 0.0) {
        return SPLAT_MISS;
    }
    return -(o.z + hit.t * dir.z);
}

@vertex
fn vs_listed(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let slot = vertex / 6u;
    let vi = vertex - 6u * slot;
    let inst = r_listed[slot];
    if (inst >= u_structure.element_count && vi >= 3u) {
        return culled();
    }
    return element_vertex(inst, vi);
}

@fragment
fn fs_resolve(@builtin(position) frag: vec4f) -> FragmentOut {
    let inst = splat_pixel_element(frag);
    let element = element_of(inst);
    var in: VertexOut;
    in.clip = frag;
    in.view_pos = ray_view_pos(splat_pixel_ray(frag));
    in.a = node_view(element.ids.y);
    in.b = node_view(element.ids.z);
    in.radii = element.radii;
    in.ids = element.ids;
    in.line_t = 0.0;
    var out = shade_element(in);
    if (PEEL) {
        out.depth = splat_resolve_depth(frag);
    }
    return out;
}
