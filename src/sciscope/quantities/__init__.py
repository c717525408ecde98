"""Quantities on structures: one class per kind, parameterized by where the values live."""

from .base import Quantity
from .color import ColorQuantity
from .distance import DistanceQuantity
from .parameterization import ParameterizationQuantity
from .scalar import ScalarQuantity
from .texture import TextureColorQuantity, TextureScalarQuantity
from .transparency import TransparencyQuantity
from .vector import OneFormQuantity, TangentVectorQuantity, VectorQuantity

__all__ = ["Quantity", "ScalarQuantity", "ColorQuantity", "VectorQuantity",
           "TangentVectorQuantity", "OneFormQuantity", "ParameterizationQuantity",
           "TextureScalarQuantity", "TextureColorQuantity", "DistanceQuantity",
           "TransparencyQuantity"]
