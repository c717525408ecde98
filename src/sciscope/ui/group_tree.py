"""The groups section of the structure panel: each group with its enable checkbox, its
child groups and its structures (with their options unless the group hides child details).
"""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

from ..core.scene import scene
from .widgets import apply

SUBTLE = imgui.ImVec4(0.65, 0.65, 0.7, 1.0)


def on_group_enabled(group: Any, enabled: bool) -> None:
    """Show or hide a group (its enable checkbox)."""
    apply(f"group/{group.name}/enabled", group.set_enabled, bool(enabled))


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
    changed, enabled = imgui.checkbox("##enabled", group.get_enabled())
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    panel.checkbox_rects[f"group/{group.name}"] = (lo.x, lo.y, hi.x, hi.y)
    if changed:
        on_group_enabled(group, enabled)
    imgui.same_line()
    opened = imgui.tree_node(group.name)
    imgui.same_line()
    imgui.text_colored(SUBTLE, f"({group.get_num_descendant_structures()})")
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
