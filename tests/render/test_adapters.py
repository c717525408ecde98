"""A pyvista mesh registered through sciscope.register renders with its active scalars."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

pytestmark = pytest.mark.render
pv = pytest.importorskip("pyvista")


def test_registered_pyvista_scalar_renders(offscreen_128):
    sphere = pv.Sphere(radius=1.0, theta_resolution=24, phi_resolution=16)
    sphere.point_data["height"] = sphere.points[:, 1]  # y is up on screen
    sphere.set_active_scalars("height")
    mesh = ps.register(sphere, "pv sphere", material="flat")
    assert mesh.quantities["height"].is_enabled()
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0, 4), (0, 0, 0))
    img = ps.screenshot_to_buffer(transparent_bg=True)
    covered = img[..., 3] > 127
    assert covered.mean() > 0.1  # the sphere is there
    rgb = img[covered][:, :3].astype(int)
    # The colormap spans the height: the top and bottom of the sphere differ in color.
    rows = np.nonzero(covered.any(axis=1))[0]
    top = img[rows[0] + 3, covered[rows[0] + 3]][:, :3].astype(int).mean(axis=0)
    bottom = img[rows[-1] - 3, covered[rows[-1] - 3]][:, :3].astype(int).mean(axis=0)
    assert np.abs(top - bottom).sum() > 60
    assert rgb.std(axis=0).max() > 10  # not one flat color
