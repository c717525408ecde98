// color: sRGB decoding and encoding, and the inverse of the final tone map (for unlit colors).
// Bindings: none (reads u_camera.exposure and u_camera.white_level from the camera snippet).

fn srgb_to_linear(c: vec3f) -> vec3f {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3f(2.4));
    return select(hi, lo, c <= vec3f(0.04045));
}

fn linear_to_srgb(c: vec3f) -> vec3f {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3f(0.0)), vec3f(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3f(0.0031308));
}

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
