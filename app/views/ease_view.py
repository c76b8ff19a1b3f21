"""The ease profile: the selected object's distance-time s(frame) above its speed(frame).

Both plots share the frame axis (``setXLink``); ``frame_axis_span`` gives its data area's pixels so
the main window can line the timeline's ruler up with it. A preset selector converts the timing
(linear, sine, sine with cruise, constant acceleration, custom track, position-time pairs at
constant or smooth speed) through ``Document.set_timing``. The preset's parameters are vertical
lines the user drags, in frames: an ease's start and end, t1/t2 (constant acceleration: "rest",
"t1", "t2", "stop") or k1/k2 (sine with cruise), the given frames of position-time pairs. A drag is
one live edit (one undo step; Esc cancels), snapped to whole frames unless Ctrl is held; so is a
drag of a custom track's key (frame and value, kept between its neighbours and in [0, 1]). Lines on
top of each other (t1 = t2, or t2 pushed onto the stop) split by the drag's direction: left moves
the first of them, right the last. So the lecture's problem (at rest at 22, fastest at 34, stopped
at 67) is set by dragging rest to 22, stop to 67 and t1, t2 to 34. The view also shows the maximum
speed and its frame(s), and the current frame as a line in both plots. A path edit keeps s(frame):
only the speed is rescaled by the new length. The speed axis fits the peak; within a burst of
changes (a drag) it holds while the curve fits, and fits again once the burst is over.
"""

from __future__ import annotations

import contextlib
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject, QPoint, QPointF, Qt, QTimer
from PySide6.QtWidgets import QComboBox, QLabel, QWidget

from app import theme
from app.changes import DocumentChange
from app.document import Document, LiveEdit
from app.views._ease_model import PRESET_TIPS, PRESETS, curve_samples, fastest
from app.views._path_geometry import timing_key
from app.views._plot_items import (
    DragLine,
    DragPoints,
    SteadyLabel,
    cosmetic_pen,
    header_and_body,
    keep_name,
    skip_hover_while_dragging,
    style_plot,
)
from core.edits import ObjectEdit
from core.timing import (
    PathMotion,
    TrackTiming,
    convert_timing,
    moved_timing_key,
    parameters_at,
    preset_of,
    timing_parameters,
    with_parameter,
)

__all__ = ["EaseView"]

_HINT = (
    "Drag a line to move the parameter (whole frames; Ctrl frees, Esc cancels) · "
    "lines on top of each other: drag left for the first, right for the last"
)
_LINE_COLOURS = {
    "start": theme.TEXT_DIM,
    "end": theme.TEXT_DIM,
    "a": theme.CHANNEL_COLORS[0],
    "b": theme.CHANNEL_COLORS[1],
}
SETTLE_MS = 300
"""Changes closer than this are one burst (a drag): the speed axis holds, then fits after it."""
HOLD_FILL = 0.5
"""Within a burst the speed axis holds while the peak fills at least this much of it."""
HOLD_ROOM = 1.25
"""Within a burst a speed axis that has to grow takes this much room more."""
_LABEL_HEIGHTS = {"start": 0.9, "a": 0.9, "b": 0.6, "end": 0.1}
"""Where each line's label sits (0 bottom, 1 top of the distance plot): clear of the s-curve."""


class EaseView(QWidget):
    """Distance-time and speed of the selected object's timing, with draggable parameters."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._object: str | None = None
        self._edit: LiveEdit | None = None
        self._drag_name: str | None = None
        self._lines: dict[str, tuple[DragLine, DragLine]] = {}
        # What the curves show (timing key, frame span) and the path length the speed is for.
        self._shown: tuple[Any, ...] | None = None
        self._length: float | None = None
        self._frames = np.zeros(0)
        self._s = np.zeros(0)
        self._unit_speed = np.zeros(0)
        self._top = (0.0, 0.0, 0.0)
        self._settle = QTimer(self)
        self._settle.setSingleShot(True)
        self._settle.setInterval(SETTLE_MS)
        self._settle.timeout.connect(self._fit_speed)

        self.title_label = QLabel()
        self.preset_box = QComboBox()
        for key, label in PRESETS.items():
            self.preset_box.addItem(label, key)
            self.preset_box.setItemData(
                self.preset_box.count() - 1, PRESET_TIPS[key], Qt.ItemDataRole.ToolTipRole
            )
        self.preset_box.setToolTip("The kind of timing: converting keeps the frames it can")
        self.speed_label = SteadyLabel()
        self.speed_label.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.speed_label.setToolTip("The fastest speed along the path and the frame it happens")
        for label in (self.title_label, self.speed_label):
            label.setTextFormat(Qt.TextFormat.RichText)

        self.plots = pg.GraphicsLayoutWidget()
        skip_hover_while_dragging(self.plots.scene())
        self.plots.setBackground(theme.BACKGROUND)
        self.plots.setToolTip(_HINT)
        self.distance_plot: pg.PlotItem = self.plots.addPlot(row=0, col=0)
        self.speed_plot: pg.PlotItem = self.plots.addPlot(row=1, col=0)
        self.speed_plot.setXLink(self.distance_plot)
        for plot in (self.distance_plot, self.speed_plot):
            style_plot(plot)
            plot.getAxis("left").setWidth(46)
            plot.getViewBox().setMouseEnabled(x=True, y=False)
        self.distance_plot.sigXRangeChanged.connect(self._on_x_range)
        self.distance_plot.setLabel("left", "s", color=theme.TEXT_DIM)
        self.speed_plot.setLabel("left", "speed /frame", color=theme.TEXT_DIM)
        self.speed_plot.setLabel("bottom", "frame", color=theme.TEXT_DIM)
        self.distance_plot.getAxis("bottom").setStyle(showValues=False)
        self.speed_plot.getAxis("left").enableAutoSIPrefix(False)

        self.distance_curve = pg.PlotCurveItem(pen=cosmetic_pen(theme.TEXT))
        self.speed_curve = pg.PlotCurveItem(pen=cosmetic_pen(theme.Y_COLOR))
        self.distance_plot.addItem(self.distance_curve)
        self.speed_plot.addItem(self.speed_curve)
        self.keys_item = DragPoints(
            self._on_key_drag,
            lambda *_: None,
            size=9,
            symbol="o",
            pen=pg.mkPen(theme.BACKGROUND),
            brush=pg.mkBrush(theme.TEXT),
        )
        self.keys_item.setZValue(30)
        self.distance_plot.addItem(self.keys_item)
        self._current_lines = []
        for plot in (self.distance_plot, self.speed_plot):
            line = pg.InfiniteLine(angle=90, movable=False, pen=cosmetic_pen(theme.ACCENT))
            line.setZValue(20)
            plot.addItem(line, ignoreBounds=True)
            self._current_lines.append(line)
        self._peak = pg.ScatterPlotItem(
            size=8, symbol="o", pen=pg.mkPen(theme.BACKGROUND), brush=pg.mkBrush(theme.SELECTION)
        )
        self.speed_plot.addItem(self._peak)

        header_and_body(self, [self.title_label, self.preset_box], self.speed_label, self.plots)

        self.preset_box.activated.connect(self._on_preset)
        self.plots.installEventFilter(self)
        self.plots.viewport().installEventFilter(self)
        document.sceneReplaced.connect(self._on_scene_replaced)
        document.selectionChanged.connect(self._on_selection)
        document.changed.connect(self._on_change)
        document.currentFrameChanged.connect(self._update_current)
        self._object = document.selected_object
        self._refresh(fit=True)

    # -- public helpers (tests, other views) ----------------------------------------------------

    def line(self, name: str, plot: int = 1) -> DragLine | None:
        """The draggable line of a parameter ("start", "a", "b", "end", "joint2") in the distance
        (plot 0) or speed (plot 1) plot, or None."""
        pair = self._lines.get(name)
        return None if pair is None else pair[plot]

    def pixel_of(self, frame: float, value: float, plot: int = 1) -> QPoint:
        """(frame, value) of the distance (0) or speed (1) plot as a pixel of
        ``plots.viewport()`` (through the plot's own transform)."""
        box = (self.distance_plot, self.speed_plot)[plot].getViewBox()
        return self.plots.mapFromScene(box.mapViewToScene(QPointF(frame, value)))

    def frame_axis_span(self) -> tuple[float, float]:
        """(left, right): x pixels, in this widget's coordinates, of the plots' data area — where
        the first and last frame of the x range are drawn (both plots; they are x-linked)."""
        box = self.speed_plot.getViewBox()
        rect = box.sceneBoundingRect()
        to_view = self.plots.viewportTransform()
        viewport = self.plots.viewport()
        left = viewport.mapTo(self, to_view.map(rect.topLeft()))
        right = viewport.mapTo(self, to_view.map(rect.topRight()))
        return left.x(), right.x()

    def line_names(self) -> list[str]:
        """The parameters shown as lines, in frame order."""
        return list(self._lines)

    # -- document signals ------------------------------------------------------------------------

    def _on_scene_replaced(self) -> None:
        self._end_gesture()
        self._object = self._document.selected_object
        self._refresh(fit=True)

    def _on_selection(self) -> None:
        name = self._document.selected_object
        if name != self._object:
            self._end_gesture()
            self._object = name
            self._refresh(fit=True)

    def _on_change(self, change: DocumentChange) -> None:
        """Follow an edit by its records (``app.changes``)."""
        if not change.redraws:
            return
        for name in change.reshaped():
            self._on_object_changed(name)
        if change.settings:
            self._on_settings()

    def _on_settings(self) -> None:
        self._refresh(fit=True)

    def _on_x_range(self, *_: object) -> None:
        self._place_labels()

    def _on_object_changed(self, name: str) -> None:
        if name == self._object:
            self._refresh()

    # -- model access --------------------------------------------------------------------------

    def _motion(self) -> PathMotion | None:
        return self._document.path_motion(self._object)

    # -- drawing -------------------------------------------------------------------------------

    def _refresh(self, fit: bool = False) -> None:
        motion = self._motion()
        if motion is None:
            self._clear()
            if fit:  # nothing to time: the frame axis still shows the scene's range
                first, last = self._document.scene.frame_range
                self._fit_frames(first, max(last, first + 1.0))
            return
        timing = motion.timing
        self.title_label.setText(f"<b>{self._object}</b>")
        keep_name(self.title_label, self._object)
        key = preset_of(timing)
        self.preset_box.setEnabled(True)
        blocker = self.preset_box.blockSignals(True)
        self.preset_box.setCurrentIndex(list(PRESETS).index(key) if key in PRESETS else -1)
        self.preset_box.blockSignals(blocker)

        first, last = self._document.scene.frame_range
        start, end = motion.frame_range
        first, last = min(first, start), max(last, end)
        if not last > first:
            last = first + 1.0
        shown = (timing_key(timing), first, last)
        if shown != self._shown:  # a path edit keeps s(frame): only the speed's scale L changes
            frames = curve_samples(timing, first, last)
            s = np.asarray(timing.evaluate(frames), dtype=np.float64)
            self._frames, self._s = frames, s
            self._unit_speed = np.asarray(timing.evaluate(frames, 1), dtype=np.float64).reshape(
                frames.shape
            )
            self.distance_curve.setData(frames, s)
            if isinstance(timing, TrackTiming):
                keys = timing.track
                self.keys_item.setData(np.asarray(keys.frames), np.asarray(keys.values))
            else:
                self.keys_item.setData([], [])
            self._shown = shown if self._draw_lines(timing) else None
            self._length = None
        frames = self._frames
        if motion.length != self._length:
            self._length = motion.length
            speed = self._unit_speed * motion.length  # PathMotion.speed: L · ds/dframe
            self.speed_curve.setData(frames, speed)
            self._top = fastest(frames, speed)
            self._peak.setData([self._top[1]], [self._top[0]])
        top, at, until = self._top
        when = f"frame {at:.0f}" if until - at < 0.5 else f"frames {at:.0f}–{until:.0f}"
        self.speed_label.setText(f"max speed <b>{top:.3g}</b> /frame at <b>{when}</b>")
        self._update_current()
        self._fit_speed(hold=not fit)
        if fit:
            self._fit_frames(first, last)
            s = self._s
            self.distance_plot.setYRange(min(0.0, float(s.min())), max(1.0, float(s.max())))

    def _fit_speed(self, hold: bool = False) -> None:
        """Fit the speed axis to the peak; with ``hold``, within a burst of changes (a drag) keep
        it while the curve fits and fills over half of it, fitting once the burst is over."""
        top = self._top[0]
        low, high = -0.04 * top, max(top, 1e-9) * 1.08
        shown_low, shown_high = self.speed_plot.getViewBox().viewRange()[1]
        if hold and self._settle.isActive():
            if shown_low <= low and HOLD_FILL * shown_high <= high <= shown_high:
                self._settle.start()
                return
            low, high = HOLD_ROOM * low, HOLD_ROOM * high  # room to grow further without a jump
        if (low, high) != (shown_low, shown_high):
            self.speed_plot.setYRange(low, high, padding=0.0)
        if hold:
            self._settle.start()
        else:
            self._settle.stop()

    def _fit_frames(self, first: float, last: float) -> None:
        pad = 0.03 * (last - first)
        self.distance_plot.setXRange(first - pad, last + pad, padding=0.0)

    def _clear(self) -> None:
        keep_name(self.title_label, self._object)
        self._shown = None
        self._length = None
        self._settle.stop()
        for item in (self.distance_curve, self.speed_curve, self.keys_item, self._peak):
            item.setData([], [])
        self._draw_lines(None)
        blocker = self.preset_box.blockSignals(True)
        self.preset_box.setCurrentIndex(-1)
        self.preset_box.blockSignals(blocker)
        self.preset_box.setEnabled(False)
        self.speed_label.setText("")
        dim = theme.TEXT_DIM
        if self._object is None:
            self.title_label.setText(f"<span style='color:{dim}'>No object selected</span>")
        else:
            self.title_label.setText(
                f"<b>{self._object}</b> <span style='color:{dim}'>has no motion path to time</span>"
            )
        self._update_current()

    def _draw_lines(self, timing: Any) -> bool:
        """Show the timing's parameter lines; False if kept as they were (a drag is on)."""
        wanted = [] if timing is None else timing_parameters(timing)
        names = [h.name for h in wanted]
        if names != list(self._lines):
            if self._edit is not None:
                return False  # never pull a line from under the pointer mid-drag (it comes back)
            for pair in self._lines.values():
                for plot, line in zip((self.distance_plot, self.speed_plot), pair, strict=True):
                    plot.removeItem(line)
            self._lines = {}
            for handle in wanted:
                colour = _LINE_COLOURS.get(handle.name, theme.CHANNEL_COLORS[2])
                pair = (
                    DragLine(handle.name, self._on_line_drag, colour, handle.label),
                    DragLine(handle.name, self._on_line_drag, colour),
                )
                for z, (plot, line) in enumerate(
                    zip((self.distance_plot, self.speed_plot), pair, strict=True)
                ):
                    line.setZValue(10 + z)
                    plot.addItem(line, ignoreBounds=True)
                self._lines[handle.name] = pair
        for rank, handle in enumerate(wanted):
            for line in self._lines[handle.name]:
                line.setValue(handle.frame)
            label = self._lines[handle.name][0].label
            label.setFormat(handle.label)
            label.setPosition(_LABEL_HEIGHTS.get(handle.name, 0.9 - 0.12 * (rank % 2)))
        self._place_labels()
        return True

    def _place_labels(self) -> None:
        """Labels right of their line, or left of it near the plot's right edge (never clipped)."""
        low, high = self.distance_plot.getViewBox().viewRange()[0]
        for first, _ in self._lines.values():
            side = 1.0 if first.value() > low + 0.82 * (high - low) else 0.0
            first.label.anchors = [(side, 0.5), (side, 0.5)]
            first.label.updatePosition()

    def _update_current(self, _frame: float | None = None) -> None:
        frame = self._document.current_frame
        visible = self._motion() is not None
        for line in self._current_lines:
            line.setValue(frame)
            line.setVisible(visible)

    # -- gestures ------------------------------------------------------------------------------

    def _on_preset(self, index: int) -> None:
        motion = self._motion()
        key = self.preset_box.itemData(index)
        if motion is None or self._object is None or key is None or key == preset_of(motion.timing):
            return
        self._end_gesture()
        try:
            timing = convert_timing(motion, str(key), self._document.scene.frame_range)
            self._document.set_timing(self._object, timing)
        except ValueError as error:
            self.speed_label.setText(f"<span style='color:{theme.X_COLOR}'>{error}</span>")
            self._refresh()
            return
        self._refresh(fit=True)

    def _end_gesture(self) -> None:
        if self._edit is not None:
            self._edit.commit()
            self._edit = None

    def _on_line_drag(
        self, phase: str, name: str, press: float, value: float, mods: Qt.KeyboardModifier
    ) -> None:
        motion = self._motion()
        if motion is None or self._object is None:
            return
        if phase == "start":
            self._end_gesture()
            text = "Change timing" if name.startswith("joint") else "Change ease"
            self._edit = self._document.begin_edit(text, self._object)
            self._drag_name = name
        edit = self._edit
        if edit is None or not edit.active:
            self._edit = None
            return
        free = bool(mods & Qt.KeyboardModifier.ControlModifier)
        frame = value if free else float(np.round(value))
        gap = 0.01 if free else 1.0

        def retime(target: Any) -> ObjectEdit:
            timing = target.position.timing
            chosen = name
            together = parameters_at(timing, name)
            if len(together) > 1 and value != press:
                # Lines on one frame: a drag to the left moves the first of them, to the right
                # the last, so it never pushes the others along.
                chosen = together[0] if value < press else together[-1]
            self._drag_name = chosen
            return target.set_timing(with_parameter(timing, chosen, frame, gap))

        with contextlib.suppress(ValueError):  # an impossible position: keep the last one
            edit.apply(retime)
        if phase == "finish":
            edit.commit()
            self._edit = None
            self._drag_name = None
            self._refresh()

    def _on_key_drag(
        self, phase: str, index: int, press: QPointF, pos: QPointF, mods: Qt.KeyboardModifier
    ) -> None:
        motion = self._motion()
        if motion is None or self._object is None or not isinstance(motion.timing, TrackTiming):
            return
        if phase == "start":
            self._end_gesture()
            self._edit = self._document.begin_edit("Move timing key", self._object)
        edit = self._edit
        if edit is None or not edit.active:
            self._edit = None
            return
        free = bool(mods & Qt.KeyboardModifier.ControlModifier)
        dframe, dvalue = pos.x() - press.x(), pos.y() - press.y()

        def move(target: Any) -> ObjectEdit:
            track = moved_timing_key(target.position.timing.track, index, dframe, dvalue, free)
            return target.set_timing(TrackTiming(track))

        with contextlib.suppress(ValueError):
            edit.apply(move)
        if phase == "finish":
            edit.commit()
            self._edit = None

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Esc cancels a drag of a parameter line."""
        kind = event.type()
        keys = (QEvent.Type.KeyPress, QEvent.Type.ShortcutOverride)
        if kind in keys and event.key() == Qt.Key.Key_Escape and self._edit is not None:
            if kind == QEvent.Type.KeyPress:
                edit, self._edit = self._edit, None
                self._drag_name = None
                edit.cancel()
            event.accept()
            return True
        return super().eventFilter(watched, event)
