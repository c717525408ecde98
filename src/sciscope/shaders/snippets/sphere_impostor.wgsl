// sphere_impostor: ray-cast spheres on one-triangle billboards (point clouds, point batches).
//   BILLBOARD_CORNERS                        an equilateral triangle around the unit disc
//   fn billboard_corner(center, radius, corner, facing_eye) -> vec3f
//       the view-space corner of a sphere's billboard: in perspective (facing_eye) a plane
//       through the center facing the eye, sized to the sphere's tangent cone; otherwise
//       a view-aligned plane of the sphere's radius.
//   fn ray_sphere_hit(view_pos, center, radius) -> vec4f
//       the front hit of the view ray through view_pos (w: 0 on a miss).
//   fn billboard_clip(pos, center, radius) -> vec4f
//       the clip position of billboard point pos, its depth that of the sphere's nearest
//       view-space z (clamped to [0, 1]): at or before every hit the fragment stage writes,
//       so with early_depth_test(greater_equal) (a native feature, where the adapter has
//       it) the GPU may drop fragments behind the scene before shading them.
//   struct ImpostorOut: the fragment outputs, color and the hit's depth.
// Includes snippets/camera.wgsl.
#include "snippets/camera.wgsl"

// Its inradius is 1: the triangle just holds the unit disc.
const BILLBOARD_CORNERS = array<vec2f, 3>(
    vec2f(-1.7320508, -1.0), vec2f(1.7320508, -1.0), vec2f(0.0, 2.0),
);

// Written without branches: a vertex stage that branches on uniforms made lavapipe
// recompile it per bind group (benchmarks/NOTES.md); `facing_eye` comes from constants.
fn billboard_corner(center: vec3f, radius: f32, corner: vec2f, facing_eye: bool) -> vec3f {
    let d = length(center);
    let dir = center / max(d, 1e-30);
    let helper = select(vec3f(0.0, 1.0, 0.0), vec3f(1.0, 0.0, 0.0), abs(dir.y) > 0.99);
    let p_right = normalize(cross(dir, helper));
    let p_half = radius * d / sqrt(max(d * d - radius * radius, 1e-30));
    let persp = select(0.0, 1.0, facing_eye);
    let right = mix(vec3f(1.0, 0.0, 0.0), p_right, persp);
    let up = mix(vec3f(0.0, 1.0, 0.0), cross(p_right, dir), persp);
    let half = mix(radius, p_half, persp);
    return center + (corner.x * right + corner.y * up) * half;
}

fn ray_sphere_hit(view_pos: vec3f, center: vec3f, radius: f32) -> vec4f {
    let origin = view_ray_origin(view_pos);
    let dir = view_ray_dir(view_pos);
    let oc = origin - center;
    let b = dot(oc, dir);
    let h = b * b - (dot(oc, oc) - radius * radius);
    if (h < 0.0) {
        return vec4f(0.0);
    }
    return vec4f(origin + (-b - sqrt(h)) * dir, 1.0);
}

fn billboard_clip(pos: vec3f, center: vec3f, radius: f32) -> vec4f {
    // Slightly nearer than the cap (rounding); never at or behind the eye (w <= 0).
    let z = min(center.z + radius * 1.0001, -1e-30);
    let front = clamp(depth_of_view_point(vec3f(center.xy, z)), 0.0, 1.0);
    let clip = view_to_clip(pos);
    return vec4f(clip.xy, front * clip.w, clip.w);
}

struct ImpostorOut {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
};
