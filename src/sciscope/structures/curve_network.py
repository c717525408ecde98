"""Curve networks: nodes joined by edges, drawn as tubes (or thin lines) with sphere joints."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.options import Scaled, option
from ..core.palette import next_unique_color
from ..core.typing import CurveRenderMode
from ..core.validation import as_indices, check_bool, check_enum, check_name
from .point_cloud import as_positions
from .radius import RadiusMethods
from .structure import Structure, StructureOptions

DEFAULT_CURVE_RADIUS = 0.005
EDGE_PATTERNS = ("line", "loop", "segments")


def read_edges(edges: Any, n_nodes: int) -> np.ndarray:
    """(E, 2) node indices, or 'line' / 'loop' / 'segments' -> (E, 2) uint32 edges.

    'line' joins consecutive nodes, 'loop' also joins the last to the first, 'segments'
    pairs (0, 1), (2, 3), ... and needs an even number of nodes (as polyscope does).
    """
    if isinstance(edges, str):
        if edges not in EDGE_PATTERNS:
            raise ValueError(f"'edges' must be an (E, 2) index array or one of "
                             f"{list(EDGE_PATTERNS)}, got {edges!r}")
        ids = np.arange(n_nodes, dtype=np.uint32)
        if edges == "segments":
            if n_nodes % 2:
                raise ValueError(f"'edges'='segments' needs an even number of nodes, "
                                 f"got {n_nodes}")
            return np.ascontiguousarray(ids.reshape(-1, 2))
        if edges == "line":
            return np.ascontiguousarray(np.stack([ids[:-1], ids[1:]], axis=1))
        return np.ascontiguousarray(np.stack([ids, np.roll(ids, -1)], axis=1))
    return as_indices("edges", edges, (None, 2), n_nodes, "node", np.uint32)


def incident_mean(edges: np.ndarray, n_nodes: int, edge_values: np.ndarray) -> np.ndarray:
    """Per node, the mean of ``edge_values`` (shape (E,) or (E, k)) over incident edges.

    NaN values are left out; a node without (finite) incident values gets NaN.
    """
    vals = np.asarray(edge_values, dtype=np.float64)
    flat = vals.reshape(vals.shape[0], -1)
    ok = np.isfinite(flat).all(axis=1)
    ends = np.concatenate([edges[ok, 0], edges[ok, 1]])
    both = np.concatenate([flat[ok], flat[ok]])
    counts = np.bincount(ends, minlength=n_nodes).astype(np.float64)
    sums = np.stack([np.bincount(ends, weights=both[:, k], minlength=n_nodes)
                     for k in range(flat.shape[1])], axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = sums / counts[:, None]
    return out.reshape((n_nodes,) + vals.shape[1:]).astype(np.float32)


@dataclass(eq=False, repr=False)
class CurveNetworkOptions(StructureOptions):
    """Options of a curve network."""

    color: tuple[float, float, float] = option((0.5, 0.5, 0.5), doc="base color")
    radius: Scaled = option(Scaled(DEFAULT_CURVE_RADIUS), doc="tube radius")
    render_mode: str = option("tube", tier="pipeline",
                              doc="'tube' (shaded tubes and joints) or 'line' (1.5 px lines)")
    node_radius_quantity: str | None = option(None, tier="pipeline",
                                              doc="node scalar giving node radii")
    edge_radius_quantity: str | None = option(None, tier="pipeline",
                                              doc="edge scalar giving edge radii")
    node_radius_autoscale: bool = option(True, doc="scale node radii to max = radius")
    edge_radius_autoscale: bool = option(True, doc="scale edge radii to max = radius")


class CurveNetwork(RadiusMethods, Structure):
    """Nodes joined by edges, drawn as ray-cast tubes with a sphere at every node."""

    type_name = "Curve Network"
    default_location = "nodes"
    locations = ("nodes", "edges")
    transparency_locations = ("nodes", "edges")

    def __init__(self, name: str, nodes: Any, edges: Any, **options: Any):
        check_name("name", name)
        pts = as_positions("nodes", nodes)
        edge_arr = read_edges(edges, pts.shape[0])
        pts.setflags(write=False)
        edge_arr.setflags(write=False)
        self.nodes = pts
        self.edges = edge_arr
        super().__init__(name, CurveNetworkOptions())
        self._apply_kwargs(options, "register_curve_network")
        # Taken only once the options are valid, so a rejected call leaves the sequence.
        self.options.set_passive("color", next_unique_color())

    # --- elements ---------------------------------------------------------------------
    def element_count(self, location: str) -> int:
        return int(self.nodes.shape[0] if location == "nodes" else self.edges.shape[0])

    def object_positions(self) -> np.ndarray:
        return self.nodes

    def element_positions(self, location: str) -> np.ndarray:
        """Node positions, or edge midpoints, in object space."""
        if location == "nodes":
            return self.nodes
        if location == "edges":
            e = self.edges
            return (0.5 * (self.nodes[e[:, 0]] + self.nodes[e[:, 1]])).astype(np.float32)
        return super().element_positions(location)

    def n_nodes(self) -> int:
        """Number of nodes."""
        return int(self.nodes.shape[0])

    def n_edges(self) -> int:
        """Number of edges."""
        return int(self.edges.shape[0])

    def update_node_positions(self, nodes: Any) -> None:
        """Move the nodes (same count, (N, 3) or (N, 2)); written into the existing buffer."""
        pts = as_positions("nodes", nodes, count=self.nodes.shape[0])
        pts.setflags(write=False)
        self.nodes = pts
        self.data_version += 1

    # --- options ----------------------------------------------------------------------
    def set_render_mode(self, mode: str) -> None:
        """'tube' (default) or 'line': unshaded lines 1.5 px wide, no joints (sciscope only)."""
        self.options.set("render_mode", check_enum("mode", mode, CurveRenderMode))

    def get_render_mode(self) -> str:
        """'tube' or 'line'."""
        return self.options.render_mode

    def add_scalar_quantity(self, name: str, values: Any, defined_on: str = "nodes",
                            datatype: str = "standard", **options: Any):
        """Add (or replace) a scalar on 'nodes' (interpolated along edges) or 'edges' (flat)."""
        return super().add_scalar_quantity(name, values, defined_on, datatype, **options)

    def add_color_quantity(self, name: str, values: Any, defined_on: str = "nodes",
                           **options: Any):
        """Add (or replace) an (n, 3|4) color on 'nodes' or 'edges'."""
        return super().add_color_quantity(name, values, defined_on, **options)

    # --- variable radius ----------------------------------------------------------------
    def _radius_source(self, quantity_name: str, location: str) -> None:
        q = self.get_quantity(quantity_name)
        if q.kind != "scalar" or q.defined_on != location:
            raise ValueError(f"'quantity_name' {quantity_name!r} is not a scalar quantity "
                             f"on {location}")

    def set_node_radius_quantity(self, quantity_name: str, autoscale: bool = True) -> None:
        """Size nodes by a node scalar; edges taper between their two node radii.

        Negative values count as 0. With ``autoscale`` the largest value becomes the
        structure radius; without, values are world-space radii.
        """
        self._radius_source(quantity_name, "nodes")
        self.options.set("node_radius_autoscale", check_bool("autoscale", autoscale))
        self.options.set("node_radius_quantity", quantity_name)

    def set_edge_radius_quantity(self, quantity_name: str, autoscale: bool = True) -> None:
        """Size each edge by an edge scalar (one radius per edge).

        Without a node radius quantity, a node gets the mean radius of its edges.
        """
        self._radius_source(quantity_name, "edges")
        self.options.set("edge_radius_autoscale", check_bool("autoscale", autoscale))
        self.options.set("edge_radius_quantity", quantity_name)

    def clear_node_radius_quantity(self) -> None:
        """Go back to the constant radius for nodes."""
        self.options.set("node_radius_quantity", None)

    def clear_edge_radius_quantity(self) -> None:
        """Go back to the constant radius for edges."""
        self.options.set("edge_radius_quantity", None)

    def _scaled_radii(self, name: str | None, location: str, autoscale: bool,
                      length_scale: float) -> np.ndarray | None:
        q = self._quantities.get(name) if name is not None else None
        # A radius quantity replaced under its name by another kind no longer sizes anything.
        if q is None or q.kind != "scalar" or q.defined_on != location:
            return None
        vals = np.clip(np.nan_to_num(q.values, nan=0.0), 0.0, None)
        vals = vals.astype(np.float32)
        if not autoscale:
            return vals
        top = float(vals.max()) if vals.size else 0.0
        base = self.options.radius.resolve(length_scale)
        return vals * np.float32(base / top) if top > 0 else np.full_like(vals, base)

    def edge_radii(self, length_scale: float) -> np.ndarray | None:
        """(E,) world-space edge radii when an edge radius quantity is set, else None."""
        o = self.options
        return self._scaled_radii(o.edge_radius_quantity, "edges", o.edge_radius_autoscale,
                                  length_scale)

    def node_radii(self, length_scale: float) -> np.ndarray | None:
        """(N,) world-space node radii when any radius quantity is set, else None."""
        o = self.options
        radii = self._scaled_radii(o.node_radius_quantity, "nodes", o.node_radius_autoscale,
                                   length_scale)
        if radii is not None:
            return radii
        edge = self.edge_radii(length_scale)
        if edge is None:
            return None
        mean = incident_mean(self.edges, self.n_nodes(), edge)
        # An isolated node has no edges to average: it keeps the structure radius.
        return np.where(np.isfinite(mean), mean, o.radius.resolve(length_scale)).astype(
            np.float32)

    def remove_quantity(self, name: str, error_if_absent: bool = False) -> None:
        if name == self.options.node_radius_quantity:
            self.clear_node_radius_quantity()
        if name == self.options.edge_radius_quantity:
            self.clear_edge_radius_quantity()
        super().remove_quantity(name, error_if_absent)

    def remove_all_quantities(self) -> None:
        self.clear_node_radius_quantity()
        self.clear_edge_radius_quantity()
        super().remove_all_quantities()


__all__ = ["CurveNetwork", "CurveNetworkOptions", "read_edges", "incident_mean"]
