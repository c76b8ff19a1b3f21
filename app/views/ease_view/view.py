"""The ease profile: the selected object's distance-time s(frame) above its speed(frame).

Both plots share the frame axis (x-linked); given a ``FrameAxis`` their x range follows it and
drives it (``link_view_box``), and ``frame_axis_span`` gives the data area's pixels so the main
window can line the timeline's ruler up with it. A preset selector converts the timing (linear,
sine, sine with cruise, constant acceleration, custom track, position-time pairs at constant or
smooth speed) through ``Document.set_timing``. The preset's parameters are vertical lines the user
drags, in frames: an ease's start and end, t1/t2 (constant acceleration: "rest", "t1", "t2",
"stop") or k1/k2 (sine with cruise), the given frames of position-time pairs; a custom track's
keys are dragged in frame and value. The rules of those drags are in ``gestures`` (whole frames
unless Ctrl, lines never crossing, lines on one frame split by the drag's direction), so the
lecture's problem (at rest at 22, fastest at 34, stopped at 67) is set by dragging rest to 22,
stop to 67 and t1, t2 to 34. The view also shows the maximum speed and its frame(s), and the
current frame as a line in both plots.

This module wires the pieces (``model``, ``items``, ``gestures``, ``actions``) and repaints from
each change's records (``layers_for``): the timing is sampled again when the timing changed (or
the path under position-time pairs); a path edit otherwise keeps s(frame) and only rescales the
speed by the new length. The speed axis fits the peak; within a burst of changes (a drag) it holds
while the curve fits, and fits again once the burst is over.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
from PySide6.QtCore import QPoint, QPointF, Qt, QTimer, Signal
from PySide6.QtWidgets import QComboBox, QWidget

from app import theme
from app.changes import DocumentChange
from app.document import Document
from app.views.drag import Drag
from app.views.ease_view import gestures
from app.views.ease_view.actions import EaseMenu, ease_actions
from app.views.ease_view.items import EaseLayers, ease_plots
from app.views.ease_view.model import (
    PRESET_TIPS,
    PRESETS,
    SETTLE_MS,
    backwards_span,
    curve_samples,
    fastest,
    speed_range,
)
from app.views.elided import ElidedLabel
from app.views.follow_selection import ShowsSelectedObject
from app.views.frame_axis import FrameAxis, link_view_box
from app.views.plot_items import (
    FINISH,
    START,
    DragLine,
    PointerDrag,
    SteadyLabel,
    header_and_body,
    keep_name,
)
from core.curve import FloatArray
from core.timing import (
    PairTiming,
    PathMotion,
    TrackTiming,
    convert_timing,
    preset_of,
    timing_parameters,
)

__all__ = ["ALL_LAYERS", "EaseView", "layers_for"]

TIMING, SPEED = "timing", "speed"
"""The view's layers: the timing sampled (s-curve, keys, lines, preset); the speed drawn from it
(the samples of s' times the path's length) with the peak."""
ALL_LAYERS = frozenset({TIMING, SPEED})
_HINT = (
    "Drag a line to move the parameter (whole frames; Ctrl frees, Esc cancels) · "
    "lines on top of each other: drag left for the first, right for the last · "
    "Home frames the timing · right-click for the menu"
)


def layers_for(parts: Iterable[str], timing: Any) -> frozenset[str]:
    """The layers an edit of the shown object redraws, from the parts it changed
    (``core.edits.OBJECT_PARTS``) and its timing now."""
    changed = frozenset(parts)
    if "timing" in changed or ("path" in changed and isinstance(timing, PairTiming)):
        return ALL_LAYERS  # position-time pairs sit on the path: its edit retimes them
    if "path" in changed:
        return frozenset({SPEED})  # s(frame) is kept; the speed's scale is the new length
    return frozenset()


class EaseView(ShowsSelectedObject, QWidget):
    """Distance-time and speed of the selected object's timing, with draggable parameters."""

    plot_area_resized = Signal()
    """The plots' data area moved or changed size (``frame_axis_span`` changed)."""

    def __init__(
        self,
        document: Document,
        parent: QWidget | None = None,
        frame_axis: FrameAxis | None = None,
    ) -> None:
        super().__init__(parent)
        self._document = document
        self._object: str | None = None
        self._drag: Drag | None = None
        self._lines_stale = False  # the parameters changed mid-drag: new lines after it
        self._drawn = False
        self._message = ""
        self._backwards: tuple[float, float] | None = None  # frames where the ease runs back
        self._frames: FloatArray = np.zeros(0)
        self._s: FloatArray = np.zeros(0)
        self._unit_speed: FloatArray = np.zeros(0)
        self._span = (0.0, 1.0)
        self._top = (0.0, 0.0, 0.0)
        self._settle = QTimer(self)
        self._settle.setSingleShot(True)
        self._settle.setInterval(SETTLE_MS)
        self._settle.timeout.connect(self._fit_speed)
        self.frame_axis = frame_axis

        self.title_label = ElidedLabel()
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
        for rich in (self.title_label, self.speed_label):
            rich.setTextFormat(Qt.TextFormat.RichText)

        self.plots, self.distance_plot, self.speed_plot = ease_plots(_HINT)
        self.layers = EaseLayers(
            self.distance_plot, self.speed_plot, self._on_line_drag, self._on_key_drag
        )
        self.distance_curve = self.layers.distance_curve
        self.speed_curve = self.layers.speed_curve
        self.keys_item = self.layers.keys
        self.current_lines = self.layers.current_lines
        self.distance_plot.sigXRangeChanged.connect(self._on_x_range)
        self.distance_plot.getViewBox().sigResized.connect(self.plot_area_resized)

        header_and_body(self, [self.title_label, self.preset_box], self.speed_label, self.plots)
        self.key_actions = ease_actions(self, self, [self.plots, self.plots.viewport()])
        self.menu = EaseMenu(self, self.key_actions, self)

        self.preset_box.activated.connect(self._on_preset)
        self.plots.scene().sigMouseClicked.connect(self._on_scene_click)
        self.follow_selection()
        document.changed.connect(self._on_change)
        document.currentFrameChanged.connect(self._update_current)
        if frame_axis is not None:
            link_view_box(frame_axis, self.distance_plot.getViewBox())
        self._object = document.selected_object
        self._redraw(ALL_LAYERS, fit=True)

    # -- public helpers (tests, other views, the actions) ----------------------------------------

    def line(self, name: str, plot: int = 1) -> DragLine | None:
        """The draggable line of a parameter ("start", "a", "b", "end", "joint2") in the distance
        (plot 0) or speed (plot 1) plot, or None."""
        return self.layers.lines.line(name, plot)

    def line_names(self) -> list[str]:
        """The parameters shown as lines, in frame order."""
        return self.layers.lines.names()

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

    @property
    def preset(self) -> str | None:
        """The ``core.timing.TIMING_PRESETS`` entry of the shown timing, or None."""
        motion = self._motion()
        return None if motion is None else preset_of(motion.timing)

    def has_timing(self) -> bool:
        """Whether a timing is shown (the selected object moves along a path)."""
        return self._motion() is not None

    def is_dragging(self) -> bool:
        """Whether a drag of a line or a key is on (Esc applies)."""
        return self._drag is not None and self._drag.active

    def fit(self) -> None:
        """Frame the timing: its frames (and the scene's), the whole s range, the speed (Home)."""
        if self._motion() is None:
            first, last = self._document.scene.frame_range
            self._fit_frames(first, max(last, first + 1.0))
            return
        self._fit_frames(*self._span)
        s = self._s
        if s.size:
            self.distance_plot.setYRange(min(0.0, float(s.min())), max(1.0, float(s.max())))
        self._fit_speed()

    def cancel_drag(self) -> bool:
        """Abandon the drag in progress, its before-state back (Esc); False if none was on."""
        drag, self._drag = self._drag, None
        cancelled = drag is not None and drag.cancel()
        self._after_drag()
        return cancelled

    def choose_preset(self, key: str) -> None:
        """Convert the timing to another preset (``core.timing.convert_timing``): one undo step,
        the new timing framed."""
        motion = self._motion()
        if motion is None or self._object is None or key == preset_of(motion.timing):
            return
        self._end_gesture()
        try:
            timing = convert_timing(motion, key, self._document.scene.frame_range)
            self._document.set_timing(self._object, timing)
        except ValueError as error:
            self._say(str(error))
            return
        self._say("")
        self.fit()

    # -- document signals ------------------------------------------------------------------------

    def _show_object(self, name: str | None) -> None:
        """Show another object (or the same one in a new scene): the gesture and message end."""
        self._end_gesture()
        self._object = name
        self._message = ""
        self._redraw(ALL_LAYERS, fit=True)

    def _on_change(self, change: DocumentChange) -> None:
        """Redraw the layers the change's records say changed (``layers_for``)."""
        if not change.redraws:
            return
        if change.settings:
            self._redraw(ALL_LAYERS, fit=True)
            return
        edit = None if self._object is None else change.objects.get(self._object)
        if edit is None:
            return
        motion = self._motion()
        layers = layers_for(edit.parts, None if motion is None else motion.timing)
        if layers:
            self._redraw(layers)

    def _on_x_range(self, *_: object) -> None:
        self.layers.lines.place_labels(self._x_range())

    # -- model access ----------------------------------------------------------------------------

    def _motion(self) -> PathMotion | None:
        return self._document.path_motion(self._object)

    def _x_range(self) -> tuple[float, float]:
        low, high = self.distance_plot.getViewBox().viewRange()[0]
        return float(low), float(high)

    # -- drawing ---------------------------------------------------------------------------------

    def _redraw(self, layers: frozenset[str], fit: bool = False) -> None:
        """Draw the given layers again from the model (all of them after a cleared view)."""
        motion = self._motion()
        if motion is None:
            self._clear()
            if fit:  # nothing to time: the frame axis still shows the scene's range
                self.fit()
            return
        if not self._drawn:
            layers = ALL_LAYERS
        self._drawn = True
        if TIMING in layers:
            self._draw_timing(motion)
        if SPEED in layers or TIMING in layers:
            self._draw_speed(motion)
        self._update_current()
        if fit:
            self.fit()
        elif SPEED in layers or TIMING in layers:
            self._fit_speed(hold=True)

    def _draw_timing(self, motion: PathMotion) -> None:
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
        self._span = (first, last)
        frames = curve_samples(timing, first, last)
        s: FloatArray = np.asarray(timing.evaluate(frames), dtype=np.float64).reshape(frames.shape)
        self._frames, self._s = frames, s
        self._unit_speed = np.asarray(timing.evaluate(frames, 1), dtype=np.float64).reshape(
            frames.shape
        )
        self.layers.show_distance(frames, s)
        if isinstance(timing, TrackTiming):
            keys = timing.track
            self.layers.show_keys(np.asarray(keys.frames), np.asarray(keys.values))
        else:
            self.layers.show_keys(None, None)
        parameters = timing_parameters(timing)
        if self.is_dragging() and not self.layers.lines.shows(parameters):
            self._lines_stale = True  # never pull a line from under the pointer mid-drag
        else:
            self.layers.lines.show(parameters, self._x_range())

    def _draw_speed(self, motion: PathMotion) -> None:
        frames = self._frames
        speed = self._unit_speed * motion.length  # PathMotion.speed: L · ds/dframe
        self._backwards = backwards_span(frames, self._unit_speed)
        self._top = fastest(frames, speed)
        top, at, _ = self._top
        self.layers.show_speed(frames, speed, (at, top))
        self._show_speed_text()

    def _show_speed_text(self) -> None:
        top, at, until = self._top
        motion = self._motion()
        if motion is not None and not motion.length > 0.0:
            dim = theme.TEXT_DIM
            self.speed_label.setText(
                f"<span style='color:{dim}'>the path has no length: nothing moves</span>"
            )
            return
        when = f"frame {at:.0f}" if until - at < 0.5 else f"frames {at:.0f}–{until:.0f}"
        text = f"max speed <b>{top:.3g}</b> /frame at <b>{when}</b>"
        if self._backwards is not None:
            a, b = self._backwards
            warn = f"runs backwards at frames {a:.0f}–{b:.0f}"
            text = f"<span style='color:{theme.X_COLOR}'>{warn}</span> · " + text
        if self._message:
            text = f"<span style='color:{theme.X_COLOR}'>{self._message}</span> · " + text
        self.speed_label.setText(text)

    def _fit_speed(self, hold: bool = False) -> None:
        """Fit the speed axis to the peak; with ``hold``, within a burst of changes (a drag) keep
        it while the curve fits (``model.speed_range``), fitting once the burst is over."""
        box = self.speed_plot.getViewBox()
        low, high = box.viewRange()[1]
        wanted = speed_range(self._top[0], (low, high), hold and self._settle.isActive())
        if wanted is not None and wanted != (low, high):
            self.speed_plot.setYRange(*wanted, padding=0.0)
        if hold:
            self._settle.start()
        else:
            self._settle.stop()

    def _fit_frames(self, first: float, last: float) -> None:
        pad = 0.03 * (last - first)
        if self.frame_axis is None or not self.frame_axis.held:
            self.distance_plot.setXRange(first - pad, last + pad, padding=0.0)
        else:  # through the held shared axis (``FrameAxis.hold``): moved once, on release
            self.frame_axis.set_range(first - pad, last + pad)

    def _clear(self) -> None:
        keep_name(self.title_label, self._object)
        self._drawn = False
        self._settle.stop()
        self.layers.clear(self._x_range())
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

    def _update_current(self, _frame: float | None = None) -> None:
        self.layers.show_current(self._document.current_frame, self._motion() is not None)

    # -- gestures --------------------------------------------------------------------------------

    def _scene_range(self) -> tuple[float, float]:
        first, last = self._document.scene.frame_range
        return float(first), float(last)

    def _say(self, message: str) -> None:
        if message != self._message:
            self._message = message
            if self._motion() is not None:
                self._show_speed_text()

    def _on_preset(self, index: int) -> None:
        key = self.preset_box.itemData(index)
        if key is not None:
            self.choose_preset(str(key))

    def _end_gesture(self) -> None:
        drag, self._drag = self._drag, None
        if drag is not None:
            drag.finish()
        self._after_drag()

    def _after_drag(self) -> None:
        """Once a drag is over: the lines it kept in place give way to the timing's own."""
        if self._lines_stale:
            self._lines_stale = False
            self._redraw(frozenset({TIMING}))

    def _start(self, text: str) -> Any:
        """A live edit of the shown object for a new drag (the previous one ended), or None."""
        self._end_gesture()
        if self._object is None or self._motion() is None:
            return None
        self._say("")
        return self._document.begin_edit(text, self._object)

    def _follow(self, step: PointerDrag) -> None:
        """Move the drag in progress with the pointer; commit it on the release."""
        drag = self._drag
        if drag is None:
            return
        drag.move(step.point, step.pixels, step.modifiers)
        if step.phase == FINISH or not drag.active:
            self._drag = None
            drag.finish()
            self._after_drag()

    def _on_line_drag(self, name: str, step: PointerDrag) -> None:
        if step.phase == START:
            edit = self._start(gestures.line_text(name))
            motion = self._motion()
            if edit is None or motion is None:
                return
            try:
                self._drag = gestures.parameter_drag(
                    edit, motion.timing, name, step.press[0], self._say, self._scene_range()
                )
            except ValueError as error:  # the line is not (or no longer) a parameter's
                edit.cancel()
                self._say(str(error))
        self._follow(step)

    def _on_key_drag(self, index: int, step: PointerDrag) -> None:
        if step.phase == START:
            motion = self._motion()
            if motion is None or not isinstance(motion.timing, TrackTiming):
                return
            edit = self._start(gestures.KEY_TEXT)
            if edit is not None:
                self._drag = gestures.key_drag(
                    edit, motion.timing, index, step.press, self._say, self._scene_range()
                )
        self._follow(step)

    def _on_scene_click(self, ev: Any) -> None:
        if ev.isAccepted() or ev.button() != Qt.MouseButton.RightButton:
            return
        self.plots.setFocus(Qt.FocusReason.MouseFocusReason)
        self.menu.popup(ev.screenPos().toPoint())
