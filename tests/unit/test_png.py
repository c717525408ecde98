"""The PNG writer: files any decoder reads back to the same pixels."""

from __future__ import annotations

import io
import zlib

import numpy as np
import pytest
from PIL import Image

from sciscope._png import encode_png


@pytest.mark.parametrize("shape", [(1, 1, 4), (3, 5, 3), (2, 2, 4), (7, 1000, 4),
                                   (1080, 1920, 4), (1081, 333, 3)])
def test_pixels_come_back_exactly(shape):
    img = np.random.default_rng(sum(shape)).integers(0, 256, shape, dtype=np.uint8)
    back = Image.open(io.BytesIO(encode_png(img)))
    assert back.mode == ("RGBA" if shape[2] == 4 else "RGB")
    assert np.array_equal(np.asarray(back), img)


def test_one_zlib_stream_with_its_checksum_over_several_strips():
    img = np.zeros((1024, 1024, 4), np.uint8)
    img[::3, ::5] = (255, 10, 20, 255)  # some structure, several strips' worth of bytes
    data = encode_png(img)
    length = int.from_bytes(data[33:37], "big")
    assert data[37:41] == b"IDAT"
    raw = zlib.decompress(data[41:41 + length])  # raises on a bad stream or checksum
    assert len(raw) == 1024 * (1024 * 4 + 1)
    assert data.endswith(b"IEND\xaeB`\x82")


def test_a_view_with_strides_is_written_as_its_pixels():
    img = np.random.default_rng(1).integers(0, 256, (40, 60, 4), dtype=np.uint8)
    flipped = img[::-1, ::2]
    assert np.array_equal(np.asarray(Image.open(io.BytesIO(encode_png(flipped)))), flipped)


@pytest.mark.parametrize("bad", [np.zeros((4, 4, 4), np.float32), np.zeros((4, 4), np.uint8),
                                 np.zeros((4, 4, 2), np.uint8)])
def test_other_arrays_are_refused(bad):
    with pytest.raises(ValueError, match="'img' must be"):
        encode_png(bad)
