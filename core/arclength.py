"""Arc length of a curve: s = G(u), u = G⁻¹(s) and advancing a parameter by a distance.

``ArcLengthTable`` is built once per curve edit and answers every query with a lookup plus a
little arithmetic. It comes in two flavours with one interface:

* from a given table of (u, s) samples, as in the lecture: linear interpolation between entries
  (``ArcLengthTable(u_samples, s_samples)``);
* from a curve (``ArcLengthTable.from_curve``): the speed |P'(u)| is interpolated on adaptively
  halved intervals by Chebyshev polynomials, checked between the nodes, until it is within
  tolerance / (domain width) everywhere; integrated exactly, that makes G(u) good to the tolerance
  at every u, not only at the breakpoints. ``length_at`` evaluates the integrated series
  (Clenshaw) and ``u_at_length`` inverts it by safeguarded Newton; queries never touch the curve.

Why not Gauss-Legendre per interval, plus Gauss-Legendre from the interval's start for a query?
Near a (complex) root of the speed, GL's error oscillates in sign with the interval's length: the
whole-interval rule can agree with its halves and quarters by luck while both are off, and partial
lengths from the interval's start were off by 12× the whole interval's estimate on random paths.
A max-norm check of the speed between the nodes bounds every partial length at once.

Out-of-range arguments are clamped, never rejected, so that animation code can overshoot the ends:
u is clamped to the table's domain and s to [0, total_length].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from numbers import Integral
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.curve import Curve, FloatArray, as_parameter

IndexArray = NDArray[np.intp]

__all__ = ["LECTURE_TABLE", "ArcLengthTable", "u_at_lengths"]

LECTURE_TABLE: tuple[tuple[float, ...], tuple[float, ...]] = (
    tuple(round(0.05 * i, 2) for i in range(21)),
    (0.000, 0.080, 0.150, 0.230, 0.320, 0.400, 0.500, 0.600, 0.720, 0.800, 0.860,
     0.900, 0.920, 0.932, 0.944, 0.959, 0.972, 0.984, 0.994, 0.998, 1.000),
)  # fmt: skip
"""The lecture's table (u_samples, s_samples): ``ArcLengthTable(*LECTURE_TABLE)``."""

_ORDER = 16  # Chebyshev nodes per interval: the speed is interpolated by a degree-15 polynomial
_THETA = np.pi * (np.arange(_ORDER) + 0.5) / _ORDER
_NODES = np.cos(_THETA)[::-1]  # first-kind Chebyshev points on [-1, 1], ascending
# Speed samples at the nodes → Chebyshev coefficients (a DCT-II as a matrix).
_TO_COEFFICIENTS = (2.0 / _ORDER) * np.cos(np.outer(np.arange(_ORDER), _THETA[::-1]))
_TO_COEFFICIENTS[0] /= 2.0
# Check points between and outside the nodes (the extrema of T_ORDER) and the series there.
_CHECKS = np.cos(np.pi * np.arange(_ORDER + 1) / _ORDER)[::-1]
_AT_CHECKS = np.cos(np.outer(np.arange(_ORDER), np.arccos(_CHECKS)))
_SAMPLES = np.concatenate([_NODES, _CHECKS])  # where an interval's speed is evaluated
_INITIAL_INTERVALS = 8  # for a curve without ``segment_count``
_MAX_LEVELS = 60
_EPS = float(np.finfo(np.float64).eps)
_NOISE = 64.0 * _EPS  # round-off floor, relative to the curve's top speed
_NEWTON_SHARE = 0.01  # Newton stops at |G(u) − s| ≤ this × tolerance
_MAX_NEWTON = 100
_SCALAR_QUERIES = 4  # up to this many queries are inverted one by one in Python floats
_GUIDE_PIECES = 8  # equal pieces of each table interval where G is kept for the first guess
_GUIDE_SHARES = np.arange(_GUIDE_PIECES + 1) / _GUIDE_PIECES
_GUIDE_X = 2.0 * _GUIDE_SHARES - 1.0
# G's series (ORDER + 1 terms) → its values and x-derivatives at the pieces' ends.
_GUIDE_VALUES = np.polynomial.chebyshev.chebvander(_GUIDE_X, _ORDER)
_GUIDE_SLOPES = np.stack(
    [np.polynomial.chebyshev.chebval(_GUIDE_X, np.polynomial.chebyshev.chebder(row))
     for row in np.eye(_ORDER + 1)],
    axis=1,
)  # fmt: skip
_BLOCK = 8192  # queries per block: fresh-page temporaries make one huge batch slower


class ArcLengthTable:
    """Cumulative arc length s = G(u) of a curve and its inverse, as a table built once.

    Built from given samples (linear interpolation, the lecture's method) or with
    ``from_curve`` (adaptive Chebyshev interpolation of the speed, exact to an absolute tolerance).
    """

    __slots__ = ("_guide", "_s", "_series", "_tolerance", "_u", "_uniform_step")

    def __init__(self, u_samples: ArrayLike, s_samples: ArrayLike) -> None:
        """Table of G from samples: u strictly increasing, s non-decreasing from 0, same length ≥ 2.

        Queries interpolate linearly between the entries.
        """
        u = _as_samples(u_samples, "u_samples")
        s = _as_samples(s_samples, "s_samples")
        if u.shape != s.shape:
            raise ValueError(
                f"s_samples: expected as many entries as u_samples ({u.size}), got {s.size}"
            )
        steps = np.diff(u)
        if np.any(steps <= 0.0):
            bad = int(np.argmax(steps <= 0.0)) + 1
            raise ValueError(
                f"u_samples[{bad}]: expected strictly increasing values, got {u[bad]!r} "
                f"after {u[bad - 1]!r}"
            )
        if s[0] != 0.0:
            raise ValueError(f"s_samples[0]: expected 0 (lengths from the start), got {s[0]!r}")
        rises = np.diff(s)
        if np.any(rises < 0.0):
            bad = int(np.argmax(rises < 0.0)) + 1
            raise ValueError(
                f"s_samples[{bad}]: expected non-decreasing lengths, got {s[bad]!r} "
                f"after {s[bad - 1]!r}"
            )
        u.flags.writeable = False
        s.flags.writeable = False
        self._u: FloatArray = u
        self._s: FloatArray = s
        # Curve-backed: row k holds coefficient k of G on every interval, in x ∈ [-1, 1].
        self._series: FloatArray | None = None
        # Curve-backed: G on _GUIDE_PIECES equal pieces of every interval (``_Guide``).
        self._guide: _Guide | None = None
        self._tolerance: float | None = None
        self._uniform_step: float | None = _uniform_step(steps)

    @classmethod
    def from_curve(cls, curve: Curve, tolerance: float = 1e-9) -> ArcLengthTable:
        """Table of any ``Curve`` (speed = |evaluate(u, 1)|), every length exact to ``tolerance``.

        ``tolerance`` is an absolute bound on G(u) for every u, in curve units. The domain starts
        as the curve's segments (``segment_count`` unit pieces, e.g. a PiecewiseCubic) or as 8
        intervals; an interval is halved until the Chebyshev interpolant of the speed on it is
        within tolerance / (domain width) at check points between its nodes, or within round-off:
        64 eps × the curve's top speed plus the speed's change over u's own float resolution,
        4 eps·|u|·|speed'| (so on a 10,000-segment path lengths are good to ~1e-10, not 1e-13).
        The curve is not kept.
        """
        tolerance = _as_tolerance(tolerance)
        u0, u1 = _as_domain(curve)
        count = getattr(curve, "segment_count", None)
        if not isinstance(count, Integral) or isinstance(count, bool) or count < 1:
            count = _INITIAL_INTERVALS
        edges = np.linspace(u0, u1, int(count) + 1)
        edges[-1] = u1
        starts, series = _adaptive_intervals(curve, edges, tolerance / (u1 - u0))
        lengths = series.sum(axis=0)  # G at x = 1, since T_k(1) = 1
        table = cls._trusted(np.append(starts, u1), _cumulative_sum(lengths))
        series.flags.writeable = False
        table._series = series
        table._tolerance = tolerance
        table._guide = _Guide(table._u, table._s, series)
        return table

    @classmethod
    def _trusted(cls, u: FloatArray, s: FloatArray) -> ArcLengthTable:
        """A table of samples built here (strictly increasing u, non-decreasing s from 0): the
        constructor's checks and copies skipped, its fields the same."""
        table = cls.__new__(cls)
        u.flags.writeable = False
        s.flags.writeable = False
        table._u, table._s = u, s
        table._series, table._tolerance, table._guide = None, None, None
        table._uniform_step = _uniform_step(np.diff(u))
        return table

    @property
    def domain(self) -> tuple[float, float]:
        """Parameter range (first, last entry) covered by the table."""
        return float(self._u[0]), float(self._u[-1])

    @property
    def total_length(self) -> float:
        """Arc length of the whole curve, G(u_end)."""
        return float(self._s[-1])

    @property
    def breakpoints(self) -> FloatArray:
        """The table's parameter entries u_j (read-only): given samples or adaptive intervals."""
        return self._u

    @property
    def cumulative_lengths(self) -> FloatArray:
        """The table's lengths s_j = G(u_j) (read-only), aligned with ``breakpoints``."""
        return self._s

    @property
    def tolerance(self) -> float | None:
        """Absolute length tolerance of a curve-backed table; None for a table of given samples."""
        return self._tolerance

    def length_at(self, u: ArrayLike) -> float | FloatArray:
        """Arc length G(u) from the start; u is clamped to ``domain``.

        Given samples: linear interpolation between entries. Curve-backed: the interval's
        cumulative length plus its integrated speed series at u.
        """
        values, scalar = as_parameter(u, "u")
        values = np.clip(values, self._u[0], self._u[-1])
        if self._series is None:
            result = np.interp(values, self._u, self._s)
        else:
            result = _in_blocks(self._length_from_series, values)
        return float(result[0]) if scalar else result

    def nearest_length(self, u: ArrayLike) -> float | FloatArray:
        """The lecture's coarse lookup: s of the entry nearest u, i = int((u − u₀)/Δ + 0.5).

        That formula is used when the entries are evenly spaced; otherwise (e.g. adaptive
        breakpoints) the nearest entry is taken, a tie going to the later one as the formula does.
        u is clamped to ``domain``.
        """
        values, scalar = as_parameter(u, "u")
        values = np.clip(values, self._u[0], self._u[-1])
        last = self._u.size - 1
        if self._uniform_step is not None:
            index = np.floor((values - self._u[0]) / self._uniform_step + 0.5).astype(np.intp)
        else:
            above = np.clip(np.searchsorted(self._u, values, side="right"), 1, last)
            below = above - 1
            later = values - self._u[below] >= self._u[above] - values
            index = np.where(later, above, below)
        result = self._s[np.clip(index, 0, last)]
        return float(result[0]) if scalar else result

    def u_at_length(self, s: ArrayLike) -> float | FloatArray:
        """Inverse G⁻¹(s): the parameter at arc length s; s is clamped to [0, total_length].

        Where G is flat (a stretch of zero speed) the smallest such u is returned. Given samples:
        inverse linear interpolation. Curve-backed: lookup in G at eight equal pieces of every
        table interval, a cubic Hermite guess of u(s) on the piece (from G' at its ends), then
        safeguarded Newton (bisection when a step leaves the bracket) until
        |G(u) − s| ≤ tolerance / 100.
        """
        values, scalar = as_parameter(s, "s")
        values = np.clip(values, 0.0, self._s[-1])
        if self._series is None:
            result = self._invert_linear(values)
        elif values.size <= _SCALAR_QUERIES:
            result = np.array([self._invert_one(v) for v in values.tolist()], dtype=np.float64)
        else:
            result = _in_blocks(self._invert_newton, values)
        return float(result[0]) if scalar else result

    def advance(self, u1: ArrayLike, ds: ArrayLike) -> float | FloatArray:
        """The parameter ds further along the curve than u1: G⁻¹(G(u1) + ds).

        Negative ds goes back; the result is clamped to the ends of the curve. u1 and ds broadcast.
        """
        start, start_scalar = as_parameter(u1, "u1")
        distance, distance_scalar = as_parameter(ds, "ds")
        if start.size != distance.size and 1 not in (start.size, distance.size):
            raise ValueError(
                f"ds: expected a scalar or as many values as u1 ({start.size}), got {distance.size}"
            )
        target = np.asarray(self.length_at(start)) + distance
        result = np.atleast_1d(self.u_at_length(target))
        return float(result[0]) if start_scalar and distance_scalar else result

    def u_at_equal_lengths(self, count: int) -> FloatArray:
        """``count`` parameters at equal arc-length spacing, both ends included (e.g. for ticks)."""
        if not isinstance(count, Integral) or isinstance(count, bool) or count < 2:
            raise ValueError(f"count: expected an integer ≥ 2, got {count!r}")
        return np.asarray(self.u_at_length(np.linspace(0.0, self._s[-1], int(count))))

    def __copy__(self) -> ArcLengthTable:
        return self  # immutable (its arrays read-only): a copy (an undo snapshot) may share it

    def __deepcopy__(self, memo: dict[int, Any]) -> ArcLengthTable:
        return self

    def __repr__(self) -> str:
        source = "given samples" if self._series is None else f"tolerance={self._tolerance:g}"
        return (
            f"ArcLengthTable({self._u.size} entries, domain={self.domain}, "
            f"total_length={self.total_length:.6g}, {source})"
        )

    def _length_from_series(self, u: FloatArray) -> FloatArray:
        index = np.clip(np.searchsorted(self._u, u, side="right") - 1, 0, self._u.size - 2)
        return _length_in(u, _Intervals(self, index))[0]

    def _invert_linear(self, s: FloatArray) -> FloatArray:
        # The first entry with s_j ≥ s: the interval before it rises strictly, so the smallest u.
        above = np.searchsorted(self._s, s, side="left")
        result = np.full(s.shape, self._u[0])
        inside = above > 0
        hi = above[inside]
        lo = hi - 1
        fraction = (s[inside] - self._s[lo]) / (self._s[hi] - self._s[lo])
        result[inside] = self._u[lo] + fraction * (self._u[hi] - self._u[lo])
        return result

    def _invert_newton(self, s: FloatArray) -> FloatArray:
        assert self._tolerance is not None and self._guide is not None
        piece = self._guide.piece_of(s)
        return _newton_inverse(s, _Intervals(self, piece // _GUIDE_PIECES, piece), self._tolerance)

    def _invert_one(self, s: float) -> float:
        """``_invert_newton`` for one query in Python floats: the same operations in the same
        order (so bit-identical), without the per-call overhead of many tiny numpy arrays."""
        assert self._tolerance is not None and self._series is not None
        guide = self._guide
        assert guide is not None
        goal = _NEWTON_SHARE * self._tolerance
        piece = min(max(int(np.searchsorted(guide.s, s, side="left")) - 1, 0), guide.pieces - 1)
        index = piece // _GUIDE_PIECES
        start, end = float(self._u[index]), float(self._u[index + 1])
        s0, s1 = float(self._s[index]), float(self._s[index + 1])
        coefficients = self._series[:, index].tolist()
        width = end - start
        lo, hi = float(guide.u[piece]), float(guide.u[piece + 1])
        g0, g1 = float(guide.s[piece]), float(guide.s[piece + 1])
        v0, v1 = float(guide.slopes[0, piece]), float(guide.slopes[1, piece])
        rise = g1 - g0
        fraction = (s - g0) / rise if rise > 0.0 else 0.0
        share = _hermite_share(min(max(fraction, 0.0), 1.0), rise, v0, v1, hi - lo)
        u = lo + share * (hi - lo)
        for _ in range(_MAX_NEWTON):
            x = min(max(2.0 * (u - start) / width - 1.0, -1.0), 1.0)
            b1 = b2 = d1 = d2 = 0.0
            twice = 2.0 * x
            for k in range(len(coefficients) - 1, 0, -1):
                d1, d2 = 2.0 * b1 + twice * d1 - d2, d1
                b1, b2 = coefficients[k] + twice * b1 - b2, b1
            value = coefficients[0] + x * b1 - b2
            speed = (b1 + x * d1 - d2) * (2.0 / width)
            length = s1 if x >= 1.0 else (s0 if x <= -1.0 else s0 + value)
            error = length - s
            if not abs(error) > goal:
                break
            here = u
            if error < 0.0:
                lo = here
            else:
                hi = here
            a, b = lo, hi
            try:
                step = here - error / speed
            except (ZeroDivisionError, OverflowError):
                step = math.nan
            if not (a < step < b):
                step = 0.5 * (a + b)
            u = step
            if not (b - a) > 4.0 * _EPS * max(1.0, abs(here)):
                break
        return u


class _Guide:
    """G at ``_GUIDE_PIECES`` equal pieces of every interval of a curve-backed table: the pieces'
    ends u and lengths s (made non-decreasing against round-off; a table entry at every
    ``_GUIDE_PIECES``-th), and G' just inside each piece's start and end (``slopes`` rows 0
    and 1). A query's piece brackets its u and gives a first guess within ~1e-6 of the
    interval's length, so Newton mostly needs one step."""

    __slots__ = ("pieces", "s", "slopes", "u")

    def __init__(self, u: FloatArray, s: FloatArray, series: FloatArray) -> None:
        count = u.size - 1
        width = u[1:] - u[:-1]
        ends = u[:-1, np.newaxis] + width[:, np.newaxis] * _GUIDE_SHARES
        length = s[:-1, np.newaxis] + (_GUIDE_VALUES @ series).T
        length[:, 0], length[:, -1] = s[:-1], s[1:]
        slope = (_GUIDE_SLOPES @ series).T * (2.0 / width)[:, np.newaxis]
        self.u = np.append(ends[:, :-1].reshape(-1), u[-1])
        self.s = np.maximum.accumulate(np.append(length[:, :-1].reshape(-1), s[-1]))
        self.slopes = np.stack([slope[:, :-1].reshape(-1), slope[:, 1:].reshape(-1)])
        self.pieces = count * _GUIDE_PIECES
        for array in (self.u, self.s, self.slopes):
            array.flags.writeable = False

    @classmethod
    def joined(cls, guides: Sequence[_Guide]) -> _Guide:
        """Several tables' guides end to end (queries of many tables inverted together). The
        slopes get a column of padding a table, so that a piece has one index into u, s and
        slopes alike (``piece_of`` is for one table's guide: the seams count as pieces here)."""
        out = cls.__new__(cls)
        out.u = np.concatenate([g.u for g in guides])
        out.s = np.concatenate([g.s for g in guides])
        out.slopes = np.concatenate(
            [np.append(g.slopes, np.zeros((2, 1)), axis=1) for g in guides], axis=1
        )
        out.pieces = out.u.size - 1
        return out

    def piece_of(self, s: FloatArray) -> IndexArray:
        """The piece each length s (clamped to the table's) falls in: the one ending at the first
        piece end with G ≥ s."""
        return np.clip(np.searchsorted(self.s, s, side="left") - 1, 0, self.pieces - 1)


class _Intervals:
    """What a query needs of its table interval, gathered once for many queries: the interval's
    start, end, width, end lengths and G's series (one column per query); and of its guide
    piece (``_Guide``): its ends lo, hi, their lengths g0, g1 and G' there, v0, v1."""

    __slots__ = (
        "end",
        "g0",
        "g1",
        "hi",
        "lo",
        "s0",
        "s1",
        "series",
        "size",
        "start",
        "v0",
        "v1",
        "width",
    )

    def __init__(
        self, table: ArcLengthTable | None, index: IndexArray, piece: IndexArray | None = None
    ) -> None:
        """Table intervals ``index``, and guide pieces ``piece`` if given (None: no guide)."""
        if table is None:
            return
        assert table._series is not None
        self._gather(table._u, table._s, table._series, table._guide, index, index, piece)

    def _gather(
        self,
        u: FloatArray,
        s: FloatArray,
        series: FloatArray,
        guide: _Guide | None,
        entry: IndexArray,
        column: IndexArray,
        piece: IndexArray | None,
    ) -> None:
        """The intervals starting at entries ``entry`` of u and s, series columns ``column``,
        and the guide's pieces ``piece`` (if given)."""
        self.start = u[entry]
        self.end = u[entry + 1]
        self.width = self.end - self.start
        self.s0 = s[entry]
        self.s1 = s[entry + 1]
        self.series = series[:, column]
        self.size = entry.size
        if guide is None or piece is None:
            return
        self.lo, self.hi = guide.u[piece], guide.u[piece + 1]
        self.g0, self.g1 = guide.s[piece], guide.s[piece + 1]
        self.v0, self.v1 = guide.slopes[0, piece], guide.slopes[1, piece]

    def subset(self, keep: IndexArray) -> _Intervals:
        """The intervals of the queries ``keep`` (indices into these)."""
        out = _Intervals(None, keep)
        out.start, out.end, out.width = self.start[keep], self.end[keep], self.width[keep]
        out.s0, out.s1 = self.s0[keep], self.s1[keep]
        out.series = self.series[:, keep]
        out.lo, out.hi = self.lo[keep], self.hi[keep]
        out.g0, out.g1 = self.g0[keep], self.g1[keep]
        out.v0, out.v1 = self.v0[keep], self.v1[keep]
        out.size = keep.size
        return out


def _as_samples(values: ArrayLike, name: str) -> FloatArray:
    array = np.array(values, dtype=np.float64)
    if array.ndim != 1 or array.size < 2:
        raise ValueError(
            f"{name}: expected a 1-D sequence of at least 2 numbers, got {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        bad = int(np.argmax(~np.isfinite(array)))
        raise ValueError(f"{name}[{bad}]: expected a finite number, got {array[bad]!r}")
    return array


def _uniform_step(steps: FloatArray) -> float | None:
    """The step of evenly spaced entries (all within 1e-9 of the first, relatively), or None."""
    first = steps[0]
    return float(first) if bool(np.all(np.abs(steps - first) <= 1e-9 * abs(first))) else None


def _as_tolerance(tolerance: float) -> float:
    try:
        value = float(tolerance)
    except (TypeError, ValueError):
        raise ValueError(f"tolerance: expected a positive number, got {tolerance!r}") from None
    if not (np.isfinite(value) and value > 0.0):
        raise ValueError(f"tolerance: expected a positive finite number, got {tolerance!r}")
    return value


def _as_domain(curve: Curve) -> tuple[float, float]:
    if not (hasattr(curve, "domain") and callable(getattr(curve, "evaluate", None))):
        raise ValueError(f"curve: expected a Curve (domain, evaluate(u, n)), got {type(curve)!r}")
    try:
        u0, u1 = (float(x) for x in curve.domain)
    except (TypeError, ValueError):
        raise ValueError(f"curve.domain: expected (u0, u1), got {curve.domain!r}") from None
    if not (np.isfinite(u0) and np.isfinite(u1) and u0 < u1):
        raise ValueError(f"curve.domain: expected finite u0 < u1, got {(u0, u1)}")
    return u0, u1


def _speed(curve: Curve, u: FloatArray) -> FloatArray:
    """|P'(u)| for a 1-D array u, evaluated in blocks."""
    out = np.empty(u.size)
    for i in range(0, u.size, _BLOCK):
        part = u[i : i + _BLOCK]
        derivative = np.asarray(curve.evaluate(part, 1), dtype=np.float64).reshape(part.size, -1)
        out[i : i + _BLOCK] = np.sqrt(np.einsum("ij,ij->i", derivative, derivative))
    if not np.all(np.isfinite(out)):
        bad = float(u[np.argmax(~np.isfinite(out))])
        raise ValueError(f"curve: evaluate(u, 1) is not finite at u = {bad!r}")
    return out


def _adaptive_intervals(
    curve: Curve, edges: FloatArray, speed_tolerance: float
) -> tuple[FloatArray, FloatArray]:
    """(starts, series) of the accepted intervals, sorted; one vectorised pass per level.

    ``series[k, j]`` is Chebyshev coefficient k of G − G(start_j) on interval j, in x ∈ [-1, 1].
    An interval is accepted when its speed interpolant is within ``speed_tolerance`` at the
    extrema of T_ORDER (between the nodes, where the interpolation error peaks, and at the ends).
    """
    starts, ends = edges[:-1], edges[1:]
    done_starts: list[FloatArray] = []
    done_speeds: list[FloatArray] = []  # the speed's Chebyshev coefficients, a row per interval
    done_halves: list[FloatArray] = []
    floor = 0.0
    for level in range(_MAX_LEVELS + 1):
        half = 0.5 * (ends - starts)
        middles = starts + half
        # The nodes and the check points of every interval, evaluated in one call.
        at = np.multiply(half[:, None], _SAMPLES)
        at += middles[:, None]
        checks = at[:, _ORDER:]
        # Stay inside the interval at its ends: a C0 joint's derivative belongs to the neighbour.
        checks[:, 0] = np.nextafter(starts, ends)
        checks[:, -1] = np.nextafter(ends, starts)
        speeds = _speed(curve, at.reshape(-1)).reshape(at.shape)
        coefficients = np.ascontiguousarray(speeds[:, :_ORDER]) @ _TO_COEFFICIENTS.T
        actual = speeds[:, _ORDER:]
        error = np.max(np.abs(actual - coefficients @ _AT_CHECKS), axis=1)
        if level == 0:
            # Near a cusp the derivative is a sum of terms much larger than itself: the round-off
            # of the speed scales with the curve's top speed, not the local one.
            floor = _NOISE * float(np.max(actual, initial=0.0))
        accept = error <= speed_tolerance  # the allowance below is never smaller
        if not accept.all():
            # A float u carries an error of ~eps·|u|, which moves the speed by eps·|u|·|speed'|.
            with np.errstate(divide="ignore", invalid="ignore"):  # checks ulps apart coincide
                slope = np.max(np.abs(np.diff(actual, axis=1)) / np.diff(checks, axis=1), axis=1)
            slope[~np.isfinite(slope)] = np.inf
            resolution = 4.0 * _EPS * np.maximum(np.abs(starts), np.abs(ends)) * slope
            accept = error <= np.maximum(speed_tolerance, floor + resolution)
        accept |= (middles <= starts) | (middles >= ends)
        if level == _MAX_LEVELS:
            accept[:] = True
        done_starts.append(starts[accept])
        done_speeds.append(coefficients[accept])
        done_halves.append(half[accept])
        split = ~accept
        if not split.any():
            break
        starts, middles, ends = starts[split], middles[split], ends[split]
        starts, ends = np.concatenate([starts, middles]), np.concatenate([middles, ends])
    all_starts = np.concatenate(done_starts)
    order = np.argsort(all_starts, kind="stable")
    speeds = np.concatenate(done_speeds)[order]
    return all_starts[order], _integrated(speeds.T) * np.concatenate(done_halves)[order]


def u_at_lengths(
    tables: Sequence[ArcLengthTable], lengths: Sequence[ArrayLike]
) -> list[FloatArray]:
    """``table.u_at_length(s)`` of each table and 1-D array of lengths, bit for bit: the Newton
    inversions of all curve-backed tables of one tolerance done together, in one pass (a scene's
    many short paths would each pay numpy's set-up for every step of a few hundred queries)."""
    if len(tables) != len(lengths):
        raise ValueError(
            f"lengths: expected {len(tables)} arrays (one a table), got {len(lengths)}"
        )
    out: list[FloatArray | None] = [None] * len(tables)
    groups: dict[float, list[tuple[int, ArcLengthTable, FloatArray]]] = {}
    for i, (table, s) in enumerate(zip(tables, lengths, strict=True)):
        values, scalar = as_parameter(s, f"lengths[{i}]")
        if scalar:
            raise ValueError(f"lengths[{i}]: expected a 1-D array of lengths, got a scalar")
        values = np.clip(values, 0.0, table._s[-1])
        if table._series is None or table._tolerance is None or values.size <= _SCALAR_QUERIES:
            out[i] = np.asarray(table.u_at_length(values), dtype=np.float64)
        else:
            groups.setdefault(table._tolerance, []).append((i, table, values))
    for tolerance, group in groups.items():
        every = _Intervals(None, np.empty(0, dtype=np.intp))
        entries, columns, guided = [], [], []
        entry_base = column_base = piece_base = 0
        guides: list[_Guide] = []
        for _, table, values in group:
            assert table._guide is not None
            guides.append(table._guide)
            piece = table._guide.piece_of(values)
            local = piece // _GUIDE_PIECES
            entries.append(local + entry_base)
            columns.append(local + column_base)
            guided.append(piece + piece_base)
            entry_base += table._u.size
            column_base += table._u.size - 1
            piece_base += table._guide.u.size
        guide = _Guide.joined(guides)
        every._gather(
            np.concatenate([table._u for _, table, _ in group]),
            np.concatenate([table._s for _, table, _ in group]),
            np.concatenate([table._series for _, table, _ in group], axis=1),
            guide,
            np.concatenate(entries),
            np.concatenate(columns),
            np.concatenate(guided),
        )
        s = np.concatenate([values for _, _, values in group])
        u = np.empty_like(s)
        for start in range(0, s.size, _BLOCK):
            block = slice(start, start + _BLOCK)
            part = every if s.size <= _BLOCK else every.subset(np.arange(s.size)[block])
            u[block] = _newton_inverse(s[block], part, tolerance)
        parts = np.split(u, np.cumsum([values.size for _, _, values in group])[:-1])
        for (i, _, _), part_u in zip(group, parts, strict=True):
            out[i] = part_u
    return [u for u in out if u is not None]


def _newton_inverse(s: FloatArray, every: _Intervals, tolerance: float) -> FloatArray:
    """u with G(u) = s (within ``_NEWTON_SHARE`` × tolerance) in the intervals ``every`` (one
    per query): Hermite guess, then safeguarded Newton (``ArcLengthTable.u_at_length``)."""
    goal = _NEWTON_SHARE * tolerance
    lo = every.lo.copy()
    hi = every.hi.copy()
    rise = every.g1 - every.g0
    with np.errstate(divide="ignore", invalid="ignore"):
        fraction = np.where(rise > 0.0, (s - every.g0) / rise, 0.0)
    share = _hermite_share(np.clip(fraction, 0.0, 1.0), rise, every.v0, every.v1, hi - lo)
    u = lo + share * (hi - lo)
    at = every
    active = np.arange(s.size)
    for _ in range(_MAX_NEWTON):
        if 4 * active.size >= 3 * s.size:  # most still open: all of them, no gathering
            length, speed = _length_in(u, every)
            length, speed = length[active], speed[active]
        else:
            if at.size != active.size:
                at = every.subset(active)
            length, speed = _length_in(u[active], at)
        error = length - s[active]
        keep = np.abs(error) > goal
        active, error, speed = active[keep], error[keep], speed[keep]
        if active.size == 0:
            break
        here = u[active]
        low = error < 0.0
        lo[active[low]] = here[low]
        hi[active[~low]] = here[~low]
        a, b = lo[active], hi[active]
        with np.errstate(divide="ignore", invalid="ignore"):
            step = here - error / speed
        bisect = ~((step > a) & (step < b))  # also catches speed ≤ 0 (inf / nan)
        step[bisect] = 0.5 * (a[bisect] + b[bisect])
        u[active] = step
        # A bracket at float resolution cannot get better: stop there.
        moving = (b - a) > 4.0 * _EPS * np.maximum(1.0, np.abs(here))
        active = active[moving]
        if active.size == 0:
            break
    return u


def _hermite_share(t: Any, rise: Any, v0: Any, v1: Any, width: Any) -> Any:
    """The first guess of G⁻¹ as a share of its piece, at a share t of the piece's rise in length:
    the monotone cubic Hermite through (0, 0) and (1, 1) whose end slopes are
    rise / (width · G') there, capped at 3 (G' ≤ 0, a stop in round-off, too) so it never
    leaves [0, 1]
    (Fritsch–Carlson). Floats or arrays alike, the same operations in the same order."""
    if isinstance(t, float):
        a0 = rise / (v0 * width) if v0 * width > 0.0 else 3.0
        a1 = rise / (v1 * width) if v1 * width > 0.0 else 3.0
        a0 = a0 if a0 <= 3.0 else 3.0
        a1 = a1 if a1 <= 3.0 else 3.0
    else:
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            a0 = np.where(v0 * width > 0.0, rise / (v0 * width), 3.0)
            a1 = np.where(v1 * width > 0.0, rise / (v1 * width), 3.0)
        a0 = np.where(a0 <= 3.0, a0, 3.0)
        a1 = np.where(a1 <= 3.0, a1, 3.0)
    rest = 1.0 - t
    square = t * t
    share = square * (3.0 - 2.0 * t) + a0 * t * (rest * rest) - a1 * square * rest
    if isinstance(share, float):
        return min(max(share, 0.0), 1.0)
    return np.clip(share, 0.0, 1.0)


def _length_in(u: FloatArray, at: _Intervals) -> tuple[FloatArray, FloatArray]:
    """(G(u), G'(u)) for u inside the intervals ``at`` (one per u) of a curve-backed table."""
    x = np.clip(2.0 * (u - at.start) / at.width - 1.0, -1.0, 1.0)
    value, slope = _clenshaw(at.series, x)
    # The entries themselves exactly, so that G(u0) = 0 and G(u_end) = total_length.
    length = np.where(x <= -1.0, at.s0, at.s0 + value)
    length = np.where(x >= 1.0, at.s1, length)
    return length, slope * (2.0 / at.width)


def _integrated(series: FloatArray) -> FloatArray:
    """The Chebyshev series (one column per interval) of the integral from x = -1 of the given
    ones: numpy's ``chebint(series, lbnd=-1)`` term for term (the same roundings), without its
    per-term Python loop."""
    count, columns = series.shape
    out = np.zeros((count + 1, columns))
    out[1] = series[0]
    if count > 1:
        out[2] = series[1] / 4
    if count > 2:
        j = np.arange(2, count, dtype=np.float64)[:, np.newaxis]
        out[3:] = series[2:] / (2 * (j + 1))
        out[1 : count - 1] -= series[2:] / (2 * (j - 1))
    out[0] += 0 - np.polynomial.chebyshev.chebval(-1.0, out)
    return out


def _clenshaw(series: FloatArray, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Σ_k series[k, i]·T_k(x[i]) and its derivative in x, by Clenshaw's recurrence (one column
    of coefficients per x). The value's and the derivative's recurrences run side by side as
    the rows of (2, N) buffers, five array operations a term, each rounding as in
    b ← (twice·b1 + series[k]) − b2 and d ← (twice·d1 + 2·b1) − d2."""
    size = x.size
    now, before, spare = np.zeros((2, size)), np.zeros((2, size)), np.empty((2, size))
    double = np.empty(size)
    twice = 2.0 * x
    for k in range(series.shape[0] - 1, 0, -1):
        np.multiply(twice, now, out=spare)
        spare[0] += series[k]
        np.multiply(now[0], 2.0, out=double)
        spare[1] += double
        spare -= before
        now, before, spare = spare, now, before
    b1, d1 = now
    b2, d2 = before
    value = series[0] + x * b1 - b2
    slope = b1 + x * d1 - d2
    return value, slope


def _cumulative_sum(lengths: FloatArray) -> FloatArray:
    """[0, l0, l0 + l1, ...] with ~one rounding of error instead of one per term.

    Each length is split into a high part on a coarse binary grid, whose running sum is exact in
    float64, and a tiny low part, whose running sum's round-off is negligible.
    """
    total = float(np.sum(lengths))
    if total <= 0.0:
        return np.zeros(lengths.size + 1)
    quantum = 2.0 ** (np.ceil(np.log2(total)) - 40)
    high = np.round(lengths / quantum) * quantum
    low = lengths - high
    result = np.zeros(lengths.size + 1)
    result[1:] = np.cumsum(high) + np.cumsum(low)
    return result


def _in_blocks(func: Callable[[FloatArray], FloatArray], values: FloatArray) -> FloatArray:
    """func applied to a 1-D array in blocks of ``_BLOCK``, results concatenated."""
    if values.size <= _BLOCK:
        return func(values)
    return np.concatenate([func(values[i : i + _BLOCK]) for i in range(0, values.size, _BLOCK)])
