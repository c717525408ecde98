"""Reading a rendered texture back to numpy through one kept, mappable buffer.

``queue.read_texture`` makes and drops a buffer per call and copies the pixels twice;
a screenshot loop (benchmarks, videos, notebooks) reads the same size every frame.
"""

from __future__ import annotations

import numpy as np
import wgpu

from .._threads import run_bands
from ..core.validation import cast_threads
from .resources import BU

ROW_ALIGN = 256  # WebGPU's bytes_per_row alignment for texture-to-buffer copies
PARALLEL_COPY_BYTES = 1 << 22  # smaller images are copied by the caller alone


class TextureReader:
    """Reads whole RGBA8 textures into (H, W, 4) uint8 arrays."""

    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        self._buffer: wgpu.GPUBuffer | None = None

    def read(self, texture: wgpu.GPUTexture, width: int, height: int) -> np.ndarray:
        """A new array holding ``texture``'s pixels (4 bytes each), rows from the top."""
        encoder = self.device.create_command_encoder(label="readback")
        self.encode_copy(encoder, texture, width, height)
        self.device.queue.submit([encoder.finish()])
        return self.take(width, height)

    def encode_copy(self, encoder: wgpu.GPUCommandEncoder, texture: wgpu.GPUTexture,
                    width: int, height: int) -> None:
        """Record the copy of ``texture`` into the kept buffer (at the end of a frame's own
        commands: one submit less); :meth:`take` then reads it, once submitted."""
        row, size = _layout(width, height)
        if self._buffer is None or self._buffer.size < size:
            if self._buffer is not None:
                self._buffer.destroy()
            self._buffer = self.device.create_buffer(
                label="readback", size=size, usage=BU.COPY_DST | BU.MAP_READ)
        encoder.copy_texture_to_buffer(
            {"texture": texture, "origin": (0, 0, 0), "mip_level": 0},
            {"buffer": self._buffer, "offset": 0, "bytes_per_row": row,
             "rows_per_image": height},
            (width, height, 1))

    def take(self, width: int, height: int) -> np.ndarray:
        """The pixels of the copy :meth:`encode_copy` recorded, once its commands are
        submitted: a new (height, width, 4) array."""
        row, size = _layout(width, height)
        self._buffer.map_sync("read", 0, size)
        try:
            mapped = np.frombuffer(self._buffer.read_mapped(0, size, copy=False), np.uint8)
            # One copy, dropping the row padding; a big image's in bands on the cast
            # threads (one core of a GPU host copied 8 MB in 1-2 ms).
            rows = mapped.reshape(height, row)[:, :width * 4].reshape(height, width, 4)
            out = np.empty(rows.shape, np.uint8)
            pool, workers = cast_threads() if size >= PARALLEL_COPY_BYTES else (None, 1)
            run_bands(pool, workers, height, lambda band: np.copyto(out[band], rows[band]))
            return out
        finally:
            self._buffer.unmap()

    def release(self) -> None:
        if self._buffer is not None:
            self._buffer.destroy()
            self._buffer = None


def _layout(width: int, height: int) -> tuple[int, int]:
    """Bytes a row of the kept buffer holds (aligned) and bytes of the whole image."""
    row = -(-width * 4 // ROW_ALIGN) * ROW_ALIGN
    return row, row * height
