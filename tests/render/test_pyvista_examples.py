"""pyvista's bundled example datasets through ``sciscope.register``, on the real renderer.

Only datasets shipped inside pyvista are used; one that would need a download is skipped.
"""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import alpha_mask, save_on_failure

pytestmark = pytest.mark.render

pv = pytest.importorskip("pyvista")
examples = pytest.importorskip("pyvista.examples")


def _load(loader: str):
    try:
        return getattr(examples, loader)()
    except Exception as exc:  # noqa: BLE001 - missing file or download needed: no network here
        pytest.skip(f"pyvista.examples.{loader} is not available offline: {exc}")


def _render(artifacts_dir, name: str, eye=None, target=None) -> np.ndarray:
    ps.set_ground_plane_mode("none")
    ps.reset_camera_to_home_view()
    if eye is not None:
        ps.look_at(eye, target)
    img = ps.screenshot_to_buffer(transparent_bg=True)
    mask = alpha_mask(img)
    if mask.mean() < 0.02:
        save_on_failure(img, artifacts_dir, f"pyvista_example_{name}")
    assert mask.mean() > 0.02, f"{name}: only {mask.mean():.2%} of the pixels are covered"
    return img


def _distinct_colors(img: np.ndarray) -> int:
    shown = img[alpha_mask(img)][:, :3].astype(int)
    return len(np.unique(shown // 8, axis=0))


@pytest.mark.parametrize(("loader", "cell_type"), [("load_hexbeam", "hex"),
                                                    ("load_tetbeam", "tet")])
def test_beams_become_volume_meshes(loader, cell_type, offscreen_128, artifacts_dir):
    data = _load(loader)
    mesh = ps.register(data, loader)
    assert isinstance(mesh, ps.VolumeMesh)
    assert mesh.n_cells() == data.n_cells
    assert set(mesh.cell_types()) == {cell_type}
    np.testing.assert_allclose(mesh.vertices, np.asarray(data.points))
    for key in list(data.point_data) + list(data.cell_data):
        assert key in mesh.quantities
    _render(artifacts_dir, loader)


def test_hexbeam_active_cell_scalars_are_enabled_and_colored(offscreen_128, artifacts_dir):
    data = _load("load_hexbeam")
    mesh = ps.register(data, "hexbeam")
    active = data.active_scalars_name
    assert mesh.quantities[active].is_enabled()
    # From the side (the beam runs along z) its 10 layers of cells show different colors.
    img = _render(artifacts_dir, "hexbeam_scalars", eye=(7.0, 3.0, 2.5), target=(0.5, 0.5, 2.5))
    assert _distinct_colors(img) > 10  # a colormap over the beam, not one flat color


def test_uniform_becomes_a_volume_grid(offscreen_128, artifacts_dir):
    data = _load("load_uniform")
    grid = ps.register(data, "uniform")
    assert isinstance(grid, ps.VolumeGrid)
    for key in list(data.point_data) + list(data.cell_data):
        assert key in grid.quantities
    assert any(q.is_enabled() for q in grid.quantities.values())
    img = _render(artifacts_dir, "uniform")
    assert _distinct_colors(img) > 10


def test_random_hills_is_a_surface_with_its_elevation_scalar(offscreen_128, artifacts_dir):
    data = _load("load_random_hills")
    mesh = ps.register(data, "hills")
    assert isinstance(mesh, ps.SurfaceMesh)
    assert mesh.n_vertices() == data.n_points
    elevation = mesh.quantities["Elevation"]
    assert type(elevation).__name__ == "ScalarQuantity"
    assert elevation.is_enabled()  # pyvista's active scalars
    np.testing.assert_allclose(np.ravel(elevation.values), np.asarray(data["Elevation"]),
                               rtol=1e-6)
    img = _render(artifacts_dir, "random_hills")
    assert _distinct_colors(img) > 10


def test_sphere_vectors_carries_a_vector_quantity(offscreen_128, artifacts_dir):
    data = _load("load_sphere_vectors")
    mesh = ps.register(data, "sphere")
    assert isinstance(mesh, ps.SurfaceMesh)
    vectors = mesh.quantities["vectors"]
    assert type(vectors).__name__ == "VectorQuantity"
    assert vectors.arrows.reshape(-1, 3).shape == (data.n_points, 3)
    arrows = vectors.arrows.reshape(-1, 3)
    np.testing.assert_allclose(arrows, np.asarray(data["vectors"]), rtol=1e-6)
    vectors.set_enabled(False)
    bare = alpha_mask(_render(artifacts_dir, "sphere_no_vectors")).sum()
    vectors.set_enabled(True)
    with_arrows = alpha_mask(_render(artifacts_dir, "sphere_vectors")).sum()
    assert with_arrows > bare  # the arrows stick out of the sphere
