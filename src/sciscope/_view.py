"""Camera and view functions with polyscope's names."""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from .core.scene import scene
from .core.validation import as_array, check_bool, check_number


def _user_view() -> None:
    scene._home_pending = False


def _start_state(fly_to: bool) -> tuple[np.ndarray, np.ndarray] | None:
    """The camera before a view change, for a fly-to (the home view applied first)."""
    if not fly_to:
        return None
    scene.prepare_camera()
    return scene.camera.view.copy(), np.asarray(scene.camera.view_center, float).copy()


def _fly(fly_to: bool, start: tuple[np.ndarray, np.ndarray] | None) -> None:
    """After the camera was set: fly there from ``start`` in the window (else: jumped)."""
    from .app import flight

    if fly_to and start is not None:
        flight.fly_from(*start)
    else:
        flight.cancel()


def look_at(camera_location: Any, target: Any, fly_to: bool = False) -> None:
    """Place the camera at ``camera_location`` looking at ``target`` (up: the up direction)."""
    check_bool("fly_to", fly_to)
    start = _start_state(fly_to)
    scene.camera.look_at(camera_location, target)
    _user_view()
    _fly(fly_to, start)


def look_at_dir(camera_location: Any, target: Any, up_dir: Any, fly_to: bool = False) -> None:
    """Place the camera at ``camera_location`` looking along ``target`` with ``up_dir`` up."""
    check_bool("fly_to", fly_to)
    start = _start_state(fly_to)
    scene.camera.look_at_dir(camera_location, target, up_dir)
    _user_view()
    _fly(fly_to, start)


def set_view_projection_mode(mode: str) -> None:
    """'perspective' or 'orthographic'."""
    scene.camera.set_projection_mode(mode)


def get_view_projection_mode() -> str:
    return scene.camera.projection_mode


def set_vertical_fov_degrees(fov: float) -> None:
    scene.camera.set_fov(fov)


def get_vertical_fov_degrees() -> float:
    return scene.camera.fov_deg


def set_up_dir(up_dir: str) -> None:
    """'x_up', 'y_up', 'z_up' or their 'neg_' versions."""
    scene.camera.set_up_dir(up_dir)


def get_up_dir() -> str:
    return scene.camera.up_dir


def set_front_dir(front_dir: str) -> None:
    scene.camera.set_front_dir(front_dir)


def get_front_dir() -> str:
    return scene.camera.front_dir


def reset_camera_to_home_view() -> None:
    """Frame the scene as polyscope's home view does."""
    scene.reset_camera_to_home_view()


def set_camera_view_matrix(mat: Any) -> None:
    """Set the 4x4 world-to-camera matrix."""
    m = as_array("mat", mat, (4, 4), np.float64)
    scene.camera.set_view(m)
    _user_view()


def get_camera_view_matrix() -> np.ndarray:
    scene.prepare_camera()
    return scene.camera.view.copy()


def get_view_camera_position() -> np.ndarray:
    scene.prepare_camera()
    return scene.camera.position


def set_view_center(center: Any, fly_to: bool = False) -> None:
    """Turn the camera (in place) to look at ``center``, which becomes the view center."""
    check_bool("fly_to", fly_to)
    c = as_array("center", center, (3,), np.float64)  # (finite, or a ValueError)
    start = _start_state(fly_to)
    _look_from(scene.camera.position, c, "center", fly_to, start)


def _look_from(eye: np.ndarray, c: np.ndarray, name: str, fly_to: bool,
               start: tuple[np.ndarray, np.ndarray] | None) -> None:
    """Turn the camera at ``eye`` to the view center ``c`` (the argument ``name``), then
    fly there from ``start`` where asked."""
    if np.linalg.norm(c - eye) < 1e-12:
        raise ValueError(f"'{name}' must differ from the camera position")
    scene.camera.look_at(eye, c)
    _user_view()
    _fly(fly_to, start)


def get_view_center() -> np.ndarray:
    return scene.camera.view_center.copy()


def _finite_center(pos: Any) -> np.ndarray:
    return as_array("pos", pos, (3,), np.float64)  # (finite, or a ValueError naming 'pos')


def _set_center(c: np.ndarray) -> None:
    scene.camera.view_center = c
    scene.camera.version += 1


def set_view_center_raw(pos: Any) -> None:
    """Make ``pos`` the view center (what the camera orbits and zooms toward) and leave the
    camera where it is, even where it does not look at ``pos``."""
    c = _finite_center(pos)
    scene.prepare_camera()  # a pending home view would replace the center later
    _set_center(c)


def set_view_center_and_project(pos: Any) -> None:
    """Set the view center from ``pos``, moved where the navigation style needs it: in
    'turntable' onto the camera's line of sight, as far from the camera as ``pos`` is
    (the camera does not move); in the other styles ``pos`` itself."""
    from .core.navigation import get_navigation_style

    c = _finite_center(pos)
    scene.prepare_camera()
    cam = scene.camera
    if get_navigation_style() == "turntable":
        eye = cam.position
        look = cam.look_dir / np.linalg.norm(cam.look_dir)
        c = eye + look * float(np.linalg.norm(c - eye))
    _set_center(c)


def set_view_center_and_look_at(pos: Any, fly_to: bool = False) -> None:
    """Make ``pos`` the view center and turn the camera to it: from where it stands
    ('turntable', 'free', 'arcball', 'first_person'); in 'planar' the camera slides to
    face ``pos`` along the front direction; in 'none' the camera stays.

    Raises
    ------
    ValueError
        For a non-finite ``pos``, or one at the camera position.
    """
    from .core.camera import axis_vector
    from .core.navigation import get_navigation_style

    check_bool("fly_to", fly_to)
    c = _finite_center(pos)
    scene.prepare_camera()
    style = get_navigation_style()
    if style == "none":
        _set_center(c)
        return
    eye = scene.camera.position
    if style == "planar":
        front = axis_vector(scene.camera.front_dir)
        eye = c - front * float(np.dot(front, c - eye))
    _look_from(eye, c, "pos", fly_to, _start_state(fly_to))


def get_view_as_json() -> str:
    scene.prepare_camera()
    return scene.camera.to_json()


def set_view_from_json(json_str: str, fly_to: bool = False) -> None:
    check_bool("fly_to", fly_to)
    start = _start_state(fly_to)
    scene.camera.from_json(json_str)
    _user_view()
    _fly(fly_to, start)


set_view_as_json = set_view_from_json


def set_window_size(width: int, height: int) -> None:
    """Size of the window and of screenshots, in pixels; an open window is resized to it."""
    scene.camera.set_window_size(width, height)
    from .app.window import resize_open_window

    resize_open_window(width, height)
    engine = sys.modules.get("sciscope.render.engine")  # (no engine before it is imported)
    if engine is not None:
        engine.prepare_first_frame()


def get_window_size() -> tuple[int, int]:
    return scene.camera.width, scene.camera.height


def get_buffer_size() -> tuple[int, int]:
    return get_window_size()


def get_view_buffer_resolution() -> tuple[int, int]:
    """(width, height) in pixels of the image the view renders (screenshots' size).

    polyscope-py 2.6 returns the view's CameraParameters here (a slip in its wrapper);
    sciscope returns what the name says."""
    return scene.camera.width, scene.camera.height


def get_aspect_ratio_width_over_height() -> float:
    """The view's width divided by its height."""
    return float(scene.camera.aspect)


def screen_coords_to_world_ray(screen_coords: Any) -> np.ndarray:
    """Unit world direction of the view ray through a pixel (x, y from the top left)."""
    scene.prepare_camera()
    return scene.camera.screen_coords_to_world_ray(screen_coords)


def set_length_scale(length_scale: float) -> None:
    scene._user_length_scale = check_number("length_scale", length_scale, low=0.0, low_open=True)


def get_length_scale() -> float:
    return scene.length_scale


def set_bounding_box(low: Any, high: Any) -> None:
    lo = as_array("low", low, (3,), np.float64)
    hi = as_array("high", high, (3,), np.float64)
    if np.any(lo > hi):
        raise ValueError("'low' must be <= 'high' in every coordinate")
    scene._user_bbox = (lo, hi)


def update_scene_extents() -> None:
    """Recompute the scene's bounding box and length scale from the structures now (they
    are otherwise recomputed when a structure changes). Does nothing while
    ``set_automatically_compute_scene_extents(False)`` holds, as in polyscope."""
    if scene.automatically_compute_scene_extents:
        scene._extents_version = -1
        scene.extents()


def get_bounding_box() -> tuple[np.ndarray, np.ndarray]:
    low, high, _ = scene.extents()
    return low.copy(), high.copy()


def set_automatically_compute_scene_extents(b: bool) -> None:
    scene.automatically_compute_scene_extents = check_bool("b", b)
    if scene.automatically_compute_scene_extents:
        scene._user_bbox = None
        scene._user_length_scale = None
