"""Geometry processing through libigl: gradients, curvature, geodesics, one-forms, UVs.

Functions take numpy ``(V, F)`` triangle arrays and return numpy arrays; the
:class:`~sciscope.geometry.mesh_methods.MeshGeometryMethods` mixin gives SurfaceMesh
methods that compute and add a quantity in one call. libigl is imported on first use.
"""

from __future__ import annotations

from ._igl import (
    check_triangle_mesh,
    exterior_derivative,
    gaussian_curvature,
    gradient,
    harmonic_parameterization,
    heat_geodesic,
    lscm,
    mean_curvature,
    mesh_edges,
    principal_curvature,
)
from .frames import tangent_basis

__all__ = ["check_triangle_mesh", "exterior_derivative", "gaussian_curvature", "gradient",
           "harmonic_parameterization", "heat_geodesic", "lscm", "mean_curvature",
           "mesh_edges", "principal_curvature", "tangent_basis"]
