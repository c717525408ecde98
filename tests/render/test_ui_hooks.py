"""The user callback window's layout options, the imgui style and font hooks, and
build_user_gui_and_invoke_callback in a frame the script drives itself."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope import app

pytestmark = pytest.mark.render
imgui = pytest.importorskip("imgui_bundle").imgui

W, H = 640, 360


@pytest.fixture(autouse=True)
def ui_defaults():
    yield
    app.clear_user_callback()
    ps.set_user_gui_is_on_right_side(True)
    ps.set_right_gui_pane_width(300)
    ps.set_open_imgui_window_for_user_callback(True)
    ps.clear_configure_imgui_style_callback()
    ps.clear_prepare_imgui_fonts_callback()


def _scene() -> None:
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    pts = np.random.default_rng(2).normal(size=(200, 3)) * 0.3
    ps.register_point_cloud("pc", pts, color=(0.9, 0.1, 0.1))


def _ui() -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)


def _box(a: np.ndarray, b: np.ndarray) -> tuple[int, int, int, int] | None:
    ys, xs = np.nonzero(np.any(a[..., :3] != b[..., :3], axis=-1))
    if xs.size == 0:
        return None
    return int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1


def _callback() -> None:
    imgui.button("run my solver")
    imgui.text("iteration 12")


def _user_window_box() -> tuple[int, int, int, int] | None:
    """Where the user callback's window is: what it adds to the UI screenshot right of
    the left panel column (whose frame-time text changes from shot to shot)."""
    from sciscope.ui.base import MARGIN, left_width

    skip = int(MARGIN + left_width()) + 2
    app.clear_user_callback()
    without = _ui()
    ps.set_user_callback(_callback)
    box = _box(without[:, skip:], _ui()[:, skip:])
    return None if box is None else (box[0] + skip, box[1], box[2] + skip, box[3])


def test_right_pane_width_sets_the_user_window_width():
    from sciscope.ui.base import MARGIN

    _scene()
    ps.set_right_gui_pane_width(200)
    x0, _, x1, _ = _user_window_box()
    assert x1 >= W - MARGIN - 1  # anchored at the right edge
    assert abs((x1 - x0) - 200) <= 2, (x0, x1)
    ps.set_right_gui_pane_width(280)
    x0, _, x1, _ = _user_window_box()
    assert abs((x1 - x0) - 280) <= 2, (x0, x1)


def test_user_window_on_the_left_sits_next_to_the_panels():
    from sciscope.ui.base import MARGIN, left_width

    _scene()
    ps.set_user_gui_is_on_right_side(False)
    x0, y0, x1, _ = _user_window_box()
    assert abs(x0 - (2 * MARGIN + left_width())) <= 2, x0
    assert x1 < W - MARGIN - 20  # fitted to its contents, not on the right
    ps.set_build_default_gui_panels(False)
    try:
        app.clear_user_callback()
        without = _ui()
        ps.set_user_callback(_callback)
        x0, _, _, _ = _box(without, _ui())
        assert abs(x0 - MARGIN) <= 2  # no panels: at the left edge
    finally:
        ps.set_build_default_gui_panels(True)


def test_style_callback_runs_after_the_default_style():
    _scene()
    default = _ui()
    calls = []

    def green_windows():
        calls.append(imgui.get_style().window_rounding)  # sciscope's style is in place
        imgui.get_style().set_color_(imgui.Col_.window_bg, imgui.ImVec4(0.0, 1.0, 0.0, 1.0))

    ps.set_configure_imgui_style_callback(green_windows)
    styled = _ui()
    green = (styled[..., 1] > 250) & (styled[..., 0] < 5) & (styled[..., 2] < 5)
    assert calls and calls[0] == 5.0
    assert green.sum() > 5000  # the panels' background
    assert not ((default[..., 1] > 250) & (default[..., 0] < 5)).any()
    ps.clear_configure_imgui_style_callback()
    assert np.array_equal(_ui(), default)  # back to sciscope's style


def test_fonts_callback_chooses_the_ui_font():
    import imgui_bundle

    from sciscope.ui import get_layer

    _scene()
    default = _ui()
    path = f"{imgui_bundle.__path__[0]}/assets/fonts/Inconsolata-Medium.ttf"
    got = []

    def fonts(atlas):
        got.append(atlas)
        font = atlas.add_font_from_file_ttf(path, 15.0)
        return font, font

    ps.set_prepare_imgui_fonts_callback(fonts)
    other = _ui()
    assert len(got) == 1 and isinstance(got[0], imgui.ImFontAtlas)
    assert imgui.get_io().font_default.get_debug_name().startswith("Inconsolata")
    assert _box(default, other) is not None  # the panels' text changed
    ps.clear_prepare_imgui_fonts_callback()
    _ui()
    assert imgui.get_io().font_default is get_layer()._font
    assert np.array_equal(_ui(), default)
    assert len(got) == 1  # the hook ran once


def test_build_user_gui_in_a_frame_the_script_drives():
    from sciscope.ui import get_layer

    get_layer()  # sciscope's own context exists; the script makes another one
    with pytest.raises(RuntimeError, match="imgui frame"):
        ps.build_user_gui_and_invoke_callback()
    previous = imgui.get_current_context()
    context = imgui.create_context()
    try:
        io = imgui.get_io()
        io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        io.display_size = imgui.ImVec2(800, 600)
        calls = []

        def callback():
            calls.append(imgui.get_current_context() is not None)
            imgui.text("hello")
            with pytest.raises(RuntimeError, match="inside the user callback"):
                ps.build_user_gui_and_invoke_callback()

        ps.set_user_callback(callback)
        ps.set_right_gui_pane_width(250)
        imgui.new_frame()
        ps.build_user_gui_and_invoke_callback()
        windows = {w.name: w for w in imgui.get_current_context().windows}
        assert "Command UI" in windows
        assert windows["Command UI"].pos.x == pytest.approx(800 - 10 - 250)
        imgui.render()
        assert calls == [True]
    finally:
        imgui.destroy_context(context)
        imgui.set_current_context(previous)
