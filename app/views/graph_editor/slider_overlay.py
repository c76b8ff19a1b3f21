"""The Qt side of a slider tool: the overlay that shows its factor over the plot, and the
controller that turns the mouse and keys into a ``sliders.SliderSession``.

While a slider runs the controller filters the plot's events (it is installed after the keymap,
so it sees them first): moving the mouse left/right sets the factor (Shift held: past the
tool's range; Ctrl held: ten times finer), a left click or Enter commits, Esc or a right click
cancels, digits 1–9 set 10 %–90 %; typing a factor that starts with 0, ".", "-" or "+" ("0.35",
"-20", "0.5%"; ``sliders.parse_factor``) sets it exactly, shown as typed, Backspace editing it
(emptied, the factor from before it is back and the mouse takes over from there), Enter
applying it (not while it is no number); every other key and button is swallowed, and so are
the window's shortcuts (the interaction is modal, as Blender's). Focus leaving the plot (a click
in another view) commits, as a click in the plot does; an undo from elsewhere ends it with the
edit cancelled.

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
from app.theme import ACCENT, GRID, PANEL, SELECTION, TEXT, TEXT_DIM, X_COLOR
from app.views.graph_editor.sliders import SliderSession, SliderTool, parse_factor

__all__ = ["SliderController", "SliderOverlay"]

TrackKey = tuple[str, str]
HINT = (
    "drag ←→ · click/Enter apply · Esc/right-click cancel · Shift overshoot · Ctrl fine"
    " · 1–9: 10–90 % · type 0.35"
)
SHORT_HINT = "←→ · click/Enter ✓ · Esc ✗ · Shift over · Ctrl fine · 1–9 · type 0.35"
_TYPING_STARTS = frozenset("0.-+")  # a typed factor begins so (1–9 alone are the presets)
_TYPED_CHARACTERS = frozenset("0123456789.-+%eE")
_DIGITS = {getattr(Qt.Key, f"Key_{n}"): n for n in range(1, 10)}
_SIZE = (560, 62)  # the overlay's size, pixels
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
        self._typed: str | None = None
        self._problem: str | None = None

    @property
    def text(self) -> str:
        """The factor as shown ("62 %"), or "" when hidden."""
        if self._tool is None or not self.isVisible():
            return ""
        return self._tool.text(self._factor)

    @property
    def typed_text(self) -> str:
        """What the top right says while a factor is typed ("0.35 → 35 %", or the text and
        why it is no factor), else ""."""
        if self._typed is None or self._tool is None:
            return ""
        if self._problem is not None:
            return f"{self._typed}▏ {self._problem}"
        return f"{self._typed}▏ → {self._tool.text(self._factor)}"

    def show_factor(
        self,
        tool: SliderTool,
        factor: float,
        typed: str | None = None,
        problem: str | None = None,
    ) -> None:
        """Show this tool at this factor, centred at the bottom of the parent; ``typed``: the
        factor's text as typed (and ``problem``: why it is no factor, if it is not)."""
        self._tool, self._factor = tool, float(factor)
        self._typed, self._problem = typed, problem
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
        painter.setPen(QColor(X_COLOR if self._problem else SELECTION if outside else ACCENT))
        shown = self.typed_text or tool.text(self._factor)
        painter.drawText(top, Qt.AlignmentFlag.AlignRight | middle, shown)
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
        self._typed: str | None = None  # the factor being typed, if one is
        self._untyped = 0.0  # the factor from before the typing (back when it is emptied)
        self._problem: str | None = None  # why the typed text is no factor
        self._shift = False
        self._ctrl = False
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
        self._typed = self._problem = None
        self._shift = self._ctrl = False
        self._plot.setFocus(Qt.FocusReason.OtherFocusReason)
        self._show()
        return True

    @property
    def typed(self) -> str | None:
        """The factor's text being typed, or None (the mouse sets the factor)."""
        return self._typed

    def commit(self) -> bool:
        """Apply the slider as one undo step; False if none was running, nothing changed, or
        the typed text is no factor (the slider then keeps running)."""
        session = self._session
        if session is None or self._problem is not None:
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
                self._problem = None  # the last factor that applied stays
                self.commit()  # a click elsewhere ends it as a click in the plot does
            return False
        if kind == QEvent.Type.KeyPress:
            self._key(cast(QKeyEvent, event))
            return True
        if kind == QEvent.Type.KeyRelease:
            key = cast(QKeyEvent, event).key()
            if key in (Qt.Key.Key_Shift, Qt.Key.Key_Control):
                self._hold(key, False)
            return True
        if kind == QEvent.Type.MouseMove:
            mouse = cast(QMouseEvent, event)
            held = mouse.modifiers()
            self._shift = bool(held & Qt.KeyboardModifier.ShiftModifier)
            self._ctrl = bool(held & Qt.KeyboardModifier.ControlModifier)
            self._point(session, self._x(watched, mouse))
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
        text = event.text()
        if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self.commit()
        elif key == Qt.Key.Key_Escape:
            self.cancel()
        elif key in (Qt.Key.Key_Shift, Qt.Key.Key_Control):
            self._hold(key, True)
        elif key == Qt.Key.Key_Backspace and self._typed is not None:
            self._type(self._typed[:-1])
        elif self._typed is not None and text and text in _TYPED_CHARACTERS:
            self._type(self._typed + text)
        elif text and text in _TYPING_STARTS:
            self._type(text)
        elif key in _DIGITS:
            if session.preset(_DIGITS[key]):
                self._show()
            else:
                self._end()

    def _type(self, text: str) -> None:
        """The typed text is now ``text``: apply it if it is a factor; "" gives the factor back
        to the mouse, from where it is."""
        session = self._session
        assert session is not None
        if not text:
            self._typed = self._problem = None
            if session.typed(self._untyped):
                self._show()
            else:
                self._end()
            return
        if self._typed is None:
            self._untyped = session.factor
        self._typed = text
        try:
            factor = parse_factor(text, session.tool)
        except ValueError as error:
            self._problem = str(error).split(": ", 1)[-1]
            self._show()
            return
        self._problem = None
        if session.typed(factor):
            self._show()
        else:
            self._end()

    def _hold(self, key: int, down: bool) -> None:
        """Shift or Ctrl went down or up: the factor follows from where the pointer is."""
        if key == Qt.Key.Key_Shift:
            self._shift = down
        else:
            self._ctrl = down
        session = self._session
        if session is not None:
            self._point(session, session.pointer)

    def _x(self, watched: QObject, event: QMouseEvent) -> float:
        """The pointer's x in the viewport's pixels."""
        viewport = self._plot.viewport()
        position = event.position().toPoint()
        if watched is not viewport and isinstance(watched, QWidget):
            position = viewport.mapFrom(watched, position)
        return float(position.x())

    def _point(self, session: SliderSession, x: float) -> None:
        if self._typed is not None:
            return  # a typed factor holds until Backspace empties it
        if session.point(x, overshoot=self._shift, fine=self._ctrl):
            self._show()
        else:
            self._end()

    def _show(self) -> None:
        session = self._session
        if session is not None:
            self.overlay.show_factor(session.tool, session.factor, self._typed, self._problem)

    def _end(self) -> None:
        if self._session is None:
            return
        self._session = None
        self._typed = self._problem = None
        self.overlay.hide()
        self.finished.emit()
