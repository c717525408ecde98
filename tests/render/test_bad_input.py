"""Rejected calls leave the scene as it was, and the next frame still renders."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

pytestmark = pytest.mark.render

V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
F = np.array([[0, 1, 2, 3]])

BAD_CALLS = [
    ("points NaN", lambda: ps.register_point_cloud("p", [[0, 0, np.nan]]), ValueError, "points"),
    ("points shape", lambda: ps.register_point_cloud("p", np.zeros((3, 4))), ValueError, "points"),
    ("points strings", lambda: ps.register_point_cloud("p", [["a", "b", "c"]]), TypeError,
     "points"),
    ("points complex", lambda: ps.register_point_cloud("p", np.zeros((2, 3), complex)),
     TypeError, "points"),
    ("unknown kwarg", lambda: ps.register_point_cloud("p", np.zeros((2, 3)), radiuss=1),
     TypeError, "radiuss"),
    ("bad mode", lambda: ps.register_point_cloud("p", np.zeros((2, 3)),
                                                 point_render_mode="cube"), ValueError, "mode"),
    ("face index", lambda: ps.register_surface_mesh("m", V, [[0, 1, 9]]), ValueError, "faces"),
    ("face float", lambda: ps.register_surface_mesh("m", V, [[0, 1, 2.5]]), ValueError,
     "faces"),
    ("face short", lambda: ps.register_surface_mesh("m", V, [[0, 1]]), ValueError, "faces"),
    ("bad policy", lambda: ps.register_surface_mesh("m", V, F, back_face_policy="x"),
     ValueError, "policy"),
    ("bad color", lambda: ps.register_surface_mesh("m", V, F, color=(2, 0, 0)), ValueError,
     "color"),
]


@pytest.mark.parametrize("label,call,exc,word", BAD_CALLS, ids=[c[0] for c in BAD_CALLS])
def test_bad_registration_changes_nothing(offscreen_128, label, call, exc, word):
    ps.register_point_cloud("p", np.zeros((3, 3)))
    ps.register_surface_mesh("m", V, F)
    before = ps.screenshot_to_buffer()
    structures = [(type(s), s.name, id(s)) for s in ps.get_all_structures()]
    with pytest.raises(exc, match=word):
        call()
    assert [(type(s), s.name, id(s)) for s in ps.get_all_structures()] == structures
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before)


BAD_QUANTITIES = [
    ("length", lambda m: m.add_scalar_quantity("q", np.zeros(3)), ValueError, "values"),
    ("location", lambda m: m.add_scalar_quantity("q", np.zeros(4), defined_on="cells"),
     ValueError, "defined_on"),
    ("cmap", lambda m: m.add_scalar_quantity("q", np.zeros(4), cmap="nope"), ValueError, "cmap"),
    ("kwarg", lambda m: m.add_scalar_quantity("q", np.zeros(4), colour="red"), TypeError,
     "colour"),
    ("datatype", lambda m: m.add_scalar_quantity("q", np.zeros(4), datatype="weird"),
     ValueError, "datatype"),
    ("colors", lambda m: m.add_color_quantity("q", np.full((4, 3), 2.0)), ValueError, "values"),
    ("vminmax", lambda m: m.add_scalar_quantity("q", np.zeros(4), vminmax=(0, np.inf)),
     ValueError, "vminmax"),
]


@pytest.mark.parametrize("label,call,exc,word", BAD_QUANTITIES, ids=[c[0] for c in BAD_QUANTITIES])
def test_bad_quantity_changes_nothing(offscreen_128, label, call, exc, word):
    mesh = ps.register_surface_mesh("m", V, F)
    q = mesh.add_scalar_quantity("q", np.arange(4.0), enabled=True)
    before = ps.screenshot_to_buffer()
    with pytest.raises(exc, match=word):
        call(mesh)
    assert mesh.get_quantity("q") is q and q.is_enabled()
    assert list(mesh.quantities) == ["q"]
    np.testing.assert_array_equal(ps.screenshot_to_buffer(), before)
