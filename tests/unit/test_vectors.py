"""Vector, tangent-vector and one-form quantities: data, options, math, validation (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.palette import next_unique_color, reset_palette
from sciscope.quantities import OneFormQuantity, TangentVectorQuantity, VectorQuantity
from sciscope.structures import tangent_basis
from sciscope.structures.mesh_vectors import one_form_face_vectors

PTS = np.arange(15, dtype=float).reshape(5, 3)
SQ_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
TRIS = np.array([[0, 1, 2], [0, 2, 3]])


def grid(n: int = 4, quads: bool = False, scale: float = 1.0):
    """An n x n vertex grid in the z = 0 plane, as triangles or quads."""
    xs, ys = np.meshgrid(np.linspace(0, scale, n), np.linspace(0, scale * 0.7, n))
    verts = np.stack([xs.ravel(), ys.ravel(), np.zeros(n * n)], axis=1)
    faces = []
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            if quads:
                faces.append([a, a + 1, a + n + 1, a + n])
            else:
                faces += [[a, a + 1, a + n + 1], [a, a + n + 1, a + n]]
    return verts, np.array(faces)


def exact_form(mesh, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """d(f) on the mesh edges, with every edge oriented low -> high index (True)."""
    e = mesh.edges
    return f[e[:, 1]] - f[e[:, 0]], np.ones(len(e), bool)


@pytest.fixture
def pc():
    return ps.register_point_cloud("pc", PTS)


@pytest.fixture
def mesh():
    return ps.register_surface_mesh("mesh", SQ_V, TRIS)


# --- plain vectors --------------------------------------------------------------------


def test_point_cloud_vectors_and_defaults(pc):
    vals = np.arange(15, dtype=float).reshape(5, 3)
    q = pc.add_vector_quantity("v", vals)
    assert isinstance(q, VectorQuantity) and pc.get_quantity("v") is q
    assert q.defined_on == "points" and q.vectortype == "standard"
    assert q.vectors.dtype == np.float32 and q.vectors.shape == (5, 3)
    np.testing.assert_allclose(q.vectors, vals)
    assert not q.is_enabled() and not q.dominant and q.draws_itself
    # polyscope: longest arrow 2% of the length scale, radius 0.25%, material clay
    assert q.options.length.value == 0.02 and q.options.length.relative
    assert q.options.radius.value == 0.0025 and q.options.radius.relative
    assert q.get_material() == "clay"
    assert q.max_length == pytest.approx(np.linalg.norm(vals, axis=1).max())
    ls = ps.get_length_scale()
    assert q.get_length() == pytest.approx(0.02 * ls)
    assert q.get_radius() == pytest.approx(0.0025 * ls)
    assert q.length_factor(ls) == pytest.approx(0.02 * ls / q.max_length)


def test_vector_color_is_the_next_unique_color(pc):
    q = pc.add_vector_quantity("v", np.ones((5, 3)))
    reset_palette()
    next_unique_color()  # the point cloud's
    assert q.get_color() == pytest.approx(next_unique_color())


def test_positional_vectortype_and_2d_values(pc):
    q = pc.add_vector_quantity("v", np.ones((5, 2)), "ambient")
    assert q.vectortype == "ambient"
    np.testing.assert_array_equal(q.vectors[:, 2], 0.0)
    assert q.length_factor(123.0) == 1.0  # true length, whatever the scene


def test_options_from_kwargs_and_setters(pc):
    q = pc.add_vector_quantity("v", np.ones((5, 3)), enabled=True, length=0.1, radius=0.01,
                               color=(0.2, 0.4, 0.6), material="flat")
    assert q.is_enabled()
    assert q.get_color() == (0.2, 0.4, 0.6) and q.get_material() == "flat"
    ls = ps.get_length_scale()
    assert q.get_length() == pytest.approx(0.1 * ls)
    q.set_length(0.5, relative=False)
    q.set_radius(0.03, relative=False)
    assert q.get_length() == 0.5 and q.get_radius() == 0.03
    assert q.length_factor(ls) == pytest.approx(0.5 / np.sqrt(3))


def test_vectors_are_not_dominant(pc):
    s = pc.add_scalar_quantity("s", np.arange(5.0), enabled=True)
    v = pc.add_vector_quantity("v", np.ones((5, 3)), enabled=True)
    assert s.is_enabled() and v.is_enabled()
    assert pc.dominant_quantity() is s


def test_replacing_keeps_enabled(pc):
    pc.add_vector_quantity("v", np.ones((5, 3)), enabled=True)
    q = pc.add_vector_quantity("v", 2 * np.ones((5, 3)))
    assert q.is_enabled() and list(pc.quantities) == ["v"]


def test_update_values(pc):
    q = pc.add_vector_quantity("v", np.ones((5, 3)))
    version = q.data_version
    q.update_values(np.full((5, 3), 2.0))
    assert q.data_version > version and q.max_length == pytest.approx(np.sqrt(12))
    with pytest.raises(ValueError, match="values"):
        q.update_values(np.ones((4, 3)))


@pytest.mark.parametrize("loc,n", [("vertices", 4), ("faces", 2)])
def test_mesh_vectors_on_vertices_and_faces(mesh, loc, n):
    q = mesh.add_vector_quantity("v", np.ones((n, 3)), defined_on=loc)
    assert q.defined_on == loc and q.vectors.shape == (n, 3)


def test_mesh_positional_defined_on_and_vectortype(mesh):
    q = mesh.add_vector_quantity("v", np.ones((2, 3)), "faces", "ambient")
    assert q.defined_on == "faces" and q.vectortype == "ambient"


def test_curve_network_vectors_on_nodes_and_edges():
    net = ps.register_curve_network("c", PTS, "line")
    assert net.add_vector_quantity("n", np.ones((5, 3))).defined_on == "nodes"
    e = net.add_vector_quantity("e", np.ones((4, 3)), defined_on="edges")
    assert e.vectors.shape == (4, 3)


BAD_VECTORS = [
    ("count", lambda s: s.add_vector_quantity("v", np.ones((4, 3))), ValueError, "values"),
    ("shape", lambda s: s.add_vector_quantity("v", np.ones((5, 4))), ValueError, "values"),
    ("1d", lambda s: s.add_vector_quantity("v", np.ones(5)), ValueError, "values"),
    ("nan", lambda s: s.add_vector_quantity("v", np.full((5, 3), np.nan)), ValueError,
     "values"),
    ("inf", lambda s: s.add_vector_quantity("v", np.full((5, 3), np.inf)), ValueError,
     "values"),
    ("strings", lambda s: s.add_vector_quantity("v", [["a"] * 3] * 5), TypeError, "values"),
    ("vectortype", lambda s: s.add_vector_quantity("v", np.ones((5, 3)), "tangent"),
     ValueError, "vectortype"),
    ("kwarg", lambda s: s.add_vector_quantity("v", np.ones((5, 3)), colour=(1, 0, 0)),
     TypeError, "colour"),
    ("radius", lambda s: s.add_vector_quantity("v", np.ones((5, 3)), radius=-1.0), ValueError,
     "radius"),
    ("color", lambda s: s.add_vector_quantity("v", np.ones((5, 3)), color=(2, 0, 0)),
     ValueError, "color"),
    ("material", lambda s: s.add_vector_quantity("v", np.ones((5, 3)), material="gold"),
     ValueError, "mat"),
    ("name", lambda s: s.add_vector_quantity("", np.ones((5, 3))), TypeError, "name"),
]


@pytest.mark.parametrize("label,call,exc,word", BAD_VECTORS, ids=[c[0] for c in BAD_VECTORS])
def test_bad_vectors_change_nothing(pc, label, call, exc, word):
    old = pc.add_vector_quantity("v", np.ones((5, 3)), enabled=True)
    reset_palette()
    with pytest.raises(exc, match=word):
        call(pc)
    assert pc.get_quantity("v") is old and old.is_enabled() and list(pc.quantities) == ["v"]
    # A rejected call takes no color from the sequence.
    assert next_unique_color() == pytest.approx((28 / 255, 99 / 255, 227 / 255))


@pytest.mark.parametrize("loc", ["edges", "corners", "halfedges", "cells", 3])
def test_mesh_vectors_reject_other_locations(mesh, loc):
    with pytest.raises(ValueError, match="defined_on"):
        mesh.add_vector_quantity("v", np.ones((5, 3)), defined_on=loc)
    assert not mesh.quantities


# --- tangent vectors ----------------------------------------------------------------------


def test_tangent_basis_of_a_plane_is_x_y():
    m = ps.register_surface_mesh("g", *grid())
    for loc in ("vertices", "faces"):
        bx, by = tangent_basis(m, loc)
        np.testing.assert_allclose(bx, np.tile([1, 0, 0], (len(bx), 1)), atol=1e-6)
        np.testing.assert_allclose(by, np.tile([0, 1, 0], (len(by), 1)), atol=1e-6)
    with pytest.raises(ValueError, match="location"):
        tangent_basis(m, "edges")


def test_tangent_basis_is_orthonormal_and_right_handed_on_a_sphere():
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=2)
    m = ps.register_surface_mesh("s", sphere.vertices, sphere.faces)
    for loc, normals in (("vertices", m.vertex_normals()),
                         ("faces", np.asarray(sphere.face_normals))):
        bx, by = tangent_basis(m, loc)
        np.testing.assert_allclose(np.linalg.norm(bx, axis=1), 1, atol=1e-5)
        np.testing.assert_allclose(np.linalg.norm(by, axis=1), 1, atol=1e-5)
        np.testing.assert_allclose(np.einsum("ij,ij->i", bx, by), 0, atol=1e-5)
        np.testing.assert_allclose(np.einsum("ij,ij->i", np.cross(bx, by), normals), 1,
                                   atol=1e-3)


def test_tangent_vectors_with_automatic_basis():
    verts, faces = grid()
    m = ps.register_surface_mesh("g", verts, faces)
    vals = np.tile([2.0, 1.0], (len(verts), 1))
    q = m.add_tangent_vector_quantity("t", vals, enabled=True)
    assert isinstance(q, TangentVectorQuantity) and q.n_sym == 1 and q.n_copies == 1
    np.testing.assert_allclose(q.vectors, np.tile([2, 1, 0], (len(verts), 1)), atol=1e-6)


def test_tangent_vectors_in_given_basis_on_faces():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    bx = np.array([[0, 0, 1.0], [0, 1.0, 0]])
    by = np.array([[1.0, 0, 0], [0, 0, 1.0]])
    q = m.add_tangent_vector_quantity("t", [[1.0, 2.0], [3.0, 0.0]], bx, by, defined_on="faces")
    np.testing.assert_allclose(q.vectors, [[2, 0, 1], [0, 3, 0]])
    np.testing.assert_array_equal(q.basis_x, bx)


@pytest.mark.parametrize("n_sym", [1, 2, 4])
def test_symmetric_fields_rotate_by_two_pi_over_n(n_sym):
    m = ps.register_surface_mesh("g", *grid())
    q = m.add_tangent_vector_quantity("t", np.tile([1.0, 0.0], (m.n_vertices(), 1)),
                                      n_sym=n_sym)
    assert q.arrows.shape == (n_sym, m.n_vertices(), 3) and q.n_copies == n_sym
    angles = 2 * np.pi * np.arange(n_sym) / n_sym
    expect = np.stack([np.cos(angles), np.sin(angles), np.zeros(n_sym)], axis=1)
    np.testing.assert_allclose(q.arrows[:, 0], expect, atol=1e-6)
    np.testing.assert_allclose(q.vectors, q.arrows[0])


BAD_TANGENTS = [
    ("values 3d", lambda m: m.add_tangent_vector_quantity("t", np.ones((16, 3))), ValueError,
     "values"),
    ("count", lambda m: m.add_tangent_vector_quantity("t", np.ones((15, 2))), ValueError,
     "values"),
    ("nan", lambda m: m.add_tangent_vector_quantity("t", np.full((16, 2), np.nan)),
     ValueError, "values"),
    ("basisX shape", lambda m: m.add_tangent_vector_quantity(
        "t", np.ones((16, 2)), np.ones((16, 2)), np.ones((16, 3))), ValueError, "basisX"),
    ("basisY count", lambda m: m.add_tangent_vector_quantity(
        "t", np.ones((16, 2)), np.ones((16, 3)), np.ones((3, 3))), ValueError, "basisY"),
    ("lone basis", lambda m: m.add_tangent_vector_quantity(
        "t", np.ones((16, 2)), np.ones((16, 3))), TypeError, "basisY"),
    ("n_sym 0", lambda m: m.add_tangent_vector_quantity("t", np.ones((16, 2)), n_sym=0),
     ValueError, "n_sym"),
    ("n_sym float", lambda m: m.add_tangent_vector_quantity("t", np.ones((16, 2)), n_sym=2.5),
     TypeError, "n_sym"),
    ("n_sym huge", lambda m: m.add_tangent_vector_quantity("t", np.ones((16, 2)), n_sym=10**9),
     ValueError, "n_sym"),
    ("defined_on", lambda m: m.add_tangent_vector_quantity("t", np.ones((16, 2)),
                                                           defined_on="edges"),
     ValueError, "defined_on"),
    ("vectortype", lambda m: m.add_tangent_vector_quantity("t", np.ones((16, 2)),
                                                           vectortype="x"),
     ValueError, "vectortype"),
    ("kwarg", lambda m: m.add_tangent_vector_quantity("t", np.ones((16, 2)), ribon=True),
     TypeError, "ribon"),
]


@pytest.mark.parametrize("label,call,exc,word", BAD_TANGENTS, ids=[c[0] for c in BAD_TANGENTS])
def test_bad_tangent_vectors_change_nothing(label, call, exc, word):
    m = ps.register_surface_mesh("g", *grid())
    with pytest.raises(exc, match=word):
        call(m)
    assert not m.quantities


# --- one-forms ------------------------------------------------------------------------------


@pytest.mark.parametrize("quads", [False, True])
def test_one_form_of_dx_gives_unit_x_face_vectors(quads):
    m = ps.register_surface_mesh("g", *grid(quads=quads))
    values, orient = exact_form(m, m.vertices[:, 0].astype(float))
    q = m.add_one_form_quantity("dx", values, orient, enabled=True)
    assert isinstance(q, OneFormQuantity) and q.defined_on == "faces"
    np.testing.assert_allclose(q.vectors, np.tile([1, 0, 0], (m.n_faces(), 1)), atol=1e-5)
    np.testing.assert_array_equal(q.orientations, orient)


def test_one_form_orientation_flags_flip_the_edge_direction():
    m = ps.register_surface_mesh("g", *grid())
    values, orient = exact_form(m, m.vertices[:, 0].astype(float))
    flip = np.arange(len(values)) % 3 == 0
    q = m.add_one_form_vector_quantity("dx", np.where(flip, -values, values), ~flip)
    np.testing.assert_allclose(q.vectors, np.tile([1, 0, 0], (m.n_faces(), 1)), atol=1e-5)


def test_exact_form_of_a_linear_function_on_a_tilted_polygon_mesh_is_its_gradient():
    rng = np.random.default_rng(1)
    verts, faces = grid(n=5, quads=True)
    rot, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    verts = verts @ rot.T + rng.normal(size=3)
    verts[:, :] += 0.02 * rng.normal(size=verts.shape) * [[1, 1, 0]] @ rot.T  # stay planar
    m = ps.register_surface_mesh("g", verts, faces)
    a = np.array([0.3, -1.2, 0.7])
    values, orient = exact_form(m, verts @ a)
    q = m.add_one_form_vector_quantity("df", values, orient)
    normal = rot[:, 2]
    tangential = a - np.dot(a, normal) * normal
    np.testing.assert_allclose(q.vectors, np.tile(tangential, (m.n_faces(), 1)), atol=1e-4)


def _polyscope_one_form(verts, tris, edges, values, orientations):
    """polyscope's own per-triangle loop (surface_vector_quantity.cpp), for parity."""
    edge_id = {tuple(sorted(map(int, e))): i for i, e in enumerate(edges)}
    out = []
    for tri in tris:
        p = verts[tri]
        n = np.cross(p[1] - p[0], p[2] - p[0])
        area = np.linalg.norm(n) / 2
        n = n / np.linalg.norm(n)
        form, vec = [], []
        for j in range(3):
            va, vb = int(tri[j]), int(tri[(j + 1) % 3])
            e = edge_id[tuple(sorted((va, vb)))]
            canonical = (vb > va) != bool(orientations[e])
            form.append((1.0 if canonical else -1.0) * values[e])
            vec.append(np.cross(verts[vb] - verts[va], n))
        out.append(sum((form[(j + 1) % 3] - form[(j + 2) % 3]) * vec[j] for j in range(3))
                   / (6 * area))
    return np.array(out)


def test_one_form_matches_polyscopes_interpolation_on_random_forms():
    import trimesh

    rng = np.random.default_rng(4)
    sphere = trimesh.creation.icosphere(subdivisions=1)
    m = ps.register_surface_mesh("s", sphere.vertices, sphere.faces)
    values = rng.normal(size=m.n_edges())
    orient = rng.random(m.n_edges()) < 0.5
    ours = one_form_face_vectors(m, values, orient)
    ref = _polyscope_one_form(np.asarray(sphere.vertices), np.asarray(sphere.faces), m.edges,
                              values, orient)
    np.testing.assert_allclose(ours, ref, atol=1e-5)


BAD_FORMS = [
    ("orientations length", lambda m, v, o: m.add_one_form_quantity("f", v, o[:-1]),
     ValueError, "orientations"),
    ("orientations floats", lambda m, v, o: m.add_one_form_quantity("f", v, o * 0.5),
     TypeError, "orientations"),
    ("orientations 2d", lambda m, v, o: m.add_one_form_quantity("f", v, o[:, None]),
     ValueError, "orientations"),
    ("orientations none", lambda m, v, o: m.add_one_form_quantity("f", v, None), TypeError,
     "orientations"),
    ("values length", lambda m, v, o: m.add_one_form_quantity("f", v[1:], o), ValueError,
     "values"),
    ("values nan", lambda m, v, o: m.add_one_form_quantity("f", v * np.nan, o), ValueError,
     "values"),
    ("vectortype", lambda m, v, o: m.add_one_form_quantity("f", v, o, vectortype="ambient"),
     TypeError, "vectortype"),
]


@pytest.mark.parametrize("label,call,exc,word", BAD_FORMS, ids=[c[0] for c in BAD_FORMS])
def test_bad_one_forms_change_nothing(label, call, exc, word):
    m = ps.register_surface_mesh("g", *grid())
    values, orient = exact_form(m, m.vertices[:, 0].astype(float))
    with pytest.raises(exc, match=word):
        call(m, values, orient)
    assert not m.quantities


def test_integer_orientations_are_accepted():
    m = ps.register_surface_mesh("g", *grid())
    values, orient = exact_form(m, m.vertices[:, 0].astype(float))
    q = m.add_one_form_quantity("f", values, orient.astype(np.int8))
    assert q.orientations.dtype == bool


def test_replacing_keeps_the_color_and_what_the_user_set(pc):
    """A vector quantity replaced under its name keeps its default color (the next one in
    the palette is still used up) and the options the user set, unless the call passes
    them, as polyscope's persistent options do."""
    from sciscope.core.palette import next_unique_color

    first = pc.add_vector_quantity("v", np.ones((5, 3)))
    first.set_length(0.1)
    first.set_radius(0.01, relative=False)
    again = pc.add_vector_quantity("v", 2 * np.ones((5, 3)))
    assert again.get_color() == first.get_color()
    assert again.options.length.value == pytest.approx(0.1)
    assert again.options.radius == first.options.radius
    other = pc.add_vector_quantity("w", np.ones((5, 3)))  # a new name: a new color
    assert other.get_color() not in (first.get_color(), next_unique_color())
    third = pc.add_vector_quantity("v", np.ones((5, 3)), length=0.3, color=(1.0, 0.0, 0.0))
    assert third.options.length.value == pytest.approx(0.3)
    assert third.get_color() == (1.0, 0.0, 0.0)
    assert third.options.radius == first.options.radius
