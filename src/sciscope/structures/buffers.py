"""Managed buffers: a structure's or quantity's named array, read and replaced by name
(polyscope's ``get_buffer`` / ``get_quantity_buffer``).

sciscope keeps every array on the host and uploads what changed before a frame, so a
buffer reads the array the structure or quantity holds, and ``update_data`` goes through
the same update call a script would make (``update_point_positions``, ``update_values``):
the same checks, the same redraw. Device interop (CUDA / OpenGL handles) has no
counterpart and says so.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..core.validation import check_int
from ..quantities.image import to_top_first

# Structure buffers by polyscope's names: (the array attribute, the update method).
STRUCTURE_BUFFERS = {
    "Point Cloud": {"points": ("points", "update_point_positions")},
    "Surface Mesh": {"vertexPositions": ("vertices", "update_vertex_positions")},
    "Volume Mesh": {"vertexPositions": ("vertices", "update_vertex_positions")},
    "Curve Network": {"nodePositions": ("nodes", "update_node_positions")},
}

# Quantity buffers by polyscope's names, per quantity kind: the array attribute (each
# kind's ``update_values`` replaces it).
QUANTITY_BUFFERS = {
    "scalar": {"values": "values"},
    "scalar_image": {"values": "values"},
    "color": {"colors": "values"},
    "color_image": {"colors": "values"},
    "vector": {"vectors": "vectors"},
    "parameterization": {"coords": "values"},
    "transparency": {"values": "values"},
}


class ManagedBuffer:
    """One named array: ``size()`` elements (rows; pixels of an image), each a value or a
    small vector."""

    def __init__(self, name: str, read: Callable[[], np.ndarray],
                 write: Callable[[np.ndarray], None], texture_size: tuple[int, ...] | None = None):
        self.name = name
        self._read, self._write = read, write
        self._texture_size = texture_size

    def _data(self) -> np.ndarray:
        return self._read()

    def size(self) -> int:
        return int(self._data().shape[0])

    def shape(self) -> tuple[int, ...]:
        return tuple(self._data().shape)

    def get_texture_size(self) -> tuple[int, ...]:
        """(width, height) of an image's buffer.

        Raises
        ------
        ValueError
            For a buffer that is not an image.
        """
        if self._texture_size is None:
            raise ValueError(f"buffer '{self.name}' is not an image")
        return self._texture_size

    def has_data(self) -> bool:
        return True

    def summary_string(self) -> str:
        data = self._data()
        per = "x".join(map(str, data.shape[1:])) or "1"
        return f"buffer '{self.name}': {data.shape[0]} elements of {per} {data.dtype} (host)"

    def get_value(self, ind: int, indY: int | None = None, indZ: int | None = None) -> Any:
        """Element ``ind`` (for an image, the pixel at column ``ind``, row ``indY``)."""
        data = self._data()
        if indY is not None:
            if self._texture_size is None:
                raise ValueError(f"buffer '{self.name}' is not an image: pass one index")
            width = self._texture_size[0]
            ind = check_int("ind", ind, low=0, high=width - 1) + width * check_int(
                "indY", indY, low=0, high=self._texture_size[1] - 1)
        i = check_int("ind", ind, low=0, high=data.shape[0] - 1)
        value = data[i]
        return value.item() if value.ndim == 0 else value.copy()

    def update_data(self, new_vals: Any) -> None:
        """Replace the whole array (same element count), checked as the update call checks
        its argument; drawn from the next frame on."""
        self._write(new_vals)

    update_data_from_host = update_data

    def update_data_from_device(self, new_vals_device: Any) -> None:
        raise ValueError("sciscope keeps its arrays on the host and uploads them itself: pass "
                         "a numpy array to update_data")

    def mark_device_buffer_updated(self) -> None:
        raise ValueError("sciscope has no device buffers to write into: use update_data")


def structure_buffer(structure: Any, buffer_name: str) -> ManagedBuffer:
    """``structure.get_buffer(buffer_name)``."""
    known = STRUCTURE_BUFFERS.get(structure.type_name, {})
    if buffer_name not in known:
        raise ValueError(f"structure {structure.name!r} has no buffer named {buffer_name!r}; "
                         f"it has {sorted(known)}")
    attr, update = known[buffer_name]
    return ManagedBuffer(buffer_name, lambda: getattr(structure, attr),
                         getattr(structure, update))


def quantity_buffer(quantity: Any, buffer_name: str) -> ManagedBuffer:
    """The buffer ``buffer_name`` of a quantity (its values, colors, vectors, ...)."""
    known = QUANTITY_BUFFERS.get(quantity.kind, {})
    if buffer_name not in known:
        raise ValueError(f"quantity {quantity.name!r} has no buffer named {buffer_name!r}; "
                         f"it has {sorted(known)}")
    attr = known[buffer_name]
    if not quantity.kind.endswith("_image"):
        return ManagedBuffer(buffer_name, lambda: getattr(quantity, attr),
                             quantity.update_values)
    width, height = quantity.width, quantity.height

    def read() -> np.ndarray:  # pixels row by row, in the order the user gave the rows
        rows = to_top_first(getattr(quantity, attr).reshape(height, width, -1),
                             quantity.image_origin)  # (its own inverse)
        pixels = rows.reshape(width * height, -1)
        return pixels[:, 0] if pixels.shape[1] == 1 else pixels

    def write(values: Any) -> None:
        arr = np.asarray(values)
        if arr.ndim >= 1 and arr.shape[0] == width * height:
            arr = arr.reshape(height, width, *arr.shape[1:])
        if quantity.kind == "color_image" and not quantity.has_alpha and arr.ndim == 3 \
                and arr.shape[-1] == 4:
            arr = arr[..., :3]  # the RGBA pixels read() gives an RGB image
        quantity.update_values(arr)

    return ManagedBuffer(buffer_name, read, write, (width, height))
