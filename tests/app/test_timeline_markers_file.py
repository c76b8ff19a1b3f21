"""Markers and the preview range are the scene's (issue 10 item: saved as Blender saves them): an
animator adds, renames, drags and deletes markers in the main window's timeline with keys and the
mouse, saves, and File → Open shows the file's markers; File → New shows none."""

from __future__ import annotations

from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QApplication, QFileDialog, QInputDialog

from core.scene import Marker
from core.scene_io import load_scene


def _trigger(window, name: str) -> None:
    action = window.findChild(QAction, name)
    assert action is not None, f"no action named {name!r}"
    action.trigger()


def _key(qtbot, window, key, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
    qtbot.keyClick(window.windowHandle(), key, modifiers)


def _at(ruler, frame: float, y: int = 3) -> QPoint:
    return QPoint(round(ruler.frame_to_x(frame)), y)


def test_markers_made_with_keys_and_mouse_are_saved_and_reopened(
    qtbot, main_window, tmp_path, monkeypatch
):
    window = main_window()
    document = window._document
    timeline = window.views["timeline"]
    ruler = timeline.ruler
    _trigger(window, "new_scene")
    assert timeline.markers == {} and document.scene.markers == ()

    window.activateWindow()
    qtbot.waitActive(window)
    plot = window.views["graph_editor"].plot  # a view with the focus, as after a click in it
    plot.setFocus(Qt.FocusReason.OtherFocusReason)
    qtbot.waitUntil(lambda: QApplication.focusWidget() is plot)
    for frame in (10.0, 50.0, 80.0):
        qtbot.mouseClick(ruler, Qt.MouseButton.LeftButton, pos=_at(ruler, frame, 30))
        assert document.current_frame == frame
        _key(qtbot, window, Qt.Key.Key_M)
    assert timeline.markers == {"F_10": 10.0, "F_50": 50.0, "F_80": 80.0}

    monkeypatch.setattr(QInputDialog, "getText", lambda *_a, **_k: ("contact", True))
    qtbot.mouseDClick(ruler, Qt.MouseButton.LeftButton, pos=QPoint(round(ruler.frame_to_x(10)), 3))
    assert "contact" in timeline.markers

    start, end = (QPoint(round(ruler.frame_to_x(f)), 3) for f in (50.0, 64.0))
    qtbot.mousePress(ruler, Qt.MouseButton.LeftButton, pos=start)
    for f in (54.0, 58.0, 64.0):
        qtbot.mouseMove(ruler, QPoint(round(ruler.frame_to_x(f)), 3))
    assert document.scene.markers[1].frame == 50.0, "the scene changes on release"
    qtbot.mouseRelease(ruler, Qt.MouseButton.LeftButton, pos=end)
    assert timeline.markers["F_50"] == 64.0

    document.set_current_frame(80.0)
    _key(qtbot, window, Qt.Key.Key_M, Qt.KeyboardModifier.ControlModifier)  # delete it
    assert timeline.markers == {"contact": 10.0, "F_50": 64.0}

    document.set_current_frame(20.0)
    _trigger(window, "preview_start")
    document.set_current_frame(70.0)
    _trigger(window, "preview_end")
    assert document.scene.preview_range == (20.0, 70.0)

    stack = document.undo_stack
    texts = [stack.text(i) for i in range(stack.count())]
    assert texts == [
        "Add marker F_10", "Add marker F_50", "Add marker F_80", "Rename marker F_10",
        "Move marker F_50", "Delete marker F_80", "Set preview range", "Set preview range",
    ]  # fmt: skip
    assert document.modified
    ruler.grab().save("/tmp/timeline_markers_saved.png")

    saved = tmp_path / "marked.json"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *_a, **_k: (str(saved), ""))
    _trigger(window, "save_scene_as")
    assert saved.exists() and not document.modified
    on_disk = load_scene(saved)
    assert on_disk.markers == (Marker("contact", 10.0), Marker("F_50", 64.0))
    assert on_disk.preview_range == (20.0, 70.0)

    _trigger(window, "new_scene")
    assert timeline.markers == {} and ruler._markers == {}
    assert timeline.playback.preview_range is None and ruler._preview is None

    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *_a, **_k: (str(saved), ""))
    _trigger(window, "open_scene")
    assert timeline.markers == {"contact": 10.0, "F_50": 64.0} == ruler._markers
    assert timeline.playback.preview_range == (20.0, 70.0) == ruler._preview
    assert timeline.playback.play_range() == (20.0, 70.0)
    document.set_current_frame(1.0)
    _key(
        qtbot,
        window,
        Qt.Key.Key_Right,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.AltModifier,
    )
    assert document.current_frame == 10.0
    assert stack.count() == 0, "an opened file starts a fresh history"

    document.delete_marker("contact")
    document.undo()
    assert timeline.markers == {"contact": 10.0, "F_50": 64.0}
    assert not document.modified


def test_escape_during_a_marker_drag_puts_it_back_with_no_undo_step(qtbot, main_window):
    window = main_window()
    document = window._document
    ruler = window.views["timeline"].ruler
    document.add_marker(30.0, "hit")
    count = document.undo_stack.count()
    qtbot.mousePress(ruler, Qt.MouseButton.LeftButton, pos=QPoint(round(ruler.frame_to_x(30)), 3))
    qtbot.mouseMove(ruler, QPoint(round(ruler.frame_to_x(45.0)), 3))
    assert ruler._markers["hit"] == 45.0
    _key(qtbot, window, Qt.Key.Key_Escape)  # the ruler holds the keyboard while dragging
    assert ruler._markers["hit"] == 30.0
    qtbot.mouseRelease(ruler, Qt.MouseButton.LeftButton, pos=QPoint(round(ruler.frame_to_x(45)), 3))
    assert document.scene.markers == (Marker("hit", 30.0),)
    assert document.undo_stack.count() == count
