"""Screen-space ambient occlusion: concave corners darken, flat faces do not, every type."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import save_on_failure, world_to_pixel

pytestmark = pytest.mark.render

SIZE = 256


def _pixel(p) -> tuple[int, int]:
    """(row, column) of world point p in the current view."""
    x, y = world_to_pixel(p)
    return int(y), int(x)


def _luminance(img: np.ndarray, rc: tuple[int, int], half: int = 1) -> float:
    r, c = rc
    patch = img[r - half:r + half + 1, c - half:c + half + 1, :3].astype(float)
    return float(patch.mean())


def _off_and_on(**options) -> tuple[np.ndarray, np.ndarray]:
    ps.set_SSAO_enabled(False)
    off = ps.screenshot_to_buffer(transparent_bg=False)
    ps.set_SSAO_enabled(True)
    for name, value in options.items():
        getattr(ps, f"set_SSAO_{name}")(value)
    on = ps.screenshot_to_buffer(transparent_bg=False)
    return off, on


def _open_box_corner() -> None:
    """A floor (y = 0) and two walls (x = 0, z = 0) of side 2 meeting at the origin."""
    verts = np.array([[0, 0, 0], [2, 0, 0], [2, 0, 2], [0, 0, 2], [0, 2, 0], [0, 2, 2],
                      [2, 2, 0]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 5], [0, 5, 4], [0, 4, 6], [0, 6, 1]])
    ps.register_surface_mesh("corner", verts, faces, color=(0.8, 0.8, 0.8))
    ps.set_ground_plane_mode("none")
    ps.look_at((3.5, 3.0, 3.5), (0.5, 0.5, 0.5))


def test_concave_corner_darkens_more_than_a_flat_face(offscreen_256, artifacts_dir):
    _open_box_corner()
    off, on = _off_and_on(strength=2.0)
    corner = _pixel((0.06, 0.0, 0.06))  # on the floor, next to both walls
    crease = _pixel((1.0, 0.0, 0.04))  # on the floor, next to one wall
    flat = _pixel((1.3, 0.0, 1.3))  # the middle of the floor
    ratios = {name: _luminance(on, rc) / _luminance(off, rc)
              for name, rc in (("corner", corner), ("crease", crease), ("flat", flat))}
    if not (ratios["corner"] < 0.87 and ratios["crease"] < 0.9 and ratios["flat"] > 0.98):
        save_on_failure(np.concatenate([off, on], 1), artifacts_dir, "ssao_corner")
    assert ratios["corner"] < ratios["crease"] < ratios["flat"]
    assert ratios["corner"] < 0.87 and ratios["crease"] < 0.9
    assert ratios["flat"] > 0.98


def test_strength_zero_and_disabled_leave_the_image_unchanged(offscreen_256):
    _open_box_corner()
    off, zero = _off_and_on(strength=0.0)
    # Without SSAO the frame is drawn into the output directly (no composite pass): the
    # same picture up to the rounding of the sRGB encoding.
    assert np.abs(off.astype(int) - zero.astype(int)).max() <= 1
    ps.set_SSAO_strength(2.0)
    stronger = ps.screenshot_to_buffer(transparent_bg=False)
    ps.set_SSAO_strength(1.0)
    normal = ps.screenshot_to_buffer(transparent_bg=False)
    corner = _pixel((0.06, 0.0, 0.06))
    assert _luminance(stronger, corner) < _luminance(normal, corner) - 5


def test_radius_widens_the_darkened_band(offscreen_256):
    _open_box_corner()
    off, small = _off_and_on(radius=0.02)
    ps.set_SSAO_radius(0.1)
    large = ps.screenshot_to_buffer(transparent_bg=False)
    band = _pixel((1.0, 0.0, 0.15))  # 0.15 from the wall: beyond 0.02 L, within 0.1 L
    assert _luminance(small, band) / _luminance(off, band) > 0.99
    assert _luminance(large, band) / _luminance(off, band) < 0.985


def _backdrop() -> None:
    """A light 6 x 6 wall in the plane z = 0, seen head-on from z = 4."""
    verts = np.array([[-3, -3, 0], [3, -3, 0], [3, 3, 0], [-3, 3, 0]], float)
    ps.register_surface_mesh("wall", verts, [[0, 1, 2, 3]], color=(0.9, 0.9, 0.9))
    ps.set_ground_plane_mode("none")


def _add_occluder(kind: str) -> None:
    """A structure just in front of the wall, around the wall's center."""
    z = 0.12
    if kind == "points":
        pc = ps.register_point_cloud("s", np.array([[0.0, 0.0, z + 0.1]]))
        pc.set_radius(0.1, relative=False)
    elif kind == "curve":
        nodes = np.array([[-0.5, 0.0, z], [0.5, 0.0, z]])
        ps.register_curve_network("s", nodes, np.array([[0, 1]]), radius=0.08)
        ps.get_curve_network("s").set_radius(0.08, relative=False)
    elif kind == "mesh":
        verts = np.array([[-0.3, -0.3, z], [0.3, -0.3, z], [0.3, 0.3, z], [-0.3, 0.3, z],
                          [-0.3, -0.3, z + 0.4], [0.3, -0.3, z + 0.4], [0.3, 0.3, z + 0.4],
                          [-0.3, 0.3, z + 0.4]])
        faces = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6],
                 [3, 0, 4, 7]]
        ps.register_surface_mesh("s", verts, faces)
    elif kind == "volume":
        corners = np.array([[x, y, zz] for zz in (z, z + 0.4) for y in (-0.3, 0.3)
                            for x in (-0.3, 0.3)])
        ps.register_volume_mesh("s", corners, hexes=np.array([[0, 1, 3, 2, 4, 5, 7, 6]]))
    elif kind == "grid":
        grid = ps.register_volume_grid("s", (2, 2, 2), (-0.3, -0.3, z), (0.3, 0.3, z + 0.4))
        grid.add_scalar_quantity("v", np.ones(8), defined_on="nodes", enabled=True)
    elif kind == "vectors":
        pc = ps.register_point_cloud("s", np.array([[-0.4, 0.0, z + 0.05]]), radius=0.0001)
        pc.set_radius(0.0001, relative=False)
        pc.add_vector_quantity("v", np.array([[1.0, 0.0, 0.0]]), enabled=True,
                               vectortype="ambient", radius=0.05)
    else:
        raise AssertionError(kind)


@pytest.mark.parametrize("kind", ["points", "curve", "mesh", "volume", "grid", "vectors"])
def test_every_structure_type_casts_occlusion_on_a_wall_behind_it(offscreen_256, kind,
                                                                  artifacts_dir):
    _backdrop()
    _add_occluder(kind)
    ps.look_at((0.0, 0.0, 4.0), (0.0, 0.0, 0.0))
    off, on = _off_and_on()
    far = _pixel((1.2, 1.2, 0.0))  # the wall far from the structure
    wall = off[far].astype(int)
    # Walk down from the structure's center to the first pixel of bare wall under it.
    row, col = _pixel((0.0, 0.0, 0.0))
    while np.abs(off[row, col].astype(int) - wall).max() > 1:
        row += 1
    near = (row + 2, col)
    near_ratio = _luminance(on, near) / _luminance(off, near)
    far_ratio = _luminance(on, far) / _luminance(off, far)
    if not (near_ratio < 0.95 and far_ratio > 0.99):
        save_on_failure(np.concatenate([off, on], 1), artifacts_dir, f"ssao_cast_{kind}")
    assert near_ratio < 0.95
    assert far_ratio > 0.99


@pytest.mark.parametrize("kind", ["points", "curve"])
def test_ray_cast_points_and_tubes_receive_occlusion_in_their_crease(offscreen_256, kind,
                                                                     artifacts_dir):
    """Two touching spheres (tubes): the crease between them darkens, their fronts do not."""
    r = 0.3
    if kind == "points":
        ps.register_point_cloud("s", np.array([[-r, 0, 0], [r, 0, 0]]), radius=r)
        ps.get_point_cloud("s").set_radius(r, relative=False)
    else:
        nodes = np.array([[-r, -1.0, 0], [-r, 1.0, 0], [r, -1.0, 0], [r, 1.0, 0]])
        ps.register_curve_network("s", nodes, np.array([[0, 1], [2, 3]]))
        ps.get_curve_network("s").set_radius(r, relative=False)
    ps.set_ground_plane_mode("none")
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    off, on = _off_and_on(radius=0.1)
    row, center = _pixel((0.0, 0.0, 0.0))
    front = _pixel((r, 0.0, r))  # the right body's point nearest the camera
    # the darkest spot near the contact line (a few pixels either side of it)
    crease_ratio = min(_luminance(on, (row, c)) / _luminance(off, (row, c))
                       for c in range(center - 6, center + 7))
    front_ratio = _luminance(on, front) / _luminance(off, front)
    if not (crease_ratio < 0.9 and front_ratio > 0.98):
        save_on_failure(np.concatenate([off, on], 1), artifacts_dir, f"ssao_crease_{kind}")
    assert crease_ratio < 0.9
    assert front_ratio > 0.98


def test_ssao_with_ssaa_and_orthographic_projection(offscreen_256):
    _open_box_corner()
    ps.set_SSAA_factor(2)
    ps.set_view_projection_mode("orthographic")
    off, on = _off_and_on(strength=2.0)
    corner, flat = _pixel((0.06, 0.0, 0.06)), _pixel((1.3, 0.0, 1.3))
    assert _luminance(on, corner) / _luminance(off, corner) < 0.9
    assert _luminance(on, flat) / _luminance(off, flat) > 0.98


def test_options_round_trip_and_bad_input():
    ps.set_SSAO_radius(0.1)
    ps.set_SSAO_strength(1.5)
    ps.set_SSAO_sample_count(32)
    ps.set_SSAO_enabled(True)
    assert (ps.get_SSAO_radius(), ps.get_SSAO_strength(), ps.get_SSAO_sample_count(),
            ps.get_SSAO_enabled()) == (0.1, 1.5, 32, True)
    for call, bad, arg in ((ps.set_SSAO_radius, -1.0, "radius"),
                           (ps.set_SSAO_strength, -0.5, "strength"),
                           (ps.set_SSAO_sample_count, 0, "n"),
                           (ps.set_SSAO_sample_count, 65, "n")):
        with pytest.raises(ValueError, match=arg):
            call(bad)
    with pytest.raises(TypeError, match="enabled"):
        ps.set_SSAO_enabled("yes")
    assert ps.get_SSAO_sample_count() == 32


def test_gamma_brightens_mid_tones_and_keeps_the_default_picture(offscreen_256):
    _open_box_corner()
    default = ps.screenshot_to_buffer(transparent_bg=False)
    ps.set_gamma(2.2)
    assert np.array_equal(ps.screenshot_to_buffer(transparent_bg=False), default)
    ps.set_gamma(3.0)
    brighter = ps.screenshot_to_buffer(transparent_bg=False)
    flat = _pixel((1.3, 0.0, 1.3))
    assert _luminance(brighter, flat) > _luminance(default, flat) + 10
    assert ps.get_gamma() == 3.0
    with pytest.raises(ValueError, match="'g'"):
        ps.set_gamma(0.0)
