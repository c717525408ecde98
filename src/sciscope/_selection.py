"""The selection: what the last click in the window picked (polyscope's selection).

A click (press and release without a drag) in the window picks the pixel under the pointer
and stores the result here; the UI's selection panel shows it with the values of the picked
structure's quantities at the picked element.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .core.pick import PickResult
from .core.scene import scene

_ELEMENT_LOCATIONS = {"vertex": "vertices", "face": "faces", "edge": "edges",
                      "node": "nodes", "cell": "cells", "point": "points"}


class _SelectionState:
    result: PickResult | None = None
    version = 0


_sel = _SelectionState()


def get_selection() -> PickResult | None:
    """The last pick made by a click in the window, or None (nothing selected)."""
    return _sel.result


def have_selection() -> bool:
    """Whether something is selected (:func:`get_selection` is not None)."""
    return _sel.result is not None


def reset_selection() -> None:
    """Clear the selection."""
    _sel.result = None
    _sel.version += 1


def set_selection(result: PickResult | None) -> None:
    """Store ``result`` as the selection (a miss clears it).

    Raises
    ------
    TypeError
        When ``result`` is neither a PickResult nor None.
    """
    if result is not None and not isinstance(result, PickResult):
        raise TypeError(f"'result' must be a PickResult or None, got {type(result).__name__}")
    _sel.result = result if result is not None and result.is_hit else None
    _sel.version += 1


def select_at(screen_coords: Any) -> PickResult | None:
    """Pick the pixel ``screen_coords`` (x, y from the top left) and select what it hits."""
    from ._picking import pick

    set_selection(pick(screen_coords=screen_coords))
    return _sel.result


def selection_version() -> int:
    return _sel.version


def selected_structure(result: PickResult | None = None) -> Any:
    """The structure of the selection (or of ``result``), None when gone or nothing."""
    result = _sel.result if result is None else result
    if result is None or not result.is_hit:
        return None
    try:
        return scene.registry.get(result.structure_type, result.structure_name)
    except ValueError:
        return None


def _format(value: Any) -> str:
    arr = np.asarray(value)
    if arr.ndim == 0:
        return f"{float(arr):.6g}" if np.issubdtype(arr.dtype, np.number) else str(arr)
    return "(" + ", ".join(f"{float(v):.4g}" for v in arr.reshape(-1)[:8]) + ")"


def selection_values(result: PickResult | None = None) -> list[tuple[str, str]]:
    """(quantity name, formatted value) for every quantity of the selected structure defined
    on the picked element's kind (vertices, faces, ...), in the quantities' order."""
    result = _sel.result if result is None else result
    structure = selected_structure(result)
    if structure is None:
        return []
    data = result.structure_data or {}
    index = data.get("index", result.local_index)
    location = _ELEMENT_LOCATIONS.get(str(data.get("element_type", "point")), "points")
    rows: list[tuple[str, str]] = []
    quantities = getattr(structure, "quantities", {})
    for name, q in (quantities.items() if hasattr(quantities, "items") else ()):
        if getattr(q, "defined_on", None) != location:
            continue
        values = getattr(q, "values", None)
        if values is None:
            values = getattr(q, "vectors", None)
        try:
            if values is None or not 0 <= int(index) < len(values):
                continue
            rows.append((str(name), _format(values[int(index)])))
        except (TypeError, ValueError):
            continue
    return rows


def selection_rows(result: PickResult | None = None) -> list[tuple[str, str]]:
    """Everything the selection panel shows, as (label, text) rows ([] without selection)."""
    result = _sel.result if result is None else result
    if result is None or not result.is_hit:
        return []
    data = result.structure_data or {}
    rows = [("structure", result.structure_name), ("type", result.structure_type)]
    if "element_type" in data:
        rows.append(("element", str(data["element_type"])))
    rows.append(("index", str(data.get("index", result.local_index))))
    rows.append(("position", _format(result.position)))
    return rows + selection_values(result)
