// parameterization: patterns drawn from UV coordinates, evaluated per fragment.
// Uses the quantity snippet's u_quantity, b_qvalues (island labels after the UVs) and
// t_cmap, and the color snippet. Bindings: none of its own.
// Styles: 0 checker, 1 grid, 2 local_check, 3 local_rad, 4 checker_islands. Colors are
// mixed in their sRGB encoding, as polyscope does, so the same options give the same
// pixels.
// Override PARAM_STYLE (meshes set it, render/surface_mesh.py): the style drawn, the
// others' code left out (lavapipe runs every side of a branch on a uniform: the five
// styles cost a checkered fragment all their work); its default, which point clouds
// keep, leaves the choice to u_quantity.param_style.
override PARAM_STYLE: u32 = 255u;

fn param_style() -> u32 {
    if (PARAM_STYLE == 255u) {
        return u_quantity.param_style;
    }
    return PARAM_STYLE;
}

// +1 on [0, 1), -1 on [1, 2) (period 2), with each jump blurred over one pixel.
// x_width: fwidth(x), taken by the caller in uniform control flow.
fn aa_square_wave(x: f32, x_width: f32) -> f32 {
    let sgn = select(-1.0, 1.0, x - 2.0 * floor(x * 0.5) < 1.0);
    let dist_px = abs(fract(x + 0.5) - 0.5) / max(x_width, 1e-8);
    return sgn * clamp(2.0 * dist_px, 0.0, 1.0);
}

// 0 in cells whose integer coordinates sum to an odd number, 1 in the others (the cell
// at the origin included), blended over a pixel at cell edges.
fn checker_weight(cell: vec2f, cell_width: vec2f) -> f32 {
    let v = aa_square_wave(cell.x, cell_width.x) * aa_square_wave(cell.y, cell_width.y);
    return 0.5 + 0.5 * v;
}

// Coverage of a pixel by lines at the integers of x (box filter; at least 1 px wide).
fn grid_line_coverage(x: f32, x_width: f32, line_width: f32) -> f32 {
    let w = max(x_width, 1e-8);
    let d = abs(fract(x + 0.5) - 0.5) / w;
    let half_line = max(0.5 * line_width / w, 0.5);
    return clamp(min(d + 0.5, half_line) - max(d - 0.5, -half_line), 0.0, 1.0);
}

// sRGB color of the angle of uv around the origin, through the colormap.
fn angular_color(uv: vec2f) -> vec3f {
    let tau = 6.283185307179586;
    let angle = atan2(uv.y, uv.x) / tau + 0.5;
    let t = fract(angle + u_quantity.angle_shift / tau);
    return linear_to_srgb(textureSampleLevel(t_cmap, smp_cmap, vec2f(t, 0.5), 0.0).rgb);
}

// Linear RGBA of the pattern at uv. uv_width: fwidth(uv); radius_width: fwidth(length(uv))
// (read by style 3 only), both taken in uniform control flow. face: the polygon, for
// island labels (style 4).
fn param_color(uv: vec2f, uv_width: vec2f, radius_width: f32, face: u32) -> vec4f {
    let size = u_quantity.checker_size;
    let cell = uv / size;
    let cell_width = uv_width / size;
    let color_a = u_quantity.param_color_a.rgb;
    let color_b = u_quantity.param_color_b.rgb;
    let dark = u_quantity.alt_darkness;
    let style = param_style();
    var srgb: vec3f;
    if (style == 1u) {
        let lw = u_quantity.grid_line_width;
        let line = max(grid_line_coverage(cell.x, cell_width.x, lw),
                       grid_line_coverage(cell.y, cell_width.y, lw));
        srgb = mix(color_b, color_a, line);
    } else if (style == 2u) {
        let base = angular_color(uv);
        srgb = mix(base, base * dark, checker_weight(cell, cell_width));
    } else if (style == 3u) {
        let base = angular_color(uv);
        let r = length(uv) / size;
        // Rings: light for r in [0, 1), dark in [1, 2)...; no jump at the center itself.
        let wave = select(aa_square_wave(r, radius_width / size), 1.0, r < 0.5);
        srgb = mix(base, base * dark, 0.5 - 0.5 * wave);
    } else if (style == 4u) {
        let label = bitcast<i32>(b_qvalues[u_quantity.label_offset + face]);
        let n = textureDimensions(t_cmap).x;
        let t = distinct_real(label);
        let lut = textureLoad(t_cmap, vec2u(min(u32(t * f32(n)), n - 1u), 0u), 0).rgb;
        // Brightened a little so the dark cells stay readable, as polyscope does.
        let base = min(1.2 * linear_to_srgb(lut), vec3f(1.0));
        srgb = mix(base, base * dark, checker_weight(cell, cell_width));
    } else {
        srgb = mix(color_a, color_b, checker_weight(cell, cell_width));
    }
    return vec4f(srgb_to_linear(srgb), 1.0);
}
