"""Transformation gizmos: ImGuizmo handles on structures with
``set_transform_gizmo_enabled(True)`` and on the enabled free-standing gizmos of
``add_transformation_gizmo``; a drag edits the target's transform."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
from imgui_bundle import imgui, imguizmo

from ..core import transformation_gizmo
from ..core.scene import scene

log = logging.getLogger("sciscope")
gz = imguizmo.im_guizmo

GIZMO_SIZE = 0.2
"""Gizmo size as a fraction of the window height (clip space)."""


def gizmo_structures() -> list[Any]:
    """The registered, enabled structures whose gizmo is on."""
    return [s for s in scene.registry
            if getattr(s, "get_transform_gizmo_enabled", lambda: False)()
            and s.is_enabled()]


def gizmo_targets() -> list[Any]:
    """What the gizmos of this frame edit: structures, then enabled free-standing gizmos."""
    free = [g for g in transformation_gizmo.gizmos.values() if g.get_enabled()]
    return gizmo_structures() + free


def _matrix16(m: np.ndarray) -> Any:
    return gz.Matrix16([float(v) for v in np.asarray(m, float).T.reshape(-1)])  # column-major


def gl_projection(proj: np.ndarray) -> np.ndarray:
    """sciscope's projection (depth in [0, 1]) as OpenGL's (depth in [-1, 1]), ImGuizmo's."""
    out = np.array(proj, dtype=np.float64)
    out[2] = 2.0 * proj[2] - proj[3]
    return out


def draw_gizmos() -> bool:
    """Draw the gizmos of this UI frame; True when one of them changed a transform."""
    structures = gizmo_targets()
    if not structures:
        return False
    cam = scene.camera
    gz.begin_frame()
    io = imgui.get_io()
    gz.set_rect(0.0, 0.0, io.display_size.x, io.display_size.y)
    gz.set_orthographic(cam.projection_mode == "orthographic")
    gz.set_drawlist(imgui.get_background_draw_list())
    gz.set_gizmo_size_clip_space(GIZMO_SIZE)
    view = _matrix16(cam.view)
    proj = _matrix16(gl_projection(cam.projection(scene.length_scale)))
    changed = False
    for i, structure in enumerate(structures):
        gz.push_id(i)
        try:
            obj = _matrix16(structure.get_transform())
            if gz.manipulate(view, proj, gz.OPERATION.universal, gz.MODE.world, obj):
                mat = np.array(obj.values, dtype=np.float64).reshape(4, 4).T
                if np.all(np.isfinite(mat)) and abs(np.linalg.det(mat[:3, :3])) > 1e-12:
                    structure.set_transform(mat)
                    changed = True
        except Exception:
            log.exception("sciscope: transformation gizmo of %r failed",
                          getattr(structure, "name", structure))
        finally:
            gz.pop_id()
    return changed


def gizmo_wants_pointer() -> bool:
    """True while the pointer is over a gizmo or drags one."""
    try:
        return bool(gizmo_targets()) and bool(gz.is_over() or gz.is_using())
    except Exception:
        return False
