"""Which side of a closed mesh the scene view cannot show, so its triangles can be culled.

Seen from outside, every ray that reaches a back face of a closed, consistently oriented
surface has entered it through a front face first: the back faces are hidden by the depth
test anyway. Culling them spares lavapipe their setup and shading (half the triangles of a
closed mesh). The view is outside when the whole bounding box lies in front of the near
plane (nothing is clipped away to open the surface).
"""

from __future__ import annotations

from concurrent.futures import Future

import numpy as np

from ..core.bounds import box_corners, column_min_max
from ..core.validation import cast_threads
from ..structures.polygons import SUM_CHUNK_TRIANGLES, triangle_volume_sum, triangle_volumes


def is_closed(triangles: np.ndarray) -> bool:
    """Whether ``triangles`` ((T, 3) vertex ids) close a consistently oriented surface:
    every directed edge has its reverse as often as itself (no boundary, no flipped
    triangle; sheets may meet along an edge, which leaves the depth argument intact).

    Tested in linear time: with h(a, b) = -h(b, a), the sum of h over the directed edges is
    zero when they pair up. With h(a, b) = r[a] r[b] (r[b] - r[a]) for pseudo-random 64-bit
    r (exact arithmetic modulo 2^64), edges that do not pair give a nonzero sum but with
    odds of about 2^-63. (An exact sort of the edges took six times as long.)"""
    t = np.asarray(triangles)
    if t.shape[0] == 0:
        return False
    r = vertex_keys(int(t.max()) + 1)
    total = np.uint64(0)
    with np.errstate(over="ignore"):
        # In chunks (see polygons.SUM_CHUNK_TRIANGLES): 4.9 -> 2.9 ms at 327k faces.
        for start in range(0, t.shape[0], SUM_CHUNK_TRIANGLES):
            part = t[start:start + SUM_CHUNK_TRIANGLES]
            r0, r1, r2 = (r[part[:, c]] for c in range(3))
            total += (np.sum(r0 * r1 * (r1 - r0), dtype=np.uint64)
                      + np.sum(r1 * r2 * (r2 - r1), dtype=np.uint64)
                      + np.sum(r2 * r0 * (r0 - r2), dtype=np.uint64))
    return bool(total == 0)


def vertex_keys(n: int) -> np.ndarray:
    """n pseudo-random uint64 keys, SplitMix64's outputs for the seeds 0 .. n-1 (no
    numpy.random: its import is ~20 ms of a first frame that has not loaded it)."""
    z = np.arange(n, dtype=np.uint64)
    with np.errstate(over="ignore"):
        z += np.uint64(0x9E3779B97F4A7C15)
        z ^= z >> np.uint64(30)
        z *= np.uint64(0xBF58476D1CE4E5B9)
        z ^= z >> np.uint64(27)
        z *= np.uint64(0x94D049BB133111EB)
        z ^= z >> np.uint64(31)
    return z


def vertex_pieces(triangles: np.ndarray, n_vertices: int) -> np.ndarray:
    """A label (below ``n_vertices``) for the connected piece of each vertex (depends on
    the topology only: callers keep it while positions change), each piece labeled by its
    smallest vertex id.

    Each round hooks the roots of a triangle's three vertices onto the smallest of them,
    then jumps every vertex to its root; a triangle whose vertices share a root keeps it
    and leaves the rounds (~9 for a sphere). The triangles go in chunks (see
    SUM_CHUNK_TRIANGLES), the ones left packed in place and the jumps into a spare array,
    so the temporaries come back from the allocator instead of being new pages: a fresh
    process's first search of the 327k-face sphere takes 28-41 ms (56-69 with whole-mesh
    temporaries; scipy's breadth-first search, with scipy imported, 40-55)."""
    t = np.asarray(triangles)
    dtype = _label_dtype(n_vertices)
    root = np.arange(n_vertices, dtype=dtype)
    spare = np.empty_like(root)
    corners = [np.ascontiguousarray(t[:, c], dtype) for c in range(3)]
    left = t.shape[0]
    while left:
        kept = 0
        for start in range(0, left, SUM_CHUNK_TRIANGLES):
            stop = min(start + SUM_CHUNK_TRIANGLES, left)
            part = [c[start:stop] for c in corners]
            r0, r1, r2 = (root.take(p) for p in part)
            low = np.minimum(np.minimum(r0, r1), r2)
            split = np.flatnonzero((r0 != low) | (r1 != low) | (r2 != low))
            if split.size == 0:
                continue
            low = low.take(split)
            for r in (r0, r1, r2):
                np.minimum.at(root, r.take(split), low)
            for c, p in zip(corners, part, strict=True):
                c[kept:kept + split.size] = p.take(split)
            kept += split.size
        left = kept
        while left:  # each vertex to its root
            np.take(root, root, out=spare)
            if np.array_equal(spare, root):
                break
            root, spare = spare, root
    return root


def _label_dtype(n_vertices: int) -> type:
    """The integer type of the piece labels of ``n_vertices`` vertices."""
    return np.int32 if n_vertices < 2**31 else np.int64


#: meshes from this many triangles note in the user cache (sciscope/_cache.py), under the
#: digest of their triangles, whether they are one piece: hashing a 327k-face sphere's
#: triangles takes ~3 ms, its search 16-50 (a first frame's share of two busy cores)
CACHED_PIECES_MIN_TRIANGLES = 50_000


def known_vertex_pieces(triangles: np.ndarray, n_vertices: int) -> np.ndarray:
    """:func:`vertex_pieces`, without the search where a run before found the same
    triangles to be one piece (the cache entry holds only that answer, so entries stay
    small: meshes of several pieces are searched each time)."""
    t = np.ascontiguousarray(triangles)
    if t.shape[0] < CACHED_PIECES_MIN_TRIANGLES:
        return vertex_pieces(t, n_vertices)
    from .. import _cache

    found = []

    def search() -> np.ndarray:
        labels = vertex_pieces(t, n_vertices)
        found.append(labels)
        return np.array([labels.size > 0 and not labels.any()], np.int8)  # one piece

    parts = (str(n_vertices), t.dtype.str, str(t.shape), memoryview(t).cast("B"))
    one_piece = _cache.cached_array("pieces", parts, search, np.int8)
    if found:
        return found[0]
    if one_piece.shape == (1,) and one_piece[0] == 1:
        return np.zeros(n_vertices, _label_dtype(n_vertices))
    return vertex_pieces(t, n_vertices)


def vertex_pieces_soon(triangles: np.ndarray, n_vertices: int) -> Future | np.ndarray:
    """:func:`known_vertex_pieces` started on a worker thread (a Future of it), for a
    caller that has other work meanwhile: numpy's gathers run outside the GIL, so on two
    cores the pieces and the triangles' volumes are found side by side. Computed now on
    one core."""
    pool, _ = cast_threads()
    if pool is None:
        return known_vertex_pieces(triangles, n_vertices)
    return pool.submit(known_vertex_pieces, triangles, n_vertices)


def orientation(triangles: np.ndarray, positions: np.ndarray,
                pieces: np.ndarray | Future | None = None,
                volume_terms: np.ndarray | None = None) -> int:
    """+1 when every connected piece of a closed surface is wound counter-clockwise seen
    from outside (positive enclosed volume), -1 when every piece is inside out, 0 when the
    pieces disagree or one encloses (next to) no volume.

    Pieces are judged one by one: with one inside-out piece among others, culling by the
    sign of the total volume would remove the faces of whichever pieces it outweighs.
    ``pieces``: ``vertex_pieces(triangles, len(positions))`` (or a Future of it, taken
    once the triangles' volumes are summed), when the caller has it;
    ``volume_terms``: the per-vertex terms of polygons.vertex_normals_and_volume, when the
    caller has them (a smooth-shaded mesh keeps them with its normals): a sum over
    vertices instead of triangles.
    """
    t = np.asarray(triangles)
    p = np.asarray(positions, np.float32)
    n = p.shape[0]
    if pieces is None:
        pieces = vertex_pieces_soon(t, n)
    if isinstance(pieces, Future) and pieces.done():
        pieces = pieces.result()
    if not isinstance(pieces, Future) and not pieces.any():
        # One piece (every vertex in piece 0): its volume is the whole sum, and no
        # per-triangle array or piece gather is made (a 327k-face sphere moved each
        # frame: 11-13 -> 6 ms a frame).
        volumes = np.array([volume_terms.sum() / 3.0 if volume_terms is not None else
                            triangle_volume_sum(p, t, *cast_threads())])
    else:
        if volume_terms is None:
            volume = triangle_volumes(p, t)  # six times the enclosed volume, per triangle
        piece = pieces.result() if isinstance(pieces, Future) else pieces
        triangle_piece = piece[t[:, 0]]
        if volume_terms is None:
            volumes = np.bincount(triangle_piece, weights=volume, minlength=n)
        else:  # they sum to 18 times each piece's volume
            volumes = np.bincount(piece, weights=volume_terms, minlength=n) / 3.0
        # One entry per piece (an unused vertex is a piece of its own).
        volumes = volumes[np.bincount(triangle_piece, minlength=n) > 0]
    low, high = column_min_max(p)
    tiny = 1e-6 * float(np.prod(high - low))
    signs = np.sign(np.where(np.abs(volumes) <= tiny, 0.0, volumes))
    if signs.size == 0 or np.any(signs == 0) or np.any(signs != signs[0]):
        return 0
    return int(signs[0])


def hidden_side_sign(triangles: np.ndarray, positions: np.ndarray, transform: np.ndarray,
                     closed: bool | None = None, pieces: np.ndarray | Future | None = None,
                     volume_terms: np.ndarray | None = None
                     ) -> tuple[bool, np.ndarray | Future | None, int]:
    """(closed, pieces, sign) of a mesh in one call (whole, for a worker thread): whether
    it is closed, its vertices' pieces, and the side a draw with the 4x4 ``transform`` may
    cull (+1 back, -1 front, 0 none). ``closed`` and ``pieces`` (or a Future of them):
    known answers for the same triangles (they depend on the topology alone);
    ``volume_terms``: as for :func:`orientation`."""
    if closed is None:
        closed = is_closed(triangles)
    if not closed:
        return False, None, 0
    if pieces is None:
        pieces = known_vertex_pieces(triangles, positions.shape[0])
    sign = orientation(triangles, positions, pieces, volume_terms) * \
        int(np.sign(np.linalg.det(transform[:3, :3])))
    return True, pieces, sign


def box_in_front(low: np.ndarray, high: np.ndarray, view: np.ndarray, near: float) -> bool:
    """Whether the world box (low, high) lies wholly in front of the near plane of the view
    matrix ``view`` (view space looks down -z)."""
    z = box_corners(low, high) @ view[2, :3] + view[2, 3]
    return bool(np.all(z < -near * 1.01))
