"""The shared plot-view pieces: SteadyLabel keeps a live value from laying the window out again."""

from __future__ import annotations

import pytest
from PySide6.QtWidgets import QApplication, QHBoxLayout, QLabel, QWidget

from app.views.plot_items import SteadyLabel
from tests.app._gui import LayoutRequests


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
