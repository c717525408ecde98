// point_cloud: points as ray-cast sphere impostors (or flat camera-facing squares).
// Snippets: camera, color, matcap, quantity, parameterization.
// Bind groups: 0 camera; 1 structure (u_structure, matcap, b_positions, b_radii, u_chunk);
//              2 quantity (values per point).
// Clouds bigger than one storage binding are drawn in chunks (render/point_cloud.py): the
// buffers of groups 1 and 2 are then windows starting at point u_chunk.x, so arrays are read
// at the local point index and picking reports u_chunk.x + that index.
// Every three vertices are one point (one draw without instancing: lavapipe runs its vertex
// pipeline once per instance, so three-vertex instances cost far more than their work);
// one triangle circumscribing the point's silhouette is its billboard:
// half the vertices and triangles of a square, which is what bounds huge clouds on a CPU
// rasterizer, for 30% more (discarded) fragments.
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/matcap.wgsl"
#include "snippets/quantity.wgsl"
#include "snippets/parameterization.wgsl"
#include "snippets/pick.wgsl"
#include "snippets/slice_planes.wgsl"
#include "snippets/peel.wgsl"
#include "snippets/sphere_impostor.wgsl"
#struct StructureUniforms
@group(1) @binding(0) var<uniform> u_structure: StructureUniforms;
@group(1) @binding(3) var<storage, read> b_positions: array<f32>;
@group(1) @binding(4) var<storage, read> b_radii: array<f32>;
@group(1) @binding(5) var<uniform> u_chunk: vec4u;  // x: global index of instance 0

override HAS_RADII: bool = false;
override QUAD_MODE: bool = false;
// The billboard triangle's scale in QUAD_MODE: it holds the square of side 2 (its corners
// (+-1, 1) lie on the two upper edges) where it holds the unit disc at scale 1.
const QUAD_GROW = 1.3660254;  // (1 + sqrt(3)) / 2
override ORTHO: bool = false;  // the camera projection (vertex stage; see point_vertex)

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) view_pos: vec3f,
    @location(1) @interpolate(flat) center: vec3f,
    @location(2) @interpolate(flat) radius: f32,
    @location(3) @interpolate(flat) index: u32,  // in this draw's chunk
    @location(4) local: vec2f,  // billboard coordinates, the silhouette's radius = 1
};

// The view-space center and the radius of a point (radius <= 0: not drawn).
fn point_center(point: u32) -> vec3f {
    let p = vec3f(b_positions[3u * point], b_positions[3u * point + 1u],
                  b_positions[3u * point + 2u]);
    return (u_camera.view * (u_structure.model * vec4f(p, 1.0))).xyz;
}

fn point_radius(point: u32) -> f32 {
    var radius = u_structure.radius;
    if (HAS_RADII) {
        radius = b_radii[point];
    }
    return max(radius, 0.0);
}

// Corner `vi` of point `point`'s billboard.
// Nothing in this stage depends on u_camera.is_ortho or branches on a uniform (ORTHO is
// an override): with them, lavapipe (mesa 22.3) recompiled the vertex shader whenever a
// bind group changed, i.e. for every point cloud drawn (0.7 ms a draw, measured; see
// benchmarks/NOTES.md). The slice test and the radius <= 0 cull are per fragment.
fn point_vertex(point: u32, vi: u32) -> VertexOut {
    let center = point_center(point);
    let radius = point_radius(point);
    let corner = BILLBOARD_CORNERS[vi] * select(1.0, QUAD_GROW, QUAD_MODE);
    let pos = billboard_corner(center, radius, corner, !(QUAD_MODE || ORTHO));
    var out: VertexOut;
    out.clip = billboard_clip(pos, center, radius);  // at the sphere's nearest depth
    out.view_pos = pos;
    out.center = center;
    out.radius = radius;
    out.index = point;
    out.local = corner;
    return out;
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let point = vertex / 3u;
    return point_vertex(point, vertex - 3u * point);
}

fn point_color(index: u32) -> vec4f {
    if (QUANTITY_KIND == 1u) {
        return scalar_color(scalar_value(index), 0.0);
    }
    if (QUANTITY_KIND == 2u) {
        return element_rgba(index);
    }
    if (QUANTITY_KIND == 3u) {
        // One UV per point: the whole sphere takes the pattern's color there (no widths).
        return param_color(element_uv(index), vec2f(0.0), 0.0, 0u);
    }
    return vec4f(srgb_to_linear(u_structure.color.rgb), 1.0);
}

// The lit color of point `index` where its surface has view-space `normal`.
fn shade_point(index: u32, normal: vec3f) -> vec4f {
    let base = point_color(index);
    return vec4f(light_surface(base.rgb, normal),
                 base.a * u_structure.alpha * element_alpha(index));
}

// The view-space point of the fragment's ray on the sphere (w: 0 on a miss).
fn sphere_hit(in: VertexOut) -> vec4f {
    // Slice planes cull whole points by their center, as polyscope does.
    if (in.radius <= 0.0 || slice_discard_view(in.center, u_structure.slice_ignore_mask)) {
        return vec4f(0.0);
    }
    if (QUAD_MODE) {  // a flat square of side 2 radius
        return select(vec4f(in.view_pos, 1.0), vec4f(0.0), any(abs(in.local) > vec2f(1.0)));
    }
    return ray_sphere_hit(in.view_pos, in.center, in.radius);
}

// Pick variant: the point's index, at the depth of its sphere.
@fragment
fn fs_pick(in: VertexOut) -> PickOut {
    let hit = sphere_hit(in);
    if (hit.w == 0.0) {
        discard;
    }
    return pick_out(u_chunk.x + in.index, 0u, hit.xyz);
}

// Every depth written is at or behind the rasterized one (see point_vertex).
@fragment
#early_depth_test(greater_equal)
fn fs_main(in: VertexOut) -> ImpostorOut {
    let sphere = sphere_hit(in);
    if (sphere.w == 0.0) {
        discard;
    }
    let hit = sphere.xyz;
    var normal = vec3f(0.0, 0.0, 1.0);
    if (!QUAD_MODE) {
        normal = (hit - in.center) / in.radius;
    }
    var out: ImpostorOut;
    out.color = scene_output(shade_point(in.index, normal));
    out.depth = depth_of_view_point(hit);
    peel_discard(in.clip.xy, out.depth);
    return out;
}
