"""Key-frame shape interpolation: outlines at key frames and the in-betweens between them.

A ``Shape`` is an outline: 2-D or 3-D points, open (a stroke) or closed (a loop). ``ShapeKeys``
holds shapes at key frames, the point correspondences between consecutive keys and the
interpolation, and evaluates in-betweens vectorised over frames: ``at(frames)`` is an array
(frames, points, dim) with one point count for every frame (``point_count``).

Correspondences. For each consecutive pair of keys (k, k+1), anchors are pairs (i, j): point i of
key k goes to point j of key k+1. Between consecutive anchors both outlines are resampled by arc
length to a common count (equal spacing along each outline), so the map between the outlines is
linear in arc length between anchors and every in-between has ``point_count`` points. An open
shape's ends always correspond (the first point to the first, the last to the last). A closed pair
with no anchors gets the one cyclic shift that minimises the total travel Σ|a_i − b_(i+s)| of its
resampled points (every shift is tried). ``point_count`` is the largest key's point count (or the
``count`` given), raised where a pair has more anchor segments than that.

Key parameter. The morph is timed by a key parameter u: u = k + t (0 ≤ t ≤ 1) is the fraction t
of the way from key k to key k+1, so u = 0 is the first key and u = K − 1 the last; u outside
[0, K − 1] holds the end key. ``parameter(frames)`` is the default timing, linear between the key
frames; a scene's ``OBJECT.morph`` track replaces it (``at_parameter``).

Interpolation:

* ``linear``: each point moves on a straight line between its places on keys k and k+1.
* ``spline``: each point moves on a uniform Catmull-Rom through its places at keys k−1, k, k+1,
  k+2 (its place on a neighbouring key is found through that pair's arc-length map; ends use the
  reflected phantom of ``core.splines.catmull_rom``).
* ``intrinsic`` (Sederberg, Gao, Wang & Mu 1993, "2-D shape blending: an intrinsic solution to the
  vertex path problem"): edge lengths and turning angles are interpolated linearly; a closed shape
  then has its edge lengths adjusted by the least weighted change that closes it (weights
  ``max(|ΔL_i|, 1e-4 · scale)``, the paper's); the shape is rebuilt, turned so its mean edge
  direction is interpolated (the short way round) and moved so the centroid of its anchor points
  (all points when the pair has no anchors) moves on a straight line. A square turning by 90°
  keeps its size. An edge of (nearly) no length has no direction: it takes its neighbour's. A
  U-turn (an outline doubling back on itself, turning by ±π) is ambiguous: which way it turns
  follows the rounding of its points. Intrinsic interpolation is planar: 3-D shapes are refused
  (use linear or spline).

At a key frame the in-between is the key's outline resampled for the pair that starts there (the
last pair at the last key): the outline is continuous through a key, while which resampled point
is which may change there when the two pairs' anchors differ.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Self

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import ArrayLike, NDArray

from core import validate
from core.curve import FloatArray, as_parameter, as_points

__all__ = ["INTERPOLATIONS", "MAX_SHAPE_POINTS", "Shape", "ShapeKeys"]

INTERPOLATIONS = ("linear", "spline", "intrinsic")
"""How an in-between is made; see the module docstring."""

MAX_SHAPE_POINTS = 100_000
"""The most points a key shape (or the common count) may have."""

IndexArray = NDArray[np.intp]
_LENGTH_TOLERANCE = 1e-4  # Sederberg's closure weights: a floor of this × the largest length
_DEGENERATE = 1e-12  # an edge this much of the outline's length or less has no direction
_BLOCK = 1 << 14  # samples per block of the intrinsic evaluation
_TRAVEL_BLOCK = 1 << 20  # point-shift pairs per block of the minimal-travel search


class Shape:
    """An outline: (count, 2) or (count, 3) points, open or closed, with a positive length."""

    __slots__ = ("_closed", "_cumulative", "_points")

    def __init__(self, points: ArrayLike, closed: bool = False) -> None:
        if not isinstance(closed, bool | np.bool_):
            raise ValueError(f"closed: expected true or false, got {closed!r}")
        closed = bool(closed)
        rows = validate.finite_array(points, "points", None, "rows of 2 or 3 finite numbers")
        array = as_points(rows, "points", min_count=3 if closed else 2)
        if array.shape[0] > MAX_SHAPE_POINTS:
            raise ValueError(
                f"points: expected at most {MAX_SHAPE_POINTS} points, got {array.shape[0]}"
            )
        ring = np.vstack([array, array[:1]]) if closed else array
        cumulative = np.concatenate(
            [[0.0], np.cumsum(np.linalg.norm(np.diff(ring, axis=0), axis=1))]
        )
        if not cumulative[-1] > 0.0:
            raise ValueError(
                "points: a shape needs a positive length (every point is at one place)"
            )
        array.setflags(write=False)
        cumulative.setflags(write=False)
        self._points: FloatArray = array
        self._closed = closed
        self._cumulative: FloatArray = cumulative

    @property
    def points(self) -> FloatArray:
        """The points, (count, dim), read-only."""
        return self._points

    @property
    def closed(self) -> bool:
        """Whether the last point joins the first."""
        return self._closed

    @property
    def count(self) -> int:
        """The number of points."""
        return int(self._points.shape[0])

    @property
    def dim(self) -> int:
        """2 or 3."""
        return int(self._points.shape[1])

    @property
    def length(self) -> float:
        """The outline's length (a closed shape's includes the closing edge)."""
        return float(self._cumulative[-1])

    @property
    def vertex_lengths(self) -> FloatArray:
        """The arc length at each point, (count,): 0 at the first."""
        return self._cumulative[:-1] if self._closed else self._cumulative

    def at_length(self, s: ArrayLike) -> FloatArray:
        """The points at arc lengths s (wrapped round a closed shape, clamped on an open one)."""
        lengths = np.asarray(s, dtype=np.float64)
        total = self._cumulative[-1]
        lengths = np.mod(lengths, total) if self._closed else np.clip(lengths, 0.0, total)
        ring = np.vstack([self._points, self._points[:1]]) if self._closed else self._points
        edge = np.clip(
            np.searchsorted(self._cumulative, lengths, side="right") - 1, 0, len(ring) - 2
        )
        start = self._cumulative[edge]
        span = self._cumulative[edge + 1] - start
        fraction = np.divide(lengths - start, span, out=np.zeros_like(lengths), where=span > 0)
        return ring[edge] + fraction[..., np.newaxis] * (ring[edge + 1] - ring[edge])

    @classmethod
    def circle(cls, count: int = 12, radius: float = 1.0) -> Self:
        """A closed regular polygon of count points on a circle of radius about the origin in
        the x-y plane, counter-clockwise from (radius, 0): a new shape object's first key."""
        if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 3:
            raise ValueError(f"count: expected a whole number of points ≥ 3, got {count!r}")
        r = validate.finite(radius, "radius")
        if not r > 0.0:
            raise ValueError(f"radius: expected a radius above 0, got {radius!r}")
        angles = np.arange(int(count)) * (2.0 * math.pi / int(count))
        return cls(r * np.column_stack([np.cos(angles), np.sin(angles)]), closed=True)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Shape):
            return NotImplemented
        return self._closed == other._closed and np.array_equal(self._points, other._points)

    __hash__ = None  # type: ignore[assignment]

    def __copy__(self) -> Self:
        return self  # immutable: a copy (an undo snapshot) may share it

    def __deepcopy__(self, memo: dict[int, Any]) -> Self:
        return self

    def __repr__(self) -> str:
        kind = "closed" if self._closed else "open"
        return f"Shape({self.count} points, {self.dim}-D, {kind})"


class _Pair:
    """One consecutive key pair resampled: the points on both keys and the arc-length map."""

    def __init__(
        self, first: Shape, second: Shape, breaks: tuple[FloatArray, FloatArray], count: int
    ) -> None:
        self.first, self.second = first, second
        self.breaks = breaks  # arc lengths of the map's breakpoints on each key (increasing)
        self.lengths, self.mapped, self.starts = _sample_lengths(first, second, breaks, count)
        self.a = first.at_length(self.lengths)
        self.b = second.at_length(self.mapped)
        self.anchors: IndexArray = np.zeros(0, dtype=np.intp)

    def map_forward(self, lengths: FloatArray) -> FloatArray:
        """Arc lengths on the first key → arc lengths on the second (piecewise linear)."""
        return _piecewise(lengths, self.breaks[0], self.breaks[1], self.first, self.second)

    def map_back(self, lengths: FloatArray) -> FloatArray:
        """Arc lengths on the second key → arc lengths on the first."""
        return _piecewise(lengths, self.breaks[1], self.breaks[0], self.second, self.first)


def _piecewise(
    lengths: FloatArray, source: FloatArray, target: FloatArray, start: Shape, end: Shape
) -> FloatArray:
    """The piecewise-linear map through (source, target) breakpoints; cyclic for closed shapes."""
    if not start.closed:
        return np.interp(lengths, source, target)
    wrapped = source[0] + np.mod(lengths - source[0], start.length)
    xs = np.append(source, source[0] + start.length)
    ys = np.append(target, target[0] + end.length)
    return np.mod(np.interp(wrapped, xs, ys), end.length)


def _allocate(weights: FloatArray, total: int) -> IndexArray:
    """total samples over segments, at least one each, in proportion to weights (largest
    remainder)."""
    spare = total - len(weights)
    share = weights / weights.sum() * spare if weights.sum() > 0 else np.full(len(weights), 0.0)
    whole = np.floor(share).astype(np.intp)
    left = spare - int(whole.sum())
    if left > 0:
        whole[np.argsort(-(share - whole), kind="stable")[:left]] += 1
    return whole + 1


def _sample_lengths(
    first: Shape, second: Shape, breaks: tuple[FloatArray, FloatArray], count: int
) -> tuple[FloatArray, FloatArray, IndexArray]:
    """count arc lengths on each key, every breakpoint and equally spaced between them, and the
    sample that starts each segment between breakpoints. Each key's places come from its own
    segment (not through the map: two anchors on one spot make a segment of no length)."""
    source, target = breaks
    if first.closed:
        span_a = np.diff(np.append(source, source[0] + first.length))
        span_b = np.diff(np.append(target, target[0] + second.length))
        weights = span_a / first.length + span_b / second.length
        per = _allocate(weights, count)
    else:
        span_a, span_b = np.diff(source), np.diff(target)
        weights = span_a / first.length + span_b / second.length
        per = _allocate(weights, count - 1)
    segment = np.repeat(np.arange(len(per)), per)
    step = np.arange(count - (0 if first.closed else 1)) - np.repeat(np.cumsum(per) - per, per)
    fraction = step / np.repeat(per, per)
    lengths = source[segment] + fraction * span_a[segment]
    mapped = target[segment] + fraction * span_b[segment]
    if not first.closed:
        lengths = np.append(lengths, source[-1])
        mapped = np.append(mapped, target[-1])
    return lengths, mapped, np.cumsum(per) - per


def _cyclic_descents(values: IndexArray) -> int:
    return int(np.sum(np.roll(values, -1) < values)) if len(values) > 1 else 0


def _minimal_shift(a: FloatArray, b: FloatArray) -> int:
    """The cyclic shift s minimising Σ_i |a_i − b_((i+s) mod n)| (every shift tried, in blocks
    of a sliding window over b twice round, so no shifted copy is made)."""
    n = len(a)
    block = max(1, _TRAVEL_BLOCK // n)
    best, best_travel = 0, math.inf
    windows = [
        sliding_window_view(np.concatenate([b[:, axis], b[:, axis]]), n)[:n]
        for axis in range(b.shape[1])
    ]
    for start in range(0, n, block):
        stop = min(n, start + block)
        squared = np.zeros((stop - start, n))
        for axis, window in enumerate(windows):
            gap = window[start:stop] - a[:, axis]
            squared += gap * gap
        travel = np.sqrt(squared, out=squared).sum(axis=1)
        i = int(np.argmin(travel))
        if travel[i] < best_travel:
            best, best_travel = start + i, float(travel[i])
    return best


def _anchor_pairs(given: Any, label: str, first: Shape, second: Shape) -> IndexArray:
    """The anchors of one pair as a (m, 2) index array in the first key's order, checked."""
    if isinstance(given, str | bytes) or not isinstance(given, Sequence | np.ndarray):
        raise ValueError(f"{label}: expected a list of [i, j] anchor pairs, got {given!r}")
    rows = []
    for n, pair in enumerate(given):
        at = f"{label}[{n}]"
        if isinstance(pair, str | bytes) or not isinstance(pair, Sequence | np.ndarray):
            raise ValueError(f"{at}: expected an anchor pair [i, j], got {pair!r}")
        if len(pair) != 2:
            raise ValueError(f"{at}: expected an anchor pair [i, j], got {len(pair)} entries")
        i = validate.index(pair[0], first.count, f"{at}[0]")
        j = validate.index(pair[1], second.count, f"{at}[1]")
        rows.append((i, j))
    anchors = np.array(rows, dtype=np.intp).reshape(-1, 2)
    order = np.argsort(anchors[:, 0], kind="stable")
    anchors = anchors[order]
    for column, key in ((0, "first"), (1, "second")):
        values = np.sort(anchors[:, column])
        repeated = np.flatnonzero(values[1:] == values[:-1])
        if repeated.size:
            raise ValueError(
                f"{label}: point {int(values[repeated[0]])} of the {key} key is anchored twice"
            )
    partners = anchors[:, 1]
    if first.closed:
        if len(anchors) > 2 and _cyclic_descents(partners) != 1:
            raise ValueError(
                f"{label}: the anchors cross (partners {partners.tolist()} of points "
                f"{anchors[:, 0].tolist()} are not in the same order round the second key)"
            )
    else:
        if np.any(np.diff(partners) <= 0):
            raise ValueError(
                f"{label}: the anchors cross (partners {partners.tolist()} of points "
                f"{anchors[:, 0].tolist()} are not increasing along the second key)"
            )
        for i, j in anchors:
            if (i == 0) != (j == 0) or (i == first.count - 1) != (j == second.count - 1):
                raise ValueError(
                    f"{label}: anchor [{i}, {j}] pairs an end with a middle point; the ends of "
                    "open shapes always correspond (first to first, last to last)"
                )
    return anchors


def _breakpoints(anchors: IndexArray, first: Shape) -> int:
    """The points a pair needs: one per anchor of a closed pair, the ends and inner anchors of an
    open one."""
    if first.closed:
        return len(anchors)
    return 2 + int(np.sum((anchors[:, 0] > 0) & (anchors[:, 0] < first.count - 1)))


def _breaks(first: Shape, second: Shape, anchors: IndexArray) -> tuple[FloatArray, FloatArray]:
    """The map's breakpoints (arc lengths on both keys) from the anchors (and the ends)."""
    la, lb = first.vertex_lengths, second.vertex_lengths
    if first.closed:
        source, target = la[anchors[:, 0]], lb[anchors[:, 1]]
        return source, target[0] + np.mod(target - target[0], second.length)
    inner = anchors[(anchors[:, 0] > 0) & (anchors[:, 0] < first.count - 1)]
    source = np.concatenate([[0.0], la[inner[:, 0]], [first.length]])
    target = np.concatenate([[0.0], lb[inner[:, 1]], [second.length]])
    return source, target


def _catmull_rom_weights(t: FloatArray) -> FloatArray:
    """The uniform Catmull-Rom weights of P[k-1], P[k], P[k+1], P[k+2] at t, (frames, 4)."""
    t2, t3 = t * t, t * t * t
    return 0.5 * np.stack(
        [-t + 2 * t2 - t3, 2 - 5 * t2 + 3 * t3, t + 4 * t2 - 3 * t3, -t2 + t3], axis=1
    )


class ShapeKeys:
    """Shapes at key frames, the anchors between consecutive keys and the interpolation.

    frames: strictly increasing, one per shape; shapes: ``Shape`` objects, all of one dimension
    and all open or all closed; correspondences: one list of [i, j] anchor pairs per consecutive
    key pair (None: no anchors anywhere); interpolation: one of ``INTERPOLATIONS``; count: the
    common point count wanted (None: the largest key's).
    """

    __slots__ = (
        "_correspondences",
        "_count",
        "_frames",
        "_interpolation",
        "_intrinsic",
        "_neighbours",
        "_pairs",
        "_requested",
        "_shapes",
    )

    def __init__(
        self,
        frames: ArrayLike,
        shapes: Sequence[Shape],
        correspondences: Sequence[Sequence[Sequence[int]]] | None = None,
        interpolation: str = "linear",
        count: int | None = None,
    ) -> None:
        if isinstance(shapes, Shape) or not isinstance(shapes, Sequence):
            raise ValueError(f"shapes: expected a list of Shape, got {shapes!r}")
        shapes = list(shapes)
        if not shapes:
            raise ValueError("shapes: expected at least one key shape")
        for n, shape in enumerate(shapes):
            if not isinstance(shape, Shape):
                raise ValueError(f"shapes[{n}]: expected a Shape, got {shape!r}")
            if shape.dim != shapes[0].dim:
                raise ValueError(
                    f"shapes[{n}]: expected {shapes[0].dim}-D points like shapes[0], "
                    f"got {shape.dim}-D"
                )
            if shape.closed != shapes[0].closed:
                state = ("open", "closed")
                raise ValueError(
                    f"shapes[{n}]: is {state[shape.closed]} but shapes[0] is "
                    f"{state[shapes[0].closed]}; the keys must be all open or all closed"
                )
        key_frames = validate.numbers_per_key(frames, "frames", len(shapes), scalar_ok=False)
        validate.bounded(key_frames, "frames", validate.MAX_FRAME, "the frames")
        later = np.flatnonzero(np.diff(key_frames) <= 0)
        if later.size:
            k = int(later[0]) + 1
            raise ValueError(
                f"frames[{k}]: expected frames in increasing order, got {key_frames[k]:g} "
                f"after {key_frames[k - 1]:g}"
            )
        self._interpolation = validate.choice(interpolation, INTERPOLATIONS, "interpolation")
        if self._interpolation == "intrinsic" and shapes[0].dim != 2:
            raise ValueError(
                "interpolation: intrinsic interpolation needs 2-D shapes (turning angles are "
                "planar), these are 3-D; use linear or spline"
            )
        pairs = len(shapes) - 1
        if correspondences is None:
            correspondences = [[] for _ in range(pairs)]
        if isinstance(correspondences, str | bytes) or not isinstance(
            correspondences, Sequence | np.ndarray
        ):
            raise ValueError(
                f"correspondences: expected one list of anchor pairs per key pair, "
                f"got {correspondences!r}"
            )
        if len(correspondences) != pairs:
            raise ValueError(
                f"correspondences: expected {pairs} lists of anchor pairs (one per consecutive "
                f"key pair), got {len(correspondences)}"
            )
        anchors = [
            _anchor_pairs(correspondences[k], f"correspondences[{k}]", shapes[k], shapes[k + 1])
            for k in range(pairs)
        ]
        largest = max(shape.count for shape in shapes)
        needed = max([_breakpoints(a, shapes[k]) for k, a in enumerate(anchors)], default=2)
        if count is None:
            common = max(largest, needed)
        else:
            common = validate.index(count, MAX_SHAPE_POINTS + 1, "count")
            if common < needed or common < (3 if shapes[0].closed else 2):
                raise ValueError(
                    f"count: expected at least {max(needed, 3 if shapes[0].closed else 2)} "
                    f"points (the anchors need them), got {common}"
                )
        key_frames.setflags(write=False)
        self._frames: FloatArray = key_frames
        self._shapes = tuple(shapes)
        self._correspondences = tuple(tuple((int(i), int(j)) for i, j in a) for a in anchors)
        self._count = common
        self._requested = None if count is None else common
        self._pairs = [
            self._pair(shapes[k], shapes[k + 1], anchors[k], common) for k in range(pairs)
        ]
        self._neighbours = self._spline_neighbours() if self._interpolation == "spline" else []
        intrinsic = self._interpolation == "intrinsic"
        self._intrinsic = [_Intrinsic(pair) for pair in self._pairs] if intrinsic else []

    @staticmethod
    def _pair(first: Shape, second: Shape, anchors: IndexArray, count: int) -> _Pair:
        if first.closed and not len(anchors):
            start = _Pair(first, second, (np.zeros(1), np.zeros(1)), count)
            shift = _minimal_shift(start.a, start.b)
            pair = _Pair(first, second, (np.zeros(1), start.mapped[[shift]]), count)
        else:
            pair = _Pair(first, second, _breaks(first, second, anchors), count)
        if len(anchors) and first.closed:
            pair.anchors = pair.starts  # one segment starts at each anchor, in order
        elif len(anchors):
            inner = (anchors[:, 0] > 0) & (anchors[:, 0] < first.count - 1)
            at = np.where(anchors[:, 0] == 0, 0, count - 1)
            at[inner] = pair.starts[1 : 1 + int(inner.sum())]
            pair.anchors = at
        return pair

    def _spline_neighbours(self) -> list[tuple[FloatArray, FloatArray]]:
        """For each pair, its points' places on the key before and the key after."""
        out = []
        for k, pair in enumerate(self._pairs):
            if k > 0:
                before = self._pairs[k - 1]
                previous = before.first.at_length(before.map_back(pair.lengths))
            else:
                previous = 2.0 * pair.a - pair.b
            if k + 1 < len(self._pairs):
                after = self._pairs[k + 1]
                following = after.second.at_length(after.map_forward(pair.mapped))
            else:
                following = 2.0 * pair.b - pair.a
            out.append((previous, following))
        return out

    @property
    def frames(self) -> FloatArray:
        """The key frames, increasing, read-only."""
        return self._frames

    @property
    def shapes(self) -> tuple[Shape, ...]:
        """The key shapes, one per frame."""
        return self._shapes

    @property
    def correspondences(self) -> tuple[tuple[tuple[int, int], ...], ...]:
        """The anchors (i in key k, j in key k+1) of each consecutive pair, in key k's order."""
        return self._correspondences

    @property
    def interpolation(self) -> str:
        """One of ``INTERPOLATIONS``."""
        return self._interpolation

    @property
    def point_count(self) -> int:
        """The common point count of every in-between."""
        return self._count if self._pairs else self._shapes[0].count

    @property
    def requested_count(self) -> int | None:
        """The ``count`` given to the constructor (None: the default, the largest key's)."""
        return self._requested

    @property
    def dim(self) -> int:
        """2 or 3."""
        return self._shapes[0].dim

    @property
    def closed(self) -> bool:
        """Whether the shapes are closed."""
        return self._shapes[0].closed

    def parameter(self, frames: ArrayLike) -> FloatArray:
        """The default key parameter at frames: k + t, linear between key frames k and k+1."""
        f, scalar = as_parameter(frames, "frames")
        u = np.interp(f, self._frames, np.arange(len(self._frames), dtype=np.float64))
        return u[0] if scalar else u

    def at(self, frames: ArrayLike) -> FloatArray:
        """The in-betweens at frames (default timing): (frames, point_count, dim)."""
        f, scalar = as_parameter(frames, "frames")
        out = self.at_parameter(self.parameter(f))
        return out[0] if scalar else out

    def at_parameter(self, u: ArrayLike) -> FloatArray:
        """The in-betweens at key parameters u (k + t: t of the way from key k to k+1)."""
        values, scalar = as_parameter(u, "u")
        if not self._pairs:
            out = np.broadcast_to(
                self._shapes[0].points, (len(values), *self._shapes[0].points.shape)
            )
            out = out.copy()
            return out[0] if scalar else out
        last = len(self._pairs) - 1
        clamped = np.clip(values, 0.0, float(last + 1))
        k = np.minimum(np.floor(clamped).astype(np.intp), last)
        t = clamped - k
        out = np.empty((len(values), self._count, self.dim))
        for pair_index in np.unique(k):
            rows = np.flatnonzero(k == pair_index)
            if rows[-1] - rows[0] + 1 == len(rows):  # sorted frames: one block, written in place
                self._between(int(pair_index), t[rows], out[rows[0] : rows[-1] + 1])
            else:
                block = np.empty((len(rows), self._count, self.dim))
                self._between(int(pair_index), t[rows], block)
                out[rows] = block
        return out[0] if scalar else out

    def _between(self, k: int, t: FloatArray, out: FloatArray) -> None:
        """Pair k's in-betweens at fractions t, written into out (frames, count, dim)."""
        pair = self._pairs[k]
        if self._interpolation == "linear":
            np.multiply(t[:, np.newaxis, np.newaxis], pair.b - pair.a, out=out)
            out += pair.a
        elif self._interpolation == "spline":
            previous, following = self._neighbours[k]
            weights = _catmull_rom_weights(t)
            geometry = np.stack([previous, pair.a, pair.b, following])
            np.einsum("fk,kpd->fpd", weights, geometry, out=out)
        else:
            self._intrinsic[k].at(t, out)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ShapeKeys):
            return NotImplemented
        return (
            np.array_equal(self._frames, other._frames)
            and self._shapes == other._shapes
            and self._correspondences == other._correspondences
            and self._interpolation == other._interpolation
            and self._count == other._count
        )

    __hash__ = None  # type: ignore[assignment]

    def __copy__(self) -> Self:
        return self  # immutable: a copy (an undo snapshot) may share it

    def __deepcopy__(self, memo: dict[int, Any]) -> Self:
        return self

    def __repr__(self) -> str:
        return (
            f"ShapeKeys({len(self._shapes)} keys, {self.point_count} points, {self._interpolation})"
        )


def _edges(points: FloatArray, closed: bool) -> FloatArray:
    ring = np.vstack([points, points[:1]]) if closed else points
    return np.diff(ring, axis=0)


def _filled(edges: FloatArray, closed: bool) -> FloatArray:
    """The edges with each (nearly) zero-length one, whose direction is noise, replaced by the
    edge before it (the one after, before the first edge of an open outline; round the loop for
    a closed one): it turns by nothing, and the next edge turns from the edge before it."""
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    tiny = lengths <= _DEGENERATE * lengths.sum()
    if not tiny.any() or tiny.all():
        return edges
    valid = np.flatnonzero(~tiny)
    source = np.maximum.accumulate(np.where(tiny, -1, np.arange(len(edges))))
    source[source < 0] = valid[-1] if closed else valid[0]
    return edges[source]


def _turning(edges: FloatArray, closed: bool) -> FloatArray:
    """The turning angle from each edge to the next, in (−π, π] ((edges,) closed, else −1)."""
    following = np.roll(edges, -1, axis=0) if closed else edges[1:]
    current = edges if closed else edges[:-1]
    cross = current[:, 0] * following[:, 1] - current[:, 1] * following[:, 0]
    dot = np.einsum("ed,ed->e", current, following)
    return np.arctan2(cross, dot)


_SIN_TERMS = tuple((-1) ** k / math.factorial(2 * k + 1) for k in range(12))
_COS_TERMS = tuple((-1) ** k / math.factorial(2 * k) for k in range(12))


def _cos_sin(angles: FloatArray) -> tuple[FloatArray, FloatArray]:
    """cos and sin of angles (radians, any size), to about 1e-15 · (1 + |angle|): numpy's
    float64 sin and cos run at ~60 ns per value here, this at a few. The angle is reduced to
    [−π, π], halved, its Taylor series summed to degree 23 (the first term left out is below
    1e-19 on [−π/2, π/2]) and doubled: cos 2y = 1 − 2 sin² y, sin 2y = 2 sin y cos y."""
    half = angles * (0.5 / math.pi)
    np.rint(half, out=half)
    half *= -2.0 * math.pi
    half += angles
    half *= 0.5
    square = half * half
    sin = np.full_like(half, _SIN_TERMS[-1])
    cos = np.full_like(half, _COS_TERMS[-1])
    for sin_term, cos_term in zip(_SIN_TERMS[-2::-1], _COS_TERMS[-2::-1], strict=True):
        sin *= square
        sin += sin_term
        cos *= square
        cos += cos_term
    sin *= half
    double_sin = sin * cos
    double_sin *= 2.0
    np.multiply(sin, sin, out=cos)
    cos *= -2.0
    cos += 1.0
    return cos, double_sin


class _Intrinsic:
    """What the intrinsic in-betweens of one pair share: both keys' edge lengths, relative edge
    directions (cumulative turning about their mean), mean directions, closure weights and the
    placement by the anchors' centroid."""

    def __init__(self, pair: _Pair) -> None:
        self.closed = closed = pair.first.closed
        edges_a, edges_b = _edges(pair.a, closed), _edges(pair.b, closed)
        self.length_a = np.hypot(edges_a[:, 0], edges_a[:, 1])
        self.length_change = np.hypot(edges_b[:, 0], edges_b[:, 1]) - self.length_a
        relative = []
        means = []
        for edges in (_filled(edges_a, closed), _filled(edges_b, closed)):
            cumulative = np.concatenate([[0.0], np.cumsum(_turning(edges, closed))])[: len(edges)]
            mean = float(cumulative.mean())
            relative.append(cumulative - mean)
            means.append(math.atan2(edges[0, 1], edges[0, 0]) + mean)
        self.relative_a, self.relative_change = relative[0], relative[1] - relative[0]
        self.mean_a = means[0]
        self.turn_by = math.remainder(means[1] - means[0], 2.0 * math.pi)  # the short way
        change = np.abs(self.length_change)
        scale = max(float(change.max()), float((self.length_a + self.length_change).max()))
        self.weights = np.maximum(change, _LENGTH_TOLERANCE * max(scale, self.length_a.max())) ** 2
        count = pair.a.shape[0]
        reference = pair.anchors if len(pair.anchors) else np.arange(count)
        # The centroid of the rebuilt points P_i = Σ_{j<i} e_j over the reference points is
        # Σ_j e_j · (how many reference points come after step j) / (their count).
        after = np.searchsorted(np.sort(reference), np.arange(count - 1), side="right")
        self.centroid_weights = (len(reference) - after) / len(reference)
        self.centre_a = pair.a[reference].mean(axis=0)
        self.centre_change = pair.b[reference].mean(axis=0) - self.centre_a

    def at(self, t: FloatArray, out: FloatArray) -> None:
        """The in-betweens at fractions t, written into out (frames, count, 2), a block of
        frames at a time (small temporaries stay in cache and off fresh pages)."""
        block = max(1, _BLOCK // max(1, len(self.length_a)))
        for start in range(0, len(t), block):
            self._block(t[start : start + block], out[start : start + block])

    def _block(self, t: FloatArray, out: FloatArray) -> None:
        angles = np.multiply.outer(t, self.relative_change)
        angles += self.relative_a
        angles += (self.mean_a + t * self.turn_by)[:, np.newaxis]
        cos, sin = _cos_sin(angles)
        lengths = np.multiply.outer(t, self.length_change)
        lengths += self.length_a
        if self.closed:
            # Sederberg's closure: the least weighted change of lengths, Σ (ΔL_i)² / w_i, that
            # makes Σ L_i (cos α_i, sin α_i) = 0 (two Lagrange multipliers, 2 × 2 per frame).
            w = self.weights
            gap_x = np.einsum("fe,fe->f", lengths, cos)
            gap_y = np.einsum("fe,fe->f", lengths, sin)
            cc = np.einsum("fe,fe,e->f", cos, cos, w)
            ss = w.sum() - cc
            cs = np.einsum("fe,fe,e->f", cos, sin, w)
            det = cc * ss - cs * cs
            safe = np.abs(det) > 1e-300
            det = np.where(safe, det, 1.0)
            lam_x = np.where(safe, (-gap_x * ss + gap_y * cs) / det, 0.0)
            lam_y = np.where(safe, (-gap_y * cc + gap_x * cs) / det, 0.0)
            change = cos * lam_x[:, np.newaxis]
            change += sin * lam_y[:, np.newaxis]
            change *= w
            lengths += change
        steps = out.shape[1] - 1
        out[:, 0] = 0.0
        for axis, trig in enumerate((cos, sin)):
            trig *= lengths
            np.cumsum(trig[:, :steps], axis=1, out=out[:, 1:, axis])
            centre = self.centre_a[axis] + t * self.centre_change[axis]
            centre -= np.einsum("fe,e->f", trig[:, :steps], self.centroid_weights)
            out[:, :, axis] += centre[:, np.newaxis]
