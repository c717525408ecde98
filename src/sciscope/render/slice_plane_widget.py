"""Slice plane handles, drawn by the curve network renderer (no shader of their own).

Each active plane with ``draw_widget`` on gets an unregistered :class:`CurveNetwork` of
the handle's curves (core/slice_plane_widget.py) in the plane's color, ignoring every
slice plane, and a :class:`CurveNetworkRenderer` that draws it in the opaque pass.
"""

from __future__ import annotations

import numpy as np

from ..core import palette
from ..core.slice_plane_widget import TUBE_RADIUS, widget_curves
from ..structures.curve_network import CurveNetwork
from .curve_network import CurveNetworkRenderer


class _Handle(CurveNetwork):
    """A plane's handle: cut by no slice plane (it would cut itself)."""

    def ignored_slice_planes(self) -> set[str]:
        from ..core.scene import scene

        return {p.get_name() for p in scene.slice_planes}


def _handle(nodes: np.ndarray, edges: np.ndarray, color) -> _Handle:
    count = palette._counter["i"]  # a handle takes no color from the structure sequence
    try:
        return _Handle("slice plane handle", nodes, edges, color=color, material="flat",
                       radius=TUBE_RADIUS)
    finally:
        palette._counter["i"] = count


class SlicePlaneWidgets:
    """One handle (structure + curve renderer) per plane name, rebuilt when it moved."""

    def __init__(self) -> None:
        self._handles: dict[str, tuple[tuple, CurveNetworkRenderer]] = {}

    def sync(self, frame) -> list[CurveNetworkRenderer]:
        ls = frame.length_scale
        shown = []
        names = set()
        for plane in frame.scene.slice_planes.active_planes():
            if not plane.get_draw_widget():
                continue
            name = plane.get_name()
            names.add(name)
            key = (tuple(plane.get_center()), tuple(plane.get_normal()), plane.get_color(), ls)
            entry = self._handles.get(name)
            if entry is None or entry[0] != key:
                nodes, edges = widget_curves(plane, ls)
                if entry is not None and entry[1].structure.n_nodes() == nodes.shape[0]:
                    renderer = entry[1]
                    renderer.structure.update_node_positions(nodes)
                    renderer.structure.set_color(plane.get_color())
                else:
                    renderer = CurveNetworkRenderer(
                        frame, _handle(nodes, edges, plane.get_color()))
                    # Its tubes' pipelines start building beside the frame's other work.
                    renderer.prefetch_pipelines(frame)
                self._handles[name] = (key, renderer)
            renderer = self._handles[name][1]
            renderer.sync(frame)
            shown.append(renderer)
        for gone in set(self._handles) - names:
            self._handles.pop(gone)[1].release()
        return shown

    def draw(self, renderers: list[CurveNetworkRenderer], rpass, frame) -> None:
        for r in renderers:
            r.draw("opaque", rpass, frame)
