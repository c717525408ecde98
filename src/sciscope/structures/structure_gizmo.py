"""A structure's own transformation gizmo, as polyscope's ``get_transformation_gizmo``.

The gizmo object is a view of the structure: its transform is the structure's transform
and enabling it is ``set_transform_gizmo_enabled``, so the UI (ui/gizmo.py) draws it as
it draws every structure gizmo and a drag edits the structure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.transformation_gizmo import TransformationGizmo
from ..core.validation import as_array

if TYPE_CHECKING:
    from .structure import Structure


class StructureTransformGizmo(TransformationGizmo):
    """The gizmo of one structure; get it from ``structure.get_transformation_gizmo()``."""

    def __init__(self, structure: Structure):
        super().__init__(f"{structure.type_name}#{structure.name}#transform_gizmo",
                         structure.options.transform)
        self.structure = structure

    def __repr__(self) -> str:
        return f"StructureTransformGizmo({self.structure.name!r})"

    def set_transform(self, transform: Any) -> None:
        """Set the structure's 4x4 object-to-world matrix (as ``structure.set_transform``)."""
        self.structure.set_transform(transform)

    def get_transform(self) -> np.ndarray:
        return self.structure.get_transform()

    def set_position(self, position: Any) -> None:
        """Move the structure's object-space origin to ``position``."""
        self.structure.set_position(as_array("position", position, (3,), np.float64))

    def get_position(self) -> np.ndarray:
        return self.structure.get_position()

    def set_enabled(self, enabled: bool) -> None:
        """Show or hide the handles on the structure (``set_transform_gizmo_enabled``)."""
        self.structure.set_transform_gizmo_enabled(enabled)

    def get_enabled(self) -> bool:
        return self.structure.get_transform_gizmo_enabled()

    def remove(self) -> None:
        """A structure's gizmo goes with its structure: this only hides it."""
        self.structure.set_transform_gizmo_enabled(False)
