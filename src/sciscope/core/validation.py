"""Argument checks used by every public entry.

Each check raises ``ValueError`` or ``TypeError`` naming the argument, before any state
changes, so a rejected call leaves the scene as it was.
"""

from __future__ import annotations

import math
import os
import typing
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._threads import run_bands, start_all
from .blas import sum_of_squares


def _physical_memory() -> int | None:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):
        return None


#: The largest array (in bytes, after conversion) a public entry accepts: the machine's
#: memory. Without it, a 10-billion-element request would be allocated (overcommitted)
#: and the process killed by the OS instead of getting an exception.
MAX_ARRAY_BYTES: int | None = _physical_memory()


def check_array_bytes(name: str, size: int, itemsize: int) -> None:
    """Raise MemoryError, naming the argument and the limit, for arrays that cannot fit."""
    nbytes = int(size) * int(itemsize)
    if MAX_ARRAY_BYTES is not None and nbytes > MAX_ARRAY_BYTES:
        raise MemoryError(
            f"'{name}' needs {nbytes:,} bytes, more than this machine's memory "
            f"({MAX_ARRAY_BYTES:,} bytes)"
        )


#: The render device's 'max-buffer-size', set once a device exists (None before): arrays
#: uploaded as one GPU buffer are checked against it at registration, not at draw time.
GPU_MAX_BUFFER_BYTES: int | None = None


def check_gpu_buffer_bytes(name: str, nbytes: int) -> None:
    """Raise MemoryError, naming the argument, for data bigger than one GPU buffer."""
    if GPU_MAX_BUFFER_BYTES is not None and int(nbytes) > GPU_MAX_BUFFER_BYTES:
        raise MemoryError(
            f"'{name}' needs {int(nbytes):,} bytes on the GPU, more than its max buffer "
            f"size (max-buffer-size = {GPU_MAX_BUFFER_BYTES:,} bytes)"
        )


def _describe(values: Any) -> str:
    if isinstance(values, np.ndarray):
        return f"array of shape {values.shape} and dtype {values.dtype}"
    return type(values).__name__


def as_array(
    name: str,
    values: Any,
    shape: Sequence[int | None | tuple[int, ...]],
    dtype: type | np.dtype = np.float32,
    *,
    finite: bool = True,
    count: int | None = None,
    copy: bool = False,
) -> np.ndarray:
    """Convert ``values`` to a C-contiguous array of ``dtype`` and check its shape.

    ``shape`` lists one entry per axis: an int (exact), ``None`` (any) or a tuple of
    allowed sizes. ``count`` fixes the first axis. Integer targets reject fractional
    and negative input; float targets reject NaN/inf when ``finite``. ``copy``: never
    return the caller's own memory (big float arrays are copied by the cast threads).
    """
    target = np.dtype(dtype)
    short = _short_float_cast(values, shape, target, finite, count)
    if short is not None:
        return short
    if values is None:
        raise TypeError(f"'{name}' must be an array, got None")
    if isinstance(values, (str, bytes, dict, set)):
        raise TypeError(f"'{name}' must be a numeric array, got {type(values).__name__}")
    try:
        arr = np.asarray(values)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"'{name}' could not be read as an array: {exc}") from None
    if arr.dtype == object or arr.dtype.kind in "USVMm":
        raise TypeError(f"'{name}' must hold numbers, got {_describe(arr)}")
    if arr.dtype.kind == "c":
        raise TypeError(f"'{name}' must hold real numbers, got complex values")
    if arr.ndim != len(shape):
        expect = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"'{name}' must have shape {expect}, got {_describe(arr)}")
    for axis, want in enumerate(shape):
        have = arr.shape[axis]
        if want is None:
            continue
        allowed = want if isinstance(want, tuple) else (want,)
        if have not in allowed:
            choices = " or ".join(str(a) for a in allowed)
            raise ValueError(
                f"'{name}' must have {choices} entries along axis {axis}, got {_describe(arr)}"
            )
    if count is not None and arr.shape[0] != count:
        raise ValueError(
            f"'{name}' must have {count} entries (one per element), got {arr.shape[0]}"
        )
    check_array_bytes(name, arr.size, max(target.itemsize, arr.dtype.itemsize))
    if target.kind in "iu":
        if arr.dtype.kind == "b":
            raise TypeError(f"'{name}' must hold integer indices, got booleans")
        if arr.dtype.kind == "f":
            if arr.size and not np.all(np.isfinite(arr)):
                raise ValueError(f"'{name}' must hold finite integer indices")
            if arr.size and not np.all(arr == np.round(arr)):
                raise ValueError(f"'{name}' must hold whole numbers, got fractional values")
        if target.kind == "u" and arr.size and arr.min() < 0:
            raise ValueError(f"'{name}' must not hold negative indices (min is {arr.min()})")
        if arr.size and not np.can_cast(arr.dtype, target) and arr.max() > np.iinfo(target).max:
            raise ValueError(f"'{name}' holds an index too large for {target} ({arr.max()})")
    elif target.kind == "f":
        if arr.dtype.kind == "b":
            raise TypeError(f"'{name}' must hold numbers, got booleans")
        # Check after the cast: finite float64 values can overflow float32 to inf.
        out, all_finite = _cast_floats(arr, target, finite, copy)
        if not all_finite:
            if np.isfinite(arr).all():
                raise ValueError(f"'{name}' holds values too large for {target}")
            raise ValueError(f"'{name}' must hold finite values (found NaN or inf)")
        return out
    return np.array(arr, dtype=target, order="C") if copy else \
        np.ascontiguousarray(arr, dtype=target)


#: arrays up to this many values are checked in one pass (isfinite, or the largest
#: magnitude before a narrowing cast); bigger ones by min and max, which allocate nothing
SMALL_CHECK_VALUES = 1 << 16
_FLOAT32_MAX = float(np.finfo(np.float32).max)
_FLOAT32_MAX_SQUARED = _FLOAT32_MAX * _FLOAT32_MAX
_FLOAT32, _FLOAT64 = np.dtype(np.float32), np.dtype(np.float64)


def _short_float_cast(values: Any, shape: Sequence, target: np.dtype, finite: bool,
                      count: int | None) -> np.ndarray | None:
    """A small float64 array cast to float32 when it passes every check of as_array, else
    None (as_array then runs its checks and raises what they find). The common input of a
    small structure, spared the general checks (100 points: 15.6 -> 5.2 us)."""
    if type(values) is not np.ndarray or values.dtype is not _FLOAT64 or \
            target is not _FLOAT32 or not finite or values.ndim != len(shape) or \
            not 0 < values.size <= SMALL_CHECK_VALUES or \
            (count is not None and values.shape[0] != count):
        return None
    for have, want in zip(values.shape, shape, strict=False):  # ndim is tested above
        if not (want is None or have == want or (type(want) is tuple and have in want)):
            return None
    if not fits_float32(values):
        return None
    return values.astype(_FLOAT32, order="C")


def _fits(src: np.ndarray, target: np.dtype) -> bool:
    """Whether a float array is finite and within the range of a narrower ``target``."""
    if src.dtype is _FLOAT64 and target is _FLOAT32:
        return fits_float32(src)
    return bool(np.abs(src).max() <= np.finfo(target).max)  # False for NaN too


def fits_float32(values: np.ndarray) -> bool:
    """Whether every value of a float64 array is finite and within float32's range.

    By the sum of squares: one BLAS pass with no temporary, three times as fast as
    ``abs(values).max()`` for 300 values. NaN and inf make the sum fail the test, and a
    sum within range bounds every square. A sum beyond it (coordinates beyond ~1e19)
    answers False, and the caller's exact checks decide."""
    return bool(sum_of_squares(values) <= _FLOAT32_MAX_SQUARED)


#: arrays of at least this many values are cast by several threads (numpy's casts release
#: the GIL; one thread is bound by its core's memory bandwidth)
PARALLEL_CAST_VALUES = 1 << 20
_cast_pool = None


def _cast_floats(arr: np.ndarray, target: np.dtype, finite: bool,
                 copy: bool = False) -> tuple[np.ndarray, bool]:
    """``arr`` as a C-contiguous ``target`` array (a new one when ``copy``), and whether
    all of it is finite (True when ``finite`` is off)."""
    same = not copy and arr.dtype == target and arr.flags.c_contiguous
    out = arr if same else np.empty(arr.shape, target)
    pool, workers = cast_threads() if arr.size >= PARALLEL_CAST_VALUES else (None, 1)
    if arr.ndim == 0:
        return out, _cast_part(arr, out, same, finite)
    if pool is None:
        return out, _cast_chunks(arr, out, same, finite)
    return out, all(run_bands(pool, workers, arr.shape[0],
                              lambda rows: _cast_chunks(arr[rows], out[rows], same, finite)))


#: values a big cast converts, then checks, at a time: the check reads them back from the
#: core's cache instead of from memory
CAST_CHUNK_VALUES = 1 << 19


def _cast_chunks(src: np.ndarray, out: np.ndarray, same: bool, finite: bool) -> bool:
    """:func:`_cast_part` over chunks of rows; every chunk is cast even after one fails."""
    n = out.shape[0]
    step = max(1, CAST_CHUNK_VALUES // max(1, out.size // max(n, 1)))
    if n <= step:
        return _cast_part(src, out, same, finite)
    ok = True
    for i in range(0, n, step):
        ok = _cast_part(src[i:i + step], out[i:i + step], same, finite) and ok
    return ok


def _cast_part(src: np.ndarray, out: np.ndarray, same: bool, finite: bool) -> bool:
    """Cast ``src`` into ``out`` (unless ``same``); whether ``out`` is all finite.

    For a small structure this check is most of its registration: the branches below
    spare it the error-state context and the second reduction."""
    if not out.size:
        return True
    small = out.size <= SMALL_CHECK_VALUES
    if not same:
        if src.dtype.kind in "iu" and out.dtype.itemsize >= 4:
            np.copyto(out, src, casting="unsafe")
            return True  # every integer casts to a finite float32
        narrowing = src.dtype.kind == "f" and src.dtype.itemsize > out.dtype.itemsize
        if narrowing and finite and small and _fits(src, out.dtype):
            np.copyto(out, src, casting="unsafe")
            return True  # finite values in range: the cast cannot overflow
        if narrowing:
            with np.errstate(over="ignore"):  # too-large values become inf, reported after
                np.copyto(out, src, casting="unsafe")
        else:
            np.copyto(out, src, casting="unsafe")
    if not finite:
        return True
    if small:
        return bool(np.isfinite(out).all())
    # min and max propagate NaN and reach +-inf: cheaper than isfinite().all()
    return math.isfinite(out.min()) and math.isfinite(out.max())


def cast_threads(start: bool = False):
    """(thread pool or None on one core, its size), made on the first big cast.
    ``start``: start its threads now (init does), not on that cast."""
    global _cast_pool
    if _cast_pool is None:
        workers = min(4, os.cpu_count() or 1)
        pool = None
        if workers > 1:
            from concurrent.futures import ThreadPoolExecutor

            pool = ThreadPoolExecutor(workers, thread_name_prefix="sciscope-cast")
        _cast_pool = (pool, workers)
        if start and pool is not None:
            start_all(pool, workers)
    return _cast_pool


_UNSIGNED = {np.dtype(np.int64): np.dtype(np.uint64), np.dtype(np.int32): np.dtype(np.uint32)}


def check_indices(name: str, indices: np.ndarray, upper: int, kind: str = "") -> None:
    """Check that every index lies in ``[0, upper)`` (``kind``: 'node', 'vertex', ... for
    the message)."""
    if not indices.size:
        return
    unsigned = _UNSIGNED.get(indices.dtype)
    if unsigned is not None:  # read as unsigned, a negative index is huge: one pass
        inside = int(indices.view(unsigned).max()) < upper
    else:
        inside = indices.min() >= 0 and indices.max() < upper
    if not inside:
        what = f"{kind} indices" if kind else "indices"
        raise ValueError(f"'{name}' holds {what} outside [0, {upper}): "
                         f"min {indices.min()}, max {indices.max()}")


def as_indices(name: str, values: Any, shape: tuple[int | None, ...], upper: int,
               kind: str = "", dtype: type | np.dtype = np.int64) -> np.ndarray:
    """Index array ``values`` of ``shape`` (``(None, ...)``: any count, then exact sizes)
    checked to lie in ``[0, upper)`` (:func:`check_indices`), as a C-contiguous ``dtype``
    array. An int64 or int32 ndarray of that shape skips as_array's general conversion (a
    process's first 1e4-edge curve network registered ~270 -> ~202 us)."""
    if type(values) is np.ndarray and values.dtype in _UNSIGNED and \
            values.ndim == len(shape) and values.shape[1:] == shape[1:]:
        check_array_bytes(name, values.size, values.dtype.itemsize)
        arr = values
    else:
        arr = as_array(name, values, shape, np.int64)
    check_indices(name, arr, upper, kind)
    return arr.astype(dtype, order="C", copy=False)


def check_enum(name: str, value: Any, alias: Any) -> str:
    """Check that ``value`` is one of the strings of a ``Literal`` alias."""
    allowed = typing.get_args(alias)
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(f"'{name}' must be one of {list(allowed)}, got {value!r}")
    return value




def check_number(
    name: str,
    value: Any,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> float:
    """Check a real, finite number, optionally inside ``[low, high]``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"'{name}' must be a number, got {type(value).__name__}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"'{name}' must be finite, got {v}")
    if abs(v) > _FLOAT32_MAX:  # every number ends up in a float32 uniform
        raise ValueError(f"'{name}' is too large for float32 ({v})")
    if low is not None and (v < low or (low_open and v == low)):
        bound = ">" if low_open else ">="
        raise ValueError(f"'{name}' must be {bound} {low}, got {v}")
    if high is not None and v > high:
        raise ValueError(f"'{name}' must be <= {high}, got {v}")
    return v


def check_int(name: str, value: Any, *, low: int | None = None, high: int | None = None) -> int:
    """Check a whole number, optionally inside ``[low, high]``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"'{name}' must be an integer, got {type(value).__name__}")
    v = int(value)
    if low is not None and v < low:
        raise ValueError(f"'{name}' must be >= {low}, got {v}")
    if high is not None and v > high:
        raise ValueError(f"'{name}' must be <= {high}, got {v}")
    return v


def check_bool(name: str, value: Any) -> bool:
    """Check a boolean (numpy bools included)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"'{name}' must be True or False, got {type(value).__name__}")
    return bool(value)


def check_color(name: str, value: Any, channels: tuple[int, ...] = (3,)) -> tuple[float, ...]:
    """Check an RGB (or RGBA) color with components in [0, 1]."""
    arr = as_array(name, value, (channels,), np.float64)
    if arr.min() < 0.0 or arr.max() > 1.0:
        raise ValueError(f"'{name}' components must lie in [0, 1], got {arr.tolist()}")
    return tuple(float(c) for c in arr)


def check_vec3(name: str, value: Any) -> np.ndarray:
    """Check a finite 3-vector."""
    return as_array(name, value, (3,), np.float64)


def check_name(name: str, value: Any) -> str:
    """Check a structure or quantity name."""
    if not isinstance(value, str) or not value:
        raise TypeError(f"'{name}' must be a non-empty string, got {value!r}")
    return value


def check_no_extra_kwargs(where: str, kwargs: dict) -> None:
    """Reject keyword options nobody consumed, naming them."""
    if kwargs:
        names = ", ".join(sorted(kwargs))
        raise TypeError(f"{where}() got unexpected keyword argument(s): {names}")
