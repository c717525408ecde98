"""Structures back to trimesh / pyvista objects, scalar and color quantities included."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..quantities import ColorQuantity, ParameterizationQuantity, ScalarQuantity, VectorQuantity
from ..structures import CurveNetwork, PointCloud, SurfaceMesh
from ._lazy import require


def _u8(colors: np.ndarray) -> np.ndarray:
    return np.round(np.clip(colors, 0.0, 1.0) * 255.0).astype(np.uint8)


def _plain(structure: Any, location: str):
    """(name, kind, values) of the scalar / color / vector quantities on ``location``."""
    for name, q in structure.quantities.items():
        if getattr(q, "defined_on", None) != location:
            continue
        if isinstance(q, ScalarQuantity):
            yield name, "scalar", np.asarray(q.values)
        elif isinstance(q, ColorQuantity):
            yield name, "color", _u8(np.asarray(q.values))
        elif type(q) is VectorQuantity:  # not tangent vectors or one-forms
            yield name, "vector", np.asarray(q.vectors)


def _mesh_triangles(mesh: SurfaceMesh) -> tuple[np.ndarray, np.ndarray]:
    """(T, 3) faces and the source face of each (identity when all are triangles)."""
    degrees = mesh.polygons.degrees()
    if degrees.size and np.all(degrees == 3):
        faces = mesh.polygons.corner_vertex.reshape(-1, 3)
        return faces, np.arange(faces.shape[0])
    return mesh.triangle_vertices, mesh.triangulation.face


def to_trimesh(structure: Any):
    """SurfaceMesh -> trimesh.Trimesh, PointCloud -> trimesh.PointCloud, CurveNetwork ->
    trimesh.path.Path3D.

    Mesh scalar/color/vector quantities go to ``vertex_attributes`` / ``face_attributes``
    (the first color quantity also to ``visual``, a vertex parameterization to
    ``visual.uv``). Polygons are fan-triangulated; face values follow their triangles.
    """
    trimesh = require("trimesh")
    if isinstance(structure, SurfaceMesh):
        faces, source = _mesh_triangles(structure)
        out = trimesh.Trimesh(np.asarray(structure.vertices, np.float64), faces,
                              process=False)
        out.metadata["name"] = structure.name
        colored = False
        for name, kind, values in _plain(structure, "vertices"):
            out.vertex_attributes[name] = values
            if kind == "color" and not colored:
                out.visual.vertex_colors, colored = values, True
        for name, kind, values in _plain(structure, "faces"):
            out.face_attributes[name] = values[source]
            if kind == "color" and not colored:
                out.visual.face_colors, colored = values[source], True
        for q in structure.quantities.values():
            if isinstance(q, ParameterizationQuantity) and q.defined_on == "vertices" \
                    and not colored:
                out.visual = trimesh.visual.TextureVisuals(uv=np.asarray(q.values))
                break
        return out
    if isinstance(structure, PointCloud):
        colors = next((v for _, k, v in _plain(structure, "points") if k == "color"), None)
        out = trimesh.PointCloud(np.asarray(structure.points, np.float64), colors=colors)
        out.metadata["name"] = structure.name
        return out
    if isinstance(structure, CurveNetwork):
        from trimesh.path.entities import Line
        from trimesh.path.path import Path3D

        nodes = np.asarray(structure.nodes, np.float64)
        entities = [Line(points=np.asarray(e, np.int64)) for e in structure.edges]
        return Path3D(entities=entities, vertices=nodes, metadata={"name": structure.name})
    raise TypeError(f"to_trimesh: cannot convert {type(structure).__name__}; "
                    "expected a SurfaceMesh, PointCloud or CurveNetwork")


def _vtk_cells(offsets: np.ndarray, conn: np.ndarray) -> np.ndarray:
    """VTK's legacy [n, i0, ..., n, j0, ...] cell layout."""
    sizes = np.diff(offsets)
    out = np.empty(conn.size + sizes.size, np.int64)
    heads = offsets[:-1] + np.arange(sizes.size)
    out[heads] = sizes
    mask = np.ones(out.size, bool)
    mask[heads] = False
    out[mask] = conn
    return out


def to_pyvista(structure: Any):
    """SurfaceMesh / CurveNetwork / PointCloud -> pyvista.PolyData.

    Scalar, color (uint8 RGBA) and vector quantities become point_data (vertices, nodes,
    points) or cell_data (faces, edges); a vertex parameterization becomes the active
    texture coordinates; the enabled scalar quantity is made active.
    """
    pv = require("pyvista")
    if isinstance(structure, SurfaceMesh):
        poly = structure.polygons
        cells = _vtk_cells(np.asarray(poly.face_start, np.int64),
                           np.asarray(poly.corner_vertex, np.int64))
        out = pv.PolyData(np.asarray(structure.vertices, np.float64), faces=cells)
        point_loc, cell_loc = "vertices", "faces"
    elif isinstance(structure, CurveNetwork):
        edges = np.asarray(structure.edges, np.int64)
        lines = np.column_stack([np.full(len(edges), 2), edges]).ravel()
        out = pv.PolyData(np.asarray(structure.nodes, np.float64), lines=lines)
        point_loc, cell_loc = "nodes", "edges"
    elif isinstance(structure, PointCloud):
        out = pv.PolyData(np.asarray(structure.points, np.float64))
        point_loc, cell_loc = "points", None
    else:
        raise TypeError(f"to_pyvista: cannot convert {type(structure).__name__}; "
                        "expected a SurfaceMesh, PointCloud or CurveNetwork")
    for name, _, values in _plain(structure, point_loc):
        out.point_data[name] = values
    if cell_loc is not None:
        for name, _, values in _plain(structure, cell_loc):
            out.cell_data[name] = values
    for name, q in structure.quantities.items():
        if isinstance(q, ParameterizationQuantity) and q.defined_on == "vertices":
            out.point_data[name] = np.asarray(q.values)
            out.point_data.active_texture_coordinates_name = name
        elif isinstance(q, ScalarQuantity) and q.is_enabled() and q.defined_on in (
                point_loc, cell_loc):
            out.set_active_scalars(name, preference="point" if q.defined_on == point_loc
                                   else "cell")
    return out
