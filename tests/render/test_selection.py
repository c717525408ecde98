"""Clicks, double clicks and fly-to in the real window (Xvfb), driven by synthetic events."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

from tests.render.test_window import _env_with_display, xvfb_display  # noqa: F401

SCRIPT = textwrap.dedent(
    """
    import json, time
    import numpy as np
    import sciscope as ps
    from sciscope import app
    from sciscope.app import flight
    from sciscope.core.scene import scene

    out = {}
    ps.set_window_size(160, 120)
    ps.set_build_gui(False)  # the mouse goes to the scene, not the panels
    verts = np.array([[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]], float)
    mesh = ps.register_surface_mesh("quad", verts, np.array([[0, 1, 2], [0, 2, 3]]))
    mesh.add_scalar_quantity("height", np.array([10.0, 20.0, 30.0, 40.0]),
                             defined_on="vertices")
    mesh.add_scalar_quantity("area", np.array([7.0, 8.0]), defined_on="faces")
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    app.show(forFrames=2)
    canvas = app.window.get_canvas()
    base = {"modifiers": (), "ntouches": 0, "touches": {}}

    def ev(kind, x, y, button=1, buttons=()):
        canvas.submit_event({**base, "event_type": kind, "x": float(x), "y": float(y),
                             "button": button, "buttons": buttons})

    # A click (no drag) selects what is under the pointer.
    ev("pointer_down", 110, 75, buttons=(1,))
    ev("pointer_up", 110, 75)
    app.frame_tick()
    sel = ps.get_selection()
    out["selected"] = None if sel is None else sel.structure_name
    out["selected_data"] = None if sel is None else {
        k: (v if isinstance(v, (int, float, str)) else None)
        for k, v in sel.structure_data.items()}
    from sciscope import _selection
    out["rows"] = _selection.selection_rows()

    # A drag is no click: the selection stays cleared.
    ps.reset_selection()
    ev("pointer_down", 60, 60, buttons=(1,))
    ev("pointer_move", 100, 60, button=0, buttons=(1,))
    ev("pointer_up", 100, 60)
    app.frame_tick()
    out["selected_after_drag"] = ps.get_selection() is not None
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))

    # The selection panel appears in the UI.
    ps.set_build_gui(True)
    from sciscope import ui
    layer = ui.get_layer()
    ev("pointer_down", 150, 110, buttons=(1,))  # before the panels cover the small window
    ev("pointer_up", 150, 110)
    for _ in range(3):  # a new imgui window shows from its second frame
        app.frame_tick()
    out["selected2"] = None if ps.get_selection() is None else ps.get_selection().structure_name
    out["panel_rows"] = layer.selection_panel.rows()
    out["panel_visible"] = layer.selection_panel.visible()
    with_sel = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    ps.reset_selection()
    for _ in range(3):
        app.frame_tick()
    no_sel = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    out["ui_changed_px"] = int(np.sum(np.any(no_sel != with_sel, axis=-1)))
    ps.set_build_gui(False)
    ps.reset_selection()

    # fly_to in the window: the camera starts where it was and reaches the target.
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    app.frame_tick()
    ps.look_at((2.0, 1.0, 2.0), (0.0, 0.0, 0.0), fly_to=True)
    out["flying"] = flight.flying()
    out["start_pos"] = ps.get_view_camera_position().tolist()
    t0 = time.perf_counter()
    app.frame_tick()
    time.sleep(0.15)
    app.frame_tick()
    out["mid_pos"] = ps.get_view_camera_position().tolist()
    frames = 0
    while flight.flying() and time.perf_counter() - t0 < 5.0:
        app.frame_tick()
        frames += 1
    out["flight_frames"] = frames + 2
    out["flight_s"] = time.perf_counter() - t0
    out["end_pos"] = ps.get_view_camera_position().tolist()

    # A double click flies the view center to the picked point.
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    app.frame_tick()
    target = ps.screen_coords_to_world_position((120, 40)).tolist()
    out["dbl_target"] = target
    eye0 = ps.get_view_camera_position().tolist()
    canvas.submit_event({**base, "event_type": "double_click", "x": 120.0, "y": 40.0,
                         "button": 1, "buttons": (1,)})
    app.frame_tick()
    t0 = time.perf_counter()
    while flight.flying() and time.perf_counter() - t0 < 5.0:
        app.frame_tick()
    out["dbl_center"] = ps.get_view_center().tolist()
    out["dbl_eye_moved"] = float(np.linalg.norm(ps.get_view_camera_position() - eye0))
    out["dbl_look_err"] = float(np.degrees(np.arccos(np.clip(np.dot(
        scene.camera.look_dir / np.linalg.norm(scene.camera.look_dir),
        (np.array(target) - eye0) / np.linalg.norm(np.array(target) - eye0)), -1, 1))))

    # first_person: a W key press moves the camera forward.
    ps.set_navigation_style("first_person")
    eye = ps.get_view_camera_position().copy()
    canvas.submit_event({"event_type": "key_down", "key": "w", "modifiers": ()})
    app.frame_tick()
    out["w_step"] = (ps.get_view_camera_position() - eye).tolist()
    out["look"] = (scene.camera.look_dir / np.linalg.norm(scene.camera.look_dir)).tolist()
    print("RESULT " + json.dumps(out))
    """
)


@pytest.mark.render
def test_click_selects_double_click_centers_and_fly_to(xvfb_display, tmp_path):  # noqa: F811
    import numpy as np

    script = tmp_path / "selection_script.py"
    script.write_text(SCRIPT)
    proc = subprocess.run(
        [sys.executable, str(script)], env=_env_with_display(xvfb_display, tmp_path),
        cwd=tmp_path, capture_output=True, text=True, timeout=240,
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    assert lines, proc.stdout[-2000:] + proc.stderr[-2000:]
    out = json.loads(lines[-1][len("RESULT "):])

    assert out["selected"] == "quad"
    rows = dict(out["rows"])
    assert rows["structure"] == "quad"
    element = out["selected_data"]["element_type"]
    assert element in ("face", "vertex")
    assert ("area" if element == "face" else "height") in rows
    assert out["selected_after_drag"] is False

    assert out["selected2"] == "quad"
    assert out["panel_visible"] is True
    assert dict(out["panel_rows"])["structure"] == "quad"
    assert out["ui_changed_px"] > 200  # the Selection window was drawn

    assert out["flying"] is True
    np.testing.assert_allclose(out["start_pos"], [0, 0, 3], atol=1e-9)
    mid = np.array(out["mid_pos"])
    assert np.linalg.norm(mid - [0, 0, 3]) > 1e-3 and np.linalg.norm(mid - [2, 1, 2]) > 1e-3
    np.testing.assert_allclose(out["end_pos"], [2, 1, 2], atol=1e-9)
    assert 0.35 < out["flight_s"] < 3.0
    assert out["flight_frames"] >= 3

    target = np.array(out["dbl_target"])
    assert np.all(np.isfinite(target)) and abs(target[2]) < 1e-3
    np.testing.assert_allclose(out["dbl_center"], target, atol=1e-6)
    assert out["dbl_eye_moved"] < 1e-9  # the camera turned in place to look there
    assert out["dbl_look_err"] < 1e-6

    look = np.array(out["look"])
    step = np.array(out["w_step"])
    assert np.linalg.norm(step) > 0
    np.testing.assert_allclose(step / np.linalg.norm(step), look, atol=1e-9)


@pytest.mark.render
def test_transform_gizmo_is_drawn_over_the_structure(offscreen_128):
    import numpy as np

    import sciscope as ps

    pytest.importorskip("imgui_bundle")
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("pc", np.random.default_rng(0).normal(size=(50, 3)) * 0.1)
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    ps.set_build_default_gui_panels(False)  # only the gizmo in the UI
    try:
        plain = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
        with pytest.raises(TypeError, match="enabled"):
            pc.set_transform_gizmo_enabled("yes")
        assert pc.get_transform_gizmo_enabled() is False
        pc.set_transform_gizmo_enabled(True)
        assert pc.get_transform_gizmo_enabled() is True
        shown = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
        pc.set_transform_gizmo_enabled(False)
        again = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    finally:
        ps.set_build_default_gui_panels(True)
    changed = np.any(plain[..., :3] != shown[..., :3], axis=-1)
    assert changed.sum() > 100  # the gizmo's axes and rings
    ys, xs = np.nonzero(changed)
    assert abs(xs.mean() - 64) < 32 and abs(ys.mean() - 64) < 32  # around the origin
    assert np.array_equal(plain, again)
    np.testing.assert_array_equal(pc.get_transform(), np.eye(4))  # drawing edits nothing
