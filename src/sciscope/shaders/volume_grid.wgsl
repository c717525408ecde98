// volume_grid: the cells of a regular grid drawn as cubes ("gridcube"), generated here from
// the grid's dims by vertex pulling (no mesh on the CPU). Two layouts (u32 mode word):
//   0 the outer boundary only: one quad per boundary cell face, 6 sides of the grid;
//   1 every face of every cell, each cube shrunk about its center (cube_size_factor > 0).
// Node scalars interpolate trilinearly across each face, cell scalars stay flat.
// Snippets: camera, color, matcap, quantity, pick, slice_planes (cut per fragment).
// Bind groups: 0 camera (+ slice planes); 1 structure (u_structure, matcap, b_grid); 2 quantity.
// b_grid (f32): [nx, ny, nz, mode, low.xyz, shrink, high.xyz, 0] with n* the NODE counts.
#include "snippets/camera.wgsl"
#include "snippets/color.wgsl"
#include "snippets/matcap.wgsl"
#include "snippets/quantity.wgsl"
#include "snippets/pick.wgsl"
#include "snippets/slice_planes.wgsl"
#include "snippets/peel.wgsl"
#struct StructureUniforms
@group(1) @binding(0) var<uniform> u_structure: StructureUniforms;
@group(1) @binding(3) var<storage, read> b_grid: array<f32>;

// Where the quantity lives: 0 nodes, 1 cells.
override QUANTITY_LOCATION: u32 = 0u;
// edge_width > 0: a constant, since lavapipe runs both sides of a branch on a uniform,
// and the lines' second lighting cost every cube fragment without them.
override WIREFRAME: bool = true;

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) view_pos: vec3f,
    @location(1) normal: vec3f,
    @location(2) local: vec3f,  // position in the cell, [0, 1]^3
    @location(3) face_uv: vec2f,  // position on the face quad, [0, 1]^2
    @location(4) @interpolate(flat) cell: u32,
};

fn cell_dims() -> vec3u {
    return vec3u(u32(b_grid[0]), u32(b_grid[1]), u32(b_grid[2])) - vec3u(1u);
}

// The two in-face axes of a face whose normal is along `axis`.
fn face_axes(axis: u32) -> vec2u {
    return vec2u((axis + 1u) % 3u, (axis + 2u) % 3u);
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VertexOut {
    let cd = cell_dims();
    let quad = vi / 6u;
    let corner_of_quad = array<vec2f, 6>(vec2f(0.0, 0.0), vec2f(1.0, 0.0), vec2f(1.0, 1.0),
                                         vec2f(0.0, 0.0), vec2f(1.0, 1.0), vec2f(0.0, 1.0));
    let uv = corner_of_quad[vi % 6u];
    var axis = 0u;
    var side = 0u;
    var cell3 = vec3u(0u);
    if (u32(b_grid[3]) == 0u) {
        // Boundary quads: side pairs x-, x+, y-, y+, z-, z+, each (cells_b x cells_c).
        var rest = quad;
        for (var a = 0u; a < 3u; a++) {
            let ax = face_axes(a);
            let per_side = cd[ax.x] * cd[ax.y];
            if (rest < 2u * per_side || a == 2u) {
                axis = a;
                side = rest / per_side;
                let k = rest % per_side;
                cell3[ax.x] = k % cd[ax.x];
                cell3[ax.y] = k / cd[ax.x];
                cell3[a] = side * (cd[a] - 1u);
                break;
            }
            rest -= 2u * per_side;
        }
    } else {
        let c = quad / 6u;
        let face = quad % 6u;
        axis = face / 2u;
        side = face % 2u;
        cell3 = vec3u(c % cd.x, (c / cd.x) % cd.y, c / (cd.x * cd.y));
    }
    let ax = face_axes(axis);
    var local = vec3f(0.0);
    local[axis] = f32(side);
    // Keep the winding outward-facing for either side (culling is off; for consistency).
    var u = uv;
    if (side == 0u) {
        u = uv.yx;
    }
    local[ax.x] = u.x;
    local[ax.y] = u.y;
    let low = vec3f(b_grid[4], b_grid[5], b_grid[6]);
    let high = vec3f(b_grid[8], b_grid[9], b_grid[10]);
    let spacing = (high - low) / vec3f(cd);
    let scale = 1.0 - b_grid[7];
    let center = low + (vec3f(cell3) + vec3f(0.5)) * spacing;
    let p = center + (local - vec3f(0.5)) * spacing * scale;
    var n_obj = vec3f(0.0);
    n_obj[axis] = select(-1.0, 1.0, side == 1u);
    let world = u_structure.model * vec4f(p, 1.0);
    let view_pos = (u_camera.view * world).xyz;
    let n_world = (u_structure.normal_model * vec4f(n_obj, 0.0)).xyz;
    var out: VertexOut;
    out.clip = view_to_clip(view_pos);
    out.view_pos = view_pos;
    out.normal = (u_camera.view * vec4f(n_world, 0.0)).xyz;
    out.local = local;
    out.face_uv = u;
    out.cell = cell3.x + cd.x * (cell3.y + cd.y * cell3.z);
    return out;
}

// Trilinear interpolation of the 8 node values of a cell at `t` in [0, 1]^3.
fn node_value(cell: u32, t: vec3f) -> f32 {
    let cd = cell_dims();
    let nd = cd + vec3u(1u);
    let c = vec3u(cell % cd.x, (cell / cd.x) % cd.y, cell / (cd.x * cd.y));
    let base = c.x + nd.x * (c.y + nd.y * c.z);
    let dy = nd.x;
    let dz = nd.x * nd.y;
    let v000 = scalar_value(base);
    let v100 = scalar_value(base + 1u);
    let v010 = scalar_value(base + dy);
    let v110 = scalar_value(base + dy + 1u);
    let v001 = scalar_value(base + dz);
    let v101 = scalar_value(base + dz + 1u);
    let v011 = scalar_value(base + dz + dy);
    let v111 = scalar_value(base + dz + dy + 1u);
    let x0 = mix(mix(v000, v100, t.x), mix(v010, v110, t.x), t.y);
    let x1 = mix(mix(v001, v101, t.x), mix(v011, v111, t.x), t.y);
    return mix(x0, x1, t.z);
}

fn frag_value(in: VertexOut) -> f32 {
    if (QUANTITY_KIND != 1u) {
        return 0.0;
    }
    if (QUANTITY_LOCATION == 1u) {
        return scalar_value(in.cell);
    }
    return node_value(in.cell, clamp(in.local, vec3f(0.0), vec3f(1.0)));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    if (slice_discard_view(in.view_pos, u_structure.slice_ignore_mask)) {
        discard;
    }
    peel_discard(in.clip.xy, in.clip.z);
    let value = frag_value(in);
    // Derivatives in uniform control flow (the branches below depend on overrides only).
    let value_width = fwidth(value);
    let uv_width = max(fwidth(in.face_uv), vec2f(1e-6));
    var n = normalize(in.normal);
    if (faces_away(n, in.view_pos)) {
        n = -n;  // seen from inside (a camera within the grid)
    }
    var color = vec4f(srgb_to_linear(u_structure.color.rgb), 1.0);
    if (QUANTITY_KIND == 1u) {
        var w = value_width;
        if (QUANTITY_LOCATION == 1u) {
            w = 0.0;
        }
        color = scalar_color(value, w);
    }
    var rgb = light_surface(color.rgb, n);
    let width = u_structure.edge_width;
    if (WIREFRAME && width > 0.0) {
        let px = min(in.face_uv, vec2f(1.0) - in.face_uv) / uv_width;
        let d = min(px.x, px.y);
        let wire = 1.0 - smoothstep(width * 0.5 - 0.5, width * 0.5 + 0.5, d);
        rgb = mix(rgb, light_surface(srgb_to_linear(u_structure.edge_color.rgb), n), wire);
    }
    return scene_output(vec4f(rgb, color.a * u_structure.alpha));
}

// Pick variant: the cell hit (sub-element unused).
@fragment
fn fs_pick(in: VertexOut) -> PickOut {
    if (slice_discard_view(in.view_pos, u_structure.slice_ignore_mask)) {
        discard;
    }
    return pick_out(in.cell, 0u, in.view_pos);
}
