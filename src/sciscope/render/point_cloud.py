"""Point cloud renderer: sphere impostors read from a positions storage buffer, one
billboard triangle per point, or, for big opaque clouds, splatted (render/splat.py).

Clouds whose per-point arrays exceed one storage binding (128 MiB on lavapipe) are drawn in
chunks: each chunk binds aligned windows of the same buffers and a uniform holding its
first point's global index, which picking and the pick ids report.
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..structures.point_cloud import PointCloud
from . import splat
from .layout import STRUCTURE
from .renderer import StructureRenderer, register_renderer
from .resources import (
    ALL_STAGES,
    chunk_base_entry,
    chunk_elements,
    sampler_entry,
    storage_binding_limit,
    storage_entry,
    storage_window,
    texture_entry,
    uniform_entry,
    write_storage,
)

#: vertices of a point's billboard (one triangle, point_cloud.wgsl's CORNERS)
BILLBOARD_VERTICES = 3
#: group 1; the uniform, positions and radii are also read by the splat passes
_GROUP_ENTRIES = [uniform_entry(0, STRUCTURE, ALL_STAGES), texture_entry(1, "2d-array"),
                  sampler_entry(2), storage_entry(3, ALL_STAGES), storage_entry(4, ALL_STAGES),
                  chunk_base_entry(5)]


@register_renderer(PointCloud)
class PointCloudRenderer(StructureRenderer):
    shader = "point_cloud.wgsl"
    alpha_location_codes = {"points": 0}
    passes = ("opaque", "transparent", "pick")

    def __init__(self, frame, structure: PointCloud):
        super().__init__(frame, structure)
        self.group_layout = self.shared.bind_layout("point cloud", _GROUP_ENTRIES)
        self.positions: wgpu.GPUBuffer | None = None
        self.radii: wgpu.GPUBuffer | None = None
        self._data_version = -1
        self._radii_key = None
        self._largest_radius = 0.0  # of the radii uploaded
        self._matcap_baked = False
        #: (first point, point count, group 1, group 2) per draw when split, else []
        self.chunks: list[tuple[int, int, wgpu.GPUBindGroup, wgpu.GPUBindGroup]] = []
        self._chunk_key: tuple | None = None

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
                self.radii = self.shared.no_storage
        elif radii_key != self._radii_key:
            self.radii = write_storage(self.device, self.radii, radii, f"{pc.name} radii")
            self._radii_key = radii_key
            self._largest_radius = float(radii.max()) if radii.size else 0.0
        shown = self.shown_quantity()
        self.quantity.sync(shown, frame.length_scale, alpha=self.alpha_quantity())
        self.write_structure_uniform(
            frame,
            color=(*pc.options.color, 1.0),
            radius=pc.options.radius.resolve(frame.length_scale),
            element_count=pc.n_points(),
        )
        matcap, self._matcap_baked = self.shared.surface_matcap(*self._matcap_arguments(shown))
        self._bind_groups(matcap, radii is not None)

    def _matcap_arguments(self, shown) -> tuple:
        """surface_matcap's arguments with ``shown`` the shown quantity (or None)."""
        pc: PointCloud = self.structure
        # Without a quantity, one color lights every point: blend its matcap once.
        color = pc.options.color if shown is None else None
        return pc.options.material, color, pc.n_points()

    def first_draw_constants(self, frame) -> list[dict]:
        """The one draw of a rasterized opaque cloud (a splatted cloud's pipelines start
        after its sync: Splats.prefetch)."""
        if self.is_transparent() or self.can_splat(frame) or not self.structure.n_points():
            return []
        self._matcap_baked = self.shared.matcap_baked(
            *self._matcap_arguments(self.shown_quantity()))
        return [self.scene_constants(frame)]

    def _strides(self, has_radii: bool) -> tuple[int, int, int]:
        """Bytes per point of the radii, quantity values and alpha buffers (0: not per point)."""
        n = self.structure.n_points()
        q = self.shown_quantity()
        values = getattr(q, "values", None)
        value_stride = values.nbytes // n if values is not None and n and len(values) == n else 0
        alpha_stride = 4 if self.alpha_quantity() is not None else 0
        return (4 if has_radii else 0), value_stride, alpha_stride

    def _bind_groups(self, matcap, has_radii: bool) -> None:
        """Group 1 (and, when split, per-chunk groups 1 and 2) for this frame's buffers."""
        n = self.structure.n_points()
        strides = self._strides(has_radii)
        per_point = [12, *strides]
        limit = storage_binding_limit(self.device)
        if n * max(per_point) <= limit:
            self.chunks = []
            self._chunk_key = None
            self.bind_structure_group(matcap, [self.positions, self.radii,
                                               self.shared.chunk_base(0)])
            return
        key = (matcap, self.positions, self.radii, self.quantity.bind_group, strides, n, limit)
        if key == self._chunk_key:
            return
        step = chunk_elements(self.device, per_point)
        self.chunks = []
        for start in range(0, n, step):
            count = min(step, n - start)
            entries = [
                {"binding": 0, "resource": {"buffer": self.uniform}},
                {"binding": 1, "resource": matcap},
                {"binding": 2, "resource": self.shared.sampler},
                {"binding": 3, "resource": storage_window(self.positions, start, count, 12)},
                {"binding": 4, "resource": storage_window(self.radii, start, count, strides[0])},
                {"binding": 5, "resource": {"buffer": self.shared.chunk_base(start)}},
            ]
            group1 = self.device.create_bind_group(layout=self.group_layout, entries=entries)
            group2 = self.quantity.window_group(start, count, strides[1], strides[2])
            self.chunks.append((start, count, group1, group2))
        self._chunk_key = key
        self._bind_key = None  # group 1 of bind_structure_group is stale once split

    def drawn_margin(self, frame) -> float:
        """The largest radius (a square's corner reaches sqrt(2) of it)."""
        pc: PointCloud = self.structure
        radius = pc.options.radius.resolve(frame.length_scale)
        if pc.options.radius_quantity is not None:
            radius = max(radius, self._largest_radius)
        return np.sqrt(2.0) * max(radius, 0.0)

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        return element, {"index": element}

    splat_shader = "point_splat.wgsl"
    #: its resolve writes the depths of the splat's hits (splat_resolve_depth), so that
    #: the layers of 'pretty' transparency can be splatted too
    peel_splat = True

    def splat_elements(self) -> int:
        return self.structure.n_points()

    def can_splat(self, frame) -> bool:
        """Whether this cloud may be splatted in the scene pass or a peeling layer
        (render/splat.py)."""
        pc: PointCloud = self.structure
        return splat.splat_wanted(pc.n_points()) and not self.chunks

    def splat_constants(self, frame) -> dict:
        pc: PointCloud = self.structure
        return {"HAS_RADII": pc.options.radius_quantity is not None,
                "QUAD_MODE": pc.options.point_render_mode == "quad",
                "SPLAT_ORTHO": frame.scene.camera.projection_mode == "orthographic"}

    def scene_constants(self, frame) -> dict:
        """The override constants of this cloud's scene-pass draws (raster or splatted)."""
        pc: PointCloud = self.structure
        constants = self.base_constants()
        constants["HAS_RADII"] = pc.options.radius_quantity is not None
        constants["QUAD_MODE"] = pc.options.point_render_mode == "quad"
        # An override, not u_camera.is_ortho: see point_vertex in point_cloud.wgsl.
        constants["ORTHO"] = frame.scene.camera.projection_mode == "orthographic"
        constants["MATCAP_BAKED"] = self._matcap_baked
        return constants

    def draw(self, pass_kind: str, rpass, frame) -> None:
        pc: PointCloud = self.structure
        if pc.n_points() == 0:
            return
        constants = self.scene_constants(frame)
        if splat.splatted(self, pass_kind, frame):
            frame.splats.draw(self, rpass, frame, constants)
            return
        if not self.chunks:
            self.draw_structure(pass_kind, rpass, frame, constants,
                                BILLBOARD_VERTICES * pc.n_points())
            return
        self.begin_direct_draws(pass_kind, rpass, frame, constants)
        for _, count, group1, group2 in self.chunks:
            rpass.set_bind_group(1, group1)
            rpass.set_bind_group(2, group2)
            rpass.draw(BILLBOARD_VERTICES * count)
