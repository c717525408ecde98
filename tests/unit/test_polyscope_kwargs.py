"""Every keyword option polyscope's Python API takes is accepted by sciscope's counterpart.

The names come from the installed polyscope package: its ``**kwargs`` TypedDicts
(``Unpack[ScalarQuantityArgs]`` ...) and the named parameters of its ``register_*``
functions, read by introspection. Each name is passed alone, with a valid value, to the
sciscope function; a rejection as an unexpected keyword fails the test.
"""

from __future__ import annotations

import inspect
import typing

import numpy as np
import pytest

import sciscope as ps

polyscope = pytest.importorskip("polyscope")

SAMPLES = {
    "enabled": True, "vminmax": (0.0, 1.0), "cmap": "blues",
    "onscreen_colorbar_enabled": True, "onscreen_colorbar_location": (12.0, 20.0),
    "isolines_enabled": True, "isoline_style": "contour", "isoline_period": 0.1,
    "isoline_period_relative": True, "isoline_width": 0.1, "isoline_width_relative": True,
    "isoline_darkness": 0.5, "isoline_contour_thickness": 0.5, "is_premultiplied": True,
    "length": 0.1, "radius": 0.01, "color": (1.0, 0.0, 0.0), "material": "flat",
    "grid_colors": ((0, 0, 0), (1, 1, 1)), "checker_colors": ((0, 0, 0), (1, 1, 1)),
    "checker_size": 0.1, "viz_style": "grid", "create_curve_network_from_seams": "seams",
    "enable_gridcube_viz": False, "enable_isosurface_viz": True, "isosurface_level": 0.5,
    "isosurface_color": (1.0, 0.0, 0.0), "slice_planes_affect_isosurface": False,
    "register_isosurface_as_mesh_with_name": "iso mesh",
    "show_fullscreen": True, "show_in_imgui_window": False, "show_in_camera_billboard": True,
    "transparency": 0.5, "allow_fullscreen_compositing": True,
    "dim": (16, 12), "subsample_factor": 2, "miss_dist": 10.0, "miss_dist_relative": False,
    "hit_dist": 1e-3, "hit_dist_relative": False, "step_factor": 0.9,
    "normal_sample_eps": 1e-3, "step_size": 0.05, "step_size_relative": False,
    "n_max_steps": 16,
    # register_* parameters
    "point_render_mode": "quad", "edge_color": (0.0, 0.0, 1.0), "smooth_shade": True,
    "edge_width": 1.0, "back_face_policy": "identical", "back_face_color": (0, 1, 0),
    "interior_color": (0, 1, 0), "cube_size_factor": 0.5, "render_mode": "gridcube",
    "widget_color": (0, 1, 0), "widget_thickness": 0.03, "widget_focal_length": 0.1,
    "wireframe_radius": 2.0, "wireframe_color": (0, 1, 0),
}
#: options a point cloud's parameterization cannot have (no faces): a clear ValueError
NO_FACES = ("island_labels", "create_curve_network_from_seams")


def _typed_keys(func) -> list[str]:
    """The keys of the TypedDict a polyscope function unpacks into its ``**kwargs``."""
    for p in inspect.signature(func).parameters.values():
        if p.kind is p.VAR_KEYWORD and typing.get_origin(p.annotation) is typing.Unpack:
            td = typing.get_args(p.annotation)[0]
            return sorted(td.__required_keys__ | td.__optional_keys__)
    return []


def _named(func, skip: int) -> list[str]:
    """Named parameters of a polyscope function after its ``skip`` positional ones."""
    return [p.name for p in list(inspect.signature(func).parameters.values())[skip:]
            if p.kind is p.POSITIONAL_OR_KEYWORD]


def _camera() -> ps.CameraParameters:
    return ps.CameraParameters(ps.CameraIntrinsics(fov_vertical_deg=60, aspect=4 / 3),
                               ps.CameraExtrinsics(root=(0, 0, 3), look_dir=(0, 0, -1),
                                                   up_dir=(0, 1, 0)))


def _sphere(p):
    return np.linalg.norm(p, axis=1) - 0.5


V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.2]], float)
F = np.array([[0, 1, 2], [1, 3, 2]])


def _labels(kwargs: dict, labels: np.ndarray) -> dict:
    """``island_labels`` need one label per face (per point for the error case)."""
    return {**kwargs, "island_labels": labels} if "island_labels" in kwargs else kwargs


def _mesh():
    return ps.register_surface_mesh("m", V, F)


def _calls():
    """(polyscope function, sciscope call taking **kwargs) pairs."""
    pp = polyscope
    img = np.random.rand(6, 8)
    depth = np.full((6, 8), 2.0)
    normals = np.tile([0.0, 0.0, 1.0], (6, 8, 1))
    pc = lambda: ps.register_point_cloud("pc", V)  # noqa: E731
    cn = lambda: ps.register_curve_network("cn", V, np.array([[0, 1], [1, 2], [2, 3]]))  # noqa: E731
    vm = lambda: ps.register_volume_mesh("vm", V, tets=np.array([[0, 1, 2, 3]]))  # noqa: E731
    vg = lambda: ps.register_volume_grid("vg", (3, 3, 3), (0, 0, 0), (1, 1, 1))  # noqa: E731
    cells = np.array([[0, 0, 0], [1, 0, 0]])
    sg = lambda: ps.register_sparse_volume_grid("sg", (0, 0, 0), (1, 1, 1), cells)  # noqa: E731
    cam = lambda: ps.register_camera_view("cam", _camera())  # noqa: E731
    yield pp.PointCloud.add_scalar_quantity, lambda **k: pc().add_scalar_quantity(
        "s", np.arange(4.0), **k)
    yield pp.PointCloud.add_color_quantity, lambda **k: pc().add_color_quantity(
        "c", np.random.rand(4, 4), **k)
    yield pp.PointCloud.add_vector_quantity, lambda **k: pc().add_vector_quantity(
        "v", np.random.rand(4, 3), **k)
    yield pp.PointCloud.add_parameterization_quantity, lambda **k: \
        pc().add_parameterization_quantity("p", np.random.rand(4, 2),
                                           **_labels(k, np.zeros(4, int)))
    yield pp.SurfaceMesh.add_scalar_quantity, lambda **k: _mesh().add_scalar_quantity(
        "s", np.arange(4.0), **k)
    yield pp.SurfaceMesh.add_color_quantity, lambda **k: _mesh().add_color_quantity(
        "c", np.random.rand(4, 4), **k)
    yield pp.SurfaceMesh.add_vector_quantity, lambda **k: _mesh().add_vector_quantity(
        "v", np.random.rand(4, 3), **k)
    yield pp.SurfaceMesh.add_tangent_vector_quantity, lambda **k: \
        _mesh().add_tangent_vector_quantity("t", np.random.rand(4, 2), np.tile([1, 0, 0], (4, 1)),
                                            np.tile([0, 1, 0], (4, 1)), **k)
    yield pp.SurfaceMesh.add_parameterization_quantity, lambda **k: \
        _mesh().add_parameterization_quantity("p", np.random.rand(6, 2), defined_on="corners",
                                              **_labels(k, np.array([0, 1])))
    yield pp.CurveNetwork.add_scalar_quantity, lambda **k: cn().add_scalar_quantity(
        "s", np.arange(4.0), **k)
    yield pp.CurveNetwork.add_color_quantity, lambda **k: cn().add_color_quantity(
        "c", np.random.rand(4, 3), **k)
    yield pp.CurveNetwork.add_vector_quantity, lambda **k: cn().add_vector_quantity(
        "v", np.random.rand(4, 3), **k)
    yield pp.VolumeMesh.add_scalar_quantity, lambda **k: vm().add_scalar_quantity(
        "s", np.arange(4.0), **k)
    yield pp.VolumeMesh.add_color_quantity, lambda **k: vm().add_color_quantity(
        "c", np.random.rand(4, 3), **k)
    yield pp.VolumeMesh.add_vector_quantity, lambda **k: vm().add_vector_quantity(
        "v", np.random.rand(4, 3), **k)
    yield pp.VolumeGrid.add_scalar_quantity, lambda **k: vg().add_scalar_quantity(
        "s", np.random.rand(3, 3, 3) - 0.5, **k)
    yield pp.VolumeGrid.add_scalar_quantity_from_callable, lambda **k: \
        vg().add_scalar_quantity_from_callable("f", _sphere, **k)
    yield pp.SparseVolumeGrid.add_scalar_quantity, lambda **k: sg().add_scalar_quantity(
        "s", np.arange(2.0), defined_on="cells", **k)
    yield pp.SparseVolumeGrid.add_color_quantity, lambda **k: sg().add_color_quantity(
        "c", np.random.rand(2, 3), defined_on="cells", **k)
    fq = pp.floating_quantities
    for host in (lambda: ps, pc, cam):
        yield fq.add_scalar_image_quantity, lambda h=host, **k: h().add_scalar_image_quantity(
            "si", img, **k)
        yield fq.add_color_image_quantity, lambda h=host, **k: h().add_color_image_quantity(
            "ci", np.random.rand(6, 8, 3), **k)
        yield fq.add_color_alpha_image_quantity, lambda h=host, **k: \
            h().add_color_alpha_image_quantity("cai", np.random.rand(6, 8, 4), **k)
        yield fq.add_depth_render_image_quantity, lambda h=host, **k: \
            h().add_depth_render_image_quantity("d", depth, normals, **k)
        yield fq.add_color_render_image_quantity, lambda h=host, **k: \
            h().add_color_render_image_quantity("cr", depth, normals, np.random.rand(6, 8, 3),
                                                **k)
        yield fq.add_scalar_render_image_quantity, lambda h=host, **k: \
            h().add_scalar_render_image_quantity("sr", depth, normals, img, **k)
        yield fq.add_raw_color_render_image_quantity, lambda h=host, **k: \
            h().add_raw_color_render_image_quantity("rr", depth, np.random.rand(6, 8, 3), **k)
        yield fq.add_raw_color_alpha_render_image_quantity, lambda h=host, **k: \
            h().add_raw_color_alpha_render_image_quantity("rar", depth,
                                                          np.random.rand(6, 8, 4), **k)
    ih = pp.implicit_helpers
    cam_args = {"camera_parameters": _camera(), "dim": (16, 12)}
    yield ih.render_implicit_surface, lambda **k: ps.render_implicit_surface(
        "i", _sphere, "sphere_march", **{**cam_args, **k})
    yield ih.render_implicit_surface_color, lambda **k: ps.render_implicit_surface_color(
        "ic", _sphere, lambda p: np.clip(np.abs(p), 0, 1), "sphere_march", **{**cam_args, **k})
    yield ih.render_implicit_surface_scalar, lambda **k: ps.render_implicit_surface_scalar(
        "is", _sphere, lambda p: p[:, 0], "sphere_march", **{**cam_args, **k})
    yield ih.render_implicit_surface_raw_color, lambda **k: \
        ps.render_implicit_surface_raw_color("ir", _sphere, lambda p: np.clip(np.abs(p), 0, 1),
                                             "sphere_march", **{**cam_args, **k})


def _register_calls():
    """(polyscope register function, its leading positional count, sciscope call)."""
    pp = polyscope
    cells = np.array([[0, 0, 0], [1, 0, 0]])
    yield pp.register_point_cloud, 2, lambda **k: ps.register_point_cloud("pc", V, **k)
    yield pp.register_surface_mesh, 3, lambda **k: ps.register_surface_mesh("m", V, F, **k)
    yield pp.register_curve_network, 3, lambda **k: ps.register_curve_network(
        "cn", V, np.array([[0, 1]]), **k)
    yield pp.register_volume_mesh, 5, lambda **k: ps.register_volume_mesh(
        "vm", V, tets=np.array([[0, 1, 2, 3]]), **k)
    yield pp.register_volume_grid, 4, lambda **k: ps.register_volume_grid(
        "vg", (3, 3, 3), (0, 0, 0), (1, 1, 1), **k)
    yield pp.register_sparse_volume_grid, 4, lambda **k: ps.register_sparse_volume_grid(
        "sg", (0, 0, 0), (1, 1, 1), cells, **k)
    yield pp.register_camera_view, 2, lambda **k: ps.register_camera_view("cam", _camera(), **k)


def _cases():
    for i, (func, call) in enumerate(_calls()):
        for key in _typed_keys(func):
            if key != "camera_parameters":  # every implicit call passes one
                yield pytest.param(call, key, id=f"{func.__qualname__}[{i}]-{key}")
    for func, skip, call in _register_calls():
        for key in _named(func, skip):
            yield pytest.param(call, key, id=f"{func.__name__}-{key}")


@pytest.mark.parametrize("call,key", list(_cases()))
def test_polyscope_keyword_is_accepted(call, key):
    value = SAMPLES.get(key)
    try:
        call(**{key: value})
    except ValueError as e:
        if key in NO_FACES and key in str(e):
            return  # named and explained: a point cloud has no faces
        raise
    except TypeError as e:
        if "unexpected keyword" in str(e):
            pytest.fail(f"{key!r} rejected: {e}")
        raise


def test_every_typed_dict_key_has_a_sample():
    keys = {k for func, _ in _calls() for k in _typed_keys(func)}
    keys |= {k for func, skip, _ in _register_calls() for k in _named(func, skip)}
    assert keys - {"camera_parameters", "island_labels"} <= set(SAMPLES)
    assert {"onscreen_colorbar_enabled", "is_premultiplied", "show_in_camera_billboard"} <= keys
