"""sciscope.register for volumes and collections: VolumeMesh, VolumeGrid and groups."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import sciscope as ps

pv = pytest.importorskip("pyvista")

# VTK cell type ids
TETRA, VOXEL, HEXAHEDRON, WEDGE, PYRAMID, TRIANGLE, QUADRATIC_TETRA = 10, 11, 12, 13, 14, 5, 24


def _boundary_volume(vm) -> float:
    """Signed volume enclosed by the exterior triangles (divergence theorem)."""
    p = np.asarray(vm.vertices, np.float64)[vm.triangle_vertices.astype(np.int64)]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


def _closed_and_consistent(vm) -> bool:
    """Every directed exterior edge has exactly one reversed partner."""
    tri = vm.triangle_vertices.astype(np.int64)
    edges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    fwd = {tuple(e) for e in edges}
    return len(fwd) == len(edges) and all((b, a) in fwd for a, b in fwd)


def _voxel_grid():
    """One unit voxel in VTK's x-fastest corner order."""
    pts = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
    return pv.UnstructuredGrid(np.array([8, *range(8)]), np.array([VOXEL]), pts)


def _mixed_grid():
    """A voxel, a wedge on top of it, a pyramid beside it, a tet and a stray triangle."""
    pts = [[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)]   # 0-7 voxel
    pts += [[0, 0, 2], [1, 0, 2], [0, 1, 2]]                            # 8-10 wedge top
    pts += [[2.5, 0.5, 0.5]]                                            # 11 pyramid apex
    pts += [[5, 0, 0], [6, 0, 0], [5, 1, 0], [5, 0, 1]]                 # 12-15 tet
    cells = [8, *range(8),
             6, 4, 5, 6, 8, 9, 10,
             5, 1, 3, 7, 5, 11,
             4, 12, 13, 14, 15,
             3, 12, 13, 14]
    types = [VOXEL, WEDGE, PYRAMID, TETRA, TRIANGLE]
    grid = pv.UnstructuredGrid(np.array(cells), np.array(types), np.array(pts, float))
    grid.point_data["height"] = grid.points[:, 2].copy()
    grid.point_data["pos"] = grid.points.copy()
    grid.cell_data["id"] = np.arange(5.0)
    return grid


def test_voxel_is_reordered_to_an_outward_closed_hex():
    vm = ps.register(_voxel_grid(), "voxel")
    assert isinstance(vm, ps.VolumeMesh) and vm.n_cells() == 1
    assert vm.cell_types() == ["hex"]
    np.testing.assert_array_equal(vm.cells[0], [0, 1, 3, 2, 4, 5, 7, 6])
    assert vm.n_faces() == 6
    assert _closed_and_consistent(vm)
    assert _boundary_volume(vm) == pytest.approx(1.0)


def test_mixed_cells_counts_orders_and_quantities():
    with pytest.warns(UserWarning, match="dropped"):
        vm = ps.register(_mixed_grid(), "mixed")
    assert vm.n_cells() == 4 and vm.n_vertices() == 16
    assert vm.cell_types() == ["hex", "prism", "pyramid", "tet"]
    np.testing.assert_array_equal(vm.cells[1, :6], [4, 5, 6, 8, 9, 10])
    np.testing.assert_array_equal(vm.cells[2], [1, 3, 7, 5, 11, -1, -1, -1])
    kinds = {n: (type(q).__name__, q.defined_on) for n, q in vm.quantities.items()}
    assert kinds == {"height": ("ScalarQuantity", "vertices"),
                     "pos": ("VectorQuantity", "vertices"),
                     "id": ("ScalarQuantity", "cells")}
    # the triangle's value is gone with it; the rest keep their order
    np.testing.assert_allclose(vm.quantities["id"].values, [0, 1, 2, 3])
    # hex 1 + wedge 0.5 + pyramid (base 1, height 1.5) 0.5 + tet 1/6
    assert _boundary_volume(vm) == pytest.approx(1 + 0.5 + 0.5 + 1 / 6)


def test_quadratic_tet_uses_its_corners():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    mids = np.array([(pts[a] + pts[b]) / 2 for a, b in
                     [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)]])
    grid = pv.UnstructuredGrid(np.array([10, *range(10)]), np.array([QUADRATIC_TETRA]),
                               np.vstack([pts, mids]))
    vm = ps.register(grid, "quadratic")
    np.testing.assert_array_equal(vm.cells[0, :4], [0, 1, 2, 3])
    assert vm.cell_types() == ["tet"]


def test_surface_only_unstructured_grid_becomes_a_surface():
    grid = pv.UnstructuredGrid(np.array([3, 0, 1, 2]), np.array([TRIANGLE]),
                               np.eye(3))
    assert isinstance(ps.register(grid, "tri"), ps.SurfaceMesh)


def test_image_data_to_volume_grid():
    img = pv.ImageData(dimensions=(4, 3, 2), spacing=(0.5, 1.0, 2.0), origin=(1, 2, 3))
    img.point_data["x"] = img.points[:, 0].copy()
    img.cell_data["c"] = np.arange(img.n_cells, dtype=float)
    img.point_data["vec"] = img.points.copy()
    with pytest.warns(UserWarning, match="vec"):
        vg = ps.register(img, "img")
    assert isinstance(vg, ps.VolumeGrid)
    assert vg.get_grid_node_dim().tolist() == [4, 3, 2]
    np.testing.assert_allclose(vg.get_bound_min(), [1, 2, 3])
    np.testing.assert_allclose(vg.get_bound_max(), [2.5, 4, 5])
    # VTK and VolumeGrid both put x fastest: node positions match point for point
    np.testing.assert_allclose(vg.node_positions(), img.points, atol=1e-6)
    np.testing.assert_allclose(vg.quantities["x"].values, img.points[:, 0])
    assert vg.quantities["c"].defined_on == "cells"
    np.testing.assert_allclose(vg.quantities["c"].values, np.arange(6))
    assert "vec" not in vg.quantities
    np.testing.assert_allclose(vg.get_transform(), np.eye(4))


def test_image_direction_matrix_becomes_the_transform():
    rot = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    img = pv.ImageData(dimensions=(3, 2, 2), origin=(1, 0, 0), direction_matrix=rot)
    vg = ps.register(img, "rotated")
    t = vg.get_transform()
    local = np.c_[vg.node_positions().astype(np.float64), np.ones(vg.n_nodes())]
    np.testing.assert_allclose((local @ t.T)[:, :3], img.points, atol=1e-6)


def test_rectilinear_and_structured_grids_to_hexes():
    rg = pv.RectilinearGrid(np.array([0.0, 1, 3]), np.array([0.0, 1]), np.array([0.0, 2]))
    rg.cell_data["w"] = np.array([1.0, 2.0])
    vm = ps.register(rg, "rect")
    assert isinstance(vm, ps.VolumeMesh) and vm.n_cells() == 2
    assert vm.cell_types() == ["hex", "hex"]
    assert _boundary_volume(vm) == pytest.approx(3 * 1 * 2)
    assert _closed_and_consistent(vm)
    np.testing.assert_allclose(vm.quantities["w"].values, [1, 2])
    x, y, z = np.meshgrid([0.0, 1], [0.0, 1], [0.0, 1], indexing="ij")
    sg = pv.StructuredGrid(x, y, z)
    vm2 = ps.register(sg, "structured")
    assert vm2.n_cells() == 1 and abs(_boundary_volume(vm2)) == pytest.approx(1.0)


def test_multiblock_to_group_with_nested_group():
    inner = pv.MultiBlock({"ball": pv.Sphere(theta_resolution=8, phi_resolution=6)})
    blocks = pv.MultiBlock({"grid": pv.ImageData(dimensions=(2, 2, 2)),
                            "voxel": _voxel_grid(), "more": inner})
    group = ps.register(blocks, "blocks")
    assert isinstance(group, ps.Group) and group.name == "blocks"
    names = [s.name for s in group.child_structures()]
    assert names == ["blocks/grid", "blocks/voxel"]
    assert isinstance(ps.get_volume_grid("blocks/grid"), ps.VolumeGrid)
    (child,) = group.child_groups()
    assert child.name == "blocks/more"
    assert [s.name for s in child.child_structures()] == ["blocks/more/ball"]
    assert group.get_num_descendant_structures() == 3
    # a second one without a name gets a fresh group name
    g2 = ps.register(pv.MultiBlock({"v": _voxel_grid()}))
    assert g2.name != group.name and ps.has_group(g2.name)


def test_multiblock_failure_leaves_the_scene_unchanged():
    # the second block is a PointSet, which no converter takes
    blocks = pv.MultiBlock({"a": _voxel_grid(), "b": pv.PointSet(np.zeros((3, 3)))})
    with pytest.raises(TypeError, match="PointSet"):
        ps.register(blocks, "taken")
    assert not ps.has_group("taken")
    assert not ps.has_volume_mesh("taken/a")


def test_trimesh_scene_default_group_name():
    trimesh = pytest.importorskip("trimesh")
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box(), node_name="box")
    group = ps.register(scene)
    assert isinstance(group, ps.Group)
    assert [s.name for s in group.child_structures()] == [f"{group.name}/box"]


def test_meshio_volume_cells():
    meshio = pytest.importorskip("meshio")
    pts = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)]
                   + [[0.5, 0.5, 2.0]], float)
    hexa = np.array([[0, 1, 3, 2, 4, 5, 7, 6]])
    pyramid = np.array([[4, 5, 7, 6, 8]])
    m = meshio.Mesh(pts, [("triangle", np.array([[0, 1, 2]])), ("hexahedron", hexa),
                          ("pyramid", pyramid)],
                    point_data={"t": np.arange(9.0)},
                    cell_data={"c": [np.array([9.0]), np.array([1.0]), np.array([2.0])]})
    vm = ps.register(m, "mio volume")
    assert isinstance(vm, ps.VolumeMesh) and vm.cell_types() == ["hex", "pyramid"]
    np.testing.assert_allclose(vm.quantities["c"].values, [1, 2])
    assert vm.quantities["t"].defined_on == "vertices"
    assert _boundary_volume(vm) == pytest.approx(1 + 1 / 3)


def test_numpy_kind_volume_forces_tets_or_hexes():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    t = np.array([[0, 1, 2, 3]])
    assert isinstance(ps.register((v, t), "quads"), ps.SurfaceMesh)  # width 4: quads
    vm = ps.register((v, t), "tets", kind="volume")
    assert isinstance(vm, ps.VolumeMesh) and vm.cell_types() == ["tet"]
    cube = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
    hexes = np.array([[0, 1, 3, 2, 4, 5, 7, 6]])
    assert ps.register((cube, hexes), "hexes", kind="volume").cell_types() == ["hex"]
    with pytest.raises(ValueError, match="kind"):
        ps.register((v, t), "bad", kind="blob")
    assert not ps.has_surface_mesh("bad")


def test_no_warning_for_clean_grid():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ps.register(_voxel_grid(), "clean")
