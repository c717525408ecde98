"""Parameterization and texture-mapped quantities: options, defaults, validation, seams."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.quantities import (
    ParameterizationQuantity,
    TextureColorQuantity,
    TextureScalarQuantity,
)
from sciscope.quantities.parameterization import CHECKER_LIGHT, PINK

SQ_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
TRIS = np.array([[0, 1, 2], [0, 2, 3]])
UV_V = SQ_V[:, :2]
UV_C = UV_V[TRIS.reshape(-1)]
IMG = np.linspace(0.0, 1.0, 12).reshape(3, 4)


@pytest.fixture
def mesh():
    return ps.register_surface_mesh("mesh", SQ_V, TRIS)


@pytest.fixture
def param(mesh):
    return mesh.add_parameterization_quantity("uv", UV_V)


# --- parameterization: defaults and options ---------------------------------------------


def test_defaults_follow_polyscope(param):
    assert isinstance(param, ParameterizationQuantity)
    assert param.defined_on == "vertices" and param.kind == "parameterization"
    assert param.values.dtype == np.float32 and param.values.shape == (4, 2)
    assert not param.is_enabled() and param.dominant
    assert param.get_viz_style() == "checker"
    assert param.get_coords_type() == "unit"
    assert param.get_checker_size() == 0.02
    assert param.get_checker_colors() == (PINK, CHECKER_LIGHT)
    assert param.get_grid_colors() == ((1.0, 1.0, 1.0), PINK)
    assert param.get_cmap() == "phase"
    assert param.get_alt_darkness() == 0.5
    assert param.get_island_labels() is None
    np.testing.assert_allclose(PINK, np.array([249, 45, 94]) / 255)


def test_corner_values_and_positional_arguments(mesh):
    q = mesh.add_parameterization_quantity("c", UV_C, "corners", "world")
    assert q.defined_on == "corners" and q.values.shape == (6, 2)
    assert q.get_coords_type() == "world"
    assert q.sample_location == "corners"


def test_keyword_options_applied(mesh):
    q = mesh.add_parameterization_quantity(
        "uv", UV_V, enabled=True, viz_style="grid", checker_size=0.1,
        checker_colors=((0, 0, 0), (1, 1, 1)), grid_colors=((1, 0, 0), (0, 0, 1)),
        cmap="viridis", grid_line_width=0.2, alt_darkness=0.3, angle_shift=1.0,
    )
    assert q.is_enabled()
    assert q.get_viz_style() == "grid" and q.get_checker_size() == 0.1
    assert q.get_checker_colors() == ((0, 0, 0), (1, 1, 1))
    assert q.get_grid_colors() == ((1, 0, 0), (0, 0, 1))
    assert q.get_cmap() == "viridis" and q.get_grid_line_width() == 0.2
    assert q.get_alt_darkness() == 0.3 and q.get_angle_shift() == 1.0


def test_none_keywords_mean_not_given(mesh):
    q = mesh.add_parameterization_quantity("uv", UV_V, viz_style=None, checker_size=None,
                                           cmap=None, enabled=None)
    assert q.get_viz_style() == "checker" and q.get_checker_size() == 0.02
    assert not q.is_enabled()


def test_world_checker_size_scales_with_length_scale(param):
    assert param.effective_checker_size(4.0) == pytest.approx(0.02)
    param.set_coords_type("world")
    assert param.effective_checker_size(4.0) == pytest.approx(0.08)


def test_parameterization_is_dominant(mesh):
    s = mesh.add_scalar_quantity("s", np.arange(4.0), enabled=True)
    q = mesh.add_parameterization_quantity("uv", UV_V, enabled=True)
    assert not s.is_enabled() and mesh.dominant_quantity() is q


def test_island_labels_before_style_in_one_call(mesh):
    q = mesh.add_parameterization_quantity("uv", UV_V, viz_style="checker_islands",
                                           island_labels=np.array([3, -1]))
    assert q.get_viz_style() == "checker_islands"
    assert q.get_island_labels().dtype == np.int32
    assert q.get_island_labels().tolist() == [3, -1]


def test_update_values_bumps_version(param):
    v0 = param.data_version
    param.update_values(UV_V * 2)
    assert param.data_version == v0 + 1
    np.testing.assert_allclose(param.coords, UV_V * 2)
    with pytest.raises(ValueError, match="'values'"):
        param.update_values(UV_V[:3])


# --- parameterization: validation -----------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"values": UV_V[:3]}, "'values'"),
        ({"values": np.zeros((4, 3))}, "'values'"),
        ({"values": np.full((4, 2), np.nan)}, "'values'"),
        ({"values": UV_C, "defined_on": "faces"}, "'defined_on'"),
        ({"values": UV_V, "coords_type": "uv"}, "'coords_type'"),
        ({"values": UV_V, "viz_style": "stripes"}, "'viz_style'"),
        ({"values": UV_V, "viz_style": "checker_islands"}, "'viz_style'"),
        ({"values": UV_V, "checker_size": 0.0}, "'checker_size'"),
        ({"values": UV_V, "checker_colors": ((0, 0, 0),)}, "'checker_colors'"),
        ({"values": UV_V, "grid_colors": ((0, 0, 2), (0, 0, 0))}, "'grid_colors'"),
        ({"values": UV_V, "grid_line_width": 1.5}, "'grid_line_width'"),
        ({"values": UV_V, "alt_darkness": -0.1}, "'alt_darkness'"),
        ({"values": UV_V, "cmap": "no-such-map"}, "'cmap'"),
        ({"values": UV_V, "island_labels": [0, 1, 2]}, "'island_labels'"),
        ({"values": UV_V, "island_labels": [0.5, 1]}, "'island_labels'"),
    ],
)
def test_bad_parameterization_changes_nothing(mesh, kwargs, match):
    kwargs = dict(kwargs)
    values = kwargs.pop("values")
    with pytest.raises((ValueError, TypeError), match=match):
        mesh.add_parameterization_quantity("uv", values, **kwargs)
    assert len(mesh.quantities) == 0


def test_unknown_keyword_is_rejected(mesh):
    with pytest.raises(TypeError, match="checker_sise"):
        mesh.add_parameterization_quantity("uv", UV_V, checker_sise=0.1)
    with pytest.raises(TypeError, match="create_curve_network_from_seams"):
        mesh.add_parameterization_quantity("uv", UV_V, create_curve_network_from_seams=3)
    assert len(mesh.quantities) == 0


def test_point_cloud_has_no_parameterization_on_mesh_locations():
    pc = ps.register_point_cloud("pc", SQ_V)
    with pytest.raises(ValueError, match="'defined_on'"):
        pc.add_scalar_quantity("s", IMG, defined_on="texture", param_name="uv")


# --- seams -------------------------------------------------------------------------------


def _edges(arr) -> set[tuple[int, int]]:
    return {tuple(int(v) for v in e) for e in arr}


BOUNDARY = {(0, 1), (1, 2), (2, 3), (0, 3)}


def test_vertex_uvs_have_only_boundary_seams(param):
    assert _edges(param.seam_edges()) == BOUNDARY


def test_continuous_corner_uvs_have_only_boundary_seams(mesh):
    q = mesh.add_parameterization_quantity("c", UV_C, defined_on="corners")
    assert _edges(q.seam_edges()) == BOUNDARY


def test_discontinuous_corner_uvs_cut_the_shared_edge(mesh):
    uv = UV_C.copy()
    uv[3:] += 5.0  # the second triangle's corners move: edge (0, 2) is cut
    q = mesh.add_parameterization_quantity("c", uv, defined_on="corners")
    assert _edges(q.seam_edges()) == BOUNDARY | {(0, 2)}


def test_create_curve_network_from_seams(mesh):
    uv = UV_C.copy()
    uv[3:] += 5.0
    mesh.add_parameterization_quantity("c", uv, defined_on="corners",
                                       create_curve_network_from_seams="")
    cn = ps.get_curve_network("mesh - c - seams")
    assert cn.n_edges() == 5 and cn.n_nodes() == 4
    q = mesh.get_quantity("c")
    named = q.create_curve_network_from_seams("cuts")
    assert ps.has_curve_network("cuts") and named.n_edges() == 5


# --- texture-mapped quantities -------------------------------------------------------------


def test_texture_scalar_defaults(mesh, param):
    q = mesh.add_scalar_quantity("t", IMG, defined_on="texture", param_name="uv")
    assert isinstance(q, TextureScalarQuantity)
    assert q.defined_on == "texture" and q.image_shape == (3, 4)
    assert q.image_origin == "upper_left" and q.get_filter_mode() == "linear"
    assert q.get_vminmax() == pytest.approx((0.0, 1.0))
    assert q.get_cmap() == "viridis"
    np.testing.assert_allclose(q.image, IMG)
    assert q.param is param and q.sample_location == "vertices"


def test_texture_scalar_polyscope_positional_and_options(mesh, param):
    q = mesh.add_scalar_quantity("t", IMG, "texture", "symmetric", "uv", "lower_left",
                                 filter_mode="nearest", cmap="reds", vminmax=(0, 2),
                                 isolines_enabled=True, enabled=True)
    assert q.datatype == "symmetric" and q.image_origin == "lower_left"
    assert q.get_filter_mode() == "nearest" and q.get_cmap() == "reds"
    assert q.get_vminmax() == (0.0, 2.0) and q.options.isolines_enabled
    assert q.is_enabled() and not param.is_enabled()


def test_texture_scalar_nan_is_missing(mesh, param):
    img = IMG.copy()
    img[0, 0] = np.nan
    q = mesh.add_scalar_quantity("t", img, defined_on="texture", param_name="uv")
    assert q.get_vminmax()[0] == pytest.approx(IMG[0, 1])


def test_texture_color_rgb_rgba_and_uint8(mesh, param):
    rgb = mesh.add_color_quantity("c", np.full((2, 3, 3), 255, np.uint8),
                                  defined_on="texture", param_name="uv")
    assert isinstance(rgb, TextureColorQuantity)
    assert rgb.image.shape == (2, 3, 4) and not rgb.has_alpha
    np.testing.assert_allclose(rgb.image, 1.0)
    rgba = mesh.add_color_quantity("c4", np.full((2, 3, 4), 0.5), defined_on="texture",
                                   param_name=param, filter_mode="nearest")
    assert rgba.has_alpha and rgba.get_filter_mode() == "nearest"


def test_texture_follows_its_parameterization(mesh, param):
    q = mesh.add_color_quantity("c", np.ones((2, 2, 3)), defined_on="texture", param_name="uv")
    corners = mesh.add_parameterization_quantity("uv", UV_C, defined_on="corners")
    assert q.param is corners and q.sample_location == "corners"
    mesh.remove_quantity("uv")
    assert q.param is None


def test_texture_update_values_keeps_shape(mesh, param):
    q = mesh.add_scalar_quantity("t", IMG, defined_on="texture", param_name="uv")
    q.update_values(IMG * 2)
    np.testing.assert_allclose(q.image, IMG * 2)
    with pytest.raises(ValueError, match="'values'"):
        q.update_values(IMG[:2])
    c = mesh.add_color_quantity("c", np.ones((2, 2, 3)), defined_on="texture",
                                param_name="uv")
    with pytest.raises(ValueError, match="'values'"):
        c.update_values(np.ones((3, 2, 3)))


@pytest.mark.parametrize(
    "method, values, kwargs, match",
    [
        ("scalar", IMG, {}, "'param_name'"),
        ("scalar", IMG, {}, "'defined_on'"),
        ("scalar", IMG, {"param_name": "nope"}, "'param_name'"),
        ("scalar", IMG, {"param_name": "s"}, "'param_name'"),
        ("scalar", IMG, {"param_name": 3}, "'param_name'"),
        ("scalar", IMG.reshape(-1), {"param_name": "uv"}, "'values'"),
        ("scalar", IMG[..., None], {"param_name": "uv"}, "'values'"),
        ("scalar", np.zeros((0, 4)), {"param_name": "uv"}, "'values'"),
        ("scalar", np.full((2, 2), np.inf), {"param_name": "uv"}, "'values'"),
        ("scalar", IMG, {"param_name": "uv", "image_origin": "top"}, "'image_origin'"),
        ("scalar", IMG, {"param_name": "uv", "filter_mode": "cubic"}, "'filter_mode'"),
        ("color", np.ones((2, 2)), {"param_name": "uv"}, "'values'"),
        ("color", np.ones((2, 2, 2)), {"param_name": "uv"}, "'values'"),
        ("color", np.full((2, 2, 3), 2.0), {"param_name": "uv"}, "'values'"),
        ("color", np.ones((2, 2, 3)), {"param_name": "uv", "image_origin": 1},
         "'image_origin'"),
        ("color", np.ones((2, 2, 3)), {"param_name": "uv", "filter_mode": "x"},
         "'filter_mode'"),
    ],
)
def test_bad_texture_quantity_changes_nothing(mesh, param, method, values, kwargs, match):
    mesh.add_scalar_quantity("s", np.zeros(4))
    before = dict(mesh.quantities)
    add = mesh.add_scalar_quantity if method == "scalar" else mesh.add_color_quantity
    with pytest.raises((ValueError, TypeError), match=match):
        add("t", values, defined_on="texture", **kwargs)
    assert dict(mesh.quantities) == before


def test_parameterization_of_another_mesh_is_rejected(mesh, param):
    other = ps.register_surface_mesh("other", SQ_V, TRIS)
    with pytest.raises(ValueError, match="'param_name'"):
        other.add_scalar_quantity("t", IMG, defined_on="texture", param_name=param)
    with pytest.raises(ValueError, match="'param_name'"):
        other.add_scalar_quantity("t", IMG, defined_on="texture", param_name="uv")
    assert len(other.quantities) == 0


def test_texture_arguments_need_texture_location(mesh, param):
    with pytest.raises(ValueError, match="'param_name'"):
        mesh.add_scalar_quantity("s", np.zeros(4), param_name="uv")
    with pytest.raises(ValueError, match="'image_origin'"):
        mesh.add_color_quantity("c", np.zeros((4, 3)), image_origin="lower_left")
    with pytest.raises(TypeError, match="filter_mode"):
        mesh.add_scalar_quantity("s", np.zeros(4), filter_mode="nearest")
    assert set(mesh.quantities) == {"uv"}


def test_single_color_setters_feed_the_pairs(param):
    param.set_checker_color_1((0.0, 0.0, 0.0))
    param.set_grid_background_color((0.0, 1.0, 0.0))
    assert param.get_checker_colors() == ((0.0, 0.0, 0.0), CHECKER_LIGHT)
    assert param.get_grid_colors() == ((1.0, 1.0, 1.0), (0.0, 1.0, 0.0))
    with pytest.raises(ValueError, match="'grid_line_color'"):
        param.set_grid_line_color((2.0, 0.0, 0.0))
