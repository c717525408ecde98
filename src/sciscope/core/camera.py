"""View and projection math (numpy only), with polyscope's conventions and defaults.

Matrices are float64, column-vector convention (``p_view = view @ p_world``). The projection
maps depth to [0, 1] as wgpu expects.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from .typing import FrontDir, ProjectionMode, UpDir
from .validation import check_enum, check_int, check_number, check_vec3

_AXES = {
    "x": np.array([1.0, 0.0, 0.0]),
    "y": np.array([0.0, 1.0, 0.0]),
    "z": np.array([0.0, 0.0, 1.0]),
}


def axis_vector(direction: str) -> np.ndarray:
    """'y_up' -> (0, 1, 0), 'neg_z_front' -> (0, 0, -1)."""
    neg = direction.startswith("neg_")
    letter = direction[4] if neg else direction[0]
    return -_AXES[letter] if neg else _AXES[letter].copy()


def look_at_matrix(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """World-to-view matrix of a camera at ``eye`` looking at ``target`` (view looks down -z)."""
    forward = target - eye
    norm = np.linalg.norm(forward)
    if norm == 0:
        raise ValueError("'camera_location' and 'target' must differ")
    forward = forward / norm
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-9:
        # Looking along the up direction: pick any perpendicular right vector.
        alt = np.array([1.0, 0.0, 0.0]) if abs(forward[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
        right = np.cross(forward, alt)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = right, true_up, -forward
    view[:3, 3] = -view[:3, :3] @ eye
    return view


@dataclass
class Camera:
    """The scene camera: view matrix, projection settings and window size."""

    view: np.ndarray = field(default_factory=lambda: np.eye(4))
    fov_deg: float = 45.0
    projection_mode: str = "perspective"
    near_clip_ratio: float = 0.005
    far_clip_ratio: float = 20.0
    width: int = 1280
    height: int = 720
    up_dir: str = "y_up"
    front_dir: str = "z_front"
    view_center: np.ndarray = field(default_factory=lambda: np.zeros(3))
    version: int = 0

    # --- derived quantities ---------------------------------------------------------
    @property
    def aspect(self) -> float:
        return self.width / max(self.height, 1)

    @property
    def position(self) -> np.ndarray:
        """Camera location in world coordinates."""
        rot = self.view[:3, :3]
        return -rot.T @ self.view[:3, 3]

    @property
    def look_dir(self) -> np.ndarray:
        return -self.view[2, :3]

    @property
    def camera_up(self) -> np.ndarray:
        return self.view[1, :3].copy()

    def clip_planes(self, length_scale: float) -> tuple[float, float]:
        """Near plane relative to the length scale; far plane relative to the distance
        from the camera to the view center (polyscope's 'center relative' mode)."""
        near = self.near_clip_ratio * length_scale
        dist = float(np.linalg.norm(self.position - self.view_center))
        far = self.far_clip_ratio * max(dist, length_scale * 1e-3)
        return near, max(far, near * 2.0)

    def projection(self, length_scale: float) -> np.ndarray:
        """Projection matrix (view space -> clip space, depth in [0, 1])."""
        near, far = self.clip_planes(length_scale)
        tan_half = math.tan(math.radians(self.fov_deg) / 2.0)
        proj = np.zeros((4, 4))
        if self.projection_mode == "perspective":
            proj[0, 0] = 1.0 / (tan_half * self.aspect)
            proj[1, 1] = 1.0 / tan_half
            proj[2, 2] = far / (near - far)
            proj[2, 3] = near * far / (near - far)
            proj[3, 2] = -1.0
        else:
            # Orthographic half height: 2 * L * tan(fov / 2), independent of the distance.
            half_h = ortho_half_height(self.fov_deg, length_scale)
            proj[0, 0] = 1.0 / (half_h * self.aspect)
            proj[1, 1] = 1.0 / half_h
            proj[2, 2] = 1.0 / (near - far)
            proj[2, 3] = near / (near - far)
            proj[3, 3] = 1.0
        return proj

    def frustum_planes(self, length_scale: float) -> np.ndarray:
        """(6, 4) world-space planes (a, b, c, d) of the view volume, normals pointing in
        and of unit length: a point p is inside where a p.x + b p.y + c p.z + d >= 0 for
        all six (left, right, bottom, top, near, far; depth in [0, 1])."""
        m = self.projection(length_scale) @ self.view
        planes = np.stack([m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[2],
                           m[3] - m[2]])
        return planes / np.linalg.norm(planes[:, :3], axis=1, keepdims=True)

    # --- setters ----------------------------------------------------------------------
    def set_view(self, view: np.ndarray) -> None:
        self.view = np.array(view, dtype=np.float64)
        self.version += 1

    def look_at(self, camera_location, target, up=None) -> None:
        eye = check_vec3("camera_location", camera_location)
        tgt = check_vec3("target", target)
        up_vec = axis_vector(self.up_dir) if up is None else check_vec3("up", up)
        self.set_view(look_at_matrix(eye, tgt, up_vec))
        self.view_center = tgt

    def look_at_dir(self, camera_location, frame_direction, up_dir) -> None:
        eye = check_vec3("camera_location", camera_location)
        d = check_vec3("frame_direction", frame_direction)
        if np.linalg.norm(d) == 0:
            raise ValueError("'frame_direction' must be nonzero")
        up_vec = check_vec3("up_dir", up_dir)
        self.set_view(look_at_matrix(eye, eye + d, up_vec))
        self.view_center = eye + d / np.linalg.norm(d)

    def set_projection_mode(self, mode: str) -> None:
        self.projection_mode = check_enum("mode", mode, ProjectionMode)
        self.version += 1

    def set_fov(self, fov_deg: float) -> None:
        self.fov_deg = check_number("fov", fov_deg, low=1.0, high=170.0)
        self.version += 1

    def set_window_size(self, width: int, height: int) -> None:
        # Check both before assigning either, so a bad height leaves the width alone.
        w = check_int("width", width, low=1, high=16384)
        self.height = check_int("height", height, low=1, high=16384)
        self.width = w
        self.version += 1

    def set_up_dir(self, up_dir: str) -> None:
        self.up_dir = check_enum("up_dir", up_dir, UpDir)
        if abs(np.dot(axis_vector(self.up_dir), axis_vector(self.front_dir))) > 0.5:
            self.front_dir = _ORTHOGONAL[self.up_dir[:-3]] + "_front"
        self.version += 1

    def set_front_dir(self, front_dir: str) -> None:
        self.front_dir = check_enum("front_dir", front_dir, FrontDir)
        if abs(np.dot(axis_vector(self.up_dir), axis_vector(self.front_dir))) > 0.5:
            self.up_dir = _ORTHOGONAL[self.front_dir[:-6]] + "_up"
        self.version += 1

    # --- home view --------------------------------------------------------------------
    def home_view(self, bbox_low: np.ndarray, bbox_high: np.ndarray, length_scale: float):
        """Polyscope's home view: from the front, slightly above, looking at the center."""
        center = 0.5 * (np.asarray(bbox_low) + np.asarray(bbox_high))
        up = axis_vector(self.up_dir)
        front = axis_vector(self.front_dir)
        if abs(np.dot(up, front)) > 0.01:
            front = np.roll(front, 1)
        eye = center + 0.1 * length_scale * up + 1.5 * length_scale * front
        return look_at_matrix(eye, center, up)

    def reset_to_home(self, bbox_low, bbox_high, length_scale) -> None:
        self.set_view(self.home_view(bbox_low, bbox_high, length_scale))
        self.view_center = 0.5 * (np.asarray(bbox_low) + np.asarray(bbox_high))
        self.fov_deg, self.near_clip_ratio, self.far_clip_ratio = 45.0, 0.005, 20.0

    # --- rays -------------------------------------------------------------------------
    def screen_coords_to_world_ray(self, screen_coords) -> np.ndarray:
        """Unit world-space direction through a pixel (x right, y down, in pixels)."""
        xy = np.asarray(screen_coords, dtype=np.float64).reshape(-1)
        if xy.shape != (2,) or not np.all(np.isfinite(xy)):
            raise ValueError("'screen_coords' must be two finite numbers (x, y) in pixels")
        ndc_x = 2.0 * xy[0] / self.width - 1.0
        ndc_y = 1.0 - 2.0 * xy[1] / self.height
        tan_half = math.tan(math.radians(self.fov_deg) / 2.0)
        rot = self.view[:3, :3]
        if self.projection_mode == "orthographic":
            return self.look_dir / np.linalg.norm(self.look_dir)
        d_view = np.array([ndc_x * tan_half * self.aspect, ndc_y * tan_half, -1.0])
        d_world = rot.T @ d_view
        return d_world / np.linalg.norm(d_world)

    # --- JSON (polyscope 2.6 keys; viewMat is row-major) ---------------------------------
    def to_json(self) -> str:
        return json.dumps(
            {
                "farClip": self.far_clip_ratio,
                "fov": self.fov_deg,
                "frontDir": _DIR_NAMES[self.front_dir],
                "navigateStyle": "Turntable",
                "nearClip": self.near_clip_ratio,
                "projectionMode": self.projection_mode.capitalize(),
                "upDir": _DIR_NAMES[self.up_dir],
                "viewCenter": [float(v) for v in self.view_center],
                "viewMat": [float(v) for v in self.view.reshape(-1)],
                "viewRelativeMode": "Center Relative",
                "windowHeight": self.height,
                "windowWidth": self.width,
            },
            sort_keys=True,
        )

    def from_json(self, text: str) -> None:
        """Apply a view written by :meth:`to_json` (or polyscope); missing keys are kept."""
        if not isinstance(text, str):
            raise TypeError("'json_str' must be a string")
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"'json_str' is not valid JSON: {exc}") from None
        if not isinstance(data, dict):
            raise ValueError("'json_str' must hold a JSON object")
        # As in polyscope, missing keys keep their current values.
        try:
            mat = np.asarray(data.get("viewMat", self.view), dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError("'viewMat' must hold 16 numbers") from None
        if mat.size != 16 or not np.all(np.isfinite(mat)):
            raise ValueError("'viewMat' must hold 16 finite numbers")
        fov = check_number("fov", data.get("fov", self.fov_deg), low=1.0, high=170.0)
        near = check_number("nearClip", data.get("nearClip", self.near_clip_ratio), low=0.0,
                            low_open=True)
        far = check_number("farClip", data.get("farClip", self.far_clip_ratio), low=0.0,
                           low_open=True)
        mode = str(data.get("projectionMode", self.projection_mode)).lower()
        if mode not in ("perspective", "orthographic"):
            raise ValueError(f"'projectionMode' must be Perspective or Orthographic, got {mode}")
        center = self.view_center
        if "viewCenter" in data:
            center = check_vec3("viewCenter", data["viewCenter"])
        width, height = self.width, self.height
        if "windowWidth" in data and "windowHeight" in data:
            width = check_int("windowWidth", data["windowWidth"], low=1)
            height = check_int("windowHeight", data["windowHeight"], low=1)
        up, front = self.up_dir, self.front_dir
        names = {v: k for k, v in _DIR_NAMES.items()}
        if data.get("upDir") in names:
            up = names[data["upDir"]]
        if data.get("frontDir") in names:
            front = names[data["frontDir"]]
        self.fov_deg, self.near_clip_ratio, self.far_clip_ratio = fov, near, far
        self.projection_mode, self.view_center = mode, center
        self.width, self.height, self.up_dir, self.front_dir = width, height, up, front
        self.set_view(mat.reshape(4, 4))


def ortho_half_height(fov_deg: float, length_scale: float) -> float:
    return 2.0 * length_scale * math.tan(math.radians(fov_deg) / 2.0)


_ORTHOGONAL = {"neg_x": "neg_y", "x": "y", "neg_y": "neg_z", "y": "z", "neg_z": "neg_x", "z": "x"}
_DIR_NAMES = {}
for _axis in ("x", "y", "z"):
    _DIR_NAMES[f"{_axis}_up"] = f"{_axis.upper()} Up"
    _DIR_NAMES[f"neg_{_axis}_up"] = f"Neg{_axis.upper()} Up"
    _DIR_NAMES[f"{_axis}_front"] = f"{_axis.upper()} Forward"
    _DIR_NAMES[f"neg_{_axis}_front"] = f"Neg{_axis.upper()} Forward"
