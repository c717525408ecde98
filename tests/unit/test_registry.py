"""Registry and the public register/get/has/remove functions; scene extents."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene

TWO_POINTS = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])
TRI_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
TRI_F = [[0, 1, 2]]


# --- register / get / has / remove ------------------------------------------------------


def test_register_and_get():
    pc = ps.register_point_cloud("pc", TWO_POINTS)
    assert isinstance(pc, ps.PointCloud)
    assert ps.has_point_cloud("pc")
    assert ps.get_point_cloud("pc") is pc
    mesh = ps.register_surface_mesh("mesh", TRI_V, TRI_F)
    assert isinstance(mesh, ps.SurfaceMesh)
    assert ps.has_surface_mesh("mesh")
    assert ps.get_surface_mesh("mesh") is mesh
    assert set(ps.get_all_structures()) == {pc, mesh}


def test_has_is_false_for_unknown_names_and_other_types():
    ps.register_point_cloud("pc", TWO_POINTS)
    assert not ps.has_point_cloud("nope")
    assert not ps.has_surface_mesh("pc")


def test_get_unknown_raises_value_error():
    with pytest.raises(ValueError, match="'nope'"):
        ps.get_point_cloud("nope")
    with pytest.raises(ValueError):
        ps.get_surface_mesh("nope")


def test_bad_names_raise_type_error():
    with pytest.raises(TypeError, match="'name'"):
        ps.register_point_cloud("", TWO_POINTS)
    with pytest.raises(TypeError, match="'name'"):
        ps.register_point_cloud(3, TWO_POINTS)
    with pytest.raises(TypeError, match="'name'"):
        ps.has_point_cloud(None)
    assert len(ps.get_all_structures()) == 0


def test_registering_the_same_name_replaces():
    old = ps.register_point_cloud("pc", TWO_POINTS)
    new = ps.register_point_cloud("pc", np.zeros((5, 3)))
    assert ps.get_point_cloud("pc") is new
    assert ps.get_point_cloud("pc").n_points() == 5
    assert ps.get_all_structures() == [new]
    assert old._registry is None
    # the replaced object is no longer in the scene: removing it touches nothing
    old.remove()
    assert ps.has_point_cloud("pc")


def test_registering_again_keeps_the_colors_and_what_the_user_set():
    """Registered again under its name (a script's per-frame loop), a structure keeps its
    palette color and the options set on it, unless the call passes them."""
    first = ps.register_point_cloud("pc", TWO_POINTS)
    first.set_radius(0.02)
    first.set_material("wax")
    first.add_scalar_quantity("r", np.ones(2))
    first.set_point_radius_quantity("r")
    again = ps.register_point_cloud("pc", np.zeros((5, 3)))
    assert again.options.radius_quantity is None  # names a quantity the new one lacks
    assert again.get_color() == first.get_color()
    assert again.options.radius == first.options.radius and again.get_material() == "wax"
    red = ps.register_point_cloud("pc", TWO_POINTS, color=(1.0, 0.0, 0.0), material="clay")
    assert red.get_color() == (1.0, 0.0, 0.0) and red.get_material() == "clay"
    assert red.options.radius == first.options.radius
    mesh = ps.register_surface_mesh("m", TRI_V, TRI_F)
    same = ps.register_surface_mesh("m", TRI_V, TRI_F)
    assert same.get_color() == mesh.get_color()
    assert same.options.back_face_color == mesh.options.back_face_color
    green = ps.register_surface_mesh("m", TRI_V, TRI_F, color=(0.0, 1.0, 0.0))
    assert green.options.back_face_color == (1.0, 0.0, 1.0)  # derived from the new color
    ps.remove_point_cloud("pc")
    fresh = ps.register_point_cloud("pc", TWO_POINTS)  # nothing left to keep
    assert fresh.get_color() != first.get_color() and fresh.get_material() == "clay"


def test_same_name_in_two_types_coexists():
    pc = ps.register_point_cloud("x", TWO_POINTS)
    mesh = ps.register_surface_mesh("x", TRI_V, TRI_F)
    assert ps.get_point_cloud("x") is pc
    assert ps.get_surface_mesh("x") is mesh
    assert len(ps.get_all_structures()) == 2
    ps.remove_point_cloud("x")
    assert not ps.has_point_cloud("x")
    assert ps.get_surface_mesh("x") is mesh


def test_remove_functions():
    ps.register_point_cloud("a", TWO_POINTS)
    ps.register_point_cloud("b", TWO_POINTS)
    ps.remove_point_cloud("a")
    assert not ps.has_point_cloud("a") and ps.has_point_cloud("b")
    with pytest.raises(ValueError, match="'a'"):
        ps.remove_point_cloud("a")
    ps.remove_point_cloud("a", error_if_absent=False)
    ps.register_surface_mesh("m", TRI_V, TRI_F)
    ps.remove_surface_mesh("m")
    assert not ps.has_surface_mesh("m")


def test_structure_remove_method():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    pc.remove()
    assert not ps.has_point_cloud("a")
    assert ps.get_all_structures() == []


def test_remove_all_structures():
    ps.register_point_cloud("a", TWO_POINTS)
    ps.register_surface_mesh("m", TRI_V, TRI_F)
    ps.remove_all_structures()
    assert ps.get_all_structures() == []
    assert not ps.has_point_cloud("a") and not ps.has_surface_mesh("m")
    assert ps.get_length_scale() == pytest.approx(2.0 * math.sqrt(3.0))


def test_registry_version_changes():
    v0 = scene.registry.version
    pc = ps.register_point_cloud("a", TWO_POINTS)
    v1 = scene.registry.version
    assert v1 > v0
    pc.translate((1.0, 0.0, 0.0))
    assert scene.registry.version > v1


def test_bad_register_leaves_scene_unchanged():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    version = scene.registry.version
    with pytest.raises(ValueError, match="'points'"):
        ps.register_point_cloud("a", np.zeros((3, 4)))
    with pytest.raises(TypeError, match="bogus"):
        ps.register_point_cloud("a", TWO_POINTS, bogus=1)
    with pytest.raises(ValueError, match="'mode'"):
        ps.register_point_cloud("a", TWO_POINTS, point_render_mode="disk")
    with pytest.raises(ValueError, match="'color'"):
        ps.register_point_cloud("a", TWO_POINTS, color=(2.0, 0.0, 0.0))
    with pytest.raises(ValueError):
        ps.register_point_cloud("a", TWO_POINTS, material="chrome")
    with pytest.raises(TypeError, match="transform"):
        ps.register_point_cloud("a", TWO_POINTS, transform=np.eye(4))
    assert ps.get_point_cloud("a") is pc
    assert scene.registry.version == version
    assert ps.get_all_structures() == [pc]


def test_register_options_are_applied():
    pc = ps.register_point_cloud(
        "a", TWO_POINTS, enabled=False, radius=0.01, point_render_mode="quad",
        color=(1.0, 0.0, 0.0), material="wax", transparency=0.5,
    )  # fmt: skip
    assert not pc.is_enabled()
    assert pc.options.radius.value == 0.01 and pc.options.radius.relative
    assert pc.get_point_render_mode() == "quad"
    assert pc.get_color() == (1.0, 0.0, 0.0)
    assert pc.get_material() == "wax"
    assert pc.get_transparency() == 0.5
    mesh = ps.register_surface_mesh(
        "m", TRI_V, TRI_F, edge_color=(0.0, 1.0, 0.0), smooth_shade=True, edge_width=2.0,
        back_face_policy="cull", back_face_color=(0.0, 0.0, 1.0),
    )  # fmt: skip
    assert mesh.get_edge_color() == (0.0, 1.0, 0.0)
    assert mesh.get_smooth_shade() is True
    assert mesh.get_edge_width() == 2.0
    assert mesh.get_back_face_policy() == "cull"
    assert mesh.get_back_face_color() == (0.0, 0.0, 1.0)


def test_none_options_keep_defaults():
    pc = ps.register_point_cloud("a", TWO_POINTS, radius=None, enabled=None, color=None)
    assert pc.is_enabled()
    assert pc.options.radius.value == 0.005


# --- extents ------------------------------------------------------------------------------


def test_bbox_and_length_scale_of_two_points():
    ps.register_point_cloud("a", TWO_POINTS)
    low, high = ps.get_bounding_box()
    np.testing.assert_array_equal(low, [0, 0, 0])
    np.testing.assert_array_equal(high, [1, 2, 3])
    assert ps.get_length_scale() == pytest.approx(math.sqrt(14.0))


def test_length_scale_is_twice_the_radius_from_bbox_center_not_the_diagonal():
    # bbox [0,2]^2 x {0}: diagonal 2*sqrt(2); farthest point from center (1,1,0) is at sqrt(2)
    pts = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, 1.0, 0.0]])
    pc = ps.register_point_cloud("a", pts)
    assert pc.length_scale() == pytest.approx(2.0 * math.sqrt(2.0))
    # a point cloud clustered near one corner: radius from the bbox center, not the mean
    pts2 = np.array([[0.0, 0.0, 0.0]] * 10 + [[4.0, 0.0, 0.0]])
    assert ps.register_point_cloud("b", pts2).length_scale() == pytest.approx(4.0)


def test_scene_length_scale_is_max_of_structures_bbox_is_union():
    ps.register_point_cloud("a", TWO_POINTS)
    ps.register_point_cloud("far", np.array([[10.0, 0.0, 0.0]]))
    assert ps.get_length_scale() == pytest.approx(3.741657, abs=1e-6)
    low, high = ps.get_bounding_box()
    np.testing.assert_array_equal(low, [0, 0, 0])
    np.testing.assert_array_equal(high, [10, 2, 3])


def test_extents_follow_point_updates():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    pc.update_point_positions(TWO_POINTS * 2.0)
    assert ps.get_length_scale() == pytest.approx(2.0 * math.sqrt(14.0))
    np.testing.assert_array_equal(ps.get_bounding_box()[1], [2, 4, 6])


def test_structure_extents_are_kept_until_the_positions_change(monkeypatch):
    from sciscope.structures import structure

    pts = np.random.default_rng(0).normal(size=(1000, 3))
    pc = ps.register_point_cloud("a", pts)
    ls, (low, high) = ps.get_length_scale(), ps.get_bounding_box()
    passes = []
    real = structure._extent_of
    monkeypatch.setattr(structure, "_extent_of", lambda a: passes.append(1) or real(a))
    pc.add_scalar_quantity("x", pts[:, 0])  # re-frames the scene, same positions
    assert ps.get_length_scale() == ls
    np.testing.assert_array_equal(ps.get_bounding_box()[1], high)
    assert passes == []
    pc.update_point_positions(pts * 3.0)
    ps.reset_camera_to_home_view()
    assert ps.get_length_scale() == pytest.approx(3.0 * ls, rel=1e-6)
    np.testing.assert_allclose(ps.get_bounding_box()[0], 3.0 * low, rtol=1e-6)
    assert passes == [1]


def test_extents_after_removal():
    ps.register_point_cloud("a", TWO_POINTS)
    big = ps.register_point_cloud("b", TWO_POINTS * 10.0)
    assert ps.get_length_scale() == pytest.approx(10.0 * math.sqrt(14.0))
    big.remove()
    assert ps.get_length_scale() == pytest.approx(math.sqrt(14.0))


def test_translate_shifts_bbox_not_length_scale():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    pc.translate((10.0, 0.0, 0.0))
    low, high = ps.get_bounding_box()
    np.testing.assert_allclose(low, [10, 0, 0])
    np.testing.assert_allclose(high, [11, 2, 3])
    assert ps.get_length_scale() == pytest.approx(3.741657, abs=1e-6)
    np.testing.assert_allclose(pc.get_position(), [10, 0, 0])


def test_uniform_scale_two_doubles_bbox_and_length_scale():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    t = np.diag([2.0, 2.0, 2.0, 1.0])
    pc.set_transform(t)
    low, high = ps.get_bounding_box()
    np.testing.assert_allclose(low, [0, 0, 0])
    np.testing.assert_allclose(high, [2, 4, 6])
    assert ps.get_length_scale() == pytest.approx(7.483, abs=1e-3)
    np.testing.assert_array_equal(pc.get_transform(), t)


def test_center_bounding_box_matches_polyscope():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    pc.center_bounding_box()
    np.testing.assert_allclose(pc.get_transform()[:3, 3], [-0.5, -1.0, -1.5])
    np.testing.assert_allclose(pc.get_transform()[:3, :3], np.eye(3))
    low, high = ps.get_bounding_box()
    np.testing.assert_allclose(low, [-0.5, -1.0, -1.5])
    np.testing.assert_allclose(high, [0.5, 1.0, 1.5])


def test_rescale_to_unit_matches_polyscope():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    pc.rescale_to_unit()
    np.testing.assert_allclose(pc.get_transform()[:3, :3], 0.267261 * np.eye(3), atol=1e-6)
    np.testing.assert_allclose(pc.get_transform()[:3, 3], 0.0)
    assert pc.length_scale() == pytest.approx(1.0)
    assert ps.get_length_scale() == pytest.approx(1.0)


def test_reset_transform_and_set_position():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    pc.set_position((1.0, 2.0, 3.0))
    np.testing.assert_allclose(pc.get_position(), [1, 2, 3])
    np.testing.assert_allclose(ps.get_bounding_box()[0], [1, 2, 3])
    pc.reset_transform()
    np.testing.assert_array_equal(pc.get_transform(), np.eye(4))
    np.testing.assert_array_equal(ps.get_bounding_box()[0], [0, 0, 0])


def test_bad_transforms_raise_and_leave_transform():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    pc.translate((1.0, 0.0, 0.0))
    before = pc.get_transform()
    with pytest.raises(ValueError, match="'transform'"):
        pc.set_transform(np.eye(3))
    with pytest.raises(ValueError, match="'transform'"):
        pc.set_transform(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="'transform'"):
        pc.set_transform(np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="'vec'"):
        pc.translate((1.0, 2.0))
    with pytest.raises(ValueError, match="'position'"):
        pc.set_position((1.0, np.inf, 0.0))
    np.testing.assert_array_equal(pc.get_transform(), before)


def test_get_transform_returns_a_copy():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    t = pc.get_transform()
    t[0, 3] = 99.0
    assert pc.get_transform()[0, 3] == 0.0


def test_set_transform_keeps_its_own_copy():
    pc = ps.register_point_cloud("a", TWO_POINTS)
    mine = np.eye(4)
    mine[0, 3] = 2.0
    pc.set_transform(mine)
    mine[0, 3] = 99.0  # the caller's matrix changes later: the structure's does not
    assert pc.get_transform()[0, 3] == 2.0
    np.testing.assert_allclose(ps.get_bounding_box()[0][0], 2.0 + TWO_POINTS[:, 0].min())


def test_user_length_scale_and_bbox():
    ps.register_point_cloud("a", TWO_POINTS)
    ps.set_automatically_compute_scene_extents(False)
    ps.set_length_scale(5.0)
    ps.set_bounding_box((-1.0, -1.0, -1.0), (2.0, 2.0, 2.0))
    assert ps.get_length_scale() == 5.0
    np.testing.assert_array_equal(ps.get_bounding_box()[0], [-1, -1, -1])
    np.testing.assert_array_equal(ps.get_bounding_box()[1], [2, 2, 2])
    with pytest.raises(ValueError, match="'length_scale'"):
        ps.set_length_scale(0.0)
    with pytest.raises(ValueError, match="'low'"):
        ps.set_bounding_box((3.0, 0.0, 0.0), (2.0, 2.0, 2.0))
    assert ps.get_length_scale() == 5.0
    ps.set_automatically_compute_scene_extents(True)
    assert ps.get_length_scale() == pytest.approx(math.sqrt(14.0))


def test_scene_extents_of_many_transformed_structures_match_their_points():
    """The scene box holds every transformed point and is the union of the structure
    boxes; the length scale is the largest structure's: twice its object-space radius
    about its box center, times the transform's volume factor."""
    rng = np.random.default_rng(3)
    world, scales = [], []
    for i in range(40):
        pts = rng.normal(size=(int(rng.integers(1, 300)), 3))
        pc = ps.register_point_cloud(f"c{i}", pts)
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        m = np.eye(4)
        m[:3, :3] = q * rng.uniform(0.5, 2.0)
        m[:3, 3] = rng.normal(size=3) * 5
        pc.set_transform(m)
        world.append(pts @ m[:3, :3].T + m[:3, 3])
        radius = np.linalg.norm(pts - (pts.min(0) + pts.max(0)) / 2, axis=1).max()
        scales.append(2 * radius * abs(np.linalg.det(m[:3, :3])) ** (1 / 3))
    ps.register_point_cloud("empty", np.zeros((0, 3))).set_position((100.0, 0.0, 0.0))
    low, high = ps.get_bounding_box()
    pts = np.concatenate(world)
    assert np.all(pts >= low - 1e-9) and np.all(pts <= high + 1e-9)
    assert high[0] == pytest.approx(100.0)  # the empty cloud sits at its origin
    lows = [s.bounding_box()[0] for s in ps.get_all_structures()]
    np.testing.assert_array_equal(low, np.min(lows, axis=0))
    assert ps.get_length_scale() == pytest.approx(max(scales), rel=1e-6)  # float32 points


def test_segment_extents_over_several_chunks():
    from sciscope.core.bounds import SEGMENT_ROWS, segment_extents

    rng = np.random.default_rng(5)
    counts = np.array([1, 3, SEGMENT_ROWS + 17, 250, *rng.integers(1, 900, 40), 2])
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    points = rng.normal(size=(int(counts.sum()), 3)) * rng.uniform(0.1, 50, (counts.sum(), 1))
    low, high, reach = segment_extents(points, starts, counts)
    for k, (a, n) in enumerate(zip(starts, counts, strict=True)):
        part = points[a:a + n]
        center = (part.min(0) + part.max(0)) / 2
        np.testing.assert_array_equal(low[k], part.min(0))
        np.testing.assert_array_equal(high[k], part.max(0))
        assert reach[k] == pytest.approx(np.linalg.norm(part - center, axis=1).max(), rel=1e-12)


def test_extents_of_many_new_structures_equal_their_own():
    from sciscope.core.bounds import EXTENT_SLOT, object_extents

    rng = np.random.default_rng(4)
    arrays = [rng.normal(size=(n, 3)) * rng.uniform(0.1, 10) + rng.normal(size=3) * 5
              for n in (1, 2, 7, 100, 4_096, 5_000)]
    arrays.append(rng.normal(size=(50, 3)).astype(np.float32))
    clouds = [ps.register_point_cloud(f"c{i}", a) for i, a in enumerate(arrays)]
    mesh = ps.register_surface_mesh("m", TRI_V, TRI_F)
    structures = [*clouds, mesh]
    together = object_extents(structures)
    for s, extent in zip(structures, together, strict=True):
        setattr(s, EXTENT_SLOT, None)  # one by one, from scratch
        alone = s.object_extent()
        np.testing.assert_array_equal(extent[0], alone[0])
        np.testing.assert_array_equal(extent[1], alone[1])
        assert extent[2] == alone[2]
    # Kept: asked again, the same results, without computing them again.
    again = object_extents(structures)
    assert all(a is b for a, b in zip(again, object_extents(structures), strict=True))
    low, high, _ = scene.extents()
    every = np.concatenate([*arrays, TRI_V])
    np.testing.assert_allclose(low, every.min(axis=0))
    np.testing.assert_allclose(high, every.max(axis=0))


def test_world_extents_of_moved_and_turned_objects_match_their_transformed_corners():
    """Objects only moved (most of them) take the shortcut; turned and scaled ones have
    their corners transformed; both give the boxes of the eight corners, and the length
    scale grows with the volume factor."""
    from sciscope.core.bounds import world_extents

    rng = np.random.default_rng(4)
    extents, transforms = [], []
    for i in range(12):
        low = rng.normal(size=3)
        extents.append(None if i == 5 else (low, low + rng.random(3) * 2, float(rng.random())))
        m = np.eye(4)
        m[:3, 3] = rng.normal(size=3)
        if i % 3 == 0:  # turned and scaled
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            m[:3, :3] = 2.0 * q
        transforms.append(m)
    lows, highs, scales = world_extents(extents, transforms)
    for i, (extent, m) in enumerate(zip(extents, transforms, strict=True)):
        if extent is None:  # an object without positions sits at its origin
            np.testing.assert_array_equal(lows[i], m[:3, 3])
            np.testing.assert_array_equal(highs[i], m[:3, 3])
            continue
        low, high, radius = extent
        corners = np.array([[(high if bit else low)[k] for k, bit in enumerate(pick)]
                            for pick in np.ndindex(2, 2, 2)])
        world = corners @ m[:3, :3].T + m[:3, 3]
        np.testing.assert_allclose(lows[i], world.min(axis=0), rtol=0, atol=1e-12)
        np.testing.assert_allclose(highs[i], world.max(axis=0), rtol=0, atol=1e-12)
        expected = 2.0 * radius * (2.0 if i % 3 == 0 else 1.0)
        assert scales[i] == pytest.approx(expected)


def test_quantity_hosts_follow_quantities_and_visibility():
    """The cached host lists: every structure holding quantities, and the shown ones; both
    follow a quantity added, a structure hidden and a structure removed."""
    a = ps.register_point_cloud("a", TWO_POINTS)
    b = ps.register_point_cloud("b", TWO_POINTS)
    assert scene.quantity_hosts() == [] and scene.visible_quantity_hosts() == []
    a.add_scalar_quantity("s", [0.0, 1.0])
    assert scene.quantity_hosts() == [a] and scene.visible_quantity_hosts() == [a]
    b.add_scalar_quantity("s", [0.0, 1.0])
    a.set_enabled(False)
    assert scene.quantity_hosts() == [a, b] and scene.visible_quantity_hosts() == [b]
    ps.remove_point_cloud("b")
    assert scene.quantity_hosts() == [a] and scene.visible_quantity_hosts() == []


def test_by_type_lists_each_type_in_registration_order():
    ps.register_point_cloud("b", TWO_POINTS)
    ps.register_surface_mesh("m", TRI_V, TRI_F)
    ps.register_point_cloud("a", TWO_POINTS)
    ps.register_point_cloud("b", TWO_POINTS)  # replaced: keeps its place
    groups = scene.registry.by_type()
    assert list(groups) == ["Point Cloud", "Surface Mesh"]
    assert [s.name for s in groups["Point Cloud"]] == ["b", "a"]
    ps.remove_surface_mesh("m")
    assert list(scene.registry.by_type()) == ["Point Cloud"]
