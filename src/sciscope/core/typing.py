"""Type aliases shared by the public API."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

Vec3 = Union[Sequence[float], NDArray[np.floating]]  # noqa: UP007 (runtime alias, py3.10)
Color3 = Union[Sequence[float], NDArray[np.floating]]  # noqa: UP007

ScalarDataType = Literal["standard", "symmetric", "magnitude", "categorical"]
IsolineStyle = Literal["stripe", "contour"]
PointRenderMode = Literal["sphere", "quad"]
CurveRenderMode = Literal["tube", "line"]
BackFacePolicy = Literal["identical", "different", "custom", "cull"]
ProjectionMode = Literal["perspective", "orthographic"]
UpDir = Literal["x_up", "neg_x_up", "y_up", "neg_y_up", "z_up", "neg_z_up"]
FrontDir = Literal["x_front", "neg_x_front", "y_front", "neg_y_front", "z_front", "neg_z_front"]
GroundPlaneMode = Literal["none", "tile", "tile_reflection", "shadow_only"]
GroundPlaneHeightMode = Literal["automatic", "manual"]
TransparencyMode = Literal["none", "simple", "pretty"]
VectorType = Literal["standard", "ambient"]
ParamVizStyle = Literal["checker", "checker_islands", "grid", "local_check", "local_rad"]
ParamCoordsType = Literal["unit", "world"]
ImageOrigin = Literal["upper_left", "lower_left"]
FilterMode = Literal["linear", "nearest"]

__all__ = [
    "ArrayLike",
    "NDArray",
    "Vec3",
    "Color3",
    "ScalarDataType",
    "IsolineStyle",
    "PointRenderMode",
    "CurveRenderMode",
    "BackFacePolicy",
    "ProjectionMode",
    "UpDir",
    "FrontDir",
    "GroundPlaneMode",
    "GroundPlaneHeightMode",
    "TransparencyMode",
    "ParamVizStyle",
    "ParamCoordsType",
    "ImageOrigin",
    "FilterMode",
    "VectorType",
]
