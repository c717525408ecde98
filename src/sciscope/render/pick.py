"""The pick pass and the decoding of its texels into structure elements.

Renderers draw their ``fs_pick`` variant into an rgba32uint target: (structure pick id,
element id, sub-element bits, depth bits); see shaders/snippets/pick.wgsl. The pass is
recorded only when a pick is asked for, scissored to the one pixel asked about, and that
one texel is read back. Ids are full 32-bit integers, so no element count below 2^32
needs a second pass or a palette of colors.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import wgpu

from ..structures.polygons import NO_EDGE
from .resources import TU, begin_cleared_pass

if TYPE_CHECKING:
    from ..structures.curve_network import CurveNetwork
    from ..structures.surface_mesh import SurfaceMesh
    from .frame import FrameContext
    from .renderer import StructureRenderer

PICK_FORMAT = "rgba32uint"
PICK_DEPTH_FORMAT = "depth32float"
#: a mesh pick within this barycentric distance of a corner selects the vertex (polyscope's
#: vertex pick radius), within EDGE_PICK_RADIUS of a side the edge; otherwise the face
VERTEX_PICK_RADIUS = 0.2
EDGE_PICK_RADIUS = 0.1


@dataclass
class PickSample:
    """One decoded texel: which renderer, which element, and where (view depth, -z)."""

    renderer: StructureRenderer
    element: int
    sub: int
    view_depth: float


class PickPass:
    """Owns the pick targets; renders the scene's pickable structures at one pixel."""

    def __init__(self, device: wgpu.GPUDevice):
        self.device = device
        self._targets: tuple[int, int, wgpu.GPUTexture, wgpu.GPUTexture] | None = None

    def _pick_targets(self, width: int, height: int):
        if self._targets is None or self._targets[:2] != (width, height):
            ids = self.device.create_texture(
                label="pick ids", size=(width, height, 1), format=PICK_FORMAT,
                usage=TU.RENDER_ATTACHMENT | TU.COPY_SRC,
            )
            depth = self.device.create_texture(
                label="pick depth", size=(width, height, 1), format=PICK_DEPTH_FORMAT,
                usage=TU.RENDER_ATTACHMENT,
            )
            self._targets = (width, height, ids, depth)
        return self._targets[2], self._targets[3]

    def run(self, frame: FrameContext, renderers: list[StructureRenderer], x: int,
            y: int) -> PickSample | None:
        """Draw ``renderers`` (pick ids already assigned) and read the texel at (x, y)."""
        ids, depth = self._pick_targets(frame.width, frame.height)
        encoder = self.device.create_command_encoder(label="pick")
        rpass = begin_cleared_pass(encoder, ids, depth, depth_store="discard")
        # Only the asked-for pixel runs fragment work (the targets keep the view's size,
        # so every shader sees the same viewport as in the scene pass).
        rpass.set_scissor_rect(x, y, 1, 1)
        for r in renderers:
            r.draw("pick", rpass, frame)
        rpass.end()
        self.device.queue.submit([encoder.finish()])
        data = self.device.queue.read_texture(
            {"texture": ids, "origin": (x, y, 0), "mip_level": 0},
            {"offset": 0, "bytes_per_row": 16, "rows_per_image": 1},
            (1, 1, 1),
        )
        texel = np.frombuffer(data, np.uint32)[:4]
        pick_id, element, sub = (int(v) for v in texel[:3])
        by_id = {r.pick_id: r for r in renderers}
        if pick_id not in by_id:
            return None
        view_depth = float(texel[3:4].view(np.float32)[0])
        return PickSample(by_id[pick_id], element, sub, view_depth)


def unpack_unorm16x2(bits: int) -> tuple[float, float]:
    """WGSL's ``unpack2x16unorm``: low half first."""
    return (bits & 0xFFFF) / 65535.0, (bits >> 16) / 65535.0


def mesh_pick(mesh: SurfaceMesh, tri: int, sub: int) -> tuple[int, dict]:
    """A triangle and barycentrics -> the vertex, edge or face picked, as polyscope does.

    ``local_index`` counts vertices, then faces, then edges (polyscope's pick ranges).
    The mesh's selection mode ('vertices_only', 'faces_only') restricts the kind.
    """
    b1, b2 = unpack_unorm16x2(sub)
    bary = np.array([max(0.0, 1.0 - b1 - b2), b1, b2])
    bary /= bary.sum()
    verts = mesh.triangle_vertices[tri]
    face = int(mesh.triangulation.face[tri])
    n_v, n_f = mesh.n_vertices(), mesh.n_faces()
    mode = getattr(mesh.options, "selection_mode", "auto")
    if mode == "faces_only":
        return n_v + face, {"element_type": "face", "index": face, "bary_coords": bary}
    k = int(np.argmax(bary))
    if mode == "vertices_only" or bary[k] >= 1.0 - VERTEX_PICK_RADIUS:
        index = int(verts[k])
        return index, {"element_type": "vertex", "index": index, "bary_coords": bary}
    # Distance to side (0,1) is bary[2], to (1,2) bary[0], to (2,0) bary[1]; interior
    # diagonals of triangulated polygons are no edges.
    side_dist = bary[[2, 0, 1]]
    real = mesh.triangulation.halfedge[tri] != NO_EDGE
    if real.any():
        s = int(np.argmin(np.where(real, side_dist, np.inf)))
        if side_dist[s] <= EDGE_PICK_RADIUS:
            edge = int(mesh.triangle_edges[tri, s])
            return n_v + n_f + edge, {"element_type": "edge", "index": edge,
                                      "bary_coords": bary}
    return n_v + face, {"element_type": "face", "index": face, "bary_coords": bary}


def curve_pick(curve: CurveNetwork, element: int, sub: int) -> tuple[int, dict]:
    """Element ids below E are edges (sub: f32 bits of t), the rest nodes (E + node).

    ``local_index`` counts nodes, then edges (polyscope's pick ranges).
    """
    n_edges, n_nodes = curve.n_edges(), curve.n_nodes()
    if element >= n_edges:
        node = element - n_edges
        return node, {"element_type": "node", "index": node}
    t = float(np.clip(np.array([sub], np.uint32).view(np.float32)[0], 0.0, 1.0))
    return n_nodes + element, {"element_type": "edge", "index": element, "t": t}
