"""Window options with polyscope's names: frame rate, vsync, redraw policy, title, and how
the window behaves around show()."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..core.validation import check_bool, check_enum, check_number

FrameTickLimitFPSMode = Literal["ignore_limits", "block_to_hit_target",
                                "skip_frames_to_hit_target"]


@dataclass
class WindowOptions:
    max_fps: float = 60.0  # <= 0: unlimited
    vsync: bool = True
    always_redraw: bool = False  # draw every frame even when nothing changed
    title: str = "sciscope"
    redraw_requested: bool = False
    resizable: bool = True
    give_focus_on_show: bool = False
    hide_window_after_show: bool = True
    frame_tick_limit_fps_mode: str = "ignore_limits"
    do_default_mouse_interaction: bool = True
    invoke_user_callback_for_nested_show: bool = False


window_options = WindowOptions()


def set_max_fps(fps: float) -> None:
    """Cap the window's frame rate (-1 or 0: no cap). Applies to windows opened later."""
    v = check_number("fps", fps)
    window_options.max_fps = v if v > 0 else 0.0


def get_max_fps() -> float:
    return window_options.max_fps


def set_enable_vsync(b: bool) -> None:
    """Wait for the display's refresh (applies to windows opened later)."""
    window_options.vsync = check_bool("b", b)


def get_enable_vsync() -> bool:
    return window_options.vsync


def set_always_redraw(b: bool) -> None:
    """Draw every frame instead of only after a change or input."""
    window_options.always_redraw = check_bool("b", b)


def get_always_redraw() -> bool:
    return window_options.always_redraw


def request_redraw() -> None:
    """Ask for one more frame in the open window (lazy redraw skips still frames)."""
    window_options.redraw_requested = True
    from . import window

    window._request_draw_if_open()


def set_program_name(name: str) -> None:
    """The window title."""
    if not isinstance(name, str):
        raise TypeError(f"'name' must be a string, got {type(name).__name__}")
    window_options.title = name


def get_redraw_requested() -> bool:
    """Whether a :func:`request_redraw` is still waiting for its frame."""
    return window_options.redraw_requested


def set_window_resizable(is_resizable: bool) -> None:
    """Let the user resize the window (default True); applies to the open window at once.

    Only the glfw backend (a desktop window) can lock its size; in a notebook or Qt the
    option is stored and has no effect.
    """
    window_options.resizable = check_bool("is_resizable", is_resizable)
    from . import native, window

    native.apply_resizable(window._state.window)


def get_window_resizable() -> bool:
    """Whether the window can be resized by the user."""
    return window_options.resizable


def set_give_focus_on_show(b: bool) -> None:
    """Raise the window and give it the keyboard focus whenever show() starts (default
    False). Only a glfw window can be focused; elsewhere the option has no effect."""
    window_options.give_focus_on_show = check_bool("b", b)


def set_hide_window_after_show(b: bool) -> None:
    """Hide the window when show() returns (default True, as polyscope).

    It reappears at the next :func:`show` or :func:`frame_tick`. With False the window
    stays on screen, showing its last frame. A blocking ``show()`` that returns because
    the user closed the window, or because :func:`unshow` was called, has closed its
    window either way: rendercanvas' event loop only returns once its windows are closed.
    Only a glfw window can be hidden; in a notebook the option has no effect.
    """
    window_options.hide_window_after_show = check_bool("b", b)


def set_frame_tick_limit_fps_mode(v: FrameTickLimitFPSMode | str) -> None:
    """How :func:`frame_tick` honours :func:`set_max_fps`.

    ``'ignore_limits'`` (sciscope's default): every tick draws a frame at once; with vsync
    on, presenting the frame already waits for the display. ``'block_to_hit_target'``:
    a tick that comes sooner than ``1 / max_fps`` after the last frame sleeps until then,
    then draws. ``'skip_frames_to_hit_target'`` (polyscope's default): such a tick
    processes pending input and returns without drawing a frame or running the user
    callback. Polyscope's default is not sciscope's because sciscope documents that every
    tick draws one frame; pass it here to get polyscope's loop.

    Raises
    ------
    ValueError
        For any other string.
    """
    window_options.frame_tick_limit_fps_mode = check_enum("v", v, FrameTickLimitFPSMode)


def get_frame_tick_limit_fps_mode() -> str:
    """The mode set by :func:`set_frame_tick_limit_fps_mode`."""
    return window_options.frame_tick_limit_fps_mode


def set_do_default_mouse_interaction(v: bool) -> None:
    """Let the mouse move the camera and pick (default True).

    With False, drags, the wheel, clicks and double clicks on the scene no longer orbit,
    pan, zoom, select, re-center or move slice-plane handles; the UI and the user
    callback still get every event
    (``imgui.get_io()``, ``imgui.is_mouse_clicked``), and the keyboard still navigates.
    """
    window_options.do_default_mouse_interaction = check_bool("v", v)


def set_invoke_user_callback_for_nested_show(b: bool) -> None:
    """Polyscope's option to run the user callback during a show() called from inside it.

    sciscope has no nested show: ``show()`` or ``frame_tick()`` inside the user callback
    raises RuntimeError. The option is validated and stored, and changes nothing.
    """
    window_options.invoke_user_callback_for_nested_show = check_bool("b", b)
