"""Point clouds bigger than one storage binding: drawn in chunks, same pixels, global picks."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render import resources
from sciscope.render.device import get_device
from sciscope.render.engine import get_engine

from .pixels import world_to_pixel

pytestmark = pytest.mark.render

#: bytes: 341 points of positions per binding, so 1,000 points take three chunks
FAKE_LIMIT = 4096


@pytest.fixture
def fake_limit():
    yield FAKE_LIMIT
    resources.STORAGE_BINDING_LIMIT = None


def _renderer(name: str):
    frame_graph = get_engine().frame_graph
    return next(r for r in frame_graph.renderers.values() if r.structure.name == name)


def _cloud(n: int = 1000) -> ps.PointCloud:
    rng = np.random.default_rng(3)
    pc = ps.register_point_cloud("c", rng.uniform(-1, 1, (n, 3)))
    pc.add_scalar_quantity("radius", rng.uniform(0.01, 0.06, n))
    pc.set_point_radius_quantity("radius", autoscale=False)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 3.5), (0, 0, 0))
    return pc


@pytest.mark.parametrize("quantity", ["scalar", "color", "transparency", "pretty", "ground"])
def test_split_cloud_renders_the_same_pixels(offscreen_128, fake_limit, quantity):
    pc = _cloud()
    rng = np.random.default_rng(4)
    if quantity == "scalar":
        pc.add_scalar_quantity("s", rng.normal(size=1000), enabled=True)
    elif quantity == "color":
        pc.add_color_quantity("rgb", rng.uniform(0, 1, (1000, 3)), enabled=True)
    elif quantity == "ground":  # the reflection pass draws the cloud mirrored
        pc.add_scalar_quantity("s", rng.normal(size=1000), enabled=True)
        ps.set_ground_plane_mode("tile_reflection")
    else:
        pc.add_scalar_quantity("s", rng.normal(size=1000), enabled=True)
        pc.add_transparency_quantity("a", rng.uniform(0.2, 1, 1000), enabled=True)
        if quantity == "pretty":
            ps.set_transparency_mode("pretty")
    whole = ps.screenshot_to_buffer()
    assert _renderer("c").chunks == []
    resources.STORAGE_BINDING_LIMIT = fake_limit
    split = ps.screenshot_to_buffer()
    chunks = _renderer("c").chunks
    assert len(chunks) >= 3 and sum(count for _, count, *_ in chunks) == 1000
    assert [start for start, *_ in chunks] == list(range(0, 1000, chunks[0][1]))
    assert (whole[..., 3] > 0).sum() > 2000  # the cloud covers much of the image
    np.testing.assert_array_equal(split, whole)
    resources.STORAGE_BINDING_LIMIT = None
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), whole)
    assert _renderer("c").chunks == []


def test_chunk_starts_are_aligned_for_every_stride(fake_limit):
    resources.STORAGE_BINDING_LIMIT = fake_limit
    device = get_device().device
    align = device.limits["min-storage-buffer-offset-alignment"]
    step = resources.chunk_elements(device, [12, 4, 16, 0])
    assert step * 16 <= fake_limit and step * 12 % align == 0 and step * 4 % align == 0
    with pytest.raises(ValueError, match="strides"):
        resources.chunk_elements(device, [0])


@pytest.mark.parametrize("target", [5, 400, 999])
def test_pick_in_a_later_chunk_returns_the_global_index(offscreen_128, fake_limit, target):
    pts = np.random.default_rng(5).uniform(-1, 1, (1000, 3))
    pts[target] = (0.0, 0.0, 1.5)  # the nearest point, under the center pixel
    pc = ps.register_point_cloud("c", pts)
    pc.set_radius(0.1, relative=False)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 3.5), (0, 0, 0))
    resources.STORAGE_BINDING_LIMIT = fake_limit
    r = ps.pick(screen_coords=world_to_pixel(pts[target]))
    assert len(_renderer("c").chunks) == 3
    assert r.is_hit and r.structure_data["index"] == target and r.local_index == target


def test_cloud_beyond_the_device_binding_limit(offscreen_128):
    """12M points: 144 MB of positions, past lavapipe's 128 MiB storage binding.

    All but three points have radius 0 (degenerate billboards), so a pass costs only the
    vertex work (5-10 s on lavapipe). One pick pass draws both chunks; the point picked
    lies in the second one and comes back with its global index and its sphere's front.
    """
    n = 12_000_000
    device = get_device().device
    if n * 12 <= device.limits["max-storage-buffer-binding-size"]:
        pytest.skip("this device binds 144 MB in one storage binding")
    pts = np.zeros((n, 3), np.float32)
    pts[:, 0] = np.linspace(-1, 1, n, dtype=np.float32)
    pts[:, 2] = -1.0
    radii = np.zeros(n, np.float32)
    targets = {5: (-0.5, 0.3, 0.0), n // 2 + 7: (0.0, 0.0, 0.0), n - 3: (0.5, -0.3, 0.0)}
    for index, p in targets.items():
        pts[index] = p
        radii[index] = 0.15
    pc = ps.register_point_cloud("big", pts)
    pc.add_scalar_quantity("r", radii)
    pc.set_point_radius_quantity("r", autoscale=False)
    pc.add_scalar_quantity("x", pts[:, 0], enabled=True)
    ps.set_ground_plane_mode("none")
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 3), (0, 0, 0))
    r = ps.pick(screen_coords=world_to_pixel(targets[n - 3]))
    chunks = _renderer("big").chunks
    assert len(chunks) == 2 and chunks[1][0] <= n - 3
    assert r.is_hit and r.structure_data["index"] == n - 3
    np.testing.assert_allclose(r.position, (0.5, -0.3, 0.15), atol=0.02)
