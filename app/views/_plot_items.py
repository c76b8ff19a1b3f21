"""pyqtgraph pieces shared by the path view and the ease view: themed plots, draggable items,
and a header label for values that change during a drag.

Drags report a phase ("start", "move", "finish") with the pointer position in data coordinates
and the keyboard modifiers; the views turn that into one live edit of the Document per drag.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable
from typing import Any

import pyqtgraph as pg
from PySide6.QtCore import QPointF, QSize, Qt
from PySide6.QtGui import QFontMetrics, QTextDocument
from PySide6.QtWidgets import (
    QGraphicsItem,
    QHBoxLayout,
    QLabel,
    QLayout,
    QVBoxLayout,
    QWidget,
)

from app import theme

DragCallback = Callable[[str, int, QPointF, QPointF, Qt.KeyboardModifier], None]
"""(phase, index, press position, current position, modifiers); positions in data coordinates."""
ClickCallback = Callable[[int, Qt.KeyboardModifier], None]
LineCallback = Callable[[str, str, float, float, Qt.KeyboardModifier], None]
"""(phase, line name, value at press, pointer value, modifiers)."""


def _weak(callback: Callable[..., Any]) -> Callable[..., Any]:
    """A callable that holds a bound method weakly (no item → view reference cycle: such cycles
    between shiboken wrappers, collected in arbitrary order, crashed the collector here)."""
    if not hasattr(callback, "__self__"):
        return callback
    method = weakref.WeakMethod(callback)

    def call(*args: Any) -> Any:
        target = method()
        return None if target is None else target(*args)

    return call


def style_plot(plot: pg.PlotItem) -> None:
    """Dark-theme axes (text colour, grid colour ticks), a faint grid and no context menu."""
    for name in ("left", "bottom", "right", "top"):
        axis = plot.getAxis(name)
        axis.setPen(pg.mkPen(theme.GRID, width=1))
        axis.setTextPen(pg.mkPen(theme.TEXT_DIM))
        # The axis and its grid lines kept as a picture until the range changes: a drag step
        # then repaints the curves over it instead of replaying every tick and grid line.
        axis.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
    plot.showGrid(x=True, y=True, alpha=0.18)
    plot.setMenuEnabled(False)
    plot.hideButtons()


def cosmetic_pen(colour: str, width: float = 1.0, style: Qt.PenStyle | None = None) -> object:
    """A cosmetic pen (width in pixels whatever the zoom): 1 px for long curves (design.md §6)."""
    pen = pg.mkPen(colour, width=width)
    pen.setCosmetic(True)
    if style is not None:
        pen.setStyle(style)
    return pen


class DragPoints(pg.ScatterPlotItem):
    """Scatter points that report drags and clicks on a point by its index.

    A press on empty space is ignored, so the view box pans or zooms as usual.
    """

    def __init__(self, on_drag: DragCallback, on_click: ClickCallback, **options: object) -> None:
        super().__init__(**options)
        self._on_drag = _weak(on_drag)
        self._on_click = _weak(on_click)
        self._dragging: int | None = None

    def index_at(self, pos: QPointF) -> int | None:
        """The index of the topmost point under pos (data coordinates), or None."""
        spots = self.pointsAt(pos)
        if len(spots) == 0:
            return None
        return int(spots[0].index())

    def mouseDragEvent(self, ev: object) -> None:
        """Start a drag on a point; forward moves and the release to the callback."""
        if ev.button() != Qt.MouseButton.LeftButton:
            ev.ignore()
            return
        if ev.isStart():
            self._dragging = self.index_at(ev.buttonDownPos())
            if self._dragging is None:
                ev.ignore()
                return
            phase = "start"
        elif self._dragging is None:
            ev.ignore()
            return
        else:
            phase = "finish" if ev.isFinish() else "move"
        ev.accept()
        index = self._dragging
        if phase == "finish":
            self._dragging = None
        self._on_drag(phase, index, ev.buttonDownPos(), ev.pos(), ev.modifiers())

    def mouseClickEvent(self, ev: object) -> None:
        """A left click on a point selects it (the callback decides)."""
        index = self.index_at(ev.pos()) if ev.button() == Qt.MouseButton.LeftButton else None
        if index is None:
            ev.ignore()
            return
        ev.accept()
        self._on_click(index, ev.modifiers())


class DragLine(pg.InfiniteLine):
    """A vertical line the user drags along x; reports (phase, name, press value, value)."""

    def __init__(self, name: str, on_drag: LineCallback, colour: str, label: str = "") -> None:
        pen = cosmetic_pen(colour, 1.0)
        hover = cosmetic_pen(theme.SELECTION, 2.0)
        super().__init__(angle=90, movable=True, pen=pen, hoverPen=hover)
        self.name = name
        self._on_drag = _weak(on_drag)
        self._press_value = 0.0
        self._press_x = 0.0
        self._dragging = False
        self.label = pg.InfLineLabel(
            self, text=label, position=0.92, anchors=[(0, 0), (0, 0)], color=colour
        )
        self.label.setPosition(0.92)
        self.setCursor(Qt.CursorShape.SizeHorCursor)

    def mouseDragEvent(self, ev: object) -> None:
        """Drag along x: the callback gets the pointer's x offset added to the press value."""
        if not self.movable or ev.button() != Qt.MouseButton.LeftButton:
            ev.ignore()
            return
        ev.accept()
        if ev.isStart():
            self._dragging = True
            self._press_value = float(self.value())
            self._press_x = float(self.mapToParent(ev.buttonDownPos()).x())
            phase = "start"
        elif not self._dragging:
            return
        else:
            phase = "finish" if ev.isFinish() else "move"
        if phase == "finish":
            self._dragging = False
        x = float(self.mapToParent(ev.pos()).x())
        self._on_drag(
            phase,
            self.name,
            self._press_value,
            self._press_value + x - self._press_x,
            ev.modifiers(),
        )

    def mouseClickEvent(self, ev: object) -> None:
        """Clicks do nothing special (no right-click reset: Esc cancels a drag)."""
        ev.ignore()


SHRINK_BELOW = 0.7
"""A SteadyLabel gives room back once its text needs less than this share of its width."""


class SteadyLabel(QLabel):
    """A one-line label for a value that changes while the user drags (a length, a speed).

    Its size is fixed and only grows with a longer text (or shrinks for a much shorter one), so
    a new value repaints the label alone: a QLabel free to resize asks the whole window for a
    new layout on every text, which costs milliseconds a drag step does not have.
    """

    def __init__(self, *args: Any) -> None:
        super().__init__(*args)
        # Opaque: a new value repaints the label alone, not the dock behind it (whose title
        # bar the style redraws at a cost).
        self.setAutoFillBackground(True)
        self._measure = QTextDocument(self)  # lays each text out to measure it, reused
        self._measure.setDocumentMargin(0.0)

    def setText(self, text: str) -> None:
        """Show ``text``; resize only if it no longer fits or fills well under SHRINK_BELOW."""
        if text == self.text():
            return
        super().setText(text)
        needed = self.natural_size()
        width, height = self.minimumWidth(), self.minimumHeight()
        fixed = width == self.maximumWidth() and height == self.maximumHeight()
        grow = needed.width() > width or needed.height() > height
        if not fixed or grow or needed.width() < SHRINK_BELOW * width:
            self.setFixedSize(needed)

    def natural_size(self) -> QSize:
        """The room the text needs on one line (a fixed size makes QLabel's own hint that)."""
        document = self._measure
        document.setDefaultFont(self.font())
        if self.textFormat() == Qt.TextFormat.PlainText:
            document.setPlainText(self.text())
        else:
            document.setHtml(self.text())
        margins = self.contentsMargins()
        extra = 2 * max(self.margin(), 0)
        width = math.ceil(document.idealWidth()) + margins.left() + margins.right() + extra
        text_height = max(math.ceil(document.size().height()), self.fontMetrics().height())
        height = text_height + margins.top() + margins.bottom() + extra
        return QSize(width, height)


def header_and_body(view: QWidget, left: list[QWidget], right: QWidget, body: QWidget) -> None:
    """Lay a plot view out: a header row (``left`` widgets, a stretch, ``right``) over ``body``.

    The first of ``left`` (the title) may be cut short down to the object's name
    (``keep_name``): a long title ("beacon has no motion path …") must not widen the dock for
    good and squeeze its neighbours.
    """
    left[0].setMinimumWidth(1)
    top = QHBoxLayout()
    top.setContentsMargins(6, 4, 6, 2)
    top.setSpacing(10)
    for widget in left:
        top.addWidget(widget)
    top.addStretch(1)
    top.addWidget(right)
    layout = QVBoxLayout(view)
    # No constraint: label texts change while dragging, and a top-level view must not resize
    # itself (offscreen Qt warns about every size-hint change of a window).
    layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)
    layout.setContentsMargins(0, 0, 0, 0)
    layout.setSpacing(0)
    layout.addLayout(top)
    layout.addWidget(body, 1)


def keep_name(title: QLabel, name: str | None) -> None:
    """Let a view's title shrink no further than the object's name in bold (so it stays read)."""
    font = title.font()
    font.setBold(True)
    width = QFontMetrics(font).horizontalAdvance(name) + 4 if name else 1
    if title.minimumWidth() != width:
        title.setMinimumWidth(width)


def skip_hover_while_dragging(scene: Any) -> None:
    """Make a pyqtgraph scene skip its hover search while a drag is on.

    pyqtgraph looks for the items under the pointer on every move, also mid-drag, where by its
    own rule none may take the hover; that search is ~0.6 ms of every drag step. Hover resumes
    with the first move after the release. (The scene is held weakly: no cycle through it.)
    """
    owner = weakref.ref(scene)
    search = type(scene).sendHoverEvents

    def send(ev: Any, exitOnly: bool = False) -> None:
        live = owner()
        if live is None or (not exitOnly and live.dragButtons and ev.buttons()):
            return
        search(live, ev, exitOnly)

    scene.sendHoverEvents = send
