"""register_gaussian_particles and its get_ / has_ / remove_ companions."""

from __future__ import annotations

from typing import Any

from ._registration import _getter, _register
from .structures.gaussian_particles import GaussianParticles


def register_gaussian_particles(name: str, enabled: bool | None = None,
                                transparency: float | None = None,
                                subsample_factor: int | None = None,
                                **gaussian_particles_kwargs: Any) -> GaussianParticles:
    """Register 3D Gaussians given with gsplat's ``rasterization`` keywords; replaces
    Gaussian particles of the same name.

    Required: ``means`` (N, 3), ``opacities`` (N,) in [0, 1], ``colors`` ((N, 3) RGB, or
    with ``sh_degree`` 0-3 (N, K, 3) spherical-harmonic coefficients, K >= (degree + 1)^2,
    colored 0.5 + SH(view direction) as gsplat does), and ``quats`` (N, 4) wxyz (any
    nonzero length) with ``scales`` (N, 3) standard deviations, or ``covars`` (N, 3, 3)
    instead of both. Also taken: ``near_plane``, ``far_plane``, ``radius_clip``, ``eps2d``
    (the 2D dilation, 0.3 pixels^2) and ``rasterize_mode`` ('classic' or 'antialiased'),
    which change the picture as in gsplat; ``packed``, ``tile_size``, ``sparse_grad``,
    ``absgrad``, ``channel_chunk``, ``distributed`` and ``segmented`` are checked and have
    no effect; ``camera_model`` must be 'pinhole'. Arrays may be numpy arrays or torch
    tensors (copied through ``.detach().cpu().numpy()``). See GaussianParticles for how
    they are drawn and where that differs from polyscope.

    Raises
    ------
    ValueError, TypeError
        A missing or malformed array, a negative scale, a bad option or an unknown keyword
        (also the view arguments polyscope sets: ``viewmats``, ``Ks``, ``width``,
        ``height``, ``render_mode``), or an array bigger than one storage binding of
        the device; nothing is registered then.
    """
    from .render.device import get_device
    from .render.gaussian_particles import check_fits

    particles = GaussianParticles(name, enabled, transparency, subsample_factor,
                                  **gaussian_particles_kwargs)
    check_fits(particles, get_device().device)  # before it is registered: never per frame
    return _register(particles)


get_gaussian_particles, has_gaussian_particles, remove_gaussian_particles = _getter(
    GaussianParticles)
