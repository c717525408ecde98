"""The groups section of the structure panel: each group with its enable checkbox, its
child groups and its structures (with their options unless the group hides child details).

The checkbox shows what the members say: ticked when all are enabled, empty when none is,
imgui's mixed mark when some are (a click then enables them all); an empty group shows a
greyed note instead, as polyscope's panel does.
"""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

from ..core.scene import scene
from .widgets import apply

SUBTLE = imgui.ImVec4(0.65, 0.65, 0.7, 1.0)


def on_group_enabled(group: Any, enabled: bool) -> None:
    """Enable or disable every member of a group (its enable checkbox)."""
    apply(f"group/{group.name}/enabled", group.set_enabled, bool(enabled))


def group_checkbox(group: Any) -> bool | None:
    """Draw a group's enable checkbox; the new value when it was clicked, else None.

    A mixed group draws unticked with the mixed flag, so a click asks for True.
    """
    state = group.enabled_state()
    mixed = state == "mixed"
    if mixed:
        imgui.push_item_flag(imgui.ItemFlags_.mixed_value, True)
    changed, enabled = imgui.checkbox("##enabled", state == "enabled")
    if mixed:
        imgui.pop_item_flag()
    return enabled if changed else None


def draw_group_tree(panel: Any) -> None:
    """The 'Groups' collapsing section, when the scene has groups."""
    roots = scene.groups.roots()
    if not roots:
        return
    if not imgui.collapsing_header(f"Groups ({len(scene.groups)})###groups",
                                   imgui.TreeNodeFlags_.default_open):
        return
    imgui.push_id("groups")
    for group in roots:
        draw_group(panel, group)
    imgui.pop_id()


def draw_group(panel: Any, group: Any) -> None:
    """One group: checkbox, member count, then its child groups and structures."""
    imgui.push_id(group.name)
    count = group.get_num_descendant_structures()
    if count:
        clicked = group_checkbox(group)
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        panel.checkbox_rects[f"group/{group.name}"] = (lo.x, lo.y, hi.x, hi.y)
        if clicked is not None:
            on_group_enabled(group, clicked)
        imgui.same_line()
    opened = imgui.tree_node(group.name)
    imgui.same_line()
    if count:
        imgui.text_colored(SUBTLE, f"({count})")
    else:
        imgui.text_disabled("(no child structures)")
    if opened:
        for child in group.child_groups():
            draw_group(panel, child)
        for structure in group.child_structures():
            if group.get_show_child_details():
                panel.draw_structure(structure)
                continue
            imgui.push_id(f"{structure.type_name}/{structure.name}")
            changed, on = imgui.checkbox(structure.name, structure.is_enabled())
            if changed:
                panel.on_structure_enabled(structure, on)
            imgui.pop_id()
        imgui.tree_pop()
    imgui.pop_id()
