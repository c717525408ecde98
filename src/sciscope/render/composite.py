"""The composite pass: SSAA resolve, tone mapping and background, into the output."""

from __future__ import annotations

import numpy as np
import wgpu

from ..core.matcap import srgb_to_linear
from . import pipeline_builds
from .layout import COMPOSITE
from .resources import BU, SS, TU, create_uniform, uniform_entry, write_if_changed
from .shader import shader_module

#: the gamma the sRGB encoding stands for; set_gamma(g) adds a power of DISPLAY_GAMMA / g
DISPLAY_GAMMA = 2.2


def gamma_changes_colors(scene) -> bool:
    """Whether the composite applies a gamma power (set_gamma other than 2.2)."""
    return DISPLAY_GAMMA / scene.options.gamma != 1.0


def linear_background(scene) -> np.ndarray:
    """The background as linear RGB and its alpha, float32."""
    bg = np.zeros(4, np.float32)
    bg[:3] = srgb_to_linear(scene.options.background_color[:3])
    bg[3] = scene.options.background_color[3]
    return bg


def background_clear(scene) -> tuple:
    """The linear, opaque clear color of a frame drawn over its background directly."""
    r, g, b, _ = (float(c) for c in linear_background(scene))
    return (r, g, b, 1.0)


class CompositePass:
    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        self.uniform = create_uniform(device, COMPOSITE, "composite uniform")
        self.background = device.create_buffer(size=16, usage=BU.UNIFORM | BU.COPY_DST)
        self.layout = device.create_bind_group_layout(
            label="composite",
            entries=[
                {"binding": 0, "visibility": SS.FRAGMENT,
                 "texture": {"sample_type": "unfilterable-float", "view_dimension": "2d"}},
                uniform_entry(1, COMPOSITE, SS.FRAGMENT),
                {"binding": 2, "visibility": SS.FRAGMENT,
                 "buffer": {"type": "uniform", "min_binding_size": 16}},
                {"binding": 3, "visibility": SS.FRAGMENT,
                 "texture": {"sample_type": "unfilterable-float", "view_dimension": "2d"}},
            ],
        )
        # bound in place of the occlusion factor when SSAO is off (never read then)
        self.no_occlusion = device.create_texture(
            label="no occlusion", size=(1, 1, 1), format="r8unorm", usage=TU.TEXTURE_BINDING)
        self._pipelines: dict[tuple, wgpu.GPURenderPipeline] = {}
        self._bind: tuple | None = None

    def _pipeline(self, target_format: str, transparent_bg: bool, occlusion: bool,
                  ssaa: int, gamma_power: bool, soon: bool = False) -> wgpu.GPURenderPipeline:
        key = (target_format, transparent_bg, occlusion, ssaa, gamma_power)

        def build() -> wgpu.GPURenderPipeline:
            module = shader_module(self.device, "composite.wgsl")
            layout = self.device.create_pipeline_layout(bind_group_layouts=[self.layout])
            encode = not target_format.endswith("-srgb")
            return self.device.create_render_pipeline(
                label="composite", layout=layout,
                vertex={"module": module, "entry_point": "vs_main"},
                fragment={
                    "module": module, "entry_point": "fs_main",
                    "targets": [{"format": target_format}],
                    "constants": {"ENCODE_SRGB": encode, "TRANSPARENT_BG": transparent_bg,
                                  "OCCLUSION": occlusion, "SSAA": ssaa,
                                  "GAMMA_POWER": gamma_power},
                },
                primitive={"topology": "triangle-list"},
            )

        return pipeline_builds.fetch(self._pipelines, key, build, soon)

    def prefetch(self, target_format: str, scene, ssaa: int, transparent_bg: bool,
                 occlusion: bool) -> None:
        """Start building the pipeline :meth:`encode` will use with these arguments."""
        self._pipeline(target_format, transparent_bg, occlusion, ssaa,
                       gamma_changes_colors(scene), soon=True)

    def encode(self, encoder, scene_color: wgpu.GPUTexture, target: wgpu.GPUTextureView,
               target_format: str, scene, ssaa: int, transparent_bg: bool,
               occlusion: wgpu.GPUTexture | None = None) -> None:
        """Resolve ``scene_color`` into ``target``; ``occlusion``: SSAO factors to apply."""
        u = COMPOSITE.new()
        u["exposure"] = scene.options.exposure
        u["white_level"] = scene.options.white_level
        gamma_power = DISPLAY_GAMMA / scene.options.gamma
        u["gamma_power"] = gamma_power
        write_if_changed(self.device, self.uniform, u.tobytes())
        write_if_changed(self.device, self.background, linear_background(scene).tobytes())
        ao = self.no_occlusion if occlusion is None else occlusion
        if self._bind is None or self._bind[0] is not scene_color or self._bind[1] is not ao:
            group = self.device.create_bind_group(
                layout=self.layout,
                entries=[
                    {"binding": 0, "resource": scene_color.create_view()},
                    {"binding": 1, "resource": {"buffer": self.uniform}},
                    {"binding": 2, "resource": {"buffer": self.background}},
                    {"binding": 3, "resource": ao.create_view()},
                ],
            )
            self._bind = (scene_color, ao, group)
        rpass = encoder.begin_render_pass(color_attachments=[{
            "view": target, "load_op": "clear", "store_op": "store",
            "clear_value": (0.0, 0.0, 0.0, 0.0),
        }])
        rpass.set_pipeline(self._pipeline(target_format, transparent_bg, occlusion is not None,
                                          ssaa, gamma_changes_colors(scene)))
        rpass.set_bind_group(0, self._bind[2])
        rpass.draw(3)
        rpass.end()
