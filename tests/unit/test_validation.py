"""core/validation.py: every check raises ValueError/TypeError naming the argument."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest

from sciscope.core.validation import (
    as_array,
    check_bool,
    check_color,
    check_enum,
    check_indices,
    check_int,
    check_name,
    check_no_extra_kwargs,
    check_number,
    check_vec3,
)

# --- as_array: accepted input ---------------------------------------------------------


def test_as_array_converts_lists_to_contiguous_float32():
    arr = as_array("points", [[0, 1, 2], [3, 4, 5]], (None, 3))
    assert arr.dtype == np.float32
    assert arr.shape == (2, 3)
    assert arr.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(arr, [[0, 1, 2], [3, 4, 5]])


def test_as_array_makes_non_contiguous_input_contiguous():
    base = np.arange(24, dtype=np.float64).reshape(4, 6)
    arr = as_array("points", base[:, ::2], (None, 3))
    assert arr.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(arr, base[:, ::2])


def test_as_array_accepts_allowed_axis_sizes():
    assert as_array("p", np.zeros((5, 2)), (None, (2, 3))).shape == (5, 2)
    assert as_array("p", np.zeros((5, 3)), (None, (2, 3))).shape == (5, 3)


def test_as_array_integer_target_accepts_whole_floats():
    arr = as_array("faces", [[0.0, 1.0, 2.0]], (None, 3), np.uint32)
    assert arr.dtype == np.uint32
    np.testing.assert_array_equal(arr, [[0, 1, 2]])


def test_as_array_signed_target_keeps_negative_values():
    arr = as_array("faces", [[0, 1, -1]], (None, 3), np.int64)
    assert arr[0, 2] == -1


def test_as_array_non_finite_allowed_when_finite_false():
    arr = as_array("values", [1.0, np.nan], (None,), np.float32, finite=False)
    assert np.isnan(arr[1])


def test_as_array_empty_input():
    arr = as_array("points", np.zeros((0, 3)), (None, 3))
    assert arr.shape == (0, 3)


# --- as_array: rejected input -----------------------------------------------------------


@pytest.mark.parametrize(
    "values",
    ["abc", b"abc", {"a": 1}, {1, 2}, None],
    ids=["str", "bytes", "dict", "set", "none"],
)
def test_as_array_rejects_non_arrays_with_type_error(values):
    with pytest.raises(TypeError, match="'points'"):
        as_array("points", values, (None,))


@pytest.mark.parametrize(
    "values",
    [
        [["a", "b", "c"]],
        np.array([[object(), 1, 2]], dtype=object),
        np.array([["2020-01-01"] * 3], dtype="datetime64[D]"),
    ],
    ids=["strings", "objects", "datetimes"],
)
def test_as_array_rejects_non_numeric_dtypes(values):
    with pytest.raises(TypeError, match="'points'"):
        as_array("points", values, (None, 3))


def test_as_array_rejects_complex():
    with pytest.raises(TypeError, match="'points'.*complex"):
        as_array("points", np.ones((2, 3), dtype=complex), (None, 3))


def test_as_array_rejects_ragged_lists():
    with pytest.raises(ValueError, match="'points'"):
        as_array("points", [[0, 1, 2], [3, 4]], (None, 3))


def test_as_array_rejects_booleans_for_floats_and_ints():
    with pytest.raises(TypeError, match="'values'.*boolean"):
        as_array("values", [True, False], (None,), np.float32)
    with pytest.raises(TypeError, match="'faces'.*boolean"):
        as_array("faces", [[True, False, True]], (None, 3), np.uint32)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_as_array_rejects_non_finite_floats(bad):
    with pytest.raises(ValueError, match="'points'.*finite"):
        as_array("points", [[0.0, bad, 1.0]], (None, 3))


def test_as_array_rejects_float64_values_that_overflow_float32():
    # Finite in float64, inf once stored as float32.
    with pytest.raises(ValueError, match="'points'"):
        as_array("points", [[0.0, 1e39, 1.0]], (None, 3), np.float32)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_as_array_rejects_non_finite_indices(bad):
    with pytest.raises(ValueError, match="'faces'"):
        as_array("faces", [[0.0, 1.0, bad]], (None, 3), np.uint32)


def test_as_array_rejects_fractional_indices():
    with pytest.raises(ValueError, match="'faces'.*fractional"):
        as_array("faces", [[0, 1.5, 2]], (None, 3), np.uint32)


def test_as_array_rejects_negative_unsigned_indices():
    with pytest.raises(ValueError, match="'faces'.*negative"):
        as_array("faces", [[0, -1, 2]], (None, 3), np.uint32)


def test_as_array_rejects_indices_too_large_for_the_dtype():
    with pytest.raises(ValueError, match="'faces'"):
        as_array("faces", np.array([[0, 1, 2**40]], dtype=np.int64), (None, 3), np.uint32)


def test_as_array_rejects_wrong_number_of_axes():
    with pytest.raises(ValueError, match=r"'points'.*shape \(N, 3\)"):
        as_array("points", np.zeros(6), (None, 3))
    with pytest.raises(ValueError, match="'points'"):
        as_array("points", np.zeros((2, 3, 1)), (None, 3))


def test_as_array_rejects_wrong_axis_size():
    with pytest.raises(ValueError, match="'points'.*3 entries along axis 1"):
        as_array("points", np.zeros((4, 4)), (None, 3))
    with pytest.raises(ValueError, match="'points'.*2 or 3"):
        as_array("points", np.zeros((4, 5)), (None, (2, 3)))


def test_as_array_rejects_count_mismatch():
    with pytest.raises(ValueError, match="'values'.*5 entries"):
        as_array("values", np.zeros(4), (None,), count=5)
    assert as_array("values", np.zeros(5), (None,), count=5).shape == (5,)


# --- indices ------------------------------------------------------------------------------


def test_check_indices_bounds():
    check_indices("faces", np.array([0, 1, 2]), 3)
    with pytest.raises(ValueError, match=r"'faces'.*\[0, 3\)"):
        check_indices("faces", np.array([0, 3]), 3)
    with pytest.raises(ValueError, match="'faces'"):
        check_indices("faces", np.array([-1, 0]), 3)
    check_indices("faces", np.array([], dtype=np.int64), 0)


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.int16, np.uint32, np.uint64])
def test_check_indices_finds_either_bound_in_every_dtype(dtype):
    """Signed 32/64-bit indices are checked as unsigned (one pass): a negative one is
    still caught, wherever it is, as is the largest too-large one."""
    ok = np.arange(12, dtype=dtype).reshape(6, 2)
    check_indices("edges", ok, 12, "node")
    for spot in (0, 5, 11):
        high = ok.copy()
        high.flat[spot] = 12
        with pytest.raises(ValueError, match=r"'edges' holds node indices outside \[0, 12\)"):
            check_indices("edges", high, 12, "node")
        if np.issubdtype(dtype, np.signedinteger):
            low = ok.copy()
            low.flat[spot] = np.iinfo(dtype).min
            with pytest.raises(ValueError, match=f"min {np.iinfo(dtype).min}"):
                check_indices("edges", low, 12, "node")


# --- enums --------------------------------------------------------------------------------

Mode = Literal["sphere", "quad"]


def test_check_enum_accepts_members():
    assert check_enum("mode", "quad", Mode) == "quad"


@pytest.mark.parametrize("bad", ["disk", "Sphere", "", 1, None])
def test_check_enum_rejects_others_naming_the_argument_and_choices(bad):
    with pytest.raises(ValueError, match="'mode'") as info:
        check_enum("mode", bad, Mode)
    assert "sphere" in str(info.value) and "quad" in str(info.value)


# --- numbers ------------------------------------------------------------------------------


def test_check_number_accepts_ints_floats_and_numpy_scalars():
    assert check_number("rad", 1) == 1.0
    assert check_number("rad", 0.5) == 0.5
    assert check_number("rad", np.float32(0.25)) == 0.25
    assert check_number("rad", np.int64(3)) == 3.0
    assert isinstance(check_number("rad", np.float32(0.25)), float)


@pytest.mark.parametrize("bad", ["1.0", None, True, [1.0], np.array([1.0])])
def test_check_number_rejects_non_numbers(bad):
    with pytest.raises(TypeError, match="'rad'"):
        check_number("rad", bad)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_check_number_rejects_non_finite(bad):
    with pytest.raises(ValueError, match="'rad'.*finite"):
        check_number("rad", bad)


def test_check_number_bounds():
    assert check_number("alpha", 0.0, low=0.0, high=1.0) == 0.0
    assert check_number("alpha", 1.0, low=0.0, high=1.0) == 1.0
    with pytest.raises(ValueError, match="'alpha'.*>= 0"):
        check_number("alpha", -0.1, low=0.0)
    with pytest.raises(ValueError, match="'alpha'.*<= 1"):
        check_number("alpha", 1.1, high=1.0)
    with pytest.raises(ValueError, match="'scale'.*> 0"):
        check_number("scale", 0.0, low=0.0, low_open=True)
    assert check_number("scale", 1e-9, low=0.0, low_open=True) == 1e-9


def test_check_int():
    assert check_int("n", 3) == 3
    assert check_int("n", np.int32(4)) == 4
    assert isinstance(check_int("n", np.int32(4)), int)
    for bad in (3.0, "3", True, None):
        with pytest.raises(TypeError, match="'n'"):
            check_int("n", bad)
    with pytest.raises(ValueError, match="'n'.*>= 1"):
        check_int("n", 0, low=1)
    with pytest.raises(ValueError, match="'n'.*<= 4"):
        check_int("n", 5, high=4)


def test_check_bool():
    assert check_bool("enabled", True) is True
    assert check_bool("enabled", np.bool_(False)) is False
    for bad in (1, 0, "True", None, 1.0):
        with pytest.raises(TypeError, match="'enabled'"):
            check_bool("enabled", bad)


# --- colors, vectors, names ---------------------------------------------------------------


def test_check_color_accepts_rgb_and_returns_floats():
    c = check_color("color", (1, 0.5, 0))
    assert c == (1.0, 0.5, 0.0)
    assert all(isinstance(x, float) for x in c)
    assert check_color("color", np.array([0.1, 0.2, 0.3, 0.4]), (3, 4)) == pytest.approx(
        (0.1, 0.2, 0.3, 0.4)
    )


@pytest.mark.parametrize(
    "bad,exc",
    [
        ((1.0, 0.0), ValueError),
        ((1.0, 0.0, 0.0, 1.0), ValueError),
        ((1.5, 0.0, 0.0), ValueError),
        ((-0.1, 0.0, 0.0), ValueError),
        ((np.nan, 0.0, 0.0), ValueError),
        ("red", TypeError),
        (None, TypeError),
    ],
)
def test_check_color_rejects(bad, exc):
    with pytest.raises(exc, match="'color'"):
        check_color("color", bad)


def test_check_vec3():
    v = check_vec3("target", [1, 2, 3])
    assert v.dtype == np.float64
    np.testing.assert_array_equal(v, [1, 2, 3])
    with pytest.raises(ValueError, match="'target'"):
        check_vec3("target", [1, 2])
    with pytest.raises(ValueError, match="'target'"):
        check_vec3("target", [1, 2, np.inf])


def test_check_name():
    assert check_name("name", "bunny") == "bunny"
    for bad in ("", None, 3, b"x"):
        with pytest.raises(TypeError, match="'name'"):
            check_name("name", bad)


def test_check_no_extra_kwargs_names_them():
    check_no_extra_kwargs("f", {})
    with pytest.raises(TypeError, match="f\\(\\).*alpha, beta"):
        check_no_extra_kwargs("f", {"beta": 1, "alpha": 2})


@pytest.mark.parametrize("bad_row", [0, 1234, 99_999])
@pytest.mark.parametrize("threads", [True, False])
def test_as_array_casts_big_arrays_in_parts_and_checks_every_part(monkeypatch, bad_row,
                                                                 threads):
    """In bands on the cast threads or on the caller alone, each in chunks checked as they
    are cast (here ~100,000 values a chunk)."""
    from sciscope.core import validation

    if threads:
        monkeypatch.setattr(validation, "PARALLEL_CAST_VALUES", 1000)  # split 100k rows
    monkeypatch.setattr(validation, "CAST_CHUNK_VALUES", 100_000)
    values = np.random.default_rng(0).normal(size=(100_000, 3))[:, ::-1]  # not contiguous
    out = as_array("points", values, (None, 3))
    assert out.flags["C_CONTIGUOUS"] and out.dtype == np.float32
    np.testing.assert_array_equal(out, values.astype(np.float32))
    values = values.copy()
    values[bad_row, 2] = np.nan
    with pytest.raises(ValueError, match="'points' must hold finite values"):
        as_array("points", values, (None, 3))
    values[bad_row, 2] = 1e39  # finite, but not as float32
    with pytest.raises(ValueError, match="too large for float32"):
        as_array("points", values, (None, 3))
    assert as_array("points", values, (None, 3), finite=False)[bad_row, 2] == np.inf


@pytest.mark.parametrize("shape", [(100, 3), (1000,), (65_536,)])
def test_small_float64_arrays_are_checked_against_float32s_range(shape):
    values = np.random.default_rng(1).normal(size=shape)
    flat = values.reshape(-1)
    spec = (None,) * len(shape) if len(shape) == 1 else (None, 3)
    f32_max = float(np.finfo(np.float32).max)
    flat[7] = f32_max  # the largest float32 itself passes
    assert as_array("v", values, spec)[np.unravel_index(7, shape)] == np.float32(f32_max)
    flat[:] = 1e19  # large, in range: squares sum past float32's range, not float64's
    np.testing.assert_array_equal(as_array("v", values, spec), np.float32(1e19))
    for bad, message in [(np.nan, "finite values"), (-np.inf, "finite values"),
                         (np.nextafter(f32_max, np.inf) * 1.0001, "too large for float32"),
                         (-1e300, "too large for float32")]:
        flat[3] = bad
        with pytest.raises(ValueError, match=message):
            as_array("v", values, spec)
        flat[3] = 1.0
