"""init() opens the device on a thread while the render modules import."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest
import wgpu

pytestmark = pytest.mark.render


def _run(code: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)],
                          env={**os.environ, **env}, capture_output=True, text=True,
                          timeout=180)


def test_init_renders_with_the_device_made_on_the_thread():
    out = _run("""
        import threading
        import numpy as np
        import sciscope as ps
        from sciscope.render import device

        import sciscope.render.warm_up as warm

        made_on, warmed_on = [], []
        create, warm_up = device._create_device, warm.warm_up
        device._create_device = lambda: (made_on.append(threading.current_thread().name),
                                         create())[1]
        warm.warm_up = lambda d: (warm_up(d), warmed_on.append(threading.current_thread().name))
        ps.init()
        from sciscope.render.engine import get_engine
        assert get_engine().info is device.get_device()
        ps.set_window_size(64, 48)
        ps.set_ground_plane_mode("none")
        ps.register_point_cloud("p", np.zeros((1, 3)), radius=0.3, color=(1, 0, 0))
        img = ps.screenshot_to_buffer(transparent_bg=False)
        for thread in threading.enumerate():
            if thread.name == "sciscope-device":
                thread.join()
        print("MADE_ON", made_on, "WARMED_ON", warmed_on, "CENTER", img[24, 32, :3].tolist())
    """)
    assert out.returncode == 0, out.stderr
    assert "MADE_ON ['sciscope-device'] WARMED_ON ['sciscope-device']" in out.stdout
    red, green, blue = map(int, out.stdout.split("CENTER")[1].strip(" []\n").split(","))
    assert red > 100 and green < 60 and blue < 60


def test_an_error_on_the_thread_reaches_the_caller_of_init():
    out = _run("""
        import sciscope as ps
        from sciscope.render import device
        try:
            ps.init()
        except RuntimeError as exc:
            print("ERROR", exc)
        print("PENDING", device._pending, "CURRENT", device._current)
    """, SCISCOPE_ADAPTER="no-such-adapter-anywhere")
    assert out.returncode == 0, out.stderr
    assert "ERROR SCISCOPE_ADAPTER='no-such-adapter-anywhere' matches no adapter" in out.stdout
    assert "PENDING None CURRENT None" in out.stdout


def test_the_warm_up_leaves_the_device_working():
    from sciscope.render.device import get_device
    from sciscope.render.warm_up import warm_up

    device = get_device().device

    warm_up(device)  # a second time, on the tests' device: nothing left bound or mapped
    buffer = device.create_buffer_with_data(data=b"\x01\x02\x03\x04",
                                            usage=wgpu.BufferUsage.COPY_SRC)
    assert bytes(device.queue.read_buffer(buffer)) == b"\x01\x02\x03\x04"


def test_init_runs_the_first_full_collection_of_a_fresh_process():
    out = _run("""
        import gc
        import sciscope as ps
        before = gc.get_stats()[2]["collections"]
        ps.init()
        print("FULL", before, gc.get_stats()[2]["collections"])
    """)
    assert out.returncode == 0, out.stderr
    before, after = map(int, out.stdout.split("FULL")[1].split())
    assert after == max(before, 1)  # one full collection by now, and none run for nothing


def test_init_starts_the_pipeline_and_cast_threads():
    out = _run("""
        import os, threading, time
        import sciscope as ps
        from sciscope.render.pipeline_builds import WORKERS
        ps.init()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            names = [t.name for t in threading.enumerate()]
            pipeline = sum(n.startswith("sciscope-pipeline") for n in names)
            cast = sum(n.startswith("sciscope-cast") for n in names)
            if pipeline == WORKERS:
                break
            time.sleep(0.01)
        casts = min(4, os.cpu_count()) if os.cpu_count() > 1 else 0
        print("THREADS", pipeline == WORKERS, cast == casts)
    """)
    assert out.returncode == 0, out.stderr
    assert "THREADS True True" in out.stdout


def test_init_reads_the_files_a_first_frame_needs(tmp_path):
    """While the driver starts, init reads the shader sources, the default material and
    the default colormap (into a fresh user cache here): the first frame of a mesh with
    a scalar then opens no file."""
    out = _run("""
        import builtins, io, pathlib
        import numpy as np
        import sciscope as ps

        ps.init()
        opened = []
        def noting(original):
            def call(*args, **kwargs):
                opened.append(str(args[0]))
                return original(*args, **kwargs)
            return call
        builtins.open = noting(builtins.open)
        io.open = noting(io.open)
        pathlib.Path.open = noting(pathlib.Path.open)
        ps.set_window_size(96, 64)
        verts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0.2], [0, 1, 0.1]], float)
        mesh = ps.register_surface_mesh("m", verts, np.array([[0, 1, 2], [0, 2, 3]]))
        mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
        img = ps.screenshot_to_buffer(transparent_bg=False)
        lit = int((np.abs(img[..., :3].astype(int) - img[0, 0, :3]).sum(-1) > 30).sum())
        print("OPENED", opened, "LIT", lit)
    """, SCISCOPE_CACHE_DIR=str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert "OPENED [] " in out.stdout, out.stdout
    assert int(out.stdout.split("LIT")[1]) > 300
    assert any(tmp_path.iterdir())  # the defaults were made and kept for next time


def test_init_runs_the_registration_readers_and_registers_nothing():
    """Last, init runs the readers of positions, edges and faces once on tiny inputs
    (their first calls in a process are the slow ones); nothing is
    registered and the first structure still gets the palette's first color."""
    out = _run("""
        import colorsys
        import sciscope as ps
        from sciscope.core import palette
        from sciscope.structures import curve_network, point_cloud, polygons

        calls = []
        for module, name in ((point_cloud, "as_positions"), (curve_network, "read_edges"),
                             (polygons, "read_faces")):
            def counted(*args, _original=getattr(module, name), _name=name, **kwargs):
                calls.append(_name)
                return _original(*args, **kwargs)
            setattr(module, name, counted)
        ps.init()
        from sciscope.core.scene import scene
        at_init, empty = sorted(calls), len(scene.registry) == 0
        cloud = ps.register_point_cloud("p", [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
        first = colorsys.hsv_to_rgb(*palette._BASE_HSV)
        print("WARM", at_init, empty, tuple(cloud.get_color()) == first)
    """)
    assert out.returncode == 0, out.stderr
    assert "WARM ['as_positions', 'read_edges', 'read_faces'] True True" in out.stdout, \
        out.stdout


def test_init_prepares_the_first_frames_targets_and_ground_pipelines():
    """init starts the ground's pipelines for both outputs of a first frame, and on a CPU
    rasterizer makes the offscreen target, depth and readback buffer at the window size
    and clears them (Engine.prepare_targets); the first screenshot at that size draws
    into that very target with the ground pipeline built then."""
    out = _run("""
        import numpy as np
        import sciscope as ps
        from sciscope.render import frame
        ps.init()
        from sciscope.render.engine import get_engine
        engine = get_engine()
        ground = engine.frame_graph.ground
        asked = sorted(key[2] for key in ground._pipelines)
        software = engine.info.software
        prepared = engine._offscreen
        target = prepared[2] if prepared else None
        ps.register_point_cloud("p", np.zeros((1, 3)))
        ps.screenshot_to_buffer(transparent_bg=False)
        print("GROUND", asked == sorted([frame.DIRECT_FORMAT, frame.HDR_FORMAT]),
              len(ground._pipelines))
        print("PREPARED", software, prepared is not None and prepared[:2] == (1280, 720),
              engine._offscreen[2] is target)
    """)
    assert out.returncode == 0, out.stderr
    assert "GROUND True 2" in out.stdout, out.stdout
    software = "PREPARED True" in out.stdout
    assert ("PREPARED True True True" if software else "PREPARED False False False") in \
        out.stdout, out.stdout
