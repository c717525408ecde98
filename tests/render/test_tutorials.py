"""The notebooks in docs/tutorials run headless, without errors, and end with an image."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

pytestmark = pytest.mark.render

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

TUTORIALS = Path(__file__).resolve().parents[2] / "docs" / "tutorials"
#: notebook -> packages it needs beyond sciscope
NEEDS = {
    "01_points_and_meshes.ipynb": ["trimesh"],
    "02_quantities_from_libigl.ipynb": ["trimesh", "igl"],
    "03_volumes_and_pyvista.ipynb": ["pyvista"],
    "04_trimesh.ipynb": ["trimesh"],
    "05_animation_and_updates.ipynb": [],
    "06_picking_and_custom_ui.ipynb": ["trimesh", "imgui_bundle"],
    "07_rendering_quality.ipynb": ["trimesh"],
}


@pytest.mark.parametrize("name", sorted(NEEDS))
def test_tutorial_runs_and_ends_with_a_screenshot(name, tmp_path):
    for module in NEEDS[name]:
        pytest.importorskip(module)
    path = TUTORIALS / name
    book = nbformat.read(path, as_version=4)
    env_backup = {k: os.environ.pop(k) for k in ("DISPLAY", "WAYLAND_DISPLAY")
                  if k in os.environ}
    try:
        client = nbclient.NotebookClient(book, timeout=120, kernel_name="python3",
                                         resources={"metadata": {"path": str(tmp_path)}})
        try:
            client.execute()
        except nbclient.exceptions.CellExecutionError as exc:  # the failing cell's traceback
            pytest.fail(f"{name} failed:\n{exc}")
    finally:
        os.environ.update(env_backup)
    errors = [o for c in book.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors
    last = book.cells[-1]
    assert any("image/png" in o.get("data", {}) for o in last.outputs), "no image at the end"
    pngs = sorted(p.name for p in tmp_path.glob("tutorial_*.png"))
    assert len(pngs) == 1 and pngs[0].startswith("tutorial_0" + name[1])
