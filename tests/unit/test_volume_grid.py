"""Volume grids without a GPU: dims and bounds, element order, quantities, isosurfaces."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import sciscope as ps


def _grid(dims=(3, 4, 5), low=(-1, -1, -1), high=(1, 1, 1), **kw):
    return ps.register_volume_grid("g", dims, low, high, **kw)


def test_counts_dims_and_spacing():
    g = _grid()
    assert g.type_name == "Volume Grid"
    assert g.n_nodes() == 60 and g.n_cells() == 2 * 3 * 4
    node_dim, cell_dim = g.get_grid_node_dim(), g.get_grid_cell_dim()
    # numpy arrays as polyscope returns them, so `(dims == (3, 4, 5)).all()` works
    assert isinstance(node_dim, np.ndarray) and isinstance(cell_dim, np.ndarray)
    assert node_dim.tolist() == [3, 4, 5] and cell_dim.tolist() == [2, 3, 4]
    assert (node_dim == (3, 4, 5)).all()
    assert np.allclose(g.grid_spacing(), [1.0, 2 / 3, 0.5])
    assert g.element_counts() == {"nodes": 60, "cells": 24}
    assert np.allclose(g.get_bound_min(), -1) and np.allclose(g.get_bound_max(), 1)
    assert ps.has_volume_grid("g") and ps.get_volume_grid("g") is g


def test_node_order_is_x_fastest():
    g = _grid()
    p = g.node_positions()
    assert np.allclose(p[0], [-1, -1, -1])
    assert np.allclose(p[1], [0, -1, -1])  # x moves first
    assert np.allclose(p[3], [-1, -1 + 2 / 3, -1])
    assert np.allclose(p[-1], [1, 1, 1])
    c = g.cell_centers()
    assert np.allclose(c[0], [-0.5, -1 + 1 / 3, -0.75])


@pytest.mark.parametrize("dims, low, high, exc", [
    ((1, 3, 3), (0, 0, 0), (1, 1, 1), ValueError),
    ((3, 3), (0, 0, 0), (1, 1, 1), ValueError),
    ((2.5, 3, 3), (0, 0, 0), (1, 1, 1), ValueError),
    ((3, 3, 3), (0, 0, 0), (1, 0, 1), ValueError),
    ((3, 3, 3), (0, 0, np.nan), (1, 1, 1), ValueError),
    ("abc", (0, 0, 0), (1, 1, 1), (ValueError, TypeError)),
])
def test_bad_dims_and_bounds_register_nothing(dims, low, high, exc):
    with pytest.raises(exc):
        ps.register_volume_grid("g", dims, low, high)
    assert not ps.has_volume_grid("g")


def test_options_and_bad_options():
    g = _grid(edge_width=1.5, cube_size_factor=0.2, color=(1, 0, 0), material="flat")
    assert g.get_edge_width() == 1.5 and g.get_cube_size_factor() == 0.2
    assert g.get_color() == (1, 0, 0) and g.get_material() == "flat"
    with pytest.raises(ValueError):
        g.set_cube_size_factor(1.5)
    with pytest.raises((ValueError, TypeError)):
        ps.register_volume_grid("h", (3, 3, 3), (0, 0, 0), (1, 1, 1), color="nope")
    assert not ps.has_volume_grid("h")


def test_grid_shaped_values_flatten_fortran_order():
    g = _grid()
    vals = np.random.default_rng(0).random((3, 4, 5))
    q = g.add_scalar_quantity("s", vals)
    assert q.values.shape == (60,)
    assert q.values[1] == pytest.approx(vals[1, 0, 0])
    assert q.values[3] == pytest.approx(vals[0, 1, 0])
    flat = g.add_scalar_quantity("f", vals.ravel(order="F"))
    assert np.array_equal(flat.values, q.values)
    cells = g.add_scalar_quantity("c", np.zeros((2, 3, 4)), defined_on="cells")
    assert cells.defined_on == "cells" and cells.values.shape == (24,)
    as32 = g.add_scalar_quantity("f32", vals.astype(np.float32))
    assert np.array_equal(as32.values, q.values)
    with pytest.raises(ValueError, match="'values'"):  # beyond float32: no silent inf
        g.add_scalar_quantity("big", np.full((3, 4, 5), 1e300))
    assert "big" not in g.quantities


def test_bad_values_leave_the_grid_unchanged():
    g = _grid()
    with pytest.raises(ValueError):
        g.add_scalar_quantity("s", np.zeros((3, 4, 4)))
    with pytest.raises(ValueError):
        g.add_scalar_quantity("s", np.zeros(59))
    with pytest.raises(ValueError):
        g.add_scalar_quantity("s", np.zeros(60), defined_on="faces")
    with pytest.raises(TypeError):
        g.add_scalar_quantity("s", np.zeros(60), not_an_option=1)
    with pytest.raises(ValueError):
        g.add_scalar_quantity("s", np.zeros(24), defined_on="cells", enable_isosurface_viz=True)
    with pytest.raises(TypeError):
        g.add_scalar_quantity_from_callable("s", 3.0)
    assert not g.quantities


def test_callable_quantity_sees_node_and_cell_positions():
    g = _grid()
    q = g.add_scalar_quantity_from_callable("x", lambda p: p[:, 0] + 10 * p[:, 2])
    assert np.allclose(q.values, g.node_positions() @ [1, 0, 10])
    c = g.add_scalar_quantity_from_callable("cx", lambda p: p[:, 1], defined_on="cells",
                                            enabled=True, cmap="reds")
    assert np.allclose(c.values, g.cell_centers()[:, 1])
    assert c.is_enabled() and c.options.cmap == "reds"


def test_isosurface_of_sphere_sdf_lies_on_the_sphere():
    n, r = 24, 0.6
    g = ps.register_volume_grid("g", (n, n, n), (-1, -1, -1), (1, 1, 1))
    q = g.add_scalar_quantity_from_callable(
        "sdf", lambda p: np.linalg.norm(p, axis=1) - r,
        enable_isosurface_viz=True, isosurface_level=0.0, isosurface_color=(0.2, 0.8, 0.2))
    assert q.get_isosurface_viz_enabled() and q.get_isosurface_color() == (0.2, 0.8, 0.2)
    V, F = q.isosurface()
    assert V.shape[0] > 100 and F.shape[1] == 3
    h = float(g.grid_spacing()[0])
    assert np.abs(np.linalg.norm(V, axis=1) - r).max() < h
    # Triangles face toward increasing values (outward for a signed distance).
    normals = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    assert (np.einsum("ij,ij->i", normals, V[F].mean(axis=1)) > 0).mean() > 0.99
    q.set_isosurface_level(0.2)
    V2, _ = q.isosurface()
    assert np.abs(np.linalg.norm(V2, axis=1) - (r + 0.2)).max() < h


def test_register_isosurface_as_mesh_creates_a_surface_mesh():
    g = ps.register_volume_grid("g", (16, 16, 16), (-1, -1, -1), (1, 1, 1))
    q = g.add_scalar_quantity_from_callable("sdf", lambda p: np.linalg.norm(p, axis=1) - 0.5,
                                            isosurface_color=(1, 0, 0))
    mesh = q.register_isosurface_as_mesh()
    assert ps.has_surface_mesh(mesh.name) and mesh.get_color() == (1, 0, 0)
    named = q.register_isosurface_as_mesh("iso")
    assert ps.get_surface_mesh("iso") is named
    assert named.n_vertices() == mesh.n_vertices()
    g.add_scalar_quantity_from_callable("sdf2", lambda p: np.linalg.norm(p, axis=1) - 0.5,
                                        register_isosurface_as_mesh_with_name="iso2")
    assert ps.has_surface_mesh("iso2")
    far = g.add_scalar_quantity("far", np.ones(16 ** 3))
    with pytest.raises(TypeError, match="mesh_name"):
        far.register_isosurface_as_mesh("")
    assert len(ps.get_all_structures()) == 4  # the grid and three meshes: nothing new


def test_empty_isosurface_registers_an_empty_mesh_with_a_warning(caplog):
    # polyscope registers the mesh whatever the level; a level outside the values is no error
    g = ps.register_volume_grid("g", (8, 8, 8), (0, 0, 0), (1, 1, 1))
    vals = np.random.default_rng(0).random((8, 8, 8))
    with caplog.at_level("WARNING", logger="sciscope"):
        q = g.add_scalar_quantity("v", vals, enable_isosurface_viz=True, isosurface_level=-0.2,
                                  register_isosurface_as_mesh_with_name="isomesh")
    assert ps.get_volume_grid("g").get_quantity("v") is q
    mesh = ps.get_surface_mesh("isomesh")
    assert mesh.n_faces() == 0
    assert "empty" in caplog.text and "isomesh" in caplog.text


def test_remove_volume_grid():
    _grid()
    ps.remove_volume_grid("g")
    assert not ps.has_volume_grid("g")


def test_enabling_an_isosurface_makes_it_in_the_background():
    """The isosurface (libigl's import with it: scipy.sparse) is made on a thread when it
    is turned on, as polyscope makes it when the quantity is added, and the frame's call
    then finds it made."""
    code = textwrap.dedent("""
        import sys
        import numpy as np
        import sciscope as ps
        from sciscope.structures import volume_grid

        grid = ps.register_volume_grid("g", (8, 8, 8), (-1, -1, -1), (1, 1, 1))
        q = grid.add_scalar_quantity("v", np.linspace(0, 1, 512), defined_on="nodes",
                                     enable_isosurface_viz=True, isosurface_level=0.3)
        thread = q._iso_thread
        thread.join(60)
        made = q._iso_cache
        calls = []
        real = volume_grid._marching_cubes
        volume_grid._marching_cubes = lambda *a: calls.append(a) or real(*a)
        V, F = q.isosurface()
        print("IGL", "igl" in sys.modules, thread.name, made[0][1], len(calls), len(F) > 0)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "IGL True sciscope-isosurface 0.3 0 True" in out.stdout, out.stdout


def test_libigl_is_not_imported_before_an_isosurface_is_turned_on():
    code = textwrap.dedent("""
        import sys
        import numpy as np
        import sciscope as ps

        grid = ps.register_volume_grid("g", (8, 8, 8), (-1, -1, -1), (1, 1, 1))
        q = grid.add_scalar_quantity("v", np.linspace(0, 1, 512), defined_on="nodes",
                                     enabled=True)
        print("IGL", "igl" in sys.modules)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "IGL False" in out.stdout, out.stdout


def test_the_isosurface_is_made_again_only_for_new_values_or_level(monkeypatch):
    from sciscope.structures import volume_grid

    grid = _grid((4, 4, 4))
    values = np.linspace(0, 1, 4 * 4 * 4)
    q = grid.add_scalar_quantity("v", values, defined_on="nodes", isosurface_level=0.5)
    calls = []
    real = volume_grid._marching_cubes
    monkeypatch.setattr(volume_grid, "_marching_cubes",
                        lambda *a: calls.append(a[2]) or real(*a))
    first = q.isosurface()
    q.set_isosurface_color((1.0, 0.0, 0.0))
    q.set_gridcube_viz_enabled(False)
    assert q.isosurface() is first and calls == [0.5]
    q.set_isosurface_level(0.25)
    q.isosurface()
    q.update_values(values[::-1].copy())
    q.isosurface()
    assert calls == [0.5, 0.25, 0.25]
