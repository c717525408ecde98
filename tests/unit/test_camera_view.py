"""Camera parameters math, camera view options and image quantities, without a GPU."""

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.camera_parameters import CameraExtrinsics, CameraIntrinsics, CameraParameters


@pytest.fixture(autouse=True)
def _clean():
    ps.remove_all_structures()
    ps.remove_all_floating_quantities()
    yield
    ps.remove_all_structures()
    ps.remove_all_floating_quantities()


def _params(root=(1.0, 2.0, 3.0), look=(0.0, 0.0, -1.0), up=(0.0, 1.0, 0.0), fov=60.0,
            aspect=1.5):
    return CameraParameters(CameraIntrinsics(fov_vertical_deg=fov, aspect=aspect),
                            CameraExtrinsics(root=root, look_dir=look, up_dir=up))


def test_intrinsics_any_two_of_three():
    a = CameraIntrinsics(fov_vertical_deg=60.0, aspect=2.0)
    b = CameraIntrinsics(fov_horizontal_deg=a.get_fov_horizontal_deg(), aspect=2.0)
    c = CameraIntrinsics(fov_vertical_deg=60.0, fov_horizontal_deg=a.get_fov_horizontal_deg())
    for other in (b, c):
        assert other.get_fov_vertical_deg() == pytest.approx(60.0)
        assert other.get_aspect() == pytest.approx(2.0)
    # tan(h/2) = aspect * tan(v/2)
    assert np.tan(np.radians(a.get_fov_horizontal_deg()) / 2) == pytest.approx(
        2.0 * np.tan(np.radians(30.0)))


def test_extrinsics_round_trip_through_view_matrix():
    root, look, up = np.array([1.0, -2.0, 0.5]), np.array([1.0, 1.0, 0.0]), np.array([0, 0, 1.0])
    e = CameraExtrinsics(root=root, look_dir=look, up_dir=up)
    E = e.get_E()
    assert np.allclose(E[:3, :3] @ E[:3, :3].T, np.eye(3))
    assert np.allclose(E @ np.append(root, 1.0), (0, 0, 0, 1))  # the root is the origin
    # the look direction maps to -z in camera space, up to +y
    assert np.allclose(E[:3, :3] @ (look / np.linalg.norm(look)), (0, 0, -1))
    assert np.allclose(E[:3, :3] @ up, (0, 1, 0))
    again = CameraExtrinsics(mat=E)
    assert np.allclose(again.get_position(), root)
    assert np.allclose(again.get_look_dir(), look / np.linalg.norm(look))
    assert np.allclose(again.get_up_dir(), up)
    assert np.allclose(again.get_right_dir(), np.cross(look, up) / np.linalg.norm(look))


def test_up_is_orthogonalized():
    e = CameraExtrinsics(root=(0, 0, 0), look_dir=(0, 0, -1), up_dir=(0, 1, 1))
    assert np.allclose(e.get_up_dir(), (0, 1, 0))


def test_generate_camera_rays():
    p = _params(look=(0.0, -1.0, -1.0), up=(0, 1, 0))
    rays = p.generate_camera_rays((7, 5))  # (width, height), as polyscope takes it
    assert rays.shape == (5, 7, 3)
    assert np.allclose(np.linalg.norm(rays, axis=-1), 1.0)
    assert np.allclose(rays[2, 3], p.get_look_dir())  # the center pixel looks along look_dir
    # upper_left: row 0 is above the center, column 0 on the left
    assert rays[0, 3] @ p.get_up_dir() > 0 and rays[2, 0] @ p.get_right_dir() < 0
    flipped = p.generate_camera_rays((7, 5), image_origin="lower_left")
    assert np.allclose(flipped, rays[::-1])
    corners = p.generate_camera_ray_corners()
    assert corners.shape == (4, 3)
    # the corner rays make the half-fov angle with the look direction, vertically
    cam = p.get_E()[:3, :3] @ corners[0]
    assert np.degrees(np.arctan2(cam[1], -cam[2])) == pytest.approx(30.0)
    assert -cam[0] / -cam[2] == pytest.approx(1.5 * np.tan(np.radians(30.0)))


@pytest.mark.parametrize("kwargs, exc", [
    ({"fov_vertical_deg": 60.0}, ValueError),
    ({"fov_vertical_deg": -5.0, "aspect": 1.0}, ValueError),
    ({"fov_vertical_deg": "wide", "aspect": 1.0}, TypeError),
    ({"fov_vertical_deg": 60.0, "aspect": 0.0}, ValueError),
    ({"fov_vertical_deg": 60.0, "fov_horizontal_deg": 60.0, "aspect": 3.0}, ValueError),
])
def test_intrinsics_validation(kwargs, exc):
    with pytest.raises(exc):
        CameraIntrinsics(**kwargs)


@pytest.mark.parametrize("kwargs", [
    {"root": (0, 0, 0), "look_dir": (0, 0, -1)},
    {"root": (0, 0, 0), "look_dir": (0, 0, 0), "up_dir": (0, 1, 0)},
    {"root": (0, 0, 0), "look_dir": (0, 1, 0), "up_dir": (0, 2, 0)},
    {"root": (0, 0, np.nan), "look_dir": (0, 0, -1), "up_dir": (0, 1, 0)},
    {"mat": np.ones((4, 4))},
    {"mat": np.eye(3)},
    {"mat": np.eye(4), "root": (0, 0, 0)},
])
def test_extrinsics_validation(kwargs):
    with pytest.raises(ValueError):
        CameraExtrinsics(**kwargs)


def test_parameters_type_checks():
    with pytest.raises(TypeError, match="intrinsics"):
        CameraParameters(None, CameraExtrinsics(mat=np.eye(4)))
    with pytest.raises(ValueError, match="dims"):
        _params().generate_camera_rays((5,))
    with pytest.raises(ValueError, match="image_origin"):
        _params().generate_camera_rays((5, 5), image_origin="middle")


def test_register_camera_view_options_and_errors():
    cv = ps.register_camera_view("cam", _params(), widget_color=(1.0, 0.0, 0.0),
                                 widget_thickness=0.05, enabled=True)
    assert ps.has_camera_view("cam") and ps.get_camera_view("cam") is cv
    assert cv.type_name == "Camera View"
    assert cv.get_widget_color() == (1.0, 0.0, 0.0)
    assert cv.get_widget_thickness() == 0.05
    cv.set_widget_focal_length(0.5, relative=False)
    assert cv.get_widget_focal_length() == 0.5
    nodes, edges = cv.widget_lines(1.0)
    assert np.allclose(nodes[0], (1, 2, 3))
    # the image rectangle sits 0.5 in front of the root
    assert np.allclose(nodes[1:5, 2], 2.5)
    assert np.allclose(np.abs(nodes[1:5, 1] - 2.0), 0.5 * np.tan(np.radians(30)), atol=1e-6)
    assert edges.max() == len(nodes) - 1
    with pytest.raises(TypeError, match="camera_parameters"):
        ps.register_camera_view("bad", np.eye(4))
    with pytest.raises(ValueError):
        ps.register_camera_view("bad", _params(), widget_thickness=-1.0)
    with pytest.raises(TypeError):
        ps.register_camera_view("bad", _params(), no_such_option=1)
    assert not ps.has_camera_view("bad")
    cv.update_camera_parameters(_params(root=(0, 0, 0)))
    assert np.allclose(cv.get_camera_parameters().get_position(), 0.0)
    ps.remove_camera_view("cam")
    assert not ps.has_camera_view("cam")


def test_set_view_camera_parameters_moves_scene_camera():
    ps.register_point_cloud("pc", np.random.default_rng(0).random((10, 3)))
    p = _params(root=(0.0, 1.0, 5.0), look=(0.0, -0.2, -1.0), fov=30.0)
    cv = ps.register_camera_view("cam", p)
    cv.set_view_to_this_camera()
    got = ps.get_view_camera_parameters()
    assert np.allclose(got.get_E(), p.get_E())
    assert got.get_fov_vertical_deg() == pytest.approx(30.0)
    assert np.allclose(ps.get_camera_view_matrix(), p.get_E())
    with pytest.raises(TypeError, match="params"):
        ps.set_view_camera_parameters("nope")


def test_scalar_image_to_rgba_gives_colormap_ends():
    from sciscope.core.colormaps import colormap_table

    vals = np.linspace(0.0, 1.0, 12).reshape(3, 4)
    q = ps.add_scalar_image_quantity("img", vals, enabled=True, cmap="viridis")
    rgba = q.to_rgba()
    table = colormap_table("viridis")
    assert rgba.shape == (3, 4, 4)
    assert np.allclose(rgba[0, 0], table[0]) and np.allclose(rgba[-1, -1], table[-1])
    low = ps.add_scalar_image_quantity("low", vals, image_origin="lower_left", vminmax=(0, 2))
    assert np.allclose(low.to_rgba()[-1, 0], table[0])  # row 0 of the input is at the bottom
    assert ps.has_floating_quantity("img") and ps.get_floating_quantity("img") is q
    assert q.is_enabled() and not low.is_enabled()


def test_color_images_and_errors():
    img = np.zeros((2, 3, 3), np.uint8)
    img[0, 0] = (255, 0, 0)
    q = ps.add_color_image_quantity("c", img)
    assert np.allclose(q.to_rgba()[0, 0], (1, 0, 0, 1))
    qa = ps.add_color_alpha_image_quantity("ca", np.full((2, 2, 4), 0.5), is_premultiplied=True)
    assert np.allclose(qa.to_rgba()[0, 0], (1, 1, 1, 0.5))
    cv = ps.register_camera_view("cam", _params())
    on_cam = cv.add_scalar_image_quantity("s", np.ones((4, 4)), enabled=True)
    assert cv.get_quantity("s") is on_cam and on_cam.is_enabled()
    assert cv.dominant_quantity() is None  # images do not color the widget
    for call, args in [
        (ps.add_scalar_image_quantity, ("x", np.ones(4))),
        (ps.add_color_image_quantity, ("x", np.ones((2, 2, 4)))),
        (ps.add_color_alpha_image_quantity, ("x", np.ones((2, 2, 3)))),
        (ps.add_color_image_quantity, ("x", np.full((2, 2, 3), 2.0))),
    ]:
        with pytest.raises(ValueError):
            call(*args)
    with pytest.raises(ValueError, match="image_origin"):
        ps.add_scalar_image_quantity("x", np.ones((2, 2)), image_origin="center")
    with pytest.raises(TypeError):
        ps.add_scalar_image_quantity("x", np.ones((2, 2)), bogus=1)
    assert not ps.has_floating_quantity("x")


def test_generate_camera_rays_takes_width_then_height():
    # polyscope's order: dims=(width, height) gives an (height, width, 3) image of rays.
    p = _params(look=(0.0, 0.0, -1.0), up=(0, 1, 0))
    rays = p.generate_camera_rays((300, 200))
    assert rays.shape == (200, 300, 3)
    corners = p.generate_camera_ray_corners()
    # the outer pixels sit half a pixel inside the image's corners
    assert np.allclose(rays[0, 0], corners[0], atol=5e-3)
    assert np.allclose(rays[-1, -1], corners[3], atol=5e-3)
