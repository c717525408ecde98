"""Triangle meshes take shortcuts in triangulation and normals: same answers as the loops."""

from __future__ import annotations

import numpy as np

from sciscope.structures.polygons import read_faces, triangulate, vertex_normals


def _fan_reference(faces: list[list[int]]):
    corners, face, halfedge, c = [], [], [], 0
    for f, row in enumerate(faces):
        d = len(row)
        for i in range(1, d - 1):
            corners.append((c, c + i, c + i + 1))
            face.append(f)
            halfedge.append((c if i == 1 else 0xFFFFFFFF, c + i,
                             c + i + 1 if i + 1 == d - 1 else 0xFFFFFFFF))
        c += d
    return np.array(corners), np.array(face), np.array(halfedge)


def test_triangle_shortcut_matches_the_general_fan():
    rng = np.random.default_rng(1)
    faces = rng.integers(0, 50, size=(40, 3)).tolist()
    tri = triangulate(read_faces(np.array(faces), 50))
    corners, face, halfedge = _fan_reference(faces)
    assert np.array_equal(tri.corners, corners) and tri.corners.dtype == np.uint32
    assert np.array_equal(tri.face, face) and np.array_equal(tri.halfedge, halfedge)
    # Triangles padded with -1 find the shortcut by their degrees.
    padded = triangulate(read_faces(np.c_[faces, np.full(40, -1)], 50))
    assert padded.identity and np.array_equal(padded.halfedge, halfedge)
    assert not padded.corners.flags.writeable  # shared ids: read-only
    mixed = [[0, 1, 2, 3], [3, 4, 5], [5, 6, 7, 8, 9]]
    tri = triangulate(read_faces(mixed, 10))
    assert not tri.identity
    corners, face, halfedge = _fan_reference(mixed)
    assert np.array_equal(tri.corners, corners) and np.array_equal(tri.halfedge, halfedge)


def test_vertex_normals_match_a_per_triangle_loop():
    rng = np.random.default_rng(2)
    pos = rng.normal(size=(30, 3))
    tris = rng.integers(0, 25, size=(60, 3))  # vertices 25..29 unused: +z
    expect = np.zeros((30, 3))
    for a, b, c in tris:
        n = np.cross(pos[b] - pos[a], pos[c] - pos[a])
        expect[[a, b, c]] += n
    length = np.linalg.norm(expect, axis=1, keepdims=True)
    expect = np.where(length > 0, expect / np.maximum(length, 1e-300), [0.0, 0.0, 1.0])
    got = vertex_normals(pos, tris.astype(np.uint32))
    assert got.dtype == np.float32
    assert np.abs(got - expect).max() < 1e-4


def test_unpadded_face_arrays_read_as_the_padded_path_reads_them():
    """A face array without -1 padding skips the masks; the polygons are the same as
    those of the padded path, where one padded row forces the masks."""
    rng = np.random.default_rng(3)
    for k in (3, 4):
        faces = rng.integers(0, 30, size=(25, k))
        fast = read_faces(faces, 30)
        padded = read_faces(np.c_[faces, np.full(25, -1)], 30)
        assert fast.corner_vertex.dtype == np.uint32 and fast.face_start.dtype == np.int64
        assert np.array_equal(fast.corner_vertex, padded.corner_vertex)
        assert np.array_equal(fast.face_start, padded.face_start)
        assert np.array_equal(fast.face_start, np.arange(0, 25 * k + 1, k))
        # The starts of one-degree faces are made on demand; their degrees are known.
        assert fast.starts is None and fast.uniform_degree == k and fast.n_faces == 25
        assert np.array_equal(fast.degrees(), padded.degrees())
