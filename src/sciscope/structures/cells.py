"""Volume mesh cells: reading tets/hexes/mixed cells and finding the exterior faces.

Cells are stored as polyscope does, an (C, 8) int64 array padded with -1. The number of
valid (leading) indices gives the type: 4 tet, 5 pyramid, 6 prism (wedge), 8 hex. Vertex
orders follow polyscope, which for hexes is VTK's: a ring 0-1-2-3, then the ring 4-5-6-7
above it (4 over 0). Pyramids (base ring 0-3, apex 4) and prisms (triangle 0-1-2, then
3-4-5 over it) follow VTK too, as meshio and pyvista hand them over.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.validation import as_array, as_indices, check_indices
from .polygons import Polygons

PAD = -1
#: local faces of each cell type (by valid-index count), listed outward for a
#: positively oriented cell; -1 pads triangles to 4 entries.
STENCILS: dict[int, np.ndarray] = {
    4: np.array([[0, 2, 1, PAD], [0, 1, 3, PAD], [0, 3, 2, PAD], [1, 2, 3, PAD]]),
    5: np.array([[3, 2, 1, 0], [0, 1, 4, PAD], [1, 2, 4, PAD], [2, 3, 4, PAD],
                 [3, 0, 4, PAD]]),
    6: np.array([[0, 1, 2, PAD], [3, 5, 4, PAD], [0, 3, 4, 1], [1, 4, 5, 2], [2, 5, 3, 0]]),
    8: np.array([[3, 2, 1, 0], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7],
                 [4, 5, 6, 7]]),
}
CELL_TYPES = {4: "tet", 5: "pyramid", 6: "prism", 8: "hex"}


def read_cells(tets: Any, hexes: Any, mixed_cells: Any, n_vertices: int) -> np.ndarray:
    """Validate polyscope's cell arguments -> (C, 8) int64 cells padded with -1."""
    if mixed_cells is not None and (tets is not None or hexes is not None):
        raise ValueError("pass either 'mixed_cells' or 'tets'/'hexes', not both")
    if tets is None and hexes is None and mixed_cells is None:
        raise ValueError("a volume mesh needs cells: pass 'tets', 'hexes' or 'mixed_cells'")
    if mixed_cells is not None:
        cells = _read_mixed(mixed_cells)
        check_indices("mixed_cells", cells[cells >= 0], n_vertices, "vertex")
        return cells
    parts = []
    for arg, value, width in (("tets", tets, 4), ("hexes", hexes, 8)):
        if value is None:
            continue
        arr = as_indices(arg, value, (None, width), n_vertices, "vertex")
        parts.append(np.pad(arr, ((0, 0), (0, 8 - width)), constant_values=PAD))
    return np.ascontiguousarray(np.concatenate(parts))


def _read_mixed(values: Any) -> np.ndarray:
    arr = as_array("mixed_cells", values, (None, (4, 5, 6, 7, 8)), np.int64)
    arr = np.pad(arr, ((0, 0), (0, 8 - arr.shape[1])), constant_values=PAD)
    valid = arr >= 0
    if arr.size and np.any(valid[:, 1:] & ~valid[:, :-1]):
        raise ValueError("'mixed_cells' padding (negative values) must only appear at the "
                         "end of a row")
    arr[~valid] = PAD
    counts = valid.sum(axis=1)
    bad = ~np.isin(counts, list(STENCILS))
    if np.any(bad):
        row = int(np.nonzero(bad)[0][0])
        raise ValueError(f"'mixed_cells' rows need 4 (tet), 5 (pyramid), 6 (prism) or 8 (hex) "
                         f"valid indices; row {row} has {counts[row]}")
    return np.ascontiguousarray(arr)


def cell_sizes(cells: np.ndarray) -> np.ndarray:
    """(C,) number of valid vertices of each cell."""
    return (cells >= 0).sum(axis=1)


def cell_centroids(vertices: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """(C, 3) float32 mean of each cell's vertices."""
    p = np.asarray(vertices, np.float64)
    total = np.zeros((cells.shape[0], 3))
    count = np.zeros(cells.shape[0])
    for k in range(cells.shape[1]):  # slot by slot: numpy is slow on (C, 8, 3) reductions
        column = cells[:, k]
        valid = column >= 0
        if not valid.any():
            break  # padding is trailing: later slots are empty too
        total += p[np.where(valid, column, 0)] * valid[:, None]
        count += valid
    return (total / np.maximum(count, 1)[:, None]).astype(np.float32)


def all_faces(cells: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every face of every cell: (N, 4) vertex ids (-1 pads triangles) and its cell id."""
    sizes = cell_sizes(cells)
    # 32-bit ids where they fit: half the memory to touch (a tet mesh's faces are 1.1M rows,
    # and new memory costs a page fault per 4 KiB on first touch)
    dtype = np.int32 if cells.size == 0 or int(cells.max()) < 2**31 else np.int64
    faces, owners = [], []
    for size, stencil in STENCILS.items():
        ids = np.nonzero(sizes == size)[0]
        if ids.size == 0:
            continue
        of_type = cells[ids]
        # (n, k, 4) gathered column by column, as (n, 4) blocks per local face; every
        # entry is written once (padding included)
        local = np.empty((ids.size, stencil.shape[0], 4), dtype)
        for f, row in enumerate(stencil):
            for slot, corner in enumerate(row):
                local[:, f, slot] = of_type[:, corner] if corner >= 0 else PAD
        faces.append(local.reshape(-1, 4))
        owners.append(np.repeat(ids, stencil.shape[0]))
    if not faces:
        return np.zeros((0, 4), dtype), np.zeros(0, np.int64)
    if len(faces) == 1:  # one cell type: already grouped by cell, in stencil order
        return faces[0], owners[0]
    face, owner = np.concatenate(faces), np.concatenate(owners)
    order = np.argsort(owner, kind="stable")  # faces grouped by cell, in stencil order
    return face[order], owner[order]


def exterior_faces(vertices: np.ndarray, cells: np.ndarray) -> tuple[Polygons, np.ndarray]:
    """The faces used by exactly one cell, oriented away from their cell's centroid.

    Returns the faces as polygons (triangles and quads) and the (F,) uint32 cell of each.
    Orientation is checked geometrically, so inverted input cells still face outward.
    """
    found = _tet_faces_used_once(cells)
    if found is not None:
        face, owner = found
    else:
        face, owner = all_faces(cells)
        if face.shape[0]:
            once = _used_once(face)
            face, owner = face[once], owner[once]
    face = _orient_outward(vertices, cells, face, owner)
    valid = face >= 0
    degrees = valid.sum(axis=1)
    face_start = np.zeros(face.shape[0] + 1, np.int64)
    np.cumsum(degrees, out=face_start[1:])
    poly = Polygons(face[valid].astype(np.uint32), face_start)
    return poly, owner.astype(np.uint32)


#: vertex-id bits a packed face key holds per corner (three corners in 63 bits)
_TET_KEY_BITS = 21


def _tet_faces_used_once(cells: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """For a mesh of tets only: the faces used once and their cells, as ``all_faces`` then
    ``_used_once`` give them (same rows, same order); None for other meshes.

    Each tet's four ids are sorted once; the faces of a sorted tet (a < b < c < d) are
    then the sorted triples abc, abd, acd, bcd, packed into keys without building the
    (4C, 4) face array. Only the few faces found once go back to their stencil rows. A
    280k-tet mesh: about a third of the memory to touch, which its first frame pays in
    page faults."""
    if cells.shape[0] == 0 or cells.shape[1] < 4 or not bool((cells[:, 3] >= 0).all()) or \
            (cells.shape[1] > 4 and bool((cells[:, 4] >= 0).any())):
        return None
    tets = cells[:, :4]
    largest = int(tets.max())
    bits = max(largest.bit_length(), 1)
    if bits > _TET_KEY_BITS:
        return None
    n = tets.shape[0]
    rows, _ = _sorted_columns([tets[:, k].copy() for k in range(4)])
    keys = np.empty(4 * n, np.int64)
    # key block f leaves out sorted corner 3 - f
    for f, kept in enumerate(((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3))):
        block = keys[f * n:(f + 1) * n]
        block[:] = rows[kept[0]]
        for k in kept[1:]:
            block <<= bits
            block |= rows[k]
    order = np.argsort(keys, kind="stable")
    ordered = np.take(keys, order)
    picked = order[~_repeated(ordered[1:] == ordered[:-1])]
    cell, left_out = picked % n, 3 - picked // n
    sorted_ids = np.stack([row[cell] for row in rows], axis=1)
    missing = sorted_ids[np.arange(cell.size), left_out]
    # the stencil face opposite local corner k is face 3 - k (STENCILS[4])
    stencil_face = 3 - np.argmax(tets[cell] == missing[:, None], axis=1)
    regroup = np.argsort(cell * 4 + stencil_face, kind="stable")
    cell, stencil_face = cell[regroup], stencil_face[regroup]
    corners = STENCILS[4][stencil_face, :3]
    dtype = np.int32 if largest < 2**31 else np.int64
    face = np.full((cell.size, 4), PAD, dtype)
    face[:, :3] = np.take_along_axis(tets[cell], corners, axis=1)
    return face, cell.astype(np.int64)


def _used_once(face: np.ndarray) -> np.ndarray:
    """(N,) whether each face's vertex set (4 ids, -1 padding) occurs in no other row.

    Each row's ids are sorted by a sorting network and packed into one 64-bit key where
    they fit (else two, sorted with lexsort); a stable sort profits from the runs that
    neighbouring cells' faces leave in the keys. The work stays in a few arrays made once:
    new big arrays cost their page faults on first touch. A tet mesh's 1.1M faces: 83 ->
    25 ms."""
    width = 4 if bool((face[:, 3] >= 0).any()) else 3  # all triangles: the pad is known
    cols = face[:, :width].T.astype(np.int64, order="C")
    cols += 1  # padding -> 0
    rows, spare = _sorted_columns(list(cols))
    bits = int(rows[-1].max()).bit_length()
    if width * bits <= 64:
        key = rows[0].view(np.uint64)
        for row in rows[1:]:
            key <<= np.uint64(bits)
            key |= row.view(np.uint64)
        order = np.argsort(key, kind="stable")
        key = np.take(key, order, out=spare.view(np.uint64))
        same = key[1:] == key[:-1]
    else:
        hi = (rows[0] << 32) | rows[1]
        lo = (rows[2] << 32) | rows[3] if width == 4 else rows[2]
        order = np.lexsort((lo, hi))
        hi, lo = hi[order], lo[order]
        same = (hi[1:] == hi[:-1]) & (lo[1:] == lo[:-1])
    once = np.empty(face.shape[0], bool)
    once[order] = ~_repeated(same)
    return once


#: compare-exchange pairs that sort three or four columns
_SORTING_NETWORKS = {3: ((0, 1), (1, 2), (0, 1)), 4: ((0, 1), (2, 3), (0, 2), (1, 3), (1, 2))}


def _sorted_columns(rows: list[np.ndarray]) -> tuple[list[np.ndarray], np.ndarray]:
    """The columns ``rows`` (three or four, one entry per row of a table, their memory
    reused) with each row's entries sorted ascending across them, and the spare column
    of scratch memory left over."""
    spare = np.empty_like(rows[0])
    for i, j in _SORTING_NETWORKS[len(rows)]:
        np.minimum(rows[i], rows[j], out=spare)
        np.maximum(rows[i], rows[j], out=rows[j])
        rows[i], spare = spare, rows[i]
    return rows, spare


def _repeated(same: np.ndarray) -> np.ndarray:
    """Whether each entry of a sorted array equals a neighbour, from ``same`` (entry i + 1
    equals entry i)."""
    repeated = np.zeros(same.shape[0] + 1, bool)
    repeated[1:] |= same
    repeated[:-1] |= same
    return repeated


def _orient_outward(vertices: np.ndarray, cells: np.ndarray, face: np.ndarray,
                    owner: np.ndarray) -> np.ndarray:
    if face.shape[0] == 0:
        return face
    p = vertices.astype(np.float64)
    quad = face[:, 3] >= 0
    a, b, c = p[face[:, 0]], p[face[:, 1]], p[face[:, 2]]
    d = p[np.where(quad, face[:, 3], face[:, 0])]
    # Triangles: (b - a) x (c - a); quads: the cross product of the diagonals.
    normal = np.where(quad[:, None], np.cross(c - a, d - b), np.cross(b - a, c - a))
    n_corner = np.where(quad, 4, 3)[:, None]
    center = (a + b + c + np.where(quad[:, None], d, 0.0)) / n_corner
    out = center - cell_centroids(vertices, cells[owner]).astype(np.float64)  # owners only
    flip = (normal * out).sum(axis=1) < 0
    face = face.copy()
    tri_rows = flip & ~quad
    quad_rows = flip & quad
    face[tri_rows, :3] = face[tri_rows][:, [0, 2, 1]]
    face[quad_rows] = face[quad_rows][:, [0, 3, 2, 1]]
    return face
