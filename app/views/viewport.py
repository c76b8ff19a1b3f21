"""The 3D viewport: the scene at the current frame, drawn by ``app.views.scene_painter``.

The widget is the interactive part; a ``ScenePainter`` over the document (its poses at the current
frame, shared through ``document.world_poses()``, and its selection) does the drawing — the same
one every render makes, so what the animator sees is what a render shows. Poses drawn by the last
paint are kept in ``drawn_poses``. The widget draws every part of a render but the frame ticks
(a render's default; they would halve the editor's playback rate) — except the selected object's
timed path's: a tick at every frame, coloured by speed as the path view colours its path
(``ScenePainter.timing_ticks``, one batch of segments per colour).

Mouse: left drag orbits, middle drag (or Shift + left drag) pans, the wheel zooms, a click on an
object selects it. The selected object carries the move/rotate gizmo (``app.views.gizmo``): a drag
of an arrow, a plane handle or a ring moves or turns it through ``app.pose_edit.PoseEdit`` (one
undo step; keyed at the current frame with auto-key on; Ctrl snaps; Esc or a right click cancels;
the status bar says so while it runs). A drag of one of those frame ticks (pressed within
``TICK_RADIUS`` pixels, where the gizmo is not) retimes that frame so the object is at the path
point nearest the pointer then (``app.views.tick_drag``, the path view's tick drag: an ease
re-solved keeping its kind when it can, a distance-time track's key there moved or added), live,
the other ticks following; one undo step, Esc or a right click cancels, the status bar shows the
drag's hint. A press on a tick that does not move is a click (it picks the object there). Unkeyed
values (auto-key off) show at the object as an
orange ring. A right click elsewhere opens the menu of what applies there (``context_menu``).
``C`` (or the Camera button) looks through the scene camera; orbiting, panning
or zooming from there leaves the camera view where the camera stands. Home frames the scene.
QOpenGLWidget cannot render offscreen, hence QPainter (design.md §6). The background, ground grid
and root paths are drawn into a cached pixmap that is redrawn only when they change (view, size,
bounds, selection, a path); a path that just changed, and every child's path (carried by its
moving parent), is drawn over it at each paint, with the models.

The gizmo runs along the world axes (Global) or, with the Local button (or the right-click menu's
Local Gizmo Axes) on, along the selected object's own axes at the current frame, as Blender's
transform orientations (``gizmo_orientation``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import (
    QAction,
    QColor,
    QContextMenuEvent,
    QKeyEvent,
    QKeySequence,
    QMouseEvent,
    QPainter,
    QPaintEvent,
    QPen,
    QResizeEvent,
    QWheelEvent,
)
from PySide6.QtWidgets import QMainWindow, QMenu, QToolButton, QWidget

from app import theme
from app.changes import DocumentChange
from app.pose_edit import PoseEdit, key_position, moved_rest
from app.views import gizmo
from app.views.drag import Drag, Modifiers
from app.views.projection import OrbitCamera, View
from app.views.scene_painter import (
    MODEL_TRIANGLES,
    ScenePainter,
    TimingTicks,
    camera_view,
    polygon_of,
)
from app.views.staged import big, key_count, next_turn
from app.views.tick_drag import retime_text, tick_drag
from core.curve import FloatArray
from core.quaternion import Quaternion
from core.render import RenderSettings
from core.retiming import fraction_nearest, timing_through
from core.scene import (
    FOV_CHANNEL,
    MORPH_CHANNEL,
    POSITION_CHANNELS,
    SCALE_CHANNEL,
    VISIBLE_CHANNEL,
    Scene,
)
from core.timing import TrackTiming

__all__ = ["MODEL_TRIANGLES", "TICK_RADIUS", "Viewport"]

CLICK_RADIUS = 12.0
"""A click this close (pixels) to an object's projected origin selects it."""
TICK_RADIUS = 5.0
"""A press this close (pixels) to a frame tick of the selected timed path grabs it."""
DRAG_THRESHOLD = 3

"""A press that moves less than this many pixels is a click."""


_DRAWN_CHANNELS = frozenset({SCALE_CHANNEL, VISIBLE_CHANNEL, FOV_CHANNEL, MORPH_CHANNEL})
"""Channels drawn otherwise than by the poses they give (a size, a visibility, a zoom, a shape)."""


def _same_poses(
    drawn: dict[str, tuple[FloatArray, Quaternion]], now: dict[str, tuple[Any, Any]]
) -> bool:
    """Whether every object's world pose is the one drawn (exactly)."""
    if drawn.keys() != now.keys():
        return False
    return all(np.array_equal(drawn[n][0], p) and drawn[n][1] == q for n, (p, q) in now.items())


class _DocumentSource:
    """The document as a ``SceneSource``: its scene, poses, selection and current frame."""

    def __init__(self, document: Any) -> None:
        self._document = document

    @property
    def scene(self) -> Scene:
        scene: Scene = self._document.scene
        return scene

    @property
    def extent_frame(self) -> float:
        return float(self._document.current_frame)

    @property
    def selected_object(self) -> str | None:
        selected: str | None = self._document.selected_object
        return selected

    def poses(self, frame: float) -> dict[str, tuple[FloatArray, Quaternion]]:
        poses: dict[str, tuple[FloatArray, Quaternion]] = self._document.world_poses(frame)
        return poses


class Viewport(QWidget):
    """A perspective view of the document's scene at its current frame; orbit, pan and zoom."""

    cameraViewChanged = Signal(bool)
    """Emitted when looking through the scene camera starts (True) or ends (False)."""

    def __init__(self, document: Any, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self.orbit = OrbitCamera()
        """The free (orbiting) camera: view state only, never part of the scene."""
        self.painter = ScenePainter(_DocumentSource(document), RenderSettings(ticks=False))
        """The drawing (a render's), with every part but the frame ticks: on the showcase they
        cost about 10 ms a paint, half a drag step's or a playback frame's budget."""
        self._through_camera = False
        self._orbit_view: tuple[tuple, View] | None = None
        self._view_touched = False
        self._framing_pending = False
        self._press: QPointF | None = None
        self._last_pos = QPointF()
        self._drag: str | None = None
        self._moved = False
        self._gizmo_drag: tuple[str, PoseEdit, np.ndarray, QPointF, np.ndarray] | None = None
        self._gizmo_orientation = "global"
        self._no_menu = False
        self.drawn_gizmo: gizmo.GizmoShape | None = None
        """The gizmo the last paint drew (over the selected object), or None."""
        self.drawn_unkeyed: tuple[str, ...] = ()
        """The objects the last paint marked as having unkeyed values."""
        self.gizmo_handle: str | None = None
        """The gizmo handle being dragged, or None."""
        self.drawn_ticks: TimingTicks | None = None
        """The selected timed path's frame ticks the last paint drew, or None."""
        self._tick_press: tuple[int, QPointF] | None = None  # a press on a tick, not yet a drag
        self._tick_drag: Drag | None = None
        self.retimed_frame: float | None = None
        """The frame a tick drag retimes while it runs, or None."""

        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMinimumSize(240, 120)
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent)

        self.camera_action = QAction("Camera view", self)
        self.camera_action.setCheckable(True)
        self.camera_action.setShortcut(QKeySequence(Qt.Key.Key_C))
        self.camera_action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        self.camera_action.setToolTip("Look through the scene camera (C)")
        self.camera_action.toggled.connect(self.set_camera_view)
        self.addAction(self.camera_action)
        self.frame_action = QAction("Frame all", self)
        self.frame_action.setShortcut(QKeySequence(Qt.Key.Key_Home))
        self.frame_action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        self.frame_action.setToolTip("Frame the whole scene (Home)")
        self.frame_action.triggered.connect(self.frame_all)
        self.addAction(self.frame_action)

        self.local_axes_action = QAction("Local Gizmo Axes", self)
        self.local_axes_action.setObjectName("viewport_local_axes")
        self.local_axes_action.setCheckable(True)
        self.local_axes_action.setToolTip(
            "Gizmo orientation: on, Local (the selected object's own axes at the current frame);"
            " off, Global (the world axes)"
        )
        self.local_axes_action.toggled.connect(
            lambda on: self.set_gizmo_orientation("local" if on else "global")
        )
        self._local_button = QToolButton(self)
        self.local_axes_action.setIconText("Local")  # the button's text; the menu's is longer
        self._local_button.setDefaultAction(self.local_axes_action)
        self._local_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self._local_button.setStyleSheet(
            f"QToolButton:checked {{ background: {theme.ACCENT}; color: #ffffff;"
            f" border: 1px solid {theme.ACCENT}; }}"
        )

        self._camera_button = QToolButton(self)
        self._camera_button.setDefaultAction(self.camera_action)
        self._camera_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        # Checked, the button is lit (the theme's plain buttons look the same either way).
        self._camera_button.setStyleSheet(
            f"QToolButton:checked {{ background: {theme.ACCENT}; color: #ffffff;"
            f" border: 1px solid {theme.ACCENT}; }}"
        )
        self.camera_action.toggled.connect(self._show_camera_state)

        self._selection_drawn = (document.selected_object, document.selected_objects)
        document.currentFrameChanged.connect(self._frame_changed)
        document.changed.connect(self._on_change)
        document.sceneReplaced.connect(self._scene_replaced)
        document.selectionChanged.connect(self._selection_changed)
        document.pendingChanged.connect(self._pending_changed)
        self._scene_replaced()

    def _pending_changed(self) -> None:
        """Unkeyed values came or went: scales are evaluated again (one may be unkeyed)."""
        self.painter.forget_scale(None)
        self.update()

    def _show_camera_state(self, on: bool) -> None:
        self.camera_action.setToolTip(
            "Looking through the scene camera: C or click to leave it"
            if on
            else "Look through the scene camera (C)"
        )

    @property
    def camera_button(self) -> QToolButton:
        """The Camera view button (checkable: lit while looking through the camera)."""
        return self._camera_button

    # -- public view state ------------------------------------------------------------------

    @property
    def camera_view(self) -> bool:
        """True while looking through the scene camera."""
        return self._through_camera

    def set_camera_view(self, on: bool) -> None:
        """Look through the scene camera (its position, orientation and fov) or leave it."""
        on = bool(on) and self._document.scene.camera is not None
        if on != self.camera_action.isChecked():
            self.camera_action.setChecked(on)  # re-enters here through toggled
            return
        if on == self._through_camera:
            return
        self._through_camera = on
        self.update()
        self.cameraViewChanged.emit(on)

    def current_view(self) -> View:
        """The projection the next paint uses (the scene camera's or the orbit camera's)."""
        w, h = max(1, self.width()), max(1, self.height())
        camera = self._document.scene.camera
        if self._through_camera and camera is not None:
            frame = self._document.current_frame
            with self._document.showing_unkeyed():  # an unkeyed fov zooms
                return camera_view(camera, self._poses()[camera.name], frame, w, h)
        orbit = self.orbit
        key = (orbit.target.tobytes(), orbit.yaw, orbit.pitch, orbit.distance, orbit.fov, w, h)
        if self._orbit_view is None or self._orbit_view[0] != key:
            self._orbit_view = (key, orbit.view(w, h))
        return self._orbit_view[1]

    def project(self, points: Any) -> FloatArray:
        """Widget pixel coordinates (N, 2) of world points through ``current_view`` (NaN behind)."""
        xy, _ = self.current_view().project(np.asarray(points, dtype=np.float64).reshape(-1, 3))
        return xy

    def frame_all(self) -> None:
        """Aim the orbit camera so every path and object fits the view (leaves the camera view)."""
        self.set_camera_view(False)
        self._frame_bounds()
        self.update()

    def _frame_bounds(self) -> None:
        self._view_touched = False
        self._framing_pending = False
        self.orbit.frame(self._extent_points(), max(1, self.width()) / max(1, self.height()))

    # -- document signals -------------------------------------------------------------------

    def _frame_changed(self, _frame: float) -> None:
        self.update()

    def _on_change(self, change: DocumentChange) -> None:
        """Follow an edit by its records (``app.changes``)."""
        structure = change.structure
        if structure is not None:  # objects came, went or changed names or parents
            if (
                structure.renamed
                or structure.reordered
                or set(structure.objects)
                - {
                    *structure.added,
                    *structure.removed,
                }
            ):
                self._invalidate(None)  # a rename or re-parent moves what others draw
            else:
                for name in (*structure.added, *structure.removed):
                    self._invalidate(name)  # the rest keep their paths (and the cached layer)
            has_camera = self._document.scene.camera is not None
            self.camera_action.setEnabled(has_camera)
            if not has_camera:
                self.set_camera_view(False)
            return
        change.dispatch(self._track_changed, self._object_changed, self._settings_changed)

    def _selection_changed(self) -> None:
        """Repaint when the selected objects changed (keys chosen in the graph editor draw
        nothing here)."""
        document = self._document
        shown = (document.selected_object, document.selected_objects)
        if shown != self._selection_drawn:
            self._selection_drawn = shown
            self.update()

    def _track_changed(self, name: str, channel: str) -> None:
        if channel in POSITION_CHANNELS:
            self._invalidate(name)
            return
        # The path stays; a scale or a parent's rotation may move the bounds.
        self.painter.forget_bounds()
        self.painter.forget_ticks(name)  # a track may time the motion along the path
        if channel == SCALE_CHANNEL:
            self.painter.forget_scale(name)
        obj = self._document.scene_object(name)
        timed = isinstance(getattr(obj.position, "timing", None), TrackTiming)  # ticks may move
        if (
            channel in _DRAWN_CHANNELS
            or timed
            or self._document.scene.read_by_expression(name, channel)
        ):
            self.update()
            return
        # A bank or a custom channel only turns things: unchanged where the current frame is
        # (a slider editing other keys), the picture is too.
        drawn, frame = self.painter.drawn_poses, self.painter.drawn_frame
        if frame != self._document.current_frame or not _same_poses(drawn, self._poses()):
            self.update()

    def _object_changed(self, name: str) -> None:
        self._invalidate(name)

    def _settings_changed(self) -> None:
        self._invalidate(None)  # track-driven trajectories span the frame range

    def _scene_replaced(self) -> None:
        self._invalidate(None)
        has_camera = self._document.scene.camera is not None
        self.camera_action.setEnabled(has_camera)
        if not has_camera:
            self.set_camera_view(False)
        # Framing samples every path: done in the next event-loop turn (or before the first
        # paint or mouse use), not in the turn that replaced the scene with the other views.
        self._view_touched = False
        self._framing_pending = True
        next_turn(self, lambda: self._frame_if_pending(staged=True))

    def _frame_if_pending(self, *, staged: bool = False) -> None:
        """Frame the new scene if nothing moved the view since; staged (its timer): a big
        scene's paths are sampled one per turn first."""
        if staged and self._framing_waits() and self.painter.prepare_framing_step():
            next_turn(self, lambda: self._frame_if_pending(staged=True))
            return
        if self._framing_pending and not self._view_touched:
            self._frame_bounds()
            self.update()
        self._framing_pending = False

    def _framing_waits(self) -> bool:
        """True while a big scene (``staged.BIG_SCENE_KEYS``) waits for its framing: its paints
        show the background until then (framing samples every path, a turn each)."""
        if not self._framing_pending or self._view_touched:
            return False
        return big(key_count(self.painter.nodes().values()))

    def _invalidate(self, name: str | None) -> None:
        """Forget cached geometry: one object's path (name) or everything (None)."""
        self.painter.invalidate(name)
        self.update()

    # -- what the painter keeps ---------------------------------------------------------------

    @property
    def drawn_poses(self) -> dict[str, tuple[FloatArray, Quaternion]]:
        """Object name → (world position, orientation) as drawn by the last paint."""
        return self.painter.drawn_poses

    @property
    def drawn_frame(self) -> float | None:
        """The frame the last paint showed."""
        return self.painter.drawn_frame

    @property
    def layer_renders(self) -> int:
        """How many times the cached layer (background, ground grid, still root paths) was drawn."""
        return self.painter.layer_renders

    @property
    def layer_paths(self) -> tuple[str, ...]:
        """The paths in the cached layer; every other path is drawn on top of it at each paint."""
        return self.painter.layer_paths

    def _poses(self) -> dict[str, tuple[FloatArray, Quaternion]]:
        """scene.evaluate at the current frame, shared through the document's pose cache."""
        poses: dict[str, tuple[FloatArray, Quaternion]] = self._document.world_poses()
        return poses

    def _extent_points(self) -> FloatArray:
        return self.painter.extent_points()

    def _bounds(self) -> tuple[FloatArray, FloatArray]:
        return self.painter.bounds()

    def _grid_spec(self) -> tuple[float, int, int, int, int]:
        return self.painter.grid_spec()

    # -- painting -----------------------------------------------------------------------------

    def paintEvent(self, event: QPaintEvent) -> None:
        if self._framing_waits():
            QPainter(self).fillRect(self.rect(), QColor(self.painter.settings.background))
            return
        self._frame_if_pending()
        view = self.current_view()
        self.painter.font = self.font()
        painter = QPainter(self)
        try:
            with self._document.showing_unkeyed():  # an unkeyed scale draws so
                self.painter.paint(
                    painter,
                    view,
                    float(self._document.current_frame),
                    through_camera=self._through_camera,
                    layered=True,
                    dpr=self.devicePixelRatioF(),
                )
            self._paint_overlay(painter, view)
        finally:
            painter.end()

    def _paint_overlay(self, painter: QPainter, view: View) -> None:
        """The selected timed path's frame ticks, the unkeyed markers and the selected object's
        gizmo, over the scene."""
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        ticks = None
        if self.painter.settings.paths:
            ticks = self.painter.timing_ticks(view, float(self._document.current_frame))
            if ticks is not None:
                self.painter.draw_timing_ticks(painter, ticks, self.retimed_frame)
        self.drawn_ticks = ticks
        poses = self._poses()
        document = self._document
        unkeyed: tuple[str, ...] = ()
        if document.has_pending():  # (a crowd's hundred names are not asked for nothing)
            unkeyed = tuple(name for name in poses if document.has_pending(name))
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(QPen(QColor(gizmo.UNKEYED_COLOR), 2.0))
        for name in unkeyed:
            xy = self.project(poses[name][0])[0]
            if np.all(np.isfinite(xy)):
                painter.drawEllipse(QPointF(*xy), 14.0, 14.0)
                painter.drawText(QPointF(xy[0] - 60.0, xy[1] + 30.0), "unkeyed")
        self.drawn_unkeyed = unkeyed
        self.drawn_gizmo = shape = self._gizmo_shape(view)
        if shape is None:
            return
        grabbed = self.gizmo_handle
        colours = {axis: QColor(theme.AXIS_COLORS[axis]) for axis in "xyz"}
        for name, line in shape.rings.items():
            colour = QColor(theme.SELECTION) if name == grabbed else colours[name[1]]
            painter.setPen(QPen(colour, 2.0 if name == grabbed else 1.0))
            finite = np.all(np.isfinite(line), axis=1)
            painter.drawPolyline(polygon_of(line[finite]))
        for name, corners in shape.planes.items():
            colour = QColor(colours[next(a for a in "xyz" if a not in name)])
            if name == grabbed:
                colour = QColor(theme.SELECTION)
            painter.setPen(QPen(colour, 1.0))
            fill = QColor(colour)
            fill.setAlpha(110)
            painter.setBrush(fill)
            painter.drawPolygon(polygon_of(corners))
        painter.setBrush(Qt.BrushStyle.NoBrush)
        for name, ends in shape.arrows.items():
            colour = QColor(theme.SELECTION) if name == grabbed else colours[name]
            painter.setPen(QPen(colour, 2.0))
            a, b = QPointF(*ends[0]), QPointF(*ends[1])
            painter.drawLine(a, b)
            painter.setBrush(colour)
            painter.drawEllipse(b, 4.0, 4.0)
            painter.setBrush(Qt.BrushStyle.NoBrush)

    def _gizmo_shape(self, view: View) -> gizmo.GizmoShape | None:
        """The gizmo of the selected object (none in the camera view or without a selection)."""
        name = self._document.selected_object
        poses = self._poses()
        if name is None or name not in poses or self._through_camera:
            return None
        if self._gizmo_drag is not None:  # the axes and pivot of the press, while it drags
            pivot, axes = self._gizmo_drag[2], self._gizmo_drag[4]
        else:
            pivot, axes = poses[name][0], self.gizmo_axes()
        mode = self._document.scene_object(name).orientation
        turns = type(mode).__name__ in ("FixedOrientation", "KeyedOrientation")
        return gizmo.shape(view, pivot, rings=turns, axes=axes)

    @property
    def gizmo_orientation(self) -> str:
        """The gizmo's transform orientation (``gizmo.ORIENTATIONS``): "global" (the world
        axes) or "local" (the selected object's own axes at the current frame); view state,
        kept while the viewport lives."""
        return self._gizmo_orientation

    def set_gizmo_orientation(self, name: str) -> None:
        """Draw and drag the gizmo along the world axes ("global") or the selected object's own
        ("local"); the Local button and menu item follow."""
        if name not in gizmo.ORIENTATIONS:
            raise ValueError(f"orientation: expected one of {gizmo.ORIENTATIONS}, got {name!r}")
        self._gizmo_orientation = name
        if self.local_axes_action.isChecked() != (name == "local"):
            self.local_axes_action.setChecked(name == "local")
        self.update()

    def gizmo_axes(self) -> np.ndarray:
        """The gizmo's axes now (rows x, y, z in the world): the world's, or in the local
        orientation the selected object's world orientation at the current frame (its unkeyed
        one while it has one)."""
        name = self._document.selected_object
        poses = self._poses()
        if self._gizmo_orientation == "global" or name is None or name not in poses:
            return np.eye(3)
        return gizmo.local_axes(poses[name][1])

    # -- layout -----------------------------------------------------------------------------

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        hint = self._camera_button.sizeHint()
        x = self.width() - hint.width() - 6
        self._camera_button.setGeometry(x, 6, hint.width(), hint.height())
        local = self._local_button.sizeHint()
        self._local_button.setGeometry(x - local.width() - 4, 6, local.width(), hint.height())
        if not self._view_touched:
            self._frame_bounds()  # keep the scene framed until the user moves the view

    # -- mouse ------------------------------------------------------------------------------

    def mousePressEvent(self, event: QMouseEvent) -> None:
        self._frame_if_pending()
        button = event.button()
        self._no_menu = False  # only the right click that cancels a drag opens no menu
        if self._gizmo_drag is not None or self._tick_press is not None:
            if button == Qt.MouseButton.RightButton:  # cancels the drag, opens no menu
                self.cancel_gizmo_drag()
                self.cancel_tick_drag()
                self._no_menu = True
            event.accept()
            return
        if button == Qt.MouseButton.LeftButton and self._start_gizmo_drag(event.position()):
            event.accept()
            return
        shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        if button == Qt.MouseButton.LeftButton and not shift:
            index = self.tick_at(event.position())
            if index is not None:
                self._tick_press = (index, QPointF(event.position()))
                event.accept()
                return
        if button == Qt.MouseButton.LeftButton:
            self._drag = "pan" if shift else "orbit"
        elif button == Qt.MouseButton.MiddleButton:
            self._drag = "pan"
        else:
            super().mousePressEvent(event)
            return
        self._press = event.position()
        self._last_pos = event.position()
        self._moved = False
        event.accept()

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if self._gizmo_drag is not None:
            ctrl = bool(event.modifiers() & Qt.KeyboardModifier.ControlModifier)
            self._gizmo_move(event.position(), ctrl)
            event.accept()
            return
        if self._tick_press is not None:
            self._tick_move(event)
            event.accept()
            return
        if self._drag is None or self._press is None:
            super().mouseMoveEvent(event)
            return
        pos = event.position()
        if not self._moved:
            offset = pos - self._press
            if abs(offset.x()) + abs(offset.y()) < DRAG_THRESHOLD:
                return
            self._moved = True
        delta = pos - self._last_pos
        self._last_pos = pos
        self._leave_camera_view()
        self._view_touched = True
        if self._drag == "orbit":
            self.orbit.orbit(delta.x(), delta.y())
        else:
            self.orbit.pan(delta.x(), delta.y(), max(1, self.height()))
        self.update()
        event.accept()

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        if self._gizmo_drag is not None:
            if event.button() == Qt.MouseButton.LeftButton:
                self._end_gizmo_drag(commit=True)
            event.accept()
            return
        if self._tick_press is not None:
            if event.button() == Qt.MouseButton.LeftButton:
                self._end_tick_drag(event.position())
            event.accept()
            return
        if self._drag is None:
            super().mouseReleaseEvent(event)
            return
        if not self._moved and event.button() == Qt.MouseButton.LeftButton:
            self._select_at(event.position())
        self._drag = None
        self._press = None
        event.accept()

    def wheelEvent(self, event: QWheelEvent) -> None:
        self._frame_if_pending()
        steps = event.angleDelta().y() / 120.0
        if steps == 0.0:
            event.ignore()
            return
        self._leave_camera_view()
        self._view_touched = True
        self.orbit.zoom(steps)
        self.update()
        event.accept()

    def _leave_camera_view(self) -> None:
        """Continue from where the scene camera stands with the orbit camera."""
        if not self._through_camera:
            return
        view = self.current_view()
        self.orbit.look_from(view.eye, view.forward)
        self.set_camera_view(False)

    def _select_at(self, pos: QPointF) -> None:
        # A click on empty space deselects (Blender's click-select).
        self._document.set_selected_object(self.object_at(pos))

    # -- the gizmo ----------------------------------------------------------------------------

    def _status(self, text: str) -> None:
        window = self.window()
        if isinstance(window, QMainWindow):
            if text:
                window.statusBar().showMessage(text)
            else:
                window.statusBar().clearMessage()

    def _start_gizmo_drag(self, pos: QPointF) -> bool:
        """Grab the gizmo handle under the pointer, if any (a press elsewhere returns False)."""
        shape = self._gizmo_shape(self.current_view())
        if shape is None:
            return False
        handle = gizmo.hit_handle(shape, (pos.x(), pos.y()))
        name = self._document.selected_object
        if handle is None or name is None:
            return False
        doing = "Rotate" if handle in gizmo.RINGS else "Move"
        try:
            edit = PoseEdit(self._document, name, f"{doing} {name!r}")
        except ValueError as error:
            self._status(f"Cannot {doing.lower()}: {error}")
            return False
        pivot = np.asarray(self._poses()[name][0], dtype=np.float64)
        self._gizmo_drag = (handle, edit, pivot, QPointF(pos), self.gizmo_axes())
        self.gizmo_handle = handle
        self._show_drag_status(handle, None, ctrl=False)
        self.update()
        return True

    def _gizmo_move(self, pos: QPointF, ctrl: bool) -> None:
        assert self._gizmo_drag is not None
        handle, edit, pivot, press, axes = self._gizmo_drag
        view = self.current_view()
        a, b = (press.x(), press.y()), (pos.x(), pos.y())
        try:
            if handle in gizmo.RINGS:
                angle = gizmo.ring_angle(view, pivot, handle, a, b, axes)
                if ctrl:
                    angle = gizmo.snap_angle(angle)
                alive = edit.turn(gizmo.axis_of(handle, axes), angle)
                amount = f"{math.degrees(angle):.1f}°"
            else:
                move = gizmo.translation(view, pivot, handle, a, b, axes)
                if ctrl:
                    move = gizmo.snap_step(move, self._grid_spec()[0], axes)
                alive = edit.move(move)
                along = axes @ move  # the amounts along the gizmo's axes
                amount = ", ".join(f"{v:+.3f}" for v in along if abs(v) > 1e-12) or "0"
        except ValueError as error:
            self._status(f"Cannot drag: {error}")
            return
        if not alive:  # the document ended the edit (an undo mid-drag)
            self._gizmo_drag = None
            self.gizmo_handle = None
            self._status("")
            return
        self._show_drag_status(handle, amount, ctrl)
        self.update()

    def _show_drag_status(self, handle: str, amount: str | None, ctrl: bool) -> None:
        axis = handle[1] if handle in gizmo.RINGS else handle
        if self._gizmo_orientation == "local":
            axis = f"local {axis}"
        doing = f"Rotate about {axis}" if handle in gizmo.RINGS else f"Move along {axis}"
        snap = "15°" if handle in gizmo.RINGS else f"grid step {self._grid_spec()[0]:g}"
        held = f"Ctrl held: snapping to {snap}" if ctrl else f"Ctrl: snap to {snap}"
        key = "auto-key on" if self._document.auto_key else "auto-key off"
        shown = f" {amount}" if amount is not None else ""
        self._status(f"{doing}{shown} · {held} · Esc or right-click: cancel · {key}")

    def _end_gizmo_drag(self, commit: bool) -> None:
        if self._gizmo_drag is None:
            return
        edit = self._gizmo_drag[1]
        self._gizmo_drag = None
        self.gizmo_handle = None
        if commit:
            edit.commit()
        else:
            edit.cancel()
        self._status("")
        self.update()

    def cancel_gizmo_drag(self) -> None:
        """Abandon a gizmo drag (Esc, a right click): the object goes back where it was."""
        self._end_gizmo_drag(commit=False)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if self._gizmo_drag is not None and event.key() == Qt.Key.Key_Escape:
            self.cancel_gizmo_drag()
            event.accept()
            return
        if self._tick_press is not None and event.key() == Qt.Key.Key_Escape:
            self.cancel_tick_drag()
            event.accept()
            return
        super().keyPressEvent(event)

    # -- the frame ticks -----------------------------------------------------------------------

    def tick_at(self, pos: QPointF) -> int | None:
        """The index (into ``drawn_ticks.frames``) of the drawn frame tick nearest pos within
        ``TICK_RADIUS`` pixels, or None."""
        ticks = self.drawn_ticks
        if ticks is None or ticks.frames.size == 0:
            return None
        distance = np.hypot(ticks.centres[:, 0] - pos.x(), ticks.centres[:, 1] - pos.y())
        distance[~np.isfinite(distance)] = np.inf
        index = int(np.argmin(distance))
        return index if distance[index] <= TICK_RADIUS else None

    def _tick_move(self, event: QMouseEvent) -> None:
        """Start the tick drag once the press has moved (``DRAG_THRESHOLD``), then follow it."""
        assert self._tick_press is not None
        index, press = self._tick_press
        pos = event.position()
        if self._tick_drag is None:
            offset = pos - press
            if abs(offset.x()) + abs(offset.y()) < DRAG_THRESHOLD:
                return
            self._tick_drag = self._start_tick_drag(index, press)
            if self._tick_drag is None:  # refused: the rest of this press does nothing
                self._tick_press = (-1, press)
                return
        drag = self._tick_drag
        if not drag.active:
            return
        keys = event.modifiers()
        modifiers = Modifiers(
            shift=bool(keys & Qt.KeyboardModifier.ShiftModifier),
            ctrl=bool(keys & Qt.KeyboardModifier.ControlModifier),
            alt=bool(keys & Qt.KeyboardModifier.AltModifier),
        )
        offset = pos - press
        if not drag.move((pos.x(), pos.y()), (offset.x(), offset.y()), modifiers):
            self.retimed_frame = None  # the document ended the edit (an undo mid-drag)
        self.update()

    def _start_tick_drag(self, index: int, press: QPointF) -> Drag | None:
        """The drag of the pressed tick (``app.views.tick_drag``), or None with the reason in
        the status bar when that frame cannot be retimed (position-time pairs, a frame where an
        ease rests)."""
        ticks = self.drawn_ticks
        name = None if ticks is None else ticks.name
        motion = None if name is None else self._document.path_motion(name)
        if ticks is None or name is None or motion is None or not 0 <= index < ticks.frames.size:
            return None
        frame = float(ticks.frames[index])
        centre = (float(ticks.centres[index, 0]), float(ticks.centres[index, 1]))
        view = self.current_view()
        samples = self.painter.path_samples(view, name, float(self._document.current_frame))
        try:  # the timing's own refusal, before any edit is opened
            timing_through(motion.timing, frame, fraction_nearest(motion, *samples, centre))
        except ValueError as error:
            self._status(f"Cannot retime frame {frame:g}: {error}")
            return None
        edit = self._document.begin_edit(retime_text(frame), name)
        self.retimed_frame = frame
        self._status(f"{retime_text(frame)}: drag along the path · Esc or right-click: cancel")
        return tick_drag(edit, motion, frame, samples, centre, (press.x(), press.y()), self._say)

    def _say(self, message: str) -> None:
        """A tick drag's step refused (the model's reason), in the status bar."""
        if message:
            self._status(f"Cannot retime: {message}")

    def _end_tick_drag(self, pos: QPointF) -> None:
        """Release: commit the tick drag (one undo step); a press that never moved is a click."""
        drag, pressed = self._tick_drag, self._tick_press
        self._tick_press = self._tick_drag = None
        self.retimed_frame = None
        if drag is not None:
            drag.finish()
            self._status("")
        elif pressed is not None and pressed[0] >= 0:
            self._select_at(pos)
        self.update()

    def cancel_tick_drag(self) -> None:
        """Abandon a tick drag (Esc, a right click): the timing goes back to what it was."""
        drag = self._tick_drag
        self._tick_press = self._tick_drag = None
        self.retimed_frame = None
        if drag is not None:
            drag.cancel()
            self._status("")
        self.update()

    # -- the right-click menu -------------------------------------------------------------------

    def object_at(self, pos: QPointF) -> str | None:
        """The object whose image is nearest to pos within ``CLICK_RADIUS`` pixels, or None."""
        best, best_distance = None, CLICK_RADIUS
        for name, (x, y) in self.painter.screen_origins.items():
            d = math.hypot(x - pos.x(), y - pos.y())
            if d <= best_distance:
                best, best_distance = name, d
        return best

    def ground_point(self, pos: QPointF) -> np.ndarray | None:
        """Where the pointer's ray meets the ground (y = 0), or None if it does not."""
        o, d = gizmo.pointer_ray(self.current_view(), (pos.x(), pos.y()))
        if abs(d[1]) < 1e-9 or -o[1] / d[1] <= 0.0:
            return None
        return np.asarray(o - (o[1] / d[1]) * d, dtype=np.float64)

    def context_menu(self, pos: QPointF) -> QMenu:
        """The menu of what applies at pos: select the object there, add an object there, delete
        or key the selection, key or revert unkeyed values, frame, the camera view."""
        menu = QMenu(self)
        menu.setToolTipsVisible(True)
        document = self._document
        under = self.object_at(pos)
        selected = document.selected_object
        if under is not None:
            pick = menu.addAction(f"Select {under}")
            pick.setObjectName("viewport_select")
            pick.triggered.connect(lambda: document.set_selected_object(under))
        ground = self.ground_point(pos)
        add = menu.addAction("Add Object Here")
        add.setObjectName("viewport_add_object")
        add.setEnabled(ground is not None)
        add.triggered.connect(lambda: self.add_object_at(ground))
        shape = menu.addAction("Add Shape Here")
        shape.setObjectName("viewport_add_shape")
        shape.setEnabled(ground is not None)
        shape.triggered.connect(lambda: self.add_object_at(ground, shape=True))
        menu.addSeparator()
        has = document.has_pending()
        for name, text, slot, enabled in (
            ("viewport_insert_key", "Insert Position Key", self.insert_position_key,
             selected is not None),
            ("viewport_key_unkeyed", "Key Unkeyed Values", document.key_pending, has),
            ("viewport_revert_unkeyed", "Revert Unkeyed Values", document.revert_pending, has),
        ):  # fmt: skip
            action = menu.addAction(text)
            action.setObjectName(name)
            action.setEnabled(enabled)
            action.triggered.connect(lambda _checked=False, slot=slot: slot())
        delete = self.window().findChild(QAction, "delete_selected")
        if delete is not None:
            menu.addAction(delete)
        menu.addSeparator()
        menu.addAction(self.frame_action)
        framing = menu.addAction("Frame Selected")
        framing.setObjectName("viewport_frame_selected")
        framing.setEnabled(selected is not None)
        framing.triggered.connect(self.frame_selected)
        menu.addAction(self.camera_action)
        menu.addAction(self.local_axes_action)
        return menu

    def frame_selected(self) -> None:
        """Aim the orbit camera at the selected object (a unit around it, or the scene's grid
        step if larger), leaving the camera view."""
        name = self._document.selected_object
        poses = self._poses()
        if name is None or name not in poses:
            return
        self.set_camera_view(False)
        reach = max(1.0, self._grid_spec()[0])
        centre = np.asarray(poses[name][0], dtype=np.float64)
        self._view_touched = True
        self.orbit.frame(
            centre + reach * np.array([[-1, -1, -1], [1, 1, 1]], dtype=np.float64),
            max(1, self.width()) / max(1, self.height()),
        )
        self.update()

    def contextMenuEvent(self, event: QContextMenuEvent) -> None:
        if self._no_menu or self._gizmo_drag is not None or self._tick_press is not None:
            self._no_menu = False
            event.accept()
            return
        self.context_menu(QPointF(event.pos())).exec(event.globalPos())
        event.accept()

    def add_object_at(self, point: np.ndarray | None, shape: bool = False) -> str | None:
        """Add an object (shape: a shape object, ``Document.add_shape``) standing at a ground
        point (its rest place; two undo steps: the add and the move, so the name it took is
        kept if the move is undone)."""
        if point is None:
            return None
        document = self._document
        name: str = document.add_shape("shape") if shape else document.add_object("object")
        document.apply_edit(f"Move {name!r}", name, lambda o: moved_rest(o, point))
        return name

    def insert_position_key(self) -> None:
        """Key the selected object's x, y and z at the current frame (as they show)."""
        name = self._document.selected_object
        if name is not None:
            key_position(self._document, name)
