"""``add_distance_quantity`` and per-element transparency, shared by structures.

A mixin of :class:`~sciscope.structures.structure.Structure`; each structure type says
where these quantities may live (``distance_locations``, ``transparency_locations``).
Per-element opacity comes from an enabled transparency quantity
(``add_transparency_quantity``) or, as in polyscope 2, from a scalar quantity named by
``set_transparency_quantity`` (structures whose options have a ``transparency_quantity``
field); at most one of the two applies.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..core.validation import check_name
from ..quantities import DistanceQuantity, Quantity, ScalarQuantity, TransparencyQuantity


class StyledQuantityMethods:
    """Distance and per-element transparency quantities."""

    #: where distance quantities may live; None: every location
    distance_locations: ClassVar[tuple[str, ...] | None] = None
    #: where transparency quantities may live (their renderer reads them there)
    transparency_locations: ClassVar[tuple[str, ...]] = ()

    def _user_order(self, defined_on: str, values: Any) -> Any:
        """Values given in the user's element order -> this structure's order.

        The identity, except where a structure lets users permute a location
        (surface mesh edges, halfedges and corners).
        """
        return values

    def _styled_location(self, defined_on: Any, allowed: tuple[str, ...], where: str) -> int:
        if not allowed:
            raise ValueError(f"{where}: a {self.type_name} has no such quantities")
        if not isinstance(defined_on, str) or defined_on not in allowed:
            raise ValueError(f"{where}: 'defined_on' must be one of {list(allowed)}, "
                             f"got {defined_on!r}")
        return self.element_count(defined_on)

    def add_distance_quantity(self, name: str, values: Any, defined_on: str | None = None,
                              signed: bool = False, **options: Any) -> DistanceQuantity:
        """Add (or replace) a distance: a scalar drawn with stripes of a fixed length.

        Parameters
        ----------
        name : str
            Quantity name; an existing quantity of that name is replaced.
        values : (n,) float
            One distance per element of ``defined_on`` (NaN: missing).
        defined_on : str, optional
            The structure's default location if None (surface meshes: 'vertices' only,
            as polyscope).
        signed : bool
            False: datatype 'magnitude' (range [0, max]); True: 'symmetric'.
        **options
            ``enabled``, ``vminmax``, ``cmap``, ``stripe_size`` (default 0.02),
            ``stripe_size_relative`` (default True: relative to the length scale), and
            the scalar options (``isolines_enabled``, ``isoline_darkness``...).

        Raises
        ------
        ValueError, TypeError
            Bad values, ``defined_on``, ``signed`` or option; nothing is changed.
        """
        check_name("name", name)
        loc = self.default_location if defined_on is None else defined_on
        allowed = self.locations if self.distance_locations is None else self.distance_locations
        count = self._styled_location(loc, allowed, "add_distance_quantity")
        q = DistanceQuantity(self, name, self._user_order(loc, values), loc, count, signed)
        enabled = q._configure(dict(options), "add_distance_quantity")
        return self._attach(q, enabled)

    def add_transparency_quantity(self, name: str, values: Any, defined_on: str | None = None,
                                  **options: Any) -> TransparencyQuantity:
        """Add (or replace) an opacity per element, multiplying the structure's alpha.

        Parameters
        ----------
        name : str
            Quantity name; an existing quantity of that name is replaced.
        values : (n,) float in [0, 1]
            1 is opaque, 0 invisible; n is the element count of ``defined_on``.
        defined_on : str, optional
            One of ``transparency_locations`` (default: the structure's default one).
            Vertex values interpolate across faces; face values are flat.
        **options
            ``enabled``. Shown beside the color quantity (it does not replace it);
            while enabled the structure draws in the transparent pass.

        Raises
        ------
        ValueError, TypeError
            Values outside [0, 1] or non-finite, wrong count, bad ``defined_on`` or an
            unknown option; nothing is changed.
        """
        check_name("name", name)
        loc = self.default_location if defined_on is None else defined_on
        count = self._styled_location(loc, self.transparency_locations,
                                      "add_transparency_quantity")
        q = TransparencyQuantity(self, name, self._user_order(loc, values), loc, count)
        enabled = q._configure(dict(options), "add_transparency_quantity")
        return self._attach(q, enabled)

    def transparency_quantity(self) -> Quantity | None:
        """What gives each element its opacity: the scalar quantity set by
        ``set_transparency_quantity``, else the enabled transparency quantity, else None."""
        name = getattr(self.options, "transparency_quantity", None)
        if name is not None and name in self.quantities:
            return self.quantities[name]
        for q in self.quantities.values():
            if isinstance(q, TransparencyQuantity) and q.is_enabled():
                return q
        return None


class ScalarTransparencyMethods:
    """polyscope 2's ``set_transparency_quantity``: a scalar quantity as per-element opacity.

    For structures whose options have a ``transparency_quantity`` field (the name).
    """

    def set_transparency_quantity(self, quantity_name: str) -> None:
        """Use the scalar quantity ``quantity_name`` as the opacity of each element.

        Its values (in [0, 1], 1 opaque) multiply the structure's transparency; the scalar
        need not be shown. Later value updates are clamped to [0, 1] when drawn. Any
        enabled transparency quantity is disabled, and transparency mode 'none' becomes
        'pretty' (as polyscope does).

        Raises
        ------
        ValueError
            No quantity of that name; not a scalar on one of ``transparency_locations``;
            values outside [0, 1] or NaN. Nothing is changed then.
        """
        check_name("quantity_name", quantity_name)
        q = self.quantities.get(quantity_name)
        if q is None:
            raise ValueError(f"'quantity_name': '{self.name}' has no quantity named "
                             f"{quantity_name!r}")
        if not isinstance(q, ScalarQuantity) or q.defined_on not in self.transparency_locations:
            raise ValueError(f"'quantity_name' {quantity_name!r} must be a scalar quantity on "
                             f"one of {list(self.transparency_locations)}, got a {q.kind} "
                             f"quantity on {q.defined_on!r}")
        vals = np.asarray(q.values)
        if vals.size and not (np.all(vals >= 0.0) and np.all(vals <= 1.0)):
            raise ValueError(f"'quantity_name' {quantity_name!r}: its values must lie in "
                             "[0, 1] without NaN to be used as transparencies")
        self._disable_transparency_quantities()
        self.options.set("transparency_quantity", quantity_name)
        from ..core.scene import scene

        if scene.options.transparency_mode == "none":
            scene.options.set("transparency_mode", "pretty")

    def get_transparency_quantity(self) -> str | None:
        """The name set by ``set_transparency_quantity``, or None."""
        return self.options.transparency_quantity

    def clear_transparency_quantity(self) -> None:
        """Stop per-element transparency: forget the scalar set by
        ``set_transparency_quantity`` and disable any enabled transparency quantity."""
        self.options.set("transparency_quantity", None)
        self._disable_transparency_quantities()

    def _disable_transparency_quantities(self) -> None:
        for q in self.quantities.values():
            if isinstance(q, TransparencyQuantity) and q.is_enabled():
                q.options.set("enabled", False)
