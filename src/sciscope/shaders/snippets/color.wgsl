// color: sRGB decoding and encoding (snippets/srgb.wgsl), and the inverse of the final tone
// map (for unlit colors).
// Bindings: none (reads u_camera.exposure and u_camera.white_level from the camera snippet).
#include "snippets/srgb.wgsl"

// The composite pass maps luminance l -> l (1 + l / w^2) / (1 + l) after exposure. An unlit
// color must come out unchanged, so it is pre-distorted with the exact inverse.
fn inverse_tonemap(c: vec3f) -> vec3f {
    let lum_out = dot(c, vec3f(0.2126, 0.7152, 0.0722));
    if (lum_out <= 0.0) {
        return c / max(u_camera.exposure, 1e-6);
    }
    let w2 = u_camera.white_level * u_camera.white_level;
    let b = 1.0 - lum_out;
    let lum_in = 0.5 * w2 * (-b + sqrt(b * b + 4.0 * lum_out / w2));
    return c * (lum_in / lum_out) / max(u_camera.exposure, 1e-6);
}
