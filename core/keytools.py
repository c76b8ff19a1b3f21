"""The in-betweener's key tools: breakdowns, blends, filters, decimation, retiming, pinning.

Every tool takes a ``Track``, the key indices to change and its parameters, edits the track in
place through the Track's own editing methods (``set_keys``, ``insert_key``, ``delete_keys``,
``move_keys``, ``paste_keys``) and returns the ``core.edits.TrackEdit`` those methods computed
(composed with ``TrackEdit.then`` when a tool edits in several steps), so the record is exact. A
slider drag restores the before-state and re-applies the tool on every step; each tool reads only
the track it is given, so a step is the same whatever came before it.

Runs and neighbours. The slider tools work on runs: maximal sets of consecutive selected keys.
A run's neighbours are the unselected keys just before and after it. A run that reaches the
first (last) key of the track has no neighbour on that side: its own first (last) key stands in
as the neighbour and keeps its value, so the tool shapes the rest of the run between the anchors
it has, and a run of one end key is left as it is. This is Blender's stand-in (its segment start
and end getters return the run's own end key) except that Blender's breakdown also moves that
key; here no tool moves a stand-in. A tool whose neutral factor changes nothing (0 for the
blends, 1 for ``push_pull`` and ``scale_average``) leaves every bit as it was.

The values rules are Blender's graph-editor slider tools (keyframes_general.cc), in float64:
``breakdown`` (tweenMachine's factor: 0 the previous neighbour, 1 the next, outside [0, 1]
overshoots), ``blend_to_neighbour``, ``blend_to_default``, ``ease_keys`` (Blender's "Ease": the
keys placed on a sigmoid S-curve between the neighbours, shifted by the factor), ``push_pull``,
``blend_offset``, ``scale_average`` and ``time_offset``. A value change carries aligned and free
handles with the key (Blender's move-value-with-handles); computed handles are recomputed.

The others: ``smooth`` (Gaussian) and ``butterworth`` (zero-phase, scipy's ``sosfiltfilt`` of
``butter`` re-implemented in numpy, since core may not depend on scipy) filter the curve sampled
over each run, ends kept; ``decimate``, ``bake_keys`` and ``clean`` change how many keys carry the
curve; ``euler_filter`` makes Euler-angle tracks continuous; ``mirror_values``, ``reverse_time``,
``retime``, ``insert_time`` and ``remove_time`` move values or frames; ``paste_with_offset``,
``match_channels`` and ``paste_channels`` paste with Blender's value offsets, across channels by
name; ``pin_curve`` makes the curve pass through a point by its handles alone.

The handle tools ``flatten_handles`` and ``equalize_handles`` (the graph editor's Key menu) set
handles through ``Track.set_keys`` and keep the curve smooth where it was: a computed key (auto,
auto-clamped, natural) becomes "aligned" with the handles it gets, a "linear" (vector) key
becomes "free", aligned and free keys keep their mode; "flat" keys are left as they are. A
handle's "length" is its reach in frames (frames and values have different units, so a length in
the plane would change with the zoom).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from core import validate
from core.edits import TrackEdit
from core.euler import EULER_ORDERS, continuous_euler
from core.handles import align_opposite, compute_handles, correct_segment
from core.track import INTERPOLATIONS, KEY_COLUMNS, KEY_MERGE, KEY_SNAP, KeyClipboard, Track

__all__ = [
    "BAKE_HANDLES",
    "EULER_ORDERS",
    "PASTE_OFFSETS",
    "bake_keys",
    "blend_offset",
    "blend_to_default",
    "blend_to_neighbour",
    "breakdown",
    "butterworth",
    "butterworth_sections",
    "clean",
    "decimate",
    "ease_keys",
    "equalize_handles",
    "euler_filter",
    "flatten_handles",
    "gaussian_kernel",
    "insert_breakdown",
    "insert_time",
    "match_channels",
    "mirror_values",
    "paste_channels",
    "paste_with_offset",
    "pin_curve",
    "push_pull",
    "remove_time",
    "retime",
    "reverse_time",
    "scale_average",
    "smooth",
    "time_offset",
    "zero_phase_filter",
]

FloatArray = NDArray[np.float64]
IndexArray = NDArray[np.intp]

PASTE_OFFSETS = ("none", "cursor", "current-frame", "left-key", "right-key")
"""Blender's paste value offsets: as copied; the first pasted key at the cursor's value, at the
curve's value at the paste frame, at the value of the key left of it; the last pasted key at the
value of the key right of it."""

_COMPUTED = ("auto-clamped", "auto", "natural", "flat")
_REVERSED_DIRECTION = {"in": "out", "out": "in", "in-out": "in-out"}


# --- runs of selected keys ---------------------------------------------------------------------


class _Runs:
    """The selected keys of a track grouped in runs, with each run's neighbours (module doc)."""

    def __init__(self, track: Track, keys: Any) -> None:
        k = len(track)
        self.keys = validate.indices(keys, k, "keys")
        breaks = np.flatnonzero(np.diff(self.keys) != 1)
        self.starts = self.keys[np.concatenate([[0], breaks + 1])]
        self.ends = self.keys[np.concatenate([breaks, [self.keys.size - 1]])]
        lengths = self.ends - self.starts + 1
        self.run = np.repeat(np.arange(self.starts.size), lengths)
        self.left = np.where(self.starts > 0, self.starts - 1, self.starts)
        self.right = np.where(self.ends < k - 1, self.ends + 1, self.ends)
        anchor = (self.keys == 0) | (self.keys == k - 1)
        self.moving = ~anchor if k > 1 else np.zeros(self.keys.size, dtype=bool)

    def neighbours(self, column: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The previous and next neighbour's entry of column for every selected key."""
        return column[self.left][self.run], column[self.right][self.run]


def _set_values(track: Track, rows: IndexArray, values: FloatArray) -> TrackEdit:
    """Set the values of rows (handles follow), or change nothing if there are no rows."""
    if rows.size == 0:
        return TrackEdit.unchanged(len(track))
    return track.set_keys(rows, values=values)


def _factor(value: Any, name: str = "factor") -> float:
    return validate.finite(value, name)


def _blend(track: Track, runs: _Runs, targets: FloatArray, factor: float) -> TrackEdit:
    """Move the moving keys of runs by factor of the way to targets (factor 0: bit-identical)."""
    values = track.values[runs.keys]
    new = values + factor * (targets - values)
    return _set_values(track, runs.keys[runs.moving], new[runs.moving])


# --- slider tools ------------------------------------------------------------------------------


def breakdown(track: Track, keys: Iterable[int] | int, factor: float) -> TrackEdit:
    """Place each selected key at factor between its run's previous (0) and next (1) neighbour's
    value (tweenMachine; 0.5 halfway, outside [0, 1] overshoots)."""
    f = _factor(factor)
    runs = _Runs(track, keys)
    before, after = runs.neighbours(np.asarray(track.values))
    new = before + f * (after - before)
    return _set_values(track, runs.keys[runs.moving], new[runs.moving])


def insert_breakdown(track: Track, frame: float, factor: float) -> TrackEdit:
    """Add a key at frame with the value factor between the keys around it (a key already there:
    ``breakdown`` of it); frame must lie inside the keyed range."""
    f = validate.finite(frame, "frame")
    u = _factor(factor)
    frames = track.frames
    nearest = int(np.argmin(np.abs(frames - f)))
    if abs(float(frames[nearest]) - f) <= KEY_MERGE:
        record = breakdown(track, [nearest], u)
        return TrackEdit.make(
            record.mapping, record.count, record.added, record.changed, [nearest], record.span
        )
    at = int(np.searchsorted(frames, f))
    if not 0 < at < len(track):
        first, last = track.frame_range
        raise ValueError(
            f"frame: a breakdown goes between two keys, {f:g} is outside [{first:g}, {last:g}]"
        )
    before, after = float(track.values[at - 1]), float(track.values[at])
    return track.insert_key(f, before + u * (after - before))


def blend_to_neighbour(track: Track, keys: Iterable[int] | int, factor: float) -> TrackEdit:
    """Blend selected keys towards their run's previous (factor < 0) or next (> 0) neighbour's
    value, |factor| of the way (±1: onto it; beyond overshoots)."""
    f = _factor(factor)
    runs = _Runs(track, keys)
    before, after = runs.neighbours(np.asarray(track.values))
    return _blend(track, runs, before if f < 0 else after, abs(f))


def blend_to_default(
    track: Track, keys: Iterable[int] | int, factor: float, default: float = 0.0
) -> TrackEdit:
    """Blend selected keys factor of the way towards a default value (1: onto it)."""
    f = _factor(factor)
    d = validate.finite(default, "default")
    chosen = validate.indices(keys, len(track), "keys")
    values = track.values[chosen]
    return _set_values(track, chosen, values + f * (d - values))


def ease_keys(
    track: Track, keys: Iterable[int] | int, factor: float, sharpness: float = 2.0
) -> TrackEdit:
    """Place selected keys on an S-curve between their run's neighbours (Blender's "Ease"):
    factor shifts the curve's middle (−1 … 1: towards the next … previous neighbour, so the
    keys ease in … out), sharpness sets its steepness; factor 0 is the symmetric S, not
    the keys as they were."""
    f = _factor(factor)
    width = validate.positive(sharpness, "sharpness")
    runs = _Runs(track, keys)
    frames, values = np.asarray(track.frames), np.asarray(track.values)
    f0, f1 = runs.neighbours(frames)
    v0, v1 = runs.neighbours(values)
    span = f1 - f0
    x = np.zeros_like(span)
    np.divide(frames[runs.keys] - f0, span, out=x, where=span > 0)
    x = 2.0 * x - 1.0

    def sigmoid(z: FloatArray | float) -> Any:
        shifted = (np.asarray(z) + f) * width
        return 0.5 * (shifted / np.sqrt(1.0 + shifted * shifted) + 1.0)

    low, high = sigmoid(-1.0), sigmoid(1.0)
    blend = (sigmoid(x) - low) / (high - low)
    new = v0 + (v1 - v0) * blend
    moving = runs.moving & (span > 0)
    return _set_values(track, runs.keys[moving], new[moving])


def push_pull(track: Track, keys: Iterable[int] | int, factor: float) -> TrackEdit:
    """Scale selected keys' distance from the line between their run's neighbours by factor
    (1: unchanged, 0: onto the line, 2: twice as far), Blender's push/pull."""
    f = _factor(factor)
    runs = _Runs(track, keys)
    frames, values = np.asarray(track.frames), np.asarray(track.values)
    f0, f1 = runs.neighbours(frames)
    v0, v1 = runs.neighbours(values)
    span = f1 - f0
    u = np.zeros_like(span)
    np.divide(frames[runs.keys] - f0, span, out=u, where=span > 0)
    line = v0 + (v1 - v0) * u
    own = values[runs.keys]
    new = own + (f - 1.0) * (own - line)
    moving = runs.moving & (span > 0)
    return _set_values(track, runs.keys[moving], new[moving])


def blend_offset(track: Track, keys: Iterable[int] | int, factor: float) -> TrackEdit:
    """Shift each run as a block, |factor| of the way until its last key meets the next
    neighbour (factor > 0) or its first key the previous one (< 0), Blender's blend offset."""
    f = _factor(factor)
    runs = _Runs(track, keys)
    values = np.asarray(track.values)
    if f > 0:
        delta = values[runs.right] - values[runs.ends]
    else:
        delta = values[runs.left] - values[runs.starts]
    own = values[runs.keys]
    new = own + abs(f) * delta[runs.run]
    return _set_values(track, runs.keys, new)


def scale_average(track: Track, keys: Iterable[int] | int, factor: float) -> TrackEdit:
    """Scale each run's values about the run's mean by factor (1: unchanged, 0: all at the
    mean), Blender's scale average."""
    f = _factor(factor)
    runs = _Runs(track, keys)
    own = np.asarray(track.values)[runs.keys]
    counts = np.bincount(runs.run)
    mean = (np.bincount(runs.run, weights=own) / counts)[runs.run]
    return _set_values(track, runs.keys, own + (f - 1.0) * (own - mean))


def time_offset(track: Track, keys: Iterable[int] | int, frames: float) -> TrackEdit:
    """Slide the curve under the selected keys' fixed frames by ``frames`` (Blender's time
    offset): each key takes the value the curve had ``frames`` later, the keyed range repeated
    with each repeat shifted by (last − first) value, so the slide wraps around; a single key
    changes nothing."""
    shift = validate.finite(frames, "frames")
    chosen = validate.indices(keys, len(track), "keys")
    first, last = track.frame_range
    span = last - first
    if span <= 0.0:
        return TrackEdit.unchanged(len(track))
    values = np.asarray(track.values)
    time = np.asarray(track.frames)[chosen] + shift
    cycles = np.floor((time - first) / span)
    wrapped = np.clip(first + (time - first - cycles * span), first, last)
    new = track.evaluate(wrapped) + cycles * (values[-1] - values[0])
    return _set_values(track, chosen, new)


# --- values and time ---------------------------------------------------------------------------


def mirror_values(track: Track, keys: Iterable[int] | int, about: float = 0.0) -> TrackEdit:
    """Mirror selected keys' values (and their handles) about a value (Blender: over the
    cursor's value or over zero)."""
    a = validate.finite(about, "about")
    chosen = validate.indices(keys, len(track), "keys")
    left = np.array(track.left_handles[chosen])
    right = np.array(track.right_handles[chosen])
    left[:, 1] = 2.0 * a - left[:, 1]
    right[:, 1] = 2.0 * a - right[:, 1]
    values = 2.0 * a - np.asarray(track.values)[chosen]
    return track.set_keys(chosen, values=values, left=left, right=right)


def _reversed_name(code: int) -> str:
    """The interpolation that plays a segment backwards: easing in ↔ out."""
    name = INTERPOLATIONS[code]
    if "-" not in name:
        return name
    family, _, direction = name.partition("-")
    return f"{family}-{_REVERSED_DIRECTION[direction]}"


def reverse_time(track: Track, keys: Iterable[int] | int) -> TrackEdit:
    """Mirror selected keys in time about the middle of their frame range (handles mirrored and
    swapped), so each run of consecutive selected keys plays backwards.

    A segment inside a run keeps its shape reversed: it takes the interpolation of the segment it
    mirrors, easing in and out swapped (exact for Bézier, linear and the presets other than an
    elastic that blends; a constant segment holds the other key's value). The segment after a
    run keeps the interpolation it had. A mirrored key landing on an unselected one replaces it.
    """
    runs = _Runs(track, keys)
    chosen = runs.keys
    frames = np.asarray(track.frames)
    centre2 = float(frames[chosen[0]] + frames[chosen[-1]])
    left = np.array(track.right_handles[chosen])
    right = np.array(track.left_handles[chosen])
    left[:, 0] = centre2 - left[:, 0]
    right[:, 0] = centre2 - right[:, 0]
    # The segment that starts at a mirrored key is the mirror of the one that ended at it.
    source = chosen - 1
    at_start = chosen == runs.starts[runs.run]
    source[at_start] = runs.ends[runs.run][at_start]
    codes = track.column("interpolation")
    names = [
        INTERPOLATIONS[int(codes[s])] if first else _reversed_name(int(codes[s]))
        for s, first in zip(source.tolist(), at_start.tolist(), strict=True)
    ]
    parameters = {
        c.name: np.asarray(track.column(c.name))[source]
        for c in KEY_COLUMNS
        if c.kind == "number" and c.default is not None
    }
    return track.set_keys(
        chosen,
        frames=centre2 - frames[chosen],
        left=left,
        right=right,
        interpolation=names,
        **parameters,
    )


def retime(track: Track, keys: Iterable[int] | int, pivot: float, scale: float) -> TrackEdit:
    """Scale selected keys' frames (and their handles' frames) about a pivot frame by scale > 0
    (reverse_time reverses); a scaled key landing on an unselected one replaces it."""
    p = validate.finite(pivot, "pivot")
    s = validate.positive(scale, "scale")
    chosen = validate.indices(keys, len(track), "keys")
    left = np.array(track.left_handles[chosen])
    right = np.array(track.right_handles[chosen])
    left[:, 0] = p + s * (left[:, 0] - p)
    right[:, 0] = p + s * (right[:, 0] - p)
    frames = p + s * (np.asarray(track.frames)[chosen] - p)
    return track.set_keys(chosen, frames=frames, left=left, right=right)


def insert_time(track: Track, at: float, frames: float) -> TrackEdit:
    """Ripple: shift every key at or after frame ``at`` later by ``frames`` > 0."""
    start = validate.finite(at, "at")
    length = validate.positive(frames, "frames")
    later = np.flatnonzero(np.asarray(track.frames) >= start)
    if later.size == 0:
        return TrackEdit.unchanged(len(track))
    return track.move_keys(later, length, 0.0)


def remove_time(track: Track, start: float, end: float) -> TrackEdit:
    """Ripple: delete the keys in [start, end) and shift the later ones earlier by end − start."""
    a = validate.finite(start, "start")
    b = validate.finite(end, "end")
    if not b > a:
        raise ValueError(f"end: expected a frame after start {a:g}, got {b:g}")
    frames = np.asarray(track.frames)
    inside = np.flatnonzero((frames >= a) & (frames < b))
    if inside.size == len(track):
        raise ValueError(f"start, end: [{a:g}, {b:g}) holds every key (a track keeps at least one)")
    record = TrackEdit.unchanged(len(track))
    if inside.size:
        record = track.delete_keys(inside)
    later = np.flatnonzero(np.asarray(track.frames) >= b)
    if later.size:
        record = record.then(track.move_keys(later, a - b, 0.0))
    return record


# --- paste with value offsets ------------------------------------------------------------------


def _paste_offset(
    track: Track, clipboard: KeyClipboard, frame: float, mode: str, cursor: float | None
) -> float:
    """The value shift of Blender's paste value-offset mode (PASTE_OFFSETS)."""
    copied = clipboard.columns["values"]
    if mode == "none":
        return 0.0
    if mode == "cursor":
        if cursor is None:
            raise ValueError("cursor_value: the cursor mode needs the cursor's value")
        return validate.finite(cursor, "cursor_value") - float(copied[0])
    if mode == "current-frame":
        return float(track.evaluate(frame)) - float(copied[0])
    frames = np.asarray(track.frames)
    at = int(np.searchsorted(frames, frame - KEY_MERGE))  # a key at the frame: index of that key
    if mode == "left-key":
        return float(track.values[max(at - 1, 0)]) - float(copied[0])
    return float(track.values[min(at, len(track) - 1)]) - float(copied[-1])


def paste_with_offset(
    track: Track,
    clipboard: KeyClipboard,
    frame: float,
    mode: str = "none",
    cursor_value: float | None = None,
) -> TrackEdit:
    """Paste copied keys with the first at frame, their values shifted by a ``PASTE_OFFSETS``
    mode (Blender's: "left-key" is the last key before frame, "right-key" the first key at or
    after it, both clamped to the end keys); ``targets`` are the pasted keys."""
    if not isinstance(clipboard, KeyClipboard):
        raise ValueError(f"clipboard: expected a KeyClipboard, got {type(clipboard).__name__}")
    f = validate.finite(frame, "frame")
    validate.choice(mode, PASTE_OFFSETS, "mode")
    if len(clipboard) == 0:
        return track.paste_keys(clipboard, f)
    shift = _paste_offset(track, clipboard, f, mode, cursor_value)
    if shift == 0.0:
        return track.paste_keys(clipboard, f)
    columns = dict(clipboard.columns)
    values = columns["values"] + shift
    values.flags.writeable = False
    columns["values"] = values
    return track.paste_keys(KeyClipboard(columns), f)


def _last_part(name: str) -> str:
    return name.replace("/", ".").rsplit(".", 1)[-1]


def match_channels(copied: Iterable[str], targets: Iterable[str]) -> dict[str, str]:
    """Which copied channel each target channel takes (target → copied), by name, loosening as
    Blender's paste does until something matches: one channel copied into one target whatever
    their names; else the same names; else the same last part after a "." or "/" ("arm.x" →
    "leg.x"; a name whose last part several copied channels share matches none)."""
    sources = list(dict.fromkeys(copied))
    wanted = list(dict.fromkeys(targets))
    if len(sources) == 1 and len(wanted) == 1:
        return {wanted[0]: sources[0]}
    exact = {name: name for name in wanted if name in sources}
    if exact:
        return exact
    by_part: dict[str, list[str]] = {}
    for name in sources:
        by_part.setdefault(_last_part(name), []).append(name)
    return {
        name: by_part[_last_part(name)][0]
        for name in wanted
        if len(by_part.get(_last_part(name), ())) == 1
    }


def paste_channels(
    clipboards: Mapping[str, tuple[KeyClipboard, float]],
    tracks: Mapping[str, Track],
    frame: float,
    mode: str = "none",
    cursor_value: float | None = None,
) -> dict[str, TrackEdit]:
    """Paste keys copied from several channels into the tracks ``match_channels`` pairs them with.

    clipboards: channel → (its clipboard, the frame its first key was copied from); every channel
    shifts by the same frames, so the earliest copied key lands at frame, and each track's value
    offset follows ``mode`` against that track. Returns each pasted track's record.
    """
    pairs = match_channels(clipboards, tracks)
    if not pairs:
        return {}
    earliest = min(float(start) for _, start in clipboards.values())
    f = validate.finite(frame, "frame")
    out: dict[str, TrackEdit] = {}
    for target, source in pairs.items():
        clipboard, start = clipboards[source]
        at = f + (float(start) - earliest)
        out[target] = paste_with_offset(tracks[target], clipboard, at, mode, cursor_value)
    return out


# --- Euler rotations ---------------------------------------------------------------------------


def euler_filter(
    tracks_xyz: Sequence[Track], order: str = "xyz"
) -> tuple[TrackEdit, TrackEdit, TrackEdit]:
    """Make three Euler-angle tracks (degrees, keys at the same frames) continuous: each key takes
    the equivalent triple closest to the previous key's, then each angle is unwrapped so it never
    turns more than 180° between keys; the first key is the reference and stays
    (``core.euler.continuous_euler`` on the keys' values, which says which triples are tried).
    """
    validate.choice(order, EULER_ORDERS, "order")
    x, y, z = tracks_xyz
    if not (np.array_equal(x.frames, y.frames) and np.array_equal(x.frames, z.frames)):
        raise ValueError("tracks_xyz: the three tracks need keys at the same frames")
    raw = np.stack([np.asarray(t.values) for t in tracks_xyz], axis=1)
    unwrapped = continuous_euler(raw, order)
    k = raw.shape[0]
    records = []
    for axis, track in enumerate(tracks_xyz):
        records.append(track.set_keys(np.arange(k), values=unwrapped[:, axis]))
    return records[0], records[1], records[2]


# --- pinning the curve through a point ---------------------------------------------------------


def _segment_u(
    p0: FloatArray, h0: FloatArray, h1: FloatArray, p1: FloatArray, frame: float
) -> float:
    """u in [0, 1] with x(u) = frame on the Bézier segment (handles corrected), by bisection."""
    a, b = correct_segment(p0, h0, h1, p1)
    xs = (float(p0[0]), float(a[0]), float(b[0]), float(p1[0]))
    low, high = 0.0, 1.0
    for _ in range(80):
        middle = 0.5 * (low + high)
        s = 1.0 - middle
        x = s**3 * xs[0] + 3 * s * middle * (s * xs[1] + middle * xs[2]) + middle**3 * xs[3]
        if x < frame:
            low = middle
        else:
            high = middle
    return 0.5 * (low + high)


def pin_curve(track: Track, frame: float, value: float) -> TrackEdit:
    """Make the curve pass through (frame, value) between two keys by changing only the inner
    handles of the two keys around frame, adding no key (Ciccone et al. 2019's direct edit).

    Least change: the two inner handles keep their frames and move in value by the smallest
    Euclidean step that meets the point (with the frames kept, u at the frame is fixed and the
    curve's value there is linear in the two handle values, so the step is closed-form). As a
    handle drag: computed keys become aligned and aligned keys turn their other handle collinear
    (its length kept), so the curve stays smooth; linear keys become free. Keys' frames and
    values are kept, and only the segments touching the two keys change. The segment must be
    Bézier and frame more than ``KEY_SNAP`` from both keys.
    """
    f = validate.finite(frame, "frame")
    target = validate.finite(value, "value")
    frames = np.asarray(track.frames)
    at = int(np.searchsorted(frames, f))
    if not 0 < at < len(track):
        raise ValueError(f"frame: {f:g} is not between two keys")
    a, b = at - 1, at
    if min(f - frames[a], frames[b] - f) <= KEY_SNAP:
        raise ValueError(f"frame: {f:g} is on a key (pin a point between keys)")
    if track.interpolations[a] != "bezier":
        raise ValueError(
            f"frame: the segment from key {a} is {track.interpolations[a]!r}, pin needs 'bezier'"
        )
    record = _freeze_natural(track, a, b)
    for _ in range(3):
        miss = target - float(track.evaluate(f))
        if abs(miss) <= 1e-12 * (1.0 + abs(target)):
            break
        record = record.then(_pin_step(track, a, b, f, miss))
    return TrackEdit.make(
        record.mapping, record.count, record.added, record.changed, [a, b], record.span
    )


def _freeze_natural(track: Track, a: int, b: int) -> TrackEdit:
    """Make the natural keys of the runs holding keys a or b aligned with the handles they have,
    so turning a or b aligned reshapes no other segment (a natural run is solved as a whole)."""
    natural = np.array([mode == "natural" for mode in track.tangents])
    if not (natural[a] or natural[b]):
        return TrackEdit.unchanged(len(track))
    edges = np.flatnonzero(np.diff(np.concatenate([[0], natural.astype(np.int8), [0]])))
    starts, stops = edges[::2], edges[1::2]
    hit = ((starts <= a) & (a < stops)) | ((starts <= b) & (b < stops))
    rows = np.concatenate(
        [np.arange(lo, hi) for lo, hi in zip(starts[hit], stops[hit], strict=True)]
    )
    return track.set_keys(
        rows,
        tangent="aligned",
        left=np.array(track.left_handles[rows]),
        right=np.array(track.right_handles[rows]),
    )


def _pin_step(track: Track, a: int, b: int, frame: float, miss: float) -> TrackEdit:
    """One least-change step of pin_curve: move the inner handles' values to close miss."""
    frames, values = np.asarray(track.frames), np.asarray(track.values)
    p0 = np.array([frames[a], values[a]])
    p1 = np.array([frames[b], values[b]])
    right = np.array(track.right_handles[a])
    left = np.array(track.left_handles[b])
    u = _segment_u(p0, right, left, p1, frame)
    # correct_segment scales an over-long handle towards its key: its value counts that much.
    span = p1[0] - p0[0]
    scale0 = min(1.0, span / (right[0] - p0[0])) if right[0] - p0[0] > span else 1.0
    scale1 = min(1.0, span / (p1[0] - left[0])) if p1[0] - left[0] > span else 1.0
    w0 = 3.0 * (1.0 - u) ** 2 * u * scale0
    w1 = 3.0 * (1.0 - u) * u * u * scale1
    step = miss / (w0 * w0 + w1 * w1)
    new_right = right + np.array([0.0, w0 * step])
    new_left = left + np.array([0.0, w1 * step])
    modes = list(track.tangents[a : b + 1])
    handles_left = np.array(track.left_handles[a : b + 1])
    handles_right = np.array(track.right_handles[a : b + 1])
    handles_right[0] = new_right
    handles_left[1] = new_left
    for i, (mode, moved, other) in enumerate(
        ((modes[0], handles_right, handles_left), (modes[1], handles_left, handles_right))
    ):
        key = np.array([frames[a + i], values[a + i]])
        if mode in _COMPUTED:
            mode = "aligned"
        elif mode == "linear":
            mode = "free"
        if mode == "aligned":
            other[i] = align_opposite(key, moved[i], other[i])
        modes[i] = mode
    return track.set_keys([a, b], left=handles_left, right=handles_right, tangent=modes)


# --- filters -----------------------------------------------------------------------------------

_MAX_SAMPLES = 50_000_000
_FILTER_BLOCK = 32  # samples per block of _linear_filter: its matrix product and its loop balance


def _run_samples(
    track: Track, start: int, end: int, per_frame: int, margin: int
) -> tuple[FloatArray, FloatArray]:
    """(frames, values) of the curve every 1/per_frame frames from the run's first key to past its
    last, with margin more samples on each side (the curve beyond the run, extrapolated past the
    track's ends)."""
    first, last = float(track.frames[start]), float(track.frames[end])
    inner = math.ceil((last - first) * per_frame - 1e-9)
    count = inner + 1 + 2 * margin
    if count > _MAX_SAMPLES:
        raise ValueError(
            f"the run from frame {first:g} to {last:g} needs {count} samples (too many)"
        )
    t = first + (np.arange(count) - margin) / per_frame
    return t, np.asarray(track.evaluate(t))


def _filtered_keys(
    track: Track,
    keys: Any,
    per_frame: int,
    margin: int,
    apply: Any,
) -> TrackEdit:
    """Set the inner keys of every run (ends kept) to apply(samples) read at their frames."""
    runs = _Runs(track, keys)
    frames = np.asarray(track.frames)
    rows: list[IndexArray] = []
    news: list[FloatArray] = []
    for start, end in zip(runs.starts.tolist(), runs.ends.tolist(), strict=True):
        if end - start < 2:
            continue
        t, y = _run_samples(track, start, end, per_frame, margin)
        filtered = apply(y)
        inner = np.arange(start + 1, end)
        rows.append(inner)
        news.append(np.interp(frames[inner], t, filtered))
    if not rows:
        return TrackEdit.unchanged(len(track))
    return track.set_keys(np.concatenate(rows), values=np.concatenate(news))


def _samples_per_frame(value: Any) -> int:
    count = validate.index(value, 10_001, "samples_per_frame")
    if count < 1:
        raise ValueError("samples_per_frame: expected at least 1")
    return count


def gaussian_kernel(sigma: float, truncate: float = 4.0) -> FloatArray:
    """The normalised Gaussian of sigma samples, cut at truncate·sigma (radius rounded)."""
    radius = int(truncate * sigma + 0.5)
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    weights = np.exp(-0.5 * (x / sigma) ** 2)
    return weights / weights.sum()


def smooth(
    track: Track, keys: Iterable[int] | int, sigma: float, samples_per_frame: int = 1
) -> TrackEdit:
    """Gaussian smoothing over each run of selected keys, its first and last keys kept.

    The curve is sampled every 1/samples_per_frame frames over the run and, past its ends, as
    far as the kernel reaches (the unselected curve beyond, as Blender's smooth samples it); the
    samples are convolved with a Gaussian of sigma frames cut at 4 sigma (scipy's
    ``gaussian_filter1d``), and each inner key takes the result at its frame (linear between
    samples). Runs of fewer than three keys are left as they are.
    """
    width = validate.positive(sigma, "sigma")
    per_frame = _samples_per_frame(samples_per_frame)
    kernel = gaussian_kernel(width * per_frame)
    radius = kernel.size // 2

    def apply(y: FloatArray) -> FloatArray:
        out = np.array(y)
        out[radius : y.size - radius] = np.convolve(y, kernel, mode="valid")
        return out

    return _filtered_keys(track, keys, per_frame, radius, apply)


def butterworth_sections(order: int, cutoff: float) -> FloatArray:
    """(sections, 6) biquads [b0, b1, b2, 1, a1, a2] of a digital Butterworth low-pass of order
    with cutoff in cycles per sample (< 0.5), by the bilinear transform of the analog prototype
    with pre-warping (the design of scipy's ``butter``, gain in the first section)."""
    n = validate.index(order, 33, "order")
    if n < 1:
        raise ValueError("order: expected 1 … 32")
    fc = validate.positive(cutoff, "cutoff", 0.5)
    warped = 4.0 * math.tan(math.pi * fc)  # analog cutoff for the bilinear map with fs = 2
    analog = -np.exp(1j * math.pi * np.arange(-n + 1, n, 2) / (2 * n)) * warped
    poles = (4.0 + analog) / (4.0 - analog)
    gain = float(np.real(warped**n / np.prod(4.0 - analog)))
    upper = poles[poles.imag > 1e-14]
    real = poles[np.abs(poles.imag) <= 1e-14].real
    sections = []
    for p in upper:
        sections.append([1.0, 2.0, 1.0, 1.0, -2.0 * p.real, abs(p) ** 2])
    for p in real:
        sections.append([1.0, 1.0, 0.0, 1.0, -p, 0.0])
    out = np.array(sections, dtype=np.float64)
    out[0, :3] *= gain
    return out


def _state_space(sections: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    """(A, B, C, D) of the biquads in series (each in transposed direct form II)."""
    a_total = np.zeros((0, 0))
    b_total = np.zeros(0)
    c_total = np.zeros(0)
    d_total = 1.0
    for b0, b1, b2, _, a1, a2 in sections.tolist():
        a_i = np.array([[-a1, 1.0], [-a2, 0.0]])
        b_i = np.array([b1 - a1 * b0, b2 - a2 * b0])
        c_i = np.array([1.0, 0.0])
        m = a_total.shape[0]
        a_new = np.zeros((m + 2, m + 2))
        a_new[:m, :m] = a_total
        a_new[m:, :m] = np.outer(b_i, c_total)
        a_new[m:, m:] = a_i
        b_total = np.concatenate([b_total, b_i * d_total])
        c_total = np.concatenate([b0 * c_total, c_i])
        d_total = b0 * d_total
        a_total = a_new
    return a_total, b_total, c_total, d_total


def _linear_filter(
    system: tuple[FloatArray, FloatArray, FloatArray, float], u: FloatArray, state: FloatArray
) -> FloatArray:
    """y of x' = A x + B u, y = C x + D u from the initial state, vectorised in blocks: each block's
    zero-state response is a matrix product with its impulse response, the block start states a
    prefix scan (no loop over samples)."""
    a, b, c, d = system
    n = u.size
    length = max(1, min(_FILTER_BLOCK, n))
    m = a.shape[0]
    powers = np.empty((length + 1, m, m))
    powers[0] = np.eye(m)
    for j in range(length):
        powers[j + 1] = a @ powers[j]
    free = np.einsum("i,jik->jk", c, powers[:length])  # C A^j, (length, m)
    impulse = np.empty(length)
    impulse[0] = d
    impulse[1:] = free[:-1] @ b
    lag = np.arange(length)[:, np.newaxis] - np.arange(length)[np.newaxis, :]
    toeplitz = np.where(lag >= 0, impulse[np.clip(lag, 0, None)], 0.0)
    carry = np.einsum("jik,k->ji", powers[length - 1 :: -1][:length], b)  # A^(L-1-j) B
    blocks = -(-n // length)
    padded = np.zeros(blocks * length)
    padded[:n] = u
    rows = padded.reshape(blocks, length)
    out = rows @ toeplitz.T
    ends = rows @ carry
    # Block start states S_b = Σ_{j ≤ b} (A^L)^(b − j) F_j with F = (state, ends[:-1]): a prefix
    # scan by doubling (log2(blocks) matrix products instead of a loop over blocks).
    starts = np.vstack([np.asarray(state, dtype=np.float64)[np.newaxis], ends[:-1]])
    step = powers[length]
    shift = 1
    while shift < blocks:
        starts[shift:] = starts[shift:] + starts[:-shift] @ step.T
        step = step @ step
        shift *= 2
    out += starts @ free.T
    return out.ravel()[:n]


def zero_phase_filter(sections: FloatArray, y: FloatArray) -> FloatArray:
    """The biquads run forwards then backwards over y (zero phase), as scipy's ``sosfiltfilt``:
    odd extension by 3 × (taps) samples at each end, each pass starting in the steady state of
    its first sample."""
    system = _state_space(sections)
    a, b, _, _ = system
    taps = (
        2 * sections.shape[0]
        + 1
        - int(min((sections[:, 2] == 0).sum(), (sections[:, 5] == 0).sum()))
    )
    pad = 3 * taps
    if y.size <= pad:
        raise ValueError(f"y: expected more than {pad} samples for this filter")
    head = 2.0 * y[0] - y[pad:0:-1]
    tail = 2.0 * y[-1] - y[-2 : -pad - 2 : -1]
    ext = np.concatenate([head, y, tail])
    steady = np.linalg.solve(np.eye(a.shape[0]) - a, b)
    forward = _linear_filter(system, ext, steady * ext[0])
    backward = _linear_filter(system, forward[::-1], steady * forward[-1])[::-1]
    return backward[pad:-pad]


def butterworth(
    track: Track,
    keys: Iterable[int] | int,
    cutoff: float,
    order: int = 4,
    samples_per_frame: int = 1,
) -> TrackEdit:
    """Zero-phase Butterworth low-pass over each run of selected keys, its first and last keys
    kept; cutoff in cycles per frame (Blender's 3 Hz at 24 fps is 0.125).

    The curve is sampled as ``smooth`` samples it, with a margin of one cutoff period (at least
    3 × (order + 1) samples) of the curve beyond each end of the run; the samples are filtered
    forwards and backwards (scipy's ``sosfiltfilt`` of ``butter(order, cutoff)``, implemented
    here in numpy: no scipy in core) and each inner key takes the result at its frame.
    """
    per_frame = _samples_per_frame(samples_per_frame)
    fc = validate.positive(cutoff, "cutoff", 0.5 * per_frame)
    sections = butterworth_sections(order, fc / per_frame)
    margin = max(math.ceil(per_frame / fc), 3 * (int(order) + 1))
    return _filtered_keys(track, keys, per_frame, margin, lambda y: zero_phase_filter(sections, y))


# --- baking, decimation, cleaning --------------------------------------------------------------

BAKE_HANDLES = ("auto", "linear")
"""Baked keys' handles: auto-clamped Bézier keys, or linear segments."""
_CHECK_DENSITY = 8  # check samples per frame of decimate and clean (and at every key)
_CHECK_MARGIN = 0.98  # a check sample may use this much of the tolerance: room between samples


def bake_keys(
    track: Track, start: float, end: float, step: float = 1.0, handles: str = "auto"
) -> TrackEdit:
    """Replace the keys in [start, end] with a key every step frames from start (end too if on
    the grid) holding the curve's values; handles "auto" (auto-clamped Bézier) or "linear"
    (linear segments). ``targets`` are the baked keys."""
    a = validate.finite(start, "start")
    b = validate.finite(end, "end")
    h = validate.positive(step, "step")
    validate.choice(handles, BAKE_HANDLES, "handles")
    if b < a:
        raise ValueError(f"end: expected a frame at or after start {a:g}, got {b:g}")
    count = math.floor((b - a) / h + 1e-9) + 1
    if count > _MAX_SAMPLES:
        raise ValueError(f"step: {count} keys is too many")
    frames = a + h * np.arange(count)
    values = np.asarray(track.evaluate(frames))
    tangent, interpolation = (
        ("auto-clamped", "bezier") if handles == "auto" else ("linear", "linear")
    )
    columns: dict[str, Any] = {}
    for column in KEY_COLUMNS:
        if column.kind == "name":
            name = tangent if column.name == "tangent" else interpolation
            data: Any = np.full(count, column.code(name), dtype=np.int8)
        elif column.kind == "handle":
            data = np.tile([1.0 if column.name == "right" else -1.0, 0.0], (count, 1)) * h / 3
        elif column.name == "frames":
            data = frames - frames[0]
        elif column.name == "values":
            data = values
        else:
            data = np.full(count, float(column.default))
        data.flags.writeable = False
        columns[column.name] = data
    old = np.asarray(track.frames)
    inside = (old >= a - KEY_MERGE) & (old <= b + KEY_MERGE)
    record = track.paste_keys(KeyClipboard(columns), a)
    survivors = record.index_map[np.flatnonzero(inside)]
    survivors = survivors[survivors >= 0]
    if survivors.size:
        record = record.then(track.delete_keys(survivors))
    return record


class _Checks:
    """Check samples of a track's curve: every key, _CHECK_DENSITY per frame between them, a
    few past each end; per original segment, where its samples start."""

    def __init__(self, track: Track) -> None:
        frames = np.asarray(track.frames)
        gaps = np.diff(frames)
        per = np.maximum(2, np.ceil(gaps * _CHECK_DENSITY)).astype(np.intp)
        self.start = np.concatenate([[0], np.cumsum(per)])  # samples of segment j: start[j] …
        seg = np.repeat(np.arange(gaps.size), per)
        offset = np.arange(seg.size) - self.start[seg]
        t = frames[seg] + gaps[seg] * (offset / per[seg])
        self.t = np.concatenate([t, frames[-1:]])
        self.seg = seg
        self.y = np.asarray(track.evaluate(self.t))
        reach = max(1.0, float(frames[-1] - frames[0]))
        self.outside = np.concatenate(
            [
                frames[0] - reach * np.array([2.0, 1.0, 0.5]),
                frames[-1] + reach * np.array([0.5, 1.0, 2.0]),
            ]
        )
        self.y_outside = np.asarray(track.evaluate(self.outside))


def _slopes(track: Track) -> tuple[FloatArray, FloatArray]:
    """Each key's incoming and outgoing slope (value per frame) on the track's curve."""
    frames = np.asarray(track.frames)
    k = frames.size
    out = np.asarray(track.evaluate(frames, 1))
    into = np.array(out)
    if k > 1:
        gaps = np.diff(frames)
        into[1:] = np.asarray(track.evaluate(frames[1:] - 1e-7 * gaps, 1))
        out[-1] = into[-1]
        into[0] = out[0]
    return into, out


def _hermite_errors(
    checks: _Checks,
    frames: FloatArray,
    values: FloatArray,
    slopes: tuple[FloatArray, FloatArray],
    p: IndexArray,
    n: IndexArray,
) -> FloatArray:
    """Largest |Hermite(p → n) − curve| over the check samples between keys p and n (original
    indices), the Hermite with the curve's slopes at p (outgoing) and n (incoming)."""
    if p.size == 0:
        return np.empty(0)
    lo, hi = checks.start[p], checks.start[n]
    lengths = hi - lo
    first = np.zeros(p.size, dtype=np.intp)
    np.cumsum(lengths[:-1], out=first[1:])
    owner = np.repeat(np.arange(p.size), lengths)
    rows = np.arange(owner.size, dtype=np.intp)
    rows += np.take(lo - first, owner)
    x0 = frames[p]
    scale = 1.0 / (frames[n] - x0)
    span = frames[n] - x0
    y0 = values[p]
    m0 = slopes[1][p] * span
    d = values[n] - y0
    m1 = slopes[0][n] * span
    c3 = m0 + m1 - 2.0 * d
    c2 = 3.0 * d - 2.0 * m0 - m1
    # Hermite in Horner form: y0 + u (m0 + u (c2 + u c3)), u = (t − x0) / span.
    u = np.take(checks.t, rows)
    u -= np.take(x0, owner)
    u *= np.take(scale, owner)
    h = np.take(c3, owner)
    h *= u
    h += np.take(c2, owner)
    h *= u
    h += np.take(m0, owner)
    h *= u
    h += np.take(y0, owner)
    h -= np.take(checks.y, rows)
    np.abs(h, out=h)
    return np.maximum.reduceat(h, first)


def decimate(track: Track, tolerance: float | None = None, ratio: float | None = None) -> TrackEdit:
    """Remove keys while the curve stays within tolerance of the original at every frame of the
    keyed range (outside it, for non-cyclic extrapolation, unchanged); with ratio instead, keep
    that fraction of the keys (the least harmful go first).

    Fitting: a key that stays gets handles along the original curve's tangent on each side,
    reaching a third of the way to its new neighbours (x linear in u: a cubic Hermite with the
    curve's slopes, C1 wherever the original was), aligned (free at a corner); a segment no key
    left keeps its handles. Removal is greedy, least error first: each round removes every key
    whose removal costs least among its neighbours, within tolerance, and re-prices only the
    neighbours (rounds, not a loop over keys). The check is at every key and 8 samples per
    frame, each within 98 % of tolerance. Only Bézier and linear segments with finite end
    slopes are merged (Blender's decimate skips the others too); their keys stay as they are.
    """
    if (tolerance is None) == (ratio is None):
        raise ValueError("tolerance, ratio: give exactly one")
    k = len(track)
    if k < 3:
        return TrackEdit.unchanged(k)
    limit = math.inf
    wanted = 2
    if tolerance is not None:
        limit = _CHECK_MARGIN * validate.positive(tolerance, "tolerance")
    else:
        keep = validate.positive(ratio, "ratio", 1.0 + 1e-12)
        wanted = max(2, math.ceil(keep * k - 1e-9))
    frames, values = np.asarray(track.frames), np.asarray(track.values)
    slopes = _slopes(track)
    checks = _Checks(track)
    codes = track.column("interpolation")[:-1]
    mergeable = np.isin(codes, [INTERPOLATIONS.index("bezier"), INTERPOLATIONS.index("linear")])
    mergeable &= np.isfinite(slopes[1][:-1]) & np.isfinite(slopes[0][1:])
    blocked = np.concatenate([[0], np.cumsum(~mergeable)])

    kept = np.arange(k)
    cost = np.full(k, np.inf)

    def price(ranks: IndexArray) -> None:
        ranks = ranks[(ranks > 0) & (ranks < kept.size - 1)]
        p, n = kept[ranks - 1], kept[ranks + 1]
        ok = blocked[n] == blocked[p]
        cost[ranks] = np.inf
        cost[ranks[ok]] = _hermite_errors(checks, frames, values, slopes, p[ok], n[ok])

    price(np.arange(k))
    while kept.size > wanted:
        c = cost[: kept.size]
        tie = (np.arange(c.size) % 2 == 0).astype(np.float64)
        left = np.concatenate([[np.inf], c[:-1]])
        right = np.concatenate([c[1:], [np.inf]])
        tie_left = np.concatenate([[1.0], tie[:-1]])
        tie_right = np.concatenate([tie[1:], [1.0]])
        minimum = ((c < left) | ((c == left) & (tie < tie_left))) & (
            (c < right) | ((c == right) & (tie < tie_right))
        )
        minimum &= np.isfinite(c) & (c <= limit)
        chosen = np.flatnonzero(minimum)
        if chosen.size == 0:
            break
        if kept.size - chosen.size < wanted:
            chosen = np.sort(chosen[np.argsort(c[chosen], kind="stable")[: kept.size - wanted]])
        stay = np.ones(kept.size, dtype=bool)
        stay[chosen] = False
        old_cost = c[stay]
        kept = kept[stay]
        cost[: kept.size] = old_cost
        cost[kept.size :] = np.inf
        new_rank = np.cumsum(stay) - 1
        touched = np.unique(np.concatenate([new_rank[chosen], new_rank[chosen] + 1]))
        price(touched)
    if kept.size == k:
        return TrackEdit.unchanged(k)
    return _apply_decimation(track, kept, slopes)


def _apply_decimation(
    track: Track, kept: IndexArray, slopes: tuple[FloatArray, FloatArray]
) -> TrackEdit:
    """Delete the keys not kept and give the merged segments' keys their Hermite handles."""
    frames, values = np.asarray(track.frames), np.asarray(track.values)
    left = np.array(track.left_handles[kept])
    right = np.array(track.right_handles[kept])
    modes = [track.tangents[i] for i in kept.tolist()]
    codes = np.array(track.column("interpolation")[kept])
    merged = np.diff(kept) > 1
    p, n = kept[:-1][merged], kept[1:][merged]
    third = (frames[n] - frames[p]) / 3.0
    rank = np.flatnonzero(merged)
    right[rank] = np.column_stack([frames[p] + third, values[p] + slopes[1][p] * third])
    left[rank + 1] = np.column_stack([frames[n] - third, values[n] - slopes[0][n] * third])
    linear = INTERPOLATIONS.index("linear")
    # A linear end key extrapolates towards its neighbour; as a Bézier key, along its outer
    # handle: point that handle along the same line so the extrapolation stays.
    if merged.size and merged[0] and codes[0] == linear:
        slope = float(track.evaluate(frames[0] - 1.0, 1))
        left[0] = (frames[0] - third[0], values[0] - slope * third[0])  # key 0 is always kept
    if merged.size and merged[-1] and codes[-1] == linear:
        slope = float(track.evaluate(frames[-1] + 1.0, 1))
        right[-1] = (frames[-1] + third[-1], values[-1] + slope * third[-1])
        codes[-1] = INTERPOLATIONS.index("bezier")
    codes[rank] = INTERPOLATIONS.index("bezier")
    touched = np.zeros(kept.size, dtype=bool)
    touched[rank] = touched[rank + 1] = True
    names = [INTERPOLATIONS[c] for c in codes.tolist()]
    _freeze(track, kept, modes, names, left, right, touched)
    removed = np.setdiff1d(np.arange(len(track)), kept)
    record = track.delete_keys(removed)
    return record.then(
        track.set_keys(
            np.arange(kept.size), left=left, right=right, tangent=modes, interpolation=names
        )
    )


def _freeze(
    track: Track,
    kept: IndexArray,
    modes: list[str],
    names: list[str],
    left: FloatArray,
    right: FloatArray,
    touched: Any,
) -> None:
    """Turn the touched keys, and every computed key whose handles would not come out as given,
    aligned (free when the handles are not collinear), in place, so the given handles hold."""
    frames = np.asarray(track.frames)[kept]
    values = np.asarray(track.values)[kept]
    points = np.column_stack([frames, values])

    def fix(rows: IndexArray) -> None:
        a = left[rows] - points[rows]
        b = right[rows] - points[rows]
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        size = np.hypot(a[:, 0], a[:, 1]) * np.hypot(b[:, 0], b[:, 1])
        dot = (a * b).sum(axis=1)
        straight = (size == 0.0) | ((np.abs(cross) <= 1e-9 * size) & (dot <= 0.0))
        for i, line in zip(rows.tolist(), straight.tolist(), strict=True):
            modes[i] = "aligned" if line else "free"

    explicit = np.array([m in ("aligned", "free") for m in modes])
    fix(np.flatnonzero(np.asarray(touched) & ~explicit))
    for _ in range(len(modes) + 1):
        got_left, got_right = compute_handles(
            frames, values, modes, names, left, right, track.extrapolation
        )
        computed = np.array([m not in ("aligned", "free") for m in modes])
        moved = computed & (np.any(got_left != left, axis=1) | np.any(got_right != right, axis=1))
        if not np.any(moved):
            return
        fix(np.flatnonzero(moved))


def clean(track: Track, tolerance: float) -> TrackEdit:
    """Remove the keys whose removal leaves the curve within tolerance of the original (at every
    key, 8 samples per frame and past the ends): the handles of the keys that stay are not
    re-fitted (their tangent modes recompute them), unlike ``decimate``.

    Rounds: every fourth remaining key is tried at once (a removal reshapes at most the two
    segments either side of each neighbour, so their windows do not meet), against the original
    curve so errors cannot add up; a round whose result strays anywhere (a coupling the windows
    miss, such as cycles) is undone and its keys are kept. Natural keys and their neighbours are
    kept (a natural run is solved as a whole).
    """
    limit = _CHECK_MARGIN * validate.positive(tolerance, "tolerance")
    k = len(track)
    if k < 3:
        return TrackEdit.unchanged(k)
    checks = _Checks(track)
    natural = np.array([mode == "natural" for mode in track.tangents])
    fixed = (
        natural | np.concatenate([natural[1:], [False]]) | np.concatenate([[False], natural[:-1]])
    )
    every = np.concatenate([checks.t, checks.outside])
    reference = np.concatenate([checks.y, checks.y_outside])
    current = track.copy()
    kept = np.arange(k)
    blocked = fixed.copy()
    quiet = 0
    phase = 0
    while quiet < 4 and kept.size > 2:
        ranks = np.arange(1, kept.size - 1)
        ranks = ranks[(ranks % 4 == phase) & ~blocked[kept[ranks]]]
        phase = (phase + 1) % 4
        quiet += 1
        if ranks.size == 0:
            continue
        trial = current.copy()
        trial.delete_keys(ranks)
        err = np.abs(np.asarray(trial.evaluate(every)) - reference)
        frames = np.asarray(current.frames)
        lo = np.where(ranks >= 2, frames[np.maximum(ranks - 2, 0)], -np.inf)
        hi = np.where(ranks <= kept.size - 3, frames[np.minimum(ranks + 2, kept.size - 1)], np.inf)
        order = np.argsort(every, kind="stable")
        sorted_t, sorted_err = every[order], err[order]
        start = np.searchsorted(sorted_t, lo, side="left")
        stop = np.searchsorted(sorted_t, hi, side="right")
        worst = _window_max(sorted_err, start, stop)
        accepted = ranks[worst <= limit]
        if accepted.size == 0:
            continue
        attempt = current.copy()
        attempt.delete_keys(accepted)
        if float(np.abs(np.asarray(attempt.evaluate(every)) - reference).max()) > limit:
            blocked[kept[accepted]] = True
            continue
        current = attempt
        kept = np.delete(kept, accepted)
        quiet = 0
    if kept.size == k:
        return TrackEdit.unchanged(k)
    return track.delete_keys(np.setdiff1d(np.arange(k), kept))


def _window_max(values: FloatArray, start: IndexArray, stop: IndexArray) -> FloatArray:
    """max(values[start[i]:stop[i]]) per window (0 for an empty one); windows may overlap."""
    out = np.zeros(start.size)
    if values.size == 0:
        return out
    lengths = np.maximum(stop - start, 0)
    owner = np.repeat(np.arange(start.size), lengths)
    first = np.zeros(start.size, dtype=np.intp)
    np.cumsum(lengths[:-1], out=first[1:])
    rows = np.arange(owner.size) + np.take(start - first, owner)
    gathered = np.take(values, rows)
    filled = lengths > 0
    out[filled] = np.maximum.reduceat(gathered, first[filled])
    return out


# --- handle tools ---------------------------------------------------------------------------

_SOLVED_MODES = ("auto", "auto-clamped", "natural")


def _hand_set_modes(track: Track, rows: np.ndarray) -> list[str]:
    """The tangent mode each key takes once its handles are set by hand."""
    out = []
    for row in rows.tolist():
        mode = track.tangents[row]
        out.append("aligned" if mode in _SOLVED_MODES else "free" if mode == "linear" else mode)
    return out


def _unflat_rows(track: Track, keys: Iterable[int] | int) -> np.ndarray:
    rows = validate.indices(keys, len(track), "keys")
    flat = np.array([track.tangents[r] == "flat" for r in rows.tolist()], dtype=bool)
    return rows[~flat] if rows.size else rows


def flatten_handles(track: Track, keys: Iterable[int] | int) -> TrackEdit:
    """Make the selected keys' handles horizontal (each keeps its reach in frames): the curve is
    level at those keys (module doc: the modes)."""
    rows = _unflat_rows(track, keys)
    if rows.size == 0:
        return TrackEdit.unchanged(len(track))
    values = np.asarray(track.values)[rows]
    left = np.array(track.left_handles[rows])
    right = np.array(track.right_handles[rows])
    left[:, 1] = values
    right[:, 1] = values
    return track.set_keys(rows, left=left, right=right, tangent=_hand_set_modes(track, rows))


def equalize_handles(track: Track, keys: Iterable[int] | int) -> TrackEdit:
    """Give each selected key's two handles the same reach in frames, the mean of the two, each
    along its own slope (a handle of no reach takes the other's slope), so the key's tangent is
    kept and its ease balanced (module doc: the modes)."""
    rows = _unflat_rows(track, keys)
    if rows.size == 0:
        return TrackEdit.unchanged(len(track))
    frames = np.asarray(track.frames)[rows]
    values = np.asarray(track.values)[rows]
    left = np.array(track.left_handles[rows])
    right = np.array(track.right_handles[rows])
    back = np.column_stack([frames, values]) - left  # key − left handle: points forward
    ahead = right - np.column_stack([frames, values])
    reach_left, reach_right = back[:, 0], ahead[:, 0]
    mean = 0.5 * (reach_left + reach_right)
    slope_left = np.divide(back[:, 1], reach_left, out=np.zeros_like(mean), where=reach_left > 0)
    slope_right = np.divide(
        ahead[:, 1], reach_right, out=np.zeros_like(mean), where=reach_right > 0
    )
    slope_left = np.where(reach_left > 0, slope_left, slope_right)
    slope_right = np.where(reach_right > 0, slope_right, slope_left)
    new_left = np.column_stack([frames - mean, values - mean * slope_left])
    new_right = np.column_stack([frames + mean, values + mean * slope_right])
    modes = _hand_set_modes(track, rows)
    return track.set_keys(rows, left=new_left, right=new_right, tangent=modes)
