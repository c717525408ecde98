"""Camera intrinsics, extrinsics and their pair, as polyscope-py 2.x has them (numpy only).

Conventions are polyscope's (and the scene camera's): the extrinsic matrix ``E`` maps world
to camera coordinates, column vectors, and the camera looks down its -z axis with +y up
and +x right.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np

from .validation import as_array, check_enum, check_int, check_number, check_vec3


def _unit(name: str, v: Any) -> np.ndarray:
    vec = check_vec3(name, v)
    n = float(np.linalg.norm(vec))
    if n == 0.0:
        raise ValueError(f"'{name}' must be a nonzero vector")
    return vec / n


class CameraIntrinsics:
    """Field of view and aspect ratio (width / height); give any two of the three.

    Raises
    ------
    ValueError
        When fewer than two are given, or the values are out of range or inconsistent.
    """

    def __init__(self, fov_vertical_deg: float | None = None,
                 fov_horizontal_deg: float | None = None, aspect: float | None = None):
        given = [v is not None for v in (fov_vertical_deg, fov_horizontal_deg, aspect)]
        if sum(given) < 2:
            raise ValueError("CameraIntrinsics needs two of 'fov_vertical_deg', "
                             "'fov_horizontal_deg' and 'aspect'")
        fv = fh = asp = None
        if fov_vertical_deg is not None:
            fv = check_number("fov_vertical_deg", fov_vertical_deg, low=0.0, high=179.9,
                              low_open=True)
        if fov_horizontal_deg is not None:
            fh = check_number("fov_horizontal_deg", fov_horizontal_deg, low=0.0, high=179.9,
                              low_open=True)
        if aspect is not None:
            asp = check_number("aspect", aspect, low=0.0, low_open=True)
        if fv is not None and fh is not None:
            derived = _tan_half(fh) / _tan_half(fv)
            if asp is not None and not math.isclose(asp, derived, rel_tol=1e-4):
                raise ValueError(f"'aspect' {asp} disagrees with the two fields of view "
                                 f"(which give {derived:.6g})")
            asp = derived
        elif fv is None:
            fv = math.degrees(2.0 * math.atan(_tan_half(fh) / asp))
        self._fov_v = float(fv)
        self._aspect = float(asp)

    @staticmethod
    def from_FoV_deg_vertical_and_aspect(fov_vert_deg: float, aspect: float) -> CameraIntrinsics:
        return CameraIntrinsics(fov_vertical_deg=fov_vert_deg, aspect=aspect)

    @staticmethod
    def from_FoV_deg_horizontal_and_aspect(fov_horz_deg: float, aspect: float):
        return CameraIntrinsics(fov_horizontal_deg=fov_horz_deg, aspect=aspect)

    @staticmethod
    def from_FoV_deg_horizontal_and_vertical(fov_horz_deg: float, fov_vert_deg: float):
        return CameraIntrinsics(fov_vertical_deg=fov_vert_deg, fov_horizontal_deg=fov_horz_deg)

    def get_fov_vertical_deg(self) -> float:
        return self._fov_v

    def get_fov_horizontal_deg(self) -> float:
        return math.degrees(2.0 * math.atan(_tan_half(self._fov_v) * self._aspect))

    def get_aspect(self) -> float:
        return self._aspect

    def __repr__(self) -> str:
        return f"CameraIntrinsics(fov_vertical_deg={self._fov_v:.4g}, aspect={self._aspect:.4g})"


def _tan_half(deg: float) -> float:
    return math.tan(math.radians(deg) / 2.0)


class CameraExtrinsics:
    """Camera pose: ``root`` + ``look_dir`` + ``up_dir`` (all three), or a 4x4 ``mat`` (E).

    ``up_dir`` need not be orthogonal to ``look_dir``; it is orthogonalized.

    Raises
    ------
    ValueError
        For a mix of the two forms, a missing vector, parallel look/up directions or a
        matrix that is not a rigid world-to-camera transform.
    """

    def __init__(self, root: Any = None, look_dir: Any = None, up_dir: Any = None,
                 mat: Any = None):
        vectors = (root, look_dir, up_dir)
        if mat is not None:
            if any(v is not None for v in vectors):
                raise ValueError("CameraExtrinsics takes either 'mat' or 'root', 'look_dir' "
                                 "and 'up_dir', not both")
            E = as_array("mat", mat, (4, 4), np.float64)
            if not np.allclose(E[3], (0, 0, 0, 1)) or not np.allclose(
                    E[:3, :3] @ E[:3, :3].T, np.eye(3), atol=1e-4):
                raise ValueError("'mat' must be a rigid world-to-camera matrix (orthonormal "
                                 "rotation, last row (0, 0, 0, 1))")
            self._E = E
            return
        if any(v is None for v in vectors):
            raise ValueError("CameraExtrinsics needs 'root', 'look_dir' and 'up_dir' (or 'mat')")
        eye = check_vec3("root", root)
        look = _unit("look_dir", look_dir)
        up = _unit("up_dir", up_dir)
        right = np.cross(look, up)
        if np.linalg.norm(right) < 1e-6:
            raise ValueError("'look_dir' and 'up_dir' must not be parallel")
        right /= np.linalg.norm(right)
        true_up = np.cross(right, look)
        E = np.eye(4)
        E[0, :3], E[1, :3], E[2, :3] = right, true_up, -look
        E[:3, 3] = -E[:3, :3] @ eye
        self._E = E

    @staticmethod
    def from_vectors(root: Any, look_dir: Any, up_dir: Any) -> CameraExtrinsics:
        return CameraExtrinsics(root=root, look_dir=look_dir, up_dir=up_dir)

    @staticmethod
    def from_matrix(mat: Any) -> CameraExtrinsics:
        return CameraExtrinsics(mat=mat)

    def get_E(self) -> np.ndarray:
        """(4, 4) world-to-camera matrix."""
        return self._E.copy()

    get_view_mat = get_E

    def get_R(self) -> np.ndarray:
        """(3, 3) rotation of the world-to-camera matrix."""
        return self._E[:3, :3].copy()

    def get_T(self) -> np.ndarray:
        """(3,) translation of the world-to-camera matrix."""
        return self._E[:3, 3].copy()

    def get_position(self) -> np.ndarray:
        return -self._E[:3, :3].T @ self._E[:3, 3]

    get_root = get_position

    def get_look_dir(self) -> np.ndarray:
        return -self._E[2, :3].copy()

    def get_up_dir(self) -> np.ndarray:
        return self._E[1, :3].copy()

    def get_right_dir(self) -> np.ndarray:
        return self._E[0, :3].copy()

    def get_camera_frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(look_dir, up_dir, right_dir)."""
        return self.get_look_dir(), self.get_up_dir(), self.get_right_dir()


class CameraParameters:
    """Intrinsics plus extrinsics: what a camera view or the scene camera sees."""

    def __init__(self, intrinsics: CameraIntrinsics, extrinsics: CameraExtrinsics):
        if not isinstance(intrinsics, CameraIntrinsics):
            raise TypeError(f"'intrinsics' must be a CameraIntrinsics, got "
                            f"{type(intrinsics).__name__}")
        if not isinstance(extrinsics, CameraExtrinsics):
            raise TypeError(f"'extrinsics' must be a CameraExtrinsics, got "
                            f"{type(extrinsics).__name__}")
        self.intrinsics = intrinsics
        self.extrinsics = extrinsics

    def get_intrinsics(self) -> CameraIntrinsics:
        return self.intrinsics

    def get_extrinsics(self) -> CameraExtrinsics:
        return self.extrinsics

    def get_fov_vertical_deg(self) -> float:
        return self.intrinsics.get_fov_vertical_deg()

    def get_fov_horizontal_deg(self) -> float:
        return self.intrinsics.get_fov_horizontal_deg()

    def get_aspect(self) -> float:
        return self.intrinsics.get_aspect()

    def get_E(self) -> np.ndarray:
        return self.extrinsics.get_E()

    get_view_mat = get_E

    def get_R(self) -> np.ndarray:
        return self.extrinsics.get_R()

    def get_T(self) -> np.ndarray:
        return self.extrinsics.get_T()

    def get_position(self) -> np.ndarray:
        return self.extrinsics.get_position()

    def get_look_dir(self) -> np.ndarray:
        return self.extrinsics.get_look_dir()

    def get_up_dir(self) -> np.ndarray:
        return self.extrinsics.get_up_dir()

    def get_right_dir(self) -> np.ndarray:
        return self.extrinsics.get_right_dir()

    def get_camera_frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.extrinsics.get_camera_frame()

    def generate_camera_rays(self, dims: Any, image_origin: str = "upper_left") -> np.ndarray:
        """Unit world directions through pixel centers: (H, W, 3) float64 for ``dims``
        (W, H), the image's width and height in pixels as polyscope takes them.

        ``image_origin`` 'upper_left' puts row 0 at the top of the image, 'lower_left' at
        the bottom.
        """
        w, h = _dims(dims)
        origin = check_enum("image_origin", image_origin, _ORIGINS)
        th = _tan_half(self.get_fov_vertical_deg())
        tw = th * self.get_aspect()
        ys = (1.0 - 2.0 * (np.arange(h) + 0.5) / h) * th
        if origin == "lower_left":
            ys = ys[::-1]
        xs = (2.0 * (np.arange(w) + 0.5) / w - 1.0) * tw
        look, up, right = self.get_camera_frame()
        d = (look[None, None, :] + xs[None, :, None] * right[None, None, :]
             + ys[:, None, None] * up[None, None, :])
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def generate_camera_ray_corners(self) -> np.ndarray:
        """(4, 3) unit directions through the image corners: upper left, upper right,
        lower left, lower right."""
        th = _tan_half(self.get_fov_vertical_deg())
        tw = th * self.get_aspect()
        look, up, right = self.get_camera_frame()
        out = np.array([look + sx * tw * right + sy * th * up
                        for sy, sx in ((1, -1), (1, 1), (-1, -1), (-1, 1))])
        return out / np.linalg.norm(out, axis=1, keepdims=True)

    def __repr__(self) -> str:
        return (f"CameraParameters(position={np.round(self.get_position(), 4).tolist()}, "
                f"look_dir={np.round(self.get_look_dir(), 4).tolist()}, "
                f"fov_vertical_deg={self.get_fov_vertical_deg():.4g}, "
                f"aspect={self.get_aspect():.4g})")


_ORIGINS = Literal["upper_left", "lower_left"]


def _dims(dims: Any) -> tuple[int, int]:
    if not isinstance(dims, (tuple, list)) or len(dims) != 2:
        raise ValueError(f"'dims' must be (width, height), got {dims!r}")
    return check_int("dims[0]", dims[0], low=1), check_int("dims[1]", dims[1], low=1)
