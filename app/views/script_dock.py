"""The Script dock: open a Python script (the program's animation language, docs/scripting.md)
and run it on the current scene with a click — never otherwise.

A run is ``Document.run_script`` (``inbetweener run``'s runner, on a copy of the scene): what the
script leaves in ``scene`` becomes the scene as one undo step, and a script that raises, exits
with an error or leaves a scene that is not valid leaves the document as it was. What the script
prints (stdout and stderr) is shown below it, then its traceback (with the script's own file and
line) or the problems of its result. The file is read again at each run, so an edit in another
editor is what the next click runs; the text shown is the file as last opened or run.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont, QFontDatabase
from PySide6.QtWidgets import (
    QFileDialog,
    QHBoxLayout,
    QLabel,
    QLayout,
    QPlainTextEdit,
    QPushButton,
    QSizePolicy,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from app import theme

if TYPE_CHECKING:
    from app.document import Document

__all__ = ["ScriptDock"]

_MAX_OUTPUT = 200_000  # characters of output kept (a script printing in a loop stays readable)


def _fixed_font() -> QFont:
    return QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont)


class ScriptDock(QWidget):
    """Open a script, see it, run it on the scene (one undo step), read its output and errors."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._path: Path | None = None
        self.open_button = QPushButton("Open…")
        self.open_button.setToolTip("Choose a Python script to run on the scene")
        self.open_button.clicked.connect(self._choose)
        self.run_button = QPushButton("Run")
        self.run_button.setToolTip(
            "Run the script on the current scene: what it leaves is one undo step"
        )
        self.run_button.setEnabled(False)
        self.run_button.clicked.connect(self.run)
        self.path_label = QLabel("No script")
        self.path_label.setStyleSheet(f"color: {theme.TEXT_DIM};")
        self.path_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        # Texts never resize the dock (a floating dock would jump at each message).
        self.path_label.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.source = QPlainTextEdit()
        self.source.setReadOnly(True)
        self.source.setFont(_fixed_font())
        self.source.setPlaceholderText("Open a script to see it here; it runs only on Run.")
        self.source.setLineWrapMode(QPlainTextEdit.LineWrapMode.NoWrap)
        self.output = QPlainTextEdit()
        self.output.setReadOnly(True)
        self.output.setFont(_fixed_font())
        self.output.setPlaceholderText("The script's output and errors")
        self.status = QLabel("")
        self.status.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)

        buttons = QHBoxLayout()
        buttons.addWidget(self.open_button)
        buttons.addWidget(self.run_button)
        buttons.addStretch(1)
        split = QSplitter(Qt.Orientation.Vertical)
        split.addWidget(self.source)
        split.addWidget(self.output)
        split.setStretchFactor(0, 3)
        split.setStretchFactor(1, 2)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)  # the dock sizes it
        layout.addLayout(buttons)
        layout.addWidget(self.path_label)  # a row of its own: the dock is often narrow
        layout.addWidget(split, 1)
        layout.addWidget(self.status)

    @property
    def script_path(self) -> Path | None:
        """The script the Run button runs, or None."""
        return self._path

    def _choose(self) -> None:
        start = "" if self._path is None else str(self._path.parent)
        name, _ = QFileDialog.getOpenFileName(
            self, "Open Script", start, "Python scripts (*.py);;All files (*)"
        )
        if name:
            self.open_script(name)

    def open_script(self, path: str | Path) -> bool:
        """Show the script at path and make it the one Run runs (nothing is run); an unreadable
        file is said in the status line and the previous script is kept."""
        target = Path(path)
        try:
            text = target.read_text("utf-8")
        except (OSError, UnicodeDecodeError) as error:
            self._say(f"Cannot open {target.name}: {error}", error=True)
            return False
        self._path = target
        self.source.setPlainText(text)
        self.path_label.setText(target.name)
        self.path_label.setToolTip(str(target))
        self.run_button.setEnabled(True)
        self._say(f"{target.name} is ready: Run runs it on the current scene")
        return True

    def run(self) -> bool:
        """Run the script on the current scene (the Run button): its output and any error are
        shown; returns whether the scene changed (a failure changes nothing)."""
        from app.scripting import ScriptError

        path = self._path
        if path is None:
            return False
        with contextlib.suppress(OSError, UnicodeDecodeError):
            self.source.setPlainText(path.read_text("utf-8"))
        captured = io.StringIO()
        failure = None
        changed = False
        try:
            with contextlib.redirect_stdout(captured), contextlib.redirect_stderr(captured):
                changed = self._document.run_script(path)
        except ScriptError as error:
            failure = "".join(error.lines)
        except (OSError, ValueError) as error:
            failure = f"{error}\n"
        printed = captured.getvalue()
        if failure is not None:
            self._show(printed + failure)
            self._say(f"{path.name} failed: the scene is unchanged", error=True)
            return False
        self._show(printed)
        if changed:
            self._say(f"Ran {path.name}: one undo step (Edit → Undo puts the scene back)")
        else:
            self._say(f"Ran {path.name}: the scene did not change")
        return changed

    def _show(self, text: str) -> None:
        if len(text) > _MAX_OUTPUT:
            text = f"… ({len(text) - _MAX_OUTPUT} characters left out)\n" + text[-_MAX_OUTPUT:]
        self.output.setPlainText(text)
        self.output.verticalScrollBar().setValue(self.output.verticalScrollBar().maximum())

    def _say(self, text: str, error: bool = False) -> None:
        self.status.setText(text)
        self.status.setStyleSheet(f"color: {theme.X_COLOR if error else theme.TEXT_DIM};")
