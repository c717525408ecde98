"""Picking: which structure and element lies under a pixel, and where, in world space."""

from __future__ import annotations

from typing import Any

import numpy as np

from .core.pick import PickResult
from .core.scene import scene
from .core.validation import as_array


def _pixel(screen_coords: Any, buffer_coords: Any, buffer_inds: Any = None) -> tuple[float, float]:
    if buffer_inds is not None:
        if screen_coords is not None or buffer_coords is not None:
            raise ValueError("pass exactly one of 'screen_coords' and 'buffer_inds'")
        inds = np.asarray(buffer_inds)
        if inds.shape != (2,) or not np.issubdtype(inds.dtype, np.integer):
            raise ValueError(f"'buffer_inds' must be two integers, got {buffer_inds!r}")
        return float(inds[0]), float(inds[1])
    if (screen_coords is None) == (buffer_coords is None):
        raise ValueError("pass exactly one of 'screen_coords' and 'buffer_coords'")
    name = "screen_coords" if screen_coords is not None else "buffer_coords"
    xy = as_array(name, screen_coords if screen_coords is not None else buffer_coords,
                  (2,), np.float64)
    if not np.all(np.isfinite(xy)):
        raise ValueError(f"'{name}' must be finite, got {xy.tolist()}")
    # Offscreen and headless outputs have one buffer pixel per screen pixel.
    return float(xy[0]), float(xy[1])


def _world_of_depth(px: int, py: int, view_depth: float) -> np.ndarray:
    """The world point on the view ray through the center of pixel (px, py) at view
    depth ``view_depth`` (-z in view space)."""
    cam = scene.camera
    proj = cam.projection(scene.length_scale)
    ndc = np.array([2.0 * (px + 0.5) / cam.width - 1.0, 1.0 - 2.0 * (py + 0.5) / cam.height])
    xy = ndc / np.diag(proj)[:2]
    if cam.projection_mode == "perspective":
        xy = xy * view_depth
    p_view = np.array([xy[0], xy[1], -view_depth, 1.0])
    p = np.linalg.inv(cam.view) @ p_view
    return p[:3] / p[3]


def pick(screen_coords: Any = None, buffer_coords: Any = None, *,
         buffer_inds: Any = None) -> PickResult:
    """What lies under a pixel: structure, element and world position.

    Parameters
    ----------
    screen_coords : (2,) float, optional
        Pixel (x, y) from the top left of the window.
    buffer_coords : (2,) float, optional
        The same in framebuffer pixels (equal to screen pixels in sciscope's outputs).
    buffer_inds : (2,) int, optional
        polyscope's name for framebuffer pixels: two integers.

    Renders the pick pass for that one pixel (nothing is picked between calls). Disabled
    structures are not picked; vector arrows are not pickable.

    Raises
    ------
    ValueError
        Unless exactly one of the two is given, as two finite numbers.
    """
    x, y = _pixel(screen_coords, buffer_coords, buffer_inds)
    scene.prepare_camera()
    w, h = scene.camera.width, scene.camera.height
    px, py = int(np.floor(x)), int(np.floor(y))
    where = {"screen_coords": (x, y), "buffer_inds": (px, py)}
    if not (0 <= px < w and 0 <= py < h):
        return PickResult(**where)
    from .render.engine import run_on_engine

    sample = run_on_engine("pick", lambda engine: engine.frame_graph.pick(scene, px, py, w, h))
    if sample is None:
        return PickResult(**where)
    position = _world_of_depth(px, py, sample.view_depth)
    local_index, data = sample.renderer.interpret_pick(sample.element, sample.sub)
    structure = sample.renderer.structure
    return PickResult(
        is_hit=True, structure_name=structure.name, structure_type=structure.type_name,
        position=position, depth=float(np.linalg.norm(position - scene.camera.position)),
        local_index=local_index, structure_data=data, **where,
    )


def screen_coords_to_world_position(screen_coords: Any) -> np.ndarray:
    """World point under a pixel (x, y from the top left), from the picked depth.

    Returns (inf, inf, inf) where no structure covers the pixel.
    """
    return pick(screen_coords=screen_coords).position
