"""Slice planes on the GPU: the planes' storage array and the drawn translucent planes.

:class:`SlicePlaneArray` holds ``b_slice_planes`` of the camera bind group
(snippets/slice_planes.wgsl); the frame graph writes it once per frame, and the active
count goes into the camera uniform. :class:`SlicePlaneRenderer` draws each plane with
``draw_plane`` on as a gridded square, after the opaque pass (depth tested, not written).
The handle (``set_draw_widget``) is drawn by render/slice_plane_widget.py.
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..core.scene import Scene
from ..core.slice_plane import MAX_SLICE_PLANES, SlicePlane, ignore_mask
from .layout import SLICE_PLANE, SLICE_PLANE_DRAW
from .renderer import overlay_pipeline
from .resources import BU, create_uniform, uniform_entry


class SlicePlaneArray:
    """The fixed-size storage array of world-space planes (MAX_SLICE_PLANES entries)."""

    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        self.buffer = device.create_buffer(label="slice planes",
                                           size=SLICE_PLANE.size * MAX_SLICE_PLANES,
                                           usage=BU.STORAGE | BU.COPY_DST)
        self._bytes = b""

    def write(self, scene: Scene) -> int:
        """Upload the active planes (only when they changed); return how many."""
        planes = scene.slice_planes.active_planes()
        data = np.zeros(MAX_SLICE_PLANES, SLICE_PLANE.dtype)
        for i, plane in enumerate(planes):
            data[i]["normal"] = plane.get_normal()
            data[i]["offset"] = plane.offset()
        raw = data.tobytes()
        if raw != self._bytes:
            self.device.queue.write_buffer(self.buffer, 0, raw)
            self._bytes = raw
        return len(planes)


def ignore_mask_of(scene: Scene, structure) -> int:
    """Bit i: active plane i does not cut ``structure`` (its ignore list)."""
    ignored = structure.ignored_slice_planes()
    return ignore_mask(scene.slice_planes.active_planes(), ignored) if ignored else 0


def _plane_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.array([0.0, 1.0, 0.0]) if abs(normal[1]) < 0.9 else np.array([0.0, 0.0, 1.0])
    u = np.cross(helper, normal)
    u /= np.linalg.norm(u)
    return u, np.cross(normal, u)


class SlicePlaneRenderer:
    """Draws the planes whose ``draw_plane`` is on (one small uniform per plane)."""

    def __init__(self, device: wgpu.GPUDevice, shared):
        self.device = device
        self.shared = shared
        self.layout = device.create_bind_group_layout(
            label="slice plane draw", entries=[uniform_entry(0, SLICE_PLANE_DRAW)]
        )
        self._slots: list[tuple[wgpu.GPUBuffer, wgpu.GPUBindGroup]] = []
        self._pipelines: dict[bool, wgpu.GPURenderPipeline] = {}

    def _slot(self, i: int):
        while len(self._slots) <= i:
            buf = create_uniform(self.device, SLICE_PLANE_DRAW, "slice plane draw")
            group = self.device.create_bind_group(
                layout=self.layout, entries=[{"binding": 0, "resource": {"buffer": buf}}])
            self._slots.append((buf, group))
        return self._slots[i]

    def _get_pipeline(self, peel: bool, color_format: str) -> wgpu.GPURenderPipeline:
        """Blended without depth writes in the scene pass; in a depth-peeling layer,
        premultiplied and writing depth (as every peeled layer)."""
        key = (peel, color_format)
        if key not in self._pipelines:
            from .shader import shader_module

            module = shader_module(self.device, "slice_plane.wgsl")
            layout = self.device.create_pipeline_layout(
                bind_group_layouts=[self.shared.camera_layout, self.layout])
            self._pipelines[key] = overlay_pipeline(self.device, "slice plane", layout, module,
                                                    {}, color_format, peel)
        return self._pipelines[key]

    def draw_layer(self, rpass: wgpu.GPURenderPassEncoder, frame) -> None:
        """Draw the planes into one depth-peeling layer (render/peel.py)."""
        self.draw(rpass, frame)

    def drawn_planes(self, scene: Scene) -> list[SlicePlane]:
        return [p for p in scene.slice_planes.active_planes() if p.get_draw_plane()]

    def draw(self, rpass: wgpu.GPURenderPassEncoder, frame) -> None:
        planes = self.drawn_planes(frame.scene)
        if not planes:
            return
        low, high, ls = frame.scene.extents()
        extent = max(float(np.linalg.norm(high - low)), ls)
        rpass.set_pipeline(self._get_pipeline(frame.peel, frame.color_format))
        rpass.set_bind_group(0, frame.camera_bind_group)
        for i, plane in enumerate(planes):
            buf, group = self._slot(i)
            normal = plane.get_normal()
            axis_u, axis_v = _plane_axes(normal)
            u = SLICE_PLANE_DRAW.new()
            u["center"] = (*plane.get_center(), 1.0)
            u["axis_u"] = (*axis_u, 0.0)
            u["axis_v"] = (*axis_v, 0.0)
            u["color"] = (*plane.get_color(), plane.get_transparency())
            u["grid_color"] = (*plane.get_grid_line_color(), 1.0)
            u["extent"] = extent
            u["cell_size"] = 0.1 * ls
            self.device.queue.write_buffer(buf, 0, u.tobytes())
            rpass.set_bind_group(1, group)
            rpass.draw(6)
