"""The colormap picker: a combo of colormap names, each with a gradient preview.

The gradient is drawn with imgui's draw list from the same 256-entry table the shaders
sample (:func:`sciscope.core.colormaps.colormap_table`, sRGB-encoded like imgui colors),
so the preview shows what the scene shows.
"""

from __future__ import annotations

from imgui_bundle import imgui

from ..core.colormaps import colormap_table, known_colormaps

PREVIEW_SEGMENTS = 32


def u32(rgba) -> int:
    """An RGBA color (floats in [0, 1]) packed as imgui's draw lists take it."""
    return imgui.color_convert_float4_to_u32(imgui.ImVec4(*(float(c) for c in rgba)))


def gradient_colors(table, segments: int) -> list[int]:
    """The packed colors of a colormap table at ``segments + 1`` evenly spaced stops,
    the low end first: the corners of a gradient drawn in ``segments`` pieces."""
    last = table.shape[0] - 1
    return [u32((*table[round(k * last / segments), :3], 1.0)) for k in range(segments + 1)]


def draw_colormap_bar(name: str, width: float, height: float) -> None:
    """Draw ``name``'s gradient at the cursor as an item of ``width`` x ``height`` pixels."""
    try:
        table = colormap_table(name)
    except (ValueError, TypeError):
        imgui.dummy(imgui.ImVec2(width, height))
        return
    pos = imgui.get_cursor_screen_pos()
    draw = imgui.get_window_draw_list()
    n = PREVIEW_SEGMENTS
    colors = gradient_colors(table, n)
    for i in range(n):
        left, right = colors[i], colors[i + 1]
        x0 = pos.x + width * i / n
        x1 = pos.x + width * (i + 1) / n
        draw.add_rect_filled_multi_color(imgui.ImVec2(x0, pos.y), imgui.ImVec2(x1, pos.y + height),
                                         left, right, right, left)
    imgui.dummy(imgui.ImVec2(width, height))


def colormap_combo(label: str, current: str) -> str | None:
    """A colormap combo with previews; returns the newly picked name, or None."""
    names = known_colormaps()
    if current not in names:
        names = [current, *names]
    height = imgui.get_text_line_height()
    picked = None
    if imgui.begin_combo(label, current, imgui.ComboFlags_.height_large):
        x0, avail = imgui.get_cursor_pos_x(), imgui.get_content_region_avail().x
        bar = max(avail * 0.45, 40.0)
        for name in names:
            selected = name == current
            imgui.push_id(name)
            if imgui.selectable(name, selected)[0] and not selected:
                picked = name
            if selected:
                imgui.set_item_default_focus()
            imgui.same_line(x0 + avail - bar)
            draw_colormap_bar(name, bar, height)
            imgui.pop_id()
        imgui.end_combo()
    # The chosen map's gradient, under the combo, the width of the widgets.
    draw_colormap_bar(picked or current, imgui.calc_item_width(), height * 0.8)
    return picked
