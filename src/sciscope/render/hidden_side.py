"""Which side of a closed mesh the scene view cannot show, so its triangles can be culled.

Seen from outside, every ray that reaches a back face of a closed, consistently oriented
surface has entered it through a front face first: the back faces are hidden by the depth
test anyway. Culling them spares lavapipe their setup and shading (half the triangles of a
closed mesh). The view is outside when the whole bounding box lies in front of the near
plane (nothing is clipped away to open the surface).
"""

from __future__ import annotations

import numpy as np


def is_closed(triangles: np.ndarray) -> bool:
    """Whether ``triangles`` ((T, 3) vertex ids) close a consistently oriented surface:
    every directed edge appears once and its reverse once (no boundary, no non-manifold
    edge, no flipped triangle)."""
    t = np.asarray(triangles)
    if t.shape[0] == 0:
        return False
    n = int(t.max()) + 1
    if not _directed_edges_may_pair(t, n):
        return False
    t = t.astype(np.intp)
    a, b = t.reshape(-1), t[:, [1, 2, 0]].reshape(-1)
    # Undirected edge key, doubled, plus 1 where it runs upward: sorted, a closed oriented
    # surface gives exact pairs (2u, 2u + 1), one per edge (one sort instead of two).
    key = (np.minimum(a, b) * n + np.maximum(a, b)) * 2 + (a < b)
    key.sort()
    even, odd = key[0::2], key[1::2]
    return bool(key.size % 2 == 0 and np.all(odd == even + 1) and np.all(even % 2 == 0)
                and np.all(even[1:] > odd[:-1]))


def _directed_edges_may_pair(triangles: np.ndarray, n: int) -> bool:
    """A linear-time rejection before the sort: when every directed edge (a, b) has its
    reverse, the sum over edges of h(a, b) with h(a, b) = -h(b, a) is zero. With
    h(a, b) = r[a] r[b] (r[b] - r[a]) for random 64-bit r (exact arithmetic modulo 2^64), a
    surface with a boundary or a flipped triangle gives a nonzero sum but with odds ~2^-64."""
    r = np.random.default_rng(0x51C5C09E).integers(0, 2**63, size=n, dtype=np.uint64)
    r0, r1, r2 = r[triangles[:, 0]], r[triangles[:, 1]], r[triangles[:, 2]]
    with np.errstate(over="ignore"):
        total = (np.sum(r0 * r1 * (r1 - r0), dtype=np.uint64)
                 + np.sum(r1 * r2 * (r2 - r1), dtype=np.uint64)
                 + np.sum(r2 * r0 * (r0 - r2), dtype=np.uint64))
    return bool(total == 0)


def orientation(triangles: np.ndarray, positions: np.ndarray) -> int:
    """+1 when a closed surface is wound counter-clockwise seen from outside (positive
    enclosed volume), -1 when it is inside out, 0 for (next to) no volume."""
    t = np.asarray(triangles).astype(np.intp)
    p = np.asarray(positions, np.float32)
    x, y, z = (np.ascontiguousarray(p[:, k]) for k in range(3))
    i, j, k = t[:, 0], t[:, 1], t[:, 2]
    x0, y0, z0 = x[i], y[i], z[i]
    ax, ay, az = x[j] - x0, y[j] - y0, z[j] - z0
    bx, by, bz = x[k] - x0, y[k] - y0, z[k] - z0
    # Six times the enclosed volume: sum of p0 . ((p1 - p0) x (p2 - p0)).
    volume = float(np.dot(x0, ay * bz - az * by) + np.dot(y0, az * bx - ax * bz)
                   + np.dot(z0, ax * by - ay * bx))
    extent = float(np.prod(p.max(axis=0) - p.min(axis=0)))
    return 0 if abs(volume) <= 1e-6 * extent else int(np.sign(volume))


def box_in_front(low: np.ndarray, high: np.ndarray, view: np.ndarray, near: float) -> bool:
    """Whether the world box (low, high) lies wholly in front of the near plane of the view
    matrix ``view`` (view space looks down -z)."""
    corners = np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1])
                        for z in (low[2], high[2])])
    z = corners @ view[2, :3] + view[2, 3]
    return bool(np.all(z < -near * 1.01))
