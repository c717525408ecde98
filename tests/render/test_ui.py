"""The imgui UI drawn by the frame graph: screenshots with the UI, panels, user windows."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import sciscope as ps
from sciscope import app

from .pixels import save_on_failure
from .test_window import _env_with_display, xvfb_display  # noqa: F401  (fixture)

pytestmark = pytest.mark.render

W, H = 640, 360


@pytest.fixture(autouse=True)
def ui_defaults():
    """Every test starts with the default UI settings and no user callback."""
    yield
    app.clear_user_callback()
    ps.set_build_gui(True)
    ps.set_ui_scale(1.0)
    ps.set_open_imgui_window_for_user_callback(True)


def _scene() -> ps.PointCloud:
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    rng = np.random.default_rng(3)
    pc = ps.register_point_cloud("red points", rng.normal(size=(500, 3)) * 0.3 + (1.2, 0, 0),
                                 color=(0.95, 0.05, 0.05), radius=0.02)
    verts = np.array([[-1.5, -1, 0], [0.5, -1, 0], [0.5, 1, 0], [-1.5, 1, 0]], float)
    ps.register_surface_mesh("quad", verts, [[0, 1, 2, 3]], color=(0.2, 0.4, 0.9))
    return pc


def _changed_box(a: np.ndarray, b: np.ndarray) -> tuple[int, int, int, int] | None:
    """(x0, y0, x1, y1) of the pixels that differ, or None."""
    diff = np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > 0
    ys, xs = np.nonzero(diff)
    if xs.size == 0:
        return None
    return int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1


def _red_pixels(img: np.ndarray) -> int:
    px = img[..., :3].astype(int)
    return int(np.sum((px[..., 0] > 150) & (px[..., 1] < 90) & (px[..., 2] < 90)))


def _shots():
    plain = ps.screenshot_to_buffer(transparent_bg=False)
    with_ui = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    return plain, with_ui


@pytest.fixture
def keep_on_failure(request, artifacts_dir):
    """``keep(img)`` remembers an image; it is written to the artifacts folder on failure."""
    kept = []
    failures = request.session.testsfailed
    yield kept.append
    if kept and request.session.testsfailed > failures:  # the call phase failed
        save_on_failure(kept[-1], artifacts_dir, request.node.name)


def test_ui_changes_only_the_left_panel_region(keep_on_failure):
    from sciscope.ui.base import MARGIN, left_width

    _scene()
    plain, with_ui = _shots()
    keep_on_failure(with_ui)
    box = _changed_box(plain, with_ui)
    assert box is not None, "the UI drew nothing"
    x0, y0, x1, y1 = box
    right_edge = MARGIN + left_width()
    assert x0 >= MARGIN - 1 and y0 >= MARGIN - 1
    assert x1 <= right_edge + 1, f"UI pixels outside the left column: {box}"
    assert y1 > 100  # both panels, stacked
    # Text-like content: many pixels far brighter than the dark panel background.
    panel = with_ui[int(y0):int(y1), int(x0):int(x1), :3].astype(int).mean(axis=-1)
    bright, dark = np.mean(panel > 200), np.mean(panel < 80)
    assert bright > 0.01 and dark > 0.3, (bright, dark)
    # Outside the panels the images are identical.
    assert np.array_equal(plain[:, int(x1) + 1:], with_ui[:, int(x1) + 1:])


def test_ui_colors_are_not_washed_out():
    """imgui colors are sRGB values: an opaque title bar comes out as its sRGB value."""
    from imgui_bundle import imgui

    _scene()
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    title = imgui.get_style().color_(imgui.Col_.title_bg)
    expect = np.array([title.x, title.y, title.z]) * 255
    pixel = img[15, 150, :3].astype(float)  # inside the first panel's title bar
    assert np.abs(pixel - expect).max() <= 3, (pixel, expect)


def test_toggling_enable_through_the_panel_hides_the_structure():
    from sciscope.ui import get_layer

    pc = _scene()
    before = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _red_pixels(before) > 200
    panel = get_layer().structure_panel
    assert "Point Cloud/red points" in panel.checkbox_rects  # drawn last frame
    panel.on_structure_enabled(pc, False)  # what the checkbox calls
    assert not pc.is_enabled()
    after = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _red_pixels(after) < 5
    panel.on_structure_enabled(pc, True)
    assert _red_pixels(ps.screenshot_to_buffer(transparent_bg=False)) > 200


def test_long_structure_lists_draw_only_the_rows_the_panel_shows(monkeypatch,
                                                                   keep_on_failure):
    """300 clouds: the rows below the panel's edge are stepped over, not drawn, and the
    panel looks the same as when every row is drawn, with one structure opened midway."""
    from sciscope.ui import get_layer, structure_panel

    ps.set_window_size(W, H)
    rng = np.random.default_rng(5)
    clouds = [ps.register_point_cloud(f"cloud {i:03d}", rng.normal(size=(20, 3)) * 0.1 + (i, 0, 0))
              for i in range(300)]
    panel = get_layer().structure_panel
    panel.expand(clouds[3])  # opened: drawn outside the clipped runs from then on
    clipped = [ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
               for _ in range(2)][-1]
    keep_on_failure(clipped)
    drawn = {k for k in panel.checkbox_rects if k.startswith("Point Cloud/")}
    assert "Point Cloud/cloud 000" in drawn and "Point Cloud/cloud 003" in drawn
    assert "Point Cloud/cloud 299" not in drawn and len(drawn) < 60, sorted(drawn)
    monkeypatch.setattr(structure_panel, "CLIP_MIN_ROWS", 10**9)
    every_row = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert len([k for k in panel.checkbox_rects if k.startswith("Point Cloud/")]) == 300
    assert np.array_equal(clipped, every_row)


def test_set_build_gui_false_removes_the_panels():
    _scene()
    ps.set_build_gui(False)
    assert ps.get_build_gui() is False
    plain, with_ui = _shots()
    assert _changed_box(plain, with_ui) is None


def test_user_callback_window_shows_in_screenshot(keep_on_failure):
    imgui = ps.imgui
    _scene()

    def callback():
        imgui.set_next_window_pos(imgui.ImVec2(360, 220))
        imgui.begin("my window")
        imgui.text("hello from the callback")
        imgui.end()

    ps.set_user_callback(callback)
    ps.set_build_gui(False)  # sciscope's panels go, the user's window stays
    plain, with_ui = _shots()
    keep_on_failure(with_ui)
    box = _changed_box(plain, with_ui)
    assert box is not None
    assert box[0] >= 359 and box[1] >= 219, box


def test_bare_callback_widgets_land_in_a_right_side_window(keep_on_failure):
    imgui = ps.imgui
    _scene()
    clicks = []

    def callback():
        if imgui.button("run my solver"):
            clicks.append(1)
        imgui.text("iteration 12")

    ps.set_user_callback(callback)
    plain, with_ui = _shots()
    keep_on_failure(with_ui)
    right = _changed_box(plain[:, W // 2:], with_ui[:, W // 2:])
    assert right is not None, "no 'Command UI' window on the right"
    assert right[2] + W // 2 >= W - 12  # anchored at the right edge
    assert not clicks


def test_screenshot_inside_the_callback_with_ui():
    """A screenshot taken inside the callback shows the UI frame drawn last (the one being
    built is not finished): one is drawn first, as a window has before its callbacks."""
    imgui = ps.imgui
    _scene()
    ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    taken = []

    def callback():
        imgui.text("before")
        if not taken:
            taken.append(ps.screenshot_to_buffer(transparent_bg=False, include_UI=True))
        imgui.text("after")

    ps.set_user_callback(callback)
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert len(taken) == 1 and taken[0].shape == img.shape
    assert _changed_box(ps.screenshot_to_buffer(transparent_bg=False), taken[0]) is not None


def test_ui_scale_makes_the_panels_larger():
    _scene()
    plain = ps.screenshot_to_buffer(transparent_bg=False)
    small = _changed_box(plain, ps.screenshot_to_buffer(transparent_bg=False, include_UI=True))
    ps.set_ui_scale(1.5)
    assert ps.get_ui_scale() == 1.5
    large = _changed_box(plain, ps.screenshot_to_buffer(transparent_bg=False, include_UI=True))
    assert large[2] > small[2] * 1.3
    with pytest.raises(ValueError, match="scale"):
        ps.set_ui_scale(0.0)


def test_colormap_preview_draws_the_colormap_table():
    from sciscope.core.colormaps import colormap_table
    from sciscope.ui import get_layer

    _scene()
    mesh = ps.get_surface_mesh("quad")
    q = mesh.add_scalar_quantity("height", np.arange(4.0), enabled=True, cmap="viridis")
    ps.set_window_size(W, 720)  # room for the expanded quantity
    get_layer().structure_panel.expand(q)
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)[:, :320, :3]
    table = colormap_table("viridis")[:, :3] * 255
    for color in (table[0], table[-1]):
        close = np.abs(img.astype(float) - color).max(axis=-1) <= 3
        assert close.sum() >= 3, f"colormap end {color} not in the panel"


def test_screenshot_button_writes_a_file(tmp_path, monkeypatch):
    from sciscope.ui import get_layer

    _scene()
    monkeypatch.chdir(tmp_path)
    path = get_layer().view_panel.on_screenshot()
    assert path is not None and (tmp_path / path).is_file()
    assert not (tmp_path / "imgui.ini").exists()  # imgui keeps no settings file


def test_build_guis_need_an_open_frame():
    with pytest.raises(RuntimeError, match="callback"):
        ps.build_polyscope_gui()


def test_custom_layout_with_build_functions():
    imgui = ps.imgui
    _scene()
    ps.set_build_gui(False)

    def callback():
        imgui.set_next_window_pos(imgui.ImVec2(330, 10))
        imgui.begin("my layout")
        ps.build_structure_gui(window=False)
        imgui.end()

    ps.set_user_callback(callback)
    plain, with_ui = _shots()
    box = _changed_box(plain, with_ui)
    assert box is not None and box[0] >= 329


def test_import_sciscope_does_not_import_imgui():
    code = ("import sys, sciscope; "
            "print('imgui_bundle' in sys.modules); "
            "sciscope.imgui; print('imgui_bundle' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout.split()
    assert out == ["False", "True"]


WINDOW_UI_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    import sciscope as ps
    from sciscope import app
    from sciscope.app import window
    from sciscope.core.scene import scene
    from sciscope.ui import get_layer

    out = {}
    ps.set_window_size(480, 360)
    pc = ps.register_point_cloud("pc", np.random.default_rng(0).normal(size=(300, 3)),
                                 color=(0.9, 0.1, 0.1))
    app.show(forFrames=3)
    canvas = window.get_canvas()
    img = app.read_window_pixels()
    out["readback"] = img is not None
    if img is not None:
        ref = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
        out["max_diff_to_screenshot"] = int(np.abs(ref.astype(int) - img.astype(int)).max())
    layer = get_layer()
    x0, y0, x1, y1 = layer.structure_panel.checkbox_rects["Point Cloud/pc"]
    x, y = (x0 + x1) / 2, (y0 + y1) / 2
    base = {"modifiers": (), "ntouches": 0, "touches": {}}

    def send(kind, x, y, button, buttons):
        canvas.submit_event({**base, "event_type": kind, "x": x, "y": y,
                             "button": button, "buttons": buttons})

    # Over the panel, a wheel notch and a drag belong to the UI, not the camera.
    send("pointer_move", x, y, 0, ())
    app.frame_tick()
    out["wants_pointer"] = layer.wants_pointer()
    eye = scene.camera.position.copy()
    canvas.submit_event({"event_type": "wheel", "dx": 0.0, "dy": -100.0, "x": x, "y": y,
                         "buttons": (), "modifiers": ()})
    app.frame_tick()
    # A click on the structure's checkbox hides it; dragging meanwhile leaves the camera.
    send("pointer_down", x, y, 1, (1,))
    app.frame_tick()
    send("pointer_move", x + 40, y, 0, (1,))
    app.frame_tick()
    send("pointer_move", x, y, 0, (1,))
    send("pointer_up", x, y, 1, ())
    app.frame_tick()
    app.frame_tick()
    out["camera_moved"] = float(np.linalg.norm(scene.camera.position - eye))
    out["enabled_after_click"] = pc.is_enabled()

    # Keys and characters reach a text field of the user callback.
    imgui = ps.imgui
    field = {"text": "", "at": None}

    def callback():
        imgui.set_next_window_pos(imgui.ImVec2(200, 250))
        imgui.begin("typing")
        _, field["text"] = imgui.input_text("name", field["text"])
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        field["at"] = ((lo.x + hi.x) / 2, (lo.y + hi.y) / 2)
        imgui.end()

    ps.set_user_callback(callback)
    app.show(forFrames=3)
    tx, ty = field["at"]
    send("pointer_move", tx, ty, 0, ())
    app.frame_tick()
    send("pointer_down", tx, ty, 1, (1,))
    app.frame_tick()
    send("pointer_up", tx, ty, 1, ())
    app.frame_tick()
    for key in ("a", "b", "c", "Backspace"):
        canvas.submit_event({"event_type": "key_down", "key": key, "modifiers": ()})
        if len(key) == 1:
            canvas.submit_event({"event_type": "char", "data": key, "modifiers": ()})
        canvas.submit_event({"event_type": "key_up", "key": key, "modifiers": ()})
        app.frame_tick()
    out["typed"] = field["text"]
    print("RESULT " + json.dumps(out))
    """
)


def test_window_clicks_reach_the_panel(xvfb_display, tmp_path):  # noqa: F811
    script = tmp_path / "window_ui.py"
    script.write_text(WINDOW_UI_SCRIPT)
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                          env=_env_with_display(xvfb_display, tmp_path), text=True,
                          timeout=180)
    assert proc.returncode == 0, proc.stderr[-4000:]
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    assert lines, proc.stdout[-2000:] + proc.stderr[-2000:]
    out = json.loads(lines[-1][len("RESULT "):])
    if out["readback"]:
        assert out["max_diff_to_screenshot"] <= 2  # the UI is in the one frame graph
    assert out["wants_pointer"] is True
    assert out["enabled_after_click"] is False
    assert out["camera_moved"] < 1e-9  # neither the wheel nor the drag moved the camera
    assert out["typed"] == "ab"


def test_a_polyscope_callback_runs_with_its_camel_case_calls(keep_on_failure):
    """polyscope's psim spelling (CamelCase calls, ImGui* constants, tuples for sizes)
    draws the same kind of window through sciscope.imgui, and widgets hand back values as
    polyscope's do."""
    import sciscope.imgui as psim

    _scene()
    seen = {}

    def callback():
        psim.SetNextWindowPos((360, 200), psim.ImGuiCond_Always)
        psim.SetNextWindowSize((260, 140))
        opened, _ = psim.Begin("solver", True, psim.ImGuiWindowFlags_NoCollapse)
        psim.PushItemWidth(120)
        psim.TextUnformatted("iteration 12")
        seen["button"] = psim.Button("step", (80, 0))
        psim.SameLine()
        seen["check"] = psim.Checkbox("flag", True)
        seen["slider"] = psim.SliderFloat("alpha", 0.25, 0.0, 1.0)
        seen["color"] = psim.ColorEdit3("tint", (0.2, 0.4, 0.6))
        seen["pick"] = psim.Selectable("a choice", False)
        seen["key"] = psim.IsKeyPressed(psim.ImGuiKey_A)
        seen["size"] = psim.GetWindowSize()
        psim.PopItemWidth()
        psim.End()

    ps.set_user_callback(callback)
    ps.set_build_gui(False)
    plain, with_ui = _shots()
    keep_on_failure(with_ui)
    box = _changed_box(plain, with_ui)
    assert box is not None and box[0] >= 359 and box[1] >= 199, box
    assert box[2] - box[0] == pytest.approx(260, abs=3)
    assert seen["button"] is False and seen["pick"] is False and seen["key"] is False
    assert seen["check"] == (False, True) and seen["slider"] == (False, 0.25)
    assert seen["color"][0] is False
    assert seen["color"][1] == pytest.approx((0.2, 0.4, 0.6))
    assert type(seen["color"][1]) is tuple
    assert seen["size"] == pytest.approx((260, 140))


def test_imgui_names_cover_polyscopes():
    """Every call and constant of polyscope's psim resolves, but those the newer Dear
    ImGui under imgui-bundle removed or renamed."""
    polyscope_imgui = pytest.importorskip("polyscope.imgui")
    import sciscope.imgui as psim

    gone = {"AcceptDragDropPayload", "GetDragDropPayload", "SetDragDropPayload", "MemAlloc",
            "MemFree", "SetColorEditOptions", "ImDrawListFlags_", "ImGuiKey_COUNT",
            "ImGuiStyleColorsWrapper"}
    missing = []
    for name in dir(polyscope_imgui):
        if name.startswith("_") or name in gone:
            continue
        if name.startswith("ImGui") or callable(getattr(polyscope_imgui, name)):
            try:
                getattr(psim, name)
            except AttributeError:
                missing.append(name)
    assert len(missing) <= 16, missing  # renamed flags of newer imgui (TabActive, ...)
    assert "Button" not in missing and "ImGuiWindowFlags_NoTitleBar" not in missing


def test_a_polyscope_callback_reads_io_and_edits_the_style_by_camel_case_fields():
    """psim.GetIO() and psim.GetStyle() answer polyscope's field names: io.MousePos and
    io.DisplaySize as tuples, io.MouseClicked indexable, style fields assigned from tuples,
    and the palette read and written whole with GetColors / SetColors."""
    from imgui_bundle import imgui

    import sciscope.imgui as psim

    _scene()
    seen = {}

    def callback():
        io = psim.GetIO()
        seen["pos"], seen["size"] = io.MousePos, io.DisplaySize
        seen["clicked"] = bool(io.MouseClicked[0])
        style = psim.GetStyle()
        seen["old"] = (style.FramePadding, style.WindowRounding, style.GetColors())
        style.FramePadding = (style.FramePadding[0], 9)
        style.WindowRounding = 3
        colors = style.GetColors()
        colors[psim.ImGuiCol_Text] = (1.0, 0.0, 0.0, 1.0)
        style.SetColors(colors)
        real = imgui.get_style()
        seen["new"] = (real.frame_padding.y, real.window_rounding,
                       *(getattr(real.color_(imgui.Col_.text), c) for c in "xyzw"))
        style.FramePadding, style.WindowRounding = seen["old"][0], seen["old"][1]
        style.SetColors(seen["old"][2])

    ps.set_user_callback(callback)
    ps.screenshot_to_buffer(include_UI=True)
    assert type(seen["pos"]) is tuple and type(seen["size"]) is tuple
    assert seen["size"] == pytest.approx((W, H))
    assert seen["clicked"] is False
    assert seen["new"] == pytest.approx((9.0, 3.0, 1.0, 0.0, 0.0, 1.0))
    assert len(seen["old"][2]) == int(imgui.Col_.count)
    with pytest.raises(AttributeError, match="NoSuchField"):
        psim.GetStyle().NoSuchField  # noqa: B018


def test_an_implot_call_takes_polyscopes_flags_argument(keep_on_failure):
    """psimplot.PlotInfLines(label, values, ImPlotInfLinesFlags_Horizontal) draws horizontal
    lines, as polyscope's flags argument does: the plot differs from the vertical one."""
    import sciscope.imgui as psim
    import sciscope.implot as psimplot

    _scene()
    ps.set_build_gui(False)
    done = []

    def plot(*flags, **kw):
        def callback():
            psim.SetNextWindowPos((20, 20), psim.ImGuiCond_Always)
            psim.SetNextWindowSize((300, 300), psim.ImGuiCond_Always)
            psim.Begin("plot", True)
            if psimplot.BeginPlot("lines"):
                psimplot.PlotInfLines("at", np.array([0.3, 0.6]), *flags, **kw)
                psimplot.EndPlot()
                done.append(True)
            psim.End()
        ps.set_user_callback(callback)
        return ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)

    vertical = plot()
    horizontal = plot(psimplot.ImPlotInfLinesFlags_Horizontal)
    by_keyword = plot(flags=psimplot.ImPlotInfLinesFlags_Horizontal)
    keep_on_failure(horizontal)
    assert done
    assert _changed_box(vertical, horizontal) is not None
    assert _changed_box(horizontal, by_keyword) is None
