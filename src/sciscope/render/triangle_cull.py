"""Big meshes drawn without their triangles that cover no pixel center.

A mesh of millions of triangles seen whole has most of them smaller than a pixel: at
1280x720 about one in twenty-five of a 5M-face height field covers a pixel center, yet
each costs the rasterizer its setup (on lavapipe ~90 ns, on a GPU a quad of fragment
threads). Before the scene pass, two compute dispatches (shaders/triangle_cull.wgsl)
project the vertices and append the triangles that may cover a center (and face the
camera when the draw culls a side) to a list, which the scene pass draws indirectly: as
vertex ids for the indexed draw, as corner ids for the draw that pulls each corner. The
tests err toward keeping, so the picture is the full draw's.

The list depends only on the camera, the target size, the mesh's transform and its
positions: a frame that changes none of them draws the last one again. A list made for a
view that held still also tests each pixel center of boxes that hold up to 3 x 3 (a new
view keeps such triangles untested): a 1.3M-face sphere draws 264k triangles instead of
325k, a 327k-face one 95k instead of 106k.

When the draw culls a side (a closed mesh seen from outside, see hidden_side.py), the
list leaves that side out too; half the triangles already cost the rasterizer little
there, yet with the passes reading texels a fresh list still pays on lavapipe (1.3M-face
sphere, new views: 130-153 ms drawn whole, 118-135 culled). A mesh under
CULL_MIN_TRIANGLES is culled once the view has stayed the same for a frame, for the
frames that then draw the same list again.

Slice planes that cut the mesh (up to MAX_CULL_PLANES) are tested too: a triangle one of
them cuts whole is left out, one it may cut is listed (never splatted), and the draw's
fragments cut it as before. A 327k-face sphere cut in half, 1280x720 on lavapipe: steady
frames 103-139 -> 26-35 ms.
"""

from __future__ import annotations

from concurrent.futures import Future

import numpy as np
import wgpu

from .device import get_device
from .layout import TRIANGLE_CULL
from .resources import (
    BU,
    MAX_DISPATCH_GROUPS,
    SS,
    create_uniform,
    dispatch_groups,
    storage_binding_limit,
    texture_entry,
    uniform_entry,
    write_if_changed,
)
from .shader import variant

#: meshes with at least this many triangles are culled for every new view (tests lower it)
CULL_MIN_TRIANGLES = 1_000_000
#: the same where the cull splats small triangles (SPLAT_PIXELS): fewer are left to draw
#: (327k-face sphere, new views on lavapipe: 45-52 -> 38-40 ms; 82k faces: 21 -> 35 ms)
CULL_SPLAT_MIN_TRIANGLES = 250_000
#: smaller meshes from this size on are culled once their view holds still: a cull pass
#: then costs no more than one whole draw, and the frames after draw fewer triangles
#: (327k-face sphere, steady frames: 80-97 -> 75-89 ms)
CULL_STILL_MIN_TRIANGLES = 200_000
#: smaller meshes that splat (SPLAT_PIXELS) from this size on are culled for every new view
#: in which they are dense: at least DENSE_TRIANGLES_PER_PIXEL triangles a pixel of their
#: screen box (the resolve shades each pixel of that box; the rasterizer shades a 4 x 4
#: block for each small triangle). Lavapipe, new views at 1280x720: an open height field
#: of 44k triangles at 0.14 a pixel 33.0 -> 28.3 ms, 64k at 0.20 44.1 -> 32.5, 124k at
#: 0.38 62.2 -> 32.1, 33k at 0.10 29.8 -> 35.0 (not culled)
DENSE_MIN_TRIANGLES = 30_000
DENSE_TRIANGLES_PER_PIXEL = 0.13
#: the same where the rasterizer drops a side (a closed mesh's hidden side), half the
#: triangles: closed spheres of 160k at 0.44 a pixel 42.1 -> 31.7 ms, 106k at 0.29 30.2 ->
#: 37.7 (not culled)
DENSE_SIDE_CULLED_TRIANGLES_PER_PIXEL = 0.35
WORKGROUP = 128  # triangle_cull.wgsl's @workgroup_size
#: the passes in the order they run (cs_pack only when the index texels need it)
STAGES = ("cs_pack", "cs_project", "cs_cull")
MAX_GROUPS = MAX_DISPATCH_GROUPS  # workgroups a dispatch row (tests lower it)
#: draw_indexed_indirect's arguments before the cull: no indices, one instance
INITIAL_ARGS = np.array([0, 1, 0, 0, 0, 0, 0, 0], np.uint32)
#: pixels each projected vertex may be off by: the rasterizer snaps to 1/256 pixel, and
#: the vertex stage projects in its own order of float operations
MARGIN = 1.0 / 128.0
CULL_SIGNS = {"none": 0, "back": 1, "front": -1}
#: slice planes the cull tests (triangle_cull.wgsl SLICE_CULL; its uniform's mat4x4f holds
#: one a column): a mesh cut by more is culled without them, its triangles never splatted
MAX_CULL_PLANES = 4
#: the world distance from a slice plane within which a vertex's side is unsure, per unit
#: of the scene's length scale (the draw's fragments test interpolated positions)
SLICE_MARGIN = 1e-5
#: whether a frame waits for the cull's pipelines to be built. None: on a CPU rasterizer
#: (its builds share the frame's cores), while on a GPU the frames draw the mesh whole
#: until workers have built them (a 327k-face sphere's first still frame waited ~55 ms
#: for them on an H100 host)
WAIT_FOR_PIPELINES: bool | None = None


#: texels a row of the index and pixel-position textures (triangle_cull.wgsl
#: TEXTURE_ROW_BITS)
TEXTURE_ROW = 8192
#: each triangle's three vertex ids, one texel (one load where three took 14% more of
#: the 1.3M sphere's cull on lavapipe)
INDEX_FORMAT = "rgba32uint"
#: each vertex's pixel position (triangle_cull.wgsl cs_project); with its depth and
#: view-space z where the cull splats (the resolve's corners, mesh_pixels.wgsl)
SCREEN_FORMATS = {False: "rg32float", True: "rgba32float"}
#: each vertex's sides of the slice planes (triangle_cull.wgsl t_cut_out)
CUT_FORMAT = "r32uint"
#: whether triangles whose box holds up to 4 x 4 pixel centers are splatted instead of
#: listed (None: on CPU rasterizers, where each drawn triangle costs ~100 ns of setup and
#: binning, and on GPUs for meshes from GPU_SPLAT_MIN_TRIANGLES; needs 64-bit atomics,
#: see mesh_pixels.py)
SPLAT_PIXELS: bool | None = None
#: on a GPU, meshes this big splat (H100, 1920x1080: the 5M-face grid's GPU time 2.7 ->
#: 0.7 ms a frame; a 327k-face sphere gained nothing)
GPU_SPLAT_MIN_TRIANGLES = 1_000_000


def waits_for_pipelines() -> bool:
    """Whether frames wait for the cull's (and the resolve's) pipelines to be built: see
    WAIT_FOR_PIPELINES."""
    return get_device().software if WAIT_FOR_PIPELINES is None else WAIT_FOR_PIPELINES


def _stage_entries(stage: str, splat: bool = False) -> list[dict]:
    """Group 1 of a stage (triangle_cull.wgsl): cs_pack writes the index buffer's triangles
    as texels; cs_project reads positions and writes the pixel positions; cs_cull reads
    the index texels and those pixel positions, and appends (and, with ``splat``, splats
    into the pixel hits)."""
    c = SS.COMPUTE
    read = {"type": "read-only-storage"}
    if stage == "cs_pack":
        return [{"binding": 8, "visibility": c, "buffer": read},
                _written_texels(9, INDEX_FORMAT)]
    # The vertices' sides of the slice planes (binding 10 written, 11 read) are bound
    # always, to a 1 x 1 texture where the cull tests no plane (the variant without
    # SLICE_CULL reads nothing there).
    if stage == "cs_project":
        return [{"binding": 0, "visibility": c, "buffer": read},
                _written_texels(1, SCREEN_FORMATS[splat]), _written_texels(10, CUT_FORMAT)]
    return [texture_entry(2, sample_type="uint", visibility=c),
            texture_entry(3, sample_type="unfilterable-float", visibility=c),
            {"binding": 4, "visibility": c, "buffer": {"type": "storage"}},
            {"binding": 5, "visibility": c, "buffer": {"type": "storage"}},
            texture_entry(11, sample_type="uint", visibility=c)] + \
        ([{"binding": 6, "visibility": c, "buffer": {"type": "storage"}}] if splat else [])


def _splat_variant(stage: str, splat: bool) -> bool:
    """Whether ``stage`` runs its SPLAT_PIXELS variant when the cull splats: one packing
    pipeline and layout serve both."""
    return splat and stage != "cs_pack"


def _written_texels(binding: int, fmt: str) -> dict:
    return {"binding": binding, "visibility": SS.COMPUTE, "storage_texture": {
        "access": "write-only", "format": fmt, "view_dimension": "2d"}}


def _texture_rows(texels: int) -> int:
    return max(1, -(-texels // TEXTURE_ROW))


class TriangleCull:
    """One mesh's culled triangle list: its buffers, bind group and the inputs of the
    list now held."""

    def __init__(self, device: wgpu.GPUDevice, shared, name: str):
        self.device = device
        self.shared = shared
        self.name = name
        self.uniform_layout = shared.bind_layout(
            "triangle cull uniform", [uniform_entry(0, TRIANGLE_CULL, SS.COMPUTE)])
        #: group 1's layout of each stage, without and with splatting
        self.layouts = {(stage, splat): shared.bind_layout(
            f"triangle cull {stage}{' splat' * splat}", _stage_entries(stage, splat))
            for stage in STAGES for splat in {_splat_variant(stage, s) for s in (False, True)}}
        self.uniform = create_uniform(device, TRIANGLE_CULL, f"{name} triangle cull")
        self._uniform_group = device.create_bind_group(
            layout=self.uniform_layout, entries=[{"binding": 0,
                                                  "resource": {"buffer": self.uniform}}])
        self.args = device.create_buffer(label=f"{name} kept args", size=INITIAL_ARGS.nbytes,
                                         usage=BU.STORAGE | BU.INDIRECT | BU.COPY_DST |
                                         BU.COPY_SRC)
        self.screen: wgpu.GPUTexture | None = None  # each vertex's pixel position
        #: each vertex's sides of the slice planes tested (1 x 1 where none is)
        self.cut: wgpu.GPUTexture | None = None
        #: the mesh's triangles as texels, and the (texture, index buffer) they were
        #: packed for
        self.index_texels: wgpu.GPUTexture | None = None
        self._packed: tuple | None = None
        #: the kept triangles' ids, drawn with draw_indexed_indirect from ``args``
        self.kept: wgpu.GPUBuffer | None = None
        #: with splatting, each pixel's nearest splatted triangle (a 64-bit word: its
        #: depth key above its id, 0 for none), rows from the top of the target
        self.hits: wgpu.GPUBuffer | None = None
        self.splatted = False  # whether the list held left small triangles to ``hits``
        self._groups: dict[str, wgpu.GPUBindGroup] = {}
        self._group_key: tuple | None = None
        self._list_key: tuple | None = None  # the inputs of the list the buffers hold
        self._last_key: tuple | None = None  # the inputs the last frame asked for
        self.runs = 0  # cull passes encoded (a frame that reuses the list runs none)

    @staticmethod
    def fits(device: wgpu.GPUDevice, vertices: int, triangles: int) -> bool:
        """Whether a mesh this big is culled: enough triangles, each buffer within one
        storage binding, indices and vertices within the rows of a texture."""
        rows = int(device.limits["max-texture-dimension-2d"])
        return triangles >= min(CULL_MIN_TRIANGLES, CULL_SPLAT_MIN_TRIANGLES,
                                 CULL_STILL_MIN_TRIANGLES, DENSE_MIN_TRIANGLES) and \
            12 * max(vertices, triangles) <= storage_binding_limit(device) and \
            _texture_rows(max(vertices, triangles)) <= rows

    def encode(self, encoder: wgpu.GPUCommandEncoder, frame, positions: wgpu.GPUBuffer,
               indices: wgpu.GPUBuffer, vertices: int, triangles: int, model: np.ndarray,
               cull_mode: str, data_version: int, corners: bool = False,
               splat: bool = False, dense: bool = False,
               slice_planes: np.ndarray | None = None) -> bool:
        """Cull for this frame's scene view (before the scene pass), unless the list held
        was made from the same inputs. ``corners``: list corner ids (3t + k) for a draw
        that pulls its vertices, not vertex ids. ``splat``: small triangles (mesh_pixels.py)
        go to ``hits`` instead of the list (``splatted`` tells whether the list held
        was made so); ``dense``: culled for every new view whatever its size (see
        DENSE_MIN_TRIANGLES); ``slice_planes``: up to MAX_CULL_PLANES rows (normal,
        offset) of the slice planes cutting the mesh, in model space with world units (see
        :func:`model_planes`): triangles one of them cuts whole are left out, and those it
        may cut are listed, not splatted. Returns whether the scene pass draws the list
        (False: a side-culled mesh whose view changed since the last frame)."""
        cam = frame.scene.camera
        view = cam.view @ np.asarray(model, np.float64)
        clip = cam.projection(frame.length_scale) @ view
        u = TRIANGLE_CULL.new()
        u["clip_from_model"] = clip.T
        u["view_from_model"] = view.T
        u["viewport"] = (frame.width, frame.height)
        u["margin"] = MARGIN
        u["vertices"], u["triangles"] = vertices, triangles
        u["row_threads"] = MAX_GROUPS * WORKGROUP
        u["cull_sign"] = CULL_SIGNS[cull_mode]
        u["emit_corners"] = int(corners)
        sliced = slice_planes is not None and len(slice_planes) > 0
        if sliced:
            u["slice_count"] = len(slice_planes)
            u["slice_margin"] = SLICE_MARGIN * frame.length_scale
            planes = np.zeros((MAX_CULL_PLANES, 4), np.float32)
            planes[:len(slice_planes)] = slice_planes
            u["slice_planes"] = planes  # a row each: the mat4x4f's columns
        key = (u.tobytes(), data_version, indices, splat)
        repeated, self._last_key = key == self._last_key, key
        every_view = dense or \
            triangles >= (CULL_SPLAT_MIN_TRIANGLES if splat else CULL_MIN_TRIANGLES)
        # A view that holds still gets a list that tested each center of small boxes (see
        # SEVERAL_CENTERS), a longer pass for a list drawn again and again; a mesh culled
        # for every view keeps the list its last new view made, unless a side is culled
        # (a closed sphere's still list: 264k triangles instead of 325k).
        keeps_new_list = every_view and cull_mode == "none"
        held = self._list_key
        if held is not None and held[0] == key and (
                held[1] or keeps_new_list or not repeated):
            return True
        wait = waits_for_pipelines()
        if not (every_view or (repeated and triangles >= CULL_STILL_MIN_TRIANGLES)):
            if not wait:  # for the list of the view that may hold still next frame
                frame.after_submit.append(lambda: self._pipelines(True, soon=True))
            return False
        # Every stage's build starts on a worker before any is waited for: a frame that
        # waits has them built side by side.
        pipelines = self._pipelines(repeated, soon=True, splat=splat, sliced=sliced)
        if any(isinstance(p, Future) for p in pipelines):
            if not wait:
                return False  # drawn whole while a worker builds them
            pipelines = self._pipelines(repeated, splat=splat, sliced=sliced)
        # Only a frame that culls makes and fills the textures (a first frame that draws
        # whole spares lavapipe their allocation and packing).
        pack = self._bind(positions, indices, vertices, triangles,
                          (frame.width, frame.height) if splat else None, sliced)
        write_if_changed(self.device, self.uniform, key[0])
        self.device.queue.write_buffer(self.args, 0, INITIAL_ARGS)
        if splat:
            encoder.clear_buffer(self.hits, 0, 8 * frame.width * frame.height)
        cpass = encoder.begin_compute_pass(label=f"{self.name} triangle cull")
        cpass.set_bind_group(0, self._uniform_group)
        for pipeline, stage, n in zip(pipelines, STAGES, (triangles, vertices, triangles),
                                      strict=True):
            if stage == "cs_pack" and not pack:
                continue
            cpass.set_pipeline(pipeline)
            cpass.set_bind_group(1, self._groups[stage])
            cpass.dispatch_workgroups(*dispatch_groups(n, WORKGROUP, MAX_GROUPS))
        cpass.end()
        self._list_key = (key, repeated)
        self.splatted = splat
        self.runs += 1
        return True

    def kept_triangles(self) -> int:
        """Triangles in the list now held (reads the GPU back)."""
        return int(np.frombuffer(self.device.queue.read_buffer(self.args), np.uint32)[0]) // 3

    def _pipelines(self, several_centers: bool, soon: bool = False,
                   splat: bool = False, sliced: bool = False) -> list:
        """The stages' pipelines (``soon``: Futures of those still being built)."""
        return [self._pipeline(stage, several_centers, soon, splat, sliced)
                for stage in STAGES]

    def _pipeline(self, stage: str, several_centers: bool, soon: bool = False,
                  splat: bool = False, sliced: bool = False) -> wgpu.GPUComputePipeline:
        constants = {"SEVERAL_CENTERS": several_centers} if stage == "cs_cull" else {}
        splat = _splat_variant(stage, splat)
        defines = ("SPLAT_PIXELS",) * splat + ("SLICE_CULL",) * (sliced and stage != "cs_pack")
        shader = variant("triangle_cull.wgsl", *defines)
        group_layout = self.layouts[stage, splat]

        def build():
            from .shader import shader_module

            layout = self.device.create_pipeline_layout(
                bind_group_layouts=[self.uniform_layout, group_layout])
            return self.device.create_compute_pipeline(
                label=f"triangle cull {stage}", layout=layout,
                compute={"module": shader_module(self.device, shader),
                         "entry_point": stage, "constants": constants})

        key = (shader, stage, id(group_layout), *constants.items())
        return self.shared.pipeline(key, build, soon)

    def _bind(self, positions: wgpu.GPUBuffer, indices: wgpu.GPUBuffer, vertices: int,
              triangles: int, splat_size: tuple[int, int] | None = None,
              sliced: bool = False) -> bool:
        """Make the textures and buffers the stages write and their bind groups; returns
        whether the index texels need packing (new indices or a new texture)."""
        TU = wgpu.TextureUsage
        splat = splat_size is not None
        written = TU.STORAGE_BINDING | TU.TEXTURE_BINDING
        self.screen = self._rows_texture(self.screen, "screen positions",
                                         SCREEN_FORMATS[splat], vertices, written)
        self.index_texels = self._rows_texture(self.index_texels, "index texels",
                                               INDEX_FORMAT, triangles, written)
        # A vertex's sides of the planes where they are tested, else one texel to bind.
        self.cut = self._rows_texture(self.cut, "slice sides", CUT_FORMAT,
                                      vertices if sliced else 1, written)
        pack = self._packed != (self.index_texels, indices)
        self._packed = (self.index_texels, indices)
        if self.kept is None or self.kept.size < 12 * triangles:
            if self.kept is not None:
                self.kept.destroy()
            self.kept = self.device.create_buffer(label=f"{self.name} kept triangles",
                                                  size=max(12 * triangles, 16),
                                                  usage=BU.STORAGE | BU.INDEX)
        if splat:
            size = 8 * splat_size[0] * splat_size[1]
            if self.hits is None or self.hits.size < size:
                if self.hits is not None:
                    self.hits.destroy()
                self.hits = self.device.create_buffer(label=f"{self.name} pixel hits",
                                                      size=size,
                                                      usage=BU.STORAGE | BU.COPY_DST | BU.COPY_SRC)
        key = (positions, indices, self.screen, self.index_texels, self.kept,
               self.hits if splat else None, self.cut)
        if key != self._group_key:
            screen, index_texels = self.screen.create_view(), self.index_texels.create_view()
            cut = self.cut.create_view()
            resources = {
                "cs_pack": [{"buffer": indices, "size": 12 * triangles}, index_texels],
                "cs_project": [{"buffer": positions, "size": 12 * vertices}, screen, cut],
                "cs_cull": [index_texels, screen, {"buffer": self.kept},
                            {"buffer": self.args}, cut] + ([{"buffer": self.hits}] * splat),
            }
            self._groups = {stage: self.device.create_bind_group(
                layout=self.layouts[stage, _splat_variant(stage, splat)],
                entries=[{"binding": e["binding"], "resource": r}
                         for e, r in zip(_stage_entries(stage, splat), resources[stage],
                                         strict=True)])
                for stage in resources}
            self._group_key = key
            self._list_key = None
        return pack

    def _rows_texture(self, texture: wgpu.GPUTexture | None, what: str, fmt: str,
                      texels: int, usage: int) -> wgpu.GPUTexture:
        """``texture`` if its rows hold ``texels`` in format ``fmt``, else a new one (one
        texel: a 1 x 1 texture)."""
        rows = _texture_rows(texels)
        width = TEXTURE_ROW if texels > 1 else 1
        if texture is not None and texture.height >= rows and texture.width >= width and \
                texture.format == fmt:
            return texture
        if texture is not None:
            texture.destroy()
        return self.device.create_texture(label=f"{self.name} {what}", format=fmt,
                                          size=(width, rows, 1), usage=usage)

    def release(self) -> None:
        for b in (self.uniform, self.args, self.screen, self.index_texels,
                  self.kept, self.hits, self.cut):
            if b is not None:
                b.destroy()


def model_planes(planes, model: np.ndarray) -> np.ndarray:
    """(k, 4) rows (normal, offset) of world slice planes (a point is cut where
    dot(normal, point) < offset) for points in the model space of the 4x4 ``model``: the
    same test of the world point, its value still the world distance."""
    linear, shift = np.asarray(model, np.float64)[:3, :3], np.asarray(model, np.float64)[:3, 3]
    rows = np.zeros((len(planes), 4), np.float64)
    for i, plane in enumerate(planes):
        normal = np.asarray(plane.get_normal(), np.float64)
        rows[i, :3] = linear.T @ normal
        rows[i, 3] = plane.offset() - normal @ shift
    return rows.astype(np.float32)
