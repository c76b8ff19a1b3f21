"""The argument checks every constructor and edit of ``core`` shares: numbers, indices, names.

One set, so a fault reads the same wherever it is made, and the same input is refused everywhere:
strings, bytes and booleans are never numbers (``"5"`` is not 5.0 and ``True`` is not 1), NaN and
±inf are not finite, and an index is an integer (``2.0`` is not an index). Each check returns the
clean value or raises ``ValueError`` naming the argument (``frame: expected a finite number, got
'5'``). The scene-file reader has its own checks: those report JSON paths, not argument names.
"""

from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core.curve import MAX_MAGNITUDE as MAX_COORDINATE

__all__ = [
    "MAX_FRAME",
    "MAX_MAGNITUDE",
    "bounded",
    "choice",
    "finite",
    "finite_array",
    "index",
    "indices",
    "name",
    "names_per_key",
    "numbers_per_key",
    "positive",
    "sorted_distinct",
    "vector",
]

MAX_FRAME = 1e9
"""The largest |frame| the model takes: a billion frames (over a year at 24 fps), where the float
resolution is still far finer than the 1e-6 frames that tell two keys apart."""
MAX_MAGNITUDE = MAX_COORDINATE
"""The largest |value| or |coordinate| the model takes: squares and products of such numbers (arc
lengths, handles, rotations) stay far from float64's overflow."""

FloatArray = NDArray[np.float64]
IndexArray = NDArray[np.intp]

_NUMERIC_KINDS = frozenset("iuf")  # integer, unsigned, float dtypes: what counts as numbers


def finite(value: Any, label: str) -> float:
    """A finite real number (numpy scalars too) as a float; bools and strings are refused."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise ValueError(f"{label}: expected a finite number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise ValueError(f"{label}: expected a finite number, got {value!r}")
    return number


def positive(value: Any, label: str, upper: float = math.inf) -> float:
    """A finite number in (0, upper) as a float."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise ValueError(f"{label}: expected a number, got {value!r}")
    number = float(value)
    if not (math.isfinite(number) and 0.0 < number < upper):
        bound = "" if upper == math.inf else f" and below {upper:g}"
        raise ValueError(f"{label}: expected a finite number above 0{bound}, got {value!r}")
    return number


def index(value: Any, count: int, label: str = "index") -> int:
    """An integer in [0, count) (numpy integers too); bools and floats are refused."""
    if isinstance(value, bool | np.bool_):
        raise ValueError(f"{label}: expected an integer index, got {value!r}")
    try:
        i = operator.index(value)
    except TypeError:
        raise ValueError(f"{label}: expected an integer index, got {value!r}") from None
    if not 0 <= i < count:
        raise ValueError(f"{label}: expected 0 ≤ index < {count}, got {i}")
    return i


def indices(values: Any, count: int, label: str = "indices") -> IndexArray:
    """Sorted distinct indices in [0, count) from one index or an iterable of them (≥ 1)."""
    if isinstance(values, np.ndarray) and values.ndim == 1 and values.dtype.kind in "iu":
        if values.size and (int(values.min()) < 0 or int(values.max()) >= count):
            bad = int(np.argmax((values < 0) | (values >= count)))
            raise ValueError(f"{label}[{bad}]: expected 0 ≤ index < {count}, got {values[bad]}")
        if values.size:  # an integer array: checked at once, sorted only if it is not
            return sorted_distinct(values.astype(np.intp))
    if isinstance(values, Iterable) and not isinstance(values, str | bytes):
        items = list(values)
    else:
        items = [values]
    if not items:
        raise ValueError(f"{label}: expected at least one key index")
    if all(type(item) is int for item in items) and -(2**62) < min(items) <= max(items) < 2**62:
        return indices(np.array(items, dtype=np.int64), count, label)  # checked as an array
    out = [index(item, count, f"{label}[{n}]") for n, item in enumerate(items)]
    return sorted_distinct(np.array(out, dtype=np.intp))


def sorted_distinct(rows: IndexArray) -> IndexArray:
    """``np.unique`` of 1-D integer rows: themselves when already increasing (the usual case),
    else by a sort (numpy's hashing unique took ~17x as long on 500,000 rows)."""
    if rows.size < 2 or bool(np.all(rows[1:] > rows[:-1])):
        return rows
    out = np.sort(rows)
    keep = np.empty(out.size, dtype=bool)
    keep[:1] = True
    np.not_equal(out[1:], out[:-1], out=keep[1:])
    return out[keep]


def _numeric(data: Any, label: str, what: str) -> NDArray[Any]:
    """data as an array of numbers (not converted yet), or raise: strings, bools, None refused."""
    if isinstance(data, str | bytes):
        raise ValueError(f"{label}: expected {what}, got {data!r}")
    try:
        array = np.asarray(data)
    except (TypeError, ValueError):
        raise ValueError(f"{label}: expected {what}, got {data!r}") from None
    if array.dtype.kind not in _NUMERIC_KINDS:
        if array.dtype.kind == "O":
            # Python ints too large for int64 arrive as objects: numbers still, if all are.
            flat = array.ravel().tolist()
            if flat and all(
                isinstance(x, numbers.Real) and not isinstance(x, bool | np.bool_) for x in flat
            ):
                return np.array([_as_float(x) for x in flat]).reshape(array.shape)
        raise ValueError(f"{label}: expected {what}, got {_short(data)}")
    return array


def _as_float(x: Any) -> float:
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def _short(data: Any) -> str:
    text = repr(data)
    return text if len(text) <= 60 else text[:57] + "..."


def finite_array(
    data: Any, label: str, shape: tuple[int | None, ...] | None = None, what: str = "numbers"
) -> FloatArray:
    """A float64 array of finite numbers with the given shape (None: any size on that axis)."""
    array = np.asarray(_numeric(data, label, what), dtype=np.float64)
    if shape is not None and (
        array.ndim != len(shape)
        or any(
            want is not None and got != want for got, want in zip(array.shape, shape, strict=True)
        )
    ):
        wanted = "(" + ", ".join("k" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{label}: expected shape {wanted}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        bad = np.argwhere(~np.isfinite(array))[0]
        where = "".join(f"[{int(i)}]" for i in bad[:1]) if array.ndim else ""
        shown = array[tuple(bad[:1])] if array.ndim else array
        shown_text = shown.tolist() if isinstance(shown, np.ndarray) else shown
        raise ValueError(f"{label}{where}: expected finite numbers, got {shown_text!r}")
    return array


def bounded(array: Any, label: str, bound: float, what: str) -> Any:
    """array (or a number) unchanged if every |entry| ≤ bound, else raise naming the first one."""
    data = np.asarray(array, dtype=np.float64)
    outside = np.abs(data) > bound
    if np.any(outside):
        where = np.argwhere(outside)[0] if data.ndim else ()
        index = "".join(f"[{int(i)}]" for i in where[:1])
        shown = float(data[tuple(where)]) if data.ndim else float(data)
        raise ValueError(
            f"{label}{index}: {shown:g} is outside ±{bound:g} ({what} Inbetweener works with)"
        )
    return array


def vector(value: Any, size: int, label: str) -> FloatArray:
    """size finite numbers as a (size,) array (a point, a direction, a quaternion)."""
    try:
        return finite_array(value, label, (size,), f"{size} finite numbers")
    except ValueError:
        raise ValueError(f"{label}: expected {size} finite numbers, got {_short(value)}") from None


def numbers_per_key(data: Any, label: str, count: int | None, scalar_ok: bool = True) -> FloatArray:
    """One finite number per key as a (count,) array (a scalar repeats when scalar_ok)."""
    array = np.asarray(_numeric(data, label, "numbers"), dtype=np.float64)
    if array.ndim == 0 and scalar_ok and count is not None:
        array = np.full(count, float(array))
    if array.ndim != 1:
        raise ValueError(f"{label}: expected a 1-D sequence of numbers, got shape {array.shape}")
    if count is not None and array.size != count:
        raise ValueError(f"{label}: expected {count} numbers (one per key), got {array.size}")
    if not np.all(np.isfinite(array)):
        bad = int(np.argmax(~np.isfinite(array)))
        raise ValueError(f"{label}[{bad}]: expected a finite number, got {float(array[bad])!r}")
    return array


def name(value: Any, label: str = "name") -> str:
    """A non-empty string."""
    if not isinstance(value, str) or not value:
        raise ValueError(f"{label}: expected a non-empty string, got {value!r}")
    return value


def choice(value: Any, allowed: Sequence[str], label: str) -> str:
    """One of the allowed names."""
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(f"{label}: expected one of {', '.join(allowed)}, got {value!r}")
    return value


def names_per_key(
    data: Any, label: str, count: int, allowed: Sequence[str] | None
) -> tuple[str, ...]:
    """One allowed name per key (a single name repeats; allowed None: any string), or raise
    naming the index."""
    if isinstance(data, str):
        return ((data if allowed is None else choice(data, allowed, label)),) * count
    try:
        items = list(data)
    except TypeError:
        raise ValueError(f"{label}: expected a name or one name per key, got {data!r}") from None
    if len(items) != count:
        raise ValueError(f"{label}: expected {count} names (one per key), got {len(items)}")
    if set(map(type, items)) <= {str} and (allowed is None or set(items) <= set(allowed)):
        return tuple(items)  # the usual case, checked at C speed
    for i, item in enumerate(items):
        if allowed is not None:
            choice(item, allowed, f"{label}[{i}]")
        elif not isinstance(item, str):
            raise ValueError(f"{label}[{i}]: expected a name, got {item!r}")
    return tuple(items)
