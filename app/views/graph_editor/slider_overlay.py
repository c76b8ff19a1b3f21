"""The Qt side of a slider tool: the overlay that shows its factor over the plot, and the
controller that turns the mouse and keys into a ``sliders.SliderSession``.

While a slider runs the controller filters the plot's events (it is installed after the keymap,
so it sees them first): moving the mouse left/right sets the factor (Shift held: past the
tool's range), a left click or Enter commits, Esc or a right click cancels, digits 1–9 set
10 %–90 %; every other key and button is swallowed, and so are the window's shortcuts (the
interaction is modal, as Blender's). Focus leaving the plot (a click in another view) commits,
as a click in the plot does; an undo from elsewhere ends it with the edit cancelled.

The overlay is drawn over the plot, transparent to the mouse: the tool's name, a bar over its
range with the factor's marker, the factor as text and the keys' reminder.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import cast

from PySide6.QtCore import QEvent, QObject, QRectF, Qt, Signal
from PySide6.QtGui import (
    QColor,
    QCursor,
    QFocusEvent,
    QFont,
    QFontMetrics,
    QKeyEvent,
    QMouseEvent,
    QPainter,
    QPaintEvent,
    QPen,
)
from PySide6.QtWidgets import QAbstractScrollArea, QWidget

from app.document import Document
from app.theme import ACCENT, GRID, PANEL, SELECTION, TEXT, TEXT_DIM
from app.views.graph_editor.sliders import SliderSession, SliderTool

__all__ = ["SliderController", "SliderOverlay"]

TrackKey = tuple[str, str]
HINT = "drag ←→ · click/Enter apply · Esc/right-click cancel · Shift overshoot · 1–9: 10–90 %"
SHORT_HINT = "←→ · click/Enter ✓ · Esc ✗ · Shift overshoot · 1–9"
_DIGITS = {getattr(Qt.Key, f"Key_{n}"): n for n in range(1, 10)}
_SIZE = (440, 62)  # the overlay's size, pixels
_MARGIN = 14  # from the bottom of the plot


class SliderOverlay(QWidget):
    """The slider's picture over the plot (module doc); ``show_factor`` updates it."""

    def __init__(self, parent: QWidget) -> None:
        super().__init__(parent)
        self.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents, True)
        self.setObjectName("slider_overlay")
        self.resize(*_SIZE)
        self.hide()
        self._tool: SliderTool | None = None
        self._factor = 0.0

    @property
    def text(self) -> str:
        """The factor as shown ("62 %"), or "" when hidden."""
        if self._tool is None or not self.isVisible():
            return ""
        return self._tool.text(self._factor)

    def show_factor(self, tool: SliderTool, factor: float) -> None:
        """Show this tool at this factor, centred at the bottom of the parent."""
        self._tool, self._factor = tool, float(factor)
        parent = self.parentWidget()
        if parent is not None:
            width = min(_SIZE[0], max(parent.width() - 20, 120))
            self.resize(width, _SIZE[1])
            self.move((parent.width() - width) // 2, parent.height() - _SIZE[1] - _MARGIN)
        self.show()
        self.raise_()
        self.update()

    def paintEvent(self, event: QPaintEvent) -> None:
        tool = self._tool
        if tool is None:
            return
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        panel = QColor(PANEL)
        panel.setAlpha(235)
        painter.setPen(QPen(QColor(GRID), 1.0))
        painter.setBrush(panel)
        box = QRectF(0.5, 0.5, self.width() - 1.0, self.height() - 1.0)
        painter.drawRoundedRect(box, 6.0, 6.0)
        bold = QFont(self.font())
        bold.setBold(True)
        painter.setFont(bold)
        painter.setPen(QColor(TEXT))
        top = QRectF(10.0, 4.0, self.width() - 20.0, 18.0)
        middle = Qt.AlignmentFlag.AlignVCenter
        painter.drawText(top, Qt.AlignmentFlag.AlignLeft | middle, tool.label)
        outside = not tool.low <= self._factor <= tool.high
        painter.setPen(QColor(SELECTION if outside else ACCENT))
        painter.drawText(top, Qt.AlignmentFlag.AlignRight | middle, tool.text(self._factor))
        # The bar over the tool's range, the start marked, the factor as a filled part.
        left, right, y = 12.0, self.width() - 12.0, 30.0
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(QColor(GRID))
        painter.drawRoundedRect(QRectF(left, y - 2.0, right - left, 4.0), 2.0, 2.0)

        def at(value: float) -> float:
            share = (tool.clamped(value) - tool.low) / (tool.high - tool.low)
            return left + share * (right - left)

        start, here = at(tool.start), at(self._factor)
        painter.setBrush(QColor(SELECTION if outside else ACCENT))
        painter.drawRect(QRectF(min(start, here), y - 2.0, abs(here - start), 4.0))
        painter.setPen(QPen(QColor(TEXT_DIM), 1.0))
        painter.drawLine(int(start), int(y - 6.0), int(start), int(y + 6.0))
        painter.setPen(QPen(QColor(TEXT), 1.0))
        painter.setBrush(QColor(SELECTION if outside else ACCENT))
        painter.drawEllipse(QRectF(here - 5.0, y - 5.0, 10.0, 10.0))
        small = QFont(self.font())
        small.setPointSizeF(max(6.0, small.pointSizeF() - 1.5))
        painter.setFont(small)
        painter.setPen(QColor(TEXT_DIM))
        bottom = QRectF(10.0, 40.0, self.width() - 20.0, 18.0)
        metrics = QFontMetrics(small)
        room = int(bottom.width())
        hint = next((h for h in (HINT, SHORT_HINT) if metrics.horizontalAdvance(h) <= room), None)
        if hint is None:
            hint = metrics.elidedText(SHORT_HINT, Qt.TextElideMode.ElideRight, room)
        painter.drawText(bottom, Qt.AlignmentFlag.AlignCenter, hint)
        painter.end()


class SliderController(QObject):
    """Runs one slider at a time over a plot (module doc)."""

    finished = Signal()
    """The slider ended (committed, cancelled, or its edit ended by the document)."""

    def __init__(self, plot: QAbstractScrollArea, document: Document) -> None:
        super().__init__(plot)
        self._plot = plot
        self._document = document
        self._session: SliderSession | None = None
        self._swallow: set[Qt.MouseButton] = set()  # buttons whose release still comes
        self.overlay = SliderOverlay(plot)
        # Installed for good, after the keymap's filters, so it sees the keys first.
        for widget in (plot, plot.viewport()):
            widget.installEventFilter(self)

    @property
    def session(self) -> SliderSession | None:
        """The slider running, or None."""
        return self._session

    @property
    def active(self) -> bool:
        """Whether a slider is running."""
        return self._session is not None

    def start(self, tool: SliderTool, rows: Mapping[TrackKey, Iterable[int]]) -> bool:
        """Start the tool on these keys from the pointer's place; False if there are none."""
        self.cancel()
        chosen = {key: list(keys) for key, keys in rows.items() if keys}
        if not chosen:
            return False
        viewport = self._plot.viewport()
        pointer = viewport.mapFromGlobal(QCursor.pos()).x()
        self._session = SliderSession(self._document, tool, chosen, pointer)
        self._plot.setFocus(Qt.FocusReason.OtherFocusReason)
        self._show()
        return True

    def commit(self) -> bool:
        """Apply the slider as one undo step; False if none was running or nothing changed."""
        session = self._session
        if session is None:
            return False
        self._end()
        return session.commit()

    def cancel(self) -> bool:
        """Abandon the slider: the keys come back as they were; False if none was running."""
        session = self._session
        if session is None:
            return False
        self._end()
        return session.cancel()

    def check(self) -> None:
        """End the slider if the document ended its edit (an undo, another scene)."""
        if self._session is not None and not self._session.active:
            self._end()

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """The slider's mouse and keys while it runs; every other input is swallowed."""
        kind = event.type()
        if kind in (QEvent.Type.MouseButtonRelease, QEvent.Type.MouseButtonDblClick):
            button = cast(QMouseEvent, event).button()
            if button in self._swallow:
                if kind == QEvent.Type.MouseButtonRelease:
                    self._swallow.discard(button)
                return True
        session = self._session
        if session is None:
            return False
        if not session.active:
            self._end()
            return False
        if kind == QEvent.Type.ShortcutOverride:
            event.accept()
            return True
        if kind == QEvent.Type.FocusOut and watched is self._plot:
            if cast(QFocusEvent, event).reason() != Qt.FocusReason.PopupFocusReason:
                self.commit()  # a click elsewhere ends it as a click in the plot does
            return False
        if kind == QEvent.Type.KeyPress:
            self._key(cast(QKeyEvent, event))
            return True
        if kind == QEvent.Type.KeyRelease:
            if cast(QKeyEvent, event).key() == Qt.Key.Key_Shift:
                self._point(session, session.pointer, shift=False)
            return True
        if kind == QEvent.Type.MouseMove:
            mouse = cast(QMouseEvent, event)
            shift = bool(mouse.modifiers() & Qt.KeyboardModifier.ShiftModifier)
            self._point(session, self._x(watched, mouse), shift)
            return True
        if kind == QEvent.Type.MouseButtonPress:
            button = cast(QMouseEvent, event).button()
            self._swallow.add(button)
            if button == Qt.MouseButton.LeftButton:
                self.commit()
            elif button == Qt.MouseButton.RightButton:
                self.cancel()
            return True
        return kind in (
            QEvent.Type.MouseButtonRelease,
            QEvent.Type.MouseButtonDblClick,
            QEvent.Type.Wheel,
        )

    # --- internals ---------------------------------------------------------------------------

    def _key(self, event: QKeyEvent) -> None:
        session = self._session
        assert session is not None
        key = event.key()
        if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self.commit()
        elif key == Qt.Key.Key_Escape:
            self.cancel()
        elif key in _DIGITS:
            if session.preset(_DIGITS[key]):
                self._show()
            else:
                self._end()
        elif key == Qt.Key.Key_Shift:
            self._point(session, session.pointer, shift=True)

    def _x(self, watched: QObject, event: QMouseEvent) -> float:
        """The pointer's x in the viewport's pixels."""
        viewport = self._plot.viewport()
        position = event.position().toPoint()
        if watched is not viewport and isinstance(watched, QWidget):
            position = viewport.mapFrom(watched, position)
        return float(position.x())

    def _point(self, session: SliderSession, x: float, shift: bool) -> None:
        if session.point(x, overshoot=shift):
            self._show()
        else:
            self._end()

    def _show(self) -> None:
        if self._session is not None:
            self.overlay.show_factor(self._session.tool, self._session.factor)

    def _end(self) -> None:
        if self._session is None:
            return
        self._session = None
        self.overlay.hide()
        self.finished.emit()
