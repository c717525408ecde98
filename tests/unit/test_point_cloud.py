"""PointCloud: positions, radius, render mode, radius quantity, position updates."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.options import Scaled
from sciscope.core.scene import scene

PTS = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [2.0, 0.0, 1.0], [0.5, 0.5, 0.5]])


@pytest.fixture
def pc():
    return ps.register_point_cloud("pc", PTS)


def test_positions(pc):
    assert pc.n_points() == 4
    assert pc.points.dtype == np.float32 and pc.points.shape == (4, 3)
    np.testing.assert_array_equal(pc.points, PTS)
    assert pc.element_counts() == {"points": 4}


def test_2d_points_get_z_zero():
    pc = ps.register_point_cloud("flat", PTS[:, :2])
    assert pc.points.shape == (4, 3)
    np.testing.assert_array_equal(pc.points[:, 2], 0.0)


def test_points_are_read_only_copies():
    src = PTS.copy()
    pc = ps.register_point_cloud("pc", src)
    src[0, 0] = 42.0
    assert pc.points[0, 0] == 0.0
    with pytest.raises(ValueError):
        pc.points[0, 0] = 1.0


@pytest.mark.parametrize(
    "points,exc",
    [
        (np.zeros((4, 4)), ValueError),
        (np.zeros((4, 1)), ValueError),
        (np.zeros(4), ValueError),
        ([[0.0, np.nan, 0.0]], ValueError),
        ([[0.0, np.inf, 0.0]], ValueError),
        ("points", TypeError),
        (None, TypeError),
        (np.ones((3, 3), dtype=complex), TypeError),
        (np.ones((3, 3), dtype=bool), TypeError),
        ([["a", "b", "c"]], TypeError),
    ],
)
def test_bad_points_raise_naming_points(points, exc):
    with pytest.raises(exc, match="'points'"):
        ps.register_point_cloud("bad", points)
    assert not ps.has_point_cloud("bad")


def test_defaults_match_polyscope(pc):
    assert pc.options.radius == Scaled(0.005, True)
    assert pc.get_point_render_mode() == "sphere"
    assert pc.get_material() == "clay"
    assert pc.get_transparency() == 1.0
    assert pc.is_enabled()


# --- radius ------------------------------------------------------------------------------


def test_set_radius_relative_and_absolute(pc):
    L = scene.length_scale
    pc.set_radius(0.01)
    assert pc.options.radius == Scaled(0.01, True)
    assert pc.options.radius.resolve(L) == pytest.approx(0.01 * L)
    pc.set_radius(0.25, relative=False)
    assert pc.options.radius == Scaled(0.25, False)
    assert pc.options.radius.resolve(L) == 0.25
    assert pc.options.radius.resolve(1000.0) == 0.25


def test_set_radius_validates(pc):
    pc.set_radius(0.02)
    with pytest.raises(ValueError, match="'rad'"):
        pc.set_radius(-1.0)
    with pytest.raises(TypeError, match="'rad'"):
        pc.set_radius("big")
    with pytest.raises(ValueError, match="'rad'"):
        pc.set_radius(float("nan"))
    with pytest.raises(TypeError, match="'relative'"):
        pc.set_radius(0.1, relative="no")
    assert pc.options.radius == Scaled(0.02, True)


def test_register_radius_is_relative():
    pc = ps.register_point_cloud("pc", PTS, radius=0.02)
    assert pc.options.radius == Scaled(0.02, True)


def test_get_radius_is_absolute_like_polyscope(pc):
    assert scene.length_scale == pytest.approx(4.1231, abs=1e-4)
    assert pc.get_radius() == pytest.approx(0.02062, abs=1e-5)


# --- render mode -------------------------------------------------------------------------


def test_point_render_mode(pc):
    v = pc.options.version("pipeline")
    pc.set_point_render_mode("quad")
    assert pc.get_point_render_mode() == "quad"
    assert pc.options.version("pipeline") == v + 1
    pc.set_point_render_mode("sphere")
    assert pc.get_point_render_mode() == "sphere"
    for bad in ("disk", "Sphere", None, 1):
        with pytest.raises(ValueError, match="'mode'"):
            pc.set_point_render_mode(bad)
    assert pc.get_point_render_mode() == "sphere"


# --- radius quantity -----------------------------------------------------------------------


def test_point_radius_quantity_autoscale(pc):
    vals = np.array([1.0, 2.0, 4.0, 0.0])
    pc.add_scalar_quantity("r", vals)
    pc.set_radius(0.01)
    pc.set_point_radius_quantity("r")
    L = scene.length_scale
    radii = pc.point_radii(L)
    np.testing.assert_allclose(radii, 0.01 * L * vals / 4.0, rtol=1e-6)
    assert pc.options.radius_quantity == "r" and pc.options.radius_autoscale


def test_point_radius_quantity_absolute_radius_autoscale(pc):
    vals = np.array([1.0, 2.0, 4.0, 0.0])
    pc.add_scalar_quantity("r", vals)
    pc.set_radius(0.5, relative=False)
    pc.set_point_radius_quantity("r", autoscale=True)
    np.testing.assert_allclose(pc.point_radii(123.0), 0.5 * vals / 4.0, rtol=1e-6)


def test_point_radius_quantity_without_autoscale_uses_raw_values(pc):
    vals = np.array([0.1, 0.2, 0.3, 0.4])
    pc.add_scalar_quantity("r", vals)
    pc.set_point_radius_quantity("r", autoscale=False)
    np.testing.assert_allclose(pc.point_radii(10.0), vals, rtol=1e-6)


def test_point_radius_quantity_nan_counts_as_zero(pc):
    pc.add_scalar_quantity("r", [1.0, np.nan, 2.0, 2.0])
    pc.set_point_radius_quantity("r")
    radii = pc.point_radii(1.0)
    assert radii[1] == 0.0
    assert radii.max() == pytest.approx(0.005)


def test_no_radius_quantity_gives_none(pc):
    assert pc.point_radii(1.0) is None
    pc.add_scalar_quantity("r", np.ones(4))
    pc.set_point_radius_quantity("r")
    pc.clear_point_radius_quantity()
    assert pc.point_radii(1.0) is None
    assert pc.options.radius_quantity is None


def test_removing_the_radius_quantity_clears_it(pc):
    pc.add_scalar_quantity("r", np.ones(4))
    pc.set_point_radius_quantity("r")
    pc.remove_quantity("r")
    assert pc.options.radius_quantity is None
    assert pc.point_radii(1.0) is None


def test_point_radius_quantity_errors(pc):
    pc.add_color_quantity("c", np.zeros((4, 3)))
    pc.add_scalar_quantity("neg", [-1.0, 0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="'nope'"):
        pc.set_point_radius_quantity("nope")
    with pytest.raises(ValueError, match="'quantity_name'"):
        pc.set_point_radius_quantity("c")
    with pytest.raises(ValueError, match="'quantity_name'"):
        pc.set_point_radius_quantity("neg")
    assert pc.options.radius_quantity is None


# --- position updates ---------------------------------------------------------------------


def test_update_point_positions_bumps_data_version(pc):
    v = pc.data_version
    new = PTS + 1.0
    pc.update_point_positions(new)
    assert pc.data_version == v + 1
    np.testing.assert_array_equal(pc.points, new)
    np.testing.assert_allclose(ps.get_bounding_box()[0], [1, 1, 1])


def test_update_point_positions_accepts_2d(pc):
    pc.update_point_positions(PTS[:, :2] * 2)
    np.testing.assert_array_equal(pc.points[:, 2], 0.0)


@pytest.mark.parametrize(
    "new",
    [PTS[:3], np.vstack([PTS, PTS]), np.zeros((4, 4)), [[0.0, np.nan, 0.0]] * 4, "pts"],
    ids=["fewer", "more", "four_columns", "nan", "string"],
)
def test_update_point_positions_bad_input_leaves_positions(pc, new):
    v = pc.data_version
    with pytest.raises((ValueError, TypeError), match="'new_positions'"):
        pc.update_point_positions(new)
    np.testing.assert_array_equal(pc.points, PTS)
    assert pc.data_version == v
    assert ps.get_length_scale() == pytest.approx(2.0 * math.sqrt(4.25))


# --- colors, transparency, material ----------------------------------------------------------


def test_option_setters_validate(pc):
    pc.set_color((0.1, 0.2, 0.3))
    assert pc.get_color() == pytest.approx((0.1, 0.2, 0.3))
    with pytest.raises(ValueError, match="'color'"):
        pc.set_color((0.1, 0.2))
    with pytest.raises(ValueError, match="'alpha'"):
        pc.set_transparency(1.5)
    with pytest.raises(ValueError, match="'mat'"):
        pc.set_material("chrome")
    with pytest.raises(TypeError, match="'new_val'"):
        pc.set_enabled("no")
    assert pc.get_color() == pytest.approx((0.1, 0.2, 0.3))
    assert pc.get_transparency() == 1.0
    assert pc.get_material() == "clay"
    pc.set_enabled(False)
    assert not pc.is_enabled()
    pc.set_enabled()
    assert pc.is_enabled()


@pytest.mark.parametrize("bad, match", [(np.nan, "finite"), (np.inf, "finite"),
                                        (1e39, "too large")])
def test_small_float64_positions_take_a_short_path_with_the_same_results(bad, match):
    from sciscope.core.validation import as_array
    from sciscope.structures.point_cloud import as_positions

    pts = np.asfortranarray(np.random.default_rng(0).normal(size=(50, 3)))
    fast = as_positions("points", pts)
    np.testing.assert_array_equal(fast, as_array("points", pts, (None, (2, 3)), np.float32))
    assert fast.dtype == np.float32 and fast.flags.c_contiguous
    assert not np.shares_memory(fast, pts)
    with pytest.raises(ValueError, match="49 entries"):
        as_positions("new_positions", pts, count=49)
    pts[7, 1] = bad
    with pytest.raises(ValueError, match=f"'points'.*{match}"):
        ps.register_point_cloud("c", pts)
    assert not ps.has_point_cloud("c")
