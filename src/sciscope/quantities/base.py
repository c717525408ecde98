"""The quantity base class shared by every kind."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..core.options import Options
from ..core.validation import check_bool

if TYPE_CHECKING:
    from ..structures.structure import Structure


class Quantity:
    """Values attached to one location of a structure (its points, vertices, faces...).

    Subclasses define ``kind`` and whether they define the structure's color
    (``dominant``): at most one such quantity is enabled per structure.
    """

    kind: str = "quantity"
    dominant: bool = True
    #: True for quantities with geometry of their own (arrows...), drawn by a render drawer
    draws_itself: bool = False
    #: default options (palette picks) a quantity replacing one of its kind keeps
    kept_defaults: tuple[str, ...] = ()

    def __init__(self, structure: Structure, name: str, defined_on: str, options: Options):
        self.structure = structure
        self.name = name
        self.defined_on = defined_on
        self.options = options
        self.data_version = 0

    @property
    def sample_location(self) -> str:
        """The location whose values the renderer interpolates (texture maps: their UVs')."""
        return self.defined_on

    # --- enabling ---------------------------------------------------------------------
    def set_enabled(self, enabled: bool = True) -> None:
        """Show or hide this quantity; enabling a color quantity hides the previous one."""
        enabled = check_bool("enabled", enabled)
        if enabled and self.dominant:
            self.structure._make_dominant(self)
        self.options.set("enabled", enabled)

    def is_enabled(self) -> bool:
        return bool(self.options.enabled)

    def remove(self) -> None:
        """Remove this quantity from its structure."""
        self.structure.remove_quantity(self.name)

    # --- helpers for subclasses -------------------------------------------------------
    def _configure(self, kwargs: dict[str, Any], where: str) -> bool | None:
        """Apply polyscope-style keyword options through the public setters.

        Runs before the quantity is attached, so a bad option leaves the structure as it
        was. Returns the requested ``enabled`` state, applied once attached.
        """
        from ..core.validation import check_no_extra_kwargs

        kwargs = {k: v for k, v in kwargs.items() if v is not None}  # None: not given
        enabled = kwargs.pop("enabled", None)
        if enabled is not None:
            enabled = check_bool("enabled", enabled)
        for key in self._KWARG_SETTERS:
            if key in kwargs:
                getattr(self, f"set_{key}")(kwargs.pop(key))
        check_no_extra_kwargs(where, kwargs)
        return enabled

    _KWARG_SETTERS: tuple[str, ...] = ()

    def __repr__(self) -> str:
        return (
            f"<{type(self).__name__} '{self.name}' on {self.defined_on} "
            f"of '{self.structure.name}'>"
        )
