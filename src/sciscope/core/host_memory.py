"""Host memory kept for reuse: new arrays land in pages that are already mapped.

glibc's allocator serves blocks from 128 KiB up with fresh mappings and unmaps them when
they are freed, so every float32 copy a registration makes (1.2 MB for 1e5 points) is new
memory whose first write to each 4 KiB page is a page fault (~2.2 us each on a small
virtual machine: half of a 1e5-point registration with vectors). glibc raises these
thresholds by itself after the first big block is freed; :func:`keep_freed_memory` sets
them at init to the ceiling glibc's own adaptation reaches and touches a first reserve, so
the first registrations find it. The cost is memory: each malloc arena may keep up to
TRIM_THRESHOLD of freed memory mapped, as it does once glibc has adapted.
"""

from __future__ import annotations

import ctypes
import sys

import numpy as np

_M_TRIM_THRESHOLD = -1  # glibc's mallopt parameters
_M_MMAP_THRESHOLD = -3

#: blocks below this size come from the allocator's heap and return to it when freed
#: (glibc's own ceiling for the threshold it adapts)
MMAP_THRESHOLD = 32 << 20
#: free memory the heap keeps mapped at its top instead of giving it back
TRIM_THRESHOLD = 64 << 20
#: memory written once at init, freed, and so mapped for the first arrays
RESERVE_BYTES = 16 << 20
_kept: list[bool] = []  # the answer of the first call (init may run again)


def keep_freed_memory(reserve: int = RESERVE_BYTES) -> bool:
    """Where the C library is glibc: set its thresholds (above) and touch ``reserve``
    bytes of heap. Returns whether the thresholds were set (False elsewhere: other
    allocators keep their own policy). Done once a process: later calls return the first
    answer."""
    if not _kept:
        _kept.append(_set_thresholds(reserve))
    return _kept[0]


def _set_thresholds(reserve: int) -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    # musl's mallopt is a stub that returns 0
    if not (mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)
            and mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD)):
        return False
    if reserve > 0:
        np.ones(reserve, np.uint8)  # written, then freed to the heap's top
    return True
