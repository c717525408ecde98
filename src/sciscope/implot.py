"""``import sciscope.implot``: implot for user callbacks, under imgui-bundle's names and
polyscope's CamelCase ones (``PlotLine``, ``ImPlotFlags_NoLegend``; see sciscope.imgui)."""

from __future__ import annotations

from imgui_bundle import implot as _implot

from .imgui import polyscope_names

__getattr__, __dir__ = polyscope_names(globals(), _implot, "ImPlot")
