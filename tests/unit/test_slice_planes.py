"""Slice planes: polyscope's API, validation, many planes, per-structure settings (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene
from sciscope.core.slice_plane import MAX_SLICE_PLANES, kept_by
from sciscope.structures.volume_slice import cell_topology, kept_cells
from tests.grids import hex_grid


def test_add_get_remove_by_name():
    p = ps.add_scene_slice_plane()
    q = ps.add_slice_plane("mine")
    assert p.get_name() == "Scene Slice Plane 0" and q.get_name() == "mine"
    assert ps.get_slice_plane("mine") is q
    assert [s.get_name() for s in ps.get_all_slice_planes()] == ["Scene Slice Plane 0", "mine"]
    ps.remove_slice_plane("mine")
    with pytest.raises(ValueError, match="mine"):
        ps.get_slice_plane("mine")
    p.remove()
    assert len(scene.slice_planes) == 0
    ps.add_slice_plane()
    ps.add_slice_plane()
    ps.remove_last_scene_slice_plane()
    assert len(ps.get_all_slice_planes()) == 1
    ps.remove_all_slice_planes()
    assert ps.get_all_slice_planes() == []


def test_defaults_and_setters():
    p = ps.add_slice_plane()
    assert np.allclose(p.get_center(), 0) and np.allclose(p.get_normal(), (1, 0, 0))
    assert p.get_active() and p.get_draw_plane() and p.get_draw_widget()
    assert p.get_transparency() == 0.5
    p.set_pose((1, 2, 3), (0, 0, -2))
    assert np.allclose(p.get_center(), (1, 2, 3)) and np.allclose(p.get_normal(), (0, 0, -1))
    p.set_active(False)
    p.set_draw_plane(False)
    p.set_draw_widget(False)
    p.set_color((1, 0, 0))
    p.set_grid_line_color((0, 1, 0))
    p.set_transparency(0.25)
    assert not (p.get_active() or p.get_draw_plane() or p.get_draw_widget())
    assert p.get_color() == (1, 0, 0) and p.get_grid_line_color() == (0, 1, 0)
    assert p.get_transparency() == 0.25
    assert scene.slice_planes.active_planes() == []


@pytest.mark.parametrize("call, err", [
    (lambda p: p.set_pose((0, 0, 0), (0, 0, 0)), ValueError),
    (lambda p: p.set_pose((0, np.nan, 0), (1, 0, 0)), ValueError),
    (lambda p: p.set_pose((0, 0), (1, 0, 0)), ValueError),
    (lambda p: p.set_pose((0, 0, 0), (np.inf, 0, 0)), ValueError),
    (lambda p: p.set_transparency(2.0), ValueError),
    (lambda p: p.set_color((1, 0)), ValueError),
    (lambda p: p.set_active("yes"), TypeError),
])
def test_bad_input_leaves_the_plane_unchanged(call, err):
    p = ps.add_slice_plane()
    p.set_pose((0.5, 0, 0), (0, 1, 0))
    before = (p.get_center(), p.get_normal(), p.get_transparency(), p.get_color())
    with pytest.raises(err):
        call(p)
    after = (p.get_center(), p.get_normal(), p.get_transparency(), p.get_color())
    assert all(np.array_equal(a, b) for a, b in zip(before, after, strict=True))


def test_name_errors():
    ps.add_slice_plane("a")
    with pytest.raises(ValueError, match="already"):
        ps.add_slice_plane("a")
    with pytest.raises(ValueError):
        ps.remove_slice_plane("nope")
    with pytest.raises(TypeError):
        ps.get_slice_plane(3)


def test_many_planes_up_to_the_limit():
    planes = [ps.add_slice_plane() for _ in range(MAX_SLICE_PLANES)]
    assert len({p.get_name() for p in planes}) == MAX_SLICE_PLANES >= 8
    with pytest.raises(ValueError, match="at most"):
        ps.add_slice_plane()
    assert len(ps.get_all_slice_planes()) == MAX_SLICE_PLANES


def test_eight_planes_cut_a_point_set():
    rng = np.random.default_rng(1)
    pts = rng.uniform(-1, 1, (2000, 3))
    planes = []
    for k in range(8):
        a = 2 * np.pi * k / 8
        p = ps.add_slice_plane()
        p.set_pose((0, 0, 0), (np.cos(a), np.sin(a), 0))
        planes.append(p)
    keep = kept_by(planes, pts)
    angle = np.arctan2(pts[:, 1], pts[:, 0])
    # Only the ray of directions common to all eight half-spaces survives: none.
    assert keep.sum() == 0 or np.all(np.abs(angle[keep]) < 1e-6)
    one = kept_by(planes[:1], pts)
    assert np.array_equal(one, pts[:, 0] >= 0)


def test_ignore_flags_per_structure():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    p = ps.add_slice_plane("cut")
    assert not pc.get_ignore_slice_plane(p)
    pc.set_ignore_slice_plane(p, True)
    assert pc.get_ignore_slice_plane("cut") and pc.ignored_slice_planes() == {"cut"}
    pc.set_ignore_slice_plane("cut", False)
    assert not pc.get_ignore_slice_plane(p)
    with pytest.raises(ValueError, match="nope"):
        pc.set_ignore_slice_plane("nope", True)
    with pytest.raises(TypeError):
        pc.set_ignore_slice_plane(p, "yes")
    with pytest.raises(TypeError):
        pc.set_ignore_slice_plane(3, True)
    p.remove()
    with pytest.raises(ValueError, match="removed"):
        pc.get_ignore_slice_plane(p)


def test_cull_whole_elements_defaults():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    vm = ps.register_volume_mesh("v", np.eye(4, 3), tets=[[0, 1, 2, 3]])
    assert not pc.get_cull_whole_elements() and vm.get_cull_whole_elements()
    vm.set_cull_whole_elements(False)
    assert not vm.get_cull_whole_elements()
    with pytest.raises(TypeError):
        vm.set_cull_whole_elements(1.5)


def test_whole_cell_culling_keeps_crossing_cells_and_their_boundary():
    verts, hexes = hex_grid(4)
    vm = ps.register_volume_mesh("v", verts, hexes=hexes)
    keep = kept_cells(verts.astype(float), vm.cells, [(np.array([1.0, 0, 0]), 0.1)])
    # Columns x in [0, 0.5], [0.5, 1] stay (the first crosses x = 0.1): 2 of 4 layers.
    assert keep.sum() == 32
    topo = cell_topology(vm.vertices, vm.cells, keep)
    # A 2 x 4 x 4 box of hexes: 2 * (2*4 + 2*4 + 4*4) = 64 boundary quads.
    assert topo.polygons.n_faces == 64
    assert set(np.unique(topo.face_cell)) <= set(np.nonzero(keep)[0])
    empty = cell_topology(vm.vertices, vm.cells, np.zeros(len(keep), bool))
    assert empty.polygons.n_faces == 0 and empty.triangulation.corners.shape[0] == 0
