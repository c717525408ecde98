"""sciscope.register: trimesh / pyvista / meshio / numpy objects -> structures + quantities."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import trimesh

import sciscope as ps
from sciscope.quantities import (
    ColorQuantity,
    ParameterizationQuantity,
    ScalarQuantity,
    VectorQuantity,
)


def _kinds(structure) -> dict:
    return {name: (type(q).__name__, q.defined_on) for name, q in structure.quantities.items()}


def _sphere():
    mesh = trimesh.creation.icosphere(subdivisions=1)
    nv, nf = len(mesh.vertices), len(mesh.faces)
    mesh.vertex_attributes["height"] = mesh.vertices[:, 2].copy()
    mesh.vertex_attributes["normal_dir"] = mesh.vertices.copy()
    mesh.face_attributes["index"] = np.arange(nf, dtype=float)
    mesh.face_attributes["tint"] = np.full((nf, 3), 200, np.uint8)
    return mesh, nv, nf


# --- trimesh -----------------------------------------------------------------------------
def test_trimesh_vertex_colors_and_attributes():
    mesh, nv, nf = _sphere()
    mesh.visual.vertex_colors = np.tile(np.array([255, 0, 0, 255], np.uint8), (nv, 1))
    sm = ps.register(mesh, "sphere")
    assert isinstance(sm, ps.SurfaceMesh) and sm.n_vertices() == nv and sm.n_faces() == nf
    assert _kinds(sm) == {
        "colors": ("ColorQuantity", "vertices"),
        "height": ("ScalarQuantity", "vertices"),
        "normal_dir": ("VectorQuantity", "vertices"),
        "index": ("ScalarQuantity", "faces"),
        "tint": ("ColorQuantity", "faces"),
    }
    assert sm.quantities["colors"].is_enabled()
    np.testing.assert_allclose(sm.quantities["colors"].values[0], [1, 0, 0, 1])
    assert ps.has_surface_mesh("sphere")


def test_trimesh_face_colors_and_uv():
    box = trimesh.creation.box()
    box.visual.face_colors = [0, 255, 0, 255]
    sm = ps.register(box)
    assert _kinds(sm)["colors"] == ("ColorQuantity", "faces")
    tex = trimesh.creation.box()
    uv = np.random.default_rng(0).random((8, 2))
    tex.visual = trimesh.visual.TextureVisuals(uv=uv)
    sm2 = ps.register(tex, "textured")
    q = sm2.quantities["uv"]
    assert isinstance(q, ParameterizationQuantity)
    np.testing.assert_allclose(q.values, uv, atol=1e-6)


def test_default_names_from_metadata_and_counter():
    a = trimesh.creation.box()
    a.metadata["name"] = "crate"
    assert ps.register(a).name == "crate"
    b = trimesh.creation.box()
    assert ps.register(b).name == "Trimesh 1"
    assert ps.register(trimesh.creation.box()).name == "Trimesh 2"
    assert ps.register(np.zeros((3, 3))).name.startswith("ndarray")
    c = trimesh.creation.box()
    c.metadata["file_name"] = "/data/scans/bunny.v2.ply"  # a loaded file: its stem
    assert ps.register(c).name == "bunny.v2"


def test_trimesh_point_cloud_and_path():
    pts = np.random.default_rng(1).random((10, 3))
    pc = ps.register(trimesh.PointCloud(pts, colors=np.full((10, 4), 128, np.uint8)))
    assert isinstance(pc, ps.PointCloud) and pc.n_points() == 10
    assert isinstance(pc.quantities["colors"], ColorQuantity)
    path = trimesh.load_path(np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 1]], float))
    cn = ps.register(path, "path")
    assert isinstance(cn, ps.CurveNetwork)
    np.testing.assert_array_equal(cn.edges, [[0, 1], [1, 2], [2, 3]])


def test_trimesh_scene_places_nodes():
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box(), node_name="left",
                       transform=trimesh.transformations.translation_matrix([-2, 0, 0]))
    scene.add_geometry(trimesh.creation.icosphere(), node_name="right",
                       transform=trimesh.transformations.translation_matrix([2, 0, 0]))
    group = ps.register(scene, "sc")
    assert isinstance(group, ps.Group) and group.name == "sc"
    out = {s.name: s for s in group.child_structures()}
    assert set(out) == {"sc/left", "sc/right"}
    np.testing.assert_allclose(out["sc/left"].get_transform()[:3, 3], [-2, 0, 0])
    np.testing.assert_allclose(out["sc/right"].get_transform()[:3, 3], [2, 0, 0])


def test_real_data_spot_through_trimesh(data_dir):
    path = data_dir / "spot.obj"
    if not path.exists():
        pytest.skip("spot.obj absent")
    mesh = trimesh.load(path, force="mesh")
    sm = ps.register(mesh)
    assert sm.n_faces() == len(mesh.faces)
    if mesh.visual.kind == "texture":
        assert isinstance(sm.quantities["uv"], ParameterizationQuantity)


# --- pyvista -----------------------------------------------------------------------------
pv = pytest.importorskip("pyvista")


def test_pyvista_polydata_surface_with_arrays():
    sphere = pv.Sphere(theta_resolution=12, phi_resolution=8)
    sphere.point_data["z"] = sphere.points[:, 2]
    sphere.cell_data["id"] = np.arange(sphere.n_cells)
    sphere.point_data["rgb"] = np.full((sphere.n_points, 3), 90, np.uint8)
    sphere.set_active_scalars("z")
    sm = ps.register(sphere, "pv")
    kinds = _kinds(sm)
    assert kinds["z"] == ("ScalarQuantity", "vertices")
    assert kinds["id"] == ("ScalarQuantity", "faces")
    assert kinds["rgb"] == ("ColorQuantity", "vertices")
    assert kinds["Normals"] == ("VectorQuantity", "vertices")
    assert sm.quantities["z"].is_enabled() and not sm.quantities["id"].is_enabled()


def test_pyvista_texture_coordinates_and_mixed_polygons():
    plane = pv.Plane(i_resolution=3, j_resolution=2)
    sm = ps.register(plane, "plane")
    assert isinstance(sm.quantities["TextureCoordinates"], ParameterizationQuantity)
    assert sm.n_faces() == 6
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0.5, 0]], float)
    mixed = pv.PolyData(pts, faces=[4, 0, 1, 2, 3, 3, 1, 4, 2])
    sm2 = ps.register(mixed, "mixed")
    np.testing.assert_array_equal(sm2.polygons.degrees(), [4, 3])


def test_pyvista_lines_and_points():
    lines = pv.PolyData(np.random.default_rng(2).random((5, 3)), lines=[3, 0, 1, 2, 2, 3, 4])
    lines.cell_data["w"] = np.array([1.0, 2.0])
    cn = ps.register(lines, "lines")
    assert isinstance(cn, ps.CurveNetwork)
    np.testing.assert_array_equal(cn.edges, [[0, 1], [1, 2], [3, 4]])
    np.testing.assert_allclose(cn.quantities["w"].values, [1, 1, 2])
    cloud = pv.PolyData(np.random.default_rng(3).random((7, 3)))
    cloud.point_data["v"] = np.ones((7, 3))
    pc = ps.register(cloud)
    assert isinstance(pc, ps.PointCloud) and isinstance(pc.quantities["v"], VectorQuantity)


def test_pyvista_image_is_a_volume_grid():
    assert isinstance(ps.register(pv.ImageData(dimensions=(3, 3, 3))), ps.VolumeGrid)


def test_unmapped_array_warns_and_is_skipped():
    sphere = pv.Sphere(theta_resolution=6, phi_resolution=4)
    sphere.point_data["pair"] = np.ones((sphere.n_points, 2))
    with pytest.warns(UserWarning, match="pair"):
        sm = ps.register(sphere, "warn")
    assert "pair" not in sm.quantities


# --- meshio ------------------------------------------------------------------------------
def test_meshio_surface_lines_points():
    meshio = pytest.importorskip("meshio")
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0]], float)
    m = meshio.Mesh(pts, [("triangle", np.array([[0, 1, 2], [0, 2, 3]])),
                          ("quad", np.array([[1, 4, 2, 2]]))],
                    point_data={"t": np.arange(5.0)},
                    cell_data={"c": [np.array([1.0, 2.0]), np.array([3.0])]})
    sm = ps.register(m, "mio")
    assert sm.n_faces() == 3
    assert _kinds(sm) == {"t": ("ScalarQuantity", "vertices"), "c": ("ScalarQuantity", "faces")}
    np.testing.assert_allclose(sm.quantities["c"].values, [1, 2, 3])
    lines = meshio.Mesh(pts, [("line", np.array([[0, 1], [1, 2]]))])
    assert isinstance(ps.register(lines, "mio lines"), ps.CurveNetwork)
    cloud = meshio.Mesh(pts, [("vertex", np.arange(5)[:, None])])
    assert isinstance(ps.register(cloud, "mio pts"), ps.PointCloud)
    tets = meshio.Mesh(pts, [("tetra", np.array([[0, 1, 2, 4]]))])
    assert isinstance(ps.register(tets, "mio tets"), ps.VolumeMesh)


# --- numpy -------------------------------------------------------------------------------
def test_numpy_tuples_and_points():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    assert isinstance(ps.register((v, np.array([[0, 1, 2], [1, 3, 2]])), "vf"), ps.SurfaceMesh)
    assert isinstance(ps.register((v, np.array([[0, 1], [1, 2]])), "ve"), ps.CurveNetwork)
    assert isinstance(ps.register((v, [[0, 1, 3, 2]]), "ragged"), ps.SurfaceMesh)
    assert isinstance(ps.register(v, "pts"), ps.PointCloud)
    with pytest.raises(ValueError, match="face array"):
        ps.register((v, np.array([0, 1, 2])), "bad")


def test_unknown_type_lists_supported():
    with pytest.raises(TypeError, match=r"builtins\.dict.*trimesh\.Trimesh.*pyvista\.PolyData"):
        ps.register({"a": 1})
    with pytest.raises(TypeError):
        ps.register(trimesh.creation.box(), name=3)
    assert ps.get_all_structures() == []


def test_registration_options_pass_through():
    sm = ps.register(trimesh.creation.box(), "opt", color=(0.1, 0.2, 0.3), enabled=False)
    assert sm.get_color() == pytest.approx((0.1, 0.2, 0.3)) and not sm.is_enabled()
    with pytest.raises(TypeError, match="bogus"):
        ps.register(trimesh.creation.box(), "opt2", bogus=1)


# --- round trips -------------------------------------------------------------------------
def test_round_trip_trimesh():
    mesh, nv, nf = _sphere()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sm = ps.register(mesh, "rt")
    sm.add_color_quantity("c", np.full((nv, 3), 0.5), enabled=True)
    back = sm.to_trimesh()
    np.testing.assert_allclose(back.vertices, mesh.vertices, atol=1e-6)
    np.testing.assert_array_equal(back.faces, mesh.faces)
    np.testing.assert_allclose(back.vertex_attributes["height"], mesh.vertices[:, 2], atol=1e-6)
    np.testing.assert_allclose(back.face_attributes["index"], np.arange(nf))
    assert back.visual.kind == "vertex"
    again = ps.register(back, "rt2")
    assert set(again.quantities) >= {"height", "index", "normal_dir"}


def test_round_trip_pyvista_and_polygons():
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0.5, 0]], float)
    sm = ps.register_surface_mesh("poly", v, [[0, 1, 2, 3], [1, 4, 2]])
    sm.add_scalar_quantity("s", np.arange(5.0), enabled=True)
    sm.add_scalar_quantity("f", np.array([1.0, 2.0]), defined_on="faces")
    sm.add_parameterization_quantity("uv", v[:, :2])
    pd = ps.to_pyvista(sm)
    assert pd.n_cells == 2 and pd.active_scalars_name == "s"
    np.testing.assert_allclose(pd.cell_data["f"], [1, 2])
    back = ps.register(pd, "poly back")
    np.testing.assert_array_equal(back.polygons.degrees(), [4, 3])
    assert isinstance(back.quantities["uv"], ParameterizationQuantity)
    assert isinstance(back.quantities["s"], ScalarQuantity) and back.quantities["s"].is_enabled()
    tm = sm.to_trimesh()  # polygons fan-triangulated, face values follow
    assert len(tm.faces) == 3
    np.testing.assert_allclose(tm.face_attributes["f"], [1, 1, 2])


def test_round_trip_points_and_curves():
    pts = np.random.default_rng(4).random((6, 3))
    pc = ps.register_point_cloud("p", pts)
    pc.add_scalar_quantity("s", np.arange(6.0))
    assert ps.to_pyvista(pc).point_data["s"].shape == (6,)
    assert ps.to_trimesh(pc).vertices.shape == (6, 3)
    cn = ps.register_curve_network("c", pts, "line")
    cn.add_scalar_quantity("e", np.arange(5.0), defined_on="edges")
    pd = ps.to_pyvista(cn)
    assert pd.n_lines == 5 and pd.cell_data["e"].shape == (5,)
    path = ps.to_trimesh(cn)
    assert len(path.entities) == 5
    with pytest.raises(TypeError, match="to_trimesh"):
        ps.to_trimesh("nope")


# --- soft dependencies -------------------------------------------------------------------
def test_import_sciscope_loads_no_soft_dependency():
    import subprocess
    import sys

    code = ("import sys, sciscope, sciscope.geometry; "
            "print(sorted(m for m in ('pyvista', 'meshio', 'igl', 'vtk') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_missing_package_names_the_extra(monkeypatch):
    import sys

    from sciscope.adapters import require

    monkeypatch.setitem(sys.modules, "pyvista", None)  # makes `import pyvista` fail
    with pytest.raises(ImportError, match=r"sciscope\[pyvista\]"):
        require("pyvista")
    sm = ps.register_surface_mesh("m", np.eye(3), [[0, 1, 2]])
    with pytest.raises(ImportError, match="pyvista"):
        sm.to_pyvista()
