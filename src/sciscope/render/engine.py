"""The engine: the device, its shared caches and the frame graph, created on first use."""

from __future__ import annotations

from typing import Any

import numpy as np
import wgpu

from ..core.scene import Scene
from . import (  # noqa: F401
    curve_network,
    point_cloud,
    surface_mesh,
    vectors,
    volume_grid,
    volume_mesh,
)
from .camera_view import CameraViewRenderer  # noqa: F401
from .device import DeviceInfo, get_device
from .frame import FrameGraph
from .resources import TU, SharedResources

# A plain unorm target: the composite pass encodes sRGB itself, and the UI pass then blends
# imgui's sRGB colors in sRGB space, as imgui's look assumes (an -srgb target would blend
# them in linear space: translucent panels come out washed out).
OFFSCREEN_FORMAT = "rgba8unorm"


class Engine:
    def __init__(self, info: DeviceInfo):
        self.info = info
        self.device = info.device
        self.shared = SharedResources(self.device)
        self.frame_graph = FrameGraph(self.device, self.shared)
        self._offscreen: tuple[int, int, wgpu.GPUTexture] | None = None

    def _offscreen_target(self, width: int, height: int) -> wgpu.GPUTexture:
        if self._offscreen is None or self._offscreen[:2] != (width, height):
            tex = self.device.create_texture(
                label="offscreen", size=(width, height, 1), format=OFFSCREEN_FORMAT,
                usage=TU.RENDER_ATTACHMENT | TU.COPY_SRC,
            )
            self._offscreen = (width, height, tex)
        return self._offscreen[2]

    def render_to_array(self, scene: Scene, transparent_bg: bool = True,
                        ui: Any = None) -> np.ndarray:
        """Render one frame at the window size and read it back: (H, W, 4) uint8 RGBA.

        ``ui``: the UI layer drawn as the frame graph's last pass (None: no UI).
        """
        w, h = scene.camera.width, scene.camera.height
        tex = self._offscreen_target(w, h)
        self.frame_graph.render(scene, tex.create_view(), OFFSCREEN_FORMAT, w, h,
                                transparent_bg, ui=ui)
        data = self.device.queue.read_texture(
            {"texture": tex, "origin": (0, 0, 0), "mip_level": 0},
            {"offset": 0, "bytes_per_row": w * 4, "rows_per_image": h},
            (w, h, 1),
        )
        return np.frombuffer(data, np.uint8).reshape(h, w, 4).copy()


_engine: Engine | None = None


def get_engine() -> Engine:
    global _engine
    if _engine is None:
        _engine = Engine(get_device())
    return _engine
