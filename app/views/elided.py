"""ElidedLabel: a one-line label that never widens its dock: a text too long is cut with "…"
and shown whole in the tooltip.

A QLabel asks for the width of its whole text, so one long object name in a view's title or the
inspector would widen the dock for good and squeeze its neighbours. This label asks for
``min_width`` pixels at least (``set_min_width``), shows what fits, and tells the rest on hover.
"""

from __future__ import annotations

import re
from html import unescape

from PySide6.QtCore import QEvent, QPoint, QRect, QSize, Qt
from PySide6.QtGui import QFont, QFontMetrics, QPainter, QPaintEvent, QTextDocument
from PySide6.QtWidgets import QLabel, QToolTip, QWidget

from app import theme

__all__ = ["NAME_WIDTH_LIMIT", "ElidedLabel", "message_label", "plain_text"]

NAME_WIDTH_LIMIT = 120
"""The most pixels a view's title keeps for an object's name before eliding it."""

_TAG = re.compile(r"<[^>]*>")


def plain_text(text: str) -> str:
    """The text a label shows, without its HTML tags and entities."""
    return unescape(_TAG.sub("", text)) if "<" in text or "&" in text else text


class ElidedLabel(QLabel):
    """A one-line label whose minimum width is ``min_width`` (not its text's), elided to fit."""

    def __init__(self, text: str = "", parent: QWidget | None = None) -> None:
        super().__init__(text, parent)
        self.setMinimumWidth(1)
        self.setWordWrap(False)
        self._measured: tuple[tuple[str, str, int], int] | None = None

    def set_min_width(self, pixels: int) -> None:
        """The width the label asks for at least (its text may need more: then it elides)."""
        pixels = max(1, int(pixels))
        if pixels != self.minimumWidth():  # a layout request costs a drag step a window layout
            self.setMinimumWidth(pixels)

    def minimumSizeHint(self) -> QSize:
        """As tall as a line, as wide as ``min_width``: the text never sets the dock's width."""
        margins = self.contentsMargins()
        height = self.fontMetrics().height() + margins.top() + margins.bottom()
        return QSize(self.minimumWidth(), height + 2 * max(self.margin(), 0))

    def sizeHint(self) -> QSize:
        """The whole text's width, one line high (the same height whatever the text)."""
        return QSize(max(self._text_width(), self.minimumWidth()), self.minimumSizeHint().height())

    def _text_width(self) -> int:
        """The whole text's width in pixels, measured again only when the text, the font or
        the text format changed (a paint, a hover and a layout each ask)."""
        text, font, text_format = self.text(), self.font(), self.textFormat()
        key = (text, font.key(), int(text_format.value))
        if self._measured is not None and self._measured[0] == key:
            return self._measured[1]
        if text_format == Qt.TextFormat.PlainText or "<" not in text:
            width = QFontMetrics(font).horizontalAdvance(text)
        else:
            document = QTextDocument()
            document.setDocumentMargin(0.0)
            document.setDefaultFont(font)
            document.setHtml(text)
            width = int(document.idealWidth() + 0.999)
        self._measured = (key, width)
        return width

    def is_elided(self) -> bool:
        """Whether the text is cut short at the label's width now."""
        room = self.contentsRect().width() - 2 * max(self.margin(), 0)
        return self._text_width() > room

    def shown_text(self) -> str:
        """The plain text as drawn: whole, or cut with "…" to the label's width."""
        font = QFont(self.font())
        if self.text().lstrip().startswith("<b>"):
            font.setBold(True)
        room = self.contentsRect().width() - 2 * max(self.margin(), 0)
        text = plain_text(self.text())
        if not self.is_elided():
            return text
        return QFontMetrics(font).elidedText(text, Qt.TextElideMode.ElideRight, max(room, 0))

    def paintEvent(self, event: QPaintEvent) -> None:
        """Draw as a QLabel when the text fits; else the plain text elided (bold if it starts
        bold, as a view's title names its object)."""
        if not self.is_elided():
            super().paintEvent(event)
            return
        painter = QPainter(self)
        font = QFont(self.font())
        if self.text().lstrip().startswith("<b>"):
            font.setBold(True)
        painter.setFont(font)
        painter.setPen(self.palette().color(self.foregroundRole()))
        rect: QRect = self.contentsRect()
        painter.drawText(
            rect, int(self.alignment() | Qt.AlignmentFlag.AlignVCenter), self.shown_text()
        )
        painter.end()

    def hover_text(self) -> str:
        """The tooltip shown on hover: the whole text when elided (then the label's own tip)."""
        if not self.is_elided():
            return self.toolTip()
        tip = plain_text(self.text())
        return f"{tip}\n{self.toolTip()}" if self.toolTip() else tip

    def event(self, event: QEvent) -> bool:
        """On hover, an elided label shows its whole text (``hover_text``)."""
        if event.type() == QEvent.Type.ToolTip and self.is_elided():
            QToolTip.showText(self.mapToGlobal(QPoint(0, self.height())), self.hover_text(), self)
            return True
        return super().event(event)


def message_label(hidden: bool = True) -> QLabel:
    """The wrapped, red line a panel says why an edit was refused in (hidden until it says,
    unless ``hidden`` is False: then as a new widget is, shown with its parent)."""
    label = QLabel()
    label.setWordWrap(True)
    label.setStyleSheet(f"color: {theme.X_COLOR};")
    if hidden:
        label.hide()
    return label
