"""Scene-level rendering: ground plane, transparency, enabling, SSAA, screenshots."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import sciscope as ps

from .pixels import alpha_mask

pytestmark = pytest.mark.render

QUAD = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float) * 0.5


def test_ground_plane_tile_below_the_scene(offscreen_128):
    ps.register_point_cloud("p", np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
    with_ground = ps.screenshot_to_buffer(transparent_bg=True)
    # The ground covers the lower part of the image (seen from slightly above).
    assert with_ground[120, :, 3].min() == 255
    assert with_ground[5, :, 3].max() == 0
    ps.set_ground_plane_mode("none")
    without = ps.screenshot_to_buffer(transparent_bg=True)
    assert without[120, :, 3].max() == 0
    assert ps.get_ground_plane_mode() == "none"


def test_ground_plane_fades_out_seen_from_below(offscreen_128):
    ps.register_point_cloud("p", np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
    ps.set_ground_plane_height(-0.5)
    ls = ps.get_length_scale()
    shown = []
    for height in (1.0, 0.01 * ls, -0.01 * ls, -1.0):  # the eye's height above the plane
        ps.look_at((0.0, -0.5 + height, 4.0), (0.0, -0.5, 0.0))
        img = ps.screenshot_to_buffer(transparent_bg=True)
        shown.append(int((img[..., 3] > 0).sum()))
    above, just_above, just_below, below = shown
    assert above > 3000  # the plane covers much of the image
    assert 0 < just_above < above  # half faded: a grazing view, a tenth of the fade span
    assert just_below <= 40 and below <= 40  # from below only the points show


def test_ground_moves_with_its_height_in_a_still_view(offscreen_128):
    """The ground's uniform, kept while nothing it depends on changes, follows its height."""
    ps.register_point_cloud("p", np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
    ps.look_at((0.0, 1.0, 4.0), (0.0, 0.0, 0.0))
    ps.set_ground_plane_height(-0.5)
    first = ps.screenshot_to_buffer(transparent_bg=True)
    ps.set_ground_plane_height(-2.0)
    lower = ps.screenshot_to_buffer(transparent_bg=True)
    ps.set_ground_plane_height(-0.5)
    again = ps.screenshot_to_buffer(transparent_bg=True)
    assert (first[..., 3] > 0).sum() > (lower[..., 3] > 0).sum() + 500  # farther below
    np.testing.assert_array_equal(again, first)


def test_ground_height_rules():
    ps.register_point_cloud("p", np.array([[0.0, -2.0, 0.0], [0.0, 1.0, 0.0]]))
    ls = ps.get_length_scale()
    assert ps.get_ground_plane_height() == pytest.approx(-2.0 - 1e-4 * ls)
    ps.set_ground_plane_height_factor(0.1)
    assert ps.get_ground_plane_height() == pytest.approx(-2.0 - 0.1 * ls - 1e-4 * ls)
    ps.set_ground_plane_height(-5.0)
    assert ps.get_ground_plane_height() == -5.0
    ps.set_up_dir("z_up")
    ps.set_ground_plane_height_mode("automatic")
    ps.set_ground_plane_height_factor(0.0)
    assert ps.get_ground_plane_height() == pytest.approx(-1e-4 * ls)
    with pytest.raises(ValueError, match="mode"):
        ps.set_ground_plane_mode("lava")


def test_transparency_blends_with_what_is_behind(offscreen_128):
    ps.set_ground_plane_mode("none")
    back = ps.register_surface_mesh("back", QUAD * 2 + [0, 0, -1], [[0, 1, 2, 3]],
                                    material="flat", color=(1.0, 0.0, 0.0))
    front = ps.register_surface_mesh("front", QUAD, [[0, 1, 2, 3]], material="flat",
                                     color=(0.0, 0.0, 1.0))
    ps.look_at((0, 0, 4), (0, 0, 0))
    opaque = ps.screenshot_to_buffer().astype(int)
    assert opaque[64, 64, 2] > 250 and opaque[64, 64, 0] < 5
    front.set_transparency(0.5)
    mixed = ps.screenshot_to_buffer().astype(int)
    assert mixed[64, 64, 0] > 100 and mixed[64, 64, 2] > 100
    assert back.get_transparency() == 1.0


def test_disabled_structures_are_not_drawn(offscreen_128):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.zeros((1, 3)), radius=0.2)
    pc.set_radius(0.3, relative=False)
    ps.look_at((0, 0, 3), (0, 0, 0))
    assert alpha_mask(ps.screenshot_to_buffer()).any()
    pc.set_enabled(False)
    assert not alpha_mask(ps.screenshot_to_buffer()).any()
    pc.set_enabled(True)
    ps.remove_point_cloud("p")
    assert not alpha_mask(ps.screenshot_to_buffer()).any()


def test_ssaa_smooths_silhouettes(offscreen_128):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.zeros((1, 3)))
    pc.set_radius(0.5, relative=False)
    ps.look_at((0, 0, 3), (0, 0, 0))
    hard = ps.screenshot_to_buffer()[..., 3]
    ps.set_SSAA_factor(2)
    soft = ps.screenshot_to_buffer()[..., 3]
    partial = lambda a: ((a > 0) & (a < 255)).sum()  # noqa: E731
    assert partial(hard) == 0 and partial(soft) > 20
    assert soft.shape == hard.shape


def test_screenshot_files(offscreen_128, tmp_path):
    ps.register_point_cloud("p", np.random.default_rng(0).normal(size=(100, 3)))
    png = ps.screenshot(str(tmp_path / "shot.png"))
    jpg = ps.screenshot(str(tmp_path / "shot.jpg"), transparent_bg=False)
    with Image.open(png) as im:
        assert im.size == (128, 128) and im.mode == "RGBA"
    with Image.open(jpg) as im:
        assert im.size == (128, 128) and im.mode == "RGB"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".sciscope-")]
    with pytest.raises(ValueError, match="filename"):
        ps.screenshot(str(tmp_path / "shot.xyz"))
    with pytest.raises(FileNotFoundError):
        ps.screenshot(str(tmp_path / "missing" / "shot.png"))


def test_window_size_sets_buffer_shape():
    ps.set_window_size(96, 64)
    ps.register_point_cloud("p", np.zeros((2, 3)))
    assert ps.screenshot_to_buffer().shape == (64, 96, 4)
    assert ps.get_window_size() == (96, 64)
    with pytest.raises(ValueError, match="width"):
        ps.set_window_size(0, 10)


def test_identity_tone_map_matches_the_general_path(offscreen_128):
    ps.set_ground_plane_mode("none")
    ps.register_surface_mesh("back", QUAD * 2 + [0, 0, -1], [[0, 1, 2, 3]],
                             color=(0.6, 0.3, 0.1))
    front = ps.register_surface_mesh("front", QUAD, [[0, 1, 2, 3]], color=(0.1, 0.2, 0.3))
    front.set_transparency(0.5)  # pixels of partial alpha go through the composite too
    ps.look_at((0, 0, 4), (0, 0, 0))
    plain = ps.screenshot_to_buffer(transparent_bg=False).astype(int)
    # An exposure a hair above 1 takes the tone-mapping code with the same colors.
    ps.set_exposure(1.0 + 1e-6)
    general = ps.screenshot_to_buffer(transparent_bg=False).astype(int)
    assert np.abs(plain - general).max() <= 1
    assert plain[64, 64, :3].sum() > 0 and plain[2, 2, :3].min() == 255  # quads on white
    ps.set_exposure(2.0)
    brighter = ps.screenshot_to_buffer(transparent_bg=False).astype(int)
    assert (brighter[64, 64, :3] > plain[64, 64, :3] + 20).all()
    assert (brighter[2, 2] == plain[2, 2]).all()  # the background is not tone mapped


def _composited() -> np.ndarray:
    """The current frame on an opaque background, drawn through the composite pass."""
    from sciscope.core.scene import scene
    from sciscope.render.engine import OFFSCREEN_FORMAT, get_engine

    engine = get_engine()
    w, h = scene.camera.width, scene.camera.height
    tex = engine._offscreen_target(w, h)
    engine.frame_graph.render(scene, tex.create_view(), OFFSCREEN_FORMAT, w, h, False)
    return engine.reader.read(tex, w, h)


def _direct_frames(monkeypatch) -> list:
    from sciscope.render import frame as frame_module

    formats = []
    begin = frame_module.begin_cleared_pass

    def recording(encoder, color, depth, **kwargs):
        formats.append(kwargs.get("clear") is not None)
        return begin(encoder, color, depth, **kwargs)

    monkeypatch.setattr(frame_module, "begin_cleared_pass", recording)
    return formats


@pytest.mark.parametrize("ground", ["tile", "tile_reflection", "shadow_only", "none"])
def test_direct_output_matches_the_composite(offscreen_128, monkeypatch, ground):
    ps.set_ground_plane_mode(ground)
    verts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    mesh = ps.register_surface_mesh("tet", verts, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    mesh.add_scalar_quantity("x", verts[:, 0], enabled=True)
    ps.register_point_cloud("p", verts + [1.5, 0, 0], radius=0.05)
    ps.register_curve_network("c", verts - [1.5, 0, 0], "line", radius=0.02)
    ps.set_background_color((0.2, 0.3, 0.4))
    direct = _direct_frames(monkeypatch)
    fast = ps.screenshot_to_buffer(transparent_bg=False).astype(int)
    assert direct == [True], "the frame took the composite pass"
    slow = _composited().astype(int)
    assert direct == [True, False]
    assert np.abs(fast - slow).max() <= 2, np.abs(fast - slow).max()
    assert (np.abs(fast - slow) > 1).mean() < 0.002
    assert (fast[..., 3] == 255).all()
    assert len(np.unique(fast.reshape(-1, 4), axis=0)) > 50  # a picture, not a fill


def test_frames_that_need_the_composite_take_it(offscreen_128, monkeypatch):
    verts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    mesh = ps.register_surface_mesh("tet", verts, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    direct = _direct_frames(monkeypatch)

    def took_direct(transparent_bg: bool = False) -> bool:
        start = len(direct)
        ps.screenshot_to_buffer(transparent_bg=transparent_bg)
        passes = set(direct[start:])
        assert len(passes) == 1, direct[start:]
        return passes.pop()

    assert not took_direct(transparent_bg=True)  # the composite un-premultiplies
    mesh.set_transparency(0.5)  # blended in the HDR target
    assert not took_direct()
    mesh.set_transparency(1.0)
    ps.set_SSAA_factor(2)
    assert not took_direct()
    ps.set_SSAA_factor(1)
    ps.set_gamma(1.8)
    assert not took_direct()
    ps.set_gamma(2.2)
    assert took_direct()
