"""Pixel helpers for render tests: masks, projected sizes, image dumps on failure."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def alpha_mask(img: np.ndarray, threshold: int = 127) -> np.ndarray:
    return img[..., 3] > threshold


def mask_radius_px(mask: np.ndarray) -> float:
    """Radius of a disc from its pixel area."""
    return math.sqrt(mask.sum() / math.pi)


def row_half_width(mask: np.ndarray, row: int) -> float:
    return mask[row].sum() / 2.0


def perspective_radius_px(radius: float, distance: float, fov_deg: float, height: int) -> float:
    """Projected radius of a sphere centered on the view axis."""
    angle = math.asin(radius / distance)
    return math.tan(angle) / math.tan(math.radians(fov_deg) / 2) * height / 2


def ortho_radius_px(radius: float, length_scale: float, fov_deg: float, height: int) -> float:
    half_h = 2.0 * length_scale * math.tan(math.radians(fov_deg) / 2)
    return radius / half_h * height / 2


def save_on_failure(img: np.ndarray, folder: Path, name: str) -> Path:
    from PIL import Image

    path = Path(folder) / f"{name}.png"
    Image.fromarray(img).save(path)
    return path


def srgb_u8_of_linear(c) -> np.ndarray:
    c = np.clip(np.asarray(c, dtype=np.float64), 0, 1)
    s = np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)
    return np.round(s * 255)


def linear_of_srgb(c) -> np.ndarray:
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def world_to_pixel(world) -> tuple[float, float]:
    """(x, y) window pixel of a world point in the current camera (x right, y down)."""
    from sciscope.core.scene import scene
    from sciscope.core.slice_plane_widget import project

    cam = scene.camera
    x, y = project(scene, np.asarray(world, float), cam.width, cam.height)[0]
    return float(x), float(y)

