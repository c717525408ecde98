"""Uniform layouts declared once in Python: numpy dtypes with WGSL offsets, and WGSL text.

WGSL alignment rules: vec3 aligns to 16 bytes (size 12), vec2 to 8, mat4x4 and vec4 to 16;
a struct's size rounds up to its largest alignment.
"""

from __future__ import annotations

import numpy as np

_TYPES = {
    # wgsl type: (numpy base, shape, align, size)
    "f32": (np.float32, (), 4, 4),
    "u32": (np.uint32, (), 4, 4),
    "i32": (np.int32, (), 4, 4),
    "vec2f": (np.float32, (2,), 8, 8),
    "vec3f": (np.float32, (3,), 16, 12),
    "vec4f": (np.float32, (4,), 16, 16),
    "vec4u": (np.uint32, (4,), 16, 16),
    "mat4x4f": (np.float32, (4, 4), 16, 64),
}


class UniformLayout:
    """A uniform struct: ordered (name, wgsl type) fields -> dtype and WGSL declaration."""

    def __init__(self, name: str, fields: list[tuple[str, str]]):
        self.name = name
        self.fields = fields
        names, formats, offsets = [], [], []
        offset, max_align = 0, 4
        for fname, wtype in fields:
            base, shape, align, size = _TYPES[wtype]
            offset = _round_up(offset, align)
            names.append(fname)
            formats.append((base, shape) if shape else base)
            offsets.append(offset)
            offset += size
            max_align = max(max_align, align)
        self.size = _round_up(offset, max_align)
        self.dtype = np.dtype(
            {"names": names, "formats": formats, "offsets": offsets, "itemsize": self.size}
        )

    def wgsl(self) -> str:
        lines = [f"struct {self.name} {{"]
        lines += [f"    {fname}: {wtype}," for fname, wtype in self.fields]
        lines.append("};")
        return "\n".join(lines)

    def new(self) -> np.ndarray:
        return np.zeros((), dtype=self.dtype)


def _round_up(value: int, align: int) -> int:
    return (value + align - 1) // align * align


CAMERA = UniformLayout(
    "CameraUniforms",
    [
        ("view", "mat4x4f"),
        ("proj", "mat4x4f"),
        ("inv_view", "mat4x4f"),
        ("viewport", "vec4f"),  # width, height, 1/width, 1/height
        ("up_dir", "vec3f"),
        ("is_ortho", "u32"),
        ("length_scale", "f32"),
        ("ground_height", "f32"),
        ("exposure", "f32"),
        ("white_level", "f32"),
        ("slice_plane_count", "u32"),  # active planes in b_slice_planes (slice_planes.wgsl)
    ],
)

# One slice plane in world space, an element of the camera group's b_slice_planes storage
# array (render/slice_plane.py); a point p is cut when dot(normal, p) < offset.
SLICE_PLANE = UniformLayout("SlicePlane", [("normal", "vec3f"), ("offset", "f32")])

STRUCTURE = UniformLayout(
    "StructureUniforms",
    [
        ("model", "mat4x4f"),
        ("normal_model", "mat4x4f"),
        ("color", "vec4f"),
        ("edge_color", "vec4f"),
        ("back_color", "vec4f"),
        ("radius", "f32"),
        ("edge_width", "f32"),
        ("alpha", "f32"),
        ("smooth_shade", "u32"),
        ("back_policy", "u32"),
        ("element_count", "u32"),
        ("pick_id", "u32"),  # this frame's structure id in the pick pass (frame.py)
        ("slice_ignore_mask", "u32"),  # bit i: slice plane i does not cut this structure
    ],
)

QUANTITY = UniformLayout(
    "QuantityUniforms",
    [
        ("missing_color", "vec4f"),
        ("param_color_a", "vec4f"),  # checker color 1, or grid line color (sRGB)
        ("param_color_b", "vec4f"),  # checker color 2, or grid background color (sRGB)
        ("vmin", "f32"),
        ("vmax", "f32"),
        ("inv_span", "f32"),  # 1 / (vmax - vmin) in float32, 0 for an empty range
        ("isoline_period", "f32"),
        ("isoline_darkness", "f32"),
        ("isolines_enabled", "u32"),
        ("categorical", "u32"),
        ("isoline_style", "u32"),  # 0 stripes, 1 contours
        ("contour_thickness", "f32"),
        ("param_style", "u32"),  # PARAM_STYLES in render/quantity.py
        ("checker_size", "f32"),  # in UV units
        ("alt_darkness", "f32"),
        ("angle_shift", "f32"),
        ("grid_line_width", "f32"),  # fraction of a cell
        ("label_offset", "u32"),  # first island label (i32 bits) in the values buffer
        ("image_flip_v", "u32"),  # 1: image row 0 is at v = 1 (upper-left origin)
        ("filter_nearest", "u32"),
    ],
)

GROUND = UniformLayout(
    "GroundUniforms",
    [
        ("center", "vec4f"),
        ("axis_u", "vec4f"),
        ("axis_v", "vec4f"),
        ("normal", "vec4f"),
        ("extent", "f32"),
        ("tile_size", "f32"),
        ("shadow_darkness", "f32"),
        ("light_view_proj", "mat4x4f"),  # world -> the shadow light's clip space
        ("blur_iters", "u32"),  # shadow blur radius, in taps each side
        ("reflection_weight", "f32"),
        ("view_fade", "f32"),  # the plane's fade for the eye's height above it (1: above)
    ],
)

COMPOSITE = UniformLayout(
    "CompositeUniforms",
    [
        ("exposure", "f32"),
        ("white_level", "f32"),
        ("gamma_power", "f32"),  # 2.2 / gamma: 1 at the default gamma
    ],
)

# Screen-space ambient occlusion from the scene depth (render/ssao.py).
SSAO = UniformLayout(
    "SSAOUniforms",
    [
        ("proj", "mat4x4f"),  # the scene camera's view -> clip
        ("inv_proj", "mat4x4f"),
        ("size", "vec2f"),  # depth target width, height in pixels
        ("radius", "f32"),  # view-space sampling radius, world units
        ("strength", "f32"),
        ("bias", "f32"),  # world units a sample must be behind the surface to count
        ("sample_count", "u32"),
    ],
)

# One arrow drawer for every vector quantity (render/vectors.py).
VECTOR = UniformLayout(
    "VectorUniforms",
    [
        ("model", "mat4x4f"),  # object space -> world space
        ("color", "vec4f"),  # sRGB
        ("length_mult", "f32"),  # stored vector -> drawn arrow
        ("radius", "f32"),  # head radius, world units
        ("alpha", "f32"),  # the structure's transparency
        ("copies", "u32"),  # arrows per anchor (tangent-field symmetry)
        ("slice_ignore_mask", "u32"),  # the structure's (slice_planes.wgsl)
    ],
)

# A drawn slice plane (render/slice_plane.py): a translucent gridded square in the plane.
SLICE_PLANE_DRAW = UniformLayout(
    "SlicePlaneDrawUniforms",
    [
        ("center", "vec4f"),
        ("axis_u", "vec4f"),
        ("axis_v", "vec4f"),
        ("color", "vec4f"),  # sRGB fill, a = opacity
        ("grid_color", "vec4f"),  # sRGB grid lines
        ("extent", "f32"),  # half side of the square, world units
        ("cell_size", "f32"),  # grid spacing, world units
    ],
)

# A depth (+ normal, color) image composited into the scene (render/render_image.py).
RENDER_IMAGE = UniformLayout(
    "RenderImageUniforms",
    [
        ("image_size", "vec2f"),  # width, height in pixels
        ("alpha", "f32"),
        ("has_normals", "u32"),
        ("lit", "u32"),  # 0: raw colors, shown as given
    ],
)

# An image quantity drawn as a quad: fullscreen or a camera view billboard
# (render/image_quad.py).
IMAGE_QUAD = UniformLayout(
    "ImageQuadUniforms",
    [
        ("corners", "mat4x4f"),  # columns: UL, UR, LL, LR (world points, or NDC fullscreen)
        ("image_size", "vec2f"),  # width, height in pixels
        ("alpha", "f32"),
        ("fullscreen", "u32"),
    ],
)

# One splatted structure's compute dispatch and resolve (render/splat.py).
SPLAT = UniformLayout(
    "SplatUniforms",
    [
        ("width", "u32"),  # the splat targets' size in pixels (the scene pass's)
        ("height", "u32"),
        ("elements", "u32"),  # points, or edges then nodes
        ("id_base", "u32"),  # the structure's element i is splatted as id id_base + i + 1
        ("max_side", "u32"),  # points with a wider footprint (pixels) are rasterized
        ("row_threads", "u32"),  # threads per row of workgroups (2D dispatches)
        ("tiles_x", "u32"),  # occlusion tiles per row (snippets/splat.wgsl's s_tiles)
        ("sample_stride", "u32"),  # the first phase's step through the elements
        ("phase", "u32"),  # which elements a depth pass takes (render/splat.py's TILE_*)
    ],
)

TRIANGLE_CULL = UniformLayout(
    "TriangleCullUniforms",
    [
        ("clip_from_model", "mat4x4f"),  # proj * view * model
        ("view_from_model", "mat4x4f"),  # view * model (the splatting cull's view z)
        ("viewport", "vec2f"),  # the scene target's size in pixels
        ("margin", "f32"),  # pixels each vertex may be off by (rasterizer snapping, rounding)
        ("vertices", "u32"),
        ("triangles", "u32"),
        ("row_threads", "u32"),  # threads per row of workgroups (2D dispatches)
        ("cull_sign", "i32"),  # +1 drop back faces, -1 front faces, 0 neither
        ("emit_corners", "u32"),  # 1: the list holds corner ids 3t + k, 0: vertex ids
        ("slice_count", "u32"),  # slice planes in slice_planes (SLICE_CULL)
        ("slice_margin", "f32"),  # world distances from a plane within it are unsure
        # up to MAX_CULL_PLANES slice planes cutting the mesh, in model space, one a column:
        # the normal, then the offset; a point p is cut when dot(normal, p) < offset
        ("slice_planes", "mat4x4f"),
    ],
)

# One Gaussian particles structure's splats (render/gaussian_particles.py).
GAUSSIAN = UniformLayout(
    "GaussianUniforms",
    [
        ("model", "mat4x4f"),  # object space -> world space
        ("camera_object", "vec4f"),  # the eye in object space (SH view directions)
        ("alpha", "f32"),  # the structure's transparency, times every opacity
        ("eps2d", "f32"),  # pixels^2 added to the 2D covariance's diagonal
        ("near_plane", "f32"),  # view depths a center must lie between to be drawn
        ("far_plane", "f32"),
        ("radius_clip", "f32"),  # Gaussians of at most this 3-sigma radius (px) are skipped
        ("antialiased", "u32"),  # 1: opacity times sqrt(det / dilated det) (gsplat's)
        ("slice_ignore_mask", "u32"),
    ],
)

ALL_LAYOUTS = (CAMERA, SLICE_PLANE, SLICE_PLANE_DRAW, STRUCTURE, QUANTITY, GROUND, COMPOSITE,
               SSAO, VECTOR, RENDER_IMAGE, IMAGE_QUAD, SPLAT, TRIANGLE_CULL, GAUSSIAN)
