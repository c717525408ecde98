"""The imgui layer: one imgui context, its frames, its input and its pass in the frame graph.

One UI frame is: ``new_frame`` -> the user callback (inside a 'Command UI' window on the
right) -> sciscope's panels -> ``imgui.render``. The frame graph calls :meth:`prepare`
before it reads the scene (so a click applies to the frame it happens in) and
:meth:`encode` as its last pass, into whatever target it draws: the window's surface or a
screenshot. In the window, :meth:`begin_frame` opens the frame before the user callback.
A screenshot taken while the window is open draws the window's last UI frame again (as
polyscope does; the user callback does not run for it); without a window, :meth:`prepare`
runs a whole UI frame itself, user callback included.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

from imgui_bundle import imgui

from ..app import window
from .base import MARGIN, left_width
from .colorbar_overlay import ColorbarOverlay
from .gizmo import draw_gizmos, gizmo_wants_pointer
from .image_windows import ImageWindows
from .input import InputBridge
from .messages import known_titles, popups
from .renderer import ImguiRenderPass
from .selection_panel import SelectionPanel
from .settings import ui_callbacks, ui_options
from .structure_panel import StructurePanel
from .user_window import TITLE, begin_user_window, column_x
from .view_panel import ViewPanel

log = logging.getLogger("sciscope")

FONT_SIZE = 15.0
DEFAULT_WINDOW_POS = 60.0  # where imgui puts a new window that was given no position
PLACING_FRAMES = 3  # frames a new user window is kept at the right edge while it sizes itself
FONT_FILE = Path("fonts") / "Roboto" / "Roboto-Regular.ttf"
#: UI frames a screenshot without a window may run until the window sizes settle
MAX_LAYOUT_FRAMES = 4


def _style_snapshot(style: Any) -> dict[str, Any]:
    """The size fields of an imgui style, copied (ImVec2 fields are references)."""
    values = {}
    for name in dir(style):
        if name.startswith("_") or name.startswith("font_"):
            continue
        value = getattr(style, name)
        if isinstance(value, imgui.ImVec2):
            values[name] = (value.x, value.y)
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            values[name] = value
    return values


def _restore_style(style: Any, snapshot: dict[str, Any]) -> None:
    """Set the size fields of ``style`` back to a :func:`_style_snapshot`."""
    for name, value in snapshot.items():
        setattr(style, name, imgui.ImVec2(*value) if isinstance(value, tuple) else value)


class ImguiLayer:
    """sciscope's UI: panels, user windows, input and the UI pass of the frame graph."""

    def __init__(self, device: Any):
        self.context = imgui.create_context()
        imgui.set_current_context(self.context)
        self.implot_context = self._create_implot_context()
        io = imgui.get_io()
        io.config_error_recovery_enable_assert = False  # a broken callback must not stop us
        io.config_error_recovery_enable_tooltip = False
        self._imgui_sizes = _style_snapshot(imgui.get_style())  # imgui's own defaults
        self._font: Any = None  # sciscope's font, once loaded
        self._style_hook: Any = None
        self._fonts_hook: Any = None
        self._setup_style()
        self._setup_fonts()
        self.messages = popups()
        self.pass_ = ImguiRenderPass(device)
        io.set_ini_filename("")  # no imgui.ini in the user's working directory
        io.backend_flags |= (imgui.BackendFlags_.renderer_has_textures
                             | imgui.BackendFlags_.renderer_has_vtx_offset)
        self.input = InputBridge(self.context)
        self.view_panel = ViewPanel()
        self.structure_panel = StructurePanel()
        self.selection_panel = SelectionPanel()
        self.image_windows = ImageWindows(self.pass_)
        self.colorbars = ColorbarOverlay()
        self.canvas: Any = None
        self.frame_open = False
        self.window_frame = False  # between the window's begin_frame and end_frame
        self.draw_data: Any = None  # valid until the next new_frame
        self._from_window = False
        self._reopen = False
        self._recovery = imgui.internal.ErrorRecoveryState()
        self._user_window_open = False
        self._user_window_empty = False
        self._user_window_top = 0.0
        self._user_window_bottom = 0.0
        #: windows already seen (ours, and the user's once placed)
        self._known_windows = {"Debug##Default", TITLE, ViewPanel.title,
                               StructurePanel.title, *known_titles()}
        self._placing: dict[str, int] = {}
        self._last_time: float | None = None
        self._scale: float | None = None
        self._last_layout: dict[str, tuple] = {}

    # --- setup ------------------------------------------------------------------------------
    @staticmethod
    def _create_implot_context() -> Any:
        try:
            from imgui_bundle import implot
        except ImportError:
            return None
        ctx = implot.create_context()
        implot.set_current_context(ctx)
        return ctx

    def _setup_style(self) -> None:
        """sciscope's style from imgui's defaults, then the user's style hook."""
        style = imgui.get_style()
        _restore_style(style, self._imgui_sizes)
        imgui.style_colors_dark()
        style.window_rounding, style.frame_rounding, style.grab_rounding = 5.0, 3.0, 3.0
        style.window_border_size = 0.0
        bg = style.color_(imgui.Col_.window_bg)
        style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(bg.x, bg.y, bg.z, 0.92))
        style.font_size_base = FONT_SIZE
        self._style_hook = hook = ui_callbacks.style
        if hook is not None:
            try:
                hook()
            except Exception:
                log.exception("sciscope: the configure-imgui-style callback raised")
        self._base_style = _style_snapshot(style)
        self._scale = None  # sizes are scaled again from the new base at the next frame

    def _setup_fonts(self) -> None:
        """sciscope's font, or the fonts of the user's prepare-fonts hook."""
        import imgui_bundle

        io = imgui.get_io()
        self._fonts_hook = hook = ui_callbacks.fonts
        if hook is None:
            if self._font is None:
                font = Path(imgui_bundle.__file__).parent / "assets" / FONT_FILE
                if font.is_file():
                    self._font = io.fonts.add_font_from_file_ttf(str(font), FONT_SIZE)
            if self._font is not None:
                io.font_default = self._font
            return
        before = io.fonts.fonts.size()
        try:
            result = hook(io.fonts)
        except Exception:
            log.exception("sciscope: the prepare-imgui-fonts callback raised")
            return
        font = result[0] if isinstance(result, (tuple, list)) and result else result
        if font is None and io.fonts.fonts.size() > before:
            font = io.fonts.fonts[before]
        if font is None:
            return
        if not isinstance(font, imgui.ImFont):
            log.error("sciscope: the prepare-imgui-fonts callback must return an ImFont, "
                      "a (regular, mono) pair of them or None, not %s", type(font).__name__)
            return
        io.font_default = font

    def _apply_hooks(self) -> None:
        """Run a style or fonts hook set (or cleared) since the last frame."""
        if ui_callbacks.style is not self._style_hook:
            self._setup_style()
        if ui_callbacks.fonts is not self._fonts_hook:
            self._setup_fonts()

    def _apply_scale(self) -> None:
        scale = float(ui_options.ui_scale)
        if scale == self._scale:
            return
        style = imgui.get_style()
        _restore_style(style, self._base_style)
        style.scale_all_sizes(scale)
        style.font_scale_main = scale
        self._scale = scale

    def attach(self, canvas: Any) -> None:
        """Take input from a new window's canvas (the window's UILayer hook)."""
        self.canvas = canvas
        self.input.attach(canvas)

    def _pixel_ratio(self) -> float:
        if self.canvas is not None:
            try:
                return max(float(self.canvas.get_pixel_ratio()), 0.1)
            except Exception:
                return 1.0
        return 1.0

    # --- frames ------------------------------------------------------------------------------
    def _start_frame(self, width: int, height: int) -> None:
        """Open a UI frame for a target of ``width`` x ``height`` physical pixels."""
        imgui.set_current_context(self.context)
        if self.implot_context is not None:
            from imgui_bundle import implot

            implot.set_current_context(self.implot_context)
        if self.frame_open:  # a frame that never got drawn (e.g. the window closed)
            self._close_user_window()
            imgui.end_frame()
        self._apply_hooks()
        self._apply_scale()
        io = imgui.get_io()
        ratio = self._pixel_ratio()
        io.display_size = imgui.ImVec2(max(width / ratio, 1.0), max(height / ratio, 1.0))
        io.display_framebuffer_scale = imgui.ImVec2(ratio, ratio)
        now = time.perf_counter()
        io.delta_time = min(max(now - self._last_time, 1e-4), 1.0) if self._last_time else 1 / 60
        self._last_time = now
        imgui.new_frame()
        self.frame_open = True
        self._open_user_window()

    def _open_user_window(self) -> None:
        """Open the window the user callback's bare imgui calls land in (top right)."""
        self._user_window_open = False
        if window.get_user_callback() is None or not ui_options.open_imgui_window_for_user_callback:
            imgui.internal.error_recovery_store_state(self._recovery)
            return
        flags = 0
        if self._user_window_empty:  # nothing was drawn in it last frame: keep it invisible
            flags |= (imgui.WindowFlags_.no_title_bar | imgui.WindowFlags_.no_background
                      | imgui.WindowFlags_.no_inputs)
        begin_user_window(flags)
        self._user_window_top = imgui.get_cursor_pos_y()
        self._user_window_open = True
        imgui.internal.error_recovery_store_state(self._recovery)

    def _close_user_window(self) -> None:
        # Unwind whatever the callback left open (a Begin without End after an exception).
        imgui.internal.error_recovery_try_to_recover_state(self._recovery)
        if self._user_window_open:
            self._user_window_empty = imgui.get_cursor_pos_y() <= self._user_window_top
            self._user_window_bottom = 0.0 if self._user_window_empty else \
                imgui.get_window_pos().y + imgui.get_window_size().y
            imgui.end()
            self._user_window_open = False

    def _finish_frame(self) -> None:
        """Close the user window, add sciscope's panels and end the frame (draw data ready)."""
        self._close_user_window()
        if ui_options.build_gui:
            draw_gizmos()
        if ui_options.build_gui and ui_options.build_default_gui_panels:
            imgui.internal.error_recovery_store_state(self._recovery)
            try:
                self.build_default_panels()
            except Exception:
                log.exception("sciscope UI panel failed")
                imgui.internal.error_recovery_try_to_recover_state(self._recovery)
        if ui_options.build_gui:
            imgui.internal.error_recovery_store_state(self._recovery)
            try:
                self.image_windows.draw()
            except Exception:
                log.exception("sciscope image windows failed")
                imgui.internal.error_recovery_try_to_recover_state(self._recovery)
            try:
                self.colorbars.draw(self._colorbar_top())
            except Exception:
                log.exception("sciscope on-screen colorbars failed")
        self._place_new_user_windows()
        imgui.internal.error_recovery_store_state(self._recovery)
        try:
            self.messages.draw()
        except Exception:
            self.messages.pending.clear()  # a message that cannot be drawn is dropped
            log.exception("sciscope message popup failed")
            imgui.internal.error_recovery_try_to_recover_state(self._recovery)
        imgui.render()
        self.frame_open = False
        self.draw_data = imgui.get_draw_data()
        self._from_window = self.window_frame

    def _colorbar_top(self) -> float:
        """Automatic colorbars start under the user callback's window when it is shown at
        the top right."""
        if ui_options.user_gui_is_on_right_side and self._user_window_bottom > 0.0:
            return self._user_window_bottom + MARGIN
        return MARGIN

    def _place_new_user_windows(self) -> None:
        """Move the user's new windows that imgui put at its default spot (over the left
        panels) to the user windows' column (the right side by default), stacked under the
        'Command UI' window. A new window gets its size a frame or two late, so it is
        re-aligned for its first frames."""
        try:
            windows = [w for w in imgui.get_current_context().windows if w.active]
        except Exception:
            return
        skip = (imgui.WindowFlags_.child_window | imgui.WindowFlags_.tooltip
                | imgui.WindowFlags_.popup)
        for w in windows:
            if w.name in self._known_windows or w.flags & skip or w.name.startswith("##"):
                continue
            self._known_windows.add(w.name)
            if abs(w.pos.x - DEFAULT_WINDOW_POS) < 0.5 and abs(w.pos.y - DEFAULT_WINDOW_POS) < 0.5:
                self._placing[w.name] = PLACING_FRAMES
        y = self._user_window_bottom + MARGIN
        for w in windows:
            if self._placing.get(w.name, 0) > 0:
                self._placing[w.name] -= 1
                imgui.set_window_pos(w.name, imgui.ImVec2(column_x(w.size.x), y))
                y += w.size.y + MARGIN

    def build_default_panels(self) -> None:
        """The view panel and the structure tree, stacked in the left column."""
        height = imgui.get_io().display_size.y
        width = left_width()
        bottom = self.view_panel.draw_window(MARGIN, MARGIN, width, height * 0.5)
        top = bottom + MARGIN
        if self.selection_panel.visible():
            top = self.selection_panel.draw_window(MARGIN, top, width, height * 0.3) + MARGIN
        self.structure_panel.draw_window(MARGIN, top, width, height - top - MARGIN)

    def _layout_settled(self) -> bool:
        """Whether the windows kept their size this frame (auto-sized windows follow their
        contents one frame late, and a new one stays hidden in its first frame)."""
        try:
            windows = [w for w in imgui.get_current_context().windows if w.active]
        except Exception:
            return True
        hidden = any(w.hidden_frames_cannot_skip_items > 0 for w in windows)
        sizes = {w.name: (w.pos.x, w.pos.y, w.size.x, w.size.y) for w in windows}
        settled = not hidden and sizes == self._last_layout
        self._last_layout = sizes
        return settled

    # --- the window's UILayer hooks --------------------------------------------------------
    def begin_frame(self, width: int, height: int) -> None:
        """Open the window's UI frame before the user callback runs."""
        self.window_frame = True
        self._start_frame(width, height)

    def end_frame(self, target_view: Any, target_format: str, width: int, height: int) -> None:
        """The window's frame is drawn (the UI was its last pass): nothing left to draw."""
        self.window_frame = False

    def wants_pointer(self) -> bool:
        """True while imgui uses the mouse (over a panel, dragging a slider)."""
        imgui.set_current_context(self.context)
        return bool(imgui.get_io().want_capture_mouse) or gizmo_wants_pointer()

    # --- the frame graph's UI pass ----------------------------------------------------------
    def prepare(self, width: int, height: int) -> None:
        """Build the UI of this frame before the scene is drawn."""
        self._reopen = False
        imgui.set_current_context(self.context)
        if self.frame_open:
            # In the window; or a screenshot taken by the user callback, which goes on
            # drawing widgets after it returns: reopen a frame for those (see encode).
            self._reopen = window.in_user_callback()
            self._finish_frame()
        elif self.draw_data is not None and self._from_window and window.is_window_open():
            pass  # a screenshot of what the window shows: its last UI frame, drawn again
        else:
            for _ in range(MAX_LAYOUT_FRAMES):  # no window frame: run one frame here
                self._start_frame(width, height)
                window.run_user_callback()
                self._finish_frame()
                if self._layout_settled():
                    break

    def encode(self, encoder: Any, target: Any, target_format: str, width: int,
               height: int) -> None:
        """Record the UI's draws over ``target`` (the frame graph's last pass)."""
        imgui.set_current_context(self.context)
        self.pass_.encode(encoder, target, target_format, self.draw_data)
        if self._reopen:
            self._reopen = False
            self._start_frame(width, height)
