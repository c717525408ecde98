"""set_render_scene, build_pick_gui, the 'Slice planes' section and free-standing
transformation gizmos, through screenshots (with the UI) and the panels' handlers."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope import app

pytestmark = pytest.mark.render
pytest.importorskip("imgui_bundle")

W, H = 256, 192


@pytest.fixture(autouse=True)
def ui_defaults():
    yield
    app.clear_user_callback()
    ps.set_build_gui(True)
    ps.set_build_default_gui_panels(True)
    ps.set_render_scene(True)
    ps.remove_all_transformation_gizmos()


def _shot(ui: bool = False) -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=False, include_UI=ui)


def _points() -> ps.PointCloud:
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    pts = np.random.default_rng(1).normal(size=(300, 3)) * 0.3
    return ps.register_point_cloud("pc", pts, color=(0.9, 0.1, 0.1), radius=0.03)


def _changed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.any(a[..., :3] != b[..., :3], axis=-1)


# --- set_render_scene ---------------------------------------------------------------------
def test_render_scene_false_draws_only_the_background():
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    empty = _shot()
    _points()
    plane = ps.add_slice_plane()
    plane.set_pose((0.5, 0, 0), (1, 0, 0))
    ps.set_render_scene(False)
    hidden = _shot()
    ps.set_render_scene(True)
    shown = _shot()
    assert np.array_equal(hidden, empty)
    assert _changed(empty, shown).sum() > 200  # points, ground, slice plane


def test_render_scene_false_keeps_the_ui():
    _points()
    ps.set_render_scene(False)
    plain = _shot()
    with_ui = _shot(ui=True)
    assert _changed(plain, with_ui).sum() > 500  # the left panel


# --- build_pick_gui ---------------------------------------------------------------------
def test_build_pick_gui_draws_the_selection_in_a_custom_window():
    imgui = ps.imgui
    _points()
    with pytest.raises(RuntimeError, match="callback"):
        ps.build_pick_gui()
    ps.set_build_gui(False)
    seen = {}

    def callback():
        imgui.set_next_window_pos(imgui.ImVec2(140, 10))
        imgui.begin("my pick")
        y0 = imgui.get_cursor_pos_y()
        ps.build_pick_gui(window=False)
        seen["height"] = imgui.get_cursor_pos_y() - y0
        imgui.end()

    ps.set_user_callback(callback)
    plain, with_ui = _shot(), _shot(ui=True)
    ys, xs = np.nonzero(_changed(plain, with_ui))
    assert xs.size and xs.min() >= 139  # only the custom window, no left panels
    assert seen["height"] > 0  # 'nothing selected' at least


def test_build_pick_gui_in_its_own_window_shows_rows():
    from sciscope import _selection

    pc = _points()
    calls = []
    orig = _selection.selection_rows
    ps.set_build_default_gui_panels(False)

    def callback():
        ps.build_pick_gui()

    ps.set_user_callback(callback)
    try:
        _selection.selection_rows = lambda: calls.append(1) or [("structure", pc.name)]
        from sciscope.ui import get_layer

        rows = get_layer().selection_panel.rows()
        plain, with_ui = _shot(), _shot(ui=True)
    finally:
        _selection.selection_rows = orig
    assert rows == [("structure", "pc")] and len(calls) >= 2
    ys, xs = np.nonzero(_changed(plain, with_ui))
    assert xs.size > 100 and xs.min() < 20  # the window on the left


# --- the 'Slice planes' section ---------------------------------------------------------
def test_slice_plane_section_handlers_use_the_public_setters():
    from sciscope.ui import get_layer
    from sciscope.ui.slice_plane_panel import NORMAL_CHOICES, normal_label

    _points()
    panel = get_layer().view_panel.slice_plane_panel
    plane = panel.on_add()
    assert ps.get_all_slice_planes() == [plane]
    assert normal_label(plane.get_normal()) == "+x"
    assert NORMAL_CHOICES[-1] == "custom" and len(NORMAL_CHOICES) == 7
    panel.on_set_active(plane, False)
    panel.on_set_draw_plane(plane, False)
    panel.on_set_draw_widget(plane, True)
    assert (plane.get_active(), plane.get_draw_plane(), plane.get_draw_widget()) == \
        (False, False, True)
    panel.on_set_active(plane, "bad")  # rejected by the setter, remembered, not raised
    assert plane.get_active() is False
    panel.on_set_offset(plane, 0.25)
    assert plane.offset() == pytest.approx(0.25)
    panel.on_set_normal(plane, "-y")
    np.testing.assert_allclose(plane.get_normal(), (0, -1, 0))
    np.testing.assert_allclose(plane.get_center(), (0.25, 0, 0))  # pivots on its center
    panel.on_set_normal(plane, "custom")
    np.testing.assert_allclose(plane.get_normal(), (0, -1, 0))
    plane.set_pose((0, 0, 0), (1, 1, 0))
    assert normal_label(plane.get_normal()) == "custom"
    lo, hi = panel.offset_range(plane)
    assert lo < 0 < hi
    panel.on_remove(plane)
    assert ps.get_all_slice_planes() == []


def test_slice_plane_section_is_drawn_in_the_view_panel():
    from sciscope.ui import get_layer

    _points()
    ps.set_window_size(400, 400)
    view = get_layer().view_panel
    view.expand("Slice planes")
    none = _shot(ui=True)
    ps.add_slice_plane()
    view.expand("Slice planes")
    one = _shot(ui=True)
    ps.add_slice_plane()
    view.expand("Slice planes")
    two = _shot(ui=True)
    plain = _shot()
    panel_right = 10 + 300 + 1
    a = _changed(none, one)
    b = _changed(one, two)
    assert a.sum() > 300 and b.sum() > 300  # each plane adds a row
    # the rows are in the left column (the scene itself is cut, elsewhere too)
    ui = _changed(plain, two)
    assert ui[:, :panel_right].sum() > 2000


# --- free-standing transformation gizmos -------------------------------------------------
def _free_gizmo_scene() -> np.ndarray:
    """A small cloud seen head-on without ground or panels; its picture with the UI."""
    ps.set_ground_plane_mode("none")
    ps.register_point_cloud("pc", np.random.default_rng(0).normal(size=(50, 3)) * 0.1)
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    ps.set_build_default_gui_panels(False)
    return _shot(ui=True)


def test_free_gizmo_is_drawn_where_its_transform_puts_it(offscreen_128):
    plain = _free_gizmo_scene()
    g = ps.add_transformation_gizmo("free")
    centered = _shot(ui=True)
    g.set_position((0.6, 0.0, 0.0))
    moved = _shot(ui=True)
    g.set_enabled(False)
    off = _shot(ui=True)
    ps.remove_transformation_gizmo(g)
    removed = _shot(ui=True)
    c1, c2 = _changed(plain, centered), _changed(plain, moved)
    assert c1.sum() > 100 and c2.sum() > 100
    x1, x2 = np.nonzero(c1)[1].mean(), np.nonzero(c2)[1].mean()
    assert x2 > x1 + 10  # +x in world is to the right on screen
    assert np.array_equal(plain, off) and np.array_equal(plain, removed)
    np.testing.assert_array_equal(g.get_transform()[:3, 3], (0.6, 0.0, 0.0))


def test_structure_and_free_gizmos_together(offscreen_128):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("pc", np.random.default_rng(0).normal(size=(50, 3)) * 0.1)
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    ps.set_build_default_gui_panels(False)
    pc.set_transform_gizmo_enabled(True)
    only_structure = _shot(ui=True)
    g = ps.add_transformation_gizmo("free", np.diag([1.0, 1.0, 1.0, 1.0]))
    g.set_position((-0.6, 0.0, 0.0))
    both = _shot(ui=True)
    assert _changed(only_structure, both).sum() > 100
    np.testing.assert_array_equal(pc.get_transform(), np.eye(4))  # drawing edits nothing


def test_free_gizmo_draws_only_its_allowed_handles_at_its_scale(offscreen_128):
    """set_allow_* choose the handles drawn, set_gizmo_scale their size, and
    build_inline_transform_ui draws editing fields in the user's window."""
    from sciscope.ui.gizmo import _handles, gz

    plain = _free_gizmo_scene()
    g = ps.add_transformation_gizmo("free")
    every = _changed(plain, _shot(ui=True)).sum()
    g.set_allow_rotation(False)
    g.set_allow_scaling(False)
    arrows = _changed(plain, _shot(ui=True)).sum()
    g.set_gizmo_scale(2.0)
    big_arrows = _changed(plain, _shot(ui=True)).sum()
    g.set_allow_translation(False)
    none = _shot(ui=True)
    assert 50 < arrows < every  # the rings and scale handles are gone
    assert big_arrows > arrows * 1.5
    assert np.array_equal(none, plain)  # no handle allowed: nothing drawn
    g.set_allow_scaling(True)
    g.set_interact_in_local_space(True)
    assert _handles(g) == ([gz.OPERATION.scaleu], gz.MODE.local, 2.0)
    g.set_allow_nonuniform_scaling(True)
    assert _handles(g)[0] == [gz.OPERATION.scale]

    g.set_enabled(False)
    ps.set_user_callback(lambda: None)
    empty_window = _shot(ui=True)
    ps.set_user_callback(g.build_inline_transform_ui)
    with_fields = _shot(ui=True)
    assert _changed(empty_window, with_fields).sum() > 200
    np.testing.assert_array_equal(g.get_transform(), np.eye(4))  # drawing edits nothing
