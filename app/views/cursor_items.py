"""Plot items that follow the current frame at playback: drawn and bounded by Qt's own items.

A pyqtgraph ``InfiniteLine`` or ``ScatterPlotItem`` moved once a frame re-places itself in
Python (bounds from the view, symbol records) and answers the repaint's bounds queries in Python.
These are Qt's own line and pixmap items: a move is a ``setPos`` and a repaint runs no Python,
which matters when three plots follow a 60 fps playback (the crowd's played frame: −5% of its
instructions, measured with callgrind).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
from pyqtgraph.graphicsItems.ScatterPlotItem import renderSymbol
from PySide6.QtCore import QLineF, Qt
from PySide6.QtGui import QBrush, QPen, QPixmap
from PySide6.QtWidgets import QGraphicsItem, QGraphicsLineItem, QGraphicsPixmapItem

__all__ = ["FrameCursor", "PositionDot"]


class FrameCursor(QGraphicsLineItem):
    """A vertical line at a frame across the whole height of its view box (the current frame)."""

    def __init__(self, view_box: pg.ViewBox, pen: QPen, z: float = 20.0) -> None:
        """Put the line into view_box (left out of its auto-range) at frame 0."""
        super().__init__()
        self.setPen(pen)
        self.setZValue(z)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setAcceptHoverEvents(False)
        self._view_box = view_box
        self._value = 0.0
        view_box.addItem(self, ignoreBounds=True)
        view_box.sigYRangeChanged.connect(self._span)
        self._span()

    def value(self) -> float:
        """The frame the line is at."""
        return self._value

    def setValue(self, frame: float) -> None:
        """Move the line to frame."""
        frame = float(frame)
        if frame != self._value:
            self._value = frame
            self.setPos(frame, 0.0)

    def _span(self, *_: Any) -> None:
        """Reach past the visible values by a view's height either way (a pan of up to that much
        before the next range signal still shows a whole line)."""
        low, high = (float(v) for v in self._view_box.viewRange()[1])
        reach = max(high - low, 1e-9)
        self.setLine(QLineF(0.0, low - reach, 0.0, high + reach))


class PositionDot(QGraphicsPixmapItem):
    """A pyqtgraph symbol of a fixed size in pixels at a point of the plot (where the object
    is), or none: the very picture a ``ScatterPlotItem`` of one spot draws, placed by Qt;
    clicks pass through to what lies under it."""

    def __init__(self, view_box: pg.ViewBox, symbol: str, size: float, pen: QPen, z: float) -> None:
        """Put the (hidden) symbol into view_box, left out of its auto-range."""
        super().__init__()
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        self.setZValue(z)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setAcceptHoverEvents(False)
        self._symbol, self._size, self._pen = symbol, float(size), QPen(pen)
        self._dpr = 0.0
        self._at: tuple[float, float] | None = None
        self.setVisible(False)
        view_box.addItem(self, ignoreBounds=True)

    def _render(self) -> None:
        """The symbol's picture at the view's pixel ratio (as a scatter's atlas holds it)."""
        views = self.scene().views() if self.scene() is not None else []
        dpr = float(views[0].devicePixelRatioF()) if views else 1.0
        if dpr == self._dpr:
            return
        self._dpr = dpr
        image = renderSymbol(self._symbol, self._size, self._pen, QBrush(), dpr=dpr)
        pixmap = QPixmap.fromImage(image)
        pixmap.setDevicePixelRatio(dpr)
        self.setPixmap(pixmap)
        side = image.width() / dpr
        self.setOffset(-0.5 * side, -0.5 * side)

    def show_at(self, xy: Any) -> None:
        """Put the symbol at xy ((2,) or (1, 2) in plot units), or hide it (None or empty)."""
        point = None if xy is None else np.asarray(xy, dtype=np.float64).reshape(-1)
        if point is None or point.size == 0:
            self._at = None
            self.setVisible(False)
            return
        self._render()
        at = (float(point[0]), float(point[1]))
        if at != self._at:
            self._at = at
            self.setPos(*at)
        self.setVisible(True)

    def getData(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, y) of the symbol, as a scatter's ``getData`` gives them (empty when hidden)."""
        if self._at is None:
            return np.zeros(0), np.zeros(0)
        return np.array([self._at[0]]), np.array([self._at[1]])
