"""A closed mesh's connected pieces kept in the user cache under its triangles' digest."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from sciscope.render import hidden_side


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("SCISCOPE_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(hidden_side, "CACHED_PIECES_MIN_TRIANGLES", 10)
    return tmp_path


def _two_spheres() -> tuple[np.ndarray, int]:
    a = trimesh.creation.icosphere(subdivisions=2)
    n = len(a.vertices)
    return np.concatenate([a.faces, a.faces + n]).astype(np.uint32), 2 * n


def _searched_never(monkeypatch):
    def fail(*args):
        raise AssertionError("searched again")

    monkeypatch.setattr(hidden_side, "vertex_pieces", fail)


def test_pieces_are_read_back_from_the_cache(cache_dir, monkeypatch):
    faces, n = _two_spheres()
    searched = hidden_side.known_vertex_pieces(faces, n)
    np.testing.assert_array_equal(searched, hidden_side.vertex_pieces(faces, n))
    assert len(np.unique(searched)) == 2
    assert len(list(cache_dir.glob("pieces-*.npy"))) == 1
    _searched_never(monkeypatch)
    np.testing.assert_array_equal(hidden_side.known_vertex_pieces(faces, n), searched)


def test_one_piece_is_stored_without_labels(cache_dir, monkeypatch):
    sphere = trimesh.creation.icosphere(subdivisions=3)
    faces, n = sphere.faces.astype(np.uint32), len(sphere.vertices)
    assert not hidden_side.known_vertex_pieces(faces, n).any()
    (entry,) = cache_dir.glob("pieces-*.npy")
    assert np.load(entry).size == 0
    _searched_never(monkeypatch)
    labels = hidden_side.known_vertex_pieces(faces, n)
    assert labels.shape == (n,) and not labels.any()


def test_other_triangles_or_counts_are_other_entries(cache_dir):
    faces, n = _two_spheres()
    hidden_side.known_vertex_pieces(faces, n)
    hidden_side.known_vertex_pieces(faces, n + 1)  # an unused vertex: a piece of its own
    hidden_side.known_vertex_pieces(faces[::-1].copy(), n)
    assert len(list(cache_dir.glob("pieces-*.npy"))) == 3


def test_a_damaged_entry_is_searched_again(cache_dir):
    faces, n = _two_spheres()
    expected = hidden_side.known_vertex_pieces(faces, n)
    (entry,) = cache_dir.glob("pieces-*.npy")
    np.save(entry, np.full(n, n + 5, np.int32))  # labels out of range
    np.testing.assert_array_equal(hidden_side.known_vertex_pieces(faces, n), expected)
    np.save(entry, np.zeros(3, np.int32))  # the wrong length
    np.testing.assert_array_equal(hidden_side.known_vertex_pieces(faces, n), expected)
    entry.write_bytes(b"not an array")
    np.testing.assert_array_equal(hidden_side.known_vertex_pieces(faces, n), expected)


def test_small_meshes_are_searched_without_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SCISCOPE_CACHE_DIR", str(tmp_path))
    faces, n = _two_spheres()
    assert faces.shape[0] < hidden_side.CACHED_PIECES_MIN_TRIANGLES
    hidden_side.known_vertex_pieces(faces, n)
    assert not list(tmp_path.glob("pieces-*"))
