"""The panel base class: a piece of UI whose ``update()`` draws its contents every frame.

As in fastplotlib's ``ui`` classes, ``update()`` only draws widgets into the current imgui
window, so a custom layout can call it inside its own window; ``draw_window()`` puts the
panel in its own window at a given place on the screen.
"""

from __future__ import annotations

from imgui_bundle import imgui

from .settings import get_ui_scale

MARGIN = 10.0  # pixels between the screen edge and the panels, and between panels
LEFT_WIDTH = 300.0  # width of the left column at UI scale 1


def left_width() -> float:
    """Width of the left panel column in pixels at the current UI scale."""
    return LEFT_WIDTH * get_ui_scale()


class Panel:
    """Base class of the UI panels; subclasses set ``title`` and implement ``update()``."""

    title = "panel"
    flags = imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.always_auto_resize

    def update(self) -> None:
        """Draw this panel's widgets into the current imgui window."""
        raise NotImplementedError

    def draw_window(self, x: float, y: float, width: float, max_height: float) -> float:
        """Draw the panel as a window with its top-left corner at (x, y), ``width`` wide.

        Returns the y coordinate of the window's bottom edge (``y`` when collapsed away).
        """
        imgui.set_next_window_pos(imgui.ImVec2(x, y), imgui.Cond_.always)
        imgui.set_next_window_size_constraints(imgui.ImVec2(width, 0.0),
                                               imgui.ImVec2(width, max(max_height, 50.0)))
        expanded, _ = imgui.begin(self.title, None, self.flags)
        try:
            if expanded:
                imgui.push_item_width(imgui.get_content_region_avail().x * 0.55)
                try:
                    self.update()
                finally:
                    imgui.pop_item_width()
            bottom = imgui.get_window_pos().y + imgui.get_window_size().y
        finally:
            imgui.end()
        return bottom
