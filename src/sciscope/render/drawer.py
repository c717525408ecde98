"""Quantities that draw their own geometry (vector arrows, ...), beside their structure.

A quantity class marked ``draws_itself = True`` gets a drawer, registered per quantity class
like structure renderers are. The structure's renderer keeps one drawer per enabled such
quantity, syncs it after itself, and draws it in the same passes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import wgpu

from .class_table import ClassTable

if TYPE_CHECKING:
    from ..quantities.base import Quantity
    from .frame import FrameContext
    from .renderer import StructureRenderer

_DRAWERS = ClassTable("drawer")


#: class decorator: use this drawer for a quantity class and its subclasses
register_drawer = _DRAWERS.register


def drawer_class_for(quantity: Quantity) -> type:
    return _DRAWERS.lookup(quantity)


class QuantityDrawer:
    """Owns the GPU resources of one self-drawing quantity."""

    def __init__(self, frame: FrameContext, owner: StructureRenderer, quantity: Quantity):
        self.device: wgpu.GPUDevice = frame.device
        self.shared = frame.shared
        self.owner = owner
        self.quantity = quantity

    def sync(self, frame: FrameContext) -> None:
        raise NotImplementedError

    def draw(self, pass_kind: str, rpass: wgpu.GPURenderPassEncoder, frame: FrameContext):
        raise NotImplementedError

    def world_bounds(self, frame: FrameContext) -> tuple[np.ndarray, np.ndarray] | None:
        """(low, high) world corners of what this drawer draws where it reaches past its
        structure (the ground's shadow map must cover it), or None."""
        return None

    def release(self) -> None:
        for value in list(vars(self).values()):
            if isinstance(value, wgpu.GPUBuffer):
                value.destroy()


def sync_drawers(owner: StructureRenderer, frame: FrameContext,
                 on_new: Callable[[QuantityDrawer, FrameContext], None] | None = None,
                 on_synced: Callable[[QuantityDrawer, FrameContext], None] | None = None,
                 ) -> None:
    """Create, keep or drop the drawers of ``owner``'s enabled self-drawing quantities
    (``on_new(drawer, frame)`` is called for each new one before its first sync,
    ``on_synced(drawer, frame)`` right after it)."""
    live: dict[int, QuantityDrawer] = {}
    new = set()
    for q in owner.structure.quantities.values():
        if not getattr(q, "draws_itself", False) or not q.is_enabled():
            continue
        d = owner.drawers.get(id(q))
        if d is None or d.quantity is not q:
            d = drawer_class_for(q)(frame, owner, q)
            new.add(id(d))
            if on_new is not None:
                on_new(d, frame)
        live[id(q)] = d
    for key, d in owner.drawers.items():
        if live.get(key) is not d:
            d.release()
    owner.drawers = live
    for d in live.values():
        d.sync(frame)
        if on_synced is not None and id(d) in new:
            on_synced(d, frame)
