"""``set_errors_throw_exceptions``: polyscope's switch between raising and reporting errors.

With the default (True) every public call raises as usual. With False, an exception that
escapes a public function or method is logged on the 'sciscope' logger (and printed to
stderr when that logger has no handler) and the call returns None, as polyscope does.
Only the outermost public call made while reporting is on catches: nested public calls
still raise to their caller, so internal code keeps its normal control flow (a callback
that turns reporting on inside a call, such as show(), has its own calls report).

The wrapping is applied once, in ``sciscope/__init__.py``, to the module's functions and
to the public methods of the structure and quantity classes (see :func:`wrap_public`).
"""

from __future__ import annotations

import functools
import inspect
import logging
import sys
import threading
import traceback
from typing import Any

from .core.validation import check_bool

_log = logging.getLogger("sciscope")
_state = {"throw": True}
_depth = threading.local()


def set_errors_throw_exceptions(val: bool) -> None:
    """True (default): errors raise. False: they are logged and the call returns None."""
    _state["throw"] = check_bool("val", val)


def get_errors_throw_exceptions() -> bool:
    return _state["throw"]


def error(message: str) -> None:
    """Report an error: raises RuntimeError(message) while errors throw exceptions (the
    default), else prints it (``[ERROR] message``) and returns, as polyscope does."""
    from ._logging import _check_text, emit

    text = _check_text("message", message)
    if _state["throw"]:
        raise RuntimeError(text)
    if _log.isEnabledFor(logging.ERROR):
        emit(logging.ERROR, f"[ERROR] {text}")


def terminating_error(message: str) -> None:
    """Report an error that ends the session: sciscope shuts down (see ``shutdown``), then
    RuntimeError(message) is raised while errors throw exceptions; otherwise the message
    is printed and the program exits (SystemExit with status 1), as polyscope exits."""
    from ._logging import _check_text, emit
    from ._output import shutdown

    text = _check_text("message", message)
    shutdown(allow_mid_frame_shutdown=True)
    if _state["throw"]:
        raise RuntimeError(text)
    emit(logging.ERROR, f"[ERROR] {text}")
    raise SystemExit(1)


def _report(where: str, exc: BaseException) -> None:
    msg = f"[sciscope] error in {where}: {type(exc).__name__}: {exc}"
    if _log.hasHandlers():
        _log.error(msg)
    else:
        print(msg, file=sys.stderr)
    _log.debug("".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))


_wrappers: dict = {}


def guard(func):
    """Wrap one public callable (idempotent; aliases of one function share one wrapper)."""
    if getattr(func, "__sciscope_guarded__", False):
        return func
    if func in _wrappers:
        return _wrappers[func]

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any):
        if _state["throw"]:  # the default: nothing to catch, so no depth to keep
            return func(*args, **kwargs)
        depth = getattr(_depth, "n", 0)
        _depth.n = depth + 1
        try:
            return func(*args, **kwargs)
        except Exception as exc:
            if _state["throw"] or depth:
                raise
            _report(func.__qualname__, exc)
            return None
        finally:
            _depth.n = depth

    wrapper.__sciscope_guarded__ = True
    _wrappers[func] = wrapper
    return wrapper


def wrap_public(namespace: dict, classes: tuple = ()) -> int:
    """Guard the public functions of a module namespace and the public methods of classes.

    Methods are wrapped on the class that defines them (once, even when inherited by
    several classes). Returns how many callables were wrapped.
    """
    count = 0
    for name, obj in list(namespace.items()):
        if name.startswith("_") or not inspect.isfunction(obj):
            continue
        if name in ("set_errors_throw_exceptions", "get_errors_throw_exceptions"):
            continue
        namespace[name] = guard(obj)
        count += 1
    seen: set[int] = set()
    for cls in classes:
        for klass in cls.__mro__:
            if id(klass) in seen or not klass.__module__.startswith("sciscope."):
                continue
            seen.add(id(klass))
            for name, attr in list(vars(klass).items()):
                if name.startswith("_") or not inspect.isfunction(attr):
                    continue
                if getattr(attr, "__sciscope_guarded__", False):
                    continue
                setattr(klass, name, guard(attr))
                count += 1
    return count
