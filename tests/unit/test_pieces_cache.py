"""Whether a closed mesh is one piece, kept in the user cache under its triangles' digest."""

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


def _sphere() -> tuple[np.ndarray, int]:
    sphere = trimesh.creation.icosphere(subdivisions=3)
    return sphere.faces.astype(np.uint32), len(sphere.vertices)


def _two_spheres() -> tuple[np.ndarray, int]:
    faces, n = _sphere()
    return np.concatenate([faces, faces + n]), 2 * n


def _count_searches(monkeypatch) -> list:
    calls = []
    search = hidden_side.vertex_pieces

    def counted(*args):
        calls.append(1)
        return search(*args)

    monkeypatch.setattr(hidden_side, "vertex_pieces", counted)
    return calls


def _entry(cache_dir):
    (entry,) = cache_dir.glob("pieces-*.npy")
    return entry


def test_one_piece_is_known_without_a_search_the_next_time(cache_dir, monkeypatch):
    faces, n = _sphere()
    searches = _count_searches(monkeypatch)
    assert not hidden_side.known_vertex_pieces(faces, n).any()
    np.testing.assert_array_equal(np.load(_entry(cache_dir)), [1])
    labels = hidden_side.known_vertex_pieces(faces, n)
    assert labels.shape == (n,) and not labels.any()
    assert len(searches) == 1


def test_several_pieces_are_searched_each_time(cache_dir, monkeypatch):
    faces, n = _two_spheres()
    searches = _count_searches(monkeypatch)
    first = hidden_side.known_vertex_pieces(faces, n)
    assert len(np.unique(first)) == 2
    np.testing.assert_array_equal(np.load(_entry(cache_dir)), [0])  # no labels stored
    np.testing.assert_array_equal(hidden_side.known_vertex_pieces(faces, n), first)
    assert len(searches) == 2


def test_other_triangles_or_counts_are_other_entries(cache_dir):
    faces, n = _sphere()
    assert not hidden_side.known_vertex_pieces(faces, n).any()
    # An unused vertex is a piece of its own.
    assert hidden_side.known_vertex_pieces(faces, n + 1)[-1] == n
    hidden_side.known_vertex_pieces(faces[::-1].copy(), n)
    assert len(list(cache_dir.glob("pieces-*.npy"))) == 3


@pytest.mark.parametrize("damage", [b"not an array", np.array([1, 1], np.int8),
                                    np.array([1], np.int32)])
def test_a_damaged_entry_means_a_search(cache_dir, monkeypatch, damage):
    faces, n = _two_spheres()
    expected = hidden_side.known_vertex_pieces(faces, n)
    entry = _entry(cache_dir)
    if isinstance(damage, bytes):
        entry.write_bytes(damage)
    else:
        np.save(entry, damage)  # (a wrong shape, or a wrong type that claims one piece)
    searches = _count_searches(monkeypatch)
    np.testing.assert_array_equal(hidden_side.known_vertex_pieces(faces, n), expected)
    assert len(searches) == 1


def test_small_meshes_are_searched_without_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SCISCOPE_CACHE_DIR", str(tmp_path))
    faces, n = _two_spheres()
    assert faces.shape[0] < hidden_side.CACHED_PIECES_MIN_TRIANGLES
    hidden_side.known_vertex_pieces(faces, n)
    assert not list(tmp_path.glob("pieces-*"))
