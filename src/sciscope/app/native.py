"""What only the desktop (glfw) window can do: lock its size, take the focus, hide and show,
and report files dropped on it. rendercanvas has no API for these; its glfw canvas keeps
the native window handle in ``_window``. For other canvases each function does nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .state import _Window
from .window_options import window_options


def glfw_handle(win: _Window | None) -> Any:
    """The glfw window behind ``win``'s canvas, or None (another backend, or closed)."""
    if win is None or win.closed:
        return None
    canvas = win.canvas
    if not type(canvas).__module__.endswith(".glfw"):
        return None
    return getattr(canvas, "_window", None)


def apply_resizable(win: _Window | None) -> None:
    handle = glfw_handle(win)
    if handle is not None:
        import glfw

        glfw.set_window_attrib(handle, glfw.RESIZABLE, bool(window_options.resizable))


def set_visible(win: _Window | None, visible: bool) -> None:
    """Map or unmap the window (nothing when it already is so)."""
    if is_visible(win) in (None, visible):
        return
    import glfw

    handle = glfw_handle(win)
    if visible:
        # glfw focuses a window it maps again unless told not to; only the option may.
        glfw.set_window_attrib(handle, glfw.FOCUS_ON_SHOW,
                               bool(window_options.give_focus_on_show))
        glfw.show_window(handle)
        win.canvas.request_draw()
    else:
        glfw.hide_window(handle)


def is_visible(win: _Window | None) -> bool | None:
    """Whether the glfw window is mapped; None for other backends."""
    handle = glfw_handle(win)
    if handle is None:
        return None
    import glfw

    return bool(glfw.get_window_attrib(handle, glfw.VISIBLE))


def focus(win: _Window | None) -> None:
    handle = glfw_handle(win)
    if handle is not None:
        import glfw

        glfw.focus_window(handle)


def watch_drops(win: _Window, on_drop: Callable[[list[str]], None]) -> bool:
    """Call ``on_drop(paths)`` when files are dropped on the window; False when the backend
    cannot tell (only glfw reports drops)."""
    handle = glfw_handle(win)
    if handle is None:
        return False
    import glfw

    glfw.set_drop_callback(handle, lambda _window, paths: on_drop(list(paths)))
    return True
