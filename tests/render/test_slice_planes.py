"""Slice planes on the GPU: every structure type is cut, ignore lists, picking, volumes."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene
from tests.grids import hex_grid

from .pixels import alpha_mask, save_on_failure

pytestmark = pytest.mark.render


def _sphere_points(n: int = 4000) -> np.ndarray:
    pts = np.random.default_rng(0).normal(size=(n, 3))
    return pts / np.linalg.norm(pts, axis=1)[:, None]


def _box():
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    f = np.array([[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4],
                  [1, 5, 7, 3]])
    return v, f


def _shot() -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=True)


def _setup():
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 5), (0, 0, 0))


def _cut_x(at: float = 0.0) -> ps.SlicePlane:
    p = ps.add_slice_plane()
    p.set_pose((at, 0, 0), (1, 0, 0))
    p.set_draw_plane(False)
    p.set_draw_widget(False)
    return p


def test_plane_through_a_point_sphere_hides_exactly_half(offscreen_128, artifacts_dir):
    _ = ps.register_point_cloud("p", _sphere_points())
    _setup()
    full = alpha_mask(_shot())
    _cut_x()
    img = _shot()
    mask = alpha_mask(img)
    w = mask.shape[1]
    if mask[:, : w // 2 - 1].any():
        save_on_failure(img, artifacts_dir, "slice_points")
    assert not mask[:, : w // 2 - 1].any()
    assert mask[:, w // 2 + 1:].sum() == pytest.approx(full[:, w // 2 + 1:].sum(), rel=0.03)


@pytest.mark.parametrize("kind", ["mesh", "curve", "vectors"])
def test_plane_cuts_every_structure_type(offscreen_128, kind):
    if kind == "mesh":
        ps.register_surface_mesh("m", *_box())
    elif kind == "curve":
        c = ps.register_curve_network("c", np.linspace([-1, 0, 0], [1, 0, 0], 9), "line")
        c.set_radius(0.05, relative=False)
    else:
        c = ps.register_point_cloud("c", np.linspace([-1, 0, 0], [1, 0, 0], 9))
        c.set_radius(0.001, relative=False)
        q = c.add_vector_quantity("v", np.tile([0, 0.5, 0], (9, 1)), enabled=True,
                                  vectortype="ambient")
        q.set_radius(0.05, relative=False)
    _setup()
    full = alpha_mask(_shot())
    w = full.shape[1]
    assert full[:, : w // 2 - 2].sum() > 20
    _cut_x()
    mask = alpha_mask(_shot())
    assert not mask[:, : w // 2 - 2].any()
    # Elements are culled whole by their center (curves, arrows) or cut per pixel (meshes).
    assert mask[:, w // 2 + 6:].sum() == pytest.approx(full[:, w // 2 + 6:].sum(), rel=0.05)


def test_structure_ignoring_the_plane_stays_whole(offscreen_128):
    m = ps.register_surface_mesh("m", *_box())
    _setup()
    full = alpha_mask(_shot())
    p = _cut_x()
    m.set_ignore_slice_plane(p, True)
    assert np.array_equal(alpha_mask(_shot()), full)
    m.set_ignore_slice_plane(p, False)
    assert alpha_mask(_shot()).sum() < 0.6 * full.sum()
    p.set_active(False)
    assert np.array_equal(alpha_mask(_shot()), full)


def test_eight_planes_at_once_leave_their_intersection(offscreen_128):
    ps.register_surface_mesh("m", *_box())
    _setup()
    # Eight planes all keeping the quadrant x > 0.2, y > 0.2 (the last four only repeat).
    normals = [(1, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0.2, 0)] * 2
    for n in normals:
        p = ps.add_slice_plane()
        p.set_pose((0.2, 0.2, 0), n)
        p.set_draw_plane(False)
        p.set_draw_widget(False)
    p.set_draw_widget(False)
    assert len(scene.slice_planes.active_planes()) == 8
    mask = alpha_mask(_shot())
    ys, xs = np.nonzero(mask)
    h, w = mask.shape
    assert xs.size > 0 and xs.min() > w // 2 and ys.max() < h // 2
    # One more plane, ignored: nothing changes; then the 8th plane moves to cut all.
    p9 = ps.add_slice_plane()
    p9.set_pose((0, 0, 0), (-1, 0, 0))
    p9.set_draw_widget(False)
    m = ps.get_surface_mesh("m")
    m.set_ignore_slice_plane(p9, True)
    assert np.array_equal(alpha_mask(_shot()), mask)
    m.set_ignore_slice_plane(p9, False)
    assert not alpha_mask(_shot()).any()


def _pixel_of(world) -> tuple[float, float]:
    cam = scene.camera
    clip = cam.projection(scene.length_scale) @ cam.view @ np.append(np.asarray(world, float), 1)
    ndc = clip[:2] / clip[3]
    return (ndc[0] + 1) / 2 * cam.width, (1 - ndc[1]) / 2 * cam.height


def test_picking_skips_cut_away_elements(offscreen_128):
    pc = ps.register_point_cloud("p", np.array([[-0.5, 0, 0], [0.5, 0, 0]]))
    pc.set_radius(0.2, relative=False)
    v, f = _box()
    ps.register_surface_mesh("back", v * [1, 1, 0.01] + [0, 0, -1], f)
    _setup()
    r = ps.pick(screen_coords=_pixel_of((-0.5, 0, 0.2)))
    assert r.structure_name == "p" and r.structure_data["index"] == 0
    _cut_x(-0.2)
    r = ps.pick(screen_coords=_pixel_of((-0.5, 0, 0.2)))
    # The point is culled and the mesh behind it is cut there too: nothing is hit.
    assert not r.is_hit
    r = ps.pick(screen_coords=_pixel_of((0.5, 0, 0.2)))
    assert r.structure_name == "p" and r.structure_data["index"] == 1
    r = ps.pick(screen_coords=_pixel_of((0.0, 0.6, -1)))
    assert r.structure_name == "back"


def _first_column(mask: np.ndarray) -> int:
    return int(np.nonzero(mask.any(axis=0))[0][0])


def test_volume_mesh_culls_whole_cells(offscreen_128):
    verts, hexes = hex_grid(4)
    vm = ps.register_volume_mesh("v", verts, hexes=hexes)
    ps.set_view_projection_mode("orthographic")
    _setup()
    full = alpha_mask(_shot())
    left, right = _first_column(full), int(np.nonzero(full.any(axis=0))[0][-1])
    px_per_unit = (right - left + 1) / 2.0
    _cut_x(0.1)
    whole = alpha_mask(_shot())
    # The cell column x in [0, 0.5] crosses the plane and is drawn whole: the edge is x = 0.
    assert _first_column(whole) == pytest.approx(left + 1.0 * px_per_unit, abs=1.5)
    vm.set_cull_whole_elements(False)
    cut = alpha_mask(_shot())
    assert _first_column(cut) == pytest.approx(left + 1.1 * px_per_unit, abs=1.5)
    # Picking a cell of the revealed face: the crossing column's cells (x in [0, 0.5]).
    vm.set_cull_whole_elements(True)
    _shot()
    x = int(left + 1.25 * px_per_unit)
    r = ps.pick(screen_coords=(x, 64 + 5))
    assert r.is_hit and r.structure_name == "v"
    assert r.structure_data["element_type"] in ("cell", "vertex")
    if r.structure_data["element_type"] == "cell":
        cell = r.structure_data["index"]
        assert 0.0 <= verts[hexes[cell]][:, 0].min() < 0.1


def test_drawn_plane_is_a_translucent_grid(offscreen_128):
    ps.register_point_cloud("p", np.array([[0, 0, -1.0], [0, 0, 1.0]]))
    _setup()
    p = ps.add_slice_plane()
    p.set_pose((0, 0, 0), (0, 0, 1))
    p.set_color((1.0, 0.0, 0.0))
    img = _shot()
    a = img[..., 3]
    assert 100 < int(np.median(a)) < 160  # the plane covers the view at alpha about 0.5
    px = img[10, 10]
    assert px[0] > 200 and px[1] < 120
    p.set_draw_plane(False)
    p.set_draw_widget(False)
    assert alpha_mask(_shot(), 10).sum() < 0.2 * a.size


def test_volume_mesh_inspect_colors_the_cut_by_the_quantity(offscreen_128, artifacts_dir):
    """Per-pixel mode draws the cut through the cells, colored like the exterior would be."""
    verts, hexes = hex_grid(4)
    vm = ps.register_volume_mesh("v", verts, hexes=hexes)
    vm.add_scalar_quantity("y", verts[:, 1], enabled=True, cmap="viridis")
    vm.set_cull_whole_elements(False)
    ps.set_view_projection_mode("orthographic")
    ps.set_ground_plane_mode("none")
    ps.look_at((5, 0, 0), (0, 0, 0))
    outside = _shot()  # the exterior face x = +1, the y gradient
    p = ps.add_slice_plane()
    p.set_pose((0.1, 0, 0), (-1, 0, 0))
    p.set_draw_plane(False)
    p.set_draw_widget(False)
    cut = _shot()  # the slice polygons at x = 0.1: the same gradient, not a hollow shell
    inner = alpha_mask(outside)
    ys, xs = np.nonzero(inner)
    box = (slice(ys.min() + 3, ys.max() - 2), slice(xs.min() + 3, xs.max() - 2))
    diff = np.abs(cut[box][..., :3].astype(int) - outside[box][..., :3].astype(int))
    if diff.max() > 12:
        save_on_failure(np.concatenate([outside, cut], 1), artifacts_dir, "slice_inspect")
    assert alpha_mask(cut)[box].all()
    assert diff.max() <= 12
    col = cut[box][:, cut[box].shape[1] // 2, :3].astype(int)
    assert np.abs(col[0] - col[-1]).sum() > 100  # a gradient, not one interior color


def test_set_volume_mesh_to_inspect_draws_the_cut_and_stops(offscreen_128):
    """polyscope's inspect: the plane stops drawing itself and the mesh is cut through its
    cells (as cull_whole_elements off draws it); "" gives the mesh its culling back."""
    verts, hexes = hex_grid(4)
    vm = ps.register_volume_mesh("v", verts, hexes=hexes)
    vm.add_scalar_quantity("y", verts[:, 1], enabled=True)
    ps.set_view_projection_mode("orthographic")
    _setup()
    p = _cut_x(0.1)
    p.set_draw_widget(False)
    p.set_draw_plane(False)
    whole = _shot()
    vm.set_cull_whole_elements(False)
    cut = _shot()
    vm.set_cull_whole_elements(True)
    p.set_draw_plane(True)
    assert not np.array_equal(whole, cut)

    p.set_volume_mesh_to_inspect("v")
    assert p.get_volume_mesh_to_inspect() == "v"
    assert p.get_draw_plane() is False and vm.get_cull_whole_elements() is False
    assert np.array_equal(_shot(), cut)
    with pytest.raises(ValueError, match="'mesh_name'"):
        p.set_volume_mesh_to_inspect("no such mesh")
    with pytest.raises(TypeError, match="'mesh_name'"):
        p.set_volume_mesh_to_inspect(None)
    assert p.get_volume_mesh_to_inspect() == "v" and vm.get_cull_whole_elements() is False
    p.set_volume_mesh_to_inspect("")
    assert p.get_volume_mesh_to_inspect() == "" and vm.get_cull_whole_elements() is True
    assert np.array_equal(_shot(), whole)
    p.set_volume_mesh_to_inspect("v")
    ps.remove_volume_mesh("v")
    assert p.get_volume_mesh_to_inspect() == ""
    p.set_enabled(False)
    assert p.get_active() is False and p.get_enabled() is False
