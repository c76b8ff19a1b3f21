"""The GraphEditor widget: the channel list beside a plot of the listed tracks' items, wired to
the Document, the gestures and the keymap.

It turns Qt's mouse events into (frame, value) points, pixel offsets, ``Modifiers`` and a ``Hit``
for ``gestures``; it follows ``Document.changed`` by its records (key edits feed the items'
partial repaint, a change of an object's channels rebuilds the list); it keeps view state only:
which tracks are hidden (in the list), the zoom, the key clipboard.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import (
    QAction,
    QBrush,
    QColor,
    QCursor,
    QResizeEvent,
    QShowEvent,
    QTransform,
)
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsObject,
    QGraphicsRectItem,
    QInputDialog,
    QLayout,
    QMenu,
    QMenuBar,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from app.changes import LIVE, DocumentChange
from app.describe import number_text
from app.document import Document
from app.selection import HandleSelection, Selection
from app.theme import ACCENT, BACKGROUND, GRID, SELECTION, TEXT_DIM
from app.views.drag import Drag, key_snap
from app.views.frame_axis import FrameAxis, link_view_box
from app.views.graph_editor import actions
from app.views.graph_editor.channel_list import ChannelList, rotation_keys
from app.views.graph_editor.curve_copies import CurveCopies
from app.views.graph_editor.expression_item import ExpressionItem
from app.views.graph_editor.gestures import Gestures, Hit, Modifiers
from app.views.graph_editor.items import TrackItem
from app.views.graph_editor.normalize import (
    IDENTITY,
    ValueMap,
    maps,
    normalization,
    range_normalization,
)
from app.views.graph_editor.rotation_drag import start_rotation_drag
from app.views.graph_editor.rotation_item import ROTATION_AXES, RotationItem
from app.views.graph_editor.slider_overlay import SliderController
from app.views.graph_editor.sliders import SLIDER_TOOLS, slider_tool
from app.views.graph_editor.velocity import VelocityOverlay
from app.views.plot_items import skip_hover_while_dragging
from app.views.staged import big, next_turn
from core.edits import TrackEdit
from core.euler import EULER_ORDERS, euler_curves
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
FRAME_SPANS = (0.01, 1e6)
"""The fewest and most frames a wheel zoom may show across the plot."""
VALUE_SPANS = (1e-6, 1e12)
"""The smallest and largest value span a wheel zoom may show up the plot."""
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
        elif ev.button() == Qt.MouseButton.RightButton:
            self._editor._plot_context_menu(ev)

    def wheelEvent(self, ev: Any, axis: Any = None) -> None:
        """Zoom about the pointer, both axes (axis None: over the plot) or the one axis the
        pointer is over (0 frames, 1 values), each held inside FRAME_SPANS / VALUE_SPANS."""
        factor = 1.02 ** (ev.delta() * self.state["wheelScaleFactor"])
        scales: list[float | None] = []
        for index, ((low, high), (fewest, most)) in enumerate(
            zip(self.viewRange(), (FRAME_SPANS, VALUE_SPANS), strict=True)
        ):
            span = high - low
            if axis not in (None, index) or not span > 0.0:
                scales.append(None)
                continue
            scales.append(min(max(span * factor, fewest), most) / span)
        center = pg.Point(pg.functions.invertQTransform(self.childGroup.transform()).map(ev.pos()))
        self._resetTarget()
        self.scaleBy(scales, center)
        ev.accept()
        self.sigRangeChangedManually.emit([scale is not None for scale in scales])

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


class _FrameLabel(pg.InfLineLabel):
    """The current frame's number as people write it: 34 at frame 34, 33.5 at frame 33.5."""

    def valueChanged(self) -> None:
        if not self.isVisible():
            return
        self.setText(number_text(float(self.line.value())))
        self.updatePosition()


class _FrameLine(pg.InfiniteLine):
    """The current-frame line: dragging it scrubs, unless a key or handle is under the mouse."""

    def __init__(self, editor: GraphEditor) -> None:
        pen = pg.mkPen(ACCENT, width=1)
        super().__init__(pos=0.0, angle=90, movable=True, pen=pen, hoverPen=pg.mkPen("#8fb8ff"))
        self._editor = editor
        self.setZValue(5)
        self.setToolTip("Current frame: drag to scrub")
        self.label = _FrameLabel(
            self, text="{value}", position=0.97, color=ACCENT, anchors=[(0, 0.5), (0, 0.5)]
        )

    def follow(self, frame: float) -> None:
        """Move to frame as ``setValue`` does, cheaply while the view stands still (playback):
        moved along x, the vertical line keeps its bounds in its own coordinates and its label
        keeps its place on it, so only the position and the label's text change."""
        if self._boundingRect is None or self.maxRange != [None, None] or self.moving:
            self.setValue(frame)
            return
        place: list[float] = [frame, 0.0]
        if self.getPos() != place:
            self.p = place  # pyqtgraph's record of the position, as its setPos keeps it
            QGraphicsObject.setPos(self, QPointF(frame, 0.0))
        text = number_text(frame)
        if self.label.isVisible() and self.label.toPlainText() != text:
            self.label.setText(text)

    def hoverEvent(self, ev: Any) -> None:
        if not ev.isExit() and self._editor._picks(ev.scenePos()):
            self.setMouseHover(False)
            return
        super().hoverEvent(ev)

    def mouseDragEvent(self, ev: Any) -> None:
        if ev.isStart() and self._editor._picks(ev.buttonDownScenePos()):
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
    a Channel menu (Add Expression Channel, Convert to Keys, Rename and Delete Channel,
    extrapolation, auto-handle smoothing), also on a channel row's right click. Expression
    channels are drawn dashed (``expression_item``) and never picked as keys.
    With a ``FrameAxis`` the plot's frames follow it and drive it.
    """

    channelsChanged = Signal()
    """The channel list was rebuilt (other objects selected, tracks added or removed)."""
    statusMessage = Signal(str)
    """Why a command did not act (an expression channel has no keys, a refused rename…)."""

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
        self._deferred: list[TrackItem] = []  # hidden curves a big rebuild shows a turn each
        self._frame_deferred = False
        self._expression_items: dict[TrackKey, ExpressionItem] = {}
        self._rotation_items: dict[TrackKey, RotationItem] = {}
        self._rotation_drag: Drag | None = None
        self._rotation_dragged: TrackKey | None = None  # the row of the rotation key dragged
        self.last_message = ""
        """The last ``statusMessage`` said (empty: none yet)."""
        self._clipboard: dict[TrackKey, tuple[KeyClipboard, float]] = {}
        self._list_sized_by_user = False
        self._gestures = Gestures(document, self)
        self._normalized = False
        self._stacked = False
        self._auto_normalize = True
        self._normals: dict[TrackKey, ValueMap] = {}  # measured normalizations (no band shift)
        self._maps: dict[TrackKey, ValueMap] = {}  # how each shown track is drawn now

        self.channel_list = ChannelList(document, self)
        self.channel_list.visibilityChanged.connect(self._visibility_changed)
        self.channel_list.message.connect(self.say)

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
        self.copies.transform_of = self._value_transform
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
                "easing": self.show_easing_menu,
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
        # The keys work from the channel list too (I inserts on the rows chosen there).
        self._keymap.watch(self.plot, self.plot.viewport(), self.channel_list)
        self.actions_by_name: dict[str, QAction] = dict(self._keymap.actions)
        """Every named command of the editor (the keymap's, the handle tools, the View
        toggles), for the main window's menus."""
        self.slider = SliderController(self.plot, document)  # after the keymap: keys first
        self.interpolation_menu = actions.interpolation_menu(self, self._set_interpolation)
        self.tangent_menu = actions.tangent_menu(self, self._set_tangent)
        self.easing_menu = actions.easing_menu(self, self._set_easing)
        self.blend_menu = actions.blend_menu(self, self.start_slider)
        self.extrapolation_menu = actions.extrapolation_menu(self, self._set_extrapolation)
        self.smoothing_menu = actions.smoothing_menu(self, self._set_smoothing)
        self.snapping_menu = actions.snapping_menu(self, self.set_snapping)
        actions.check_menu(self.snapping_menu, {self._gestures.snapping})
        self.extrapolation_menu.aboutToShow.connect(self._check_channel_menus)
        self.smoothing_menu.aboutToShow.connect(self._check_channel_menus)
        self._make_menus()
        self._make_rotation_menu()
        self.channel_list.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.channel_list.customContextMenuRequested.connect(self._channel_context_menu)
        self.plot.setToolTip(self._keymap.help_text())

        document.sceneReplaced.connect(self._scene_replaced)
        document.changed.connect(self._on_change)
        document.selectionChanged.connect(self._selection_changed)
        document.currentFrameChanged.connect(self._current_frame_changed)
        document.locksChanged.connect(self._locks_changed)
        document.rotationViewChanged.connect(self._refresh_rotations)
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
        by_name = self.actions_by_name
        for name in ("insert", "delete", "copy", "paste"):
            keys.addAction(by_name[name])
        keys.addSeparator()
        keys.addMenu(self.interpolation_menu)
        keys.addMenu(self.easing_menu)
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
        view.addSeparator()
        self.normalize_action = view.addAction("Normalize")
        self.normalize_action.setObjectName("normalize")
        self.normalize_action.setToolTip(
            "Draw each curve scaled to −1…1 (Blender's Normalize); drags still change real values"
        )
        self.normalize_action.setCheckable(True)
        self.normalize_action.toggled.connect(self.set_normalized)
        self.auto_normalize_action = view.addAction("Auto-normalize")
        self.auto_normalize_action.setToolTip(
            "Measure the normalization again after every edit (off: keep it as it was)"
        )
        self.auto_normalize_action.setCheckable(True)
        self.auto_normalize_action.setChecked(self._auto_normalize)
        self.auto_normalize_action.toggled.connect(self.set_auto_normalize)
        self.stacked_action = view.addAction("Stacked")
        self.stacked_action.setToolTip("Draw each curve normalized in a horizontal band of its own")
        self.stacked_action.setCheckable(True)
        self.stacked_action.toggled.connect(self.set_stacked)
        self.view_menu = view
        self._make_channel_actions()
        channels.insertActions(channels.actions()[0], self.channel_actions)
        channels.insertSeparator(channels.actions()[len(self.channel_actions)])
        by_name.update(
            {
                "flatten_handles": self.flatten_action,
                "equalize_handles": self.equalize_action,
                "normalize": self.normalize_action,
                "auto_normalize": self.auto_normalize_action,
                "stacked": self.stacked_action,
            }
        )
        self.plot_context_menu = self._plot_menu()
        self.channel_context_menu = QMenu(self)  # a channel row's right click
        self.channel_context_menu.setToolTipsVisible(True)
        self.channel_context_menu.addActions(self.channel_actions)
        self.channel_context_menu.addSeparator()
        self.channel_context_menu.addMenu(self.extrapolation_menu)
        self.channel_context_menu.addMenu(self.smoothing_menu)

    def _make_channel_actions(self) -> None:
        """The channel commands (issue 10 §1, issue 11 §2), named in ``actions_by_name`` so the
        window's Channel menu shows the same actions; a window adds its Add Channel in front."""
        made = []
        for name, text, slot, tip in (
            ("add_expression_channel", "Add &Expression Channel…", self.add_expression_channel,
             "Add a channel computed from an expression of frame, time and other channels"),
            ("convert_to_keys", "&Convert to Keys…", self.convert_to_keys,
             "Bake the selected expression channel to keys at a step (one undo step)"),
            ("rename_channel", "Re&name Channel…", self.rename_channel,
             "Rename the selected custom channel"),
            ("delete_channel", "De&lete Channel", self.delete_channel,
             "Delete the selected channel: its keys or its expression"),
        ):  # fmt: skip
            action = QAction(text, self)
            action.setObjectName(name)
            action.setToolTip(tip)
            action.setStatusTip(tip)
            action.triggered.connect(lambda _checked=False, slot=slot: slot())
            self.actions_by_name[name] = action
            made.append(action)
        self.channel_actions: list[QAction] = made
        """Add Expression Channel, Convert to Keys, Rename Channel, Delete Channel."""

    def _plot_menu(self) -> QMenu:
        """The plot's right-click menu: what applies to the keys under and around it."""
        menu = QMenu(self)
        menu.setToolTipsVisible(True)
        by_name = self.actions_by_name
        for name in ("insert", "delete", "copy", "paste"):
            menu.addAction(by_name[name])
        menu.addSeparator()
        for sub in (self.interpolation_menu, self.easing_menu, self.tangent_menu):
            menu.addMenu(sub)
        menu.addMenu(self.blend_menu)
        menu.addAction(self.flatten_action)
        menu.addAction(self.equalize_action)
        menu.addSeparator()
        menu.addMenu(self.extrapolation_menu)
        menu.addSeparator()
        for name in ("frame_all", "frame_selection"):
            menu.addAction(by_name[name])
        menu.addAction(self.normalize_action)
        menu.addAction(self.stacked_action)
        return menu

    def _plot_context_menu(self, ev: Any) -> None:
        """Right-click on the plot: a key not selected under the pointer is selected first
        (the menu acts on the selection), then the plot's menu opens there."""
        self.cancel_drag()
        hit = self._hit(ev.scenePos())
        selected = self.document.selected_keys
        if hit is not None and hit.kind == "key" and hit.index not in selected.get(hit.track, ()):
            self._gestures.click(hit, _modifiers(Qt.KeyboardModifier.NoModifier))
        self._check_channel_menus()
        self.plot_context_menu.popup(ev.screenPos().toPoint())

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

    # --- normalized and stacked drawing (``normalize``) ----------------------------------------

    @property
    def value_mode(self) -> str:
        """How values are drawn: "off" (as they are), "normalize" or "stacked"."""
        if self._stacked:
            return "stacked"
        return "normalize" if self._normalized else "off"

    @property
    def auto_normalize(self) -> bool:
        """Whether the normalization is measured again after every edit."""
        return self._auto_normalize

    def set_normalized(self, on: bool) -> None:
        """Draw each curve scaled to −1…1 (View ▸ Normalize), or as it is."""
        self._set_modes(normalized=bool(on))

    def set_stacked(self, on: bool) -> None:
        """Draw each curve normalized in a band of its own, the first listed at the top."""
        self._set_modes(stacked=bool(on))

    def set_auto_normalize(self, on: bool) -> None:
        """Measure the normalization again after every edit (on), or keep it as measured when
        normalizing began (off); turning it on measures again now."""
        self._auto_normalize = bool(on)
        if self.auto_normalize_action.isChecked() != self._auto_normalize:
            self.auto_normalize_action.setChecked(self._auto_normalize)
        if self._auto_normalize:
            self._refresh_maps()

    def value_map(self, key: TrackKey) -> ValueMap:
        """How a shown track's values are drawn (drawn = scale · value + offset)."""
        return self._maps.get(key, IDENTITY)

    def _set_modes(self, normalized: bool | None = None, stacked: bool | None = None) -> None:
        before = self.value_mode
        if normalized is not None:
            self._normalized = normalized
        if stacked is not None:
            self._stacked = stacked
        for action, on in (
            (self.normalize_action, self._normalized),
            (self.stacked_action, self._stacked),
        ):
            if action.isChecked() != on:
                action.setChecked(on)
        if self.value_mode == before:
            return
        self.cancel_drag()
        self._normals = {}
        self._refresh_maps(measure=True)
        labels = {"off": "", "normalize": "normalized", "stacked": "stacked, each band −1…1"}
        self.plot_item.setLabel("left", labels[self.value_mode], color=TEXT_DIM)
        self._frame_bounds(self._bounds(None), values_only=True)

    def _refresh_maps(self, measure: bool = False) -> None:
        """Give every shown item (and its ghost and buffer copies) its value map; ``measure``
        (or auto-normalize on): measure every normalization again, else only new tracks'."""
        mode = self.value_mode
        tracks = {key: item.track for key, item in self._items.items()}
        others: dict[TrackKey, ValueMap] = {}
        if mode == "off":
            self._normals = {}
        else:
            kept = {} if measure or self._auto_normalize else self._normals
            self._normals = {
                key: kept.get(key) or normalization(track) for key, track in tracks.items()
            }
            first, last = self.document.scene.frame_range
            for key, expression in self._expression_items.items():
                normal = kept.get(key)
                if normal is None:  # measured over the scene's frames, as Home frames it
                    values = expression.values_between(first, last)
                    low, high = (values.min(), values.max()) if values.size else (0.0, 0.0)
                    normal = range_normalization(float(low), float(high))
                others[key] = self._normals[key] = normal
            for key, rotation in self._rotation_items.items():
                normal = kept.get(key)
                if normal is None:  # its keys and the curve between
                    normal = IDENTITY
                    if rotation.samples[1].size:
                        (_, low), (_, high) = rotation.bounds()
                        normal = range_normalization(float(low), float(high))
                others[key] = self._normals[key] = normal
        shown = [key for key in self.channel_list.shown() if key in tracks or key in others]
        new = maps(tracks, mode, order=shown, fixed=self._normals, others=others)
        if new == self._maps:
            return
        self._maps = new
        for key, item in self._items.items():
            value_map = new[key]
            item.set_value_map(value_map.scale, value_map.offset)
        for key, expression in self._expression_items.items():
            value_map = new.get(key, IDENTITY)
            expression.set_value_map(value_map.scale, value_map.offset)
        for key, rotation in self._rotation_items.items():
            value_map = new.get(key, IDENTITY)
            rotation.set_value_map(value_map.scale, value_map.offset)
        self.copies.redraw()

    def _value_transform(self, key: TrackKey) -> QTransform:
        value_map = self.value_map(key)
        return QTransform(1.0, 0.0, 0.0, value_map.scale, 0.0, value_map.offset)

    # --- the gestures' view (``gestures.GestureView``) -------------------------------------------

    def editable(self, key: TrackKey) -> bool:
        """Whether a track is shown and unlocked: its keys can be picked and edited."""
        return key in self._items and not self.document.is_locked(*key)

    def keys_in(self, first: Point, second: Point) -> Selection:
        """The editable tracks' keys inside the box with these (frame, value) corners."""
        rect = QRectF(QPointF(*first), QPointF(*second))
        found: Selection = {}
        for key in self._editable():
            item = self._items[key]
            keys = item.keys_in(item.mapRectFromParent(rect))
            if keys:
                found[key] = keys
        return found

    def handles_in(self, first: Point, second: Point) -> HandleSelection:
        """The editable tracks' drawn handles inside the box with these (frame, value) corners."""
        rect = QRectF(QPointF(*first), QPointF(*second))
        found: HandleSelection = {}
        for key in self._editable():
            item = self._items[key]
            handles = item.handles_in(item.mapRectFromParent(rect))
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

    def show_easing_menu(self) -> None:
        """Pop up the easing-mode menu at the mouse (Ctrl+E)."""
        if self._editable_selection():
            self.easing_menu.popup(QCursor.pos())

    def _set_easing(self, direction: str) -> None:
        selection = self._editable_selection()
        if selection:
            self.document.set_easing(selection, direction)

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
        rows = self.channel_list.chosen()
        chosen = [key for key in self.channel_list.keyed() if key in rows and not locked(*key)]
        if rows and not chosen and any(self.channel_list.is_expression(key) for key in rows):
            return []  # only expression rows chosen: nothing to set (``_say_skipped`` says why)
        return chosen or list(self._editable_selection()) or self._editable()

    def _check_channel_menus(self) -> None:
        tracks = [self.document.track(*key) for key in self.channel_targets()]
        modes = {mode for track in tracks for mode in track.extrapolation}
        actions.check_menu(self.extrapolation_menu, modes)
        actions.check_menu(self.smoothing_menu, {track.smoothing for track in tracks})

    def _set_extrapolation(self, mode: str) -> None:
        targets = self.channel_targets()
        self._say_skipped(self._chosen_expressions())
        if targets:
            self.document.set_extrapolation(targets, mode)

    def _set_smoothing(self, name: str) -> None:
        targets = self.channel_targets()
        self._say_skipped(self._chosen_expressions())
        if targets:
            self.document.set_smoothing(targets, name)

    def _channel_context_menu(self, position: QPoint) -> None:
        """Right-click in the channel list: the channel commands, then Extrapolation and
        smoothing (a row clicked joins the chosen rows if it was not among them)."""
        row = self.channel_list.itemAt(position)
        if row is not None and not row.isSelected():
            self.channel_list.setCurrentItem(row)
        self.channel_context_menu.popup(self.channel_list.viewport().mapToGlobal(position))

    # --- channels: expression channels, add, convert, rename, delete ---------------------------

    def say(self, text: str) -> None:
        """Tell the user why a command did not act (``statusMessage``; the window's status
        bar shows it)."""
        self.last_message = text
        self.statusMessage.emit(text)

    def _chosen_expressions(self) -> list[TrackKey]:
        return [key for key in self.channel_list.chosen() if self.channel_list.is_expression(key)]

    def _say_skipped(self, keys: list[TrackKey]) -> None:
        if keys:
            names = ", ".join(f"{obj}.{channel}" for obj, channel in keys)
            self.say(f"Skipped {names}: an expression channel has no keys (Convert to Keys first)")

    def _sampler(self, key: TrackKey) -> Any:
        scene_of = lambda: self.document.scene  # noqa: E731  (the live scene at each call)
        return lambda frames: scene_of().expression_values([key], frames)[key]

    def _failed(self, key: TrackKey) -> Callable[[str], None]:
        """What an expression item calls when its evaluation starts failing: say why."""
        return lambda why: self.say(f"Cannot draw {key[0]}.{key[1]}: {why}")

    def expression_item(self, channel: str, obj: str | None = None) -> ExpressionItem | None:
        """The item drawing obj's expression channel (obj None: the active object's), or None
        if it is hidden or not listed."""
        key = self._key(channel, obj)
        return None if key is None else self._expression_items.get(key)

    def expression_tracks(self) -> list[TrackKey]:
        """The shown expression channels, in list order."""
        return list(self._expression_items)

    def selected_channel(self) -> TrackKey | None:
        """The channel the channel commands act on: the list's current row if it is selected,
        else the first selected row, else the document's active channel if listed."""
        chosen = self.channel_list.chosen()
        current = self.channel_list.current()
        if current is not None and current in chosen:
            return current
        if chosen:
            return chosen[0]
        active = self.document.active_channel
        return active if active in self.listed_tracks() else None

    def _attempt(self, doing: str, fn: Any) -> bool:
        try:
            fn()
        except ValueError as error:
            self.say(f"Cannot {doing}: {str(error).split(': ', 1)[-1]}")
            return False
        return True

    def add_expression_channel(self, channel: str | None = None, text: str | None = None) -> bool:
        """Give the active object a new expression channel, asking its name and expression
        when not given; a refusal (a taken name, a bad expression) is said."""
        obj = self.document.selected_object
        if obj is None:
            self.say("Cannot add an expression channel: select an object first")
            return False
        if channel is None:
            taken = self.document.scene_object(obj).channels
            names = ("expr", *(f"expr{i}" for i in range(1, len(taken) + 2)))
            start = next(n for n in names if n not in taken)
            name, ok = QInputDialog.getText(
                self, "Add expression channel", f"Channel of {obj!r}:", text=start
            )
            if not ok:
                return False
            channel = name.strip()
        if text is None:
            typed, ok = QInputDialog.getText(
                self, "Add expression channel", f"{obj}.{channel} =", text="sin(frame / 8)"
            )
            if not ok:
                return False
            text = typed
        name, expression = channel, text
        done = self._attempt(
            "add an expression channel",
            lambda: self.document.add_expression_channel(obj, name, expression),
        )
        if done:
            self.document.set_active_channel((obj, name))
        return done

    def convert_to_keys(self, step: float | None = None) -> bool:
        """Bake the selected expression channel to keys every ``step`` frames over the scene's
        range (asked, default 1, when not given): one undo step."""
        key = self.selected_channel()
        if key is None or key[1] not in self.document.scene_object(key[0]).expressions:
            what = "select an expression channel" if key is None else (
                f"{key[0]}.{key[1]} is not an expression channel")  # fmt: skip
            self.say(f"Cannot convert to keys: {what}")
            return False
        if step is None:
            chosen, ok = QInputDialog.getDouble(
                self, "Convert to keys", f"Key {key[0]}.{key[1]} every (frames):",
                1.0, 0.001, 1e6, 3,
            )  # fmt: skip
            if not ok:
                return False
            step = chosen
        size = step
        return self._attempt(
            "convert to keys", lambda: self.document.convert_to_keys(key[0], key[1], size)
        )

    def rename_channel(self, new: str | None = None) -> bool:
        """Rename the selected custom channel (asked when not given); a refusal is said."""
        key = self.selected_channel()
        if key is None:
            self.say("Cannot rename a channel: select one in the channel list")
            return False
        obj, old = key
        if self._refused_rotation(key, "rename"):
            return False
        if self.document.is_builtin_channel(obj, old):
            self.say(f"Cannot rename {obj}.{old}: built-in channels keep their names")
            return False
        if new is None:
            typed, ok = QInputDialog.getText(
                self, "Rename channel", f"New name of {obj}.{old}:", text=old
            )
            if not ok:
                return False
            new = typed.strip()
        name = new
        return self._attempt(
            "rename the channel", lambda: self.document.rename_channel(obj, old, name)
        )

    def delete_channel(self) -> bool:
        """Delete the selected channel (its keys or its expression), one undo step; a refusal
        (a locked track, a channel an expression reads) is said."""
        key = self.selected_channel()
        if key is None:
            self.say("Cannot delete a channel: select one in the channel list")
            return False
        if self._refused_rotation(key, "delete"):
            return False
        return self._attempt("delete the channel", lambda: self.document.delete_channel(*key))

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
        is removed with them (``Document.delete_keys``, Blender's emptied F-curve). With no such
        key selected, the selected rotation key goes."""
        selection = self._editable_selection()
        if selection:
            self.document.delete_keys(selection)
        elif self._rotation_items and self.document.selected_rotation_key is not None:
            self.document.delete_rotation_key(*self.document.selected_rotation_key)

    def insert_at_current_frame(self) -> None:
        """Insert a key at the current frame on the channels chosen in the list, else on the
        active object's shown channels (Blender's "only selected channels"), else on all shown.
        A chosen rotation row keys its object's rotation (one key of the three rows)."""
        chosen = self.channel_list.chosen()
        rotations = dict.fromkeys(k[0] for k in chosen if self.channel_list.is_rotation(k))
        for name in rotations:  # a rotation key is one key of its three rows
            self.document.insert_rotation_key(name, float(self.document.current_frame))
        chosen = [key for key in chosen if not self.channel_list.is_rotation(key)]
        if rotations and not chosen:
            return
        active = self.document.selected_object
        skipped = [key for key in chosen if self.channel_list.is_expression(key)]
        if not chosen:
            chosen = [key for key in self._items if key[0] == active] or list(self._items)
        keys = [key for key in chosen if self.editable(key)]
        if skipped:
            self._say_skipped(skipped)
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
            self._clipboard, self._objects, self.channel_list.keyed(), self.document.locked_tracks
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
        if self._rotation_drag is not None:
            self._rotation_drag.cancel()
            self._rotation_drag = None
        self._show_box()

    # --- following the document ----------------------------------------------------------------

    def _scene_replaced(self) -> None:
        self.cancel_drag()
        self.channel_list.forget()
        self.copies.forget()
        self._rebuild()
        self.frame_all()

    def _on_change(self, change: DocumentChange) -> None:
        """Follow a change by its records (``app.changes``); expression curves are evaluated
        again after any change (they may read what changed); measure the normalization again
        after it if auto-normalize is on (not mid-drag: the pointer's mapping stays as it
        began)."""
        self.slider.check()
        self._follow_change(change)
        if self._auto_normalize and self.value_mode != "off" and change.phase != LIVE:
            self._refresh_maps()

    def _follow_change(self, change: DocumentChange) -> None:
        if not change.redraws:
            return
        for expression in self._expression_items.values():
            expression.refresh()
        reshaped = [name for name in change.reshaped() if name in self._objects]
        if any("channels" in change.parts(name) for name in reshaped):
            self._rebuild()
            return
        if any("orientation" in change.parts(name) for name in reshaped):
            if self._rotation_rows_changed():
                self._rebuild()
                return
            self._refresh_rotations()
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
            if self._deferred:  # frames now from the key spans, values in the next turn
                first = min(float(item.track.frames[0]) for item in self._items.values())
                last = max(float(item.track.frames[-1]) for item in self._items.values())
                pad = max((last - first) * 0.05, 1.0)
                self.view_box.setXRange(first - pad, last + pad, padding=0.0)
                self._frame_deferred = True
            else:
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
            self.frame_line.follow(float(frame))

    def _view_resized(self) -> None:
        for item in self._items.values():
            item.resample()
        for expression in self._expression_items.values():
            expression.resample()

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
        for expression in self._expression_items.values():
            self.view_box.removeItem(expression)
        self._expression_items = {}
        for rotation in self._rotation_items.values():
            self.view_box.removeItem(rotation)
        self._rotation_items = {}
        self._sync_items()
        self._fit_channel_list()
        self.channelsChanged.emit()

    def _sync_items(self) -> None:
        """Make the curves follow the rows' Show toggles (the list itself stays as it is: a
        toggle arrives inside the list's own mouse handling, which must not lose its rows)."""
        selected, handles = self.document.selected_keys, self.document.selected_handles
        items: dict[TrackKey, TrackItem] = {}
        made: list[TrackItem] = []
        expressions: dict[TrackKey, ExpressionItem] = {}
        rotations: dict[TrackKey, RotationItem] = {}
        for key in self.channel_list.shown():
            if self.channel_list.is_rotation(key):
                drawn_rotation = self._rotation_items.pop(key, None)
                if drawn_rotation is None:
                    axis = ROTATION_AXES.index(key[1][-1])
                    drawn_rotation = RotationItem(key, axis, self.channel_list.colour(key))
                    drawn_rotation.setZValue(10)
                    self.view_box.addItem(drawn_rotation, ignoreBounds=True)
                rotations[key] = drawn_rotation
                continue
            if self.channel_list.is_expression(key):
                drawn = self._expression_items.pop(key, None)
                if drawn is None:
                    drawn = ExpressionItem(
                        key,
                        self.channel_list.colour(key),
                        self._sampler(key),
                        self._failed(key),
                    )
                    drawn.setZValue(9)
                    self.view_box.addItem(drawn, ignoreBounds=True)
                    drawn.resample()
                expressions[key] = drawn
                continue
            item = self._items.pop(key, None)
            if item is None:
                item = TrackItem(self.document.track(*key), self.channel_list.colour(key))
                made.append(item)
                item.setZValue(10)
                item.set_locked(self.document.is_locked(*key))
                self.view_box.addItem(item, ignoreBounds=True)
                item.resample()
                item.set_selected(selected.get(key, frozenset()), handles.get(key, frozenset()))
            items[key] = item
        for item in self._items.values():
            self.view_box.removeItem(item)
        for expression in self._expression_items.values():
            self.view_box.removeItem(expression)
        for rotation in self._rotation_items.values():
            self.view_box.removeItem(rotation)
        self._items = items
        self._expression_items = expressions
        self._rotation_items = rotations
        self._refresh_rotations()
        if big(sum(len(item.track) for item in made)):
            for item in made:
                item.defer_sampling()
            if not self._deferred:
                next_turn(self, self._sample_deferred)
            self._deferred += made
        self._maps = {key: value for key, value in self._maps.items() if key in items}
        self._refresh_maps()
        self.copies.show_for(items)
        self.velocity.set_keys(self.curve_targets())

    def _sample_deferred(self) -> None:
        """A big rebuild's next turn: the framing it waits for, or its next curve shown."""
        if self._frame_deferred:
            self._frame_deferred = False
            self._frame_bounds(self._bounds(None), values_only=True)
        else:
            items = [item for item in self._deferred if item.scene() is not None]
            if items:
                items.pop(0).sample_now()
            self._deferred = items
        if self._deferred or self._frame_deferred:
            next_turn(self, self._sample_deferred)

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
                bounds = item.track.bounds()
            elif key in selection:
                bounds = item.track.bounds(sorted(selection[key]))
            else:
                continue
            value_map = self.value_map(key)
            bounds[:, 1] = value_map.drawn(bounds[:, 1])  # where they are drawn
            corners.append(bounds)
        if selection is None and self._expression_items:
            first, last = self.document.scene.frame_range
            for key, expression in self._expression_items.items():
                values = np.asarray(
                    self.value_map(key).drawn(expression.values_between(first, last))
                )
                if values.size and np.all(np.isfinite(values)):
                    corners.append(np.array([[first, values.min()], [last, values.max()]]))
        if selection is None:
            for key, rotation in self._rotation_items.items():
                bounds = rotation.bounds()
                bounds[:, 1] = self.value_map(key).drawn(bounds[:, 1])
                corners.append(bounds)
        if not corners:
            return None
        stacked = np.concatenate(corners)
        low, high = stacked.min(axis=0), stacked.max(axis=0)
        if selection is None and all(len(item.track) < 2 for item in self._items.values()):
            # Single keys span no time: Home shows the scene's frames with them (Blender's).
            start, end = self.document.scene.frame_range
            low[0], high[0] = min(low[0], start), max(high[0], end)
        return np.array([low, high])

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
        elif self.frame_axis is None or not self.frame_axis.held:
            self.view_box.setRange(xRange=x_range, yRange=y_range, padding=padding)
        else:  # the frames through the held shared axis (``FrameAxis.hold``): moved once
            self.view_box.setYRange(*y_range, padding=padding)
            first, last = x_range
            pad = (last - first) * padding  # as ViewBox.setRange pads
            self.frame_axis.set_range(first - pad, last + pad)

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
        rotation = self._rotation_hit(scene_pos, hit)
        if rotation is not None:
            if not ev.double():
                self.document.set_selected_keys({})
                self.document.set_selected_rotation_key(rotation[0][0], rotation[1])
            return
        if not modifiers.shift and not modifiers.ctrl:
            self.document.set_selected_rotation_key(None)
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
        if self._rotation_drag is not None and not ev.isStart():
            self._rotation_drag_move(point, pixels, modifiers)
            if ev.isFinish():
                self._rotation_drag.finish()
                self._rotation_drag = None
            return
        if ev.isStart():
            self.cancel_drag()
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            if not self._objects:
                return
            hit = self._hit(press)
            rotation = self._rotation_hit(press, hit)
            if rotation is not None:
                self._start_rotation_drag(rotation, press)
                self._rotation_drag_move(point, pixels, modifiers)
                return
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

    # --- keyed rotations: three Euler curves per object (``rotation_item``) --------------------

    def rotation_item(self, axis: str, obj: str | None = None) -> RotationItem | None:
        """The item drawing obj's "rotation.<axis>" curve (obj None: the active object's), or
        None if it is hidden or not listed."""
        key = self._key(f"rotation.{axis}", obj)
        return None if key is None else self._rotation_items.get(key)

    def rotation_tracks(self) -> list[TrackKey]:
        """The shown rotation rows, in list order."""
        return list(self._rotation_items)

    def _rotation_rows_changed(self) -> bool:
        wanted = [key for name in self._objects for key in rotation_keys(self.document, name)]
        return wanted != self.channel_list.rotation_rows()

    def _refresh_rotations(self) -> None:
        """Sample each listed keyed rotation again (after an edit or another Euler order)."""
        document = self.document
        chosen = document.selected_rotation_key
        by_object: dict[str, list[RotationItem]] = {}
        for item in self._rotation_items.values():
            by_object.setdefault(item.key[0], []).append(item)
        for name, items in by_object.items():
            mode = document.keyed_orientation(name)
            if mode is None:
                continue
            frames, angles, at_keys = euler_curves(mode, document.euler_order(name))
            for item in items:
                a = item.axis
                item.set_curve(frames, angles[:, a], np.asarray(mode.frames), at_keys[:, a])
                item.set_selected(chosen[1] if chosen is not None and chosen[0] == name else None)
        for key in self.channel_list.rotation_rows():
            self.channel_list.follow_key_count(key)

    def _picks(self, scene_pos: QPointF) -> bool:
        """Whether a press there would pick a key, handle or rotation key."""
        hit = self._hit(scene_pos)
        return hit is not None or self._rotation_hit(scene_pos, None) is not None

    def _rotation_hit(self, scene_pos: QPointF, hit: Hit | None) -> tuple[TrackKey, int] | None:
        """(row, key index) of the rotation key nearest a scene position, if nearer than the
        track key or handle ``hit`` (a tie goes to the track)."""
        best: tuple[float, TrackKey, int] | None = None
        for key, item in self._rotation_items.items():
            found = item.hit(scene_pos)
            if found is not None and (best is None or found[0] < best[0]):
                best = (found[0], key, found[1])
        if best is None:
            return None
        if hit is not None:
            track = self._items[hit.track].hit(scene_pos)
            if track is not None and track.distance <= best[0]:
                return None
        return best[1], best[2]

    def _start_rotation_drag(self, rotation: tuple[TrackKey, int], press: QPointF) -> None:
        (obj, channel), index = rotation
        mode = self.document.keyed_orientation(obj)
        if mode is None:
            return
        others = np.delete(np.asarray(mode.frames), index)

        def snap(anchor: tuple[float, float]) -> Any:
            return key_snap(
                self.snapping,
                anchor,
                fps=self.document.scene.fps,
                current_frame=float(self.document.current_frame),
                key_frames=np.concatenate([self.key_frames({}), others]),
                value_step=self.value_step(),
            )

        self.document.set_selected_keys({})
        self._rotation_dragged = (obj, channel)
        self._rotation_drag = start_rotation_drag(
            self.document,
            obj,
            index,
            ROTATION_AXES.index(channel[-1]),
            self._in_degrees(self._view_point(press)),
            snap,
            self.say,
        )

    def _rotation_drag_move(self, point: Point, pixels: Point, modifiers: Modifiers) -> None:
        if self._rotation_drag is not None:
            self._rotation_drag.move(self._in_degrees(point), pixels, modifiers)

    def _in_degrees(self, point: Point) -> Point:
        """A view point (frame, drawn value) on the dragged rotation curve as (frame, degrees):
        the curve may be drawn normalized or stacked."""
        key = self._rotation_dragged
        value_map = IDENTITY if key is None else self.value_map(key)
        return (point[0], value_map.value(point[1]))

    def _make_rotation_menu(self) -> None:
        """Channel ▸ Euler Order (and the channel list's right click): the order the active
        object's rotation keys read in (view state; the keys stay quaternions)."""
        menu = QMenu("Euler &Order", self)
        menu.setToolTipsVisible(True)
        menu.setToolTip("How the active object's keyed rotation reads as three angles")
        for order in EULER_ORDERS:
            action = menu.addAction(order.upper())
            action.setCheckable(True)
            action.setData(order)
            action.setToolTip(f"Read rotation keys as {order.upper()} (the {order[0]} turn first)")
            action.triggered.connect(lambda _checked=False, o=order: self.set_euler_order(o))
        menu.aboutToShow.connect(self._check_rotation_menu)
        self.euler_order_menu = menu
        self.channel_menu.addSeparator()
        self.channel_menu.addMenu(menu)
        self.channel_context_menu.addMenu(menu)

    def _rotation_object(self) -> str | None:
        """The object whose Euler order the menu sets: the selected channel's if it is a
        rotation row, else the active object's if its orientation is keyed."""
        key = self.selected_channel()
        if key is not None and self.channel_list.is_rotation(key):
            return key[0]
        active = self.object_name
        if active is not None and self.document.keyed_orientation(active) is not None:
            return active
        return None

    def _check_rotation_menu(self) -> None:
        name = self._rotation_object()
        order = None if name is None else self.document.euler_order(name)
        for action in self.euler_order_menu.actions():
            action.setChecked(action.data() == order)
            action.setEnabled(name is not None)

    def set_euler_order(self, order: str) -> bool:
        """Read the rotation keys of ``_rotation_object`` in this order; said and False if no
        listed object has a keyed rotation."""
        name = self._rotation_object()
        if name is None:
            self.say("Cannot set the Euler order: the active object has no rotation keys")
            return False
        self.document.set_euler_order(name, order)
        return True

    def _refused_rotation(self, key: TrackKey, doing: str) -> bool:
        """Say why a rotation row cannot be renamed or deleted as a channel (it is a view of the
        keyed orientation); True if key is one."""
        if not self.channel_list.is_rotation(key):
            return False
        self.say(
            f"Cannot {doing} {key[0]}.{key[1]}: it is a view of the keyed orientation "
            "(Delete removes the selected rotation key)"
        )
        return True
