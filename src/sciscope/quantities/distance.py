"""Distance quantities: scalars drawn with distance stripes, as polyscope 2 does them.

A distance quantity is a :class:`ScalarQuantity` with datatype 'magnitude' ('symmetric'
when signed) whose isolines are on by default, as alternating stripes whose period is a
length (``stripe_size``, relative to the scene length scale unless told otherwise)
rather than a fraction of the value range. Renderers draw it through the scalar path.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..core.options import option
from ..core.validation import check_bool, check_number
from .scalar import ScalarOptions, ScalarQuantity


@dataclass(eq=False, repr=False)
class DistanceOptions(ScalarOptions):
    """Options of a distance quantity: a scalar with stripes."""

    isolines_enabled: bool = option(True, doc="distance stripes")
    stripe_size: float = option(0.02, doc="width of one stripe (a length)")
    stripe_size_relative: bool = option(True, doc="stripe_size is relative to the length scale")


class DistanceQuantity(ScalarQuantity):
    """A distance per element (non-negative unless ``signed``), drawn with stripes."""

    kind = "distance"
    options_class = DistanceOptions
    _KWARG_SETTERS = ScalarQuantity._KWARG_SETTERS + ("stripe_size",)

    def __init__(self, structure, name: str, values: Any, defined_on: str, count: int,
                 signed: bool = False):
        self.signed = check_bool("signed", signed)
        super().__init__(structure, name, values, defined_on, count,
                         "symmetric" if self.signed else "magnitude")

    def _configure(self, kwargs: dict[str, Any], where: str) -> bool | None:
        relative = kwargs.pop("stripe_size_relative", None)
        if relative is not None:
            self.options.set("stripe_size_relative", check_bool("stripe_size_relative", relative))
        return super()._configure(kwargs, where)

    def set_stripe_size(self, size: float, relative: bool | None = None) -> None:
        """Width of one stripe; relative to the length scale unless ``relative=False``."""
        value = check_number("stripe_size", size, low=0.0, low_open=True)
        if relative is not None:
            self.options.set("stripe_size_relative", check_bool("relative", relative))
        self.options.set("stripe_size", value)

    def get_stripe_size(self) -> float:
        return self.options.stripe_size

    def effective_isoline_period(self, length_scale: float = 1.0) -> float:
        """The stripe width in value (distance) units."""
        o = self.options
        if o.isoline_period is not None:  # set_isoline_period was called: value units
            return super().effective_isoline_period(length_scale)
        return o.stripe_size * length_scale if o.stripe_size_relative else o.stripe_size
