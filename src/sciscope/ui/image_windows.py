"""Floating image windows: every enabled image quantity whose ``show_in_imgui_window`` is on
(the default, except on camera views) shown in an imgui window of its own.

Image quantities (floating ones and those of any structure) give their pixels through
``to_rgba()``; each one is uploaded once into an ``rgba8unorm`` texture registered with the
UI pass (re-uploaded when its pixels or colormap change) and drawn scaled to the window's
width. The values are sRGB, as the UI's own colors, so they are written as they are.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import wgpu
from imgui_bundle import imgui

from ..core.scene import scene
from ..quantities.image import ColorImageQuantity, ScalarImageQuantity, floating_images, pixels_key

INITIAL_WIDTH = 260.0  # a new image window's width in UI units (the user may resize it)


def image_quantities() -> list[tuple[str, Any]]:
    """(window title, quantity) of every enabled image quantity shown in a window,
    floating ones first."""
    found = []
    kinds = (ScalarImageQuantity, ColorImageQuantity)
    for q in floating_images.quantities.values():
        if isinstance(q, kinds) and q.is_enabled() and q.options.show_in_imgui_window:
            found.append((q.name, q))
    for structure in scene.quantity_hosts():
        for q in structure.quantities.values():
            if isinstance(q, kinds) and q.is_enabled() and q.options.show_in_imgui_window:
                found.append((_title(q, structure), q))
    return found


def _title(q: Any, structure: Any) -> str:
    """Window title: the quantity's name, its structure's in the hidden id part (camera
    views: the name alone there, other types: type and name, as names may repeat across
    types)."""
    if structure.type_name == "Camera View":
        return f"{q.name}##{structure.name}"
    return f"{q.name}##{structure.type_name}/{structure.name}"


class ImageWindows:
    """The textures and windows of the image quantities; drawn inside an open UI frame."""

    def __init__(self, ui_pass: Any):
        self.ui_pass = ui_pass
        #: id(quantity) -> (quantity, content key, ImTextureRef, texture)
        self._entries: dict[int, tuple[Any, tuple, Any, Any]] = {}
        #: window title -> (x0, y0, x1, y1) of the image drawn this frame, in UI units
        self.image_rects: dict[str, tuple[float, float, float, float]] = {}

    def _texture(self, q: Any) -> Any:
        key = pixels_key(q)
        entry = self._entries.get(id(q))
        if entry is not None and entry[0] is q and entry[1] == key:
            return entry[2]
        rgba = np.clip(np.round(q.to_rgba() * 255.0), 0, 255).astype(np.uint8)
        h, w = rgba.shape[:2]
        device = self.ui_pass.device
        if entry is not None and entry[0] is q and entry[3].size[:2] == (w, h):
            ref, texture = entry[2], entry[3]
        else:
            if entry is not None:
                self.ui_pass.unregister_texture(entry[2])
            usage = wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST
            texture = device.create_texture(label=f"image {q.name}", size=(w, h, 1),
                                            format="rgba8unorm", usage=usage)
            ref = self.ui_pass.register_texture(texture.create_view())
        device.queue.write_texture({"texture": texture, "origin": (0, 0, 0), "mip_level": 0},
                                   np.ascontiguousarray(rgba),
                                   {"offset": 0, "bytes_per_row": w * 4}, (w, h, 1))
        self._entries[id(q)] = (q, key, ref, texture)
        return ref

    def draw(self) -> None:
        """One window per enabled image quantity; textures of gone quantities are freed."""
        shown = image_quantities()
        alive = {id(q) for _, q in shown}
        for qid in [k for k in self._entries if k not in alive]:
            self.ui_pass.unregister_texture(self._entries.pop(qid)[2])
        self.image_rects = {}
        for title, q in shown:
            ref = self._texture(q)
            aspect = q.height / max(q.width, 1)
            imgui.set_next_window_size(imgui.ImVec2(INITIAL_WIDTH, 0.0),
                                       imgui.Cond_.first_use_ever)
            if imgui.begin(title, None, imgui.WindowFlags_.no_saved_settings)[0]:
                width = max(imgui.get_content_region_avail().x, 1.0)
                imgui.image(ref, imgui.ImVec2(width, width * aspect))
                lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
                self.image_rects[title] = (lo.x, lo.y, hi.x, hi.y)
            imgui.end()
