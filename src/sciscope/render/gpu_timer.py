"""GPU time of a frame from timestamp queries (adapters with 'timestamp-query' only).

Two empty compute passes bracket the frame's passes in its command encoder; the first
writes a timestamp at its start, the last at its end. Nothing else in the frame changes,
and without the feature (or while disabled) the timer records nothing at all.
"""

from __future__ import annotations

import numpy as np
import wgpu

BU = wgpu.BufferUsage


class GpuTimer:
    """Measures the GPU time between :meth:`begin` and :meth:`end` of one encoder.

    ``enabled`` is False until set; :meth:`read_ms` returns the last frame's time in
    milliseconds, or None when nothing was measured.
    """

    def __init__(self, device: wgpu.GPUDevice, features: frozenset[str] | set[str]):
        self.device = device
        self.available = "timestamp-query" in features
        self.enabled = False
        self._query_set = None
        self._resolve = None
        self._pending = False

    def _setup(self) -> None:
        if self._query_set is None:
            self._query_set = self.device.create_query_set(type="timestamp", count=2)
            self._resolve = self.device.create_buffer(
                label="frame timestamps", size=16, usage=BU.QUERY_RESOLVE | BU.COPY_SRC)

    def active(self) -> bool:
        return self.enabled and self.available

    def begin(self, encoder: wgpu.GPUCommandEncoder) -> None:
        """Write the start timestamp (call right after creating the frame's encoder)."""
        if not self.active():
            return
        self._setup()
        cpass = encoder.begin_compute_pass(
            timestamp_writes={"query_set": self._query_set, "beginning_of_pass_write_index": 0})
        cpass.end()

    def end(self, encoder: wgpu.GPUCommandEncoder) -> None:
        """Write the end timestamp and resolve both (call before ``encoder.finish()``)."""
        if not self.active() or self._query_set is None:
            return
        cpass = encoder.begin_compute_pass(
            timestamp_writes={"query_set": self._query_set, "end_of_pass_write_index": 1})
        cpass.end()
        encoder.resolve_query_set(self._query_set, 0, 2, self._resolve, 0)
        self._pending = True

    def read_ms(self) -> float | None:
        """Milliseconds between the two timestamps of the last timed frame (waits for it)."""
        if not self._pending:
            return None
        self._pending = False
        start, stop = np.frombuffer(self.device.queue.read_buffer(self._resolve), np.uint64)
        # Resolved timestamps are nanoseconds (WebGPU); a reset counter gives stop < start.
        return float(int(stop) - int(start)) / 1e6 if stop >= start else None
