"""Volume data -> VolumeMesh / VolumeGrid, and collections -> groups.

- pyvista ``UnstructuredGrid`` -> VolumeMesh. Tets, hexes, voxels (reordered to hex
  order), wedges and pyramids are taken, quadratic cells by their corner vertices; other
  cells (triangles, polyhedra, ...) are dropped with a warning. A grid without any 3D
  cell goes through ``extract_surface()`` to a SurfaceMesh / CurveNetwork / PointCloud.
- ``RectilinearGrid`` / ``StructuredGrid`` -> hex VolumeMesh (through
  ``cast_to_unstructured_grid()``).
- ``ImageData`` -> VolumeGrid: VTK stores points x fastest, as VolumeGrid does, so the
  arrays go over unchanged; a non-identity direction matrix becomes the transform.
- ``MultiBlock`` -> a Group holding the converted blocks (nested blocks: child groups).
- meshio tetra / hexahedron / wedge / pyramid cells (and their quadratic kinds) ->
  VolumeMesh.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from .. import _registration as reg
from ..core.scene import scene
from ._quantities import add_arrays

#: VTK cell type id -> (corner index order in sciscope's cell layout)
_VTK_CORNERS: dict[int, list[int]] = {
    10: [0, 1, 2, 3],                  # VTK_TETRA
    11: [0, 1, 3, 2, 4, 5, 7, 6],      # VTK_VOXEL: x-fastest corners -> hex rings
    12: list(range(8)),                # VTK_HEXAHEDRON
    13: list(range(6)),                # VTK_WEDGE
    14: list(range(5)),                # VTK_PYRAMID
    24: [0, 1, 2, 3],                  # VTK_QUADRATIC_TETRA
    25: list(range(8)),                # VTK_QUADRATIC_HEXAHEDRON
    26: list(range(6)),                # VTK_QUADRATIC_WEDGE
    27: list(range(5)),                # VTK_QUADRATIC_PYRAMID
    29: list(range(8)),                # VTK_TRIQUADRATIC_HEXAHEDRON
    31: list(range(6)),                # VTK_QUADRATIC_LINEAR_WEDGE
    32: list(range(6)),                # VTK_BIQUADRATIC_QUADRATIC_WEDGE
    33: list(range(8)),                # VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON
}

#: meshio cell type prefix -> corner count (the first corners are the linear cell's)
_MESHIO_CORNERS = {"tetra": 4, "hexahedron": 8, "wedge": 6, "pyramid": 5}


def meshio_volume_blocks(mesh: Any) -> list[int]:
    return [i for i, block in enumerate(mesh.cells) if _meshio_corners(block.type)]


def _meshio_corners(cell_type: str) -> int | None:
    for prefix, count in _MESHIO_CORNERS.items():
        if cell_type == prefix or (cell_type.startswith(prefix) and cell_type[len(prefix):]
                                   .isdigit()):
            return count
    return None


def _padded(rows: np.ndarray) -> np.ndarray:
    return np.pad(rows, ((0, 0), (0, 8 - rows.shape[1])), constant_values=-1)


def convert_meshio_volume(mesh: Any, name: str, options: dict, blocks: list[int]):
    """The volume cell blocks of a meshio Mesh -> VolumeMesh with its data arrays."""
    parts = []
    for i in blocks:
        k = _meshio_corners(mesh.cells[i].type)
        parts.append(_padded(np.asarray(mesh.cells[i].data, np.int64)[:, :k]))
    cells = np.concatenate(parts)
    vm = reg.register_volume_mesh(name, np.asarray(mesh.points, np.float64),
                                  mixed_cells=cells, **options)
    add_arrays(vm, mesh.point_data or {}, "vertices")
    cell_data = {}
    for key, per_block in (mesh.cell_data or {}).items():
        chunks = [np.asarray(per_block[i]) for i in blocks]
        if chunks and all(c.ndim == chunks[0].ndim for c in chunks):
            cell_data[key] = np.concatenate(chunks)
    add_arrays(vm, cell_data, "cells")
    return vm


# --- pyvista ------------------------------------------------------------------------------

def _active(data: Any, association: str) -> str | None:
    try:
        info = data.active_scalars_info
    except AttributeError:
        return None
    return info.name if info.association.name == association else None


def unstructured_cells(grid: Any) -> tuple[np.ndarray, np.ndarray]:
    """(C, 8) -1 padded cells of the 3D cells of ``grid`` and the source cell ids."""
    types = np.asarray(grid.celltypes, np.int64)
    offsets = np.asarray(grid.cell_offsets if hasattr(grid, "cell_offsets") else grid.offset,
                         np.int64)
    conn = np.asarray(grid.cell_connectivity, np.int64)
    keep = np.isin(types, list(_VTK_CORNERS))
    ids = np.nonzero(keep)[0]
    cells = np.full((ids.size, 8), -1, np.int64)
    for vtk_type, corners in _VTK_CORNERS.items():
        rows = np.nonzero(types[ids] == vtk_type)[0]
        if rows.size:
            starts = offsets[ids[rows]]
            cells[rows, :len(corners)] = conn[starts[:, None] + np.asarray(corners)[None, :]]
    return cells, ids


def _surface_of(dataset: Any) -> Any:
    """The outer surface as PolyData, without VTK's original-id arrays."""
    try:
        return dataset.extract_surface(pass_pointid=False, pass_cellid=False,
                                       algorithm="dataset_surface")
    except TypeError:  # pyvista without the 'algorithm' keyword
        return dataset.extract_surface(pass_pointid=False, pass_cellid=False)


def convert_unstructured(grid: Any, name: str, options: dict, surface: Callable):
    """UnstructuredGrid -> VolumeMesh (3D cells) with point/cell data by shape."""
    cells, ids = unstructured_cells(grid)
    if ids.size == 0:
        return surface(_surface_of(grid), name, options)
    if ids.size < grid.n_cells:
        dropped = sorted({int(t) for t in np.asarray(grid.celltypes)} - set(_VTK_CORNERS))
        warnings.warn(f"sciscope.register: '{name}': {grid.n_cells - ids.size} cells of VTK "
                      f"types {dropped} are not volume cells and were dropped", stacklevel=4)
    vm = reg.register_volume_mesh(name, np.asarray(grid.points, np.float64),
                                  mixed_cells=cells, **options)
    add_arrays(vm, {k: grid.point_data[k] for k in grid.point_data.keys()}, "vertices",
               _active(grid, "POINT"))
    add_arrays(vm, {k: np.asarray(grid.cell_data[k])[ids] for k in grid.cell_data.keys()},
               "cells", _active(grid, "CELL"))
    return vm


def convert_structured(grid: Any, name: str, options: dict, surface: Callable):
    """RectilinearGrid / StructuredGrid -> hex VolumeMesh."""
    return convert_unstructured(grid.cast_to_unstructured_grid(), name, options, surface)


def _grid_scalars(vg: Any, data: Any, location: str, active: str | None) -> None:
    for key in data.keys():
        arr = np.asarray(data[key])
        if arr.ndim == 2 and arr.shape[1] == 1:
            arr = arr[:, 0]
        if arr.ndim != 1 or arr.dtype.kind not in "biuf":
            warnings.warn(f"sciscope.register: array {key!r} ({arr.shape}, {arr.dtype}) on "
                          f"'{vg.name}' was not mapped: a volume grid takes scalars only",
                          stacklevel=4)
            continue
        vg.add_scalar_quantity(str(key), arr.astype(np.float64), defined_on=location,
                               enabled=(key == active))


def convert_image(image: Any, name: str, options: dict, surface: Callable):
    """ImageData -> VolumeGrid: dims, spacing, origin; point/cell scalars; direction."""
    dims = np.asarray(image.dimensions, np.int64)
    if np.any(dims < 2):  # a 2D (or 1D) image: its surface
        return surface(_surface_of(image), name, options)
    origin = np.asarray(image.origin, np.float64)
    spacing = np.asarray(image.spacing, np.float64)
    high = origin + spacing * (dims - 1)
    vg = reg.register_volume_grid(name, dims, origin, high, **options)
    _grid_scalars(vg, image.point_data, "nodes", _active(image, "POINT"))
    _grid_scalars(vg, image.cell_data, "cells", _active(image, "CELL"))
    direction = np.asarray(getattr(image, "direction_matrix", np.eye(3)), np.float64)
    if not np.allclose(direction, np.eye(3)):
        transform = np.eye(4)
        transform[:3, :3] = direction
        transform[:3, 3] = origin - direction @ origin  # rotate about the origin point
        vg.set_transform(transform)
    return vg


# --- collections -> groups -----------------------------------------------------------------

def unique_group_name(base: str) -> str:
    if not scene.groups.has(base):
        return base
    n = 2
    while scene.groups.has(f"{base} {n}"):
        n += 1
    return f"{base} {n}"


def _rollback(structures: list, groups: list) -> None:
    for s in structures:
        try:
            s.remove()
        except Exception:  # noqa: BLE001 - best effort cleanup before re-raising
            pass
    for g in groups:
        scene.groups.remove(g.name, error_if_absent=False)


def build_group(name: str, items: list[tuple[str, Any]], register_one: Callable):
    """A group named ``name`` with each (label, object) registered as '<name>/<label>'.

    ``register_one(obj, structure_name)`` returns a structure, a Group (nested) or None.
    When anything fails, what was registered so far is removed again.
    """
    structures: list = []
    groups: list = []
    try:
        group = scene.groups.create(name)
        groups.append(group)
        for label, obj in items:
            out = register_one(obj, f"{name}/{label}")
            if out is None:
                continue
            if isinstance(out, type(group)):
                groups.append(out)
                structures.extend(s for g in out.descendants(include_self=True)
                                  for s in g.child_structures())
                group.add_child_group(out)
            else:
                structures.append(out)
                group.add_child_structure(out)
    except Exception:
        _rollback(structures, groups)
        raise
    return group


def convert_multiblock(blocks: Any, name: str, options: dict, register_any: Callable):
    """MultiBlock -> Group of its converted blocks (nested MultiBlocks: child groups).

    Structures are named '<name>/<block name>' (the index when a block has no name);
    empty blocks are skipped.
    """
    items = []
    for i in range(blocks.n_blocks):
        block = blocks[i]
        if block is None or (getattr(block, "n_points", 1) == 0
                             and type(block).__name__ != "MultiBlock"):
            continue
        label = blocks.get_block_name(i) or str(i)
        items.append((label, block))

    def one(obj: Any, full: str):
        if type(obj).__name__ == "MultiBlock":
            return convert_multiblock(obj, unique_group_name(full), options, register_any)
        return register_any(obj, full, options)

    return build_group(name, items, one)
