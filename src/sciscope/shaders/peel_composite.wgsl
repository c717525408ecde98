// Depth-peeling composite: one premultiplied layer texture, drawn full screen. The blend
// state of the pipeline does the work: under the accumulated layers (front to back), or
// the accumulated layers over the opaque scene.
@group(0) @binding(0) var t_layer: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4f {
    let uv = vec2f(f32((vi << 1u) & 2u), f32(vi & 2u));
    return vec4f(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) frag: vec4f) -> @location(0) vec4f {
    return textureLoad(t_layer, vec2i(frag.xy), 0);
}
