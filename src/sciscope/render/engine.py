"""The engine: the device, its shared caches and the frame graph, created on first use."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
import wgpu

from ..core.scene import Scene
from . import (  # noqa: F401
    curve_network,
    device,
    gaussian_particles,
    point_cloud,
    sparse_volume_grid,
    surface_mesh,
    vectors,
    volume_grid,
    volume_mesh,
)
from .camera_view import CameraViewRenderer  # noqa: F401
from .device import DeviceInfo, get_device
from .frame import DIRECT_FORMAT, FrameGraph
from .readback import TextureReader
from .resources import TU, SharedResources

# A plain unorm target: the composite pass encodes sRGB itself, and the UI pass then blends
# imgui's sRGB colors in sRGB space, as imgui's look assumes (an -srgb target would blend
# them in linear space: translucent panels come out washed out).
OFFSCREEN_FORMAT = "rgba8unorm"
T = TypeVar("T")


class Engine:
    def __init__(self, info: DeviceInfo):
        self.info = info
        self.device = info.device
        self.shared = SharedResources(self.device, bake_matcaps=info.software)
        self.frame_graph = FrameGraph(self.device, self.shared)
        self._offscreen: tuple[int, int, wgpu.GPUTexture] | None = None
        self._offscreen_views: tuple = ()  # its plain and its DIRECT_FORMAT view
        self.reader = TextureReader(self.device)
        self._prepared: tuple[int, int] | None = None  # the size prepare_targets made

    def _offscreen_target(self, width: int, height: int) -> wgpu.GPUTexture:
        if self._offscreen is None or self._offscreen[:2] != (width, height):
            tex = self.device.create_texture(
                label="offscreen", size=(width, height, 1), format=OFFSCREEN_FORMAT,
                usage=TU.RENDER_ATTACHMENT | TU.COPY_SRC, view_formats=[DIRECT_FORMAT],
            )
            self._offscreen = (width, height, tex)
            self._offscreen_views = (tex.create_view(), tex.create_view(format=DIRECT_FORMAT))
        return self._offscreen[2]

    def prepare_targets(self, scene: Scene) -> None:
        """Make a frame's targets at the window size (the offscreen color, the depth, the
        readback buffer) and clear them once, without waiting. On a CPU rasterizer the
        first write to each page of new memory is a page fault: ~4,400 of them at
        1280x720, some 10 ms of a first frame, which the driver's threads take here while
        the caller goes on (init does this; so does a window size set before the first
        frame)."""
        w, h = scene.camera.width, scene.camera.height
        if self._prepared == (w, h):
            return
        self._prepared = (w, h)
        tex = self._offscreen_target(w, h)
        encoder = self.device.create_command_encoder(label="first targets")
        self.frame_graph.clear_targets(encoder, self._offscreen_views[0], w, h)
        self.reader.encode_copy(encoder, tex, w, h)
        self.device.queue.submit([encoder.finish()])

    def render_to_array(self, scene: Scene, transparent_bg: bool = True,
                        ui: Any = None) -> np.ndarray:
        """Render one frame at the window size and read it back: (H, W, 4) uint8 RGBA.

        ``ui``: the UI layer drawn as the frame graph's last pass (None: no UI).
        """
        w, h = scene.camera.width, scene.camera.height
        tex = self._offscreen_target(w, h)
        view, direct = self._offscreen_views
        while True:
            self.frame_graph.render(scene, view, OFFSCREEN_FORMAT, w, h, transparent_bg, ui=ui,
                                    direct_target=direct,
                                    then=lambda encoder: self.reader.encode_copy(encoder, tex,
                                                                                 w, h))
            pixels = self.reader.take(w, h)
            self.frame_graph.start_later_builds()
            # False where 'pretty' found layers behind those it drew; each time, its
            # layer count grows, up to transparency_render_passes, where it is True.
            if self.frame_graph.peel.confirm():
                return pixels


_engine: Engine | None = None


def get_engine() -> Engine:
    global _engine
    if _engine is None:
        _engine = Engine(get_device())
    return _engine


#: whether init and a window size set before the first frame prepare the frame's targets
#: (Engine.prepare_targets); None: on CPU rasterizers, where new memory costs page faults
PREPARE_TARGETS: bool | None = None


def prepare_first_frame() -> None:
    """Where the engine exists and has drawn no frame yet: Engine.prepare_targets where
    PREPARE_TARGETS says so, then start building the ground's pipelines
    (FrameGraph.prefetch_ground; last, since the workers' Python then competes with the
    caller's for the interpreter lock)."""
    from ..core.scene import scene

    engine = _engine
    if engine is None or engine.frame_graph.frames_rendered:
        return
    if PREPARE_TARGETS if PREPARE_TARGETS is not None else engine.info.software:
        engine.prepare_targets(scene)
    engine.frame_graph.prefetch_ground(scene)


def reset_engine() -> None:
    """Drop the engine, its device, shared caches and every renderer; the next call that
    renders creates them again from the scene (used after a device loss)."""
    global _engine
    old, _engine = _engine, None
    device.reset_device()
    from ..ui import _drop_layer

    _drop_layer()
    if old is not None:
        try:
            old.device.destroy()
        except Exception:  # a lost device may refuse; it is dropped either way
            pass


def _is_device_lost(exc: BaseException) -> bool:
    text = str(exc).lower()
    return "device is lost" in text or "device lost" in text or "device was lost" in text


def run_on_engine(what: str, call: Callable[[Engine], T]) -> T:
    """``call(engine)`` for the public call ``what``, surviving GPU errors.

    A lost device is recreated (with caches and renderers) and ``call`` retried once, so
    the caller sees nothing. Any other wgpu error, or a loss that happens again, raises
    sciscope's GPUError naming ``what``; the engine is then reset, so the next call starts
    from a clean device.
    """
    from .._gpu import GPUError, GPUOutOfMemoryError

    for attempt in range(2):
        engine = get_engine()
        try:
            return call(engine)
        except wgpu.GPUError as exc:
            lost = _is_device_lost(exc)
            reset_engine()
            if lost and attempt == 0:
                continue
            kind = type(exc).__name__
            if isinstance(exc, wgpu.GPUOutOfMemoryError):
                raise GPUOutOfMemoryError(
                    f"{what}: the GPU ran out of memory ({kind}: {exc}); remove or shrink "
                    "structures, or lower ssaa_factor, and call again"
                ) from exc
            hint = ("the GPU device was lost again after being recreated; check the "
                    "driver" if lost else "the frame was dropped and the device reset; "
                    "call again, and report this error if it repeats")
            raise GPUError(f"{what}: {kind}: {exc}; {hint}") from exc
    raise AssertionError("unreachable")
