"""Transparency mode options: polyscope's defaults, validation, the none -> pretty switch."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps


def test_defaults_match_polyscope():
    assert ps.get_transparency_mode() == "none"
    assert ps.get_transparency_render_passes() == 8


def test_set_and_get():
    for mode in ("simple", "pretty", "none"):
        ps.set_transparency_mode(mode)
        assert ps.get_transparency_mode() == mode
    ps.set_transparency_render_passes(3)
    assert ps.get_transparency_render_passes() == 3


@pytest.mark.parametrize("bad", ["fancy", "", None, 1, "Pretty"])
def test_bad_mode_names_the_argument_and_changes_nothing(bad):
    ps.set_transparency_mode("simple")
    with pytest.raises((ValueError, TypeError), match="mode"):
        ps.set_transparency_mode(bad)
    assert ps.get_transparency_mode() == "simple"


@pytest.mark.parametrize("bad", [0, -2, 2.5, "8", None])
def test_bad_pass_count_names_the_argument_and_changes_nothing(bad):
    with pytest.raises((ValueError, TypeError), match="'n'"):
        ps.set_transparency_render_passes(bad)
    assert ps.get_transparency_render_passes() == 8


def test_translucent_structure_switches_none_to_pretty():
    pc = ps.register_point_cloud("p", np.zeros((2, 3)))
    pc.set_transparency(1.0)
    assert ps.get_transparency_mode() == "none"  # opaque: no switch
    pc.set_transparency(0.5)
    assert ps.get_transparency_mode() == "pretty"


def test_switch_keeps_a_chosen_mode_and_works_from_register_options():
    ps.set_transparency_mode("simple")
    pc = ps.register_point_cloud("p", np.zeros((2, 3)))
    pc.set_transparency(0.5)
    assert ps.get_transparency_mode() == "simple"
    ps.set_transparency_mode("none")
    ps.register_point_cloud("q", np.zeros((2, 3)), transparency=0.3)
    assert ps.get_transparency_mode() == "pretty"


def test_bad_alpha_leaves_mode_unchanged():
    pc = ps.register_point_cloud("p", np.zeros((2, 3)))
    with pytest.raises(ValueError, match="alpha"):
        pc.set_transparency(-0.5)
    assert ps.get_transparency_mode() == "none"


def test_enabling_a_transparency_quantity_switches_none_to_pretty():
    pc = ps.register_point_cloud("p", np.zeros((2, 3)))
    q = pc.add_transparency_quantity("a", [0.5, 1.0])
    assert ps.get_transparency_mode() == "none"  # added, not shown
    q.set_enabled(True)
    assert ps.get_transparency_mode() == "pretty"
