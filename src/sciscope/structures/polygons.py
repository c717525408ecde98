"""Polygon bookkeeping for surface meshes: corners, fan triangulation, edges, halfedges."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .._threads import run_bands
from ..core.validation import as_array

NO_EDGE = np.uint32(0xFFFFFFFF)


@dataclass(frozen=True, eq=False, repr=False)  # (holds arrays: compared by identity)
class Polygons:
    """Faces in compressed form: ``corner_vertex[face_start[f]:face_start[f+1]]``.

    Faces that all have one degree (``uniform_degree``) keep no ``starts``: their
    ``face_start`` is made on first use (8 bytes a face that drawing never reads)."""

    corner_vertex: np.ndarray  # (C,) uint32, the vertex of each corner
    starts: np.ndarray | None = None  # (F+1,) int64, or None with a uniform degree
    #: the degree of every face where all have the same one and it is known (else 0)
    uniform_degree: int = 0

    def __post_init__(self) -> None:
        if self.starts is None and self.uniform_degree <= 0:
            raise ValueError("Polygons need their face starts or a uniform degree")

    @functools.cached_property
    def face_start(self) -> np.ndarray:
        """(F+1,) int64: face f's corners are ``face_start[f]:face_start[f+1]``."""
        if self.starts is not None:
            return self.starts
        return np.arange(0, self.n_corners + 1, self.uniform_degree, dtype=np.int64)

    @property
    def n_faces(self) -> int:
        if self.starts is None:
            return self.n_corners // self.uniform_degree
        return self.starts.shape[0] - 1

    @property
    def n_corners(self) -> int:
        return self.corner_vertex.shape[0]

    def degrees(self) -> np.ndarray:
        if self.starts is None:
            return np.full(self.n_faces, self.uniform_degree, np.int64)
        return np.diff(self.starts)


def read_faces(faces: Any, n_vertices: int) -> Polygons:
    """Accept an (F, k) array (padded with -1 for smaller polygons) or a list of lists."""
    if isinstance(faces, np.ndarray) or _is_rectangular(faces):
        arr = as_array("faces", faces, (None, None), np.int64)
        if arr.shape[0] and arr.shape[1] < 3:
            raise ValueError(f"'faces' rows must have at least 3 vertices, got {arr.shape[1]}")
        low = arr.min() if arr.size else -1
        if low >= 0:
            # No padding: every face has all the row's corners, no masks needed (5M
            # triangles: 122 -> ~30 ms).
            _check_vertex_range(arr, n_vertices, low)
            return Polygons(arr.reshape(-1).astype(np.uint32), uniform_degree=int(arr.shape[1]))
        if arr.size and np.any(arr < -1):
            raise ValueError("'faces' indices must be >= 0 (-1 pads rows of smaller polygons)")
        valid = arr >= 0
        if arr.size and not np.all(valid[:, :3]):
            raise ValueError("'faces' rows must start with 3 valid indices (-1 pads the end)")
        if arr.size and np.any(valid[:, 1:] & ~valid[:, :-1]):
            raise ValueError("'faces' padding (-1) must only appear at the end of a row")
        degrees = valid.sum(axis=1)
        corner_vertex = arr[valid]
    else:
        if not hasattr(faces, "__len__"):
            raise TypeError(
                f"'faces' must be an array or a list of lists, got {type(faces).__name__}"
            )
        rows = []
        for i, row in enumerate(faces):
            r = as_array(f"faces[{i}]", row, (None,), np.int64)
            if r.shape[0] < 3:
                raise ValueError(f"'faces[{i}]' must have at least 3 vertices, got {r.shape[0]}")
            rows.append(r)
        degrees = np.array([len(r) for r in rows], dtype=np.int64)
        corner_vertex = np.concatenate(rows) if rows else np.zeros(0, np.int64)
    if corner_vertex.size:
        _check_vertex_range(corner_vertex, n_vertices, corner_vertex.min())
    face_start = np.zeros(degrees.shape[0] + 1, np.int64)
    np.cumsum(degrees, out=face_start[1:])
    return Polygons(corner_vertex.astype(np.uint32), face_start)


def _check_vertex_range(indices: np.ndarray, n_vertices: int, low) -> None:
    """ValueError unless every index (``low`` the smallest) lies in [0, n_vertices)."""
    high = indices.max()
    if low < 0 or high >= n_vertices:
        raise ValueError(
            f"'faces' holds vertex indices outside [0, {n_vertices}): min {low}, max {high}"
        )


def _is_rectangular(faces: Any) -> bool:
    try:
        lengths = {len(row) for row in faces}
    except TypeError:
        return False
    return len(lengths) <= 1


@dataclass(frozen=True, eq=False, repr=False)
class Triangulation:
    """Fan triangulation of polygons, keeping the map back to faces, corners and edges."""

    corners: np.ndarray  # (T, 3) uint32 corner ids
    face: np.ndarray  # (T,) uint32 polygon id
    halfedge: np.ndarray  # (T, 3) uint32 halfedge of sides (0,1),(1,2),(2,0); NO_EDGE if interior
    identity: ClassVar[bool] = False  # (see IdentityTriangulation)

    @property
    def n_triangles(self) -> int:
        return self.corners.shape[0]


class IdentityTriangulation:
    """The triangulation of polygons that are all triangles: triangle t is face t, its
    corners 3t, 3t + 1, 3t + 2 and its sides halfedges 3t .. 3t + 2. Its arrays (12 bytes
    a triangle each, read-only) are made on first use: drawing the faces by their vertex
    ids needs none of them, picking and wireframes do."""

    identity = True

    def __init__(self, n_triangles: int):
        self.n_triangles = n_triangles

    @functools.cached_property
    def corners(self) -> np.ndarray:
        ids = np.arange(3 * self.n_triangles, dtype=np.uint32).reshape(-1, 3)
        ids.setflags(write=False)
        return ids

    @functools.cached_property
    def face(self) -> np.ndarray:
        ids = np.arange(self.n_triangles, dtype=np.uint32)
        ids.setflags(write=False)
        return ids

    @property
    def halfedge(self) -> np.ndarray:
        return self.corners  # halfedge h starts at corner h


def triangulate(poly: Polygons) -> Triangulation | IdentityTriangulation:
    """Fan-triangulate every polygon: (c0, ci, ci+1) for i = 1 .. d-2."""
    if poly.uniform_degree == 3:
        return IdentityTriangulation(poly.n_faces)
    deg = poly.degrees()
    if poly.n_faces and deg.min() == 3 and deg.max() == 3:
        return IdentityTriangulation(poly.n_faces)
    n_tri_per_face = deg - 2
    n_tri = int(n_tri_per_face.sum())
    face = np.repeat(np.arange(poly.n_faces, dtype=np.int64), n_tri_per_face)
    first_tri = np.zeros(poly.n_faces, np.int64)
    if poly.n_faces > 1:
        np.cumsum(n_tri_per_face[:-1], out=first_tri[1:])
    local = np.arange(n_tri, dtype=np.int64) - first_tri[face] + 1  # i in 1..d-2
    base = poly.face_start[face]
    c0, c1, c2 = base, base + local, base + local + 1
    corners = np.stack([c0, c1, c2], axis=1)
    d = deg[face]
    # Halfedge h starts at corner h and goes to the next corner of its face.
    he = np.full((n_tri, 3), NO_EDGE, np.uint32)
    first_side = local == 1
    he[first_side, 0] = c0[first_side]
    he[:, 1] = c1
    last_side = local + 1 == d - 1
    he[last_side, 2] = c2[last_side]
    return Triangulation(corners.astype(np.uint32), face.astype(np.uint32), he)


def triangle_side_edges(tri: Triangulation | IdentityTriangulation,
                        edge_of_halfedge: np.ndarray) -> np.ndarray:
    """(T, 3) uint32 edge id of each triangle side; NO_EDGE for interior diagonals."""
    edge = np.full(tri.halfedge.shape, NO_EDGE, np.uint32)
    real = tri.halfedge != NO_EDGE
    edge[real] = edge_of_halfedge[tri.halfedge[real]]
    return edge


def halfedges(poly: Polygons) -> tuple[np.ndarray, np.ndarray]:
    """(tail, tip) vertex of each halfedge; halfedge h leaves corner h."""
    c = np.arange(poly.n_corners, dtype=np.int64)
    face_of_corner = np.repeat(np.arange(poly.n_faces), poly.degrees())
    start, end = poly.face_start[face_of_corner], poly.face_start[face_of_corner + 1]
    nxt = np.where(c + 1 == end, start, c + 1)
    return poly.corner_vertex, poly.corner_vertex[nxt]


def edges_from_halfedges(tail: np.ndarray, tip: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unique undirected edges in order of first appearance, and each halfedge's edge id."""
    if tail.size == 0:
        return np.zeros((0, 2), np.uint32), np.zeros(0, np.uint32)
    lo = np.minimum(tail, tip).astype(np.uint64)
    hi = np.maximum(tail, tip).astype(np.uint64)
    key = (lo << np.uint64(32)) | hi
    uniq, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    edge_of_halfedge = rank[inverse].astype(np.uint32)
    ekey = uniq[order]
    edges = np.stack([ekey >> np.uint64(32), ekey & np.uint64(0xFFFFFFFF)], axis=1)
    return edges.astype(np.uint32), edge_of_halfedge


def triangle_cross(positions: np.ndarray, triangles: np.ndarray) -> tuple:
    """Per triangle, in float32 coordinate columns: the corner ids ``(i, j, k)``, the first
    corner ``(x0, y0, z0)`` and ``(p1 - p0) x (p2 - p0)`` (twice the area-weighted normal).

    Columns, not (T, 3) rows: numpy is several times slower on the short rows."""
    return _cross_of_columns(coordinate_columns(positions), triangles)


def coordinate_columns(positions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The x, y and z columns of (V, 3) positions as contiguous float32 arrays."""
    p = np.asarray(positions, dtype=np.float32)
    return tuple(np.ascontiguousarray(p[:, c]) for c in range(3))


#: triangles a chunk of a whole-mesh sum holds (:func:`triangle_volumes`,
#: hidden_side.is_closed): its temporaries (~100 KiB each) are reused from the allocator's
#: free lists, where whole-mesh ones are new memory that costs a page fault per 4 KiB on
#: first touch (a 327k-face sphere's volumes: 6.9 -> 2.7 ms)
SUM_CHUNK_TRIANGLES = 32768


def triangle_volumes(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Per triangle, six times the signed volume of the tetrahedron it spans with the
    origin, ``p0 . ((p1 - p0) x (p2 - p0))``: float32 products summed in float64."""
    columns = coordinate_columns(positions)
    t = np.asarray(triangles)
    out = np.empty(t.shape[0])
    for start in range(0, t.shape[0], SUM_CHUNK_TRIANGLES):
        part = slice(start, start + SUM_CHUNK_TRIANGLES)
        _chunk_volumes(columns, t[part], out[part])
    return out


def _chunk_volumes(columns: tuple, triangles: np.ndarray, out: np.ndarray) -> np.ndarray:
    """:func:`triangle_volumes` of some triangles into the float64 ``out``."""
    _, (x0, y0, z0), (cx, cy, cz) = _cross_of_columns(columns, triangles)
    np.multiply(x0, cx, out=out)
    out += y0 * cy
    out += z0 * cz
    return out


def triangle_volume_sum(positions: np.ndarray, triangles: np.ndarray,
                        pool=None, workers: int = 1) -> float:
    """The sum of :func:`triangle_volumes` (six times the volume a closed surface
    encloses), without the per-triangle array: chunks summed in bands, on ``pool``'s
    threads where given (numpy's arithmetic releases the interpreter lock: 327k
    triangles 6.8 -> 5.1 ms on two cores)."""
    columns = coordinate_columns(positions)
    t = np.asarray(triangles)
    n = t.shape[0]

    def band(rows: slice) -> float:
        total = 0.0
        for start in range(rows.start, min(rows.stop, n), SUM_CHUNK_TRIANGLES):
            part = t[start:min(start + SUM_CHUNK_TRIANGLES, rows.stop, n)]
            total += float(_chunk_volumes(columns, part, np.empty(part.shape[0])).sum())
        return total

    return sum(run_bands(pool, workers, n, band))


def _cross_of_columns(columns: tuple, triangles: np.ndarray) -> tuple:
    """:func:`triangle_cross` from :func:`coordinate_columns`."""
    x, y, z = columns
    t = np.asarray(triangles).astype(np.intp, copy=False)
    i, j, k = (np.ascontiguousarray(t[:, c]) for c in range(3))
    # take: faster gathers than fancy indexing (327k triangles: 5.1-6.2 -> 4.4 ms)
    x0, y0, z0 = x.take(i), y.take(i), z.take(i)
    ax, ay, az = x.take(j) - x0, y.take(j) - y0, z.take(j) - z0
    bx, by, bz = x.take(k) - x0, y.take(k) - y0, z.take(k) - z0
    return (i, j, k), (x0, y0, z0), (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)


def vertex_normals(positions: np.ndarray, tri_vertices: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals, (V, 3) float32 (zero-area neighborhoods get +z).

    Face normals in float32 (the precision of the drawn positions), sums in float64.
    """
    return vertex_normals_and_volume(positions, tri_vertices)[0]


def vertex_normals_and_volume(positions: np.ndarray,
                              tri_vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`vertex_normals`, and per vertex ``p . n`` with ``n`` the sum of its triangles'
    doubled area normals (float64). Each triangle's ``(p1 - p0) x (p2 - p0)`` is
    perpendicular to its sides, so its three corners give the same product: summed over a
    closed surface, these terms are 18 times the volume it encloses."""
    (i, j, k), _, face_normal = triangle_cross(positions, tri_vertices)
    nv = np.shape(positions)[0]
    n = []
    # One scatter per corner, not one over the concatenated corners: no 3T-long copies of
    # ids and weights (new memory is dear: a first touch costs a page fault per 4 KiB).
    for c in face_normal:
        acc = np.bincount(i, weights=c, minlength=nv)
        acc += np.bincount(j, weights=c, minlength=nv)
        acc += np.bincount(k, weights=c, minlength=nv)
        n.append(acc)
    p = np.asarray(positions)
    volume = n[0] * p[:, 0] + n[1] * p[:, 1] + n[2] * p[:, 2]
    length = np.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
    ok = length > 0
    inv = np.where(ok, 1.0 / np.where(ok, length, 1.0), 0.0)
    out = np.empty((nv, 3), np.float32)
    out[:, 0] = n[0] * inv
    out[:, 1] = n[1] * inv
    out[:, 2] = np.where(ok, n[2] * inv, 1.0)
    return out, volume
