"""Animation tracks (avars, channels): keys, tangent modes, segment interpolation, extrapolation.

A ``Track`` is a chain of keys sorted by frame, stored as numpy columns (frames, values, left and
right handles in (frame, value), back/amplitude/period) plus one tangent mode and one
interpolation name per key. The interpolation of a key is that of the segment that starts at it;
the segment uses its left key's parameters, as Blender's F-curves do. Handles of the computed
tangent modes come from ``core.handles.compute_handles`` and are recomputed lazily after every
edit; ``aligned`` and ``free`` keys keep the handles they are given.

Evaluation (``Track.evaluate``) is vectorised over the query frames: one segment lookup, then one
pass per interpolation kind present. Its rules, Blender's unless said otherwise:

- ``constant`` holds the left key's value, ``linear`` interpolates, the easing presets call
  ``core.easing.ease_value`` with begin, change and duration taken from the segment's keys.
- ``bezier``: over-long handles are shortened first (``core.handles.correct_segment``, Blender's
  BKE_fcurve_correct_bezpart), then x(u) = frame is solved for u. A segment whose handles sit at
  thirds of its interval (x linear in u up to rounding that moves a value by less than
  2e-10 · (1 + |value|)) needs no solve; the others start from a small per-segment inverse table
  (u at ``_CELLS`` + 1 evenly spaced frames, linear between them; built lazily and used only by a
  call with at least ``_LAZY_RATIO`` samples per segment — smaller calls start from
  ``_GUESS_HALVINGS`` halvings of [0, 1], so an edit and one redraw stay cheap; the choice depends
  on the call alone, and the two starts may differ in the last bits) and take ``_NEWTON_STEPS``
  Newton steps; a sample whose last step exceeds ``_STEP_TOLERANCE`` (convergence is quadratic,
  so the error left is about its square) or that leaves [0, 1] is solved again by bisection, so
  the result is always the root in [0, 1] (measured against bisection: ≤ 2e-11 in value on
  random free handles).
- A frame within ``KEY_SNAP`` (1e-4) of a key returns that key's value exactly.
- Derivatives (n = 1: per frame, n = 2: per frame²) are analytic: dv/dframe = (dy/du)/(dx/du) for
  Bézier (L'Hôpital where dx/du = 0 and dy/du = 0; ±inf at a vertical tangent, where n = 2 is
  not finite either), ``ease_value``'s derivatives for the presets, 0 for constant. At a key they
  are the outgoing segment's (the last key: the incoming one); outside the keyed range the
  extrapolation's. A single key's derivative is its after-side extrapolation slope.
- Extrapolation per side: ``constant``; ``linear`` — the end key's interpolation decides: constant
  → constant, linear → the slope to the neighbouring key, anything else → the slope of the end
  key's outer handle (a handle of zero frame length gives a constant); ``cycle`` repeats the keyed
  range, ``cycle-offset`` also shifts each repeat by (last − first) value, ``oscillate`` plays
  every other repeat mirrored in time. A single key: every mode is constant except ``linear``,
  which follows the key's handle (a linear-interpolated single key stays constant, as in Blender).

Editing (all in place; each says what happens when keys meet):

- ``insert_key(frame)`` with no value puts the key on the curve and keeps the curve. Bézier segment:
  de Casteljau split at the u with x(u) = frame, in (frame, value); the new key gets the split
  handles and every key whose handles would otherwise change (the neighbours, a natural run) becomes
  ``aligned`` (``free`` if its handles are not collinear), so the curve is unchanged up to rounding
  — exact as long as no split handle is longer than its new segment, which needs an original handle
  reaching over 80 % of the segment's frames. Constant and linear segments stay exact; an easing
  segment cannot be split into two presets, so there the curve is kept only at the new key and
  outside the segment. One more exception is Blender's rule itself: a ``linear`` last key under
  linear extrapolation extrapolates towards its neighbour, so a key inserted in the last segment
  turns that line. A new key takes the segment's interpolation and parameters. A frame within
  ``KEY_MERGE`` of a key updates that key instead. With a value, or outside the keyed range, the key
  is simply added (tangent mode from its neighbour if that one is computed, else auto-clamped,
  Blender's default).
- ``move_keys`` keeps the keys sorted; a moved key landing within ``KEY_MERGE`` of an unmoved key
  replaces it (Blender and Maya merge such keys, the moved one wins). Handles move with keys.
- ``set_handle`` is the editor's drag: the handle is limited by ``core.handles.clamp_handle_frame``
  (never on the wrong side of its key or past the neighbouring key), so the segment never runs
  backwards; auto, auto-clamped, natural and flat keys become ``aligned`` (Blender), linear
  (vector) keys become ``free`` (Blender turns a dragged vector handle free), ``aligned`` keeps the
  opposite handle collinear with its length (``core.handles.align_opposite``; that handle is not
  limited, evaluation shortens it if it reaches too far), ``free`` moves one handle only.
  ``set_handles`` makes the key free and applies the same limit.
- ``copy_keys``/``paste_keys``: frames relative to the first copied key, values as copied,
  handles relative to their key; pasting replaces keys within ``KEY_MERGE`` of a pasted frame.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core.curve import FloatArray, as_derivative_order, as_parameter
from core.easing import EASING_NAMES, ease_value, resolve_easing
from core.handles import (
    EXTRAPOLATIONS,
    TANGENT_MODES,
    align_opposite,
    clamp_handle_frame,
    compute_handles,
    correct_segment,
)

__all__ = [
    "EXTRAPOLATIONS",
    "INTERPOLATIONS",
    "KEY_MERGE",
    "KEY_SNAP",
    "TANGENT_MODES",
    "Key",
    "KeyClipboard",
    "Track",
]

INTERPOLATIONS: tuple[str, ...] = ("constant", "linear", "bezier", *EASING_NAMES)
KEY_SNAP = 1e-4
"""A frame closer than this to a key evaluates to the key's value exactly (Blender's threshold)."""
KEY_MERGE = 1e-6
"""Keys closer than this in frame are one key: a moved, pasted or inserted key replaces it."""

_COMPUTED = ("auto-clamped", "auto", "natural", "flat", "linear")
_CYCLES = ("cycle", "cycle-offset", "oscillate")
_CONSTANT, _LINEAR, _BEZIER = 0, 1, 2
_CELLS = 64  # inverse-table cells per Bézier segment
_DENSE = 8  # samples of x(u) per cell when the table is built
_NEWTON_STEPS = 3
_STEP_TOLERANCE = 1e-7  # a larger last Newton step sends the sample to bisection
_BISECTIONS = 64
_LINEAR_X = 1e-10  # x(u) counts as linear when it bends less than this times 1/|dy/du|
_BUCKET_STEPS = 8  # unsorted lookups: most forward steps before a binary search is cheaper
_BLOCK = 1 << 15  # samples per evaluation block: keeps the temporaries in cache
_LAZY_RATIO = 64  # samples per segment a call needs before it uses (and builds) the table
_GUESS_HALVINGS = 7  # without the table: halvings of [0, 1] that give Newton its first guess

IndexArray = NDArray[np.intp]


@dataclass(frozen=True)
class Key:
    """One key of a track after handle computation: a value object (editing goes through Track)."""

    frame: float
    value: float
    left: tuple[float, float]
    right: tuple[float, float]
    tangent: str
    interpolation: str
    back: float
    amplitude: float
    period: float


@dataclass(frozen=True)
class KeyClipboard:
    """Copied keys: frames relative to the first copied key, handles relative to their key."""

    offsets: tuple[float, ...]
    values: tuple[float, ...]
    left: tuple[tuple[float, float], ...]
    right: tuple[tuple[float, float], ...]
    tangents: tuple[str, ...]
    interpolations: tuple[str, ...]
    backs: tuple[float, ...]
    amplitudes: tuple[float, ...]
    periods: tuple[float, ...]

    def __len__(self) -> int:
        return len(self.offsets)


class _KeysView(Sequence[Key]):
    """Read-only sequence of a track's keys, built on access from the columns."""

    __slots__ = ("_track",)

    def __init__(self, track: Track) -> None:
        self._track = track

    def __len__(self) -> int:
        return len(self._track)

    @overload
    def __getitem__(self, index: int) -> Key: ...

    @overload
    def __getitem__(self, index: slice) -> list[Key]: ...

    def __getitem__(self, index: int | slice) -> Key | list[Key]:
        count = len(self._track)
        if isinstance(index, slice):
            return [self._track._key(i) for i in range(*index.indices(count))]
        i = operator.index(index)
        if i < 0:
            i += count
        if not 0 <= i < count:
            raise IndexError(f"key index {index} out of range for {count} keys")
        return self._track._key(i)

    def __iter__(self) -> Iterator[Key]:
        return (self._track._key(i) for i in range(len(self._track)))

    def __repr__(self) -> str:
        return f"<{len(self)} keys of {self._track!r}>"


class _Segments:
    """Per-segment evaluation tables of a track, built once per edit."""

    def __init__(self, track: Track) -> None:
        f, v = track._frames, track._values
        left, right = track._left, track._right
        self.x0 = f[:-1].copy()
        self.x1 = f[1:].copy()
        self.dx = self.x1 - self.x0
        self.inv_dx = 1.0 / self.dx
        self.v0 = v[:-1].copy()
        self.v1 = v[1:].copy()
        self.dv = self.v1 - self.v0
        self.slope = self.dv * self.inv_dx
        names = track._interpolations[:-1]
        self.code = np.array([INTERPOLATIONS.index(name) for name in names], dtype=np.intp)
        self.kinds = sorted(set(self.code.tolist()))
        self.back = track._backs[:-1].copy()
        self.amplitude = track._amplitudes[:-1].copy()
        self.period = track._periods[:-1].copy()
        self._bezier(np.column_stack([self.x0, self.v0]), right[:-1], left[1:])
        self.grid = _bucket_grid(f)

    def _bezier(self, p0: FloatArray, h0: FloatArray, h1: FloatArray) -> None:
        p1 = np.column_stack([self.x1, self.v1])
        h0, h1 = correct_segment(p0, h0, h1, p1)
        self.h0, self.h1 = h0, h1
        ax, bx, cx = _x_coefficients(
            (h0[:, 0] - self.x0) * self.inv_dx, (h1[:, 0] - self.x0) * self.inv_dx
        )
        y0, y1, y2, y3 = self.v0, h0[:, 1], h1[:, 1], self.v1
        ay = y3 - y0 + 3.0 * (y1 - y2)
        by = 3.0 * (y0 - 2.0 * y1 + y2)
        cy = 3.0 * (y1 - y0)
        dy = y0.copy()
        flat = (y1 == y0) & (y2 == y0) & (y3 == y0)
        ay[flat] = by[flat] = cy[flat] = 0.0
        # |x(u) − u| ≤ 2(|ax| + |bx|) on [0, 1]; taking u = s then errs by that times |dy/du|.
        reach = np.abs(cy) + 2.0 * np.abs(by) + 3.0 * np.abs(ay)
        self.linear_x = (np.abs(ax) + np.abs(bx)) * reach <= _LINEAR_X * (1.0 + np.abs(y0))
        ax[self.linear_x] = bx[self.linear_x] = 0.0
        cx[self.linear_x] = 1.0
        self.ax, self.bx, self.cx = ax, bx, cx
        self.ay, self.by, self.cy, self.dy = ay, by, cy, dy
        bezier = self.code == _BEZIER
        self.solve = bezier & ~self.linear_x
        self.needs_solve = bool(np.any(self.solve))
        self.alpha = self.beta = np.empty(0)
        self.tabled = not self.needs_solve

    def use_table(self, count: int) -> bool:
        """Whether a solve of count samples starts from the inverse table (building it once).

        Building it costs roughly what ``_LAZY_RATIO`` samples per segment lose by starting from
        halvings instead, so only a call with at least that many samples uses it: an edit then a
        redraw of a few thousand samples stays cheap on a long track. The choice depends on the
        call alone, never on earlier calls, so the same frames always give the same bits.
        """
        if count < _LAZY_RATIO * self.x0.size:
            return False
        if not self.tabled:
            self._inverse_table(np.flatnonzero(self.solve))
            self.tabled = True
        return True

    def _inverse_table(self, rows: IndexArray) -> None:
        """u at s = j / _CELLS for the segments that need a solve, linear within each cell."""
        m = self.x0.size
        self.alpha = np.zeros(m * _CELLS)
        self.beta = np.ones(m * _CELLS)
        dense = np.linspace(0.0, 1.0, _CELLS * _DENSE + 1)
        ax, bx, cx = (c[rows, np.newaxis] for c in (self.ax, self.bx, self.cx))
        x = ((ax * dense + bx) * dense + cx) * dense
        x[:, 0], x[:, -1] = 0.0, 1.0
        np.maximum.accumulate(x, axis=1, out=x)
        shift = 2.0 * np.arange(rows.size)[:, np.newaxis]  # rows side by side, still increasing
        nodes = np.linspace(0.0, 1.0, _CELLS + 1)
        flat_u = np.interp((nodes + shift).ravel(), (x + shift).ravel(), np.tile(dense, rows.size))
        u = flat_u.reshape(rows.size, _CELLS + 1)
        u[:, 0], u[:, -1] = 0.0, 1.0
        beta = np.diff(u, axis=1) * _CELLS
        alpha = u[:, :-1] - beta * nodes[:-1]
        flat = (rows[:, np.newaxis] * _CELLS + np.arange(_CELLS)).ravel()
        self.alpha[flat] = alpha.ravel()
        self.beta[flat] = beta.ravel()


def _x_coefficients(a: Any, c: Any) -> tuple[Any, Any, Any]:
    """Power-basis (u³, u², u) coefficients of x(u) on [0, 1] with handle frames a and c there."""
    return 1.0 + 3.0 * (a - c), 3.0 * c - 6.0 * a, 3.0 * a


def _bucket_grid(f: FloatArray) -> tuple[float, IndexArray, int, FloatArray] | None:
    """Buckets over the keyed range for unsorted segment lookups, or None if keys cluster.

    Returns (buckets per frame, first candidate segment per bucket, forward steps needed, segment
    end frames with +inf after the last) for ``Track._segment_index``.
    """
    m = f.size - 1
    count = max(16, 2 * m)
    scale = count / (f[-1] - f[0])
    if not math.isfinite(scale):
        return None
    inner = np.floor((f[1:-1] - f[0]) * scale).astype(np.intp)
    steps = int(np.bincount(np.clip(inner, 0, count - 1), minlength=count).max()) + 2
    if steps > _BUCKET_STEPS:
        return None
    edges = f[0] + np.arange(count) / scale
    start = np.clip(np.searchsorted(f, edges, side="right") - 2, 0, m - 1).astype(np.intp)
    return scale, start, steps, np.append(f[1:], np.inf)


class Track:
    """Keys sorted by frame with handles, per-segment interpolation and extrapolation (module doc).

    Mutable: the editing methods change the track in place and recompute its handles.
    """

    __slots__ = (
        "_amplitudes",
        "_backs",
        "_dirty",
        "_extrapolation",
        "_frames",
        "_interpolations",
        "_left",
        "_periods",
        "_right",
        "_segments",
        "_tangents",
        "_values",
    )

    def __init__(self) -> None:
        """An empty shell: build tracks with ``from_keys`` or ``from_columns``."""
        self._frames = np.zeros(1)
        self._values = np.zeros(1)
        self._left = np.zeros((1, 2))
        self._right = np.zeros((1, 2))
        self._tangents: tuple[str, ...] = ("auto-clamped",)
        self._interpolations: tuple[str, ...] = ("bezier",)
        self._backs = np.zeros(1)
        self._amplitudes = np.zeros(1)
        self._periods = np.zeros(1)
        self._extrapolation: tuple[str, str] = ("constant", "constant")
        self._dirty = True
        self._segments: _Segments | None = None

    # --- construction ------------------------------------------------------------------------

    @classmethod
    def from_keys(
        cls,
        frames: ArrayLike,
        values: ArrayLike,
        interpolation: str | Sequence[str] = "bezier",
        tangent: str | Sequence[str] = "auto-clamped",
        extrapolation: str | Sequence[str] = "constant",
        back: ArrayLike = 1.70158,
        amplitude: ArrayLike = 0.8,
        period: ArrayLike = 4.1,
        left: ArrayLike | None = None,
        right: ArrayLike | None = None,
    ) -> Track:
        """Build a track from key columns; each keyword but extrapolation: one value or one per key.

        ``left``/``right`` are (k, 2) handles used by aligned and free keys (their rows of the other
        keys are ignored); without them those keys start from auto-clamped handles.
        """
        f = _as_frames(frames)
        k = f.size
        v = _as_numbers(values, "values", k, scalar_ok=False)
        interps = _as_names(interpolation, "interpolation", k, INTERPOLATIONS)
        modes = _as_names(tangent, "tangent", k, TANGENT_MODES)
        before, after = _as_extrapolation(extrapolation)
        backs = _as_numbers(back, "back", k)
        amplitudes = _as_numbers(amplitude, "amplitude", k)
        if np.any(amplitudes < 0.0):
            bad = int(np.argmax(amplitudes < 0.0))
            raise ValueError(f"amplitude[{bad}]: expected a number ≥ 0, got {amplitudes[bad]!r}")
        periods = _as_numbers(period, "period", k)
        given_left = None if left is None else _as_handle_column(left, "left", k)
        given_right = None if right is None else _as_handle_column(right, "right", k)
        if given_left is None or given_right is None:
            # Only aligned/free keys keep stored handles; the others are computed on first use.
            zeros = np.zeros((k, 2))
            seed_left, seed_right = zeros, zeros.copy()
            if any(m in ("aligned", "free") for m in modes):
                seed = tuple("auto-clamped" if m in ("aligned", "free") else m for m in modes)
                seed_left, seed_right = compute_handles(
                    f, v, seed, interps, zeros, zeros, (before, after)
                )
            given_left = seed_left if given_left is None else given_left
            given_right = seed_right if given_right is None else given_right
        track = cls()
        track._extrapolation = (before, after)
        track._assign(f, v, given_left, given_right, modes, interps, backs, amplitudes, periods)
        return track

    @classmethod
    def from_columns(cls, columns: Mapping[str, Any]) -> Track:
        """Build a track from ``to_columns()`` output (plain lists, as the JSON layer has them)."""
        if not isinstance(columns, Mapping):
            raise ValueError(f"columns: expected a mapping, got {type(columns).__name__}")
        unknown = sorted(set(columns) - set(_COLUMNS))
        if unknown:
            raise ValueError(f"columns: unknown column {unknown[0]!r} (expected {_COLUMNS})")
        for name in ("frames", "values"):
            if name not in columns:
                raise ValueError(f"columns: missing {name!r}")
        optional = {
            key: columns[name]
            for name, key in (
                ("interpolation", "interpolation"),
                ("tangent", "tangent"),
                ("extrapolation", "extrapolation"),
                ("back", "back"),
                ("amplitude", "amplitude"),
                ("period", "period"),
                ("left", "left"),
                ("right", "right"),
            )
            if name in columns
        }
        return cls.from_keys(columns["frames"], columns["values"], **optional)

    def to_columns(self) -> dict[str, Any]:
        """Return the track as plain lists (floats exact): the inverse of ``from_columns``."""
        self._ensure()
        return {
            "frames": self._frames.tolist(),
            "values": self._values.tolist(),
            "left": self._left.tolist(),
            "right": self._right.tolist(),
            "tangent": list(self._tangents),
            "interpolation": list(self._interpolations),
            "back": self._backs.tolist(),
            "amplitude": self._amplitudes.tolist(),
            "period": self._periods.tolist(),
            "extrapolation": list(self._extrapolation),
        }

    def restore(self, other: Track) -> None:
        """Make this track, in place, an independent copy of ``other`` (undo restores snapshots
        this way, so whoever holds this track object sees the restored keys)."""
        fresh = other.copy()
        for name in Track.__slots__:
            setattr(self, name, getattr(fresh, name))

    def shaping_handles(self) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
        """Masks (left, right) of the handles that shape the curve: Bézier segments' handles and
        an end key's outer handle where it extrapolates linearly along it (editors draw these)."""
        return _shaping_handles(self._interpolations, self._extrapolation)

    def copy(self) -> Track:
        """Return an independent (deep) copy."""
        self._ensure()
        other = Track()
        other._extrapolation = self._extrapolation
        other._assign(
            self._frames,
            self._values,
            self._left,
            self._right,
            self._tangents,
            self._interpolations,
            self._backs,
            self._amplitudes,
            self._periods,
        )
        # The handles are already computed and the tables depend only on the columns, which are
        # equal: share them (edits replace, never mutate, a track's tables).
        other._dirty = False
        other._segments = self._segments
        return other

    def __deepcopy__(self, memo: dict[int, Any]) -> Track:
        """``copy()``: a scene object's snapshot copies its tracks without walking their caches."""
        other = self.copy()
        memo[id(self)] = other
        return other

    # --- reading -----------------------------------------------------------------------------

    def __len__(self) -> int:
        return int(self._frames.size)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Track):
            return NotImplemented
        self._ensure()
        other._ensure()
        return (
            self._extrapolation == other._extrapolation
            and self._tangents == other._tangents
            and self._interpolations == other._interpolations
            and all(
                np.array_equal(a, b)
                for a, b in (
                    (self._frames, other._frames),
                    (self._values, other._values),
                    (self._left, other._left),
                    (self._right, other._right),
                    (self._backs, other._backs),
                    (self._amplitudes, other._amplitudes),
                    (self._periods, other._periods),
                )
            )
        )

    __hash__ = None  # type: ignore[assignment]  # mutable

    def __repr__(self) -> str:
        first, last = self.frame_range
        return (
            f"Track(keys={len(self)}, frame_range=({first:g}, {last:g}), "
            f"extrapolation={self._extrapolation})"
        )

    @property
    def keys(self) -> Sequence[Key]:
        """The keys after handle computation, as a read-only sequence of ``Key``."""
        return _KeysView(self)

    @property
    def frames(self) -> FloatArray:
        """Key frames, strictly increasing: read-only (k,)."""
        return self._frames

    @property
    def values(self) -> FloatArray:
        """Key values: read-only (k,)."""
        return self._values

    @property
    def left_handles(self) -> FloatArray:
        """Left (incoming) handles as (frame, value), after computation: read-only (k, 2)."""
        self._ensure()
        return self._left

    @property
    def right_handles(self) -> FloatArray:
        """Right (outgoing) handles as (frame, value), after computation: read-only (k, 2)."""
        self._ensure()
        return self._right

    @property
    def tangents(self) -> tuple[str, ...]:
        """Tangent mode of each key (``TANGENT_MODES``)."""
        return self._tangents

    @property
    def interpolations(self) -> tuple[str, ...]:
        """Interpolation of the segment starting at each key (``INTERPOLATIONS``)."""
        return self._interpolations

    @property
    def backs(self) -> FloatArray:
        """Back-easing overshoot of each key: read-only (k,)."""
        return self._backs

    @property
    def amplitudes(self) -> FloatArray:
        """Elastic amplitude of each key: read-only (k,)."""
        return self._amplitudes

    @property
    def periods(self) -> FloatArray:
        """Elastic period of each key, in frames: read-only (k,)."""
        return self._periods

    @property
    def extrapolation(self) -> tuple[str, str]:
        """(before, after) extrapolation modes (``EXTRAPOLATIONS``)."""
        return self._extrapolation

    @extrapolation.setter
    def extrapolation(self, value: str | Sequence[str]) -> None:
        self._extrapolation = _as_extrapolation(value)
        self._invalidate()

    def set_extrapolation(self, before: str, after: str | None = None) -> None:
        """Set the extrapolation before the first and after the last key (one name: both sides)."""
        self.extrapolation = before if after is None else (before, after)

    @property
    def frame_range(self) -> tuple[float, float]:
        """(first key frame, last key frame)."""
        return float(self._frames[0]), float(self._frames[-1])

    # --- evaluation --------------------------------------------------------------------------

    @overload
    def evaluate(self, frames: float, n: int = 0) -> float: ...

    @overload
    def evaluate(self, frames: NDArray[Any] | Sequence[float], n: int = 0) -> FloatArray: ...

    def evaluate(self, frames: ArrayLike, n: int = 0) -> float | FloatArray:
        """Value (n = 0), velocity per frame (n = 1) or acceleration per frame² (n = 2) at frames.

        A scalar frame gives a float, a 1-D array an array of the same shape.
        """
        order = as_derivative_order(n)
        if order > 2:
            raise ValueError(f"n: expected 0 (value), 1 or 2 (derivatives per frame), got {order}")
        t, scalar = as_parameter(frames, "frames")
        self._ensure()
        out = self._evaluate(t, order)
        return float(out[0]) if scalar else out

    def _evaluate(self, t: FloatArray, n: int) -> FloatArray:
        if t.size == 0:
            return np.empty(0)
        first, last = self.frame_range
        if t.min() >= first and t.max() <= last:
            return self._inside(t, n)
        out = np.empty_like(t)
        before, after = t < first, t > last
        inside = ~(before | after)
        if np.any(inside):
            out[inside] = self._inside(t[inside], n)
        for side, mask in ((0, before), (1, after)):
            if np.any(mask):
                out[mask] = self._extrapolate(t[mask], n, side)
        return out

    def _extrapolate(self, t: FloatArray, n: int, side: int) -> FloatArray:
        mode = self._extrapolation[side]
        k = len(self)
        end = 0 if side == 0 else k - 1
        value = float(self._values[end])
        if mode in _CYCLES and k > 1:
            return self._cycle(t, n, mode)
        if mode != "linear":
            return np.full_like(t, value if n == 0 else 0.0)
        slope = self._extrapolation_slope(side)
        if n == 0:
            return value + slope * (t - self._frames[end])
        return np.full_like(t, slope if n == 1 else 0.0)

    def _extrapolation_slope(self, side: int) -> float:
        """Blender's linear extrapolation slope: the end key's interpolation decides."""
        k = len(self)
        end, neighbour = (0, 1) if side == 0 else (k - 1, k - 2)
        name = self._interpolations[end]
        if name == "constant" or (name == "linear" and k == 1):
            return 0.0
        f, v = self._frames[end], self._values[end]
        if name == "linear":
            return float((self._values[neighbour] - v) / (self._frames[neighbour] - f))
        handle = self._left[end] if side == 0 else self._right[end]
        reach = f - handle[0]
        return 0.0 if reach == 0.0 else float((v - handle[1]) / reach)

    def _cycle(self, t: FloatArray, n: int, mode: str) -> FloatArray:
        first, last = self.frame_range
        span = last - first
        cycles, offset = np.divmod(t - first, span)
        np.clip(offset, 0.0, span, out=offset)
        if mode == "oscillate":
            odd = np.mod(cycles, 2.0) != 0.0
            local = np.where(odd, last - offset, first + offset)
        else:
            local = first + offset
        np.clip(local, first, last, out=local)
        out = self._inside(local, n)
        if mode == "cycle-offset" and n == 0:
            out += cycles * (self._values[-1] - self._values[0])
        elif mode == "oscillate" and n == 1:
            out[odd] *= -1.0
        return out

    def _inside(self, t: FloatArray, n: int, snap: bool = True) -> FloatArray:
        """Evaluate frames within [first, last] key (any order)."""
        k = len(self)
        if k == 1:
            if n == 0:
                return np.full_like(t, self._values[0])
            slope = self._extrapolation_slope(1) if self._extrapolation[1] == "linear" else 0.0
            return np.full_like(t, slope if n == 1 else 0.0)
        segments = self._tables()
        out = np.empty_like(t)
        sorted_ = t.size > 1 and bool(np.all(t[1:] >= t[:-1]))
        seg = self._segment_index(t, sorted_)
        if len(segments.kinds) == 1:
            self._kind(segments, segments.kinds[0], t, seg, n, out)
        else:
            codes = segments.code[seg]
            for kind in segments.kinds:
                chosen = np.flatnonzero(codes == kind)
                if chosen.size:
                    part = np.empty(chosen.size)
                    self._kind(segments, kind, t[chosen], seg[chosen], n, part)
                    out[chosen] = part
        if snap and n == 0:
            self._snap(t, seg, sorted_, out)
        return out

    def _segment_index(self, t: FloatArray, sorted_: bool) -> IndexArray:
        f = self._frames
        m = f.size - 1
        if sorted_:
            bounds = np.searchsorted(t, f[1:-1], side="left")
            counts = np.diff(bounds, prepend=0, append=t.size)
            return np.repeat(np.arange(m, dtype=np.intp), counts)
        grid = self._tables().grid
        if grid is None:
            seg = np.searchsorted(f, t, side="right") - 1
            return np.clip(seg, 0, m - 1, out=seg)
        # Unsorted queries: a binary search per sample misses the cache; a bucket lookup and a
        # few forward steps do not.
        scale, start, steps, ends = grid
        bucket = t - f[0]
        bucket *= scale
        np.clip(bucket, 0, start.size - 1, out=bucket)
        seg = np.take(start, bucket.astype(np.intp))
        for _ in range(steps):
            seg += np.take(ends, seg) <= t
        return np.clip(seg, 0, m - 1, out=seg)

    def _snap(self, t: FloatArray, seg: IndexArray, sorted_: bool, out: FloatArray) -> None:
        """Frames within KEY_SNAP of a key take its value exactly (the nearest key's)."""
        f, v = self._frames, self._values
        if sorted_:
            middle = 0.5 * (f[1:] + f[:-1])
            low = np.maximum(f - KEY_SNAP, np.concatenate([[-np.inf], middle]))
            high = np.minimum(f + KEY_SNAP, np.concatenate([middle, [np.inf]]))
            start = np.searchsorted(t, low, side="right")
            stop = np.searchsorted(t, high, side="left")
            counts = np.maximum(stop - start, 0)
            total = int(counts.sum())
            if total:
                first = np.repeat(start - np.cumsum(counts) + counts, counts)
                out[first + np.arange(total)] = np.repeat(v, counts)
            return
        before = t - np.take(f, seg)
        after = np.take(f[1:], seg)
        after -= t
        close = np.flatnonzero(np.minimum(before, after) < KEY_SNAP)
        if close.size:
            nearer = seg[close] + (after[close] < before[close])
            out[close] = v[nearer]

    def _kind(
        self,
        segments: _Segments,
        kind: int,
        t: FloatArray,
        seg: IndexArray,
        n: int,
        out: FloatArray,
    ) -> None:
        """Evaluate samples of one interpolation kind into out."""
        if kind == _CONSTANT:
            if n == 0:
                np.take(segments.v0, seg, out=out)
            else:
                out.fill(0.0)
        elif kind == _LINEAR:
            if n == 0:
                np.subtract(t, np.take(segments.x0, seg), out=out)
                out *= np.take(segments.slope, seg)
                out += np.take(segments.v0, seg)
            elif n == 1:
                np.take(segments.slope, seg, out=out)
            else:
                out.fill(0.0)
        elif kind == _BEZIER:
            _bezier(segments, t, seg, n, out)
        else:
            family, direction = resolve_easing(INTERPOLATIONS[kind])
            out[:] = ease_value(
                family,
                direction,
                t - segments.x0[seg],
                segments.v0[seg],
                segments.dv[seg],
                back=segments.back[seg],
                amplitude=segments.amplitude[seg],
                period=segments.period[seg],
                duration=segments.dx[seg],
                n=n,
            )

    # --- editing -----------------------------------------------------------------------------

    def set_handles(
        self, i: int, left: ArrayLike | None = None, right: ArrayLike | None = None
    ) -> None:
        """Set key i's handles (either or both) and make them free; each is limited like a drag."""
        index = self._index(i, "i")
        self._ensure()
        new_left, new_right = self._left.copy(), self._right.copy()
        if left is not None:
            new_left[index] = self._limited(index, "left", left, "left")
        if right is not None:
            new_right[index] = self._limited(index, "right", right, "right")
        modes = list(self._tangents)
        modes[index] = "free"
        self._replace(left=new_left, right=new_right, tangents=tuple(modes))

    def set_handle(self, i: int, side: str, point: ArrayLike) -> None:
        """Drag one handle of key i to point (module doc: limits and mode changes, as Blender)."""
        index = self._index(i, "i")
        if side not in ("left", "right"):
            raise ValueError(f"side: expected 'left' or 'right', got {side!r}")
        self._ensure()
        moved = np.array(self._limited(index, side, point, "point"))
        mode = self._tangents[index]
        if mode == "linear":
            mode = "free"
        elif mode in _COMPUTED:
            mode = "aligned"
        new_left, new_right = self._left.copy(), self._right.copy()
        mine, other = (new_left, new_right) if side == "left" else (new_right, new_left)
        mine[index] = moved
        if mode == "aligned":
            key = (self._frames[index], self._values[index])
            other[index] = align_opposite(key, moved, other[index])
        modes = list(self._tangents)
        modes[index] = mode
        self._replace(left=new_left, right=new_right, tangents=tuple(modes))

    def insert_key(self, frame: float, value: float | None = None) -> int:
        """Add a key at frame (on the curve, keeping its shape, if value is None); return its index.

        A key already within ``KEY_MERGE`` of frame is updated (its value set) instead.
        """
        f = _as_scalar(frame, "frame")
        v = None if value is None else _as_scalar(value, "value")
        self._ensure()
        frames = self._frames
        k = len(self)
        nearest = int(np.argmin(np.abs(frames - f)))
        if abs(frames[nearest] - f) <= KEY_MERGE:
            if v is not None and v != self._values[nearest]:
                shift = np.array([0.0, v - self._values[nearest]])
                values = self._values.copy()
                values[nearest] = v
                left, right = self._left.copy(), self._right.copy()
                left[nearest] += shift
                right[nearest] += shift
                self._replace(values=values, left=left, right=right)
            return nearest
        at = int(np.searchsorted(frames, f))
        inside = 0 < at < k
        source = at - 1 if at > 0 else 0
        neighbour = self._tangents[source]
        mode = neighbour if neighbour in _COMPUTED else "auto-clamped"
        if not inside or v is not None:
            if v is None:
                v = float(self._evaluate(np.array([f]), 0)[0])
            self._insert_plain(at, f, v, mode, source)
            return at
        i = at - 1
        if self._interpolations[i] == "bezier":
            self._insert_split(i, f)
        else:
            v = float(self._inside(np.array([f]), 0, snap=False)[0])
            self._insert_kept(at, f, v, mode, (self._left, self._right), None)
        return at

    def delete_keys(self, indices: int | Iterable[int]) -> None:
        """Remove keys (a track keeps at least one)."""
        chosen = self._indices(indices)
        if chosen.size == len(self):
            raise ValueError("indices: cannot delete every key (a track keeps at least one)")
        keep = np.ones(len(self), dtype=bool)
        keep[chosen] = False
        self._ensure()
        self._select(np.flatnonzero(keep))

    def move_keys(self, indices: int | Iterable[int], dframe: float, dvalue: float) -> list[int]:
        """Shift keys by (dframe, dvalue), handles with them; return the moved keys' new indices.

        Keys stay sorted; a moved key landing within ``KEY_MERGE`` of an unmoved key replaces it.
        """
        chosen = self._indices(indices)
        df = _as_scalar(dframe, "dframe")
        dv = _as_scalar(dvalue, "dvalue")
        self._ensure()
        moved = np.zeros(len(self), dtype=bool)
        moved[chosen] = True
        frames = self._frames.copy()
        values = self._values.copy()
        left, right = self._left.copy(), self._right.copy()
        frames[moved] += df
        values[moved] += dv
        left[moved] += (df, dv)
        right[moved] += (df, dv)
        if not np.all(np.isfinite(frames)) or not np.all(np.isfinite(values)):
            raise ValueError(
                f"dframe, dvalue: moving by ({df!r}, {dv!r}) must leave finite numbers"
            )
        moved_frames = np.sort(frames[moved])
        if np.any(np.diff(moved_frames) <= 0.0):
            raise ValueError(f"dframe: moving by {df!r} makes two moved keys share a frame")
        keep = moved.copy()
        if df != 0.0:
            unmoved = np.flatnonzero(~moved)
            near = np.searchsorted(moved_frames, frames[unmoved])
            below = moved_frames[np.clip(near - 1, 0, moved_frames.size - 1)]
            above = moved_frames[np.clip(near, 0, moved_frames.size - 1)]
            gap = np.minimum(np.abs(frames[unmoved] - below), np.abs(frames[unmoved] - above))
            keep[unmoved[gap > KEY_MERGE]] = True
        else:
            keep[:] = True
        rows = np.flatnonzero(keep)
        order = rows[np.argsort(frames[rows], kind="stable")]
        if np.any(np.diff(frames[order]) <= 0.0):
            raise ValueError(f"dframe: moving by {df!r} makes keys share a frame")
        self._assign(
            frames[order],
            values[order],
            left[order],
            right[order],
            tuple(self._tangents[j] for j in order),
            tuple(self._interpolations[j] for j in order),
            self._backs[order],
            self._amplitudes[order],
            self._periods[order],
        )
        return [int(j) for j in np.flatnonzero(moved[order])]

    def set_interpolation(self, indices: int | Iterable[int], name: str) -> None:
        """Set the interpolation of the segments starting at the given keys."""
        chosen = self._indices(indices)
        if not isinstance(name, str) or name not in INTERPOLATIONS:
            raise ValueError(f"name: expected one of {', '.join(INTERPOLATIONS)}, got {name!r}")
        self._ensure()
        names = list(self._interpolations)
        for j in chosen:
            names[j] = name
        self._replace(interpolations=tuple(names))

    def set_tangent(self, indices: int | Iterable[int], mode: str) -> None:
        """Set the tangent mode of keys; aligned and free start from the current handles.

        Switching to ``aligned`` turns a right handle that is not collinear with the left one onto
        the left one's line, its length kept.
        """
        chosen = self._indices(indices)
        if not isinstance(mode, str) or mode not in TANGENT_MODES:
            raise ValueError(f"mode: expected one of {', '.join(TANGENT_MODES)}, got {mode!r}")
        self._ensure()
        modes = list(self._tangents)
        right = self._right.copy()
        for j in chosen:
            modes[j] = mode
            key = np.array([self._frames[j], self._values[j]])
            if mode == "aligned" and not _collinear(self._left[j], key, right[j]):
                right[j] = align_opposite(key, self._left[j], right[j])
        self._replace(right=right, tangents=tuple(modes))

    def copy_keys(self, indices: int | Iterable[int]) -> KeyClipboard:
        """Copy keys (relative frames, values, relative handles, modes, parameters)."""
        chosen = self._indices(indices)
        self._ensure()
        base = self._frames[chosen[0]]
        keys = np.column_stack([self._frames[chosen], self._values[chosen]])
        return KeyClipboard(
            offsets=tuple((self._frames[chosen] - base).tolist()),
            values=tuple(self._values[chosen].tolist()),
            left=tuple(map(tuple, (self._left[chosen] - keys).tolist())),
            right=tuple(map(tuple, (self._right[chosen] - keys).tolist())),
            tangents=tuple(self._tangents[j] for j in chosen),
            interpolations=tuple(self._interpolations[j] for j in chosen),
            backs=tuple(self._backs[chosen].tolist()),
            amplitudes=tuple(self._amplitudes[chosen].tolist()),
            periods=tuple(self._periods[chosen].tolist()),
        )

    def paste_keys(self, clipboard: KeyClipboard, frame: float) -> list[int]:
        """Paste copied keys with the first at frame; return their indices.

        Existing keys within ``KEY_MERGE`` of a pasted frame are replaced.
        """
        if not isinstance(clipboard, KeyClipboard):
            raise ValueError(f"clipboard: expected a KeyClipboard, got {type(clipboard).__name__}")
        if len(clipboard) == 0:
            return []
        f = _as_scalar(frame, "frame")
        self._ensure()
        pasted = f + np.asarray(clipboard.offsets, dtype=np.float64)
        if not np.all(np.isfinite(pasted)) or np.any(np.diff(pasted) <= 0.0):
            raise ValueError(f"frame: pasting at {f!r} does not give distinct finite frames")
        values = np.asarray(clipboard.values, dtype=np.float64)
        keys = np.column_stack([pasted, values])
        near = np.searchsorted(pasted, self._frames)
        below = pasted[np.clip(near - 1, 0, pasted.size - 1)]
        above = pasted[np.clip(near, 0, pasted.size - 1)]
        gap = np.minimum(np.abs(self._frames - below), np.abs(self._frames - above))
        keep = np.flatnonzero(gap > KEY_MERGE)
        count = keep.size
        frames = np.concatenate([self._frames[keep], pasted])
        order = np.argsort(frames, kind="stable")
        if np.any(np.diff(frames[order]) <= 0.0):
            raise ValueError(f"frame: pasting at {f!r} makes keys share a frame")
        tangents = tuple(self._tangents[j] for j in keep) + clipboard.tangents
        interps = tuple(self._interpolations[j] for j in keep) + clipboard.interpolations
        self._assign(
            frames[order],
            np.concatenate([self._values[keep], values])[order],
            np.concatenate([self._left[keep], keys + np.asarray(clipboard.left)])[order],
            np.concatenate([self._right[keep], keys + np.asarray(clipboard.right)])[order],
            tuple(tangents[j] for j in order),
            tuple(interps[j] for j in order),
            np.concatenate([self._backs[keep], clipboard.backs])[order],
            np.concatenate([self._amplitudes[keep], clipboard.amplitudes])[order],
            np.concatenate([self._periods[keep], clipboard.periods])[order],
        )
        return [int(j) for j in np.flatnonzero(order >= count)]

    # --- internals ---------------------------------------------------------------------------

    def _key(self, i: int) -> Key:
        self._ensure()
        return Key(
            frame=float(self._frames[i]),
            value=float(self._values[i]),
            left=(float(self._left[i, 0]), float(self._left[i, 1])),
            right=(float(self._right[i, 0]), float(self._right[i, 1])),
            tangent=self._tangents[i],
            interpolation=self._interpolations[i],
            back=float(self._backs[i]),
            amplitude=float(self._amplitudes[i]),
            period=float(self._periods[i]),
        )

    def _assign(
        self,
        frames: ArrayLike,
        values: ArrayLike,
        left: ArrayLike,
        right: ArrayLike,
        tangents: Sequence[str],
        interpolations: Sequence[str],
        backs: ArrayLike,
        amplitudes: ArrayLike,
        periods: ArrayLike,
    ) -> None:
        """Replace every column (fresh read-only copies) and mark the handles for recomputation."""
        self._frames = _frozen(frames)
        self._values = _frozen(values)
        self._left = _frozen(left)
        self._right = _frozen(right)
        self._tangents = tuple(tangents)
        self._interpolations = tuple(interpolations)
        self._backs = _frozen(backs)
        self._amplitudes = _frozen(amplitudes)
        self._periods = _frozen(periods)
        self._invalidate()

    def _replace(self, **columns: Any) -> None:
        """_assign with some columns changed and the others kept."""
        current: dict[str, Any] = {
            "frames": self._frames,
            "values": self._values,
            "left": self._left,
            "right": self._right,
            "tangents": self._tangents,
            "interpolations": self._interpolations,
            "backs": self._backs,
            "amplitudes": self._amplitudes,
            "periods": self._periods,
        }
        current.update(columns)
        self._assign(**current)

    def _select(self, rows: IndexArray) -> None:
        self._assign(
            self._frames[rows],
            self._values[rows],
            self._left[rows],
            self._right[rows],
            tuple(self._tangents[j] for j in rows),
            tuple(self._interpolations[j] for j in rows),
            self._backs[rows],
            self._amplitudes[rows],
            self._periods[rows],
        )

    def _invalidate(self) -> None:
        self._dirty = True
        self._segments = None

    def _ensure(self) -> None:
        """Recompute the handles of the computed tangent modes if the keys changed."""
        if not self._dirty:
            return
        left, right = compute_handles(
            self._frames,
            self._values,
            self._tangents,
            self._interpolations,
            self._left,
            self._right,
            self._extrapolation,
        )
        self._left = _frozen(left)
        self._right = _frozen(right)
        self._dirty = False

    def _tables(self) -> _Segments:
        if self._segments is None:
            self._segments = _Segments(self)
        return self._segments

    def _index(self, i: Any, name: str) -> int:
        if isinstance(i, bool):
            raise ValueError(f"{name}: expected a key index, got {i!r}")
        try:
            index = operator.index(i)
        except TypeError:
            raise ValueError(f"{name}: expected a key index, got {i!r}") from None
        if not 0 <= index < len(self):
            raise ValueError(f"{name}: expected 0 ≤ index < {len(self)}, got {index}")
        return index

    def _indices(self, indices: Any) -> IndexArray:
        """Sorted unique key indices from an int or an iterable of ints, or raise."""
        items = [indices] if not isinstance(indices, Iterable) else list(indices)
        if not items:
            raise ValueError("indices: expected at least one key index")
        out = [self._index(item, f"indices[{n}]") for n, item in enumerate(items)]
        return np.unique(np.array(out, dtype=np.intp))

    def _limited(self, i: int, side: str, point: ArrayLike, name: str) -> tuple[float, float]:
        """A handle of key i limited by clamp_handle_frame (its side, not past the neighbour)."""
        pair = np.asarray(point, dtype=np.float64)
        if pair.shape != (2,) or not np.all(np.isfinite(pair)):
            raise ValueError(f"{name}: expected a finite (frame, value) pair, got {point!r}")
        k = len(self)
        if side == "left":
            neighbour = float(self._frames[i - 1]) if i > 0 else None
        else:
            neighbour = float(self._frames[i + 1]) if i < k - 1 else None
        x, y = clamp_handle_frame(float(self._frames[i]), side, pair, neighbour)
        return float(x), float(y)

    def _insert_plain(self, at: int, f: float, v: float, mode: str, source: int) -> None:
        """Insert a key at position at with the segment parameters of key source."""
        point = np.array([[f, v]])
        self._assign(
            np.insert(self._frames, at, f),
            np.insert(self._values, at, v),
            np.insert(self._left, at, point - np.array([1.0, 0.0]), axis=0),
            np.insert(self._right, at, point + np.array([1.0, 0.0]), axis=0),
            (*self._tangents[:at], mode, *self._tangents[at:]),
            (*self._interpolations[:at], self._interpolations[source], *self._interpolations[at:]),
            np.insert(self._backs, at, self._backs[source]),
            np.insert(self._amplitudes, at, self._amplitudes[source]),
            np.insert(self._periods, at, self._periods[source]),
        )

    def _insert_split(self, i: int, f: float) -> None:
        """Insert a key in Bézier segment i at frame f by a de Casteljau split (keeps the curve)."""
        segments = self._tables()
        p0 = np.array([segments.x0[i], segments.v0[i]])
        p3 = np.array([segments.x1[i], segments.v1[i]])
        h0, h1 = segments.h0[i], segments.h1[i]
        # The exact x(u) of these control points (the evaluator may treat near-thirds as linear).
        reach = (np.array([h0[0], h1[0]]) - p0[0]) * segments.inv_dx[i]
        ax, bx, cx = (np.array([value]) for value in _x_coefficients(reach[0], reach[1]))
        s = np.array([min(max((f - p0[0]) * segments.inv_dx[i], 0.0), 1.0)])
        u = float(_bisect(ax, bx, cx, s)[0])
        a, b, c = p0 + u * (h0 - p0), h0 + u * (h1 - h0), h1 + u * (p3 - h1)
        d, e = a + u * (b - a), b + u * (c - b)
        middle = d + u * (e - d)
        mode = self._tangents[i]
        if mode != self._tangents[i + 1] or mode not in _COMPUTED:
            mode = "aligned"
        left, right = self._left.copy(), self._right.copy()
        right[i] = a
        left[i + 1] = c
        self._insert_kept(i + 1, f, float(middle[1]), mode, (left, right), (d, e))

    def _insert_kept(
        self,
        at: int,
        f: float,
        v: float,
        mode: str,
        base: tuple[FloatArray, FloatArray],
        handles: tuple[FloatArray, FloatArray] | None,
    ) -> None:
        """Insert a key inside segment at − 1 and freeze every key whose curve handles would move.

        base (the current handles, split-adjusted) and the new key's handles are the targets; a
        key whose recomputed handles differ where they shape the curve becomes aligned (free if
        its handles are not collinear).
        """
        source = at - 1
        point = np.array([f, v])
        new_left = handles[0] if handles is not None else point - np.array([1.0, 0.0])
        new_right = handles[1] if handles is not None else point + np.array([1.0, 0.0])
        target_left = np.insert(base[0], at, new_left, axis=0)
        target_right = np.insert(base[1], at, new_right, axis=0)
        frames = np.insert(self._frames, at, f)
        values = np.insert(self._values, at, v)
        interps = (
            *self._interpolations[:at],
            self._interpolations[source],
            *self._interpolations[at:],
        )
        modes = [*self._tangents[:at], mode, *self._tangents[at:]]
        relevant_left, relevant_right = _shaping_handles(interps, self._extrapolation)
        if handles is None:
            relevant_left[at] = relevant_right[at] = False
        scale = 1.0 + max(
            float(np.abs(frames).max()),
            float(np.abs(target_left).max()),
            float(np.abs(target_right).max()),
        )
        tolerance = 1e-12 * scale
        for _ in range(len(modes) + 1):
            left, right = compute_handles(
                frames, values, modes, interps, target_left, target_right, self._extrapolation
            )
            moved = (relevant_left & np.any(np.abs(left - target_left) > tolerance, axis=1)) | (
                relevant_right & np.any(np.abs(right - target_right) > tolerance, axis=1)
            )
            moved &= np.array([m in _COMPUTED for m in modes])
            if not np.any(moved):
                break
            for j in np.flatnonzero(moved):
                key = np.array([frames[j], values[j]])
                collinear = _collinear(target_left[j], key, target_right[j])
                modes[j] = "aligned" if collinear else "free"
        self._assign(
            frames,
            values,
            target_left,
            target_right,
            tuple(modes),
            interps,
            np.insert(self._backs, at, self._backs[source]),
            np.insert(self._amplitudes, at, self._amplitudes[source]),
            np.insert(self._periods, at, self._periods[source]),
        )


# --- Bézier segments -------------------------------------------------------------------------


def _bezier(segments: _Segments, t: FloatArray, seg: IndexArray, n: int, out: FloatArray) -> None:
    """Value or derivative of Bézier segments seg at frames t, into out (blocks of _BLOCK)."""
    count = t.size
    u = np.empty(count)
    retry: list[tuple[IndexArray, FloatArray]] = []
    table = segments.needs_solve and segments.use_table(count)
    for start in range(0, count, _BLOCK):
        stop = min(start + _BLOCK, count)
        rows = seg[start:stop]
        s = u[start:stop]
        np.subtract(t[start:stop], np.take(segments.x0, rows), out=s)
        s *= np.take(segments.inv_dx, rows)
        np.clip(s, 0.0, 1.0, out=s)
        if segments.needs_solve and np.any(np.take(segments.solve, rows)):
            bad, targets = _newton(segments, s, rows, table)
            if bad.size:
                retry.append((bad + start, targets))
    if retry:
        bad = np.concatenate([rows for rows, _ in retry])
        targets = np.concatenate([targets for _, targets in retry])
        chosen = seg[bad]
        u[bad] = _bisect(segments.ax[chosen], segments.bx[chosen], segments.cx[chosen], targets)
    for start in range(0, count, _BLOCK):
        stop = min(start + _BLOCK, count)
        out[start:stop] = _bezier_y(segments, u[start:stop], seg[start:stop], n)


def _bezier_y(segments: _Segments, u: FloatArray, seg: IndexArray, n: int) -> FloatArray:
    """y(u) (n = 0) or its n-th derivative per frame, given the solved u."""
    ay, by, cy = (np.take(c, seg) for c in (segments.ay, segments.by, segments.cy))
    if n == 0:
        out = ay * u
        out += by
        out *= u
        out += cy
        out *= u
        out += np.take(segments.dy, seg)
        return out
    ax, bx, cx = (np.take(c, seg) for c in (segments.ax, segments.bx, segments.cx))
    dx = np.take(segments.dx, seg)
    dy_du = (3.0 * ay * u + 2.0 * by) * u + cy
    dx_du = ((3.0 * ax * u + 2.0 * bx) * u + cx) * dx
    d2y = 6.0 * ay * u + 2.0 * by
    d2x = (6.0 * ax * u + 2.0 * bx) * dx
    with np.errstate(divide="ignore", invalid="ignore"):
        if n == 1:
            out = dy_du / dx_du
            vertical = dx_du == 0.0
            if np.any(vertical):
                # L'Hôpital where both vanish (a handle of zero length); ±inf where only x does.
                second = np.where(d2x != 0.0, d2y / d2x, (6.0 * ay) / (6.0 * ax * dx))
                out = np.where(vertical & (dy_du == 0.0), second, out)
            return out
        return (d2y * dx_du - dy_du * d2x) / dx_du**3


def _newton(
    segments: _Segments, s: FloatArray, seg: IndexArray, table: bool
) -> tuple[IndexArray, FloatArray]:
    """Turn s (normalised frames) into u with x(u) = s in place: a first guess from the inverse
    table (or, without it, from a few halvings of [0, 1]), then Newton steps.

    Returns the rows that did not converge (last step above _STEP_TOLERANCE, or u outside [0, 1])
    and their s, for the bisection fallback.
    """
    a, b, c = (np.take(col, seg) for col in (segments.ax, segments.bx, segments.cx))
    if table:
        cell = s * _CELLS
        np.floor(cell, out=cell)
        np.clip(cell, 0, _CELLS - 1, out=cell)
        flat = seg * _CELLS + cell.astype(np.intp)
        u = np.take(segments.beta, flat)
        u *= s
        u += np.take(segments.alpha, flat)
    else:
        u = _halve(a, b, c, s)
    a3, b2 = 3.0 * a, 2.0 * b
    step = np.empty_like(u)
    slope = np.empty_like(u)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(_NEWTON_STEPS):
            np.multiply(a, u, out=step)
            step += b
            step *= u
            step += c
            step *= u
            step -= s
            np.multiply(a3, u, out=slope)
            slope += b2
            slope *= u
            slope += c
            step /= slope
            u -= step
    # The ends are exact (x(0) = 0, x(1) = 1): Newton may step a rounding past them there.
    low, high = s <= 0.0, s >= 1.0
    u[low] = 0.0
    u[high] = 1.0
    missed = ~(np.abs(step) <= _STEP_TOLERANCE) | (u < 0.0) | (u > 1.0)
    bad = np.flatnonzero(missed & ~(low | high))
    targets = s[bad]
    s[:] = u
    return bad, targets


def _halve(a: FloatArray, b: FloatArray, c: FloatArray, s: FloatArray) -> FloatArray:
    """A guess within 2^-(_GUESS_HALVINGS + 1) of the root in [0, 1] of ((a u + b) u + c) u = s."""
    u = np.full_like(s, 0.5)
    x = np.empty_like(s)
    step = 0.25
    for _ in range(_GUESS_HALVINGS):
        np.multiply(a, u, out=x)
        x += b
        x *= u
        x += c
        x *= u
        u += np.where(x < s, step, -step)
        step *= 0.5
    return u


def _bisect(a: FloatArray, b: FloatArray, c: FloatArray, s: FloatArray) -> FloatArray:
    """The root in [0, 1] of ((a u + b) u + c) u = s, x increasing: 64 halvings.

    Returns the bracket end with the smaller residual, so s = 0 gives u = 0 exactly.
    """
    low = np.zeros_like(s)
    high = np.ones_like(s)
    for _ in range(_BISECTIONS):
        middle = 0.5 * (low + high)
        below = ((a * middle + b) * middle + c) * middle < s
        low = np.where(below, middle, low)
        high = np.where(below, high, middle)
    miss_low = np.abs(((a * low + b) * low + c) * low - s)
    miss_high = np.abs(((a * high + b) * high + c) * high - s)
    return np.where(miss_low <= miss_high, low, high)


# --- validation and small helpers --------------------------------------------------------------

_COLUMNS = (
    "frames",
    "values",
    "left",
    "right",
    "tangent",
    "interpolation",
    "back",
    "amplitude",
    "period",
    "extrapolation",
)


def _frozen(data: ArrayLike) -> FloatArray:
    array = np.array(data, dtype=np.float64)
    array.flags.writeable = False
    return array


def _as_frames(frames: ArrayLike) -> FloatArray:
    """Key frames as a finite, strictly increasing 1-D array with at least one entry, or raise."""
    f = _as_numbers(frames, "frames", None, scalar_ok=False)
    if f.size == 0:
        raise ValueError("frames: expected at least one key")
    steps = np.diff(f)
    if np.any(steps <= 0.0):
        bad = int(np.argmax(steps <= 0.0)) + 1
        raise ValueError(
            f"frames[{bad}]: expected strictly increasing frames, got {f[bad]!r} after "
            f"{f[bad - 1]!r} (frames must be sorted and distinct)"
        )
    return f


def _as_numbers(data: Any, name: str, length: int | None, scalar_ok: bool = True) -> FloatArray:
    """One finite float per key (a scalar repeats when scalar_ok), or raise naming the index."""
    try:
        array = np.asarray(data, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected numbers, got {data!r}") from None
    if array.ndim == 0 and scalar_ok and length is not None:
        array = np.full(length, float(array))
    if array.ndim != 1:
        raise ValueError(f"{name}: expected a 1-D sequence of numbers, got shape {array.shape}")
    if length is not None and array.size != length:
        raise ValueError(f"{name}: expected {length} numbers (one per key), got {array.size}")
    if not np.all(np.isfinite(array)):
        bad = int(np.argmax(~np.isfinite(array)))
        raise ValueError(f"{name}[{bad}]: expected a finite number, got {array[bad]!r}")
    return array


def _as_names(data: Any, name: str, length: int, allowed: tuple[str, ...]) -> tuple[str, ...]:
    """One allowed name per key (a single name repeats), or raise naming the index."""
    if isinstance(data, str):
        if data not in allowed:
            raise ValueError(f"{name}: expected one of {', '.join(allowed)}, got {data!r}")
        return (data,) * length
    try:
        items = list(data)
    except TypeError:
        raise ValueError(f"{name}: expected a name or one name per key, got {data!r}") from None
    if len(items) != length:
        raise ValueError(f"{name}: expected {length} names (one per key), got {len(items)}")
    for index, item in enumerate(items):
        if not isinstance(item, str) or item not in allowed:
            raise ValueError(f"{name}[{index}]: expected one of {', '.join(allowed)}, got {item!r}")
    return tuple(items)


def _as_extrapolation(data: Any) -> tuple[str, str]:
    """(before, after) from one name or a pair, or raise."""
    if isinstance(data, str):
        pair = [data, data]
    else:
        try:
            pair = list(data)
        except TypeError:
            pair = []
        if len(pair) != 2:
            raise ValueError(
                f"extrapolation: expected a name or a (before, after) pair, got {data!r}"
            )
    for index, item in enumerate(pair):
        if not isinstance(item, str) or item not in EXTRAPOLATIONS:
            raise ValueError(
                f"extrapolation[{index}]: expected one of {', '.join(EXTRAPOLATIONS)}, got {item!r}"
            )
    return str(pair[0]), str(pair[1])


def _as_handle_column(data: ArrayLike, name: str, length: int) -> FloatArray:
    try:
        array = np.asarray(data, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected (frame, value) pairs, got {data!r}") from None
    if array.shape != (length, 2):
        raise ValueError(f"{name}: expected shape ({length}, 2), got {array.shape}")
    if not np.all(np.isfinite(array)):
        bad = int(np.argmax(~np.isfinite(array).all(axis=1)))
        raise ValueError(f"{name}[{bad}]: expected finite numbers, got {array[bad].tolist()}")
    return array


def _as_scalar(value: Any, name: str) -> float:
    if isinstance(value, bool):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a finite number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    return number


def _collinear(left: FloatArray, key: FloatArray, right: FloatArray) -> bool:
    """Whether the handles point in opposite directions along one line (or one is on the key)."""
    a = left - key
    b = right - key
    cross = a[0] * b[1] - a[1] * b[0]
    size = math.hypot(*a) * math.hypot(*b)
    return size == 0.0 or (abs(cross) <= 1e-12 * size and float(a @ b) <= 0.0)


def _shaping_handles(
    interpolations: Sequence[str], extrapolation: tuple[str, str]
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Which left and right handles shape the curve: those of Bézier segments, and an end key's
    outer handle when its side extrapolates linearly along it."""
    k = len(interpolations)
    bezier = np.array([name == "bezier" for name in interpolations])
    left = np.zeros(k, dtype=bool)
    right = np.zeros(k, dtype=bool)
    left[1:] = bezier[:-1]
    right[:-1] = bezier[:-1]
    along = ("constant", "linear")
    if extrapolation[0] == "linear" and interpolations[0] not in along:
        left[0] = True
    if extrapolation[1] == "linear" and interpolations[-1] not in along:
        right[-1] = True
    return left, right
