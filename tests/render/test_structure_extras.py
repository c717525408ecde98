"""Rendered behaviour of the methods every structure has: render images on a structure,
and a scalar quantity set as per-element transparency."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

pytestmark = pytest.mark.render

SIZE = 64
C = SIZE // 2


@pytest.fixture
def view():
    ps.set_window_size(SIZE, SIZE)
    ps.set_ground_plane_mode("none")
    ps.set_background_color((0.0, 0.0, 1.0))


def _shot():
    return ps.screenshot_to_buffer(transparent_bg=False)[..., :3].astype(int)


def test_render_image_on_a_structure_follows_it(view):
    pc = ps.register_point_cloud("far", np.array([[5.0, 5.0, 5.0]]))
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    red = np.zeros((SIZE, SIZE, 3))
    red[..., 0] = 1.0
    pc.add_raw_color_render_image_quantity("plane", np.full((SIZE, SIZE), 5.0), red,
                                           enabled=True)
    assert tuple(_shot()[C, C]) == (255, 0, 0)
    pc.set_enabled(False)  # shown with its structure only
    assert tuple(_shot()[C, C]) == (0, 0, 255)
    pc.set_enabled(True)
    group = ps.create_group("g")
    pc.add_to_group("g")
    group.set_enabled(False)
    assert tuple(_shot()[C, C]) == (0, 0, 255)
    group.set_enabled(True)
    assert tuple(_shot()[C, C]) == (255, 0, 0)
    ps.remove_point_cloud("far")  # removed with it
    assert tuple(_shot()[C, C]) == (0, 0, 255)


def test_scalar_transparency_on_points(view):
    pc = ps.register_point_cloud("p", np.array([[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0]]),
                                 material="flat", color=(1.0, 0.0, 0.0))
    pc.set_radius(0.3, relative=False)
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    pc.add_scalar_quantity("a", np.array([1.0, 0.25]))
    x_left, x_right = C - 10, C + 10
    before = _shot()
    assert tuple(before[C, x_right]) == (255, 0, 0)
    pc.set_transparency_quantity("a")
    img = _shot()
    assert tuple(img[C, x_left]) == (255, 0, 0)  # alpha 1: opaque
    r, g, b = img[C, x_right]
    # alpha 0.25 over blue, blended in linear light: 0.25 red, 0.75 blue
    assert abs(r - 137) <= 3 and g == 0 and abs(b - 225) <= 3
    pc.clear_transparency_quantity()
    assert tuple(_shot()[C, x_right]) == (255, 0, 0)


def test_scalar_transparency_on_mesh_faces(view):
    v = np.array([[-1.0, -1.0, 0.0], [0.0, -1.0, 0.0], [1.0, -1.0, 0.0],
                  [-1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    f = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
    m = ps.register_surface_mesh("m", v, f, material="flat", color=(1.0, 0.0, 0.0))
    ps.look_at((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
    m.add_scalar_quantity("a", np.array([0.0, 1.0]), defined_on="faces")
    m.set_transparency_quantity("a")
    img = _shot()
    assert tuple(img[C, C - 10]) == (0, 0, 255)  # the left face is invisible
    assert tuple(img[C, C + 10]) == (255, 0, 0)


def test_point_parameterization_colors_each_point_by_its_uv(view):
    from .pixels import world_to_pixel

    pts = np.array([[-1.5, 0.0, 0.0], [-0.5, 0.0, 0.0], [0.5, 0.0, 0.0], [1.5, 0.0, 0.0]])
    pc = ps.register_point_cloud("p", pts, material="flat")
    pc.set_radius(0.3, relative=False)
    ps.set_window_size(96, 64)
    ps.look_at((0.0, 0.0, 4.0), (0.0, 0.0, 0.0))
    # checker cells of 0.02: (0.5, 0.5) and (0.5, 2.5) are even cells, (1.5, 0.5) odd
    uv = np.array([[0.01, 0.01], [0.03, 0.01], [0.04, 0.0], [0.01, 0.05]])
    q = pc.add_parameterization_quantity("uv", uv, enabled=True,
                                         checker_colors=((1, 0, 0), (0, 1, 0)))

    def colors():
        img = _shot()
        return [tuple(img[int(round(y)), int(round(x))])
                for x, y in (world_to_pixel(p) for p in pts)]

    got = colors()
    assert got[0] == (0, 255, 0) and got[1] == (255, 0, 0) and got[3] == (0, 255, 0)
    q.set_viz_style("grid")
    q.set_grid_colors(((1, 1, 1), (0, 0, 0)))
    got = colors()
    assert got[2] == (255, 255, 255)  # (2, 0) in cells: on a grid line
    assert got[0] == got[1] == got[3] == (0, 0, 0)
    q.set_enabled(False)
    assert colors()[0] == tuple(
        int(round(c * 255)) for c in pc.get_color())  # back to the base color


def test_mesh_selection_mode_restricts_what_a_click_picks(offscreen_128):
    from .pixels import world_to_pixel

    ps.set_ground_plane_mode("none")
    verts = np.array([(-1, -1, 0), (0, -1, 0), (0, 1, 0), (-1, 1, 0), (1, 0, 0)], float)
    mesh = ps.register_surface_mesh("m", verts, [[0, 1, 2, 3], [1, 4, 2]])
    ps.look_at((0.0, 0.0, 4.0), (0.0, 0.0, 0.0))
    near_vertex = world_to_pixel(verts[4] + (-0.08, 0.0, 0.0))
    on_edge = world_to_pixel((-0.97, 0.0, 0.0))
    inside = world_to_pixel((-0.6, -0.5, 0.0))  # in face 0, nearest vertex 0

    def kinds():
        return [(r.structure_data["element_type"], r.structure_data["index"], r.local_index)
                for r in (ps.pick(screen_coords=p) for p in (near_vertex, on_edge, inside))]

    assert mesh.get_selection_mode() == "auto"
    auto = kinds()
    assert auto[0] == ("vertex", 4, 4) and auto[1][0] == "edge" and auto[2] == ("face", 0, 5)
    mesh.set_selection_mode("faces_only")
    assert kinds() == [("face", 1, 6), ("face", 0, 5), ("face", 0, 5)]
    mesh.set_selection_mode("vertices_only")
    got = kinds()
    assert got[0] == ("vertex", 4, 4) and got[2] == ("vertex", 0, 0)
    assert got[1][0] == "vertex" and got[1][1] in (0, 3)
    with pytest.raises(ValueError, match="'val'"):
        mesh.set_selection_mode("edges_only")
    assert mesh.get_selection_mode() == "vertices_only"


def _red(px) -> bool:
    r, g, b = (int(c) for c in px[:3])
    return r > 150 and g < 60 and b < 60


def test_sparse_grid_wireframe_mode_draws_the_cell_edges(view):
    from .pixels import world_to_pixel

    ps.set_window_size(96, 96)
    ps.set_background_color((1.0, 1.0, 1.0))
    g = ps.register_sparse_volume_grid("g", (-0.5, -0.5, -0.5), 1.0, [[0, 0, 0]],
                                       color=(0.0, 1.0, 0.0), material="flat")
    ps.look_at((0.0, 0.0, 4.0), (0.0, 0.0, 0.0))
    g.add_scalar_quantity("s", np.array([1.0]), enabled=True)
    center = world_to_pixel((0.0, 0.0, 0.5))
    edge = world_to_pixel((0.0, -0.5, 0.5))  # middle of the front bottom edge
    x, y = (int(round(v)) for v in center)
    ex, ey = (int(round(v)) for v in edge)
    img = _shot()
    assert tuple(img[y, x]) != (255, 255, 255)  # the cube's face
    g.set_render_mode("wireframe")
    g.set_wireframe_color((1.0, 0.0, 0.0))
    img = _shot()
    assert tuple(img[y, x]) == (255, 255, 255)  # seen through: only edges are drawn
    assert _red(img[ey, ex]) and _red(img[ey - 1, ex])
    thin = int(sum(_red(p) for p in img[:, ex]))
    g.set_wireframe_radius(3.0)
    thick = int(sum(_red(p) for p in _shot()[:, ex]))
    assert thick > 2 * thin > 0  # the tubes follow the radius
    r = ps.pick(screen_coords=center)  # clicks still pick the cell
    assert r.structure_name == "g" and r.structure_data["element_type"] == "cell"
    g.set_wireframe_radius(1.0)
    moved = g.vertices + np.array([0.0, 0.3, 0.0])
    g.update_vertex_positions(moved)
    img = _shot()
    assert not _red(img[ey, ex])  # the wireframe follows the moved vertices
    x2, y2 = (int(round(v)) for v in world_to_pixel((0.0, -0.2, 0.5)))
    assert _red(img[y2, x2])
    g.update_vertex_positions(moved - np.array([0.0, 0.3, 0.0]))
    g.set_render_mode("gridcube")
    assert tuple(_shot()[y, x]) != (255, 255, 255)


def test_structure_image_gets_a_window_of_its_own():
    from sciscope.ui import current_layer

    ps.set_window_size(480, 320)
    ps.set_background_color((1.0, 1.0, 1.0))
    pc = ps.register_point_cloud("pts", np.zeros((2, 3)))
    red = np.zeros((16, 16, 3))
    red[..., 0] = 1.0
    pc.add_color_image_quantity("photo", red, enabled=True)
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    rects = current_layer().image_windows.image_rects
    x0, y0, x1, y1 = (int(round(v)) for v in rects["photo##Point Cloud/pts"])
    inside = img[y0 + 2:y1 - 2, x0 + 2:x1 - 2, :3].astype(int)
    assert inside.size and np.all(inside[..., 0] > 200) and np.all(inside[..., 1:] < 40)
    pc.get_quantity("photo").set_enabled(False)
    ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert "photo##Point Cloud/pts" not in current_layer().image_windows.image_rects
