"""Color quantities: an RGB or RGBA color per element."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.options import Options, option
from ..core.validation import as_array, check_bool
from .base import Quantity


@dataclass(eq=False, repr=False)
class ColorOptions(Options):
    """Options of a color quantity."""

    enabled: bool = option(False, doc="drawn on the structure")


def normalize_colors(values: Any, count: int) -> np.ndarray:
    """(n, 3|4) floats in [0, 1] or uint8 -> (n, 4) float32 RGBA, sRGB-encoded."""
    raw = np.asarray(values) if not isinstance(values, (str, bytes)) else values
    arr = as_array("values", raw, (None, (3, 4)), np.float32, count=count)
    if isinstance(raw, np.ndarray) and raw.dtype == np.uint8:
        arr = arr / 255.0
    elif arr.size and (arr.min() < 0.0 or arr.max() > 1.0):
        raise ValueError(
            "'values' colors must be floats in [0, 1] or uint8 in [0, 255], "
            f"got range [{arr.min()}, {arr.max()}]"
        )
    if arr.shape[1] == 3:
        arr = np.concatenate([arr, np.ones((arr.shape[0], 1), np.float32)], axis=1)
    return np.ascontiguousarray(arr, dtype=np.float32)


def unpremultiply(rgba: np.ndarray) -> np.ndarray:
    """(..., 4) RGBA whose RGB was multiplied by alpha -> straight RGBA (a copy).

    Fully transparent pixels get black RGB; an RGB above its alpha (not really
    premultiplied) is clipped to 1.
    """
    out = np.array(rgba, dtype=np.float32, copy=True)
    alpha = out[..., 3:]
    with np.errstate(divide="ignore", invalid="ignore"):
        rgb = np.where(alpha > 0.0, out[..., :3] / np.where(alpha > 0.0, alpha, 1.0), 0.0)
    out[..., :3] = np.minimum(rgb, 1.0)
    return out


class ColorQuantity(Quantity):
    """A color per element (RGB, or RGBA whose alpha sets per-element opacity).

    ``values`` holds the colors drawn: straight RGBA, un-premultiplied when the quantity
    was given premultiplied colors (``is_premultiplied``).
    """

    kind = "color"
    options_class: type[ColorOptions] = ColorOptions
    _KWARG_SETTERS: tuple[str, ...] = ("is_premultiplied",)

    def __init__(self, structure, name: str, values: Any, defined_on: str, count: int):
        super().__init__(structure, name, defined_on, self.options_class())
        self.is_premultiplied = False
        self._set_colors(normalize_colors(values, count))
        self.has_alpha = np.asarray(values).shape[-1] == 4

    def _set_colors(self, given: np.ndarray) -> None:
        """Keep the colors as given; ``values`` are those drawn."""
        self._given = given
        self.values = unpremultiply(given) if self.is_premultiplied else given
        self.values.setflags(write=False)

    def update_values(self, values: Any) -> None:
        """Replace the colors (same element count)."""
        self._set_colors(normalize_colors(values, self.values.shape[0]))
        self.data_version += 1

    def set_is_premultiplied(self, val: bool) -> None:
        """Whether the RGB of RGBA colors was already multiplied by their alpha; such
        colors are divided by alpha before drawing. RGB colors (alpha 1) stay as given."""
        val = check_bool("is_premultiplied", val)
        if val != self.is_premultiplied:
            self.is_premultiplied = val
            self._set_colors(self._given)
            self.data_version += 1

    def get_is_premultiplied(self) -> bool:
        return self.is_premultiplied
