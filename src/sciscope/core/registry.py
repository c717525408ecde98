"""The registry of structures: unique names per structure type, scene extents."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

import numpy as np

from .bounds import object_extents, world_extents

if TYPE_CHECKING:
    from ..structures.structure import Structure


def is_enabled(structure: Structure) -> bool:
    """The default visibility rule: the structure's own enabled flag."""
    return structure.options.enabled


class Registry:
    """Structures by type name, then by name. Registering a used name replaces it."""

    def __init__(self) -> None:
        self._by_type: dict[str, dict[str, Structure]] = {}
        self.version = 0

    def add(self, structure: Structure) -> Structure:
        group = self._by_type.setdefault(structure.type_name, {})
        old = group.get(structure.name)
        if old is not None:
            old._registry = None
            if type(old) is type(structure):
                structure._carry_over(old)
        group[structure.name] = structure
        structure._registry = self
        self.version += 1
        return structure

    def get(self, type_name: str, name: str) -> Structure:
        try:
            return self._by_type[type_name][name]
        except KeyError:
            raise ValueError(f"no {type_name} named {name!r} is registered") from None

    def has(self, type_name: str, name: str) -> bool:
        return name in self._by_type.get(type_name, {})

    def remove(self, structure: Structure) -> None:
        group = self._by_type.get(structure.type_name, {})
        if group.get(structure.name) is structure:
            del group[structure.name]
            structure._registry = None
            self.version += 1

    def remove_by_name(self, type_name: str, name: str, error_if_absent: bool = False) -> None:
        if not self.has(type_name, name):
            if error_if_absent:
                raise ValueError(f"no {type_name} named {name!r} is registered")
            return
        self.remove(self._by_type[type_name][name])

    def clear(self) -> None:
        for s in list(self):
            s._registry = None
        self._by_type.clear()
        self.version += 1

    def __iter__(self) -> Iterator[Structure]:
        for group in self._by_type.values():
            yield from group.values()

    def __len__(self) -> int:
        return sum(len(g) for g in self._by_type.values())

    def of_type(self, type_name: str) -> list[Structure]:
        return list(self._by_type.get(type_name, {}).values())

    def by_type(self) -> dict[str, list[Structure]]:
        """The structures of each type that has any, in registration order."""
        return {t: list(group.values()) for t, group in self._by_type.items() if group}

    # --- extents ----------------------------------------------------------------------
    def extents(self, visible: Callable[[Structure], bool] | None = None
                ) -> tuple[np.ndarray, np.ndarray, float]:
        """World bounding box (low, high) and length scale of the shown structures.

        ``visible`` decides which structures count (default: the enabled ones); the scene
        passes its group-aware rule.

        As in polyscope: the box is the union of the structure boxes, the length scale the
        largest structure length scale; an empty scene gives [-1, 1]^3 and 2*sqrt(3); a
        degenerate box is padded by 5e-4 on each side.
        """
        shown = visible or is_enabled
        structures = [s for s in self if shown(s)]
        finite = np.zeros(0, bool)
        if structures:  # one numpy pass for all of them: scenes may hold thousands
            lows, highs, lengths = world_extents(object_extents(structures),
                                                 [s.options.transform for s in structures])
            finite = np.isfinite(lows).all(axis=1) & np.isfinite(highs).all(axis=1)
        if not finite.any():
            return -np.ones(3), np.ones(3), 2.0 * np.sqrt(3.0)
        low, high = lows[finite].min(axis=0), highs[finite].max(axis=0)
        if np.all(low == high):
            low, high = low - 5e-4, high + 5e-4
        length = float(np.max(lengths[np.isfinite(lengths)], initial=0.0))
        if length <= 0.0:
            length = float(np.linalg.norm(high - low))
        return low, high, length
