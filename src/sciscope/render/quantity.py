"""The GPU side of quantities: one bind group (group 2) per drawn quantity.

Every renderer uses this for whatever quantity colors its structure, so the scalar and
color paths exist once. The painter names the shader kind (``QUANTITY_KIND`` override) and
writes the uniforms; the fragment shader evaluates the colormap from the raw values.
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..quantities import ColorQuantity, Quantity, ScalarQuantity
from .layout import QUANTITY
from .resources import SharedResources, create_uniform, write_storage

KIND_NONE, KIND_SCALAR, KIND_COLOR = 0, 1, 2


def quantity_kind(q: Quantity | None) -> int:
    if isinstance(q, ScalarQuantity):
        return KIND_SCALAR
    if isinstance(q, ColorQuantity):
        return KIND_COLOR
    return KIND_NONE


class QuantityBinding:
    """Keeps the group-2 bind group of one structure in step with its shown quantity."""

    def __init__(self, device: wgpu.GPUDevice, shared: SharedResources, label: str):
        self.device = device
        self.shared = shared
        self.label = label
        self.uniform = create_uniform(device, QUANTITY, f"{label} quantity uniform")
        self.values_buf: wgpu.GPUBuffer | None = None
        self.bind_group: wgpu.GPUBindGroup | None = None
        self._seen: tuple | None = None
        self._bind_key: tuple | None = None

    def sync(self, q: Quantity | None) -> None:
        data_key = (id(q), q.data_version if q else -1)
        if data_key != self._seen:
            values = self._values(q)
            self.values_buf = write_storage(self.device, self.values_buf, values,
                                            f"{self.label} quantity values")
            self._seen = data_key
        self._write_uniform(q)
        cmap = q.options.cmap if isinstance(q, ScalarQuantity) else "viridis"
        bind_key = (id(self.values_buf), cmap)
        if bind_key != self._bind_key:
            self.bind_group = self.device.create_bind_group(
                layout=self.shared.quantity_layout,
                entries=[
                    {"binding": 0, "resource": {"buffer": self.uniform}},
                    {"binding": 1, "resource": {"buffer": self.values_buf}},
                    {"binding": 2, "resource": self.shared.colormap_view(cmap)},
                    {"binding": 3, "resource": self.shared.sampler},
                ],
            )
            self._bind_key = bind_key

    @staticmethod
    def _values(q: Quantity | None) -> np.ndarray:
        if isinstance(q, (ScalarQuantity, ColorQuantity)):
            return q.values
        return np.zeros(4, np.float32)

    def _write_uniform(self, q: Quantity | None) -> None:
        u = QUANTITY.new()
        if isinstance(q, ScalarQuantity):
            lo, hi = q.options.vminmax
            u["vmin"], u["vmax"] = lo, hi
            u["isoline_period"] = q.effective_isoline_period()
            u["isoline_darkness"] = q.options.isoline_darkness
            u["isolines_enabled"] = int(q.options.isolines_enabled and q.datatype != "categorical")
            u["categorical"] = int(q.datatype == "categorical")
            u["missing_color"] = (*q.options.missing_color, 1.0)
            u["isoline_style"] = int(q.options.isoline_style == "contour")
            u["contour_thickness"] = q.options.isoline_contour_thickness
        self.device.queue.write_buffer(self.uniform, 0, u.tobytes())
