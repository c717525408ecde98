"""Distance and transparency quantities, and surface-mesh element permutations (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.quantities import DistanceQuantity, ScalarQuantity, TransparencyQuantity

SQ_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
TRIS = np.array([[0, 1, 2], [0, 2, 3]])


@pytest.fixture
def mesh():
    return ps.register_surface_mesh("mesh", SQ_V, TRIS)


# --- distance -------------------------------------------------------------------------


def test_distance_defaults_follow_polyscope(mesh):
    q = mesh.add_distance_quantity("d", [0.0, 1.0, 2.0, 3.0])
    assert isinstance(q, DistanceQuantity) and isinstance(q, ScalarQuantity)
    assert q.datatype == "magnitude" and q.get_vminmax() == (0.0, 3.0)
    assert q.get_cmap() == "blues"
    assert q.options.isolines_enabled and q.options.isoline_style == "stripe"
    assert q.get_stripe_size() == 0.02 and q.options.stripe_size_relative
    assert q.effective_isoline_period(4.0) == pytest.approx(0.08)
    assert not q.is_enabled()


def test_signed_distance_is_symmetric(mesh):
    q = mesh.add_distance_quantity("d", [-1.0, 0.5, 2.0, 0.0], signed=True, enabled=True)
    assert q.datatype == "symmetric" and q.get_vminmax() == (-2.0, 2.0)
    assert q.get_cmap() == "coolwarm" and q.is_enabled()


def test_distance_options(mesh):
    q = mesh.add_distance_quantity("d", np.arange(4.0), stripe_size=0.5,
                                   stripe_size_relative=False, vminmax=(0, 10), cmap="reds")
    assert q.effective_isoline_period(4.0) == 0.5
    assert q.get_vminmax() == (0.0, 10.0) and q.get_cmap() == "reds"
    q.set_stripe_size(0.1, relative=True)
    assert q.effective_isoline_period(2.0) == pytest.approx(0.2)


def test_distance_on_point_clouds_and_curves():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    assert pc.add_distance_quantity("d", [0, 1, 2]).defined_on == "points"
    cn = ps.register_curve_network("cn", np.eye(3), "line")
    assert cn.add_distance_quantity("d", [0, 1], defined_on="edges").defined_on == "edges"


@pytest.mark.parametrize("kwargs, error", [
    ({"defined_on": "faces"}, ValueError),  # meshes: vertices only, as polyscope
    ({"signed": "yes"}, TypeError),
    ({"stripe_size": -1.0}, ValueError),
    ({"stripe_width": 0.1}, (TypeError, ValueError)),
])
def test_distance_bad_input_changes_nothing(mesh, kwargs, error):
    with pytest.raises(error):
        mesh.add_distance_quantity("d", [0.0, 1.0, 2.0, 3.0], **kwargs)
    assert not mesh.has_quantity("d")


# --- transparency -----------------------------------------------------------------------


def test_transparency_is_not_color_defining(mesh):
    s = mesh.add_scalar_quantity("s", np.arange(4.0), enabled=True)
    t = mesh.add_transparency_quantity("t", [0.5, 1.0], defined_on="faces", enabled=True)
    assert isinstance(t, TransparencyQuantity) and not t.dominant
    assert s.is_enabled() and t.is_enabled()
    assert mesh.dominant_quantity() is s and mesh.transparency_quantity() is t


def test_one_transparency_at_a_time(mesh):
    a = mesh.add_transparency_quantity("a", np.ones(4), enabled=True)
    b = mesh.add_transparency_quantity("b", np.zeros(4), enabled=True)
    assert not a.is_enabled() and mesh.transparency_quantity() is b
    b.set_enabled(False)
    assert mesh.transparency_quantity() is None


@pytest.mark.parametrize("values", [[0.5, 1.5, 0, 0], [np.nan, 0, 0, 0], [0.5, 0.5],
                                    [-0.1, 0, 0, 0]])
def test_transparency_bad_values(mesh, values):
    with pytest.raises(ValueError, match="values"):
        mesh.add_transparency_quantity("t", values)
    assert not mesh.has_quantity("t")


def test_transparency_locations():
    pc = ps.register_point_cloud("pc", np.zeros((2, 3)))
    assert pc.add_transparency_quantity("t", [0.2, 1.0]).defined_on == "points"
    mesh = ps.register_surface_mesh("m", SQ_V, TRIS)
    with pytest.raises(ValueError, match="defined_on"):
        mesh.add_transparency_quantity("t", np.ones(5), defined_on="edges")
    cn = ps.register_curve_network("cn", np.eye(3), "line")
    assert cn.add_transparency_quantity("t", np.ones(2), defined_on="edges").defined_on == \
        "edges"
    vol = ps.register_volume_grid("g", (2, 2, 2), (0, 0, 0), (1, 1, 1))
    with pytest.raises(ValueError, match="add_transparency_quantity"):
        vol.add_transparency_quantity("t", np.ones(8))


def test_transparency_update_values(mesh):
    t = mesh.add_transparency_quantity("t", np.ones(4))
    t.update_values([0.0, 0.25, 0.5, 1.0])
    assert t.data_version == 1 and t.values[1] == 0.25
    with pytest.raises(ValueError):
        t.update_values([2.0, 0, 0, 0])


# --- permutations --------------------------------------------------------------------------


def test_default_edge_order_is_first_appearance(mesh):
    # Faces (0 1 2), (0 2 3): edges 01, 12, 20 then 23, 30.
    np.testing.assert_array_equal(mesh.edges, [[0, 1], [1, 2], [0, 2], [2, 3], [0, 3]])


@pytest.mark.parametrize("setter, location, n", [
    ("set_edge_permutation", "edges", 5),
    ("set_halfedge_permutation", "halfedges", 6),
    ("set_corner_permutation", "corners", 6),
])
def test_permutation_maps_user_order(mesh, setter, location, n):
    perm = np.roll(np.arange(n), 2)
    getattr(mesh, setter)(perm)
    user = np.arange(n, dtype=float) * 10
    q = mesh.add_scalar_quantity("s", user, defined_on=location)
    np.testing.assert_array_equal(q.values, user[perm])
    c = mesh.add_color_quantity("c", np.tile(user[:, None] / 50, 3), defined_on=location)
    np.testing.assert_allclose(c.values[:, 0], user[perm] / 50, rtol=1e-6)
    np.testing.assert_array_equal(mesh.get_permutation(location), perm)


def test_expected_size_leaves_user_indices_unused(mesh):
    mesh.set_edge_permutation([7, 0, 3, 1, 5], expected_size=8)
    user = np.arange(8.0)
    q = mesh.add_scalar_quantity("s", user, defined_on="edges")
    np.testing.assert_array_equal(q.values, [7, 0, 3, 1, 5])
    with pytest.raises(ValueError, match="values"):
        mesh.add_scalar_quantity("bad", np.arange(5.0), defined_on="edges")


def test_one_form_values_follow_the_edge_permutation(mesh):
    perm = np.array([4, 3, 2, 1, 0])
    mesh.set_edge_permutation(perm)
    q = mesh.add_one_form_quantity("w", np.arange(5.0), [True, False, True, True, True])
    np.testing.assert_array_equal(q.form_values, np.arange(5.0)[perm])
    np.testing.assert_array_equal(q.orientations, [True, True, True, False, True])


@pytest.mark.parametrize("perm, kwargs", [
    ([0, 1, 2, 3], {}),  # wrong length
    ([0, 1, 2, 3, 3], {}),  # repeats an index
    ([0, 1, 2, 3, 5], {}),  # out of range
    ([0, 1, 2, 3, -1], {}),  # negative
    ([0, 1, 2, 3, 4.5], {}),  # not whole
    ([[0, 1, 2, 3, 4]], {}),  # wrong shape
    ("01234", {}),
])
def test_bad_permutations_name_perm_and_change_nothing(mesh, perm, kwargs):
    with pytest.raises((ValueError, TypeError), match="perm"):
        mesh.set_edge_permutation(perm, **kwargs)
    assert mesh.get_permutation("edges") is None


def test_bad_expected_size(mesh):
    with pytest.raises(ValueError, match="expected_size"):
        mesh.set_edge_permutation([0, 1, 2, 3, 4], expected_size=3)
    with pytest.raises(TypeError, match="expected_size"):
        mesh.set_halfedge_permutation(np.arange(6), expected_size=6.5)
    assert mesh.get_permutation("edges") is None and mesh.get_permutation("halfedges") is None
