"""Render images: per-pixel depth (+ normals) and color that composite into the 3D scene.

``depth`` (H, W) is the distance from the scene camera along each pixel's view ray (world
units); ``inf`` marks empty pixels. Normals (H, W, 3) are world-space; without them the
image is lit as if facing the camera. The renderer (render/render_image.py) resamples the
image to the window (nearest pixel) and writes the depth, so geometry intersects it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.materials import check_material
from ..core.options import option
from ..core.validation import as_array, check_color, check_number
from .image import ColorImageOptions, ColorImageQuantity, ImageOptions, ScalarImageQuantity
from .scalar import ScalarQuantity

_RENDER_SETTERS = ("material", "transparency", "allow_fullscreen_compositing")


@dataclass(eq=False, repr=False)
class RenderScalarOptions(ImageOptions):
    """Options of a scalar render image."""

    material: str = option("clay", tier="pipeline", doc="matcap material")
    transparency: float = option(1.0, doc="opacity in [0, 1]", range=(0.0, 1.0))
    allow_fullscreen_compositing: bool = option(False, doc="accepted for polyscope parity")


@dataclass(eq=False, repr=False)
class RenderColorOptions(ColorImageOptions):
    """Options of a color render image."""

    material: str = option("clay", tier="pipeline", doc="matcap material")
    transparency: float = option(1.0, doc="opacity in [0, 1]", range=(0.0, 1.0))
    allow_fullscreen_compositing: bool = option(False, doc="accepted for polyscope parity")
    color: tuple[float, float, float] = option((0.6, 0.6, 0.6), doc="depth images: color")


def _depth_normals(depth: Any, normals: Any, origin: str):
    d = as_array("depth_values", depth, (None, None), np.float32, finite=False)
    if np.isnan(d).any() or (d < 0).any() or np.isneginf(d).any():
        raise ValueError("'depth_values' must be >= 0 or inf (empty pixels), without NaN")
    n = None
    if normals is not None:
        n = as_array("normal_values", normals, (d.shape[0], d.shape[1], 3), np.float32)
    if origin == "lower_left":
        d = d[::-1]
        n = None if n is None else n[::-1]
    d = np.ascontiguousarray(d)
    d.setflags(write=False)
    if n is not None:
        n = np.ascontiguousarray(n)
        n.setflags(write=False)
    return d, n


class _RenderImageMixin:
    """Depth, normals and the lit/unlit switch shared by the render image kinds."""

    render_image = True
    #: False for raw colors: shown as given, without lighting
    lit = True

    def _set_geometry(self, depth: np.ndarray, normals: np.ndarray | None) -> None:
        if depth.shape != (self.height, self.width):
            raise ValueError(f"'depth_values' has shape {depth.shape} but the image is "
                             f"{(self.height, self.width)}")
        self.depth, self.normals = depth, normals

    def set_material(self, mat: str) -> None:
        self.options.set("material", check_material("mat", mat))

    def get_material(self) -> str:
        return self.options.material

    def set_transparency(self, val: float) -> None:
        self.options.set("transparency", check_number("val", val, low=0.0, high=1.0))

    def get_transparency(self) -> float:
        return self.options.transparency

    def set_allow_fullscreen_compositing(self, val: bool) -> None:
        from ..core.validation import check_bool

        self.options.set("allow_fullscreen_compositing", check_bool("val", val))

    def surface_rgba(self) -> np.ndarray:
        """(H, W, 4) float32 sRGB base color, row 0 at the top."""
        return self.to_rgba()


class ScalarRenderImageQuantity(_RenderImageMixin, ScalarImageQuantity):
    kind = "scalar_render_image"
    options_class = RenderScalarOptions
    _KWARG_SETTERS = ScalarQuantity._KWARG_SETTERS + ("show_fullscreen",) + _RENDER_SETTERS

    def __init__(self, host, name, depth, normals, values, image_origin="upper_left",
                 datatype="standard"):
        super().__init__(host, name, values, image_origin, datatype)
        self._set_geometry(*_depth_normals(depth, normals, self.image_origin))


class ColorRenderImageQuantity(_RenderImageMixin, ColorImageQuantity):
    kind = "color_render_image"
    options_class = RenderColorOptions
    _KWARG_SETTERS = ("show_fullscreen",) + _RENDER_SETTERS

    def __init__(self, host, name, depth, normals, values, channels=3,
                 image_origin="upper_left", is_premultiplied=False, lit=True):
        super().__init__(host, name, values, channels, image_origin, is_premultiplied)
        self.lit = lit
        self._set_geometry(*_depth_normals(depth, normals, self.image_origin))


class DepthRenderImageQuantity(ColorRenderImageQuantity):
    """Geometry only: depth (+ normals) shaded in one color."""

    kind = "depth_render_image"
    # polyscope's depth images take the color options too; with one flat color,
    # is_premultiplied is stored and changes nothing.
    _KWARG_SETTERS = ColorRenderImageQuantity._KWARG_SETTERS + ("color", "is_premultiplied")

    def __init__(self, host, name, depth, normals, image_origin="upper_left"):
        d = as_array("depth_values", depth, (None, None), np.float32, finite=False)
        placeholder = np.zeros(d.shape + (3,), np.float32)
        super().__init__(host, name, depth, normals, placeholder, 3, image_origin)

    def set_color(self, val: Any) -> None:
        self.options.set("color", check_color("val", val))

    def get_color(self) -> tuple[float, float, float]:
        return self.options.color

    def to_rgba(self) -> np.ndarray:
        out = np.empty((self.height, self.width, 4), np.float32)
        out[...] = (*self.options.color, 1.0)
        return out


def make_render_image(host, kind: str, name: str, depth: Any, normals: Any, values: Any,
                      where: str, options: dict):
    """Build, configure and attach a render image (nothing attached unless all is valid)."""
    from ..core.validation import check_name

    check_name("name", name)
    origin = options.pop("image_origin", "upper_left")
    if kind == "depth":
        q = DepthRenderImageQuantity(host, name, depth, normals, origin)
    elif kind == "scalar":
        q = ScalarRenderImageQuantity(host, name, depth, normals, values, origin,
                                      options.pop("datatype", "standard"))
    else:
        prem = options.pop("is_premultiplied", False)
        channels = 4 if kind.endswith("alpha") else 3
        q = ColorRenderImageQuantity(host, name, depth, normals, values, channels, origin,
                                     prem, lit=not kind.startswith("raw"))
    enabled = q._configure(options, where)
    return host._attach(q, enabled)
