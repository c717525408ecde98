"""Polyscope's verbosity settings and messages, mapped onto the ``sciscope`` logger.

``info``/``warning``/``error`` print with the print prefix. When the ``sciscope`` logger (or
one above it) has handlers, the message goes to them as a log record instead, so an
application's logging setup receives it.
"""

from __future__ import annotations

import logging
import sys

from .core.validation import check_bool, check_int

log = logging.getLogger("sciscope")
_prefix = {"text": "[sciscope] "}
_verbosity = {"level": 2}  # polyscope's default
_warn_invalid = {"on": True}  # polyscope's default


def set_verbosity(level: int) -> None:
    """0: errors only, 1: warnings, 2 or more: information (polyscope's levels).

    :func:`info` messages print while their own level is below this one."""
    v = check_int("level", level, low=0)
    _verbosity["level"] = v
    log.setLevel(logging.ERROR if v == 0 else logging.WARNING if v == 1 else logging.INFO)


def set_print_prefix(prefix: str) -> None:
    """Text that starts each message sciscope prints."""
    _prefix["text"] = _check_text("prefix", prefix)
    for handler in log.handlers:
        handler.setFormatter(logging.Formatter(prefix + "%(message)s"))


def _check_text(name: str, value: object) -> str:
    if not isinstance(value, str):
        raise TypeError(f"'{name}' must be a string, got {type(value).__name__}")
    return value


def emit(level: int, text: str) -> None:
    """Hand ``text`` to the logger's filters and handlers, or print it (information to
    stdout, the rest to stderr) where no handler exists; the logger's level is not
    consulted (callers decide)."""
    prefixed = text if log.handlers else _prefix["text"] + text  # handlers format their own
    record = log.makeRecord(log.name, level, "(sciscope)", 0, prefixed, None, None)
    if log.hasHandlers():
        log.handle(record)
    elif log.filter(record):
        stream = sys.stdout if level < logging.WARNING else sys.stderr
        print(prefixed, file=stream, flush=True)


def info(message: str, verbosity: int = 0) -> None:
    """Print ``message`` when ``verbosity`` is below the level of :func:`set_verbosity`
    (2 by default, so a plain ``info(message)`` prints), as polyscope does."""
    text = _check_text("message", message)
    v = check_int("verbosity", verbosity)
    if _verbosity["level"] > v:
        emit(logging.INFO, text)


def warning(message: str, detail: str = "") -> None:
    """Print a warning, with ``detail`` after it when given (silenced by
    ``set_verbosity(0)``). It goes through the 'sciscope' logger's filters and handlers
    as sciscope's own warnings do."""
    text = _check_text("message", message)
    extra = _check_text("detail", detail)
    if log.isEnabledFor(logging.WARNING):
        emit(logging.WARNING, f"[WARNING] {text}" + (f" --- {extra}" if extra else ""))


def set_warn_for_invalid_values(b: bool) -> None:
    """Warn when quantity data holds NaN or inf values (default True, as polyscope).

    Positions and most quantities reject non-finite values with a ValueError whatever this
    says; the warning concerns the data sciscope accepts with NaN: scalar quantities
    (NaN marks a missing value) and scalar images."""
    _warn_invalid["on"] = check_bool("b", b)


def get_warn_for_invalid_values() -> bool:
    return _warn_invalid["on"]


def warn_invalid_values(name: str) -> None:
    """The warning for NaN or inf values found in the data named ``name``, if enabled."""
    if _warn_invalid["on"]:
        warning("Invalid +-inf or NaN values detected",
                f"in buffer: {name} (set_warn_for_invalid_values(False) disables this)")
