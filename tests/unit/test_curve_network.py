"""CurveNetwork: nodes, edges and their patterns, radius, variable radius, registry, updates."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.options import Scaled
from sciscope.core.palette import next_unique_color, reset_palette
from sciscope.core.scene import scene
from sciscope.structures.curve_network import incident_mean

NODES = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [2.0, 0.0, 1.0], [0.5, 0.5, 0.5]])
EDGES = np.array([[0, 1], [1, 2], [2, 3]])


@pytest.fixture
def cn():
    return ps.register_curve_network("cn", NODES, EDGES)


def test_counts_and_arrays(cn):
    assert cn.n_nodes() == 4 and cn.n_edges() == 3
    assert cn.element_counts() == {"nodes": 4, "edges": 3}
    assert cn.nodes.dtype == np.float32 and cn.edges.dtype == np.uint32
    np.testing.assert_array_equal(cn.edges, EDGES)
    with pytest.raises(ValueError):
        cn.nodes[0, 0] = 1.0  # stored read-only


def test_edge_patterns_match_polyscope():
    line = ps.register_curve_network("line", NODES, "line")
    np.testing.assert_array_equal(line.edges, [[0, 1], [1, 2], [2, 3]])
    loop = ps.register_curve_network("loop", NODES, "loop")
    np.testing.assert_array_equal(loop.edges, [[0, 1], [1, 2], [2, 3], [3, 0]])
    seg = ps.register_curve_network("seg", NODES, "segments")
    np.testing.assert_array_equal(seg.edges, [[0, 1], [2, 3]])
    # Polyscope's small cases: one node gives no line edge and a one-node loop.
    assert ps.register_curve_network("l1", NODES[:1], "line").n_edges() == 0
    assert ps.register_curve_network("o1", NODES[:1], "loop").n_edges() == 1
    assert ps.register_curve_network("o2", NODES[:2], "loop").n_edges() == 2


def test_2d_nodes_get_z_zero():
    cn = ps.register_curve_network("flat", NODES[:, :2], "line")
    assert cn.nodes.shape == (4, 3)
    np.testing.assert_array_equal(cn.nodes[:, 2], 0.0)


def test_element_positions(cn):
    np.testing.assert_array_equal(cn.element_positions("nodes"), NODES)
    mid = 0.5 * (NODES[EDGES[:, 0]] + NODES[EDGES[:, 1]])
    np.testing.assert_allclose(cn.element_positions("edges"), mid)
    with pytest.raises(ValueError):
        cn.element_positions("faces")


@pytest.mark.parametrize(
    "edges,exc",
    [
        (np.array([[0, 4]]), ValueError),  # out of range
        (np.array([[-1, 1]]), ValueError),
        (np.array([[0, 1, 2]]), ValueError),  # shape
        (np.array([0, 1]), ValueError),
        (np.array([[0.5, 1.0]]), ValueError),  # fractional
        (np.array([[True, False]]), TypeError),
        (np.array([[0, np.nan]]), ValueError),
        ("lines", ValueError),
        ("", ValueError),
        (None, TypeError),
        ({"a": 1}, TypeError),
    ],
)
def test_bad_edges_raise_naming_edges(edges, exc):
    with pytest.raises(exc, match="'edges'"):
        ps.register_curve_network("bad", NODES, edges)
    assert not ps.has_curve_network("bad")


@pytest.mark.parametrize("layout", ["int64", "int32", "int32 columns", "int64 columns",
                                    "list", "uint64", "float"])
def test_edges_of_every_integer_layout_read_alike(layout):
    """Integer arrays (read as they are), column-major ones, lists and other types (read
    by the general conversion) give the same C-ordered uint32 edges, and int32 indices
    out of range or negative raise as int64 ones do."""
    ref = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    edges = {"int64": ref, "int32": ref.astype(np.int32),
             "int32 columns": np.asfortranarray(ref.astype(np.int32)),
             "int64 columns": np.asfortranarray(ref), "list": ref.tolist(),
             "uint64": ref.astype(np.uint64), "float": ref.astype(float)}[layout]
    cn = ps.register_curve_network("c", NODES, edges)
    assert cn.edges.dtype == np.uint32 and cn.edges.flags.c_contiguous
    np.testing.assert_array_equal(cn.edges, ref)
    if layout.startswith("int"):
        for bad in (np.array([[0, 4]]), np.array([[-1, 1]])):
            with pytest.raises(ValueError, match="'edges' holds node indices outside"):
                ps.register_curve_network("bad", NODES, bad.astype(edges.dtype))
        assert not ps.has_curve_network("bad")


def test_segments_need_an_even_node_count():
    with pytest.raises(ValueError, match="'edges'"):
        ps.register_curve_network("bad", NODES[:3], "segments")


@pytest.mark.parametrize("nodes", [np.zeros((4, 4)), np.zeros(4), [[0.0, np.nan, 0.0]], "x"])
def test_bad_nodes_raise_naming_nodes(nodes):
    with pytest.raises((ValueError, TypeError), match="'nodes'"):
        ps.register_curve_network("bad", nodes, "line")
    assert not ps.has_curve_network("bad")


def test_failed_register_leaves_scene_and_palette_unchanged(cn):
    version = scene.registry.version
    for kwargs in ({"radius": -1.0}, {"color": (2, 0, 0)}, {"material": "nope"},
                   {"transparency": 3.0}, {"bogus": 1}):
        with pytest.raises((ValueError, TypeError)):
            ps.register_curve_network("cn", NODES[:2], "line", **kwargs)
    assert ps.get_curve_network("cn") is cn and cn.n_nodes() == 4
    assert scene.registry.version == version
    # The palette moved only once (for 'cn'): the next structure gets the second color.
    reset_palette()
    next_unique_color()
    second = next_unique_color()
    reset_palette()
    next_unique_color()
    assert ps.register_curve_network("next", NODES, "line").get_color() == second


def test_defaults_match_polyscope(cn):
    assert cn.options.radius == Scaled(0.005, True)
    assert cn.get_material() == "clay"
    assert cn.get_transparency() == 1.0
    assert cn.get_render_mode() == "tube"
    assert cn.get_color() == pytest.approx((0.1098, 0.3882, 0.8902), abs=1e-3)
    assert cn.type_name == "Curve Network"


def test_register_options_are_applied():
    cn = ps.register_curve_network("o", NODES, "line", enabled=False, radius=0.02,
                                   color=(1, 0, 0), material="flat", transparency=0.5)
    assert not cn.is_enabled()
    assert cn.options.radius == Scaled(0.02, True)
    assert cn.get_color() == (1.0, 0.0, 0.0)
    assert cn.get_material() == "flat" and cn.get_transparency() == 0.5


def test_radius_relative_and_absolute(cn):
    assert scene.length_scale == pytest.approx(4.1231, abs=1e-4)
    assert cn.get_radius() == pytest.approx(0.02062, abs=1e-5)  # polyscope's value
    cn.set_radius(0.25, relative=False)
    assert cn.options.radius == Scaled(0.25, False) and cn.get_radius() == 0.25
    cn.set_radius(0.01)
    assert cn.get_radius() == pytest.approx(0.01 * scene.length_scale)
    for bad, exc in ((-1.0, ValueError), ("big", TypeError), (float("inf"), ValueError)):
        with pytest.raises(exc, match="'rad'"):
            cn.set_radius(bad)
    assert cn.options.radius == Scaled(0.01, True)


def test_render_mode_is_a_pipeline_option(cn):
    v = cn.options.version("pipeline")
    cn.set_render_mode("line")
    assert cn.get_render_mode() == "line" and cn.options.version("pipeline") == v + 1
    for bad in ("lines", "Tube", None):
        with pytest.raises(ValueError, match="'mode'"):
            cn.set_render_mode(bad)


def test_quantities_default_to_nodes_in_polyscope_argument_order(cn):
    q = cn.add_scalar_quantity("s", np.arange(4.0))
    assert q.defined_on == "nodes"
    q = cn.add_scalar_quantity("e", np.arange(3.0), "edges", "symmetric")
    assert q.defined_on == "edges" and q.datatype == "symmetric"
    assert cn.add_color_quantity("c", np.zeros((3, 3)), defined_on="edges").defined_on == "edges"
    with pytest.raises(ValueError, match="'values'"):
        cn.add_scalar_quantity("bad", np.arange(3.0))  # 3 values for 4 nodes
    with pytest.raises(ValueError, match="'defined_on'"):
        cn.add_scalar_quantity("bad", np.arange(4.0), defined_on="vertices")
    assert not cn.has_quantity("bad")


# --- variable radius ------------------------------------------------------------------------


def test_node_radius_quantity_autoscale_and_raw(cn):
    cn.add_scalar_quantity("r", [1.0, 2.0, 4.0, -1.0])
    cn.set_radius(0.5, relative=False)
    cn.set_node_radius_quantity("r")
    np.testing.assert_allclose(cn.node_radii(7.0), [0.125, 0.25, 0.5, 0.0])  # negative -> 0
    assert cn.edge_radii(7.0) is None
    cn.set_node_radius_quantity("r", autoscale=False)
    np.testing.assert_allclose(cn.node_radii(7.0), [1.0, 2.0, 4.0, 0.0])
    cn.clear_node_radius_quantity()
    assert cn.node_radii(7.0) is None


def test_edge_radius_quantity_gives_nodes_the_mean_of_their_edges(cn):
    cn.add_scalar_quantity("er", [1.0, 3.0, 2.0], defined_on="edges")
    cn.set_edge_radius_quantity("er", autoscale=False)
    np.testing.assert_allclose(cn.edge_radii(1.0), [1.0, 3.0, 2.0])
    np.testing.assert_allclose(cn.node_radii(1.0), [1.0, 2.0, 2.5, 2.0])


def test_isolated_nodes_keep_the_structure_radius():
    cn = ps.register_curve_network("iso", NODES, np.array([[0, 1]]))
    cn.set_radius(0.3, relative=False)
    cn.add_scalar_quantity("er", [1.0], defined_on="edges")
    cn.set_edge_radius_quantity("er", autoscale=False)
    np.testing.assert_allclose(cn.node_radii(1.0), [1.0, 1.0, 0.3, 0.3])


def test_radius_quantity_errors_and_removal(cn):
    cn.add_scalar_quantity("n", np.ones(4))
    cn.add_scalar_quantity("e", np.ones(3), defined_on="edges")
    cn.add_color_quantity("c", np.zeros((4, 3)))
    with pytest.raises(ValueError, match="'nope'"):
        cn.set_node_radius_quantity("nope")
    for setter, name in ((cn.set_node_radius_quantity, "e"), (cn.set_node_radius_quantity, "c"),
                         (cn.set_edge_radius_quantity, "n")):
        with pytest.raises(ValueError, match="'quantity_name'"):
            setter(name)
    with pytest.raises(TypeError, match="'autoscale'"):
        cn.set_node_radius_quantity("n", autoscale="yes")
    assert cn.options.node_radius_quantity is None
    cn.set_node_radius_quantity("n")
    cn.set_edge_radius_quantity("e")
    cn.remove_quantity("n")
    assert cn.options.node_radius_quantity is None
    cn.remove_all_quantities()
    assert cn.options.edge_radius_quantity is None


def test_incident_mean_skips_nan():
    edges = np.array([[0, 1], [1, 2]], np.uint32)
    out = incident_mean(edges, 4, np.array([np.nan, 2.0]))
    assert np.isnan(out[0]) and out[1] == 2.0 and out[2] == 2.0 and np.isnan(out[3])
    rgba = incident_mean(edges, 3, np.array([[1.0, 0, 0, 1], [0, 1.0, 0, 1]]))
    np.testing.assert_allclose(rgba[1], [0.5, 0.5, 0, 1])


# --- updates and registry ---------------------------------------------------------------------


def test_update_node_positions(cn):
    v = cn.data_version
    cn.update_node_positions(NODES + 1.0)
    assert cn.data_version == v + 1
    np.testing.assert_array_equal(cn.nodes, NODES + 1.0)
    cn.update_node_positions(NODES[:, :2])
    np.testing.assert_array_equal(cn.nodes[:, 2], 0.0)
    with pytest.raises(ValueError, match="'nodes'"):
        cn.update_node_positions(NODES[:3])
    assert cn.data_version == v + 2


def test_registry_functions(cn):
    assert ps.has_curve_network("cn") and ps.get_curve_network("cn") is cn
    assert not ps.has_point_cloud("cn")
    with pytest.raises(ValueError):
        ps.get_curve_network("nope")
    with pytest.raises(TypeError, match="'name'"):
        ps.has_curve_network(3)
    other = ps.register_curve_network("cn", NODES, "loop")
    assert ps.get_curve_network("cn") is other
    ps.remove_curve_network("cn")
    assert not ps.has_curve_network("cn")
    with pytest.raises(ValueError):
        ps.remove_curve_network("cn")
    ps.remove_curve_network("cn", error_if_absent=False)
    assert isinstance(other, ps.CurveNetwork)


def test_extents_come_from_the_nodes(cn):
    low, high = ps.get_bounding_box()
    np.testing.assert_allclose(low, NODES.min(axis=0))
    np.testing.assert_allclose(high, NODES.max(axis=0))
