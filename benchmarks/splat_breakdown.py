"""What a big point cloud's GPU time depends on: GPU time (timestamp queries, min of 8
frames) for 1e7 points at the default radius and at other radii, sizes and counts, and
rasterized instead of splatted; then the parts of an update of a tenth of the points
(medians).

    python benchmarks/splat_breakdown.py [--size 1920x1080] [--points 1e7]

Prints two JSON lines (milliseconds).
"""

from __future__ import annotations

import argparse
import json

import numpy as np
from frame_breakdown import median_ms  # this folder is on sys.path when run as a script


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1920x1080")
    parser.add_argument("--points", default="1e7")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    n = int(float(args.points))

    import wgpu

    import sciscope as ps
    from sciscope.core.scene import scene
    from sciscope.render import splat
    from sciscope.render.engine import OFFSCREEN_FORMAT, get_engine
    from sciscope.structures.point_cloud import as_positions

    ps.init()
    ps.set_window_size(width, height)
    ps.set_ground_plane_mode("tile")
    engine = get_engine()
    graph, device = engine.frame_graph, engine.device
    graph.gpu_timer.enabled = graph.gpu_timer.available
    fence = device.create_buffer(size=16, usage=wgpu.BufferUsage.COPY_SRC)
    size = [width, height]

    def encode() -> None:
        w, h = size
        target = engine._offscreen_target(w, h)
        graph.render(scene, target.create_view(), OFFSCREEN_FORMAT, w, h, False)

    def gpu_ms(frames: int = 8) -> float:
        for _ in range(3):
            encode()
        times = []
        for _ in range(frames):
            encode()
            times.append(graph.gpu_timer.read_ms())
        return round(min(t for t in times if t is not None), 3)

    points = np.random.default_rng(0).normal(size=(n, 3))
    cloud = ps.register_point_cloud("points", points)
    gpu = {"default": gpu_ms()}
    ps.set_ground_plane_mode("none")
    gpu["no ground"] = gpu_ms()
    ps.set_ground_plane_mode("tile")
    radius = cloud.get_radius()
    for factor in (0.5, 0.25, 2.0):
        cloud.set_radius(radius * factor, relative=False)
        gpu[f"radius x{factor}"] = gpu_ms()
    cloud.set_radius(radius, relative=False)
    size[:] = [width // 2, height // 2]
    ps.set_window_size(*size)
    gpu[f"{size[0]}x{size[1]}"] = gpu_ms()
    size[:] = [width, height]
    ps.set_window_size(width, height)
    for count in (n // 2, n // 5, n // 10, 10):
        ps.remove_all_structures()
        ps.register_point_cloud("points", points[:count])
        gpu[f"{count:.0e} points"] = gpu_ms()
    ps.remove_all_structures()
    ps.register_point_cloud("points", points)
    default_min = splat.SPLAT_MIN_ELEMENTS
    splat.SPLAT_MIN_ELEMENTS = 10**12
    gpu["rasterized"] = gpu_ms()
    splat.SPLAT_MIN_ELEMENTS = default_min
    print(json.dumps(gpu), flush=True)

    ps.remove_all_structures()
    small = points[: n // 10].copy()
    targets = [small, small + 0.01]
    cloud = ps.register_point_cloud("points", small)
    upload = device.create_buffer(size=12 * small.shape[0],
                                  usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.STORAGE)
    as_float32 = small.astype(np.float32)

    def update() -> None:
        targets.reverse()
        cloud.update_point_positions(targets[0])

    update_parts = {
        "as_positions": median_ms(lambda: as_positions("points", targets[0])),
        "write_buffer": median_ms(lambda: device.queue.write_buffer(upload, 0, as_float32)),
        "update_point_positions": median_ms(update),
        "update, encode, wait": median_ms(lambda: (update(), encode(),
                                                 device.queue.read_buffer(fence, 0, 16))),
        "gpu": gpu_ms(),
    }
    print(json.dumps(update_parts), flush=True)


if __name__ == "__main__":
    main()
