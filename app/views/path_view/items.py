"""What the path view draws: its pyqtgraph layers and the speed legend, fed with plot coordinates.

The layers know nothing of the model: the view hands them arrays from ``geometry``. The control
points and Hermite handles are ``DragPoints`` (event sources for the view's gestures); the
position marker lets clicks through to the point under it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QEvent, QObject, QPointF, QRectF, Qt
from PySide6.QtWidgets import QLabel, QWidget

from app import theme
from app.views.cursor_items import PositionDot
from app.views.path_view.geometry import SPEED_BINS, ControlLayout
from app.views.plot_items import (
    ClickCallback,
    DragPoints,
    LeanScatter,
    PointerDrag,
    PointGestures,
    PointsCallback,
    cosmetic_pen,
    holds_points,
)
from core.curve import FloatArray

__all__ = ["GRIP_PIXELS", "SPEED_COLOURS", "Marker", "PathLayers", "SpeedLegend", "TickGrips"]

SPEED_COLOURS = ("#4c9aff", "#2ec8b8", "#f5d90a", "#f76b15", "#e5484d")
"""Slow to fast (the speed-coloured path is drawn 2 px wide over the ticks: it is optional)."""
TICK_COLOUR = "#b8bcc4"
EQUAL_COLOUR = theme.CHANNEL_COLORS[0]


class Marker(LeanScatter):
    """A marker drawn over the control points that lets clicks through to them."""

    def mouseClickEvent(self, ev: Any) -> None:
        """Never take a click: the point underneath gets it."""
        ev.ignore()


def _no_drag(_index: int, _step: PointerDrag) -> None:
    """A tick drag nobody listens to."""


class PathLayers:
    """The path view's layers in one plot, bottom to top: the curve, the control polygon, the
    tangent lines, the frame ticks, the equal-length ticks, the speed colours, the handles, the
    control points and the position marker."""

    def __init__(
        self,
        plot: Any,
        on_point_drag: PointsCallback,
        on_point_click: ClickCallback,
        on_handle_drag: PointsCallback,
        on_handle_click: ClickCallback,
        on_tick_drag: PointsCallback | None = None,
    ) -> None:
        self.curve = pg.PlotCurveItem(pen=cosmetic_pen(theme.ACCENT), skipFiniteCheck=True)
        colours = pg.ColorMap(np.linspace(0.0, 1.0, len(SPEED_COLOURS)), list(SPEED_COLOURS))
        self.speed_colours = colours.map(np.linspace(0.0, 1.0, SPEED_BINS), mode="qcolor")
        self.speed_curves = [
            pg.PlotCurveItem(pen=cosmetic_pen(colour.name(), 2.0), skipFiniteCheck=True)
            for colour in self.speed_colours
        ]
        self.polygon = pg.PlotCurveItem(
            pen=cosmetic_pen(theme.TEXT_DIM, style=Qt.PenStyle.DashLine), skipFiniteCheck=True
        )
        self.tangent_lines = pg.PlotCurveItem(pen=cosmetic_pen(theme.TEXT_DIM), connect="pairs")
        self.ticks = pg.PlotCurveItem(pen=cosmetic_pen(TICK_COLOUR), connect="pairs")
        self.equal_ticks = pg.PlotCurveItem(pen=cosmetic_pen(EQUAL_COLOUR), connect="pairs")
        for separate in (self.tangent_lines, self.ticks, self.equal_ticks):
            # 1-px segments drawn as lines from the arrays: the pixels of one path of them,
            # without building that path after every change.
            separate.setSegmentedLineMode("on")
        # Each frame tick's centre, unseen: a press there drags the tick (retimes the frame).
        self.tick_grips = TickGrips(on_tick_drag if on_tick_drag is not None else _no_drag)
        # The frame being retimed by a tick drag: where the object is at that frame.
        self.retimed = Marker(
            size=11, symbol="d", pen=pg.mkPen(theme.SELECTION, width=1.5), brush=None
        )
        self.retimed.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        # Where the object is: moved at every played frame, so Qt's own item (no Python paint).
        pen = pg.mkPen(theme.SELECTION, width=2.5)
        self.marker = PositionDot(plot.getViewBox(), "o", 15, pen, z=0.0)
        # The points of a path being drawn, joined in the order they were clicked.
        self.sketch = pg.PlotDataItem(
            pen=cosmetic_pen(theme.SELECTION, style=Qt.PenStyle.DashLine),
            symbol="o",
            symbolSize=8,
            symbolBrush=pg.mkBrush(theme.SELECTION),
            symbolPen=None,
        )
        self.sketch.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.handles = DragPoints(on_handle_drag, on_handle_click, pxMode=True)
        self.points = DragPoints(on_point_drag, on_point_click, pxMode=True)
        # The same pen and brush objects every time: pyqtgraph's symbol atlas keys on their ids.
        self._point_brush = pg.mkBrush(theme.TEXT)
        self._fixed_brush = pg.mkBrush(theme.TEXT_DIM)
        self._handle_brush = pg.mkBrush(theme.PANEL_LIGHT)
        self._selected_brush = pg.mkBrush(theme.SELECTION)
        self._outline = pg.mkPen(theme.BACKGROUND, width=1)
        self._handle_pen = pg.mkPen(theme.TEXT, width=1)
        # How the control points are styled now: (which are handles, the selected, editable).
        self._controls: tuple[Any, ...] | None = None
        layers = [
            self.curve,
            self.polygon,
            self.tangent_lines,
            self.ticks,
            self.equal_ticks,
            *self.speed_curves,
            self.tick_grips,
            self.retimed,
            self.handles,
            self.points,
            self.marker,
            self.sketch,
        ]
        for z, layer in enumerate(layers):
            layer.setZValue(z)
            if layer is not self.marker:  # (the marker is in the view already, unbounded)
                plot.addItem(layer)

    def fit_items(self) -> list[Any]:
        """The layers a view range that frames the path must hold (those with data)."""
        items = [self.curve, self.points, self.handles]
        return [item for item in items if len(item.getData()[0])]

    def show_curve(self, xy: FloatArray) -> None:
        """The path in one colour."""
        _set_curve(self.curve, xy)
        self.curve.setVisible(True)
        for curve in self.speed_curves:
            curve.setVisible(False)

    def show_speed(self, xy: FloatArray, bins: NDArray[np.intp]) -> None:
        """The path coloured by speed: segment i (samples i, i + 1) in colour bins[i]."""
        for index, curve in enumerate(self.speed_curves):
            connect = np.zeros(len(xy), dtype=bool)
            connect[:-1] = bins == index
            _set_curve(curve, xy, connect)
            curve.setVisible(bool(connect.any()))
        # The plain curve stays (hidden) so fitting the view has one item with all samples.
        _set_curve(self.curve, xy)
        self.curve.setVisible(False)

    def show_controls(self, layout: ControlLayout, selected: int | None, editable: bool) -> None:
        """The control points (the selected one highlighted, read-only ones dimmed), the control
        polygon and the Hermite handles with their lines. Layers given what they show already
        are left alone (every layer here: a layer set again repaints for the same pixels)."""
        count = layout.points.shape[0]
        handles = layout.handles
        if selected is not None and not 0 <= selected < count:
            selected = None
        styled = (tuple(handles), selected, editable)
        if styled == self._controls and len(self.points.data) == count:
            if not _holds(self.points, layout.points):  # a drag step: the same points moved
                self.points.move_points(layout.points[:, 0], layout.points[:, 1])
        else:
            self._controls = styled
            point_brush = self._point_brush if editable else self._fixed_brush
            brushes = [self._handle_brush if h else point_brush for h in handles]
            if selected is not None:
                brushes[selected] = self._selected_brush
            self.points.setData(
                pos=layout.points,
                symbol=["d" if h else "o" for h in handles],
                size=[9 if h else 10 for h in handles],
                brush=brushes,
                pen=[self._handle_pen if h else self._outline for h in handles],
            )
        polygon = layout.polygon
        if len(polygon):
            _set_curve(self.polygon, polygon)
        else:
            _empty(self.polygon)
        tangents = len(layout.tangent_ends) > 0
        if tangents:
            ends = layout.tangent_ends
            if len(self.handles.data) == len(ends):  # one style for all: only places change
                if not _holds(self.handles, ends):
                    self.handles.move_points(ends[:, 0], ends[:, 1])
            else:
                self.handles.setData(
                    pos=layout.tangent_ends,
                    symbol="d",
                    size=8,
                    brush=self._handle_brush,
                    pen=self._handle_pen,
                )
            _set_curve(self.tangent_lines, layout.tangent_lines, "pairs")
        else:
            _empty(self.handles)
            _empty(self.tangent_lines)
        self.handles.setVisible(tangents)  # an empty scatter paints too

    def show_ticks(self, segments: FloatArray, equal: FloatArray | None) -> None:
        """The frame ticks and, if given, the equal-length ticks ((2N, 2) segment ends)."""
        _set_curve(self.ticks, segments, "pairs")
        if equal is None:
            _empty(self.equal_ticks)
        else:
            _set_curve(self.equal_ticks, equal, "pairs")

    def show_tick_grips(self, centres: FloatArray) -> None:
        """Where the frame ticks can be grabbed: their centres ((F, 2) plot coordinates)."""
        if not _holds(self.tick_grips, centres):
            self.tick_grips.setData(pos=centres)

    def show_retimed(self, xy: FloatArray | None) -> None:
        """Where the object is at the frame a tick drag retimes ((1, 2)), or none (hidden: an
        empty scatter paints too)."""
        if xy is None:
            _empty(self.retimed)
        else:
            self.retimed.setData(pos=xy)
        self.retimed.setVisible(xy is not None)

    def show_sketch(self, xy: FloatArray | None) -> None:
        """The points of a path being drawn ((k, 2) plot coordinates), or none."""
        if xy is None or len(xy) == 0:
            self.sketch.setData([], [])
        else:
            self.sketch.setData(xy[:, 0], xy[:, 1])

    def set_grabbable(self, on: bool) -> None:
        """Let the control points, handles and ticks take the mouse (off while drawing: every
        click then places a point)."""
        buttons = Qt.MouseButton.AllButtons if on else Qt.MouseButton.NoButton
        for item in (self.points, self.handles, self.tick_grips):
            item.setAcceptedMouseButtons(buttons)

    def show_marker(self, xy: FloatArray | None) -> None:
        """The object's position ((1, 2)), or none."""
        self.marker.show_at(xy)

    def clear(self) -> None:
        """Draw nothing (no object, or no path); layers empty already are left alone."""
        layers: Sequence[Any] = (
            self.curve,
            *self.speed_curves,
            self.polygon,
            self.tangent_lines,
            self.ticks,
            self.equal_ticks,
            self.handles,
            self.points,
            self.retimed,
        )
        for layer in layers:
            _empty(layer)
        self.marker.show_at(None)
        if len(self.tick_grips.getData()[0]):
            self.tick_grips.setData()


def _set_curve(item: Any, xy: FloatArray, connect: Any = "all") -> None:
    """Give a curve layer the points xy ((N, 2)) joined by ``connect``, unless it shows just
    those already (setting them again repaints the layer for the same pixels)."""
    shown = item.opts.get("connect", "all")
    same_connect = (
        np.array_equal(shown, connect)
        if isinstance(connect, np.ndarray) or isinstance(shown, np.ndarray)
        else shown == connect
    )
    if not (same_connect and _holds(item, xy)):
        item.setData(xy[:, 0], xy[:, 1], connect=connect)


def _holds(item: Any, xy: FloatArray) -> bool:
    """Whether a layer's points are xy ((N, 2)) exactly."""
    return holds_points(item, xy[:, 0], xy[:, 1])


def _empty(item: Any) -> None:
    """Clear a layer's data unless it has none already (clearing it again costs a redraw of
    nothing)."""
    x = item.getData()[0]
    if x is not None and len(x):
        item.setData([], [])


GRIP_PIXELS = 11.0
"""The side of a tick grip's square, in pixels: a press within half of it of a tick's centre (in
x and in y) takes the tick (the square a 10-px scatter symbol of the same use covered)."""


_HALF_DIAGONAL = 0.7072  # pyqtgraph's scatter pads its symbols by 0.7072 of their side


class TickGrips(PointGestures, pg.GraphicsObject):
    """Each frame tick's centre, hit-tested but never drawn: a press near one drags that tick.

    It keeps the centres as two arrays, so a new set costs a copy (a scatter item of a thousand
    invisible symbols spent milliseconds styling them on every redraw of the ticks).
    """

    def __init__(self, on_drag: PointsCallback) -> None:
        super().__init__(on_drag)
        self._x = np.zeros(0)
        self._y = np.zeros(0)
        self._extent: tuple[float, float, float, float] | None = None  # x0, x1, y0, y1

    def setData(self, pos: FloatArray | Sequence[Any] = ()) -> None:
        """Grip these centres ((F, 2) data coordinates; empty: none)."""
        xy = np.asarray(pos, dtype=np.float64).reshape(-1, 2)
        self.prepareGeometryChange()
        self._x, self._y = xy[:, 0].copy(), xy[:, 1].copy()
        self._extent = None
        if len(xy):
            (x0, y0), (x1, y1) = np.nanmin(xy, axis=0), np.nanmax(xy, axis=0)
            self._extent = float(x0), float(x1), float(y0), float(y1)
        self.informViewBoundsChanged()

    def getData(self) -> tuple[FloatArray, FloatArray]:
        """The centres' x and y."""
        return self._x, self._y

    def index_at(self, pos: QPointF) -> int | None:
        """The last centre whose grip square holds pos (data coordinates), or None."""
        half_x, half_y = self._half_grip()
        hit = (np.abs(self._x - pos.x()) < half_x) & (np.abs(self._y - pos.y()) < half_y)
        found = np.flatnonzero(hit)
        return int(found[-1]) if len(found) else None

    def _half_grip(self) -> tuple[float, float]:
        """Half a grip's side in data units along x and y (0 while the view has no size)."""
        px, py = self.pixelVectors()
        lengths = [0.0 if v is None else v.length() for v in (px, py)]
        return GRIP_PIXELS / 2 * lengths[0], GRIP_PIXELS / 2 * lengths[1]

    def dataBounds(
        self, ax: int, frac: float = 1.0, orthoRange: Sequence[float] | None = None
    ) -> tuple[float | None, float | None]:
        """The centres' extent along axis ax (for a view box ranging over its items)."""
        values, other = (self._x, self._y) if ax == 0 else (self._y, self._x)
        if orthoRange is not None:
            values = values[(other >= orthoRange[0]) & (other <= orthoRange[1])]
        if len(values) == 0:
            return None, None
        if frac >= 1.0:
            return float(np.nanmin(values)), float(np.nanmax(values))
        low, high = np.nanpercentile(values, [50 * (1 - frac), 50 * (1 + frac)])
        return float(low), float(high)

    def pixelPadding(self) -> float:
        """The grips reach past the centres by half a grip's diagonal (rounded up as
        pyqtgraph's scatter rounds it), in pixels."""
        return GRIP_PIXELS * _HALF_DIAGONAL

    def boundingRect(self) -> QRectF:
        """The centres' extent, padded by half a grip's diagonal on screen."""
        if self._extent is None:
            return QRectF()
        x0, x1, y0, y1 = self._extent
        half_x, half_y = self._half_grip()
        pad_x, pad_y = 2 * half_x * _HALF_DIAGONAL, 2 * half_y * _HALF_DIAGONAL
        return QRectF(x0 - pad_x, y0 - pad_y, x1 - x0 + 2 * pad_x, y1 - y0 + 2 * pad_y)

    def viewTransformChanged(self) -> None:
        """A zoom changes how far the grips reach in data units."""
        self.prepareGeometryChange()
        super().viewTransformChanged()

    def paint(self, *args: Any) -> None:
        """Nothing to draw: the ticks are drawn by their own layer."""
        return None


class SpeedLegend(QLabel):
    """The speed colours' range, drawn over the plot's top-right corner (it follows resizes)."""

    def __init__(self, plot: QWidget) -> None:
        super().__init__(plot)
        self.setTextFormat(Qt.TextFormat.RichText)
        self.setStyleSheet(
            f"background: {theme.PANEL}; border: 1px solid {theme.GRID}; padding: 1px 4px;"
        )
        self.hide()
        plot.installEventFilter(self)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Keep to the corner when the plot is resized."""
        if event.type() == QEvent.Type.Resize and watched is self.parentWidget():
            self.place()
        return super().eventFilter(watched, event)

    def show_top(self, top: float) -> None:
        """Show slow 0 → fast ``top`` (units per frame), in the corner."""
        slow, fast, dim = SPEED_COLOURS[0], SPEED_COLOURS[-1], theme.TEXT_DIM
        self.setText(
            f"<span style='color:{slow}'>slow 0</span> <span style='color:{dim}'>→</span> "
            f"<span style='color:{fast}'>fast {top:.3g}</span>"
            f"<span style='color:{dim}'> /frame</span>"
        )
        self.adjustSize()
        self.place()
        self.show()

    def place(self) -> None:
        """Keep to the top-right corner of the plot (after a resize)."""
        parent = self.parentWidget()
        if parent is not None:
            self.move(max(parent.width() - self.width() - 8, 0), 6)
