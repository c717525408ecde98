"""Free-standing transformation gizmos (polyscope 2.5's ``add_transformation_gizmo``).

Data only (numpy, no imgui, no wgpu): a named 4x4 transform and an enabled flag. The UI
(ui/gizmo.py) draws every enabled gizmo with ImGuizmo, as it does structures' gizmos, and a
drag writes the new matrix back through :meth:`TransformationGizmo.set_transform`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .validation import as_array, check_bool, check_name, check_number


def _check_transform(transform: Any) -> np.ndarray:
    mat = as_array("transform", transform, (4, 4), np.float64)
    if abs(np.linalg.det(mat[:3, :3])) < 1e-300:
        raise ValueError("'transform' must be invertible")
    return mat.copy()


class TransformationGizmo:
    """A gizmo with its own transform; get it from :func:`sciscope.add_transformation_gizmo`."""

    def __init__(self, name: str, transform: np.ndarray):
        self._name = name
        self._transform = transform
        self._enabled = True
        # which handles the UI draws, and how (see ui/gizmo.py)
        self._allow = {"translation": True, "rotation": True, "scaling": True,
                       "nonuniform_scaling": False}
        self._local = False
        self._scale = 1.0

    def __repr__(self) -> str:
        return f"TransformationGizmo({self._name!r})"

    def get_name(self) -> str:
        return self._name

    def set_transform(self, transform: Any) -> None:
        """Set the 4x4 matrix the gizmo shows and edits (must be invertible)."""
        self._transform = _check_transform(transform)

    def get_transform(self) -> np.ndarray:
        return self._transform.copy()

    def set_position(self, position: Any) -> None:
        """Move the gizmo's origin to ``position``, keeping its rotation and scale."""
        p = as_array("position", position, (3,), np.float64)
        self._transform[:3, 3] = p

    def get_position(self) -> np.ndarray:
        return self._transform[:3, 3].copy()

    def set_enabled(self, enabled: bool) -> None:
        """Show (True, default) or hide the gizmo in the UI."""
        self._enabled = check_bool("enabled", enabled)

    def get_enabled(self) -> bool:
        return self._enabled

    def set_allow_translation(self, val: bool) -> None:
        """Draw the arrows that move the transform (default True)."""
        self._allow["translation"] = check_bool("val", val)

    def get_allow_translation(self) -> bool:
        return self._allow["translation"]

    def set_allow_rotation(self, val: bool) -> None:
        """Draw the rings that rotate the transform (default True)."""
        self._allow["rotation"] = check_bool("val", val)

    def get_allow_rotation(self) -> bool:
        return self._allow["rotation"]

    def set_allow_scaling(self, val: bool) -> None:
        """Draw the handles that scale the transform (default True): one uniform scale
        handle, or one per axis with :meth:`set_allow_nonuniform_scaling`."""
        self._allow["scaling"] = check_bool("val", val)

    def get_allow_scaling(self) -> bool:
        return self._allow["scaling"]

    def set_allow_nonuniform_scaling(self, val: bool) -> None:
        """Scale each axis on its own handle instead of all three together (default
        False); has an effect only while scaling is allowed."""
        self._allow["nonuniform_scaling"] = check_bool("val", val)

    def get_allow_nonuniform_scaling(self) -> bool:
        return self._allow["nonuniform_scaling"]

    def set_interact_in_local_space(self, val: bool) -> None:
        """Align the handles with the transform's own axes (True) or the world's (False,
        default)."""
        self._local = check_bool("val", val)

    def get_interact_in_local_space(self) -> bool:
        return self._local

    def set_gizmo_scale(self, val: float) -> None:
        """Size of the drawn handles relative to the default (1.0); must be positive."""
        self._scale = check_number("val", val, low=0.0, low_open=True)

    def get_gizmo_scale(self) -> float:
        return self._scale

    def build_inline_transform_ui(self) -> None:
        """Draw, in the imgui window being built (a user callback), fields that edit the
        transform as translation, rotation (degrees) and scale, and a reset button."""
        from ..ui.gizmo import build_inline_transform_ui

        build_inline_transform_ui(self)

    def remove(self) -> None:
        """Remove this gizmo (as :func:`sciscope.remove_transformation_gizmo`)."""
        if gizmos.get(self._name) is self:
            del gizmos[self._name]


#: name -> gizmo, in the order they were added
gizmos: dict[str, TransformationGizmo] = {}


def add(name: str | None, transform: Any) -> TransformationGizmo:
    """Create and register a gizmo (see :func:`sciscope.add_transformation_gizmo`)."""
    if name is None:
        i = len(gizmos)
        while f"Transformation Gizmo {i}" in gizmos:
            i += 1
        name = f"Transformation Gizmo {i}"
    name = check_name("name", name)
    if name in gizmos:
        raise ValueError(f"'name': a transformation gizmo named {name!r} already exists")
    mat = np.eye(4) if transform is None else _check_transform(transform)
    gizmo = TransformationGizmo(name, mat)
    gizmos[name] = gizmo
    return gizmo


def resolve(gizmo: Any) -> TransformationGizmo:
    """A gizmo given by name or as the object; ValueError if it is not registered."""
    name = gizmo.get_name() if isinstance(gizmo, TransformationGizmo) else gizmo
    if not isinstance(name, str):
        raise TypeError(f"'gizmo' must be a name or a TransformationGizmo, got {gizmo!r}")
    found = gizmos.get(name)
    if found is None or (isinstance(gizmo, TransformationGizmo) and found is not gizmo):
        raise ValueError(f"'gizmo': no transformation gizmo named {name!r}")
    return found
