"""The per-track item of the graph editor: it draws one track, hit-tests it, and repaints from
edit records.

A ``TrackItem`` draws the live ``Track`` it is given (curve with the extrapolated ends dimmed,
every key, the selected keys' shaping handles, continuity badges) in device pixels, so keys and
handles keep a fixed screen size at any zoom. It keeps no copy of the track: after an edit,
``follow(record)`` resamples the curve and repaints only the strip of frames the record's
``span`` and touched keys cover, and re-judges the continuity labels only next to the keys the
record touched. What it caches (samples, labels, each key's drawn reach) is of its own drawing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from pyqtgraph.Qt.internals import PrimitiveArray
from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QImage, QPainter, QPen, QPixmap, QTransform
from PySide6.QtWidgets import QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from app.theme import BACKGROUND, SELECTION, TEXT
from core.continuity import classify_joints
from core.easing import ease_value, resolve_easing
from core.edits import TrackEdit
from core.handles import correct_segment
from core.track import Track

__all__ = [
    "BADGE_TEXT",
    "HIT_RADIUS",
    "ItemHit",
    "TrackItem",
    "judge_continuity",
    "key_continuity",
    "map_points",
]

FloatArray = NDArray[np.float64]
IndexArray = NDArray[np.intp]

KEY_SIZE = 7.0  # key squares, pixels
HANDLE_RADIUS = 3.5  # handle dots, pixels
HIT_RADIUS = 7.0  # how close (pixels) a press must be to pick a key or a handle
BADGE_SPACING = 30.0  # badges are drawn only when neighbouring keys are this many pixels apart
EXTRAPOLATED_ALPHA = 0.4  # the curve before the first and after the last key: this much opacity
_KEY_REACH = 6.0  # pixels a key square or handle dot (with outline) reaches from its centre
_BADGE_REACH = 32.0  # pixels a continuity badge reaches to the right of its key
BADGE_TEXT = {"C2": "C2", "C1": "C1", "G1": "G1", "C0": "C0", "none": "step"}


@dataclass(frozen=True)
class ItemHit:
    """What of one track lies under a point: a "key" or a selected key's "handle" ("left" or
    "right" side), and how far from the point it is, in pixels."""

    distance: float
    kind: str
    index: int
    side: str | None


# --- continuity ------------------------------------------------------------------------------


def key_continuity(track: Track) -> list[str]:
    """Continuity label per key ("" at the two ends) from the key segments' one-sided derivatives.

    Each segment is read as a planar curve in (frame, value) with its parameter scaled to frames:
    Bézier segments by their (over-long-corrected) control points, linear ones as lines, constant
    ones as a flat line ending at the left key's value, easing presets by their frame derivatives.
    So "G1" means the tangent direction is continuous but the handles' frame speeds differ.
    """
    return judge_continuity(track)[0]


def judge_continuity(
    track: Track,
    labels: Sequence[str] | None = None,
    joints: IndexArray | None = None,
    scale: float = float("nan"),
) -> tuple[list[str], float]:
    """``key_continuity`` labels and the curve size they were judged at (NaN: not judged).

    Given labels judged at size ``scale`` that are still right except at the interior keys
    ``joints``, only those are judged again, unless the curve's size changed (all are then).
    """
    k = len(track)
    if k < 3:
        return [""] * k, 0.0
    frames, values = track.frames, track.values
    p0 = np.column_stack([frames[:-1], values[:-1]])
    p3 = np.column_stack([frames[1:], values[1:]])
    h0, h1 = correct_segment(p0, track.right_handles[:-1], track.left_handles[1:], p3)
    # The diagonal of the keys' and corrected handles' bounding box (per column: fewer passes).
    low = [min(float(frames[0]), float(h0[:, 0].min()), float(h1[:, 0].min()))]
    high = [max(float(frames[-1]), float(h0[:, 0].max()), float(h1[:, 0].max()))]
    low.append(min(float(values.min()), float(h0[:, 1].min()), float(h1[:, 1].min())))
    high.append(max(float(values.max()), float(h0[:, 1].max()), float(h1[:, 1].max())))
    size = float(np.linalg.norm(np.array(high) - np.array(low)))
    if joints is None or labels is None or len(labels) != k or size != scale:
        joints = np.arange(1, k - 1)
        result = [""] * k
    else:
        joints = np.unique(joints[(joints >= 1) & (joints <= k - 2)])
        result = list(labels)
    if joints.size == 0:
        return result, size
    segments = np.union1d(joints - 1, joints)
    start, end = _segment_derivatives(track, segments, p0, p3, h0, h1)
    if not (np.all(np.isfinite(start)) and np.all(np.isfinite(end))):
        return [""] * k, float("nan")
    left = end[np.searchsorted(segments, joints - 1)]
    right = start[np.searchsorted(segments, joints)]
    for j, label in zip(joints.tolist(), classify_joints(left, right, scale=size), strict=True):
        result[j] = label
    return result, size


def _segment_derivatives(
    track: Track,
    segments: IndexArray,
    p0: FloatArray,
    p3: FloatArray,
    h0: FloatArray,
    h1: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Rows (P, P', P'') at the start and at the end of the chosen segments, (n, 3, 2) each."""
    p0, p3, h0, h1 = p0[segments], p3[segments], h0[segments], h1[segments]
    m = segments.size
    dx = (p3[:, 0] - p0[:, 0])[:, np.newaxis]
    start = np.zeros((m, 3, 2))
    end = np.zeros((m, 3, 2))
    start[:, 0], end[:, 0] = p0, p3
    start[:, 1] = 3.0 * (h0 - p0) / dx
    start[:, 2] = 6.0 * (h1 - 2.0 * h0 + p0) / dx**2
    end[:, 1] = 3.0 * (p3 - h1) / dx
    end[:, 2] = 6.0 * (p3 - 2.0 * h1 + h0) / dx**2
    names = track.interpolations
    for i, s in enumerate(segments.tolist()):
        name = names[s]
        if name == "bezier":
            continue
        if name in ("linear", "constant"):
            slope = (p3[i, 1] - p0[i, 1]) / dx[i, 0] if name == "linear" else 0.0
            start[i, 1] = end[i, 1] = (1.0, slope)
            start[i, 2] = end[i, 2] = 0.0
            if name == "constant":
                end[i, 0, 1] = p0[i, 1]
            continue
        family, direction = resolve_easing(name)
        duration = float(dx[i, 0])
        ends = np.array([0.0, duration])
        params = {
            "begin": float(p0[i, 1]),
            "change": float(p3[i, 1] - p0[i, 1]),
            "back": float(track.backs[s]),
            "amplitude": float(track.amplitudes[s]),
            "period": float(track.periods[s]),
            "duration": duration,
        }
        d1 = ease_value(family, direction, ends, n=1, **params)
        d2 = ease_value(family, direction, ends, n=2, **params)
        start[i, 1], end[i, 1] = (1.0, d1[0]), (1.0, d1[1])
        start[i, 2], end[i, 2] = (0.0, d2[0]), (0.0, d2[1])
    return start, end


def _still_judged(record: TrackEdit, judged: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Per key after the edit, whether its label from before still holds: an interior key whose
    neighbours are the same keys as before, none of the three touched, and judged before."""
    k = record.count
    valid = np.zeros(k, dtype=bool)
    if k < 3 or judged.size != record.old_count:
        return valid
    if record.mapping is None:  # every key where it was: each interior key's own label
        valid[1:-1] = judged[1:-1]
        _unjudge_touched(valid, record.touched)
        return valid
    old = np.full(k, -1, dtype=np.intp)
    kept = np.flatnonzero(record.index_map >= 0)
    old[record.index_map[kept]] = kept
    j = np.arange(1, k - 1)
    o = old[j]
    ok = (o >= 1) & (o <= record.old_count - 2) & (old[j - 1] == o - 1) & (old[j + 1] == o + 1)
    ok[ok] = judged[o[ok]]
    valid[j] = ok
    _unjudge_touched(valid, record.touched)
    return valid


def _unjudge_touched(valid: NDArray[np.bool_], touched: IndexArray) -> None:
    """The labels of the touched keys and of their neighbours no longer hold."""
    valid[touched] = False
    valid[touched[touched > 0] - 1] = False
    valid[touched[touched < valid.size - 1] + 1] = False


# --- geometry --------------------------------------------------------------------------------


def _map(transform: QTransform, x: Any, y: Any) -> tuple[Any, Any]:
    """Apply an affine QTransform to coordinate arrays."""
    return (
        transform.m11() * x + transform.m21() * y + transform.dx(),
        transform.m12() * x + transform.m22() * y + transform.dy(),
    )


_OnKeys = tuple[NDArray[np.bool_], IndexArray, FloatArray]  # on a key?, its keys, the others

_DENSE_KEY_ALPHA = 0.35  # keys denser than a pixel: see-through bars over the curves


def column_envelope(x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """A polyline whose x runs one way, reduced to at most four points per device pixel column
    (the first, lowest, highest and last: M4, Jugel et al. 2014), which light the same pixels:
    a long track seen whole draws a few thousand points, not every sample."""
    if x.size < 8:
        return x, y
    columns = np.floor(x)
    if x.size <= 4 * (abs(float(columns[-1] - columns[0])) + 1.0):
        return x, y
    starts = np.flatnonzero(np.diff(columns, prepend=-np.inf))
    counts = np.diff(np.append(starts, x.size))
    ends = starts + counts - 1
    if np.isnan(y).any():
        group = np.repeat(np.arange(starts.size), counts)
        order = np.lexsort((y, group))  # within each column, lowest first and highest last
        lowest, highest = order[starts], order[ends]
    else:  # the first lowest and last highest of each column, with no sort
        lowest = _first_in_groups(y == np.repeat(np.minimum.reduceat(y, starts), counts), starts)
        top = y == np.repeat(np.maximum.reduceat(y, starts), counts)
        highest = x.size - 1 - _first_in_groups(top[::-1], x.size - 1 - ends[::-1])[::-1]
    keep = np.sort(np.column_stack([starts, lowest, highest, ends]), axis=1).ravel()
    keep = keep[np.diff(keep, prepend=-1) > 0]
    return x[keep], y[keep]


def _first_in_groups(hit: NDArray[np.bool_], starts: IndexArray) -> IndexArray:
    """Per group of consecutive entries (starting at ``starts``), the index of its first
    True entry; every group must hold one."""
    found = np.flatnonzero(hit)
    return found[np.searchsorted(found, starts)]


def map_points(transform: QTransform, points: FloatArray) -> FloatArray:
    """Map (N, 2) points through an affine QTransform to (N, 2)."""
    x, y = _map(transform, points[:, 0], points[:, 1])
    return np.column_stack([x, y])


def _merged(a: NDArray[Any], b: NDArray[Any]) -> NDArray[Any]:
    """The sorted distinct values of two sorted arrays (``np.union1d`` by a merge of the two
    runs, not a hash: the sampling grid and a long track's keys, each step of a drag)."""
    if b.size == 0:
        return a
    merged = np.concatenate([a, b])
    merged.sort(kind="stable")
    keep = np.ones(merged.size, dtype=bool)
    keep[1:] = merged[1:] != merged[:-1]
    return merged[keep]


Lines = tuple[FloatArray, FloatArray, FloatArray, FloatArray]  # x0, y0, x1, y1


def _dense_lines(
    x0: FloatArray, y0: FloatArray, x1: FloatArray, y1: FloatArray, height: float
) -> tuple[Lines, Lines]:
    """Device lines (x0, y0) → (x1, y1) to draw antialiased, and upright ones to draw
    without: where many nearly upright lines (within a pixel across) share pixel columns (a
    long track's selected keys seen whole), those are drawn upright through their column's
    pixel centres, which the raster fills several times faster and which light the same
    pixels to a pixel across."""
    upright = np.abs(x1 - x0) < 1.0
    columns = np.floor(0.5 * (x0[upright] + x1[upright])) + 0.5
    if not _dense(columns):
        return (x0, y0, x1, y1), _NO_LINES
    margin = 2.0 * HANDLE_RADIUS + 2.0
    tops = np.clip(y0[upright], -margin, height + margin)
    bottoms = np.clip(y1[upright], -margin, height + margin)
    slanted = ~upright
    return (x0[slanted], y0[slanted], x1[slanted], y1[slanted]), (columns, tops, columns, bottoms)


_NO_LINES: Lines = (np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0))
_DOT_KINDS = ((TEXT, False), (SELECTION, True))  # the handle dots' colours: plain, highlighted


_DOT_MARGIN = 2.0 * HANDLE_RADIUS + 2.0  # device pixels around the device where dots are kept
_MERGED_DOTS = 256  # this many dots of a kind or more are merged one per whole pixel


def _inside(x: FloatArray, y: FloatArray, width: float, height: float) -> NDArray[np.bool_]:
    """Which device points lie inside a width × height device and the dots' margin around it."""
    m = _DOT_MARGIN
    return (x > -m) & (x < width + m) & (y > -m) & (y < height + m)


def _one_per_pixel(
    x: FloatArray, y: FloatArray, width: float, height: float
) -> tuple[FloatArray, FloatArray]:
    """Device points (x, y) inside a width × height device (a margin around it kept); more
    than a few hundred (a long track's selected keys seen whole) are merged to one per whole
    pixel hit, in row order: the same picture to half a pixel, thousands of stamps fewer (a
    raster, not a sort)."""
    margin = _DOT_MARGIN
    inside = _inside(x, y, width, height)
    x, y = x[inside], y[inside]
    if x.size < _MERGED_DOTS:
        return x, y
    across = int(width + 2 * margin) + 2
    cells = np.round(y + margin).astype(np.intp) * across + np.round(x + margin).astype(np.intp)
    hit = np.zeros((int(height + 2 * margin) + 2) * across, dtype=bool)
    hit[cells] = True
    rows, columns = np.divmod(np.flatnonzero(hit), across)
    return columns.astype(np.float64) - margin, rows.astype(np.float64) - margin


_DENSE_PER_COLUMN = 2.0  # more near-upright handle lines per pixel column: drawn upright
_DENSE_LEAST = 256  # fewer are always drawn one by one


def _dense(columns: FloatArray) -> bool:
    """Whether marks at these whole pixel columns are many more than the columns they span
    (at least as many as the columns they are in: no sort needed)."""
    if columns.size < _DENSE_LEAST:
        return False
    return columns.size > _DENSE_PER_COLUMN * (float(np.ptp(columns)) + 1.0)


_DOTS: dict[tuple[str, float], QPixmap] = {}


def _dot(colour: str, painter: QPainter) -> QPixmap:
    """A handle's dot (radius HANDLE_RADIUS, antialiased) in this colour, at the device's
    pixel ratio; made once per colour and ratio."""
    device = painter.device()
    ratio = float(device.devicePixelRatioF()) if device is not None else 1.0
    key = (colour, ratio)
    found = _DOTS.get(key)
    if found is None:
        side = int(np.ceil(2.0 * HANDLE_RADIUS + 2.0))
        found = QPixmap(round(side * ratio), round(side * ratio))
        found.setDevicePixelRatio(ratio)
        found.fill(QColor(0, 0, 0, 0))
        dot = QPainter(found)
        dot.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        dot.setPen(Qt.PenStyle.NoPen)
        dot.setBrush(QColor(colour))
        dot.drawEllipse(QPointF(side / 2.0, side / 2.0), HANDLE_RADIUS, HANDLE_RADIUS)
        dot.end()
        _DOTS[key] = found
    return found


_CORE = 2  # a dot stamped on a whole pixel covers that pixel ± this many, each way, opaquely
_CORES: dict[int, bool] = {}


def _opaque_core(picture: QPixmap, stamp: Any) -> bool:
    """Whether the dot picture, stamped (by ``stamp(painter, picture, x, y)``) centred on a
    whole pixel, paints that pixel and the ``_CORE`` pixels around it each way fully opaque:
    found once per picture by stamping it on a clear image, as the raster will."""
    key = int(picture.cacheKey())
    found = _CORES.get(key)
    if found is None:
        side = 32
        image = QImage(side, side, QImage.Format.Format_ARGB32_Premultiplied)
        image.fill(0)
        probe = QPainter(image)
        probe.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        stamp(probe, picture, np.array([16.0]), np.array([16.0]))
        probe.end()
        bits = np.frombuffer(image.constBits(), dtype=np.uint8).reshape(side, side, 4)
        core = bits[16 - _CORE : 17 + _CORE, 16 - _CORE : 17 + _CORE, 3]
        found = picture.devicePixelRatio() == 1.0 and bool(np.all(core == 255))
        _CORES[key] = found
    return found


def _under_own_dots(
    lines: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    dot_x: FloatArray,
    dot_y: FloatArray,
    stamped: NDArray[np.bool_],
    edges: Sequence[float],
) -> NDArray[np.bool_]:
    """Which upright lines (drawn unsmoothed through pixel centres: the raster lights column
    ⌊x⌋, rows ⌊top⌋ … ⌊bottom⌋ at most) lie wholly inside the opaque core of their own handle's
    dot, stamped later on the whole pixel (dot_x, dot_y) where ``stamped``: lines that leave no
    trace, so they are not drawn. ``edges``: the rows where the device or the painter's clip
    ends across (lines near one are kept)."""
    columns, tops, _, bottoms = lines
    low = np.floor(np.minimum(tops, bottoms))
    high = np.floor(np.maximum(tops, bottoms))
    hidden = (
        stamped
        & (dot_x >= 5.0)  # (placed away from the device's edge, as the core was found)
        & (dot_y >= 5.0)
        & (np.abs(np.floor(columns) - dot_x) <= _CORE)
        & (low >= dot_y - _CORE)
        & (high <= dot_y + _CORE)
    )
    for edge in edges:  # a line cut by an edge may light other pixels: drawn as it is
        hidden &= (high + 2.0 < edge) | (low - 2.0 > edge)
    return hidden


# --- the item --------------------------------------------------------------------------------


class TrackItem(pg.GraphicsObject):
    """One track in the plot: its curve (extrapolated ends dimmed), all its keys, the selected
    keys' handles, continuity badges (module doc).

    Coordinates are (frame, value) in the view box; drawing happens in device pixels, into a
    device-coordinate cache that Qt repaints only where ``update`` marks it.
    """

    def __init__(self, track: Track, colour: str) -> None:
        super().__init__()
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption, True)
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        self._colour = QColor(colour)
        self._selected: frozenset[int] = frozenset()
        self._selected_rows: IndexArray = np.zeros(0, dtype=np.intp)
        self._handles: frozenset[tuple[int, str]] = frozenset()
        self._locked = False
        self._grid: FloatArray = np.zeros(0)
        self._bounds = QRectF()
        self._rects = PrimitiveArray(QRectF, 4)
        self._lines = PrimitiveArray(QLineF, 4)
        self._fragments = PrimitiveArray(QPainter.PixmapFragment, 10)
        self._stamped: tuple[tuple[int, int, float], int] = ((0, 0, 0.0), 0)  # (_stamp)
        self._track = track
        self._shaping = track.shaping_handles()
        self._labels: list[str] = []
        self._judged: NDArray[np.bool_] = np.zeros(0, dtype=bool)
        self._scale = float("nan")
        self._samples: tuple[FloatArray, FloatArray] = (np.zeros(0), np.zeros(0))
        self._stale = False
        self._deferred = False
        self._reach: tuple[FloatArray, FloatArray] = (np.zeros(0), np.zeros(0))
        self._measured: FloatArray = np.zeros(0)  # the key frames _reach and _gap are of
        self._sampled: tuple[FloatArray, FloatArray] = (np.zeros(0), np.zeros(0))  # keys, grid
        # The sample frames, key frames and range of the last patch, and their _on_keys.
        self._patched: tuple[FloatArray, FloatArray, tuple[int, int], _OnKeys] = (
            np.zeros(0),
            np.zeros(0),
            (0, 0),
            (np.zeros(0, dtype=bool), np.zeros(0, dtype=np.intp), np.zeros(0)),
        )
        self._gap = 0.0
        self.reset(track)

    # --- state ---------------------------------------------------------------------------------

    @property
    def track(self) -> Track:
        """The live Track this item draws."""
        return self._track

    @property
    def colour(self) -> QColor:
        """The track's colour (its curve's, undimmed)."""
        return QColor(self._colour)

    @property
    def samples(self) -> tuple[FloatArray, FloatArray]:
        """The (frames, values) the curve is drawn through (the visible range, 2 per pixel)."""
        return self._fresh_samples()

    @property
    def labels(self) -> list[str]:
        """Continuity label per key, "" at the ends (judged again where stale when asked for)."""
        if not self._judged.all():
            stale = np.flatnonzero(~self._judged)
            labels, self._scale = judge_continuity(self._track, self._labels, stale, self._scale)
            self._labels = labels
            self._judged = np.ones(len(labels), dtype=bool)
        return list(self._labels)

    @property
    def shaping(self) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
        """Per key, whether its left / right handle shapes the curve (drawn and pickable)."""
        return self._shaping

    @property
    def selected(self) -> frozenset[int]:
        """The keys drawn selected (with their handles)."""
        return self._selected

    @property
    def locked(self) -> bool:
        """Whether the track is drawn locked (dimmed)."""
        return self._locked

    @property
    def selected_handles(self) -> frozenset[tuple[int, str]]:
        """The handles drawn selected on their own, as (key index, side)."""
        return self._handles

    def set_selected(
        self, indices: frozenset[int], handles: frozenset[tuple[int, str]] = frozenset()
    ) -> None:
        """Which keys are drawn selected (with their handles, highlighted), and which handles
        are selected on their own (drawn highlighted, with their key's other handle)."""
        k = len(self._track)
        chosen = frozenset(i for i in indices if 0 <= i < k)
        picked = frozenset((i, side) for i, side in handles if 0 <= i < k)
        if (chosen, picked) != (self._selected, self._handles):
            self._set_selection(chosen, picked)
            self.update()

    def _set_selection(self, chosen: frozenset[int], picked: frozenset[tuple[int, str]]) -> None:
        """Keep the selection, and its keys as a sorted array (painting reads it every time)."""
        rows = np.fromiter(chosen, dtype=np.intp, count=len(chosen))
        rows.sort()
        self._selected_rows = rows
        self._selected, self._handles = chosen, picked

    def handle_rows(self) -> IndexArray:
        """The keys whose handles are drawn and pickable: the selected ones and those with a
        selected handle, sorted."""
        if not self._handles:
            return self._selected_rows.copy()
        rows = self._selected | {i for i, _ in self._handles}
        return np.array(sorted(rows), dtype=np.intp)

    def handles_in(self, rect: QRectF) -> frozenset[tuple[int, str]]:
        """The drawn handles inside a rectangle of (frame, value) coordinates, edges included."""
        box = rect.normalized()
        rows = self.handle_rows()
        found: set[tuple[int, str]] = set()
        for side, handles, shaping in self._sides():
            chosen = rows[shaping[rows]]
            points = handles[chosen]
            inside = (
                (points[:, 0] >= box.left())
                & (points[:, 0] <= box.right())
                & (points[:, 1] >= box.top())
                & (points[:, 1] <= box.bottom())
            )
            found.update((int(i), side) for i in chosen[inside])
        return frozenset(found)

    def _sides(self) -> tuple[tuple[str, FloatArray, NDArray[np.bool_]], ...]:
        track = self._track
        return (
            ("left", track.left_handles, self._shaping[0]),
            ("right", track.right_handles, self._shaping[1]),
        )

    def set_value_map(self, scale: float, offset: float) -> None:
        """Draw the values as scale · value + offset (normalized or stacked; 1, 0: as they
        are), by the item's own transform: hit-tests, the box and the badges follow it."""
        transform = QTransform(1.0, 0.0, 0.0, float(scale), 0.0, float(offset))
        if transform != self.transform():
            self.setTransform(transform)
            self.resample()

    def set_locked(self, locked: bool) -> None:
        """A locked track is drawn dimmed."""
        if locked != self._locked:
            self._locked = locked
            self.update()

    # --- following the model -----------------------------------------------------------------

    def reset(self, track: Track) -> None:
        """Draw this track from scratch (a new track, or one replaced as a whole)."""
        self._track = track
        self._shaping = track.shaping_handles()
        self._labels = [""] * len(track)
        self._judged = np.zeros(len(track), dtype=bool)
        self._scale = float("nan")
        self._set_selection(
            frozenset(i for i in self._selected if i < len(track)),
            frozenset(h for h in self._handles if h[0] < len(track)),
        )
        self.resample()
        self._measure()

    def follow(self, record: TrackEdit, track: Track | None = None) -> None:
        """Redraw after an edit of the track, from its record: resample and repaint only where
        the curve changed (``record.span``) and the touched keys and their handles were or are,
        re-judge continuity only next to the touched keys. ``track``: the live track, if the
        edit put a new Track object in place of the one drawn."""
        if track is not None:
            self._track = track
        if record.count != len(self._track):
            raise ValueError(
                f"record: describes {record.count} keys, the track has {len(self._track)}"
            )
        in_place = record.mapping is None  # every key kept where it was (a drag step, a tool)
        self._judged = _still_judged(record, self._judged)
        if not in_place:
            labels = np.array([*self._labels, ""], dtype=object)  # the "" for added keys
            old = np.full(record.count, len(self._labels), dtype=np.intp)
            kept = np.flatnonzero(record.index_map >= 0)
            old[record.index_map[kept]] = kept
            self._labels = labels[old].tolist()
        if record.span is None:
            return  # only tangent modes changed: nothing drawn differs
        self._shaping = self._track.shaping_handles()
        before = self._reach_of(record.changed if in_place else self._old_rows(record))
        gap_before = self._gap
        self._measure(record.changed if in_place else None)
        after = self._reach_of(record.touched)
        lo, hi = record.span
        lo = min(lo, before[0], after[0])
        hi = max(hi, before[1], after[1])
        if self._grid.size == 0:
            self.resample()
            return
        if self._stale:
            self._fresh_samples()  # a whole new sampling is pending anyway
        else:
            self._patch_samples(*record.span)
        self._update_strip(lo, hi, min(gap_before, self._gap))

    def _old_rows(self, record: TrackEdit) -> IndexArray:
        """Old indices of the keys an edit removed or changed (where they were drawn)."""
        changed = np.zeros(record.count, dtype=bool)
        changed[record.changed] = True
        mapped = np.flatnonzero(record.index_map >= 0)
        return _merged(record.removed, mapped[changed[record.index_map[mapped]]])

    def _measure(self, rows: IndexArray | None = None) -> None:
        """Note how far each key's square and handles reach in frames, and the smallest gap
        between keys: what the next edit must repaint, and whether badges could show.
        ``rows``: after an edit that kept every key in place, the only keys that changed."""
        track = self._track
        frames = track.frames
        left, right = track.left_handles[:, 0], track.right_handles[:, 0]
        if rows is not None and frames is self._measured and self._reach[0].size == frames.size:
            low, high = self._reach[0].copy(), self._reach[1].copy()
            low[rows] = np.minimum(np.minimum(frames[rows], left[rows]), right[rows])
            high[rows] = np.maximum(np.maximum(frames[rows], left[rows]), right[rows])
            self._reach = (low, high)  # the frames, so the smallest gap, as they were
            return
        self._measured = frames
        self._reach = (
            np.minimum(np.minimum(frames, left), right),
            np.maximum(np.maximum(frames, left), right),
        )
        self._gap = float(np.diff(frames).min()) if frames.size > 1 else 0.0

    def _reach_of(self, rows: IndexArray) -> tuple[float, float]:
        """The frames the squares and handles of keys ``rows`` reach (by ``_measure``)."""
        if rows.size == 0:
            return np.inf, -np.inf
        return float(self._reach[0][rows].min()), float(self._reach[1][rows].max())

    # --- hit-testing ---------------------------------------------------------------------------

    def hit(self, scene_pos: QPointF, radius: float = HIT_RADIUS) -> ItemHit | None:
        """The key, or drawn handle (``handle_rows``), nearest a scene position within
        ``radius`` pixels (a key over a handle at the same distance), or None."""
        transform = self.sceneTransform()
        target = np.array([scene_pos.x(), scene_pos.y()])
        track = self._track
        best: ItemHit | None = None

        def consider(points: FloatArray, rows: IndexArray, kind: str, side: str | None) -> None:
            nonlocal best
            if rows.size == 0:
                return
            distance = np.hypot(*(map_points(transform, points) - target).T)
            j = int(np.argmin(distance))
            if distance[j] <= radius and (best is None or distance[j] < best.distance):
                best = ItemHit(float(distance[j]), kind, int(rows[j]), side)

        keys = np.column_stack([track.frames, track.values])
        consider(keys, np.arange(len(track)), "key", None)
        rows = self.handle_rows()
        for side, handles, shaping in self._sides():
            chosen = rows[shaping[rows]]
            consider(handles[chosen], chosen, "handle", side)
        return best

    def keys_in(self, rect: QRectF) -> frozenset[int]:
        """The keys inside a rectangle of (frame, value) coordinates, edges included."""
        box = rect.normalized()
        frames, values = self._track.frames, self._track.values
        inside = (
            (frames >= box.left())
            & (frames <= box.right())
            & (values >= box.top())
            & (values <= box.bottom())
        )
        return frozenset(np.flatnonzero(inside).tolist())

    def curve_distance(self, scene_pos: QPointF) -> float:
        """How many pixels above or below a scene position the curve passes, at its frame."""
        frame = self.mapFromScene(scene_pos).x()
        value = float(self._track.evaluate(frame))
        pixel = self.sceneTransform().map(QPointF(frame, value))
        return abs(pixel.y() - scene_pos.y())

    # --- the curve's pens and parts --------------------------------------------------------------

    def curve_pens(self) -> dict[str, QPen]:
        """The pens of the curve's parts: "keyed" between the first and last key, "before" and
        "after" them (extrapolated: the track's colour dimmed), all thin and cosmetic."""
        colour = QColor(self._colour)
        alpha = 110 if self._locked else 255
        colour.setAlpha(alpha)
        dim = QColor(self._colour)
        dim.setAlpha(round(alpha * EXTRAPOLATED_ALPHA))
        pens = {}
        for part, tint in (("before", dim), ("keyed", colour), ("after", dim)):
            pen = QPen(tint, 1.0)
            pen.setCosmetic(True)
            pens[part] = pen
        return pens

    def curve_parts(self) -> list[tuple[str, FloatArray, FloatArray, QPen]]:
        """The curve as drawn: (part, frames, values, pen) for the samples before the first key,
        between the first and last key, and after the last (parts share their end sample)."""
        return self._parts(*self._fresh_samples())

    def _parts(
        self, frames: FloatArray, values: FloatArray
    ) -> list[tuple[str, FloatArray, FloatArray, QPen]]:
        keys = self._track.frames
        first, last = float(keys[0]), float(keys[-1])
        cuts = {
            "before": (0, int(np.searchsorted(frames, first, side="right"))),
            "keyed": (
                int(np.searchsorted(frames, first, side="left")),
                int(np.searchsorted(frames, last, side="right")),
            ),
            "after": (int(np.searchsorted(frames, last, side="left")), frames.size),
        }
        pens = self.curve_pens()
        return [
            (part, frames[a:b], values[a:b], pens[part])
            for part, (a, b) in cuts.items()
            if b - a > 1
        ]

    # --- sampling ------------------------------------------------------------------------------

    def viewRangeChanged(self) -> None:
        """The visible range changed: sample the curve again for it."""
        self.resample()

    def resample(self) -> None:
        """Sample the curve over the visible frames at about two samples per pixel: the range
        now, the evaluation when next drawn or asked for (a rebuild, a framing and a resize in
        one event-loop turn evaluate once)."""
        view = self.getViewBox()
        self.prepareGeometryChange()
        if view is None:
            frames = np.asarray(self._track.frames, dtype=np.float64)
            lo, hi, width = float(frames[0]) - 1.0, float(frames[-1]) + 1.0, 400.0
            self._bounds = QRectF(lo, float(np.min(self._track.values)), hi - lo, 1.0)
        else:
            rect = self.mapRectFromParent(view.viewRect())  # the view in this item's values
            lo, hi = rect.left(), rect.right()
            width = max(float(view.width()), 16.0)
            self._bounds = QRectF(rect)
        count = int(min(max(2.0 * width, 64.0), 16384.0))
        self._grid = np.linspace(lo, hi, count)
        self._stale = True
        self.update()

    def defer_sampling(self) -> None:
        """Hide the curve, unsampled, until ``sample_now``: a big rebuild shows its curves one
        per event-loop turn (``app.views.staged``)."""
        self._deferred = True
        self.setVisible(False)

    def sample_now(self) -> None:
        """Sample the curve now and show it (ends ``defer_sampling``)."""
        self._deferred = False
        self._fresh_samples()
        self.setVisible(True)

    def _fresh_samples(self) -> tuple[FloatArray, FloatArray]:
        if self._stale:
            self._sampled = (self._track.frames, self._grid)
            frames = self._sample_frames()
            self._samples = (frames, self._curve_values(frames))
            self._stale = False
        return self._samples

    def _curve_values(self, frames: FloatArray, where: _OnKeys | None = None) -> FloatArray:
        """The curve at sorted frames: a key's own value at its frame (what evaluating there
        gives), the others evaluated. ``where``: ``_on_keys(frames)``, if known."""
        on_key, rows, between = self._on_keys(frames) if where is None else where
        if rows.size == 0:
            return np.asarray(self._track.evaluate(frames), dtype=np.float64)
        values = np.empty_like(frames)
        values[on_key] = self._track.values[rows]
        if between.size:
            values[~on_key] = self._track.evaluate(between)
        return values

    def _on_keys(self, frames: FloatArray) -> _OnKeys:
        """Which sorted frames are key frames, those keys, and the frames between keys."""
        keys = self._track.frames
        at = np.minimum(np.searchsorted(keys, frames), keys.size - 1)
        on_key = keys[at] == frames
        return on_key, at[on_key], frames[~on_key]

    def _sample_frames(self) -> FloatArray:
        """The grid of the visible range with the keys inside it."""
        grid = self._grid
        keys = np.asarray(self._track.frames)
        inside = keys[(keys > grid[0]) & (keys < grid[-1])]
        return _merged(grid, inside) if inside.size else grid

    def _patch_samples(self, lo: float, hi: float) -> None:
        """Sample again where the curve changed (frames lo…hi), keeping the other samples."""
        old_frames, old_values = self._samples
        keys, grid = self._sampled
        if keys is self._track.frames and grid is self._grid and old_frames.size:
            # The same key frames on the same grid: the same sample frames, values redone
            # between lo and hi alone.
            a = int(np.searchsorted(old_frames, lo))
            b = int(np.searchsorted(old_frames, hi, side="right"))
            values = old_values.copy()
            if b > a:
                # Which of those samples are keys, as the last patch found, if of the same
                # frames (a slider's steps: the arrays held, so the same objects are the same).
                found = self._patched
                if found[0] is not old_frames or found[1] is not keys or found[2] != (a, b):
                    found = (old_frames, keys, (a, b), self._on_keys(old_frames[a:b]))
                    self._patched = found
                values[a:b] = self._curve_values(old_frames[a:b], found[3])
            self._samples = (old_frames, values)
            return
        self._sampled = (self._track.frames, self._grid)
        frames = self._sample_frames()
        redo = (frames >= lo) & (frames <= hi)
        kept = np.flatnonzero(~redo)
        values = np.empty_like(frames)
        if old_frames.size and kept.size:
            at = np.minimum(np.searchsorted(old_frames, frames[kept]), old_frames.size - 1)
            found = old_frames[at] == frames[kept]
            values[kept[found]] = old_values[at[found]]
            redo[kept[~found]] = True
        else:
            redo[:] = True
        if np.any(redo):
            values[redo] = self._curve_values(frames[redo])
        self._samples = (frames, values)

    def _update_strip(self, lo: float, hi: float, gap: float) -> None:
        """Mark for repainting the frames lo…hi (keys and handles reach a few pixels further);
        everything if badges may show (their rule looks at every key: ``gap`` is the smallest
        key gap before or after the edit)."""
        view = self.getViewBox()
        if view is None or len(self._track) < 2:
            self.update()
            return
        per_pixel = float(view.viewPixelSize()[0])
        if gap >= BADGE_SPACING * per_pixel:
            self.update()
            return
        margin = _KEY_REACH * per_pixel
        rect = QRectF(self._bounds)
        left, right = max(rect.left(), lo - margin), min(rect.right(), hi + margin)
        if right <= left:
            return
        strip = QRectF(left, rect.top(), right - left, rect.height())
        device = self.mapRectToDevice(strip)
        if device is not None:  # whole pixels: no partly repainted edge
            whole = QRectF(device.toAlignedRect()).adjusted(-1.0, -1.0, 1.0, 1.0)
            strip = self.mapRectFromDevice(whole)
        self.update(strip)

    # --- drawing -------------------------------------------------------------------------------

    def boundingRect(self) -> QRectF:
        """The visible range (the curve is sampled across it)."""
        return QRectF(self._bounds)

    def paint(
        self,
        painter: QPainter,
        option: QStyleOptionGraphicsItem,
        widget: QWidget | None = None,
    ) -> None:
        """Draw what lies in the exposed rectangle: the curve, then keys, handles and badges."""
        transform = painter.transform()
        track = self._track
        x, y = _map(transform, np.asarray(track.frames), np.asarray(track.values))
        badges = len(x) > 1 and float(np.abs(np.diff(x)).min()) >= BADGE_SPACING
        scale = abs(transform.m11())
        reach = (_BADGE_REACH if badges else _KEY_REACH) / scale if scale > 0.0 else np.inf
        exposed = option.exposedRect
        lo, hi = exposed.left() - reach, exposed.right() + reach
        painter.save()
        painter.resetTransform()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        frames, values = self._fresh_samples()
        a = max(int(np.searchsorted(frames, lo)) - 1, 0)
        b = int(np.searchsorted(frames, hi, side="right")) + 1
        painter.setBrush(Qt.BrushStyle.NoBrush)
        for _, part_frames, part_values, pen in self._parts(frames[a:b], values[a:b]):
            px, py = column_envelope(*_map(transform, part_frames, part_values))
            painter.setPen(pen)
            painter.drawPath(pg.arrayToQPath(px, np.clip(py, -1e6, 1e6)))
        self._paint_keys(painter, transform, x, y, (lo, hi), badges)
        painter.restore()

    def _paint_keys(
        self,
        painter: QPainter,
        transform: QTransform,
        x: FloatArray,
        y: FloatArray,
        span: tuple[float, float],
        badges: bool,
    ) -> None:
        track = self._track
        lo, hi = span
        keys = track.frames
        shown = np.arange(np.searchsorted(keys, lo), np.searchsorted(keys, hi, side="right"))
        device = painter.device()
        width = float(device.width()) if device is not None else 1e4
        height = float(device.height()) if device is not None else 1e4
        margin = 40.0
        xs, ys = x[shown], y[shown]
        visible = shown[(xs > -margin) & (xs < width + margin) & (ys > -margin)]
        visible = visible[y[visible] < height + margin]
        key_colour = QColor(TEXT)
        if self._locked:
            key_colour.setAlpha(110)
        outline = QPen(QColor(BACKGROUND), 1.0)
        outline.setCosmetic(True)
        painter.setPen(outline)
        painter.setBrush(key_colour)
        rows = visible
        selected = self._selected
        chosen = np.zeros(0, dtype=np.intp)
        if selected:
            chosen = self._selected_rows
            chosen = chosen[chosen < len(keys)]
            mask = np.ones(len(keys), dtype=bool)
            mask[chosen] = False
            rows = rows[mask[rows]]
        self._draw_squares(painter, x[rows], y[rows])
        handle_rows = self.handle_rows() if self._handles else chosen
        if handle_rows.size:
            self._paint_handles(painter, transform, handle_rows, span, (x, y))
        if chosen.size:
            chosen = chosen[(keys[chosen] >= lo) & (keys[chosen] <= hi)]
            painter.setPen(outline)
            painter.setBrush(QColor(SELECTION))
            self._draw_squares(painter, x[chosen], y[chosen])
        if badges:
            self._paint_badges(painter, x, y, visible)

    def _draw_squares(self, painter: QPainter, x: FloatArray, y: FloatArray) -> None:
        """Key squares centred on device points, in one drawRects call. Keys denser than one
        per pixel column (a long track seen whole) are drawn as one bar per column, from its
        lowest square to its highest: the same pixels, thousands of rectangles fewer."""
        if x.size == 0:
            return
        half = KEY_SIZE / 2.0
        columns = np.floor(x)
        if x.size > 2 * (float(np.ptp(columns)) + 1.0):
            heights = y
            if np.any(columns[1:] < columns[:-1]):  # (keys left to right are in order)
                order = np.argsort(columns, kind="stable")
                columns, heights = columns[order], y[order]
            starts = np.flatnonzero(np.diff(columns, prepend=-np.inf))
            low = np.minimum.reduceat(heights, starts)
            high = np.maximum.reduceat(heights, starts)
            self._rects.resize(starts.size)
            rects = self._rects.ndarray()
            rects[:, 0] = columns[starts] - half
            rects[:, 1] = low - half
            rects[:, 2] = KEY_SIZE + 1.0
            rects[:, 3] = high - low + KEY_SIZE
            # Upright bars a pixel apart: no antialiasing and no outline (each bar's outline,
            # in the background colour, would paint over the bars beside it, hiding the keys),
            # see-through so the curves under them still show.
            smooth = painter.testRenderHint(QPainter.RenderHint.Antialiasing)
            pen, brush = painter.pen(), painter.brush()
            faint = QColor(brush.color())
            faint.setAlphaF(faint.alphaF() * _DENSE_KEY_ALPHA)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(faint)
            painter.drawRects(*self._rects.drawargs())
            painter.setPen(pen)
            painter.setBrush(brush)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, smooth)
            return
        self._rects.resize(x.size)
        rects = self._rects.ndarray()
        rects[:, 0] = x - half
        rects[:, 1] = y - half
        rects[:, 2:] = KEY_SIZE
        painter.drawRects(*self._rects.drawargs())

    def _paint_handles(
        self,
        painter: QPainter,
        transform: QTransform,
        rows: IndexArray,
        span: tuple[float, float],
        keys_px: tuple[FloatArray, FloatArray],
    ) -> None:
        """The shaping handles of the keys rows whose line from the key crosses frames span
        (``keys_px``: every key's device x and y): the lines first (one call; those shorter
        than half a pixel are left out), then the dots (highlighted: a selected key's, or
        selected on its own; the others plain), each kind stamped from one picture in one
        call, denser than one per pixel drawn once per pixel."""
        track = self._track
        lo, hi = span
        k = len(track)
        frames = track.frames
        selected = np.zeros(k, dtype=bool)
        if self._selected:  # (the selection may still name keys an edit just removed)
            rows_selected = self._selected_rows
            selected[rows_selected[rows_selected < k]] = True
        owners, handle_frames, handle_values, lit = [], [], [], []
        for side, handles, shaping in self._sides():
            chosen = rows[shaping[rows]]
            reach, value = handles[chosen, 0], handles[chosen, 1]  # columns: faster than rows
            key_frames = frames[chosen]
            near = (np.maximum(key_frames, reach) >= lo) & (np.minimum(key_frames, reach) <= hi)
            if not near.all():
                chosen, reach, value = chosen[near], reach[near], value[near]
            marked = selected[chosen]
            picked = [i for i, s in self._handles if s == side and i < k]
            if picked:
                marked |= np.isin(chosen, np.array(picked, dtype=np.intp))
            owners.append(chosen)
            handle_frames.append(reach)
            handle_values.append(value)
            lit.append(marked)
        owner = np.concatenate(owners)
        if owner.size == 0:
            return
        hx, hy = _map(transform, np.concatenate(handle_frames), np.concatenate(handle_values))
        kx, ky = keys_px[0][owner], keys_px[1][owner]
        highlighted = np.concatenate(lit)
        dx, dy = hx - kx, hy - ky
        short = (np.abs(dx) < 0.5) & (np.abs(dy) < 0.5)  # (a hypot is no shorter than either)
        short[short] = np.hypot(dx[short], dy[short]) < 0.5
        # A selected key's square is drawn over its handles: a dot within half a pixel of
        # it is hidden under it (a long track seen whole), and is not drawn.
        shown = ~(short & selected[owner])
        device = painter.device()
        width = float(device.width()) if device is not None else 1e4
        height = float(device.height()) if device is not None else 1e4
        long = ~short
        slanted, upright = _dense_lines(kx[long], ky[long], hx[long], hy[long], height)
        dots = [(colour, shown & (highlighted == wanted)) for colour, wanted in _DOT_KINDS]
        if upright[0].size and painter.opacity() == 1.0:
            upright = self._visible_upright(
                painter, upright, long, (kx, hx, hy), dots, width, height
            )
        line = QPen(QColor(TEXT), 1.0)
        line.setCosmetic(True)
        painter.setPen(line)
        for lines, smooth in ((slanted, True), (upright, False)):  # upright: whole pixels
            if lines[0].size:
                painter.setRenderHint(QPainter.RenderHint.Antialiasing, smooth)
                self._lines.resize(lines[0].size)
                buffer = self._lines.ndarray()  # (the same memory each time: no new array)
                for i, column in enumerate(lines):
                    buffer[:, i] = column
                painter.drawLines(*self._lines.drawargs())
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for colour, pick in dots:
            cx, cy = _one_per_pixel(hx[pick], hy[pick], width, height)
            if cx.size:
                self._stamp(painter, _dot(colour, painter), cx, cy)

    def _visible_upright(
        self,
        painter: QPainter,
        upright: Lines,
        long: NDArray[np.bool_],
        ends: tuple[FloatArray, FloatArray, FloatArray],
        dots: list[tuple[str, NDArray[np.bool_]]],
        width: float,
        height: float,
    ) -> Lines:
        """The upright handle lines (``_dense_lines``' of the handles ``long``) less those
        wholly under their own handle's dot (``_under_own_dots``): where the dots are merged
        one per whole pixel, and each dot picture is opaque at its core."""
        key_x, hx, hy = ends
        stamped = np.zeros(hx.size, dtype=bool)
        inside = _inside(hx, hy, width, height)
        for colour, pick in dots:
            kind = pick & inside
            if np.count_nonzero(kind) >= _MERGED_DOTS and _opaque_core(
                _dot(colour, painter), self._stamp
            ):
                stamped |= kind
        if not stamped.any():
            return upright
        rows = np.flatnonzero(long)
        rows = rows[np.abs(hx[rows] - key_x[rows]) < 1.0]  # the upright ones, as _dense_lines
        m = _DOT_MARGIN
        dot_x = np.round(hx[rows] + m) - m  # where _one_per_pixel puts their dots
        dot_y = np.round(hy[rows] + m) - m
        edges = [0.0, height]
        if painter.hasClipping():  # (device pixels: the painter's transform was reset)
            for rect in painter.clipRegion():  # type: ignore[attr-defined]  # (it iterates)
                edges += [float(rect.top()), float(rect.bottom() + 1)]
        keep = ~_under_own_dots(upright, dot_x, dot_y, stamped[rows], edges)
        x0, y0, x1, y1 = upright
        return x0[keep], y0[keep], x1[keep], y1[keep]

    def _stamp(self, painter: QPainter, picture: QPixmap, x: FloatArray, y: FloatArray) -> None:
        """Draw the picture centred on each device point (x, y), in one drawPixmapFragments
        call."""
        ratio = picture.devicePixelRatio()
        self._fragments.resize(x.size)
        fragments = self._fragments.ndarray()
        fragments[:, 0] = x
        fragments[:, 1] = y
        # The other columns are the picture's: written again only for another picture's size
        # or rows never written (the buffer is kept, its rows as last written).
        size = (picture.width(), picture.height(), ratio)
        if size != self._stamped[0] or x.size > self._stamped[1]:
            fragments[:, 2:4] = 0.0
            fragments[:, 4] = picture.width()
            fragments[:, 5] = picture.height()
            fragments[:, 6:10] = [1.0 / ratio, 1.0 / ratio, 0.0, 1.0]
            self._stamped = (size, x.size)
        painter.drawPixmapFragments(*self._fragments.drawargs(), picture)  # type: ignore[call-arg]

    def _paint_badges(
        self, painter: QPainter, x: FloatArray, y: FloatArray, visible: IndexArray
    ) -> None:
        labels = self.labels
        rows = [i for i in visible.tolist() if labels[i]]
        if not rows:
            return
        font = QFont(painter.font())
        font.setPointSizeF(7.0)
        painter.setFont(font)
        colour = QColor(TEXT)
        colour.setAlpha(150)
        painter.setPen(colour)
        for i in rows:
            painter.drawText(QPointF(x[i] + 5.0, y[i] + 14.0), BADGE_TEXT[labels[i]])
