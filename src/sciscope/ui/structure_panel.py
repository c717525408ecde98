"""The structure tree: structures by type, each with its enable checkbox, options and quantities.

Every structure and quantity draws the same way, from its options dataclass
(:func:`sciscope.ui.widgets.draw_options`): a new structure type or quantity kind needs
no code here.
"""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

from ..core.scene import scene
from .base import Panel
from .group_tree import draw_group_tree
from .widgets import apply, draw_options

SUBTLE = imgui.ImVec4(0.65, 0.65, 0.7, 1.0)
#: runs of at least this many closed structure rows are clipped to the rows the window
#: shows (1,000 clouds drawn row by row cost ~6 ms of every UI frame)
CLIP_MIN_ROWS = 32


def structures_by_type() -> dict[str, list[Any]]:
    """Registered structures grouped by type name, in registration order."""
    return scene.registry.by_type()


class StructurePanel(Panel):
    """Polyscope's 'Structures' window: one collapsing section per structure type."""

    title = "Structures"

    def __init__(self) -> None:
        #: screen rectangle (x0, y0, x1, y1) of each enable checkbox drawn in the last frame,
        #: by "type/name" (lets tests and tools click a structure's checkbox)
        self.checkbox_rects: dict[str, tuple[float, float, float, float]] = {}
        self._to_open: set[int] = set()
        #: ids of the structures whose tree node was open when last drawn
        self._open: set[int] = set()

    def expand(self, item: Any) -> None:
        """Open the tree node of a structure or quantity (and its structure) next frame."""
        self._to_open.add(id(item))
        owner = getattr(item, "structure", None)
        if owner is not None:
            self._to_open.add(id(owner))

    def _open_if_asked(self, item: Any) -> None:
        if id(item) in self._to_open:
            self._to_open.discard(id(item))
            imgui.set_next_item_open(True, imgui.Cond_.always)

    # --- handlers (what the widgets call; public setters only) ------------------------
    def on_structure_enabled(self, structure: Any, enabled: bool) -> None:
        """Show or hide a structure (its enable checkbox)."""
        apply(f"{id(structure)}/enabled", structure.set_enabled, bool(enabled))

    def on_quantity_enabled(self, quantity: Any, enabled: bool) -> None:
        """Show or hide a quantity (its enable checkbox)."""
        apply(f"{id(quantity)}/enabled", quantity.set_enabled, bool(enabled))

    def on_all_enabled(self, structures: list[Any], enabled: bool) -> None:
        """Show or hide every structure of one type."""
        for structure in structures:
            self.on_structure_enabled(structure, enabled)

    # --- drawing ---------------------------------------------------------------------------
    def update(self) -> None:
        """Draw every structure type of the scene."""
        self.checkbox_rects = {}
        groups = structures_by_type()
        if not groups:
            imgui.text_disabled("no structures registered")
            return
        draw_group_tree(self)
        hiding = scene.groups.hide_any()
        for type_name, structures in groups.items():
            if hiding:
                structures = [s for s in structures if not scene.groups.hidden_from_lists(s)]
            if not structures:
                continue
            header = f"{type_name} ({len(structures)})###{type_name}"
            if not imgui.collapsing_header(header, imgui.TreeNodeFlags_.default_open):
                continue
            imgui.push_id(type_name)
            if len(structures) > 1:
                if imgui.small_button("enable all"):
                    self.on_all_enabled(structures, True)
                imgui.same_line()
                if imgui.small_button("disable all"):
                    self.on_all_enabled(structures, False)
            self._draw_rows(structures)
            imgui.pop_id()

    def _draw_rows(self, structures: list[Any]) -> None:
        """Each structure's row; long runs of closed rows are drawn only where the window
        shows them (the clipper steps over the rest at the rows' height)."""
        closed: list[Any] = []
        for structure in structures:
            if id(structure) in self._open or id(structure) in self._to_open:
                self._draw_closed(closed)
                closed = []
                self.draw_structure(structure)
            else:
                closed.append(structure)
        self._draw_closed(closed)

    def _draw_closed(self, rows: list[Any]) -> None:
        if len(rows) < CLIP_MIN_ROWS:
            for structure in rows:
                self.draw_structure(structure)
            return
        clipper = imgui.ListClipper()
        clipper.begin(len(rows))  # the first row drawn gives the height
        while clipper.step():
            for i in range(clipper.display_start, clipper.display_end):
                self.draw_structure(rows[i])
        clipper.end()

    def draw_structure(self, structure: Any) -> None:
        """One structure: enable checkbox and tree node with options and quantities."""
        imgui.push_id(structure.name)
        changed, enabled = imgui.checkbox("##enabled", structure.is_enabled())
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.checkbox_rects[f"{structure.type_name}/{structure.name}"] = (lo.x, lo.y, hi.x, hi.y)
        if changed:
            self.on_structure_enabled(structure, enabled)
        imgui.same_line()
        self._open_if_asked(structure)
        if imgui.tree_node(structure.name):
            self._open.add(id(structure))
            draw_options(structure)
            quantities = list(structure.quantities.values())
            if quantities:
                imgui.separator_text("quantities")
            for quantity in quantities:
                self.draw_quantity(quantity)
            imgui.tree_pop()
        else:
            self._open.discard(id(structure))
        imgui.pop_id()

    def draw_quantity(self, quantity: Any) -> None:
        """One quantity: enable checkbox and tree node with its options."""
        imgui.push_id(quantity.name)
        changed, enabled = imgui.checkbox("##enabled", quantity.is_enabled())
        if changed:
            self.on_quantity_enabled(quantity, enabled)
        imgui.same_line()
        self._open_if_asked(quantity)
        opened = imgui.tree_node(quantity.name)
        imgui.same_line()
        imgui.text_colored(SUBTLE, f"{quantity.kind} on {quantity.defined_on}")
        if opened:
            draw_options(quantity)
            data_range = getattr(quantity, "data_range", None)
            set_vminmax = getattr(quantity, "set_vminmax", None)
            if callable(data_range) and callable(set_vminmax) and imgui.small_button("reset range"):
                apply(f"{id(quantity)}/vminmax", set_vminmax, data_range())
            imgui.tree_pop()
        imgui.pop_id()
