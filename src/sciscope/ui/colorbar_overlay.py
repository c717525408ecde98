"""On-screen colorbars: a scalar quantity's colormap and range drawn over the scene.

Every shown scalar quantity (enabled, on a visible structure or floating) whose
``onscreen_colorbar_enabled`` is on gets a vertical bar: its name, the colormap gradient
(the range's top value at the top), a border and five value labels. The bars go on
imgui's background draw list, under the UI windows and over the scene, so they are part
of the UI: screenshots show them only with ``include_UI=True``. A bar at the automatic
location (-1, -1) is placed at the top right, left of the previous automatic bar.
"""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

from ..core.colormaps import colormap_table
from ..core.scene import scene
from ..quantities.image import floating_images
from ..quantities.scalar import ScalarQuantity
from .base import MARGIN
from .colormap import gradient_colors, u32
from .settings import get_ui_scale

BAR_WIDTH = 24.0  # the gradient's width at UI scale 1
BAR_HEIGHT = 240.0  # the gradient's height at UI scale 1
PAD = 8.0  # around the bar, inside its background
TICK = 5.0  # length of a tick mark
TICKS = 5
SEGMENTS = 64  # gradient pieces
BACKGROUND = (1.0, 1.0, 1.0, 0.7)
INK = (0.0, 0.0, 0.0, 1.0)


def colorbar_quantities() -> list[ScalarQuantity]:
    """The shown scalar quantities whose on-screen colorbar is on, floating ones first."""
    hosts = [floating_images, *scene.visible_quantity_hosts()]
    return [q for host in hosts for q in host.quantities.values()
            if isinstance(q, ScalarQuantity) and q.is_enabled()
            and q.options.onscreen_colorbar_enabled]


def tick_labels(q: ScalarQuantity) -> list[str]:
    """The value labels from the top of the bar (the range's high end) down."""
    lo, hi = q.options.vminmax
    return [f"{hi - (hi - lo) * i / (TICKS - 1):.4g}" for i in range(TICKS)]


class ColorbarOverlay:
    """Draws the colorbars inside an open UI frame; ``rects`` holds where they went."""

    def __init__(self) -> None:
        #: id(quantity) -> (x0, y0, x1, y1) of the gradient drawn this frame, in UI units
        self.rects: dict[int, tuple[float, float, float, float]] = {}

    def draw(self, top: float = MARGIN) -> None:
        """Draw every colorbar; automatic ones from the top right corner, ``top`` down."""
        self.rects = {}
        shown = colorbar_quantities()
        if not shown:
            return
        draw = imgui.get_background_draw_list()
        right = imgui.get_io().display_size.x - MARGIN
        for q in shown:
            labels = tick_labels(q)
            width, height = self._size(q, labels)
            x, y = q.options.onscreen_colorbar_location
            if (x, y) == (-1.0, -1.0):
                x, y = right - width, top
                right = x - MARGIN
            self._draw_one(draw, q, labels, x, y, width, height)

    @staticmethod
    def _size(q: ScalarQuantity, labels: list[str]) -> tuple[float, float]:
        s = get_ui_scale()
        labels = max(imgui.calc_text_size(t).x for t in labels)
        name = imgui.calc_text_size(q.name).x
        line = imgui.get_text_line_height()
        width = max((BAR_WIDTH + 2 * TICK) * s + labels, name) + 2 * PAD * s
        height = BAR_HEIGHT * s + line + 2 * PAD * s + line * 0.5
        return width, height

    def _draw_one(self, draw: Any, q: ScalarQuantity, labels: list[str], x: float, y: float,
                  width: float, height: float) -> None:
        s = get_ui_scale()
        pad, line = PAD * s, imgui.get_text_line_height()
        draw.add_rect_filled(imgui.ImVec2(x, y), imgui.ImVec2(x + width, y + height),
                             u32(BACKGROUND), 4.0 * s)
        ink = u32(INK)
        draw.add_text(imgui.ImVec2(x + pad, y + pad * 0.5), ink, q.name)
        x0, y0 = x + pad, y + pad * 0.5 + line + line * 0.5
        x1, y1 = x0 + BAR_WIDTH * s, y0 + BAR_HEIGHT * s
        colors = gradient_colors(colormap_table(q.options.cmap), SEGMENTS)
        for i in range(SEGMENTS):  # top segment first: high values at the top
            top_c, bottom_c = colors[SEGMENTS - i], colors[SEGMENTS - i - 1]
            ya, yb = y0 + (y1 - y0) * i / SEGMENTS, y0 + (y1 - y0) * (i + 1) / SEGMENTS
            draw.add_rect_filled_multi_color(imgui.ImVec2(x0, ya), imgui.ImVec2(x1, yb),
                                             top_c, top_c, bottom_c, bottom_c)
        draw.add_rect(imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1), ink, 0.0, 1.5 * s)
        for i, label in enumerate(labels):
            ty = y0 + (y1 - y0) * i / (TICKS - 1)
            draw.add_line(imgui.ImVec2(x1, ty), imgui.ImVec2(x1 + TICK * s, ty), ink, 1.5 * s)
            draw.add_text(imgui.ImVec2(x1 + 2 * TICK * s, ty - line * 0.5), ink, label)
        self.rects[id(q)] = (x0, y0, x1, y1)
