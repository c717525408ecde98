"""Implicit surfaces ray-marched into render images, checked against an analytic sphere."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import alpha_mask, mask_radius_px, ortho_radius_px, perspective_radius_px

pytestmark = pytest.mark.render

SIZE = 96
C = SIZE // 2
EYE = np.array([0.0, 0.0, 5.0])


def _sdf(p):
    return np.linalg.norm(p, axis=1) - 1.0


def _sphere_depth(origin, rays) -> np.ndarray:
    """Distance along unit ``rays`` from ``origin`` to the unit sphere (inf: miss)."""
    b = rays @ origin
    disc = b * b - (origin @ origin - 1.0)
    return np.where(disc >= 0, -b - np.sqrt(np.maximum(disc, 0.0)), np.inf)


def _check_depth(depth, want):
    np.testing.assert_array_equal(np.isfinite(depth), np.isfinite(want))
    hit = np.isfinite(want)
    err = np.abs(depth[hit] - want[hit])
    # Grazing rays at the silhouette converge slowest; the rest is within hit_dist.
    assert np.median(err) < 1e-3 and err.max() < 0.05


@pytest.fixture
def view():
    ps.set_window_size(SIZE, SIZE)
    ps.set_ground_plane_mode("none")
    ps.look_at(EYE, (0.0, 0.0, 0.0))
    yield
    ps.remove_all_floating_quantities()


@pytest.mark.parametrize("mode", ["sphere_march", "fixed_step"])
def test_sphere_depth_and_silhouette(view, mode):
    q = ps.render_implicit_surface("sphere", _sdf, mode, color=(0.2, 0.4, 0.8), enabled=True)
    assert ps.get_floating_quantity("sphere") is q and q.get_color() == (0.2, 0.4, 0.8)
    rays = ps.get_view_camera_parameters().generate_camera_rays((SIZE, SIZE))
    _check_depth(q.depth, _sphere_depth(EYE, rays))
    # The normal facing the camera at the center, tilted outward left of it.
    np.testing.assert_allclose(q.normals[C, C], rays[C, C] * -1, atol=0.05)
    assert q.normals[C, C - 20, 0] < -0.3
    mask = alpha_mask(ps.screenshot_to_buffer())
    want = perspective_radius_px(1.0, 5.0, 45.0, SIZE)
    assert mask_radius_px(mask) == pytest.approx(want, abs=1.5)
    assert mask[C, C] and not mask[C, C + int(want) + 3] and not mask[3, 3]


def test_subsample_factor_and_orthographic_view(view):
    q = ps.render_implicit_surface("sphere", _sdf, "sphere_march", subsample_factor=2,
                                   enabled=True)
    assert q.depth.shape == (SIZE // 2, SIZE // 2)
    mask = alpha_mask(ps.screenshot_to_buffer())
    assert mask_radius_px(mask) == pytest.approx(perspective_radius_px(1.0, 5.0, 45.0, SIZE),
                                                 abs=2.0)
    ps.set_view_projection_mode("orthographic")
    q = ps.render_implicit_surface("sphere", _sdf, "sphere_march", enabled=True)
    # Parallel rays from the camera plane z = 5: depth 5 - sqrt(1 - r^2).
    assert q.depth[C, C] == pytest.approx(4.0, abs=1e-3)
    mask = alpha_mask(ps.screenshot_to_buffer())
    want = ortho_radius_px(1.0, ps.get_length_scale(), 45.0, SIZE)
    assert mask_radius_px(mask) == pytest.approx(want, abs=1.5)


def test_distances_are_relative_to_the_length_scale_unless_told(view):
    ps.set_length_scale(0.1)  # the default miss_dist 20 * 0.1 ends rays before the sphere
    q = ps.render_implicit_surface("s", _sdf, "sphere_march", dim=(8, 8))
    assert q.depth.shape == (8, 8) and np.isinf(q.depth).all()
    q = ps.render_implicit_surface("s", _sdf, "sphere_march", dim=(8, 8), miss_dist=10.0,
                                   miss_dist_relative=False)
    rays = ps.get_view_camera_parameters().generate_camera_rays((8, 8))
    _check_depth(q.depth, _sphere_depth(EYE, rays))
    # A fixed step longer than the sphere is wide steps over it.
    q = ps.render_implicit_surface("s", _sdf, "fixed_step", dim=(8, 8), step_size=3.5,
                                   step_size_relative=False, miss_dist=10.0,
                                   miss_dist_relative=False)
    assert np.isinf(q.depth).all()
    q = ps.render_implicit_surface("s", _sdf, "fixed_step", dim=(8, 8), step_size=0.05,
                                   step_size_relative=False, miss_dist=10.0,
                                   miss_dist_relative=False)
    _check_depth(q.depth, _sphere_depth(EYE, rays))


def test_color_scalar_and_raw_color_variants(view, capsys):
    def red_left_blue_right(p):
        out = np.zeros((len(p), 3))
        out[p[:, 0] < 0, 0] = 1.0
        out[p[:, 0] >= 0, 2] = 1.0
        return out

    ps.render_implicit_surface_color("c", _sdf, red_left_blue_right, "sphere_march",
                                     material="flat", enabled=True)
    img = ps.screenshot_to_buffer()
    assert tuple(img[C, C - 10, :3]) == (255, 0, 0)
    assert tuple(img[C, C + 10, :3]) == (0, 0, 255)
    ps.remove_all_floating_quantities()

    q = ps.render_implicit_surface_scalar("s", _sdf, lambda p: p[:, 0], "fixed_step",
                                          cmap="viridis", material="flat", enabled=True)
    lo, hi = q.get_vminmax()
    # misses carry the least value (drawn nowhere): no NaN to warn of, the range unchanged
    assert q.values.reshape(SIZE, SIZE)[2, 2] == lo
    assert "Invalid" not in capsys.readouterr().err
    assert -1.0 < lo < -0.8 and 0.8 < hi < 1.0  # the range of x over the visible hits
    vals = q.values.reshape(SIZE, SIZE)
    assert vals[C, C - 15] < -0.4 and vals[C, C + 15] > 0.4  # the scalar is x
    img = ps.screenshot_to_buffer().astype(int)
    shown = np.round(q.to_rgba()[C, [C - 15, C + 15], :3] * 255)
    np.testing.assert_allclose(img[C, [C - 15, C + 15], :3], shown, atol=2)
    left, right = img[C, C - 15], img[C, C + 15]
    assert left[2] > left[1] > left[0] and right[1] > right[2] and right[1] > 150
    ps.remove_all_floating_quantities()

    ps.render_implicit_surface_raw_color("r", _sdf, lambda p: np.tile([0.0, 1.0, 0.0],
                                                                      (len(p), 1)),
                                         "sphere_march", enabled=True)
    img = ps.screenshot_to_buffer()
    assert tuple(img[C, C, :3]) == (0, 255, 0) and tuple(img[C, C + 15, :3]) == (0, 255, 0)
    assert not alpha_mask(img)[3, 3]


def test_camera_view_variant_renders_from_that_camera(view):
    behind = np.array([0.0, 0.0, -3.0])
    params = ps.CameraParameters(ps.CameraIntrinsics(fov_vertical_deg=60.0, aspect=1.0),
                                 ps.CameraExtrinsics(root=behind, look_dir=(0.0, 0.0, 1.0),
                                                     up_dir=(0.0, 1.0, 0.0)))
    cv = ps.register_camera_view("cam", params, widget_color=(0.0, 0.0, 0.0))
    ps.set_length_scale(1.0)  # one camera alone spans almost nothing
    with pytest.raises(ValueError, match="'dim'"):
        ps.render_implicit_surface("s", _sdf, "sphere_march", camera_view=cv)
    q = ps.render_implicit_surface("s", _sdf, "sphere_march", camera_view="cam",
                                   dim=(40, 30))
    assert q.depth.shape == (30, 40) and cv.has_quantity("s")
    assert not ps.has_floating_quantity("s")
    q = ps.render_implicit_surface_raw_color(
        "s", _sdf, lambda p: np.tile([1.0, 0.0, 0.0], (len(p), 1)), "sphere_march",
        camera_view=cv, dim=(SIZE, SIZE), enabled=True)
    assert q.depth[C, C] == pytest.approx(2.0, abs=1e-3)  # from z = -3, not the scene camera
    _check_depth(q.depth, _sphere_depth(behind, params.generate_camera_rays((SIZE, SIZE))))
    cv.set_view_to_this_camera()
    img = ps.screenshot_to_buffer()
    red = (img[C, :, 0] == 255) & (img[C, :, 1] == 0)
    assert red.sum() / 2 == pytest.approx(perspective_radius_px(1.0, 3.0, 60.0, SIZE), abs=1.5)


def test_bad_input_raises_and_leaves_the_scene_unchanged(view):
    calls = []

    def counted(p):
        calls.append(len(p))
        return _sdf(p)

    with pytest.raises(ValueError, match="'mode'"):
        ps.render_implicit_surface("x", counted, "ray_trace")
    with pytest.raises(TypeError, match="'func'"):
        ps.render_implicit_surface("x", 3.0, "sphere_march")
    with pytest.raises(TypeError, match="'func_color'"):
        ps.render_implicit_surface_color("x", counted, None, "sphere_march")
    with pytest.raises(TypeError, match="unexpected keyword argument.*enabld"):
        ps.render_implicit_surface("x", counted, "sphere_march", enabld=True)
    with pytest.raises(ValueError, match="'subsample_factor'"):
        ps.render_implicit_surface("x", counted, "sphere_march", subsample_factor=0)
    with pytest.raises(ValueError, match="'hit_dist'"):
        ps.render_implicit_surface("x", counted, "fixed_step", hit_dist=-1.0)
    with pytest.raises(TypeError, match="'camera_view'"):
        ps.render_implicit_surface("x", counted, "sphere_march", camera_view=object())
    with pytest.raises(ValueError, match="'color'"):
        ps.render_implicit_surface("x", counted, "sphere_march", color=(2.0, 0.0, 0.0))
    assert calls == []  # every argument is checked before the march
    with pytest.raises(ValueError, match=r"'func' must return an array of shape \(N,\)"):
        ps.render_implicit_surface("x", lambda p: _sdf(p)[:-1], "sphere_march")
    with pytest.raises(ValueError, match=r"'func_scalar' must return an array of shape"):
        ps.render_implicit_surface_scalar("x", _sdf, lambda p: np.zeros((len(p), 2)),
                                          "sphere_march")
    with pytest.raises(ValueError, match=r"'func_color' must return colors in \[0, 1\]"):
        ps.render_implicit_surface_color("x", _sdf, lambda p: np.full((len(p), 3), 2.0),
                                         "sphere_march")
    with pytest.raises(ValueError, match="'cmap'|colormap"):
        ps.render_implicit_surface_scalar("x", _sdf, lambda p: p[:, 0], "sphere_march",
                                          cmap="no-such-map")
    assert not ps.has_floating_quantity("x")
