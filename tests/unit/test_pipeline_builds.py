"""Objects built on worker threads: started once, handed over when done, retried after
a failure."""

from __future__ import annotations

import threading
from concurrent.futures import Future

import pytest

from sciscope.render import pipeline_builds


def test_a_started_build_runs_once_on_a_worker_thread():
    slots, ran_on, gate = {}, [], threading.Event()

    def build():
        gate.wait(10)
        ran_on.append(threading.current_thread().name)
        return "pipeline"

    first = pipeline_builds.start(slots, "k", build)
    assert isinstance(first, Future) and pipeline_builds.start(slots, "k", build) is first
    gate.set()
    assert pipeline_builds.made(slots, "k", build) == "pipeline"
    assert slots == {"k": "pipeline"} and len(ran_on) == 1
    assert ran_on[0].startswith("sciscope-pipeline")
    assert pipeline_builds.start(slots, "k", build) == "pipeline"  # made: not started again


def test_made_builds_on_the_calling_thread_where_nothing_was_started():
    slots = {}
    assert pipeline_builds.made(slots, "k", lambda: threading.current_thread().name) == \
        threading.current_thread().name


def test_a_failed_build_is_raised_to_the_caller_and_forgotten():
    slots, calls = {}, []

    def build():
        calls.append(1)
        if len(calls) == 1:
            raise ValueError("no such entry point")
        return "pipeline"

    pipeline_builds.start(slots, "k", build)
    with pytest.raises(ValueError, match="no such entry point"):
        pipeline_builds.made(slots, "k", build)
    assert "k" not in slots
    assert pipeline_builds.made(slots, "k", build) == "pipeline" and len(calls) == 2


def test_resolved_leaves_plain_values_alone():
    assert pipeline_builds.resolved("pipeline") == "pipeline"
    future = Future()
    future.set_result("pipeline")
    slots = {"k": future}
    assert pipeline_builds.resolved(future, slots, "k") == "pipeline" and slots["k"] == \
        "pipeline"
