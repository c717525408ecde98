"""Color quantities: an RGB or RGBA color per element."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.options import Options, option
from ..core.validation import as_array
from .base import Quantity


@dataclass
class ColorOptions(Options):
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


class ColorQuantity(Quantity):
    """A color per element (RGB, or RGBA whose alpha sets per-element opacity)."""

    kind = "color"
    options_class: type[ColorOptions] = ColorOptions

    def __init__(self, structure, name: str, values: Any, defined_on: str, count: int):
        super().__init__(structure, name, defined_on, self.options_class())
        self.values = normalize_colors(values, count)
        self.values.setflags(write=False)
        self.has_alpha = np.asarray(values).shape[-1] == 4

    def update_values(self, values: Any) -> None:
        """Replace the colors (same element count)."""
        self.values = normalize_colors(values, self.values.shape[0])
        self.values.setflags(write=False)
        self.data_version += 1
