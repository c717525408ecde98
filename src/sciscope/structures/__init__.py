"""Structures: validated numpy data plus options. Nothing here touches the GPU."""

from .curve_network import CurveNetwork
from .mesh_vectors import tangent_basis
from .point_cloud import PointCloud
from .structure import Structure
from .surface_mesh import SurfaceMesh
from .volume_mesh import VolumeMesh

__all__ = ["Structure", "PointCloud", "SurfaceMesh", "CurveNetwork", "VolumeMesh", "tangent_basis"]
