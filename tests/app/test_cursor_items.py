"""Qt's own items that follow the current frame (app.views.cursor_items): they draw what the
pyqtgraph items they stand for draw, and follow the view (clicks through the path view's marker:
test_path_view)."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtWidgets import QApplication

from app import theme
from app.views.cursor_items import FrameCursor, PositionDot
from app.views.plot_items import cosmetic_pen


def _plot(qtbot) -> pg.PlotWidget:
    plot = pg.PlotWidget()
    plot.setBackground(theme.BACKGROUND)
    plot.resize(320, 240)
    plot.setXRange(0.0, 10.0, padding=0.0)
    plot.setYRange(0.0, 10.0, padding=0.0)
    qtbot.addWidget(plot)
    plot.show()
    qtbot.waitExposed(plot)
    qtbot.wait(50)  # the axes' layout settles
    return plot


def _image(plot: pg.PlotWidget):
    for _ in range(3):
        QApplication.processEvents()
    return plot.grab().toImage()


def test_the_frame_cursor_draws_what_an_infinite_line_draws_and_spans_a_new_range(qtbot):
    plot = _plot(qtbot)
    pen = cosmetic_pen(theme.ACCENT)

    def infinite_line(frame: float):
        line = pg.InfiniteLine(angle=90, movable=False, pen=pen)
        plot.addItem(line, ignoreBounds=True)
        line.setValue(frame)
        image = _image(plot)
        plot.removeItem(line)
        return image

    reference = infinite_line(3.0)
    cursor = FrameCursor(plot.getViewBox(), pen)
    cursor.setValue(3.0)
    assert cursor.value() == 3.0
    assert _image(plot) == reference
    plot.setYRange(-500.0, 800.0, padding=0.0)  # far past the line's first span
    cursor.setValue(7.5)
    shown = _image(plot)
    cursor.setVisible(False)
    assert infinite_line(7.5) == shown
    assert _image(plot) != shown  # (the line was there to see)


def test_the_position_dot_draws_what_a_scatter_spot_draws_and_hides(qtbot):
    plot = _plot(qtbot)
    pen = pg.mkPen(theme.SELECTION, width=2.5)
    for at in ([2.0, 3.0], [7.31, 6.07]):  # a fractional pixel too
        spot = pg.ScatterPlotItem(size=15, symbol="o", pen=pen, brush=None)
        plot.addItem(spot)
        spot.setData(pos=np.array([at]))
        reference = _image(plot)
        plot.removeItem(spot)
        dot = PositionDot(plot.getViewBox(), "o", 15, pen, z=10.0)
        dot.show_at(np.array([at]))
        assert _image(plot) == reference, at
        x, y = dot.getData()
        assert (x.tolist(), y.tolist()) == ([at[0]], [at[1]])
        dot.show_at(None)
        assert dot.getData()[0].size == 0
        plot.removeItem(dot)
    empty = _image(plot)
    dot = PositionDot(plot.getViewBox(), "o", 15, pen, z=10.0)
    dot.show_at(np.zeros((0, 2)))
    assert _image(plot) == empty
