"""Groups in the frame: disabling a group disables its members, hiding them in the next frame
and in picks; a member enabled again is drawn again."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

pytestmark = pytest.mark.render

RED, BLUE, GREEN = (0.95, 0.05, 0.05), (0.05, 0.05, 0.95), (0.05, 0.8, 0.05)


def _count(img: np.ndarray, color) -> int:
    px = img[..., :3].astype(int)
    want = np.asarray(color) > 0.5
    hi = np.all(np.where(want, px > 120, px < 110), axis=-1)
    return int(hi.sum())


def _scene():
    ps.set_ground_plane_mode("none")
    clouds = {}
    for name, x, color in (("red", -0.8, RED), ("blue", 0.0, BLUE), ("green", 0.8, GREEN)):
        pc = ps.register_point_cloud(name, np.array([[x, 0.0, 0.0]]), color=color)
        pc.set_radius(0.25, relative=False)
        clouds[name] = pc
    ps.look_at((0, 0, 4), (0, 0, 0))
    return clouds


def _shot():
    return ps.screenshot_to_buffer(transparent_bg=False)


def test_disabling_a_group_hides_its_structures(offscreen_128):
    clouds = _scene()
    g = ps.create_group("warm")
    g.add_child_structure(clouds["red"])
    before = _shot()
    assert _count(before, RED) > 50 and _count(before, BLUE) > 50
    g.set_enabled(False)
    assert not clouds["red"].is_enabled()
    hidden = _shot()
    assert _count(hidden, RED) == 0
    assert _count(hidden, BLUE) == _count(before, BLUE)
    # The red point's pixel: x = -0.8 at distance 4 with a 45 degree vertical fov.
    red_x = 64 * (1 - 0.8 / (4 * np.tan(np.radians(22.5))))
    assert ps.pick(screen_coords=(red_x, 64)).structure_name == ""
    g.set_enabled(True)
    assert ps.pick(screen_coords=(red_x, 64)).structure_name == "red"
    g.set_enabled(True)
    np.testing.assert_array_equal(_shot(), before)


def test_nested_groups_cascade(offscreen_128):
    clouds = _scene()
    outer, inner = ps.create_group("outer"), ps.create_group("inner")
    outer.add_child_group(inner)
    outer.add_child_structure(clouds["red"])
    inner.add_child_structure(clouds["green"])
    full = _shot()
    outer.set_enabled(False)
    img = _shot()
    assert _count(img, RED) == 0 and _count(img, GREEN) == 0 and _count(img, BLUE) > 50
    outer.set_enabled(True)
    inner.set_enabled(False)
    img = _shot()
    assert _count(img, RED) > 50 and _count(img, GREEN) == 0
    inner.set_enabled(True)
    np.testing.assert_array_equal(_shot(), full)


def test_pick_skips_hidden_group_members(offscreen_128):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.zeros((1, 3)))
    pc.set_radius(0.4, relative=False)
    ps.look_at((0, 0, 3), (0, 0, 0))
    g = ps.create_group("g")
    g.add_child_structure(pc)
    assert ps.pick(screen_coords=(64, 64)).structure_name == "p"
    g.set_enabled(False)
    assert not ps.pick(screen_coords=(64, 64)).is_hit


def test_a_member_enabled_while_its_group_is_off_is_drawn(offscreen_128):
    clouds = _scene()
    g = ps.create_group("all")
    for pc in clouds.values():
        g.add_child_structure(pc)
    full = _shot()
    g.set_enabled(False)
    img = _shot()
    assert _count(img, RED) == _count(img, BLUE) == _count(img, GREEN) == 0
    clouds["blue"].set_enabled(True)
    img = _shot()
    assert _count(img, BLUE) == _count(full, BLUE) > 50
    assert _count(img, RED) == 0 and _count(img, GREEN) == 0
    assert ps.pick(screen_coords=(64, 64)).structure_name == "blue"
    assert g.get_enabled() and g.enabled_state() == "mixed"
    g.set_enabled(True)
    np.testing.assert_array_equal(_shot(), full)
