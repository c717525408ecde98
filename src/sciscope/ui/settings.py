"""UI options with polyscope's setter names: plain Python, so headless runs never import imgui."""

from __future__ import annotations

from dataclasses import dataclass

from ..core.options import Options, option
from ..core.validation import check_bool, check_number


@dataclass
class UIOptions(Options):
    """Options of the UI, read by the imgui layer every frame."""

    ui_scale: float = option(1.0, doc="size factor of fonts and widgets")
    build_gui: bool = option(True, doc="draw sciscope's own panels (user windows stay)")
    build_default_gui_panels: bool = option(True, doc="the view and structure panels")
    open_imgui_window_for_user_callback: bool = option(
        True, doc="wrap the user callback's bare imgui calls in a window on the right"
    )


ui_options = UIOptions()


def set_ui_scale(scale: float) -> None:
    """Scale fonts and widget sizes of the UI (1.0 is the default size).

    Raises
    ------
    ValueError
        Unless ``0.25 <= scale <= 8``.
    """
    ui_options.set("ui_scale", check_number("scale", scale, low=0.25, high=8.0))


def get_ui_scale() -> float:
    """The UI size factor set by :func:`set_ui_scale`."""
    return float(ui_options.ui_scale)


def set_build_gui(b: bool) -> None:
    """Show (True, default) or hide sciscope's own panels; the user callback's windows stay."""
    ui_options.set("build_gui", check_bool("b", b))


def get_build_gui() -> bool:
    """Whether sciscope draws its own panels."""
    return bool(ui_options.build_gui)


def set_build_default_gui_panels(b: bool) -> None:
    """Show or hide the default view and structure panels (polyscope's name)."""
    ui_options.set("build_default_gui_panels", check_bool("b", b))


def set_open_imgui_window_for_user_callback(b: bool) -> None:
    """Wrap the user callback in a 'Command UI' window on the right (default True)."""
    ui_options.set("open_imgui_window_for_user_callback", check_bool("b", b))
