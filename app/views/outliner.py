"""The outliner: the scene's objects in their hierarchy, each with its path, timing, orientation
and tracks; selecting rows selects their objects (``Document.set_selected_objects``): a click
selects one, Ctrl+click adds or removes one, Shift+click a range; the row clicked last names the
active object (the one the single-object views show)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QItemSelectionModel, QSignalBlocker, Qt
from PySide6.QtGui import QBrush, QColor, QFont
from PySide6.QtWidgets import (
    QHeaderView,
    QLayout,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.changes import DocumentChange
from app.describe import describe_orientation, describe_path, describe_timing

if TYPE_CHECKING:
    from app.document import Document
    from core.scene import SceneObject

__all__ = ["Outliner"]

ROLE = Qt.ItemDataRole.UserRole
"""Item data: (kind, object name, channel or None); kind is object, path, timing, orientation or
track."""


def _frames_text(first: float, last: float) -> str:
    return f"{first:g}" if first == last else f"{first:g}–{last:g}"


def _track_details(track: Any) -> str:
    count = len(track)
    first, last = (float(f) for f in track.frame_range)
    return f"{count} key{'s' if count != 1 else ''} · {_frames_text(first, last)}"


class Outliner(QWidget):
    """A tree of the scene: objects (children under their parent, the camera last), and per
    object its path, timing, orientation and tracks with their key counts."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._objects: dict[str, QTreeWidgetItem] = {}
        self._tracks: dict[tuple[str, str], QTreeWidgetItem] = {}

        self.tree = QTreeWidget(self)
        self.tree.setObjectName("outlinerTree")
        self.tree.setColumnCount(2)
        self.tree.setHeaderLabels(["Name", "Details"])
        self.tree.setUniformRowHeights(True)
        # Opaque: a row whose text changes during a drag repaints without the dock behind it.
        self.tree.setAutoFillBackground(True)
        self.tree.viewport().setAutoFillBackground(True)
        self.tree.setIndentation(14)
        self.tree.setAlternatingRowColors(False)
        self.tree.setSelectionMode(QTreeWidget.SelectionMode.ExtendedSelection)
        self.tree.setToolTip(
            "Objects, their paths, timings and tracks: click one to select it,\n"
            "Ctrl+click to add or remove an object, Shift+click to select a range"
        )
        self.tree.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.tree.setTextElideMode(Qt.TextElideMode.ElideRight)
        header = self.tree.header()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        header.setStretchLastSection(True)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.tree)
        # No minimum-size hint pushed to a top-level window (the offscreen platform warns on it).
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)

        self.tree.itemSelectionChanged.connect(self._on_tree_selection)
        document.sceneReplaced.connect(self._rebuild)
        document.changed.connect(self._on_change)
        document.selectionChanged.connect(self._sync_selection)
        self._rebuild()

    # -- queries (tests and the window use them) -------------------------------------------------

    def object_item(self, name: str) -> QTreeWidgetItem | None:
        """The row of object ``name`` (None if the scene has no such object)."""
        return self._objects.get(name)

    def track_item(self, name: str, channel: str) -> QTreeWidgetItem | None:
        """The row of the track ``channel`` of object ``name``."""
        return self._tracks.get((name, channel))

    # -- building --------------------------------------------------------------------------------

    def _nodes(self) -> list[SceneObject]:
        scene = self._document.scene
        nodes = list(scene.objects.values())
        if scene.camera is not None:
            nodes.append(scene.camera)
        return nodes

    def _rebuild(self) -> None:
        with QSignalBlocker(self.tree):
            self.tree.clear()
            self._objects.clear()
            self._tracks.clear()
            nodes = self._nodes()
            for obj in nodes:
                item = QTreeWidgetItem()
                item.setData(0, ROLE, ("object", obj.name, None))
                self._objects[obj.name] = item
                self._fill_object(item, obj)
            for obj in nodes:
                item = self._objects[obj.name]
                parent = self._objects.get(obj.parent) if obj.parent else None
                if parent is not None:
                    parent.addChild(item)
                else:
                    self.tree.addTopLevelItem(item)
            self.tree.expandToDepth(0)
            for item in self._objects.values():
                item.setExpanded(True)
        self._sync_selection()

    def _fill_object(self, item: QTreeWidgetItem, obj: SceneObject) -> None:
        """(Re)make an object's own rows (path, timing, orientation, tracks); child objects stay.

        When the rows are the same kinds as shown (a path or timing edit), only texts that
        differ are set: a drag step then repaints one cell, not the tree."""
        camera = obj is self._document.scene.camera
        kind = f"camera · fov {obj.fov:g}°" if camera else "object"  # type: ignore[attr-defined]
        if obj.scale != 1.0:
            kind += f" · scale {obj.scale:g}"
        specs: list[tuple[str, str, str, str | None]] = []
        if obj.position is not None:
            motion = obj.position
            length = float(motion.length)
            specs.append(("path", "path", f"{describe_path(motion.path)} · {length:.4g}", None))
            specs.append(("timing", "timing", describe_timing(motion.timing), None))
        specs.append(("orientation", "orientation", describe_orientation(obj.orientation), None))
        specs += [("track", ch, _track_details(track), ch) for ch, track in obj.tracks.items()]
        children = [item.child(i) for i in range(item.childCount())]
        own = [row for row in children if row is not None and row.data(0, ROLE)[0] != "object"]
        shown = [(row.data(0, ROLE)[0], row.text(0), row.data(0, ROLE)[2]) for row in own]
        if item.text(0) == obj.name and shown == [(k, label, ch) for k, label, _, ch in specs]:
            _set_text(item, 1, kind)
            for row, (_, _, details, _) in zip(own, specs, strict=True):
                _set_text(row, 1, details)
                if row.toolTip(1) != details:
                    row.setToolTip(1, details)
            return
        for key in [k for k in self._tracks if k[0] == obj.name]:
            del self._tracks[key]
        for i in reversed(range(item.childCount())):
            child = item.child(i)
            if child is not None and child.data(0, ROLE)[0] != "object":
                item.takeChild(i)
        item.setText(0, obj.name)
        font = QFont(item.font(0))
        font.setBold(True)
        item.setFont(0, font)
        item.setText(1, kind)
        item.setToolTip(0, f"{obj.name}: click to select, Ctrl+click to add to the selection")
        rows: list[QTreeWidgetItem] = []
        index = 0
        for row_kind, label, details, channel in specs:
            row = self._row(row_kind, obj.name, label, details, channel)
            if row_kind == "track":
                assert channel is not None
                row.setForeground(0, QBrush(QColor(theme.channel_color(channel, index))))
                self._tracks[(obj.name, channel)] = row
                index += 1
            rows.append(row)
        item.insertChildren(0, rows)

    @staticmethod
    def _row(
        kind: str, name: str, label: str, details: str, channel: str | None = None
    ) -> QTreeWidgetItem:
        row = QTreeWidgetItem([label, details])
        row.setData(0, ROLE, (kind, name, channel))
        row.setForeground(1, QBrush(QColor(theme.TEXT_DIM)))
        row.setToolTip(1, details)
        return row

    # -- document signals ------------------------------------------------------------------------

    def _on_change(self, change: DocumentChange) -> None:
        """Follow an edit by its records (``app.changes``)."""
        change.dispatch(self._on_track_changed, self._on_object_changed)

    def _on_object_changed(self, name: str) -> None:
        item = self._objects.get(name)
        nodes = {obj.name: obj for obj in self._nodes()}
        obj = nodes.get(name)
        if item is None or obj is None or set(nodes) != set(self._objects):
            self._rebuild()
            return
        current = item.parent()
        current_parent = None if current is None else current.data(0, ROLE)[1]
        if current_parent != (obj.parent if obj.parent in self._objects else None):
            self._rebuild()
            return
        with QSignalBlocker(self.tree):
            self._fill_object(item, obj)
        self._sync_selection()

    def _on_track_changed(self, name: str, channel: str) -> None:
        row = self._tracks.get((name, channel))
        obj = {o.name: o for o in self._nodes()}.get(name)
        if row is None or obj is None or channel not in obj.tracks:
            self._on_object_changed(name)
            return
        details = _track_details(obj.tracks[channel])
        _set_text(row, 1, details)
        if row.toolTip(1) != details:
            row.setToolTip(1, details)

    def _tree_objects(self) -> list[str]:
        """The objects of the selected rows (a track or path row stands for its object), in
        tree order."""
        names: list[str] = []
        for item in self.tree.selectedItems():
            name = item.data(0, ROLE)[1]
            if name not in names:
                names.append(name)
        order = {name: i for i, name in enumerate(self._tree_order())}
        return sorted(names, key=lambda name: order.get(name, len(order)))

    def _tree_order(self) -> list[str]:
        names: list[str] = []

        def walk(item: QTreeWidgetItem | None) -> None:
            if item is None:
                return
            kind, name, _ = item.data(0, ROLE)
            if kind == "object":
                names.append(name)
            for i in range(item.childCount()):
                walk(item.child(i))

        for i in range(self.tree.topLevelItemCount()):
            walk(self.tree.topLevelItem(i))
        return names

    def _current_object(self) -> str | None:
        item = self.tree.currentItem()
        return None if item is None else item.data(0, ROLE)[1]

    def _sync_selection(self) -> None:
        document = self._document
        wanted = set(document.selected_objects)
        active = document.selected_object
        if set(self._tree_objects()) == wanted and (
            active is None or self._current_object() == active
        ):
            return
        with QSignalBlocker(self.tree):
            self.tree.clearSelection()
            for name in document.selected_objects:
                item = self._objects.get(name)
                if item is not None:
                    item.setSelected(True)
            item = self._objects.get(active) if active is not None else None
            if item is not None:
                # the current row marks the active object; NoUpdate keeps the selection as is
                self.tree.setCurrentItem(item, 0, QItemSelectionModel.SelectionFlag.NoUpdate)
                self.tree.scrollToItem(item)

    def _on_tree_selection(self) -> None:
        names = self._tree_objects()
        document = self._document
        current = self._current_object()
        active: str | None
        if current in names:
            active = current
        elif document.selected_object in names:
            active = document.selected_object
        else:
            active = names[-1] if names else None
        if (tuple(names), active) != (document.selected_objects, document.selected_object):
            document.set_selected_objects(names, active)


def _set_text(item: QTreeWidgetItem, column: int, text: str) -> None:
    """Set a cell's text only if it differs (an equal text would still repaint the row)."""
    if item.text(column) != text:
        item.setText(column, text)
