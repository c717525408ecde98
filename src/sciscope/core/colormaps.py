"""Colormap tables from the ``cmap`` package, under the names polyscope uses."""

from __future__ import annotations

import functools
import importlib.util
import os

import numpy as np

from .. import _cache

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


# Colormaps read from image files by load_color_map, by their exact names.
_loaded: dict[str, np.ndarray] = {}


def known_colormaps() -> list[str]:
    """The polyscope colormap names and the loaded ones (any other ``cmap`` catalog name
    works too)."""
    return sorted(POLYSCOPE_NAMES) + sorted(_loaded)


def colormap_table(name: str) -> np.ndarray:
    """(256, 4) float32 sRGB-encoded RGBA table for a colormap name.

    Raises
    ------
    ValueError
        If neither polyscope, ``cmap`` nor :func:`load_color_map` knows the name.
    """
    if not isinstance(name, str):
        raise TypeError(f"'cmap' must be a colormap name, got {type(name).__name__}")
    loaded = _loaded.get(name)
    return loaded if loaded is not None else _catalog_table(name)


def load_color_map(cmap_name: str, filename: str | os.PathLike) -> None:
    """Add a colormap named ``cmap_name`` from an image file whose colors run from left
    (lowest value) to right; its middle row is resampled to the table's 256 entries.

    Raises
    ------
    ValueError
        If the name is taken (a polyscope, ``cmap`` or loaded name) or the file is not a
        readable image at least 2 pixels wide.
    """
    if not isinstance(cmap_name, str) or not cmap_name:
        raise TypeError(f"'cmap_name' must be a non-empty string, got {cmap_name!r}")
    if not isinstance(filename, (str, os.PathLike)):
        raise TypeError(f"'filename' must be a path, got {type(filename).__name__}")
    try:
        colormap_table(cmap_name)
    except ValueError:
        pass
    else:
        raise ValueError(f"'cmap_name' {cmap_name!r} already names a colormap")
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(filename) as img:
            pixels = np.asarray(img.convert("RGB"), dtype=np.float32) / 255.0
    except (OSError, UnidentifiedImageError) as exc:
        raise ValueError(f"'filename' {os.fspath(filename)!r} is not a readable image: "
                         f"{exc}") from None
    if pixels.shape[1] < 2:
        raise ValueError(f"'filename' image must be at least 2 pixels wide, got "
                         f"{pixels.shape[1]}")
    row = pixels[pixels.shape[0] // 2]
    at = np.linspace(0.0, row.shape[0] - 1.0, LUT_SIZE)
    table = np.ones((LUT_SIZE, 4), np.float32)
    for c in range(3):
        table[:, c] = np.interp(at, np.arange(row.shape[0]), row[:, c])
    table.setflags(write=False)
    _loaded[cmap_name] = table


@functools.lru_cache(maxsize=64)
def _catalog_table(name: str) -> np.ndarray:
    key = POLYSCOPE_NAMES.get(name.lower(), name)
    if key in POLYSCOPE_NAMES.values():
        # Importing cmap and building its catalog is most of a cold start's colormap
        # cost, so the standard tables are kept in the user cache.
        return _cache.cached_array("colormap", (key, str(LUT_SIZE), *_cmap_stamp()),
                                   lambda: _cmap_lut(name, key), np.float32)
    table = _cmap_lut(name, key)
    table.setflags(write=False)
    return table


def _cmap_lut(name: str, key: str) -> np.ndarray:
    from cmap import Colormap

    try:
        lut = Colormap(key).lut(LUT_SIZE)
    except (ValueError, KeyError, TypeError):
        raise ValueError(
            f"'cmap' {name!r} is not a known colormap; polyscope names are "
            f"{known_colormaps()} and any name from the cmap catalog is accepted"
        ) from None
    return np.ascontiguousarray(lut, dtype=np.float32)


@functools.lru_cache(maxsize=1)
def _cmap_stamp() -> tuple[str, str]:
    """Where the installed cmap lives and when it was written: a new version is a new key."""
    spec = importlib.util.find_spec("cmap")
    origin = (spec.origin if spec else None) or "cmap"
    try:
        return origin, str(os.stat(origin).st_mtime_ns)
    except OSError:
        return origin, "?"


def check_colormap(name: str) -> str:
    """Validate a colormap name, returning it unchanged."""
    colormap_table(name)
    return name
