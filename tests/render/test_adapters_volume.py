"""pyvista volumes through sciscope.register, on the real renderer."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.colormaps import colormap_table

from .pixels import alpha_mask, ortho_radius_px, save_on_failure

pytestmark = pytest.mark.render

pv = pytest.importorskip("pyvista")


def _front_view() -> None:
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))


def _lut_u8(name: str, index: int) -> np.ndarray:
    return np.round(colormap_table(name)[index, :3] * 255)


def _voxel(lo: float = -1.0, hi: float = 1.0):
    pts = np.array([[x, y, z] for z in (lo, hi) for y in (lo, hi) for x in (lo, hi)], float)
    return pv.UnstructuredGrid(np.array([8, *range(8)]), np.array([11]), pts)


def test_image_data_cell_scalars_land_on_their_cells(offscreen_128):
    img = pv.ImageData(dimensions=(3, 3, 3), spacing=(1, 1, 1), origin=(-1, -1, -1))
    vals = np.full(8, 0.5)
    vals[0 + 2 * (0 + 2 * 1)] = 0.0  # cell (0, 0, 1): front layer, left bottom (x fastest)
    vals[1 + 2 * (1 + 2 * 1)] = 1.0  # cell (1, 1, 1): front layer, right top
    img.cell_data["c"] = vals
    img.set_active_scalars("c", preference="cell")
    vg = ps.register(img, "img", material="flat")
    assert vg.quantities["c"].is_enabled()
    vg.quantities["c"].set_vminmax((0.0, 1.0))
    _front_view()
    out = ps.screenshot_to_buffer()
    np.testing.assert_allclose(out[64 + 20, 64 - 20, :3], _lut_u8("viridis", 0), atol=1)
    np.testing.assert_allclose(out[64 - 20, 64 + 20, :3], _lut_u8("viridis", 255), atol=1)


def test_voxel_renders_as_a_full_square(offscreen_128, artifacts_dir):
    ps.register(_voxel(), "voxel")
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=True)
    mask = alpha_mask(img)
    half = ortho_radius_px(1.0, 2.0, 45.0, 128)
    area = float(mask.sum())
    ok = abs(area - (2 * half) ** 2) <= 4 * (2 * half + 1)
    if not ok:
        save_on_failure(img, artifacts_dir, "adapters_voxel_square")
    assert ok, (area, (2 * half) ** 2)


def test_multiblock_group_toggles_its_blocks(offscreen_128):
    blocks = pv.MultiBlock({"left": _voxel(-1.0, -0.2), "right": _voxel(0.2, 1.0)})
    group = ps.register(blocks, "pair")
    _front_view()
    shown = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    assert shown[88, 40] and shown[40, 88] and not shown[64, 64]  # image rows run down
    group.set_enabled(False)
    hidden = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    assert hidden.sum() == 0


def test_cli_view_reads_vtu_and_medit_files(tmp_path, offscreen_128):
    meshio = pytest.importorskip("meshio")
    from sciscope.cli import load_files, main

    _voxel().save(tmp_path / "cube.vtu")
    pts = np.array([[3, 0, 0], [4, 0, 0], [3, 1, 0], [3, 0, 1]], float)
    meshio.write(tmp_path / "tet.mesh", meshio.Mesh(pts, [("tetra", np.array([[0, 1, 2, 3]]))]))
    assert load_files([str(tmp_path / "cube.vtu"), str(tmp_path / "tet.mesh")]) == 2
    assert ps.get_volume_mesh("cube.vtu").cell_types() == ["hex"]
    assert ps.get_volume_mesh("tet.mesh").cell_types() == ["tet"]
    ps.remove_all_structures()
    out = tmp_path / "view.png"
    assert main(["view", str(tmp_path / "cube.vtu"), "--output", str(out),
                 "--size", "96x64"]) == 0
    from PIL import Image

    with Image.open(out) as im:
        img = np.asarray(im.convert("RGB"))
    assert img.shape == (64, 96, 3) and np.ptp(img.reshape(-1, 3), axis=0).max() > 30
