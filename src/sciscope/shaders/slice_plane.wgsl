// slice_plane: a drawn slice plane, a translucent square in the plane with grid lines
// (polyscope's set_draw_plane). Drawn after the opaque pass, depth tested, not written; in
// 'pretty' transparency one of the peeled layers (PEEL on; render/peel.py).
// Snippets: camera, color, peel. Bind groups: 0 camera; 1 u_plane (SlicePlaneDrawUniforms).
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/peel.wgsl"
#struct SlicePlaneDrawUniforms
@group(1) @binding(0) var<uniform> u_plane: SlicePlaneDrawUniforms;

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) coord: vec2f,
};

const CORNERS = array<vec2f, 6>(
    vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0),
    vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, 1.0),
);

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VertexOut {
    let c = CORNERS[vi] * u_plane.extent;
    let world = u_plane.center.xyz + c.x * u_plane.axis_u.xyz + c.y * u_plane.axis_v.xyz;
    var out: VertexOut;
    out.clip = view_to_clip((u_camera.view * vec4f(world, 1.0)).xyz);
    out.coord = c / u_plane.cell_size;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    // Distance to the nearest grid line in pixels: lines about 1.5 px wide at any zoom.
    let g = abs(fract(in.coord + 0.5) - 0.5) / max(fwidth(in.coord), vec2f(1e-6));
    let line = 1.0 - smoothstep(0.75, 1.5, min(g.x, g.y));
    peel_discard(in.clip.xy, in.clip.z);
    let rgb = mix(srgb_to_linear(u_plane.color.rgb), srgb_to_linear(u_plane.grid_color.rgb),
                  line);
    return scene_output(vec4f(rgb, u_plane.color.a));
}
