"""SurfaceMesh: face formats, element counts, edges, fan triangulation, bad faces."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene
from sciscope.structures.polygons import NO_EDGE

# a square split in two triangles
SQ_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
TRIS = np.array([[0, 1, 2], [0, 2, 3]])

# a cube as 6 quads
CUBE_V = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
CUBE_Q = np.array(
    [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
)

# a triangle, a quad and a pentagon sharing edges
MIX_V = np.array(
    [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0], [1.5, 2, 0]], float
)
MIX_F = [[0, 1, 4, 3], [1, 2, 5, 4], [4, 5, 6]]


def test_triangle_mesh_counts():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    assert m.element_counts() == {
        "vertices": 4, "faces": 2, "edges": 5, "halfedges": 6, "corners": 6
    }  # fmt: skip
    assert (m.n_vertices(), m.n_faces(), m.n_edges(), m.n_corners(), m.n_halfedges()) == (
        4, 2, 5, 6, 6
    )  # fmt: skip
    np.testing.assert_array_equal(m.triangle_vertices, TRIS)
    assert m.vertices.dtype == np.float32


def test_quad_mesh_counts_and_euler():
    m = ps.register_surface_mesh("cube", CUBE_V, CUBE_Q)
    c = m.element_counts()
    assert c["vertices"] == 8 and c["faces"] == 6 and c["edges"] == 12
    assert c["corners"] == 24 and c["halfedges"] == 24
    assert c["vertices"] - c["edges"] + c["faces"] == 2
    assert m.triangle_vertices.shape == (12, 3)
    assert m.triangulation.face.tolist() == [f for f in range(6) for _ in range(2)]


def test_mixed_polygons_list_of_lists():
    m = ps.register_surface_mesh("mix", MIX_V, MIX_F)
    assert m.n_faces() == 3
    assert m.n_corners() == 11
    assert m.polygons.degrees().tolist() == [4, 4, 3]
    assert m.polygons.face_start.tolist() == [0, 4, 8, 11]
    assert m.polygons.corner_vertex.tolist() == [0, 1, 4, 3, 1, 2, 5, 4, 4, 5, 6]
    assert m.n_edges() == 9  # 11 halfedges, edges (1,4) and (4,5) shared
    assert m.triangle_vertices.shape == (5, 3)


def test_mixed_polygons_as_padded_array_equal_list_form():
    padded = np.array([[0, 1, 4, 3], [1, 2, 5, 4], [4, 5, 6, -1]])
    a = ps.register_surface_mesh("padded", MIX_V, padded)
    b = ps.register_surface_mesh("lists", MIX_V, MIX_F)
    np.testing.assert_array_equal(a.polygons.corner_vertex, b.polygons.corner_vertex)
    np.testing.assert_array_equal(a.polygons.face_start, b.polygons.face_start)
    np.testing.assert_array_equal(a.edges, b.edges)
    np.testing.assert_array_equal(a.triangle_vertices, b.triangle_vertices)


def test_rectangular_list_with_padding_is_accepted():
    m = ps.register_surface_mesh("m", MIX_V, [[0, 1, 4, 3], [4, 5, 6, -1]])
    assert m.polygons.degrees().tolist() == [4, 3]


def test_faces_as_uint_and_whole_float_arrays():
    a = ps.register_surface_mesh("a", SQ_V, TRIS.astype(np.uint32))
    b = ps.register_surface_mesh("b", SQ_V, TRIS.astype(np.float64))
    np.testing.assert_array_equal(a.triangle_vertices, TRIS)
    np.testing.assert_array_equal(b.triangle_vertices, TRIS)


def test_edges_in_first_appearance_order():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    # halfedges in order: 0-1, 1-2, 2-0, 0-2 (dup), 2-3, 3-0
    assert m.edges.tolist() == [[0, 1], [1, 2], [0, 2], [2, 3], [0, 3]]
    assert m.edges.dtype == np.uint32
    # each halfedge maps to its undirected edge
    tail, tip = m._halfedges
    edge_of_he = m._edges[1]
    for h in range(m.n_halfedges()):
        assert sorted(m.edges[edge_of_he[h]].tolist()) == sorted([int(tail[h]), int(tip[h])])


def test_halfedges_follow_the_face_loops():
    m = ps.register_surface_mesh("mix", MIX_V, MIX_F)
    tail, tip = m._halfedges
    assert tail.tolist() == [0, 1, 4, 3, 1, 2, 5, 4, 4, 5, 6]
    assert tip.tolist() == [1, 4, 3, 0, 2, 5, 4, 1, 5, 6, 4]


def test_fan_triangulation_of_a_quad_marks_the_diagonal():
    m = ps.register_surface_mesh("q", SQ_V, [[0, 1, 2, 3]])
    tri = m.triangulation
    assert tri.corners.tolist() == [[0, 1, 2], [0, 2, 3]]
    np.testing.assert_array_equal(m.triangle_vertices, [[0, 1, 2], [0, 2, 3]])
    # sides (0,1),(1,2),(2,0): the diagonal (2,0) / (0,2) is interior
    assert m.triangle_edges[0, 2] == NO_EDGE and m.triangle_edges[1, 0] == NO_EDGE
    assert tri.halfedge[0, 2] == NO_EDGE and tri.halfedge[1, 0] == NO_EDGE
    assert m.triangle_edges.dtype == np.uint32 and int(NO_EDGE) == 0xFFFFFFFF
    real = m.triangle_edges[m.triangle_edges != NO_EDGE]
    assert sorted(real.tolist()) == [0, 1, 2, 3]
    assert tri.halfedge[0, 0] == 0 and tri.halfedge[0, 1] == 1
    assert tri.halfedge[1, 1] == 2 and tri.halfedge[1, 2] == 3


def test_fan_triangulation_of_a_pentagon():
    v = np.array([[np.cos(a), np.sin(a), 0.0] for a in np.linspace(0, 2 * np.pi, 6)[:-1]])
    m = ps.register_surface_mesh("p", v, [[0, 1, 2, 3, 4]])
    tri = m.triangulation
    assert tri.corners.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4]]
    interior = m.triangle_edges == NO_EDGE
    assert interior.tolist() == [
        [False, False, True], [True, False, True], [True, False, False]
    ]  # fmt: skip
    # every polygon side appears exactly once among the triangle sides
    assert sorted(m.triangle_edges[~interior].tolist()) == [0, 1, 2, 3, 4]
    assert sorted(tri.halfedge[~interior].tolist()) == [0, 1, 2, 3, 4]


def test_triangles_have_no_interior_sides():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    assert not np.any(m.triangle_edges == NO_EDGE)
    np.testing.assert_array_equal(
        m.triangulation.halfedge, np.arange(6, dtype=np.uint32).reshape(2, 3)
    )


def test_mixed_triangulation_face_map():
    m = ps.register_surface_mesh("mix", MIX_V, MIX_F)
    assert m.triangulation.face.tolist() == [0, 0, 1, 1, 2]
    assert int((m.triangle_edges != NO_EDGE).sum()) == 11  # one per halfedge


def test_2d_vertices_get_z_zero():
    m = ps.register_surface_mesh("flat", SQ_V[:, :2], TRIS)
    assert m.vertices.shape == (4, 3)
    np.testing.assert_array_equal(m.vertices[:, 2], 0.0)
    np.testing.assert_array_equal(m.vertices[:, :2], SQ_V[:, :2])


def test_vertices_are_read_only_copies():
    v = SQ_V.copy()
    m = ps.register_surface_mesh("m", v, TRIS)
    v[0, 0] = 99.0
    assert m.vertices[0, 0] == 0.0
    with pytest.raises(ValueError):
        m.vertices[0, 0] = 1.0


def test_vertex_normals_of_a_flat_square_point_up():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    np.testing.assert_allclose(m.vertex_normals(), np.tile([0, 0, 1], (4, 1)), atol=1e-6)


def test_update_vertex_positions():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    v0 = m.data_version
    m.update_vertex_positions(SQ_V * 2.0)
    assert m.data_version == v0 + 1
    np.testing.assert_array_equal(m.vertices, SQ_V * 2.0)
    with pytest.raises(ValueError, match="'vertices'"):
        m.update_vertex_positions(SQ_V[:3])
    np.testing.assert_array_equal(m.vertices, SQ_V * 2.0)
    assert m.data_version == v0 + 1


def test_default_surface_mesh_options_match_polyscope():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    assert m.get_edge_width() == 0.0
    assert m.get_edge_color() == (0.0, 0.0, 0.0)
    assert m.get_smooth_shade() is False
    assert m.get_material() == "clay"
    assert m.get_back_face_policy() == "different"
    assert m.get_transparency() == 1.0


def test_default_back_face_color_is_one_minus_surface_color():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    np.testing.assert_allclose(m.get_back_face_color(), 1.0 - np.array(m.get_color()))


def test_mesh_option_setters_validate():
    m = ps.register_surface_mesh("m", SQ_V, TRIS)
    with pytest.raises(ValueError, match="'policy'"):
        m.set_back_face_policy("hide")
    with pytest.raises(ValueError, match="'width'"):
        m.set_edge_width(-1.0)
    with pytest.raises(TypeError, match="'val'"):
        m.set_smooth_shade(1)
    with pytest.raises(ValueError, match="'color'"):
        m.set_edge_color((0.0, 0.0))
    assert m.get_back_face_policy() == "different"
    assert m.get_edge_width() == 0.0


# --- bad faces ------------------------------------------------------------------------------

BAD_FACES = {
    "index_out_of_range": [[0, 1, 4]],
    "negative_index_in_lists": [[0, 1, 2, 3], [0, -1, 2]],
    "too_few_columns": np.array([[0, 1], [1, 2]]),
    "row_with_two_vertices": [[0, 1, 2], [0, 1]],
    "padding_in_the_middle": np.array([[0, 1, -1, 2]]),
    "padding_in_first_three": np.array([[0, -1, 2, 3]]),
    "fractional_indices": [[0, 1.5, 2]],
    "fractional_in_lists": [[0, 1, 2, 3], [0, 1.5, 2]],
    "nan_index": np.array([[0.0, np.nan, 2.0]]),
    "one_dimensional": np.array([0, 1, 2]),
    "three_dimensional": np.zeros((1, 3, 1), dtype=int),
}


@pytest.mark.parametrize("faces", list(BAD_FACES.values()), ids=list(BAD_FACES))
def test_invalid_faces_raise_naming_faces_and_register_nothing(faces):
    with pytest.raises(ValueError, match="faces"):
        ps.register_surface_mesh("bad", SQ_V, faces)
    assert not ps.has_surface_mesh("bad")
    assert ps.get_all_structures() == []


@pytest.mark.parametrize("faces", list(BAD_FACES.values()), ids=list(BAD_FACES))
def test_invalid_faces_leave_the_existing_mesh_untouched(faces):
    good = ps.register_surface_mesh("m", SQ_V, TRIS)
    version = scene.registry.version
    with pytest.raises(ValueError, match="faces"):
        ps.register_surface_mesh("m", SQ_V, faces)
    assert ps.get_surface_mesh("m") is good
    np.testing.assert_array_equal(good.triangle_vertices, TRIS)
    assert scene.registry.version == version


@pytest.mark.parametrize(
    "faces",
    [[["a", "b", "c"]], "abc", np.array([[True, True, False]]), 3],
    ids=["strings", "string", "bools", "scalar"],
)
def test_non_numeric_faces_raise_type_error_naming_faces(faces):
    with pytest.raises(TypeError, match="faces"):
        ps.register_surface_mesh("bad", SQ_V, faces)
    assert not ps.has_surface_mesh("bad")


def test_negative_index_other_than_minus_one_is_rejected():
    with pytest.raises(ValueError, match="faces"):
        ps.register_surface_mesh("bad", SQ_V, np.array([[0, 1, 2, -2]]))


@pytest.mark.parametrize(
    "vertices",
    [np.zeros((4, 4)), np.zeros(4), [[0, 0, np.nan]] * 4, np.ones((4, 3), dtype=complex)],
    ids=["four_columns", "flat", "nan", "complex"],
)
def test_invalid_vertices_raise_naming_vertices(vertices):
    with pytest.raises((ValueError, TypeError), match="'vertices'"):
        ps.register_surface_mesh("bad", vertices, TRIS)
    assert not ps.has_surface_mesh("bad")


def test_empty_mesh():
    m = ps.register_surface_mesh("empty", np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    assert m.element_counts() == {
        "vertices": 0, "faces": 0, "edges": 0, "halfedges": 0, "corners": 0
    }  # fmt: skip
    assert m.triangle_vertices.shape == (0, 3)
