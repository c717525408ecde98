"""The view panel: reset view and screenshot buttons, camera and appearance settings.

Reads the scene's options and camera, and writes only through sciscope's public
functions (``set_up_dir``, ``set_ground_plane_mode``, ...), so every value is validated
and there is no second copy of any setting.
"""

from __future__ import annotations

import logging
from typing import get_args

from imgui_bundle import imgui

from .. import _appearance, _output, _view
from ..core import navigation
from ..core.scene import scene
from ..core.typing import FrontDir, ProjectionMode, UpDir
from .base import Panel
from .slice_plane_panel import SlicePlanePanel
from .widgets import apply, combo, draw_color

log = logging.getLogger("sciscope")


class ViewPanel(Panel):
    """Camera and appearance settings of the whole scene (polyscope's left-top window)."""

    title = "sciscope"

    def __init__(self) -> None:
        self._to_open: set[str] = set()
        self.slice_plane_panel = SlicePlanePanel()

    def expand(self, section: str) -> None:
        """Open a section ('View' or 'Appearance') next frame; they start collapsed."""
        self._to_open.add(section)

    def _section(self, name: str) -> bool:
        if name in self._to_open:
            self._to_open.discard(name)
            imgui.set_next_item_open(True, imgui.Cond_.always)
        return imgui.collapsing_header(name)

    # --- handlers (what the widgets call; public setters only) ------------------------
    def on_reset_view(self) -> None:
        """Frame the scene in the home view."""
        _view.reset_camera_to_home_view()

    def on_screenshot(self) -> str | None:
        """Save a numbered screenshot in the working directory, as polyscope's button does."""
        try:
            path = _output.screenshot()
        except (OSError, ValueError, RuntimeError) as exc:
            log.warning("sciscope UI: screenshot failed: %s", exc)
            return None
        log.info("sciscope: wrote %s", path)
        return path

    # --- drawing ---------------------------------------------------------------------------
    def update(self) -> None:
        """Draw the buttons and the 'View' and 'Appearance' sections."""
        if imgui.button("Reset View"):
            self.on_reset_view()
        imgui.same_line()
        if imgui.button("Screenshot"):
            self.on_screenshot()
        imgui.set_item_tooltip("save screenshot_NNNNNN.png in the working directory")
        n = len(scene.registry)
        imgui.text_disabled(f"{n} structure{'s' if n != 1 else ''}, "
                            f"length scale {scene.length_scale:.3g}")
        if self._section("View"):
            self._camera()
        if self._section("Appearance"):
            self._appearance()
        if self._section("Slice planes"):
            self.slice_plane_panel.update()

    def _camera(self) -> None:
        cam = scene.camera
        picked = combo("navigation", navigation.get_navigation_style(),
                       navigation.NAVIGATION_STYLES)
        if picked:
            apply("view/navigation", navigation.set_navigation_style, picked)
        picked = combo("projection", cam.projection_mode, get_args(ProjectionMode))
        if picked:
            apply("view/projection", _view.set_view_projection_mode, picked)
        picked = combo("up direction", cam.up_dir, get_args(UpDir))
        if picked:
            apply("view/up", _view.set_up_dir, picked)
        picked = combo("front direction", cam.front_dir, get_args(FrontDir))
        if picked:
            apply("view/front", _view.set_front_dir, picked)
        changed, fov = imgui.slider_float("vertical fov", float(cam.fov_deg), 5.0, 150.0,
                                          "%.1f deg")
        if changed:
            apply("view/fov", _view.set_vertical_fov_degrees, fov)

    def _appearance(self) -> None:
        opts = scene.options
        bg = opts.background_color
        draw_color("background", bg[:3],
                   lambda c: apply("view/bg", _appearance.set_background_color, (*c, bg[3])))
        picked = combo("ground plane", opts.ground_plane_mode, _appearance.GROUND_MODES)
        if picked:
            apply("view/ground", _appearance.set_ground_plane_mode, picked)
        if opts.ground_plane_mode == "shadow_only":
            changed, d = imgui.slider_float("shadow darkness", float(opts.shadow_darkness),
                                            0.0, 1.0, "%.2f")
            if changed:
                apply("view/shadow", _appearance.set_shadow_darkness, d)
            changed, b = imgui.slider_int("shadow blur", int(opts.shadow_blur_iters), 0, 16)
            if changed:
                apply("view/blur", _appearance.set_shadow_blur_iters, b)
        picked = combo("transparency", opts.transparency_mode, _appearance.TRANSPARENCY_MODES)
        if picked:
            apply("view/transparency", _appearance.set_transparency_mode, picked)
        if opts.transparency_mode == "pretty":
            changed, n = imgui.slider_int("peel passes", int(opts.transparency_render_passes),
                                          1, 32)
            if changed:
                apply("view/passes", _appearance.set_transparency_render_passes, n)
        changed, e = imgui.slider_float("exposure", float(opts.exposure), 0.05, 8.0, "%.2f",
                                        imgui.SliderFlags_.logarithmic)
        if changed:
            apply("view/exposure", _appearance.set_exposure, e)
        changed, w = imgui.slider_float("white level", float(opts.white_level), 0.05, 8.0,
                                        "%.2f", imgui.SliderFlags_.logarithmic)
        if changed:
            apply("view/white", _appearance.set_white_level, w)
        changed, on = imgui.checkbox("SSAO", bool(opts.ssao_enabled))
        if changed:
            apply("view/ssao", _appearance.set_SSAO_enabled, on)
        imgui.set_item_tooltip("screen-space ambient occlusion")
        if opts.ssao_enabled:
            changed, r = imgui.slider_float("SSAO radius", float(opts.ssao_radius), 0.005, 0.5,
                                            "%.3f", imgui.SliderFlags_.logarithmic)
            if changed:
                apply("view/ssao_radius", _appearance.set_SSAO_radius, r)
            changed, st = imgui.slider_float("SSAO strength", float(opts.ssao_strength), 0.0,
                                             4.0, "%.2f")
            if changed:
                apply("view/ssao_strength", _appearance.set_SSAO_strength, st)
            changed, k = imgui.slider_int("SSAO samples", int(opts.ssao_sample_count), 1, 64)
            if changed:
                apply("view/ssao_samples", _appearance.set_SSAO_sample_count, k)
        changed, n = imgui.slider_int("SSAA", int(opts.ssaa_factor), 1, 4)
        if changed:
            apply("view/ssaa", _appearance.set_SSAA_factor, n)
        imgui.set_item_tooltip("supersampling: render n x n pixels per output pixel")
