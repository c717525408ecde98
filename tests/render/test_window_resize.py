"""set_window_size while a window is open resizes that window (polyscope's behaviour)."""

from __future__ import annotations

import textwrap

import pytest

from .test_window import _run_window_script, xvfb_display  # noqa: F401  (fixture)

pytestmark = pytest.mark.render

RESIZE_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    import sciscope as ps
    from sciscope.app.state import _state

    ps.set_window_size(320, 240)
    ps.set_build_gui(False)
    ps.register_point_cloud("pc", np.random.default_rng(1).normal(size=(200, 3)))
    ps.show(forFrames=3)
    out = {"first": list(ps.get_buffer_size())}
    ps.set_window_size(400, 200)
    out["set"] = list(ps.get_window_size())
    ps.show(forFrames=3)
    out["buffer"] = list(ps.get_buffer_size())
    out["aspect"] = ps.get_aspect_ratio_width_over_height()
    for _ in range(40):  # the window manager's answer may take some frames
        ps.frame_tick()
    out["canvas"] = [int(v) for v in _state.window.canvas.get_physical_size()]
    out["after"] = list(ps.get_window_size())
    shot = ps.screenshot_to_buffer(transparent_bg=False)
    out["shot"] = list(shot.shape)
    print("RESULT " + json.dumps(out))
    """
)


def test_set_window_size_resizes_the_open_window(xvfb_display, tmp_path):  # noqa: F811
    out, _ = _run_window_script(RESIZE_SCRIPT, xvfb_display, tmp_path)
    assert out["first"] == [320, 240]
    assert out["set"] == [400, 200]
    # The camera keeps the asked size through the next show(), not the window's old one.
    assert out["buffer"] == [400, 200]
    assert out["aspect"] == pytest.approx(2.0)
    # The window itself took the new size, and the camera still matches it.
    assert out["canvas"] == [400, 200]
    assert out["after"] == [400, 200]
    assert out["shot"] == [200, 400, 4]
