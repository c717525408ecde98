"""Compare sciscope with polyscope: every scenario, each library in a fresh process.

Run ``python benchmarks/run.py`` (``make bench``); ``--help`` lists the options.
"""

from __future__ import annotations

import argparse
import compileall
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

import libs
import numpy as np
import report
import scenarios
from worker import RESULT_PREFIX, parse_size

HERE = Path(__file__).resolve().parent
WORKER = HERE / "worker.py"
#: environment that keeps the drivers from reading or writing their shader caches (NVIDIA's
#: GL and Vulkan drivers; Mesa's llvmpipe and lavapipe)
NO_SHADER_CACHE = {"__GL_SHADER_DISK_CACHE": "0", "MESA_SHADER_CACHE_DISABLE": "true"}


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1280x720", help="window size WxH (default 1280x720)")
    parser.add_argument("--repeats", type=int, help="timed frames per metric (default 10)")
    parser.add_argument("--cold-repeats", type=int, help="cold-start processes (default 3)")
    parser.add_argument("--budget", type=float, default=60.0,
                        help="seconds one timed loop may take before it stops early (min 3 frames)")
    parser.add_argument("--quick", action="store_true",
                        help="3 frames per metric and 1 cold start: a smoke run")
    parser.add_argument("--scenarios", default=",".join(scenarios.ALL_SCENARIOS),
                        help=f"comma-separated subset of {','.join(scenarios.ALL_SCENARIOS)}")
    parser.add_argument("--no-cold-first-frames", dest="cold_first_frames",
                        action="store_false",
                        help="skip the first frames timed with the shader caches off")
    parser.add_argument("--first-frame-repeats", type=int,
                        help="processes whose first frame (caches filled) is timed, the "
                             "scenario's own included (default 3)")
    parser.add_argument("--timeout", type=float, default=600.0,
                        help="seconds before a worker process is given up on")
    parser.add_argument("--results-dir", type=Path, default=HERE / "results")
    parser.add_argument("--machine", help="label for the results file (default: the adapter)")
    args = parser.parse_args(argv)
    parse_size(args.size)  # fail early on a malformed size
    args.scenarios = [s.strip() for s in args.scenarios.split(",") if s.strip()]
    unknown = sorted(set(args.scenarios) - set(scenarios.ALL_SCENARIOS))
    if unknown:
        parser.error(f"unknown scenarios {unknown}; choose from {scenarios.ALL_SCENARIOS}")
    if args.repeats is None:
        args.repeats = 3 if args.quick else 10
    if args.cold_repeats is None:
        args.cold_repeats = 1 if args.quick else 3
    if args.first_frame_repeats is None:
        args.first_frame_repeats = 1 if args.quick else 3
    if args.first_frame_repeats < 1:
        parser.error("--first-frame-repeats must be 1 or more")
    return args


def run_worker(worker_args: list[str], cwd: str, timeout: float,
               env: dict[str, str] | None = None) -> tuple[dict, float]:
    """Run worker.py in a new process (``env`` added to this one's environment); its
    result (or an 'error') and the wall time."""
    cmd = [sys.executable, str(WORKER), *worker_args]
    full_env = {**os.environ, **env} if env else None
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                              env=full_env)
    except subprocess.TimeoutExpired:
        return {"error": f"timed out after {timeout:.0f} s"}, time.perf_counter() - t0
    wall = time.perf_counter() - t0
    for line in reversed(proc.stdout.splitlines()):
        if line.startswith(RESULT_PREFIX):
            return json.loads(line[len(RESULT_PREFIX):]), wall
    tail = (proc.stderr.strip().splitlines() or ["no output"])[-1]
    return {"error": f"worker exited with code {proc.returncode}: {tail}"}, wall


def run_scenario(name: str, lib: str, args, cwd: str) -> dict:
    """The scenario's timed process, after two first-frame-only ones: one with the shader
    caches off (its first frame is ``first_frame_cold``), then one that fills the caches,
    so that ``first_frame`` does not depend on which scenarios ran before. More
    first-frame-only processes follow, so that ``first_frame`` has
    ``--first-frame-repeats`` samples (one process's first frame is one sample); their
    registrations join the timed process's."""
    worker_args = ["--lib", lib, "--scenario", name, "--size", args.size,
                   "--repeats", str(args.repeats), "--budget", str(args.budget)]
    cold = None
    if args.cold_first_frames:
        cold, _ = run_worker([*worker_args, "--first-frame-only"], cwd, args.timeout,
                             NO_SHADER_CACHE)
    run_worker([*worker_args, "--first-frame-only"], cwd, args.timeout)
    result, wall = run_worker(worker_args, cwd, args.timeout)
    result["process_wall_s"] = wall
    firsts = result.get("metrics", {}).get("first_frame")
    for _ in range(args.first_frame_repeats - 1 if firsts is not None else 0):
        more, _ = run_worker([*worker_args, "--first-frame-only"], cwd, args.timeout)
        if not more.get("error"):
            for name, samples in more["metrics"].items():
                if name == "first_frame" or name.startswith("register"):
                    result["metrics"].setdefault(name, []).extend(samples)
    _add_first_pictures(result.get("metrics", {}))
    if cold is not None and not result.get("error"):
        if cold.get("error"):
            result["first_frame_cold_error"] = cold["error"]
        else:
            result["metrics"]["first_frame_cold"] = cold["metrics"]["first_frame"]
    return result


def _add_first_pictures(metrics: dict) -> None:
    """``first_picture``: each process's registration plus its first frame, the wait
    for the first picture (the libraries split the uploads differently between the two:
    polyscope's registration makes the GPU buffers, sciscope's first frame does)."""
    registers, firsts = metrics.get("register"), metrics.get("first_frame")
    if registers and firsts and len(registers) == len(firsts):
        metrics["first_picture"] = [r + f for r, f in zip(registers, firsts, strict=True)]


def run_cold_start(lib_names, args, cwd: str) -> dict[str, dict]:
    """Time whole processes (after one untimed run each to warm the OS file cache)."""
    verts, faces = scenarios.icosphere(scenarios.COLD_START_SUBDIVISIONS)
    data = str(Path(cwd) / "cold_start_mesh.npz")
    np.savez(data, verts=verts, faces=faces)
    runs: dict[str, list[tuple[dict, float]]] = {lib: [] for lib in lib_names}
    for i in range(args.cold_repeats + 1):
        for lib in lib_names:  # interleaved, so drift in machine load hits both alike
            png = str(Path(cwd) / f"cold_{lib}_{i}.png")
            worker_args = ["--lib", lib, "--scenario", scenarios.COLD_START, "--size", args.size,
                           "--data", data, "--png", png]
            result, wall = run_worker(worker_args, cwd, args.timeout)
            if not result.get("error") and not Path(png).is_file():
                result = {"error": f"screenshot wrote no file at {png}"}
            if i > 0 or result.get("error"):
                runs[lib].append((result, wall))
    return {lib: merge_cold_runs(r) for lib, r in runs.items()}


def merge_cold_runs(runs: list[tuple[dict, float]]) -> dict:
    """One result per library: every run's wall time and phases as samples."""
    errors = [r["error"] for r, _ in runs if r.get("error")]
    if errors:
        return {"error": errors[0]}
    metrics: dict[str, list[float]] = {"wall": [wall for _, wall in runs]}
    for result, _ in runs:
        for name, samples in result["metrics"].items():
            metrics.setdefault(name, []).extend(samples)
    return {"metrics": metrics}


def prime_machine(lib_names, args, cwd: str) -> None:
    """One untimed first frame per library, with the shader caches off, before anything
    is timed: a fresh machine reads its drivers' libraries (the shader compilers among
    them) from disk on their first use, which would fall on whichever scenario comes
    first (a 1e5-point first frame on an H100 host: ~105 ms, ~270 ms as the first)."""
    for lib in lib_names:
        run_worker(["--lib", lib, "--scenario", "points_1e5", "--size", args.size,
                    "--repeats", "1", "--first-frame-only"], cwd, args.timeout,
                   NO_SHADER_CACHE)


def compile_sources() -> None:
    """Byte-compile every importable library, as a wheel install does: an editable
    sciscope or a PYTHONDONTWRITEBYTECODE environment would otherwise recompile its
    sources in every worker process, and cold starts would time the compiler."""
    for lib in libs.LIBS:
        spec = importlib.util.find_spec(lib)
        if spec is not None and spec.submodule_search_locations:
            for folder in spec.submodule_search_locations:
                compileall.compile_dir(folder, quiet=1)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    compile_sources()
    lib_names = libs.LIBS
    results: dict[str, dict[str, dict]] = {}
    libraries: dict[str, dict] = {}
    started = datetime.now()
    with tempfile.TemporaryDirectory(prefix="sciscope-bench-") as cwd:
        prime_machine(lib_names, args, cwd)
        for name in args.scenarios:
            print(f"[bench] {name} ...", file=sys.stderr, flush=True)
            if name == scenarios.COLD_START:
                by_lib = run_cold_start(lib_names, args, cwd)
            else:
                by_lib = {lib: run_scenario(name, lib, args, cwd) for lib in lib_names}
            for lib, result in by_lib.items():
                if result.get("error"):
                    print(f"[bench]   {lib}: {result['error']}", file=sys.stderr)
                if "adapter" in result:
                    libraries.setdefault(lib, {"adapter": result.pop("adapter"),
                                               "versions": result.pop("versions", {})})
                result.pop("versions", None)
                result.pop("adapter", None)
            results[name] = {lib: report.summarize(r) for lib, r in by_lib.items()}

    table = report.format_table(report.table_rows(results, lib_names), lib_names)
    print(f"\nwindow {args.size}, median of {args.repeats} frames after "
          f"{scenarios.WARMUP_FRAMES} warm-up frames (and {scenarios.WARMUP_MIN_SECONDS:g} s at "
          f"least); ratio > 1: sciscope faster")
    for lib, info in libraries.items():
        adapter = info["adapter"]
        print(f"{lib} {info['versions'].get(lib)}: {adapter['device']} ({adapter['backend_type']})")
    print(table)
    for name, by_lib in results.items():
        for lib, result in by_lib.items():
            if result.get("error"):
                print(f"error: {name} / {lib}: {result['error']}")

    machine = report.machine_info()
    print(f"machine: {machine['cpu_count']} x {machine['cpu_model']}, one core casts 3e6 "
          f"float64 values in {machine['cast_3e6_ms']} ms")
    payload = {
        "created": started.isoformat(timespec="seconds"),
        "config": {"size": args.size, "repeats": args.repeats, "cold_repeats": args.cold_repeats,
                   "first_frame_repeats": args.first_frame_repeats,
                   "budget_s": args.budget, "warmup_frames": scenarios.WARMUP_FRAMES,
                   "warmup_min_s": scenarios.WARMUP_MIN_SECONDS,
                   "seed": scenarios.SEED, "scenarios": args.scenarios},
        "machine": machine,
        "libraries": libraries,
        "results": results,
    }
    label = args.machine or report.machine_label(libraries)
    path = args.results_dir / f"{label}-{started:%Y%m%d-%H%M%S}.json"
    print(f"\nraw timings: {report.write_results(path, payload)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
