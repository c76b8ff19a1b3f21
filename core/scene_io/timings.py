"""The timing codec: one ``Kind`` per timing kind of the file (``TIMING_KINDS``).

The ease presets of ``EaseTiming`` ({"kind", "start", "end", their parameters}); the lecture's
speed constraints, kept as the user said them ({"kind": "speed_constraints", "rest", "fastest",
"stop"}, read back as a constant-acceleration ``EaseTiming``); a distance-time track
(``TrackTiming``, {"kind": "track", "track"}); position-time pairs (``PairTiming``, {"kind":
"pairs", "frames", "smooth"}), whose frames belong to the joints of the object's own path.
"""

from __future__ import annotations

from collections.abc import Mapping
from itertools import pairwise
from typing import Any

from core.curve import Curve
from core.scene_io.checks import Problems, Reader, SceneFileError, Where, show, unit_interval
from core.scene_io.kinds import Build, Kind, KindTable
from core.scene_io.paths import PATHS
from core.scene_io.tracks import read_track, write_track
from core.timing import EASE_KINDS, EaseTiming, PairTiming, TrackTiming

__all__ = ["TIMINGS", "TIMING_KINDS", "timing_from_dict", "timing_to_dict"]

_EASE_PARAMETERS = {"sine_cruise": ("k1", "k2"), "constant_acceleration": ("t1", "t2")}


# --- eases -----------------------------------------------------------------------------------


def _ease(kind: str) -> Kind:
    """An ease preset of ``EaseTiming``: start, end and the preset's two fractions, if any."""
    params = _EASE_PARAMETERS.get(kind, ())

    def read(reader: Reader, data: Mapping[str, Any], where: Where, context: Any) -> Build:
        start = reader.number(data["start"], (*where, "start")) if "start" in data else None
        end = reader.number(data["end"], (*where, "end")) if "end" in data else None
        if start is not None and end is not None and not start < end:
            reader.problem((*where, "end"), f"expected end > start ({show(start)})")
        values = {}
        for name in params:
            if name in data:
                values[name] = reader.number(
                    data[name], (*where, name), "a number in [0, 1]", unit_interval
                )
        if params and all(values.get(name) is not None for name in params):
            first, second = params
            a, b = values[first], values[second]
            assert a is not None and b is not None
            if not a <= b:
                reader.problem(
                    (*where, first),
                    f"expected 0 ≤ {first} ≤ {second} ≤ 1, got {first}={show(a)}, "
                    f"{second}={show(b)}",
                )
        return Build(EaseTiming, (kind, start, end), values)

    def write(timing: Any, problems: Problems, where: Where, context: Any) -> dict[str, Any]:
        return {"start": timing.start, "end": timing.end, **timing.params}

    return Kind(
        kind,
        EaseTiming,
        ("start", "end", *params),
        read,
        write,
        writes=lambda t: (
            isinstance(t, EaseTiming) and t.speed_constraints is None and t.kind == kind
        ),
    )


def _read_speed_constraints(
    reader: Reader, data: Mapping[str, Any], where: Where, context: Any
) -> Build:
    rest = reader.number(data["rest"], (*where, "rest")) if "rest" in data else None
    stop = reader.number(data["stop"], (*where, "stop")) if "stop" in data else None
    fastest: Any = None
    if "fastest" in data:
        value = data["fastest"]
        if isinstance(value, list):
            pair = reader.vector(value, (*where, "fastest"), 2, "a frame or [first, last] frames")
            fastest = None if pair is None else (float(pair[0]), float(pair[1]))
        else:
            fastest = reader.number(value, (*where, "fastest"), "a frame or [first, last]")
    if rest is not None and stop is not None and not rest < stop:
        reader.problem((*where, "stop"), f"expected stop > rest ({show(rest)})")
    elif rest is not None and stop is not None and fastest is not None:
        b1, b2 = fastest if isinstance(fastest, tuple) else (fastest, fastest)
        if not rest <= b1 <= b2 <= stop:
            reader.problem(
                (*where, "fastest"),
                f"expected rest ≤ fastest ≤ stop (first ≤ last), got rest={show(rest)}, "
                f"fastest={show(data['fastest'])}, stop={show(stop)}",
            )
    return Build(EaseTiming.from_speed_constraints, (rest, fastest, stop))


def _write_speed_constraints(
    timing: Any, problems: Problems, where: Where, context: Any
) -> dict[str, Any]:
    rest, (b1, b2), stop = timing.speed_constraints
    return {"rest": rest, "fastest": b1 if b1 == b2 else [b1, b2], "stop": stop}


# --- tracks and pairs ------------------------------------------------------------------------


def _read_track_timing(
    reader: Reader, data: Mapping[str, Any], where: Where, context: Any
) -> Build | None:
    track = read_track(reader, data["track"], (*where, "track")) if "track" in data else None
    return None if track is None else Build(TrackTiming, (track,))


def _write_track_timing(
    timing: Any, problems: Problems, where: Where, context: Any
) -> dict[str, Any] | None:
    track = write_track(timing.track, problems, (*where, "track"))
    return None if track is None else {"track": track}


def _pair_frames(
    reader: Reader, value: Any, where: Where, curve: Curve | None
) -> list[float | None] | None:
    if not isinstance(value, list):
        reader.problem(where, f"expected a list of frames (or null), got {show(value)}")
        return None
    if curve is not None:
        joints = getattr(curve, "segment_count", 1) + 1
        if len(value) != joints:
            reader.problem(
                where,
                f"expected {joints} entries (one per path joint: a frame or null), "
                f"got {len(value)}",
            )
            return None
    out: list[float | None] = []
    for i, item in enumerate(value):
        out.append(
            None
            if item is None
            else reader.number(item, (*where, i), "a finite frame number or null")
        )
    if len(out) < 2:
        reader.problem(where, "expected at least 2 entries (the first and last joints)")
        return None
    for i in (0, len(out) - 1):
        if value[i] is None:
            reader.problem((*where, i), "the first and last joints need a frame, got null")
    given = [(i, f) for i, f in enumerate(out) if f is not None]
    for (_, a), (j, b) in pairwise(given):
        if not b > a:
            reader.problem(
                (*where, j), f"expected frames to increase, got {show(b)} after {show(a)}"
            )
    return out


def _read_pairs(reader: Reader, data: Mapping[str, Any], where: Where, curve: Any) -> Build | None:
    smooth = data.get("smooth", False)
    if not isinstance(smooth, bool):
        reader.problem((*where, "smooth"), f"expected true or false, got {show(smooth)}")
    frames = _pair_frames(reader, data.get("frames"), (*where, "frames"), curve)
    if curve is None or frames is None:
        return None
    return Build(PairTiming, (curve, frames, smooth))


def _write_pairs(
    timing: Any, problems: Problems, where: Where, curve: Any
) -> dict[str, Any] | None:
    if (
        curve is not None
        and timing.path is not curve
        and PATHS.write(timing.path, Problems(), ()) != PATHS.write(curve, Problems(), ())
    ):
        problems.problem(where, "a pairs timing must belong to the object's own path")
        return None
    return {"frames": timing.frames, "smooth": timing.smooth}


TIMINGS = KindTable(
    "kind",
    "timing kind",
    "a timing object",
    [
        *(_ease(kind) for kind in EASE_KINDS),
        Kind(
            "speed_constraints",
            EaseTiming,
            ("rest", "fastest", "stop"),
            _read_speed_constraints,
            _write_speed_constraints,
            writes=lambda t: isinstance(t, EaseTiming) and t.speed_constraints is not None,
        ),
        Kind("track", TrackTiming, ("track",), _read_track_timing, _write_track_timing),
        Kind("pairs", PairTiming, ("frames",), _read_pairs, _write_pairs, ("smooth",)),
    ],
)
"""The timing kinds of the file; context: the object's path (pairs belong to its joints)."""

TIMING_KINDS: tuple[str, ...] = TIMINGS.names
"""Values of a timing's ``"kind"`` field in the file."""


def timing_to_dict(timing: Any, path: Curve | None = None) -> dict[str, Any]:
    """The file form of a timing; with ``path``, a pairs timing must belong to that path.

    A ``SceneFileError`` if it cannot be stored (a timing of another class, a track without
    columns).
    """
    problems = Problems()
    out = TIMINGS.write(timing, problems, (), path)
    result: dict[str, Any] = problems.result(out)
    return result


def timing_from_dict(data: Any, path: Curve | None = None) -> Any:
    """A timing from its file form (``timing_to_dict``), or a ``SceneFileError`` naming each
    problem; a "pairs" timing needs the ``path`` its frames belong to."""
    if isinstance(data, Mapping) and data.get("kind") == "pairs" and path is None:
        raise SceneFileError([("", "a pairs timing needs the path its frames belong to")])
    reader = Reader()
    timing = TIMINGS.read(reader, data, (), path)
    return reader.result(timing)
