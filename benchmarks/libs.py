"""Start either viewer the same way and describe what it renders on."""

from __future__ import annotations

import ctypes
from importlib import metadata

LIBS = ("polyscope", "sciscope")

GL_RENDERER = 0x1F01
GL_VERSION = 0x1F02


def load(lib: str):
    """Import ``lib`` and return the module, not yet initialized."""
    if lib == "polyscope":
        import polyscope as ps
    elif lib == "sciscope":
        import sciscope as ps
    else:
        raise ValueError(f"unknown library {lib!r}; expected one of {LIBS}")
    return ps


def init(lib: str, ps, width: int, height: int) -> None:
    """Initialize headless, set the window size and the plain 'tile' ground plane."""
    if lib == "polyscope":
        ps.set_use_prefs_file(False)
        ps.set_allow_headless_backends(True)
        ps.init("openGL3_egl")
    else:
        ps.init()
    ps.set_window_size(width, height)
    ps.set_ground_plane_mode("tile")


def gpu_timer(lib: str):
    """A function returning the last frame's GPU time in seconds (None if unmeasured), or
    None where the library or adapter cannot measure it (polyscope; no 'timestamp-query').

    sciscope times its scene and composite passes with timestamp queries; the readback
    happens after each timed frame, outside its timing."""
    if lib != "sciscope":
        return None
    from sciscope.render.engine import get_engine

    timer = get_engine().frame_graph.gpu_timer
    if not timer.available:
        return None
    timer.enabled = True

    def read() -> float | None:
        ms = timer.read_ms()
        return None if ms is None else ms / 1000.0

    return read


def adapter(lib: str) -> dict:
    """What the initialized library renders on."""
    if lib == "sciscope":
        from sciscope.render.device import get_device

        info = get_device().adapter.info
        return {"device": info.get("device", "?"), "backend_type": info.get("backend_type", "?")}
    return {"device": _gl_string(GL_RENDERER) or "OpenGL (EGL)",
            "backend_type": "OpenGL " + (_gl_string(GL_VERSION) or "(EGL)")}


def _gl_string(name: int) -> str | None:
    """glGetString on the current context, or None where libGL can't be reached."""
    for soname in ("libOpenGL.so.0", "libGL.so.1"):
        try:
            fn = ctypes.CDLL(soname).glGetString
        except (OSError, AttributeError):
            continue
        fn.restype = ctypes.c_char_p
        fn.argtypes = [ctypes.c_uint]
        value = fn(name)
        return value.decode(errors="replace") if value else None
    return None


def versions(lib: str) -> dict:
    """Versions of the library and the packages it renders through."""
    names = {"polyscope": ("polyscope",), "sciscope": ("sciscope", "wgpu")}[lib]
    out = {}
    for name in names + ("numpy",):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out
