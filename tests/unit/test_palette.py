"""Default structure colors follow polyscope's getNextUniqueColor sequence."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.palette import _van_der_corput, next_unique_color, reset_palette

# polyscope 2.6.1, measured (3 decimals)
PS_COLORS = [
    (0.110, 0.388, 0.890),
    (0.890, 0.612, 0.110),
    (0.890, 0.110, 0.778),
    (0.110, 0.890, 0.222),
    (0.417, 0.110, 0.890),
    (0.583, 0.890, 0.110),
]


def test_van_der_corput_sequence():
    assert [_van_der_corput(i) for i in range(8)] == [
        0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875
    ]  # fmt: skip


def test_first_colors_match_polyscope():
    got = [next_unique_color() for _ in PS_COLORS]
    np.testing.assert_allclose(got, PS_COLORS, atol=6e-4)


def test_base_color_is_rgb_28_99_227():
    np.testing.assert_allclose(next_unique_color(), (28 / 255, 99 / 255, 227 / 255), atol=1e-9)


def test_reset_palette_restarts_the_sequence():
    a = next_unique_color()
    next_unique_color()
    reset_palette()
    assert next_unique_color() == pytest.approx(a)


def test_structures_take_successive_colors():
    pc = ps.register_point_cloud("a", np.zeros((2, 3)))
    mesh = ps.register_surface_mesh("m", np.eye(3), [[0, 1, 2]])
    pc2 = ps.register_point_cloud("b", np.zeros((2, 3)))
    np.testing.assert_allclose(pc.get_color(), PS_COLORS[0], atol=6e-4)
    np.testing.assert_allclose(mesh.get_color(), PS_COLORS[1], atol=6e-4)
    np.testing.assert_allclose(pc2.get_color(), PS_COLORS[2], atol=6e-4)


def test_user_color_overrides_the_palette():
    pc = ps.register_point_cloud("a", np.zeros((2, 3)), color=(1.0, 0.0, 0.0))
    assert pc.get_color() == (1.0, 0.0, 0.0)


def test_colors_made_in_blocks_equal_colorsys_one_by_one():
    import colorsys

    from sciscope.core.palette import _BASE_HSV

    h, s, v = _BASE_HSV
    reset_palette()
    for i in range(1_000):  # across several blocks, every hue sector
        assert next_unique_color() == colorsys.hsv_to_rgb((h + _van_der_corput(i)) % 1.0, s, v)
