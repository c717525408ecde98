"""Sparse volume grids: validation, counts, visible-face culling, node/cell quantities."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps


def _row(n=2, origin=(0.0, 0.0, 0.0), width=0.5):
    return ps.register_sparse_volume_grid("g", origin, width, [[i, 0, 0] for i in range(n)])


def test_counts_and_type():
    g = _row(2)
    assert isinstance(g, ps.SparseVolumeGrid)
    assert g.type_name == "Sparse Volume Grid"
    assert ps.has_sparse_volume_grid("g") and ps.get_sparse_volume_grid("g") is g
    assert not ps.has_volume_mesh("g")
    assert g.n_cells() == 2 and g.n_nodes() == 12
    np.testing.assert_allclose(g.get_grid_cell_width(), [0.5, 0.5, 0.5])
    ps.remove_sparse_volume_grid("g")
    assert not ps.has_sparse_volume_grid("g")


def test_two_adjacent_cells_show_ten_faces():
    assert _row(2).n_faces() == 10


def test_culling_counts():
    assert _row(1).n_faces() == 6
    assert _row(3).n_faces() == 14
    block = [[i, j, k] for i in range(2) for j in range(2) for k in range(2)]
    assert ps.register_sparse_volume_grid("b", (0, 0, 0), 1.0, block).n_faces() == 24
    apart = ps.register_sparse_volume_grid("a", (0, 0, 0), 1.0, [[0, 0, 0], [2, 0, 0]])
    assert apart.n_faces() == 12
    diag = ps.register_sparse_volume_grid("d", (0, 0, 0), 1.0, [[0, 0, 0], [1, 1, 0]])
    assert diag.n_faces() == 12  # sharing an edge only: nothing culled


def test_geometry_and_negative_cells():
    g = ps.register_sparse_volume_grid("g", (1.0, 2.0, 3.0), (0.5, 1.0, 2.0),
                                       [[-1, 0, 0], [0, 0, 0]])
    lo, hi = g.vertices.min(axis=0), g.vertices.max(axis=0)
    np.testing.assert_allclose(lo, [0.5, 2.0, 3.0])
    np.testing.assert_allclose(hi, [1.5, 3.0, 5.0])
    np.testing.assert_allclose(g.element_positions("cells"),
                               [[0.75, 2.5, 4.0], [1.25, 2.5, 4.0]], atol=1e-6)
    assert g.n_faces() == 10


@pytest.mark.parametrize("kwargs, err", [
    ({"occupied_cells": [[0, 0]]}, ValueError),
    ({"occupied_cells": np.zeros((0, 3), int)}, ValueError),
    ({"occupied_cells": [[0.5, 0, 0]]}, TypeError),
    ({"occupied_cells": [[0, 0, 0], [0, 0, 0]]}, ValueError),
    ({"grid_cell_width": 0.0}, ValueError),
    ({"grid_cell_width": (1.0, -1.0, 1.0)}, ValueError),
    ({"origin": (0.0, np.nan, 0.0)}, ValueError),
    ({"color": "red"}, (TypeError, ValueError)),
    ({"bogus": 1}, (TypeError, ValueError)),
])
def test_bad_input_leaves_scene_unchanged(kwargs, err):
    args = {"origin": (0, 0, 0), "grid_cell_width": 1.0, "occupied_cells": [[0, 0, 0]]}
    args.update(kwargs)
    with pytest.raises(err):
        ps.register_sparse_volume_grid("g", **args)
    assert not ps.has_sparse_volume_grid("g")


def test_cell_and_node_quantities():
    g = _row(2)
    q = g.add_scalar_quantity("c", [1.0, 2.0], enabled=True)
    assert q.defined_on == "cells"
    with pytest.raises(ValueError):
        g.add_scalar_quantity("bad", [1.0, 2.0, 3.0])
    g.add_color_quantity("rgb", [[1, 0, 0], [0, 0, 1]], defined_on="cells")
    # node values given in an arbitrary order (and with an extra node) are reordered
    nodes = np.array(g.node_indices)[::-1]
    nodes = np.vstack([nodes, [[9, 9, 9]]])
    vals = nodes[:, 0] * 10.0 + nodes[:, 2]
    qn = g.add_scalar_quantity("n", vals, defined_on="nodes", node_indices=nodes)
    expect = np.asarray(g.node_indices)[:, 0] * 10.0 + np.asarray(g.node_indices)[:, 2]
    np.testing.assert_allclose(qn.values, expect)
    with pytest.raises(ValueError, match="node_indices"):
        g.add_scalar_quantity("m", vals[:3], defined_on="nodes", node_indices=nodes[:3])
    with pytest.raises(ValueError, match="node_indices"):
        g.add_scalar_quantity("m", vals, defined_on="nodes")
    assert "m" not in g.quantities
