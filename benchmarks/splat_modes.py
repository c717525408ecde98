"""The splat's modes side by side, in one process: packed 64-bit hits (one pass) or keys
and ids (two passes), each with a thread per element or with workgroups that splat their
elements' pixels together, each with and without the two-phase depth pass and its tile
test (render/splat.py). For each mode: the GPU time (timestamp queries, min of 8 frames),
the frame without readback (median of 12) and how many pixels differ from the first
mode's picture (at all).

    python benchmarks/splat_modes.py [--size 1920x1080] [--count 1e7] [--kind points]
                                     [--modes "one pass+tiles,one pass"]

--kind: points (standard-normal cloud), curves (a random-walk line of --count edges) or
vectors (a cloud with a vector each). Prints one JSON line (milliseconds).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

#: mode -> (packed hits, workgroups together, two phases with the tile test)
MODES = {f"{passes}{workgroups}{tiles}": (passes == "one pass", bool(workgroups), bool(tiles))
         for passes in ("one pass", "two passes") for workgroups in ("", "+workgroups")
         for tiles in ("+tiles", "")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1920x1080")
    parser.add_argument("--count", default="1e7")
    parser.add_argument("--kind", default="points", choices=("points", "curves", "vectors"))
    parser.add_argument("--modes", default=",".join(MODES),
                        help="comma-separated modes, e.g. 'one pass+tiles,one pass'")
    args = parser.parse_args()
    names = [m.strip() for m in args.modes.split(",") if m.strip()]
    unknown = sorted(set(names) - set(MODES))
    if unknown:
        parser.error(f"unknown modes {unknown}; known: {list(MODES)}")

    width, height = (int(v) for v in args.size.split("x"))
    n = int(float(args.count))

    import wgpu

    import sciscope as ps
    from sciscope.core.scene import scene
    from sciscope.render import splat
    from sciscope.render.engine import OFFSCREEN_FORMAT, get_engine

    ps.init()
    ps.set_window_size(width, height)
    engine = get_engine()
    graph, device = engine.frame_graph, engine.device
    graph.gpu_timer.enabled = graph.gpu_timer.available
    fence = device.create_buffer(size=16, usage=wgpu.BufferUsage.COPY_SRC)
    rng = np.random.default_rng(0)
    if args.kind == "curves":
        ps.register_curve_network("curves", np.cumsum(rng.normal(size=(n + 1, 3)) * 0.01, 0),
                                  "line")
    else:
        cloud = ps.register_point_cloud("points", rng.normal(size=(n, 3)))
        if args.kind == "vectors":
            cloud.add_vector_quantity("v", rng.normal(size=(n, 3)), enabled=True)

    def frame() -> None:
        target = engine._offscreen_target(width, height)
        graph.render(scene, target.create_view(), OFFSCREEN_FORMAT, width, height, False)

    results, pictures = {}, {}
    for mode in names:
        packed, together, tiles = MODES[mode]
        if packed and not splat.PACKED_FEATURES <= device.features:
            continue
        splat.PACK_HITS, splat.SPLAT_TOGETHER, splat.TILE_TEST = packed, together, tiles
        for _ in range(3):
            frame()
        gpu = []
        for _ in range(8):
            frame()
            gpu.append(graph.gpu_timer.read_ms())
        walls = []
        for _ in range(12):
            t0 = time.perf_counter()
            frame()
            device.queue.read_buffer(fence, 0, 16)
            walls.append(1e3 * (time.perf_counter() - t0))
        gpu = [g for g in gpu if g is not None]
        results[mode] = {"gpu": round(min(gpu), 3) if gpu else None,
                         "frame": round(float(np.median(walls)), 3)}
        pictures[mode] = ps.screenshot_to_buffer().astype(int)
    first = next(iter(pictures.values()))
    for mode, picture in pictures.items():
        results[mode]["pixels differing"] = int((np.abs(picture - first).max(-1) > 0).sum())
    print(json.dumps({"kind": args.kind, "count": n, "size": args.size, **results}), flush=True)


if __name__ == "__main__":
    main()
