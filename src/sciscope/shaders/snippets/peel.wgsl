// peel: depth peeling for the 'pretty' transparency mode (render/peel.py).
// Bindings: @group(0) @binding(2) t_peel_depth, the depth of the previous layer (a 1x1
// dummy when not peeling). With the PEEL override on, a fragment not strictly behind that
// layer is dropped, so each pass keeps the nearest fragment left: the next layer.
//           @group(0) @binding(3) b_peel_counts: word 1 + pixel counts the fragments that
// pixel keeps; word 0 is the most any pixel keeps, when more than one (a bound on the layers
// left). Cleared before each peeling pass (a 16-byte dummy when not peeling).
@group(0) @binding(2) var t_peel_depth: texture_depth_2d;
@group(0) @binding(3) var<storage, read_write> b_peel_counts: array<atomic<u32>>;

override PEEL: bool = false;

// Layers are redrawn by the same pipelines, so depths of one surface repeat bit for bit.
const PEEL_EPSILON: f32 = 1e-7;

fn peel_discard(frag_xy: vec2f, depth: f32) {
    if (PEEL) {
        let last = vec2i(textureDimensions(t_peel_depth)) - vec2i(1);
        let texel = clamp(vec2i(frag_xy), vec2i(0), last);
        if (!peel_behind(texel, depth)) {
            discard;
        }
        peel_count(texel);
    }
}

// Whether a hit at `depth` in pixel `texel` is behind the previous layer.
fn peel_behind(texel: vec2i, depth: f32) -> bool {
    return depth > textureLoad(t_peel_depth, texel, 0) + PEEL_EPSILON;
}

// Counts a hit behind the previous layer in pixel `texel` (also done by the splat passes
// of snippets/splat.wgsl, for their hits). Counted before the depth test: fragments
// behind the opaque scene or discarded later only ever ask for one pass more.
fn peel_count(texel: vec2i) {
    let width = u32(textureDimensions(t_peel_depth).x);
    let pixel = 1u + u32(texel.y) * width + u32(texel.x);
    let kept = atomicAdd(&b_peel_counts[pixel], 1u) + 1u;
    // A load first: most fragments find the most already that high, and a GPU
    // serializes the atomic writes of all its threads to this one word.
    if (kept > 1u && kept > atomicLoad(&b_peel_counts[0])) {
        atomicMax(&b_peel_counts[0], kept);
    }
}
