"""Navigation styles, fly-to and the selection model: closed-form checks (no GPU)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.core import navigation as nav
from sciscope.core.camera import Camera, look_at_matrix


@pytest.fixture(autouse=True)
def _turntable_after():
    yield
    nav.set_navigation_style("turntable")
    ps.reset_selection()


def _camera(eye=(0.0, 0.5, 3.0), center=(0.0, 0.0, 0.0)) -> Camera:
    cam = Camera()
    cam.look_at(eye, center)
    return cam


def _angle(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    c = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(float(np.clip(c, -1, 1))))


def _drag(cam, x0, y0, x1, y1, ls=1.0):
    nav.rotate_drag(cam, x0, y0, x1, y1, ls)


def test_style_names_round_trip_and_polyscope_spellings():
    for style in nav.NAVIGATION_STYLES:
        ps.set_navigation_style(style)
        assert ps.get_navigation_style() == style
    ps.set_navigation_style("FirstPerson")
    assert ps.get_navigation_style() == "first_person"
    ps.set_navigation_style("Arcball")
    assert ps.get_navigation_style() == "arcball"


def test_bad_style_raises_and_keeps_the_style():
    ps.set_navigation_style("free")
    with pytest.raises(ValueError, match="style"):
        ps.set_navigation_style("orbitty")
    with pytest.raises(TypeError, match="style"):
        ps.set_navigation_style(3)
    assert ps.get_navigation_style() == "free"


def test_turntable_keeps_the_up_direction():
    nav.set_navigation_style("turntable")
    cam = _camera()
    for _ in range(5):
        _drag(cam, 0.5, 0.5, 0.63, 0.58)
    right = cam.view[0, :3]
    assert abs(right[1]) < 1e-9  # no roll: the right axis stays horizontal
    assert cam.camera_up[1] > 0


def test_free_rotation_rolls_off_the_up_direction_and_keeps_distance():
    nav.set_navigation_style("free")
    cam = _camera()
    d0 = np.linalg.norm(cam.position)
    for _ in range(5):
        _drag(cam, 0.5, 0.5, 0.6, 0.6)
    assert np.linalg.norm(cam.position) == pytest.approx(d0)
    assert abs(cam.view[0, 1]) > 1e-3  # the right axis tilted: no up lock
    # A pure horizontal drag turns about the camera's own up axis by ORBIT_SPEED * dx.
    cam = _camera()
    eye0, up0 = cam.position.copy(), cam.camera_up.copy()
    _drag(cam, 0.5, 0.5, 0.5 + 0.1, 0.5)
    assert _angle(eye0, cam.position) == pytest.approx(math.degrees(0.1 * nav.ORBIT_SPEED))
    np.testing.assert_allclose(cam.camera_up, up0, atol=1e-12)


def test_arcball_center_to_edge_is_a_quarter_turn():
    nav.set_navigation_style("arcball")
    cam = _camera(eye=(0.0, 0.0, 3.0))
    eye0 = cam.position.copy()
    _drag(cam, 0.5, 0.5, 1.0, 0.5)
    assert _angle(eye0, cam.position) == pytest.approx(90.0, abs=1e-9)
    assert np.linalg.norm(cam.position) == pytest.approx(3.0)
    # Dragging right turns the scene right: the camera goes to the scene's -x side.
    assert cam.position[0] < -2.99
    np.testing.assert_allclose(cam.camera_up, [0, 1, 0], atol=1e-12)
    # Halfway in to the edge: asin(0.5) = 30 degrees.
    cam = _camera(eye=(0.0, 0.0, 3.0))
    _drag(cam, 0.5, 0.5, 0.5, 0.75)
    assert _angle(eye0, cam.position) == pytest.approx(30.0, abs=1e-9)
    assert cam.position[1] > 0  # dragging down tips the scene toward the viewer's bottom


def test_planar_never_rotates():
    nav.set_navigation_style("planar")
    cam = _camera()
    rot0, eye0 = cam.view[:3, :3].copy(), cam.position.copy()
    _drag(cam, 0.5, 0.5, 0.7, 0.3)
    np.testing.assert_allclose(cam.view[:3, :3], rot0, atol=1e-12)
    assert np.linalg.norm(cam.position - eye0) > 1e-3  # it panned instead


def test_none_never_moves():
    nav.set_navigation_style("none")
    cam = _camera()
    view0 = cam.view.copy()
    _drag(cam, 0.5, 0.5, 0.9, 0.1)
    assert not nav.allows_pan() and not nav.allows_zoom()
    assert not nav.key_move(cam, "w", 1.0)
    np.testing.assert_array_equal(cam.view, view0)


def test_first_person_w_moves_along_the_look_direction():
    nav.set_navigation_style("first_person")
    cam = _camera()
    look = cam.look_dir / np.linalg.norm(cam.look_dir)
    eye0, center0 = cam.position.copy(), cam.view_center.copy()
    assert nav.key_move(cam, "W", 2.0)
    step = cam.position - eye0
    np.testing.assert_allclose(step, nav.FIRST_PERSON_STEP * 2.0 * look, atol=1e-12)
    np.testing.assert_allclose(cam.view_center - center0, step, atol=1e-12)
    assert nav.key_move(cam, "s", 2.0)
    np.testing.assert_allclose(cam.position, eye0, atol=1e-12)
    assert not nav.key_move(cam, "x", 2.0)


def test_first_person_look_turns_in_place():
    nav.set_navigation_style("first_person")
    cam = _camera()
    eye0 = cam.position.copy()
    look0 = cam.look_dir.copy()
    _drag(cam, 0.5, 0.5, 0.6, 0.5)
    np.testing.assert_allclose(cam.position, eye0, atol=1e-12)
    assert _angle(look0, cam.look_dir) > 1.0
    # The view center stays in front of the camera.
    to_center = cam.view_center - cam.position
    assert _angle(to_center, cam.look_dir) < 1e-6


def test_interpolate_view_ends_and_middle():
    a = look_at_matrix(np.array([0.0, 0, 3]), np.zeros(3), np.array([0.0, 1, 0]))
    b = look_at_matrix(np.array([3.0, 0, 0]), np.zeros(3), np.array([0.0, 1, 0]))
    np.testing.assert_allclose(nav.interpolate_view(a, b, 0.0), a, atol=1e-12)
    np.testing.assert_allclose(nav.interpolate_view(a, b, 1.0), b, atol=1e-12)
    mid = nav.interpolate_view(a, b, 0.5)
    rot = mid[:3, :3]
    np.testing.assert_allclose(rot @ rot.T, np.eye(3), atol=1e-12)
    look = -rot[2]
    assert _angle(look, [-1, 0, -1]) < 1e-6  # halfway between looking -z and -x


def test_fly_to_without_a_window_jumps():
    ps.register_point_cloud("pc", np.random.default_rng(0).normal(size=(20, 3)))
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0), fly_to=True)
    np.testing.assert_allclose(ps.get_view_camera_position(), [0, 0, 5], atol=1e-12)
    view = ps.get_view_as_json()
    ps.look_at((4.0, 1.0, 0.0), (0.0, 0.0, 0.0))
    ps.set_view_from_json(view, fly_to=True)
    np.testing.assert_allclose(ps.get_view_camera_position(), [0, 0, 5], atol=1e-9)
    ps.set_view_center((1.0, 0.0, 0.0), fly_to=True)
    np.testing.assert_allclose(ps.get_view_center(), [1, 0, 0])
    np.testing.assert_allclose(ps.get_view_camera_position(), [0, 0, 5], atol=1e-9)


def test_set_view_center_bad_input():
    with pytest.raises(ValueError, match="center"):
        ps.set_view_center((np.nan, 0.0, 0.0))
    with pytest.raises(TypeError, match="fly_to"):
        ps.set_view_center((1.0, 0.0, 0.0), fly_to="yes")


def test_selection_model_rows_and_quantity_values():
    from sciscope import _selection
    from sciscope.core.pick import PickResult

    pc = ps.register_point_cloud("cloud", np.eye(3))
    pc.add_scalar_quantity("temp", np.array([1.5, 2.5, 3.5]))
    assert ps.get_selection() is None
    hit = PickResult(is_hit=True, structure_name="cloud", structure_type="Point Cloud",
                     position=np.array([0.0, 1.0, 0.0]), depth=1.0, local_index=1,
                     structure_data={"index": 1})
    _selection.set_selection(hit)
    assert ps.get_selection() is hit
    rows = dict(_selection.selection_rows())
    assert rows["structure"] == "cloud"
    assert rows["index"] == "1"
    assert rows["temp"] == "2.5"
    _selection.set_selection(PickResult())  # a miss clears it
    assert ps.get_selection() is None
    _selection.set_selection(hit)
    ps.reset_selection()
    assert ps.get_selection() is None and _selection.selection_rows() == []
    with pytest.raises(TypeError, match="result"):
        _selection.set_selection("cloud")
