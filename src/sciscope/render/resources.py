"""GPU resources shared by all renderers: buffers, textures, samplers, layouts, caches."""

from __future__ import annotations

import numpy as np
import wgpu

from ..core.colormaps import colormap_table
from ..core.materials import material_images, material_version
from .layout import CAMERA, QUANTITY, UniformLayout

BU = wgpu.BufferUsage
TU = wgpu.TextureUsage
SS = wgpu.ShaderStage

MIN_BUFFER = 16


def create_storage(device: wgpu.GPUDevice, data: np.ndarray, label: str) -> wgpu.GPUBuffer:
    """A storage buffer holding ``data`` (padded to 16 bytes; empty arrays are allowed)."""
    raw = np.ascontiguousarray(data)
    size = max(MIN_BUFFER, (raw.nbytes + 3) // 4 * 4)
    buf = device.create_buffer(label=label, size=size, usage=BU.STORAGE | BU.COPY_DST)
    if raw.nbytes:
        device.queue.write_buffer(buf, 0, raw)
    return buf


def write_storage(device: wgpu.GPUDevice, buf: wgpu.GPUBuffer | None, data: np.ndarray,
                  label: str) -> wgpu.GPUBuffer:
    """Write into ``buf`` when the size matches; otherwise make a new buffer."""
    raw = np.ascontiguousarray(data)
    if buf is not None and buf.size == max(MIN_BUFFER, (raw.nbytes + 3) // 4 * 4):
        if raw.nbytes:
            device.queue.write_buffer(buf, 0, raw)
        return buf
    return create_storage(device, raw, label)


def create_uniform(device: wgpu.GPUDevice, layout: UniformLayout, label: str) -> wgpu.GPUBuffer:
    return device.create_buffer(label=label, size=layout.size, usage=BU.UNIFORM | BU.COPY_DST)


def uniform_entry(binding: int, layout: UniformLayout, visibility=SS.VERTEX | SS.FRAGMENT):
    return {
        "binding": binding,
        "visibility": visibility,
        "buffer": {"type": "uniform", "min_binding_size": layout.size},
    }


def storage_entry(binding: int, visibility=SS.VERTEX | SS.FRAGMENT):
    return {"binding": binding, "visibility": visibility, "buffer": {"type": "read-only-storage"}}


def texture_entry(binding: int, dimension: str = "2d", sample_type: str = "float"):
    return {
        "binding": binding,
        "visibility": SS.FRAGMENT | SS.VERTEX,
        "texture": {"sample_type": sample_type, "view_dimension": dimension},
    }


def sampler_entry(binding: int):
    return {"binding": binding, "visibility": SS.FRAGMENT | SS.VERTEX,
            "sampler": {"type": "filtering"}}


def _linear_to_srgb_u8(c: np.ndarray) -> np.ndarray:
    c = np.clip(c, 0.0, 1.0)
    s = np.where(c <= 0.0031308, c * 12.92, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return np.round(s * 255.0).astype(np.uint8)


class SharedResources:
    """Per-device caches: layouts, samplers, matcap and colormap textures, dummies."""

    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        self.sampler = device.create_sampler(
            mag_filter="linear", min_filter="linear", address_mode_u="clamp-to-edge",
            address_mode_v="clamp-to-edge",
        )
        self.camera_layout = device.create_bind_group_layout(
            label="camera", entries=[uniform_entry(0, CAMERA)]
        )
        self.quantity_layout = device.create_bind_group_layout(
            label="quantity",
            entries=[uniform_entry(0, QUANTITY), storage_entry(1), texture_entry(2),
                     sampler_entry(3)],
        )
        self._matcaps: dict[str, tuple[int, wgpu.GPUTextureView]] = {}
        self._colormaps: dict[str, wgpu.GPUTextureView] = {}
        self._empty_quantity = None
        self._pipelines: dict[tuple, wgpu.GPURenderPipeline] = {}

    # --- textures -------------------------------------------------------------------
    def matcap_view(self, name: str) -> wgpu.GPUTextureView:
        """4-layer sRGB texture array of a material, rebuilt if user materials changed."""
        version = material_version()
        cached = self._matcaps.get(name)
        if cached is not None and cached[0] == version:
            return cached[1]
        imgs = material_images(name)
        layers, h, w, _ = imgs.shape
        rgba = np.empty((layers, h, w, 4), np.uint8)
        rgba[..., :3] = _linear_to_srgb_u8(imgs)
        rgba[..., 3] = 255
        tex = self.device.create_texture(
            label=f"matcap {name}", size=(w, h, layers), format="rgba8unorm-srgb",
            usage=TU.TEXTURE_BINDING | TU.COPY_DST,
        )
        self.device.queue.write_texture(
            {"texture": tex, "origin": (0, 0, 0), "mip_level": 0}, rgba,
            {"offset": 0, "bytes_per_row": w * 4, "rows_per_image": h}, (w, h, layers),
        )
        view = tex.create_view(dimension="2d-array")
        self._matcaps[name] = (version, view)
        return view

    def colormap_view(self, name: str) -> wgpu.GPUTextureView:
        view = self._colormaps.get(name)
        if view is None:
            table = colormap_table(name)
            rgba = np.round(np.clip(table, 0, 1) * 255).astype(np.uint8)
            n = rgba.shape[0]
            tex = self.device.create_texture(
                label=f"colormap {name}", size=(n, 1, 1), format="rgba8unorm-srgb",
                usage=TU.TEXTURE_BINDING | TU.COPY_DST,
            )
            self.device.queue.write_texture(
                {"texture": tex, "origin": (0, 0, 0), "mip_level": 0}, rgba,
                {"offset": 0, "bytes_per_row": n * 4, "rows_per_image": 1}, (n, 1, 1),
            )
            view = tex.create_view()
            self._colormaps[name] = view
        return view

    def bind_layout(self, name: str, entries: list) -> wgpu.GPUBindGroupLayout:
        """A bind group layout shared by every renderer of one kind."""
        return self.pipeline(("bind layout", name),
                             lambda: self.device.create_bind_group_layout(label=name,
                                                                          entries=entries))

    # --- pipelines --------------------------------------------------------------------
    def pipeline(self, key: tuple, build) -> wgpu.GPURenderPipeline:
        """Pipelines shared by every renderer asking with the same key."""
        pipe = self._pipelines.get(key)
        if pipe is None:
            pipe = build()
            self._pipelines[key] = pipe
        return pipe
