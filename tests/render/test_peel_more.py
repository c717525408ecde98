"""Transparency beyond structures: mode 'none' with transparency quantities, curve network
transparency quantities, render images and the ground in 'pretty' peeling."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene
from sciscope.render.engine import get_engine

from .pixels import linear_of_srgb, srgb_u8_of_linear, world_to_pixel

pytestmark = pytest.mark.render

WHITE = np.array([255.0] * 3)


def _over(front, back, alpha: float) -> np.ndarray:
    """sRGB bytes of ``front`` with opacity ``alpha`` over ``back`` (blended linearly)."""
    lin = alpha * linear_of_srgb(np.asarray(front) / 255) + \
        (1 - alpha) * linear_of_srgb(np.asarray(back) / 255)
    return srgb_u8_of_linear(lin)


def _shot(transparent_bg: bool = False) -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=transparent_bg).astype(float)


def _front_view() -> None:
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 4), (0, 0, 0))


# --- transparency mode 'none' ---------------------------------------------------------------
@pytest.mark.parametrize("kind", ["points", "mesh"])
def test_mode_none_draws_transparency_quantities_opaque(offscreen_128, kind):
    if kind == "points":
        s = ps.register_point_cloud("s", np.array([[0.0, 0.0, 0.0]]), radius=0.4,
                                    material="flat", color=(1, 0, 0))
        s.set_radius(0.4, relative=False)
    else:
        v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
        s = ps.register_surface_mesh("s", v, [[0, 1, 2], [0, 2, 3]], material="flat",
                                     color=(1, 0, 0))
    _front_view()
    opaque = _shot(True)[64, 64]
    s.add_transparency_quantity("a", np.full(1 if kind == "points" else 4, 0.3),
                                enabled=True)
    assert ps.get_transparency_mode() == "pretty"
    blended = _shot(True)[64, 64]
    assert abs(blended[3] - 0.3 * 255) <= 3  # 'pretty': 30 % covered
    ps.set_transparency_mode("none")
    flat = _shot(True)[64, 64]
    assert np.abs(flat - opaque).max() <= 1  # fully covered, the same red
    ps.set_transparency_mode("simple")
    assert abs(_shot(True)[64, 64, 3] - 0.3 * 255) <= 3


# --- curve networks -------------------------------------------------------------------------
def _curve(alpha_on: str, values) -> ps.CurveNetwork:
    nodes = np.array([[-1.2, 0, 0], [0, 0, 0], [1.2, 0, 0]], float)
    cn = ps.register_curve_network("c", nodes, "line", material="flat", color=(0, 0, 1))
    cn.set_radius(0.15, relative=False)
    cn.add_transparency_quantity("a", values, defined_on=alpha_on, enabled=True)
    ps.set_view_projection_mode("orthographic")
    _front_view()
    return cn


def test_curve_edge_transparency_quantity(offscreen_128):
    _curve("edges", [0.25, 1.0])
    img = _shot(True)
    row = img[64, :, 3]
    covered = np.flatnonzero(row > 0)
    left, right = covered.min(), covered.max()
    # The left edge is a quarter opaque, the right one opaque; the end node spheres (seen
    # past the tube ends) take the opacity of their one edge.
    assert abs(row[left + (64 - left) // 2] - 0.25 * 255) <= 3
    assert row[64 + (right - 64) // 2] >= 254
    assert abs(row[left + 2] - 0.25 * 255) <= 3
    assert row[right - 2] >= 254
    assert img[64, 64 + (right - 64) // 2, 2] > 200  # still the blue color
    # Mode 'none': all of it opaque; 'simple' blends as 'pretty' does for one structure.
    ps.set_transparency_mode("none")
    assert (_shot(True)[64, left + 1:right, 3] >= 254).all()
    ps.set_transparency_mode("simple")
    assert abs(_shot(True)[64, left + (64 - left) // 2, 3] - 0.25 * 255) <= 3


def test_curve_edge_transparency_on_joints_is_the_incident_mean(offscreen_128):
    nodes = np.array([[-1, -1, 0], [0, 0, 0], [1, -1, 0], [1, 1, 0]], float)
    cn = ps.register_curve_network("v", nodes, np.array([[0, 1], [1, 2]]), material="flat")
    cn.set_radius(0.15, relative=False)
    cn.add_transparency_quantity("a", [0.2, 0.6], defined_on="edges", enabled=True)
    ps.set_view_projection_mode("orthographic")
    _front_view()
    img = _shot(True)
    # Above the joint of the V only its node sphere is drawn: the mean of its two edges.
    top = np.flatnonzero(img[:64, 64, 3] > 0).min()
    assert abs(img[top + 2, 64, 3] - 0.4 * 255) <= 3
    # Node 3 has no edge: its sphere is opaque.
    right = np.flatnonzero(img[:64, :, 3].max(axis=0) > 0).max()
    assert img[:64, right - 3, 3].max() >= 254


def test_curve_node_transparency_interpolates_along_edges(offscreen_128):
    _curve("nodes", [0.0, 1.0, 0.2])
    img = _shot(True)
    row = img[64, :, 3]
    covered = np.flatnonzero(row > 0)
    left, right = covered.min() - 1, covered.max()
    # Node spheres: 0 (invisible), 1, 0.2; along each edge the opacity is interpolated.
    quarter = int(round(left + (64 - left) * 0.5))
    assert abs(row[quarter] - 0.5 * 255) <= 12
    assert row[64] >= 254
    assert abs(row[right - 2] - 0.2 * 255) <= 4
    assert row[left:quarter].mean() < row[quarter:64].mean()


def test_curve_transparency_quantity_rejects_bad_values():
    cn = ps.register_curve_network("c", np.eye(3), "line")
    with pytest.raises(ValueError):
        cn.add_transparency_quantity("t", np.ones(3), defined_on="edges")
    with pytest.raises(ValueError):
        cn.add_transparency_quantity("t", [0.5, 2.0, 1.0])
    assert not cn.has_quantity("t")


# --- vector arrows in the ground passes -----------------------------------------------------
def _pixel_of(world) -> tuple[int, int]:
    """(row, column) of a world point in the current view."""
    x, y = world_to_pixel(world)
    return int(y), int(x)


def _arrows_over_ground(mode: str, with_vectors: bool) -> np.ndarray:
    ps.remove_all_structures()
    pts = np.array([[-0.8, 0.0, z] for z in np.linspace(-0.3, 0.3, 8)])
    pc = ps.register_point_cloud("p", pts)
    pc.set_radius(0.01, relative=False)
    if with_vectors:  # long sideways arrows, far past the points
        pc.add_vector_quantity("v", np.tile([1.6, 0.0, 0.0], (8, 1)), vectortype="ambient",
                               enabled=True, radius=0.06, color=(1, 0, 0), material="flat")
        pc.get_quantity("v").set_radius(0.06, relative=False)
    ps.set_ground_plane_mode(mode)
    ps.set_ground_plane_height_mode("manual")
    ps.set_ground_plane_height(-0.5)
    ps.look_at((1.5, 3.0, 2.5), (0.0, -0.5, 0.0))
    return _shot(mode == "shadow_only")


def test_vector_arrows_cast_ground_shadows(offscreen_128):
    bare = _arrows_over_ground("shadow_only", False)
    arrows = _arrows_over_ground("shadow_only", True)
    r, c = _pixel_of((0.4, -0.5, 0.0))  # the ground under the middle of the arrows
    assert bare[r, c, 3] == 0  # no shadow without the vector quantity
    assert arrows[r, c, 3] > 30 and arrows[r, c, :3].max() < 10
    far = _pixel_of((0.4, -0.5, 1.5))  # beside the arrows: no shadow
    assert arrows[far[0], far[1], 3] == 0


def test_vector_arrows_show_in_the_ground_reflection(offscreen_128):
    bare = _arrows_over_ground("tile_reflection", False)
    arrows = _arrows_over_ground("tile_reflection", True)
    # The arrows' mirror image, below the ground: the tile tinted red.
    r, c = _pixel_of((0.4, -1.0, 0.0))
    tint = lambda img: img[r - 1:r + 2, c - 1:c + 2].mean(axis=(0, 1))  # noqa: E731
    t_bare, t_arrows = tint(bare), tint(arrows)
    assert t_arrows[0] - t_arrows[2] > t_bare[0] - t_bare[2] + 10


# --- render images and the ground in 'pretty' -----------------------------------------------
def _plane(name: str, z: float, color, alpha: float) -> ps.SurfaceMesh:
    v = np.array([[-1, -1, z], [1, -1, z], [1, 1, z], [-1, 1, z]], float)
    m = ps.register_surface_mesh(name, v, [[0, 1, 2], [0, 2, 3]], material="flat",
                                 color=color)
    m.set_transparency(alpha)
    return m


def _image_plane(z: float, alpha: float, color=(1.0, 0.0, 0.0)):
    """A raw-color render image of the plane z = ``z``, seen from the current camera."""
    rays = ps.get_view_camera_parameters().generate_camera_rays((128, 128))
    eye_z = ps.get_view_camera_parameters().get_position()[2]
    depth = (z - eye_z) / rays[..., 2]
    q = ps.add_raw_color_render_image_quantity("img", depth, np.tile(color, (128, 128, 1)),
                                               enabled=True)
    q.set_transparency(alpha)
    return q


@pytest.fixture
def no_floating():
    yield
    ps.remove_all_floating_quantities()


def _image_and_mesh(image_z: float, mode: str) -> np.ndarray:
    ps.remove_all_structures()
    ps.remove_all_floating_quantities()
    _plane("m", 0.0, (0, 1, 0), 0.5)
    _front_view()
    _image_plane(image_z, 0.5)
    ps.set_transparency_mode(mode)
    return _shot()[64, 64, :3]


def test_pretty_peels_render_images_with_structures(offscreen_128, no_floating):
    front = _image_and_mesh(1.0, "pretty")  # red image in front of the green mesh
    back = _image_and_mesh(-1.0, "pretty")
    # Behind the mesh the order is unambiguous for 'simple' too: both agree.
    assert np.abs(back - _image_and_mesh(-1.0, "simple")).max() <= 2
    # Front to back: half of the first, then half of the second, then the background. In
    # front, the mesh shows through the image (not hidden behind the image's depth).
    red, green = (255, 0, 0), (0, 255, 0)
    assert np.abs(front - _over(red, _over(green, WHITE, 0.5), 0.5)).max() <= 6
    assert np.abs(back - _over(green, _over(red, WHITE, 0.5), 0.5)).max() <= 6
    assert front[0] > back[0] + 20 and back[1] > front[1] + 20
    got = _image_and_mesh(1.0, "none")  # the mesh drawn opaque: no white behind it
    assert got[1] > 150 and got[2] < 30


def test_translucent_render_image_and_the_ground_in_depth_order(offscreen_128, no_floating):
    ps.register_point_cloud("anchor", np.array([[-1.0, -0.2, -1.0], [1.0, -0.2, 1.0]]),
                            radius=0.001)
    ps.set_ground_plane_mode("tile")
    ps.set_ground_plane_height_mode("manual")
    ps.set_ground_plane_height(-0.5)
    ps.look_at((0.0, 1.0, 4.0), (0.0, -0.5, 0.0))
    # Row 84 sees the ground beyond z = 1.5; row 124 sees it before (nearer the eye).
    behind, before = (84, 70), (124, 70)
    ground = _shot()
    assert ground[behind][:3].max() < 230 and ground[before][:3].max() < 230  # gray tile
    _image_plane(1.5, 0.5, (0.0, 0.0, 1.0))  # covers the whole view
    shown = {}
    for mode in ("pretty", "simple"):
        ps.set_transparency_mode(mode)
        shown[mode] = _shot()
    got = shown["pretty"]
    # The ground behind the image shows through it, as 'simple' draws it too.
    assert np.abs(got[behind] - shown["simple"][behind]).max() <= 2
    blue = (0, 0, 255)
    assert np.abs(got[behind][:3] - _over(blue, ground[behind][:3], 0.5)).max() <= 6
    assert np.abs(got[behind][:3] - _over(blue, WHITE, 0.5)).max() > 20
    # Nearer than the image, the (opaque) ground hides it in 'pretty'.
    assert np.abs(got[before] - ground[before]).max() <= 2


def _mesh_and_ground(height: float, mode: str, alpha: float = 0.5) -> np.ndarray:
    ps.remove_all_structures()
    v = np.array([[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1]], float)
    m = ps.register_surface_mesh("m", v, [[0, 1, 2], [0, 2, 3]], material="flat",
                                 color=(1, 0, 0))
    m.set_transparency(alpha)
    ps.set_ground_plane_mode("tile")
    ps.set_ground_plane_height_mode("manual")
    ps.set_ground_plane_height(height)
    ps.set_transparency_mode(mode)
    ps.look_at((0.0, 4.0, 0.5), (0.0, 0.0, 0.0))
    return _shot()[58, 58, :3]  # inside a tile, off the joints


def test_pretty_peels_the_ground_with_transparent_structures(offscreen_128):
    above = {mode: _mesh_and_ground(-0.5, mode) for mode in ("pretty", "simple")}
    # The mesh above the ground: the tile shows through it, as 'simple' draws it too.
    assert np.abs(above["pretty"] - above["simple"]).max() <= 2
    tile = _mesh_and_ground(-0.5, "pretty", alpha=0.0)
    assert tile.max() < 230 and np.ptp(tile) <= 1  # gray
    red = _mesh_and_ground(-0.5, "pretty", alpha=1.0)
    assert np.abs(above["pretty"] - _over(red, tile, 0.5)).max() <= 6
    # Below the (opaque) middle of the ground the mesh is hidden in 'pretty'; 'simple'
    # draws it over the ground, which writes no depth.
    below = _mesh_and_ground(0.5, "pretty")
    assert np.abs(below - _mesh_and_ground(0.5, "pretty", alpha=0.0)).max() <= 2
    assert np.ptp(below) <= 1


@pytest.mark.parametrize("plane_in_front", [True, False])
def test_pretty_peels_a_drawn_slice_plane_in_depth_order(offscreen_128, plane_in_front):
    """A translucent drawn slice plane in front of (behind) a transparent square: the
    nearer one dominates the blend, whichever it is."""
    ps.set_ground_plane_mode("none")
    ps.set_transparency_mode("pretty")
    square = np.array([[-0.6, -0.6, 0.0], [0.6, -0.6, 0.0], [0.6, 0.6, 0.0],
                       [-0.6, 0.6, 0.0]])
    mesh = ps.register_surface_mesh("square", square, [[0, 1, 2, 3]], color=(1.0, 0.0, 0.0),
                                    material="flat")
    mesh.set_transparency(0.5)
    plane = ps.add_scene_slice_plane()
    # The plane keeps the side its normal points to: the square's side, either way.
    z = 0.5 if plane_in_front else -0.5
    plane.set_pose((0.0, 0.0, z), (0.0, 0.0, -1.0 if plane_in_front else 1.0))
    plane.set_draw_plane(True)
    plane.set_draw_widget(False)
    plane.set_color((0.0, 0.0, 1.0))
    plane.set_grid_line_color((0.0, 0.0, 1.0))  # one flat blue (the grid is dense here)
    plane.set_transparency(0.5)
    ps.look_at((0.0, 0.0, 4.0), (0.0, 0.0, 0.0))
    img = ps.screenshot_to_buffer(transparent_bg=False)
    r, _, b = img[64, 64, :3].astype(int)
    assert r > 60 and b > 60  # both are seen
    if plane_in_front:
        assert b > r + 20, (r, b)
    else:
        assert r > b + 20, (r, b)


# --- adaptive peeling ----------------------------------------------------------------------
def _all_passes_shot(peel) -> np.ndarray:
    """The frame with every pass drawn in one go (the layer count kept as it was)."""
    found, peel.adaptive = peel.layers_found, False
    try:
        img = _shot()
    finally:
        peel.adaptive, peel.layers_found = True, found
    assert peel.passes_drawn == ps.get_transparency_render_passes()
    return img


def test_peeling_stops_at_the_last_layer_with_the_same_picture(offscreen_128):
    """Each pass tells whether any pixel kept a second fragment: the pass of the last
    layer says no, so no pass is drawn to find an empty layer."""
    from sciscope.render.engine import get_engine

    peel = get_engine().frame_graph.peel
    _front_view()
    ps.set_transparency_mode("pretty")
    big = ps.register_surface_mesh("big", *_sphere_arrays(0.8), transparency=0.5,
                                   color=(1, 0, 0))
    full = _all_passes_shot(peel)
    peel.layers_found = None  # as in a new session (earlier tests peeled other scenes)
    first = _shot()  # the layers not known yet: a first chunk of two
    assert peel.layers_found == 2  # the sphere's front and back, nothing behind the back
    assert peel.passes_drawn == 2
    np.testing.assert_array_equal(first, full)
    again = _shot()
    assert peel.passes_drawn == 2
    np.testing.assert_array_equal(again, full)
    # A sphere inside adds two layers: the second pass finds more behind it, so two more
    # passes are drawn, and the picture shows both spheres.
    ps.register_surface_mesh("small", *_sphere_arrays(0.4), transparency=0.5, color=(0, 0, 1))
    grown = _shot()
    assert peel.passes_drawn == 4 and peel.layers_found == 4
    np.testing.assert_array_equal(grown, _all_passes_shot(peel))
    center, before = grown[64, 64], full[64, 64]
    assert center[2] - center[0] > before[2] - before[0] + 40  # bluer: the small one shows
    big.set_enabled(False)
    fewer = _shot()  # fewer layers than the last frame: one chunk
    assert peel.passes_drawn == 4 and peel.layers_found == 2
    np.testing.assert_array_equal(fewer, _all_passes_shot(peel))


def test_read_back_frames_peel_without_a_stop_once_the_layers_are_known(offscreen_128,
                                                                         monkeypatch):
    """A screenshot waits for the GPU anyway: once the layers are known it draws them in
    one submit and looks at the counts with the pixels; a frame that finds more layers
    behind is drawn again, with the picture of all passes."""
    from sciscope.render import peel as peel_module
    from sciscope.render.engine import get_engine

    monkeypatch.setattr(peel_module, "SUBMIT_EACH_LAYER", True)  # as on a GPU
    graph = get_engine().frame_graph
    peel = graph.peel
    submits = []
    submit = graph._submit
    monkeypatch.setattr(graph, "_submit", lambda encoder: (submits.append(1), submit(encoder)))
    _front_view()
    ps.set_transparency_mode("pretty")
    ps.register_surface_mesh("big", *_sphere_arrays(0.8), transparency=0.5, color=(1, 0, 0))
    peel.layers_found = None
    # Each layer goes in a submit of its own, the GPU drawing what came before it while
    # it is recorded; the frame's last submit holds the last layer and the readback.
    _shot()  # the layers not known: the scene, a layer and a look at its counts, the next
    assert len(submits) == 4 and peel.layers_found == 2  # and its look, the rest
    submits.clear()
    frames = graph.frames_rendered
    steady = _shot()  # the scene before the first layer, the first, the second and the end
    assert len(submits) == 3 and graph.frames_rendered == frames + 1
    assert peel.passes_drawn == 2 and peel.layers_found == 2
    np.testing.assert_array_equal(steady, _all_passes_shot(peel))
    # A sphere inside: the frame's second layer has more behind it, so the frame is drawn
    # again with the most layers there can be (four), without a stop again.
    ps.register_surface_mesh("small", *_sphere_arrays(0.4), transparency=0.5, color=(0, 0, 1))
    submits.clear()
    frames = graph.frames_rendered
    grown = _shot()
    assert graph.frames_rendered == frames + 2 and len(submits) == 3 + 5
    assert peel.passes_drawn == 4 and peel.layers_found == 4
    np.testing.assert_array_equal(grown, _all_passes_shot(peel))


def test_peeling_with_opaque_geometry_inside_the_layers(offscreen_128):
    """An opaque square through a transparent sphere hides the sphere's back half where
    it covers it: those fragments still count as kept in their pass (before the depth
    test), so peeling may draw one pass more, never one too few."""
    from sciscope.render.engine import get_engine

    peel = get_engine().frame_graph.peel
    _front_view()
    ps.set_transparency_mode("pretty")
    ps.register_surface_mesh("sphere", *_sphere_arrays(0.8), transparency=0.5, color=(1, 0, 0))
    square = np.array([[-0.5, -0.5, 0.0], [0.5, -0.5, 0.0], [0.5, 0.5, 0.0], [-0.5, 0.5, 0.0]])
    ps.register_surface_mesh("square", square, [[0, 1, 2, 3]], color=(0, 1, 0), material="flat")
    peel.layers_found = None
    adaptive = _shot()
    assert peel.layers_found == 2 and peel.passes_drawn <= 4
    np.testing.assert_array_equal(adaptive, _all_passes_shot(peel))
    # the square shows through the sphere's front, and not beside it
    assert adaptive[64, 64, 1] > adaptive[64, 42, 1] + 30
    assert adaptive[64, 42, 0] > adaptive[64, 42, 1] + 30


def _sphere_arrays(radius: float):
    import trimesh

    m = trimesh.creation.icosphere(subdivisions=3, radius=radius)
    return np.asarray(m.vertices), np.asarray(m.faces)


# --- the ground drawn under the layers --------------------------------------------------------
def _ground_passes(monkeypatch, peeled: bool) -> tuple[np.ndarray, int]:
    """A 'pretty' frame with the ground forced into the layers (``peeled``) or placed as
    the frame finds; its pixels and the layers it found."""
    from sciscope.render import ground as ground_module

    peel = get_engine().frame_graph.peel
    if peeled:
        monkeypatch.setattr(ground_module.GroundRenderer, "behind", lambda *a: False)
    peel.layers_found = None
    shot = _shot()
    monkeypatch.undo()
    return shot, peel.layers_found


def _ground_is_behind() -> bool:
    """What the frame graph's ground finds of the transparent structures drawn last."""
    graph = get_engine().frame_graph
    transparent = [r for r in graph.renderers.values() if r.is_transparent()]
    assert transparent
    frame = SimpleNamespace(scene=scene, length_scale=scene.length_scale)
    return graph.ground.behind(frame, transparent)


def test_a_ground_behind_everything_peeled_is_no_layer_and_the_same_picture(offscreen_128,
                                                                            monkeypatch):
    v, f = _sphere_arrays(0.6)
    m = ps.register_surface_mesh("ball", v, f, color=(0.2, 0.5, 0.9))
    m.set_transparency(0.5)
    c = ps.register_point_cloud("c", np.random.default_rng(1).uniform(-0.5, 0.5, (60, 3)))
    c.set_transparency(0.5)
    ps.register_curve_network("ring", [[-0.8, 0.0, 0.0], [0.0, 0.0, 0.8], [0.8, 0.0, 0.0]],
                              "line").set_transparency(0.5)
    ps.set_ground_plane_mode("tile")
    ps.look_at((0.0, 1.0, 3.0), (0.0, 0.0, 0.0))
    peeled, peeled_layers = _ground_passes(monkeypatch, peeled=True)
    under, under_layers = _ground_passes(monkeypatch, peeled=False)
    assert _ground_is_behind()
    assert np.abs(peeled - under).max() <= 1
    assert under_layers == peeled_layers - 1  # the ball's two sides, not the ground after
    assert np.abs(under[120, 64, :3] - 255).max() > 40  # the bottom rows show the ground


@pytest.mark.parametrize("reach", ["mesh below", "points' radius", "tubes' radius",
                                   "vectors"])
def test_the_ground_stays_a_layer_where_something_peeled_reaches_below_it(offscreen_128,
                                                                           monkeypatch, reach):
    ps.set_ground_plane_mode("tile")
    if reach == "mesh below":  # a wall standing half below a manual ground
        wall = ps.register_surface_mesh("wall", [[-1, -0.5, 0], [1, -0.5, 0], [1, 0.5, 0],
                                                 [-1, 0.5, 0]], [[0, 1, 2], [0, 2, 3]])
        wall.set_transparency(0.5)
        ps.set_ground_plane_height(0.0)
    elif reach == "tubes' radius":  # a thick tube along the bottom of its nodes' box
        tube = ps.register_curve_network("tube", [[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0],
                                                  [0.0, 0.6, 0.0]], "line")
        tube.set_radius(0.15, relative=False)
        tube.set_transparency(0.5)
    else:
        c = ps.register_point_cloud("c", [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0]])
        c.set_radius(0.2, relative=False)  # its spheres reach below their centers' box
        c.set_transparency(0.5)
        if reach == "vectors":  # tiny spheres, arrows down from them
            c.set_radius(1e-3, relative=False)
            c.add_vector_quantity("down", [[0, -1.0, 0], [0, -1.0, 0]], vectortype="ambient",
                                  enabled=True, radius=0.05)
    ps.look_at((0.0, 1.0, 3.0), (0.0, 0.0, 0.0))
    peeled, peeled_layers = _ground_passes(monkeypatch, peeled=True)
    found, found_layers = _ground_passes(monkeypatch, peeled=False)
    assert not _ground_is_behind()
    assert found_layers == peeled_layers
    assert np.abs(peeled - found).max() <= 1
