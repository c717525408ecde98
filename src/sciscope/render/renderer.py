"""The renderer protocol: one renderer class per structure class, found through the MRO."""

from __future__ import annotations

import functools
from concurrent.futures import Future
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import wgpu

from ..core.materials import material_constants
from ..core.slice_plane import ignore_mask
from ..structures.structure import Structure
from . import pipeline_builds
from .class_table import ClassTable
from .layout import STRUCTURE
from .quantity import QuantityBinding, quantity_constants
from .resources import create_uniform, write_if_changed

if TYPE_CHECKING:
    from .frame import FrameContext


# Blend state for structures with transparency < 1 (premultiplied accumulation of alpha).
ALPHA_BLEND = {
    "color": {"src_factor": "src-alpha", "dst_factor": "one-minus-src-alpha", "operation": "add"},
    "alpha": {"src_factor": "one", "dst_factor": "one-minus-src-alpha", "operation": "add"},
}
OPAQUE_BLEND = {
    "color": {"src_factor": "src-alpha", "dst_factor": "zero", "operation": "add"},
    "alpha": {"src_factor": "one", "dst_factor": "zero", "operation": "add"},
}


def overlay_pipeline(device: wgpu.GPUDevice, label: str, layout, module, constants: dict,
                     color_format: str, peel: bool) -> wgpu.GPURenderPipeline:
    """The pipeline of a translucent scene overlay (the ground, slice planes) drawn by
    ``module``'s vs_main / fs_main: blended over the scene pass without writing depth, or,
    with ``peel``, one depth-peeling layer (premultiplied, writing depth so each layer
    keeps its nearest fragment). ``constants`` gain PEEL and DIRECT_OUTPUT."""
    from .frame import DEPTH_FORMAT, direct_output

    return device.create_render_pipeline(
        label=f"{label} peel" if peel else label, layout=layout,
        vertex={"module": module, "entry_point": "vs_main"},
        fragment={"module": module, "entry_point": "fs_main",
                  "constants": {**constants, "PEEL": peel,
                                "DIRECT_OUTPUT": direct_output(color_format)},
                  "targets": [{"format": color_format,
                               "blend": OPAQUE_BLEND if peel else ALPHA_BLEND}]},
        primitive={"topology": "triangle-list"},
        depth_stencil={"format": DEPTH_FORMAT, "depth_write_enabled": peel,
                       "depth_compare": "less"},
    )


_RENDERERS = ClassTable("renderer")
#: class decorator: use this renderer for a structure class and its subclasses
register_renderer = _RENDERERS.register


def renderer_class_for(structure: Structure) -> type:
    return _RENDERERS.lookup(structure)


class StructureRenderer:
    """Owns the GPU resources of one structure and records its draws.

    ``sync`` compares the structure's versions with the last ones seen and re-uploads or
    rebuilds only what changed; ``draw`` records the draws of one pass.
    """

    shader: str = ""
    passes: tuple[str, ...] = ("opaque", "transparent")
    #: location -> code of the elements a transparency quantity may live on; the shader's
    #: ALPHA_LOCATION override is that code + 1 (0: no transparency quantity drawn)
    alpha_location_codes: dict[str, int] = {}
    #: drawn after every other draw of the scene (after the peeled layers in 'pretty'),
    #: blended, in every transparency mode and never peeled or drawn opaque (splats that
    #: sort and blend themselves: render/gaussian_particles.py)
    blended_last: bool = False

    def __init__(self, frame: FrameContext, structure: Structure):
        self.device: wgpu.GPUDevice = frame.device
        self.shared = frame.shared
        self.structure = structure
        self.quantity = QuantityBinding(self.device, self.shared, structure.name)
        self.stats = {"data_uploads": 0, "pipeline_builds": 0, "uniform_writes": 0}
        self.drawers: dict = {}  # self-drawing quantities (see drawer.py)
        self.pick_id = 0  # this frame's id in the pick pass, set by the frame graph
        self.scene = frame.scene
        self._bind_key: tuple | None = None
        self.bind_group: wgpu.GPUBindGroup | None = None
        self._uniform_key: tuple | None = None
        self._pipelines: dict[tuple, wgpu.GPURenderPipeline] = {}
        self._bundles: dict[tuple, wgpu.GPURenderBundle] = {}

    @functools.cached_property
    def uniform(self) -> wgpu.GPUBuffer:
        """The structure uniform, made on first use: a cloud drawn in a batch never needs
        one (a scene of a thousand clouds made two thousand buffers on its first frame)."""
        return create_uniform(self.device, STRUCTURE, f"{self.structure.name} uniform")

    # --- protocol -----------------------------------------------------------------------
    def sync(self, frame: FrameContext) -> None:
        raise NotImplementedError

    def draw(self, pass_kind: str, rpass: wgpu.GPURenderPassEncoder, frame: FrameContext):
        raise NotImplementedError

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        """Decode a pick texel of this structure: (local_index, structure_data)."""
        raise NotImplementedError

    def is_transparent(self) -> bool:
        return (self.structure.options.transparency < 1.0 or self._quantity_has_alpha()
                or self.alpha_location() > 0)

    def alpha_quantity(self):
        """The enabled transparency quantity this renderer draws, or None (always None in
        transparency mode 'none', where everything is drawn opaque)."""
        if self.scene.options.transparency_mode == "none":
            return None
        q = self.structure.transparency_quantity()
        return q if q is not None and q.defined_on in self.alpha_location_codes else None

    def alpha_location(self) -> int:
        """The ALPHA_LOCATION override constant (0: none)."""
        q = self.alpha_quantity()
        return 0 if q is None else self.alpha_location_codes[q.defined_on] + 1

    def _quantity_has_alpha(self) -> bool:
        q = self.structure.dominant_quantity()
        return bool(getattr(q, "has_alpha", False))

    # --- shared helpers -------------------------------------------------------------------
    @property
    def splat_name(self) -> str:
        return self.structure.name

    def splat_groups(self) -> list[tuple]:
        """(layout, bind group) of groups 1 and 2 (render/splat.py)."""
        return [(self.group_layout, self.bind_group),
                (self.shared.quantity_layout, self.quantity.bind_group)]

    def shown_quantity(self):
        return self.structure.dominant_quantity()

    def base_constants(self) -> dict:
        return {
            **quantity_constants(self.shown_quantity()),
            "ALPHA_LOCATION": self.alpha_location(),
            **material_constants(self.structure.options.material),
        }

    def slice_ignore_mask(self, frame: FrameContext) -> int:
        """Bit i: active slice plane i leaves this structure whole (its ignore list)."""
        planes = frame.scene.slice_planes.active_planes()
        if not planes:
            return 0
        ignored = self.structure.ignored_slice_planes()
        return ignore_mask(planes, ignored) if ignored else 0

    def write_structure_uniform(self, frame: FrameContext, **fields) -> None:
        """Write the STRUCTURE uniform from the options and ``fields`` (its other values).

        The record is built only when one of its inputs changed: with many structures,
        building it every frame was most of the per-structure Python time.
        """
        o = self.structure.options
        opaque = frame.scene.options.transparency_mode == "none"
        key = (o.transform.tobytes(), o.transparency, opaque, self.pick_id,
               self.slice_ignore_mask(frame), tuple(fields.items()))
        if _same_key(key, self._uniform_key):
            return
        u = STRUCTURE.new()
        model = o.transform.astype(np.float64)
        # Matrices go to WGSL column-major: numpy row-major data of the transpose.
        u["model"] = model.T
        # Normals transform by inverse(model)^T; its transpose is inverse(model).
        u["normal_model"] = np.linalg.inv(model)
        u["alpha"] = 1.0 if opaque else o.transparency  # 'none': drawn opaque
        u["pick_id"] = self.pick_id
        u["slice_ignore_mask"] = key[4]
        for name, value in fields.items():
            u[name] = value
        if write_if_changed(self.device, self.uniform, u.tobytes()):
            self.stats["uniform_writes"] += 1
        self._uniform_key = key

    def drawn_margin(self, frame: FrameContext) -> float | None:
        """How far in world units what this renderer draws (its quantities' drawers
        aside) may reach past its structure's bounding box; None: not known (the ground
        is then peeled with it: render/ground.py)."""
        return None

    def draw_with_drawers(self, pass_kind: str, rpass, frame: FrameContext) -> None:
        """This structure's draws for one pass, then those of its self-drawing quantities."""
        self.draw(pass_kind, rpass, frame)
        for d in self.drawers.values():
            d.draw(pass_kind, rpass, frame)

    def bind_structure_group(self, matcap: wgpu.GPUTextureView, buffers: list) -> None:
        """(Re)build group 1 when its resources changed: the structure uniform, the matcap
        and its sampler at bindings 0-2, then ``buffers`` (storage) from binding 3 on."""
        # The view itself, not its id: baked matcap views are evicted and ids come back.
        key = (matcap, *(id(b) for b in buffers))
        if key == self._bind_key:
            return
        entries = [
            {"binding": 0, "resource": {"buffer": self.uniform}},
            {"binding": 1, "resource": matcap},
            {"binding": 2, "resource": self.shared.sampler},
        ]
        entries += [{"binding": 3 + i, "resource": {"buffer": b}} for i, b in enumerate(buffers)]
        self.bind_group = self.device.create_bind_group(layout=self.group_layout,
                                                        entries=entries)
        self._bind_key = key

    def structure_pipeline(self, pass_kind: str, frame: FrameContext, constants: dict,
                           cull_mode: str = "none", vertex_input: VertexInput | None = None,
                           soon: bool = False, fragment_entry: str = "fs_main",
                           extra_layouts: tuple = ()) -> wgpu.GPURenderPipeline:
        """This renderer's pipeline variant for a pass and its constants (cached).
        ``soon``: a new one may be handed out as a Future still being built.
        ``extra_layouts``: bind groups after the camera, structure and quantity ones."""
        pkey = (pass_kind, frame.peel, frame.color_format, cull_mode, vertex_input,
                fragment_entry, *constants.items())
        pipeline = self._pipelines.get(pkey)
        if pipeline is None:
            pipeline = self._pipelines[pkey] = build_pipeline(
                frame, self.shader_entry(pass_kind, constants, vertex_input),
                [self.shared.camera_layout, self.group_layout, self.shared.quantity_layout,
                 *extra_layouts],
                constants, transparent=pass_kind == "transparent", pick=pass_kind == "pick",
                cull_mode=cull_mode, vertex_input=vertex_input, soon=soon,
                fragment_entry=fragment_entry,
            )
        if isinstance(pipeline, Future) and (not soon or pipeline.done()):
            pipeline = pipeline_builds.resolved(pipeline, self._pipelines, pkey)
        return pipeline

    def shader_entry(self, pass_kind: str, constants: dict,
                     vertex_input: VertexInput | None) -> str:
        """The shader variant (shader.variant) of a pipeline: a function of the arguments
        alone (they key the pipeline cache)."""
        return self.shader

    def prefetch_entry(self, frame: FrameContext) -> str:
        """The shader variant the first frame of a new renderer will draw with."""
        return self.shader

    def prefetch_pipelines(self, frame: FrameContext) -> None:
        """Before a new renderer's first sync: start building, on the pipeline threads, the
        pipelines of its first frame's opaque draws (:meth:`first_draw_constants`), so they
        compile while the structure uploads."""
        for constants in self.first_draw_constants(frame):
            self.structure_pipeline("opaque", frame, constants, soon=True)

    def first_draw_constants(self, frame: FrameContext) -> list[dict]:
        """The constants of the opaque scene-pass draws a new renderer's first frame makes
        with its shader, where they are known before its first sync ([]: not known)."""
        return []

    def begin_direct_draws(self, pass_kind: str, rpass, frame: FrameContext,
                           constants: dict) -> None:
        """Set the pipeline and the camera group for draws recorded on the pass directly
        (several ranges or bind groups per structure), outside draw_structure's bundles."""
        rpass.set_pipeline(self.structure_pipeline(pass_kind, frame, constants))
        rpass.set_bind_group(0, frame.camera_bind_group)

    def draw_structure(self, pass_kind: str, rpass, frame: FrameContext, constants: dict,
                       vertices: int, instances: int = 1, cull_mode: str = "none",
                       index_buffer: wgpu.GPUBuffer | None = None,
                       first_instance: int = 0, vertex_input: VertexInput | None = None,
                       vertex_buffers: tuple = (), first_vertex: int = 0,
                       indirect: wgpu.GPUBuffer | None = None) -> None:
        """Record a draw of this structure: its pipeline variant for the pass, the camera,
        structure and quantity bind groups, then ``vertices`` x ``instances`` from vertex
        ``first_vertex`` and instance ``first_instance`` (with ``index_buffer``: that many
        uint32 indices; ``vertex_buffers`` feed ``vertex_input``'s attributes, in order).
        ``indirect``: the counts come from this buffer's draw_indexed_indirect arguments
        instead (with ``index_buffer``)."""
        batched = isinstance(rpass, BatchedPass)  # recorded at its flush: built meanwhile
        pipeline = self.structure_pipeline(pass_kind, frame, constants, cull_mode,
                                           vertex_input, soon=batched)
        groups = (frame.camera_bind_group, self.bind_group, self.quantity.bind_group)
        item = (pipeline, *groups, vertices, instances, first_vertex, first_instance,
                index_buffer, tuple(vertex_buffers), indirect)
        if batched:
            rpass.add(item)
            return
        # Replayed from a render bundle: one call per frame instead of five, re-recorded only
        # when the pipeline, a bind group or the counts change.
        bundle = self._bundles.get(item)
        if bundle is None:
            if len(self._bundles) >= 8:  # old variants: their bind groups were replaced
                self._bundles.clear()
            bundle = self._bundles[item] = record_bundle(self.device, pass_kind, [item],
                                                         frame.color_format)
        rpass.execute_bundles([bundle])

    def release(self) -> None:
        """Drop GPU objects now rather than at garbage collection."""
        for d in self.drawers.values():
            d.release()
        self.drawers = {}
        self.destroy_owned(v for v in list(vars(self).values()) if isinstance(v, wgpu.GPUBuffer))

    def destroy_owned(self, buffers) -> None:
        """Destroy ``buffers``, leaving the shared placeholder (other structures bind it)."""
        for buf in buffers:
            if buf is not self.shared.no_storage:
                buf.destroy()


def record_bundle(device: wgpu.GPUDevice, pass_kind: str, items: list,
                  color_format: str) -> wgpu.GPURenderBundle:
    """A render bundle of draw items (pipeline, 3 bind groups, vertices, instances, first
    vertex, first instance, index buffer or None, vertex buffers, indirect arguments or
    None), setting the pipeline, bind groups and buffers only where they change;
    ``color_format``: the scene pass's (a pick pass's bundles have the pick format)."""
    from .frame import DEPTH_FORMAT
    from .pick import PICK_FORMAT

    # The formats every pipeline of build_pipeline renders to.
    enc = device.create_render_bundle_encoder(
        color_formats=[PICK_FORMAT if pass_kind == "pick" else color_format],
        depth_stencil_format=DEPTH_FORMAT)
    bound: list = [None] * 6  # pipeline, groups 0-2, index buffer, vertex buffers
    for (pipeline, *groups, vertices, instances, first_vertex, first_instance, index_buffer,
         vbufs, indirect) in items:
        if pipeline is not bound[0]:
            enc.set_pipeline(pipeline)
            bound[0] = pipeline
        for i, g in enumerate(groups):
            if g is not bound[1 + i]:
                enc.set_bind_group(i, g)
                bound[1 + i] = g
        if vbufs and vbufs != bound[5]:
            for slot, buf in enumerate(vbufs):
                enc.set_vertex_buffer(slot, buf)
            bound[5] = vbufs
        if index_buffer is None:
            enc.draw(vertices, instances, first_vertex, first_instance)
        else:
            if index_buffer is not bound[4]:
                enc.set_index_buffer(index_buffer, "uint32")
                bound[4] = index_buffer
            if indirect is None:
                enc.draw_indexed(vertices, instances, 0, 0, first_instance)
            else:
                enc.draw_indexed_indirect(indirect, 0)
    return enc.finish()


class BatchedPass:
    """A render pass seen through :func:`draw_renderers`: consecutive
    ``draw_structure`` draws are gathered and replayed from one render bundle, kept while
    the same draws repeat; any other call on the pass replays the gathered ones first, so
    the order of commands is kept."""

    def __init__(self, rpass, device: wgpu.GPUDevice, pass_kind: str, cache: dict,
                 color_format: str):
        self._rpass, self._device, self._kind, self._cache = rpass, device, pass_kind, cache
        self._format = color_format
        self._items: list = []
        self.runs = 0  # bundles replayed so far

    def add(self, item: tuple) -> None:
        self._items.append(item)

    def flush(self) -> None:
        if not self._items:
            return
        # One cached bundle per run of gathered draws (a direct draw splits the runs).
        slot = (self._kind, self.runs, self._format)
        items = tuple(self._items)
        if any(type(item[0]) is Future for item in items):  # pipelines still being built
            items = tuple((pipeline_builds.resolved(item[0]), *item[1:]) for item in items)
        cached = self._cache.get(slot)
        if cached is None or cached[0] != items:
            cached = self._cache[slot] = (items, record_bundle(self._device, self._kind,
                                                               items, self._format))
        self._items = []
        self.runs += 1
        self._rpass.execute_bundles([cached[1]])

    def __getattr__(self, name: str):
        self.flush()
        return getattr(self._rpass, name)


def draw_renderers(renderers: list, pass_kind: str, rpass, frame: FrameContext,
                   cache: dict) -> None:
    """Draw ``renderers`` (and their drawers) for one pass, in order.

    With many small structures the per-draw calls were most of the frame's Python time:
    their draws are replayed from render bundles that ``cache`` keeps between frames
    (only this frame's: bundles of removed structures are dropped with them).
    """
    batched = BatchedPass(rpass, frame.device, pass_kind, cache, frame.color_format)
    for r in renderers:
        r.draw_with_drawers(pass_kind, batched, frame)
    batched.flush()
    for slot in [k for k in cache if k[0] == pass_kind and k[1] >= batched.runs]:
        del cache[slot]


def _same_key(a: tuple, b: tuple | None) -> bool:
    """``a == b`` for keys that may hold arrays (compared whole)."""
    try:
        return a == b
    except ValueError:  # an array among the values: its == has no single truth value
        return False


#: overrides only fragment shaders read (the vertex stage must not be given them)
FRAGMENT_CONSTANTS = ("MATERIAL_FLAT", "MATCAP_BAKED", "MATCAP_SEPARABLE", "MATCAP_PACKED",
                      "PEEL", "SLICED", "WIREFRAME", "SMOOTH", "BACK_POLICY")


@dataclass(frozen=True)
class VertexInput:
    """A vertex entry point and the formats of its vertex buffers, one attribute each at
    locations 0, 1, ... (the buffers are passed to draw_structure in that order)."""

    entry_point: str
    formats: tuple[str, ...] = ()

    def layouts(self) -> list[dict]:
        return [{"array_stride": VERTEX_FORMAT_BYTES[fmt],
                 "attributes": [{"format": fmt, "offset": 0, "shader_location": i}]}
                for i, fmt in enumerate(self.formats)]


VERTEX_FORMAT_BYTES = {"float32": 4, "float32x2": 8, "float32x3": 12, "float32x4": 16,
                       "uint32": 4}
#: the default: ``vs_main`` with no vertex buffers (everything pulled from storage)
PULLED = VertexInput("vs_main")


def build_pipeline(frame: FrameContext, entry: str, group_layouts: list, constants: dict,
                   transparent: bool, cull_mode: str = "none", pick: bool = False,
                   vertex_input: VertexInput | None = None,
                   fragment_entry: str = "fs_main", soon: bool = False) -> wgpu.GPURenderPipeline:
    """A scene-pass pipeline of an entry shader, shared through the per-device cache.

    ``pick``: the pick-pass variant, the same vertex stage with the entry's ``fs_pick``
    writing ids into the pick target (see snippets/pick.wgsl). ``vertex_input``: a vertex
    entry point fed by vertex buffers (default: ``vs_main``, which pulls from storage).
    ``fragment_entry``: the fragment entry point of the scene-pass variant. ``soon``: a new
    pipeline is built on a worker thread and a Future of it returned (see
    pipeline_builds.py).
    """
    from .frame import DEPTH_FORMAT, direct_output
    from .pick import PICK_FORMAT
    from .shader import shader_module

    if transparent and frame.peel and not pick:
        # A depth-peeling layer (render/peel.py): the nearest fragment behind the last
        # layer, written premultiplied (OPAQUE_BLEND) and composited later.
        constants, transparent = {**constants, "PEEL": True}, False
    vertex_input = vertex_input or PULLED
    # Taken now: a build on a worker thread may run after the frame has changed its format
    # (FrameGraph.render switches to the HDR target once it finds blended draws).
    color_format, device = frame.color_format, frame.device
    key = (entry, tuple(id(g) for g in group_layouts), tuple(sorted(constants.items())),
           transparent, cull_mode, pick, vertex_input, fragment_entry, color_format)

    def build():
        module = shader_module(device, entry)
        layout = device.create_pipeline_layout(bind_group_layouts=group_layouts)
        vertex_constants = {k: v for k, v in constants.items() if k not in FRAGMENT_CONSTANTS}
        if pick:
            fragment = {"module": module, "entry_point": "fs_pick",
                        "constants": vertex_constants, "targets": [{"format": PICK_FORMAT}]}
        else:
            fragment = {
                "module": module, "entry_point": fragment_entry,
                "constants": {**constants, "DIRECT_OUTPUT": direct_output(color_format)},
                "targets": [{"format": color_format,
                             "blend": ALPHA_BLEND if transparent else OPAQUE_BLEND}],
            }
        return device.create_render_pipeline(
            label=entry, layout=layout,
            vertex={"module": module, "entry_point": vertex_input.entry_point,
                    "constants": vertex_constants, "buffers": vertex_input.layouts()},
            fragment=fragment,
            primitive={"topology": "triangle-list", "cull_mode": cull_mode},
            depth_stencil={"format": DEPTH_FORMAT, "depth_write_enabled": True,
                           "depth_compare": "less"},
        )

    return frame.shared.pipeline(key, build, soon)
