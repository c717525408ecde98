"""Volume structures on real data: the tetrahedral bunny sliced, pyvista's hex beam."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import alpha_mask, save_on_failure

pytestmark = pytest.mark.render


def _bunny(data_dir):
    meshio = pytest.importorskip("meshio")
    m = meshio.read(data_dir / "bunny.mesh")
    mesh = ps.register_volume_mesh("bunny", m.points, tets=m.cells_dict["tetra"])
    mesh.add_scalar_quantity("height", m.points[:, 1], enabled=True)
    return mesh, m.points


@pytest.mark.parametrize("whole_cells", [True, False])
def test_bunny_sliced_through_the_middle(data_dir, artifacts_dir, offscreen_256, whole_cells):
    mesh, points = _bunny(data_dir)
    mesh.set_cull_whole_elements(whole_cells)
    ps.set_ground_plane_mode("none")
    ps.set_view_projection_mode("orthographic")
    full = alpha_mask(ps.screenshot_to_buffer())
    center = 0.5 * (points.min(axis=0) + points.max(axis=0))
    plane = ps.add_slice_plane("cut")
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    plane.set_pose(center, (1.0, 0.0, 0.0))  # keeps +x, cuts away x < center
    img = ps.screenshot_to_buffer()
    save_on_failure(img, artifacts_dir, f"volume_bunny_sliced_{whole_cells}")
    cut = alpha_mask(img)
    # The home view looks down -z with +x to the right: the left part is gone.
    cols = np.nonzero(full.any(axis=0))[0]
    mid = (cols[0] + cols[-1]) // 2
    left_full, left_cut = full[:, : mid - 8].sum(), cut[:, : mid - 8].sum()
    right_full, right_cut = full[:, mid + 8 :].sum(), cut[:, mid + 8 :].sum()
    assert left_cut < 0.05 * left_full
    assert right_cut > 0.95 * right_full
    # The cut face shows the scalar's colors, not only the surface's.
    assert len({tuple(p) for p in img[cut][:, :3][::50]}) > 20


def test_hexbeam_cells_render_as_hexes(offscreen_128):
    pv = pytest.importorskip("pyvista")
    from pyvista import examples

    grid = examples.load_hexbeam()
    vol = ps.register(grid, name="hexbeam")
    assert isinstance(vol, ps.VolumeMesh)
    assert set(vol.cell_types()) == {"hex"}
    assert vol.n_cells() == grid.n_cells
    # A box of 2 x 2 x 10 hexes has 2*(2*2) + 4*(2*10) = 88 boundary quads.
    assert vol.n_faces() == 88
    ps.set_ground_plane_mode("none")
    mask = alpha_mask(ps.screenshot_to_buffer())
    assert mask.sum() > 500
    del pv
