"""Polyscope's display options of images and colors: fullscreen and billboard images with
their transparency, premultiplied colors, and the on-screen colorbar of scalars."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

pytestmark = pytest.mark.render

W, H = 128, 128


def _camera(fov: float = 60.0) -> ps.CameraParameters:
    return ps.CameraParameters(ps.CameraIntrinsics(fov_vertical_deg=fov, aspect=1.0),
                               ps.CameraExtrinsics(root=(0, 0, 3), look_dir=(0, 0, -1),
                                                   up_dir=(0, 1, 0)))


def _red_over_blue() -> np.ndarray:
    img = np.zeros((4, 4, 3), np.float32)
    img[:2, :, 0] = 1.0  # top half red
    img[2:, :, 2] = 1.0  # bottom half blue
    return img


def _mask(img: np.ndarray, rgb) -> np.ndarray:
    return np.all(np.abs(img[..., :3].astype(int) - np.array(rgb)) <= 12, axis=-1)


def _shot(**kw) -> np.ndarray:
    return ps.screenshot_to_buffer(transparent_bg=False, **kw)


# --- fullscreen images ---------------------------------------------------------------------
def test_fullscreen_image_fills_the_window_and_blends_with_transparency():
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    q = ps.add_color_image_quantity("img", _red_over_blue(), enabled=True,
                                    show_fullscreen=True)
    img = _shot()
    assert _mask(img[: H // 2 - 2], (255, 0, 0)).all()
    assert _mask(img[H // 2 + 2:], (0, 0, 255)).all()
    q.set_transparency(0.5)
    img = _shot()
    # half red over white, blended in linear light: sRGB 188 for the other channels
    assert _mask(img[: H // 2 - 2], (255, 188, 188)).all()
    q.set_show_fullscreen(False)
    assert _mask(_shot(), (255, 255, 255)).all()


def test_fullscreen_scalar_image_covers_the_scene():
    ps.set_window_size(W, H)
    ps.register_point_cloud("p", np.zeros((1, 3))).set_radius(0.4, relative=False)
    ps.look_at((0, 0, 3), (0, 0, 0))
    q = ps.add_scalar_image_quantity("s", np.full((3, 3), 1.0), vminmax=(0.0, 1.0),
                                     cmap="viridis", enabled=True, show_fullscreen=True)
    img = _shot()
    top = np.array([253, 231, 37])  # viridis at 1
    assert np.abs(img[H // 2, W // 2, :3].astype(int) - top).max() <= 12
    q.set_enabled(False)
    assert np.abs(_shot()[H // 2, W // 2, :3].astype(int) - top).max() > 40


def test_turning_fullscreen_on_disables_the_other_fullscreen_image():
    a = ps.add_color_image_quantity("a", _red_over_blue(), enabled=True, show_fullscreen=True)
    b = ps.add_color_image_quantity("b", _red_over_blue(), enabled=True)
    b.set_show_fullscreen(True)
    assert b.is_enabled() and b.get_show_fullscreen()
    assert not a.is_enabled()


# --- camera view billboards ------------------------------------------------------------------
def _camera_view_with_image(**options):
    cam = ps.register_camera_view("cam", _camera())
    cam.set_widget_focal_length(2.0, relative=False)  # image plane at z = 1
    q = cam.add_color_image_quantity("photo", _red_over_blue(), enabled=True, **options)
    ps.look_at((0, 0, 8), (0, 0, 0))
    ps.set_background_color((1.0, 1.0, 1.0))
    return cam, q


def test_camera_view_image_is_drawn_on_its_frustum():
    ps.set_window_size(W, H)
    cam, q = _camera_view_with_image()
    assert q.get_show_in_camera_billboard() and not q.get_show_in_imgui_window()
    img = _shot()
    red, blue = _mask(img, (255, 0, 0)), _mask(img, (0, 0, 255))
    # the image plane's half height tan(30 deg) * 2 seen from 7 units with a 45 deg fov
    half = np.tan(np.radians(30)) * 2 / (7 * np.tan(np.radians(22.5))) * H / 2
    ys, xs = np.nonzero(red | blue)
    assert ys.max() - ys.min() + 1 == pytest.approx(2 * half, abs=2)
    assert xs.max() - xs.min() + 1 == pytest.approx(2 * half, abs=2)
    assert np.nonzero(red)[0].max() < np.nonzero(blue)[0].min()  # row 0 at the top
    q.set_transparency(0.5)
    img = _shot()
    assert _mask(img, (255, 188, 188)).sum() == pytest.approx(red.sum(), rel=0.05)
    q.set_show_in_camera_billboard(False)
    img = _shot()
    assert not (_mask(img, (255, 0, 0)) | _mask(img, (255, 188, 188))).any()


def test_billboard_follows_the_camera_view_transform_and_visibility():
    ps.set_window_size(W, H)
    cam, q = _camera_view_with_image()
    cols = np.nonzero(_mask(_shot(), (255, 0, 0)))[1]
    cam.translate((1.0, 0.0, 0.0))
    moved = np.nonzero(_mask(_shot(), (255, 0, 0)))[1]
    assert moved.mean() > cols.mean() + 10
    cam.set_enabled(False)
    assert not _mask(_shot(), (255, 0, 0)).any()


def test_billboard_option_stays_off_away_from_camera_views():
    pc = ps.register_point_cloud("p", np.zeros((2, 3)))
    q = pc.add_color_image_quantity("photo", _red_over_blue(), show_in_camera_billboard=True)
    assert q.get_show_in_camera_billboard() is False
    assert q.get_show_in_imgui_window() is True
    f = ps.add_scalar_image_quantity("f", np.ones((2, 2)))
    f.set_show_in_camera_billboard(True)
    assert f.get_show_in_camera_billboard() is False


# --- premultiplied colors --------------------------------------------------------------------
def _dot_pixel(colors, **options) -> np.ndarray:
    ps.set_window_size(64, 64)
    ps.set_background_color((1.0, 1.0, 1.0))
    pc = ps.register_point_cloud("p", np.zeros((1, 3)))
    pc.set_radius(0.4, relative=False)
    pc.set_material("flat")
    pc.add_color_quantity("c", colors, enabled=True, **options)
    ps.look_at((0, 0, 3), (0, 0, 0))
    return _shot()[32, 32, :3].astype(int)


def test_premultiplied_colors_are_drawn_as_their_straight_colors():
    straight = _dot_pixel(np.array([[0.8, 0.2, 0.0, 0.5]]))
    premultiplied = _dot_pixel(np.array([[0.4, 0.1, 0.0, 0.5]]), is_premultiplied=True)
    as_given = _dot_pixel(np.array([[0.4, 0.1, 0.0, 0.5]]))
    assert np.abs(straight - premultiplied).max() <= 2
    assert np.abs(straight - as_given).max() > 20


def test_is_premultiplied_changes_nothing_for_rgb_and_can_be_toggled():
    pc = ps.register_point_cloud("p", np.zeros((2, 3)))
    rgb = pc.add_color_quantity("rgb", np.array([[0.2, 0.4, 0.6]] * 2), is_premultiplied=True)
    np.testing.assert_allclose(rgb.values[:, :3], 0.2 * np.array([[1, 2, 3]] * 2), rtol=1e-6)
    rgba = pc.add_color_quantity("rgba", np.array([[0.2, 0.1, 0.0, 0.5]] * 2))
    version = rgba.data_version
    rgba.set_is_premultiplied(True)
    assert rgba.get_is_premultiplied() and rgba.data_version > version
    np.testing.assert_allclose(rgba.values[0], [0.4, 0.2, 0.0, 0.5], rtol=1e-6)
    rgba.update_values(np.array([[0.1, 0.1, 0.1, 0.25]] * 2))
    np.testing.assert_allclose(rgba.values[0], [0.4, 0.4, 0.4, 0.25], rtol=1e-6)
    rgba.set_is_premultiplied(False)
    np.testing.assert_allclose(rgba.values[0], [0.1, 0.1, 0.1, 0.25], rtol=1e-6)


def test_color_image_is_premultiplied_setter():
    q = ps.add_color_alpha_image_quantity("a", np.full((2, 2, 4), 0.5) * [1, 0.5, 0, 1])
    np.testing.assert_allclose(q.to_rgba()[0, 0], [0.5, 0.25, 0.0, 0.5])
    q.set_is_premultiplied(True)
    np.testing.assert_allclose(q.to_rgba()[0, 0], [1.0, 0.5, 0.0, 0.5])
    assert q.get_is_premultiplied()


# --- on-screen colorbar ----------------------------------------------------------------------
def _colorbar_rect(q):
    from sciscope.ui import current_layer

    return current_layer().colorbars.rects.get(id(q))


def test_onscreen_colorbar_is_drawn_with_the_ui_only():
    ps.set_window_size(480, 320)
    ps.set_background_color((1.0, 1.0, 1.0))
    pc = ps.register_point_cloud("p", np.random.rand(20, 3))
    q = pc.add_scalar_quantity("h", np.linspace(0.0, 10.0, 20), enabled=True, cmap="viridis",
                               onscreen_colorbar_enabled=True)
    assert q.get_onscreen_colorbar_enabled()
    img = _shot(include_UI=True)
    x0, y0, x1, y1 = (int(round(v)) for v in _colorbar_rect(q))
    assert x1 > 400 and y1 - y0 > 100  # automatic: top right
    xm = (x0 + x1) // 2
    top, bottom = img[y0 + 3, xm, :3].astype(int), img[y1 - 3, xm, :3].astype(int)
    assert np.abs(top - [253, 231, 37]).max() <= 16  # vmax at the top
    assert np.abs(bottom - [68, 1, 84]).max() <= 16
    without = _shot()
    assert np.abs(without[y0 + 3, xm, :3].astype(int) - [253, 231, 37]).max() > 40
    q.set_onscreen_colorbar_location((20.0, 30.0))
    _shot(include_UI=True)
    x0, y0, _, _ = _colorbar_rect(q)
    assert 20.0 < x0 < 40.0 and 30.0 < y0 < 70.0
    q.set_enabled(False)
    _shot(include_UI=True)
    assert _colorbar_rect(q) is None


def test_colorbar_labels_follow_the_range():
    from sciscope.ui.colorbar_overlay import tick_labels

    pc = ps.register_point_cloud("p", np.zeros((3, 3)))
    q = pc.add_scalar_quantity("h", np.arange(3.0), vminmax=(-2.0, 2.0))
    assert tick_labels(q) == ["2", "1", "0", "-1", "-2"]


# --- bad values ------------------------------------------------------------------------------
def test_bad_display_options_raise_and_change_nothing():
    pc = ps.register_point_cloud("p", np.zeros((3, 3)))
    s = pc.add_scalar_quantity("s", np.arange(3.0))
    for bad in [(1.0,), (-5.0, 3.0), (np.nan, 1.0), "corner"]:
        with pytest.raises((ValueError, TypeError), match="onscreen_colorbar_location"):
            s.set_onscreen_colorbar_location(bad)
    assert s.get_onscreen_colorbar_location() == (-1.0, -1.0)
    with pytest.raises(TypeError, match="onscreen_colorbar_enabled"):
        s.set_onscreen_colorbar_enabled("yes")
    with pytest.raises((ValueError, TypeError)):
        pc.add_scalar_quantity("t", np.arange(3.0), onscreen_colorbar_location=(1, 2, 3))
    assert not pc.has_quantity("t") if hasattr(pc, "has_quantity") else "t" not in pc.quantities
    with pytest.raises(TypeError, match="is_premultiplied"):
        pc.add_color_quantity("c", np.ones((3, 4)), is_premultiplied="no")
    assert "c" not in pc.quantities
    img = ps.add_color_image_quantity("i", np.ones((2, 2, 3)))
    with pytest.raises(ValueError):
        img.set_transparency(1.5)
    with pytest.raises(TypeError):
        img.set_show_in_imgui_window(1)
    with pytest.raises(ValueError):
        ps.add_scalar_image_quantity("j", np.ones((2, 2)), transparency=-0.1)
    assert img.get_transparency() == 1.0 and img.get_show_in_imgui_window()
    assert not ps.has_floating_quantity("j")


def test_translucent_fullscreen_image_blends_the_same_when_peeled():
    ps.set_window_size(64, 64)
    ps.set_background_color((1.0, 1.0, 1.0))
    pc = ps.register_point_cloud("p", np.zeros((1, 3)))
    pc.set_radius(0.3, relative=False)
    pc.set_transparency(0.5)
    ps.look_at((0, 0, 3), (0, 0, 0))
    red = np.zeros((4, 4, 3))
    red[..., 0] = 1.0
    ps.add_color_image_quantity("f", red, enabled=True, show_fullscreen=True, transparency=0.5)
    shots = {}
    for mode in ("simple", "pretty"):
        ps.set_transparency_mode(mode)
        shots[mode] = _shot()[32, 32, :3].astype(int)
    assert np.abs(shots["simple"] - shots["pretty"]).max() <= 3
    assert shots["simple"][0] > shots["simple"][1] + 40  # the red image over the point
    ps.set_transparency_mode("simple")
