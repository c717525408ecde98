"""Big opaque point clouds splatted by compute shaders instead of rasterized.

A GPU built for compute runs vertex and pixel work on a few of its cores (an H100 or H200
on 2 of its TPCs) and compute work on all of them, and a rasterized cloud of millions of
points is bound by the rasterizer. A splatted cloud is drawn in three steps
(shaders/point_splat.wgsl): a compute pass keeps each pixel's nearest sphere depth, a
second one the id of the point at that depth, and in the scene pass a full-screen triangle
shades each pixel's point and writes its depth, so that it meets the other structures in
the depth buffer. The picture is the raster path's: the same rays hit the same spheres.

Points with a footprint wider than :data:`MAX_SIDE` pixels, or crossing the near plane,
are listed by the first pass and rasterized from an indirect draw.
"""

from __future__ import annotations

import numpy as np
import wgpu

from .layout import SPLAT
from .renderer import VertexInput, build_pipeline
from .resources import BU, SS, create_uniform, storage_entry, uniform_entry, write_if_changed

#: clouds with fewer points are rasterized (tests lower it)
SPLAT_MIN_POINTS = 25_000
#: the widest footprint, in pixels, a point is splatted with
MAX_SIDE = 32
SHADER = "point_splat.wgsl"
STAGES = ("cs_depth", "cs_id")  # in order
WORKGROUP = 128  # point_splat.wgsl's @workgroup_size
MAX_GROUPS = 65535  # per dispatch dimension (WebGPU's default limit)
LISTED = VertexInput("vs_listed")
RESOLVE = VertexInput("vs_resolve")
#: the indirect arguments at the start of a frame: no vertices, one instance
INITIAL_ARGS = np.array([0, 1, 0, 0], np.uint32)


def _rw_storage(binding: int) -> dict:
    return {"binding": binding, "visibility": SS.COMPUTE, "buffer": {"type": "storage"}}


class CloudSplat:
    """One splatted cloud's buffers and bind groups."""

    def __init__(self, device: wgpu.GPUDevice, name: str):
        self.device = device
        self.uniform = create_uniform(device, SPLAT, f"{name} splat")
        self.args = device.create_buffer(label=f"{name} listed args", size=16,
                                         usage=BU.STORAGE | BU.INDIRECT | BU.COPY_DST | BU.COPY_SRC)
        self.listed: wgpu.GPUBuffer | None = None
        self.groups: tuple | None = None  # (compute group, draw group)
        self._key: tuple | None = None
        self.dispatch = (0, 0)

    def update(self, splats: PointSplats, renderer, id_base: int) -> None:
        n = renderer.structure.n_points()
        if self.listed is None or self.listed.size < 4 * n:
            self.listed = self.device.create_buffer(label="listed points", size=4 * n,
                                                    usage=BU.STORAGE)
        groups = -(-n // WORKGROUP)
        gx = min(groups, MAX_GROUPS)
        self.dispatch = (gx, -(-groups // gx))
        u = SPLAT.new()
        u["width"], u["height"] = splats.size
        u["id_base"], u["max_side"], u["row_threads"] = id_base, MAX_SIDE, gx * WORKGROUP
        write_if_changed(self.device, self.uniform, u.tobytes())
        key = (splats.keys, self.listed)
        if key != self._key:
            buf = lambda b: {"buffer": b}  # noqa: E731
            compute = [(0, self.uniform), (1, splats.keys), (2, splats.ids), (3, self.listed),
                       (4, self.args)]
            draw = [(0, self.uniform), (6, splats.ids), (7, self.listed)]
            self.groups = tuple(
                self.device.create_bind_group(
                    layout=layout, entries=[{"binding": i, "resource": buf(b)} for i, b in items])
                for layout, items in ((splats.compute_layout, compute),
                                      (splats.draw_layout, draw)))
            self._key = key

    def listed_count(self) -> int:
        """How many points the last frame rasterized from the list (reads the GPU back)."""
        args = np.frombuffer(self.device.queue.read_buffer(self.args), np.uint32)
        return int(args[0]) // 3

    def release(self) -> None:
        for b in (self.uniform, self.args, self.listed):
            if b is not None:
                b.destroy()


class PointSplats:
    """The splat targets of a frame graph and the clouds splatted this frame."""

    def __init__(self, device: wgpu.GPUDevice, shared):
        self.device = device
        self.shared = shared
        self.compute_layout = device.create_bind_group_layout(
            label="splat compute",
            entries=[uniform_entry(0, SPLAT, SS.COMPUTE), *map(_rw_storage, range(1, 5))])
        self.draw_layout = device.create_bind_group_layout(
            label="splat draw",
            entries=[uniform_entry(0, SPLAT), storage_entry(6, SS.FRAGMENT),
                     storage_entry(7, SS.VERTEX)])
        self.initial_args = device.create_buffer_with_data(
            data=INITIAL_ARGS.tobytes(), usage=BU.COPY_SRC)
        self.size = (0, 0)
        self.keys: wgpu.GPUBuffer | None = None
        self.ids: wgpu.GPUBuffer | None = None
        self._clouds: dict[int, tuple[object, CloudSplat]] = {}
        self.active: set[int] = set()  # id() of this frame's splatted renderers

    def _targets(self, width: int, height: int) -> None:
        if self.size != (width, height) or self.keys is None:
            for b in (self.keys, self.ids):
                if b is not None:
                    b.destroy()
            nbytes = max(4 * width * height, 16)
            self.keys, self.ids = (
                self.device.create_buffer(label=f"splat {what}", size=nbytes,
                                          usage=BU.STORAGE | BU.COPY_DST)
                for what in ("depth keys", "ids"))
            self.size = (width, height)

    def encode(self, encoder: wgpu.GPUCommandEncoder, frame, opaque: list) -> None:
        """Splat this frame's eligible clouds of ``opaque``; before the scene pass."""
        chosen = [r for r in opaque if getattr(r, "can_splat", None) and r.can_splat(frame)]
        self.active = {id(r) for r in chosen}
        for key in [k for k in self._clouds if k not in self.active]:
            self._clouds.pop(key)[1].release()
        if not chosen:
            return
        self._targets(frame.width, frame.height)
        encoder.clear_buffer(self.keys)
        encoder.clear_buffer(self.ids)
        work = []
        id_base = 0
        for r in chosen:
            entry = self._clouds.get(id(r))
            if entry is None or entry[0] is not r:
                entry = self._clouds[id(r)] = (r, CloudSplat(self.device, r.structure.name))
            cloud = entry[1]
            cloud.update(self, r, id_base)
            id_base += r.structure.n_points()
            encoder.copy_buffer_to_buffer(self.initial_args, 0, cloud.args, 0, 16)
            work.append((r, cloud))
        cpass = encoder.begin_compute_pass(label="point splats")
        for stage in STAGES:
            for r, cloud in work:
                cpass.set_pipeline(self._compute_pipeline(frame, r, stage))
                for i, g in enumerate((frame.camera_bind_group, r.bind_group,
                                       r.quantity.bind_group, cloud.groups[0])):
                    cpass.set_bind_group(i, g)
                cpass.dispatch_workgroups(*cloud.dispatch)
        cpass.end()

    def draws(self, renderer, frame) -> bool:
        """Whether ``renderer`` is splatted in this frame's scene pass."""
        return frame.main_view and id(renderer) in self.active

    def draw(self, renderer, rpass, frame, constants: dict) -> None:
        """The scene-pass draws of a splatted cloud: its listed points, then the resolve."""
        cloud = self.cloud(renderer)
        groups = (frame.camera_bind_group, renderer.bind_group, renderer.quantity.bind_group,
                  cloud.groups[1])
        layouts = self._layouts(renderer)
        for vertex_input, fragment in ((LISTED, "fs_main"), (RESOLVE, "fs_resolve")):
            rpass.set_pipeline(build_pipeline(frame, SHADER, layouts, constants, False,
                                              vertex_input=vertex_input,
                                              fragment_entry=fragment))
            for i, g in enumerate(groups):
                rpass.set_bind_group(i, g)
            if vertex_input is LISTED:
                rpass.draw_indirect(cloud.args, 0)
            else:
                rpass.draw(3)

    def _layouts(self, renderer, compute: bool = False) -> list:
        return [self.shared.camera_layout, renderer.group_layout, self.shared.quantity_layout,
                self.compute_layout if compute else self.draw_layout]

    def _compute_pipeline(self, frame, renderer, stage: str) -> wgpu.GPUComputePipeline:
        constants = renderer.splat_constants(frame)
        layouts = self._layouts(renderer, compute=True)
        key = (SHADER, stage, tuple(id(g) for g in layouts), tuple(sorted(constants.items())))

        def build():
            from .shader import shader_module

            layout = self.device.create_pipeline_layout(bind_group_layouts=layouts)
            return self.device.create_compute_pipeline(
                label=f"{SHADER} {stage}", layout=layout,
                compute={"module": shader_module(self.device, SHADER), "entry_point": stage,
                         "constants": constants})

        return self.shared.pipeline(key, build)

    def cloud(self, renderer) -> CloudSplat:
        """The splat state of a renderer splatted this frame."""
        return self._clouds[id(renderer)][1]

    def release(self) -> None:
        for _, cloud in self._clouds.values():
            cloud.release()
        self._clouds = {}
