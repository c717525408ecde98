"""``add_distance_quantity`` and ``add_transparency_quantity``, shared by structures.

A mixin of :class:`~sciscope.structures.structure.Structure`; each structure type says
where these quantities may live (``distance_locations``, ``transparency_locations``).
"""

from __future__ import annotations

from typing import Any, ClassVar

from ..core.validation import check_name
from ..quantities import DistanceQuantity, TransparencyQuantity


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

    def transparency_quantity(self) -> TransparencyQuantity | None:
        """The enabled transparency quantity, if any."""
        for q in self.quantities.values():
            if isinstance(q, TransparencyQuantity) and q.is_enabled():
                return q
        return None
