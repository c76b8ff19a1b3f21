"""File → Export glTF… and File → Import glTF…: the command line's ``export`` and ``import`` in the
editor, with the same reports.

``ExportDialog`` takes the file (.glb or .gltf), the sampling and the tolerances, exports the
document's scene with ``core.gltf.export_scene`` and shows the fidelity table ``inbetweener export``
prints (per animated channel: sampler, keys, largest deviation measured on the file). The scene is
not changed. ``ImportDialog`` takes a .glb/.gltf file and the fps, reads it with
``core.gltf.import_gltf`` and, asked first about unsaved changes, replaces the document's scene by
it (untitled: saving asks for a scene file); what the file held that a scene cannot is listed. A bad
file is refused naming its JSON path and the document stays as it was.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QFontDatabase, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLineEdit,
    QMenu,
    QPlainTextEdit,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from app.describe import describe_export, describe_import

__all__ = ["ExportDialog", "ImportDialog", "add_gltf_actions"]

_FILTER = "glTF 2.0 (*.glb *.gltf)"


def _path_row(dialog: QDialog, save: bool) -> tuple[QLineEdit, QWidget]:
    field = QLineEdit(dialog)
    field.setPlaceholderText("scene.glb" if save else "model.glb")
    browse = QPushButton("Browse…", dialog)

    def choose() -> None:
        if save:
            chosen, _ = QFileDialog.getSaveFileName(dialog, "Export glTF", field.text(), _FILTER)
        else:
            chosen, _ = QFileDialog.getOpenFileName(dialog, "Import glTF", field.text(), _FILTER)
        if chosen:
            field.setText(chosen)

    browse.clicked.connect(choose)
    row = QWidget(dialog)
    layout = QHBoxLayout(row)
    layout.setContentsMargins(0, 0, 0, 0)
    layout.addWidget(field, 1)
    layout.addWidget(browse)
    return field, row


def _report_box(dialog: QDialog) -> QPlainTextEdit:
    box = QPlainTextEdit(dialog)
    box.setReadOnly(True)
    box.setLineWrapMode(QPlainTextEdit.LineWrapMode.NoWrap)
    box.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
    box.setMinimumSize(640, 220)
    box.setPlaceholderText("The report appears here.")
    return box


def _lay_out(
    dialog: QDialog, rows: list[tuple[str, QWidget]], action: str
) -> tuple[QPlainTextEdit, QPushButton]:
    """The dialogs' shape: the fields, the report under them, Close and the action's button."""
    form = QFormLayout()
    for label, widget in rows:
        form.addRow(label, widget)
    report = _report_box(dialog)
    buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, dialog)
    button = buttons.addButton(action, QDialogButtonBox.ButtonRole.ApplyRole)
    buttons.rejected.connect(dialog.reject)
    layout = QVBoxLayout(dialog)
    layout.addLayout(form)
    layout.addWidget(report, 1)
    layout.addWidget(buttons)
    return report, button


class ExportDialog(QDialog):
    """Export the document's scene as glTF 2.0 and show what ``inbetweener export`` prints."""

    def __init__(self, document: Any, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Export glTF")
        self._document = document
        self.path_field, path_row = _path_row(self, save=True)
        self.sampling = QComboBox(self)
        self.sampling.addItems(["auto", "linear", "cubic"])
        self.sampling.setToolTip(
            "auto: CUBICSPLINE where exact, else LINEAR keys within tolerance; linear is the safe "
            "choice for Blender (its importer replaces CUBICSPLINE tangents by auto handles)"
        )
        self.tolerance = QDoubleSpinBox(self)
        self.tolerance.setDecimals(8)
        self.tolerance.setRange(1e-8, 1e3)
        self.tolerance.setValue(1e-4)
        self.tolerance.setSuffix(" units")
        self.rotation_tolerance = QDoubleSpinBox(self)
        self.rotation_tolerance.setDecimals(6)
        self.rotation_tolerance.setRange(1e-6, 90.0)
        self.rotation_tolerance.setValue(0.01)
        self.rotation_tolerance.setSuffix("°")
        rows = [
            ("File", path_row),
            ("Sampling", self.sampling),
            ("Tolerance", self.tolerance),
            ("Rotation tolerance", self.rotation_tolerance),
        ]
        self.report, self.export_button = _lay_out(self, rows, "Export")
        self.export_button.clicked.connect(self.export)

    def export(self) -> bool:
        """Export to the file named in the dialog; True when written (the report shows the
        fidelity table), False with the reason in the report otherwise."""
        from core.gltf import export_scene
        from core.gltf.export import write_export

        text = self.path_field.text().strip()
        if not text:
            self.report.setPlainText("Choose a file to export to (.glb or .gltf).")
            return False
        path = Path(text)
        if path.suffix.lower() not in (".glb", ".gltf"):
            self.report.setPlainText(f"{path.name}: expected a .glb or .gltf file name")
            return False
        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            export = export_scene(
                self._document.scene,
                sampling=self.sampling.currentText(),
                tolerance=self.tolerance.value(),
                rotation_tolerance=self.rotation_tolerance.value(),
            )
            write_export(export, path)
        except (OSError, ValueError) as error:
            self.report.setPlainText(f"{path}: cannot export: {error}")
            return False
        finally:
            QApplication.restoreOverrideCursor()
        self.report.setPlainText(describe_export(export, str(path)))
        return True


class ImportDialog(QDialog):
    """Read a glTF 2.0 file into a new scene of the document (after asking about unsaved
    changes) and show what ``inbetweener import`` prints."""

    def __init__(self, window: Any, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Import glTF")
        self._window = window
        self.path_field, path_row = _path_row(self, save=False)
        self.fps = QDoubleSpinBox(self)
        self.fps.setRange(0.01, 1000.0)
        self.fps.setValue(24.0)
        self.fps.setToolTip("frame = glTF time × fps")
        rows = [("File", path_row), ("Frames per second", self.fps)]
        self.report, self.import_button = _lay_out(self, rows, "Import")
        self.import_button.clicked.connect(lambda: self.import_file())

    def import_file(self, *, ask: bool = True) -> bool:
        """Import the file named in the dialog; True when the document holds it. A bad file is
        refused with its JSON path in the report, the document unchanged."""
        from core.gltf import GltfError, import_gltf

        text = self.path_field.text().strip()
        if not text:
            self.report.setPlainText("Choose a .glb or .gltf file to import.")
            return False
        path = Path(text)
        try:
            scene, report = import_gltf(path, fps=self.fps.value())
        except GltfError as error:
            where = f"{error.path}: " if error.path else ""
            self.report.setPlainText(f"{path}: {where}{error.reason}")
            return False
        except (OSError, ValueError) as error:
            self.report.setPlainText(f"{path}: cannot import: {error}")
            return False
        if ask and not self._window.confirm_discard("importing a glTF file"):
            return False
        self._window.show_imported(scene, path.stem)
        self.report.setPlainText(describe_import(report, str(path)))
        return True


def add_gltf_actions(window: Any, menu: QMenu) -> tuple[QAction, QAction]:
    """File → Export glTF… (objectName "export_gltf", Ctrl+Shift+E) and File → Import glTF…
    ("import_gltf", Ctrl+Shift+I), added to menu."""
    export_action = QAction("&Export glTF…", window)
    export_action.setObjectName("export_gltf")
    export_action.setShortcut(QKeySequence("Ctrl+Shift+E"))
    export_action.setToolTip("Write the scene as glTF 2.0 (.glb or .gltf) with its fidelity table")
    import_action = QAction("&Import glTF…", window)
    import_action.setObjectName("import_gltf")
    import_action.setShortcut(QKeySequence("Ctrl+Shift+I"))
    import_action.setToolTip("Read a glTF 2.0 file as a new scene")

    def open_export() -> None:
        window.gltf_dialog = ExportDialog(window.document, window)
        window.gltf_dialog.show()

    def open_import() -> None:
        window.gltf_dialog = ImportDialog(window, window)
        window.gltf_dialog.show()

    export_action.triggered.connect(open_export)
    import_action.triggered.connect(open_import)
    menu.addAction(export_action)
    menu.addAction(import_action)
    return export_action, import_action
