"""The one arrow drawer of every vector-like quantity, on any structure.

Anchors come from ``structure.element_positions(quantity.defined_on)`` and arrows from
``quantity.arrows``, so vector, tangent-vector and one-form quantities on point clouds,
meshes and curve networks all draw here. Both arrays live in storage buffers; the vertex
shader builds each arrow's bounding quad and the fragment shader ray-casts the arrow;
many opaque arrows are splatted by compute shaders instead (render/splat.py).
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..core.blas import affine
from ..core.bounds import column_min_max
from ..core.materials import material_constants
from ..quantities import VectorQuantity
from . import splat
from .device import get_device
from .drawer import QuantityDrawer, register_drawer
from .layout import VECTOR
from .renderer import build_pipeline
from .resources import (
    ALL_STAGES,
    create_uniform,
    sampler_entry,
    storage_entry,
    texture_entry,
    uniform_entry,
    write_storage,
)

#: storage-binding offsets must be multiples of 256 bytes; 64 anchors of 12 bytes are 768
ANCHOR_ALIGN = 64


def binding_limit() -> int:
    """Largest storage binding of the device, in bytes (128 MiB on lavapipe)."""
    return get_device().max_storage_binding


def anchor_chunks(n_anchors: int, copies: int, limit: int) -> list[tuple[int, int]]:
    """(first, count) anchor ranges whose arrows fit one storage binding each."""
    per = max(ANCHOR_ALIGN, (limit // (12 * copies)) // ANCHOR_ALIGN * ANCHOR_ALIGN)
    return [(a, min(per, n_anchors - a)) for a in range(0, n_anchors, per)]


@register_drawer(VectorQuantity)
class VectorDrawer(QuantityDrawer):
    """Arrows for one vector quantity: shaft and head, lit by the quantity's material."""

    shader = "vectors.wgsl"

    def __init__(self, frame, owner, quantity: VectorQuantity):
        super().__init__(frame, owner, quantity)
        self.group_layout = self.shared.bind_layout(
            "vectors",
            # The uniform and the arrays are also read by the splat passes and resolve.
            [uniform_entry(0, VECTOR, ALL_STAGES), texture_entry(1, "2d-array"),
             sampler_entry(2), storage_entry(3, ALL_STAGES), storage_entry(4, ALL_STAGES)],
        )
        self.uniform = create_uniform(self.device, VECTOR, f"{quantity.name} vectors")
        self.anchors: wgpu.GPUBuffer | None = None
        self.arrows: wgpu.GPUBuffer | None = None
        self.chunks: list[tuple[int, int]] = []
        self.bind_groups: list[wgpu.GPUBindGroup] = []
        self._anchors_version = -1
        self._arrows_version = -1
        self._bind_key = None
        self._baked = False
        self._bounds_key = None
        self._bounds = None
        self.stats = {"data_uploads": 0, "bind_group_builds": 0}

    def sync(self, frame) -> None:
        q: VectorQuantity = self.quantity
        structure = q.structure
        label = f"{structure.name}/{q.name}"
        if structure.data_version != self._anchors_version:
            anchors = np.ascontiguousarray(structure.element_positions(q.defined_on),
                                           dtype=np.float32)
            self.anchors = write_storage(self.device, self.anchors, anchors, f"{label} anchors")
            self._anchors_version = structure.data_version
            self.stats["data_uploads"] += 1
        if q.data_version != self._arrows_version:
            # GPU order (anchor, copy, xyz): one anchor's arrows stay together, so a chunk
            # of anchors is one contiguous range of both buffers.
            arrows = np.ascontiguousarray(np.swapaxes(q.arrows, 0, 1))
            self.arrows = write_storage(self.device, self.arrows, arrows, f"{label} arrows")
            self.chunks = anchor_chunks(arrows.shape[0], q.n_copies, binding_limit())
            self._arrows_version = q.data_version
            self.stats["data_uploads"] += 1
        self._write_uniform(frame)
        matcap = self._matcap()
        # The objects themselves, not ids: a dropped view's id can come back.
        bind_key = (self.anchors, self.arrows, matcap, tuple(self.chunks))
        if bind_key != self._bind_key:
            self.bind_groups = [self._bind_group(matcap, first, count)
                                for first, count in self.chunks]
            self._bind_key = bind_key
            self.stats["bind_group_builds"] += 1

    def _matcap(self):
        o = self.quantity.options
        # One color per draw: the four matcap layers can be blended once, on the CPU.
        count = self.quantity.arrows.shape[0] * self.quantity.arrows.shape[1]
        view, self._baked = self.shared.surface_matcap(o.material, o.color, count)
        return view

    def _bind_group(self, matcap, first: int, count: int) -> wgpu.GPUBindGroup:
        k = self.quantity.n_copies
        return self.device.create_bind_group(
            layout=self.group_layout,
            entries=[
                {"binding": 0, "resource": {"buffer": self.uniform}},
                {"binding": 1, "resource": matcap},
                {"binding": 2, "resource": self.shared.sampler},
                {"binding": 3, "resource": {"buffer": self.anchors, "offset": 12 * first,
                                            "size": 12 * count}},
                {"binding": 4, "resource": {"buffer": self.arrows, "offset": 12 * k * first,
                                            "size": 12 * k * count}},
            ],
        )

    def _write_uniform(self, frame) -> None:
        q: VectorQuantity = self.quantity
        o = q.options
        u = VECTOR.new()
        # Matrices go to WGSL column-major: numpy row-major data of the transpose.
        # Not premultiplied by the view: the ground passes draw it from other cameras.
        u["model"] = q.structure.options.transform.T
        u["color"] = (*o.color, 1.0)
        u["length_mult"] = q.length_factor(frame.length_scale)
        u["radius"] = o.radius.resolve(frame.length_scale)
        u["alpha"] = (q.structure.options.transparency
                      if frame.scene.options.transparency_mode != "none" else 1.0)
        u["copies"] = q.n_copies
        from .slice_plane import ignore_mask_of

        u["slice_ignore_mask"] = ignore_mask_of(frame.scene, q.structure)
        self.device.queue.write_buffer(self.uniform, 0, u.tobytes())

    def world_bounds(self, frame):
        q: VectorQuantity = self.quantity
        transform = q.structure.options.transform
        key = (self._anchors_version, self._arrows_version, q.length_factor(frame.length_scale),
               transform.tobytes())
        if key != self._bounds_key:
            anchors = np.asarray(q.structure.element_positions(q.defined_on), np.float64)
            tips = anchors[None] + q.length_factor(frame.length_scale) * q.arrows
            ends = np.concatenate([anchors, tips.reshape(-1, 3)])
            ends = affine(ends, transform)
            self._bounds = column_min_max(ends) if len(ends) else None
            self._bounds_key = key
        return self._bounds

    # --- splatting (render/splat.py) ------------------------------------------------------
    splat_shader = "vector_splat.wgsl"
    #: as the tubes' (render/curve_network.py)
    peel_splat = True

    @property
    def splat_name(self) -> str:
        return f"{self.quantity.structure.name}/{self.quantity.name}"

    def splat_elements(self) -> int:
        return int(self.quantity.arrows.shape[0] * self.quantity.arrows.shape[1])

    def can_splat(self, frame) -> bool:
        """Whether these (opaque) arrows may be splatted: many, in one binding."""
        return len(self.bind_groups) == 1 and splat.splat_wanted(self.splat_elements())

    def splat_constants(self, frame) -> dict:
        return {"SPLAT_ORTHO": frame.scene.camera.projection_mode == "orthographic"}

    def splat_groups(self) -> list[tuple]:
        # Group 2 is unused by the arrow shaders; the owner's quantity group fills it.
        return [(self.group_layout, self.bind_groups[0]),
                (self.shared.quantity_layout, self.owner.quantity.bind_group)]

    def scene_constants(self, frame) -> dict:
        """The override constants of these arrows' scene-pass draws (raster or splatted)."""
        return {**material_constants(self.quantity.options.material),
                "MATCAP_BAKED": self._baked}

    def draw(self, pass_kind: str, rpass, frame) -> None:
        if pass_kind not in ("opaque", "transparent") or not self.bind_groups:
            return
        q: VectorQuantity = self.quantity
        constants = self.scene_constants(frame)
        if splat.splatted(self, pass_kind, frame):
            frame.splats.draw(self, rpass, frame, constants)
            return
        pipeline = build_pipeline(
            frame, self.shader, [self.shared.camera_layout, self.group_layout], constants,
            transparent=pass_kind == "transparent",
        )
        rpass.set_pipeline(pipeline)
        rpass.set_bind_group(0, frame.camera_bind_group)
        k = q.n_copies
        rpass.set_index_buffer(self.shared.quad_indices(k * max(c for _, c in self.chunks)),
                               "uint32")
        for group, (_, count) in zip(self.bind_groups, self.chunks, strict=True):
            rpass.set_bind_group(1, group)
            rpass.draw_indexed(6 * k * count)
