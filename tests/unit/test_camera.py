"""core/camera.py against polyscope 2.6.1's measured home views, projections and JSON."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.camera import Camera, axis_vector, look_at_matrix, ortho_half_height
from sciscope.core.scene import scene

ATOL = 1e-5
SQRT14 = math.sqrt(14.0)

# polyscope 2.6.1, points (0,0,0),(1,2,3), y_up / z_front
PS_VIEW_TWO_POINTS = np.array(
    [
        [1.0, 0.0, 0.0, -0.5],
        [0.0, 0.997785, -0.066519, -0.898007],
        [0.0, 0.066519, 0.997785, -7.188141],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
PS_VIEW_ONE_POINT = np.array(
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.997785, -0.066519, 0.0],
        [0.0, 0.066519, 0.997785, -0.0026038],
        [0.0, 0.0, 0.0, 1.0],
    ]
)


def _two_points():
    ps.register_point_cloud("pts", np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]))
    scene.prepare_camera()


# --- home view vs polyscope -------------------------------------------------------------


def test_home_view_two_points_matches_polyscope():
    _two_points()
    np.testing.assert_allclose(scene.camera.view, PS_VIEW_TWO_POINTS, atol=ATOL)
    np.testing.assert_allclose(scene.camera.position, [0.5, 1.374166, 7.112486], atol=ATOL)
    assert scene.length_scale == pytest.approx(3.741657, abs=1e-6)
    np.testing.assert_allclose(scene.camera.view_center, [0.5, 1.0, 1.5], atol=ATOL)


def test_home_view_public_getters_agree():
    _two_points()
    np.testing.assert_allclose(ps.get_camera_view_matrix(), PS_VIEW_TWO_POINTS, atol=ATOL)
    np.testing.assert_allclose(ps.get_view_camera_position(), [0.5, 1.374166, 7.112486], atol=ATOL)
    np.testing.assert_allclose(ps.get_view_center(), [0.5, 1.0, 1.5], atol=ATOL)


def test_home_view_distance_and_clip_planes_match_polyscope():
    _two_points()
    dist = np.linalg.norm(scene.camera.position - scene.camera.view_center)
    assert dist == pytest.approx(5.6250, abs=1e-4)
    near, far = scene.camera.clip_planes(scene.length_scale)
    assert near == pytest.approx(0.018708, abs=1e-6)
    assert far == pytest.approx(20.0 * dist)
    assert far == pytest.approx(112.5, rel=1e-4)


def test_home_view_pitch_is_atan_one_fifteenth_downward():
    _two_points()
    look = scene.camera.look_dir
    pitch = math.degrees(math.asin(-look[1] / np.linalg.norm(look)))
    assert pitch == pytest.approx(math.degrees(math.atan(0.1 / 1.5)), abs=1e-6)


def test_home_view_single_point_matches_polyscope():
    ps.register_point_cloud("one", np.zeros((1, 3)))
    scene.prepare_camera()
    low, high = ps.get_bounding_box()
    np.testing.assert_allclose(low, [-0.0005] * 3, atol=1e-9)
    np.testing.assert_allclose(high, [0.0005] * 3, atol=1e-9)
    assert ps.get_length_scale() == pytest.approx(0.0017320, abs=1e-7)
    np.testing.assert_allclose(scene.camera.position, [0.0, 0.00017321, 0.00259808], atol=1e-8)
    np.testing.assert_allclose(scene.camera.view, PS_VIEW_ONE_POINT, atol=ATOL)


def test_empty_scene_extents_and_home_view():
    low, high = ps.get_bounding_box()
    np.testing.assert_array_equal(low, [-1, -1, -1])
    np.testing.assert_array_equal(high, [1, 1, 1])
    assert ps.get_length_scale() == pytest.approx(2.0 * math.sqrt(3.0))
    ps.reset_camera_to_home_view()
    np.testing.assert_allclose(scene.camera.position, [0.0, 0.34641, 5.19615], atol=ATOL)
    assert scene.camera.view[2, 3] == pytest.approx(-5.207686, abs=ATOL)


def test_home_view_is_not_redone_after_the_first_framing():
    _two_points()
    first = scene.camera.view.copy()
    ps.register_point_cloud("far", np.array([[100.0, 0.0, 0.0]]))
    scene.prepare_camera()
    np.testing.assert_array_equal(scene.camera.view, first)
    ps.reset_camera_to_home_view()
    assert not np.allclose(scene.camera.view, first)


def test_reset_home_restores_fov_and_clip_ratios():
    _two_points()
    ps.set_vertical_fov_degrees(60.0)
    scene.camera.near_clip_ratio = 0.1
    ps.reset_camera_to_home_view()
    assert ps.get_vertical_fov_degrees() == 45.0
    assert scene.camera.near_clip_ratio == 0.005
    assert scene.camera.far_clip_ratio == 20.0


def test_default_camera_settings_match_polyscope():
    cam = Camera()
    assert cam.fov_deg == 45.0
    assert (cam.width, cam.height) == (1280, 720)
    assert cam.up_dir == "y_up" and cam.front_dir == "z_front"
    assert cam.projection_mode == "perspective"
    assert ps.get_window_size() == (1280, 720)


# --- up / front directions --------------------------------------------------------------


def test_axis_vector():
    np.testing.assert_array_equal(axis_vector("y_up"), [0, 1, 0])
    np.testing.assert_array_equal(axis_vector("neg_z_front"), [0, 0, -1])
    np.testing.assert_array_equal(axis_vector("neg_x_up"), [-1, 0, 0])


def test_set_up_dir_z_switches_front_to_x():
    ps.set_up_dir("z_up")
    assert ps.get_up_dir() == "z_up"
    assert ps.get_front_dir() == "x_front"


@pytest.mark.parametrize(
    "up,front",
    [
        ("x_up", "y_front"),
        ("neg_x_up", "neg_y_front"),
        ("neg_y_up", "neg_z_front"),
        ("neg_z_up", "neg_x_front"),
    ],
)
def test_set_up_dir_parallel_front_uses_polyscope_pairs(up, front):
    scene.camera.front_dir = up.replace("_up", "_front")  # front parallel to the new up
    ps.set_up_dir(up)
    assert ps.get_front_dir() == front


def test_set_up_dir_keeps_a_compatible_front():
    ps.set_up_dir("x_up")  # z_front stays
    assert ps.get_front_dir() == "z_front"


def test_home_view_z_up():
    _two_points()
    ps.set_up_dir("z_up")
    ps.reset_camera_to_home_view()
    c = np.array([0.5, 1.0, 1.5])
    L = SQRT14
    np.testing.assert_allclose(
        scene.camera.position, c + np.array([1.5 * L, 0.0, 0.1 * L]), atol=ATOL
    )
    assert scene.camera.camera_up[2] > 0.99


def test_bad_directions_raise_and_leave_state():
    with pytest.raises(ValueError, match="'up_dir'"):
        ps.set_up_dir("up")
    with pytest.raises(ValueError, match="'front_dir'"):
        ps.set_front_dir("z_up")
    assert ps.get_up_dir() == "y_up" and ps.get_front_dir() == "z_front"


# --- look_at ----------------------------------------------------------------------------


def test_look_at_matrix_basic():
    view = look_at_matrix(np.array([0.0, 0.0, 5.0]), np.zeros(3), np.array([0.0, 1.0, 0.0]))
    expect = np.eye(4)
    expect[2, 3] = -5.0
    np.testing.assert_allclose(view, expect, atol=1e-12)


def test_look_at_matrix_is_rigid_and_maps_target_onto_minus_z():
    eye, tgt = np.array([3.0, -2.0, 7.0]), np.array([1.0, 1.0, -1.0])
    view = look_at_matrix(eye, tgt, np.array([0.0, 1.0, 0.0]))
    rot = view[:3, :3]
    np.testing.assert_allclose(rot @ rot.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(rot) == pytest.approx(1.0)
    p = view @ np.append(tgt, 1.0)
    np.testing.assert_allclose(p[:2], 0.0, atol=1e-12)
    assert p[2] == pytest.approx(-np.linalg.norm(tgt - eye))
    np.testing.assert_allclose(view @ np.append(eye, 1.0), [0, 0, 0, 1], atol=1e-12)


def test_look_at_matrix_along_up_is_still_valid():
    view = look_at_matrix(np.array([0.0, 5.0, 0.0]), np.zeros(3), np.array([0.0, 1.0, 0.0]))
    assert np.all(np.isfinite(view))
    np.testing.assert_allclose(view[:3, :3] @ view[:3, :3].T, np.eye(3), atol=1e-12)


def test_ps_look_at():
    ps.look_at((1.0, 2.0, 10.0), (1.0, 2.0, 0.0))
    np.testing.assert_allclose(scene.camera.position, [1, 2, 10], atol=1e-12)
    np.testing.assert_allclose(scene.camera.look_dir, [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(scene.camera.camera_up, [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(ps.get_view_center(), [1, 2, 0])


def test_ps_look_at_is_kept_when_structures_are_added():
    ps.look_at((0.0, 0.0, 10.0), (0.0, 0.0, 0.0))
    ps.register_point_cloud("pts", np.random.default_rng(0).random((5, 3)))
    np.testing.assert_allclose(ps.get_view_camera_position(), [0, 0, 10], atol=1e-12)


def test_ps_look_at_dir():
    ps.look_at_dir((1.0, 2.0, 3.0), (0.0, 0.0, -2.0), (1.0, 0.0, 0.0))
    np.testing.assert_allclose(scene.camera.position, [1, 2, 3], atol=1e-12)
    np.testing.assert_allclose(scene.camera.look_dir, [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(scene.camera.camera_up, [1, 0, 0], atol=1e-12)


def test_look_at_bad_input():
    before = scene.camera.view.copy()
    with pytest.raises(ValueError, match="'camera_location'"):
        ps.look_at((1.0, 2.0), (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="'target'"):
        ps.look_at((1.0, 2.0, 3.0), (0.0, np.nan, 0.0))
    with pytest.raises(ValueError):
        ps.look_at((1.0, 2.0, 3.0), (1.0, 2.0, 3.0))
    with pytest.raises(TypeError, match="'fly_to'"):
        ps.look_at((1.0, 2.0, 3.0), (0.0, 0.0, 0.0), fly_to="yes")
    with pytest.raises(ValueError, match="'frame_direction'"):
        ps.look_at_dir((1.0, 2.0, 3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    np.testing.assert_array_equal(scene.camera.view, before)


def test_set_camera_view_matrix():
    m = np.eye(4)
    m[:3, 3] = [0.0, 0.0, -4.0]
    ps.set_camera_view_matrix(m)
    np.testing.assert_allclose(ps.get_camera_view_matrix(), m)
    np.testing.assert_allclose(ps.get_view_camera_position(), [0, 0, 4])
    with pytest.raises(ValueError, match="'mat'"):
        ps.set_camera_view_matrix(np.eye(3))
    np.testing.assert_allclose(ps.get_camera_view_matrix(), m)


# --- projection ---------------------------------------------------------------------------


def _clip(proj, p_view):
    c = proj @ np.append(p_view, 1.0)
    return c[:3] / c[3]


def test_perspective_depth_is_zero_at_near_one_at_far_and_monotonic():
    cam = Camera()
    L = 2.0
    cam.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    near, far = cam.clip_planes(L)
    proj = cam.projection(L)
    assert _clip(proj, [0, 0, -near])[2] == pytest.approx(0.0, abs=1e-9)
    assert _clip(proj, [0, 0, -far])[2] == pytest.approx(1.0, abs=1e-9)
    ds = np.geomspace(near, far, 50)
    depths = np.array([_clip(proj, [0, 0, -d])[2] for d in ds])
    assert np.all((depths >= -1e-12) & (depths <= 1 + 1e-12))
    assert np.all(np.diff(depths) > 0)


def test_perspective_vertical_fov():
    cam = Camera()
    proj = cam.projection(1.0)
    d = 2.0
    top = d * math.tan(math.radians(45.0) / 2.0)
    assert _clip(proj, [0, top, -d])[1] == pytest.approx(1.0)
    right = top * 1280 / 720
    assert _clip(proj, [right, 0, -d])[0] == pytest.approx(1.0)
    cam.set_fov(90.0)
    assert _clip(cam.projection(1.0), [0, d, -d])[1] == pytest.approx(1.0)


def test_orthographic_half_height_is_2_L_tan_half_fov():
    L = 3.0
    half = ortho_half_height(45.0, L)
    assert half == pytest.approx(2.0 * L * math.tan(math.radians(22.5)))
    cam = Camera()
    cam.set_projection_mode("orthographic")
    cam.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    proj = cam.projection(L)
    assert proj[3, 3] == 1.0 and proj[3, 2] == 0.0
    # independent of the distance along the view axis
    for d in (0.5, 2.0, 10.0):
        assert _clip(proj, [0.0, half, -d])[1] == pytest.approx(1.0)
        assert _clip(proj, [half * cam.aspect, 0.0, -d])[0] == pytest.approx(1.0)
    near, far = cam.clip_planes(L)
    assert _clip(proj, [0, 0, -near])[2] == pytest.approx(0.0, abs=1e-9)
    assert _clip(proj, [0, 0, -far])[2] == pytest.approx(1.0, abs=1e-9)


def test_projection_mode_setter():
    ps.set_view_projection_mode("orthographic")
    assert ps.get_view_projection_mode() == "orthographic"
    with pytest.raises(ValueError, match="'mode'"):
        ps.set_view_projection_mode("fisheye")
    assert ps.get_view_projection_mode() == "orthographic"


def test_fov_and_window_setters_validate():
    ps.set_vertical_fov_degrees(30)
    assert ps.get_vertical_fov_degrees() == 30.0
    with pytest.raises(ValueError, match="'fov'"):
        ps.set_vertical_fov_degrees(0.0)
    with pytest.raises(TypeError, match="'fov'"):
        ps.set_vertical_fov_degrees("45")
    assert ps.get_vertical_fov_degrees() == 30.0
    ps.set_window_size(640, 480)
    assert ps.get_window_size() == (640, 480)
    with pytest.raises(TypeError, match="'width'"):
        ps.set_window_size(640.0, 480)
    with pytest.raises(ValueError, match="'height'"):
        ps.set_window_size(640, 0)
    assert ps.get_window_size() == (640, 480)


# --- rays ---------------------------------------------------------------------------------


def test_center_pixel_ray_is_the_look_direction():
    _two_points()
    w, h = ps.get_window_size()
    ray = ps.screen_coords_to_world_ray((w / 2, h / 2))
    look = scene.camera.look_dir / np.linalg.norm(scene.camera.look_dir)
    np.testing.assert_allclose(ray, look, atol=1e-12)
    assert np.linalg.norm(ray) == pytest.approx(1.0)


def test_top_edge_ray_is_half_fov_above_center():
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    w, h = ps.get_window_size()
    top = ps.screen_coords_to_world_ray((w / 2, 0))
    assert top[1] > 0  # pixel y grows downward
    angle = math.degrees(math.acos(np.clip(np.dot(top, [0, 0, -1]), -1, 1)))
    assert angle == pytest.approx(22.5, abs=1e-9)
    left = ps.screen_coords_to_world_ray((0, h / 2))
    assert left[0] < 0


def test_orthographic_rays_are_parallel():
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    ps.set_view_projection_mode("orthographic")
    np.testing.assert_allclose(ps.screen_coords_to_world_ray((0, 0)), [0, 0, -1], atol=1e-12)


def test_screen_ray_bad_input():
    with pytest.raises(ValueError, match="'screen_coords'"):
        ps.screen_coords_to_world_ray((1.0, 2.0, 3.0))
    with pytest.raises(ValueError, match="'screen_coords'"):
        ps.screen_coords_to_world_ray((np.nan, 2.0))


# --- JSON ---------------------------------------------------------------------------------

PS_KEYS = {
    "farClip", "fov", "frontDir", "navigateStyle", "nearClip", "projectionMode", "upDir",
    "viewCenter", "viewMat", "viewRelativeMode", "windowHeight", "windowWidth",
}  # fmt: skip


def test_view_json_has_polyscope_keys_and_values():
    _two_points()
    text = ps.get_view_as_json()
    data = json.loads(text)
    assert set(data) == PS_KEYS
    assert list(data) == sorted(data)  # nlohmann sorts keys
    assert data["fov"] == 45.0
    assert data["nearClip"] == pytest.approx(0.005)
    assert data["farClip"] == 20.0
    assert data["projectionMode"] == "Perspective"
    assert data["navigateStyle"] == "Turntable"
    assert data["upDir"] == "Y Up"
    assert data["frontDir"] == "Z Forward"
    assert data["viewRelativeMode"] == "Center Relative"
    assert data["windowWidth"] == 1280 and data["windowHeight"] == 720
    assert isinstance(data["windowWidth"], int)
    np.testing.assert_allclose(data["viewCenter"], [0.5, 1.0, 1.5], atol=ATOL)
    # row-major: flat[4*i + j] = M[i][j]
    mat = np.array(data["viewMat"]).reshape(4, 4)
    np.testing.assert_allclose(mat, PS_VIEW_TWO_POINTS, atol=ATOL)
    np.testing.assert_allclose(np.linalg.inv(mat)[:3, 3], [0.5, 1.374166, 7.112486], atol=ATOL)


def test_view_json_direction_names():
    ps.set_up_dir("z_up")
    data = json.loads(ps.get_view_as_json())
    assert data["upDir"] == "Z Up" and data["frontDir"] == "X Forward"
    ps.set_up_dir("neg_y_up")
    ps.set_view_projection_mode("orthographic")
    data = json.loads(ps.get_view_as_json())
    assert data["upDir"] == "NegY Up"
    assert data["projectionMode"] == "Orthographic"


def test_view_json_round_trip():
    _two_points()
    ps.look_at((3.0, 4.0, 5.0), (0.5, 1.0, 1.5))
    ps.set_view_projection_mode("orthographic")
    ps.set_window_size(800, 600)
    ps.set_vertical_fov_degrees(50.0)
    saved = ps.get_view_as_json()
    view = scene.camera.view.copy()

    ps.reset_camera_to_home_view()
    ps.set_view_projection_mode("perspective")
    ps.set_window_size(300, 200)
    assert not np.allclose(scene.camera.view, view)

    ps.set_view_from_json(saved)
    np.testing.assert_allclose(scene.camera.view, view, atol=1e-12)
    np.testing.assert_allclose(ps.get_view_camera_position(), [3, 4, 5], atol=1e-9)
    assert ps.get_view_projection_mode() == "orthographic"
    assert ps.get_window_size() == (800, 600)
    assert ps.get_vertical_fov_degrees() == 50.0
    np.testing.assert_allclose(ps.get_view_center(), [0.5, 1.0, 1.5])
    assert json.loads(ps.get_view_as_json()) == json.loads(saved)


def test_view_json_reads_polyscope_text():
    text = json.dumps(
        {
            "farClip": 20.0, "fov": 45.0, "frontDir": "Z Forward", "navigateStyle": "Turntable",
            "nearClip": 0.00499999988824129, "projectionMode": "Perspective", "upDir": "Y Up",
            "viewCenter": [0.5, 1.0, 1.5], "viewMat": PS_VIEW_TWO_POINTS.reshape(-1).tolist(),
            "viewRelativeMode": "Center Relative", "windowHeight": 720, "windowWidth": 1280,
        }
    )  # fmt: skip
    ps.set_view_from_json(text)
    np.testing.assert_allclose(ps.get_camera_view_matrix(), PS_VIEW_TWO_POINTS)
    np.testing.assert_allclose(ps.get_view_camera_position(), [0.5, 1.374166, 7.112486], atol=ATOL)


def test_view_json_missing_keys_are_kept():
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    view = scene.camera.view.copy()
    ps.set_view_from_json(json.dumps({"projectionMode": "Orthographic"}))
    assert ps.get_view_projection_mode() == "orthographic"
    np.testing.assert_array_equal(scene.camera.view, view)
    assert ps.get_window_size() == (1280, 720)


@pytest.mark.parametrize(
    "text",
    [
        "not json",
        "[1, 2, 3]",
        '{"viewMat": [1, 2, 3]}',
        '{"viewMat": "abc"}',
        json.dumps({"viewMat": [float("nan")] * 16}),
        json.dumps({"viewMat": np.eye(4).reshape(-1).tolist(), "projectionMode": "Fisheye"}),
        json.dumps({"viewMat": np.eye(4).reshape(-1).tolist(), "fov": "wide"}),
        json.dumps({"viewMat": np.eye(4).reshape(-1).tolist(), "nearClip": -1.0}),
    ],
)
def test_bad_view_json_raises_value_error_and_changes_nothing(text):
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    before = ps.get_view_as_json()
    with pytest.raises((ValueError, TypeError)):
        ps.set_view_from_json(text)
    assert ps.get_view_as_json() == before


def test_bad_view_json_not_json_is_value_error():
    with pytest.raises(ValueError, match="json"):
        ps.set_view_from_json("{oops")
    with pytest.raises(TypeError):
        ps.set_view_from_json(42)


def test_set_view_as_json_alias():
    assert ps.set_view_as_json is ps.set_view_from_json


def test_set_front_dir_parallel_to_up_moves_up():
    ps.set_front_dir("y_front")
    assert ps.get_front_dir() == "y_front"
    up = axis_vector(ps.get_up_dir())
    assert abs(np.dot(up, axis_vector("y_front"))) < 0.5
