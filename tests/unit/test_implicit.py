"""The numpy ray marcher of implicit surfaces (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest

from sciscope.core import implicit

SETTINGS = implicit.MarchSettings(miss_dist=20.0, hit_dist=1e-4, step_factor=0.99,
                                  step_size=1e-2, n_max_steps=1024, normal_sample_eps=1e-3)


def _sphere(p):
    return np.linalg.norm(p, axis=1) - 1.0


def _rays(n=9):
    """Rays from (0, 0, 5) toward points of the plane z = 0 along x in [-2, 2]."""
    targets = np.stack([np.linspace(-2, 2, n), np.zeros(n), np.zeros(n)], axis=1)
    origins = np.tile([0.0, 0.0, 5.0], (n, 1))
    dirs = targets - origins
    return origins, dirs / np.linalg.norm(dirs, axis=1, keepdims=True)


def _straight():
    """One ray from (0, 0, 5) toward the origin: it meets the sphere at depth 4."""
    return np.array([[0.0, 0.0, 5.0]]), np.array([[0.0, 0.0, -1.0]])


def _analytic(origins, dirs):
    b = np.einsum("ij,ij->i", origins, dirs)
    disc = b * b - (np.einsum("ij,ij->i", origins, origins) - 1.0)
    return np.where(disc >= 0, -b - np.sqrt(np.maximum(disc, 0)), np.inf)


@pytest.mark.parametrize("mode", ["sphere_march", "fixed_step"])
def test_march_finds_the_sphere_and_misses_around_it(mode):
    o, d = _rays()
    depth = implicit.march(_sphere, o, d, mode, SETTINGS)
    want = _analytic(o, d)
    np.testing.assert_array_equal(np.isfinite(depth), np.isfinite(want))
    assert np.isfinite(want).sum() == 5  # the middle rays hit, the outer ones miss
    np.testing.assert_allclose(depth[np.isfinite(want)], want[np.isfinite(want)], atol=1e-3)


def test_fixed_step_places_the_crossing_between_samples():
    o, d = _straight()
    coarse = implicit.MarchSettings(20.0, 1e-6, 0.99, 0.3, 1024, 1e-3)
    depth = implicit.march(_sphere, o, d, "fixed_step", coarse)
    assert depth[0] == pytest.approx(4.0, abs=1e-9)  # linear func along the ray: exact


def test_func_is_called_on_a_shrinking_set_of_rays():
    sizes = []

    def func(p):
        sizes.append(len(p))
        assert not p.flags.writeable
        return _sphere(p)

    o, d = _rays(21)
    implicit.march(func, o, d, "fixed_step", SETTINGS)
    assert sizes[0] == 21
    assert sizes == sorted(sizes, reverse=True) and sizes[-1] < 21


def test_max_steps_and_miss_dist_end_rays_as_misses():
    o, d = _straight()
    few = implicit.MarchSettings(20.0, 1e-4, 0.99, 1e-2, 10, 1e-3)  # 10 * 0.01 < 4
    assert np.isinf(implicit.march(_sphere, o, d, "fixed_step", few)[0])
    near = implicit.MarchSettings(3.0, 1e-4, 0.99, 1e-2, 1024, 1e-3)  # the sphere is at 4
    assert np.isinf(implicit.march(_sphere, o, d, "sphere_march", near)[0])
    depth = implicit.march(_sphere, o, d, "sphere_march", SETTINGS)[0]
    assert depth == pytest.approx(4.0, abs=1e-4)


def test_normals_are_the_unit_gradient():
    pts = np.array([[0.0, 0.0, 1.0], [0.6, 0.8, 0.0], [-1.0, 0.0, 0.0]])
    n = implicit.normals(_sphere, pts, np.full(3, 4.0), SETTINGS)
    np.testing.assert_allclose(n, pts, atol=1e-6)


def test_bad_func_output_names_the_function():
    o, d = _rays(4)
    with pytest.raises(ValueError, match=r"'func' must return an array of shape \(N,\)"):
        implicit.march(lambda p: np.zeros((len(p), 2)), o, d, "sphere_march", SETTINGS)
    with pytest.raises(ValueError, match="'func' must return an array of shape"):
        implicit.march(lambda p: 1.0, o, d, "sphere_march", SETTINGS)
    with pytest.raises(ValueError, match="'func' returned NaN"):
        implicit.march(lambda p: np.full(len(p), np.nan), o, d, "sphere_march", SETTINGS)
    with pytest.raises(ValueError, match="'func_color' must return an array of shape"):
        implicit.evaluate("func_color", lambda p: np.zeros(len(p)), o, channels=3)
    with pytest.raises(ValueError, match="'func' must return an array of numbers"):
        implicit.evaluate("func", lambda p: ["a"] * len(p), o)


def test_relative_march_options_also_take_the_value_itself():
    """step_size_relative=0.05, as polyscope's docs write it, is a step of 0.05 length
    scales; a bool keeps meaning whether step_size is relative."""
    import sciscope as ps
    from sciscope._implicit import _settings
    from sciscope.core.scene import scene

    ps.register_point_cloud("extent", np.array([[0.0, 0.0, 0.0], [3.0, 4.0, 0.0]]))
    ls = scene.length_scale
    assert _settings({"step_size_relative": 0.05}).step_size == pytest.approx(0.05 * ls)
    assert _settings({"step_size": 0.05}).step_size == pytest.approx(0.05 * ls)
    assert _settings({"step_size": 0.05, "step_size_relative": False}).step_size == 0.05
    assert _settings({"miss_dist_relative": 3}).miss_dist == pytest.approx(3 * ls)
    assert _settings({}).hit_dist == pytest.approx(1e-4 * ls)
    with pytest.raises(ValueError, match="not both"):
        _settings({"step_size": 0.1, "step_size_relative": 0.05})
    with pytest.raises(ValueError, match="'hit_dist_relative'"):
        _settings({"hit_dist_relative": -1.0})
    ps.remove_all_structures()
