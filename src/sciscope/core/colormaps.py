"""Colormap tables from the ``cmap`` package, under the names polyscope uses."""

from __future__ import annotations

import functools

import numpy as np

LUT_SIZE = 256

# Polyscope's names mapped onto cmap's namespaced catalog entries (bare names that are
# ambiguous in cmap print a warning, so they are spelled out here).
POLYSCOPE_NAMES = {
    "viridis": "bids:viridis",
    "coolwarm": "matplotlib:coolwarm",
    "blues": "colorbrewer:blues",
    "reds": "colorbrewer:reds",
    "magma": "bids:magma",
    "inferno": "bids:inferno",
    "plasma": "bids:plasma",
    "jet": "matlab:jet",
    "turbo": "google:turbo",
    "rainbow": "gnuplot:rainbow",
    "spectral": "colorbrewer:spectral",
    "piyg": "colorbrewer:piyg",
    "pink-green": "colorbrewer:piyg",
    "gray": "matlab:gray",
    "pink": "matlab:pink",
    "phase": "cmocean:phase",
    "hsv": "matlab:hsv",
    "greys": "colorbrewer:greys",
    "glasbey": "glasbey",
}

DEFAULT_CMAP = {
    "standard": "viridis",
    "symmetric": "coolwarm",
    "magnitude": "blues",
    "categorical": "hsv",
}


def known_colormaps() -> list[str]:
    """The polyscope colormap names (any other ``cmap`` catalog name works too)."""
    return sorted(POLYSCOPE_NAMES)


@functools.lru_cache(maxsize=64)
def colormap_table(name: str) -> np.ndarray:
    """(256, 4) float32 sRGB-encoded RGBA table for a colormap name.

    Raises
    ------
    ValueError
        If neither polyscope nor ``cmap`` knows the name.
    """
    if not isinstance(name, str):
        raise TypeError(f"'cmap' must be a colormap name, got {type(name).__name__}")
    from cmap import Colormap

    key = POLYSCOPE_NAMES.get(name.lower(), name)
    try:
        lut = Colormap(key).lut(LUT_SIZE)
    except (ValueError, KeyError, TypeError):
        raise ValueError(
            f"'cmap' {name!r} is not a known colormap; polyscope names are "
            f"{known_colormaps()} and any name from the cmap catalog is accepted"
        ) from None
    table = np.ascontiguousarray(lut, dtype=np.float32)
    table.setflags(write=False)
    return table


def check_colormap(name: str) -> str:
    """Validate a colormap name, returning it unchanged."""
    colormap_table(name)
    return name
