"""Scene-wide options and the one scene every public function works on."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .camera import Camera
from .groups import GroupRegistry
from .options import Options, option
from .registry import Registry, is_enabled
from .slice_plane import SlicePlaneSet


@dataclass(eq=False, repr=False)
class SceneOptions(Options):
    """Scene-wide settings: background, ground, transparency, tone mapping, SSAO, SSAA."""

    background_color: tuple[float, float, float, float] = option(
        (1.0, 1.0, 1.0, 0.0), doc="RGBA clear color (alpha used for transparent screenshots)"
    )
    ground_plane_mode: str = option(
        "tile", tier="pipeline", doc="'none', 'tile', 'tile_reflection' or 'shadow_only'"
    )
    shadow_blur_iters: int = option(2, doc="ground shadow blur radius ('shadow_only')")
    shadow_darkness: float = option(0.25, doc="ground shadow darkness in [0, 1]",
                                    range=(0.0, 1.0))
    ground_plane_height_mode: str = option("automatic", doc="'automatic' or 'manual'")
    ground_plane_height: float = option(0.0, doc="height of the ground along up in manual mode")
    ground_plane_height_factor: float = option(
        0.0, doc="automatic mode: offset below the scene, as a fraction of the length scale"
    )
    ground_plane_height_factor_relative: bool = option(True, doc="factor is relative")
    transparency_mode: str = option("none", tier="pipeline", doc="'none', 'simple', 'pretty'")
    transparency_render_passes: int = option(8, doc="depth-peeling layers in 'pretty' mode")
    exposure: float = option(1.0, doc="tone mapping exposure")
    white_level: float = option(0.75, doc="tone mapping white level")
    gamma: float = option(2.2, doc="display gamma; 2.2 is the plain sRGB encoding")
    ssao_enabled: bool = option(False, doc="screen-space ambient occlusion")
    ssao_radius: float = option(0.05, doc="SSAO sampling radius, relative to the length scale",
                                range=(0.005, 0.5))
    ssao_strength: float = option(1.0, doc="SSAO darkening strength", range=(0.0, 4.0))
    ssao_sample_count: int = option(16, doc="SSAO samples per pixel (1-64)", range=(1, 64))
    ssaa_factor: int = option(1, tier="pipeline", doc="supersampling factor 1-4")
    render_scene: bool = option(True, doc="draw the 3D scene (False: background and UI only)")


class Scene:
    """The registry, the camera and the scene options, plus automatic view state."""

    def __init__(self) -> None:
        self.registry = Registry()
        self.groups = GroupRegistry(self.registry)
        self.camera = Camera()
        self.options = SceneOptions()
        self.automatically_compute_scene_extents = True
        self.autocenter_structures = False  # polyscope's options of the same names
        self.autoscale_structures = False
        self._extents_version = -1
        self._extents = (-np.ones(3), np.ones(3), 1.0)
        self._home_pending = True
        self._user_length_scale: float | None = None
        self._user_bbox: tuple[np.ndarray, np.ndarray] | None = None
        self.slice_planes = SlicePlaneSet()
        #: (registry version, (structures holding quantities, the visible ones))
        self._quantity_hosts: tuple[int, tuple[list, list]] = (-1, ([], []))

    def is_visible(self, structure) -> bool:
        """Drawn, picked and framed: the structure's own enabled flag (a group sets its
        members' flags rather than hiding them, as polyscope's groups do)."""
        return is_enabled(structure)

    def visibility_rule(self):
        """``is_visible`` as a function for loops over every structure of a frame."""
        return is_enabled

    def visible_quantity_hosts(self) -> list:
        """Visible structures that hold quantities (do not modify the list). Asked several
        times a frame (render images, image quads, colorbars): found again only after a
        registry change (each quantity added or removed and each enabled flag set is one)."""
        return self._hosts()[1]

    def quantity_hosts(self) -> list:
        """Every structure that holds quantities, shown or not (as visible_quantity_hosts;
        the image windows ask every UI frame)."""
        return self._hosts()[0]

    def _hosts(self) -> tuple[list, list]:
        version = self.registry.version
        if self._quantity_hosts[0] != version:
            visible = self.visibility_rule()
            hosts = [s for s in self.registry if s._quantities]
            self._quantity_hosts = (version, (hosts, [s for s in hosts if visible(s)]))
        return self._quantity_hosts[1]

    def extents(self) -> tuple[np.ndarray, np.ndarray, float]:
        """(bbox_low, bbox_high, length_scale), recomputed when structures changed."""
        if self.automatically_compute_scene_extents and \
                self._extents_version != self.registry.version:
            self._extents = self.registry.extents(self.visibility_rule())
            self._extents_version = self.registry.version
        low, high, ls = self._extents
        if self._user_bbox is not None:
            low, high = self._user_bbox
        if self._user_length_scale is not None:
            ls = self._user_length_scale
        return low, high, ls

    @property
    def length_scale(self) -> float:
        return self.extents()[2]

    def prepare_camera(self) -> None:
        """Frame the home view once after the first structures are registered."""
        if self._home_pending and len(self.registry):
            low, high, ls = self.extents()
            self.camera.reset_to_home(low, high, ls)
            self._home_pending = False

    def reset_camera_to_home_view(self) -> None:
        self._extents_version = -1  # positions may have moved since the extents were taken
        low, high, ls = self.extents()
        self.camera.reset_to_home(low, high, ls)
        self._home_pending = False

    def ground_height(self) -> float:
        """World height of the ground plane along the up axis."""
        from .camera import axis_vector

        if self.options.ground_plane_height_mode == "manual":
            return float(self.options.ground_plane_height)
        low, high, ls = self.extents()
        up = axis_vector(self.camera.up_dir)
        # Coordinate along the up axis (signed: for 'neg_y_up' heights grow toward -y).
        bottom = min(float(np.dot(up, low)), float(np.dot(up, high)))
        factor = self.options.ground_plane_height_factor
        offset = factor * ls if self.options.ground_plane_height_factor_relative else factor
        return bottom - offset - 1e-4 * ls

    def reset(self) -> None:
        from ..quantities.image import floating_images  # late: quantities import core

        self.__init__()
        floating_images.remove_all_quantities()


scene = Scene()
