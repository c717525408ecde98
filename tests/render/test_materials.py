"""Materials: built-in matcaps shade by the base color, user images load and show."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import sciscope as ps

pytestmark = pytest.mark.render


def _sphere_image(material: str, color=(0.5, 0.5, 0.5)) -> np.ndarray:
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.zeros((1, 3)), material=material, color=color)
    pc.set_radius(0.5, relative=False)
    ps.look_at((0, 0, 3), (0, 0, 0))
    return ps.screenshot_to_buffer().astype(int)


def test_flat_material_shows_the_color_exactly(offscreen_128):
    img = _sphere_image("flat", (0.2, 0.4, 0.8))
    np.testing.assert_allclose(img[64, 64, :3], [51, 102, 204], atol=1)
    np.testing.assert_allclose(img[50, 80, :3], [51, 102, 204], atol=1)


def test_clay_is_lit_and_tinted_by_the_color(offscreen_128):
    red = _sphere_image("clay", (0.9, 0.1, 0.1))
    assert red[64, 64, 0] > 2 * red[64, 64, 1]
    # Lit from the upper left: brighter there than at the lower right.
    assert red[52, 52, :3].sum() > red[76, 76, :3].sum()


def test_normal_material_ignores_color(offscreen_128):
    a = _sphere_image("normal", (1.0, 0.0, 0.0))
    b = _sphere_image("normal", (0.0, 0.0, 1.0))
    np.testing.assert_array_equal(a, b)
    # Facing the camera the normal is +z: blue dominates at the center.
    assert a[64, 64, 2] > a[64, 64, 0] and a[64, 64, 2] > a[64, 64, 1]


def test_load_static_material_from_image(offscreen_128, tmp_path):
    path = tmp_path / "orange.png"
    Image.fromarray(np.full((32, 32, 3), (255, 128, 0), np.uint8)).save(path)
    ps.load_static_material("orange", str(path))
    img = _sphere_image("orange", (0.0, 0.0, 1.0))
    tonemapped = img[64, 64, :3]
    assert tonemapped[0] > 200 and 90 < tonemapped[1] < 200 and tonemapped[2] < 20


def test_load_blendable_material_from_four_images(offscreen_128, tmp_path):
    colors = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (0, 0, 0)]
    for channel, rgb in zip("rgbk", colors, strict=True):
        Image.fromarray(np.full((16, 16, 3), rgb, np.uint8)).save(tmp_path / f"m_{channel}.png")
    ps.load_blendable_material("unlit", filename_base=str(tmp_path / "m"), filename_ext=".png")
    img = _sphere_image("unlit", (0.0, 1.0, 0.0))
    assert img[64, 64, 1] > 200 and img[64, 64, 0] < 10 and img[64, 64, 2] < 10


def test_material_errors():
    with pytest.raises(FileNotFoundError):
        ps.load_static_material("x", "/nonexistent/file.png")
    with pytest.raises(ValueError, match="filenames"):
        ps.load_blendable_material("x", filenames=["a.png"])
    with pytest.raises(ValueError, match="built-in"):
        ps.load_static_material("clay", __file__)
    pc = ps.register_point_cloud("p", np.zeros((1, 3)))
    with pytest.raises(ValueError, match="'mat'"):
        pc.set_material("nonsense")
    assert pc.get_material() == "clay"


def test_builtin_materials_are_separable_and_mixed_images_are_not(tmp_path):
    from sciscope.core.materials import BUILTIN_MATERIALS, is_separable

    assert all(is_separable(m) for m in BUILTIN_MATERIALS)
    # A red image with some green in it: the green channel then depends on the red one.
    colors = [(255, 60, 0), (0, 255, 0), (0, 0, 255), (0, 0, 0)]
    for channel, rgb in zip("rgbk", colors, strict=True):
        Image.fromarray(np.full((16, 16, 3), rgb, np.uint8)).save(tmp_path / f"x_{channel}.png")
    ps.load_blendable_material("mixed", filename_base=str(tmp_path / "x"), filename_ext=".png")
    assert not is_separable("mixed")


def _lit_mesh_image() -> np.ndarray:
    import trimesh

    m = trimesh.creation.icosphere(subdivisions=3)
    verts = np.asarray(m.vertices)
    ps.set_ground_plane_mode("none")
    mesh = ps.register_surface_mesh("s", verts, np.asarray(m.faces), material="wax")
    mesh.add_scalar_quantity("x", verts[:, 0], enabled=True, cmap="turbo")
    ps.look_at((0, 0, 3), (0, 0, 0))
    return ps.screenshot_to_buffer().astype(int)


def test_one_and_two_layer_lighting_match_the_four_layer_blend(offscreen_128, monkeypatch):
    """Per-pixel colors (a scalar quantity) lit by one layer (E with a gray K in alpha),
    by two layers (E and K) and by the four-layer blend give the same picture up to
    half-float rounding."""
    from sciscope.core import materials
    from sciscope.render.engine import get_engine

    assert materials.material_constants("clay")["MATCAP_PACKED"]
    assert not materials.material_constants("jade")["MATCAP_PACKED"]  # its black is tinted
    one = _lit_mesh_image()
    monkeypatch.setattr(materials, "is_black_gray", lambda name: False)
    get_engine().shared._matcaps.clear()
    two = _lit_mesh_image()
    monkeypatch.setattr(materials, "is_separable", lambda name: False)
    get_engine().shared._matcaps.clear()
    four = _lit_mesh_image()
    covered = four[..., 3] > 0
    assert covered.sum() > 3000
    assert np.abs(two - four)[covered].max() <= 1
    assert np.abs(one - four)[covered].max() <= 1
    np.testing.assert_array_equal(one, two)  # the same half floats, blended the same
    assert len({tuple(px) for px in four[covered][:, :3]}) > 500  # really many colors
    get_engine().shared._matcaps.clear()
    four = _lit_mesh_image()
    covered = four[..., 3] > 0
    assert covered.sum() > 3000
    assert np.abs(two - four)[covered].max() <= 1
    assert len({tuple(px) for px in four[covered][:, :3]}) > 500  # really many colors
    get_engine().shared._matcaps.clear()
