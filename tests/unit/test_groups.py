"""Groups: API, cascading enable, validation (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.groups import GroupRegistry, structure_visible
from sciscope.core.registry import Registry
from sciscope.core.scene import scene
from sciscope.structures import PointCloud

PTS = np.array([[0.0, 0, 0], [1, 2, 3]])


def _pc(name: str, offset=(0.0, 0.0, 0.0)) -> ps.PointCloud:
    return ps.register_point_cloud(name, PTS + np.asarray(offset))


def test_create_get_remove():
    g = ps.create_group("g")
    assert ps.get_group("g") is g and g.get_name() == "g" and ps.has_group("g")
    assert g.get_enabled() and g.get_show_child_details()
    assert not g.get_hide_descendants_from_structure_lists()
    with pytest.raises(ValueError, match="already exists"):
        ps.create_group("g")
    ps.remove_group("g")
    assert not ps.has_group("g")
    with pytest.raises(ValueError, match="no group named 'g'"):
        ps.get_group("g")
    with pytest.raises(ValueError, match="no group"):
        ps.remove_group("g")
    ps.remove_group("g", error_if_absent=False)
    ps.create_group("a"), ps.create_group("b")
    ps.remove_all_groups()
    assert len(scene.groups) == 0


def test_bad_names_and_types():
    with pytest.raises(TypeError, match="'name'"):
        ps.create_group("")
    with pytest.raises(TypeError, match="'name'"):
        ps.create_group(3)
    g = ps.create_group("g")
    with pytest.raises(ValueError, match="'child_group'"):  # no group of that name
        g.add_child_group("other")
    with pytest.raises(TypeError, match="'child_structure'"):
        g.add_child_structure("points")
    with pytest.raises(TypeError, match="'new_val'"):
        g.set_enabled("no")
    assert g.get_num_child_structures() == 0 and g.get_num_child_groups() == 0


def test_structure_from_another_registry_or_removed_is_rejected():
    g = ps.create_group("g")
    foreign = Registry().add(PointCloud("x", PTS))
    with pytest.raises(ValueError, match="not registered"):
        g.add_child_structure(foreign)
    pc = _pc("p")
    pc.remove()
    with pytest.raises(ValueError, match="not registered"):
        g.add_child_structure(pc)
    unregistered = PointCloud("loose", PTS)
    with pytest.raises(ValueError, match="not registered"):
        g.add_child_structure(unregistered)
    assert g.get_num_child_structures() == 0


def test_groups_of_another_scene_and_cycles_are_rejected():
    a, b, c = ps.create_group("a"), ps.create_group("b"), ps.create_group("c")
    other = GroupRegistry(Registry()).create("a")
    with pytest.raises(ValueError, match="not a group of this scene"):
        a.add_child_group(other)
    a.add_child_group(b)
    b.add_child_group(c)
    with pytest.raises(ValueError, match="ancestor"):
        c.add_child_group(a)
    with pytest.raises(ValueError, match="ancestor"):
        a.add_child_group(a)
    assert c.parent is b and b.parent is a and a.parent is None
    with pytest.raises(ValueError, match="not a child"):
        a.remove_child_group(c)


def test_cascading_enable_keeps_member_flags():
    outer, inner = ps.create_group("outer"), ps.create_group("inner")
    outer.add_child_group(inner)
    p, q, free = _pc("p"), _pc("q"), _pc("free")
    outer.add_child_structure(p)
    inner.add_child_structure(q)
    assert all(scene.is_visible(s) for s in (p, q, free))
    outer.set_enabled(False)
    assert not scene.is_visible(p) and not scene.is_visible(q) and scene.is_visible(free)
    assert p.is_enabled() and q.is_enabled()  # the members' own flags are untouched
    assert not inner.is_visible() and inner.get_enabled()
    outer.set_enabled(True)
    inner.set_enabled(False)
    assert scene.is_visible(p) and not scene.is_visible(q)
    inner.set_enabled(True)
    q.set_enabled(False)
    assert not scene.is_visible(q)  # a disabled structure stays hidden in an enabled group


def test_structure_in_two_groups_needs_both():
    a, b = ps.create_group("a"), ps.create_group("b")
    p = _pc("p")
    a.add_child_structure(p)
    b.add_child_structure(p)
    a.add_child_structure(p)  # adding twice is a no-op
    assert a.get_num_child_structures() == 1
    b.set_enabled(False)
    assert not structure_visible(p, scene.groups)
    b.remove_child_structure(p)
    assert scene.is_visible(p)
    with pytest.raises(ValueError, match="not in group"):
        b.remove_child_structure(p)


def test_member_counts_and_removal():
    outer, inner = ps.create_group("outer"), ps.create_group("inner")
    outer.add_child_group(inner)
    p, q = _pc("p"), _pc("q")
    outer.add_child_structure(p)
    inner.add_child_structure(p)
    inner.add_child_structure(q)
    assert outer.get_num_child_structures() == 1 and outer.get_num_child_groups() == 1
    assert outer.get_num_descendant_structures() == 2
    q.remove()  # removed structures drop out of their groups
    assert inner.get_num_child_structures() == 1
    ps.remove_group("outer")
    assert inner.parent is None and ps.has_group("inner")
    with pytest.raises(ValueError, match="was removed"):
        outer.add_child_structure(p)


def test_extents_follow_group_visibility_and_version_bumps():
    _pc("near")
    far = _pc("far", offset=(10.0, 0.0, 0.0))
    g = ps.create_group("g")
    g.add_child_structure(far)
    assert ps.get_bounding_box()[1][0] == pytest.approx(11.0)
    version = scene.registry.version
    g.set_enabled(False)
    assert scene.registry.version > version
    assert ps.get_bounding_box()[1][0] == pytest.approx(1.0)


def test_ui_flags():
    g = ps.create_group("g")
    p = _pc("p")
    g.add_child_structure(p)
    assert not scene.groups.hidden_from_lists(p)
    g.set_hide_descendants_from_structure_lists(True)
    g.set_show_child_details(False)
    assert scene.groups.hidden_from_lists(p) and not g.get_show_child_details()


def test_child_groups_are_added_and_removed_by_name_too():
    parent = ps.create_group("parent by name")
    child = ps.create_group("child by name")
    parent.add_child_group("child by name")
    assert parent.child_groups() == [child] and child.parent is parent
    with pytest.raises(ValueError, match="'child_group'.*no group named 'nope'"):
        parent.add_child_group("nope")
    with pytest.raises(ValueError, match="'child_group'"):
        parent.remove_child_group("nope")
    assert parent.child_groups() == [child]
    parent.remove_child_group("child by name")
    assert parent.child_groups() == [] and child.parent is None
    with pytest.raises(TypeError, match="'child_group'"):
        parent.add_child_group(3)


def test_remove_group_takes_the_group_itself():
    g = ps.create_group("removed by object")
    ps.remove_group(g)
    assert not ps.has_group("removed by object")
    with pytest.raises(ValueError, match="'group'"):
        ps.remove_group(g)
    ps.remove_group(g, error_if_absent=False)
    again = ps.create_group("removed by object")
    with pytest.raises(ValueError, match="'group'"):
        ps.remove_group(g)  # a stale object does not remove its namesake
    assert ps.get_group("removed by object") is again
