"""Big meshes drawn from a list of the triangles that may cover a pixel center: the same
picture as the whole mesh, with far fewer triangles."""

from __future__ import annotations

from concurrent.futures import Future

import numpy as np
import pytest
import trimesh

import sciscope as ps
from sciscope.render import surface_mesh, triangle_cull
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render


@pytest.fixture(autouse=True)
def cull_small_meshes(monkeypatch):
    """The test meshes are small next to the threshold: cull them as big ones are. Every
    kept triangle is listed (test_mesh_pixels.py tests the splatted ones)."""
    monkeypatch.setattr(triangle_cull, "SPLAT_PIXELS", False)
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 0)
    monkeypatch.setattr(triangle_cull, "CULL_STILL_MIN_TRIANGLES", 0)
    monkeypatch.setattr(surface_mesh, "CULL_MIN_TRIANGLES", 0)  # hidden-side analysis too


def _height_field(side: int = 160):
    """A wavy ``side`` x ``side`` grid: 2 (side - 1)^2 triangles, most of them smaller
    than a pixel at 128x128."""
    t = np.linspace(-1.0, 1.0, side)
    x, y = np.meshgrid(t, t)
    z = 0.15 * np.sin(5.0 * x) * np.cos(4.0 * y)
    verts = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    ids = np.arange(side * side).reshape(side, side)
    a, b, c, d = ids[:-1, :-1], ids[:-1, 1:], ids[1:, :-1], ids[1:, 1:]
    faces = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3),
                            np.stack([a, d, c], -1).reshape(-1, 3)])
    return verts, faces


def _renderer(mesh):
    return next(r for r in get_engine().frame_graph.renderers.values() if r.structure is mesh)


def _whole_draw(monkeypatch):
    """The same frame drawn from every triangle."""
    with monkeypatch.context() as m:
        m.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 10**12)
        m.setattr(triangle_cull, "CULL_STILL_MIN_TRIANGLES", 10**12)
        return ps.screenshot_to_buffer()


def _assert_culled_picture(mesh, monkeypatch, most_culled: bool = True):
    r = _renderer(mesh)
    draws = r.stats["culled_list_draws"]
    img = ps.screenshot_to_buffer()
    assert r.stats["culled_list_draws"] == draws + 1
    kept = r._triangle_cull.kept_triangles()
    assert 0 < kept < mesh.n_faces()
    if most_culled:
        assert kept < 0.5 * mesh.n_faces(), kept
    ref = _whole_draw(monkeypatch)
    assert (ref[..., 3] > 0).sum() > 2000  # the mesh is in view
    np.testing.assert_array_equal(img, ref)
    return kept


@pytest.mark.parametrize("view", ["whole", "straddling", "from_within", "orthographic",
                                  "transformed"])
def test_culled_height_field_is_the_whole_picture(offscreen_128, monkeypatch, view):
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    most = True
    if view == "whole":
        ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    elif view == "straddling":  # the grid runs off every side of the view
        ps.look_at((0.2, -0.9, 0.9), (0, 0, 0))
        most = False
    elif view == "from_within":  # grazing, with vertices behind the eye
        ps.look_at((0.0, 0.0, 0.3), (0.5, 0.5, 0.0))
        most = False
    elif view == "orthographic":
        ps.set_view_projection_mode("orthographic")
        ps.look_at((0.0, -2.0, 2.0), (0, 0, 0))
    else:
        mesh.set_transform(np.array([[0.0, -1.5, 0.0, 0.3], [1.5, 0.0, 0.0, 0.0],
                                     [0.0, 0.0, 1.5, 0.0], [0.0, 0.0, 0.0, 1.0]]))
        ps.look_at((0.0, -3.0, 3.0), (0.3, 0, 0))
    ps.screenshot_to_buffer()
    _assert_culled_picture(mesh, monkeypatch, most)


def test_rows_of_workgroups_cover_every_triangle(offscreen_128, monkeypatch):
    """Meshes past one row of workgroups (8.4M triangles) dispatch several rows."""
    monkeypatch.setattr(triangle_cull, "MAX_GROUPS", 7)
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    _assert_culled_picture(mesh, monkeypatch)


def test_supersampled_frame_culls_at_the_target_size(offscreen_128, monkeypatch):
    verts, faces = _height_field(220)
    mesh = ps.register_surface_mesh("field", verts, faces)
    ps.set_SSAA_factor(2)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    kept = _assert_culled_picture(mesh, monkeypatch, most_culled=False)
    ps.set_SSAA_factor(1)
    assert _assert_culled_picture(mesh, monkeypatch) < kept  # more pixel centers at 2x


def test_the_list_is_culled_again_only_when_its_inputs_change(offscreen_128, monkeypatch):
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    cull = _renderer(mesh)._triangle_cull
    runs = cull.runs
    ps.screenshot_to_buffer()
    mesh.add_scalar_quantity("x", verts[:, 0], enabled=True)  # colors only
    ps.screenshot_to_buffer()
    assert cull.runs == runs
    ps.look_at((0.5, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    assert cull.runs == runs + 1
    moved = verts + [0.0, 0.0, 0.4]
    mesh.update_vertex_positions(moved)
    _assert_culled_picture(mesh, monkeypatch)
    assert cull.runs == runs + 2


def test_a_view_that_holds_still_tests_each_center_of_small_boxes(offscreen_128, monkeypatch):
    """A new view keeps every triangle whose box holds several pixel centers; once the view
    holds, a mesh culled only for such views has boxes of two or four centers tested each:
    fewer triangles, the same picture. A mesh culled for every view keeps its quick list."""
    verts, faces = _height_field(100)
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()  # culled for this new view
    cull = _renderer(mesh)._triangle_cull
    quick, runs = cull.kept_triangles(), cull.runs
    _assert_culled_picture(mesh, monkeypatch)  # the view holds: the same list
    assert (cull.runs, cull.kept_triangles()) == (runs, quick)
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 10**9)  # culled once still
    ps.look_at((0.4, -2.2, 2.3), (0, 0, 0))
    ps.screenshot_to_buffer()  # a new view: drawn whole
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()  # the first view again, from its quick list
    assert cull.runs == runs
    kept = _assert_culled_picture(mesh, monkeypatch)  # held: culled again
    assert cull.runs == runs + 1
    assert kept < 0.95 * quick, (kept, quick)


def test_closed_mesh_list_leaves_out_the_far_side(offscreen_128, monkeypatch):
    """A sphere whose far side the draw culls: a new view is culled at once, to a list
    without the far side, and again with every center of small boxes tested once the view
    holds; a sphere under CULL_MIN_TRIANGLES waits for a still view."""
    m = trimesh.creation.icosphere(subdivisions=6)
    mesh = ps.register_surface_mesh("sphere", np.asarray(m.vertices), np.asarray(m.faces))
    ps.look_at((0.5, 0.8, 4.0), (0, 0, 0))
    for _ in range(2):  # the hidden-side analysis comes with the second frame
        ps.screenshot_to_buffer()
    r = _renderer(mesh)
    assert r.stats["hidden_side_culls"] > 0
    ps.look_at((0.6, 0.8, 4.0), (0, 0, 0))
    kept = _assert_culled_picture(mesh, monkeypatch)  # a new view: culled
    assert kept < 0.25 * mesh.n_faces()  # the far half went too
    runs = r._triangle_cull.runs
    still = _assert_culled_picture(mesh, monkeypatch)  # the view holds: a longer test
    assert r._triangle_cull.runs == runs + 1 and still <= kept
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", mesh.n_faces() + 1)
    ps.look_at((0.7, 0.8, 4.0), (0, 0, 0))
    draws = r.stats["culled_list_draws"]
    ps.screenshot_to_buffer()  # a new view of a smaller mesh: drawn whole
    assert r.stats["culled_list_draws"] == draws
    _assert_culled_picture(mesh, monkeypatch)  # the same view again: culled


def test_a_smaller_mesh_is_culled_once_its_view_holds_still(offscreen_128, monkeypatch):
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 10**9)
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    r = _renderer(mesh)
    ps.look_at((0.5, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()  # a new view: drawn whole
    assert r.stats["culled_list_draws"] == 0
    _assert_culled_picture(mesh, monkeypatch)  # the same view again: culled
    monkeypatch.setattr(triangle_cull, "CULL_STILL_MIN_TRIANGLES", mesh.n_faces() + 1)
    ps.screenshot_to_buffer()
    assert r.stats["culled_list_draws"] == 1  # too small now: drawn whole


def test_without_waiting_frames_draw_whole_until_the_cull_pipelines_are_built(
        offscreen_128, monkeypatch):
    """As on a GPU: a frame does not wait for the cull's pipelines; it draws the whole mesh
    while a worker builds them (held here until the test lets them go), and the frame
    after they are in draws the list, with the same picture."""
    monkeypatch.setattr(triangle_cull, "WAIT_FOR_PIPELINES", False)
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 10**9)  # culled when still
    shared = get_engine().frame_graph.shared
    held = {}  # key -> (Future handed out, the build it stands for)
    real = type(shared).pipeline

    asked = []

    def pipeline(self, key, build, soon=False):
        asked.append(str(key[0]))
        if key[0] != "triangle_cull.wgsl":
            return real(self, key, build, soon)
        if not soon:  # a waiting caller: the frames must never be one
            raise AssertionError("a frame waited for a cull pipeline")
        future = held.setdefault(key, (Future(), build))[0]
        return future.result() if future.done() else future

    monkeypatch.setattr(type(shared), "pipeline", pipeline)
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    whole = ps.screenshot_to_buffer()  # a new view: no list, its pipelines started
    r = _renderer(mesh)
    assert held and r.stats["culled_list_draws"] == 0
    # ... after the mesh's own draw pipeline: that one is needed now, they are for later
    first_cull = asked.index("triangle_cull.wgsl")
    assert any(k.startswith("surface_mesh") for k in asked[:first_cull]), asked
    still = ps.screenshot_to_buffer()  # the view held, the pipelines not built yet
    assert r.stats["culled_list_draws"] == 0 and r._triangle_cull.runs == 0
    np.testing.assert_array_equal(still, whole)
    for future, build in held.values():
        future.set_result(build())
    culled = ps.screenshot_to_buffer()
    assert r.stats["culled_list_draws"] == 1 and r._triangle_cull.runs == 1
    np.testing.assert_array_equal(culled, whole)


def test_ground_reflection_and_picking_use_the_whole_mesh(offscreen_128, monkeypatch):
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts[:, [0, 2, 1]] + [0, 0.6, 0], faces)
    ps.set_ground_plane_mode("tile_reflection")
    ps.look_at((0.3, 1.4, 3.0), (0, 0.3, 0))
    ps.screenshot_to_buffer()
    _assert_culled_picture(mesh, monkeypatch, most_culled=False)
    hit = ps.pick(screen_coords=(64, 64))
    assert hit.is_hit and hit.structure_name == "field"


@pytest.mark.parametrize("what", ["wireframe", "face_scalar", "corner_colors"])
def test_draws_per_corner_cull_by_corner_ids(offscreen_128, monkeypatch, what):
    """Draws that need each fragment's triangle (wireframe, face and corner values) pull
    their vertices per corner: their list holds corner ids, with the same picture."""
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    if what == "wireframe":
        mesh.set_edge_width(1.0)
        mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    elif what == "face_scalar":
        mesh.add_scalar_quantity("f", np.arange(len(faces)) % 7, defined_on="faces",
                                 enabled=True)
    else:
        rgb = np.random.default_rng(3).random((3 * len(faces), 3))
        mesh.add_color_quantity("c", rgb, defined_on="corners", enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    r = _renderer(mesh)
    indexed = r.stats["indexed_draws"]
    _assert_culled_picture(mesh, monkeypatch)
    assert r.stats["indexed_draws"] == indexed  # drawn per corner


def test_a_slice_plane_leaves_out_the_triangles_it_cuts_whole(offscreen_128, monkeypatch):
    """The cull drops the triangles whose three vertices a slice plane cuts and lists the
    ones it may cut, for the draw's fragments to test: the whole sliced draw's picture
    from far fewer triangles; a moved plane culls again, one cutting everything keeps
    nothing, one the mesh ignores keeps the list of no plane."""
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    cull = _renderer(mesh)._triangle_cull
    unsliced = cull.kept_triangles()
    plane = ps.add_scene_slice_plane()
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    plane.set_pose((0.3, 0.0, 0.0), (1.0, 0.2, 0.0))  # keeps a third of the grid
    ps.screenshot_to_buffer()
    kept = _assert_culled_picture(mesh, monkeypatch, most_culled=False)
    assert kept < 0.5 * unsliced, (kept, unsliced)
    runs = cull.runs
    plane.set_pose((5.0, 0.0, 0.0), (1.0, 0.0, 0.0))  # cuts all of it
    img = ps.screenshot_to_buffer()
    assert cull.runs == runs + 1 and cull.kept_triangles() == 0
    ref = _whole_draw(monkeypatch)
    np.testing.assert_array_equal(img, ref)
    mesh.set_ignore_slice_plane(plane, True)
    ps.screenshot_to_buffer()
    assert _assert_culled_picture(mesh, monkeypatch, most_culled=False) == unsliced



def test_a_transformed_mesh_is_culled_by_its_planes_in_world_space(offscreen_128,
                                                                    monkeypatch):
    """The planes reach the cull in the mesh's model space (rotated, scaled, moved), their
    distances still the world's: the whole sliced draw's picture, from fewer triangles."""
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    mesh.set_transform(np.array([[0.0, -1.5, 0.0, 0.3], [1.5, 0.0, 0.0, 0.0],
                                 [0.0, 0.0, 1.5, 0.0], [0.0, 0.0, 0.0, 1.0]]))
    ps.look_at((0.0, -3.0, 3.0), (0.3, 0, 0))
    ps.screenshot_to_buffer()
    unsliced = _renderer(mesh)._triangle_cull.kept_triangles()
    plane = ps.add_scene_slice_plane()
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    plane.set_pose((0.6, 0.2, 0.0), (1.0, 0.5, 0.0))
    ps.screenshot_to_buffer()
    kept = _assert_culled_picture(mesh, monkeypatch, most_culled=False)
    assert kept < 0.6 * unsliced, (kept, unsliced)


def test_planes_a_mesh_ignores_leave_its_triangles_to_the_others(offscreen_128, monkeypatch):
    """Of two planes, the one the mesh ignores culls none of its triangles; the other culls
    as it alone would: the whole sliced draw's picture."""
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    planes = [ps.add_scene_slice_plane() for _ in range(2)]
    for plane in planes:
        plane.set_draw_plane(False)
        plane.set_draw_widget(False)
    planes[0].set_pose((0.3, 0.0, 0.0), (1.0, 0.0, 0.0))  # ignored: would keep x > 0.3
    planes[1].set_pose((0.0, -0.2, 0.0), (0.0, -1.0, 0.0))  # keeps y < -0.2
    mesh.set_ignore_slice_plane(planes[0], True)
    ps.screenshot_to_buffer()
    both = _assert_culled_picture(mesh, monkeypatch, most_culled=False)
    planes[0].set_active(False)
    ps.screenshot_to_buffer()
    assert _assert_culled_picture(mesh, monkeypatch, most_culled=False) == both
