"""Big meshes' small triangles splatted by the cull and shaded by a resolve pass: the
picture of the listed draw, with few triangles left for the rasterizer."""

from __future__ import annotations

import time
from concurrent.futures import Future

import numpy as np
import pytest
import trimesh

import sciscope as ps
from sciscope.render import frame as frame_graph
from sciscope.render import mesh_pixels, surface_mesh, triangle_cull
from sciscope.render.engine import get_engine
from tests.render.test_triangle_cull import _height_field, _renderer

pytestmark = pytest.mark.render

#: the sizes culled and splatted for every view, as shipped (the fixture below lowers them)
SIZE_THRESHOLDS = {name: getattr(triangle_cull, name) for name in (
    "CULL_MIN_TRIANGLES", "CULL_SPLAT_MIN_TRIANGLES", "CULL_STILL_MIN_TRIANGLES")}


@pytest.fixture(autouse=True)
def cull_and_splat_small_meshes(monkeypatch):
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 0)
    monkeypatch.setattr(triangle_cull, "CULL_SPLAT_MIN_TRIANGLES", 0)
    monkeypatch.setattr(triangle_cull, "CULL_STILL_MIN_TRIANGLES", 0)
    monkeypatch.setattr(surface_mesh, "CULL_MIN_TRIANGLES", 0)
    monkeypatch.setattr(triangle_cull, "SPLAT_PIXELS", True)
    if not mesh_pixels.can_splat(get_engine().device, 128, 128):
        pytest.skip("the device has no 64-bit atomics")


def _listed_picture(monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(triangle_cull, "SPLAT_PIXELS", False)
        return ps.screenshot_to_buffer()


def _whole_picture(monkeypatch):
    """The frame drawn from every triangle, neither culled nor splatted."""
    with monkeypatch.context() as m:
        m.setattr(triangle_cull, "SPLAT_PIXELS", False)
        for name in SIZE_THRESHOLDS:
            m.setattr(triangle_cull, name, 10**12)
        return ps.screenshot_to_buffer()


def _assert_splatted_picture(mesh, monkeypatch, min_splatted: float = 0.5, reference=None):
    """This frame splats (most of) the mesh's kept triangles and draws the listed draw's
    picture (or ``reference()``'s): channels within 3 of it but at a few pixels where a
    center lies on an edge. Returns the picture and the triangles left listed."""
    r = _renderer(mesh)
    resolves = r.stats["pixel_resolves"]
    img = ps.screenshot_to_buffer()
    assert r.stats["pixel_resolves"] == resolves + 1
    cull = r._triangle_cull
    left = cull.kept_triangles()
    hits = np.frombuffer(get_engine().device.queue.read_buffer(cull.hits), np.uint64)
    if reference is None:
        ref = _listed_picture(monkeypatch)
        listed = cull.kept_triangles()
        assert left < (1.0 - min_splatted) * listed, (left, listed)
    else:
        ref = reference()
    covered = int((ref[..., 3] > 0).sum())
    assert covered > 2000
    assert (hits != 0).sum() > 0.3 * covered
    diff = np.abs(img.astype(int) - ref.astype(int)).max(-1)
    assert (diff > 3).sum() <= max(2, covered // 500), (diff > 3).sum()
    return img, left


@pytest.mark.parametrize("view", ["whole", "orthographic", "transformed", "from_below"])
def test_splatted_height_field_is_the_listed_picture(offscreen_128, monkeypatch, view):
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    if view == "whole":
        ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    elif view == "orthographic":
        ps.set_view_projection_mode("orthographic")
        ps.look_at((0.0, -2.0, 2.0), (0, 0, 0))
    elif view == "transformed":
        mesh.set_transform(np.array([[0.0, -1.5, 0.0, 0.3], [1.5, 0.0, 0.0, 0.0],
                                     [0.0, 0.0, 1.5, 0.0], [0.0, 0.0, 0.0, 1.0]]))
        ps.look_at((0.0, -3.0, 3.0), (0.3, 0, 0))
    else:  # the back of the open field, in its own color
        mesh.set_back_face_policy("custom")
        mesh.set_back_face_color((0.9, 0.1, 0.1))
        ps.look_at((0.3, -2.0, -2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    img, _ = _assert_splatted_picture(mesh, monkeypatch)
    if view == "from_below":
        shown = img[img[..., 3] > 0]
        assert (shown[:, 0].astype(int) - shown[:, 2] > 60).mean() > 0.8  # the red back


@pytest.mark.parametrize("shading", ["flat", "colors", "wireframe", "wide wireframe"])
def test_splatted_sphere_shades_as_its_draw(offscreen_128, monkeypatch, shading):
    m = trimesh.creation.icosphere(subdivisions=6)
    verts = np.asarray(m.vertices)
    mesh = ps.register_surface_mesh("sphere", verts, np.asarray(m.faces))
    if shading == "flat":
        mesh.set_smooth_shade(False)
        mesh.add_scalar_quantity("x", verts[:, 0], enabled=True, cmap="coolwarm")
    elif shading == "colors":
        mesh.add_color_quantity("rgb", 0.5 + 0.5 * verts, enabled=True)
    else:  # the resolve works out each pixel's distance from the sides
        mesh.set_edge_width(1.0 if shading == "wireframe" else 2.5)
        mesh.set_edge_color((0.9, 0.2, 0.1))
    ps.look_at((0.5, 0.8, 4.0), (0, 0, 0))
    for _ in range(2):  # its far side is culled from the second frame
        ps.screenshot_to_buffer()
    assert _renderer(mesh).stats["hidden_side_culls"] > 0
    ps.look_at((0.6, 0.8, 4.0), (0, 0, 0))
    _assert_splatted_picture(mesh, monkeypatch)


@pytest.mark.parametrize("style", ["checker", "grid", "local_rad"])
def test_a_splatted_parameterization_draws_its_lines_as_listed(offscreen_128, monkeypatch,
                                                                style):
    """A parameterization's checks, grid lines and rings take their widths from the UV's
    screen rates, which the resolve works out from each triangle's corners."""
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_parameterization_quantity("uv", 2.0 * verts[:, :2], enabled=True,
                                       viz_style=style)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    _assert_splatted_picture(mesh, monkeypatch)


def test_splatted_pixels_meet_other_structures_in_depth(offscreen_128, monkeypatch):
    """A cloud half in front of the field and half behind it, and a second mesh through
    it: each pixel shows the nearest of them."""
    verts, faces = _height_field()
    field = ps.register_surface_mesh("field", verts, faces)
    field.add_scalar_quantity("z", verts[:, 2], enabled=True)
    rng = np.random.default_rng(3)
    pts = rng.uniform(-0.8, 0.8, (300, 3)) * [1.0, 1.0, 0.5]
    ps.register_point_cloud("cloud", pts).set_radius(0.02)
    m = trimesh.creation.icosphere(subdivisions=2, radius=0.3)
    ps.register_surface_mesh("ball", np.asarray(m.vertices), np.asarray(m.faces))
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    _assert_splatted_picture(field, monkeypatch)


def test_a_resized_target_splats_at_its_size(offscreen_128, monkeypatch):
    verts, faces = _height_field(220)
    mesh = ps.register_surface_mesh("field", verts, faces)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    _assert_splatted_picture(mesh, monkeypatch)
    ps.set_window_size(96, 160)
    img = ps.screenshot_to_buffer()
    ref = _listed_picture(monkeypatch)
    assert img.shape == (160, 96, 4)
    diff = np.abs(img.astype(int) - ref.astype(int)).max(-1)
    assert (diff > 3).sum() <= 4
    assert _renderer(mesh).stats["pixel_resolves"] >= 2


def test_a_supersampled_frame_splats_at_the_target_size(offscreen_128, monkeypatch):
    verts, faces = _height_field(220)
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.set_SSAA_factor(2)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    hits = _renderer(mesh)._triangle_cull.hits
    assert hits.size >= 8 * 256 * 256
    _assert_splatted_picture(mesh, monkeypatch, min_splatted=0.3)


@pytest.mark.parametrize("location", ["faces", "corners", "edges", "face colors"])
def test_values_per_face_corner_or_edge_splat_with_the_listed_picture(
        offscreen_128, monkeypatch, location):
    """Draws that pull their vertices (values per face, corner or edge) splat too: the
    resolve reads them by the hit triangle's id, as the fragments of the listed draw do.
    (Smooth values: where a center lies on a shared side the two paths may pick either
    triangle.)"""
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    centers = verts[faces].mean(axis=1)
    if location == "faces":
        mesh.add_scalar_quantity("q", centers[:, 0], defined_on="faces", enabled=True)
    elif location == "corners":
        corner_x = verts[faces][..., 0].ravel()
        mesh.add_scalar_quantity("q", corner_x, defined_on="corners", enabled=True)
    elif location == "edges":
        edge_y = verts[mesh.edges].mean(axis=1)[:, 1]
        mesh.add_scalar_quantity("q", edge_y, defined_on="edges", enabled=True)
    else:
        colors = np.clip(0.5 + 0.5 * centers, 0.0, 1.0)
        mesh.add_color_quantity("q", colors, defined_on="faces", enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    assert _renderer(mesh).stats["indexed_draws"] == 0  # the draw pulls its vertices
    _assert_splatted_picture(mesh, monkeypatch)


@pytest.mark.parametrize("what", ["five slice planes", "isolines", "transparency"])
def test_draws_the_resolve_cannot_shade_stay_listed(offscreen_128, monkeypatch, what):
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    q = mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    if what == "five slice planes":  # more than the cull tests
        for i in range(triangle_cull.MAX_CULL_PLANES + 1):
            ps.add_scene_slice_plane().set_pose((-2.0 - i, 0.0, 0.0), (1.0, 0.0, 0.0))
    elif what == "isolines":
        q.set_isolines_enabled(True)
    else:
        mesh.set_transparency(0.5)
    for _ in range(2):
        ps.screenshot_to_buffer()
    assert _renderer(mesh).stats["pixel_resolves"] == 0


@pytest.mark.parametrize("cut", ["part", "ignored"])
def test_a_sliced_mesh_splats_what_no_plane_may_cut(offscreen_256, monkeypatch, cut):
    """With slice planes the cull still splats: the triangles a plane may cut are listed
    (the draw's fragments test them), those it cuts whole dropped, the rest splatted. The
    picture is the whole sliced draw's, seen into the cut (triangles of 2-4 pixels, so
    that one splatted across the plane would show)."""
    m = trimesh.creation.icosphere(subdivisions=5)
    mesh = ps.register_surface_mesh("sphere", np.asarray(m.vertices), np.asarray(m.faces))
    mesh.add_scalar_quantity("y", np.asarray(m.vertices)[:, 1], enabled=True)
    ps.look_at((2.2, 1.2, 2.6), (0, 0, 0))
    plane = ps.add_scene_slice_plane()
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    plane.set_pose((0.1, 0.0, 0.0), (1.0, 0.0, 0.4))
    if cut == "ignored":
        mesh.set_ignore_slice_plane(plane, True)
    ps.screenshot_to_buffer()
    _, left = _assert_splatted_picture(mesh, monkeypatch,
                                       reference=lambda: _whole_picture(monkeypatch))
    assert left < 0.2 * mesh.n_faces(), left


def test_screen_rect_holds_the_box_image(offscreen_128):
    verts, faces = _height_field(20)
    ps.register_surface_mesh("field", verts, faces)
    frames = []
    graph = get_engine().frame_graph
    original = graph._sync_renderers

    def keep(frame, *a, **k):
        frames.append(frame)
        return original(frame, *a, **k)

    graph._sync_renderers = keep
    try:
        ps.look_at((0.0, 0.0, 5.0), (0, 0, 0))
        ps.screenshot_to_buffer()
    finally:
        graph._sync_renderers = original
    frame = frames[-1]
    x, y, w, h = mesh_pixels.screen_rect(frame, np.array([-0.1, -0.1, -0.1]),
                                         np.array([0.1, 0.1, 0.1]))
    assert 40 < x < 64 < x + w < 88 and 40 < y < 64 < y + h < 88
    assert mesh_pixels.screen_rect(frame, np.array([50.0, 0, 0]), np.array([51.0, 1, 1])) \
        is None  # off to the side
    assert mesh_pixels.screen_rect(frame, np.array([-1.0, -1, 4]), np.array([1.0, 1, 6])) \
        == (0, 0, 128, 128)  # around the eye


def test_a_mesh_culled_for_splatting_draws_whole_until_its_resolve_is_built(
        offscreen_128, monkeypatch):
    """A mesh under CULL_MIN_TRIANGLES is culled for every new view only once it can
    splat: while a worker builds the resolve (held here), its frames draw it whole."""
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 10**9)
    monkeypatch.setattr(triangle_cull, "CULL_SPLAT_MIN_TRIANGLES", 0)
    shared = get_engine().frame_graph.shared
    held = {}  # key -> (Future handed out, the build it stands for)
    real = type(shared).pipeline

    def pipeline(self, key, build, soon=False):
        if not str(key[0]).startswith(mesh_pixels.SHADER):
            return real(self, key, build, soon)
        future = held.setdefault(key, (Future(), build))[0]
        if not soon and not future.done():
            raise AssertionError("a frame waited for the resolve")
        return future.result() if future.done() else future

    monkeypatch.setattr(type(shared), "pipeline", pipeline)
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    whole = ps.screenshot_to_buffer()
    r = _renderer(mesh)
    assert held and r.stats["pixel_resolves"] == 0 and r.stats["culled_list_draws"] == 0
    for future, build in held.values():
        future.set_result(build())
    ps.look_at((0.4, -2.2, 2.21), (0, 0, 0))
    ps.screenshot_to_buffer()  # a new view, culled and splatted now
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    img = ps.screenshot_to_buffer()
    assert r.stats["pixel_resolves"] == 2
    assert r._triangle_cull.kept_triangles() < 0.05 * mesh.n_faces()
    diff = np.abs(img.astype(int) - whole.astype(int)).max(-1)
    assert (diff > 3).sum() <= 4


def test_a_frame_drawn_whole_asks_for_its_resolve_once_read_back(offscreen_128,
                                                                  monkeypatch):
    """On a CPU rasterizer a frame that does not wait for the resolve starts its build
    only once its pixels are read back (its draw runs in lavapipe's threads until then),
    and the frames after it splat."""
    monkeypatch.setattr(triangle_cull, "CULL_MIN_TRIANGLES", 10**9)
    monkeypatch.setattr(triangle_cull, "CULL_SPLAT_MIN_TRIANGLES", 0)
    monkeypatch.setattr(frame_graph, "on_a_gpu", lambda choice: False)
    engine = get_engine()
    events = []
    real_pipeline, real_take = type(engine.frame_graph.shared).pipeline, engine.reader.take

    def pipeline(self, key, build, soon=False):
        if str(key[0]).startswith(mesh_pixels.SHADER):
            events.append("resolve")
        return real_pipeline(self, key, build, soon)

    def take(*args):
        events.append("read back")
        return real_take(*args)

    monkeypatch.setattr(type(engine.frame_graph.shared), "pipeline", pipeline)
    monkeypatch.setattr(engine.reader, "take", take)
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    whole = ps.screenshot_to_buffer()
    assert events[:2] == ["read back", "resolve"], events
    r = _renderer(mesh)
    assert r.stats["pixel_resolves"] == 0
    deadline = time.monotonic() + 30
    while r.stats["pixel_resolves"] == 0 and time.monotonic() < deadline:
        ps.look_at((0.4, -2.2, 2.2 + 1e-3 * (len(events) % 2)), (0, 0, 0))
        ps.screenshot_to_buffer()
    assert r.stats["pixel_resolves"] >= 1
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    img = ps.screenshot_to_buffer()
    diff = np.abs(img.astype(int) - whole.astype(int)).max(-1)
    assert (diff > 3).sum() <= 4


def test_on_a_gpu_only_big_meshes_splat(offscreen_128, monkeypatch):
    """SPLAT_PIXELS left to choose: on a GPU, meshes from GPU_SPLAT_MIN_TRIANGLES splat,
    smaller ones stay listed."""
    monkeypatch.setattr(triangle_cull, "SPLAT_PIXELS", None)
    monkeypatch.setattr(surface_mesh, "on_a_gpu", lambda choice: True)
    monkeypatch.setattr(triangle_cull, "WAIT_FOR_PIPELINES", True)
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    monkeypatch.setattr(triangle_cull, "GPU_SPLAT_MIN_TRIANGLES", len(faces) + 1)
    ps.screenshot_to_buffer()
    r = _renderer(mesh)
    assert r._triangle_cull.runs == 1 and r.stats["pixel_resolves"] == 0
    monkeypatch.setattr(triangle_cull, "GPU_SPLAT_MIN_TRIANGLES", len(faces))
    ps.look_at((0.5, -2.2, 2.2), (0, 0, 0))
    _assert_splatted_picture(mesh, monkeypatch)


def test_a_dense_mesh_under_the_size_thresholds_splats_its_new_views(offscreen_128,
                                                                    monkeypatch):
    """The 50k-triangle field, far under the sizes culled for every view, has many
    triangles a pixel of its screen box at 128x128: once its resolve is built, each new
    view is culled and splatted, with the whole draw's picture. With fewer a pixel than
    DENSE_TRIANGLES_PER_PIXEL it is drawn whole."""
    for name, value in SIZE_THRESHOLDS.items():
        monkeypatch.setattr(triangle_cull, name, value)
    verts, faces = _height_field()
    assert triangle_cull.DENSE_MIN_TRIANGLES <= len(faces) < min(SIZE_THRESHOLDS.values())
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    r = _renderer(mesh)
    for step in range(200):  # the resolve builds on a worker; frames draw whole meanwhile
        ps.look_at((0.4, -2.2, 2.2 + 0.01 * (step % 2)), (0, 0, 0))
        img = ps.screenshot_to_buffer()
        if r.stats["pixel_resolves"]:
            break
        time.sleep(0.02)
    resolves, runs = r.stats["pixel_resolves"], r._triangle_cull.runs
    assert resolves >= 1
    ps.look_at((0.5, -2.1, 2.2), (0, 0, 0))
    img = ps.screenshot_to_buffer()  # a new view: culled and splatted again
    assert r._triangle_cull.runs == runs + 1 and r.stats["pixel_resolves"] == resolves + 1
    assert r._triangle_cull.kept_triangles() < 0.05 * mesh.n_faces()
    with monkeypatch.context() as m:
        m.setattr(triangle_cull, "DENSE_TRIANGLES_PER_PIXEL", 10.0**9)
        whole = ps.screenshot_to_buffer()
        assert r._triangle_cull.runs == runs + 1
        assert r.stats["pixel_resolves"] == resolves + 1
    covered = int((whole[..., 3] > 0).sum())
    assert covered > 2000
    diff = np.abs(img.astype(int) - whole.astype(int)).max(-1)
    assert (diff > 3).sum() <= max(2, covered // 500), (diff > 3).sum()


def test_a_big_mesh_splats_only_where_its_triangles_are_dense(offscreen_128, monkeypatch):
    """A mesh of the sizes culled for every view splats the views in which it has at
    least the dense count of triangles a pixel of its screen box; the same view at SSAA 2
    (four times the pixels) draws the culled list, with the list's picture."""
    verts, faces = _height_field()
    mesh = ps.register_surface_mesh("field", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.4, -2.2, 2.2), (0, 0, 0))
    ps.screenshot_to_buffer()
    r = _renderer(mesh)
    frame = r._culled_frame[0]
    x, y, w, h = mesh_pixels.screen_rect(frame, *mesh.bounding_box())
    # Dense at this size, not at four times its pixels.
    monkeypatch.setattr(triangle_cull, "DENSE_MIN_TRIANGLES", len(faces) // 2)
    monkeypatch.setattr(triangle_cull, "DENSE_TRIANGLES_PER_PIXEL", len(faces) / (2 * w * h))
    _assert_splatted_picture(mesh, monkeypatch)
    ps.set_SSAA_factor(2)
    resolves, runs = r.stats["pixel_resolves"], r._triangle_cull.runs
    img = ps.screenshot_to_buffer()
    assert r.stats["pixel_resolves"] == resolves  # not splatted
    assert r._triangle_cull.runs == runs + 1 and r._culled_frame[2]  # the list is drawn
    assert r._triangle_cull.kept_triangles() > 0.3 * mesh.n_faces()
    np.testing.assert_array_equal(img, _listed_picture(monkeypatch))
