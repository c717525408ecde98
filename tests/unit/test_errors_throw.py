"""set_errors_throw_exceptions(False): errors are reported and the call returns None."""

from __future__ import annotations

import logging

import numpy as np
import pytest

import sciscope as ps


@pytest.fixture
def no_throw():
    ps.set_errors_throw_exceptions(False)
    yield
    ps.set_errors_throw_exceptions(True)


def test_default_raises():
    assert ps.get_errors_throw_exceptions() is True
    with pytest.raises(ValueError, match="points"):
        ps.register_point_cloud("p", [[0, 0, np.nan]])


def test_module_function_reports_and_returns_none(no_throw, caplog):
    with caplog.at_level(logging.ERROR, logger="sciscope"):
        assert ps.register_point_cloud("p", [[0, 0, np.nan]]) is None
    assert "register_point_cloud" in caplog.text and "'points'" in caplog.text
    assert ps.get_all_structures() == []
    assert ps.set_view_projection_mode("fisheye") is None


def test_methods_report_through_logger(no_throw, caplog):
    pc = ps.register_point_cloud("p", np.zeros((3, 3)))
    with caplog.at_level(logging.ERROR, logger="sciscope"):
        assert pc.set_radius(-1) is None
        assert pc.add_scalar_quantity("s", np.zeros(7)) is None
        q = pc.add_scalar_quantity("s", np.zeros(3))
        assert q.set_cmap("nope") is None
    text = caplog.text
    assert "set_radius" in text and "'values'" in text and "cmap" in text
    assert list(pc.quantities) == ["s"]
    # good calls still return their results
    assert ps.get_point_cloud("p") is pc


def test_nested_public_calls_keep_raising_inside():
    """Only the outermost public call catches: wrapped helpers still raise to callers."""
    from sciscope._errors import guard

    calls = []

    @guard
    def inner():
        raise ValueError("inner")

    @guard
    def outer():
        try:
            inner()
        except ValueError:
            calls.append("caught")
        return 1

    ps.set_errors_throw_exceptions(False)
    try:
        assert outer() == 1
    finally:
        ps.set_errors_throw_exceptions(True)
    assert calls == ["caught"]


def test_printed_without_log_handler(no_throw, capsys, monkeypatch):
    from sciscope import _errors

    monkeypatch.setattr(_errors._log, "hasHandlers", lambda: False)
    assert ps.look_at((0, 0, np.nan), (0, 0, 0)) is None
    assert "camera_location" in capsys.readouterr().err


def test_switch_validates_its_argument():
    with pytest.raises(TypeError, match="val"):
        ps.set_errors_throw_exceptions("no")


def test_wrapped_keeps_names_and_docs():
    assert ps.register_point_cloud.__name__ == "register_point_cloud"
    assert ps.PointCloud.set_radius.__doc__ == ps.PointCloud.set_radius.__wrapped__.__doc__


def test_reporting_switched_on_inside_a_call_applies_to_the_calls_after_it(caplog):
    """A callback run inside a public call (a UI callback inside show()) that turns
    reporting on gets it for its own public calls."""
    from sciscope._errors import guard

    results = []

    @guard
    def outer():
        ps.set_errors_throw_exceptions(False)
        results.append(ps.register_point_cloud("p", [[0, 0, np.nan]]))
        return "done"

    try:
        with caplog.at_level(logging.ERROR, logger="sciscope"):
            assert outer() == "done"
    finally:
        ps.set_errors_throw_exceptions(True)
    assert results == [None] and "'points'" in caplog.text
    assert not ps.has_point_cloud("p")
