// gaussian_particles: 3D Gaussians splatted as screen-space ellipses, blended back to front.
// Snippets: camera, srgb, slice_planes.
// Bind groups: 0 camera; 1 u_gauss, b_centers (xyz mean, w opacity), b_covariances (two
//              vec4f a Gaussian: xx xy xz yy, yz zz - -, object space), b_colors (RGB, or
//              SH_BASES x RGB coefficients), b_order (Gaussian ids, farthest first).
// Six vertices a Gaussian (two triangles, no instancing: see point_cloud.wgsl), the k-th
// drawn being Gaussian b_order[k]. Each vertex projects its Gaussian: the view-space
// covariance through the Jacobian of the projection at the center (EWA splatting, as
// gsplat does, including its clamp of the center to 1.3 x the field of view), plus u_gauss.eps2d
// pixels^2 on the diagonal; its quad spans the principal axes out to where the alpha
// min(0.999, opacity exp(-q / 2)) falls to 1/255, so every fragment gsplat would draw is drawn.
// Pixel offsets use y up (NDC's), in the covariance as in the quad: the sign cancels.
#include "snippets/camera.wgsl"
#include "snippets/srgb.wgsl"
#include "snippets/slice_planes.wgsl"
#struct GaussianUniforms
@group(1) @binding(0) var<uniform> u_gauss: GaussianUniforms;
@group(1) @binding(1) var<storage, read> b_centers: array<vec4f>;
@group(1) @binding(2) var<storage, read> b_covariances: array<vec4f>;
@group(1) @binding(3) var<storage, read> b_colors: array<f32>;
@group(1) @binding(4) var<storage, read> b_order: array<u32>;

override SH_BASES: u32 = 0u;  // 0: b_colors holds RGB; 1, 4, 9, 16: SH degree 0-3
override ORTHO: bool = false;

const MIN_ALPHA: f32 = 1.0 / 255.0;
const MAX_ALPHA: f32 = 0.999;

const QUAD_CORNERS = array<vec2f, 6>(
    vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0),
    vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, 1.0),
);

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) offset: vec2f,  // pixels from the projected center (y up)
    @location(1) @interpolate(flat) conic: vec3f,  // inverse 2D covariance: xx, xy, yy
    @location(2) @interpolate(flat) color: vec4f,  // linear RGB, opacity
    @location(3) @interpolate(flat) center: vec3f,  // view space (slice planes)
};

// Real spherical harmonics of degree <= 3 at unit direction d, in the order and with the
// signs of 3D Gaussian splatting's coefficients (gsplat's), times their coefficients.
fn sh_color(g: u32, d: vec3f) -> vec3f {
    var basis: array<f32, 16>;
    basis[0] = 0.28209479177387814;
    if (SH_BASES > 1u) {
        let c1 = 0.4886025119029199;
        basis[1] = -c1 * d.y;
        basis[2] = c1 * d.z;
        basis[3] = -c1 * d.x;
    }
    if (SH_BASES > 4u) {
        let xx = d.x * d.x;
        let yy = d.y * d.y;
        let zz = d.z * d.z;
        basis[4] = 1.0925484305920792 * d.x * d.y;
        basis[5] = -1.0925484305920792 * d.y * d.z;
        basis[6] = 0.31539156525252005 * (3.0 * zz - 1.0);
        basis[7] = -1.0925484305920792 * d.x * d.z;
        basis[8] = 0.5462742152960396 * (xx - yy);
    }
    if (SH_BASES > 9u) {
        let xx = d.x * d.x;
        let yy = d.y * d.y;
        let zz = d.z * d.z;
        basis[9] = -0.5900435899266435 * d.y * (3.0 * xx - yy);
        basis[10] = 2.890611442640554 * d.x * d.y * d.z;
        basis[11] = -0.4570457994644658 * d.y * (5.0 * zz - 1.0);
        basis[12] = 0.3731763325901154 * d.z * (5.0 * zz - 3.0);
        basis[13] = -0.4570457994644658 * d.x * (5.0 * zz - 1.0);
        basis[14] = 1.445305721320277 * d.z * (xx - yy);
        basis[15] = -0.5900435899266435 * d.x * (xx - 3.0 * yy);
    }
    var rgb = vec3f(0.5);
    let first = 3u * SH_BASES * g;
    for (var k = 0u; k < SH_BASES; k += 1u) {
        let c = first + 3u * k;
        rgb += basis[k] * vec3f(b_colors[c], b_colors[c + 1u], b_colors[c + 2u]);
    }
    return rgb;
}

fn gaussian_color(g: u32, mean: vec3f) -> vec3f {
    if (SH_BASES == 0u) {
        return vec3f(b_colors[3u * g], b_colors[3u * g + 1u], b_colors[3u * g + 2u]);
    }
    // gsplat's view direction: from the eye to the mean (object space here).
    let to_mean = mean - u_gauss.camera_object.xyz;
    let len = length(to_mean);
    return sh_color(g, select(vec3f(0.0, 0.0, 1.0), to_mean / len, len > 0.0));
}

fn hidden() -> VertexOut {
    var out: VertexOut;
    out.clip = vec4f(0.0, 0.0, 2.0, 1.0);  // behind the far plane: clipped
    return out;
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let slot = vertex / 6u;
    let g = b_order[slot];
    let corner = QUAD_CORNERS[vertex - 6u * slot];
    let c = b_centers[g];
    let t = (u_camera.view * (u_gauss.model * vec4f(c.xyz, 1.0))).xyz;
    let depth = -t.z;
    var opacity = min(c.w * u_gauss.alpha, 1.0);
    if (!ORTHO && (depth <= u_gauss.near_plane || depth >= u_gauss.far_plane)) {
        return hidden();
    }
    // View-space covariance: A S A^T with A the linear part of view * model.
    let a = mat3x3f(u_camera.view[0].xyz, u_camera.view[1].xyz, u_camera.view[2].xyz) *
        mat3x3f(u_gauss.model[0].xyz, u_gauss.model[1].xyz, u_gauss.model[2].xyz);
    let p = b_covariances[2u * g];
    let q = b_covariances[2u * g + 1u];
    let sigma = mat3x3f(vec3f(p.x, p.y, p.z), vec3f(p.y, p.w, q.x), vec3f(p.z, q.x, q.y));
    let sigma_view = a * sigma * transpose(a);
    // Pixels per NDC unit; the Jacobian's rows, pixels per view-space unit.
    let fx = u_camera.proj[0][0] * 0.5 * u_camera.viewport.x;
    let fy = u_camera.proj[1][1] * 0.5 * u_camera.viewport.y;
    var jx = vec3f(fx, 0.0, 0.0);
    var jy = vec3f(0.0, fy, 0.0);
    if (!ORTHO) {
        let lim = 1.3 / vec2f(u_camera.proj[0][0], u_camera.proj[1][1]);
        let txy = clamp(t.xy / depth, -lim, lim);
        jx = vec3f(fx / depth, 0.0, fx * txy.x / depth);
        jy = vec3f(0.0, fy / depth, fy * txy.y / depth);
    }
    let sx = sigma_view * jx;
    let sy = sigma_view * jy;
    let cxx = dot(jx, sx);
    let cxy = dot(jx, sy);
    let cyy = dot(jy, sy);
    let det_raw = cxx * cyy - cxy * cxy;
    let dxx = cxx + u_gauss.eps2d;
    let dyy = cyy + u_gauss.eps2d;
    let det = dxx * dyy - cxy * cxy;
    if (!(det > 0.0)) {
        return hidden();
    }
    if (u_gauss.antialiased != 0u) {
        opacity *= sqrt(max(det_raw / det, 0.0));
    }
    if (opacity * MAX_ALPHA < MIN_ALPHA) {
        return hidden();
    }
    // Principal axes of the dilated covariance.
    let mid = 0.5 * (dxx + dyy);
    let disc = sqrt(max(mid * mid - det, 0.0));
    let l1 = mid + disc;
    let l2 = max(mid - disc, 1e-12);
    if (u_gauss.radius_clip > 0.0 && ceil(3.0 * sqrt(l1)) <= u_gauss.radius_clip) {
        return hidden();
    }
    var axis = vec2f(1.0, 0.0);
    if (abs(cxy) > 1e-12 * l1) {
        axis = normalize(vec2f(cxy, l1 - dxx));
    } else if (dyy > dxx) {
        axis = vec2f(0.0, 1.0);
    }
    // Out to where alpha falls to MIN_ALPHA: q = 2 ln(min(opacity, MAX) / MIN_ALPHA).
    let reach = sqrt(2.0 * log(min(opacity, MAX_ALPHA) / MIN_ALPHA));
    let offset = corner.x * reach * sqrt(l1) * axis +
        corner.y * reach * sqrt(l2) * vec2f(-axis.y, axis.x);
    var out: VertexOut;
    let center_clip = view_to_clip(t);
    out.clip = vec4f(center_clip.xy + offset * 2.0 * u_camera.viewport.zw * center_clip.w,
                     center_clip.zw);
    out.offset = offset;
    out.conic = vec3f(dyy, -cxy, dxx) / det;
    let rgb = clamp(gaussian_color(g, c.xyz), vec3f(0.0), vec3f(1.0));
    out.color = vec4f(srgb_to_linear(rgb), opacity);
    out.center = t;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    let d = in.offset;
    let power = 0.5 * (in.conic.x * d.x * d.x + in.conic.z * d.y * d.y) +
        in.conic.y * d.x * d.y;
    let alpha = min(MAX_ALPHA, in.color.a * exp(-power));
    if (alpha < MIN_ALPHA || slice_discard_view(in.center, u_gauss.slice_ignore_mask)) {
        discard;
    }
    return scene_output(vec4f(in.color.rgb, alpha));
}
