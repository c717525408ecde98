"""Groups: API, enable setting the members' flags as polyscope does, validation (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.groups import GroupRegistry
from sciscope.core.registry import Registry
from sciscope.core.scene import scene
from sciscope.structures import PointCloud

PTS = np.array([[0.0, 0, 0], [1, 2, 3]])


def _pc(name: str, offset=(0.0, 0.0, 0.0)) -> ps.PointCloud:
    return ps.register_point_cloud(name, PTS + np.asarray(offset))


def test_create_get_remove():
    g = ps.create_group("g")
    assert ps.get_group("g") is g and g.get_name() == "g" and ps.has_group("g")
    assert not g.get_enabled() and g.enabled_state() == "empty" and g.get_show_child_details()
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
    p = _pc("p")
    g.add_child_structure(p)
    with pytest.raises(TypeError, match="'new_val'"):
        g.set_enabled("no")
    with pytest.raises(TypeError, match="'new_val'"):
        g.set_enabled(0)
    assert p.is_enabled() and g.get_enabled()  # a rejected value changes nothing
    g.remove_child_structure(p)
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


def test_set_enabled_sets_every_descendant_structure():
    outer, inner = ps.create_group("outer"), ps.create_group("inner")
    outer.add_child_group(inner)
    p, q, free = _pc("p"), _pc("q"), _pc("free")
    outer.add_child_structure(p)
    inner.add_child_structure(q)
    assert outer.get_enabled() and outer.enabled_state() == "enabled"
    outer.set_enabled(False)
    assert not p.is_enabled() and not q.is_enabled() and free.is_enabled()
    assert not scene.is_visible(p) and not scene.is_visible(q) and scene.is_visible(free)
    assert not outer.get_enabled() and not inner.is_enabled()
    assert outer.enabled_state() == inner.enabled_state() == "disabled"
    outer.set_enabled(True)
    assert p.is_enabled() and q.is_enabled() and inner.get_enabled()
    inner.set_enabled(False)  # only the inner group's members
    assert p.is_enabled() and not q.is_enabled()
    assert outer.enabled_state() == "mixed" and outer.get_enabled()
    assert inner.enabled_state() == "disabled"


def test_a_member_enabled_after_its_group_is_shown_and_the_group_follows():
    g = ps.create_group("g")
    p, q = _pc("p"), _pc("q")
    g.add_child_structure(p)
    g.add_child_structure(q)
    g.set_enabled(False)
    assert not g.get_enabled()
    p.set_enabled(True)
    assert scene.is_visible(p) and not scene.is_visible(q)
    assert g.get_enabled() and g.enabled_state() == "mixed"
    q.set_enabled(True)
    assert g.enabled_state() == "enabled"
    p.set_enabled(False)
    q.set_enabled(False)
    assert not g.get_enabled() and g.enabled_state() == "disabled"
    g.set_enabled(True)
    assert p.is_enabled() and q.is_enabled()


def test_enable_state_ignores_empty_child_groups_and_removed_members():
    outer, empty = ps.create_group("outer"), ps.create_group("empty")
    outer.add_child_group(empty)
    assert outer.enabled_state() == "empty"
    p = _pc("p")
    outer.add_child_structure(p)
    assert outer.enabled_state() == "enabled" and empty.enabled_state() == "empty"
    p.set_enabled(False)
    assert outer.enabled_state() == "disabled"
    p.remove()
    assert outer.enabled_state() == "empty" and not outer.get_enabled()


def test_structure_in_two_groups_follows_the_last_call():
    a, b = ps.create_group("a"), ps.create_group("b")
    p = _pc("p")
    a.add_child_structure(p)
    b.add_child_structure(p)
    a.add_child_structure(p)  # adding twice is a no-op
    assert a.get_num_child_structures() == 1
    b.set_enabled(False)
    assert not p.is_enabled() and not scene.is_visible(p) and not a.get_enabled()
    a.set_enabled(True)
    assert p.is_enabled() and b.get_enabled()
    b.remove_child_structure(p)
    b.set_enabled(False)  # no longer a member: untouched
    assert scene.is_visible(p)
    with pytest.raises(ValueError, match="not in group"):
        b.remove_child_structure(p)


def test_set_enabled_on_a_removed_group_raises_and_changes_nothing():
    g = ps.create_group("g")
    p = _pc("p")
    g.add_child_structure(p)
    ps.remove_group(g)
    with pytest.raises(ValueError, match="was removed"):
        g.set_enabled(False)
    assert p.is_enabled()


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
