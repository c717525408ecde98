"""Many small plain point clouds in one draw: the same pixels as one draw per cloud."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render import point_batch
from sciscope.render.engine import get_engine

from .pixels import world_to_pixel

pytestmark = pytest.mark.render

N_CLOUDS = 20


@pytest.fixture
def batch_switch():
    yield
    point_batch.ENABLED = True


def _clouds(n: int = N_CLOUDS) -> list[ps.PointCloud]:
    """Clouds on a 5 x 4 grid, each its own color, radius and transform."""
    rng = np.random.default_rng(7)
    clouds = []
    for i in range(n):
        pts = rng.uniform(-0.3, 0.3, (40, 3))
        pc = ps.register_point_cloud(f"c{i}", pts, color=tuple(rng.uniform(0, 1, 3)))
        pc.set_radius(float(rng.uniform(0.03, 0.06)), relative=False)
        t = np.eye(4)
        angle = rng.uniform(0, np.pi)
        t[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
        t[:3, :3] *= rng.uniform(0.6, 1.2)
        t[:3, 3] = (i % 5 - 2.0, i // 5 - 1.5, 0.0)
        pc.set_transform(t)
        clouds.append(pc)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 6), (0, 0, 0))
    return clouds


def _batched() -> list[str]:
    """Names of the clouds the last frame drew batched."""
    batches = get_engine().frame_graph.point_batches.batches.values()
    return sorted(r.structure.name for b in batches for r in b.members)


def _both() -> tuple[np.ndarray, np.ndarray]:
    """(one draw per cloud, batched) screenshots of the scene."""
    point_batch.ENABLED = False
    single = ps.screenshot_to_buffer()
    point_batch.ENABLED = True
    batched = ps.screenshot_to_buffer()
    return single.astype(int), batched.astype(int)


def _assert_close(a: np.ndarray, b: np.ndarray, covered: int = 1000) -> None:
    """At most 1 apart per channel, but for a few silhouette pixels: the batch applies
    transforms on the CPU (float64, then float32), the per-cloud shader in float32."""
    shown = (a[..., 3] > 0).sum()
    assert shown > covered  # the clouds cover part of the image
    assert (np.abs(a - b).max(-1) > 1).sum() <= shown // 400


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
def test_batched_clouds_render_the_same_pixels(offscreen_128, batch_switch, projection):
    _clouds()
    ps.set_view_projection_mode(projection)
    single, batched = _both()
    assert len(_batched()) == N_CLOUDS
    _assert_close(single, batched)
    for mode in ("shadow_only", "tile_reflection"):  # the light and mirror passes draw it
        ps.set_ground_plane_mode(mode)
        single, batched = _both()
        _assert_close(single, batched)


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
def test_clouds_outside_the_view_are_not_drawn(offscreen_128, batch_switch, projection):
    _clouds()
    ps.set_view_projection_mode(projection)
    # Close to c8 at (1, -0.5): c7 and c9 beside it are cut by the image's edges, the
    # far ones lie wholly outside.
    ps.look_at((1.0, -0.5, 1.6), (1.0, -0.5, 0.0))
    single, batched = _both()
    _assert_close(single, batched)
    batch = next(iter(get_engine().frame_graph.point_batches.batches.values()))
    runs = batch._visible_runs_drawn
    drawn = {r.structure.name for r, first in zip(batch.members, batch._first, strict=True)
             if any(a <= first < a + n for a, n in runs)}
    assert {"c7", "c8", "c9"} <= drawn  # the one looked at, and those the edges cut
    assert not drawn & {"c0", "c5", "c15", "c19"}, drawn  # far to the sides
    assert sum(n for _, n in runs) < batch.points / 2


def test_untransformed_clouds_among_transformed_ones(offscreen_128, batch_switch):
    clouds = _clouds()
    for pc in clouds[::2]:  # the same places, from the points instead of a transform
        pc.update_point_positions(pc.points @ pc.get_transform()[:3, :3].T
                                  + pc.get_transform()[:3, 3])
        pc.set_transform(np.eye(4))
    single, batched = _both()
    assert len(_batched()) == N_CLOUDS
    _assert_close(single, batched)
    # Each cloud's bounding sphere (the untransformed ones from the extents their
    # structures keep) is the one around its world points' spheres.
    batch = next(iter(get_engine().frame_graph.point_batches.batches.values()))
    for r, sphere in zip(batch.members, batch._spheres, strict=True):
        pc = r.structure
        world = pc.points @ pc.get_transform()[:3, :3].T + pc.get_transform()[:3, 3]
        center = (world.min(0) + world.max(0)) / 2
        reach = np.linalg.norm(world - center, axis=1).max() + pc.get_radius()
        np.testing.assert_allclose(sphere, [*center, reach], rtol=1e-5, atol=1e-5)


def test_unchanged_frames_upload_nothing(offscreen_128, batch_switch):
    clouds = _clouds()
    ps.screenshot_to_buffer()
    batch = next(iter(get_engine().frame_graph.point_batches.batches.values()))
    before = dict(batch.stats)
    ps.screenshot_to_buffer()
    assert batch.stats == before
    clouds[3].set_color((1.0, 0.0, 0.0))
    ps.screenshot_to_buffer()
    assert batch.stats["record_uploads"] == before["record_uploads"] + 1
    assert batch.stats["geometry_uploads"] == before["geometry_uploads"]
    moved = clouds[3].get_transform()
    moved[:3, 3] += (0.3, -0.2, 0.5)
    clouds[3].set_transform(moved)  # world positions are the batch's: rewritten
    ps.screenshot_to_buffer()
    assert batch.stats["geometry_uploads"] == before["geometry_uploads"] + 1
    _assert_close(*_both())


def test_picking_a_batched_cloud_reports_cloud_and_point(offscreen_128, batch_switch):
    clouds = _clouds()
    ps.screenshot_to_buffer()
    assert len(_batched()) == N_CLOUDS
    for k in (0, 13):
        pc = clouds[k]
        i = int(np.argmax(pc.points[:, 2]))  # the nearest point: nothing covers it
        world = (pc.get_transform() @ np.append(pc.points[i], 1))[:3]
        r = ps.pick(screen_coords=world_to_pixel(world))
        assert r.is_hit and r.structure_name == f"c{k}", (k, r)
        assert r.structure_data["index"] == i


def test_cloud_with_a_quantity_leaves_the_batch(offscreen_128, batch_switch):
    clouds = _clouds()
    ps.screenshot_to_buffer()  # batched clouds skip their own sync: c5 was never synced
    clouds[5].add_scalar_quantity("s", np.linspace(0, 1, 40), enabled=True)
    batched = ps.screenshot_to_buffer().astype(int)
    assert "c5" not in _batched() and len(_batched()) == N_CLOUDS - 1
    point_batch.ENABLED = False
    single = ps.screenshot_to_buffer().astype(int)
    _assert_close(single, batched)


def test_removing_a_cloud_updates_the_batch(offscreen_128, batch_switch):
    _clouds()
    ps.screenshot_to_buffer()
    ps.remove_point_cloud("c7")
    single, batched = _both()
    assert "c7" not in _batched() and len(_batched()) == N_CLOUDS - 1
    _assert_close(single, batched)
    for i in range(N_CLOUDS - 1 - point_batch.MIN_CLOUDS + 1):
        ps.remove_point_cloud(f"c{i + 8}")
    ps.screenshot_to_buffer()
    assert _batched() == []  # fewer than MIN_CLOUDS: drawn one by one


def test_slice_plane_spares_the_cloud_that_ignores_it(offscreen_128, batch_switch):
    clouds = _clouds()
    plane = ps.add_slice_plane()
    plane.set_pose((0, 0, 0), (1, 0, 0))
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    clouds[0].set_ignore_slice_plane(plane, True)  # at x = -2, left of the plane
    single, batched = _both()
    _assert_close(single, batched, covered=200)
    w = batched.shape[1]
    left = (batched[:, : w // 2 - 4, 3] > 0).sum()
    clouds[0].set_ignore_slice_plane(plane, False)
    cut = ps.screenshot_to_buffer().astype(int)
    assert left > 50 and (cut[:, : w // 2 - 4, 3] > 0).sum() == 0
    assert len(_batched()) == N_CLOUDS
