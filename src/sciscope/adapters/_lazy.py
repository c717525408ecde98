"""Soft dependencies: import on first use, and say which pip extra installs them."""

from __future__ import annotations

import importlib
from types import ModuleType

#: module -> (pip package, sciscope extra or None for a core dependency)
_SOURCES = {
    "pyvista": ("pyvista", "pyvista"),
    "meshio": ("meshio", "pyvista"),
    "trimesh": ("trimesh", None),
    "igl": ("libigl", None),
}


def require(module: str) -> ModuleType:
    """Import ``module`` or raise an ImportError naming what to install."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        package, extra = _SOURCES.get(module, (module, None))
        hint = f"pip install 'sciscope[{extra}]'" if extra else f"pip install {package}"
        raise ImportError(f"sciscope needs the '{package}' package for this: {hint}") from exc
