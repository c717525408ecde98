"""Gaussian particles renderer: sorted, blended splats (shaders/gaussian_particles.wgsl).

The frame graph draws these renderers after everything else (``blended_last``): they
blend over the opaque scene, depth-tested against it without writing depth, in every
transparency mode (never peeled: a splat cloud would need a layer per overlapping splat).
The back-to-front order is an argsort of the view depths on the CPU, redone only when the
view, the transform or the data change.
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..structures.gaussian_particles import GaussianParticles
from .layout import GAUSSIAN
from .renderer import ALPHA_BLEND, StructureRenderer, register_renderer
from .resources import (
    create_uniform,
    storage_binding_limit,
    storage_entry,
    uniform_entry,
    write_if_changed,
    write_storage,
)

#: vertices a Gaussian (two triangles)
QUAD_VERTICES = 6
_GROUP_ENTRIES = [uniform_entry(0, GAUSSIAN), *(storage_entry(i) for i in range(1, 5))]


def back_to_front(means: np.ndarray, view_from_object: np.ndarray) -> np.ndarray:
    """(N,) uint32 indices of ``means`` ordered farthest first along the view axis (view
    space looks down -z, so ascending view z)."""
    row = view_from_object[2]
    z = means @ row[:3].astype(np.float32) + np.float32(row[3])
    return np.argsort(z).astype(np.uint32)


def check_fits(gp: GaussianParticles, device: wgpu.GPUDevice) -> None:
    """Raise ValueError where one of the arrays the draw binds (means with opacities, the
    covariances, the colors) is bigger than one storage binding of ``device``."""
    n = gp.n_particles()
    limit = storage_binding_limit(device)
    for label, nbytes in (("means", 16 * n), ("covariances", 32 * n),
                          ("colors", 4 * gp.colors.size)):
        if nbytes > limit:
            raise ValueError(
                f"Gaussian particles '{gp.name}': the {label} of {n:,} Gaussians take "
                f"{nbytes:,} bytes, more than this GPU binds at once ({limit:,}); "
                "register fewer Gaussians or a lower sh_degree")


@register_renderer(GaussianParticles)
class GaussianParticlesRenderer(StructureRenderer):
    shader = "gaussian_particles.wgsl"
    passes = ("transparent",)
    blended_last = True

    def __init__(self, frame, structure: GaussianParticles):
        super().__init__(frame, structure)
        self.group_layout = self.shared.bind_layout("gaussian particles", _GROUP_ENTRIES)
        self.gauss_uniform = create_uniform(self.device, GAUSSIAN, f"{structure.name} uniform")
        self.centers = self.covariances = self.colors = self.order = None
        self._data_version = -1
        self._order_key: tuple | None = None
        self._group_key: tuple | None = None
        self.stats["sorts"] = 0

    def is_transparent(self) -> bool:
        return True

    def sync(self, frame) -> None:
        gp: GaussianParticles = self.structure
        if gp.data_version != self._data_version:
            self._upload(gp)
        o = gp.options
        view_from_object = frame.scene.camera.view @ o.transform
        key = (view_from_object.tobytes(), gp.data_version)
        if key != self._order_key and gp.n_particles():
            order = back_to_front(gp.means, view_from_object)
            self.order = write_storage(self.device, self.order, order, f"{gp.name} order")
            self._order_key = key
            self.stats["sorts"] += 1
        elif self.order is None:
            self.order = write_storage(self.device, None, np.zeros(4, np.uint32), "no order")
        r = gp.rasterization
        u = GAUSSIAN.new()
        u["model"] = o.transform.T  # column-major for WGSL
        eye = np.linalg.inv(o.transform) @ np.append(frame.scene.camera.position, 1.0)
        u["camera_object"] = eye
        u["alpha"] = o.transparency
        u["eps2d"] = r.eps2d
        u["near_plane"] = r.near_plane
        u["far_plane"] = min(r.far_plane, 3.0e38)
        u["radius_clip"] = r.radius_clip
        u["antialiased"] = int(r.rasterize_mode == "antialiased")
        u["slice_ignore_mask"] = self.slice_ignore_mask(frame)
        if write_if_changed(self.device, self.gauss_uniform, u.tobytes()):
            self.stats["uniform_writes"] += 1
        group_key = (id(self.centers), id(self.covariances), id(self.colors), id(self.order))
        if group_key != self._group_key:
            self.bind_group = self.device.create_bind_group(layout=self.group_layout, entries=[
                {"binding": 0, "resource": {"buffer": self.gauss_uniform}},
                *({"binding": i, "resource": {"buffer": b}} for i, b in enumerate(
                    (self.centers, self.covariances, self.colors, self.order), start=1)),
            ])
            self._group_key = group_key

    def _upload(self, gp: GaussianParticles) -> None:
        n = gp.n_particles()
        centers = np.empty((n, 4), np.float32)
        centers[:, :3] = gp.means
        centers[:, 3] = gp.opacities
        covariances = np.zeros((n, 8), np.float32)
        covariances[:, :6] = gp.covariances
        colors = gp.colors.reshape(n, -1)
        check_fits(gp, self.device)
        name = gp.name
        self.centers = write_storage(self.device, self.centers, centers, f"{name} centers")
        self.covariances = write_storage(self.device, self.covariances, covariances,
                                         f"{name} covariances")
        self.colors = write_storage(self.device, self.colors, colors, f"{name} colors")
        self._data_version = gp.data_version
        self.stats["data_uploads"] += 1

    def _pipeline(self, frame) -> wgpu.GPURenderPipeline:
        from .frame import DEPTH_FORMAT, direct_output
        from .shader import shader_module

        gp: GaussianParticles = self.structure
        constants = {"SH_BASES": 0 if gp.sh_degree is None else (gp.sh_degree + 1) ** 2,
                     "ORTHO": frame.scene.camera.projection_mode == "orthographic"}
        key = ("gaussian particles", id(self.group_layout), frame.color_format,
               *constants.items())

        def build():
            module = shader_module(self.device, self.shader)
            layout = self.device.create_pipeline_layout(
                bind_group_layouts=[self.shared.camera_layout, self.group_layout])
            return self.device.create_render_pipeline(
                label="gaussian particles", layout=layout,
                vertex={"module": module, "entry_point": "vs_main", "constants": constants},
                fragment={"module": module, "entry_point": "fs_main",
                          "constants": {**constants,
                                        "DIRECT_OUTPUT": direct_output(frame.color_format)},
                          "targets": [{"format": frame.color_format, "blend": ALPHA_BLEND}]},
                primitive={"topology": "triangle-list"},
                depth_stencil={"format": DEPTH_FORMAT, "depth_write_enabled": False,
                               "depth_compare": "less"},
            )

        return self.shared.pipeline(key, build)

    def draw(self, pass_kind: str, rpass, frame) -> None:
        n = self.structure.n_particles()
        if pass_kind != "transparent" or n == 0 or frame.peel:
            return
        rpass.set_pipeline(self._pipeline(frame))
        rpass.set_bind_group(0, frame.camera_bind_group)
        rpass.set_bind_group(1, self.bind_group)
        rpass.draw(QUAD_VERTICES * n)

    def interpret_pick(self, element: int, sub: int) -> tuple[int, dict]:
        raise ValueError("Gaussian particles are not pickable")
