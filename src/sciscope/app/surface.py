"""The window's surface: its canvas context configured for the engine's device, and reading
back what it shows."""

from __future__ import annotations

from typing import Any

import numpy as np

from .state import _Window


def _configure_context(win: _Window, engine: Any) -> None:
    context = win.canvas.get_context("wgpu")
    preferred = context.get_preferred_format(engine.info.adapter)
    # Like screenshots, prefer a plain unorm surface: the composite pass encodes sRGB and
    # the UI then blends imgui's sRGB colors in sRGB space, as imgui expects.
    formats = dict.fromkeys([preferred.removesuffix("-srgb"), preferred])
    usages = ("RENDER_ATTACHMENT|COPY_SRC", "RENDER_ATTACHMENT")
    # On a CPU rasterizer an sRGB view of the surface lets frames that need no composite
    # pass draw into it directly (FrameGraph.render's direct_target: 5-7 ms a frame at
    # 720p); on a GPU the composite costs a fraction of a millisecond.
    def view_choices(fmt: str) -> tuple:
        if engine.info.software and not fmt.endswith("-srgb"):
            return (f"{fmt}-srgb",), ()
        return ((),)

    attempts = [(f, u, v) for f in formats for u in usages for v in view_choices(f)]
    for i, (fmt, usage, views) in enumerate(attempts):
        try:
            context.configure(device=engine.device, format=fmt, usage=usage,
                              view_formats=list(views))
        except Exception:
            if i == len(attempts) - 1:
                raise
            continue
        win.can_copy = "COPY_SRC" in usage
        win.direct_format = views[0] if views else None
        break
    win.context, win.format, win.engine = context, fmt, engine


def _ensure_surface(win: _Window, engine: Any) -> None:
    """Check ``engine``'s device and configure the window's context for it if needed."""
    # wgpu-native aborts the process when the surface of a lost device is asked for a
    # texture; an empty command buffer raises the loss as a wgpu error instead, which
    # run_on_engine answers with a new engine (and this function with a new configuration).
    engine.device.create_command_encoder().finish()
    if win.engine is not engine:  # the engine was recreated since the context was configured
        _configure_context(win, engine)


def _read_texture(engine: Any, texture: Any, fmt: str) -> np.ndarray | None:
    """``texture`` (a window's surface texture in ``fmt``) as (H, W, 4) uint8 RGBA."""
    if not fmt.startswith(("rgba8", "bgra8")):
        return None
    img = engine.reader.read(texture, int(texture.size[0]), int(texture.size[1]))
    return np.ascontiguousarray(img[..., [2, 1, 0, 3]]) if fmt.startswith("bgra8") else img
