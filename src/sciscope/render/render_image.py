"""Render images in the scene pass: one fullscreen triangle per enabled render image.

Each image's depth, normals and colors become three textures (re-uploaded only when the
quantity's data or color options change); shaders/render_image.wgsl writes frag_depth
from the per-pixel ray distance. Floating render images and those of visible structures
(camera views) are drawn, opaque ones first. In 'pretty' transparency the translucent
ones are drawn in the depth-peeling layers instead (:meth:`RenderImagePass.draw_layer`).
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..core.materials import material_constants
from ..quantities.image import floating_images
from .layout import RENDER_IMAGE
from .renderer import build_pipeline
from .resources import (
    create_data_texture,
    create_uniform,
    sampler_entry,
    texture_entry,
    uniform_entry,
    write_if_changed,
)

SHADER = "render_image.wgsl"


def shown_render_images(scene) -> list:
    """Enabled render images: floating ones, then those of visible structures."""
    hosts = [floating_images, *scene.visible_quantity_hosts()]
    return [q for host in hosts for q in host.quantities.values()
            if getattr(q, "render_image", False) and q.is_enabled()]


class _ImageGPU:
    """Textures, uniform and bind group of one render image quantity."""

    def __init__(self, device, layout, quantity):
        self.quantity = quantity
        self.uniform = create_uniform(device, RENDER_IMAGE, f"{quantity.name} render image")
        self.key = None
        self.bind_key = None
        self.textures: list[wgpu.GPUTexture] = []
        self.bind_group = None

    def sync(self, device, shared, layout) -> None:
        q = self.quantity
        o = q.options
        key = (q.data_version, getattr(o, "cmap", None), getattr(o, "vminmax", None),
               getattr(o, "color", None), getattr(o, "missing_color", None))
        if key != self.key:
            for tex in self.textures:
                tex.destroy()
            depth = np.where(np.isfinite(q.depth), q.depth, -1.0).astype(np.float32)
            normals = np.zeros((q.height, q.width, 4), np.float16)
            if q.normals is not None:
                normals[..., :3] = q.normals
            colors = q.surface_rgba().astype(np.float16)
            self.textures = [create_data_texture(device, img, f"{q.name} {what}")
                             for img, what in ((depth, "depth"), (normals, "normals"),
                                               (colors, "colors"))]
            self.key = key
        u = RENDER_IMAGE.new()
        u["image_size"] = (q.width, q.height)
        u["alpha"] = o.transparency
        u["has_normals"] = int(q.normals is not None)
        u["lit"] = int(q.lit)
        write_if_changed(device, self.uniform, u.tobytes())
        matcap = shared.matcap_view(o.material)
        bind_key = (id(matcap),) + tuple(id(t) for t in self.textures)
        if bind_key != self.bind_key:
            entries = [
                {"binding": 0, "resource": {"buffer": self.uniform}},
                {"binding": 1, "resource": matcap},
                {"binding": 2, "resource": shared.sampler},
            ] + [{"binding": 3 + i, "resource": t.create_view()}
                 for i, t in enumerate(self.textures)]
            self.bind_group = device.create_bind_group(layout=layout, entries=entries)
            self.bind_key = bind_key

    def release(self) -> None:
        for tex in self.textures:
            tex.destroy()
        self.uniform.destroy()


class RenderImagePass:
    """Draws the scene's render images inside the scene render pass (frame.py)."""

    def __init__(self, device: wgpu.GPUDevice, shared):
        self.device = device
        self.shared = shared
        self.layout = shared.bind_layout(
            "render image",
            [uniform_entry(0, RENDER_IMAGE), texture_entry(1, "2d-array"), sampler_entry(2)]
            + [texture_entry(b, sample_type="unfilterable-float") for b in (3, 4, 5)],
        )
        self.images: dict[int, _ImageGPU] = {}

    def any_translucent(self, scene) -> bool:
        """Whether a shown render image blends (transparency < 1 or an alpha channel)."""
        return any(self._transparent(q) for q in shown_render_images(scene))

    def draw_layer(self, rpass, frame) -> None:
        """Draw the translucent images into one depth-peeling layer (render/peel.py)."""
        self.draw(rpass, frame, "translucent")

    def draw(self, rpass, frame, which: str = "all") -> None:
        """Sync and draw the shown render images; ``which``: 'all', 'opaque' or
        'translucent' ones. A 'translucent' call draws what the last other call synced."""
        if which != "translucent":
            self._sync(frame)
        # Opaque images first, so translucent ones blend over them.
        order = sorted(self.images.values(), key=lambda g: self._transparent(g.quantity))
        for gpu in order:
            q = gpu.quantity
            transparent = self._transparent(q)
            if which != "all" and transparent != (which == "translucent"):
                continue
            pipeline = build_pipeline(
                frame, SHADER, [self.shared.camera_layout, self.layout],
                material_constants(q.options.material), transparent=transparent,
            )
            rpass.set_pipeline(pipeline)
            rpass.set_bind_group(0, frame.camera_bind_group)
            rpass.set_bind_group(1, gpu.bind_group)
            rpass.draw(3)

    def _sync(self, frame) -> None:
        shown = shown_render_images(frame.scene)
        live = {}
        for q in shown:
            gpu = self.images.get(id(q))
            if gpu is None or gpu.quantity is not q:
                gpu = _ImageGPU(self.device, self.layout, q)
            live[id(q)] = gpu
        for key, gpu in self.images.items():
            if live.get(key) is not gpu:
                gpu.release()
        self.images = live
        for gpu in live.values():
            gpu.sync(self.device, self.shared, self.layout)

    @staticmethod
    def _transparent(q) -> bool:
        return q.options.transparency < 1.0 or bool(getattr(q, "has_alpha", False))
