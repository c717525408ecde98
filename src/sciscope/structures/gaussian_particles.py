"""Gaussian particles (3D Gaussian splats): centers, orientations, scales, opacities and
colors or spherical-harmonic coefficients, taken with gsplat's ``rasterization`` keyword
names and conventions, as polyscope hands them to gsplat.

Every array may be a numpy array or anything with ``.detach().cpu().numpy()`` (a torch
tensor; torch itself is never imported). The arrays are copied: editing a tensor in place
afterwards changes nothing (register again to show new values).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.array_cache import derived
from ..core.options import option
from ..core.validation import (
    as_array,
    check_bool,
    check_int,
    check_name,
    check_no_extra_kwargs,
    check_number,
)
from .structure import Structure, StructureOptions

#: highest spherical-harmonic degree drawn (16 coefficients a color channel)
MAX_SH_DEGREE = 3

#: gsplat arguments polyscope sets itself from the view; passing them is an error there too
_SET_BY_VIEW = ("viewmats", "Ks", "width", "height", "render_mode")
#: gsplat arguments about how its CUDA kernels run: checked and stored, with no effect here
_KERNEL_FLAGS = ("packed", "sparse_grad", "absgrad", "segmented", "distributed")
_KERNEL_INTS = ("tile_size", "channel_chunk")


def to_numpy(name: str, values: Any) -> Any:
    """``values`` as numpy data: tensors (anything with ``detach`` and ``cpu``) through
    ``.detach().cpu().numpy()``, everything else as given."""
    if hasattr(values, "detach") and hasattr(values, "cpu"):
        try:
            return values.detach().cpu().numpy()
        except Exception as exc:  # an exotic dtype numpy cannot take, for one
            raise TypeError(f"'{name}' could not be converted to a numpy array: {exc}") \
                from None
    return values


def quaternion_covariances(quats: np.ndarray, scales: np.ndarray) -> np.ndarray:
    """(N, 3, 3) float64 covariances R diag(s^2) R^T of (N, 4) wxyz quaternions (any
    nonzero length) and (N, 3) standard deviations along the rotated axes."""
    q = quats.astype(np.float64)
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    rot = np.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
    ], axis=1).reshape(-1, 3, 3)
    m = rot * scales.astype(np.float64)[:, None, :]  # columns scaled: R S
    return m @ m.transpose(0, 2, 1)


def _percentile_box(means: np.ndarray) -> np.ndarray:
    """(2, 3) float32 corners from the 25th to the 75th percentile of ``means`` per axis
    ((0, 3) for none), read-only."""
    if means.shape[0] == 0:
        box = np.zeros((0, 3), np.float32)
    else:
        box = np.percentile(means, [25, 75], axis=0).astype(np.float32)
    box.setflags(write=False)
    return box


@dataclass(eq=False, repr=False)
class GaussianParticlesOptions(StructureOptions):
    """Options of a Gaussian particle set."""

    subsample_factor: int = option(1, doc="polyscope's render-resolution divisor (stored)")


@dataclass(frozen=True)
class Rasterization:
    """The gsplat options that change the picture, with gsplat's defaults."""

    near_plane: float = 0.01
    far_plane: float = 1e10
    radius_clip: float = 0.0
    eps2d: float = 0.3
    rasterize_mode: str = "classic"


class GaussianParticles(Structure):
    """A set of 3D Gaussians drawn as sorted, blended splats.

    Each Gaussian is projected to a 2D screen-space covariance (the Jacobian of the
    projection at its center, perspective or orthographic, plus ``eps2d`` pixels^2 on the
    diagonal), drawn as a quad where its alpha ``min(0.999, opacity exp(-d^T S^-1 d / 2))``
    reaches 1/255, and blended back to front in view-depth order (sorted on the CPU when
    the view, the transform or the data change). They are depth-tested against the opaque
    scene without writing depth and drawn after everything else (in 'pretty' mode over the
    peeled layers), whatever the transparency mode.

    Differences from polyscope (which runs gsplat on CUDA): colors are blended in
    sciscope's linear color space, as every sciscope structure is (gsplat blends the
    given values themselves, so mixtures come out a little brighter here); each color is
    clamped to [0, 1] before blending; ``transparency`` scales every Gaussian's opacity;
    orthographic views work; the structure's transform applies. Picking ignores Gaussian
    particles, and they take no quantities.
    """

    type_name = "Gaussian Particles"
    locations = ()

    def __init__(self, name: str, enabled: bool | None = None,
                 transparency: float | None = None, subsample_factor: int | None = None,
                 **gaussian_particles_kwargs: Any):
        check_name("name", name)
        # Every check before any setter runs: a rejected call changes nothing.
        if enabled is not None:
            check_bool("enabled", enabled)
        if transparency is not None:
            check_number("transparency", transparency, low=0.0, high=1.0)
        if subsample_factor is not None:
            check_int("subsample_factor", subsample_factor, low=1)
        self._set_data(dict(gaussian_particles_kwargs), "register_gaussian_particles")
        super().__init__(name, GaussianParticlesOptions())
        if enabled is not None:
            self.set_enabled(enabled)
        if transparency is not None:
            self.set_transparency(transparency)
        if subsample_factor is not None:
            self.set_subsample_factor(subsample_factor)

    # --- data ---------------------------------------------------------------------------
    def _set_data(self, kwargs: dict, where: str) -> None:
        for key in _SET_BY_VIEW:
            if key in kwargs:
                raise ValueError(f"{where}: '{key}' is set by sciscope from the view; "
                                 "do not pass it")
        for key in ("means", "opacities", "colors"):
            if key not in kwargs:
                raise ValueError(f"{where}: missing required argument '{key}'")
        means = as_array("means", to_numpy("means", kwargs.pop("means")), (None, 3),
                         np.float32, copy=True)
        n = means.shape[0]
        covars = kwargs.pop("covars", None)
        quats, scales = kwargs.pop("quats", None), kwargs.pop("scales", None)
        if covars is not None:  # gsplat then ignores quats and scales
            cov = as_array("covars", to_numpy("covars", covars), (None, 3, 3), np.float64,
                           count=n)
            cov = 0.5 * (cov + cov.transpose(0, 2, 1))
            if n and np.diagonal(cov, axis1=1, axis2=2).min() < 0:
                raise ValueError("'covars' must be covariance matrices (non-negative "
                                 "diagonals)")
        else:
            for key, value in (("quats", quats), ("scales", scales)):
                if value is None:
                    raise ValueError(f"{where}: missing required argument '{key}' (or pass "
                                     "'covars')")
            q = as_array("quats", to_numpy("quats", quats), (None, 4), np.float64, count=n)
            if n and np.linalg.norm(q, axis=1).min() == 0:
                raise ValueError("'quats' must be nonzero quaternions (w, x, y, z)")
            s = as_array("scales", to_numpy("scales", scales), (None, 3), np.float64,
                         count=n)
            if n and s.min() < 0:
                raise ValueError(f"'scales' must be >= 0 (standard deviations), got "
                                 f"{s.min()}")
            cov = quaternion_covariances(q, s)
        opacities = as_array("opacities", to_numpy("opacities", kwargs.pop("opacities")),
                             (None,), np.float32, count=n, copy=True)
        if n and (opacities.min() < 0 or opacities.max() > 1):
            raise ValueError("'opacities' must lie in [0, 1]")
        sh_degree = kwargs.pop("sh_degree", None)
        colors = to_numpy("colors", kwargs.pop("colors"))
        if sh_degree is None:
            colors = as_array("colors", colors, (None, 3), np.float32, count=n, copy=True)
        else:
            sh_degree = check_int("sh_degree", sh_degree, low=0, high=MAX_SH_DEGREE)
            bases = (sh_degree + 1) ** 2
            colors = as_array("colors", colors, (None, None, 3), np.float32, count=n,
                              copy=True)
            if colors.shape[1] < bases:
                raise ValueError(f"'colors' must hold at least (sh_degree + 1)^2 = {bases} "
                                 f"coefficients per Gaussian, got shape {colors.shape}")
            colors = np.ascontiguousarray(colors[:, :bases])
        raster = self._rasterization(kwargs)
        for key in _KERNEL_FLAGS:
            if key in kwargs:
                check_bool(key, kwargs.pop(key))
        for key in _KERNEL_INTS:
            if key in kwargs:
                check_int(key, kwargs.pop(key), low=1)
        model = kwargs.pop("camera_model", "pinhole")
        if model != "pinhole":
            raise ValueError(f"'camera_model' must be 'pinhole' (sciscope follows the scene's "
                             f"perspective or orthographic view), got {model!r}")
        check_no_extra_kwargs(where, kwargs)
        self.means = means
        #: (N, 6) float32 upper triangles xx, xy, xz, yy, yz, zz, object space
        self.covariances = cov[:, [0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]].astype(np.float32)
        self.opacities = opacities
        self.colors = colors
        self.sh_degree = sh_degree
        self.rasterization = raster
        for arr in (self.means, self.covariances, self.opacities, self.colors):
            arr.setflags(write=False)

    @staticmethod
    def _rasterization(kwargs: dict) -> Rasterization:
        values = {}
        for key in ("near_plane", "far_plane"):
            if key in kwargs:
                values[key] = check_number(key, kwargs.pop(key), low=0.0, low_open=True)
        for key in ("radius_clip", "eps2d"):
            if key in kwargs:
                values[key] = check_number(key, kwargs.pop(key), low=0.0)
        if "rasterize_mode" in kwargs:
            mode = kwargs.pop("rasterize_mode")
            if mode not in ("classic", "antialiased"):
                raise ValueError(f"'rasterize_mode' must be 'classic' or 'antialiased', got "
                                 f"{mode!r}")
            values["rasterize_mode"] = mode
        raster = Rasterization(**values)
        if raster.far_plane <= raster.near_plane:
            raise ValueError(f"'far_plane' ({raster.far_plane}) must be greater than "
                             f"'near_plane' ({raster.near_plane})")
        return raster

    def n_particles(self) -> int:
        """The number of Gaussians."""
        return int(self.means.shape[0])

    def element_count(self, location: str) -> int:
        return 0

    def object_positions(self) -> np.ndarray:
        """The corners of the box from the 25th to the 75th percentile of the means along
        each axis, as polyscope frames Gaussian particles (stray splats far out do not
        shrink the view)."""
        return derived(self, "_percentile_box", self.means, _percentile_box)

    # --- options --------------------------------------------------------------------------
    def set_subsample_factor(self, factor: int) -> None:
        """Polyscope renders the splats at 1/``factor`` of the window's resolution for
        speed. sciscope accepts and stores it but draws them at full resolution (they are
        drawn in the scene pass, at its resolution)."""
        self.options.set("subsample_factor", check_int("factor", factor, low=1))

    def get_subsample_factor(self) -> int:
        return int(self.options.subsample_factor)

    def set_material(self, mat: str) -> None:
        """Stored only: Gaussians are not lit, their colors are drawn as given."""
        super().set_material(mat)
