"""Quantities on structures: one class per kind, parameterized by where the values live."""

from .base import Quantity
from .color import ColorQuantity
from .scalar import ScalarQuantity

__all__ = ["Quantity", "ScalarQuantity", "ColorQuantity"]
