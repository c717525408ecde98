// peel: depth peeling for the 'pretty' transparency mode (render/peel.py).
// Bindings: @group(0) @binding(2) t_peel_depth, the depth of the previous layer (a 1x1
// dummy when not peeling). With the PEEL override on, a fragment not strictly behind that
// layer is dropped, so each pass keeps the nearest fragment left: the next layer.
@group(0) @binding(2) var t_peel_depth: texture_depth_2d;

override PEEL: bool = false;

// Layers are redrawn by the same pipelines, so depths of one surface repeat bit for bit.
const PEEL_EPSILON: f32 = 1e-7;

fn peel_discard(frag_xy: vec2f, depth: f32) {
    if (PEEL) {
        let last = vec2i(textureDimensions(t_peel_depth)) - vec2i(1);
        let texel = clamp(vec2i(frag_xy), vec2i(0), last);
        if (depth <= textureLoad(t_peel_depth, texel, 0) + PEEL_EPSILON) {
            discard;
        }
    }
}
