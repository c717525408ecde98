"""`sciscope view FILE --screenshot PNG --size WxH` renders headless and exits; help is complete."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest


def _run(args: list[str], cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "RENDERCANVAS_BACKEND", "WGPU_GUI_BACKEND")}
    env["XDG_RUNTIME_DIR"] = str(cwd)
    return subprocess.run([sys.executable, "-m", "sciscope", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


@pytest.mark.render
@pytest.mark.parametrize("flag", ["--screenshot", "--output"])
def test_view_bunny_mesh_screenshot(flag, data_dir, tmp_path):
    from PIL import Image

    proc = _run(["view", str(data_dir / "bunny.mesh"), flag, "b.png", "--size", "200x150"],
                tmp_path)
    assert proc.returncode == 0, proc.stderr[-4000:]
    out = tmp_path / "b.png"
    assert str(out.resolve()) in proc.stdout
    with Image.open(out) as im:
        assert im.format == "PNG"
        img = np.asarray(im.convert("RGB")).astype(int)
    assert img.shape == (150, 200, 3)
    # The tetrahedral bunny shows as colored (non-gray) pixels on the white/gray background.
    chroma = img.max(axis=2) - img.min(axis=2)
    assert np.mean(chroma > 40) > 0.05
    assert len(np.unique(img.reshape(-1, 3) // 8, axis=0)) > 30  # shaded, not flat


def _options(parser) -> list[tuple[str, str | None]]:
    """(first flag, or the positional's metavar; help) for each argument."""
    return [(a.option_strings[0] if a.option_strings else a.metavar, a.help)
            for a in parser._actions]


def test_help_lists_every_option_with_a_description():
    from sciscope.cli import build_parser

    parser = build_parser()
    text = parser.format_help()
    sub = next(a for a in parser._actions if hasattr(a, "choices") and a.choices)
    for name, command in sub.choices.items():
        assert name in text
        own = command.format_help()
        for option, description in _options(command):
            assert description, f"{name} {option} has no help"
            assert len(description.splitlines()) == 1
            assert option in own
            if option != "-h":
                assert f"{option}" in text and description in text  # listed at the top too
        for flag in ("--screenshot", "--output", "--size", "--headless"):
            assert flag in own and flag in text
