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
from ..core.validation import as_array, check_bool, check_enum, check_name, check_number
from .base import Quantity
from .color import ColorOptions, normalize_colors, unpremultiply
from .scalar import ScalarOptions, ScalarQuantity

ImageOrigin = Literal["upper_left", "lower_left"]


@dataclass(eq=False, repr=False)
class ImageOptions(ScalarOptions):
    """Options of a scalar image quantity."""

    show_fullscreen: bool = option(False, doc="fill the window with the image")
    show_in_imgui_window: bool = option(True, doc="shown in a UI window of its own")
    show_in_camera_billboard: bool = option(
        False, doc="camera views: drawn on the image plane of the frustum")
    transparency: float = option(1.0, doc="opacity of the fullscreen and billboard image",
                                 range=(0.0, 1.0))


@dataclass(eq=False, repr=False)
class ColorImageOptions(ColorOptions):
    """Options of a color image quantity."""

    show_fullscreen: bool = option(False, doc="fill the window with the image")
    show_in_imgui_window: bool = option(True, doc="shown in a UI window of its own")
    show_in_camera_billboard: bool = option(
        False, doc="camera views: drawn on the image plane of the frustum")
    transparency: float = option(1.0, doc="opacity of the fullscreen and billboard image",
                                 range=(0.0, 1.0))


#: keyword options every image kind takes (render images: their own, render_image.py)
_IMAGE_SETTERS = ("show_fullscreen", "show_in_imgui_window", "show_in_camera_billboard",
                  "transparency")


def _origin(image_origin: str) -> str:
    return check_enum("image_origin", image_origin, ImageOrigin)


def to_top_first(arr: np.ndarray, origin: str) -> np.ndarray:
    """Rows given in ``origin`` order as stored, row 0 at the top (the flip is its own
    inverse, so it also turns stored rows back into the user's order)."""
    return np.ascontiguousarray(arr[::-1]) if origin == "lower_left" else arr


def pixels_key(q) -> tuple:
    """What an image quantity's shown pixels depend on (its values arrays are replaced,
    never edited, and each replacement is a new data version)."""
    if isinstance(q, ScalarImageQuantity):
        o = q.options
        return (id(q.values), q.data_version, o.cmap, tuple(np.ravel(o.vminmax)),
                tuple(o.missing_color))
    return (id(q.values), q.data_version, q.is_premultiplied)


def _on_camera_view(host) -> bool:
    return getattr(host, "type_name", None) == "Camera View"


class _ImageMixin:
    kind_suffix = "image"
    dominant = False

    def _image_defaults(self) -> None:
        """Camera views show their images on the frustum rather than in a window."""
        if _on_camera_view(self.structure) and not getattr(self, "render_image", False):
            self.options.set("show_in_camera_billboard", True, user=False)
            self.options.set("show_in_imgui_window", False, user=False)

    def set_show_fullscreen(self, val: bool) -> None:
        """Draw the image over the whole window (stretched to it, blended with
        ``transparency``). Turning it on for an enabled image disables the other enabled
        images shown fullscreen, as in polyscope."""
        val = check_bool("val", val)
        if val and self.is_enabled():
            _disable_other_fullscreen(self)
        self.options.set("show_fullscreen", val)

    def get_show_fullscreen(self) -> bool:
        return bool(self.options.show_fullscreen)

    def set_show_in_imgui_window(self, val: bool) -> None:
        """Show the image in a UI window of its own (default: on, off for camera views)."""
        self.options.set("show_in_imgui_window", check_bool("val", val))

    def get_show_in_imgui_window(self) -> bool:
        return bool(self.options.show_in_imgui_window)

    def set_show_in_camera_billboard(self, val: bool) -> None:
        """Draw the image on the image rectangle of its camera view's frustum (default on
        for camera views). Other structures have no frustum: the value stays False."""
        val = check_bool("val", val)
        self.options.set("show_in_camera_billboard", val and _on_camera_view(self.structure))

    def get_show_in_camera_billboard(self) -> bool:
        return bool(self.options.show_in_camera_billboard)

    def set_transparency(self, val: float) -> None:
        """Opacity in [0, 1] of the fullscreen and billboard image (the UI window shows
        the image opaque)."""
        self.options.set("transparency", check_number("val", val, low=0.0, high=1.0))

    def get_transparency(self) -> float:
        return float(self.options.transparency)

    @property
    def shape(self) -> tuple[int, int]:
        """(height, width) in pixels."""
        return self.height, self.width


class ScalarImageQuantity(_ImageMixin, ScalarQuantity):
    """An (H, W) scalar image, shown through a colormap."""

    kind = "scalar_image"
    options_class = ImageOptions
    _KWARG_SETTERS = ScalarQuantity._KWARG_SETTERS + _IMAGE_SETTERS

    def __init__(self, structure, name: str, values: Any, image_origin: str = "upper_left",
                 datatype: str = "standard"):
        origin = _origin(image_origin)
        img = as_array("values", values, (None, None), np.float32, finite=False)
        self.height, self.width = img.shape
        img = to_top_first(img, origin)
        super().__init__(structure, name, img.reshape(-1), "image", img.size, datatype)
        self.image_origin = origin
        self._image_defaults()

    def update_values(self, values: Any) -> None:
        """Replace the pixels: an (H, W) array of the same size, rows in the image's
        origin order as at creation."""
        img = as_array("values", values, (self.height, self.width), np.float32, finite=False)
        super().update_values(to_top_first(img, self.image_origin).reshape(-1))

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
    _KWARG_SETTERS = ("is_premultiplied",) + _IMAGE_SETTERS

    def __init__(self, structure, name: str, values: Any, channels: int,
                 image_origin: str = "upper_left", is_premultiplied: bool = False):
        origin = _origin(image_origin)
        arr = as_array("values", values, (None, None, channels), np.float32)
        self.height, self.width = arr.shape[:2]
        super().__init__(structure, name, "image", self.options_class())
        self.image_origin = origin
        self.has_alpha = channels == 4
        self._set_pixels(values)
        self.is_premultiplied = check_bool("is_premultiplied", is_premultiplied)
        self._image_defaults()

    def update_values(self, values: Any) -> None:
        """Replace the pixels: an (H, W, channels) array of the same size (floats in [0, 1]
        or uint8), rows in the image's origin order as at creation."""
        as_array("values", values, (self.height, self.width, 4 if self.has_alpha else 3),
                 np.float32)
        self._set_pixels(values)
        self.data_version += 1

    def _set_pixels(self, values: Any) -> None:
        """``values`` ((H, W, channels), rows in origin order, their shape checked) as
        top-first RGBA."""
        channels = 4 if self.has_alpha else 3
        raw = np.asarray(values)  # keeps uint8 input recognizable for normalize_colors
        flat = normalize_colors(raw.reshape(-1, channels), self.height * self.width)
        self.values = to_top_first(flat.reshape(self.height, self.width, 4),
                                    self.image_origin)
        self.values.setflags(write=False)

    def set_is_premultiplied(self, val: bool) -> None:
        """Whether the RGB of the pixels was already multiplied by their alpha (divided
        by it for display; RGB images, alpha 1, look the same either way)."""
        self.is_premultiplied = check_bool("is_premultiplied", val)

    def get_is_premultiplied(self) -> bool:
        return self.is_premultiplied

    def to_rgba(self) -> np.ndarray:
        """(H, W, 4) float32 RGBA in [0, 1], row 0 at the top, straight (not premultiplied)."""
        return unpremultiply(self.values) if self.is_premultiplied else self.values.copy()


def make_image_quantity(host, kind: str, name: str, values: Any, where: str,
                        options: dict) -> Quantity:
    """Build and configure an image quantity (nothing attached until it is all valid)."""
    check_name("name", name)
    origin = options.pop("image_origin", "upper_left")
    if kind == "scalar":
        q = ScalarImageQuantity(host, name, values, origin, options.pop("datatype", "standard"))
    else:
        q = ColorImageQuantity(host, name, values, 3 if kind == "color" else 4, origin)
    enabled = q._configure(options, where)
    return host._attach(q, enabled)


def _shown_hosts():
    """Floating images, then every registered structure."""
    from ..core.scene import scene

    return [floating_images, *scene.registry]


def _disable_other_fullscreen(keep: Quantity) -> None:
    for host in _shown_hosts():
        for q in host.quantities.values():
            if q is not keep and isinstance(q, _ImageMixin) and q.is_enabled() and \
                    q.options.show_fullscreen and not getattr(q, "render_image", False):
                q.set_enabled(False)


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
