"""Many small plain point clouds drawn in one draw per material.

A scene of a thousand small clouds spent most of its frame on per-cloud work: one draw
each, and each renderer's sync. Clouds that show only their own color (no quantity, no
radius or transparency quantity, opaque, sphere mode, few points) are gathered: their
points in world space with their radius (one vec4 each), one u32 per point naming its
cloud's slot, and one record per cloud (linear color, slice ignore mask, pick id, first
point).
shaders/point_batch.wgsl draws them as point_cloud.wgsl would, one circumscribing
triangle per point. A transform or radius change rewrites the points (one upload).
The scene pass draws only the runs of clouds whose bounding spheres meet the camera's view
volume.

Only the opaque scene pass and the ground's mirror and light passes use the batch; the
pick pass still draws every cloud by itself, so picks report the cloud and its point.
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..core.blas import affine
from ..core.bounds import extents_together, object_extents
from ..core.matcap import srgb_to_linear
from ..core.materials import material_constants
from ..structures.point_cloud import PointCloud
from .point_cloud import BILLBOARD_VERTICES, PointCloudRenderer
from .renderer import build_pipeline
from .resources import (
    sampler_entry,
    storage_binding_limit,
    storage_entry,
    texture_entry,
    write_storage,
)

#: switch for the whole feature (tests compare against the per-cloud path)
ENABLED = True
#: fewest eligible clouds of one material worth a batch (fewer: drawn one by one)
MIN_CLOUDS = 8
#: clouds with more points are drawn by themselves (their draw is no longer mostly overhead)
MAX_POINTS = 5_000
#: vec4f per cloud record (point_batch.wgsl's CLOUD_VEC4)
CLOUD_VEC4 = 2

_IDENTITY = np.eye(4).tobytes()  # a transform's bytes in the geometry key


def batchable(r) -> bool:
    """Whether renderer ``r`` draws a cloud the batch can draw with the same pixels."""
    if type(r) is not PointCloudRenderer or r.drawers:
        return False
    pc = r.structure
    o = pc.options
    if (o.point_render_mode != "sphere" or o.transparency < 1.0 or o.radius_quantity is not None
            or o.transparency_quantity is not None or not 0 < len(pc.points) <= MAX_POINTS):
        return False
    quantities = pc.quantities  # asked of every cloud every frame: skip the empty generator
    return not quantities or not any(q.options.enabled for q in quantities.values())


class PointBatches:
    """The batches of one frame graph, one per material, kept between frames."""

    def __init__(self, device: wgpu.GPUDevice, shared):
        self.device = device
        self.shared = shared
        self.batches: dict[str, PointBatch] = {}
        self._taken: set[int] = set()
        self._prefetched = -1  # the registry version prefetch last looked at

    def prefetch(self, frame) -> None:
        """Before the renderers are made: start the pipeline of each material that enough
        small clouds of a changed registry draw with (:meth:`sync` asks for it only once
        every renderer exists: ~7 ms into the first frame of 200 clouds)."""
        registry = frame.scene.registry
        if not ENABLED or registry.version == self._prefetched:
            return
        self._prefetched = registry.version
        counts: dict[str, int] = {}
        for pc in registry.by_type().get(PointCloud.type_name, ()):
            if 0 < len(pc.points) <= MAX_POINTS:
                counts[pc.options.material] = counts.get(pc.options.material, 0) + 1
        for material, count in counts.items():
            if count >= MIN_CLOUDS:
                batch = self.batches.get(material)
                if batch is None:
                    batch = self.batches[material] = PointBatch(self.device, self.shared,
                                                                material)
                batch._pipeline(frame, soon=True)

    def sync(self, frame, shown: list) -> set[int]:
        """Gather this frame's batches from the ``shown`` renderers and upload what changed.

        Returns the ids of the renderers taken: they need no sync of their own for the
        scene's passes (the pick pass syncs and draws them one by one).
        """
        self._taken: set[int] = set()
        if not ENABLED:
            self.batches = {}
            return self._taken
        groups: dict[str, list] = {}
        for r in shown:
            if batchable(r):
                groups.setdefault(r.structure.options.material, []).append(r)
        groups = {m: rs for m, rs in groups.items() if len(rs) >= MIN_CLOUDS}
        self.batches = {m: self.batches.get(m) or PointBatch(self.device, self.shared, m)
                        for m in groups}
        for material, members in groups.items():
            self._taken.update(id(r) for r in self.batches[material].sync(frame, members))
        return self._taken

    @property
    def taken(self) -> set[int]:
        """The ids of the renderers the last :meth:`sync` took."""
        return self._taken

    def apply(self, opaque: list) -> list:
        """``opaque`` with the taken renderers replaced by the batches (drawn last)."""
        rest = [r for r in opaque if id(r) not in self._taken]
        return opaque if len(rest) == len(opaque) else rest + list(self.batches.values())


class PointBatch:
    """The clouds of one material in one draw; looks like a renderer to the passes that
    draw it (``draw_with_drawers``, no drawers)."""

    drawers: dict = {}

    def __init__(self, device: wgpu.GPUDevice, shared, material: str):
        self.device = device
        self.shared = shared
        self.material = material
        self.layout = shared.bind_layout(
            "point batch",
            [texture_entry(1, "2d-array"), sampler_entry(2), storage_entry(3),
             storage_entry(4), storage_entry(5)],
        )
        self.positions: wgpu.GPUBuffer | None = None
        self.slots: wgpu.GPUBuffer | None = None
        self.records: wgpu.GPUBuffer | None = None
        self.bind_group: wgpu.GPUBindGroup | None = None
        self.points = 0
        self.members: list = []
        self._geometry_key: list | None = None
        self._record_key: list | None = None
        self._bind_key: tuple | None = None
        self.stats = {"geometry_uploads": 0, "record_uploads": 0}
        #: (first point, points) of the runs the last scene pass drew (for tests)
        self._visible_runs_drawn: list[tuple[int, int]] = []

    def sync(self, frame, members: list) -> list:
        """Take ``members`` (or the first of them that fit one storage binding); upload
        what changed since the last frame. Returns the renderers taken."""
        limit = storage_binding_limit(self.device) // 16
        total, count = 0, 0
        for r in members:
            total += len(r.structure.points)
            if total > limit:
                break
            count += 1
        members = members[:count]
        self._pipeline(frame, soon=True)  # compiled on a worker while the points upload
        ls = frame.length_scale
        geometry_key = [(r, r.structure.data_version, r.structure.options.transform.tobytes(),
                         r.structure.options.radius.resolve(ls)) for r in members]
        if geometry_key != self._geometry_key:
            self._upload_geometry(members, geometry_key)
            self._geometry_key = geometry_key
        masks = _slice_masks(frame, members)
        record_key = [(r.structure.options.color, r.pick_id, m)
                      for r, m in zip(members, masks, strict=True)]
        if record_key != self._record_key:
            self._upload_records(record_key)
            self._record_key = record_key
        matcap = self.shared.matcap_view(self.material)
        bind_key = (matcap, self.positions, self.slots, self.records)
        if bind_key != self._bind_key:
            self.bind_group = self.device.create_bind_group(layout=self.layout, entries=[
                {"binding": 1, "resource": matcap},
                {"binding": 2, "resource": self.shared.sampler},
                *({"binding": 3 + i, "resource": {"buffer": b}}
                  for i, b in enumerate(bind_key[1:])),
            ])
            self._bind_key = bind_key
        self.members = members
        return members

    def _upload_geometry(self, members: list, geometry_key: list) -> None:
        """World positions and radii (vec4 per point) and the cloud slot of each point."""
        counts = [len(r.structure.points) for r in members]
        points = np.empty((sum(counts), 4), np.float32)
        if members:  # one copy of all points, then the few clouds that are transformed
            np.concatenate([r.structure.points for r in members], out=points[:, :3])
            points[:, 3] = np.repeat(np.array([key[3] for key in geometry_key], np.float32),
                                     counts)
        start = 0
        moved = [key[2] != _IDENTITY for key in geometry_key]
        for r, n, transformed in zip(members, counts, moved, strict=True):
            if transformed:
                points[start:start + n, :3] = affine(r.structure.points,
                                                     r.structure.options.transform)
            start += n
        slots = np.repeat(np.arange(len(members), dtype=np.uint32), counts)
        self.positions = write_storage(self.device, self.positions, points, "batch points")
        self.slots = write_storage(self.device, self.slots, slots, "batch slots")
        self.points = len(slots)
        self._first = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.uint32)
        # each cloud's point range, and a sphere around its spheres (for _visible_runs)
        self._starts = self._first.astype(np.int64)
        self._ends = self._starts + np.array(counts, np.int64)
        self._spheres = _bounding_spheres(members, moved, points, self._starts,
                                          self._ends - self._starts)
        self._record_key = None  # the first points moved
        self.stats["geometry_uploads"] += 1

    def _upload_records(self, record_key: list) -> None:
        rec = np.zeros((len(record_key), CLOUD_VEC4, 4), np.float32)
        bits = rec.view(np.uint32)
        if record_key:
            colors, pick_ids, masks = zip(*record_key, strict=True)
            # Linear colors: decoded once here, not in every fragment.
            rec[:, 0, :3] = srgb_to_linear(np.array([c[:3] for c in colors], np.float32))
            bits[:, 1, 0], bits[:, 1, 1], bits[:, 1, 2] = masks, pick_ids, self._first
        rec[:, 0, 3] = 1.0
        self.records = write_storage(self.device, self.records, rec, "batch clouds")
        self.stats["record_uploads"] += 1

    def draw_with_drawers(self, pass_kind: str, rpass, frame) -> None:
        if pass_kind != "opaque" or not self.points:
            return
        rpass.set_pipeline(self._pipeline(frame))
        rpass.set_bind_group(0, frame.camera_bind_group)
        rpass.set_bind_group(1, self.bind_group)
        if not frame.main_view:  # the ground's mirror and light views: every cloud
            rpass.draw(BILLBOARD_VERTICES * self.points, 1)
            return
        self._visible_runs_drawn = self._visible_runs(frame)
        for first, count in self._visible_runs_drawn:
            rpass.draw(BILLBOARD_VERTICES * count, 1, BILLBOARD_VERTICES * first)

    def _pipeline(self, frame, soon: bool = False):
        """The batch's scene-pass pipeline (``soon``: a Future while a worker builds it)."""
        constants = {
            **material_constants(self.material),
            "ORTHO": frame.scene.camera.projection_mode == "orthographic",
        }
        return build_pipeline(frame, "point_batch.wgsl", [self.shared.camera_layout, self.layout],
                              constants, transparent=False, soon=soon)

    def _visible_runs(self, frame) -> list[tuple[int, int]]:
        """(first point, points) of each run of consecutive clouds whose bounding sphere
        meets the scene camera's view volume: the clouds outside would draw no pixel, but
        their triangles would still be shaded and clipped (most of the frame on lavapipe
        where the view shows a few of a thousand clouds)."""
        planes = frame.scene.camera.frustum_planes(frame.length_scale)
        centers, radii = self._spheres[:, :3], self._spheres[:, 3]
        margin = radii + 1e-4 * frame.length_scale  # (float rounding: never cull a hit)
        inside = np.all(centers @ planes[:, :3].T + planes[:, 3] >= -margin[:, None], axis=1)
        # Runs of True: where the mask steps up, and where it steps down.
        steps = np.diff(np.concatenate([[False], inside, [False]]).astype(np.int8))
        starts, ends = np.flatnonzero(steps == 1), np.flatnonzero(steps == -1)
        return [(int(self._starts[a]), int(self._ends[b - 1] - self._starts[a]))
                for a, b in zip(starts, ends, strict=True)]


def _bounding_spheres(members: list, moved: list[bool], points: np.ndarray,
                      starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """(clouds, 4): a sphere (center, radius) around each cloud's spheres, from the batch's
    (N, 4) world points and radii and each cloud's point range (clouds are not empty).

    A cloud without a transform takes the extent its structure keeps (the scene's extents
    have just been taken from them); the ``moved`` ones are measured in world space."""
    out = np.zeros((len(starts), 4))
    if not len(starts):
        return out
    extents: list = [None] * len(starts)  # (low, high, reach) of each cloud
    still = [i for i, m in enumerate(moved) if not m]
    rows = [i for i, m in enumerate(moved) if m]
    for i, extent in zip(still, object_extents([members[i].structure for i in still]),
                         strict=True):
        extents[i] = extent
    if rows:
        for i, extent in zip(rows, extents_together(
                [points[starts[i]:starts[i] + counts[i], :3] for i in rows]), strict=True):
            extents[i] = extent
    low, high, reach = (np.array(column) for column in zip(*extents, strict=True))
    radius = np.maximum.reduceat(points[:, 3], starts).astype(np.float64)
    out[:, :3] = (low + high) / 2
    out[:, 3] = reach + np.maximum(radius, 0.0)
    return out


def _slice_masks(frame, members: list) -> list[int]:
    """Each member's slice ignore mask (no lookups while no plane is active)."""
    if not frame.scene.slice_planes.active_planes():
        return [0] * len(members)
    return [r.slice_ignore_mask(frame) for r in members]
