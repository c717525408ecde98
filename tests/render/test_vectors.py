"""Vector arrows on the real renderer: direction, lengths, shapes, every structure, one-forms."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import trimesh

import sciscope as ps
from sciscope.core.palette import reset_palette
from sciscope.render import vectors as vector_render
from sciscope.render.engine import get_engine

from .pixels import save_on_failure

pytestmark = pytest.mark.render

RED = (1.0, 0.0, 0.0)
LS = 2.0  # the length scale the orthographic views below are set to


def _ortho_front(length_scale: float = LS) -> float:
    """Look down -z at the origin in orthographic mode; returns pixels per world unit."""
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(length_scale)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    width, height = ps.get_window_size()
    half_h = 2.0 * length_scale * math.tan(math.radians(22.5))
    return height / 2 / half_h


def _red(img: np.ndarray) -> np.ndarray:
    return (img[..., 0] > 180) & (img[..., 1] < 90) & (img[..., 2] < 90) & (img[..., 3] > 127)


def _hidden_point(points) -> ps.PointCloud:
    pc = ps.register_point_cloud("p", np.asarray(points, float))
    pc.set_radius(0.0, relative=False)  # only the arrows show
    return pc


def _columns(mask: np.ndarray) -> np.ndarray:
    return np.nonzero(mask.any(axis=0))[0]


def test_single_x_vector_points_right_and_thins_toward_the_tip(offscreen_128, artifacts_dir):
    px = _ortho_front()
    pc = _hidden_point([[0, 0, 0]])
    pc.add_vector_quantity("v", [[1.0, 0, 0]], vectortype="ambient", enabled=True,
                           radius=0.1 / LS, color=RED, material="flat")
    img = ps.screenshot_to_buffer()
    try:
        _check_x_arrow(_red(img), px)
    except AssertionError:
        save_on_failure(img, artifacts_dir, "vector_x")
        raise


def _check_x_arrow(mask: np.ndarray, px: float) -> None:
    cols = _columns(mask)
    # Pixel centers sit at (c + 0.5 - 64) / px: the arrow covers [0, 1] in x, its sharp
    # tip reaching the center row's pixel centers about 0.97 of the way.
    assert cols.min() == 64
    assert 64 + 0.95 * px <= cols.max() <= 64 + px
    rows = np.nonzero(mask.any(axis=1))[0]
    assert rows.min() + rows.max() == pytest.approx(127, abs=1)  # centered on the axis

    def height(x: float) -> int:
        return int(mask[:, int(64 + x * px)].sum())

    # Shaft 0.6 r wide, the head r at the neck (x = 0.8) and narrowing to the tip.
    assert height(0.4) == pytest.approx(2 * 0.06 * px, abs=1.5)
    assert height(0.82) == pytest.approx(2 * 0.1 * 0.9 * px, abs=1.5)
    assert height(0.82) > height(0.4) > height(0.95)
    heads = [height(x) for x in np.linspace(0.81, 0.99, 8)]
    assert all(a >= b for a, b in zip(heads, heads[1:], strict=False))


@pytest.mark.parametrize("vectortype,values,length,expect", [
    # standard: the longest vector is `length` times the length scale, whatever its norm
    ("standard", [[3.0, 0, 0], [0, 1.5, 0]], 0.4, (0.8, 0.4)),
    # ambient: true lengths, `length` is ignored (as in polyscope)
    ("ambient", [[0.7, 0, 0], [0, 0.3, 0]], 0.4, (0.7, 0.3)),
])
def test_standard_and_ambient_lengths(offscreen_128, vectortype, values, length, expect):
    px = _ortho_front()
    pc = _hidden_point([[-0.9, -0.6, 0], [0.5, -0.6, 0]])
    pc.add_vector_quantity("v", values, vectortype=vectortype, enabled=True, length=length,
                           radius=0.02, color=RED, material="flat")
    mask = _red(ps.screenshot_to_buffer())
    # Arrow 0 runs right from (-0.9, -0.6); arrow 1 up from (0.5, -0.6). The sharp tips
    # end up to 2 pixels short of the pixel centers they would cover.
    left, right = mask[:, :64], mask[:, 64:]
    cols = _columns(left)
    rows = np.nonzero(right.any(axis=1))[0]
    for extent, want in (((cols.max() + 1 - cols.min()) / px, expect[0]),
                         ((rows.max() + 1 - rows.min()) / px, expect[1])):
        assert want - 2.5 / px <= extent <= want + 1.0 / px


POLYSCOPE_SCRIPT = textwrap.dedent(
    """
    import sys
    import numpy as np
    import polyscope as ps
    ps.set_use_prefs_file(False)
    ps.set_allow_headless_backends(True)
    ps.init("openGL3_egl")
    ps.set_window_size(192, 128)
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.array([[0, 0, 0], [1, 0, 0.0]]), radius=0.0001)
    pc.add_vector_quantity("v", np.array([[1.0, 0, 0.3], [0, 0.5, 0]]), enabled=True,
                           length=0.5, radius=0.05, color=(1, 0, 0), material="flat")
    ps.look_at((0.5, 0.3, 3), (0.5, 0, 0))
    np.save(sys.argv[1], ps.screenshot_to_buffer(transparent_bg=True))
    """
)


def test_arrows_match_polyscope(tmp_path):
    pytest.importorskip("polyscope")
    out = tmp_path / "polyscope.npy"
    proc = subprocess.run([sys.executable, "-c", POLYSCOPE_SCRIPT, str(out)],
                          capture_output=True, text=True, timeout=120)
    if proc.returncode != 0 or not out.exists():
        pytest.skip(f"polyscope could not render headless here: {proc.stderr[-400:]}")
    ps.set_window_size(192, 128)
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.array([[0, 0, 0], [1, 0, 0.0]]), radius=0.0001)
    pc.add_vector_quantity("v", np.array([[1.0, 0, 0.3], [0, 0.5, 0]]), enabled=True,
                           length=0.5, radius=0.05, color=RED, material="flat")
    ps.look_at((0.5, 0.3, 3), (0.5, 0, 0))
    a, b = _red(ps.screenshot_to_buffer()), _red(np.load(out))
    iou = (a & b).sum() / (a | b).sum()
    assert a.sum() > 80 and iou > 0.95, f"arrows overlap only {iou:.3f}"


def test_four_symmetric_arrows(offscreen_128):
    px = _ortho_front()
    quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float) * 0.9
    mesh = ps.register_surface_mesh("m", quad, [[0, 1, 2, 3]], color=(0.8, 0.8, 0.8),
                                    material="flat")
    mesh.add_tangent_vector_quantity("cross", [[0.6, 0.0]], n_sym=4, defined_on="faces",
                                     vectortype="ambient", radius=0.02, color=RED,
                                     material="flat", enabled=True)
    mask = _red(ps.screenshot_to_buffer())
    reach = int(0.5 * px)  # well out on each arm, and well short of the tips at 0.6
    assert mask[62:66, 64 + reach].any() and mask[62:66, 63 - reach].any()
    assert mask[63 - reach, 62:66].any() and mask[64 + reach, 62:66].any()
    # Nothing along the diagonals.
    d = int(0.3 * px)
    assert not mask[64 + d - 2:64 + d + 2, 64 + d - 2:64 + d + 2].any()


def test_one_form_of_dx_draws_arrows_along_plus_x(offscreen_256):
    px = _ortho_front()
    n = 4
    xs, ys = np.meshgrid(np.linspace(-1.2, 1.2, n), np.linspace(-1.2, 1.2, n))
    verts = np.stack([xs.ravel(), ys.ravel(), np.zeros(n * n)], axis=1)
    faces = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i]
             for j in range(n - 1) for i in range(n - 1)]
    mesh = ps.register_surface_mesh("g", verts, faces, color=(0.8, 0.8, 0.8), material="flat")
    e = mesh.edges
    values = verts[e[:, 1], 0] - verts[e[:, 0], 0]
    q = mesh.add_one_form_vector_quantity("dx", values, np.ones(len(e), bool), enabled=True,
                                          length=0.15, radius=0.01, color=RED, material="flat")
    np.testing.assert_allclose(q.vectors, np.tile([1, 0, 0], (9, 1)), atol=1e-5)
    mask = _red(ps.screenshot_to_buffer())
    arm = int(0.15 * LS * px)
    for c in mesh.element_positions("faces"):
        col, row = int(128 + c[0] * px), int(128 - c[1] * px)
        window = mask[row - 3:row + 4]
        assert window[:, col + 2:col + arm - 2].any(axis=0).all()  # the arrow, to the right
        assert not window[:, col - arm:col - 2].any()  # nothing to the left


@pytest.mark.parametrize("loc", ["vertices", "faces"])
def test_mesh_vectors_render_at_their_anchors(offscreen_128, loc):
    px = _ortho_front()
    quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float) * 0.8
    mesh = ps.register_surface_mesh("m", quad, [[0, 1, 2], [0, 2, 3]], color=(0.8, 0.8, 0.8),
                                    material="flat")
    n = 4 if loc == "vertices" else 2
    mesh.add_vector_quantity("up", np.tile([0, 0.25, 0], (n, 1)), defined_on=loc,
                             vectortype="ambient", radius=0.01, color=RED, material="flat",
                             enabled=True)
    mask = _red(ps.screenshot_to_buffer())
    for p in mesh.element_positions(loc):
        col, row = int(128 // 2 + p[0] * px), int(128 // 2 - p[1] * px)
        assert mask[row - int(0.2 * px):row - 1, col - 1:col + 2].any()


def test_vectors_on_curve_network_nodes(offscreen_128):
    _ortho_front()
    net = ps.register_curve_network("c", np.array([[-0.5, 0, 0], [0.5, 0, 0]]), "line",
                                    radius=0.001)
    net.add_vector_quantity("v", [[0, 0.5, 0], [0, -0.5, 0]], vectortype="ambient",
                            radius=0.01, color=RED, material="flat", enabled=True)
    mask = _red(ps.screenshot_to_buffer())
    assert mask[:60, 40:50].any() and mask[68:, 78:88].any()


def test_flat_material_shows_the_color_exactly(offscreen_128):
    _ortho_front()
    pc = _hidden_point([[0, 0, 0]])
    pc.add_vector_quantity("v", [[1.0, 0, 0]], vectortype="ambient", radius=0.05,
                           color=(0.2, 0.4, 0.8), material="flat", enabled=True)
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 80, :3], (51, 102, 204), atol=1)


def test_baked_matcaps_match_the_four_layer_blend(offscreen_128, monkeypatch):
    """Arrows, plain point clouds, tubes and meshes blend their matcap once; the pixels
    stay the same."""
    _ortho_front()
    ps.look_at((1.0, 2.0, 4.0), (0.4, 0, 0))
    pc = ps.register_point_cloud("p", [[0, 0, 0], [0.8, 0.6, 0]], radius=0.1,
                                 color=(0.3, 0.7, 0.4))
    cn = ps.register_curve_network("c", [[-0.4, -0.5, 0], [0.9, -0.6, 0.3]], [[0, 1]],
                                   radius=0.06, color=(0.8, 0.3, 0.6))
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=0.3)
    mesh = ps.register_surface_mesh("m", sphere.vertices + [-0.3, 0.5, -0.5], sphere.faces,
                                    color=(0.2, 0.5, 0.9), back_face_policy="identical")
    pc.add_vector_quantity("v", [[1.0, 0, 0], [0, 0, 1.0]], vectortype="ambient",
                           radius=0.1, color=(0.9, 0.5, 0.2), enabled=True)
    import sciscope.render.resources as resources

    monkeypatch.setattr(resources, "BAKE_MIN_ELEMENTS", 0)  # bake even these two elements
    baked = ps.screenshot_to_buffer().astype(int)
    renderers = get_engine().frame_graph.renderers
    assert pc.quantities["v"] and renderers[id(pc)]._matcap_baked
    assert renderers[id(cn)]._matcap_baked and renderers[id(mesh)]._matcap_baked
    shared = get_engine().shared
    monkeypatch.setattr(shared, "bake_matcaps", False)  # as on a GPU adapter
    blended = ps.screenshot_to_buffer().astype(int)
    assert not renderers[id(cn)]._matcap_baked and not renderers[id(mesh)]._matcap_baked
    assert not renderers[id(pc)]._matcap_baked
    assert (baked[..., 3] > 0).sum() > 500
    assert np.abs(baked - blended).max() <= 1


def test_matcaps_are_baked_on_cpu_adapters_only():
    from sciscope.render.device import get_device

    assert get_engine().shared.bake_matcaps == get_device().software


def test_depth_against_a_mesh(offscreen_128):
    _ortho_front()
    wall = np.array([[-1, -1, 0.2], [1, -1, 0.2], [1, 1, 0.2], [-1, 1, 0.2]])
    ps.register_surface_mesh("wall", wall, [[0, 1, 2, 3]], color=(0.8, 0.8, 0.8))
    pc = _hidden_point([[0, 0, 0], [0, 0, 0.5]])
    pc.add_vector_quantity("v", [[0.6, 0, 0], [-0.6, 0, 0]], vectortype="ambient",
                           radius=0.02, color=RED, material="flat", enabled=True)
    mask = _red(ps.screenshot_to_buffer())
    assert not mask[:, 70:].any()  # behind the wall
    assert mask[:, 20:58].any()  # in front of it


def test_transform_and_transparency_of_the_structure(offscreen_128):
    px = _ortho_front()
    pc = _hidden_point([[0, 0, 0]])
    pc.add_vector_quantity("v", [[0.5, 0, 0]], vectortype="ambient", radius=0.05,
                           color=RED, material="flat", enabled=True)
    before = _columns(_red(ps.screenshot_to_buffer()))
    pc.translate((-0.5, 0.0, 0.0))
    after = _columns(_red(ps.screenshot_to_buffer()))
    assert before.min() - after.min() == pytest.approx(0.5 * px, abs=1.0)
    pc.set_transparency(0.5)
    img = ps.screenshot_to_buffer(transparent_bg=True)
    assert 100 <= img[64, after.min() + 8, 3] <= 160


def test_hidden_with_the_quantity_or_the_structure(offscreen_128):
    _ortho_front()
    pc = _hidden_point([[0, 0, 0]])
    q = pc.add_vector_quantity("v", [[0.5, 0, 0]], vectortype="ambient", radius=0.05,
                               color=RED, material="flat", enabled=True)
    assert _red(ps.screenshot_to_buffer()).any()
    q.set_enabled(False)
    assert not _red(ps.screenshot_to_buffer()).any()
    q.set_enabled(True)
    pc.set_enabled(False)
    assert not _red(ps.screenshot_to_buffer()).any()


def test_updates_upload_only_what_changed(offscreen_128):
    _ortho_front()
    pc = _hidden_point([[0, 0, 0]])
    q = pc.add_vector_quantity("v", [[0.5, 0, 0]], vectortype="ambient", radius=0.05,
                               color=RED, material="flat", enabled=True)
    before = _red(ps.screenshot_to_buffer())
    drawer = get_engine().frame_graph.renderers[id(pc)].drawers[id(q)]
    uploads, binds = drawer.stats["data_uploads"], drawer.stats["bind_group_builds"]
    ps.screenshot_to_buffer()
    q.set_color((1.0, 0.1, 0.1))
    ps.screenshot_to_buffer()
    assert drawer.stats["data_uploads"] == uploads
    q.update_values([[-0.5, 0, 0]])
    flipped = _red(ps.screenshot_to_buffer())
    assert drawer.stats["data_uploads"] == uploads + 1
    assert _columns(flipped).max() < _columns(before).min() + 2
    pc.update_point_positions([[0.0, 0.5, 0.0]])
    moved = _red(ps.screenshot_to_buffer())
    assert drawer.stats["data_uploads"] == uploads + 2
    assert np.nonzero(moved.any(axis=1))[0].max() < 64 - 10
    assert drawer.stats["bind_group_builds"] <= binds + 1  # same buffers throughout


def test_large_quantities_are_split_across_bindings(offscreen_128, monkeypatch):
    rng = np.random.default_rng(2)
    pts, vecs = rng.normal(size=(3000, 3)), rng.normal(size=(3000, 3))

    def render():
        ps.remove_all_structures()
        reset_palette()
        pc = ps.register_point_cloud("p", pts)
        pc.add_vector_quantity("v", vecs, enabled=True, radius=0.01)
        return pc, ps.screenshot_to_buffer()

    _, whole = render()
    monkeypatch.setattr(vector_render, "binding_limit", lambda: 12 * 64 * 5)
    pc, split = render()
    drawer = next(iter(get_engine().frame_graph.renderers[id(pc)].drawers.values()))
    assert len(drawer.chunks) == math.ceil(3000 / 320)
    np.testing.assert_array_equal(split, whole)


def test_symmetric_copies_split_across_bindings(offscreen_128, monkeypatch):
    quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    faces = [[0, 1, 2], [0, 2, 3]]

    def render():
        ps.remove_all_structures()
        reset_palette()
        m = ps.register_surface_mesh("m", quad, faces)
        m.add_tangent_vector_quantity("t", [[0.5, 0.2]] * 4, n_sym=4, enabled=True,
                                      vectortype="ambient", radius=0.01)
        return ps.screenshot_to_buffer()

    whole = render()
    monkeypatch.setattr(vector_render, "binding_limit", lambda: 12 * 4 * 64)
    np.testing.assert_array_equal(render(), whole)
    assert vector_render.anchor_chunks(1000, 4, 12 * 4 * 64) == [
        (a, min(64, 1000 - a)) for a in range(0, 1000, 64)]
