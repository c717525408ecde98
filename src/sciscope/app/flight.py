"""Smooth camera flights (``look_at(..., fly_to=True)``): the window interpolates the camera
from where it is to the requested view over :data:`FLIGHT_TIME_S`, drawing every frame.

Without an open window there are no frames to fly through, so the camera jumps at once.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ..core import navigation
from ..core.scene import scene

FLIGHT_TIME_S = 0.4
"""Duration of a flight, polyscope's."""


class _Flight:
    def __init__(self, start_view: np.ndarray, start_center: np.ndarray,
                 end_view: np.ndarray, end_center: np.ndarray, duration: float):
        self.start_view, self.start_center = start_view, start_center
        self.end_view, self.end_center = end_view, end_center
        self.duration = duration
        self.t0 = time.perf_counter()


class _FlightState:
    flight: _Flight | None = None


_state = _FlightState()


def _window_open() -> bool:
    from . import window

    return window.is_window_open()


def fly_from(start_view: Any, start_center: Any, duration: float = FLIGHT_TIME_S) -> bool:
    """The camera was just set to its target view: fly there from ``start_view`` /
    ``start_center`` instead. Returns False (camera left at the target) without a window."""
    cam = scene.camera
    if not _window_open() or duration <= 0:
        _state.flight = None
        return False
    end_view, end_center = cam.view.copy(), np.asarray(cam.view_center, float).copy()
    _state.flight = _Flight(np.array(start_view, float), np.array(start_center, float),
                            end_view, end_center, float(duration))
    cam.set_view(_state.flight.start_view)
    cam.view_center = _state.flight.start_center.copy()
    from . import window

    canvas = window.get_canvas()
    if canvas is not None:
        canvas.request_draw()
    return True


def flying() -> bool:
    """Whether a flight is under way."""
    return _state.flight is not None


def cancel() -> None:
    """Stop the flight where the camera is (user input takes over)."""
    _state.flight = None


def finish() -> None:
    """Put the camera at the flight's target now."""
    f = _state.flight
    if f is not None:
        _state.flight = None
        scene.camera.set_view(f.end_view)
        scene.camera.view_center = f.end_center.copy()


def advance(now: float | None = None) -> bool:
    """Move the camera along the flight for this frame; True while it goes on."""
    f = _state.flight
    if f is None:
        return False
    now = time.perf_counter() if now is None else now
    t = (now - f.t0) / f.duration
    if t >= 1.0:
        finish()
        return False
    s = t * t * (3.0 - 2.0 * t)  # ease in and out
    cam = scene.camera
    cam.set_view(navigation.interpolate_view(f.start_view, f.end_view, s))
    cam.view_center = (1.0 - s) * f.start_center + s * f.end_center
    return True
