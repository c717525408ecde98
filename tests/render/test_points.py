"""Point clouds on the real renderer: silhouettes, radii, updates, quad mode."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine

from .pixels import (
    alpha_mask,
    mask_radius_px,
    ortho_radius_px,
    perspective_radius_px,
    row_half_width,
)

pytestmark = pytest.mark.render


def _single_sphere(radius: float) -> ps.PointCloud:
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.zeros((1, 3)))
    pc.set_radius(radius, relative=False)
    return pc


@pytest.mark.parametrize("distance", [3.0, 5.0])
def test_sphere_silhouette_matches_perspective_radius(offscreen_128, distance):
    _single_sphere(0.4)
    ps.look_at((0, 0, distance), (0, 0, 0))
    img = ps.screenshot_to_buffer(transparent_bg=True)
    mask = alpha_mask(img)
    expect = perspective_radius_px(0.4, distance, 45.0, 128)
    assert row_half_width(mask, 64) == pytest.approx(expect, abs=1.0)
    assert mask_radius_px(mask) == pytest.approx(expect, abs=1.0)


def test_sphere_silhouette_matches_orthographic_radius(offscreen_128):
    _single_sphere(0.25)
    ps.set_length_scale(1.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    img = ps.screenshot_to_buffer(transparent_bg=True)
    mask = alpha_mask(img)
    expect = ortho_radius_px(0.25, 1.0, 45.0, 128)
    assert row_half_width(mask, 64) == pytest.approx(expect, abs=1.0)
    assert mask_radius_px(mask) == pytest.approx(expect, abs=1.0)


def test_sphere_depth_orders_intersecting_spheres(offscreen_128):
    """Two overlapping spheres: the nearer one covers the center pixel (frag_depth)."""
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.3]]))
    pc.set_radius(0.4, relative=False)
    pc.add_color_quantity("c", np.array([[1.0, 0, 0], [0, 0, 1.0]]), enabled=True)
    pc.set_material("flat")
    ps.look_at((0, 0, 4), (0, 0, 0))
    img = ps.screenshot_to_buffer()
    center = img[64, 64, :3].astype(int)
    assert center[2] > 200 and center[0] < 30
    # Seen from behind, the other sphere wins.
    ps.look_at((0, 0, -4), (0, 0, 0))
    img = ps.screenshot_to_buffer()
    center = img[64, 64, :3].astype(int)
    assert center[0] > 200 and center[2] < 30


def test_quad_mode_draws_squares(offscreen_128):
    pc = _single_sphere(0.25)
    ps.set_length_scale(1.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    pc.set_point_render_mode("quad")
    mask = alpha_mask(ps.screenshot_to_buffer())
    side = ortho_radius_px(0.25, 1.0, 45.0, 128) * 2
    assert mask.sum() == pytest.approx(side * side, rel=0.1)


def test_radius_quantity_sizes_each_point(offscreen_128):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.array([[-1.0, 0, 0], [1.0, 0, 0]]))
    pc.add_scalar_quantity("r", np.array([1.0, 0.5]))
    pc.set_radius(0.3, relative=False)
    pc.set_point_radius_quantity("r", autoscale=True)
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    mask = alpha_mask(ps.screenshot_to_buffer())
    left, right = mask[:, :64], mask[:, 64:]
    expect = ortho_radius_px(0.3, 2.0, 45.0, 128)
    assert mask_radius_px(left) == pytest.approx(expect, abs=1.0)
    assert mask_radius_px(right) == pytest.approx(expect / 2, abs=1.0)


def test_update_point_positions_reuses_buffer_and_moves_points(offscreen_128):
    pc = _single_sphere(0.3)
    ps.look_at((0, 0, 5), (0, 0, 0))
    before = alpha_mask(ps.screenshot_to_buffer())
    renderer = get_engine().frame_graph.renderers[id(pc)]
    buffer = renderer.positions
    uploads = renderer.stats["data_uploads"]
    pc.update_point_positions(np.array([[1.0, 0.0, 0.0]]))
    after = alpha_mask(ps.screenshot_to_buffer())
    assert renderer.positions is buffer
    assert renderer.stats["data_uploads"] == uploads + 1
    cols_before = np.nonzero(before.any(axis=0))[0].mean()
    cols_after = np.nonzero(after.any(axis=0))[0].mean()
    assert cols_after > cols_before + 10


def test_transform_moves_structure(offscreen_128):
    pc = _single_sphere(0.3)
    ps.look_at((0, 0, 5), (0, 0, 0))
    base = alpha_mask(ps.screenshot_to_buffer())
    pc.translate((0.0, 1.0, 0.0))
    moved = alpha_mask(ps.screenshot_to_buffer())
    rows_base = np.nonzero(base.any(axis=1))[0].mean()
    rows_moved = np.nonzero(moved.any(axis=1))[0].mean()
    assert rows_moved < rows_base - 10  # up in the world is up in the image


def test_many_points_render(offscreen_128):
    pts = np.random.default_rng(1).normal(size=(20000, 3))
    ps.register_point_cloud("cloud", pts)
    mask = alpha_mask(ps.screenshot_to_buffer())
    assert mask.sum() > 500


def test_early_depth_test_keeps_the_picture(offscreen_128, monkeypatch):
    """Billboards rasterized at the spheres' nearest depth, with early_depth_test where the
    device has it, give the picture of plain late depth testing: intersecting spheres, in
    a cloud, in a batch of small clouds, tubes and arrows, cut by a plane."""
    from sciscope.render import shader
    from sciscope.render.engine import get_engine, reset_engine

    if shader.EARLY_DEPTH_FEATURE not in get_engine().device.features:
        pytest.skip("the adapter has no early-depth-test feature")
    rng = np.random.default_rng(3)
    ps.set_ground_plane_mode("none")
    ps.register_point_cloud("big", rng.normal(size=(300, 3)), radius=0.04)
    for i in range(3):  # small clouds go to one batched draw
        ps.register_point_cloud(f"small {i}", rng.normal(size=(20, 3)), radius=0.06)
    ps.register_surface_mesh("plane", np.array([[-3, -3, 0], [3, -3, 0], [3, 3, 0],
                                                [-3, 3, 0.5]], float),
                             np.array([[0, 1, 2], [0, 2, 3]]))
    nodes = rng.normal(size=(40, 3))
    curve = ps.register_curve_network("walk", nodes, "line")
    curve.set_radius(0.03, relative=False)
    curve.add_vector_quantity("v", rng.normal(size=(40, 3)) * 0.4, "nodes", "ambient",
                              enabled=True)
    ps.look_at((0.3, 0.2, 5), (0, 0, 0))
    with_test = ps.screenshot_to_buffer()
    monkeypatch.setattr(shader, "EARLY_DEPTH_FEATURE", "no such feature")
    reset_engine()
    without = ps.screenshot_to_buffer()
    monkeypatch.undo()
    reset_engine()
    np.testing.assert_array_equal(with_test, without)
    assert (without[..., 3] > 0).mean() > 0.3
