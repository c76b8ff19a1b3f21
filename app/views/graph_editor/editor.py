"""The graph editor: the selected objects' tracks as curves of value over frame, edited by mouse.

Frames run along x and values along y. A channel list beside the plot shows the tracks of every
selected object (``Document.selected_objects``), labelled "object.channel" when more than one
object is selected (just "channel" otherwise), each with visibility and lock toggles; x/y/z
curves are red/green/blue whichever object they belong to, every other track its own colour.
Keys of all shown tracks are picked, box-selected, dragged (one undo step across objects),
deleted, copied and pasted alike. Every edit goes through the Document: what a click or drag
means is decided, Qt-free, in ``gestures`` (live edits for drags, on the one drag helper); this
widget turns Qt's events into its plain input. The editor keeps view state only: which tracks
(object, channel) are hidden or locked, the zoom, the key clipboard.

Mouse (Blender's graph editor): left-click a key selects it (Shift adds, Ctrl toggles), a drag on a
key moves the selected keys (snapped to whole frames, Ctrl frees, Shift locks to the axis the drag
starts along), a drag on a selected key's handle moves it, a drag on empty space box-selects, a
double-click on a curve inserts a key there; wheel zooms, middle or right drag pans; the
current-frame line can be dragged to scrub. Keys: I insert at the current frame, Delete, T
interpolation, V tangent mode, Home frame all, F frame selection, Ctrl+C/Ctrl+V copy and paste at
the current frame, Esc cancels a drag.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import (
    QAction,
    QBrush,
    QColor,
    QCursor,
    QIcon,
    QKeySequence,
    QPainter,
    QPainterPath,
    QPen,
    QPixmap,
)
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsRectItem,
    QHBoxLayout,
    QHeaderView,
    QLayout,
    QMenu,
    QSplitter,
    QTreeWidget,
    QTreeWidgetItem,
    QWidget,
)

from app.changes import DocumentChange
from app.describe import interpolation_label, tangent_label
from app.theme import ACCENT, BACKGROUND, GRID, PANEL, SELECTION, TEXT, TEXT_DIM, channel_color
from app.views._plot_items import skip_hover_while_dragging
from app.views.drag import Modifiers
from app.views.graph_editor.gestures import Gestures, Hit
from app.views.graph_editor.items import TrackItem
from core.easing import EASING_FAMILIES, ease_value, resolve_easing
from core.edits import TrackEdit
from core.track import INTERPOLATIONS, TANGENT_MODES

__all__ = ["GraphEditor"]

TrackKey = tuple[str, str]  # (object name, channel)
Selection = dict[TrackKey, frozenset[int]]
_CURVE_PICK_PIXELS = 8.0  # a double-click this close (vertically) to a curve inserts on it
_LIST_WIDTH = 170  # the channel list's starting width, pixels
_LIST_MAX_SHARE = 0.4  # the list widens for long "object.channel" labels up to this share


class _GraphViewBox(pg.ViewBox):
    """A ViewBox whose left-button gestures belong to the editor; middle and right drag pan."""

    def __init__(self, editor: GraphEditor) -> None:
        super().__init__(enableMenu=False)
        self._editor = editor

    def mouseClickEvent(self, ev) -> None:
        if ev.button() == Qt.MouseButton.LeftButton:
            ev.accept()
            self._editor._click(ev)
        else:
            ev.accept()

    def mouseDragEvent(self, ev, axis=None) -> None:
        if ev.button() == Qt.MouseButton.LeftButton:
            ev.accept()
            self._editor._drag_event(ev)
            return
        ev.accept()
        delta = ev.pos() - ev.lastPos()
        inverse = self.childGroup.transform().inverted()[0]
        shift = inverse.map(-delta) - inverse.map(QPointF(0.0, 0.0))
        self._resetTarget()
        self.translateBy(x=shift.x(), y=shift.y())
        self.sigRangeChangedManually.emit(self.state["mouseEnabled"])


class _FrameLine(pg.InfiniteLine):
    """The current-frame line: dragging it scrubs, unless a key or handle is under the mouse."""

    def __init__(self, editor: GraphEditor) -> None:
        pen = pg.mkPen(ACCENT, width=1)
        super().__init__(pos=0.0, angle=90, movable=True, pen=pen, hoverPen=pg.mkPen("#8fb8ff"))
        self._editor = editor
        self.setZValue(5)
        self.setToolTip("Current frame: drag to scrub")
        self.label = pg.InfLineLabel(
            self, text="{value:.0f}", position=0.97, color=ACCENT, anchors=[(0, 0.5), (0, 0.5)]
        )

    def hoverEvent(self, ev) -> None:
        if not ev.isExit() and self._editor._hit(ev.scenePos()) is not None:
            self.setMouseHover(False)
            return
        super().hoverEvent(ev)

    def mouseDragEvent(self, ev) -> None:
        if ev.isStart() and self._editor._hit(ev.buttonDownScenePos()) is not None:
            ev.ignore()
            return
        super().mouseDragEvent(ev)


class GraphEditor(QWidget):
    """Curves of the selected objects' tracks over frames, with key and handle editing."""

    channelsChanged = Signal()
    """The channel list was rebuilt (other objects selected, tracks added or removed)."""

    def __init__(self, document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self._objects: tuple[str, ...] = ()
        self._items: dict[TrackKey, TrackItem] = {}
        self._hidden: set[TrackKey] = set()
        self._locked: set[TrackKey] = set()
        self._gestures = Gestures(document, self)
        self._clipboard: dict[TrackKey, tuple[object, float]] = {}
        self._filling = False
        self._list_sized_by_user = False

        self.channel_list = QTreeWidget(self)
        self.channel_list.setColumnCount(3)
        self.channel_list.setHeaderLabels(["Channel", "Show", "Lock"])
        self.channel_list.setRootIsDecorated(False)
        self.channel_list.setSelectionMode(QTreeWidget.SelectionMode.ExtendedSelection)
        self.channel_list.setTextElideMode(Qt.TextElideMode.ElideMiddle)  # keep ".channel"
        header = self.channel_list.header()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(2, QHeaderView.ResizeMode.ResizeToContents)
        header.setStretchLastSection(False)
        self.channel_list.setToolTip(
            "Tracks of the selected objects: Show hides a curve, Lock protects it from edits.\n"
            "Double-click a channel to select all its keys; select channels for I (insert)."
        )
        self.channel_list.itemChanged.connect(self._channel_toggled)
        self.channel_list.itemDoubleClicked.connect(self._channel_double_clicked)

        self.view_box = _GraphViewBox(self)
        self.plot = pg.PlotWidget(viewBox=self.view_box, background=BACKGROUND)
        skip_hover_while_dragging(self.plot.scene())
        self.plot_item = self.plot.getPlotItem()
        self.plot_item.setMenuEnabled(False)
        self.plot_item.hideButtons()
        self.plot_item.showGrid(x=True, y=True, alpha=0.18)
        for name in ("bottom", "left"):
            axis = self.plot_item.getAxis(name)
            axis.setPen(pg.mkPen(GRID))
            axis.setTextPen(pg.mkPen(TEXT_DIM))
            # The axis and its grid lines, kept as a picture until the range changes.
            axis.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        self.plot_item.setLabel("bottom", "frame", color=TEXT_DIM)
        self.view_box.disableAutoRange()
        self.view_box.sigResized.connect(self._view_resized)
        self.view_box.setRange(xRange=(0.0, 100.0), yRange=(-1.0, 1.0), padding=0.0)
        self.plot.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.plot.installEventFilter(self)
        self.plot.viewport().installEventFilter(self)

        self.frame_line = _FrameLine(self)
        self.frame_line.sigDragged.connect(self._frame_line_dragged)
        self.view_box.addItem(self.frame_line, ignoreBounds=True)
        self._box = QGraphicsRectItem()
        self._box.setPen(pg.mkPen(SELECTION, width=1, style=Qt.PenStyle.DashLine))
        box_fill = QColor(SELECTION)
        box_fill.setAlpha(30)
        self._box.setBrush(QBrush(box_fill))
        self._box.setZValue(1e9)
        self._box.hide()
        self.view_box.addItem(self._box, ignoreBounds=True)
        self._box.setParentItem(self.view_box)

        splitter = QSplitter(Qt.Orientation.Horizontal, self)
        splitter.addWidget(self.channel_list)
        splitter.addWidget(self.plot)
        splitter.setStretchFactor(0, 0)
        splitter.setStretchFactor(1, 1)
        splitter.setSizes([_LIST_WIDTH, 600])
        self.splitter = splitter
        splitter.splitterMoved.connect(self._splitter_moved)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        # No minimum size pushed to a top-level window (offscreen Qt warns it cannot propagate it).
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)
        layout.addWidget(splitter)
        self.channel_list.setStyleSheet(
            f"QTreeWidget {{ background: {PANEL}; color: {TEXT}; }}"
            f"QHeaderView::section {{ background: {PANEL}; color: {TEXT_DIM}; border: none;"
            f" padding: 2px 4px; }}"
        )

        self._build_actions()
        self.interpolation_menu = self._build_interpolation_menu()
        self.tangent_menu = self._build_tangent_menu()
        self.plot.setToolTip(self._shortcut_help())

        document.sceneReplaced.connect(self._scene_replaced)
        document.changed.connect(self._on_change)
        document.selectionChanged.connect(self._selection_changed)
        document.currentFrameChanged.connect(self._current_frame_changed)
        self._rebuild()
        self._current_frame_changed(document.current_frame)
        self.frame_all()

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._fit_channel_list()

    def showEvent(self, event) -> None:
        super().showEvent(event)
        self._fit_channel_list()

    # --- public view API -----------------------------------------------------------------------

    @property
    def object_names(self) -> tuple[str, ...]:
        """The objects whose tracks are listed (the document's selected objects), in order."""
        return self._objects

    @property
    def object_name(self) -> str | None:
        """The active object (the document's selected object) if its tracks are listed."""
        active = self.document.selected_object
        return active if active in self._objects else None

    def _key(self, channel: str, obj: str | None) -> TrackKey | None:
        """(object, channel) of a listed object: obj, or the active object if obj is None."""
        name = self.object_name if obj is None else obj
        return None if name is None else (name, channel)

    def track_item(self, channel: str, obj: str | None = None) -> TrackItem | None:
        """The item drawing obj's channel (obj None: the active object's), or None if that track
        is hidden or not listed."""
        key = self._key(channel, obj)
        return None if key is None else self._items.get(key)

    def listed_tracks(self) -> list[TrackKey]:
        """Every (object, channel) in the channel list, in list order (hidden ones too)."""
        return [
            self.channel_list.topLevelItem(i).data(0, Qt.ItemDataRole.UserRole)
            for i in range(self.channel_list.topLevelItemCount())
        ]

    def visible_tracks(self) -> list[TrackKey]:
        """Shown (object, channel) tracks, in list order."""
        return list(self._items)

    def visible_channels(self) -> list[str]:
        """The channel names of the shown tracks, in list order (``visible_tracks`` says whose)."""
        return [channel for _, channel in self._items]

    def set_channel_visible(self, channel: str, visible: bool, obj: str | None = None) -> None:
        """Show or hide obj's channel curve (obj None: the active object's); hidden keys cannot
        be picked or edited."""
        self._set_flag(channel, obj, 1, visible)

    def set_channel_locked(self, channel: str, locked: bool, obj: str | None = None) -> None:
        """Lock or unlock obj's channel (obj None: the active object's); a locked track's keys
        cannot be selected or edited."""
        self._set_flag(channel, obj, 2, locked)

    def is_locked(self, channel: str, obj: str | None = None) -> bool:
        """Whether obj's channel (obj None: the active object's) is locked."""
        key = self._key(channel, obj)
        return key is not None and key in self._locked

    def view_to_scene(self, frame: float, value: float) -> QPointF:
        """Scene position (= plot viewport pixels) of a (frame, value) point."""
        return self.view_box.mapViewToScene(QPointF(frame, value))

    def view_to_widget(self, frame: float, value: float):
        """Viewport pixel (QPoint) of a (frame, value) point, for mouse events."""
        return self.plot.mapFromScene(self.view_to_scene(frame, value))

    def frame_all(self) -> None:
        """Fit the view to every shown key, its handles and the curve between (Home)."""
        self._frame_bounds(self._bounds(None))

    def frame_selection(self) -> None:
        """Fit the view to the selected keys and their handles (F); all keys if none selected."""
        bounds = self._bounds(self._shown_selection())
        self._frame_bounds(bounds if bounds is not None else self._bounds(None))

    # --- actions and shortcuts -----------------------------------------------------------------

    def _build_actions(self) -> None:
        specs: list[tuple[str, str, str, Callable[[], None]]] = [
            ("insert", "Insert key", "I", self.insert_at_current_frame),
            ("delete", "Delete keys", "Delete", self.delete_selected),
            ("interpolation", "Interpolation…", "T", self.show_interpolation_menu),
            ("tangent", "Tangent mode…", "V", self.show_tangent_menu),
            ("frame_all", "Frame all", "Home", self.frame_all),
            ("frame_selection", "Frame selection", "F", self.frame_selection),
            ("copy", "Copy keys", "Ctrl+C", self.copy_selected),
            ("paste", "Paste keys", "Ctrl+V", self.paste_at_current_frame),
            ("cancel", "Cancel drag", "Esc", self.cancel_drag),
        ]
        self.actions_by_name: dict[str, QAction] = {}
        self._keymap: dict[int, QAction] = {}
        for name, text, keys, slot in specs:
            action = QAction(text, self)
            sequence = QKeySequence(keys)
            action.setToolTip(
                f"{text} ({sequence.toString(QKeySequence.SequenceFormat.NativeText)})"
            )
            action.setShortcut(sequence)
            action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)
            action.triggered.connect(slot)
            self.actions_by_name[name] = action
            self._keymap[sequence[0].toCombined()] = action
        # Backspace deletes too (macOS keyboards have no Delete key).
        self._keymap[QKeySequence("Backspace")[0].toCombined()] = self.actions_by_name["delete"]

    def _shortcut_help(self) -> str:
        lines = [
            "Click: select key (Shift adds, Ctrl toggles) · drag empty space: box select",
            "Drag keys: snapped to frames (Ctrl frees, Shift locks axis) · Esc cancels",
            "Double-click curve: insert key · wheel: zoom · middle/right drag: pan",
        ]
        lines += [action.toolTip() for action in self.actions_by_name.values()]
        return "\n".join(lines)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        kind = event.type()
        if kind in (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress):
            combined = event.keyCombination().toCombined()
            action = self._keymap.get(combined)
            if action is not None:
                event.accept()
                if kind == QEvent.Type.KeyPress:
                    action.trigger()
                return True
        return super().eventFilter(watched, event)

    def _build_interpolation_menu(self) -> QMenu:
        menu = QMenu("Interpolation", self)
        menu.setToolTipsVisible(True)
        for name in ("constant", "linear", "bezier"):
            label = interpolation_label(name)
            self._menu_action(menu, name, label, interpolation_icon(name), self._set_interpolation)
        menu.addSection("Easing")
        for family in EASING_FAMILIES:
            sub = menu.addMenu(interpolation_icon(f"{family}-in-out"), family.capitalize())
            for direction in ("in", "out", "in-out"):
                name = f"{family}-{direction}"
                self._menu_action(
                    sub,
                    name,
                    interpolation_label(name),
                    interpolation_icon(name),
                    self._set_interpolation,
                )
        return menu

    def _build_tangent_menu(self) -> QMenu:
        menu = QMenu("Tangent mode", self)
        for mode in TANGENT_MODES:
            self._menu_action(menu, mode, tangent_label(mode), QIcon(), self._set_tangent)
        return menu

    def _menu_action(self, menu: QMenu, name: str, text: str, icon: QIcon, slot) -> QAction:
        action = menu.addAction(icon, text)
        action.setData(name)
        action.setObjectName(name)
        action.triggered.connect(lambda _checked=False, value=name: slot(value))
        return action

    def menu_action(self, menu: QMenu, name: str) -> QAction:
        """The action of a menu (or one of its submenus) that applies ``name``."""
        for action in menu.actions():
            if action.data() == name:
                return action
            sub = action.menu()
            if sub is not None:
                for inner in sub.actions():
                    if inner.data() == name:
                        return inner
        raise KeyError(name)

    def show_interpolation_menu(self) -> None:
        """Pop up the interpolation menu at the mouse (T)."""
        if self._editable_selection():
            self.interpolation_menu.popup(QCursor.pos())

    def show_tangent_menu(self) -> None:
        """Pop up the tangent-mode menu at the mouse (V)."""
        if self._editable_selection():
            self.tangent_menu.popup(QCursor.pos())

    # --- one-shot edits ------------------------------------------------------------------------

    def _set_interpolation(self, name: str) -> None:
        if name not in INTERPOLATIONS:
            raise ValueError(f"name: expected one of {', '.join(INTERPOLATIONS)}, got {name!r}")
        selection = self._editable_selection()
        if selection:
            self.document.set_interpolation(selection, name)

    def _set_tangent(self, mode: str) -> None:
        selection = self._editable_selection()
        if selection:
            self.document.set_tangent(selection, mode)

    def delete_selected(self) -> None:
        """Delete the selected keys of shown, unlocked channels (a track keeps its last key)."""
        selection = {}
        for (obj, channel), keys in self._editable_selection().items():
            if len(keys) < len(self.document.track(obj, channel)):
                selection[(obj, channel)] = keys
        if selection:
            self.document.delete_keys(selection)

    def insert_at_current_frame(self) -> None:
        """Insert a key at the current frame on the tracks chosen in the list (else all shown)."""
        chosen = [
            item.data(0, Qt.ItemDataRole.UserRole) for item in self.channel_list.selectedItems()
        ]
        keys = [k for k in (chosen or list(self._items)) if k in self._items]
        keys = [k for k in keys if k not in self._locked]
        frame = float(self.document.current_frame)
        self._insert(keys, frame)

    def _insert(self, keys: list[TrackKey], frame: float) -> None:
        if keys:
            self.document.insert_keys(keys, frame)

    def copy_selected(self) -> None:
        """Copy the selected keys of shown tracks (frames relative to the earliest)."""
        copied: dict[TrackKey, tuple[object, float]] = {}
        for (obj, channel), keys in self._shown_selection().items():
            track = self.document.track(obj, channel)
            rows = sorted(keys)
            copied[(obj, channel)] = (track.copy_keys(rows), float(track.frames[rows[0]]))
        if copied:
            self._clipboard = copied

    def _paste_targets(self) -> dict[TrackKey, tuple[object, float]]:
        """Where copied keys go: back into their own tracks if those are shown; keys copied from
        one object that is not shown go into the same-named channels of every shown object."""
        listed = set(self.listed_tracks())
        sources = {obj for obj, _ in self._clipboard}
        targets: dict[TrackKey, tuple[object, float]] = {}
        for (obj, channel), copied in self._clipboard.items():
            if obj in self._objects:
                keys = [(obj, channel)]
            elif len(sources) == 1:
                keys = [(o, channel) for o in self._objects]
            else:
                keys = []
            for key in keys:
                if key in listed and key not in self._locked:
                    targets[key] = copied
        return targets

    def paste_at_current_frame(self) -> None:
        """Paste copied keys with the earliest at the current frame (see ``_paste_targets``)."""
        targets = self._paste_targets()
        if not targets:
            return
        first = min(start for _, start in targets.values())
        frame = float(self.document.current_frame)
        self.document.paste(
            {
                key: (clipboard, frame + (start - first))
                for key, (clipboard, start) in targets.items()
            }
        )

    # --- document signals ----------------------------------------------------------------------

    def _scene_replaced(self) -> None:
        self.cancel_drag()
        self._hidden.clear()
        self._locked.clear()
        self._rebuild()
        self.frame_all()

    def _on_change(self, change: DocumentChange) -> None:
        """Follow a change by its records (``app.changes``)."""
        if not change.redraws:
            return
        reshaped = [name for name in change.reshaped() if name in self._objects]
        if any("channels" in change.parts(name) for name in reshaped):
            self._rebuild()
            return
        document = self.document
        for name, channel, record in change.key_edits():
            key = (name, channel)
            item = self._items.get(key)
            if item is not None:
                item.follow(record, document.track(name, channel))
            if record.count != record.old_count and name in self._objects:
                self._follow_key_count(key)
        for name in reshaped:
            # A path, timing or object restore leaves the keys as they were (the records say
            # so) but may put new Track objects in place: draw the live ones.
            for (obj, channel), item in self._items.items():
                if obj == name and change.track(obj, channel) is None:
                    item.follow(TrackEdit.unchanged(len(item.track)), document.track(obj, channel))

    def _follow_key_count(self, key: TrackKey) -> None:
        """Bring a row's tooltip up to date with its track's key count."""
        for i in range(self.channel_list.topLevelItemCount()):
            row = self.channel_list.topLevelItem(i)
            if row.data(0, Qt.ItemDataRole.UserRole) == key:
                row.setToolTip(0, _channel_tip(key, self.document.track(*key)))

    def _selection_changed(self) -> None:
        if self._selected_objects() != self._objects:
            self.cancel_drag()
            self._rebuild()
            self.frame_all()
            return
        selected = self.document.selected_keys
        for key, item in self._items.items():
            item.set_selected(selected.get(key, frozenset()))

    def _current_frame_changed(self, frame: float) -> None:
        if not self.frame_line.moving:
            self.frame_line.setValue(float(frame))

    def _view_resized(self) -> None:
        for item in self._items.values():
            item.resample()

    def _frame_line_dragged(self) -> None:
        frame = float(round(self.frame_line.value()))
        self.frame_line.setValue(frame)
        if frame != self.document.current_frame:
            self.document.set_current_frame(frame)

    # --- channel list --------------------------------------------------------------------------

    def _selected_objects(self) -> tuple[str, ...]:
        return tuple(n for n in self.document.selected_objects if self._exists(n))

    def _rebuild(self) -> None:
        """Rebuild the channel list and the curve items for the document's selected objects."""
        for item in self._items.values():
            self.view_box.removeItem(item)
        self._items.clear()
        self._objects = self._selected_objects()
        tracks = {name: self.document.scene_object(name).tracks for name in self._objects}
        keys = [(name, channel) for name in self._objects for channel in tracks[name]]
        colours = track_colours(keys)
        several = len(self._objects) > 1
        self._filling = True
        self.channel_list.clear()
        selected = self.document.selected_keys
        for key in keys:
            obj, channel = key
            track = tracks[obj][channel]
            label = f"{obj}.{channel}" if several else channel
            row = QTreeWidgetItem([label, "", ""])
            row.setData(0, Qt.ItemDataRole.UserRole, key)
            row.setIcon(0, _swatch(colours[key]))
            row.setFlags(row.flags() | Qt.ItemFlag.ItemIsUserCheckable)
            shown = key not in self._hidden
            row.setCheckState(1, Qt.CheckState.Checked if shown else Qt.CheckState.Unchecked)
            locked = key in self._locked
            row.setCheckState(2, Qt.CheckState.Checked if locked else Qt.CheckState.Unchecked)
            row.setToolTip(0, _channel_tip(key, track))
            row.setToolTip(1, "Show or hide this curve")
            row.setToolTip(2, "Lock: keys cannot be selected or edited")
            self.channel_list.addTopLevelItem(row)
            if shown:
                self._items[key] = self._make_item(key, track, colours[key], selected)
        self._filling = False
        self._fit_channel_list()
        self.channelsChanged.emit()

    def _fit_channel_list(self) -> None:
        """Size the channel list to its labels: at least _LIST_WIDTH, wider for long labels up
        to _LIST_MAX_SHARE of the editor (the plot keeps the rest). Once the user drags the
        splitter, the width is theirs."""
        if self._list_sized_by_user or not self.isVisible():
            return
        sizes = self.splitter.sizes()
        total = sum(sizes)
        tree = self.channel_list
        if total <= 0 or tree.topLevelItemCount() == 0:
            return
        header = tree.header()
        needed = (
            tree.sizeHintForColumn(0)
            + header.sectionSize(1)
            + header.sectionSize(2)
            + 2 * tree.frameWidth()
            + tree.verticalScrollBar().sizeHint().width()
        )
        width = max(_LIST_WIDTH, min(needed, int(_LIST_MAX_SHARE * total)))
        if width != sizes[0] and width < total:
            self.splitter.setSizes([width, total - width])

    def _splitter_moved(self) -> None:
        self._list_sized_by_user = True

    def _make_item(self, key: TrackKey, track, colour: str, selected: Selection) -> TrackItem:
        item = TrackItem(track, colour)
        item.set_locked(key in self._locked)
        item.setZValue(10)
        self.view_box.addItem(item, ignoreBounds=True)
        item.resample()
        item.set_selected(selected.get(key, frozenset()))
        return item

    def _sync_items(self) -> None:
        """Make the curves follow the rows' Show and Lock flags, leaving the list as it is (a
        toggle arrives inside the list's own mouse handling, which must not lose its rows)."""
        listed = self.listed_tracks()
        colours = track_colours(listed)
        selected = self.document.selected_keys
        items: dict[TrackKey, TrackItem] = {}
        for key in listed:
            item = self._items.pop(key, None)
            if key in self._hidden:
                if item is not None:
                    self.view_box.removeItem(item)
                continue
            if item is None:
                track = self.document.track(*key)
                item = self._make_item(key, track, colours[key], selected)
            item.set_locked(key in self._locked)
            items[key] = item
        for item in self._items.values():
            self.view_box.removeItem(item)
        self._items = items

    def _exists(self, name: str) -> bool:
        try:
            self.document.scene_object(name)
        except ValueError:
            return False
        return True

    def _set_flag(self, channel: str, obj: str | None, column: int, on: bool) -> None:
        key = self._key(channel, obj)
        for i in range(self.channel_list.topLevelItemCount()):
            row = self.channel_list.topLevelItem(i)
            if key is not None and row.data(0, Qt.ItemDataRole.UserRole) == key:
                row.setCheckState(column, Qt.CheckState.Checked if on else Qt.CheckState.Unchecked)
                return
        whose = "the active object" if obj is None else repr(obj)
        raise ValueError(f"channel: {channel!r} is not a listed track of {whose}")

    def _channel_toggled(self, row: QTreeWidgetItem, column: int) -> None:
        if self._filling or column not in (1, 2):
            return
        key = row.data(0, Qt.ItemDataRole.UserRole)
        checked = row.checkState(column) == Qt.CheckState.Checked
        flags = self._hidden if column == 1 else self._locked
        present = key in flags
        if column == 1:
            checked = not checked  # the set holds hidden tracks
        if checked == present:
            return
        if checked:
            flags.add(key)
        else:
            flags.discard(key)
        self.cancel_drag()
        self._sync_items()

    def _channel_double_clicked(self, row: QTreeWidgetItem, column: int) -> None:
        key = row.data(0, Qt.ItemDataRole.UserRole)
        if column != 0 or key not in self._items or key in self._locked:
            return
        count = len(self._items[key].track)
        self.document.set_selected_keys({key: frozenset(range(count))})

    # --- geometry helpers ----------------------------------------------------------------------

    def _editable(self) -> list[TrackKey]:
        return [key for key in self._items if key not in self._locked]

    def _shown_selection(self) -> Selection:
        return {
            key: frozenset(keys)
            for key, keys in self.document.selected_keys.items()
            if key in self._items and keys
        }

    def _editable_selection(self) -> Selection:
        return {k: v for k, v in self._shown_selection().items() if k not in self._locked}

    def _hit(self, scene_pos: QPointF) -> Hit | None:
        """What is under a scene position: a key, or a handle of a selected key, of a shown,
        unlocked track; the nearest wins (a key over a handle at the same distance, then the
        earlier track)."""
        best: tuple[float, int, int, Hit] | None = None
        for order, key in enumerate(self._editable()):
            found = self._items[key].hit(scene_pos)
            if found is None:
                continue
            rank = (found.distance, 0 if found.kind == "key" else 1, order)
            if best is None or rank < best[:3]:
                best = (*rank, Hit(found.kind, key, found.index, found.side))
        return None if best is None else best[3]

    def _bounds(self, selection: Selection | None) -> np.ndarray | None:
        """(2, 2) lower/upper (frame, value) corners of what Home (selection None: every shown
        track whole) or F (the selected keys and their handles) frames, or None."""
        corners = []
        for key, item in self._items.items():
            if selection is None:
                corners.append(item.track.bounds())
            elif key in selection:
                corners.append(item.track.bounds(sorted(selection[key])))
        if not corners:
            return None
        stacked = np.concatenate(corners)
        return np.array([stacked.min(axis=0), stacked.max(axis=0)])

    def _frame_bounds(self, bounds: np.ndarray | None) -> None:
        if bounds is None:
            start, end = self.document.scene.frame_range
            self.view_box.setRange(xRange=(start, end), yRange=(-1.0, 1.0), padding=0.05)
            return
        lo, hi = bounds
        span = hi - lo
        x_pad = max(span[0] * 0.05, 1.0)
        y_pad = span[1] * 0.08 if span[1] > 0 else max(0.5, 0.1 * abs(float(lo[1])))
        self.view_box.setRange(
            xRange=(lo[0] - x_pad, hi[0] + x_pad), yRange=(lo[1] - y_pad, hi[1] + y_pad), padding=0
        )

    # --- mouse ---------------------------------------------------------------------------------

    def editable(self, key: TrackKey) -> bool:
        """Whether a track is shown and unlocked: its keys can be picked and edited."""
        return key in self._items and key not in self._locked

    def keys_in(self, first: tuple[float, float], second: tuple[float, float]) -> Selection:
        """The editable tracks' keys inside the box with these (frame, value) corners."""
        rect = QRectF(QPointF(*first), QPointF(*second))
        found: Selection = {}
        for key in self._editable():
            keys = self._items[key].keys_in(rect)
            if keys:
                found[key] = keys
        return found

    def _view_point(self, scene_pos: QPointF) -> tuple[float, float]:
        point = self.view_box.mapSceneToView(scene_pos)
        return float(point.x()), float(point.y())

    def _curve_near(self, scene_pos: QPointF) -> TrackKey | None:
        """The editable track whose curve passes nearest above or below a scene position, if
        within _CURVE_PICK_PIXELS."""
        best: tuple[float, TrackKey] | None = None
        for key in self._editable():
            distance = self._items[key].curve_distance(scene_pos)
            if distance <= _CURVE_PICK_PIXELS and (best is None or distance < best[0]):
                best = (distance, key)
        return None if best is None else best[1]

    def _click(self, ev) -> None:
        self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
        if not self._objects:
            return
        scene_pos = ev.scenePos()
        modifiers = _modifiers(ev.modifiers())
        hit = self._hit(scene_pos)
        if ev.double():
            if hit is None:
                curve = self._curve_near(scene_pos)
                self._gestures.double_click(self._view_point(scene_pos), curve, modifiers)
            return
        self._gestures.click(hit, modifiers)

    def _drag_event(self, ev) -> None:
        gestures = self._gestures
        scene_pos, press = ev.scenePos(), ev.buttonDownScenePos()
        point = self._view_point(scene_pos)
        pixels = (scene_pos.x() - press.x(), scene_pos.y() - press.y())
        modifiers = _modifiers(ev.modifiers())
        if ev.isStart():
            self.cancel_drag()
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            if not self._objects:
                return
            gestures.press(self._view_point(press), self._hit(press), modifiers)
            gestures.move(point, pixels, modifiers)
        elif ev.isFinish():
            gestures.release(point, pixels, modifiers)
        else:
            gestures.move(point, pixels, modifiers)
        self._show_box()

    def _show_box(self) -> None:
        """Draw the box select's rectangle, if one is being drawn."""
        box = self._gestures.box
        if box is None:
            self._box.hide()
            return
        corners = QRectF(self.view_to_scene(*box[0]), self.view_to_scene(*box[1])).normalized()
        self._box.setRect(self.view_box.mapRectFromScene(corners))
        self._box.show()

    def cancel_drag(self) -> None:
        """Esc: abandon the drag in progress and restore the state from before it."""
        self._gestures.cancel()
        self._show_box()


def _modifiers(held) -> Modifiers:
    """Qt's keyboard modifiers as the gestures' ``Modifiers``."""
    return Modifiers(
        shift=bool(held & Qt.KeyboardModifier.ShiftModifier),
        ctrl=bool(held & Qt.KeyboardModifier.ControlModifier),
        alt=bool(held & Qt.KeyboardModifier.AltModifier),
    )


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


def interpolation_icon(name: str, size: tuple[int, int] = (28, 18)) -> QIcon:
    """A small picture of a segment interpolation: its curve from (0, 0) to (1, 1)."""
    width, height = size
    pixmap = QPixmap(width, height)
    pixmap.fill(QColor(0, 0, 0, 0))
    t = np.linspace(0.0, 1.0, 48)
    if name == "constant":
        x = np.array([0.0, 1.0, 1.0])
        y = np.array([0.0, 0.0, 1.0])
    elif name == "linear":
        x, y = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    elif name == "bezier":
        x, y = t, t * t * (3.0 - 2.0 * t)
    else:
        family, direction = resolve_easing(name)
        x, y = t, np.asarray(ease_value(family, direction, t, 0.0, 1.0), dtype=np.float64)
    pad = 3.0
    px = pad + x * (width - 2.0 * pad)
    py = (height - pad) - y * (height - 2.0 * pad) * 0.8 - 0.1 * (height - 2.0 * pad)
    painter = QPainter(pixmap)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.setPen(QPen(QColor(GRID), 1.0))
    painter.drawRect(QRectF(0.5, 0.5, width - 1.0, height - 1.0))
    painter.setPen(QPen(QColor(ACCENT), 1.5))
    path = QPainterPath(QPointF(px[0], py[0]))
    for a, b in zip(px[1:], py[1:], strict=True):
        path.lineTo(QPointF(a, b))
    painter.drawPath(path)
    painter.end()
    return QIcon(pixmap)


def _swatch(colour: str) -> QIcon:
    pixmap = QPixmap(10, 10)
    pixmap.fill(QColor(colour))
    return QIcon(pixmap)


def _channel_tip(key: TrackKey, track: Any) -> str:
    """The channel row's tooltip: the track's name and key count."""
    count = len(track)
    return f"{key[0]}.{key[1]}: {count} key{'' if count == 1 else 's'}"
