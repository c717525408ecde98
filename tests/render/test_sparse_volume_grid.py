"""Sparse volume grids on the real renderer (drawn through the volume mesh renderer)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.colormaps import colormap_table

from .pixels import alpha_mask, ortho_radius_px, save_on_failure

pytestmark = pytest.mark.render


def _front_view(eye=(0, 0, 5)) -> None:
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at(eye, (0, 0, 0))


def _row():
    """Two 0.5-wide cells along x: the box [-0.5, 0.5] x [-0.25, 0.25] x [-0.25, 0.25]."""
    return ps.register_sparse_volume_grid("row", (-0.5, -0.25, -0.25), 0.5,
                                          [[0, 0, 0], [1, 0, 0]], material="flat")


def _span(half_px: float) -> tuple[int, int]:
    return math.ceil(64 - half_px - 0.5), math.floor(64 + half_px - 0.5)


def test_two_cell_row_footprint(offscreen_128, artifacts_dir):
    _row()
    _front_view()
    img = ps.screenshot_to_buffer()
    mask = alpha_mask(img)
    x0, x1 = _span(ortho_radius_px(0.5, 2.0, 45.0, 128))
    y0, y1 = _span(ortho_radius_px(0.25, 2.0, 45.0, 128))
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    ok = (abs(rows[0] - y0) <= 1 and abs(rows[-1] - y1) <= 1 and abs(cols[0] - x0) <= 1
          and abs(cols[-1] - x1) <= 1 and mask[y0 + 1:y1, x0 + 1:x1].all())
    if not ok:
        save_on_failure(img, artifacts_dir, "sparse_grid_row")
    assert ok, (rows[[0, -1]], cols[[0, -1]], (y0, y1), (x0, x1))
    assert abs(int(mask.sum()) - (x1 - x0 + 1) * (y1 - y0 + 1)) <= 2 * (x1 - x0 + y1 - y0 + 4)


def test_cell_scalar_colors_each_cell():
    ps.set_window_size(128, 128)
    g = _row()
    g.add_scalar_quantity("c", np.array([0.0, 1.0]), enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer()
    lut = np.round(colormap_table("viridis")[[0, 255], :3] * 255)
    np.testing.assert_allclose(img[64, 48, :3], lut[0], atol=1)
    np.testing.assert_allclose(img[64, 80, :3], lut[1], atol=1)


def test_cell_color_and_slice_plane_hides_a_cell(offscreen_128):
    g = _row()
    g.add_color_quantity("rgb", np.array([[1.0, 0, 0], [0, 0, 1.0]]), enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 48, :3], [255, 0, 0], atol=1)
    np.testing.assert_allclose(img[64, 80, :3], [0, 0, 255], atol=1)
    plane = ps.add_scene_slice_plane()
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    plane.set_pose((-0.1, 0, 0), (-1, 0, 0))  # cells with a corner at x < -0.1: the left
    img = ps.screenshot_to_buffer()
    mask = alpha_mask(img)
    np.testing.assert_allclose(img[64, 48, :3], [255, 0, 0], atol=1)
    assert not mask[:, 72:].any()


def test_node_scalar_colors_a_per_pixel_cut(offscreen_128):
    """With whole-cell culling off, the cut through the cells shows interpolated node values."""
    g = _row()
    nodes = np.asarray(g.node_indices)
    x = -0.5 + 0.5 * nodes[:, 0]  # node x coordinates: values from -0.5 to 0.5
    g.add_scalar_quantity("x", x, defined_on="nodes", node_indices=nodes, enabled=True)
    g.set_cull_whole_elements(False)
    plane = ps.add_scene_slice_plane()
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    plane.set_pose((0.1, 0, 0), (-1, 0, 0))  # keeps x < 0.1
    _front_view(eye=(5, 0, 0))  # looking at the cut face x = 0.1
    img = ps.screenshot_to_buffer()
    expect = np.round(colormap_table("viridis")[round(0.6 * 255), :3] * 255)
    np.testing.assert_allclose(img[64, 64, :3], expect, atol=3)
