"""ValueLabel: a word-wrapped, read-only text that changes often (a world position at every frame
of playback, a path length at every drag step) without laying its column out again each time.

A QLabel asks its parent's layout to update on every new text, even when the new text takes the
same room: in the inspector that re-lays out the whole column, ~1.4 ms a frame of playback. This
label paints its text itself and asks for a new layout only when the new text may take other room:
its size hints are those of the selectable QLabel it replaces, measured by one never shown.
Right click → Copy puts the text on the clipboard (it is not selectable by mouse). (A one-line
value over a plot, which may keep a fixed size, is ``app.views.plot_items.SteadyLabel``; this one
wraps and narrows with its column.)
"""

from __future__ import annotations

from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import (
    QAction,
    QFontMetricsF,
    QGuiApplication,
    QPainter,
    QPaintEvent,
    QPalette,
)
from PySide6.QtWidgets import QLabel, QSizePolicy, QWidget

__all__ = ["ValueLabel"]

_FLAGS = Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter | Qt.TextFlag.TextWordWrap
_OVERFLOWING = Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop | Qt.TextFlag.TextWordWrap
_DIGITS = str.maketrans("123456789", "000000000")


def _shape(text: str) -> str:
    """The text with every digit made 0: two texts of one shape wrap alike in tabular digits."""
    return text.translate(_DIGITS)


class ValueLabel(QWidget):
    """Plain text, wrapped at word boundaries to the label's width (module doc)."""

    def __init__(self, text: str = "", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._text = text
        # Measures the room (a hidden child, in the label's font): the hints of the selectable,
        # word-wrapped QLabel this replaces, whose text layout differs from QFontMetrics'.
        self._measure = QLabel(text, self)
        self._measure.hide()
        self._measure.setWordWrap(True)
        self._measure.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self._digits_key: str | None = None
        self._digits_tabular = False
        policy = QSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Preferred)
        policy.setHeightForWidth(True)
        self.setSizePolicy(policy)
        copy = QAction("Copy", self)
        copy.triggered.connect(lambda: QGuiApplication.clipboard().setText(self._text))
        self.addAction(copy)
        self.setContextMenuPolicy(Qt.ContextMenuPolicy.ActionsContextMenu)

    def text(self) -> str:
        return self._text

    def setText(self, text: str) -> None:
        """Show text; the layout is asked again unless the new text takes the same room at
        every width (the same text but for its digits, in a font whose digits are all as wide)
        and the label already has the room it needs."""
        if text == self._text:
            return
        same_room = self._tabular_digits() and _shape(text) == _shape(self._text)
        self._text = text
        self._measure.setText(text)
        # A label given less height than it needs (Qt's form layout can leave one so after
        # a new scene) asks again at each text until it has it, as a QLabel always does.
        if not same_room or self.height() < self.heightForWidth(self.width()):
            self.updateGeometry()
        self.update()

    def _tabular_digits(self) -> bool:
        """Whether every digit of the font advances as far (digits can change in place)."""
        key = self.font().key()
        if self._digits_key != key:
            metrics = QFontMetricsF(self.font())
            widths = {metrics.horizontalAdvance(d) for d in "0123456789"}
            self._digits_key, self._digits_tabular = key, len(widths) == 1
        return self._digits_tabular

    def sizeHint(self) -> QSize:
        return self._measure.sizeHint()

    def minimumSizeHint(self) -> QSize:
        return self._measure.minimumSizeHint()

    def hasHeightForWidth(self) -> bool:
        return True

    def heightForWidth(self, width: int) -> int:
        return self._measure.heightForWidth(width)

    def paintEvent(self, event: QPaintEvent) -> None:
        room = self.contentsRect()
        # Given less height than it needs, the text shows from its first line, as QLabel's.
        fits = self.heightForWidth(room.width()) <= room.height()
        painter = QPainter(self)
        self.style().drawItemText(
            painter,
            room,
            int((_FLAGS if fits else _OVERFLOWING).value),
            self.palette(),
            self.isEnabled(),
            self._text,
            QPalette.ColorRole.WindowText,
        )
