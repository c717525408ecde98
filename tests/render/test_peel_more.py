"""Transparency beyond structures: mode 'none' with transparency quantities, curve network
transparency quantities, render images and the ground in 'pretty' peeling."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import linear_of_srgb, srgb_u8_of_linear

pytestmark = pytest.mark.render

WHITE = np.array([255.0] * 3)


def _over(front, back, alpha: float) -> np.ndarray:
    """sRGB bytes of ``front`` with opacity ``alpha`` over ``back`` (blended linearly)."""
    lin = alpha * linear_of_srgb(np.asarray(front) / 255) + \
        (1 - alpha) * linear_of_srgb(np.asarray(back) / 255)
    return srgb_u8_of_linear(lin)


def _shot(transparent_bg: bool = False) -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=transparent_bg).astype(float)


def _front_view() -> None:
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 4), (0, 0, 0))


# --- transparency mode 'none' ---------------------------------------------------------------
@pytest.mark.parametrize("kind", ["points", "mesh"])
def test_mode_none_draws_transparency_quantities_opaque(offscreen_128, kind):
    if kind == "points":
        s = ps.register_point_cloud("s", np.array([[0.0, 0.0, 0.0]]), radius=0.4,
                                    material="flat", color=(1, 0, 0))
        s.set_radius(0.4, relative=False)
    else:
        v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
        s = ps.register_surface_mesh("s", v, [[0, 1, 2], [0, 2, 3]], material="flat",
                                     color=(1, 0, 0))
    _front_view()
    opaque = _shot(True)[64, 64]
    s.add_transparency_quantity("a", np.full(1 if kind == "points" else 4, 0.3),
                                enabled=True)
    assert ps.get_transparency_mode() == "pretty"
    blended = _shot(True)[64, 64]
    assert abs(blended[3] - 0.3 * 255) <= 3  # 'pretty': 30 % covered
    ps.set_transparency_mode("none")
    flat = _shot(True)[64, 64]
    assert np.abs(flat - opaque).max() <= 1  # fully covered, the same red
    ps.set_transparency_mode("simple")
    assert abs(_shot(True)[64, 64, 3] - 0.3 * 255) <= 3
