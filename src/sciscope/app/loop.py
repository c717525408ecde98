"""Driving frames: input processing and draws by hand, and the blocking event loop."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ..core.options import TIERS
from ..core.scene import scene
from .state import _canvas_closed, _mark_closed, _state, _Window

WATCH_INTERVAL_S = 0.1  # how often the blocking loop checks the scene for changes


class FrameLimiter:
    """Paces :func:`frame_tick` to ``max_fps`` the way ``set_frame_tick_limit_fps_mode``
    asks. ``clock`` and ``sleep`` are injectable for tests."""

    def __init__(self, clock: Any = time.perf_counter, sleep: Any = time.sleep):
        self.clock, self.sleep = clock, sleep
        self.last: float | None = None  # when the last admitted tick started its frame

    def admit(self, mode: str, max_fps: float) -> bool:
        """True when this tick draws a frame (after sleeping, in 'block_to_hit_target')."""
        if mode != "ignore_limits" and max_fps > 0 and self.last is not None:
            wait = self.last + 1.0 / max_fps - self.clock()
            if wait > 0:
                if mode == "skip_frames_to_hit_target":
                    return False
                self.sleep(wait)
        self.last = self.clock()
        return True


def _process_events(canvas: Any) -> None:
    """Let the backend deliver pending input, then dispatch it to the handlers."""
    process = getattr(canvas, "_process_events", None)  # rendercanvas 2.x
    if process is not None:
        process()


def _pump(win: _Window, n: int) -> None:
    """Process input and draw ``n`` frames by hand (no event loop)."""
    target = win.frames + n
    misses = 0
    while win.frames < target and misses < max(n, 1):
        if _state.unshow_requested:
            _state.unshow_requested = False
            break
        before = win.frames
        _process_events(win.canvas)  # a resize may already draw a frame in here
        if _canvas_closed(win.canvas):
            _mark_closed(win)
            break
        if win.frames == before:
            win.canvas.force_draw()
        if win.frames == before:  # minimized or zero-sized: nothing was drawn
            misses += 1
            time.sleep(0.01)


def _run_blocking(win: _Window) -> None:
    """Run rendercanvas' loop until the window closes."""
    win.blocking = True
    win.signature = None
    win.canvas.request_draw()
    win.loop.call_later(WATCH_INTERVAL_S, _watch_scene, win)
    try:
        win.loop.run()
    finally:
        win.blocking = False
        _state.unshow_requested = False
        if _canvas_closed(win.canvas):
            _mark_closed(win)
        # show() returning consumes the close request: a later frame_tick() loop opens a
        # new window instead of ending at once.
        _state.close_requested = False


def _watch_scene(win: _Window) -> None:
    """Redraw when the scene changed behind the window's back (e.g. from another thread)."""
    if win.closed or not win.blocking or _canvas_closed(win.canvas):
        return
    if _scene_signature() != win.signature:
        win.canvas.request_draw()
    win.loop.call_later(WATCH_INTERVAL_S, _watch_scene, win)


def _options_versions(options: Any) -> tuple:
    try:
        return tuple(options.version(t) for t in TIERS)
    except Exception:
        return ()


def _scene_signature() -> tuple:
    cam = scene.camera
    parts: list[Any] = [
        scene.registry.version, cam.version, cam.projection_mode, cam.fov_deg,
        tuple(np.asarray(cam.view_center, float).tolist()), _options_versions(scene.options),
    ]
    for structure in scene.registry:
        parts.append((getattr(structure, "data_version", 0),
                      getattr(structure, "quantity_version", 0),
                      _options_versions(getattr(structure, "options", None))))
        quantities = getattr(structure, "quantities", {})
        for q in quantities.values() if hasattr(quantities, "values") else ():
            parts.append((getattr(q, "data_version", 0),
                          _options_versions(getattr(q, "options", None))))
    return tuple(parts)
