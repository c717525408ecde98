"""rendercanvas input events -> Dear ImGui's io queue.

The handlers run before the window's camera handlers (``order=-99``) and stop an event
from reaching them when imgui wants the mouse or keyboard, so dragging a slider does not
orbit the camera.
"""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

_KEYS = {
    "ArrowDown": "down_arrow", "ArrowUp": "up_arrow", "ArrowLeft": "left_arrow",
    "ArrowRight": "right_arrow", "Backspace": "backspace", "Delete": "delete",
    "End": "end", "Enter": "enter", "Escape": "escape", "Home": "home", "Insert": "insert",
    "PageDown": "page_down", "PageUp": "page_up", "Tab": "tab", " ": "space",
    "Control": "left_ctrl", "Shift": "left_shift", "Alt": "left_alt", "Meta": "left_super",
}
#: printable characters with a key of their own on a US keyboard (letters and digits aside)
_CHAR_KEYS = {
    " ": "space", "'": "apostrophe", ",": "comma", "-": "minus", ".": "period",
    "/": "slash", ";": "semicolon", "=": "equal", "[": "left_bracket", "\\": "backslash",
    "]": "right_bracket", "`": "grave_accent",
}
_MODS = {"Control": "mod_ctrl", "Shift": "mod_shift", "Alt": "mod_alt", "Meta": "mod_super"}
#: rendercanvas buttons (1 left, 2 right, 3 middle) -> imgui's (0, 1, 2)
_BUTTONS = {1: 0, 2: 1, 3: 2}
_FAR_AWAY = -3.4e38  # imgui's "no mouse" position (-FLT_MAX)


def imgui_key(name: str) -> Any:
    """The ``imgui.Key`` for a rendercanvas key name, or None when imgui has no such key."""
    attr = _KEYS.get(name)
    if attr is None and len(name) == 1:
        attr = _char_key_attr(name)
    if attr is None and len(name) in (2, 3) and name[0] == "F" and name[1:].isdigit():
        attr = name.lower()
    return getattr(imgui.Key, attr, None) if attr else None


def _char_key_attr(ch: str) -> str | None:
    low = ch.lower()
    if "a" <= low <= "z":
        return low
    if "0" <= ch <= "9":
        return f"_{ch}"
    return _CHAR_KEYS.get(ch)


def get_key_code(k: str) -> Any:
    """``sciscope.get_key_code``'s work (see there): the ``imgui.Key`` typing ``k``."""
    if not isinstance(k, str):
        raise TypeError(f"'k' must be a one-character string, got {type(k).__name__}")
    if len(k) != 1:
        raise ValueError(f"'k' must be a single character, got {k!r}")
    attr = _char_key_attr(k)
    if attr is None:
        raise ValueError(f"'k': no key types {k!r} without shift; pass the key's unshifted "
                         "character (like '2' for '@') or use an imgui.Key member")
    return getattr(imgui.Key, attr)


class InputBridge:
    """Feeds one canvas' events into the io of one imgui context."""

    def __init__(self, context: Any):
        self.context = context

    def attach(self, canvas: Any) -> None:
        """Register the handlers on a rendercanvas canvas."""
        add = canvas.add_event_handler
        add(self.on_pointer_move, "pointer_move", order=-99)
        add(self.on_pointer_button, "pointer_down", "pointer_up", order=-99)
        add(self.on_pointer_leave, "pointer_leave", order=-99)
        add(self.on_wheel, "wheel", order=-99)
        add(self.on_key, "key_down", "key_up", order=-99)
        add(self.on_char, "char", order=-99)

    def _io(self) -> Any:
        imgui.set_current_context(self.context)
        return imgui.get_io()

    def on_pointer_move(self, event: dict) -> None:
        """Move imgui's mouse."""
        io = self._io()
        io.add_mouse_pos_event(float(event["x"]), float(event["y"]))
        if io.want_capture_mouse:
            event["stop_propagation"] = True

    def on_pointer_button(self, event: dict) -> None:
        """Press or release one of imgui's mouse buttons."""
        io = self._io()
        io.add_mouse_pos_event(float(event["x"]), float(event["y"]))
        button = _BUTTONS.get(int(event.get("button", 0)))
        if button is not None:
            io.add_mouse_button_event(button, event["event_type"] == "pointer_down")
        if io.want_capture_mouse:
            event["stop_propagation"] = True

    def on_pointer_leave(self, event: dict) -> None:
        """The pointer left the canvas: imgui's mouse is nowhere."""
        self._io().add_mouse_pos_event(_FAR_AWAY, _FAR_AWAY)

    def on_wheel(self, event: dict) -> None:
        """Scroll imgui (one rendercanvas notch is one imgui step)."""
        io = self._io()
        # rendercanvas: one notch is 100 and positive dy scrolls down; imgui: +1 is up.
        io.add_mouse_wheel_event(-float(event.get("dx", 0.0)) / 100.0,
                                 -float(event.get("dy", 0.0)) / 100.0)
        if io.want_capture_mouse:
            event["stop_propagation"] = True

    def on_key(self, event: dict) -> None:
        """Press or release a key, with the modifier keys' state."""
        io = self._io()
        down = event["event_type"] == "key_down"
        mods = set(event.get("modifiers") or ())
        for name, attr in _MODS.items():
            held = down if event.get("key") == name else name in mods
            io.add_key_event(getattr(imgui.Key, attr), held)
        key = imgui_key(str(event.get("key", "")))
        if key is not None:
            io.add_key_event(key, down)
        if io.want_capture_keyboard:
            event["stop_propagation"] = True

    def on_char(self, event: dict) -> None:
        """Type text into imgui's focused text field."""
        io = self._io()
        # The key differs between rendercanvas backends.
        text = event.get("data") or event.get("char_str") or ""
        if text:
            io.add_input_characters_utf8(text)
        if io.want_text_input:
            event["stop_propagation"] = True
