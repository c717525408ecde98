"""The user cache: matcaps come back identical from it, and a broken entry is rebuilt."""

from __future__ import annotations

import numpy as np

from sciscope import _cache
from sciscope.core import materials
from sciscope.core.matcap import render_matcap


def test_matcap_cache_round_trip_and_corrupt_entry(tmp_path, monkeypatch):
    monkeypatch.setenv("SCISCOPE_CACHE_DIR", str(tmp_path))
    materials._builtin_images.cache_clear()
    try:
        first = materials._builtin_images("wax")
        (entry,) = tmp_path.glob("matcap-*.npy")
        materials._builtin_images.cache_clear()
        again = materials._builtin_images("wax")
        assert np.array_equal(first, again) and not again.flags.writeable
        assert np.array_equal(again, render_matcap("wax").astype(np.float32))
        entry.write_bytes(b"\x93NUMPY broken")
        materials._builtin_images.cache_clear()
        rebuilt = materials._builtin_images("wax")
        assert np.array_equal(rebuilt, first)
        assert np.load(entry).shape == first.shape  # rewritten
    finally:
        materials._builtin_images.cache_clear()


def test_unwritable_cache_folder_is_ignored(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    monkeypatch.setenv("SCISCOPE_CACHE_DIR", str(blocker / "sub"))
    path = _cache.cache_path("thing", "key")
    _cache.write_cached(path, b"data")  # no error
    assert _cache.read_cached(path) is None
    assert path.parent == blocker / "sub"


def test_keys_differ_by_every_part(tmp_path, monkeypatch):
    monkeypatch.setenv("SCISCOPE_CACHE_DIR", str(tmp_path))
    paths = {_cache.cache_path("k", a, b) for a in ("x", "y") for b in (b"1", b"2")}
    assert len(paths) == 4
    assert _cache.cache_path("k", "ab", "c") != _cache.cache_path("k", "a", "bc")
