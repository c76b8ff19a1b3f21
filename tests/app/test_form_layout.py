"""FormLayout: Qt's form layout, its rows laid out at the heights for the width it is given."""

from __future__ import annotations

import pytest
from PySide6.QtWidgets import QApplication, QFormLayout, QLabel, QVBoxLayout, QWidget

from app.views.form_layout import FormLayout

pytestmark = pytest.mark.qt_log_ignore("This plugin does not support")  # shown windows, offscreen

TEXT = "path: catmull-rom, 9 points, eased by a sine with a cruise"


def _settle() -> None:
    for _ in range(10):
        QApplication.processEvents()


def _column(qtbot, width: int) -> tuple[QWidget, QWidget, QLabel]:
    """A form (a wrapped value among one-line rows) in a column of the given width."""
    outer = QWidget()
    column = QVBoxLayout(outer)
    box = QWidget()
    form = FormLayout(box)
    form.setRowWrapPolicy(QFormLayout.RowWrapPolicy.WrapLongRows)
    form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
    label = QLabel("—")
    label.setWordWrap(True)
    form.addRow("Name", QLabel("glider"))
    form.addRow("Position", label)
    form.addRow("Parent", QLabel("—"))
    column.addWidget(box)
    column.addStretch(1)
    qtbot.addWidget(outer)
    outer.resize(width, 300)
    outer.show()
    qtbot.waitExposed(outer)
    _settle()
    return outer, box, label


def _fits(label: QLabel) -> bool:
    return label.height() >= label.heightForWidth(label.width())


def test_a_row_whose_text_now_wraps_gets_the_height_it_needs(qtbot):
    """The column asks the form its height at its size hint's width (QLayout::totalSizeHint)
    and then at its own, and lays it out taller: the wrapped row gets its lines (Qt's form lays
    it out with the row heights of the size hint's width, a line or two)."""
    _, box, label = _column(qtbot, 171)
    label.setText(TEXT)
    _settle()
    assert label.heightForWidth(label.width()) > 3 * label.fontMetrics().height()  # it wraps
    assert _fits(label)
    geometry = label.geometry()
    box.layout().invalidate()  # what the form lays out from scratch is the same
    _settle()
    assert label.geometry() == geometry


def test_laid_out_at_its_size_hint_width_and_back_its_rows_fit_at_each(qtbot):
    outer, box, label = _column(qtbot, 171)
    label.setText(TEXT)
    _settle()
    margins = outer.layout().contentsMargins()
    wide = box.sizeHint().width() + margins.left() + margins.right()
    for width in (wide, 171, wide, 200, wide + 1):
        outer.resize(width, 300)
        _settle()
        assert _fits(label), width
        assert label.height() == label.heightForWidth(label.width()), width
