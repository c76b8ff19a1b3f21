"""The velocity overlay (Rive's speed graph) and the spacing ticks of the graph editor.

The overlay draws the chosen curves' first derivative (value per frame, ``Track.evaluate(t,
n=1)``) on a second value axis at the plot's right: a ViewBox of its own behind the main one,
sharing its frames, with values framed to what is visible (zero always in view, a faint zero
line drawn). It takes no mouse input: every gesture stays the main plot's. The spacing ticks
mark each whole frame on the chosen curves themselves, so how far the value moves per frame
reads as the gaps between ticks (an animator's spacing chart). Both sample only the visible
frames and are sampled again when the range, the chosen curves or their tracks change.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QObject, Qt
from PySide6.QtGui import QColor

from app.document import Document
from app.theme import GRID, TEXT_DIM

__all__ = ["MAX_TICKS", "VELOCITY_ALPHA", "VELOCITY_PEN_STYLE", "VelocityOverlay"]

TrackKey = tuple[str, str]
VELOCITY_PEN_STYLE = Qt.PenStyle.DashLine
VELOCITY_ALPHA = 190  # of 255: the velocity reads as secondary to the curves it describes
MAX_TICKS = 4000  # no ticks when more whole frames than this are visible (or under 3 px apart)
_TICK_PIXELS = 3.0


class VelocityOverlay(QObject):
    """The velocity curves on the right-hand axis and the spacing ticks (module doc)."""

    def __init__(
        self,
        document: Document,
        plot_item: pg.PlotItem,
        view_box: pg.ViewBox,
        colour: Callable[[TrackKey], str],
    ) -> None:
        super().__init__(view_box)
        self._document = document
        self._plot_item = plot_item
        self._view_box = view_box
        self._colour = colour
        self._keys: list[TrackKey] = []
        self._shown = False
        self._ticks_shown = False
        self.box = pg.ViewBox(enableMenu=False)
        self.box.setMouseEnabled(False, False)
        self.box.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.box.setAcceptHoverEvents(False)
        self.box.setZValue(view_box.zValue() - 1)  # behind the main plot: no event reaches it
        self.box.hide()
        plot_item.scene().addItem(self.box)
        self.box.setXLink(view_box)
        self.axis = plot_item.getAxis("right")
        self.axis.linkToView(self.box)
        self.axis.enableAutoSIPrefix(False)  # "0.8", not "800 (x0.001)"
        self.axis.setLabel("value / frame", color=TEXT_DIM)
        self.axis.setPen(pg.mkPen(GRID))
        self.axis.setTextPen(pg.mkPen(TEXT_DIM))
        self._zero = pg.InfiniteLine(pos=0.0, angle=0, pen=pg.mkPen(GRID, width=1))
        self.box.addItem(self._zero, ignoreBounds=True)
        self._curves: dict[TrackKey, pg.PlotCurveItem] = {}
        self._ticks: dict[TrackKey, pg.ScatterPlotItem] = {}
        view_box.sigResized.connect(self._fit_geometry)
        view_box.sigXRangeChanged.connect(self.refresh)
        self._fit_geometry()

    # --- state ---------------------------------------------------------------------------------

    @property
    def shown(self) -> bool:
        """Whether the velocity curves (and the right-hand axis) are drawn."""
        return self._shown

    @property
    def ticks_shown(self) -> bool:
        """Whether the spacing ticks are drawn on the chosen curves."""
        return self._ticks_shown

    @property
    def keys(self) -> list[TrackKey]:
        """The tracks whose velocity and ticks are drawn."""
        return list(self._keys)

    def curves(self) -> dict[TrackKey, pg.PlotCurveItem]:
        """The velocity curve items, by track."""
        return dict(self._curves)

    def ticks(self) -> dict[TrackKey, pg.ScatterPlotItem]:
        """The spacing tick items, by track."""
        return dict(self._ticks)

    # --- commands ------------------------------------------------------------------------------

    def set_shown(self, shown: bool) -> None:
        """Draw the velocity overlay or not."""
        self._shown = bool(shown)
        self.box.setVisible(self._shown)
        self._plot_item.showAxis("right", self._shown)
        self._rebuild()

    def set_ticks_shown(self, shown: bool) -> None:
        """Draw the spacing ticks or not."""
        self._ticks_shown = bool(shown)
        self._rebuild()

    def set_keys(self, keys: Iterable[TrackKey]) -> None:
        """Draw these tracks (the editor's chosen curves)."""
        chosen = list(keys)
        if chosen != self._keys:
            self._keys = chosen
            self._rebuild()

    def refresh(self) -> None:
        """Sample the drawn tracks again (their tracks or the visible frames changed)."""
        if not (self._shown or self._ticks_shown) or not self._keys:
            return
        (lo, hi), _ = self._view_box.viewRange()
        width = max(float(self._view_box.width()), 16.0)
        grid = np.linspace(lo, hi, int(min(max(2.0 * width, 64.0), 16384.0)))
        low, high = 0.0, 0.0
        for key in self._keys:
            track = self._document.track(*key)
            if self._shown:
                speed = np.asarray(track.evaluate(grid, n=1))
                finite = speed[np.isfinite(speed)]
                if finite.size:
                    low, high = min(low, float(finite.min())), max(high, float(finite.max()))
                self._curves[key].setData(grid, np.clip(speed, -1e12, 1e12))
            if self._ticks_shown:
                frames = np.arange(np.ceil(lo), np.floor(hi) + 1.0)
                if frames.size > MAX_TICKS or frames.size * _TICK_PIXELS > width:
                    frames = frames[:0]
                self._ticks[key].setData(frames, np.asarray(track.evaluate(frames)))
        if self._shown:
            margin = 0.08 * (high - low) if high > low else 1.0
            self.box.setYRange(low - margin, high + margin, padding=0.0)

    # --- internals ---------------------------------------------------------------------------

    def _rebuild(self) -> None:
        for item in self._curves.values():
            self.box.removeItem(item)
        for tick in self._ticks.values():
            self._view_box.removeItem(tick)
        self._curves, self._ticks = {}, {}
        for key in self._keys:
            colour = QColor(self._colour(key))
            if self._shown:
                faint = QColor(colour)
                faint.setAlpha(VELOCITY_ALPHA)
                pen = pg.mkPen(faint, width=1, style=VELOCITY_PEN_STYLE)
                curve = pg.PlotCurveItem(pen=pen, antialias=True)
                self.box.addItem(curve)
                self._curves[key] = curve
            if self._ticks_shown:
                ticks = pg.ScatterPlotItem(
                    symbol="|", size=7, pen=pg.mkPen(colour, width=1), brush=None, pxMode=True
                )
                ticks.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
                ticks.setZValue(9)  # under the curves and their keys (10)
                self._view_box.addItem(ticks, ignoreBounds=True)
                self._ticks[key] = ticks
        self.refresh()

    def _fit_geometry(self) -> None:
        self.box.setGeometry(self._view_box.sceneBoundingRect())
        self.box.linkedViewChanged(self._view_box, self.box.XAxis)
