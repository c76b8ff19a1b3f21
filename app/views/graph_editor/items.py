"""Drawing pieces of the graph editor: track colours, key continuity, the per-track item, icons.

Private to the graph editor. The track item draws one track (curve, keys, selected keys'
handles, continuity badges) in device pixels, so keys and handles keep a fixed screen size at any
zoom; the curve before the first key and after the last (extrapolated) is drawn dimmed. It holds
no model state beyond caches it rebuilds from the Track it is given: a copy of the track it shows,
so an edit that leaves the track's data equal redraws nothing and a key edit resamples and
repaints only the frames where the curve changed.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyqtgraph as pg
from pyqtgraph.Qt.internals import PrimitiveArray
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QIcon, QPainter, QPainterPath, QPen, QPixmap, QTransform
from PySide6.QtWidgets import QGraphicsItem

from app.theme import ACCENT, BACKGROUND, GRID, SELECTION, TEXT, channel_color
from core.continuity import classify_joints
from core.easing import ease_value, resolve_easing
from core.handles import correct_segment

KEY_SIZE = 7.0  # key squares, pixels
HANDLE_RADIUS = 3.5  # handle dots, pixels
HIT_RADIUS = 7.0  # how close (pixels) a press must be to pick a key or a handle
BADGE_SPACING = 30.0  # badges are drawn only when neighbouring keys are this many pixels apart
EXTRAPOLATED_ALPHA = 0.4  # the curve before the first and after the last key: this much opacity
_KEY_REACH = 6.0  # pixels a key square or handle dot (with outline) reaches from its centre
_BADGE_REACH = 32.0  # pixels a continuity badge reaches to the right of its key
_LOCAL_EXTRAPOLATIONS = ("constant", "linear")  # follow the end keys only (cycles repeat all)
BADGE_TEXT = {"C2": "C2", "C1": "C1", "G1": "G1", "C0": "C0", "none": "step"}


def track_colours(tracks: Sequence[tuple[str, str]]) -> dict[tuple[str, str], str]:
    """Colour per (object, channel) in list order: every x/y/z red/green/blue (whichever object),
    each other track the next distinct colour, so two objects' "bank" curves differ."""
    colours: dict[tuple[str, str], str] = {}
    others = 0
    for key in tracks:
        if key in colours:
            continue
        colours[key] = channel_color(key[1], others)
        others += key[1] not in ("x", "y", "z")
    return colours


def key_continuity(track) -> list[str]:
    """Continuity label per key ("" at the two ends) from the key segments' one-sided derivatives.

    Each segment is read as a planar curve in (frame, value) with its parameter scaled to frames:
    Bézier segments by their (over-long-corrected) control points, linear ones as lines, constant
    ones as a flat line ending at the left key's value, easing presets by their frame derivatives.
    So "G1" means the tangent direction is continuous but the handles' frame speeds differ.
    """
    return continuity(track)[0]


def continuity(
    track,
    rows: np.ndarray | None = None,
    labels: Sequence[str] | None = None,
    scale: float = float("nan"),
) -> tuple[list[str], float]:
    """``key_continuity`` labels and the curve size they were judged at (NaN: not judged).

    Given the labels and size from before keys ``rows`` changed (same key count), only the joints
    next to those keys are classified again, unless the curve's size changed.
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
    if rows is None or labels is None or len(labels) != k or size != scale:
        joints = np.arange(1, k - 1)
        result = [""] * k
    else:
        near = (np.asarray(rows)[:, np.newaxis] + np.array([-1, 0, 1])).ravel()
        joints = np.unique(near[(near >= 1) & (near <= k - 2)])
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
    track, segments: np.ndarray, p0: np.ndarray, p3: np.ndarray, h0: np.ndarray, h1: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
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


def changed_rows(before, after) -> np.ndarray | None:
    """Indices of the keys whose frame, value, handles, interpolation or easing parameters differ
    between two versions of a track; None if the key count or the extrapolation differ."""
    if len(before) != len(after) or before.extrapolation != after.extrapolation:
        return None
    changed = (before.frames != after.frames) | (before.values != after.values)
    for old, new in (
        (before.left_handles, after.left_handles),
        (before.right_handles, after.right_handles),
    ):
        changed |= np.any(old != new, axis=1)
    for old, new in (
        (before.backs, after.backs),
        (before.amplitudes, after.amplitudes),
        (before.periods, after.periods),
    ):
        changed |= old != new
    if before.interpolations != after.interpolations:
        pairs = zip(before.interpolations, after.interpolations, strict=True)
        changed |= np.fromiter((a != b for a, b in pairs), dtype=bool, count=len(after))
    return np.flatnonzero(changed)


def changed_span(before, after, rows: np.ndarray) -> tuple[float, float] | None:
    """Frames (lo, hi) outside which the curve is the same before and after keys ``rows`` changed
    (±inf where an extrapolated end changed); None if the whole curve may differ (cycles)."""
    k = len(after)
    if k < 2 or any(mode not in _LOCAL_EXTRAPOLATIONS for mode in after.extrapolation):
        return None
    segments = np.union1d(rows - 1, rows)
    segments = segments[(segments >= 0) & (segments <= k - 2)]
    lo = min(float(before.frames[segments].min()), float(after.frames[segments].min()))
    hi = max(float(before.frames[segments + 1].max()), float(after.frames[segments + 1].max()))
    if int(rows[0]) <= 1:
        lo = -np.inf
    if int(rows[-1]) >= k - 2:
        hi = np.inf
    return lo, hi


def shaping_handles(track) -> tuple[np.ndarray, np.ndarray]:
    """Per key, whether its left and right handle shape the curve (Bézier segments, and an end
    key's outer handle under linear extrapolation): only those are drawn, picked and framed."""
    return track.shaping_handles()


def curve_bounds(track, samples: int = 512) -> np.ndarray:
    """(2, 2) lower and upper (frame, value) corners of the keys, their shaping handles and the
    curve over the keyed range (easing overshoots included)."""
    frames = np.asarray(track.frames)
    points = [np.column_stack([frames, track.values])]
    left, right = shaping_handles(track)
    points += [track.left_handles[left], track.right_handles[right]]
    if frames.size > 1:
        t = np.linspace(frames[0], frames[-1], samples)
        points.append(np.column_stack([t, track.evaluate(t)]))
    stacked = np.concatenate(points)
    return np.array([stacked.min(axis=0), stacked.max(axis=0)])


def _map(transform: QTransform, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Apply an affine QTransform to coordinate arrays."""
    return (
        transform.m11() * x + transform.m21() * y + transform.dx(),
        transform.m12() * x + transform.m22() * y + transform.dy(),
    )


def map_points(transform: QTransform, points: np.ndarray) -> np.ndarray:
    """Map (N, 2) points through an affine QTransform to (N, 2)."""
    x, y = _map(transform, points[:, 0], points[:, 1])
    return np.column_stack([x, y])


class TrackItem(pg.GraphicsObject):
    """One track in the plot: its curve (extrapolated ends dimmed), all its keys, selected keys'
    handles, continuity badges.

    Coordinates are (frame, value) in the view box; drawing happens in device pixels, into a
    device-coordinate cache that Qt repaints only where ``update`` marks it. A track whose data
    equal what is drawn is neither resampled nor repainted; a key edit resamples and repaints only
    the frames where the curve changed.
    """

    def __init__(self, track, colour: str) -> None:
        super().__init__()
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption, True)
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        self._track = track
        self._drawn = None  # a copy of the track the samples, labels and picture show
        self._colour = QColor(colour)
        self._selected: frozenset[int] = frozenset()
        self._locked = False
        self._grid = np.zeros(0)
        self._samples = (np.zeros(0), np.zeros(0))
        self._labels: list[str] = []
        self._scale = float("nan")
        self._labelled = None  # the copy of the track the labels describe (they are made lazily)
        self._shaping = (np.zeros(0, dtype=bool), np.zeros(0, dtype=bool))
        self._bounds = QRectF()
        self._rects = PrimitiveArray(QRectF, 4)
        self.set_track(track)

    # --- state ---------------------------------------------------------------------------------

    @property
    def track(self):
        """The Track this item draws."""
        return self._track

    @property
    def samples(self) -> tuple[np.ndarray, np.ndarray]:
        """The (frames, values) the curve is drawn through (the visible range, 2 per pixel)."""
        return self._samples

    @property
    def labels(self) -> list[str]:
        """Continuity label per key, "" at the ends (brought up to date when asked for)."""
        drawn = self._drawn
        if self._labelled is not drawn:
            rows = None if self._labelled is None else changed_rows(self._labelled, drawn)
            self._labels, self._scale = continuity(drawn, rows, self._labels, self._scale)
            self._labelled = drawn
        return self._labels

    def set_track(self, track) -> bool:
        """Draw this track (it changed or was replaced); False, with nothing resampled or
        repainted, if its keys, handles, interpolations and extrapolation equal those drawn."""
        drawn = self._drawn
        self._track = track
        if drawn is not None and track == drawn:
            return False
        self._drawn = track.copy()
        rows = None if drawn is None else changed_rows(drawn, track)
        if rows is None or drawn.interpolations != track.interpolations:
            self._shaping = shaping_handles(track)
        if rows is None:
            self.resample()
            return True
        if rows.size == 0:
            return True  # only tangent modes changed: the drawing is the same
        span = changed_span(drawn, track, rows)
        if span is None or self._grid.size == 0:
            self.resample()
            return True
        self._patch_samples(*span)
        self._update_span(drawn, track, rows, span)
        return True

    @property
    def shaping(self) -> tuple[np.ndarray, np.ndarray]:
        """Per key, whether its left / right handle shapes the curve (drawn and pickable)."""
        return self._shaping

    @property
    def selected(self) -> frozenset[int]:
        """The keys drawn selected (with their handles)."""
        return self._selected

    def set_selected(self, indices: frozenset[int]) -> None:
        """Which keys are drawn selected (with their handles)."""
        if indices != self._selected:
            self._selected = frozenset(i for i in indices if 0 <= i < len(self._track))
            self.update()

    def set_locked(self, locked: bool) -> None:
        """A locked track is drawn dimmed."""
        if locked != self._locked:
            self._locked = locked
            self.update()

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

    def curve_parts(self) -> list[tuple[str, np.ndarray, np.ndarray, QPen]]:
        """The curve as drawn: (part, frames, values, pen) for the samples before the first key,
        between the first and last key, and after the last (parts share their end sample)."""
        return self._parts(*self._samples)

    def _parts(self, frames: np.ndarray, values: np.ndarray):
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
        """Evaluate the curve over the visible frames at about two samples per pixel."""
        view = self.getViewBox()
        self.prepareGeometryChange()
        if view is None:
            frames = np.asarray(self._track.frames, dtype=np.float64)
            lo, hi, width = float(frames[0]) - 1.0, float(frames[-1]) + 1.0, 400.0
            self._bounds = QRectF(lo, float(np.min(self._track.values)), hi - lo, 1.0)
        else:
            rect = view.viewRect()
            lo, hi = rect.left(), rect.right()
            width = max(float(view.width()), 16.0)
            self._bounds = QRectF(rect)
        count = int(min(max(2.0 * width, 64.0), 16384.0))
        self._grid = np.linspace(lo, hi, count)
        frames = self._sample_frames()
        self._samples = (frames, self._curve_values(frames))
        self.update()

    def _curve_values(self, frames: np.ndarray) -> np.ndarray:
        """The curve at sorted frames: a key's own value at its frame (what evaluating there
        gives), the others evaluated."""
        keys = self._track.frames
        at = np.minimum(np.searchsorted(keys, frames), keys.size - 1)
        on_key = keys[at] == frames
        if not np.any(on_key):
            return np.asarray(self._track.evaluate(frames), dtype=np.float64)
        values = np.empty_like(frames)
        values[on_key] = self._track.values[at[on_key]]
        between = ~on_key
        if np.any(between):
            values[between] = self._track.evaluate(frames[between])
        return values

    def _sample_frames(self) -> np.ndarray:
        """The grid of the visible range with the keys inside it."""
        grid = self._grid
        keys = np.asarray(self._track.frames)
        inside = keys[(keys > grid[0]) & (keys < grid[-1])]
        return np.union1d(grid, inside) if inside.size else grid

    def _patch_samples(self, lo: float, hi: float) -> None:
        """Sample again where the curve changed (frames lo…hi), keeping the other samples."""
        old_frames, old_values = self._samples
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

    def _update_span(self, before, after, rows: np.ndarray, span: tuple[float, float]) -> None:
        """Mark for repainting the frames the curve changed in, the changed keys and handles."""
        view = self.getViewBox()
        frames = after.frames
        if view is None or frames.size < 2:
            self.update()
            return
        per_pixel = float(view.viewPixelSize()[0])
        spacing = BADGE_SPACING * per_pixel
        if min(np.diff(before.frames).min(), np.diff(frames).min()) >= spacing:
            self.update()  # badges may show: their rule looks at every key
            return
        reach = [
            track_handles[rows, 0]
            for track in (before, after)
            for track_handles in (track.left_handles, track.right_handles)
        ]
        lo = min(span[0], *(float(r.min()) for r in reach))
        hi = max(span[1], *(float(r.max()) for r in reach))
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
        return QRectF(self._bounds)

    def paint(self, painter: QPainter, option, widget=None) -> None:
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
        frames, values = self._samples
        a = max(int(np.searchsorted(frames, lo)) - 1, 0)
        b = int(np.searchsorted(frames, hi, side="right")) + 1
        painter.setBrush(Qt.BrushStyle.NoBrush)
        for _, part_frames, part_values, pen in self._parts(frames[a:b], values[a:b]):
            px, py = _map(transform, part_frames, part_values)
            painter.setPen(pen)
            painter.drawPath(pg.arrayToQPath(px, np.clip(py, -1e6, 1e6)))
        self._paint_keys(painter, transform, x, y, (lo, hi), badges)
        painter.restore()

    def _paint_keys(self, painter: QPainter, transform: QTransform, x, y, span, badges) -> None:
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
        if selected:
            chosen = np.fromiter(selected, dtype=np.intp, count=len(selected))
            chosen = np.sort(chosen[chosen < len(keys)])
            mask = np.ones(len(keys), dtype=bool)
            mask[chosen] = False
            rows = rows[mask[rows]]
        self._draw_squares(painter, x[rows], y[rows])
        if selected:
            self._paint_handles(painter, transform, chosen, span)
            chosen = chosen[(keys[chosen] >= lo) & (keys[chosen] <= hi)]
            painter.setPen(outline)
            painter.setBrush(QColor(SELECTION))
            self._draw_squares(painter, x[chosen], y[chosen])
        if badges:
            self._paint_badges(painter, x, y, visible)

    def _draw_squares(self, painter: QPainter, x: np.ndarray, y: np.ndarray) -> None:
        """Key squares centred on device points, in one drawRects call."""
        if x.size == 0:
            return
        half = KEY_SIZE / 2.0
        self._rects.resize(x.size)
        rects = self._rects.ndarray()
        rects[:, 0] = x - half
        rects[:, 1] = y - half
        rects[:, 2:] = KEY_SIZE
        painter.drawRects(*self._rects.drawargs())

    def _paint_handles(self, painter: QPainter, transform: QTransform, rows, span) -> None:
        """The shaping handles of the keys rows whose line from the key crosses frames span:
        the lines first, then the dots."""
        track = self._track
        lo, hi = span
        starts, ends = [], []
        for handles, shaping in (
            (track.left_handles, self._shaping[0]),
            (track.right_handles, self._shaping[1]),
        ):
            chosen = rows[shaping[rows]]
            keys = np.column_stack([track.frames[chosen], track.values[chosen]])
            reach = handles[chosen]
            near = (np.maximum(keys[:, 0], reach[:, 0]) >= lo) & (
                np.minimum(keys[:, 0], reach[:, 0]) <= hi
            )
            starts.append(keys[near])
            ends.append(reach[near])
        key_px = map_points(transform, np.concatenate(starts)).tolist()
        handle_px = map_points(transform, np.concatenate(ends)).tolist()
        if not handle_px:
            return
        line = QPen(QColor(TEXT), 1.0)
        line.setCosmetic(True)
        painter.setPen(line)
        for (kx, ky), (hx, hy) in zip(key_px, handle_px, strict=True):
            painter.drawLine(QPointF(kx, ky), QPointF(hx, hy))
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(QColor(SELECTION))
        for hx, hy in handle_px:
            painter.drawEllipse(QPointF(hx, hy), HANDLE_RADIUS, HANDLE_RADIUS)

    def _paint_badges(self, painter: QPainter, x: np.ndarray, y: np.ndarray, visible) -> None:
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


def interpolation_icon(name: str, size: tuple[int, int] = (28, 18)) -> QIcon:
    """A small picture of a segment interpolation: its curve from (0, 0) to (1, 1)."""
    width, height = size
    pixmap = QPixmap(width, height)
    pixmap.fill(QColor(0, 0, 0, 0))
    t = np.linspace(0.0, 1.0, 48)
    if name == "constant":
        x = np.array([0.0, 1.0, 1.0])
        y = np.array([0.0, 0.0, 1.0])
    elif name == "linear":
        x, y = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    elif name == "bezier":
        x, y = t, t * t * (3.0 - 2.0 * t)
    else:
        family, direction = resolve_easing(name)
        x, y = t, np.asarray(ease_value(family, direction, t, 0.0, 1.0), dtype=np.float64)
    pad = 3.0
    px = pad + x * (width - 2.0 * pad)
    py = (height - pad) - y * (height - 2.0 * pad) * 0.8 - 0.1 * (height - 2.0 * pad)
    painter = QPainter(pixmap)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    frame = QPen(QColor(GRID), 1.0)
    painter.setPen(frame)
    painter.drawRect(QRectF(0.5, 0.5, width - 1.0, height - 1.0))
    pen = QPen(QColor(ACCENT), 1.5)
    painter.setPen(pen)
    path = QPainterPath(QPointF(px[0], py[0]))
    for a, b in zip(px[1:], py[1:], strict=True):
        path.lineTo(QPointF(a, b))
    painter.drawPath(path)
    painter.end()
    return QIcon(pixmap)
