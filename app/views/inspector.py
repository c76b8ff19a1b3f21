"""The inspector: the selected object's basics, and the selected key's frame, value,
interpolation, tangent mode and handles as numbers to edit (each change one undo step, through
the Document).

The key shown is the first selected key, the selected object's tracks first (Blender's active
key); interpolation and tangent mode apply to every selected key, frame, value and handles to
the shown one.

The Expression section (shown only when there is one to show) has the text of an expression
channel (the Document's active channel if it is one, else the selected object's first) with
live errors: as the text is typed it is parsed, and the column and reason are shown in red
under the field; Enter applies a valid text as one undo step, never an invalid one (what the
scene refuses — an unknown channel, a cycle — is shown the same way).

The Rotation key section (``rotation_key_box``, shown while the selected object's orientation is
keyed) has the selected rotation key's frame and Euler angles, in the object's Euler order.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

import numpy as np
from PySide6.QtCore import QSignalBlocker, QSize, Qt
from PySide6.QtWidgets import (
    QComboBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLayout,
    QLineEdit,
    QScrollArea,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.changes import DocumentChange
from app.describe import describe_orientation, describe_path, describe_timing
from app.pose_edit import PoseEdit, channel_values
from app.selection import index_bounds
from app.views import gizmo
from app.views.channel_section import ChannelSection
from app.views.elided import message_label
from app.views.form_layout import FormLayout
from app.views.look_section import LookSection
from app.views.motion_panel import MotionPanel
from app.views.number_field import NumberField, inspector_field
from app.views.rotation_key_box import RotationKeyBox
from app.views.value_label import ValueLabel
from core.edits import MOTION_PARTS
from core.expressions import ExpressionError, parse
from core.scene import POSITION_CHANNELS
from core.track import INTERPOLATIONS, TANGENT_MODES, TrackEdit

if TYPE_CHECKING:
    from collections.abc import Callable

    from app.document import Document
    from core.track import Track

__all__ = ["Inspector"]

COMBO_MIN_CHARACTERS = 3
"""Characters the inspector's choice boxes may shrink to (the full choice shows when open)."""
_LIMIT = 1e9
_SAME_FRAME = 1e-9


def _spin(tooltip: str, decimals: int = 3) -> NumberField:
    return inspector_field(tooltip, decimals, (-_LIMIT, _LIMIT))


def _pair(first: QWidget, second: QWidget) -> QWidget:
    box = QWidget()
    layout = QHBoxLayout(box)
    layout.setContentsMargins(0, 0, 0, 0)
    layout.setSpacing(4)
    layout.addWidget(first, 1)
    layout.addWidget(second, 1)
    return box


def _vector_text(values: Any) -> str:
    return "(" + ", ".join(f"{float(v):.3f}" for v in values) + ")"


class Inspector(QWidget):
    """Numbers for the selection: the selected object (name, parent, position source,
    orientation, path length, world position at the current frame) and the selected key."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._shown: tuple[str, str, int] | None = None  # (object, channel, key index)
        self._object_dirty = True

        # -- object --------------------------------------------------------------------------
        self.object_box = QGroupBox("Object")
        form = FormLayout(self.object_box)  # rows at the heights for its width (Qt's may not be)
        form.setRowWrapPolicy(QFormLayout.RowWrapPolicy.WrapLongRows)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        # Their texts change at every frame or drag step: labels that are laid out again only
        # when the new text needs other room.
        self.name_label = ValueLabel()
        self.parent_label = ValueLabel()
        self.position_label = ValueLabel()
        self.timing_label = ValueLabel()
        self.orientation_label = ValueLabel()
        self.length_label = ValueLabel()
        self.world_label = ValueLabel()
        self._object_labels = (
            self.name_label,
            self.parent_label,
            self.position_label,
            self.timing_label,
            self.orientation_label,
            self.length_label,
            self.world_label,
        )
        form.addRow("Name", self.name_label)
        form.addRow("Parent", self.parent_label)
        form.addRow("Position", self.position_label)
        form.addRow("Timing", self.timing_label)
        form.addRow("Orientation", self.orientation_label)
        form.addRow("Path length", self.length_label)
        form.addRow("World", self.world_label)
        self.channel_spins = {
            channel: _spin(
                f"{channel} of the place in the parent's space at the current frame (Enter moves "
                "it, as the viewport gizmo): keyed there with auto-key on; off, a keyed channel "
                "shows the value unkeyed (orange) until I keys it or the frame changes",
                decimals=4,
            )
            for channel in POSITION_CHANNELS
        }
        position_row = QWidget()
        position_layout = QHBoxLayout(position_row)
        position_layout.setContentsMargins(0, 0, 0, 0)
        position_layout.setSpacing(4)
        for channel, spin in self.channel_spins.items():
            spin.valueChanged.connect(lambda value, c=channel: self._on_channel_value(c, value))
            position_layout.addWidget(spin, 1)
        form.addRow(QLabel("Place"))
        form.addRow(position_row)  # three fields: a row of their own

        # -- key -----------------------------------------------------------------------------
        self.key_box = QGroupBox("Key")
        key_column = QVBoxLayout(self.key_box)
        key_form = QFormLayout()
        key_form.setRowWrapPolicy(QFormLayout.RowWrapPolicy.WrapLongRows)
        key_form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        self.key_label = QLabel()
        self.key_label.setWordWrap(True)
        self.frame_spin = _spin("The key's frame (Enter applies; one undo step)")
        self.value_spin = _spin("The key's value (Enter applies; one undo step)", decimals=4)
        self.interpolation_combo = QComboBox()
        self.interpolation_combo.addItems(INTERPOLATIONS)
        self.interpolation_combo.setToolTip(
            "Interpolation of the segments starting at the selected keys (T in the graph editor)"
        )
        self.tangent_combo = QComboBox()
        self.tangent_combo.addItems(TANGENT_MODES)
        self.tangent_combo.setToolTip("Tangent mode of the selected keys (V in the graph editor)")
        self.left_frame_spin = _spin("Left handle: frame (Enter applies; the key becomes aligned)")
        self.left_value_spin = _spin("Left handle: value (Enter applies)")
        self.right_frame_spin = _spin(
            "Right handle: frame (Enter applies; the key becomes aligned)"
        )
        self.right_value_spin = _spin("Right handle: value (Enter applies)")
        self.message_label = message_label(hidden=False)
        key_column.addWidget(self.key_label)
        key_column.addLayout(key_form)
        handles = QLabel("Handles: frame, value")
        handles.setStyleSheet(f"color: {theme.TEXT_DIM};")
        key_form.addRow("Frame", self.frame_spin)
        key_form.addRow("Value", self.value_spin)
        key_form.addRow("Interpolation", self.interpolation_combo)
        key_form.addRow("Tangent", self.tangent_combo)
        key_form.addRow(handles)
        key_form.addRow("Left", _pair(self.left_frame_spin, self.left_value_spin))
        key_form.addRow("Right", _pair(self.right_frame_spin, self.right_value_spin))
        self.message_label.hide()
        key_column.addWidget(self.message_label)
        self._key_inputs: tuple[QWidget, ...] = (
            self.frame_spin,
            self.value_spin,
            self.interpolation_combo,
            self.tangent_combo,
            self.left_frame_spin,
            self.left_value_spin,
            self.right_frame_spin,
            self.right_value_spin,
        )

        content = QWidget()
        column = QVBoxLayout(content)
        column.setContentsMargins(3, 6, 3, 6)
        column.addWidget(self.key_box)
        self.rotation_box = RotationKeyBox(document, content)
        column.addWidget(self.rotation_box)
        self._make_expression_box()
        column.addWidget(self.expression_box)
        column.addWidget(self.object_box)
        self.channel_section = ChannelSection(document)  # scale, bank, fov, custom: typed
        column.addWidget(self.channel_section)
        self.motion_panel = MotionPanel(document)  # timing and orientation, set up here
        column.addWidget(self.motion_panel)
        self.look_section = LookSection(document)
        column.addWidget(self.look_section)
        column.addStretch(1)
        for combo in content.findChildren(QComboBox):  # the longest choice must not widen it
            combo.setSizeAdjustPolicy(
                QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon
            )
            combo.setMinimumContentsLength(COMBO_MIN_CHARACTERS)
        self._scroll = scroll = QScrollArea(self)
        scroll.setWidgetResizable(True)
        scroll.setFrameShape(QScrollArea.Shape.NoFrame)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded)
        scroll.setWidget(content)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(scroll)
        # No minimum-size hint pushed to a top-level window (the offscreen platform warns on it).
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)

        self.frame_spin.valueChanged.connect(self._on_frame)
        self.value_spin.valueChanged.connect(self._on_value)
        self.left_frame_spin.valueChanged.connect(lambda _: self._on_handle("left"))
        self.left_value_spin.valueChanged.connect(lambda _: self._on_handle("left"))
        self.right_frame_spin.valueChanged.connect(lambda _: self._on_handle("right"))
        self.right_value_spin.valueChanged.connect(lambda _: self._on_handle("right"))
        self.interpolation_combo.activated.connect(self._on_interpolation)
        self.tangent_combo.activated.connect(self._on_tangent)

        document.sceneReplaced.connect(self._refresh_all)
        document.selectionChanged.connect(self._refresh_all)
        document.changed.connect(self._on_change)
        document.currentFrameChanged.connect(self._on_frame_changed)
        document.activeChannelChanged.connect(self._refresh_expression)
        document.pendingChanged.connect(self._on_pending_changed)
        self._refresh_all()

    def minimumSizeHint(self) -> QSize:
        """Wide enough for its column beside a vertical scroll bar: nothing is cut off sideways
        (the dock, and so the side column, never gets narrower)."""
        hint = super().minimumSizeHint()
        scroll = self._scroll
        content = scroll.widget()
        column = 0 if content is None else content.minimumSizeHint().width()
        column += scroll.verticalScrollBar().sizeHint().width() + 2 * scroll.frameWidth()
        return QSize(max(hint.width(), column), hint.height())

    def _number_fields(self) -> tuple[NumberField, ...]:
        return (
            self.frame_spin,
            self.value_spin,
            self.left_frame_spin,
            self.left_value_spin,
            self.right_frame_spin,
            self.right_value_spin,
        )

    # -- what is shown ---------------------------------------------------------------------------

    def shown_key(self) -> tuple[str, str, int] | None:
        """(object, channel, key index) of the key the inspector edits, or None."""
        return self._shown

    def _track(self, name: str, channel: str) -> Track | None:
        scene = self._document.scene
        obj = scene.objects.get(name)
        if obj is None and scene.camera is not None and scene.camera.name == name:
            obj = scene.camera
        return None if obj is None else obj.tracks.get(channel)

    def _object(self, name: str | None) -> Any:
        if name is None:
            return None
        scene = self._document.scene
        if name in scene.objects:
            return scene.objects[name]
        camera = scene.camera
        return camera if camera is not None and camera.name == name else None

    def _selection(self) -> dict[tuple[str, str], frozenset[int]]:
        """The selected keys that exist (a stale index is left out)."""
        out: dict[tuple[str, str], frozenset[int]] = {}
        for (name, channel), indices in self._document.selected_keys.items():
            track = self._track(name, channel)
            if track is None:
                continue
            count = len(track)
            low, high = index_bounds(indices) if indices else (0, -1)
            if indices and low >= 0 and high < count:
                valid = indices  # all exist (the usual case: no rebuild, long ones)
            else:
                valid = frozenset(i for i in indices if 0 <= i < count)
            if valid:
                out[(name, channel)] = valid
        return out

    def _pick(self) -> tuple[tuple[str, str, int] | None, int]:
        selection = self._selection()
        if not selection:
            return None, 0
        active = self._document.selected_object
        name, channel = min(selection, key=lambda k: (k[0] != active, k[0], k[1]))
        count = sum(len(v) for v in selection.values())
        return (name, channel, index_bounds(selection[(name, channel)])[0]), count

    # -- refresh ---------------------------------------------------------------------------------

    def _refresh_all(self) -> None:
        self._refresh_object()
        self._refresh_key()
        self._refresh_expression()

    def _refresh_object(self) -> None:
        if not self.isVisible():
            self._object_dirty = True
            return
        self._object_dirty = False
        obj = self._object(self._document.selected_object)
        self.object_box.setEnabled(obj is not None)
        if obj is None:
            self.object_box.setTitle("Object")
            for label in self._object_labels:
                label.setText("—")
            self.name_label.setText("no object selected (pick one in the outliner)")
            self._refresh_channel_values()
            return
        camera = obj is self._document.scene.camera
        self.object_box.setTitle("Camera" if camera else "Object")
        name = obj.name + (f"  (fov {obj.fov:g}°)" if camera else "")
        if obj.scale != 1.0:
            name += f"  scale {obj.scale:g}"
        self.name_label.setText(name)
        self.parent_label.setText(obj.parent or "—")
        self.orientation_label.setText(describe_orientation(obj.orientation))
        self._refresh_motion(obj)

    def _refresh_motion(self, obj: Any) -> None:
        """The rows a path or timing edit changes: position, timing, path length and world."""
        motion = obj.position
        if motion is None:
            channels = [c for c in ("x", "y", "z") if c in obj.tracks]
            self.position_label.setText(f"tracks {', '.join(channels)}" if channels else "origin")
            self.timing_label.setText("—")
            self.length_label.setText("—")
        else:
            extra = [c for c in ("x", "y", "z") if c in obj.tracks]
            offset = f" + tracks {', '.join(extra)}" if extra else ""
            self.position_label.setText(f"path: {describe_path(motion.path)}{offset}")
            self.timing_label.setText(describe_timing(motion.timing))
            self.length_label.setText(f"{float(motion.length):.4f}")
        self._refresh_world()

    def _refresh_world(self) -> None:
        name = self._document.selected_object
        if name is None or self._object(name) is None:
            return
        frame = float(self._document.current_frame)
        try:
            position, _ = self._document.world_poses(frame)[name]
        except ValueError as error:  # e.g. a look-at cycle while an edit is half-way
            self.world_label.setText(str(error))
            return
        self.world_label.setText(f"{_vector_text(position)}\nat frame {frame:g}")
        self._refresh_channel_values()

    # -- the channel values at the current frame (auto-key) --------------------------------------

    def _on_pending_changed(self) -> None:
        if self._object(self._document.selected_object) is None:
            self._refresh_channel_values()
        else:
            self._refresh_world()  # the world position shows the unkeyed values too

    def _place(self, obj: Any) -> Any:
        """obj's place in its parent's space at the current frame as it shows (unkeyed values
        in, its rest place applied)."""
        document = self._document
        local = np.array(document.local_position(obj.name), dtype=np.float64)
        for i, (channel, value) in enumerate(channel_values(document, obj.name).items()):
            keyed = document.keyed_value(obj.name, channel) if channel in obj.tracks else 0.0
            local[i] += value - keyed
        return obj.parent_offset.apply(local)

    def _refresh_channel_values(self) -> None:
        """The selected object's place as it shows now; an unkeyed axis in orange."""
        obj = self._object(self._document.selected_object)
        pending = self._document.pending
        place = None
        if obj is not None:
            try:
                place = self._place(obj)
            except ValueError:  # an expression that cannot run: shown as not editable
                place = None
        for i, (channel, spin) in enumerate(self.channel_spins.items()):
            spin.setEnabled(place is not None)
            if place is None or obj is None:
                continue
            if spin.value() != round(float(place[i]), spin.decimals()):
                with QSignalBlocker(spin):
                    spin.setValue(float(place[i]))
            unkeyed = (obj.name, channel) in pending
            sheet = f"background: {gizmo.UNKEYED_COLOR}; color: black;" if unkeyed else ""
            if spin.styleSheet() != sheet:  # (a new sheet restyles and lays the column out)
                spin.setStyleSheet(sheet)
            spin.setProperty("unkeyed", unkeyed)

    def _on_channel_value(self, channel: str, value: float) -> None:
        """A typed place: the object moves there as a gizmo drag would (keyed with auto-key on,
        unkeyed on a keyed axis with it off, else its rest place or its path)."""
        name = self._document.selected_object
        obj = self._object(name)
        if obj is None or name is None:
            return
        i = POSITION_CHANNELS.index(channel)
        delta = np.zeros(3)
        delta[i] = value - float(self._place(obj)[i])
        if abs(delta[i]) < 0.5 * 10.0 ** -self.channel_spins[channel].decimals():
            return
        step = obj.parent_offset.inverse().apply_vectors(delta)
        try:
            edit = PoseEdit(self._document, name, f"Set {channel} of {name!r}")
            try:
                edit.move_own(step)
            except ValueError:
                edit.cancel()
                raise
            edit.commit()
        except ValueError as error:
            self.message_label.setText(str(error))
            self.message_label.show()
        self._refresh_channel_values()

    def _refresh_key(self) -> None:
        shown, count = self._pick()
        self._shown = shown
        self.message_label.clear()
        self.message_label.hide()
        for widget in self._key_inputs:
            widget.setEnabled(shown is not None)
        if shown is None:
            self.key_label.setText("No key selected (select keys in the graph editor).")
            for field in self._number_fields():
                field.clear_value()  # no old key's numbers left behind (File → New, …)
            for combo in (self.interpolation_combo, self.tangent_combo):
                with QSignalBlocker(combo):
                    combo.setCurrentIndex(-1)
            return
        name, channel, index = shown
        track = self._track(name, channel)
        assert track is not None
        key = track.keys[index]
        more = f" · {count} selected (interpolation, tangent: all)" if count > 1 else ""
        self.key_label.setText(f"{name}.{channel} · key {index + 1} of {len(track)}{more}")
        values = (
            (self.frame_spin, key.frame),
            (self.value_spin, key.value),
            (self.left_frame_spin, key.left[0]),
            (self.left_value_spin, key.left[1]),
            (self.right_frame_spin, key.right[0]),
            (self.right_value_spin, key.right[1]),
        )
        for spin, value in values:
            if spin.value() != round(float(value), spin.decimals()):  # an equal value repaints
                with QSignalBlocker(spin):
                    spin.setValue(float(value))
        with QSignalBlocker(self.interpolation_combo):
            self.interpolation_combo.setCurrentText(key.interpolation)
        with QSignalBlocker(self.tangent_combo):
            self.tangent_combo.setCurrentText(key.tangent)

    def showEvent(self, event: Any) -> None:
        """Catch up with changes made while hidden (the object box is not updated then)."""
        super().showEvent(event)
        if self._object_dirty:
            self._refresh_object()

    def _on_change(self, change: DocumentChange) -> None:
        """Follow an edit by its records (``app.changes``); the world place also follows an
        edit of another object it depends on: a parent (further up), which carries the selected
        object with it, or an object an expression on its place reads."""
        change.dispatch(
            self._on_track_changed, lambda name: self._on_object_changed(name, change.parts(name))
        )
        name = self._document.selected_object
        if not (change.redraws and change.objects) or name is None or change.touches(name):
            return  # (an edit of the object itself refreshes its rows above)
        if self._object(name) is None:
            return
        try:
            sources = self._document.scene.position_sources(name)
        except ValueError:  # a scene evaluation refuses: the row says why
            sources = frozenset(change.objects)
        if any(change.touches(source) for source in sources):
            if self.isVisible():
                self._refresh_world()
            else:
                self._object_dirty = True

    def _on_object_changed(self, name: str, parts: frozenset[str]) -> None:
        if parts <= MOTION_PARTS:  # a path or timing edit (a drag step): only its rows
            obj = self._object(name)
            if name == self._document.selected_object and obj is not None:
                if self.isVisible() and not self._object_dirty:
                    self._refresh_motion(obj)
                else:
                    self._refresh_object()
            return
        if name == self._document.selected_object:
            self._refresh_object()
        if name == self._document.selected_object or (
            self._expression is not None and self._expression[0] == name
        ):
            self._refresh_expression()
        if self._shown is not None and self._shown[0] == name:
            self._refresh_key()

    def _on_track_changed(self, name: str, channel: str) -> None:
        shown = self._shown[:2] if self._shown is not None else None
        if shown == (name, channel) or (
            shown is None and (name, channel) in self._document.selected_keys
        ):
            self._refresh_key()
        # The world place moves with the place channels (or what an expression makes of any).
        if (
            name == self._document.selected_object
            and self.isVisible()
            and (
                channel in POSITION_CHANNELS
                or self._document.scene.read_by_expression(name, channel)
            )
        ):
            self._refresh_world()

    def _on_frame_changed(self, _frame: float) -> None:
        if self.isVisible():
            self._refresh_world()
        else:
            self._object_dirty = True

    # -- edits -----------------------------------------------------------------------------------

    def _live(self, text: str, fn: Callable[[Track], TrackEdit]) -> bool:
        """Apply fn to the shown key's track as one undo step; a refused edit is reported."""
        assert self._shown is not None
        name, channel, _ = self._shown
        edit = self._document.begin_edit(text, name, channel)
        try:
            edit.apply(fn)
        except ValueError as error:
            edit.cancel()
            self._refresh_key()
            self.message_label.setText(str(error))
            self.message_label.show()
            return False
        edit.commit()
        return True

    def _move_shown_key(self, text: str, frame: float | None, value: float | None) -> None:
        """Move the shown key to a typed frame or value (the keys re-sort by frame; the
        selection follows the moved key by the edit's record)."""
        if self._shown is None:
            return
        name, channel, index = self._shown
        track = self._track(name, channel)
        assert track is not None
        dframe = 0.0 if frame is None else frame - float(track.frames[index])
        dvalue = 0.0 if value is None else value - float(track.values[index])
        if abs(dframe) > _SAME_FRAME or dvalue != 0.0:
            self._live(text, lambda t: t.move_keys([index], dframe, dvalue))

    def _on_frame(self, frame: float) -> None:
        self._move_shown_key("Set key frame", frame, None)

    def _on_value(self, value: float) -> None:
        self._move_shown_key("Set key value", None, value)

    def _on_handle(self, side: str) -> None:
        if self._shown is None:
            return
        _, _, index = self._shown
        spins = (
            (self.left_frame_spin, self.left_value_spin)
            if side == "left"
            else (self.right_frame_spin, self.right_value_spin)
        )
        point = (spins[0].value(), spins[1].value())
        self._live(f"Set {side} handle", lambda t: t.set_handle(index, side, point))

    def _on_interpolation(self, row: int) -> None:
        selection = self._selection()
        if selection:
            self._document.set_interpolation(selection, INTERPOLATIONS[row])

    def _on_tangent(self, row: int) -> None:
        selection = self._selection()
        if selection:
            self._document.set_tangent(selection, TANGENT_MODES[row])

    # -- expression channels (issue 11 §2): the text with live errors ---------------------------

    def _make_expression_box(self) -> None:
        self._expression: tuple[str, str] | None = None
        self.expression_box = QGroupBox("Expression")
        column = QVBoxLayout(self.expression_box)
        self.expression_combo = QComboBox()
        self.expression_combo.setToolTip("The expression channel shown (of the selected object)")
        self.expression_edit = QLineEdit()
        self.expression_edit.setToolTip(
            "The channel's expression: frame, time, fps, other channels (ball.y, ball.world.x),\n"
            "+ - * / % **, comparisons, a if c else b, sin cos … noise. Enter applies "
            "(one undo step)."
        )
        self.expression_error = message_label()
        self.expression_hint = QLabel("Enter applies; Channel ▸ Convert to Keys bakes it.")
        self.expression_hint.setWordWrap(True)
        self.expression_hint.setStyleSheet(f"color: {theme.TEXT_DIM};")
        column.addWidget(self.expression_combo)
        column.addWidget(self.expression_edit)
        column.addWidget(self.expression_error)
        column.addWidget(self.expression_hint)
        self.expression_combo.activated.connect(self._on_expression_chosen)
        self.expression_edit.textEdited.connect(self._check_expression)
        self.expression_edit.returnPressed.connect(self.apply_expression)

    def shown_expression(self) -> tuple[str, str] | None:
        """(object, channel) of the expression channel the field edits, or None."""
        return self._expression

    def _expression_channels(self) -> list[tuple[str, str]]:
        obj = self._object(self._document.selected_object)
        return [] if obj is None else [(obj.name, c) for c in obj.expressions]

    def _refresh_expression(self) -> None:
        """Show the active channel's expression (or the selected object's first one)."""
        offered = self._expression_channels()
        active = self._document.active_channel
        if active is not None and active[1] in self._object(active[0]).expressions:
            shown: tuple[str, str] | None = active
            if active not in offered:
                offered.insert(0, active)
        else:
            shown = offered[0] if offered else None
        self._expression = shown
        with QSignalBlocker(self.expression_combo):
            self.expression_combo.clear()
            self.expression_combo.addItems([f"{obj}.{channel}" for obj, channel in offered])
            if shown is not None:
                self.expression_combo.setCurrentIndex(offered.index(shown))
        self.expression_box.setVisible(shown is not None)  # no room taken when there is none
        self._show_expression_error(None)
        if shown is None:
            self.expression_edit.clear()
            return
        text = self._object(shown[0]).expressions[shown[1]].text
        if self.expression_edit.text() != text:
            self.expression_edit.setText(text)

    def _on_expression_chosen(self, row: int) -> None:
        name, _, channel = self.expression_combo.itemText(row).rpartition(".")
        self._document.set_active_channel((name, channel))

    def _show_expression_error(self, text: str | None) -> None:
        self.expression_error.setText(text or "")
        self.expression_error.setVisible(bool(text))
        self.expression_edit.setStyleSheet(
            f"QLineEdit {{ border: 1px solid {theme.X_COLOR}; }}" if text else ""
        )

    def expression_problem(self, text: str) -> str | None:
        """What is wrong with text as an expression (``column C: reason``), None if it parses."""
        try:
            parse(text)
        except ExpressionError as error:
            return str(error)
        return None

    def _check_expression(self, text: str) -> None:
        self._show_expression_error(self.expression_problem(text))

    def apply_expression(self) -> bool:
        """Enter: set the shown channel's expression to the field's text (one undo step) if it
        is valid; an invalid one is never applied, its error stays shown."""
        if self._expression is None:
            return False
        text = self.expression_edit.text()
        problem = self.expression_problem(text)
        if problem is None:
            try:
                self._document.set_expression(*self._expression, text)
            except ValueError as error:  # what the scene refuses: unknown channel, cycle
                problem = re.sub(r"^object '[^']*': expressions\[[^\]]*\]: ", "", str(error))
        if problem is not None:
            self._show_expression_error(problem)
            return False
        self._show_expression_error(None)
        return True
