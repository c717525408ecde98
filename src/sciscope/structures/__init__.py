"""Structures: validated numpy data plus options. Nothing here touches the GPU."""

from .camera_view import CameraView
from .curve_network import CurveNetwork
from .mesh_vectors import tangent_basis
from .point_cloud import PointCloud
from .structure import Structure
from .surface_mesh import SurfaceMesh
from .volume_grid import VolumeGrid
from .volume_mesh import VolumeMesh

__all__ = ["Structure", "CameraView", "PointCloud", "SurfaceMesh", "CurveNetwork", "VolumeMesh",
           "VolumeGrid", "tangent_basis"]
