"""Autosave and recovery in the editor: the timer that keeps a recovery folder, and the offer of
recovered work at the next start (``app.recovery`` holds the files).

``Autosaver`` writes the document's recovery folder every few seconds (Preferences) while it has
unsaved changes — only when something changed since the last write, the files on a thread of
their own — and removes it when the work is saved (the undo stack clean again) or the window is
closed on purpose. ``RecoveryDialog`` lists the folders a crash left (their scene, its file, when
it was written and how much newer than the saved file) and recovers one: the document then holds
that work with its undo history.
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QLabel,
    QLayout,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from app.preferences import Preferences
from app.recovery import RecoveryInfo, RecoveryWriter, find_recoveries, read_recovery, step_command

__all__ = ["Autosaver", "RecoveryDialog", "recover_into", "recovery_text"]


class Autosaver(QObject):
    """Keeps one document's recovery folder while it has unsaved changes (module doc)."""

    def __init__(
        self,
        document: Any,
        title: Callable[[], str],
        preferences: Preferences,
        folder: Path | None = None,
        parent: QObject | None = None,
    ) -> None:
        super().__init__(parent)
        self._document = document
        self._title = title
        self.writer = RecoveryWriter(folder)
        """The writer of this session's folder."""
        self._written: tuple[Any, ...] | None = None
        self._timer = QTimer(self)
        self._timer.timeout.connect(self.tick)
        self.set_preferences(preferences)
        document.modifiedChanged.connect(self._modified_changed)

    def set_preferences(self, preferences: Preferences) -> None:
        """Autosave on or off, and how often."""
        self._timer.setInterval(1000 * preferences.autosave_seconds)
        if preferences.autosave:
            self._timer.start()
        else:
            self._timer.stop()

    @property
    def active(self) -> bool:
        """Whether the timer runs."""
        return self._timer.isActive()

    def _signature(self) -> tuple[Any, ...]:
        history = self._document.history()
        return (
            history.base_serial,
            tuple(step.serial for step in history.steps),
            history.index,
            history.clean,
            str(self._document.file_path),
        )

    def tick(self) -> bool:
        """Write the recovery folder now if the document has unsaved changes that are not in it
        yet; True when a write started."""
        if not self._document.modified:
            return False
        signature = self._signature()
        if signature == self._written:
            return False
        self.writer.write(self._document, self._title())
        self._written = signature
        return True

    def _modified_changed(self, modified: bool) -> None:
        if not modified:
            self.discard()

    def discard(self) -> None:
        """Remove the recovery folder (the work was saved, or closed without saving on purpose)."""
        self.writer.remove()
        self._written = None


def _age(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 90 * 60:
        return f"{seconds / 60:.0f} min"
    if seconds < 48 * 3600:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.1f} days"


def recovery_text(info: RecoveryInfo, now: float | None = None) -> str:
    """One entry of the recovery list, two lines: the scene and its file; when it was written, how
    much newer than the file, how many undo steps."""
    moment = time.strftime("%Y-%m-%d %H:%M", time.localtime(info.written))
    now = time.time() if now is None else now
    where = "never saved" if info.file is None else str(info.file)
    newer = info.newer_than_file
    newer_text = ""
    if info.file is not None:
        if newer is None:
            where += " (the file is gone)"
        elif newer > 0:
            newer_text = f", {_age(newer)} newer than the file"
    steps = f"{info.steps} undo step{'s' if info.steps != 1 else ''}"
    ago = _age(max(now - info.written, 0.0))
    return f"{info.title} — {where}\n    written {moment} ({ago} ago){newer_text} · {steps}"


def recover_into(document: Any, info: RecoveryInfo) -> None:
    """Open a recovery folder's work in the document, undo history included, then delete the
    folder (this session keeps its own). Raises (OSError, ValueError) and changes nothing if the
    folder cannot be read."""
    recovered = read_recovery(info)
    steps = [step_command(document, step) for step in recovered.steps]
    document.recover(recovered.base, steps, recovered.index, recovered.clean, recovered.file)
    shutil.rmtree(info.folder, ignore_errors=True)


class RecoveryDialog(QDialog):
    """The recovered scenes a crash left: Recover one, Discard them, or decide Later."""

    def __init__(self, found: list[RecoveryInfo], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Recover unsaved work")
        self.setObjectName("recoveryDialog")
        self.found = list(found)
        self.chosen: RecoveryInfo | None = None
        self.discarded: list[RecoveryInfo] = []
        lead = QLabel(
            "Inbetweener closed without saving this work. Recover it, with its undo history?"
        )
        lead.setWordWrap(True)
        self.list = QListWidget()
        for info in self.found:
            item = QListWidgetItem(recovery_text(info))
            item.setToolTip(str(info.folder))
            self.list.addItem(item)
        self.list.setCurrentRow(0)
        buttons = QDialogButtonBox()
        self.recover_button = QPushButton("Recover")
        self.discard_button = QPushButton("Discard")
        self.later_button = QPushButton("Later")
        self.recover_button.setDefault(True)
        buttons.addButton(self.recover_button, QDialogButtonBox.ButtonRole.AcceptRole)
        buttons.addButton(self.discard_button, QDialogButtonBox.ButtonRole.DestructiveRole)
        buttons.addButton(self.later_button, QDialogButtonBox.ButtonRole.RejectRole)
        self.recover_button.clicked.connect(self._recover)
        self.discard_button.clicked.connect(self._discard)
        self.later_button.clicked.connect(self.reject)
        self.list.itemDoubleClicked.connect(lambda _item: self._recover())
        layout = QVBoxLayout(self)
        layout.addWidget(lead)
        layout.addWidget(self.list)
        layout.addWidget(buttons)
        self.resize(720, 260)
        if QGuiApplication.platformName() == "offscreen":
            layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)

    def _recover(self) -> None:
        row = self.list.currentRow()
        if 0 <= row < len(self.found):
            self.chosen = self.found[row]
            self.accept()

    def _discard(self) -> None:
        """Delete the chosen recovery folder (the others stay for later)."""
        row = self.list.currentRow()
        if not 0 <= row < len(self.found):
            return
        info = self.found.pop(row)
        shutil.rmtree(info.folder, ignore_errors=True)
        self.discarded.append(info)
        self.list.takeItem(row)
        if not self.found:
            self.reject()


def offer_recovery(window: Any, exclude: list[Path]) -> bool:
    """At start-up: if a crash left recovery folders, ask; True when work was recovered."""
    found = find_recoveries(exclude=exclude)
    if not found:
        return False
    dialog = RecoveryDialog(found, window)
    dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose, False)
    try:
        dialog.exec()
        chosen = dialog.chosen
    finally:
        dialog.deleteLater()
    if chosen is None:
        return False
    try:
        recover_into(window.document, chosen)
    except (OSError, ValueError) as error:
        window.show_recovery_error(chosen, error)
        return False
    window.recovered(chosen)
    return True
