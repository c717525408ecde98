"""set_render_scene and free-standing transformation gizmos: API and validation (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps


@pytest.fixture(autouse=True)
def no_gizmos():
    yield
    ps.remove_all_transformation_gizmos()


def test_render_scene_option_round_trips_and_rejects_non_bools():
    assert ps.get_render_scene() is True
    ps.set_render_scene(False)
    assert ps.get_render_scene() is False
    with pytest.raises(TypeError, match="'b'"):
        ps.set_render_scene("no")
    assert ps.get_render_scene() is False
    ps.set_render_scene(True)
    assert ps.get_render_scene() is True


def test_add_transformation_gizmo_defaults_and_names():
    g = ps.add_transformation_gizmo()
    assert g.get_name() == "Transformation Gizmo 0"
    assert g.get_enabled() is True
    np.testing.assert_array_equal(g.get_transform(), np.eye(4))
    t = np.eye(4)
    t[:3, 3] = (1.0, 2.0, 3.0)
    h = ps.add_transformation_gizmo("mine", t)
    np.testing.assert_array_equal(h.get_position(), (1.0, 2.0, 3.0))
    assert ps.get_transformation_gizmo("mine") is h
    assert ps.get_all_transformation_gizmos() == [g, h]
    assert ps.add_transformation_gizmo().get_name() == "Transformation Gizmo 2"


def test_gizmo_setters_validate_and_leave_the_gizmo_unchanged():
    g = ps.add_transformation_gizmo("g")
    with pytest.raises(ValueError, match="already exists"):
        ps.add_transformation_gizmo("g")
    with pytest.raises(TypeError, match="'name'"):
        ps.add_transformation_gizmo(3)
    with pytest.raises(ValueError, match="transform"):
        ps.add_transformation_gizmo("bad", np.zeros((4, 4)))
    with pytest.raises(ValueError, match="transform"):
        g.set_transform(np.eye(3))
    with pytest.raises(TypeError, match="enabled"):
        g.set_enabled(1)
    with pytest.raises(ValueError, match="position"):
        g.set_position((1.0, np.nan, 0.0))
    np.testing.assert_array_equal(g.get_transform(), np.eye(4))
    assert g.get_enabled() is True
    assert [x.get_name() for x in ps.get_all_transformation_gizmos()] == ["g"]


def test_gizmo_transform_is_a_copy_and_position_keeps_rotation():
    rot = np.array([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], float)
    g = ps.add_transformation_gizmo("g", rot)
    g.get_transform()[0, 0] = 99.0
    g.set_position((4.0, 5.0, 6.0))
    m = g.get_transform()
    np.testing.assert_array_equal(m[:3, :3], rot[:3, :3])
    np.testing.assert_array_equal(m[:3, 3], (4.0, 5.0, 6.0))
    g.set_enabled(False)
    assert g.get_enabled() is False


def test_remove_transformation_gizmo_by_name_or_object():
    a = ps.add_transformation_gizmo("a")
    ps.add_transformation_gizmo("b")
    ps.remove_transformation_gizmo(a)
    ps.remove_transformation_gizmo("b")
    assert ps.get_all_transformation_gizmos() == []
    with pytest.raises(ValueError, match="'gizmo'"):
        ps.remove_transformation_gizmo("a")
    with pytest.raises(TypeError, match="'gizmo'"):
        ps.remove_transformation_gizmo(5)
    c = ps.add_transformation_gizmo("c")
    c.remove()
    assert ps.get_all_transformation_gizmos() == []


def test_gizmo_handle_options_round_trip_and_reject_bad_values():
    g = ps.add_transformation_gizmo("opts")
    assert (g.get_allow_translation(), g.get_allow_rotation(), g.get_allow_scaling(),
            g.get_allow_nonuniform_scaling(), g.get_interact_in_local_space(),
            g.get_gizmo_scale()) == (True, True, True, False, False, 1.0)
    g.set_allow_translation(True)
    g.set_allow_rotation(False)
    g.set_allow_scaling(True)
    g.set_allow_nonuniform_scaling(True)
    g.set_interact_in_local_space(True)
    g.set_gizmo_scale(0.5)
    assert (g.get_allow_rotation(), g.get_allow_nonuniform_scaling(),
            g.get_interact_in_local_space(), g.get_gizmo_scale()) == (False, True, True, 0.5)
    with pytest.raises(TypeError, match="'val'"):
        g.set_allow_translation("yes")
    with pytest.raises(ValueError, match="'val'"):
        g.set_gizmo_scale(0.0)
    with pytest.raises(TypeError, match="'val'"):
        g.set_gizmo_scale(None)
    assert g.get_allow_translation() is True and g.get_gizmo_scale() == 0.5
