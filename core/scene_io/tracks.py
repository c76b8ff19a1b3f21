"""The track codec: a ``Track`` as columns, derived from ``core.track.KEY_COLUMNS``.

Every per-key field of the file is a column of ``KEY_COLUMNS`` (its name, kind, names, default
and lower bound come from there), plus the track's ``extrapolation`` and ``smoothing`` (written
only when not "none"); the file lists them in the order ``Track.from_keys`` takes them. A column
whose entries are all the same is written once; back, amplitude and period are left out when
every key has the default; handles are written only when some key is aligned or free (the only
modes that read stored handles), flat as [frame0, value0, frame1, value1, ...]: a third faster to
parse than [[frame, value], ...] (read too).
A new per-key column of ``KEY_COLUMNS`` needs nothing here; only a message's wording may be
tuned below (``_WHAT``, ``_LISTED``).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from core.curve import FloatArray
from core.easing import EASING_DIRECTIONS, EASING_FAMILIES
from core.expressions import Expression, ExpressionError, parse
from core.scene_io.checks import Problems, Reader, Where, choices, show, text_problem
from core.track import EXTRAPOLATIONS, KEY_COLUMNS, SMOOTHINGS, KeyColumn, Track

__all__ = [
    "EXPRESSION_FIELD",
    "TRACK_FIELDS",
    "interpolation_choices",
    "read_channel",
    "read_track",
    "read_tracks",
    "track_from_dict",
    "track_to_dict",
    "write_track",
]

_COLUMNS: dict[str, KeyColumn] = {column.name: column for column in KEY_COLUMNS}
EXPRESSION_FIELD = "expression"
"""The one field of an expression channel in a track's place: ``{"expression": "..."}``."""
_STORED_HANDLES = ("aligned", "free")
_TRACK_WIDE = ("extrapolation", "smoothing")

TRACK_FIELDS: tuple[str, ...] = tuple(
    name
    for name in inspect.signature(Track.from_keys).parameters
    if name in _COLUMNS or name in _TRACK_WIDE
)
"""The fields of a track in the file, in ``Track.from_keys``'s order: frames, values, the other
columns of ``KEY_COLUMNS``, extrapolation and smoothing."""


def _required(column: KeyColumn) -> bool:
    """A number column without a default: every track gives it (frames, values)."""
    return column.kind == "number" and column.default is None


_REQUIRED = tuple(name for name in TRACK_FIELDS if name in _COLUMNS and _required(_COLUMNS[name]))
_OPTIONAL = tuple(name for name in TRACK_FIELDS if name not in _REQUIRED)


def interpolation_choices() -> str:
    """The interpolation names as a message lists them (the easing presets as patterns)."""
    directions = ", ".join(f"FAMILY-{d}" for d in EASING_DIRECTIONS)
    return f"constant, linear, bezier or {directions} with FAMILY one of {choices(EASING_FAMILIES)}"


_WHAT = {"tangent": "tangent mode"}
"""How a message names the entries of a "name" column (default: the column's name)."""
_LISTED: dict[str, Callable[[], str]] = {"interpolation": interpolation_choices}
"""How a message lists a "name" column's names (default: all of them)."""


def _number_what(column: KeyColumn) -> str:
    if column.at_least is None:
        return "a finite number"
    return f"a finite number ≥ {show(column.at_least)}"


def _at_least(bound: float | None) -> Callable[[float], bool] | None:
    if bound is None:
        return None
    return lambda x: x >= bound


# --- reading ---------------------------------------------------------------------------------


def _read_column(reader: Reader, value: Any, where: Where, column: KeyColumn, count: int) -> Any:
    """One column's entries for count keys, as ``Track.from_keys`` takes them."""
    if column.kind == "name":
        listed = _LISTED[column.name]() if column.name in _LISTED else choices(column.names)
        what = _WHAT.get(column.name, column.name)
        return reader.names(value, where, count, column.names, what, listed)
    if column.kind == "handle":
        return reader.rows(value, where, 2, "[frame, value] handles", count=count, flat_ok=True)
    if _required(column):
        return reader.numbers(value, where, count)
    check = _at_least(column.at_least)
    return reader.parameter(value, where, count, _number_what(column), check)


def _read_extrapolation(reader: Reader, value: Any, where: Where) -> Any:
    if isinstance(value, list):
        if len(value) != 2:
            reader.problem(where, f"expected a name or [before, after], got {show(value)}")
            return None
        pair = [
            reader.choice(item, (*where, i), EXTRAPOLATIONS, "extrapolation")
            for i, item in enumerate(value)
        ]
        return None if None in pair else (pair[0], pair[1])
    if not isinstance(value, str):
        reader.problem(where, f"expected a name or [before, after], got {show(value)}")
        return None
    return reader.choice(value, where, EXTRAPOLATIONS, "extrapolation")


def _check_frames(reader: Reader, frames: FloatArray, where: Where) -> None:
    steps = np.diff(frames)
    bad = np.flatnonzero(steps <= 0.0).tolist()

    def problem(i: int) -> tuple[Where, str]:
        here, previous = show(float(frames[i + 1])), show(float(frames[i]))
        if steps[i] == 0.0:
            return (*where, i + 1), f"duplicate key frame {here} (frames[{i}] is the same frame)"
        reason = f"key frames out of order: {here} after {previous} (sort keys by frame)"
        return (*where, i + 1), reason

    reader.each(bad, problem)


def read_track(reader: Reader, data: Any, where: Where) -> Track | None:
    """A Track from its file form, or None with every problem recorded."""
    before = reader.count
    d = reader.fields(data, where, _REQUIRED, _OPTIONAL, "a track object")
    if d is None or "frames" not in d:
        return None
    frames = reader.numbers(d["frames"], (*where, "frames"), what="frames", min_count=1)
    if frames is None:
        return None
    _check_frames(reader, frames, (*where, "frames"))
    count = int(frames.size)
    options: dict[str, Any] = {}
    for name in TRACK_FIELDS[1:]:
        if name not in d:
            continue
        at = (*where, name)
        if name == "extrapolation":
            options[name] = _read_extrapolation(reader, d[name], at)
        elif name == "smoothing":
            options[name] = reader.choice(d[name], at, SMOOTHINGS, "smoothing")
        else:
            options[name] = _read_column(reader, d[name], at, _COLUMNS[name], count)
    values = options.pop("values", None)
    if reader.count != before or values is None:
        return None
    tangents = options.get("tangent", _COLUMNS["tangent"].default)
    modes = (tangents,) if isinstance(tangents, str) else tangents
    if not any(mode in _STORED_HANDLES for mode in modes):
        # Only aligned and free keys read stored handles: give placeholders, and the
        # computed handles are made once, when first needed.
        zeros = np.zeros((count, 2))
        for column in KEY_COLUMNS:
            if column.kind == "handle":
                options.setdefault(column.name, zeros)
    built: Track | None = reader.build(where, Track.from_keys, frames, values, **options)
    return built


def read_expression(reader: Reader, data: Mapping[str, Any], where: Where) -> Expression | None:
    """An expression channel ``{"expression": TEXT}``, or None with the problem recorded (a bad
    text at ``where.expression`` with the column: ``column 12: unknown name 'x'``)."""
    before = reader.count
    reader.fields(data, where, (EXPRESSION_FIELD,), (), "an expression channel")
    if reader.count != before:
        return None
    at = (*where, EXPRESSION_FIELD)
    text = reader.string(data[EXPRESSION_FIELD], at, "the expression as text")
    if text is None:
        return None
    try:
        return parse(text)
    except ExpressionError as error:
        reader.problem(at, str(error))
        return None


def read_channel(reader: Reader, data: Any, where: Where) -> Track | Expression | None:
    """A channel in a track's place: a track, or an expression channel."""
    if isinstance(data, Mapping) and EXPRESSION_FIELD in data:
        return read_expression(reader, data, where)
    return read_track(reader, data, where)


def read_tracks(reader: Reader, data: Any, where: Where) -> dict[str, Track | Expression] | None:
    """Channel name → Track (or Expression), or None with every problem recorded."""
    if not isinstance(data, Mapping):
        reader.problem(where, f"expected an object (channel name → track), got {show(data)}")
        return None
    for key in getattr(data, "duplicates", ()):
        reader.problem((*where, key), "given twice (each channel may appear once)")
    out: dict[str, Track | Expression] = {}
    failed = False
    for channel, item in data.items():
        if not channel:
            reader.problem(where, "a channel name must be a non-empty string")
            failed = True
            continue
        reason = text_problem(channel)
        if reason is not None:
            reader.problem((*where, channel), f"a channel name must be Unicode text ({reason})")
            failed = True
            continue
        track = read_channel(reader, item, (*where, channel))
        if track is None:
            failed = True
        else:
            out[channel] = track
    return None if failed else out


def track_from_dict(data: Any) -> Track:
    """A track from its file form (``track_to_dict``), or a ``SceneFileError`` naming each
    problem."""
    reader = Reader()
    track = read_track(reader, data, ())
    return reader.result(track)


# --- writing ---------------------------------------------------------------------------------


def _same_bits(column: FloatArray) -> bool:
    """Whether every entry has the first one's exact bits (so -0.0 and 0.0 differ)."""
    bits = column.view(np.int64)
    return bool(np.all(bits == bits[0]))


def _compact_names(names: Sequence[str]) -> str | list[str]:
    first = names[0]
    return first if names.count(first) == len(names) else list(names)


def _as_track(track: Any, problems: Problems, where: Where) -> Track | None:
    """track itself, or a Track from the columns of a track-like object (``to_columns()``)."""
    if isinstance(track, Track):
        return track
    to_columns = getattr(track, "to_columns", None)
    if not callable(to_columns):
        problems.problem(where, f"cannot store a {type(track).__name__} (no to_columns())")
        return None
    try:
        return Track.from_columns(to_columns())
    except ValueError as error:
        problems.problem(where, str(error).removeprefix("columns: "))
        return None


def write_track(track: Any, problems: Problems, where: Where) -> dict[str, Any] | None:
    """The file form of a track (see the module doc) or of an expression channel, or None with
    the problem recorded."""
    if isinstance(track, Expression):
        return {EXPRESSION_FIELD: track.text}
    stored = _as_track(track, problems, where)
    if stored is None:
        return None
    out: dict[str, Any] = {}
    handles = any(mode in _STORED_HANDLES for mode in stored.tangents)
    for name in TRACK_FIELDS:
        if name == "extrapolation":
            before, after = stored.extrapolation
            out[name] = before if before == after else [before, after]
            continue
        if name == "smoothing":
            if stored.smoothing != "none":
                out[name] = stored.smoothing
            continue
        column = _COLUMNS[name]
        data = getattr(stored, column.attribute)
        if column.kind == "name":
            out[name] = _compact_names(data)
        elif column.kind == "handle":
            if handles:
                out[name] = data.ravel() if problems.arrays else data.ravel().tolist()
        elif _required(column) or not _same_bits(data):
            out[name] = data if problems.arrays else data.tolist()
        elif float(data[0]).hex() != float(column.default).hex():
            out[name] = float(data[0])
    return out


def track_to_dict(track: Any) -> dict[str, Any]:
    """The file form of a track (see the module doc); a ``SceneFileError`` if it cannot be
    stored (an object without ``to_columns()``)."""
    problems = Problems()
    out = write_track(track, problems, ())
    result: dict[str, Any] = problems.result(out)
    return result
