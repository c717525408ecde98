"""Freed host memory kept for reuse: new arrays after init write into mapped pages."""

from __future__ import annotations

import json
import platform
import subprocess
import sys

import pytest

pytestmark = pytest.mark.skipif(platform.libc_ver()[0] != "glibc",
                                reason="the thresholds are glibc's")

# A fresh interpreter, so glibc's thresholds start at their defaults: the page faults of
# writing a new 3 MiB array (under numpy's huge-page size) after one of the same size was
# written and freed, with and without keep_freed_memory (or init) first. By default the
# first is unmapped when freed and the second takes fresh pages; kept, the second reuses
# the first's. The faults are the main thread's: init's workers build pipelines meanwhile.
_PROBE = """
import json, resource, sys
import numpy as np
from sciscope.core.host_memory import keep_freed_memory
kept = keep_freed_memory() if sys.argv[1] == "kept" else None
if sys.argv[1] == "init":
    import sciscope
    sciscope.init("offscreen")
np.ones(3 << 20, np.uint8)
before = resource.getrusage(resource.RUSAGE_THREAD).ru_minflt
a = np.empty(3 << 20, np.uint8)
a.fill(1)
print(json.dumps({"kept": kept,
                  "faults": resource.getrusage(resource.RUSAGE_THREAD).ru_minflt - before}))
"""


def _probe(mode: str) -> dict:
    out = subprocess.run([sys.executable, "-c", _PROBE, mode], capture_output=True,
                         text=True, check=True, timeout=120)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_freed_memory_is_reused_after_keep_freed_memory():
    plain, kept = _probe("plain"), _probe("kept")
    assert kept["kept"] is True
    assert plain["faults"] >= 600  # 768 pages of fresh memory
    assert kept["faults"] < 100


def test_init_keeps_freed_memory():
    """A fresh process's init sets the thresholds."""
    assert _probe("init")["faults"] < 100
