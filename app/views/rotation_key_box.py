"""The inspector's Rotation section: the selected rotation key of a keyed orientation as Euler
angles in degrees, to read and to type (issue 10 §1).

Shown while the selected object's orientation is keyed. The order (XYZ … ZYX) is the object's
Euler order (the Document's view state; the graph editor's curves read the same), the angles are
what the curves show at the key (filtered, so continuous from the first key), and Enter in a
field rebuilds the key's quaternion from the three angles and its frame: one undo step through
``Document.set_rotation_key``. A refused value (a frame past a neighbouring key) is said in red
and changes nothing.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import (
    QComboBox,
    QFormLayout,
    QGroupBox,
    QLabel,
    QWidget,
)

from app.changes import DocumentChange
from app.document import Document
from app.views.elided import message_label
from app.views.number_field import NumberField, inspector_field
from core.euler import EULER_ORDERS

__all__ = ["RotationKeyBox"]

_LIMIT = 1e6


def _degrees(tooltip: str) -> NumberField:
    return inspector_field(tooltip, 3, (-_LIMIT, _LIMIT), trim=True)


class RotationKeyBox(QGroupBox):
    """The selected rotation key's frame and Euler angles, and the object's Euler order."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__("Rotation key", parent)
        self._document = document
        self._obj: str | None = None
        self._index: int | None = None
        form = QFormLayout(self)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        self.key_label = QLabel()
        self.key_label.setWordWrap(True)
        self.order_combo = QComboBox()
        self.order_combo.addItems([order.upper() for order in EULER_ORDERS])
        self.order_combo.setToolTip(
            "Euler order the keys are read and typed in (the first axis turns first); the keys "
            "stay quaternions, so changing it changes no key"
        )
        self.frame_spin = _degrees("The rotation key's frame (Enter applies; one undo step)")
        self.angle_spins = tuple(
            _degrees(f"Rotation about {axis} in degrees (Enter applies; one undo step)")
            for axis in "XYZ"
        )
        self.message_label = message_label()
        form.addRow(self.key_label)
        form.addRow("Order", self.order_combo)
        form.addRow("Frame", self.frame_spin)
        for axis, spin in zip("XYZ", self.angle_spins, strict=True):
            form.addRow(f"{axis} °", spin)
        form.addRow(self.message_label)

        self.order_combo.activated.connect(self._on_order)
        self.frame_spin.valueChanged.connect(self._apply)
        for spin in self.angle_spins:
            spin.valueChanged.connect(self._apply)
        document.sceneReplaced.connect(self.refresh)
        document.selectionChanged.connect(self.refresh)
        document.rotationViewChanged.connect(self.refresh)
        document.changed.connect(self._on_change)
        self.refresh()

    @property
    def shown_key(self) -> tuple[str, int] | None:
        """(object, key index) of the rotation key shown and edited, or None."""
        return None if self._obj is None or self._index is None else (self._obj, self._index)

    def angles(self) -> tuple[float, float, float]:
        """The three angles in the fields (x, y, z degrees)."""
        x, y, z = (float(spin.value()) for spin in self.angle_spins)
        return x, y, z

    def _on_change(self, change: DocumentChange) -> None:
        if self._obj is not None and change.parts(self._obj) - {"keys"}:
            self.refresh()

    def refresh(self) -> None:
        """Show the selected object's selected rotation key (hidden without a keyed rotation)."""
        document = self._document
        name = document.selected_object
        mode = None if name is None else document.keyed_orientation(name)
        if mode is None:
            self.hide()
        elif self.parentWidget() is not None:  # (a parentless widget shown is a window)
            self.show()
        self.message_label.hide()
        if name is None or mode is None:
            self._obj = self._index = None
            return
        chosen = document.selected_rotation_key
        self._obj = name
        self._index = chosen[1] if chosen is not None and chosen[0] == name else None
        order = document.euler_order(name)
        with QSignalBlocker(self.order_combo):
            self.order_combo.setCurrentIndex(EULER_ORDERS.index(order))
        inputs: tuple[Any, ...] = (self.frame_spin, *self.angle_spins)
        for widget in inputs:
            widget.setEnabled(self._index is not None)
        if self._index is None:
            count = mode.frames.shape[0]
            self.key_label.setText(
                f"{name}: {count} rotation key{'' if count == 1 else 's'} "
                "(click a diamond on a rotation curve in the graph editor)"
            )
            return
        index = self._index
        angles = np.asarray(document.rotation_key_angles(name, index))
        self.key_label.setText(
            f"{name} · key {index + 1} of {mode.frames.shape[0]} (degrees, {order.upper()})"
        )
        values = (float(mode.frames[index]), *(float(a) for a in angles))
        for widget, value in zip(inputs, values, strict=True):
            with QSignalBlocker(widget):
                widget.setValue(value)

    def _on_order(self, row: int) -> None:
        if self._obj is not None:
            self._document.set_euler_order(self._obj, EULER_ORDERS[row])

    def _apply(self, _value: float = 0.0) -> None:
        """Enter in a field: the key becomes the rotation of the three angles at the frame."""
        if self._obj is None or self._index is None:
            return
        try:
            self._document.set_rotation_key(
                self._obj, self._index, self.angles(), float(self.frame_spin.value())
            )
        except ValueError as error:
            self.refresh()
            self.message_label.setText(str(error))
            self.message_label.show()
