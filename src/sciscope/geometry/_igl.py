"""libigl-backed computations on triangle meshes (igl is imported on first use)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.validation import as_array, as_indices


def _igl():
    try:
        import igl
    except ImportError as exc:  # a core dependency, but keep the hint clear
        raise ImportError("sciscope.geometry needs libigl: pip install libigl") from exc
    return igl


def check_triangle_mesh(V: Any, F: Any, *, manifold: bool = False) -> tuple[np.ndarray,  # noqa: N803
                                                                           np.ndarray]:
    """Validate (V, 3) finite vertices and (F, 3) in-range triangle indices.

    Returns float64 / int64 C-contiguous copies. Raises ValueError/TypeError naming
    ``V`` or ``F`` for bad shapes, dtypes, indices, degenerate (zero-area) triangles and,
    when ``manifold``, non-edge-manifold input.
    """
    verts = as_array("V", V, (None, 3), np.float64)
    faces = as_indices("F", F, (None, 3), verts.shape[0])
    if faces.shape[0] == 0:
        raise ValueError("'F' must hold at least one triangle")
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    area2 = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    scale = max(float(np.ptp(verts, axis=0).max()), 1e-300)
    bad = int(np.count_nonzero(area2 <= 1e-14 * scale * scale))
    if bad:
        raise ValueError(f"'F' holds {bad} degenerate (zero-area) triangle(s); "
                         "libigl cannot handle them")
    if manifold and not _igl().is_edge_manifold(faces)[0]:
        raise ValueError("'F' is not edge-manifold (an edge has more than two faces)")
    return verts, faces


def _per_vertex(name: str, f: Any, n: int) -> np.ndarray:
    return as_array(name, f, (None,), np.float64, count=n)


def gradient(V: Any, F: Any, f: Any) -> np.ndarray:  # noqa: N803
    """(F, 3) gradient of the piecewise-linear per-vertex function ``f`` on each face."""
    verts, faces = check_triangle_mesh(V, F)
    values = _per_vertex("f", f, verts.shape[0])
    g = _igl().grad(verts, faces) @ values  # igl stacks all x, then all y, then all z
    return np.ascontiguousarray(g.reshape(3, faces.shape[0]).T)


def principal_curvature(V: Any, F: Any, radius: int = 5) -> tuple[np.ndarray, np.ndarray,  # noqa: N803
                                                                  np.ndarray, np.ndarray]:
    """Per-vertex principal curvatures and directions by quadric fitting (libigl).

    Returns ``(k1, k2, d1, d2)``: ``k1 >= k2`` (V,) and their unit (V, 3) directions.
    Positive curvature bends towards the normal's opposite side (a sphere with outward
    normals has k = 1/r).
    """
    verts, faces = check_triangle_mesh(V, F, manifold=True)
    d1, d2, k1, k2, _bad = _igl().principal_curvature(verts, faces, radius)
    swap = k2 > k1
    k1, k2 = np.where(swap, k2, k1), np.where(swap, k1, k2)
    d1, d2 = np.where(swap[:, None], d2, d1), np.where(swap[:, None], d1, d2)
    return k1, k2, d1, d2


def _voronoi_areas(verts: np.ndarray, faces: np.ndarray) -> np.ndarray:
    igl = _igl()
    mass = igl.massmatrix(verts, faces, igl.MASSMATRIX_TYPE_VORONOI)
    return np.maximum(np.asarray(mass.diagonal()), 1e-300)


def gaussian_curvature(V: Any, F: Any) -> np.ndarray:  # noqa: N803
    """(V,) pointwise Gaussian curvature: angle defect over the Voronoi area (1/r^2 on a
    sphere of radius r)."""
    verts, faces = check_triangle_mesh(V, F)
    return _igl().gaussian_curvature(verts, faces) / _voronoi_areas(verts, faces)


def mean_curvature(V: Any, F: Any) -> np.ndarray:  # noqa: N803
    """(V,) signed mean curvature from the cotangent Laplacian (1/r on a sphere of radius
    r with outward normals): H = -<M^-1 L x, n> / 2."""
    verts, faces = check_triangle_mesh(V, F)
    igl = _igl()
    lap = igl.cotmatrix(verts, faces) @ verts / _voronoi_areas(verts, faces)[:, None]
    normals = igl.per_vertex_normals(verts, faces)
    return -0.5 * np.einsum("ij,ij->i", lap, normals)


def heat_geodesic(V: Any, F: Any, sources: Any, t: float | None = None) -> np.ndarray:  # noqa: N803
    """(V,) approximate geodesic distance to the ``sources`` vertex ids (heat method).

    ``t`` is the heat time; libigl's default (mean edge length squared) when None.
    """
    verts, faces = check_triangle_mesh(V, F)
    src = as_indices("sources", np.atleast_1d(sources), (None,), verts.shape[0])
    if src.size == 0:
        raise ValueError("'sources' must name at least one vertex")
    igl = _igl()
    data = igl.HeatGeodesicsData()
    if t is None:
        igl.heat_geodesics_precompute(verts, faces, data)
    else:
        igl.heat_geodesics_precompute(verts, faces, float(t), data)
    return np.asarray(igl.heat_geodesics_solve(data, src))


def mesh_edges(F: Any, n_vertices: int) -> np.ndarray:  # noqa: N803
    """(E, 2) edges in SurfaceMesh's order (first appearance in the faces; lower id first)."""
    from ..structures.polygons import edges_from_halfedges, halfedges, read_faces

    return edges_from_halfedges(*halfedges(read_faces(F, n_vertices)))[0]


def exterior_derivative(V: Any, F: Any, f: Any) -> tuple[np.ndarray, np.ndarray]:  # noqa: N803
    """The 1-form df of a per-vertex function: ``f[j] - f[i]`` on every edge (i, j).

    Returns ``(values, orientations)`` on the edge list of a SurfaceMesh with these faces
    (:attr:`SurfaceMesh.edges`), oriented from the lower to the higher vertex id
    (orientations all True), as ``add_one_form_quantity(name, values, orientations)``
    takes them. Faces may be any polygons.
    """
    verts = as_array("V", V, (None, (2, 3)), np.float64)
    values = _per_vertex("f", f, verts.shape[0])
    edges = mesh_edges(F, verts.shape[0])
    form = values[edges[:, 1]] - values[edges[:, 0]]
    return form, np.ones(edges.shape[0], bool)


def _boundary(faces: np.ndarray) -> np.ndarray:
    loop = np.asarray(_igl().boundary_loop(faces), np.int64)
    if loop.size < 3:
        raise ValueError("'F' has no boundary; cut the surface open before parameterizing")
    return loop


def lscm(V: Any, F: Any) -> np.ndarray:  # noqa: N803
    """(V, 2) least-squares conformal UVs; two boundary vertices are pinned to (0, 0),
    (1, 0). The mesh needs a boundary."""
    verts, faces = check_triangle_mesh(V, F, manifold=True)
    loop = _boundary(faces)
    pinned = np.array([loop[0], loop[loop.size // 2]], np.int64)
    uv, _ = _igl().lscm(verts, faces, pinned, np.array([[0.0, 0.0], [1.0, 0.0]]))
    return np.asarray(uv)


def harmonic_parameterization(V: Any, F: Any) -> np.ndarray:  # noqa: N803
    """(V, 2) harmonic (Tutte-like) UVs: the boundary loop mapped to the unit circle."""
    verts, faces = check_triangle_mesh(V, F, manifold=True)
    igl = _igl()
    loop = _boundary(faces)
    circle = igl.map_vertices_to_circle(np.asfortranarray(verts), loop.astype(np.int32))
    return np.asarray(igl.harmonic(verts, faces, loop, np.ascontiguousarray(circle), 1))
