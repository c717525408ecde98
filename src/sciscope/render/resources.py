"""GPU resources shared by all renderers: buffers, textures, samplers, layouts, caches."""

from __future__ import annotations

import contextlib
import functools
import weakref
from pathlib import Path

import numpy as np
import wgpu

from .._threads import run_parts
from ..core.colormaps import colormap_table
from ..core.matcap import srgb_to_linear
from ..core.materials import (
    derived_array,
    is_flat,
    material_constants,
    material_srgb_u8,
    material_version,
)
from ..core.validation import cast_threads
from . import pipeline_builds
from .layout import CAMERA, QUANTITY, UniformLayout

BU = wgpu.BufferUsage
TU = wgpu.TextureUsage
SS = wgpu.ShaderStage
ALL_STAGES = SS.VERTEX | SS.FRAGMENT | SS.COMPUTE

MIN_BUFFER = 16


def create_storage(device: wgpu.GPUDevice, data: np.ndarray, label: str,
                   usage: int = 0) -> wgpu.GPUBuffer:
    """A storage buffer holding ``data`` (padded to 16 bytes; empty arrays are allowed);
    ``usage``: flags it needs besides STORAGE (VERTEX: also read as vertex attributes).

    Raises MemoryError, naming the device limit, for data bigger than the device's max
    buffer size (checked before anything is allocated or asked of wgpu).
    """
    check_buffer_size(device, np.asarray(data).nbytes, label)
    raw = np.ascontiguousarray(data)
    size = storage_size(raw.nbytes)
    buf = device.create_buffer(label=label, size=size, usage=BU.STORAGE | BU.COPY_DST | usage)
    if raw.nbytes:
        write_buffer(device, buf, raw)
    return buf


def storage_size(nbytes: int) -> int:
    """The size of the storage buffer :func:`create_storage` makes for ``nbytes`` (and
    :func:`write_storage` writes into)."""
    return max(MIN_BUFFER, (nbytes + 3) // 4 * 4)


def max_buffer_size(device: wgpu.GPUDevice) -> int:
    return int(device.limits["max-buffer-size"])


def check_buffer_size(device: wgpu.GPUDevice, nbytes: int, label: str) -> None:
    """MemoryError for a buffer the device cannot create (its 'max-buffer-size')."""
    limit = max_buffer_size(device)
    if nbytes > limit:
        raise MemoryError(
            f"{label}: {nbytes:,} bytes exceed the GPU's max buffer size "
            f"(max-buffer-size = {limit:,} bytes)"
        )


def write_storage(device: wgpu.GPUDevice, buf: wgpu.GPUBuffer | None, data: np.ndarray,
                  label: str, usage: int = 0) -> wgpu.GPUBuffer:
    """Write into ``buf`` when the size matches; otherwise (or where ``buf`` cannot be
    written: the shared placeholder, ``SharedResources.no_storage``) make a new buffer
    (with the extra ``usage`` flags of :func:`create_storage`)."""
    raw = np.ascontiguousarray(data)
    if buf is not None and buf.usage & BU.COPY_DST and buf.size == storage_size(raw.nbytes):
        if raw.nbytes:
            write_buffer(device, buf, raw)
        return buf
    return create_storage(device, raw, label, usage)


#: writes of at least this many bytes are split over the cast threads (copying into the
#: queue's staging memory is bound by one core's memory bandwidth)
PARALLEL_WRITE_BYTES = 4 << 20


def write_buffer(device: wgpu.GPUDevice, buf: wgpu.GPUBuffer, raw: np.ndarray) -> None:
    """Write the C-contiguous ``raw`` at the start of ``buf``, big ones in parallel parts.

    Inside :func:`overlapped_writes` the parts of a big write are left running on the cast
    threads; :func:`finish_writes` waits for them."""
    pool, workers = cast_threads() if raw.nbytes >= PARALLEL_WRITE_BYTES else (None, 1)
    if _overlapped and buf in _overlapped:  # a second write lands after the first
        finish_writes()
    if pool is None:
        device.queue.write_buffer(buf, 0, raw)
        return
    data = raw.reshape(-1).view(np.uint8)
    step = (-(-data.nbytes // workers) + 3) // 4 * 4  # whole words
    starts = range(0, data.nbytes, step)
    if _overlapped is None:  # the caller writes a part too (see _threads.run_parts)
        run_parts(pool, [lambda s=s: device.queue.write_buffer(buf, s, data[s:s + step])
                         for s in starts], workers - 1)
        return
    _overlapped[buf] = [pool.submit(device.queue.write_buffer, buf, start,
                                    data[start:start + step]) for start in starts]


#: buffer -> its write's unfinished parts, inside overlapped_writes(); None outside
_overlapped: dict | None = None


@contextlib.contextmanager
def overlapped_writes():
    """A block in which big buffer writes run on while the caller encodes its commands.

    The frame's copies into the queue's staging memory overlap the Python work of
    recording the frame; call :func:`finish_writes` before submitting commands that read
    the buffers. The block waits for whatever is left when it ends (errors too)."""
    global _overlapped
    if _overlapped is not None:  # nested: the outer block finishes
        yield
        return
    _overlapped = {}
    try:
        yield
    finally:
        try:
            finish_writes()
        finally:
            _overlapped = None


def finish_writes() -> None:
    """Wait for the writes left running inside :func:`overlapped_writes` (none outside)."""
    if not _overlapped:
        return
    parts = [f for fs in _overlapped.values() for f in fs]
    _overlapped.clear()
    _wait_all(parts)


def _wait_all(parts: list) -> None:
    """Wait for every part, then raise the first part's error, if any."""
    errors = [f.exception() for f in parts]
    for error in errors:
        if error is not None:
            raise error


#: a smaller storage-binding ceiling than the device's, in bytes (a multiple of 4), for
#: tests of split bindings without allocating the real limit; None: the device's
STORAGE_BINDING_LIMIT: int | None = None


def storage_binding_limit(device: wgpu.GPUDevice) -> int:
    """The most bytes one storage binding may hold ('max-storage-buffer-binding-size')."""
    limit = int(device.limits["max-storage-buffer-binding-size"])
    return limit if STORAGE_BINDING_LIMIT is None else min(limit, STORAGE_BINDING_LIMIT)


def storage_binding(device: wgpu.GPUDevice, buf: wgpu.GPUBuffer) -> dict:
    """A binding resource of ``buf`` from its start, cut at the storage-binding limit.

    Buffers bigger than the limit are drawn in chunks (see :func:`chunk_elements`); their
    whole-buffer bindings then cover the first chunk only, and stay valid.
    """
    return {"buffer": buf, "offset": 0, "size": min(buf.size, storage_binding_limit(device))}


def chunk_elements(device: wgpu.GPUDevice, strides: list[int]) -> int:
    """The most elements one draw may cover when element i of an array with stride ``s``
    bytes lives at byte ``i * s``: every array's window fits one storage binding, and every
    chunk start is a multiple of this count, at the device's storage offset alignment."""
    strides = [s for s in strides if s > 0]
    if not strides:
        raise ValueError("chunk_elements: 'strides' must hold at least one positive stride")
    align = int(device.limits["min-storage-buffer-offset-alignment"])
    step = 1
    for s in strides:
        step = np.lcm(step, align // np.gcd(align, s))
    most = storage_binding_limit(device) // max(strides)
    if most < step:
        raise MemoryError(f"storage binding limit {storage_binding_limit(device):,} bytes is "
                          f"below one aligned chunk ({step} elements of {max(strides)} bytes)")
    return int(most // step * step)


def storage_window(buf: wgpu.GPUBuffer, start: int, count: int, stride: int) -> dict:
    """A binding resource of elements ``start .. start + count`` (``stride`` bytes each);
    ``stride`` 0 binds the whole (small, per-structure) buffer."""
    if stride == 0:
        return {"buffer": buf, "offset": 0, "size": buf.size}
    offset = start * stride
    return {"buffer": buf, "offset": offset, "size": min(count * stride, buf.size - offset)}


#: workgroups per dispatch dimension (WebGPU's default limit)
MAX_DISPATCH_GROUPS = 65535


def dispatch_groups(threads: int, workgroup: int,
                    max_groups: int = MAX_DISPATCH_GROUPS) -> tuple[int, int]:
    """Workgroups (x, y) of a 1D job of ``threads`` threads: one row when it fits in
    ``max_groups`` workgroups, else rows of that many (the shader finds its thread as
    ``gid.y * x * workgroup + gid.x``)."""
    groups = -(-threads // workgroup)
    gx = max(min(groups, max_groups), 1)
    return gx, -(-groups // gx)


def create_uniform(device: wgpu.GPUDevice, layout: UniformLayout, label: str) -> wgpu.GPUBuffer:
    return device.create_buffer(label=label, size=layout.size, usage=BU.UNIFORM | BU.COPY_DST)


def uniform_entry(binding: int, layout: UniformLayout, visibility=SS.VERTEX | SS.FRAGMENT):
    return {
        "binding": binding,
        "visibility": visibility,
        "buffer": {"type": "uniform", "min_binding_size": layout.size},
    }


def chunk_base_entry(binding: int):
    """Layout entry of :meth:`SharedResources.chunk_base`'s uniform (one vec4u)."""
    return {"binding": binding, "visibility": SS.VERTEX | SS.FRAGMENT,
            "buffer": {"type": "uniform", "min_binding_size": 16}}


def storage_entry(binding: int, visibility=SS.VERTEX | SS.FRAGMENT):
    return {"binding": binding, "visibility": visibility, "buffer": {"type": "read-only-storage"}}


def texture_entry(binding: int, dimension: str = "2d", sample_type: str = "float",
                  visibility=SS.VERTEX | SS.FRAGMENT):
    return {
        "binding": binding,
        "visibility": visibility,
        "texture": {"sample_type": sample_type, "view_dimension": dimension},
    }


def sampler_entry(binding: int):
    return {"binding": binding, "visibility": SS.FRAGMENT | SS.VERTEX,
            "sampler": {"type": "filtering"}}


def create_data_texture(device: wgpu.GPUDevice, image: np.ndarray,
                        label: str) -> wgpu.GPUTexture:
    """A 2D texture of an (H, W) float32 or (H, W, 4) float16 image, row 0 first.

    Shaders read it with ``textureLoad`` (filtering is done in WGSL), so float32 needs no
    'float32-filterable' feature.
    """
    img = np.ascontiguousarray(image)
    h, w = img.shape[:2]
    fmt = {(2, "float32"): "r32float", (3, "float16"): "rgba16float"}[(img.ndim, img.dtype.name)]
    tex = device.create_texture(label=label, size=(w, h, 1), format=fmt,
                                usage=TU.TEXTURE_BINDING | TU.COPY_DST)
    device.queue.write_texture(
        {"texture": tex, "origin": (0, 0, 0), "mip_level": 0}, img,
        {"offset": 0, "bytes_per_row": img.strides[0], "rows_per_image": h}, (w, h, 1),
    )
    return tex


_last_written: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def write_if_changed(device: wgpu.GPUDevice, buffer: wgpu.GPUBuffer, data: bytes) -> bool:
    """Write ``data`` to the start of a (uniform) buffer unless it already holds it.

    Each queue write costs a staging copy at submit, so per-frame uniforms that did not
    change are skipped. Returns whether a write happened.
    """
    if _last_written.get(buffer) == data:
        return False
    device.queue.write_buffer(buffer, 0, data)
    _last_written[buffer] = data
    return True


def begin_cleared_pass(encoder, color: wgpu.GPUTexture | wgpu.GPUTextureView,
                       depth: wgpu.GPUTexture | wgpu.GPUTextureView, depth_store: str = "store",
                       clear: tuple | None = None) -> wgpu.GPURenderPassEncoder:
    """A render pass that clears ``color`` to ``clear`` (default transparent black) and
    ``depth`` to 1 (each a texture or a view)."""
    view = color if isinstance(color, wgpu.GPUTextureView) else color.create_view()
    if not isinstance(depth, wgpu.GPUTextureView):
        depth = depth.create_view()
    return encoder.begin_render_pass(
        color_attachments=[{
            "view": view, "load_op": "clear", "store_op": "store",
            "clear_value": clear or (0.0, 0.0, 0.0, 0.0),
        }],
        depth_stencil_attachment={
            "view": depth, "depth_load_op": "clear",
            "depth_store_op": depth_store, "depth_clear_value": 1.0,
        },
    )


#: the linear value of each 8-bit sRGB code (a lookup: matcaps hold millions of codes)
_SRGB_U8_LINEAR = srgb_to_linear(np.arange(256, dtype=np.float64) / 255.0)
_SRGB_U8_LINEAR_F32 = _SRGB_U8_LINEAR.astype(np.float32)
_SOURCE = Path(__file__).read_bytes()  # part of the key of what the cache keeps for us


def matcap_texels(name: str) -> np.ndarray:
    """The texture layers :meth:`SharedResources.matcap_view` uploads for a material
    (a built-in one's are kept in the user cache), made once per material version."""
    constants = material_constants(name)
    return _matcap_texels_of(name, material_version(), constants["MATCAP_SEPARABLE"],
                             constants["MATCAP_PACKED"])


@functools.lru_cache(maxsize=16)
def _matcap_texels_of(name: str, version: int, separable: bool, packed: bool) -> np.ndarray:
    return derived_array("matcap-texels", name,
                         lambda: _matcap_texels(name, separable, packed),
                         np.float16 if separable else np.uint8, _SOURCE, bytes([packed]))


def _matcap_texels(name: str, separable: bool, packed: bool) -> np.ndarray:
    """The layers of :func:`matcap_texels`, made from the material's sRGB images."""
    codes = material_srgb_u8(name)
    _, h, w, _ = codes.shape
    if not separable:
        rgba = np.full((4, h, w, 4), 255, np.uint8)
        rgba[..., :3] = codes
        return rgba
    lut = _SRGB_U8_LINEAR  # only the channels used
    black = lut[codes[3]]
    tint = np.stack([lut[codes[c, ..., c]] for c in range(3)], axis=-1) - black
    if packed:  # the gray black image in alpha
        rgba = np.empty((1, h, w, 4), np.float16)
        rgba[0, ..., :3], rgba[0, ..., 3] = tint, black[..., 0]
        return rgba
    rgba = np.ones((2, h, w, 4), np.float16)
    rgba[0, ..., :3], rgba[1, ..., :3] = tint, black
    return rgba


#: how many (material, color) blends stay on the GPU
BAKED_MATCAP_CACHE = 64
#: draws with fewer elements keep the 4-sample path: baking pays off only for big draws,
#: and many small structures with their own colors would thrash the cache
BAKE_MIN_ELEMENTS = 20_000


class SharedResources:
    """Per-device caches: layouts, samplers, matcap and colormap textures, dummies."""

    def __init__(self, device: wgpu.GPUDevice, bake_matcaps: bool = True):
        self.device = device
        #: whether one-color draws get a baked matcap: on a CPU rasterizer it takes about a
        #: third off a point cloud's frame; on a GPU the saved samples cost nothing worth
        #: the ~6 ms a first frame spends baking
        self.bake_matcaps = bake_matcaps
        self.sampler = device.create_sampler(
            mag_filter="linear", min_filter="linear", address_mode_u="clamp-to-edge",
            address_mode_v="clamp-to-edge",
        )
        self.camera_layout = device.create_bind_group_layout(
            # The uniform and the slice planes (1) are also read by compute passes.
            label="camera", entries=[uniform_entry(0, CAMERA, ALL_STAGES),
                                     storage_entry(1, ALL_STAGES),
                                     # 2: previous peel layer's depth, 3: its
                                     # fragment counts (render/peel.py; the splat
                                     # passes of a peeled layer read them too)
                                     texture_entry(2, sample_type="depth",
                                                   visibility=ALL_STAGES),
                                     {"binding": 3, "visibility": SS.FRAGMENT | SS.COMPUTE,
                                      "buffer": {"type": "storage"}}],
        )
        # Bound as binding 2 of camera bind groups that do not peel.
        self.no_peel_depth = device.create_texture(
            label="no peel depth", size=(1, 1, 1), format="depth32float",
            usage=TU.TEXTURE_BINDING | TU.RENDER_ATTACHMENT,
        ).create_view()
        self._no_peel_counts = device.create_buffer(label="no peel counts", size=16,
                                                    usage=BU.STORAGE)
        self.quantity_layout = device.create_bind_group_layout(
            label="quantity",
            entries=[uniform_entry(0, QUANTITY), storage_entry(1), texture_entry(2),
                     sampler_entry(3), texture_entry(4, sample_type="unfilterable-float"),
                     storage_entry(5)],
        )
        # Bound as the data texture of quantities that have no image.
        self.empty_data_texture = create_data_texture(device, np.zeros((1, 1), np.float32),
                                                      "no data texture").create_view()
        self._matcaps: dict[str, tuple[int, wgpu.GPUTextureView]] = {}
        self._baked: dict[tuple, wgpu.GPUTextureView] = {}
        self._linear: dict[str, tuple[int, np.ndarray]] = {}
        self._quad_index: tuple[wgpu.GPUBuffer | None, int] = (None, 0)
        self._colormaps: dict[str, wgpu.GPUTextureView] = {}
        #: bound where a structure has no such data: 16 zero bytes, shared, so it is
        #: never written (no COPY_DST: write_storage makes a new buffer) nor destroyed
        self.no_storage = device.create_buffer(label="no data", size=MIN_BUFFER,
                                               usage=BU.STORAGE)
        self._empty_quantity: wgpu.GPUBindGroup | None = None
        self._pipelines: dict[tuple, wgpu.GPURenderPipeline] = {}
        self._chunk_bases: dict[int, wgpu.GPUBuffer] = {}

    # --- textures -------------------------------------------------------------------
    def camera_group(self, uniform: wgpu.GPUBuffer, slice_planes: wgpu.GPUBuffer,
                     peel_depth: wgpu.GPUTextureView | None = None,
                     peel_counts: wgpu.GPUBuffer | None = None) -> wgpu.GPUBindGroup:
        """A bind group of ``camera_layout``: the camera uniform, the slice planes, and for a
        depth-peeling pass the previous layer's depth and the fragment counts."""
        return self.device.create_bind_group(layout=self.camera_layout, entries=[
            {"binding": 0, "resource": {"buffer": uniform}},
            {"binding": 1, "resource": {"buffer": slice_planes}},
            {"binding": 2, "resource": peel_depth or self.no_peel_depth},
            {"binding": 3, "resource": {"buffer": peel_counts or self._no_peel_counts}},
        ])

    def matcap_view(self, name: str) -> wgpu.GPUTextureView:
        """The texture array ``light_surface`` blends for a material (rebuilt if user
        materials changed): for separable materials (``MATCAP_SEPARABLE``) two linear
        half-float layers ``E`` and ``K``, two samples a pixel instead of four (an eighth
        off a lit mesh frame on lavapipe), or one layer, ``E`` and a gray ``K`` in alpha
        (``MATCAP_PACKED``); otherwise the four sRGB layers R, G, B, K."""
        version = material_version()
        cached = self._matcaps.get(name)
        if cached is not None and cached[0] == version:
            return cached[1]
        rgba = matcap_texels(name)
        fmt, texel = ("rgba16float", 8) if rgba.dtype == np.float16 else ("rgba8unorm-srgb", 4)
        _, h, w, _ = rgba.shape
        layers = rgba.shape[0]
        tex = self.device.create_texture(
            label=f"matcap {name}", size=(w, h, layers), format=fmt,
            usage=TU.TEXTURE_BINDING | TU.COPY_DST,
        )
        self.device.queue.write_texture(
            {"texture": tex, "origin": (0, 0, 0), "mip_level": 0}, rgba,
            {"offset": 0, "bytes_per_row": w * texel, "rows_per_image": h}, (w, h, layers),
        )
        view = tex.create_view(dimension="2d-array")
        self._matcaps[name] = (version, view)
        return view

    def surface_matcap(self, material: str, color=None,
                       count: int | None = None) -> tuple[wgpu.GPUTextureView, bool]:
        """The matcap for ``light_surface``, and whether it is baked (``MATCAP_BAKED``).

        Pass ``color`` (sRGB) when that one color lights the whole draw: the four layers
        are then blended once here, not per pixel (about a third of a point cloud's
        frame on lavapipe).
        """
        if not self.matcap_baked(material, color, count):
            return self.matcap_view(material), False
        return self.baked_matcap_view(material, color), True

    def matcap_baked(self, material: str, color=None, count: int | None = None) -> bool:
        """Whether :meth:`surface_matcap` of these arguments hands out a baked matcap."""
        small = count is not None and count < BAKE_MIN_ELEMENTS
        return not (color is None or is_flat(material) or small or not self.bake_matcaps)

    def baked_matcap_view(self, name: str, color) -> wgpu.GPUTextureView:
        """1-layer float texture array: the material's matcap blended for one sRGB color.

        ``light_surface`` with ``MATCAP_BAKED`` then samples once instead of four times;
        the blend is the shader's, of the layers it would sample (``c * E + K`` for a
        separable material, whose layers :func:`matcap_texels` keeps), so the result is
        the same up to half-float rounding (filtering is linear, so blending first is
        exact).
        """
        version = material_version()
        key = (name, version, tuple(round(float(c), 6) for c in color))
        view = self._baked.get(key)
        if view is not None:
            return view
        c = np.clip(srgb_to_linear(color), 0.0, 1.0)
        layers = self._linear_layers(name, version)
        if len(layers) == 2:  # separable: E and K, as the shader blends them
            tint, black = layers
            blend = tint * c.astype(np.float32) + black
        else:
            weights = np.array([c[0], c[1], c[2], 1.0 - c.sum()], np.float32)
            # einsum, not a BLAS product: that would split over threads that then spin
            # (see core/blas.py)
            blend = np.einsum("k,kn->n", weights, layers.reshape(4, -1)).reshape(
                *layers.shape[1:])
        h, w, _ = blend.shape
        rgba = np.ones((h, w, 4), np.float16)
        rgba[..., :3] = blend
        tex = self.device.create_texture(
            label=f"matcap {name} baked", size=(w, h, 1), format="rgba16float",
            usage=TU.TEXTURE_BINDING | TU.COPY_DST,
        )
        self.device.queue.write_texture(
            {"texture": tex, "origin": (0, 0, 0), "mip_level": 0}, rgba,
            {"offset": 0, "bytes_per_row": w * 8, "rows_per_image": h}, (w, h, 1),
        )
        view = tex.create_view(dimension="2d-array")
        if len(self._baked) >= BAKED_MATCAP_CACHE:
            self._baked.pop(next(iter(self._baked)))
        self._baked[key] = view
        return view

    def _linear_layers(self, name: str, version: int) -> np.ndarray:
        """The float32 linear layers a bake blends, made once per material version (every
        new color, each new structure or vector quantity, is a new bake): a separable
        material's (2, H, W, 3) ``E`` and ``K`` from its texture layers, else the (4, H,
        W, 3) R, G, B and K images."""
        cached = self._linear.get(name)
        if cached is None or cached[0] != version:
            texels = matcap_texels(name)
            if texels.dtype == np.float16:
                black = texels[0, ..., 3:] if len(texels) == 1 else texels[1, ..., :3]
                layers = np.empty((2, *texels.shape[1:3], 3), np.float32)
                layers[0], layers[1] = texels[0, ..., :3], black
            else:
                layers = _SRGB_U8_LINEAR_F32[material_srgb_u8(name)]
            cached = self._linear[name] = (version, layers)
        return cached[1]

    def empty_quantity_group(self) -> wgpu.GPUBindGroup:
        """The quantity group (group 2) of a structure that shows no quantity and no
        transparency quantity: the same for all of them (its uniform all zeros)."""
        if self._empty_quantity is None:
            uniform = self.device.create_buffer(label="no quantity", size=QUANTITY.size,
                                                usage=BU.UNIFORM)
            self._empty_quantity = self.device.create_bind_group(
                layout=self.quantity_layout, entries=[
                    {"binding": 0, "resource": {"buffer": uniform}},
                    {"binding": 1, "resource": {"buffer": self.no_storage}},
                    {"binding": 2, "resource": self.colormap_view("viridis")},
                    {"binding": 3, "resource": self.sampler},
                    {"binding": 4, "resource": self.empty_data_texture},
                    {"binding": 5, "resource": {"buffer": self.no_storage}},
                ])
        return self._empty_quantity

    def colormap_view(self, name: str) -> wgpu.GPUTextureView:
        """A colormap's table as a row of linear rgba16float texels: decoded from sRGB
        once here, not by every sample of an sRGB texture (lavapipe's decode cost the 327k
        sphere's steady frame ~5 of its ~50 ms)."""
        view = self._colormaps.get(name)
        if view is None:
            table = np.clip(colormap_table(name), 0.0, 1.0)
            rgba = np.empty(table.shape, np.float16)
            rgba[:, :3] = srgb_to_linear(table[:, :3])
            rgba[:, 3] = table[:, 3]
            n = rgba.shape[0]
            tex = self.device.create_texture(
                label=f"colormap {name}", size=(n, 1, 1), format="rgba16float",
                usage=TU.TEXTURE_BINDING | TU.COPY_DST,
            )
            self.device.queue.write_texture(
                {"texture": tex, "origin": (0, 0, 0), "mip_level": 0}, rgba,
                {"offset": 0, "bytes_per_row": n * 8, "rows_per_image": 1}, (n, 1, 1),
            )
            view = tex.create_view()
            self._colormaps[name] = view
        return view

    def quad_indices(self, n_quads: int) -> wgpu.GPUBuffer:
        """uint32 index buffer of at least ``n_quads`` quads: vertices 4q..4q+3 as two
        triangles (0, 1, 3), (0, 3, 2); grown by doubling and shared by every draw."""
        buf, have = self._quad_index
        if buf is None or have < n_quads:
            have = max(1024, 1 << (max(n_quads, 1) - 1).bit_length())
            base = np.arange(have, dtype=np.uint32)[:, None] * np.uint32(4)
            idx = (base + np.array([0, 1, 3, 0, 3, 2], np.uint32)).ravel()
            buf = self.device.create_buffer_with_data(label="quad indices", data=idx,
                                                      usage=BU.INDEX)
            self._quad_index = (buf, have)
        return buf

    def chunk_base(self, base: int) -> wgpu.GPUBuffer:
        """A 16-byte uniform holding ``(base, 0, 0, 0)`` u32: the global index of a draw
        chunk's first element (0 for draws that are not split), shared by every renderer."""
        buf = self._chunk_bases.get(base)
        if buf is None:
            buf = self.device.create_buffer_with_data(
                label=f"chunk base {base}", data=np.array([base, 0, 0, 0], np.uint32),
                usage=BU.UNIFORM)
            self._chunk_bases[base] = buf
        return buf

    def bind_layout(self, name: str, entries: list) -> wgpu.GPUBindGroupLayout:
        """A bind group layout shared by every renderer of one kind."""
        return self.pipeline(("bind layout", name),
                             lambda: self.device.create_bind_group_layout(label=name,
                                                                          entries=entries))

    # --- pipelines --------------------------------------------------------------------
    def pipeline(self, key: tuple, build, soon: bool = False) -> wgpu.GPURenderPipeline:
        """Pipelines shared by every renderer asking with the same key. ``soon``: a new one
        is built on a worker thread and a Future of it returned (for draws recorded later:
        see renderer.BatchedPass)."""
        return pipeline_builds.fetch(self._pipelines, key, build, soon)
