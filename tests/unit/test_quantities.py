"""Scalar and color quantities on point clouds and surface meshes."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.quantities import ColorQuantity, ScalarQuantity

SQ_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
TRIS = np.array([[0, 1, 2], [0, 2, 3]])
# counts: vertices 4, faces 2, edges 5, halfedges 6, corners 6
COUNTS = {"vertices": 4, "faces": 2, "edges": 5, "halfedges": 6, "corners": 6}


@pytest.fixture
def pc():
    return ps.register_point_cloud("pc", np.arange(15, dtype=float).reshape(5, 3))


@pytest.fixture
def mesh():
    return ps.register_surface_mesh("mesh", SQ_V, TRIS)


# --- scalar: locations ----------------------------------------------------------------


def test_scalar_on_points(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0))
    assert isinstance(q, ScalarQuantity)
    assert q.defined_on == "points"
    assert q.values.dtype == np.float32 and q.values.shape == (5,)
    assert pc.quantities["s"] is q
    assert pc.get_quantity("s") is q and pc.has_quantity("s")
    assert q.structure is pc
    assert not q.is_enabled()


def test_scalar_on_points_explicit_defined_on(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0), defined_on="points")
    assert q.defined_on == "points"


@pytest.mark.parametrize("loc", list(COUNTS))
def test_scalar_on_each_mesh_location(mesh, loc):
    n = COUNTS[loc]
    q = mesh.add_scalar_quantity(f"s_{loc}", np.linspace(0, 1, n), defined_on=loc)
    assert q.defined_on == loc
    assert q.values.shape == (n,)
    # one too many or too few is rejected
    for bad in (n - 1, n + 1):
        with pytest.raises(ValueError, match="'values'"):
            mesh.add_scalar_quantity("bad", np.zeros(bad), defined_on=loc)
    assert set(mesh.quantities) == {f"s_{loc}"}


def test_mesh_scalar_defaults_to_vertices(mesh):
    assert mesh.add_scalar_quantity("s", np.zeros(4)).defined_on == "vertices"


def test_scalar_wrong_length_raises(pc):
    with pytest.raises(ValueError, match="'values'"):
        pc.add_scalar_quantity("s", np.zeros(4))
    with pytest.raises(ValueError, match="'values'"):
        pc.add_scalar_quantity("s", np.zeros((5, 2)))
    assert len(pc.quantities) == 0


@pytest.mark.parametrize("loc", ["cells", "nodes", "texture", "Vertices", 3])
def test_unknown_defined_on_raises(mesh, loc):
    with pytest.raises(ValueError, match="'defined_on'"):
        mesh.add_scalar_quantity("s", np.zeros(4), defined_on=loc)
    with pytest.raises(ValueError, match="'defined_on'"):
        mesh.add_color_quantity("c", np.zeros((4, 3)), defined_on=loc)
    assert len(mesh.quantities) == 0


def test_point_cloud_rejects_mesh_locations(pc):
    with pytest.raises(ValueError, match="'defined_on'"):
        pc.add_scalar_quantity("s", np.zeros(5), defined_on="vertices")


def test_unknown_kwarg_raises_type_error_naming_it(pc):
    with pytest.raises(TypeError, match="not_an_option"):
        pc.add_scalar_quantity("s", np.zeros(5), not_an_option=3)
    with pytest.raises(TypeError, match="also_bad"):
        pc.add_color_quantity("c", np.zeros((5, 3)), also_bad=True)
    assert len(pc.quantities) == 0


def test_bad_cmap_raises_value_error(pc):
    with pytest.raises(ValueError, match="'cmap'"):
        pc.add_scalar_quantity("s", np.zeros(5), cmap="not-a-colormap-name")
    with pytest.raises(TypeError, match="'cmap'"):
        pc.add_scalar_quantity("s", np.zeros(5), cmap=3)
    q = pc.add_scalar_quantity("s", np.zeros(5), cmap="magma")
    with pytest.raises(ValueError, match="'cmap'"):
        q.set_cmap("nope-nope")
    assert q.get_cmap() == "magma"


def test_bad_datatype_raises(pc):
    with pytest.raises(ValueError, match="'datatype'"):
        pc.add_scalar_quantity("s", np.zeros(5), datatype="signed")


def test_bad_values_raise(pc):
    with pytest.raises(ValueError, match="'values'"):
        pc.add_scalar_quantity("s", [0, 1, np.inf, 3, 4])
    with pytest.raises(TypeError, match="'values'"):
        pc.add_scalar_quantity("s", ["a"] * 5)
    with pytest.raises(TypeError, match="'values'"):
        pc.add_scalar_quantity("s", np.ones(5, dtype=complex))
    with pytest.raises(TypeError, match="'values'"):
        pc.add_scalar_quantity("s", None)
    with pytest.raises(TypeError, match="'name'"):
        pc.add_scalar_quantity("", np.zeros(5))
    assert len(pc.quantities) == 0


def test_nan_values_are_accepted(pc):
    q = pc.add_scalar_quantity("s", [0.0, np.nan, 2.0, 3.0, 4.0])
    assert np.isnan(q.values[1])


# --- scalar: ranges and colormaps ----------------------------------------------------------


def test_standard_range_ignores_nan(pc):
    q = pc.add_scalar_quantity("s", [-2.0, np.nan, 1.0, 5.0, np.nan])
    assert q.get_vminmax() == (-2.0, 5.0)
    assert q.get_cmap() == "viridis"


def test_symmetric_range(pc):
    q = pc.add_scalar_quantity("s", [-3.0, 0.0, 1.0, 2.0, np.nan], datatype="symmetric")
    assert q.get_vminmax() == (-3.0, 3.0)
    assert q.get_cmap() == "coolwarm"
    q2 = pc.add_scalar_quantity("t", [1.0, 2.0, 4.0, 0.5, 0.0], datatype="symmetric")
    assert q2.get_vminmax() == (-4.0, 4.0)


def test_magnitude_range(pc):
    q = pc.add_scalar_quantity("s", [1.0, 2.0, 7.0, 3.0, np.nan], datatype="magnitude")
    assert q.get_vminmax() == (0.0, 7.0)
    assert q.get_cmap() == "blues"


def test_vminmax_and_cmap_override(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0), vminmax=(-10, 10), cmap="reds")
    assert q.get_vminmax() == (-10.0, 10.0)
    assert q.get_cmap() == "reds"
    q.set_vminmax((1.0, 2.0))
    assert q.get_vminmax() == (1.0, 2.0)
    assert q.data_range() == (0.0, 4.0)
    with pytest.raises(ValueError, match="'vminmax'"):
        q.set_vminmax((1.0, 2.0, 3.0))
    with pytest.raises(ValueError, match="'vminmax'"):
        q.set_vminmax((np.nan, 2.0))
    assert q.get_vminmax() == (1.0, 2.0)


def test_data_range_follows_replaced_values(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0))
    assert q.data_range() == (0.0, 4.0)
    assert q.effective_isoline_period() == pytest.approx(0.08)
    q.update_values(np.arange(5.0) * 3.0)
    assert q.data_range() == (0.0, 12.0)  # the color range stays; the data range moves
    assert q.get_vminmax() == (0.0, 4.0)
    assert q.effective_isoline_period() == pytest.approx(0.24)


def test_user_cmap_survives_datatype_default(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0), datatype="symmetric", cmap="viridis")
    assert q.get_cmap() == "viridis"


def test_categorical_takes_any_values(pc):
    q = pc.add_scalar_quantity("c", [0, 1, 2, 1, np.nan], datatype="categorical")
    assert q.datatype == "categorical"
    # polyscope takes fractional values too (drawn as their nearest whole number)
    q2 = pc.add_scalar_quantity("c2", [0, 1.4, 2, 0.6, 0], datatype="categorical")
    assert q2.values.tolist() == pytest.approx([0, 1.4, 2, 0.6, 0])


def test_isoline_defaults_match_polyscope(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0))
    assert q.options.isolines_enabled is False
    assert q.options.isoline_style == "stripe"
    assert q.options.isoline_darkness == pytest.approx(0.7)
    assert q.options.isoline_period_relative is False
    assert q.effective_isoline_period() == pytest.approx(0.02 * 4.0)


def test_isoline_kwargs_enable_isolines(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0), isoline_period=0.5)
    assert q.options.isolines_enabled is True
    assert q.effective_isoline_period() == pytest.approx(0.5)
    r = pc.add_scalar_quantity(
        "r", np.arange(5.0), isoline_period=0.1, isoline_period_relative=True
    )
    assert r.effective_isoline_period() == pytest.approx(0.1 * 4.0)
    d = pc.add_scalar_quantity("d", np.arange(5.0), isoline_darkness=0.5)
    assert d.options.isolines_enabled is True and d.options.isoline_darkness == 0.5
    c = pc.add_scalar_quantity("c", np.arange(5.0), isoline_style="contour")
    assert c.options.isoline_style == "contour"


def test_isoline_setters_validate(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0), isolines_enabled=False)
    with pytest.raises(ValueError, match="'isoline_darkness'"):
        q.set_isoline_darkness(1.5)
    with pytest.raises(ValueError, match="'isoline_period'"):
        q.set_isoline_period(-1.0)
    with pytest.raises(ValueError, match="'isoline_style'"):
        q.set_isoline_style("dots")
    with pytest.raises(TypeError, match="'isolines_enabled'"):
        q.set_isolines_enabled("yes")
    assert q.options.isolines_enabled is False
    assert q.options.isoline_style == "stripe"
    assert q.options.isoline_darkness == pytest.approx(0.7)


def test_update_values(pc):
    q = pc.add_scalar_quantity("s", np.arange(5.0))
    v = q.data_version
    q.update_values(np.ones(5))
    np.testing.assert_array_equal(q.values, 1.0)
    assert q.data_version == v + 1
    with pytest.raises(ValueError, match="'values'"):
        q.update_values(np.ones(4))
    with pytest.raises(ValueError, match="'values' must not hold inf"):
        q.update_values([0.0, 1.0, np.inf, 2.0, 3.0])
    np.testing.assert_array_equal(q.values, 1.0)


def test_scalar_range_with_and_without_missing_values(pc):
    """The range of all-finite values comes from the check's own min and max; with NaN
    (missing) values it comes from the finite ones."""
    whole = pc.add_scalar_quantity("whole", [3.0, -1.0, 2.0, 0.5, 1.0])
    missing = pc.add_scalar_quantity("missing", [3.0, np.nan, -1.0, np.nan, 1.0])
    assert whole.data_range() == (-1.0, 3.0) == missing.data_range()
    whole.update_values([4.0, 4.0, 5.0, 6.0, 4.5])
    assert whole.data_range() == (4.0, 6.0)
    none = pc.add_scalar_quantity("none", [np.nan] * 5)
    assert none.data_range() == (-1.0, 1.0)


def test_values_are_read_only_copies(pc):
    vals = np.arange(5.0)
    q = pc.add_scalar_quantity("s", vals)
    vals[0] = 99.0
    assert q.values[0] == 0.0
    with pytest.raises(ValueError):
        q.values[0] = 1.0


# --- enabling: one color-defining quantity at a time -----------------------------------


def test_enabling_a_second_quantity_disables_the_first(pc):
    a = pc.add_scalar_quantity("a", np.arange(5.0), enabled=True)
    assert a.is_enabled() and pc.dominant_quantity() is a
    b = pc.add_scalar_quantity("b", np.arange(5.0), enabled=True)
    assert b.is_enabled() and not a.is_enabled()
    assert pc.dominant_quantity() is b
    a.set_enabled(True)
    assert a.is_enabled() and not b.is_enabled()
    c = pc.add_color_quantity("c", np.zeros((5, 3)), enabled=True)
    assert c.is_enabled() and not a.is_enabled() and not b.is_enabled()
    assert pc.dominant_quantity() is c
    c.set_enabled(False)
    assert pc.dominant_quantity() is None


def test_adding_a_disabled_quantity_keeps_the_enabled_one(pc):
    a = pc.add_scalar_quantity("a", np.arange(5.0), enabled=True)
    pc.add_scalar_quantity("b", np.arange(5.0))
    assert a.is_enabled()


def test_enabled_must_be_bool(pc):
    with pytest.raises(TypeError, match="'enabled'"):
        pc.add_scalar_quantity("a", np.arange(5.0), enabled="yes")
    assert len(pc.quantities) == 0


# --- the quantities mapping, replacement, removal ---------------------------------------------


def test_quantities_mapping_is_read_only(pc):
    q = pc.add_scalar_quantity("a", np.arange(5.0))
    with pytest.raises(TypeError):
        pc.quantities["b"] = q
    with pytest.raises(TypeError):
        del pc.quantities["a"]
    assert list(pc.quantities) == ["a"]


def test_replacing_a_quantity_by_name(pc):
    a = pc.add_scalar_quantity("a", np.arange(5.0), enabled=True)
    other = pc.add_scalar_quantity("other", np.arange(5.0))
    version = pc.quantity_version
    b = pc.add_scalar_quantity("a", np.ones(5))
    assert b is not a
    assert pc.quantities["a"] is b
    assert list(pc.quantities) == ["a", "other"]
    np.testing.assert_array_equal(b.values, 1.0)
    assert b.is_enabled()  # inherits the enabled state of the replaced quantity
    assert pc.quantity_version > version
    assert pc.quantities["other"] is other
    # replacing with another kind is allowed
    c = pc.add_color_quantity("a", np.zeros((5, 3)))
    assert isinstance(pc.quantities["a"], ColorQuantity) and pc.quantities["a"] is c


def test_replacing_with_enabled_false_disables(pc):
    pc.add_scalar_quantity("a", np.arange(5.0), enabled=True)
    b = pc.add_scalar_quantity("a", np.arange(5.0), enabled=False)
    assert not b.is_enabled()


def test_remove_quantity(pc):
    pc.add_scalar_quantity("a", np.arange(5.0))
    pc.add_scalar_quantity("b", np.arange(5.0))
    version = pc.quantity_version
    pc.remove_quantity("a")
    assert list(pc.quantities) == ["b"]
    assert not pc.has_quantity("a")
    assert pc.quantity_version > version
    pc.remove_quantity("a")  # absent: silently ignored by default
    with pytest.raises(ValueError, match="'a'"):
        pc.remove_quantity("a", error_if_absent=True)
    with pytest.raises(ValueError, match="'a'"):
        pc.get_quantity("a")
    pc.quantities["b"].remove()
    assert len(pc.quantities) == 0


def test_remove_all_quantities(mesh):
    mesh.add_scalar_quantity("a", np.zeros(4))
    mesh.add_color_quantity("b", np.zeros((2, 3)), defined_on="faces")
    mesh.remove_all_quantities()
    assert len(mesh.quantities) == 0


@pytest.mark.parametrize(
    "kwargs,exc",
    [
        ({"values": np.zeros(3)}, ValueError),
        ({"cmap": "nope-nope"}, ValueError),
        ({"vminmax": (0.0,)}, ValueError),
        ({"bogus": 1}, TypeError),
        ({"datatype": "weird"}, ValueError),
        ({"defined_on": "cells"}, ValueError),
        ({"enabled": "yes"}, TypeError),
        ({"isoline_darkness": 3.0}, ValueError),
    ],
    ids=lambda x: x if isinstance(x, str) else None,
)
def test_failed_add_leaves_quantities_unchanged(pc, kwargs, exc):
    good = pc.add_scalar_quantity("a", np.arange(5.0), enabled=True, cmap="magma")
    version = pc.quantity_version
    args = {"values": np.arange(5.0), "enabled": True, **kwargs}
    with pytest.raises(exc):
        pc.add_scalar_quantity("a", **args)
    with pytest.raises(exc):
        pc.add_scalar_quantity("new", **args)
    assert dict(pc.quantities) == {"a": good}
    assert good.is_enabled()
    assert good.get_cmap() == "magma"
    assert pc.quantity_version == version


def test_failed_color_add_leaves_quantities_unchanged(pc):
    good = pc.add_color_quantity("c", np.zeros((5, 3)), enabled=True)
    with pytest.raises(ValueError):
        pc.add_color_quantity("c", np.full((5, 3), 2.0), enabled=True)
    with pytest.raises(TypeError):
        pc.add_color_quantity("c", np.zeros((5, 3)), bogus=True)
    assert pc.quantities["c"] is good and good.is_enabled()
    np.testing.assert_array_equal(good.values[:, :3], 0.0)


# --- color quantities ------------------------------------------------------------------


def test_float_rgb_colors(pc):
    cols = np.linspace(0, 1, 15).reshape(5, 3)
    q = pc.add_color_quantity("c", cols)
    assert isinstance(q, ColorQuantity) and q.kind == "color"
    assert q.values.shape == (5, 4) and q.values.dtype == np.float32
    np.testing.assert_allclose(q.values[:, :3], cols, atol=1e-7)
    np.testing.assert_array_equal(q.values[:, 3], 1.0)
    assert not q.has_alpha


def test_uint8_colors_are_scaled(pc):
    cols = np.array([[0, 128, 255]] * 5, dtype=np.uint8)
    q = pc.add_color_quantity("c", cols)
    np.testing.assert_allclose(q.values[0], [0.0, 128 / 255, 1.0, 1.0], atol=1e-7)


def test_rgba_colors(pc):
    cols = np.tile([0.1, 0.2, 0.3, 0.5], (5, 1))
    q = pc.add_color_quantity("c", cols)
    assert q.has_alpha
    np.testing.assert_allclose(q.values, cols, atol=1e-7)
    q8 = pc.add_color_quantity("c8", np.tile(np.array([255, 0, 0, 51], np.uint8), (5, 1)))
    assert q8.has_alpha
    np.testing.assert_allclose(q8.values[0], [1.0, 0.0, 0.0, 0.2], atol=1e-7)


@pytest.mark.parametrize(
    "cols",
    [
        np.full((5, 3), 1.5),
        np.full((5, 3), -0.1),
        np.array([[0, 128, 255]] * 5, dtype=np.int64),  # ints are not uint8: out of [0, 1]
        np.full((5, 3), np.nan),
    ],
    ids=["above_one", "negative", "int64_255", "nan"],
)
def test_out_of_range_float_colors_rejected(pc, cols):
    with pytest.raises(ValueError, match="'values'"):
        pc.add_color_quantity("c", cols)
    assert len(pc.quantities) == 0


@pytest.mark.parametrize(
    "cols",
    [np.zeros((5, 2)), np.zeros((5, 5)), np.zeros((4, 3)), np.zeros(15)],
    ids=["two_channels", "five_channels", "wrong_count", "flat"],
)
def test_wrong_color_shapes_rejected(pc, cols):
    with pytest.raises(ValueError, match="'values'"):
        pc.add_color_quantity("c", cols)
    assert len(pc.quantities) == 0


def test_color_on_mesh_faces(mesh):
    q = mesh.add_color_quantity("c", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], defined_on="faces")
    assert q.defined_on == "faces" and q.values.shape == (2, 4)
    with pytest.raises(ValueError, match="'values'"):
        mesh.add_color_quantity("d", np.zeros((4, 3)), defined_on="faces")


def test_color_update_values(pc):
    q = pc.add_color_quantity("c", np.zeros((5, 3)))
    q.update_values(np.ones((5, 3)))
    np.testing.assert_array_equal(q.values, 1.0)
    with pytest.raises(ValueError, match="'values'"):
        q.update_values(np.ones((4, 3)))
    np.testing.assert_array_equal(q.values, 1.0)


def test_quantity_changes_bump_the_registry_version(pc):
    from sciscope.core.scene import scene

    v = scene.registry.version
    pc.add_scalar_quantity("a", np.arange(5.0))
    assert scene.registry.version > v


def test_replacing_keeps_what_the_user_set_on_the_same_kind(pc):
    a = pc.add_scalar_quantity("a", np.arange(5.0))
    a.set_cmap("blues")
    a.set_isolines_enabled(True)
    b = pc.add_scalar_quantity("a", np.arange(5.0) * 10.0)
    assert b.get_cmap() == "blues" and b.options.isolines_enabled
    assert b.get_vminmax() == (0.0, 40.0)  # not set by the user: the new data's range
    b.set_vminmax((1.0, 2.0))
    c = pc.add_scalar_quantity("a", np.arange(5.0), cmap="reds")
    assert c.get_cmap() == "reds" and c.get_vminmax() == (1.0, 2.0)
    d = pc.add_color_quantity("a", np.zeros((5, 3)))  # another kind: nothing carried
    e = pc.add_scalar_quantity("a", np.arange(5.0))
    assert d is not e and e.get_cmap() == "viridis" and not e.options.isolines_enabled
