"""The shape view: the selected object's key shapes, their hints and the in-between at the frame.

It draws every key shape faintly (onion skins), the in-between at the current frame brightly, the
current key's points (orange) and, with "Hints" on, the next key's points (blue) with the hints
between them numbered and coloured in turn (as Flash's shape hints). A 3-D shape is shown from
the front (x, y).

Gestures, each one undo step through the Document: "New key" starts drawing a key at the current
frame (click to place points, "Close" or "Open end" to finish, Esc to abandon); dragging a point
of the current key moves it (Esc cancels); a double-click on an edge inserts a point there;
Delete removes the selected point; with "Hints" on, a click on a point of the current key and
then on a point of the next key adds the hint between them (clicking a hint's pair again removes
it). The frame slider scrubs the document's current frame. The view keeps only the current key,
the selected point, the half-made hint, a shape being drawn and the gesture in progress.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QLayout,
    QSlider,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.changes import DocumentChange
from app.document import Document
from app.views.drag import Drag, EditSteps, Modifiers
from app.views.elided import ElidedLabel
from app.views.follow_selection import ShowsSelectedObject
from app.views.plot_items import (
    FINISH,
    START,
    DragPoints,
    LegibleAxis,
    PointerDrag,
    cosmetic_pen,
    keep_name,
    row_widget,
    skip_hover_while_dragging,
    style_plot,
    without_index,
)
from app.views.shape_view import geometry
from core.edits import ObjectEdit
from core.scene import MORPH_CHANNEL, SceneObject
from core.shape import INTERPOLATIONS, ShapeKeys

__all__ = ["ShapeView"]

_SHOWN_PARTS = frozenset({"shape", "channels", "look"})
"""The parts of an object edit the Shape view shows (besides its morph channel's keys)."""

_HINT = (
    "New key draws a shape at the current frame (click points, then Close or Open end) · drag "
    "a point to move it · double-click an edge to insert a point · Delete removes the selected "
    "point · Hints: click a point of this key, then its partner on the next"
)
_ONION = "#7a7f8a"
_CURRENT = "#ffa94d"
_NEXT = "#5fa8ff"
_INBETWEEN = "#f4f4f4"


def _button(text: str) -> QToolButton:
    """A compact text button (the dock stays as narrow as the path view beside it)."""
    button = QToolButton()
    button.setText(text)
    return button


class ShapeView(ShowsSelectedObject, QWidget):
    """The selected object's key shapes and its in-between at the current frame (module doc)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._object: str | None = None
        self._key = 0
        self._selected: int | None = None
        self._pending: int | None = None  # the current key's point of a half-made hint
        self._draft: list[tuple[float, float]] | None = None
        self._drag: Drag | None = None
        self._message = ""

        self.title_label = ElidedLabel()
        self.key_box = QComboBox()
        self.key_box.setToolTip("The key shape to edit")
        self.key_box.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
        self.interpolation_box = QComboBox()
        self.interpolation_box.addItems(list(INTERPOLATIONS))
        self.interpolation_box.setToolTip(
            "linear: straight lines · spline: Catmull-Rom through the keys · intrinsic: edge "
            "lengths and turning angles (keeps the size of a turning shape; 2-D only)"
        )
        self.new_button = _button("New key")
        self.new_button.setToolTip("Draw a key shape at the current frame")
        self.close_button = _button("Close")
        self.close_button.setToolTip("Finish the shape being drawn as a closed outline")
        self.open_button = _button("Open end")
        self.open_button.setToolTip("Finish the shape being drawn as an open stroke")
        self.delete_key_button = _button("Delete key")
        self.hints_box = QCheckBox("Hints")
        self.hints_box.setToolTip("Show the next key and set the hints between the two")
        self.frame_slider = QSlider(Qt.Orientation.Horizontal)
        self.frame_slider.setToolTip("Scrub the current frame")
        self.message_label = QLabel()
        self.message_label.setStyleSheet(f"color: {theme.TEXT_DIM};")
        self.message_label.setMinimumWidth(1)  # a long message never widens the dock

        self.plot = pg.PlotWidget(
            background=theme.BACKGROUND, axisItems={"left": LegibleAxis("left")}
        )
        skip_hover_while_dragging(self.plot.scene())
        without_index(self.plot.scene())
        self.plot.setToolTip(_HINT)
        item = self.plot.getPlotItem()
        style_plot(item)
        item.setMenuEnabled(False)
        self.view_box = item.getViewBox()
        self.view_box.setAspectLocked(True)
        self.onion_items: list[Any] = []
        self.inbetween_item = pg.PlotDataItem(pen=cosmetic_pen(_INBETWEEN, 2.0))
        self.draft_item = pg.PlotDataItem(
            pen=cosmetic_pen(_CURRENT, 1.0, Qt.PenStyle.DashLine),
            symbol="o",
            symbolSize=7,
            symbolBrush=_CURRENT,
        )
        self.next_item = DragPoints(
            self._on_next_drag, self._on_next_click, size=10, brush=_NEXT, pen=None
        )
        self.points_item = DragPoints(
            self._on_point_drag, self._on_point_click, size=10, brush=_CURRENT, pen=None
        )
        self.hint_labels: list[pg.TextItem] = []
        for shown in (self.inbetween_item, self.draft_item, self.next_item, self.points_item):
            item.addItem(shown)
            shown.setZValue(10)

        # Two rows of controls, each a widget of its least width: the dock shares its column
        # with the path view and must stay as narrow as it.
        rows = [
            row_widget(self, [self.title_label, self.key_box, self.interpolation_box,
                              self.hints_box]),
            row_widget(self, [self.new_button, self.close_button, self.open_button,
                              self.delete_key_button]),
        ]  # fmt: skip
        bottom = QHBoxLayout()
        bottom.setContentsMargins(6, 2, 6, 4)
        bottom.addWidget(self.frame_slider, 1)
        bottom.addWidget(self.message_label)
        layout = QVBoxLayout(self)
        # No constraint: labels change while editing, and a top-level view must not resize
        # itself (offscreen Qt warns about every size-hint change of a window).
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        for row in rows:
            layout.addWidget(row)
        layout.addWidget(self.plot, 1)
        layout.addLayout(bottom)

        self.key_box.currentIndexChanged.connect(self._on_key_chosen)
        self.interpolation_box.activated.connect(self._on_interpolation)
        self.new_button.clicked.connect(self.start_drawing)
        self.close_button.clicked.connect(self._on_close)
        self.open_button.clicked.connect(self._on_open_end)
        self.delete_key_button.clicked.connect(self.delete_current_key)
        self.hints_box.toggled.connect(self._on_hints)
        self.frame_slider.valueChanged.connect(self._on_slider)
        self.plot.scene().sigMouseClicked.connect(self._on_scene_click)

        self.follow_selection()
        document.changed.connect(self._on_change)
        document.currentFrameChanged.connect(self._on_frame)
        self._show_object(document.selected_object)

    # -- public helpers (tests and the actions) --------------------------------------------------

    @property
    def current_key(self) -> int:
        """The index of the key shape being edited."""
        return self._key

    @property
    def selected_point(self) -> int | None:
        """The selected point of the current key, or None."""
        return self._selected

    @property
    def drawing(self) -> list[tuple[float, float]] | None:
        """The points of the shape being drawn, or None."""
        return None if self._draft is None else list(self._draft)

    def shape_keys(self) -> ShapeKeys | None:
        """The shown object's key shapes (None: no object or no shape)."""
        obj = self._scene_object()
        return None if obj is None else obj.shape

    def set_current_key(self, k: int) -> None:
        """Edit key k."""
        self.key_box.setCurrentIndex(k)

    def pixel_of(self, point: Any) -> QPoint:
        """A model point (its x and y) as a pixel of ``plot.viewport()``."""
        x, y = (float(v) for v in np.asarray(point, dtype=np.float64)[:2])
        scene = self.view_box.mapViewToScene(QPointF(x, y))
        return self.plot.mapFromScene(scene)

    def fit(self) -> None:
        """Frame every key shape."""
        keys = self.shape_keys()
        points = [s.points[:, :2] for s in keys.shapes] if keys is not None else []
        if self._draft:
            points.append(np.array(self._draft))
        if not points:
            self.view_box.setRange(xRange=(-5, 5), yRange=(-5, 5), padding=0.0)
            return
        every = np.vstack(points)
        low, high = every.min(axis=0), every.max(axis=0)
        pad = 0.15 * max(float((high - low).max()), 1.0)
        self.view_box.setRange(
            xRange=(low[0] - pad, high[0] + pad), yRange=(low[1] - pad, high[1] + pad), padding=0
        )

    def start_drawing(self) -> None:
        """Begin a key shape at the current frame: clicks place its points."""
        if self._object is None:
            return
        self._end_gesture()
        self._draft = []
        self._say("Click to place points; Close or Open end finishes, Esc abandons")
        self._redraw()

    def add_draft_point(self, point: tuple[float, float]) -> None:
        """Place the next point of the shape being drawn."""
        if self._draft is not None:
            self._draft.append((float(point[0]), float(point[1])))
            self._redraw()

    def finish_drawing(self, closed: bool) -> None:
        """Make the drawn points a key shape at the current frame (one undo step)."""
        if self._draft is None or self._object is None:
            return
        draft, self._draft = self._draft, None
        keys = self.shape_keys()
        frame = self._document.current_frame
        points = np.array(draft, dtype=np.float64).reshape(-1, 2)
        if keys is not None and keys.dim == 3:
            points = np.column_stack([points, np.zeros(len(points))])
        try:
            made = geometry.with_key(keys, frame, points, closed)
        except ValueError as error:
            self._say(f"Not a key shape: {error}")
            self._redraw()
            return
        self._key = int(np.searchsorted(made.frames, frame))
        self._set_shape("Draw key shape", made)

    def cancel(self) -> bool:
        """Esc: abandon the drag or the drawing in progress; False if neither was on."""
        if self._draft is not None:
            self._draft = None
            self._say("")
            self._redraw()
            return True
        drag, self._drag = self._drag, None
        return drag is not None and drag.cancel()

    def delete_selected_point(self) -> None:
        """Remove the selected point of the current key (one undo step)."""
        keys = self.shape_keys()
        if keys is None or self._selected is None:
            return
        index, self._selected = self._selected, None
        self._edit_shape(
            "Delete shape point", lambda: geometry.removed_point(keys, self._key, index)
        )

    def delete_current_key(self) -> None:
        """Remove the current key shape (the last one removes the shape): one undo step."""
        keys = self.shape_keys()
        if keys is None:
            return
        k = self._key
        self._key = max(0, k - 1)
        self._selected = None
        self._edit_shape("Delete key shape", lambda: geometry.removed_key(keys, k))

    def insert_point_at(self, at: tuple[float, float]) -> None:
        """Insert a point in the current key on the edge nearest to at (one undo step)."""
        keys = self.shape_keys()
        if keys is None:
            return
        shape = keys.shapes[self._key]
        index, _ = geometry.edge_at(shape.points, shape.closed, at)
        self._selected = index
        self._edit_shape(
            "Insert shape point", lambda: geometry.inserted_point(keys, self._key, index, at)
        )

    def toggle_hint(self, i: int, j: int) -> None:
        """Add (or remove) the hint from point i of the current key to point j of the next."""
        keys = self.shape_keys()
        if keys is None or self._key >= len(keys.shapes) - 1:
            return
        self._edit_shape("Set shape hint", lambda: geometry.toggled_hint(keys, self._key, i, j))

    def hints(self) -> list[tuple[int, int]]:
        """The hints from the current key to the next, in number order."""
        keys = self.shape_keys()
        if keys is None or self._key >= len(keys.shapes) - 1:
            return []
        return list(keys.correspondences[self._key])

    # -- document signals ------------------------------------------------------------------------

    def _show_object(self, name: str | None) -> None:
        self._end_gesture()
        self._draft = None
        self._object = name
        self._selected = self._pending = None
        keys = self.shape_keys()
        self._key = 0 if keys is None else self._key_at(self._document.current_frame)
        self._message = ""
        self._update_slider()
        self._redraw()
        self.fit()

    def _on_change(self, change: DocumentChange) -> None:
        if not change.redraws:
            return
        edit = None if self._object is None else change.objects.get(self._object)
        if change.settings:
            self._update_slider()
        if edit is None and not change.settings:
            return
        if (
            edit is not None
            and not change.settings
            and not edit.parts & _SHOWN_PARTS
            and MORPH_CHANNEL not in edit.tracks
        ):
            return  # another track's keys, the path, the timing…: nothing here changes
        if edit is not None and "shape" in edit.parts:
            self._pending = None
            keys = self.shape_keys()
            count = 0 if keys is None else len(keys.shapes)
            self._key = min(self._key, max(0, count - 1))
            if keys is None or (
                self._selected is not None and (self._selected >= keys.shapes[self._key].count)
            ):
                self._selected = None
        self._redraw()

    def _on_frame(self, _frame: float = 0.0) -> None:
        self._update_slider()
        self._draw_inbetween()

    # -- widgets ---------------------------------------------------------------------------------

    def _on_close(self) -> None:
        self.finish_drawing(closed=True)

    def _on_open_end(self) -> None:
        self.finish_drawing(closed=False)

    def _on_hints(self, _checked: bool) -> None:
        self._pending = None
        self._redraw()

    def _on_key_chosen(self, index: int) -> None:
        if index >= 0 and index != self._key:
            self._key = index
            self._selected = self._pending = None
            self._redraw()

    def _on_interpolation(self, index: int) -> None:
        keys = self.shape_keys()
        name = INTERPOLATIONS[index]
        if keys is None or keys.interpolation == name:
            return
        self._edit_shape(
            "Change shape interpolation",
            lambda: ShapeKeys(
                keys.frames,
                keys.shapes,
                keys.correspondences,
                name,
                keys.requested_count,
            ),
        )

    def _on_slider(self, value: int) -> None:
        if value != round(self._document.current_frame):
            self._document.set_current_frame(float(value))

    def _update_slider(self) -> None:
        first, last = self._document.scene.frame_range
        slider = self.frame_slider
        slider.blockSignals(True)
        slider.setRange(int(np.floor(first)), int(np.ceil(last)))
        slider.setValue(round(self._document.current_frame))
        slider.blockSignals(False)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        """Delete removes the selected point; Esc abandons a drag or the drawing."""
        if event.key() in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace):
            self.delete_selected_point()
        elif event.key() == Qt.Key.Key_Escape:
            self.cancel()
        else:
            super().keyPressEvent(event)

    # -- gestures --------------------------------------------------------------------------------

    def _on_scene_click(self, ev: Any) -> None:
        if ev.isAccepted() or ev.button() != Qt.MouseButton.LeftButton:
            return
        where = self.view_box.mapSceneToView(ev.scenePos())
        at = (float(where.x()), float(where.y()))
        self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
        if self._draft is not None:
            self.add_draft_point(at)
        elif ev.double() and self.shape_keys() is not None:
            self.insert_point_at(at)
        else:
            self._selected = self._pending = None
            self._redraw()

    def _on_point_click(self, index: int, _modifiers: Modifiers) -> None:
        self.plot.setFocus(Qt.FocusReason.MouseFocusReason)
        if self._draft is not None:
            return
        self._selected = index
        if self.hints_box.isChecked():
            self._pending = index
            self._say("Now click its partner on the next key (blue)")
        self._redraw()

    def _on_next_click(self, index: int, _modifiers: Modifiers) -> None:
        if self._pending is None:
            self._say("Click a point of this key (orange) first")
            return
        first, self._pending = self._pending, None
        self._say("")
        self.toggle_hint(first, index)

    def _on_next_drag(self, _index: int, _step: PointerDrag) -> None:
        return  # the next key is edited as the current one

    def _on_point_drag(self, index: int, step: PointerDrag) -> None:
        keys = self.shape_keys()
        if keys is None or self._object is None or self._draft is not None:
            return
        if step.phase == START:
            self._end_gesture()
            self._selected = index
            k = self._key
            start = keys.shapes[k].points[index, :2].copy()

            def make(dx: float, dy: float, _m: Modifiers) -> Any:
                moved = geometry.moved_point(keys, k, index, np.add(start, [dx, dy]))

                def apply(obj: SceneObject) -> ObjectEdit:
                    return obj.set_shape(moved)

                return apply

            edit = self._document.begin_edit("Move shape point", self._object)
            self._drag = Drag(edit, step.press, EditSteps(make, self._say))
        drag = self._drag
        if drag is None:
            return
        drag.move(step.point, step.pixels, step.modifiers)
        if step.phase == FINISH:
            self._drag = None
            drag.finish()

    def _end_gesture(self) -> None:
        drag, self._drag = self._drag, None
        if drag is not None:
            drag.finish()

    # -- edits -----------------------------------------------------------------------------------

    def _edit_shape(self, text: str, make: Any) -> None:
        try:
            made = make()
        except ValueError as error:
            self._say(str(error))
            return
        self._set_shape(text, made)

    def _set_shape(self, text: str, keys: ShapeKeys | None) -> None:
        if self._object is None:
            return
        try:
            self._document.set_shape(self._object, keys, text)
        except ValueError as error:
            self._say(str(error))
            return
        self._say("")

    # -- drawing ---------------------------------------------------------------------------------

    def _scene_object(self) -> SceneObject | None:
        if self._object is None:
            return None
        try:
            return self._document.scene_object(self._object)
        except (KeyError, ValueError):
            return None

    def _key_at(self, frame: float) -> int:
        keys = self.shape_keys()
        if keys is None:
            return 0
        return max(0, int(np.searchsorted(keys.frames, frame, side="right")) - 1)

    def _say(self, message: str) -> None:
        self._message = message
        self.message_label.setText(message)

    def _redraw(self) -> None:
        """Draw everything again from the model."""
        keys = self.shape_keys()
        name = self._object
        if name is None:
            self.title_label.setText("No object selected")
        elif keys is None:
            self.title_label.setText(f"<b>{name}</b> has no shape")
            self.title_label.setToolTip(f"{name} has no key shape: New key draws one")
        else:
            timing = " (morph track)" if MORPH_CHANNEL in self._channels() else ""
            self.title_label.setText(f"<b>{name}</b> · {keys.point_count} points{timing}")
        self._fill_key_box(keys)
        self.key_box.setVisible(keys is not None)  # an empty list would only crowd the title
        keep_name(self.title_label, name)
        for widget in (self.close_button, self.open_button):
            widget.setEnabled(self._draft is not None)
        self.new_button.setEnabled(name is not None and self._draft is None)
        self.delete_key_button.setEnabled(keys is not None)
        self.interpolation_box.setEnabled(keys is not None)
        if keys is not None:
            self.interpolation_box.setCurrentIndex(INTERPOLATIONS.index(keys.interpolation))
        plot = self.plot.getPlotItem()
        for old in self.onion_items + self.hint_labels:
            plot.removeItem(old)
        self.onion_items, self.hint_labels = [], []
        if keys is not None:
            for shape in keys.shapes:
                points = shape.points[:, :2]
                ring = np.vstack([points, points[:1]]) if shape.closed else points
                onion = pg.PlotDataItem(ring[:, 0], ring[:, 1], pen=cosmetic_pen(_ONION))
                plot.addItem(onion)
                self.onion_items.append(onion)
            self._draw_points(keys)
        else:
            self.points_item.setData([], [])
            self.next_item.setData([], [])
        draft = np.array(self._draft if self._draft else np.zeros((0, 2))).reshape(-1, 2)
        self.draft_item.setData(draft[:, 0], draft[:, 1])
        self._draw_inbetween()

    def _channels(self) -> tuple[str, ...]:
        obj = self._scene_object()
        return () if obj is None else obj.channels

    def _fill_key_box(self, keys: ShapeKeys | None) -> None:
        box = self.key_box
        box.blockSignals(True)
        box.clear()
        if keys is not None:
            for n, frame in enumerate(keys.frames.tolist()):
                box.addItem(f"key {n + 1} · frame {frame:g}")
            box.setCurrentIndex(self._key)
        box.setEnabled(keys is not None)
        box.blockSignals(False)

    def _draw_points(self, keys: ShapeKeys) -> None:
        current = keys.shapes[self._key].points[:, :2]
        brushes = [
            pg.mkBrush("#ffffff" if i in (self._selected, self._pending) else _CURRENT)
            for i in range(len(current))
        ]
        self.points_item.setData(current[:, 0], current[:, 1], brush=brushes)
        hints = self.hints_box.isChecked() and self._key < len(keys.shapes) - 1
        if not hints:
            self.next_item.setData([], [])
            return
        following = keys.shapes[self._key + 1].points[:, :2]
        self.next_item.setData(following[:, 0], following[:, 1])
        plot = self.plot.getPlotItem()
        for number, (i, j) in enumerate(keys.correspondences[self._key]):
            colour = geometry.hint_colour(number)
            for where in (current[i], following[j]):
                label = pg.TextItem(str(number + 1), color=colour, anchor=(0.5, 1.2))
                label.setPos(float(where[0]), float(where[1]))
                label.setZValue(20)
                plot.addItem(label)
                self.hint_labels.append(label)

    def _draw_inbetween(self) -> None:
        obj = self._scene_object()
        if obj is None or obj.shape is None:
            self.inbetween_item.setData([], [])
            return
        try:
            outline = self._document.scene.shapes(self._document.current_frame)[obj.name]
        except ValueError as error:  # a morph expression the scene cannot evaluate now
            self._say(str(error))
            self.inbetween_item.setData([], [])
            return
        points = outline[:, :2]
        ring = np.vstack([points, points[:1]]) if obj.shape.closed else points
        self.inbetween_item.setData(ring[:, 0], ring[:, 1])
