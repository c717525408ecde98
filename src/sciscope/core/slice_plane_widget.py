"""The slice plane handle: its geometry, the hit test and the drag (numpy only, no wgpu).

A plane with ``draw_widget`` on shows a handle at its center: an arrow (shaft and a
sphere at the tip) along the normal and a ring in the plane, drawn as a curve network
by render/slice_plane_widget.py. In the window, a left press within a few pixels of the
handle's projection grabs it, and dragging moves the plane along its normal so that the
arrow's tip follows the pointer's motion projected on the arrow's screen direction.
"""

from __future__ import annotations

import numpy as np

from .scene import Scene
from .slice_plane import SlicePlane

#: handle sizes relative to the scene length scale (ring radius, arrow length, tube radius)
RING_RADIUS = 0.08
ARROW_LENGTH = 0.2
TUBE_RADIUS = 0.01
RING_SEGMENTS = 32
#: a press this close (pixels) to the projected handle grabs it
HIT_TOLERANCE_PX = 6.0


def _plane_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.array([0.0, 1.0, 0.0]) if abs(normal[1]) < 0.9 else np.array([0.0, 0.0, 1.0])
    u = np.cross(helper, normal)
    u /= np.linalg.norm(u)
    return u, np.cross(normal, u)


def widget_curves(plane: SlicePlane, length_scale: float) -> tuple[np.ndarray, np.ndarray]:
    """(N, 3) world nodes and (E, 2) edges of the handle: shaft first, then the ring."""
    c, n = plane.get_center(), plane.get_normal()
    u, v = _plane_axes(n)
    t = np.linspace(0.0, 2.0 * np.pi, RING_SEGMENTS, endpoint=False)
    r = RING_RADIUS * length_scale
    ring = c + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
    nodes = np.vstack([c, c + ARROW_LENGTH * length_scale * n, ring])
    ring_ids = 2 + np.arange(RING_SEGMENTS)
    edges = np.vstack([[0, 1], np.stack([ring_ids, np.roll(ring_ids, -1)], axis=1)])
    return nodes, edges


def project(scene: Scene, points: np.ndarray, width: float, height: float) -> np.ndarray:
    """(N, 2) window pixel coordinates (x right, y down) of world ``points``."""
    cam = scene.camera
    pts = np.asarray(points, np.float64).reshape(-1, 3)
    clip = np.c_[pts, np.ones(len(pts))] @ (cam.projection(scene.length_scale) @ cam.view).T
    ndc = clip[:, :2] / clip[:, 3:4]
    ndc[:, 0] *= cam.aspect / (width / max(height, 1e-9))  # the window's own aspect
    return np.c_[(ndc[:, 0] + 1.0) * 0.5 * width, (1.0 - ndc[:, 1]) * 0.5 * height]


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(
        np.einsum("ij,ij->i", ab, ab), 1e-12), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * ab - p, axis=1)


def hit_widget(scene: Scene, x: float, y: float, width: float, height: float,
               tolerance: float = HIT_TOLERANCE_PX) -> SlicePlane | None:
    """The plane whose drawn handle passes within ``tolerance`` pixels of (x, y), the
    nearest one, or None."""
    best, best_d = None, tolerance
    ls = scene.length_scale
    for plane in scene.slice_planes.active_planes():
        if not plane.get_draw_widget():
            continue
        nodes, edges = widget_curves(plane, ls)
        px = project(scene, nodes, width, height)
        tube_px = abs(project(scene, [nodes[0] + _plane_axes(plane.get_normal())[0]
                                      * TUBE_RADIUS * ls], width, height)[0]
                      - px[0]).max()
        d = _segment_distance(np.array([[x, y]] * len(edges)), px[edges[:, 0]],
                              px[edges[:, 1]]).min() - tube_px
        if d <= best_d:
            best, best_d = plane, d
    return best


def drag_widget(scene: Scene, plane: SlicePlane, x0: float, y0: float, x1: float, y1: float,
                width: float, height: float) -> None:
    """Move ``plane`` along its normal for a pointer drag from (x0, y0) to (x1, y1)."""
    c, n = plane.get_center(), plane.get_normal()
    length = ARROW_LENGTH * scene.length_scale
    a, b = project(scene, [c, c + length * n], width, height)
    s = b - a
    s2 = float(s @ s)
    if s2 < 1e-6:  # the normal points at the viewer: no screen direction to follow
        return
    t = float(np.array([x1 - x0, y1 - y0]) @ s) / s2
    plane.set_pose(c + t * length * n, n)


__all__ = ["drag_widget", "hit_widget", "project", "widget_curves"]
