"""The outliner: the scene's objects in their hierarchy, each with its path, timing, orientation
and tracks; selecting rows selects their objects (``Document.set_selected_objects``): a click
selects one, Ctrl+click adds or removes one, Shift+click a range; the row clicked last names the
active object (the one the single-object views show).

It organises the scene too: F2 or a double-click renames an object (``Document.rename_object``;
a taken name is refused in the message line under the tree), dragging objects onto another
makes them its children, between rows places them there, onto empty space moves them to the top
(each keeping its world pose at the current frame: ``Document.move_objects``), and the
right-click menu adds, duplicates, deletes and renames."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QItemSelectionModel, QModelIndex, QPoint, QSignalBlocker, Qt
from PySide6.QtGui import QAction, QBrush, QColor, QDropEvent, QFont, QKeySequence
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHeaderView,
    QLabel,
    QLayout,
    QMenu,
    QMessageBox,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.changes import DocumentChange
from app.describe import describe_orientation, describe_path, describe_timing
from core.edits import MOTION_PARTS

if TYPE_CHECKING:
    from app.document import Document
    from core.scene import SceneObject

__all__ = ["Outliner", "ask_children"]

ROLE = Qt.ItemDataRole.UserRole
"""Item data: (kind, object name, channel or None); kind is object, path, timing, orientation,
track or expression."""


def _frames_text(first: float, last: float) -> str:
    return f"{first:g}" if first == last else f"{first:g}–{last:g}"


def _path_details(motion: Any) -> str:
    """A path row's details: its kind, points and length ("catmull-rom, 9 points · 141.3")."""
    return f"{describe_path(motion.path)} · {float(motion.length):.4g}"


def _track_details(track: Any) -> str:
    count = len(track)
    first, last = (float(f) for f in track.frame_range)
    return f"{count} key{'s' if count != 1 else ''} · {_frames_text(first, last)}"


def ask_children(parent: QWidget, names: list[str]) -> str | None:
    """Ask what to do with the children of objects about to be deleted: "delete" them too,
    "keep" them (re-parented, keeping their world pose), or None (cancel)."""
    box = QMessageBox(parent)
    box.setWindowTitle("Delete objects")
    shown = ", ".join(repr(n) for n in names)
    box.setText(f"{shown} {'has' if len(names) == 1 else 'have'} children. Delete them too?")
    delete = box.addButton("Delete children", QMessageBox.ButtonRole.DestructiveRole)
    keep = box.addButton("Keep children", QMessageBox.ButtonRole.AcceptRole)
    box.addButton(QMessageBox.StandardButton.Cancel)
    box.exec()
    clicked = box.clickedButton()
    return "delete" if clicked is delete else "keep" if clicked is keep else None


class _Tree(QTreeWidget):
    """The outliner's tree: a drop of object rows is handed to ``on_drop`` (the document moves
    the objects; the tree is rebuilt from the scene), never moved by Qt itself."""

    on_drop: Callable[[QTreeWidgetItem | None, str, list[str]], None] | None = None

    def edit(self, index: Any, trigger: Any = None, event: Any = None) -> bool:  # type: ignore[override]
        """Editing a row edits its name (column 0), whichever column was clicked."""
        if trigger is None:
            super().edit(index)  # the slot (it has no result)
            return False
        if index.isValid() and index.column() != 0:
            index = index.siblingAtColumn(0)
        return bool(super().edit(index, trigger, event))

    def dropEvent(self, event: QDropEvent) -> None:
        names = [
            item.data(0, ROLE)[1]
            for item in self.selectedItems()
            if item.data(0, ROLE)[0] == "object"
        ]
        target = self.itemAt(event.position().toPoint())
        where = "on"
        if target is not None:
            while target is not None and target.data(0, ROLE)[0] != "object":
                target = target.parent()  # a path or track row stands for its object
        if target is not None:
            rect = self.visualItemRect(target)
            y = event.position().y()
            if y < rect.top() + rect.height() / 4:
                where = "above"
            elif y > rect.bottom() - rect.height() / 4:
                where = "below"
        event.setDropAction(Qt.DropAction.IgnoreAction)
        event.accept()
        if names and self.on_drop is not None:
            self.on_drop(target, where, names)


class Outliner(QWidget):
    """A tree of the scene: objects (children under their parent, the camera last), and per
    object its path, timing, orientation and tracks with their key counts."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._objects: dict[str, QTreeWidgetItem] = {}
        self._tracks: dict[tuple[str, str], QTreeWidgetItem] = {}

        self.tree = _Tree(self)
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
            "Ctrl+click to add or remove an object, Shift+click to select a range;\n"
            "F2 or double-click renames, drag onto an object to parent, right-click for more"
        )
        self.tree.setEditTriggers(
            QAbstractItemView.EditTrigger.EditKeyPressed
            | QAbstractItemView.EditTrigger.DoubleClicked
        )
        self.tree.setDragEnabled(True)
        self.tree.setAcceptDrops(True)
        self.tree.setDropIndicatorShown(True)
        self.tree.setDragDropMode(QAbstractItemView.DragDropMode.InternalMove)
        self.tree.on_drop = self._dropped
        self.tree.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.tree.customContextMenuRequested.connect(self._show_menu)
        self.message = QLabel(self)
        self.message.setObjectName("outlinerMessage")
        self.message.setWordWrap(True)
        self.message.setStyleSheet(f"color: {theme.X_COLOR}; padding: 2px 4px;")
        self.message.hide()
        self.tree.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.tree.setTextElideMode(Qt.TextElideMode.ElideRight)
        header = self.tree.header()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        # The details take what the names leave (a stretched section, down to a few pixels) and
        # elide ("…") inside the view instead of running on, cut, under the scroll bar.
        header.setStretchLastSection(False)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Stretch)
        header.setMinimumSectionSize(12)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.tree)
        layout.addWidget(self.message)
        self.actions_by_name = self._make_actions()
        # No minimum-size hint pushed to a top-level window (the offscreen platform warns on it).
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)

        self.tree.itemSelectionChanged.connect(self._on_tree_selection)
        self.tree.itemChanged.connect(self._on_item_changed)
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

    # -- organising ------------------------------------------------------------------------------

    def _make_actions(self) -> dict[str, QAction]:
        """The right-click menu's actions (the window's menus have their own, named ones, and
        the window-wide keys; Delete here deletes objects, while the tree has the focus)."""
        specs: list[tuple[str, str, Callable[[], object], str | None]] = [
            ("add_object", "Add object", self.add_object, None),
            ("add_shape", "Add shape", self.add_shape, None),
            ("add_camera", "Add camera", self.add_camera, None),
            ("duplicate", "Duplicate", self.duplicate_selected, None),
            ("delete", "Delete", self.delete_selected, "Delete"),
            ("rename", "Rename…", self.rename_active, "F2"),
        ]
        out: dict[str, QAction] = {}
        for key, text, slot, shortcut in specs:
            action = QAction(text, self)
            if shortcut is not None:
                action.setShortcut(QKeySequence(shortcut))
                action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            action.triggered.connect(lambda _=False, slot=slot: slot())
            if key == "delete":  # Delete in the tree; F2 is the tree's own edit key
                self.tree.addAction(action)
            out[key] = action
        return out

    def context_menu(self) -> QMenu:
        """The right-click menu, with what applies to the selection enabled."""
        menu = QMenu(self)
        has_objects = bool(self._document.selected_objects)
        for key in ("add_object", "add_shape", "add_camera", None, "duplicate", "delete", "rename"):
            if key is None:
                menu.addSeparator()
                continue
            action = self.actions_by_name[key]
            if key in ("duplicate", "delete", "rename"):
                action.setEnabled(has_objects)
            if key == "add_camera":
                action.setEnabled(self._document.scene.camera is None)
            menu.addAction(action)
        return menu

    def _show_menu(self, at: QPoint) -> None:
        menu = self.context_menu()
        menu.exec(self.tree.viewport().mapToGlobal(at))
        menu.deleteLater()

    def show_message(self, text: str) -> None:
        """Say why something was refused, under the tree (empty: hide the line)."""
        self.message.setText(text)
        self.message.setToolTip(text)
        self.message.setVisible(bool(text))

    def _attempt(self, fn: Callable[[], object]) -> bool:
        """Run an organising edit; a refusal is shown in the message line."""
        try:
            fn()
        except ValueError as error:
            self.show_message(str(error).split(": ", 1)[-1])
            return False
        self.show_message("")
        return True

    def add_object(self) -> bool:
        """Add an object under the active object's parent (or at the top)."""
        document = self._document
        active = document.selected_object
        parent = None if active is None else document.scene_object(active).parent
        return self._attempt(lambda: document.add_object("object", parent))

    def add_shape(self) -> bool:
        """Add a shape object (a circle keyed at the current frame) beside the active object."""
        document = self._document
        active = document.selected_object
        parent = None if active is None else document.scene_object(active).parent
        return self._attempt(lambda: document.add_shape("shape", parent))

    def add_camera(self) -> bool:
        """Add the scene's camera (refused, visibly, if it has one)."""
        return self._attempt(self._document.add_camera)

    def duplicate_selected(self) -> bool:
        """Duplicate the selected objects with their animation."""
        names = list(self._document.selected_objects)
        return bool(names) and self._attempt(lambda: self._document.duplicate_objects(names))

    def delete_selected(self, children: str | None = None) -> bool:
        """Delete the selected objects; children None: ask what to do with their children if
        they have any (``ask_children``; cancel deletes nothing)."""
        document = self._document
        names = list(document.selected_objects)
        if not names:
            return False
        if children is None:
            parents = [n for n in names if any(o.parent == n for o in self._nodes())]
            children = ask_children(self, parents) if parents else "delete"
            if children is None:
                return False
        chosen = children
        return self._attempt(lambda: document.delete_objects(names, chosen))

    def rename_active(self) -> bool:
        """Open the name of the active object for editing (Enter renames, Esc keeps it)."""
        active = self._document.selected_object
        item = None if active is None else self._objects.get(active)
        if item is None:
            return False
        self.tree.setCurrentItem(item, 0, QItemSelectionModel.SelectionFlag.NoUpdate)
        self.tree.scrollToItem(item)
        self.tree.editItem(item, 0)
        return True

    def _on_item_changed(self, item: QTreeWidgetItem, column: int) -> None:
        kind, name, _ = item.data(0, ROLE)
        new = item.text(0)
        if kind != "object" or column != 0 or new == name:
            return
        if not self._attempt(lambda: self._document.rename_object(name, new.strip())):
            with QSignalBlocker(self.tree):
                item.setText(0, name)

    def _dropped(self, target: QTreeWidgetItem | None, where: str, names: list[str]) -> None:
        """Objects dropped on an object (its children now), beside one (its siblings, placed
        there in the scene's order) or on empty space (at the top, last)."""
        document = self._document
        order = [n for n in document.scene.objects if n not in names]
        if target is None:
            parent, index = None, len(order)
        else:
            name = target.data(0, ROLE)[1]
            if where == "on":
                parent, index = name, None
            else:
                parent = document.scene_object(name).parent
                index = order.index(name) if name in order else None
                if index is not None and where == "below":
                    index += 1
        self._attempt(lambda: document.move_objects(names, parent, index))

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
                item = self._objects[obj.name] = self._object_item(obj.name)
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

    @staticmethod
    def _object_item(name: str) -> QTreeWidgetItem:
        """An object's row, empty (``_fill_object`` fills it)."""
        item = QTreeWidgetItem()
        item.setData(0, ROLE, ("object", name, None))
        item.setFlags(
            Qt.ItemFlag.ItemIsSelectable
            | Qt.ItemFlag.ItemIsEnabled
            | Qt.ItemFlag.ItemIsEditable
            | Qt.ItemFlag.ItemIsDragEnabled
            | Qt.ItemFlag.ItemIsDropEnabled
        )
        return item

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
            specs.append(("path", "path", _path_details(obj.position), None))
            specs.append(("timing", "timing", describe_timing(obj.position.timing), None))
        specs.append(("orientation", "orientation", describe_orientation(obj.orientation), None))
        specs += [("track", ch, _track_details(track), ch) for ch, track in obj.tracks.items()]
        specs += [("expression", ch, f"= {e.text}", ch) for ch, e in obj.expressions.items()]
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
        colours = theme.track_colours(obj.name, obj.channels)  # tracks', then expressions'
        for row_kind, label, details, channel in specs:
            row = self._row(row_kind, obj.name, label, details, channel)
            if channel is not None:
                row.setForeground(0, QBrush(QColor(colours[channel])))
            if row_kind == "track":
                assert channel is not None
                self._tracks[(obj.name, channel)] = row
            rows.append(row)
        item.insertChildren(0, rows)

    @staticmethod
    def _row(
        kind: str, name: str, label: str, details: str, channel: str | None = None
    ) -> QTreeWidgetItem:
        row = QTreeWidgetItem([label, details])
        row.setData(0, ROLE, (kind, name, channel))
        row.setFlags(Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEnabled)
        row.setForeground(1, QBrush(QColor(theme.TEXT_DIM)))
        row.setToolTip(1, details)
        return row

    # -- document signals ------------------------------------------------------------------------

    def _on_change(self, change: DocumentChange) -> None:
        """Follow an edit by its records (``app.changes``)."""
        if change.structure is not None:
            self._restructure(change)  # objects came, went, or changed names, parents or order
            return
        change.dispatch(
            self._on_track_changed, lambda name: self._on_object_changed(name, change.parts(name))
        )

    def _restructure(self, change: DocumentChange) -> None:
        """Follow an organising edit row by row, as ``_rebuild`` would show it: the rows of
        objects removed go, those of objects added are made, renamed ones take their new
        names, the touched ones are filled again, and only the parents whose object rows are
        no longer in the scene's order (or under another parent) have them put in place."""
        edit = change.structure
        assert edit is not None
        nodes = {obj.name: obj for obj in self._nodes()}
        with QSignalBlocker(self.tree):
            renamed = {old: self._objects.pop(old) for old in edit.renamed if old in self._objects}
            for old, item in renamed.items():
                self._objects[edit.renamed[old]] = item
                item.setData(0, ROLE, ("object", edit.renamed[old], None))
            gone = [self._objects.pop(name) for name in edit.removed if name in self._objects]
            gone += [self._objects.pop(name) for name in set(self._objects) - set(nodes)]
            for item in gone:  # rows kept alive here until the children that stay are out
                for child in [item.child(i) for i in range(item.childCount())]:
                    if child is not None and self._name_of(child) in self._objects:
                        item.removeChild(child)
                _detach(self.tree, item)
            for key in [k for k in self._tracks if k[0] not in nodes or k[0] in renamed]:
                del self._tracks[key]
            for name, obj in nodes.items():
                row = self._objects.get(name)
                if row is None:
                    row = self._objects[name] = self._object_item(name)
                    self._fill_object(row, obj)
                elif name in change.objects or name in edit.objects:
                    self._fill_object(row, obj)
            self._place(nodes)
            self._settle_scroll()
        self._sync_selection()
        if self._document.selected_object is None:  # a tree built afresh has no current row
            with QSignalBlocker(self.tree):
                self.tree.selectionModel().setCurrentIndex(
                    QModelIndex(), QItemSelectionModel.SelectionFlag.NoUpdate
                )

    def _settle_scroll(self) -> None:
        """Scroll as a tree built afresh does: its first layout, with only the top-level rows
        expanded, holds the offset to that tree's end; nested rows open after it."""
        nested = [
            item
            for item in self._objects.values()
            if item.parent() is not None and item.childCount() and item.isExpanded()
        ]
        for item in nested:
            item.setExpanded(False)
        self.tree.executeDelayedItemsLayout()
        for item in nested:
            item.setExpanded(True)

    def _place(self, nodes: dict[str, SceneObject]) -> None:
        """Put object rows under their parents (the top level for none) in the scene's order,
        moving only the rows out of place (a duplicate's row goes in; the others stay)."""
        wanted: dict[str | None, list[str]] = {None: []}
        for name, obj in nodes.items():
            parent = obj.parent if obj.parent in self._objects else None
            wanted.setdefault(parent, []).append(name)
        shown: dict[str | None, list[str]] = {
            None: [
                self._name_of(self.tree.topLevelItem(i))
                for i in range(self.tree.topLevelItemCount())
            ]
        }
        for name, item in self._objects.items():
            shown[name] = [
                self._name_of(child)
                for child in (item.child(i) for i in range(item.childCount()))
                if child is not None and child.data(0, ROLE)[0] == "object"
            ]
        keys = [*wanted, *(key for key in shown if key not in wanted)]
        moved = [key for key in keys if wanted.get(key, []) != shown.get(key, [])]
        placed: list[QTreeWidgetItem] = []
        for key in moved:
            holder = None if key is None else self._objects[key]
            count = self.tree.topLevelItemCount() if holder is None else holder.childCount()
            own = 0  # an object's own rows (path, timing, tracks) come first
            while holder is not None and own < count:
                row = holder.child(own)
                if row is None or row.data(0, ROLE)[0] == "object":
                    break
                own += 1
            for index, name in enumerate(wanted.get(key, []), start=own):
                item = self._objects[name]
                there = self.tree.topLevelItem(index) if holder is None else holder.child(index)
                if there is item:
                    continue
                _detach(self.tree, item)  # from later in this row's list, or from elsewhere
                if holder is None:
                    self.tree.insertTopLevelItem(index, item)
                else:
                    holder.insertChild(index, item)
                placed.append(item)
        for item in placed:
            self._expand(item)

    def _expand(self, item: QTreeWidgetItem) -> None:
        """Expand an object row and the object rows under it (as ``_rebuild`` shows them)."""
        item.setExpanded(True)
        for i in range(item.childCount()):
            child = item.child(i)
            if child is not None and child.data(0, ROLE)[0] == "object":
                self._expand(child)

    @staticmethod
    def _name_of(item: QTreeWidgetItem | None) -> str:
        assert item is not None
        return str(item.data(0, ROLE)[1])

    def _on_object_changed(self, name: str, parts: frozenset[str] = frozenset()) -> None:
        if parts and parts <= MOTION_PARTS and self._refresh_motion_rows(name):
            return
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

    def _refresh_motion_rows(self, name: str) -> bool:
        """A path or timing edit (a drag step): the texts of the object's path and timing rows
        alone (as ``_fill_object`` makes them); False if it has no such rows to update."""
        item = self._objects.get(name)
        try:
            motion = self._document.scene.node(name).position
        except ValueError:  # gone: the full refresh rebuilds the tree
            return False
        if item is None or motion is None:
            return False
        rows: dict[str, QTreeWidgetItem] = {}
        for i in range(item.childCount()):
            row = item.child(i)
            if row is None:
                continue
            kind = row.data(0, ROLE)[0]
            if kind in ("path", "timing"):
                rows[kind] = row
            elif kind != "object":
                break  # the path and timing rows come first
        if len(rows) != 2:
            return False
        texts = {"path": _path_details(motion), "timing": describe_timing(motion.timing)}
        with QSignalBlocker(self.tree):
            for kind, row in rows.items():
                _set_text(row, 1, texts[kind])
                if row.toolTip(1) != texts[kind]:
                    row.setToolTip(1, texts[kind])
        self._sync_selection()
        return True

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

    def _selected_rows_objects(self) -> set[str]:
        """The objects of the selected rows (a track or path row stands for its object)."""
        return {item.data(0, ROLE)[1] for item in self.tree.selectedItems()}

    def _tree_objects(self) -> list[str]:
        """The objects of the selected rows (``_selected_rows_objects``), in tree order."""
        names: list[str] = []
        for item in self.tree.selectedItems():
            name = item.data(0, ROLE)[1]
            if name not in names:
                names.append(name)
        if len(names) < 2:
            return names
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
        if self._selected_rows_objects() == wanted and (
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


def _detach(tree: QTreeWidget, item: QTreeWidgetItem) -> None:
    """Take a row out of wherever it is (under a row, at the tree's top level, or nowhere)."""
    parent = item.parent()
    if parent is not None:
        parent.removeChild(item)
        return
    index = tree.indexOfTopLevelItem(item)
    if index >= 0:
        tree.takeTopLevelItem(index)


def _set_text(item: QTreeWidgetItem, column: int, text: str) -> None:
    """Set a cell's text only if it differs (an equal text would still repaint the row)."""
    if item.text(column) != text:
        item.setText(column, text)
