// vectors: one arrow per vector (a cylinder shaft and a cone head, polyscope's shape),
// ray-cast inside a camera-facing quad that bounds the arrow's image.
// Snippets: camera, color, matcap, raycast.
// Bind groups: 0 camera; 1 vectors (u_vector, matcap, b_anchors, b_arrows).
// b_anchors holds 3 floats per element (object space); b_arrows 3 floats per arrow, with
// u_vector.copies arrows per element, so arrow i starts at anchor i / copies.
// Each arrow is a quad of 4 vertices pulled by vertex_index, drawn through the shared
// quad index buffer (6 indices per quad): on lavapipe this beats both 6 unindexed vertices
// per arrow and instancing (vertex reuse, and the draw spreads over the raster threads).
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/matcap.wgsl"
#include "snippets/raycast.wgsl"
#include "snippets/slice_planes.wgsl"
#include "snippets/peel.wgsl"
#struct VectorUniforms
@group(1) @binding(0) var<uniform> u_vector: VectorUniforms;
@group(1) @binding(3) var<storage, read> b_anchors: array<f32>;
@group(1) @binding(4) var<storage, read> b_arrows: array<f32>;

// Polyscope's arrow: the head is the last 20% of the length, the shaft 60% of the head's
// radius wide, and short arrows get thinner so the head is never longer than the arrow.
const HEAD_LENGTH: f32 = 0.2;
const SHAFT_WIDTH: f32 = 0.6;

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) view_pos: vec3f,
    @location(1) @interpolate(flat) tail: vec3f,
    @location(2) @interpolate(flat) tip: vec3f,
    @location(3) @interpolate(flat) radius: f32,
};

// x: 0 at the tail end, 1 at the tip end; y: the side.
const QUAD = array<vec2f, 4>(
    vec2f(0.0, -1.0), vec2f(1.0, -1.0), vec2f(0.0, 1.0), vec2f(1.0, 1.0),
);

fn culled() -> VertexOut {
    var out: VertexOut;
    out.clip = vec4f(2.0, 2.0, 2.0, 1.0);  // outside the clip volume
    return out;
}

// Arrow `arrow` in view space: its tail, tip and head radius.
struct Arrow {
    tail: vec3f,
    tip: vec3f,
    radius: f32,
};

fn arrow_of(arrow: u32) -> Arrow {
    let a3 = 3u * (arrow / u_vector.copies);
    let v3 = 3u * arrow;
    let anchor = vec3f(b_anchors[a3], b_anchors[a3 + 1u], b_anchors[a3 + 2u]);
    let vec = vec3f(b_arrows[v3], b_arrows[v3 + 1u], b_arrows[v3 + 2u]);
    let model_view = u_camera.view * u_vector.model;
    let tail = (model_view * vec4f(anchor, 1.0)).xyz;
    let tip = tail + (model_view * vec4f(vec, 0.0)).xyz * u_vector.length_mult;
    return Arrow(tail, tip, min(u_vector.radius, HEAD_LENGTH * length(tip - tail)));
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VertexOut {
    return arrow_vertex(vi / 4u, vi % 4u);
}

// Corner `corner` (0..3, QUAD) of arrow `arrow`'s quad.
fn arrow_vertex(arrow: u32, corner: u32) -> VertexOut {
    let q = QUAD[corner];
    let a = arrow_of(arrow);
    let tail = a.tail;
    let tip = a.tip;
    let r = a.radius;
    // Cut the axis at the near plane, so nothing behind the eye is projected.
    let zc = -near_distance();
    if (!(r > 0.0) || (tail.z > zc && tip.z > zc)) {
        return culled();
    }
    // Slice planes cull whole arrows by their base point, as polyscope does.
    if (slice_discard_view(tail, u_vector.slice_ignore_mask)) {
        return culled();
    }
    var ta = 0.0;
    var tb = 1.0;
    if (tail.z > zc) {
        ta = (zc - tail.z) / (tip.z - tail.z);
    }
    if (tip.z > zc) {
        tb = (zc - tail.z) / (tip.z - tail.z);
    }
    let pa = mix(tail, tip, ta);
    let pb = mix(tail, tip, tb);
    // The quad lies in the view plane z = zq and bounds the images of two spheres of the
    // head radius at the ends: their hull holds the whole arrow.
    let zq = 0.5 * (pa.z + pb.z);
    var ia = pa.xy;
    var ib = pb.xy;
    var reach = r;
    if (u_camera.is_ortho == 0u) {
        ia = pa.xy * (zq / pa.z);
        ib = pb.xy * (zq / pb.z);
        reach = -zq * max(sphere_image_reach(pa, r), sphere_image_reach(pb, r));
    }
    var e = ib - ia;
    let len = length(e);
    e = select(vec2f(1.0, 0.0), e / len, len > 1e-6 * reach);
    let end = select(ia - reach * e, ib + reach * e, q.x > 0.5);
    var out: VertexOut;
    out.view_pos = vec3f(end + q.y * reach * vec2f(-e.y, e.x), zq);
    out.clip = view_to_clip(out.view_pos);
    // At the nearest depth of the two end spheres, which hold the arrow: every depth
    // fs_main writes is at or behind it, so early_depth_test may drop hidden fragments.
    let front = min(max(pa.z, pb.z) + r, zc);
    out.clip.z = clamp(depth_of_view_point(vec3f(0.0, 0.0, front)), 0.0, 1.0) * out.clip.w;
    out.tail = tail;
    out.tip = tip;
    out.radius = r;
    return out;
}

// First hit (t > 0) of the ray o + t d (|d| = 1) with an arrow of head radius r: a
// cylinder of radius SHAFT_WIDTH * r from the tail to the neck, then a cone to the tip.
// Both pieces share the axis, so the split into along- and across-axis parts is done once.
fn ray_arrow(o: vec3f, d: vec3f, tail: vec3f, tip: vec3f, r: f32) -> RayHit {
    var hit = RayHit(RAY_MISS, vec3f(0.0, 0.0, 1.0));
    let len = length(tip - tail);
    let axis = (tip - tail) / len;
    let oa = o - tail;
    let o_ax = dot(oa, axis);
    let d_ax = dot(d, axis);
    let o_perp = oa - o_ax * axis;
    let d_perp = d - d_ax * axis;
    let pp = dot(d_perp, d_perp);
    let op = dot(o_perp, d_perp);
    let oo = dot(o_perp, o_perp);
    // The whole arrow is inside the infinite cylinder of radius r around the axis.
    if (pp * oo - op * op > pp * r * r) {
        return hit;
    }
    let neck = (1.0 - HEAD_LENGTH) * len;
    let rs = SHAFT_WIDTH * r;
    let disc_s = op * op - pp * (oo - rs * rs);
    if (disc_s >= 0.0 && pp > 1e-12) {
        let t = (-op - sqrt(disc_s)) / pp;
        let h = o_ax + d_ax * t;
        if (t > 0.0 && h >= 0.0 && h <= neck) {
            hit = RayHit(t, (o_perp + t * d_perp) / rs);
        }
    }
    // Head: |o_perp + t d_perp| = k (len - h), h = o_ax + t d_ax, for neck <= h <= len.
    let k = r / (len - neck);
    let w0 = k * (len - o_ax);
    let w1 = -k * d_ax;
    let qa = pp - w1 * w1;
    let qb = op - w0 * w1;
    let disc = qb * qb - qa * (oo - w0 * w0);
    if (disc >= 0.0 && abs(qa) > 1e-12) {
        let sq = sqrt(disc);
        for (var i = 0; i < 2; i++) {
            let t = (-qb + f32(2 * i - 1) * sq) / qa;
            let h = o_ax + d_ax * t;
            let w = w0 + w1 * t;
            if (t > 0.0 && t < hit.t && h >= neck && h <= len && w >= 0.0) {
                hit = RayHit(t, normalize((o_perp + t * d_perp) / max(w, 1e-30) + k * axis));
            }
        }
    }
    // Flat backs: the tail cap and the ring under the head, both facing -axis.
    if (abs(d_ax) > 1e-12) {
        let t0 = -o_ax / d_ax;
        let p0 = o_perp + t0 * d_perp;
        if (t0 > 0.0 && t0 < hit.t && dot(p0, p0) <= rs * rs) {
            hit = RayHit(t0, -axis);
        }
        let t1 = (neck - o_ax) / d_ax;
        let p1 = o_perp + t1 * d_perp;
        if (t1 > 0.0 && t1 < hit.t && dot(p1, p1) <= r * r) {
            hit = RayHit(t1, -axis);
        }
    }
    return hit;
}

struct FragmentOut {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
};

// Every depth written is at or behind the rasterized one (see arrow_vertex).
@fragment
#early_depth_test(greater_equal)
fn fs_main(in: VertexOut) -> FragmentOut {
    let out = shade_arrow(in);
    peel_discard(in.clip.xy, out.depth);
    return out;
}

// The lit fragment of `in`'s arrow where its ray hits it (discarded on a miss; not tested
// against a peeled layer).
fn shade_arrow(in: VertexOut) -> FragmentOut {
    let o = view_ray_origin(in.view_pos);
    let d = view_ray_dir(in.view_pos);
    let hit = ray_arrow(o, d, in.tail, in.tip, in.radius);
    if (hit.t >= RAY_MISS) {
        discard;
    }
    let base = srgb_to_linear(u_vector.color.rgb);
    var out: FragmentOut;
    out.color = scene_output(vec4f(light_surface(base, hit.normal), u_vector.alpha));
    out.depth = depth_of_view_point(o + hit.t * d);
    return out;
}
