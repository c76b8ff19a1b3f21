"""The inspector's "Look" section: how the selected object is drawn (colour, model, size, and
whether its visible channel shows it at the current frame) and, for the camera, its lens (field
of view, the fov channel's zoom at the current frame, near and far clip). Each change is one
undo step through the Document; a refused value is said in the section and changes nothing."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QRegularExpression, QSignalBlocker
from PySide6.QtGui import QColor, QRegularExpressionValidator
from PySide6.QtWidgets import (
    QColorDialog,
    QComboBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QWidget,
)

from app.views.elided import message_label
from app.views.number_field import NumberField, inspector_field
from core.scene import FOV_CHANNEL, MODELS, VISIBLE_CHANNEL, Camera

if TYPE_CHECKING:
    from app.document import Document

__all__ = ["LookSection"]


def _spin(tooltip: str, low: float, high: float, decimals: int = 3) -> NumberField:
    return inspector_field(tooltip, decimals, (low, high), trim=True)


class LookSection(QGroupBox):
    """Colour, model, size and visibility of the selected object; a camera's lens."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__("Look", parent)
        self._document = document
        form = QFormLayout(self)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        self.colour_edit = QLineEdit()
        self.colour_edit.setValidator(
            QRegularExpressionValidator(QRegularExpression("#[0-9a-fA-F]{0,6}"))
        )
        self.colour_edit.setToolTip("The colour it is drawn in, #rrggbb (Enter applies)")
        self.colour_button = QPushButton()
        self.colour_button.setFixedWidth(28)
        self.colour_button.setToolTip("Choose the colour")
        colour_row = QWidget()
        row = QHBoxLayout(colour_row)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(self.colour_button)
        row.addWidget(self.colour_edit, 1)
        self.model_combo = QComboBox()
        self.model_combo.addItems(MODELS)
        self.model_combo.setToolTip("What it is drawn as in the viewport and renders")
        self.size_spin = _spin("The drawn model's size (moves nothing)", 0.001, 1e6)
        self.visible_label = QLabel()
        self.visible_label.setWordWrap(True)
        self.fov_spin = _spin(
            "The camera's field of view in degrees (a fov channel zooms)", 0.1, 179.9
        )
        self.zoom_label = QLabel()
        self.near_spin = _spin("Near clipping distance (scene units)", 0.001, 1e6, 4)
        self.far_spin = _spin("Far clipping distance (scene units; 0: none)", 0.0, 1e9)
        self.far_spin.setSpecialValueText("none")
        self.message_label = message_label()
        form.addRow("Colour", colour_row)
        form.addRow("Model", self.model_combo)
        form.addRow("Size", self.size_spin)
        form.addRow("Visible", self.visible_label)
        form.addRow("Fov", self.fov_spin)
        form.addRow("Zoom", self.zoom_label)
        form.addRow("Near", self.near_spin)
        form.addRow("Far", self.far_spin)
        form.addRow(self.message_label)
        self._form = form
        self._camera_rows = (self.fov_spin, self.zoom_label, self.near_spin, self.far_spin)
        self._camera_shown: bool | None = None

        self.colour_edit.editingFinished.connect(self._on_colour_text)
        self.colour_button.clicked.connect(self._choose_colour)
        self.model_combo.activated.connect(self._on_model)
        self.size_spin.valueChanged.connect(self._on_size)
        self.fov_spin.valueChanged.connect(self._on_fov)
        self.near_spin.valueChanged.connect(self._on_clip)
        self.far_spin.valueChanged.connect(self._on_clip)
        document.sceneReplaced.connect(self.refresh)
        document.selectionChanged.connect(self.refresh)
        document.changed.connect(self.refresh)
        document.currentFrameChanged.connect(self.refresh)
        self.refresh()

    def _object(self) -> Any:
        return self._document.active_node()

    def refresh(self, *_: Any) -> None:
        """Show the selected object's look (and the camera's lens) now."""
        obj = self._object()
        self.setEnabled(obj is not None)
        camera = isinstance(obj, Camera)
        if camera != self._camera_shown:  # (setting it again lays the inspector out again)
            self._camera_shown = camera
            for widget in self._camera_rows:
                self._form.setRowVisible(widget, camera)
            self._form.setRowVisible(self.model_combo, not camera)
        if obj is None:
            self.visible_label.setText("—")
            return
        blockers = [
            QSignalBlocker(w)
            for w in (self.colour_edit, self.model_combo, self.size_spin, *self._camera_rows)
        ]
        if self.colour_edit.text() != obj.colour:
            self.colour_edit.setText(obj.colour)
        sheet = f"background: {obj.colour};"
        if self.colour_button.styleSheet() != sheet:  # (a new sheet lays the inspector out)
            self.colour_button.setStyleSheet(sheet)
        self.model_combo.setCurrentText(obj.model)
        self.size_spin.setValue(obj.size)
        frame = self._document.current_frame
        keyed = VISIBLE_CHANNEL in obj.tracks or VISIBLE_CHANNEL in obj.expressions
        try:
            shown = bool(obj.visible(frame))
        except ValueError as error:  # an expression channel that cannot be evaluated now
            self.visible_label.setText(str(error))
        else:
            state = "shown" if shown else "hidden"
            how = f" at frame {frame:g} (its visible channel)" if keyed else " (no visible channel)"
            self.visible_label.setText(state + how)
        if camera:
            self.fov_spin.setValue(obj.fov)
            zoomed = FOV_CHANNEL in obj.tracks or FOV_CHANNEL in obj.expressions
            try:
                text = (
                    f"{obj.fov_at(frame):.4g}° at frame {frame:g}" if zoomed else "no fov channel"
                )
            except ValueError as error:
                text = str(error)
            self.zoom_label.setText(text)
            self.near_spin.setValue(obj.near)
            self.far_spin.setValue(0.0 if obj.far is None else obj.far)
        del blockers

    def _apply(self, edit: Any) -> None:
        """Run an edit of the Document; a refusal is shown and the fields go back."""
        try:
            edit()
        except ValueError as error:
            self.message_label.setText(str(error))
            self.message_label.show()
            self.refresh()
            return
        self.message_label.hide()

    def _on_colour_text(self) -> None:
        obj = self._object()
        text = self.colour_edit.text()
        if obj is not None and text.lower() != obj.colour:
            self._apply(lambda: self._document.set_look(obj.name, colour=text))

    def _choose_colour(self) -> None:
        obj = self._object()
        if obj is None:
            return
        chosen = QColorDialog.getColor(QColor(obj.colour), self, "Colour")
        if chosen.isValid() and chosen.name() != obj.colour:
            self._apply(lambda: self._document.set_look(obj.name, colour=chosen.name()))

    def _on_model(self, index: int) -> None:
        obj = self._object()
        model = self.model_combo.itemText(index)
        if obj is not None and model != obj.model:
            self._apply(lambda: self._document.set_look(obj.name, model=model))

    def _on_size(self, value: float) -> None:
        obj = self._object()
        if obj is not None and value != obj.size:
            self._apply(lambda: self._document.set_look(obj.name, size=value))

    def _on_fov(self, value: float) -> None:
        obj = self._object()
        if isinstance(obj, Camera) and value != obj.fov:
            self._apply(lambda: self._document.set_fov(value))

    def _on_clip(self, *_: Any) -> None:
        obj = self._object()
        if not isinstance(obj, Camera):
            return
        near = self.near_spin.value()
        far = self.far_spin.value() or None
        if (near, far) != (obj.near, obj.far):
            self._apply(lambda: self._document.set_camera_clip(near, far))
