"""Windowing through rendercanvas: the event loop, user callbacks and mouse navigation."""

from .window import (
    clear_user_callback,
    frame_tick,
    get_user_callback,
    has_display,
    read_window_pixels,
    set_ui_layer,
    set_user_callback,
    show,
    unshow,
    window_requests_close,
)

__all__ = [
    "clear_user_callback",
    "frame_tick",
    "get_user_callback",
    "has_display",
    "read_window_pixels",
    "set_ui_layer",
    "set_user_callback",
    "show",
    "unshow",
    "window_requests_close",
]
