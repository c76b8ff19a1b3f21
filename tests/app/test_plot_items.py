"""The shared plot-view pieces: SteadyLabel keeps a live value from laying the window out again."""

from __future__ import annotations

from pathlib import Path

import pyqtgraph as pg
import pytest
from PySide6.QtWidgets import QApplication, QGraphicsScene, QHBoxLayout, QLabel, QWidget

from app.document import Document
from app.views.ease_view import EaseView
from app.views.path_view import PathView
from app.views.plot_items import SteadyLabel
from app.views.shape_view import ShapeView
from core.scene import Scene
from tests.app._gui import LayoutRequests

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"


def _header(qtbot, label: QLabel) -> tuple[QWidget, QWidget]:
    """A view's header row (a title, a stretch, the label) inside a window of fixed geometry (as
    in a dock: the window's own size hints stay put)."""
    window = QWidget()
    window.resize(520, 60)
    header = QWidget(window)
    header.setGeometry(0, 0, 520, 40)
    layout = QHBoxLayout(header)
    layout.addWidget(QLabel("glider"))
    layout.addStretch(1)
    layout.addWidget(label)
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    label.setText("Length <b>139.21</b>")
    QApplication.processEvents()
    return window, header


@pytest.mark.parametrize(("kind", "steady"), [(SteadyLabel, True), (QLabel, False)])
def test_a_new_value_of_the_same_length_asks_for_no_new_layout(qtbot, kind, steady):
    label = kind()
    _window, header = _header(qtbot, label)
    requests = LayoutRequests()
    header.installEventFilter(requests)
    for value in ("139.24", "141.07", "138.90"):
        label.setText(f"Length <b>{value}</b>")
        QApplication.processEvents()
    header.removeEventFilter(requests)
    assert label.text() == "Length <b>138.90</b>"
    assert (requests.count == 0) is steady  # a plain QLabel does ask: the oracle of the test


def test_a_steady_label_grows_for_a_longer_text_and_gives_room_back_for_a_much_shorter_one(qtbot):
    label = SteadyLabel()
    _window, _ = _header(qtbot, label)
    short = label.width()
    label.setText("<span>path: two points coincide</span> · Length <b>139.21</b>")
    QApplication.processEvents()
    assert label.width() >= label.sizeHint().width() > short
    label.setText("Length <b>139.21</b>")
    QApplication.processEvents()
    assert label.width() == short


def _points_plot(qtbot, xy, brushes):
    import pyqtgraph as pg

    from app.views.plot_items import DragPoints

    plot = pg.PlotWidget()
    plot.resize(240, 180)
    for side in ("left", "bottom"):
        plot.hideAxis(side)  # nothing but the points: the two plots' layouts match
    plot.setXRange(-1.0, 5.0, padding=0.0)
    plot.setYRange(-1.0, 5.0, padding=0.0)
    points = DragPoints(lambda index, step: None, pxMode=True)
    points.setData(pos=xy, size=[10, 14, 10], symbol=["o", "d", "o"], brush=brushes)
    plot.addItem(points)
    qtbot.addWidget(plot)
    plot.show()
    qtbot.waitExposed(plot)
    return plot, points


def test_moved_points_keep_their_styles_and_draw_as_points_set_there(qtbot):
    import numpy as np
    import pyqtgraph as pg
    from PySide6.QtCore import QPointF

    brushes = [pg.mkBrush("#ff0000"), pg.mkBrush("#00ff00"), pg.mkBrush("#0000ff")]
    start = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.5]])
    moved = np.array([[0.5, 3.0], [3.5, 1.5], [2.0, 4.0]])
    plot, points = _points_plot(qtbot, start, brushes)
    QApplication.processEvents()
    points.move_points(moved[:, 0], moved[:, 1])
    QApplication.processEvents()
    x, y = points.getData()
    np.testing.assert_array_equal(np.column_stack([x, y]), moved)
    assert [p.brush().color().name() for p in points.points()] == ["#ff0000", "#00ff00", "#0000ff"]
    assert points.index_at(QPointF(3.5, 1.5)) == 1 and points.index_at(QPointF(1.0, 1.0)) is None
    assert points.dataBounds(0) == (0.5, 3.5)
    fresh, _ = _points_plot(qtbot, moved, brushes)
    QApplication.processEvents()
    assert plot.grab().toImage() == fresh.grab().toImage()
    with pytest.raises(ValueError, match="expected 3 points"):
        points.move_points(moved[:2, 0], moved[:2, 1])


_TEXTS = (
    "Length <b>12.34</b>",
    "Length <b>139.21</b>",
    "<span style='color:#e5484d'>path: two points coincide</span> · Length <b>1.00</b>",
    "max speed <b>0.123</b> /frame at <b>frame 34</b>",
    "<span style='color:#e5484d'>runs backwards at frames 3–9</span> · max speed <b>1.2e+03</b>",
    "<span style='color:#9a9fa8'>the path has no length</span>",
    "plain &amp; <i>italic</i>",
)


def _pixels(widget: QWidget):
    import numpy as np
    from PySide6.QtGui import QImage

    image = widget.grab().toImage().convertToFormat(QImage.Format.Format_ARGB32)
    bits = np.frombuffer(image.constBits(), np.uint8)
    return bits.reshape(image.height(), image.bytesPerLine()).copy()


@pytest.mark.parametrize("right", [True, False])
@pytest.mark.parametrize("room", [0, 9])
def test_a_steady_label_draws_its_text_as_a_qlabel_of_its_size_does(qtbot, right, room):
    import numpy as np
    from PySide6.QtCore import Qt
    from PySide6.QtGui import QFont, QPalette

    align = (
        Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
        if right
        else Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop
    )
    window = QWidget()
    window.resize(720, 120)
    labels = (SteadyLabel(window), QLabel(window))
    for place, label in enumerate(labels):
        label.setTextFormat(Qt.TextFormat.RichText)
        label.setAlignment(align)
        label.setAutoFillBackground(True)
        label.move(10, 10 + 50 * place)
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    steady, reference = labels
    for index, text in enumerate(_TEXTS):
        if index == 4:  # another font and text colour: the document follows both
            font = QFont(steady.font())
            font.setPointSizeF(font.pointSizeF() + 3.0)
            palette = QPalette(steady.palette())
            palette.setColor(QPalette.ColorRole.WindowText, "#36c36c")
            for label in labels:
                label.setFont(font)
                label.setPalette(palette)
        steady.setText(text)
        steady.setFixedSize(steady.width() + room, steady.height() + room // 3)
        reference.setText(text)
        reference.setFixedSize(steady.size())
        QApplication.processEvents()
        drawn = _pixels(steady)
        np.testing.assert_array_equal(drawn, _pixels(reference), err_msg=text)
        assert drawn.std() > 0  # (the text was there to see)


def test_legible_spacing_grows_the_major_step_in_1_2_5_steps_until_the_labels_fit():
    from app.views.plot_items import legible_spacing

    levels = [(0.2, 0.0), (0.1, 0.0)]
    # Speed 0…0.65 on a short axis: 0.2 would put ~4.7 labels where 1.7 fit; 0.5 puts 2.4, and
    # 1.0 would have no tick inside the axis (its label would not show): 0.5, over a 0.2 grid.
    assert legible_spacing(levels, -0.03, 0.71, 1.7, 0.09) == [(0.5, 0.0), (0.2, 0.0)]
    # s 0…1: 1.0 ticks only at the ends, where labels do not show; 0.5 stays inside.
    assert legible_spacing(levels, -0.02, 1.02, 1.5, 0.12) == [(0.5, 0.0), (0.2, 0.0)]
    assert legible_spacing([(1.0, 0.0)], 0.0, 100.0, 3.0, 2.0) == [(50.0, 0.0), (1.0, 0.0)]
    assert legible_spacing([(10.0, 0.0), (5.0, 0.0)], -12.0, 23.0, 2.8, 4.0) == [
        (20.0, 0.0),
        (10.0, 0.0),
    ]
    assert legible_spacing([(10.0, 3.0)], -12.0, 23.0, 2.8, 4.0) == [(20.0, 3.0), (10.0, 3.0)]
    assert legible_spacing(levels, -0.03, 0.71, 10.0, 0.01) == levels  # room: pyqtgraph's own
    assert legible_spacing(levels, 0.0, 0.0, 1.0, 0.0) == levels
    assert legible_spacing(levels, 0.0, float("inf"), 1.0, 0.0) == levels
    assert legible_spacing([], 0.0, 1.0, 1.0, 0.0) == []


@pytest.mark.parametrize("kind", ["path", "ease", "shape"])
def test_the_plots_a_drag_redraws_keep_no_index_and_still_find_their_items(qtbot, kind):
    """The path view's, the ease profile's and the shape view's scenes keep no BSP index (their
    items change at every drag step, each filed again at the next paint): items are still found
    under a point and drawn where they are."""
    document = Document(Scene.load(EXAMPLES / "showcase.json"))
    view = {"path": PathView, "ease": EaseView, "shape": ShapeView}[kind](document)
    qtbot.addWidget(view)
    view.resize(640, 400)
    view.show()
    qtbot.waitExposed(view)
    document.set_selected_object("glider")
    QApplication.processEvents()
    for plot in view.findChildren(pg.GraphicsView):
        scene = plot.scene()
        assert scene.itemIndexMethod() == QGraphicsScene.ItemIndexMethod.NoIndex
        for box in [i for i in scene.items() if isinstance(i, pg.ViewBox) and i.isVisible()]:
            centre = box.sceneBoundingRect().center()
            assert box in scene.items(centre)  # a look-up without the index finds it
