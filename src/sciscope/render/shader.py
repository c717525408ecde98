"""Shader composition: ``#include`` of shared snippets and generated uniform structs.

``#include "snippets/x.wgsl"`` pastes a snippet once per module; ``#struct Name`` is
replaced by the WGSL declaration of the Python-side layout of that name (layout.py), so
each struct is written exactly once, in Python. ``#early_depth_test(mode)`` before a
fragment entry point becomes naga's ``@early_depth_test(mode)`` where the device has the
'shader-early-depth-test' feature, and nothing elsewhere. ``#if NAME`` (or ``#if !NAME``),
``#else`` and ``#endif`` keep the lines of a variant: an entry named
``"file.wgsl?NAME,OTHER"`` (see :func:`variant`) is composed with those names defined.
"""

from __future__ import annotations

import functools
import re
import threading
from pathlib import Path

import wgpu

from .layout import ALL_LAYOUTS

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)
_STRUCT = re.compile(r"^\s*#struct\s+(\w+)\s*$", re.MULTILINE)
_EARLY_DEPTH = re.compile(r"^\s*#early_depth_test\((\w+)\)\s*$", re.MULTILINE)
EARLY_DEPTH_FEATURE = "shader-early-depth-test"
_CONDITION = re.compile(r"^\s*#(if|else|endif)\b\s*(!?)(\w*)\s*$")
_LAYOUTS = {layout.name: layout for layout in ALL_LAYOUTS}


def variant(entry: str, *defines: str) -> str:
    """The name of ``entry`` composed with ``defines`` (the entry itself for none)."""
    return f"{entry}?{','.join(sorted(defines))}" if defines else entry


def _select_lines(text: str, defines: frozenset[str]) -> str:
    kept, stack = [], []
    for line in text.splitlines():
        match = _CONDITION.match(line)
        if match is None:
            if all(stack):
                kept.append(line)
            continue
        word, negated, name = match.groups()
        if word == "if":
            stack.append((name in defines) != bool(negated))
        elif not stack:
            raise ValueError(f"shader #{word} without #if")
        elif word == "else":
            stack[-1] = not stack[-1]
        else:
            stack.pop()
    if stack:
        raise ValueError("shader #if without #endif")
    return "\n".join(kept)


_SHADER_DIR = Path(__file__).resolve().parent.parent / "shaders"


@functools.cache
def read_source(path: str) -> str:
    """The text of a file under sciscope/shaders (read once: snippets are included by many
    entries, and a package-resources lookup lists the folder on every call)."""
    return (_SHADER_DIR / path).read_text()


def read_all_sources() -> None:
    """Read every shader file now (init does, while the driver starts), so that a first
    frame's compiles on the pipeline threads do not wait for files."""
    for path in _SHADER_DIR.rglob("*.wgsl"):
        read_source(path.relative_to(_SHADER_DIR).as_posix())


def compose(entry: str, early_depth: bool = False) -> str:
    """Resolve the directives of a shader file (or :func:`variant`) into one WGSL text
    (``early_depth``: the device has the early-depth-test feature)."""
    entry, _, names = entry.partition("?")
    defines = frozenset(filter(None, names.split(",")))
    seen_includes: set[str] = set()
    seen_structs: set[str] = set()

    def expand(text: str) -> str:
        def include(match: re.Match) -> str:
            path = match.group(1)
            if path in seen_includes:
                return ""
            seen_includes.add(path)
            return expand(read_source(path))

        def struct(match: re.Match) -> str:
            name = match.group(1)
            if name not in _LAYOUTS:
                raise KeyError(f"shader asks for unknown uniform struct {name!r}")
            if name in seen_structs:
                return ""
            seen_structs.add(name)
            return _LAYOUTS[name].wgsl()

        text = _INCLUDE.sub(include, text)
        return _STRUCT.sub(struct, text)

    text = _select_lines(expand(read_source(entry)), defines)
    return _EARLY_DEPTH.sub(lambda m: f"@early_depth_test({m.group(1)})" if early_depth else "",
                            text)


_modules: dict[tuple[int, str], wgpu.GPUShaderModule] = {}
_module_locks: dict[tuple[int, str], threading.Lock] = {}
_locks_guard = threading.Lock()


def shader_module(device: wgpu.GPUDevice, entry: str) -> wgpu.GPUShaderModule:
    """The compiled module of an entry shader (composed and compiled once per device; a
    thread asking while another compiles it waits for that one)."""
    key = (id(device), entry)
    module = _modules.get(key)
    if module is None:
        with _locks_guard:
            lock = _module_locks.setdefault(key, threading.Lock())
        with lock:
            module = _modules.get(key)
            if module is None:
                early = EARLY_DEPTH_FEATURE in device.features
                module = device.create_shader_module(label=entry, code=compose(entry, early))
                _modules[key] = module
    return module


def prefetch_module(device: wgpu.GPUDevice, entry: str) -> None:
    """Start compiling ``entry``'s module on a pipeline worker thread (a first frame's
    renderers name theirs before their data is uploaded). A failure is left for the
    call that needs the module, which compiles it again and raises."""
    if (id(device), entry) in _modules:
        return
    from . import pipeline_builds

    def build() -> None:
        try:
            shader_module(device, entry)
        except Exception:  # raised again by the caller that needs it
            pass

    pipeline_builds.submit(build)
