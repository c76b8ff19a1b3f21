"""The graph editor's channel list: a row per track of the selected objects, with its colour, a
Show toggle (view state, kept here) and a Lock toggle (the Document's locks, followed here).

Rows are labelled "object.channel" when more than one object is listed, just "channel"
otherwise. x/y/z rows are red/green/blue whichever object they belong to, every other track its
own colour. A Lock toggle calls ``Document.set_locked`` and every row follows
``locksChanged``, whichever view locked the track; a Show toggle emits ``visibilityChanged``.
A double-click on a shown, unlocked row selects all its keys.
"""

from __future__ import annotations

from collections.abc import Sequence

from PySide6.QtCore import QRectF, Qt, Signal
from PySide6.QtGui import QColor, QIcon, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QHeaderView, QTreeWidget, QTreeWidgetItem, QWidget

from app.document import Document
from app.theme import PANEL, TEXT, TEXT_DIM, channel_color

__all__ = ["ChannelList", "track_colours"]

TrackKey = tuple[str, str]
SHOW, LOCK = 1, 2  # the check-box columns
_KEY_ROLE = Qt.ItemDataRole.UserRole
_TOGGLE_WIDTH = 22  # pixels of a Show or Lock column: a check box and its margin


def track_colours(tracks: Sequence[TrackKey]) -> dict[TrackKey, str]:
    """Colour per (object, channel) in list order: every x/y/z red/green/blue (whichever object),
    each other track the next distinct colour, so two objects' "bank" curves differ."""
    colours: dict[TrackKey, str] = {}
    others = 0
    for key in tracks:
        if key in colours:
            continue
        colours[key] = channel_color(key[1], others)
        others += key[1] not in ("x", "y", "z")
    return colours


def channel_tip(key: TrackKey, count: int) -> str:
    """A row's tooltip: the track's name and key count."""
    return f"{key[0]}.{key[1]}: {count} key{'' if count == 1 else 's'}"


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

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._hidden: set[TrackKey] = set()
        self._colours: dict[TrackKey, str] = {}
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
        self.setTextElideMode(Qt.TextElideMode.ElideMiddle)  # keep ".channel"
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
        document.locksChanged.connect(self._follow_locks)

    # --- contents ------------------------------------------------------------------------------

    def fill(self, objects: Sequence[str]) -> None:
        """List every track of these objects, in order (hidden tracks stay hidden)."""
        document = self._document
        keys = [(name, ch) for name in objects for ch in document.scene_object(name).tracks]
        self._colours = track_colours(keys)
        several = len(objects) > 1
        self._filling = True
        try:
            self.clear()
            for key in keys:
                obj, channel = key
                row = QTreeWidgetItem([f"{obj}.{channel}" if several else channel, "", ""])
                row.setData(0, _KEY_ROLE, key)
                row.setIcon(0, _swatch(self._colours[key]))
                row.setFlags(row.flags() | Qt.ItemFlag.ItemIsUserCheckable)
                row.setCheckState(SHOW, _check(key not in self._hidden))
                row.setCheckState(LOCK, _check(document.is_locked(obj, channel)))
                row.setToolTip(0, channel_tip(key, len(document.track(obj, channel))))
                row.setToolTip(SHOW, "Show or hide this curve")
                row.setToolTip(LOCK, "Lock: keys cannot be selected or edited")
                self.addTopLevelItem(row)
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
        if row is not None:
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
                state = _check(document.is_locked(obj, channel))
                if row.checkState(LOCK) != state:
                    row.setCheckState(LOCK, state)
        finally:
            self._filling = False

    def _double_clicked(self, row: QTreeWidgetItem, column: int) -> None:
        key: TrackKey = row.data(0, _KEY_ROLE)
        if column != 0 or key in self._hidden or self._document.is_locked(*key):
            return
        count = len(self._document.track(*key))
        self._document.set_selected_keys({key: frozenset(range(count))})
