"""Ground reflections and shadows: the opaque scene drawn again from other cameras.

No renderer knows about these passes. The frame graph hands every opaque renderer a
:class:`FrameContext` whose ``camera_bind_group`` holds another camera uniform, and the
renderers draw exactly as in the scene pass, into targets of the scene pass's formats, so
their cached pipelines are reused:

- 'tile_reflection': the view mirrored about the ground plane, with clip-space x negated
  as well. The two flips cancel in the triangle winding, so back-face culling and
  ``front_facing`` behave as in the scene pass; the ground shader reads the texture at
  the horizontally mirrored pixel.
- 'shadow_only': an orthographic light looking down ``-up`` over the scene's bounding
  box; the ground shader compares its depth map with the ground's depth in that view.

Self-drawing quantities (vector arrows) are drawn with their structures: they read the
camera from the same bind group.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import wgpu

from ..core.camera import axis_vector, look_at_matrix
from ..core.scene import Scene
from .layout import CAMERA
from .resources import TU, begin_cleared_pass, create_uniform

#: the ground shader's MODE codes (u_ground.mode)
GROUND_MODE_CODES = {"tile": 0, "tile_reflection": 1, "shadow_only": 2}
#: side of the square shadow map, in texels
SHADOW_MAP_SIZE = 512
#: fraction of the mirror color blended into the ground (polyscope's 0.2)
REFLECTION_WEIGHT = 0.2


def camera_uniform_bytes(scene: Scene, view: np.ndarray, proj: np.ndarray, width: int,
                         height: int, ls: float, is_ortho: bool, slice_count: int) -> bytes:
    """A CAMERA uniform for an arbitrary world-to-view and projection matrix."""
    u = CAMERA.new()
    u["view"] = view.T
    u["proj"] = proj.T
    u["inv_view"] = np.linalg.inv(view).T
    u["viewport"] = (width, height, 1.0 / width, 1.0 / height)
    u["up_dir"] = axis_vector(scene.camera.up_dir)
    u["is_ortho"] = int(is_ortho)
    u["length_scale"] = ls
    u["ground_height"] = scene.ground_height()
    u["exposure"] = scene.options.exposure
    u["white_level"] = scene.options.white_level
    u["slice_plane_count"] = slice_count
    return u.tobytes()


def mirror_matrix(up: np.ndarray, height: float) -> np.ndarray:
    """World reflection about the plane dot(up, p) = height."""
    m = np.eye(4)
    m[:3, :3] -= 2.0 * np.outer(up, up)
    m[:3, 3] = 2.0 * height * up
    return m


def light_matrices(scene: Scene, bounds: list | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(view, orthographic projection) of a light looking down -up over the scene box,
    grown to hold the (low, high) boxes of ``bounds``."""
    low, high, ls = scene.extents()
    for lo, hi in bounds or ():
        low, high = np.minimum(low, lo), np.maximum(high, hi)
    up = axis_vector(scene.camera.up_dir)
    center = 0.5 * (low + high)
    radius = 0.5 * float(np.linalg.norm(high - low)) + 0.05 * ls
    top = max(float(np.dot(up, low)), float(np.dot(up, high)))
    eye = center + (top - float(np.dot(up, center)) + radius + ls) * up
    side = np.roll(np.abs(up), 1)  # any axis perpendicular to an axis-aligned up
    view = look_at_matrix(eye, eye - up, side)
    near = 0.5 * ls
    far = float(np.dot(up, eye)) - scene.ground_height() + radius + ls
    proj = np.zeros((4, 4))
    proj[0, 0] = proj[1, 1] = 1.0 / radius
    proj[2, 2] = 1.0 / (near - far)
    proj[2, 3] = near / (near - far)
    proj[3, 3] = 1.0
    return view, proj


def drawn_bounds(frame, renderers: list) -> list:
    """World boxes of self-drawing quantities that may reach past their structures."""
    boxes = (d.world_bounds(frame) for r in renderers for d in r.drawers.values())
    return [b for b in boxes if b is not None]


class GroundEffects:
    """The mirror and light cameras, their targets, and the ground shader's texture group."""

    def __init__(self, device: wgpu.GPUDevice, shared, slice_plane_buffer: wgpu.GPUBuffer):
        self.device = device
        self.shared = shared
        self.uniforms, self.bind_groups = {}, {}
        for name in ("mirror", "light"):
            buf = create_uniform(device, CAMERA, f"{name} camera")
            self.uniforms[name] = buf
            self.bind_groups[name] = shared.camera_group(buf, slice_plane_buffer)
        self.layout = device.create_bind_group_layout(label="ground effects", entries=[
            {"binding": 0, "visibility": wgpu.ShaderStage.FRAGMENT,
             "texture": {"sample_type": "unfilterable-float", "view_dimension": "2d"}},
            {"binding": 1, "visibility": wgpu.ShaderStage.FRAGMENT,
             "texture": {"sample_type": "depth", "view_dimension": "2d"}},
        ])
        self._reflection = None  # (w, h, color, depth)
        self._shadow = None  # (color, depth)
        self._dummy = None  # (color, depth) 1x1, bound when a pass did not run
        self._bind_key = None
        self.bind_group = None
        self.light_view_proj = np.eye(4)
        self.passes_run = 0  # extra passes encoded (for tests and timing)

    # --- targets ------------------------------------------------------------------------
    def _pair(self, w: int, h: int, label: str):
        from .frame import DEPTH_FORMAT, HDR_FORMAT

        usage = TU.RENDER_ATTACHMENT | TU.TEXTURE_BINDING | TU.COPY_SRC
        color = self.device.create_texture(label=f"{label} color", size=(w, h, 1),
                                           format=HDR_FORMAT, usage=usage)
        depth = self.device.create_texture(label=f"{label} depth", size=(w, h, 1),
                                           format=DEPTH_FORMAT, usage=usage)
        return color, depth

    def _reflection_targets(self, w: int, h: int):
        if self._reflection is None or self._reflection[:2] != (w, h):
            self._reflection = (w, h, *self._pair(w, h, "reflection"))
        return self._reflection[2], self._reflection[3]

    def _shadow_targets(self):
        if self._shadow is None:
            self._shadow = self._pair(SHADOW_MAP_SIZE, SHADOW_MAP_SIZE, "shadow")
        return self._shadow

    def _dummies(self):
        if self._dummy is None:
            self._dummy = self._pair(1, 1, "ground dummy")
        return self._dummy

    # --- passes -------------------------------------------------------------------------
    def encode(self, encoder: wgpu.GPUCommandEncoder, frame, opaque: list,
               slice_count: int) -> None:
        """Record the passes the ground mode needs (none for 'tile') and bind their output."""
        scene = frame.scene
        mode = scene.options.ground_plane_mode
        refl_color, shadow_depth = self._dummies()
        if mode == "tile_reflection":
            cam = scene.camera
            up = axis_vector(cam.up_dir)
            view = cam.view @ mirror_matrix(up, scene.ground_height())
            proj = cam.projection(frame.length_scale).copy()
            proj[0, :] *= -1.0  # flip x back: the winding matches the scene pass again
            data = camera_uniform_bytes(scene, view, proj, frame.width, frame.height,
                                        frame.length_scale,
                                        cam.projection_mode == "orthographic", slice_count)
            color, depth = self._reflection_targets(frame.width, frame.height)
            near = cam.clip_planes(frame.length_scale)[0]
            self._draw(encoder, frame, opaque, "mirror", data, color, depth, (view, near))
            refl_color = color
        elif mode == "shadow_only":
            view, proj = light_matrices(scene, drawn_bounds(frame, opaque))
            self.light_view_proj = proj @ view
            s = SHADOW_MAP_SIZE
            data = camera_uniform_bytes(scene, view, proj, s, s, frame.length_scale, True,
                                        slice_count)
            color, depth = self._shadow_targets()
            near = proj[2, 3] / proj[2, 2]  # depth 0 (light_matrices' orthographic z map)
            self._draw(encoder, frame, opaque, "light", data, color, depth, (view, near),
                       size=(s, s))
            shadow_depth = depth
        key = (id(refl_color), id(shadow_depth))
        if key != self._bind_key:
            self.bind_group = self.device.create_bind_group(layout=self.layout, entries=[
                {"binding": 0, "resource": refl_color.create_view()},
                {"binding": 1, "resource": shadow_depth.create_view()},
            ])
            self._bind_key = key

    def _draw(self, encoder, frame, opaque, name, data, color, depth, view,
              size=None) -> None:
        self.device.queue.write_buffer(self.uniforms[name], 0, data)
        width, height = size if size is not None else (frame.width, frame.height)
        from .frame import HDR_FORMAT

        sub = dataclasses.replace(frame, camera_bind_group=self.bind_groups[name],
                                  width=width, height=height, main_view=False,
                                  other_view=view, color_format=HDR_FORMAT)
        rpass = begin_cleared_pass(encoder, color, depth)
        for r in opaque:
            r.draw_with_drawers("opaque", rpass, sub)
        rpass.end()
        self.passes_run += 1
