"""The path view: the selected object's motion path in a top, front or side projection.

It draws the path (dense samples, 1-px cosmetic pen, optionally coloured by speed), its control
points, Hermite tangent handles or the Bézier control polygon, a tick across the path at every
frame of the scene (their spacing is the speed) and, optionally, ticks at equal arc length for
comparison, the object's position at the current frame (the path's point plus its x/y/z offset
tracks, in the parent's space like the path) and the path's total length.

This module wires the pieces: ``geometry`` computes what is drawn, ``items`` draws it,
``gestures`` holds the rules of the drags, the insertion and the deletion, ``actions`` the keys and
the menu. Edits go through the Document: dragging a point or a handle is one live edit (one undo
step, Esc cancels), Alt+click adds a point, Delete removes the selected one. The view repaints
from each change's records (``layers_for``): the path and control points when the path changed,
the ticks and speed colours when the path or the timing did, the marker for those and for key
edits of the x/y/z offset tracks, the ticks for new scene settings; everything for a new scene or
another object. So the ticks follow a drag of a point, a tangent or the ease live. Dragging a
frame's tick along the path retimes the motion so the object is there at that frame (one live
edit; ``gestures.tick_drag``), the other ticks following. The view range
stays put during a drag (Home frames the path).

A second row gives the path's kind (choosing another converts the path keeping its points, one
undo step), Draw, and the selected point's x, y, z as numbers (Enter applies, one undo step).
Draw (the button, the menu, or ``start_drawing``) makes every click put a point in the
projection's plane at the depth of the object's plane (``gestures.drawn_point``; Ctrl puts it
on the whole-unit grid); Enter, a
double-click or Draw again ends it, giving the object a path of the chosen kind in one undo
step (``Document.draw_path``); Esc drops it. The view keeps only its projection, the selected
control point (remapped by each path edit's record), the gesture in progress and the points of
a drawing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, QSignalBlocker, Qt
from PySide6.QtWidgets import (
    QAbstractSpinBox,
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.changes import DocumentChange
from app.document import Document
from app.views.drag import Drag, Modifiers
from app.views.elided import ElidedLabel
from app.views.follow_selection import ShowsSelectedObject
from app.views.path_view import gestures
from app.views.path_view.actions import PathMenu, path_actions
from app.views.path_view.geometry import (
    AXIS_NAMES,
    PROJECTION_LABELS,
    PROJECTIONS,
    control_layout,
    curve_samples,
    equal_ticks,
    frame_ticks,
    project,
    speed_along_path,
    speed_bins,
    tick_centres,
)
from app.views.path_view.items import PathLayers, SpeedLegend
from app.views.plot_items import (
    FINISH,
    START,
    LegibleAxis,
    PointerDrag,
    SteadyLabel,
    header_and_body,
    keep_name,
    row_widget,
    skip_hover_while_dragging,
    style_plot,
    without_index,
)
from core.edits import PathEdit
from core.paths import ControlPoints, control_points, kind_of
from core.scene import POSITION_CHANNELS
from core.timing import PathMotion

__all__ = ["ALL_LAYERS", "PathView", "layers_for"]

SHAPE, CONTROLS, CURVE, SPEED, TICKS, MARKER, TITLE = (
    "shape",
    "controls",
    "curve",
    "speed",
    "ticks",
    "marker",
    "title",
)
"""The view's layers: the path's samples, control points and length; the control points drawn;
the curve; its speed colours; the frame (and equal-length) ticks; the position marker; the title
and options."""
ALL_LAYERS = frozenset({SHAPE, CONTROLS, CURVE, SPEED, TICKS, MARKER, TITLE})
_HINT = (
    "Drag a point or a tangent handle to move it (Shift locks the axis, Esc cancels) · "
    "drag a frame tick along the path to retime that frame · "
    "Alt+click adds a point · Delete removes the selected point · Draw: click points, Enter or "
    "double-click ends, Esc cancels · wheel zooms, drag on empty space pans · right-click for "
    "the menu"
)
_DRAW_HINT = "Click points (Ctrl: on the grid) · Enter ends · Esc cancels"
_DRAW_KIND = "catmull-rom"
"""The kind a new path is drawn as until another is chosen: smooth through every click."""
_POINT_LIMIT = 1e6


def layers_for(parts: Iterable[str], channels: Iterable[str] = ()) -> frozenset[str]:
    """The layers an edit of the shown object redraws, from the parts it changed
    (``core.edits.OBJECT_PARTS``) and the channels whose tracks it touched."""
    changed = frozenset(parts)
    layers: set[str] = set()
    if "path" in changed:
        layers |= {SHAPE, CONTROLS, CURVE, SPEED, TICKS, MARKER}
    if "timing" in changed:
        layers |= {SPEED, TICKS, MARKER}
    if changed & {"keys", "channels"} and set(channels) & set(POSITION_CHANNELS):
        layers.add(MARKER)  # an x/y/z offset track moves the object off its path point
    return frozenset(layers)


def _point_spin(axis: str) -> QDoubleSpinBox:
    spin = QDoubleSpinBox()
    spin.setRange(-_POINT_LIMIT, _POINT_LIMIT)
    spin.setDecimals(3)
    spin.setKeyboardTracking(False)
    spin.setButtonSymbols(QAbstractSpinBox.ButtonSymbols.NoButtons)
    spin.setPrefix(f"{axis} ")
    spin.setMinimumWidth(44)
    spin.setMaximumWidth(104)
    spin.setToolTip(f"The selected path point's {axis} (Enter applies; one undo step)")
    spin.setEnabled(False)
    return spin


_TINY_EXTENT = 1e-9
"""A path whose samples span no more than this (scene units) is framed as one unit around it."""


class PathView(ShowsSelectedObject, QWidget):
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
        self._drag: Drag | None = None
        self._message = ""
        self._labelled: tuple[int, int] | None = None
        self._current_at: np.ndarray | None = None
        self._tick_frames = np.zeros(0)
        self._retimed: float | None = None  # the frame a tick drag retimes
        self._tick_centres = np.zeros((0, 2))
        self._drawing: list[np.ndarray] | None = None  # the points of a path being drawn
        self._draw_kind = _DRAW_KIND

        self.title_label = ElidedLabel()
        self.projection_box = QComboBox()
        for key, label in PROJECTION_LABELS.items():
            self.projection_box.addItem(label, key)
        self.projection_box.setCurrentIndex(list(PROJECTION_LABELS).index(self._projection))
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
        for rich in (self.title_label, self.length_label):
            rich.setTextFormat(Qt.TextFormat.RichText)
        self.plot = pg.PlotWidget(
            background=theme.BACKGROUND, axisItems={"left": LegibleAxis("left")}
        )
        skip_hover_while_dragging(self.plot.scene())
        without_index(self.plot.scene())
        self.legend_label = SpeedLegend(self.plot)

        self.plot.setToolTip(_HINT)
        item = self.plot.getPlotItem()
        style_plot(item)
        self.view_box = item.getViewBox()
        self.view_box.setAspectLocked(True)
        self.view_box.disableAutoRange()
        self.layers = PathLayers(
            item,
            self._on_point_drag,
            self._on_point_click,
            self._on_handle_drag,
            self._select,
            self._on_tick_drag,
        )
        self.ticks_item = self.layers.ticks
        self.equal_ticks_item = self.layers.equal_ticks
        self.points_item = self.layers.points
        self.handles_item = self.layers.handles

        self.kind_box = QComboBox()
        for key, label in gestures.PATH_KIND_LABELS.items():
            self.kind_box.addItem(label, key)
        self.kind_box.setCurrentIndex(list(gestures.PATH_KIND_LABELS).index(_DRAW_KIND))
        self.kind_box.setToolTip(
            "The path's kind: choosing another converts the path, keeping its points (one undo "
            "step); while drawing, the kind the new path is made as"
        )
        self.draw_button = QToolButton()
        self.draw_button.setText("Draw")
        self.draw_button.setCheckable(True)
        self.draw_button.setToolTip(
            "Draw a new path: click points in this projection (at the depth of the object's "
            "plane); Enter, a double-click or Draw again ends, Esc cancels"
        )
        self.point_spins: tuple[QDoubleSpinBox, ...] = tuple(
            _point_spin(axis) for axis in AXIS_NAMES
        )

        options = [self.projection_box, self.equal_ticks_box, self.speed_colour_box]
        header_and_body(self, [self.title_label], self.length_label, self.plot, options)
        self._add_path_row()
        self.key_actions = path_actions(self, self, [self.plot, self.plot.viewport()])
        self.menu = PathMenu(self, self.key_actions, self)

        self.projection_box.currentIndexChanged.connect(self._on_projection)
        self.equal_ticks_box.toggled.connect(self._on_equal_ticks)
        self.speed_colour_box.toggled.connect(self._on_speed_colours)
        self.plot.scene().sigMouseClicked.connect(self._on_scene_click)
        self.kind_box.activated.connect(self._on_kind)
        self.draw_button.toggled.connect(self._on_draw_toggled)
        for axis, spin in enumerate(self.point_spins):
            spin.valueChanged.connect(lambda value, axis=axis: self._on_point_value(axis, value))

        self.follow_selection()
        document.changed.connect(self._on_change)
        document.currentFrameChanged.connect(self._update_current)
        self._object = document.selected_object
        self._redraw(ALL_LAYERS, fit=True)

    # -- public helpers (tests, other views, the actions) ----------------------------------------

    @property
    def projection(self) -> str:
        """The projection shown: "top" (x/z), "front" (x/y) or "side" (z/y)."""
        return self._projection

    def set_projection(self, name: str) -> None:
        """Show another projection ("top", "front" or "side") and frame the path."""
        if name not in PROJECTIONS:
            raise ValueError(f"name: expected one of {', '.join(PROJECTIONS)}, got {name!r}")
        self.projection_box.setCurrentIndex(list(PROJECTION_LABELS).index(name))

    @property
    def selected_point(self) -> int | None:
        """The index of the selected control point, or None."""
        return self._selected

    def has_selected_point(self) -> bool:
        """Whether a control point is selected (Delete applies)."""
        return self._selected is not None

    def is_dragging(self) -> bool:
        """Whether a drag of a point or a handle is on (Esc applies)."""
        return self._drag is not None and self._drag.active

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
        items = self.layers.fit_items()
        if len(self._samples_xy) and np.ptp(self._samples_xy, axis=0).max() <= _TINY_EXTENT:
            (x, y) = self._samples_xy[0]  # a path with no length: one unit around its spot
            self.view_box.setRange(xRange=(x - 1.0, x + 1.0), yRange=(y - 1.0, y + 1.0))
        elif len(self._samples_xy) and items:
            self.view_box.autoRange(padding=0.08, items=items)

    def delete_selected_point(self) -> None:
        """Remove the selected control point (``gestures.deleted_point``): one undo step."""
        geometry = self._geometry
        if self._selected is None or self._object is None or geometry is None:
            return
        try:
            index = gestures.deleted_point(geometry, self._selected)
            self._document.delete_path_point(self._object, index)
        except ValueError as error:
            self._say(str(error))
            return
        self._say("")

    def cancel_drag(self) -> bool:
        """Abandon the drag in progress, its before-state back, or the drawing (Esc); False if
        neither was on."""
        if self._drawing is not None:
            self._stop_drawing("")
            return True
        drag, self._drag = self._drag, None
        cancelled = drag is not None and drag.cancel()
        self._end_retime()
        return cancelled

    def can_cancel(self) -> bool:
        """Whether Esc has something to cancel: a drag or a drawing."""
        return self.is_dragging() or self.is_drawing()

    # -- drawing a path, its kind, removing it ---------------------------------------------------

    @property
    def draw_kind(self) -> str:
        """The kind the path being drawn (or the next one) is made as."""
        return self._draw_kind

    @property
    def path_kind(self) -> str | None:
        """The kind the selector shows: the path's, or the kind to draw."""
        data = self.kind_box.currentData()
        return None if data is None else str(data)

    def is_drawing(self) -> bool:
        """Whether clicks are placing the points of a new path."""
        return self._drawing is not None

    def can_draw(self) -> bool:
        """Whether a path can be drawn: an object is shown and no drawing is on."""
        return self._object is not None and self._drawing is None

    def has_path(self) -> bool:
        """Whether the shown object has a path (Remove path applies)."""
        return self._motion() is not None

    def drawn_points(self) -> np.ndarray:
        """The points of the drawing in progress (k, 3), in the path's space."""
        if not self._drawing:
            return np.zeros((0, 3))
        return np.array(self._drawing)

    def start_drawing(self) -> None:
        """Begin drawing a new path for the shown object (module doc)."""
        if not self.can_draw():
            return
        self._end_gesture()
        shown = self.kind_box.currentData()
        if shown is not None:  # the kind the selector shows is the one drawn
            self._draw_kind = str(shown)
        self._drawing = []
        self.layers.set_grabbable(False)
        with QSignalBlocker(self.draw_button):
            self.draw_button.setChecked(True)
        if self._motion() is None:  # nothing to frame yet: ±10 units around the object
            centre = self.view_coordinates(self._depth_point())
            self.view_box.setRange(
                xRange=(centre[0] - 10.0, centre[0] + 10.0),
                yRange=(centre[1] - 10.0, centre[1] + 10.0),
                padding=0.0,
            )
        self._say(_DRAW_HINT)
        self._show_sketch()
        self.plot.setFocus(Qt.FocusReason.OtherFocusReason)  # Enter and Esc reach the view

    def add_drawn_point(self, at: tuple[float, float], snap: bool = False) -> None:
        """Put the next point of the drawing at plot coordinates ``at`` (a click does this;
        ``snap``, a Ctrl+click: on the whole-unit grid)."""
        if self._drawing is None:
            return
        if snap:
            at = (float(np.round(at[0])) + 0.0, float(np.round(at[1])) + 0.0)  # no -0
        depth = float(self._depth_point()[gestures.depth_axis(self._axes())])
        self._drawing.append(gestures.drawn_point(at, self._axes(), depth))
        self._show_sketch()

    def finish_drawing(self) -> bool:
        """End the drawing: the object gets a path of the chosen kind through the points, one
        undo step (fewer than 2 points, or a refusal: said, and nothing changes)."""
        points, name = self._drawing, self._object
        if points is None or name is None:
            return False
        if len(points) < 2:
            self._stop_drawing("A path needs at least 2 points: drawing cancelled")
            return False
        try:
            self._document.draw_path(name, self._draw_kind, np.array(points))
        except ValueError as error:
            self._stop_drawing(str(error))
            return False
        self._stop_drawing("")
        self.fit()
        return True

    def remove_path(self) -> None:
        """Take the shown object's path away, the object staying where it is now (one undo
        step; ``Document.remove_path``)."""
        if self._object is None or self._motion() is None:
            return
        try:
            self._document.remove_path(self._object)
        except ValueError as error:
            self._say(str(error))

    def set_path_kind(self, kind: str) -> None:
        """Choose a kind as the selector does: convert the path (keeping its points), or set the
        kind to draw while drawing or while the object has no path."""
        if kind not in gestures.PATH_KIND_LABELS:
            raise ValueError(
                f"kind: expected one of {', '.join(gestures.PATH_KIND_LABELS)}, got {kind!r}"
            )
        self._draw_kind = kind
        if self._drawing is None and self._object is not None and self._motion() is not None:
            try:
                self._document.set_path_kind(self._object, kind)
            except ValueError as error:
                self._say(str(error))
        self._show_kind()

    def _depth_point(self) -> np.ndarray:
        """A point of the plane a drawing is in: the object's path point now (the path's space;
        its x/y/z tracks stay offsets from the path), else the origin of that space."""
        motion = self._motion()
        if motion is None:
            return np.zeros(3)
        here = np.asarray(motion.position(self._document.current_frame), dtype=np.float64)
        point = np.zeros(3)
        point[: here.size] = here.reshape(-1)
        return point

    def _show_sketch(self) -> None:
        points = self.drawn_points()
        self.layers.show_sketch(project(points, self._axes()) if len(points) else None)

    def _stop_drawing(self, message: str) -> None:
        self._drawing = None
        self.layers.set_grabbable(True)
        self.layers.show_sketch(None)
        with QSignalBlocker(self.draw_button):
            self.draw_button.setChecked(False)
        self._say(message)
        self._show_kind()

    def _on_draw_toggled(self, checked: bool) -> None:
        if checked:
            self.start_drawing()
            if self._drawing is None:  # nothing to draw for
                with QSignalBlocker(self.draw_button):
                    self.draw_button.setChecked(False)
        else:
            self.finish_drawing()

    def _on_kind(self, index: int) -> None:
        self.set_path_kind(str(self.kind_box.itemData(index)))

    def _show_kind(self) -> None:
        """The selector shows the path's kind (the kind to draw while drawing or pathless)."""
        motion = self._motion()
        kind = self._draw_kind
        if self._drawing is None and motion is not None:
            kind = kind_of(motion.path)
        index = self.kind_box.findData(kind)
        with QSignalBlocker(self.kind_box):
            if index >= 0:
                self.kind_box.setCurrentIndex(index)
            else:  # a raw cubic or a script's curve: a kind it cannot be converted from
                self.kind_box.setCurrentIndex(-1)
        self.kind_box.setEnabled(motion is not None or self._object is not None)

    # -- the selected point's numbers ------------------------------------------------------------

    def _show_point(self) -> None:
        """The selected point's x, y, z in the number fields (disabled with none)."""
        geometry = self._geometry
        selected = self._selected
        shown = (
            geometry is not None
            and geometry.editable
            and selected is not None
            and 0 <= selected < geometry.points.shape[0]
        )
        values = np.zeros(3)
        if shown:
            assert geometry is not None and selected is not None
            point = np.asarray(geometry.points[selected], dtype=np.float64)
            values[: point.size] = point
        for axis, spin in enumerate(self.point_spins):
            usable = shown and (geometry is None or axis < geometry.points.shape[1])
            spin.setEnabled(bool(usable))
            if spin.value() != round(float(values[axis]), spin.decimals()):
                with QSignalBlocker(spin):
                    spin.setValue(float(values[axis]))

    def _on_point_value(self, axis: int, value: float) -> None:
        geometry, selected, name = self._geometry, self._selected, self._object
        if geometry is None or selected is None or name is None:
            return
        point = np.array(geometry.points[selected], dtype=np.float64)
        if axis >= point.size or point[axis] == value:
            return
        point[axis] = value
        try:
            self._document.move_path_point(name, selected, point)
        except ValueError as error:
            self._say(str(error))
            self._show_point()
            return
        self._say("")

    def _add_path_row(self) -> None:
        """The row under the options: the kind, Draw, the selected point's x, y, z."""
        row = row_widget(self, [self.kind_box, self.draw_button, None, *self.point_spins])
        layout = self.layout()
        assert isinstance(layout, QVBoxLayout)
        layout.insertWidget(layout.count() - 1, row)  # just above the plot

    # -- document signals ------------------------------------------------------------------------

    def _show_object(self, name: str | None) -> None:
        """Show another object (or the same one in a new scene): the gesture, a drawing and the
        message end."""
        self._end_gesture()
        if self._drawing is not None:
            self._stop_drawing("")
        self._object = name
        self._selected = None
        self._message = ""
        self._redraw(ALL_LAYERS, fit=True)

    def _on_change(self, change: DocumentChange) -> None:
        """Redraw the layers the change's records say changed (``layers_for``)."""
        if not change.redraws:
            return
        layers: frozenset[str] = frozenset()
        edit = None if self._object is None else change.objects.get(self._object)
        if edit is not None:
            if "path" in edit.parts:
                self._remap_selection(edit.path)
            layers = layers_for(edit.parts, edit.tracks)
        if change.settings:
            layers |= {TICKS}
        if layers:
            self._redraw(layers)

    def _remap_selection(self, record: PathEdit | None) -> None:
        """The selected point follows a path edit (None: the path was replaced whole)."""
        if self._selected is None or record is None:
            return
        kept = record.remap([self._selected])
        self._selected = min(kept) if kept else None

    def _on_equal_ticks(self, _checked: bool) -> None:
        self._redraw(frozenset({TICKS}))

    def _on_speed_colours(self, _checked: bool) -> None:
        self._redraw(frozenset({CURVE}))

    def _on_projection(self, index: int) -> None:
        self._projection = str(self.projection_box.itemData(index))
        self._redraw(ALL_LAYERS, fit=True)

    # -- model access ----------------------------------------------------------------------------

    def _axes(self) -> tuple[int, int]:
        return PROJECTIONS[self._projection]

    def _motion(self) -> PathMotion | None:
        return self._document.path_motion(self._object)

    # -- drawing ---------------------------------------------------------------------------------

    def _redraw(self, layers: frozenset[str], fit: bool = False) -> None:
        """Draw the given layers again from the model (all of them after a cleared view)."""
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
        if self._geometry is None:  # nothing drawn yet, or the object just got its path
            layers = ALL_LAYERS
        if TITLE in layers:
            self.title_label.setText(f"<b>{self._object}</b>")
            keep_name(self.title_label, self._object)
            self.title_label.setToolTip("")
            self._show_options(True)
        if SHAPE in layers:
            u, samples = curve_samples(motion.path)
            self._samples_u, self._samples_xy = u, samples[:, list(axes)]
            self._geometry = control_points(motion.path)
            if self._selected is not None and self._selected >= self._geometry.points.shape[0]:
                self._selected = None
        geometry = self._geometry
        assert geometry is not None
        if CONTROLS in layers:
            self._draw_controls(geometry)
            self._show_point()
        if SHAPE in layers or TITLE in layers:
            self._show_kind()
        coloured = self.speed_colour_box.isChecked()
        if CURVE in layers or (SPEED in layers and coloured):
            self._draw_curve(motion, self._samples_u, self._samples_xy)
        if TICKS in layers:
            self._draw_ticks(motion, self._samples_xy, self._document.scene.default_frames())
        if SHAPE in layers:
            self._show_length()
        if MARKER in layers:
            self._update_current()
        if fit:
            self.fit()

    def _clear(self) -> None:
        keep_name(self.title_label, self._object)
        self._geometry = None
        self._current_at = None
        self._samples_u, self._samples_xy = np.zeros(0), np.zeros((0, 2))
        self.layers.clear()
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
                f"{self._object} has no motion path: its position comes from its x/y/z tracks "
                "(Draw gives it one)"
            )
        self._show_length()
        self.legend_label.hide()
        self._show_point()
        self._show_kind()

    def _show_options(self, shown: bool) -> None:
        """Show the tick and colour options (only a path has ticks to space or colour)."""
        for box in (self.equal_ticks_box, self.speed_colour_box):
            if box.isVisibleTo(self) != shown:
                box.setVisible(shown)

    def _show_length(self) -> None:
        motion = self._motion()
        parts: list[str] = []
        if motion is not None:
            parts.append(f"Length <b>{motion.length:.2f}</b>")
            if not motion.length > 0.0:
                parts[0] = f"<span style='color:{theme.TEXT_DIM}'>the path has no length</span>"
        if self._message:
            parts.insert(0, f"<span style='color:{theme.X_COLOR}'>{self._message}</span>")
        self.length_label.setText(" · ".join(parts))

    def _draw_curve(self, motion: PathMotion, u: np.ndarray, xy: np.ndarray) -> None:
        if not self.speed_colour_box.isChecked():
            self.layers.show_curve(xy)
            self.legend_label.hide()
            return
        bins, top = speed_bins(speed_along_path(motion, u))
        self.layers.show_speed(xy, bins)
        self.legend_label.show_top(top)

    def _draw_controls(self, geometry: ControlPoints) -> None:
        layout = control_layout(geometry, self._axes())
        self.layers.show_controls(layout, self._selected, geometry.editable)

    def _draw_ticks(self, motion: PathMotion, xy: np.ndarray, frames: np.ndarray) -> None:
        axes = self._axes()
        compare = self.equal_ticks_box.isChecked()
        # With equal-length ticks shown, frame ticks take one side and those the other.
        ticks = frame_ticks(motion, frames, axes, xy, one_sided=compare)
        self.layers.show_ticks(ticks, equal_ticks(motion, axes, xy) if compare else None)
        if not self.is_dragging():  # a tick drag keeps its grips; the others follow it
            self._retimed = None
            self._tick_frames = np.asarray(frames, dtype=np.float64)
            self._tick_centres = tick_centres(motion, self._tick_frames, axes)
            self.layers.show_tick_grips(self._tick_centres)
        retimed = self._retimed
        at = None if retimed is None else tick_centres(motion, np.array([retimed]), axes)
        self.layers.show_retimed(at)

    def _update_current(self, _frame: float | None = None) -> None:
        motion = self._motion()
        if motion is None or self._object is None:
            self._current_at = None
            self.layers.show_marker(None)
            return
        # Where the object is: the path's point plus any x/y/z offset tracks (a bob along it).
        here = project(self._document.local_position(self._object)[None], self._axes())
        if self._current_at is None or not np.array_equal(here, self._current_at):
            self._current_at = here
            self.layers.show_marker(here)

    # -- gestures ----------------------------------------------------------------------------------

    def _select(self, index: int | None, _modifiers: Modifiers | None = None) -> None:
        """Select a control point (a Hermite handle's index selects its point), or none."""
        geometry = self._geometry
        if index is not None and geometry is not None:
            index %= max(geometry.points.shape[0], 1)
        if index != self._selected:
            self._selected = index
            if geometry is not None:
                self._draw_controls(geometry)
            self._show_point()

    def _say(self, message: str) -> None:
        if message != self._message:
            self._message = message
            self._show_length()

    def _end_gesture(self) -> None:
        drag, self._drag = self._drag, None
        if drag is not None:
            drag.finish()
        self._end_retime()

    def _start_drag(self, text: str, make: Callable[[Any, ControlPoints], Drag]) -> None:
        """Open a live edit of the shown object and the drag ``make(edit, geometry)`` over it."""
        self._end_gesture()
        geometry = self._geometry
        if self._object is None or geometry is None:
            return
        try:
            gestures.require_editable(geometry)
        except ValueError as error:
            self._say(str(error))
            return
        self._say("")
        edit = self._document.begin_edit(text, self._object)
        try:
            self._drag = make(edit, geometry)
        except ValueError as error:
            edit.cancel()
            self._say(str(error))

    def _follow(self, step: PointerDrag) -> None:
        """Move the drag in progress with the pointer; commit it on the release."""
        drag = self._drag
        if drag is None:
            return
        drag.move(step.point, step.pixels, step.modifiers)
        if step.phase == FINISH or not drag.active:
            self._drag = None
            drag.finish()
            self._end_retime()

    def _end_retime(self) -> None:
        if self._retimed is not None:
            self._retimed = None
            self.layers.show_retimed(None)

    def _on_point_drag(self, index: int, step: PointerDrag) -> None:
        if step.phase == START:
            self._select(index)
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            axes = self._axes()
            self._start_drag(
                gestures.POINT_TEXT,
                lambda edit, geometry: gestures.point_drag(
                    edit, geometry, index, axes, step.press, self._say
                ),
            )
        self._follow(step)

    def _on_tick_drag(self, index: int, step: PointerDrag) -> None:
        """Drag frame index's tick along the path: that frame retimed (``gestures.tick_drag``)."""
        if step.phase == START:
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            self._start_tick_drag(index, step.press)
        self._follow(step)

    def _start_tick_drag(self, index: int, press: tuple[float, float]) -> None:
        self._end_gesture()
        motion = self._motion()
        if motion is None or self._object is None or not 0 <= index < self._tick_frames.size:
            return
        # Ticks a frame apart may share the grip's pixels: the one nearest the press is meant.
        offsets = self._tick_centres - np.asarray(press, dtype=np.float64)
        index = int(np.argmin(np.hypot(offsets[:, 0], offsets[:, 1])))
        frame = float(self._tick_frames[index])
        centre = (float(self._tick_centres[index, 0]), float(self._tick_centres[index, 1]))
        self._say("")
        self._retimed = frame
        edit = self._document.begin_edit(gestures.retime_text(frame), self._object)
        samples = (self._samples_u, self._samples_xy)
        self._drag = gestures.tick_drag(edit, motion, frame, samples, centre, press, self._say)

    def _on_point_click(self, index: int, _modifiers: Modifiers) -> None:
        self._select(index)
        self.plot.setFocus(Qt.FocusReason.MouseFocusReason)

    def _on_handle_drag(self, index: int, step: PointerDrag) -> None:
        if step.phase == START:
            self._select(index)
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            axes = self._axes()
            self._start_drag(
                gestures.TANGENT_TEXT,
                lambda edit, geometry: gestures.handle_drag(
                    edit, geometry, index, axes, step.press, self._say
                ),
            )
        self._follow(step)

    def _on_scene_click(self, ev: Any) -> None:
        where = self.view_box.mapSceneToView(ev.scenePos())
        inside = self.view_box.sceneBoundingRect().contains(ev.scenePos())
        # While drawing every left click is the drawing's (pyqtgraph's plot takes double-clicks).
        if self._drawing is not None and ev.button() == Qt.MouseButton.LeftButton:
            if inside and ev.double():
                self.finish_drawing()  # its first click placed the last point
            elif inside:
                snap = bool(ev.modifiers() & Qt.KeyboardModifier.ControlModifier)
                self.add_drawn_point((where.x(), where.y()), snap)
            ev.accept()
            return
        if ev.isAccepted():
            return
        if ev.button() == Qt.MouseButton.RightButton and inside:
            under = self.points_item.index_at(where)
            if under is not None:
                self._select(under)
            self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
            self.menu.popup(ev.screenPos().toPoint())
        elif ev.button() != Qt.MouseButton.LeftButton:
            return
        elif ev.modifiers() & Qt.KeyboardModifier.AltModifier:
            self._add_point((where.x(), where.y()))
        elif inside:
            self._select(None)

    def _add_point(self, at: tuple[float, float]) -> None:
        geometry = self._geometry
        motion = self._motion()
        if geometry is None or motion is None or self._object is None:
            return
        try:
            index, point = gestures.insertion(
                motion.path, geometry, self._samples_u, self._samples_xy, self._axes(), at
            )
            self._document.add_path_point(self._object, index, point)
        except ValueError as error:
            self._say(str(error))
            return
        self._say("")
        self._select(index)
