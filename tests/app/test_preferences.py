"""Preferences: stored in the editor's settings, edited in their dialog, applied to the document."""

from __future__ import annotations

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from app.main_window import editor_settings
from app.preferences import Preferences, PreferencesDialog


def test_preferences_round_trip_through_the_settings_and_refuse_nonsense(qapp):
    settings = editor_settings()
    assert Preferences.read(settings) == Preferences()
    chosen = Preferences(autosave=False, autosave_seconds=120, undo_limit=30)
    chosen.write(settings)
    assert Preferences.read(editor_settings()) == chosen
    settings.setValue("preferences/autosave_seconds", 1)  # below the 5 s minimum
    settings.setValue("preferences/undo_limit", "many")
    read = Preferences.read(settings)
    assert read.autosave_seconds == Preferences().autosave_seconds
    assert read.undo_limit == Preferences().undo_limit and read.autosave is False


def test_the_dialog_edits_them_and_the_window_applies_them(qtbot, main_window):
    window = main_window()
    assert window.document.undo_limit == 200

    def answer() -> None:
        dialog = QApplication.activeModalWidget()
        assert isinstance(dialog, PreferencesDialog)
        dialog.undo_spin.setValue(25)
        dialog.autosave_check.setChecked(False)
        assert not dialog.interval_spin.isEnabled()
        dialog.accept()

    QTimer.singleShot(0, answer)
    assert window.findChild(type(window.preferences_action), "preferences") is not None
    assert window.edit_preferences()
    assert window.preferences == Preferences(autosave=False, autosave_seconds=60, undo_limit=25)
    assert window.document.undo_limit == 25
    assert Preferences.read(editor_settings()).undo_limit == 25
