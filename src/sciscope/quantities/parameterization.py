"""Parameterization quantities: UV coordinates per vertex or corner, drawn as a pattern.

The pattern (checker, grid, local checker/rings, checker per island) is evaluated per
fragment from the interpolated UVs; corner UVs are read per triangle corner, so seams
stay sharp.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.colormaps import check_colormap
from ..core.options import Options, option
from ..core.typing import ParamCoordsType, ParamVizStyle
from ..core.validation import as_array, check_color, check_enum, check_name, check_number
from .base import Quantity

if TYPE_CHECKING:
    from ..structures.curve_network import CurveNetwork

Color3 = tuple[float, float, float]

#: polyscope's RGB_PINK
PINK: Color3 = (249 / 255, 45 / 255, 94 / 255)
CHECKER_LIGHT: Color3 = (0.976, 0.856, 0.885)
WHITE: Color3 = (1.0, 1.0, 1.0)


@dataclass(eq=False, repr=False)
class ParameterizationOptions(Options):
    """Options of a parameterization (UV) quantity."""

    enabled: bool = option(False, doc="drawn on the structure")
    viz_style: ParamVizStyle = option(
        "checker", doc="'checker', 'checker_islands', 'grid', 'local_check' or 'local_rad'")
    coords_type: ParamCoordsType = option(
        "unit", doc="'unit': UVs span about [0, 1]; 'world': UVs are lengths like the positions")
    checker_size: float = option(
        0.02, doc="checker cell width (grid spacing) in UV units; x length scale for 'world'")
    # One field per color (as polyscope keeps them), so each gets its own color widget.
    checker_color_1: Color3 = option(PINK, doc="checker color of the odd cells")
    checker_color_2: Color3 = option(CHECKER_LIGHT, doc="checker color of the even cells")
    grid_line_color: Color3 = option(WHITE, doc="color of the grid lines")
    grid_background_color: Color3 = option(PINK, doc="color between the grid lines")
    grid_line_width: float = option(
        0.05, doc="grid line width as a fraction of a cell (drawn at least 1 px wide)")
    cmap: str = option("phase", tier="pipeline",
                       doc="colormap of the angle (local styles) and of the island colors")
    alt_darkness: float = option(
        0.5, doc="brightness factor of the dark cells / rings of the local and island styles")
    angle_shift: float = option(0.0, doc="rotation of the angular colormap, in radians")


def _color_pair(name: str, value: Any) -> tuple[Color3, Color3]:
    arr = as_array(name, value, (2, 3), np.float64)
    if arr.min() < 0.0 or arr.max() > 1.0:
        raise ValueError(f"'{name}' components must lie in [0, 1], got {arr.tolist()}")
    return (tuple(float(c) for c in arr[0]), tuple(float(c) for c in arr[1]))


class ParameterizationQuantity(Quantity):
    """UV coordinates, (n, 2) per vertex or per corner, shown as a pattern.

    Differences from polyscope: ``grid_line_width`` and ``set_angle_shift`` are options
    here (polyscope fixes the former and keeps the latter in its UI). Grid lines and
    checker edges are anti-aliased from screen-space derivatives.
    """

    kind = "parameterization"
    # island_labels before viz_style, so 'checker_islands' can be asked for in one call.
    _KWARG_SETTERS = (
        "checker_size",
        "checker_colors",
        "grid_colors",
        "grid_line_width",
        "cmap",
        "alt_darkness",
        "angle_shift",
        "island_labels",
        "viz_style",
    )

    def __init__(self, structure, name: str, values: Any, defined_on: str, count: int,
                 coords_type: str = "unit"):
        coords_type = check_enum("coords_type", coords_type, ParamCoordsType)
        arr = as_array("values", values, (None, 2), np.float32, count=count)
        super().__init__(structure, name, defined_on, ParameterizationOptions())
        self.values = arr
        self.values.setflags(write=False)
        self.island_labels: np.ndarray | None = None
        self.options.set("coords_type", coords_type, user=False)

    # --- data ---------------------------------------------------------------------------
    @property
    def coords(self) -> np.ndarray:
        """(n, 2) float32 UV coordinates (read-only)."""
        return self.values

    def update_values(self, values: Any) -> None:
        """Replace the UVs (same element count)."""
        arr = as_array("values", values, (None, 2), np.float32, count=self.values.shape[0])
        arr.setflags(write=False)
        self.values = arr
        self.data_version += 1

    def set_island_labels(self, labels: Any) -> None:
        """Set an integer label per face, the islands colored by the 'checker_islands' style.

        Raises
        ------
        ValueError, TypeError
            If ``labels`` is not one integer per face (int32 range).
        """
        n_faces = self.structure.element_count("faces")
        arr = as_array("island_labels", labels, (None,), np.int64, count=n_faces)
        if arr.size and (arr.min() < -(2**31) or arr.max() >= 2**31):
            raise ValueError("'island_labels' must fit in 32-bit signed integers")
        arr = arr.astype(np.int32)
        arr.setflags(write=False)
        self.island_labels = arr
        self.data_version += 1

    def get_island_labels(self) -> np.ndarray | None:
        """The (F,) int32 island label per face, or None if never set."""
        return self.island_labels

    # --- options (polyscope's keyword names) ---------------------------------------------
    def set_viz_style(self, style: str) -> None:
        """Choose the pattern: 'checker', 'checker_islands', 'grid', 'local_check', 'local_rad'.

        Raises
        ------
        ValueError
            For an unknown style, or 'checker_islands' before island labels are set
            (polyscope silently falls back to 'checker' there).
        """
        style = check_enum("viz_style", style, ParamVizStyle)
        if style == "checker_islands" and self.island_labels is None:
            raise ValueError(
                "'viz_style' 'checker_islands' needs island labels: pass island_labels= "
                "(one integer per face) or call set_island_labels first"
            )
        self.options.set("viz_style", style)

    def get_viz_style(self) -> str:
        """The pattern name."""
        return self.options.viz_style

    def set_coords_type(self, coords_type: str) -> None:
        """'unit' (checker size in UV units) or 'world' (in units of the length scale)."""
        self.options.set("coords_type", check_enum("coords_type", coords_type, ParamCoordsType))

    def get_coords_type(self) -> str:
        """'unit' or 'world'."""
        return self.options.coords_type

    def set_checker_size(self, size: float) -> None:
        """Width of one checker cell (and grid spacing, ring width) in UV units."""
        self.options.set("checker_size",
                         check_number("checker_size", size, low=0.0, low_open=True))

    def get_checker_size(self) -> float:
        """Width of one checker cell in UV units."""
        return self.options.checker_size

    def set_checker_colors(self, colors: Any) -> None:
        """The two checker colors, ``(rgb, rgb)``; the second fills the cell at the UV origin."""
        a, b = _color_pair("checker_colors", colors)
        self.options.set("checker_color_1", a)
        self.options.set("checker_color_2", b)

    def get_checker_colors(self) -> tuple[Color3, Color3]:
        """The two checker colors."""
        return (self.options.checker_color_1, self.options.checker_color_2)

    def set_grid_colors(self, colors: Any) -> None:
        """The grid's ``(line, background)`` colors."""
        line, background = _color_pair("grid_colors", colors)
        self.options.set("grid_line_color", line)
        self.options.set("grid_background_color", background)

    def get_grid_colors(self) -> tuple[Color3, Color3]:
        """The grid's (line, background) colors."""
        return (self.options.grid_line_color, self.options.grid_background_color)

    def set_checker_color_1(self, color: Any) -> None:
        """The checker color of cells whose integer coordinates sum to an odd number."""
        self.options.set("checker_color_1", check_color("checker_color_1", color))

    def set_checker_color_2(self, color: Any) -> None:
        """The checker color of the other cells (the one at the UV origin included)."""
        self.options.set("checker_color_2", check_color("checker_color_2", color))

    def set_grid_line_color(self, color: Any) -> None:
        """The color of the grid lines."""
        self.options.set("grid_line_color", check_color("grid_line_color", color))

    def set_grid_background_color(self, color: Any) -> None:
        """The color between the grid lines."""
        self.options.set("grid_background_color", check_color("grid_background_color", color))

    def set_grid_line_width(self, width: float) -> None:
        """Grid line width as a fraction of a cell, in (0, 1]."""
        self.options.set("grid_line_width",
                         check_number("grid_line_width", width, low=0.0, high=1.0,
                                      low_open=True))

    def get_grid_line_width(self) -> float:
        """Grid line width as a fraction of a cell."""
        return self.options.grid_line_width

    def set_cmap(self, cmap: str) -> None:
        """Colormap of the local styles' angle and of the island colors."""
        self.options.set("cmap", check_colormap(cmap))

    def get_cmap(self) -> str:
        """The colormap name."""
        return self.options.cmap

    def set_alt_darkness(self, darkness: float) -> None:
        """Brightness factor in [0, 1] of the dark cells and rings."""
        self.options.set("alt_darkness",
                         check_number("alt_darkness", darkness, low=0.0, high=1.0))

    def get_alt_darkness(self) -> float:
        """Brightness factor of the dark cells and rings."""
        return self.options.alt_darkness

    def set_angle_shift(self, radians: float) -> None:
        """Rotate the angular colormap of the local styles."""
        self.options.set("angle_shift", check_number("angle_shift", radians))

    def get_angle_shift(self) -> float:
        """Rotation of the angular colormap, in radians."""
        return self.options.angle_shift

    def effective_checker_size(self, length_scale: float) -> float:
        """The checker size in UV units ('world' coordinates scale with the length scale)."""
        size = self.options.checker_size
        return size * length_scale if self.options.coords_type == "world" else size

    # --- seams ---------------------------------------------------------------------------
    def seam_edges(self) -> np.ndarray:
        """(S, 2) uint32 vertex pairs of the seams: edges whose two sides disagree on UVs.

        Boundary and non-manifold edges (not exactly two sides) count as seams, as in
        polyscope. Vertex UVs have no seams but the boundary.
        """
        poly = self.structure.polygons
        n = poly.n_corners
        if n == 0:
            return np.zeros((0, 2), np.uint32)
        tail = np.arange(n, dtype=np.int64)
        face = np.repeat(np.arange(poly.n_faces), poly.degrees())
        tip = np.where(tail + 1 == poly.face_start[face + 1], poly.face_start[face], tail + 1)
        vt, vh = poly.corner_vertex[tail].astype(np.int64), poly.corner_vertex[tip]
        if self.defined_on == "corners":
            uv_t, uv_h = self.values[tail], self.values[tip]
        else:
            uv_t, uv_h = self.values[vt], self.values[vh]
        # Canonical direction: lower vertex first, its UV first.
        flip = vt > vh
        lo, hi = np.where(flip, vh, vt), np.where(flip, vt, vh)
        uv_lo = np.where(flip[:, None], uv_h, uv_t)
        uv_hi = np.where(flip[:, None], uv_t, uv_h)
        key = (lo << 32) | hi
        order = np.argsort(key, kind="stable")
        key, sides = key[order], np.concatenate([uv_lo, uv_hi], axis=1)[order]
        starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
        counts = np.diff(np.r_[starts, key.size])
        # An edge with two sides is a seam when the second side's UVs differ from the first.
        differs = np.zeros(starts.size, bool)
        two = counts == 2
        differs[two] = np.any(sides[starts[two]] != sides[starts[two] + 1], axis=1)
        seam = differs | (counts != 2)
        k = key[starts[seam]]
        return np.stack([k >> 32, k & 0xFFFFFFFF], axis=1).astype(np.uint32)

    def create_curve_network_from_seams(self, structure_name: str = "") -> CurveNetwork:
        """Register the seams as a curve network (default name '<mesh> - <quantity> - seams')."""
        # Registration lives above the data layers; imported here, when asked for.
        from .._registration import register_curve_network

        if structure_name != "":
            check_name("create_curve_network_from_seams", structure_name)
        name = structure_name or f"{self.structure.name} - {self.name} - seams"
        edges = self.seam_edges()
        used, dense = np.unique(edges, return_inverse=True)
        nodes = np.asarray(self.structure.vertices)[used]
        cn = register_curve_network(name, nodes, dense.reshape(-1, 2).astype(np.int64))
        cn.set_transform(self.structure.get_transform())
        return cn


class PointParameterizationQuantity(ParameterizationQuantity):
    """(N, 2) UV coordinates per point of a point cloud, shown as the pattern's color at
    each point's UV (a point has one UV, so each sphere is one color).

    Points have no faces: no island labels ('checker_islands') and no seams.
    """

    _KWARG_SETTERS = ParameterizationQuantity._KWARG_SETTERS

    def _configure(self, kwargs: dict[str, Any], where: str) -> bool | None:
        # polyscope's keyword, named here so the error says what a point cloud lacks
        if kwargs.get("create_curve_network_from_seams") is not None:
            raise ValueError("'create_curve_network_from_seams': a point cloud "
                             "parameterization has no seams")
        kwargs.pop("create_curve_network_from_seams", None)
        return super()._configure(kwargs, where)

    def set_island_labels(self, labels: Any) -> None:
        """Not available: island labels are per face and points have none."""
        raise ValueError("'island_labels': a point cloud parameterization has no faces "
                         "to label")

    def set_viz_style(self, style: str) -> None:
        """'checker', 'grid', 'local_check' or 'local_rad' ('checker_islands' needs faces)."""
        style = check_enum("viz_style", style, ParamVizStyle)
        if style == "checker_islands":
            raise ValueError("'viz_style' 'checker_islands' needs faces; a point cloud takes "
                             "'checker', 'grid', 'local_check' or 'local_rad'")
        super().set_viz_style(style)

    def seam_edges(self) -> np.ndarray:
        raise ValueError("a point cloud parameterization has no seams")

    def create_curve_network_from_seams(self, structure_name: str = "") -> CurveNetwork:
        raise ValueError("a point cloud parameterization has no seams")
