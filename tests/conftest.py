"""Shared fixtures: a fresh scene for every test, small offscreen sizes for render tests."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

DATA_DIR = Path(__file__).resolve().parents[2] / "shared" / "data"


@pytest.fixture(autouse=True)
def fresh_scene():
    """Every test starts from an empty scene with polyscope's defaults."""
    from sciscope.core.palette import reset_palette
    from sciscope.core.scene import scene

    scene.reset()
    reset_palette()
    yield scene
    scene.reset()


@pytest.fixture
def data_dir() -> Path:
    """The shared real-data folder; tests that need it skip when it is absent."""
    if not DATA_DIR.is_dir():
        pytest.skip(f"shared data folder not found at {DATA_DIR}")
    return DATA_DIR


def _set_size(width: int, height: int):
    import sciscope as ps

    ps.set_window_size(width, height)
    return width, height


@pytest.fixture
def offscreen_128():
    return _set_size(128, 128)


@pytest.fixture
def offscreen_256():
    return _set_size(256, 256)


@pytest.fixture
def artifacts_dir() -> Path:
    """Where render tests write images on failure (kept out of the repository)."""
    path = Path(os.environ.get("SCISCOPE_TEST_OUTPUT", "test-output"))
    path.mkdir(parents=True, exist_ok=True)
    return path
