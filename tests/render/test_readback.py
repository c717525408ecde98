"""Screenshots read back through the engine's kept buffer: rows unpadded, the buffer reused."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render


def _read_texture_reference() -> np.ndarray:
    """The offscreen target as wgpu's own queue.read_texture returns it."""
    engine = get_engine()
    w, h, tex = engine._offscreen
    data = engine.device.queue.read_texture(
        {"texture": tex, "origin": (0, 0, 0), "mip_level": 0},
        {"offset": 0, "bytes_per_row": w * 4, "rows_per_image": h}, (w, h, 1))
    return np.frombuffer(data, np.uint8).reshape(h, w, 4)


@pytest.mark.parametrize("banded", [False, True])
@pytest.mark.parametrize("size", [(130, 70), (64, 33), (257, 5)])
def test_screenshot_rows_match_the_texture_for_unaligned_widths(size, banded, monkeypatch):
    from sciscope.render import readback

    if banded:  # copied in bands on the cast threads, as a big image is
        monkeypatch.setattr(readback, "PARALLEL_COPY_BYTES", 1)
    ps.set_window_size(*size)
    ps.register_point_cloud("p", np.random.default_rng(0).normal(size=(200, 3)))
    img = ps.screenshot_to_buffer()
    assert img.shape == (size[1], size[0], 4) and img.flags.writeable
    assert (img[..., 3] > 0).any()
    np.testing.assert_array_equal(img, _read_texture_reference())


def test_the_readback_buffer_is_kept_and_grown():
    get_engine().reader.release()  # (earlier tests' screenshots may have been bigger)
    ps.set_window_size(64, 64)
    ps.register_point_cloud("p", np.random.default_rng(0).normal(size=(20, 3)))
    first = ps.screenshot_to_buffer()
    reader = get_engine().reader
    kept = reader._buffer
    second = ps.screenshot_to_buffer()
    assert reader._buffer is kept
    np.testing.assert_array_equal(first, second)
    second[:] = 0  # each screenshot is the caller's own array
    assert first.any()
    ps.set_window_size(300, 200)
    ps.screenshot_to_buffer()
    assert reader._buffer is not kept and reader._buffer.size >= 200 * 1280
