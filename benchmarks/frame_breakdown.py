"""Where a frame's time goes, for 1e6 and 1e7 points: frame with readback, render only
(waiting for the queue, no readback), GPU time from timestamp queries, and
update_point_positions + render split into update, encode and wait, with a profile; the
update once more through the composite pass (a window's frame on a GPU).

    python benchmarks/frame_breakdown.py [--size 1920x1080] [--out DIR]

Writes frame_breakdown.json into --out (default: the current folder).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import pstats
import time
from pathlib import Path

import numpy as np
import report


def median_ms(fn, repeats: int = 10, warmup: int = 3) -> float:
    for _ in range(warmup):
        fn()
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return round(1e3 * float(np.median(samples)), 2)


def _update_and_render(cloud, targets: list, encode, wait):
    """A step that moves the cloud, renders and waits, recording the three durations."""
    parts: dict[str, list[float]] = {"update": [], "encode": [], "wait": []}

    def step() -> None:
        targets.reverse()
        t0 = time.perf_counter()
        cloud.update_point_positions(targets[0])
        t1 = time.perf_counter()
        encode()
        t2 = time.perf_counter()
        wait()
        t3 = time.perf_counter()
        for key, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2), strict=True):
            parts[key].append(dt)

    return step, parts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1920x1080")
    parser.add_argument("--counts", default="1e6,1e7")
    parser.add_argument("--out", type=Path, default=Path("."))
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))

    import wgpu

    import sciscope as ps
    from sciscope.core.scene import scene
    from sciscope.render.engine import OFFSCREEN_FORMAT, get_engine

    ps.init()
    ps.set_window_size(width, height)
    ps.set_ground_plane_mode("tile")
    engine = get_engine()
    graph, device = engine.frame_graph, engine.device
    timer = graph.gpu_timer
    timer.enabled = timer.available
    fence = device.create_buffer(size=16, usage=wgpu.BufferUsage.COPY_SRC)

    def encode(composite: bool = False) -> None:
        """The frame a screenshot draws (engine.render_to_array), without its readback: on
        an opaque background straight into the 8-bit target's sRGB view; ``composite``:
        through the HDR target and the composite pass, as a window on a GPU draws it."""
        engine._offscreen_target(width, height)
        view, direct = engine._offscreen_views
        graph.render(scene, view, OFFSCREEN_FORMAT, width, height, False,
                     direct_target=None if composite else direct)

    def wait() -> None:
        device.queue.read_buffer(fence, 0, 16)  # returns once the queue is idle

    results = {}
    for n in (int(float(c)) for c in args.counts.split(",")):
        ps.remove_all_structures()
        points = np.random.default_rng(0).normal(size=(n, 3))
        targets = [points, points + 0.01]
        cloud = ps.register_point_cloud("points", points)
        row = {
            "frame_readback_ms": median_ms(lambda: ps.screenshot_to_buffer(transparent_bg=False)),
            "render_wait_ms": median_ms(lambda: (encode(), wait())),
        }
        gpu = []
        for _ in range(10):
            encode()
            gpu.append(timer.read_ms())
        row["gpu_ms"] = [round(g, 3) for g in gpu if g is not None]
        update_render, parts = _update_and_render(cloud, targets, encode, wait)
        row["update_render_wait_ms"] = median_ms(update_render)
        row["update_parts_ms"] = {k: round(1e3 * float(np.median(v)), 2)
                                  for k, v in parts.items()}
        composite_step, _ = _update_and_render(cloud, targets, lambda: encode(True), wait)
        row["composite_update_render_wait_ms"] = median_ms(composite_step)
        profile = cProfile.Profile()
        profile.enable()
        for _ in range(5):
            update_render()
        profile.disable()
        text = io.StringIO()
        pstats.Stats(profile, stream=text).sort_stats("tottime").print_stats(8)
        row["update_profile"] = text.getvalue()[-2500:]
        results[f"points_{n:.0e}"] = row
        print(json.dumps({k: v for k, v in row.items() if k != "update_profile"}), flush=True)
    results["machine"] = report.machine_info()
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "frame_breakdown.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
