"""Texture-mapped quantities: an image sampled through a parameterization's UVs.

The image is kept as given; the renderer uploads it as a texture and samples it per
fragment at the UVs of the named parameterization quantity (resolved by name at draw
time, so replacing that quantity re-maps the image).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.options import option
from ..core.typing import FilterMode, ImageOrigin
from ..core.validation import as_array, check_enum
from .color import ColorOptions, ColorQuantity, normalize_colors
from .parameterization import ParameterizationQuantity
from .scalar import ScalarOptions, ScalarQuantity

#: WebGPU's guaranteed texture size limit (maxTextureDimension2D).
MAX_IMAGE_SIDE = 8192


@dataclass(eq=False, repr=False)
class TextureScalarOptions(ScalarOptions):
    """Options of a scalar texture quantity."""

    filter_mode: str = option("linear", doc="'linear' or 'nearest' texel lookup")


@dataclass(eq=False, repr=False)
class TextureColorOptions(ColorOptions):
    """Options of a color texture quantity."""

    filter_mode: str = option("linear", doc="'linear' or 'nearest' texel lookup")


def resolve_param(structure, param_name: Any) -> ParameterizationQuantity:
    """The parameterization quantity ``param_name`` names on ``structure``.

    Raises
    ------
    ValueError, TypeError
        If no parameterization quantity of that name lives on ``structure``.
    """
    if isinstance(param_name, ParameterizationQuantity):
        if param_name.structure is not structure:
            raise ValueError(
                f"'param_name' {param_name.name!r} is a parameterization of "
                f"'{param_name.structure.name}', not of '{structure.name}'"
            )
        return param_name
    if param_name is None:
        raise ValueError(
            "'param_name' must name a parameterization quantity when 'defined_on' is "
            "'texture' (it provides the UV coordinates)"
        )
    if not isinstance(param_name, str):
        raise TypeError(f"'param_name' must be a quantity name, got {type(param_name).__name__}")
    q = structure.quantities.get(param_name)
    if q is None:
        names = [n for n, x in structure.quantities.items()
                 if isinstance(x, ParameterizationQuantity)]
        raise ValueError(
            f"'param_name' {param_name!r} is not a quantity of '{structure.name}'; "
            f"its parameterizations are {names}"
        )
    if not isinstance(q, ParameterizationQuantity):
        raise ValueError(
            f"'param_name' {param_name!r} is a {q.kind} quantity, not a parameterization"
        )
    return q


def read_image(values: Any, channels: tuple[int, ...] | None = None) -> np.ndarray:
    """Check an (H, W) scalar image (``channels`` None) or an (H, W, C) color image."""
    if channels is None:
        arr = as_array("values", values, (None, None), np.float32, finite=False)
    else:
        arr = as_array("values", values, (None, None, channels), np.float64)
    h, w = arr.shape[:2]
    if h == 0 or w == 0 or h > MAX_IMAGE_SIDE or w > MAX_IMAGE_SIDE:
        raise ValueError(
            f"'values' image must be between 1 and {MAX_IMAGE_SIDE} pixels on each side, "
            f"got {h} x {w}"
        )
    return arr


class _TextureMapped:
    """What both texture-mapped kinds share: the UV source, origin and filter."""

    structure: Any
    options: Any
    image_shape: tuple[int, int]

    def _init_texture(self, param: ParameterizationQuantity, image_origin: str) -> None:
        self.param_name = param.name
        self.image_origin = check_enum("image_origin", image_origin, ImageOrigin)

    @property
    def param(self) -> ParameterizationQuantity | None:
        """The parameterization giving the UVs, or None if it was removed or replaced."""
        q = self.structure.quantities.get(self.param_name)
        return q if isinstance(q, ParameterizationQuantity) else None

    @property
    def sample_location(self) -> str:
        """Where the UVs are read: the parameterization's 'vertices' or 'corners'."""
        p = self.param
        return p.defined_on if p is not None else "vertices"

    def set_filter_mode(self, mode: str) -> None:
        """'linear' (bilinear between texel centers) or 'nearest' texel lookup."""
        self.options.set("filter_mode", check_enum("filter_mode", mode, FilterMode))

    def get_filter_mode(self) -> str:
        """'linear' or 'nearest'."""
        return self.options.filter_mode


class TextureScalarQuantity(_TextureMapped, ScalarQuantity):
    """A scalar image (H, W) mapped through UVs; colormapped per fragment like any scalar.

    ``values`` holds the texels flattened row by row; ``image`` is the (H, W) view.
    """

    _KWARG_SETTERS = ScalarQuantity._KWARG_SETTERS + ("filter_mode",)
    options_class = TextureScalarOptions

    def __init__(self, structure, name: str, values: Any, param: ParameterizationQuantity,
                 image_origin: str = "upper_left", datatype: str = "standard"):
        img = read_image(values, None)
        self.image_shape = (int(img.shape[0]), int(img.shape[1]))
        super().__init__(structure, name, img.reshape(-1), "texture", img.size, datatype)
        self._init_texture(param, image_origin)

    @property
    def image(self) -> np.ndarray:
        """(H, W) float32 texels, row 0 at ``image_origin``."""
        return self.values.reshape(self.image_shape)

    def update_values(self, values: Any) -> None:
        """Replace the image (same H x W); keeps the range."""
        img = read_image(values, None)
        if img.shape != self.image_shape:
            raise ValueError(f"'values' must have shape {self.image_shape}, got {img.shape}")
        super().update_values(img.reshape(-1))


class TextureColorQuantity(_TextureMapped, ColorQuantity):
    """An RGB or RGBA image (H, W, 3|4) mapped through UVs (floats in [0, 1] or uint8).

    ``values`` holds the texels as (H * W, 4) RGBA rows; ``image`` is the (H, W, 4) view.
    """

    _KWARG_SETTERS = ("filter_mode", "is_premultiplied")
    options_class = TextureColorOptions

    def __init__(self, structure, name: str, values: Any, param: ParameterizationQuantity,
                 image_origin: str = "upper_left"):
        img = _color_image(values)
        h, w, c = img.shape
        self.image_shape = (h, w)
        super().__init__(structure, name, img.reshape(h * w, c), "texture", h * w)
        self._init_texture(param, image_origin)

    @property
    def image(self) -> np.ndarray:
        """(H, W, 4) float32 RGBA texels in [0, 1], row 0 at ``image_origin``."""
        return self.values.reshape(*self.image_shape, 4)

    def update_values(self, values: Any) -> None:
        """Replace the image (same H x W)."""
        img = _color_image(values)
        if img.shape[:2] != self.image_shape:
            raise ValueError(
                f"'values' must have {self.image_shape[0]} x {self.image_shape[1]} pixels, "
                f"got {img.shape[0]} x {img.shape[1]}"
            )
        self._set_colors(normalize_colors(img.reshape(-1, img.shape[2]),
                                          img.shape[0] * img.shape[1]))
        self.has_alpha = img.shape[2] == 4
        self.data_version += 1


def _color_image(values: Any) -> np.ndarray:
    """Check an (H, W, 3|4) image, keeping uint8 input as uint8 (read as 0..255)."""
    img = read_image(values, (3, 4))
    raw = np.asarray(values)
    return raw if raw.dtype == np.uint8 else img


def check_not_texture(param_name: Any, image_origin: Any) -> None:
    """Reject texture-only arguments on a quantity that is not defined on 'texture'."""
    if param_name is not None:
        raise ValueError("'param_name' only applies with defined_on='texture'")
    if image_origin != "upper_left":
        raise ValueError("'image_origin' only applies with defined_on='texture'")
