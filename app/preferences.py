"""The editor's preferences: how often work is autosaved and how many undo steps are kept.

``Preferences`` is a small value read from and written to the editor's QSettings;
``PreferencesDialog`` (Edit → Preferences…) edits it. Defaults follow Blender's and Maya's habits
loosely: an autosave every minute while there are unsaved changes (Blender: every 2 minutes), and
200 undo steps (each step of a long track keeps only the keys it touched, so many are cheap).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from PySide6.QtCore import QSettings
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import (
    QCheckBox,
    QDialog,
    QDialogButtonBox,
    QFormLayout,
    QLayout,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)

__all__ = ["Preferences", "PreferencesDialog"]


@dataclass(frozen=True)
class Preferences:
    """What the user chose (module doc)."""

    autosave: bool = True
    autosave_seconds: int = 60
    undo_limit: int = 200

    MIN_SECONDS = 5
    MAX_SECONDS = 3600
    MAX_UNDO = 100_000

    @classmethod
    def read(cls, settings: QSettings | None) -> Preferences:
        """The stored preferences (defaults for what is missing or out of range)."""
        if settings is None:
            return cls()
        default = cls()

        def number(key: str, value: int, low: int, high: int) -> int:
            raw: Any = settings.value(f"preferences/{key}", value)
            try:
                got = int(raw)
            except (TypeError, ValueError):
                return value
            return got if low <= got <= high else value

        raw_on: Any = settings.value("preferences/autosave", default.autosave)
        on = raw_on if isinstance(raw_on, bool) else str(raw_on).lower() not in ("false", "0")
        return cls(
            autosave=on,
            autosave_seconds=number(
                "autosave_seconds", default.autosave_seconds, cls.MIN_SECONDS, cls.MAX_SECONDS
            ),
            undo_limit=number("undo_limit", default.undo_limit, 0, cls.MAX_UNDO),
        )

    def write(self, settings: QSettings | None) -> None:
        """Store these preferences."""
        if settings is None:
            return
        settings.setValue("preferences/autosave", self.autosave)
        settings.setValue("preferences/autosave_seconds", self.autosave_seconds)
        settings.setValue("preferences/undo_limit", self.undo_limit)


class PreferencesDialog(QDialog):
    """Edit → Preferences…: the autosave interval and the undo limit."""

    def __init__(self, preferences: Preferences, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Preferences")
        self.setObjectName("preferencesDialog")
        self.autosave_check = QCheckBox("Autosave unsaved work")
        self.autosave_check.setChecked(preferences.autosave)
        self.autosave_check.setToolTip(
            "While a scene has unsaved changes, keep a recovery copy (with its undo history) in "
            "your data folder; never written over your file"
        )
        self.interval_spin = QSpinBox()
        self.interval_spin.setRange(Preferences.MIN_SECONDS, Preferences.MAX_SECONDS)
        self.interval_spin.setSuffix(" s")
        self.interval_spin.setValue(preferences.autosave_seconds)
        self.interval_spin.setToolTip("Seconds between two autosaves")
        self.autosave_check.toggled.connect(self.interval_spin.setEnabled)
        self.interval_spin.setEnabled(preferences.autosave)
        self.undo_spin = QSpinBox()
        self.undo_spin.setRange(0, Preferences.MAX_UNDO)
        self.undo_spin.setSpecialValueText("No limit")
        self.undo_spin.setValue(preferences.undo_limit)
        self.undo_spin.setToolTip(
            "The most undo steps kept (0: no limit); applies from the next new or opened scene"
        )
        form = QFormLayout()
        form.addRow(self.autosave_check)
        form.addRow("Autosave every", self.interval_spin)
        form.addRow("Undo steps", self.undo_spin)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(buttons)
        if QGuiApplication.platformName() == "offscreen":
            # As the main window: no minimum-size hint pushed where there is no screen (a warning).
            layout.setSizeConstraint(QLayout.SizeConstraint.SetNoConstraint)
        self._original = preferences

    def preferences(self) -> Preferences:
        """The preferences as the dialog shows them."""
        return replace(
            self._original,
            autosave=self.autosave_check.isChecked(),
            autosave_seconds=self.interval_spin.value(),
            undo_limit=self.undo_spin.value(),
        )
