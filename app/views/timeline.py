"""The timeline along the bottom of the window, and the wall-clock ``Playback`` that drives it.

``Playback`` sets ``document.current_frame`` from a clock, never from a count of timer ticks: at
elapsed seconds e after play it shows the whole frame ``first + wrap(k0 + ⌊e · fps⌋)`` of the
scene's frame grid (first, first + 1, … ≤ last), where k0 is the frame play started from. So a
slow redraw makes it skip frames, and it never drifts. Looping wraps to the first frame; without
loop it stops on the last. A QTimer wakes it just after each frame boundary. It reports the
achieved rate (frames actually shown per second over the last second). Paused, a frame the user
moves to has the frames around it evaluated in the editor's idle moments (``nearby``), so a scrub
looks its frames up as playback does, instead of evaluating the scene once per frame.

``Timeline``: a scrubbable ruler the timeline's full width, with the selected object's keys as
ticks; under it the transport buttons (stop, previous key, previous frame, play/pause, next frame,
next key, loop), the editable start and end frames and fps (``NumberField``s; one undo step per
edit), the current frame and the achieved frame rate. A preview range (Playback → Preview Start /
End Here, Alt+P clears it) keeps playback and its loop inside it, shaded outside on the ruler;
named markers (M adds one at the current frame, Ctrl+M deletes it, Ctrl+Alt+← → jump, a drag of
a marker's triangle moves it, a double-click renames it). Both belong to the scene
(``Scene.markers``, ``Scene.preview_range``: saved in its file, as Blender's) and each edit is a
Document edit, one undo step (a marker's drag is one, on release); the timeline shows what the
document's scene holds, so File → Open shows the file's markers. Shortcuts (window-wide): Space
play/pause, ← → one frame, Alt+← Alt+→ previous/next key, Shift+← stop. The ruler's visible
range (the scene's range unless told another; wheel zooms, middle/right drag pans) is reported,
so the main window can share it with the ease profile's frame axis.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np
from pyqtgraph.functions import arrayToQPath
from PySide6.QtCore import (
    QElapsedTimer,
    QEvent,
    QObject,
    QPointF,
    QRect,
    QRectF,
    QSize,
    Qt,
    QTimer,
    Signal,
)
from PySide6.QtGui import (
    QAction,
    QColor,
    QIcon,
    QKeyEvent,
    QKeySequence,
    QMouseEvent,
    QPainter,
    QPainterPath,
    QPaintEvent,
    QPalette,
    QPen,
    QPixmap,
    QPolygonF,
    QWheelEvent,
)
from PySide6.QtWidgets import (
    QApplication,
    QHBoxLayout,
    QLabel,
    QLayout,
    QSizePolicy,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.changes import DocumentChange
from app.views.frame_axis import FrameAxis
from app.views.number_field import NumberField
from app.views.projection import nice_step

__all__ = ["FrameRuler", "Playback", "Timeline", "link_ruler", "object_key_frames"]

PREVIEW_COLOUR = "#e0a030"
"""The preview range's edges on the ruler."""
MARKER_COLOUR = "#d8d8d8"
"""The markers' triangles and names on the ruler."""
AHEAD_FRAMES = 256
"""Frames playback asks the document to evaluate ahead of the one it shows (and, paused, around
the one the user moved to: ``Playback.nearby``)."""

FPS_WINDOW = 1.0
"""Seconds of shown frames the achieved frame rate is measured over."""
FPS_REPORT_INTERVAL = 0.25
"""Seconds between two achievedFpsChanged reports while playing."""
_EPS = 1e-9


def object_key_frames(obj: Any) -> np.ndarray:
    """The timeline's ticks: every key frame of an object (``SceneObject.key_frames``)."""
    return np.empty(0) if obj is None else obj.key_frames()


def _selected_object(document: Any) -> Any:
    name = document.selected_object
    if name is None:
        return None
    scene = document.scene
    obj = scene.objects.get(name)
    if obj is None and scene.camera is not None and scene.camera.name == name:
        obj = scene.camera
    return obj


def link_ruler(axis: FrameAxis, ruler: FrameRuler) -> None:
    """Keep a ruler's visible range and the shared frame axis together, either way round (the
    ruler takes the axis's range as it is; it starts out showing the scene's range)."""
    ruler.visibleRangeChanged.connect(axis.set_range)
    axis.rangeChanged.connect(ruler.set_visible_range)
    ruler.set_visible_range(*axis.range)


# -- playback -----------------------------------------------------------------------------------


class Playback(QObject):
    """Plays the document's scene at its fps by the wall clock (module docstring).

    ``clock`` (seconds, monotonic) may be replaced, e.g. by a test; ``advance()`` is what the
    timer calls and may be called directly.
    """

    playingChanged = Signal(bool)
    loopChanged = Signal(bool)
    achievedFpsChanged = Signal(float)
    previewRangeChanged = Signal()

    def __init__(self, document: Any, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._elapsed = QElapsedTimer()
        self._elapsed.start()
        self.clock: Callable[[], float] = self._wall_clock
        """Seconds from a monotonic clock; replace it to drive playback by hand."""
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setTimerType(Qt.TimerType.PreciseTimer)
        self._timer.timeout.connect(self.advance)
        self._playing = False
        self._loop = True
        self._origin_index = 0
        self._origin_time = 0.0
        self._setting_frame = False
        self._shown: deque[float] = deque()
        self._achieved = 0.0
        self._last_report = -math.inf
        self._preview = document.scene.preview_range  # as last announced
        document.currentFrameChanged.connect(self._frame_changed)
        document.changed.connect(self._on_change)
        document.sceneReplaced.connect(self.pause)
        document.sceneReplaced.connect(self._follow_preview)

    def _on_change(self, change: DocumentChange) -> None:
        if change.settings:
            self._settings_changed()
            self._follow_preview()

    def _follow_preview(self) -> None:
        preview = self._document.scene.preview_range
        if preview != self._preview:
            self._preview = preview
            self.previewRangeChanged.emit()

    def _wall_clock(self) -> float:
        return self._elapsed.nsecsElapsed() * 1e-9

    # -- state ------------------------------------------------------------------------------

    @property
    def playing(self) -> bool:
        """Whether playback is running."""
        return self._playing

    @property
    def loop(self) -> bool:
        """Whether playback wraps from the last frame to the first (else it stops there)."""
        return self._loop

    def set_loop(self, on: bool) -> None:
        """Loop (True) or stop at the last frame (False)."""
        on = bool(on)
        if on != self._loop:
            self._loop = on
            self.loopChanged.emit(on)

    @property
    def achieved_fps(self) -> float:
        """Frames shown per second over the last second of playback (0 when stopped)."""
        return self._achieved

    @property
    def preview_range(self) -> tuple[float, float] | None:
        """The frames playback keeps to (first, last), or None for the scene's whole range: the
        scene's ``preview_range``."""
        return self._document.scene.preview_range  # type: ignore[no-any-return]

    def set_preview_range(self, frames: tuple[float, float] | None) -> None:
        """Play (and loop) inside ``frames`` only (first < last, whole frames of the scene's
        grid are shown), or, with None, the scene's whole range: the document's
        ``set_preview_range``, one undo step (nothing when it is the same)."""
        if frames != self.preview_range:
            self._document.set_preview_range(frames)

    def play_range(self) -> tuple[float, float]:
        """The frames played: the preview range within the scene's, else the scene's."""
        first, last = self._document.scene.frame_range
        preview = self._document.scene.preview_range
        if preview is not None:
            low, high = max(first, preview[0]), min(last, preview[1])
            if low <= high:
                return low, high
        return first, last

    def frame_count(self) -> int:
        """Whole frames of the played frame grid: first, first + 1, … ≤ last."""
        first, last = self.play_range()
        return math.floor(last - first + _EPS) + 1

    def frame_at(self, elapsed: float) -> float:
        """The frame shown ``elapsed`` seconds after play (or the last rebase): whole frames of
        the grid, wrapped when looping, held on the last frame otherwise."""
        scene = self._document.scene
        first = self.play_range()[0]
        count = self.frame_count()
        index = self._origin_index + math.floor(max(elapsed, 0.0) * scene.fps + _EPS)
        index = index % count if self._loop else min(index, count - 1)
        return float(first + index)

    def upcoming(self, frame: float, count: int = AHEAD_FRAMES) -> list[float]:
        """The frames playback shows after ``frame``, in order: the next ``count`` of the grid
        (wrapping when looping), what the pose cache evaluates ahead."""
        first = self.play_range()[0]
        total = self.frame_count()
        index = round(frame - first)
        steps = range(index + 1, index + 1 + min(count, total - 1))
        if self._loop:
            return [float(first + i % total) for i in steps]
        return [float(first + i) for i in steps if i < total]

    def nearby(self, frame: float, count: int = AHEAD_FRAMES) -> list[float]:
        """The ``count`` whole frames of the played grid nearest ``frame`` (itself left out),
        nearest first, the later of two as near first: those a scrub from ``frame`` shows next.
        A block of them costs the scene's evaluation less than two single frames (its cost is
        per object and per track: ``app.pose_cache.CHUNKS``), so paused they are evaluated
        ahead as one block."""
        first = self.play_range()[0]
        total = self.frame_count()
        at = min(max(round(frame - first), 0), total - 1)  # the grid's frame nearest frame
        candidates = range(max(at - count - 1, 0), min(at + count + 2, total))
        grid = [first + i for i in candidates if first + i != frame]
        grid.sort(key=lambda f: (abs(f - frame), -f))
        return [float(f) for f in grid[:count]]

    # -- control ----------------------------------------------------------------------------

    def play(self) -> None:
        """Start from the current frame (from the first one if it lies outside the range, or at
        the end without loop)."""
        if self._playing:
            return
        self._rebase()
        if not self._loop and self._origin_index >= self.frame_count() - 1:
            self._origin_index = 0
        self._playing = True
        self._shown.clear()
        self._last_report = -math.inf
        self.playingChanged.emit(True)
        self.advance()

    def pause(self) -> None:
        """Stop where playback is (the current frame stays)."""
        self._timer.stop()
        if not self._playing:
            return
        self._playing = False
        self._shown.clear()
        self._set_achieved(0.0)
        self.playingChanged.emit(False)

    def toggle(self) -> None:
        """Play if paused, pause if playing."""
        if self._playing:
            self.pause()
        else:
            self.play()

    def stop(self) -> None:
        """Pause and go back to the first frame of the range (the preview range's if set)."""
        self.pause()
        self._document.set_current_frame(float(self.play_range()[0]))

    def advance(self) -> None:
        """Show the frame the clock says, then wake up just after the next frame boundary."""
        if not self._playing:
            return
        now = self.clock()
        elapsed = now - self._origin_time
        frame = self.frame_at(elapsed)
        if frame != self._document.current_frame:
            self._setting_frame = True
            try:
                self._document.set_current_frame(frame)
            finally:
                self._setting_frame = False
            self._record_shown(now)
        self._document.plan_poses(self.upcoming(frame))
        fps = self._document.scene.fps
        steps = math.floor(max(elapsed, 0.0) * fps + _EPS)
        if not self._loop and self._origin_index + steps >= self.frame_count() - 1:
            self.pause()
            return
        wait = (steps + 1) / fps - elapsed
        self._timer.start(max(1, math.ceil(wait * 1000.0)))

    # -- internals --------------------------------------------------------------------------

    def _rebase(self) -> None:
        """Restart the clock at the current frame (snapped into the frame grid)."""
        first = self.play_range()[0]
        index = round(float(self._document.current_frame) - first)
        if not 0 <= index < self.frame_count():
            index = 0
        self._origin_index = index
        self._origin_time = self.clock()

    def _frame_changed(self, frame: float) -> None:
        if not self._playing:
            self._document.plan_poses(self.nearby(frame))  # a scrub's next frames
        elif not self._setting_frame:
            self._rebase()  # scrubbed or stepped while playing: continue from there

    def _settings_changed(self) -> None:
        if self._playing:
            self._rebase()

    def _record_shown(self, now: float) -> None:
        shown = self._shown
        shown.append(now)
        while shown and shown[0] < now - FPS_WINDOW:
            shown.popleft()
        if len(shown) >= 2 and now - self._last_report >= FPS_REPORT_INTERVAL:
            span = shown[-1] - shown[0]
            if span > 0.0:
                self._last_report = now
                self._set_achieved((len(shown) - 1) / span)

    def _set_achieved(self, fps: float) -> None:
        if fps != self._achieved:
            self._achieved = fps
            self.achievedFpsChanged.emit(fps)


# -- widgets ------------------------------------------------------------------------------------


class _FrameSpinBox(NumberField):
    """A frame number (``NumberField``): shown without trailing zeros, taken on Enter, focus-out
    or Up/Down."""

    def __init__(self, tooltip: str, parent: QWidget | None = None) -> None:
        super().__init__(f"{tooltip}\nTakes arithmetic (12*2) and changes (+=10)", parent)
        self.setDecimals(3)
        self.set_trim_zeros(True)
        self.setRange(-1e6, 1e6)
        self.setFocusPolicy(Qt.FocusPolicy.ClickFocus)  # arrows and Space stay with playback
        self.editingFinished.connect(self._done)
        self.setMinimumWidth(self.fontMetrics().horizontalAdvance("-00000.5") + 16)

    def _done(self) -> None:
        if not self.error:  # a refused text keeps the focus, to be corrected
            self.clearFocus()


def _icon(kind: str, palette: QPalette) -> QIcon:
    """A 16 px transport icon in the palette's button-text colour (no font glyphs needed)."""
    icon = QIcon()
    role = QPalette.ColorRole.ButtonText
    for colour, mode in (
        (palette.color(QPalette.ColorGroup.Active, role), QIcon.Mode.Normal),
        (palette.color(QPalette.ColorGroup.Disabled, role), QIcon.Mode.Disabled),
    ):
        for ratio in (1.0, 2.0):
            pixmap = QPixmap(int(16 * ratio), int(16 * ratio))
            pixmap.setDevicePixelRatio(ratio)
            pixmap.fill(Qt.GlobalColor.transparent)
            painter = QPainter(pixmap)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing)
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(QColor(colour))
            _draw_icon(painter, kind, QColor(colour))
            painter.end()
            icon.addPixmap(pixmap, mode)
    return icon


def record_icon(palette: QPalette) -> QIcon:
    """Blender's record button: a red dot while on, a ring in the button-text colour while off."""
    icon = QIcon()
    off = palette.color(QPalette.ColorGroup.Active, QPalette.ColorRole.ButtonText)
    for state, colour in ((QIcon.State.Off, off), (QIcon.State.On, QColor(theme.X_COLOR))):
        for ratio in (1.0, 2.0):
            pixmap = QPixmap(int(16 * ratio), int(16 * ratio))
            pixmap.setDevicePixelRatio(ratio)
            pixmap.fill(Qt.GlobalColor.transparent)
            painter = QPainter(pixmap)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing)
            if state == QIcon.State.On:
                painter.setPen(Qt.PenStyle.NoPen)
                painter.setBrush(colour)
            else:
                painter.setPen(QPen(colour, 1.5))
                painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawEllipse(QRectF(3.5, 3.5, 9.0, 9.0))
            painter.end()
            icon.addPixmap(pixmap, QIcon.Mode.Normal, state)
    return icon


def _triangle(
    painter: QPainter, x0: float, x1: float, top: float = 3.0, bottom: float = 13.0
) -> None:
    mid = 0.5 * (top + bottom)
    painter.drawPolygon(QPolygonF([QPointF(x0, top), QPointF(x1, mid), QPointF(x0, bottom)]))


def _diamond(painter: QPainter, cx: float, cy: float = 8.0, r: float = 3.5) -> None:
    points = [QPointF(cx, cy - r), QPointF(cx + r, cy), QPointF(cx, cy + r), QPointF(cx - r, cy)]
    painter.drawPolygon(QPolygonF(points))


def _draw_icon(painter: QPainter, kind: str, colour: QColor) -> None:
    if kind == "play":
        _triangle(painter, 4.0, 13.0)
    elif kind == "pause":
        painter.drawRect(QRectF(4.0, 3.0, 3.0, 10.0))
        painter.drawRect(QRectF(9.0, 3.0, 3.0, 10.0))
    elif kind == "stop":
        painter.drawRect(QRectF(4.0, 4.0, 8.0, 8.0))
    elif kind == "next-frame":
        _triangle(painter, 4.0, 10.0)
        painter.drawRect(QRectF(10.5, 3.0, 2.0, 10.0))
    elif kind == "previous-frame":
        _triangle(painter, 12.0, 6.0)
        painter.drawRect(QRectF(3.5, 3.0, 2.0, 10.0))
    elif kind == "next-key":
        _triangle(painter, 2.0, 8.0, 4.0, 12.0)
        _diamond(painter, 11.5)
    elif kind == "previous-key":
        _triangle(painter, 14.0, 8.0, 4.0, 12.0)
        _diamond(painter, 4.5)
    elif kind == "record":
        painter.drawEllipse(QRectF(3.5, 3.5, 9.0, 9.0))
    elif kind == "loop":
        pen = QPen(colour, 1.6)
        painter.setPen(pen)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.drawArc(QRectF(3.0, 3.5, 10.0, 9.0), 30 * 16, 300 * 16)
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(colour)
        painter.drawPolygon(QPolygonF([QPointF(11.0, 1.5), QPointF(15.0, 5.0), QPointF(10.0, 6.5)]))


class FrameRuler(QWidget):
    """A frame ruler: labelled ticks, the scene's range shaded, the selected object's keys, the
    current frame; press or drag to scrub (whole frames; Ctrl for in-between frames).

    It shows a *visible range* of frames, the scene's frame range until it is told another
    (``set_visible_range``; the wheel zooms about the pointer, a middle or right drag pans), and
    reports every change (``visibleRangeChanged``), so another view can share its frame axis.
    The range's first and last frames sit at the two ends of its *axis span*: its own margins, or
    the pixels ``set_axis_span`` gives to line its frames up with another view's.
    """

    visibleRangeChanged = Signal(float, float)
    """(first, last): the frames now at the ends of the axis span."""
    markerMoved = Signal(str, float)
    """(name, frame): a marker dragged to a whole frame (once, on release; Esc cancels)."""
    markerDoubleClicked = Signal(str)
    """A marker double-clicked (to rename it)."""

    MIN_VISIBLE_FRAMES = 1.0
    """The narrowest visible range the wheel zooms to, in frames."""
    MAX_VISIBLE_FRAMES = 1e6
    """The widest visible range the wheel zooms to, in frames."""

    def __init__(self, document: Any, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._keys = np.empty(0)
        self._scrubbing = False
        self._range: tuple[float, float] | None = None  # None: the scene's frame range
        self._axis: tuple[float, float] | None = None  # None: the ruler's own margins
        self._pan: tuple[float, tuple[float, float]] | None = None  # press x, range at press
        self._reported = self.visible_range()
        self._key_path: tuple[tuple[float, ...], QPainterPath] | None = None  # (geometry, path)
        self._text_widths: dict[str, float] = {}
        self._preview: tuple[float, float] | None = None
        self._markers: dict[str, float] = {}
        self._marker_drag: str | None = None
        self._marker_from = 0.0  # the dragged marker's frame at the press
        self._background: tuple[tuple[Any, ...], QPixmap] | None = None  # (key, all but the frame)
        self._cursor_drawn: QRect | None = None  # where the last paint drew the current frame
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent)  # it fills itself: the dock
        self.setMinimumWidth(160)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMaximumHeight(72)  # a taller timeline dock gets a taller ruler, up to this
        self.setToolTip(
            "Drag to scrub (whole frames; hold Ctrl for in-between frames) · "
            "wheel zooms, middle or right drag pans"
        )
        self.setCursor(Qt.CursorShape.SizeHorCursor)
        document.changed.connect(self._on_change)
        document.sceneReplaced.connect(self._report_range)

    def _on_change(self, change: DocumentChange) -> None:
        if change.settings:
            self._report_range()

    def sizeHint(self) -> QSize:
        return QSize(400, max(30, self.fontMetrics().height() + 16))

    def minimumSizeHint(self) -> QSize:
        return QSize(160, self.sizeHint().height())

    @property
    def key_frames(self) -> np.ndarray:
        """The frames drawn as key ticks."""
        return self._keys

    def set_key_frames(self, frames: np.ndarray) -> None:
        """Replace the key ticks."""
        keys = np.asarray(frames, dtype=np.float64)
        if keys.shape == self._keys.shape and np.array_equal(keys, self._keys):
            return  # e.g. a value drag: the ticks stay as drawn
        self._keys = keys
        self._key_path = None
        self.update()

    def set_preview_range(self, frames: tuple[float, float] | None) -> None:
        """Shade the frames outside the preview range (None: no preview range)."""
        if frames != self._preview:
            self._preview = frames
            self.update()

    def set_markers(self, markers: dict[str, float]) -> None:
        """The named markers to draw (name → frame)."""
        self._markers = dict(markers)
        self.update()

    def marker_at(self, x: float, slack: float = 6.0) -> str | None:
        """The marker drawn nearest pixel x, within ``slack`` pixels, or None."""
        best, name = slack, None
        for marker, frame in self._markers.items():
            distance = abs(self.frame_to_x(frame) - x)
            if distance <= best:
                best, name = distance, marker
        return name

    def _paint_preview_and_markers(self, painter: QPainter, w: float, h: float) -> None:
        if self._preview is not None:
            shade = QColor(0, 0, 0, 110)
            a, b = (self.frame_to_x(f) for f in self._preview)
            if a > 0.0:
                painter.fillRect(QRectF(0.0, 0.0, a, h), shade)
            if b < w:
                painter.fillRect(QRectF(b, 0.0, w - b, h), shade)
            pen = QPen(QColor(PREVIEW_COLOUR), 2.0)
            painter.setPen(pen)
            for x in (a, b):
                painter.drawLine(QPointF(x, 0.0), QPointF(x, h))
        if self._markers:
            painter.setPen(Qt.PenStyle.NoPen)
            for name, frame in self._markers.items():
                x = self.frame_to_x(frame)
                painter.setBrush(QColor(MARKER_COLOUR))
                painter.drawPolygon(
                    QPolygonF([QPointF(x - 4.0, 0.0), QPointF(x + 4.0, 0.0), QPointF(x, 6.0)])
                )
                painter.setPen(QColor(MARKER_COLOUR))
                painter.drawText(QPointF(x + 5.0, h - 12.0), name)
                painter.setPen(Qt.PenStyle.NoPen)

    # -- the frame axis -----------------------------------------------------------------------

    def _scene_span(self) -> tuple[float, float]:
        first, last = self._document.scene.frame_range
        if last - first < 1.0:
            return first - 0.5, first + 0.5 + (last - first)
        return first, last

    def visible_range(self) -> tuple[float, float]:
        """(first, last): the frames at the ends of the axis span — the range last set, or the
        scene's frame range (widened to one frame around a shorter one) when none was."""
        return self._range if self._range is not None else self._scene_span()

    def set_visible_range(self, first: float, last: float) -> None:
        """Show frames first … last across the axis span (emits visibleRangeChanged if that
        changes the range); ValueError unless both are finite and first < last."""
        first, last = float(first), float(last)
        if not (math.isfinite(first) and math.isfinite(last)):
            raise ValueError(f"visible range: frames must be finite, got {first!r}, {last!r}")
        if not first < last:
            raise ValueError(f"visible range: first ({first:g}) must be before last ({last:g})")
        if self._range == (first, last):
            return  # shown already: the drawing kept stays right
        self._range = (first, last)
        self._report_range()

    def reset_visible_range(self) -> None:
        """Show the scene's frame range again (and follow it when it changes)."""
        self._range = None
        self._report_range()

    def _report_range(self) -> None:
        shown = self.visible_range()
        self.update()
        if shown != self._reported:
            self._reported = shown
            self.visibleRangeChanged.emit(*shown)

    def _margin(self) -> float:
        return 0.5 * self.fontMetrics().horizontalAdvance("00000") + 4.0

    def axis_span(self) -> tuple[float, float]:
        """(left, right): widget x of the visible range's first and last frame — the pixels set
        by ``set_axis_span``, else the ruler's own margins (room for the end labels)."""
        if self._axis is not None:
            return self._axis
        m = self._margin()
        return m, m + max(1.0, self.width() - 2.0 * m)

    def set_axis_span(self, span: tuple[float, float] | None) -> None:
        """Put the visible range's ends at these widget x (may lie outside the widget), e.g. to
        line up with a plot's data area; None goes back to the ruler's own margins."""
        if span is not None:
            left, right = float(span[0]), float(span[1])
            if not (math.isfinite(left) and math.isfinite(right) and left < right):
                raise ValueError(f"axis span: need finite left < right, got {span!r}")
            span = (left, right)
        if span != self._axis:
            self._axis = span
            self.update()

    def frame_to_x(self, frame: float) -> float:
        """The widget x of a frame."""
        lo, hi = self.visible_range()
        left, right = self.axis_span()
        return left + (float(frame) - lo) / (hi - lo) * (right - left)

    def x_to_frame(self, x: float) -> float:
        """The frame at widget x (not snapped, not clamped)."""
        lo, hi = self.visible_range()
        left, right = self.axis_span()
        return lo + (float(x) - left) / (right - left) * (hi - lo)

    def zoom(self, factor: float, about: float) -> None:
        """Scale the visible range by ``factor`` (< 1 zooms in) keeping frame ``about`` in place;
        the width stays between MIN_VISIBLE_FRAMES and MAX_VISIBLE_FRAMES."""
        lo, hi = self.visible_range()
        width = min(max((hi - lo) * factor, self.MIN_VISIBLE_FRAMES), self.MAX_VISIBLE_FRAMES)
        scale = width / (hi - lo)
        self.set_visible_range(about + (lo - about) * scale, about + (hi - about) * scale)

    def changeEvent(self, event: QEvent) -> None:
        if event.type() == QEvent.Type.FontChange:
            self._text_widths.clear()
        super().changeEvent(event)

    def update(self, *args: Any) -> None:
        """Repaint, the ticks, range, keys and markers drawn again (anything but the frame
        changed: every setter calls it)."""
        self._background = None
        super().update(*args)

    def show_current_frame(self) -> None:
        """Repaint for a new current frame: where it was drawn and where it goes (the rest
        comes from the last paint's pixmap, unchanged there)."""
        drawn = self._cursor_drawn
        if drawn is None or self._background is None:
            super().update()
            return
        super().update(drawn.united(self._cursor_rect()))

    def _text_width(self, text: str) -> float:
        """horizontalAdvance of text in the ruler's font, remembered (labels repeat every paint)."""
        width = self._text_widths.get(text)
        if width is None:
            if len(self._text_widths) > 4096:
                self._text_widths.clear()
            width = self._text_widths[text] = float(self.fontMetrics().horizontalAdvance(text))
        return width

    def _frames_to_x(self, frames: np.ndarray) -> np.ndarray:
        """frame_to_x over an array of frames."""
        lo, hi = self.visible_range()
        left, right = self.axis_span()
        return left + (frames - lo) * ((right - left) / (hi - lo))

    def _key_diamonds(self, w: float, ky: float) -> QPainterPath:
        """One path of every on-screen key's diamond, built with numpy and kept until the keys,
        the visible range, the axis span or the size change."""
        geometry = (*self.visible_range(), *self.axis_span(), w, ky)
        if self._key_path is not None and self._key_path[0] == geometry:
            return self._key_path[1]
        x = self._frames_to_x(self._keys)
        x = np.unique(np.round(x[(x >= -4.0) & (x <= w + 4.0)] * 4.0)) / 4.0  # ¼ px apart at least
        # Diamonds joined along y = ky: the joins are horizontal, so they fill nothing (winding).
        xs = (x[:, None] + np.array([-3.5, 0.0, 3.5, 0.0, -3.5])).ravel()
        ys = np.tile(ky + np.array([0.0, -4.0, 0.0, 4.0, 0.0]), len(x))
        path = arrayToQPath(xs, ys, connect="all", finiteCheck=False) if len(x) else QPainterPath()
        path.setFillRule(Qt.FillRule.WindingFill)
        self._key_path = (geometry, path)
        return path

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        try:
            self._paint(painter)
        finally:
            painter.end()

    def _paint(self, painter: QPainter) -> None:
        dpr = self.devicePixelRatioF()
        key = (self.width(), self.height(), dpr, self.font().key())
        if self._background is None or self._background[0] != key:
            pixmap = QPixmap(math.ceil(key[0] * dpr), math.ceil(key[1] * dpr))
            pixmap.setDevicePixelRatio(dpr)
            under = QPainter(pixmap)
            try:
                under.setFont(self.font())
                self._paint_background(under)
            finally:
                under.end()
            self._background = (key, pixmap)
        painter.drawPixmap(0, 0, self._background[1])
        self._paint_current_frame(painter)
        self._cursor_drawn = self._cursor_rect()

    def _paint_background(self, painter: QPainter) -> None:
        """Everything but the current frame: the ticks, the scene's range, keys and markers."""
        w, h = self.width(), self.height()
        painter.fillRect(self.rect(), QColor(theme.BACKGROUND))
        first, last = self._document.scene.frame_range
        x0 = min(max(self.frame_to_x(first), -1.0), w + 1.0)
        x1 = min(max(self.frame_to_x(last), -1.0), w + 1.0)
        if x1 > x0:
            painter.fillRect(QRectF(x0, 0.0, x1 - x0, h), QColor("#232428"))
        metrics = self.fontMetrics()
        label_w = self._text_width("00000") + 8
        (lo, hi), (left, right) = self.visible_range(), self.axis_span()
        pixels_per_frame = (right - left) / (hi - lo)
        lo, hi = self.x_to_frame(0.0), self.x_to_frame(w)  # every frame under the widget
        step = max(1.0, nice_step(1.0, pixels_per_frame / label_w))
        minor = step / 5.0 if step >= 5 else (1.0 if step > 1 else 0.0)
        baseline = h - 1.0
        pen = QPen(QColor(theme.GRID), 1.0)
        pen.setCosmetic(True)
        if minor > 0 and minor * pixels_per_frame >= 4.0:
            painter.setPen(pen)
            k0, k1 = math.ceil(lo / minor), math.floor(hi / minor)
            xs = np.repeat(self._frames_to_x(np.arange(k0, k1 + 1) * minor), 2)
            ys = np.tile([baseline - 4.0, baseline], k1 - k0 + 1)
            painter.drawPath(arrayToQPath(xs, ys, connect="pairs", finiteCheck=False))
        painter.setFont(self.font())
        k0, k1 = math.ceil(lo / step), math.floor(hi / step)
        for k in range(k0, k1 + 1):
            f = k * step
            x = self.frame_to_x(f)
            painter.setPen(pen)
            painter.drawLine(QPointF(x, baseline - 9), QPointF(x, baseline))
            text = f"{f:g}"
            half = 0.5 * self._text_width(text)
            if x - half >= 0.0 and x + half <= w:  # never a clipped label at an edge
                painter.setPen(QColor(theme.TEXT_DIM))
                rect = QRectF(x - label_w / 2, 2.0, label_w, metrics.height())
                painter.drawText(rect, Qt.AlignmentFlag.AlignCenter, text)
        self._paint_preview_and_markers(painter, float(w), float(h))
        # Keys of the selected object.
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(QColor(theme.SELECTION))
        if self._keys.size:
            painter.drawPath(self._key_diamonds(float(w), baseline - 4.0))

    def _cursor_box(self) -> tuple[float, QRectF, str]:
        """(x, label box, label) of the current frame's line and number."""
        frame = float(self._document.current_frame)
        x = self.frame_to_x(frame)
        text = f"{frame:.3f}".rstrip("0").rstrip(".")
        box_w = self._text_width(text) + 8
        height = self.fontMetrics().height() + 1
        box = QRectF(min(max(x - box_w / 2, 0.0), self.width() - box_w), 1.0, box_w, height)
        return x, box, text

    def _cursor_rect(self) -> QRect:
        """The pixels the current frame's line and number cover (with a pixel to spare)."""
        x, box, _ = self._cursor_box()
        line = QRectF(x - 1.0, 0.0, 2.0, float(self.height()))
        return box.united(line).toAlignedRect().adjusted(-2, -2, 2, 2)

    def _paint_current_frame(self, painter: QPainter) -> None:
        h = self.height()
        x, box, text = self._cursor_box()
        accent = QColor(theme.ACCENT)
        line = QPen(accent, 1.0)
        line.setCosmetic(True)
        painter.setPen(line)
        painter.drawLine(QPointF(x, 0.0), QPointF(x, h))
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(accent)
        painter.drawRoundedRect(box, 2.0, 2.0)
        painter.setPen(QColor("#ffffff"))
        painter.drawText(box, Qt.AlignmentFlag.AlignCenter, text)

    def _scrub_to(self, event: QMouseEvent) -> None:
        frame = self.x_to_frame(event.position().x())
        first, last = self._document.scene.frame_range
        if not event.modifiers() & Qt.KeyboardModifier.ControlModifier:
            frame = first + round(frame - first)
            last = first + math.floor(last - first + _EPS)
        self._document.set_current_frame(float(min(max(frame, first), last)))

    def mousePressEvent(self, event: QMouseEvent) -> None:
        button = event.button()
        marker = self.marker_at(event.position().x())
        if button == Qt.MouseButton.LeftButton and marker is not None and self._pan is None:
            self._marker_drag = marker  # a marker's triangle: drag it along the frames
            self._marker_from = self._markers[marker]
            self._watch_keys(True)  # for Esc (the ruler takes no focus)
            event.accept()
        elif button == Qt.MouseButton.LeftButton and self._pan is None:
            self._scrubbing = True
            self._scrub_to(event)
            event.accept()
        elif button in (Qt.MouseButton.MiddleButton, Qt.MouseButton.RightButton):
            if not self._scrubbing:
                self._pan = (event.position().x(), self.visible_range())
            event.accept()
        else:
            super().mousePressEvent(event)

    def mouseDoubleClickEvent(self, event: QMouseEvent) -> None:
        """A double-click on a marker asks for its new name."""
        marker = self.marker_at(event.position().x())
        if event.button() == Qt.MouseButton.LeftButton and marker is not None:
            self._marker_drag = None
            self.markerDoubleClicked.emit(marker)
            event.accept()
        else:
            super().mouseDoubleClickEvent(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if self._marker_drag is not None:
            frame = float(round(self.x_to_frame(event.position().x())))
            if frame != self._markers[self._marker_drag]:
                self._markers[self._marker_drag] = frame  # drawn here until the release
                self.update()
            event.accept()
        elif self._scrubbing:
            self._scrub_to(event)
            event.accept()
        elif self._pan is not None:
            press, (lo, hi) = self._pan
            left, right = self.axis_span()
            shift = (event.position().x() - press) / (right - left) * (hi - lo)
            self.set_visible_range(lo - shift, hi - shift)
            event.accept()
        else:
            super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        button = event.button()
        if self._marker_drag is not None and button == Qt.MouseButton.LeftButton:
            name, self._marker_drag = self._marker_drag, None
            self._watch_keys(False)
            if self._markers[name] != self._marker_from:
                self.markerMoved.emit(name, self._markers[name])
            event.accept()
        elif self._scrubbing and button == Qt.MouseButton.LeftButton:
            self._scrubbing = False
            event.accept()
        elif self._pan is not None and button in (
            Qt.MouseButton.MiddleButton,
            Qt.MouseButton.RightButton,
        ):
            self._pan = None
            event.accept()
        else:
            super().mouseReleaseEvent(event)

    def _watch_keys(self, on: bool) -> None:
        app = QApplication.instance()
        if app is not None and on:
            app.installEventFilter(self)
        elif app is not None:
            app.removeEventFilter(self)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Esc (wherever the keyboard focus is) during a marker's drag puts the marker back."""
        if (
            event.type() == QEvent.Type.KeyPress
            and isinstance(event, QKeyEvent)
            and event.key() == Qt.Key.Key_Escape
            and self._marker_drag is not None
        ):
            self._markers[self._marker_drag] = self._marker_from
            self._marker_drag = None
            self._watch_keys(False)
            self.update()
            return True
        return super().eventFilter(watched, event)

    def wheelEvent(self, event: QWheelEvent) -> None:
        """Zoom the visible range about the frame under the pointer (like the ease profile)."""
        delta = event.angleDelta().y()
        if delta == 0:
            event.ignore()
            return
        self.zoom(1.02 ** (-delta / 8.0), self.x_to_frame(event.position().x()))
        event.accept()


class Timeline(QWidget):
    """Transport, frame range, scrub ruler with key ticks, current frame and achieved fps."""

    def __init__(
        self, document: Any, parent: QWidget | None = None, frame_axis: FrameAxis | None = None
    ) -> None:
        """frame_axis: the frames shared with the other views over frames; the ruler's visible
        range follows it and drives it."""
        super().__init__(parent)
        self.setAutoFillBackground(True)  # its own background: the dock is not painted under it
        self._document = document
        self.frame_axis = frame_axis
        self.playback = Playback(document, self)
        """The wall-clock playback this timeline controls."""

        self.play_action = self._action("Play", "play", "Space", "Play / pause (Space)")
        self.play_action.setCheckable(True)
        self.play_action.toggled.connect(self._play_toggled)
        self.stop_action = self._action(
            "Stop", "stop", "Shift+Left", "Stop and go to the first frame (Shift+←)"
        )
        self.stop_action.triggered.connect(self.playback.stop)
        self.previous_frame_action = self._action(
            "Previous frame", "previous-frame", "Left", "Previous frame (←)"
        )
        self.previous_frame_action.triggered.connect(lambda: self.step(-1))
        self.next_frame_action = self._action("Next frame", "next-frame", "Right", "Next frame (→)")
        self.next_frame_action.triggered.connect(lambda: self.step(1))
        self.previous_key_action = self._action(
            "Previous key", "previous-key", "Alt+Left", "Jump to the previous key (Alt+←)"
        )
        self.previous_key_action.triggered.connect(lambda: self.jump_to_key(-1))
        self.next_key_action = self._action(
            "Next key", "next-key", "Alt+Right", "Jump to the next key (Alt+→)"
        )
        self.next_key_action.triggered.connect(lambda: self.jump_to_key(1))
        self.loop_action = self._action("Loop", "loop", None, "Loop playback")
        self.loop_action.setCheckable(True)
        self.loop_action.setChecked(self.playback.loop)
        self.loop_action.toggled.connect(self.playback.set_loop)
        self.auto_key_action = self._action(
            "Auto-Key", "record", None,
            "Auto-key (record): a value changed in the inspector or the viewport is keyed at the "
            "current frame; off, a change of an animated value stays unkeyed (orange) until "
            "keyed (I) or the frame changes",
        )  # fmt: skip
        self.auto_key_action.setCheckable(True)
        self.auto_key_action.setIcon(record_icon(self.palette()))
        self.auto_key_action.setChecked(document.auto_key)
        self.auto_key_action.toggled.connect(document.set_auto_key)
        document.autoKeyChanged.connect(self.auto_key_action.setChecked)

        plain = self._plain_action
        self.add_marker_action = plain("Add Marker", "M", "Add a marker at the current frame (M)")
        self.add_marker_action.triggered.connect(lambda: self.add_marker())
        self.delete_marker_action = plain(
            "Delete Marker", "Ctrl+M", "Delete the marker at the current frame (Ctrl+M)"
        )
        self.delete_marker_action.triggered.connect(self._delete_marker_here)
        self.next_marker_action = plain(
            "Next Marker", "Ctrl+Alt+Right", "Jump to the next marker (Ctrl+Alt+→)"
        )
        self.next_marker_action.triggered.connect(lambda: self.jump_to_marker(1))
        self.previous_marker_action = plain(
            "Previous Marker", "Ctrl+Alt+Left", "Jump to the previous marker (Ctrl+Alt+←)"
        )
        self.previous_marker_action.triggered.connect(lambda: self.jump_to_marker(-1))
        self.preview_start_action = plain(
            "Preview Start Here", "Ctrl+Alt+Home", "Playback starts the preview range here"
        )
        self.preview_start_action.triggered.connect(lambda: self._preview_here(start=True))
        self.preview_end_action = plain(
            "Preview End Here", "Ctrl+Alt+End", "Playback ends the preview range here"
        )
        self.preview_end_action.triggered.connect(lambda: self._preview_here(start=False))
        self.clear_preview_action = plain(
            "Clear Preview Range", "Alt+P", "Play the scene's whole range again (Alt+P)"
        )
        self.clear_preview_action.triggered.connect(lambda: self.playback.set_preview_range(None))
        for action, name in (
            (self.add_marker_action, "add_marker"),
            (self.delete_marker_action, "delete_marker"),
            (self.next_marker_action, "next_marker"),
            (self.previous_marker_action, "previous_marker"),
            (self.preview_start_action, "preview_start"),
            (self.preview_end_action, "preview_end"),
            (self.clear_preview_action, "clear_preview"),
        ):
            action.setObjectName(name)

        self.start_spin = _FrameSpinBox("First frame of the scene (one undo step per change)")
        self.end_spin = _FrameSpinBox("Last frame of the scene (one undo step per change)")
        self.frame_spin = _FrameSpinBox("Current frame")
        self.ruler = FrameRuler(document)
        if frame_axis is not None:
            link_ruler(frame_axis, self.ruler)
        self.fps_field = _FrameSpinBox("Frames per second of the scene (one undo step)")
        self.fps_field.setRange(0.001, 1000.0)
        self.fps_field.setMinimumWidth(self.fontMetrics().horizontalAdvance("000.00") + 16)
        self.fps_field.setMaximumWidth(self.fontMetrics().horizontalAdvance("0000.000") + 16)
        self.fps_label = QLabel()
        self.fps_label.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.fps_label.setMinimumWidth(self.fontMetrics().horizontalAdvance("000.0 / 000 fps") + 8)

        self._buttons: dict[QAction, QToolButton] = {}
        # The ruler on a row of its own, the timeline's full width (so it can line up with the
        # ease profile above it); the transport and the frame boxes under it.
        layout = QVBoxLayout(self)
        # No minimum size pushed onto a top-level timeline (offscreen Qt cannot propagate it).
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)
        layout.setContentsMargins(0, 2, 0, 3)
        layout.setSpacing(2)
        layout.addWidget(self.ruler, 1)
        row = QHBoxLayout()
        row.setContentsMargins(6, 0, 6, 0)
        row.setSpacing(2)
        layout.addLayout(row)
        for action in (
            self.stop_action,
            self.previous_key_action,
            self.previous_frame_action,
            self.play_action,
            self.next_frame_action,
            self.next_key_action,
            self.loop_action,
            self.auto_key_action,
        ):
            button = QToolButton(self)
            button.setDefaultAction(action)
            button.setAutoRaise(True)
            button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            button.setIconSize(QSize(16, 16))
            row.addWidget(button)
            self._buttons[action] = button
        row.addSpacing(12)
        row.addWidget(self._caption("Start"))
        row.addWidget(self.start_spin)
        row.addSpacing(8)
        row.addWidget(self._caption("End"))
        row.addWidget(self.end_spin)
        row.addStretch(1)
        row.addWidget(self._caption("Frame"))
        row.addWidget(self.frame_spin)
        row.addSpacing(10)
        row.addWidget(self._caption("fps"))
        row.addWidget(self.fps_field)
        row.addWidget(self.fps_label)

        self.start_spin.valueChanged.connect(self._start_edited)
        self.end_spin.valueChanged.connect(self._end_edited)
        self.frame_spin.valueChanged.connect(self._frame_edited)
        self.fps_field.valueChanged.connect(self._fps_edited)
        self.ruler.markerMoved.connect(self.move_marker)
        self.ruler.markerDoubleClicked.connect(self._ask_marker_name)
        self.playback.previewRangeChanged.connect(
            lambda: self.ruler.set_preview_range(self.playback.preview_range)
        )
        self.playback.playingChanged.connect(self._playing_changed)
        self.playback.achievedFpsChanged.connect(self._show_fps)
        self.playback.loopChanged.connect(self.loop_action.setChecked)
        document.currentFrameChanged.connect(self._frame_changed)
        document.changed.connect(self._on_change)
        document.sceneReplaced.connect(self._scene_replaced)
        document.selectionChanged.connect(self._refresh_keys)
        self._scene_replaced()

    def _action(self, text: str, icon: str, shortcut: str | None, tip: str) -> QAction:
        action = QAction(_icon(icon, self.palette()), text, self)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
            action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
        action.setToolTip(tip)
        self.addAction(action)
        return action

    def _plain_action(self, text: str, shortcut: str, tip: str) -> QAction:
        action = QAction(text, self)
        action.setShortcut(QKeySequence(shortcut))
        action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
        action.setToolTip(tip)
        self.addAction(action)
        return action

    # -- markers and the preview range (the scene's, edited through the document) -------------

    @property
    def markers(self) -> dict[str, float]:
        """The scene's markers, name → frame (a copy: edit them with the methods below)."""
        return {m.name: m.frame for m in self._document.scene.markers}

    def add_marker(self, frame: float | None = None, name: str | None = None) -> str:
        """A marker at ``frame`` (the current frame) named ``name`` (``F_<frame>``, made unique);
        returns its name. A name in use is refused. One undo step."""
        added: str = self._document.add_marker(frame, name)
        return added

    def rename_marker(self, old: str, new: str) -> None:
        """Rename marker ``old`` to ``new`` (refused if ``new`` names another marker)."""
        self._document.rename_marker(old, new)

    def move_marker(self, name: str, frame: float) -> None:
        """Put marker ``name`` at ``frame`` (one undo step)."""
        self._document.move_marker(name, frame)

    def delete_marker(self, name: str) -> None:
        """Remove marker ``name`` (one undo step)."""
        self._document.delete_marker(name)

    def _delete_marker_here(self) -> None:
        frame = float(self._document.current_frame)
        for name, at in list(self.markers.items()):
            if abs(at - frame) < 0.5:
                self.delete_marker(name)

    def jump_to_marker(self, direction: int) -> str | None:
        """Go to the next (+1) or previous (−1) marker; returns its name (None if none)."""
        frame = float(self._document.current_frame)
        if direction > 0:
            later = [(f, n) for n, f in self.markers.items() if f > frame + _EPS]
            target = min(later) if later else None
        else:
            earlier = [(f, n) for n, f in self.markers.items() if f < frame - _EPS]
            target = max(earlier) if earlier else None
        if target is None:
            return None
        self.playback.pause()
        self._document.set_current_frame(target[0])
        return target[1]

    def _ask_marker_name(self, name: str) -> None:
        from PySide6.QtWidgets import QInputDialog

        text, ok = QInputDialog.getText(self, "Rename marker", f"New name of {name!r}:", text=name)
        if ok and text != name:
            try:
                self.rename_marker(name, text)
            except ValueError as error:
                self.ruler.setToolTip(str(error))

    def _show_markers(self) -> None:
        self.ruler.set_markers(self.markers)

    def _preview_here(self, *, start: bool) -> None:
        frame = float(self._document.current_frame)
        first, last = self.playback.preview_range or self._document.scene.frame_range
        frames = (frame, last) if start else (first, frame)
        if frames[0] < frames[1]:
            self.playback.set_preview_range(frames)

    def button_for(self, action: QAction) -> QToolButton:
        """The transport button showing one of the actions (play_action, stop_action, …)."""
        return self._buttons[action]

    def _caption(self, text: str) -> QLabel:
        label = QLabel(text)
        label.setStyleSheet(f"color: {theme.TEXT_DIM};")
        return label

    # -- commands ---------------------------------------------------------------------------

    def step(self, direction: int) -> None:
        """Go one whole frame forward (+1) or back (−1); pauses playback."""
        self.playback.pause()
        frame = float(self._document.current_frame)
        forward = math.floor(frame + _EPS) + 1.0
        back = math.ceil(frame - _EPS) - 1.0
        self._document.set_current_frame(forward if direction > 0 else back)

    def jump_to_key(self, direction: int) -> None:
        """Go to the selected object's next (+1) or previous (−1) key, if there is one."""
        keys = object_key_frames(_selected_object(self._document))
        frame = float(self._document.current_frame)
        if direction > 0:
            later = keys[keys > frame + _EPS]
            target = later[0] if later.size else None
        else:
            earlier = keys[keys < frame - _EPS]
            target = earlier[-1] if earlier.size else None
        if target is not None:
            self.playback.pause()
            self._document.set_current_frame(float(target))

    # -- edits from the widgets ---------------------------------------------------------------

    def _start_edited(self, value: float) -> None:
        _, end = self._document.scene.frame_range
        self._set_range(value, max(value, end))

    def _end_edited(self, value: float) -> None:
        start, _ = self._document.scene.frame_range
        self._set_range(min(start, value), value)

    def _set_range(self, start: float, end: float) -> None:
        if (start, end) != tuple(self._document.scene.frame_range):
            self._document.set_frame_range(start, end)
        self._settings_changed()  # the document may have said no change: show what is

    def _fps_edited(self, value: float) -> None:
        if value != self._document.scene.fps:
            self._document.set_fps(value)

    def _frame_edited(self, value: float) -> None:
        self._document.set_current_frame(value)

    def _play_toggled(self, on: bool) -> None:
        if on:
            self.playback.play()
        else:
            self.playback.pause()

    # -- document and playback signals --------------------------------------------------------

    def _playing_changed(self, playing: bool) -> None:
        self.play_action.blockSignals(True)
        self.play_action.setChecked(playing)
        self.play_action.blockSignals(False)
        self.play_action.setIcon(_icon("pause" if playing else "play", self.palette()))
        self.play_action.setText("Pause" if playing else "Play")
        self._show_fps(self.playback.achieved_fps)

    def _show_fps(self, fps: float) -> None:
        target = self._document.scene.fps
        playing = self.playback.playing and fps > 0.0
        self.fps_label.setText(f"{fps:.1f} / {target:g} fps" if playing else f"{target:g} fps")
        sheet = f"color: {theme.TEXT if playing else theme.TEXT_DIM};"
        if self.fps_label.styleSheet() != sheet:  # (a new sheet restyles the label)
            self.fps_label.setStyleSheet(sheet)
        self.fps_label.setToolTip(
            f"Achieved playback rate while playing; the scene plays at {target:g} fps"
        )

    def _frame_changed(self, frame: float) -> None:
        self.frame_spin.set_quietly(frame)
        self.ruler.show_current_frame()

    def _settings_changed(self) -> None:
        first, last = self._document.scene.frame_range
        self.start_spin.set_quietly(first)
        self.end_spin.set_quietly(last)
        self.fps_field.set_quietly(self._document.scene.fps)
        self._show_fps(self.playback.achieved_fps)
        self.ruler.update()

    def _scene_replaced(self) -> None:
        self._settings_changed()
        self._show_markers()
        self.ruler.set_preview_range(self.playback.preview_range)
        self.frame_spin.set_quietly(float(self._document.current_frame))
        self._refresh_keys()

    def _refresh_keys(self) -> None:
        self.ruler.set_key_frames(object_key_frames(_selected_object(self._document)))

    def _on_change(self, change: DocumentChange) -> None:
        if change.settings:
            self._settings_changed()
            self._show_markers()
        obj = _selected_object(self._document)
        if (
            obj is not None
            and change.redraws
            and obj.key_frames_change_with(change.parts(obj.name))
        ):
            self._refresh_keys()
