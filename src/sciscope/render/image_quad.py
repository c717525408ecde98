"""Image quantities drawn in the scene: fullscreen, or as billboards on camera view frustums.

An enabled image quantity (scalar or color; render images are drawn by render_image.py)
is drawn over the whole viewport while its ``show_fullscreen`` is on, and on the image
rectangle of its camera view's frustum while ``show_in_camera_billboard`` is on (and the
camera view is visible). Each draw is one quad of shaders/image_quad.wgsl, blended with
the image's alpha times its ``transparency``. The pixels (``to_rgba()``) are uploaded once
per quantity and again only when they or their colormap change.
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..quantities.image import (
    ColorImageQuantity,
    ScalarImageQuantity,
    floating_images,
    pixels_key,
)
from .layout import IMAGE_QUAD
from .renderer import build_pipeline
from .resources import (
    create_data_texture,
    create_uniform,
    texture_entry,
    uniform_entry,
    write_if_changed,
)

SHADER = "image_quad.wgsl"
#: fullscreen corners in NDC: upper left, upper right, lower left, lower right
_SCREEN = np.array([[-1, 1, 0, 1], [1, 1, 0, 1], [-1, -1, 0, 1], [1, -1, 0, 1]], np.float32)


def _is_image(q) -> bool:
    return isinstance(q, (ScalarImageQuantity, ColorImageQuantity)) and \
        not getattr(q, "render_image", False)


def shown_image_quads(scene) -> list[tuple]:
    """(quantity, 'fullscreen' | 'billboard') of every image drawn in the scene this frame."""
    found = []
    for q in floating_images.quantities.values():
        if _is_image(q) and q.is_enabled() and q.options.show_fullscreen:
            found.append((q, "fullscreen"))
    for s in scene.visible_quantity_hosts():
        for q in s.quantities.values():
            if not (_is_image(q) and q.is_enabled()):
                continue
            if q.options.show_fullscreen:
                found.append((q, "fullscreen"))
            if q.options.show_in_camera_billboard and hasattr(s, "widget_lines"):
                found.append((q, "billboard"))
    return found


def billboard_corners(camera_view, length_scale: float) -> np.ndarray:
    """(4, 4) float32 world points (UL, UR, LL, LR, w = 1) of a camera view's image plane."""
    nodes, _ = camera_view.widget_lines(length_scale)
    homogeneous = np.concatenate([nodes[1:5], np.ones((4, 1), np.float32)], axis=1)
    world = homogeneous.astype(np.float64) @ np.asarray(camera_view.options.transform).T
    return (world / world[:, 3:]).astype(np.float32)


class _QuadGPU:
    """The uniform and bind group of one quad (the texture is its quantity's)."""

    def __init__(self, device, quantity, mode: str):
        self.quantity, self.mode = quantity, mode
        self.uniform = create_uniform(device, IMAGE_QUAD, f"{quantity.name} {mode}")
        self.bind_group = None
        self.texture = None

    def release(self) -> None:
        self.uniform.destroy()


class ImageQuadPass:
    """Draws the fullscreen and billboard images inside the scene render pass (frame.py)."""

    def __init__(self, device: wgpu.GPUDevice, shared):
        self.device = device
        self.shared = shared
        self.layout = shared.bind_layout(
            "image quad",
            [uniform_entry(0, IMAGE_QUAD), texture_entry(1, sample_type="unfilterable-float")],
        )
        self.quads: dict[tuple[int, str], _QuadGPU] = {}
        #: id(quantity) -> (quantity, pixels key, texture)
        self.textures: dict[int, tuple] = {}

    def any_translucent(self, scene) -> bool:
        """Whether a shown image blends (transparency < 1 or an alpha channel)."""
        return any(self._transparent(q) for q, _ in shown_image_quads(scene))

    def draw_layer(self, rpass, frame) -> None:
        """Draw the translucent quads into one depth-peeling layer (render/peel.py)."""
        self.draw(rpass, frame, "translucent")

    def draw(self, rpass, frame, which: str = "all") -> None:
        """Sync and draw the shown quads; ``which``: 'all', 'opaque' or 'translucent' ones.
        A 'translucent' call draws what the last other call synced."""
        if which != "translucent":
            self._sync(frame)
        for gpu in self.quads.values():
            transparent = self._transparent(gpu.quantity)
            if which != "all" and transparent != (which == "translucent"):
                continue
            pipeline = build_pipeline(frame, SHADER, [self.shared.camera_layout, self.layout],
                                      {}, transparent=transparent)
            rpass.set_pipeline(pipeline)
            rpass.set_bind_group(0, frame.camera_bind_group)
            rpass.set_bind_group(1, gpu.bind_group)
            rpass.draw(6)

    def _texture(self, q):
        key = pixels_key(q)
        entry = self.textures.get(id(q))
        if entry is not None and entry[0] is q and entry[1] == key:
            return entry[2]
        if entry is not None:
            entry[2].destroy()
        tex = create_data_texture(self.device, q.to_rgba().astype(np.float16), f"{q.name} image")
        self.textures[id(q)] = (q, key, tex)
        return tex

    def _sync(self, frame) -> None:
        shown = shown_image_quads(frame.scene)
        live: dict[tuple[int, str], _QuadGPU] = {}
        for q, mode in shown:
            gpu = self.quads.get((id(q), mode))
            if gpu is None or gpu.quantity is not q:
                gpu = _QuadGPU(self.device, q, mode)
            live[(id(q), mode)] = gpu
        for key, gpu in self.quads.items():
            if live.get(key) is not gpu:
                gpu.release()
        self.quads = live
        used = {id(gpu.quantity) for gpu in live.values()}
        for qid in [k for k in self.textures if k not in used]:
            self.textures.pop(qid)[2].destroy()
        for gpu in live.values():
            self._sync_quad(gpu, frame)

    def _sync_quad(self, gpu: _QuadGPU, frame) -> None:
        q = gpu.quantity
        tex = self._texture(q)
        u = IMAGE_QUAD.new()
        if gpu.mode == "fullscreen":
            u["corners"] = _SCREEN
            u["fullscreen"] = 1
        else:
            u["corners"] = billboard_corners(q.structure, frame.length_scale)
        u["image_size"] = (q.width, q.height)
        u["alpha"] = q.options.transparency
        write_if_changed(self.device, gpu.uniform, u.tobytes())
        if gpu.texture is not tex:
            gpu.bind_group = self.device.create_bind_group(layout=self.layout, entries=[
                {"binding": 0, "resource": {"buffer": gpu.uniform}},
                {"binding": 1, "resource": tex.create_view()},
            ])
            gpu.texture = tex

    @staticmethod
    def _transparent(q) -> bool:
        return q.options.transparency < 1.0 or bool(getattr(q, "has_alpha", False))
