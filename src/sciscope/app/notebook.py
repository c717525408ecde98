"""The window in Jupyter: rendercanvas' widget put into a cell, with a static image of its
first frame."""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from ..core.scene import scene
from .loop import _pump
from .state import _canvas_closed, _state, _Window


def _in_notebook() -> bool:
    shell = sys.modules.get("IPython")
    if shell is None:
        return False
    try:
        ip = shell.get_ipython()
    except Exception:
        return False
    return ip is not None and ip.has_trait("kernel")


def _is_notebook_canvas(canvas: Any) -> bool:
    module = type(canvas).__module__
    return module.endswith((".jupyter", ".anywidget"))


def _show_in_notebook(win: _Window, frames: int | None) -> None:
    """In Jupyter, put an interactive canvas (rendercanvas' widget) into the cell and return.

    The canvas draws through the same frame graph as the window; later draws follow the
    notebook's own event loop (navigation, resizes) or ``frame_tick()``. A ``show()`` in
    another cell opens a second view of the same scene. The first frame is drawn before the
    widget is displayed and goes into the same output as an image, so a saved notebook (or a
    viewer without widgets) shows the scene.
    """
    if win.displayed:  # already in an earlier cell: this cell gets a view of its own
        from .window import _open_window  # window.py imports this module

        win = _open_window()
        _state.window = win
    if max(win.canvas.get_physical_size()) <= 1:
        # No frontend has sized the widget yet (it sends a resize once shown): start at the
        # window size, as the widget's first frame and the static image need a size.
        size_info = getattr(win.canvas, "_size_info", None)
        if size_info is not None:
            size_info.set_physical_size(scene.camera.width, scene.camera.height, 1.0)
    win.capture_next = True
    win.last_capture = None
    try:
        _pump(win, max(int(frames or 0), 1))
    finally:
        win.capture_next = False
    win.displayed = True
    _state.notebook_views = [v for v in _state.notebook_views if not _canvas_closed(v.canvas)]
    _state.notebook_views.append(win)
    try:
        from IPython.display import display
    except ImportError:
        return
    bundle = win.canvas._repr_mimebundle_() if hasattr(win.canvas, "_repr_mimebundle_") else None
    data, metadata = (bundle if isinstance(bundle, tuple) else (bundle, {}))
    if not isinstance(data, dict):
        display(win.canvas)
        return
    data = dict(data)
    if win.last_capture is not None:
        data["text/html"] = _image_html(win.last_capture)
    display(data, metadata=metadata, raw=True)


def _image_html(img: np.ndarray) -> str:
    """An ``<img>`` holding ``img`` (H, W, 4) uint8 as an inline PNG."""
    import base64

    from .._png import encode_png

    src = base64.b64encode(encode_png(img[..., :3])).decode("ascii")
    h, w = img.shape[:2]
    return f'<img src="data:image/png;base64,{src}" width="{w}" height="{h}" />'


def _refresh_other_views(current: _Window) -> None:
    """Ask the other notebook views of the scene to redraw (when their frontend is ready)."""
    for view in _state.notebook_views:
        if view is not current and not view.closed and not _canvas_closed(view.canvas):
            view.canvas.request_draw()
