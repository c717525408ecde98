"""The interactive window on a virtual X display (Xvfb), driven in a subprocess."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
import time

import pytest

WINDOW_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    import sciscope as ps
    from sciscope import app
    from sciscope.core.scene import scene

    out = {}
    ps.set_window_size(320, 240)
    ps.set_build_gui(False)  # no panels over the small canvas: the mouse is the camera's
    rng = np.random.default_rng(1)
    ps.register_point_cloud("pc", rng.normal(size=(400, 3)), color=(0.9, 0.1, 0.1))

    count = {"n": 0}

    def counter():
        count["n"] += 1

    app.set_user_callback(counter)
    app.show(forFrames=3)
    out["callback_calls"] = count["n"]
    out["requests_close"] = app.window_requests_close()
    from sciscope.app.state import _state
    from sciscope.render.device import get_device

    out["direct_format"] = _state.window.direct_format
    out["software"] = get_device().software

    # What the window shows, read back from its surface texture.
    img = app.read_window_pixels()
    out["readback"] = img is not None
    if img is not None:
        out["shape"] = list(img.shape)
        flat = img.reshape(-1, 4).astype(int)
        out["red_pixels"] = int(np.sum((flat[:, 0] > 150) & (flat[:, 1] < 100)))
        ref = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)  # as shown
        out["max_diff_to_screenshot"] = int(np.abs(ref.astype(int) - img.astype(int)).max())

    # Synthetic mouse input: a left drag orbits, a wheel notch zooms in.
    canvas = app.window.get_canvas()
    eye = scene.camera.position.copy()
    center = np.array(scene.camera.view_center, float)
    dist = float(np.linalg.norm(eye - center))
    base = {"modifiers": (), "ntouches": 0, "touches": {}}
    canvas.submit_event({**base, "event_type": "pointer_down", "x": 100.0, "y": 100.0,
                         "button": 1, "buttons": (1,)})
    canvas.submit_event({**base, "event_type": "pointer_move", "x": 140.0, "y": 100.0,
                         "button": 0, "buttons": (1,)})
    canvas.submit_event({**base, "event_type": "pointer_up", "x": 140.0, "y": 100.0,
                         "button": 1, "buttons": ()})
    app.frame_tick()
    eye2 = scene.camera.position.copy()
    out["orbit_moved"] = float(np.linalg.norm(eye2 - eye))
    out["orbit_dist_change"] = abs(float(np.linalg.norm(eye2 - center)) - dist)
    canvas.submit_event({"event_type": "wheel", "dx": 0.0, "dy": -100.0, "x": 10.0,
                         "y": 10.0, "buttons": (), "modifiers": ()})
    app.frame_tick()
    out["zoom_dist_change"] = float(np.linalg.norm(scene.camera.position - center)) - dist
    out["callback_calls_after_ticks"] = count["n"]

    # A failing callback is logged, not fatal.
    def broken():
        raise ValueError("broken callback")

    app.set_user_callback(broken)
    app.show(forFrames=2)

    # The blocking show() returns when a callback calls unshow().
    frames = {"n": 0}

    def stop_after_five():
        frames["n"] += 1
        if frames["n"] == 5:
            app.unshow()

    app.set_user_callback(stop_after_five)
    app.show()
    out["blocking_frames"] = frames["n"]
    app.clear_user_callback()
    print("RESULT " + json.dumps(out))
    """
)


def _xvfb_available() -> str | None:
    return shutil.which("Xvfb")


@pytest.fixture(scope="module")
def xvfb_display():
    """Start Xvfb on a free display number (it picks one itself via -displayfd)."""
    exe = _xvfb_available()
    if exe is None:
        pytest.skip("Xvfb is not installed")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(
        [exe, "-displayfd", str(write_fd), "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    os.close(write_fd)
    number = b""
    deadline = time.monotonic() + 20
    try:
        os.set_blocking(read_fd, False)
        while time.monotonic() < deadline and not number.endswith(b"\n"):
            if proc.poll() is not None:
                break
            try:
                chunk = os.read(read_fd, 16)
            except BlockingIOError:
                time.sleep(0.05)
                continue
            if not chunk:
                break
            number += chunk
    finally:
        os.close(read_fd)
    if not number.strip().isdigit():
        proc.terminate()
        proc.wait(10)
        pytest.skip("Xvfb did not start")
    try:
        yield f":{number.decode().strip()}"
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(10)


def _env_with_display(display: str, tmp_path) -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("WAYLAND_DISPLAY", "RENDERCANVAS_BACKEND", "WGPU_GUI_BACKEND",
                        "RENDERCANVAS_FORCE_OFFSCREEN", "WGPU_FORCE_OFFSCREEN",
                        "SSH_CLIENT", "SSH_TTY")}
    env["DISPLAY"] = display
    env["XDG_RUNTIME_DIR"] = str(tmp_path)
    return env


def _run_window_script(source: str, display: str, tmp_path) -> tuple[dict, str]:
    """Run ``source`` in a child process on ``display``: its RESULT line's dict, stderr."""
    script = tmp_path / "window_script.py"
    script.write_text(source)
    proc = subprocess.run(
        [sys.executable, str(script)], env=_env_with_display(display, tmp_path),
        cwd=tmp_path, capture_output=True, text=True, timeout=180,
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    assert lines, proc.stdout[-2000:] + proc.stderr[-2000:]
    return json.loads(lines[-1][len("RESULT "):]), proc.stderr


@pytest.mark.render
def test_show_for_frames_runs_callback_and_draws(xvfb_display, tmp_path):
    out, stderr = _run_window_script(WINDOW_SCRIPT, xvfb_display, tmp_path)

    assert out["callback_calls"] == 3
    assert out["requests_close"] is False
    if out["software"]:  # frames on a CPU rasterizer draw into an sRGB view of the surface
        assert out["direct_format"] is not None and out["direct_format"].endswith("-srgb")
    # Every frame_tick draws exactly one frame and runs the callback once.
    assert out["callback_calls_after_ticks"] == 3 + 1 + 2
    if out["readback"]:
        assert out["shape"] == [240, 320, 4]
        assert out["red_pixels"] > 50  # the red points are on screen
        assert out["max_diff_to_screenshot"] <= 2  # same frame graph as screenshot()
    assert out["orbit_moved"] > 1e-3
    assert out["orbit_dist_change"] < 1e-4
    assert out["zoom_dist_change"] < -1e-3
    assert out["blocking_frames"] == 5
    assert "broken callback" in stderr  # logged, and the process went on


def test_show_without_display_raises_clear_error(monkeypatch):
    from sciscope import app
    from sciscope.app import window

    for name in ("DISPLAY", "WAYLAND_DISPLAY", "RENDERCANVAS_BACKEND", "WGPU_GUI_BACKEND",
                 "RENDERCANVAS_FORCE_OFFSCREEN", "WGPU_FORCE_OFFSCREEN"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(window.sys, "platform", "linux")
    assert not app.has_display()
    with pytest.raises(RuntimeError, match="screenshot"):
        app.show()
    with pytest.raises(RuntimeError, match="DISPLAY"):
        app.show(forFrames=1)
    with pytest.raises(RuntimeError, match="screenshot"):
        app.frame_tick()
    assert app.window_requests_close() is False


def test_show_checks_for_frames_argument():
    from sciscope import app

    with pytest.raises(ValueError, match="forFrames"):
        app.show(forFrames=-1)
    with pytest.raises(TypeError, match="forFrames"):
        app.show(forFrames=1.5)


def test_user_callback_must_be_callable():
    from sciscope import app

    with pytest.raises(TypeError, match="callable"):
        app.set_user_callback(42)
    app.set_user_callback(lambda: None)
    assert app.get_user_callback() is not None
    app.clear_user_callback()
    assert app.get_user_callback() is None
    app.set_user_callback(None)
    assert app.get_user_callback() is None


DEVICE_LOSS_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    import sciscope as ps
    from sciscope import app
    from sciscope.render import engine

    ps.set_window_size(320, 240)
    rng = np.random.default_rng(1)
    ps.register_point_cloud("pc", rng.normal(size=(400, 3)), color=(0.9, 0.1, 0.1))
    app.show(forFrames=12)  # the UI settles over a few frames
    before = app.read_window_pixels()
    out = {"readback": before is not None}
    if before is not None:
        flat = before.reshape(-1, 4).astype(int)
        out["red_pixels"] = int(np.sum((flat[:, 0] > 150) & (flat[:, 1] < 100)))
        bare = ps.screenshot_to_buffer(transparent_bg=False, include_UI=False)
        out["ui_pixels"] = int(np.any(bare != before, axis=-1).sum())
        lost, lost_ui = engine.get_engine(), app.window.get_ui_layer()
        lost.device.destroy()  # a real loss: every later call on that device fails
        app.frame_tick()
        out["new_engine"] = engine.get_engine() is not lost
        ui = app.window.get_ui_layer()
        out["new_ui"] = ui is not None and ui is not lost_ui
        for _ in range(11):
            app.frame_tick()
        after = app.read_window_pixels()
        out["max_diff"] = int(np.abs(after.astype(int) - before.astype(int)).max())
        out["open"] = app.window.is_window_open()
    print("RESULT " + json.dumps(out))
    """
)


@pytest.mark.render
def test_window_recovers_from_device_loss(xvfb_display, tmp_path):
    out, _ = _run_window_script(DEVICE_LOSS_SCRIPT, xvfb_display, tmp_path)
    if not out["readback"]:
        pytest.skip("this surface cannot be read back")
    assert out["red_pixels"] > 50  # the scene is on screen
    assert out["ui_pixels"] > 100  # and the UI over it
    assert out["new_engine"] and out["new_ui"]  # both recreated on the new device
    assert out["open"]
    assert out["max_diff"] == 0  # the same picture as before the loss, UI included
