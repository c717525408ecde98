"""The ground plane renderer: a quad below the scene, fading with distance.

'tile_reflection' and 'shadow_only' read the textures of render/ground_effects.py
(bind group 2), recorded by the frame graph before the scene pass. In 'pretty'
transparency the ground is one of the peeled layers (:meth:`GroundRenderer.draw_layer`),
so transparent structures in front of or behind its translucent parts blend in order;
unless everything peeled lies above it (:meth:`GroundRenderer.behind`), when it is the
farthest layer of every pixel and is drawn in the scene pass instead, under the layers.
"""

from __future__ import annotations

import functools

import numpy as np
import wgpu

from ..core.camera import axis_vector
from . import pipeline_builds
from .ground_effects import GROUND_MODE_CODES, REFLECTION_WEIGHT
from .layout import GROUND
from .renderer import overlay_pipeline
from .resources import create_uniform, uniform_entry, write_if_changed


class GroundRenderer:
    def __init__(self, device: wgpu.GPUDevice, shared, effects):
        self.device = device
        self.shared = shared
        self.effects = effects  # a GroundEffects (its bind group is group 2)
        self.uniform = create_uniform(device, GROUND, "ground uniform")
        self.layout = device.create_bind_group_layout(
            label="ground", entries=[uniform_entry(0, GROUND)]
        )
        self.bind_group = device.create_bind_group(
            layout=self.layout, entries=[{"binding": 0, "resource": {"buffer": self.uniform}}]
        )
        self._pipelines: dict[tuple[bool, int], wgpu.GPURenderPipeline] = {}
        self._uniform_key: tuple | None = None
        self._uniform_data = b""

    def _get_pipeline(self, peel: bool, mode: int, color_format: str,
                      soon: bool = False) -> wgpu.GPURenderPipeline:
        """The scene-pass pipeline of a mode (blended, no depth write), or the depth-peeling
        layer one (premultiplied, writing depth so each layer keeps its nearest fragment).
        ``soon``: only start building it on a worker thread."""

        def build() -> wgpu.GPURenderPipeline:
            from .shader import shader_module

            module = shader_module(self.device, "ground.wgsl")
            layout = self.device.create_pipeline_layout(
                bind_group_layouts=[self.shared.camera_layout, self.layout,
                                    self.effects.layout]
            )
            return overlay_pipeline(self.device, "ground", layout, module, {"MODE": mode},
                                    color_format, peel)

        return pipeline_builds.fetch(self._pipelines, (peel, mode, color_format), build, soon)

    def prefetch(self, scene, color_format: str, peel: bool = False) -> None:
        """Start building the pipeline of the ground's current mode: the scene pass's, or
        with ``peel`` the depth-peeling layers' one."""
        self._get_pipeline(peel, GROUND_MODE_CODES[scene.options.ground_plane_mode],
                           color_format, soon=True)

    def behind(self, frame, peeled: list) -> bool:
        """Whether the ground lies behind everything the renderers ``peeled`` draw, from
        any eye: all of it above the ground plane (a ray from an eye above meets the
        plane after it; from below, the ground is faded out)."""
        scene = frame.scene
        height = scene.ground_height()
        up = axis_vector(scene.camera.up_dir)
        for r in peeled:
            margin = None if r.drawers else r.drawn_margin(frame)
            if margin is None:
                return False
            low, high = r.structure.bounding_box()
            if min(float(np.dot(up, low)), float(np.dot(up, high))) - margin <= height:
                return False
        return True

    def draw_layer(self, rpass: wgpu.GPURenderPassEncoder, frame) -> None:
        """Draw the ground into one depth-peeling layer (render/peel.py)."""
        self.draw(rpass, frame)

    def draw(self, rpass: wgpu.GPURenderPassEncoder, frame) -> None:
        write_if_changed(self.device, self.uniform, self._uniform_bytes(frame))
        mode = GROUND_MODE_CODES[frame.scene.options.ground_plane_mode]
        rpass.set_pipeline(self._get_pipeline(frame.peel, mode, frame.color_format))
        rpass.set_bind_group(0, frame.camera_bind_group)
        rpass.set_bind_group(1, self.bind_group)
        rpass.set_bind_group(2, self.effects.bind_group)
        rpass.draw(6)

    def _uniform_bytes(self, frame) -> bytes:
        """The ground uniform of this frame, made again only when what it depends on
        changed (a still view's frames reuse it)."""
        scene = frame.scene
        low, high, ls = scene.extents()
        o = scene.options
        eye = scene.camera.position
        light = self.effects.light_view_proj
        height = scene.ground_height()
        key = (low.tobytes(), high.tobytes(), ls, scene.camera.up_dir, height,
               o.shadow_darkness, o.shadow_blur_iters, light.tobytes(), eye.tobytes(),
               frame.length_scale)
        if key == self._uniform_key:
            return self._uniform_data
        up, axis_u, axis_v = _plane_axes(scene.camera.up_dir)
        center = 0.5 * (low + high)
        center = center - np.dot(center, up) * up + height * up
        u = GROUND.new()
        u["center"] = (*center, 1.0)
        u["axis_u"] = (*axis_u, 0.0)
        u["axis_v"] = (*axis_v, 0.0)
        u["normal"] = (*up, 0.0)
        u["tile_size"] = 0.5 * ls
        u["extent"] = 4.5 * ls
        u["shadow_darkness"] = o.shadow_darkness
        u["blur_iters"] = o.shadow_blur_iters
        u["reflection_weight"] = REFLECTION_WEIGHT
        u["light_view_proj"] = light.T
        # The same for every pixel: made here, not in each fragment (a CPU rasterizer
        # evaluates uniform expressions per pixel; 1.7 ms of a 720p frame on lavapipe).
        eye_height = float(np.dot(eye - center, up)) / frame.length_scale
        u["view_fade"] = _smoothstep(0.0, 0.1, eye_height)
        self._uniform_key, self._uniform_data = key, u.tobytes()
        return self._uniform_data


@functools.cache
def _plane_axes(up_dir: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The up vector and two in-plane axes (the non-up world axes, right-handed)."""
    up = axis_vector(up_dir)
    axis_u = np.roll(np.abs(up), 1)
    return up, axis_u, np.cross(up, axis_u)


def _smoothstep(edge0: float, edge1: float, x: float) -> float:
    """WGSL's smoothstep."""
    t = min(max((x - edge0) / (edge1 - edge0), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)
