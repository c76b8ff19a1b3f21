"""The path view: the selected object's motion path in a top, front or side projection.

It draws the path (dense samples, 1-px cosmetic pen, optionally coloured by speed), its control
points, Hermite tangent handles or the Bézier control polygon, a tick across the path at every
frame of the scene (their spacing is the speed) and, optionally, ticks at equal arc length for
comparison, the object's position at the current frame (the path's point plus its x/y/z offset
tracks, in the parent's space like the path) and the path's total length.

Edits go through the Document: dragging a point or a handle is one live edit (one undo step,
Esc cancels), Alt+click adds a point, Delete removes the selected one. After each
``objectChanged`` of the shown object the layers whose inputs changed are redrawn from core (the
path and control points when the path did, the ticks when the path or the timing did), so the
ticks follow a drag of a point, a tangent or the ease live. The view range stays put during a
drag (Home frames the path). The view keeps only its projection, the selected control point and
the gesture in progress.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject, QPoint, QPointF, Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QLabel,
    QWidget,
)

from app import theme
from app.changes import DocumentChange
from app.document import Document, LiveEdit
from app.views._path_geometry import (
    AXIS_NAMES,
    PROJECTIONS,
    curve_samples,
    nearest_sample,
    padded,
    path_key,
    project,
    speed_along_path,
    tick_segments,
    timing_key,
    unit_directions,
)
from app.views._plot_items import (
    DragPoints,
    SteadyLabel,
    cosmetic_pen,
    header_and_body,
    keep_name,
    skip_hover_while_dragging,
    style_plot,
)
from core.paths import (
    HANDLE,
    ControlPoints,
    control_points,
    hermite_handles,
    insertion_index,
    move_point,
    set_tangent,
)
from core.scene import POSITION_CHANNELS
from core.timing import PathMotion

__all__ = ["PathView"]

SPEED_BINS = 16
"""Colour steps of the speed-coloured path (drawn 2 px wide over the ticks: it is optional)."""
TICK_SIZE = 0.012
"""Half-length of a frame tick as a fraction of the path's extent (every 10th frame: twice)."""
_PROJECTION_LABELS = {"top": "Top  x/z", "front": "Front  x/y", "side": "Side  z/y"}
_TICK_COLOUR = "#b8bcc4"
_EQUAL_COLOUR = theme.CHANNEL_COLORS[0]
_SPEED_COLOURS = ("#4c9aff", "#2ec8b8", "#f5d90a", "#f76b15", "#e5484d")
_HINT = (
    "Drag a point or a tangent handle to move it (Esc cancels) · Alt+click adds a point · "
    "Delete removes the selected point · wheel zooms, drag on empty space pans"
)


class PathView(QWidget):
    """The selected object's motion path with live per-frame ticks (module doc)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._object: str | None = None
        self._projection = "top"
        self._selected: int | None = None
        self._geometry: ControlPoints | None = None
        self._samples_u = np.zeros(0)
        self._samples_xy = np.zeros((0, 2))
        self._edit: LiveEdit | None = None
        self._drag_origin: Any = None
        self._message = ""
        self._labelled: tuple[int, int] | None = None
        # What each layer was last drawn from (None: draw it): redraw only what changed.
        self._drawn: dict[str, Any] = dict.fromkeys(("shape", "controls", "curve", "ticks"))
        self._current_at: np.ndarray | None = None
        self._styles = (
            pg.mkBrush(theme.TEXT),
            pg.mkBrush(theme.PANEL_LIGHT),
            pg.mkBrush(theme.SELECTION),
            pg.mkPen(theme.BACKGROUND, width=1),
            pg.mkPen(theme.TEXT, width=1),
        )
        self._fixed_brush = pg.mkBrush(theme.TEXT_DIM)

        self.title_label = QLabel()
        self.projection_box = QComboBox()
        for key, label in _PROJECTION_LABELS.items():
            self.projection_box.addItem(label, key)
        self.projection_box.setCurrentIndex(list(_PROJECTION_LABELS).index(self._projection))
        self.projection_box.setToolTip("Projection: top looks down y, front along z, side along x")
        self.equal_ticks_box = QCheckBox("Equal spacing")
        self.equal_ticks_box.setToolTip(
            "Ticks at equal arc length (purple, one side) next to the frame ticks (the other side):"
            " where the motion would be at constant speed"
        )
        self.speed_colour_box = QCheckBox("Speed colours")
        self.speed_colour_box.setToolTip("Colour the path by the speed the object passes there")
        self.length_label = SteadyLabel()
        self.length_label.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.length_label.setToolTip("Total arc length of the path, in scene units")
        self.plot = pg.PlotWidget(background=theme.BACKGROUND)
        skip_hover_while_dragging(self.plot.scene())
        self.legend_label = QLabel(self.plot)  # drawn over the plot's top-right corner
        self.legend_label.setStyleSheet(
            f"background: {theme.PANEL}; border: 1px solid {theme.GRID}; padding: 1px 4px;"
        )
        self.legend_label.hide()
        for label in (self.title_label, self.length_label, self.legend_label):
            label.setTextFormat(Qt.TextFormat.RichText)

        self.plot.setToolTip(_HINT)
        item = self.plot.getPlotItem()
        style_plot(item)
        self.view_box = item.getViewBox()
        self.view_box.setAspectLocked(True)
        self.view_box.disableAutoRange()

        self._curve = pg.PlotCurveItem(pen=cosmetic_pen(theme.ACCENT), skipFiniteCheck=True)
        colours = pg.ColorMap(np.linspace(0.0, 1.0, len(_SPEED_COLOURS)), list(_SPEED_COLOURS))
        self._speed_colours = colours.map(np.linspace(0.0, 1.0, SPEED_BINS), mode="qcolor")
        self._speed_curves = [
            pg.PlotCurveItem(pen=cosmetic_pen(colour.name(), 2.0), skipFiniteCheck=True)
            for colour in self._speed_colours
        ]
        self._polygon = pg.PlotCurveItem(
            pen=cosmetic_pen(theme.TEXT_DIM, style=Qt.PenStyle.DashLine), skipFiniteCheck=True
        )
        self._handle_lines = pg.PlotCurveItem(pen=cosmetic_pen(theme.TEXT_DIM), connect="pairs")
        self.ticks_item = pg.PlotCurveItem(pen=cosmetic_pen(_TICK_COLOUR), connect="pairs")
        self.equal_ticks_item = pg.PlotCurveItem(pen=cosmetic_pen(_EQUAL_COLOUR), connect="pairs")
        self._current = _Marker(
            size=15, symbol="o", pen=pg.mkPen(theme.SELECTION, width=2.5), brush=None
        )
        self.handles_item = DragPoints(self._on_handle_drag, self._on_handle_click, pxMode=True)
        self.points_item = DragPoints(self._on_point_drag, self._on_point_click, pxMode=True)
        layers = [
            self._curve,
            self._polygon,
            self._handle_lines,
            self.ticks_item,
            self.equal_ticks_item,
            *self._speed_curves,
            self.handles_item,
            self.points_item,
            self._current,
        ]
        for z, layer in enumerate(layers):
            layer.setZValue(z)
            item.addItem(layer)

        options = [self.projection_box, self.equal_ticks_box, self.speed_colour_box]
        header_and_body(self, [self.title_label, *options], self.length_label, self.plot)

        self.projection_box.currentIndexChanged.connect(self._on_projection)
        self.equal_ticks_box.toggled.connect(self._on_option)
        self.speed_colour_box.toggled.connect(self._on_option)
        self.plot.scene().sigMouseClicked.connect(self._on_scene_click)
        self.plot.installEventFilter(self)
        self.plot.viewport().installEventFilter(self)

        document.sceneReplaced.connect(self._on_scene_replaced)
        document.selectionChanged.connect(self._on_selection)
        document.changed.connect(self._on_change)
        document.currentFrameChanged.connect(self._update_current)
        self._object = document.selected_object
        self._refresh(fit=True)

    # -- public helpers (tests, other views) ----------------------------------------------------

    @property
    def projection(self) -> str:
        """The projection shown: "top" (x/z), "front" (x/y) or "side" (z/y)."""
        return self._projection

    def set_projection(self, name: str) -> None:
        """Show another projection ("top", "front" or "side") and frame the path."""
        if name not in PROJECTIONS:
            raise ValueError(f"name: expected one of {', '.join(PROJECTIONS)}, got {name!r}")
        self.projection_box.setCurrentIndex(list(_PROJECTION_LABELS).index(name))

    @property
    def selected_point(self) -> int | None:
        """The index of the selected control point, or None."""
        return self._selected

    def view_coordinates(self, point: Any) -> tuple[float, float]:
        """A model point (2 or 3 numbers) in this projection's plot coordinates."""
        xy = project(np.asarray(point, dtype=np.float64).reshape(1, -1), self._axes())[0]
        return float(xy[0]), float(xy[1])

    def pixel_of(self, point: Any) -> QPoint:
        """A model point as a pixel of ``plot.viewport()`` (through the view's own transform)."""
        x, y = self.view_coordinates(point)
        scene = self.view_box.mapViewToScene(QPointF(x, y))
        return self.plot.mapFromScene(scene)

    def tick_positions(self) -> np.ndarray:
        """The centres of the frame ticks drawn (F, 2), in plot coordinates."""
        x, y = self.ticks_item.getData()
        if x is None or len(x) == 0:
            return np.zeros((0, 2))
        if self.equal_ticks_box.isChecked():  # one-sided ticks start on the path
            return np.column_stack([x[0::2], y[0::2]])
        return np.column_stack([(x[0::2] + x[1::2]) / 2.0, (y[0::2] + y[1::2]) / 2.0])

    def fit(self) -> None:
        """Frame the whole path (Home)."""
        if len(self._samples_xy):
            items = [self._curve, self.points_item, self.handles_item]
            self.view_box.autoRange(padding=0.08, items=[i for i in items if len(i.getData()[0])])

    # -- document signals ------------------------------------------------------------------------

    def _on_scene_replaced(self) -> None:
        self._end_gesture()
        self._object = self._document.selected_object
        self._selected = None
        self._refresh(fit=True)

    def _on_selection(self) -> None:
        name = self._document.selected_object
        if name != self._object:
            self._end_gesture()
            self._object = name
            self._selected = None
            self._message = ""
            self._refresh(fit=True)

    def _on_change(self, change: DocumentChange) -> None:
        """Follow an edit by its records (``app.changes``)."""
        if not change.redraws:
            return
        for name, channel, _ in change.key_edits():
            self._on_track_changed(name, channel)
        for name in change.reshaped():
            self._on_object_changed(name)
        if change.settings:
            self._refresh()

    def _on_object_changed(self, name: str) -> None:
        if name == self._object:
            self._refresh()

    def _on_option(self, _checked: bool) -> None:
        self._refresh()

    def _on_projection(self, index: int) -> None:
        self._projection = str(self.projection_box.itemData(index))
        self._refresh(fit=True)

    # -- model access ------------------------------------------------------------------------

    def _axes(self) -> tuple[int, int]:
        return PROJECTIONS[self._projection]

    def _motion(self) -> PathMotion | None:
        return self._document.path_motion(self._object)

    # -- drawing -------------------------------------------------------------------------------

    def _refresh(self, fit: bool = False) -> None:
        motion = self._motion()
        axes = self._axes()
        if axes != self._labelled:  # a new label makes the axis lay its ticks out again
            self._labelled = axes
            horizontal, vertical = (AXIS_NAMES[a] for a in axes)
            item = self.plot.getPlotItem()
            item.setLabel("bottom", horizontal, color=theme.AXIS_COLORS[horizontal])
            item.setLabel("left", vertical, color=theme.AXIS_COLORS[vertical])
            self.view_box.invertY(self._projection == "top")
        if motion is None:
            self._clear()
            return
        self.title_label.setText(f"<b>{self._object}</b>")
        keep_name(self.title_label, self._object)
        self.title_label.setToolTip("")
        self._show_options(True)
        shape = (path_key(motion.path), axes)
        if shape != self._drawn["shape"]:
            u, samples = curve_samples(motion.path)
            self._samples_u, self._samples_xy = u, samples[:, list(axes)]
            self._geometry = control_points(motion.path)
            self._drawn = dict.fromkeys(self._drawn)
            self._drawn["shape"] = shape
        geometry = self._geometry
        assert geometry is not None
        if self._selected is not None and self._selected >= geometry.points.shape[0]:
            self._selected = None
        if (shape, self._selected) != self._drawn["controls"]:
            self._draw_controls(geometry)
        timing = (timing_key(motion.timing), motion.table.tolerance)
        coloured = self.speed_colour_box.isChecked()
        curve = (shape, coloured, timing if coloured else None)
        if curve != self._drawn["curve"]:
            self._draw_curve(motion, self._samples_u, self._samples_xy)
            self._drawn["curve"] = curve
        frames = self._document.scene.default_frames()
        compare = self.equal_ticks_box.isChecked()
        ticks = (shape, timing, compare, frames.tobytes())
        if ticks != self._drawn["ticks"]:
            self._draw_ticks(motion, self._samples_xy, frames)
            self._drawn["ticks"] = ticks
        text = f"Length <b>{motion.length:.2f}</b>"
        if self._message:
            text = f"<span style='color:{theme.X_COLOR}'>{self._message}</span> · " + text
        self.length_label.setText(text)
        self._update_current()
        if fit:
            self.fit()

    def _clear(self) -> None:
        keep_name(self.title_label, self._object)
        self._geometry = None
        self._drawn = dict.fromkeys(self._drawn)
        self._current_at = None
        self._samples_u, self._samples_xy = np.zeros(0), np.zeros((0, 2))
        for curve in (self._curve, *self._speed_curves, self._polygon, self._handle_lines):
            curve.setData([], [])
        self.ticks_item.setData([], [])
        self.equal_ticks_item.setData([], [])
        for scatter in (self._current, self.handles_item, self.points_item):
            scatter.setData([], [])
        self._show_options(False)  # nothing to space or colour: room for the title
        dim = theme.TEXT_DIM
        if self._object is None:
            self.title_label.setText(f"<span style='color:{dim}'>No object selected</span>")
            self.title_label.setToolTip("")
        else:
            self.title_label.setText(
                f"<b>{self._object}</b> <span style='color:{dim}'>has no motion path</span>"
            )
            self.title_label.setToolTip(
                f"{self._object} has no motion path: its position comes from its x/y/z tracks"
            )
        self.length_label.setText("")
        self.legend_label.hide()

    def _show_options(self, shown: bool) -> None:
        """Show the tick and colour options (only a path has ticks to space or colour)."""
        for box in (self.equal_ticks_box, self.speed_colour_box):
            if box.isVisibleTo(self) != shown:
                box.setVisible(shown)

    def _draw_curve(self, motion: PathMotion, u: np.ndarray, xy: np.ndarray) -> None:
        coloured = self.speed_colour_box.isChecked()
        if not coloured:
            self._curve.setData(xy[:, 0], xy[:, 1])
            self._curve.setVisible(True)
            for curve in self._speed_curves:
                curve.setVisible(False)
            self.legend_label.hide()
            return
        speed = speed_along_path(motion, u)
        segment = 0.5 * (speed[:-1] + speed[1:])
        top = float(segment.max(initial=0.0))
        scaled = segment / top if top > 0.0 else np.zeros_like(segment)
        bins = np.clip((scaled * SPEED_BINS).astype(np.intp), 0, SPEED_BINS - 1)
        for index, curve in enumerate(self._speed_curves):
            connect = np.zeros(len(xy), dtype=bool)
            connect[:-1] = bins == index
            curve.setData(xy[:, 0], xy[:, 1], connect=connect)
            curve.setVisible(bool(connect.any()))
        # The plain curve stays (hidden) so fitting the view has one item with all samples.
        self._curve.setData(xy[:, 0], xy[:, 1])
        self._curve.setVisible(False)
        slow, fast = _SPEED_COLOURS[0], _SPEED_COLOURS[-1]
        self.legend_label.setText(
            f"<span style='color:{slow}'>slow 0</span> <span style='color:{theme.TEXT_DIM}'>→"
            f"</span> <span style='color:{fast}'>fast {top:.3g}</span>"
            f"<span style='color:{theme.TEXT_DIM}'> /frame</span>"
        )
        self.legend_label.adjustSize()
        self._place_legend()
        self.legend_label.show()

    def _draw_controls(self, geometry: ControlPoints) -> None:
        self._drawn["controls"] = (self._drawn["shape"], self._selected)
        axes = self._axes()
        points = project(geometry.points, axes)
        count = points.shape[0]
        handles = np.array([role == HANDLE for role in geometry.roles], dtype=bool)
        selected = np.zeros(count, dtype=bool)
        if self._selected is not None:
            selected[self._selected] = True
        # The same pen and brush objects every time: pyqtgraph's symbol atlas keys on their ids.
        point_brush, handle_brush, selected_brush, outline, handle_pen = self._styles
        if not geometry.editable:
            point_brush = self._fixed_brush
        brushes = [
            selected_brush if s else (handle_brush if h else point_brush)
            for s, h in zip(selected, handles, strict=True)
        ]
        self.points_item.setData(
            pos=points,
            symbol=["d" if h else "o" for h in handles],
            size=[9 if h else 10 for h in handles],
            brush=brushes,
            pen=[handle_pen if h else outline for h in handles],
        )
        if geometry.polygon:
            self._polygon.setData(points[:, 0], points[:, 1])
        else:
            self._polygon.setData([], [])
        if geometry.tangents is not None:
            into, out = hermite_handles(padded(geometry.points), padded(geometry.tangents))
            ends = np.concatenate([project(into, axes), project(out, axes)])
            self.handles_item.setData(
                pos=ends, symbol="d", size=8, brush=handle_brush, pen=handle_pen
            )
            lines = np.empty((4 * count, 2))
            lines[0::4], lines[1::4] = points, ends[:count]
            lines[2::4], lines[3::4] = points, ends[count:]
            self._handle_lines.setData(lines[:, 0], lines[:, 1], connect="pairs")
        else:
            self.handles_item.setData([], [])
            self._handle_lines.setData([], [])
        self.handles_item.setVisible(geometry.tangents is not None)  # an empty scatter paints too

    def _draw_ticks(self, motion: PathMotion, xy: np.ndarray, frames: np.ndarray) -> None:
        axes = self._axes()
        u = np.asarray(motion.u_at(frames), dtype=np.float64)
        centres = project(motion.path.evaluate(u), axes)
        directions = unit_directions(project(motion.path.evaluate(u, 1), axes))
        extent = float(max(np.ptp(xy[:, 0]), np.ptp(xy[:, 1]), 1e-9))
        half = np.where(np.round(frames) % 10 == 0, 2.0, 1.0) * TICK_SIZE * extent
        compare = self.equal_ticks_box.isChecked()
        # With equal-length ticks shown, frame ticks take one side and those the other.
        ticks = tick_segments(centres, directions, half, one_sided=compare)
        self.ticks_item.setData(ticks[:, 0], ticks[:, 1], connect="pairs")
        if compare:
            start, end = motion.frame_range
            count = max(int(np.floor(end - start)) + 1, 2)
            even = motion.table.u_at_equal_lengths(count)
            at = project(motion.path.evaluate(even), axes)
            normals = unit_directions(project(motion.path.evaluate(even, 1), axes))
            size = np.full(count, -TICK_SIZE * extent)
            size[::10] *= 2.0
            marks = tick_segments(at, normals, size, one_sided=True)
            self.equal_ticks_item.setData(marks[:, 0], marks[:, 1], connect="pairs")
        else:
            self.equal_ticks_item.setData([], [])

    def _on_track_changed(self, name: str, channel: str) -> None:
        """An offset track (x, y, z) of the shown object moves its marker, nothing else."""
        if name == self._object and channel in POSITION_CHANNELS:
            self._update_current()

    def _update_current(self, _frame: float | None = None) -> None:
        motion = self._motion()
        if motion is None:
            self._current_at = None
            self._current.setData([], [])
            return
        # Where the object is: the path's point plus any x/y/z offset tracks (a bob along it).
        obj = self._document.scene_object(self._object)
        here = project(obj.local_position(self._document.current_frame)[None], self._axes())
        if self._current_at is None or not np.array_equal(here, self._current_at):
            self._current_at = here
            self._current.setData(pos=here)

    # -- gestures ------------------------------------------------------------------------------

    def _select(self, index: int | None) -> None:
        if index != self._selected:
            self._selected = index
            if self._geometry is not None:
                self._draw_controls(self._geometry)

    def _end_gesture(self) -> None:
        if self._edit is not None:
            self._edit.commit()
            self._edit = None

    def _say(self, message: str) -> None:
        self._message = message
        self._refresh()

    def _moved(self, origin: Any, press: QPointF, pos: QPointF) -> np.ndarray:
        """origin (model point) moved by the pointer offset within the projection's plane."""
        moved = np.array(padded(np.asarray(origin, dtype=np.float64).reshape(1, -1))[0])
        horizontal, vertical = self._axes()
        moved[horizontal] += pos.x() - press.x()
        moved[vertical] += pos.y() - press.y()
        return moved[: np.asarray(origin).shape[0]]

    def _begin(self, text: str) -> bool:
        geometry = self._geometry
        if self._object is None or geometry is None:
            return False
        if not geometry.editable:
            self._say(f"a {geometry.kind} path has no editable points")
            return False
        self._end_gesture()
        self._message = ""
        self._edit = self._document.begin_edit(text, self._object)
        return True

    def _drag(self, phase: str, fn: Any) -> None:
        edit = self._edit
        if edit is None or not edit.active:
            self._edit = None
            return
        try:
            edit.apply(fn)
        except ValueError as error:
            self._message = str(error)
        if phase == "finish":
            edit.commit()
            self._edit = None

    def _on_point_drag(
        self, phase: str, index: int, press: QPointF, pos: QPointF, _mods: Qt.KeyboardModifier
    ) -> None:
        if phase == "start":
            self._drag_origin = None
            self._select(index)
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            if self._geometry is None or not self._begin("Move path point"):
                return
            self._drag_origin = np.array(self._geometry.points[index])
        if self._drag_origin is None:
            return
        point = self._moved(self._drag_origin, press, pos)
        self._drag(
            phase, lambda target: target.set_path(*move_point(target.position.path, index, point))
        )

    def _on_point_click(self, index: int, _mods: Qt.KeyboardModifier) -> None:
        self._select(index)
        self.plot.setFocus(Qt.FocusReason.MouseFocusReason)

    def _on_handle_drag(
        self, phase: str, index: int, press: QPointF, pos: QPointF, _mods: Qt.KeyboardModifier
    ) -> None:
        geometry = self._geometry
        if geometry is None or geometry.tangents is None:
            return
        count = geometry.points.shape[0]
        point, side = index % count, (-1.0 if index < count else 1.0)
        if phase == "start":
            self._drag_origin = None
            self._select(point)
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            if not self._begin("Move tangent"):
                return
            base = padded(geometry.points[point : point + 1])[0]
            tangent = padded(geometry.tangents[point : point + 1])[0]
            self._drag_origin = (base, base + side * tangent / 3.0, geometry.points.shape[1])
        if self._drag_origin is None:
            return
        base, handle, dim = self._drag_origin
        moved = self._moved(handle, press, pos)
        tangent = (side * 3.0 * (moved - base))[:dim]
        self._drag(
            phase,
            lambda target: target.set_path(*set_tangent(target.position.path, point, tangent)),
        )

    def _on_handle_click(self, index: int, _mods: Qt.KeyboardModifier) -> None:
        if self._geometry is not None:
            self._select(index % self._geometry.points.shape[0])

    def _on_scene_click(self, ev: Any) -> None:
        if ev.button() != Qt.MouseButton.LeftButton or ev.isAccepted():
            return
        if ev.modifiers() & Qt.KeyboardModifier.AltModifier:
            where = self.view_box.mapSceneToView(ev.scenePos())
            self._add_point(np.array([where.x(), where.y()]))
        elif self.view_box.sceneBoundingRect().contains(ev.scenePos()):
            self._select(None)

    def _add_point(self, at: np.ndarray) -> None:
        geometry = self._geometry
        motion = self._motion()
        if geometry is None or motion is None or self._object is None:
            return
        if not geometry.editable:
            self._say(f"a {geometry.kind} path has no editable points")
            return
        xy = self._samples_xy
        nearest, _ = nearest_sample(xy, at)
        at_end = 0
        if nearest == 0 and np.dot(at - xy[0], xy[0] - xy[1]) > 0.0:
            at_end = -1
        elif nearest == len(xy) - 1 and np.dot(at - xy[-1], xy[-1] - xy[-2]) > 0.0:
            at_end = 1
        u = float(self._samples_u[nearest])
        axes = self._axes()
        if geometry.kind == "bezier" and at_end == 0:
            index = _nearest_edge(project(geometry.points, axes), at) + 1
        else:
            index = insertion_index(motion.path, u, at_end)
        point = padded(motion.path.evaluate(u).reshape(1, -1))[0]
        if at_end:
            point = padded(geometry.points[[0 if at_end < 0 else -1]])[0]
        point[axes[0]], point[axes[1]] = at
        point = point[: geometry.points.shape[1]]
        try:
            self._document.add_path_point(self._object, index, point)
        except ValueError as error:
            self._say(str(error))
            return
        self._message = ""
        self._select(index)
        self._refresh()

    def _delete_selected(self) -> bool:
        if self._selected is None or self._object is None:
            return False
        index = self._selected
        self._selected = None
        try:
            self._document.delete_path_point(self._object, index)
        except ValueError as error:
            self._say(str(error))
            return True
        self._message = ""
        self._refresh()
        return True

    def _place_legend(self) -> None:
        label = self.legend_label
        label.move(max(self.plot.width() - label.width() - 8, 0), 6)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Delete removes the selected point, Esc cancels a drag, Home frames the path."""
        kind = event.type()
        if kind == QEvent.Type.Resize and watched is self.plot:
            self._place_legend()
        if kind not in (QEvent.Type.KeyPress, QEvent.Type.ShortcutOverride):
            return super().eventFilter(watched, event)
        key = event.key()
        wanted = (
            (key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace) and self._selected is not None)
            or (key == Qt.Key.Key_Escape and self._edit is not None)
            or key == Qt.Key.Key_Home
        )
        if not wanted:
            return super().eventFilter(watched, event)
        if kind == QEvent.Type.ShortcutOverride:
            event.accept()  # the view handles this key itself: no window shortcut fires
            return True
        if key == Qt.Key.Key_Escape:
            edit, self._edit = self._edit, None
            self._drag_origin = None
            if edit is not None:
                edit.cancel()
        elif key == Qt.Key.Key_Home:
            self.fit()
        else:
            self._delete_selected()
        return True


class _Marker(pg.ScatterPlotItem):
    """A marker drawn over the control points that lets clicks through to them."""

    def mouseClickEvent(self, ev: Any) -> None:
        """Never take a click: the point underneath gets it."""
        ev.ignore()


def _nearest_edge(polygon: np.ndarray, at: np.ndarray) -> int:
    """Index of the control-polygon edge (j, j + 1) nearest a point (for Bézier insertion)."""
    a, b = polygon[:-1], polygon[1:]
    ab = b - a
    length2 = np.einsum("ij,ij->i", ab, ab)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(length2 > 0.0, np.einsum("ij,ij->i", at - a, ab) / length2, 0.0)
    closest = a + np.clip(t, 0.0, 1.0)[:, np.newaxis] * ab
    return int(np.argmin(np.hypot(*(closest - at).T)))
