"""Drawing pieces of the graph editor: track colours, key continuity, the per-track item, icons.

Private to ``app.views.graph_editor``. The track item draws one track (curve, keys, selected keys'
handles, continuity badges) in device pixels, so keys and handles keep a fixed screen size at any
zoom; it holds no model state beyond caches it rebuilds from the Track it is given.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QIcon, QPainter, QPainterPath, QPen, QPixmap, QTransform

from app.theme import ACCENT, BACKGROUND, GRID, SELECTION, TEXT, channel_color
from core.continuity import classify_joints
from core.easing import ease_value, resolve_easing
from core.handles import correct_segment

KEY_SIZE = 7.0  # key squares, pixels
HANDLE_RADIUS = 3.5  # handle dots, pixels
HIT_RADIUS = 7.0  # how close (pixels) a press must be to pick a key or a handle
BADGE_SPACING = 30.0  # badges are drawn only when neighbouring keys are this many pixels apart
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
    k = len(track)
    labels = [""] * k
    if k < 3:
        return labels
    frames, values = track.frames, track.values
    left_h, right_h = track.left_handles, track.right_handles
    m = k - 1
    p0 = np.column_stack([frames[:-1], values[:-1]])
    p3 = np.column_stack([frames[1:], values[1:]])
    h0, h1 = correct_segment(p0, right_h[:-1], left_h[1:], p3)
    dx = (p3[:, 0] - p0[:, 0])[:, np.newaxis]
    start = np.zeros((m, 3, 2))
    end = np.zeros((m, 3, 2))
    start[:, 0], end[:, 0] = p0, p3
    start[:, 1] = 3.0 * (h0 - p0) / dx
    start[:, 2] = 6.0 * (h1 - 2.0 * h0 + p0) / dx**2
    end[:, 1] = 3.0 * (p3 - h1) / dx
    end[:, 2] = 6.0 * (p3 - 2.0 * h1 + h0) / dx**2
    for i, name in enumerate(track.interpolations[:-1]):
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
            "back": float(track.backs[i]),
            "amplitude": float(track.amplitudes[i]),
            "period": float(track.periods[i]),
            "duration": duration,
        }
        d1 = ease_value(family, direction, ends, n=1, **params)
        d2 = ease_value(family, direction, ends, n=2, **params)
        start[i, 1], end[i, 1] = (1.0, d1[0]), (1.0, d1[1])
        start[i, 2], end[i, 2] = (0.0, d2[0]), (0.0, d2[1])
    points = np.concatenate([p0, p3, h0, h1])
    scale = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
    if not (np.all(np.isfinite(start)) and np.all(np.isfinite(end))):
        return labels
    joints = classify_joints(end[:-1], start[1:], scale=scale)
    labels[1:-1] = joints
    return labels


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
    """One track in the plot: its curve, all its keys, selected keys' handles, continuity badges.

    Coordinates are (frame, value) in the view box; drawing happens in device pixels.
    """

    def __init__(self, track, colour: str) -> None:
        super().__init__()
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self._track = track
        self._colour = QColor(colour)
        self._selected: frozenset[int] = frozenset()
        self._locked = False
        self._samples = (np.zeros(0), np.zeros(0))
        self._labels: list[str] = []
        self._shaping = (np.zeros(0, dtype=bool), np.zeros(0, dtype=bool))
        self._bounds = QRectF()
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
        """Continuity label per key, "" at the ends."""
        return self._labels

    def set_track(self, track) -> None:
        """Draw this track (it changed or was replaced): recompute badges and samples."""
        self._track = track
        self._labels = key_continuity(track)
        self._shaping = shaping_handles(track)
        self.resample()

    @property
    def shaping(self) -> tuple[np.ndarray, np.ndarray]:
        """Per key, whether its left / right handle shapes the curve (drawn and pickable)."""
        return self._shaping

    def set_selected(self, indices: frozenset[int]) -> None:
        """Which keys are drawn selected (with their handles)."""
        if indices != self._selected:
            self._selected = frozenset(i for i in indices if 0 <= i < len(self._track))
            self.update()

    def set_locked(self, locked: bool) -> None:
        """A locked track is drawn dimmed."""
        self._locked = locked
        self.update()

    # --- pyqtgraph hooks -----------------------------------------------------------------------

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
        frames = np.linspace(lo, hi, count)
        keys = np.asarray(self._track.frames)
        inside = keys[(keys > lo) & (keys < hi)]
        if inside.size:
            frames = np.union1d(frames, inside)
        self._samples = (frames, np.asarray(self._track.evaluate(frames), dtype=np.float64))
        self.update()

    def boundingRect(self) -> QRectF:
        return QRectF(self._bounds)

    def paint(self, painter: QPainter, option, widget=None) -> None:
        transform = painter.transform()
        painter.save()
        painter.resetTransform()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        colour = QColor(self._colour)
        if self._locked:
            colour.setAlpha(110)
        pen = QPen(colour, 1.0)
        pen.setCosmetic(True)
        frames, values = self._samples
        if frames.size > 1:
            x, y = _map(transform, frames, values)
            y = np.clip(y, -1e6, 1e6)
            painter.setPen(pen)
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawPath(pg.arrayToQPath(x, y))
        self._paint_keys(painter, transform)
        painter.restore()

    def _paint_keys(self, painter: QPainter, transform: QTransform) -> None:
        track = self._track
        x, y = _map(transform, np.asarray(track.frames), np.asarray(track.values))
        device = painter.device()
        width = float(device.width()) if device is not None else 1e4
        height = float(device.height()) if device is not None else 1e4
        margin = 40.0
        visible = (x > -margin) & (x < width + margin) & (y > -margin) & (y < height + margin)
        half = KEY_SIZE / 2.0
        key_colour = QColor(TEXT)
        if self._locked:
            key_colour.setAlpha(110)
        outline = QPen(QColor(BACKGROUND), 1.0)
        outline.setCosmetic(True)
        painter.setPen(outline)
        painter.setBrush(key_colour)
        selected = self._selected
        for i in np.flatnonzero(visible):
            if int(i) in selected:
                continue
            painter.drawRect(QRectF(x[i] - half, y[i] - half, KEY_SIZE, KEY_SIZE))
        if selected:
            self._paint_handles(painter, transform, sorted(selected))
            painter.setPen(outline)
            painter.setBrush(QColor(SELECTION))
            for i in selected:
                painter.drawRect(QRectF(x[i] - half, y[i] - half, KEY_SIZE, KEY_SIZE))
        self._paint_badges(painter, x, y, visible)

    def _paint_handles(self, painter: QPainter, transform: QTransform, rows: list[int]) -> None:
        track = self._track
        line = QPen(QColor(TEXT), 1.0)
        line.setCosmetic(True)
        dot = QColor(SELECTION)
        sides = ((track.left_handles, self._shaping[0]), (track.right_handles, self._shaping[1]))
        for handles, shaping in sides:
            chosen = [r for r in rows if shaping[r]]
            if not chosen:
                continue
            keys = np.column_stack([track.frames[chosen], track.values[chosen]])
            key_px = map_points(transform, keys)
            handle_px = map_points(transform, handles[chosen])
            for (kx, ky), (hx, hy) in zip(key_px, handle_px, strict=True):
                painter.setPen(line)
                painter.drawLine(QPointF(kx, ky), QPointF(hx, hy))
                painter.setPen(Qt.PenStyle.NoPen)
                painter.setBrush(dot)
                painter.drawEllipse(QPointF(hx, hy), HANDLE_RADIUS, HANDLE_RADIUS)

    def _paint_badges(self, painter: QPainter, x: np.ndarray, y: np.ndarray, visible) -> None:
        rows = [i for i in np.flatnonzero(visible) if self._labels[i]]
        if not rows or len(x) < 2:
            return
        gaps = np.abs(np.diff(x))
        if float(gaps.min()) < BADGE_SPACING:
            return
        font = QFont(painter.font())
        font.setPointSizeF(7.0)
        painter.setFont(font)
        colour = QColor(TEXT)
        colour.setAlpha(150)
        painter.setPen(colour)
        for i in rows:
            painter.drawText(QPointF(x[i] + 5.0, y[i] + 14.0), BADGE_TEXT[self._labels[i]])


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
