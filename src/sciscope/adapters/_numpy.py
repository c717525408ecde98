"""numpy inputs: ``(V, F)`` / ``(V, E)`` tuples and a bare (N, 3) point array."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _registration as reg


def is_array_tuple(obj: Any) -> bool:
    """A 2-tuple (or list) whose first entry is array-like positions."""
    return (isinstance(obj, (tuple, list)) and len(obj) == 2
            and isinstance(obj[0], np.ndarray) and obj[0].ndim == 2)


def _width(indices: Any) -> int | None:
    if isinstance(indices, np.ndarray):
        return indices.shape[1] if indices.ndim == 2 else None
    if isinstance(indices, (list, tuple)) and indices and isinstance(indices[0], (list, tuple)):
        return min(len(row) for row in indices)  # ragged polygon list
    return None


_KINDS = (None, "surface", "curve", "volume")


def convert_tuple(obj: tuple, name: str, options: dict):
    """``(V, F)`` with F of width 3+ -> SurfaceMesh; ``(V, E)`` of width 2 -> CurveNetwork.

    Width 4 means quads, as for polyscope, which cannot tell them from tets: pass
    ``kind='volume'`` for a VolumeMesh (width 4 tets, 8 hexes, 5-8 with -1 padding mixed
    cells). ``kind='surface'`` / ``'curve'`` force the other two.
    """
    kind = options.pop("kind", None)
    if kind not in _KINDS:
        raise ValueError(f"'kind' must be one of 'surface', 'curve', 'volume', got {kind!r}")
    verts, cells = obj
    width = _width(cells)
    if kind == "volume":
        if width == 4:
            return reg.register_volume_mesh(name, verts, tets=cells, **options)
        if width == 8:
            return reg.register_volume_mesh(name, verts, hexes=cells, **options)
        return reg.register_volume_mesh(name, verts, mixed_cells=cells, **options)
    if width == 2 and kind in (None, "curve"):
        return reg.register_curve_network(name, verts, cells, **options)
    if width is not None and width >= 3 and kind in (None, "surface"):
        return reg.register_surface_mesh(name, verts, cells, **options)
    raise ValueError("sciscope.register: the second entry of a (V, F) tuple must be an "
                     "(F, k>=3) face array or an (E, 2) edge array, got "
                     f"{getattr(cells, 'shape', type(cells).__name__)}"
                     + (f" for kind={kind!r}" if kind else ""))


def convert_points(obj: np.ndarray, name: str, options: dict):
    """A bare (N, 3) or (N, 2) array -> PointCloud."""
    return reg.register_point_cloud(name, obj, **options)
