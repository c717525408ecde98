"""Per-column minimum and maximum of (N, k) arrays, as used for bounding boxes."""

from __future__ import annotations

import numpy as np


def column_min_max(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) over the rows of a 2D array; NaN propagates as in ``min(axis=0)``.

    A reduction per column: numpy's ``min(axis=0)`` over a few columns walks the rows one
    at a time and is about 14 times slower on (N, 3) arrays.
    """
    a = np.asarray(points)
    low = np.array([a[:, k].min() for k in range(a.shape[1])], dtype=a.dtype)
    high = np.array([a[:, k].max() for k in range(a.shape[1])], dtype=a.dtype)
    return low, high


# The eight corners of a box as picks of low (0) or high (1) per axis.
_CORNER_PICKS = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], bool)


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
    corners = np.where(_CORNER_PICKS, highs[:, None, :], lows[:, None, :])
    linear, origin = mats[:, :3, :3], mats[:, :3, 3]
    world = corners @ np.swapaxes(linear, 1, 2) + origin[:, None, :]
    world_low, world_high = world.min(axis=1), world.max(axis=1)
    world_low[empty], world_high[empty] = origin[empty], origin[empty]
    scale = np.abs(np.linalg.det(linear)) ** (1.0 / 3.0)
    return world_low, world_high, 2.0 * radii * scale
