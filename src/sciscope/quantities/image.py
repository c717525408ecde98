"""Image quantities: (H, W) scalar and (H, W, 3|4) color images, floating or on a camera view.

They are not drawn on geometry (``dominant`` is False); :meth:`to_rgba` gives the image as
shown (colormapped for scalars), which the UI displays and tests read headless.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal

import numpy as np

from ..core.colormaps import colormap_table
from ..core.options import option
from ..core.validation import as_array, check_enum, check_name
from .base import Quantity
from .color import ColorOptions, normalize_colors
from .scalar import ScalarOptions, ScalarQuantity

ImageOrigin = Literal["upper_left", "lower_left"]


@dataclass
class ImageOptions(ScalarOptions):
    show_fullscreen: bool = option(False, doc="fill the window with the image")


@dataclass
class ColorImageOptions(ColorOptions):
    show_fullscreen: bool = option(False, doc="fill the window with the image")


def _origin(image_origin: str) -> str:
    return check_enum("image_origin", image_origin, ImageOrigin)


def _to_top_first(arr: np.ndarray, origin: str) -> np.ndarray:
    """Images are stored with row 0 at the top."""
    return np.ascontiguousarray(arr[::-1]) if origin == "lower_left" else arr


class _ImageMixin:
    kind_suffix = "image"
    dominant = False

    def set_show_fullscreen(self, val: bool) -> None:
        from ..core.validation import check_bool

        self.options.set("show_fullscreen", check_bool("val", val))

    def get_show_fullscreen(self) -> bool:
        return bool(self.options.show_fullscreen)

    @property
    def shape(self) -> tuple[int, int]:
        """(height, width) in pixels."""
        return self.height, self.width


class ScalarImageQuantity(_ImageMixin, ScalarQuantity):
    """An (H, W) scalar image, shown through a colormap."""

    kind = "scalar_image"
    options_class = ImageOptions
    _KWARG_SETTERS = ScalarQuantity._KWARG_SETTERS + ("show_fullscreen",)

    def __init__(self, structure, name: str, values: Any, image_origin: str = "upper_left",
                 datatype: str = "standard"):
        origin = _origin(image_origin)
        img = as_array("values", values, (None, None), np.float32, finite=False)
        self.height, self.width = img.shape
        img = _to_top_first(img, origin)
        super().__init__(structure, name, img.reshape(-1), "image", img.size, datatype)
        self.image_origin = origin

    def to_rgba(self) -> np.ndarray:
        """(H, W, 4) float32 RGBA in [0, 1] (sRGB), row 0 at the top: the image as shown."""
        table = colormap_table(self.options.cmap)
        lo, hi = self.options.vminmax
        t = (self.values.astype(np.float64) - lo) / ((hi - lo) or 1.0)
        idx = np.clip(np.round(np.nan_to_num(t) * (len(table) - 1)), 0, len(table) - 1)
        out = table[idx.astype(np.int64)].copy()
        missing = ~np.isfinite(self.values)
        out[missing, :3] = self.options.missing_color
        out[missing, 3] = 1.0
        return out.reshape(self.height, self.width, 4)


class ColorImageQuantity(_ImageMixin, Quantity):
    """An (H, W, 3) color image or an (H, W, 4) one with alpha (floats in [0, 1] or uint8)."""

    kind = "color_image"
    options_class = ColorImageOptions
    _KWARG_SETTERS = ("show_fullscreen",)

    def __init__(self, structure, name: str, values: Any, channels: int,
                 image_origin: str = "upper_left", is_premultiplied: bool = False):
        origin = _origin(image_origin)
        arr = as_array("values", values, (None, None, channels), np.float32)
        self.height, self.width = arr.shape[:2]
        raw = np.asarray(values)  # keeps uint8 input recognizable for normalize_colors
        flat = normalize_colors(raw.reshape(-1, channels), self.height * self.width)
        super().__init__(structure, name, "image", self.options_class())
        self.values = _to_top_first(flat.reshape(self.height, self.width, 4), origin)
        self.values.setflags(write=False)
        self.image_origin = origin
        self.has_alpha = channels == 4
        self.is_premultiplied = bool(is_premultiplied)

    def to_rgba(self) -> np.ndarray:
        """(H, W, 4) float32 RGBA in [0, 1], row 0 at the top, straight (not premultiplied)."""
        out = self.values.copy()
        if self.is_premultiplied:
            a = np.maximum(out[..., 3:], 1e-8)
            out[..., :3] = np.where(out[..., 3:] > 0, out[..., :3] / a, 0.0)
        return out


def make_image_quantity(host, kind: str, name: str, values: Any, where: str,
                        options: dict) -> Quantity:
    """Build and configure an image quantity (nothing attached until it is all valid)."""
    check_name("name", name)
    origin = options.pop("image_origin", "upper_left")
    if kind == "scalar":
        q = ScalarImageQuantity(host, name, values, origin, options.pop("datatype", "standard"))
    else:
        prem = options.pop("is_premultiplied", False)
        q = ColorImageQuantity(host, name, values, 3 if kind == "color" else 4, origin, prem)
    enabled = q._configure(options, where)
    return host._attach(q, enabled)


class FloatingImages:
    """Polyscope's floating quantities: images that belong to no structure."""

    name = "floating images"

    def __init__(self):
        self._quantities: dict[str, Quantity] = {}
        self.version = 0

    @property
    def quantities(self):
        return MappingProxyType(self._quantities)

    def _attach(self, q: Quantity, enabled: bool) -> Quantity:
        self._quantities[q.name] = q
        q.options.set("enabled", bool(enabled))
        self.version += 1
        return q

    def _make_dominant(self, quantity: Quantity) -> None:
        """Images do not compete for a structure's color."""

    def get_quantity(self, name: str) -> Quantity:
        if name not in self._quantities:
            raise ValueError(f"no floating quantity named {name!r}")
        return self._quantities[name]

    def has_quantity(self, name: str) -> bool:
        return name in self._quantities

    def remove_quantity(self, name: str, error_if_absent: bool = False) -> None:
        if name not in self._quantities:
            if error_if_absent:
                raise ValueError(f"no floating quantity named {name!r}")
            return
        del self._quantities[name]
        self.version += 1

    def remove_all_quantities(self) -> None:
        self._quantities.clear()
        self.version += 1


#: the scene's floating quantities (``sciscope.add_scalar_image_quantity`` and friends)
floating_images = FloatingImages()
