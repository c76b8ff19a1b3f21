"""The generic reader of scene files: problems with JSON paths, and the checks of JSON values.

Every codec reads through a ``Reader``: each check records what is wrong as (JSON path, reason)
and returns None, so one load reports every problem (up to ``MAX_PROBLEMS``, the rest counted),
e.g. ``objects[2].path.points[5]: expected 3 finite numbers, got "abc"``. Writers report what
cannot be stored through the same ``Problems``. Nothing here knows a kind of the format.
"""

from __future__ import annotations

import json
import math
import re
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from itertools import chain
from typing import Any

import numpy as np

from core.curve import FloatArray

__all__ = [
    "MAX_PROBLEMS",
    "BigInteger",
    "NonFinite",
    "Problem",
    "Problems",
    "Reader",
    "SceneFileError",
    "Where",
    "as_float",
    "choices",
    "format_problems",
    "is_number",
    "positive",
    "render",
    "show",
    "text_problem",
    "unit_interval",
]

MAX_PROBLEMS = 100
"""At most this many problems are listed; the rest are counted in one last line."""

Problem = tuple[str, str]
"""(JSON path such as ``objects[2].path.points[5]``, reason); path "" is the whole document."""

Where = tuple[str | int, ...]
"""A JSON path as its parts: ``("objects", 2, "path", "points", 5)``."""

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_SURROGATE = re.compile("[\ud800-\udfff]")
_SHOWN = 42  # the longest rendering of a value in a message


def format_problems(problems: Iterable[Problem]) -> str:
    """One line per problem: ``path: reason`` (just the reason for the whole document)."""
    return "\n".join(f"{path}: {reason}" if path else reason for path, reason in problems)


class SceneFileError(ValueError):
    """A scene file (or dict) that cannot be read or written: every problem as (path, reason).

    ``str(error)`` has one line per problem; ``source`` is the file's name when there is one.
    """

    def __init__(self, problems: Sequence[Problem], source: str | None = None) -> None:
        self.problems: list[Problem] = list(problems)
        self.source = source
        super().__init__(format_problems(self.problems))


class NonFinite:
    """What a NaN, Infinity or -Infinity literal parses to: the checks report it in place."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


class BigInteger:
    """What an integer literal too long for any float parses to (its text, never converted): a
    frame of 5,000 digits is reported in place instead of stalling or failing the parser."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return _long_digits(self.text)


def _long_digits(text: str) -> str:
    return text if len(text) <= 24 else f"{text[:10]}…({len(text)} digits)"


def _escape_surrogates(text: str) -> str:
    """Lone surrogates (which no file encoding can carry) as JSON escapes, so messages print."""
    return _SURROGATE.sub(lambda m: f"\\u{ord(m.group()):04x}", text)


def _dumped(text: str) -> str:
    return _escape_surrogates(json.dumps(text, ensure_ascii=False))


def render(path: Sequence[str | int]) -> str:
    """``objects[2].path.points[5]``; keys that are not identifiers as ``tracks["wing flap"]``."""
    out: list[str] = []
    for part in path:
        if isinstance(part, int):
            out.append(f"[{part}]")
        elif _IDENTIFIER.match(part):
            out.append(f".{part}" if out else part)
        else:
            out.append(f"[{_dumped(part)}]")
    return "".join(out)


class _TooLong(Exception):
    """Raised inside ``_short_json`` once the text passes its limit."""


class _NotJson(Exception):
    """Raised inside ``_short_json`` for a value ``json.dumps`` refuses."""


def _short_json(value: Any, limit: int) -> str | None:
    """``json.dumps(value, ensure_ascii=False)`` if it is at most ``limit`` characters, else None
    (None too where json.dumps would raise); stops as soon as the text is too long, so showing a
    list of a million items costs no more than showing a short one."""
    parts: list[str] = []
    size = 0

    def add(text: str) -> None:
        nonlocal size
        size += len(text)
        if size > limit:
            raise _TooLong
        parts.append(text)

    def key(item: Any) -> str:
        if isinstance(item, str):
            return item
        if item is True or item is False or item is None:
            return json.dumps(item)
        if isinstance(item, int | float):
            return emitted(item)
        raise _NotJson

    def emitted(item: Any) -> str:
        if isinstance(item, float):
            return json.dumps(item)
        try:
            return int.__repr__(item)
        except ValueError:  # more digits than Python converts
            raise _NotJson from None

    def emit(item: Any) -> None:
        if item is None or item is True or item is False:
            add(json.dumps(item))
        elif isinstance(item, str):
            if len(item) > limit:
                raise _TooLong
            add(_dumped(item))
        elif isinstance(item, int | float):
            add(emitted(item))
        elif isinstance(item, list | tuple):
            add("[")
            for i, inner in enumerate(item):
                if i:
                    add(", ")
                emit(inner)
            add("]")
        elif isinstance(item, dict):
            add("{")
            for i, (name, inner) in enumerate(item.items()):
                if i:
                    add(", ")
                text = key(name)
                if len(text) > limit:
                    raise _TooLong
                add(_dumped(text))
                add(": ")
                emit(inner)
            add("}")
        else:
            raise _NotJson

    try:
        emit(value)
    except (_TooLong, _NotJson):
        return None
    return "".join(parts)


def show(value: Any) -> str:
    """A short JSON-like rendering of a value for a message (at most about 42 characters)."""
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, NonFinite):
        return value.text
    if isinstance(value, BigInteger):
        return _long_digits(value.text)
    if isinstance(value, float):
        if math.isnan(value):
            return "NaN"
        if math.isinf(value):
            return "Infinity" if value > 0 else "-Infinity"
        if value.is_integer() and abs(value) < 1e15:
            return str(int(value))  # as the file most likely wrote it
        return repr(value)
    if isinstance(value, int):
        try:
            return _long_digits(str(value))
        except ValueError:  # more digits than Python converts (a script's integer)
            return f"an integer of more than {sys.get_int_max_str_digits()} digits"
    if isinstance(value, str):
        text = _dumped(value[: _SHOWN - 1])
        return text if len(value) < _SHOWN and len(text) <= _SHOWN else text[:40] + '…"'
    if isinstance(value, list):
        listed: str | None
        if len(value) <= 8 and not any(isinstance(x, list | Mapping) for x in value):
            listed = "[" + ", ".join(map(show, value)) + "]"
        else:
            listed = _short_json(value, _SHOWN)
        if listed and len(listed) <= _SHOWN:
            return listed
        return f"a list of {len(value)} items"
    if isinstance(value, Mapping):
        return "an object"
    return repr(value)


def is_number(value: Any) -> bool:
    """Whether value is a JSON number as parsed (an int or a float, not a bool)."""
    return type(value) is float or type(value) is int


def as_float(value: Any) -> float:
    """float(value), +inf for an integer too large for a float."""
    try:
        return float(value)
    except OverflowError:
        return math.inf


def choices(names: Iterable[str]) -> str:
    """The names as a message lists them: ``a, b, c``."""
    return ", ".join(names)


def text_problem(text: str) -> str | None:
    """Why a string cannot be stored in a UTF-8 file (a lone surrogate), or None if it can."""
    if text.isascii():
        return None
    found = _SURROGATE.search(text)
    if found is None:
        return None
    return f"it holds a lone surrogate \\u{ord(found.group()):04x}, which UTF-8 cannot store"


class Problems:
    """Problems as (JSON path, reason), at most ``MAX_PROBLEMS`` kept and the rest counted."""

    def __init__(self, arrays: bool = False) -> None:
        """arrays: the writers this collects for may leave number columns as numpy arrays (the
        file writer encodes them directly; ``scene_to_dict`` gives plain lists)."""
        self.problems: list[Problem] = []
        self.omitted = 0
        self.arrays = arrays

    def problem(self, path: Sequence[str | int], reason: str) -> None:
        """Record one problem at path (only counted once ``MAX_PROBLEMS`` are kept)."""
        if len(self.problems) < MAX_PROBLEMS:
            self.problems.append((render(path), reason))
        else:
            self.omitted += 1

    @property
    def count(self) -> int:
        """Problems so far, kept or counted: a check compares it before and after."""
        return len(self.problems) + self.omitted

    @property
    def room(self) -> int:
        """How many more problems would be kept (a loop formats only those, counts the rest)."""
        return MAX_PROBLEMS - len(self.problems)

    def result(self, value: Any) -> Any:
        """value if nothing was wrong, else a ``SceneFileError`` with every problem."""
        if self.count:
            problems = list(self.problems)
            if self.omitted:
                problems.append(("", f"… and {self.omitted} more problems"))
            raise SceneFileError(problems)
        return value

    def build(
        self, path: Sequence[str | int], factory: Callable[..., Any], *args: Any, **kwargs: Any
    ) -> Any:
        """factory(*args, **kwargs), a ValueError from core turned into a problem at path.

        Floating-point overflow, invalid operations and division by zero raise here (numbers so
        large that a path's coefficients or a quaternion's norm overflow): such a model would
        hold infinities or NaN, so it is refused instead of loaded with a warning.
        """
        try:
            with np.errstate(over="raise", invalid="raise", divide="raise"):
                return factory(*args, **kwargs)
        except FloatingPointError as error:
            self.problem(path, f"numbers out of range to compute with ({error})")
            return None
        except (ValueError, TypeError, ArithmeticError) as error:
            self.problem(path, str(error))
            return None


class Reader(Problems):
    """Checks of JSON values: each returns the value in model form, or None with the problem
    recorded."""

    def fields(
        self,
        data: Any,
        path: Where,
        required: Sequence[str],
        optional: Sequence[str],
        what: str = "an object",
    ) -> Mapping[str, Any] | None:
        """data as an object with the required fields and no others, or None (reported)."""
        if not isinstance(data, Mapping):
            self.problem(path, f"expected {what}, got {show(data)}")
            return None
        for key in getattr(data, "duplicates", ()):
            self.problem((*path, key), "given twice (each field may appear once)")
        for name in required:
            if name not in data:
                self.problem((*path, name), "required field missing")
        allowed = (*required, *optional)
        for key in data:
            if key not in allowed:
                self.problem((*path, key), f"unknown field (expected {choices(allowed)})")
        return data

    # -- scalars ------------------------------------------------------------------------------

    def number(
        self,
        value: Any,
        path: Where,
        what: str = "a finite number",
        check: Callable[[float], bool] | None = None,
    ) -> float | None:
        """A finite number (passing ``check``) as a float."""
        if is_number(value):
            number = as_float(value)
            if math.isfinite(number) and (check is None or check(number)):
                return number
        self.problem(path, f"expected {what}, got {show(value)}")
        return None

    def string(self, value: Any, path: Where, what: str = "a non-empty string") -> str | None:
        """A non-empty string that a UTF-8 file can hold."""
        if isinstance(value, str) and value:
            reason = text_problem(value)
            if reason is None:
                return value
            self.problem(path, f"expected {what}, got {show(value)} ({reason})")
            return None
        self.problem(path, f"expected {what}, got {show(value)}")
        return None

    def choice(self, value: Any, path: Where, allowed: Sequence[str], what: str) -> str | None:
        """One of the allowed names."""
        if isinstance(value, str) and value in allowed:
            return value
        if isinstance(value, str):
            self.problem(path, f"unknown {what} {show(value)} (expected {choices(allowed)})")
        else:
            self.problem(path, f"expected a {what} name, got {show(value)}")
        return None

    def vector(
        self,
        value: Any,
        path: Where,
        size: int,
        what: str | None = None,
        nonzero: str | None = None,
    ) -> FloatArray | None:
        """A list of size finite numbers; ``nonzero`` is the reason to give for all zeros."""
        if (
            isinstance(value, list)
            and len(value) == size
            and all(is_number(x) and math.isfinite(as_float(x)) for x in value)
        ):
            array = np.array(value, dtype=np.float64)
            if nonzero is not None and not np.any(array):
                self.problem(path, nonzero)
                return None
            return array
        self.problem(path, f"expected {what or f'{size} finite numbers'}, got {show(value)}")
        return None

    # -- columns ------------------------------------------------------------------------------

    def numbers(
        self,
        value: Any,
        path: Where,
        count: int | None = None,
        what: str = "numbers",
        min_count: int = 0,
    ) -> FloatArray | None:
        """A list of finite numbers (count of them if given), as a float64 array."""
        if not isinstance(value, list):
            self.problem(path, f"expected a list of {what}, got {show(value)}")
            return None
        if count is not None and len(value) != count:
            self.problem(path, f"expected {count} {what} (one per key), got {len(value)}")
            return None
        if len(value) < min_count:
            self.problem(path, f"expected at least {min_count} {what}, got {len(value)}")
            return None
        if set(map(type, value)) <= {float, int}:
            try:
                array = np.array(value, dtype=np.float64)
            except OverflowError:
                array = None
            if array is not None and np.all(np.isfinite(array)):
                return array
        before = self.count
        for i, item in enumerate(value):
            if is_number(item) and math.isfinite(as_float(item)):
                continue
            if self.room:
                self.problem((*path, i), f"expected a finite number, got {show(item)}")
            else:
                self.omitted += 1
        if self.count == before:  # only integers too large for a float64 (cannot happen above)
            self.problem(path, "expected finite numbers")
        return None

    def rows(
        self,
        value: Any,
        path: Where,
        width: int | tuple[int, ...],
        what: str,
        count: int | None = None,
        min_count: int = 0,
        flat_ok: bool = False,
    ) -> FloatArray | None:
        """A list of rows of ``width`` finite numbers as a (k, width) array; width may be a tuple
        of choices (all rows then share the first good row's width). ``flat_ok``: a flat list of
        count × width numbers is accepted too."""
        if not isinstance(value, list):
            self.problem(path, f"expected a list of {what}, got {show(value)}")
            return None
        if (
            flat_ok
            and count is not None
            and count > 0
            and len(value) == 2 * count
            and not isinstance(value[0], list)
        ):
            numbers = self.numbers(value, path, what="numbers")
            return None if numbers is None else numbers.reshape(count, 2)
        if count is not None and len(value) != count:
            self.problem(path, f"expected {count} {what} (one per key), got {len(value)}")
            return None
        if len(value) < min_count:
            self.problem(path, f"expected at least {min_count} {what}, got {len(value)}")
            return None
        widths = (width,) if isinstance(width, int) else width
        lengths = set(map(len, value)) if set(map(type, value)) == {list} else set()
        if len(lengths) == 1 and next(iter(lengths)) in widths:
            flat = list(chain.from_iterable(value))
            if set(map(type, flat)) <= {float, int}:
                try:
                    array = np.array(value, dtype=np.float64)
                except OverflowError:
                    array = None
                if array is not None and np.all(np.isfinite(array)):
                    return array
        size = widths[-1]
        for row in value:
            if isinstance(row, list) and len(row) in widths:
                size = len(row)
                break
        for i, row in enumerate(value):
            good = (
                isinstance(row, list)
                and len(row) == size
                and all(is_number(x) and math.isfinite(as_float(x)) for x in row)
            )
            if good:
                continue
            if self.room:
                self.problem((*path, i), f"expected {size} finite numbers, got {show(row)}")
            else:
                self.omitted += 1
        return None

    def names(
        self,
        value: Any,
        path: Where,
        count: int,
        allowed: Sequence[str],
        what: str,
        listed: str,
    ) -> str | tuple[str, ...] | None:
        """One name (for every key) or a list of count names, each in allowed; ``listed`` is how
        a message lists the allowed names."""
        if isinstance(value, str):
            if value in allowed:
                return value
            self.problem(path, f"unknown {what} {show(value)} (expected {listed})")
            return None
        if not isinstance(value, list):
            self.problem(path, f"expected a {what} name or a list of them, got {show(value)}")
            return None
        if len(value) != count:
            self.problem(path, f"expected {count} {what} names (one per key), got {len(value)}")
            return None
        if set(map(type, value)) <= {str} and set(value) <= set(allowed):
            return tuple(value)
        for i, item in enumerate(value):
            if isinstance(item, str) and item in allowed:
                continue
            if not self.room:
                self.omitted += 1
            elif isinstance(item, str):
                self.problem((*path, i), f"unknown {what} {show(item)} (expected {listed})")
            else:
                self.problem((*path, i), f"expected a {what} name, got {show(item)}")
        return None

    def parameter(
        self,
        value: Any,
        path: Where,
        count: int,
        what: str,
        check: Callable[[float], bool] | None = None,
    ) -> float | FloatArray | None:
        """One number for every key, or a list of count numbers."""
        if not isinstance(value, list):
            return self.number(value, path, what, check)
        array = self.numbers(value, path, count)
        if array is None or check is None:
            return array
        bad = [i for i, x in enumerate(array.tolist()) if not check(x)]
        self.each(bad, lambda i: ((*path, i), f"expected {what}, got {show(float(array[i]))}"))
        return None if bad else array

    def each(self, indices: Sequence[int], problem: Callable[[int], tuple[Where, str]]) -> None:
        """One problem per index (``problem(i)`` gives its path and reason), formatting only as
        many as are kept: a column of a million bad entries is counted, not written out."""
        kept = max(self.room, 0)
        for i in indices[:kept]:
            self.problem(*problem(i))
        self.omitted += max(len(indices) - kept, 0)


def positive(x: float) -> bool:
    """x > 0."""
    return x > 0.0


def unit_interval(x: float) -> bool:
    """0 ≤ x ≤ 1."""
    return 0.0 <= x <= 1.0
