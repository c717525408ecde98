"""Table-driven bad input across the public API (no GPU): every malformed call raises
ValueError/TypeError (OSError for file system errors) naming the argument, and leaves the
scene as it was. Hypothesis fuzzes the array arguments on top."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import sciscope as ps
from sciscope.core.scene import scene

V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
F = np.array([[0, 1, 2], [0, 2, 3]])
TET_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
NAN3 = [[0, 0, np.nan]]
INF3 = [[0, np.inf, 0]]


def _scene():
    """A point cloud 'p', a mesh 'm', a curve 'c' and a volume mesh 't', each with a scalar 'q'."""
    p = ps.register_point_cloud("p", np.zeros((4, 3)))
    m = ps.register_surface_mesh("m", V, F)
    c = ps.register_curve_network("c", V, "line")
    t = ps.register_volume_mesh("t", TET_V, tets=[[0, 1, 2, 3]])
    for s in (p, m, c, t):
        s.add_scalar_quantity("q", np.arange(4.0), enabled=True)
    return {"p": p, "m": m, "c": c, "t": t}


def _snapshot():
    """Everything a rejected call must leave alone: structures, quantities, options, camera."""
    out = []
    for s in ps.get_all_structures():
        out.append((type(s).__name__, s.name, id(s), tuple(s.quantities),
                    tuple(id(q) for q in s.quantities.values()), repr(s.options),
                    tuple(repr(getattr(q, "options", None)) for q in s.quantities.values())))
    out.append(repr(scene.options))
    out.append(ps.get_view_as_json())
    out.append(ps.get_window_size())
    return out


# (label, call(structures), exception, word the message must contain)
S = "structure"
CASES = [
    # --- register_point_cloud --------------------------------------------------------------
    ("pc NaN", lambda s: ps.register_point_cloud("x", NAN3), ValueError, "points"),
    ("pc inf", lambda s: ps.register_point_cloud("x", INF3), ValueError, "points"),
    ("pc overflow f32", lambda s: ps.register_point_cloud("x", [[1e300, 0, 0]]), ValueError,
     "points"),
    ("pc 4 cols", lambda s: ps.register_point_cloud("x", np.zeros((3, 4))), ValueError, "points"),
    ("pc 1d", lambda s: ps.register_point_cloud("x", np.zeros(3)), ValueError, "points"),
    ("pc 3d", lambda s: ps.register_point_cloud("x", np.zeros((2, 3, 1))), ValueError, "points"),
    ("pc scalar", lambda s: ps.register_point_cloud("x", 3.0), ValueError, "points"),
    ("pc None", lambda s: ps.register_point_cloud("x", None), TypeError, "points"),
    ("pc str", lambda s: ps.register_point_cloud("x", "abc"), TypeError, "points"),
    ("pc str array", lambda s: ps.register_point_cloud("x", [["a", "b", "c"]]), TypeError,
     "points"),
    ("pc object", lambda s: ps.register_point_cloud("x", np.array([[object()] * 3])), TypeError,
     "points"),
    ("pc complex", lambda s: ps.register_point_cloud("x", np.zeros((2, 3), complex)), TypeError,
     "points"),
    ("pc bool", lambda s: ps.register_point_cloud("x", np.zeros((2, 3), bool)), TypeError,
     "points"),
    ("pc ragged", lambda s: ps.register_point_cloud("x", [[0, 0, 0], [1, 1]]), ValueError,
     "points"),
    ("pc dict", lambda s: ps.register_point_cloud("x", {"a": 1}), TypeError, "points"),
    ("pc datetime", lambda s: ps.register_point_cloud("x", np.zeros((1, 3), "M8[s]")), TypeError,
     "points"),
    ("pc name int", lambda s: ps.register_point_cloud(5, np.zeros((2, 3))), TypeError, "name"),
    ("pc name empty", lambda s: ps.register_point_cloud("", np.zeros((2, 3))), TypeError, "name"),
    ("pc kwarg", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), radiuss=1), TypeError,
     "radiuss"),
    ("pc mode", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), point_render_mode="cube"),
     ValueError, "mode"),
    ("pc mode type", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), point_render_mode=1),
     ValueError, "mode"),
    ("pc radius str", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), radius="big"),
     TypeError, "rad"),
    ("pc radius neg", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), radius=-1),
     ValueError, "rad"),
    ("pc radius nan", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), radius=np.nan),
     ValueError, "rad"),
    ("pc color range", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), color=(2, 0, 0)),
     ValueError, "color"),
    ("pc color len", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), color=(1, 0)),
     ValueError, "color"),
    ("pc color str", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), color="red"),
     TypeError, "color"),
    ("pc enabled str", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), enabled="yes"),
     TypeError, "new_val"),
    ("pc material", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), material="gold!"),
     ValueError, "mat"),
    ("pc transparency", lambda s: ps.register_point_cloud("x", np.zeros((2, 3)), transparency=2),
     ValueError, "alpha"),
    ("pc replace bad", lambda s: ps.register_point_cloud("p", NAN3), ValueError, "points"),
    # --- register_surface_mesh -------------------------------------------------------------
    ("sm face oob", lambda s: ps.register_surface_mesh("x", V, [[0, 1, 9]]), ValueError, "faces"),
    ("sm face neg", lambda s: ps.register_surface_mesh("x", V, [[0, 1, -2]]), ValueError,
     "faces"),
    ("sm face huge", lambda s: ps.register_surface_mesh("x", V, [[0, 1, 2**40]]), ValueError,
     "faces"),
    ("sm face float", lambda s: ps.register_surface_mesh("x", V, [[0, 1, 2.5]]), ValueError,
     "faces"),
    ("sm face nan", lambda s: ps.register_surface_mesh("x", V, [[0, 1, np.nan]]), ValueError,
     "faces"),
    ("sm face short", lambda s: ps.register_surface_mesh("x", V, [[0, 1]]), ValueError, "faces"),
    ("sm face bool", lambda s: ps.register_surface_mesh("x", V, np.ones((1, 3), bool)), TypeError,
     "faces"),
    ("sm face str", lambda s: ps.register_surface_mesh("x", V, [["a", "b", "c"]]), TypeError,
     "faces"),
    ("sm face complex", lambda s: ps.register_surface_mesh("x", V, np.ones((1, 3), complex)),
     TypeError, "faces"),
    ("sm face None", lambda s: ps.register_surface_mesh("x", V, None), TypeError, "faces"),
    ("sm face 3d", lambda s: ps.register_surface_mesh("x", V, np.zeros((1, 3, 1), int)),
     ValueError, "faces"),
    ("sm face list oob", lambda s: ps.register_surface_mesh("x", V, [[0, 1, 2, 3], [0, 9, 1]]),
     ValueError, "faces"),
    ("sm vert NaN", lambda s: ps.register_surface_mesh("x", [[0, 0, np.nan]] * 3, [[0, 1, 2]]),
     ValueError, "vertices"),
    ("sm vert shape", lambda s: ps.register_surface_mesh("x", np.zeros((4, 5)), F), ValueError,
     "vertices"),
    ("sm vert str", lambda s: ps.register_surface_mesh("x", "mesh.obj", F), TypeError,
     "vertices"),
    ("sm policy", lambda s: ps.register_surface_mesh("x", V, F, back_face_policy="x"), ValueError,
     "policy"),
    ("sm color", lambda s: ps.register_surface_mesh("x", V, F, color=(2, 0, 0)), ValueError,
     "color"),
    ("sm edge width", lambda s: ps.register_surface_mesh("x", V, F, edge_width=-1), ValueError,
     "width"),
    ("sm smooth str", lambda s: ps.register_surface_mesh("x", V, F, smooth_shade="no"), TypeError,
     "val"),
    ("sm kwarg", lambda s: ps.register_surface_mesh("x", V, F, colour=(1, 0, 0)), TypeError,
     "colour"),
    # --- register_curve_network -----------------------------------------------------------
    ("cn edge oob", lambda s: ps.register_curve_network("x", V, [[0, 7]]), ValueError, "edges"),
    ("cn edge neg", lambda s: ps.register_curve_network("x", V, [[0, -1]]), ValueError, "edges"),
    ("cn edge 3 cols", lambda s: ps.register_curve_network("x", V, [[0, 1, 2]]), ValueError,
     "edges"),
    ("cn edge float", lambda s: ps.register_curve_network("x", V, [[0, 1.5]]), ValueError,
     "edges"),
    ("cn edge enum", lambda s: ps.register_curve_network("x", V, "spiral"), ValueError, "edges"),
    ("cn edge bool", lambda s: ps.register_curve_network("x", V, np.ones((1, 2), bool)),
     TypeError, "edges"),
    ("cn node inf", lambda s: ps.register_curve_network("x", INF3 * 2, [[0, 1]]), ValueError,
     "nodes"),
    ("cn node shape", lambda s: ps.register_curve_network("x", np.zeros((3, 7)), "line"),
     ValueError, "nodes"),
    ("cn radius", lambda s: ps.register_curve_network("x", V, "line", radius=-2), ValueError,
     "rad"),
    ("cn mode", lambda s: ps.register_curve_network("x", V, "line", render_mode="wire"),
     ValueError, "mode"),
    ("cn kwarg", lambda s: ps.register_curve_network("x", V, "line", widht=3), TypeError,
     "widht"),
    # --- register_volume_mesh ------------------------------------------------------------
    ("vm tet oob", lambda s: ps.register_volume_mesh("x", TET_V, tets=[[0, 1, 2, 9]]), ValueError,
     "tets"),
    ("vm tet shape", lambda s: ps.register_volume_mesh("x", TET_V, tets=[[0, 1, 2]]), ValueError,
     "tets"),
    ("vm tet float", lambda s: ps.register_volume_mesh("x", TET_V, tets=[[0, 1, 2, 3.5]]),
     ValueError, "tets"),
    ("vm hex shape", lambda s: ps.register_volume_mesh("x", TET_V, hexes=[[0, 1, 2, 3]]),
     ValueError, "hexes"),
    ("vm no cells", lambda s: ps.register_volume_mesh("x", TET_V), ValueError, "tets"),
    ("vm vert nan", lambda s: ps.register_volume_mesh("x", [[np.nan] * 3] * 4,
                                                       tets=[[0, 1, 2, 3]]), ValueError,
     "vertices"),
    ("vm kwarg", lambda s: ps.register_volume_mesh("x", TET_V, tets=[[0, 1, 2, 3]], colr=1),
     TypeError, "colr"),
    # --- quantities ------------------------------------------------------------------------
    *[(f"{k} scalar len", lambda s, k=k: s[k].add_scalar_quantity("z", np.zeros(7)), ValueError,
       "values") for k in "pmct"],
    *[(f"{k} scalar 2d", lambda s, k=k: s[k].add_scalar_quantity("z", np.zeros((4, 2))),
       ValueError, "values") for k in "pmct"],
    *[(f"{k} scalar str", lambda s, k=k: s[k].add_scalar_quantity("z", ["a"] * 4), TypeError,
       "values") for k in "pmct"],
    *[(f"{k} scalar complex", lambda s, k=k: s[k].add_scalar_quantity("z", np.ones(4, complex)),
       TypeError, "values") for k in "pmct"],
    *[(f"{k} scalar loc", lambda s, k=k: s[k].add_scalar_quantity("z", np.zeros(4),
                                                                  defined_on="bananas"),
       ValueError, "defined_on") for k in "pmct"],
    *[(f"{k} scalar cmap", lambda s, k=k: s[k].add_scalar_quantity("z", np.zeros(4), cmap="nope"),
       ValueError, "cmap") for k in "pmct"],
    *[(f"{k} scalar kwarg", lambda s, k=k: s[k].add_scalar_quantity("z", np.zeros(4), colour=1),
       TypeError, "colour") for k in "pmct"],
    *[(f"{k} scalar vminmax", lambda s, k=k: s[k].add_scalar_quantity("z", np.zeros(4),
                                                                      vminmax=(0, np.inf)),
       ValueError, "vminmax") for k in "pmct"],
    *[(f"{k} scalar name", lambda s, k=k: s[k].add_scalar_quantity(None, np.zeros(4)), TypeError,
       "name") for k in "pmct"],
    *[(f"{k} color range", lambda s, k=k: s[k].add_color_quantity("z", np.full((4, 3), 2.0)),
       ValueError, "values") for k in "pmct"],
    *[(f"{k} color shape", lambda s, k=k: s[k].add_color_quantity("z", np.zeros((4, 2))),
       ValueError, "values") for k in "pmct"],
    *[(f"{k} color nan", lambda s, k=k: s[k].add_color_quantity("z", np.full((4, 3), np.nan)),
       ValueError, "values") for k in "pmct"],
    *[(f"{k} vector shape", lambda s, k=k: s[k].add_vector_quantity("z", np.zeros((4, 5))),
       ValueError, "values") for k in "pmct"],
    *[(f"{k} vector nan", lambda s, k=k: s[k].add_vector_quantity("z", np.full((4, 3), np.nan)),
       ValueError, "values") for k in "pmct"],
    *[(f"{k} vector type", lambda s, k=k: s[k].add_vector_quantity("z", np.zeros((4, 3)),
                                                                   vectortype="weird"),
       ValueError, "vectortype") for k in "pmct"],
    *[(f"{k} vector len", lambda s, k=k: s[k].add_vector_quantity("z", np.zeros((9, 3))),
       ValueError, "values") for k in "pmct"],
    ("m scalar datatype", lambda s: s["m"].add_scalar_quantity("z", np.zeros(4), datatype="w"),
     ValueError, "datatype"),
    ("m face scalar len", lambda s: s["m"].add_scalar_quantity("z", np.zeros(4),
                                                               defined_on="faces"),
     ValueError, "values"),
    # --- quantity setters -----------------------------------------------------------------
    ("q cmap", lambda s: s["p"].get_quantity("q").set_cmap("nope"), ValueError, "cmap"),
    ("q vminmax", lambda s: s["p"].get_quantity("q").set_vminmax((0, np.nan)), ValueError,
     "vminmax"),
    ("q update len", lambda s: s["p"].get_quantity("q").update_values(np.zeros(5)), ValueError,
     "values"),
    ("q update str", lambda s: s["p"].get_quantity("q").update_values(["a"] * 4), TypeError,
     "values"),
    ("q enabled", lambda s: s["p"].get_quantity("q").set_enabled("on"), TypeError, "enabled"),
    ("q isolines", lambda s: s["p"].get_quantity("q").set_isolines_enabled(2), TypeError,
     "isolines"),
    ("q missing", lambda s: s["p"].get_quantity("q").set_missing_color((3, 0, 0)), ValueError,
     "color"),
    ("get quantity", lambda s: s["p"].get_quantity("nope"), ValueError, "nope"),
    ("remove quantity type", lambda s: s["p"].remove_quantity(5), TypeError, "name"),
    ("remove quantity flag", lambda s: s["p"].remove_quantity("q", error_if_absent="y"),
     TypeError, "error_if_absent"),
    ("remove quantity", lambda s: s["p"].remove_quantity("nope", error_if_absent=True),
     ValueError, "nope"),
    # --- structure setters ----------------------------------------------------------------
    *[(f"{k} set_color", lambda s, k=k: s[k].set_color((1, 2, 3)), ValueError, "color")
      for k in "pmct"],
    *[(f"{k} set_color str", lambda s, k=k: s[k].set_color("blue"), TypeError, "color")
      for k in "pmct"],
    *[(f"{k} set_material", lambda s, k=k: s[k].set_material("nope"), ValueError, "mat")
      for k in "pmct"],
    *[(f"{k} set_material int", lambda s, k=k: s[k].set_material(3), ValueError, "mat")
      for k in "pmct"],
    *[(f"{k} set_transparency", lambda s, k=k: s[k].set_transparency(-0.5), ValueError,
       "alpha") for k in "pmct"],
    *[(f"{k} set_transparency str", lambda s, k=k: s[k].set_transparency("half"), TypeError,
       "alpha") for k in "pmct"],
    *[(f"{k} set_transform shape", lambda s, k=k: s[k].set_transform(np.eye(3)), ValueError,
       "transform") for k in "pmct"],
    *[(f"{k} set_transform nan", lambda s, k=k: s[k].set_transform(np.full((4, 4), np.nan)),
       ValueError, "transform") for k in "pmct"],
    *[(f"{k} set_position", lambda s, k=k: s[k].set_position((1, 2)), ValueError, "position")
      for k in "pmct"],
    *[(f"{k} translate", lambda s, k=k: s[k].translate("up"), TypeError, "") for k in "pmct"],
    *[(f"{k} set_enabled", lambda s, k=k: s[k].set_enabled(None), TypeError, "new_val")
      for k in "pmct"],
    ("p set_radius neg", lambda s: s["p"].set_radius(-1), ValueError, "rad"),
    ("p set_radius str", lambda s: s["p"].set_radius("1"), TypeError, "rad"),
    ("p set_radius inf", lambda s: s["p"].set_radius(np.inf), ValueError, "rad"),
    ("p set_radius f32 overflow", lambda s: s["p"].set_radius(1e300), ValueError, "rad"),
    ("c set_radius f32 overflow", lambda s: s["c"].set_radius(1e39), ValueError, "rad"),
    ("length scale overflow", lambda s: ps.set_length_scale(1e300), ValueError,
     "length_scale"),
    ("p set_radius relative", lambda s: s["p"].set_radius(0.1, relative="yes"), TypeError,
     "relative"),
    ("p render mode", lambda s: s["p"].set_point_render_mode("cube"), ValueError, "mode"),
    ("p radius quantity", lambda s: s["p"].set_point_radius_quantity("nope"), ValueError, "nope"),
    ("p update shape", lambda s: s["p"].update_point_positions(np.zeros((5, 3))), ValueError,
     "new_positions"),
    ("p update nan", lambda s: s["p"].update_point_positions(np.full((4, 3), np.nan)),
     ValueError, "new_positions"),
    ("c set_radius", lambda s: s["c"].set_radius(-1), ValueError, "rad"),
    ("c render mode", lambda s: s["c"].set_render_mode("wire"), ValueError, "mode"),
    ("c update shape", lambda s: s["c"].update_node_positions(np.zeros((2, 3))), ValueError,
     "nodes"),
    ("m policy", lambda s: s["m"].set_back_face_policy("mirror"), ValueError, "policy"),
    ("m edge width", lambda s: s["m"].set_edge_width(-1), ValueError, "width"),
    ("m edge color", lambda s: s["m"].set_edge_color((0, 0)), ValueError, "color"),
    ("m smooth", lambda s: s["m"].set_smooth_shade("x"), TypeError, "val"),
    ("m update shape", lambda s: s["m"].update_vertex_positions(np.zeros((3, 3))), ValueError,
     "vertices"),
    ("m update inf", lambda s: s["m"].update_vertex_positions(np.full((4, 3), np.inf)),
     ValueError, "vertices"),
    ("t interior color", lambda s: s["t"].set_interior_color((0, 0, 9)), ValueError, "color"),
    ("t update shape", lambda s: s["t"].update_vertex_positions(np.zeros((3, 3))), ValueError,
     "vertices"),
    # --- module functions -----------------------------------------------------------------
    ("look_at nan", lambda s: ps.look_at((0, 0, np.nan), (0, 0, 0)), ValueError,
     "camera_location"),
    ("look_at shape", lambda s: ps.look_at((0, 0), (0, 0, 0)), ValueError, "camera_location"),
    ("look_at str", lambda s: ps.look_at("here", (0, 0, 0)), TypeError, "camera_location"),
    ("look_at target", lambda s: ps.look_at((0, 0, 5), (0, np.inf, 0)), ValueError, "target"),
    ("look_at same", lambda s: ps.look_at((0, 0, 0), (0, 0, 0)), ValueError, ""),
    ("look_at fly", lambda s: ps.look_at((0, 0, 5), (0, 0, 0), fly_to="y"), TypeError, "fly_to"),
    ("look_at_dir up", lambda s: ps.look_at_dir((0, 0, 5), (0, 0, -1), (0, 0)), ValueError, "up"),
    ("projection", lambda s: ps.set_view_projection_mode("fisheye"), ValueError, "mode"),
    ("projection int", lambda s: ps.set_view_projection_mode(1), ValueError, "mode"),
    ("fov neg", lambda s: ps.set_vertical_fov_degrees(-5), ValueError, "fov"),
    ("fov huge", lambda s: ps.set_vertical_fov_degrees(720), ValueError, "fov"),
    ("fov str", lambda s: ps.set_vertical_fov_degrees("wide"), TypeError, "fov"),
    ("up dir", lambda s: ps.set_up_dir("diagonal"), ValueError, "up_dir"),
    ("front dir", lambda s: ps.set_front_dir(3), ValueError, "front_dir"),
    ("window zero", lambda s: ps.set_window_size(0, 64), ValueError, "width"),
    ("window neg", lambda s: ps.set_window_size(64, -1), ValueError, "height"),
    ("window float", lambda s: ps.set_window_size(64.5, 64), TypeError, "width"),
    ("window str", lambda s: ps.set_window_size("64", 64), TypeError, "width"),
    ("window huge", lambda s: ps.set_window_size(10**6, 64), ValueError, "width"),
    ("view matrix", lambda s: ps.set_camera_view_matrix(np.eye(3)), ValueError, "mat"),
    ("view matrix nan", lambda s: ps.set_camera_view_matrix(np.full((4, 4), np.nan)), ValueError,
     "mat"),
    ("view json", lambda s: ps.set_view_from_json("{not json"), ValueError, "json"),
    ("view json type", lambda s: ps.set_view_from_json(42), TypeError, "json"),
    ("length scale", lambda s: ps.set_length_scale(-1), ValueError, "length_scale"),
    ("bbox", lambda s: ps.set_bounding_box((0, 0, 0), (1, 1)), ValueError, "high"),
    ("bbox nan", lambda s: ps.set_bounding_box((0, 0, np.nan), (1, 1, 1)), ValueError, "low"),
    ("auto extents", lambda s: ps.set_automatically_compute_scene_extents("y"), TypeError, "b"),
    ("background", lambda s: ps.set_background_color((2, 0, 0)), ValueError, "color"),
    ("ground mode", lambda s: ps.set_ground_plane_mode("lava"), ValueError, "mode"),
    ("ssaa", lambda s: ps.set_SSAA_factor(0), ValueError, "'n'"),
    ("ssaa float", lambda s: ps.set_SSAA_factor(1.5), TypeError, "'n'"),
    ("init backend", lambda s: ps.init("vulkan9"), ValueError, "backend"),
    ("screenshot ext", lambda s: ps.screenshot("shot.gif"), ValueError, "filename"),
    ("screenshot type", lambda s: ps.screenshot(12), TypeError, "filename"),
    ("screenshot dir", lambda s: ps.screenshot("/nonexistent/dir/shot.png"), OSError, "filename"),
    ("screenshot bg", lambda s: ps.screenshot_to_buffer(transparent_bg="no"), TypeError,
     "transparent_bg"),
    ("get pc", lambda s: ps.get_point_cloud("nope"), ValueError, "nope"),
    ("get pc type", lambda s: ps.get_point_cloud(3), TypeError, "name"),
    ("remove pc", lambda s: ps.remove_point_cloud("nope"), ValueError, "nope"),
    ("remove mesh", lambda s: ps.remove_surface_mesh("p"), ValueError, "p"),
    ("material file", lambda s: ps.load_static_material("m1", "/nonexistent/file.png"), OSError,
     ""),
    ("user callback", lambda s: ps.set_user_callback(5), TypeError, "func"),
]


def _ids(cases):
    return [c[0] for c in cases]


@pytest.mark.parametrize("label,call,exc,word", CASES, ids=_ids(CASES))
def test_bad_call_raises_and_changes_nothing(label, call, exc, word):
    structures = _scene()
    before = _snapshot()
    with pytest.raises(exc) as info:
        call(structures)
    assert word.lower() in str(info.value).lower(), f"{label}: {info.value!r} lacks {word!r}"
    assert _snapshot() == before


def test_case_count():
    """The closing note counts these: keep them at least this many."""
    assert len(CASES) >= 200


# --- legitimate unusual input ------------------------------------------------------------
GOOD = [
    ("list", [[0, 0, 0], [1, 0, 0], [0, 1, 0]]),
    ("float16", np.eye(3, dtype=np.float16)),
    ("int", np.eye(3, dtype=np.int64)),
    ("uint8", np.eye(3, dtype=np.uint8)),
    ("fortran", np.asfortranarray(np.random.default_rng(0).random((5, 3)))),
    ("strided", np.random.default_rng(1).random((10, 6))[::2, ::2]),
    ("2d", np.zeros((4, 2))),
    ("empty", np.zeros((0, 3))),
    ("readonly", np.frombuffer(np.zeros(9).tobytes()).reshape(3, 3)),
]


@pytest.mark.parametrize("label,points", GOOD, ids=[g[0] for g in GOOD])
def test_unusual_points_accepted(label, points):
    pc = ps.register_point_cloud("x", points)
    assert pc.n_points() == len(points)
    pc.add_scalar_quantity("s", np.full(len(points), np.nan))


def test_mixed_degree_polygons_and_nan_scalars():
    m = ps.register_surface_mesh("m", V, [[0, 1, 2, 3], [0, 2, 3]])
    assert m.n_faces() == 2
    m.add_scalar_quantity("s", [0.0, np.nan, 1.0, 2.0], enabled=True)
    m.add_scalar_quantity("f", [np.nan, 2.0], defined_on="faces")


# --- hypothesis fuzzing ------------------------------------------------------------------
DTYPES = st.sampled_from([np.float16, np.float32, np.float64, np.int8, np.int32, np.int64,
                          np.uint16, np.uint64, np.bool_, np.complex64, "U3", object])
SHAPES = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5)


@st.composite
def _any_array(draw):
    dt = draw(DTYPES)
    shape = draw(SHAPES)
    if dt is object:
        return np.empty(shape, object)
    return draw(hnp.arrays(dt, shape))


FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))


def _clean(call):
    before = _snapshot()
    try:
        call()
    except (ValueError, TypeError):
        assert _snapshot() == before
    # anything else propagates and fails the test


@FUZZ
@given(_any_array())
def test_fuzz_register_point_cloud(arr):
    _clean(lambda: ps.register_point_cloud("f", arr))
    ps.remove_all_structures()


@FUZZ
@given(_any_array(), _any_array())
def test_fuzz_register_surface_mesh(verts, faces):
    _clean(lambda: ps.register_surface_mesh("f", verts, faces))
    ps.remove_all_structures()


@FUZZ
@given(_any_array())
def test_fuzz_add_scalar_quantity(values):
    pc = ps.register_point_cloud("f", np.zeros((5, 3)))
    _clean(lambda: pc.add_scalar_quantity("s", values))
    _clean(lambda: pc.add_color_quantity("c", values))
    _clean(lambda: pc.add_vector_quantity("v", values))
    ps.remove_all_structures()
