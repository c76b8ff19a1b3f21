"""File → Render… and File → Playblast, driven as a user would."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QDesktopServices, QImage
from PySide6.QtWidgets import QPushButton

from app import render_dialog
from core.render import RenderSettings

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"
BALL = EXAMPLES / "bouncing_ball.json"

pytestmark = pytest.mark.qt_log_ignore("This plugin does not support")  # offscreen dialogs


def _file_actions(window) -> list[str]:
    menu = window.menuBar().actions()[0].menu()
    return [a.text() for a in menu.actions() if not a.isSeparator()]


def _open_dialog(window):
    window.render_action.trigger()
    dialog = window.render_dialog
    assert dialog.isVisible()
    return dialog


def test_the_file_menu_has_render_and_playblast(main_window):
    window = main_window(BALL)
    names = _file_actions(window)
    assert "&Render…" in names and "&Playblast" in names
    assert window.render_action.shortcut().toString() == "Ctrl+Shift+R"


def test_the_dialog_shows_the_scene_settings_and_renders_png_frames(main_window, qtbot, tmp_path):
    window = main_window(BALL)
    dialog = _open_dialog(window)
    assert dialog.width_box.value() == 1280 and dialog.height_box.value() == 720
    assert dialog.first_box.value() == window.document.scene.frame_range[0]
    dialog.grab().save("/tmp/render_dialog.png")
    dialog.width_box.setValue(320)
    dialog.height_box.setValue(180)
    dialog.part_boxes["grid"].setChecked(False)
    dialog.first_box.setValue(10.0)
    dialog.last_box.setValue(15.0)
    dialog.path_edit.setText(str(tmp_path / "frames"))
    ticks = []
    beat = QTimer()
    beat.setInterval(5)
    beat.timeout.connect(lambda: ticks.append(1))
    beat.start()
    with qtbot.waitSignal(dialog.rendered, timeout=60_000):
        qtbot.mouseClick(dialog.render_button, Qt.MouseButton.LeftButton)
        assert not dialog.render_button.isEnabled()
    beat.stop()
    names = sorted(p.name for p in (tmp_path / "frames").iterdir())
    assert names == [f"frame_{n:04d}.png" for n in range(10, 16)]
    assert QImage(str(tmp_path / "frames" / names[0])).width() == 320
    assert dialog.runner.longest_step < 0.1  # one frame per tick: the loop is never held long
    assert ticks, "the event loop ran while rendering"
    assert "Rendered 6 frames" in dialog.status.text()
    document = window.document
    assert document.scene.render == RenderSettings(width=320, height=180, grid=False)
    assert document.undo_stack.text(document.undo_stack.index() - 1) == "Set render settings"
    document.undo()
    assert document.scene.render == RenderSettings()


def test_cancel_stops_and_keeps_the_finished_frames(main_window, qtbot, tmp_path):
    window = main_window(BALL)
    dialog = _open_dialog(window)
    dialog.width_box.setValue(160)
    dialog.height_box.setValue(90)
    dialog.step_box.setValue(0.05)  # 1,421 frames: far more than are rendered before Cancel
    dialog.kind_combo.setCurrentIndex(2)  # mp4
    dialog.path_edit.setText(str(tmp_path / "clip.mp4"))
    assert dialog.fps_box.isEnabled()
    assert dialog.start()
    runner = dialog.runner
    qtbot.waitUntil(lambda: runner.job.done >= 3, timeout=30_000)
    (cancel,) = runner.progress.findChildren(QPushButton)
    assert cancel.text() == "Cancel"
    with qtbot.waitSignal(dialog.rendered, timeout=30_000):
        qtbot.mouseClick(cancel, Qt.MouseButton.LeftButton)
    assert not runner.running
    done = runner.job.done
    assert 3 <= done < len(runner.job.frames)
    assert f"Cancelled: {done} of" in dialog.status.text()
    assert (tmp_path / "clip.mp4").stat().st_size > 0


@pytest.mark.parametrize(
    ("path", "colour", "message"),
    [("", "#1e1f22", "Choose where the render goes."), ("x", "#12", "background: expected")],
)
def test_bad_input_is_refused_in_the_dialog(main_window, tmp_path, path, colour, message):
    window = main_window(BALL)
    dialog = _open_dialog(window)
    dialog.path_edit.setText(path and str(tmp_path / path))
    dialog.background_edit.setText(colour)
    assert not dialog.start()
    assert message in dialog.status.text()
    assert dialog.runner is None


def test_playblast_renders_the_view_at_its_size_and_opens_it(
    main_window, qtbot, tmp_path, monkeypatch
):
    opened = []
    monkeypatch.setattr(QDesktopServices, "openUrl", lambda url: opened.append(url) or True)
    window = main_window(BALL, size=(900, 600))
    viewport = window.views["viewport"]
    ratio = viewport.devicePixelRatioF()
    size = (int(viewport.width() * ratio) // 2 * 2, int(viewport.height() * ratio) // 2 * 2)
    runner = render_dialog.playblast(window, str(tmp_path))
    assert runner is not None
    with qtbot.waitSignal(runner.finished, timeout=120_000):
        pass
    (movie,) = tmp_path.iterdir()
    assert movie.name == "bouncing_ball-playblast.mp4"
    assert [u.toLocalFile() for u in opened] == [str(movie)]
    output = runner.job.output
    assert output.size == size
    first, last = window.document.scene.frame_range
    assert output.frames == int(last - first) + 1
