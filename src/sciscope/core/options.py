"""Option objects: one documented source of truth per structure, quantity and scene.

Each field is tagged with a *tier*. Changing a ``uniform`` field only rewrites a uniform
buffer; changing a ``pipeline`` field makes the renderer rebuild its pipeline. Renderers
compare the per-tier versions with the ones they last saw.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

TIERS = ("uniform", "pipeline", "data")


def option(default: Any, *, tier: str = "uniform", doc: str = "",
           range: tuple[float, float] | None = None,
           choices: tuple[str, ...] | None = None) -> Any:
    """Declare an option field with its rebuild tier and a one-line description.

    ``range`` (low, high) and ``choices`` (allowed strings) are hints for the UI, which
    draws a slider or a combo; the public setters still do the validation.
    """
    if tier not in TIERS:
        raise ValueError(f"tier must be one of {TIERS}")
    meta: dict[str, Any] = {"tier": tier, "doc": doc}
    if range is not None:
        meta["range"] = tuple(range)
    if choices is not None:
        meta["choices"] = tuple(choices)
    if isinstance(default, (list, dict, set)):
        return field(default_factory=lambda: type(default)(default), metadata=meta)
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class Scaled:
    """A length that is either absolute or relative to the scene length scale."""

    value: float
    relative: bool = True

    def resolve(self, length_scale: float) -> float:
        return self.value * length_scale if self.relative else self.value


@dataclass(eq=False, repr=False)
class Options:
    """Base class: tracked option fields with per-tier versions.

    Subclasses are ``@dataclass(eq=False, repr=False)``: options objects compare by
    identity, and this repr is shared (generating both for each of the ~25 classes was
    ~7 ms of ``import sciscope``)."""

    def __repr__(self) -> str:
        values = ", ".join(f"{name}={getattr(self, name)!r}" for name in self.field_names())
        return f"{type(self).__name__}({values})"

    def __post_init__(self) -> None:
        self._versions = dict.fromkeys(TIERS, 0)
        #: every change of any tier (one number for caches keyed on all of them)
        self.change_count = 0
        self._user_set = set()

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(_field_metadata(cls))

    @classmethod
    def field_info(cls, name: str) -> dict:
        return dict(_field_metadata(cls)[name])

    def set(self, name: str, value: Any, *, user: bool = True) -> None:
        """Write one option; bump its tier's version when the value changes."""
        tier = _field_tiers(type(self)).get(name)
        if tier is None:
            raise AttributeError(f"{type(self).__name__} has no option '{name}'")
        old = getattr(self, name)
        if user:
            self._user_set.add(name)
        if _same(old, value):
            return
        setattr(self, name, value)
        self._versions[tier] += 1
        self.change_count += 1

    def set_passive(self, name: str, value: Any) -> None:
        """Change a default only if the user never set this option."""
        if name not in self._user_set:
            self.set(name, value, user=False)

    def is_user_set(self, name: str) -> bool:
        """Whether the user set ``name`` (a call or a keyword, not a default)."""
        return name in self._user_set

    def adopt_user_settings(self, other: Options, skip: tuple[str, ...] = (),
                            defaults: tuple[str, ...] = ()) -> None:
        """Take the options the user set on ``other`` (same class) that are not set here,
        and ``other``'s values of the ``defaults`` named (palette colors) where the user
        set none: a replaced quantity or structure keeps its colors, lengths and colormap,
        as polyscope's persistent options do."""
        for name in sorted(other._user_set - self._user_set - set(skip)):
            self.set(name, getattr(other, name))
        for name in defaults:
            if name not in other._user_set:
                self.set_passive(name, getattr(other, name))

    def version(self, tier: str) -> int:
        return self._versions[tier]


@functools.cache
def _field_metadata(cls: type) -> dict[str, Any]:
    """Field name -> metadata of an options class, in declaration order (asked on every
    option write, so looked up once per class)."""
    return {f.name: f.metadata for f in dataclasses.fields(cls)}


@functools.cache
def _field_tiers(cls: type) -> dict[str, str]:
    """Field name -> tier of an options class (looked up on every option write)."""
    return {name: meta.get("tier", "uniform") for name, meta in _field_metadata(cls).items()}


#: option values whose == is a plain bool
_PLAIN = frozenset((bool, int, float, str, type(None)))


def _same(a: Any, b: Any) -> bool:
    kind = type(a)
    if kind is type(b):  # the common case, asked on every option write
        if kind in _PLAIN:
            return a == b
        if kind is tuple:
            try:
                return bool(a == b)
            except (ValueError, TypeError):  # an element compares elementwise (an array)
                return a is b
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        # Elementwise == has no truth value; compare whole arrays (shape and values).
        a_arr, b_arr = np.asarray(a), np.asarray(b)
        return a_arr.shape == b_arr.shape and bool(np.array_equal(a_arr, b_arr))
    try:
        return bool(a == b)
    except (ValueError, TypeError):
        return a is b
