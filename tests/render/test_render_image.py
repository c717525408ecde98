"""Render images composite into the scene with their depth: occluding and occluded."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import alpha_mask

pytestmark = pytest.mark.render

SIZE = 96
C = SIZE // 2


def _ball(name, z, color):
    pc = ps.register_point_cloud(name, np.array([[0.0, 0.0, z]]), material="flat",
                                 color=color)
    pc.set_radius(0.4, relative=False)
    return pc


def _plane_depth(z_plane: float, eye_z: float = 5.0, half: bool = False) -> np.ndarray:
    """Distance along each view ray of the current scene camera to the plane z = z_plane."""
    rays = ps.get_view_camera_parameters().generate_camera_rays((SIZE, SIZE))
    depth = (z_plane - eye_z) / rays[..., 2]
    if half:
        depth[:, SIZE // 2:] = np.inf  # right half empty
    return depth


@pytest.fixture
def view():
    ps.set_window_size(SIZE, SIZE)
    ps.set_ground_plane_mode("none")
    yield
    ps.remove_all_floating_quantities()


def test_depth_plane_occludes_behind_and_is_occluded_in_front(view):
    _ball("behind", -1.0, (0.0, 1.0, 0.0))
    _ball("front", 1.5, (0.0, 0.0, 1.0)).set_enabled(False)
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    red = np.zeros((SIZE, SIZE, 3))
    red[..., 0] = 1.0
    q = ps.add_raw_color_render_image_quantity("plane", _plane_depth(0.0, half=True), red,
                                               enabled=True)
    img = ps.screenshot_to_buffer()
    # Left of center: the plane hides the ball behind it; right half is empty: the ball shows.
    assert tuple(img[C, C - 4, :3]) == (255, 0, 0)
    assert tuple(img[C, C + 4, :3]) == (0, 255, 0)
    assert not alpha_mask(img)[5, SIZE - 5]  # empty pixels stay transparent
    ps.get_point_cloud("front").set_enabled(True)
    img = ps.screenshot_to_buffer()
    assert tuple(img[C, C - 4, :3]) == (0, 0, 255)  # the ball in front wins
    assert tuple(img[5, 5, :3]) == (255, 0, 0)  # the plane around it
    q.set_enabled(False)
    img = ps.screenshot_to_buffer()
    assert tuple(img[5, 5, :3]) != (255, 0, 0)


def test_shaded_depth_scalar_and_color_images_draw(view):
    ps.look_at((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))
    half = SIZE // 2  # images of another size are resampled to the window
    depth = np.full((half, half), 5.0)
    normals = np.zeros((half, half, 3))
    normals[..., 2] = 1.0
    ps.add_depth_render_image_quantity("d", depth, normals, color=(0.2, 0.4, 0.8),
                                       enabled=True)
    img = ps.screenshot_to_buffer()
    assert alpha_mask(img).all()
    assert img[C, C, 2] > img[C, C, 0]  # blue-ish base color lit by the matcap
    ps.remove_all_floating_quantities()
    vals = np.tile(np.linspace(0, 1, half), (half, 1))
    ps.add_scalar_render_image_quantity("s", depth, normals, vals, cmap="viridis",
                                        material="flat", enabled=True)
    img = ps.screenshot_to_buffer().astype(int)
    # viridis: dark purple on the left, yellow on the right
    assert img[C, 2, 2] > img[C, 2, 1] and img[C, SIZE - 3, 0] > 200
    ps.remove_all_floating_quantities()
    colors = np.zeros((half, half, 3))
    colors[..., 1] = 1.0
    ps.add_color_render_image_quantity("c", depth, None, colors, material="flat",
                                       enabled=True)
    img = ps.screenshot_to_buffer()
    assert tuple(img[C, C, :3]) == (0, 255, 0)


def test_render_image_validation(view):
    depth = np.ones((4, 4))
    with pytest.raises(ValueError, match="depth_values"):
        ps.add_depth_render_image_quantity("x", np.full((4, 4), -1.0))
    with pytest.raises(ValueError, match="depth_values"):
        ps.add_depth_render_image_quantity("x", np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="normal_values"):
        ps.add_depth_render_image_quantity("x", depth, np.ones((3, 4, 3)))
    with pytest.raises(ValueError):
        ps.add_raw_color_render_image_quantity("x", depth, np.ones((4, 5, 3)))
    with pytest.raises(TypeError):
        ps.add_depth_render_image_quantity("x", depth, unknown=1)
    assert not ps.has_floating_quantity("x")
