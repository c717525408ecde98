// point_batch: many small point clouds in one draw (render/point_batch.py), each point a
// ray-cast sphere impostor exactly as in point_cloud.wgsl (one circumscribing triangle per
// point), not instanced: vertex 3 p + k is corner k of point p.
// Snippets: camera, color, matcap, slice_planes.
// Bind groups: 0 camera; 1 batch (matcap, sampler, b_points, b_slots, b_clouds).
// b_points holds each point in world space (the cloud's transform applied) and its radius:
// one load per vertex. Per-cloud storage reads in the vertex stage tripled the draw's time
// on lavapipe (measured); the fragment stage reads the cloud's record through b_slots.
// b_clouds holds CLOUD_VEC4 vec4f per cloud: the linear color, then (slice ignore mask bits,
// pick id bits, first point bits, 0).
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/matcap.wgsl"
#include "snippets/slice_planes.wgsl"
#include "snippets/sphere_impostor.wgsl"
@group(1) @binding(3) var<storage, read> b_points: array<vec4f>;
@group(1) @binding(4) var<storage, read> b_slots: array<u32>;  // cloud slot of each point
@group(1) @binding(5) var<storage, read> b_clouds: array<vec4f>;

const CLOUD_VEC4: u32 = 2u;
override ORTHO: bool = false;  // the camera projection (see point_cloud.wgsl's vs_main)

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) view_pos: vec3f,
    @location(1) @interpolate(flat) center: vec3f,
    @location(2) @interpolate(flat) radius: f32,
    @location(3) @interpolate(flat) point: u32,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let point = vertex / 3u;
    let vi = vertex - 3u * point;
    let p = b_points[point];
    let center = (u_camera.view * vec4f(p.xyz, 1.0)).xyz;
    let radius = max(p.w, 0.0);
    let pos = billboard_corner(center, radius, BILLBOARD_CORNERS[vi], !ORTHO);
    var out: VertexOut;
    out.clip = billboard_clip(pos, center, radius);  // at the sphere's nearest depth
    out.view_pos = pos;
    out.center = center;
    out.radius = radius;
    out.point = point;
    return out;
}

@fragment
#early_depth_test(greater_equal)
fn fs_main(in: VertexOut) -> ImpostorOut {
    let rec = CLOUD_VEC4 * b_slots[in.point];
    let misc = b_clouds[rec + 1u];
    if (in.radius <= 0.0 || slice_discard_view(in.center, bitcast<u32>(misc.x))) {
        discard;
    }
    let sphere = ray_sphere_hit(in.view_pos, in.center, in.radius);
    if (sphere.w == 0.0) {
        discard;
    }
    let hit = sphere.xyz;
    let normal = (hit - in.center) / in.radius;
    let color = b_clouds[rec];
    var out: ImpostorOut;
    out.color = scene_output(vec4f(light_surface(color.rgb, normal), 1.0));
    out.depth = depth_of_view_point(hit);
    return out;
}
