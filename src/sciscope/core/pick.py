"""Pick results: what a click at one pixel hit (data only; the pick pass is in render/)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


def _no_position() -> np.ndarray:
    return np.full(3, np.inf)


@dataclass
class PickResult:
    """The result of :func:`sciscope.pick`, with polyscope-py's fields.

    Attributes
    ----------
    is_hit : bool
        Whether any structure covers the pixel.
    structure_name, structure_type : str
        The structure hit (type as polyscope spells it: 'Point Cloud', 'Surface Mesh',
        'Curve Network'); empty strings on a miss. ``structure_type_name`` is polyscope's
        name for ``structure_type``.
    quantity_name : str
        Always '' (quantities are not picked apart from their structure).
    screen_coords, buffer_inds : tuple
        The pixel asked about, as (x, y) floats and as the (x, y) integer pixel.
    position : (3,) float
        World-space point hit (transforms applied); inf on a miss.
    depth : float
        Distance from the camera to ``position``; inf on a miss.
    local_index : int
        The element's index in the structure's pick ranges (for meshes: vertices, then
        faces, then edges; for curves: nodes, then edges); -1 on a miss.
    structure_data : dict
        Per type: point clouds ``index``; meshes ``element_type`` ('vertex', 'face',
        'edge'), ``index`` and ``bary_coords`` (of the picked triangle); curve networks
        ``element_type`` ('node', 'edge'), ``index`` and, on edges, ``t`` in [0, 1] from
        the first node to the second.
    """

    is_hit: bool = False
    structure_name: str = ""
    structure_type: str = ""
    position: np.ndarray = field(default_factory=_no_position)
    depth: float = float("inf")
    local_index: int = -1
    structure_data: dict[str, Any] = field(default_factory=dict)
    quantity_name: str = ""
    screen_coords: tuple[float, float] | None = None
    buffer_inds: tuple[int, int] | None = None

    @property
    def structure_type_name(self) -> str:
        return self.structure_type
