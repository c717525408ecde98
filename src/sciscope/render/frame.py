"""The frame graph: scene pass into an HDR target, then one composite pass to the output.

The window, the notebook widget, ``screenshot()`` and headless runs all call
:meth:`FrameGraph.render` with their own output texture; nothing else draws the scene.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import wgpu

from ..core.camera import axis_vector
from ..core.scene import Scene
from .composite import CompositePass, background_clear, gamma_changes_colors
from .device import on_a_gpu
from .drawer import sync_drawers
from .gpu_timer import GpuTimer
from .ground import GroundRenderer
from .ground_effects import GroundEffects
from .image_quad import ImageQuadPass
from .layout import CAMERA
from .peel import PeelPass
from .pick import PickPass, PickSample
from .point_batch import PointBatches
from .render_image import RenderImagePass
from .renderer import StructureRenderer, draw_renderers, renderer_class_for
from .resources import (
    TU,
    SharedResources,
    begin_cleared_pass,
    create_uniform,
    finish_writes,
    overlapped_writes,
    write_if_changed,
)
from .shader import prefetch_module
from .slice_plane import SlicePlaneArray, SlicePlaneRenderer
from .slice_plane_widget import SlicePlaneWidgets
from .splat import Splats
from .ssao import SSAOPass

HDR_FORMAT = "rgba16float"
DEPTH_FORMAT = "depth32float"
#: the view of the offscreen output a frame without a composite draws into (see
#: FrameGraph.render; a window's is its surface format's sRGB twin)
DIRECT_FORMAT = "rgba8unorm-srgb"
#: None: on a GPU a frame that splats submits its compute passes before it records its
#: scene pass, so that the GPU splats while the rest is recorded; a CPU rasterizer, on
#: the cores that record, gains nothing from it. True / False choose either way.
SUBMIT_SPLATS_FIRST: bool | None = None


def direct_output(color_format: str) -> bool:
    """Whether a scene pass of this color format draws the output itself (its fragments
    tone mapped: the DIRECT_OUTPUT override of snippets/camera.wgsl)."""
    return color_format != HDR_FORMAT


@dataclass
class FrameContext:
    """What renderers see of the current frame."""

    device: wgpu.GPUDevice
    shared: SharedResources
    scene: Scene
    camera_bind_group: wgpu.GPUBindGroup
    length_scale: float
    width: int
    height: int
    #: the depth-peeling passes of 'pretty' transparency (build_pipeline adds PEEL)
    peel: bool = False
    #: drawn from the scene camera (False: the ground's mirror and light passes), so
    #: renderers may skip what that camera cannot see
    main_view: bool = True
    #: the (view matrix, near plane) of a pass drawn from another camera than the scene's
    #: (the ground's mirror and light passes), for renderers that cull what it cannot see
    other_view: tuple[np.ndarray, float] | None = None
    #: this frame's splatted structures (splat.py), or None (a pick frame)
    splats: Any = None
    #: the format of the scene pass's color target: the HDR target, or the 8-bit sRGB
    #: output itself where the frame needs no composite (see FrameGraph.render)
    color_format: str = HDR_FORMAT
    #: builds for later frames (FrameGraph.start_later_builds): a first frame's draw
    #: does not queue behind them, nor on a CPU rasterizer share its cores
    after_submit: list[Callable[[], Any]] = field(default_factory=list)

    def transparent_draws(self) -> FrameContext:
        """The context this frame's transparent draws get: a frame that blends composites
        from the HDR target, and 'pretty' draws them in its peeling passes (their
        pipelines can be started before the frame knows it blends)."""
        return replace(self, color_format=HDR_FORMAT,
                       peel=self.scene.options.transparency_mode == "pretty")


class FrameGraph:
    """Targets, renderers and passes of one output (a window or offscreen images)."""

    def __init__(self, device: wgpu.GPUDevice, shared: SharedResources):
        self.device = device
        self.shared = shared
        self.camera_uniform = create_uniform(device, CAMERA, "camera")
        self.slice_plane_array = SlicePlaneArray(device)
        self.slice_plane_renderer = SlicePlaneRenderer(device, shared)
        self.slice_plane_widgets = SlicePlaneWidgets()
        self.camera_bind_group = shared.camera_group(self.camera_uniform,
                                                     self.slice_plane_array.buffer)
        self.renderers: dict[int, StructureRenderer] = {}
        self.ground_effects = GroundEffects(device, shared, self.slice_plane_array.buffer)
        self.ground = GroundRenderer(device, shared, self.ground_effects)
        self.render_images = RenderImagePass(device, shared)
        self.image_quads = ImageQuadPass(device, shared)
        self.composite = CompositePass(device)
        self.ssao = SSAOPass(device)
        self.pick_pass = PickPass(device)
        self.peel = PeelPass(device, shared)
        #: pick id -> renderer, rebuilt every frame (0 is the background)
        self.pick_table: dict[int, StructureRenderer] = {}
        #: (width, height, color, depth, and a view of each) of the scene pass
        self._targets: tuple | None = None
        self.frames_rendered = 0
        self._later_builds: list[Callable[[], Any]] = []  # (start_later_builds)
        self.bundles: dict = {}  # the opaque draws' render bundle (draw_renderers)
        self.point_batches = PointBatches(device, shared)  # small plain clouds, one draw
        self.splats = Splats(device, shared)  # big opaque impostor structures
        #: GPU time of the scene and composite passes (benchmarks; off by default)
        self.gpu_timer = GpuTimer(device, device.features)

    # --- targets ------------------------------------------------------------------------
    def _scene_targets(self, width: int, height: int) -> tuple:
        """The scene pass's color and depth textures, and a view of each (kept by size)."""
        if self._targets is None or self._targets[:2] != (width, height):
            color = self.device.create_texture(
                label="scene hdr", size=(width, height, 1), format=HDR_FORMAT,
                usage=TU.RENDER_ATTACHMENT | TU.TEXTURE_BINDING,
            )
            depth = self.device.create_texture(
                label="scene depth", size=(width, height, 1), format=DEPTH_FORMAT,
                usage=TU.RENDER_ATTACHMENT | TU.TEXTURE_BINDING | TU.COPY_SRC,  # copy: peel
            )
            self._targets = (width, height, color, depth, color.create_view(),
                             depth.create_view())
        return self._targets[2:]

    def prefetch_ground(self, scene: Scene) -> None:
        """Start building the ground's scene-pass pipeline of its current mode for both
        outputs a first frame may draw into (the 8-bit target of an opaque screenshot,
        the HDR target of the composite), before any frame: ~10-20 ms of a CPU
        rasterizer's first frame otherwise."""
        if scene.options.ground_plane_mode != "none":
            for color_format in (DIRECT_FORMAT, HDR_FORMAT):
                self.ground.prefetch(scene, color_format)

    def clear_targets(self, encoder: wgpu.GPUCommandEncoder, color: wgpu.GPUTextureView,
                      width: int, height: int) -> None:
        """Record a pass that clears ``color`` and the scene pass's depth target of this
        size (made if missing): Engine.prepare_targets."""
        depth_view = self._scene_targets(width, height)[3]
        begin_cleared_pass(encoder, color, depth_view).end()

    # --- renderers --------------------------------------------------------------------
    def _sync_renderers(self, frame: FrameContext,
                        batch: bool = False) -> list[StructureRenderer]:
        live = {}
        new = set()
        for structure in frame.scene.registry:
            key = id(structure)
            r = self.renderers.get(key)
            if r is None or r.structure is not structure:
                r = renderer_class_for(structure)(frame, structure)
                new.add(id(r))
            live[key] = r
        for key, r in self.renderers.items():
            if key not in live or live[key] is not r:
                r.release()
        self.renderers = live
        visible = frame.scene.visibility_rule()
        shown = [r for r in live.values() if visible(r.structure)]
        self.pick_table = {}
        for r in shown:
            r.pick_id = 0
            if "pick" in r.passes:
                r.pick_id = len(self.pick_table) + 1
                self.pick_table[r.pick_id] = r
        # Batched clouds (point_batch.py) skip their own sync, except for the pick pass.
        taken = self.point_batches.sync(frame, shown) if batch else set()
        # After a new renderer's or drawer's first sync: its splat pipelines start.
        synced_new = self.splats.prefetch if frame.splats is not None else None
        for r in shown:
            if id(r) in taken:
                continue
            fresh = id(r) in new
            if fresh:
                self.prefetch_shader(r, frame)
                r.prefetch_pipelines(frame)
            r.sync(frame)
            if fresh and synced_new is not None:
                synced_new(r, frame)
            if r.drawers or r.structure.quantities:  # else no drawer to make or drop
                sync_drawers(r, frame, self.prefetch_shader, synced_new)
        return shown

    def prefetch_shader(self, r, frame: FrameContext) -> None:
        """Start compiling the module a new renderer or drawer ``r`` will draw with, so
        that it is ready by the time its pipelines are made (after every sync)."""
        entry = self.splats.first_shader(r, frame) or (
            r.prefetch_entry(frame) if isinstance(r, StructureRenderer)
            else getattr(r, "shader", ""))
        if entry:
            prefetch_module(self.device, entry)

    def _write_camera(self, scene: Scene, width: int, height: int, ls: float) -> None:
        cam = scene.camera
        u = CAMERA.new()
        u["view"] = cam.view.T
        u["proj"] = cam.projection(ls).T
        u["inv_view"] = np.linalg.inv(cam.view).T
        u["viewport"] = (width, height, 1.0 / width, 1.0 / height)
        u["up_dir"] = axis_vector(cam.up_dir)
        u["is_ortho"] = int(cam.projection_mode == "orthographic")
        u["length_scale"] = ls
        u["ground_height"] = scene.ground_height()
        u["exposure"] = scene.options.exposure
        u["white_level"] = scene.options.white_level
        u["slice_plane_count"] = self._slice_count = self.slice_plane_array.write(scene)
        write_if_changed(self.device, self.camera_uniform, u.tobytes())

    # --- picking ------------------------------------------------------------------------
    def pick(self, scene: Scene, x: int, y: int, width: int, height: int) -> PickSample | None:
        """Render the pick pass at pixel (x, y) of a ``width`` x ``height`` view; read it.

        Only called on demand: a frame without a pick request records no pick pass.
        """
        scene.prepare_camera()
        ls = scene.length_scale
        self._write_camera(scene, width, height, ls)
        frame = FrameContext(self.device, self.shared, scene, self.camera_bind_group, ls,
                             width, height)
        self._sync_renderers(frame)
        return self.pick_pass.run(frame, list(self.pick_table.values()), x, y)

    # --- the frame ----------------------------------------------------------------------
    def render(self, scene: Scene, target: wgpu.GPUTextureView, target_format: str,
               width: int, height: int, transparent_bg: bool = False,
               ui: Any = None, direct_target: wgpu.GPUTextureView | None = None,
               then: Callable[[wgpu.GPUCommandEncoder], None] | None = None) -> None:
        """Draw the scene into ``target`` (``width`` x ``height`` pixels).

        ``ui`` (sciscope.ui's layer, or None) builds its frame before the scene is read,
        with ``ui.prepare(width, height)``, and is drawn as the last pass with
        ``ui.encode(encoder, target, target_format, width, height)``.
        ``direct_target``: an sRGB view of ``target`` (its format + "-srgb"). A frame on
        an opaque background without SSAA, SSAO, a gamma power or anything translucent
        draws its scene pass into it, over the background, each fragment tone mapped in
        its shader, and leaves the composite pass out.
        ``then``: records more commands after the frame's, in its submit (a readback);
        without ``ui`` the caller then calls ``self.peel.confirm()`` once it has the
        pixels, and draws the frame again while that says no (see render/peel.py).
        """
        if ui is not None:
            ui.prepare(width, height)
        # Big uploads of the sync below copy on the cast threads while the frame is recorded.
        with overlapped_writes():
            self._render(scene, target, target_format, width, height, transparent_bg, ui,
                         direct_target, then)

    def _render(self, scene: Scene, target: wgpu.GPUTextureView, target_format: str,
                width: int, height: int, transparent_bg: bool, ui: Any,
                direct_target: wgpu.GPUTextureView | None,
                then: Callable[[wgpu.GPUCommandEncoder], None] | None = None) -> None:
        self.start_later_builds()
        scene.prepare_camera()
        # Left by a frame that failed before its pixels were read; peeling sets it anew.
        self.peel.unconfirmed = None
        ssaa = int(scene.options.ssaa_factor)
        sw, sh = width * ssaa, height * ssaa
        ls = scene.length_scale
        self._write_camera(scene, sw, sh, ls)
        draw_scene = bool(scene.options.render_scene)  # set_render_scene(False): no 3D
        ssao = draw_scene and scene.options.ssao_enabled
        direct = direct_target is not None and not transparent_bg and ssaa == 1 and \
            not ssao and not gamma_changes_colors(scene)
        frame = FrameContext(self.device, self.shared, scene, self.camera_bind_group, ls, sw, sh,
                             splats=self.splats,
                             color_format=f"{target_format}-srgb" if direct else HDR_FORMAT)
        draw_ground = draw_scene and scene.options.ground_plane_mode != "none" and \
            len(scene.registry)
        mode = scene.options.transparency_mode  # 'none': everything drawn opaque
        # The frame-wide pipelines build on worker threads while the structures' own are
        # made (a first frame's; see pipeline_builds.py).
        if not direct:
            self.composite.prefetch(target_format, scene, ssaa, transparent_bg, ssao)
        if draw_ground and mode != "pretty":
            self.ground.prefetch(scene, frame.color_format)
        if draw_scene:
            self.point_batches.prefetch(frame)
        shown = self._sync_renderers(frame, batch=True) if draw_scene else []
        # Handles are part of the UI, as polyscope's gizmos: drawn in frames that draw it
        # (windows, notebook canvases, screenshots with include_UI=True).
        handles = self.slice_plane_widgets.sync(frame) if ui is not None else []
        color, depth, color_view, depth_view = self._scene_targets(sw, sh)
        # (batched clouds are opaque: point_batch.batchable)
        batched = self.point_batches.taken
        see_through = {id(r) for r in shown if id(r) not in batched and r.is_transparent()}
        images_blend = draw_scene and (self.render_images.any_translucent(scene)
                                       or self.image_quads.any_translucent(scene))
        if direct and (see_through or images_blend):
            # Blended over the 8-bit output they would differ from the composite's blend
            # (and 'none' draws translucent structures opaque with their alpha).
            direct, frame.color_format = False, HDR_FORMAT
        if direct:
            color = direct_target
        elif see_through or images_blend:  # (a first frame's: built while the rest is drawn)
            self.composite.prefetch(target_format, scene, ssaa, transparent_bg, ssao)

        last = [r for r in shown if r.blended_last]  # (in every mode: see renderer.py)
        see_through -= {id(r) for r in last}
        if mode == "none":
            see_through = set()
        opaque = [r for r in shown if id(r) not in see_through and not r.blended_last]
        opaque = self.point_batches.apply(opaque)  # batches after the individual draws
        eye = scene.camera.position

        def back_to_front(renderers):
            return sorted(renderers, key=lambda r: -float(np.linalg.norm(
                np.mean(r.structure.bounding_box(), 0) - eye)))

        transparent = back_to_front(r for r in shown if id(r) in see_through)
        last = back_to_front(last)
        # 'pretty': the ground, translucent render images and drawn slice planes are peeled
        # with the structures.
        peel = mode == "pretty" and (bool(transparent) or images_blend)
        # The ground is peeled unless it lies behind everything peeled: then the scene
        # pass draws it, under the layers, and no layer holds it.
        ground_peeled = peel and draw_ground and (
            images_blend or bool(self.slice_plane_renderer.drawn_planes(scene))
            or not self.ground.behind(frame, transparent))
        if peel:
            self.peel.prefetch()
            if draw_ground:
                self.ground.prefetch(scene, frame.color_format, peel=ground_peeled)
        elif self.peel.splats.active:  # (their buffers are kept while frames peel)
            self.peel.splats.release()

        encoder = self.device.create_command_encoder(label="frame")
        self.gpu_timer.begin(encoder)
        if draw_ground:  # mirror / shadow passes, only in the modes that need them
            self.ground_effects.encode(encoder, frame, opaque, self._slice_count)
        self.splats.encode(encoder, frame, opaque)
        for r in opaque:  # compute work a renderer does before its scene-pass draws
            encode_compute = getattr(r, "encode_compute", None)
            if encode_compute is not None:
                encode_compute(encoder, frame)
        if self.splats.active and on_a_gpu(SUBMIT_SPLATS_FIRST):
            self._submit(encoder)
            encoder = self.device.create_command_encoder(label="frame, scene")
        rpass = begin_cleared_pass(encoder, color if direct else color_view, depth_view,
                                   clear=background_clear(scene) if direct else None)
        draw_renderers(opaque, "opaque", rpass, frame, self.bundles)
        if draw_scene:
            self.render_images.draw(rpass, frame, "opaque")
            self.image_quads.draw(rpass, frame, "opaque")
        if draw_ground and not ground_peeled:
            self.ground.draw(rpass, frame)
        if draw_scene and not peel:  # after the ground, which writes no depth
            self.render_images.draw(rpass, frame, "translucent")
        if draw_scene:
            self.slice_plane_widgets.draw(handles, rpass, frame)
        if draw_scene and not peel:
            self.slice_plane_renderer.draw(rpass, frame)
        for r in [] if peel else transparent + last:  # 'simple': sorted back to front
            r.draw_with_drawers("transparent", rpass, frame)
        if draw_scene and not peel:  # fullscreen images blend over everything else
            self.image_quads.draw(rpass, frame, "translucent")
        rpass.end()
        if peel:
            layers = ([self.render_images, self.image_quads, self.slice_plane_renderer]
                      if draw_scene else []) + \
                ([self.ground] if ground_peeled else [])
            encoder = self.peel.peel(encoder, self._submit, frame, transparent,
                                     int(scene.options.transparency_render_passes), depth,
                                     self.camera_uniform, self.slice_plane_array.buffer,
                                     layers, read_back=then is not None and ui is None)
            self.peel.finish(encoder, color_view)  # (never direct: see above)
            if last:  # over the peeled layers, behind the opaque scene
                rpass = encoder.begin_render_pass(
                    color_attachments=[{"view": color_view, "load_op": "load",
                                        "store_op": "store"}],
                    depth_stencil_attachment={"view": depth_view, "depth_load_op": "load",
                                              "depth_store_op": "store"})
                for r in last:
                    r.draw_with_drawers("transparent", rpass, frame)
                rpass.end()
        occlusion = None
        if ssao:
            occlusion = self.ssao.encode(encoder, frame, depth)
        if not direct:
            self.composite.encode(encoder, color, target, target_format, scene, ssaa,
                                  transparent_bg, occlusion)
        self.gpu_timer.end(encoder)
        if ui is not None:
            ui.encode(encoder, target, target_format, width, height)
        if then is not None:
            then(encoder)
        self._submit(encoder)
        self._later_builds = frame.after_submit
        if on_a_gpu(None):
            self.start_later_builds()
        self.frames_rendered += 1

    def start_later_builds(self) -> None:
        """Start the builds the last frame left for later frames (see
        FrameContext.after_submit): on a GPU once it is submitted, on a CPU rasterizer once
        its pixels are read back (or when the next frame starts)."""
        builds, self._later_builds = self._later_builds, []
        for start in builds:
            start()

    def _submit(self, encoder: wgpu.GPUCommandEncoder) -> None:
        commands = encoder.finish()
        finish_writes()  # the frame's uploads (none left after its first submit)
        self.device.queue.submit([commands])
