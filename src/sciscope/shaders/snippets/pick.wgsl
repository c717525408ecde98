// pick: the output of every renderer's `fs_pick` entry, written into the pick pass's
// rgba32uint target (render/frame.py): x structure pick id (0 is background), y element id,
// z sub-element bits (what they mean is the renderer's; see its `interpret_pick`),
// w the view-space depth (-z, f32 bits) of the point hit, so one texel read gives the world
// position too (framebuffer depth lacks the precision when near / far is tiny).
// Bindings: none (reads u_structure.pick_id; the entry shader declares u_structure).

struct PickOut {
    @location(0) ids: vec4u,
    @builtin(frag_depth) depth: f32,
};

fn pick_out(element: u32, sub: u32, p_view: vec3f) -> PickOut {
    var out: PickOut;
    out.ids = vec4u(u_structure.pick_id, element, sub, bitcast<u32>(-p_view.z));
    out.depth = depth_of_view_point(p_view);
    return out;
}
