"""Mesh normals packed in 4 bytes (octahedral snorm16x2) decode within 0.01 degrees."""

from __future__ import annotations

import numpy as np

from sciscope.render.surface_mesh import octahedral_u32


def _decode(u: np.ndarray) -> np.ndarray:
    """What the shader does: unpack2x16snorm, unfold the lower half, normalize."""
    x = np.maximum((u & 0xFFFF).astype(np.uint16).view(np.int16) / 32767.0, -1.0)
    y = np.maximum((u >> 16).astype(np.uint16).view(np.int16) / 32767.0, -1.0)
    z = 1.0 - np.abs(x) - np.abs(y)
    t = np.maximum(-z, 0.0)
    x, y = x + np.where(x >= 0, -t, t), y + np.where(y >= 0, -t, t)
    d = np.stack([x, y, z], axis=1)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def test_round_trip_over_the_sphere_and_the_axes():
    n = np.random.default_rng(0).normal(size=(50_000, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    axes = np.vstack([np.eye(3), -np.eye(3), [[1, 1, -1], [-1, -1, -1]] / np.sqrt(3)])
    n = np.vstack([n, axes])
    packed = octahedral_u32(n)
    assert packed.dtype == np.uint32 and packed.shape == (n.shape[0],)
    cos = np.clip((_decode(packed) * n).sum(axis=1), -1.0, 1.0)
    assert np.degrees(np.arccos(cos)).max() < 0.01
