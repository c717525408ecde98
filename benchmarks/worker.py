"""Run one scenario for one library in this (fresh) process; print one JSON line.

The line starts with ``RESULT_PREFIX`` so that it can be told apart from whatever the
libraries print themselves. Times are in seconds.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import traceback

# Some scenarios' data comes from OpenBLAS products (trimesh's icosphere normalizes its
# vertices with a matrix-vector product on every core), and OpenBLAS's threads then spin
# for ~0.1 s, taking a core from the registration and first frame timed right after. On
# the two-core machine that cost sciscope's 327k-face first frame ~20 ms (its
# registration takes 2 ms, polyscope's 40, which sits out most of the spin). Neither
# library runs BLAS on big arrays itself, so one BLAS thread leaves both as they are.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import libs  # noqa: E402
import numpy as np  # noqa: E402
import scenarios  # noqa: E402

RESULT_PREFIX = "BENCH_RESULT "


def parse_size(text: str) -> tuple[int, int]:
    """'1280x720' -> (1280, 720)."""
    width, height = text.lower().split("x")
    return int(width), int(height)


def cold_start(lib: str, size: tuple[int, int], data: str, png: str) -> dict:
    """Import, init, register one mesh with a scalar, write a PNG; time each phase."""
    phases = {}
    t0 = time.perf_counter()
    ps = libs.load(lib)
    phases["import"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    libs.init(lib, ps, *size)
    phases["init"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    with np.load(data) as arrays:
        verts, faces = arrays["verts"], arrays["faces"]
    mesh = ps.register_surface_mesh("mesh", verts, faces)
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    phases["register"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    ps.screenshot(png)
    phases["screenshot"] = time.perf_counter() - t0
    return {"metrics": {name: [secs] for name, secs in phases.items()}}


def scenario(lib: str, name: str, size: tuple[int, int], settings: scenarios.Settings) -> dict:
    """Start the library, then run the named scenario on it."""
    t0 = time.perf_counter()
    ps = libs.load(lib)
    t_import = time.perf_counter() - t0
    t0 = time.perf_counter()
    libs.init(lib, ps, *size)
    metrics = {"import": [t_import], "init": [time.perf_counter() - t0]}
    settings.gpu_time = libs.gpu_timer(lib)
    try:
        metrics.update(scenarios.SCENARIOS[name](ps, settings))
    except scenarios.FirstFrameTaken as taken:
        metrics.update(taken.before)
        metrics["first_frame"] = [taken.seconds]
    return {"metrics": metrics, "adapter": libs.adapter(lib), "versions": libs.versions(lib)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lib", required=True, choices=libs.LIBS)
    parser.add_argument("--scenario", required=True, choices=scenarios.ALL_SCENARIOS)
    parser.add_argument("--size", type=parse_size, default=(1280, 720), help="WxH")
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--budget", type=float, default=60.0,
                        help="seconds one timed loop may take before it stops early")
    parser.add_argument("--first-frame-only", action="store_true",
                        help="stop after the scenario's first frame")
    parser.add_argument("--data", help="cold start: .npz with 'verts' and 'faces'")
    parser.add_argument("--png", default="cold_start.png", help="cold start: PNG to write")
    args = parser.parse_args(argv)
    try:
        if args.scenario == scenarios.COLD_START:
            result = cold_start(args.lib, args.size, args.data, args.png)
        else:
            settings = scenarios.Settings(repeats=args.repeats, budget_s=args.budget,
                                          first_frame_only=args.first_frame_only)
            result = scenario(args.lib, args.scenario, args.size, settings)
    except Exception as exc:  # reported to the parent, which keeps going
        result = {"error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()}
    print(RESULT_PREFIX + json.dumps(result), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
