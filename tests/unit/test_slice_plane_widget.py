"""The slice plane handle's geometry, hit test and drag (no GPU)."""

from __future__ import annotations

import math

import numpy as np

import sciscope as ps
from sciscope.core.scene import scene
from sciscope.core.slice_plane_widget import (
    ARROW_LENGTH,
    RING_SEGMENTS,
    drag_widget,
    hit_widget,
    project,
    widget_curves,
)

W = H = 128


def _front_view() -> None:
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))


def _px_size() -> float:
    """World units per pixel of the orthographic view above."""
    return 2.0 * 2.0 * 2.0 * math.tan(math.radians(45.0) / 2) / H


def test_default_on_and_curves():
    plane = ps.add_scene_slice_plane()
    assert plane.get_draw_widget() is True
    nodes, edges = widget_curves(plane, 2.0)
    assert nodes.shape == (2 + RING_SEGMENTS, 3) and edges.shape == (1 + RING_SEGMENTS, 2)
    np.testing.assert_allclose(nodes[1], [ARROW_LENGTH * 2.0, 0, 0])
    np.testing.assert_allclose(np.linalg.norm(nodes[2:], axis=1), 0.16)
    np.testing.assert_allclose(nodes[2:, 0], 0.0, atol=1e-12)  # the ring lies in the plane


def test_projection_of_center_is_the_view_center():
    _front_view()
    np.testing.assert_allclose(project(scene, [[0, 0, 0]], W, H), [[64, 64]], atol=1e-9)
    x = project(scene, [[1.0, 0.5, 0]], W, H)[0]
    np.testing.assert_allclose(x, [64 + 1.0 / _px_size(), 64 - 0.5 / _px_size()])


def test_hit_only_near_an_enabled_handle():
    _front_view()
    plane = ps.add_scene_slice_plane()
    plane.set_pose((0.5, 0.0, 0.0), (1, 0, 0))
    cx = 64 + 0.5 / _px_size()
    assert hit_widget(scene, cx + 5, 64, W, H) is plane  # on the shaft
    assert hit_widget(scene, cx, 64 - 0.16 / _px_size(), W, H) is plane  # ring top
    assert hit_widget(scene, cx, 64 + 30, W, H) is None
    assert hit_widget(scene, 5, 5, W, H) is None
    plane.set_draw_widget(False)
    assert hit_widget(scene, cx + 5, 64, W, H) is None


def test_drag_moves_the_center_along_the_normal():
    _front_view()
    plane = ps.add_scene_slice_plane()
    n = np.array([1.0, 0.0, 1.0]) / math.sqrt(2)
    plane.set_pose((0.1, 0.2, 0.3), n)
    before = plane.get_center()
    drag_widget(scene, plane, 60, 64, 70, 80, W, H)  # only the x part follows the normal
    moved = plane.get_center() - before
    np.testing.assert_allclose(np.cross(moved, n), 0.0, atol=1e-12)
    # the tip's screen motion is the drag's projection on the arrow's screen direction
    np.testing.assert_allclose(moved @ n * n[0], 10 * _px_size(), rtol=1e-9)
    np.testing.assert_allclose(plane.get_normal(), n)
    # dragging against the arrow moves the plane back
    drag_widget(scene, plane, 70, 80, 60, 64, W, H)
    np.testing.assert_allclose(plane.get_center(), before, atol=1e-12)


def test_drag_with_normal_toward_viewer_does_nothing():
    _front_view()
    plane = ps.add_scene_slice_plane()
    plane.set_pose((0, 0, 0), (0, 0, 1))
    drag_widget(scene, plane, 60, 60, 90, 90, W, H)
    np.testing.assert_allclose(plane.get_center(), 0.0)
