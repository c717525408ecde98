"""Screen-space ambient occlusion: an occlusion factor per scene pixel, from depth alone.

Two full-screen passes after the scene (and the peel layers) are drawn: occlusion into a
raw target, then a depth-aware blur into the target the composite multiplies the scene
color by. Both read only the scene depth, so every structure type gets occlusion (and
casts it) without drawing anything extra. The passes run only while SSAO is enabled.
"""

from __future__ import annotations

import numpy as np
import wgpu

from .layout import SSAO
from .resources import SS, TU, create_uniform, texture_entry, uniform_entry, write_if_changed
from .shader import shader_module

AO_FORMAT = "r8unorm"
#: a sample must lie this fraction of the radius behind the surface to count as occluded
BIAS_FRACTION = 0.03


class SSAOPass:
    """Encodes the occlusion and blur passes; :meth:`encode` returns the blurred target."""

    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        self.uniform = create_uniform(device, SSAO, "ssao uniform")
        self.occlusion_layout = device.create_bind_group_layout(
            label="ssao occlusion",
            entries=[texture_entry(0, sample_type="depth"), uniform_entry(1, SSAO, SS.FRAGMENT)],
        )
        self.blur_layout = device.create_bind_group_layout(
            label="ssao blur",
            entries=[texture_entry(0, sample_type="depth"), uniform_entry(1, SSAO, SS.FRAGMENT),
                     texture_entry(2, sample_type="unfilterable-float")],
        )
        self._pipelines: dict[str, wgpu.GPURenderPipeline] = {}
        self._targets: tuple | None = None  # (w, h, raw, blurred)
        self._groups: tuple | None = None  # (depth texture, raw, occlusion, blur)
        self.passes_run = 0

    def _pipeline(self, entry: str, layout) -> wgpu.GPURenderPipeline:
        if entry not in self._pipelines:
            module = shader_module(self.device, "ssao.wgsl")
            self._pipelines[entry] = self.device.create_render_pipeline(
                label=f"ssao {entry}",
                layout=self.device.create_pipeline_layout(bind_group_layouts=[layout]),
                vertex={"module": module, "entry_point": "vs_main"},
                fragment={"module": module, "entry_point": entry,
                          "targets": [{"format": AO_FORMAT}]},
                primitive={"topology": "triangle-list"},
            )
        return self._pipelines[entry]

    def _ao_targets(self, width: int, height: int):
        if self._targets is None or self._targets[:2] != (width, height):
            usage = TU.RENDER_ATTACHMENT | TU.TEXTURE_BINDING
            raw, blurred = (self.device.create_texture(label=f"ssao {name}",
                                                       size=(width, height, 1),
                                                       format=AO_FORMAT, usage=usage)
                            for name in ("raw", "blurred"))
            self._targets = (width, height, raw, blurred)
        return self._targets[2], self._targets[3]

    def _write_uniform(self, scene, width: int, height: int, ls: float) -> None:
        opts = scene.options
        proj = scene.camera.projection(ls)
        radius = float(opts.ssao_radius) * ls
        u = SSAO.new()
        u["proj"] = proj.T
        u["inv_proj"] = np.linalg.inv(proj).T
        u["size"] = (width, height)
        u["radius"] = radius
        u["strength"] = opts.ssao_strength
        u["bias"] = BIAS_FRACTION * radius
        u["sample_count"] = opts.ssao_sample_count
        write_if_changed(self.device, self.uniform, u.tobytes())

    def encode(self, encoder: wgpu.GPUCommandEncoder, frame,
               depth: wgpu.GPUTexture) -> wgpu.GPUTexture:
        """Record both passes for the scene depth ``depth``; the blurred factor target."""
        self._write_uniform(frame.scene, frame.width, frame.height, frame.length_scale)
        raw, blurred = self._ao_targets(frame.width, frame.height)
        if self._groups is None or self._groups[0] is not depth or self._groups[1] is not raw:
            depth_view = depth.create_view()
            ubuf = {"buffer": self.uniform}
            occlusion = self.device.create_bind_group(layout=self.occlusion_layout, entries=[
                {"binding": 0, "resource": depth_view}, {"binding": 1, "resource": ubuf}])
            blur = self.device.create_bind_group(layout=self.blur_layout, entries=[
                {"binding": 0, "resource": depth_view}, {"binding": 1, "resource": ubuf},
                {"binding": 2, "resource": raw.create_view()}])
            self._groups = (depth, raw, occlusion, blur)
        for entry, layout, group, target in (
            ("fs_occlusion", self.occlusion_layout, self._groups[2], raw),
            ("fs_blur", self.blur_layout, self._groups[3], blurred),
        ):
            rpass = encoder.begin_render_pass(color_attachments=[{
                "view": target.create_view(), "load_op": "clear", "store_op": "store",
                "clear_value": (1.0, 1.0, 1.0, 1.0),
            }])
            rpass.set_pipeline(self._pipeline(entry, layout))
            rpass.set_bind_group(0, group)
            rpass.draw(3)
            rpass.end()
        self.passes_run += 1
        return blurred
