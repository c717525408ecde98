// volume_grid: the cells of a regular grid drawn as cubes ("gridcube"), generated here from
// the grid's dims by vertex pulling (no mesh on the CPU). Two layouts (override SIDES):
//   true  the outer boundary only, one quad per side of the grid (6); the fragment finds
//         the cell it lies on (full-size cubes: only the boundary can be seen);
//   false every face of every cell, each cube shrunk about its center (cube_size_factor > 0).
// Node scalars interpolate trilinearly across each face, cell scalars stay flat.
// Snippets: camera, color, matcap, quantity, pick, slice_planes (cut per fragment).
// Bind groups: 0 camera (+ slice planes); 1 structure (u_structure, matcap, b_grid); 2 quantity.
// b_grid (f32): [nx, ny, nz, 0, low.xyz, shrink, high.xyz, 0] with n* the NODE counts.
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
// The layout (see the top): whole sides, or shrunk cubes.
override SIDES: bool = true;
// edge_width > 0: a constant, since lavapipe runs both sides of a branch on a uniform,
// and the lines' second lighting cost every cube fragment without them.
override WIREFRAME: bool = true;

struct VertexOut {
    @builtin(position) clip: vec4f,
    @location(0) view_pos: vec3f,
    @location(1) normal: vec3f,
    // SIDES: the position in the grid in cells, [0, cell dims], and on the side in
    // cells; else the position in the cell, [0, 1]^3, and on the face, [0, 1]^2.
    @location(2) local: vec3f,
    @location(3) face_uv: vec2f,
    @location(4) @interpolate(flat) cell: u32,  // SIDES: the side's axis
};

// Where a fragment lies: its cell, the position in the cell and on the cell's face.
struct CellPoint {
    cell: u32,
    local: vec3f,
    face_uv: vec2f,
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
    var axis: u32;
    var side: u32;
    var cell3 = vec3u(0u);
    if (SIDES) {
        axis = quad / 2u;  // sides x-, x+, y-, y+, z-, z+
        side = quad % 2u;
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
    var p: vec3f;
    if (SIDES) {
        p = low + local * (high - low);
        local *= vec3f(cd);  // in cells
        u = vec2f(local[ax.x], local[ax.y]);
    } else {
        let spacing = (high - low) / vec3f(cd);
        let center = low + (vec3f(cell3) + vec3f(0.5)) * spacing;
        p = center + (local - vec3f(0.5)) * spacing * (1.0 - b_grid[7]);
    }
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
    out.cell = select(cell3.x + cd.x * (cell3.y + cd.y * cell3.z), axis, SIDES);
    return out;
}

fn cell_point(in: VertexOut) -> CellPoint {
    if (!SIDES) {
        return CellPoint(in.cell, clamp(in.local, vec3f(0.0), vec3f(1.0)), in.face_uv);
    }
    let cd = cell_dims();
    let c = min(vec3u(max(floor(in.local), vec3f(0.0))), cd - vec3u(1u));
    let t = clamp(in.local - vec3f(c), vec3f(0.0), vec3f(1.0));
    let ax = face_axes(in.cell);
    return CellPoint(c.x + cd.x * (c.y + cd.y * c.z), t, vec2f(t[ax.x], t[ax.y]));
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

fn frag_value(at: CellPoint) -> f32 {
    if (QUANTITY_KIND != 1u) {
        return 0.0;
    }
    if (QUANTITY_LOCATION == 1u) {
        return scalar_value(at.cell);
    }
    return node_value(at.cell, at.local);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4f {
    if (slice_discard_view(in.view_pos, u_structure.slice_ignore_mask)) {
        discard;
    }
    peel_discard(in.clip.xy, in.clip.z);
    let at = cell_point(in);
    let value = frag_value(at);
    // Derivatives in uniform control flow (the branches below depend on overrides only);
    // SIDES: of the side's coordinates in cells, which run on across the cells.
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
        let px = min(at.face_uv, vec2f(1.0) - at.face_uv) / uv_width;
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
    return pick_out(cell_point(in).cell, 0u, in.view_pos);
}
