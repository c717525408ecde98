"""The imgui-bundle UI: sciscope's panels, the user callback's windows, input and the UI pass.

Importing this package does not import imgui: the settings below are plain options, and
the imgui layer is created on first use (a window opening, a screenshot with the UI).
"""

from __future__ import annotations

from typing import Any

from .settings import (
    clear_configure_imgui_style_callback,
    clear_prepare_imgui_fonts_callback,
    get_build_gui,
    get_right_gui_pane_width,
    get_ui_scale,
    set_build_default_gui_panels,
    set_build_gui,
    set_configure_imgui_style_callback,
    set_display_message_popups,
    set_open_imgui_window_for_user_callback,
    set_prepare_imgui_fonts_callback,
    set_right_gui_pane_width,
    set_ui_scale,
    set_user_gui_is_on_right_side,
    ui_options,
)

_layer: Any = None


def get_layer() -> Any:
    """sciscope's imgui layer (created on first use, installed as the window's UI layer).

    Raises
    ------
    ImportError
        When imgui-bundle is not installed.
    """
    global _layer
    if _layer is None:
        from ..app import window
        from ..render.engine import get_engine
        from .layer import ImguiLayer

        _layer = ImguiLayer(get_engine().device)
        if window.get_ui_layer() is None:
            window.set_ui_layer(_layer)
    return _layer


def _drop_layer() -> None:
    """Forget the imgui layer: its GPU objects belong to a lost device (see
    render.engine.reset_engine); the next use creates a new one on the new device."""
    global _layer
    from ..app import window

    if _layer is not None and window.get_ui_layer() is _layer:
        window._state.ui_layer = None
    _layer = None


def current_layer() -> Any:
    """The UI that screenshots with ``include_UI=True`` draw.

    The window's UI layer when it draws in the frame graph, else sciscope's imgui layer.
    """
    from ..app import window

    layer = window.get_ui_layer()
    if layer is not None and hasattr(layer, "prepare") and hasattr(layer, "encode"):
        return layer
    return get_layer()


def _require_frame() -> Any:
    layer = get_layer()
    if not layer.frame_open:
        raise RuntimeError("build the UI inside the user callback (a UI frame is not open)")
    return layer


def build_polyscope_gui(window: bool = True) -> None:
    """Draw the view panel (reset view, screenshot, camera and appearance settings).

    For custom layouts with ``set_build_gui(False)``, inside the user callback.
    ``window=False`` draws into the current imgui window instead of the panel's own.

    Raises
    ------
    RuntimeError
        Outside a UI frame (call it from the user callback).
    """
    _draw_panel(_require_frame().view_panel, window, None, None)


def build_structure_gui(window: bool = True) -> None:
    """Draw the structure tree (enable checkboxes, options, quantities).

    For custom layouts with ``set_build_gui(False)``, inside the user callback.
    ``window=False`` draws into the current imgui window instead of the panel's own.

    Raises
    ------
    RuntimeError
        Outside a UI frame (call it from the user callback).
    """
    _draw_panel(_require_frame().structure_panel, window, 0.45, 0.55)


def build_pick_gui(window: bool = True) -> None:
    """Draw the selection panel (what the last click picked, its quantities' values there).

    For custom layouts with ``set_build_gui(False)``, inside the user callback.
    ``window=False`` draws into the current imgui window instead of the panel's own.

    Raises
    ------
    RuntimeError
        Outside a UI frame (call it from the user callback).
    """
    _draw_panel(_require_frame().selection_panel, window, 0.5, 0.3)


def get_key_code(k: str) -> Any:
    """The ``imgui.Key`` of the key that types the character ``k``: a letter (either
    case), a digit, a space or one of the punctuation keys of a US keyboard
    (``' , - . / ; = [ ] \\`` and the backquote).

    Use it in the user callback: ``sciscope.imgui.is_key_pressed(ps.get_key_code('a'))``.
    For a shifted character such as '@', pass the key's unshifted one ('2'); other keys
    are ``imgui.Key`` members (``imgui.Key.escape``).

    Raises
    ------
    TypeError
        Unless ``k`` is a string.
    ValueError
        Unless ``k`` is one character with a key of its own.
    """
    from .input import get_key_code as key_for

    return key_for(k)


def build_user_gui_and_invoke_callback() -> None:
    """Open the user callback's window (unless ``set_open_imgui_window_for_user_callback``
    is off) and run the user callback once in it, in the imgui frame open now.

    For a script that drives its own imgui frame (``imgui.new_frame()`` ...
    ``imgui.render()``) and wants sciscope's user callback in it; sciscope's window does
    this itself every frame. The window's place follows
    :func:`set_user_gui_is_on_right_side` and :func:`set_right_gui_pane_width`.

    Raises
    ------
    RuntimeError
        Without an open imgui frame, or from inside the user callback (it would call
        itself).
    """
    from .user_window import build_user_gui_and_invoke_callback as build

    build()


def _draw_panel(panel, window: bool, top: float | None, height: float | None) -> None:
    """A panel in its own window in the left column (``top``/``height`` as fractions of
    the display height; None: at the top, as tall as it needs), or in the current window."""
    if not window:
        panel.update()
        return
    from imgui_bundle import imgui

    from .base import MARGIN, left_width

    display = imgui.get_io().display_size.y
    if top is None:
        panel.draw_window(MARGIN, MARGIN, left_width(), 1e6)
    else:
        panel.draw_window(MARGIN, display * top, left_width(),
                          min(display * height, display * (1 - top) - MARGIN))


__all__ = [
    "build_pick_gui",
    "build_polyscope_gui",
    "build_structure_gui",
    "build_user_gui_and_invoke_callback",
    "clear_configure_imgui_style_callback",
    "clear_prepare_imgui_fonts_callback",
    "current_layer",
    "get_build_gui",
    "get_key_code",
    "get_layer",
    "get_right_gui_pane_width",
    "get_ui_scale",
    "set_build_default_gui_panels",
    "set_build_gui",
    "set_configure_imgui_style_callback",
    "set_display_message_popups",
    "set_open_imgui_window_for_user_callback",
    "set_prepare_imgui_fonts_callback",
    "set_right_gui_pane_width",
    "set_ui_scale",
    "set_user_gui_is_on_right_side",
    "ui_options",
]
