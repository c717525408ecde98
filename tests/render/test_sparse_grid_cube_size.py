"""Sparse volume grid ``cube_size_factor``: cubes shrunk about their centers, with gaps."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import alpha_mask, save_on_failure
from .test_sparse_volume_grid import _front_view, _row

pytestmark = pytest.mark.render


def _gap_columns(mask: np.ndarray) -> np.ndarray:
    """Columns without geometry strictly between the first and last covered columns."""
    cols = np.nonzero(mask.any(axis=0))[0]
    inner = np.arange(cols[0], cols[-1] + 1)
    return inner[~mask[:, inner].any(axis=0)]


def test_cube_size_factor_opens_a_gap(offscreen_128, artifacts_dir):
    g = _row()
    _front_view()
    full = alpha_mask(ps.screenshot_to_buffer())
    assert _gap_columns(full).size == 0
    g.set_cube_size_factor(0.5)
    img = ps.screenshot_to_buffer()
    half = alpha_mask(img)
    gap = _gap_columns(half)
    if gap.size == 0:
        save_on_failure(img, artifacts_dir, "sparse_grid_cube_size")
    # cubes of 0.25 centered at x = -0.25 and 0.25: a 0.25 wide gap around x = 0 (~ 1/4 of
    # the drawn 0.75 span), and each cube covers about a quarter of the full cell area
    cols = np.nonzero(half.any(axis=0))[0]
    assert gap.size > 0 and abs(gap.mean() - (cols[0] + cols[-1]) / 2) <= 1.5
    assert abs(gap.size / (cols[-1] - cols[0] + 1) - 1 / 3) < 0.08
    assert abs(half.sum() / full.sum() - 0.25) < 0.05
    g.set_cube_size_factor(0.0)  # back to the shared-node mesh
    again = alpha_mask(ps.screenshot_to_buffer())
    assert np.array_equal(again, full)


def test_node_quantity_colors_the_shrunk_cubes(offscreen_128):
    g = _row()
    ijk = g.node_indices
    g.add_scalar_quantity("x", ijk[:, 0].astype(float), defined_on="nodes",
                          node_indices=ijk, enabled=True)
    cell = g.add_scalar_quantity("c", np.array([0.0, 1.0]), defined_on="cells")
    _front_view()
    g.set_cube_size_factor(0.5)
    img = ps.screenshot_to_buffer()
    mask = alpha_mask(img)
    assert _gap_columns(mask).size > 0
    cols = np.nonzero(mask[64])[0]
    a, b = cols[0] + 2, cols[-1] - 2  # the far ends of the two cubes
    assert mask[64, a] and mask[64, b]
    assert np.abs(img[64, a, :3].astype(int) - img[64, b, :3].astype(int)).sum() > 60
    cell.set_enabled(True)
    img2 = ps.screenshot_to_buffer()
    assert np.abs(img2[64, a, :3].astype(int) - img2[64, b, :3].astype(int)).sum() > 60


def test_pick_on_shrunk_cube_gives_its_cell(offscreen_128):
    g = _row()
    _front_view()
    g.set_cube_size_factor(0.5)
    mask = alpha_mask(ps.screenshot_to_buffer())
    x = int(np.nonzero(mask[64])[0][-1]) - 3
    result = ps.pick(screen_coords=(x, 64))
    assert result.is_hit and result.structure_name == "row"
    assert result.structure_data["element_type"] in ("cell", "vertex")
    if result.structure_data["element_type"] == "cell":
        assert result.structure_data["index"] == 1
    else:
        assert 0 <= result.structure_data["index"] < g.n_nodes()
