"""The same script frames the same picture in sciscope and in polyscope.

polyscope (the bench extra) renders headless through EGL in a subprocess; the silhouettes
of both images must overlap almost exactly.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import sciscope as ps

pytestmark = pytest.mark.render

SCENE = textwrap.dedent(
    """
    import numpy as np
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(400, 3)) * [1.0, 0.5, 0.3] + [2.0, 1.0, 0.0]
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t), np.zeros_like(t)], 1) * 1.5
    verts = np.concatenate([ring, [[0.0, 0.0, 0.6]]])
    faces = [[i, (i + 1) % 24, 24] for i in range(24)]
    """
)

POLYSCOPE_SCRIPT = SCENE + textwrap.dedent(
    """
    import sys, json
    import polyscope as ps
    ps.set_allow_headless_backends(True)
    ps.init("openGL3_egl")
    ps.set_window_size(160, 120)
    ps.set_ground_plane_mode("none")
    ps.register_point_cloud("pts", pts)
    ps.register_surface_mesh("cone", verts, np.array(faces))
    img = ps.screenshot_to_buffer(transparent_bg=True)
    np.save(sys.argv[1], img)
    print(json.dumps({"view": json.loads(ps.get_view_as_json())["viewMat"]}))
    """
)


def _polyscope_image(tmp_path):
    pytest.importorskip("polyscope")
    out = tmp_path / "polyscope.npy"
    proc = subprocess.run([sys.executable, "-c", POLYSCOPE_SCRIPT, str(out)],
                          capture_output=True, text=True, timeout=120)
    if proc.returncode != 0 or not out.exists():
        pytest.skip(f"polyscope could not render headless here: {proc.stderr[-400:]}")
    view = json.loads(proc.stdout.strip().splitlines()[-1])["view"]
    return np.load(out), np.array(view).reshape(4, 4)


def test_default_camera_frames_the_same_picture_as_polyscope(tmp_path):
    theirs, their_view = _polyscope_image(tmp_path)
    namespace: dict = {}
    exec(SCENE, namespace)
    ps.set_window_size(160, 120)
    ps.set_ground_plane_mode("none")
    ps.register_point_cloud("pts", namespace["pts"])
    ps.register_surface_mesh("cone", namespace["verts"], np.array(namespace["faces"]))
    ours = ps.screenshot_to_buffer(transparent_bg=True)
    np.testing.assert_allclose(ps.get_camera_view_matrix(), their_view, atol=1e-4)
    a, b = ours[..., 3] > 127, theirs[..., 3] > 127
    iou = (a & b).sum() / (a | b).sum()
    assert iou > 0.95, f"silhouettes overlap only {iou:.3f}"
