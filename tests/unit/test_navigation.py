"""Turntable navigation: closed-form checks of orbit, pan and zoom (no GPU)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sciscope.core import navigation as nav
from sciscope.core.camera import Camera


def _camera(eye=(0.0, 0.5, 3.0), center=(0.0, 0.0, 0.0), up_dir="y_up",
            mode="perspective") -> Camera:
    cam = Camera()
    cam.up_dir = up_dir
    cam.projection_mode = mode
    cam.look_at(eye, center)
    return cam


def _elevation(cam: Camera) -> float:
    look = cam.look_dir / np.linalg.norm(cam.look_dir)
    return math.asin(float(np.clip(look[1], -1, 1)))


def _assert_rigid(cam: Camera) -> None:
    rot = cam.view[:3, :3]
    np.testing.assert_allclose(rot @ rot.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(rot) == pytest.approx(1.0)
    np.testing.assert_allclose(cam.view[3], [0, 0, 0, 1])


# --- orbit ------------------------------------------------------------------------------

def test_full_horizontal_turn_returns_to_start():
    cam = _camera()
    start = cam.view.copy()
    full_turn = 2 * math.pi / nav.ORBIT_SPEED
    nav.orbit(cam, full_turn, 0.0)
    np.testing.assert_allclose(cam.view, start, atol=1e-12)


def test_full_turn_in_many_small_drags_returns_to_start():
    cam = _camera(eye=(1.0, 2.0, 2.5), center=(0.3, -0.2, 0.1))
    start = cam.view.copy()
    steps = 360
    for _ in range(steps):
        nav.orbit(cam, 2 * math.pi / nav.ORBIT_SPEED / steps, 0.0)
    np.testing.assert_allclose(cam.view, start, atol=1e-9)


def test_quarter_turn_about_up_axis_moves_camera_in_closed_form():
    cam = _camera(eye=(0.0, 0.0, 3.0))
    nav.orbit(cam, (math.pi / 2) / nav.ORBIT_SPEED, 0.0)
    # Dragging right turns the scene right: the camera goes to -x (seen from above).
    np.testing.assert_allclose(cam.position, [-3.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(cam.look_dir, [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(cam.camera_up, [0.0, 1.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("dx,dy", [(0.1, 0.0), (0.0, 0.1), (-0.3, 0.2), (0.05, -0.07)])
def test_orbit_preserves_distance_and_looks_at_center(dx, dy):
    center = np.array([0.5, -0.25, 1.0])
    cam = _camera(eye=(2.0, 1.0, 4.0), center=center)
    dist = np.linalg.norm(cam.position - center)
    nav.orbit(cam, dx, dy)
    assert np.linalg.norm(cam.position - center) == pytest.approx(dist, rel=1e-12)
    to_center = (center - cam.position) / dist
    np.testing.assert_allclose(cam.look_dir, to_center, atol=1e-12)
    np.testing.assert_allclose(cam.view_center, center)
    _assert_rigid(cam)


def test_horizontal_orbit_keeps_height_and_vertical_orbit_changes_elevation():
    cam = _camera(eye=(0.0, 1.0, 3.0))
    height = cam.position[1]
    elev = _elevation(cam)
    nav.orbit(cam, 0.2, 0.0)
    assert cam.position[1] == pytest.approx(height, abs=1e-12)
    assert _elevation(cam) == pytest.approx(elev, abs=1e-12)
    # Dragging down by dy lowers the look direction by ORBIT_SPEED * dy (camera rises).
    nav.orbit(cam, 0.0, 0.05)
    assert _elevation(cam) == pytest.approx(elev - nav.ORBIT_SPEED * 0.05, abs=1e-12)
    assert cam.position[1] > height


def test_vertical_orbit_is_clamped_at_the_poles():
    cam = _camera()
    for _ in range(50):
        nav.orbit(cam, 0.0, 0.1)  # keep dragging down: camera climbs toward the top pole
        assert np.dot(cam.camera_up, [0, 1, 0]) > 0  # never upside down
    assert _elevation(cam) == pytest.approx(-nav.PITCH_LIMIT, abs=1e-9)
    for _ in range(50):
        nav.orbit(cam, 0.0, -0.1)
        assert np.dot(cam.camera_up, [0, 1, 0]) > 0
    assert _elevation(cam) == pytest.approx(nav.PITCH_LIMIT, abs=1e-9)
    _assert_rigid(cam)


def test_orbit_uses_the_scene_up_direction():
    cam = _camera(eye=(3.0, 0.0, 0.5), up_dir="z_up")
    start_z = cam.position[2]
    nav.orbit(cam, 0.3, 0.0)
    assert cam.position[2] == pytest.approx(start_z, abs=1e-12)
    assert np.hypot(*cam.position[:2]) == pytest.approx(3.0)


def test_orbit_from_straight_above_works():
    cam = _camera(eye=(0.0, 3.0, 0.0))  # looking straight down the up axis
    nav.orbit(cam, 0.1, 0.0)
    nav.orbit(cam, 0.0, -0.1)
    assert np.all(np.isfinite(cam.view))
    assert np.linalg.norm(cam.position) == pytest.approx(3.0)
    assert _elevation(cam) > -math.pi / 2 + 0.1


def test_orbit_ignores_zero_and_non_finite_input():
    cam = _camera()
    start, version = cam.view.copy(), cam.version
    nav.orbit(cam, 0.0, 0.0)
    nav.orbit(cam, float("nan"), 0.1)
    nav.orbit(cam, 0.1, float("inf"))
    np.testing.assert_array_equal(cam.view, start)
    assert cam.version == version


def test_orbit_bumps_camera_version():
    cam = _camera()
    version = cam.version
    nav.orbit(cam, 0.1, 0.0)
    assert cam.version > version


# --- pan --------------------------------------------------------------------------------

@pytest.mark.parametrize("mode", ["perspective", "orthographic"])
def test_pan_keeps_look_direction_and_moves_center_with_camera(mode):
    cam = _camera(eye=(1.0, 1.0, 3.0), center=(0.2, 0.1, 0.0), mode=mode)
    rot, eye, center = cam.view[:3, :3].copy(), cam.position, cam.view_center.copy()
    nav.pan(cam, 0.1, -0.2, length_scale=2.0)
    np.testing.assert_allclose(cam.view[:3, :3], rot, atol=1e-15)
    shift = cam.position - eye
    np.testing.assert_allclose(cam.view_center - center, shift, atol=1e-12)
    # The shift lies in the view plane.
    assert abs(np.dot(shift, cam.look_dir)) < 1e-12
    assert np.linalg.norm(shift) > 0


def test_pan_perspective_scales_with_distance_in_closed_form():
    cam = _camera(eye=(0.0, 0.0, 4.0))
    cam.set_window_size(200, 100)
    nav.pan(cam, 0.25, 0.5, length_scale=1.0)
    height = 2 * 4.0 * math.tan(math.radians(45.0) / 2)
    width = 2 * height
    # Drag right and down: the scene follows, so the camera moves left and up.
    np.testing.assert_allclose(cam.position, [-0.25 * width, 0.5 * height, 4.0], atol=1e-12)
    np.testing.assert_allclose(cam.view_center, [-0.25 * width, 0.5 * height, 0.0], atol=1e-12)


def test_pan_perspective_is_proportional_to_distance():
    near, far = _camera(eye=(0, 0, 2.0)), _camera(eye=(0, 0, 6.0))
    nav.pan(near, 0.1, 0.0, 1.0)
    nav.pan(far, 0.1, 0.0, 1.0)
    assert abs(far.position[0]) == pytest.approx(3 * abs(near.position[0]))


def test_pan_orthographic_uses_visible_height():
    cam = _camera(eye=(0.0, 0.0, 4.0), mode="orthographic")
    cam.set_window_size(100, 100)
    nav.pan(cam, 0.0, 0.5, length_scale=2.0)
    height = 2 * 2 * 2.0 * math.tan(math.radians(45.0) / 2)
    np.testing.assert_allclose(cam.position, [0.0, 0.5 * height, 4.0], atol=1e-12)


# --- zoom -------------------------------------------------------------------------------

def test_zoom_moves_along_look_direction():
    cam = _camera(eye=(1.0, 2.0, 5.0), center=(0.0, 0.5, 0.0))
    look, eye, rot = cam.look_dir.copy(), cam.position, cam.view[:3, :3].copy()
    nav.zoom(cam, 1.0, length_scale=2.0)
    step = cam.position - eye
    np.testing.assert_allclose(step, nav.ZOOM_STEP * 2.0 * look, atol=1e-12)
    np.testing.assert_allclose(cam.view[:3, :3], rot, atol=1e-15)
    # Zooming out by the same amount comes back.
    nav.zoom(cam, -1.0, length_scale=2.0)
    np.testing.assert_allclose(cam.position, eye, atol=1e-12)


def test_zoom_never_passes_the_view_center():
    cam = _camera(eye=(0.0, 0.0, 3.0))
    for _ in range(200):
        nav.zoom(cam, 3.0, length_scale=1.0)
        assert cam.position[2] > 0
    assert np.all(np.isfinite(cam.view))
    # A single huge wheel jump does not pass it either.
    cam = _camera(eye=(0.0, 0.0, 3.0))
    nav.zoom(cam, 1e6, length_scale=1.0)
    assert 0 < cam.position[2] < 3.0
    np.testing.assert_allclose(cam.look_dir, [0, 0, -1], atol=1e-12)


def test_zoom_orthographic_changes_fov_not_position():
    cam = _camera(eye=(0.0, 0.0, 3.0), mode="orthographic")
    eye, fov = cam.position, cam.fov_deg
    nav.zoom(cam, 1.0, length_scale=1.0)
    np.testing.assert_allclose(cam.position, eye)
    assert cam.fov_deg < fov
    nav.zoom(cam, -1.0, length_scale=1.0)
    assert cam.fov_deg == pytest.approx(fov)
    for _ in range(100):
        nav.zoom(cam, 5.0, 1.0)
    assert cam.fov_deg == pytest.approx(nav.MIN_FOV)
    for _ in range(100):
        nav.zoom(cam, -5.0, 1.0)
    assert cam.fov_deg == pytest.approx(nav.MAX_FOV)


def test_zoom_ignores_zero_and_non_finite_amounts():
    cam = _camera()
    start = cam.view.copy()
    nav.zoom(cam, 0.0, 1.0)
    nav.zoom(cam, float("nan"), 1.0)
    nav.pan(cam, float("nan"), 0.0, 1.0)
    np.testing.assert_array_equal(cam.view, start)
