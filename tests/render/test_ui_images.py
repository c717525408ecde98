"""Image quantities shown in imgui windows of their own in screenshots with the UI."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.scene import scene
from sciscope.quantities.image import floating_images

from .pixels import save_on_failure

pytestmark = pytest.mark.render

W, H = 480, 320


@pytest.fixture(autouse=True)
def ui_defaults():
    yield
    ps.set_build_gui(True)


@pytest.fixture
def keep_on_failure(request, artifacts_dir):
    """``keep(img)`` remembers an image; it is written to the artifacts folder on failure."""
    kept = []
    failures = request.session.testsfailed
    yield kept.append
    if kept and request.session.testsfailed > failures:
        save_on_failure(kept[-1], artifacts_dir, request.node.name)


def _half_image() -> np.ndarray:
    img = np.zeros((32, 32, 3), np.float32)
    img[:, :16, 0] = 1.0  # left half pure red
    img[:, 16:, 2] = 1.0  # right half pure blue
    return img


def _rect(title: str):
    from sciscope.ui import current_layer

    return current_layer().image_windows.image_rects.get(title)


def _counts(px: np.ndarray) -> tuple[int, int]:
    p = px[..., :3].astype(int)
    red = np.sum((p[..., 0] > 200) & (p[..., 1] < 40) & (p[..., 2] < 40))
    blue = np.sum((p[..., 2] > 200) & (p[..., 0] < 40) & (p[..., 1] < 40))
    return int(red), int(blue)


def test_color_image_window_shows_its_pixels(keep_on_failure):
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    ps.add_color_image_quantity("halves", _half_image(), enabled=True)
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    keep_on_failure(img)
    rect = _rect("halves")
    assert rect is not None
    x0, y0, x1, y1 = (int(round(v)) for v in rect)
    assert x1 - x0 > 100 and abs((y1 - y0) - (x1 - x0)) <= 2  # scaled to the width
    inside = img[y0 + 2:y1 - 2, x0 + 2:x1 - 2]
    mid = inside.shape[1] // 2
    left_red, left_blue = _counts(inside[:, :mid - 2])
    right_red, right_blue = _counts(inside[:, mid + 2:])
    area = inside.shape[0] * (mid - 2)
    assert left_red > 0.9 * area and left_blue == 0
    assert right_blue > 0.9 * area and right_red == 0
    # nothing red or blue elsewhere: the image is drawn only in its window
    outside = img.copy()
    outside[y0 - 1:y1 + 1, x0 - 1:x1 + 1] = 255
    assert _counts(outside) == (0, 0)


def test_disabled_and_scalar_images():
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    q = ps.add_color_image_quantity("halves", _half_image(), enabled=False)
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _rect("halves") is None and _counts(img) == (0, 0)
    q.set_enabled(True)
    ps.add_scalar_image_quantity("ramp", np.tile(np.linspace(0, 1, 40), (20, 1)),
                                 enabled=True)
    ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _rect("halves") is not None
    x0, y0, x1, y1 = _rect("ramp")
    assert abs((y1 - y0) - (x1 - x0) / 2) <= 2  # 40 x 20 keeps its aspect
    ps.set_build_gui(False)
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _counts(img) == (0, 0)


def test_camera_view_image_gets_a_window_when_asked():
    ps.set_window_size(W, H)
    params = ps.CameraParameters(ps.CameraIntrinsics(fov_vertical_deg=60, aspect=1.0),
                                 ps.CameraExtrinsics(root=(0, 0, 3), look_dir=(0, 0, -1),
                                                     up_dir=(0, 1, 0)))
    cam = ps.register_camera_view("cam", params)
    q = cam.add_color_image_quantity("photo", _half_image(), enabled=True)
    ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _rect("photo##cam") is None  # camera views show images on their frustum
    q.set_show_in_imgui_window(True)
    ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _rect("photo##cam") is not None


def test_show_in_imgui_window_off_hides_the_window():
    ps.set_window_size(W, H)
    ps.set_background_color((1.0, 1.0, 1.0))
    q = ps.add_color_image_quantity("halves", _half_image(), enabled=True,
                                    show_in_imgui_window=False)
    img = ps.screenshot_to_buffer(transparent_bg=False, include_UI=True)
    assert _rect("halves") is None and _counts(img) == (0, 0)
    assert not q.get_show_in_imgui_window()


def test_scene_reset_clears_floating_images():
    ps.add_color_image_quantity("halves", _half_image())
    assert floating_images.has_quantity("halves")
    scene.reset()
    assert not floating_images.quantities
