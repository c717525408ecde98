"""Image and render-image quantities on any structure (polyscope's floating quantities).

A mixin of :class:`~sciscope.structures.structure.Structure`. The quantities belong to the
structure: listed in its ``quantities``, removed with it. Images are shown in windows of
their own (ui/image_windows.py); render images are composited into the scene with their
depth (render/render_image.py) while the structure is visible. Neither colors the
structure (they are not dominant), and they are not drawn on its geometry.
"""

from __future__ import annotations

from typing import Any

from ..quantities.image import make_image_quantity
from ..quantities.render_image import make_render_image


class ImageQuantityMethods:
    """``add_*_image_quantity`` and ``add_*_render_image_quantity`` on a structure."""

    # --- images (shown in windows) -----------------------------------------------------
    def add_scalar_image_quantity(self, name: str, values: Any,
                                  image_origin: str = "upper_left",
                                  datatype: str = "standard", **options: Any):
        """Add (or replace) an (H, W) scalar image, shown through a colormap.

        ``image_origin`` ('upper_left' or 'lower_left') says where row 0 lies. Options:
        ``enabled``, ``cmap``, ``vminmax``, ``show_fullscreen``, ``show_in_imgui_window``,
        ``show_in_camera_billboard`` (camera views), ``transparency``, isolines...

        Raises
        ------
        ValueError, TypeError
            A malformed image or a bad option; nothing is added.
        """
        options = {**options, "image_origin": image_origin, "datatype": datatype}
        return make_image_quantity(self, "scalar", name, values,
                                   "add_scalar_image_quantity", options)

    def add_color_image_quantity(self, name: str, values: Any,
                                 image_origin: str = "upper_left", **options: Any):
        """Add (or replace) an (H, W, 3) color image (floats in [0, 1] or uint8).

        Options: ``enabled``, ``is_premultiplied``, ``show_fullscreen``,
        ``show_in_imgui_window``, ``show_in_camera_billboard`` (camera views: on by
        default, the window off), ``transparency``.
        """
        options = {**options, "image_origin": image_origin}
        return make_image_quantity(self, "color", name, values,
                                   "add_color_image_quantity", options)

    def add_color_alpha_image_quantity(self, name: str, values: Any,
                                       image_origin: str = "upper_left", **options: Any):
        """Add (or replace) an (H, W, 4) color image with alpha (options as the color one)."""
        options = {**options, "image_origin": image_origin}
        return make_image_quantity(self, "color_alpha", name, values,
                                   "add_color_alpha_image_quantity", options)

    # --- render images (composited into the scene with their depth) ----------------------
    def add_depth_render_image_quantity(self, name: str, depth_values: Any,
                                        normal_values: Any = None,
                                        image_origin: str = "upper_left", color: Any = None,
                                        **options: Any):
        """Add (or replace) an (H, W) depth image (distance along each view ray of the
        scene camera; inf: empty) with optional (H, W, 3) world normals, shaded in one
        ``color``. Options: ``enabled``, ``material``, ``transparency``."""
        options = {**options, "image_origin": image_origin, "color": color}
        return make_render_image(self, "depth", name, depth_values, normal_values, None,
                                 "add_depth_render_image_quantity", options)

    def add_color_render_image_quantity(self, name: str, depth_values: Any,
                                        normal_values: Any, color_values: Any,
                                        image_origin: str = "upper_left", **options: Any):
        """Depth + normals + (H, W, 3) colors, lit by the material."""
        options = {**options, "image_origin": image_origin}
        return make_render_image(self, "color", name, depth_values, normal_values,
                                 color_values, "add_color_render_image_quantity", options)

    def add_scalar_render_image_quantity(self, name: str, depth_values: Any,
                                         normal_values: Any, scalar_values: Any,
                                         image_origin: str = "upper_left", **options: Any):
        """Depth + normals + (H, W) scalars through a colormap (``cmap``, ``vminmax``)."""
        options = {**options, "image_origin": image_origin}
        return make_render_image(self, "scalar", name, depth_values, normal_values,
                                 scalar_values, "add_scalar_render_image_quantity", options)

    def add_raw_color_render_image_quantity(self, name: str, depth_values: Any,
                                            color_values: Any,
                                            image_origin: str = "upper_left",
                                            **options: Any):
        """Depth + (H, W, 3) colors shown exactly as given (no lighting)."""
        options = {**options, "image_origin": image_origin}
        return make_render_image(self, "raw_color", name, depth_values, None, color_values,
                                 "add_raw_color_render_image_quantity", options)

    def add_raw_color_alpha_render_image_quantity(self, name: str, depth_values: Any,
                                                  color_values: Any,
                                                  image_origin: str = "upper_left",
                                                  **options: Any):
        """Depth + (H, W, 4) colors with alpha, shown as given (no lighting)."""
        options = {**options, "image_origin": image_origin}
        return make_render_image(self, "raw_color_alpha", name, depth_values, None,
                                 color_values, "add_raw_color_alpha_render_image_quantity",
                                 options)
