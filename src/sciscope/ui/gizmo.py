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
    return [s for s in scene.registry if s.get_transform_gizmo_enabled() and s.is_enabled()]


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
    view = _matrix16(cam.view)
    proj = _matrix16(gl_projection(cam.projection(scene.length_scale)))
    changed = False
    for i, structure in enumerate(structures):
        operations, mode, size = _handles(structure)
        gz.set_gizmo_size_clip_space(GIZMO_SIZE * size)
        for j, operation in enumerate(operations):
            gz.push_id(i * 8 + j)  # one ImGuizmo call per kind of handle
            try:
                obj = _matrix16(structure.get_transform())
                if gz.manipulate(view, proj, operation, mode, obj):
                    changed = _apply_matrix16(structure, obj) or changed
            except Exception:
                log.exception("sciscope: transformation gizmo of %r failed",
                              getattr(structure, "name", structure))
            finally:
                gz.pop_id()
    return changed


def _apply_matrix16(target: Any, m16: Any) -> bool:
    """Set ``target``'s transform from ImGuizmo's column-major matrix, if it is finite
    and invertible; whether it was set."""
    mat = np.array(m16.values, dtype=np.float64).reshape(4, 4).T
    if np.all(np.isfinite(mat)) and abs(np.linalg.det(mat[:3, :3])) > 1e-12:
        target.set_transform(mat)
        return True
    return False


def _handles(target: Any) -> tuple[list[Any], Any, float]:
    """(ImGuizmo operations, mode, size factor) of a gizmo target: a gizmo's allowed
    handles (ImGuizmo takes no combination of them but ``universal``), all of them on a
    structure."""
    if not hasattr(target, "get_allow_translation"):
        return [gz.OPERATION.universal], gz.MODE.world, 1.0
    ops = []
    if target.get_allow_translation():
        ops.append(gz.OPERATION.translate)
    if target.get_allow_rotation():
        ops.append(gz.OPERATION.rotate)
    if target.get_allow_scaling():
        ops.append(gz.OPERATION.scale if target.get_allow_nonuniform_scaling()
                   else gz.OPERATION.scaleu)
    mode = gz.MODE.local if target.get_interact_in_local_space() else gz.MODE.world
    return ops, mode, target.get_gizmo_scale()


def build_inline_transform_ui(gizmo: Any) -> None:
    """Translation, rotation (degrees) and scale fields for ``gizmo``'s transform, and a
    reset button, in the current imgui window."""
    parts = gz.decompose_matrix_to_components(_matrix16(gizmo.get_transform()))
    imgui.push_id(f"inline transform {gizmo.get_name()}")
    edited = False
    for label, field in (("translation", "translation"), ("rotation", "rotation"),
                         ("scale", "scale")):
        values = [float(v) for v in getattr(parts, field).values]
        moved, values = imgui.input_float3(label, values)
        if moved:
            setattr(parts, field, gz.Matrix3([float(v) for v in values]))
            edited = True
    if edited:
        _apply_matrix16(gizmo, gz.recompose_matrix_from_components(parts))
    if imgui.button("reset transform"):
        gizmo.set_transform(np.eye(4))
    imgui.pop_id()


def gizmo_wants_pointer() -> bool:
    """True while the pointer is over a gizmo or drags one."""
    try:
        return bool(gizmo_targets()) and bool(gz.is_over() or gz.is_using())
    except Exception:
        return False
