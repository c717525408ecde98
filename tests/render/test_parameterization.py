"""Parameterizations and texture-mapped quantities on the real renderer, checked per pixel.

Every view is orthographic and straight on: with ``set_length_scale(L)`` the window's
half height is 2 L tan(22.5 deg) world units, so world x maps to pixel columns exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.colormaps import colormap_table

from .pixels import alpha_mask, linear_of_srgb, save_on_failure, srgb_u8_of_linear

pytestmark = pytest.mark.render

RED, BLUE = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)
# A unit square centered at the origin; UV = position + 0.5 spans [0, 1]^2.
UNIT_V = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]], float)
UNIT_F = np.array([[0, 1, 2], [0, 2, 3]])
UNIT_UV = UNIT_V[:, :2] + 0.5


def _front_view(length_scale: float) -> float:
    """Orthographic front view; returns pixels per world unit."""
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(length_scale)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    height = ps.get_window_size()[1]
    return height / 2 / (2 * length_scale * math.tan(math.radians(22.5)))


def _pixel_xy(row: int, col: int, px: float) -> tuple[float, float]:
    """World (x, y) at the center of a pixel."""
    w, h = ps.get_window_size()
    return (col + 0.5 - w / 2) / px, (h / 2 - row - 0.5) / px


def _col(x: float, px: float) -> int:
    return int(math.floor(ps.get_window_size()[0] / 2 + x * px))


def _row(y: float, px: float) -> int:
    return int(math.floor(ps.get_window_size()[1] / 2 - y * px))


def _cmap_u8(name: str, t: float) -> np.ndarray:
    """A linearly filtered lookup in an sRGB colormap texture, as the GPU does it."""
    table = colormap_table(name)[:, :3]
    pos = min(max(t * table.shape[0] - 0.5, 0.0), table.shape[0] - 1.0)
    lo = int(math.floor(pos))
    hi = min(lo + 1, table.shape[0] - 1)
    w = pos - lo
    return srgb_u8_of_linear((1 - w) * linear_of_srgb(table[lo]) + w * linear_of_srgb(table[hi]))


def _unit_square(**options) -> ps.SurfaceMesh:
    return ps.register_surface_mesh("sq", UNIT_V, UNIT_F, material="flat", **options)


# --- checker, grid ------------------------------------------------------------------------


def test_corner_checker_stays_sharp_across_a_uv_seam(offscreen_128, artifacts_dir):
    """Two quads share the edge x = 0 with UVs that jump there by 3.5 cells."""
    V = np.array([[-1, -0.5, 0], [0, -0.5, 0], [1, -0.5, 0],
                  [-1, 0.5, 0], [0, 0.5, 0], [1, 0.5, 0]], float)
    F = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
    mesh = ps.register_surface_mesh("sq", V, F, material="flat")
    corners = V[F.reshape(-1)]
    shift = np.where(np.repeat([0, 1], 4), 0.25, 0.55)  # u at the seam: 0.55 left, 0.25 right
    uv = np.stack([corners[:, 0] * 0.5 + shift, corners[:, 1] * 0.5 + 0.05], axis=1)
    mesh.add_parameterization_quantity("uv", uv, defined_on="corners", enabled=True,
                                       checker_size=0.1, checker_colors=(RED, BLUE))
    px = _front_view(2.0)
    img = ps.screenshot_to_buffer()
    row = img[_row(0.0, px), :, :3].astype(int)
    seam = _col(0.0, px)  # first column right of the seam
    try:
        # Left: cell (5, 0), odd -> first color; right: cell (2, 0), even -> second color.
        # The nearest cell edges lie 0.05 UV = 3.9 px from the seam on both sides.
        np.testing.assert_array_equal(row[seam - 3:seam], [[255, 0, 0]] * 3)
        np.testing.assert_array_equal(row[seam:seam + 3], [[0, 0, 255]] * 3)
    except AssertionError:
        save_on_failure(img, artifacts_dir, "param_seam")
        raise


def test_checker_cell_width_matches_checker_size(offscreen_256):
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_UV, enabled=True, checker_size=0.125,
                                       checker_colors=(RED, BLUE))
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer()
    row = img[_row(0.0625, px), :, :3].astype(int)  # a row through the middle of cells
    red = (row[:, 0] > 128) & (row[:, 2] < 128)
    blue = (row[:, 2] > 128) & (row[:, 0] < 128)
    inside = np.nonzero(red | blue)[0]
    cls = red[inside[0]:inside[-1] + 1].astype(int)
    edges = np.nonzero(np.diff(cls))[0]
    assert len(edges) == 7  # 8 cells across
    np.testing.assert_allclose(np.diff(edges), 0.125 * px, atol=1.0)
    # The cell at UV (0, 0) (bottom left) has the second color, as in polyscope.
    bl = img[_row(-0.5 + 0.0625, px), _col(-0.5 + 0.0625, px), :3]
    np.testing.assert_array_equal(bl, [0, 0, 255])


def test_grid_lines_at_multiples_of_the_spacing(offscreen_256):
    mesh = _unit_square()
    mesh.add_parameterization_quantity(
        "uv", UNIT_UV, enabled=True, viz_style="grid", checker_size=0.25,
        grid_colors=((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),
    )
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(int)
    r = _row(-0.125, px)  # v = 0.375, mid-cell
    for u in (0.25, 0.5, 0.75):
        c = _col(u - 0.5, px)
        assert min(img[r, c - 1, 0], img[r, c, 0]) < 60, u
    for u in (0.125, 0.375, 0.625, 0.875):
        np.testing.assert_array_equal(img[r, _col(u - 0.5, px), :3], [255, 255, 255])
    # The lines are thin (5% of a 39 px cell): background 4 px from a line.
    assert img[r, _col(0.0, px) + 4, 0] == 255 and img[r, _col(0.0, px) - 5, 0] == 255


def test_world_coords_scale_the_checker_with_the_length_scale(offscreen_128):
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_UV, enabled=True, checker_size=0.1)
    _front_view(2.0)
    unit = ps.screenshot_to_buffer()
    mesh.add_parameterization_quantity("uv", UNIT_UV, coords_type="world", enabled=True,
                                       checker_size=0.05)
    world = ps.screenshot_to_buffer()
    np.testing.assert_array_equal(unit, world)
    # And differs from 'unit' coordinates with the same size.
    mesh.add_parameterization_quantity("uv", UNIT_UV, enabled=True, checker_size=0.05)
    assert not np.array_equal(ps.screenshot_to_buffer(), world)


# --- local styles and islands ---------------------------------------------------------------


def test_checker_islands_color_each_island(offscreen_128):
    mesh = _unit_square()
    mesh.add_parameterization_quantity(
        "uv", UNIT_UV, enabled=True, viz_style="checker_islands", island_labels=[0, 1],
        cmap="viridis", alt_darkness=1.0,
    )
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(int)
    table = np.round(colormap_table("viridis")[:, :3] * 255)
    # Label 0 -> colormap at 0, label 1 -> at 0.5 (van der Corput), brightened 1.2x.
    for (x, y), index in (((0.3, -0.3), 0), ((-0.3, 0.3), 128)):
        expect = np.minimum(np.round(1.2 * table[index]), 255)
        np.testing.assert_allclose(img[_row(y, px), _col(x, px), :3], expect, atol=2)


def test_checker_islands_darken_alternate_cells(offscreen_128):
    mesh = _unit_square()
    mesh.add_parameterization_quantity(
        "uv", UNIT_UV, enabled=True, viz_style="checker_islands", island_labels=[0, 0],
        cmap="viridis", checker_size=0.25, alt_darkness=0.5,
    )
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(int)
    base = np.minimum(np.round(1.2 * np.round(colormap_table("viridis")[0, :3] * 255)), 255)
    light = img[_row(-0.5 + 0.125, px), _col(-0.5 + 0.375, px), :3]  # cell (1, 0)
    dark = img[_row(-0.5 + 0.125, px), _col(-0.5 + 0.125, px), :3]  # cell (0, 0)
    np.testing.assert_allclose(light, base, atol=2)
    np.testing.assert_allclose(dark, np.round(base * 0.5), atol=2)


STYLE_CYCLE = ["checker", "grid", "local_check", "local_rad", "checker_islands", "checker"]


def _styled_square(style: str):
    mesh = _unit_square()
    q = mesh.add_parameterization_quantity("uv", UNIT_V[:, :2], enabled=True, viz_style=style,
                                           island_labels=[0, 1], checker_size=0.2)
    _front_view(1.0)
    return q


@pytest.mark.parametrize("step", range(len(STYLE_CYCLE) - 1))
def test_a_style_changed_after_a_frame_draws_that_style(offscreen_128, step):
    """Each style is compiled into the mesh's pipelines: a change after a frame draws the
    picture of the style set from the start."""
    old, new = STYLE_CYCLE[step], STYLE_CYCLE[step + 1]
    _styled_square(new)
    expected = ps.screenshot_to_buffer()
    ps.remove_all_structures()
    q = _styled_square(old)
    before = ps.screenshot_to_buffer()
    q.set_viz_style(new)
    after = ps.screenshot_to_buffer()
    assert np.abs(expected.astype(int) - before).max() > 40  # the styles differ
    np.testing.assert_array_equal(after, expected)


@pytest.mark.parametrize("style", ["local_check", "local_rad"])
def test_local_styles_color_by_angle(offscreen_256, style):
    """Centered UVs: the colormap runs with the angle around (0, 0), starting at -x."""
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_V[:, :2], enabled=True, viz_style=style,
                                       cmap="viridis", checker_size=0.6, alt_darkness=1.0)
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(int)
    for x, y in ((0.3, 0.05), (0.05, 0.3), (-0.3, -0.2), (0.2, -0.35)):
        r, c = _row(y, px), _col(x, px)
        xc, yc = _pixel_xy(r, c, px)
        t = math.atan2(yc, xc) / (2 * math.pi) + 0.5
        np.testing.assert_allclose(img[r, c, :3], _cmap_u8("viridis", t), atol=3)


def test_local_rad_darkens_alternate_rings(offscreen_256):
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_V[:, :2], enabled=True,
                                       viz_style="local_rad", cmap="viridis",
                                       checker_size=0.15, alt_darkness=0.5)
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(float)
    # Along the ray at angle 45 deg: r = 0.075 is light, 0.225 dark, 0.375 light again.
    d = 1 / math.sqrt(2)
    light = img[_row(0.075 * d, px), _col(0.075 * d, px), :3]
    dark = img[_row(0.225 * d, px), _col(0.225 * d, px), :3]
    light2 = img[_row(0.375 * d, px), _col(0.375 * d, px), :3]
    np.testing.assert_allclose(dark, light * 0.5, atol=3)
    np.testing.assert_allclose(light2, light, atol=3)


# --- texture-mapped quantities ---------------------------------------------------------------

CORNER_IMAGE = np.array([[[1, 0, 0], [0, 1, 0]], [[0, 0, 1], [1, 1, 1]]], float)


@pytest.mark.parametrize("origin", ["upper_left", "lower_left"])
def test_texture_color_corners_follow_image_origin(offscreen_128, origin):
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_UV)
    mesh.add_color_quantity("img", CORNER_IMAGE, defined_on="texture", param_name="uv",
                            image_origin=origin, enabled=True)
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer()
    top, bottom = (0, 1) if origin == "upper_left" else (1, 0)
    quadrants = {(-0.25, 0.25): CORNER_IMAGE[top, 0], (0.25, 0.25): CORNER_IMAGE[top, 1],
                 (-0.25, -0.25): CORNER_IMAGE[bottom, 0],
                 (0.25, -0.25): CORNER_IMAGE[bottom, 1]}
    for (x, y), color in quadrants.items():
        np.testing.assert_array_equal(img[_row(y, px), _col(x, px), :3], color * 255)


def test_texture_color_through_corner_uvs_and_uint8(offscreen_128):
    mesh = _unit_square()
    # Corner UVs mirrored in u: the image appears flipped left-right.
    uv = UNIT_UV[UNIT_F.reshape(-1)] * [-1, 1] + [1, 0]
    mesh.add_parameterization_quantity("uv", uv, defined_on="corners")
    mesh.add_color_quantity("img", (CORNER_IMAGE * 255).astype(np.uint8), defined_on="texture",
                            param_name="uv", enabled=True)
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer()
    np.testing.assert_array_equal(img[_row(0.25, px), _col(-0.25, px), :3], [0, 255, 0])
    np.testing.assert_array_equal(img[_row(-0.25, px), _col(0.25, px), :3], [0, 0, 255])


def test_texture_scalar_through_the_colormap(offscreen_128):
    mesh = _unit_square(color=(0.0, 1.0, 0.0))
    mesh.add_parameterization_quantity("uv", UNIT_UV)
    image = np.array([[0.0, 1.0], [np.nan, 0.5]])
    q = mesh.add_scalar_quantity("s", image, defined_on="texture", param_name="uv",
                                 filter_mode="nearest", enabled=True)
    q.set_missing_color((1.0, 0.0, 1.0))
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(int)
    table = np.round(colormap_table("viridis")[:, :3] * 255)
    at = {name: img[_row(y, px), _col(x, px), :3] for name, (x, y) in
          {"tl": (-0.25, 0.25), "tr": (0.25, 0.25), "bl": (-0.25, -0.25),
           "br": (0.25, -0.25)}.items()}
    np.testing.assert_allclose(at["tl"], table[0], atol=1)
    np.testing.assert_allclose(at["tr"], table[255], atol=1)
    np.testing.assert_array_equal(at["bl"], [255, 0, 255])
    np.testing.assert_allclose(at["br"], _cmap_u8("viridis", 0.5), atol=2)
    q.set_vminmax((0.0, 2.0))
    img = ps.screenshot_to_buffer().astype(int)
    np.testing.assert_allclose(img[_row(0.25, px), _col(0.25, px), :3],
                               _cmap_u8("viridis", 0.5), atol=2)


def test_texture_scalar_isolines(offscreen_256):
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_UV)
    ramp = np.tile(np.linspace(0.0, 1.0, 64), (4, 1))  # value = u along the image
    q = mesh.add_scalar_quantity("s", ramp, defined_on="texture", param_name="uv",
                                 cmap="greys", enabled=True)
    px = _front_view(1.0)
    r = _row(0.0, px)
    plain = ps.screenshot_to_buffer()[r, :, :3].astype(int).sum(1)
    q.set_isoline_period(0.25)
    lined = ps.screenshot_to_buffer()[r, :, :3].astype(int).sum(1)
    darker = lined < plain - 6
    assert 0 < darker.sum() < 0.6 * alpha_mask(ps.screenshot_to_buffer())[r].sum()


def test_filter_modes_differ_at_a_texel_boundary(offscreen_128):
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_UV)
    two = np.array([[[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]])  # black | white
    q = mesh.add_color_quantity("img", two, defined_on="texture", param_name="uv",
                                filter_mode="nearest", enabled=True)
    px = _front_view(1.0)
    r, c = _row(0.1, px), _col(-0.08, px)
    u = _pixel_xy(r, c, px)[0] + 0.5
    nearest = ps.screenshot_to_buffer()[r, c, :3].astype(int)
    q.set_filter_mode("linear")
    linear = ps.screenshot_to_buffer()[r, c, :3].astype(int)
    np.testing.assert_array_equal(nearest, [0, 0, 0])
    # Bilinear between texel centers u = 0.25 and 0.75, blended in the sRGB encoding.
    np.testing.assert_allclose(linear, [255 * (2 * u - 0.5)] * 3, atol=2)
    assert linear[0] > 40


def test_rgba_texture_is_transparent(offscreen_128):
    mesh = _unit_square()
    mesh.add_parameterization_quantity("uv", UNIT_UV)
    rgba = np.concatenate([CORNER_IMAGE, np.full((2, 2, 1), 0.5)], axis=2)
    mesh.add_color_quantity("img", rgba, defined_on="texture", param_name="uv", enabled=True)
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer(transparent_bg=True)
    assert 100 < img[_row(0.25, px), _col(-0.25, px), 3] < 160


def test_removed_parameterization_leaves_the_plain_color(offscreen_128):
    mesh = _unit_square(color=(0.0, 1.0, 0.0))
    mesh.add_parameterization_quantity("uv", UNIT_UV)
    mesh.add_color_quantity("img", CORNER_IMAGE, defined_on="texture", param_name="uv",
                            enabled=True)
    px = _front_view(1.0)
    ps.screenshot_to_buffer()
    mesh.remove_quantity("uv")
    img = ps.screenshot_to_buffer()
    np.testing.assert_array_equal(img[_row(0.25, px), _col(-0.25, px), :3], [0, 255, 0])


def test_every_style_and_kind_renders_next_to_a_point_cloud(offscreen_128):
    """All QUANTITY_KIND variants compile, with lit material and smooth shading."""
    mesh = ps.register_surface_mesh("sq", UNIT_V, UNIT_F, smooth_shade=True)
    ps.register_point_cloud("pc", UNIT_V * 0.3).add_scalar_quantity("s", np.arange(4.0),
                                                                   enabled=True)
    _front_view(1.0)
    for defined_on, uv in (("vertices", UNIT_UV), ("corners", UNIT_UV[UNIT_F.reshape(-1)])):
        for style in ("checker", "grid", "local_check", "local_rad", "checker_islands"):
            mesh.add_parameterization_quantity("uv", uv, defined_on=defined_on, enabled=True,
                                               island_labels=[1, 2], viz_style=style)
            assert alpha_mask(ps.screenshot_to_buffer())[64, 64]
        mesh.add_scalar_quantity("s", np.ones((3, 3)), defined_on="texture", param_name="uv",
                                 enabled=True)
        assert alpha_mask(ps.screenshot_to_buffer())[64, 64]
        mesh.add_color_quantity("c", np.ones((3, 3, 3)), defined_on="texture",
                                param_name="uv", enabled=True)
        assert alpha_mask(ps.screenshot_to_buffer())[64, 64]


def _read_obj_with_uvs(path):
    verts, uvs, fv, ft = [], [], [], []
    for line in open(path):
        parts = line.split()
        if parts and parts[0] == "v":
            verts.append([float(x) for x in parts[1:4]])
        elif parts and parts[0] == "vt":
            uvs.append([float(x) for x in parts[1:3]])
        elif parts and parts[0] == "f":
            fv.append([int(p.split("/")[0]) - 1 for p in parts[1:]])
            ft.append([int(p.split("/")[1]) - 1 for p in parts[1:]])
    return np.array(verts), np.array(uvs), np.array(fv), np.array(ft)


def test_bunny_lscm_checker_and_spot_texture(offscreen_256, data_dir, artifacts_dir):
    """Real data: an LSCM map of the bunny (libigl) and spot's own corner UVs."""
    import igl
    import trimesh

    bunny = trimesh.load(data_dir / "bunny.obj", process=False)
    V, F = np.asarray(bunny.vertices, float), np.asarray(bunny.faces, np.int64)
    loop = igl.boundary_loop(F)
    fixed = np.array([loop[0], loop[len(loop) // 2]], np.int64)
    uv, _ = igl.lscm(V, F, fixed, np.array([[0.0, 0.0], [1.0, 0.0]]))
    mesh = ps.register_surface_mesh("bunny", V, F, material="flat")
    mesh.add_parameterization_quantity("lscm", uv, enabled=True, checker_size=0.05,
                                       checker_colors=(RED, BLUE))
    ps.set_ground_plane_mode("none")
    ps.reset_camera_to_home_view()
    img = ps.screenshot_to_buffer()
    pix = img[alpha_mask(img)][:, :3].astype(int)
    red = np.mean((pix[:, 0] > 200) & (pix[:, 2] < 60))
    blue = np.mean((pix[:, 2] > 200) & (pix[:, 0] < 60))
    if not (red > 0.2 and blue > 0.2 and red + blue > 0.8):
        save_on_failure(img, artifacts_dir, "bunny_lscm")
        pytest.fail(f"checker colors cover {red:.2f} / {blue:.2f} of the bunny")
    ps.remove_all_structures()

    verts, uvs, fv, ft = _read_obj_with_uvs(data_dir / "spot.obj")
    spot = ps.register_surface_mesh("spot", verts, fv, material="flat")
    spot.add_parameterization_quantity("uv", uvs[ft.reshape(-1)], defined_on="corners")
    spot.add_color_quantity("tex", CORNER_IMAGE, defined_on="texture", param_name="uv",
                            filter_mode="nearest", enabled=True)
    ps.reset_camera_to_home_view()
    img = ps.screenshot_to_buffer()
    colors = {tuple(p) for p in img[alpha_mask(img)][:, :3]}
    assert colors <= {(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)}
    assert len(colors) >= 3


@pytest.mark.parametrize("values", [(0.0, 1.0), (0.3, 1.4)])
def test_categorical_scalars_use_the_same_spacing_as_islands(offscreen_128, values):
    """Category k sits at the van der Corput point of k (0 -> 0, 1 -> 0.5), as polyscope;
    values that are not whole numbers draw as their nearest category (0.3 -> 0, 1.4 -> 1)."""
    mesh = _unit_square()
    mesh.add_scalar_quantity("c", np.array(values), defined_on="faces",
                             datatype="categorical", cmap="viridis", enabled=True)
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(int)
    table = np.round(colormap_table("viridis")[:, :3] * 255)
    np.testing.assert_allclose(img[_row(-0.3, px), _col(0.3, px), :3], table[0], atol=1)
    np.testing.assert_allclose(img[_row(0.3, px), _col(-0.3, px), :3], table[128], atol=1)
