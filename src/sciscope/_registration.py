"""register_* / get_* / has_* / remove_* for every structure type."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .core.scene import scene
from .core.validation import check_bool, check_name
from .structures import CurveNetwork, PointCloud, SurfaceMesh, VolumeGrid, VolumeMesh
from .structures.sparse_volume_grid import SparseVolumeGrid
from .structures.structure import Structure


def _register(structure: Structure) -> Any:
    scene.registry.add(structure)
    _place(structure)
    return structure


def _place(structure: Structure) -> None:
    """Polyscope's automatic placement of a new structure (see set_autocenter_structures)."""
    if not (scene.autocenter_structures or scene.autoscale_structures):
        return
    low, high = structure.bounding_box()
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
        return  # no points: nothing to place
    if scene.autocenter_structures:
        structure.center_bounding_box()
    if scene.autoscale_structures and math.isfinite(structure.length_scale()):
        structure.rescale_to_unit()


def set_autocenter_structures(b: bool) -> None:
    """When on, each structure registered from then on is moved (through its transform) so
    its bounding box is centered at the origin (default off). Camera views keep their pose.
    """
    scene.autocenter_structures = check_bool("b", b)


def set_autoscale_structures(b: bool) -> None:
    """When on, each structure registered from then on is scaled about the origin (through
    its transform) so its length scale is 1 (default off). Camera views keep their size."""
    scene.autoscale_structures = check_bool("b", b)


def register_point_cloud(name: str, points: Any, **options: Any) -> PointCloud:
    """Register a point cloud from (N, 3) or (N, 2) positions; replaces one of the same name.

    Options (polyscope's keywords): ``enabled``, ``radius`` (relative to the length scale),
    ``point_render_mode`` ('sphere' or 'quad'), ``color``, ``material``, ``transparency``.

    Raises
    ------
    ValueError, TypeError
        For malformed positions or options; nothing is registered then.
    """
    return _register(PointCloud(name, points, **options))


def register_surface_mesh(name: str, vertices: Any, faces: Any, **options: Any) -> SurfaceMesh:
    """Register a polygon mesh: (V, 3) vertices and (F, k) faces or a list of index lists.

    Rows of a face array may be padded with -1 to mix polygon degrees. Options:
    ``enabled``, ``color``, ``edge_color``, ``smooth_shade``, ``edge_width``, ``material``,
    ``back_face_policy``, ``back_face_color``, ``transparency``.
    """
    return _register(SurfaceMesh(name, vertices, faces, **options))


def register_curve_network(name: str, nodes: Any, edges: Any, **options: Any) -> CurveNetwork:
    """Register nodes joined by edges; replaces a curve network of the same name.

    ``nodes`` is (N, 3) or (N, 2) (z = 0); ``edges`` is an (E, 2) integer array of node
    indices or one of 'line' (consecutive nodes), 'loop' (closed) and 'segments' (pairs
    (0, 1), (2, 3), ...). Options (polyscope's keywords): ``enabled``, ``radius`` (relative
    to the length scale), ``color``, ``material``, ``transparency``; sciscope also takes
    ``render_mode`` ('tube', the default, or 'line' for thin unlit lines).

    Raises
    ------
    ValueError, TypeError
        For malformed nodes, edges or options; nothing is registered then.
    """
    return _register(CurveNetwork(name, nodes, edges, **options))


def register_volume_mesh(name: str, vertices: Any, tets: Any = None, hexes: Any = None,
                         mixed_cells: Any = None, **options: Any) -> VolumeMesh:
    """Register a volume mesh from (V, 3) vertices and cells, as polyscope takes them.

    ``tets`` is (T, 4), ``hexes`` (H, 8) (both may be given: tets come first), or
    ``mixed_cells`` (C, 8) padded with negative values: 4 valid indices make a tet, 5 a
    pyramid, 6 a prism, 8 a hex. Options: ``enabled``, ``color``, ``interior_color``,
    ``edge_color``, ``edge_width``, ``material``, ``transparency``.

    Raises
    ------
    ValueError, TypeError
        For malformed vertices, cells or options; nothing is registered then.
    """
    return _register(VolumeMesh(name, vertices, tets, hexes, mixed_cells, **options))


def register_volume_grid(name: str, node_dims: Any, bound_low: Any, bound_high: Any,
                         enabled: bool | None = None, color: Any = None, edge_color: Any = None,
                         edge_width: float | None = None, cube_size_factor: float | None = None,
                         material: str | None = None,
                         transparency: float | None = None) -> VolumeGrid:
    """Register a regular grid of ``node_dims`` (3 ints >= 2) nodes spanning the box from
    ``bound_low`` to ``bound_high``; quantities live on 'nodes' or 'cells'.

    Raises
    ------
    ValueError, TypeError
        For malformed dims, bounds or options; nothing is registered then.
    """
    return _register(VolumeGrid(name, node_dims, bound_low, bound_high, enabled=enabled,
                                color=color, edge_color=edge_color, edge_width=edge_width,
                                cube_size_factor=cube_size_factor, material=material,
                                transparency=transparency))


def register_sparse_volume_grid(name: str, origin: Any, grid_cell_width: Any,
                                occupied_cells: Any, **options: Any) -> SparseVolumeGrid:
    """Register the occupied cells ``occupied_cells`` ((N, 3) integer grid coordinates) of
    a regular grid with node (0, 0, 0) at ``origin`` and cells ``grid_cell_width`` wide.

    Options (polyscope's): ``enabled``, ``color``, ``edge_color``, ``edge_width``,
    ``cube_size_factor``, ``material``, ``transparency``.
    """
    return _register(SparseVolumeGrid(name, origin, grid_cell_width, occupied_cells,
                                      **options))


def _getter(cls):
    def get(name: str):
        return scene.registry.get(cls.type_name, check_name("name", name))

    def has(name: str) -> bool:
        return scene.registry.has(cls.type_name, check_name("name", name))

    def remove(name: str, error_if_absent: bool = True) -> None:
        scene.registry.remove_by_name(cls.type_name, check_name("name", name), error_if_absent)

    return get, has, remove


get_point_cloud, has_point_cloud, remove_point_cloud = _getter(PointCloud)
get_surface_mesh, has_surface_mesh, remove_surface_mesh = _getter(SurfaceMesh)
get_curve_network, has_curve_network, remove_curve_network = _getter(CurveNetwork)
get_volume_mesh, has_volume_mesh, remove_volume_mesh = _getter(VolumeMesh)
get_volume_grid, has_volume_grid, remove_volume_grid = _getter(VolumeGrid)
(get_sparse_volume_grid, has_sparse_volume_grid,
 remove_sparse_volume_grid) = _getter(SparseVolumeGrid)


def remove_all_structures() -> None:
    """Remove every registered structure."""
    scene.registry.clear()


def get_all_structures() -> list[Structure]:
    return list(scene.registry)


def remove_everything() -> None:
    """Remove every structure, group, slice plane, floating quantity and transformation
    gizmo, and clear the selection. Scene options and the camera are kept."""
    from ._camera_views import remove_all_floating_quantities
    from ._gizmos import remove_all_transformation_gizmos
    from ._groups import remove_all_groups
    from ._selection import reset_selection
    from ._slice_planes import remove_all_slice_planes

    remove_all_structures()
    remove_all_groups()
    remove_all_slice_planes()
    remove_all_floating_quantities()
    remove_all_transformation_gizmos()
    reset_selection()
