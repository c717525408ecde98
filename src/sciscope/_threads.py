"""Starting a thread pool's threads ahead of its first jobs."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

#: how long the primer jobs wait for each other before giving up (they only start threads)
_MEET_SECONDS = 5.0


def start_all(pool: ThreadPoolExecutor, count: int) -> None:
    """Make ``pool`` start ``count`` threads now, without waiting for them.

    A pool starts a thread per submitted job until it has its maximum, and each start
    waits until the new thread holds the interpreter lock. Inside a busy first frame that
    wait was ~2 ms a thread (eight pipeline workers: ~14 ms on an H200 host). Jobs that
    meet at a barrier make the pool start one thread each; they end once all have met.
    """
    meet = threading.Barrier(count, timeout=_MEET_SECONDS)
    for _ in range(count):
        pool.submit(meet.wait)
