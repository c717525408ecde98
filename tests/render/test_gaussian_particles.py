"""Gaussian particles on the real renderer: blend, footprint, anisotropy, sorting, SH."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine

from .pixels import linear_of_srgb, ortho_radius_px, srgb_u8_of_linear

pytestmark = pytest.mark.render

SIZE = 129  # odd: the view axis hits the center of pixel 64
MID = SIZE // 2
RED = np.array([1.0, 0.2, 0.2])
WHITE = np.ones(3)


@pytest.fixture
def view():
    ps.set_window_size(SIZE, SIZE)
    ps.set_ground_plane_mode("none")
    ps.set_white_level(1.0)  # the tone map is then the identity: blends are exact


def _gaussians(means, scales, colors, opacities, quats=None, name="g", **kw):
    means = np.asarray(means, float).reshape(-1, 3)
    n = len(means)
    quats = np.tile([1.0, 0, 0, 0], (n, 1)) if quats is None else np.asarray(quats, float)
    return ps.register_gaussian_particles(
        name, means=means, quats=quats.reshape(n, 4),
        scales=np.broadcast_to(np.asarray(scales, float), (n, 3)).copy(),
        opacities=np.broadcast_to(np.asarray(opacities, float), (n,)).copy(),
        colors=np.asarray(colors, float).reshape(n, *np.shape(colors)[-2:])
        if "sh_degree" in kw else np.broadcast_to(colors, (n, 3)).copy(), **kw)


def _image() -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=False)[..., :3].astype(float)


def _over(color, alpha, back=WHITE) -> np.ndarray:
    """8-bit sRGB of ``color`` with ``alpha`` over ``back`` (sciscope blends linearly)."""
    return srgb_u8_of_linear(alpha * linear_of_srgb(color) + (1 - alpha) * linear_of_srgb(back))


def _alpha_of(pixels: np.ndarray, color=RED, channel: int = 1) -> np.ndarray:
    """Invert the blend over white in one channel: the alpha each pixel shows."""
    lin = linear_of_srgb(pixels[..., channel] / 255)
    c = linear_of_srgb(color[channel])
    return (1.0 - lin) / (1.0 - c)


def _crossing(profile: np.ndarray, level: float) -> float:
    """Pixels from MID to where ``profile`` (from MID outwards) falls below ``level``."""
    i = int(np.argmax(profile < level))
    a, b = profile[i - 1], profile[i]
    return i - 1 + (a - level) / (a - b)


def _sigma_px(sigma: float, distance: float) -> float:
    """Projected, dilated standard deviation of a Gaussian on the view axis."""
    focal = (SIZE / 2) / math.tan(math.radians(45.0) / 2)
    return math.sqrt((focal * sigma / distance) ** 2 + 0.3)


def test_center_blends_color_and_opacity_and_footprint_matches_sigma(view):
    _gaussians([0, 0, 0], 0.1, RED, 0.8)
    ps.look_at((0, 0, 3), (0, 0, 0))
    img = _image()
    assert np.abs(img[MID, MID] - _over(RED, 0.8)).max() <= 3
    sigma = _sigma_px(0.1, 3.0)
    for level in (0.4, 0.1):
        expect = sigma * math.sqrt(2 * math.log(0.8 / level))
        for profile in (img[MID, MID:], img[MID, MID::-1], img[MID:, MID]):
            assert _crossing(_alpha_of(profile), level) == pytest.approx(expect, abs=1.0)


def test_orthographic_footprint_matches_sigma(view):
    _gaussians([0, 0, 0], 0.1, RED, 0.8)
    ps.set_length_scale(1.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 3), (0, 0, 0))
    img = _image()
    sigma = math.sqrt(ortho_radius_px(0.1, 1.0, 45.0, SIZE) ** 2 + 0.3)
    expect = sigma * math.sqrt(2 * math.log(0.8 / 0.2))
    assert _crossing(_alpha_of(img[MID, MID:]), 0.2) == pytest.approx(expect, abs=1.0)


def _extents(img: np.ndarray) -> tuple[float, float]:
    """Half widths (pixels) of the footprint along the center row and column."""
    a = _alpha_of(img)
    return _crossing(a[MID, MID:], 0.2), _crossing(a[MID:, MID], 0.2)


def test_anisotropic_gaussian_is_elongated_along_its_screen_axis(view):
    g = _gaussians([0, 0, 0], [0.3, 0.05, 0.05], RED, 0.9)
    ps.look_at((0, 0, 3), (0, 0, 0))  # world x is screen right, y is up
    wide, tall = _extents(_image())
    assert wide == pytest.approx(_sigma_px(0.3, 3.0) * math.sqrt(2 * math.log(4.5)), abs=1.0)
    assert wide > 4 * tall
    # 90 degrees about z (wxyz, not normalized): the long axis turns to screen up.
    g.remove()
    _gaussians([0, 0, 0], [0.3, 0.05, 0.05], RED, 0.9, quats=[2.0, 0, 0, 2.0])
    wide, tall = _extents(_image())
    assert tall > 4 * wide


def test_nearer_gaussian_is_on_top_from_both_sides(view):
    blue = np.array([0.1, 0.2, 1.0])
    # The far one first in the arrays from the first view.
    _gaussians([[0, 0, -0.3], [0, 0, 0.3]], 0.15, np.array([blue, RED]), 0.95)
    ps.look_at((0, 0, 3), (0, 0, 0))
    front = _image()[MID, MID]
    ps.look_at((0, 0, -3), (0, 0, 0))
    back = _image()[MID, MID]
    # The nearer color's, at its opacity, over the farther one's over white.
    np.testing.assert_allclose(front, _over(RED, 0.95, _over(blue, 0.95) / 255), atol=3)
    np.testing.assert_allclose(back, _over(blue, 0.95, _over(RED, 0.95) / 255), atol=3)
    # The order is kept while the view stays.
    renderer = next(r for r in get_engine().frame_graph.renderers.values()
                    if r.structure.name == "g")
    sorts = renderer.stats["sorts"]
    _image()
    assert renderer.stats["sorts"] == sorts


def test_sh_degree_one_colors_change_with_the_view_direction(view):
    c1 = 0.4886025119029199
    coeffs = np.zeros((1, 4, 3))
    coeffs[0, 3, 0] = 0.8  # the x basis (-c1 x) in red
    _gaussians([0, 0, 0], 0.1, coeffs, 1.0, sh_degree=1)
    ps.look_at((3, 0, 0), (0, 0, 0))  # looking down -x: the direction to the mean is -x
    from_plus_x = _image()[MID, MID]
    ps.look_at((-3, 0, 0), (0, 0, 0))
    from_minus_x = _image()[MID, MID]
    np.testing.assert_allclose(from_plus_x, _over([0.5 + c1 * 0.8, 0.5, 0.5], 0.999), atol=3)
    np.testing.assert_allclose(from_minus_x, _over([0.5 - c1 * 0.8, 0.5, 0.5], 0.999),
                               atol=3)


def test_degree_zero_color_is_half_plus_c0_times_the_coefficient(view):
    coeffs = np.array([[[0.9, -0.5, 3.0]]])  # blue clamps to 1
    _gaussians([0, 0, 0], 0.1, coeffs, 1.0, sh_degree=0)
    ps.look_at((0, 0, 3), (0, 0, 0))
    expect = np.clip(0.5 + 0.28209479177387814 * coeffs[0, 0], 0, 1)
    np.testing.assert_allclose(_image()[MID, MID], _over(expect, 0.999), atol=3)


@pytest.mark.parametrize("mode", ["none", "simple", "pretty"])
def test_depth_tested_against_the_opaque_scene_in_every_mode(view, mode):
    ps.set_transparency_mode(mode)
    plane = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    mesh = ps.register_surface_mesh("plane", plane, np.array([[0, 1, 2], [0, 2, 3]]))
    mesh.set_color((0.0, 1.0, 0.0))
    mesh.set_material("flat")
    ps.look_at((0, 0, 3), (0, 0, 0))
    plane_px = _image()[MID, MID]
    g = _gaussians([0, 0, -0.5], 0.1, RED, 0.9)  # behind the plane: hidden
    np.testing.assert_allclose(_image()[MID, MID], plane_px, atol=1)
    g.remove()
    _gaussians([0, 0, 0.5], 0.1, RED, 0.9)  # in front: blended over it
    np.testing.assert_allclose(_image()[MID, MID], _over(RED, 0.9, plane_px / 255), atol=3)


def test_arrays_over_one_storage_binding_are_refused_at_registration(view, monkeypatch):
    """Refused by register_gaussian_particles, not by every frame: the scene keeps the
    Gaussians it had and still draws."""
    from sciscope.render import resources

    _gaussians([0, 0, 0], 0.2, RED, 0.8)
    before = _image()
    monkeypatch.setattr(resources, "STORAGE_BINDING_LIMIT", 40 * 32)  # 40 covariances
    with pytest.raises(ValueError, match="more than this GPU binds at once"):
        _gaussians(np.zeros((41, 3)), 0.2, RED, 0.8, name="big")
    assert not ps.has_gaussian_particles("big")
    _gaussians(np.zeros((40, 3)), 0.2, RED, 0.8, name="fits")
    ps.remove_gaussian_particles("fits")
    np.testing.assert_array_equal(_image(), before)
