"""Small cell meshes shared by the unit and render tests."""

from __future__ import annotations

import numpy as np


def hex_grid(n: int) -> tuple[np.ndarray, np.ndarray]:
    """An n x n x n block of hexahedra over [-1, 1]^3: ((n + 1)^3, 3) vertices and
    (n^3, 8) cells in the bottom-face-then-top-face vertex order."""
    g = np.stack(np.meshgrid(*[np.linspace(-1, 1, n + 1)] * 3, indexing="ij"), -1)
    g = g.reshape(-1, 3)

    def idx(i, j, k):
        return (i * (n + 1) + j) * (n + 1) + k

    hexes = [[idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
              idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1),
              idx(i, j + 1, k + 1)]
             for i in range(n) for j in range(n) for k in range(n)]
    return g, np.array(hexes)
