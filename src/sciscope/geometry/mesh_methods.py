"""SurfaceMesh methods that compute a quantity through :mod:`sciscope.geometry` and add it.

Nothing here imports libigl (or the rest of the geometry package's work) until called.
"""

from __future__ import annotations

from typing import Any

import numpy as np


class MeshGeometryMethods:
    """Mixin of :class:`~sciscope.structures.SurfaceMesh`: compute-and-add in one call."""

    def _triangles(self, where: str) -> np.ndarray:
        poly = self.polygons
        degrees = poly.degrees()
        if degrees.size == 0 or not np.all(degrees == 3):
            raise ValueError(f"{where}: needs a triangle mesh (this one has polygons)")
        return np.asarray(poly.corner_vertex, np.int64).reshape(-1, 3)

    def add_gradient_quantity(self, name: str, values: Any, **options: Any):
        """Add the per-face gradient of the per-vertex ``values`` as a face vector quantity."""
        from ._igl import gradient

        faces = self._triangles("add_gradient_quantity")
        g = gradient(self.vertices, faces, values)
        return self.add_vector_quantity(name, g, defined_on="faces", **options)

    def add_curvature_quantities(self, prefix: str = "", enabled: bool = False) -> dict:
        """Add Gaussian and mean curvature, k1, k2 (scalars) and the principal directions
        (2-symmetric tangent fields) on the vertices. Returns {name: quantity}."""
        from ._igl import gaussian_curvature, mean_curvature, principal_curvature

        faces = self._triangles("add_curvature_quantities")
        v = self.vertices
        k1, k2, d1, d2 = principal_curvature(v, faces)
        out = {}
        for label, values in (("gaussian curvature", gaussian_curvature(v, faces)),
                              ("mean curvature", mean_curvature(v, faces)),
                              ("k1", k1), ("k2", k2)):
            out[prefix + label] = self.add_scalar_quantity(
                prefix + label, values, defined_on="vertices",
                enabled=enabled and label == "mean curvature")
        ones = np.tile([1.0, 0.0], (v.shape[0], 1))
        for label, x, y in (("principal direction 1", d1, d2),
                            ("principal direction 2", d2, -d1)):
            out[prefix + label] = self.add_tangent_vector_quantity(
                prefix + label, ones, x, y, n_sym=2, defined_on="vertices")
        return out

    def add_geodesic_distance_quantity(self, name: str, sources: Any, **options: Any):
        """Add the heat-method geodesic distance to the ``sources`` vertex ids (a scalar)."""
        from ._igl import heat_geodesic

        faces = self._triangles("add_geodesic_distance_quantity")
        dist = heat_geodesic(self.vertices, faces, sources)
        return self.add_scalar_quantity(name, dist, defined_on="vertices", **options)

    def add_one_form_from_scalar(self, name: str, values: Any, **options: Any):
        """Add d(values), the exterior derivative of a per-vertex scalar, as a one-form."""
        from ..core.validation import as_array

        f = as_array("values", values, (None,), np.float64, count=self.n_vertices())
        e = self.edges
        form = f[e[:, 1]] - f[e[:, 0]]
        return self.add_one_form_quantity(name, form, np.ones(e.shape[0], bool), **options)

    def add_lscm_parameterization(self, name: str = "lscm", **options: Any):
        """Add least-squares conformal UVs (the mesh needs a boundary)."""
        from ._igl import lscm

        uv = lscm(self.vertices, self._triangles("add_lscm_parameterization"))
        return self.add_parameterization_quantity(name, uv, defined_on="vertices", **options)

    # --- conversions (thin wrappers of sciscope.adapters) ------------------------------
    def to_trimesh(self):
        """This mesh as a ``trimesh.Trimesh`` (see :func:`sciscope.adapters.to_trimesh`)."""
        from ..adapters import to_trimesh

        return to_trimesh(self)

    def to_pyvista(self):
        """This mesh as a ``pyvista.PolyData`` (see :func:`sciscope.adapters.to_pyvista`)."""
        from ..adapters import to_pyvista

        return to_pyvista(self)
