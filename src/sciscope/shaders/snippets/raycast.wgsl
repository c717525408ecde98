// raycast: shared pieces of ray-cast impostors: hit records and image bounds of spheres.
// Bindings: none (reads u_camera from the camera snippet, which must come first).

const RAY_MISS: f32 = 3.0e38;
// Stands in for an image reach when a sphere comes too close to the eye plane.
const HUGE_REACH: f32 = 1.0e6;

struct RayHit {
    t: f32,
    normal: vec3f,  // unit, view space, facing the ray
};

// Distance from the eye to the near plane: both projections map view depth -near to 0.
fn near_distance() -> f32 {
    return u_camera.proj[3][2] / u_camera.proj[2][2];
}

// How far, in tangent units (x / -z), the perspective image of a sphere can reach from the
// image of its center: tan(a + b) - tan(a), with a the center's angle off the view axis
// and b the sphere's angular radius (the far end of the image ellipse's major axis).
fn sphere_image_reach(c: vec3f, r: f32) -> f32 {
    let dist = max(length(c), 1e-30);
    let sin_b = r / dist;
    if (sin_b >= 0.999) {
        return HUGE_REACH;
    }
    let cos_b = sqrt(1.0 - sin_b * sin_b);
    let cos_a = -c.z / dist;
    let sin_a = sqrt(max(0.0, 1.0 - cos_a * cos_a));
    let cos_ab = cos_a * cos_b - sin_a * sin_b;
    if (cos_ab <= 1e-3) {
        return HUGE_REACH;
    }
    return sin_b / (cos_a * cos_ab);
}
