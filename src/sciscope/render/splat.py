"""Big opaque impostor structures splatted by compute shaders instead of rasterized.

A GPU built for compute runs vertex and pixel work on a few of its cores (an H100 or H200
on 2 of its TPCs) and compute work on all of them, and a rasterized structure of millions
of spheres or tubes is bound by the rasterizer. A splatted structure is drawn in three
steps (shaders/snippets/splat.wgsl): a compute pass keeps each pixel's nearest hit and
the id of the element hit there (in one 64-bit word where the device has 64-bit atomics,
else in a second pass), and in the scene pass the rectangle of the splatted pixels shades
each pixel's element and writes its depth, so that it meets the other structures in the
depth buffer.
The picture is the raster path's: the same rays hit the same shapes. Each thread takes
one element's footprint; with :data:`SPLAT_TOGETHER` the threads of a workgroup take the
pixels of its elements' footprints together instead. In a dense frame (from
:data:`TILE_MIN_DENSITY` elements a pixel) every :data:`TILE_STRIDE`-th element is splatted
first; then each :data:`TILE` x :data:`TILE` tile keeps its pixels' farthest hit, and the
other elements skip their pixels where every tile they cover already holds nearer hits.

Elements with a footprint wider than :data:`MAX_SIDE` pixels, or crossing the near plane,
are listed by the first pass and rasterized from an indirect draw.

Transparent point clouds, tube networks and arrows (``peel_splat``) are splatted in each
layer of 'pretty' transparency, by the peeling pass's own :class:`Splats` (render/peel.py):
a pixel keeps its nearest hit behind the last layer, every hit behind it is counted as the
layer's fragments are, and the resolve writes the depth the compute pass tested.

A renderer (or a self-drawing quantity's drawer) takes part through ``splat_shader`` (its
entry shader), ``splat_elements()``, ``can_splat(frame)``, ``splat_constants(frame)``,
``scene_constants(frame)`` (the constants its scene-pass draws pass to :meth:`Splats.draw`)
and ``splat_groups()``: the layouts and bind groups of groups 1 and 2, as in its raster
draws. A frame starts all its splat pipelines together on the pipeline threads.
"""

from __future__ import annotations

import numpy as np
import wgpu

from .device import on_a_gpu
from .layout import SPLAT
from .renderer import VertexInput, build_pipeline
from .resources import (
    BU,
    SS,
    create_uniform,
    dispatch_groups,
    storage_binding_limit,
    storage_entry,
    uniform_entry,
    write_if_changed,
)
from .shader import variant

#: structures with fewer elements are rasterized; None: the adapter's choice below
#: (tests set it)
SPLAT_MIN_ELEMENTS: int | None = None
#: on GPUs
GPU_SPLAT_MIN_ELEMENTS = 25_000
#: on CPU rasterizers, where shading a tube's or an arrow's fragments costs more than
#: splatting its footprint from a few thousand elements (lavapipe, same process, 1280x720:
#: 3e3 curve edges 25.8 -> 20.9 ms, 1e4 edges 60.7 -> 32.6, 7e3 points 21.5 -> 19.6, 8e3
#: arrows 47.4 -> 36.6, 1e4 arrows 53.3 -> 38.2; at 1920x1080 6e3 arrows lose, 56.4 ->
#: 64.4, and 8e3 are even, 69.7 / 69.1)
CPU_SPLAT_MIN_ELEMENTS = 8_000
#: the widest footprint, in pixels, an element is splatted with
MAX_SIDE = 32
#: storage buffers one stage of a splat pipeline may see (a tube network's compute stage:
#: the camera's slice planes and peel counts, 5 curve buffers, 4 splat buffers); devices
#: with fewer ('max-storage-buffers-per-shader-stage', 8 in WebGPU's defaults) rasterize
#: everything
SPLAT_STORAGE_BUFFERS = 11
#: the device features of the one-pass splat, whose hits are 64-bit words
PACKED_FEATURES = frozenset({"shader-int64", "shader-int64-atomic-all-ops"})
#: whether the one-pass splat is used where the device can (tests turn it off)
PACK_HITS = True
#: whether a workgroup splats its elements' pixels together instead of a thread per element
#: (7x slower on lavapipe; meant for GPUs, where it is not yet measured, so off)
SPLAT_TOGETHER = False
WORKGROUP = 128  # snippets/splat.wgsl's @workgroup_size
#: side of the occlusion tiles, in pixels (snippets/splat.wgsl's SPLAT_TILE)
TILE = 8
#: the depth pass's first phase takes every TILE_STRIDE-th element
TILE_STRIDE = 8
#: structures are splatted in two phases with the tile test from this many elements per
#: pixel of the target (sparser: the first phase leaves most tiles with an empty pixel)
TILE_MIN_DENSITY = 0.25
#: whether the two-phase depth pass is used where the density calls for it (tests)
TILE_TEST = True
TILE_ALL, TILE_SAMPLE, TILE_REST = 0, 1, 2  # snippets/splat.wgsl's u_splat.phase
LISTED = VertexInput("vs_listed")
RESOLVE = VertexInput("vs_resolve")
#: the listed elements' indirect draw arguments at the start of a frame (no vertices, one
#: instance), then the splatted pixels' bounds (empty)
INITIAL_ARGS = np.array([0, 1, 0, 0, 2**32 - 1, 2**32 - 1, 0, 0], np.uint32)


def tile_grid(width: int, height: int) -> tuple[int, int]:
    """Occlusion tiles across and down a ``width`` x ``height`` target."""
    return -(-width // TILE), -(-height // TILE)


def _rw_storage(binding: int) -> dict:
    return {"binding": binding, "visibility": SS.COMPUTE, "buffer": {"type": "storage"}}


def splatted(renderer, pass_kind: str, frame) -> bool:
    """Whether ``renderer``'s draw for ``pass_kind`` is this frame's splat (opaque, or a
    peeling layer's; scene view; chosen by :meth:`Splats.encode`); its ``draw`` then
    calls ``frame.splats.draw``."""
    return pass_kind == ("transparent" if frame.peel else "opaque") and \
        frame.splats is not None and frame.splats.draws(renderer, frame)


def splat_wanted(elements: int) -> bool:
    """Whether a structure of ``elements`` impostors is big enough to splat."""
    least = SPLAT_MIN_ELEMENTS
    if least is None:
        least = GPU_SPLAT_MIN_ELEMENTS if on_a_gpu(None) else CPU_SPLAT_MIN_ELEMENTS
    return elements >= least


class StructureSplat:
    """One splatted structure's buffers and bind groups."""

    def __init__(self, device: wgpu.GPUDevice, name: str):
        self.device = device
        self.name = name
        #: one uniform per depth-pass phase of this frame (they differ in ``phase``)
        self.uniforms: dict[int, wgpu.GPUBuffer] = {}
        self.args = device.create_buffer(
            label=f"{name} listed args", size=INITIAL_ARGS.nbytes,
            usage=BU.STORAGE | BU.INDIRECT | BU.COPY_DST | BU.COPY_SRC)
        self.listed: wgpu.GPUBuffer | None = None
        self.compute_groups: dict[int, wgpu.GPUBindGroup] = {}  # by phase
        self.draw_group: wgpu.GPUBindGroup | None = None
        self._key: tuple | None = None
        self.dispatch = (0, 0)
        self.elements = 0
        #: (tiled, packed, color format) of the frame whose pipelines were last started
        self.prefetched: tuple | None = None

    def phase_dispatch(self, phase: int) -> tuple[int, int]:
        """The workgroups of one phase's dispatch (rows of the whole pass's width)."""
        n = self.elements
        sampled = -(-n // TILE_STRIDE)
        threads = {TILE_ALL: n, TILE_SAMPLE: sampled, TILE_REST: n - sampled}[phase]
        gx, gy = self.dispatch
        if gy == 1:
            return -(-threads // WORKGROUP), 1
        return gx, -(-threads // (gx * WORKGROUP))

    def update(self, splats: Splats, elements: int, id_base: int, phases: tuple) -> None:
        """Size the buffers for ``elements`` and write the uniform of each of this frame's
        ``phases`` (the first also serves the draws)."""
        if self.listed is None or self.listed.size < 4 * elements:
            if self.listed is not None:
                self.listed.destroy()
            self.listed = self.device.create_buffer(label="listed elements",
                                                    size=max(4 * elements, 16),
                                                    usage=BU.STORAGE)
        self.dispatch = dispatch_groups(elements, WORKGROUP)
        self.elements = elements
        gx = self.dispatch[0]
        u = SPLAT.new()
        u["width"], u["height"] = splats.size
        u["elements"], u["id_base"], u["max_side"] = elements, id_base, MAX_SIDE
        u["row_threads"] = gx * WORKGROUP
        u["tiles_x"], u["sample_stride"] = tile_grid(*splats.size)[0], TILE_STRIDE
        for phase in phases:
            if phase not in self.uniforms:
                self.uniforms[phase] = create_uniform(self.device, SPLAT,
                                                      f"{self.name} splat {phase}")
            u["phase"] = phase
            write_if_changed(self.device, self.uniforms[phase], u.tobytes())
        key = (splats.targets, splats.tiles, self.listed, phases)
        if key != self._key:
            targets = list(enumerate(splats.targets, start=1))  # hits, or keys and ids
            rest = [*targets, (3, self.listed), (4, self.args), (5, splats.tiles)]
            self.compute_groups = {
                phase: self._group(splats.compute_layout(), [(0, self.uniforms[phase]), *rest])
                for phase in phases}
            self.draw_group = self._group(
                splats.draw_layout, [(0, self.uniforms[phases[0]]), (6, splats.targets[-1]),
                                     (7, self.listed), (8, self.args),
                                     (9, splats.targets[0])])  # the keys, for a peeled layer
            self._key = key

    def _group(self, layout, items: list) -> wgpu.GPUBindGroup:
        return self.device.create_bind_group(
            layout=layout, entries=[{"binding": i, "resource": {"buffer": b}} for i, b in items])

    def listed_count(self, vertices_per_element: int) -> int:
        """How many elements the last frame rasterized from the list (reads the GPU back)."""
        args = np.frombuffer(self.device.queue.read_buffer(self.args), np.uint32)
        return int(args[0]) // vertices_per_element

    def release(self) -> None:
        for b in (*self.uniforms.values(), self.args, self.listed):
            if b is not None:
                b.destroy()


class Splats:
    """The splat targets of a frame graph and the structures splatted this frame."""

    def __init__(self, device: wgpu.GPUDevice, shared):
        self.device = device
        self.shared = shared
        self._compute_layouts: dict[bool, wgpu.GPUBindGroupLayout] = {}
        self.draw_layout = device.create_bind_group_layout(
            label="splat draw",
            entries=[uniform_entry(0, SPLAT), storage_entry(6, SS.FRAGMENT),
                     storage_entry(7, SS.VERTEX), storage_entry(8, SS.VERTEX),
                     storage_entry(9, SS.FRAGMENT)])
        self.initial_args = device.create_buffer_with_data(
            data=INITIAL_ARGS.tobytes(), usage=BU.COPY_SRC)
        self.size = (0, 0)
        self.packed = False  # this frame's hits are 64-bit words, splatted in one pass
        #: the per-pixel buffers: the packed hits, or the depth keys and the ids
        self.targets: tuple[wgpu.GPUBuffer, ...] = ()
        self.tiles: wgpu.GPUBuffer | None = None  # each tile's smallest held key
        self._structures: dict[int, tuple[object, StructureSplat]] = {}
        self.active: set[int] = set()  # id() of this frame's splatted renderers

    def compute_layout(self, packed: bool | None = None) -> wgpu.GPUBindGroupLayout:
        """The compute passes' group 3 layout in this frame's mode."""
        packed = self.packed if packed is None else packed
        layout = self._compute_layouts.get(packed)
        if layout is None:
            targets = (1,) if packed else (1, 2)
            layout = self._compute_layouts[packed] = self.device.create_bind_group_layout(
                label="splat compute",
                entries=[uniform_entry(0, SPLAT, SS.COMPUTE),
                         *map(_rw_storage, (*targets, 3, 4, 5))])
        return layout

    def _targets(self, width: int, height: int, packed: bool) -> None:
        if self.size != (width, height) or self.packed != packed or not self.targets:
            for b in self.targets:
                b.destroy()
            word = 8 if packed else 4
            whats = ("hits",) if packed else ("depth keys", "ids")
            self.targets = tuple(
                self.device.create_buffer(label=f"splat {what}",
                                          size=max(word * width * height, 16),
                                          usage=BU.STORAGE | BU.COPY_DST | BU.COPY_SRC)
                for what in whats)
            if self.tiles is not None:
                self.tiles.destroy()
            tiles_x, tiles_y = tile_grid(width, height)
            self.tiles = self.device.create_buffer(label="splat tiles", size=4 * tiles_x * tiles_y,
                                                   usage=BU.STORAGE | BU.COPY_SRC)
            self.size, self.packed = (width, height), packed

    def pixel_hits(self) -> tuple[np.ndarray, np.ndarray]:
        """The last frame's depth key and element id of each pixel (reads the GPU back)."""
        read = self.device.queue.read_buffer
        if self.packed:
            words = np.frombuffer(read(self.targets[0]), np.uint32).reshape(-1, 2)
            return words[:, 1], words[:, 0]
        return tuple(np.frombuffer(read(b), np.uint32) for b in self.targets)

    def encode(self, encoder: wgpu.GPUCommandEncoder, frame, renderers: list) -> None:
        """Splat this frame's eligible ``renderers`` (the opaque ones); before the scene
        pass. In a depth-peeling layer's context (``frame.peel``) they are the transparent
        ones, splatted before the layer's pass: each pixel keeps its nearest hit behind
        the last layer, and every such hit is counted as the layer's fragments are
        (snippets/peel.wgsl)."""
        pixels = frame.width * frame.height
        if not self._frame_fits(frame):
            renderers = []
        packed = self._packs(pixels)
        candidates = [c for r in renderers
                      for c in (r, *getattr(r, "drawers", {}).values())]
        chosen = [r for r in candidates if self._fits(r, frame)]
        self.active = {id(r) for r in chosen}
        for key in [k for k in self._structures if k not in self.active]:
            self._structures.pop(key)[1].release()
        if not chosen:
            return
        self._targets(frame.width, frame.height, packed)
        for target in self.targets:
            encoder.clear_buffer(target)
        # Dense enough: every TILE_STRIDE-th element first, each tile's smallest held key,
        # then the other elements, tested against the tiles (snippets/splat.wgsl).
        counts = [r.splat_elements() for r in chosen]
        # (Not in a peeling layer: an element the tiles hide would go uncounted.)
        tiled = TILE_TEST and not frame.peel and sum(counts) >= TILE_MIN_DENSITY * pixels
        depth_phases = (TILE_SAMPLE, TILE_REST) if tiled else (TILE_ALL,)
        # The id pass (without 64-bit hits) takes every element.
        phases = depth_phases if packed or not tiled else (*depth_phases, TILE_ALL)
        work = []
        id_base = 0
        for r, elements in zip(chosen, counts, strict=True):
            entry = self._structures.get(id(r))
            if entry is None or entry[0] is not r:
                entry = self._structures[id(r)] = (r, StructureSplat(self.device, r.splat_name))
            state = entry[1]
            state.update(self, elements, id_base, phases)
            id_base += elements
            encoder.copy_buffer_to_buffer(self.initial_args, 0, state.args, 0,
                                          INITIAL_ARGS.nbytes)
            work.append((r, state))
        for r, state in work:
            if state.prefetched != (tiled, packed, frame.color_format):
                state.prefetched = (tiled, packed, frame.color_format)
                self._start_pipelines(r, frame, tiled, packed)
        tiles_x, tiles_y = tile_grid(frame.width, frame.height)
        tile_groups = -(-tiles_x * tiles_y // WORKGROUP)
        cpass = encoder.begin_compute_pass(label="splats")
        bound: list = []  # groups stay bound across pipelines of the same layouts

        def dispatch(r, state, stage: str, phase: int = TILE_ALL) -> None:
            cpass.set_pipeline(self._compute_pipeline(frame, r, stage, tiled))
            groups = (frame.camera_bind_group, *(g for _, g in r.splat_groups()),
                      state.compute_groups[phase])
            for i, g in enumerate(groups):
                if i >= len(bound) or bound[i] is not g:
                    cpass.set_bind_group(i, g)
            bound[:] = groups
            if stage == "cs_tiles":
                cpass.dispatch_workgroups(tile_groups, 1)
            else:
                cpass.dispatch_workgroups(*state.phase_dispatch(phase))

        for phase in depth_phases:
            if phase == TILE_REST:
                dispatch(*work[0], "cs_tiles", TILE_REST)
            for r, state in work:
                dispatch(r, state, "cs_depth", phase)
        if not packed:
            for r, state in work:
                dispatch(r, state, "cs_id")
        cpass.end()

    def _frame_fits(self, frame) -> bool:
        """Whether the device can splat a frame of this size at all."""
        return self.device.limits["max-storage-buffers-per-shader-stage"] >= \
            SPLAT_STORAGE_BUFFERS and \
            4 * frame.width * frame.height <= storage_binding_limit(self.device)

    def _fits(self, r, frame) -> bool:
        """Whether renderer or drawer ``r`` is splatted in ``frame`` (its listed elements fit
        one binding)."""
        if frame.peel and not getattr(r, "peel_splat", False):
            return False
        return bool(getattr(r, "can_splat", None)) and r.can_splat(frame) and \
            4 * r.splat_elements() <= storage_binding_limit(self.device)

    def prefetch(self, r, frame) -> None:
        """Right after the first sync of a new renderer or drawer ``r``: start the
        pipelines it will be splatted with (guessing the frame's density from its own), so
        they compile while the rest of the first frame is prepared."""
        if not self._frame_fits(frame) or not self._fits(r, frame):
            return
        pixels = frame.width * frame.height
        tiled = TILE_TEST and r.splat_elements() >= TILE_MIN_DENSITY * pixels
        self._start_pipelines(r, frame, tiled, self._packs(pixels))

    def _start_pipelines(self, r, frame, tiled: bool, packed: bool) -> None:
        """Start every compute and render pipeline ``r`` is splatted with on the pipeline
        threads (with the driver's cache empty each takes tens of milliseconds)."""
        stages = ("cs_depth",) + (("cs_tiles",) if tiled else ()) + \
            (() if packed else ("cs_id",))
        for stage in stages:
            self._compute_pipeline(frame, r, stage, tiled, soon=True, packed=packed)
        self._draw_pipelines(r, frame, r.scene_constants(frame), soon=True, packed=packed)

    def draws(self, renderer, frame) -> bool:
        """Whether ``renderer`` is splatted in this frame's scene pass."""
        return frame.main_view and id(renderer) in self.active

    def state(self, renderer) -> StructureSplat:
        """The splat state of a renderer splatted this frame."""
        return self._structures[id(renderer)][1]

    def draw(self, renderer, rpass, frame, constants: dict) -> None:
        """The scene-pass draws of a splatted structure: its listed elements, then the
        resolve (``constants``: those of its raster pipelines)."""
        state = self.state(renderer)
        groups = (frame.camera_bind_group, *(g for _, g in renderer.splat_groups()),
                  state.draw_group)
        listed, resolve = self._draw_pipelines(renderer, frame, constants)
        rpass.set_pipeline(listed)
        for i, g in enumerate(groups):  # they stay bound for the resolve
            rpass.set_bind_group(i, g)
        rpass.draw_indirect(state.args, 0)
        rpass.set_pipeline(resolve)
        rpass.draw(6)

    def _draw_pipelines(self, renderer, frame, constants: dict, soon: bool = False,
                        packed: bool | None = None) -> list:
        """The listed elements' and the resolve's pipelines (Futures of them if ``soon``)."""
        layouts = self._layouts(renderer)
        constants = {**constants, **renderer.splat_constants(frame)}
        # (transparent in a peeling layer: build_pipeline makes it the layer's)
        return [build_pipeline(frame, self._shader(renderer, packed), layouts, constants,
                               frame.peel,
                               vertex_input=vertex_input, fragment_entry=fragment, soon=soon)
                for vertex_input, fragment in ((LISTED, "fs_main"), (RESOLVE, "fs_resolve"))]

    def _layouts(self, renderer, compute: bool = False, packed: bool | None = None) -> list:
        return [self.shared.camera_layout, *(layout for layout, _ in renderer.splat_groups()),
                self.compute_layout(packed) if compute else self.draw_layout]

    def _packs(self, pixels: int) -> bool:
        """Whether a frame of ``pixels`` pixels keeps its hits in 64-bit words."""
        return PACK_HITS and PACKED_FEATURES <= self.device.features and \
            8 * pixels <= storage_binding_limit(self.device)

    def first_shader(self, renderer, frame) -> str | None:
        """The entry shader ``renderer`` will be splatted with in ``frame`` if it is big
        enough to be splatted, else None (a guess made before its first sync)."""
        if not getattr(renderer, "splat_shader", None) or \
                not splat_wanted(renderer.splat_elements()):
            return None
        return self._shader(renderer, self._packs(frame.width * frame.height))

    def _shader(self, renderer, packed: bool | None = None) -> str:
        packed = self.packed if packed is None else packed
        defines = ("PACKED_HITS",) if packed else ()
        if SPLAT_TOGETHER:
            defines += ("SPLAT_TOGETHER",)
        return variant(renderer.splat_shader, *defines)

    def _compute_pipeline(self, frame, renderer, stage: str, tiled: bool, soon: bool = False,
                          packed: bool | None = None) -> wgpu.GPUComputePipeline:
        constants = {**renderer.splat_constants(frame),
                     "SPLAT_ID_TILES": tiled and stage == "cs_id"}
        if frame.peel:
            constants["PEEL"] = True
        layouts = self._layouts(renderer, compute=True, packed=packed)
        shader = self._shader(renderer, packed)
        key = (shader, stage, tuple(id(g) for g in layouts), tuple(sorted(constants.items())))

        def build():
            from .shader import shader_module

            layout = self.device.create_pipeline_layout(bind_group_layouts=layouts)
            return self.device.create_compute_pipeline(
                label=f"{shader} {stage}", layout=layout,
                compute={"module": shader_module(self.device, shader), "entry_point": stage,
                         "constants": constants})

        return self.shared.pipeline(key, build, soon)

    def release(self) -> None:
        """Free every structure's splat buffers (none is splatted until the next encode)."""
        for _, state in self._structures.values():
            state.release()
        self._structures = {}
        self.active = set()
