"""Benchmark scenes: the data (fixed seed) and what is timed in each."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

SEED = 0
WARMUP_FRAMES = 2
MIN_SAMPLES = 3
ICOSPHERE_SUBDIVISIONS = 7  # 327,680 faces
COLD_START_SUBDIVISIONS = 4  # 5,120 faces: cold start is about start-up, not mesh size


@dataclass
class Settings:
    """How many frames to time, and the most seconds one timed loop may take."""

    repeats: int = 10
    budget_s: float = 60.0


def random_points(n: int, seed: int = SEED) -> np.ndarray:
    """``n`` standard-normal points in 3D."""
    return np.random.default_rng(seed).normal(size=(n, 3))


def random_walk(n_edges: int, seed: int = SEED) -> tuple[np.ndarray, np.ndarray]:
    """A polyline of ``n_edges`` standard-normal steps: nodes (float64), edges (int64)."""
    steps = np.random.default_rng(seed).normal(size=(n_edges + 1, 3))
    ids = np.arange(n_edges, dtype=np.int64)
    return np.cumsum(steps, axis=0), np.stack([ids, ids + 1], axis=1)


def icosphere(subdivisions: int = ICOSPHERE_SUBDIVISIONS) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (float64) and faces (int64) of a trimesh icosphere."""
    import trimesh

    mesh = trimesh.creation.icosphere(subdivisions=subdivisions)
    return np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int64)


def timed(fn: Callable[[], object]) -> float:
    """Seconds one call of ``fn`` takes."""
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def sample(fn: Callable[[], object], settings: Settings) -> list[float]:
    """Time ``fn`` ``repeats`` times, stopping early (after MIN_SAMPLES) past the budget."""
    samples: list[float] = []
    start = time.perf_counter()
    for _ in range(settings.repeats):
        samples.append(timed(fn))
        if len(samples) >= MIN_SAMPLES and time.perf_counter() - start > settings.budget_s:
            break
    return samples


def frame_metrics(ps, settings: Settings) -> dict[str, list[float]]:
    """First frame, further warm-up frames, then the steady screenshot_to_buffer frames."""
    frame = lambda: ps.screenshot_to_buffer(transparent_bg=False)  # noqa: E731
    first = [timed(frame)]
    for _ in range(WARMUP_FRAMES - 1):
        timed(frame)
    return {"first_frame": first, "frame": sample(frame, settings)}


def run_points(ps, n: int, settings: Settings) -> dict[str, list[float]]:
    """Register ``n`` points, time frames, then time position updates plus a frame."""
    pts = random_points(n)
    moved = pts + 0.01 * random_points(n, seed=SEED + 1)
    t0 = time.perf_counter()
    cloud = ps.register_point_cloud("points", pts)
    metrics = {"register": [time.perf_counter() - t0]}
    metrics.update(frame_metrics(ps, settings))
    targets = [pts, moved]

    def update_and_frame():
        targets.reverse()  # alternate, so every update really changes the data
        cloud.update_point_positions(targets[0])
        ps.screenshot_to_buffer(transparent_bg=False)

    metrics["update_frame"] = sample(update_and_frame, settings)
    return metrics


def run_curves(ps, n_edges: int, settings: Settings) -> dict[str, list[float]]:
    """Register a random-walk curve network as tubes; time frames and node updates + a frame."""
    nodes, edges = random_walk(n_edges)
    moved = nodes + 0.1 * random_points(nodes.shape[0], seed=SEED + 1)
    t0 = time.perf_counter()
    curve = ps.register_curve_network("curves", nodes, edges)
    metrics = {"register": [time.perf_counter() - t0]}
    metrics.update(frame_metrics(ps, settings))
    targets = [nodes, moved]

    def update_and_frame():
        targets.reverse()
        curve.update_node_positions(targets[0])
        ps.screenshot_to_buffer(transparent_bg=False)

    metrics["update_frame"] = sample(update_and_frame, settings)
    return metrics


def run_vectors(ps, n: int, settings: Settings) -> dict[str, list[float]]:
    """``n`` points with an enabled standard vector each; time frames, then replacing the
    vectors (add_vector_quantity again under the same name) plus a frame."""
    pts = random_points(n)
    vecs = [random_points(n, seed=SEED + 2), random_points(n, seed=SEED + 3)]
    t0 = time.perf_counter()
    cloud = ps.register_point_cloud("points", pts)
    cloud.add_vector_quantity("v", vecs[0], enabled=True)
    metrics = {"register": [time.perf_counter() - t0]}
    metrics.update(frame_metrics(ps, settings))

    def update_and_frame():
        vecs.reverse()
        cloud.add_vector_quantity("v", vecs[0], enabled=True)
        ps.screenshot_to_buffer(transparent_bg=False)

    metrics["update_frame"] = sample(update_and_frame, settings)
    return metrics


def run_mesh(ps, settings: Settings) -> dict[str, list[float]]:
    """Register the icosphere with its z coordinate as an enabled vertex scalar; time frames."""
    verts, faces = icosphere()

    def register():
        mesh = ps.register_surface_mesh("icosphere", verts, faces)
        mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)

    metrics = {"register": [timed(register)]}
    metrics.update(frame_metrics(ps, settings))
    return metrics


MANY_COUNTS = (200, 1_000)
MANY_POINTS = 100


def run_many_structures(ps, settings: Settings) -> dict[str, list[float]]:
    """Per-structure overhead: 200, then 1,000 point clouds of 100 points each (cloud i is
    standard-normal points from seed i, shifted by i along x); register and time frames."""
    metrics: dict[str, list[float]] = {}
    have = 0
    for count in MANY_COUNTS:
        t0 = time.perf_counter()
        for i in range(have, count):
            pts = random_points(MANY_POINTS, seed=SEED + i)
            pts[:, 0] += i
            ps.register_point_cloud(f"cloud {i}", pts)
        metrics[f"register_{count}"] = [time.perf_counter() - t0]
        have = count
        frames = frame_metrics(ps, settings)
        metrics[f"first_frame_{count}"] = frames["first_frame"]
        metrics[f"frame_{count}"] = frames["frame"]
    return metrics


SCENARIOS: dict[str, Callable[..., dict[str, list[float]]]] = {
    "points_1e5": lambda ps, s: run_points(ps, 100_000, s),
    "points_1e6": lambda ps, s: run_points(ps, 1_000_000, s),
    "mesh_327k": run_mesh,
    "curves_1e4": lambda ps, s: run_curves(ps, 10_000, s),
    "curves_1e5": lambda ps, s: run_curves(ps, 100_000, s),
    "curves_1e6": lambda ps, s: run_curves(ps, 1_000_000, s),
    "vectors_1e5": lambda ps, s: run_vectors(ps, 100_000, s),
    "vectors_1e6": lambda ps, s: run_vectors(ps, 1_000_000, s),
    "many_structures": run_many_structures,
}
COLD_START = "cold_start"
ALL_SCENARIOS = (*SCENARIOS, COLD_START)
