// mesh_pixels: the resolve of a big mesh's splatted triangles (render/mesh_pixels.py).
// The triangle cull (triangle_cull.wgsl with SPLAT_PIXELS) left each pixel's nearest
// small triangle covering its center in r_hits; one full-screen triangle, cut to the
// mesh's screen rectangle, shades each such pixel as the rasterizer would have shaded the
// triangle's fragment there: its corners' values interpolated at the pixel center
// (perspective-correct), the same surface_color, its depth written. The values' screen
// derivatives are not the triangle's here (render/mesh_pixels.py splats no draw that
// reads them: no isolines).
// Bind groups 0-2 as surface_mesh.wgsl; 3: r_hits (per pixel, rows from the top: the
// triangle's id, then its depth key; 0 for none), and the cull's texels: the triangles'
// vertex ids (t_indices, one texel a triangle) and each vertex's pixel position, depth and
// view-space z (t_screen), as the cull's projection wrote them for this view: lavapipe
// loads texels faster than storage, and the corners skip the vertex stage's transforms.
#include "surface_mesh.wgsl"
#include "snippets/texel_rows.wgsl"
#include "snippets/cross2.wgsl"
@group(3) @binding(0) var<storage, read> r_hits: array<vec2u>;
@group(3) @binding(1) var t_indices: texture_2d<u32>;
@group(3) @binding(2) var t_screen: texture_2d<f32>;

struct PixelOut {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
};

@vertex
fn vs_pixels(@builtin(vertex_index) vertex: u32) -> @builtin(position) vec4f {
    let corner = vec2f(f32((vertex << 1u) & 2u), f32(vertex & 2u));
    return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}

// Corner k of triangle t, at vertex `vertex`: in `clip`, its pixel position (y up) and, in
// w, its clip w; its normal in model space. Its view x and y follow from its pixel
// position and view z through the projection, which scales x and y (plus any terms in z
// and 1) and makes w from z.
fn corner_values(t: u32, k: u32, vertex: u32) -> Varyings {
    let s = textureLoad(t_screen, texel(vertex), 0);
    let proj = u_camera.proj;
    let z = s.w;
    let w = proj[2][3] * z + proj[3][3];
    let ndc = s.xy / u_camera.viewport.xy * 2.0 - 1.0;
    var out: Varyings;
    out.clip = vec4f(s.xy, 0.0, w);
    out.view_pos = vec3f((ndc * w - proj[2].xy * z - proj[3].xy) / vec2f(proj[0][0], proj[1][1]),
                         z);
    out.normal = unpack_normal(b_normals[vertex]);
    return with_vertex_quantities(out, vertex, t, k);
}

fn l1(v: vec2f) -> f32 {
    return abs(v.x) + abs(v.y);
}

@fragment
fn fs_pixels(@builtin(position) frag: vec4f) -> PixelOut {
    let pixel = vec2u(frag.xy);
    let hit = r_hits[pixel.y * u32(u_camera.viewport.x) + pixel.x];
    if (hit.y == 0u) {
        discard;
    }
    let t = hit.x;
    let ids = textureLoad(t_indices, texel(t), 0);
    let c0 = corner_values(t, 0u, ids.x);
    let c1 = corner_values(t, 1u, ids.y);
    let c2 = corner_values(t, 2u, ids.z);
    let a = c0.clip.xy;
    let b = c1.clip.xy;
    let c = c2.clip.xy;
    let p = vec2f(frag.x, u_camera.viewport.y - frag.y);
    let area = cross2(b - a, c - a);  // > 0: counter-clockwise, the front
    // Screen-space weights at the center, then perspective-correct ones for the values.
    let screen_w = vec3f(cross2(b - p, c - p), cross2(c - p, a - p), cross2(a - p, b - p)) /
        area;
    let q = screen_w / vec3f(c0.clip.w, c1.clip.w, c2.clip.w);
    let w = q / (q.x + q.y + q.z);
    var in: Varyings;
    in.clip = vec4f(frag.xy, 0.0, 1.0);
    in.view_pos = w.x * c0.view_pos + w.y * c1.view_pos + w.z * c2.view_pos;
    in.normal = view_normal(w.x * c0.normal + w.y * c1.normal + w.z * c2.normal);
    in.bary = w;
    in.tri = t;
    in.value = w.x * c0.value + w.y * c1.value + w.z * c2.value;
    in.rgba = w.x * c0.rgba + w.y * c1.rgba + w.z * c2.rgba;
    in.uv = w.x * c0.uv + w.y * c1.uv + w.z * c2.uv;
    in.alpha = w.x * c0.alpha + w.y * c1.alpha + w.z * c2.alpha;
    let front = area > 0.0;
    var n = normalize(in.normal);
    if (!SMOOTH) {
        n = normalize(cross(c1.view_pos - c0.view_pos, c2.view_pos - c0.view_pos));
        if (faces_away(n, in.view_pos)) {
            n = -n;
        }
    } else if (!front) {
        n = -n;
    }
    // The screen rates from the weights' gradients: corner a's is the opposite side's
    // normal over the doubled area. The wireframe's distances are each weight over its
    // gradient's L1 length (the rasterizer's fwidth of the barycentrics); the UV's rates
    // its corners' UVs through the gradients.
    var rates: ScreenRates;
    rates.side_px = vec3f(1e30);
    rates.uv_width = vec2f(0.0);
    rates.radius_width = 0.0;
    if (WIREFRAME || QUANTITY_KIND == 3u) {  // override constants: compiled out otherwise
        let ga = vec2f(b.y - c.y, c.x - b.x) / area;
        let gb = vec2f(c.y - a.y, a.x - c.x) / area;
        let gc = vec2f(a.y - b.y, b.x - a.x) / area;
        rates.side_px = w / max(vec3f(l1(ga), l1(gb), l1(gc)), vec3f(1e-6));
        let uv_dx = c0.uv * ga.x + c1.uv * gb.x + c2.uv * gc.x;
        let uv_dy = c0.uv * ga.y + c1.uv * gb.y + c2.uv * gc.y;
        rates.uv_width = abs(uv_dx) + abs(uv_dy);
        if (QUANTITY_KIND == 3u && param_style() == 3u) {
            rates.radius_width = (abs(dot(in.uv, uv_dx)) + abs(dot(in.uv, uv_dy))) /
                max(length(in.uv), 1e-20);
        }
    }
    var out: PixelOut;
    out.color = surface_color(in, n, front, rates);
    out.depth = 1.0 - bitcast<f32>(hit.y);
    return out;
}
