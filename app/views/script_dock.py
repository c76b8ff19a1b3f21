"""The Script dock: open a Python script (the program's animation language, docs/scripting.md)
and run it on the current scene with a click — never otherwise.

A run is ``Document.run_script`` (``inbetweener run``'s runner, on a copy of the scene): what the
script leaves in ``scene`` becomes the scene as one undo step, and a script that raises, exits
with an error or leaves a scene that is not valid leaves the document as it was. What the script
prints (stdout and stderr) is shown below it, then its traceback (with the script's own file and
line) or the problems of its result. The file is read again at each run, so an edit in another
editor is what the next click runs; the text shown is the file as last opened or run.

The script runs in a thread of its own: one that runs long shows a "Running…" box whose Stop
ends it (a runaway loop no longer freezes the editor for good), the scene left as it was.
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import sys
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QEventLoop, Qt, QTimer
from PySide6.QtGui import QFont, QFontDatabase
from PySide6.QtWidgets import (
    QApplication,
    QFileDialog,
    QHBoxLayout,
    QLabel,
    QLayout,
    QPlainTextEdit,
    QProgressDialog,
    QPushButton,
    QSizePolicy,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from app import theme
from app.scripting import ScriptError, ScriptStopped, run_script_in_editor

if TYPE_CHECKING:
    from collections.abc import Callable

    from app.document import Document

__all__ = ["QUIET_SECONDS", "ScriptDock", "ScriptWorker"]

_MAX_OUTPUT = 200_000  # characters of output kept (a script printing in a loop stays readable)


def _fixed_font() -> QFont:
    return QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont)


QUIET_SECONDS = 0.3
"""A script still running after this long shows the Running box (a quick one never does)."""


class ScriptWorker(threading.Thread):
    """``app.scripting.run_script_in_editor`` in a thread of its own; ``stop`` raises
    ``ScriptStopped`` in it (at its next Python step, again until it ends: a script may catch
    one)."""

    def __init__(self, script: str, scene: Any) -> None:
        super().__init__(name="inbetweener-script", daemon=True)
        self._script, self._scene = script, scene
        self._result: Any = None
        self._error: BaseException | None = None
        self._stopping = False
        self._asked = 0.0  # when ScriptStopped was last raised in it

    def run(self) -> None:
        saved_path, saved_argv = list(sys.path), list(sys.argv)
        try:
            self._result = run_script_in_editor(self._script, self._scene)
        except BaseException as error:  # handed to the waiting thread (``outcome``)
            self._error = error
        finally:  # (a stop may land in run_script's own restoring)
            sys.path[:], sys.argv[:] = saved_path, saved_argv

    def stop(self) -> None:
        """Ask the script to stop (``ScriptStopped`` raised in its thread)."""
        self._stopping = True
        ident = self.ident
        if ident is not None and self.is_alive():
            self._asked = time.monotonic()
            ctypes.pythonapi.PyThreadState_SetAsyncExc(
                ctypes.c_ulong(ident), ctypes.py_object(ScriptStopped)
            )

    def join(self, timeout: float | None = None) -> None:
        """Wait for the script (at most timeout seconds); after ``stop``, ask again each half
        second it goes on (a script may catch the first)."""
        super().join(timeout)
        if self._stopping and self.is_alive() and time.monotonic() - self._asked > 0.5:
            self.stop()

    def outcome(self) -> Any:
        """The scene the script left; or its error raised (``ScriptStopped`` if stopped)."""
        if self._stopping and not isinstance(self._error, ScriptStopped):
            self._error = ScriptStopped()  # stopped, whatever it did after the request
        if self._error is not None:
            raise self._error
        return self._result


class ScriptDock(QWidget):
    """Open a script, see it, run it on the scene (one undo step), read its output and errors."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self._path: Path | None = None
        self.worker: ScriptWorker | None = None
        """The script running now, or None."""
        self.running_box: QProgressDialog | None = None
        """The Running box with its Stop while a script runs past ``QUIET_SECONDS``."""
        self._after_run: list[Callable[[], object]] = []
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
        for text in (self.source, self.output):  # a few lines each: the dock sits in a tab group
            text.setMinimumHeight(3 * text.fontMetrics().lineSpacing())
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
        shown; returns whether the scene changed (a failure, or Stop, changes nothing).

        The script runs in a worker thread on a copy of the scene; one still running after
        ``QUIET_SECONDS`` shows a window-modal "Running…" box whose Stop ends it (the editor
        repaints meanwhile, and takes no edit that the script's result would overwrite)."""
        path = self._path
        if path is None or self.worker is not None:
            return False
        with contextlib.suppress(OSError, UnicodeDecodeError):
            self.source.setPlainText(path.read_text("utf-8"))
        captured = io.StringIO()
        failure = None
        changed = False
        try:
            script, before, scene = self._document.prepare_script(path)
            with contextlib.redirect_stdout(captured), contextlib.redirect_stderr(captured):
                result = self._run_in_worker(script, scene, path.name)
            changed = self._document.finish_script(script, before, result)
        except ScriptStopped:
            self._show(captured.getvalue())
            self._say(f"{path.name} was stopped: the scene is unchanged", error=True)
            return False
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

    def stop(self) -> None:
        """Stop the running script (the Running box's Stop): it raises ``ScriptStopped`` at
        its next Python step; nothing it did is kept."""
        if self.worker is not None:
            self.worker.stop()

    def stop_then(self, then: Callable[[], object]) -> bool:
        """Stop the running script and call ``then`` once it has ended (from the event loop);
        False, and nothing called, when no script runs. Closing the editor waits so: its
        window must not go while the script's thread and the wait for it go on."""
        if self.worker is None:
            return False
        self._after_run.append(then)
        self.stop()
        return True

    def _run_in_worker(self, script: str, scene: Any, name: str) -> Any:
        """What the script leaves in ``scene``, run in a worker thread while this one waits
        (repainting, behind a window-modal box with Stop, once ``QUIET_SECONDS`` have passed)."""
        worker = self.worker = ScriptWorker(script, scene)
        try:
            worker.start()
            worker.join(QUIET_SECONDS)
            if worker.is_alive():
                self._say(f"Running {name}…")
                box = self.running_box = QProgressDialog(f"Running {name}…", "Stop", 0, 0, self)
                box.setWindowTitle("Script")
                box.setWindowModality(Qt.WindowModality.WindowModal)
                box.setMinimumDuration(0)
                box.canceled.connect(self.stop)
                box.show()
                while worker.is_alive():
                    QApplication.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 20)
                    worker.join(0.02)
                box.canceled.disconnect(self.stop)
                box.close()
                box.deleteLater()
                self.running_box = None
            worker.join()
        finally:
            self.worker = None
            waiting, self._after_run = self._after_run, []
            for then in waiting:
                QTimer.singleShot(0, then)
        return worker.outcome()

    def _show(self, text: str) -> None:
        if len(text) > _MAX_OUTPUT:
            text = f"… ({len(text) - _MAX_OUTPUT} characters left out)\n" + text[-_MAX_OUTPUT:]
        self.output.setPlainText(text)
        self.output.verticalScrollBar().setValue(self.output.verticalScrollBar().maximum())

    def _say(self, text: str, error: bool = False) -> None:
        self.status.setText(text)
        self.status.setStyleSheet(f"color: {theme.X_COLOR if error else theme.TEXT_DIM};")
