"""FormLayout: a QFormLayout that lays its rows out at the heights for the width it is given.

Qt's QFormLayout keeps the row heights of one width only (``hfwLayouts``) but answers
``heightForWidth`` from two cached widths: the last one it computed and its size hint's
(``QLayout::totalSizeHint`` asks at that width whenever its widget's size hint is asked). After
a query at the size-hint width the rows are that width's, wrapped texts a line high, while the
other width still counts as cached: ``setGeometry`` at it then lays the rows out with them, and
every wrapped row stays clipped until something invalidates the layout (the inspector's Object
box after a new scene or selection). This one makes Qt compute the rows again for the width it
is laid out at whenever they may be another width's; the rows are otherwise Qt's, pixel for
pixel.
"""

from __future__ import annotations

from PySide6.QtCore import QRect
from PySide6.QtWidgets import QFormLayout, QWidget

__all__ = ["FormLayout"]


class FormLayout(QFormLayout):
    """A QFormLayout whose rows are laid out at the heights for its width (module doc)."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._rows_width: int | None = None  # the content width Qt's rows are for (None: unknown)
        self._emptied = True  # Qt's height-for-width cache is empty: its next rows are fresh

    def _content_width(self, width: int) -> int:
        margins = self.contentsMargins()
        return width - margins.left() - margins.right()

    def invalidate(self) -> None:
        """Qt empties its height-for-width cache."""
        super().invalidate()
        self._emptied = True

    def heightForWidth(self, width: int) -> int:
        """Qt's answer; the rows it leaves are known only for a first query after an
        invalidation or one at the width they are already for."""
        target = self._content_width(width)
        if self._emptied:
            self._rows_width, self._emptied = target, False
        elif target != self._rows_width:
            self._rows_width = None  # rows computed again at target, or a cached answer
        return super().heightForWidth(width)

    def setGeometry(self, rect: QRect) -> None:
        """Lay the rows out at rect's width, with row heights computed for it."""
        moved = rect != self.geometry()
        width = self._content_width(rect.width())
        if moved and not self._emptied and self._rows_width != width and self.hasHeightForWidth():
            size_hint_width = self._content_width(self.sizeHint().width())
            if width == size_hint_width:
                self.invalidate()  # that width's cache entry goes only so (one more layout pass)
            else:
                other = width + 1 if width + 1 != size_hint_width else width + 2
                super().heightForWidth(other + rect.width() - width)  # moves Qt's entry off
        fresh = moved or self._emptied
        super().setGeometry(rect)
        if fresh:
            self._rows_width, self._emptied = width, False
