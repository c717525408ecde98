"""Volume grids: regular grids of nodes between two corners, with node and cell scalars.

Values are stored flattened with x changing fastest (index ``i + nx * (j + ny * k)``), as
polyscope stores them; arrays shaped like the grid, indexed ``[i, j, k]``, are flattened
in Fortran order on the way in, as polyscope-py does. 1D arrays already in that order
are accepted too (a sciscope extension).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.options import option
from ..core.palette import next_unique_color
from ..core.validation import as_array, check_bool, check_color, check_name, check_number
from ..quantities import ScalarQuantity
from .structure import Structure, StructureOptions

#: keyword options of add_scalar_quantity that belong to the volume grid (polyscope's)
_GRID_SCALAR_ARGS = ("enable_gridcube_viz", "enable_isosurface_viz", "isosurface_level",
                     "isosurface_color", "slice_planes_affect_isosurface",
                     "register_isosurface_as_mesh_with_name")


@dataclass(eq=False, repr=False)
class VolumeGridOptions(StructureOptions):
    """Options of a volume grid."""

    color: tuple[float, float, float] = option((0.5, 0.5, 0.5), doc="cube color")
    edge_color: tuple[float, float, float] = option((0.0, 0.0, 0.0), doc="grid line color")
    edge_width: float = option(0.0, doc="grid line width in pixels; 0 hides the lines")
    cube_size_factor: float = option(0.0, doc="shrinks each cube by this fraction (0: none)")


class VolumeGridScalarQuantity(ScalarQuantity):
    """A scalar on the nodes or cells of a grid, drawn as colored cubes and (node values
    only) as an isosurface."""

    def __init__(self, structure: VolumeGrid, name: str, values: Any, defined_on: str,
                 count: int, datatype: str = "standard"):
        super().__init__(structure, name, values, defined_on, count, datatype)
        self.gridcube_viz_enabled = True
        self.isosurface_viz_enabled = False
        self.isosurface_level = 0.0
        self.isosurface_color: tuple[float, float, float] | None = None  # set once valid
        self.slice_planes_affect_isosurface = True
        #: ((values, level), (V, F)) of the last isosurface made, under _iso_lock (the
        #: frame and the thread of compute_isosurface_soon both make it)
        self._iso_cache: tuple | None = None
        self._iso_lock = threading.Lock()
        self._iso_thread: threading.Thread | None = None

    # --- options (polyscope's setters) ---------------------------------------------------
    def _touch(self) -> None:
        self.data_version += 1
        self.structure._changed()

    def set_gridcube_viz_enabled(self, val: bool) -> None:
        self.gridcube_viz_enabled = check_bool("val", val)
        self._touch()

    def get_gridcube_viz_enabled(self) -> bool:
        return self.gridcube_viz_enabled

    def _node_only(self, what: str) -> None:
        if self.defined_on != "nodes":
            raise ValueError(f"{what}: isosurfaces exist only for node scalars")

    def set_isosurface_viz_enabled(self, val: bool) -> None:
        self._node_only("set_isosurface_viz_enabled")
        self.isosurface_viz_enabled = check_bool("val", val)
        if self.isosurface_viz_enabled:
            self.compute_isosurface_soon()
        self._touch()

    def get_isosurface_viz_enabled(self) -> bool:
        return self.isosurface_viz_enabled

    def set_isosurface_level(self, val: float) -> None:
        self._node_only("set_isosurface_level")
        self.isosurface_level = check_number("val", val)
        self._touch()

    def get_isosurface_level(self) -> float:
        return self.isosurface_level

    def set_isosurface_color(self, val: Any) -> None:
        self.isosurface_color = check_color("val", val)
        self._touch()

    def get_isosurface_color(self) -> tuple[float, float, float]:
        return self.isosurface_color

    def set_slice_planes_affect_isosurface(self, val: bool) -> None:
        # Accepted for polyscope compatibility; stored for the slice plane code.
        self.slice_planes_affect_isosurface = check_bool("val", val)

    def get_slice_planes_affect_isosurface(self) -> bool:
        return self.slice_planes_affect_isosurface

    # --- isosurface -------------------------------------------------------------------------
    def isosurface(self) -> tuple[np.ndarray, np.ndarray]:
        """(V, 3) float32 object-space vertices and (F, 3) uint32 triangles of the level
        set at ``isosurface_level`` (marching cubes, libigl); made again only for other
        values or another level (not for a color, say)."""
        self._node_only("isosurface")
        with self._iso_lock:  # (a computation under way on the thread is waited for)
            values, level = self.values, self.isosurface_level
            cached = self._iso_cache
            if cached is None or cached[0][0] is not values or cached[0][1] != level:
                cached = self._iso_cache = ((values, level),
                                            _marching_cubes(self.structure, values, level))
            return cached[1]

    def compute_isosurface_soon(self) -> None:
        """Start making the isosurface on a thread (libigl's import with it, which pulls in
        scipy.sparse: ~230 ms of a small CPU), as polyscope makes it when the quantity is
        added; the first frame that shows it then waits for the rest, if any. A failure
        is left for the frame's own call to report."""
        if self._iso_thread is not None and self._iso_thread.is_alive():
            return

        def make() -> None:
            try:
                self.isosurface()
            except Exception:  # (reported by the frame's call)
                pass

        self._iso_thread = threading.Thread(target=make, name="sciscope-isosurface",
                                            daemon=True)
        self._iso_thread.start()

    def register_isosurface_as_mesh(self, mesh_name: str | None = None):
        """Register the current isosurface as a SurfaceMesh (named after the grid and the
        quantity unless ``mesh_name`` is given) and return it. A level the values never
        cross gives an empty mesh, with a warning, as polyscope's does."""
        from .._logging import warning
        from .._registration import register_surface_mesh

        if mesh_name is None:
            mesh_name = f"{self.structure.name} - {self.name} - isosurface"
        check_name("mesh_name", mesh_name)
        V, F = self.isosurface()
        if F.shape[0] == 0:
            warning(f"the isosurface of '{self.name}' at level {self.isosurface_level} is "
                    f"empty", f"'{mesh_name}' is registered with no faces")
        mesh = register_surface_mesh(mesh_name, V, F, color=self.isosurface_color)
        mesh.set_transform(self.structure.get_transform())
        return mesh

    def register_isosurface_as_mesh_with_name(self, mesh_name: str):
        return self.register_isosurface_as_mesh(mesh_name)


def _marching_cubes(grid: VolumeGrid, values: np.ndarray,
                    level: float) -> tuple[np.ndarray, np.ndarray]:
    import igl

    nx, ny, nz = (int(n) for n in grid.node_dims)
    s = np.nan_to_num(values.astype(np.float64), nan=np.inf)
    V, F, _ = igl.marching_cubes(s, grid.node_positions().astype(np.float64), nx, ny, nz,
                                 float(level))
    V = np.ascontiguousarray(V, np.float32).reshape(-1, 3)
    F = np.ascontiguousarray(F, np.uint32).reshape(-1, 3)
    # libigl orients the triangles toward increasing values (out of a signed distance's
    # inside), as polyscope's isosurfaces face.
    return V, F


class VolumeGrid(Structure):
    """A regular grid of ``node_dims`` nodes from ``bound_low`` to ``bound_high``.

    Quantities live on 'nodes' (``node_dims`` values) or 'cells' (``node_dims - 1``).
    """

    type_name = "Volume Grid"
    default_location = "nodes"
    locations = ("nodes", "cells")
    vector_locations = ()

    def __init__(self, name: str, node_dims: Any, bound_low: Any, bound_high: Any,
                 **options: Any):
        check_name("name", name)
        dims = as_array("node_dims", node_dims, (3,), np.int64)
        if (dims < 2).any():
            raise ValueError(f"'node_dims' must be at least 2 along each axis, got {dims.tolist()}")
        if int(np.prod(dims)) >= 2**31:
            raise ValueError(f"'node_dims' {dims.tolist()} holds too many nodes")
        low = as_array("bound_low", bound_low, (3,), np.float64)
        high = as_array("bound_high", bound_high, (3,), np.float64)
        if not (high > low).all():
            raise ValueError("'bound_high' must exceed 'bound_low' along every axis, got "
                             f"{low.tolist()} and {high.tolist()}")
        self.node_dims = dims
        self.bound_low = low
        self.bound_high = high
        super().__init__(name, VolumeGridOptions())
        self._apply_kwargs(options, "register_volume_grid")
        # Taken only once the options are valid, so a rejected call leaves the sequence.
        self.options.set_passive("color", next_unique_color())

    # --- geometry ------------------------------------------------------------------------
    @property
    def cell_dims(self) -> np.ndarray:
        return self.node_dims - 1

    def n_nodes(self) -> int:
        return int(np.prod(self.node_dims))

    def n_cells(self) -> int:
        return int(np.prod(self.cell_dims))

    def grid_spacing(self) -> np.ndarray:
        """(3,) distance between neighbouring nodes along each axis."""
        return (self.bound_high - self.bound_low) / self.cell_dims

    def get_grid_node_dim(self) -> np.ndarray:
        """(3,) int64 array: the number of nodes along x, y and z."""
        return np.array(self.node_dims, dtype=np.int64)

    def get_grid_cell_dim(self) -> np.ndarray:
        """(3,) int64 array: the number of cells along x, y and z."""
        return np.array(self.cell_dims, dtype=np.int64)

    def get_bound_min(self) -> np.ndarray:
        return self.bound_low.copy()

    def get_bound_max(self) -> np.ndarray:
        return self.bound_high.copy()

    def _lattice(self, dims: np.ndarray, offset: float) -> np.ndarray:
        axes = [self.bound_low[a] + (np.arange(dims[a]) + offset) * self.grid_spacing()[a]
                for a in range(3)]
        # indexing='ij' then Fortran ravel: x changes fastest.
        mesh = np.meshgrid(*axes, indexing="ij")
        return np.stack([m.ravel(order="F") for m in mesh], axis=1).astype(np.float32)

    def node_positions(self) -> np.ndarray:
        """(nx*ny*nz, 3) float32 node positions, x fastest."""
        return self._lattice(self.node_dims, 0.0)

    def cell_centers(self) -> np.ndarray:
        """(cx*cy*cz, 3) float32 cell centers, x fastest."""
        return self._lattice(self.cell_dims, 0.5)

    def element_count(self, location: str) -> int:
        return {"nodes": self.n_nodes(), "cells": self.n_cells()}[location]

    def element_positions(self, location: str) -> np.ndarray:
        if location == "nodes":
            return self.node_positions()
        if location == "cells":
            return self.cell_centers()
        return super().element_positions(location)

    def object_positions(self) -> np.ndarray:
        return np.array([self.bound_low, self.bound_high], np.float32)

    # --- quantities ---------------------------------------------------------------------
    def _grid_values(self, values: Any, defined_on: str) -> Any:
        dims = tuple(int(n) for n in (self.node_dims if defined_on == "nodes"
                                      else self.cell_dims))
        try:
            arr = np.asarray(values)
        except (ValueError, TypeError):
            return values  # the quantity's validation names the problem
        if arr.ndim == 3:
            if arr.shape != dims:
                raise ValueError(f"'values' on {defined_on} must have shape {dims} (or be "
                                 f"flat, x fastest), got {arr.shape}")
            if arr.dtype.kind == "f" and arr.dtype.itemsize in (4, 8):
                # The x-fastest order and the float32 cast in one pass (a 128^3 grid:
                # 10 -> 5 ms). Values beyond float32 become inf, which the scalar's check
                # rejects as the cast of flat values would.
                with np.errstate(over="ignore"):
                    return np.ascontiguousarray(arr.T, dtype=np.float32).reshape(-1)
            return arr.ravel(order="F")
        return values

    def add_scalar_quantity(self, name: str, values: Any, defined_on: str | None = "nodes",
                            datatype: str = "standard",
                            **options: Any) -> VolumeGridScalarQuantity:
        """Add (or replace) a scalar on 'nodes' or 'cells'.

        Parameters
        ----------
        values : (nx, ny, nz) float, or flat with x fastest
            Node values (``node_dims``) or cell values (``node_dims - 1``).
        **options
            The scalar options (``enabled``, ``cmap``, ``vminmax``, isolines, ...) and the
            grid's: ``enable_gridcube_viz``, ``enable_isosurface_viz``,
            ``isosurface_level``, ``isosurface_color``, ``slice_planes_affect_isosurface``,
            ``register_isosurface_as_mesh_with_name``.

        Raises
        ------
        ValueError, TypeError
            Wrong shape, unknown location or option; the grid is left unchanged.
        """
        check_name("name", name)
        loc = defined_on or self.default_location
        count = self._location_count(loc, "add_scalar_quantity")
        q = VolumeGridScalarQuantity(self, name, self._grid_values(values, loc), loc, count,
                                     datatype)
        grid_args = {k: options.pop(k) for k in _GRID_SCALAR_ARGS if k in options}
        enabled = q._configure(dict(options), "add_scalar_quantity")
        mesh_name = grid_args.pop("register_isosurface_as_mesh_with_name", None)
        # (the isosurface turned on last: its thread starts with the level set)
        for key, setter in (("enable_gridcube_viz", q.set_gridcube_viz_enabled),
                            ("isosurface_level", q.set_isosurface_level),
                            ("isosurface_color", q.set_isosurface_color),
                            ("slice_planes_affect_isosurface",
                             q.set_slice_planes_affect_isosurface),
                            ("enable_isosurface_viz", q.set_isosurface_viz_enabled)):
            if grid_args.get(key) is not None:
                setter(grid_args[key])
        if q.isosurface_color is None:
            q.isosurface_color = next_unique_color()
        self._attach(q, enabled)
        if mesh_name is not None:
            q.register_isosurface_as_mesh(mesh_name)
        return q

    def add_scalar_quantity_from_callable(self, name: str, func: Callable,
                                          defined_on: str = "nodes",
                                          datatype: str = "standard",
                                          **options: Any) -> VolumeGridScalarQuantity:
        """Add a scalar from ``func``: (N, 3) positions (nodes or cell centers) -> (N,)."""
        if not callable(func):
            raise TypeError(f"'func' must be callable, got {type(func).__name__}")
        check_name("name", name)
        self._location_count(defined_on, "add_scalar_quantity_from_callable")
        pos = self.element_positions(defined_on).astype(np.float64)
        values = np.asarray(func(pos), dtype=np.float64).reshape(-1)
        return self.add_scalar_quantity(name, values, defined_on, datatype, **options)

    def add_color_quantity(self, *args, **kwargs):
        raise TypeError("volume grids take scalar quantities only (as in polyscope)")

    # --- options ------------------------------------------------------------------------
    def set_edge_color(self, val: Any) -> None:
        self.options.set("edge_color", self._check_color("val", val))

    def get_edge_color(self) -> tuple[float, float, float]:
        return self.options.edge_color

    def set_edge_width(self, val: float) -> None:
        """Grid line width in pixels (0 hides the lines)."""
        self.options.set("edge_width", check_number("val", val, low=0.0, high=32.0))

    def get_edge_width(self) -> float:
        return self.options.edge_width

    def set_cube_size_factor(self, val: float) -> None:
        """Shrink each cube by this fraction in [0, 1) (0: cubes fill their cells)."""
        self.options.set("cube_size_factor", check_number("val", val, low=0.0, high=0.99))

    def get_cube_size_factor(self) -> float:
        return self.options.cube_size_factor

    def mark_nodes_as_used(self) -> None:
        """Accepted for polyscope compatibility (nothing to prepare here)."""

    def mark_cells_as_used(self) -> None:
        """Accepted for polyscope compatibility (nothing to prepare here)."""


__all__ = ["VolumeGrid", "VolumeGridOptions", "VolumeGridScalarQuantity"]
