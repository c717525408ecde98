"""Default structure colors: polyscope's sequence of well-separated hues."""

from __future__ import annotations

import colorsys

import numpy as np

# Polyscope's base color RGB(28, 99, 227); each new structure shifts its hue by the next
# term of the base-2 van der Corput sequence (0, 1/2, 1/4, 3/4, 1/8, ...).
_BASE_HSV = colorsys.rgb_to_hsv(28 / 255, 99 / 255, 227 / 255)
_counter = {"i": 0}


def _van_der_corput(i: int) -> float:
    """The bits of ``i`` mirrored about the binary point: 6 = 0b110 -> 0b0.011 = 3/8."""
    return int(f"{i:b}"[::-1], 2) / (1 << i.bit_length())


#: colors are made this many at a time (a scene of a thousand small structures asked for
#: one at a time spent ~3 us of pure-Python arithmetic on each)
_BLOCK = 256
_colors: list[tuple[float, float, float]] = []  # the sequence so far, whole blocks
#: the van der Corput terms of 0 .. 255 (bit k of i is worth 2^-(k+1): exact sums)
_LOW_TERMS = sum(((np.arange(_BLOCK) >> k) & 1) * 0.5 ** (k + 1) for k in range(8))
#: per hsv_to_rgb sector, which of (v, q, p, t) each of r, g, b takes
_SECTOR_PARTS = np.array([[0, 1, 2, 2, 3, 0], [3, 0, 0, 1, 2, 2], [2, 2, 3, 0, 0, 1]])


def _color_block(b: int) -> list[tuple[float, float, float]]:
    """Colors ``b * _BLOCK`` to ``(b + 1) * _BLOCK - 1``: colorsys.hsv_to_rgb's arithmetic,
    in numpy, on the hues of the van der Corput terms (the same float64 operations, so
    the same colors)."""
    h0, s, v = _BASE_HSV
    # Term of i = 256 b + j: j's 8 bits mirrored, then b's below them (exact in float64).
    h = (h0 + (_LOW_TERMS + _van_der_corput(b) / _BLOCK)) % 1.0
    sector = (h * 6.0).astype(np.int64)
    f = (h * 6.0) - sector
    parts = np.stack([np.full_like(h, v), v * (1.0 - s * f), np.full_like(h, v * (1.0 - s)),
                      v * (1.0 - s * (1.0 - f))])
    rgb = parts[_SECTOR_PARTS[:, sector % 6], np.arange(_BLOCK)]
    return list(map(tuple, rgb.T.tolist()))


#: the first colors are made at import with colorsys: a script showing a few structures
#: does not wait for a block (its first one took ~130 us, numpy's first calls included),
#: nor its first registration for colorsys's first call (~20 us)
_ONE_BY_ONE = 8
_FIRST_COLORS = [colorsys.hsv_to_rgb((_BASE_HSV[0] + _van_der_corput(i)) % 1.0, *_BASE_HSV[1:])
                 for i in range(_ONE_BY_ONE)]


def next_unique_color() -> tuple[float, float, float]:
    """The next default structure color."""
    i = _counter["i"]
    _counter["i"] = i + 1
    if i < _ONE_BY_ONE:
        return _FIRST_COLORS[i]
    while len(_colors) <= i:
        _colors.extend(_color_block(len(_colors) // _BLOCK))
    return _colors[i]


def reset_palette() -> None:
    _counter["i"] = 0
