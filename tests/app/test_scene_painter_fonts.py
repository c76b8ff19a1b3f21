"""The scene painter's smaller font (names, axis letters) follows the font it is given."""

from __future__ import annotations

from PySide6.QtGui import QFont

from app.views.scene_painter import ScenePainter
from core.render import RenderSettings


def test_the_small_font_follows_a_new_font_and_one_changed_in_place(qtbot):
    painter = ScenePainter(None, RenderSettings())  # type: ignore[arg-type]
    painter.font = QFont("Sans", 20)
    assert painter._small_font().pointSizeF() == 19.0
    assert painter._small_font().pointSizeF() == 19.0  # kept
    painter.font = QFont("Sans", 12)
    assert painter._small_font().pointSizeF() == 11.0
    painter.font.setPointSizeF(15.0)  # the same object, changed
    assert painter._small_font().pointSizeF() == 14.0
    painter.font.setBold(True)
    assert painter._small_font().bold()
    painter.font = QFont("Sans", 7)
    assert painter._small_font().pointSizeF() == 7.0  # never below 7 points
