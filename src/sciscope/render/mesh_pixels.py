"""A big mesh's small triangles, shaded without the rasterizer.

The triangles the cull keeps of a dense mesh seen whole cover a pixel center or a few
each. On a CPU rasterizer every drawn triangle costs its setup and binning (~100 ns on
lavapipe) for those few fragments. With splatting on, the cull's pass (triangle_cull.wgsl
with SPLAT_PIXELS) leaves a triangle whose box holds up to 4 x 4 pixel centers out of the
list and tests each center instead, keeping each pixel's nearest triangle (its depth key
and id in one 64-bit word). In the scene pass, right after the list's draw, one
full-screen triangle cut to the mesh's screen rectangle shades those pixels
(shaders/mesh_pixels.wgsl): the triangle's corners take the pixel position, depth and
view-space z the cull's projection wrote for their vertices (their view positions follow)
and the values the vertex stage gives them, interpolated at the pixel center as the
rasterizer does, and the fragment's depth is written, so the pixels meet the listed
triangles and the rest of the scene in the depth buffer. (1.3M-face sphere at 1280x720:
212k triangles listed before, 19k with splatting.)

The coverage test is watertight (each edge's function is evaluated from its lower vertex
id, so two triangles sharing it agree); where the rasterizer's fill rule gives a center
on an edge to one side, the nearer triangle takes it here, and a center within its
1/256-pixel snapping of a mesh's outline may fall the other way. What the draw's fragments
take from screen derivatives, the resolve works out from the triangle's corners (the
wireframe's distances, a parameterization's rates); isolines and picking stay listed. With
slice planes, only triangles that no plane may cut (a sliced-away nearest triangle would
hide the one behind it): the cull lists the others, and the draw's fragments test them.
"""

from __future__ import annotations

from concurrent.futures import Future

import numpy as np
import wgpu

from ..core.bounds import box_corners
from .renderer import VertexInput
from .resources import SS, storage_binding_limit, storage_entry, texture_entry
from .splat import PACKED_FEATURES

RESOLVE_INPUT = VertexInput("vs_pixels")
SHADER = "mesh_pixels.wgsl"
#: storage buffers the resolve's fragment stage sees (groups 1, 2 and 3)
STORAGE_BUFFERS = 10


def can_splat(device: wgpu.GPUDevice, width: int, height: int) -> bool:
    """Whether ``device`` can splat small triangles into a target of this size."""
    return PACKED_FEATURES <= device.features and \
        device.limits["max-storage-buffers-per-shader-stage"] >= STORAGE_BUFFERS and \
        8 * width * height <= storage_binding_limit(device)


def screen_rect(frame, low: np.ndarray,
                high: np.ndarray) -> tuple[int, int, int, int] | None:
    """The scissor rectangle (x, y, width, height; rows from the top) holding the image of
    the world box ``low``..``high``; None where it is off the target. A box reaching the
    eye's plane gets the whole target."""
    cam = frame.scene.camera
    clip_from_model = cam.projection(frame.length_scale) @ cam.view
    clip = box_corners(low, high) @ clip_from_model[:, :3].T + clip_from_model[:, 3]
    w, h = frame.width, frame.height
    if np.any(clip[:, 3] <= 1e-9 * np.abs(clip[:, :3]).max(initial=1.0)):
        return 0, 0, w, h
    ndc = clip[:, :2] / clip[:, 3:4]
    x0, x1 = (ndc[:, 0].min() * 0.5 + 0.5) * w, (ndc[:, 0].max() * 0.5 + 0.5) * w
    y0, y1 = (0.5 - ndc[:, 1].max() * 0.5) * h, (0.5 - ndc[:, 1].min() * 0.5) * h
    lo = np.clip(np.floor([x0, y0]) - 1, 0, [w, h]).astype(int)
    hi = np.clip(np.ceil([x1, y1]) + 1, 0, [w, h]).astype(int)
    if np.any(hi <= lo):
        return None
    return int(lo[0]), int(lo[1]), int(hi[0] - lo[0]), int(hi[1] - lo[1])


class MeshPixels:
    """One mesh's resolve: its pipelines, its bind group (the cull's hits and texels) and
    its draw."""

    def __init__(self, renderer):
        self.renderer = renderer
        self.layout = renderer.shared.bind_layout(
            "mesh pixels", [storage_entry(0, SS.FRAGMENT),
                            texture_entry(1, sample_type="uint", visibility=SS.FRAGMENT),
                            texture_entry(2, sample_type="unfilterable-float",
                                          visibility=SS.FRAGMENT)])
        self._group: tuple | None = None  # (hits, the two textures, bind group)
        #: the screen rectangle of the pixels splatted for the list held (False: none yet)
        self.rect: tuple | None | bool = False
        self._asked: set = set()  # the pipelines' keys whose build has been asked for

    def pipeline(self, frame, constants: dict, soon: bool = False):
        """The resolve's pipeline for the mesh's draw ``constants`` (``soon``: a Future of
        it while a worker builds it); the renderer's shader_entry names SHADER for it."""
        return self.renderer.structure_pipeline(
            "opaque", frame, constants, vertex_input=RESOLVE_INPUT, soon=soon,
            fragment_entry="fs_pixels", extra_layouts=(self.layout,))

    def ready(self, frame, constants: dict, wait: bool) -> bool:
        """Whether this frame splats: the resolve's pipeline is built, or ``wait``, it
        will be waited for. Else the frame draws the mesh whole, and the build starts
        after it (FrameContext.after_submit: on lavapipe a build beside the first frame's
        draw took ~25 ms of the 327k-face sphere's first frame)."""
        if wait:
            self.pipeline(frame, constants, soon=True)
            return True
        key = (frame.color_format, frame.peel, *constants.items())
        if key not in self._asked:
            self._asked.add(key)
            frame.after_submit.append(lambda: self.pipeline(frame, constants, soon=True))
            return False
        resolve = self.pipeline(frame, constants, soon=True)
        return not isinstance(resolve, Future) or resolve.done()

    def draw(self, rpass, frame, constants: dict, cull,
             rect: tuple[int, int, int, int] | None) -> None:
        """Shade the pixels ``cull`` (a TriangleCull) splatted, within ``rect`` (none
        where it is None)."""
        if rect is None:
            return
        sources = (cull.hits, cull.index_texels, cull.screen)
        if self._group is None or self._group[:3] != sources:
            group = self.renderer.device.create_bind_group(layout=self.layout, entries=[
                {"binding": 0, "resource": {"buffer": cull.hits}}] + [
                {"binding": b, "resource": t.create_view()}
                for b, t in enumerate(sources[1:], start=1)])
            self._group = (*sources, group)
        r = self.renderer
        rpass.set_pipeline(self.pipeline(frame, constants))
        for i, g in enumerate((frame.camera_bind_group, r.bind_group, r.quantity.bind_group,
                               self._group[3])):
            rpass.set_bind_group(i, g)
        rpass.set_scissor_rect(*rect)
        rpass.draw(3)
        rpass.set_scissor_rect(0, 0, frame.width, frame.height)
