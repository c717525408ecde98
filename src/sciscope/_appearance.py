"""Scene appearance options: ground plane, background, tone mapping, SSAA, SSAO."""

from __future__ import annotations

from typing import Any

from .core.scene import scene
from .core.typing import GroundPlaneHeightMode
from .core.validation import as_array, check_bool, check_enum, check_int, check_number

GROUND_MODES = ("none", "tile", "tile_reflection", "shadow_only")


def set_ground_plane_mode(mode: str) -> None:
    """'tile' (default), 'tile_reflection', 'shadow_only' or 'none'."""
    if not isinstance(mode, str) or mode not in GROUND_MODES:
        raise ValueError(f"'mode' must be one of {list(GROUND_MODES)}, got {mode!r}")
    scene.options.set("ground_plane_mode", mode)


def get_ground_plane_mode() -> str:
    return scene.options.ground_plane_mode


def set_shadow_blur_iters(n: int) -> None:
    """Blur of the 'shadow_only' ground shadow (0: hard edges; at most 16)."""
    scene.options.set("shadow_blur_iters", check_int("n", n, low=0, high=16))


def get_shadow_blur_iters() -> int:
    return scene.options.shadow_blur_iters


def set_shadow_darkness(val: float) -> None:
    """Opacity of the 'shadow_only' ground shadow, in [0, 1]."""
    scene.options.set("shadow_darkness", check_number("val", val, low=0.0, high=1.0))


def get_shadow_darkness() -> float:
    return scene.options.shadow_darkness


def set_ground_plane_height_mode(mode: str) -> None:
    scene.options.set("ground_plane_height_mode",
                      check_enum("mode", mode, GroundPlaneHeightMode))


def set_ground_plane_height_factor(h: float, is_relative: bool = True) -> None:
    """Automatic mode: lower the ground by ``h`` (times the length scale if relative)."""
    value = check_number("h", h)
    relative = check_bool("is_relative", is_relative)
    scene.options.set("ground_plane_height_factor", value)
    scene.options.set("ground_plane_height_factor_relative", relative)
    scene.options.set("ground_plane_height_mode", "automatic")


def set_ground_plane_height(h: float) -> None:
    """Manual mode: the ground's coordinate along the up axis."""
    scene.options.set("ground_plane_height", check_number("h", h))
    scene.options.set("ground_plane_height_mode", "manual")


def get_ground_plane_height() -> float:
    return scene.ground_height()


def set_background_color(color: Any) -> None:
    """RGB (alpha 1) or RGBA in [0, 1]."""
    arr = as_array("color", color, ((3, 4),), float)
    if arr.min() < 0 or arr.max() > 1:
        raise ValueError(f"'color' components must lie in [0, 1], got {arr.tolist()}")
    rgba = tuple(float(c) for c in arr) + ((1.0,) if arr.shape[0] == 3 else ())
    scene.options.set("background_color", rgba)


def get_background_color() -> tuple[float, float, float, float]:
    return scene.options.background_color


def set_SSAA_factor(n: int) -> None:  # noqa: N802 (polyscope's name)
    """Render at n x n the pixels and average (1 to 4)."""
    scene.options.set("ssaa_factor", check_int("n", n, low=1, high=4))


def get_SSAA_factor() -> int:  # noqa: N802
    return scene.options.ssaa_factor


TRANSPARENCY_MODES = ("none", "simple", "pretty")


def set_transparency_mode(mode: str) -> None:
    """'none' (transparency ignored), 'simple' (sorted blending) or 'pretty' (depth peeling)."""
    if not isinstance(mode, str) or mode not in TRANSPARENCY_MODES:
        raise ValueError(f"'mode' must be one of {list(TRANSPARENCY_MODES)}, got {mode!r}")
    scene.options.set("transparency_mode", mode)


def get_transparency_mode() -> str:
    return scene.options.transparency_mode


def set_transparency_render_passes(n: int) -> None:
    """Depth-peeling layers drawn in 'pretty' mode (at least 1; default 8)."""
    scene.options.set("transparency_render_passes", check_int("n", n, low=1))


def get_transparency_render_passes() -> int:
    return scene.options.transparency_render_passes


def set_render_scene(b: bool) -> None:
    """Draw the 3D scene (True, default) or only the background and the UI (False)."""
    scene.options.set("render_scene", check_bool("b", b))


def get_render_scene() -> bool:
    """Whether the 3D scene is drawn (see :func:`set_render_scene`)."""
    return bool(scene.options.render_scene)


def set_exposure(e: float) -> None:
    scene.options.set("exposure", check_number("e", e, low=0.0, low_open=True))


def set_white_level(w: float) -> None:
    scene.options.set("white_level", check_number("w", w, low=0.0, low_open=True))


def get_exposure() -> float:
    return float(scene.options.exposure)


def get_white_level() -> float:
    return float(scene.options.white_level)


def set_gamma(g: float) -> None:
    """Display gamma (default 2.2: the sRGB curve alone; larger values brighten)."""
    scene.options.set("gamma", check_number("g", g, low=0.0, low_open=True))


def get_gamma() -> float:
    return float(scene.options.gamma)


def set_SSAO_enabled(enabled: bool) -> None:  # noqa: N802 (polyscope-style SSAA naming)
    """Screen-space ambient occlusion on every structure type (off by default)."""
    scene.options.set("ssao_enabled", check_bool("enabled", enabled))


def get_SSAO_enabled() -> bool:  # noqa: N802
    return bool(scene.options.ssao_enabled)


def set_SSAO_radius(radius: float) -> None:  # noqa: N802
    """Sampling radius of SSAO, relative to the length scale (default 0.05)."""
    scene.options.set("ssao_radius", check_number("radius", radius, low=0.0, low_open=True))


def get_SSAO_radius() -> float:  # noqa: N802
    return float(scene.options.ssao_radius)


def set_SSAO_strength(strength: float) -> None:  # noqa: N802
    """How strongly occlusion darkens (0: none; default 1)."""
    scene.options.set("ssao_strength", check_number("strength", strength, low=0.0))


def get_SSAO_strength() -> float:  # noqa: N802
    return float(scene.options.ssao_strength)


def set_SSAO_sample_count(n: int) -> None:  # noqa: N802
    """Occlusion samples per pixel, 1 to 64 (default 16)."""
    scene.options.set("ssao_sample_count", check_int("n", n, low=1, high=64))


def get_SSAO_sample_count() -> int:  # noqa: N802
    return int(scene.options.ssao_sample_count)
