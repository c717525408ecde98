"""Volume grids on the real renderer: gridcubes, cell and node scalars, isosurfaces."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.colormaps import colormap_table

from .pixels import alpha_mask, mask_radius_px, ortho_radius_px, save_on_failure

pytestmark = pytest.mark.render


def _front_view() -> None:
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))


def _lut_u8(name: str, index: int) -> np.ndarray:
    return np.round(colormap_table(name)[index, :3] * 255)


def _sdf(r):
    return lambda p: np.linalg.norm(p, axis=1) - r


def test_grid_covers_its_square_head_on(offscreen_128, artifacts_dir):
    ps.register_volume_grid("g", (3, 3, 3), (-1, -1, -1), (1, 1, 1))
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=True)
    mask = alpha_mask(img)
    half = ortho_radius_px(1.0, 2.0, 45.0, 128)
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    ok = (abs((rows[-1] - rows[0] + 1) / 2 - half) <= 1.0
          and abs((cols[-1] - cols[0] + 1) / 2 - half) <= 1.0
          and abs(mask.sum() - (2 * half) ** 2) <= 4 * (2 * half + 1))
    if not ok:
        save_on_failure(img, artifacts_dir, "volume_grid_square")
    assert ok, (rows[0], rows[-1], cols[0], cols[-1], half)
    assert mask[64, 64]


def test_cell_scalar_colors_cells_with_the_colormap_ends(offscreen_128):
    g = ps.register_volume_grid("g", (3, 3, 3), (-1, -1, -1), (1, 1, 1), material="flat")
    vals = np.full((2, 2, 2), 0.5)
    vals[0, 0, 1] = 0.0  # front layer (z+), left bottom
    vals[1, 1, 1] = 1.0  # front layer, right top
    g.add_scalar_quantity("c", vals, defined_on="cells", enabled=True, vminmax=(0.0, 1.0))
    _front_view()
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64 + 20, 64 - 20, :3], _lut_u8("viridis", 0), atol=1)
    np.testing.assert_allclose(img[64 - 20, 64 + 20, :3], _lut_u8("viridis", 255), atol=1)


def test_node_scalar_interpolates_across_faces(offscreen_128):
    g = ps.register_volume_grid("g", (2, 2, 2), (-1, -1, -1), (1, 1, 1), material="flat")
    g.add_scalar_quantity_from_callable("x", lambda p: p[:, 0], enabled=True,
                                        vminmax=(-1.0, 1.0))
    _front_view()
    img = ps.screenshot_to_buffer()
    half = ortho_radius_px(1.0, 2.0, 45.0, 128)
    for col in (44, 64, 84):
        t = ((col + 0.5 - 64) / half + 1) / 2
        want = _lut_u8("viridis", int(round(t * 255)))
        np.testing.assert_allclose(img[64, col, :3], want, atol=4)


def test_shrunk_cubes_leave_gaps_and_edges_draw(offscreen_128):
    g = ps.register_volume_grid("g", (3, 3, 3), (-1, -1, -1), (1, 1, 1), material="flat",
                                color=(1, 1, 1))
    _front_view()
    full = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    g.set_cube_size_factor(0.5)
    shrunk = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    assert full[64, 64] and not shrunk[64, 64]  # the cell corners meet at the center
    assert shrunk.sum() == pytest.approx(full.sum() / 4, rel=0.15)
    assert shrunk[64 - 20, 64 - 20]
    g.set_cube_size_factor(0.0)
    g.set_edge_width(3.0)
    img = ps.screenshot_to_buffer().astype(int)
    assert img[64, 64, :3].max() < 60  # grid lines at the cell boundaries
    assert img[64 - 20, 64 - 20, :3].min() >= 250


def test_isosurface_of_sphere_is_a_disc(offscreen_128, artifacts_dir):
    r = 0.6
    g = ps.register_volume_grid("g", (32, 32, 32), (-1, -1, -1), (1, 1, 1))
    g.add_scalar_quantity_from_callable("sdf", _sdf(r), enabled=True,
                                        enable_gridcube_viz=False, enable_isosurface_viz=True)
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=True)
    mask = alpha_mask(img)
    want = ortho_radius_px(r, 2.0, 45.0, 128)
    got = mask_radius_px(mask)
    if abs(got - want) > 1.5:
        save_on_failure(img, artifacts_dir, "volume_grid_isosurface")
    assert got == pytest.approx(want, abs=1.5)
    assert mask[64, 64] and not mask[64, 64 + int(want) + 3]


def test_isosurface_as_mesh_renders_the_same_disc(offscreen_128):
    r = 0.5
    g = ps.register_volume_grid("g", (24, 24, 24), (-1, -1, -1), (1, 1, 1))
    q = g.add_scalar_quantity_from_callable("sdf", _sdf(r), isosurface_color=(1, 0, 0))
    mesh = q.register_isosurface_as_mesh("iso")
    assert ps.has_surface_mesh("iso") and mesh.n_faces() > 0
    g.set_enabled(False)
    _front_view()
    mask = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    assert mask_radius_px(mask) == pytest.approx(ortho_radius_px(r, 2.0, 45.0, 128), abs=1.5)


def test_slice_plane_cuts_cubes_but_not_an_unaffected_isosurface(offscreen_128):
    g = ps.register_volume_grid("g", (24, 24, 24), (-1, -1, -1), (1, 1, 1))
    _front_view()
    ps.add_slice_plane("cut")  # through the origin, keeps x > 0
    mask = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    assert not mask[64, 40] and mask[64, 88]
    q = g.add_scalar_quantity_from_callable("sdf", _sdf(0.5), enabled=True,
                                            enable_gridcube_viz=False,
                                            enable_isosurface_viz=True)
    mask = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    assert not mask[64, 54] and mask[64, 74]
    q.set_slice_planes_affect_isosurface(False)
    mask = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    assert mask[64, 54] and mask[64, 74]
