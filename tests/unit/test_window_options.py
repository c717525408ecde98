"""Window options and verbosity: validated, stored, read when a window opens."""

from __future__ import annotations

import logging

import pytest

import sciscope as ps
from sciscope.app.window_options import window_options


@pytest.fixture(autouse=True)
def _restore():
    saved = vars(window_options).copy()
    yield
    vars(window_options).update(saved)


def test_frame_rate_vsync_and_redraw_options():
    ps.set_max_fps(30)
    assert ps.get_max_fps() == 30.0
    ps.set_max_fps(-1)
    assert ps.get_max_fps() == 0.0  # no cap, as polyscope's -1
    ps.set_enable_vsync(False)
    assert ps.get_enable_vsync() is False
    ps.set_always_redraw(True)
    assert ps.get_always_redraw() is True
    ps.request_redraw()  # no window open: remembered for the next frame, no error
    assert window_options.redraw_requested
    ps.set_program_name("my viewer")
    assert window_options.title == "my viewer"


@pytest.mark.parametrize("call,exc,word", [
    (lambda: ps.set_max_fps("fast"), TypeError, "fps"),
    (lambda: ps.set_enable_vsync(1), TypeError, "'b'"),
    (lambda: ps.set_always_redraw(None), TypeError, "'b'"),
    (lambda: ps.set_program_name(3), TypeError, "name"),
    (lambda: ps.set_verbosity(-1), ValueError, "level"),
    (lambda: ps.set_print_prefix(None), TypeError, "prefix"),
])
def test_bad_window_options_raise_and_keep_values(call, exc, word):
    before = vars(window_options).copy()
    with pytest.raises(exc, match=word):
        call()
    assert vars(window_options) == before


def test_verbosity_sets_the_logger_level():
    log = logging.getLogger("sciscope")
    level = log.level
    try:
        ps.set_verbosity(0)
        assert log.level == logging.ERROR
        ps.set_verbosity(2)
        assert log.level == logging.INFO
    finally:
        log.setLevel(level)
