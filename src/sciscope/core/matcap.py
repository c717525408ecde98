"""Built-in matcaps, rendered from a small analytic lighting model.

Each material is four linear-color images ``(R, G, B, K)``: how a pure red, green, blue
and black surface look. Terms that do not depend on the surface color (highlights,
reflections, tints) are added equally to all four, so they pass through the blend as is.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

MATCAP_NAMES = ("clay", "wax", "candy", "flat", "mud", "ceramic", "jade", "normal")

_MIN_SIZE = 8
_MAX_SIZE = 2048


@dataclass(frozen=True)
class _Light:
    direction: tuple[float, float, float]  # toward the light, view space (+z to the viewer)
    color: tuple[float, float, float]  # linear irradiance
    wrap: float = 0.0  # 0 = Lambert; larger values let light creep past the terminator
    specular: float = 1.0  # weight of this light's highlight


@dataclass(frozen=True)
class _Look:
    lights: tuple[_Light, ...]  # the first is the key: tint, scatter and softbox follow it
    sky: tuple[float, float, float]  # ambient arriving from above
    ground: tuple[float, float, float]  # ambient arriving from below
    softness: float = 1.0  # exponent on the wrapped diffuse term (< 1 flattens it)
    spec: float = 0.0  # peak highlight strength
    shininess: float = 16.0  # Blinn-Phong exponent
    f0: float = 0.04  # reflectance facing the viewer
    reflect: float = 0.0  # strength of the mirrored studio environment
    env_sky: tuple[float, float, float] = (1.0, 1.0, 1.0)
    env_ground: tuple[float, float, float] = (0.15, 0.15, 0.15)
    rim: float = 0.0  # soft back-light glow on the silhouette, tinted by the surface
    rim_power: float = 3.0
    tint: tuple[float, float, float] = (0.0, 0.0, 0.0)  # color-independent glow in shadow
    tint_power: float = 2.0
    scatter: tuple[float, float, float] = (0.0, 0.0, 0.0)  # glow at the terminator, tinted
    softbox: float = 0.0  # mirrored image of the key light, a crisp round window
    softbox_size: float = 0.12  # its angular radius, in radians


_KEY = (-0.55, 0.6, 0.58)  # upper left, in front
_FILL = (0.75, -0.15, 0.65)  # right, slightly low
_BACK = (0.25, 0.55, -0.8)  # behind, above: lights the rim

_LOOKS = {
    "clay": _Look(
        lights=(
            _Light(_KEY, (0.86, 0.85, 0.83), wrap=0.2, specular=1.0),
            _Light(_FILL, (0.18, 0.19, 0.21), wrap=0.5, specular=0.0),
            _Light(_BACK, (0.10, 0.10, 0.10), wrap=0.4, specular=0.0),
        ),
        sky=(0.19, 0.19, 0.20),
        ground=(0.05, 0.05, 0.05),
        softness=1.0,
        spec=0.05,
        shininess=6.0,
    ),
    "wax": _Look(
        lights=(
            _Light(_KEY, (0.72, 0.68, 0.62), wrap=0.9, specular=1.0),
            _Light(_FILL, (0.16, 0.17, 0.20), wrap=0.9, specular=0.3),
            _Light(_BACK, (0.30, 0.26, 0.22), wrap=0.9, specular=0.0),
        ),
        sky=(0.20, 0.20, 0.21),
        ground=(0.12, 0.11, 0.10),
        softness=1.6,
        spec=0.32,
        shininess=12.0,
        rim=0.10,
        rim_power=2.0,
        scatter=(0.16, 0.07, 0.03),
    ),
    "candy": _Look(
        lights=(
            _Light(_KEY, (0.95, 0.93, 0.90), wrap=0.1, specular=1.0),
            _Light(_FILL, (0.16, 0.16, 0.18), wrap=0.2, specular=0.35),
            _Light(_BACK, (0.10, 0.10, 0.10), wrap=0.3, specular=0.0),
        ),
        sky=(0.07, 0.07, 0.08),
        ground=(0.02, 0.02, 0.02),
        softness=1.3,
        spec=0.9,
        shininess=140.0,
        f0=0.05,
        reflect=0.4,
        softbox=0.5,
        softbox_size=0.07,
    ),
    "mud": _Look(
        lights=(
            _Light(_KEY, (0.22, 0.21, 0.19), wrap=0.6, specular=1.0),
            _Light(_FILL, (0.07, 0.07, 0.07), wrap=0.6, specular=0.0),
        ),
        sky=(0.16, 0.16, 0.15),
        ground=(0.11, 0.10, 0.10),
        softness=0.8,
        spec=0.015,
        shininess=3.0,
    ),
    "ceramic": _Look(
        lights=(
            _Light(_KEY, (0.75, 0.74, 0.72), wrap=0.2, specular=1.0),
            _Light(_FILL, (0.18, 0.18, 0.20), wrap=0.3, specular=0.4),
            _Light(_BACK, (0.08, 0.08, 0.08), wrap=0.3, specular=0.0),
        ),
        sky=(0.18, 0.18, 0.19),
        ground=(0.07, 0.07, 0.07),
        softness=1.1,
        spec=0.5,
        shininess=90.0,
        f0=0.06,
        reflect=1.0,
        softbox=0.6,
        softbox_size=0.2,
        env_sky=(1.0, 1.0, 1.0),
        env_ground=(0.10, 0.10, 0.10),
    ),
    "jade": _Look(
        lights=(
            _Light(_KEY, (0.62, 0.63, 0.60), wrap=0.8, specular=1.0),
            _Light(_FILL, (0.14, 0.16, 0.15), wrap=0.8, specular=0.3),
            _Light(_BACK, (0.30, 0.34, 0.30), wrap=1.0, specular=0.0),
        ),
        sky=(0.14, 0.16, 0.15),
        ground=(0.06, 0.07, 0.06),
        softness=1.3,
        spec=0.35,
        shininess=40.0,
        f0=0.04,
        reflect=0.3,
        env_sky=(0.85, 0.95, 0.9),
        tint=(0.02, 0.10, 0.06),
        tint_power=1.5,
    ),
}


def render_matcap(name: str, size: int = 256) -> np.ndarray:
    """Render built-in matcap ``name`` as float32 ``(4, size, size, 3)`` linear R, G, B, K."""
    if not isinstance(name, str) or name not in MATCAP_NAMES:
        raise ValueError(f"'name' must be one of {list(MATCAP_NAMES)}, got {name!r}")
    if isinstance(size, bool) or not isinstance(size, numbers.Integral):
        raise TypeError(f"'size' must be an int, got {type(size).__name__}")
    size = int(size)
    if not _MIN_SIZE <= size <= _MAX_SIZE:
        raise ValueError(f"'size' must be in [{_MIN_SIZE}, {_MAX_SIZE}], got {size}")

    if name == "flat":
        out = np.zeros((4, size, size, 3), dtype=np.float32)
        for c in range(3):
            out[c, ..., c] = 1.0
        return out

    n = _normals(size)
    if name == "normal":
        img = srgb_to_linear(np.clip(n * 0.5 + 0.5, 0.0, 1.0))
        return np.broadcast_to(img, (4, size, size, 3)).astype(np.float32)

    diffuse, shared = _shade(_LOOKS[name], n)
    out = np.empty((4, size, size, 3), dtype=np.float32)
    out[:] = shared
    for c in range(3):
        out[c, ..., c] += diffuse[..., c]
    np.clip(out, 0.0, 1.0, out=out)
    return out


def _normals(size: int) -> np.ndarray:
    """View-space unit normals of the matcap sphere, clamped to the rim outside the disk."""
    t = (np.arange(size, dtype=np.float64) + 0.5) / size * 2.0 - 1.0
    x = np.broadcast_to(t[None, :], (size, size))
    y = np.broadcast_to(-t[:, None], (size, size))
    r2 = x * x + y * y
    r = np.sqrt(r2)
    scale = np.where(r2 > 1.0, 1.0 / np.maximum(r, 1e-12), 1.0)
    x = x * scale
    y = y * scale
    z = np.sqrt(np.clip(1.0 - x * x - y * y, 0.0, 1.0))
    return np.stack([x, y, z], axis=-1)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _shade(look: _Look, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (irradiance tinted by the surface, color-independent light), both (H, W, 3)."""
    nz = n[..., 2]
    up = n[..., 1:2] * 0.5 + 0.5
    irr = np.asarray(look.ground) * (1.0 - up) + np.asarray(look.sky) * up

    spec = np.zeros(n.shape[:-1])
    key_shadow = None
    view = np.array([0.0, 0.0, 1.0])
    for light in look.lights:
        ldir = _unit(light.direction)
        ndl = n @ ldir
        wrapped = np.clip((ndl + light.wrap) / (1.0 + light.wrap), 0.0, 1.0)
        irr = irr + np.asarray(light.color) * (wrapped**look.softness)[..., None]
        if key_shadow is None:
            key_shadow = 1.0 - wrapped
        if look.spec > 0.0 and light.specular > 0.0:
            half = _unit(ldir + view)
            ndh = np.clip(n @ half, 0.0, 1.0)
            facing = np.clip(ndl * 4.0, 0.0, 1.0)
            strength = look.spec * light.specular * float(np.mean(light.color))
            spec = spec + strength * facing * ndh**look.shininess

    # Schlick Fresnel: reflections grow toward grazing angles, at the expense of diffuse.
    grazing = (1.0 - np.clip(nz, 0.0, 1.0)) ** 5
    fresnel = look.f0 + (1.0 - look.f0) * grazing
    shared = spec[..., None] * np.ones(3)
    # Mirror direction of the view ray.
    refl_dir = 2.0 * nz[..., None] * n - view
    if look.reflect > 0.0:
        # The environment is a bright sky over a dark floor with a soft horizon. Bending the
        # mirror ray toward the normal blurs it a little, so the silhouette still reads
        # bright on top and dark below instead of reflecting one horizon color all round.
        glossy = refl_dir + 0.6 * n
        glossy_y = glossy[..., 1] / np.linalg.norm(glossy, axis=-1)
        sky = _smoothstep(-0.25, 0.35, glossy_y)[..., None]
        env = np.asarray(look.env_ground) * (1.0 - sky) + np.asarray(look.env_sky) * sky
        refl = look.reflect * fresnel
        shared = shared + refl[..., None] * env
        irr = irr * (1.0 - refl)[..., None]
    if look.softbox > 0.0:
        cos_key = refl_dir @ _unit(look.lights[0].direction)
        edge = np.cos(look.softbox_size)
        inner = np.cos(look.softbox_size * 0.3)
        shared = shared + look.softbox * _smoothstep(edge, inner, cos_key)[..., None]

    if look.rim > 0.0:
        irr = irr + look.rim * ((1.0 - np.clip(nz, 0.0, 1.0)) ** look.rim_power)[..., None]

    if any(look.scatter):
        irr = irr + np.asarray(look.scatter) * (key_shadow * (1.0 - key_shadow) * 4.0)[..., None]

    if any(look.tint):
        shade = key_shadow**look.tint_power
        shared = shared + np.asarray(look.tint) * shade[..., None]

    return irr, shared


def _smoothstep(a: float, b: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def srgb_to_linear(c) -> np.ndarray:
    """The sRGB decoding curve, on numbers in [0, 1] (float arrays keep their precision)."""
    c = np.asarray(c)
    if c.dtype.kind != "f":
        c = c.astype(np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
