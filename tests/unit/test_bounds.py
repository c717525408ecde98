"""Extents of big position arrays, in chunks and bands: the same numbers as one pass."""

from __future__ import annotations

import numpy as np
import pytest

from sciscope.core import bounds


def _one_pass(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    columns = np.ascontiguousarray(points.T, np.float64)
    low, high = columns.min(axis=1), columns.max(axis=1)
    offsets = columns - (0.5 * (low + high))[:, None]
    return low, high, float(np.sqrt((offsets * offsets).sum(axis=0).max()))


@pytest.mark.parametrize("rows", [bounds.EXTENT_CHUNK_ROWS + 1, 3 * bounds.EXTENT_CHUNK_ROWS,
                                  400_000])  # (the last in bands on the cast threads)
def test_big_extent_matches_one_pass(rows):
    points = (np.random.default_rng(rows).normal(size=(rows, 3)) * 50 + 3).astype(np.float32)
    points[rows // 3] = (900.0, -700.0, 5.0)  # the extremes in a middle chunk
    low, high, radius = bounds.big_extent(points)
    want_low, want_high, want_radius = _one_pass(points)
    assert np.array_equal(low, want_low) and np.array_equal(high, want_high)
    assert radius == want_radius


def test_column_min_max_in_chunks_keeps_the_dtype_and_nan():
    points = np.random.default_rng(1).normal(size=(100_000, 3)).astype(np.float32)
    low, high = bounds.column_min_max(points)
    assert low.dtype == np.float32 and np.array_equal(low, points.min(axis=0))
    assert np.array_equal(high, points.max(axis=0))
    points[77_777, 1] = np.nan
    low, high = bounds.column_min_max(points)
    assert np.isnan(low[1]) and np.isnan(high[1]) and not np.isnan(low[0])
