"""Window behaviour options on a virtual X display: size lock, focus, hiding after show,
frame_tick pacing, mouse interaction, dropped files, key codes and message popups."""

from __future__ import annotations

import textwrap

import pytest

from .test_window import _run_window_script, xvfb_display  # noqa: F401  (fixture)

pytestmark = pytest.mark.render

BEHAVIOUR_SCRIPT = textwrap.dedent(
    """
    import ctypes
    import json
    import logging
    import glfw
    import numpy as np
    import sciscope as ps
    from sciscope import app
    from sciscope.app import native
    from sciscope.app.state import _state
    from sciscope.core.scene import scene

    out = {}
    ps.set_window_size(320, 240)
    ps.set_build_gui(False)  # no panels: the mouse would be the camera's
    ps.register_point_cloud("pc", np.random.default_rng(1).normal(size=(200, 3)))

    # Size lock, applied at once to the open window and to a new one.
    ps.set_window_resizable(False)
    app.show(forFrames=2)
    win = _state.window
    handle = native.glfw_handle(win)
    out["glfw"] = handle is not None
    out["resizable_off"] = bool(glfw.get_window_attrib(handle, glfw.RESIZABLE))
    out["hidden_after_show"] = not native.is_visible(win)
    ps.set_window_resizable(True)
    out["resizable_on"] = bool(glfw.get_window_attrib(handle, glfw.RESIZABLE))

    # frame_tick shows the window again; with the option off, show() leaves it visible.
    app.frame_tick()
    out["visible_after_tick"] = native.is_visible(win)
    out["focused_without_option"] = bool(glfw.get_window_attrib(handle, glfw.FOCUSED))
    ps.set_give_focus_on_show(True)
    ps.set_hide_window_after_show(False)
    app.show(forFrames=1)
    out["visible_after_show_kept"] = native.is_visible(win)
    out["focused_with_option"] = bool(glfw.get_window_attrib(handle, glfw.FOCUSED))
    img = app.read_window_pixels()
    out["readback"] = img is not None

    # frame_tick pacing at one frame every 1000 s (a frame was drawn just now).
    count = {"n": 0}
    ps.set_user_callback(lambda: count.__setitem__("n", count["n"] + 1))
    ps.set_max_fps(0.001)
    out["default_mode"] = ps.get_frame_tick_limit_fps_mode()
    for _ in range(3):
        app.frame_tick()
    out["ignore_calls"] = count["n"]
    ps.set_frame_tick_limit_fps_mode("skip_frames_to_hit_target")
    count["n"] = 0
    eye = scene.camera.position.copy()
    canvas = win.canvas
    canvas.submit_event({"event_type": "wheel", "dx": 0.0, "dy": -100.0, "x": 10.0,
                         "y": 10.0, "buttons": (), "modifiers": ()})
    for _ in range(4):
        app.frame_tick()
    out["skip_calls"] = count["n"]
    out["skip_took_input"] = float(np.linalg.norm(scene.camera.position - eye))
    ps.set_max_fps(-1)  # no cap: every tick is due
    for _ in range(2):
        app.frame_tick()
    out["uncapped_calls"] = count["n"]
    ps.set_frame_tick_limit_fps_mode("ignore_limits")
    ps.set_max_fps(60)

    # No default mouse interaction: a drag and a wheel notch leave the camera; imgui
    # (what the user callback reads) still sees the button.
    imgui = ps.imgui
    seen = {"down": False, "a": False, "comma": False}

    def watcher():
        seen["down"] = seen["down"] or imgui.is_mouse_down(0)
        seen["a"] = seen["a"] or imgui.is_key_pressed(ps.get_key_code("a"))
        seen["comma"] = seen["comma"] or imgui.is_key_pressed(ps.get_key_code(","))

    ps.set_user_callback(watcher)
    base = {"modifiers": (), "ntouches": 0, "touches": {}}

    def drag():
        canvas.submit_event({**base, "event_type": "pointer_down", "x": 100.0, "y": 100.0,
                             "button": 1, "buttons": (1,)})
        app.frame_tick()
        canvas.submit_event({**base, "event_type": "pointer_move", "x": 160.0, "y": 110.0,
                             "button": 0, "buttons": (1,)})
        canvas.submit_event({**base, "event_type": "pointer_up", "x": 160.0, "y": 110.0,
                             "button": 1, "buttons": ()})
        canvas.submit_event({"event_type": "wheel", "dx": 0.0, "dy": -100.0, "x": 10.0,
                             "y": 10.0, "buttons": (), "modifiers": ()})
        app.frame_tick()

    eye = scene.camera.position.copy()
    ps.set_do_default_mouse_interaction(False)
    drag()
    out["moved_without_interaction"] = float(np.linalg.norm(scene.camera.position - eye))
    out["callback_saw_button"] = seen["down"]
    ps.set_do_default_mouse_interaction(True)
    drag()
    out["moved_with_interaction"] = float(np.linalg.norm(scene.camera.position - eye))

    # Key codes: keys typed into the window reach imgui.is_key_pressed(get_key_code(..)).
    for key in ("a", ","):
        canvas.submit_event({"event_type": "key_down", "key": key, "modifiers": ()})
        app.frame_tick()
        canvas.submit_event({"event_type": "key_up", "key": key, "modifiers": ()})
        app.frame_tick()
    out["key_a"], out["key_comma"] = seen["a"], seen["comma"]
    ps.clear_user_callback()

    # Dropped files come through glfw's drop callback, as a desktop drop does.
    dropped = []
    ps.set_files_dropped_callback(dropped.append)
    address = ctypes.cast(ctypes.pointer(handle), ctypes.POINTER(ctypes.c_long)).contents.value
    c_callback = glfw._window_drop_callback_repository[address][1]
    paths = (ctypes.c_char_p * 2)(b"/data/a.ply", "/data/b é.obj".encode())
    c_callback(handle, 2, paths)
    ps.clear_files_dropped_callback()
    c_callback(handle, 1, paths)
    out["dropped"] = dropped

    # A warning logged while the window is open pops up; OK dismisses it.
    from sciscope.ui import get_layer

    layer = get_layer()
    app.frame_tick()
    before = app.read_window_pixels()
    logging.getLogger("sciscope").warning("the mesh has 3 degenerate faces")
    for _ in range(3):
        app.frame_tick()
    out["pending"] = [list(m) for m in layer.messages.pending]
    names = [w.name for w in imgui.get_current_context().windows if w.active]
    out["popup_window"] = "Warning##sciscope message" in names
    after = app.read_window_pixels()
    if before is not None:
        changed = np.any(before != after, axis=-1)
        ys, xs = np.nonzero(changed)
        out["popup_box"] = [int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())]
    x0, y0, x1, y1 = layer.messages.ok_rect
    x, y = (x0 + x1) / 2, (y0 + y1) / 2
    for kind, buttons in (("pointer_move", ()), ("pointer_down", (1,)), ("pointer_up", ())):
        canvas.submit_event({**base, "event_type": kind, "x": x, "y": y, "button": 1,
                             "buttons": buttons})
        app.frame_tick()
    out["pending_after_ok"] = len(layer.messages.pending)
    ps.set_display_message_popups(False)
    logging.getLogger("sciscope").warning("not shown")
    app.frame_tick()
    out["pending_when_off"] = len(layer.messages.pending)
    print("RESULT " + json.dumps(out))
    """
)


def test_window_behaviour_options(xvfb_display, tmp_path):  # noqa: F811
    out, stderr = _run_window_script(BEHAVIOUR_SCRIPT, xvfb_display, tmp_path)
    if not out["glfw"]:
        pytest.skip("the window is not a glfw window")
    assert out["resizable_off"] is False and out["resizable_on"] is True
    assert out["hidden_after_show"] is True
    assert out["visible_after_tick"] is True
    assert out["visible_after_show_kept"] is True
    assert out["focused_without_option"] is False  # shown again, but the focus not taken
    assert out["focused_with_option"] is True
    assert out["default_mode"] == "ignore_limits"
    assert out["ignore_calls"] == 3
    assert out["skip_calls"] == 0  # each tick came too soon after the last frame
    assert out["skip_took_input"] > 1e-3  # but the wheel still zoomed
    assert out["uncapped_calls"] == 2
    assert out["moved_without_interaction"] == 0.0
    assert out["callback_saw_button"] is True
    assert out["moved_with_interaction"] > 1e-3
    assert out["key_a"] is True and out["key_comma"] is True
    assert out["dropped"] == [["/data/a.ply", "/data/b é.obj"]]
    assert out["pending"] == [["Warning", "the mesh has 3 degenerate faces"]]
    assert out["popup_window"] is True
    if out["readback"]:
        x0, y0, x1, y1 = out["popup_box"]
        assert x0 < 160 < x1 and y0 < 120 < y1  # in the middle of the 320 x 240 window
    assert out["pending_after_ok"] == 0
    assert out["pending_when_off"] == 0
