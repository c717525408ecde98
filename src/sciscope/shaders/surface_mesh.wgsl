// surface_mesh: triangles pulled by index from storage buffers, attributes at their own
// location (vertices, faces, corners, edges, halfedges), with a wireframe from barycentrics.
// Snippets: camera, color, matcap, quantity, parameterization.
// Bind groups: 0 camera; 1 structure (u_structure, matcap, b_positions, b_normals,
//              b_tri_vertices, b_tri_corners, b_tri_face, b_tri_edges, b_tri_halfedges);
//              2 quantity.
// Interior diagonals of triangulated polygons have NO_EDGE in b_tri_halfedges.
// UVs (parameterizations and texture-mapped quantities) interpolate like vertex or corner
// values; patterns and image lookups happen per fragment.
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/matcap.wgsl"
#include "snippets/quantity.wgsl"
#include "snippets/parameterization.wgsl"
#include "snippets/pick.wgsl"
#include "snippets/slice_planes.wgsl"
#include "snippets/peel.wgsl"
#struct StructureUniforms
@group(1) @binding(0) var<uniform> u_structure: StructureUniforms;
@group(1) @binding(3) var<storage, read> b_positions: array<f32>;
// Normals in octahedral coordinates, two snorm16 per vertex (render/surface_mesh.py).
@group(1) @binding(4) var<storage, read> b_normals: array<u32>;
@group(1) @binding(5) var<storage, read> b_tri_vertices: array<u32>;
@group(1) @binding(6) var<storage, read> b_tri_corners: array<u32>;
@group(1) @binding(7) var<storage, read> b_tri_face: array<u32>;
@group(1) @binding(8) var<storage, read> b_tri_edges: array<u32>;
@group(1) @binding(9) var<storage, read> b_tri_halfedges: array<u32>;

// Where the quantity lives: 0 vertices, 1 faces, 2 corners, 3 edges, 4 halfedges.
override QUANTITY_LOCATION: u32 = 0u;
// Off when no slice plane is active: without the discard, lavapipe tests depth before
// shading and skips hidden fragments.
override SLICED: bool = true;
// Shading switches as constants, not uniforms: lavapipe runs both sides of a branch on a
// uniform (masked), so code behind a switch that is off still cost every fragment.
override WIREFRAME: bool = true;  // edge_width > 0
// Every side of every triangle is a mesh edge (no polygon was split): no halfedge reads.
override WIRE_EVERY_SIDE: bool = false;
override SMOOTH: bool = true;  // smooth_shade
override BACK_POLICY: u32 = 0u;  // BACK_POLICY_CODES in render/surface_mesh.py
const NO_EDGE: u32 = 0xffffffffu;

// Every per-vertex value the stages pass on. Only those a pipeline's fragments read travel
// as varyings (VertexOut): lavapipe sets up each varying of every triangle, read or not.
struct Varyings {
    clip: vec4f,
    view_pos: vec3f,
    normal: vec3f,
    bary: vec3f,
    value: f32,
    rgba: vec4f,
    tri: u32,
    uv: vec2f,
    alpha: f32,  // a vertex or corner transparency quantity's opacity
};

// The variant's varyings: render/surface_mesh.py names those its draw leaves out (NO_*).
struct VertexOut {
    @builtin(position) clip: vec4f,
#if !NO_VIEW_POS
    @location(0) view_pos: vec3f,
#endif
#if !NO_NORMAL
    @location(1) normal: vec3f,
#endif
#if !NO_TRIANGLE
    @location(2) bary: vec3f,
    @location(5) @interpolate(flat) tri: u32,
#endif
#if !NO_VALUE
    @location(3) value: f32,
#endif
#if !NO_RGBA
    @location(4) rgba: vec4f,
#endif
#if !NO_UV
    @location(6) uv: vec2f,
#endif
#if !NO_ALPHA
    @location(7) alpha: f32,
#endif
};

fn vertex_out(v: Varyings) -> VertexOut {
    var out: VertexOut;
    out.clip = v.clip;
#if !NO_VIEW_POS
    out.view_pos = v.view_pos;
#endif
#if !NO_NORMAL
    out.normal = v.normal;
#endif
#if !NO_TRIANGLE
    out.bary = v.bary;
    out.tri = v.tri;
#endif
#if !NO_VALUE
    out.value = v.value;
#endif
#if !NO_RGBA
    out.rgba = v.rgba;
#endif
#if !NO_UV
    out.uv = v.uv;
#endif
#if !NO_ALPHA
    out.alpha = v.alpha;
#endif
    return out;
}

// The values left out read as the vertex stage's defaults (no fragment of the variant
// uses them).
fn varyings(o: VertexOut) -> Varyings {
    var v: Varyings;
    v.clip = o.clip;
    v.alpha = 1.0;
#if !NO_VIEW_POS
    v.view_pos = o.view_pos;
#endif
#if !NO_NORMAL
    v.normal = o.normal;
#endif
#if !NO_TRIANGLE
    v.bary = o.bary;
    v.tri = o.tri;
#endif
#if !NO_VALUE
    v.value = o.value;
#endif
#if !NO_RGBA
    v.rgba = o.rgba;
#endif
#if !NO_UV
    v.uv = o.uv;
#endif
#if !NO_ALPHA
    v.alpha = o.alpha;
#endif
    return v;
}

fn unpack_normal(packed: u32) -> vec3f {
    let p = unpack2x16snorm(packed);
    var n = vec3f(p, 1.0 - abs(p.x) - abs(p.y));
    let t = max(-n.z, 0.0);
    n = vec3f(n.x + select(t, -t, n.x >= 0.0), n.y + select(t, -t, n.y >= 0.0), n.z);
    return normalize(n);
}

// Non-indexed draws: three invocations per triangle, each knowing its triangle and
// corner, pulling the vertex from storage.
@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VertexOut {
    let tri = vi / 3u;
    let k = vi % 3u;
    let vertex = b_tri_vertices[3u * tri + k];
    let position = vec3f(b_positions[3u * vertex], b_positions[3u * vertex + 1u],
                         b_positions[3u * vertex + 2u]);
    return shade_vertex(vertex, tri, k, position, b_normals[vertex]);
}

// Indexed draws (render/surface_mesh.py uses them when no fragment needs its triangle or
// barycentrics): each shared vertex is shaded once, not once per triangle, and `tri` and
// `bary` are 0. Position and normal arrive as vertex attributes of the same buffers:
// lavapipe fetches those much faster than it reads storage.
@vertex
fn vs_indexed(@builtin(vertex_index) vi: u32, @location(0) position: vec3f,
              @location(1) normal: u32) -> VertexOut {
    return shade_vertex(vi, 0u, 3u, position, normal);
}

fn shade_vertex(vertex: u32, tri: u32, k: u32, position: vec3f, packed_normal: u32)
        -> VertexOut {
    return vertex_out(vertex_values(vertex, tri, k, position, packed_normal));
}

fn vertex_values(vertex: u32, tri: u32, k: u32, position: vec3f, packed_normal: u32)
        -> Varyings {
    let world = u_structure.model * vec4f(position, 1.0);
    let view_pos = (u_camera.view * world).xyz;
    var out: Varyings;
    out.clip = view_to_clip(view_pos);
    out.view_pos = view_pos;
    out.normal = view_normal(unpack_normal(packed_normal));
    out.bary = vec3f(f32(k == 0u), f32(k == 1u), f32(k == 2u));
    out.tri = tri;
    return with_vertex_quantities(out, vertex, tri, k);
}

// A model-space normal in view space (a linear map: the resolve interpolates first).
fn view_normal(n_model: vec3f) -> vec3f {
    let n_world = (u_structure.normal_model * vec4f(n_model, 0.0)).xyz;
    return (u_camera.view * vec4f(n_world, 0.0)).xyz;
}

// `out` with the values the quantity and the transparency give corner k of triangle tri
// (at vertex `vertex`).
fn with_vertex_quantities(v: Varyings, vertex: u32, tri: u32, k: u32) -> Varyings {
    var out = v;
    out.value = 0.0;
    out.rgba = vec4f(0.0);
    out.uv = vec2f(0.0);
    // ALPHA_LOCATION: 1 vertices, 2 faces (read per fragment), 3 corners.
    out.alpha = 1.0;
    if (ALPHA_LOCATION == 1u) {
        out.alpha = element_alpha(vertex);
    } else if (ALPHA_LOCATION == 3u) {
        out.alpha = element_alpha(b_tri_corners[3u * tri + k]);
    }
    // Vertex and corner values interpolate across the triangle; corner values stay sharp
    // across seams because each triangle reads its own corners.
    if (QUANTITY_LOCATION == 0u || QUANTITY_LOCATION == 2u) {
        var element = vertex;
        if (QUANTITY_LOCATION == 2u) {
            element = b_tri_corners[3u * tri + k];
        }
        if (QUANTITY_KIND == 1u) {
            out.value = scalar_value(element);
        } else if (QUANTITY_KIND == 2u) {
            out.rgba = element_rgba(element);
        } else if (QUANTITY_KIND >= 3u) {
            out.uv = element_uv(element);
        }
    }
    return out;
}

// The drawn side of the triangle nearest to the fragment (sides 0:(0,1) 1:(1,2) 2:(2,0)).
fn nearest_side(tri: u32, bary: vec3f, ids_are_halfedges: bool) -> u32 {
    // Distance to side (0,1) is bary.z, to (1,2) bary.x, to (2,0) bary.y.
    let dist = array<f32, 3>(bary.z, bary.x, bary.y);
    var best = NO_EDGE;
    var best_d = 1e30;
    for (var s = 0u; s < 3u; s++) {
        var id = b_tri_edges[3u * tri + s];
        if (ids_are_halfedges) {
            id = b_tri_halfedges[3u * tri + s];
        }
        if (id != NO_EDGE && dist[s] < best_d) {
            best_d = dist[s];
            best = id;
        }
    }
    return best;
}

// Per-fragment values and their screen-space widths, taken in uniform control flow.
struct FragValues {
    value: f32,  // interpolated scalar, or the scalar image at the UV
    value_width: f32,
    missing: bool,  // the scalar image has no value here
    uv_width: vec2f,
    radius_width: f32,
};

// What a fragment's shading takes from its screen-space neighborhood: each side's pixel
// distance (side_pixels; read with WIREFRAME) and, for a parameterization, the UV's and
// its length's rates (fwidth). The draw's fragments take them from derivatives
// (screen_rates); mesh_pixels.wgsl's resolve works them out from its triangle's corners.
struct ScreenRates {
    side_px: vec3f,
    uv_width: vec2f,
    radius_width: f32,
};

fn screen_rates(in: Varyings) -> ScreenRates {
    var rates: ScreenRates;
    rates.side_px = vec3f(1e30);
    rates.uv_width = vec2f(0.0);
    rates.radius_width = 0.0;
    // Derivatives need uniform control flow: these branches depend on uniforms only.
    if (WIREFRAME && u_structure.edge_width > 0.0) {
        rates.side_px = side_pixels(in.bary);
    }
    if (QUANTITY_KIND == 3u) {  // an override constant
        rates.uv_width = fwidth(in.uv);
        if (param_style() == 3u) {
            rates.radius_width = fwidth(length(in.uv));
        }
    }
    return rates;
}

fn frag_values(in: Varyings, rates: ScreenRates) -> FragValues {
    var f: FragValues;
    f.value = in.value;
    f.missing = false;
    if (QUANTITY_KIND == 4u) {
        let s = image_scalar(in.uv);
        f.value = s.x;
        f.missing = s.y == 0.0;
    }
    f.value_width = fwidth(f.value);
    f.uv_width = rates.uv_width;
    f.radius_width = rates.radius_width;
    return f;
}

fn base_color(in: Varyings, f: FragValues) -> vec4f {
    let value_width = f.value_width;
    if (QUANTITY_KIND == 0u) {
        return vec4f(srgb_to_linear(u_structure.color.rgb), 1.0);
    }
    if (QUANTITY_KIND == 3u) {
        var face = 0u;
        if (param_style() == 4u) {  // (island labels)
            face = b_tri_face[in.tri];
        }
        return param_color(in.uv, f.uv_width, f.radius_width, face);
    }
    if (QUANTITY_KIND == 4u) {
        if (f.missing) {
            return vec4f(srgb_to_linear(u_quantity.missing_color.rgb), 1.0);
        }
        return scalar_color(f.value, value_width);
    }
    if (QUANTITY_KIND == 5u) {
        return image_rgba(in.uv);
    }
    var element = 0u;
    if (QUANTITY_LOCATION == 1u) {
        element = b_tri_face[in.tri];
    } else if (QUANTITY_LOCATION >= 3u) {
        element = nearest_side(in.tri, in.bary, QUANTITY_LOCATION == 4u);
    }
    if (QUANTITY_KIND == 1u) {
        if (QUANTITY_LOCATION == 0u || QUANTITY_LOCATION == 2u) {
            return scalar_color(in.value, value_width);
        }
        return scalar_color(scalar_value(element), 0.0);
    }
    if (QUANTITY_LOCATION == 0u || QUANTITY_LOCATION == 2u) {
        return in.rgba;
    }
    return element_rgba(element);
}

// A fragment's pixel distance from the line of each side opposite a corner, from its
// barycentrics' screen-space derivatives (the wireframe's; mesh_pixels.wgsl's resolve
// works them out from its corners instead).
fn side_pixels(bary: vec3f) -> vec3f {
    return bary / max(fwidth(bary), vec3f(1e-6));
}

// Pixel distance to the nearest real (non-interior) side; px: side_pixels.
fn wire_distance(tri: u32, px: vec3f) -> f32 {
    if (WIRE_EVERY_SIDE) {
        return min(px.x, min(px.y, px.z));
    }
    let dist = array<f32, 3>(px.z, px.x, px.y);
    var best = 1e30;
    for (var s = 0u; s < 3u; s++) {
        if (b_tri_halfedges[3u * tri + s] != NO_EDGE) {
            best = min(best, dist[s]);
        }
    }
    return best;
}

@fragment
fn fs_main(raw: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
    let in = varyings(raw);
    if (SLICED && slice_discard_view(in.view_pos, u_structure.slice_ignore_mask)) {
        discard;
    }
    peel_discard(in.clip.xy, in.clip.z);
    var n = normalize(in.normal);
    if (!SMOOTH) {
        n = normalize(cross(dpdx(in.view_pos), dpdy(in.view_pos)));
        // Screen-space derivatives flip with the y axis; face the normal to the viewer.
        if (faces_away(n, in.view_pos)) {
            n = -n;
        }
    } else if (!front) {
        n = -n;
    }
    return surface_color(in, n, front, screen_rates(in));
}

// A fragment's color (its scene output) from its values, its shading normal n (toward
// the viewer's side), whether it is on the triangle's front and its screen rates; also
// the shading of mesh_pixels.wgsl's resolve.
fn surface_color(in: Varyings, n: vec3f, front: bool, rates: ScreenRates) -> vec4f {
    let f = frag_values(in, rates);
    var color = base_color(in, f);
    if (!front) {
        if (BACK_POLICY == 1u) {
            color = vec4f(color.rgb * 0.4, color.a);
        } else if (BACK_POLICY == 2u) {
            color = vec4f(srgb_to_linear(u_structure.back_color.rgb), color.a);
        }
    }
    var rgb = light_surface(color.rgb, n);
    let width = u_structure.edge_width;
    if (WIREFRAME && width > 0.0) {
        let wire = wire_distance_coverage(wire_distance(in.tri, rates.side_px), width);
        let edge = light_surface(srgb_to_linear(u_structure.edge_color.rgb), n);
        rgb = mix(rgb, edge, wire);
    }
    var alpha = in.alpha;
    if (ALPHA_LOCATION == 2u) {
        alpha = element_alpha(b_tri_face[in.tri]);
    }
    return scene_output(vec4f(rgb, color.a * u_structure.alpha * alpha));
}

// Pick variant: the triangle and the fragment's barycentrics on it (y, z as unorm16x2;
// x = 1 - y - z); the CPU maps the triangle to its polygon and nearest vertex/edge/corner.
@fragment
fn fs_pick(raw: VertexOut) -> PickOut {
    let in = varyings(raw);
    if (slice_discard_view(in.view_pos, u_structure.slice_ignore_mask)) {
        discard;
    }
    return pick_out(in.tri, pack2x16unorm(in.bary.yz), in.view_pos);
}

fn wire_distance_coverage(d: f32, width: f32) -> f32 {
    if (width <= 0.0) {
        return 0.0;
    }
    return 1.0 - smoothstep(width * 0.5 - 0.5, width * 0.5 + 0.5, d);
}
