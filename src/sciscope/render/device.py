"""Adapter and device selection."""

from __future__ import annotations

import os
import threading
from dataclasses import dataclass

import wgpu

from .cffi_setup import import_wgpu_native

NO_ADAPTER_HELP = (
    "sciscope found no GPU adapter. On Linux without a GPU, install the Vulkan CPU "
    "renderer: `sudo apt-get install mesa-vulkan-drivers` (it provides lavapipe). "
    "Set SCISCOPE_ADAPTER to a part of an adapter's name to pick one explicitly."
)

OPTIONAL_FEATURES = ("float32-blendable", "timestamp-query", "float32-filterable",
                     "shader-early-depth-test", "shader-int64", "shader-int64-atomic-all-ops")


@dataclass
class DeviceInfo:
    device: wgpu.GPUDevice
    adapter: wgpu.GPUAdapter
    features: frozenset[str]
    max_storage_binding: int

    @property
    def software(self) -> bool:
        """Whether the adapter rasterizes on the CPU (lavapipe, llvmpipe, WARP)."""
        return str(self.adapter.info.get("adapter_type", "")).upper() == "CPU"

    @property
    def adapter_name(self) -> str:
        info = self.adapter.info
        return f"{info.get('device', '?')} ({info.get('backend_type', '?')})"


_current: DeviceInfo | None = None

adapter_index: int | None = None
"""The adapter to use, by its place in wgpu's list (``set_egl_device_index``); None: the
SCISCOPE_ADAPTER variable, else wgpu's high-performance choice."""


def _pick_adapter() -> wgpu.GPUAdapter:
    if adapter_index is not None:
        adapters = wgpu.gpu.enumerate_adapters_sync()
        if adapter_index < len(adapters):
            return adapters[adapter_index]
        names = [a.info.get("device", "?") for a in adapters]
        raise RuntimeError(f"set_egl_device_index({adapter_index}) matches no adapter: "
                           f"found {len(names)}: {names}")
    wanted = os.environ.get("SCISCOPE_ADAPTER", "").strip().lower()
    if wanted:
        for adapter in wgpu.gpu.enumerate_adapters_sync():
            info = adapter.info
            label = " ".join(str(info.get(k, "")) for k in ("device", "vendor", "description"))
            if wanted in label.lower() or wanted == str(info.get("adapter_type", "")).lower():
                return adapter
        names = [a.info.get("device", "?") for a in wgpu.gpu.enumerate_adapters_sync()]
        raise RuntimeError(f"SCISCOPE_ADAPTER={wanted!r} matches no adapter; found {names}")
    adapter = wgpu.gpu.request_adapter_sync(power_preference="high-performance")
    if adapter is None:
        raise RuntimeError(NO_ADAPTER_HELP)
    return adapter


def reset_device() -> None:
    """Forget the shared device: the next :func:`get_device` requests a new one."""
    global _current, _pending
    _current = _pending = None


class _DeviceRequest(threading.Thread):
    """The shared device made on a thread: wgpu-native releases the GIL while it starts
    the driver and opens the device, so the caller can go on importing meanwhile. The
    thread then does the driver's one-time work (render/warm_up.py) while the caller
    sets up the engine. It is not a daemon: an exit waits for it."""

    def __init__(self) -> None:
        super().__init__(name="sciscope-device")
        self.info: DeviceInfo | None = None
        self.error: BaseException | None = None
        self.ready = threading.Event()

    def run(self) -> None:
        try:
            self.info = _create_device()
        except BaseException as exc:  # handed to the thread that asks for the device
            self.error = exc
        finally:
            self.ready.set()
        if self.info is None:
            return
        from .warm_up import warm_up

        try:
            warm_up(self.info.device)
        except Exception:  # only a head start: the first frame does this work otherwise
            pass

    def result(self) -> DeviceInfo:
        self.ready.wait()
        if self.error is not None:
            raise self.error
        return self.info


_pending: _DeviceRequest | None = None  # started, not yet taken by get_device


def request_device_in_background() -> None:
    """Start making the shared device on a thread (see :func:`get_device`), unless it
    exists or is being made."""
    global _pending
    if _current is not None or _pending is not None:
        return
    import_wgpu_native()
    from ..core import validation  # noqa: F401  (imported here, not on the thread)

    _pending = _DeviceRequest()
    _pending.start()


def get_device() -> DeviceInfo:
    """The shared device, created on first use with the limits sciscope relies on (or
    taken from :func:`request_device_in_background`)."""
    global _current, _pending
    if _current is not None:
        return _current
    if _pending is not None:
        request, _pending = _pending, None
        _current = request.result()
    else:
        _current = _create_device()
    return _current


def on_a_gpu(choice: bool | None) -> bool:
    """``choice`` where it is set; where None, whether the device is a GPU (not a CPU
    rasterizer, whose frames already use every core): the default of the switches that
    only pay on a GPU."""
    return not get_device().software if choice is None else choice


def _create_device() -> DeviceInfo:
    import_wgpu_native()
    try:
        adapter = _pick_adapter()
    except RuntimeError as exc:
        if "matches no adapter" in str(exc):
            raise
        raise RuntimeError(f"{NO_ADAPTER_HELP} ({exc})") from None
    features = [f for f in OPTIONAL_FEATURES if f in adapter.features]
    limits = adapter.limits
    required_limits = {
        "max-storage-buffer-binding-size": limits["max-storage-buffer-binding-size"],
        "max-buffer-size": limits["max-buffer-size"],
        "max-storage-buffers-per-shader-stage": min(
            limits["max-storage-buffers-per-shader-stage"], 16
        ),
    }
    device = adapter.request_device_sync(
        label="sciscope", required_features=features, required_limits=required_limits
    )
    from ..core import validation  # registration checks arrays against this device

    validation.GPU_MAX_BUFFER_BYTES = int(device.limits["max-buffer-size"])
    return DeviceInfo(
        device=device,
        adapter=adapter,
        features=frozenset(features),
        max_storage_binding=int(limits["max-storage-buffer-binding-size"]),
    )
