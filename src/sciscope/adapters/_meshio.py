"""meshio Mesh -> SurfaceMesh, CurveNetwork or PointCloud by its cell types."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _registration as reg
from ._quantities import add_arrays
from ._volume import convert_meshio_volume, meshio_volume_blocks

_FACE_TYPES = ("triangle", "quad", "polygon")


def _blocks(mesh: Any, accept) -> list[int]:
    return [i for i, block in enumerate(mesh.cells) if accept(block.type)]


def _faces(mesh: Any, blocks: list[int]) -> Any:
    arrays = [np.asarray(mesh.cells[i].data, np.int64) for i in blocks]
    if len({a.shape[1] for a in arrays}) == 1:
        return np.concatenate(arrays)
    return [row.tolist() for a in arrays for row in a]


def _cell_data(mesh: Any, blocks: list[int]) -> dict:
    out = {}
    for key, per_block in (mesh.cell_data or {}).items():
        parts = [np.asarray(per_block[i]) for i in blocks]
        if parts and all(p.ndim == parts[0].ndim for p in parts):
            out[key] = np.concatenate(parts)
    return out


def convert_meshio(mesh: Any, name: str, options: dict):
    """Volume cells (tetra, hexahedron, wedge, pyramid and quadratic kinds) ->
    VolumeMesh; else faces (triangle, quad, polygon*) -> SurfaceMesh; else lines ->
    CurveNetwork; else (vertex cells or none) -> PointCloud. point_data and the matching
    cell_data become quantities by shape."""
    volume = meshio_volume_blocks(mesh)
    if volume:
        return convert_meshio_volume(mesh, name, options, volume)
    points = np.asarray(mesh.points, np.float64)
    faces = _blocks(mesh, lambda t: t in _FACE_TYPES or t.startswith("polygon"))
    lines = _blocks(mesh, lambda t: t == "line")
    if faces:
        struct = reg.register_surface_mesh(name, points, _faces(mesh, faces), **options)
        cell_loc, blocks = "faces", faces
    elif lines:
        edges = np.concatenate([np.asarray(mesh.cells[i].data, np.int64) for i in lines])
        struct = reg.register_curve_network(name, points, edges, **options)
        cell_loc, blocks = "edges", lines
    else:
        struct = reg.register_point_cloud(name, points, **options)
        cell_loc, blocks = None, []
    add_arrays(struct, mesh.point_data or {}, struct.default_location)
    if cell_loc is not None:
        add_arrays(struct, _cell_data(mesh, blocks), cell_loc)
    return struct
