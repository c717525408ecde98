"""pyvista PolyData -> SurfaceMesh, CurveNetwork or PointCloud with its data arrays.

Volume datasets (UnstructuredGrid, ImageData, ...) wait for VolumeMesh / VolumeGrid.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _registration as reg
from ._quantities import add_arrays


def _cells(cell_array: Any) -> tuple[np.ndarray, np.ndarray]:
    """(offsets, connectivity) of a vtkCellArray."""
    from pyvista import convert_array

    offsets = np.asarray(convert_array(cell_array.GetOffsetsArray()), np.int64)
    conn = np.asarray(convert_array(cell_array.GetConnectivityArray()), np.int64)
    return offsets, conn


def _polygons(offsets: np.ndarray, conn: np.ndarray) -> Any:
    """A rectangular (F, k) array when all faces share a degree, else a list of lists."""
    sizes = np.diff(offsets)
    if sizes.size and np.all(sizes == sizes[0]):
        return conn.reshape(-1, int(sizes[0]))
    return [conn[a:b].tolist() for a, b in zip(offsets[:-1], offsets[1:], strict=True)]


def _segments(offsets: np.ndarray, conn: np.ndarray) -> np.ndarray:
    """(E, 2) consecutive node pairs of every polyline, line after line."""
    idx = np.arange(max(conn.size - 1, 0))
    idx = idx[~np.isin(idx + 1, offsets[1:-1])]  # no pair across two lines
    return np.stack([conn[idx], conn[idx + 1]], axis=1)


def _active(data: Any, association: str) -> str | None:
    try:
        info = data.active_scalars_info
    except AttributeError:
        return None
    return info.name if info.association.name == association else None


def convert_polydata(pd: Any, name: str, options: dict):
    """PolyData -> SurfaceMesh (polygons or strips), CurveNetwork (lines only) or
    PointCloud (vertices only / no cells). point_data and cell_data become quantities by
    shape; the active scalars are enabled."""
    if pd.GetStrips().GetNumberOfCells():
        pd = pd.triangulate()
    counts = [pd.GetVerts().GetNumberOfCells(), pd.GetLines().GetNumberOfCells(),
              pd.GetPolys().GetNumberOfCells()]
    # VTK orders cell data as verts, lines, polys.
    start = {"verts": 0, "lines": counts[0], "polys": counts[0] + counts[1]}
    points = np.asarray(pd.points, np.float64)
    if counts[2]:
        struct = reg.register_surface_mesh(name, points, _polygons(*_cells(pd.GetPolys())),
                                           **options)
        cell_loc, cell_kind = "faces", "polys"
    elif counts[1]:
        struct = reg.register_curve_network(name, points, _segments(*_cells(pd.GetLines())),
                                            **options)
        cell_loc, cell_kind = "edges", "lines"
    else:
        struct = reg.register_point_cloud(name, points, **options)
        cell_loc, cell_kind = None, "verts"
    point_loc = struct.default_location
    active = _active(pd, "POINT")
    add_arrays(struct, {k: pd.point_data[k] for k in pd.point_data.keys()}, point_loc, active)
    if cell_loc is not None:
        n = counts[2] if cell_kind == "polys" else counts[1]
        lo = start[cell_kind]
        # A polyline's value goes to each of its segments.
        repeat = None if cell_kind == "polys" else np.diff(_cells(pd.GetLines())[0]) - 1
        active = _active(pd, "CELL")
        arrays = {}
        for k in pd.cell_data.keys():
            values = np.asarray(pd.cell_data[k])[lo:lo + n]
            arrays[k] = values if repeat is None else np.repeat(values, repeat, axis=0)
        add_arrays(struct, arrays, cell_loc, active)
    return struct
