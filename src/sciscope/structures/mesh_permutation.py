"""User element orders for surface-mesh edges, halfedges and corners (polyscope's
``set_edge_permutation`` and friends).

sciscope numbers its own elements: edges in order of first appearance while walking the
faces (face by face, halfedge ``c -> c+1`` of each face), halfedges and corners in face
order (halfedge ``h`` leaves corner ``h``). A permutation tells which user index each of
those elements has, so values given in the user's order land on the right elements.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.validation import as_array, check_int

_SETTERS = {"edges": "set_edge_permutation", "halfedges": "set_halfedge_permutation",
            "corners": "set_corner_permutation"}


class MeshPermutationMethods:
    """Mixin of SurfaceMesh: permutations of edges, halfedges and corners."""

    def _set_permutation(self, location: str, perm: Any, expected_size: Any,
                         arg: str = "perm", size_arg: str = "expected_size") -> None:
        arr, size = self._check_permutation(location, perm, expected_size, arg, size_arg)
        perms = dict(getattr(self, "_permutations", {}))
        perms[location] = (arr, size)
        self._permutations = perms

    def _check_permutation(self, location: str, perm: Any, expected_size: Any,
                           arg: str = "perm",
                           size_arg: str = "expected_size") -> tuple[np.ndarray, int]:
        """(indices, user size) of a valid permutation of ``location``'s elements; errors
        name the arguments ``arg`` and ``size_arg``."""
        n = self.element_count(location)
        arr = as_array(arg, perm, (None,), np.int64)
        if arr.shape[0] != n:
            raise ValueError(f"'{arg}' must have one entry per {location[:-1]} ({n}), "
                             f"got {arr.shape[0]}")
        size = n
        if expected_size is not None:
            size = check_int(size_arg, expected_size, low=n)
        if arr.size and arr.min() < 0:
            raise ValueError(f"'{arg}' indices must be >= 0, got min {arr.min()}")
        if arr.size and arr.max() >= size:
            raise ValueError(f"'{arg}' indices must lie in [0, {size}), got max {arr.max()}")
        if np.unique(arr).shape[0] != n:
            raise ValueError(f"'{arg}' must be a permutation: it repeats an index")
        return arr, size

    def set_edge_permutation(self, perm: Any, expected_size: int | None = None) -> None:
        """Give sciscope's edge ``i`` (``edges[i]``) the user index ``perm[i]``.

        Parameters
        ----------
        perm : (E,) int
            Distinct user indices, one per edge of :attr:`edges`.
        expected_size : int, optional
            Length of the user's edge arrays (default E; larger leaves user indices
            unused).

        Edge quantities added afterwards (scalar, color, distance, vector, one-form)
        take values in the user's order; quantities added before keep theirs.

        Raises
        ------
        ValueError, TypeError
            Wrong length, repeated or out-of-range indices, bad ``expected_size``;
            nothing is changed.
        """
        self._set_permutation("edges", perm, expected_size)

    def set_halfedge_permutation(self, perm: Any, expected_size: int | None = None) -> None:
        """Give sciscope's halfedge ``h`` (leaving corner ``h``) the user index ``perm[h]``.

        See :meth:`set_edge_permutation` for the parameters and errors.
        """
        self._set_permutation("halfedges", perm, expected_size)

    def set_corner_permutation(self, perm: Any, expected_size: int | None = None) -> None:
        """Give sciscope's corner ``c`` (face order) the user index ``perm[c]``.

        See :meth:`set_edge_permutation` for the parameters and errors.
        """
        self._set_permutation("corners", perm, expected_size)

    def get_permutation(self, location: str) -> np.ndarray | None:
        """The permutation set for ``location`` (a copy), or None."""
        entry = getattr(self, "_permutations", {}).get(location)
        return None if entry is None else entry[0].copy()

    def _user_order(self, defined_on: str, values: Any) -> Any:
        entry = getattr(self, "_permutations", {}).get(defined_on)
        if entry is None or values is None or isinstance(values, (str, bytes, dict, set)):
            return values
        perm, size = entry
        try:
            arr = np.asarray(values)
        except (ValueError, TypeError):
            return values  # the quantity's own validation names the problem
        if arr.ndim == 0 or arr.dtype == object:
            return values
        if arr.shape[0] != size:
            raise ValueError(
                f"'values' must have {size} entries on {defined_on} (the size of the "
                f"user order given to {_SETTERS[defined_on]}), got {arr.shape[0]}")
        return arr[perm]
