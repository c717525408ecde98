"""show() in Jupyter: an interactive jupyter_rfb canvas in the cell, drawn by the frame graph.

Runs a real notebook through nbclient and an IPython kernel (skipped when either is missing).
"""

from __future__ import annotations

import base64
import io
import textwrap

import numpy as np
import pytest

pytestmark = pytest.mark.render

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("jupyter_rfb")
pytest.importorskip("ipykernel")

WIDGET_MIME = "application/vnd.jupyter.widget-view+json"

CELLS = [
    """
    import numpy as np
    import sciscope as ps
    ps.set_window_size(96, 64)
    ps.set_ground_plane_mode("none")
    ps.set_background_color((1.0, 1.0, 1.0))
    pts = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    pc = ps.register_point_cloud("p", pts, color=(0.9, 0.1, 0.1), radius=0.05)
    ps.look_at((0.5, 0.5, 3.0), (0.5, 0.5, 0.0))
    ps.show()
    """,
    """
    img = ps.screenshot_to_buffer(transparent_bg=False)
    red = int(((img[..., 0] > 150) & (img[..., 1] < 100)).sum())
    print("shape", img.shape, "red", red)
    """,
    """
    from sciscope.app import window
    first = window.read_window_pixels()
    ticks = []
    def callback():
        ticks.append(len(ticks))
        pc.update_point_positions(pts + 0.1 * len(ticks))
    ps.set_user_callback(callback)
    for _ in range(3):
        ps.frame_tick()
    ps.clear_user_callback()
    moved = np.allclose(pc.points, pts + 0.3)
    changed = not np.array_equal(first, window.read_window_pixels())
    print("ticks", len(ticks), "moved", moved, "frame changed", changed)
    """,
    """
    ps.show()  # a second view of the same scene in another cell
    print("views", len(window._state.notebook_views))
    """,
]


def _kernel_available() -> bool:
    try:
        from jupyter_client.kernelspec import KernelSpecManager

        return "python3" in KernelSpecManager().find_kernel_specs()
    except Exception:
        return False


def _snapshot_png(outputs) -> np.ndarray | None:
    """The static image jupyter_rfb leaves in the output (an <img> data URL), as RGB."""
    from PIL import Image

    for out in outputs:
        html = out.get("data", {}).get("text/html", "")
        marker = "data:image/png;base64,"
        if marker in html:
            data = html.split(marker, 1)[1].split('"', 1)[0]
            return np.asarray(Image.open(io.BytesIO(base64.b64decode(data))).convert("RGB"))
    return None


@pytest.mark.skipif(not _kernel_available(), reason="no python3 Jupyter kernel installed")
def test_show_in_a_notebook_gives_a_widget_and_animates(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(textwrap.dedent(c).strip()) for c in CELLS]
    client = nbclient.NotebookClient(nb, timeout=240, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()

    for cell in nb.cells:
        errors = [o for o in cell.outputs if o.get("output_type") == "error"]
        assert not errors, "\n".join(e.get("evalue", "") for e in errors)

    show_outputs = nb.cells[0].outputs
    assert any(WIDGET_MIME in o.get("data", {}) for o in show_outputs), show_outputs
    snapshot = _snapshot_png(show_outputs)
    assert snapshot is not None, "no static image left in the saved notebook"
    red = (snapshot[..., 0] > 150) & (snapshot[..., 1] < 100)
    assert red.sum() > 5  # the points are in the static image

    text = "".join(o.get("text", "") for o in nb.cells[1].outputs)
    assert "shape (64, 96, 4)" in text
    assert int(text.split("red", 1)[1]) > 5
    text = "".join(o.get("text", "") for o in nb.cells[2].outputs)
    assert "ticks 3" in text and "moved True" in text and "frame changed True" in text
    assert any(WIDGET_MIME in o.get("data", {}) for o in nb.cells[3].outputs)
    text = "".join(o.get("text", "") for o in nb.cells[3].outputs)
    assert "views 2" in text


def test_frame_tick_loop_without_show_keeps_the_screenshot_size():
    """frame_tick in a kernel opens an unseen widget (1 x 1): callbacks still run and
    screenshots keep the scene's window size."""
    cells = [
        """
        import numpy as np
        import sciscope as ps
        ps.set_window_size(96, 64)
        pc = ps.register_point_cloud("p", np.random.default_rng(0).normal(size=(50, 3)))
        count = []
        ps.set_user_callback(lambda: count.append(1))
        """,
        """
        for i in range(3):
            pc.update_point_positions(np.random.default_rng(i).normal(size=(50, 3)))
            ps.frame_tick()
        img = ps.screenshot_to_buffer()
        print("result", img.shape, len(count))
        """,
    ]
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(textwrap.dedent(c)) for c in cells]
    try:
        out = nbclient.NotebookClient(nb, timeout=180, kernel_name="python3").execute()
    except nbclient.exceptions.CellExecutionError as exc:
        pytest.fail(f"notebook failed: {exc}")
    text = "".join(o.get("text", "") for c in out.cells for o in c.get("outputs", []))
    assert "result (64, 96, 4) 3" in text
