"""Methods every structure has: get_name, add_to_group, its transformation gizmo, image
quantities, and the scalar-as-transparency API of point clouds and meshes."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene
from sciscope.core.transformation_gizmo import TransformationGizmo
from sciscope.quantities.image import ColorImageQuantity, ScalarImageQuantity
from sciscope.ui.image_windows import image_quantities

TRI_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
TRI_F = np.array([[0, 1, 2], [1, 3, 2]])


def _all_structures():
    pts = np.random.default_rng(0).random((6, 3))
    return [
        ps.register_point_cloud("pc", pts),
        ps.register_surface_mesh("mesh", TRI_V, TRI_F),
        ps.register_curve_network("curve", pts, "line"),
        ps.register_volume_mesh("vol", TRI_V[[0, 1, 2]].tolist() + [[0, 0, 1.0]],
                                tets=[[0, 1, 2, 3]]),
        ps.register_volume_grid("grid", (3, 3, 3), (0, 0, 0), (1, 1, 1)),
        ps.register_sparse_volume_grid("sparse", (0, 0, 0), 0.1, [[0, 0, 0], [1, 0, 0]]),
        ps.register_camera_view("cam", ps.CameraParameters(
            ps.CameraIntrinsics(fov_vertical_deg=50, aspect=1.0),
            ps.CameraExtrinsics(root=(0, 0, 3), look_dir=(0, 0, -1), up_dir=(0, 1, 0)))),
    ]


def test_get_name_on_every_structure():
    for s in _all_structures():
        assert s.get_name() == s.name


def test_add_to_group_by_object_and_by_name():
    pc, mesh = _all_structures()[:2]
    group = ps.create_group("G")
    pc.add_to_group(group)
    mesh.add_to_group("G")
    assert group.child_structures() == [pc, mesh]
    group.set_enabled(False)  # the group now hides them
    assert not scene.visibility_rule()(pc)
    with pytest.raises(ValueError, match="'group': no group named 'H'"):
        pc.add_to_group("H")
    with pytest.raises(TypeError, match="'group'"):
        pc.add_to_group(3)
    assert group.child_structures() == [pc, mesh]


def test_transformation_gizmo_edits_the_structure():
    pc = _all_structures()[0]
    gz = pc.get_transformation_gizmo()
    assert isinstance(gz, TransformationGizmo)
    assert gz is pc.get_transformation_gizmo()
    assert not gz.get_enabled()
    gz.set_enabled(True)
    assert pc.get_transform_gizmo_enabled()
    gz.set_position((1.0, 2.0, 3.0))
    assert np.allclose(pc.get_position(), (1, 2, 3))
    mat = np.diag([2.0, 2.0, 2.0, 1.0])
    gz.set_transform(mat)
    assert np.allclose(pc.get_transform(), mat)
    pc.translate((1.0, 0.0, 0.0))
    assert np.allclose(gz.get_transform()[:3, 3], (1, 0, 0))
    with pytest.raises(ValueError, match="invertible"):
        gz.set_transform(np.zeros((4, 4)))
    assert np.allclose(pc.get_transform()[:3, 3], (1, 0, 0))
    gz.remove()
    assert not pc.get_transform_gizmo_enabled()
    assert gz.get_name() not in [g.get_name() for g in ps.get_all_transformation_gizmos()]


def test_image_quantities_belong_to_every_structure():
    rgb = np.zeros((4, 6, 3))
    depth = np.full((4, 6), 2.0)
    for s in _all_structures():
        s.add_color_image_quantity("c", rgb, enabled=True)
        s.add_color_alpha_image_quantity("ca", np.ones((4, 6, 4)))
        s.add_scalar_image_quantity("s", np.arange(24.0).reshape(4, 6), "lower_left")
        s.add_depth_render_image_quantity("d", depth, None, color=(1.0, 0.0, 0.0))
        s.add_color_render_image_quantity("cr", depth, np.ones((4, 6, 3)), rgb)
        s.add_scalar_render_image_quantity("sr", depth, np.ones((4, 6, 3)), depth)
        s.add_raw_color_render_image_quantity("rr", depth, rgb)
        s.add_raw_color_alpha_render_image_quantity("ra", depth, np.ones((4, 6, 4)))
        assert set(s.quantities) == {"c", "ca", "s", "d", "cr", "sr", "rr", "ra"}
        assert isinstance(s.get_quantity("c"), ColorImageQuantity)
        assert s.get_quantity("s").image_origin == "lower_left"
        assert s.get_quantity("s").values[0] == 18.0  # row 0 is the top row after flipping
        assert s.get_quantity("d").get_color() == (1.0, 0.0, 0.0)
        assert s.dominant_quantity() is None  # images do not color the structure
        assert not ps.has_floating_quantity("c")
    titles = [t for t, _ in image_quantities()]
    # a camera view's image is drawn on its frustum, not in a window, until asked for
    assert "c##Point Cloud/pc" in titles and "c##cam" not in titles
    ps.get_camera_view("cam").get_quantity("c").set_show_in_imgui_window(True)
    assert "c##cam" in [t for t, _ in image_quantities()]
    ps.remove_point_cloud("pc")
    assert "c##Point Cloud/pc" not in [t for t, _ in image_quantities()]


def test_image_quantity_errors_leave_the_structure_unchanged():
    pc = _all_structures()[0]
    with pytest.raises(ValueError):
        pc.add_color_image_quantity("c", np.ones((4, 4, 4)))
    with pytest.raises(ValueError, match="image_origin"):
        pc.add_scalar_image_quantity("s", np.ones((2, 2)), image_origin="middle")
    with pytest.raises(ValueError, match="depth_values"):
        pc.add_raw_color_render_image_quantity("r", np.ones((2, 3)), np.ones((2, 2, 3)))
    with pytest.raises(TypeError):
        pc.add_scalar_image_quantity("s", np.ones((2, 2)), bogus=1)
    assert dict(pc.quantities) == {}
    q = pc.add_scalar_image_quantity("s", np.ones((2, 2)), enabled=True, cmap="blues")
    assert isinstance(q, ScalarImageQuantity) and q.get_cmap() == "blues" and q.is_enabled()


@pytest.mark.parametrize("kind", ["points", "mesh"])
def test_set_transparency_quantity_uses_a_scalar(kind):
    if kind == "points":
        s = ps.register_point_cloud("p", np.zeros((4, 3)))
        loc = "points"
    else:
        s = ps.register_surface_mesh("m", TRI_V, TRI_F)
        loc = "vertices"
    assert ps.get_transparency_mode() == "none"
    s.add_scalar_quantity("alpha", np.array([0.0, 0.5, 1.0, 0.25]), defined_on=loc)
    s.add_scalar_quantity("big", np.array([0.0, 2.0, 1.0, 0.25]), defined_on=loc)
    s.add_color_quantity("col", np.ones((4, 3)), defined_on=loc)
    with pytest.raises(ValueError, match="no quantity named 'nope'"):
        s.set_transparency_quantity("nope")
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        s.set_transparency_quantity("big")
    with pytest.raises(ValueError, match="scalar quantity"):
        s.set_transparency_quantity("col")
    assert s.transparency_quantity() is None and s.get_transparency_quantity() is None
    s.set_transparency_quantity("alpha")
    assert s.transparency_quantity() is s.get_quantity("alpha")
    assert s.get_transparency_quantity() == "alpha"
    assert ps.get_transparency_mode() == "pretty"
    s.clear_transparency_quantity()
    assert s.transparency_quantity() is None
    # A transparency quantity and the scalar replace one another.
    tq = s.add_transparency_quantity("t", np.full(4, 0.5), defined_on=loc, enabled=True)
    s.set_transparency_quantity("alpha")
    assert not tq.is_enabled() and s.transparency_quantity().name == "alpha"
    tq.set_enabled(True)
    assert s.get_transparency_quantity() is None and s.transparency_quantity() is tq
    s.set_transparency_quantity("alpha")
    s.remove_quantity("alpha")
    assert s.get_transparency_quantity() is None and s.transparency_quantity() is None


def test_mesh_transparency_scalar_must_be_on_a_drawn_location():
    m = ps.register_surface_mesh("m", TRI_V, TRI_F)
    m.add_scalar_quantity("e", np.full(m.n_edges(), 0.5), defined_on="edges")
    with pytest.raises(ValueError, match="'vertices', 'faces', 'corners'"):
        m.set_transparency_quantity("e")
    m.add_scalar_quantity("f", np.array([0.2, 0.8]), defined_on="faces")
    m.set_transparency_quantity("f")
    assert m.transparency_quantity().defined_on == "faces"


def test_point_parameterization_options_and_errors():
    pc = ps.register_point_cloud("p", np.zeros((3, 3)))
    q = pc.add_parameterization_quantity("uv", np.zeros((3, 2)), "world", enabled=True,
                                         viz_style="local_check", checker_size=0.1)
    assert q.get_coords_type() == "world" and q.get_viz_style() == "local_check"
    assert q.get_checker_size() == 0.1 and q.defined_on == "points"
    assert pc.dominant_quantity() is q
    bad = [
        ({"viz_style": "checker_islands"}, ValueError, "checker_islands"),
        ({"island_labels": np.zeros(3)}, ValueError, "island_labels"),
        ({"create_curve_network_from_seams": "s"}, ValueError, "create_curve_network"),
        ({"viz_style": "stripes"}, ValueError, "viz_style"),
    ]
    for kwargs, err, match in bad:
        with pytest.raises(err, match=match):
            pc.add_parameterization_quantity("uv2", np.zeros((3, 2)), **kwargs)
    with pytest.raises(ValueError):
        pc.add_parameterization_quantity("uv2", np.zeros((4, 2)))
    with pytest.raises(ValueError, match="coords_type"):
        pc.add_parameterization_quantity("uv2", np.zeros((3, 2)), coords_type="polar")
    with pytest.raises(ValueError, match="no faces"):
        q.set_island_labels(np.zeros(3))
    assert set(pc.quantities) == {"uv"}


def test_set_all_permutations_sets_them_together():
    m = ps.register_surface_mesh("m", TRI_V, TRI_F)
    n_e, n_c = m.n_edges(), m.n_corners()
    edge_perm = np.arange(n_e)[::-1]
    corner_perm = np.roll(np.arange(n_c), 1)
    m.set_all_permutations(vertex_perm=np.arange(4), face_perm=[1, 0], edge_perm=edge_perm,
                           corner_perm=corner_perm, halfedge_perm=np.arange(n_c),
                           edge_perm_size=n_e + 2)
    assert np.array_equal(m.get_permutation("edges"), edge_perm)
    assert np.array_equal(m.get_permutation("corners"), corner_perm)
    assert m.get_permutation("vertices") is None  # checked, not used (as polyscope 2)
    # Edge values are now read in the user's order (of size n_e + 2).
    q = m.add_scalar_quantity("e", np.arange(n_e + 2.0), defined_on="edges")
    assert np.array_equal(q.values, np.arange(n_e + 2.0)[edge_perm])
    # A bad permutation leaves all of them as they were.
    with pytest.raises(ValueError, match="'halfedge_perm'"):
        m.set_all_permutations(edge_perm=np.arange(n_e), halfedge_perm=np.zeros(n_c))
    assert np.array_equal(m.get_permutation("edges"), edge_perm)
    with pytest.raises(ValueError, match="'vertex_perm'"):
        m.set_all_permutations(vertex_perm=[0, 0, 1, 2], edge_perm=np.arange(n_e))
    with pytest.raises(ValueError, match="'face_perm'"):
        m.set_all_permutations(face_perm=[0, 1, 2])
    assert np.array_equal(m.get_permutation("edges"), edge_perm)


def test_mark_elements_as_used_builds_their_ids():
    m = ps.register_surface_mesh("m", TRI_V, TRI_F)
    for name in ("_edges", "triangle_edges", "_halfedges", "triangulation"):
        assert name not in vars(m)
    assert m.mark_edges_as_used() is None
    assert "_edges" in vars(m) and "triangle_edges" in vars(m)
    assert m.mark_halfedges_as_used() is None and "_halfedges" in vars(m)
    assert m.mark_corners_as_used() is None and "triangulation" in vars(m)
    assert m.n_edges() == 5


def test_sparse_grid_render_mode_and_wireframe_options():
    g = ps.register_sparse_volume_grid("g", (0, 0, 0), (0.1, 0.2, 0.3),
                                       [[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert g.get_render_mode() == "gridcube"
    assert g.get_wireframe_color() == (0.0, 0.0, 0.0) and g.get_wireframe_radius() == 1.0
    g.set_render_mode("wireframe")
    g.set_wireframe_color((1.0, 0.5, 0.0))
    g.set_wireframe_radius(0.5)
    assert g.get_render_mode() == "wireframe"
    assert g.get_wireframe_color() == (1.0, 0.5, 0.0)
    assert g.wireframe_radius_object() == pytest.approx(0.04 * 0.1 * 0.5)
    for call, arg, match in ((g.set_render_mode, "cubes", "'mode'"),
                             (g.set_wireframe_radius, 0.0, "'val'"),
                             (g.set_wireframe_radius, "big", "'val'"),
                             (g.set_wireframe_color, (2.0, 0.0, 0.0), "'val'")):
        with pytest.raises((ValueError, TypeError), match=match):
            call(arg)
    assert (g.get_render_mode(), g.get_wireframe_radius()) == ("wireframe", 0.5)
    # three cells in an L: 3 * 12 edges less the 4 of each of the 2 shared faces
    edges = g.wireframe_edges()
    assert len({tuple(e) for e in edges.tolist()}) == len(edges) == 28
    lengths = np.linalg.norm(g.vertices[edges[:, 0]] - g.vertices[edges[:, 1]], axis=1)
    assert np.all(np.min(np.abs(lengths[:, None] - [0.1, 0.2, 0.3]), axis=1) < 1e-6)
