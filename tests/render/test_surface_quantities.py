"""Distance stripes, per-element transparency and permuted edge orders, on pixels."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import alpha_mask, srgb_u8_of_linear

pytestmark = pytest.mark.render

SQUARES_V = np.array(
    [[-1, -0.5, 0], [0, -0.5, 0], [1, -0.5, 0], [-1, 0.5, 0], [0, 0.5, 0], [1, 0.5, 0]], float
)
SQUARES_F = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
# Orthographic home view with length scale 2: the image is 4 * 2 * tan(22.5 deg) high.
PX_PER_UNIT = 128 / (8.0 * np.tan(np.radians(22.5)))


LUM = np.array([0.2126, 0.7152, 0.0722])
W2 = 0.75**2  # default white level, exposure 1 (snippets/color.wgsl, composite.wgsl)


def _tonemap(c: np.ndarray) -> np.ndarray:
    lum = LUM @ c
    return np.clip(c * (1.0 + lum / W2) / (1.0 + lum), 0.0, 1.0)


def _inverse_tonemap(c: np.ndarray) -> np.ndarray:
    lum_out = LUM @ c
    b = 1.0 - lum_out
    return c * 0.5 * W2 * (-b + np.sqrt(b * b + 4.0 * lum_out / W2)) / lum_out


def _front_view() -> None:
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(2.0)
    ps.set_view_projection_mode("orthographic")
    ps.look_at((0, 0, 5), (0, 0, 0))


def test_face_transparency_blends_one_face_with_what_is_behind(offscreen_128):
    ps.register_surface_mesh("back", SQUARES_V * 1.3 + (0, 0, -1), SQUARES_F,
                             material="flat", color=(1.0, 0.0, 0.0))
    front = ps.register_surface_mesh("front", SQUARES_V, SQUARES_F, material="flat",
                                     color=(1.0, 1.0, 1.0))
    front.add_transparency_quantity("alpha", [0.5, 1.0], defined_on="faces", enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=False).astype(int)
    np.testing.assert_allclose(img[64, 88, :3], (255, 255, 255), atol=1)
    # Above the front mesh, the red quad shows as it is.
    np.testing.assert_allclose(img[64 - 22, 40, :3], (255, 0, 0), atol=1)
    # Unlit colors are pre-distorted by the inverse of the composite's tone map, blended
    # in linear HDR, then tone mapped: white over red at alpha 0.5.
    hdr = 0.5 * _inverse_tonemap(np.ones(3)) + 0.5 * _inverse_tonemap(np.array([1.0, 0, 0]))
    np.testing.assert_allclose(img[64, 40, :3], srgb_u8_of_linear(_tonemap(hdr)), atol=2)
    assert img[64, 40, 1] > 100  # really blended, not the red behind


def test_transparency_coexists_with_the_color_quantity(offscreen_128):
    mesh = ps.register_surface_mesh("m", SQUARES_V, SQUARES_F, material="flat")
    mesh.add_color_quantity("c", np.tile([0.0, 0.0, 1.0], (6, 1)), enabled=True)
    mesh.add_transparency_quantity("alpha", np.full(6, 0.25), enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=True).astype(int)
    assert mesh.get_quantity("c").is_enabled()
    assert img[64, 64, 2] > 200 and img[64, 64, 0] < 30  # still blue
    assert abs(img[64, 64, 3] - 0.25 * 255) <= 2  # a quarter covered


def test_point_transparency_per_point(offscreen_128):
    pc = ps.register_point_cloud("p", [[-0.5, 0, 0], [0.5, 0, 0]])
    pc.set_radius(0.2, relative=False)
    pc.add_transparency_quantity("alpha", [0.0, 1.0], enabled=True)
    _front_view()
    mask = alpha_mask(ps.screenshot_to_buffer(transparent_bg=True))
    off = int(round(0.5 * PX_PER_UNIT))
    assert not mask[64, 64 - off] and mask[64, 64 + off]


@pytest.mark.parametrize("relative", [False, True])
def test_distance_stripes_alternate_at_the_stripe_size(offscreen_128, relative):
    mesh = ps.register_surface_mesh("plane", SQUARES_V, SQUARES_F, material="flat")
    # Stripe width 0.25 in distance units, given directly or as 0.125 * length scale 2.
    size = 0.125 if relative else 0.25
    mesh.add_distance_quantity("d", SQUARES_V[:, 0] + 1.0, enabled=True, stripe_size=size,
                               stripe_size_relative=relative, isoline_darkness=0.0)
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=False).astype(int)
    checked = 0
    for col in range(128):
        d = (col + 0.5 - 64) / PX_PER_UNIT + 1.0
        band = d / 0.25
        if not 0.0 < d < 2.0 or abs(band - round(band)) * 0.25 * PX_PER_UNIT < 1.0:
            continue  # off the mesh, or within a pixel of a stripe boundary
        dark = img[64, col, :3].max() <= 2
        assert dark == (int(np.floor(band)) % 2 == 1), (col, d, img[64, col])
        checked += 1
    assert checked > 50


@pytest.mark.parametrize("location", ["edges", "halfedges", "corners"])
def test_permuted_values_color_the_same_pixels(offscreen_128, location):
    rng = np.random.default_rng(3)
    _front_view()

    def shot(values, perm=None):
        mesh = ps.register_surface_mesh("sq", SQUARES_V, SQUARES_F, material="flat")
        if perm is not None:
            getattr(mesh, f"set_{location[:-1]}_permutation")(perm)
        mesh.add_scalar_quantity("s", values, defined_on=location, enabled=True,
                                 vminmax=(0.0, 1.0))
        img = ps.screenshot_to_buffer(transparent_bg=False)
        ps.remove_all_structures()
        return img

    n = ps.register_surface_mesh("probe", SQUARES_V, SQUARES_F).element_count(location)
    ps.remove_all_structures()
    values = rng.permutation(n) / (n - 1)
    perm = rng.permutation(n)
    user = np.empty(n)
    user[perm] = values  # sciscope element i has the user index perm[i]
    reference = shot(values)
    np.testing.assert_array_equal(shot(user, perm), reference)
    assert np.abs(shot(user).astype(int) - reference).max() > 20  # the order matters


def test_vertex_transparency_interpolates(offscreen_128):
    mesh = ps.register_surface_mesh("m", SQUARES_V, SQUARES_F, material="flat")
    mesh.add_transparency_quantity("alpha", (SQUARES_V[:, 0] + 1) / 2, enabled=True)
    _front_view()
    img = ps.screenshot_to_buffer(transparent_bg=True).astype(int)
    for col in (40, 64, 88):
        x = (col + 0.5 - 64) / PX_PER_UNIT
        assert abs(img[64, col, 3] - (x + 1) / 2 * 255) <= 2, col


# Changes made after a frame, each against the same change made before the first frame:
# the per-frame caches (quantity uniform, draw constants) must see every one of them.
AFTER_A_FRAME = {
    "map range": lambda mesh, q: q.set_vminmax((0.0, 0.5)),
    "colormap": lambda mesh, q: q.set_cmap("reds"),
    "isolines": lambda mesh, q: q.set_isolines_enabled(True),
    "isoline darkness": lambda mesh, q: (q.set_isolines_enabled(True),
                                         q.set_isoline_darkness(0.0)),
    "values": lambda mesh, q: q.update_values(SQUARES_V[:, 1]),
    "material": lambda mesh, q: mesh.set_material("flat"),
    "quantity off": lambda mesh, q: q.set_enabled(False),
}


def _scalar_squares(change=None) -> tuple:
    ps.remove_all_structures()
    mesh = ps.register_surface_mesh("squares", SQUARES_V, SQUARES_F, color=(0.2, 0.5, 0.8))
    q = mesh.add_scalar_quantity("x", SQUARES_V[:, 0], enabled=True)
    _front_view()
    if change is not None:
        change(mesh, q)
    return mesh, q


@pytest.mark.parametrize("name", sorted(AFTER_A_FRAME))
def test_quantity_and_material_changes_after_a_frame_are_drawn(offscreen_128, name):
    change = AFTER_A_FRAME[name]
    _scalar_squares()
    unchanged = ps.screenshot_to_buffer(transparent_bg=False)
    _scalar_squares(change)
    expected = ps.screenshot_to_buffer(transparent_bg=False)
    mesh, q = _scalar_squares()
    ps.screenshot_to_buffer(transparent_bg=False)
    ps.screenshot_to_buffer(transparent_bg=False)
    change(mesh, q)
    after = ps.screenshot_to_buffer(transparent_bg=False)
    assert np.abs(expected.astype(int) - unchanged).max() > 20  # the change shows
    np.testing.assert_array_equal(after, expected)
