"""A per-user folder for things sciscope can rebuild but need not at every start.

Entries are keyed by a digest of everything they depend on, written atomically, and
optional: an unreadable or unwritable folder only means the work is done again.
hashlib, tempfile and pathlib are imported on first use: at ``import sciscope`` they were
about a third of sciscope's own import time.
"""

from __future__ import annotations

import io
import os
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from pathlib import Path


def cache_folder() -> Path:
    """$SCISCOPE_CACHE_DIR, else $XDG_CACHE_HOME/sciscope (~/.cache/sciscope)."""
    from pathlib import Path

    explicit = os.environ.get("SCISCOPE_CACHE_DIR")
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "sciscope"


def cache_path(kind: str, *parts: bytes | str, suffix: str = "") -> Path:
    """The cache file of ``kind`` for the given key parts."""
    import hashlib

    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.encode() if isinstance(part, str) else part)
        digest.update(b"\0")
    return cache_folder() / f"{kind}-{digest.hexdigest()[:32]}{suffix}"


def read_cached(path: Path) -> bytes | None:
    try:
        return path.read_bytes()
    except OSError:
        return None


def write_cached(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically; failures are ignored (no cache this time)."""
    import tempfile

    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".sciscope-", dir=path.parent)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except OSError:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


def cached_array(kind: str, parts: tuple, build, dtype) -> np.ndarray:
    """A read-only array from the cache entry of ``kind`` and ``parts``, else ``build()``
    (then written for next time). An entry of another dtype counts as missing."""
    path = cache_path(kind, *parts, suffix=".npy")
    data = read_cached(path)
    array = None
    if data is not None:
        try:
            array = np.load(io.BytesIO(data), allow_pickle=False)
        except (ValueError, OSError, EOFError):
            array = None
    if array is None or array.dtype != dtype:
        array = np.ascontiguousarray(build(), dtype=dtype)
        out = io.BytesIO()
        np.save(out, array, allow_pickle=False)
        write_cached(path, out.getvalue())
    array.setflags(write=False)
    return array
