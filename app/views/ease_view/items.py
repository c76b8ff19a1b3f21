"""What the ease profile draws: its two plots over one frame axis and their pyqtgraph items.

The distance plot s(frame) sits above the speed plot; both show the current frame as a line and
each timing parameter as a ``DragLine`` (labelled in the distance plot); a custom track's keys are
``DragPoints`` on the s-curve. The items know nothing of the model: the view hands them arrays
and ``core.timing.TimingParameter`` lists. Lines and points are event sources for the gestures.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pyqtgraph as pg

from app import theme
from app.views.cursor_items import FrameCursor
from app.views.plot_items import (
    DragLine,
    DragPoints,
    LeanScatter,
    LegibleAxis,
    LineCallback,
    PointsCallback,
    cosmetic_pen,
    holds_points,
    move_scatter_points,
    skip_hover_while_dragging,
    style_plot,
    without_index,
)
from core.curve import FloatArray
from core.timing import TimingParameter

__all__ = ["EaseLayers", "ParameterLines", "ease_plots"]

LINE_COLOURS = {
    "start": theme.TEXT_DIM,
    "end": theme.TEXT_DIM,
    "a": theme.CHANNEL_COLORS[0],
    "b": theme.CHANNEL_COLORS[1],
}
"""A parameter line's colour by name (a pair's frames: CHANNEL_COLORS[2])."""
LABEL_HEIGHTS = {"start": 0.9, "a": 0.9, "b": 0.6, "end": 0.1}
"""Where each line's label sits (0 bottom, 1 top of the distance plot): clear of the s-curve."""
LABEL_FLIP = 0.82
"""A label right of its line unless the line is in this much of the plot's width from the left."""
SPEED_TITLES = ("speed /frame", "speed")
"""The speed axis's title, the first that fits along it (``LegibleAxis``)."""
FRAME_TITLE_LEAST = 190
"""The plots' widget shows the frame axis's title from this height in pixels; shorter, the room
goes to the plots (the frame numbers stay, and the timeline's ruler lines up below)."""


class _EasePlots(pg.GraphicsLayoutWidget):
    """The two plots' widget: it drops the frame axis's title when it is short."""

    frame_axis: Any = None  # the speed plot's bottom axis, once made

    def resizeEvent(self, ev: Any) -> None:
        if self.frame_axis is not None:
            self.frame_axis.showLabel(self.height() >= FRAME_TITLE_LEAST)
        super().resizeEvent(ev)


def ease_plots(hint: str) -> tuple[Any, Any, Any]:
    """(the plots' widget, the distance plot, the speed plot): themed, x-linked, panned and zoomed
    along the frames only."""
    plots = _EasePlots()
    skip_hover_while_dragging(plots.scene())
    without_index(plots.scene())
    plots.setBackground(theme.BACKGROUND)
    plots.setToolTip(hint)
    distance = plots.addPlot(row=0, col=0, axisItems={"left": LegibleAxis("left")})
    speed = plots.addPlot(row=1, col=0, axisItems={"left": LegibleAxis("left", SPEED_TITLES)})
    speed.setXLink(distance)
    for plot in (distance, speed):
        style_plot(plot)
        plot.getAxis("left").setWidth(46)
        plot.getViewBox().setMouseEnabled(x=True, y=False)
    distance.setLabel("left", "s", color=theme.TEXT_DIM)
    speed.setLabel("left", SPEED_TITLES[0], color=theme.TEXT_DIM)
    speed.setLabel("bottom", "frame", color=theme.TEXT_DIM)
    plots.frame_axis = speed.getAxis("bottom")
    distance.getAxis("bottom").setStyle(showValues=False)
    speed.getAxis("left").enableAutoSIPrefix(False)
    return plots, distance, speed


class ParameterLines:
    """One draggable line per timing parameter in each plot, labelled in the distance plot."""

    def __init__(self, plots: Sequence[Any], on_drag: LineCallback) -> None:
        self._plots = tuple(plots)
        self._on_drag = on_drag
        self._lines: dict[str, tuple[DragLine, DragLine]] = {}

    def names(self) -> list[str]:
        """The parameters shown, in frame order."""
        return list(self._lines)

    def line(self, name: str, plot: int = 1) -> DragLine | None:
        """The line of parameter name in the distance (0) or speed (1) plot, or None."""
        pair = self._lines.get(name)
        return None if pair is None else pair[plot]

    def shows(self, parameters: Sequence[TimingParameter]) -> bool:
        """Whether these parameters have their lines already (only frames and labels differ)."""
        return [p.name for p in parameters] == list(self._lines)

    def show(self, parameters: Sequence[TimingParameter], x_range: tuple[float, float]) -> None:
        """Lines at the parameters' frames with their labels (if the names changed, the lines
        there are restyled for the new ones, in order, and only the missing ones made)."""
        if not self.shows(parameters):
            kept = list(self._lines.values())
            for pair in kept[len(parameters) :]:
                for plot, line in zip(self._plots, pair, strict=True):
                    plot.removeItem(line)
            self._lines = {}
            for i, parameter in enumerate(parameters):
                colour = LINE_COLOURS.get(parameter.name, theme.CHANNEL_COLORS[2])
                if i < len(kept):
                    pair = kept[i]
                    for line in pair:
                        line.restyle(parameter.name, colour)
                else:
                    pair = (
                        DragLine(parameter.name, self._on_drag, colour, parameter.label),
                        DragLine(parameter.name, self._on_drag, colour),
                    )
                    for z, (plot, line) in enumerate(zip(self._plots, pair, strict=True)):
                        line.setZValue(10 + z)
                        plot.addItem(line, ignoreBounds=True)
                self._lines[parameter.name] = pair
        for rank, parameter in enumerate(parameters):
            for line in self._lines[parameter.name]:
                line.setValue(parameter.frame)
            label = self._lines[parameter.name][0].label
            label.setFormat(parameter.label)
            label.setPosition(LABEL_HEIGHTS.get(parameter.name, 0.9 - 0.12 * (rank % 2)))
        self.place_labels(x_range)

    def place_labels(self, x_range: tuple[float, float]) -> None:
        """Labels right of their line, or left of it near the plot's right edge (never clipped)."""
        low, high = x_range
        for first, _ in self._lines.values():
            side = 1.0 if first.value() > low + LABEL_FLIP * (high - low) else 0.0
            first.label.anchors = [(side, 0.5), (side, 0.5)]
            first.label.updatePosition()


class EaseLayers:
    """The curves, keys, peak and current-frame lines of the two plots (and the parameter lines)."""

    def __init__(
        self,
        distance_plot: Any,
        speed_plot: Any,
        on_line_drag: LineCallback,
        on_key_drag: PointsCallback,
    ) -> None:
        self.distance_curve = pg.PlotCurveItem(pen=cosmetic_pen(theme.TEXT))
        self.speed_curve = pg.PlotCurveItem(pen=cosmetic_pen(theme.Y_COLOR))
        distance_plot.addItem(self.distance_curve)
        speed_plot.addItem(self.speed_curve)
        self.keys = DragPoints(
            on_key_drag,
            size=9,
            symbol="o",
            pen=pg.mkPen(theme.BACKGROUND),
            brush=pg.mkBrush(theme.TEXT),
        )
        self.keys.setZValue(30)
        distance_plot.addItem(self.keys)
        # The current frame, moved at every played frame: Qt's own lines (no Python paint).
        self.current_lines = [
            FrameCursor(plot.getViewBox(), cosmetic_pen(theme.ACCENT), z=20.0)
            for plot in (distance_plot, speed_plot)
        ]
        self.peak = LeanScatter(
            size=8, symbol="o", pen=pg.mkPen(theme.BACKGROUND), brush=pg.mkBrush(theme.SELECTION)
        )
        speed_plot.addItem(self.peak)
        self.lines = ParameterLines((distance_plot, speed_plot), on_line_drag)

    def show_distance(self, frames: FloatArray, s: FloatArray) -> None:
        """The distance-time curve s(frame) (left alone if it shows just that: no repaint)."""
        if not holds_points(self.distance_curve, frames, s):
            self.distance_curve.setData(frames, s)

    def show_keys(self, frames: FloatArray | None, values: FloatArray | None) -> None:
        """A custom track's keys on the s-curve (None: the timing has none)."""
        if frames is None or values is None:
            frames = values = np.zeros(0)
        if not holds_points(self.keys, frames, values):
            self.keys.setData(frames, values)

    def show_speed(self, frames: FloatArray, speed: FloatArray, peak: tuple[float, float]) -> None:
        """The speed curve and its (first) fastest point (frame, speed); each left alone if it
        shows just that."""
        if not holds_points(self.speed_curve, frames, speed):
            self.speed_curve.setData(frames, speed)
        if len(self.peak.data) == 1:  # one style: the peak only moves
            if not holds_points(self.peak, [peak[0]], [peak[1]]):
                move_scatter_points(self.peak, [peak[0]], [peak[1]])
        else:
            self.peak.setData([peak[0]], [peak[1]])

    def show_current(self, frame: float, visible: bool) -> None:
        """The current frame as a line in both plots."""
        for line in self.current_lines:
            line.setValue(frame)
            line.setVisible(visible)

    def clear(self, x_range: tuple[float, float]) -> None:
        """Draw no timing."""
        for item in (self.distance_curve, self.speed_curve, self.keys, self.peak):
            if not holds_points(item, (), ()):
                item.setData([], [])
        self.lines.show([], x_range)
