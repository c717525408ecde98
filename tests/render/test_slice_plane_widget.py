"""Slice plane handles on the real renderer and dragged in the window (Xvfb)."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene
from sciscope.core.slice_plane_widget import drag_widget, project

from .pixels import alpha_mask
from .test_window import _env_with_display, xvfb_display  # noqa: F401

pytestmark = pytest.mark.render


@pytest.fixture(autouse=True)
def _no_panels():
    """Screenshots with the UI then show the handles alone."""
    ps.set_build_gui(False)
    yield
    ps.set_build_gui(True)


def _front_view() -> None:
    ps.set_window_size(128, 128)
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))


def _plane(center=(0.3, -0.2, 0.0)):
    plane = ps.add_scene_slice_plane()
    plane.set_draw_plane(False)
    plane.set_pose(center, (1, 0, 0))
    plane.set_color((1.0, 0.5, 0.0))
    return plane


def _shot() -> np.ndarray:
    """A screenshot with the UI, which the handles are part of."""
    return ps.screenshot_to_buffer(include_UI=True)


def _covered_near(mask: np.ndarray, xy, r: int = 1) -> bool:
    x, y = int(np.floor(xy[0])), int(np.floor(xy[1]))  # pixel i spans [i, i + 1)
    return bool(mask[y - r:y + r + 1, x - r:x + r + 1].any())


def test_handle_drawn_at_projected_center_only_when_enabled():
    _front_view()
    plane = _plane()
    img = _shot()
    mask = alpha_mask(img)
    c = project(scene, [plane.get_center()], 128, 128)[0]
    assert _covered_near(mask, c)
    y, x = int(np.floor(c[1])), int(np.floor(c[0])) + 4  # on the shaft: the plane's color
    assert mask[y, x] and img[y, x, 0] > 200 and img[y, x, 2] < 60, img[y, x]
    assert mask.sum() < 0.05 * mask.size  # a small handle, not a plane
    plane.set_draw_widget(False)
    assert not alpha_mask(_shot()).any()


def test_screenshots_without_the_ui_leave_the_handle_out():
    _front_view()
    _plane()
    assert alpha_mask(_shot()).any()
    assert not alpha_mask(ps.screenshot_to_buffer()).any()


def test_handle_is_not_cut_by_any_plane():
    _front_view()
    plane = _plane((0.0, 0.0, 0.0))
    other = ps.add_scene_slice_plane()  # would cut the whole handle away
    other.set_draw_widget(False)
    other.set_draw_plane(False)
    other.set_pose((1.0, 0, 0), (1, 0, 0))
    mask = alpha_mask(_shot())
    assert _covered_near(mask, project(scene, [plane.get_center() + [0.2, 0, 0]], 128, 128)[0])


def test_dragged_handle_follows_the_plane():
    _front_view()
    plane = _plane()
    drag_widget(scene, plane, 64, 64, 84, 64, 128, 128)
    assert plane.get_center()[0] > 0.3
    mask = alpha_mask(_shot())
    tip = project(scene, [plane.get_center() + [0.4, 0, 0]], 128, 128)[0]
    assert _covered_near(mask, tip)
    old_ring_x = project(scene, [[0.3, -0.2, 0.0]], 128, 128)[0][0]
    ring_x = project(scene, [plane.get_center()], 128, 128)[0][0]
    assert ring_x - old_ring_x > 15
    cols = np.nonzero(mask.sum(axis=0) > 4)[0]  # the ring, seen edge-on: a tall column
    assert np.all(np.abs(cols - np.floor(ring_x)) <= 1), (cols, ring_x)


DRAG_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    import sciscope as ps
    from sciscope import app
    from sciscope.core.scene import scene
    from sciscope.core.slice_plane_widget import project

    ps.set_window_size(320, 240)
    ps.set_build_gui(False)
    ps.set_ground_plane_mode("none")
    ps.register_point_cloud("pc", np.random.default_rng(0).normal(size=(50, 3)))
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    plane = ps.add_scene_slice_plane()
    plane.set_pose((0.0, 0.0, 0.0), (1, 0, 0))
    plane.set_color((1.0, 0.5, 0.0))
    app.show(forFrames=1)
    canvas = app.window.get_canvas()
    w, h = canvas.get_logical_size()
    a, b = project(scene, [[0, 0, 0], [0.2 * scene.length_scale, 0, 0]], w, h)
    start = 0.5 * (a + b)  # the middle of the arrow's shaft
    # The window draws the handle (its UI); a screenshot without the UI leaves it out.
    row, col = int(start[1]), int(start[0])
    shown = app.read_window_pixels()
    shot = ps.screenshot_to_buffer()
    handle_px = {"window": shown[row, col, :3].tolist(), "shot": shot[row, col, :3].tolist(),
                 "same_size": list(shown.shape) == list(shot.shape)}
    eye = scene.camera.position.copy()
    base = {"modifiers": (), "ntouches": 0, "touches": {}}
    x, y = float(start[0]), float(start[1])
    canvas.submit_event({**base, "event_type": "pointer_down", "x": x, "y": y,
                         "button": 1, "buttons": (1,)})
    canvas.submit_event({**base, "event_type": "pointer_move", "x": x + 30.0, "y": y,
                         "button": 0, "buttons": (1,)})
    canvas.submit_event({**base, "event_type": "pointer_up", "x": x + 30.0, "y": y,
                         "button": 1, "buttons": ()})
    app.frame_tick()
    px = float(np.linalg.norm(b - a)) / (0.2 * scene.length_scale)  # pixels per unit
    out = {"center": plane.get_center().tolist(), "expected_x": 30.0 / px,
           "camera_moved": float(np.linalg.norm(scene.camera.position - eye)),
           "handle_px": handle_px}
    print("RESULT " + json.dumps(out))
    """
)


def test_window_drag_on_handle_moves_plane_not_camera(xvfb_display, tmp_path):  # noqa: F811
    proc = subprocess.run([sys.executable, "-c", DRAG_SCRIPT], capture_output=True, text=True,
                          timeout=240, env=_env_with_display(xvfb_display, tmp_path))
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    assert proc.returncode == 0 and lines, proc.stderr[-3000:]
    out = json.loads(lines[-1][len("RESULT "):])
    px = out["handle_px"]
    assert px["same_size"], px
    r, g, b = px["window"]
    assert r > 200 and 80 < g < 180 and b < 80, px  # the plane's orange
    assert px["shot"] != px["window"], px
    assert out["camera_moved"] < 1e-9
    cx, cy, cz = out["center"]
    assert abs(cy) < 1e-9 and abs(cz) < 1e-9
    assert abs(cx - out["expected_x"]) < 1e-6 * max(1.0, out["expected_x"]), out
    assert cx > 0
