"""Python uniform layouts agree with the WGSL structs the GPU compiles from them."""

from __future__ import annotations

import numpy as np
import pytest

from sciscope.render.device import get_device
from sciscope.render.layout import ALL_LAYOUTS, UniformLayout

pytestmark = pytest.mark.render

def _first_scalar_expr(field: str, wtype: str) -> str:
    """WGSL reading the first scalar of a field as raw u32 bits."""
    access = f"b_in[1].{field}"
    if wtype.startswith("mat"):
        access += "[0][0]"
    elif wtype.startswith("vec"):
        access += ".x"
    return access if wtype in ("u32", "vec4u") else f"bitcast<u32>({access})"


@pytest.mark.parametrize("layout", ALL_LAYOUTS, ids=lambda lay: lay.name)
def test_layout_size_and_offsets_match_wgsl(layout: UniformLayout):
    """An array of the struct has the Python stride, and every field reads back in place."""
    device = get_device().device
    n_fields = len(layout.fields)
    body = "\n".join(
        f"    b_out[{i + 1}] = {_first_scalar_expr(f, t)};"
        for i, (f, t) in enumerate(layout.fields)
    )
    code = f"""
{layout.wgsl()}
@group(0) @binding(0) var<storage, read> b_in: array<{layout.name}>;
@group(0) @binding(1) var<storage, read_write> b_out: array<u32>;
@compute @workgroup_size(1)
fn main() {{
    b_out[0] = arrayLength(&b_in);
{body}
}}
"""
    module = device.create_shader_module(code=code)
    pipeline = device.create_compute_pipeline(layout="auto",
                                              compute={"module": module, "entry_point": "main"})
    data = np.zeros(3, dtype=layout.dtype)
    for i, (field, _) in enumerate(layout.fields):
        flat = data[1][field].reshape(-1)
        marker = np.array([1000 + i]).astype(flat.dtype)
        flat[0] = marker[0]
        data[1][field] = flat.reshape(data[1][field].shape)
    import wgpu

    in_buf = device.create_buffer_with_data(data=data.tobytes(), usage=wgpu.BufferUsage.STORAGE)
    out_buf = device.create_buffer(size=4 * (n_fields + 1),
                                   usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
    group = device.create_bind_group(layout=pipeline.get_bind_group_layout(0), entries=[
        {"binding": 0, "resource": {"buffer": in_buf}},
        {"binding": 1, "resource": {"buffer": out_buf}},
    ])
    enc = device.create_command_encoder()
    cpass = enc.begin_compute_pass()
    cpass.set_pipeline(pipeline)
    cpass.set_bind_group(0, group)
    cpass.dispatch_workgroups(1)
    cpass.end()
    device.queue.submit([enc.finish()])
    out = np.frombuffer(device.queue.read_buffer(out_buf), np.uint32)
    assert out[0] == 3, f"WGSL stride differs from the Python size {layout.size}"
    for i, (field, _) in enumerate(layout.fields):
        raw = np.zeros(1, dtype=data[1][field].dtype)
        raw[0] = 1000 + i
        assert out[i + 1] == raw.view(np.uint32)[0], f"field {field} is at another offset"


def test_vec3_is_padded_to_16_bytes():
    lay = UniformLayout("T", [("a", "vec3f"), ("b", "f32"), ("c", "vec3f")])
    assert lay.dtype.fields["b"][1] == 12
    assert lay.dtype.fields["c"][1] == 16
    assert lay.size == 32
