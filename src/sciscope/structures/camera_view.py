"""Camera views: a camera pose and field of view, drawn as a frustum widget, with images.

The widget is a pyramid from the camera root to the image rectangle at distance
``widget_focal_length`` (relative to the length scale by default) plus a triangle above the
image's top edge marking the up direction. :meth:`CameraView.widget_lines` gives it as nodes
and edges; the renderer draws those as tubes with the curve network renderer.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.camera_parameters import CameraParameters
from ..core.options import Scaled, option
from ..core.palette import next_unique_color
from ..core.validation import check_bool, check_name, check_number
from .structure import Structure, StructureOptions

DEFAULT_FOCAL_LENGTH = 0.05
DEFAULT_THICKNESS = 0.02

#: frustum edges over nodes (root, 4 image corners UL UR LL LR, 3 up-triangle nodes)
WIDGET_EDGES = np.array(
    [[0, 1], [0, 2], [0, 3], [0, 4], [1, 2], [2, 4], [4, 3], [3, 1], [5, 6], [6, 7], [7, 5]],
    dtype=np.uint32,
)


@dataclass(eq=False, repr=False)
class CameraViewOptions(StructureOptions):
    """Options of a camera view."""

    widget_color: tuple[float, float, float] = option((0.0, 0.0, 0.0), doc="frustum color")
    widget_focal_length: Scaled = option(Scaled(DEFAULT_FOCAL_LENGTH),
                                         doc="distance from the root to the drawn image plane")
    widget_thickness: float = option(DEFAULT_THICKNESS,
                                     doc="tube radius, as a fraction of the focal length")


def _check_params(name: str, value: Any) -> CameraParameters:
    if not isinstance(value, CameraParameters):
        raise TypeError(f"'{name}' must be a CameraParameters, got {type(value).__name__}")
    return value


class CameraView(Structure):
    """A camera (pose + intrinsics) in the scene; images can be attached to it."""

    type_name = "Camera View"
    default_location = "image"
    locations = ("image",)

    def __init__(self, name: str, camera_parameters: CameraParameters, **options: Any):
        check_name("name", name)
        self.params = _check_params("camera_parameters", camera_parameters)
        super().__init__(name, CameraViewOptions())
        self._apply_kwargs(options, "register_camera_view")
        self.options.set_passive("widget_color", next_unique_color())

    # --- elements ---------------------------------------------------------------------
    def element_count(self, location: str) -> int:
        return 0

    def object_positions(self) -> np.ndarray:
        """Only the root counts toward the scene extents, as in polyscope."""
        return self.params.get_position().astype(np.float32)[None, :]

    def widget_lines(self, length_scale: float) -> tuple[np.ndarray, np.ndarray]:
        """Frustum widget in object space: ((8, 3) float32 nodes, (11, 2) uint32 edges)."""
        f = self.options.widget_focal_length.resolve(length_scale)
        p = self.params
        root = p.get_position()
        look, up, right = p.get_camera_frame()
        th = np.tan(np.radians(p.get_fov_vertical_deg()) / 2.0) * f
        tw = th * p.get_aspect()
        center = root + f * look
        corners = [center + sy * th * up + sx * tw * right
                   for sy, sx in ((1, -1), (1, 1), (-1, -1), (-1, 1))]
        top = center + th * up
        tri = [top - 0.5 * tw * right, top + 0.5 * tw * right, top + 0.6 * th * up]
        nodes = np.array([root, *corners, *tri], dtype=np.float32)
        return nodes, WIDGET_EDGES

    def widget_radius(self, length_scale: float) -> float:
        return self.options.widget_thickness * self.options.widget_focal_length.resolve(
            length_scale)

    # --- camera -----------------------------------------------------------------------
    def update_camera_parameters(self, camera_parameters: CameraParameters) -> None:
        self.params = _check_params("camera_parameters", camera_parameters)
        self.data_version += 1
        self._changed()

    def get_camera_parameters(self) -> CameraParameters:
        return self.params

    def set_view_to_this_camera(self, with_flight: bool = False) -> None:
        """Move the scene camera to this camera: its view matrix and vertical fov."""
        from .. import _camera_views

        check_bool("with_flight", with_flight)
        _camera_views.set_view_camera_parameters(self.params)

    # --- widget options (polyscope names) -----------------------------------------------
    def set_widget_focal_length(self, val: float, relative: bool = True) -> None:
        v = check_number("val", val, low=0.0, low_open=True)
        self.options.set("widget_focal_length", Scaled(v, check_bool("relative", relative)))

    def get_widget_focal_length(self) -> float:
        from ..core.scene import scene

        return self.options.widget_focal_length.resolve(scene.length_scale)

    def set_widget_thickness(self, val: float) -> None:
        self.options.set("widget_thickness", check_number("val", val, low=0.0, low_open=True))

    def get_widget_thickness(self) -> float:
        return self.options.widget_thickness

    def set_widget_color(self, val: Any) -> None:
        self.options.set("widget_color", self._check_color("val", val))

    def get_widget_color(self) -> tuple[float, float, float]:
        return self.options.widget_color
