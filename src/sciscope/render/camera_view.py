"""Camera view renderer: the frustum widget as tubes, through the curve network renderer.

The widget (structures/camera_view.py ``widget_lines``) is mirrored into a private
CurveNetwork that never enters the registry; its renderer draws it. Nodes are rewritten only
when the camera, the focal length or the length scale changes.
"""

from __future__ import annotations

import numpy as np

from ..core.options import Scaled
from ..structures.camera_view import WIDGET_EDGES, CameraView
from ..structures.curve_network import CurveNetwork, CurveNetworkOptions
from ..structures.structure import Structure
from .curve_network import CurveNetworkRenderer
from .renderer import StructureRenderer, register_renderer


def _widget_network(name: str) -> CurveNetwork:
    # Built by hand: CurveNetwork() would take a palette color from the registration sequence.
    cn = CurveNetwork.__new__(CurveNetwork)
    cn.nodes = np.zeros((8, 3), np.float32)
    cn.edges = WIDGET_EDGES
    Structure.__init__(cn, f"{name} widget", CurveNetworkOptions())
    return cn


@register_renderer(CameraView)
class CameraViewRenderer(StructureRenderer):
    passes = ("opaque", "transparent")

    def __init__(self, frame, structure: CameraView):
        super().__init__(frame, structure)
        self.widget = _widget_network(structure.name)
        self.inner = CurveNetworkRenderer(frame, self.widget)
        self._widget_key = None

    def sync(self, frame) -> None:
        cv: CameraView = self.structure
        o = cv.options
        key = (id(cv.params), cv.data_version, o.widget_focal_length, frame.length_scale)
        if key != self._widget_key:
            nodes, _ = cv.widget_lines(frame.length_scale)
            self.widget.nodes = nodes
            self.widget.data_version += 1
            self._widget_key = key
        wo = self.widget.options
        for field, value in (
            ("color", o.widget_color),
            ("radius", Scaled(cv.widget_radius(frame.length_scale), relative=False)),
            ("transform", o.transform),
            ("transparency", o.transparency),
            ("material", o.material),
        ):
            if not _same(getattr(wo, field), value):
                wo.set(field, value)
        self.inner.pick_id = 0
        self.inner.sync(frame)

    def is_transparent(self) -> bool:
        return self.structure.options.transparency < 1.0

    def draw(self, pass_kind: str, rpass, frame) -> None:
        self.inner.draw(pass_kind, rpass, frame)

    def release(self) -> None:
        self.inner.release()
        super().release()


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b)
    return a == b
