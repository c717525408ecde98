// curve_network: edges as ray-cast tubes (capped cone frusta, so radii may taper) with a
// ray-cast sphere at every node; or, in line mode, edges as thin unlit screen-space lines.
// Snippets: camera, color, matcap, quantity.
// Bind groups: 0 camera; 1 structure (u_structure, matcap, b_positions, b_edges,
//              b_node_radii, b_edge_radii, b_node_values); 2 quantity (per node or per edge).
// Tube mode draws vertices 0..6E-1 as one quad per edge and, in a second draw from vertex
// 6E, one triangle per node (E = u_structure.element_count); elements 0..E-1 are edges,
// E..E+N-1 nodes. One draw without instancing: lavapipe runs its vertex pipeline once per
// instance, and instances of three or six vertices cost far more than their work. Each
// billboard is built in the vertex shader, in a view-space plane, around the projection
// of its tube or sphere; the fragment shader casts the pixel's ray and writes the depth.
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/matcap.wgsl"
#include "snippets/quantity.wgsl"
#include "snippets/pick.wgsl"
#include "snippets/slice_planes.wgsl"
#include "snippets/peel.wgsl"
#struct StructureUniforms
@group(1) @binding(0) var<uniform> u_structure: StructureUniforms;
@group(1) @binding(3) var<storage, read> b_positions: array<f32>;
@group(1) @binding(4) var<storage, read> b_edges: array<u32>;
@group(1) @binding(5) var<storage, read> b_node_radii: array<f32>;
@group(1) @binding(6) var<storage, read> b_edge_radii: array<f32>;
// An edge quantity seen on the node spheres: its mean over incident edges (1 or 4 per node).
@group(1) @binding(7) var<storage, read> b_node_values: array<f32>;

// Where the quantity lives: 0 nodes (interpolated along edges), 1 edges (flat).
override QUANTITY_LOCATION: u32 = 0u;
override NODE_RADII: bool = false;
override EDGE_RADII: bool = false;
override LINE_MODE: bool = false;
// Which elements this draw holds: 0 both (the splat passes), 1 edges, 2 node spheres. The
// tube draws hold one kind each, so their shaders carry no branch on the kind: lavapipe
// would run both sides of it.
override ELEMENTS: u32 = 0u;

const MISS: f32 = 3.0e38;
// Image radius used once a sphere reaches sideways past the eye: cover the whole view.
const HUGE_IMAGE: f32 = 1.0e4;

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) view_pos: vec3f,
    @location(1) @interpolate(flat) a: vec3f,
    @location(2) @interpolate(flat) b: vec3f,
    @location(3) @interpolate(flat) radii: vec2f,
    // element (edge or node), first node, second node, 1 for a node sphere
    @location(4) @interpolate(flat) ids: vec4u,
    @location(5) line_t: f32,
};

// x: which end (0 the first node, 1 the second), y: which side of the axis.
const QUAD = array<vec2f, 6>(
    vec2f(0.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0),
    vec2f(0.0, -1.0), vec2f(1.0, 1.0), vec2f(0.0, 1.0),
);

// A node sphere's billboard: an equilateral triangle around the unit disc (inradius 1).
const NODE_TRIANGLE = array<vec2f, 3>(
    vec2f(-1.7320508, -1.0), vec2f(1.7320508, -1.0), vec2f(0.0, 2.0),
);

fn node_view(i: u32) -> vec3f {
    let p = vec3f(b_positions[3u * i], b_positions[3u * i + 1u], b_positions[3u * i + 2u]);
    return (u_camera.view * (u_structure.model * vec4f(p, 1.0))).xyz;
}

fn node_radius(i: u32) -> f32 {
    if (NODE_RADII) {
        return b_node_radii[i];
    }
    return u_structure.radius;
}

fn edge_radii(e: u32, ia: u32, ib: u32) -> vec2f {
    if (EDGE_RADII) {
        return vec2f(b_edge_radii[e]);
    }
    return vec2f(node_radius(ia), node_radius(ib));
}

// Both projections map view depth -near to 0: near = proj[3][2] / proj[2][2].
fn near_distance() -> f32 {
    return u_camera.proj[3][2] / u_camera.proj[2][2];
}

// How far (in tangent units) a sphere's perspective image reaches from the image of its
// center: the far end of the ellipse's major axis, tan(a + b) - tan(a), with a the angle
// of the center off the view axis and b the sphere's angular radius.
fn image_radius(c: vec3f, r: f32) -> f32 {
    let d = max(length(c), 1e-30);
    let sin_b = r / d;
    if (sin_b >= 0.999) {
        return HUGE_IMAGE;
    }
    let cos_b = sqrt(1.0 - sin_b * sin_b);
    let cos_a = -c.z / d;
    let sin_a = sqrt(max(0.0, 1.0 - cos_a * cos_a));
    let cos_ab = cos_a * cos_b - sin_a * sin_b;
    if (cos_ab <= 1e-3) {
        return HUGE_IMAGE;
    }
    return sin_b / (cos_a * cos_ab);
}

fn is_node(ids: vec4u) -> bool {
    if (ELEMENTS != 0u) {
        return ELEMENTS == 2u;
    }
    return ids.w == 1u;
}

fn culled() -> VertexOut {
    var out: VertexOut;
    out.clip = vec4f(2.0, 2.0, 2.0, 1.0);  // outside the clip volume
    return out;
}

// Element `inst` (edges 0..E-1, then the nodes): element, first node, second node, 1 for a
// node sphere; and its radii at the two nodes.
struct Element {
    ids: vec4u,
    radii: vec2f,
};

fn element_of(inst: u32) -> Element {
    let n_edges = u_structure.element_count;
    if (inst < n_edges) {
        let ids = vec4u(inst, b_edges[2u * inst], b_edges[2u * inst + 1u], 0u);
        return Element(ids, edge_radii(inst, ids.y, ids.z));
    }
    let node = inst - n_edges;
    return Element(vec4u(node, node, node, 1u), vec2f(node_radius(node)));
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let n_edges = u_structure.element_count;
    var inst = vertex / 6u;
    var vi = vertex - 6u * inst;
    if (vertex >= 6u * n_edges) {
        let node = (vertex - 6u * n_edges) / 3u;
        inst = n_edges + node;
        vi = vertex - 6u * n_edges - 3u * node;
    }
    return element_vertex(inst, vi);
}

// Vertex `vi` of element `inst`'s billboard (0..5 for an edge, 0..2 for a node).
fn element_vertex(inst: u32, vi: u32) -> VertexOut {
    let element = element_of(inst);
    let ids = element.ids;
    let radii = element.radii;
    let a = node_view(ids.y);
    let b = node_view(ids.z);
    // Cut the segment at the near plane, so nothing behind the eye is projected.
    let zc = -near_distance();
    if ((a.z > zc && b.z > zc) || max(radii.x, radii.y) <= 0.0) {
        return culled();
    }
    // Slice planes cull whole edges by their midpoint and nodes by their center (polyscope).
    if (slice_discard_view(0.5 * (a + b), u_structure.slice_ignore_mask)) {
        return culled();
    }
    var ta = 0.0;
    var tb = 1.0;
    if (a.z > zc) {
        ta = (zc - a.z) / (b.z - a.z);
    }
    if (b.z > zc) {
        tb = (zc - a.z) / (b.z - a.z);
    }
    let pa = mix(a, b, ta);
    let pb = mix(a, b, tb);
    let q = QUAD[vi];
    var out: VertexOut;
    out.a = a;
    out.b = b;
    out.radii = radii;
    out.ids = ids;
    out.line_t = mix(ta, tb, q.x);
    if (LINE_MODE) {
        let ca = view_to_clip(pa);
        let cb = view_to_clip(pb);
        let px = 0.5 * u_camera.viewport.xy;
        var e = (cb.xy / cb.w - ca.xy / ca.w) * px;
        let len = length(e);
        e = select(vec2f(1.0, 0.0), e / len, len > 1e-6);
        // Half a width sideways and past each end, so consecutive edges leave no gap.
        let off = (q.y * vec2f(-e.y, e.x) + (2.0 * q.x - 1.0) * e) * 0.5 * u_structure.edge_width;
        let c = select(ca, cb, q.x > 0.5);
        out.clip = vec4f(c.xy + off / px * c.w, c.zw);
        out.view_pos = select(pa, pb, q.x > 0.5);
        return out;
    }
    // The quad lies in the view plane z = zq. In perspective, both end spheres are projected
    // onto that plane from the eye; the quad bounds the hull of their images.
    let ra = mix(radii.x, radii.y, ta);
    let rb = mix(radii.x, radii.y, tb);
    let zq = 0.5 * (pa.z + pb.z);
    var ia = pa.xy;
    var ib = pb.xy;
    var ea = ra;
    var eb = rb;
    if (u_camera.is_ortho == 0u) {
        ia = pa.xy * (zq / pa.z);
        ib = pb.xy * (zq / pb.z);
        ea = -zq * image_radius(pa, ra);
        eb = -zq * image_radius(pb, rb);
    }
    var e = ib - ia;
    let len = length(e);
    e = select(vec2f(1.0, 0.0), e / len, len > 1e-6 * max(ea, eb));
    let side = q.y * max(ea, eb) * vec2f(-e.y, e.x);
    var corner = select(ia - ea * e, ib + eb * e, q.x > 0.5) + side;
    if (is_node(ids)) {  // a node: one triangle around the sphere's image disc
        corner = ia + ea * NODE_TRIANGLE[vi];
    }
    out.view_pos = vec3f(corner, zq);
    out.clip = view_to_clip(out.view_pos);
    // At the element's nearest depth (z is linear along the axis, so no point of the
    // frustum is nearer than an end's center plus its radius): every depth fs_main writes
    // is at or behind it, which lets early_depth_test drop hidden fragments unshaded.
    let front = min(max(pa.z + ra, pb.z + rb), zc);
    out.clip.z = clamp(depth_of_view_point(vec3f(0.0, 0.0, front)), 0.0, 1.0) * out.clip.w;
    return out;
}

struct Hit {
    t: f32,
    axial: f32,  // 0 at the first node, 1 at the second
    normal: vec3f,
};

fn hit_sphere(o: vec3f, d: vec3f, c: vec3f, r: f32) -> Hit {
    var hit = Hit(MISS, 0.0, vec3f(0.0, 0.0, 1.0));
    let oc = o - c;
    let b = dot(oc, d);
    let h = b * b - (dot(oc, oc) - r * r);
    if (h >= 0.0) {
        hit.t = -b - sqrt(h);
        hit.normal = (oc + hit.t * d) / r;
    }
    return hit;
}

// Cone frustum from a (radius ra) to b (radius rb) with flat caps; |d| = 1.
fn hit_frustum(o: vec3f, d: vec3f, a: vec3f, b: vec3f, ra: f32, rb: f32) -> Hit {
    var hit = Hit(MISS, 0.0, vec3f(0.0, 0.0, 1.0));
    let len = length(b - a);
    if (len <= 0.0) {
        return hit;  // a zero-length edge: its node sphere shows it
    }
    let u = (b - a) / len;
    let slope = (rb - ra) / len;
    let oa = o - a;
    let k0 = dot(oa, u);
    let k1 = dot(d, u);
    // Work with the parts across the axis: |op + t dp| = ra + slope * (k0 + k1 t) on the
    // side, which avoids cancelling the (large) squared distances along the axis.
    let op = oa - k0 * u;
    let dp = d - k1 * u;
    let w0 = ra + slope * k0;
    let w1 = slope * k1;
    let qa = dot(dp, dp) - w1 * w1;
    let qb = dot(op, dp) - w0 * w1;
    let qc = dot(op, op) - w0 * w0;
    let disc = qb * qb - qa * qc;
    if (disc >= 0.0 && abs(qa) > 1e-12) {
        let sq = sqrt(disc);
        for (var i = 0; i < 2; i++) {
            let t = (-qb + f32(2 * i - 1) * sq) / qa;
            let h = k0 + k1 * t;
            if (t < hit.t && h >= 0.0 && h <= len) {
                let across = op + t * dp;
                let r = max(w0 + w1 * t, 1e-30);
                hit = Hit(t, h / len, normalize(across / r - slope * u));
            }
        }
    }
    if (abs(k1) > 1e-12) {
        let t0 = -k0 / k1;
        let p0 = op + t0 * dp;
        if (t0 < hit.t && dot(p0, p0) <= ra * ra) {
            hit = Hit(t0, 0.0, -u);
        }
        let t1 = (len - k0) / k1;
        let p1 = op + t1 * dp;
        if (t1 < hit.t && dot(p1, p1) <= rb * rb) {
            hit = Hit(t1, 1.0, u);
        }
    }
    return hit;
}

// The scalar at a point of an element; node values interpolate along the edge.
fn scalar_at(ids: vec4u, axial: f32) -> f32 {
    if (QUANTITY_LOCATION == 0u) {
        return mix(scalar_value(ids.y), scalar_value(ids.z), axial);
    }
    if (is_node(ids)) {
        return b_node_values[ids.x];
    }
    return scalar_value(ids.x);
}

fn rgba_at(ids: vec4u, axial: f32) -> vec4f {
    if (QUANTITY_LOCATION == 0u) {
        return mix(element_rgba(ids.y), element_rgba(ids.z), axial);
    }
    if (is_node(ids)) {
        let o = 4u * ids.x;
        let c = vec4f(b_node_values[o], b_node_values[o + 1u], b_node_values[o + 2u],
                      b_node_values[o + 3u]);
        return vec4f(srgb_to_linear(c.rgb), c.a);
    }
    return element_rgba(ids.x);
}

// Opacity from the transparency quantity (ALPHA_LOCATION 1 nodes, interpolated along edges;
// 2 edges, with the node spheres' incident means stored after the E edge values).
fn alpha_at(ids: vec4u, axial: f32) -> f32 {
    if (ALPHA_LOCATION == 1u) {
        return mix(element_alpha(ids.y), element_alpha(ids.z), axial);
    }
    if (ALPHA_LOCATION == 2u && is_node(ids)) {
        return element_alpha(u_structure.element_count + ids.x);
    }
    return element_alpha(ids.x);
}

struct FragmentOut {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
};

// Where the fragment's ray meets its tube or sphere (a line-mode fragment always hits).
struct ElementHit {
    hit: bool,
    axial: f32,  // 0 at the first node, 1 at the second
    normal: vec3f,
    depth: f32,
    view_pos: vec3f,  // the point hit
};

fn element_hit(in: VertexOut) -> ElementHit {
    var out = ElementHit(true, in.line_t, vec3f(0.0, 0.0, 1.0), in.clip.z, in.view_pos);
    if (!LINE_MODE) {
        let origin = view_ray_origin(in.view_pos);
        let dir = view_ray_dir(in.view_pos);
        // Start the ray abreast of the element, so the quadratics stay well scaled.
        let t_start = dot(0.5 * (in.a + in.b) - origin, dir);
        let o = origin + t_start * dir;
        var hit: Hit;
        if (is_node(in.ids)) {
            hit = hit_sphere(o, dir, in.a, in.radii.x);
        } else {
            hit = hit_frustum(o, dir, in.a, in.b, in.radii.x, in.radii.y);
        }
        if (hit.t == MISS || hit.t + t_start < 0.0) {
            out.hit = false;
            return out;
        }
        out.axial = hit.axial;
        out.normal = hit.normal;
        out.view_pos = o + hit.t * dir;
        out.depth = depth_of_view_point(out.view_pos);
    }
    return out;
}

// Pick variant: element id E + node for a node sphere, the edge otherwise; sub-element
// bits are the f32 position t along the edge (0 at its first node).
@fragment
fn fs_pick(in: VertexOut) -> PickOut {
    let eh = element_hit(in);
    if (!eh.hit) {
        discard;
    }
    var element = in.ids.x;
    if (is_node(in.ids)) {
        element = u_structure.element_count + in.ids.x;
    }
    return pick_out(element, bitcast<u32>(eh.axial), eh.view_pos);
}

// Every depth written is at or behind the rasterized one (see element_vertex).
@fragment
#early_depth_test(greater_equal)
fn fs_main(in: VertexOut) -> FragmentOut {
    let out = shade_element(in);
    peel_discard(in.clip.xy, out.depth);
    return out;
}

// The lit fragment of `in`'s element where its ray hits it (discarded on a miss; not
// tested against a peeled layer).
fn shade_element(in: VertexOut) -> FragmentOut {
    let eh = element_hit(in);
    if (!eh.hit) {
        discard;
    }
    let axial = eh.axial;
    let normal = eh.normal;
    let depth = eh.depth;
    let value = scalar_at(in.ids, axial);
    let value_width = fwidth(value);
    var base = vec4f(srgb_to_linear(u_structure.color.rgb), 1.0);
    if (QUANTITY_KIND == 1u) {
        base = scalar_color(value, value_width);
    } else if (QUANTITY_KIND == 2u) {
        base = rgba_at(in.ids, axial);
    }
    var rgb = light_surface(base.rgb, normal);
    if (LINE_MODE) {
        rgb = inverse_tonemap(base.rgb);  // lines are unlit: they show their color exactly
    }
    var out: FragmentOut;
    out.color = scene_output(vec4f(rgb, base.a * u_structure.alpha * alpha_at(in.ids, axial)));
    out.depth = depth;
    return out;
}
