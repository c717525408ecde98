"""Curve networks on the real renderer: tube silhouettes, depth, tapering, colors, updates."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.colormaps import colormap_table
from sciscope.render.engine import get_engine

from .pixels import (
    alpha_mask,
    linear_of_srgb,
    ortho_radius_px,
    perspective_radius_px,
    srgb_u8_of_linear,
)

pytestmark = pytest.mark.render

SIZE = 128
SEGMENT = np.array([[-0.6, 0.0, 0.0], [0.6, 0.0, 0.0]])


def _ortho_front(length_scale: float = 1.0) -> float:
    """Orthographic view down -z; returns the world size of one pixel."""
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(length_scale)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    return 1.0 / ortho_radius_px(1.0, length_scale, 45.0, SIZE)


def _column(x: float, px_size: float) -> int:
    return int(SIZE / 2 + x / px_size)


def _tube(nodes=SEGMENT, edges="line", radius=0.1, **kwargs) -> ps.CurveNetwork:
    cn = ps.register_curve_network("c", nodes, edges, **kwargs)
    cn.set_radius(radius, relative=False)
    return cn


def test_side_on_tube_width_orthographic(offscreen_128):
    _tube(radius=0.1)
    _ortho_front()
    mask = alpha_mask(ps.screenshot_to_buffer())
    expect = 2 * ortho_radius_px(0.1, 1.0, 45.0, SIZE)
    for col in (40, 64, 90):
        assert mask[:, col].sum() == pytest.approx(expect, abs=1.0)


@pytest.mark.parametrize("distance", [2.0, 4.0])
def test_side_on_tube_width_perspective(offscreen_128, distance):
    ps.set_ground_plane_mode("none")
    _tube(nodes=SEGMENT * 3, radius=0.15)
    ps.look_at((0, 0, distance), (0, 0, 0))
    mask = alpha_mask(ps.screenshot_to_buffer())
    # At the image center the cylinder is seen like a sphere across: tangent rays at asin(r/d).
    expect = 2 * perspective_radius_px(0.15, distance, 45.0, SIZE)
    assert mask[:, 64].sum() == pytest.approx(expect, abs=1.0)


def test_node_sphere_matches_point_cloud_sphere_off_axis(offscreen_128):
    """A lone node is drawn exactly like a point-cloud sphere, also near the image corner."""
    ps.set_ground_plane_mode("none")
    ps.set_vertical_fov_degrees(90.0)
    ps.look_at((0, 0, 2), (0, 0, 0))
    center = np.array([[1.3, 1.1, -0.2]])
    cn = _tube(nodes=center, edges="line", radius=0.3)
    assert cn.n_edges() == 0
    tube = alpha_mask(ps.screenshot_to_buffer())
    cn.set_enabled(False)
    pc = ps.register_point_cloud("p", center)
    pc.set_radius(0.3, relative=False)
    sphere = alpha_mask(ps.screenshot_to_buffer())
    assert sphere.sum() > 300
    assert np.logical_xor(tube, sphere).sum() <= 0.02 * sphere.sum()


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
def test_tube_with_joints_is_the_capsule_everywhere_in_view(offscreen_128, projection):
    """Edge plus end spheres = a capsule = the union of spheres along the segment.

    Placed off-axis under a wide field of view, where perspective stretches the image.
    """
    ps.set_ground_plane_mode("none")
    ps.set_view_projection_mode(projection)
    ps.set_vertical_fov_degrees(90.0)
    ps.set_length_scale(1.0)
    ps.look_at((0, 0, 2), (0, 0, 0))
    ends = np.array([[0.3, 0.2, 0.8], [0.95, 0.85, 0.9]])  # reaches the image corner
    cn = _tube(nodes=ends, radius=0.15)
    tube = alpha_mask(ps.screenshot_to_buffer())
    cn.set_enabled(False)
    chain = ps.register_point_cloud("chain", np.linspace(ends[0], ends[1], 600))
    chain.set_radius(0.15, relative=False)
    spheres = alpha_mask(ps.screenshot_to_buffer())
    assert spheres.sum() > 300
    assert np.logical_xor(tube, spheres).sum() <= 0.01 * spheres.sum()


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
def test_crossing_tubes_occlude_by_depth(offscreen_128, projection):
    nodes = np.array([[-0.7, 0, 0], [0.7, 0, 0], [0, -0.7, 0.25], [0, 0.7, 0.25]])
    cn = _tube(nodes=nodes, edges="segments", radius=0.12, material="flat")
    cn.add_color_quantity("c", np.array([[1.0, 0, 0], [0, 0, 1.0]]), defined_on="edges",
                          enabled=True)
    _ortho_front(2.0)
    ps.set_view_projection_mode(projection)
    center = ps.screenshot_to_buffer()[64, 64, :3].astype(int)
    np.testing.assert_array_equal(center, [0, 0, 255])  # the blue tube is nearer
    ps.look_at((0, 0, -5), (0, 0, 0))
    center = ps.screenshot_to_buffer()[64, 64, :3].astype(int)
    np.testing.assert_array_equal(center, [255, 0, 0])


def test_tube_and_point_cloud_share_depth(offscreen_128):
    """A sphere (r 0.12) around a tube (r 0.1): they cross where 0.12^2 - x^2 = 0.1^2."""
    _tube(radius=0.1, color=(1.0, 0.0, 0.0), material="flat")
    pc = ps.register_point_cloud("p", np.zeros((1, 3)), material="flat", color=(0.0, 1.0, 0.0))
    pc.set_radius(0.12, relative=False)
    px = _ortho_front()
    img = ps.screenshot_to_buffer().astype(int)
    crossing = math.sqrt(0.12**2 - 0.1**2)
    for x in (0.0, crossing - 0.02, -(crossing - 0.02)):
        np.testing.assert_array_equal(img[63, _column(x, px), :3], [0, 255, 0])
    for x in (crossing + 0.02, -(crossing + 0.02), 0.3):
        np.testing.assert_array_equal(img[63, _column(x, px), :3], [255, 0, 0])
    np.testing.assert_array_equal(img[int(SIZE / 2 - 0.11 / px), 64, :3], [0, 255, 0])


def test_joints_close_sharp_corners(offscreen_128):
    """Outside an L bend, the point diagonally off the corner is covered by the joint sphere."""
    nodes = np.array([[-0.6, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.6, 0.0]])
    _tube(nodes=nodes, radius=0.12)
    px = _ortho_front()
    mask = alpha_mask(ps.screenshot_to_buffer())
    d = 0.1 / math.sqrt(2)  # outer diagonal, inside the sphere, outside both cylinders
    row, col = int(SIZE / 2 + d / px), _column(d, px)
    assert mask[row, col]
    # Nothing beyond the sphere on that diagonal.
    d = 0.15 / math.sqrt(2)
    assert not mask[int(SIZE / 2 + d / px), _column(d, px)]


def test_node_radius_quantity_tapers_the_tube(offscreen_128):
    cn = _tube(radius=0.2)
    cn.add_scalar_quantity("r", np.array([1.0, 0.25]))
    cn.set_node_radius_quantity("r")
    px = _ortho_front()
    mask = alpha_mask(ps.screenshot_to_buffer())
    for x in (-0.4, 0.0, 0.4):
        col = _column(x, px)
        center_x = (col + 0.5 - SIZE / 2) * px
        radius = 0.2 * (1.0 - 0.75 * (center_x + 0.6) / 1.2)
        assert mask[:, col].sum() == pytest.approx(2 * radius / px, abs=1.5)
    assert mask[:, _column(-0.4, px)].sum() > 2 * mask[:, _column(0.4, px)].sum()


def test_edge_radius_quantity_gives_each_edge_one_radius(offscreen_128):
    nodes = np.array([[-0.6, 0, 0], [0.0, 0, 0], [0.6, 0, 0]])
    cn = _tube(nodes=nodes, radius=0.1)
    cn.add_scalar_quantity("r", np.array([1.0, 0.5]), defined_on="edges")
    cn.set_edge_radius_quantity("r")
    px = _ortho_front()
    mask = alpha_mask(ps.screenshot_to_buffer())
    for x in (-0.45, -0.2):
        assert mask[:, _column(x, px)].sum() == pytest.approx(0.2 / px, abs=1.0)
    for x in (0.2, 0.45):
        assert mask[:, _column(x, px)].sum() == pytest.approx(0.1 / px, abs=1.0)


def test_node_scalar_interpolates_along_the_edge(offscreen_128):
    cn = _tube(radius=0.1, material="flat")
    cn.add_scalar_quantity("s", np.array([0.0, 1.0]), enabled=True)
    px = _ortho_front()
    img = ps.screenshot_to_buffer()
    table = colormap_table("viridis")
    for x in (-0.3, 0.0, 0.25):
        col = _column(x, px)
        t = ((col + 0.5 - SIZE / 2) * px + 0.6) / 1.2
        pos = t * (table.shape[0] - 1)
        lo = int(pos)
        w = pos - lo
        lin = (1 - w) * linear_of_srgb(table[lo, :3]) + w * linear_of_srgb(table[lo + 1, :3])
        np.testing.assert_allclose(img[64, col, :3], srgb_u8_of_linear(lin), atol=2)


def test_edge_colors_are_flat_and_joints_take_the_mean(offscreen_128):
    # The second edge runs away from the camera: the joint sphere faces the viewer.
    nodes = np.array([[-0.6, 0, 0], [0.0, 0, 0], [0.0, 0, -0.6]])
    cn = _tube(nodes=nodes, radius=0.1, material="flat")
    cn.add_color_quantity("c", np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
                          defined_on="edges", enabled=True)
    px = _ortho_front()
    img = ps.screenshot_to_buffer().astype(int)
    for x in (-0.45, -0.3, -0.15):
        np.testing.assert_array_equal(img[64, _column(x, px), :3], [255, 0, 0])
    np.testing.assert_allclose(img[64, _column(0.05, px), :3], [128, 128, 0], atol=1)
    ps.look_at((5, 0, 0), (0, 0, 0))
    img = ps.screenshot_to_buffer().astype(int)
    np.testing.assert_array_equal(img[64, _column(0.3, px), :3], [0, 255, 0])


def test_edge_scalar_is_flat(offscreen_128):
    nodes = np.array([[-0.6, 0, 0], [0.0, 0, 0], [0.6, 0, 0]])
    cn = _tube(nodes=nodes, radius=0.1, material="flat")
    cn.add_scalar_quantity("s", np.array([0.0, 1.0]), defined_on="edges", enabled=True)
    px = _ortho_front()
    img = ps.screenshot_to_buffer().astype(int)
    lo = np.round(colormap_table("viridis")[0, :3] * 255)
    hi = np.round(colormap_table("viridis")[-1, :3] * 255)
    for x in (-0.5, -0.2):
        np.testing.assert_allclose(img[64, _column(x, px), :3], lo, atol=1)
        np.testing.assert_allclose(img[64, _column(-x, px), :3], hi, atol=1)


def test_update_node_positions_moves_and_reuses_the_buffer(offscreen_128):
    cn = _tube(radius=0.1)
    px = _ortho_front()
    before = alpha_mask(ps.screenshot_to_buffer())
    renderer = get_engine().frame_graph.renderers[id(cn)]
    buffer = renderer.buffers["positions"]
    uploads = renderer.stats["data_uploads"]
    cn.update_node_positions(SEGMENT + np.array([0.0, 0.3, 0.0]))
    after = alpha_mask(ps.screenshot_to_buffer())
    assert renderer.buffers["positions"] is buffer
    assert renderer.stats["data_uploads"] == uploads + 1
    rows_before = np.nonzero(before.any(axis=1))[0].mean()
    rows_after = np.nonzero(after.any(axis=1))[0].mean()
    assert rows_after == pytest.approx(rows_before - 0.3 / px, abs=1.0)


def test_static_frames_upload_nothing(offscreen_128):
    cn = _tube(radius=0.1)
    cn.add_scalar_quantity("r", np.array([1.0, 0.5]))
    cn.set_node_radius_quantity("r")
    _ortho_front()
    ps.screenshot_to_buffer()
    renderer = get_engine().frame_graph.renderers[id(cn)]
    buffers = dict(renderer.buffers)
    uploads = renderer.stats["data_uploads"]
    ps.screenshot_to_buffer()
    assert renderer.stats["data_uploads"] == uploads
    assert all(renderer.buffers[k] is buffers[k] for k in buffers)


@pytest.mark.parametrize("edges,closing", [("line", False), ("loop", True)])
def test_line_and_loop_edges(offscreen_128, edges, closing):
    square = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]])
    _tube(nodes=square, edges=edges, radius=0.05)
    px = _ortho_front()
    mask = alpha_mask(ps.screenshot_to_buffer())
    left_mid = mask[64, _column(-0.5, px)]  # edge 3 -> 0 closes the loop
    assert mask[64, _column(0.5, px)]  # edge 1 -> 2
    assert left_mid == closing


def test_segments_edges_and_2d_nodes(offscreen_128):
    square = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])
    cn = _tube(nodes=square, edges="segments", radius=0.05)
    assert cn.nodes.shape == (4, 3)
    px = _ortho_front()
    mask = alpha_mask(ps.screenshot_to_buffer())
    bottom, top = int(SIZE / 2 + 0.5 / px), int(SIZE / 2 - 0.5 / px)
    assert mask[bottom, 64] and mask[top, 64]  # pairs (0, 1) and (2, 3)
    assert not mask[64, _column(0.5, px)] and not mask[64, _column(-0.5, px)]


def test_line_mode_is_thin_and_unlit(offscreen_128):
    cn = _tube(radius=0.1, color=(0.2, 0.4, 0.8))
    cn.set_render_mode("line")
    _ortho_front()
    img = ps.screenshot_to_buffer()
    mask = alpha_mask(img)
    widths = [mask[:, c].sum() for c in (30, 64, 100)]
    assert all(1 <= w <= 2 for w in widths)
    row = int(np.nonzero(mask[:, 64])[0][0])
    np.testing.assert_allclose(img[row, 64, :3], [51, 102, 204], atol=1)
    # A line in perspective, seen at an angle, keeps its pixel width.
    ps.set_view_projection_mode("perspective")
    ps.look_at((0.5, 1.0, 2.0), (0, 0, 0))
    mask = alpha_mask(ps.screenshot_to_buffer())
    cols = np.nonzero(mask.any(axis=0))[0]
    assert all(1 <= mask[:, c].sum() <= 3 for c in cols[2:-2])


def test_transparency_blends(offscreen_128):
    cn = _tube(radius=0.1, material="flat")
    _ortho_front()
    assert ps.screenshot_to_buffer()[64, 64, 3] == 255
    cn.set_transparency(0.5)
    assert ps.screenshot_to_buffer()[64, 64, 3] == pytest.approx(128, abs=2)


def test_every_variant_renders(offscreen_128):
    ps.set_ground_plane_mode("none")
    rng = np.random.default_rng(0)
    nodes = rng.normal(size=(30, 3))
    edges = np.stack([np.arange(29), np.arange(1, 30)], axis=1)
    cn = ps.register_curve_network("c", nodes, edges)
    cn.add_scalar_quantity("sn", rng.random(30))
    cn.add_scalar_quantity("se", rng.random(29), defined_on="edges")
    cn.add_color_quantity("cn", rng.random((30, 3)))
    cn.add_color_quantity("ce", rng.random((29, 4)), defined_on="edges")
    cn.add_scalar_quantity("rn", rng.random(30) + 0.5)
    cn.add_scalar_quantity("re", rng.random(29) + 0.5, defined_on="edges")
    for mode, shown, node_r, edge_r, material in itertools.product(
        ("tube", "line"), (None, "sn", "se", "cn", "ce"), (False, True), (False, True),
        ("clay", "flat"),
    ):
        cn.set_render_mode(mode)
        cn.set_material(material)
        for q in cn.quantities.values():
            q.set_enabled(False)
        if shown:
            cn.get_quantity(shown).set_enabled(True)
        if node_r:
            cn.set_node_radius_quantity("rn")
        else:
            cn.clear_node_radius_quantity()
        if edge_r:
            cn.set_edge_radius_quantity("re")
        else:
            cn.clear_edge_radius_quantity()
        assert ps.screenshot_to_buffer()[..., 3].any(), (mode, shown, node_r, edge_r)


def test_camera_inside_the_network_is_safe(offscreen_128):
    """Edges crossing the near plane or passing behind the eye are cut, not smeared."""
    ps.set_ground_plane_mode("none")
    nodes = np.array([[-0.5, -0.2, -3.0], [-0.5, -0.2, 3.0], [0.5, 0.2, -3.0], [0.5, 0.2, 3.0]])
    cn = _tube(nodes=nodes, edges="segments", radius=0.05)
    ps.look_at((0, 0, 0), (0, 0, -1))
    img = ps.screenshot_to_buffer()
    mask = alpha_mask(img)
    assert 0 < mask.sum() < 0.5 * mask.size
    cn.set_render_mode("line")
    mask = alpha_mask(ps.screenshot_to_buffer())
    assert 0 < mask.sum() < 0.2 * mask.size
