"""GPU picking: the pick pass returns the structure, element and world point under a pixel."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene

pytestmark = pytest.mark.render


def _pixel_of(world) -> tuple[float, float]:
    """Screen coordinates (x, y from the top left) of a world point, center of its pixel."""
    cam = scene.camera
    clip = cam.projection(scene.length_scale) @ cam.view @ np.append(np.asarray(world, float), 1)
    ndc = clip[:2] / clip[3]
    return (ndc[0] + 1) / 2 * cam.width, (1 - ndc[1]) / 2 * cam.height


def _setup(eye=(0, 0, 3)):
    ps.set_ground_plane_mode("none")
    ps.look_at(eye, (0, 0, 0))


def _points(name: str, pts, radius: float = 0.2) -> ps.PointCloud:
    pc = ps.register_point_cloud(name, np.asarray(pts, float))
    pc.set_radius(radius, relative=False)
    return pc


def test_center_of_a_sphere_picks_its_point_on_the_surface(offscreen_128):
    center = np.array([0.1, -0.05, 0.0])
    _points("p", [center], radius=0.4)
    _setup()
    r = ps.pick(screen_coords=_pixel_of(center))
    assert r.is_hit and r.structure_name == "p" and r.structure_type == "Point Cloud"
    assert r.structure_data["index"] == 0 and r.local_index == 0
    assert np.linalg.norm(r.position - center) == pytest.approx(0.4, abs=5e-3)
    assert r.position[2] > center[2]  # the front of the sphere, facing the camera
    assert r.depth == pytest.approx(np.linalg.norm(r.position - (0, 0, 3)), rel=1e-6)


def test_two_points_each_by_its_pixel(offscreen_128):
    pts = [(-0.6, 0.0, 0.0), (0.6, 0.2, 0.0)]
    _points("two", pts)
    _setup()
    for i, p in enumerate(pts):
        assert ps.pick(screen_coords=_pixel_of(p)).structure_data["index"] == i


def test_background_is_no_hit(offscreen_128):
    _points("p", [(0, 0, 0)])
    _setup()
    r = ps.pick(screen_coords=(2, 2))
    assert not r.is_hit and r.structure_name == "" and np.all(np.isinf(r.position))
    assert not ps.pick(screen_coords=(-5, 400)).is_hit
    assert np.all(np.isinf(ps.screen_coords_to_world_position((2, 2))))


def test_large_cloud_picks_indices_far_above_4096(offscreen_128):
    n = 200_000
    rng = np.random.default_rng(0)
    pts = rng.uniform(1000.0, 2000.0, (n, 3))  # all far outside the view
    targets = {150_123: (0.0, 0.0, 0.0), n - 1: (0.7, -0.4, 0.0)}
    for index, p in targets.items():
        pts[index] = p
    _points("big", pts, radius=0.15)
    ps.set_length_scale(1.0)  # near/far clip planes for the view, not the far-off points
    _setup()
    for index, p in targets.items():
        r = ps.pick(screen_coords=_pixel_of(p))
        assert r.structure_data["index"] == index
        assert np.linalg.norm(r.position - p) == pytest.approx(0.15, abs=5e-3)


def _mesh():
    # Face 0: a quad (two drawing triangles), face 1: a triangle beside it.
    verts = np.array([(-1, -1, 0), (0, -1, 0), (0, 1, 0), (-1, 1, 0), (1, 0, 0)], float)
    faces = [[0, 1, 2, 3], [1, 4, 2]]
    return ps.register_surface_mesh("m", verts, faces), verts


def test_mesh_face_pick_returns_face_and_barycentrics(offscreen_128):
    _, verts = _mesh()
    _setup(eye=(0, 0, 4))
    for face, center in ((0, verts[[0, 1, 2, 3]].mean(0)), (1, verts[[1, 4, 2]].mean(0))):
        r = ps.pick(screen_coords=_pixel_of(center + (0.02, 0.03, 0)))
        assert r.structure_type == "Surface Mesh"
        assert r.structure_data["element_type"] == "face"
        assert r.structure_data["index"] == face
        bary = r.structure_data["bary_coords"]
        assert bary.sum() == pytest.approx(1.0) and np.all(bary >= 0)
        assert r.position == pytest.approx(center + (0.02, 0.03, 0), abs=0.02)


def test_mesh_click_near_a_vertex_or_edge_selects_it(offscreen_128):
    mesh, verts = _mesh()
    _setup(eye=(0, 0, 4))
    near_vertex = verts[4] + (-0.08, 0.0, 0.0)
    r = ps.pick(screen_coords=_pixel_of(near_vertex))
    assert r.structure_data["element_type"] == "vertex"
    assert r.structure_data["index"] == 4 and r.local_index == 4
    # Midway up the quad's left side (vertices 3-0): that edge, not the face.
    r = ps.pick(screen_coords=_pixel_of((-0.97, 0.0, 0.0)))
    assert r.structure_data["element_type"] == "edge"
    assert set(mesh.edges[r.structure_data["index"]]) == {0, 3}
    # The quad's diagonal is no edge: its midpoint picks the face.
    r = ps.pick(screen_coords=_pixel_of((-0.5, 0.0, 0.0)))
    assert r.structure_data == {**r.structure_data, "element_type": "face", "index": 0}


def test_curve_edge_pick_gives_t_toward_second_node(offscreen_128):
    cn = ps.register_curve_network("c", np.array([(-1, 0, 0), (1, 0, 0)], float),
                                   np.array([[0, 1]]))
    cn.set_radius(0.08, relative=False)
    _setup(eye=(0, 0, 4))
    ts = []
    for x in (-0.6, 0.0, 0.6):
        r = ps.pick(screen_coords=_pixel_of((x, 0, 0)))
        assert r.structure_type == "Curve Network"
        assert r.structure_data["element_type"] == "edge" and r.structure_data["index"] == 0
        assert r.local_index == 2 + 0
        assert np.linalg.norm(r.position[1:]) == pytest.approx(0.08, abs=5e-3)  # tube surface
        ts.append(r.structure_data["t"])
    assert 0.0 <= ts[0] < ts[1] < ts[2] <= 1.0
    assert ts == pytest.approx([0.2, 0.5, 0.8], abs=0.03)
    r = ps.pick(screen_coords=_pixel_of((1.05, 0.0, 0.0)))  # the joint sphere, past the tube
    assert r.structure_data == {"element_type": "node", "index": 1}


def test_transformed_structure_reports_world_position(offscreen_128):
    pc = _points("p", [(0, 0, 0)], radius=0.3)
    shift = np.array([0.5, 0.25, -0.5])
    pc.translate(shift)
    _setup()
    r = ps.pick(screen_coords=_pixel_of(shift))
    assert r.is_hit and r.structure_data["index"] == 0
    assert np.linalg.norm(r.position - shift) == pytest.approx(0.3, abs=5e-3)
    assert ps.screen_coords_to_world_position(_pixel_of(shift)) == pytest.approx(r.position)


def test_disabled_structure_is_not_picked(offscreen_128):
    _points("back", [(0, 0, -1)], radius=0.3)
    front = _points("front", [(0, 0, 0)], radius=0.3)
    _setup()
    assert ps.pick(screen_coords=(64, 64)).structure_name == "front"
    front.set_enabled(False)
    assert ps.pick(screen_coords=(64, 64)).structure_name == "back"
    ps.get_point_cloud("back").set_enabled(False)
    assert not ps.pick(screen_coords=(64, 64)).is_hit


def test_pick_checks_its_arguments(offscreen_128):
    with pytest.raises(ValueError):
        ps.pick()
    with pytest.raises(ValueError):
        ps.pick(screen_coords=(1, 2), buffer_coords=(1, 2))
    with pytest.raises(ValueError):
        ps.pick(screen_coords=(1, 2, 3))
    with pytest.raises(ValueError):
        ps.pick(screen_coords=(np.nan, 2))


def test_quad_points_and_line_curves_are_picked(offscreen_128):
    pc = _points("q", [(-0.5, 0, 0)], radius=0.2)
    pc.set_point_render_mode("quad")
    cn = ps.register_curve_network("l", np.array([(0.2, -0.5, 0), (0.2, 0.5, 0)], float),
                                   np.array([[0, 1]]))
    cn.set_render_mode("line")
    _setup()
    assert ps.pick(screen_coords=_pixel_of((-0.5, 0, 0))).structure_name == "q"
    r = ps.pick(screen_coords=_pixel_of((0.2, 0.25, 0)))
    assert r.structure_name == "l" and r.structure_data["element_type"] == "edge"
    assert r.structure_data["t"] == pytest.approx(0.75, abs=0.03)


def test_four_million_points_pick_point_three_million(offscreen_128):
    """A 2000 x 2000 grid (x fastest); zoomed onto #3,000,000 at x = 0, y = 1500."""
    n_side = 2000
    i, j = np.meshgrid(np.arange(n_side, dtype=np.float32), np.arange(n_side, dtype=np.float32))
    pts = np.stack([i.ravel(), j.ravel(), np.zeros(n_side * n_side, np.float32)], axis=1)
    assert pts.shape[0] == 4_000_000
    target = pts[3_000_000]
    assert tuple(target) == (0.0, 1500.0, 0.0)
    _points("grid", pts, radius=0.3)
    ps.set_length_scale(10.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at(target + [0.0, 0.0, 5.0], target)
    for offset, index in [((0, 0), 3_000_000), ((1, 0), 3_000_001), ((0, 1), 3_002_000)]:
        p = target + [offset[0], offset[1], 0.0]
        r = ps.pick(screen_coords=_pixel_of(p))
        assert r.is_hit and r.structure_name == "grid"
        assert r.structure_data["index"] == index


def test_pick_answers_polyscopes_buffer_inds_and_result_fields(offscreen_128):
    """pick(buffer_inds=...) picks the same as screen_coords; the result carries
    polyscope's structure_type_name, quantity_name, screen_coords and buffer_inds."""
    _points("p", [[0.0, 0.0, 0.0]], radius=0.4)
    _setup()
    x, y = _pixel_of((0.0, 0.0, 0.0))
    by_screen = ps.pick(screen_coords=(x, y))
    by_inds = ps.pick(buffer_inds=(int(x), int(y)))
    assert by_inds.is_hit and by_inds.structure_type_name == "Point Cloud"
    assert by_inds.structure_name == by_screen.structure_name == "p"
    np.testing.assert_allclose(by_inds.position, by_screen.position)
    assert by_screen.screen_coords == pytest.approx((x, y))
    assert by_screen.buffer_inds == (int(x), int(y)) and by_inds.quantity_name == ""
    miss = ps.pick(buffer_inds=np.array([0, 0]))
    assert not miss.is_hit and miss.structure_type_name == "" and miss.buffer_inds == (0, 0)
    with pytest.raises(ValueError, match="'buffer_inds'"):
        ps.pick(buffer_inds=(1.5, 2.0))
    with pytest.raises(ValueError, match="exactly one"):
        ps.pick(screen_coords=(1.0, 2.0), buffer_inds=(1, 2))
