"""The interactive window: ``show``, ``frame_tick``, ``unshow`` and the per-frame user callback.

Windowing goes through rendercanvas (glfw when a display exists, the notebook widget in
Jupyter). Every frame is drawn by the one frame graph into the canvas' current texture.
Mouse input (``app/input.py``) drives :mod:`sciscope.core.navigation`: left-drag orbits,
right-drag (or shift + left-drag, or middle-drag) pans, the wheel zooms, ctrl + shift +
left-drag zooms.

Two ways to drive the window, as in polyscope:

* ``show()`` blocks in rendercanvas' event loop until the window closes (or ``unshow()``).
  Frames are drawn lazily: only after input, a resize or a change to the scene, and every
  frame while a user callback is set.
* ``frame_tick()`` and ``show(forFrames=n)`` pump the window by hand: each tick processes
  pending input and draws exactly one frame, running the user callback once.

A UI layer (``sciscope.ui``) plugs in through :func:`set_ui_layer`; this module knows nothing
about imgui.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from ..core.scene import scene
from . import flight, native
from .input import _attach_handlers, files_dropped
from .loop import FrameLimiter, _process_events, _pump, _run_blocking, _scene_signature
from .notebook import _in_notebook, _is_notebook_canvas, _refresh_other_views, _show_in_notebook
from .state import _call_ui, _canvas_closed, _mark_closed, _state, _Window, log
from .surface import _configure_context, _ensure_surface, _read_texture
from .window_options import window_options

# Frames the camera keeps a size set by set_window_size while the window resizes to it.
RESIZE_WAIT_FRAMES = 30

NO_DISPLAY_HELP = (
    "sciscope.show() needs a display to open a window, but none was found ({why}). "
    "To render without a window, use sciscope.screenshot('image.png') or "
    "sciscope.screenshot_to_buffer(). For a virtual display, run the script under "
    "`xvfb-run`, or start `Xvfb :99` and set DISPLAY=:99."
)


class UILayer(Protocol):
    """What :func:`set_ui_layer` expects; every method is optional.

    ``attach(canvas)`` is called once per new window (register input handlers there);
    ``begin_frame(width, height)`` before the user callback; ``end_frame(target_view,
    target_format, width, height)`` after the scene is drawn, to draw the UI on top;
    ``wants_pointer()`` returning True keeps the camera still (the UI owns the mouse).
    A layer with ``prepare(width, height)`` and ``encode(encoder, target, target_format,
    width, height)`` (sciscope.ui's) is drawn by the frame graph as its last pass instead.
    """


# --- public functions ------------------------------------------------------------------

def show(forFrames: int | None = None) -> None:  # noqa: N803  (polyscope's keyword)
    """Open the window and run it.

    Without arguments, blocks until the user closes the window (or a callback calls
    :func:`unshow`). With ``forFrames=n``, processes input and draws ``n`` frames, then
    returns with the window still open: hidden (see :func:`set_hide_window_after_show`)
    until the next ``show`` or :func:`frame_tick`.

    Raises
    ------
    RuntimeError
        When there is no display (use :func:`sciscope.screenshot` instead) or no window
        could be opened.
    ValueError, TypeError
        For a negative or non-integer ``forFrames``.
    """
    if forFrames is not None:
        if isinstance(forFrames, bool) or not isinstance(forFrames, (int, np.integer)):
            raise TypeError(f"'forFrames' must be an int or None, got {type(forFrames).__name__}")
        if forFrames < 0:
            raise ValueError(f"'forFrames' must be >= 0, got {forFrames}")
    win = _ensure_window()
    if win.drawing:
        raise RuntimeError("show() cannot be called from inside a user callback")
    _state.unshow_requested = False
    if _is_notebook_canvas(win.canvas):
        _show_in_notebook(win, forFrames)
        return
    native.set_visible(win, True)
    if window_options.give_focus_on_show:
        native.focus(win)
    if forFrames is not None:
        _pump(win, int(forFrames))
    else:
        _run_blocking(win)
    if window_options.hide_window_after_show:
        native.set_visible(_state.window, False)


def frame_tick() -> None:
    """Process pending input and draw one frame (opens the window on first use).

    For scripts that run their own loop::

        while not sciscope.window_requests_close():
            update_my_data()
            sciscope.frame_tick()

    A hidden window (after :func:`show`) reappears. :func:`set_max_fps` paces the ticks
    as :func:`set_frame_tick_limit_fps_mode` says; by default every tick draws.
    """
    win = _ensure_window()
    if win.drawing:
        raise RuntimeError("frame_tick() cannot be called from inside a user callback")
    native.set_visible(win, True)
    if not win.limiter.admit(window_options.frame_tick_limit_fps_mode, window_options.max_fps):
        _process_events(win.canvas)  # a skipped tick still takes the input
        return
    _pump(win, 1)
    _refresh_other_views(win)


def unshow() -> None:
    """Make a running :func:`show` return (its window closes); stops ``show(forFrames=n)``
    early. Safe to call from a user callback."""
    _state.unshow_requested = True
    win = _state.window
    if win is not None and win.blocking and not win.closed:
        win.loop.call_soon(_close_window, win)


def window_requests_close() -> bool:
    """True once the user has closed the window (until a new one opens)."""
    win = _state.window
    if win is not None and not win.closed and _canvas_closed(win.canvas):
        _mark_closed(win)
    return _state.close_requested


def set_user_callback(func: Callable[[], Any] | None) -> None:
    """Call ``func()`` once per frame, before the frame is drawn. Exceptions inside it are
    logged to the 'sciscope' logger and the window keeps running. ``None`` clears it."""
    if func is not None and not callable(func):
        raise TypeError(f"'func' must be callable or None, got {type(func).__name__}")
    _state.user_callback = func
    _state.last_error = None
    win = _state.window
    if win is not None and not win.closed:
        win.canvas.request_draw()


def clear_user_callback() -> None:
    """Remove the per-frame user callback."""
    _state.user_callback = None
    _state.last_error = None


def get_user_callback() -> Callable[[], Any] | None:
    return _state.user_callback


def set_files_dropped_callback(f: Callable[[list[str]], Any] | None) -> None:
    """Call ``f(paths)``, a list of path strings, when files are dropped on the window.

    Only the glfw backend (a desktop window) reports drops; in a notebook or Qt ``f`` is
    never called. Exceptions inside ``f`` are logged and the window keeps running.
    ``None`` clears it.
    """
    if f is not None and not callable(f):
        raise TypeError(f"'f' must be callable or None, got {type(f).__name__}")
    _state.files_dropped_callback = f


def clear_files_dropped_callback() -> None:
    """Stop reporting dropped files."""
    _state.files_dropped_callback = None


def set_ui_layer(layer: Any) -> None:
    """Install the UI drawn over the scene (see :class:`UILayer`); ``None`` removes it."""
    _state.ui_layer = layer
    _state.ui_layer_chosen = True
    win = _state.window
    if win is not None:
        win.ui_layer = layer
    if layer is not None and win is not None and not win.closed:
        _call_ui("attach", win.canvas)


def get_ui_layer() -> Any:
    """The installed UI layer, or None."""
    return _state.ui_layer


def in_user_callback() -> bool:
    """True while the user callback runs."""
    return _state.in_callback


def is_window_open() -> bool:
    win = _state.window
    return win is not None and not win.closed and not _canvas_closed(win.canvas)


def get_canvas() -> Any:
    """The rendercanvas canvas of the open window, or None."""
    return _state.window.canvas if is_window_open() else None


def read_window_pixels() -> np.ndarray | None:
    """Draw one frame and return what the window shows: (H, W, 4) uint8 RGBA, top row
    first. None when the window's surface cannot be read back."""
    win = _ensure_window()
    if not win.can_copy:
        return None
    win.capture_next = True
    win.last_capture = None
    try:
        _pump(win, 1)
    finally:
        win.capture_next = False
    return win.last_capture


def has_display() -> bool:
    """Whether a window can be opened here (False on Linux without DISPLAY/WAYLAND_DISPLAY)."""
    return _display_problem() is None


# --- display and canvas ------------------------------------------------------------------

def _backend_forced() -> bool:
    names = ("RENDERCANVAS_BACKEND", "WGPU_GUI_BACKEND", "RENDERCANVAS_FORCE_OFFSCREEN",
             "WGPU_FORCE_OFFSCREEN")
    return any(os.environ.get(n, "").strip().lower() not in ("", "auto", "0", "false", "no")
               for n in names)


def _display_problem() -> str | None:
    """Why no window can be opened, or None when one can (or the backend was chosen)."""
    if _backend_forced() or _in_notebook():
        return None
    if sys.platform.startswith(("win", "darwin", "emscripten")):
        return None
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    return "neither DISPLAY nor WAYLAND_DISPLAY is set"


def _ensure_window() -> _Window:
    win = _state.window
    if win is not None and not win.closed and not _canvas_closed(win.canvas):
        return win
    if win is not None and not win.closed:
        _mark_closed(win)
    problem = _display_problem()
    if problem is not None:
        raise RuntimeError(NO_DISPLAY_HELP.format(why=problem))
    win = _open_window()
    _state.window = win
    _state.close_requested = False
    return win


def _open_window() -> _Window:
    from ..render.engine import get_engine

    engine = get_engine()  # raises a clear RuntimeError without a GPU adapter
    # Over SSH with X forwarding rendercanvas would pick its terminal backend; a viewer
    # wants a real window there.
    if (os.environ.get("SSH_CLIENT") or os.environ.get("SSH_TTY")) and not _backend_forced() \
            and (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ["RENDERCANVAS_BACKEND"] = "glfw"
    try:
        from rendercanvas.auto import RenderCanvas, loop
    except ImportError as exc:
        raise RuntimeError(
            f"sciscope could not load a window backend ({exc}). Install one with "
            "`pip install glfw`, or render without a window with sciscope.screenshot()."
        ) from None
    if RenderCanvas.__module__.endswith(".glfw"):
        _check_glfw()
    cam = scene.camera
    try:
        canvas = RenderCanvas(size=(cam.width, cam.height), title=window_options.title,
                              update_mode="ondemand", max_fps=window_options.max_fps or 1000.0,
                              vsync=window_options.vsync)
    except Exception as exc:
        raise RuntimeError(
            f"sciscope could not open a window: {exc}. To render without a window use "
            "sciscope.screenshot('image.png')."
        ) from exc
    win = _Window(canvas, loop)
    win.limiter = FrameLimiter()
    _configure_context(win, engine)
    _attach_handlers(win)
    native.apply_resizable(win)
    native.watch_drops(win, lambda paths: files_dropped(win, paths))
    canvas.request_draw(lambda: _draw(win))
    if _state.ui_layer is None and not _state.ui_layer_chosen:
        _state.ui_layer = _default_ui_layer()
    if _state.ui_layer is not None:
        _call_ui("attach", canvas)
    return win


def _request_draw_if_open() -> None:
    win = _state.window
    if win is not None and not win.closed:
        win.canvas.request_draw()


def _default_ui_layer() -> Any:
    """sciscope's imgui UI, or None without imgui-bundle (the window works without UI)."""
    try:
        from ..ui import get_layer

        return get_layer()
    except ImportError as exc:
        log.info("sciscope: no UI in the window (%s)", exc)
        return None


def _check_glfw() -> None:
    """Initialize glfw before rendercanvas does: a failed init (no X server behind DISPLAY)
    would otherwise abort the process inside glfw's C code."""
    import warnings

    import glfw

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ok = glfw.init()
    if not ok:
        details = "; ".join(str(w.message) for w in caught) or "glfw.init() failed"
        where = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or "none"
        raise RuntimeError(
            f"sciscope could not open a window on display {where!r} ({details}). "
            "To render without a window, use sciscope.screenshot('image.png')."
        )


def _close_window(win: _Window) -> None:
    """Close the window on sciscope's initiative (unshow): not a user close request."""
    win.closing_by_us = True
    if not _canvas_closed(win.canvas):
        win.canvas.close()
    _mark_closed(win)


# --- drawing ----------------------------------------------------------------------------

def run_user_callback() -> None:
    """Run the user callback once, as a frame does: its exceptions are logged."""
    func = _state.user_callback
    if func is None or _state.in_callback:
        return
    _state.in_callback = True
    try:
        func()
    except Exception as exc:
        text = f"{type(exc).__name__}: {exc}"
        if text != _state.last_error:  # don't flood the log with the same error every frame
            log.exception("sciscope user callback raised %s (the window keeps running)", text)
            _state.last_error = text
    else:
        _state.last_error = None
    finally:
        _state.in_callback = False


def resize_open_window(width: int, height: int) -> None:
    """Ask the open window, if any, for ``width`` x ``height`` pixels (set_window_size)."""
    win = _state.window
    if win is None or win.closed or _canvas_closed(win.canvas):
        return
    win.pending_size = (int(width), int(height))
    win.pending_frames = RESIZE_WAIT_FRAMES
    try:
        ratio = max(float(win.canvas.get_pixel_ratio()), 0.1)
        win.canvas.set_logical_size(width / ratio, height / ratio)
    except Exception as exc:  # a backend that can not resize: the window's size wins
        log.info("sciscope: the window could not be resized (%s)", exc)
        win.pending_size = None
    win.canvas.request_draw()


def _follow_window_size(win: _Window, width: int, height: int, new_frame: bool = False) -> None:
    """Give the camera the window's pixel size, unless a size asked by set_window_size is
    still on its way to the window."""
    pending = win.pending_size
    if pending is not None:
        if (width, height) != pending and win.pending_frames > 0:
            if new_frame:
                win.pending_frames -= 1
            return
        win.pending_size = None  # arrived, or the window settled on another size
    cam = scene.camera
    if (cam.width, cam.height) != (width, height):
        cam.set_window_size(width, height)


def _draw(win: _Window) -> None:
    """The canvas' draw function: user callback, scene, UI, optional readback."""
    from ..render.engine import run_on_engine

    win.drawing = True
    try:
        width, height = (int(v) for v in win.canvas.get_physical_size())
        # A notebook widget reports 1 x 1 until a browser shows it: keep the scene's size
        # (screenshots use it) and draw nothing, but still run the user callback.
        unseen = min(width, height) <= 1
        if not unseen:
            _follow_window_size(win, width, height, new_frame=True)
        flight.advance()  # a fly-to under way moves the camera for this frame
        _call_ui("begin_frame", width, height)
        run_user_callback()
        if _canvas_closed(win.canvas) or unseen:  # closed by the callback, or not shown
            return
        run_on_engine("the window's frame", lambda engine: _draw_scene(win, engine))
        _restore_ui(win)
        win.signature = _scene_signature()
    finally:
        win.drawing = False
        win.frames += 1  # one frame: the user callback ran once
    # Lazy redraw: keep drawing only while something animates (a user callback, a flight,
    # the UI settling for a few frames after input); a still scene costs no GPU work.
    settling = win.settle_frames > 0
    win.settle_frames = max(win.settle_frames - 1, 0)
    requested = window_options.redraw_requested
    window_options.redraw_requested = False
    if win.blocking and (_state.user_callback is not None or settling or requested
                         or window_options.always_redraw or flight.flying()):
        win.canvas.request_draw()


def _draw_scene(win: _Window, engine: Any) -> None:
    """Scene and UI into the window's current texture, on ``engine``'s device."""
    _ensure_surface(win, engine)
    texture = win.context.get_current_texture()
    width, height = int(texture.size[0]), int(texture.size[1])
    _follow_window_size(win, width, height)
    view = texture.create_view()
    direct = texture.create_view(format=win.direct_format) if win.direct_format else None
    ui = _state.ui_layer if hasattr(_state.ui_layer, "encode") else None
    engine.frame_graph.render(scene, view, win.format, width, height, ui=ui,
                              direct_target=direct)
    _call_ui("end_frame", view, win.format, width, height)
    if win.capture_next:
        win.last_capture = _read_texture(engine, texture, win.format)
        win.capture_next = False


def _restore_ui(win: _Window) -> None:
    """After a device loss dropped sciscope's UI layer (its GPU objects were on the old
    device), give the window a new one; a UI removed with ``set_ui_layer(None)`` stays off."""
    if _state.ui_layer is None and win.ui_layer is not None:
        _default_ui_layer()  # installs itself as the window's layer
        win.canvas.request_draw()
    win.ui_layer = _state.ui_layer
