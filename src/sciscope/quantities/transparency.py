"""Transparency quantities: an opacity per element that multiplies the structure's alpha.

Not color-defining (``dominant = False``): one transparency quantity can be shown beside
the one color quantity of a structure. At most one transparency quantity is enabled per
structure; enabling one hides the previous one (and replaces a scalar set by
``set_transparency_quantity``). While one is shown the structure draws in
the transparent pass, as polyscope 2 does.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.options import Options, option
from ..core.validation import as_array, check_bool
from .base import Quantity


@dataclass(eq=False, repr=False)
class TransparencyOptions(Options):
    """Options of a transparency quantity."""

    enabled: bool = option(False, doc="applied to the structure")


def _check_alpha(values: Any, count: int) -> np.ndarray:
    arr = as_array("values", values, (None,), np.float32, count=count)
    if arr.size and (arr.min() < 0.0 or arr.max() > 1.0):
        raise ValueError("'values' transparencies must lie in [0, 1], "
                         f"got range [{arr.min()}, {arr.max()}]")
    arr.setflags(write=False)
    return arr


class TransparencyQuantity(Quantity):
    """An opacity in [0, 1] per element (1 opaque); finite values only."""

    kind = "transparency"
    dominant = False
    options_class: type[TransparencyOptions] = TransparencyOptions

    def __init__(self, structure, name: str, values: Any, defined_on: str, count: int):
        values = _check_alpha(values, count)
        super().__init__(structure, name, defined_on, self.options_class())
        self.values = values

    def set_enabled(self, enabled: bool = True) -> None:
        """Apply or lift this transparency; enabling it lifts any other one."""
        enabled = check_bool("enabled", enabled)
        if enabled:
            for other in self.structure.quantities.values():
                if other is not self and isinstance(other, TransparencyQuantity):
                    other.options.set("enabled", False)
            # It replaces a scalar set by set_transparency_quantity, if any.
            options = self.structure.options
            if getattr(options, "transparency_quantity", None) is not None:
                options.set("transparency_quantity", None)
        self.options.set("enabled", enabled)
        if enabled:  # polyscope: per-element transparency turns mode 'none' into 'pretty'
            from ..core.scene import scene

            if scene.options.transparency_mode == "none":
                scene.options.set("transparency_mode", "pretty")

    def update_values(self, values: Any) -> None:
        """Replace the opacities (same element count)."""
        self.values = _check_alpha(values, self.values.shape[0])
        self.data_version += 1
