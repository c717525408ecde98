"""Transparency modes on the real renderer: 'none', 'simple' (sorted) and 'pretty' (peeling)."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine

from .pixels import linear_of_srgb, srgb_u8_of_linear

pytestmark = pytest.mark.render


def _sphere(name: str, z: float, color, radius: float = 0.4, alpha: float = 1.0):
    pc = ps.register_point_cloud(name, np.array([[0.0, 0.0, z]]))
    pc.set_radius(radius, relative=False)
    pc.set_color(color)
    pc.set_material("flat")
    if alpha < 1.0:
        pc.set_transparency(alpha)
    return pc


def _plane(name: str, z: float, color, alpha: float = 1.0):
    v = np.array([[-1, -1, z], [1, -1, z], [1, 1, z], [-1, 1, z]], float)
    m = ps.register_surface_mesh(name, v, np.array([[0, 1, 2], [0, 2, 3]]))
    m.set_color(color)
    m.set_material("flat")
    if alpha < 1.0:
        m.set_transparency(alpha)
    return m


def _center() -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=False)[64, 64, :3].astype(float)


def _over(front, back, alpha: float) -> np.ndarray:
    """sRGB bytes of ``front`` with opacity ``alpha`` over ``back`` (blended linearly)."""
    lin = alpha * linear_of_srgb(front / 255) + (1 - alpha) * linear_of_srgb(back / 255)
    return srgb_u8_of_linear(lin)


def test_pretty_blends_transparent_sphere_over_opaque_one(offscreen_128):
    ps.set_ground_plane_mode("none")
    blue = _sphere("blue", 0.0, (0, 0, 1))
    red = _sphere("red", 0.6, (1, 0, 0))
    ps.look_at((0, 0, 4), (0, 0, 0))
    red_px = _center()
    red.set_enabled(False)
    blue_px = _center()
    red.set_enabled(True)
    red.set_transparency(0.5)
    assert ps.get_transparency_mode() == "pretty"  # switched from 'none'
    got = _center()
    assert np.abs(got - _over(red_px, blue_px, 0.5)).max() <= 4  # tone mapping: a few units
    assert get_engine().frame_graph.peel.layers_found >= 1  # peeled
    blue.set_enabled(False)  # the transparent sphere alone shows the background through it
    assert np.abs(_center() - _over(red_px, np.array([255.0] * 3), 0.5)).max() <= 4


def _nested(order: list[str], mode: str, passes: int = 8) -> np.ndarray:
    ps.remove_all_structures()
    ps.set_ground_plane_mode("none")
    specs = {"big": (0.5, (1, 0, 0)), "small": (0.25, (0, 0, 1))}
    for name in order:  # same center: the sort of 'simple' cannot tell them apart
        radius, color = specs[name]
        _sphere(name, 0.0, color, radius=radius, alpha=0.5)
    ps.set_transparency_mode(mode)
    ps.set_transparency_render_passes(passes)
    ps.look_at((0, 0, 4), (0, 0, 0))
    return _center()


def test_pretty_does_not_depend_on_registration_order(offscreen_128):
    a = _nested(["big", "small"], "pretty")
    b = _nested(["small", "big"], "pretty")
    assert np.abs(a - b).max() <= 1
    # front to back: half red, then half of the blue behind it, then the white background
    white = np.array([255.0] * 3)
    expect = _over(np.array([255.0, 0, 0]),
                   _over(np.array([0, 0, 255.0]), white, 0.5), 0.5)
    assert np.abs(a - expect).max() <= 8
    assert a[0] > a[2]  # red in front weighs more
    sa = _nested(["big", "small"], "simple")
    sb = _nested(["small", "big"], "simple")
    assert np.abs(sa - sb).max() > 20  # sorted by center: order decides the tie
    one = _nested(["big", "small"], "pretty", passes=1)  # the front layer only
    assert np.abs(one - _over(np.array([255.0, 0, 0]), white, 0.5)).max() <= 4


def test_transparent_points_and_mesh_are_peeled_together(offscreen_128):
    """A sphere poking through a transparent plane: in front of it at the center."""
    white = np.array([255.0] * 3)
    expect = _over(np.array([255.0, 0, 0]), _over(np.array([0, 255.0, 0]), white, 0.5), 0.5)
    results = {}
    for mode in ("pretty", "simple"):
        for order in (0, 1):
            ps.remove_all_structures()
            ps.set_ground_plane_mode("none")
            makers = [lambda: _plane("plane", 0.0, (0, 1, 0), alpha=0.5),
                      lambda: _sphere("pts", 0.0, (1, 0, 0), alpha=0.5)]
            for make in makers[::1 if order == 0 else -1]:
                make()
            ps.set_transparency_mode(mode)
            ps.look_at((0, 0, 4), (0, 0, 0))
            results[mode, order] = _center()
    for order in (0, 1):
        assert np.abs(results["pretty", order] - expect).max() <= 8
    assert np.abs(results["simple", 0] - results["simple", 1]).max() > 20


def test_mode_none_draws_transparent_structures_opaque(offscreen_128):
    ps.set_ground_plane_mode("none")
    _sphere("blue", 0.0, (0, 0, 1))
    red = _sphere("red", 0.6, (1, 0, 0))
    ps.look_at((0, 0, 4), (0, 0, 0))
    opaque = _center()
    red.set_transparency(0.3)
    ps.set_transparency_mode("none")
    assert np.abs(_center() - opaque).max() <= 1
    ps.set_transparency_mode("simple")
    assert np.abs(_center() - opaque).max() > 40


def test_pretty_covers_every_structure_type(offscreen_128):
    """Curves, vectors and volume grids draw in the peeling passes too."""
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 4), (0, 0, 0))
    nodes = np.array([[-1, 0, 0], [1, 0, 0]], float)
    cn = ps.register_curve_network("c", nodes, np.array([[0, 1]]))
    cn.set_radius(0.1, relative=False)
    pc = ps.register_point_cloud("v", np.array([[0.0, -0.6, 0.0]]))
    pc.set_radius(0.05, relative=False)
    pc.add_vector_quantity("dir", np.array([[0.0, 1.2, 0.0]]), enabled=True,
                           vectortype="ambient")
    grid = ps.register_volume_grid("g", (4, 4, 4), (-0.3, 0.4, -0.3), (0.3, 1.0, 0.3))
    shown = {}
    for mode in ("none", "pretty"):
        for s in (cn, pc, grid):
            s.set_transparency(0.4)
        ps.set_transparency_mode(mode)
        shown[mode] = ps.screenshot_to_buffer(transparent_bg=False)[..., :3].astype(float)
    assert get_engine().frame_graph.peel.layers_found >= 1
    for row, col in ((64, 30), (64, 64), (40, 64)):  # curve, vector, grid
        opaque, peeled = shown["none"][row, col], shown["pretty"][row, col]
        assert opaque.min() < 200  # something is drawn there
        assert peeled.mean() > opaque.mean() + 15  # and lets the white background through


@pytest.mark.parametrize("kind", ["volume_mesh", "sparse_grid", "isosurface"])
def test_pretty_peels_volume_structures_over_an_opaque_backdrop(offscreen_128, kind):
    """A transparent volume structure in front of a red wall: both show, in every mode."""
    ps.set_ground_plane_mode("none")
    wall = np.array([[-2, -2, -1], [2, -2, -1], [2, 2, -1], [-2, 2, -1]], float)
    ps.register_surface_mesh("wall", wall, [[0, 1, 2, 3]], color=(1.0, 0.0, 0.0),
                             material="flat")
    if kind == "volume_mesh":
        corners = np.array([[x, y, z] for z in (-0.4, 0.4) for y in (-0.4, 0.4)
                            for x in (-0.4, 0.4)])
        s = ps.register_volume_mesh("s", corners, hexes=np.array([[0, 1, 3, 2, 4, 5, 7, 6]]),
                                    color=(0.0, 0.0, 1.0), material="flat")
    elif kind == "sparse_grid":
        s = ps.register_sparse_volume_grid("s", (-0.4, -0.4, -0.4), (0.4, 0.4, 0.4),
                                           np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0],
                                                     [1, 1, 0]]))
        s.set_color((0.0, 0.0, 1.0))
        s.set_material("flat")
    else:
        grid = ps.register_volume_grid("g", (12, 12, 12), (-0.6, -0.6, -0.6), (0.6, 0.6, 0.6))
        x = np.linspace(-0.6, 0.6, 12)
        dist = np.linalg.norm(np.stack(np.meshgrid(x, x, x, indexing="ij"), -1), axis=-1)
        q = grid.add_scalar_quantity("d", dist, defined_on="nodes", enabled=True)
        q.set_isosurface_level(0.45)
        q.set_isosurface_viz_enabled(True)
        q.set_slice_planes_affect_isosurface(False)
        s = grid
    ps.look_at((0, 0, 4), (0, 0, 0))
    s.set_transparency(0.5)
    center = {}
    for mode in ("none", "simple", "pretty"):
        ps.set_transparency_mode(mode)
        center[mode] = ps.screenshot_to_buffer(transparent_bg=False)[64, 64, :3].astype(int)
    assert center["none"][0] < 60  # opaque: the structure hides the red wall
    for mode in ("simple", "pretty"):
        assert center[mode][0] > 100, (mode, center)  # the wall shows through
        assert center[mode][2] > 60, (mode, center)  # and the structure too
