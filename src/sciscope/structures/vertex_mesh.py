"""Methods shared by the structures drawn as faces over a vertex array (surface meshes,
volume meshes): vertex updates and the wireframe options."""

from __future__ import annotations

from typing import Any

from ..core.validation import check_number
from .point_cloud import as_positions


class VertexMeshMethods:
    """Mixin for structures with ``vertices`` and ``edge_color`` / ``edge_width`` options."""

    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])

    def update_vertex_positions(self, vertices: Any) -> None:
        """Move the vertices (same count); written into the existing GPU buffer."""
        verts = as_positions("vertices", vertices, count=self.vertices.shape[0])
        verts.setflags(write=False)
        self.vertices = verts
        self.data_version += 1

    def set_edge_color(self, color) -> None:
        self.options.set("edge_color", self._check_color("color", color))

    def get_edge_color(self):
        return self.options.edge_color

    def set_edge_width(self, width: float) -> None:
        """Wireframe width in pixels (0 hides the wireframe)."""
        self.options.set("edge_width", check_number("width", width, low=0.0, high=32.0))

    def get_edge_width(self) -> float:
        return self.options.edge_width
