// texel_rows: arrays kept as the texels of rows of TEXTURE_ROW (render/triangle_cull.py):
// value i of an array at texel(i).
const TEXTURE_ROW_BITS = 13u;  // rows of 8192 texels (render/triangle_cull.py TEXTURE_ROW)

fn texel(i: u32) -> vec2u {
    return vec2u(i & ((1u << TEXTURE_ROW_BITS) - 1u), i >> TEXTURE_ROW_BITS);
}
