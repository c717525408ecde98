"""``sciscope.register(obj)``: trimesh, pyvista, meshio and numpy objects -> structures.

One converter per source type sits in :data:`CONVERTERS`. A type is only matched when
its package is already imported (an object of it exists then), so nothing here imports
trimesh, pyvista or meshio until it is needed. Each converter maps the object's own data
(colors, UVs, attribute arrays) to quantities; ``structure.quantities`` lists them.

Volumes (pyvista UnstructuredGrid / ImageData / Rectilinear- / StructuredGrid, meshio
volume cells) map to VolumeMesh / VolumeGrid (see ``_volume.py``); collections (pyvista
MultiBlock, trimesh Scene) come back as a :class:`~sciscope.Group` of their structures.
"""

from __future__ import annotations

import importlib
import itertools
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.scene import scene
from ..core.validation import check_name
from . import _meshio, _numpy, _pyvista, _trimesh, _volume
from ._export import to_pyvista, to_trimesh
from ._lazy import require


@dataclass(frozen=True)
class Converter:
    """Converts objects of ``module.qualname`` (or those ``accepts`` says yes to)."""

    label: str
    convert: Callable[[Any, str, dict], Any]
    module: str | None = None
    qualname: str | None = None
    accepts: Callable[[Any], bool] | None = None

    def matches(self, obj: Any) -> bool:
        if self.accepts is not None:
            return self.accepts(obj)
        if self.module.split(".")[0] not in sys.modules:
            return False  # the package is not imported, so obj cannot be one of its types
        try:
            cls = importlib.import_module(self.module)
            for part in self.qualname.split("."):
                cls = getattr(cls, part)
        except (ImportError, AttributeError):
            return False
        return isinstance(obj, cls)


def _scene(obj: Any, name: str | None, options: dict):
    return _trimesh.convert_scene(obj, name, options, lambda g, n, o: _register(g, n, o))


def _pv(convert: Callable) -> Callable:
    """A pyvista volume converter; 2D data falls back to the PolyData converter."""
    return lambda obj, name, options: convert(obj, name, options, _pyvista.convert_polydata)


def _multiblock(obj: Any, name: str | None, options: dict):
    name = _volume.unique_group_name(_default_name(obj)) if name is None else name
    return _volume.convert_multiblock(obj, name, options, lambda b, n, o: _register(b, n, o))


#: converters that make a Group and so pick their own (group) name
_GROUP_CONVERTERS = (_scene, _multiblock)


def _is_points(obj: Any) -> bool:
    return isinstance(obj, np.ndarray) and obj.ndim == 2 and obj.shape[1] in (2, 3)


#: source type -> converter, tried in order (subclasses before their bases)
CONVERTERS: list[Converter] = [
    Converter("trimesh.Scene", _scene, "trimesh", "Scene"),
    Converter("trimesh.Trimesh", _trimesh.convert_trimesh, "trimesh", "Trimesh"),
    Converter("trimesh.PointCloud", _trimesh.convert_point_cloud, "trimesh", "PointCloud"),
    Converter("trimesh.path.Path2D / Path3D", _trimesh.convert_path, "trimesh.path.path",
              "Path"),
    Converter("pyvista.PolyData", _pyvista.convert_polydata, "pyvista", "PolyData"),
    Converter("pyvista.UnstructuredGrid", _pv(_volume.convert_unstructured), "pyvista",
              "UnstructuredGrid"),
    Converter("pyvista.ImageData", _pv(_volume.convert_image), "pyvista", "ImageData"),
    Converter("pyvista.RectilinearGrid", _pv(_volume.convert_structured), "pyvista",
              "RectilinearGrid"),
    Converter("pyvista.StructuredGrid", _pv(_volume.convert_structured), "pyvista",
              "StructuredGrid"),
    Converter("pyvista.MultiBlock", _multiblock, "pyvista", "MultiBlock"),
    Converter("meshio.Mesh", _meshio.convert_meshio, "meshio", "Mesh"),
    Converter("(V, F) / (V, E) numpy tuple", _numpy.convert_tuple,
              accepts=_numpy.is_array_tuple),
    Converter("(N, 3) numpy array of points", _numpy.convert_points, accepts=_is_points),
]

def _default_name(obj: Any) -> str:
    """trimesh's metadata name, else '<type> <n>' with the smallest unused n."""
    name = _trimesh.trimesh_name(obj) if "trimesh" in sys.modules else None
    taken = {s.name for s in scene.registry}
    if name and name not in taken:
        return name
    prefix = name or type(obj).__name__
    for n in itertools.count(1):
        candidate = f"{prefix} {n}"
        if candidate not in taken:
            return candidate
    raise AssertionError("unreachable")


def _converter_for(obj: Any) -> Converter:
    for conv in CONVERTERS:
        if conv.matches(obj):
            return conv
    supported = ", ".join(c.label for c in CONVERTERS)
    raise TypeError(f"sciscope.register: cannot convert {type(obj).__module__}."
                    f"{type(obj).__qualname__}; supported: {supported}")


def _register(obj: Any, name: str | None, options: dict):
    conv = _converter_for(obj)
    if conv.convert in _GROUP_CONVERTERS:
        return conv.convert(obj, None if name is None else check_name("name", name), options)
    name = _default_name(obj) if name is None else check_name("name", name)
    return conv.convert(obj, name, dict(options))


def register(obj: Any, name: str | None = None, **options: Any):
    """Register a trimesh, pyvista, meshio or numpy object as the structure it maps to.

    Parameters
    ----------
    obj
        ``trimesh.Trimesh`` -> SurfaceMesh (vertex/face colors -> color quantity 'colors',
        texture UVs -> parameterization 'uv', vertex/face attributes by shape);
        ``trimesh.PointCloud`` -> PointCloud; ``trimesh.path.Path2D/Path3D`` ->
        CurveNetwork; ``trimesh.Scene`` -> a Group of its node structures, each with its
        node's world transform (``group.child_structures()``); ``pyvista.PolyData`` ->
        SurfaceMesh (polygons), CurveNetwork (lines only) or PointCloud (vertices only /
        no cells), its point_data/cell_data as quantities, the active scalars enabled;
        ``pyvista.UnstructuredGrid`` / ``RectilinearGrid`` / ``StructuredGrid`` ->
        VolumeMesh (tets, hexes, voxels, wedges, pyramids; quadratic cells by their
        corners); ``pyvista.ImageData`` -> VolumeGrid (node/cell scalars, direction matrix
        as the transform); ``pyvista.MultiBlock`` -> a Group of the converted blocks;
        ``meshio.Mesh`` by cell types (volume cells first); ``(V, F)`` (F width >= 3) ->
        SurfaceMesh, ``(V, E)`` (width 2) -> CurveNetwork, ``(V, T)`` with
        ``kind='volume'`` -> VolumeMesh (width 4 tets, 8 hexes, else -1 padded mixed
        cells; without ``kind`` width 4 means quads, as polyscope cannot tell them apart);
        an (N, 3) array -> PointCloud.
    name : str, optional
        Structure name; by default trimesh's metadata name or '<type> <n>'.
    **options
        Registration options of the structure (``enabled``, ``color``, ``material``...);
        for numpy tuples also ``kind``: 'surface', 'curve' or 'volume'.

    Data arrays map by shape: (n,) -> scalar, (n, 3|4) uint8 -> color, (n, 3) -> vector,
    (n, 2) named like texture coordinates -> parameterization; others are skipped with a
    warning.

    Raises
    ------
    TypeError
        For an unsupported type (the message lists the supported ones).
    ValueError
        For malformed arrays, as the ``register_*`` functions do.
    """
    return _register(obj, name, options)


__all__ = ["CONVERTERS", "Converter", "register", "require", "to_pyvista", "to_trimesh"]
