"""Polyscope's verbosity settings, mapped onto the ``sciscope`` logger."""

from __future__ import annotations

import logging

from .core.validation import check_int

log = logging.getLogger("sciscope")
_prefix = {"text": "[sciscope] "}


def set_verbosity(level: int) -> None:
    """0: errors only, 1: warnings, 2 or more: information (polyscope's levels)."""
    v = check_int("level", level, low=0)
    log.setLevel(logging.ERROR if v == 0 else logging.WARNING if v == 1 else logging.INFO)


def set_print_prefix(prefix: str) -> None:
    """Text that starts each message sciscope prints."""
    if not isinstance(prefix, str):
        raise TypeError(f"'prefix' must be a string, got {type(prefix).__name__}")
    _prefix["text"] = prefix
    for handler in log.handlers:
        handler.setFormatter(logging.Formatter(prefix + "%(message)s"))
