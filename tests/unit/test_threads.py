"""Thread pools started ahead of their jobs, and parts shared by the caller and the pool."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import pytest

from sciscope._threads import run_parts, start_all


def test_run_parts_returns_every_result_in_order_once():
    pool = ThreadPoolExecutor(3)
    calls = []
    jobs = [lambda i=i: (calls.append(i), i * i)[1] for i in range(20)]
    assert run_parts(pool, jobs, 3) == [i * i for i in range(20)]
    assert sorted(calls) == list(range(20))
    pool.shutdown()


def test_the_caller_does_not_wait_for_a_thread_that_has_not_started():
    """The pool's only thread is busy: the caller runs every part itself and returns, and
    the thread, once free, finds nothing left to do."""
    pool = ThreadPoolExecutor(1)
    release = threading.Event()
    pool.submit(release.wait)  # the thread stays busy until the test lets it go
    callers = []
    jobs = [lambda i=i: (callers.append(threading.current_thread().name), i)[1]
            for i in range(6)]
    try:
        assert run_parts(pool, jobs, 1) == list(range(6))
        assert set(callers) == {threading.current_thread().name}
    finally:
        release.set()
        pool.shutdown()
    assert len(callers) == 6


def test_a_failing_part_raises_after_the_others_ran():
    pool = ThreadPoolExecutor(2)
    ran = []

    def fail():
        raise ValueError("part 3")

    jobs = [lambda i=i: ran.append(i) for i in range(6)]
    jobs[3] = fail
    with pytest.raises(ValueError, match="part 3"):
        run_parts(pool, jobs, 2)
    assert sorted(ran) == [0, 1, 2, 4, 5]
    pool.shutdown()


def test_without_a_pool_the_caller_runs_the_parts():
    assert run_parts(None, [lambda: 1, lambda: 2], 4) == [1, 2]


def test_start_all_starts_every_thread_of_the_pool():
    pool = ThreadPoolExecutor(3, thread_name_prefix="primed")
    start_all(pool, 3)
    names = {t.name for t in threading.enumerate() if t.name.startswith("primed")}
    assert len(names) == 3
    pool.shutdown()


def test_run_bands_covers_the_rows_in_order_in_up_to_twice_as_many_slices_as_workers():
    from concurrent.futures import ThreadPoolExecutor

    from sciscope._threads import run_bands

    with ThreadPoolExecutor(3) as pool:
        bands = run_bands(pool, 3, 24, lambda rows: rows)
        assert len(bands) == 6
        assert [i for rows in bands for i in range(24)[rows]] == list(range(24))
        assert len(run_bands(pool, 3, 20, lambda rows: rows)) == 5  # slices of 4
        assert run_bands(None, 1, 1, lambda rows: (rows.start, rows.stop)) == [(0, 1)]
