"""The graph editor's item for an expression channel: its curve over the visible frames, dashed,
with no keys to pick (an expression is edited as text, in the inspector, or baked to keys).

Like ``TrackItem`` it samples the visible range at about two samples per pixel and evaluates
lazily (when drawn or asked for); the values come from a function the editor gives it (the
scene's ``expression_values``, which evaluates only what the channel reads). An evaluation that
fails (a division by zero in view, a half-made edit) draws no curve and keeps the reason.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPen
from PySide6.QtWidgets import QStyleOptionGraphicsItem, QWidget

__all__ = ["EXPRESSION_DASHES", "ExpressionItem"]

FloatArray = NDArray[np.float64]
Sampler = Callable[[FloatArray], FloatArray]
EXPRESSION_DASHES = (6.0, 4.0)
"""The dash pattern (pixels on, off) that tells an expression curve from a keyed one."""


class ExpressionItem(pg.GraphicsObject):
    """One expression channel's curve in the plot, dashed and never picked (module doc)."""

    def __init__(
        self,
        key: tuple[str, str],
        colour: str,
        sample: Sampler,
        on_error: Callable[[str], None] | None = None,
    ) -> None:
        """key: the (object, channel) drawn; sample: its values at frames; on_error: told the
        reason when an evaluation starts failing (not again while it keeps failing so)."""
        super().__init__()
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self._key = key
        self._colour = QColor(colour)
        self._sample = sample
        self._on_error = on_error
        self._grid: FloatArray = np.linspace(0.0, 100.0, 64)
        self._bounds = QRectF(0.0, 0.0, 100.0, 1.0)
        self._samples: tuple[FloatArray, FloatArray] = (np.zeros(0), np.zeros(0))
        self._error: str | None = None
        self._stale = True
        self._map = (1.0, 0.0)  # drawn = scale · value + offset (normalized or stacked)

    @property
    def key(self) -> tuple[str, str]:
        """The (object, channel) drawn."""
        return self._key

    @property
    def colour(self) -> QColor:
        """The curve's colour."""
        return QColor(self._colour)

    @property
    def samples(self) -> tuple[FloatArray, FloatArray]:
        """The (frames, values) the curve is drawn through (empty when evaluation failed)."""
        return self._fresh_samples()

    @property
    def error(self) -> str | None:
        """Why the last evaluation failed, or None."""
        self._fresh_samples()
        return self._error

    def pen(self) -> QPen:
        """The curve's pen: thin, cosmetic, dashed."""
        pen = QPen(self._colour, 1.0)
        pen.setCosmetic(True)
        pen.setStyle(Qt.PenStyle.CustomDashLine)
        pen.setDashPattern(list(EXPRESSION_DASHES))
        return pen

    def values_between(self, first: float, last: float, count: int = 512) -> FloatArray:
        """The channel at ``count`` frames from first to last (for framing); empty on failure."""
        try:
            return np.asarray(self._sample(np.linspace(first, last, count)), dtype=np.float64)
        except ValueError:
            return np.zeros(0)

    def set_value_map(self, scale: float, offset: float) -> None:
        """Draw the values as scale · value + offset (normalized or stacked; 1, 0: as they are),
        as a ``TrackItem`` draws its track's."""
        value_map = (float(scale), float(offset))
        if value_map != self._map:
            self._map = value_map
            self.update()

    @property
    def value_map(self) -> tuple[float, float]:
        """(scale, offset) of the drawn values (``set_value_map``)."""
        return self._map

    def refresh(self) -> None:
        """The scene changed: evaluate again when next drawn."""
        self._stale = True
        self.update()

    def viewRangeChanged(self) -> None:
        """The visible range changed: sample it again."""
        self.resample()

    def resample(self) -> None:
        """Sample the visible frames at about two samples per pixel (evaluated when needed)."""
        view = self.getViewBox()
        self.prepareGeometryChange()
        if view is not None:
            rect = view.viewRect()
            width = max(float(view.width()), 16.0)
            self._bounds = QRectF(rect)
            count = int(min(max(2.0 * width, 64.0), 16384.0))
            self._grid = np.linspace(rect.left(), rect.right(), count)
        self.refresh()

    def _fresh_samples(self) -> tuple[FloatArray, FloatArray]:
        if self._stale:
            self._stale = False
            frames = self._grid
            try:
                values = np.asarray(self._sample(frames), dtype=np.float64)
            except ValueError as error:
                reason = str(error)
                if reason != self._error and self._on_error is not None:
                    self._on_error(reason)
                self._error = reason
                self._samples = (np.zeros(0), np.zeros(0))
            else:
                self._error = None
                self._samples = (frames, values)
        return self._samples

    def boundingRect(self) -> QRectF:
        """The visible range (the curve is sampled across it)."""
        return QRectF(self._bounds)

    def paint(
        self,
        painter: QPainter,
        option: QStyleOptionGraphicsItem,
        widget: QWidget | None = None,
    ) -> None:
        """Draw the dashed curve in device pixels."""
        frames, values = self._fresh_samples()
        if frames.size < 2:
            return
        scale, offset = self._map
        if (scale, offset) != (1.0, 0.0):
            values = scale * values + offset
        transform = painter.transform()
        x = transform.m11() * frames + transform.m21() * values + transform.dx()
        y = transform.m12() * frames + transform.m22() * values + transform.dy()
        painter.save()
        painter.resetTransform()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        painter.setPen(self.pen())
        painter.drawPath(pg.arrayToQPath(x, np.clip(y, -1e6, 1e6)))
        painter.restore()
