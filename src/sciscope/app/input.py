"""Window input: pointer, wheel and key events drive camera navigation, picking and the
slice-plane handles."""

from __future__ import annotations

from typing import Any

from ..core import navigation
from ..core.scene import scene
from . import flight
from .state import UI_SETTLE_FRAMES, _call_ui, _mark_closed, _state, _Window, log
from .window_options import window_options

CLICK_SLOP_PX = 3.0  # a press and release closer than this (logical pixels) is a click
HOME_VIEW_KEY = "Home"  # resets the camera to the home view (polyscope binds none)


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
        """True when the mouse is not the scene's: over the UI, or default mouse
        interaction turned off (the UI and the user callback still see the events)."""
        return (not window_options.do_default_mouse_interaction
                or bool(_call_ui("wants_pointer")))

    def on_pointer_down(event: dict) -> None:
        if ui_has_pointer():
            win.drag_last = win.press_xy = None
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


def files_dropped(win: _Window, paths: list[str]) -> None:
    """Files were dropped on the window: hand their paths to the files-dropped callback."""
    func = _state.files_dropped_callback
    if func is None:
        return
    try:
        func([str(p) for p in paths])
    except Exception:
        log.exception("sciscope files-dropped callback raised (the window keeps running)")
    if not win.closed:
        win.canvas.request_draw()
