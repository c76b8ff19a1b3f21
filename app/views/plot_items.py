"""pyqtgraph pieces shared by the path view and the ease profile: themed plots, thin draggable
items, and header widgets for values that change during a drag.

The draggable items are event sources only: each drag step reports a ``PointerDrag`` (the phase,
the press and the pointer in data coordinates, the pointer's pixel offset since the press and the
``Modifiers``); the views hand it to the ``app.views.drag.Drag`` their Qt-free gestures made, where
the rules are.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QKeyCombination, QObject, QPointF, QRect, QRectF, QSize, Qt
from PySide6.QtGui import (
    QAbstractTextDocumentLayout,
    QAction,
    QFont,
    QFontMetrics,
    QKeyEvent,
    QKeySequence,
    QPainter,
    QPaintEvent,
    QPalette,
    QPen,
    QTextDocument,
    QTextOption,
)
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsScene,
    QHBoxLayout,
    QLabel,
    QLayout,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.views.drag import Modifiers
from app.views.elided import NAME_WIDTH_LIMIT

__all__ = [
    "FINISH",
    "MOVE",
    "START",
    "ActionSpec",
    "DragLine",
    "DragPoints",
    "KeyActions",
    "LegibleAxis",
    "PointGestures",
    "PointerDrag",
    "SteadyLabel",
    "cosmetic_pen",
    "header_and_body",
    "holds_points",
    "keep_name",
    "legible_spacing",
    "modifiers_of",
    "move_scatter_points",
    "skip_hover_while_dragging",
    "style_plot",
    "weak_callable",
    "without_index",
]

START, MOVE, FINISH = "start", "move", "finish"
"""The phases of a drag: the first move past pyqtgraph's drag distance, later moves, the release."""


@dataclass(frozen=True)
class PointerDrag:
    """One step of a mouse drag on an item, in Qt-free values (what a ``Drag`` moves by)."""

    phase: str  # START, MOVE or FINISH
    press: tuple[float, float]  # data coordinates of the press
    point: tuple[float, float]  # data coordinates of the pointer now
    pixels: tuple[float, float]  # the pointer's offset since the press, in screen pixels
    modifiers: Modifiers


PointsCallback = Callable[[int, PointerDrag], None]
"""(index of the point pressed, the drag step)."""
ClickCallback = Callable[[int, Modifiers], None]
LineCallback = Callable[[str, PointerDrag], None]
"""(name of the line dragged, the drag step; y is 0)."""


def modifiers_of(flags: Qt.KeyboardModifier) -> Modifiers:
    """Qt's keyboard modifiers as the drag helper's ``Modifiers``."""
    return Modifiers(
        shift=bool(flags & Qt.KeyboardModifier.ShiftModifier),
        ctrl=bool(flags & Qt.KeyboardModifier.ControlModifier),
        alt=bool(flags & Qt.KeyboardModifier.AltModifier),
    )


def _phase(ev: Any) -> str:
    return START if ev.isStart() else FINISH if ev.isFinish() else MOVE


def _pixels(ev: Any) -> tuple[float, float]:
    offset = ev.screenPos() - ev.buttonDownScreenPos()
    return float(offset.x()), float(offset.y())


def weak_callable(callback: Callable[..., Any]) -> Callable[..., Any]:
    """A callable that holds a bound method weakly (no item → view reference cycle: such cycles
    between shiboken wrappers, collected in arbitrary order, crashed the collector here)."""
    if not hasattr(callback, "__self__"):
        return callback
    method = weakref.WeakMethod(callback)

    def call(*args: Any) -> Any:
        target = method()
        return None if target is None else target(*args)

    return call


def style_plot(plot: Any) -> None:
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


LABEL_SPACING = 1.8
"""On a ``LegibleAxis`` the major tick labels stand at least this many text heights apart."""


def legible_spacing(
    levels: Sequence[tuple[float, float]], low: float, high: float, room: float, half: float
) -> list[tuple[float, float]]:
    """pyqtgraph's tick levels [(spacing, offset), …] for the axis low…high, the major spacing
    grown in 1-2-5 steps until at most ``room`` labels fall on it, but only while a major tick
    stays ``half`` (half a label) inside its ends, where its label shows. Grown, the old major
    spacing stays below it as the finer grid and the finer ones go."""
    span = high - low
    if not levels or not (span > 0.0 and math.isfinite(span)):
        return list(levels)
    first, offset = levels[0]
    major = first
    while major > 0.0 and span / major + 1.0 > room:
        power = 10.0 ** math.floor(math.log10(major))
        mantissa = round(major / power)
        coarser = (2.0 if mantissa < 2 else 5.0 if mantissa < 5 else 10.0) * power
        tick = math.ceil((low + half - offset) / coarser) * coarser + offset
        if tick > high - half:
            break
        major = coarser
    if major == first:
        return list(levels)
    return [(major, offset % major), (first, offset)]


class LegibleAxis(pg.AxisItem):
    """A vertical axis that stays readable when short (a small window's plot): its major labels
    stand ``LABEL_SPACING`` text heights apart (``legible_spacing``), and its title is the
    first of ``titles`` that fits along it (say "speed /frame", then "speed")."""

    def __init__(self, orientation: str, titles: Sequence[str] = (), **kwargs: Any) -> None:
        super().__init__(orientation, **kwargs)
        self._titles = tuple(titles)
        self._text_levels = self.style["maxTextLevel"]

    def tickSpacing(self, minVal: float, maxVal: float, size: float) -> list:
        levels = super().tickSpacing(minVal, maxVal, size)
        if self.orientation not in ("left", "right"):
            return levels
        font = self.style["tickFont"] or self.font()
        text = QFontMetrics(font).height()
        low, high = sorted((minVal, maxVal))
        half = 0.5 * text * (high - low) / size if size > 0.0 else 0.0
        legible = legible_spacing(levels, low, high, size / (LABEL_SPACING * text), half)
        # Grown, only the major ticks are labelled: the finer ones are grid lines.
        self.style["maxTextLevel"] = self._text_levels if legible == list(levels) else 0
        return legible

    def resizeEvent(self, ev: Any = None) -> None:
        titles = getattr(self, "_titles", ())  # (pyqtgraph's constructor resizes it first)
        if self.label is not None and titles:
            length = self.size().height() if self.orientation in ("left", "right") else 1e9
            for title in titles:
                self.labelText = title
                self.label.setHtml(self.labelString())
                if self.label.boundingRect().width() <= length:
                    break
        super().resizeEvent(ev)


def cosmetic_pen(colour: str, width: float = 1.0, style: Qt.PenStyle | None = None) -> QPen:
    """A cosmetic pen (width in pixels whatever the zoom): 1 px for long curves (design.md §6)."""
    pen: QPen = pg.mkPen(colour, width=width)
    pen.setCosmetic(True)
    if style is not None:
        pen.setStyle(style)
    return pen


def holds_points(item: Any, x: Any, y: Any) -> bool:
    """Whether a pyqtgraph curve or scatter item's points are (x, y) exactly: setting them
    again would repaint it for the same pixels."""
    shown_x, shown_y = item.getData()
    if shown_x is None or shown_y is None or len(shown_x) != len(x) or len(shown_y) != len(y):
        return False
    return bool(np.array_equal(shown_x, x) and np.array_equal(shown_y, y))


def move_scatter_points(item: pg.ScatterPlotItem, x: Any, y: Any) -> None:
    """Put a scatter item's points at (x, y), as many as it has, each keeping its style: a drag
    step moves points without ``setData`` restyling every one (brushes, pens, symbol atlas)."""
    data = item.data
    if len(x) != len(data) or len(y) != len(data):
        raise ValueError(f"x, y: expected {len(data)} points each, got {len(x)}, {len(y)}")
    data["x"] = x
    data["y"] = y
    item.prepareGeometryChange()
    item.informViewBoundsChanged()
    item.bounds = [None, None]
    item.invalidate()
    item.sigPlotChanged.emit(item)


class PointGestures:
    """Drags and clicks on a point reported by its index, for an item with ``index_at`` (the
    index of the topmost point under a position in data coordinates, or None).

    A press on empty space is ignored, so the view box pans or zooms as usual.
    """

    def __init__(
        self, on_drag: PointsCallback, on_click: ClickCallback | None = None, **options: Any
    ) -> None:
        super().__init__(**options)
        self._on_drag = weak_callable(on_drag)
        self._on_click = None if on_click is None else weak_callable(on_click)
        self._dragging: int | None = None

    index_at: Callable[[QPointF], int | None]
    """The index of the topmost point under a position (data coordinates), or None: each item
    class mixing this in defines it from its own points."""

    def mouseDragEvent(self, ev: Any) -> None:
        """Start a drag on a point; report every step of it to the callback."""
        if ev.button() != Qt.MouseButton.LeftButton:
            ev.ignore()
            return
        if ev.isStart():
            self._dragging = self.index_at(ev.buttonDownPos())
        if self._dragging is None:
            ev.ignore()
            return
        ev.accept()
        index = self._dragging
        if ev.isFinish():
            self._dragging = None
        press, pos = ev.buttonDownPos(), ev.pos()
        step = PointerDrag(
            _phase(ev),
            (float(press.x()), float(press.y())),
            (float(pos.x()), float(pos.y())),
            _pixels(ev),
            modifiers_of(ev.modifiers()),
        )
        self._on_drag(index, step)

    def mouseClickEvent(self, ev: Any) -> None:
        """A left click on a point selects it (the callback decides)."""
        left = ev.button() == Qt.MouseButton.LeftButton
        index = self.index_at(ev.pos()) if left and self._on_click is not None else None
        if index is None or self._on_click is None:
            ev.ignore()
            return
        ev.accept()
        self._on_click(index, modifiers_of(ev.modifiers()))


_COORDINATE_LIMIT = 2.0**30
"""Device coordinates are clipped to ± this before Qt draws them (as pyqtgraph does)."""


class LeanScatter(pg.ScatterPlotItem):
    """A scatter item whose usual paint (symbols of a fixed pixel size from the symbol atlas)
    runs a few array operations instead of pyqtgraph's general ones.

    It draws the very fragments pyqtgraph's paint draws (the same device coordinates, bit for
    bit, the same atlas rectangles) for the points whose symbols can reach the view box, which
    clips its items; any other case (scaled symbols, no atlas, an export, a new pixel ratio) is
    pyqtgraph's own paint.
    """

    def paint(self, p: Any, option: Any, widget: Any) -> None:
        """Draw the visible points' symbols from the atlas in one ``drawPixmapFragments``."""
        opts = self.opts
        atlas = self.fragmentAtlas
        plain = opts["pxMode"] is True and opts["useCache"] and opts["compositionMode"] is None
        if (
            not plain
            or self._exportOpts is not False
            or widget is None
            or widget.devicePixelRatioF() != atlas.devicePixelRatio()
        ):
            super().paint(p, option, widget)
            return
        data = self.data
        if len(data) == 0:
            return
        t = p.transform()
        x, y = data["x"], data["y"]
        rects = data["sourceRect"]
        dpr = atlas.devicePixelRatio()
        view = self.viewRect()
        limit = _COORDINATE_LIMIT
        with np.errstate(invalid="ignore", over="ignore"):  # NaN and inf points draw nothing
            # np.clip's result, as pyqtgraph clips them (min of max: the same for NaN and inf)
            dx = np.minimum(np.maximum(t.m11() * x + t.m21() * y + t.m31(), -limit), limit)
            dy = np.minimum(np.maximum(t.m12() * x + t.m22() * y + t.m32(), -limit), limit)
            shown = data["visible"]
            if view is not None:
                # Conservative: a symbol reaching into the view by any part of a pixel is drawn
                # (the view box clips the rest); one wholly outside draws nothing either way.
                box = t.mapRect(view)
                reach = np.maximum(rects["w"], rects["h"]) * (0.75 / dpr) + 1.0
                centre = box.center()
                shown = (
                    shown
                    & (np.abs(dx - centre.x()) < reach + 0.5 * box.width())
                    & (np.abs(dy - centre.y()) < reach + 0.5 * box.height())
                )
        dx, dy, rects = dx[shown], dy[shown], rects[shown]  # (a copy: the rectangles contiguous)
        p.resetTransform()
        fragments = self._pixmapFragments
        fragments.resize(rects.size)
        frags = fragments.ndarray()
        frags[:, 0] = dx
        frags[:, 1] = dy
        frags[:, 2:6] = rects.view(np.int64).reshape(-1, 4)
        frags[:, 6:10] = [1 / dpr, 1 / dpr, 0.0, 1.0]  # scale x, scale y, rotation, opacity
        p.drawPixmapFragments(*fragments.drawargs(), atlas.pixmap)


class DragPoints(PointGestures, LeanScatter):
    """Scatter points that report drags and clicks on a point by its index (``PointGestures``)."""

    def index_at(self, pos: QPointF) -> int | None:
        """The index of the topmost point under pos (data coordinates), or None."""
        spots = self.pointsAt(pos)
        if len(spots) == 0:
            return None
        return int(spots[0].index())

    def move_points(self, x: Any, y: Any) -> None:
        """Put the points at (x, y) (``move_scatter_points``)."""
        move_scatter_points(self, x, y)


class DragLine(pg.InfiniteLine):
    """A vertical line the user drags along x; reports each step with its name (x in frames)."""

    def __init__(self, name: str, on_drag: LineCallback, colour: str, label: str = "") -> None:
        super().__init__(angle=90, movable=True, hoverPen=cosmetic_pen(theme.SELECTION, 2.0))
        self._on_drag = weak_callable(on_drag)
        self._dragging = False
        self.label = pg.InfLineLabel(self, text=label, position=0.92, anchors=[(0, 0), (0, 0)])
        self.label.setPosition(0.92)
        self.setCursor(Qt.CursorShape.SizeHorCursor)
        self.restyle(name, colour)

    def restyle(self, name: str, colour: str) -> None:
        """Stand for a parameter: its name and colour (a view showing another timing restyles
        its lines: a new line and its label cost a millisecond or more to make)."""
        self.name = name
        self.setPen(cosmetic_pen(colour, 1.0))
        self.label.setColor(colour)

    def mouseDragEvent(self, ev: Any) -> None:
        """Drag along x: report the press and the pointer as frames of the plot."""
        if not self.movable or ev.button() != Qt.MouseButton.LeftButton:
            ev.ignore()
            return
        ev.accept()
        if ev.isStart():
            self._dragging = True
        elif not self._dragging:
            return
        if ev.isFinish():
            self._dragging = False
        press = float(self.mapToParent(ev.buttonDownPos()).x())
        x = float(self.mapToParent(ev.pos()).x())
        step = PointerDrag(
            _phase(ev), (press, 0.0), (x, 0.0), _pixels(ev), modifiers_of(ev.modifiers())
        )
        self._on_drag(self.name, step)

    def mouseClickEvent(self, ev: Any) -> None:
        """Clicks do nothing special (no right-click reset: Esc cancels a drag)."""
        ev.ignore()


SHRINK_BELOW = 0.7
"""A SteadyLabel gives room back once its text needs less than this share of its width."""


class SteadyLabel(QLabel):
    """A one-line label for a value that changes while the user drags (a length, a speed).

    Its size is fixed and only grows with a longer text (or shrinks for a much shorter one), so
    a new value repaints the label alone: a QLabel free to resize asks the whole window for a
    new layout on every text, which costs milliseconds a drag step does not have.

    One document of its own measures each text and draws it, laid out as QLabel lays out its
    rich text (the label's font and alignment, no wrapping, no margin, the contents' width) and
    painted as QLabel paints it (the same pixels, tested): a new value is parsed and laid out
    once, not once to measure it and again in QLabel's own document to paint it.
    """

    def __init__(self, *args: Any) -> None:
        super().__init__(*args)
        # Opaque: a new value repaints the label alone, not the dock behind it (whose title
        # bar the style redraws at a cost).
        self.setAutoFillBackground(True)
        self._document = QTextDocument(self)  # measures and draws each text, reused
        self._document.setDocumentMargin(0.0)
        self._document.setUndoRedoEnabled(False)
        # What the document was given last (setting any of them again costs a layout).
        self._document_font: QFont | None = None
        self._document_alignment: Qt.AlignmentFlag | None = None
        self._document_width: int | None = None
        self._document_text: tuple[str, Qt.TextFormat] | None = None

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
        document = self._laid_out()
        margins = self.contentsMargins()
        extra = 2 * max(self.margin(), 0)
        width = math.ceil(document.idealWidth()) + margins.left() + margins.right() + extra
        text_height = max(math.ceil(document.size().height()), self.fontMetrics().height())
        height = text_height + margins.top() + margins.bottom() + extra
        return QSize(width, height)

    def _text_rect(self) -> QRect:
        """The contents rectangle less the label's margin (where QLabel lays its text out)."""
        margin = self.margin()
        return self.contentsRect().adjusted(margin, margin, -margin, -margin)

    def _laid_out(self) -> QTextDocument:
        """The document holding the text, laid out at the label's width as QLabel lays it."""
        document = self._document
        font = self.font()
        if font != self._document_font:
            document.setDefaultFont(font)
            self._document_font = font
        alignment = self.alignment()
        if alignment != self._document_alignment:
            option = document.defaultTextOption()
            option.setAlignment(alignment)
            option.setWrapMode(QTextOption.WrapMode.ManualWrap)
            document.setDefaultTextOption(option)
            self._document_alignment = alignment
        width = self._text_rect().width()
        if width != self._document_width:
            document.setTextWidth(width)
            self._document_width = width
        shown = (self.text(), self.textFormat())
        if shown != self._document_text:
            if shown[1] == Qt.TextFormat.PlainText:
                document.setPlainText(shown[0])
            else:
                document.setHtml(shown[0])
            self._document_text = shown
        return document

    def paintEvent(self, _event: QPaintEvent) -> None:
        """Draw the text from the label's own document, placed and coloured as QLabel does."""
        document = self._laid_out()
        painter = QPainter(self)
        self.drawFrame(painter)
        rect = self._text_rect()
        alignment = self.alignment()
        height = document.documentLayout().documentSize().height()
        offset = 0.0
        if alignment & Qt.AlignmentFlag.AlignVCenter:
            offset = max((rect.height() - height) / 2, 0.0)
        elif alignment & Qt.AlignmentFlag.AlignBottom:
            offset = max(rect.height() - height, 0.0)
        placed = QRectF(rect.x(), rect.y() + offset, rect.width(), rect.height()).toAlignedRect()
        context = QAbstractTextDocumentLayout.PaintContext()
        palette = self.palette()
        if self.foregroundRole() != QPalette.ColorRole.Text and self.isEnabled():
            palette.setColor(QPalette.ColorRole.Text, palette.color(self.foregroundRole()))
        context.palette = palette
        painter.translate(placed.topLeft())
        painter.setClipRect(placed.translated(-placed.x(), -placed.y()))
        document.documentLayout().draw(painter, context)
        painter.end()


def header_and_body(
    view: QWidget,
    left: list[QWidget],
    right: QWidget,
    body: QWidget,
    second_row: list[QWidget] | None = None,
) -> None:
    """Lay a plot view out: a header row (``left`` widgets, a stretch, ``right``) over ``body``;
    ``second_row`` widgets, if any, on a row of their own under it (a narrow dock keeps them all
    visible).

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
    if second_row:
        layout.addWidget(row_widget(view, second_row))
    layout.addWidget(body, 1)


def row_widget(parent: QWidget, widgets: Sequence[QWidget | None]) -> QWidget:
    """A row of widgets under a view's header (None: the stretch; else one at the end), as a
    widget of its own with a fixed least width, not a nested layout asked again on every
    change: an edit then repaints the view, not the docks around it."""
    holder = QWidget(parent)
    holder.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
    # Opaque: a field's new value (a spin box mid-drag) repaints the row, not the view and the
    # dock behind it (whose title bar the style redraws at a cost).
    holder.setAutoFillBackground(True)
    row = QHBoxLayout(holder)
    row.setContentsMargins(4, 0, 4, 2)
    row.setSpacing(4)
    for widget in widgets:
        if widget is None:
            row.addStretch(1)
        else:
            row.addWidget(widget)
    if None not in widgets:
        row.addStretch(1)
    holder.setMinimumWidth(row.minimumSize().width())
    return holder


def keep_name(title: QLabel, name: str | None) -> None:
    """Let a view's title shrink no further than the object's name in bold (so it stays read),
    or ``NAME_WIDTH_LIMIT`` pixels for a long name (an ``ElidedLabel`` then elides it)."""
    font = title.font()
    font.setBold(True)
    width = QFontMetrics(font).horizontalAdvance(name) + 4 if name else 1
    width = min(width, NAME_WIDTH_LIMIT)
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


def without_index(scene: QGraphicsScene) -> None:
    """Keep no BSP index in a plot's scene. Its few dozen items change at every step of a drag
    (a curve set again, a point moved) and Qt files each changed item in the index again at the
    next paint, while the look-ups an index speeds up would only scan those few items."""
    scene.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)


def _always() -> bool:
    return True


@dataclass(frozen=True)
class ActionSpec:
    """A view's command: its name, menu text, keys (the first is shown), what it does and when
    it applies (its keys are left to the window otherwise)."""

    name: str
    text: str
    keys: tuple[str, ...]
    slot: Callable[[], object]
    enabled: Callable[[], bool] = _always  # a bound method is held weakly (weak_callable)


class KeyActions(QObject):
    """A view's commands as QActions (for its menus) whose keys the watched widgets take.

    A key is taken (its window shortcut overridden) only while its command applies: Delete with
    nothing selected, or Esc with no drag on, still reaches the window.
    """

    def __init__(self, parent: QWidget, specs: Sequence[ActionSpec], watched: Sequence[QObject]):
        super().__init__(parent)
        self.by_name: dict[str, QAction] = {}
        self._enabled: dict[str, Callable[[], bool]] = {}
        self._keymap: dict[str, str] = {}  # a key's portable text → the command's name
        for spec in specs:
            action = QAction(spec.text, parent)
            if spec.keys:
                shown = QKeySequence(spec.keys[0])
                action.setShortcut(shown)  # shown in menus; the keys come through eventFilter
                action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)
                text = shown.toString(QKeySequence.SequenceFormat.NativeText)
                action.setToolTip(f"{spec.text} ({text})")
            action.triggered.connect(spec.slot)
            self.by_name[spec.name] = action
            self._enabled[spec.name] = weak_callable(spec.enabled)
            for keys in spec.keys:
                self._keymap[QKeySequence(keys).toString()] = spec.name
        for widget in watched:
            widget.installEventFilter(self)

    def applies(self, name: str) -> bool:
        """Whether the command called name applies now."""
        return bool(self._enabled[name]())

    def refresh(self) -> None:
        """Enable each action by whether it applies (before a menu shows them)."""
        for name, action in self.by_name.items():
            action.setEnabled(self.applies(name))

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Take a command's key while it applies: accept the override, trigger on the press."""
        kind = event.type()
        keys = (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress)
        if kind in keys and isinstance(event, QKeyEvent):
            mods = event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier  # keypad Del is Del
            pressed = QKeySequence(QKeyCombination(mods, Qt.Key(event.key())))
            name = self._keymap.get(pressed.toString())
            if name is not None and self.applies(name):
                event.accept()
                if kind == QEvent.Type.KeyPress:
                    action = self.by_name[name]
                    action.setEnabled(True)  # it applies (a menu may have disabled it)
                    action.trigger()
                return True
        return super().eventFilter(watched, event)
