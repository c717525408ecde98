"""Results derived from a read-only array, kept until the array object is replaced.

Structures and quantities hold their data in read-only arrays that updates replace, so
the identity of the array says whether a result derived from it still holds. The cache
keeps a weak reference: a replaced array is not kept alive by it.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")


def derived(owner: Any, slot: str, array: np.ndarray, compute: Callable[[np.ndarray], T]) -> T:
    """``compute(array)``, kept in ``owner``'s attribute ``slot`` while ``array`` is the
    same object."""
    cached = kept(owner, slot, array)
    if cached is None:
        cached = keep(owner, slot, array, compute(array))
    return cached[1]


def kept(owner: Any, slot: str, array: np.ndarray) -> tuple | None:
    """``(ref, result)`` if ``owner`` keeps a result derived from ``array`` in ``slot``."""
    cached = getattr(owner, slot, None)
    return cached if cached is not None and cached[0]() is array else None


def keep(owner: Any, slot: str, array: np.ndarray, result: Any) -> tuple:
    """Keep ``result``, derived from ``array``, in ``owner``'s ``slot`` (as ``derived``)."""
    cached = (weakref.ref(array), result)
    setattr(owner, slot, cached)
    return cached
