"""Distance-time functions of the frame, and motion along a path timed by arc length.

A *timing* maps a frame to the arc-length FRACTION s ∈ [0, 1] travelled along a path:
``evaluate(frames, n=0)`` gives s (n = 0), ds/dframe (n = 1) or d²s/dframe² (n = 2); a scalar frame
gives a float, a 1-D array an array. ``frame_range`` is (start, end): before the start s stays
s(start) and after the end s(end), and the derivatives there are 0 (the object waits at rest). At
the start and end frames themselves derivatives take their one-sided value from inside the range.
Three kinds, one interface:

* ``EaseTiming``: an ease of ``core.ease`` stretched over a frame interval (and the lecture's
  "at rest at A, fastest at B, stopped at C" problem via ``EaseTiming.from_speed_constraints``);
* ``TrackTiming``: a distance-time track (anything with ``evaluate(frames, n)`` and
  ``frame_range``), evaluated only inside its keyed range;
* ``PairTiming``: position-time pairs, a frame for some joints of the path: constant speed per
  interval (the lecture's method) or a smooth monotone cubic.

``PathMotion`` combines a path (any ``Curve``) with a timing: position(frame) =
path(G⁻¹(s(frame) · L)) through the path's ``ArcLengthTable``, and velocity, speed and
acceleration in path units per frame. The timings know nothing of files: ``core.scene_io.timings``
reads and writes them.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from numbers import Integral, Real
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from core import ease, validate
from core.arclength import ArcLengthTable, u_at_lengths
from core.curve import Curve, FloatArray, as_derivative_order, as_parameter

__all__ = [
    "EASE_KINDS",
    "TIMING_PRESETS",
    "EaseTiming",
    "PairTiming",
    "PathMotion",
    "Timing",
    "TimingParameter",
    "TrackTiming",
    "convert_timing",
    "moved_timing_key",
    "parameters_at",
    "path_parameters",
    "preset_of",
    "timing_parameters",
    "timing_span",
    "with_parameter",
]

EASE_KINDS = ("linear", "sine", "sine_cruise", "constant_acceleration")
"""The ease presets of ``EaseTiming`` (the distance-time functions of ``core.ease``)."""

_EASE_PARAMETERS: dict[str, tuple[str, ...]] = {
    "linear": (),
    "sine": (),
    "sine_cruise": ("k1", "k2"),
    "constant_acceleration": ("t1", "t2"),
}

_HALF_PI = 0.5 * math.pi


@runtime_checkable
class Timing(Protocol):
    """A distance-time function of the frame: s ∈ [0, 1] and its frame derivatives."""

    @property
    def frame_range(self) -> tuple[float, float]: ...

    def evaluate(self, frames: ArrayLike, n: int = 0) -> float | FloatArray: ...


def _as_order(n: Any) -> int:
    order = as_derivative_order(n)
    if order > 2:
        raise ValueError(f"n: expected 0 (s), 1 (ds/dframe) or 2 (d²s/dframe²), got {order}")
    return order


class _TimingBase(ABC):
    """Shared ``evaluate``: argument checks and scalar/array shapes around ``_evaluate``."""

    __slots__ = ()

    def evaluate(self, frames: ArrayLike, n: int = 0) -> float | FloatArray:
        """s(frame) for n = 0, ds/dframe for n = 1, d²s/dframe² for n = 2; scalar or (N,)."""
        order = _as_order(n)
        values, scalar = as_parameter(frames, "frames")
        out = self._evaluate(values, order)
        return float(out[0]) if scalar else out

    @abstractmethod
    def _evaluate(self, frames: FloatArray, order: int) -> FloatArray:
        """Each timing's s and its derivatives at 1-D frames (order 0, 1, 2)."""


# --- eases --------------------------------------------------------------------------------------


class EaseTiming(_TimingBase):
    """An ease preset of ``core.ease`` over the frames [start, end]: s = ease((f − start) / D).

    D = end − start. ``kind`` is one of ``EASE_KINDS``; "sine_cruise" takes k1, k2 and
    "constant_acceleration" t1, t2, normalised fractions 0 ≤ first ≤ second ≤ 1 of the interval.
    Immutable.
    """

    __slots__ = ("_ease", "_end", "_kind", "_params", "_speed_constraints", "_start")

    def __init__(self, kind: str, start: float, end: float, **params: float) -> None:
        if not isinstance(kind, str) or kind not in EASE_KINDS:
            raise ValueError(f"kind: expected one of {', '.join(EASE_KINDS)}, got {kind!r}")
        first = validate.finite(start, "start")
        last = validate.finite(end, "end")
        if not first < last:
            raise ValueError(f"start, end: expected start < end, got start={start!r}, end={end!r}")
        names = _EASE_PARAMETERS[kind]
        unknown = sorted(set(params) - set(names))
        if unknown:
            allowed = ", ".join(names) if names else "none"
            raise ValueError(
                f"{unknown[0]}: not a parameter of the {kind!r} ease (parameters: {allowed})"
            )
        missing = [name for name in names if name not in params]
        if missing:
            raise ValueError(f"{missing[0]}: the {kind!r} ease needs {' and '.join(names)}")
        values = {name: validate.finite(params[name], name) for name in names}
        if names:
            a, b = (values[name] for name in names)
            if not 0.0 <= a <= b <= 1.0:
                raise ValueError(
                    f"{names[0]}, {names[1]}: expected 0 ≤ {names[0]} ≤ {names[1]} ≤ 1, "
                    f"got {names[0]}={a!r}, {names[1]}={b!r}"
                )
        self._kind = kind
        self._start = first
        self._end = last
        self._params = values
        self._ease = _ease_function(kind, values)
        self._speed_constraints: tuple[float, tuple[float, float], float] | None = None

    @classmethod
    def from_speed_constraints(
        cls, rest: float, fastest: float | Sequence[float], stop: float
    ) -> EaseTiming:
        """At rest at frame ``rest``, fastest at frame ``fastest`` (or from B1 to B2 for a pair),
        stopped at frame ``stop``: a constant-acceleration ease, t1 = (B1 − A)/(C − A), t2 =
        (B2 − A)/(C − A). The lecture's problem: ``from_speed_constraints(22, 34, 67)``.
        """
        a = validate.finite(rest, "rest")
        c = validate.finite(stop, "stop")
        if isinstance(fastest, np.ndarray):
            fastest = fastest.tolist()
        if isinstance(fastest, Real) and not isinstance(fastest, bool):
            b1 = b2 = validate.finite(fastest, "fastest")
        elif isinstance(fastest, Sequence) and not isinstance(fastest, str) and len(fastest) == 2:
            b1 = validate.finite(fastest[0], "fastest[0]")
            b2 = validate.finite(fastest[1], "fastest[1]")
        else:
            raise ValueError(f"fastest: expected a frame or a (first, last) pair, got {fastest!r}")
        if not a < c:
            raise ValueError(f"rest, stop: expected rest < stop, got rest={rest!r}, stop={stop!r}")
        if not a <= b1 <= b2 <= c:
            raise ValueError(
                f"fastest: expected rest ≤ fastest (first ≤ last) ≤ stop, got rest={rest!r}, "
                f"fastest={fastest!r}, stop={stop!r}"
            )
        if b1 == a or b2 == c:
            # At rest at A and fastest at A would jump from rest to full speed in no time.
            what = f"at rest at frame {a:g}" if b1 == a else f"stopped at frame {c:g}"
            raise ValueError(
                f"fastest: an object {what} cannot be fastest there (its speed would jump); "
                f"expected rest < fastest < stop, got rest={rest!r}, fastest={fastest!r}, "
                f"stop={stop!r}"
            )
        t1, t2 = ease.constant_acceleration_from_frames(a, b1, b2, c)
        timing = cls("constant_acceleration", a, c, t1=t1, t2=t2)
        timing._speed_constraints = (a, (b1, b2), c)
        return timing

    @property
    def kind(self) -> str:
        """The ease preset, one of ``EASE_KINDS``."""
        return self._kind

    @property
    def start(self) -> float:
        """First frame of the ease (s = 0 there and before)."""
        return self._start

    @property
    def end(self) -> float:
        """Last frame of the ease (s = 1 there and after)."""
        return self._end

    @property
    def params(self) -> dict[str, float]:
        """The ease's parameters (k1, k2 or t1, t2; empty for linear and sine), a copy."""
        return dict(self._params)

    @property
    def speed_constraints(self) -> tuple[float, tuple[float, float], float] | None:
        """(rest, (fastest_from, fastest_until), stop) if built by ``from_speed_constraints``."""
        return self._speed_constraints

    @property
    def frame_range(self) -> tuple[float, float]:
        """(start, end) in frames."""
        return (self._start, self._end)

    def _evaluate(self, frames: FloatArray, order: int) -> FloatArray:
        duration = self._end - self._start
        t = (frames - self._start) / duration
        if order == 0:
            return np.asarray(self._ease(t, False))
        if order == 1:
            return np.asarray(self._ease(t, True)) / duration
        return _ease_second_derivative(self._kind, self._params, t) / (duration * duration)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, EaseTiming):
            return NotImplemented
        return (self._kind, self._start, self._end, self._params) == (
            other._kind,
            other._start,
            other._end,
            other._params,
        )

    def __hash__(self) -> int:
        return hash((self._kind, self._start, self._end, tuple(sorted(self._params.items()))))

    def __repr__(self) -> str:
        params = "".join(f", {name}={value!r}" for name, value in self._params.items())
        return f"EaseTiming({self._kind!r}, {self._start!r}, {self._end!r}{params})"


def _ease_function(
    kind: str, params: dict[str, float]
) -> Callable[[FloatArray, bool], float | FloatArray]:
    if kind == "linear":
        return lambda t, velocity: ease.linear(t, velocity)
    if kind == "sine":
        return lambda t, velocity: ease.sine(t, velocity)
    if kind == "sine_cruise":
        k1, k2 = params["k1"], params["k2"]
        return lambda t, velocity: ease.sine_cruise(t, k1, k2, velocity)
    t1, t2 = params["t1"], params["t2"]
    return lambda t, velocity: ease.constant_acceleration(t, t1, t2, velocity)


def _ease_second_derivative(kind: str, params: dict[str, float], t: FloatArray) -> FloatArray:
    """d²s/dt² of the ease on normalised t, 0 outside [0, 1]; pieces split as ``core.ease`` does."""
    out = np.zeros_like(t)
    inside = (t >= 0.0) & (t <= 1.0)
    x = t[inside]
    if kind == "linear":
        return out
    if kind == "sine":
        out[inside] = 0.5 * math.pi * math.pi * np.cos(math.pi * x)
        return out
    part = np.zeros_like(x)
    if kind == "sine_cruise":
        k1, k2 = params["k1"], params["k2"]
        total = k1 / _HALF_PI + (k2 - k1) + (1.0 - k2) / _HALF_PI
        rising, falling = x < k1, x > k2
        if k1 > 0.0:
            part[rising] = (_HALF_PI / k1) * np.cos(_HALF_PI * x[rising] / k1) / total
        if k2 < 1.0:
            width = 1.0 - k2
            part[falling] = -(_HALF_PI / width) * np.sin(_HALF_PI * (x[falling] - k2) / width)
            part[falling] /= total
    else:
        t1, t2 = params["t1"], params["t2"]
        v0 = 2.0 / (1.0 - t1 + t2)
        if t1 > 0.0:
            part[x < t1] = v0 / t1
        if t2 < 1.0:
            part[x > t2] = -v0 / (1.0 - t2)
    out[inside] = part
    return out


# --- tracks -------------------------------------------------------------------------------------


class TrackTiming(_TimingBase):
    """A distance-time track: s(frame) = track.evaluate(frame), held outside ``frame_range``.

    ``track`` is anything with ``evaluate(frames, n)`` and ``frame_range`` (a ``core.track.Track``);
    its values are arc-length fractions and are passed through as they are (a value outside
    [0, 1] puts ``PathMotion`` at the path's end; the track's own extrapolation is not used).
    The track is referenced, not copied: edits to it show at once.
    """

    __slots__ = ("_track",)

    def __init__(self, track: Any) -> None:
        if not callable(getattr(track, "evaluate", None)) or not hasattr(track, "frame_range"):
            raise ValueError(
                f"track: expected an object with evaluate(frames, n) and frame_range, "
                f"got {type(track).__name__}"
            )
        self._track = track
        _ = self.frame_range  # checks the track's range now rather than at the first query

    @property
    def track(self) -> Any:
        """The wrapped distance-time track."""
        return self._track

    @property
    def frame_range(self) -> tuple[float, float]:
        """The track's (first, last) keyed frame."""
        try:
            first, last = self._track.frame_range
        except (TypeError, ValueError):
            raise ValueError(
                f"track.frame_range: expected (first, last), got {self._track.frame_range!r}"
            ) from None
        a = validate.finite(first, "track.frame_range[0]")
        b = validate.finite(last, "track.frame_range[1]")
        if not a <= b:
            raise ValueError(f"track.frame_range: expected first ≤ last, got {(a, b)}")
        return (a, b)

    def _evaluate(self, frames: FloatArray, order: int) -> FloatArray:
        first, last = self.frame_range
        clamped = np.clip(frames, first, last)
        out = np.array(self._track.evaluate(clamped, order), dtype=np.float64).reshape(frames.shape)
        if order > 0:
            out[(frames < first) | (frames > last)] = 0.0
        return out

    def __repr__(self) -> str:
        return f"TrackTiming({self._track!r})"


# --- position-time pairs ------------------------------------------------------------------------


class PairTiming(_TimingBase):
    """Position-time pairs: a frame for some joints of ``path`` (u = 0, 1, …, segment_count).

    ``frames`` has one entry per joint, None or NaN where the joint has no time; the first and last
    are required and the given ones increase strictly. Each given joint j is at arc-length fraction
    d_j = G(u_j)/L. ``smooth=False``: s is piecewise linear through the (frame, d) pairs, constant
    speed per interval (the lecture's method: segment arc lengths / durations). ``smooth=True``:
    the Fritsch–Carlson monotone cubic through the pairs with the Fritsch–Butland harmonic-mean
    slopes and three-point end slopes (Moler's pchip, as scipy's ``PchipInterpolator``): velocity
    continuous, never negative, s within each interval's end values.
    """

    __slots__ = ("_distances", "_entries", "_frames", "_path", "_slopes", "_smooth", "_table")

    def __init__(
        self,
        path: Curve,
        frames: Sequence[float | None] | ArrayLike,
        smooth: bool = False,
        *,
        tolerance: float = 1e-9,
        table: ArcLengthTable | None = None,
    ) -> None:
        _check_path(path)
        if not isinstance(smooth, bool):
            raise ValueError(f"smooth: expected True or False, got {smooth!r}")
        joints = _joint_parameters(path)
        entries = _as_joint_frames(frames, joints.size)
        if table is None:
            table = ArcLengthTable.from_curve(path, tolerance)
        elif not isinstance(table, ArcLengthTable):
            raise ValueError(f"table: expected an ArcLengthTable, got {type(table).__name__}")
        length = table.total_length
        if not length > 0.0:
            raise ValueError("path: expected a path of positive length, got length 0")
        given = ~np.isnan(entries)
        distances = np.asarray(table.length_at(joints[given])) / length
        distances = np.maximum.accumulate(np.clip(distances, 0.0, 1.0))
        distances[0], distances[-1] = 0.0, 1.0
        pair_frames = entries[given]
        for array in (entries, pair_frames, distances):
            array.flags.writeable = False
        self._path = path
        self._table = table
        self._smooth = smooth
        self._entries = entries
        self._frames = pair_frames
        self._distances = distances
        if smooth:
            slopes = _pchip_slopes(pair_frames, distances)
        else:
            slopes = np.diff(distances) / np.diff(pair_frames)
        slopes.flags.writeable = False
        self._slopes: FloatArray = slopes

    @property
    def path(self) -> Curve:
        """The path whose joints the frames belong to."""
        return self._path

    @property
    def table(self) -> ArcLengthTable:
        """The path's arc-length table (``PathMotion`` reuses it for the same path)."""
        return self._table

    @property
    def smooth(self) -> bool:
        """Whether s is the monotone cubic (True) or piecewise linear (False)."""
        return self._smooth

    @property
    def frames(self) -> list[float | None]:
        """One entry per joint as given: a frame, or None for a joint without a time."""
        return [None if math.isnan(f) else float(f) for f in self._entries]

    @property
    def pair_frames(self) -> FloatArray:
        """The given frames (m,), read-only, strictly increasing."""
        return self._frames

    @property
    def pair_distances(self) -> FloatArray:
        """The arc-length fractions d (m,) of the joints with a frame, read-only: 0, …, 1."""
        return self._distances

    @property
    def interval_speeds(self) -> FloatArray:
        """Average speed in path units per frame of each interval between given frames (m − 1,):
        its arc length / its duration; the speed of the constant-speed variant.
        """
        return self._table.total_length * np.diff(self._distances) / np.diff(self._frames)

    @property
    def frame_range(self) -> tuple[float, float]:
        """(first given frame, last given frame)."""
        return (float(self._frames[0]), float(self._frames[-1]))

    def _evaluate(self, frames: FloatArray, order: int) -> FloatArray:
        knots, d = self._frames, self._distances
        first, last = knots[0], knots[-1]
        inside = (frames >= first) & (frames <= last)
        clamped = np.clip(frames, first, last)
        index = np.clip(np.searchsorted(knots, clamped, side="right") - 1, 0, knots.size - 2)
        start = np.take(knots, index)
        width = np.take(knots, index + 1) - start
        x = (clamped - start) / width
        rise = np.take(d, index + 1) - np.take(d, index)
        if not self._smooth:
            if order == 0:
                out = np.take(d, index) + x * rise
            elif order == 1:
                out = np.take(self._slopes, index)
            else:
                out = np.zeros_like(frames)
        else:
            m0 = np.take(self._slopes, index)
            m1 = np.take(self._slopes, index + 1)
            y = 1.0 - x
            if order == 0:
                # Bernstein form relative to d_i: a flat interval stays exactly flat.
                e1 = width * m0 / 3.0
                e2 = rise - width * m1 / 3.0
                out = np.take(d, index) + 3.0 * x * y * (e1 * y + e2 * x) + rise * x**3
            else:
                middle = 3.0 * rise / width - m0 - m1
                if order == 1:
                    out = m0 * y * y + 2.0 * middle * x * y + m1 * x * x
                else:
                    out = 2.0 * ((middle - m0) * y + (m1 - middle) * x) / width
        if order == 0:
            out = np.clip(out, 0.0, 1.0)
            out[frames <= first] = 0.0
            out[frames >= last] = 1.0
        else:
            out[~inside] = 0.0
        return out

    def on_path(self, path: Curve, joint_map: ArrayLike | None = None) -> PairTiming:
        """The same pairs on a new path: old joint j's frame goes to joint ``joint_map[j]``
        (−1: the joint is gone; None: the same joints). The first and last joints keep the first
        and last frames; a new joint, or an old end that is now inside, has no frame."""
        old = self.frames
        count = _joint_parameters(path).size
        mapping = np.arange(len(old)) if joint_map is None else np.asarray(joint_map, dtype=int)
        if mapping.shape != (len(old),):
            raise ValueError(
                f"joint_map: expected one entry per old joint ({len(old)}), got {mapping.shape}"
            )
        frames: list[float | None] = [None] * count
        for j, i in enumerate(mapping.tolist()):
            if 0 < j < len(old) - 1 and 0 <= i < count:
                frames[i] = old[j]
        frames[0], frames[-1] = old[0], old[-1]
        tolerance = self._table.tolerance or 1e-9
        table = self._table if path is self._path else None
        return PairTiming(path, frames, self._smooth, tolerance=tolerance, table=table)

    def __repr__(self) -> str:
        return f"PairTiming({self._path!r}, {self.frames!r}, smooth={self._smooth})"


def _check_path(path: Any) -> None:
    if not isinstance(path, Curve):
        raise ValueError(
            f"path: expected a Curve (domain, evaluate(u, n)), got {type(path).__name__}"
        )


def _joint_parameters(path: Curve) -> FloatArray:
    """u of the path's joints: its domain cut into ``segment_count`` equal pieces (or one)."""
    u0, u1 = (float(x) for x in path.domain)
    count = getattr(path, "segment_count", 1)
    if not isinstance(count, Integral) or isinstance(count, bool) or count < 1:
        count = 1
    joints = u0 + (u1 - u0) * np.arange(int(count) + 1) / int(count)
    joints[-1] = u1
    return joints


def _as_joint_frames(frames: Any, count: int) -> FloatArray:
    if isinstance(frames, str | bytes | Mapping) or not hasattr(frames, "__iter__"):
        raise ValueError(f"frames: expected a sequence of frames (or None), got {frames!r}")
    items = list(frames)
    if len(items) != count:
        raise ValueError(
            f"frames: expected one entry per path joint ({count}), got {len(items)} entries"
        )
    entries = np.empty(count)
    for i, item in enumerate(items):
        if item is None:
            entries[i] = np.nan
        elif isinstance(item, bool) or not isinstance(item, Real):
            raise ValueError(f"frames[{i}]: expected a frame number or None, got {item!r}")
        elif math.isnan(float(item)):
            entries[i] = np.nan
        elif math.isinf(float(item)):
            raise ValueError(f"frames[{i}]: expected a finite frame number or None, got {item!r}")
        else:
            entries[i] = float(item)
    for i in (0, count - 1):
        if math.isnan(entries[i]):
            end = "first" if i == 0 else "last"
            raise ValueError(f"frames[{i}]: the {end} joint needs a frame, got None")
    given = np.flatnonzero(~np.isnan(entries))
    steps = np.diff(entries[given])
    if np.any(steps <= 0.0):
        k = int(np.argmax(steps <= 0.0))
        i, j = int(given[k]), int(given[k + 1])
        raise ValueError(
            f"frames[{j}]: expected given frames to increase strictly, got {entries[j]!r} "
            f"after frames[{i}] = {entries[i]!r}"
        )
    return entries


def _pchip_slopes(x: FloatArray, y: FloatArray) -> FloatArray:
    """Monotone slopes at the knots: Fritsch–Butland weighted harmonic means inside, the
    three-point formula clipped to the monotone range at the ends (scipy's PchipInterpolator).
    """
    h = np.diff(x)
    delta = np.diff(y) / h
    if x.size == 2:
        return np.array([delta[0], delta[0]])
    slopes = np.empty(x.size)
    w1 = 2.0 * h[1:] + h[:-1]
    w2 = h[1:] + 2.0 * h[:-1]
    flat = (delta[1:] == 0.0) | (delta[:-1] == 0.0)  # data are non-decreasing: no sign change
    with np.errstate(divide="ignore"):
        mean = (w1 / delta[:-1] + w2 / delta[1:]) / (w1 + w2)
        slopes[1:-1] = np.where(flat, 0.0, 1.0 / mean)
    slopes[0] = _pchip_end(h[0], h[1], delta[0], delta[1])
    slopes[-1] = _pchip_end(h[-1], h[-2], delta[-1], delta[-2])
    return slopes


def _pchip_end(h0: float, h1: float, m0: float, m1: float) -> float:
    slope = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(slope) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(slope) > 3.0 * abs(m0):
        return 3.0 * m0
    return float(slope)


# --- motion along a path ----------------------------------------------------------------------


_REMEMBERED_QUERY = 64  # frames: a PathMotion remembers its last u query at least this large
# (and the positions there, once asked: the path view's and the viewport's ticks share them)


def path_parameters(motions: Sequence[PathMotion], frames: ArrayLike) -> list[FloatArray]:
    """``motion.u_at(frames)`` of each motion at the same frames (a 1-D array), bit for bit and
    remembered as ``u_at`` remembers them: the arc-length inversions of all of them are done
    together (``core.arclength.u_at_lengths``), as a scene evaluating many frames needs them."""
    values, scalar = as_parameter(frames, "frames")
    if scalar:
        raise ValueError("frames: expected a 1-D array of frames, got a scalar")
    out: list[FloatArray | None] = [motion._known_u(values) for motion in motions]
    todo = [(i, motion) for i, motion in enumerate(motions) if out[i] is None]
    distances = [motion._timing_at(values, 0) * motion._length for _, motion in todo]
    found = u_at_lengths([motion._table for _, motion in todo], distances)
    for (i, motion), u in zip(todo, found, strict=True):
        motion._remember(values, u)
        out[i] = u
    return [u for u in out if u is not None]


class PathMotion:
    """Motion along ``path`` timed by ``timing``: position(frame) = path(G⁻¹(s(frame) · L)).

    Builds the path's ``ArcLengthTable`` once (or reuses a ``PairTiming``'s for the same path).
    Speed and acceleration come exactly from the timing (L·s', L·s''); vectors use the path's unit
    tangent, or the direction of P'' where P'(u) = 0 (e.g. a Bézier end on its own handle).
    """

    __slots__ = ("_last_one", "_last_position", "_last_u", "_length", "_path", "_table", "_timing")

    def __init__(self, path: Curve, timing: Timing, tolerance: float = 1e-9) -> None:
        _check_path(path)
        self._last_u: tuple[FloatArray, FloatArray] | None = None
        self._last_position: FloatArray | None = None  # at the frames of ``_last_u``
        self._last_one: tuple[float, float] | None = None  # (frame, u) of the last single frame
        if not callable(getattr(timing, "evaluate", None)) or not hasattr(timing, "frame_range"):
            raise ValueError(
                "timing: expected a timing (evaluate(frames, n), frame_range), "
                f"got {type(timing).__name__}"
            )
        if (
            isinstance(timing, PairTiming)
            and timing.path is path
            and timing.table.tolerance == tolerance
        ):
            self._table = timing.table
        else:
            self._table = ArcLengthTable.from_curve(path, tolerance)
        self._path = path
        self._timing = timing
        self._length = self._table.total_length

    def on_path(self, path: Curve, joint_map: ArrayLike | None = None) -> PathMotion:
        """The same timing on a new path (an edited one), with this motion's arc-length
        tolerance: the one way a timing follows its path. Position-time pairs move with their
        joints (``PairTiming.on_path``; ``joint_map`` from the edit's ``PathEdit``)."""
        tolerance = self._table.tolerance or 1e-9
        timing = self._timing
        if isinstance(timing, PairTiming):
            timing = timing.on_path(path, joint_map)
        return PathMotion(path, timing, tolerance)

    def with_timing(self, timing: Timing) -> PathMotion:
        """This path with another timing (position-time pairs are put on this path)."""
        if isinstance(timing, PairTiming) and timing.path is not self._path:
            timing = timing.on_path(self._path)
        return PathMotion(self._path, timing, self._table.tolerance or 1e-9)

    @property
    def path(self) -> Curve:
        """The path travelled."""
        return self._path

    @property
    def timing(self) -> Timing:
        """The distance-time function s(frame)."""
        return self._timing

    @property
    def table(self) -> ArcLengthTable:
        """The path's arc-length table."""
        return self._table

    @property
    def length(self) -> float:
        """Arc length L of the whole path, in path units."""
        return self._length

    @property
    def frame_range(self) -> tuple[float, float]:
        """The timing's (start, end) frames."""
        start, end = self._timing.frame_range
        return (float(start), float(end))

    def _timing_at(self, frames: FloatArray, n: int) -> FloatArray:
        return np.asarray(self._timing.evaluate(frames, n), dtype=np.float64).reshape(frames.shape)

    def _u(self, frames: FloatArray) -> FloatArray:
        known = self._known_u(frames)
        if known is not None:
            return known
        distance = self._timing_at(frames, 0) * self._length
        u = np.atleast_1d(np.asarray(self._table.u_at_length(distance), dtype=np.float64))
        self._remember(frames, u)
        return u

    def _known_u(self, frames: FloatArray) -> FloatArray | None:
        """u at frames if remembered. The editor's views ask the same many frames (their ticks)
        of one motion in turn: the last large query is remembered (the motion is immutable).
        So is the last single frame (the current frame, asked by the scene's evaluation and by
        each view that shows where the object is)."""
        if frames.size == 1 and self._last_one is not None:
            frame, u_one = self._last_one
            if frame == float(frames[0]):
                return np.array([u_one])
        if self._remembers(frames):
            assert self._last_u is not None
            return self._last_u[1].copy()
        return None

    def _remember(self, frames: FloatArray, u: FloatArray) -> None:
        if frames.size >= _REMEMBERED_QUERY:
            self._last_u = (frames.copy(), u.copy())
            self._last_position = None
        elif frames.size == 1:
            self._last_one = (float(frames[0]), float(u[0]))

    def _remembers(self, frames: FloatArray) -> bool:
        """Whether ``frames`` are those of the remembered u query."""
        last = self._last_u
        return (
            last is not None and last[0].shape == frames.shape and np.array_equal(last[0], frames)
        )

    def distance(self, frames: ArrayLike) -> float | FloatArray:
        """Arc length travelled from the path's start, s(frame) · L, in path units."""
        values, scalar = as_parameter(frames, "frames")
        out = self._timing_at(values, 0) * self._length
        return float(out[0]) if scalar else out

    def u_at(self, frames: ArrayLike) -> float | FloatArray:
        """The path parameter at each frame: G⁻¹(s(frame) · L)."""
        values, scalar = as_parameter(frames, "frames")
        out = self._u(values)
        return float(out[0]) if scalar else out

    def position(self, frames: ArrayLike) -> FloatArray:
        """Points on the path: scalar frame → (dim,), (N,) → (N, dim)."""
        values, scalar = as_parameter(frames, "frames")
        if self._last_position is not None and self._remembers(values):
            return self._last_position.copy()
        out = np.asarray(self._path.evaluate(self._u(values)), dtype=np.float64)
        if values.size >= _REMEMBERED_QUERY:  # these frames' u is the one remembered now
            self._last_position = out.copy()
        return out[0] if scalar else out

    def speed(self, frames: ArrayLike) -> float | FloatArray:
        """Speed along the path in units per frame, L · ds/dframe (exact from the timing)."""
        values, scalar = as_parameter(frames, "frames")
        out = self._timing_at(values, 1) * self._length
        return float(out[0]) if scalar else out

    def acceleration(self, frames: ArrayLike) -> float | FloatArray:
        """Tangential acceleration in units per frame², L · d²s/dframe²."""
        values, scalar = as_parameter(frames, "frames")
        out = self._timing_at(values, 2) * self._length
        return float(out[0]) if scalar else out

    def velocity(self, frames: ArrayLike) -> FloatArray:
        """Velocity vectors, speed × unit tangent (= P'(u) · du/dframe): (dim,) or (N, dim)."""
        values, scalar = as_parameter(frames, "frames")
        tangent, _ = self._tangent_and_curvature(self._u(values), curvature=False)
        out = (self._timing_at(values, 1) * self._length)[:, np.newaxis] * tangent
        return out[0] if scalar else out

    def acceleration_vector(self, frames: ArrayLike) -> FloatArray:
        """Full acceleration, tangential L·s''·T plus normal (L·s')²·κN: (dim,) or (N, dim).

        Where P'(u) = 0 the curvature is undefined and the normal part is taken as 0.
        """
        values, scalar = as_parameter(frames, "frames")
        tangent, curvature = self._tangent_and_curvature(self._u(values), curvature=True)
        speed = self._timing_at(values, 1) * self._length
        along = self._timing_at(values, 2) * self._length
        out = along[:, np.newaxis] * tangent + (speed * speed)[:, np.newaxis] * curvature
        return out[0] if scalar else out

    def _tangent_and_curvature(
        self, u: FloatArray, curvature: bool
    ) -> tuple[FloatArray, FloatArray]:
        """Unit tangents T (N, dim) and curvature vectors κN = dT/ds (zeros unless asked)."""
        first = np.asarray(self._path.evaluate(u, 1), dtype=np.float64).reshape(u.size, -1)
        norm = np.sqrt(np.einsum("ij,ij->i", first, first))
        moving = norm > 0.0
        tangent = np.zeros_like(first)
        tangent[moving] = first[moving] / norm[moving, np.newaxis]
        normal = np.zeros_like(first)
        need_second = curvature or not moving.all()
        if need_second:
            second = np.asarray(self._path.evaluate(u, 2), dtype=np.float64).reshape(u.size, -1)
            stopped = ~moving
            if stopped.any():
                # P' = 0: the curve leaves the point along P'' (P(u + h) − P(u) ≈ P''·h²/2).
                towards = second[stopped]
                size = np.sqrt(np.einsum("ij,ij->i", towards, towards))
                with np.errstate(divide="ignore", invalid="ignore"):
                    tangent[stopped] = np.where(
                        size[:, np.newaxis] > 0.0, towards / size[:, np.newaxis], 0.0
                    )
            if curvature:
                t, s2, n2 = tangent[moving], second[moving], norm[moving, np.newaxis]
                along = np.einsum("ij,ij->i", s2, t)[:, np.newaxis]
                normal[moving] = (s2 - along * t) / (n2 * n2)
        return tangent, normal

    def __repr__(self) -> str:
        return f"PathMotion({self._path!r}, {self._timing!r}, length={self._length:.6g})"


# --- the parameters an editor drags, and conversions between kinds -------------------------------

TIMING_PRESETS = (*EASE_KINDS, "track", "pairs", "pairs_smooth")
"""What a timing can be turned into (``convert_timing``): the eases, a distance-time track, and
position-time pairs at constant speed ("pairs") or smooth ("pairs_smooth")."""

_DEFAULT_FRACTIONS = (0.25, 0.75)


@dataclass(frozen=True)
class TimingParameter:
    """One parameter of a timing that lives at a frame: its name, frame and label ("t1 34")."""

    name: str
    frame: float
    label: str


def preset_of(timing: Any) -> str | None:
    """The ``TIMING_PRESETS`` entry a timing is (a speed-constraint ease: constant_acceleration)."""
    if isinstance(timing, EaseTiming):
        return timing.kind
    if isinstance(timing, TrackTiming):
        return "track"
    if isinstance(timing, PairTiming):
        return "pairs_smooth" if timing.smooth else "pairs"
    return None


def _frame_text(frame: float) -> str:
    return f"{frame:.0f}" if abs(frame - round(frame)) < 1e-9 else f"{frame:.2f}"


def _ease_frames(timing: EaseTiming) -> tuple[float, float, float, float] | None:
    """(start, A, B, end) with A, B the frames of the two parameters, or None for none."""
    params = list(timing.params.values())
    if not params:
        return None
    span = timing.end - timing.start
    return (
        timing.start,
        timing.start + params[0] * span,
        timing.start + params[1] * span,
        timing.end,
    )


def timing_parameters(timing: Any) -> list[TimingParameter]:
    """The parameters of a timing that sit at frames, in frame order: an ease's start and end and
    its t1/t2 or k1/k2 (at start + fraction · duration), the given frames of position-time pairs
    (a distance-time track has its keys instead)."""
    if isinstance(timing, EaseTiming):
        names = list(timing.params)
        acceleration = timing.kind == "constant_acceleration"
        first, last = ("rest", "stop") if acceleration else ("start", "end")
        out = [TimingParameter("start", timing.start, f"{first} {_frame_text(timing.start)}")]
        frames = _ease_frames(timing)
        if frames is not None:
            out.append(TimingParameter("a", frames[1], f"{names[0]} {_frame_text(frames[1])}"))
            out.append(TimingParameter("b", frames[2], f"{names[1]} {_frame_text(frames[2])}"))
        out.append(TimingParameter("end", timing.end, f"{last} {_frame_text(timing.end)}"))
        return out
    if isinstance(timing, PairTiming):
        return [
            TimingParameter(f"joint{j}", float(f), f"P{j} {_frame_text(float(f))}")
            for j, f in enumerate(timing.frames)
            if f is not None
        ]
    return []


def parameters_at(timing: Any, name: str) -> list[str]:
    """The parameters on the same frame as ``name`` (itself included), in frame order."""
    shown = timing_parameters(timing)
    here = next((p.frame for p in shown if p.name == name), None)
    if here is None:
        return [name]
    return [p.name for p in shown if abs(p.frame - here) < 1e-9]


def with_parameter(timing: Any, name: str, frame: float, gap: float = 1.0) -> Any:
    """A new timing with parameter ``name`` (``timing_parameters``) moved to ``frame``.

    The other parameters keep their frames but are pushed along, never crossed; gap is the least
    frames between an ease's start and end, or between two given pair frames.
    """
    at = validate.finite(frame, "frame")
    if isinstance(timing, EaseTiming):
        return _ease_with(timing, name, at, gap)
    if isinstance(timing, PairTiming):
        return _pairs_with(timing, name, at, gap)
    raise ValueError(f"timing: a {type(timing).__name__} has no parameter {name!r} to drag")


def _ease_with(timing: EaseTiming, name: str, frame: float, gap: float) -> EaseTiming:
    start, end = timing.start, timing.end
    frames = _ease_frames(timing)
    a, b = (start, end) if frames is None else frames[1:3]
    # Speed constraints keep the fastest frames strictly inside: at rest, then fastest.
    inner = gap if timing.speed_constraints is not None else 0.0
    span = max(gap, 2.0 * inner)
    if name == "start":
        start = min(frame, end - span)
        a = max(a, start + inner)
        b = max(b, a)
    elif name == "end":
        end = max(frame, start + span)
        b = min(b, end - inner)
        a = min(a, b)
    elif name == "a" and frames is not None:
        a = float(np.clip(frame, start + inner, b))
    elif name == "b" and frames is not None:
        b = float(np.clip(frame, a, end - inner))
    else:
        raise ValueError(f"name: the {timing.kind} ease has no parameter {name!r}")
    if timing.speed_constraints is not None:
        return EaseTiming.from_speed_constraints(start, a if a == b else (a, b), end)
    if frames is None:
        return EaseTiming(timing.kind, start, end)
    span = end - start
    first = float(np.clip((a - start) / span, 0.0, 1.0))
    second = float(np.clip((b - start) / span, first, 1.0))
    names = list(timing.params)
    return EaseTiming(timing.kind, start, end, **{names[0]: first, names[1]: second})


def _pairs_with(timing: PairTiming, name: str, frame: float, gap: float) -> PairTiming:
    if not name.startswith("joint"):
        raise ValueError(f"name: position-time pairs have no parameter {name!r}")
    j = int(name[5:])
    frames = list(timing.frames)
    if not 0 <= j < len(frames) or frames[j] is None:
        raise ValueError(f"name: joint {j} has no frame to move")
    before = [f for f in frames[:j] if f is not None]
    after = [f for f in frames[j + 1 :] if f is not None]
    low = before[-1] + gap if before else -np.inf
    high = after[0] - gap if after else np.inf
    frames[j] = float(np.clip(frame, low, high)) if low <= high else frames[j]
    return PairTiming(timing.path, frames, timing.smooth, table=timing.table)


def timing_span(timing: Any, scene_range: tuple[float, float]) -> tuple[float, float]:
    """The frames a timing converted from ``timing`` should span: its own, else the scene's."""
    try:
        start, end = (float(v) for v in timing.frame_range)
    except (AttributeError, TypeError, ValueError):
        start, end = scene_range
    if not end > start:
        start, end = scene_range
    if not end > start:
        end = start + 1.0
    return start, end


def convert_timing(motion: PathMotion, preset: str, scene_range: tuple[float, float]) -> Any:
    """A timing of another ``TIMING_PRESETS`` kind for ``motion``'s path, sensibly set up.

    Eases keep the current frame range; t1/t2 and k1/k2 carry over to each other (else 0.25 and
    0.75). A distance-time track gets keys at the ease's start, parameter frames and end, valued
    as the current timing there (auto-clamped, so the ends ease in and out). Position-time pairs
    give each joint of the path the frame at which the current timing reaches it (rounded to
    whole frames when that keeps them increasing), or frames in proportion to arc length.
    """
    validate.choice(preset, TIMING_PRESETS, "preset")
    timing = motion.timing
    start, end = timing_span(timing, scene_range)
    if preset in ("linear", "sine"):
        return EaseTiming(preset, start, end)
    if preset in ("sine_cruise", "constant_acceleration"):
        fractions = _DEFAULT_FRACTIONS
        if isinstance(timing, EaseTiming) and timing.params:
            first, second = tuple(timing.params.values())[:2]
            fractions = (first, second)
        names = _EASE_PARAMETERS[preset]
        return EaseTiming(preset, start, end, **dict(zip(names, fractions, strict=True)))
    if preset == "track":
        return TrackTiming(_track_from(timing, start, end))
    return PairTiming(motion.path, _joint_frames(motion, start, end), preset == "pairs_smooth")


def _track_from(timing: Any, start: float, end: float) -> Any:
    from core.track import Track  # the track layer sits beside this one; only this needs it

    frames = [start, end]
    if isinstance(timing, EaseTiming | PairTiming):
        frames = sorted({p.frame for p in timing_parameters(timing)} | {start, end})
    frames = [f for f in frames if start <= f <= end]
    values = np.asarray(timing.evaluate(np.asarray(frames)), dtype=np.float64)
    values[0], values[-1] = 0.0, 1.0
    keep = np.concatenate([[True], np.diff(frames) > 1e-6])
    return Track.from_keys(np.asarray(frames)[keep], values[keep], tangent="auto-clamped")


def _joint_frames(motion: PathMotion, start: float, end: float) -> list[float | None]:
    path = motion.path
    joints = _joint_parameters(path)
    count = joints.size - 1
    length = motion.length
    fractions = np.asarray(motion.table.length_at(joints), dtype=np.float64) / max(length, 1e-300)
    samples = np.linspace(start, end, int(np.clip(8 * (end - start), 64, 8000)) + 1)
    reached = np.maximum.accumulate(np.asarray(motion.timing.evaluate(samples), dtype=np.float64))
    frames = np.interp(fractions, reached, samples)
    frames[0], frames[-1] = start, end
    for candidate in (np.round(frames), frames, start + fractions * (end - start)):
        candidate[0], candidate[-1] = start, end
        if np.all(np.diff(candidate) > 0.0):
            return [float(f) for f in candidate]
    return [start, *([None] * (count - 1)), end]


def moved_timing_key(track: Any, index: int, dframe: float, dvalue: float, free: bool) -> Any:
    """A copy of a distance-time track with key ``index`` moved by (dframe, dvalue).

    The key stays strictly between its neighbours' frames (1 frame apart, 0.01 with ``free``),
    on a whole frame unless ``free``, and its value in [0, 1] (the fraction of the path).
    """
    frames = np.asarray(track.frames, dtype=np.float64)
    values = np.asarray(track.values, dtype=np.float64)
    i = validate.index(index, frames.size, "index")
    gap = 0.01 if free else 1.0
    frame = frames[i] + validate.finite(dframe, "dframe")
    if not free:
        frame = float(np.round(frame))
    low = frames[i - 1] + gap if i > 0 else -np.inf
    high = frames[i + 1] - gap if i + 1 < frames.size else np.inf
    frame = float(np.clip(frame, low, high)) if low <= high else float(frames[i])
    value = float(np.clip(values[i] + validate.finite(dvalue, "dvalue"), 0.0, 1.0))
    copy = track.copy()
    copy.move_keys([i], frame - frames[i], value - values[i])
    return copy
