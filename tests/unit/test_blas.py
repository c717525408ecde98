"""Products in chunks kept on one BLAS thread: the same results as the plain products."""

from __future__ import annotations

import numpy as np
import pytest

from sciscope.core import blas
from sciscope.core.validation import fits_float32


@pytest.mark.parametrize("size", [0, 1, blas.CHUNK_VALUES, blas.CHUNK_VALUES + 1, 30_001, 65_536])
def test_sum_of_squares_matches_vdot(size):
    values = np.random.default_rng(size).normal(size=size)
    assert blas.sum_of_squares(values) == pytest.approx(float(np.vdot(values, values)),
                                                        rel=1e-12, abs=1e-300)


def test_a_bad_value_in_a_late_chunk_fails_the_range_check():
    values = np.ones((20_000, 3))
    assert fits_float32(values)
    for bad in (np.nan, np.inf, -np.inf, 1e300):
        spoiled = values.copy()
        spoiled[-1, 2] = bad
        assert not fits_float32(spoiled)


@pytest.mark.parametrize("rows", [0, 5, 131_040, 131_041, 300_000])
def test_row_squared_lengths_match_the_row_sums(rows):
    arrows = np.random.default_rng(rows).normal(size=(rows, 3)).astype(np.float32)
    got = blas.row_squared_lengths(arrows)
    assert got.shape == (rows,) and got.dtype == np.float32
    assert np.allclose(got, np.square(arrows).sum(axis=1), rtol=1e-6)


@pytest.mark.parametrize("rows", [0, 7, blas.AFFINE_ROWS, blas.AFFINE_ROWS + 1, 100_000])
def test_affine_matches_the_matrix_product(rows):
    rng = np.random.default_rng(rows)
    points, matrix = rng.normal(size=(rows, 3)), np.eye(4)
    matrix[:3] = rng.normal(size=(3, 4))
    expected = points @ matrix[:3, :3].T + matrix[:3, 3]
    got = blas.affine(points, matrix)
    assert got.shape == (rows, 3) and np.allclose(got, expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("rows", [0, 1, blas.LONGEST_CHUNK_ROWS, blas.LONGEST_CHUNK_ROWS + 1,
                                  100_000])
def test_longest_row_squared_matches_the_largest_row_sum(rows):
    arrows = np.random.default_rng(rows).normal(size=(rows, 3)).astype(np.float32)
    if rows:
        arrows[rows // 2] *= 10  # the longest, in a middle chunk
    expected = float(np.square(arrows).sum(axis=1).max()) if rows else 0.0
    assert blas.longest_row_squared(arrows) == pytest.approx(expected, rel=1e-6)


def test_longest_row_squared_reports_overflow_and_nan():
    arrows = np.ones((20_000, 3), np.float32)
    arrows[-1] = 3e19  # its square overflows float32
    with np.errstate(over="ignore"):
        assert blas.longest_row_squared(arrows) == np.inf
    arrows[-1] = np.nan
    assert np.isnan(blas.longest_row_squared(arrows))
