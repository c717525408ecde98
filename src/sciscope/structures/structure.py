"""The base class of every structure: options, quantities, transforms, bounding box."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np

from ..core.array_cache import derived
from ..core.bounds import EXTENT_SLOT, big_extent, world_extents
from ..core.materials import check_material
from ..core.options import Options, option
from ..core.palette import next_unique_color
from ..core.validation import as_array, check_bool, check_color, check_name, check_number
from ..quantities import ColorQuantity, Quantity, ScalarQuantity, VectorQuantity
from .image_methods import ImageQuantityMethods
from .quantity_methods import StyledQuantityMethods
from .slice_plane_methods import SlicePlaneMethods

#: the default transform, one read-only array for all (set_transform stores a new one)
_IDENTITY = np.eye(4)
_IDENTITY.setflags(write=False)


@dataclass(eq=False, repr=False)
class StructureOptions(Options):
    """Options every structure has."""

    enabled: bool = option(True, doc="drawn in the scene")
    transparency: float = option(1.0, tier="pipeline", doc="opacity in [0, 1]; 1 is opaque",
                                 range=(0.0, 1.0))
    material: str = option("clay", tier="pipeline", doc="matcap material name")
    transform: np.ndarray = field(
        default_factory=lambda: _IDENTITY,
        metadata={"tier": "uniform", "doc": "object to world"}
    )


_NOT_OPTIONS = ("transform", "position")


#: up to this many rows, extents are taken from a transposed float64 copy (twice as fast
#: for small arrays, where the per-column reductions are mostly call overhead)
_SMALL_EXTENT_ROWS = 16_384


def _extent_of(pos: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """(low, high) of (N, 3) positions and the largest distance from the box center."""
    if pos.shape[0] <= _SMALL_EXTENT_ROWS:
        cols = np.ascontiguousarray(pos.T, np.float64)
        low, high = cols.min(axis=1), cols.max(axis=1)
        offset = cols - (0.5 * (low + high))[:, None]
        return low, high, float(np.sqrt((offset * offset).sum(axis=0).max()))
    return big_extent(pos)


class Structure(StyledQuantityMethods, ImageQuantityMethods, SlicePlaneMethods):
    """Data and options of one registered object. Subclasses define ``LOCATIONS``."""

    type_name: ClassVar[str] = "Structure"
    #: default ``defined_on`` of ``add_*_quantity``
    default_location: ClassVar[str] = "vertices"
    _transform_gizmo = False  # set_transform_gizmo_enabled

    def __init__(self, name: str, options: StructureOptions):
        self.name = check_name("name", name)
        self.options = options
        self._quantities: dict[str, Quantity] = {}
        self.data_version = 0
        self.quantity_version = 0
        self._registry = None

    def get_name(self) -> str:
        """The name this structure is registered under."""
        return self.name

    # --- locations and data -----------------------------------------------------------
    #: names of the locations quantities can be defined on
    locations: ClassVar[tuple[str, ...]] = ()

    def element_count(self, location: str) -> int:
        """Number of elements at one of ``locations``."""
        raise NotImplementedError

    def element_positions(self, location: str) -> np.ndarray:
        """(n, 3) float32 object-space anchor of each element (where vectors start)."""
        raise ValueError(f"{self.type_name} has no element positions on {location!r}")

    def element_counts(self) -> dict[str, int]:
        """Element count per location name (``{'vertices': V, 'faces': F, ...}``)."""
        return {loc: self.element_count(loc) for loc in self.locations}

    def object_positions(self) -> np.ndarray:
        """(n, 3) float32 positions that define the bounding box, in object space."""
        raise NotImplementedError

    def _location_count(self, defined_on: str, where: str) -> int:
        if not isinstance(defined_on, str) or defined_on not in self.locations:
            raise ValueError(
                f"{where}: 'defined_on' must be one of {list(self.locations)}, "
                f"got {defined_on!r}"
            )
        return self.element_count(defined_on)

    # --- quantities -------------------------------------------------------------------
    @property
    def quantities(self) -> Mapping[str, Quantity]:
        """Read-only mapping name -> quantity."""
        return MappingProxyType(self._quantities)

    def _attach(self, quantity: Quantity, enabled: bool | None) -> Quantity:
        old = self._quantities.get(quantity.name)
        if old is not None and type(old) is type(quantity) and \
                old.defined_on == quantity.defined_on:  # 'enabled' follows the rule below
            quantity.options.adopt_user_settings(old.options, skip=("enabled",),
                                                 defaults=quantity.kept_defaults)
        was_enabled = old is not None and old.is_enabled()
        self._quantities[quantity.name] = quantity
        self.quantity_version += 1
        if enabled or (enabled is None and was_enabled):
            quantity.set_enabled(True)
        self._changed()
        return quantity

    def add_scalar_quantity(self, name: str, values: Any, defined_on: str | None = None,
                            datatype: str = "standard", **options: Any) -> ScalarQuantity:
        """Add (or replace) a scalar quantity; NaN values are drawn in the missing color.

        Keyword options follow polyscope: ``enabled``, ``cmap``, ``vminmax``,
        ``isolines_enabled``, ``isoline_width``, ``isoline_darkness``.
        """
        check_name("name", name)
        loc = defined_on or self.default_location
        count = self._location_count(loc, "add_scalar_quantity")
        q = ScalarQuantity(self, name, self._user_order(loc, values), loc, count, datatype)
        enabled = q._configure(dict(options), "add_scalar_quantity")
        return self._attach(q, enabled)

    def add_color_quantity(self, name: str, values: Any, defined_on: str | None = None,
                           **options: Any) -> ColorQuantity:
        """Add (or replace) an RGB/RGBA color quantity (floats in [0, 1] or uint8)."""
        check_name("name", name)
        loc = defined_on or self.default_location
        count = self._location_count(loc, "add_color_quantity")
        q = ColorQuantity(self, name, self._user_order(loc, values), loc, count)
        enabled = q._configure(dict(options), "add_color_quantity")
        return self._attach(q, enabled)

    #: where vector quantities may live; None: every location with element positions
    vector_locations: ClassVar[tuple[str, ...] | None] = None

    def _vector_location_count(self, defined_on: Any, where: str) -> int:
        allowed = self.locations if self.vector_locations is None else self.vector_locations
        if not isinstance(defined_on, str) or defined_on not in allowed:
            raise ValueError(f"{where}: 'defined_on' must be one of {list(allowed)}, "
                             f"got {defined_on!r}")
        if self.vector_locations is None:
            try:
                self.element_positions(defined_on)
            except ValueError:
                raise ValueError(f"{where}: 'defined_on' {defined_on!r} has no positions "
                                 "to draw arrows from") from None
        return self.element_count(defined_on)

    def add_vector_quantity(self, name: str, values: Any, defined_on: str | None = None,
                            vectortype: str = "standard", **options: Any) -> VectorQuantity:
        """Add (or replace) a vector quantity: one arrow per element.

        Parameters
        ----------
        name : str
            Quantity name; an existing quantity of that name is replaced.
        values : (n, 3) or (n, 2) float
            Object-space vectors (2D ones get z = 0), n = the element count of
            ``defined_on``.
        defined_on : str, optional
            Where the vectors live (the structure's default location if None).
        vectortype : {'standard', 'ambient'}
            'standard' scales the longest arrow to ``length``; 'ambient' keeps the
            true lengths.
        **options
            ``enabled``, ``length`` and ``radius`` (relative to the length scale),
            ``color``, ``material``.

        Raises
        ------
        ValueError, TypeError
            Wrong shape or count, non-finite values, an unknown ``vectortype``,
            ``defined_on`` or option; the structure is left unchanged.
        """
        check_name("name", name)
        loc = self.default_location if defined_on is None else defined_on
        count = self._vector_location_count(loc, "add_vector_quantity")
        q = VectorQuantity(self, name, self._user_order(loc, values), loc, count, vectortype)
        return self._add_vector(q, options, "add_vector_quantity")

    def _add_vector(self, q: VectorQuantity, options: dict, where: str) -> VectorQuantity:
        enabled = q._configure(dict(options), where)
        # Like polyscope, every vector quantity takes the next default color, but only
        # once its options are valid, so a rejected call leaves the sequence (one that
        # replaces a vector quantity then keeps that one's color: kept_defaults).
        q.options.set_passive("color", next_unique_color())
        return self._attach(q, enabled)

    #: default colors (palette picks and the colors derived from them) that a structure
    #: registered again under its name keeps
    _KEPT_DEFAULTS = ("color", "widget_color", "back_face_color", "interior_color")

    def _carry_over(self, old: Structure) -> None:
        """Registered again under ``old``'s name: keep its default colors and the options
        its user set, unless this registration passed them (polyscope keeps both)."""
        names = type(self.options).field_names()
        kept = tuple(n for n in self._KEPT_DEFAULTS if n in names)
        if self.options.is_user_set("color"):  # the derived colors follow the new one
            kept = ()
        # Options naming the old structure's quantities do not carry: the new one has none.
        quantities = tuple(n for n in names if n.endswith("_quantity"))
        self.options.adopt_user_settings(old.options, skip=quantities, defaults=kept)

    def get_quantity(self, name: str) -> Quantity:
        try:
            return self._quantities[name]
        except KeyError:
            raise ValueError(f"'{self.name}' has no quantity named {name!r}") from None

    def has_quantity(self, name: str) -> bool:
        return name in self._quantities

    def get_buffer(self, buffer_name: str):
        """The named array of this structure by polyscope's name ('points', 'vertexPositions',
        'nodePositions'), to read or replace (see structures/buffers.py)."""
        from .buffers import structure_buffer

        return structure_buffer(self, buffer_name)

    def get_quantity_buffer(self, quantity_name: str, buffer_name: str):
        """The named array of one of this structure's quantities ('values', 'colors',
        'vectors', 'coords'), to read or replace."""
        from .buffers import quantity_buffer

        return quantity_buffer(self.get_quantity(quantity_name), buffer_name)

    def remove_quantity(self, name: str, error_if_absent: bool = False) -> None:
        check_name("name", name)
        check_bool("error_if_absent", error_if_absent)
        if name not in self._quantities:
            if error_if_absent:
                raise ValueError(f"'{self.name}' has no quantity named {name!r}")
            return
        del self._quantities[name]
        if getattr(self.options, "transparency_quantity", None) == name:
            self.options.set("transparency_quantity", None)
        self.quantity_version += 1
        self._changed()

    def remove_all_quantities(self) -> None:
        self._quantities.clear()
        if getattr(self.options, "transparency_quantity", None) is not None:
            self.options.set("transparency_quantity", None)
        self.quantity_version += 1
        self._changed()

    def _make_dominant(self, quantity: Quantity) -> None:
        for other in self._quantities.values():
            if other is not quantity and other.dominant and other.is_enabled():
                other.options.set("enabled", False)

    def dominant_quantity(self) -> Quantity | None:
        """The enabled quantity that colors the structure, if any."""
        for q in self._quantities.values():
            if q.dominant and q.is_enabled():
                return q
        return None

    # --- common options -----------------------------------------------------------------
    def set_enabled(self, new_val: bool = True) -> None:
        self.options.set("enabled", check_bool("new_val", new_val))
        self._changed()

    def is_enabled(self) -> bool:
        return bool(self.options.enabled)

    def set_transparency(self, alpha: float) -> None:
        """Opacity in [0, 1]."""
        self.options.set("transparency", check_number("alpha", alpha, low=0.0, high=1.0))
        if alpha < 1.0:  # polyscope: a translucent structure turns 'none' into 'pretty'
            from ..core.scene import scene

            if scene.options.transparency_mode == "none":
                scene.options.set("transparency_mode", "pretty")

    def get_transparency(self) -> float:
        return self.options.transparency

    def set_material(self, mat: str) -> None:
        self.options.set("material", check_material("mat", mat))

    def get_material(self) -> str:
        return self.options.material

    def _check_color(self, name: str, color: Any) -> tuple[float, float, float]:
        return check_color(name, color)

    def set_color(self, color) -> None:
        """Base color (RGB in [0, 1]) used where no quantity colors the structure."""
        self.options.set("color", self._check_color("color", color))

    def get_color(self) -> tuple[float, float, float]:
        return self.options.color

    # --- transforms -----------------------------------------------------------------------
    def set_transform(self, transform: Any) -> None:
        """Set the 4x4 object-to-world matrix."""
        mat = as_array("transform", transform, (4, 4), np.float64, copy=True)
        if abs(np.linalg.det(mat[:3, :3])) < 1e-300:
            raise ValueError("'transform' must be invertible")
        self.options.set("transform", mat)
        self._changed()

    def get_transform(self) -> np.ndarray:
        return self.options.transform.copy()

    def reset_transform(self) -> None:
        self.set_transform(np.eye(4))

    def set_transform_gizmo_enabled(self, enabled: bool) -> None:
        """Show a transformation gizmo (ImGuizmo) on this structure in the window; dragging
        it edits the transform through :meth:`set_transform`."""
        self._transform_gizmo = check_bool("enabled", enabled)

    def get_transform_gizmo_enabled(self) -> bool:
        return self._transform_gizmo

    def get_transformation_gizmo(self):
        """This structure's gizmo as a TransformationGizmo: its transform is the
        structure's and enabling it shows the handles (``set_transform_gizmo_enabled``)."""
        from .structure_gizmo import StructureTransformGizmo

        gizmo = getattr(self, "_gizmo", None)
        if gizmo is None:
            gizmo = self._gizmo = StructureTransformGizmo(self)
        return gizmo

    def set_position(self, position: Any) -> None:
        """Place the object-space origin at ``position``."""
        p = as_array("position", position, (3,), np.float64)
        mat = self.get_transform()
        mat[:3, 3] = p
        self.set_transform(mat)

    def get_position(self) -> np.ndarray:
        return self.options.transform[:3, 3].copy()

    def translate(self, vec: Any) -> None:
        """Move the structure by ``vec`` in world space."""
        v = as_array("vec", vec, (3,), np.float64)
        mat = self.get_transform()
        mat[:3, 3] += v
        self.set_transform(mat)

    def center_bounding_box(self) -> None:
        """Translate so the world bounding box is centered at the origin."""
        low, high = self.bounding_box()
        self.translate(-(low + high) / 2.0)

    def rescale_to_unit(self) -> None:
        """Scale about the origin so the length scale becomes 1."""
        ls = self.length_scale()
        if ls <= 0:
            return
        scale = np.eye(4)
        scale[:3, :3] /= ls
        self.set_transform(scale @ self.get_transform())

    # --- extents ----------------------------------------------------------------------------
    def object_extent(self) -> tuple[np.ndarray, np.ndarray, float] | None:
        """Object-space (low, high) and the largest distance from the box center, or None
        without positions; kept while the positions array stays the same object (adding a
        quantity to a 1e6-point cloud re-frames the scene without a pass over the points)."""
        pos = self.object_positions()
        if pos.shape[0] == 0:
            return None
        return derived(self, EXTENT_SLOT, pos, _extent_of)

    def bounding_box(self) -> tuple[np.ndarray, np.ndarray]:
        """World-space (low, high) corners, NaN-free positions assumed."""
        lows, highs, _ = world_extents([self.object_extent()], [self.options.transform])
        return lows[0], highs[0]

    def length_scale(self) -> float:
        """Twice the largest distance of a point from its bounding-box center (object
        space), scaled by the transform's volume factor, as polyscope measures it."""
        return float(world_extents([self.object_extent()], [self.options.transform])[2][0])

    def _apply_kwargs(self, kwargs: dict, where: str) -> None:
        """Apply register_* keyword options through the public ``set_<name>`` setters."""
        if not kwargs:
            return
        from ..core.validation import check_no_extra_kwargs

        unknown = {}
        for key, value in kwargs.items():
            setter = getattr(self, f"set_{key}", None)
            if setter is None or key in _NOT_OPTIONS:
                unknown[key] = value
            elif value is not None:
                setter(value)
        check_no_extra_kwargs(where, unknown)

    # --- registry ---------------------------------------------------------------------------
    # Position updates bump ``data_version`` only: like polyscope, the scene extents (and
    # so the view, the ground and radii relative to the length scale) stay where they were
    # during an animation; ``reset_camera_to_home_view`` re-frames on demand.
    def _changed(self) -> None:
        if self._registry is not None:
            self._registry.version += 1

    def add_to_group(self, group: Any) -> None:
        """Add this (registered) structure to a group, given as the object or by name.

        Raises
        ------
        TypeError
            When ``group`` is neither a Group nor a name.
        ValueError
            When no group has that name, or this structure is not registered.
        """
        from ..core.groups import group_argument
        from ..core.scene import scene

        group_argument(scene.groups, group, "group").add_child_structure(self)

    def remove(self) -> None:
        """Remove this structure from the scene."""
        if self._registry is not None:
            self._registry.remove(self)

    def __repr__(self) -> str:
        return f"<{type(self).__name__} '{self.name}'>"
