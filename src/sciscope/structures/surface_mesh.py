"""Surface meshes: vertices and polygonal faces with quantities on any mesh element."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..core.options import option
from ..core.palette import next_unique_color
from ..core.typing import BackFacePolicy
from ..core.validation import check_bool, check_enum, check_name
from ..geometry.mesh_methods import MeshGeometryMethods
from .mesh_permutation import MeshPermutationMethods
from .mesh_uv import MeshParameterizationMethods
from .mesh_vectors import MeshVectorMethods
from .point_cloud import as_positions
from .polygons import (
    IdentityTriangulation,
    Polygons,
    Triangulation,
    edges_from_halfedges,
    halfedges,
    read_faces,
    triangle_side_edges,
    triangulate,
    vertex_normals_and_volume,
)
from .quantity_methods import ScalarTransparencyMethods
from .structure import Structure, StructureOptions
from .vertex_mesh import VertexMeshMethods

#: what clicking a mesh picks (polyscope's MeshSelectionMode)
MeshSelectionMode = Literal["auto", "vertices_only", "faces_only"]


@dataclass(eq=False, repr=False)
class SurfaceMeshOptions(StructureOptions):
    """Options of a surface mesh."""

    color: tuple[float, float, float] = option((0.5, 0.5, 0.5), doc="surface color")
    edge_color: tuple[float, float, float] = option((0.0, 0.0, 0.0), doc="wireframe color")
    edge_width: float = option(0.0, doc="wireframe width in pixels; 0 hides edges")
    smooth_shade: bool = option(False, doc="interpolate vertex normals instead of flat faces")
    back_face_policy: str = option("different", tier="pipeline",
                                   doc="'identical', 'different', 'custom' or 'cull'")
    back_face_color: tuple[float, float, float] = option((1.0, 0.5, 0.5),
                                                         doc="color of back faces ('custom')")
    transparency_quantity: str | None = option(None, tier="pipeline",
                                               doc="scalar giving per-element opacity")
    selection_mode: str = option("auto", doc="'auto', 'vertices_only' or 'faces_only': "
                                             "what a click picks",
                                 choices=("auto", "vertices_only", "faces_only"))


class SurfaceMesh(VertexMeshMethods, MeshPermutationMethods, MeshParameterizationMethods,
                  MeshVectorMethods, MeshGeometryMethods, ScalarTransparencyMethods,
                  Structure):
    """A polygon mesh. Faces may mix degrees; they are fan-triangulated for drawing only."""

    type_name = "Surface Mesh"
    default_location = "vertices"
    distance_locations = ("vertices",)  # as polyscope
    transparency_locations = ("vertices", "faces", "corners")

    def __init__(self, name: str, vertices: Any, faces: Any, **options: Any):
        check_name("name", name)
        verts = as_positions("vertices", vertices)
        poly = read_faces(faces, verts.shape[0])
        verts.setflags(write=False)
        self.vertices = verts
        self.polygons = poly
        super().__init__(name, SurfaceMeshOptions())
        self._apply_kwargs(options, "register_surface_mesh")
        # Taken only once the options are valid, so a rejected call leaves the sequence.
        self.options.set_passive("color", next_unique_color())
        self.options.set_passive("back_face_color", _complement(self.options.color))

    # --- topology (cached; topology never changes after registration) ----------------------
    @functools.cached_property
    def _halfedges(self) -> tuple[np.ndarray, np.ndarray]:
        return halfedges(self.polygons)

    @functools.cached_property
    def _edges(self) -> tuple[np.ndarray, np.ndarray]:
        return edges_from_halfedges(*self._halfedges)

    @property
    def edges(self) -> np.ndarray:
        """(E, 2) uint32 unique undirected edges (lower vertex first), in order of first
        appearance walking the faces in order; ``set_edge_permutation`` maps a user order."""
        return self._edges[0]

    @functools.cached_property
    def triangulation(self) -> Triangulation | IdentityTriangulation:
        return triangulate(self.polygons)

    @functools.cached_property
    def triangle_edges(self) -> np.ndarray:
        """(T, 3) uint32 edge id of each drawing-triangle side (NO_EDGE on diagonals)."""
        return triangle_side_edges(self.triangulation, self._edges[1])

    @functools.cached_property
    def triangle_vertices(self) -> np.ndarray:
        """(T, 3) uint32 vertex ids of the drawing triangles (read-only)."""
        if self.triangulation.identity:  # the faces themselves, without a gather
            faces = self.polygons.corner_vertex.reshape(-1, 3)
            faces.setflags(write=False)
            return faces
        return self.polygons.corner_vertex[self.triangulation.corners]

    def vertex_normals(self) -> np.ndarray:
        """(V, 3) area-weighted normals of the current positions (cached per version)."""
        return self._normals_and_volume()[0]

    def vertex_volume_terms(self) -> np.ndarray:
        """(V,) float64 per-vertex terms whose sum over a closed piece is 18 times the
        volume it encloses (see polygons.vertex_normals_and_volume; cached with the
        normals)."""
        return self._normals_and_volume()[1]

    def _normals_and_volume(self) -> tuple[np.ndarray, np.ndarray]:
        cache = getattr(self, "_normals_cache", None)
        if cache is None or cache[0] != self.data_version:
            cache = (self.data_version,
                     vertex_normals_and_volume(self.vertices, self.triangle_vertices))
            self._normals_cache = cache
        return cache[1]

    locations = ("vertices", "faces", "edges", "halfedges", "corners")

    def element_count(self, location: str) -> int:
        # Edges are only counted (and built) when a quantity asks for them.
        if location == "edges":
            return int(self.edges.shape[0])
        return {
            "vertices": self.vertices.shape[0],
            "faces": self.polygons.n_faces,
            "halfedges": self.polygons.n_corners,
            "corners": self.polygons.n_corners,
        }[location]

    def object_positions(self) -> np.ndarray:
        return self.vertices

    def element_positions(self, location: str) -> np.ndarray:
        """Vertices, face centroids (mean of the corners) or edge midpoints."""
        if location == "vertices":
            return self.vertices
        if location == "faces":
            poly = self.polygons
            corners = self.vertices[poly.corner_vertex].astype(np.float64)
            sums = np.add.reduceat(corners, poly.face_start[:-1], axis=0) if poly.n_faces \
                else np.zeros((0, 3))
            return (sums / poly.degrees()[:, None]).astype(np.float32)
        if location == "edges":
            e = self.edges
            return (0.5 * (self.vertices[e[:, 0]] + self.vertices[e[:, 1]])).astype(np.float32)
        return super().element_positions(location)

    def n_faces(self) -> int:
        return self.polygons.n_faces

    def n_edges(self) -> int:
        return int(self.edges.shape[0])

    def n_corners(self) -> int:
        return self.polygons.n_corners

    def n_halfedges(self) -> int:
        return self.polygons.n_corners

    # --- options ------------------------------------------------------------------------
    def set_color(self, color) -> None:
        self.options.set("color", self._check_color("color", color))
        self.options.set_passive("back_face_color", _complement(self.options.color))

    def get_color(self):
        return self.options.color


    def set_smooth_shade(self, val: bool) -> None:
        self.options.set("smooth_shade", check_bool("val", val))

    def get_smooth_shade(self) -> bool:
        return self.options.smooth_shade

    def set_back_face_policy(self, policy: str) -> None:
        self.options.set("back_face_policy", check_enum("policy", policy, BackFacePolicy))

    def get_back_face_policy(self) -> str:
        return self.options.back_face_policy

    def set_selection_mode(self, val: str) -> None:
        """What picking the mesh returns: 'auto' (the vertex near a corner, the edge near
        a side, else the face), 'vertices_only' (always the triangle's nearest vertex) or
        'faces_only' (always the face)."""
        self.options.set("selection_mode", check_enum("val", val, MeshSelectionMode))

    def get_selection_mode(self) -> str:
        return self.options.selection_mode

    # --- element ids ---------------------------------------------------------------------
    def mark_edges_as_used(self) -> None:
        """Build the edge ids now (sciscope numbers edges itself, on first use otherwise;
        unlike polyscope no ``set_edge_permutation`` is needed first)."""
        _ = self._edges
        _ = self.triangle_edges

    def mark_halfedges_as_used(self) -> None:
        """Build the halfedge ids now (otherwise built on first use)."""
        _ = self._halfedges

    def mark_corners_as_used(self) -> None:
        """Build the drawing triangles' corner ids now (otherwise built on first use)."""
        _ = self.triangulation

    def set_all_permutations(self, vertex_perm: Any = None, vertex_perm_size: int | None = None,
                             face_perm: Any = None, face_perm_size: int | None = None,
                             edge_perm: Any = None, edge_perm_size: int | None = None,
                             corner_perm: Any = None, corner_perm_size: int | None = None,
                             halfedge_perm: Any = None,
                             halfedge_perm_size: int | None = None) -> None:
        """Set the edge, corner and halfedge permutations given, in one call.

        Each ``*_perm`` / ``*_perm_size`` pair is as in :meth:`set_edge_permutation`.
        ``vertex_perm`` and ``face_perm`` are checked (distinct indices, one per vertex or
        face) but not used: vertices and faces keep the order given at registration, as
        in polyscope 2, which ignores them too.

        Raises
        ------
        ValueError, TypeError
            Any malformed permutation; then none of them is set.
        """
        for loc, perm, size in (("vertices", vertex_perm, vertex_perm_size),
                                ("faces", face_perm, face_perm_size)):
            if perm is not None:
                arg = "vertex_perm" if loc == "vertices" else "face_perm"
                self._check_permutation(loc, perm, size, arg, f"{arg}_size")
        saved = getattr(self, "_permutations", {})
        try:
            for loc, arg, perm, size in (
                    ("edges", "edge_perm", edge_perm, edge_perm_size),
                    ("corners", "corner_perm", corner_perm, corner_perm_size),
                    ("halfedges", "halfedge_perm", halfedge_perm, halfedge_perm_size)):
                if perm is not None:
                    self._set_permutation(loc, perm, size, arg, f"{arg}_size")
        except (ValueError, TypeError):
            self._permutations = saved
            raise

    def set_back_face_color(self, color) -> None:
        self.options.set("back_face_color", self._check_color("color", color))

    def get_back_face_color(self):
        return self.options.back_face_color


def _complement(color) -> tuple[float, float, float]:
    return tuple(1.0 - c for c in color)


__all__ = ["SurfaceMesh", "SurfaceMeshOptions", "Polygons"]
