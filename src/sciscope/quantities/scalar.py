"""Scalar quantities: one value per element, colored through a colormap per fragment."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.colormaps import DEFAULT_CMAP, check_colormap
from ..core.options import Options, option
from ..core.typing import ScalarDataType
from ..core.validation import as_array, check_bool, check_enum, check_number
from .base import Quantity


@dataclass
class ScalarOptions(Options):
    enabled: bool = option(False, doc="drawn on the structure")
    cmap: str = option("viridis", tier="pipeline", doc="colormap name (polyscope or cmap)")
    vminmax: tuple[float, float] = option((0.0, 1.0), doc="values mapped to the colormap ends")
    isolines_enabled: bool = option(False, doc="dark stripes at regular value intervals")
    isoline_width: float = option(0.0, doc="value period of the stripes; 0 picks 2% of range")
    isoline_darkness: float = option(0.7, doc="how dark the stripes are, in [0, 1]")
    missing_color: tuple[float, float, float] = option(
        (0.6, 0.6, 0.6), doc="color of NaN values (they are left out of the range)"
    )


class ScalarQuantity(Quantity):
    """A scalar per element; NaN marks a missing value."""

    kind = "scalar"
    _KWARG_SETTERS = (
        "vminmax",
        "cmap",
        "isolines_enabled",
        "isoline_width",
        "isoline_darkness",
        "missing_color",
    )

    def __init__(self, structure, name: str, values: Any, defined_on: str, count: int,
                 datatype: str = "standard"):
        self.datatype = check_enum("datatype", datatype, ScalarDataType)
        arr = as_array("values", values, (None,), np.float32, finite=False, count=count)
        if np.isinf(arr).any():
            raise ValueError("'values' must not hold inf (NaN marks missing values)")
        if self.datatype == "categorical":
            finite = arr[np.isfinite(arr)]
            if finite.size and not np.all(finite == np.round(finite)):
                raise ValueError("'values' of a categorical quantity must be whole numbers")
        super().__init__(structure, name, defined_on, ScalarOptions())
        self.values = arr
        self.values.setflags(write=False)
        self.options.set("cmap", DEFAULT_CMAP[self.datatype], user=False)
        self.options.set("vminmax", self.data_range(), user=False)

    # --- range ------------------------------------------------------------------------
    def data_range(self) -> tuple[float, float]:
        """The default color range: finite min/max, symmetric about 0 or from 0."""
        finite = self.values[np.isfinite(self.values)]
        if finite.size == 0:
            return (0.0, 1.0)
        lo, hi = float(finite.min()), float(finite.max())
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

    def set_isoline_width(self, width: float) -> None:
        self.options.set("isoline_width", check_number("isoline_width", width, low=0.0))

    def set_isoline_darkness(self, darkness: float) -> None:
        v = check_number("isoline_darkness", darkness, low=0.0, high=1.0)
        self.options.set("isoline_darkness", v)

    def set_missing_color(self, color) -> None:
        from ..core.validation import check_color

        self.options.set("missing_color", check_color("missing_color", color))

    def update_values(self, values: Any) -> None:
        """Replace the values in place (same element count); keeps the range."""
        arr = as_array("values", values, (None,), np.float32, finite=False,
                       count=self.values.shape[0])
        self.values = arr
        self.values.setflags(write=False)
        self.data_version += 1

    def effective_isoline_period(self) -> float:
        lo, hi = self.options.vminmax
        return self.options.isoline_width or max(abs(hi - lo), 1e-12) * 0.02
