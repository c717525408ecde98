"""Big opaque point clouds and tube networks splatted by compute shaders: the raster path's
picture, its depths, its listed elements."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render import splat as splat_module
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render

#: at most this share of pixels may differ: silhouette pixels, where the two paths round a
#: ray that grazes a sphere differently
EDGE_SHARE = 0.004


@pytest.fixture(autouse=True, params=[
    "one pass", "two passes", "workgroups, one pass", "workgroups, two passes"])
def splat_mode(request, monkeypatch):
    """Each test runs with the packed 64-bit hits (where the device has them) and with
    the two-pass keys and ids, with a thread per element (as on CPU renderers) and with
    workgroups that splat their elements' pixels together (as on GPUs)."""
    one_pass = request.param.endswith("one pass")
    monkeypatch.setattr(splat_module, "PACK_HITS", one_pass)
    monkeypatch.setattr(splat_module, "SPLAT_TOGETHER", request.param.startswith("workgroups"))
    if one_pass and not splat_module.PACKED_FEATURES <= get_engine().device.features:
        pytest.skip("the device has no 64-bit atomics")


@pytest.fixture
def splat_all(monkeypatch):
    """Splat every cloud of at least one point."""
    monkeypatch.setattr(splat_module, "SPLAT_MIN_ELEMENTS", 1)


def _splats():
    return get_engine().frame_graph.splats


def _cloud(name: str = "c", n: int = 3000, seed: int = 3, shift=(0.0, 0.0, 0.0)) -> ps.PointCloud:
    rng = np.random.default_rng(seed)
    pc = ps.register_point_cloud(name, rng.normal(size=(n, 3)) * 0.5 + shift)
    pc.set_radius(0.03, relative=False)
    return pc


def _raster_and_splat(monkeypatch) -> tuple[np.ndarray, np.ndarray]:
    monkeypatch.setattr(splat_module, "SPLAT_MIN_ELEMENTS", 10**12)
    raster = ps.screenshot_to_buffer(transparent_bg=False)
    assert not _splats().active
    monkeypatch.setattr(splat_module, "SPLAT_MIN_ELEMENTS", 1)
    splat = ps.screenshot_to_buffer(transparent_bg=False)
    assert _splats().active
    return raster, splat


def _assert_same_picture(raster: np.ndarray, splat: np.ndarray, min_covered: int = 2000):
    covered = (np.abs(raster.astype(int) - raster[0, 0]).max(-1) > 8).sum()
    assert covered > min_covered  # the cloud is really in the picture
    differ = (np.abs(raster.astype(int) - splat.astype(int)).max(-1) > 8).mean()
    assert differ < EDGE_SHARE, f"{differ:.4%} of pixels differ"


def test_the_adapter_chooses_the_size_from_which_structures_splat(offscreen_128, monkeypatch):
    """Left to choose (None), a CPU rasterizer splats from CPU_SPLAT_MIN_ELEMENTS elements
    (shading tubes and arrows costs it more than splatting them), a GPU from 25,000."""
    from sciscope.render.device import on_a_gpu

    monkeypatch.setattr(splat_module, "SPLAT_MIN_ELEMENTS", None)
    least = splat_module.GPU_SPLAT_MIN_ELEMENTS if on_a_gpu(None) else \
        splat_module.CPU_SPLAT_MIN_ELEMENTS
    assert least < 25_000 or on_a_gpu(None)
    _cloud(n=least - 1)
    ps.screenshot_to_buffer(transparent_bg=False)
    assert not _splats().active
    _cloud(n=least)
    ps.screenshot_to_buffer(transparent_bg=False)
    assert _splats().active


def _assert_listed_and_splatted(monkeypatch, vertices: int, elements: int) -> None:
    """The one structure in view is drawn partly from the list, partly splatted, and as
    the raster path draws it; with MAX_SIDE 1 more of it is listed, the picture the same.
    (Listed elements are drawn in the order the first pass listed them, which varies, so
    equal depths, such as a tube meeting its node sphere, are compared with a tolerance.)"""
    raster, splat = _raster_and_splat(monkeypatch)
    _assert_same_picture(raster, splat, min_covered=20000)
    renderer = next(iter(get_engine().frame_graph.renderers.values()))
    listed = _splats().state(renderer).listed_count(vertices)
    assert 0 < listed < elements  # both paths drew elements
    monkeypatch.setattr(splat_module, "MAX_SIDE", 1)
    again = ps.screenshot_to_buffer(transparent_bg=False)
    assert _splats().state(renderer).listed_count(vertices) > listed
    _assert_same_picture(raster, again, min_covered=20000)


@pytest.mark.parametrize("case", ["plain", "scalar", "color", "radii", "ortho", "ground",
                                  "quads", "quads_ortho", "quads_radii"])
def test_splatted_cloud_draws_the_raster_picture(offscreen_256, monkeypatch, case):
    pc = _cloud()
    rng = np.random.default_rng(5)
    ps.set_ground_plane_mode("shadow_only" if case == "ground" else "none")
    ps.look_at((0, 0.5, 3.0), (0, 0, 0))
    if case == "scalar":
        pc.add_scalar_quantity("s", rng.normal(size=3000), enabled=True)
    elif case == "color":
        pc.add_color_quantity("rgb", rng.uniform(0, 1, (3000, 3)), enabled=True)
    elif case == "radii":
        pc.add_scalar_quantity("r", rng.uniform(0.01, 0.06, 3000))
        pc.set_point_radius_quantity("r", autoscale=False)
    elif case == "ortho":
        ps.set_view_projection_mode("orthographic")
    elif case.startswith("quads"):  # flat squares facing the view, at one depth each
        pc.set_point_render_mode("quad")
        if case == "quads_ortho":
            ps.set_view_projection_mode("orthographic")
        elif case == "quads_radii":
            pc.add_scalar_quantity("r", rng.uniform(0.01, 0.06, 3000))
            pc.set_point_radius_quantity("r", autoscale=False)
    _assert_same_picture(*_raster_and_splat(monkeypatch))


def test_quads_are_squares(offscreen_256):
    """A 'quad' point is a square of side two radii facing the view: big ones seen head on
    cover their whole squares, corners too."""
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("q", np.array([[-0.6, 0.0, 0.0], [0.6, 0.0, 0.0]]),
                                 point_render_mode="quad")
    pc.set_radius(0.25, relative=False)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    img = ps.screenshot_to_buffer(transparent_bg=False)
    drawn = np.abs(img.astype(int) - img[0, 0]).max(-1) > 8
    for half in (drawn[:, :128], drawn[:, 128:]):
        rows, cols = np.nonzero(half)
        box = (rows.max() - rows.min() + 1) * (cols.max() - cols.min() + 1)
        assert half.sum() > 0.98 * box > 400  # the box filled: no corner cut off


def test_wide_and_near_points_are_rasterized_from_the_list(offscreen_256, monkeypatch):
    # Close enough that some points are wider than MAX_SIDE and some cross the near plane.
    pc = _cloud(n=400)
    pc.set_radius(0.08, relative=False)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 1.2), (0, 0, 0))
    _assert_listed_and_splatted(monkeypatch, vertices=3, elements=400)


def test_splatted_points_meet_a_mesh_in_the_depth_buffer(offscreen_256, monkeypatch):
    _cloud()
    # A wall through the cloud's middle hides the points behind it, and is hidden by
    # those in front.
    ps.register_surface_mesh("wall", np.array([[-3, -3, 0], [3, -3, 0], [3, 3, 0], [-3, 3, 0.0]]),
                             np.array([[0, 1, 2], [0, 2, 3]])).set_color((0.9, 0.1, 0.1))
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 3.0), (0, 0, 0))
    raster, splat = _raster_and_splat(monkeypatch)
    _assert_same_picture(raster, splat)
    red = (splat[..., 0] > 150) & (splat[..., 1] < 80)
    assert 0.1 < red.mean() < 0.9  # the wall shows between the points in front of it


def test_splats_submitted_before_the_scene_pass_give_the_same_picture(offscreen_256,
                                                                       splat_all,
                                                                       monkeypatch):
    """On a GPU the splats' compute passes go to the GPU before the scene pass is
    recorded (render/frame.py); forced here, the frame is two submits, the same picture."""
    from sciscope.render import frame as frame_module

    _cloud()
    ps.register_surface_mesh("wall", np.array([[-3, -3, 0], [3, -3, 0], [3, 3, 0], [-3, 3, 0.0]]),
                             np.array([[0, 1, 2], [0, 2, 3]])).set_color((0.9, 0.1, 0.1))
    ps.look_at((0, 0, 3.0), (0, 0, 0))
    graph = get_engine().frame_graph
    submits = []
    submit = graph._submit
    monkeypatch.setattr(graph, "_submit", lambda encoder: (submits.append(1), submit(encoder)))
    pictures = {}
    for first in (False, True):
        monkeypatch.setattr(frame_module, "SUBMIT_SPLATS_FIRST", first)
        submits.clear()
        pictures[first] = ps.screenshot_to_buffer(transparent_bg=False)
        assert _splats().active and len(submits) == 1 + first
    np.testing.assert_array_equal(pictures[True], pictures[False])
    red = (pictures[True][..., 0] > 150) & (pictures[True][..., 1] < 80)
    assert 0.1 < red.mean() < 0.9  # the wall between the points in front of it


def test_two_splatted_clouds_keep_their_own_colors(offscreen_256, monkeypatch):
    a = _cloud("a", seed=1, shift=(-0.3, 0, 0))
    b = _cloud("b", seed=2, shift=(0.3, 0, 0))
    a.set_color((1.0, 0.0, 0.0))
    b.set_color((0.0, 0.0, 1.0))
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 3.0), (0, 0, 0))
    raster, splat = _raster_and_splat(monkeypatch)
    assert len(_splats().active) == 2
    _assert_same_picture(raster, splat)


def test_slice_plane_cuts_a_splatted_cloud(offscreen_256, splat_all):
    _cloud()
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 3.0), (0, 0, 0))
    whole = ps.screenshot_to_buffer()[..., 3] > 0
    ps.add_slice_plane("cut").set_pose((0, 0, 0), (1, 0, 0))
    cut = ps.screenshot_to_buffer()[..., 3] > 0
    assert _splats().active
    left, right = cut[:, :118], cut[:, 138:]
    assert left.sum() < 0.02 * whole[:, :118].sum()  # x < 0 is cut away
    assert right.sum() > 0.9 * whole[:, 138:].sum()


def test_picking_a_splatted_cloud_returns_its_point(offscreen_256, splat_all):
    pts = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])
    pc = ps.register_point_cloud("two", pts)
    pc.set_radius(0.1, relative=False)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 3.0), (0, 0, 0))
    img = ps.screenshot_to_buffer()
    assert _splats().active and img[128, 128, 3] > 0
    hit = ps.pick(screen_coords=(128, 128))
    assert hit.is_hit and hit.structure_data["index"] == 0


def test_a_new_cloud_starts_its_splat_pipelines_right_after_its_sync(offscreen_256, splat_all,
                                                                      monkeypatch):
    """Every pipeline the first frame splats a new cloud with is already started (on the
    pipeline threads) when the frame's splat pass is recorded: none is made there, and
    none was started for nothing."""
    shared = get_engine().shared
    shared._pipelines.clear()
    _cloud("fresh", n=2500, seed=11)
    started = {}
    encode = splat_module.Splats.encode

    def recording(self, encoder, frame, opaque):
        started["keys"] = {k for k in shared._pipelines if "point_splat" in str(k[0])}
        return encode(self, encoder, frame, opaque)

    monkeypatch.setattr(splat_module.Splats, "encode", recording)
    ps.screenshot_to_buffer(transparent_bg=False)
    assert _splats().active
    used = {k for k in shared._pipelines if "point_splat" in str(k[0])}
    assert len(used) >= 3  # a compute pass, the listed points and the resolve
    assert started["keys"] == used


def test_a_transparent_cloud_is_not_splatted(offscreen_256, splat_all):
    pc = _cloud()
    pc.set_transparency(0.5)
    ps.screenshot_to_buffer()
    assert not _splats().active
    pc.set_transparency(1.0)
    ps.screenshot_to_buffer()
    assert _splats().active
    pc.set_point_render_mode("quad")  # squares splat too
    ps.screenshot_to_buffer()
    assert _splats().active


def _walk(n_edges: int = 1500, seed: int = 0) -> ps.CurveNetwork:
    rng = np.random.default_rng(seed)
    nodes = np.cumsum(rng.normal(size=(n_edges + 1, 3)) * 0.05, axis=0)
    nodes -= nodes.mean(axis=0)
    ids = np.arange(n_edges)
    cn = ps.register_curve_network("walk", nodes, np.stack([ids, ids + 1], axis=1))
    cn.set_radius(0.012, relative=False)
    return cn


@pytest.mark.parametrize("case", ["plain", "node scalar", "edge color", "node radii", "ortho"])
def test_splatted_tubes_draw_the_raster_picture(offscreen_256, monkeypatch, case):
    cn = _walk()
    rng = np.random.default_rng(6)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0.3, 2.0), (0, 0, 0))
    if case == "node scalar":
        cn.add_scalar_quantity("s", rng.normal(size=cn.n_nodes()), enabled=True)
    elif case == "edge color":
        cn.add_color_quantity("rgb", rng.uniform(0, 1, (cn.n_edges(), 3)), defined_on="edges",
                              enabled=True)
    elif case == "node radii":
        cn.add_scalar_quantity("r", rng.uniform(0.005, 0.02, cn.n_nodes()))
        cn.set_node_radius_quantity("r", autoscale=False)
    elif case == "ortho":
        ps.set_view_projection_mode("orthographic")
    raster, splat = _raster_and_splat(monkeypatch)
    _assert_same_picture(raster, splat, min_covered=500)


def test_tubes_near_the_eye_are_rasterized_from_the_list(offscreen_256, monkeypatch):
    cn = _walk(400)
    cn.set_radius(0.03, relative=False)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 0.6), (0, 0, 0))
    _assert_listed_and_splatted(monkeypatch, vertices=6, elements=cn.n_edges() + cn.n_nodes())


def test_line_mode_curves_are_not_splatted(offscreen_256, splat_all):
    cn = _walk()
    ps.screenshot_to_buffer()
    assert _splats().active
    cn.set_render_mode("line")
    ps.screenshot_to_buffer()
    assert not _splats().active


def test_a_cloud_and_tubes_splatted_together_keep_their_depths(offscreen_256, monkeypatch):
    _walk()
    _cloud(n=2000).set_color((1.0, 0.2, 0.2))
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0.3, 2.5), (0, 0, 0))
    raster, splat = _raster_and_splat(monkeypatch)
    assert len(_splats().active) == 2
    _assert_same_picture(raster, splat)


@pytest.mark.parametrize("case", ["cloud", "curve edges", "ortho"])
def test_splatted_arrows_draw_the_raster_picture(offscreen_256, monkeypatch, case):
    rng = np.random.default_rng(7)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0.4, 2.5), (0, 0, 0))
    if case == "curve edges":
        cn = _walk(600)
        cn.add_vector_quantity("v", rng.normal(size=(600, 3)) * 0.05, "edges", enabled=True)
    else:
        pc = ps.register_point_cloud("anchors", rng.normal(size=(1500, 3)) * 0.4)
        pc.set_radius(0.004, relative=False)
        pc.add_vector_quantity("v", rng.normal(size=(1500, 3)) * 0.08, enabled=True,
                               radius=0.01, length=0.1)
    if case == "ortho":
        ps.set_view_projection_mode("orthographic")
    raster, splat = _raster_and_splat(monkeypatch)
    drawers = [d for r in get_engine().frame_graph.renderers.values()
               for d in r.drawers.values()]
    assert any(id(d) in _splats().active for d in drawers)
    _assert_same_picture(raster, splat, min_covered=500 if case == "ortho" else 2000)


def test_a_device_with_few_storage_buffers_rasterizes(offscreen_256, monkeypatch):
    _walk()
    _cloud()
    ps.set_ground_plane_mode("none")
    raster, _ = _raster_and_splat(monkeypatch)
    limit = get_engine().device.limits["max-storage-buffers-per-shader-stage"]
    monkeypatch.setattr(splat_module, "SPLAT_STORAGE_BUFFERS", limit + 1)
    np.testing.assert_array_equal(ps.screenshot_to_buffer(transparent_bg=False), raster)
    assert not _splats().active


def test_targets_over_one_storage_binding_rasterize(offscreen_256, monkeypatch):
    from sciscope.render import resources

    _cloud()
    ps.set_ground_plane_mode("none")
    raster, _ = _raster_and_splat(monkeypatch)
    # 256 x 256 pixels of 4 bytes do not fit a 64 KiB binding: no per-pixel splat buffers.
    monkeypatch.setattr(resources, "STORAGE_BINDING_LIMIT", 65536)
    np.testing.assert_array_equal(ps.screenshot_to_buffer(transparent_bg=False), raster)
    assert not _splats().active


@pytest.mark.parametrize("kind", ["points", "points_ortho", "tubes", "arrows"])
def test_every_pixel_a_splat_hits_keeps_the_element_hit(offscreen_256, splat_all, kind):
    """The id pass skips pixels that hold a hit nearer than its element can be; rounding
    must never make it skip the element's own hit (a pixel with a depth but no element)."""
    rng = np.random.default_rng(5)
    pts = rng.normal(size=(60_000, 3)) * 0.3
    if kind == "tubes":
        ps.register_curve_network("dense", pts, "segments", radius=0.002)
    else:
        pc = ps.register_point_cloud("dense", pts, radius=0.0)
        pc.set_radius(0.004, relative=False)
        if kind == "arrows":
            pc.set_radius(0.0, relative=False)
            pc.add_vector_quantity("v", rng.normal(size=pts.shape) * 0.05, enabled=True,
                                   vectortype="ambient")
    ps.look_at((0.0, 0.0, 6.0), (0.0, 0.0, 0.0))
    if kind == "points_ortho":
        ps.set_view_projection_mode("orthographic")
    ps.screenshot_to_buffer()
    splats = _splats()
    assert splats.active
    assert splats.packed == splat_module.PACK_HITS
    keys, ids = splats.pixel_hits()
    assert (keys != 0).sum() > 2000
    np.testing.assert_array_equal(keys != 0, ids != 0)


def test_the_resolve_covers_just_the_splatted_pixels(offscreen_256, splat_all):
    """The depth pass keeps the bounds of the splatted footprints; the resolve draws that
    rectangle, which holds every hit pixel and little else."""
    rng = np.random.default_rng(2)
    pc = ps.register_point_cloud("left", rng.normal(size=(4000, 3)) * 0.2 + (-1.0, 0.3, 0.0))
    pc.set_radius(0.01, relative=False)
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    ps.set_ground_plane_mode("none")
    image = ps.screenshot_to_buffer(transparent_bg=False)
    splats = _splats()
    renderer = next(iter(get_engine().frame_graph.renderers.values()))
    args = np.frombuffer(get_engine().device.queue.read_buffer(splats.state(renderer).args),
                         np.uint32)
    lo, hi = args[4:6], args[6:8]
    _, ids = splats.pixel_hits()
    rows, cols = np.nonzero(ids.reshape(256, 256))
    assert cols.min() >= lo[0] and rows.min() >= lo[1]
    assert cols.max() < hi[0] and rows.max() < hi[1]
    # A point's footprint reaches at most a few pixels past its hits.
    assert cols.min() - lo[0] <= 3 and hi[0] - cols.max() <= 4
    assert hi[0] < 160  # the cloud is left of the middle: most of the picture is not drawn
    drawn = np.abs(image.astype(int) - image[0, 0]).max(-1) > 8
    assert drawn[:, hi[0]:].sum() == 0 and drawn.sum() > 1000


def _tiles() -> np.ndarray:
    splats = _splats()
    return np.frombuffer(get_engine().device.queue.read_buffer(splats.tiles), np.uint32)


@pytest.mark.parametrize("kind", ["points", "points_ortho", "tubes", "arrows", "cloud and tubes"])
def test_the_two_phase_depth_pass_keeps_the_same_hits(offscreen_256, splat_all, monkeypatch,
                                                       kind):
    """Dense structures splat every TILE_STRIDE-th element first, then pass over elements
    hidden behind every tile they cover: the same hit and element at every pixel."""
    rng = np.random.default_rng(8)
    pts = rng.normal(size=(40_000, 3)) * 0.3
    if kind in ("tubes", "cloud and tubes"):
        ps.register_curve_network("dense", pts, "segments", radius=0.008)
    if kind != "tubes":
        pc = ps.register_point_cloud("cloud", pts + 0.1, radius=0.0)
        pc.set_radius(0.0 if kind == "arrows" else 0.015, relative=False)
        if kind == "arrows":
            pc.add_vector_quantity("v", rng.normal(size=pts.shape) * 0.05, enabled=True,
                                   vectortype="ambient", radius=0.01)
    ps.look_at((0.0, 0.0, 2.5), (0.0, 0.0, 0.0))
    ps.set_ground_plane_mode("none")
    if kind == "points_ortho":
        ps.set_view_projection_mode("orthographic")
    monkeypatch.setattr(splat_module, "TILE_TEST", False)
    one_phase = ps.screenshot_to_buffer(transparent_bg=False)
    keys, ids = (a.copy() for a in _splats().pixel_hits())
    monkeypatch.setattr(splat_module, "TILE_TEST", True)
    monkeypatch.setattr(splat_module, "TILE_MIN_DENSITY", 0.0)
    two_phases = ps.screenshot_to_buffer(transparent_bg=False)
    tiled_keys, tiled_ids = _splats().pixel_hits()
    assert (keys != 0).sum() > 5000
    np.testing.assert_array_equal(tiled_keys, keys)
    np.testing.assert_array_equal(tiled_ids, ids)
    np.testing.assert_array_equal(two_phases, one_phase)
    # Each tile holds the least key of its pixels after the first phase: never more than
    # the frame's final keys there, and not 0 in many of the tiles covered in the end.
    tile = splat_module.TILE
    final = keys.reshape(256 // tile, tile, 256 // tile, tile).min(axis=(1, 3)).ravel()
    tiles = _tiles()
    assert np.all(tiles <= final)
    assert (final != 0).sum() > 20 and (tiles[final != 0] != 0).mean() > 0.1
