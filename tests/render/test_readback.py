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


def _drop_targets(engine) -> None:
    engine._offscreen = engine._prepared = None
    engine.frame_graph._targets = None
    engine.reader.release()


def test_a_window_size_set_before_the_first_frame_prepares_its_targets(monkeypatch):
    """Before the first frame (here: the frame count set back to 0) a window size makes
    the frame's targets and readback buffer at that size and clears them
    (Engine.prepare_targets); the first frame draws into those very textures, with the
    picture of fresh ones."""
    from sciscope.render import engine as engine_module

    engine = get_engine()
    monkeypatch.setattr(engine_module, "PREPARE_TARGETS", True)
    monkeypatch.setattr(engine.frame_graph, "frames_rendered", 0)
    _drop_targets(engine)
    ps.set_window_size(90, 70)
    w, h, tex = engine._offscreen
    depth = engine.frame_graph._targets[3]
    buffer = engine.reader._buffer
    assert (w, h) == (90, 70) and engine.frame_graph._targets[:2] == (90, 70)
    assert buffer is not None and buffer.size >= 90 * 4 * 70
    ps.register_point_cloud("p", np.random.default_rng(1).normal(size=(300, 3)))
    ps.look_at((0, 1, 4), (0, 0, 0))
    img = ps.screenshot_to_buffer(transparent_bg=False)
    assert engine._offscreen[2] is tex and engine.frame_graph._targets[3] is depth
    assert engine.reader._buffer is buffer
    _drop_targets(engine)
    np.testing.assert_array_equal(img, ps.screenshot_to_buffer(transparent_bg=False))
    assert (np.abs(img[..., :3].astype(int) - img[0, 0, :3]).sum(-1) > 30).sum() > 100


@pytest.mark.parametrize("why", ["a frame was drawn", "switched off"])
def test_targets_are_not_prepared_after_the_first_frame_or_when_off(why, monkeypatch):
    from sciscope.render import engine as engine_module

    engine = get_engine()
    if why == "switched off":
        monkeypatch.setattr(engine_module, "PREPARE_TARGETS", False)
        monkeypatch.setattr(engine.frame_graph, "frames_rendered", 0)
    else:
        monkeypatch.setattr(engine_module, "PREPARE_TARGETS", True)
        monkeypatch.setattr(engine.frame_graph, "frames_rendered", 1)
    _drop_targets(engine)
    ps.set_window_size(90, 70)
    assert engine._offscreen is None and engine.frame_graph._targets is None
    assert engine.reader._buffer is None
