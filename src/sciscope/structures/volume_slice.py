"""Volume mesh faces left after slice planes cull whole cells (numpy only).

With ``cull_whole_elements`` on (a volume mesh's default, as in polyscope), a cell that
lies entirely on the cut side of some plane is hidden and a cell crossing a plane is
drawn whole; the drawn faces are the boundary of the kept cells, so the cut shows the
cells' faces inside the volume. Recomputed on the CPU when a plane's pose changes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cells import STENCILS, cell_sizes, exterior_faces
from .polygons import IdentityTriangulation, Polygons, Triangulation, triangulate


@dataclass
class CellTopology:
    """The drawn faces of a set of kept cells."""

    polygons: Polygons
    face_cell: np.ndarray  # (F,) uint32 cell of each face
    triangulation: Triangulation | IdentityTriangulation

    @property
    def triangle_vertices(self) -> np.ndarray:
        return self.polygons.corner_vertex[self.triangulation.corners]

    @property
    def triangle_cells(self) -> np.ndarray:
        return self.face_cell[self.triangulation.face]


def kept_cells(world_vertices: np.ndarray, cells: np.ndarray,
               planes: list[tuple[np.ndarray, float]]) -> np.ndarray:
    """(C,) bool: cells with at least one vertex on the kept side of every plane.

    ``planes`` are (unit normal, offset) pairs; a point p is cut when dot(n, p) < offset.
    """
    keep = np.ones(cells.shape[0], bool)
    valid = cells >= 0
    idx = np.where(valid, cells, 0)
    for normal, offset in planes:
        vert_kept = world_vertices @ np.asarray(normal, np.float64) >= offset
        keep &= (vert_kept[idx] & valid).any(axis=1)
    return keep


def cell_topology(vertices: np.ndarray, cells: np.ndarray, keep: np.ndarray) -> CellTopology:
    """Boundary faces of the kept cells, oriented outward, each with its (global) cell."""
    ids = np.nonzero(keep)[0].astype(np.uint32)
    poly, owner = exterior_faces(vertices, cells[ids])
    face_cell = ids[owner] if ids.size else owner
    return CellTopology(poly, face_cell.astype(np.uint32), triangulate(poly))


def _cell_edges(size: int) -> np.ndarray:
    """(k, 2) local vertex pairs of the edges of a cell with ``size`` vertices."""
    pairs = set()
    for face in STENCILS[size]:
        f = [int(v) for v in face if v >= 0]
        for a, b in zip(f, f[1:] + f[:1], strict=True):
            pairs.add((min(a, b), max(a, b)))
    return np.array(sorted(pairs), np.int64)


@dataclass
class SlicePolygons:
    """Triangles where planes cut cells ('inspect'): new points interpolated on cell edges.

    ``points`` (P, 3) world positions; point i lies on the edge ``edge[i]`` (two vertex ids)
    at ``weight[i]`` of the way from its first to its second vertex; ``normal`` (P, 3) the
    normal of the plane it lies on; ``triangles`` (T, 3) point ids; ``triangle_cell`` (T,)
    the cell each triangle cuts.
    """

    points: np.ndarray
    normal: np.ndarray
    edge: np.ndarray
    weight: np.ndarray
    triangles: np.ndarray
    triangle_cell: np.ndarray

    def interpolate(self, values: np.ndarray) -> np.ndarray:
        """Per-vertex values (V, ...) at the slice points."""
        w = self.weight.reshape((-1,) + (1,) * (values.ndim - 1)).astype(np.float64)
        a, b = values[self.edge[:, 0]], values[self.edge[:, 1]]
        return ((1.0 - w) * a + w * b).astype(values.dtype)


def slice_polygons(world_vertices: np.ndarray, cells: np.ndarray,
                   planes: list[tuple[np.ndarray, float]]) -> SlicePolygons:
    """The convex polygons where each plane cuts each cell, fan-triangulated."""
    sizes = cell_sizes(cells)
    pts, normals, edges, weights, tris, tri_cell = [], [], [], [], [], []
    base = 0
    for normal, offset in planes:
        normal = np.asarray(normal, np.float64)
        s = world_vertices @ normal - offset
        helper = np.array([0.0, 1.0, 0.0]) if abs(normal[1]) < 0.9 else np.array([0, 0, 1.0])
        ax_u = np.cross(helper, normal)
        ax_u /= np.linalg.norm(ax_u)
        ax_v = np.cross(normal, ax_u)
        for size in STENCILS:
            ids = np.nonzero(sizes == size)[0]
            if ids.size == 0:
                continue
            cv = cells[ids, :size]
            neg = s[cv] < 0
            crossing = neg.any(axis=1) & ~neg.all(axis=1)
            ids, cv = ids[crossing], cv[crossing]
            if ids.size == 0:
                continue
            le = _cell_edges(size)
            va, vb = cv[:, le[:, 0]], cv[:, le[:, 1]]  # (n, k)
            sa, sb = s[va], s[vb]
            cut = (sa < 0) != (sb < 0)
            t = np.where(cut, sa / np.where(cut, sa - sb, 1.0), 0.0)
            p = world_vertices[va] + t[..., None] * (world_vertices[vb] - world_vertices[va])
            count = cut.sum(axis=1)
            center = (p * cut[..., None]).sum(axis=1) / count[:, None]
            d = p - center[:, None, :]
            angle = np.arctan2(d @ ax_v, d @ ax_u)
            order = np.argsort(np.where(cut, angle, np.inf), axis=1)  # cut points first
            rows = np.arange(ids.size)[:, None]
            va, vb, t, p = va[rows, order], vb[rows, order], t[rows, order], p[rows, order]
            keep = np.arange(le.shape[0])[None, :] < count[:, None]
            # Point ids of each cell's ordered polygon, then its fan (0, j, j + 1).
            pid = np.full(keep.shape, -1, np.int64)
            pid[keep] = base + np.arange(int(keep.sum()))
            base += int(keep.sum())
            pts.append(p[keep])
            edges.append(np.stack([va[keep], vb[keep]], axis=1))
            weights.append(t[keep])
            normals.append(np.tile(normal, (int(keep.sum()), 1)))
            for j in range(1, le.shape[0] - 1):
                has = count > j + 1
                if not has.any():
                    break
                # Wound to face -normal: the polygon is the kept cells' outside, seen
                # from the cut-away side.
                tris.append(np.stack([pid[has, 0], pid[has, j + 1], pid[has, j]], axis=1))
                tri_cell.append(ids[has])
    if not pts:
        return SlicePolygons(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 2), np.int64),
                             np.zeros(0),
                             np.zeros((0, 3), np.int64), np.zeros(0, np.int64))
    return SlicePolygons(np.concatenate(pts), np.concatenate(normals), np.concatenate(edges),
                         np.concatenate(weights),
                         np.concatenate(tris) if tris else np.zeros((0, 3), np.int64),
                         np.concatenate(tri_cell) if tri_cell else np.zeros(0, np.int64))
