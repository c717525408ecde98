"""One-time driver work done on the device thread before the first frame needs it.

A driver sets up much of itself on first use: the memory kinds behind mappable and
device buffers and textures, its shader compiler, the first submit. On an NVIDIA
driver the first mappable buffer took ~45 ms to create and its first map ~85 ms, the
next ones well under 1 ms. Doing each once here, while the caller goes on, takes that
time off the first frame.

:func:`read_defaults` does the host's share, which no data decides, on the caller's
thread while the driver starts (the first registration's share too).
"""

from __future__ import annotations

import numpy as np
import wgpu

_SHADER = """
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return vec4f(f32(i & 1u), f32(i >> 1u), 0.5, 1.0);
}
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(1.0); }
@group(0) @binding(0) var<storage, read_write> data: array<u32>;
@compute @workgroup_size(1) fn cs_main() { data[0] = 1u; }
"""


def warm_up(device: wgpu.GPUDevice) -> None:
    """Create, use and drop one object of each kind a first frame makes."""
    bu, tu = wgpu.BufferUsage, wgpu.TextureUsage
    module = device.create_shader_module(label="warm-up", code=_SHADER)
    render = device.create_render_pipeline(
        label="warm-up", layout="auto",
        vertex={"module": module, "entry_point": "vs_main"},
        fragment={"module": module, "entry_point": "fs_main",
                  "targets": [{"format": "rgba8unorm"}]},
        primitive={"topology": "triangle-list"},
        depth_stencil={"format": "depth32float", "depth_write_enabled": True,
                       "depth_compare": "less"},
    )
    compute = device.create_compute_pipeline(
        label="warm-up", layout="auto", compute={"module": module, "entry_point": "cs_main"})
    storage = device.create_buffer(size=256, usage=bu.STORAGE | bu.COPY_SRC | bu.COPY_DST)
    device.queue.write_buffer(storage, 0, bytes(256))
    readback = device.create_buffer(size=256, usage=bu.MAP_READ | bu.COPY_DST)
    color = device.create_texture(size=(4, 4, 1), format="rgba8unorm",
                                  usage=tu.RENDER_ATTACHMENT | tu.COPY_SRC)
    depth = device.create_texture(size=(4, 4, 1), format="depth32float",
                                  usage=tu.RENDER_ATTACHMENT)
    group = device.create_bind_group(layout=compute.get_bind_group_layout(0),
                                     entries=[{"binding": 0, "resource": {"buffer": storage}}])
    encoder = device.create_command_encoder(label="warm-up")
    cpass = encoder.begin_compute_pass()
    cpass.set_pipeline(compute)
    cpass.set_bind_group(0, group)
    cpass.dispatch_workgroups(1)
    cpass.end()
    rpass = encoder.begin_render_pass(
        color_attachments=[{"view": color.create_view(), "load_op": "clear",
                            "store_op": "store", "clear_value": (0, 0, 0, 0)}],
        depth_stencil_attachment={"view": depth.create_view(), "depth_clear_value": 1.0,
                                  "depth_load_op": "clear", "depth_store_op": "store"})
    rpass.set_pipeline(render)
    rpass.draw(3)
    rpass.end()
    encoder.copy_buffer_to_buffer(storage, 0, readback, 0, 256)
    device.queue.submit([encoder.finish()])
    readback.map_sync("read")
    readback.unmap()
    for obj in (storage, readback, color, depth):
        obj.destroy()


#: what a structure draws with until the user chooses: its material and scalar colormap
DEFAULT_MATERIAL = "clay"
DEFAULT_COLORMAP = "viridis"


def read_defaults() -> None:
    """Read what most first frames need from files: the shader sources, the default
    material's flags and texture layers, the default colormap's table (~5-15 ms of
    reads, hashing and imports that the first frame would otherwise wait for)."""
    from ..core.colormaps import colormap_table
    from .resources import matcap_texels
    from .shader import read_all_sources

    read_all_sources()
    matcap_texels(DEFAULT_MATERIAL)
    colormap_table(DEFAULT_COLORMAP)


def warm_readers() -> None:
    """Run the registration readers once on tiny inputs (positions, edges, faces, values
    and each structure's options): a process's first call of each pays numpy's and the
    interpreter's first-use set-up, 3-4x its later calls."""
    from ..core.validation import as_array
    from ..structures.curve_network import CurveNetworkOptions, read_edges
    from ..structures.point_cloud import PointCloudOptions, as_positions
    from ..structures.polygons import read_faces
    from ..structures.surface_mesh import SurfaceMeshOptions

    points = np.zeros((4, 3))
    as_positions("points", points)
    read_edges(np.array([[0, 1], [1, 2]]), 4)
    read_faces(np.array([[0, 1, 2]]), 4)
    as_array("values", points[:, 0], (None,), np.float32)
    for options in (PointCloudOptions, CurveNetworkOptions, SurfaceMeshOptions):
        options().set_passive("color", (0.5, 0.5, 0.5))
