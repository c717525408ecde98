"""Surface meshes drawn indexed (each vertex shaded once) or per triangle corner: one picture."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

import sciscope as ps
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render


def _sphere():
    m = trimesh.creation.icosphere(subdivisions=3)
    return np.asarray(m.vertices), np.asarray(m.faces)


def _renderer(mesh):
    return next(r for r in get_engine().frame_graph.renderers.values()
                if r.structure is mesh)


def _shot(mesh, name, values, defined_on):
    mesh.add_scalar_quantity(name, values, defined_on=defined_on, enabled=True,
                             isolines_enabled=True)
    before = _renderer(mesh).stats["indexed_draws"] if name != "first" else 0
    img = ps.screenshot_to_buffer()
    return img, _renderer(mesh).stats["indexed_draws"] - before


def test_vertex_values_draw_indexed_like_their_corner_values(offscreen_128):
    """Vertex values take the indexed draw, the same values on corners the per-corner
    draw; both shade the same surface, so the pictures agree."""
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts, faces)
    ps.look_at((0.3, 0.4, 3.0), (0, 0, 0))
    z = verts[:, 2]
    ps.screenshot_to_buffer()  # creates the renderer
    by_vertex, indexed = _shot(mesh, "z", z, "vertices")
    by_corner, indexed_after = _shot(mesh, "zc", z[faces.reshape(-1)], "corners")
    assert indexed == 1 and indexed_after == 0
    assert (by_vertex[..., 3] > 0).sum() > 3000  # the sphere is in view
    np.testing.assert_array_equal(by_vertex, by_corner)


@pytest.mark.parametrize("style", ["checker", "grid", "local_check", "local_rad"])
def test_vertex_parameterizations_draw_indexed_like_their_corner_ones(offscreen_128, style):
    """A parameterization by vertex interpolates its UVs like vertex values: the indexed
    draw; by corner: the per-corner draw. Same UVs, same pattern, same picture."""
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts, faces)
    ps.look_at((0.3, 0.4, 3.0), (0, 0, 0))
    ps.screenshot_to_buffer()
    r = _renderer(mesh)
    uv = 3.0 * verts[:, :2]
    n = r.stats["indexed_draws"]
    mesh.add_parameterization_quantity("uv", uv, enabled=True, viz_style=style)
    by_vertex = ps.screenshot_to_buffer()
    assert r.stats["indexed_draws"] == n + 1
    mesh.add_parameterization_quantity("uvc", uv[faces.reshape(-1)], defined_on="corners",
                                       enabled=True, viz_style=style)
    by_corner = ps.screenshot_to_buffer()
    assert r.stats["indexed_draws"] == n + 1
    rgb = by_vertex[..., :3].astype(int)
    assert np.ptp(rgb[by_vertex[..., 3] > 0], axis=0).max() > 60  # a pattern, not one color
    assert np.abs(rgb - by_corner[..., :3]).max() <= 1


def test_checker_islands_read_their_labels_per_face(offscreen_128):
    """Island colors are read by face: that parameterization draws per corner, and the
    labels show (two islands, two base colors)."""
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts, faces)
    ps.look_at((0.3, 0.4, 3.0), (0, 0, 0))
    q = mesh.add_parameterization_quantity("uv", 3.0 * verts[:, :2], enabled=True)
    plain = ps.screenshot_to_buffer()
    r = _renderer(mesh)
    n = r.stats["indexed_draws"]
    q.set_island_labels((verts[faces[:, 0], 0] > 0).astype(int))
    q.set_viz_style("checker_islands")
    islands = ps.screenshot_to_buffer()
    assert r.stats["indexed_draws"] == n
    assert np.abs(islands.astype(int) - plain.astype(int)).max() > 50
    q.set_viz_style("checker")
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), plain)
    assert r.stats["indexed_draws"] == n + 1


def test_wireframe_and_pick_use_the_per_corner_draw(offscreen_128):
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.screenshot_to_buffer()
    r = _renderer(mesh)
    n = r.stats["indexed_draws"]
    ps.screenshot_to_buffer()
    assert r.stats["indexed_draws"] == n + 1
    # Indexed draws read no per-triangle topology: it reaches the GPU with the first draw
    # per corner, and a triangle mesh's corner, face and halfedge ids are not even made.
    assert "tri_vertices" not in r.buffers
    assert not {"corners", "face"} & set(vars(mesh.triangulation))
    mesh.set_edge_width(1.0)
    wired = ps.screenshot_to_buffer()
    assert r.stats["indexed_draws"] == n + 1
    assert r.buffers["tri_vertices"].size >= faces.size * 4
    # A triangle mesh's wireframe reads the triangles' vertices alone: every side is an
    # edge, and a vertex scalar needs no corner or face ids.
    assert not {"tri_corners", "tri_face", "tri_halfedges"} & set(r.buffers)
    assert not {"corners", "face", "halfedge"} & set(vars(mesh.triangulation))
    mesh.set_edge_width(0.0)
    plain = ps.screenshot_to_buffer()
    assert r.stats["indexed_draws"] == n + 2
    assert np.abs(wired.astype(int) - plain.astype(int)).max() > 50  # the edges show
    # Picking needs barycentrics: the pick pass draws per corner and finds a face.
    result = ps.pick(screen_coords=(64, 64))
    assert result.is_hit and result.structure_name == "sphere"
    assert r.stats["indexed_draws"] == n + 2


SQUARES_V = np.array(
    [[-1, -0.5, 0], [0, -0.5, 0], [1, -0.5, 0], [-1, 0.5, 0], [0, 0.5, 0], [1, 0.5, 0]], float
)
SQUARES_F = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])


def test_categorical_and_isoline_switches_follow_the_quantity(offscreen_128):
    """The categorical lookup and the isolines are compiled in only for the quantities
    that use them; switching between such quantities redraws each one right."""
    from sciscope.core.colormaps import colormap_table

    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
    ps.set_ground_plane_mode("none")
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    table = np.round(colormap_table("viridis")[:, :3] * 255)
    mesh.add_scalar_quantity("c", np.array([0.0, 1.0]), defined_on="faces",
                             datatype="categorical", cmap="viridis", enabled=True)
    img = ps.screenshot_to_buffer()
    # Category 0 takes the first entry, category 1 the middle one (van der Corput order).
    np.testing.assert_allclose(img[64, 40, :3], table[0], atol=1)
    np.testing.assert_allclose(img[64, 88, :3], table[128], atol=1)
    # The same values as a standard scalar: the colormap's ends.
    mesh.add_scalar_quantity("s", np.array([0.0, 1.0]), defined_on="faces", enabled=True)
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 88, :3], table[255], atol=1)
    # Isolines on a vertex scalar darken every other band; off, the band is plain.
    x = (SQUARES_V[:, 0] + 1) / 2
    q = mesh.add_scalar_quantity("x", x, enabled=True, isolines_enabled=False)
    plain = ps.screenshot_to_buffer()
    q.set_isolines_enabled(True)
    striped = ps.screenshot_to_buffer()
    dark = striped[64, :, :3].astype(int).sum(-1) < plain[64, :, :3].astype(int).sum(-1) - 20
    assert 5 < dark.sum() < 120


@pytest.mark.parametrize("first", ["red", "blue"])
def test_batched_opaque_draws_keep_the_registration_order(offscreen_128, first):
    """Opaque draws replay from one bundle in order: of two coplanar squares the one drawn
    first keeps the pixels (depth test 'less'), also with a self-drawing quantity (vector
    arrows, drawn straight into the pass) between them."""
    colors = {"red": (1.0, 0.0, 0.0), "blue": (0.0, 0.0, 1.0)}
    order = [first, "blue" if first == "red" else "red"]
    for name in order:
        mesh = ps.register_surface_mesh(name, SQUARES_V, SQUARES_F, material="flat",
                                        color=colors[name])
        if name == first:
            mesh.add_vector_quantity("n", np.tile([0.0, 0.0, 1.0], (6, 1)), enabled=True,
                                     color=(0.0, 1.0, 0.0), radius=0.05, length=0.3)
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 40, :3], np.array(colors[first]) * 255, atol=2)
    rgb = img[..., :3].astype(int)
    green = (rgb[..., 1] > rgb[..., 0] + 40) & (rgb[..., 1] > rgb[..., 2] + 40)
    assert green.sum() > 4  # the arrows, seen end-on


def _configure(mesh, verts, faces, case):
    mesh.set_color((0.8, 0.5, 0.2))
    if case == "vertex scalar":
        mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    elif case == "face colors":
        mesh.add_color_quantity("c", np.abs(verts[faces[:, 0]]), defined_on="faces",
                                enabled=True)
    elif case == "vertex colors, flat shading":
        mesh.add_color_quantity("c", np.abs(verts), enabled=True)
        mesh.set_smooth_shade(False)
    elif case == "wireframe":
        mesh.set_edge_width(1.5)
    elif case == "parameterization":
        mesh.add_parameterization_quantity("uv", verts[:, :2], enabled=True)
    elif case == "sliced, vertex transparency":
        mesh.add_transparency_quantity("t", np.linspace(0.3, 1.0, len(verts)), enabled=True)


@pytest.mark.parametrize("case", ["vertex scalar", "face colors",
                                  "vertex colors, flat shading", "wireframe",
                                  "parameterization", "sliced, vertex transparency"])
def test_left_out_varyings_change_no_pixel(offscreen_128, monkeypatch, case):
    """Each draw passes only the varyings its fragments read (render/surface_mesh.py
    unread_varyings); the picture is the one drawn with all of them."""
    from sciscope.render import shader
    from sciscope.render.surface_mesh import SurfaceMeshRenderer

    verts, faces = _sphere()
    ps.look_at((0.3, 0.4, 3.0), (0, 0, 0))
    if case.startswith("sliced"):
        ps.add_scene_slice_plane().set_pose((0, 0, 0.2), (0, 0, 1))
        ps.set_transparency_mode("simple")
    mesh = ps.register_surface_mesh("lean", verts, faces)
    _configure(mesh, verts, faces, case)
    lean = ps.screenshot_to_buffer()
    variants = {entry for _, entry in shader._modules if entry.startswith("surface_mesh")}
    assert any("?" in entry for entry in variants)
    picked = ps.pick(screen_coords=(64, 64))
    ps.remove_all_structures()
    monkeypatch.setattr(SurfaceMeshRenderer, "shader_entry",
                        lambda self, *args: "surface_mesh.wgsl")
    mesh = ps.register_surface_mesh("lean", verts, faces)
    _configure(mesh, verts, faces, case)
    full = ps.screenshot_to_buffer()
    assert (full[..., 3] > 0).sum() > 3000
    assert np.abs(lean.astype(int) - full.astype(int)).max() <= 1
    again = ps.pick(screen_coords=(64, 64))
    assert (picked.is_hit, picked.local_index) == (again.is_hit, again.local_index)


def test_unread_varyings_by_draw():
    from sciscope.render.surface_mesh import unread_varyings

    scalar = {"QUANTITY_KIND": 1, "QUANTITY_LOCATION": 0, "ALPHA_LOCATION": 0,
              "SMOOTH": True, "SLICED": False, "MATERIAL_FLAT": False}
    assert unread_varyings("opaque", scalar, indexed=True) == [
        "NO_VIEW_POS", "NO_TRIANGLE", "NO_RGBA", "NO_UV", "NO_ALPHA"]
    flat_sliced = {**scalar, "SMOOTH": False, "SLICED": True, "QUANTITY_LOCATION": 1}
    assert unread_varyings("opaque", flat_sliced, indexed=False) == [
        "NO_NORMAL", "NO_VALUE", "NO_RGBA", "NO_UV", "NO_ALPHA"]
    assert unread_varyings("pick", scalar, indexed=False) == [
        "NO_NORMAL", "NO_VALUE", "NO_RGBA", "NO_UV", "NO_ALPHA"]
    corner_alpha = {**scalar, "ALPHA_LOCATION": 3, "QUANTITY_KIND": 2}
    assert "NO_ALPHA" not in unread_varyings("transparent", corner_alpha, indexed=False)
    assert "NO_RGBA" not in unread_varyings("transparent", corner_alpha, indexed=False)
