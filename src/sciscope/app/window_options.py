"""Window options with polyscope's names: frame rate, vsync, redraw policy, title."""

from __future__ import annotations

from dataclasses import dataclass

from ..core.validation import check_bool, check_number


@dataclass
class WindowOptions:
    max_fps: float = 60.0  # <= 0: unlimited
    vsync: bool = True
    always_redraw: bool = False  # draw every frame even when nothing changed
    title: str = "sciscope"
    redraw_requested: bool = False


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
