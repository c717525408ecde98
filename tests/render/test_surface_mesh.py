"""Surface meshes on the real renderer: colormaps, face values, wireframes, back faces."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.colormaps import colormap_table

from .pixels import alpha_mask, linear_of_srgb, srgb_u8_of_linear

pytestmark = pytest.mark.render

# Two unit squares side by side in the z = 0 plane, seen straight on.
SQUARES_V = np.array(
    [[-1, -0.5, 0], [0, -0.5, 0], [1, -0.5, 0], [-1, 0.5, 0], [0, 0.5, 0], [1, 0.5, 0]], float
)
SQUARES_F = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
CENTERED_QUAD = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float) * 0.6


def _front_view(length_scale: float = 2.0) -> None:
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(length_scale)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))


def _lut_u8(name: str, index: int) -> np.ndarray:
    return np.round(colormap_table(name)[index, :3] * 255)


def test_face_scalar_colormap_ends_at_face_centers(offscreen_128):
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
    mesh.add_scalar_quantity("f", np.array([0.0, 1.0]), defined_on="faces", enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer()
    left, right = img[64, 40, :3].astype(int), img[64, 88, :3].astype(int)
    np.testing.assert_allclose(left, _lut_u8("viridis", 0), atol=1)
    np.testing.assert_allclose(right, _lut_u8("viridis", 255), atol=1)


def test_vertex_scalar_midpoint_color(offscreen_128):
    """Values 0 .. 1 across the mesh: the middle column shows the colormap's middle."""
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
    mesh.add_scalar_quantity("x", (SQUARES_V[:, 0] + 1) / 2, enabled=True, cmap="coolwarm")
    _front_view()
    img = ps.screenshot_to_buffer()
    table = colormap_table("coolwarm")
    # Column 64's center sits half a pixel right of x = 0; the view is 2 * half_h wide.
    half_h = 2.0 * 2.0 * np.tan(np.radians(22.5))
    t = (0.5 / 64 * half_h + 1) / 2
    pos = t * 255
    lo = int(np.floor(pos))
    w = pos - lo
    lin = (1 - w) * linear_of_srgb(table[lo, :3]) + w * linear_of_srgb(table[lo + 1, :3])
    np.testing.assert_allclose(img[60, 64, :3], srgb_u8_of_linear(lin), atol=2)


def test_face_scalar_is_flat_inside_each_face(offscreen_128):
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F)  # lit clay material
    mesh.add_scalar_quantity("f", np.array([0.2, 0.8]), defined_on="faces", enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer().astype(int)
    # The mesh covers rows 45..83 and columns 26..102; stay a pixel inside each face.
    left = img[47:82, 28:62, :3].reshape(-1, 3)
    right = img[47:82, 66:100, :3].reshape(-1, 3)
    assert np.ptp(left, axis=0).max() <= 1
    assert np.ptp(right, axis=0).max() <= 1
    assert np.abs(left[0] - right[0]).max() > 40


def test_polygon_interior_diagonals_are_not_drawn(offscreen_128):
    quad = ps.register_surface_mesh("quad", CENTERED_QUAD,
                                    [[0, 1, 2, 3]], material="flat", color=(1.0, 1.0, 1.0))
    quad.set_edge_width(3.0)
    quad.set_edge_color((0.0, 0.0, 0.0))
    _front_view()
    img = ps.screenshot_to_buffer().astype(int)
    # The fan diagonal joins corners 0 (-x, -y) and 2 (+x, +y): image rows grow downward.
    diag = [img[64 + k, 64 - k, :3] for k in range(-12, 13)]
    assert min(int(p.min()) for p in diag) >= 250
    # The polygon's own boundary is drawn black (left edge column of the quad).
    mask = alpha_mask(img.astype(np.uint8))
    cols = np.nonzero(mask[64])[0]
    assert img[64, cols[0], :3].max() < 60


def test_triangle_edges_all_drawn(offscreen_128):
    tris = ps.register_surface_mesh("tris", CENTERED_QUAD,
                                    [[0, 1, 2], [0, 2, 3]], material="flat",
                                    color=(1.0, 1.0, 1.0), edge_width=3.0)
    assert tris.get_edge_width() == 3.0
    _front_view()
    img = ps.screenshot_to_buffer().astype(int)
    diag = [img[64 + k, 64 - k, :3].max() for k in range(-12, 13)]
    assert max(diag) < 100


def test_transparent_background_alpha(offscreen_128):
    ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F)
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=True)
    assert img[5, 5, 3] == 0 and img[64, 40, 3] == 255
    opaque = ps.screenshot_to_buffer(transparent_bg=False)
    assert opaque[5, 5, 3] == 255
    np.testing.assert_array_equal(opaque[5, 5, :3], [255, 255, 255])
    ps.set_background_color((0.2, 0.4, 0.6))
    opaque = ps.screenshot_to_buffer(transparent_bg=False)
    np.testing.assert_allclose(opaque[5, 5, :3], [51, 102, 153], atol=1)


def test_color_quantity_uint8_and_flat_material(offscreen_128):
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
    mesh.add_color_quantity("c", np.array([[255, 0, 0], [0, 128, 255]], np.uint8),
                            defined_on="faces", enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 40, :3], [255, 0, 0], atol=1)
    np.testing.assert_allclose(img[64, 88, :3], [0, 128, 255], atol=1)


def test_nan_scalar_uses_missing_color(offscreen_128):
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
    q = mesh.add_scalar_quantity("f", np.array([np.nan, 1.0]), defined_on="faces",
                                 enabled=True)
    q.set_missing_color((1.0, 0.0, 1.0))
    assert q.get_vminmax() == pytest.approx((1.0, 1.0), abs=1e-4)
    _front_view()
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 40, :3], [255, 0, 255], atol=1)


def test_back_face_policies(offscreen_128):
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat",
                                    color=(0.0, 1.0, 0.0))
    _front_view()
    ps.look_at((0, 0, -5), (0, 0, 0))  # behind: we see the back faces
    mesh.set_back_face_policy("custom")
    mesh.set_back_face_color((1.0, 0.0, 0.0))
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 64, :3], [255, 0, 0], atol=1)
    mesh.set_back_face_policy("identical")
    img = ps.screenshot_to_buffer()
    np.testing.assert_allclose(img[64, 64, :3], [0, 255, 0], atol=1)
    mesh.set_back_face_policy("cull")
    img = ps.screenshot_to_buffer()
    assert img[64, 64, 3] == 0


def test_edge_and_corner_quantities_render(offscreen_128):
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
    edges = mesh.add_scalar_quantity("e", np.arange(mesh.n_edges(), dtype=float),
                                     defined_on="edges", enabled=True)
    _front_view()
    img_e = ps.screenshot_to_buffer()
    assert edges.is_enabled()
    corners = mesh.add_scalar_quantity("c", np.arange(mesh.n_corners(), dtype=float),
                                       defined_on="corners", enabled=True)
    img_c = ps.screenshot_to_buffer()
    assert corners.is_enabled() and not edges.is_enabled()
    # Both color the faces with more than one color (values vary across elements).
    for img in (img_e, img_c):
        colors = {tuple(p) for p in img[30:100:6, 10:118:6, :3].reshape(-1, 3)}
        assert len(colors) > 4


def test_update_vertex_positions_moves_mesh(offscreen_128):
    mesh = ps.register_surface_mesh("sq", SQUARES_V * 0.5, SQUARES_F)
    _front_view()
    before = alpha_mask(ps.screenshot_to_buffer())
    mesh.update_vertex_positions(SQUARES_V * 0.5 + [0.0, 0.6, 0.0])
    after = alpha_mask(ps.screenshot_to_buffer())
    assert np.nonzero(after.any(axis=1))[0].mean() < np.nonzero(before.any(axis=1))[0].mean()


def test_smooth_shading_is_continuous_across_faces(offscreen_128):
    """On a curved mesh, smooth shading changes less between neighboring pixels."""
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=1)
    mesh = ps.register_surface_mesh("s", sphere.vertices, sphere.faces)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 4), (0, 0, 0))
    flat = ps.screenshot_to_buffer().astype(int)
    assert getattr(mesh, "_normals_cache", None) is None  # flat shading needs no normals
    mesh.set_smooth_shade(True)
    smooth = ps.screenshot_to_buffer().astype(int)
    inside = alpha_mask(flat.astype(np.uint8))[40:88, 40:88]

    def jumps(img):
        patch = img[40:88, 40:88, :3].sum(axis=2)
        return np.abs(np.diff(patch, axis=1))[inside[:, 1:]].max()

    assert jumps(smooth) < jumps(flat)


@pytest.mark.parametrize("style", ["stripe", "contour"])
def test_isolines_darken_at_their_period(offscreen_128, style):
    """x runs over [-1, 1] across 77 pixels; a period of 0.25 gives 8 bands / 9 lines."""
    mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
    q = mesh.add_scalar_quantity("x", SQUARES_V[:, 0], enabled=True, cmap="greys")
    _front_view()
    plain = ps.screenshot_to_buffer()[64, 28:100, :3].astype(int).sum(1)
    q.set_isoline_style(style)
    q.set_isoline_period(0.25)
    assert q.options.isolines_enabled
    lined = ps.screenshot_to_buffer()[64, 28:100, :3].astype(int).sum(1)
    darker = lined < plain - 6
    runs = np.count_nonzero(np.diff(darker.astype(int)) == 1) + int(darker[0])
    if style == "stripe":
        assert 30 <= darker.sum() <= 42 and runs == 4
    else:
        assert 7 <= runs <= 9 and darker.sum() <= 30
