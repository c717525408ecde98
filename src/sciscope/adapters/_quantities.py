"""Map named data arrays onto a structure's quantities by their shape and dtype.

The rules, shared by every adapter:

- ``(n,)`` or ``(n, 1)`` numbers -> scalar quantity
- ``(n, 3)`` or ``(n, 4)`` uint8 -> color quantity (RGB / RGBA)
- ``(n, 3)`` other numbers -> vector quantity
- ``(n, 2)`` named like texture coordinates (``uv``, ``tcoords``, ``texture...``) on mesh
  vertices or corners -> parameterization quantity
- anything else is skipped with a warning naming the array.
"""

from __future__ import annotations

import re
import warnings
from typing import Any

import numpy as np

from ..structures.structure import Structure

_UV_NAME = re.compile(r"(^|[^a-z])(uv|uvs|st|tcoords?|texcoords?)([^a-z]|$)|texture", re.I)


def is_uv_name(name: str) -> bool:
    """True for names like 'uv', 'UVMap', 'Texture Coordinates', 'TCoords', 'texcoord_0'."""
    return bool(_UV_NAME.search(name))


def add_array(structure: Structure, name: str, values: Any, defined_on: str,
              enabled: bool = False) -> str | None:
    """Add ``values`` as the quantity its shape says; returns the kind added or None."""
    arr = np.asarray(values)
    if arr.dtype == object or arr.dtype.kind not in "biuf" or arr.ndim not in (1, 2):
        return _skip(structure, name, arr, "not a numeric 1D/2D array")
    if arr.shape[0] != structure.element_count(defined_on):
        return _skip(structure, name, arr, f"its length does not match the {defined_on}")
    if arr.dtype.kind == "b":
        arr = arr.astype(np.float32)
    width = 1 if arr.ndim == 1 else arr.shape[1]
    if width == 1:
        structure.add_scalar_quantity(name, arr.reshape(-1), defined_on=defined_on,
                                      enabled=enabled)
        return "scalar"
    if width in (3, 4) and arr.dtype == np.uint8:
        structure.add_color_quantity(name, arr, defined_on=defined_on, enabled=enabled)
        return "color"
    if width == 3:
        if not np.isfinite(arr).all():
            return _skip(structure, name, arr, "vectors must be finite")
        structure.add_vector_quantity(name, arr, defined_on=defined_on, enabled=enabled)
        return "vector"
    if width == 2 and is_uv_name(name) and defined_on in ("vertices", "corners") \
            and hasattr(structure, "add_parameterization_quantity"):
        structure.add_parameterization_quantity(name, arr, defined_on=defined_on,
                                                enabled=enabled)
        return "parameterization"
    return _skip(structure, name, arr, "no quantity kind takes this shape")


def add_arrays(structure: Structure, arrays: Any, defined_on: str,
               active: str | None = None) -> None:
    """Add every entry of a name -> array mapping; the ``active`` one is enabled."""
    for name, values in dict(arrays).items():
        add_array(structure, str(name), values, defined_on, enabled=(name == active))


def _skip(structure: Structure, name: str, arr: np.ndarray, why: str) -> None:
    warnings.warn(f"sciscope.register: array {name!r} ({arr.shape}, {arr.dtype}) on "
                  f"'{structure.name}' was not mapped to a quantity: {why}", stacklevel=3)
    return None
