"""The 'Slice planes' section of the view panel: one row per plane, add and remove.

Every widget writes through the public SlicePlane setters and the public slice plane
functions (``set_active``, ``set_pose``, ``add_slice_plane``, ...), so every value is
validated and there is no second copy of any setting.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from imgui_bundle import imgui

from .. import _slice_planes
from ..core.scene import scene
from .widgets import apply, combo

#: the normal combo's choices: the six axis directions, then 'custom'
AXIS_NORMALS = {
    "+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0),
    "+z": (0.0, 0.0, 1.0), "-z": (0.0, 0.0, -1.0),
}
CUSTOM = "custom"
NORMAL_CHOICES = (*AXIS_NORMALS, CUSTOM)


def normal_label(normal: np.ndarray) -> str:
    """The combo label of a normal: an axis direction, or 'custom'."""
    for label, axis in AXIS_NORMALS.items():
        if np.allclose(normal, axis, atol=1e-6):
            return label
    return CUSTOM


class SlicePlanePanel:
    """Draws the slice planes' rows into the current imgui window (``update()``)."""

    # --- handlers (what the widgets call; public setters only) ------------------------
    def on_add(self) -> Any:
        """Add a plane through the origin, normal +x (``add_slice_plane``)."""
        return _slice_planes.add_slice_plane()

    def on_remove(self, plane: Any) -> None:
        _slice_planes.remove_slice_plane(plane.get_name())

    def on_set_active(self, plane: Any, value: bool) -> None:
        apply(f"slice/{plane.get_name()}/active", plane.set_active, value)

    def on_set_draw_plane(self, plane: Any, value: bool) -> None:
        apply(f"slice/{plane.get_name()}/plane", plane.set_draw_plane, value)

    def on_set_draw_widget(self, plane: Any, value: bool) -> None:
        apply(f"slice/{plane.get_name()}/widget", plane.set_draw_widget, value)

    def on_set_normal(self, plane: Any, choice: str) -> None:
        """Point the normal along an axis direction; the plane keeps its center.
        'custom' keeps the current normal (it is set from code or the widget)."""
        if choice not in AXIS_NORMALS:
            return
        apply(f"slice/{plane.get_name()}/normal", plane.set_pose, plane.get_center(),
              np.array(AXIS_NORMALS[choice]))

    def on_set_offset(self, plane: Any, value: float) -> None:
        """Move the plane along its normal so that ``center . normal == value``."""
        normal = plane.get_normal()
        center = plane.get_center() + (float(value) - plane.offset()) * normal
        apply(f"slice/{plane.get_name()}/offset", plane.set_pose, center, normal)

    @staticmethod
    def offset_range(plane: Any) -> tuple[float, float]:
        """Slider range: the scene's bounding box projected on the normal, plus a margin."""
        low, high, ls = scene.extents()
        corners = np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1])
                            for z in (low[2], high[2])], float)
        proj = corners @ plane.get_normal()
        lo, hi = float(proj.min()), float(proj.max())
        margin = 0.1 * max(float(ls), 1e-6)
        off = plane.offset()
        return min(lo - margin, off), max(hi + margin, off)

    # --- drawing ---------------------------------------------------------------------------
    def update(self) -> None:
        planes = _slice_planes.get_all_slice_planes()
        for i, plane in enumerate(planes):
            imgui.push_id(f"slice plane {i}")
            try:
                self._row(plane)
            finally:
                imgui.pop_id()
        if imgui.button("Add plane"):
            self.on_add()

    def _row(self, plane: Any) -> None:
        imgui.separator()
        imgui.text(plane.get_name())
        imgui.same_line()
        if imgui.small_button("remove"):
            self.on_remove(plane)
            return
        changed, value = imgui.checkbox("active", plane.get_active())
        if changed:
            self.on_set_active(plane, value)
        imgui.same_line()
        changed, value = imgui.checkbox("draw plane", plane.get_draw_plane())
        if changed:
            self.on_set_draw_plane(plane, value)
        imgui.same_line()
        changed, value = imgui.checkbox("draw widget", plane.get_draw_widget())
        if changed:
            self.on_set_draw_widget(plane, value)
        picked = combo("normal", normal_label(plane.get_normal()), NORMAL_CHOICES)
        if picked:
            self.on_set_normal(plane, picked)
        lo, hi = self.offset_range(plane)
        changed, value = imgui.slider_float("offset", float(plane.offset()), lo, hi, "%.3f")
        if changed:
            self.on_set_offset(plane, value)
