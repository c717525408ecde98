"""Depth peeling, the 'pretty' transparency mode.

Each of ``transparency_render_passes`` passes draws every transparent renderer (and the
``layers`` beside them: the ground, translucent render images) into a layer target: its
depth starts as a copy of the opaque depth (so the opaque scene occludes), and the PEEL
override of the shaders (snippets/peel.wgsl) drops fragments not behind the previous
layer's depth, so the depth test keeps the next-nearest fragment.
Layers come out premultiplied and are composited front to back, each under the ones
before it; the sum goes over the opaque scene at the end. The order structures are drawn
in does not matter.

Each layer's pass counts its samples with an occlusion query, and in every pixel the
fragments that pass the peeling test: no layer after this one holds more than the most any
pixel kept (each layer takes the nearest fragment behind the last), and where no pixel
kept two, this layer is the last. So the passes go in chunks, with a look at the counts
after each: the first chunk draws as many layers as the previous frame found (one when
unknown), each later one as many as the counts allow, until a pass finds nothing behind.
The picture is the one all passes give, for a fraction of the passes (a closed mesh over
the ground: 3 of 8), on the first frame too.

Big point clouds, tube networks and arrows are splatted in each layer (render/splat.py):
before the layer's pass, a compute pass keeps each pixel's nearest element behind the last
layer and counts the elements behind it there, as the peeling test counts fragments.

A frame that is read back waits for the GPU anyway, so it does not stop between chunks:
it draws the layers the previous frame found in one go and its counts are looked at with
its pixels (:meth:`PeelPass.confirm`); where they show more layers behind the last one,
the frame is drawn again with as many layers as there can be.

Depths are kept in ``depth32float`` textures read with ``textureLoad``: no
'float32-filterable' or 'float32-blendable' feature is needed (lavapipe has neither
guaranteed), so there is no half-float fallback to fall back to.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import wgpu

from . import pipeline_builds
from .device import on_a_gpu
from .resources import BU, SS, TU
from .shader import shader_module
from .splat import Splats

#: None: on a GPU each layer goes in a submit of its own, so that the GPU draws the layers
#: before it while it is recorded (a 'pretty' 327k-face sphere at 1080p, an H200 host:
#: 13.7-15.9 -> 11.7-12.4 ms a frame); a CPU rasterizer, on the cores that record, gains
#: nothing from it. True / False choose either way.
SUBMIT_EACH_LAYER: bool | None = None

LAYER_FORMAT = "rgba16float"
PEEL_DEPTH_FORMAT = "depth32float"

_UNDER = {  # front to back: the new layer goes under what has been gathered
    "color": {"src_factor": "one-minus-dst-alpha", "dst_factor": "one", "operation": "add"},
    "alpha": {"src_factor": "one-minus-dst-alpha", "dst_factor": "one", "operation": "add"},
}
_OVER = {  # the gathered layers over the opaque scene
    "color": {"src_factor": "one", "dst_factor": "one-minus-src-alpha", "operation": "add"},
    "alpha": {"src_factor": "one", "dst_factor": "one-minus-src-alpha", "operation": "add"},
}


class PeelPass:
    """Targets, bind groups and composite pipelines of depth peeling for one frame graph."""

    def __init__(self, device: wgpu.GPUDevice, shared):
        self.device = device
        self.shared = shared
        self.layout = device.create_bind_group_layout(label="peel layer", entries=[
            {"binding": 0, "visibility": SS.FRAGMENT,
             "texture": {"sample_type": "unfilterable-float", "view_dimension": "2d"}},
        ])
        self._pipelines: dict[str, wgpu.GPURenderPipeline] = {}
        #: the layers' splatted structures (big clouds, tubes, arrows), apart from the
        #: opaque ones
        self.splats = Splats(device, shared)
        self._size: tuple[int, int] | None = None
        self.passes_drawn = 0  # of the last frame (for tests)
        #: non-empty layers the last frame found (None: unknown)
        self.layers_found: int | None = None
        #: False: every pass drawn in one go, the layers not counted (reference pictures)
        self.adaptive = True
        self._queries: tuple[int, wgpu.GPUQuerySet, wgpu.GPUBuffer, wgpu.GPUBuffer] | None \
            = None
        #: (passes drawn, where the most kept start, most passes) of a frame drawn
        #: without a look at its counts, until :meth:`confirm`
        self.unconfirmed: tuple[int, int, int] | None = None

    def prefetch(self) -> None:
        """Start building the pipelines that blend the layers, on worker threads."""
        for mode in ("under", "over"):
            self._pipeline(mode, soon=True)

    def _pipeline(self, mode: str, soon: bool = False) -> wgpu.GPURenderPipeline:
        """The pipeline that blends a layer under the gathered ones ('under'), or these
        over the scene ('over'); ``soon``: only start building it."""

        def build() -> wgpu.GPURenderPipeline:
            module = shader_module(self.device, "peel_composite.wgsl")
            return self.device.create_render_pipeline(
                label=f"peel {mode}",
                layout=self.device.create_pipeline_layout(bind_group_layouts=[self.layout]),
                vertex={"module": module, "entry_point": "vs_main"},
                fragment={"module": module, "entry_point": "fs_main", "targets": [{
                    "format": LAYER_FORMAT, "blend": _UNDER if mode == "under" else _OVER}]},
                primitive={"topology": "triangle-list"},
            )

        return pipeline_builds.fetch(self._pipelines, mode, build, soon)

    def _targets(self, frame, camera_uniform, slice_buffer) -> None:
        size = (frame.width, frame.height)
        if self._size == size:
            return
        dev = self.device

        def color(label):
            return dev.create_texture(label=label, size=(*size, 1), format=LAYER_FORMAT,
                                      usage=TU.RENDER_ATTACHMENT | TU.TEXTURE_BINDING)

        self.layer, self.accum = color("peel layer"), color("peel accumulated")
        self.depths = [dev.create_texture(
            label=f"peel depth {i}", size=(*size, 1), format=PEEL_DEPTH_FORMAT,
            usage=TU.RENDER_ATTACHMENT | TU.TEXTURE_BINDING | TU.COPY_DST) for i in (0, 1)]
        # snippets/peel.wgsl: the most any pixel kept in this pass, then each pixel's count
        self.counts = dev.create_buffer(label="peel fragment counts",
                                        size=4 * (1 + size[0] * size[1]),
                                        usage=BU.STORAGE | BU.COPY_SRC | BU.COPY_DST)
        # Views made once: each layer's passes would otherwise make four.
        self.layer_view, self.accum_view = self.layer.create_view(), self.accum.create_view()
        self.depth_views = [d.create_view() for d in self.depths]
        # camera_groups[i] reads depths[i] (the previous layer) while depths[1 - i] is drawn
        self.camera_groups = [self.shared.camera_group(camera_uniform, slice_buffer, view,
                                                       self.counts)
                              for view in self.depth_views]
        self.layer_group = dev.create_bind_group(layout=self.layout, entries=[
            {"binding": 0, "resource": self.layer_view}])
        self.accum_group = dev.create_bind_group(layout=self.layout, entries=[
            {"binding": 0, "resource": self.accum_view}])
        self._size = size

    def _query_set(self, count: int) -> tuple[wgpu.GPUQuerySet, wgpu.GPUBuffer]:
        """The occlusion queries of ``count`` passes, and the buffer their sample counts
        are resolved into (8 bytes a pass), followed by the most fragments a pixel kept in
        each pass (4 bytes a pass; 0 for at most one). A mappable copy of that buffer
        goes with them (for :meth:`confirm`)."""
        if self._queries is None or self._queries[0] < count:
            qs = self.device.create_query_set(label="peel layers", type="occlusion",
                                              count=count)
            buf = self.device.create_buffer(label="peel layer samples", size=12 * count,
                                            usage=BU.QUERY_RESOLVE | BU.COPY_SRC | BU.COPY_DST)
            mappable = self.device.create_buffer(label="peel layer samples, read",
                                                 size=12 * count,
                                                 usage=BU.MAP_READ | BU.COPY_DST)
            self._queries = (count, qs, buf, mappable)
        return self._queries[1], self._queries[2]

    def peel(self, encoder, submit, frame, renderers: list, passes: int,
             scene_depth: wgpu.GPUTexture, camera_uniform, slice_buffer,
             layers: tuple = (), read_back: bool = False) -> wgpu.GPUCommandEncoder:
        """Peel up to ``passes`` layers of ``renderers`` (and of ``layers``, more things
        peeled with them, each with ``draw_layer(rpass, frame)``) into the gathered layers.

        The passes go in chunks: the first holds the layers the last frame found (one when
        unknown), each later one as many as the last pass's counts allow. ``encoder`` (the
        frame's, with its opaque scene) takes the first chunk; when its last layer may not
        be the last, it is submitted with ``submit(encoder)``, the passes' counts read, and
        the next chunk goes in a new encoder, until a pass finds nothing behind its layer
        or ``passes`` are drawn. The encoder the frame goes on with is returned;
        :meth:`finish` blends the layers over the scene in it.
        ``read_back``: the frame's pixels are read back, after which :meth:`confirm` is
        called; once the layers are known, they are drawn as one chunk, with no stop to
        read their counts.
        """
        self._targets(frame, camera_uniform, slice_buffer)
        query_set, samples = self._query_set(passes)
        # "No previous layer": depth 0 in depths[0], which the first pass reads.
        encoder.begin_render_pass(color_attachments=[], depth_stencil_attachment={
            "view": self.depth_views[0], "depth_load_op": "clear",
            "depth_store_op": "store", "depth_clear_value": 0.0}).end()
        self._blit(encoder, None, self.accum_view, "clear")
        if not self.adaptive:
            chunk = passes
        else:
            chunk = min(passes, self.layers_found or 1)
        drawn, found = 0, None
        most_kept_at = 8 * self._queries[0]
        one_go = read_back and self.adaptive and self.layers_found is not None
        each_layer = on_a_gpu(SUBMIT_EACH_LAYER)
        while True:
            for i in range(drawn, drawn + chunk):
                # Each layer in a submit of its own; a later chunk starts on the encoder
                # made after the look at the counts.
                if each_layer and (i > drawn or drawn == 0):
                    submit(encoder)
                    encoder = self.device.create_command_encoder(label=f"frame, layer {i}")
                self._peel_one(encoder, frame, renderers, layers, scene_depth, query_set, i)
                encoder.copy_buffer_to_buffer(self.counts, 0, samples, most_kept_at + 4 * i, 4)
            drawn += chunk
            # (from 0 each time: a resolve's offset is 256-byte aligned)
            encoder.resolve_query_set(query_set, 0, drawn, samples, 0)
            if one_go:
                encoder.copy_buffer_to_buffer(samples, 0, self._queries[3], 0, samples.size)
                self.unconfirmed = (drawn, most_kept_at, passes)
                self.passes_drawn = drawn
                return encoder
            if not self.adaptive:
                break
            submit(encoder)
            found, bound = _layers_found(self.device.queue.read_buffer(samples), drawn,
                                         most_kept_at)
            encoder = self.device.create_command_encoder(label="frame, after peeling")
            if found is not None or drawn == passes:
                found = drawn if found is None else found
                break
            chunk = min(passes, bound) - drawn
        self.passes_drawn = drawn
        self.layers_found = found
        return encoder

    def _peel_one(self, encoder, frame, renderers, layers, scene_depth, query_set,
                  i: int) -> None:
        """Layer ``i``: the nearest fragments behind layer ``i - 1``, under the others."""
        read, write = i % 2, 1 - i % 2
        encoder.clear_buffer(self.counts)
        encoder.copy_texture_to_texture(
            {"texture": scene_depth, "mip_level": 0, "origin": (0, 0, 0)},
            {"texture": self.depths[write], "mip_level": 0, "origin": (0, 0, 0)},
            (frame.width, frame.height, 1))
        sub = dataclasses.replace(frame, camera_bind_group=self.camera_groups[read], peel=True,
                                  splats=None if frame.splats is None else self.splats)
        if sub.splats is not None:  # (reads the counts cleared above)
            self.splats.encode(encoder, sub, renderers)
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": self.layer_view, "load_op": "clear",
                                "store_op": "store", "clear_value": (0, 0, 0, 0)}],
            depth_stencil_attachment={"view": self.depth_views[write],
                                      "depth_load_op": "load", "depth_store_op": "store"},
            occlusion_query_set=query_set,
        )
        rpass.begin_occlusion_query(i)
        for r in renderers:
            r.draw_with_drawers("transparent", rpass, sub)
        for layer in layers:
            layer.draw_layer(rpass, sub)
        rpass.end_occlusion_query()
        rpass.end()
        self._blit(encoder, ("under", self.layer_group), self.accum_view, "load")

    def confirm(self) -> bool:
        """After the pixels of a frame peeled with ``read_back`` are read: whether its
        layers were all drawn (True also when the frame looked at its counts itself). When
        not, the layer count is raised to the most there can be, for the frame drawn
        again."""
        if self.unconfirmed is None:
            return True
        drawn, most_kept_at, passes = self.unconfirmed
        self.unconfirmed = None
        mappable = self._queries[3]
        mappable.map_sync("read")
        try:
            found, bound = _layers_found(mappable.read_mapped(copy=False), drawn, most_kept_at)
        finally:
            mappable.unmap()
        if found is None and drawn < passes:
            self.layers_found = min(passes, bound)
            return False
        self.layers_found = drawn if found is None else found
        return True

    def finish(self, encoder, scene_color: wgpu.GPUTextureView) -> None:
        """Blend the gathered layers over ``scene_color``."""
        self._blit(encoder, ("over", self.accum_group), scene_color, "load")

    def _blit(self, encoder, what, target: wgpu.GPUTextureView, load_op: str) -> None:
        rpass = encoder.begin_render_pass(color_attachments=[{
            "view": target, "load_op": load_op, "store_op": "store",
            "clear_value": (0, 0, 0, 0)}])
        if what is not None:
            mode, group = what
            rpass.set_pipeline(self._pipeline(mode))
            rpass.set_bind_group(0, group)
            rpass.draw(3)
        rpass.end()


def _layers_found(results: memoryview, drawn: int, most_kept_at: int) -> tuple[int | None, int]:
    """The number of layers from the first ``drawn`` passes' sample counts and most
    fragments kept (see PeelPass._query_set), or None while the last pass drawn may have
    more behind it; and the most layers there can be."""
    counts = np.frombuffer(results, np.uint64, drawn)
    most_kept = np.frombuffer(results, np.uint32, drawn, most_kept_at)
    for i in range(drawn):
        if counts[i] == 0:
            return i, i
        if most_kept[i] <= 1:
            return i + 1, i + 1
    # Layer drawn - 1 and the ones behind it come from the fragments its pass kept.
    return None, drawn - 1 + int(most_kept[drawn - 1])
