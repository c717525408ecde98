"""trimesh objects -> structures: Trimesh, PointCloud, Path2D/Path3D and Scene."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .. import _registration as reg
from ._quantities import add_array, add_arrays


def trimesh_name(obj: Any) -> str | None:
    """The name trimesh keeps in ``metadata`` ('name', else the loaded file's stem)."""
    meta = getattr(obj, "metadata", None) or {}
    for key in ("name", "file_name"):
        value = meta.get(key)
        if isinstance(value, str) and value:
            return Path(value).stem if key == "file_name" else value
    return None


def convert_trimesh(mesh: Any, name: str, options: dict):
    """Trimesh -> SurfaceMesh with colors, UVs and vertex/face attributes as quantities.

    Vertex or face colors become the enabled color quantity 'colors'; texture UVs the
    parameterization 'uv'; ``vertex_attributes`` / ``face_attributes`` go by shape.
    """
    sm = reg.register_surface_mesh(name, np.asarray(mesh.vertices), np.asarray(mesh.faces),
                                   **options)
    visual = getattr(mesh, "visual", None)
    kind = getattr(visual, "kind", None)
    if kind == "vertex":
        sm.add_color_quantity("colors", np.asarray(visual.vertex_colors, np.uint8),
                              defined_on="vertices", enabled=True)
    elif kind == "face":
        sm.add_color_quantity("colors", np.asarray(visual.face_colors, np.uint8),
                              defined_on="faces", enabled=True)
    elif kind == "texture" and getattr(visual, "uv", None) is not None:
        uv = np.asarray(visual.uv, np.float64)
        if uv.shape == (sm.n_vertices(), 2):
            sm.add_parameterization_quantity("uv", uv, defined_on="vertices")
    add_arrays(sm, _numeric(mesh.vertex_attributes), "vertices")
    add_arrays(sm, _numeric(mesh.face_attributes), "faces")
    return sm


def _numeric(attributes: Any) -> dict:
    # trimesh keeps its own 'color' bookkeeping in the attributes of some loaders.
    return {k: v for k, v in dict(attributes).items()
            if isinstance(v, np.ndarray) and v.dtype.kind in "biuf"}


def convert_point_cloud(cloud: Any, name: str, options: dict):
    """trimesh.PointCloud -> PointCloud with its colors (if any) as 'colors'."""
    pc = reg.register_point_cloud(name, np.asarray(cloud.vertices), **options)
    colors = np.asarray(cloud.colors)
    if colors.shape[:1] == (pc.n_points(),) and colors.ndim == 2:
        add_array(pc, "colors", colors.astype(np.uint8), "points", enabled=True)
    return pc


def path_arrays(path: Any) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and (E, 2) edges of a trimesh Path: lines by their points, curves discretized."""
    nodes = [np.asarray(path.vertices, np.float64)]
    count = nodes[0].shape[0]
    edges = []
    for entity in path.entities:
        if type(entity).__name__ == "Line":
            pts = np.asarray(entity.points, np.int64)
        else:  # arcs, beziers, b-splines: their polyline, appended as new nodes
            discrete = np.asarray(entity.discrete(path.vertices), np.float64)
            nodes.append(discrete)
            pts = np.arange(count, count + discrete.shape[0])
            count += discrete.shape[0]
        if pts.size >= 2:
            edges.append(np.stack([pts[:-1], pts[1:]], axis=1))
    e = np.concatenate(edges) if edges else np.zeros((0, 2), np.int64)
    return np.concatenate(nodes), e


def convert_path(path: Any, name: str, options: dict):
    """trimesh Path2D / Path3D -> CurveNetwork (one edge per polyline segment)."""
    nodes, edges = path_arrays(path)
    return reg.register_curve_network(name, nodes, edges, **options)


def convert_scene(scene: Any, name: str | None, options: dict, register_one):
    """trimesh.Scene -> a Group of its node structures, each placed by its node's world
    transform; ``group.child_structures()`` lists them.

    The group is named ``name`` (default: the scene's metadata name or 'Scene n'); the
    structures ``'<group>/<node>'``.
    """
    from ._volume import build_group, unique_group_name

    if name is None:
        name = unique_group_name(trimesh_name(scene) or "Scene 1")
    items = []
    for node in scene.graph.nodes_geometry:
        transform, geom_name = scene.graph[node]
        geometry = scene.geometry.get(geom_name)
        if geometry is not None:
            items.append((str(node), (geometry, np.asarray(transform, np.float64))))

    def one(item, full: str):
        geometry, transform = item
        struct = register_one(geometry, full, options)
        struct.set_transform(transform)
        return struct

    return build_group(name, items, one)
