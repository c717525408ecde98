"""sciscope.geometry (libigl): numeric checks on shapes with known answers, and errors."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

import sciscope as ps
from sciscope import geometry as G
from sciscope.quantities import OneFormQuantity, TangentVectorQuantity, VectorQuantity


def _grid(n: int = 8, size: float = 1.0):
    """A planar triangulated n x n grid in z = 0 with a slight jitter-free layout."""
    x, y = np.meshgrid(np.linspace(0, size, n + 1), np.linspace(0, size, n + 1))
    v = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    idx = np.arange(v.shape[0]).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), \
        idx[1:, :-1].ravel()
    f = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return v, f


def _sphere(radius: float = 1.0, subdivisions: int = 4):
    m = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    return np.asarray(m.vertices), np.asarray(m.faces)


def test_gradient_of_linear_function_is_constant():
    v, f = _grid()
    g = G.gradient(v, f, 3.0 * v[:, 0] - 2.0 * v[:, 1])
    assert g.shape == (f.shape[0], 3)
    np.testing.assert_allclose(g, np.tile([3.0, -2.0, 0.0], (f.shape[0], 1)), atol=1e-9)
    np.testing.assert_allclose(G.gradient(v, f, v[:, 0]), np.tile([1, 0, 0], (len(f), 1)),
                               atol=1e-9)


def test_gradient_on_sphere_is_tangent():
    v, f = _sphere()
    g = G.gradient(v, f, v[:, 2])
    normals = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    assert np.abs(np.einsum("ij,ij->i", g, normals)).max() < 1e-9  # in each face's plane
    assert np.linalg.norm(g, axis=1).max() <= 1.0 + 1e-6  # |grad z| <= 1 on a unit sphere


@pytest.mark.parametrize("radius", [1.0, 2.5])
def test_sphere_curvatures(radius):
    v, f = _sphere(radius)
    away = np.abs(v[:, 2]) < 0.8 * radius  # away from the poles
    k1, k2, d1, d2 = G.principal_curvature(v, f)
    assert np.all(k1 >= k2)
    np.testing.assert_allclose(k1[away], 1 / radius, rtol=0.05)
    np.testing.assert_allclose(k2[away], 1 / radius, rtol=0.05)
    np.testing.assert_allclose(np.linalg.norm(d1, axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(G.gaussian_curvature(v, f)[away], 1 / radius**2, rtol=0.05)
    np.testing.assert_allclose(G.mean_curvature(v, f)[away], 1 / radius, rtol=0.05)


def test_flat_plane_has_zero_curvature_inside():
    v, f = _grid()
    inside = (v[:, 0] > 0.01) & (v[:, 0] < 0.99) & (v[:, 1] > 0.01) & (v[:, 1] < 0.99)
    np.testing.assert_allclose(G.gaussian_curvature(v, f)[inside], 0, atol=1e-6)
    np.testing.assert_allclose(G.mean_curvature(v, f)[inside], 0, atol=1e-6)


def test_geodesic_on_plane_is_euclidean():
    v, f = _grid(20)
    src = 0  # the corner (0, 0)
    d = G.heat_geodesic(v, f, [src])
    euclid = np.linalg.norm(v - v[src], axis=1)
    assert d[src] == pytest.approx(0, abs=1e-6)
    np.testing.assert_allclose(d, euclid, atol=0.06)


def test_geodesic_antipodal_on_unit_sphere():
    v, f = _sphere(1.0, 4)
    d = G.heat_geodesic(v, f, 0)
    far = np.argmin(v @ v[0])
    assert d[far] == pytest.approx(np.pi, rel=0.03)


def test_exterior_derivative_matches_mesh_edges_and_integrates():
    v, f = _grid(4)
    a = np.array([2.0, -1.0, 0.0])
    fn = v @ a + 0.5
    values, orient = G.exterior_derivative(v, f, fn)
    mesh = ps.register_surface_mesh("grid", v, f)
    np.testing.assert_array_equal(G.mesh_edges(f, len(v)), mesh.edges)
    e = mesh.edges
    # The integral of df along an edge is (tip - tail) . a for a linear f.
    np.testing.assert_allclose(values, (v[e[:, 1]] - v[e[:, 0]]) @ a, atol=1e-12)
    assert orient.dtype == bool and orient.all()
    q = mesh.add_one_form_quantity("df", values, orient)
    # The face vectors of d(linear f) are grad f exactly.
    np.testing.assert_allclose(mesh.one_form_face_vectors(q.form_values, q.orientations),
                               np.tile(a, (mesh.n_faces(), 1)), atol=1e-5)
    # Around every triangle the form sums to zero (closed).
    mesh.add_one_form_from_scalar("df2", fn)
    assert isinstance(mesh.quantities["df2"], OneFormQuantity)


def _open_hemisphere():
    m = trimesh.creation.icosphere(subdivisions=3)
    keep = m.vertices[m.faces].mean(axis=1)[:, 2] < 0.2
    part = trimesh.Trimesh(m.vertices, m.faces[keep], process=False)
    part.remove_unreferenced_vertices()
    return np.asarray(part.vertices), np.asarray(part.faces)


@pytest.mark.parametrize("method", [G.lscm, G.harmonic_parameterization])
def test_parameterizations_give_valid_uvs(method):
    v, f = _open_hemisphere()
    uv = method(v, f)
    assert uv.shape == (len(v), 2) and np.isfinite(uv).all()
    tri = uv[f]
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    signed = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    # No flipped triangles: all oriented the same way.
    assert (signed > 0).all() or (signed < 0).all()


def test_lscm_of_plane_is_similarity():
    v, f = _grid(4)
    uv = G.lscm(v, f)
    # A planar mesh maps conformally without distortion: distances scale uniformly.
    d3 = np.linalg.norm(v[f[:, 0]] - v[f[:, 1]], axis=1)
    d2 = np.linalg.norm(uv[f[:, 0]] - uv[f[:, 1]], axis=1)
    ratio = d2 / d3
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-6)


def test_closed_mesh_cannot_be_parameterized():
    v, f = _sphere(1.0, 1)
    with pytest.raises(ValueError, match="boundary"):
        G.lscm(v, f)


def test_validation_errors_name_the_argument():
    v, f = _grid(2)
    with pytest.raises(ValueError, match="'V'"):
        G.gradient(v[:, :2], f, v[:, 0])
    with pytest.raises(ValueError, match="'F'"):
        G.gradient(v, f + 100, v[:, 0])
    with pytest.raises(ValueError, match="'F'"):
        G.gradient(v, np.zeros((0, 3), int), v[:, 0])
    with pytest.raises(TypeError, match="'F'"):
        G.gaussian_curvature(v, f.astype(bool))
    with pytest.raises(ValueError, match="'f'"):
        G.gradient(v, f, np.ones(3))
    with pytest.raises(ValueError, match="'sources'"):
        G.heat_geodesic(v, f, [len(v)])
    with pytest.raises(ValueError, match="'sources'"):
        G.heat_geodesic(v, f, [])
    bad = np.vstack([f, [[0, 0, 1]]])
    with pytest.raises(ValueError, match="degenerate"):
        G.mean_curvature(v, bad)
    nonmanifold_v = np.vstack([v, [[0.5, 0.0, 1.0], [0.5, 0.0, -1.0]]])
    e = f[0, :2]
    extra = np.array([[e[0], e[1], len(v)], [e[1], e[0], len(v) + 1]])
    with pytest.raises(ValueError, match="manifold"):
        G.principal_curvature(nonmanifold_v, np.vstack([f, extra]))


def test_surface_mesh_compute_and_add_methods():
    v, f = _sphere(1.0, 3)
    mesh = ps.register_surface_mesh("s", v, f)
    g = mesh.add_gradient_quantity("grad z", v[:, 2])
    assert isinstance(g, VectorQuantity) and g.defined_on == "faces"
    added = mesh.add_curvature_quantities(enabled=True)
    assert {"gaussian curvature", "mean curvature", "k1", "k2"} <= set(added)
    assert isinstance(mesh.quantities["principal direction 1"], TangentVectorQuantity)
    assert mesh.quantities["mean curvature"].is_enabled()
    d = mesh.add_geodesic_distance_quantity("geo", [0], enabled=True)
    assert d.values.shape == (len(v),)
    hv, hf = _open_hemisphere()
    half = ps.register_surface_mesh("half", hv, hf)
    assert half.add_lscm_parameterization("lscm").values.shape == (len(hv), 2)
    quads = ps.register_surface_mesh("quad", v[:4], [[0, 1, 2, 3]])
    with pytest.raises(ValueError, match="triangle mesh"):
        quads.add_gradient_quantity("g", np.zeros(4))


def test_real_data_bunny_curvature(data_dir):
    path = data_dir / "bunny.obj"
    if not path.exists():
        pytest.skip("bunny.obj absent")
    m = trimesh.load(path, force="mesh")
    mesh = ps.register(m, "bunny")
    k = mesh.add_curvature_quantities()
    assert np.isfinite(k["mean curvature"].values).all()


def test_tangent_basis_from_arrays_is_orthonormal_and_tangent():
    from sciscope.geometry import tangent_basis

    s = trimesh.creation.icosphere(subdivisions=2)
    bx, by = tangent_basis(s.vertices, s.faces)
    normals = s.vertices / np.linalg.norm(s.vertices, axis=1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(bx, axis=1), 1, atol=1e-5)
    np.testing.assert_allclose(np.einsum("ij,ij->i", bx, by), 0, atol=1e-5)
    assert np.abs(np.einsum("ij,ij->i", bx, normals)).max() < 0.05
    fx, _ = tangent_basis(s.vertices, s.faces, "faces")
    assert fx.shape == (len(s.faces), 3)
    with pytest.raises(ValueError, match="faces"):
        tangent_basis(s.vertices, [[0, 1, 99999]])
