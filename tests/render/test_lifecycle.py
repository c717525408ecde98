"""init / shutdown cycles, adapter choice, automatic placement and screenshot names, rendered."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

import sciscope as ps
from sciscope import _output

from .pixels import alpha_mask
from .test_window import _run_window_script, xvfb_display  # noqa: F401  (fixture)

pytestmark = pytest.mark.render


def _red_cloud(name: str = "p", offset=(0.0, 0.0, 0.0)):
    pts = np.random.default_rng(2).normal(scale=0.3, size=(200, 3)) + np.asarray(offset)
    return ps.register_point_cloud(name, pts, color=(1.0, 0.0, 0.0), radius=0.02)


def _red(img: np.ndarray) -> np.ndarray:
    return alpha_mask(img) & (img[..., 0] > 150) & (img[..., 1] < 100)


def test_shutdown_releases_the_device_and_init_starts_again(offscreen_128):
    from sciscope.render import engine

    ps.init()
    _red_cloud()
    ps.set_ground_plane_mode("none")
    assert _red(ps.screenshot_to_buffer()).sum() > 50
    first = engine.get_engine()
    ps.shutdown()
    assert not ps.is_initialized() and ps.get_all_structures() == []
    assert engine._engine is None
    assert _red(ps.screenshot_to_buffer()).sum() == 0  # nothing left to draw
    ps.init()
    assert ps.is_initialized() and engine.get_engine() is not first
    _red_cloud()
    assert _red(ps.screenshot_to_buffer()).sum() > 50


def test_backend_name_names_the_adapter_api():
    ps.init()
    assert ps.get_render_engine_backend_name() == f"wgpu ({ps.render_device_info()['backend']})"


@pytest.fixture
def adapter_choice():
    from sciscope.render import device, engine

    yield device
    device.adapter_index = None
    engine.reset_engine()  # later tests get the default adapter again


def test_egl_device_index_picks_the_listed_adapter(adapter_choice):
    import wgpu

    ps.shutdown()
    ps.set_egl_device_index(0)
    ps.init()
    listed = wgpu.gpu.enumerate_adapters_sync()[0].info
    used = adapter_choice.get_device().adapter.info
    assert (used["device"], used["backend_type"]) == (listed["device"], listed["backend_type"])
    ps.shutdown()
    ps.set_egl_device_index(99)
    with pytest.raises(RuntimeError, match=r"set_egl_device_index\(99\) matches no adapter"):
        ps.init()
    ps.set_egl_device_index(-1)
    assert adapter_choice.adapter_index is None


def test_autocenter_and_autoscale_frame_far_data_at_the_origin(offscreen_128):
    ps.set_ground_plane_mode("none")
    ps.set_autocenter_structures(True)
    ps.set_autoscale_structures(True)
    pc = _red_cloud(offset=(40.0, -25.0, 60.0))
    pc.set_radius(0.01, relative=False)
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    mask = _red(ps.screenshot_to_buffer())
    assert mask.sum() > 50
    ys, xs = np.nonzero(mask)
    assert abs(xs.mean() - 63.5) < 6 and abs(ys.mean() - 63.5) < 6
    # Without placement the same cloud lies far outside this view.
    ps.set_autocenter_structures(False)
    ps.set_autoscale_structures(False)
    ps.remove_all_structures()
    _red_cloud("q", offset=(40.0, -25.0, 60.0))
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    assert _red(ps.screenshot_to_buffer()).sum() == 0


def test_screenshot_uses_the_screenshot_extension(offscreen_128, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    saved = dict(_output._state)
    try:
        ps.set_screenshot_extension(".jpg")
        _red_cloud()
        path = ps.screenshot()
        assert path.endswith(".jpg") and os.path.basename(path).startswith("screenshot_")
        with Image.open(tmp_path / path) as img:
            assert img.format == "JPEG" and img.size == (128, 128)
    finally:
        _output._state.update(saved)


SHUTDOWN_SCRIPT = """
import json
import numpy as np
import sciscope as ps
from sciscope.app import window

out = {}
ps.set_window_size(160, 120)
ps.set_build_gui(False)
ps.register_point_cloud("p", np.random.default_rng(0).normal(size=(50, 3)))
errors = []

def refuse():
    try:
        ps.shutdown()
    except RuntimeError as exc:
        errors.append(str(exc))

ps.set_user_callback(refuse)
ps.show(forFrames=1)
out["refused"] = bool(errors) and "allow_mid_frame_shutdown" in errors[0]
out["kept"] = len(ps.get_all_structures())

ps.set_user_callback(lambda: ps.shutdown(allow_mid_frame_shutdown=True))
ps.show()  # returns: the callback's shutdown closed the window
out["open_after"] = window.is_window_open()
out["structures_after"] = len(ps.get_all_structures())
out["initialized_after"] = ps.is_initialized()

ps.init()
ps.register_point_cloud("q", np.zeros((3, 3)))
ps.show(forFrames=2)
out["reopened"] = window.is_window_open()
print("RESULT " + json.dumps(out))
"""


def test_shutdown_from_a_callback_closes_the_window(xvfb_display, tmp_path):  # noqa: F811
    out, _ = _run_window_script(SHUTDOWN_SCRIPT, xvfb_display, tmp_path)
    assert out == {"refused": True, "kept": 1, "open_after": False, "structures_after": 0,
                   "initialized_after": False, "reopened": True}
