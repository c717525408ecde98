"""Camera views, the scene camera as CameraParameters, and floating image quantities."""

from __future__ import annotations

from typing import Any

import numpy as np

from .core.camera_parameters import CameraExtrinsics, CameraIntrinsics, CameraParameters
from .core.scene import scene
from .core.validation import check_name
from .quantities.image import floating_images, make_image_quantity
from .quantities.render_image import make_render_image
from .structures.camera_view import CameraView


def register_camera_view(name: str, camera_parameters: CameraParameters,
                         **options: Any) -> CameraView:
    """Register a camera (pose + field of view), drawn as a frustum widget.

    Options (polyscope's keywords): ``enabled``, ``widget_color``, ``widget_thickness``
    (fraction of the focal length), ``widget_focal_length`` (relative to the length scale),
    ``transparency``.

    Raises
    ------
    ValueError, TypeError
        For parameters that are not a CameraParameters or bad options; nothing is registered.
    """
    return scene.registry.add(CameraView(name, camera_parameters, **options))


def get_camera_view(name: str) -> CameraView:
    return scene.registry.get(CameraView.type_name, check_name("name", name))


def has_camera_view(name: str) -> bool:
    return scene.registry.has(CameraView.type_name, check_name("name", name))


def remove_camera_view(name: str, error_if_absent: bool = True) -> None:
    scene.registry.remove_by_name(CameraView.type_name, check_name("name", name),
                                  error_if_absent)


def get_view_camera_parameters() -> CameraParameters:
    """The scene camera as CameraParameters (vertical fov, window aspect, view matrix)."""
    scene.prepare_camera()
    cam = scene.camera
    return CameraParameters(
        CameraIntrinsics(fov_vertical_deg=cam.fov_deg, aspect=cam.aspect),
        CameraExtrinsics(mat=cam.view),
    )


def set_view_camera_parameters(params: CameraParameters) -> None:
    """Move the scene camera: view matrix and vertical fov from ``params`` (the window
    keeps its aspect ratio, as in polyscope)."""
    if not isinstance(params, CameraParameters):
        raise TypeError(f"'params' must be a CameraParameters, got {type(params).__name__}")
    fov = params.get_fov_vertical_deg()
    if not 1.0 <= fov <= 170.0:
        raise ValueError(f"'params' vertical fov must lie in [1, 170] degrees, got {fov}")
    scene.prepare_camera()
    cam = scene.camera
    cam.set_fov(fov)
    cam.set_view(params.get_E())
    # Orbit about a point in front of the camera, at the current view distance.
    dist = float(np.linalg.norm(cam.position - cam.view_center)) or scene.length_scale
    cam.view_center = params.get_position() + dist * params.get_look_dir()
    scene._home_pending = False


# --- floating images (polyscope's floating quantities) -----------------------------------
def add_scalar_image_quantity(name: str, values: Any, **options: Any):
    """(H, W) scalar image on no structure. Options: ``enabled``, ``image_origin``
    ('upper_left' or 'lower_left'), ``datatype``, ``cmap``, ``vminmax``, ``show_fullscreen``,
    ``show_in_imgui_window``, ``transparency`` (of the fullscreen image)."""
    return make_image_quantity(floating_images, "scalar", name, values,
                               "add_scalar_image_quantity", options)


def add_color_image_quantity(name: str, values: Any, **options: Any):
    """(H, W, 3) color image on no structure. Options: ``enabled``, ``image_origin``,
    ``is_premultiplied``, ``show_fullscreen``, ``show_in_imgui_window``, ``transparency``."""
    return make_image_quantity(floating_images, "color", name, values,
                               "add_color_image_quantity", options)


def add_color_alpha_image_quantity(name: str, values: Any, **options: Any):
    """(H, W, 4) color image with alpha on no structure (options as the color image)."""
    return make_image_quantity(floating_images, "color_alpha", name, values,
                               "add_color_alpha_image_quantity", options)


def get_floating_quantity(name: str):
    return floating_images.get_quantity(check_name("name", name))


def get_quantity_buffer(quantity_name: str, buffer_name: str):
    """The named array ('values', 'colors') of a floating quantity, to read or replace; a
    structure's quantities have ``structure.get_quantity_buffer``."""
    from .structures.buffers import quantity_buffer

    return quantity_buffer(get_floating_quantity(quantity_name), buffer_name)


def has_floating_quantity(name: str) -> bool:
    return floating_images.has_quantity(check_name("name", name))


def remove_floating_quantity(name: str, error_if_absent: bool = False) -> None:
    floating_images.remove_quantity(check_name("name", name), error_if_absent)


def remove_all_floating_quantities() -> None:
    floating_images.remove_all_quantities()


# --- render images: depth-composited into the scene --------------------------------------
def add_depth_render_image_quantity(name: str, depth_values: Any, normal_values: Any = None,
                                    **options: Any):
    """(H, W) depth (distance along each view ray of the scene camera; inf: empty) and
    optional (H, W, 3) world normals, shaded in one ``color``. Options: ``enabled``,
    ``image_origin``, ``color``, ``material``, ``transparency``."""
    return make_render_image(floating_images, "depth", name, depth_values, normal_values,
                             None, "add_depth_render_image_quantity", options)


def add_color_render_image_quantity(name: str, depth_values: Any, normal_values: Any,
                                    color_values: Any, **options: Any):
    """Depth + normals + (H, W, 3) colors, lit by the material."""
    return make_render_image(floating_images, "color", name, depth_values, normal_values,
                             color_values, "add_color_render_image_quantity", options)


def add_scalar_render_image_quantity(name: str, depth_values: Any, normal_values: Any,
                                     scalar_values: Any, **options: Any):
    """Depth + normals + (H, W) scalars through a colormap (``cmap``, ``vminmax``)."""
    return make_render_image(floating_images, "scalar", name, depth_values, normal_values,
                             scalar_values, "add_scalar_render_image_quantity", options)


def add_raw_color_render_image_quantity(name: str, depth_values: Any, color_values: Any,
                                        **options: Any):
    """Depth + (H, W, 3) colors shown exactly as given (no lighting)."""
    return make_render_image(floating_images, "raw_color", name, depth_values, None,
                             color_values, "add_raw_color_render_image_quantity", options)


def add_raw_color_alpha_render_image_quantity(name: str, depth_values: Any, color_values: Any,
                                              **options: Any):
    """Depth + (H, W, 4) colors with alpha, shown as given."""
    return make_render_image(floating_images, "raw_color_alpha", name, depth_values, None,
                             color_values, "add_raw_color_alpha_render_image_quantity",
                             options)
