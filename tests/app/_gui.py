"""Helpers the GUI tests (and the editor benchmark) share: real wheel events, a paint log, a
layout-request count, a log of the data set on plot items."""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QEvent, QObject, QPoint, QPointF, QRect, Qt
from PySide6.QtGui import QMouseEvent, QWheelEvent
from PySide6.QtWidgets import QApplication, QWidget


def send_wheel(widget: QWidget, position: QPointF, steps: int) -> None:
    """One real wheel event over ``widget`` at ``position`` (120 per notch; positive steps turn
    the wheel away from the user)."""
    event = QWheelEvent(
        position,
        widget.mapToGlobal(position),
        QPoint(0, 0),
        QPoint(0, 120 * steps),
        Qt.MouseButton.NoButton,
        Qt.KeyboardModifier.NoModifier,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(widget, event)


def send_mouse(
    widget: QWidget,
    kind: QEvent.Type,
    pixel: QPoint,
    button: Qt.MouseButton,
    buttons: Qt.MouseButton,
    modifiers: Qt.KeyboardModifier,
) -> None:
    """One real mouse event of ``kind`` at ``pixel`` of ``widget`` (a plot's viewport)."""
    event = QMouseEvent(
        kind, QPointF(pixel), QPointF(widget.mapToGlobal(pixel)), button, buttons, modifiers
    )
    QApplication.sendEvent(widget, event)


class PaintLog(QObject):
    """Records the Paint events of the widgets it watches (their rectangles), until ``stop``."""

    def __init__(self, *widgets: QObject) -> None:
        super().__init__()
        self._widgets = list(widgets)
        self._rects: dict[QObject, list[QRect]] = {}
        for widget in self._widgets:
            widget.installEventFilter(self)

    def rects(self, widget: QObject) -> list[QRect]:
        """The rectangles of the widget's paints so far."""
        return self._rects.get(widget, [])

    def count(self, widget: QObject) -> int:
        """How many times the widget painted."""
        return len(self.rects(widget))

    def stop(self) -> None:
        """Stop watching (the counts stay)."""
        for widget in self._widgets:
            widget.removeEventFilter(self)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Note a paint; never consume the event."""
        if event.type() == QEvent.Type.Paint:
            self._rects.setdefault(watched, []).append(event.rect())
        return False


def choose_in_combo(qtbot, box, data: object) -> None:
    """Pick the item whose data is ``data`` in a combo box with the mouse, as a user would: open
    its list, click the item (``activated`` fires once, for that item)."""
    from PySide6.QtCore import Qt as _Qt

    box.showPopup()
    qtbot.waitUntil(box.view().isVisible, timeout=2000)
    index = box.findData(data)
    assert index >= 0, f"{data!r} is not in the list"
    rect = box.view().visualRect(box.model().index(index, 0))
    qtbot.mouseClick(box.view().viewport(), _Qt.MouseButton.LeftButton, pos=rect.center())
    qtbot.waitUntil(lambda: not box.view().isVisible(), timeout=2000)


def type_number(qtbot, spin, text: str) -> None:
    """Type ``text`` over a number field's contents (Ctrl+A, the keys, Enter)."""
    from PySide6.QtCore import Qt as _Qt

    field = spin.lineEdit()
    spin.setFocus()
    qtbot.keyClick(field, _Qt.Key.Key_A, _Qt.KeyboardModifier.ControlModifier)
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, _Qt.Key.Key_Return)


def shown_graph_editor(qtbot: Any, scene: Any, selected: str) -> Any:
    """A GraphEditor on a new Document of scene with the object selected, shown at 900×480 and
    framed (the graph-editor tests' common start)."""
    from app.document import Document
    from app.views.graph_editor import GraphEditor

    document = Document(scene)
    document.set_selected_object(selected)
    widget = GraphEditor(document)
    qtbot.addWidget(widget)
    widget.resize(900, 480)
    widget.show()
    qtbot.waitExposed(widget)
    widget.frame_all()
    QApplication.processEvents()
    return widget


def ring_turn(shape: Any, ring: str, degrees: float) -> tuple[Any, Any]:
    """(grip, drop) pixels for turning a gizmo ring: the ring's point farthest from the arrows,
    and it turned ``degrees`` counter-clockwise on screen (y down) about the gizmo's centre."""
    import math

    import numpy as np

    centre = shape.centre
    line = shape.rings[ring][:-1]
    arrows = [p for ends in shape.arrows.values() for p in ends]
    grip = max(line, key=lambda p: min(np.hypot(*(p - q)) for q in arrows))
    a = grip - centre
    turn = math.radians(degrees)
    drop = centre + np.array(
        [
            a[0] * math.cos(turn) + a[1] * math.sin(turn),
            -a[0] * math.sin(turn) + a[1] * math.cos(turn),
        ]
    )
    return grip, drop


class LayoutRequests(QObject):
    """Counts the LayoutRequest events of the widgets it is installed on."""

    def __init__(self) -> None:
        super().__init__()
        self.count = 0

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if event.type() == QEvent.Type.LayoutRequest:
            self.count += 1
        return False


def log_set_data(monkeypatch: Any, items: list[Any]) -> list[Any]:
    """The items given data (``setData``) from now on, in order, each call still made."""
    set_again: list[Any] = []
    for item in items:
        original = item.setData
        monkeypatch.setattr(
            item,
            "setData",
            lambda *a, _i=item, _f=original, **k: set_again.append(_i) or _f(*a, **k),
        )
    return set_again
