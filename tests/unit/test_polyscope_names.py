"""Every module function and structure method of polyscope's Python API exists in sciscope
(the installed polyscope, from the bench extra, is the reference)."""

from __future__ import annotations

import importlib
import inspect

import pytest

import sciscope as ps

polyscope = pytest.importorskip("polyscope")

# polyscope's own plumbing: argument processing, glm conversions, enum conversion and the
# CUDA/OpenGL buffer interop, none of which a script calls.
NOT_API = {"degrees", "radians", "from_enum", "to_enum", "ensure_device_interop_funcs_resolve",
           "resolve_default_device_interop_funcs", "set_device_interop_funcs",
           "get_final_scene_color_texture_native_handle", "get_quantity_buffer",
           "get_buffer", "append_pick_data", "check_shape", "check_index_array"}
NOT_API_PREFIXES = ("check_", "process_", "glm")

STRUCTURES = {
    "PointCloud": "point_cloud", "SurfaceMesh": "surface_mesh",
    "CurveNetwork": "curve_network", "VolumeMesh": "volume_mesh",
    "VolumeGrid": "volume_grid", "SparseVolumeGrid": "sparse_volume_grid",
    "CameraView": "camera_view",
}


def _api(names):
    return sorted(n for n in names if not n.startswith("_") and n not in NOT_API
                  and not n.startswith(NOT_API_PREFIXES))


def test_every_polyscope_module_function_exists():
    functions = [n for n in dir(polyscope) if inspect.isfunction(getattr(polyscope, n))
                 and getattr(polyscope, n).__module__.startswith("polyscope")]
    assert len(functions) > 200
    missing = [n for n in _api(functions) if not callable(getattr(ps, n, None))]
    assert missing == []


@pytest.mark.parametrize("cls", sorted(STRUCTURES))
def test_every_polyscope_structure_method_exists(cls):
    theirs = getattr(importlib.import_module(f"polyscope.{STRUCTURES[cls]}"), cls)
    ours = getattr(ps, cls)
    missing = [n for n in _api(dir(theirs)) if callable(getattr(theirs, n))
               and not callable(getattr(ours, n, None))]
    assert missing == []
