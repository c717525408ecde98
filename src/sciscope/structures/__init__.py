"""Structures: validated numpy data plus options. Nothing here touches the GPU."""

from .point_cloud import PointCloud
from .structure import Structure
from .surface_mesh import SurfaceMesh

__all__ = ["Structure", "PointCloud", "SurfaceMesh"]
