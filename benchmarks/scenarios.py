"""Benchmark scenes: the data (fixed seed) and what is timed in each."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

SEED = 0
WARMUP_FRAMES = 2
#: the warm-up also lasts this long at least: a steady frame is one after the work a
#: library finishes in the background (sciscope on a GPU finds a closed mesh's hidden side
#: on a worker thread, ~0.1-0.4 s, drawing the mesh whole meanwhile)
WARMUP_MIN_SECONDS = 1.0
MIN_SAMPLES = 3
ICOSPHERE_SUBDIVISIONS = 7  # 327,680 faces
BIG_ICOSPHERE_SUBDIVISIONS = 8  # 1,310,720 faces
GRID_MESH_SIDE = 1582  # nodes per side: 2 * 1581**2 = 4,999,122 faces
TET_GRID_CUBES = 36  # cubes per side, 6 tets each: 279,936 tets
VOLUME_GRID_NODES = 128  # 128**3 nodes
COLD_START_SUBDIVISIONS = 4  # 5,120 faces: cold start is about start-up, not mesh size


@dataclass
class Settings:
    """How many frames to time, and the most seconds one timed loop may take."""

    repeats: int = 10
    budget_s: float = 60.0
    #: the GPU time of the last frame in seconds, or None (set where the library has it)
    gpu_time: Callable[[], float | None] | None = None
    #: stop the scenario after its first frame (a process that only warms caches or times
    #: the first frame alone)
    first_frame_only: bool = False


class FirstFrameTaken(Exception):
    """Ends a ``first_frame_only`` scenario; carries the first frame's seconds and the
    samples timed before it (the registrations)."""

    def __init__(self, seconds: float, before: dict[str, list[float]] | None = None):
        super().__init__(seconds)
        self.seconds = seconds
        self.before = dict(before or {})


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


def sample(fn: Callable[[], object], settings: Settings,
           after: Callable[[], object] | None = None) -> list[float]:
    """Time ``fn`` ``repeats`` times, stopping early (after MIN_SAMPLES) past the budget;
    ``after`` runs after each call, outside the timing."""
    samples: list[float] = []
    start = time.perf_counter()
    for _ in range(settings.repeats):
        samples.append(timed(fn))
        if after is not None:
            after()
        if len(samples) >= MIN_SAMPLES and time.perf_counter() - start > settings.budget_s:
            break
    return samples


def frame_metrics(ps, settings: Settings,
                  before: dict[str, list[float]] | None = None) -> dict[str, list[float]]:
    """First frame, further warm-up frames, then the steady screenshot_to_buffer frames,
    and their GPU times as ``gpu_frame`` where the library measures them. ``before``: what
    the scenario timed so far, handed on when a ``first_frame_only`` run stops here."""
    frame = lambda: ps.screenshot_to_buffer(transparent_bg=False)  # noqa: E731
    first = [timed(frame)]
    if settings.first_frame_only:
        raise FirstFrameTaken(first[0], before)
    start = time.perf_counter()
    for _ in range(WARMUP_FRAMES - 1):
        timed(frame)
    while time.perf_counter() - start < WARMUP_MIN_SECONDS:
        frame()
    gpu: list[float] = []

    def read_gpu():
        secs = settings.gpu_time() if settings.gpu_time is not None else None
        if secs is not None:
            gpu.append(secs)

    metrics = {"first_frame": first, "frame": sample(frame, settings, read_gpu)}
    if gpu:
        metrics["gpu_frame"] = gpu
    return metrics


def run_points(ps, n: int, settings: Settings, render_mode: str = "sphere",
               transparency: float = 1.0) -> dict[str, list[float]]:
    """Register ``n`` points (drawn as ``render_mode``, at ``transparency``, in 'pretty'
    transparency below 1), time frames, then time position updates plus a frame."""
    pts = random_points(n)
    moved = pts + 0.01 * random_points(n, seed=SEED + 1)
    t0 = time.perf_counter()
    cloud = ps.register_point_cloud("points", pts)
    if render_mode != "sphere":
        cloud.set_point_render_mode(render_mode)
    if transparency != 1.0:
        ps.set_transparency_mode("pretty")
        cloud.set_transparency(transparency)
    metrics = {"register": [time.perf_counter() - t0]}
    metrics.update(frame_metrics(ps, settings, metrics))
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
    metrics.update(frame_metrics(ps, settings, metrics))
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
    metrics.update(frame_metrics(ps, settings, metrics))

    def update_and_frame():
        vecs.reverse()
        cloud.add_vector_quantity("v", vecs[0], enabled=True)
        ps.screenshot_to_buffer(transparent_bg=False)

    metrics["update_frame"] = sample(update_and_frame, settings)
    return metrics


def wavy_grid(side: int = GRID_MESH_SIDE) -> tuple[np.ndarray, np.ndarray]:
    """A ``side`` x ``side`` node height field on [-1, 1]^2, two triangles per cell."""
    t = np.linspace(-1.0, 1.0, side)
    x, y = np.meshgrid(t, t, indexing="xy")
    z = 0.1 * np.sin(6.0 * x) * np.cos(6.0 * y)
    verts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    ids = np.arange(side * side, dtype=np.int64).reshape(side, side)
    a, b = ids[:-1, :-1].ravel(), ids[:-1, 1:].ravel()
    c, d = ids[1:, :-1].ravel(), ids[1:, 1:].ravel()
    faces = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])
    return verts, faces


def tet_grid(cubes: int = TET_GRID_CUBES) -> tuple[np.ndarray, np.ndarray]:
    """The unit cube as ``cubes``^3 cubes of 6 tets each (Freudenthal split along the
    cube diagonal): vertices (float64), tets (int64)."""
    n = cubes + 1
    t = np.linspace(0.0, 1.0, n)
    gx, gy, gz = np.meshgrid(t, t, t, indexing="ij")
    verts = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)
    ids = np.arange(n**3, dtype=np.int64).reshape(n, n, n)
    corner = ids[:-1, :-1, :-1].ravel()
    step = np.array([n * n, n, 1], dtype=np.int64)  # +1 along x, y, z
    tets = []
    for order in ((0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 2, 1), (1, 0, 2), (2, 1, 0)):
        v1 = corner + step[order[0]]
        v2 = v1 + step[order[1]]
        tet = [corner, v1, v2, corner + step.sum()]
        if len(tets) >= 3:  # odd permutations: swap two corners for a positive volume
            tet[1], tet[2] = tet[2], tet[1]
        tets.append(np.stack(tet, axis=1))
    return verts, np.concatenate(tets)


def run_surface(ps, verts: np.ndarray, faces: np.ndarray, settings: Settings,
                transparency: float | None = None,
                variant: Callable[[object, object, np.ndarray], None] | None = None
                ) -> dict[str, list[float]]:
    """Register a mesh with its z coordinate as an enabled vertex scalar; time frames.

    ``transparency``: 'pretty' (depth-peeled) transparency with this mesh transparency;
    ``variant``: called with the library, the mesh and ``verts`` after the registration
    (timed with it), to show the mesh another way. The plain mesh (neither) also times
    vertex position updates plus a frame, from the last view of the swing."""
    held = []

    def register():
        mesh = ps.register_surface_mesh("mesh", verts, faces)
        held.append(mesh)
        mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
        if transparency is not None:
            ps.set_transparency_mode("pretty")
            mesh.set_transparency(transparency)
        if variant is not None:
            variant(ps, mesh, verts)

    metrics = {"register": [timed(register)]}
    metrics.update(frame_metrics(ps, settings, metrics))
    metrics["orbit_frame"] = sample(orbit(ps, verts), settings)
    if variant is None and transparency is None:
        targets = [verts, verts * 1.01]

        def update_and_frame():
            targets.reverse()
            held[0].update_vertex_positions(targets[0])
            ps.screenshot_to_buffer(transparent_bg=False)

        metrics["update_frame"] = sample(update_and_frame, settings)
    return metrics


def orbit(ps, verts: np.ndarray) -> Callable[[], object]:
    """A frame from the next view of a swing around the data's bounding box (10 degrees a
    frame, within 30 degrees of +z): what a user turning the view waits for, where the
    steady frames keep one view."""
    low, high = verts.min(0), verts.max(0)
    center, radius = (low + high) / 2, float(np.linalg.norm(high - low)) / 2
    angles = np.radians([-30, -20, -10, 0, 10, 20, 30, 20, 10, 0, -10, -20])
    step = iter(range(10**9))

    def frame():
        a = angles[next(step) % len(angles)]
        eye = center + radius * np.array([2.2 * np.sin(a), 0.8, 2.2 * np.cos(a)])
        ps.look_at(tuple(eye), tuple(center))
        ps.screenshot_to_buffer(transparent_bg=False)

    return frame


def sliced(ps, mesh, verts: np.ndarray) -> None:
    """A scene slice plane as each library adds it (through the origin, normal +x, drawn):
    the sphere cut in half."""
    ps.add_scene_slice_plane()


def wireframe(ps, mesh, verts: np.ndarray) -> None:
    mesh.set_edge_width(1.0)


def checker(ps, mesh, verts: np.ndarray) -> None:
    """The vertices' x and y as a parameterization, shown as a checker (it replaces the
    scalar)."""
    mesh.add_parameterization_quantity("xy", verts[:, :2], enabled=True)


def run_mesh(ps, settings: Settings) -> dict[str, list[float]]:
    """The subdivision-7 icosphere with an enabled vertex scalar ``z``."""
    return run_surface(ps, *icosphere(), settings)


def run_volume_mesh(ps, settings: Settings) -> dict[str, list[float]]:
    """The tet grid with an enabled vertex scalar (distance from the cube's center)."""
    verts, tets = tet_grid()
    values = np.linalg.norm(verts - 0.5, axis=1)

    def register():
        mesh = ps.register_volume_mesh("tets", verts, tets=tets)
        mesh.add_scalar_quantity("r", values, enabled=True)

    metrics = {"register": [timed(register)]}
    metrics.update(frame_metrics(ps, settings, metrics))
    return metrics


def run_volume_grid(ps, settings: Settings) -> dict[str, list[float]]:
    """A 128^3-node grid on [-1, 1]^3 with an enabled node scalar (distance from the center),
    shown as each library shows a grid scalar by default (polyscope: the grid cubes)."""
    n = VOLUME_GRID_NODES
    t = np.linspace(-1.0, 1.0, n)
    x, y, z = np.meshgrid(t, t, t, indexing="ij")
    values = np.sqrt(x * x + y * y + z * z)

    def register():
        grid = ps.register_volume_grid("grid", (n, n, n), (-1.0, -1.0, -1.0), (1.0, 1.0, 1.0))
        grid.add_scalar_quantity("r", values, defined_on="nodes", enabled=True)

    metrics = {"register": [timed(register)]}
    metrics.update(frame_metrics(ps, settings, metrics))
    return metrics


MANY_COUNTS = (200, 1_000)
MANY_POINTS = 100
#: the first count's registrations are timed this many times (the scene emptied between
#: rounds): one round of a few milliseconds is mostly the machine's noise and first calls
MANY_REGISTER_ROUNDS = 5


def run_many_structures(ps, settings: Settings) -> dict[str, list[float]]:
    """Per-structure overhead: 200, then 1,000 point clouds of 100 points each (cloud i is
    standard-normal points from seed i, shifted by i along x); register and time frames.

    The 200 registrations are timed in ``MANY_REGISTER_ROUNDS`` rounds from an empty scene
    (``remove_all_structures`` between them); the 800 more are one sample."""
    metrics: dict[str, list[float]] = {}
    have = 0
    for count in MANY_COUNTS:
        clouds = []  # made before the clock starts: the generator costs more than a register
        for i in range(have, count):
            pts = random_points(MANY_POINTS, seed=SEED + i)
            pts[:, 0] += i
            clouds.append((f"cloud {i}", pts))

        def register(clouds=clouds):
            for name, pts in clouds:
                ps.register_point_cloud(name, pts)

        rounds = MANY_REGISTER_ROUNDS if have == 0 else 1
        samples = []
        for r in range(rounds):
            if r:
                ps.remove_all_structures()
            samples.append(timed(register))
        metrics[f"register_{count}"] = samples
        have = count
        for name, samples in frame_metrics(ps, settings, metrics).items():
            metrics[f"{name}_{count}"] = samples
    return metrics


SCENARIOS: dict[str, Callable[..., dict[str, list[float]]]] = {
    "points_1e5": lambda ps, s: run_points(ps, 100_000, s),
    "points_1e6": lambda ps, s: run_points(ps, 1_000_000, s),
    "points_1e7": lambda ps, s: run_points(ps, 10_000_000, s),
    "points_quads": lambda ps, s: run_points(ps, 100_000, s, render_mode="quad"),
    "points_pretty": lambda ps, s: run_points(ps, 100_000, s, transparency=0.5),
    "mesh_327k": run_mesh,
    "mesh_1.3m": lambda ps, s: run_surface(ps, *icosphere(BIG_ICOSPHERE_SUBDIVISIONS), s),
    "mesh_5m": lambda ps, s: run_surface(ps, *wavy_grid(), s),
    "mesh_pretty": lambda ps, s: run_surface(ps, *icosphere(), s, transparency=0.5),
    "mesh_sliced": lambda ps, s: run_surface(ps, *icosphere(), s, variant=sliced),
    "mesh_wireframe": lambda ps, s: run_surface(ps, *icosphere(), s, variant=wireframe),
    "mesh_checker": lambda ps, s: run_surface(ps, *icosphere(), s, variant=checker),
    "volume_mesh_280k": run_volume_mesh,
    "volume_grid_128": run_volume_grid,
    "curves_1e4": lambda ps, s: run_curves(ps, 10_000, s),
    "curves_1e5": lambda ps, s: run_curves(ps, 100_000, s),
    "curves_1e6": lambda ps, s: run_curves(ps, 1_000_000, s),
    "vectors_1e5": lambda ps, s: run_vectors(ps, 100_000, s),
    "vectors_1e6": lambda ps, s: run_vectors(ps, 1_000_000, s),
    "many_structures": run_many_structures,
}
COLD_START = "cold_start"
ALL_SCENARIOS = (*SCENARIOS, COLD_START)
