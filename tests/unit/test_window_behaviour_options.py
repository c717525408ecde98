"""Window behaviour and UI layout options: validation, stored values, frame_tick pacing."""

from __future__ import annotations

import pytest

import sciscope as ps
from sciscope.app.loop import FrameLimiter
from sciscope.app.state import _state
from sciscope.app.window_options import window_options
from sciscope.ui.settings import ui_callbacks, ui_options


@pytest.fixture(autouse=True)
def _restore():
    saved = vars(window_options).copy()
    ui_saved = {n: getattr(ui_options, n) for n in ui_options.field_names()}
    yield
    vars(window_options).update(saved)
    for name, value in ui_saved.items():
        ui_options.set(name, value, user=False)
    ui_callbacks.style = ui_callbacks.fonts = None
    _state.files_dropped_callback = None


class FakeClock:
    def __init__(self):
        self.now = 100.0
        self.slept: list[float] = []

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.slept.append(seconds)
        self.now += seconds


def test_frame_limiter_modes():
    clock = FakeClock()
    limiter = FrameLimiter(clock, clock.sleep)
    assert limiter.admit("skip_frames_to_hit_target", 10.0)  # the first tick always draws
    clock.now += 0.04
    assert not limiter.admit("skip_frames_to_hit_target", 10.0)  # 40 ms < 100 ms
    assert limiter.admit("ignore_limits", 10.0)
    clock.now += 0.03
    assert limiter.admit("block_to_hit_target", 10.0)
    assert clock.slept == [pytest.approx(0.07)]  # slept until 100 ms after the last frame
    clock.now += 0.1
    assert limiter.admit("skip_frames_to_hit_target", 10.0)  # due again
    assert limiter.admit("block_to_hit_target", 0.0)  # no cap: no sleep
    assert len(clock.slept) == 1


def test_window_options_are_stored():
    assert ps.get_window_resizable() is True
    ps.set_window_resizable(False)  # no window open: stored for the next one
    assert ps.get_window_resizable() is False
    ps.set_give_focus_on_show(True)
    ps.set_hide_window_after_show(False)
    ps.set_do_default_mouse_interaction(False)
    ps.set_invoke_user_callback_for_nested_show(True)
    assert (window_options.give_focus_on_show, window_options.hide_window_after_show,
            window_options.do_default_mouse_interaction,
            window_options.invoke_user_callback_for_nested_show) == (True, False, False, True)
    assert ps.get_frame_tick_limit_fps_mode() == "ignore_limits"
    ps.set_frame_tick_limit_fps_mode("block_to_hit_target")
    assert ps.get_frame_tick_limit_fps_mode() == "block_to_hit_target"
    assert ps.get_redraw_requested() is False
    ps.request_redraw()
    assert ps.get_redraw_requested() is True


def test_ui_layout_options_are_stored():
    assert ps.get_right_gui_pane_width() == 300
    ps.set_right_gui_pane_width(420.4)
    assert ps.get_right_gui_pane_width() == 420
    ps.set_user_gui_is_on_right_side(False)
    ps.set_display_message_popups(False)
    assert ui_options.user_gui_is_on_right_side is False
    assert ui_options.display_message_popups is False


def test_callbacks_are_stored_and_cleared():
    def style():
        pass

    def fonts(atlas):
        return None

    ps.set_configure_imgui_style_callback(style)
    ps.set_prepare_imgui_fonts_callback(fonts)
    assert (ui_callbacks.style, ui_callbacks.fonts) == (style, fonts)
    ps.clear_configure_imgui_style_callback()
    ps.clear_prepare_imgui_fonts_callback()
    assert (ui_callbacks.style, ui_callbacks.fonts) == (None, None)
    ps.set_files_dropped_callback(print)
    assert _state.files_dropped_callback is print
    ps.clear_files_dropped_callback()
    assert _state.files_dropped_callback is None


@pytest.mark.parametrize("call,exc,word", [
    (lambda: ps.set_window_resizable("yes"), TypeError, "is_resizable"),
    (lambda: ps.set_give_focus_on_show(1), TypeError, "'b'"),
    (lambda: ps.set_hide_window_after_show(None), TypeError, "'b'"),
    (lambda: ps.set_frame_tick_limit_fps_mode("as_fast_as_possible"), ValueError,
     "ignore_limits"),
    (lambda: ps.set_frame_tick_limit_fps_mode(2), ValueError, "'v'"),
    (lambda: ps.set_do_default_mouse_interaction(0), TypeError, "'v'"),
    (lambda: ps.set_invoke_user_callback_for_nested_show("no"), TypeError, "'b'"),
    (lambda: ps.set_files_dropped_callback("cb"), TypeError, "callable"),
])
def test_bad_window_options_raise_and_keep_values(call, exc, word):
    before = vars(window_options).copy()
    dropped = _state.files_dropped_callback
    with pytest.raises(exc, match=word):
        call()
    assert vars(window_options) == before
    assert _state.files_dropped_callback is dropped


@pytest.mark.parametrize("call,exc,word", [
    (lambda: ps.set_right_gui_pane_width(10), ValueError, "'w'"),
    (lambda: ps.set_right_gui_pane_width("wide"), TypeError, "'w'"),
    (lambda: ps.set_user_gui_is_on_right_side(1), TypeError, "'b'"),
    (lambda: ps.set_display_message_popups("on"), TypeError, "'b'"),
    (lambda: ps.set_configure_imgui_style_callback(None), TypeError, "callable"),
    (lambda: ps.set_prepare_imgui_fonts_callback(3), TypeError, "callable"),
])
def test_bad_ui_options_raise_and_keep_values(call, exc, word):
    before = {n: getattr(ui_options, n) for n in ui_options.field_names()}
    hooks = (ui_callbacks.style, ui_callbacks.fonts)
    with pytest.raises(exc, match=word):
        call()
    assert {n: getattr(ui_options, n) for n in ui_options.field_names()} == before
    assert (ui_callbacks.style, ui_callbacks.fonts) == hooks


def test_key_codes():
    imgui = pytest.importorskip("imgui_bundle").imgui
    assert ps.get_key_code("a") == imgui.Key.a
    assert ps.get_key_code("A") == imgui.Key.a
    assert ps.get_key_code("7") == imgui.Key._7
    assert ps.get_key_code(" ") == imgui.Key.space
    assert ps.get_key_code(";") == imgui.Key.semicolon
    assert ps.get_key_code("\\") == imgui.Key.backslash
    with pytest.raises(ValueError, match="unshifted"):
        ps.get_key_code("@")
    with pytest.raises(ValueError, match="single character"):
        ps.get_key_code("ab")
    with pytest.raises(TypeError, match="'k'"):
        ps.get_key_code(65)
