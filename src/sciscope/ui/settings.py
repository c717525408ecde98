"""UI options with polyscope's setter names: plain Python, so headless runs never import imgui."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..core.options import Options, option
from ..core.validation import check_bool, check_number


@dataclass(eq=False, repr=False)
class UIOptions(Options):
    """Options of the UI, read by the imgui layer every frame."""

    ui_scale: float = option(1.0, doc="size factor of fonts and widgets")
    build_gui: bool = option(True, doc="draw sciscope's own panels (user windows stay)")
    build_default_gui_panels: bool = option(True, doc="the view and structure panels")
    open_imgui_window_for_user_callback: bool = option(
        True, doc="wrap the user callback's bare imgui calls in a window on the right"
    )
    user_gui_is_on_right_side: bool = option(True, doc="the user callback's window side")
    right_gui_pane_width: int = option(300, doc="width of the user callback's window "
                                              "at UI scale 1 (pixels)")
    display_message_popups: bool = option(True, doc="warnings and errors logged while a "
                                                    "window is open pop up in it")


ui_options = UIOptions()


@dataclass
class UICallbacks:
    """The user's imgui setup hooks. An imgui layer that already exists applies a changed
    hook before its next frame."""

    style: Callable[[], Any] | None = None
    fonts: Callable[[Any], Any] | None = None


ui_callbacks = UICallbacks()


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


def set_user_gui_is_on_right_side(b: bool) -> None:
    """Put the user callback's window at the top right (True, default) or on the left,
    next to sciscope's panel column (at the left edge when the panels are off)."""
    ui_options.set("user_gui_is_on_right_side", check_bool("b", b))


def set_right_gui_pane_width(w: int) -> None:
    """Width in pixels, at UI scale 1, of the user callback's window on the right
    (default 300; polyscope's is 500). It never gets wider than the window.

    Raises
    ------
    ValueError
        Unless ``50 <= w <= 10000``.
    """
    ui_options.set("right_gui_pane_width",
                   int(round(check_number("w", w, low=50.0, high=10000.0))))


def get_right_gui_pane_width() -> int:
    """The width set by :func:`set_right_gui_pane_width`."""
    return int(ui_options.right_gui_pane_width)


def set_display_message_popups(b: bool) -> None:
    """Show warnings and errors logged by sciscope while a window is open in a popup
    there (default True); they always go to the 'sciscope' logger as well."""
    ui_options.set("display_message_popups", check_bool("b", b))


def _check_callable(name: str, f: Any) -> None:
    if not callable(f):
        raise TypeError(f"'{name}' must be callable, got {type(f).__name__}")


def set_configure_imgui_style_callback(f: Callable[[], Any]) -> None:
    """Call ``f()`` after sciscope sets up its imgui style, to change it: inside, edit
    ``imgui.get_style()`` (sizes are given at UI scale 1; :func:`set_ui_scale` scales
    them). If the UI already exists, ``f`` runs before its next frame."""
    _check_callable("f", f)
    ui_callbacks.style = f


def clear_configure_imgui_style_callback() -> None:
    """Go back to sciscope's imgui style."""
    ui_callbacks.style = None


def set_prepare_imgui_fonts_callback(f: Callable[[Any], Any]) -> None:
    """Load the UI's fonts yourself: ``f(atlas)`` gets imgui's ``ImFontAtlas`` instead
    of sciscope loading its font, adds fonts to it (``atlas.add_font_from_file_ttf``),
    and returns the font to use, or polyscope's ``(regular, mono)`` pair (sciscope has
    no monospace text, so the second is not used), or None for the first font it added.
    If the UI already exists, ``f`` runs before its next frame."""
    _check_callable("f", f)
    ui_callbacks.fonts = f


def clear_prepare_imgui_fonts_callback() -> None:
    """Go back to sciscope's font."""
    ui_callbacks.fonts = None
