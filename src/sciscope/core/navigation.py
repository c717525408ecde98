"""Camera navigation from mouse input (numpy only): turntable orbit, pan and zoom.

Every function takes the :class:`~sciscope.core.camera.Camera` and deltas in normalized
window units: ``dx`` is a fraction of the window width (positive to the right), ``dy`` a
fraction of the window height (positive downward, as screen coordinates go). The camera is
edited in place through :meth:`Camera.set_view`, so its version counter moves on.

The speeds follow polyscope's turntable: dragging across the whole window width turns the
scene by 4 radians about the world up axis.
"""

from __future__ import annotations

import math

import numpy as np

from .camera import Camera, axis_vector, ortho_half_height

ORBIT_SPEED = 4.0
"""Radians of turn per window width (or height) of drag, as in polyscope."""

PITCH_LIMIT = math.radians(89.5)
"""Largest elevation of the look direction above or below the horizon."""

ZOOM_STEP = 0.1
"""Fraction of the length scale a perspective camera moves per wheel notch."""

MIN_FOV, MAX_FOV = 5.0, 160.0
"""Field-of-view range of the orthographic zoom (degrees), polyscope's."""


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """3x3 rotation by ``angle`` radians about the unit ``axis`` (right-hand rule)."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array([
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ])


def _orthonormal(rot: np.ndarray) -> np.ndarray:
    """The closest rotation to ``rot`` (keeps rounding from building up over many drags)."""
    u, _, vt = np.linalg.svd(rot)
    r = u @ vt
    if np.linalg.det(r) < 0:
        u[:, -1] *= -1
        r = u @ vt
    return r


def _view_from(rot_world_to_view: np.ndarray, eye: np.ndarray) -> np.ndarray:
    view = np.eye(4)
    view[:3, :3] = rot_world_to_view
    view[:3, 3] = -rot_world_to_view @ eye
    return view


def _center_distance(camera: Camera) -> float:
    return float(np.linalg.norm(camera.position - np.asarray(camera.view_center, float)))


def _is_finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def orbit(camera: Camera, dx: float, dy: float) -> None:
    """Turntable rotation about ``camera.view_center``.

    A horizontal drag turns the camera about the world up axis (``camera.up_dir``); a
    vertical drag pitches it about its horizontal right axis. The pitch is clamped so the
    look direction stays within :data:`PITCH_LIMIT` of the horizon: the camera never flips
    over a pole. The distance to the view center is preserved.
    """
    if not _is_finite(dx, dy) or (dx == 0 and dy == 0):
        return
    up = axis_vector(camera.up_dir)
    center = np.asarray(camera.view_center, dtype=np.float64)
    rot = camera.view[:3, :3]  # rows: right, up, back (world coordinates)
    eye = camera.position
    look = -rot[2] / np.linalg.norm(rot[2])
    cam_right = rot[0]

    # Pitch about the horizontal right axis, oriented like the camera's own right axis.
    right = np.cross(look, up)
    if np.linalg.norm(right) < 1e-9:  # looking straight along the up axis
        right = cam_right - np.dot(cam_right, up) * up
    right /= np.linalg.norm(right)
    sign = -1.0 if np.dot(right, cam_right) < 0 else 1.0
    right *= sign

    # Rotating the camera by +phi about ``right`` lifts the look direction by sign * phi.
    elevation = math.asin(float(np.clip(np.dot(look, up), -1.0, 1.0)))
    wanted = elevation - sign * ORBIT_SPEED * dy
    limit = max(PITCH_LIMIT, abs(elevation))  # a camera set beyond the limit may stay there
    wanted = min(max(wanted, -limit), limit)
    phi = sign * (wanted - elevation)

    # Dragging right turns the scene to the right: the camera turns the other way.
    theta = -ORBIT_SPEED * dx
    motion = _rotation(up, theta) @ _rotation(right, phi)  # camera motion in world space

    new_eye = center + motion @ (eye - center)
    new_rot = _orthonormal(rot @ motion.T)
    camera.set_view(_view_from(new_rot, new_eye))


def pan(camera: Camera, dx: float, dy: float, length_scale: float) -> None:
    """Move the camera and its view center in the view plane; the scene follows the cursor.

    In perspective the shift is scaled by the distance to the view center, so the point at
    the view center moves with the pointer; in orthographic mode by the visible height.
    """
    if not _is_finite(dx, dy, length_scale) or (dx == 0 and dy == 0):
        return
    ls = max(float(length_scale), 1e-12)
    if camera.projection_mode == "orthographic":
        height = 2.0 * ortho_half_height(camera.fov_deg, ls)
    else:
        dist = max(_center_distance(camera), 1e-3 * ls)
        height = 2.0 * dist * math.tan(math.radians(camera.fov_deg) / 2.0)
    width = height * camera.aspect
    rot = camera.view[:3, :3]
    shift = -dx * width * rot[0] + dy * height * rot[1]
    camera.view_center = np.asarray(camera.view_center, dtype=np.float64) + shift
    camera.set_view(_view_from(rot, camera.position + shift))


def zoom(camera: Camera, amount: float, length_scale: float) -> None:
    """Zoom in (``amount`` > 0, in wheel notches) or out (``amount`` < 0).

    In perspective the camera dollies along its look direction by
    ``ZOOM_STEP * length_scale`` per notch (polyscope's step), with smaller steps once it is
    closer than one length scale, so it approaches the view center but never reaches or
    passes it. In orthographic mode the field of view shrinks or grows instead.
    """
    if not _is_finite(amount, length_scale) or amount == 0:
        return
    ls = max(float(length_scale), 1e-12)
    if camera.projection_mode == "orthographic":
        half = math.tan(math.radians(camera.fov_deg) / 2.0)
        half *= math.exp(-ZOOM_STEP * max(min(amount, 50.0), -50.0))
        fov = math.degrees(2.0 * math.atan(half))
        camera.set_fov(min(max(fov, MIN_FOV), MAX_FOV))
        return
    rot = camera.view[:3, :3]
    look = -rot[2] / np.linalg.norm(rot[2])
    eye = camera.position
    center = np.asarray(camera.view_center, dtype=np.float64)
    # Distance to the view center along the look direction (the center may lie off-axis).
    ahead = float(np.dot(center - eye, look))
    if amount > 0:
        if ahead <= 0:
            return  # the view center is beside or behind the camera: nothing to approach
        step = ZOOM_STEP * amount * min(ls, ahead)
        step = min(step, 0.9 * ahead)  # never past the view center
    else:
        step = ZOOM_STEP * amount * ls
    camera.set_view(_view_from(rot, eye + step * look))


# --- navigation styles -------------------------------------------------------------------

NAVIGATION_STYLES = ("turntable", "free", "planar", "arcball", "first_person", "none")
"""The styles of :func:`set_navigation_style`, polyscope's ``NavigateStyle`` values."""

_STYLE_ALIASES = {"firstperson": "first_person", "first person": "first_person"}

FIRST_PERSON_STEP = 0.05
"""Fraction of the length scale a first-person key press moves the camera."""

FIRST_PERSON_KEYS = {
    "w": (1.0, 0.0, 0.0), "s": (-1.0, 0.0, 0.0),  # (forward, right, up)
    "d": (0.0, 1.0, 0.0), "a": (0.0, -1.0, 0.0),
    "e": (0.0, 0.0, 1.0), "q": (0.0, 0.0, -1.0),
}
"""First-person movement keys: W/S forward and back, A/D sideways, Q/E down and up."""


class _NavigationState:
    style = "turntable"


_nav = _NavigationState()


def set_navigation_style(style: str) -> None:
    """How mouse drags move the camera: one of :data:`NAVIGATION_STYLES`.

    'turntable' orbits about the view center keeping the up direction; 'free' rotates about
    the camera's own axes (no up lock); 'arcball' rotates as a virtual trackball under the
    pointer; 'planar' only pans and zooms; 'first_person' turns the camera in place (mouse
    look) and moves it with the W/A/S/D/Q/E keys; 'none' never moves the camera.
    Polyscope's spellings ('Turntable', 'FirstPerson', ...) are accepted too.

    Raises
    ------
    TypeError
        When ``style`` is not a string.
    ValueError
        When it names no style.
    """
    if not isinstance(style, str):
        raise TypeError(f"'style' must be a string, got {type(style).__name__}")
    key = style.strip().lower()
    key = _STYLE_ALIASES.get(key, key)
    if key not in NAVIGATION_STYLES:
        raise ValueError(f"'style' must be one of {list(NAVIGATION_STYLES)}, got {style!r}")
    _nav.style = key


def get_navigation_style() -> str:
    """The current navigation style (see :func:`set_navigation_style`)."""
    return _nav.style


def allows_zoom() -> bool:
    """Whether the wheel and zoom drags move the camera in the current style."""
    return _nav.style != "none"


def allows_pan() -> bool:
    """Whether pan drags move the camera in the current style."""
    return _nav.style != "none"


def _rotate_about_center(camera: Camera, motion: np.ndarray) -> None:
    """Move the camera by the world-space rotation ``motion`` about the view center."""
    center = np.asarray(camera.view_center, dtype=np.float64)
    rot = camera.view[:3, :3]
    new_eye = center + motion @ (camera.position - center)
    camera.set_view(_view_from(_orthonormal(rot @ motion.T), new_eye))


def free_rotate(camera: Camera, dx: float, dy: float) -> None:
    """Rotation about the view center around the camera's own up and right axes.

    Unlike :func:`orbit` nothing holds the world up direction: repeated drags can roll the
    camera and carry it over the poles.
    """
    if not _is_finite(dx, dy) or (dx == 0 and dy == 0):
        return
    rot = camera.view[:3, :3]
    motion = _rotation(rot[1], -ORBIT_SPEED * dx) @ _rotation(rot[0], -ORBIT_SPEED * dy)
    _rotate_about_center(camera, motion)


def _sphere_point(x: float, y: float) -> np.ndarray:
    """The trackball point under normalized window coordinates (x, y in [0, 1] from the top
    left), in view space: the unit sphere fills the window, outside it the rim."""
    u, v = 2.0 * x - 1.0, 1.0 - 2.0 * y
    r2 = u * u + v * v
    if r2 >= 1.0:
        n = math.sqrt(r2)
        return np.array([u / n, v / n, 0.0])
    return np.array([u, v, math.sqrt(1.0 - r2)])


def arcball(camera: Camera, x0: float, y0: float, x1: float, y1: float) -> None:
    """Virtual trackball: the scene turns as a sphere grabbed at (x0, y0) and dragged to
    (x1, y1) (normalized window coordinates from the top left) would.

    The sphere fills the window, so a drag from the center to the edge turns the scene by
    90 degrees.
    """
    if not _is_finite(x0, y0, x1, y1):
        return
    p0, p1 = _sphere_point(x0, y0), _sphere_point(x1, y1)
    axis = np.cross(p0, p1)
    n = float(np.linalg.norm(axis))
    if n < 1e-12:
        return
    angle = math.atan2(n, float(np.dot(p0, p1)))
    axis_world = camera.view[:3, :3].T @ (axis / n)
    _rotate_about_center(camera, _rotation(axis_world, -angle))  # the camera turns back


def first_person_look(camera: Camera, dx: float, dy: float) -> None:
    """Mouse look: turn the camera in place (yaw about the world up axis, pitch about its
    right axis, clamped at :data:`PITCH_LIMIT`); the view center stays in front of it."""
    if not _is_finite(dx, dy) or (dx == 0 and dy == 0):
        return
    eye = camera.position
    dist = max(_center_distance(camera), 1e-9)
    up = axis_vector(camera.up_dir)
    rot = camera.view[:3, :3]
    look = -rot[2] / np.linalg.norm(rot[2])
    elevation = math.asin(float(np.clip(np.dot(look, up), -1.0, 1.0)))
    wanted = min(max(elevation - ORBIT_SPEED * 0.5 * dy, -PITCH_LIMIT), PITCH_LIMIT)
    right = np.cross(look, up)
    if np.linalg.norm(right) < 1e-9:
        right = rot[0]
    right = right / np.linalg.norm(right)
    motion = _rotation(up, -ORBIT_SPEED * 0.5 * dx) @ _rotation(right, wanted - elevation)
    new_rot = _orthonormal(rot @ motion.T)
    camera.set_view(_view_from(new_rot, eye))
    camera.view_center = eye - new_rot[2] * dist


def first_person_move(camera: Camera, forward: float, right: float, up: float,
                      length_scale: float) -> None:
    """Move the camera (and its view center) along its look, right and up directions by
    ``FIRST_PERSON_STEP * length_scale`` per unit."""
    if not _is_finite(forward, right, up, length_scale):
        return
    rot = camera.view[:3, :3]
    step = FIRST_PERSON_STEP * max(float(length_scale), 1e-12)
    shift = step * (forward * -rot[2] + right * rot[0] + up * rot[1])
    if not np.any(shift):
        return
    camera.view_center = np.asarray(camera.view_center, dtype=np.float64) + shift
    camera.set_view(_view_from(rot, camera.position + shift))


def key_move(camera: Camera, key: str, length_scale: float) -> bool:
    """Apply a first-person movement key (see :data:`FIRST_PERSON_KEYS`); True if it moved.
    Does nothing outside the 'first_person' style."""
    if _nav.style != "first_person" or not isinstance(key, str):
        return False
    direction = FIRST_PERSON_KEYS.get(key.lower())
    if direction is None:
        return False
    first_person_move(camera, *direction, length_scale)
    return True


def rotate_drag(camera: Camera, x0: float, y0: float, x1: float, y1: float,
                length_scale: float) -> None:
    """A rotate drag (left button) from (x0, y0) to (x1, y1), normalized window coordinates
    from the top left, in the current navigation style ('planar' pans instead)."""
    dx, dy = x1 - x0, y1 - y0
    style = _nav.style
    if style == "turntable":
        orbit(camera, dx, dy)
    elif style == "free":
        free_rotate(camera, dx, dy)
    elif style == "arcball":
        arcball(camera, x0, y0, x1, y1)
    elif style == "first_person":
        first_person_look(camera, dx, dy)
    elif style == "planar":
        pan(camera, dx, dy, length_scale)


# --- flights -------------------------------------------------------------------------------

def _quat_from_matrix(m: np.ndarray) -> np.ndarray:
    w = math.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2.0
    x = math.copysign(math.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2.0,
                      m[2, 1] - m[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2.0,
                      m[0, 2] - m[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2.0,
                      m[1, 0] - m[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


def _matrix_from_quat(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def interpolate_view(view_a: np.ndarray, view_b: np.ndarray, t: float) -> np.ndarray:
    """The view matrix a fraction ``t`` in [0, 1] of the way from ``view_a`` to ``view_b``:
    the camera position moves on a straight line, its orientation turns on the shortest
    arc (quaternion slerp)."""
    t = min(max(float(t), 0.0), 1.0)
    ra, rb = _orthonormal(view_a[:3, :3]), _orthonormal(view_b[:3, :3])
    eye_a, eye_b = -ra.T @ view_a[:3, 3], -rb.T @ view_b[:3, 3]
    qa, qb = _quat_from_matrix(ra), _quat_from_matrix(rb)
    dot = float(np.dot(qa, qb))
    if dot < 0:
        qb, dot = -qb, -dot
    if dot > 0.9995:
        q = qa + t * (qb - qa)
    else:
        omega = math.acos(min(dot, 1.0))
        q = (math.sin((1 - t) * omega) * qa + math.sin(t * omega) * qb) / math.sin(omega)
    return _view_from(_matrix_from_quat(q), (1 - t) * eye_a + t * eye_b)
