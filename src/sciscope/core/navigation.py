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
