"""GPU frame time from timestamp queries: measured when enabled, pixels unchanged."""

from __future__ import annotations

import time

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render


def test_gpu_frame_time_is_measured_without_changing_pixels(offscreen_128):
    pts = np.random.default_rng(0).normal(size=(20_000, 3))
    ps.register_point_cloud("p", pts).add_scalar_quantity("x", pts[:, 0], enabled=True)
    before = ps.screenshot_to_buffer()
    timer = get_engine().frame_graph.gpu_timer
    assert timer.read_ms() is None  # off by default: nothing recorded
    if not timer.available:
        pytest.skip("the adapter has no 'timestamp-query'")
    timer.enabled = True
    try:
        t0 = time.perf_counter()
        timed = ps.screenshot_to_buffer()
        wall_ms = 1000 * (time.perf_counter() - t0)
        gpu_ms = timer.read_ms()
    finally:
        timer.enabled = False
    np.testing.assert_array_equal(timed, before)
    assert gpu_ms is not None and 0.0 < gpu_ms <= wall_ms
    assert timer.read_ms() is None  # one reading per timed frame
