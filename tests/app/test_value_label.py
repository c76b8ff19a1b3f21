"""ValueLabel: QLabel's room and pixels for word-wrapped text, without a layout pass for a new
text that takes the same room (the inspector's world position at every frame)."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QApplication, QFormLayout, QLabel, QWidget

from app.views.value_label import ValueLabel
from tests.app._gui import LayoutRequests

pytestmark = pytest.mark.qt_log_ignore("This plugin does not support")  # shown windows, offscreen

TEXTS = [
    "(15.639, 6.324, 20.912)\nat frame 37",
    "path: catmull-rom, 8 points",
    "—",
    "no object selected (pick one in the outliner)",
    "",
]


def _qlabel(text: str) -> QLabel:
    label = QLabel(text)
    label.setWordWrap(True)
    label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
    return label


def _form(qtbot, label: QWidget) -> QWidget:
    host = QWidget()
    form = QFormLayout(host)
    form.setRowWrapPolicy(QFormLayout.RowWrapPolicy.WrapLongRows)
    form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
    form.addRow("World", label)
    qtbot.addWidget(host)
    host.resize(160, 120)
    host.show()
    qtbot.waitExposed(host)
    QApplication.processEvents()
    return host


@pytest.mark.parametrize("text", TEXTS)
def test_its_room_is_a_word_wrapped_qlabels(qtbot, text):
    ours, theirs = ValueLabel(text), _qlabel(text)
    qtbot.addWidget(ours)
    qtbot.addWidget(theirs)
    assert ours.sizeHint() == theirs.sizeHint()
    assert ours.minimumSizeHint() == theirs.minimumSizeHint()
    for width in (20, 51, 76, 120, 400):
        assert ours.heightForWidth(width) == theirs.heightForWidth(width), width


def test_it_draws_the_pixels_of_the_selectable_qlabel_it_replaced(qtbot):
    hosts = [_form(qtbot, label) for label in (ValueLabel(TEXTS[0]), _qlabel(TEXTS[0]))]
    assert hosts[0].grab().toImage() == hosts[1].grab().toImage()


def test_a_new_text_of_the_same_shape_is_not_laid_out_again_and_shows(qtbot):
    label = ValueLabel("(15.639, 6.324, 20.912)\nat frame 37")
    host = _form(qtbot, label)
    requests = LayoutRequests()
    host.installEventFilter(requests)
    geometry = label.geometry()
    label.setText("(25.107, 1.998, 30.004)\nat frame 38")
    QApplication.processEvents()
    assert requests.count == 0
    assert label.geometry() == geometry
    assert label.text() == "(25.107, 1.998, 30.004)\nat frame 38"
    theirs = _form(qtbot, _qlabel(label.text()))
    assert host.grab().toImage() == theirs.grab().toImage()


def test_a_text_that_needs_more_room_is_laid_out_again(qtbot):
    label = ValueLabel("(1.5, 2.5, 3.5)")
    host = _form(qtbot, label)
    before = label.height()
    label.setText("(1.5, 2.5, 3.5)\nat frame 12, after a long line that has to wrap twice")
    qtbot.waitUntil(lambda: label.height() > before)
    assert label.height() == label.heightForWidth(label.width())
    host.resize(400, 200)
    QApplication.processEvents()
    assert label.height() == _qlabel(label.text()).heightForWidth(label.width())


def test_copy_puts_the_text_on_the_clipboard(qtbot):
    label = ValueLabel("(1.000, 2.000, 3.000)\nat frame 4")
    qtbot.addWidget(label)
    (copy,) = label.actions()
    assert copy.text() == "Copy"
    assert label.contextMenuPolicy() == Qt.ContextMenuPolicy.ActionsContextMenu
    copy.trigger()
    assert QGuiApplication.clipboard().text() == label.text()


def test_given_less_height_than_it_needs_it_shows_the_first_lines_as_the_qlabel(qtbot):
    """A wrapped text in a box a line high (Qt's form layout can leave one so) shows its first
    line, as the selectable QLabel it replaced does, not the middle of its lines."""
    text = "path: catmull-rom, 8 points"
    ours, theirs = ValueLabel(text), _qlabel(text)
    for label in (ours, theirs):
        qtbot.addWidget(label)
        label.resize(76, 14)
    assert ours.heightForWidth(76) > 14
    assert ours.grab().toImage() == theirs.grab().toImage()


def test_a_label_short_of_room_asks_for_a_layout_at_each_new_text_until_it_has_it(qtbot):
    """Same-shape texts ask for no layout, unless the label has less height than it needs:
    then each new text asks again (as a QLabel's always do), so a clipped row gets repaired."""
    host = QWidget()
    qtbot.addWidget(host)
    label = ValueLabel("(15.639, 6.324, 20.912)\nat frame 37", host)
    host.resize(200, 120)
    host.show()
    qtbot.waitExposed(host)
    requests = LayoutRequests()
    host.installEventFilter(requests)
    label.resize(76, label.heightForWidth(76))
    label.setText("(25.107, 1.998, 30.004)\nat frame 38")
    QApplication.processEvents()
    assert requests.count == 0
    label.resize(76, 14)
    label.setText("(35.107, 2.998, 40.004)\nat frame 39")
    QApplication.processEvents()
    assert requests.count == 1
