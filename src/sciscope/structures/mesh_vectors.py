"""Vector fields that need mesh connectivity: tangent bases, tangent vectors, one-forms.

The math is plain numpy on the mesh arrays; :class:`MeshVectorMethods` gives
:class:`~sciscope.structures.SurfaceMesh` polyscope's ``add_tangent_vector_quantity`` and
``add_one_form_vector_quantity``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.validation import check_name
from ..quantities import OneFormQuantity, TangentVectorQuantity
from .polygons import halfedges

if TYPE_CHECKING:
    from .surface_mesh import SurfaceMesh

_AXES = np.eye(3)


def face_normals(mesh: SurfaceMesh) -> np.ndarray:
    """(F, 3) float32 unit normals of the polygons (area vectors; degenerate faces: +z)."""
    p = mesh.vertices.astype(np.float64)
    tv = mesh.triangle_vertices
    cross = np.cross(p[tv[:, 1]] - p[tv[:, 0]], p[tv[:, 2]] - p[tv[:, 0]])
    face = mesh.triangulation.face
    n = np.stack([np.bincount(face, weights=cross[:, j], minlength=mesh.n_faces())
                  for j in range(3)], axis=1)
    return _normalize_or(n, np.array([0.0, 0.0, 1.0])).astype(np.float32)


def basis_from_normals(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal (X, Y) with X, Y, n right-handed; X is the world axis least aligned
    with n, projected into the tangent plane (so a z-normal gets X = +x, Y = +y)."""
    n = normals.astype(np.float64)
    axis = _AXES[np.argmin(np.abs(n), axis=1)]
    x = axis - np.einsum("ij,ij->i", axis, n)[:, None] * n
    x = _normalize_or(x, np.array([1.0, 0.0, 0.0]))
    y = np.cross(n, x)
    return x.astype(np.float32), y.astype(np.float32)


def tangent_basis(mesh: SurfaceMesh, location: str = "vertices") -> tuple[np.ndarray,
                                                                          np.ndarray]:
    """Per-vertex or per-face orthonormal tangent frames built from the mesh normals.

    Parameters
    ----------
    mesh : SurfaceMesh
        The mesh.
    location : {'vertices', 'faces'}
        Vertex frames use area-weighted vertex normals, face frames the polygon normals.

    Returns
    -------
    basis_x, basis_y : (n, 3) float32
        Unit tangent axes; ``cross(basis_x, basis_y)`` is the normal.

    Raises
    ------
    ValueError
        For another ``location``.
    """
    if location == "vertices":
        normals = mesh.vertex_normals()
    elif location == "faces":
        normals = face_normals(mesh)
    else:
        raise ValueError(f"'location' must be 'vertices' or 'faces', got {location!r}")
    return basis_from_normals(normals)


def one_form_face_vectors(mesh: SurfaceMesh, values: np.ndarray,
                          orientations: np.ndarray) -> np.ndarray:
    """(F, 3) float32 face vectors of a 1-form by Whitney interpolation at centroids.

    ``values[e]`` is the form integrated along edge ``e``, oriented from its lower to its
    higher vertex index when ``orientations[e]`` is True (reversed otherwise). Each
    polygon is fan-triangulated; a fan diagonal gets the sum of the values along the
    polygon boundary from the fan's first corner (any path gives the same sum when the
    form is closed), and the face vector is the area-weighted mean of the triangles'
    centroid values. On triangles this is
    polyscope's interpolation; an exact form d(f) of a linear f gives grad f exactly.
    """
    poly = mesh.polygons
    tail, tip = halfedges(poly)
    edge = mesh._edges[1]
    forward = (tail < tip) == orientations[edge]
    along = np.where(forward, values[edge], -values[edge]).astype(np.float64)
    # path[c]: the form summed along the boundary from the face's first corner to c.
    total = np.concatenate([[0.0], np.cumsum(along)])
    corners = mesh.triangulation.corners.astype(np.int64)
    c0, c1, c2 = corners[:, 0], corners[:, 1], corners[:, 2]
    f0 = total[c1] - total[c0]  # c0 -> c1: a fan diagonal, or halfedge c0 if c1 = c0 + 1
    f1 = along[c1]  # c1 -> c2: always a boundary halfedge
    # c2 -> c0: the face's closing halfedge for the last fan triangle, else a diagonal.
    closing = c2 + 1 == poly.face_start[mesh.triangulation.face.astype(np.int64) + 1]
    f2 = np.where(closing, along[c2], total[c0] - total[c2])
    p = mesh.vertices.astype(np.float64)[poly.corner_vertex]
    p0, p1, p2 = p[c0], p[c1], p[c2]
    e0, e1, e2 = p1 - p0, p2 - p1, p0 - p2
    n = np.cross(e0, p2 - p0)  # twice the area times the unit normal
    n2 = np.einsum("ij,ij->i", n, n)
    # Whitney 1-forms at the centroid: sum_j (f_{j+1} - f_{j+2}) N x e_j / (6 A).
    u = ((f1 - f2)[:, None] * np.cross(n, e0) + (f2 - f0)[:, None] * np.cross(n, e1)
         + (f0 - f1)[:, None] * np.cross(n, e2))
    ok = n2 > 0
    u[ok] /= 3.0 * n2[ok, None]
    u[~ok] = 0.0
    weight = np.sqrt(n2)
    face = mesh.triangulation.face
    nf = mesh.n_faces()
    sums = np.stack([np.bincount(face, weights=weight * u[:, j], minlength=nf)
                     for j in range(3)], axis=1)
    area = np.bincount(face, weights=weight, minlength=nf)
    out = np.zeros((nf, 3))
    good = area > 0
    out[good] = sums[good] / area[good, None]
    return out.astype(np.float32)


def _normalize_or(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=1, keepdims=True)
    return np.where(length > 1e-30, v / np.maximum(length, 1e-300), fallback)


class MeshVectorMethods:
    """Polyscope's tangent-vector and one-form entry points of surface meshes."""

    vector_locations = ("vertices", "faces")

    def add_tangent_vector_quantity(self, name: str, values: Any, basisX: Any = None,  # noqa: N803
                                    basisY: Any = None, n_sym: int = 1,  # noqa: N803
                                    defined_on: str = "vertices",
                                    vectortype: str = "standard",
                                    **options: Any) -> TangentVectorQuantity:
        """Add (or replace) tangent vectors: 2D coordinates in a frame per element.

        Parameters
        ----------
        name : str
            Quantity name.
        values : (n, 2) float
            Coordinates along ``basisX`` and ``basisY``.
        basisX, basisY : (n, 3) float, optional
            The frame of each element. If both are None, :func:`tangent_basis` builds
            orthonormal frames from the normals (polyscope requires them).
        n_sym : int
            Symmetry order: n arrows per element, rotated by 2 pi / n (1 to 64).
        defined_on : {'vertices', 'faces'}
            Where the vectors live.
        vectortype : {'standard', 'ambient'}
            As in :meth:`add_vector_quantity`.
        **options
            ``enabled``, ``length``, ``radius``, ``color``, ``material``.

        Raises
        ------
        ValueError, TypeError
            For bad shapes, counts, non-finite values, ``n_sym``, ``defined_on``,
            ``vectortype``, a lone basis or an unknown option.
        """
        check_name("name", name)
        where = "add_tangent_vector_quantity"
        count = self._vector_location_count(defined_on, where)
        if basisX is None and basisY is None:
            basisX, basisY = tangent_basis(self, defined_on)
        elif basisX is None or basisY is None:
            missing = "basisX" if basisX is None else "basisY"
            raise TypeError(f"{where}: '{missing}' is missing; give both bases or neither")
        q = TangentVectorQuantity(self, name, values, basisX, basisY, defined_on, count,
                                  n_sym, vectortype)
        return self._add_vector(q, options, where)

    def add_one_form_vector_quantity(self, name: str, values: Any, orientations: Any,
                                     **options: Any) -> OneFormQuantity:
        """Add (or replace) a 1-form: one value per edge, drawn as a vector per face.

        Parameters
        ----------
        name : str
            Quantity name.
        values : (E,) float
            The form integrated along each edge of ``edges`` (their order).
        orientations : (E,) bool
            True where the edge runs from its lower to its higher vertex index
            (``edges[e, 0] -> edges[e, 1]``), False for the reverse.
        **options
            ``enabled``, ``length``, ``radius``, ``color``, ``material``.

        Raises
        ------
        ValueError, TypeError
            Wrong lengths, non-finite values, non-boolean orientations, unknown options.
        """
        check_name("name", name)
        q = OneFormQuantity(self, name, self._user_order("edges", values),
                            self._user_order("edges", orientations))
        return self._add_vector(q, options, "add_one_form_vector_quantity")

    def add_one_form_quantity(self, name: str, values: Any, orientations: Any,
                              **options: Any) -> OneFormQuantity:
        """Alias of :meth:`add_one_form_vector_quantity`."""
        return self.add_one_form_vector_quantity(name, values, orientations, **options)

    def one_form_face_vectors(self, values: np.ndarray, orientations: np.ndarray) -> np.ndarray:
        """(F, 3) float32 face vectors of a 1-form (see :func:`one_form_face_vectors`)."""
        return one_form_face_vectors(self, values, orientations)
