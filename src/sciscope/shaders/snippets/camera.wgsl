// camera: the scene camera uniform and projection helpers.
// Bindings: @group(0) @binding(0) u_camera (CameraUniforms, generated from render/layout.py).
#include "snippets/tonemap.wgsl"
#struct CameraUniforms
@group(0) @binding(0) var<uniform> u_camera: CameraUniforms;

// Whether the scene pass draws into the 8-bit output itself (render/frame.py's
// DIRECT_FORMAT: a frame without a composite pass). Each fragment's straight color is then
// tone mapped here, as the composite would map its pixel.
override DIRECT_OUTPUT: bool = false;

fn scene_output(c: vec4f) -> vec4f {
    if (!DIRECT_OUTPUT) {
        return c;
    }
    let rgb = tonemap_color(c.rgb, u_camera.exposure, u_camera.white_level);
    return vec4f(clamp(rgb, vec3f(0.0), vec3f(1.0)), c.a);
}

fn view_to_clip(p_view: vec3f) -> vec4f {
    return u_camera.proj * vec4f(p_view, 1.0);
}

fn depth_of_view_point(p_view: vec3f) -> f32 {
    let clip = view_to_clip(p_view);
    return clip.z / clip.w;
}

// Ray through a view-space point: from the eye (perspective) or straight down -z (ortho).
fn view_ray_origin(p_view: vec3f) -> vec3f {
    if (u_camera.is_ortho != 0u) {
        return vec3f(p_view.xy, 0.0);
    }
    return vec3f(0.0);
}

// Whether normal n at view-space point p_view points along the view ray, away from the
// eye (the sign alone: no normalized ray needed).
fn faces_away(n: vec3f, p_view: vec3f) -> bool {
    let ray = select(p_view, vec3f(0.0, 0.0, -1.0), u_camera.is_ortho != 0u);
    return dot(n, ray) > 0.0;
}

fn view_ray_dir(p_view: vec3f) -> vec3f {
    if (u_camera.is_ortho != 0u) {
        return vec3f(0.0, 0.0, -1.0);
    }
    return normalize(p_view);
}
