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
_blocks: dict[int, list[tuple[float, float, float]]] = {}


def _color_block(b: int) -> list[tuple[float, float, float]]:
    """Colors ``b * _BLOCK`` to ``(b + 1) * _BLOCK - 1``: colorsys.hsv_to_rgb's arithmetic,
    in numpy, on the hues of the van der Corput terms (the same float64 operations, so
    the same colors)."""
    h0, s, v = _BASE_HSV
    ids = np.arange(b * _BLOCK, (b + 1) * _BLOCK, dtype=np.int64)
    # _van_der_corput of each: bit k of i is worth 2^-(k+1) (exact sums of powers of two)
    terms = np.zeros(_BLOCK)
    for k in range(int(ids[-1]).bit_length()):
        terms += ((ids >> k) & 1) * 0.5 ** (k + 1)
    h = (h0 + terms) % 1.0
    sector = (h * 6.0).astype(np.int64)
    f = (h * 6.0) - sector
    p = np.full_like(h, v * (1.0 - s))
    q = v * (1.0 - s * f)
    t = v * (1.0 - s * (1.0 - f))
    vv = np.full_like(h, v)
    sector %= 6
    r = np.choose(sector, [vv, q, p, p, t, vv])
    g = np.choose(sector, [t, vv, vv, q, p, p])
    bl = np.choose(sector, [p, p, t, vv, vv, q])
    return list(zip(r.tolist(), g.tolist(), bl.tolist(), strict=True))


def next_unique_color() -> tuple[float, float, float]:
    """The next default structure color."""
    i = _counter["i"]
    _counter["i"] += 1
    block = _blocks.get(i // _BLOCK)
    if block is None:
        block = _blocks[i // _BLOCK] = _color_block(i // _BLOCK)
    return block[i % _BLOCK]


def reset_palette() -> None:
    _counter["i"] = 0
