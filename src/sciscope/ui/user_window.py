"""Where the user callback's 'Command UI' window goes, and running the callback inside it.

The placement follows the UI options: top right, ``right_gui_pane_width`` wide, or on the
left next to sciscope's panel column. It only uses the current imgui context, so it works
in sciscope's frames and in a frame the user drives with imgui-bundle.
"""

from __future__ import annotations

from imgui_bundle import imgui

from ..app import window
from .base import MARGIN, left_width
from .settings import get_ui_scale, ui_options

TITLE = "Command UI"


def column_x(width: float) -> float:
    """The left edge of a window ``width`` wide in the user windows' column."""
    display = imgui.get_io().display_size.x
    if ui_options.user_gui_is_on_right_side:
        return max(display - MARGIN - width, MARGIN)
    if ui_options.build_gui and ui_options.build_default_gui_panels:
        return MARGIN + left_width() + MARGIN
    return MARGIN


def begin_user_window(flags: int = 0) -> None:
    """``imgui.begin`` the 'Command UI' window at its place for this frame."""
    size = imgui.get_io().display_size
    if ui_options.user_gui_is_on_right_side:
        width = min(ui_options.right_gui_pane_width * get_ui_scale(), size.x - 2 * MARGIN)
        imgui.set_next_window_pos(imgui.ImVec2(size.x - MARGIN, MARGIN), imgui.Cond_.always,
                                  imgui.ImVec2(1.0, 0.0))
    else:
        width = 0.0  # fitted to the contents
        imgui.set_next_window_pos(imgui.ImVec2(column_x(0.0), MARGIN), imgui.Cond_.always)
    # Height fitted to the contents (0 means auto-fit).
    imgui.set_next_window_size(imgui.ImVec2(max(width, 0.0), 0.0), imgui.Cond_.always)
    imgui.begin(TITLE, None, imgui.WindowFlags_.no_saved_settings | flags)


def build_user_gui_and_invoke_callback() -> None:
    """``sciscope.build_user_gui_and_invoke_callback``'s work (see there)."""
    if window.in_user_callback():
        raise RuntimeError("build_user_gui_and_invoke_callback() was called from inside "
                           "the user callback, which it would call again")
    context = imgui.get_current_context()
    if context is None or not context.within_frame_scope:
        raise RuntimeError("build_user_gui_and_invoke_callback() needs an open imgui frame "
                           "(between imgui.new_frame() and imgui.render())")
    if window.get_user_callback() is None:
        return
    opened = bool(ui_options.open_imgui_window_for_user_callback)
    if opened:
        begin_user_window()
    try:
        window.run_user_callback()
    finally:
        if opened:
            imgui.end()
