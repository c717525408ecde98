"""Camera views on the real renderer: the frustum widget and moving the scene camera to one."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene

from .pixels import alpha_mask, mask_radius_px, perspective_radius_px

pytestmark = pytest.mark.render

SIZE = 128


def _params(root, look, up=(0.0, 1.0, 0.0), fov=60.0, aspect=1.0):
    return ps.CameraParameters(ps.CameraIntrinsics(fov_vertical_deg=fov, aspect=aspect),
                               ps.CameraExtrinsics(root=root, look_dir=look, up_dir=up))


def _project(p) -> np.ndarray:
    """Pixel (x, y from the top left) of a world point through the scene camera."""
    cam = scene.camera
    clip = cam.projection(scene.length_scale) @ cam.view @ np.append(p, 1.0)
    ndc = clip[:2] / clip[3]
    return np.array([(ndc[0] + 1) / 2 * cam.width, (1 - ndc[1]) / 2 * cam.height])


def _near(mask: np.ndarray, px: np.ndarray, reach: int = 2) -> bool:
    x, y = np.round(px).astype(int)
    return bool(mask[max(y - reach, 0):y + reach + 1, max(x - reach, 0):x + reach + 1].any())


def test_frustum_widget_draws_at_projected_apex_and_corners(offscreen_128):
    ps.set_ground_plane_mode("none")
    ps.set_length_scale(1.0)
    cv = ps.register_camera_view("cam", _params((-0.6, -0.2, 0.0), (1.0, 0.0, 0.0)),
                                 widget_color=(1.0, 0.0, 0.0), widget_thickness=0.03)
    cv.set_widget_focal_length(1.0, relative=False)
    ps.look_at((0.0, 0.0, 4.0), (0.0, 0.0, 0.0))
    img = ps.screenshot_to_buffer()
    mask = alpha_mask(img)
    nodes, _ = cv.widget_lines(1.0)
    apex, corners = _project(nodes[0]), [_project(c) for c in nodes[1:5]]
    assert _near(mask, apex), "no widget pixels at the projected camera root"
    for c in corners:
        assert _near(mask, c), f"no widget pixels at the projected image corner {c}"
    # Nothing far from the widget: its bounding box in pixels, padded.
    pts = np.array([_project(n) for n in nodes])
    lo, hi = np.floor(pts.min(0)) - 4, np.ceil(pts.max(0)) + 4
    ys, xs = np.nonzero(mask)
    assert xs.min() >= lo[0] and xs.max() <= hi[0] and ys.min() >= lo[1] and ys.max() <= hi[1]
    # Red-dominant widget pixels.
    drawn = img[mask]
    assert np.median(drawn[:, 0]) > 2 * np.median(drawn[:, 1])
    # Larger focal length: a larger widget.
    cv.set_widget_focal_length(1.5, relative=False)
    assert alpha_mask(ps.screenshot_to_buffer()).sum() > mask.sum()
    cv.set_enabled(False)
    assert not alpha_mask(ps.screenshot_to_buffer()).any()


def test_set_view_to_this_camera_frames_what_it_sees(offscreen_128):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("ball", np.array([[2.0, 0.0, 0.0]]), material="flat")
    pc.set_radius(0.3, relative=False)
    cv = ps.register_camera_view("cam", _params((2.0, 3.0, 0.0), (0.0, -1.0, 0.0),
                                                up=(0.0, 0.0, -1.0), fov=40.0))
    cv.set_enabled(False)  # its widget is not part of the picture here
    ps.look_at((-3.0, 0.0, 5.0), (-3.0, 0.0, 0.0))  # the ball is out of view
    assert not alpha_mask(ps.screenshot_to_buffer()).any()
    cv.set_view_to_this_camera()
    img = ps.screenshot_to_buffer()
    mask = alpha_mask(img)
    assert mask[SIZE // 2, SIZE // 2]
    ys, xs = np.nonzero(mask)
    assert abs(xs.mean() - (SIZE - 1) / 2) < 1.0 and abs(ys.mean() - (SIZE - 1) / 2) < 1.0
    want = perspective_radius_px(0.3, 3.0, 40.0, SIZE)
    assert mask_radius_px(mask) == pytest.approx(want, abs=1.5)
    assert ps.get_vertical_fov_degrees() == pytest.approx(40.0)
    # The view's center ray is the camera's look direction.
    ray = ps.screen_coords_to_world_ray((SIZE / 2, SIZE / 2))
    assert np.allclose(ray, (0.0, -1.0, 0.0), atol=1e-6)


def test_camera_view_and_images_draw_in_the_ui(offscreen_128):
    pytest.importorskip("imgui_bundle")
    cv = ps.register_camera_view("cam", _params((0.0, 0.0, 1.0), (0.0, 0.0, -1.0)))
    cv.add_scalar_image_quantity("on cam", np.ones((4, 4)), enabled=True)
    cv.add_depth_render_image_quantity("depth", np.full((4, 4), 2.0), enabled=True)
    ps.add_color_image_quantity("floating", np.ones((4, 4, 3)), enabled=True)
    try:
        img = ps.screenshot_to_buffer(include_UI=True)
        assert img.shape == (SIZE, SIZE, 4) and alpha_mask(img).any()
    finally:
        ps.remove_all_floating_quantities()
