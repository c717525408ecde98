// tonemap: the final tone map (render/composite.py): exposure, then luminance
// l -> l (1 + l / w^2) / (1 + l) with white level w, applied as one scale of the color (one
// division a pixel: a CPU rasterizer pays each division in every fragment).
// Bindings: none.

fn tonemap_color(c: vec3f, exposure: f32, white_level: f32) -> vec3f {
    let e = c * exposure;
    let lum = max(dot(e, vec3f(0.2126, 0.7152, 0.0722)), 0.0);
    let w2 = white_level * white_level;
    return e * ((w2 + lum) / (w2 + w2 * lum));
}
