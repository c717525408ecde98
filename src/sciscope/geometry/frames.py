"""Tangent frames for intrinsic (tangent-vector) quantities, from plain (V, F) arrays."""

from __future__ import annotations

from typing import Any

import numpy as np


def tangent_basis(V: Any, F: Any, location: str = "vertices") -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal (basisX, basisY) frames per vertex or face, from the mesh normals.

    The frames are the ones ``SurfaceMesh.add_tangent_vector_quantity`` builds when it is
    given no basis, so values expressed in them display unchanged.

    Returns
    -------
    basisX, basisY : (n, 3) float32
        ``n`` vertices or faces; both are unit and orthogonal to the normal and each other.
    """
    from ..structures.mesh_vectors import tangent_basis as mesh_tangent_basis
    from ..structures.surface_mesh import SurfaceMesh

    # An unregistered mesh: validation of V and F, and the normals, come with it.
    mesh = SurfaceMesh("tangent basis", V, F)
    return mesh_tangent_basis(mesh, location)
