"""Managed buffers: read and replace a structure's or quantity's array by polyscope's name."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

pytestmark = pytest.mark.render


def _shot():
    return ps.screenshot_to_buffer(transparent_bg=False)


def test_point_and_scalar_buffers_read_and_update_what_is_drawn():
    ps.set_window_size(160, 120)
    ps.set_ground_plane_mode("none")
    rng = np.random.default_rng(777)
    pts = rng.random((10, 3))
    cloud = ps.register_point_cloud("cloud", pts)
    cloud.add_scalar_quantity("vals", rng.random(10), enabled=True)
    before = _shot()
    positions = cloud.get_buffer("points")
    assert positions.size() == 10 and positions.has_data() and positions.shape() == (10, 3)
    np.testing.assert_allclose(positions.get_value(3), pts[3], rtol=1e-6)
    assert "10 elements" in positions.summary_string()
    ps.set_automatically_compute_scene_extents(False)  # the same view for both pictures
    positions.update_data(pts + [0.3, 0.0, 0.0])
    np.testing.assert_allclose(cloud.points, pts + [0.3, 0.0, 0.0], rtol=1e-6)
    moved = _shot()
    assert not np.array_equal(before, moved)
    values = cloud.get_quantity_buffer("vals", "values")
    values.update_data(np.full(10, 0.5))
    assert values.get_value(3) == pytest.approx(0.5)
    assert cloud.get_quantity("vals").data_version > 0
    assert not np.array_equal(moved, _shot())  # recolored
    with pytest.raises(ValueError, match="no buffer named 'nodes'"):
        cloud.get_buffer("nodes")
    with pytest.raises(ValueError, match="no buffer named 'colors'"):
        cloud.get_quantity_buffer("vals", "colors")
    with pytest.raises(ValueError):  # the update's own check: 9 rows for 10 points
        positions.update_data(pts[:9])
    with pytest.raises(ValueError, match="sciscope keeps its arrays on the host"):
        positions.update_data_from_device(object())


def test_mesh_and_curve_positions_by_polyscopes_names():
    verts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.0]])
    mesh = ps.register_surface_mesh("tri", verts, [[0, 1, 2]])
    buf = mesh.get_buffer("vertexPositions")
    buf.update_data(verts * 2)
    np.testing.assert_allclose(mesh.vertices, verts * 2)
    curve = ps.register_curve_network("line", verts, "line")
    assert curve.get_buffer("nodePositions").size() == 3


@pytest.mark.parametrize("origin", ["upper_left", "lower_left"])
def test_image_buffers_are_pixels_in_the_users_row_order(origin):
    w, h = 20, 30
    img = np.arange(w * h, dtype=float).reshape(h, w)
    ps.add_scalar_image_quantity("ramp", img, image_origin=origin)
    buf = ps.get_quantity_buffer("ramp", "values")
    assert buf.size() == w * h and buf.get_texture_size() == (w, h)
    assert buf.get_value(3) == 3.0 and buf.get_value(2, 1) == img[1, 2]
    buf.update_data(np.zeros(w * h))
    assert np.all(ps.get_floating_quantity("ramp").values == 0.0)
    colors = np.zeros((h, w, 3))
    colors[0] = (1.0, 0.0, 0.0)  # the first row given is red
    ps.add_color_image_quantity("rgb", np.zeros((h, w, 3)), image_origin=origin)
    cbuf = ps.get_quantity_buffer("rgb", "colors")
    cbuf.update_data(colors.reshape(-1, 3))
    np.testing.assert_allclose(cbuf.get_value(0)[:3], (1.0, 0.0, 0.0))
    shown = ps.get_floating_quantity("rgb").to_rgba()  # row 0 at the top
    top = 0 if origin == "upper_left" else h - 1
    np.testing.assert_allclose(shown[top, :, :3], np.tile((1.0, 0.0, 0.0), (w, 1)))
    cbuf.update_data(np.stack([cbuf.get_value(i) for i in range(w * h)]))  # RGBA, back
    np.testing.assert_allclose(ps.get_floating_quantity("rgb").to_rgba(), shown)
    with pytest.raises(ValueError):
        cbuf.update_data(np.zeros((h, w)))  # no channels
