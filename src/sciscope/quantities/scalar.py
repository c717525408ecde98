"""Scalar quantities: one value per element, colored through a colormap per fragment."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.array_cache import derived, keep, kept
from ..core.colormaps import DEFAULT_CMAP, check_colormap
from ..core.options import Options, option
from ..core.typing import ScalarDataType
from ..core.validation import as_array, check_bool, check_enum, check_number
from .base import Quantity


@dataclass(eq=False, repr=False)
class ScalarOptions(Options):
    """Options of a scalar quantity: colormap, range, isolines."""

    enabled: bool = option(False, doc="drawn on the structure")
    cmap: str = option("viridis", tier="pipeline", doc="colormap name (polyscope or cmap)")
    vminmax: tuple[float, float] = option((0.0, 1.0), doc="values mapped to the colormap ends")
    isolines_enabled: bool = option(False, doc="isolines at regular value intervals")
    isoline_style: str = option("stripe", doc="'stripe' (alternating bands) or 'contour'")
    isoline_period: float | None = option(None, doc="value spacing; None: 2% of the range")
    isoline_period_relative: bool = option(False, doc="period is a fraction of the range")
    isoline_darkness: float = option(0.7, doc="brightness factor of the isolines, in [0, 1]",
                                     range=(0.0, 1.0))
    isoline_contour_thickness: float = option(0.3, doc="contour width, in pixels / 3")
    missing_color: tuple[float, float, float] = option(
        (0.6, 0.6, 0.6), doc="color of NaN values (they are left out of the range)"
    )
    onscreen_colorbar_enabled: bool = option(
        False, doc="a colorbar of the colormap and range drawn over the scene in the window")
    onscreen_colorbar_location: tuple[float, float] = option(
        (-1.0, -1.0), doc="top-left corner of the colorbar in pixels; (-1, -1): automatic")


class ScalarQuantity(Quantity):
    """A scalar per element; NaN marks a missing value."""

    kind = "scalar"
    options_class: type[ScalarOptions] = ScalarOptions
    _KWARG_SETTERS = (
        "vminmax",
        "cmap",
        "isolines_enabled",
        "isoline_style",
        "isoline_period",
        "isoline_width",
        "isoline_darkness",
        "isoline_contour_thickness",
        "missing_color",
        "onscreen_colorbar_enabled",
        "onscreen_colorbar_location",
    )

    def _configure(self, kwargs: dict[str, Any], where: str) -> bool | None:
        # Polyscope applies 'isoline_period_relative' together with the period.
        old_name = kwargs.pop("isoline_width_relative", None)
        relative = kwargs.pop("isoline_period_relative", old_name)
        if relative is not None:
            self.options.set("isoline_period_relative",
                             check_bool("isoline_period_relative", relative))
        return super()._configure(kwargs, where)

    def __init__(self, structure, name: str, values: Any, defined_on: str, count: int,
                 datatype: str = "standard"):
        self.datatype = check_enum("datatype", datatype, ScalarDataType)
        # Categorical values that are not whole numbers are accepted, as polyscope does:
        # each draws as the category of its nearest whole number (the shader rounds).
        arr = self._checked_values(values, count, name)
        super().__init__(structure, name, defined_on, self.options_class())
        self.values = arr
        self.values.setflags(write=False)
        self.options.set("cmap", DEFAULT_CMAP[self.datatype], user=False)
        self.options.set("vminmax", self.data_range(), user=False)

    def _checked_values(self, values: Any, count: int, name: str) -> np.ndarray:
        """``values`` as float32, NaN allowed (missing, with polyscope's invalid-values
        warning), inf not. An array with every value finite keeps its bounds for
        :meth:`data_range`, found by the same min and max."""
        arr = as_array("values", values, (None,), np.float32, finite=False, count=count)
        lo, hi = (float(arr.min()), float(arr.max())) if arr.size else (math.nan, math.nan)
        if math.isfinite(lo) and math.isfinite(hi):
            keep(self, "_bounds_cache", arr, (lo, hi))
        elif np.isinf(arr).any():
            raise ValueError("'values' must not hold inf (NaN marks missing values)")
        elif arr.size:
            from .._logging import warn_invalid_values

            warn_invalid_values(f"values of quantity {name!r}")
        return arr

    # --- range ------------------------------------------------------------------------
    def data_range(self) -> tuple[float, float]:
        """The default color range, following polyscope's rules.

        Min/max of the finite values (no finite value: (-1, 1)); a range that is tiny
        relative to the magnitude is widened to mid +- 1e-5 * magnitude; symmetric data
        maps [-m, m] with m the largest magnitude, magnitude data maps [0, max].
        Kept until the values are replaced (frames ask for it, through the isoline
        period: a pass over 2.5M values cost 6 ms a frame).
        """
        return derived(self, "_range_cache", self.values, self._range_of)

    def _range_of(self, values: np.ndarray) -> tuple[float, float]:
        bounds = kept(self, "_bounds_cache", values)
        if bounds is not None:
            lo, hi = bounds[1]
        else:
            finite = values[np.isfinite(values)]
            lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
        eps = 1e-5
        mag = max(abs(lo), abs(hi))
        if mag < eps:
            lo, hi = -eps, eps
        elif (hi - lo) / mag < eps:
            mid = 0.5 * (lo + hi)
            lo, hi = mid - mag * eps, mid + mag * eps
        if self.datatype == "symmetric":
            m = max(abs(lo), abs(hi))
            return (-m, m)
        if self.datatype == "magnitude":
            return (0.0, hi)
        return (lo, hi)

    # --- setters (polyscope names) --------------------------------------------------
    def set_vminmax(self, vminmax) -> None:
        arr = as_array("vminmax", vminmax, (2,), np.float64)
        self.options.set("vminmax", (float(arr[0]), float(arr[1])))

    def get_vminmax(self) -> tuple[float, float]:
        return self.options.vminmax

    def set_cmap(self, cmap: str) -> None:
        self.options.set("cmap", check_colormap(cmap))

    def get_cmap(self) -> str:
        return self.options.cmap

    def set_isolines_enabled(self, enabled: bool) -> None:
        self.options.set("isolines_enabled", check_bool("isolines_enabled", enabled))

    def set_isoline_style(self, style: str) -> None:
        if style not in ("stripe", "contour"):
            raise ValueError(f"'isoline_style' must be 'stripe' or 'contour', got {style!r}")
        self.options.set("isoline_style", style)

    def set_isoline_period(self, period: float, relative: bool | None = None) -> None:
        """Value spacing of the isolines (enables them, as polyscope does)."""
        value = check_number("isoline_period", period, low=0.0, low_open=True)
        if relative is not None:
            self.options.set("isoline_period_relative", check_bool("relative", relative))
        self.options.set("isoline_period", value)
        self.options.set("isolines_enabled", True)

    def set_isoline_width(self, width: float) -> None:
        """Older polyscope name of :meth:`set_isoline_period`."""
        self.set_isoline_period(check_number("isoline_width", width, low=0.0, low_open=True))

    def set_isoline_darkness(self, darkness: float) -> None:
        v = check_number("isoline_darkness", darkness, low=0.0, high=1.0)
        self.options.set("isoline_darkness", v)
        self.options.set("isolines_enabled", True)

    def set_isoline_contour_thickness(self, thickness: float) -> None:
        v = check_number("isoline_contour_thickness", thickness, low=0.0, low_open=True)
        self.options.set("isoline_contour_thickness", v)
        self.options.set("isolines_enabled", True)

    def set_missing_color(self, color) -> None:
        from ..core.validation import check_color

        self.options.set("missing_color", check_color("missing_color", color))

    def set_onscreen_colorbar_enabled(self, enabled: bool) -> None:
        """Show a colorbar (this quantity's colormap, its range and five value labels)
        over the scene in the window while the quantity is shown. It is part of the UI:
        screenshots show it only with ``include_UI=True``, as in polyscope, where it is
        drawn by imgui too."""
        self.options.set("onscreen_colorbar_enabled",
                         check_bool("onscreen_colorbar_enabled", enabled))

    def get_onscreen_colorbar_enabled(self) -> bool:
        return bool(self.options.onscreen_colorbar_enabled)

    def set_onscreen_colorbar_location(self, location) -> None:
        """Where the colorbar's top-left corner goes, in pixels from the window's top-left
        corner (UI units). (-1, -1), the default, places it automatically: at the top
        right, left of what the UI shows there, bars of several quantities side by side.

        Raises
        ------
        ValueError
            Unless ``location`` is two finite numbers, each >= 0 or both -1.
        """
        arr = as_array("onscreen_colorbar_location", location, (2,), np.float64)
        x, y = float(arr[0]), float(arr[1])
        if (x, y) != (-1.0, -1.0) and (x < 0.0 or y < 0.0):
            raise ValueError("'onscreen_colorbar_location' must be (x, y) pixels >= 0, or "
                             f"(-1, -1) for automatic placement, got {(x, y)}")
        self.options.set("onscreen_colorbar_location", (x, y))

    def get_onscreen_colorbar_location(self) -> tuple[float, float]:
        return self.options.onscreen_colorbar_location

    def update_values(self, values: Any) -> None:
        """Replace the values in place (same element count); keeps the range."""
        arr = self._checked_values(values, self.values.shape[0], self.name)
        self.values = arr
        self.values.setflags(write=False)
        self.data_version += 1

    def effective_isoline_period(self, length_scale: float = 1.0) -> float:
        """The isoline spacing in value units (``length_scale`` is for length-based
        spacings, as distance stripes have)."""
        lo, hi = self.data_range()
        span = max(abs(hi - lo), 1e-12)
        period = self.options.isoline_period
        if period is None:
            return 0.02 * span
        return period * span if self.options.isoline_period_relative else period
