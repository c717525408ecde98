"""Bad input through a rendered scene: every rejected call of the table in
tests/unit/test_bad_input_table.py leaves the next frame identical; legitimate unusual
input (lists, float16/int, Fortran-ordered, strided, empty, mixed polygons, NaN scalars)
is accepted and rendered."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from tests.unit.test_bad_input_table import CASES, GOOD, V, _ids, _scene, _snapshot

pytestmark = pytest.mark.render


@pytest.fixture
def offscreen_64():
    ps.set_window_size(64, 64)
    return 64, 64


@pytest.mark.parametrize("label,call,exc,word", CASES, ids=_ids(CASES))
def test_bad_call_leaves_frame_identical(offscreen_64, label, call, exc, word):
    if label.startswith("screenshot"):
        pytest.skip("screenshot cases render themselves; covered in the unit table")
    structures = _scene()
    before_img = ps.screenshot_to_buffer()
    before = _snapshot()
    with pytest.raises(exc):
        call(structures)
    assert _snapshot() == before
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before_img)


def _big_point(points):
    pc = ps.register_point_cloud("x", points, radius=0.2, material="flat", color=(1, 0, 0))
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0.5, 0.5, 5), (0.5, 0.5, 0))
    return pc


REFERENCE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float64)
SAME = [
    ("list", REFERENCE.tolist()),
    ("float16", REFERENCE.astype(np.float16)),
    ("int32", REFERENCE.astype(np.int32)),
    ("fortran", np.asfortranarray(REFERENCE)),
    ("strided", np.repeat(REFERENCE, 2, axis=0)[::2]),
    ("column view", np.hstack([REFERENCE, REFERENCE])[:, :3]),
]


@pytest.mark.parametrize("label,points", SAME, ids=[s[0] for s in SAME])
def test_unusual_positions_render_like_float64(offscreen_64, label, points):
    _big_point(REFERENCE)
    ref = ps.screenshot_to_buffer()
    assert (ref[..., 3] > 0).sum() > 50
    ps.remove_all_structures()
    _big_point(points)
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), ref)


@pytest.mark.parametrize("label,points", GOOD, ids=[g[0] for g in GOOD])
def test_unusual_input_renders(offscreen_64, label, points):
    pc = ps.register_point_cloud("x", points)
    pc.add_scalar_quantity("s", np.full(len(points), np.nan), enabled=True)
    img = ps.screenshot_to_buffer()
    assert img.shape == (64, 64, 4)


def test_empty_structures_render(offscreen_64):
    ps.set_ground_plane_mode("none")  # the ground shows up with any structure
    empty = ps.screenshot_to_buffer()
    ps.register_point_cloud("p", np.zeros((0, 3)))
    ps.register_curve_network("c", np.zeros((0, 3)), np.zeros((0, 2), int))
    ps.register_surface_mesh("m", np.zeros((0, 3)), np.zeros((0, 3), int))
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), empty)


def test_mixed_degree_polygons_render(offscreen_64):
    verts = np.vstack([V, [[2, 0.5, 0]]])
    ps.register_surface_mesh("m", verts, [[0, 1, 2, 3], [1, 4, 2]], material="flat")
    ps.look_at((1, 0.5, 5), (1, 0.5, 0))
    img = ps.screenshot_to_buffer()
    covered = img[..., 3] > 127
    # the quad covers x in [0, 1] (pixels ~17..32), the triangle x in [1, 2] at mid height
    assert covered[32, 20:30].all() and covered[32, 34:44].all()
    assert not covered[32, :10].any() and not covered[32, 54:].any()


def test_nan_scalar_shows_missing_color(offscreen_64):
    pc = _big_point([[0.5, 0.5, 0.0]])
    q = pc.add_scalar_quantity("s", [np.nan], enabled=True)
    q.set_missing_color((0.0, 1.0, 0.0))
    r, g, b, a = ps.screenshot_to_buffer()[32, 32].astype(int)
    assert a > 200 and g > 200 and r < 60 and b < 60
