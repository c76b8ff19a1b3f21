"""Animation tracks (avars, channels): keys, tangent modes, segment interpolation, extrapolation.

A ``Track`` is a chain of keys sorted by frame, stored as numpy columns (frames, values, left and
right handles in (frame, value), back/amplitude/period) plus one tangent mode and one
interpolation name per key. The interpolation of a key is that of the segment that starts at it;
the segment uses its left key's parameters, as Blender's F-curves do. Handles of the computed
tangent modes come from ``core.handles.compute_handles`` and are recomputed lazily after every
edit; ``aligned`` and ``free`` keys keep the handles they are given. A track's ``smoothing`` (one
per track, Blender's F-curve auto smoothing) picks how its auto and auto-clamped handles are found:
"none", the classic per-key rule, or "continuous-acceleration", Blender 3.x's default for new
F-curves, which solves each run of auto keys together so the acceleration is continuous
(``set_smoothing`` changes it like ``set_extrapolation`` changes the extrapolation).

Evaluation (``Track.evaluate``) is vectorised over the query frames: one segment lookup, then one
pass per interpolation kind present, in blocks of ``_BLOCK`` frames. Sorted frames need no index
per frame: each segment's frames lie together, so its coefficients are copied out by
``np.repeat`` (a streaming copy) rather than gathered; both give the same numbers. Its rules,
Blender's unless said otherwise:

- ``constant`` holds the left key's value, ``linear`` interpolates, the easing presets call
  ``core.easing.ease_value`` with begin, change and duration taken from the segment's keys.
- ``bezier``: over-long handles are shortened first, on copies (``core.handles.correct_segment``,
  Blender's BKE_fcurve_correct_bezpart: the stored handles never change), then x(u) = frame is
  solved for u. A segment whose handles sit at thirds of its interval (x linear in u up to
  rounding that moves a value by less than 2e-10 · (1 + |value|); continuous-acceleration auto
  handles do) needs no solve; the others start from a small per-segment inverse table (u at
  ``_CELLS`` + 1 evenly spaced frames, linear between them; built lazily and used only by a
  call with at least ``_LAZY_RATIO`` samples per segment — smaller calls start from
  ``_GUESS_HALVINGS`` halvings of [0, 1], so an edit and one redraw stay cheap; the choice depends
  on the call alone, and the two starts may differ in the last bits) and take ``_NEWTON_STEPS``
  Newton steps; a sample whose last step then exceeds ``_STEP_TOLERANCE`` (convergence is
  quadratic, so the error left is about its square) or that leaves [0, 1] takes up to
  ``_MORE_STEPS`` more on its own, and one still there is solved again by bisection, so the result
  is always the root in [0, 1] (measured against bisection: ≤ 2e-11 in value on random free
  handles).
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
  every other repeat mirrored in time. Periods are counted from the end key on the frame's side
  (Blender's fcm_cycles_time), so a frame a whole number of periods after the last key evaluates
  to the last key (shifted, for ``cycle-offset``) and one before the first key to the first key:
  at a cycle's jump, the limit from the keyed range's side, for derivatives too. A single key:
  every mode is constant except ``linear``, which follows the key's handle (a linear-interpolated
  single key stays constant, as in Blender).

Editing (all in place; each returns a ``core.edits.TrackEdit`` saying what it did: where every
old key went, which keys are new or changed, the keys it acted on and the frames whose values may
differ; each says what happens when keys meet):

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
  Blender's default). The record's ``targets`` is the inserted (or updated) key.
- ``move_keys`` keeps the keys sorted; a moved key landing within ``KEY_MERGE`` of an unmoved key
  replaces it (Blender and Maya merge such keys, the moved one wins). Handles move with keys.
- ``set_handle`` is the editor's drag. The handle is stored as given, as Blender stores it: only a
  handle on the wrong side of its key is moved onto the key's frame (value kept,
  ``core.handles.clamp_handle_frame`` without a neighbour). A handle reaching past the neighbouring
  key is kept; evaluation shortens a copy towards its key along its own direction
  (``correct_segment`` above), so the segment never runs backwards and the stored data, the
  handle's direction and the curve are Blender's. Auto, auto-clamped, natural and flat keys become
  ``aligned`` (Blender), linear (vector) keys become ``free`` (Blender turns a dragged vector
  handle free), ``aligned`` keeps the opposite handle collinear with its length
  (``core.handles.align_opposite``), ``free`` moves one handle only. ``set_handles`` makes the key
  free and applies the same own-side rule.
- ``set_keys`` sets any columns of several keys at once (the key tools of ``core.keytools`` edit
  through it): a new frame or value carries the key's handles unless they are given; keys are
  re-sorted and merge as in ``move_keys``.
- ``copy_keys``/``paste_keys``: frames relative to the first copied key, values as copied,
  handles relative to their key; pasting replaces keys within ``KEY_MERGE`` of a pasted frame.

The per-key columns are declared once, in ``KEY_COLUMNS``: construction, copies, comparisons, the
clipboard, edit records and the scene file all go through that table, so a new per-key attribute
is one entry there.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from core import validate
from core.curve import FloatArray, as_derivative_order
from core.easing import EASING_NAMES, ease_value, resolve_easing
from core.edits import EVERYWHERE, Span, TrackEdit
from core.handles import (
    EXTRAPOLATIONS,
    SMOOTHINGS,
    TANGENT_MODES,
    HandleCache,
    align_opposite,
    clamp_handle_frame,
    compute_handles,
    correct_segment,
)

__all__ = [
    "EXTRAPOLATIONS",
    "INTERPOLATIONS",
    "KEY_COLUMNS",
    "KEY_MERGE",
    "KEY_SNAP",
    "SMOOTHINGS",
    "TANGENT_MODES",
    "Key",
    "KeyClipboard",
    "KeyColumn",
    "Track",
    "TrackDelta",
    "TrackEdit",
    "evaluate_tracks",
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
_NEWTON_STEPS = 2  # from the table's guess the second step is ~1e-10 on auto handles
_MORE_STEPS = 4  # for the samples not converged after _NEWTON_STEPS, on their own
_REPEAT_RATIO = 4  # sorted blocks with this many samples per segment copy by np.repeat
_STEP_TOLERANCE = 1e-7  # a larger last Newton step sends the sample to bisection
_BISECTIONS = 64
_LINEAR_X = 1e-10  # x(u) counts as linear when it bends less than this times 1/|dy/du|
_BUCKET_STEPS = 8  # unsorted lookups: most forward steps before a binary search is cheaper
_BLOCK = 1 << 16  # samples per evaluation block: keeps the temporaries in cache
_MAX_SAMPLED_KEYS = 10_000_000  # Track.from_function: a typo in step should not exhaust memory
_LAZY_RATIO = 64  # samples per segment a call needs before it uses (and builds) the table
_GUESS_HALVINGS = 7  # without the table: halvings of [0, 1] that give Newton its first guess
_GUESS_CELLS = 2**_GUESS_HALVINGS
_GUESS_GRID = np.arange(1, _GUESS_CELLS, dtype=np.float64) / _GUESS_CELLS  # the points halved at
_GRID_GUESS_MOST = 16  # samples up to which _halve counts grid points instead of halving

IndexArray = NDArray[np.intp]
Columns = dict[str, NDArray[Any]]
_NO_ROWS: IndexArray = np.empty(0, dtype=np.intp)


@dataclass(frozen=True)
class KeyColumn:
    """One per-key attribute of a track, declared once for every path that copies or checks keys.

    ``name`` is the ``Track.from_keys`` keyword and the key in ``to_columns`` and in the scene
    file; ``field`` the attribute of ``Key``; ``attribute`` the Track property holding the column.
    ``kind``: "number" (one float per key), "handle" (a (frame, value) pair per key) or "name"
    (one of ``names`` per key, stored as its index). ``default`` is what a key takes when the
    column is not given (None: required, or computed for handles); ``at_least`` a lower bound.
    """

    name: str
    field: str
    attribute: str
    kind: str
    names: tuple[str, ...] = ()
    default: Any = None
    at_least: float | None = None

    def code(self, value: str) -> int:
        """The stored index of a name of a "name" column."""
        return self.names.index(value)


KEY_COLUMNS: tuple[KeyColumn, ...] = (
    KeyColumn("frames", "frame", "frames", "number"),
    KeyColumn("values", "value", "values", "number"),
    KeyColumn("left", "left", "left_handles", "handle"),
    KeyColumn("right", "right", "right_handles", "handle"),
    KeyColumn("tangent", "tangent", "tangents", "name", TANGENT_MODES, "auto-clamped"),
    KeyColumn("interpolation", "interpolation", "interpolations", "name", INTERPOLATIONS, "bezier"),
    KeyColumn("back", "back", "backs", "number", default=1.70158),
    KeyColumn("amplitude", "amplitude", "amplitudes", "number", default=0.8, at_least=0.0),
    KeyColumn("period", "period", "periods", "number", default=4.1),
)
"""Every per-key column of a track, in key order (``Key``'s fields follow it)."""

_COLUMN = {column.name: column for column in KEY_COLUMNS}
_PARAMETERS = tuple(c for c in KEY_COLUMNS if c.kind == "number" and c.default is not None)
_TANGENT = _COLUMN["tangent"]
_INTERPOLATION = _COLUMN["interpolation"]
_NATURAL_CODE = _TANGENT.code("natural")
_ALIGNED_CODE = _TANGENT.code("aligned")
_FREE_CODE = _TANGENT.code("free")
_LOCAL_MIN_KEYS = 64  # shorter tracks recompute their handles and tables whole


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


@dataclass(frozen=True, eq=False)
class KeyClipboard:
    """Copied keys: every ``KEY_COLUMNS`` column, frames relative to the first copied key and
    handles relative to their key (so a paste can put them anywhere)."""

    columns: Mapping[str, NDArray[Any]]

    def __len__(self) -> int:
        return int(self.columns["frames"].size)

    @property
    def offsets(self) -> tuple[float, ...]:
        """Each copied key's frame minus the first one's."""
        return tuple(self.columns["frames"].tolist())

    def column(self, name: str) -> tuple[Any, ...]:
        """One copied column as plain values (names for a "name" column)."""
        data = self.columns[name]
        column = _COLUMN[name]
        if column.kind == "name":
            return tuple(column.names[c] for c in data.tolist())
        if column.kind == "handle":
            return tuple(map(tuple, data.tolist()))
        return tuple(data.tolist())


@dataclass(frozen=True, eq=False)
class TrackDelta:
    """An edit of a track as data, enough to redo or undo it exactly: its ``TrackEdit``, the
    extrapolation and smoothing before and after, and the columns of only the keys it touched
    (before: the removed and changed keys; after: the added and changed ones). Far smaller than
    two copies of a long track, so an undo step of a drag on a million keys costs kilobytes
    (``Track.apply_delta``)."""

    record: TrackEdit
    extrapolation: tuple[tuple[str, str], tuple[str, str]]
    smoothing: tuple[str, str]
    before_rows: IndexArray
    before: Mapping[str, NDArray[Any]]
    after_rows: IndexArray
    after: Mapping[str, NDArray[Any]]

    @classmethod
    def between(cls, before: Track, after: Track, record: TrackEdit) -> TrackDelta:
        """The delta that takes ``before`` to ``after``, which ``record`` relates (its changed
        keys must cover every key whose columns differ: what a Track edit's record does)."""
        if record.old_count != len(before) or record.count != len(after):
            raise ValueError(
                f"record: relates {record.old_count} → {record.count} keys, the tracks have "
                f"{len(before)} → {len(after)}"
            )
        before._ensure()
        after._ensure()
        kept = record.index_map >= 0
        changed_old = np.flatnonzero(kept)[np.isin(record.index_map[kept], record.changed)]
        before_rows = np.union1d(np.flatnonzero(~kept), changed_old).astype(np.intp)
        after_rows = record.touched.astype(np.intp)
        return cls(
            record,
            (before.extrapolation, after.extrapolation),
            (before.smoothing, after.smoothing),
            before_rows,
            {name: data[before_rows] for name, data in before._columns.items()},
            after_rows,
            {name: data[after_rows] for name, data in after._columns.items()},
        )

    @property
    def nbytes(self) -> int:
        """Bytes the delta holds (its index map and touched rows)."""
        record = self.record
        arrays = [record.added, record.changed, record.targets, self.before_rows, self.after_rows]
        if record.mapping is not None:
            arrays.append(record.mapping)
        arrays += [*self.before.values(), *self.after.values()]
        return int(sum(array.nbytes for array in arrays))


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


@dataclass(frozen=True)
class _Local:
    """What a local edit leaves reusable (``Track._invalidate``): the keys whose columns may
    differ from the state before it (its own keys until the handles are computed, then also
    the neighbours whose handles were recomputed), and that state's tables, if built."""

    rows: IndexArray | None  # None: any key may differ (the frames may be compared)
    segments: _Segments | None


class _Segments:
    """Per-segment evaluation tables of a track, built once per edit."""

    _grid: _Grid | None
    _grid_built: bool

    def __init__(self, track: Track, before: _Segments | None = None) -> None:
        """The tables of the track's keys and computed handles; ``before``: the tables of an
        earlier state of it, whose bucket grid is kept if the key frames are the same."""
        self._fill(*_segment_columns(track))
        self._whole()
        if before is not None and before.same_frames(track._frames):
            self._grid, self._grid_built = before._grid, before._grid_built

    @classmethod
    def many(cls, tracks: Sequence[Track]) -> list[_Segments]:
        """``_Segments(track)`` of each track (of two keys or more), the arithmetic of all of
        them done at once on their segments side by side (each segment's alone: same bits)."""
        whole = cls.__new__(cls)
        whole._fill(*(np.concatenate(c) for c in zip(*map(_segment_columns, tracks), strict=True)))
        out = []
        low = 0
        for track in tracks:
            high = low + len(track) - 1
            piece = cls.__new__(cls)
            for name, value in vars(whole).items():
                setattr(piece, name, value[low:high])
            piece._whole()
            out.append(piece)
            low = high
        return out

    def _fill(
        self,
        x0: FloatArray,
        x1: FloatArray,
        v0: FloatArray,
        v1: FloatArray,
        code: NDArray[Any],
        back: FloatArray,
        amplitude: FloatArray,
        period: FloatArray,
        h0: FloatArray,
        h1: FloatArray,
    ) -> None:
        """The per-segment tables from the segments' key columns (``_segment_columns``)."""
        self.x0 = x0.copy()
        self.x1 = x1.copy()
        self.dx = self.x1 - self.x0
        self.inv_dx = 1.0 / self.dx
        self.v0 = v0.copy()
        self.v1 = v1.copy()
        self.dv = self.v1 - self.v0
        self.slope = self.dv * self.inv_dx
        self.code = code.astype(np.intp)
        self.back = back.copy()
        self.amplitude = amplitude.copy()
        self.period = period.copy()
        self._bezier(np.column_stack([self.x0, self.v0]), h0, h1)

    def _whole(self) -> None:
        """The fields of the whole track, not of one segment each (``_WHOLE_TABLES``)."""
        self.kinds = sorted(set(self.code.tolist()))
        self.cell_base = np.arange(self.x0.size, dtype=np.intp) * (_CELLS + 1)
        self.needs_solve = bool(np.any(self.solve))
        self.cells = np.empty(0, dtype=np.complex128)
        self.tabled = not self.needs_solve
        # The bucket grid serves unsorted lookups only: built when one first comes.
        self._grid = None
        self._grid_built = False

    @property
    def grid(self) -> _Grid | None:
        """The bucket grid of the key frames (``_bucket_grid``), built on first use."""
        if not self._grid_built:
            self._grid = _bucket_grid(np.append(self.x0, self.x1[-1:]))
            self._grid_built = True
        return self._grid

    def same_frames(self, frames: FloatArray) -> bool:
        """Whether ``frames`` are the key frames of these tables."""
        return bool(
            frames.size == self.x0.size + 1
            and frames[-1] == self.x1[-1]
            and np.array_equal(frames[:-1], self.x0)
        )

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

    def spliced(self, track: Track, rows: IndexArray) -> _Segments:
        """The tables of ``track``, which differs from the track of these tables only in the
        keys ``rows`` (same count, same order): the segments touching them built again, the
        others copied; each row is computed alone, so the bits are those of a whole build."""
        m = self.x0.size
        s0, s1 = max(int(rows[0]) - 1, 0), min(int(rows[-1]), m - 1)
        if m != len(track) - 1 or s1 < s0:
            return _Segments(track)
        part = Track()
        part._columns = {name: data[s0 : s1 + 2] for name, data in track._columns.items()}
        part._dirty = False
        fresh = _Segments(part)
        out = _Segments.__new__(_Segments)
        for name, value in vars(self).items():
            if name not in _WHOLE_TABLES and isinstance(value, np.ndarray):
                value = value.copy()
                value[s0 : s1 + 1] = getattr(fresh, name)
            setattr(out, name, value)
        out.kinds = np.unique(out.code).tolist()
        out.needs_solve = bool(np.any(out.solve))
        out.cells = np.empty(0, dtype=np.complex128)
        out.tabled = not out.needs_solve
        before = np.append(self.x0[s0 : s1 + 1], self.x1[s1])
        same = np.array_equal(track._frames[s0 : s1 + 2], before)
        out._grid, out._grid_built = (self._grid, self._grid_built) if same else (None, False)
        return out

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
        """u at s = j / _CELLS for the segments that need a solve, linear within each cell, and
        one more cell per segment for s = 1 (u = 1), so a lookup needs no clipping."""
        m = self.x0.size
        # Each cell's map u = alpha + beta·s as one complex alpha + i·beta: one gather, not two.
        self.cells = np.full(m * (_CELLS + 1), 1j)
        self.cells[_CELLS :: _CELLS + 1] = 1.0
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
        flat = (rows[:, np.newaxis] * (_CELLS + 1) + np.arange(_CELLS)).ravel()
        self.cells.real[flat] = alpha.ravel()
        self.cells.imag[flat] = beta.ravel()


_WHOLE_TABLES = frozenset(
    {"cells", "cell_base", "_grid", "_grid_built", "kinds", "needs_solve", "tabled"}
)
"""``_Segments`` fields of the whole track, not of one segment each (``spliced`` redoes them)."""


def _segment_columns(track: Track) -> tuple[NDArray[Any], ...]:
    """A track's key columns as seen by its segments (``_Segments._fill``'s arguments): frames,
    values, interpolation codes, easing parameters at each segment's ends, its two handles."""
    f, v = track._frames, track._values
    return (
        f[:-1],
        f[1:],
        v[:-1],
        v[1:],
        track._columns["interpolation"][:-1],
        track.backs[:-1],
        track.amplitudes[:-1],
        track.periods[:-1],
        track._right[:-1],
        track._left[1:],
    )


def _x_coefficients(a: Any, c: Any) -> tuple[Any, Any, Any]:
    """Power-basis (u³, u², u) coefficients of x(u) on [0, 1] with handle frames a and c there."""
    return 1.0 + 3.0 * (a - c), 3.0 * c - 6.0 * a, 3.0 * a


_Grid = tuple[float, IndexArray, int, FloatArray]


def _bucket_grid(f: FloatArray) -> _Grid | None:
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

    Mutable: the editing methods change the track in place, recompute its handles and return a
    ``TrackEdit``.
    """

    __slots__ = (
        "_bounds",
        "_columns",
        "_dirty",
        "_extrapolation",
        "_handle_cache",
        "_local",
        "_names",
        "_segments",
        "_smoothing",
    )

    def __init__(self) -> None:
        """An empty shell: build tracks with ``from_keys`` or ``from_columns``."""
        self._columns: Columns = {
            column.name: _frozen(_blank(column, 1), column) for column in KEY_COLUMNS
        }
        self._extrapolation: tuple[str, str] = ("constant", "constant")
        self._smoothing = "none"
        self._dirty = True
        self._segments: _Segments | None = None
        self._local: _Local | None = None
        self._names: dict[str, tuple[str, ...]] = {}
        self._handle_cache = HandleCache()  # shared by copies: it checks the frames it is given
        # bounds() of every key by (handles, samples), read-only; emptied by every change.
        self._bounds: dict[tuple[bool, int], FloatArray] = {}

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
        smoothing: str = "none",
    ) -> Track:
        """Build a track from key columns; each keyword but extrapolation and smoothing: one value
        or one per key.

        ``left``/``right`` are (k, 2) handles used by aligned and free keys (their rows of the other
        keys are ignored); without them those keys start from auto-clamped handles. ``smoothing``
        (``SMOOTHINGS``) is how the auto handles of the whole track are found: "none", Blender's
        classic auto handles, or "continuous-acceleration" (``core.handles``).
        """
        given = {
            "values": values,
            "interpolation": interpolation,
            "tangent": tangent,
            "back": back,
            "amplitude": amplitude,
            "period": period,
            "left": left,
            "right": right,
        }
        f = _as_frames(frames)
        k = f.size
        columns: Columns = {"frames": f}
        for column in KEY_COLUMNS[1:]:
            data = given[column.name]
            if data is not None:
                columns[column.name] = _checked(column, data, k)
        before, after = _as_extrapolation(extrapolation)
        validate.choice(smoothing, SMOOTHINGS, "smoothing")
        if "left" not in columns or "right" not in columns:
            # Only aligned/free keys keep stored handles; the others are computed on first use.
            zeros = np.zeros((k, 2))
            seed_left, seed_right = zeros, zeros.copy()
            modes = tuple(TANGENT_MODES[c] for c in columns["tangent"].tolist())
            if any(m in ("aligned", "free") for m in modes):
                seed = tuple("auto-clamped" if m in ("aligned", "free") else m for m in modes)
                names = tuple(INTERPOLATIONS[c] for c in columns["interpolation"].tolist())
                seed_left, seed_right = compute_handles(
                    f, columns["values"], seed, names, zeros, zeros, (before, after), smoothing
                )
            columns.setdefault("left", seed_left)
            columns.setdefault("right", seed_right)
        track = cls()
        track._extrapolation = (before, after)
        track._smoothing = str(smoothing)
        track._assign(columns)
        return track

    @classmethod
    def from_function(
        cls,
        function: Callable[[FloatArray], ArrayLike],
        first: float,
        last: float,
        step: float = 1.0,
        **options: Any,
    ) -> Track:
        """A track keyed from a function of the frame: keys at first, first + step, … ≤ last
        (last too when it is on the grid), values ``function(frames)`` (called once with the
        array of frames); linear between the keys unless ``options`` (``from_keys``'s) say else."""
        a = validate.finite(first, "first")
        b = validate.finite(last, "last")
        h = validate.positive(step, "step")
        if not a <= b:
            raise ValueError(f"last: expected last ≥ first, got {first!r}, {last!r}")
        count = math.floor((b - a) / h + 1e-9) + 1
        if count > _MAX_SAMPLED_KEYS:
            raise ValueError(
                f"step: {count} keys from {a:g} to {b:g} (at most {_MAX_SAMPLED_KEYS})"
            )
        frames = a + h * np.arange(count, dtype=np.float64)
        values = np.asarray(function(frames.copy()), dtype=np.float64)
        if values.shape != frames.shape:
            values = np.broadcast_to(values, frames.shape) if values.ndim == 0 else values
        if values.shape != frames.shape:
            raise ValueError(
                f"function: gave shape {values.shape} for {count} frames (expected one value each)"
            )
        options.setdefault("interpolation", "linear")
        options.setdefault("tangent", "linear")
        return cls.from_keys(frames, values, **options)

    @classmethod
    def from_columns(cls, columns: Mapping[str, Any]) -> Track:
        """Build a track from ``to_columns()`` output (plain lists, as the JSON layer has them)."""
        if not isinstance(columns, Mapping):
            raise ValueError(f"columns: expected a mapping, got {type(columns).__name__}")
        allowed = (*_COLUMN, "extrapolation", "smoothing")
        unknown = sorted(set(columns) - set(allowed))
        if unknown:
            raise ValueError(f"columns: unknown column {unknown[0]!r} (expected {allowed})")
        for name in ("frames", "values"):
            if name not in columns:
                raise ValueError(f"columns: missing {name!r}")
        optional = {name: columns[name] for name in allowed[2:] if name in columns}
        return cls.from_keys(columns["frames"], columns["values"], **optional)

    def to_columns(self) -> dict[str, Any]:
        """Return the track as plain lists (floats exact): the inverse of ``from_columns``."""
        self._ensure()
        out: dict[str, Any] = {}
        for column in KEY_COLUMNS:
            data = self._columns[column.name]
            if column.kind == "name":
                out[column.name] = list(self._names_of(column))
            else:
                out[column.name] = data.tolist()
        out["extrapolation"] = list(self._extrapolation)
        out["smoothing"] = self._smoothing
        return out

    def restore(self, other: Track) -> TrackEdit:
        """Make this track, in place, an independent copy of ``other`` (undo restores snapshots
        this way, so whoever holds this track object sees the restored keys)."""
        count = len(self)
        fresh = other.copy()
        for name in Track.__slots__:
            setattr(self, name, getattr(fresh, name))
        return TrackEdit.replaced(count, len(self))

    def apply_delta(self, delta: TrackDelta, forward: bool = True) -> TrackEdit:
        """Redo (forward) or undo a ``TrackDelta`` in place: this track must be in the delta's
        before-state (after-state to undo); the result is that state exactly."""
        record = delta.record if forward else delta.record.inverse()
        rows, values = (
            (delta.after_rows, delta.after) if forward else (delta.before_rows, delta.before)
        )
        expected = record.old_count
        if len(self) != expected:
            raise ValueError(f"delta: expects a track of {expected} keys, this one has {len(self)}")
        self._ensure()
        kept = np.flatnonzero(record.index_map >= 0)
        columns: Columns = {}
        for name, data in self._columns.items():
            out = np.empty((record.count, *data.shape[1:]), dtype=data.dtype)
            out[record.index_map[kept]] = data[kept]
            out[rows] = values[name]
            out.flags.writeable = False
            columns[name] = out
        self._columns = columns
        self._names = {}
        self._extrapolation = delta.extrapolation[1 if forward else 0]
        self._smoothing = delta.smoothing[1 if forward else 0]
        self._segments = None
        self._local = None
        self._bounds = {}
        self._dirty = False  # the stored handles are the computed ones of that state
        return record

    def shaping_handles(self) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
        """Masks (left, right) of the handles that shape the curve: Bézier segments' handles and
        an end key's outer handle where it extrapolates linearly along it (editors draw these)."""
        return _shaping_handles(self._columns["interpolation"], self._extrapolation)

    def copy(self) -> Track:
        """Return an independent (deep) copy; handles not yet computed are left for each copy
        to compute when first needed (a fresh scene's snapshot costs no handle solve)."""
        other = Track()
        other._extrapolation = self._extrapolation
        other._smoothing = self._smoothing
        # Columns are read-only and replaced, never mutated, by edits: share them, and the tables
        # and name tuples that depend only on them.
        other._columns = dict(self._columns)
        other._names = dict(self._names)
        other._dirty = self._dirty
        other._segments = self._segments
        other._local = self._local
        other._handle_cache = self._handle_cache
        other._bounds = dict(self._bounds)  # read-only corners of the same keys
        return other

    def __deepcopy__(self, memo: dict[int, Any]) -> Track:
        """``copy()``: a scene object's snapshot copies its tracks without walking their caches."""
        other = self.copy()
        memo[id(self)] = other
        return other

    # --- reading -----------------------------------------------------------------------------

    def __len__(self) -> int:
        return int(self._columns["frames"].size)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Track):
            return NotImplemented
        self._ensure()
        other._ensure()
        same = self._extrapolation == other._extrapolation and self._smoothing == other._smoothing
        return same and all(
            np.array_equal(self._columns[name], other._columns[name]) for name in _COLUMN
        )

    __hash__ = None  # type: ignore[assignment]  # mutable

    def __repr__(self) -> str:
        first, last = self.frame_range
        return (
            f"Track(keys={len(self)}, frame_range=({first:g}, {last:g}), "
            f"extrapolation={self._extrapolation}"
            + ("" if self._smoothing == "none" else f", smoothing={self._smoothing!r}")
            + ")"
        )

    @property
    def keys(self) -> Sequence[Key]:
        """The keys after handle computation, as a read-only sequence of ``Key``."""
        return _KeysView(self)

    @property
    def frames(self) -> FloatArray:
        """Key frames, strictly increasing: read-only (k,)."""
        return self._columns["frames"]

    @property
    def values(self) -> FloatArray:
        """Key values: read-only (k,)."""
        return self._columns["values"]

    @property
    def left_handles(self) -> FloatArray:
        """Left (incoming) handles as (frame, value), after computation: read-only (k, 2)."""
        self._ensure()
        return self._columns["left"]

    @property
    def right_handles(self) -> FloatArray:
        """Right (outgoing) handles as (frame, value), after computation: read-only (k, 2)."""
        self._ensure()
        return self._columns["right"]

    @property
    def tangents(self) -> tuple[str, ...]:
        """Tangent mode of each key (``TANGENT_MODES``)."""
        return self._names_of(_TANGENT)

    @property
    def interpolations(self) -> tuple[str, ...]:
        """Interpolation of the segment starting at each key (``INTERPOLATIONS``)."""
        return self._names_of(_INTERPOLATION)

    @property
    def backs(self) -> FloatArray:
        """Back-easing overshoot of each key: read-only (k,)."""
        return self._columns["back"]

    @property
    def amplitudes(self) -> FloatArray:
        """Elastic amplitude of each key: read-only (k,)."""
        return self._columns["amplitude"]

    @property
    def periods(self) -> FloatArray:
        """Elastic period of each key, in frames: read-only (k,)."""
        return self._columns["period"]

    def column(self, name: str) -> NDArray[Any]:
        """The stored column of ``KEY_COLUMNS`` called name (a "name" column as its indices into
        the column's names), handles computed: read-only."""
        if name not in _COLUMN:
            raise ValueError(f"name: expected one of {', '.join(_COLUMN)}, got {name!r}")
        self._ensure()
        return self._columns[name]

    def stored_columns(self) -> tuple[dict[str, NDArray[Any]], bool]:
        """Every column as held now, read-only, without computing handles, and whether the handle
        columns are the computed ones. When not, only the aligned and free keys' handle rows mean
        anything, and ``from_keys`` of these columns rebuilds the track (a writer on another
        thread can take them without solving handles first)."""
        return dict(self._columns), not self._dirty

    @property
    def extrapolation(self) -> tuple[str, str]:
        """(before, after) extrapolation modes (``EXTRAPOLATIONS``)."""
        return self._extrapolation

    @extrapolation.setter
    def extrapolation(self, value: str | Sequence[str]) -> None:
        self.set_extrapolation(*_as_extrapolation(value))

    def set_extrapolation(self, before: str, after: str | None = None) -> TrackEdit:
        """Set the extrapolation before the first and after the last key (one name: both sides)."""
        pair = _as_extrapolation(before if after is None else (before, after))
        start = self._start()
        self._extrapolation = pair
        self._invalidate()
        return self._record(start, np.arange(len(self)), ())

    @property
    def smoothing(self) -> str:
        """How the auto handles are found (``SMOOTHINGS``): "none" or "continuous-acceleration"."""
        return self._smoothing

    @smoothing.setter
    def smoothing(self, value: str) -> None:
        self.set_smoothing(value)

    def set_smoothing(self, name: str) -> TrackEdit:
        """Set the auto-handle smoothing of the whole track (``SMOOTHINGS``)."""
        validate.choice(name, SMOOTHINGS, "name")
        start = self._start()
        self._smoothing = str(name)
        self._invalidate()
        return self._record(start, np.arange(len(self)), ())

    @property
    def frame_range(self) -> tuple[float, float]:
        """(first key frame, last key frame)."""
        frames = self._columns["frames"]
        return float(frames[0]), float(frames[-1])

    def bounds(
        self, keys: int | Iterable[int] | None = None, handles: bool = True, samples: int = 512
    ) -> FloatArray:
        """(2, 2) lower and upper (frame, value) corners of what an editor frames.

        keys None: every key and the curve between the first and last key (easing overshoots
        included, from ``samples`` evaluations); else just those keys. With ``handles``, the
        chosen keys' shaping handles too (``shaping_handles``). The corners of every key are
        remembered until the track changes (a copy keeps them: its keys are the same).
        """
        whole = (bool(handles), max(int(samples), 2)) if keys is None else None
        if whole is not None and whole in self._bounds:
            return self._bounds[whole].copy()
        self._ensure()
        frames, values = self._columns["frames"], self._columns["values"]
        rows = np.arange(len(self)) if keys is None else self._indices(keys)
        xs, ys = [frames[rows]], [values[rows]]
        if handles:
            left, right = self.shaping_handles()
            for side, shaping in (("left", left), ("right", right)):
                points = self._columns[side][rows[shaping[rows]]]
                xs.append(points[:, 0])
                ys.append(points[:, 1])
        if keys is None and frames.size > 1:
            t = np.linspace(frames[0], frames[-1], max(int(samples), 2))
            xs.append(t)
            ys.append(self._evaluate(t, 0))
        # one-dimensional reductions: a min over axis 0 of (N, 2) rows is several times slower
        low = [min(float(a.min()) for a in axis if a.size) for axis in (xs, ys)]
        high = [max(float(a.max()) for a in axis if a.size) for axis in (xs, ys)]
        corners = np.array([low, high])
        if whole is not None:
            self._bounds[whole] = _frozen(corners)
        return corners

    # The columns under the names the evaluation code reads them by.
    @property
    def _frames(self) -> FloatArray:
        return self._columns["frames"]

    @property
    def _values(self) -> FloatArray:
        return self._columns["values"]

    @property
    def _left(self) -> FloatArray:
        return self._columns["left"]

    @property
    def _right(self) -> FloatArray:
        return self._columns["right"]

    @property
    def _tangents(self) -> tuple[str, ...]:
        return self._names_of(_TANGENT)

    @property
    def _interpolations(self) -> tuple[str, ...]:
        return self._names_of(_INTERPOLATION)

    def _names_of(self, column: KeyColumn) -> tuple[str, ...]:
        names = self._names.get(column.name)
        if names is None:
            names = tuple(map(column.names.__getitem__, self._columns[column.name].tolist()))
            self._names[column.name] = names
        return names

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
        t, scalar, sorted_, low, high = _as_query(frames)
        self._ensure()
        out = self._evaluate(t, order, sorted_, low, high)
        return float(out[0]) if scalar else out

    def _evaluate(
        self,
        t: FloatArray,
        n: int,
        sorted_: bool | None = None,
        low: float | None = None,
        high: float | None = None,
    ) -> FloatArray:
        """Evaluate finite frames (their order and range, if known, skip those passes)."""
        if t.size == 0:
            return np.empty(0)
        first, last = self.frame_range
        if sorted_ is None:
            sorted_ = _is_sorted(t)
        if low is None or high is None:
            low, high = (t[0], t[-1]) if sorted_ else (t.min(), t.max())
        if low >= first and high <= last:
            return self._inside(t, n, sorted_=sorted_)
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
            return self._cycle(t, n, mode, side)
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

    def _cycle_map(
        self, t: FloatArray, mode: str, side: int
    ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_] | None]:
        """Frames outside the keyed range (on one side) → the frames inside it they repeat, how
        many periods away they are, and (oscillate) which repeats run backwards (``_cycle``)."""
        first, last = self.frame_range
        span = last - first
        flip = None
        if side == 0:
            count, offset = np.divmod(t - first, span)
            if mode == "oscillate":
                flip = np.mod(count, 2.0) != 0.0
                local = np.where(flip, last - offset, first + offset)
            else:
                local = first + offset
            repeats = count
        else:
            count, offset = np.divmod(t - last, span)
            at_end = offset == 0.0
            if mode == "oscillate":
                backwards = np.mod(count, 2.0) == 0.0
                local = np.where(backwards, last - offset, first + offset)
                flip = backwards != at_end  # at a boundary: the repeat that ends there
            else:
                local = np.where(at_end, last, first + offset)
            repeats = count + ~at_end
        np.clip(local, first, last, out=local)
        return local, repeats, flip

    def cycle_key(self, frame: float, value: float | None = None) -> tuple[float, float | None]:
        """Where a key for frame goes so it shows at frame: in a cyclic repeat (extrapolation
        cycle, cycle-offset or oscillate on that side) the frame inside the keyed range that
        repeat shows, with value less the repeat's offset (cycle-offset); else frame and value
        as given. Keying a cycled channel so keeps its cycle (Blender's cycle-aware keying)."""
        f = validate.finite(frame, "frame")
        first, last = self.frame_range
        side = 0 if f < first else 1 if f > last else None
        if side is None or last <= first or self._extrapolation[side] not in _CYCLES:
            return f, value
        mode = self._extrapolation[side]
        local, repeats, _ = self._cycle_map(np.array([f]), mode, side)
        if value is not None and mode == "cycle-offset":
            value = float(value - repeats[0] * (self._values[-1] - self._values[0]))
        return float(local[0]), value

    def _cycle(self, t: FloatArray, n: int, mode: str, side: int) -> FloatArray:
        """Repeats of the keyed range (Blender's fcm_cycles_time): periods are counted from the
        end key on the side of t, so a frame a whole number of periods past the last key is the
        last key (before the first: the first key), the limit from the keyed range's side."""
        local, repeats, flip = self._cycle_map(t, mode, side)
        out = self._inside(local, n)
        if mode == "cycle-offset" and n == 0:
            out += repeats * (self._values[-1] - self._values[0])
        elif mode == "oscillate" and n == 1 and flip is not None:
            out[flip] *= -1.0
        return out

    def _inside(
        self, t: FloatArray, n: int, snap: bool = True, sorted_: bool | None = None
    ) -> FloatArray:
        """Evaluate frames within [first, last] key (any order; ``sorted_`` if known)."""
        k = len(self)
        if k == 1:
            if n == 0:
                return np.full_like(t, self._values[0])
            slope = self._extrapolation_slope(1) if self._extrapolation[1] == "linear" else 0.0
            return np.full_like(t, slope if n == 1 else 0.0)
        segments = self._tables()
        out = np.empty_like(t)
        if sorted_ is None:
            sorted_ = _is_sorted(t)
        rows = self._segment_rows(t, sorted_)
        if len(segments.kinds) == 1:
            self._kind(segments, segments.kinds[0], t, rows, n, out)
        else:
            seg = rows.index()
            codes = segments.code[seg]
            for kind in segments.kinds:
                chosen = np.flatnonzero(codes == kind)
                if chosen.size:
                    part = np.empty(chosen.size)
                    self._kind(segments, kind, t[chosen], _Rows(seg[chosen], sorted_), n, part)
                    out[chosen] = part
        if snap and n == 0:
            self._snap(t, rows, sorted_, out)
        return out

    def _segment_rows(self, t: FloatArray, sorted_: bool) -> _Rows:
        """The segment of each frame: for sorted frames, where each segment's frames start
        (unless they are few on many keys: then a search per frame, as unsorted ones)."""
        if sorted_ and 4 * t.size >= len(self):
            starts = np.empty(len(self), dtype=np.intp)
            starts[0] = 0
            starts[1:-1] = np.searchsorted(t, self._frames[1:-1], side="left")
            starts[-1] = t.size
            return _Rows(None, True, starts)
        if sorted_:
            seg = np.searchsorted(self._frames[1:-1], t, side="right")
            return _Rows(seg, True)
        return _Rows(self._segment_index(t), False)

    def _segment_index(self, t: FloatArray) -> IndexArray:
        """The segment of each frame (unsorted frames)."""
        f = self._frames
        m = f.size - 1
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

    def _snap(self, t: FloatArray, rows: _Rows, sorted_: bool, out: FloatArray) -> None:
        """Frames within KEY_SNAP of a key take its value exactly (the nearest key's)."""
        f, v = self._frames, self._values
        if sorted_ and 4 * t.size < f.size:
            # Few samples on many keys: per sample, the two keys around it (the same windows).
            k = f.size
            above = np.searchsorted(f, t)
            for j in (np.minimum(above, k - 1), np.maximum(above - 1, 0)):
                key = f[j]
                previous = np.where(j > 0, f[np.maximum(j - 1, 0)], -np.inf)
                following = np.where(j < k - 1, f[np.minimum(j + 1, k - 1)], np.inf)
                low = np.maximum(key - KEY_SNAP, np.where(j > 0, 0.5 * (key + previous), -np.inf))
                high = np.minimum(
                    key + KEY_SNAP, np.where(j < k - 1, 0.5 * (following + key), np.inf)
                )
                close = np.flatnonzero((t > low) & (t < high))
                out[close] = v[j[close]]
            return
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
        seg = rows.index()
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
        rows: _Rows,
        n: int,
        out: FloatArray,
    ) -> None:
        """Evaluate samples of one interpolation kind into out."""
        if kind == _CONSTANT:
            if n == 0:
                out[:] = rows.gather()(segments.v0)
            else:
                out.fill(0.0)
        elif kind == _LINEAR:
            gather = rows.gather()
            if n == 0:
                np.subtract(t, gather(segments.x0), out=out)
                out *= gather(segments.slope)
                out += gather(segments.v0)
            elif n == 1:
                out[:] = gather(segments.slope)
            else:
                out.fill(0.0)
        elif kind == _BEZIER:
            _bezier(segments, t, rows, n, out)
        else:
            seg = rows.index()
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
    ) -> TrackEdit:
        """Set key i's handles (either or both) and make them free; each is kept on its own side of
        the key like a drag."""
        index = self._index(i, "i")
        start = self._start()
        new_left, new_right = self._left.copy(), self._right.copy()
        if left is not None:
            new_left[index] = self._limited(index, "left", left, "left")
        if right is not None:
            new_right[index] = self._limited(index, "right", right, "right")
        modes = self._columns["tangent"].copy()
        modes[index] = _TANGENT.code("free")
        self._replace(left=new_left, right=new_right, tangent=modes)
        return self._record(start, np.arange(len(self)), [index])

    def set_handle(self, i: int, side: str, point: ArrayLike) -> TrackEdit:
        """Drag one handle of key i to point (module doc: limits and mode changes, as Blender)."""
        index = self._index(i, "i")
        validate.choice(side, ("left", "right"), "side")
        start = self._start()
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
        modes = self._columns["tangent"].copy()
        modes[index] = _TANGENT.code(mode)
        self._replace(left=new_left, right=new_right, tangent=modes)
        return self._record(start, np.arange(len(self)), [index])

    def insert_key(self, frame: float, value: float | None = None) -> TrackEdit:
        """Add a key at frame (on the curve, keeping its shape, if value is None).

        A key already within ``KEY_MERGE`` of frame is updated (its value set) instead. The
        record's ``targets`` holds the inserted or updated key's index.
        """
        f = validate.finite(frame, "frame")
        v = None if value is None else validate.finite(value, "value")
        start = self._start()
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
            return self._record(start, np.arange(k), [nearest])
        at = int(np.searchsorted(frames, f))
        inside = 0 < at < k
        source = at - 1 if at > 0 else 0
        neighbour = self._tangents[source]
        mode = neighbour if neighbour in _COMPUTED else "auto-clamped"
        if not inside or v is not None:
            if v is None:
                v = float(self._evaluate(np.array([f]), 0)[0])
            self._insert_plain(at, f, v, mode, source)
        elif self._interpolations[at - 1] == "bezier":
            self._insert_split(at - 1, f)
        else:
            v = float(self._inside(np.array([f]), 0, snap=False)[0])
            self._insert_kept(at, f, v, mode, (self._left, self._right), None)
        shifted = np.arange(k)
        shifted[at:] += 1
        return self._record(start, shifted, [at])

    def delete_keys(self, indices: int | Iterable[int]) -> TrackEdit:
        """Remove keys (a track keeps at least one)."""
        chosen = self._indices(indices)
        if chosen.size == len(self):
            raise ValueError("indices: cannot delete every key (a track keeps at least one)")
        start = self._start()
        keep = np.ones(len(self), dtype=bool)
        keep[chosen] = False
        rows = np.flatnonzero(keep)
        self._select(rows)
        index_map = np.full(keep.size, -1, dtype=np.intp)
        index_map[rows] = np.arange(rows.size)
        return self._record(start, index_map, ())

    def move_keys(self, indices: int | Iterable[int], dframe: float, dvalue: float) -> TrackEdit:
        """Shift keys by (dframe, dvalue), handles with them; ``targets`` are the moved keys.

        Keys stay sorted; a moved key landing within ``KEY_MERGE`` of an unmoved key replaces it.
        """
        chosen = self._indices(indices)
        df = validate.finite(dframe, "dframe")
        dv = validate.finite(dvalue, "dvalue")
        start = self._start()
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
        if rows.size == keep.size and bool(np.all(np.diff(frames) > 0.0)):
            # Every key kept, in order: the other columns stay shared, only the moved keys
            # changed (handles and tables are then redone next to them alone).
            order = rows
            columns = dict(self._columns)
            if df != 0.0:
                columns["frames"] = frames
            columns.update(values=values, left=left, right=right)
            self._assign(columns, chosen)
        else:
            order = rows[np.argsort(frames[rows], kind="stable")]
            if np.any(np.diff(frames[order]) <= 0.0):
                raise ValueError(f"dframe: moving by {df!r} makes keys share a frame")
            columns = {name: data[order] for name, data in self._columns.items()}
            columns.update(
                frames=frames[order], values=values[order], left=left[order], right=right[order]
            )
            self._assign(columns)
        index_map = np.full(len(moved), -1, dtype=np.intp)
        index_map[order] = np.arange(order.size)
        return self._record(start, index_map, index_map[chosen])

    def set_keys(self, indices: int | Iterable[int], **columns: Any) -> TrackEdit:
        """Set ``KEY_COLUMNS`` columns of several keys at once (one entry per key, or one for all);
        ``targets`` are the given keys.

        A new frame or value carries the key's handles with it (as ``move_keys``) unless that
        handle is given too. Keys are re-sorted by frame; a changed key landing within
        ``KEY_MERGE`` of an unchanged key replaces it, two changed keys may not meet.
        """
        chosen = self._indices(indices)
        unknown = sorted(set(columns) - set(_COLUMN))
        if unknown:
            raise ValueError(f"{unknown[0]}: not a key column (expected {', '.join(_COLUMN)})")
        count = chosen.size
        given: Columns = {}
        for name, data in columns.items():
            column = _COLUMN[name]
            if column.kind == "number" and np.ndim(data) == 0:
                data = np.full(count, data)
            elif column.kind == "handle" and np.shape(data) == (2,):
                data = np.tile(np.asarray(data, dtype=np.float64), (count, 1))
            given[name] = _checked(column, data, count)
        start = self._start()
        out: Columns = {}
        for name, data in self._columns.items():
            if name in given:
                out[name] = data.copy()
                out[name][chosen] = given[name]
        # Only stored handles carry a shift: computed ones are computed again (same bits).
        tangent = out.get("tangent", self._columns["tangent"])[chosen]
        carried = (tangent == _ALIGNED_CODE) | (tangent == _FREE_CODE)
        if "frames" in given:
            carried[:] = True  # (handles must follow keys that are re-sorted or merged)
        rows = chosen[carried]
        shift = np.zeros((rows.size, 2))
        for axis, name in enumerate(("frames", "values")):
            if name in given:
                shift[:, axis] = given[name][carried] - self._columns[name][rows]
        for side in ("left", "right"):
            if side not in given and rows.size and np.any(shift):
                out[side] = self._columns[side].copy()
                out[side][rows] += shift
        merged = {**self._columns, **out}
        k = len(self)
        if "frames" not in given:
            self._assign(merged, chosen)
            return self._record(start, np.arange(k), chosen)
        frames = merged["frames"]
        moved = np.zeros(k, dtype=bool)
        moved[chosen] = True
        moved_frames = np.sort(frames[moved])
        if np.any(np.diff(moved_frames) <= KEY_MERGE):
            raise ValueError("frames: two of the given keys would share a frame")
        keep = moved.copy()
        unmoved = np.flatnonzero(~moved)
        near = np.searchsorted(moved_frames, frames[unmoved])
        below = moved_frames[np.clip(near - 1, 0, count - 1)]
        above = moved_frames[np.clip(near, 0, count - 1)]
        gap = np.minimum(np.abs(frames[unmoved] - below), np.abs(frames[unmoved] - above))
        keep[unmoved[gap > KEY_MERGE]] = True
        rows = np.flatnonzero(keep)
        order = rows[np.argsort(frames[rows], kind="stable")]
        self._assign({name: data[order] for name, data in merged.items()})
        index_map = np.full(k, -1, dtype=np.intp)
        index_map[order] = np.arange(order.size)
        return self._record(start, index_map, index_map[chosen])

    def set_interpolation(self, indices: int | Iterable[int], name: str) -> TrackEdit:
        """Set the interpolation of the segments starting at the given keys."""
        chosen = self._indices(indices)
        validate.choice(name, INTERPOLATIONS, "name")
        start = self._start()
        codes = self._columns["interpolation"].copy()
        codes[chosen] = _INTERPOLATION.code(name)
        self._replace(interpolation=codes)
        return self._record(start, np.arange(len(self)), chosen)

    def set_tangent(self, indices: int | Iterable[int], mode: str) -> TrackEdit:
        """Set the tangent mode of keys; aligned and free start from the current handles.

        Switching to ``aligned`` turns a right handle that is not collinear with the left one onto
        the left one's line, its length kept.
        """
        chosen = self._indices(indices)
        validate.choice(mode, TANGENT_MODES, "mode")
        start = self._start()
        codes = self._columns["tangent"].copy()
        right = self._right.copy()
        codes[chosen] = _TANGENT.code(mode)
        if mode == "aligned":
            for j in chosen:
                key = np.array([self._frames[j], self._values[j]])
                if not _collinear(self._left[j], key, right[j]):
                    right[j] = align_opposite(key, self._left[j], right[j])
        self._replace(right=right, tangent=codes)
        return self._record(start, np.arange(len(self)), chosen)

    def set_parameters(self, indices: int | Iterable[int], **parameters: float) -> TrackEdit:
        """Set easing parameters (``back``, ``amplitude``, ``period``) of the given keys."""
        chosen = self._indices(indices)
        allowed = {column.name: column for column in _PARAMETERS}
        changed: Columns = {}
        for name, value in parameters.items():
            if name not in allowed:
                raise ValueError(f"{name}: not an easing parameter (expected {', '.join(allowed)})")
            number = validate.finite(value, name)
            bound = allowed[name].at_least
            if bound is not None and number < bound:
                raise ValueError(f"{name}: expected a number ≥ {bound:g}, got {value!r}")
            column = self._columns[name].copy()
            column[chosen] = number
            changed[name] = column
        start = self._start()
        self._replace(**changed)
        return self._record(start, np.arange(len(self)), chosen)

    def copy_keys(self, indices: int | Iterable[int]) -> KeyClipboard:
        """Copy keys: every column, frames relative to the first, handles relative to their key."""
        chosen = self._indices(indices)
        self._ensure()
        columns = {name: data[chosen] for name, data in self._columns.items()}
        points = np.column_stack([columns["frames"], columns["values"]])
        columns["left"] = columns["left"] - points
        columns["right"] = columns["right"] - points
        columns["frames"] = columns["frames"] - columns["frames"][0]
        for data in columns.values():
            data.flags.writeable = False
        return KeyClipboard(columns)

    def paste_keys(self, clipboard: KeyClipboard, frame: float) -> TrackEdit:
        """Paste copied keys with the first at frame; ``targets`` are the pasted keys.

        Existing keys within ``KEY_MERGE`` of a pasted frame are replaced.
        """
        if not isinstance(clipboard, KeyClipboard):
            raise ValueError(f"clipboard: expected a KeyClipboard, got {type(clipboard).__name__}")
        f = validate.finite(frame, "frame")
        start = self._start()
        k = len(self)
        if len(clipboard) == 0:
            return self._record(start, np.arange(k), ())
        pasted = dict(clipboard.columns)
        pasted["frames"] = f + pasted["frames"]
        if not np.all(np.isfinite(pasted["frames"])) or np.any(np.diff(pasted["frames"]) <= 0.0):
            raise ValueError(f"frame: pasting at {f!r} does not give distinct finite frames")
        points = np.column_stack([pasted["frames"], pasted["values"]])
        pasted["left"] = points + pasted["left"]
        pasted["right"] = points + pasted["right"]
        frames = pasted["frames"]
        near = np.searchsorted(frames, self._frames)
        below = frames[np.clip(near - 1, 0, frames.size - 1)]
        above = frames[np.clip(near, 0, frames.size - 1)]
        gap = np.minimum(np.abs(self._frames - below), np.abs(self._frames - above))
        keep = np.flatnonzero(gap > KEY_MERGE)
        joined = np.concatenate([self._frames[keep], frames])
        order = np.argsort(joined, kind="stable")
        if np.any(np.diff(joined[order]) <= 0.0):
            raise ValueError(f"frame: pasting at {f!r} makes keys share a frame")
        columns = {
            name: np.concatenate([data[keep], pasted[name]])[order]
            for name, data in self._columns.items()
        }
        self._assign(columns)
        position = np.empty(order.size, dtype=np.intp)
        position[order] = np.arange(order.size)
        index_map = np.full(k, -1, dtype=np.intp)
        index_map[keep] = position[: keep.size]
        return self._record(start, index_map, position[keep.size :])

    # --- internals ---------------------------------------------------------------------------

    def _key(self, i: int) -> Key:
        self._ensure()
        fields: dict[str, Any] = {}
        for column in KEY_COLUMNS:
            item = self._columns[column.name][i]
            if column.kind == "name":
                fields[column.field] = column.names[int(item)]
            elif column.kind == "handle":
                fields[column.field] = (float(item[0]), float(item[1]))
            else:
                fields[column.field] = float(item)
        return Key(**fields)

    def _assign(self, columns: Mapping[str, ArrayLike], changed: IndexArray | None = None) -> None:
        """Replace every column (fresh read-only copies) and mark the handles for recomputation.

        ``changed``: the only keys whose columns differ (same keys, same order): the handles and
        tables are then recomputed next to them alone where that gives the same bits (``_Local``).
        """
        current = self._columns
        # (a column passed back as it is was checked when it came in)
        if columns["frames"] is not current.get("frames"):
            validate.bounded(columns["frames"], "frames", validate.MAX_FRAME, "the frames")
        for name in ("values", "left", "right"):
            if columns[name] is not current.get(name):
                validate.bounded(columns[name], name, validate.MAX_MAGNITUDE, "the values")
        # A column passed back unchanged stays shared (its record then skips comparing it).
        self._columns = {
            column.name: current[column.name]
            if columns[column.name] is current.get(column.name)
            else _frozen(columns[column.name], column)
            for column in KEY_COLUMNS
        }
        self._names = {}
        self._invalidate(changed)

    def _replace(self, **columns: Any) -> None:
        """_assign with some columns changed and the others kept."""
        current: dict[str, Any] = dict(self._columns)
        current.update(columns)
        self._assign(current)

    def _select(self, rows: IndexArray) -> None:
        self._assign({name: data[rows] for name, data in self._columns.items()})

    def _invalidate(self, changed: IndexArray | None = None) -> None:
        """Mark handles and tables stale; with ``changed`` (the keys an edit changed, the others
        as they were), keep what the next recomputation needs to redo only their neighbourhood."""
        local = None
        if changed is not None and changed.size:
            if not self._dirty:
                local = _Local(changed, self._segments)
            elif self._local is not None:  # a second edit before the handles were computed
                rows = self._local.rows
                merged = None if rows is None else np.union1d(rows, changed)
                local = _Local(merged, self._local.segments)
        self._local = local
        self._dirty = True
        self._segments = None
        self._bounds = {}

    def _ensure(self) -> None:
        """Recompute the handles of the computed tangent modes if the keys changed."""
        if not self._dirty:
            return
        local = self._local
        if local is not None and local.rows is not None and self._local_handles(local.rows):
            return
        if local is not None:  # handles anywhere may change: the tables are built whole
            self._local = _Local(None, local.segments)
        # The stored codes (``_TANGENT`` indexes TANGENT_MODES): no names made and read back.
        left, right = compute_handles(
            self._frames,
            self._values,
            self._columns["tangent"],
            self._columns["interpolation"] == _INTERPOLATION.code("bezier"),
            self._left,
            self._right,
            self._extrapolation,
            self._smoothing,
            self._handle_cache,
        )
        self._columns["left"] = _frozen(left)
        self._columns["right"] = _frozen(right)
        self._dirty = False

    def _local_handles(self, rows: IndexArray) -> bool:
        """Recompute only the handles that keys ``rows`` can reach (theirs and their neighbours'),
        from a window two keys wider, if every key's handles depend on its neighbours alone (no
        natural runs, no smoothing, no wrap through cycles); False where they may not."""
        k = len(self)
        lo, hi = int(rows[0]) - 2, int(rows[-1]) + 2
        if (
            k < _LOCAL_MIN_KEYS
            or hi - lo > k // 4
            or self._smoothing != "none"
            or any(m in _CYCLES for m in self._extrapolation)
            or bool(np.any(self._columns["tangent"] == _NATURAL_CODE))
        ):
            return False
        lo, hi = max(lo, 0), min(hi, k - 1)
        window = slice(lo, hi + 1)
        left, right = compute_handles(
            self._frames[window],
            self._values[window],
            self._columns["tangent"][window],
            self._columns["interpolation"][window] == _INTERPOLATION.code("bezier"),
            self._left[window],
            self._right[window],
            self._extrapolation,
            self._smoothing,
        )
        # Keys next to the window's cut ends saw a phantom neighbour: only the inner ones count
        # (a window end at the track's end is a true end).
        a = lo if lo == 0 else lo + 1
        b = hi if hi == k - 1 else hi - 1
        out_left, out_right = self._left.copy(), self._right.copy()
        out_left[a : b + 1] = left[a - lo : b - lo + 1]
        out_right[a : b + 1] = right[a - lo : b - lo + 1]
        self._columns["left"] = _frozen(out_left)
        self._columns["right"] = _frozen(out_right)
        self._dirty = False
        self._local = _Local(np.arange(a, b + 1), self._local.segments if self._local else None)
        return True

    def _tables(self) -> _Segments:
        if self._segments is None:
            local = self._local
            if local is None or local.segments is None or self._dirty:
                self._segments = _Segments(self)
            elif local.rows is None:
                self._segments = _Segments(self, local.segments)
            else:
                self._segments = local.segments.spliced(self, local.rows)
            self._local = None
        return self._segments

    def _start(self) -> tuple[Columns, tuple[str, str]]:
        """The state an edit starts from (handles computed), for its record."""
        self._ensure()
        return dict(self._columns), self._extrapolation

    def _record(
        self, start: tuple[Columns, tuple[str, str]], index_map: ArrayLike, targets: ArrayLike
    ) -> TrackEdit:
        """The TrackEdit from the state ``start`` to now: the keys whose columns differ along
        ``index_map`` (old → new index, −1 removed) and the frames their curve spans."""
        self._ensure()
        old, old_extrapolation = start
        new = self._columns
        mapping = np.asarray(index_map, dtype=np.intp)
        k = len(self)
        kept = np.flatnonzero(mapping >= 0)
        rows = mapping[kept]
        identity = kept.size == k == mapping.size and bool(np.all(rows == kept))
        curve = np.zeros(kept.size, dtype=bool)
        mode = np.zeros(kept.size, dtype=bool)
        for name, data in new.items():
            before = old[name]
            if identity and before is data:
                continue
            differ = before != data if identity else before[kept] != data[rows]
            if differ.ndim > 1:  # (handles: two columns, or-ed faster than by any)
                differ = differ[:, 0] | differ[:, 1] if differ.shape[1] == 2 else differ.any(1)
            if name == "tangent":
                mode |= differ
            else:
                curve |= differ
        fresh = np.ones(k, dtype=bool)
        fresh[rows] = False
        added = np.flatnonzero(fresh)
        removed = np.flatnonzero(mapping < 0)
        # _changed_span reads only the extent of the rows: no need to merge them (long tracks).
        span = _changed_span(
            (old, old_extrapolation, np.concatenate([kept[curve], removed])),
            (new, self._extrapolation, np.concatenate([rows[curve], added])),
        )
        cyclic = any(m in _CYCLES for m in self._extrapolation)
        if old_extrapolation != self._extrapolation or (span is not None and cyclic):
            span = EVERYWHERE
        return TrackEdit.make(mapping, k, added, rows[curve | mode], targets, span)

    def _index(self, i: Any, name: str) -> int:
        return validate.index(i, len(self), name)

    def _indices(self, indices: Any) -> IndexArray:
        """Sorted unique key indices from an int or an iterable of ints, or raise."""
        return validate.indices(indices, len(self), "indices")

    def _limited(self, i: int, side: str, point: ArrayLike, name: str) -> tuple[float, float]:
        """A handle of key i kept on its own side of the key (Blender stores it so; evaluation
        shortens one reaching past the neighbour)."""
        try:
            pair = validate.vector(point, 2, name)
        except ValueError:
            raise ValueError(
                f"{name}: expected a finite (frame, value) pair, got {point!r}"
            ) from None
        x, y = clamp_handle_frame(float(self._frames[i]), side, pair)
        return float(x), float(y)

    def _inserted(self, at: int, source: int, row: Mapping[str, Any]) -> Columns:
        """Every column with a new key at position at: row's entries, the rest copied from key
        source (its interpolation and easing parameters)."""
        out: Columns = {}
        for name, data in self._columns.items():
            item = row[name] if name in row else data[source]
            out[name] = np.insert(data, at, item, axis=0)
        return out

    def _insert_plain(self, at: int, f: float, v: float, mode: str, source: int) -> None:
        """Insert a key at position at with the segment parameters of key source."""
        row = {
            "frames": f,
            "values": v,
            "left": (f - 1.0, v),
            "right": (f + 1.0, v),
            "tangent": _TANGENT.code(mode),
        }
        self._assign(self._inserted(at, source, row))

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
        point = np.array([f, v])
        new_left = handles[0] if handles is not None else point - np.array([1.0, 0.0])
        new_right = handles[1] if handles is not None else point + np.array([1.0, 0.0])
        row = {"frames": f, "values": v, "tangent": _TANGENT.code(mode)}
        columns = self._inserted(at, at - 1, row)
        target_left = np.insert(base[0], at, new_left, axis=0)
        target_right = np.insert(base[1], at, new_right, axis=0)
        frames, values = columns["frames"], columns["values"]
        interps = tuple(INTERPOLATIONS[c] for c in columns["interpolation"].tolist())
        modes = [TANGENT_MODES[c] for c in columns["tangent"].tolist()]
        codes = columns["interpolation"]
        relevant_left, relevant_right = _shaping_handles(codes, self._extrapolation)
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
                frames,
                values,
                modes,
                interps,
                target_left,
                target_right,
                self._extrapolation,
                self._smoothing,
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
        columns.update(
            left=target_left,
            right=target_right,
            tangent=np.array([_TANGENT.code(m) for m in modes], dtype=np.int8),
        )
        self._assign(columns)


# --- Bézier segments -------------------------------------------------------------------------


class _Gather:
    """Per-sample copies of per-segment columns for a block of samples.

    Sorted samples hold each segment's samples together: ``np.repeat`` of the block's run of
    segments (``counts`` samples each from segment ``low`` on) is a streaming copy, about 4×
    faster than a gather (``np.take`` by ``rows``), which unsorted samples and blocks spread over
    many segments use. Both give the same numbers.
    """

    __slots__ = ("counts", "low", "rows")

    def __init__(self, rows: IndexArray, low: int = 0, counts: IndexArray | None = None) -> None:
        self.rows, self.low, self.counts = rows, low, counts

    @classmethod
    def runs(cls, low: int, counts: IndexArray) -> _Gather:
        """Sorted samples: counts[i] of them in segment low + i."""
        total = int(counts.sum())
        if counts.size * _REPEAT_RATIO > total:
            return cls(np.repeat(np.arange(low, low + counts.size, dtype=np.intp), counts))
        return cls(_NO_ROWS, low, counts)

    def __call__(self, column: NDArray[Any]) -> NDArray[Any]:
        if self.counts is None:
            return np.take(column, self.rows, mode="clip")
        return np.repeat(column[self.low : self.low + self.counts.size], self.counts)

    def any(self, column: NDArray[np.bool_]) -> bool:
        """Whether the column is true for any segment of the block."""
        if self.counts is None:
            return bool(np.any(np.take(column, self.rows)))
        return bool(np.any(column[self.low : self.low + self.counts.size]))


class _Rows:
    """The segment of each sample: an index per sample, or, for sorted samples, the first sample
    of each segment (``starts``, one more entry than segments), so no per-sample array is made."""

    __slots__ = ("seg", "sorted", "starts")

    def __init__(
        self, seg: IndexArray | None, sorted_: bool, starts: IndexArray | None = None
    ) -> None:
        self.seg, self.sorted, self.starts = seg, sorted_, starts

    def index(self) -> IndexArray:
        """The segment of every sample."""
        if self.seg is None:
            assert self.starts is not None
            counts = np.diff(self.starts)
            self.seg = np.repeat(np.arange(counts.size, dtype=np.intp), counts)
        return self.seg

    def of(self, samples: IndexArray) -> IndexArray:
        """The segments of some samples."""
        if self.seg is None:
            assert self.starts is not None
            return np.searchsorted(self.starts, samples, side="right") - 1
        return self.seg[samples]

    def gather(self, start: int = 0, stop: int | None = None) -> _Gather:
        """A _Gather for samples start … stop − 1."""
        if self.starts is not None:
            size = int(self.starts[-1])
            stop = size if stop is None else stop
            if stop <= start:
                return _Gather(_NO_ROWS)
            low = int(np.searchsorted(self.starts, start, side="right")) - 1
            high = int(np.searchsorted(self.starts, stop - 1, side="right"))
            edges = self.starts[low : high + 1].copy()  # only the ends reach out of the block
            edges[0], edges[-1] = start, stop
            return _Gather.runs(low, np.diff(edges))
        assert self.seg is not None
        rows = self.seg[start:stop]
        if self.sorted and rows.size:
            low, high = int(rows[0]), int(rows[-1]) + 1
            if (high - low) * _REPEAT_RATIO <= rows.size:
                edges = np.searchsorted(rows, np.arange(low, high))
                return _Gather(_NO_ROWS, low, np.diff(edges, append=rows.size))
        return _Gather(rows)


def _bezier(segments: _Segments, t: FloatArray, rows: _Rows, n: int, out: FloatArray) -> None:
    """Value or derivative of Bézier segments at frames t, into out (blocks of _BLOCK)."""
    count = t.size
    buffer = np.empty(min(count, _BLOCK))
    retry: list[tuple[IndexArray, FloatArray]] = []
    table = segments.needs_solve and segments.use_table(count)
    for start in range(0, count, _BLOCK):
        stop = min(start + _BLOCK, count)
        gather = rows.gather(start, stop)
        s = buffer[: stop - start]
        np.subtract(t[start:stop], gather(segments.x0), out=s)
        s *= gather(segments.inv_dx)
        np.minimum(s, 1.0, out=s)  # t ≥ the segment's first frame, so s ≥ 0 already
        if segments.needs_solve and gather.any(segments.solve):
            bad, targets = _newton(segments, s, gather, table)
            if bad.size:
                retry.append((bad + start, targets))
        _bezier_y(segments, s, gather, n, out[start:stop])
    if retry:
        bad = np.concatenate([rows for rows, _ in retry])
        targets = np.concatenate([targets for _, targets in retry])
        chosen = rows.of(bad)
        u = _bisect(segments.ax[chosen], segments.bx[chosen], segments.cx[chosen], targets)
        part = np.empty(bad.size)
        _bezier_y(segments, u, _Gather(chosen), n, part)
        out[bad] = part


def _bezier_y(segments: _Segments, u: FloatArray, gather: _Gather, n: int, out: FloatArray) -> None:
    """y(u) (n = 0) or its n-th derivative per frame, given the solved u, into out."""
    ay, by, cy = gather(segments.ay), gather(segments.by), gather(segments.cy)
    if n == 0:
        np.multiply(ay, u, out=out)
        out += by
        out *= u
        out += cy
        out *= u
        out += gather(segments.dy)
        return
    ax, bx, cx = gather(segments.ax), gather(segments.bx), gather(segments.cx)
    dx = gather(segments.dx)
    dy_du = (3.0 * ay * u + 2.0 * by) * u + cy
    dx_du = ((3.0 * ax * u + 2.0 * bx) * u + cx) * dx
    d2y = 6.0 * ay * u + 2.0 * by
    d2x = (6.0 * ax * u + 2.0 * bx) * dx
    with np.errstate(divide="ignore", invalid="ignore"):
        if n == 1:
            value = dy_du / dx_du
            vertical = dx_du == 0.0
            if np.any(vertical):
                # L'Hôpital where both vanish (a handle of zero length); ±inf where only x does.
                second = np.where(d2x != 0.0, d2y / d2x, (6.0 * ay) / (6.0 * ax * dx))
                value = np.where(vertical & (dy_du == 0.0), second, value)
            out[:] = value
            return
        out[:] = (d2y * dx_du - dy_du * d2x) / dx_du**3


def _newton(
    segments: _Segments, s: FloatArray, gather: _Gather, table: bool
) -> tuple[IndexArray, FloatArray]:
    """Turn s (normalised frames) into u with x(u) = s in place: a first guess from the inverse
    table (or, without it, from a few halvings of [0, 1]), then ``_NEWTON_STEPS`` Newton steps;
    the samples not converged then (last step above _STEP_TOLERANCE, or u outside [0, 1]) take
    up to ``_MORE_STEPS`` more, on their own.

    Returns the rows that still did not converge and their s, for the bisection fallback.
    """
    a, b, c = gather(segments.ax), gather(segments.bx), gather(segments.cx)
    if table:
        cell = s * _CELLS
        flat = cell.astype(np.intp)  # s in [0, 1]: truncation is the floor, s = 1 the extra cell
        flat += gather(segments.cell_base)
        cells = np.take(segments.cells, flat, mode="clip")
        u = np.multiply(cells.imag, s)
        u += cells.real
    else:
        u = _halve(a, b, c, s)
    step = _newton_steps(a, b, c, s, u, _NEWTON_STEPS)
    # The ends are exact (x(0) = 0, x(1) = 1): Newton may step a rounding past them there.
    # (Reductions first: frames rarely sit on keys, and a max is cheaper than a mask.)
    if s.min() <= 0.0 or s.max() >= 1.0:
        ends = s <= 0.0
        ends |= s >= 1.0
        u[ends] = np.where(s[ends] <= 0.0, 0.0, 1.0)
        step[ends] = 0.0
    small = step.max() <= _STEP_TOLERANCE and step.min() >= -_STEP_TOLERANCE  # NaN fails
    if small and u.min() >= 0.0 and u.max() <= 1.0:
        s[:] = u
        return _NO_ROWS, np.empty(0)
    converged = np.abs(step) <= _STEP_TOLERANCE
    converged &= u >= 0.0
    converged &= u <= 1.0
    again = np.flatnonzero(~converged)
    a, b, c, target, guess = a[again], b[again], c[again], s[again], u[again]
    step = _newton_steps(a, b, c, target, guess, _MORE_STEPS)
    u[again] = guess
    missed = ~(np.abs(step) <= _STEP_TOLERANCE) | (guess < 0.0) | (guess > 1.0)
    bad = again[missed]
    targets = target[missed]
    s[:] = u
    return bad, targets


def _newton_steps(
    a: FloatArray, b: FloatArray, c: FloatArray, s: FloatArray, u: FloatArray, steps: int
) -> FloatArray:
    """Newton steps on x(u) = ((a u + b) u + c) u = s, u in place; returns the last step.

    With w = a u, q = w + b and p = q u + c: x = p u and x′ = 3a u² + 2b u + c = p + (w + q) u.
    """
    w = np.empty_like(u)
    p = np.empty_like(u)
    step = np.empty_like(u)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(steps):
            np.multiply(a, u, out=w)
            np.add(w, b, out=p)  # q
            w += p  # w + q
            np.multiply(p, u, out=p)
            p += c
            np.multiply(p, u, out=step)
            step -= s
            w *= u
            w += p  # x′
            step /= w
            u -= step
    return step


def _halve(a: FloatArray, b: FloatArray, c: FloatArray, s: FloatArray) -> FloatArray:
    """A guess within 2^-(_GUESS_HALVINGS + 1) of the root in [0, 1] of ((a u + b) u + c) u = s.

    x is increasing, so the halvings end at the midpoint of the grid cell (of 2^-_GUESS_HALVINGS)
    where x crosses s: for a few samples (an editor's frame) that cell is found by counting the
    grid points below s, all at once (the same points, the same arithmetic: the same guess)."""
    if s.size <= _GRID_GUESS_MOST:
        x = _GUESS_GRID * a[:, None]
        x += b[:, None]
        x *= _GUESS_GRID
        x += c[:, None]
        x *= _GUESS_GRID
        below = np.count_nonzero(x < s[:, None], axis=1)
        return (2.0 * below + 1.0) * (0.5 / _GUESS_CELLS)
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


def evaluate_tracks(tracks: Sequence[Track], frames: ArrayLike) -> list[FloatArray]:
    """The values of several tracks at the same frames (a 1-D array), each bit for bit its
    ``track.evaluate(frames)``: the Bézier solves of all of them are done together, in one pass
    (a scene's hundreds of short tracks would each pay numpy's set-up for a few hundred samples).

    Tracks a joint pass does not fit (unsorted frames, other interpolations, long blocks) are
    evaluated alone, by the same code ``evaluate`` runs.
    """
    t, scalar, sorted_, low, high = _as_query(frames)
    if scalar:
        raise ValueError("frames: expected a 1-D array of frames, got a scalar")
    results: list[FloatArray | None] = [None] * len(tracks)
    joint: list[tuple[int, Track, _Segments, int, int, _Gather]] = []
    for track in tracks:
        track._ensure()
    # Tables built whole (``Track._tables``'s first case) are built together.
    unbuilt = [t for t in tracks if t._segments is None and t._local is None and len(t) > 1]
    for track, tables in zip(unbuilt, _Segments.many(unbuilt) if unbuilt else (), strict=True):
        track._segments = tables
    for i, track in enumerate(tracks):
        part = _joint_part(track, t, sorted_) if t.size else None
        if part is None:
            results[i] = track._evaluate(t, 0, sorted_, low, high)
        else:
            joint.append((i, track, *part))
    if joint:
        for (i, track, _, start, stop, _), values in zip(
            joint, _joint_bezier(t, joint), strict=True
        ):
            out = np.empty_like(t)
            out[start:stop] = values
            if start:
                out[:start] = track._extrapolate(t[:start], 0, 0)
            if stop < t.size:
                out[stop:] = track._extrapolate(t[stop:], 0, 1)
            results[i] = out
    return [r for r in results if r is not None]


def _joint_part(
    track: Track, t: FloatArray, sorted_: bool
) -> tuple[_Segments, int, int, _Gather] | None:
    """Where a track's samples take the joint pass: its tables, the slice of t inside its keyed
    range and that slice's gather, or None if ``_inside`` would take another way there (unsorted
    frames, no sample inside, the inverse table, a second block, non-Bézier segments, a single
    key). A few samples (one scrubbed frame) take it too: their halving guess, Newton steps and
    snap to a key are the same operations as alone (``_halve``: the same guess either way)."""
    k = len(track)
    if not (sorted_ or t.size == 1) or k < 2:  # one frame is in order
        return None
    segments = track._tables()
    if segments.kinds != [_BEZIER]:
        return None
    first, last = track.frame_range
    start = int(np.searchsorted(t, first, side="left"))
    stop = int(np.searchsorted(t, last, side="right"))
    count = stop - start
    if count < 1 or count > _BLOCK:
        return None
    if segments.needs_solve and count >= _LAZY_RATIO * segments.x0.size:
        return None  # that call uses (and builds) the inverse table
    rows = track._segment_rows(t[start:stop], True)
    return segments, start, stop, rows.gather(0, count)


def _joint_bezier(
    t: FloatArray, joint: Sequence[tuple[int, Track, _Segments, int, int, _Gather]]
) -> list[FloatArray]:
    """``_bezier`` then ``_snap`` of each track's inside samples (``_joint_part``), the samples
    of all of them in one array: the same operations on each sample, so the same bits."""
    ids, counts, solving = [], [], []
    offset = 0
    for _, _, segments, _, _, gather in joint:
        if gather.counts is None:
            ids.append(gather.rows + offset)
            counts.append(np.ones(gather.rows.size, dtype=np.intp))
        else:
            ids.append(np.arange(offset + gather.low, offset + gather.low + gather.counts.size))
            counts.append(gather.counts)
        solving.append(segments.needs_solve and gather.any(segments.solve))
        offset += segments.x0.size
    tables = [segments for _, _, segments, _, _, _ in joint]

    def column(name: str) -> FloatArray:
        return np.concatenate([getattr(s, name) for s in tables])

    sizes = np.array([stop - start for _, _, _, start, stop, _ in joint], dtype=np.intp)
    seg = np.repeat(np.concatenate(ids), np.concatenate(counts))
    tt = np.concatenate([t[start:stop] for _, _, _, start, stop, _ in joint])
    s = tt - np.take(column("x0"), seg, mode="clip")
    s *= np.take(column("inv_dx"), seg, mode="clip")
    np.minimum(s, 1.0, out=s)
    ax, bx, cx = column("ax"), column("bx"), column("cx")
    bad = _NO_ROWS
    targets = np.empty(0)
    if any(solving):
        picked = np.flatnonzero(np.repeat(np.array(solving), sizes))
        chosen: IndexArray | slice = slice(None) if picked.size == s.size else picked
        rows = seg[chosen]
        a, b, c = np.take(ax, rows), np.take(bx, rows), np.take(cx, rows)
        part = s[chosen]
        u = _halve(a, b, c, part)
        step = _newton_steps(a, b, c, part, u, _NEWTON_STEPS)
        ends = part <= 0.0
        ends |= part >= 1.0
        u[ends] = np.where(part[ends] <= 0.0, 0.0, 1.0)
        step[ends] = 0.0
        converged = np.abs(step) <= _STEP_TOLERANCE
        converged &= u >= 0.0
        converged &= u <= 1.0
        again = np.flatnonzero(~converged)
        if again.size:
            a, b, c, target, guess = a[again], b[again], c[again], part[again], u[again]
            step = _newton_steps(a, b, c, target, guess, _MORE_STEPS)
            u[again] = guess
            missed = ~(np.abs(step) <= _STEP_TOLERANCE) | (guess < 0.0) | (guess > 1.0)
            bad = np.arange(s.size)[chosen][again[missed]]
            targets = target[missed]
        s[chosen] = u
    out = np.empty_like(s)
    _bezier_y_at(column("ay"), column("by"), column("cy"), column("dy"), s, seg, out)
    if bad.size:
        rows = seg[bad]
        u = _bisect(ax[rows], bx[rows], cx[rows], targets)
        part = np.empty(bad.size)
        _bezier_y_at(column("ay"), column("by"), column("cy"), column("dy"), u, rows, part)
        out[bad] = part
    _joint_snap([track for _, track, _, _, _, _ in joint], tt, seg, sizes, out)
    return np.split(out, np.cumsum(sizes)[:-1])


def _joint_snap(
    tracks: Sequence[Track], t: FloatArray, seg: IndexArray, sizes: IndexArray, out: FloatArray
) -> None:
    """``Track._snap`` (sorted samples, the per-key windows) of each track's samples, side by
    side in t (``sizes`` each, their segments ``seg`` counted over all the tracks): a sample in
    segment i can only be in the window of key i or i + 1, windows are disjoint."""
    f = np.concatenate([track._frames for track in tracks])
    v = np.concatenate([track._values for track in tracks])
    ends = np.cumsum([len(track) for track in tracks])
    middle = 0.5 * (f[1:] + f[:-1])
    before = np.concatenate([[-np.inf], middle])
    before[ends[:-1]] = -np.inf  # each track's first key
    after = np.concatenate([middle, [np.inf]])
    after[ends - 1] = np.inf  # and last
    low = np.maximum(f - KEY_SNAP, before)
    high = np.minimum(f + KEY_SNAP, after)
    key = seg + np.repeat(np.arange(len(tracks)), sizes)  # the key starting each one's segment
    for _ in range(2):
        close = np.flatnonzero((t > np.take(low, key)) & (t < np.take(high, key)))
        out[close] = v[key[close]]
        key += 1


def _bezier_y_at(
    ay: FloatArray,
    by: FloatArray,
    cy: FloatArray,
    dy: FloatArray,
    u: FloatArray,
    rows: Any,
    out: FloatArray,
) -> None:
    """``_bezier_y`` (n = 0) with the segment columns gathered by rows."""
    np.multiply(np.take(ay, rows), u, out=out)
    out += np.take(by, rows)
    out *= u
    out += np.take(cy, rows)
    out *= u
    out += np.take(dy, rows)


# --- validation and small helpers --------------------------------------------------------------


def _as_query(frames: ArrayLike) -> tuple[FloatArray, bool, bool, float, float]:
    """(frames as a 1-D float64 array, whether a scalar was given, whether sorted, lowest,
    highest), or raise if a frame is not finite: ``core.curve.as_parameter`` with the checks
    evaluation needs anyway (order, range) doing the finiteness check too."""
    array = np.asarray(frames, dtype=np.float64)
    scalar = array.ndim == 0
    if array.ndim > 1:
        raise ValueError(f"frames: expected a scalar or a 1-D array, got shape {array.shape}")
    array = np.atleast_1d(array)
    if array.size == 0:
        return array, scalar, False, 0.0, 0.0
    sorted_ = _is_sorted(array)  # a NaN anywhere fails a comparison
    low, high = (array[0], array[-1]) if sorted_ else (array.min(), array.max())  # NaN spreads
    if not (math.isfinite(low) and math.isfinite(high)):
        bad = array[~np.isfinite(array)][:3]
        raise ValueError(f"frames: expected finite numbers, got {bad}")
    return array, scalar, sorted_, float(low), float(high)


def _is_sorted(t: FloatArray) -> bool:
    """Whether there are at least two frames, in non-decreasing order."""
    return t.size > 1 and bool(np.all(t[1:] >= t[:-1]))


def _frozen(data: ArrayLike, column: KeyColumn | None = None) -> NDArray[Any]:
    """A read-only copy: float64, or int8 indices for a "name" column."""
    dtype = np.int8 if column is not None and column.kind == "name" else np.float64
    array = np.array(data, dtype=dtype)
    array.flags.writeable = False
    return array


def _blank(column: KeyColumn, count: int) -> NDArray[Any]:
    """A column of count placeholder keys (defaults, zeros where there is none)."""
    if column.kind == "name":
        return np.full(count, column.code(column.default), dtype=np.int8)
    if column.kind == "handle":
        return np.zeros((count, 2))
    return np.full(count, 0.0 if column.default is None else float(column.default))


def _checked(column: KeyColumn, data: Any, count: int) -> NDArray[Any]:
    """One entry per key of a column (a single name or parameter repeats), or raise."""
    if column.kind == "name":
        if isinstance(data, str):
            validate.choice(data, column.names, column.name)
            return np.full(count, column.code(data), dtype=np.int8)
        names = validate.names_per_key(data, column.name, count, column.names)
        lookup = {name: code for code, name in enumerate(column.names)}
        return np.fromiter(map(lookup.__getitem__, names), dtype=np.int8, count=count)
    if column.kind == "handle":
        handles = _as_handle_column(data, column.name, count)
        return validate.bounded(handles, column.name, validate.MAX_MAGNITUDE, "the values")
    array = validate.numbers_per_key(data, column.name, count, scalar_ok=column.default is not None)
    validate.bounded(array, column.name, validate.MAX_MAGNITUDE, "the values")
    if column.at_least is not None and np.any(array < column.at_least):
        bad = int(np.argmax(array < column.at_least))
        raise ValueError(
            f"{column.name}[{bad}]: expected a number ≥ {column.at_least:g}, got "
            f"{float(array[bad])!r}"
        )
    return array


def _changed_span(*sides: tuple[Columns, tuple[str, str], IndexArray]) -> Span | None:
    """Frames outside which a curve is the same, from the keys that changed on each side (the
    columns, extrapolation and changed or removed keys before the edit; the same after it with
    the added keys): a key's change reaches its neighbours, an end key's reaches the extrapolated
    side, and so does its neighbour's where a linear end key extrapolates towards it."""
    lo, hi = math.inf, -math.inf
    linear = _INTERPOLATION.code("linear")
    for columns, extrapolation, rows in sides:
        if rows.size == 0:
            continue
        frames, codes = columns["frames"], columns["interpolation"]
        n = frames.size
        towards = [mode == "linear" and n > 1 for mode in extrapolation]
        first_reach = 1 if towards[0] and codes[0] == linear else 0
        last_reach = 1 if towards[1] and codes[-1] == linear else 0
        first, last = int(rows.min()), int(rows.max())
        lo = -math.inf if first <= first_reach else min(lo, float(frames[first - 1]))
        hi = math.inf if last >= n - 1 - last_reach else max(hi, float(frames[last + 1]))
    return None if lo == math.inf else (lo, hi)


def _as_frames(frames: ArrayLike) -> FloatArray:
    """Key frames as a finite, strictly increasing 1-D array with at least one entry, or raise."""
    f = validate.numbers_per_key(frames, "frames", None, scalar_ok=False)
    if f.size == 0:
        raise ValueError("frames: expected at least one key")
    validate.bounded(f, "frames", validate.MAX_FRAME, "the frames")
    steps = np.diff(f)
    if np.any(steps <= KEY_MERGE):
        bad = int(np.argmax(steps <= KEY_MERGE)) + 1
        here, before = float(f[bad]), float(f[bad - 1])
        if here == before:
            reason = f"two keys at frame {here:g} (frames[{bad - 1}] and frames[{bad}])"
        elif here < before:
            reason = f"frame {here:g} comes after frame {before:g}: keys go in frame order"
        else:
            reason = (
                f"frame {here:g} is {here - before:g} frames after frame {before:g}: keys closer "
                f"than {KEY_MERGE:g} frames are one key"
            )
        raise ValueError(f"frames[{bad}]: {reason}")
    return f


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
        validate.choice(item, EXTRAPOLATIONS, f"extrapolation[{index}]")
    return str(pair[0]), str(pair[1])


def _as_handle_column(data: ArrayLike, name: str, length: int) -> FloatArray:
    try:
        array = validate.finite_array(data, name, (length, 2), "(frame, value) pairs")
    except ValueError as error:
        if "finite" in str(error) and np.shape(data) == (length, 2):
            array = np.asarray(data, dtype=np.float64)
            bad = int(np.argmax(~np.isfinite(array).all(axis=1)))
            raise ValueError(
                f"{name}[{bad}]: expected finite numbers, got {array[bad].tolist()}"
            ) from None
        raise
    return array


def _collinear(left: FloatArray, key: FloatArray, right: FloatArray) -> bool:
    """Whether the handles point in opposite directions along one line (or one is on the key)."""
    a = left - key
    b = right - key
    cross = a[0] * b[1] - a[1] * b[0]
    size = math.hypot(*a) * math.hypot(*b)
    return size == 0.0 or (abs(cross) <= 1e-12 * size and float(a @ b) <= 0.0)


def _shaping_handles(
    codes: NDArray[Any], extrapolation: tuple[str, str]
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Which left and right handles shape the curve (from the interpolation column's indices):
    those of Bézier segments, and an end key's outer handle when its side extrapolates linearly
    along it."""
    k = codes.size
    bezier = codes == _BEZIER
    left = np.zeros(k, dtype=bool)
    right = np.zeros(k, dtype=bool)
    left[1:] = bezier[:-1]
    right[:-1] = bezier[:-1]
    along = (_CONSTANT, _LINEAR)
    if extrapolation[0] == "linear" and int(codes[0]) not in along:
        left[0] = True
    if extrapolation[1] == "linear" and int(codes[-1]) not in along:
        right[-1] = True
    return left, right
