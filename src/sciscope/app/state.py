"""The state shared by the window's modules: the open window and the session's settings."""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import numpy as np

log = logging.getLogger("sciscope")

UI_SETTLE_FRAMES = 8


class _Window:
    """One open canvas with its context and the input/draw state of the session."""

    def __init__(self, canvas: Any, loop: Any):
        self.canvas = canvas
        self.loop = loop
        self.context: Any = None
        self.format: str | None = None
        self.engine: Any = None  # the render engine whose device the context is configured for
        self.ui_layer: Any = None  # the UI layer of the last frame (see window._restore_ui)
        self.can_copy = False
        self.direct_format: str | None = None  # the surface's sRGB view format, if any
        self.frames = 0
        self.closed = False
        self.closing_by_us = False
        self.drawing = False
        self.blocking = False
        self.drag_last: tuple[float, float] | None = None
        self.press_xy: tuple[float, float] | None = None  # a left press that may be a click
        self.capture_next = False
        self.last_capture: np.ndarray | None = None
        self.signature: tuple | None = None
        self.displayed = False  # put into a notebook cell by show()
        self.settle_frames = UI_SETTLE_FRAMES  # frames still drawn after the last input
        self.limiter: Any = None  # frame_tick's FrameLimiter (see loop.py)
        # set_window_size asked the open window for this size; until the window reports it
        # (or pending_frames run out) the camera keeps it instead of following the window.
        self.pending_size: tuple[int, int] | None = None
        self.pending_frames = 0


class _State:
    window: _Window | None = None
    user_callback: Callable[[], Any] | None = None
    files_dropped_callback: Callable[[list[str]], Any] | None = None
    ui_layer: Any = None
    ui_layer_chosen = False  # set_ui_layer was called: no default UI at window open
    in_callback = False
    unshow_requested = False
    close_requested = False  # the user closed the last window
    last_error: str | None = None
    notebook_views: list[_Window] = []  # every canvas show() put into a notebook cell


_state = _State()


def _canvas_closed(canvas: Any) -> bool:
    try:
        return bool(canvas.get_closed())
    except Exception:
        return True


def _mark_closed(win: _Window) -> None:
    already = win.closed
    win.closed = True
    win.drag_last = None
    if not already and not win.closing_by_us and _state.window is win:
        _state.close_requested = True  # the user closed it


def _call_ui(method: str, *args: Any) -> Any:
    layer = _state.ui_layer
    fn = getattr(layer, method, None) if layer is not None else None
    if fn is None:
        return None
    try:
        return fn(*args)
    except Exception:
        log.exception("sciscope UI layer failed in %s()", method)
        return None
