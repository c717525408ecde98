"""Ray marching of implicit surfaces (numpy only).

A user function maps an (N, 3) array of world points to N values; the surface is its zero
level set. All rays advance together: each step evaluates the function once on every ray
still marching, and rays that hit or miss leave the working set.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

ImplicitRenderMode = Literal["sphere_march", "fixed_step"]

# Central differences: +-h along each axis (second-order accurate).
_OFFSETS = np.concatenate([np.eye(3), -np.eye(3)])


@dataclass(frozen=True)
class MarchSettings:
    """Absolute (world unit) settings of one march."""

    miss_dist: float
    hit_dist: float
    step_factor: float
    step_size: float
    n_max_steps: int
    normal_sample_eps: float


def evaluate(arg: str, func: Callable, points: np.ndarray, channels: int = 1) -> np.ndarray:
    """Call ``func`` on (N, 3) points; check it gave N values (N x ``channels``), no NaN."""
    pts = np.ascontiguousarray(points, dtype=np.float64)
    pts.setflags(write=False)
    n = len(pts)
    result = func(pts)
    try:
        out = np.asarray(result, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"'{arg}' must return an array of numbers: {exc}") from None
    want = (n,) if channels == 1 else (n, channels)
    if out.shape != want and not (channels == 1 and out.shape == (n, 1)):
        expect = "(N,)" if channels == 1 else f"(N, {channels})"
        raise ValueError(f"'{arg}' must return an array of shape {expect} for N = {n} "
                         f"points, got shape {out.shape}")
    out = out.reshape(want)
    if np.isnan(out).any():
        raise ValueError(f"'{arg}' returned NaN for {int(np.isnan(out).sum())} of {n} points")
    return out


def march(func: Callable, origins: np.ndarray, dirs: np.ndarray, mode: str,
          settings: MarchSettings) -> np.ndarray:
    """Distance along each unit ray ``dirs`` from ``origins`` to the surface (inf: miss).

    'sphere_march' steps by |value| * step_factor (``func`` must bound the distance to the
    surface); 'fixed_step' by step_size. A ray hits where |value| < hit_dist or the value
    changes sign (the crossing is then placed by linear interpolation between the last two
    samples); it misses past miss_dist or after n_max_steps steps.
    """
    n = len(origins)
    depth = np.full(n, np.inf)
    active = np.arange(n)
    o, d = origins, dirs
    t = np.zeros(n)
    vals = evaluate("func", func, o)
    sign0 = np.signbit(vals)
    prev_t, prev_v = t, vals
    for step in range(settings.n_max_steps + 1):
        crossed = np.signbit(vals) != sign0
        hit = (np.abs(vals) < settings.hit_dist) | crossed
        if crossed.any():
            pv, cv = prev_v[crossed], vals[crossed]
            frac = np.clip(pv / (pv - cv), 0.0, 1.0)
            t = t.copy()
            t[crossed] = prev_t[crossed] + frac * (t[crossed] - prev_t[crossed])
        depth[active[hit]] = t[hit]
        if step == settings.n_max_steps:
            break
        if mode == "sphere_march":
            new_t = t + np.abs(vals) * settings.step_factor
        else:
            new_t = t + settings.step_size
        # Rays past miss_dist leave before the next evaluation (func never sees them).
        keep = ~hit & (new_t <= settings.miss_dist)
        if not keep.any():
            break
        active, o, d, sign0 = active[keep], o[keep], d[keep], sign0[keep]
        prev_t, prev_v, t = t[keep], vals[keep], new_t[keep]
        vals = evaluate("func", func, o + t[:, None] * d)
    return depth


def normals(func: Callable, points: np.ndarray, depth: np.ndarray,
            settings: MarchSettings) -> np.ndarray:
    """Unit gradients of ``func`` at hit points, by central differences with spacing
    normal_sample_eps * depth (so the spacing follows the pixel size); six samples per
    point, in one call of ``func``."""
    n = len(points)
    if n == 0:
        return np.zeros((0, 3))
    h = settings.normal_sample_eps * np.maximum(depth, settings.hit_dist)
    samples = points[None, :, :] + h[None, :, None] * _OFFSETS[:, None, :]
    vals = evaluate("func", func, samples.reshape(-1, 3)).reshape(6, n)
    grad = (vals[:3] - vals[3:]).T  # the common 1 / 2h does not change the direction
    norm = np.linalg.norm(grad, axis=1, keepdims=True)
    return np.divide(grad, norm, out=np.zeros_like(grad), where=norm > 0)
