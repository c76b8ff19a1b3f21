"""The motion panel (in the inspector): the selected object's timing and orientation, chosen and
set up without the file, each change one undo step through the Document.

Timing: a kind (every ease of ``core.timing``, the speed constraints "at rest at A, fastest at B,
stops at C", a distance-time track, position-time pairs) and its frames as numbers; choosing a
kind converts the timing (``core.timing.convert_timing``; speed constraints from the ease's
span), Apply (or Enter in a field) sets the typed frames, refused with the reason in red when
they cannot play. Orientation: a mode (fixed, keyed, Frenet, rotation-minimising, look-at), its
up vector (upright or leaning into turns), the look-at target picked from the scene's objects
(the list, or Pick and a click on the object in the viewport or the outliner), and a bank track
added with one button. ``add_motion_menu`` puts the same choices, drawing and
removing the path in the Object menu.

The rules (which fields a kind has, the timing or mode a choice makes) are the Qt-free functions
at the top; the widget only shows them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtGui import QActionGroup
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QGridLayout,
    QGroupBox,
    QLabel,
    QMenu,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from app.changes import DocumentChange
from app.views.ease_view.model import PRESET_TIPS, PRESETS
from app.views.elided import message_label
from app.views.number_field import NumberField, inspector_field
from core.orientation import (
    WORLD_UP,
    FixedOrientation,
    KeyedOrientation,
    LookAtOrientation,
    OrientationMode,
    PathOrientation,
)
from core.quaternion import Quaternion
from core.scene import BANK_CHANNEL
from core.timing import EaseTiming, PathMotion, convert_timing, preset_of, timing_span

if TYPE_CHECKING:
    from app.document import Document

__all__ = [
    "FIELD_LABELS",
    "ORIENTATION_LABELS",
    "TIMING_KINDS",
    "MotionPanel",
    "OrientationChoice",
    "add_motion_menu",
    "converted_timing",
    "orientation_for",
    "timing_fields",
    "timing_from_fields",
    "timing_kind",
]

SPEED_CONSTRAINTS = "speed_constraints"
TIMING_KINDS: dict[str, str] = {
    **{key: label for key, label in PRESETS.items() if key in ("linear", "sine")},
    "sine_cruise": PRESETS["sine_cruise"],
    "constant_acceleration": PRESETS["constant_acceleration"],
    SPEED_CONSTRAINTS: "Speed constraints",
    **{key: label for key, label in PRESETS.items() if key in ("track", "pairs", "pairs_smooth")},
}
"""Timing kind → the name the selector shows: ``core.timing.TIMING_PRESETS`` plus the speed
constraints (a constant-acceleration ease given by its rest, fastest and stop frames)."""
_TIPS = {
    **PRESET_TIPS,
    SPEED_CONSTRAINTS: "At rest at one frame, fastest at another, stopped at a third: constant "
    "acceleration, then deceleration",
}
FIELD_LABELS: dict[str, str] = {
    "start": "Start",
    "k1": "In until",
    "k2": "Out from",
    "t1": "Speed up to",
    "t2": "Slow from",
    "end": "End",
    "rest": "Rest at",
    "fastest": "Fastest at",
    "until": "Fastest until",
    "stop": "Stops at",
}
"""A timing field → its label; every field is a frame."""
_FIELD_TIPS: dict[str, str] = {
    "start": "the ease starts at",
    "k1": "the sine ease in lasts until",
    "k2": "the sine ease out starts at",
    "t1": "the object speeds up until",
    "t2": "the object slows down from",
    "end": "the ease ends at",
    "rest": "the object is at rest at",
    "fastest": "the object is fastest at",
    "until": "the object stays fastest until",
    "stop": "the object stops at",
}
_KIND_FIELDS: dict[str, tuple[str, ...]] = {
    "linear": ("start", "end"),
    "sine": ("start", "end"),
    "sine_cruise": ("start", "k1", "k2", "end"),
    "constant_acceleration": ("start", "t1", "t2", "end"),
    SPEED_CONSTRAINTS: ("rest", "fastest", "stop"),
}
ORIENTATION_LABELS: dict[str, str] = {
    "fixed": "Fixed",
    "keys": "Keyed",
    "frenet": "Frenet (along the path)",
    "rotation-minimizing": "Rotation-minimising",
    "look-at": "Look at",
}
"""Orientation mode (``core.orientation.ORIENTATION_MODES``) → the name the selector shows."""
_FIELD_LIMIT = 1e6
_SHOWN_PARTS = frozenset({"timing", "orientation", "channels"})
"""The parts of an object edit the panel shows (a path given or taken away changes the timing
too; a path point dragged changes nothing shown)."""


# --- the rules, Qt-free -----------------------------------------------------------------------


def timing_kind(timing: Any) -> str | None:
    """The ``TIMING_KINDS`` entry a timing is (None for a kind the panel does not know)."""
    if isinstance(timing, EaseTiming) and timing.speed_constraints is not None:
        return SPEED_CONSTRAINTS
    return preset_of(timing)


def timing_fields(timing: Any) -> dict[str, float]:
    """The frames a timing's kind is set up by (``FIELD_LABELS``), in order; none for a track
    or pairs (their keys and pair frames are dragged in the ease profile)."""
    kind = timing_kind(timing)
    if not isinstance(timing, EaseTiming) or kind is None:
        return {}
    if kind == SPEED_CONSTRAINTS:
        assert timing.speed_constraints is not None
        rest, (fastest, until), stop = timing.speed_constraints
        if until > fastest:  # fastest over a stretch (dragged apart in the ease profile)
            return {"rest": rest, "fastest": fastest, "until": until, "stop": stop}
        return {"rest": rest, "fastest": fastest, "stop": stop}
    out = {"start": timing.start}
    span = timing.end - timing.start
    for name, fraction in timing.params.items():
        out[name] = timing.start + fraction * span
    out["end"] = timing.end
    return out


def timing_from_fields(kind: str, fields: dict[str, float]) -> EaseTiming:
    """The timing of ``kind`` the typed frames make; ValueError (naming the field) if they
    cannot play (an end before its start, fractions out of order, fastest not inside)."""
    names = _KIND_FIELDS.get(kind)
    if names is None:
        raise ValueError(f"kind: a {kind} timing has no frames to type (drag its keys instead)")
    missing = [name for name in names if name not in fields]
    if missing:
        raise ValueError(f"{missing[0]}: the {kind} timing needs {', '.join(names)}")
    if kind == SPEED_CONSTRAINTS:
        fastest: float | tuple[float, float] = fields["fastest"]
        if "until" in fields and fields["until"] != fields["fastest"]:
            fastest = (fields["fastest"], fields["until"])
        return EaseTiming.from_speed_constraints(fields["rest"], fastest, fields["stop"])
    start, end = fields["start"], fields["end"]
    if not end > start:
        raise ValueError(f"end: the ease must end after it starts (start {start:g}, end {end:g})")
    inner = [name for name in names if name not in ("start", "end")]
    params = {name: (fields[name] - start) / (end - start) for name in inner}
    for name in inner:
        if not start <= fields[name] <= end:
            raise ValueError(
                f"{name}: {_FIELD_TIPS[name]} {fields[name]:g} is outside the ease "
                f"({start:g} … {end:g})"
            )
    return EaseTiming(kind, start, end, **params)


def converted_timing(motion: PathMotion, kind: str, scene_range: tuple[float, float]) -> Any:
    """The timing a choice of ``kind`` turns ``motion``'s into: ``convert_timing``, or for the
    speed constraints at rest at its start, fastest in the middle, stopped at its end."""
    if kind != SPEED_CONSTRAINTS:
        return convert_timing(motion, kind, scene_range)
    start, end = timing_span(motion.timing, scene_range)
    return EaseTiming.from_speed_constraints(start, 0.5 * (start + end), end)


@dataclass(frozen=True)
class OrientationChoice:
    """What the orientation controls say: the mode, keep upright, the look-at target."""

    mode: str
    upright: bool = False
    target: str | None = None


def orientation_for(
    choice: OrientationChoice, current: OrientationMode, frame: float, facing: Quaternion
) -> OrientationMode:
    """The orientation mode a choice makes; the bank of ``current`` is kept. ``facing`` is where
    the object faces now (relative to its parent): a fixed or keyed orientation starts there (a
    key at ``frame``). Upright: a path mode's up is world +y (else Frenet leans into turns and
    rotation-minimising starts from the Frenet normal)."""
    bank = current.bank
    up = WORLD_UP if choice.upright else None
    if choice.mode == "fixed":
        return FixedOrientation(facing, bank=bank)
    if choice.mode == "keys":
        return KeyedOrientation([frame], [facing], bank=bank)
    if choice.mode in PathOrientation.PATH_MODES:
        return PathOrientation(choice.mode, up=up, bank=bank)
    if choice.mode == "look-at":
        if not choice.target:
            raise ValueError("target: look-at needs an object to look at (pick one)")
        return LookAtOrientation(choice.target, bank=bank)
    raise ValueError(f"mode: expected one of {', '.join(ORIENTATION_LABELS)}, got {choice.mode!r}")


# --- the widget --------------------------------------------------------------------------------


def _frame_spin(tooltip: str) -> NumberField:
    return inspector_field(tooltip, 2, (-_FIELD_LIMIT, _FIELD_LIMIT), trim=True)


class MotionPanel(QWidget):
    """The selected object's timing and orientation controls (module doc)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        column = QVBoxLayout(self)
        column.setContentsMargins(0, 0, 0, 0)

        # -- timing ------------------------------------------------------------------------
        self.timing_box = QGroupBox("Timing")
        grid = QGridLayout(self.timing_box)
        self.timing_combo = QComboBox()
        for key, label in TIMING_KINDS.items():
            self.timing_combo.addItem(label, key)
            self.timing_combo.setItemData(
                self.timing_combo.count() - 1, _TIPS[key], Qt.ItemDataRole.ToolTipRole
            )
        self.timing_combo.setToolTip("How the object moves along its path (one undo step)")
        grid.addWidget(QLabel("Kind"), 0, 0, 1, 2)
        grid.addWidget(self.timing_combo, 1, 0, 1, 2)  # a row of its own: the name reads whole
        self.field_labels: dict[str, QLabel] = {}
        self.field_spins: dict[str, NumberField] = {}
        for row, (name, label) in enumerate(FIELD_LABELS.items(), start=2):
            self.field_labels[name] = QLabel(label)
            tip = _FIELD_TIPS[name].capitalize()
            spin = _frame_spin(f"{tip} this frame (Enter or Apply sets the timing)")
            spin.lineEdit().returnPressed.connect(self.apply_timing)
            self.field_spins[name] = spin
            grid.addWidget(self.field_labels[name], row, 0)
            grid.addWidget(spin, row, 1)
        self.apply_button = QPushButton("Apply")
        self.apply_button.setToolTip("Set the timing to the frames typed (one undo step)")
        self.apply_button.clicked.connect(self.apply_timing)
        grid.addWidget(self.apply_button, len(FIELD_LABELS) + 2, 0, 1, 2)
        self.timing_note = QLabel()
        self.timing_note.setWordWrap(True)
        grid.addWidget(self.timing_note, len(FIELD_LABELS) + 3, 0, 1, 2)
        grid.setColumnStretch(1, 1)
        column.addWidget(self.timing_box)

        # -- orientation -------------------------------------------------------------------
        self.orientation_box = QGroupBox("Orientation")
        form = QGridLayout(self.orientation_box)
        self.orientation_combo = QComboBox()
        for key, label in ORIENTATION_LABELS.items():
            self.orientation_combo.addItem(label, key)
        self.orientation_combo.setToolTip("How the object is turned (one undo step)")
        self.upright_box = QCheckBox("Upright")
        self.upright_box.setToolTip(
            "On: the object's up stays as near world +y as the path allows (yaw and pitch only);"
            " off: Frenet leans into turns, rotation-minimising starts from the curvature"
        )
        self.target_label = QLabel("Target")
        self.target_combo = QComboBox()
        self.target_combo.setToolTip("The object looked at (its world position at every frame)")
        self.pick_button = QPushButton("Pick")
        self.pick_button.setCheckable(True)
        self.pick_button.setToolTip(
            "Click the object to look at in the viewport (or the outliner); Pick again cancels"
        )
        self._picking_for: str | None = None  # the object whose target a click picks
        self._dirty = True
        self._restoring = False
        self.bank_button = QPushButton("Add bank track")
        self.bank_button.setToolTip(
            "A bank channel (degrees about the forward axis), keyed 0 at the current frame: "
            "key it in the graph editor"
        )
        self.bank_label = QLabel()
        self.bank_label.setWordWrap(True)
        form.addWidget(QLabel("Mode"), 0, 0, 1, 2)
        form.addWidget(self.orientation_combo, 1, 0, 1, 2)  # a row of its own, as the kind's
        form.addWidget(self.upright_box, 2, 1)
        form.addWidget(self.target_label, 3, 0)
        form.addWidget(self.target_combo, 3, 1)
        form.addWidget(self.pick_button, 4, 1)
        form.addWidget(self.bank_button, 5, 0, 1, 2)
        form.addWidget(self.bank_label, 6, 0, 1, 2)
        form.setColumnStretch(1, 1)
        column.addWidget(self.orientation_box)

        self.message_label = message_label()
        column.addWidget(self.message_label)
        column.addStretch(1)
        for box in (self.timing_combo, self.orientation_combo, self.target_combo):
            # A long name must not widen the inspector's dock: the open list shows it whole.
            box.setSizeAdjustPolicy(
                QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon
            )
            box.setMinimumContentsLength(5)

        self.timing_combo.activated.connect(self._on_timing_kind)
        self.orientation_combo.activated.connect(self._on_orientation)
        self.upright_box.clicked.connect(lambda _checked: self._on_orientation())
        self.target_combo.activated.connect(lambda _index: self._on_orientation())
        self.bank_button.clicked.connect(self.add_bank_track)
        self.pick_button.toggled.connect(self._on_pick_toggled)
        document.sceneReplaced.connect(self._on_scene_replaced)
        document.selectionChanged.connect(self._on_selection)
        document.changed.connect(self._on_change)
        self.refresh()

    # -- what is shown ---------------------------------------------------------------------------

    def _object(self) -> Any:
        return self._document.active_node()

    def _on_change(self, change: DocumentChange) -> None:
        """Follow the edits of the selected object that change what is shown (a drag step of a
        key or a path point repaints nothing here unless its timing or orientation moved)."""
        name = self._document.selected_object
        parts = frozenset() if name is None else change.parts(name)
        if change.structure is not None or parts & _SHOWN_PARTS:
            self.refresh()

    def showEvent(self, event: Any) -> None:
        """Catch up with changes made while hidden."""
        super().showEvent(event)
        if self._dirty:
            self.refresh()

    def refresh(self) -> None:
        """Show the selected object's timing and orientation (nothing to set without one); while
        hidden, only note that it must (``showEvent`` catches up)."""
        if not self.isVisible():
            self._dirty = True
            return
        self._dirty = False
        obj = self._object()
        self.setEnabled(obj is not None)
        motion = None if obj is None else obj.position
        self._show_timing(motion if isinstance(motion, PathMotion) else None)
        self._show_orientation(obj)

    def _show_timing(self, motion: PathMotion | None) -> None:
        self.timing_box.setEnabled(motion is not None)
        kind = None if motion is None else timing_kind(motion.timing)
        with QSignalBlocker(self.timing_combo):
            self.timing_combo.setCurrentIndex(
                -1 if kind is None else self.timing_combo.findData(kind)
            )
        fields = {} if motion is None else timing_fields(motion.timing)
        shown = tuple(fields) if kind == SPEED_CONSTRAINTS else _KIND_FIELDS.get(kind or "", ())
        for name, spin in self.field_spins.items():
            visible = name in shown
            spin.setVisible(visible)
            self.field_labels[name].setVisible(visible)
            if visible and name in fields:
                with QSignalBlocker(spin):
                    spin.setValue(float(fields[name]))
        self.apply_button.setVisible(bool(shown))
        if motion is None:
            note = "No path: draw one in the path view (Object → Motion → Draw Path)."
        elif not shown:
            note = "Drag its keys or pair frames in the ease profile."
        else:
            note = ""
        self.timing_note.setText(note)
        self.timing_note.setVisible(bool(note))

    def _show_orientation(self, obj: Any) -> None:
        mode = None if obj is None else obj.orientation
        with QSignalBlocker(self.orientation_combo):
            index = -1 if mode is None else self.orientation_combo.findData(mode.mode)
            self.orientation_combo.setCurrentIndex(index)
        name = None if mode is None else mode.mode
        with QSignalBlocker(self.upright_box):
            self.upright_box.setChecked(getattr(mode, "up", None) is not None)
        self.upright_box.setVisible(name in PathOrientation.PATH_MODES)
        others = [] if obj is None else [n.name for n in self._document.scene.nodes()]
        target = getattr(mode, "target", None)
        with QSignalBlocker(self.target_combo):
            self.target_combo.clear()
            for other in others:
                if obj is None or other != obj.name:
                    self.target_combo.addItem(other, other)
            if name == "look-at" and not isinstance(target, str) and target is not None:
                point = ", ".join(f"{v:g}" for v in np.asarray(target))
                self.target_combo.addItem(f"point ({point})", None)
            found = self.target_combo.findData(target) if isinstance(target, str) else -1
            self.target_combo.setCurrentIndex(
                found if found >= 0 else self.target_combo.count() - 1
            )
        for widget in (self.target_label, self.target_combo, self.pick_button):
            widget.setVisible(name == "look-at")
        has_bank = obj is not None and (
            BANK_CHANNEL in obj.channels or getattr(mode, "bank", None) is not None
        )
        self.bank_button.setEnabled(obj is not None and not has_bank)
        self.bank_label.setText("Bank: keyed (graph editor, channel “bank”)" if has_bank else "")
        self.bank_label.setVisible(has_bank)

    def _say(self, message: str) -> None:
        self.message_label.setText(message)
        self.message_label.setVisible(bool(message))

    # -- edits -----------------------------------------------------------------------------------

    def choose_timing(self, kind: str) -> None:
        """Convert the selected object's timing to ``kind`` (``TIMING_KINDS``): one undo step."""
        obj = self._object()
        motion = None if obj is None else obj.position
        if not isinstance(motion, PathMotion):
            self._say("The object has no path to time: draw one first")
            return
        if kind == timing_kind(motion.timing):
            return
        try:
            timing = converted_timing(motion, kind, self._document.scene.frame_range)
            self._document.set_timing(obj.name, timing)
        except ValueError as error:
            self._say(str(error))
            self.refresh()
            return
        self._say("")

    def apply_timing(self) -> None:
        """Set the timing to the frames typed for the shown kind (Apply, Enter): one undo step,
        or the reason it cannot play (the fields keep what was typed)."""
        obj = self._object()
        kind = self.timing_combo.currentData()
        if obj is None or not isinstance(obj.position, PathMotion) or kind is None:
            return
        names = [name for name, spin in self.field_spins.items() if spin.isVisibleTo(self)]
        taken = [self.field_spins[name].take_text() for name in names]  # each, even after a no
        if not all(taken):
            return  # a field refused its text and shows why (Enter comes before its own take)
        fields = {name: self.field_spins[name].value() for name in names}
        try:
            timing = timing_from_fields(str(kind), fields)
        except ValueError as error:
            self._say(str(error))
            return
        self._say("")
        if timing != obj.position.timing or timing_kind(obj.position.timing) != kind:
            self._document.set_timing(obj.name, timing)

    def choice(self) -> OrientationChoice:
        """What the orientation controls say now."""
        mode = self.orientation_combo.currentData()
        target = self.target_combo.currentData()
        return OrientationChoice(
            str(mode) if mode is not None else "fixed",
            self.upright_box.isChecked(),
            target if isinstance(target, str) else None,
        )

    def choose_orientation(self, choice: OrientationChoice) -> None:
        """Give the selected object the orientation the choice makes: one undo step."""
        obj = self._object()
        if obj is None:
            return
        frame = self._document.current_frame
        if choice.mode == "look-at" and choice.target is None and self.target_combo.count():
            first = self.target_combo.itemData(0)  # the first other object in the list
            choice = OrientationChoice("look-at", choice.upright, first)
        try:
            mode = orientation_for(choice, obj.orientation, frame, self._facing(obj.name))
            if mode != obj.orientation:
                self._document.set_orientation(obj.name, mode)
        except ValueError as error:
            self._say(str(error))
            self.refresh()
            return
        self._say("")

    def _facing(self, name: str) -> Quaternion:
        """Where the object faces now: its world orientation at the current frame when it has no
        parent (a parent's space would need its inverse: then the identity)."""
        obj = self._document.scene_object(name)
        if obj.parent is not None or not obj.parent_offset.is_identity:
            return Quaternion.identity()
        try:
            _, q = self._document.world_poses()[name]
        except ValueError:
            return Quaternion.identity()
        return q if isinstance(q, Quaternion) else Quaternion.from_array(q)

    # -- picking the look-at target with a click --------------------------------------------

    @property
    def picking(self) -> bool:
        """Whether the next object selected (a click in the viewport) becomes the target."""
        return self._picking_for is not None

    def start_picking(self) -> None:
        """Let the next click on an object make it the selected object's look-at target."""
        name = self._document.selected_object
        if name is None:
            return
        self._picking_for = name
        with QSignalBlocker(self.pick_button):
            self.pick_button.setChecked(True)
        self.pick_button.setText("Click an object…")
        self._say("")

    def stop_picking(self) -> None:
        """Pick nothing (Pick again, another scene)."""
        self._picking_for = None
        with QSignalBlocker(self.pick_button):
            self.pick_button.setChecked(False)
        self.pick_button.setText("Pick")

    def _on_pick_toggled(self, checked: bool) -> None:
        if checked:
            self.start_picking()
            if not self.picking:
                self.stop_picking()
        else:
            self.stop_picking()

    def _on_scene_replaced(self) -> None:
        self.stop_picking()
        self.refresh()

    def _on_selection(self) -> None:
        if self._restoring:
            return
        looker = self._picking_for
        picked = self._document.selected_object
        if looker is None or picked == looker:
            self.refresh()
            return
        self.stop_picking()
        self._restoring = True
        try:
            self._document.set_selected_object(looker)  # the looker stays the one shown
        finally:
            self._restoring = False
        if picked is not None:  # a click on empty space only cancels
            self.choose_orientation(OrientationChoice("look-at", target=picked))
        self.refresh()

    def add_bank_track(self) -> None:
        """Give the selected object a bank track (``Document.add_bank_track``): one undo step."""
        obj = self._object()
        if obj is None:
            return
        try:
            self._document.add_bank_track(obj.name)
        except ValueError as error:
            self._say(str(error))
            return
        self._say("")

    def _on_timing_kind(self, index: int) -> None:
        self.choose_timing(str(self.timing_combo.itemData(index)))

    def _on_orientation(self, _index: int | None = None) -> None:
        self.choose_orientation(self.choice())


def add_motion_menu(window: Any, menu: QMenu) -> QMenu:
    """Object → Motion: draw and remove the path, its kind, the timing kinds, the orientation
    modes and the bank track, doing what the path view and the motion panel do."""
    from app.views.path_view.gestures import PATH_KIND_LABELS

    motion = menu.addMenu("&Motion")
    motion.setToolTipsVisible(True)

    def path_view() -> Any:
        return window.views.get("path_view")

    def panel() -> MotionPanel | None:
        inspector = window.views.get("inspector")
        found = getattr(inspector, "motion_panel", None)
        return found if isinstance(found, MotionPanel) else None

    def draw() -> None:
        view = path_view()
        if view is not None:
            dock = getattr(window, "docks", {}).get("path_view")
            if dock is not None:
                dock.show()
                dock.raise_()
            view.start_drawing()

    def remove() -> None:
        view = path_view()
        if view is not None:
            view.remove_path()

    draw_action = motion.addAction("&Draw Path")
    draw_action.setObjectName("draw_path")
    draw_action.setToolTip("Click points in the path view; Enter or a double-click ends")
    draw_action.triggered.connect(draw)
    remove_action = motion.addAction("&Remove Path")
    remove_action.setObjectName("remove_path")
    remove_action.setToolTip("The object keeps its position now, keyed on x, y, z")
    remove_action.triggered.connect(remove)

    def set_kind(key: str) -> None:
        view = path_view()
        if view is not None:
            view.set_path_kind(key)

    def set_timing(key: str) -> None:
        found = panel()
        if found is not None:
            found.choose_timing(key)

    def set_orientation(key: str) -> None:
        found = panel()
        if found is not None:
            found.choose_orientation(OrientationChoice(key, found.upright_box.isChecked()))

    def add_bank() -> None:
        found = panel()
        if found is not None:
            found.add_bank_track()

    kinds = motion.addMenu("Path &Kind")
    for key, label in PATH_KIND_LABELS.items():
        action = kinds.addAction(label)
        action.triggered.connect(lambda _checked=False, key=key: set_kind(key))
    timings = motion.addMenu("&Timing")
    timings.setToolTipsVisible(True)
    group = QActionGroup(timings)
    for key, label in TIMING_KINDS.items():
        action = timings.addAction(label)
        action.setToolTip(_TIPS[key])
        action.setCheckable(True)
        action.setData(key)
        group.addAction(action)
        action.triggered.connect(lambda _checked=False, key=key: set_timing(key))
    orientations = motion.addMenu("&Orientation")
    for key, label in ORIENTATION_LABELS.items():
        action = orientations.addAction(label)
        action.triggered.connect(lambda _checked=False, key=key: set_orientation(key))
    bank_action = motion.addAction("Add &Bank Track")
    bank_action.setObjectName("add_bank_track")
    bank_action.triggered.connect(add_bank)

    def refresh() -> None:
        view = path_view()
        has_path = bool(view is not None and view.has_path())
        remove_action.setEnabled(has_path)
        kinds.setEnabled(has_path)
        timings.setEnabled(has_path)
        found = panel()
        current = None if found is None else found.timing_combo.currentData()
        for action in group.actions():
            action.setChecked(action.data() == current)
        draw_action.setEnabled(bool(view is not None and view.can_draw()))

    motion.aboutToShow.connect(refresh)
    return motion
