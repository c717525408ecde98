"""Public slice plane functions, with polyscope-py's names.

The planes live in ``scene.slice_planes`` (core/slice_plane.py); every structure type's
shader culls the negative side of each active plane (shaders/snippets/slice_planes.wgsl).
"""

from __future__ import annotations

import numpy as np

from .core.scene import scene
from .core.slice_plane import SlicePlane


def add_slice_plane(name: str | None = None) -> SlicePlane:
    """Add a slice plane and return it (polyscope's ``add_slice_plane``).

    It starts through the origin with normal +x (polyscope's identity pose), active and
    with its plane drawn. ``name`` defaults to ``"Scene Slice Plane N"``.

    Raises
    ------
    ValueError
        A name already taken, or more than ``MAX_SLICE_PLANES`` (32) planes.
    """
    return scene.slice_planes.add(name, np.zeros(3))


def add_scene_slice_plane() -> SlicePlane:
    """Add a slice plane with a generated name (polyscope-py's older name)."""
    return add_slice_plane(None)


def get_slice_plane(name: str) -> SlicePlane:
    """The slice plane named ``name``; ValueError if there is none."""
    return scene.slice_planes.get(name)


def remove_slice_plane(name: str) -> None:
    """Remove the slice plane named ``name``; ValueError if there is none."""
    scene.slice_planes.remove(name)


def remove_last_scene_slice_plane() -> None:
    """Remove the most recently added slice plane (nothing if there are none)."""
    scene.slice_planes.remove_last()


def remove_all_slice_planes() -> None:
    scene.slice_planes.clear()


def get_all_slice_planes() -> list[SlicePlane]:
    return list(scene.slice_planes)
