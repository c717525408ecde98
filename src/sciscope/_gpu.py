"""GPU errors raised by sciscope's public calls, and what the render device is.

A GPU error during a frame (validation, out of memory, internal) surfaces as
:class:`GPUError` naming the call that failed; a lost device is recreated, with its caches
and renderers, on the next call that renders (the scene lives in the structures, so nothing
of it is lost). This module does not import wgpu: the render engine raises these classes.
"""

from __future__ import annotations

from typing import Any


class GPUError(RuntimeError):
    """A GPU error during a frame; the scene is unchanged and the process goes on."""


class GPUOutOfMemoryError(GPUError, MemoryError):
    """The GPU ran out of memory: free or shrink structures (or lower ssaa_factor)."""


def render_device_info() -> dict[str, Any]:
    """The render device: adapter name, vendor, backend, adapter type, features, limits.

    Creates the device if no call has rendered yet (raises RuntimeError without an adapter).
    """
    from .render.engine import get_engine

    info = get_engine().info
    adapter = info.adapter.info
    return {
        "adapter": str(adapter.get("device", "?")),
        "vendor": str(adapter.get("vendor", "")),
        "description": str(adapter.get("description", "")),
        "backend": str(adapter.get("backend_type", "?")),
        "adapter_type": str(adapter.get("adapter_type", "?")),
        "features": sorted(info.features),
        "limits": {k: int(v) for k, v in info.device.limits.items()},
    }
