"""The graph editor's channel list: a row per track of the selected objects, with its colour, a
Show toggle (view state, kept here) and a Lock toggle (the Document's locks, followed here).

Rows are labelled "object.channel" when more than one object is listed, just "channel"
otherwise. Rows are coloured as the outliner colours them (``app.theme.track_colours``). A Lock
toggle calls ``Document.set_locked`` and every row follows
``locksChanged``, whichever view locked the track; a Show toggle emits ``visibilityChanged``.
A double-click on a shown, unlocked row selects all its keys.

Expression channels (``SceneObject.expressions``) are listed after an object's tracks, marked
"ƒ" in italics with the expression as tooltip; they have no Lock toggle and no keys to select
(``message`` says so). The current row becomes the Document's ``active_channel``.

An object with a keyed orientation adds three rows "rotation.x/y/z" (its Euler curves in
degrees, ``rotation_item``), in the axis colours, with no Lock toggle: one rotation key is a key
of all three. They are not tracks (``keyed`` leaves them out; ``is_rotation`` says which).
"""

from __future__ import annotations

from collections.abc import Sequence

from PySide6.QtCore import QRectF, Qt, Signal
from PySide6.QtGui import QColor, QFont, QIcon, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QHeaderView, QTreeWidget, QTreeWidgetItem, QWidget

from app import theme
from app.document import Document
from app.theme import AXIS_COLORS, PANEL, TEXT, TEXT_DIM
from app.views.graph_editor.rotation_item import ROTATION_AXES, rotation_channel
from core.orientation import KeyedOrientation

__all__ = ["ChannelList", "track_colours"]

TrackKey = tuple[str, str]
SHOW, LOCK = 1, 2  # the check-box columns
_KEY_ROLE = Qt.ItemDataRole.UserRole
EXPRESSION_MARK = "ƒ "
"""What an expression channel's label starts with."""
_TOGGLE_WIDTH = 22  # pixels of a Show or Lock column: a check box and its margin


def track_colours(tracks: Sequence[TrackKey]) -> dict[TrackKey, str]:
    """Colour per (object, channel): each object's by ``app.theme.track_colours`` over its
    tracks in list order (the outliner's colours too)."""
    by_object: dict[str, list[str]] = {}
    for obj, channel in tracks:
        by_object.setdefault(obj, []).append(channel)
    return {
        (obj, channel): colour
        for obj, channels in by_object.items()
        for channel, colour in theme.track_colours(obj, channels).items()
    }


def channel_tip(key: TrackKey, count: int) -> str:
    """A row's tooltip: the track's name and key count."""
    return f"{key[0]}.{key[1]}: {count} key{'' if count == 1 else 's'}"


def rotation_keys(document: Document, obj: str) -> list[TrackKey]:
    """The rotation rows of obj: (obj, "rotation.x/y/z") if its orientation is keyed (and no
    track of its own has those names), else none."""
    target = document.scene_object(obj)
    if not isinstance(target.orientation, KeyedOrientation):
        return []
    names = [rotation_channel(axis) for axis in ROTATION_AXES]
    return [] if set(names) & set(target.channels) else [(obj, name) for name in names]


def expression_tip(key: TrackKey, text: str) -> str:
    """An expression row's tooltip: the channel and its expression."""
    return f"{key[0]}.{key[1]} = {text}\n(an expression channel: edit it in the inspector)"


def _swatch(colour: str) -> QIcon:
    pixmap = QPixmap(10, 10)
    pixmap.fill(QColor(colour))
    return QIcon(pixmap)


def _header_icon(kind: str) -> QIcon:
    """The Show (an eye) or Lock (a padlock) column's header, drawn: narrow columns leave the
    channel names the room."""
    pixmap = QPixmap(14, 14)
    pixmap.fill(Qt.GlobalColor.transparent)
    painter = QPainter(pixmap)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    painter.setPen(QPen(QColor(TEXT_DIM), 1.4))
    if kind == "show":
        painter.drawEllipse(QRectF(1.0, 3.5, 12.0, 7.0))
        painter.setBrush(QColor(TEXT_DIM))
        painter.drawEllipse(QRectF(5.0, 5.0, 4.0, 4.0))
    else:
        painter.drawArc(QRectF(4.0, 1.5, 6.0, 8.0), 0, 180 * 16)
        painter.setBrush(QColor(TEXT_DIM))
        painter.drawRect(QRectF(2.5, 6.0, 9.0, 6.5))
    painter.end()
    return QIcon(pixmap)


def _check(on: bool) -> Qt.CheckState:
    return Qt.CheckState.Checked if on else Qt.CheckState.Unchecked


class ChannelList(QTreeWidget):
    """The rows of the listed tracks with their Show and Lock toggles (module doc)."""

    visibilityChanged = Signal()
    """A Show toggle changed which tracks are hidden."""
    message = Signal(str)
    """Why something asked of a row was not done (a double-click on an expression row)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._hidden: set[TrackKey] = set()
        self._colours: dict[TrackKey, str] = {}
        self._expressions: set[TrackKey] = set()
        self._rotations: set[TrackKey] = set()
        self._filling = False
        self.setColumnCount(3)
        self.setHeaderLabels(["Channel", "", ""])
        head = self.headerItem()
        for column, kind, tip in ((SHOW, "show", "Show"), (LOCK, "lock", "Lock")):
            head.setIcon(column, _header_icon(kind))
            head.setToolTip(column, tip)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setRootIsDecorated(False)
        self.setSelectionMode(QTreeWidget.SelectionMode.ExtendedSelection)
        header = self.header()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setMinimumSectionSize(_TOGGLE_WIDTH)
        for column in (SHOW, LOCK):
            header.setSectionResizeMode(column, QHeaderView.ResizeMode.Fixed)
            header.resizeSection(column, _TOGGLE_WIDTH)
        header.setStretchLastSection(False)
        self.setToolTip(
            "Tracks of the selected objects: Show hides a curve, Lock protects it from edits.\n"
            "Double-click a channel to select all its keys; select channels for I (insert)."
        )
        self.setStyleSheet(
            f"QTreeWidget {{ background: {PANEL}; color: {TEXT}; }}"
            f"QHeaderView::section {{ background: {PANEL}; color: {TEXT_DIM}; border: none;"
            f" padding: 2px 4px; }}"
        )
        self.itemChanged.connect(self._toggled)
        self.itemDoubleClicked.connect(self._double_clicked)
        self.currentItemChanged.connect(self._current_changed)
        document.locksChanged.connect(self._follow_locks)

    # --- contents ------------------------------------------------------------------------------

    def fill(self, objects: Sequence[str]) -> None:
        """List every track of these objects, in order (hidden tracks stay hidden)."""
        document = self._document
        keys = [(name, ch) for name in objects for ch in document.scene_object(name).channels]
        self._colours = track_colours(keys)
        self._expressions = {
            key for key in keys if key[1] in document.scene_object(key[0]).expressions
        }
        rotations = [key for name in objects for key in rotation_keys(document, name)]
        self._rotations = set(rotations)
        keys += rotations
        for key in rotations:
            self._colours[key] = AXIS_COLORS[key[1][-1]]
        several = len(objects) > 1
        # A channel's name reads from its start; an "object.channel" label keeps both ends.
        mode = Qt.TextElideMode.ElideMiddle if several else Qt.TextElideMode.ElideRight
        self.setTextElideMode(mode)
        self._filling = True
        try:
            self.clear()
            for key in keys:
                obj, channel = key
                label = f"{obj}.{channel}" if several else channel
                expression = key in self._expressions
                row = QTreeWidgetItem([EXPRESSION_MARK + label if expression else label, "", ""])
                row.setData(0, _KEY_ROLE, key)
                row.setIcon(0, _swatch(self._colours[key]))
                row.setFlags(row.flags() | Qt.ItemFlag.ItemIsUserCheckable)
                row.setCheckState(SHOW, _check(key not in self._hidden))
                row.setToolTip(SHOW, "Show or hide this curve")
                if key in self._rotations:
                    row.setToolTip(0, self._rotation_tip(key))
                elif expression:
                    font = QFont(row.font(0))
                    font.setItalic(True)
                    row.setFont(0, font)
                    row.setToolTip(0, expression_tip(key, self._expression_text(key)))
                else:
                    row.setCheckState(LOCK, _check(document.is_locked(obj, channel)))
                    row.setToolTip(0, channel_tip(key, len(document.track(obj, channel))))
                    row.setToolTip(LOCK, "Lock: keys cannot be selected or edited")
                self.addTopLevelItem(row)
                if key == document.active_channel:
                    self.setCurrentItem(row)
        finally:
            self._filling = False

    def forget(self) -> None:
        """Show every track again (a new scene: the hidden names meant other tracks)."""
        self._hidden.clear()

    def listed(self) -> list[TrackKey]:
        """Every listed (object, channel), in list order (hidden ones too)."""
        return [key for _, key in self._rows()]

    def shown(self) -> list[TrackKey]:
        """The listed tracks whose Show toggle is on, in list order."""
        return [key for key in self.listed() if key not in self._hidden]

    def chosen(self) -> list[TrackKey]:
        """The tracks of the rows the user selected (what I inserts on), in list order."""
        picked = {id(row) for row in self.selectedItems()}
        return [key for row, key in self._rows() if id(row) in picked]

    def is_expression(self, key: TrackKey) -> bool:
        """Whether a listed row is an expression channel (drawn, not keyed)."""
        return key in self._expressions

    def keyed(self) -> list[TrackKey]:
        """The listed tracks that have keys (expression and rotation rows left out), in list
        order."""
        return [key for key in self.listed() if key not in self._expressions | self._rotations]

    def is_rotation(self, key: TrackKey) -> bool:
        """Whether a listed row is an Euler curve of a keyed rotation ("rotation.x" …)."""
        return key in self._rotations

    def rotation_rows(self) -> list[TrackKey]:
        """The listed rotation rows, in list order."""
        return [key for key in self.listed() if key in self._rotations]

    def _rotation_tip(self, key: TrackKey) -> str:
        document = self._document
        mode = document.scene_object(key[0]).orientation
        count = len(getattr(mode, "frames", ()))
        order = document.euler_order(key[0]).upper()
        return (
            f"{key[0]}.{key[1]}: {count} rotation key{'' if count == 1 else 's'} "
            f"(degrees, Euler order {order})\nKeys are quaternions: a key moves on all three curves"
        )

    def current(self) -> TrackKey | None:
        """The (object, channel) of the current row (the last clicked), or None."""
        row = self.currentItem()
        return None if row is None else row.data(0, _KEY_ROLE)

    def _expression_text(self, key: TrackKey) -> str:
        return self._document.scene_object(key[0]).expressions[key[1]].text

    def colour(self, key: TrackKey) -> str:
        """The colour of a listed track."""
        return self._colours[key]

    def is_hidden(self, key: TrackKey) -> bool:
        """Whether a track's Show toggle is off."""
        return key in self._hidden

    def row(self, key: TrackKey) -> QTreeWidgetItem | None:
        """The row of a listed track, or None."""
        for row, listed in self._rows():
            if listed == key:
                return row
        return None

    def set_shown(self, key: TrackKey, shown: bool) -> None:
        """Turn a listed track's Show toggle on or off, as a click on it does."""
        row = self.row(key)
        if row is None:
            raise ValueError(f"key: {key!r} is not listed")
        row.setCheckState(SHOW, _check(shown))

    def follow_key_count(self, key: TrackKey) -> None:
        """Bring a row's tooltip up to date with its track's key count."""
        row = self.row(key)
        if row is not None and key in self._rotations:
            row.setToolTip(0, self._rotation_tip(key))
        elif row is not None and key not in self._expressions:
            row.setToolTip(0, channel_tip(key, len(self._document.track(*key))))

    def needed_width(self) -> int:
        """The width that shows every label unelided, the toggles and a scroll bar."""
        header = self.header()
        return (
            self.sizeHintForColumn(0)
            + header.sectionSize(SHOW)
            + header.sectionSize(LOCK)
            + 2 * self.frameWidth()
            + self.verticalScrollBar().sizeHint().width()
        )

    # --- toggles -------------------------------------------------------------------------------

    def _rows(self) -> list[tuple[QTreeWidgetItem, TrackKey]]:
        rows = []
        for i in range(self.topLevelItemCount()):
            row = self.topLevelItem(i)
            if row is not None:
                rows.append((row, row.data(0, _KEY_ROLE)))
        return rows

    def _toggled(self, row: QTreeWidgetItem, column: int) -> None:
        if self._filling or column not in (SHOW, LOCK):
            return
        key: TrackKey = row.data(0, _KEY_ROLE)
        on = row.checkState(column) == Qt.CheckState.Checked
        if column == LOCK:
            self._document.set_locked(*key, on)
            return
        if on == (key not in self._hidden):
            return
        if on:
            self._hidden.discard(key)
        else:
            self._hidden.add(key)
        self.visibilityChanged.emit()

    def _follow_locks(self) -> None:
        """Every row's Lock toggle shows the document's lock (set from any view)."""
        document = self._document
        self._filling = True
        try:
            for row, (obj, channel) in self._rows():
                if (obj, channel) in self._expressions | self._rotations:
                    continue
                state = _check(document.is_locked(obj, channel))
                if row.checkState(LOCK) != state:
                    row.setCheckState(LOCK, state)
        finally:
            self._filling = False

    def _double_clicked(self, row: QTreeWidgetItem, column: int) -> None:
        key: TrackKey = row.data(0, _KEY_ROLE)
        if column == 0 and key in self._expressions:
            self.message.emit(
                f"{key[0]}.{key[1]} is an expression channel: it has no keys "
                "(Channel ▸ Convert to Keys bakes it)"
            )
            return
        if column == 0 and key in self._rotations:
            self.message.emit(
                f"{key[0]}.{key[1]} is a keyed rotation: click a diamond to select a key"
            )
            return
        if column != 0 or key in self._hidden or self._document.is_locked(*key):
            return
        count = len(self._document.track(*key))
        self._document.set_selected_keys({key: frozenset(range(count))})

    def _current_changed(self, row: QTreeWidgetItem | None, _previous: object) -> None:
        if self._filling or row is None:
            return
        key: TrackKey = row.data(0, _KEY_ROLE)
        if key not in self._rotations:
            self._document.set_active_channel(key)
