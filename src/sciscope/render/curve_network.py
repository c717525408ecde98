"""Curve network renderer: tube and sphere impostors (or thin lines) pulled from the edge list.

The GPU holds the node positions and the (E, 2) edge list; every quad is built in the vertex
shader, so nothing is expanded per edge on the CPU and a frame costs no CPU work beyond the
uniforms. Radii and edge-quantity node means are uploaded only when their inputs change.
Big opaque tube networks are splatted by compute shaders instead (render/splat.py).
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..structures.curve_network import CurveNetwork, incident_mean
from . import splat
from .layout import STRUCTURE
from .pick import curve_pick
from .renderer import StructureRenderer, register_renderer
from .resources import (
    ALL_STAGES,
    sampler_entry,
    storage_entry,
    texture_entry,
    uniform_entry,
    write_storage,
)

LOCATION_CODES = {"nodes": 0, "edges": 1}
#: width of 'line' mode lines, in pixels of the final image
LINE_WIDTH_PX = 1.5
BUFFERS = ("positions", "edges", "node_radii", "edge_radii", "node_values")


class _AlphaUpload:
    """What the alpha buffer holds for an edge transparency quantity: the E edge opacities,
    then per node their mean over its incident edges (1 for a node without edges), which
    the node spheres show."""

    def __init__(self, cn: CurveNetwork, q):
        means = incident_mean(cn.edges, cn.n_nodes(), q.values)
        self.values = np.concatenate([q.values, np.nan_to_num(means, nan=1.0)])
        self.data_version = q.data_version


@register_renderer(CurveNetwork)
class CurveNetworkRenderer(StructureRenderer):
    shader = "curve_network.wgsl"
    passes = ("opaque", "transparent", "pick")
    alpha_location_codes = LOCATION_CODES

    def __init__(self, frame, structure: CurveNetwork):
        super().__init__(frame, structure)
        self.group_layout = self.shared.bind_layout(
            "curve network",
            # The uniform and the buffers are also read by the splat passes.
            [uniform_entry(0, STRUCTURE, ALL_STAGES), texture_entry(1, "2d-array"),
             sampler_entry(2)]
            + [storage_entry(b, ALL_STAGES) for b in range(3, 3 + len(BUFFERS))],
        )
        self._matcap_baked = False
        self.buffers: dict[str, wgpu.GPUBuffer] = dict.fromkeys(BUFFERS, self.shared.no_storage)
        self.buffers["edges"] = write_storage(self.device, None, structure.edges,
                                              f"{structure.name} edges")
        self._data_version = -1
        self._radii_key = None
        self._has_radii = (False, False)
        self._largest_radius = 0.0  # of the radii uploaded and the uniform one
        self._node_values_key = None
        self._alpha = (None, None)  # (key, what the alpha buffer holds)

    def _write(self, key: str, data: np.ndarray) -> None:
        self.buffers[key] = write_storage(self.device, self.buffers[key], data,
                                          f"{self.structure.name} {key}")

    def _sync_radii(self, frame) -> None:
        cn: CurveNetwork = self.structure
        o = cn.options
        versions = tuple(
            cn.quantities[n].data_version if n in cn.quantities else -1
            for n in (o.node_radius_quantity, o.edge_radius_quantity)
        )
        key = (o.node_radius_quantity, o.edge_radius_quantity, versions, o.radius,
               o.node_radius_autoscale, o.edge_radius_autoscale, frame.length_scale,
               cn.quantity_version)
        if key == self._radii_key:
            return
        node, edge = cn.node_radii(frame.length_scale), cn.edge_radii(frame.length_scale)
        for name, radii in (("node_radii", node), ("edge_radii", edge)):
            if radii is not None:
                self._write(name, radii)
        self._has_radii = (node is not None, edge is not None)
        self._radii_key = key
        self._largest_radius = max([cn.options.radius.resolve(frame.length_scale)] +
                                   [float(r.max()) for r in (node, edge)
                                    if r is not None and r.size])

    def _sync_node_values(self, q) -> None:
        """Node spheres show an edge quantity as the mean over their incident edges."""
        if q is None or q.defined_on != "edges":
            return
        cn: CurveNetwork = self.structure
        key = (q, q.data_version, cn.options.color)
        if key != self._node_values_key:
            values = incident_mean(cn.edges, cn.n_nodes(), q.values)
            if values.ndim == 2:
                # A node without edges has no color to average: it shows the base color.
                values[np.isnan(values).any(axis=1)] = (*cn.options.color, 1.0)
            self._write("node_values", values)
            self._node_values_key = key

    def _alpha_upload(self):
        q = self.alpha_quantity()
        if q is None or q.defined_on == "nodes":
            return q
        cn: CurveNetwork = self.structure
        key = (q, q.data_version, cn.data_version)
        if key != self._alpha[0]:
            self._alpha = (key, _AlphaUpload(cn, q))
        return self._alpha[1]

    def sync(self, frame) -> None:
        cn: CurveNetwork = self.structure
        if cn.data_version != self._data_version:
            self._write("positions", cn.nodes)
            self._data_version = cn.data_version
            self.stats["data_uploads"] += 1
        self._sync_radii(frame)
        q = self.shown_quantity()
        self._sync_node_values(q)
        self.quantity.sync(q, frame.length_scale, alpha=self._alpha_upload())
        self.write_structure_uniform(
            frame,
            color=(*cn.options.color, 1.0),
            radius=cn.options.radius.resolve(frame.length_scale),
            edge_width=LINE_WIDTH_PX * max(1, frame.scene.options.ssaa_factor),
            element_count=cn.n_edges(),
        )
        matcap, self._matcap_baked = self.shared.surface_matcap(*self._matcap_arguments(q))
        self.bind_structure_group(matcap, [self.buffers[k] for k in BUFFERS])

    def _matcap_arguments(self, shown) -> tuple:
        """surface_matcap's arguments with ``shown`` the shown quantity (or None)."""
        cn: CurveNetwork = self.structure
        # Without a quantity one color lights every tube: its matcap is blended once.
        color = cn.options.color if shown is None else None
        return cn.options.material, color, self.splat_elements()

    def first_draw_constants(self, frame) -> list[dict]:
        """The edge and node draws of rasterized opaque tubes without radius quantities (a
        splatted network's pipelines start after its sync: Splats.prefetch)."""
        o = self.structure.options
        if self.is_transparent() or self.can_splat(frame) or \
                o.node_radius_quantity is not None or o.edge_radius_quantity is not None:
            return []
        self._matcap_baked = self.shared.matcap_baked(
            *self._matcap_arguments(self.shown_quantity()))
        return [constants for constants, _, _ in self._raster_draws(self.scene_constants(frame))]

    def drawn_margin(self, frame) -> float:
        """The largest tube radius (a tube and its joints reach that far past the nodes)."""
        return max(self._largest_radius, 0.0)

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        return curve_pick(self.structure, element, sub)

    splat_shader = "curve_splat.wgsl"
    #: its resolve writes the depths of the splat's hits (splat_resolve_depth), so that
    #: the layers of 'pretty' transparency can be splatted too
    peel_splat = True

    def splat_elements(self) -> int:
        return self.structure.n_edges() + self.structure.n_nodes()

    def can_splat(self, frame) -> bool:
        """Whether these (opaque) tubes may be splatted in the scene pass (render/splat.py)."""
        return (self.structure.options.render_mode != "line"
                and splat.splat_wanted(self.splat_elements()))

    def splat_constants(self, frame) -> dict:
        node, edge = self._has_radii
        return {"NODE_RADII": node, "EDGE_RADII": edge,
                "SPLAT_ORTHO": frame.scene.camera.projection_mode == "orthographic"}

    def scene_constants(self, frame) -> dict:
        """The override constants of this network's scene-pass draws (raster or splatted)."""
        q = self.shown_quantity()
        constants = self.base_constants()
        constants["QUANTITY_LOCATION"] = LOCATION_CODES.get(q.defined_on, 0) if q else 0
        constants["NODE_RADII"], constants["EDGE_RADII"] = self._has_radii
        constants["LINE_MODE"] = self.structure.options.render_mode == "line"
        constants["MATCAP_BAKED"] = self._matcap_baked
        return constants

    def draw(self, pass_kind: str, rpass, frame) -> None:
        cn: CurveNetwork = self.structure
        line = cn.options.render_mode == "line"
        if cn.n_edges() + (0 if line else cn.n_nodes()) == 0:
            return
        constants = self.scene_constants(frame)
        if splat.splatted(self, pass_kind, frame):
            frame.splats.draw(self, rpass, frame, constants)
            return
        for draw_constants, vertices, first in self._raster_draws(constants):
            self.draw_structure(pass_kind, rpass, frame, draw_constants, vertices,
                                first_vertex=first)

    def _raster_draws(self, constants: dict) -> list[tuple[dict, int, int]]:
        """(constants, vertices, first vertex) of the edge and node draws. Edges: a quad (6
        vertices) each; node spheres: one triangle around the disc. No instancing: the
        vertex index tells the element (see curve_network.wgsl)."""
        cn: CurveNetwork = self.structure
        draws = []
        if cn.n_edges():
            draws.append(({**constants, "ELEMENTS": 1}, 6 * cn.n_edges(), 0))
        if cn.options.render_mode != "line" and cn.n_nodes():
            draws.append(({**constants, "ELEMENTS": 2}, 3 * cn.n_nodes(), 6 * cn.n_edges()))
        return draws

    def release(self) -> None:
        self.destroy_owned(self.buffers.values())
        super().release()
