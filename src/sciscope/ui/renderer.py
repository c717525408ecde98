"""The UI pass: Dear ImGui's draw data drawn with wgpu into the frame graph's output target.

Follows the recipe of wgpu-py's imgui backend (``wgpu.utils.imgui``): imgui's textures
(the font atlas, grown on demand) live in wgpu textures, the vertex and index lists of a
frame go into two buffers, and each draw command becomes a scissored indexed draw.

Unlike that backend this pass serves any number of target formats (the window's surface
and screenshot targets), one pipeline each, and handles gamma exactly: imgui's colors are
sRGB values and its look assumes blending in sRGB space. sciscope's outputs are plain
``*unorm`` targets with the sRGB encoding done by the composite pass, so the UI is written
as is. On an ``*-srgb`` target the shader decodes with the exact sRGB curve so the
hardware encode gives the colors back (blending then happens in linear space, which only
makes translucent panels a little lighter).
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np
import wgpu
from imgui_bundle import imgui

BU, TU, SS = wgpu.BufferUsage, wgpu.TextureUsage, wgpu.ShaderStage

UI_WGSL = """
// ui: Dear ImGui's triangles; group 0 u_ui (screen transform) + smp_ui, group 1 t_ui.
struct UiUniforms { scale: vec2f, translate: vec2f };
@group(0) @binding(0) var<uniform> u_ui: UiUniforms;
@group(0) @binding(1) var smp_ui: sampler;
@group(1) @binding(0) var t_ui: texture_2d<f32>;

override DECODE_SRGB: bool = false;

struct VsOut {
    @builtin(position) pos: vec4f,
    @location(0) color: vec4f,
    @location(1) uv: vec2f,
};

@vertex
fn vs_main(@location(0) pos: vec2f, @location(1) uv: vec2f,
           @location(2) color: vec4f) -> VsOut {
    var out: VsOut;
    out.pos = vec4f(pos * u_ui.scale + u_ui.translate, 0.0, 1.0);
    out.color = color;
    out.uv = uv;
    return out;
}

fn srgb_to_linear(c: vec3f) -> vec3f {
    return select(pow((c + 0.055) / 1.055, vec3f(2.4)), c / 12.92, c <= vec3f(0.04045));
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let c = in.color * textureSample(t_ui, smp_ui, in.uv);
    if (DECODE_SRGB) {
        return vec4f(srgb_to_linear(c.rgb), c.a);
    }
    return c;
}
"""


def _bytes(address: int, size: int) -> bytes:
    return ctypes.string_at(ctypes.c_void_p(address), size)


class ImguiRenderPass:
    """Records imgui's draw data as the last render pass of a frame, for any target format."""

    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        self.module = device.create_shader_module(label="ui", code=UI_WGSL)
        self.uniform = device.create_buffer(label="ui uniform", size=16,
                                            usage=BU.UNIFORM | BU.COPY_DST)
        self.sampler = device.create_sampler(label="ui", mag_filter="linear",
                                             min_filter="linear")
        self.layout0 = device.create_bind_group_layout(label="ui", entries=[
            {"binding": 0, "visibility": SS.VERTEX,
             "buffer": {"type": "uniform", "min_binding_size": 16}},
            {"binding": 1, "visibility": SS.FRAGMENT, "sampler": {"type": "filtering"}},
        ])
        self.layout1 = device.create_bind_group_layout(label="ui texture", entries=[
            {"binding": 0, "visibility": SS.FRAGMENT,
             "texture": {"sample_type": "float", "view_dimension": "2d"}},
        ])
        self.group0 = device.create_bind_group(layout=self.layout0, entries=[
            {"binding": 0, "resource": {"buffer": self.uniform}},
            {"binding": 1, "resource": self.sampler},
        ])
        self.pipeline_layout = device.create_pipeline_layout(
            bind_group_layouts=[self.layout0, self.layout1])
        self._pipelines: dict[str, wgpu.GPURenderPipeline] = {}
        self._textures: dict[int, tuple[Any, wgpu.GPUBindGroup]] = {}
        self._next_id = 1
        self._vertex: wgpu.GPUBuffer | None = None
        self._index: wgpu.GPUBuffer | None = None

    # --- pipelines ---------------------------------------------------------------------
    def pipeline(self, target_format: str) -> wgpu.GPURenderPipeline:
        """The pipeline writing ``target_format`` (created on first use)."""
        if target_format not in self._pipelines:
            blend = {
                "color": {"src_factor": "src-alpha", "dst_factor": "one-minus-src-alpha"},
                "alpha": {"src_factor": "one", "dst_factor": "one-minus-src-alpha"},
            }
            vertex_layout = {"array_stride": imgui.VERTEX_SIZE, "attributes": [
                {"format": "float32x2", "offset": 0, "shader_location": 0},
                {"format": "float32x2", "offset": 8, "shader_location": 1},
                {"format": "unorm8x4", "offset": 16, "shader_location": 2},
            ]}
            self._pipelines[target_format] = self.device.create_render_pipeline(
                label="ui", layout=self.pipeline_layout,
                vertex={"module": self.module, "entry_point": "vs_main",
                        "buffers": [vertex_layout]},
                fragment={"module": self.module, "entry_point": "fs_main",
                          "targets": [{"format": target_format, "blend": blend}],
                          "constants": {"DECODE_SRGB": target_format.endswith("-srgb")}},
                primitive={"topology": "triangle-list", "cull_mode": "none"},
            )
        return self._pipelines[target_format]

    # --- textures ------------------------------------------------------------------------
    def register_texture(self, view: wgpu.GPUTextureView) -> Any:
        """Make a texture view drawable with ``imgui.image``; returns its ``ImTextureRef``."""
        tex_id = self._next_id
        self._next_id += 1
        group = self.device.create_bind_group(layout=self.layout1,
                                              entries=[{"binding": 0, "resource": view}])
        self._textures[tex_id] = (view, group)
        return imgui.ImTextureRef(tex_id)

    def unregister_texture(self, ref: Any) -> None:
        """Forget a texture given by :meth:`register_texture` (its draws then skip)."""
        self._textures.pop(ref.get_tex_id(), None)

    def _sync_texture(self, tex: Any) -> None:
        """Create, update or destroy the wgpu side of one of imgui's textures."""
        status = tex.status
        if status == imgui.ImTextureStatus.want_create:
            texture = self.device.create_texture(
                label="ui texture", size=(tex.width, tex.height, 1), format="rgba8unorm",
                usage=TU.TEXTURE_BINDING | TU.COPY_DST)
            ref = self.register_texture(texture.create_view())
            self._textures[ref.get_tex_id()] += (texture,)
            tex.set_tex_id(ref.get_tex_id())
            x, y, w, h = 0, 0, tex.width, tex.height
        elif status == imgui.ImTextureStatus.want_updates:
            r = tex.update_rect
            x, y, w, h = r.x, r.y, r.w, r.h
        elif status == imgui.ImTextureStatus.want_destroy and tex.unused_frames > 0:
            self._textures.pop(tex.tex_id, None)
            tex.set_tex_id(0)
            tex.set_status(imgui.ImTextureStatus.destroyed)
            return
        else:
            return
        bpp = tex.bytes_per_pixel
        pixels = np.asarray(tex.get_pixels_array(), dtype=np.uint8).reshape(-1)
        start = (y * tex.width + x) * bpp
        texture = self._textures[tex.tex_id][2]
        self.device.queue.write_texture(
            {"texture": texture, "origin": (x, y, 0), "mip_level": 0},
            pixels[start:], {"offset": 0, "bytes_per_row": tex.width * bpp}, (w, h, 1))
        tex.set_status(imgui.ImTextureStatus.ok)

    # --- drawing ----------------------------------------------------------------------------
    def _upload(self, draw_data: Any) -> None:
        vertices = b"".join(_bytes(cl.vtx_buffer.data_address(),
                                   cl.vtx_buffer.size() * imgui.VERTEX_SIZE)
                            for cl in draw_data.cmd_lists)
        indices = b"".join(_bytes(cl.idx_buffer.data_address(),
                                  cl.idx_buffer.size() * imgui.INDEX_SIZE)
                           for cl in draw_data.cmd_lists)
        indices += b"\0" * (-len(indices) % 4)  # buffer writes come in multiples of 4 bytes
        if self._vertex is None or self._vertex.size < len(vertices):
            self._vertex = self.device.create_buffer(
                label="ui vertices", size=max(len(vertices) * 2, 1 << 16),
                usage=BU.VERTEX | BU.COPY_DST)
        if self._index is None or self._index.size < len(indices):
            self._index = self.device.create_buffer(
                label="ui indices", size=max(len(indices) * 2, 1 << 15),
                usage=BU.INDEX | BU.COPY_DST)
        self.device.queue.write_buffer(self._vertex, 0, vertices)
        self.device.queue.write_buffer(self._index, 0, indices)
        pos, size = draw_data.display_pos, draw_data.display_size
        u = np.array([2.0 / size.x, -2.0 / size.y,
                      -1.0 - 2.0 * pos.x / size.x, 1.0 + 2.0 * pos.y / size.y], np.float32)
        self.device.queue.write_buffer(self.uniform, 0, u.tobytes())

    def encode(self, encoder: wgpu.GPUCommandEncoder, target: wgpu.GPUTextureView,
               target_format: str, draw_data: Any) -> None:
        """Draw ``draw_data`` over what ``target`` holds (load, not clear)."""
        if draw_data is None:
            return
        for tex in draw_data.textures or ():
            if tex.status != imgui.ImTextureStatus.ok:
                self._sync_texture(tex)
        scale = draw_data.framebuffer_scale
        fb_w = int(draw_data.display_size.x * scale.x)
        fb_h = int(draw_data.display_size.y * scale.y)
        if draw_data.cmd_lists_count == 0 or fb_w <= 0 or fb_h <= 0:
            return
        self._upload(draw_data)
        rpass = encoder.begin_render_pass(label="ui", color_attachments=[{
            "view": target, "load_op": "load", "store_op": "store",
        }])
        rpass.set_pipeline(self.pipeline(target_format))
        rpass.set_bind_group(0, self.group0)
        rpass.set_vertex_buffer(0, self._vertex)
        rpass.set_index_buffer(self._index, "uint16" if imgui.INDEX_SIZE == 2 else "uint32")
        w, h = target.size[:2] if hasattr(target, "size") else (fb_w, fb_h)
        off = draw_data.display_pos
        vtx_base = idx_base = 0
        for cl in draw_data.cmd_lists:
            for cmd in cl.cmd_buffer:
                entry = self._textures.get(cmd.tex_ref.get_tex_id())
                c = cmd.clip_rect
                x0 = max(int((c.x - off.x) * scale.x), 0)
                y0 = max(int((c.y - off.y) * scale.y), 0)
                x1 = min(int((c.z - off.x) * scale.x + 0.999), w)
                y1 = min(int((c.w - off.y) * scale.y + 0.999), h)
                if entry is None or x1 <= x0 or y1 <= y0:
                    continue
                rpass.set_bind_group(1, entry[1])
                rpass.set_scissor_rect(x0, y0, x1 - x0, y1 - y0)
                rpass.draw_indexed(cmd.elem_count, 1, cmd.idx_offset + idx_base,
                                   cmd.vtx_offset + vtx_base, 0)
            vtx_base += cl.vtx_buffer.size()
            idx_base += cl.idx_buffer.size()
        rpass.end()
