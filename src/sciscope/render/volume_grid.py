"""Volume grid renderer: gridcubes generated on the GPU from the dims, and isosurfaces.

The cubes need no per-cell data on the CPU: the shader derives every quad from a 12-float
description of the grid (dims, bounds, shrink). With cubes at full size only the grid's
outer boundary can be seen, so its six sides are drawn as one quad each and the fragment
finds the cell it lies on (a CPU rasterizer then sets up 12 triangles instead of two per
boundary cell face); shrunk cubes draw all six faces of every cell.

An enabled node scalar with its isosurface shown adds a triangle mesh, drawn by an
internal (unregistered) SurfaceMesh and its renderer, so the mesh path exists once.
"""

from __future__ import annotations

import numpy as np

from ..core import palette
from ..structures.surface_mesh import SurfaceMesh
from ..structures.volume_grid import VolumeGrid, VolumeGridScalarQuantity
from .layout import STRUCTURE
from .renderer import StructureRenderer, register_renderer
from .resources import sampler_entry, storage_entry, texture_entry, uniform_entry, write_storage
from .surface_mesh import SurfaceMeshRenderer

LOCATION_CODES = {"nodes": 0, "cells": 1}


def _isosurface_mesh(grid: VolumeGrid, q: VolumeGridScalarQuantity) -> SurfaceMesh | None:
    V, F = q.isosurface()
    if F.shape[0] == 0:
        return None
    # An internal drawer must not take a default color from the user's sequence.
    saved = palette._counter["i"]
    try:
        mesh = SurfaceMesh(f"{grid.name} {q.name} isosurface", V, F)
    finally:
        palette._counter["i"] = saved
    return mesh


class _IsosurfaceRenderer(SurfaceMeshRenderer):
    """The isosurface's mesh drawer: cut by the grid's slice planes unless the quantity's
    ``slice_planes_affect_isosurface`` is off."""

    def __init__(self, frame, mesh: SurfaceMesh, owner: VolumeGridRenderer):
        super().__init__(frame, mesh)
        self.owner = owner

    def slice_ignore_mask(self, frame) -> int:
        q = self.owner.shown_quantity()
        if q is not None and not q.slice_planes_affect_isosurface:
            return 0xFFFFFFFF
        return self.owner.slice_ignore_mask(frame)


@register_renderer(VolumeGrid)
class VolumeGridRenderer(StructureRenderer):
    shader = "volume_grid.wgsl"
    passes = ("opaque", "transparent", "pick")

    def __init__(self, frame, structure: VolumeGrid):
        super().__init__(frame, structure)
        self.group_layout = self.shared.bind_layout(
            "volume grid",
            [uniform_entry(0, STRUCTURE), texture_entry(1, "2d-array"), sampler_entry(2),
             storage_entry(3)],
        )
        self.grid_buf = None
        self._grid_bytes = b""
        self._iso_key = None
        self.iso_renderer: _IsosurfaceRenderer | None = None

    def _gridcube_quantity(self):
        q = self.shown_quantity()
        if isinstance(q, VolumeGridScalarQuantity) and not q.gridcube_viz_enabled:
            return None
        return q

    def _cubes_shown(self) -> bool:
        q = self.shown_quantity()
        return not (isinstance(q, VolumeGridScalarQuantity) and not q.gridcube_viz_enabled)

    def _whole_sides(self) -> bool:
        """The layout: the boundary's six sides (full-size cubes), else every face of
        every shrunk cube (volume_grid.wgsl SIDES)."""
        return self.structure.options.cube_size_factor <= 0.0

    def n_quads(self) -> int:
        if self._whole_sides():
            return 6
        cx, cy, cz = (int(c) for c in self.structure.cell_dims)
        return 6 * cx * cy * cz

    def _quad_ranges(self, pass_kind: str, frame) -> list[tuple[int, int]]:
        """(first quad, count) runs to draw: of the boundary layout, only the sides that
        face the scene camera, when nothing behind them can show (opaque, seen from
        outside the box, no slice plane cutting it open)."""
        grid: VolumeGrid = self.structure
        everything = [(0, self.n_quads())]
        if (not self._whole_sides() or pass_kind == "transparent"
                or not frame.main_view or frame.scene.slice_planes.active_planes()):
            return everything
        cam = frame.scene.camera
        to_object = np.linalg.inv(grid.options.transform)
        low, high = np.asarray(grid.bound_low, float), np.asarray(grid.bound_high, float)
        if cam.projection_mode == "orthographic":
            look = to_object[:3, :3] @ cam.look_dir
            outside = [(look[a] > 0.0, look[a] < 0.0) for a in range(3)]
        else:
            eye = (to_object @ np.append(cam.position, 1.0))[:3]
            if np.all((eye > low) & (eye < high)):
                return everything
            outside = [(eye[a] < low[a], eye[a] > high[a]) for a in range(3)]
        return [(2 * a + side, 1) for a in range(3) for side in range(2) if outside[a][side]]

    def sync(self, frame) -> None:
        grid: VolumeGrid = self.structure
        o = grid.options
        desc = np.array([*grid.node_dims, 0.0, *grid.bound_low, o.cube_size_factor,
                         *grid.bound_high, 0.0], np.float32)
        if desc.tobytes() != self._grid_bytes:
            self.grid_buf = write_storage(self.device, self.grid_buf, desc, f"{grid.name} grid")
            self._grid_bytes = desc.tobytes()
            self.stats["data_uploads"] += 1
        q = self.shown_quantity() if self._cubes_shown() else None
        self.quantity.sync(q, frame.length_scale)
        self.write_structure_uniform(
            frame,
            color=(*o.color, 1.0),
            edge_color=(*o.edge_color, 1.0),
            edge_width=o.edge_width * max(1, frame.scene.options.ssaa_factor),
            element_count=grid.n_cells(),
        )
        matcap = self.shared.matcap_view(o.material)
        self.bind_structure_group(matcap, [self.grid_buf])
        self._sync_isosurface(frame)

    def _sync_isosurface(self, frame) -> None:
        grid: VolumeGrid = self.structure
        q = self.shown_quantity()
        shown = (isinstance(q, VolumeGridScalarQuantity) and q.defined_on == "nodes"
                 and q.isosurface_viz_enabled)
        key = (q, q.data_version, q.isosurface_level) if shown else None
        if key != self._iso_key:
            if self.iso_renderer is not None:
                self.iso_renderer.release()
                self.iso_renderer = None
            mesh = _isosurface_mesh(grid, q) if shown else None
            if mesh is not None:
                self.iso_renderer = _IsosurfaceRenderer(frame, mesh, self)
            self._iso_key = key
        if self.iso_renderer is not None:
            mesh = self.iso_renderer.structure
            mesh.options.set("color", q.isosurface_color)
            for field in ("transform", "material", "transparency"):
                mesh.options.set(field, getattr(grid.options, field))
            self.iso_renderer.sync(frame)

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        grid: VolumeGrid = self.structure
        cd = grid.cell_dims
        ijk = (element % cd[0], (element // cd[0]) % cd[1], element // (cd[0] * cd[1]))
        return element, {"element_type": "cell", "index": element,
                         "cell_index": tuple(int(i) for i in ijk)}

    def _cube_constants(self) -> dict:
        constants = self.base_constants()
        q = self._gridcube_quantity()
        if q is None or not isinstance(q, VolumeGridScalarQuantity):
            constants["QUANTITY_KIND"] = 0
        constants["QUANTITY_LOCATION"] = LOCATION_CODES.get(q.defined_on, 0) if q else 0
        constants["WIREFRAME"] = self.structure.options.edge_width > 0
        constants["SIDES"] = self._whole_sides()
        return constants

    def first_draw_constants(self, frame) -> list[dict]:
        """The cubes' draw, where the grid shows them opaque."""
        return [self._cube_constants()] if self._cubes_shown() and not self.is_transparent() \
            else []

    def draw(self, pass_kind: str, rpass, frame) -> None:
        if self._cubes_shown():
            self.begin_direct_draws(pass_kind, rpass, frame, self._cube_constants())
            rpass.set_bind_group(1, self.bind_group)
            rpass.set_bind_group(2, self.quantity.bind_group)
            for first, count in self._quad_ranges(pass_kind, frame):
                rpass.draw(6 * count, 1, 6 * first)
        # The isosurface is not pickable (its triangles are not grid elements).
        if self.iso_renderer is not None and pass_kind != "pick":
            self.iso_renderer.draw(pass_kind, rpass, frame)

    def release(self) -> None:
        if self.iso_renderer is not None:
            self.iso_renderer.release()
            self.iso_renderer = None
        super().release()
