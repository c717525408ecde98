"""Vector quantities: an arrow per element, shared by every structure and location.

:class:`VectorQuantity` holds 3D vectors in object space. :class:`TangentVectorQuantity`
and :class:`OneFormQuantity` turn their data into such vectors once, when they are given,
so one arrow drawer (``render/vectors.py``) draws all three.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.blas import longest_row_squared
from ..core.materials import check_material
from ..core.options import Options, Scaled, option
from ..core.typing import VectorType
from ..core.validation import (
    as_array,
    check_bool,
    check_color,
    check_enum,
    check_int,
    check_number,
)
from .base import Quantity

if TYPE_CHECKING:
    from ..structures.structure import Structure

#: polyscope's defaults: standard vectors are scaled so the longest is 2% of the length
#: scale; ambient vectors keep their length; radius 0.25% of the length scale.
STANDARD_LENGTH = 0.02
DEFAULT_RADIUS = 0.0025
MAX_SYMMETRY = 64


@dataclass(eq=False, repr=False)
class VectorOptions(Options):
    """Options of a vector quantity: length, radius, color."""

    enabled: bool = option(False, doc="drawn on the structure")
    length: Scaled = option(Scaled(STANDARD_LENGTH),
                            doc="length of the longest arrow (ignored by ambient vectors)")
    radius: Scaled = option(Scaled(DEFAULT_RADIUS), doc="arrow head radius")
    color: tuple[float, float, float] = option((0.1098, 0.3882, 0.8902), doc="arrow color")
    material: str = option("clay", tier="pipeline", doc="matcap material name")


def as_vectors(name: str, values: Any, count: int) -> np.ndarray:
    """(n, 3) or (n, 2) finite numbers -> (n, 3) float32 (2D vectors get z = 0)."""
    arr = as_array(name, values, (None, (2, 3)), np.float32, count=count)
    if arr.shape[1] == 2:
        arr = np.concatenate([arr, np.zeros((arr.shape[0], 1), np.float32)], axis=1)
    return arr


class VectorQuantity(Quantity):
    """A 3D vector per element, drawn as an arrow from the element's anchor position.

    ``vectortype='standard'`` scales every arrow so the longest is ``length`` (relative
    to the scene length scale by default); ``'ambient'`` draws vectors at their true
    length in object space (and ignores ``length``, as polyscope does).
    """

    kind = "vector"
    dominant = False
    draws_itself = True
    kept_defaults = ("color",)
    _KWARG_SETTERS = ("length", "radius", "color", "material")

    def __init__(self, structure: Structure, name: str, values: Any, defined_on: str,
                 count: int, vectortype: str = "standard"):
        vectortype = check_enum("vectortype", vectortype, VectorType)
        vectors = as_vectors("values", values, count)
        self._setup(structure, name, defined_on, vectortype, vectors[None])

    def _setup(self, structure: Structure, name: str, defined_on: str, vectortype: str,
               arrows: np.ndarray) -> None:
        """Attach the options and the (k, n, 3) arrows once every input is valid."""
        Quantity.__init__(self, structure, name, defined_on, VectorOptions())
        self.vectortype = vectortype
        if vectortype == "ambient":
            self.options.set("length", Scaled(1.0, relative=False), user=False)
        self._set_vectors(arrows)

    def _set_vectors(self, arrows: np.ndarray) -> None:
        """Store (k, n, 3) arrows: k symmetric copies of one arrow per element."""
        self.arrows = np.ascontiguousarray(arrows, dtype=np.float32)
        self.arrows.setflags(write=False)
        with np.errstate(over="ignore"):  # arrows beyond ~1e19: inf, as the sum would be
            self.max_length = float(np.sqrt(longest_row_squared(self.arrows.reshape(-1, 3))))
        self.data_version += 1

    @property
    def vectors(self) -> np.ndarray:
        """(n, 3) float32 object-space vector of each element (the first symmetric copy)."""
        return self.arrows[0]

    @property
    def n_copies(self) -> int:
        """Arrows drawn per element (the symmetry order of tangent fields, else 1)."""
        return int(self.arrows.shape[0])

    def length_factor(self, length_scale: float) -> float:
        """Multiplier from stored vectors to drawn arrows at this scene length scale."""
        if self.vectortype == "ambient":
            return 1.0
        if self.max_length <= 0.0:
            return 0.0
        return self.options.length.resolve(length_scale) / self.max_length

    def update_values(self, values: Any) -> None:
        """Replace the vectors (same element count)."""
        self._set_vectors(as_vectors("values", values, self.arrows.shape[1])[None])

    # --- options (polyscope names) ------------------------------------------------------
    def set_length(self, val: float, relative: bool = True) -> None:
        """Length of the longest arrow; relative to the scene length scale by default."""
        v = check_number("length", val, low=0.0)
        self.options.set("length", Scaled(v, check_bool("relative", relative)))

    def get_length(self) -> float:
        """The length of the longest arrow in world units."""
        from ..core.scene import scene

        return self.options.length.resolve(scene.length_scale)

    def set_radius(self, val: float, relative: bool = True) -> None:
        """Arrow radius; relative to the scene length scale by default."""
        v = check_number("radius", val, low=0.0)
        self.options.set("radius", Scaled(v, check_bool("relative", relative)))

    def get_radius(self) -> float:
        """The arrow radius in world units."""
        from ..core.scene import scene

        return self.options.radius.resolve(scene.length_scale)

    def set_color(self, color: Any) -> None:
        """Arrow color, RGB in [0, 1]."""
        self.options.set("color", check_color("color", color))

    def get_color(self) -> tuple[float, float, float]:
        """The arrow color."""
        return self.options.color

    def set_material(self, mat: str) -> None:
        """Matcap material of the arrows ('clay', 'flat', ...)."""
        self.options.set("material", check_material("mat", mat))

    def get_material(self) -> str:
        """The arrow material."""
        return self.options.material


def rotate_tangent(values: np.ndarray, angle: float) -> np.ndarray:
    """(n, 2) tangent coordinates rotated counter-clockwise by ``angle`` radians."""
    c, s = math.cos(angle), math.sin(angle)
    return np.stack([c * values[:, 0] - s * values[:, 1],
                     s * values[:, 0] + c * values[:, 1]], axis=1)


def symmetric_arrows(values: np.ndarray, basis_x: np.ndarray, basis_y: np.ndarray,
                     n_sym: int) -> np.ndarray:
    """(n_sym, n, 3) float32 arrows: ``values`` rotated by 2 pi i / n_sym, in 3D."""
    v = values.astype(np.float64)
    bx, by = basis_x.astype(np.float64), basis_y.astype(np.float64)
    out = np.empty((n_sym, v.shape[0], 3), np.float32)
    for i in range(n_sym):
        r = rotate_tangent(v, 2.0 * math.pi * i / n_sym)
        out[i] = r[:, :1] * bx + r[:, 1:] * by
    return out


class TangentVectorQuantity(VectorQuantity):
    """A 2D vector per element in a tangent basis, drawn as a 3D arrow in that plane.

    With ``n_sym > 1`` each element shows ``n_sym`` arrows, the given vector rotated by
    multiples of 2 pi / n_sym (line fields: 2, cross fields: 4), as polyscope 2 does.
    """

    kind = "tangent_vector"

    def __init__(self, structure: Structure, name: str, values: Any, basis_x: Any,
                 basis_y: Any, defined_on: str, count: int, n_sym: int = 1,
                 vectortype: str = "standard"):
        vectortype = check_enum("vectortype", vectortype, VectorType)
        self.n_sym = check_int("n_sym", n_sym, low=1, high=MAX_SYMMETRY)
        tangent = as_array("values", values, (None, 2), np.float32, count=count)
        bx = as_array("basisX", basis_x, (None, 3), np.float32, count=count)
        by = as_array("basisY", basis_y, (None, 3), np.float32, count=count)
        self.tangent_values = tangent
        self.basis_x, self.basis_y = bx, by
        for arr in (tangent, bx, by):
            arr.setflags(write=False)
        self._setup(structure, name, defined_on, vectortype,
                    symmetric_arrows(tangent, bx, by, self.n_sym))

    def update_values(self, values: Any) -> None:
        """Replace the tangent coordinates (same element count), keeping the basis."""
        tangent = as_array("values", values, (None, 2), np.float32,
                           count=self.tangent_values.shape[0])
        tangent.setflags(write=False)
        self.tangent_values = tangent
        self._set_vectors(symmetric_arrows(tangent, self.basis_x, self.basis_y, self.n_sym))


def as_orientations(orientations: Any, count: int) -> np.ndarray:
    """(E,) booleans (or 0/1 integers) -> (E,) bool."""
    if orientations is None or isinstance(orientations, (str, bytes, dict, set)):
        raise TypeError(f"'orientations' must be an array of booleans, got "
                        f"{type(orientations).__name__}")
    arr = np.asarray(orientations)
    if arr.ndim != 1 or arr.shape[0] != count:
        raise ValueError(f"'orientations' must have shape ({count},) (one per edge), "
                         f"got shape {arr.shape}")
    if arr.dtype.kind == "b":
        return arr.astype(bool)
    if arr.dtype.kind in "iu" and np.isin(arr, (0, 1)).all():
        return arr.astype(bool)
    raise TypeError(f"'orientations' must hold booleans, got dtype {arr.dtype}")


class OneFormQuantity(VectorQuantity):
    """A value per edge (an integrated 1-form), drawn as face vectors.

    ``orientations[e]`` is True when edge ``e`` points from its lower-indexed vertex to
    its higher-indexed one (``edges[e, 0] -> edges[e, 1]``), polyscope's convention. The
    face vectors come from ``structure.one_form_face_vectors`` (Whitney interpolation
    at face centroids).
    """

    kind = "one_form"

    def __init__(self, structure: Structure, name: str, values: Any, orientations: Any):
        n_edges = structure.element_count("edges")
        form = as_array("values", values, (None,), np.float64, count=n_edges)
        orient = as_orientations(orientations, n_edges)
        vectors = structure.one_form_face_vectors(form, orient)
        self._setup(structure, name, "faces", "standard", vectors[None])
        self.form_values = form.astype(np.float32)
        self.orientations = orient
        for arr in (self.form_values, self.orientations):
            arr.setflags(write=False)
