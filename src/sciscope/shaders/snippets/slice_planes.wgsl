// slice_planes: polyscope's slice planes, tested per fragment (or per element) in world space.
// Provides:
//   fn slice_discard(world_pos: vec3f, ignore_mask: u32) -> bool
//       true when `world_pos` lies on the cut side of any active slice plane that the
//       structure does not ignore; callers `discard` on true. `ignore_mask` bit i set means
//       "plane i does not cut me" (structures pass u_structure.slice_ignore_mask).
//   fn slice_cut_by(i: u32, world_pos: vec3f) -> bool   one plane's test, no mask.
//   fn slice_discard_view(p_view: vec3f, ignore_mask: u32) -> bool   the same, view space.
// A plane keeps the side its normal points to: a point p is cut when
//   dot(normal, p) < offset   (offset = dot(normal, plane center)), as in polyscope.
// Bindings: @group(0) @binding(1) b_slice_planes: array<SlicePlane> (read-only storage, the
//   camera bind group, world space, written once per frame by render/frame.py; SlicePlane
//   is generated from render/layout.py); u_camera.slice_plane_count planes are active (at
//   most 32, the bits of the mask). Includes snippets/camera.wgsl.
#include "snippets/camera.wgsl"
#struct SlicePlane
@group(0) @binding(1) var<storage, read> b_slice_planes: array<SlicePlane>;

fn slice_cut_by(i: u32, world_pos: vec3f) -> bool {
    let plane = b_slice_planes[i];
    return dot(plane.normal, world_pos) < plane.offset;
}

fn slice_discard(world_pos: vec3f, ignore_mask: u32) -> bool {
    let n = min(u_camera.slice_plane_count, 32u);
    for (var i = 0u; i < n; i = i + 1u) {
        if ((ignore_mask & (1u << i)) == 0u && slice_cut_by(i, world_pos)) {
            return true;
        }
    }
    return false;
}

// The same test for a view-space position (what fragment shaders usually carry).
fn slice_discard_view(p_view: vec3f, ignore_mask: u32) -> bool {
    return slice_discard((u_camera.inv_view * vec4f(p_view, 1.0)).xyz, ignore_mask);
}
