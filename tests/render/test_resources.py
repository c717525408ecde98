"""GPU resources: nothing leaks across register/remove loops, quantity updates and a
headless soak; oversized requests raise a clear exception and the process goes on.

Full counts (the issue's 1,000 structures of 1e5 points and 10,000-frame soak) run with
SCISCOPE_FULL_SOAK=1 (marked slow; once per release); ``make test`` runs the reduced ones."""

from __future__ import annotations

import gc
import os

import numpy as np
import pytest
import wgpu

import sciscope as ps

pytestmark = pytest.mark.render
FULL = os.environ.get("SCISCOPE_FULL_SOAK") == "1"
full_only = pytest.mark.skipif(not FULL, reason="full count: set SCISCOPE_FULL_SOAK=1")
TRACKED = ("Buffer", "Texture", "TextureView", "BindGroup", "RenderPipeline", "ShaderModule",
           "BindGroupLayout", "Sampler")


def live_objects() -> dict[str, int]:
    """wgpu-py's live object counts (wgpu.diagnostics), after collecting garbage."""
    gc.collect()
    counts = wgpu.diagnostics.object_counts.get_dict()
    out = {k: counts[k]["count"] for k in TRACKED}
    out["resource_mem"] = counts["total"]["resource_mem"]
    return out


@pytest.fixture
def offscreen_64():
    ps.set_window_size(64, 64)


def _register_remove_loop(n_structures: int, n_points: int) -> None:
    rng = np.random.default_rng(0)
    for i in range(n_structures):
        pts = rng.random((n_points, 3))
        pc = ps.register_point_cloud(f"p{i}", pts)
        pc.add_scalar_quantity("s", pts[:, 0], enabled=True)
        ps.screenshot_to_buffer()
        ps.remove_point_cloud(f"p{i}")


@pytest.mark.parametrize("n_structures,n_points", [
    (200, 10_000),
    pytest.param(1000, 100_000, marks=[pytest.mark.slow, full_only]),
])
def test_register_remove_releases_gpu_objects(offscreen_64, n_structures, n_points):
    _register_remove_loop(3, n_points)  # warm the shared caches (pipelines, colormaps)
    ps.remove_all_structures()
    ps.screenshot_to_buffer()
    start = live_objects()
    _register_remove_loop(n_structures, n_points)
    ps.remove_all_structures()
    ps.screenshot_to_buffer()
    assert live_objects() == start


@pytest.mark.parametrize("n_updates", [1000, pytest.param(10_000, marks=[pytest.mark.slow,
                                                                          full_only])])
def test_quantity_updates_allocate_no_buffers(offscreen_64, n_updates):
    pts = np.random.default_rng(1).random((10_000, 3))
    pc = ps.register_point_cloud("p", pts)
    q = pc.add_scalar_quantity("s", pts[:, 0], enabled=True)
    ps.screenshot_to_buffer()
    start = live_objects()
    first = ps.screenshot_to_buffer()
    for i in range(n_updates):
        q.update_values(pts[:, i % 3])
        pc.update_point_positions(pts + 1e-3 * (i % 7))
        if i % 10 == 0:
            ps.screenshot_to_buffer()
    assert live_objects() == start
    q.update_values(pts[:, 0])
    pc.update_point_positions(pts)
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), first)


@pytest.mark.parametrize("n_frames", [500, pytest.param(10_000, marks=[pytest.mark.slow,
                                                                       full_only])])
def test_headless_soak(offscreen_64, n_frames):
    rng = np.random.default_rng(2)
    pts = rng.random((2000, 3))
    pc = ps.register_point_cloud("p", pts)
    q = pc.add_scalar_quantity("s", pts[:, 0], enabled=True)
    m = ps.register_surface_mesh("m", pts[:4], [[0, 1, 2], [0, 2, 3]])
    m.add_vector_quantity("v", rng.random((4, 3)), enabled=True)
    counts = []
    for i in range(n_frames):
        t = 2 * np.pi * i / 100
        ps.look_at((0.5 + 3 * np.cos(t), 0.5, 0.5 + 3 * np.sin(t)), (0.5, 0.5, 0.5))
        pc.update_point_positions(pts + 0.01 * np.sin(t))
        q.update_values(pts[:, i % 3])
        img = ps.screenshot_to_buffer()
        if i % 100 == 99:
            counts.append(live_objects())
    assert img[..., 3].any()
    assert all(c == counts[0] for c in counts), counts


def test_ten_billion_points_raise_memory_error(offscreen_64):
    ps.register_point_cloud("ok", np.zeros((3, 3)))
    before = ps.screenshot_to_buffer()
    huge = np.broadcast_to(np.zeros(3, np.float32), (10_000_000_000 // 3, 3))  # no allocation
    with pytest.raises(MemoryError, match="'points'.*bytes"):
        ps.register_point_cloud("huge", huge)
    assert [s.name for s in ps.get_all_structures()] == ["ok"]
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before)


def test_buffer_over_device_limit_raises_before_wgpu(offscreen_64):
    from sciscope.render.device import get_device
    from sciscope.render.resources import create_storage

    device = get_device().device
    limit = int(device.limits["max-buffer-size"])
    too_big = np.broadcast_to(np.zeros(1, np.uint8), (limit + 1,))  # a view: no allocation
    buffers = live_objects()["Buffer"]
    with pytest.raises(MemoryError, match="max-buffer-size"):
        create_storage(device, too_big, "test")
    assert live_objects()["Buffer"] == buffers
    ps.register_point_cloud("ok", np.zeros((3, 3)))
    assert ps.screenshot_to_buffer().shape == (64, 64, 4)


# --- device loss and GPU errors ------------------------------------------------------------
def _small_scene():
    rng = np.random.default_rng(3)
    pts = rng.random((500, 3))
    pc = ps.register_point_cloud("p", pts)
    pc.add_scalar_quantity("s", pts[:, 0], enabled=True)
    ps.register_surface_mesh("m", pts[:4], [[0, 1, 2], [0, 2, 3]])


def test_device_loss_recovers_transparently(offscreen_64):
    from sciscope.render import engine

    _small_scene()
    before = ps.screenshot_to_buffer()
    assert before[..., 3].any()
    lost = engine.get_engine()
    lost.device.destroy()  # a real loss: every later call on that device fails
    after = ps.screenshot_to_buffer()
    assert engine.get_engine() is not lost
    np.testing.assert_array_equal(after, before)
    y, x = np.unravel_index(np.argmax(before[..., 3]), before.shape[:2])
    expected = ps.pick(buffer_coords=(int(x), int(y)))
    assert expected.is_hit
    engine.get_engine().device.destroy()  # picking renders too: it recovers the same way
    hit = ps.pick(buffer_coords=(int(x), int(y)))
    assert (hit.structure_name, hit.local_index) == (expected.structure_name,
                                                     expected.local_index)
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before)


def test_gpu_error_in_a_frame_raises_gpu_error_then_next_frame_renders(offscreen_64,
                                                                        monkeypatch):
    from sciscope.render.frame import FrameGraph

    _small_scene()
    before = ps.screenshot_to_buffer()
    original = FrameGraph.render
    calls = []

    def failing_render(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == 1:  # a real validation error, raised by wgpu mid-frame
            self.device.create_texture(size=(10**6, 1, 1), format="rgba8unorm",
                                       usage=wgpu.TextureUsage.TEXTURE_BINDING)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(FrameGraph, "render", failing_render)
    with pytest.raises(ps.GPUError, match="screenshot_to_buffer: GPUValidationError") as err:
        ps.screenshot_to_buffer()
    assert isinstance(err.value, RuntimeError) and "call again" in str(err.value)
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before)


def test_gpu_out_of_memory_raises_memory_error(offscreen_64, monkeypatch):
    from sciscope.render.engine import Engine

    _small_scene()
    before = ps.screenshot_to_buffer()

    def oom(self, *args, **kwargs):
        raise wgpu.GPUOutOfMemoryError("Out of memory")

    monkeypatch.setattr(Engine, "render_to_array", oom)
    with pytest.raises(ps.GPUOutOfMemoryError, match="ran out of memory") as err:
        ps.screenshot_to_buffer()
    assert isinstance(err.value, MemoryError) and isinstance(err.value, ps.GPUError)
    monkeypatch.undo()
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before)


def test_registration_checks_the_device_buffer_limit(offscreen_64, monkeypatch):
    from sciscope.core import validation

    ps.screenshot_to_buffer()  # a device exists: its limit is known
    assert validation.GPU_MAX_BUFFER_BYTES == int(
        ps.render_device_info()["limits"]["max-buffer-size"])
    monkeypatch.setattr(validation, "GPU_MAX_BUFFER_BYTES", 100 * 12)
    with pytest.raises(MemoryError, match="'points'.*max-buffer-size"):
        ps.register_point_cloud("big", np.zeros((101, 3)))
    with pytest.raises(MemoryError, match="'points'.*max-buffer-size"):
        ps.register_point_cloud("big", np.zeros((101, 3)).tolist())
    assert ps.get_all_structures() == []
    pc = ps.register_point_cloud("ok", np.zeros((100, 3)))
    with pytest.raises(MemoryError, match="'new_positions'"):
        pc.update_point_positions(np.zeros((101, 3)))  # wrong count or too big: rejected
    assert ps.screenshot_to_buffer()[..., 3].any()


def test_oversized_buffer_at_draw_time_then_next_frame_renders(offscreen_64, monkeypatch):
    from sciscope.render import resources

    ps.register_point_cloud("ok", np.random.default_rng(4).random((10, 3)))
    before = ps.screenshot_to_buffer()
    ps.register_point_cloud("big", np.zeros((1000, 3)))  # registered while the limit allows
    monkeypatch.setattr(resources, "max_buffer_size", lambda device: 4000)
    with pytest.raises(MemoryError, match="big.*max-buffer-size"):
        ps.screenshot_to_buffer()
    ps.remove_point_cloud("big")
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before)


def test_render_device_info(offscreen_64):
    info = ps.render_device_info()
    assert info["adapter"] and info["backend"]
    assert info["limits"]["max-buffer-size"] > 0
    assert isinstance(info["features"], list)


# --- the shared placeholder and quantity group ---------------------------------------------
def _engine_graph():
    from sciscope.render.engine import get_engine

    return get_engine().frame_graph


def _renderer_of(structure):
    return next(r for r in _engine_graph().renderers.values() if r.structure is structure)


def test_structures_without_data_share_one_placeholder_and_quantity_group(offscreen_64):
    square = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
    a = ps.register_curve_network("a", square, "loop", radius=0.05)
    b = ps.register_curve_network("b", np.array(square) + [0, 0, 1.0], "loop", radius=0.05)
    ps.look_at((0.5, 0.5, 4.0), (0.5, 0.5, 0.5))
    ps.set_ground_plane_mode("none")
    before = ps.screenshot_to_buffer()
    shared = _engine_graph().shared
    ra, rb = _renderer_of(a), _renderer_of(b)
    assert ra.quantity.bind_group is rb.quantity.bind_group is shared.empty_quantity_group()
    assert ra.buffers["node_radii"] is shared.no_storage
    # Four node radii fill 16 bytes, the placeholder's size: they get a buffer of their
    # own, and the other network keeps its zeros.
    a.add_scalar_quantity("r", [0.2, 0.2, 0.2, 0.2])
    a.set_node_radius_quantity("r", autoscale=False)
    a.add_scalar_quantity("s", [0.0, 1.0, 2.0, 3.0], enabled=True)
    after = ps.screenshot_to_buffer()
    assert ra.buffers["node_radii"] is not shared.no_storage
    assert ra.quantity.bind_group is not shared.empty_quantity_group()
    assert rb.quantity.bind_group is shared.empty_quantity_group()
    assert (np.abs(after.astype(int) - before).max(-1) > 30).sum() > 50  # thicker, colored
    # Removing a structure leaves the placeholder (destroyed, it would fail the next
    # frame's validation): the other network is still drawn.
    ps.remove_curve_network("a")
    ps.register_point_cloud("p", np.zeros((3, 3)))
    shot = ps.screenshot_to_buffer()
    assert (np.abs(shot.astype(int) - shot[0, 0]).max(-1) > 30).sum() > 50


def test_a_mesh_binds_the_placeholder_for_data_it_lacks(offscreen_64):
    """A mesh drawn indexed with a scalar and no transparency quantity binds the shared
    placeholder for its topology and its alpha; a transparency quantity shown later gets
    a buffer of its own, and removing the mesh leaves the placeholder for the rest."""
    verts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    a = ps.register_surface_mesh("a", verts, faces)
    a.add_scalar_quantity("x", verts[:, 0], enabled=True)
    ps.register_surface_mesh("b", verts + [1.5, 0, 0], faces, color=(0.9, 0.2, 0.2))
    ps.screenshot_to_buffer()
    shared = _engine_graph().shared
    ra = _renderer_of(a)
    assert ra._structure_buffers()[2] is shared.no_storage  # (no per-triangle ids)
    assert ra.quantity.alpha_buf is shared.no_storage
    ps.set_transparency_mode("simple")
    a.add_transparency_quantity("t", [0.2, 0.4, 0.6, 0.8], enabled=True)
    ps.screenshot_to_buffer()
    assert ra.quantity.alpha_buf is not shared.no_storage
    assert ra.quantity.alpha_buf.size == 16
    ps.set_transparency_mode("none")
    a.remove()
    shot = ps.screenshot_to_buffer()
    red = (shot[..., 0] > 150) & (shot[..., 1] < 100)
    assert red.sum() > 50  # 'b' is still drawn
