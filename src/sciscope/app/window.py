"""The interactive window: ``show``, ``frame_tick``, ``unshow`` and the per-frame user callback.

Windowing goes through rendercanvas (glfw when a display exists, the notebook widget in
Jupyter). Every frame is drawn by the one frame graph into the canvas' current texture.
Mouse input drives :mod:`sciscope.core.navigation`: left-drag orbits, right-drag (or
shift + left-drag, or middle-drag) pans, the wheel zooms, ctrl + shift + left-drag zooms.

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

import logging
import os
import sys
import time
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from ..core import navigation
from ..core.options import TIERS
from ..core.scene import scene
from . import flight
from .window_options import window_options

log = logging.getLogger("sciscope")

NO_DISPLAY_HELP = (
    "sciscope.show() needs a display to open a window, but none was found ({why}). "
    "To render without a window, use sciscope.screenshot('image.png') or "
    "sciscope.screenshot_to_buffer(). For a virtual display, run the script under "
    "`xvfb-run`, or start `Xvfb :99` and set DISPLAY=:99."
)

UI_SETTLE_FRAMES = 8
WATCH_INTERVAL_S = 0.1  # how often the blocking loop checks the scene for changes
CLICK_SLOP_PX = 3.0  # a press and release closer than this (logical pixels) is a click
HOME_VIEW_KEY = "Home"  # resets the camera to the home view (polyscope binds none)


class UILayer(Protocol):
    """What :func:`set_ui_layer` expects; every method is optional.

    ``attach(canvas)`` is called once per new window (register input handlers there);
    ``begin_frame(width, height)`` before the user callback; ``end_frame(target_view,
    target_format, width, height)`` after the scene is drawn, to draw the UI on top;
    ``wants_pointer()`` returning True keeps the camera still (the UI owns the mouse).
    A layer with ``prepare(width, height)`` and ``encode(encoder, target, target_format,
    width, height)`` (sciscope.ui's) is drawn by the frame graph as its last pass instead.
    """


# --- state ------------------------------------------------------------------------------

class _Window:
    """One open canvas with its context and the input/draw state of the session."""

    def __init__(self, canvas: Any, loop: Any):
        self.canvas = canvas
        self.loop = loop
        self.context: Any = None
        self.format: str | None = None
        self.can_copy = False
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


class _State:
    window: _Window | None = None
    user_callback: Callable[[], Any] | None = None
    ui_layer: Any = None
    ui_layer_chosen = False  # set_ui_layer was called: no default UI at window open
    in_callback = False
    unshow_requested = False
    close_requested = False  # the user closed the last window
    last_error: str | None = None
    notebook_views: list[_Window] = []  # every canvas show() put into a notebook cell


_state = _State()


# --- public functions ------------------------------------------------------------------

def show(forFrames: int | None = None) -> None:  # noqa: N803  (polyscope's keyword)
    """Open the window and run it.

    Without arguments, blocks until the user closes the window (or a callback calls
    :func:`unshow`). With ``forFrames=n``, processes input and draws ``n`` frames, then
    returns and leaves the window open.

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
    if forFrames is not None:
        _pump(win, int(forFrames))
        return
    _run_blocking(win)


def frame_tick() -> None:
    """Process pending input and draw one frame (opens the window on first use).

    For scripts that run their own loop::

        while not sciscope.window_requests_close():
            update_my_data()
            sciscope.frame_tick()
    """
    win = _ensure_window()
    if win.drawing:
        raise RuntimeError("frame_tick() cannot be called from inside a user callback")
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


def set_ui_layer(layer: Any) -> None:
    """Install the UI drawn over the scene (see :class:`UILayer`); ``None`` removes it."""
    _state.ui_layer = layer
    _state.ui_layer_chosen = True
    win = _state.window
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


def _in_notebook() -> bool:
    shell = sys.modules.get("IPython")
    if shell is None:
        return False
    try:
        ip = shell.get_ipython()
    except Exception:
        return False
    return ip is not None and ip.has_trait("kernel")


def _display_problem() -> str | None:
    """Why no window can be opened, or None when one can (or the backend was chosen)."""
    if _backend_forced() or _in_notebook():
        return None
    if sys.platform.startswith(("win", "darwin", "emscripten")):
        return None
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    return "neither DISPLAY nor WAYLAND_DISPLAY is set"


def _canvas_closed(canvas: Any) -> bool:
    try:
        return bool(canvas.get_closed())
    except Exception:
        return True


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
    _configure_context(win, engine)
    _attach_handlers(win)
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


def _configure_context(win: _Window, engine: Any) -> None:
    context = win.canvas.get_context("wgpu")
    preferred = context.get_preferred_format(engine.info.adapter)
    # Like screenshots, prefer a plain unorm surface: the composite pass encodes sRGB and
    # the UI then blends imgui's sRGB colors in sRGB space, as imgui expects.
    formats = dict.fromkeys([preferred.removesuffix("-srgb"), preferred])
    usages = ("RENDER_ATTACHMENT|COPY_SRC", "RENDER_ATTACHMENT")
    attempts = [(f, u) for f in formats for u in usages]
    for i, (fmt, usage) in enumerate(attempts):
        try:
            context.configure(device=engine.device, format=fmt, usage=usage)
        except Exception:
            if i == len(attempts) - 1:
                raise
            continue
        win.can_copy = "COPY_SRC" in usage
        break
    win.context, win.format = context, fmt


def _mark_closed(win: _Window) -> None:
    already = win.closed
    win.closed = True
    win.drag_last = None
    if not already and not win.closing_by_us and _state.window is win:
        _state.close_requested = True  # the user closed it


def _close_window(win: _Window) -> None:
    """Close the window on sciscope's initiative (unshow): not a user close request."""
    win.closing_by_us = True
    if not _canvas_closed(win.canvas):
        win.canvas.close()
    _mark_closed(win)


def _is_notebook_canvas(canvas: Any) -> bool:
    module = type(canvas).__module__
    return module.endswith((".jupyter", ".anywidget"))


def _show_in_notebook(win: _Window, frames: int | None) -> None:
    """In Jupyter, put an interactive canvas (rendercanvas' widget) into the cell and return.

    The canvas draws through the same frame graph as the window; later draws follow the
    notebook's own event loop (navigation, resizes) or ``frame_tick()``. A ``show()`` in
    another cell opens a second view of the same scene. The first frame is drawn before the
    widget is displayed and goes into the same output as an image, so a saved notebook (or a
    viewer without widgets) shows the scene.
    """
    if win.displayed:  # already in an earlier cell: this cell gets a view of its own
        win = _open_window()
        _state.window = win
    if max(win.canvas.get_physical_size()) <= 1:
        # No frontend has sized the widget yet (it sends a resize once shown): start at the
        # window size, as the widget's first frame and the static image need a size.
        size_info = getattr(win.canvas, "_size_info", None)
        if size_info is not None:
            size_info.set_physical_size(scene.camera.width, scene.camera.height, 1.0)
    win.capture_next = True
    win.last_capture = None
    try:
        _pump(win, max(int(frames or 0), 1))
    finally:
        win.capture_next = False
    win.displayed = True
    _state.notebook_views = [v for v in _state.notebook_views if not _canvas_closed(v.canvas)]
    _state.notebook_views.append(win)
    try:
        from IPython.display import display
    except ImportError:
        return
    bundle = win.canvas._repr_mimebundle_() if hasattr(win.canvas, "_repr_mimebundle_") else None
    data, metadata = (bundle if isinstance(bundle, tuple) else (bundle, {}))
    if not isinstance(data, dict):
        display(win.canvas)
        return
    data = dict(data)
    if win.last_capture is not None:
        data["text/html"] = _image_html(win.last_capture)
    display(data, metadata=metadata, raw=True)


def _image_html(img: np.ndarray) -> str:
    """An ``<img>`` holding ``img`` (H, W, 4) uint8 as an inline PNG."""
    import base64
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(img[..., :3])).save(buf, format="PNG")
    src = base64.b64encode(buf.getvalue()).decode("ascii")
    h, w = img.shape[:2]
    return f'<img src="data:image/png;base64,{src}" width="{w}" height="{h}" />'


def _refresh_other_views(current: _Window) -> None:
    """Ask the other notebook views of the scene to redraw (when their frontend is ready)."""
    for view in _state.notebook_views:
        if view is not current and not view.closed and not _canvas_closed(view.canvas):
            view.canvas.request_draw()


# --- driving frames ---------------------------------------------------------------------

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


def _draw(win: _Window) -> None:
    """The canvas' draw function: user callback, scene, UI, optional readback."""
    from ..render.engine import get_engine

    win.drawing = True
    try:
        width, height = (int(v) for v in win.canvas.get_physical_size())
        cam = scene.camera
        # A notebook widget reports 1 x 1 until a browser shows it: keep the scene's size
        # (screenshots use it) and draw nothing, but still run the user callback.
        unseen = min(width, height) <= 1
        if not unseen and (cam.width, cam.height) != (width, height):
            cam.set_window_size(width, height)
        flight.advance()  # a fly-to under way moves the camera for this frame
        _call_ui("begin_frame", width, height)
        run_user_callback()
        if _canvas_closed(win.canvas) or unseen:  # closed by the callback, or not shown
            return
        texture = win.context.get_current_texture()
        width, height = int(texture.size[0]), int(texture.size[1])
        if (cam.width, cam.height) != (width, height):
            cam.set_window_size(width, height)
        view = texture.create_view()
        ui = _state.ui_layer if hasattr(_state.ui_layer, "encode") else None
        get_engine().frame_graph.render(scene, view, win.format, width, height, ui=ui)
        _call_ui("end_frame", view, win.format, width, height)
        if win.capture_next:
            win.last_capture = _read_texture(texture, win.format)
            win.capture_next = False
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


def _read_texture(texture: Any, fmt: str) -> np.ndarray | None:
    if not fmt.startswith(("rgba8", "bgra8")):
        return None
    from ..render.engine import get_engine

    w, h = int(texture.size[0]), int(texture.size[1])
    data = get_engine().device.queue.read_texture(
        {"texture": texture, "origin": (0, 0, 0), "mip_level": 0},
        {"offset": 0, "bytes_per_row": w * 4, "rows_per_image": h},
        (w, h, 1),
    )
    img = np.frombuffer(data, np.uint8).reshape(h, w, 4)
    if fmt.startswith("bgra8"):
        img = img[..., [2, 1, 0, 3]]
    return np.ascontiguousarray(img)


# --- input ------------------------------------------------------------------------------

def _logical_size(canvas: Any) -> tuple[float, float]:
    w, h = canvas.get_logical_size()
    return max(float(w), 1.0), max(float(h), 1.0)


def _attach_handlers(win: _Window) -> None:
    canvas = win.canvas

    def on_any_input(event: dict) -> None:
        # imgui animates hover and open/close over a few frames after each event.
        win.settle_frames = UI_SETTLE_FRAMES
        if win.blocking:
            canvas.request_draw()

    canvas.add_event_handler(on_any_input, "pointer_down", "pointer_up", "pointer_move",
                             "wheel", "key_down", "key_up", "resize")

    def ui_has_pointer() -> bool:
        return bool(_call_ui("wants_pointer"))

    def on_pointer_down(event: dict) -> None:
        if ui_has_pointer():
            return
        flight.cancel()
        win.drag_last = (float(event["x"]), float(event["y"]))
        win.press_xy = win.drag_last if event.get("button") == 1 else None
        win.widget_drag = None  # a left press on a slice plane's handle grabs it
        if event.get("button") == 1:
            from ..core.slice_plane_widget import hit_widget

            w, h = _logical_size(canvas)
            win.widget_drag = hit_widget(scene, *win.drag_last, w, h)
            if win.widget_drag is not None:
                win.press_xy = None

    def on_pointer_move(event: dict) -> None:
        buttons = event.get("buttons") or ()
        if win.drag_last is None or not buttons:
            win.drag_last = None
            return
        x, y = float(event["x"]), float(event["y"])
        lx, ly = win.drag_last
        win.drag_last = (x, y)
        grabbed = getattr(win, "widget_drag", None)
        if grabbed is not None and 1 in buttons:
            from ..core.slice_plane_widget import drag_widget

            drag_widget(scene, grabbed, lx, ly, x, y, *_logical_size(canvas))
            canvas.request_draw()
            return
        if win.press_xy is not None and max(abs(x - win.press_xy[0]),
                                            abs(y - win.press_xy[1])) > CLICK_SLOP_PX:
            win.press_xy = None  # a drag, not a click
        w, h = _logical_size(canvas)
        dx, dy = (x - lx) / w, (y - ly) / h
        if dx == 0 and dy == 0:
            return
        mods = set(event.get("modifiers") or ())
        shift, ctrl = "Shift" in mods, "Control" in mods
        cam, ls = scene.camera, scene.length_scale
        if 1 in buttons and shift and ctrl:
            if navigation.allows_zoom():
                navigation.zoom(cam, -5.0 * dy, ls)
        elif (1 in buttons and shift) or 2 in buttons or 3 in buttons:
            if navigation.allows_pan():
                navigation.pan(cam, dx, dy, ls)
        elif 1 in buttons and not ctrl:
            navigation.rotate_drag(cam, lx / w, ly / h, x / w, y / h, ls)
        else:
            return
        canvas.request_draw()

    def on_pointer_up(event: dict) -> None:
        press, win.press_xy = win.press_xy, None
        win.widget_drag = None
        if not event.get("buttons"):
            win.drag_last = None
        if press is not None and event.get("button") == 1:
            _select_at(canvas, float(event["x"]), float(event["y"]))

    def on_double_click(event: dict) -> None:
        if ui_has_pointer() or event.get("button", 1) != 1:
            return
        _center_at(canvas, float(event["x"]), float(event["y"]))

    def on_key_down(event: dict) -> None:
        if _call_ui("wants_keyboard"):
            return
        key = str(event.get("key", ""))
        if navigation.key_move(scene.camera, key, scene.length_scale):
            flight.cancel()
            canvas.request_draw()
        elif key == HOME_VIEW_KEY:
            from .._view import reset_camera_to_home_view

            flight.cancel()
            reset_camera_to_home_view()
            canvas.request_draw()

    def on_wheel(event: dict) -> None:
        if ui_has_pointer():
            return
        amount = -float(event.get("dy", 0.0)) / 100.0  # one notch is 100 in rendercanvas
        if amount and navigation.allows_zoom():
            navigation.zoom(scene.camera, amount, scene.length_scale)
            canvas.request_draw()

    def on_resize(event: dict) -> None:
        canvas.request_draw()

    def on_close(event: dict) -> None:
        _mark_closed(win)

    canvas.add_event_handler(on_pointer_down, "pointer_down")
    canvas.add_event_handler(on_pointer_move, "pointer_move")
    canvas.add_event_handler(on_pointer_up, "pointer_up")
    canvas.add_event_handler(on_double_click, "double_click")
    canvas.add_event_handler(on_key_down, "key_down")
    canvas.add_event_handler(on_wheel, "wheel")
    canvas.add_event_handler(on_resize, "resize")
    canvas.add_event_handler(on_close, "close")


def _buffer_coords(canvas: Any, x: float, y: float) -> tuple[float, float]:
    """Logical event coordinates -> framebuffer pixels (what the camera and pick use)."""
    try:
        ratio = float(canvas.get_pixel_ratio())
    except Exception:
        ratio = 1.0
    return x * ratio, y * ratio


def _select_at(canvas: Any, x: float, y: float) -> None:
    """A click: pick under the pointer and make it the selection (a miss clears it)."""
    from .._selection import select_at

    try:
        select_at(_buffer_coords(canvas, x, y))
    except Exception:
        log.exception("sciscope: picking the clicked pixel failed")
    canvas.request_draw()


def _center_at(canvas: Any, x: float, y: float) -> None:
    """A double click: fly the view center to the world point under the pointer."""
    from .._picking import pick
    from .._view import set_view_center

    try:
        result = pick(screen_coords=_buffer_coords(canvas, x, y))
        if result.is_hit:
            set_view_center(result.position, fly_to=True)
    except Exception:
        log.exception("sciscope: setting the view center from a double click failed")
    canvas.request_draw()
