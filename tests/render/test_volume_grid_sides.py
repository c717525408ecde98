"""Volume grids draw only the boundary sides facing the camera, with the same pixels."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine
from sciscope.render.volume_grid import VolumeGridRenderer

pytestmark = pytest.mark.render

VIEWS = {
    "corner": ((3.0, 2.5, 3.5), "perspective"),
    "face_on": ((0.1, 0.2, 4.0), "perspective"),  # inside the x and y slabs
    "below": ((-2.5, -3.0, 1.0), "perspective"),
    "ortho": ((2.0, -3.0, 2.5), "orthographic"),
}


def _grid(rotated: bool) -> ps.VolumeGrid:
    ps.set_ground_plane_mode("none")
    grid = ps.register_volume_grid("g", (9, 7, 5), (-1.0, -0.8, -0.6), (1.0, 0.8, 0.6))
    x, y, z = np.meshgrid(*(np.linspace(0, 1, n) for n in (9, 7, 5)), indexing="ij")
    grid.add_scalar_quantity("s", x + 2 * y + 3 * z, defined_on="nodes", enabled=True)
    if rotated:
        c, s = np.cos(0.6), np.sin(0.6)
        grid.set_transform(np.array([[c, 0, s, 0.2], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]]))
    return grid


@pytest.mark.parametrize("rotated", [False, True])
@pytest.mark.parametrize("view", sorted(VIEWS))
def test_culled_sides_leave_the_picture_unchanged(offscreen_128, monkeypatch, view, rotated):
    grid = _grid(rotated)
    eye, projection = VIEWS[view]
    ps.set_view_projection_mode(projection)
    ps.look_at(eye, (0.0, 0.0, 0.0))
    culled = ps.screenshot_to_buffer()
    renderer = next(r for r in get_engine().frame_graph.renderers.values()
                    if r.structure is grid)
    drawn = sum(n for _, n in renderer._quad_ranges("opaque", _frame()))
    assert renderer.n_quads() == 6  # one quad a side
    assert 0 < drawn <= 3  # an eye outside a box sees at most one side per axis
    monkeypatch.setattr(VolumeGridRenderer, "_quad_ranges",
                        lambda self, kind, frame: [(0, self.n_quads())])
    everything = ps.screenshot_to_buffer()
    # At most a silhouette pixel or two, where a side seen edge-on from behind grazed it.
    differing = np.abs(everything.astype(int) - culled).max(-1) > 0
    assert differing.sum() <= 3


def test_transparent_sliced_and_inside_views_draw_every_side(offscreen_128):
    grid = _grid(False)
    ps.look_at((3.0, 2.5, 3.5), (0.0, 0.0, 0.0))
    ps.screenshot_to_buffer()
    renderer = next(r for r in get_engine().frame_graph.renderers.values()
                    if r.structure is grid)
    full = [(0, renderer.n_quads())]
    assert renderer._quad_ranges("transparent", _frame()) == full
    ps.look_at((0.1, 0.1, 0.1), (1.0, 0.0, 0.0))  # the eye inside the grid's box
    assert renderer._quad_ranges("opaque", _frame()) == full
    ps.look_at((3.0, 2.5, 3.5), (0.0, 0.0, 0.0))
    plane = ps.add_scene_slice_plane()
    plane.set_pose((0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    assert renderer._quad_ranges("opaque", _frame()) == full


def _frame():
    from sciscope.core.scene import scene
    from sciscope.render.frame import FrameContext

    fg = get_engine().frame_graph
    return FrameContext(fg.device, fg.shared, scene, fg.camera_bind_group,
                        scene.length_scale, 128, 128)


def test_each_cell_of_a_side_picks_as_itself(offscreen_128):
    """Head on, the front side (z+) is one quad: the pick at each cell's center on the
    screen names that cell, its (i, j) from the position and k the last layer."""
    ps.set_ground_plane_mode("none")
    dims = (9, 7, 5)  # nodes: 8 x 6 x 4 cells
    ps.register_volume_grid("g", dims, (-1.0, -0.75, -0.5), (1.0, 0.75, 0.5))
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    img = ps.screenshot_to_buffer(transparent_bg=True)
    cols = np.nonzero(img[..., 3].any(axis=0))[0]
    rows = np.nonzero(img[..., 3].any(axis=1))[0]
    cell_px = (cols[-1] - cols[0] + 1) / 8
    for i in range(8):
        for j in range(6):
            x = cols[0] + (i + 0.5) * cell_px
            y = rows[-1] + 1 - (j + 0.5) * cell_px  # screen y grows downwards
            hit = ps.pick(screen_coords=(x, y))
            assert hit.is_hit
            assert hit.structure_data["cell_index"] == (i, j, 3), (i, j)
