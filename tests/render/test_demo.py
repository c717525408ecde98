"""`python -m sciscope demo` / `view` without a display write images; bad input fails cleanly."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest


def _headless_env(tmp_path: Path) -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "RENDERCANVAS_BACKEND", "WGPU_GUI_BACKEND")}
    env["XDG_RUNTIME_DIR"] = str(tmp_path)
    return env


def _run(args: list[str], cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sciscope", *args], cwd=cwd,
                          env=_headless_env(cwd), capture_output=True, text=True,
                          timeout=timeout)


def _load_rgb(path: Path) -> np.ndarray:
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def _assert_not_blank(img: np.ndarray) -> None:
    flat = img.reshape(-1, 3).astype(int)
    colors = np.unique(flat // 8, axis=0)  # distinct colors, ignoring tiny differences
    assert len(colors) > 100, f"only {len(colors)} distinct colors"
    chroma = flat.max(axis=1) - flat.min(axis=1)
    colorful = np.mean(chroma > 60)  # background is white and the ground gray: no chroma
    assert colorful > 0.05, f"only {colorful:.1%} of the pixels show colored geometry"
    assert np.mean(np.all(flat > 245, axis=1)) < 0.9  # not (almost) all background


@pytest.mark.render
def test_demo_writes_png_headless(tmp_path):
    proc = _run(["demo", "--output", "tmp.png"], tmp_path)
    assert proc.returncode == 0, proc.stderr[-4000:]
    out = tmp_path / "tmp.png"
    assert out.is_file()
    assert str(out.resolve()) in proc.stdout  # the absolute path is printed
    img = _load_rgb(out)
    assert img.shape == (720, 1280, 3)
    _assert_not_blank(img)
    # The three structures all show up: viridis torus, orange sphere, rainbow coil.
    flat = img.reshape(-1, 3).astype(int)
    r, g, b = flat[:, 0], flat[:, 1], flat[:, 2]
    assert np.sum((r > 200) & (g > 90) & (g < 170) & (b < 110)) > 500  # orange sphere
    assert np.sum((b > 70) & (r < 90) & (g < 60)) > 500  # viridis purple
    assert np.sum((g > 150) & (r < 120) & (b < 100)) > 50  # green coil points


@pytest.mark.render
def test_demo_without_display_writes_default_png_in_cwd(tmp_path):
    proc = _run(["demo", "--size", "320x200"], tmp_path)
    assert proc.returncode == 0, proc.stderr[-4000:]
    out = tmp_path / "sciscope-demo.png"
    assert out.is_file()
    assert str(out.resolve()) in proc.stdout
    img = _load_rgb(out)
    assert img.shape == (200, 320, 3)
    _assert_not_blank(img)


def test_demo_scene_registers_structures():
    import sciscope as ps
    from sciscope.demo import build_demo_scene

    build_demo_scene()
    assert ps.has_surface_mesh("torus")
    assert ps.has_point_cloud("coil")
    sphere = ps.get_surface_mesh("uv sphere")
    degrees = set(sphere.polygons.degrees().tolist())
    assert degrees == {3, 4}  # mixed triangles and quads
    assert sphere.get_edge_width() == 1.0
    assert 1500 <= ps.get_point_cloud("coil").n_points() <= 3000


@pytest.mark.render
def test_view_writes_png_of_mesh_and_point_cloud(tmp_path):
    import trimesh

    mesh = trimesh.creation.icosphere(subdivisions=2)
    mesh.visual.vertex_colors = np.c_[
        (mesh.vertices * 0.5 + 0.5) * 255, np.full(len(mesh.vertices), 255)
    ].astype(np.uint8)
    mesh.export(tmp_path / "ball.ply")
    pts = np.random.default_rng(0).normal(size=(300, 3)) * 0.3 + [2.5, 0, 0]
    trimesh.PointCloud(pts).export(tmp_path / "cloud.ply")
    proc = _run(["view", "ball.ply", "cloud.ply", "--output", "view.png", "--size", "256x192"],
                tmp_path)
    assert proc.returncode == 0, proc.stderr[-4000:]
    img = _load_rgb(tmp_path / "view.png")
    assert img.shape == (192, 256, 3)
    _assert_not_blank(img)


def test_view_missing_file_exits_2_with_message(tmp_path):
    proc = _run(["view", "does-not-exist.obj"], tmp_path, timeout=60)
    assert proc.returncode == 2
    assert "file not found: does-not-exist.obj" in proc.stderr
    assert not list(tmp_path.glob("*.png"))


@pytest.mark.parametrize("args", [[], ["bogus"], ["view"], ["demo", "--size", "12"],
                                  ["view", "x.obj", "--output", "x.txt"]])
def test_bad_arguments_are_argparse_errors(args, capsys):
    from sciscope.cli import main

    with pytest.raises(SystemExit) as info:
        main(args)
    assert info.value.code == 2
    assert "usage:" in capsys.readouterr().err


def test_cli_main_missing_file_returns_2(tmp_path, capsys):
    from sciscope.cli import main

    assert main(["view", str(tmp_path / "nope.ply")]) == 2
    assert "file not found" in capsys.readouterr().err
