"""Surface mesh renderer: triangles that pull every attribute by index.

Draws are non-indexed (3 vertex invocations per triangle, each knowing its triangle and
corner) unless nothing drawn needs those: then an indexed draw shades each vertex once.
"""

from __future__ import annotations

from concurrent.futures import Future

import numpy as np
import wgpu

from ..core.materials import material_version
from ..structures.surface_mesh import SurfaceMesh
from . import pipeline_builds, triangle_cull
from .device import on_a_gpu
from .hidden_side import box_in_front, hidden_side_sign, is_closed, vertex_pieces_soon
from .layout import STRUCTURE
from .mesh_pixels import RESOLVE_INPUT, SHADER, MeshPixels, can_splat, screen_rect
from .pick import mesh_pick
from .quantity import (
    KIND_COLOR,
    KIND_PARAM,
    KIND_SCALAR,
    PARAM_STYLES,
    ParameterizationPainter,
    painter_for,
)
from .renderer import StructureRenderer, VertexInput, register_renderer
from .resources import (
    BU,
    sampler_entry,
    storage_entry,
    storage_size,
    texture_entry,
    uniform_entry,
    write_storage,
)
from .shader import variant
from .triangle_cull import MAX_CULL_PLANES, TriangleCull, model_planes

LOCATION_CODES = {"vertices": 0, "faces": 1, "corners": 2, "edges": 3, "halfedges": 4}
BACK_POLICY_CODES = {"identical": 0, "different": 1, "custom": 2, "cull": 0}
TOPOLOGY_BUFFERS = ("tri_vertices", "tri_corners", "tri_face", "tri_edges", "tri_halfedges")
#: smaller meshes are not analyzed for hidden-side culling: they draw fast either way
CULL_MIN_TRIANGLES = 20_000
#: on a CPU rasterizer, meshes up to this size are analyzed before their first frame:
#: drawing the hidden side once costs about what the analysis does (327k-face sphere on
#: lavapipe: first frame the same, the second ~100 ms shorter); bigger ones, and any mesh
#: on a GPU (where the hidden side draws fast), draw their first frame whole
EAGER_SIDE_MAX_TRIANGLES = 500_000
#: None: on a GPU the hidden side is found on a worker thread and the frames meanwhile
#: draw the mesh whole (found in a frame, a 1.3M-face sphere's analysis held that frame
#: ~220 ms on an H100 host, its frames 6-10 ms); on a CPU rasterizer, whose cores the
#: frames use, in the frame. True / False choose either way.
SIDE_ANALYSIS_IN_BACKGROUND: bool | None = None
#: indexed draws read position and packed normal as vertex attributes (surface_mesh.wgsl)
INDEXED_INPUT = VertexInput("vs_indexed", ("float32x3", "uint32"))


def unread_varyings(pass_kind: str, constants: dict, indexed: bool) -> list[str]:
    """The ``NO_*`` names of the surface_mesh.wgsl varyings that no fragment of a draw
    with these override ``constants`` reads (``indexed``: drawn with INDEXED_INPUT, whose
    vertices know no triangle)."""
    pick = pass_kind == "pick"
    kind, location = constants["QUANTITY_KIND"], constants["QUANTITY_LOCATION"]
    per_vertex = location in (LOCATION_CODES["vertices"], LOCATION_CODES["corners"])
    smooth = constants["SMOOTH"]
    unread = {
        # flat shading derives the normal from the view position; slicing cuts by it
        "NO_VIEW_POS": not pick and smooth and not constants["SLICED"],
        "NO_NORMAL": pick or not smooth or constants["MATERIAL_FLAT"],
        "NO_TRIANGLE": indexed,
        "NO_VALUE": pick or not (kind == KIND_SCALAR and per_vertex),
        "NO_RGBA": pick or not (kind == KIND_COLOR and per_vertex),
        "NO_UV": pick or kind < KIND_PARAM,
        # ALPHA_LOCATION is the location code + 1; face values are read per fragment
        "NO_ALPHA": pick or constants["ALPHA_LOCATION"] - 1 not in (
            LOCATION_CODES["vertices"], LOCATION_CODES["corners"]),
    }
    return [name for name, left_out in unread.items() if left_out]


def _topology_read(constants: dict) -> list[str]:
    """The per-triangle arrays (TOPOLOGY_BUFFERS) that a non-indexed surface_mesh.wgsl
    draw with these override ``constants`` reads (edge ids come with their quantity)."""
    location, alpha = constants["QUANTITY_LOCATION"], constants["ALPHA_LOCATION"] - 1
    read = {
        "tri_vertices": True,
        "tri_corners": LOCATION_CODES["corners"] in (location, alpha),
        "tri_face": LOCATION_CODES["faces"] in (location, alpha) or
        constants.get("PARAM_STYLE") == PARAM_STYLES["checker_islands"],
        "tri_halfedges": location == LOCATION_CODES["halfedges"] or
        (constants["WIREFRAME"] and not constants["WIRE_EVERY_SIDE"]),
    }
    return [name for name, needed in read.items() if needed]


def _dense(triangles: int, rect, cull_mode: str) -> bool:
    """Whether a mesh of ``triangles`` is dense enough in the screen box ``rect`` (x, y, w,
    h, or None off the target) to be culled and splatted for every new view (see
    triangle_cull.DENSE_MIN_TRIANGLES); ``cull_mode``: the side its draw culls."""
    if not rect:
        return False
    least = triangle_cull.DENSE_TRIANGLES_PER_PIXEL if cull_mode == "none" else \
        triangle_cull.DENSE_SIDE_CULLED_TRIANGLES_PER_PIXEL
    return triangles >= least * rect[2] * rect[3]


def octahedral_u32(normals: np.ndarray) -> np.ndarray:
    """Unit normals (N, 3) in 4 bytes each: octahedral coordinates as two snorm16 (the
    shader's unpack2x16snorm); a third of the bytes the vertex stage reads for them.

    float32 coordinate columns: numpy is several times slower on short float64 rows."""
    n = np.asarray(normals, np.float32)
    x, y, z = (np.ascontiguousarray(n[:, c]) for c in range(3))
    inv = np.float32(1.0) / np.maximum(np.abs(x) + np.abs(y) + np.abs(z), np.float32(1e-30))
    px, py = x * inv, y * inv
    under = z < 0.0  # the lower half folds over the diagonals
    one = np.float32(1.0)
    qx = np.where(under, (one - np.abs(py)) * np.where(px >= 0.0, one, -one), px)
    qy = np.where(under, (one - np.abs(px)) * np.where(py >= 0.0, one, -one), py)
    packed = [np.round(np.clip(q, -one, one) * np.float32(32767.0)).astype(np.int16)
              .view(np.uint16).astype(np.uint32) for q in (qx, qy)]
    return packed[0] | (packed[1] << np.uint32(16))


@register_renderer(SurfaceMesh)
class SurfaceMeshRenderer(StructureRenderer):
    shader = "surface_mesh.wgsl"
    alpha_location_codes = {k: LOCATION_CODES[k] for k in ("vertices", "faces", "corners")}
    passes = ("opaque", "transparent", "pick")

    def __init__(self, frame, structure: SurfaceMesh):
        super().__init__(frame, structure)
        self.group_layout = self.shared.bind_layout(
            "surface mesh",
            [uniform_entry(0, STRUCTURE), texture_entry(1, "2d-array"), sampler_entry(2)]
            + [storage_entry(b) for b in range(3, 10)],
        )
        self.buffers: dict[str, wgpu.GPUBuffer] = {}
        self._data_version = -1
        self._smooth_normals = False  # whether the normals buffer holds vertex normals
        #: (T, 3) uint32 vertex ids for indexed draws; None: always non-indexed (renderers
        #: that upload their own topology)
        self._index_source: np.ndarray | None = None
        self._index: tuple[np.ndarray, wgpu.GPUBuffer] | None = None
        #: (topology, closed and oriented, connected piece of each triangle)
        self._closed: tuple | None = None
        self._shape_key: tuple | None = None  # (key, orientation sign, world bounding box)
        #: (shape key, Future of (closed, pieces, sign)) of a worker's analysis
        self._side_job: tuple | None = None
        self._side_pipeline_ready: str | None = None  # the culled side whose pipeline exists
        self.stats["indexed_draws"] = 0
        self._topology_pending: dict | None = None  # arrays not uploaded yet
        self._matcap = None
        self._matcap_baked = False
        self._constants: tuple = (None, {})  # (key, draw_constants' dict for it)
        self.stats["hidden_side_culls"] = 0
        self.stats["culled_list_draws"] = 0
        self._triangle_cull: TriangleCull | None = None
        self._pixels: MeshPixels | None = None  # the resolve of splatted triangles
        self.stats["pixel_resolves"] = 0
        #: (frame, cull mode, whether the list is drawn, whether indexed, the splatted
        #: pixels' screen rectangle or False) of the last encode_compute
        self._culled_frame: tuple | None = None
        self._upload_topology()

    def _upload_topology(self) -> None:
        mesh: SurfaceMesh = self.structure
        tri = mesh.triangulation
        # Edge ids are built only once an edge quantity is shown (see sync).
        self._has_edge_ids = False
        # Indexed draws read none of these: they reach the GPU with the first draw that
        # does (see _ensure_topology), and a mesh only ever drawn indexed never uploads
        # them (four times the triangles' bytes).
        self._topology_pending = {
            "tri_vertices": lambda: mesh.triangle_vertices,
            "tri_corners": lambda: tri.corners,
            "tri_face": lambda: tri.face,
            "tri_halfedges": lambda: tri.halfedge,
        }
        self._index_source = mesh.triangle_vertices

    def _structure_buffers(self) -> list[wgpu.GPUBuffer]:
        """Group 1's storage buffers in binding order (the shared placeholder for topology
        not uploaded yet)."""
        order = ("positions", "normals") + TOPOLOGY_BUFFERS
        return [self.buffers.get(k, self.shared.no_storage) for k in order]

    def _ensure_topology(self, constants: dict) -> None:
        """Upload the per-triangle arrays a non-indexed draw with ``constants`` reads,
        each once (a wireframe with a vertex scalar: the triangles' vertices alone)."""
        pending = self._topology_pending
        needed = [k for k in _topology_read(constants) if k in pending] if pending else []
        if not needed:
            return
        for key in needed:
            self.buffers[key] = write_storage(self.device, None, pending.pop(key)(),
                                              f"{self.structure.name} {key}")
        self.bind_structure_group(self._matcap, self._structure_buffers())

    def wire_every_side(self) -> bool:
        """Whether each side of each drawn triangle is an edge of the mesh (no polygon was
        split): the wireframe then reads no halfedge ids."""
        return self.structure.n_faces() == self.n_triangles()

    def drawn_margin(self, frame) -> float:
        """Nothing a mesh draws reaches past its vertices."""
        return 0.0

    def sync(self, frame) -> None:
        mesh: SurfaceMesh = self.structure
        smooth = bool(mesh.options.smooth_shade)
        if mesh.data_version != self._data_version or smooth != self._smooth_normals:
            positions, normals = self.vertex_arrays(smooth)
            uploads = [("positions", positions)]
            # Flat shading takes its normals from screen-space derivatives: without smooth
            # shading no vertex normal is computed, and zeros fill the bound buffer (once:
            # moved vertices leave them zeros).
            held = self.buffers.get("normals")
            if smooth or self._smooth_normals or held is None or \
                    held.size != storage_size(4 * len(positions)):
                uploads.append(("normals", octahedral_u32(normals) if smooth else
                                np.zeros(len(positions), np.uint32)))
            for key, arr in uploads:
                self.buffers[key] = write_storage(self.device, self.buffers.get(key), arr,
                                                  f"{mesh.name} {key}", usage=BU.VERTEX)
            self._data_version, self._smooth_normals = mesh.data_version, smooth
            self.stats["data_uploads"] += 1
        q = self.shown_quantity()
        if q is not None and q.defined_on == "edges" and not self._has_edge_ids:
            self.buffers["tri_edges"] = write_storage(self.device, None, mesh.triangle_edges,
                                                      f"{mesh.name} tri_edges")
            self._has_edge_ids = True
        self.quantity.sync(q, frame.length_scale, alpha=self.alpha_quantity(),
                           extend=self.values_extension(q))
        o = mesh.options
        self.write_structure_uniform(
            frame,
            color=(*o.color, 1.0),
            edge_color=(*o.edge_color, 1.0),
            back_color=(*o.back_face_color, 1.0),
            edge_width=o.edge_width * max(1, frame.scene.options.ssaa_factor),
            smooth_shade=int(o.smooth_shade),
            back_policy=BACK_POLICY_CODES[o.back_face_policy],
            element_count=mesh.n_faces(),
        )
        self._matcap, self._matcap_baked = self._draw_matcap()
        self.bind_structure_group(self._matcap, self._structure_buffers())

    def _draw_matcap(self) -> tuple:
        """(the matcap view the draws bind, whether it is baked for one color)."""
        o = self.structure.options
        # One color lights every fragment (no quantity, wireframe or back-face color): its
        # matcap is blended once.
        one_color = self.shown_quantity() is None and o.edge_width <= 0 and \
            BACK_POLICY_CODES[o.back_face_policy] == 0
        return self.shared.surface_matcap(o.material, o.color if one_color else None,
                                          self.n_triangles())

    def prefetch_pipelines(self, frame) -> None:
        """Before the first sync: start the pipeline of the first frame's draw, the
        transparent one, or the opaque one where the side it culls is known before the
        frame (see _first_side)."""
        self._matcap, self._matcap_baked = self._draw_matcap()  # (the constants read it)
        if self._drawn_transparent(frame):
            sub = frame.transparent_draws()
            self._start_pipeline("transparent", sub, self._cull_mode("transparent", sub))
            return
        cull = self._first_side(frame)
        if cull is None:
            self._find_topology(frame)  # (the frame's analysis needs it first)
            return
        self._start_pipeline("opaque", frame, cull)

    def _first_side(self, frame) -> str | None:
        """The side a new mesh's first opaque draw culls, or None where the frame's own
        analysis decides it (see _hidden_side; a closed mesh's pipeline starts then)."""
        if self.structure.options.back_face_policy == "cull":
            return "back"
        if self._never_side_culled(frame) or on_a_gpu(SIDE_ANALYSIS_IN_BACKGROUND) or \
                self._index_source.shape[0] > EAGER_SIDE_MAX_TRIANGLES:
            return "none"
        return None

    def _never_side_culled(self, frame) -> bool:
        """Whether this frame draws both sides whatever the mesh's shape: too small to be
        analyzed, or cut by slice planes."""
        src = self._index_source
        return src is None or src.shape[0] < CULL_MIN_TRIANGLES or \
            bool(frame.scene.slice_planes.active_planes())

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        return mesh_pick(self.structure, element, sub)

    def vertex_arrays(self, normals: bool = True) -> tuple:
        """(positions, normals or None) uploaded per vertex (volume slices append their
        points); ``normals`` False: the draw shades flat and needs none."""
        return self.structure.vertices, self.structure.vertex_normals() if normals else None

    def values_extension(self, q):
        """None, or (key, fn(q, values) -> values) extending vertex values (volume slices)."""
        return None

    def n_triangles(self) -> int:
        """Triangles drawn (volume meshes draw fewer when slice planes cull cells)."""
        return self.structure.triangulation.n_triangles

    def draw_constants(self, pass_kind: str, frame) -> dict:
        """The override constants of this mesh's pipelines for ``pass_kind`` (the same
        for every pass; callers do not change the dict)."""
        q = self.shown_quantity()
        o = self.structure.options
        sliced = bool(frame.scene.slice_planes.active_planes())
        # Made again only when what they are made of changed (twice a frame otherwise).
        key = (painter_for(q).values_key(q) if q is not None else None,
               q.options.change_count if q is not None else 0, self.alpha_quantity(),
               o.change_count, material_version(), sliced, self._matcap_baked)
        if key == self._constants[0]:
            return self._constants[1]
        constants = self.base_constants()
        constants["QUANTITY_LOCATION"] = LOCATION_CODES.get(q.sample_location, 0) if q else 0
        constants["SLICED"] = sliced
        constants["WIREFRAME"] = o.edge_width > 0
        constants["WIRE_EVERY_SIDE"] = constants["WIREFRAME"] and self.wire_every_side()
        constants["SMOOTH"] = bool(o.smooth_shade)
        constants["BACK_POLICY"] = BACK_POLICY_CODES[o.back_face_policy]
        constants["MATCAP_BAKED"] = self._matcap_baked
        if constants["QUANTITY_KIND"] == KIND_PARAM:
            # The style drawn, the others' code left out (snippets/parameterization.wgsl).
            # Meshes only: a point cloud's flat checker compiled so crashed lavapipe.
            constants["PARAM_STYLE"] = PARAM_STYLES[ParameterizationPainter.style(q)]
        self._constants = (key, constants)
        return constants

    def _cull_mode(self, pass_kind: str, frame) -> str:
        """The side this draw culls: 'back' or 'front', or 'none'."""
        if self.structure.options.back_face_policy == "cull":
            return "back"
        if pass_kind == "opaque" and frame.main_view:
            cull = self._hidden_side(frame)
            self.stats["hidden_side_culls"] += cull != "none"
            return cull
        if pass_kind == "opaque" and frame.other_view is not None:
            return self._side_hidden_from(frame, *frame.other_view)
        return "none"

    def _side_hidden_from(self, frame, view: np.ndarray, near: float) -> str:
        """The side another camera's pass (the ground's mirror and light) may cull: the
        one the scene view's analysis found for the mesh's present shape, where the mesh
        lies wholly in front of that camera ('none' until the analysis is in)."""
        shape = self._shape_key
        if self._never_side_culled(frame) or shape is None or shape[0] != self._shape_now():
            return "none"
        side = self._side_seen_from(view, near)
        self.stats["hidden_side_culls"] += side != "none"
        return side

    def _shape_now(self) -> tuple:
        """What the hidden side's analysis depends on besides the topology."""
        mesh: SurfaceMesh = self.structure
        return mesh.data_version, mesh.options.transform.tobytes()

    def _side_seen_from(self, view: np.ndarray, near: float) -> str:
        """The side the analyzed shape (``_shape_key``) hides from a camera with this view
        matrix and near plane: 'back' or 'front', or 'none' where it lies partly behind
        the near plane or encloses no clear volume."""
        _, sign, (low, high) = self._shape_key
        if sign == 0 or not box_in_front(low, high, view, near):
            return "none"
        return "back" if sign > 0 else "front"

    def encode_compute(self, encoder, frame) -> None:
        """Before the scene pass: a big mesh culls its triangles that cover no pixel center
        (render/triangle_cull.py), for its indexed draw or its per-corner one."""
        n_tri = self.n_triangles()
        if self._index_source is None or \
                not TriangleCull.fits(self.device, self.structure.n_vertices(), n_tri):
            return
        constants = self.draw_constants("opaque", frame)
        indexed = self._vertex_rate("opaque", constants)
        cull = self._cull_mode("opaque", frame)
        planes = self._cutting_planes(frame)
        splat = self._splats_pixels(frame, constants, planes)
        # Splatted only in the views in which it is dense: its screen box decides (False
        # where this frame does not need it). Under the sizes culled for every view, that
        # also decides whether it is culled; a bigger mesh is culled either way, but its
        # triangles seen closer, or at an SSAA factor, cover more pixels than they cost
        # the rasterizer (the 327k sphere at SSAA 2, steady frames: 216-226 ms splatted,
        # 121-122 drawn from the list).
        rect = screen_rect(frame, *self.structure.bounding_box()) if splat and \
            n_tri >= triangle_cull.DENSE_MIN_TRIANGLES else False
        dense = rect is not False and _dense(n_tri, rect, cull)
        if n_tri >= triangle_cull.CULL_SPLAT_MIN_TRIANGLES and rect is not False:
            splat = dense
        if n_tri < triangle_cull.CULL_STILL_MIN_TRIANGLES and not dense:
            self._culled_frame = (frame, cull, False, indexed, False)  # drawn whole
            return
        if not indexed:
            self._ensure_topology(constants)
        if self._triangle_cull is None:
            self._triangle_cull = TriangleCull(self.device, self.shared, self.structure.name)
        if splat:
            if self._pixels is None:
                self._pixels = MeshPixels(self)
            # A mesh culled for new views only because it splats, and any mesh where
            # frames do not wait for pipelines (GPUs), draws as before while a worker
            # builds the resolve (a 327k-face sphere's first frame waited ~90 ms for it
            # and the cull's pipelines on lavapipe). Not one that slice planes cut: its
            # whole draw tests every fragment before depth, both sides (the 327k sphere
            # cut in half, first frames ~280 -> ~235 ms waiting).
            big = n_tri >= (triangle_cull.CULL_SPLAT_MIN_TRIANGLES if planes else
                            triangle_cull.CULL_MIN_TRIANGLES)
            splat = self._pixels.ready(frame, constants,
                                       wait=big and triangle_cull.waits_for_pipelines())
        dense = dense and splat  # (drawn whole, not culled, until the resolve is built)
        tc = self._triangle_cull
        runs = tc.runs
        transform = self.structure.options.transform
        listed = tc.encode(
            encoder, frame, self.buffers["positions"], self._index_buffer(),
            self.structure.n_vertices(), n_tri, transform, cull,
            self.structure.data_version, corners=not indexed, splat=splat, dense=dense,
            slice_planes=model_planes(planes, transform)
            if len(planes) <= MAX_CULL_PLANES else None)
        if listed and tc.splatted:
            if tc.runs != runs or self._pixels.rect is False:  # a new list: its view's
                self._pixels.rect = rect if rect is not False else \
                    screen_rect(frame, *self.structure.bounding_box())
            rect = self._pixels.rect
        else:
            rect = False
        self._culled_frame = (frame, cull, listed, indexed, rect)

    def _cutting_planes(self, frame) -> list:
        """The active slice planes the draw's fragments are cut by (slice_planes.wgsl
        tests the first 32; the ignore mask leaves out the rest)."""
        planes = frame.scene.slice_planes.active_planes()[:32]
        if not planes:
            return planes
        mask = self.slice_ignore_mask(frame)
        return [p for i, p in enumerate(planes) if not (mask >> i) & 1]

    def _splats_pixels(self, frame, constants: dict, planes: list) -> bool:
        """Whether this frame's cull splats the small triangles (mesh_pixels.py): on CPU
        rasterizers (on GPUs from GPU_SPLAT_MIN_TRIANGLES), for opaque meshes without
        isolines (whose widths are screen derivatives) cut by no more slice planes than
        the cull tests (it lists the triangles they may cut; ``planes``:
        :meth:`_cutting_planes`)."""
        choice = triangle_cull.SPLAT_PIXELS
        if choice is None:
            choice = not on_a_gpu(None) or \
                self.n_triangles() >= triangle_cull.GPU_SPLAT_MIN_TRIANGLES
        return choice and not self.is_transparent() and \
            len(planes) <= MAX_CULL_PLANES and \
            not constants.get("ISOLINES") and \
            can_splat(self.device, frame.width, frame.height)

    def draw(self, pass_kind: str, rpass, frame) -> None:
        n_tri = self.n_triangles()
        if n_tri == 0:
            return
        constants = self.draw_constants(pass_kind, frame)
        culled = self._culled_frame
        rect = False
        if pass_kind == "opaque" and culled is not None and culled[0] is frame:
            _, cull, listed, indexed, rect = culled  # as encode_compute chose for this frame
        else:
            cull, listed = self._cull_mode(pass_kind, frame), False
            indexed = self._vertex_rate(pass_kind, constants)
        self.stats["indexed_draws"] += indexed
        if not indexed:
            self._ensure_topology(constants)
        if listed:  # the triangles culled for this frame: their vertex or corner ids
            self.stats["culled_list_draws"] += 1
            index, indirect = self._triangle_cull.kept, self._triangle_cull.args
        else:
            index, indirect = (self._index_buffer() if indexed else None), None
        vertex_rate = {"vertex_input": INDEXED_INPUT,
                       "vertex_buffers": (self.buffers["positions"], self.buffers["normals"])}
        self.draw_structure(pass_kind, rpass, frame, constants, 3 * n_tri, cull_mode=cull,
                            index_buffer=index, indirect=indirect,
                            **(vertex_rate if indexed else {}))
        if rect is not False:  # the small triangles the cull left out of the list
            self.stats["pixel_resolves"] += 1
            self._pixels.draw(rpass, frame, constants, self._triangle_cull, rect)

    def shader_entry(self, pass_kind: str, constants: dict,
                     vertex_input: VertexInput | None) -> str:
        if vertex_input is RESOLVE_INPUT:  # the splatted triangles' resolve
            return SHADER
        indexed = vertex_input is INDEXED_INPUT
        return variant(self.shader, *unread_varyings(pass_kind, constants, indexed))

    def prefetch_entry(self, frame) -> str:
        pass_kind = "transparent" if self._drawn_transparent(frame) else "opaque"
        constants = self.draw_constants(pass_kind, frame)
        indexed = self._vertex_rate(pass_kind, constants)
        return self.shader_entry(pass_kind, constants, INDEXED_INPUT if indexed else None)

    def _drawn_transparent(self, frame) -> bool:
        """Whether this mesh draws in the frame's transparent passes (transparency mode
        'none' draws it opaque)."""
        return frame.scene.options.transparency_mode != "none" and self.is_transparent()

    def _vertex_rate(self, pass_kind: str, constants: dict) -> bool:
        """Whether this draw's fragments need nothing per triangle or corner: no picking
        (barycentrics), wireframe, face/corner/edge values or alpha, checker islands
        (their labels are read by face)."""
        return (self._index_source is not None and pass_kind != "pick"
                and not constants["WIREFRAME"]
                and constants["QUANTITY_LOCATION"] == LOCATION_CODES["vertices"]
                and not (constants["QUANTITY_KIND"] == KIND_PARAM and self._island_colors())
                and constants["ALPHA_LOCATION"] in (0, LOCATION_CODES["vertices"] + 1))

    def _island_colors(self) -> bool:
        """Whether the shown parameterization colors its checker by island label."""
        q = self.shown_quantity()
        return q.options.viz_style == "checker_islands" and q.island_labels is not None

    def _hidden_side(self, frame) -> str:
        """'back' ('front' for an inside-out mesh) when the scene view cannot show that side
        of this mesh (see hidden_side.py), else 'none'."""
        src = self._index_source
        if self._never_side_culled(frame):
            return "none"
        background = on_a_gpu(SIDE_ANALYSIS_IN_BACKGROUND)
        if self._closed is None or self._closed[0] is not src:
            self._closed, self._shape_key, self._side_job = (src, None, None), None, None
            if not background and src.shape[0] > EAGER_SIDE_MAX_TRIANGLES:
                # The first frame of big new topology is drawn whole: the closedness and
                # orientation checks (~0.2 s for a million triangles) wait for the next
                # one, so the first picture is not held up by them.
                return "none"
        key = self._shape_now()
        if self._shape_key is None or self._shape_key[0] != key:
            if background:
                if not self._side_from_worker(key):
                    return "none"
            else:
                self._find_side(key, frame)
        cam = frame.scene.camera
        side = self._side_seen_from(cam.view, cam.clip_planes(frame.length_scale)[0])
        if side == "none":
            return side
        if background and self._side_pipeline_ready != side:
            if isinstance(self._start_pipeline("opaque", frame, side), Future):
                return "none"  # drawn whole until its culling pipeline is built
            self._side_pipeline_ready = side
        return side

    def _find_side(self, key: tuple, frame) -> None:
        """Analyze the mesh in this frame: its topology once, its orientation for each
        new shape ``key``; sets ``_closed`` and ``_shape_key``."""
        mesh: SurfaceMesh = self.structure
        src = self._index_source
        if self._closed[1] is None:  # (else found before the mesh's first sync)
            self._find_topology(frame)
        _, closed, pieces = self._closed
        # The terms come with the normals that smooth shading uploads anyway.
        terms = mesh.vertex_volume_terms() if closed and src is mesh.triangle_vertices and \
            mesh.options.smooth_shade else None
        sign = hidden_side_sign(src, mesh.vertices, mesh.options.transform, closed, pieces,
                                terms)[2]
        self._shape_key = (key, sign, mesh.bounding_box())

    def _find_topology(self, frame) -> None:
        """Whether the mesh is closed; for a closed one, start its connected pieces and the
        pipeline most closed meshes draw with (facing out) on workers. A new mesh does this
        before its first sync, so both run beside the sync's uploads."""
        src = self._index_source
        closed, pieces = is_closed(src), None
        if closed:
            pieces = vertex_pieces_soon(src, self.structure.vertices.shape[0])
            self._start_pipeline("opaque", frame, "back")
        self._closed = (src, closed, pieces)

    def _side_from_worker(self, key: tuple) -> bool:
        """Whether a worker's analysis of shape ``key`` is in (``_shape_key`` set); starts
        one where none runs (for the newest shape: a finished one for an older shape
        keeps only its topology's answers)."""
        job = self._side_job
        if job is not None:
            if not job[1].done():
                return False
            self._side_job = None
            try:
                closed, pieces, sign = job[1].result()
            except Exception:  # (out of memory): drawn whole, as an open mesh is
                closed, pieces, sign = False, None, 0
            self._closed = (self._closed[0], closed, pieces)
            if job[0] == key:
                self._shape_key = (key, sign, self.structure.bounding_box())
                return True
        mesh: SurfaceMesh = self.structure
        src, closed, pieces = self._closed
        vertices, transform = mesh.vertices, mesh.options.transform.copy()
        self._side_job = (key, pipeline_builds.submit(
            lambda: hidden_side_sign(src, vertices, transform, closed, pieces)))
        return False

    def _start_pipeline(self, pass_kind: str, frame, cull_mode: str):
        """Start building the pipeline of this frame's ``pass_kind`` draw with
        ``cull_mode``: the pipeline, or a Future of it while a worker builds it."""
        constants = self.draw_constants(pass_kind, frame)
        vertex_input = INDEXED_INPUT if self._vertex_rate(pass_kind, constants) else None
        return self.structure_pipeline(pass_kind, frame, constants, cull_mode, vertex_input,
                                       soon=True)

    def _index_buffer(self) -> wgpu.GPUBuffer:
        src = self._index_source
        if self._index is None or self._index[0] is not src:
            data = np.ascontiguousarray(src, np.uint32)
            buf = self.device.create_buffer(label=f"{self.structure.name} indices",
                                            size=max(16, data.nbytes),
                                            usage=BU.INDEX | BU.COPY_DST | BU.STORAGE)
            self.device.queue.write_buffer(buf, 0, data)
            self._index = (src, buf)
        return self._index[1]

    def release(self) -> None:
        self.destroy_owned(self.buffers.values())
        if self._index is not None:
            self._index[1].destroy()
        if self._triangle_cull is not None:
            self._triangle_cull.release()
        super().release()
