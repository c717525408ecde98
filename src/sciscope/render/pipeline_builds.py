"""Pipelines made on worker threads, so that a first frame compiles several at once.

A driver compiles a pipeline's shaders when it is created, and wgpu-native releases the
GIL meanwhile. On an NVIDIA H200 with its shader cache empty, six of sciscope's
pipelines took 323 ms made one after another and 84-90 ms made on a thread each.
Callers that know a pipeline they will need :func:`start` it; :func:`made` then hands
it over, waiting for its thread if it is not finished yet.
"""

from __future__ import annotations

import os
from collections.abc import Callable, MutableMapping
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

_pool: ThreadPoolExecutor | None = None
WORKERS = min(8, os.cpu_count() or 2)


def _workers() -> ThreadPoolExecutor:
    global _pool
    if _pool is None:
        _pool = ThreadPoolExecutor(max_workers=WORKERS, thread_name_prefix="sciscope-pipeline")
    return _pool


def submit(build: Callable[[], Any]) -> Future:
    """Run ``build()`` on a worker thread."""
    return _workers().submit(build)


def start_workers() -> None:
    """Start the worker threads now (init does, while the driver starts), not one by one
    in a first frame's first builds."""
    from .._threads import start_all

    start_all(_workers(), WORKERS)


def start(slots: MutableMapping, key: Any, build: Callable[[], Any]) -> Any:
    """``slots[key]``, or a Future of it where ``build()`` is now running on a worker
    thread (not started again while it runs). A build that has finished is handed over
    (and kept) as built; a failed one stays a Future, for :func:`made` to raise."""
    value = slots.get(key)
    if value is None:
        value = slots[key] = submit(build)
    elif isinstance(value, Future) and value.done() and value.exception() is None:
        value = slots[key] = value.result()
    return value


def made(slots: MutableMapping, key: Any, build: Callable[[], Any]) -> Any:
    """``slots[key]``: built now where missing, waited for where a thread builds it. A
    failed build is forgotten, so the next call tries again."""
    value = slots.get(key)
    if value is None:
        value = slots[key] = build()
    elif isinstance(value, Future):
        value = resolved(value, slots, key)
    return value


def fetch(slots: MutableMapping, key: Any, build: Callable[[], Any],
          soon: bool = False) -> Any:
    """:func:`start` when ``soon`` (the caller takes it later), else :func:`made`."""
    return (start if soon else made)(slots, key, build)


def resolved(value: Any, slots: MutableMapping | None = None, key: Any = None) -> Any:
    """``value``, or the result of the Future it is (kept in ``slots[key]`` if given)."""
    if not isinstance(value, Future):
        return value
    try:
        result = value.result()
    except BaseException:
        if slots is not None and slots.get(key) is value:
            del slots[key]
        raise
    if slots is not None:
        slots[key] = result
    return result
