"""A demo scene made from generated data: ``python -m sciscope demo``.

A smooth torus carrying a scalar field, a coil of points wound around its tube with a
rainbow color quantity, and a low-poly UV sphere (quads in the bands, triangles at the
poles) with its wireframe drawn, floating in the torus' hole.
"""

from __future__ import annotations

import os
import sys

import numpy as np

TORUS_MAJOR, TORUS_MINOR = 1.0, 0.36


def torus(n_major: int = 96, n_minor: int = 48, major: float = TORUS_MAJOR,
          minor: float = TORUS_MINOR) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A triangulated torus lying in the xz plane: (V, F, u, v) with angles per vertex."""
    u = np.linspace(0.0, 2 * np.pi, n_major, endpoint=False)  # around the ring
    v = np.linspace(0.0, 2 * np.pi, n_minor, endpoint=False)  # around the tube
    uu, vv = np.meshgrid(u, v, indexing="ij")
    ring = major + minor * np.cos(vv)
    verts = np.stack([ring * np.cos(uu), minor * np.sin(vv), ring * np.sin(uu)], axis=-1)
    i, j = np.meshgrid(np.arange(n_major), np.arange(n_minor), indexing="ij")
    a = i * n_minor + j
    b = ((i + 1) % n_major) * n_minor + j
    c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor
    d = i * n_minor + (j + 1) % n_minor
    # Wound so the normals point out of the tube.
    faces = np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3),
                            np.stack([a, d, c], -1).reshape(-1, 3)])
    return verts.reshape(-1, 3), faces, uu.reshape(-1), vv.reshape(-1)


def uv_sphere(n_lon: int = 16, n_lat: int = 10, radius: float = 0.42,
              center=(0.0, 0.0, 0.0)) -> tuple[np.ndarray, list[list[int]]]:
    """A UV sphere as a polygon mesh: triangle fans at the poles, quads in between."""
    center = np.asarray(center, dtype=np.float64)
    lat = np.linspace(0.0, np.pi, n_lat + 1)[1:-1]  # rings, without the poles
    lon = np.linspace(0.0, 2 * np.pi, n_lon, endpoint=False)
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    ring = np.stack([np.sin(la) * np.cos(lo), np.cos(la), np.sin(la) * np.sin(lo)], -1)
    verts = np.concatenate([[[0.0, 1.0, 0.0]], ring.reshape(-1, 3), [[0.0, -1.0, 0.0]]])
    verts = center + radius * verts
    top, bottom = 0, len(verts) - 1

    def idx(r: int, k: int) -> int:
        return 1 + r * n_lon + k % n_lon

    faces: list[list[int]] = []
    for k in range(n_lon):
        faces.append([top, idx(0, k + 1), idx(0, k)])
    for r in range(n_lat - 2):
        for k in range(n_lon):
            faces.append([idx(r, k), idx(r, k + 1), idx(r + 1, k + 1), idx(r + 1, k)])
    for k in range(n_lon):
        faces.append([bottom, idx(n_lat - 2, k), idx(n_lat - 2, k + 1)])
    return verts, faces


def coil(n: int = 2000, turns: int = 24, major: float = TORUS_MAJOR,
         radius: float = TORUS_MINOR + 0.14) -> tuple[np.ndarray, np.ndarray]:
    """Points on a toroidal spiral wound around the torus tube: (points, parameter in [0, 1))."""
    t = np.arange(n) / n
    u = 2 * np.pi * t
    v = 2 * np.pi * turns * t
    ring = major + radius * np.cos(v)
    pts = np.stack([ring * np.cos(u), radius * np.sin(v), ring * np.sin(u)], axis=-1)
    return pts, t


def hue_colors(t: np.ndarray, saturation: float = 0.75, value: float = 0.95) -> np.ndarray:
    """A smooth cyclic rainbow: HSV with hue ``t`` (in [0, 1)) -> RGB in [0, 1]."""
    h = (np.asarray(t, dtype=np.float64) % 1.0) * 6.0
    k = np.stack([(5.0 + h) % 6.0, (3.0 + h) % 6.0, (1.0 + h) % 6.0], axis=-1)
    return value - value * saturation * np.clip(np.minimum(k, 4.0 - k), 0.0, 1.0)


def build_demo_scene() -> None:
    """Register the demo structures in the current scene and frame them."""
    import sciscope as ps

    verts, faces, u, v = torus()
    mesh = ps.register_surface_mesh("torus", verts, faces, smooth_shade=True,
                                    color=(0.55, 0.6, 0.75))
    wave = np.sin(3.0 * u) * np.cos(v) + 0.35 * np.cos(2.0 * v)
    mesh.add_scalar_quantity("wave", wave, defined_on="vertices", enabled=True,
                             cmap="viridis", vminmax=(float(wave.min()), float(wave.max())))

    pts, t = coil()
    cloud = ps.register_point_cloud("coil", pts, radius=0.0035, color=(0.9, 0.4, 0.2))
    cloud.add_color_quantity("hue", hue_colors(t), enabled=True)

    sverts, sfaces = uv_sphere(center=(0.0, 0.16, 0.0))
    ps.register_surface_mesh("uv sphere", sverts, sfaces, color=(0.97, 0.55, 0.28),
                             edge_width=1.0, edge_color=(0.12, 0.08, 0.05))

    ps.look_at((1.6, 1.45, 2.6), (0.0, -0.16, 0.0))


def run_demo(output: str | os.PathLike = "sciscope-demo.png", headless: bool | None = None,
             width: int = 1280, height: int = 720) -> str | None:
    """Build the demo; open it in a window if a display exists, else write a PNG.

    Returns the absolute path of the PNG written, or None after the window closed.
    ``headless=True`` writes the PNG even when a display exists.
    """
    import sciscope as ps
    from sciscope.app import window

    ps.set_window_size(width, height)
    build_demo_scene()
    if headless is None:
        headless = not window.has_display()
    if not headless:
        try:
            window.show()
            return None
        except RuntimeError as exc:  # a display is set but no window opens there
            print(f"sciscope: {exc}\nsciscope: writing an image instead", file=sys.stderr)
    path = os.path.abspath(os.fspath(output))
    ps.screenshot(path, transparent_bg=False)
    print(path)
    return path
