"""Summaries of the raw timings: the comparison table and the results JSON file."""

from __future__ import annotations

import json
import os
import platform
import re
import statistics
import time
from pathlib import Path

# Metrics shown in the table, in order; the JSON file keeps every metric a worker reported.
TABLE_METRICS = {
    "cold_start": ("wall", "import", "init", "register", "screenshot"),
    "many_structures": ("register_200", "first_frame_cold", "first_frame_200", "frame_200",
                        "gpu_frame_200", "register_1000", "first_frame_1000", "frame_1000",
                        "gpu_frame_1000"),
    "default": ("register", "first_frame_cold", "first_frame", "first_picture", "frame",
                "orbit_frame", "gpu_frame", "update_frame"),
}


def median_ms(samples: list[float]) -> float:
    return 1000.0 * statistics.median(samples)


def summarize(result: dict) -> dict:
    """A worker's result with each metric as {'median_ms', 'samples_ms'}."""
    out = {k: v for k, v in result.items() if k != "metrics"}
    out["metrics"] = {
        name: {"median_ms": median_ms(s), "samples_ms": [1000.0 * x for x in s]}
        for name, s in result.get("metrics", {}).items()
        if s
    }
    return out


def table_rows(results: dict, libs: tuple[str, str]) -> list[list[str]]:
    """One row per (scenario, metric): both medians and their ratio (libs[0] / libs[1])."""
    rows = []
    for name, by_lib in results.items():
        for metric in TABLE_METRICS.get(name, TABLE_METRICS["default"]):
            cells = [_cell(by_lib.get(lib), metric) for lib in libs]
            if all(c is None for c in cells):
                continue
            values = [c if isinstance(c, float) else None for c in cells]
            ratio = f"{values[0] / values[1]:.2f}" if None not in values and values[1] else "-"
            rows.append([name, metric, *(_fmt(c) for c in cells), ratio])
    return rows


def _cell(result: dict | None, metric: str) -> float | str | None:
    if result is None:
        return None
    if result.get("error"):
        return "error"
    entry = result["metrics"].get(metric)
    return entry["median_ms"] if entry else None


def _fmt(cell: float | str | None) -> str:
    if cell is None:
        return "-"
    return cell if isinstance(cell, str) else f"{cell:.1f}"


def format_table(rows: list[list[str]], libs: tuple[str, str]) -> str:
    """A plain-text table with aligned columns."""
    header = ["scenario", "metric", f"{libs[0]} (ms)", f"{libs[1]} (ms)",
              f"ratio ({libs[0]}/{libs[1]})"]
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = [" | ".join(cell.ljust(w) if i < 2 else cell.rjust(w)
                        for i, (cell, w) in enumerate(zip(row, widths, strict=True)))
             for row in [header, *rows]]
    lines.insert(1, "-+-".join("-" * w for w in widths))
    return "\n".join(lines)


def machine_info() -> dict:
    """The machine, without its hostname."""
    return {
        "platform": platform.platform(),
        "machine": platform.machine(),
        "python": platform.python_version(),
        "cpu_count": os.cpu_count(),
        "cpu_model": _cpu_model(),
        "cast_3e6_ms": cast_probe_ms(),
    }


def cast_probe_ms() -> float:
    """One core casting 3e6 float64 values to float32 (median of 15, ms): the memory speed
    the upload paths see. Machines of one kind differ by up to 3x here, and their update
    timings with it."""
    import numpy as np

    src, out = np.random.default_rng(0).random(3_000_000), np.empty(3_000_000, np.float32)
    samples = []
    for _ in range(15):
        t0 = time.perf_counter()
        np.copyto(out, src, casting="unsafe")
        samples.append(time.perf_counter() - t0)
    return round(1000.0 * statistics.median(samples), 3)


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def machine_label(libraries: dict) -> str:
    """A file-name-safe label: sciscope's adapter name, else the CPU architecture."""
    device = libraries.get("sciscope", {}).get("adapter", {}).get("device", "")
    device = re.sub(r"\(.*?\)", "", device)
    slug = re.sub(r"[^a-z0-9]+", "-", device.lower()).strip("-")
    return slug or platform.machine() or "unknown"


def write_results(path: Path, payload: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(payload, indent=2) + "\n")
    return path
