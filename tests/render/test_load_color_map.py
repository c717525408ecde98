"""load_color_map: a colormap read from an image file colors scalar quantities."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import sciscope as ps
from sciscope.core import colormaps

from .pixels import world_to_pixel

pytestmark = pytest.mark.render


@pytest.fixture
def red_to_blue(tmp_path):
    """A 64 x 5 image: red at the left, blue at the right (the middle row is read)."""
    t = np.linspace(0.0, 1.0, 64)
    img = np.zeros((5, 64, 3), np.uint8)
    img[..., 0] = np.round(255 * (1 - t))
    img[..., 2] = np.round(255 * t)
    img[0] = img[4] = 0  # rows other than the middle one are not read
    path = tmp_path / "red_to_blue.png"
    Image.fromarray(img).save(path)
    yield path
    colormaps._loaded.pop("red to blue", None)


def test_loaded_table_runs_from_left_to_right(red_to_blue):
    ps.load_color_map("red to blue", red_to_blue)
    table = colormaps.colormap_table("red to blue")
    assert table.shape == (colormaps.LUT_SIZE, 4)
    np.testing.assert_allclose(table[0], [1, 0, 0, 1], atol=1e-6)
    np.testing.assert_allclose(table[-1], [0, 0, 1, 1], atol=1e-6)
    np.testing.assert_allclose(table[128, [0, 2]], [127 / 255, 128 / 255], atol=3e-3)
    assert "red to blue" in ps.known_colormaps()


def test_scalar_drawn_with_the_loaded_colormap(red_to_blue):
    ps.load_color_map("red to blue", red_to_blue)
    ps.set_ground_plane_mode("none")
    ends = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    pc = ps.register_point_cloud("ends", ends, radius=0.08)
    pc.add_scalar_quantity("t", [0.0, 1.0], cmap="red to blue", enabled=True)
    img = ps.screenshot_to_buffer(transparent_bg=True).astype(int)
    (xl, yl), (xr, yr) = (world_to_pixel(p) for p in ends)
    left, right = img[round(yl), round(xl)], img[round(yr), round(xr)]
    assert left[3] == right[3] == 255
    # lit by the material: the hue is the map's end, the other channels small
    assert left[0] > 4 * max(left[1], left[2]), left
    assert right[2] > 4 * max(right[0], right[1]), right


def test_bad_loads_raise_and_add_nothing(tmp_path, red_to_blue):
    with pytest.raises(ValueError, match="already names"):
        ps.load_color_map("viridis", red_to_blue)
    with pytest.raises(ValueError, match="'filename'"):
        ps.load_color_map("missing", tmp_path / "nope.png")
    (tmp_path / "text.png").write_text("not an image")
    with pytest.raises(ValueError, match="'filename'"):
        ps.load_color_map("text", tmp_path / "text.png")
    Image.fromarray(np.zeros((4, 1, 3), np.uint8)).save(tmp_path / "thin.png")
    with pytest.raises(ValueError, match="2 pixels wide"):
        ps.load_color_map("thin", tmp_path / "thin.png")
    with pytest.raises(TypeError, match="'cmap_name'"):
        ps.load_color_map("", red_to_blue)
    with pytest.raises(TypeError, match="'filename'"):
        ps.load_color_map("x", 3)
    assert not {"missing", "text", "thin", "x"} & set(ps.known_colormaps())
    ps.load_color_map("red to blue", red_to_blue)
    with pytest.raises(ValueError, match="already names"):
        ps.load_color_map("red to blue", red_to_blue)
