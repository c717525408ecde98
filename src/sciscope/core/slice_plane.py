"""Slice planes: data and options only (numpy, no wgpu).

A slice plane keeps the half-space its normal points to and culls geometry on the other
side, as polyscope does: a world point p is cut when ``dot(normal, p - center) < 0``.
The scene owns one :class:`SlicePlaneSet` (``scene.slice_planes``); renderers read
``active_planes()`` and each structure's ignore set through :func:`ignore_mask`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .palette import next_unique_color
from .validation import as_array, check_bool, check_color, check_name, check_number

#: planes the renderers can cut with at once (the bits of the per-structure ignore mask)
MAX_SLICE_PLANES = 32


class SlicePlane:
    """One slice plane: a pose (center, unit normal) and how it is drawn.

    Get one from ``add_scene_slice_plane()`` / ``add_slice_plane(name)``.
    """

    def __init__(self, name: str, owner: SlicePlaneSet, center: np.ndarray,
                 color: tuple[float, float, float]):
        self._name = name
        self._owner = owner
        self._center = np.asarray(center, np.float64).copy()
        self._normal = np.array([1.0, 0.0, 0.0])
        self._active = True
        self._draw_plane = True
        self._draw_widget = True
        self._color = color
        self._grid_line_color = (0.97, 0.97, 0.97)
        self._transparency = 0.5
        self._inspected: Any = None  # (volume mesh, its cull_whole_elements before) or None
        #: bumped by every change the renderers must see
        self.version = 0

    def _bump(self) -> None:
        self.version += 1
        self._owner.version += 1

    def __repr__(self) -> str:
        return f"SlicePlane({self._name!r}, center={self._center}, normal={self._normal})"

    # --- pose -----------------------------------------------------------------------------
    def set_pose(self, plane_position: Any, plane_normal: Any) -> None:
        """Put the plane through ``plane_position`` with normal ``plane_normal``.

        Parameters
        ----------
        plane_position : (3,) float
            Any point of the plane (its center when drawn).
        plane_normal : (3,) float
            Points toward the kept side; geometry on the negative side is culled.
            Normalized here.

        Raises
        ------
        ValueError
            A non-finite position, or a zero or non-finite normal.
        """
        pos = as_array("plane_position", plane_position, (3,), np.float64)
        nrm = as_array("plane_normal", plane_normal, (3,), np.float64)
        length = float(np.linalg.norm(nrm))
        if not np.isfinite(length) or length <= 1e-12:
            raise ValueError(f"plane_normal must be a finite nonzero 3-vector, got {nrm}")
        self._center = pos
        self._normal = nrm / length
        self._bump()

    def get_center(self) -> np.ndarray:
        return self._center.copy()

    def get_normal(self) -> np.ndarray:
        return self._normal.copy()

    def offset(self) -> float:
        """``dot(normal, center)``: the plane is ``{p : dot(normal, p) = offset}``."""
        return float(np.dot(self._normal, self._center))

    def cut(self, points: np.ndarray) -> np.ndarray:
        """(n,) bool: which of the (n, 3) world points this plane culls."""
        return np.asarray(points, np.float64) @ self._normal < self.offset()

    # --- options --------------------------------------------------------------------------
    def get_name(self) -> str:
        return self._name

    def set_active(self, val: bool) -> None:
        """An inactive plane cuts nothing and is not drawn."""
        self._active = check_bool("val", val)
        self._bump()

    def get_active(self) -> bool:
        return self._active

    def set_enabled(self, val: bool) -> None:
        """Same as :meth:`set_active` (polyscope's newer name)."""
        self.set_active(val)

    def get_enabled(self) -> bool:
        return self._active

    def set_volume_mesh_to_inspect(self, mesh_name: str) -> None:
        """Show the cut of the volume mesh named ``mesh_name`` through its cells, colored by
        its enabled vertex or cell quantity; ``""`` stops inspecting.

        As in polyscope, inspecting stops drawing the plane itself and turns the mesh's
        ``cull_whole_elements`` off. In sciscope that setting is what draws the cut (for
        every plane that slices the mesh, not only this one); stopping gives the mesh back
        the ``cull_whole_elements`` it had before.

        Raises
        ------
        TypeError, ValueError
            When ``mesh_name`` is not a string, or names no registered volume mesh.
        """
        if not isinstance(mesh_name, str):
            raise TypeError(f"'mesh_name' must be a string, got {type(mesh_name).__name__}")
        mesh = None
        if mesh_name:
            from .scene import scene

            if not scene.registry.has("Volume Mesh", mesh_name):
                raise ValueError(f"'mesh_name': no volume mesh named {mesh_name!r}")
            mesh = scene.registry.get("Volume Mesh", mesh_name)
        if self._inspected is not None:
            old, cull_before = self._inspected
            self._inspected = None
            if old is not mesh and getattr(old, "_registry", None) is not None:
                old.set_cull_whole_elements(cull_before)
            elif old is mesh:
                self._inspected = (mesh, cull_before)
        if mesh is not None and self._inspected is None:
            self._inspected = (mesh, mesh.get_cull_whole_elements())
            mesh.set_cull_whole_elements(False)
            self._draw_plane = False
        self._bump()

    def get_volume_mesh_to_inspect(self) -> str:
        """The name of the inspected volume mesh, or "" (also once it was removed)."""
        if self._inspected is None or getattr(self._inspected[0], "_registry", None) is None:
            return ""
        return self._inspected[0].name

    def set_draw_plane(self, val: bool) -> None:
        """Draw the plane as a translucent grid (it slices either way)."""
        self._draw_plane = check_bool("val", val)
        self._bump()

    def get_draw_plane(self) -> bool:
        return self._draw_plane

    def set_draw_widget(self, val: bool) -> None:
        """Draw the plane's handle (arrow along the normal and a ring, on by default);
        dragging it in the window moves the plane along its normal
        (core/slice_plane_widget.py). Like the rest of the UI, screenshots show it only
        with ``include_UI=True``."""
        self._draw_widget = check_bool("val", val)
        self._bump()

    def get_draw_widget(self) -> bool:
        return self._draw_widget

    def set_color(self, val: Any) -> None:
        """The plane's fill color, RGB in [0, 1] (sRGB)."""
        self._color = check_color("val", val)
        self._bump()

    def get_color(self) -> tuple[float, float, float]:
        return self._color

    def set_grid_line_color(self, val: Any) -> None:
        self._grid_line_color = check_color("val", val)
        self._bump()

    def get_grid_line_color(self) -> tuple[float, float, float]:
        return self._grid_line_color

    def set_transparency(self, val: float) -> None:
        """Opacity of the drawn plane, in [0, 1] (polyscope's default 0.5)."""
        self._transparency = check_number("val", val, low=0.0, high=1.0)
        self._bump()

    def get_transparency(self) -> float:
        return self._transparency

    def remove(self) -> None:
        self._owner.remove(self._name)


class SlicePlaneSet:
    """The scene's slice planes, in creation order."""

    def __init__(self) -> None:
        self._planes: dict[str, SlicePlane] = {}
        self._counter = 0
        self.version = 0

    def __len__(self) -> int:
        return len(self._planes)

    def __iter__(self):
        return iter(list(self._planes.values()))

    def add(self, name: str | None, center: np.ndarray) -> SlicePlane:
        if name is None:
            self._counter += 1
            name = f"Scene Slice Plane {self._counter - 1}"
            while name in self._planes:
                self._counter += 1
                name = f"Scene Slice Plane {self._counter - 1}"
        name = check_name("name", name)
        if name in self._planes:
            raise ValueError(f"name: a slice plane named {name!r} already exists")
        if len(self._planes) >= MAX_SLICE_PLANES:
            raise ValueError(f"at most {MAX_SLICE_PLANES} slice planes are supported")
        plane = SlicePlane(name, self, center, next_unique_color())
        self._planes[name] = plane
        self.version += 1
        return plane

    def get(self, name: str) -> SlicePlane:
        if not isinstance(name, str):
            raise TypeError(f"name must be a str, got {type(name).__name__}")
        if name not in self._planes:
            raise ValueError(f"name: no slice plane named {name!r}")
        return self._planes[name]

    def resolve(self, plane: Any, arg: str = "plane") -> SlicePlane:
        """A plane object of this set, from a plane or its name."""
        if isinstance(plane, SlicePlane):
            if self._planes.get(plane.get_name()) is not plane:
                raise ValueError(f"{arg}: slice plane {plane.get_name()!r} was removed")
            return plane
        if isinstance(plane, str):
            return self.get(plane)
        raise TypeError(f"{arg} must be a SlicePlane or its name, got {type(plane).__name__}")

    def remove(self, name: str) -> None:
        self.get(name)
        del self._planes[name]
        self.version += 1

    def remove_last(self) -> None:
        if self._planes:
            self.remove(next(reversed(self._planes)))

    def clear(self) -> None:
        self._planes.clear()
        self.version += 1

    def active_planes(self) -> list[SlicePlane]:
        """The planes that cut, in the order of the GPU array (bit i of ignore masks)."""
        return [p for p in self._planes.values() if p.get_active()]


def ignore_mask(planes: list[SlicePlane], ignored: set[str]) -> int:
    """Bit i set when plane i of ``planes`` is in the structure's ignored names."""
    mask = 0
    for i, plane in enumerate(planes):
        if plane.get_name() in ignored:
            mask |= 1 << i
    return mask


def kept_by(planes: list[SlicePlane], points: np.ndarray) -> np.ndarray:
    """(n,) bool: which (n, 3) world points no plane of ``planes`` culls."""
    keep = np.ones(len(points), bool)
    for plane in planes:
        keep &= ~plane.cut(points)
    return keep
