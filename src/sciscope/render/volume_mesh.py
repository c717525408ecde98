"""Volume mesh renderer: the exterior faces, drawn by the surface mesh renderer and shader.

Only the topology differs: the triangles come from the exterior faces, and each one's
"face" id is the cell it belongs to, so cell quantities read their values per face
through the shader's face path (no per-face copies of cell values). Vertex quantities
index the volume's own vertices.
"""

from __future__ import annotations

from ..structures.volume_mesh import VolumeMesh
from .renderer import register_renderer
from .resources import write_storage
from .surface_mesh import LOCATION_CODES, SurfaceMeshRenderer

# Cell values are looked up with b_tri_face, which holds cell ids for volume meshes.
LOCATION_CODES.setdefault("cells", LOCATION_CODES["faces"])


@register_renderer(VolumeMesh)
class VolumeMeshRenderer(SurfaceMeshRenderer):
    def _upload_topology(self) -> None:
        super()._upload_topology()
        mesh: VolumeMesh = self.structure
        # Same size as the polygon ids written above: overwritten in place.
        self.buffers["tri_face"] = write_storage(self.device, self.buffers["tri_face"],
                                                 mesh.triangle_cells, f"{mesh.name} tri_cell")
