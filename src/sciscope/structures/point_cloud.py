"""Point clouds: positions with per-point quantities, drawn as spheres or flat quads."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.options import Scaled, option
from ..core.palette import next_unique_color
from ..core.typing import PointRenderMode
from ..core.validation import (
    SMALL_CHECK_VALUES,
    as_array,
    check_bool,
    check_enum,
    check_gpu_buffer_bytes,
    check_name,
    fits_float32,
)
from ..quantities.parameterization import PointParameterizationQuantity
from .quantity_methods import ScalarTransparencyMethods
from .radius import RadiusMethods
from .structure import Structure, StructureOptions

DEFAULT_POINT_RADIUS = 0.005
_FLOAT32, _FLOAT64 = np.dtype(np.float32), np.dtype(np.float64)


def as_positions(name: str, values: Any, count: int | None = None) -> np.ndarray:
    """(n, 3) or (n, 2) finite numbers -> (n, 3) float32 (2D gets z = 0)."""
    if type(values) is np.ndarray and values.dtype is _FLOAT64 and values.ndim == 2 and \
            values.shape[1] == 3:
        # float64 (n, 3): one size check, and the cast makes the structure its own copy.
        n = values.shape[0]
        check_gpu_buffer_bytes(name, n * 12)
        if 0 < 3 * n <= SMALL_CHECK_VALUES and (count is None or n == count) and \
                fits_float32(values):
            # A small cloud's whole check (finite, within float32's range), with none of
            # as_array's general ones around it.
            return values.astype(_FLOAT32, order="C")
        return as_array(name, values, (None, 3), _FLOAT32, count=count)
    if isinstance(values, np.ndarray) and values.ndim == 2:  # before converting anything
        check_gpu_buffer_bytes(name, values.shape[0] * 12)
    # A copy even of C-contiguous float32 input (made with the finite check, on the cast
    # threads): the structure's read-only array is its own, the caller's stays writable.
    arr = as_array(name, values, (None, (2, 3)), np.float32, count=count, copy=True)
    check_gpu_buffer_bytes(name, arr.shape[0] * 12)
    if arr.shape[1] == 2:
        arr = np.concatenate([arr, np.zeros((arr.shape[0], 1), np.float32)], axis=1)
    return arr


@dataclass(eq=False, repr=False)
class PointCloudOptions(StructureOptions):
    """Options of a point cloud."""

    color: tuple[float, float, float] = option((0.5, 0.5, 0.5), doc="base color")
    radius: Scaled = option(Scaled(DEFAULT_POINT_RADIUS), doc="point radius")
    point_render_mode: str = option("sphere", tier="pipeline", doc="'sphere' or 'quad'")
    radius_quantity: str | None = option(None, tier="pipeline", doc="scalar giving radii")
    radius_autoscale: bool = option(True, doc="scale the radius quantity to max = radius")
    transparency_quantity: str | None = option(None, tier="pipeline",
                                               doc="scalar giving per-point opacity")


class PointCloud(RadiusMethods, ScalarTransparencyMethods, Structure):
    """A set of points, each drawn as a ray-cast sphere (or a flat disc in 'quad' mode)."""

    type_name = "Point Cloud"
    default_location = "points"
    transparency_locations = ("points",)

    def __init__(self, name: str, points: Any, **options: Any):
        check_name("name", name)
        self.points = as_positions("points", points)
        self.points.setflags(write=False)
        super().__init__(name, PointCloudOptions())
        self._apply_kwargs(options, "register_point_cloud")
        # Taken only once the options are valid, so a rejected call leaves the sequence.
        self.options.set_passive("color", next_unique_color())

    locations = ("points",)

    def element_count(self, location: str) -> int:
        return int(self.points.shape[0])

    def object_positions(self) -> np.ndarray:
        return self.points

    def element_positions(self, location: str) -> np.ndarray:
        return self.points

    def n_points(self) -> int:
        return int(self.points.shape[0])

    def update_point_positions(self, new_positions: Any) -> None:
        """Move the points (same count); written into the existing GPU buffer."""
        pts = as_positions("new_positions", new_positions, count=self.points.shape[0])
        pts.setflags(write=False)
        self.points = pts
        self.data_version += 1

    # --- options ----------------------------------------------------------------------
    def add_scalar_quantity(self, name: str, values: Any, datatype: str = "standard",
                            **options: Any):
        """Add (or replace) a scalar per point; polyscope's third argument is ``datatype``."""
        defined_on = options.pop("defined_on", "points")
        return super().add_scalar_quantity(name, values, defined_on, datatype, **options)

    def add_vector_quantity(self, name: str, values: Any, vectortype: str = "standard",
                            **options: Any):
        """Add (or replace) a vector per point; polyscope's third argument is ``vectortype``.

        See :meth:`Structure.add_vector_quantity` for the values and options.
        """
        defined_on = options.pop("defined_on", "points")
        return super().add_vector_quantity(name, values, defined_on, vectortype, **options)

    def add_parameterization_quantity(self, name: str, values: Any, coords_type: str = "unit",
                                      **options: Any) -> PointParameterizationQuantity:
        """Add (or replace) (N, 2) UV coordinates per point, each point colored by the
        pattern at its UV.

        Parameters
        ----------
        name : str
            Quantity name; an existing quantity of that name is replaced.
        values : (N, 2) float
            One UV per point.
        coords_type : {'unit', 'world'}
            'unit': the checker size is in UV units; 'world': in units of the length scale.
        **options
            ``enabled``, ``viz_style`` ('checker', 'grid', 'local_check', 'local_rad'),
            ``checker_size``, ``checker_colors``, ``grid_colors``, ``cmap``; sciscope adds
            ``grid_line_width``, ``alt_darkness`` and ``angle_shift``.

        Raises
        ------
        ValueError, TypeError
            Malformed UVs, a bad option or a style that needs faces ('checker_islands',
            ``island_labels``); the cloud is left unchanged.
        """
        check_name("name", name)
        q = PointParameterizationQuantity(self, name, values, "points", self.n_points(),
                                          coords_type)
        return self._attach(q, q._configure(dict(options), "add_parameterization_quantity"))

    def set_point_render_mode(self, mode: str) -> None:
        self.options.set("point_render_mode", check_enum("mode", mode, PointRenderMode))

    def get_point_render_mode(self) -> str:
        return self.options.point_render_mode

    def set_point_radius_quantity(self, quantity_name: str, autoscale: bool = True) -> None:
        """Size each point by a scalar quantity (autoscale: largest value = radius)."""
        q = self.get_quantity(quantity_name)
        if q.kind != "scalar":
            raise ValueError(f"'quantity_name' {quantity_name!r} is not a scalar quantity")
        if not np.all(np.nan_to_num(q.values, nan=0.0) >= 0):
            raise ValueError(f"'quantity_name' {quantity_name!r} has negative values")
        self.options.set("radius_autoscale", check_bool("autoscale", autoscale))
        self.options.set("radius_quantity", quantity_name)

    def clear_point_radius_quantity(self) -> None:
        self.options.set("radius_quantity", None)

    def point_radii(self, length_scale: float) -> np.ndarray | None:
        """Per-point radii in world units when a radius quantity is set, else None."""
        name = self.options.radius_quantity
        if name is None or name not in self._quantities:
            return None
        vals = np.nan_to_num(self._quantities[name].values, nan=0.0).astype(np.float32)
        if self.options.radius_autoscale:
            top = float(vals.max()) if vals.size else 0.0
            base = self.options.radius.resolve(length_scale)
            return vals * (base / top) if top > 0 else np.full_like(vals, base)
        return vals

    def remove_quantity(self, name: str, error_if_absent: bool = False) -> None:
        if name == self.options.radius_quantity:
            self.clear_point_radius_quantity()
        super().remove_quantity(name, error_if_absent)
