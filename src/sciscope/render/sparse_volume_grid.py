"""Sparse volume grid renderer: the volume mesh renderer, plus shrunk cubes.

With ``cube_size_factor`` 0 the grid is drawn as its hex mesh (shared corner nodes, the
faces between occupied neighbors culled). Above 0 every cube is shrunk about its center,
so no two touch: each cell gets 8 corners of its own and all 6 of its faces are drawn.
Node quantities then read their values through the corner -> node map (``cells`` ravelled)
and picking maps a picked corner back to its node. Slice planes still hide whole cells;
in the per-pixel ('inspect') mode the shrunk cubes are cut but no slice polygons are drawn.

In 'wireframe' render mode the cell edges and nodes are mirrored into a private
CurveNetwork (never in the registry) whose renderer draws them as tubes and spheres, as
camera views draw their frustums; the pick pass still draws the cubes, so clicks pick
cells as in 'gridcube' mode (polyscope does the same).
"""

from __future__ import annotations

import numpy as np

from ..core.blas import affine
from ..core.options import Scaled
from ..structures.curve_network import CurveNetwork, CurveNetworkOptions
from ..structures.sparse_volume_grid import SparseVolumeGrid
from ..structures.structure import Structure
from ..structures.volume_slice import cell_topology, kept_cells
from .curve_network import CurveNetworkRenderer
from .renderer import register_renderer
from .surface_mesh import SurfaceMeshRenderer
from .volume_mesh import VolumeMeshRenderer


@register_renderer(SparseVolumeGrid)
class SparseVolumeGridRenderer(VolumeMeshRenderer):
    def __init__(self, frame, structure: SparseVolumeGrid):
        self._shrunk_key = None  # None: drawn as the shared-node hex mesh
        self._corners = np.zeros((0, 3), np.float32)
        self._wire: tuple[CurveNetwork, CurveNetworkRenderer] | None = None
        super().__init__(frame, structure)

    def _shrunk(self) -> bool:
        return self._shrunk_key is not None

    def _wireframe(self) -> bool:
        return self.structure.options.render_mode == "wireframe"

    def sync(self, frame) -> None:
        if self._wireframe():
            self._sync_wireframe(frame)
        self._sync_cubes(frame)  # the cubes are drawn, or picked in 'wireframe' mode

    def _sync_wireframe(self, frame) -> None:
        grid: SparseVolumeGrid = self.structure
        if self._wire is None:
            # Built by hand: CurveNetwork() would take a palette color from the sequence.
            cn = CurveNetwork.__new__(CurveNetwork)
            cn.nodes = grid.vertices
            cn.edges = grid.wireframe_edges()
            Structure.__init__(cn, f"{grid.name} wireframe", CurveNetworkOptions())
            self._wire = (cn, CurveNetworkRenderer(frame, cn))
        cn, inner = self._wire
        if cn.nodes is not grid.vertices:  # (moved by update_vertex_positions)
            cn.nodes = grid.vertices
            cn.data_version += 1
        o, wo = grid.options, cn.options
        for name, value in (
            ("color", o.wireframe_color),
            ("radius", Scaled(grid.wireframe_radius_object(), relative=False)),
            ("transform", o.transform),
            ("transparency", o.transparency),
            ("material", o.material),
        ):
            current = getattr(wo, name)
            same = np.array_equal(current, value) if isinstance(value, np.ndarray) \
                else current == value
            if not same:
                wo.set(name, value)
        inner.pick_id = 0
        inner.sync(frame)

    def _sync_cubes(self, frame) -> None:
        grid: SparseVolumeGrid = self.structure
        factor = grid.get_cube_size_factor()
        if factor <= 0.0:
            if self._shrunk():  # back to the shared-node mesh: rebuild it all
                self._shrunk_key, self._cull_key, self._data_version = None, None, -1
            super().sync(frame)
            return
        whole = grid.get_cull_whole_elements()
        planes = self._cut_planes(frame.scene)
        key = (grid.data_version, grid.options.transform.tobytes(), factor, whole,
               tuple((tuple(n), o) for n, o in planes))
        if key != self._shrunk_key:
            corners = grid.cube_corner_vertices()
            n_cells = grid.cells.shape[0]
            keep = np.ones(n_cells, bool)
            if planes and whole:
                m = grid.options.transform.astype(np.float64)
                world = affine(grid.vertices.astype(np.float64), m)
                keep = kept_cells(world, grid.cells, planes)
            own = np.arange(8 * n_cells, dtype=np.int64).reshape(n_cells, 8)
            self._corners = corners.astype(np.float32)
            self._topology, self._slice = cell_topology(corners, own, keep), None
            self._slice_version += 1
            self._data_version = -1  # the corners replace the node positions
            self._upload_topology()
            self._shrunk_key, self._cull_key = key, None
        SurfaceMeshRenderer.sync(self, frame)

    def vertex_arrays(self, normals: bool = True) -> tuple:
        if not self._shrunk():
            return super().vertex_arrays(normals)
        if not normals:
            return self._corners, None
        corners = self._corners.reshape(-1, 8, 3)
        normals = corners - corners.mean(axis=1, keepdims=True)
        normals /= np.maximum(np.linalg.norm(normals, axis=-1, keepdims=True), 1e-12)
        return self._corners, normals.reshape(-1, 3).astype(np.float32)

    def values_extension(self, q):
        if not self._shrunk():
            return super().values_extension(q)
        if q is None or q.defined_on not in ("vertices", "nodes"):
            return None
        corner_node = self.structure.cells.reshape(-1)
        n_nodes = self.structure.n_vertices()

        def per_corner(q, values):
            values = np.asarray(values)
            return values[corner_node] if values.shape[0] == n_nodes else values

        return (("corners", self._slice_version), per_corner)

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        if not self._shrunk():
            return super().interpret_pick(element, sub)
        corners = self._tri_vertices
        self._tri_vertices = self.structure.cells.reshape(-1)[corners].astype(np.uint32)
        try:
            return super().interpret_pick(element, sub)
        finally:
            self._tri_vertices = corners

    # --- 'wireframe' mode -------------------------------------------------------------------
    def is_transparent(self) -> bool:
        if self._wireframe():
            return self.structure.options.transparency < 1.0
        return super().is_transparent()

    def encode_compute(self, encoder, frame) -> None:
        if not self._wireframe():  # no cube draws to cull in 'wireframe' mode
            super().encode_compute(encoder, frame)

    def draw(self, pass_kind: str, rpass, frame) -> None:
        if self._wireframe() and pass_kind != "pick":
            self._wire[1].draw(pass_kind, rpass, frame)
            return
        super().draw(pass_kind, rpass, frame)

    def draw_with_drawers(self, pass_kind: str, rpass, frame) -> None:
        if self._wireframe():  # quantities are not drawn in 'wireframe' mode (polyscope)
            self.draw(pass_kind, rpass, frame)
            return
        super().draw_with_drawers(pass_kind, rpass, frame)

    def release(self) -> None:
        if self._wire is not None:
            self._wire[1].release()
            self._wire = None
        super().release()
