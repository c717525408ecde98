"""Volume meshes: tets, hexes, pyramids and prisms, drawn through their exterior faces."""

from __future__ import annotations

import colorsys
import functools
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..core.options import option
from ..core.palette import next_unique_color
from ..core.validation import check_name
from .cells import CELL_TYPES, cell_centroids, cell_sizes, exterior_faces, read_cells
from .point_cloud import as_positions
from .polygons import IdentityTriangulation, Polygons, Triangulation, triangulate, vertex_normals
from .structure import Structure, StructureOptions
from .vertex_mesh import VertexMeshMethods


@dataclass(eq=False, repr=False)
class VolumeMeshOptions(StructureOptions):
    """Options of a volume mesh."""

    color: tuple[float, float, float] = option((0.5, 0.5, 0.5), doc="exterior color")
    interior_color: tuple[float, float, float] = option(
        (0.5, 0.5, 0.5), doc="color of the inside (faces seen from within)")
    edge_color: tuple[float, float, float] = option((0.0, 0.0, 0.0), doc="wireframe color")
    edge_width: float = option(0.0, doc="wireframe width in pixels; 0 hides edges")

    # The exterior faces are drawn by the surface mesh renderer, which reads these:
    # back faces (the inside of the volume) take the interior color; shading is flat.
    back_face_policy: ClassVar[str] = "custom"
    smooth_shade: ClassVar[bool] = False

    @property
    def back_face_color(self) -> tuple[float, float, float]:
        return self.interior_color


class VolumeMesh(VertexMeshMethods, Structure):
    """Cells given as polyscope does (tets, hexes or -1 padded mixed cells).

    Quantities live on 'vertices' or 'cells'. The drawn geometry is the set of exterior
    faces (faces of exactly one cell), kept with the cell each face belongs to.
    """

    type_name = "Volume Mesh"
    default_location = "vertices"
    locations = ("vertices", "cells")
    #: slice planes hide whole cells (structures/volume_slice.py), as in polyscope
    default_cull_whole_elements = True
    #: the options dataclass (subclasses add fields)
    options_class: ClassVar[type[VolumeMeshOptions]] = VolumeMeshOptions

    def __init__(self, name: str, vertices: Any, tets: Any = None, hexes: Any = None,
                 mixed_cells: Any = None, **options: Any):
        check_name("name", name)
        verts = as_positions("vertices", vertices)
        if np.shape(vertices)[-1] == 2:
            raise ValueError("'vertices' must have shape (N, 3): 2D volume meshes are not "
                             "supported")
        cells = read_cells(tets, hexes, mixed_cells, verts.shape[0])
        verts.setflags(write=False)
        cells.setflags(write=False)
        self.vertices = verts
        self.cells = cells
        super().__init__(name, self.options_class())
        self._apply_kwargs(options, "register_volume_mesh")
        # Taken only once the options are valid, so a rejected call leaves the sequence.
        self.options.set_passive("color", next_unique_color())
        self.options.set_passive("interior_color", _desaturate(self.options.color))

    # --- topology (cached; cells never change after registration) -----------------------
    @functools.cached_property
    def _exterior(self) -> tuple[Polygons, np.ndarray]:
        return exterior_faces(self.vertices, self.cells)

    @property
    def exterior_polygons(self) -> Polygons:
        """The exterior faces (triangles and quads), oriented outward."""
        return self._exterior[0]

    @property
    def exterior_face_cell(self) -> np.ndarray:
        """(F,) uint32 cell of each exterior face."""
        return self._exterior[1]

    @functools.cached_property
    def triangulation(self) -> Triangulation | IdentityTriangulation:
        """Drawing triangles of the exterior faces (quads split, diagonals hidden)."""
        return triangulate(self.exterior_polygons)

    @functools.cached_property
    def triangle_vertices(self) -> np.ndarray:
        """(T, 3) uint32 vertex ids of the drawing triangles."""
        return self.exterior_polygons.corner_vertex[self.triangulation.corners]

    @functools.cached_property
    def triangle_cells(self) -> np.ndarray:
        """(T,) uint32 cell of each drawing triangle."""
        return self.exterior_face_cell[self.triangulation.face]

    def vertex_normals(self) -> np.ndarray:
        """(V, 3) area-weighted normals of the exterior faces (cached per version)."""
        cache = getattr(self, "_normals_cache", None)
        if cache is None or cache[0] != self.data_version:
            cache = (self.data_version, vertex_normals(self.vertices, self.triangle_vertices))
            self._normals_cache = cache
        return cache[1]

    def cell_types(self) -> list[str]:
        """'tet', 'pyramid', 'prism' or 'hex' for each cell."""
        return [CELL_TYPES[int(k)] for k in cell_sizes(self.cells)]

    # --- locations ---------------------------------------------------------------------
    def element_count(self, location: str) -> int:
        return {"vertices": self.vertices.shape[0], "cells": self.cells.shape[0]}[location]

    def object_positions(self) -> np.ndarray:
        return self.vertices

    def element_positions(self, location: str) -> np.ndarray:
        """Vertices, or cell centroids (the mean of each cell's vertices)."""
        if location == "vertices":
            return self.vertices
        if location == "cells":
            return cell_centroids(self.vertices, self.cells)
        return super().element_positions(location)

    def n_cells(self) -> int:
        return int(self.cells.shape[0])

    def n_faces(self) -> int:
        """Number of exterior faces (the drawn ones)."""
        return self.exterior_polygons.n_faces

    # --- options ------------------------------------------------------------------------
    def set_color(self, color) -> None:
        self.options.set("color", self._check_color("color", color))
        self.options.set_passive("interior_color", _desaturate(self.options.color))

    def get_color(self):
        return self.options.color

    def set_interior_color(self, color) -> None:
        self.options.set("interior_color", self._check_color("color", color))

    def get_interior_color(self):
        return self.options.interior_color



def _desaturate(color) -> tuple[float, float, float]:
    """Polyscope's default interior color: the surface color with 0.3x the saturation."""
    h, s, v = colorsys.rgb_to_hsv(*color)
    return colorsys.hsv_to_rgb(h, 0.3 * s, v)


__all__ = ["VolumeMesh", "VolumeMeshOptions"]
