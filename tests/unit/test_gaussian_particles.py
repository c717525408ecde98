"""Gaussian particles without a GPU: registration, gsplat's conventions, bad input."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.structures.gaussian_particles import quaternion_covariances


def _kwargs(n: int = 3, **extra):
    rng = np.random.default_rng(0)
    kw = dict(means=rng.normal(size=(n, 3)), quats=rng.normal(size=(n, 4)),
              scales=rng.uniform(0.01, 0.1, (n, 3)), opacities=rng.uniform(0, 1, n),
              colors=rng.uniform(0, 1, (n, 3)))
    kw.update(extra)
    return kw


def test_register_get_has_remove():
    g = ps.register_gaussian_particles("g", enabled=False, transparency=0.5,
                                       subsample_factor=2, **_kwargs(5))
    assert ps.has_gaussian_particles("g") and ps.get_gaussian_particles("g") is g
    assert isinstance(g, ps.GaussianParticles)
    assert g.n_particles() == 5
    assert not g.is_enabled() and g.get_transparency() == 0.5
    assert g.get_subsample_factor() == 2
    g.set_subsample_factor(4)
    assert g.get_subsample_factor() == 4
    ps.remove_gaussian_particles("g")
    assert not ps.has_gaussian_particles("g")
    with pytest.raises(ValueError):
        ps.remove_gaussian_particles("g")
    ps.remove_gaussian_particles("g", error_if_absent=False)


def test_covariance_follows_gsplat_quaternions_wxyz_and_scales_as_sigmas():
    # 90 degrees about z, unnormalized: x -> y, so sigma_x lands on the y axis.
    half = np.sqrt(0.5)
    cov = quaternion_covariances(np.array([[2 * half, 0, 0, 2 * half]]),
                                 np.array([[0.3, 0.1, 0.2]]))[0]
    np.testing.assert_allclose(cov, np.diag([0.01, 0.09, 0.04]), atol=1e-12)


def test_covars_replace_quats_and_scales():
    cov = np.diag([0.04, 0.01, 0.09])[None]
    g = ps.register_gaussian_particles("g", means=np.zeros((1, 3)), covars=cov,
                                       opacities=np.ones(1), colors=np.ones((1, 3)))
    np.testing.assert_allclose(g.covariances[0], [0.04, 0, 0, 0.01, 0, 0.09], atol=1e-7)


def test_sh_coefficients_keep_the_bases_of_the_degree():
    g = ps.register_gaussian_particles("g", sh_degree=1, **_kwargs(
        colors=np.zeros((3, 16, 3))))
    assert g.colors.shape == (3, 4, 3) and g.sh_degree == 1


@pytest.mark.parametrize("sh_degree", [None, 1])
def test_float32_inputs_are_copied_and_stay_the_callers(sh_degree):
    colors = np.zeros((3, 3), np.float32) if sh_degree is None else \
        np.zeros((3, 4, 3), np.float32)
    opacities = np.full(3, 0.5, np.float32)
    g = ps.register_gaussian_particles("g", sh_degree=sh_degree,
                                       **_kwargs(colors=colors, opacities=opacities))
    colors[...] = 1.0  # the caller's arrays stay writable and are not the structure's
    opacities[...] = 0.25
    assert not g.colors.any() and np.all(g.opacities == 0.5)


def test_extents_are_the_interquartile_box_of_the_means():
    means = np.zeros((101, 3))
    means[:, 0] = np.arange(101)
    means[100] = (1e6, 0, 0)  # a stray splat does not move the box
    g = ps.register_gaussian_particles("g", **_kwargs(101, means=means))
    low, high = g.bounding_box()
    np.testing.assert_allclose(low, [25, 0, 0])
    np.testing.assert_allclose(high, [75, 0, 0])


class _FakeTensor:
    """What sciscope asks of a torch tensor: detach().cpu().numpy()."""

    def __init__(self, arr):
        self.arr = np.asarray(arr)

    def detach(self):
        return self

    def cpu(self):
        return self

    def numpy(self):
        return self.arr


def test_tensors_are_read_through_detach_cpu_numpy():
    kw = {k: _FakeTensor(v) for k, v in _kwargs(4).items()}
    g = ps.register_gaussian_particles("g", **kw)
    np.testing.assert_allclose(g.means, kw["means"].arr, rtol=1e-6)


def _refused(error, match, **kw):
    with pytest.raises(error, match=match):
        ps.register_gaussian_particles("bad", **kw)
    assert not ps.has_gaussian_particles("bad")


@pytest.mark.parametrize("key", ["means", "opacities", "colors", "quats", "scales"])
def test_missing_arrays_are_named(key):
    kw = _kwargs()
    del kw[key]
    _refused(ValueError, f"'{key}'", **kw)


@pytest.mark.parametrize("key, value", [
    ("means", np.zeros((3, 2))), ("quats", np.zeros((3, 3))), ("scales", np.zeros((4, 3))),
    ("opacities", np.zeros((3, 1))), ("colors", np.zeros((3, 4))),
])
def test_wrong_shapes_are_named(key, value):
    _refused(ValueError, f"'{key}'", **_kwargs(**{key: value}))


def test_bad_values_are_named():
    _refused(ValueError, "'scales' must be >= 0", **_kwargs(scales=-np.ones((3, 3))))
    _refused(ValueError, "'quats'", **_kwargs(quats=np.zeros((3, 4))))
    _refused(ValueError, "'opacities'", **_kwargs(opacities=np.full(3, 1.5)))
    _refused(ValueError, "'means'", **_kwargs(means=np.full((3, 3), np.nan)))
    _refused(ValueError, "'colors'", sh_degree=2, **_kwargs(colors=np.zeros((3, 4, 3))))
    _refused(ValueError, "'sh_degree'", sh_degree=4, **_kwargs(colors=np.zeros((3, 25, 3))))
    _refused(ValueError, "'rasterize_mode'", rasterize_mode="fancy", **_kwargs())
    _refused(ValueError, "'camera_model'", camera_model="fisheye", **_kwargs())
    _refused(ValueError, "'far_plane'", near_plane=1.0, far_plane=0.5, **_kwargs())
    _refused(ValueError, "'subsample_factor'", subsample_factor=0, **_kwargs())
    _refused(TypeError, "'transparency'", transparency="half", **_kwargs())


def test_unknown_and_view_keywords_are_refused_by_name():
    _refused(TypeError, "radius", radius=1.0, **_kwargs())
    _refused(ValueError, "'viewmats'", viewmats=np.eye(4)[None], **_kwargs())


def test_a_refused_registration_keeps_the_one_before():
    g = ps.register_gaussian_particles("g", **_kwargs())
    with pytest.raises(ValueError):
        ps.register_gaussian_particles("g", **_kwargs(scales=-np.ones((3, 3))))
    assert ps.get_gaussian_particles("g") is g
