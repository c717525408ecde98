"""``import sciscope.implot``: implot for user callbacks, under imgui-bundle's names and
polyscope's CamelCase ones (``PlotLine``, ``ImPlotFlags_NoLegend``; see sciscope.imgui)."""

from __future__ import annotations

from typing import Any

from imgui_bundle import implot as _implot

from .imgui import polyscope_names

_lookup = polyscope_names(_implot, "ImPlot")


def __getattr__(name: str) -> Any:
    value = _lookup(name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(dir(_implot)))
