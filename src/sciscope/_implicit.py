"""Implicit surfaces ray-marched on the CPU into render images (polyscope's implicit helpers).

``func`` takes an (N, 3) float64 array of world points (read-only) and returns N values whose
zero level set is the surface (negative inside). It is called in batches: once per march
step on every ray still marching, then once with six samples per hit for the normals. The
result is a render image quantity (depth + world normals, plus colors or scalars), computed
once for the camera at call time: call again after the view changed.

Rendering options (polyscope's keywords; ``*_relative`` values are fractions of the length
scale, the default):

- ``subsample_factor`` (1): from the current view, the image is the window size divided by it.
- ``dim`` (width, height): the image size; needed with ``camera_view`` or
  ``camera_parameters``; from the current view it replaces the window-derived size.
- ``camera_parameters``: march from this camera instead of the current view (the image is
  still drawn over the current view, like every render image).
- ``miss_dist`` (20, relative): a ray farther than this from its start is a miss.
- ``hit_dist`` (1e-4, relative): a ray hits where |func| is below this (or func changes sign).
- ``step_factor`` (0.99): 'sphere_march' steps by |func| times this.
- ``step_size`` (0.01, relative): 'fixed_step' steps by this.
- ``n_max_steps`` (1024): a ray still marching after this many steps is a miss.
- ``normal_sample_eps`` (1e-3): finite-difference spacing for normals, times the hit depth.

The other keywords are those of the matching ``add_*_render_image_quantity`` (``enabled``,
``material``, ``transparency``, ``cmap``, ``vminmax``, ...).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ._camera_views import get_camera_view
from .core import implicit
from .core.camera import ortho_half_height
from .core.camera_parameters import CameraParameters
from .core.scene import scene
from .core.validation import (
    check_bool,
    check_color,
    check_enum,
    check_int,
    check_name,
    check_no_extra_kwargs,
    check_number,
)
from .quantities.image import floating_images
from .quantities.render_image import (
    ColorRenderImageQuantity,
    DepthRenderImageQuantity,
    ScalarRenderImageQuantity,
    make_render_image,
)
from .structures.camera_view import CameraView

# (value, relative) defaults of polyscope's ImplicitRenderOpts
_SCALED = {"miss_dist": 20.0, "hit_dist": 1e-4, "step_size": 1e-2}

# (make_render_image takes is_premultiplied and the scalar's *_relative flags itself)
_QUANTITY_KWARGS = {
    "depth": DepthRenderImageQuantity._KWARG_SETTERS,
    "color": ColorRenderImageQuantity._KWARG_SETTERS + ("is_premultiplied",),
    "raw_color": ColorRenderImageQuantity._KWARG_SETTERS + ("is_premultiplied",),
    "scalar": ScalarRenderImageQuantity._KWARG_SETTERS
    + ("datatype", "isoline_period_relative", "isoline_width_relative"),
}


def _check_func(arg: str, func: Any) -> Callable:
    if not callable(func):
        raise TypeError(f"'{arg}' must be a callable taking an (N, 3) array of points, "
                        f"got {type(func).__name__}")
    return func


def _settings(opts: dict) -> implicit.MarchSettings:
    """Pop the march options from ``opts`` and make them absolute."""
    ls = scene.length_scale
    scaled = {}
    for key, default in _SCALED.items():
        val = opts.pop(key, None)
        rel = opts.pop(f"{key}_relative", None)
        if rel is not None and not isinstance(rel, (bool, np.bool_)):
            # polyscope's docs also give ``step_size_relative=0.05``: the value itself,
            # relative to the length scale, in place of ``step_size``
            if val is not None:
                raise ValueError(f"pass '{key}' or a number as '{key}_relative', not both")
            val, rel = check_number(f"{key}_relative", rel, low=0.0, low_open=True), True
        val = default if val is None else check_number(key, val, low=0.0, low_open=True)
        rel = True if rel is None else check_bool(f"{key}_relative", rel)
        scaled[key] = val * ls if rel else val
    step_factor = opts.pop("step_factor", None)
    eps = opts.pop("normal_sample_eps", None)
    n_max = opts.pop("n_max_steps", None)
    return implicit.MarchSettings(
        miss_dist=scaled["miss_dist"],
        hit_dist=scaled["hit_dist"],
        step_size=scaled["step_size"],
        step_factor=0.99 if step_factor is None else check_number(
            "step_factor", step_factor, low=0.0, low_open=True),
        normal_sample_eps=1e-3 if eps is None else check_number(
            "normal_sample_eps", eps, low=0.0, low_open=True),
        n_max_steps=1024 if n_max is None else check_int("n_max_steps", n_max, low=1),
    )


def _check_dim(dim: Any) -> tuple[int, int] | None:
    if dim is None:
        return None
    if not isinstance(dim, (tuple, list, np.ndarray)) or len(dim) != 2:
        raise ValueError(f"'dim' must be (width, height), got {dim!r}")
    return (check_int("dim[0]", dim[0], low=1, high=16384),
            check_int("dim[1]", dim[1], low=1, high=16384))


def _host(camera_view: Any):
    if camera_view is None:
        return floating_images
    if isinstance(camera_view, str):
        return get_camera_view(camera_view)
    if not isinstance(camera_view, CameraView):
        raise TypeError("'camera_view' must be a CameraView (or its name), got "
                        f"{type(camera_view).__name__}")
    return camera_view


def _rays(host, opts: dict) -> tuple[np.ndarray, np.ndarray, tuple[int, int]]:
    """(H*W, 3) ray origins and unit directions, row 0 at the top, and (H, W)."""
    params = opts.pop("camera_parameters", None)
    dim = _check_dim(opts.pop("dim", None))
    sub = opts.pop("subsample_factor", None)
    sub = 1 if sub is None else check_int("subsample_factor", sub, low=1)
    if params is not None and not isinstance(params, CameraParameters):
        raise TypeError("'camera_parameters' must be a CameraParameters, got "
                        f"{type(params).__name__}")
    if params is None and host is not floating_images:
        params = host.get_camera_parameters()
    if params is not None:
        if dim is None:
            raise ValueError("'dim' (width, height) is required when rendering from "
                             "'camera_parameters' or a 'camera_view'")
        shape = (dim[1], dim[0])
        dirs = params.generate_camera_rays((dim[0], dim[1])).reshape(-1, 3)
        return np.broadcast_to(params.get_position(), dirs.shape), dirs, shape
    scene.prepare_camera()
    cam = scene.camera
    shape = (dim[1], dim[0]) if dim is not None else \
        (max(1, cam.height // sub), max(1, cam.width // sub))
    h, w = shape
    # Pixel centers of the image in NDC: the renderer maps the image over the whole window.
    ys = 1.0 - 2.0 * (np.arange(h) + 0.5) / h
    xs = 2.0 * (np.arange(w) + 0.5) / w - 1.0
    nx, ny = np.meshgrid(xs, ys)
    rot = cam.view[:3, :3]
    right, up, back = rot[0], rot[1], rot[2]
    if cam.projection_mode == "orthographic":
        half_h = ortho_half_height(cam.fov_deg, scene.length_scale)
        offs = (nx * half_h * cam.aspect)[..., None] * right + (ny * half_h)[..., None] * up
        origins = (cam.position + offs).reshape(-1, 3)
        dirs = np.broadcast_to(-back, origins.shape)
        return origins, dirs, shape
    tan_half = math.tan(math.radians(cam.fov_deg) / 2.0)
    d = ((nx * tan_half * cam.aspect)[..., None] * right
         + (ny * tan_half)[..., None] * up - back).reshape(-1, 3)
    dirs = d / np.linalg.norm(d, axis=1, keepdims=True)
    return np.broadcast_to(cam.position, dirs.shape), dirs, shape


def _render(kind: str, where: str, name: str, func: Any, extra: Any, mode: Any,
            camera_view: Any, opts: dict):
    """Validate, march, evaluate ``extra`` (colors or scalars) at the hits, and register."""
    check_name("name", name)
    _check_func("func", func)
    extra_arg = "func_scalar" if kind == "scalar" else "func_color"
    if kind != "depth":
        _check_func(extra_arg, extra)
    mode = check_enum("mode", mode, implicit.ImplicitRenderMode)
    host = _host(camera_view)
    opts = dict(opts)
    settings = _settings(opts)
    origins, dirs, shape = _rays(host, opts)
    # Unknown keywords fail before the (slow) march.
    allowed = ("enabled",) + _QUANTITY_KWARGS[kind]
    check_no_extra_kwargs(where, {k: v for k, v in opts.items()
                                  if k not in allowed and v is not None})

    depth = implicit.march(func, origins, dirs, mode, settings)
    hit = np.isfinite(depth)
    points = origins[hit] + depth[hit, None] * dirs[hit]
    normals = np.zeros((len(depth), 3))
    normals[hit] = implicit.normals(func, points, depth[hit], settings)
    depth_img = depth.reshape(shape)
    normal_img = normals.reshape(shape + (3,))
    if kind == "depth":
        return make_render_image(host, "depth", name, depth_img, normal_img, None, where, opts)
    if kind == "scalar":
        # Misses draw nothing; they take the hits' least value, which leaves the range as
        # it is without the NaN that would warn of invalid data.
        values = np.zeros(len(depth))
        if points.size:
            values[hit] = implicit.evaluate(extra_arg, extra, points)
            values[~hit] = values[hit].min()
        return make_render_image(host, "scalar", name, depth_img, normal_img,
                                 values.reshape(shape), where, opts)
    colors = np.zeros((len(depth), 3))
    if points.size:
        c = implicit.evaluate(extra_arg, extra, points, channels=3)
        if c.min() < 0.0 or c.max() > 1.0:
            raise ValueError(f"'{extra_arg}' must return colors in [0, 1], got values in "
                             f"[{c.min():.4g}, {c.max():.4g}]")
        colors[hit] = c
    return make_render_image(host, kind, name, depth_img,
                             None if kind == "raw_color" else normal_img,
                             colors.reshape(shape + (3,)), where, opts)


def render_implicit_surface(name: str, func: Callable, mode: str, camera_view: Any = None,
                            color: Any = None, **options: Any):
    """Ray-march the zero level set of ``func`` into a depth render image, shaded in ``color``.

    ``mode`` is 'sphere_march' (``func`` a signed distance, or a bound on it) or
    'fixed_step' (any implicit function). Without ``camera_view`` the image is taken from
    the current view and added as a floating quantity; with one (a CameraView or its name)
    it is taken from that camera at ``dim`` and added to it. Unlike polyscope, orthographic
    views work too. See the module docstring for the options; returns the quantity.
    """
    if color is not None:
        options["color"] = check_color("color", color)
    return _render("depth", "render_implicit_surface", name, func, None, mode, camera_view,
                   options)


def render_implicit_surface_color(name: str, func: Callable, func_color: Callable, mode: str,
                                  camera_view: Any = None, **options: Any):
    """As :func:`render_implicit_surface`, colored by ``func_color`` ((N, 3) points -> (N, 3)
    colors in [0, 1], evaluated at the hits) and lit by the material."""
    return _render("color", "render_implicit_surface_color", name, func, func_color, mode,
                   camera_view, options)


def render_implicit_surface_scalar(name: str, func: Callable, func_scalar: Callable,
                                   mode: str, camera_view: Any = None, **options: Any):
    """As :func:`render_implicit_surface`, with ``func_scalar`` ((N, 3) points -> N values,
    evaluated at the hits) shown through a colormap (``cmap``, ``vminmax``, ``datatype``)."""
    return _render("scalar", "render_implicit_surface_scalar", name, func, func_scalar, mode,
                   camera_view, options)


def render_implicit_surface_raw_color(name: str, func: Callable, func_color: Callable,
                                      mode: str, camera_view: Any = None, **options: Any):
    """As :func:`render_implicit_surface_color`, but the colors are shown as given (no
    lighting, no normals)."""
    return _render("raw_color", "render_implicit_surface_raw_color", name, func, func_color,
                   mode, camera_view, options)
