"""Initialization, shutdown, backend options and image output (init, shutdown, screenshot,
screenshot_to_buffer)."""

from __future__ import annotations

import atexit
import gc
import os
import sys

import numpy as np

from .core.scene import scene
from .core.validation import check_bool, check_int

_state = {"initialized": False, "backend": None, "screenshot_index": 0, "at_exit": False,
          "allow_headless": True, "use_prefs_file": True, "render_error_checks": False,
          "screenshot_extension": ".png"}

HEADLESS_BACKENDS = ("openGL3_egl", "openGL_mock", "offscreen")

# Polyscope backend strings, mapped onto rendercanvas backends (None: choose automatically).
BACKENDS = {
    None: None,
    "": None,
    "auto": None,
    "openGL3_glfw": "glfw",
    "openGL3_egl": "offscreen",
    "openGL_mock": "offscreen",
    "glfw": "glfw",
    "qt": "qt",
    "jupyter": "jupyter",
    "offscreen": "offscreen",
}


def init(backend: str | None = None) -> None:
    """Create the GPU device. ``backend`` takes polyscope's strings or a rendercanvas name.

    Raises
    ------
    ValueError
        For an unknown backend name.
    RuntimeError
        When no GPU adapter exists (the message names the driver to install), or when
        there is no display while :func:`set_allow_headless_backends` is off and
        ``backend`` is not a headless one.
    """
    if backend not in BACKENDS:
        raise ValueError(f"'backend' must be one of {[b for b in BACKENDS if b]}, got {backend!r}")
    if not _state["allow_headless"] and backend not in HEADLESS_BACKENDS:
        from .app.window import _display_problem

        problem = _display_problem()
        if problem is not None:
            raise RuntimeError(
                f"sciscope.init() found no display ({problem}) and headless rendering is "
                "off (set_allow_headless_backends(False)). Call "
                "set_allow_headless_backends(True), pass backend='openGL3_egl', or run "
                "under a display (e.g. `xvfb-run`).")
    from .render.device import request_device_in_background

    request_device_in_background()  # the driver starts while the render modules import
    from .core.host_memory import keep_freed_memory
    from .render.engine import get_engine, prepare_first_frame

    # While the driver starts on its thread:
    _first_full_collection()
    keep_freed_memory()
    if not _state["at_exit"]:
        atexit.register(_freeze_objects_at_exit)
        _state["at_exit"] = True
    _start_worker_threads()
    _read_defaults()
    get_engine()
    prepare_first_frame()
    # Last, so that the readers' code is still in the caches for the registration that
    # most scripts make next (a 1e4-edge network's first: ~110 -> ~95 us).
    from .render.warm_up import warm_readers

    warm_readers()
    _state["initialized"] = True
    _state["backend"] = BACKENDS[backend]


def _first_full_collection() -> None:
    """Run the process's first full garbage collection now, if it is still due.

    Until one has run, the collector starts a full collection at its next chance, and the
    GPU libraries' imports leave some 40,000 tracked objects: that pause (10-20 ms on a
    small CPU) would fall into whatever comes next, a registration or a frame. Later ones
    are left to the collector's own schedule."""
    if gc.isenabled() and gc.get_stats()[2]["collections"] == 0:
        gc.collect()


def _freeze_objects_at_exit() -> None:
    """Spare the interpreter's shutdown its walks over every object still alive.

    After the exit handlers, the interpreter collects garbage while it takes the modules
    down, each collection visiting every tracked object the GPU and array libraries made
    (~60 ms of a half-second script on a small CPU). Python promises no finalizer to an
    object still alive at exit, and objects freed by their reference counts are freed as
    before; only cycles left at exit are skipped."""
    gc.freeze()


def _start_worker_threads() -> None:
    """Start the pipeline and cast threads, which a first frame and the first big
    registration would otherwise start one by one."""
    from .core.validation import cast_threads
    from .render.pipeline_builds import start_workers

    start_workers()
    cast_threads(start=True)


def _read_defaults() -> None:
    """The shader sources, default material and colormap read from files (a first
    frame's share that no data decides); a failure is left for the frame to meet."""
    from .render.warm_up import read_defaults

    try:
        read_defaults()
    except Exception:  # (a broken user cache entry, an unreadable file): only a head start
        pass


def is_initialized() -> bool:
    return _state["initialized"]


def shutdown(allow_mid_frame_shutdown: bool = False) -> None:
    """Close the window, remove everything from the scene (see ``remove_everything``),
    clear the user callback and release the GPU device; a later :func:`init` (or any call
    that renders) starts afresh. Scene options and the camera are kept, as in polyscope.

    Raises
    ------
    RuntimeError
        When called during a frame (from a user callback) without
        ``allow_mid_frame_shutdown=True``; nothing is shut down then.
    """
    check_bool("allow_mid_frame_shutdown", allow_mid_frame_shutdown)
    from .app import flight, window
    from .app.state import _state as window_state

    win = window_state.window
    if not allow_mid_frame_shutdown and (window.in_user_callback()
                                         or (win is not None and win.drawing)):
        raise RuntimeError("shutdown() was called during a frame (from a user callback); "
                           "call it after show() returns, or pass "
                           "allow_mid_frame_shutdown=True")
    if win is not None and not win.closed:
        window._close_window(win)  # a frame in progress sees the closed canvas and stops
    from ._registration import remove_everything

    remove_everything()
    window.clear_user_callback()
    flight.cancel()
    if "sciscope.render.engine" in sys.modules:  # else no device was ever made
        from .render.engine import reset_engine

        reset_engine()
    _state["initialized"] = False
    _state["backend"] = None


def set_allow_headless_backends(b: bool) -> None:
    """Whether :func:`init` may render without a display (default True in sciscope).

    With False, ``init()`` with an automatic backend raises RuntimeError where no window can
    open (Linux without DISPLAY/WAYLAND_DISPLAY), as polyscope refuses to start there; a
    headless backend named explicitly ('openGL3_egl', 'openGL_mock', 'offscreen') still
    works. Screenshots never need a display."""
    _state["allow_headless"] = check_bool("b", b)


def is_headless() -> bool:
    """Whether sciscope renders without a window: the backend given to :func:`init` is a
    headless one, or no display exists to open a window on."""
    if _state["backend"] == "offscreen":
        return True
    from .app.window import has_display

    return not has_display()


def get_render_engine_backend_name() -> str:
    """'wgpu', followed by the adapter's graphics API once the device exists, e.g.
    'wgpu (Vulkan)' (polyscope names its OpenGL backend here)."""
    if "sciscope.render.device" in sys.modules:
        from .render import device

        if device._current is not None:
            return f"wgpu ({device._current.adapter.info.get('backend_type', '?')})"
    return "wgpu"


def set_use_prefs_file(v: bool) -> None:
    """Accepted for polyscope scripts and stored: sciscope reads and writes no preferences
    file (polyscope's keeps the window size and position), whatever this says."""
    _state["use_prefs_file"] = check_bool("v", v)


def set_enable_render_error_checks(b: bool) -> None:
    """Accepted and stored. Polyscope checks OpenGL's error flag after each call when on;
    wgpu validates every GPU call always, and a failure raises sciscope's GPUError naming
    the public call, so there is nothing to switch."""
    _state["render_error_checks"] = check_bool("b", b)


def set_egl_device_index(i: int) -> None:
    """Render on the ``i``-th adapter wgpu lists (``wgpu.gpu.enumerate_adapters_sync()``),
    the counterpart of polyscope's EGL device index; -1 (the default) picks automatically.

    Call it before :func:`init`: the device, once made, stays until :func:`shutdown`
    (a warning says so). An index past the list makes init raise RuntimeError naming the
    adapters found. The index takes precedence over the SCISCOPE_ADAPTER variable."""
    index = check_int("i", i, low=-1)
    from .render import device

    device.adapter_index = None if index < 0 else index
    if device._current is not None:
        from ._logging import warning

        warning("set_egl_device_index() called after the device was made",
                "it applies after shutdown() and the next init()")


def set_screenshot_extension(ext: str) -> None:
    """The file type :func:`screenshot` writes when it names the file itself: '.png'
    (default), '.jpg', '.jpeg', '.bmp' or '.tga' (the leading dot may be left out).

    Raises
    ------
    ValueError, TypeError
        For another extension or a non-string.
    """
    if not isinstance(ext, str):
        raise TypeError(f"'ext' must be a string, got {type(ext).__name__}")
    norm = ext.lower() if ext.startswith(".") else "." + ext.lower()
    if norm not in SCREENSHOT_FORMATS:
        raise ValueError(f"'ext' must be one of {sorted(SCREENSHOT_FORMATS)}, got {ext!r}")
    _state["screenshot_extension"] = norm


def screenshot_to_buffer(transparent_bg: bool = True, vertical_flip: bool = True,
                         include_UI: bool = False) -> np.ndarray:  # noqa: N803
    """Render the scene at the window size: (H, W, 4) uint8 RGBA, top row first."""
    check_bool("transparent_bg", transparent_bg)
    check_bool("vertical_flip", vertical_flip)
    check_bool("include_UI", include_UI)
    from .render.engine import run_on_engine

    ui = _ui_layer() if include_UI else None

    img = run_on_engine("screenshot_to_buffer", lambda engine: engine.render_to_array(
        scene, transparent_bg=transparent_bg, ui=ui))
    return img if vertical_flip else img[::-1].copy()


def _ui_layer():
    """The UI drawn into screenshots with ``include_UI=True`` (None without imgui-bundle)."""
    try:
        from .ui import current_layer

        return current_layer()
    except ImportError as exc:
        import logging

        logging.getLogger("sciscope").warning("screenshot without the UI: %s", exc)
        return None


def screenshot(filename: str | os.PathLike | None = None, transparent_bg: bool = True,
               include_UI: bool = False) -> str:  # noqa: N803
    """Save a PNG (or JPEG, by extension) of the scene; returns the path written.

    Without a filename, writes ``screenshot_000000.png`` and counts up (the extension is
    :func:`set_screenshot_extension`'s). The file is written to a temporary name and moved
    into place, so it is never left truncated.
    """
    if filename is None:
        filename = f"screenshot_{_state['screenshot_index']:06d}{_state['screenshot_extension']}"
        _state["screenshot_index"] += 1
    if not isinstance(filename, (str, os.PathLike)):
        raise TypeError(f"'filename' must be a path, got {type(filename).__name__}")
    path = os.fspath(filename)
    ext = os.path.splitext(path)[1].lower()
    formats = SCREENSHOT_FORMATS
    if ext not in formats:
        raise ValueError(f"'filename' must end in one of {sorted(formats)}, got {path!r}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"'filename' folder does not exist: {folder}")
    img = screenshot_to_buffer(transparent_bg=transparent_bg, include_UI=include_UI)
    save_image(img, path, formats[ext])
    return path


SCREENSHOT_FORMATS = {".png": "PNG", ".jpg": "JPEG", ".jpeg": "JPEG", ".bmp": "BMP",
                      ".tga": "TGA"}


def save_image(img: np.ndarray, path: str, fmt: str = "PNG") -> None:
    """Write an RGBA uint8 image atomically (temporary file, then rename)."""
    import tempfile

    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".sciscope-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            if fmt == "PNG":
                from ._png import encode_png

                fh.write(encode_png(img))
            else:
                from PIL import Image

                pil = Image.fromarray(img, "RGBA")
                (pil.convert("RGB") if fmt in ("JPEG", "BMP") else pil).save(fh, format=fmt)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the usual file mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
