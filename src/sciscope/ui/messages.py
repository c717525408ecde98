"""Warnings and errors logged by sciscope while a window is open, shown in a popup there.

A filter on the 'sciscope' logger queues each WARNING-or-worse record (while a window is
open and ``set_display_message_popups`` is on); the UI shows the oldest in a window in
the middle of the screen until its OK button is pressed. A filter, not a handler: the log
output stays as it was (a handler would replace Python's last-resort stderr output).
"""

from __future__ import annotations

import collections
import logging
from typing import Any

from imgui_bundle import imgui

from ..app import window
from .base import MARGIN
from .settings import get_ui_scale, ui_options

MAX_PENDING = 20  # older messages are dropped beyond this many
WIDTH = 380.0  # at UI scale 1
TITLES = {"Warning": "Warning##sciscope message", "Error": "Error##sciscope message"}


class MessagePopups(logging.Filter):
    """The queue of messages to show, fed by the 'sciscope' logger."""

    def __init__(self) -> None:
        super().__init__()
        self.pending: collections.deque[tuple[str, str]] = collections.deque(
            maxlen=MAX_PENDING)
        self.ok_rect: tuple[float, float, float, float] | None = None  # last frame's

    def filter(self, record: logging.LogRecord) -> bool:
        """Queue ``record`` if it is to pop up; always let it through to the log."""
        if record.levelno >= logging.WARNING and ui_options.display_message_popups \
                and window.is_window_open():
            self._queue(record)
        return True

    def _queue(self, record: logging.LogRecord) -> None:
        try:
            text = record.getMessage()
        except Exception:
            text = str(record.msg)
        level = "Error" if record.levelno >= logging.ERROR else "Warning"
        if not self.pending or self.pending[-1] != (level, text):  # no repeats
            self.pending.append((level, text))
        window._request_draw_if_open()

    def draw(self) -> None:
        """The oldest message's window, in the current imgui frame."""
        self.ok_rect = None
        if not ui_options.display_message_popups:
            self.pending.clear()
            return
        if not self.pending:
            return
        level, text = self.pending[0]
        size = imgui.get_io().display_size
        width = min(WIDTH * get_ui_scale(), max(size.x - 2 * MARGIN, 50.0))
        imgui.set_next_window_pos(imgui.ImVec2(size.x / 2, size.y / 2), imgui.Cond_.always,
                                  imgui.ImVec2(0.5, 0.5))
        imgui.set_next_window_size(imgui.ImVec2(width, 0.0), imgui.Cond_.always)
        flags = (imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_collapse
                 | imgui.WindowFlags_.no_resize)
        imgui.set_next_window_focus()
        imgui.begin(TITLES[level], None, flags)
        try:
            imgui.text_wrapped(text)
            if len(self.pending) > 1:
                imgui.text_disabled(f"({len(self.pending) - 1} more)")
            if imgui.button("OK"):
                self.pending.popleft()
                window._request_draw_if_open()
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.ok_rect = (lo.x, lo.y, hi.x, hi.y)
        finally:
            imgui.end()


_popups: MessagePopups | None = None


def popups() -> MessagePopups:
    """The message queue, its filter installed on the 'sciscope' logger on first use."""
    global _popups
    if _popups is None:
        _popups = MessagePopups()
        logging.getLogger("sciscope").addFilter(_popups)
    return _popups


def known_titles() -> Any:
    return TITLES.values()
