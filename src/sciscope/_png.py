"""PNG files of rendered frames, encoded several times faster than Pillow's writer.

Every row gets PNG's "Sub" filter (each byte minus the byte one pixel to its left), one
numpy pass, instead of Pillow's per-row choice among five filters; the filtered rows are
deflated at level 1 in strips on the cast threads (zlib releases the GIL), each strip
ending on a byte boundary so that the strips join into one zlib stream. A 1280x720 RGBA
frame: 44 ms with Pillow at level 1, 17 ms on one thread here, for a file ~10% larger.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

from ._threads import run_parts
from .core.validation import cast_threads

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOR_TYPES = {3: 2, 4: 6}  # channels -> PNG color type (RGB, RGBA)
_MIN_STRIP_BYTES = 1 << 18  # smaller strips are not worth a thread


def encode_png(img: np.ndarray) -> bytes:
    """The PNG file of an (H, W, 3 or 4) uint8 image, top row first."""
    if img.dtype != np.uint8 or img.ndim != 3 or img.shape[2] not in _COLOR_TYPES:
        raise ValueError(f"'img' must be (H, W, 3 or 4) uint8, got {img.dtype} {img.shape}")
    height, width, channels = img.shape
    rows = np.ascontiguousarray(img).reshape(height, width * channels)
    filtered = np.empty((height, width * channels + 1), np.uint8)
    filtered[:, 0] = 1  # Sub
    filtered[:, 1:1 + channels] = rows[:, :channels]
    np.subtract(rows[:, channels:], rows[:, :-channels], out=filtered[:, 1 + channels:])
    header = struct.pack(">IIBBBBB", width, height, 8, _COLOR_TYPES[channels], 0, 0, 0)
    return b"".join((_SIGNATURE, _chunk(b"IHDR", header), _chunk(b"IDAT", _deflate(filtered)),
                     _chunk(b"IEND", b"")))


def _deflate(filtered: np.ndarray) -> bytes:
    """One zlib stream (level 1) of the filtered rows, deflated in strips."""
    pool, workers = cast_threads()
    strips = max(1, min(workers if pool is not None else 1,
                        filtered.nbytes // _MIN_STRIP_BYTES, filtered.shape[0]))
    bounds = np.linspace(0, filtered.shape[0], strips + 1).astype(int)
    parts = [filtered[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
    last = len(parts) - 1

    def deflate(i: int) -> bytes:
        packer = zlib.compressobj(1, zlib.DEFLATED, -15)  # raw deflate: the header is ours
        body = packer.compress(parts[i])
        return body + packer.flush(zlib.Z_FINISH if i == last else zlib.Z_SYNC_FLUSH)

    bodies = run_parts(pool, [lambda i=i: deflate(i) for i in range(len(parts))],
                       workers - 1)
    checksum = zlib.adler32(filtered)
    return b"\x78\x01" + b"".join(bodies) + struct.pack(">I", checksum)


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
