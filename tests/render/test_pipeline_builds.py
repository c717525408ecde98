"""A first frame builds its pipelines on worker threads and draws the same picture."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render


def test_first_frame_pipelines_come_from_worker_threads(offscreen_128, monkeypatch):
    device = get_engine().device
    create = device.create_render_pipeline
    made_on = []

    def recording(**kwargs):
        made_on.append((kwargs.get("label"), threading.current_thread().name))
        return create(**kwargs)

    monkeypatch.setattr(device, "create_render_pipeline", recording)
    graph = get_engine().frame_graph  # as in a new process: none of these pipelines made
    graph.composite._pipelines.clear()
    graph.ground._pipelines.clear()
    for key in [k for k in graph.shared._pipelines if k[0] == "curve_network.wgsl"]:
        del graph.shared._pipelines[key]
    nodes = np.array([[0, 0, 0], [1, 0.2, 0], [1, 1, 0.3], [0, 1, 0]], float)
    cn = ps.register_curve_network("c", nodes, "loop", radius=0.07, enabled=True)
    cn.set_material("mud")
    first = ps.screenshot_to_buffer(transparent_bg=False)
    workers = {label for label, thread in made_on if thread.startswith("sciscope-pipeline")}
    assert {"composite", "ground", "curve_network.wgsl"} <= workers, made_on
    monkeypatch.setattr(device, "create_render_pipeline", create)
    again = ps.screenshot_to_buffer(transparent_bg=False)
    assert np.array_equal(first, again)
    assert (first[..., :3].astype(int).sum(-1) > 0).sum() > 500

