"""The 3D viewport: the scene at the current frame, drawn by ``app.views.scene_painter``.

The widget is the interactive part; a ``ScenePainter`` over the document (its poses at the current
frame, shared through ``document.world_poses()``, and its selection) does the drawing — the same
one every render makes, so what the animator sees is what a render shows. Poses drawn by the last
paint are kept in ``drawn_poses``. The widget draws every part of a render but the frame ticks
(a render's default; they would halve the editor's playback rate).

Mouse: left drag orbits, middle drag (or Shift + left drag) pans, the wheel zooms, a click on an
object selects it. ``C`` (or the Camera button) looks through the scene camera; orbiting, panning
or zooming from there leaves the camera view where the camera stands. Home frames the scene.
QOpenGLWidget cannot render offscreen, hence QPainter (design.md §6). The background, ground grid
and root paths are drawn into a cached pixmap that is redrawn only when they change (view, size,
bounds, selection, a path); a path that just changed, and every child's path (carried by its
moving parent), is drawn over it at each paint, with the models.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from PySide6.QtCore import QPointF, Qt, QTimer, Signal
from PySide6.QtGui import (
    QAction,
    QKeySequence,
    QMouseEvent,
    QPainter,
    QPaintEvent,
    QResizeEvent,
    QWheelEvent,
)
from PySide6.QtWidgets import QToolButton, QWidget

from app import theme
from app.changes import DocumentChange
from app.views.projection import OrbitCamera, View
from app.views.scene_painter import MODEL_TRIANGLES, ScenePainter
from core.curve import FloatArray
from core.orientation import world_axes
from core.quaternion import Quaternion
from core.render import RenderSettings
from core.scene import POSITION_CHANNELS, SCALE_CHANNEL, Scene

__all__ = ["MODEL_TRIANGLES", "Viewport"]

CLICK_RADIUS = 12.0
"""A click this close (pixels) to an object's projected origin selects it."""
DRAG_THRESHOLD = 3
"""A press that moves less than this many pixels is a click."""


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

        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMinimumSize(240, 160)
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

        self._camera_button = QToolButton(self)
        self._camera_button.setDefaultAction(self.camera_action)
        self._camera_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        # Checked, the button is lit (the theme's plain buttons look the same either way).
        self._camera_button.setStyleSheet(
            f"QToolButton:checked {{ background: {theme.ACCENT}; color: #ffffff;"
            f" border: 1px solid {theme.ACCENT}; }}"
        )
        self.camera_action.toggled.connect(self._show_camera_state)

        document.currentFrameChanged.connect(self._frame_changed)
        document.changed.connect(self._on_change)
        document.sceneReplaced.connect(self._scene_replaced)
        document.selectionChanged.connect(self.update)
        self._scene_replaced()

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
            position, q = self._poses()[camera.name]
            right, up, forward = world_axes(q)
            return View(position, right, up, forward, camera.fov, w, h)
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
        if change.structure is not None:  # objects came, went or changed names or parents
            self._invalidate(None)
            has_camera = self._document.scene.camera is not None
            self.camera_action.setEnabled(has_camera)
            if not has_camera:
                self.set_camera_view(False)
            return
        change.dispatch(self._track_changed, self._object_changed, self._settings_changed)

    def _track_changed(self, name: str, channel: str) -> None:
        if channel in POSITION_CHANNELS:
            self._invalidate(name)
        else:  # the path stays; a scale or a parent's rotation may move the bounds
            self.painter.forget_bounds()
            self.painter.forget_ticks(name)  # a track may time the motion along the path
            if channel == SCALE_CHANNEL:
                self.painter.forget_scale(name)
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
        QTimer.singleShot(0, self, self._frame_if_pending)

    def _frame_if_pending(self) -> None:
        if self._framing_pending and not self._view_touched:
            self._frame_bounds()
        self._framing_pending = False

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
        self._frame_if_pending()
        view = self.current_view()
        self.painter.font = self.font()
        painter = QPainter(self)
        try:
            self.painter.paint(
                painter,
                view,
                float(self._document.current_frame),
                through_camera=self._through_camera,
                layered=True,
                dpr=self.devicePixelRatioF(),
            )
        finally:
            painter.end()

    # -- layout -----------------------------------------------------------------------------

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        hint = self._camera_button.sizeHint()
        x = self.width() - hint.width() - 6
        self._camera_button.setGeometry(x, 6, hint.width(), hint.height())
        if not self._view_touched:
            self._frame_bounds()  # keep the scene framed until the user moves the view

    # -- mouse ------------------------------------------------------------------------------

    def mousePressEvent(self, event: QMouseEvent) -> None:
        self._frame_if_pending()
        button = event.button()
        shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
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
        best, best_distance = None, CLICK_RADIUS
        for name, (x, y) in self.painter.screen_origins.items():
            d = math.hypot(x - pos.x(), y - pos.y())
            if d <= best_distance:
                best, best_distance = name, d
        # A click on empty space deselects (Blender's click-select).
        self._document.set_selected_object(best)
