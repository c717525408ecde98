"""Public transformation gizmo functions, with polyscope 2.5's names.

A gizmo is a named transform with ImGuizmo handles in the UI, not tied to any structure
(structures have their own: ``set_transform_gizmo_enabled``). The data lives in
core/transformation_gizmo.py; ui/gizmo.py draws it.
"""

from __future__ import annotations

from typing import Any

from .core import transformation_gizmo as _tg
from .core.transformation_gizmo import TransformationGizmo


def add_transformation_gizmo(name: str | None = None,
                             transform: Any = None) -> TransformationGizmo:
    """Add a free-standing transformation gizmo and return it (enabled).

    ``transform`` is its initial 4x4 matrix (identity by default); read the edited matrix
    with ``get_transform()`` (e.g. in the user callback). ``name`` defaults to
    ``"Transformation Gizmo N"``.

    Raises
    ------
    ValueError
        A name already taken, or a non-invertible transform.
    TypeError
        A name that is not a non-empty string.
    """
    return _tg.add(name, transform)


def get_transformation_gizmo(name: str) -> TransformationGizmo:
    """The gizmo named ``name``; ValueError if there is none."""
    return _tg.resolve(name)


def remove_transformation_gizmo(gizmo: Any) -> None:
    """Remove a gizmo, given by name or as the object; ValueError if it is not there."""
    del _tg.gizmos[_tg.resolve(gizmo).get_name()]


def remove_all_transformation_gizmos() -> None:
    _tg.gizmos.clear()


def get_all_transformation_gizmos() -> list[TransformationGizmo]:
    return list(_tg.gizmos.values())
