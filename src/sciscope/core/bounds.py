"""Bounding boxes: per-column minima and maxima, object extents and world boxes."""

from __future__ import annotations

import numpy as np

from .._threads import run_bands
from .array_cache import keep, kept
from .blas import row_squared_lengths
from .validation import PARALLEL_CAST_VALUES, cast_threads

#: rows of a big array that its extent passes take at a time (a chunk's copies stay in
#: the core's cache)
EXTENT_CHUNK_ROWS = 32_768


def column_min_max(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) over the rows of a 2D array; NaN propagates as in ``min(axis=0)``.

    A reduction per column: numpy's ``min(axis=0)`` over a few columns walks the rows one
    at a time and is about 14 times slower on (N, 3) arrays. A big array goes in chunks,
    each copied transposed: the strided columns read all of its memory once a reduction
    (six times for three columns), the copies once (10M points: 27 -> 16 ms here).
    """
    a = np.asarray(points)
    if a.ndim != 2 or a.shape[0] <= EXTENT_CHUNK_ROWS:
        low = np.array([a[:, k].min() for k in range(a.shape[1])], dtype=a.dtype)
        high = np.array([a[:, k].max() for k in range(a.shape[1])], dtype=a.dtype)
        return low, high
    lows, highs = [], []
    for i in range(0, a.shape[0], EXTENT_CHUNK_ROWS):
        columns = np.ascontiguousarray(a[i:i + EXTENT_CHUNK_ROWS].T)
        lows.append(columns.min(axis=1))
        highs.append(columns.max(axis=1))
    return np.min(lows, axis=0), np.max(highs, axis=0)


def big_extent(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """(low, high) of big (N, 3) positions as float64 and the largest distance from the
    box center, each pass in bands on the cast threads (numpy's reductions release the
    interpreter lock): 10M points' extent was most of their first frame on a GPU host,
    ~270 ms of single-threaded passes over the memory."""
    pool, workers = cast_threads() if points.size >= PARALLEL_CAST_VALUES else (None, 1)
    n = points.shape[0]
    bands = run_bands(pool, workers, n, lambda rows: column_min_max(points[rows]))
    low = np.min([b[0] for b in bands], axis=0).astype(np.float64)
    high = np.max([b[1] for b in bands], axis=0).astype(np.float64)
    center = 0.5 * (low + high)
    longest = np.max(run_bands(pool, workers, n,
                               lambda rows: _longest_offset(points[rows], center)))
    return low, high, float(np.sqrt(longest))


def _longest_offset(points: np.ndarray, center: np.ndarray) -> float:
    """The largest squared distance of ``points`` from ``center``: chunks copied
    transposed as float64 (operations along the short rows of (N, 3) are slow in numpy)
    and worked in place, so their memory is reused (whole-array temporaries were fresh
    pages)."""
    maxima = []
    column_center = center[:, None]
    for i in range(0, points.shape[0], EXTENT_CHUNK_ROWS):
        offsets = np.array(points[i:i + EXTENT_CHUNK_ROWS].T, dtype=np.float64, order="C")
        offsets -= column_center
        np.square(offsets, out=offsets)
        maxima.append(offsets.sum(axis=0).max())
    return float(np.max(maxima))  # (NaN propagates)


# The eight corners of a box as picks of low (0) or high (1) per axis.
_CORNER_PICKS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], bool)


def box_corners(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The eight corners (8, 3) of the box ``low``..``high``."""
    return np.where(_CORNER_PICKS, np.asarray(high, float), np.asarray(low, float))


def world_extents(extents: list, transforms: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World boxes and length scales of many objects in one numpy pass.

    ``extents``: per object, its object-space (low, high, radius) or None (no positions);
    ``transforms``: its 4x4 object-to-world matrix. Returns lows (N, 3), highs (N, 3) (the
    box of the transformed corners; an object without positions sits at its origin) and
    length scales (N,): twice the radius times the transform's volume factor."""
    n = len(extents)
    mats = np.array(transforms, np.float64).reshape(n, 4, 4)
    lows, highs, radii = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n)
    empty = np.zeros(n, bool)
    for i, extent in enumerate(extents):
        if extent is None:
            empty[i] = True
        else:
            lows[i], highs[i], radii[i] = extent
    linear, origin = mats[:, :3, :3], mats[:, :3, 3]
    # Most objects are only moved, if at all: their boxes shift, their scales stay. The
    # corners of the others are transformed (a thousand 8 x 3 products took ~1 ms).
    turned = np.flatnonzero((linear != np.eye(3)).any(axis=(1, 2)))
    world_low, world_high = lows + origin, highs + origin
    scale = np.ones(n)
    if len(turned):
        corners = np.where(_CORNER_PICKS, highs[turned, None, :], lows[turned, None, :])
        world = corners @ np.swapaxes(linear[turned], 1, 2) + origin[turned, None, :]
        world_low[turned], world_high[turned] = world.min(axis=1), world.max(axis=1)
        scale[turned] = np.abs(np.linalg.det(linear[turned])) ** (1.0 / 3.0)
    world_low[empty], world_high[empty] = origin[empty], origin[empty]
    return world_low, world_high, 2.0 * radii * scale


#: structures of up to this many positions have missing extents computed together
_BATCHED_EXTENT_ROWS = 4_096
#: the attribute where a structure keeps its object extent (Structure.object_extent)
EXTENT_SLOT = "_extent_cache"


def object_extents(structures: list) -> list:
    """``s.object_extent()`` of each structure (its object-space low, high and radius, or
    None); the missing ones of small position arrays are computed in one numpy pass (the
    first frame after a thousand new small clouds spent ~20 us a cloud on them)."""
    extents: list = [None] * len(structures)
    small = []
    for i, s in enumerate(structures):
        pos = s.object_positions()
        cached = kept(s, EXTENT_SLOT, pos)
        if cached is not None:
            extents[i] = cached[1]
        elif 0 < pos.shape[0] <= _BATCHED_EXTENT_ROWS and pos.ndim == 2:
            small.append((i, s, pos))
        else:
            extents[i] = s.object_extent()
    if len(small) == 1:
        extents[small[0][0]] = small[0][1].object_extent()
    elif small:
        for (i, s, pos), extent in zip(small, extents_together([p for _, _, p in small]),
                                       strict=True):
            extents[i] = keep(s, EXTENT_SLOT, pos, extent)[1]
    return extents


def extents_together(arrays: list[np.ndarray]) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """(low, high, radius) of each (N_i, 3) array, as ``Structure.object_extent`` gives
    them, from segment reductions over all of them."""
    counts = np.array([a.shape[0] for a in arrays])
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    low, high, radius = segment_extents(np.concatenate(arrays, axis=0, dtype=np.float64),
                                        starts, counts)
    return list(zip(low, high, radius.tolist(), strict=True))  # (rows: views)


#: rows of the temporaries segment_extents makes at a time: small arrays reuse freed
#: memory, where whole-size ones would be new pages each call (a page fault per 4 KiB)
SEGMENT_ROWS = 8192


def segment_extents(points: np.ndarray, starts: np.ndarray,
                    counts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per segment of rows (``counts[k]`` rows from ``starts[k]``, none empty; one after
    another, covering the array) of a float64 (N, 3) array: its box (low, high) and the
    largest distance of a row from the box's center."""
    low = np.minimum.reduceat(points, starts, axis=0)
    high = np.maximum.reduceat(points, starts, axis=0)
    center = 0.5 * (low + high)
    ends = starts + counts
    reach2 = np.empty(len(starts))
    k = 0
    while k < len(starts):  # segments k .. j - 1 together, at least one
        j = max(k + 1, int(np.searchsorted(ends, starts[k] + SEGMENT_ROWS, side="right")))
        first = starts[k]
        offset = points[first:ends[j - 1]] - np.repeat(center[k:j], counts[k:j], axis=0)
        reach2[k:j] = np.maximum.reduceat(row_squared_lengths(offset), starts[k:j] - first)
        k = j
    return low, high, np.sqrt(reach2)
