"""polyscope-py 2.6.1 call conventions and defaults that scripts rely on.

Each test pins one measured polyscope behaviour.
"""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

PTS = np.arange(15, dtype=float).reshape(5, 3)


def test_module_functions_exist():
    for name in (
        "register_point_cloud", "register_surface_mesh", "get_point_cloud", "get_surface_mesh",
        "has_point_cloud", "has_surface_mesh", "remove_point_cloud", "remove_surface_mesh",
        "remove_all_structures", "look_at", "look_at_dir", "get_view_as_json",
        "set_view_from_json", "set_up_dir", "set_front_dir", "screen_coords_to_world_ray",
        "set_view_projection_mode", "set_vertical_fov_degrees", "get_vertical_fov_degrees",
        "reset_camera_to_home_view", "set_camera_view_matrix", "set_window_size",
        "get_length_scale", "get_bounding_box", "set_length_scale", "set_bounding_box",
        "set_automatically_compute_scene_extents",
    ):  # fmt: skip
        assert callable(getattr(ps, name)), name


def test_scalar_quantity_methods_return_quantity_objects():
    pc = ps.register_point_cloud("pc", PTS)
    q = pc.add_scalar_quantity(
        "s", np.arange(5.0), enabled=True, vminmax=(0, 1), cmap="viridis", isolines_enabled=False
    )
    assert q is pc.get_quantity("s")


def test_mesh_scalar_positional_defined_on_and_datatype():
    m = ps.register_surface_mesh("m", np.eye(3), [[0, 1, 2]])
    q = m.add_scalar_quantity("s", [1.0], "faces", "symmetric")
    assert q.defined_on == "faces" and q.datatype == "symmetric"


def test_point_cloud_scalar_positional_datatype():
    pc = ps.register_point_cloud("pc", PTS)
    q = pc.add_scalar_quantity("s", np.arange(5.0) - 2.0, "symmetric")
    assert q.datatype == "symmetric"


def test_scalar_kwargs_none_mean_not_given():
    pc = ps.register_point_cloud("pc", PTS)
    q = pc.add_scalar_quantity("s", np.arange(5.0), cmap=None, vminmax=None, isolines_enabled=None)
    assert q.get_cmap() == "viridis"
    assert q.get_vminmax() == (0.0, 4.0)


def test_scalar_kwarg_isoline_period():
    pc = ps.register_point_cloud("pc", PTS)
    q = pc.add_scalar_quantity("s", np.arange(5.0), isolines_enabled=True, isoline_period=0.5)
    assert q.effective_isoline_period() == pytest.approx(0.5)


def test_constant_scalar_range_is_widened():
    pc = ps.register_point_cloud("pc", PTS)
    lo, hi = pc.add_scalar_quantity("s", np.full(5, 2.0)).get_vminmax()
    assert lo < 2.0 < hi
    assert (lo + hi) / 2 == pytest.approx(2.0)


def test_all_nan_scalar_range_is_minus_one_one():
    pc = ps.register_point_cloud("pc", PTS)
    assert pc.add_scalar_quantity("s", np.full(5, np.nan)).get_vminmax() == (-1.0, 1.0)
