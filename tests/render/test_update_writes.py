"""Position updates reuse their GPU buffer; renderers write nothing on an unchanged frame."""

from __future__ import annotations

import time

import numpy as np
import pytest
import wgpu

import sciscope as ps
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render


@pytest.fixture
def offscreen_64():
    ps.set_window_size(64, 64)


@pytest.fixture
def queue_writes(monkeypatch):
    """The buffers passed to queue.write_buffer, in order (the real calls still run)."""
    ps.screenshot_to_buffer()  # the engine and its device exist from here on
    queue = get_engine().device.queue
    written: list = []
    real = queue.write_buffer

    def counted(buffer, *args, **kwargs):
        written.append(buffer)
        return real(buffer, *args, **kwargs)

    monkeypatch.setattr(queue, "write_buffer", counted)
    return written


def renderer_buffers(structures) -> set[int]:
    """ids of the GPU buffers the structures' renderers (and quantity bindings) own."""
    renderers = get_engine().frame_graph.renderers
    out = set()
    for s in structures:
        r = renderers[id(s)]
        for owner in (r, r.quantity):
            out |= {id(v) for v in vars(owner).values() if isinstance(v, wgpu.GPUBuffer)}
    return out


def test_thousand_updates_reuse_the_position_buffer(offscreen_64):
    pts = np.random.default_rng(0).random((1_000, 3))
    pc = ps.register_point_cloud("p", pts)
    ps.screenshot_to_buffer()
    renderer = get_engine().frame_graph.renderers[id(pc)]
    buffer = renderer.positions
    uploads = renderer.stats["data_uploads"]
    for i in range(1_000):
        pc.update_point_positions(pts + 1e-3 * (i % 5))
        if i % 100 == 0:
            ps.screenshot_to_buffer()
            assert renderer.positions is buffer
    ps.screenshot_to_buffer()
    assert renderer.positions is buffer
    assert renderer.stats["data_uploads"] == uploads + 11  # once per frame that saw a change


@pytest.mark.parametrize("count", [10, 400_000])  # the big one is copied by the cast threads
def test_update_keeps_the_callers_float32_array_its_own(offscreen_64, count):
    pts = np.random.default_rng(1).random((count, 3)).astype(np.float32)
    pc = ps.register_point_cloud("p", pts * 0)
    pc.update_point_positions(pts)
    assert pts.flags.writeable  # not frozen by the structure
    np.testing.assert_array_equal(pc.points, pts)
    pts[0] = 7.0
    assert not np.any(pc.points == 7.0)


def test_unchanged_frame_issues_no_queue_writes(offscreen_64, queue_writes):
    rng = np.random.default_rng(2)
    pc = ps.register_point_cloud("p", rng.random((100, 3)))
    pc.add_scalar_quantity("s", rng.random(100), enabled=True)
    for i in range(5):
        ps.register_point_cloud(f"small {i}", rng.random((10, 3)))
    ps.screenshot_to_buffer()
    ps.screenshot_to_buffer()
    owned = renderer_buffers(ps.get_all_structures())
    queue_writes.clear()
    ps.screenshot_to_buffer()
    assert [b.label for b in queue_writes if id(b) in owned] == []
    pc.update_point_positions(rng.random((100, 3)))
    ps.screenshot_to_buffer()
    assert [b.label for b in queue_writes if id(b) in owned] == ["p"]  # only the positions


def test_a_flat_mesh_update_writes_its_positions_alone(offscreen_64, queue_writes):
    """Flat shading binds zeros for the normals: moved vertices rewrite the positions
    only, and the picture is that of the mesh registered where they moved to; smooth
    shading then writes real normals."""
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=2)
    verts, faces = np.asarray(sphere.vertices), np.asarray(sphere.faces)
    moved = verts * [1.3, 0.8, 1.0]
    ps.set_ground_plane_mode("none")  # (placed by the scene's extents)
    ps.look_at((0.4, 0.5, 3.0), (0, 0, 0))
    mesh = ps.register_surface_mesh("m", verts, faces, color=(0.3, 0.6, 0.9))
    ps.screenshot_to_buffer()
    r = get_engine().frame_graph.renderers[id(mesh)]
    queue_writes.clear()
    mesh.update_vertex_positions(moved)
    img = ps.screenshot_to_buffer()
    written = [b.label for b in queue_writes if b in r.buffers.values()]
    assert written == ["m positions"]
    mesh.set_smooth_shade(True)
    ps.screenshot_to_buffer()
    assert "m normals" in [b.label for b in queue_writes]
    mesh.remove()
    fresh = ps.register_surface_mesh("m", moved, faces, color=(0.3, 0.6, 0.9))
    fresh.set_smooth_shade(False)
    np.testing.assert_array_equal(img, ps.screenshot_to_buffer())


@pytest.mark.parametrize("values", [4096, 4099, 3 * 1001])
def test_big_writes_split_over_threads_arrive_whole(offscreen_64, monkeypatch, values):
    """A write over PARALLEL_WRITE_BYTES goes in parts from the cast threads; the buffer
    then holds exactly the array, whatever the part boundaries."""
    from sciscope.render import resources

    monkeypatch.setattr(resources, "PARALLEL_WRITE_BYTES", 64)
    device = get_engine().device
    data = np.random.default_rng(values).random(values).astype(np.float32)
    buf = device.create_buffer(size=data.nbytes,
                               usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_DST |
                               wgpu.BufferUsage.COPY_SRC)
    calls = []
    real = device.queue.write_buffer
    monkeypatch.setattr(device.queue, "write_buffer",
                        lambda *args: calls.append(args[1]) or real(*args))
    resources.write_buffer(device, buf, data)
    pool, workers = resources.cast_threads()
    assert len(calls) == (workers if pool is not None else 1)
    np.testing.assert_array_equal(np.frombuffer(device.queue.read_buffer(buf), np.float32), data)


def _copy_dst_buffer(device, nbytes: int):
    return device.create_buffer(size=nbytes, usage=wgpu.BufferUsage.STORAGE |
                                wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.COPY_SRC)


def test_overlapped_writes_land_in_order_before_the_block_ends(offscreen_64, monkeypatch):
    """Inside overlapped_writes a big write runs on; a second write to the same buffer waits
    for it, so the later array wins; finish_writes leaves nothing pending."""
    from sciscope.render import resources

    monkeypatch.setattr(resources, "PARALLEL_WRITE_BYTES", 64)
    device = get_engine().device
    first, second = (np.random.default_rng(s).random(5000).astype(np.float32) for s in (1, 2))
    buf, other = (_copy_dst_buffer(device, first.nbytes) for _ in range(2))
    with resources.overlapped_writes():
        resources.write_buffer(device, buf, first)
        resources.write_buffer(device, other, first)
        resources.write_buffer(device, buf, second)
        resources.finish_writes()
        assert resources._overlapped == {}
    assert resources._overlapped is None
    read = device.queue.read_buffer
    np.testing.assert_array_equal(np.frombuffer(read(buf), np.float32), second)
    np.testing.assert_array_equal(np.frombuffer(read(other), np.float32), first)


def test_overlapped_write_errors_surface_when_the_block_ends(offscreen_64, monkeypatch):
    from sciscope.render import resources

    monkeypatch.setattr(resources, "PARALLEL_WRITE_BYTES", 64)
    device = get_engine().device
    data = np.zeros(5000, np.float32)
    buf = _copy_dst_buffer(device, data.nbytes)

    def failing(*args):
        raise RuntimeError("write failed")

    monkeypatch.setattr(device.queue, "write_buffer", failing)
    with pytest.raises(RuntimeError, match="write failed"):
        with resources.overlapped_writes():
            resources.write_buffer(device, buf, data)
    assert resources._overlapped is None


def test_big_update_overlapped_with_the_frame_is_drawn(offscreen_64, monkeypatch):
    """An update big enough to be written on the cast threads while the frame is recorded
    is what the frame draws: the moved cloud's pixels, not the old ones."""
    from sciscope.render import resources

    monkeypatch.setattr(resources, "PARALLEL_WRITE_BYTES", 64)
    queue = get_engine().device.queue
    real = queue.write_buffer

    def slow(*args):  # still copying while the frame is recorded
        time.sleep(0.02)
        return real(*args)

    monkeypatch.setattr(queue, "write_buffer", slow)
    ps.set_ground_plane_mode("none")
    pts = np.random.default_rng(3).normal(size=(3000, 3)) * 0.3
    pc = ps.register_point_cloud("cloud", pts)
    ps.look_at((0, 0, 3), (0, 0, 0))
    before = ps.screenshot_to_buffer()
    pc.update_point_positions(pts + (100.0, 0.0, 0.0))  # out of view
    after = ps.screenshot_to_buffer()
    pc.update_point_positions(pts)
    back = ps.screenshot_to_buffer()
    assert (before[..., 3] > 0).sum() > 500  # the cloud covers the middle of the view
    assert (after[..., 3] > 0).sum() == 0
    np.testing.assert_array_equal(back, before)
