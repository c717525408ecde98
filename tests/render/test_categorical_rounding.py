"""Categorical scalars that are not whole numbers draw as their nearest category."""

from __future__ import annotations

import numpy as np

import sciscope as ps
from sciscope.core.colormaps import colormap_table

from .test_parameterization import _col, _front_view, _row, _unit_square


def test_fractional_categories_draw_as_the_nearest_whole_number(offscreen_128):
    mesh = _unit_square()
    mesh.add_scalar_quantity("c", np.array([0.3, 1.4]), defined_on="faces",
                             datatype="categorical", cmap="viridis", enabled=True)
    px = _front_view(1.0)
    img = ps.screenshot_to_buffer().astype(int)
    table = np.round(colormap_table("viridis")[:, :3] * 255)
    # 0.3 -> category 0 (the map's start), 1.4 -> category 1 (its middle)
    np.testing.assert_allclose(img[_row(-0.3, px), _col(0.3, px), :3], table[0], atol=1)
    np.testing.assert_allclose(img[_row(0.3, px), _col(-0.3, px), :3], table[128], atol=1)
