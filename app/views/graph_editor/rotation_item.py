"""The graph editor's item for one Euler curve of a keyed rotation ("rotation.x", ".y" or ".z").

An object with a keyed orientation (``core.orientation.KeyedOrientation``) is listed with three
rows, one per axis, each drawn by a ``RotationItem``: the angle in degrees through the sampled
orientation as it plays (slerp or squad, ``core.euler.euler_curves``: filtered, so no curve jumps
by 360°), flat beyond the first and last key (the orientation is clamped there), with its keys as
diamonds (a rotation key is one key of all three curves). The editor gives the item its samples
after every change of the orientation or the Euler order; the item draws and hit-tests them.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPen, QPolygonF, QTransform
from PySide6.QtWidgets import QStyleOptionGraphicsItem, QWidget

from app.theme import SELECTION
from app.views.graph_editor.items import HIT_RADIUS, map_points

__all__ = ["ROTATION_AXES", "RotationItem", "rotation_channel"]

FloatArray = NDArray[np.float64]
ROTATION_AXES = ("x", "y", "z")
_DIAMOND = 5.0  # pixels from a key diamond's centre to its corners


def rotation_channel(axis: str) -> str:
    """The channel-list name of a rotation axis' curve: "rotation.x" …"""
    if axis not in ROTATION_AXES:
        raise ValueError(f"axis: expected one of {', '.join(ROTATION_AXES)}, got {axis!r}")
    return f"rotation.{axis}"


class RotationItem(pg.GraphicsObject):
    """One axis of a keyed rotation as a curve of degrees over frames, keys as diamonds."""

    def __init__(self, key: tuple[str, str], axis: int, colour: str) -> None:
        """key: the (object, "rotation.<axis>") row drawn; axis: 0, 1 or 2 (x, y, z)."""
        super().__init__()
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self._key = key
        self._axis = int(axis)
        self._colour = QColor(colour)
        self._frames: FloatArray = np.zeros(0)
        self._values: FloatArray = np.zeros(0)
        self._key_frames: FloatArray = np.zeros(0)
        self._key_values: FloatArray = np.zeros(0)
        self._selected: int | None = None
        self._view = QRectF(0.0, -1.0, 100.0, 2.0)

    @property
    def key(self) -> tuple[str, str]:
        """The (object, channel) row drawn."""
        return self._key

    @property
    def axis(self) -> int:
        """The axis drawn: 0, 1, 2 for x, y, z."""
        return self._axis

    @property
    def samples(self) -> tuple[FloatArray, FloatArray]:
        """The (frames, degrees) the curve is drawn through."""
        return self._frames, self._values

    @property
    def keys(self) -> tuple[FloatArray, FloatArray]:
        """The keys' (frames, degrees)."""
        return self._key_frames, self._key_values

    @property
    def selected(self) -> int | None:
        """The index of the selected rotation key, or None."""
        return self._selected

    def set_curve(
        self, frames: FloatArray, values: FloatArray, key_frames: FloatArray, key_values: FloatArray
    ) -> None:
        """Draw these samples and keys (``core.euler.euler_curves``, one column)."""
        self.prepareGeometryChange()
        self._frames = np.asarray(frames, dtype=np.float64)
        self._values = np.asarray(values, dtype=np.float64)
        self._key_frames = np.asarray(key_frames, dtype=np.float64)
        self._key_values = np.asarray(key_values, dtype=np.float64)
        self.update()

    def set_value_map(self, scale: float, offset: float) -> None:
        """Draw the degrees as scale · value + offset (normalized or stacked; 1, 0: as they
        are), by the item's own transform, as a ``TrackItem`` does: hits follow it."""
        transform = QTransform(1.0, 0.0, 0.0, float(scale), 0.0, float(offset))
        if transform != self.transform():
            self.setTransform(transform)

    def set_selected(self, index: int | None) -> None:
        """Highlight the selected rotation key (None: none)."""
        if index != self._selected:
            self._selected = index
            self.update()

    def bounds(self) -> FloatArray:
        """(2, 2) lower/upper (frame, degrees) corners of the keys and the curve between."""
        points = np.column_stack([self._frames, self._values])
        return np.array([points.min(axis=0), points.max(axis=0)])

    def hit(self, scene_pos: QPointF, radius: float = HIT_RADIUS) -> tuple[float, int] | None:
        """(distance in pixels, key index) of the key nearest a scene position within radius."""
        if self._key_frames.size == 0:
            return None
        points = map_points(
            self.sceneTransform(), np.column_stack([self._key_frames, self._key_values])
        )
        distance = np.hypot(points[:, 0] - scene_pos.x(), points[:, 1] - scene_pos.y())
        j = int(np.argmin(distance))
        return (float(distance[j]), j) if distance[j] <= radius else None

    def viewRangeChanged(self) -> None:
        """The visible range changed: the flat ends reach its edges."""
        view = self.getViewBox()
        if view is not None:
            self.prepareGeometryChange()
            self._view = QRectF(view.viewRect())

    def boundingRect(self) -> QRectF:
        """The curve, its flat ends across the visible frames, and the key diamonds."""
        if self._frames.size == 0:
            return QRectF()
        low, high = float(self._values.min()), float(self._values.max())
        left = min(float(self._frames[0]), self._view.left())
        right = max(float(self._frames[-1]), self._view.right())
        pad = max(1e-9, 0.05 * (high - low))
        return QRectF(left, low - pad, right - left, high - low + 2 * pad)

    def paint(
        self,
        painter: QPainter,
        option: QStyleOptionGraphicsItem,
        widget: QWidget | None = None,
    ) -> None:
        """Draw the curve (flat ends dimmed) and the key diamonds in device pixels."""
        if self._frames.size == 0:
            return
        transform = painter.transform()
        left = min(self._view.left(), float(self._frames[0]))
        right = max(self._view.right(), float(self._frames[-1]))
        ends = np.array([[left, self._values[0]], [right, self._values[-1]]])
        curve = map_points(transform, np.column_stack([self._frames, self._values]))
        flat = map_points(transform, ends)
        keys = map_points(transform, np.column_stack([self._key_frames, self._key_values]))
        painter.save()
        painter.resetTransform()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        pen = QPen(self._colour, 1.0)
        pen.setCosmetic(True)
        dim = QColor(self._colour)
        dim.setAlphaF(0.4)
        faint = QPen(dim, 1.0)
        faint.setCosmetic(True)
        painter.setPen(faint)
        painter.drawLine(QPointF(*flat[0]), QPointF(*curve[0]))
        painter.drawLine(QPointF(*curve[-1]), QPointF(*flat[1]))
        if curve.shape[0] > 1:
            painter.setPen(pen)
            painter.drawPath(pg.arrayToQPath(curve[:, 0], np.clip(curve[:, 1], -1e6, 1e6)))
        outline = QPen(QColor("#000000"), 1.0)
        outline.setCosmetic(True)
        painter.setPen(outline)
        d = _DIAMOND
        for index, (x, y) in enumerate(keys.tolist()):
            chosen = index == self._selected
            painter.setBrush(QBrush(QColor(SELECTION if chosen else self._colour)))
            painter.drawPolygon(
                QPolygonF(
                    [QPointF(x, y - d), QPointF(x + d, y), QPointF(x, y + d), QPointF(x - d, y)]
                )
            )
        painter.restore()
