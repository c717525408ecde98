"""The user cache: matcaps come back identical from it, and a broken entry is rebuilt."""

from __future__ import annotations

import numpy as np
import pytest

from sciscope import _cache
from sciscope.core import colormaps, materials
from sciscope.core.matcap import render_matcap

MEMOIZED = (materials._builtin_images, materials._builtin_srgb, colormaps._catalog_table)


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """An empty user cache, with the in-process memos of cached tables cleared around."""
    monkeypatch.setenv("SCISCOPE_CACHE_DIR", str(tmp_path))
    for memo in MEMOIZED:
        memo.cache_clear()
    yield tmp_path
    for memo in MEMOIZED:
        memo.cache_clear()


def test_matcap_cache_round_trip_and_corrupt_entry(cache_dir):
    first = materials._builtin_images("wax")
    (entry,) = cache_dir.glob("matcap-*.npy")
    materials._builtin_images.cache_clear()
    again = materials._builtin_images("wax")
    assert np.array_equal(first, again) and not again.flags.writeable
    assert np.array_equal(again, render_matcap("wax").astype(np.float32))
    entry.write_bytes(b"\x93NUMPY broken")
    materials._builtin_images.cache_clear()
    rebuilt = materials._builtin_images("wax")
    assert np.array_equal(rebuilt, first)
    assert np.load(entry).shape == first.shape  # rewritten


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


def test_srgb_matcap_entry_matches_conversion(cache_dir):
    codes = materials.material_srgb_u8("clay")
    assert codes.dtype == np.uint8 and not codes.flags.writeable
    assert len(list(cache_dir.glob("matcap-srgb8-*.npy"))) == 1
    expected = materials.linear_to_srgb_u8(render_matcap("clay").astype(np.float32))
    assert np.array_equal(codes, expected)
    materials._builtin_srgb.cache_clear()
    assert np.array_equal(materials.material_srgb_u8("clay"), expected)  # from the file


def test_linear_to_srgb_codes():
    codes = materials.linear_to_srgb_u8(np.array([-1.0, 0.0, 0.0031308, 0.18, 1.0, 2.0]))
    assert codes.tolist() == [0, 0, 10, 118, 255, 255]


def test_colormap_tables_come_back_from_the_cache(cache_dir):
    from cmap import Colormap

    first = colormaps.colormap_table("viridis")
    (entry,) = cache_dir.glob("colormap-*.npy")
    expected = np.asarray(Colormap("bids:viridis").lut(colormaps.LUT_SIZE), np.float32)
    assert np.array_equal(first, expected) and not first.flags.writeable
    entry.write_bytes(b"not an array")
    colormaps._catalog_table.cache_clear()
    assert np.array_equal(colormaps.colormap_table("viridis"), expected)  # rebuilt
    colormaps._catalog_table.cache_clear()
    other = colormaps.colormap_table("cmocean:thermal")  # not a polyscope name
    assert other.shape == (colormaps.LUT_SIZE, 4)
    assert len(list(cache_dir.glob("colormap-*.npy"))) == 1


def test_derived_arrays_of_builtins_are_kept_and_of_user_materials_not(cache_dir, monkeypatch):
    calls = []

    def build():
        calls.append(1)
        return np.arange(6, dtype=np.float32)

    first = materials.derived_array("thing", "clay", build, np.float32, b"code v1")
    again = materials.derived_array("thing", "clay", build, np.float32, b"code v1")
    assert np.array_equal(first, again) and len(calls) == 1
    materials.derived_array("thing", "clay", build, np.float32, b"code v2")  # new code
    assert len(calls) == 2 and len(list(cache_dir.glob("thing-*.npy"))) == 2
    monkeypatch.setitem(materials._user_materials, "mine", np.zeros((4, 2, 2, 3), np.float32))
    for _ in range(2):
        assert materials.derived_array("thing", "mine", build, np.float32).tolist() == \
            list(range(6))
    assert len(calls) == 4 and len(list(cache_dir.glob("thing-*.npy"))) == 2


def test_separability_of_builtins_comes_back_from_the_cache(cache_dir):
    materials._separable.cache_clear()
    assert materials.is_separable("wax") is materials._codes_separable("wax") is True
    (entry,) = cache_dir.glob("matcap-separable-*.npy")
    assert np.load(entry).tolist() == [True]
    materials._separable.cache_clear()
