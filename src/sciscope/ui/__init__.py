"""The imgui-bundle UI: sciscope's panels, the user callback's windows, input and the UI pass.

Importing this package does not import imgui: the settings below are plain options, and
the imgui layer is created on first use (a window opening, a screenshot with the UI).
"""

from __future__ import annotations

from typing import Any

from .settings import (
    get_build_gui,
    get_ui_scale,
    set_build_default_gui_panels,
    set_build_gui,
    set_open_imgui_window_for_user_callback,
    set_ui_scale,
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
    "current_layer",
    "get_build_gui",
    "get_layer",
    "get_ui_scale",
    "set_build_default_gui_panels",
    "set_build_gui",
    "set_open_imgui_window_for_user_callback",
    "set_ui_scale",
    "ui_options",
]
