"""Default structure colors: polyscope's sequence of well-separated hues."""

from __future__ import annotations

import colorsys

# Polyscope's base color RGB(28, 99, 227); each new structure shifts its hue by the next
# term of the base-2 van der Corput sequence (0, 1/2, 1/4, 3/4, 1/8, ...).
_BASE_HSV = colorsys.rgb_to_hsv(28 / 255, 99 / 255, 227 / 255)
_counter = {"i": 0}


def _van_der_corput(i: int) -> float:
    """The bits of ``i`` mirrored about the binary point: 6 = 0b110 -> 0b0.011 = 3/8."""
    return int(f"{i:b}"[::-1], 2) / (1 << i.bit_length())


def next_unique_color() -> tuple[float, float, float]:
    """The next default structure color."""
    h, s, v = _BASE_HSV
    i = _counter["i"]
    _counter["i"] += 1
    return colorsys.hsv_to_rgb((h + _van_der_corput(i)) % 1.0, s, v)


def reset_palette() -> None:
    _counter["i"] = 0
