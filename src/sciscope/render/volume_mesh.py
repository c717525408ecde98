"""Volume mesh renderer: the exterior faces, drawn by the surface mesh renderer and shader.

Only the topology differs: the triangles come from the exterior faces, and each one's
"face" id is the cell it belongs to, so cell quantities read their values per face
through the shader's face path (no per-face copies of cell values). Vertex quantities
index the volume's own vertices.

Slice planes: with ``cull_whole_elements`` on (the default), cells entirely on a plane's
cut side are hidden and the boundary faces of the kept cells are drawn (recomputed on the
CPU when a plane moves, structures/volume_slice.py); the shader's per-pixel cut is then
switched off through the ignore mask. With it off, the exterior faces are cut per pixel
and each plane's cut through the cells is drawn too ('inspect'): the slice polygons'
points are appended to the vertices (and vertex quantity values interpolated there), their
triangles carry their cell, so vertex and cell quantities color the cut.
"""

from __future__ import annotations

import numpy as np

from ..core.blas import affine
from ..structures.polygons import NO_EDGE
from ..structures.volume_mesh import VolumeMesh
from ..structures.volume_slice import cell_topology, kept_cells, slice_polygons
from .pick import VERTEX_PICK_RADIUS, unpack_unorm16x2
from .renderer import register_renderer
from .resources import write_storage
from .surface_mesh import LOCATION_CODES, SurfaceMeshRenderer

# Cell values are looked up with b_tri_face, which holds cell ids for volume meshes.
LOCATION_CODES.setdefault("cells", LOCATION_CODES["faces"])

ALL_PLANES_IGNORED = 0xFFFFFFFF


@register_renderer(VolumeMesh)
class VolumeMeshRenderer(SurfaceMeshRenderer):
    def __init__(self, frame, structure: VolumeMesh):
        self._topology = None  # None: the exterior faces; else the kept cells' faces
        self._slice = None  # per-pixel mode: the planes' slice polygons, or None
        self._slice_points = np.zeros((0, 3), np.float32)  # object space, nudged to kept side
        self._slice_version = 0
        self._cull_key = None
        super().__init__(frame, structure)

    def wire_every_side(self) -> bool:
        return False  # (quads and slice polygons are split; their diagonals are not drawn)

    def _cut_planes(self, scene) -> list[tuple[np.ndarray, float]]:
        ignored = self.structure.ignored_slice_planes()
        return [(p.get_normal(), p.offset()) for p in scene.slice_planes.active_planes()
                if p.get_name() not in ignored]

    def _upload_topology(self) -> None:
        mesh: VolumeMesh = self.structure
        t = self._topology
        if t is None:
            tri, tri_vertices, tri_cells = (mesh.triangulation, mesh.triangle_vertices,
                                            mesh.triangle_cells)
        else:
            tri, tri_vertices, tri_cells = t.triangulation, t.triangle_vertices, t.triangle_cells
        corners, halfedges = tri.corners, tri.halfedge
        sp = self._slice
        if sp is not None and sp.triangles.shape[0]:
            n_new = sp.triangles.shape[0]
            tri_vertices = np.concatenate([tri_vertices, mesh.n_vertices() + sp.triangles])
            tri_cells = np.concatenate([tri_cells, sp.triangle_cell])
            corners = np.concatenate([corners, np.zeros((n_new, 3), corners.dtype)])
            halfedges = np.concatenate([halfedges, np.full((n_new, 3), NO_EDGE, np.uint32)])
        self._tri_vertices = np.ascontiguousarray(tri_vertices, np.uint32)
        self._tri_cells = np.ascontiguousarray(tri_cells, np.uint32)
        arrays = {
            "tri_vertices": self._tri_vertices,
            "tri_corners": np.ascontiguousarray(corners, np.uint32),
            "tri_face": self._tri_cells,
            "tri_halfedges": np.ascontiguousarray(halfedges, np.uint32),
            "tri_edges": np.zeros(4, np.uint32),
        }
        for key, arr in arrays.items():
            self.buffers[key] = write_storage(self.device, self.buffers.get(key), arr,
                                              f"{mesh.name} {key}")
        self._has_edge_ids = True  # volume meshes have no edge quantities

    def sync(self, frame) -> None:
        mesh: VolumeMesh = self.structure
        whole = mesh.get_cull_whole_elements()
        planes = self._cut_planes(frame.scene)
        key = (mesh.data_version, mesh.options.transform.tobytes(), whole,
               tuple((tuple(n), o) for n, o in planes))
        if key != self._cull_key:
            m = mesh.options.transform.astype(np.float64)
            world = affine(mesh.vertices.astype(np.float64), m)
            self._topology, self._slice = None, None
            if planes and whole:
                keep = kept_cells(world, mesh.cells, planes)
                if not keep.all():
                    self._topology = cell_topology(mesh.vertices, mesh.cells, keep)
            elif planes:
                self._slice = slice_polygons(world, mesh.cells, planes)
                self._slice_points = self._object_points(self._slice, m, frame.length_scale)
            self._slice_version += 1
            self._data_version = -1  # re-upload positions: slice points come after vertices
            self._upload_topology()
            self._cull_key = key
        super().sync(frame)

    @staticmethod
    def _object_points(sp, model: np.ndarray, length_scale: float) -> np.ndarray:
        """Slice points in object space, nudged off their plane to its kept side, so the
        per-pixel test of the plane that made them never flickers on them."""
        if sp.points.shape[0] == 0:
            return np.zeros((0, 3), np.float32)
        world = sp.points + sp.normal * (1e-4 * length_scale)
        inv = np.linalg.inv(model)
        return affine(world, inv).astype(np.float32)

    def vertex_arrays(self, normals: bool = True) -> tuple:
        mesh: VolumeMesh = self.structure
        if self._slice is None or self._slice_points.shape[0] == 0:
            return super().vertex_arrays(normals)
        n = self._slice_points.shape[0]
        positions = np.concatenate([mesh.vertices, self._slice_points]).astype(np.float32)
        if not normals:
            return positions, None
        vertex_normals = np.concatenate([mesh.vertex_normals(),
                                         np.tile(np.float32([0, 0, 1]), (n, 1))])
        return positions, vertex_normals.astype(np.float32)

    def values_extension(self, q):
        sp = self._slice
        n_v = self.structure.n_vertices()
        if (sp is None or q is None or q.defined_on not in ("vertices", "nodes")
                or sp.points.shape[0] == 0):
            return None

        def extend(q, values):
            values = np.asarray(values)
            if values.shape[0] != n_v:
                return values
            return np.concatenate([values, sp.interpolate(values)])

        return (self._slice_version, extend)

    def n_triangles(self) -> int:
        return int(self._tri_vertices.shape[0])

    def slice_ignore_mask(self, frame) -> int:
        if self.structure.get_cull_whole_elements():
            return ALL_PLANES_IGNORED  # cells are culled on the CPU, not per pixel
        return super().slice_ignore_mask(frame)

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        """The nearest vertex, or the cell of the picked triangle (polyscope's ranges)."""
        mesh: VolumeMesh = self.structure
        tri_vertices, tri_cells = self._tri_vertices, self._tri_cells
        b1, b2 = unpack_unorm16x2(sub)
        bary = np.array([max(0.0, 1.0 - b1 - b2), b1, b2])
        bary /= bary.sum()
        k = int(np.argmax(bary))
        vertex = int(tri_vertices[element][k])
        if bary[k] >= 1.0 - VERTEX_PICK_RADIUS and vertex < mesh.n_vertices():
            return vertex, {"element_type": "vertex", "index": vertex, "bary_coords": bary}
        cell = int(tri_cells[element])
        return mesh.n_vertices() + cell, {"element_type": "cell", "index": cell,
                                          "bary_coords": bary}
