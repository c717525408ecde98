"""Every module function and structure method of polyscope's Python API exists in sciscope
(the installed polyscope, from the bench extra, is the reference)."""

from __future__ import annotations

import importlib
import inspect

import numpy as np
import pytest

import sciscope as ps

polyscope = pytest.importorskip("polyscope")

# polyscope's own plumbing: argument processing, glm conversions, enum conversion and the
# CUDA/OpenGL buffer interop, none of which a script calls.
NOT_API = {"degrees", "radians", "from_enum", "to_enum", "ensure_device_interop_funcs_resolve",
           "resolve_default_device_interop_funcs", "set_device_interop_funcs",
           "get_final_scene_color_texture_native_handle", "append_pick_data",
           "check_shape", "check_index_array"}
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


@pytest.mark.parametrize("cls", ["SlicePlane", "Group", "TransformationGizmo",
                                 "CameraParameters", "CameraIntrinsics", "CameraExtrinsics"])
def test_every_method_of_polyscopes_other_classes_exists(cls):
    theirs = getattr(importlib.import_module("polyscope.core"), cls)
    ours = getattr(ps, cls)
    missing = [n for n in _api(dir(theirs)) if callable(getattr(theirs, n))
               and not callable(getattr(ours, n, None))]
    assert missing == []


def test_group_child_names_and_camera_rotation_translation():
    a = ps.register_point_cloud("a", np.zeros((2, 3)))
    top, child = ps.create_group("top"), ps.create_group("child")
    top.add_child_group(child)
    top.add_child_structure(a)
    assert top.get_child_group_names() == ["child"]
    assert top.get_child_structure_names() == ["a"] and child.get_child_group_names() == []
    params = ps.CameraParameters(ps.CameraIntrinsics(fov_vertical_deg=50, aspect=1.5),
                                 ps.CameraExtrinsics(root=(1, 2, 3), look_dir=(0, 0, -1),
                                                     up_dir=(0, 1, 0)))
    R, T = params.get_R(), params.get_T()
    np.testing.assert_allclose(R, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(R @ [1, 2, 3] + T, 0, atol=1e-12)  # the root maps to 0
    np.testing.assert_allclose(params.get_E()[:3, :3], R)
