"""The GraphEditor widget: the channel list beside a plot of the listed tracks' items, wired to
the Document, the gestures and the keymap.

It turns Qt's mouse events into (frame, value) points, pixel offsets, ``Modifiers`` and a ``Hit``
for ``gestures``; it follows ``Document.changed`` by its records (key edits feed the items'
partial repaint, a change of an object's channels rebuilds the list); it keeps view state only:
which tracks are hidden (in the list), the zoom, the key clipboard.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QAction, QBrush, QColor, QCursor, QResizeEvent, QShowEvent
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsRectItem,
    QLayout,
    QMenu,
    QMenuBar,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from app.changes import DocumentChange
from app.document import Document
from app.selection import HandleSelection, Selection
from app.theme import ACCENT, BACKGROUND, GRID, SELECTION, TEXT_DIM
from app.views.frame_axis import FrameAxis, link_view_box
from app.views.graph_editor import actions
from app.views.graph_editor.channel_list import ChannelList
from app.views.graph_editor.curve_copies import CurveCopies
from app.views.graph_editor.gestures import Gestures, Hit, Modifiers
from app.views.graph_editor.items import TrackItem
from app.views.graph_editor.slider_overlay import SliderController
from app.views.graph_editor.sliders import SLIDER_TOOLS, slider_tool
from app.views.graph_editor.velocity import VelocityOverlay
from app.views.plot_items import skip_hover_while_dragging
from core.edits import TrackEdit
from core.track import INTERPOLATIONS, KeyClipboard

__all__ = ["GraphEditor"]

TrackKey = tuple[str, str]
Point = tuple[float, float]
_CURVE_PICK_PIXELS = 8.0  # a double-click this close (vertically) to a curve inserts on it
_LIST_WIDTH = 140  # the channel list's starting width, pixels
_LIST_MAX_SHARE = 0.2  # the list widens for long "object.channel" labels up to this share


def _modifiers(held: Any) -> Modifiers:
    """Qt's keyboard modifiers as the gestures' ``Modifiers``."""
    return Modifiers(
        shift=bool(held & Qt.KeyboardModifier.ShiftModifier),
        ctrl=bool(held & Qt.KeyboardModifier.ControlModifier),
        alt=bool(held & Qt.KeyboardModifier.AltModifier),
    )


_VALUE_GUTTER = 44
"""Pixels first kept for the value axis' labels (it widens for longer ones, never narrows)."""


class _GraphViewBox(pg.ViewBox):
    """A ViewBox whose left-button gestures belong to the editor; middle and right drag pan."""

    def __init__(self, editor: GraphEditor) -> None:
        super().__init__(enableMenu=False)
        self._editor = editor

    def mouseClickEvent(self, ev: Any) -> None:
        ev.accept()
        if ev.button() == Qt.MouseButton.LeftButton:
            self._editor._click(ev)

    def mouseDragEvent(self, ev: Any, axis: Any = None) -> None:
        ev.accept()
        if ev.button() == Qt.MouseButton.LeftButton:
            self._editor._drag_event(ev)
            return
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

    def hoverEvent(self, ev: Any) -> None:
        if not ev.isExit() and self._editor._hit(ev.scenePos()) is not None:
            self.setMouseHover(False)
            return
        super().hoverEvent(ev)

    def mouseDragEvent(self, ev: Any) -> None:
        if ev.isStart() and self._editor._hit(ev.buttonDownScenePos()) is not None:
            ev.ignore()
            return
        super().mouseDragEvent(ev)


class GraphEditor(QWidget):
    """Curves of the selected objects' tracks over frames, with key and handle editing.

    Frames run along x, values along y. Mouse (Blender's graph editor, ``gestures``): click
    selects, drag moves keys or a handle, drag on a curve between keys pins it there, drag on
    empty space box-selects, double-click on a curve inserts; wheel zooms, middle or right
    drag pans; the current-frame line scrubs. Keys
    (``actions``): I insert at the current frame, Delete, T interpolation, V tangent mode, Home
    frame all, F frame selection, Ctrl+C/Ctrl+V copy and paste at the current frame, Esc cancels
    a drag; the slider tools (``sliders``: Shift+B breakdown, Shift+N blend to neighbour,
    Shift+D blend to default, Shift+A ease, Shift+P push/pull, Shift+O blend offset, Shift+M
    scale average, Shift+T time offset; Alt+D their menu) run on every selected key of the
    shown, unlocked tracks (``slider_overlay``); Shift+E sets the extrapolation of the
    ``channel_targets``. The editor's own menu bar has a Key menu (those, the handle tools) and
    a Channel menu (extrapolation, auto-handle smoothing), also on a channel row's right click.
    With a ``FrameAxis`` the plot's frames follow it and drive it.
    """

    channelsChanged = Signal()
    """The channel list was rebuilt (other objects selected, tracks added or removed)."""

    def __init__(
        self,
        document: Document,
        parent: QWidget | None = None,
        frame_axis: FrameAxis | None = None,
    ) -> None:
        super().__init__(parent)
        self.document = document
        self.frame_axis = frame_axis
        self._objects: tuple[str, ...] = ()
        self._items: dict[TrackKey, TrackItem] = {}
        self._clipboard: dict[TrackKey, tuple[KeyClipboard, float]] = {}
        self._list_sized_by_user = False
        self._gestures = Gestures(document, self)

        self.channel_list = ChannelList(document, self)
        self.channel_list.visibilityChanged.connect(self._visibility_changed)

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
        # The value labels' gutter only grows, from a width that holds "-1000.5": a gutter that
        # follows every label change lays the plot out again and draws every curve twice.
        left = self.plot_item.getAxis("left")
        left.textWidth = _VALUE_GUTTER
        left.setStyle(autoReduceTextSpace=False)
        self.view_box.disableAutoRange()
        self.view_box.sigResized.connect(self._view_resized)
        self.view_box.setRange(xRange=(0.0, 100.0), yRange=(-1.0, 1.0), padding=0.0)
        self.plot.setFocusPolicy(Qt.FocusPolicy.StrongFocus)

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
        self._box.setParentItem(self.view_box)  # drawn in the box's pixels, over everything

        self.copies = CurveCopies(document, self.view_box, self.channel_list.colour)
        self.velocity = VelocityOverlay(
            document, self.plot_item, self.view_box, self.channel_list.colour
        )

        self.splitter = QSplitter(Qt.Orientation.Horizontal, self)
        self.splitter.addWidget(self.channel_list)
        self.splitter.addWidget(self.plot)
        self.splitter.setStretchFactor(0, 0)
        self.splitter.setStretchFactor(1, 1)
        self.splitter.setSizes([_LIST_WIDTH, 600])
        self.splitter.splitterMoved.connect(self._splitter_moved)
        self.menu_bar = QMenuBar(self)
        self.menu_bar.setNativeMenuBar(False)  # the editor's own menus, in the dock
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        # No minimum size pushed to a top-level window (offscreen Qt warns it cannot propagate it).
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)
        layout.addWidget(self.menu_bar)
        layout.addWidget(self.splitter, 1)

        self._keymap = actions.Keymap(
            self,
            {
                "insert": self.insert_at_current_frame,
                "delete": self.delete_selected,
                "interpolation": self.show_interpolation_menu,
                "tangent": self.show_tangent_menu,
                "frame_all": self.frame_all,
                "frame_selection": self.frame_selection,
                "copy": self.copy_selected,
                "paste": self.paste_at_current_frame,
                "cancel": self.cancel_drag,
                "blend": self.show_blend_menu,
                **{tool.name: self._slider_slot(tool.name) for tool in SLIDER_TOOLS},
                "extrapolation": self.show_extrapolation_menu,
            },
        )
        self._keymap.watch(self.plot, self.plot.viewport())
        self.actions_by_name: dict[str, QAction] = self._keymap.actions
        self.slider = SliderController(self.plot, document)  # after the keymap: keys first
        self.interpolation_menu = actions.interpolation_menu(self, self._set_interpolation)
        self.tangent_menu = actions.tangent_menu(self, self._set_tangent)
        self.blend_menu = actions.blend_menu(self, self.start_slider)
        self.extrapolation_menu = actions.extrapolation_menu(self, self._set_extrapolation)
        self.smoothing_menu = actions.smoothing_menu(self, self._set_smoothing)
        self.snapping_menu = actions.snapping_menu(self, self.set_snapping)
        actions.check_menu(self.snapping_menu, {self._gestures.snapping})
        self.extrapolation_menu.aboutToShow.connect(self._check_channel_menus)
        self.smoothing_menu.aboutToShow.connect(self._check_channel_menus)
        self._make_menus()
        self.channel_list.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.channel_list.customContextMenuRequested.connect(self._channel_context_menu)
        self.plot.setToolTip(self._keymap.help_text())

        document.sceneReplaced.connect(self._scene_replaced)
        document.changed.connect(self._on_change)
        document.selectionChanged.connect(self._selection_changed)
        document.currentFrameChanged.connect(self._current_frame_changed)
        document.locksChanged.connect(self._locks_changed)
        self._rebuild()
        self._current_frame_changed(document.current_frame)
        if frame_axis is None:
            self.frame_all()
        else:
            # Joining a shared axis shows its frames (others show them too); values are framed.
            link_view_box(frame_axis, self.view_box)
            self.view_box.setXRange(*frame_axis.range, padding=0.0)
            self._frame_bounds(self._bounds(None), values_only=True)

    def _make_menus(self) -> None:
        """The editor's Key and Channel menus (Blender's graph editor header)."""
        keys = self.menu_bar.addMenu("Key")
        keys.setToolTipsVisible(True)
        by_name = self._keymap.actions
        for name in ("insert", "delete", "copy", "paste"):
            keys.addAction(by_name[name])
        keys.addSeparator()
        keys.addMenu(self.interpolation_menu)
        keys.addMenu(self.tangent_menu)
        keys.addSeparator()
        keys.addMenu(self.blend_menu)
        keys.addSeparator()
        self.flatten_action = keys.addAction("Flatten handles")
        self.flatten_action.setToolTip("Make the selected keys' handles horizontal")
        self.flatten_action.triggered.connect(self.flatten_handles)
        self.equalize_action = keys.addAction("Equalize handle lengths")
        self.equalize_action.setToolTip(
            "Give each selected key's two handles the same reach in frames, slopes kept"
        )
        self.equalize_action.triggered.connect(self.equalize_handles)
        keys.addSeparator()
        keys.addMenu(self.snapping_menu)
        self.include_handles_action = keys.addAction("Box select includes handles")
        self.include_handles_action.setToolTip(
            "A box drawn on empty space also selects the shown handles inside it"
        )
        self.include_handles_action.setCheckable(True)
        self.include_handles_action.toggled.connect(self.set_box_includes_handles)
        self.key_menu = keys
        channels = self.menu_bar.addMenu("Channel")
        channels.setToolTipsVisible(True)
        channels.addMenu(self.extrapolation_menu)
        channels.addMenu(self.smoothing_menu)
        channels.addSeparator()
        self.snapshot_buffer_action = channels.addAction("Buffer curve snapshot")
        self.snapshot_buffer_action.setToolTip(
            "Keep a copy of the selected curves (Maya's buffer curves) to swap back to"
        )
        self.snapshot_buffer_action.triggered.connect(self.snapshot_buffers)
        self.swap_buffer_action = channels.addAction("Swap buffer curves")
        self.swap_buffer_action.setToolTip(
            "Exchange the selected curves with their buffer copies (one undo step)"
        )
        self.swap_buffer_action.triggered.connect(self.swap_buffers)
        self.channel_menu = channels
        view = self.menu_bar.addMenu("View")
        view.setToolTipsVisible(True)
        self.ghost_action = view.addAction("Ghost selected curves")
        self.ghost_action.setToolTip("Keep a faint still copy of the selected curves to compare")
        self.ghost_action.triggered.connect(self.ghost_curves)
        self.clear_ghosts_action = view.addAction("Clear ghost curves")
        self.clear_ghosts_action.triggered.connect(self.clear_ghosts)
        view.addSeparator()
        self.show_buffers_action = view.addAction("Show buffer curves")
        self.show_buffers_action.setCheckable(True)
        self.show_buffers_action.setChecked(self.copies.buffers_shown)
        self.show_buffers_action.toggled.connect(self.copies.set_buffers_shown)
        view.addSeparator()
        self.velocity_action = view.addAction("Velocity overlay")
        self.velocity_action.setToolTip(
            "Draw the selected curves' velocity (value per frame) on a second axis at the right"
        )
        self.velocity_action.setCheckable(True)
        self.velocity_action.toggled.connect(self.velocity.set_shown)
        self.ticks_action = view.addAction("Spacing ticks")
        self.ticks_action.setToolTip("Mark every whole frame on the selected curves")
        self.ticks_action.setCheckable(True)
        self.ticks_action.toggled.connect(self.velocity.set_ticks_shown)
        self.view_menu = view
        self.channel_context_menu = QMenu(self)  # a channel row's right click
        self.channel_context_menu.addMenu(self.extrapolation_menu)
        self.channel_context_menu.addMenu(self.smoothing_menu)

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        self._fit_channel_list()

    def showEvent(self, event: QShowEvent) -> None:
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

    def track_item(self, channel: str, obj: str | None = None) -> TrackItem | None:
        """The item drawing obj's channel (obj None: the active object's), or None if that track
        is hidden or not listed."""
        key = self._key(channel, obj)
        return None if key is None else self._items.get(key)

    def listed_tracks(self) -> list[TrackKey]:
        """Every (object, channel) in the channel list, in list order (hidden ones too)."""
        return self.channel_list.listed()

    def visible_tracks(self) -> list[TrackKey]:
        """Shown (object, channel) tracks, in list order."""
        return list(self._items)

    def visible_channels(self) -> list[str]:
        """The channel names of the shown tracks, in list order (``visible_tracks`` says whose)."""
        return [channel for _, channel in self._items]

    def set_channel_visible(self, channel: str, visible: bool, obj: str | None = None) -> None:
        """Show or hide obj's channel curve (obj None: the active object's); hidden keys cannot
        be picked or edited."""
        self.channel_list.set_shown(self._listed_key(channel, obj), visible)

    def set_channel_locked(self, channel: str, locked: bool, obj: str | None = None) -> None:
        """Lock or unlock obj's channel (obj None: the active object's) in the document: a
        locked track's keys cannot be selected or edited, from any view."""
        self.document.set_locked(*self._listed_key(channel, obj), locked)

    def is_locked(self, channel: str, obj: str | None = None) -> bool:
        """Whether obj's channel (obj None: the active object's) is locked."""
        key = self._key(channel, obj)
        return key is not None and self.document.is_locked(*key)

    def view_to_scene(self, frame: float, value: float) -> QPointF:
        """Scene position (= plot viewport pixels) of a (frame, value) point."""
        return self.view_box.mapViewToScene(QPointF(frame, value))

    def view_to_widget(self, frame: float, value: float) -> QPoint:
        """Viewport pixel of a (frame, value) point, for mouse events."""
        return self.plot.mapFromScene(self.view_to_scene(frame, value))

    def frame_all(self) -> None:
        """Fit the view to every shown key, its handles and the curve between (Home)."""
        self._frame_bounds(self._bounds(None))

    def frame_selection(self) -> None:
        """Fit the view to the selected keys and their handles (F); all keys if none selected."""
        bounds = self._bounds(self._shown_selection())
        self._frame_bounds(bounds if bounds is not None else self._bounds(None))

    def menu_action(self, menu: QMenu, name: str) -> QAction:
        """The action of a menu (or one of its submenus) that applies ``name``."""
        return actions.menu_action(menu, name)

    # --- the gestures' view (``gestures.GestureView``) -------------------------------------------

    def editable(self, key: TrackKey) -> bool:
        """Whether a track is shown and unlocked: its keys can be picked and edited."""
        return key in self._items and not self.document.is_locked(*key)

    def keys_in(self, first: Point, second: Point) -> Selection:
        """The editable tracks' keys inside the box with these (frame, value) corners."""
        rect = QRectF(QPointF(*first), QPointF(*second))
        found: Selection = {}
        for key in self._editable():
            keys = self._items[key].keys_in(rect)
            if keys:
                found[key] = keys
        return found

    def handles_in(self, first: Point, second: Point) -> HandleSelection:
        """The editable tracks' drawn handles inside the box with these (frame, value) corners."""
        rect = QRectF(QPointF(*first), QPointF(*second))
        found: HandleSelection = {}
        for key in self._editable():
            handles = self._items[key].handles_in(rect)
            if handles:
                found[key] = handles
        return found

    def key_frames(self, moving: Selection) -> np.ndarray:
        """The frames of the shown tracks' keys not in ``moving`` (nearest-key snap targets)."""
        found = [np.zeros(0)]
        for key, item in self._items.items():
            frames = np.asarray(item.track.frames)
            rows = moving.get(key)
            if rows:
                keep = np.ones(frames.size, dtype=bool)
                keep[np.fromiter(rows, dtype=np.intp)] = False
                frames = frames[keep]
            found.append(frames)
        return np.unique(np.concatenate(found))

    def value_step(self) -> float:
        """The finest value grid spacing the left axis draws now (the value-grid snap)."""
        axis = self.plot_item.getAxis("left")
        (_, _), (low, high) = self.view_box.viewRange()
        levels = axis.tickSpacing(low, high, max(float(self.view_box.height()), 1.0))
        steps = [float(spacing) for spacing, _ in levels if spacing > 0]
        return min(steps) if steps else max(high - low, 1e-9) / 10.0

    @property
    def snapping(self) -> str:
        """How key drags snap (``app.views.drag.SNAP_MODES``; Key ▸ Snapping)."""
        return self._gestures.snapping

    def set_snapping(self, mode: str) -> None:
        """Snap key drags by mode (``app.views.drag.SNAP_MODES``)."""
        self._gestures.snapping = mode
        actions.check_menu(self.snapping_menu, {mode})

    @property
    def box_includes_handles(self) -> bool:
        """Whether a box select picks the drawn handles inside it too (Key menu toggle)."""
        return self._gestures.include_handles

    def set_box_includes_handles(self, include: bool) -> None:
        """Let a box select pick the drawn handles inside it too, or not."""
        self._gestures.include_handles = bool(include)
        if self.include_handles_action.isChecked() != bool(include):
            self.include_handles_action.setChecked(bool(include))

    # --- commands (the keymap's and the menus') ------------------------------------------------

    def show_interpolation_menu(self) -> None:
        """Pop up the interpolation menu at the mouse (T)."""
        if self._editable_selection():
            self.interpolation_menu.popup(QCursor.pos())

    def show_tangent_menu(self) -> None:
        """Pop up the tangent-mode menu at the mouse (V)."""
        if self._editable_selection():
            self.tangent_menu.popup(QCursor.pos())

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

    def _slider_slot(self, name: str) -> Any:
        return lambda: self.start_slider(name)

    def start_slider(self, name: str) -> bool:
        """Start a slider tool (``sliders.SLIDER_TOOLS``) on the selected keys of the shown,
        unlocked tracks, from the pointer's place; False if no key is selected."""
        tool = slider_tool(name)
        self.cancel_drag()
        return self.slider.start(tool, self._editable_selection())

    def show_blend_menu(self) -> None:
        """Pop up the menu of slider tools at the mouse (Alt+D)."""
        if self._editable_selection():
            self.blend_menu.popup(QCursor.pos())

    def show_extrapolation_menu(self) -> None:
        """Pop up the extrapolation menu at the mouse (Shift+E)."""
        if self.channel_targets():
            self.extrapolation_menu.popup(QCursor.pos())

    def channel_targets(self) -> list[TrackKey]:
        """The tracks the Channel menu changes: the unlocked rows chosen in the channel list;
        if none, the shown unlocked tracks with selected keys; if none, every shown unlocked
        track."""
        locked = self.document.is_locked
        chosen = [key for key in self.channel_list.chosen() if not locked(*key)]
        return chosen or list(self._editable_selection()) or self._editable()

    def _check_channel_menus(self) -> None:
        tracks = [self.document.track(*key) for key in self.channel_targets()]
        modes = {mode for track in tracks for mode in track.extrapolation}
        actions.check_menu(self.extrapolation_menu, modes)
        actions.check_menu(self.smoothing_menu, {track.smoothing for track in tracks})

    def _set_extrapolation(self, mode: str) -> None:
        targets = self.channel_targets()
        if targets:
            self.document.set_extrapolation(targets, mode)

    def _set_smoothing(self, name: str) -> None:
        targets = self.channel_targets()
        if targets:
            self.document.set_smoothing(targets, name)

    def _channel_context_menu(self, position: QPoint) -> None:
        """Right-click on a channel row: its Extrapolation and smoothing menus (the row joins
        the chosen rows if it was not among them)."""
        row = self.channel_list.itemAt(position)
        if row is None:
            return
        if not row.isSelected():
            self.channel_list.setCurrentItem(row)
        self.channel_context_menu.popup(self.channel_list.viewport().mapToGlobal(position))

    def curve_targets(self) -> list[TrackKey]:
        """The "selected curves" of the curve tools (ghosts, buffers, velocity): the shown tracks
        with selected keys; if none, the shown rows chosen in the list; if none, every shown
        track."""
        selected = list(self._shown_selection())
        chosen = [key for key in self.channel_list.chosen() if key in self._items]
        return selected or chosen or list(self._items)

    def ghost_curves(self) -> None:
        """Snapshot the selected curves as faint ghosts (replacing earlier ghosts)."""
        self.copies.ghost(self.curve_targets())

    def clear_ghosts(self) -> None:
        """Remove the ghost curves."""
        self.copies.clear_ghosts()

    def snapshot_buffers(self) -> None:
        """Copy the selected curves into their buffers (Maya's buffer curve snapshot)."""
        self.copies.snapshot(self.curve_targets())

    def swap_buffers(self) -> bool:
        """Exchange the selected, unlocked curves with their buffers, one undo step; False if
        none of them has a buffer."""
        self.cancel_drag()
        locked = self.document.is_locked
        return self.copies.swap(key for key in self.curve_targets() if not locked(*key))

    def flatten_handles(self) -> None:
        """Make the selected keys' handles horizontal (shown, unlocked tracks), one undo step."""
        selection = self._editable_selection()
        if selection:
            self.document.flatten_handles(selection)

    def equalize_handles(self) -> None:
        """Give each selected key's handles the same reach in frames, one undo step."""
        selection = self._editable_selection()
        if selection:
            self.document.equalize_handles(selection)

    def delete_selected(self) -> None:
        """Delete the selected keys of shown, unlocked channels; a track whose every key goes
        is removed with them (``Document.delete_keys``, Blender's emptied F-curve)."""
        selection = self._editable_selection()
        if selection:
            self.document.delete_keys(selection)

    def insert_at_current_frame(self) -> None:
        """Insert a key at the current frame on the channels chosen in the list, else on the
        active object's shown channels (Blender's "only selected channels"), else on all shown."""
        chosen = self.channel_list.chosen()
        active = self.document.selected_object
        if not chosen:
            chosen = [key for key in self._items if key[0] == active] or list(self._items)
        keys = [key for key in chosen if self.editable(key)]
        if keys:
            self.document.insert_keys(keys, float(self.document.current_frame))

    def copy_selected(self) -> None:
        """Copy the selected keys of shown tracks (frames relative to the earliest)."""
        copied: dict[TrackKey, tuple[KeyClipboard, float]] = {}
        for key, keys in self._shown_selection().items():
            track = self.document.track(*key)
            rows = sorted(keys)
            copied[key] = (track.copy_keys(rows), float(track.frames[rows[0]]))
        if copied:
            self._clipboard = copied

    def paste_at_current_frame(self) -> None:
        """Paste copied keys with the earliest at the current frame (``actions.paste_targets``)."""
        targets = actions.paste_targets(
            self._clipboard, self._objects, self.listed_tracks(), self.document.locked_tracks
        )
        if not targets:
            return
        first = min(start for _, start in targets.values())
        frame = float(self.document.current_frame)
        self.document.paste(
            {key: (copied, frame + (start - first)) for key, (copied, start) in targets.items()}
        )

    def cancel_drag(self) -> None:
        """Esc: abandon the drag (or slider) in progress and restore the state from before it."""
        self.slider.cancel()
        self._gestures.cancel()
        self._show_box()

    # --- following the document ----------------------------------------------------------------

    def _scene_replaced(self) -> None:
        self.cancel_drag()
        self.channel_list.forget()
        self.copies.forget()
        self._rebuild()
        self.frame_all()

    def _on_change(self, change: DocumentChange) -> None:
        """Follow a change by its records (``app.changes``)."""
        self.slider.check()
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
                self.channel_list.follow_key_count(key)
        for name in reshaped:
            # A path, timing or object restore leaves the keys as they were (the records say
            # so) but may put new Track objects in place: draw the live ones.
            for (obj, channel), item in self._items.items():
                if obj == name and change.track(obj, channel) is None:
                    item.follow(TrackEdit.unchanged(len(item.track)), document.track(obj, channel))
        self.velocity.refresh()

    def _selection_changed(self) -> None:
        if self._selected_objects() != self._objects:
            self.cancel_drag()
            self._rebuild()
            self.frame_all()
            return
        selected, handles = self.document.selected_keys, self.document.selected_handles
        for key, item in self._items.items():
            item.set_selected(selected.get(key, frozenset()), handles.get(key, frozenset()))
        self.velocity.set_keys(self.curve_targets())

    def _locks_changed(self) -> None:
        for (obj, channel), item in self._items.items():
            item.set_locked(self.document.is_locked(obj, channel))

    def _visibility_changed(self) -> None:
        self.cancel_drag()
        self._sync_items()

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

    # --- the list and the items ----------------------------------------------------------------

    def _selected_objects(self) -> tuple[str, ...]:
        return tuple(n for n in self.document.selected_objects if self._exists(n))

    def _exists(self, name: str) -> bool:
        try:
            self.document.scene_object(name)
        except ValueError:
            return False
        return True

    def _rebuild(self) -> None:
        """Rebuild the channel list and the curve items for the document's selected objects."""
        self._objects = self._selected_objects()
        self.channel_list.fill(self._objects)
        for item in self._items.values():
            self.view_box.removeItem(item)
        self._items = {}
        self._sync_items()
        self._fit_channel_list()
        self.channelsChanged.emit()

    def _sync_items(self) -> None:
        """Make the curves follow the rows' Show toggles (the list itself stays as it is: a
        toggle arrives inside the list's own mouse handling, which must not lose its rows)."""
        selected, handles = self.document.selected_keys, self.document.selected_handles
        items: dict[TrackKey, TrackItem] = {}
        for key in self.channel_list.shown():
            item = self._items.pop(key, None)
            if item is None:
                item = TrackItem(self.document.track(*key), self.channel_list.colour(key))
                item.setZValue(10)
                item.set_locked(self.document.is_locked(*key))
                self.view_box.addItem(item, ignoreBounds=True)
                item.resample()
                item.set_selected(selected.get(key, frozenset()), handles.get(key, frozenset()))
            items[key] = item
        for item in self._items.values():
            self.view_box.removeItem(item)
        self._items = items
        self.copies.show_for(items)
        self.velocity.set_keys(self.curve_targets())

    def _fit_channel_list(self) -> None:
        """Size the channel list to its labels: at least _LIST_WIDTH, wider for long labels,
        never over _LIST_MAX_SHARE of the editor (the plot keeps the rest; labels elide). Once
        the user drags the splitter, the width is theirs."""
        if self._list_sized_by_user or not self.isVisible():
            return
        sizes = self.splitter.sizes()
        total = sum(sizes)
        if total <= 0 or self.channel_list.topLevelItemCount() == 0:
            return
        needed = self.channel_list.needed_width()
        width = min(max(_LIST_WIDTH, needed), int(_LIST_MAX_SHARE * total))
        if width != sizes[0] and width < total:
            self.splitter.setSizes([width, total - width])

    def _splitter_moved(self) -> None:
        self._list_sized_by_user = True

    # --- lookups -------------------------------------------------------------------------------

    def _key(self, channel: str, obj: str | None) -> TrackKey | None:
        """(object, channel) of a listed object: obj, or the active object if obj is None."""
        name = self.object_name if obj is None else obj
        return None if name is None else (name, channel)

    def _listed_key(self, channel: str, obj: str | None) -> TrackKey:
        key = self._key(channel, obj)
        if key is None or key not in self.listed_tracks():
            whose = "the active object" if obj is None else repr(obj)
            raise ValueError(f"channel: {channel!r} is not a listed track of {whose}")
        return key

    def _editable(self) -> list[TrackKey]:
        return [key for key in self._items if not self.document.is_locked(*key)]

    def _shown_selection(self) -> Selection:
        return {
            key: frozenset(keys)
            for key, keys in self.document.selected_keys.items()
            if key in self._items and keys
        }

    def _editable_selection(self) -> Selection:
        return {
            key: keys
            for key, keys in self._shown_selection().items()
            if not self.document.is_locked(*key)
        }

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

    def _frame_bounds(self, bounds: np.ndarray | None, values_only: bool = False) -> None:
        """Show those bounds with a margin (None: the scene's frame range); ``values_only``
        keeps the frames shown."""
        if bounds is None:
            start, end = self.document.scene.frame_range
            x_range, y_range, padding = (start, end), (-1.0, 1.0), 0.05
        else:
            lo, hi = bounds
            span = hi - lo
            x_pad = max(span[0] * 0.05, 1.0)
            y_pad = span[1] * 0.08 if span[1] > 0 else max(0.5, 0.1 * abs(float(lo[1])))
            x_range = (lo[0] - x_pad, hi[0] + x_pad)
            y_range, padding = (lo[1] - y_pad, hi[1] + y_pad), 0.0
        if values_only:
            self.view_box.setYRange(*y_range, padding=padding)
        else:
            self.view_box.setRange(xRange=x_range, yRange=y_range, padding=padding)

    # --- mouse ---------------------------------------------------------------------------------

    def _view_point(self, scene_pos: QPointF) -> Point:
        point = self.view_box.mapSceneToView(scene_pos)
        return float(point.x()), float(point.y())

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

    def _curve_near(self, scene_pos: QPointF) -> TrackKey | None:
        """The editable track whose curve passes nearest above or below a scene position, if
        within _CURVE_PICK_PIXELS."""
        best: tuple[float, TrackKey] | None = None
        for key in self._editable():
            distance = self._items[key].curve_distance(scene_pos)
            if distance <= _CURVE_PICK_PIXELS and (best is None or distance < best[0]):
                best = (distance, key)
        return None if best is None else best[1]

    def _click(self, ev: Any) -> None:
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

    def _drag_event(self, ev: Any) -> None:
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
            hit = self._hit(press)
            curve = self._curve_near(press) if hit is None else None
            gestures.press(self._view_point(press), hit, modifiers, curve)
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
