"""The GPU side of quantities: one bind group (group 2) per drawn quantity.

Every renderer uses this for whatever quantity colors its structure, so each kind's path
exists once. A painter per quantity class names the shader kind (``QUANTITY_KIND``
override), the values buffer, the image (texture-mapped kinds) and the uniforms; the
fragment shader evaluates colormaps and patterns from the raw values.
"""

from __future__ import annotations

import functools

import numpy as np
import wgpu

from ..quantities import (
    ColorQuantity,
    ParameterizationQuantity,
    Quantity,
    ScalarQuantity,
    TextureColorQuantity,
    TextureScalarQuantity,
    TransparencyQuantity,
)
from .layout import QUANTITY
from .resources import (
    SharedResources,
    create_data_texture,
    create_uniform,
    storage_binding,
    storage_window,
    write_if_changed,
    write_storage,
)

KIND_NONE, KIND_SCALAR, KIND_COLOR, KIND_PARAM, KIND_TEXTURE_SCALAR, KIND_TEXTURE_COLOR = range(6)
#: ``param_style`` codes of snippets/parameterization.wgsl
PARAM_STYLES = {"checker": 0, "grid": 1, "local_check": 2, "local_rad": 3, "checker_islands": 4}
_NO_VALUES = np.zeros(4, np.float32)
_ZERO_UNIFORM = QUANTITY.new().tobytes()
_UNSET = object()


class Painter:
    """How one quantity kind reaches the shader; the base paints nothing."""

    kind = KIND_NONE

    def shader_kind(self, q: Quantity) -> int:
        """The ``QUANTITY_KIND`` that draws ``q``."""
        return self.kind

    def constants(self, q: Quantity) -> dict:
        """Override constants of snippets/quantity.wgsl that leave unused code out."""
        return {}

    def values_key(self, q: Quantity) -> tuple:
        """Changes whenever :meth:`values` would return other data.

        Keys hold the quantity itself, not its id: ids of dropped objects get reused.
        """
        return (q, q.data_version)

    def values(self, q: Quantity) -> np.ndarray:
        """The contents of the values storage buffer."""
        return _NO_VALUES

    def image(self, q: Quantity) -> np.ndarray | None:
        """(H, W) float32 or (H, W, 4) float16 texels, or None."""
        return None

    def cmap(self, q: Quantity) -> str:
        """The colormap bound as ``t_cmap``."""
        return "viridis"

    def write(self, q: Quantity, u: np.ndarray, length_scale: float) -> None:
        """Fill this kind's fields of the QUANTITY uniform."""


class ScalarPainter(Painter):
    kind = KIND_SCALAR

    def values(self, q: ScalarQuantity) -> np.ndarray:
        return q.values

    def cmap(self, q: ScalarQuantity) -> str:
        return q.options.cmap

    def constants(self, q: ScalarQuantity) -> dict:
        categorical = q.datatype == "categorical"
        return {"ISOLINES": bool(q.options.isolines_enabled) and not categorical,
                "CATEGORICAL": categorical}

    def write(self, q: ScalarQuantity, u: np.ndarray, length_scale: float) -> None:
        o = q.options
        u["vmin"], u["vmax"] = o.vminmax
        # Once here, not a division in every fragment (a CPU rasterizer pays each one).
        span = np.float32(u["vmax"]) - np.float32(u["vmin"])
        u["inv_span"] = np.float32(1.0) / span if 0 < abs(span) < np.inf else 0.0
        u["isoline_period"] = q.effective_isoline_period(length_scale)
        u["isoline_darkness"] = o.isoline_darkness
        u["isolines_enabled"] = int(o.isolines_enabled and q.datatype != "categorical")
        u["categorical"] = int(q.datatype == "categorical")
        u["missing_color"] = (*o.missing_color, 1.0)
        u["isoline_style"] = int(o.isoline_style == "contour")
        u["contour_thickness"] = o.isoline_contour_thickness


class ColorPainter(Painter):
    kind = KIND_COLOR

    def values(self, q: ColorQuantity) -> np.ndarray:
        return q.values


class ParameterizationPainter(Painter):
    """Two floats (u, v) per element, then the island labels as i32 bits."""

    kind = KIND_PARAM

    def values(self, q: ParameterizationQuantity) -> np.ndarray:
        uv = q.values.reshape(-1)
        if q.island_labels is None:
            return uv
        return np.concatenate([uv, q.island_labels.view(np.float32)])

    def cmap(self, q: ParameterizationQuantity) -> str:
        return q.options.cmap

    @staticmethod
    def style(q: ParameterizationQuantity) -> str:
        """The style drawn: islands without labels are a plain checker."""
        style = q.options.viz_style
        return "checker" if style == "checker_islands" and q.island_labels is None else style

    def write(self, q: ParameterizationQuantity, u: np.ndarray, length_scale: float) -> None:
        o = q.options
        style = self.style(q)
        colors = q.get_grid_colors() if style == "grid" else q.get_checker_colors()
        u["param_style"] = PARAM_STYLES[style]
        u["param_color_a"] = (*colors[0], 1.0)
        u["param_color_b"] = (*colors[1], 1.0)
        u["checker_size"] = q.effective_checker_size(length_scale)
        u["alt_darkness"] = o.alt_darkness
        u["angle_shift"] = o.angle_shift
        u["grid_line_width"] = o.grid_line_width
        u["label_offset"] = q.values.size


class _TexturePainter(Painter):
    """Texture-mapped kinds: the values buffer holds the parameterization's UVs."""

    def shader_kind(self, q) -> int:
        return self.kind if q.param is not None else KIND_NONE

    def values_key(self, q) -> tuple:
        p = q.param
        return (q, p, p.data_version if p is not None else -1)

    def values(self, q) -> np.ndarray:
        p = q.param
        return p.values if p is not None else _NO_VALUES

    def write(self, q, u: np.ndarray, length_scale: float) -> None:
        super().write(q, u, length_scale)
        u["image_flip_v"] = int(q.image_origin == "upper_left")
        u["filter_nearest"] = int(q.options.filter_mode == "nearest")


class TextureScalarPainter(_TexturePainter, ScalarPainter):
    kind = KIND_TEXTURE_SCALAR

    def image(self, q: TextureScalarQuantity) -> np.ndarray:
        return q.image


class TextureColorPainter(_TexturePainter, ColorPainter):
    kind = KIND_TEXTURE_COLOR

    def image(self, q: TextureColorQuantity) -> np.ndarray:
        return q.image.astype(np.float16)


_NONE = Painter()
_PAINTERS: dict[type, Painter] = {
    ScalarQuantity: ScalarPainter(),
    ColorQuantity: ColorPainter(),
    ParameterizationQuantity: ParameterizationPainter(),
    TextureScalarQuantity: TextureScalarPainter(),
    TextureColorQuantity: TextureColorPainter(),
}


def painter_for(q: Quantity | None) -> Painter:
    """The painter of the most specific registered class of ``q``."""
    if q is not None:
        for cls in type(q).__mro__:
            if cls in _PAINTERS:
                return _PAINTERS[cls]
    return _NONE


def quantity_kind(q: Quantity | None) -> int:
    """The ``QUANTITY_KIND`` shader constant that draws ``q``."""
    return painter_for(q).shader_kind(q) if q is not None else KIND_NONE


def quantity_constants(q: Quantity | None) -> dict:
    """``QUANTITY_KIND`` and the other snippets/quantity.wgsl constants that draw ``q``."""
    if q is None:
        return {"QUANTITY_KIND": KIND_NONE}
    painter = painter_for(q)
    return {"QUANTITY_KIND": painter.shader_kind(q), **painter.constants(q)}


class QuantityBinding:
    """Keeps the group-2 bind group of one structure in step with its shown quantity."""

    def __init__(self, device: wgpu.GPUDevice, shared: SharedResources, label: str):
        self.device = device
        self.shared = shared
        self.label = label
        self.values_buf: wgpu.GPUBuffer | None = None
        self.alpha_buf: wgpu.GPUBuffer | None = None
        self._alpha_seen: object = _UNSET
        self.image_view: wgpu.GPUTextureView = shared.empty_data_texture
        self.bind_group: wgpu.GPUBindGroup | None = None
        self._seen: object = _UNSET
        self._image_seen: object = _UNSET
        self._bind_key: tuple | None = None
        self._uniform_seen: object = _UNSET
        self._cmap = "viridis"
        # Bumped when a buffer or texture is replaced (ids of dropped objects get reused).
        self._resource_gen = 0

    @functools.cached_property
    def uniform(self) -> wgpu.GPUBuffer:
        """The quantity uniform, made on first use (see StructureRenderer.uniform)."""
        return create_uniform(self.device, QUANTITY, f"{self.label} quantity uniform")

    def sync(self, q: Quantity | None, length_scale: float = 1.0,
             alpha: TransparencyQuantity | None = None, extend=None) -> None:
        """Upload what changed for ``q`` (None: no quantity) and the transparency
        quantity ``alpha`` (None: none), and rebuild the bind group.

        ``extend``: None, or (key, fn(q, values) -> values) applied to the values before
        upload (volume mesh slices append values at their cut points)."""
        if q is None and alpha is None:  # the group every such structure shares
            self.bind_group = self.shared.empty_quantity_group()
            self._bind_key = None  # (a quantity shown later binds its own group)
            return
        alpha_key = (alpha, alpha.data_version) if alpha is not None else None
        if alpha_key != self._alpha_seen:
            data = alpha.values if alpha is not None else _NO_VALUES
            buf = self._stored(self.alpha_buf, data, f"{self.label} alpha")
            if buf is not self.alpha_buf:
                self.alpha_buf = buf
                self._resource_gen += 1
            self._alpha_seen = alpha_key
        painter = painter_for(q)
        values_key = painter.values_key(q) if q is not None else None
        if extend is not None:
            values_key = (values_key, extend[0])
        if values_key != self._seen:
            values = painter.values(q) if q is not None else _NO_VALUES
            if extend is not None and q is not None:
                values = extend[1](q, values)
            buf = self._stored(self.values_buf, values, f"{self.label} quantity values")
            if buf is not self.values_buf:
                self.values_buf = buf
                self._resource_gen += 1
            self._seen = values_key
        image_key = (q, q.data_version if q is not None else -1)
        if image_key != self._image_seen:
            image = painter.image(q) if q is not None else None
            # The old texture is dropped, not destroyed: submitted frames may still read it.
            view = self.shared.empty_data_texture if image is None else \
                create_data_texture(self.device, image, f"{self.label} image").create_view()
            if view is not self.image_view:
                self.image_view = view
                self._resource_gen += 1
            self._image_seen = image_key
        # The record is built only when what it is made of changed: the quantity, its
        # data and options, the length scale (with many structures, building it every
        # frame was a third of each one's sync).
        uniform_key = (painter.values_key(q), q.options.change_count, length_scale) \
            if q is not None else None
        if uniform_key != self._uniform_seen:
            if q is None:
                data = _ZERO_UNIFORM
            else:
                u = QUANTITY.new()
                painter.write(q, u, length_scale)
                data = u.tobytes()
            write_if_changed(self.device, self.uniform, data)
            self._uniform_seen = uniform_key
        cmap = painter.cmap(q) if q is not None else "viridis"
        bind_key = (self._resource_gen, cmap)
        if bind_key != self._bind_key:
            self._cmap = cmap
            self.bind_group = self._group(storage_binding(self.device, self.values_buf),
                                          storage_binding(self.device, self.alpha_buf))
            self._bind_key = bind_key

    def _stored(self, buf: wgpu.GPUBuffer | None, data: np.ndarray,
                label: str) -> wgpu.GPUBuffer:
        """``buf`` written with ``data`` (or a new buffer for it); for no data, the shared
        placeholder (a buffer each was two of a small mesh's eight in its first frame)."""
        if data is _NO_VALUES:
            return self.shared.no_storage
        return write_storage(self.device, buf, data, label)

    def window_group(self, start: int, count: int, value_stride: int,
                     alpha_stride: int) -> wgpu.GPUBindGroup:
        """The bind group of elements ``start .. start + count`` only, for draws split at
        the storage-binding limit; strides in bytes per element (0: bind the whole buffer)."""
        placeholder = self.shared.no_storage
        return self._group(
            storage_window(self.values_buf or placeholder, start, count, value_stride),
            storage_window(self.alpha_buf or placeholder, start, count, alpha_stride))

    def _group(self, values: dict, alpha: dict) -> wgpu.GPUBindGroup:
        return self.device.create_bind_group(
            layout=self.shared.quantity_layout,
            entries=[
                {"binding": 0, "resource": {"buffer": self.uniform}},
                {"binding": 1, "resource": values},
                {"binding": 2, "resource": self.shared.colormap_view(self._cmap)},
                {"binding": 3, "resource": self.shared.sampler},
                {"binding": 4, "resource": self.image_view},
                {"binding": 5, "resource": alpha},
            ],
        )
