"""The groups section of the structure panel (imgui without a GPU)."""

from __future__ import annotations

import numpy as np

import sciscope as ps

from .test_ui_widgets import imgui_frame  # noqa: F401  (fixture)


def test_groups_get_a_checkbox_and_can_hide_their_members_from_lists(imgui_frame):  # noqa: F811
    from sciscope.ui.group_tree import on_group_enabled
    from sciscope.ui.structure_panel import StructurePanel

    p = ps.register_point_cloud("p", np.zeros((2, 3)))
    ps.register_point_cloud("q", np.ones((2, 3)))
    outer, inner = ps.create_group("outer"), ps.create_group("inner")
    outer.add_child_group(inner)
    inner.add_child_structure(p)
    panel = StructurePanel()
    panel.update()
    assert {"group/outer", "Point Cloud/p", "Point Cloud/q"} <= set(panel.checkbox_rects)
    outer.set_hide_descendants_from_structure_lists(True)
    panel.update()
    assert "Point Cloud/p" not in panel.checkbox_rects
    assert "Point Cloud/q" in panel.checkbox_rects
    on_group_enabled(outer, False)
    assert not outer.get_enabled() and not p.is_enabled()
    assert ps.get_point_cloud("q").is_enabled()  # not a member


def test_group_checkbox_shows_the_members_state(imgui_frame):  # noqa: F811
    from imgui_bundle import imgui

    from sciscope.ui.group_tree import group_checkbox
    from sciscope.ui.structure_panel import StructurePanel

    mixed_flag = int(imgui.ItemFlags_.mixed_value)
    p = ps.register_point_cloud("p", np.zeros((2, 3)))
    q = ps.register_point_cloud("q", np.ones((2, 3)))
    g = ps.create_group("g")
    ps.create_group("empty")
    g.add_child_structure(p)
    g.add_child_structure(q)
    # The mixed case first: the next checkboxes show that its flag was popped again.
    for p_on, q_on, mixed in ((True, False, True), (True, True, False), (False, False, False)):
        p.set_enabled(p_on)
        q.set_enabled(q_on)
        assert group_checkbox(g) is None
        assert bool(imgui.get_item_flags() & mixed_flag) == mixed
    panel = StructurePanel()
    panel.update()
    assert "group/g" in panel.checkbox_rects and "group/empty" not in panel.checkbox_rects
