"""LeanScatter (app.views.plot_items) draws the pixels pyqtgraph's scatter draws: points inside,
across the view's edges and far outside it, several symbols and sizes, panned and flipped
views, hidden and non-finite points."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from PySide6.QtWidgets import QApplication

from app import theme
from app.views.plot_items import LeanScatter


def _plot(qtbot, invert: bool) -> pg.PlotWidget:
    plot = pg.PlotWidget(background=theme.BACKGROUND)
    plot.resize(300, 220)
    plot.setXRange(-1.0, 5.0, padding=0.0)
    plot.setYRange(-1.0, 5.0, padding=0.0)
    plot.getViewBox().invertY(invert)
    qtbot.addWidget(plot)
    plot.show()
    qtbot.waitExposed(plot)
    return plot


def _pixels(plot: pg.PlotWidget) -> np.ndarray:
    for _ in range(3):
        QApplication.processEvents()
    image = plot.grab().toImage()
    bits = np.frombuffer(image.constBits(), np.uint8)
    return bits.reshape(image.height(), image.bytesPerLine()).copy()


def _style(count: int, rng: np.random.Generator) -> dict:
    symbols = ["o", "d", "s", "t", "+", "x"]
    colours = ["#ff0000", "#00ff00", "#4c9aff", theme.SELECTION]
    return {
        "symbol": [symbols[i] for i in rng.integers(0, len(symbols), count)],
        "size": [float(s) for s in rng.choice([5.0, 8.0, 9.0, 10.0, 15.5], count)],
        "brush": [pg.mkBrush(colours[i]) for i in rng.integers(0, len(colours), count)],
        "pen": [pg.mkPen(theme.BACKGROUND, width=w) for w in rng.choice([1.0, 2.5], count)],
    }


@pytest.mark.parametrize("seed", range(4))
def test_the_lean_scatter_draws_what_pyqtgraphs_scatter_draws(qtbot, seed):
    rng = np.random.default_rng(seed)
    count = 60
    xy = rng.uniform(-1.6, 5.6, (count, 2))  # some past the edges, some just across them
    xy[:4] = [[-1.02, 2.0], [5.03, 1.0], [2.0, -1.04], [3.0, 5.01]]
    xy[4] = [40.0, -70.0]  # far out
    style = _style(count, rng)
    images = {}
    for kind in (pg.ScatterPlotItem, LeanScatter):
        plot = _plot(qtbot, invert=seed % 2 == 1)
        item = kind(pxMode=True)
        item.setData(pos=xy, **style)
        plot.addItem(item)
        shown = [_pixels(plot)]
        plot.getViewBox().translateBy(x=0.37, y=-0.21)  # panned: other roundings
        shown.append(_pixels(plot))
        plot.setXRange(1.0, 1.5, padding=0.0)  # zoomed in: most points outside
        shown.append(_pixels(plot))
        item.setPointsVisible(np.arange(count) % 3 != 0)
        shown.append(_pixels(plot))
        images[kind] = shown
    for reference, lean in zip(images[pg.ScatterPlotItem], images[LeanScatter], strict=True):
        np.testing.assert_array_equal(lean, reference)
    assert any(not np.array_equal(a, images[LeanScatter][0]) for a in images[LeanScatter][1:])


def test_non_finite_points_draw_nothing_and_an_empty_scatter_draws_nothing(qtbot):
    images = {}
    xy = np.array([[1.0, 1.0], [np.nan, 2.0], [3.0, np.inf], [2.0, 3.0]])
    for kind in (pg.ScatterPlotItem, LeanScatter):
        plot = _plot(qtbot, invert=False)
        item = kind(pxMode=True, size=10, symbol="o", brush=pg.mkBrush("#ff0000"))
        plot.addItem(item)
        empty = _pixels(plot)
        item.setData(pos=xy)
        images[kind] = (empty, _pixels(plot))
    np.testing.assert_array_equal(images[LeanScatter][0], images[pg.ScatterPlotItem][0])
    np.testing.assert_array_equal(images[LeanScatter][1], images[pg.ScatterPlotItem][1])
    assert not np.array_equal(images[LeanScatter][0], images[LeanScatter][1])
