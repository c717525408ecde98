"""Point cloud renderer: instanced sphere impostors read from a positions storage buffer."""

from __future__ import annotations

import numpy as np
import wgpu

from ..structures.point_cloud import PointCloud
from .layout import STRUCTURE
from .renderer import StructureRenderer, register_renderer
from .resources import (
    create_storage,
    sampler_entry,
    storage_entry,
    texture_entry,
    uniform_entry,
    write_storage,
)


@register_renderer(PointCloud)
class PointCloudRenderer(StructureRenderer):
    shader = "point_cloud.wgsl"
    alpha_location_codes = {"points": 0}
    passes = ("opaque", "transparent", "pick")

    def __init__(self, frame, structure: PointCloud):
        super().__init__(frame, structure)
        self.group_layout = self.shared.bind_layout(
            "point cloud",
            [uniform_entry(0, STRUCTURE), texture_entry(1, "2d-array"), sampler_entry(2),
             storage_entry(3), storage_entry(4)],
        )
        self.positions: wgpu.GPUBuffer | None = None
        self.radii: wgpu.GPUBuffer | None = None
        self._data_version = -1
        self._radii_key = None
        self._matcap_baked = False

    def sync(self, frame) -> None:
        pc: PointCloud = self.structure
        if pc.data_version != self._data_version:
            self.positions = write_storage(self.device, self.positions, pc.points, pc.name)
            self._data_version = pc.data_version
            self.stats["data_uploads"] += 1
        radii = pc.point_radii(frame.length_scale)
        rq = pc.options.radius_quantity
        radii_key = (rq, pc.quantities[rq].data_version if rq in pc.quantities else -1,
                     pc.options.radius, pc.options.radius_autoscale, frame.length_scale)
        if radii is None:
            if self.radii is None:
                self.radii = create_storage(self.device, np.zeros(4, np.float32), "no radii")
        elif radii_key != self._radii_key:
            self.radii = write_storage(self.device, self.radii, radii, f"{pc.name} radii")
            self._radii_key = radii_key
        self.quantity.sync(self.shown_quantity(), frame.length_scale,
                           alpha=self.alpha_quantity())
        self.write_structure_uniform(
            frame,
            color=(*pc.options.color, 1.0),
            radius=pc.options.radius.resolve(frame.length_scale),
            element_count=pc.n_points(),
        )
        # Without a quantity, one color lights every point: blend its matcap once.
        color = pc.options.color if self.shown_quantity() is None else None
        matcap, self._matcap_baked = self.shared.surface_matcap(pc.options.material, color,
                                                                   pc.n_points())
        self.bind_structure_group(matcap, [self.positions, self.radii])

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        return element, {"index": element}

    def draw(self, pass_kind: str, rpass, frame) -> None:
        pc: PointCloud = self.structure
        if pc.n_points() == 0:
            return
        constants = self.base_constants()
        constants["HAS_RADII"] = pc.options.radius_quantity is not None
        constants["QUAD_MODE"] = pc.options.point_render_mode == "quad"
        # An override, not u_camera.is_ortho: see vs_main in point_cloud.wgsl.
        constants["ORTHO"] = frame.scene.camera.projection_mode == "orthographic"
        constants["MATCAP_BAKED"] = self._matcap_baked
        self.draw_structure(pass_kind, rpass, frame, constants, 6, pc.n_points())
