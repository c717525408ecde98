// camera: the scene camera uniform and projection helpers.
// Bindings: @group(0) @binding(0) u_camera (CameraUniforms, generated from render/layout.py).
#struct CameraUniforms
@group(0) @binding(0) var<uniform> u_camera: CameraUniforms;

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

fn view_ray_dir(p_view: vec3f) -> vec3f {
    if (u_camera.is_ortho != 0u) {
        return vec3f(0.0, 0.0, -1.0);
    }
    return normalize(p_view);
}
