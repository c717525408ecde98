"""Thread pools: their threads started ahead of their first jobs, and jobs shared by the
caller and the pool."""

from __future__ import annotations

import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")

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


def run_parts(pool: ThreadPoolExecutor | None, jobs: list[Callable[[], T]],
              helpers: int) -> list[T]:
    """The results of ``jobs`` (in order), run by the caller and up to ``helpers`` of the
    pool's threads, each taking the next job nobody has started.

    The caller works too, and waits only for jobs already started: a thread that wakes
    late finds nothing left. (On a two-core virtual machine a pool thread idle since init
    took 10-18 ms to start running, where a 1e6-point cast takes 2 ms on one core.) The
    first error a job raises is raised here, once every started job has ended."""
    count = len(jobs)
    results: list = [None] * count
    if pool is None or helpers < 1 or count < 2:
        return [job() for job in jobs]
    claim = iter(range(count))  # next() on it is atomic under the interpreter lock
    lock = threading.Lock()
    left = [count]
    errors: list[BaseException] = []
    finished = threading.Event()

    def work() -> None:
        for i in claim:
            try:
                results[i] = jobs[i]()
            except BaseException as exc:  # re-raised by the caller
                with lock:
                    errors.append(exc)
            with lock:
                left[0] -= 1
                if left[0] == 0:
                    finished.set()

    for _ in range(min(helpers, count - 1)):
        pool.submit(work)
    work()
    finished.wait()
    if errors:
        raise errors[0]
    return results


def run_bands(pool: ThreadPoolExecutor | None, workers: int, count: int,
              job: Callable[[slice], T]) -> list[T]:
    """``job(rows)`` for consecutive slices covering ``range(count)`` (in order), run as
    :func:`run_parts` by the caller and ``workers - 1`` of the pool's threads. There are
    up to twice as many slices as workers, so that the caller takes the share of a thread
    slow to start."""
    step = max(1, -(-count // (2 * workers)))
    return run_parts(pool, [lambda rows=slice(i, i + step): job(rows)
                            for i in range(0, count, step)], workers - 1)
