"""Products that stay on one BLAS thread.

OpenBLAS splits a dot product over its threads from 10,001 values (a matrix-vector one
from about a million rows), and those threads then spin for ~0.1 s after the call. On a
machine that rasterizes on its CPU that takes a core from the frame drawn next: a
1e4-edge curve network's position update and frame took 78 ms on two cores instead of
52. The products here run in chunks below those sizes: the same sums, one thread.
"""

from __future__ import annotations

import numpy as np

#: values a chunk holds: below OpenBLAS's threshold for splitting a dot product
CHUNK_VALUES = 8190
_ONES3 = {np.dtype(np.float32): np.ones(3, np.float32), np.dtype(np.float64): np.ones(3)}


def sum_of_squares(values: np.ndarray) -> float:
    """The sum of the squares of a float array's values (inf past the float range)."""
    flat = values.ravel()
    if flat.size <= CHUNK_VALUES:
        return float(flat.dot(flat))
    return float(sum(part.dot(part) for part in
                     (flat[i:i + CHUNK_VALUES] for i in range(0, flat.size, CHUNK_VALUES))))


def row_squared_lengths(rows: np.ndarray) -> np.ndarray:
    """Squared lengths of the rows of an (n, 3) float array, by products with ones (four
    times as fast as a sum over the short axis)."""
    squares = np.square(rows)
    ones = _ONES3[rows.dtype]
    step = CHUNK_VALUES * 16  # matrix-vector products split far later than dot products
    if rows.shape[0] <= step:
        return squares @ ones
    return np.concatenate([squares[i:i + step] @ ones for i in range(0, rows.shape[0], step)])


#: rows a chunk of :func:`longest_row_squared` squares at once: its temporaries (96 KiB)
#: stay under glibc's mmap threshold, so each chunk reuses the last one's memory where a
#: whole-array square would be fresh pages (~0.5 ms of 1e5 vectors' registration)
LONGEST_CHUNK_ROWS = 8192


def longest_row_squared(rows: np.ndarray) -> float:
    """The largest squared length of the rows of an (n, 3) float array (0 for none; inf
    past the float range)."""
    ones = _ONES3[rows.dtype]
    maxima = [(np.square(rows[i:i + LONGEST_CHUNK_ROWS]) @ ones).max()
              for i in range(0, rows.shape[0], LONGEST_CHUNK_ROWS)]
    return float(np.max(maxima)) if maxima else 0.0


#: rows of an (n, 3) x (3, 3) product below OpenBLAS's threshold for splitting it
AFFINE_ROWS = 32768


def affine(points: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``points @ matrix[:3, :3].T + matrix[:3, 3]`` for (n, 3) points and a 4x4 matrix."""
    linear, shift = matrix[:3, :3].T, matrix[:3, 3]
    if points.shape[0] <= AFFINE_ROWS:
        return points @ linear + shift
    out = np.empty((points.shape[0], 3), np.result_type(points, linear))
    for i in range(0, points.shape[0], AFFINE_ROWS):
        np.matmul(points[i:i + AFFINE_ROWS], linear, out=out[i:i + AFFINE_ROWS])
    out += shift
    return out
