"""The selection panel: what the last click picked, with its quantities' values there."""

from __future__ import annotations

from imgui_bundle import imgui

from .. import _selection
from .base import Panel


class SelectionPanel(Panel):
    """Shows :func:`sciscope.get_selection`: structure, element, index, world position and
    the value of each quantity of the structure at the picked element."""

    title = "Selection"

    def rows(self) -> list[tuple[str, str]]:
        """What the panel shows, as (label, text) rows; [] without a selection."""
        return _selection.selection_rows()

    def visible(self) -> bool:
        """Drawn only while something is selected."""
        return _selection.get_selection() is not None

    def on_clear(self) -> None:
        _selection.reset_selection()

    def update(self) -> None:
        rows = self.rows()
        if not rows:
            imgui.text_disabled("nothing selected")
            return
        if imgui.begin_table("##selection", 2, imgui.TableFlags_.sizing_stretch_prop):
            for label, text in rows:
                imgui.table_next_row()
                imgui.table_next_column()
                imgui.text_disabled(label)
                imgui.table_next_column()
                imgui.text_wrapped(text)
            imgui.end_table()
        if imgui.button("Clear selection"):
            self.on_clear()
