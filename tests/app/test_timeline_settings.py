"""The timeline's scene settings, as an animator uses them: fps typed in (one undo step), a
preview range that playback loops inside, named markers (add, rename, move by drag, delete,
jump); the markers and the preview range are the scene's, each edit one undo step."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtWidgets import QInputDialog

from app.document import Document
from app.views.timeline import Timeline
from core.scene import Scene

EXAMPLES = Path(__file__).resolve().parents[2] / "resources" / "examples"


@pytest.fixture
def timeline(qtbot):
    document = Document(Scene.load(EXAMPLES / "showcase.json"))
    widget = Timeline(document)
    qtbot.addWidget(widget)
    widget.resize(1100, 80)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def _type(qtbot, field, text: str) -> None:
    qtbot.mouseClick(field, Qt.MouseButton.LeftButton)
    field.selectAll()
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, Qt.Key.Key_Return)


def test_fps_is_typed_in_as_one_undo_step(timeline, qtbot):
    document = timeline._document
    assert timeline.fps_field.text() == "24"
    _type(qtbot, timeline.fps_field, "30")
    assert document.scene.fps == 30.0
    assert document.undo_stack.count() == 1 and document.undo_stack.text(0) == "Set frame rate"
    assert "30 fps" in timeline.fps_label.text()
    document.undo()
    assert document.scene.fps == 24.0 and timeline.fps_field.text() == "24"
    _type(qtbot, timeline.fps_field, "-5")
    assert document.scene.fps == 24.0 and "out of range" in timeline.fps_field.error


def test_playback_loops_inside_the_preview_range(timeline):
    playback = timeline.playback
    document = timeline._document
    now = [0.0]
    playback.clock = lambda: now[0]
    playback.set_preview_range((10.0, 14.0))
    assert playback.play_range() == (10.0, 14.0) and playback.frame_count() == 5
    document.set_current_frame(12.0)
    playback.play()
    shown = []
    for step in range(8):
        now[0] = step / document.scene.fps
        playback.advance()
        shown.append(document.current_frame)
    playback.pause()
    assert shown == [12.0, 13.0, 14.0, 10.0, 11.0, 12.0, 13.0, 14.0]
    playback.stop()
    assert document.current_frame == 10.0
    playback.set_preview_range(None)
    assert playback.play_range() == document.scene.frame_range


def test_a_bad_preview_range_is_refused(timeline):
    with pytest.raises(ValueError, match="preview range: expected first < last"):
        timeline.playback.set_preview_range((20.0, 10.0))
    with pytest.raises(ValueError, match="preview start: expected a finite number"):
        timeline.playback.set_preview_range((float("nan"), 10.0))
    assert timeline.playback.preview_range is None
    assert timeline._document.undo_stack.count() == 0


def test_the_preview_range_is_set_at_the_current_frame_and_drawn(timeline, qtbot):
    document = timeline._document
    plain = timeline.ruler.grab().toImage()
    document.set_current_frame(50.0)
    timeline.preview_start_action.trigger()
    document.set_current_frame(120.0)
    timeline.preview_end_action.trigger()
    assert timeline.playback.preview_range == (50.0, 120.0)
    shaded = timeline.ruler.grab().toImage()
    timeline.ruler.grab().save("/tmp/timeline_preview.png")
    x = round(timeline.ruler.frame_to_x(200.0))
    assert shaded.pixelColor(x, 3).lightness() < plain.pixelColor(x, 3).lightness()
    timeline.clear_preview_action.trigger()
    assert timeline.playback.preview_range is None
    stack = document.undo_stack
    texts = [stack.text(i) for i in range(stack.count())]
    assert texts == ["Set preview range", "Set preview range", "Clear preview range"]
    document.undo()
    assert timeline.playback.preview_range == (50.0, 120.0) == document.scene.preview_range
    assert timeline.ruler.grab().toImage().pixelColor(x, 3).lightness() < (
        plain.pixelColor(x, 3).lightness()
    ), "undo shades the ruler again"
    document.undo()
    assert timeline.playback.preview_range == (50.0, 240.0)
    document.redo()
    document.redo()
    assert timeline.playback.preview_range is None


def test_markers_are_added_renamed_moved_by_drag_jumped_to_and_deleted(
    timeline, qtbot, monkeypatch
):
    document = timeline._document
    document.set_current_frame(30.0)
    timeline.add_marker_action.trigger()
    assert timeline.markers == {"F_30": 30.0}
    assert timeline.add_marker(90.0, "impact") == "impact"
    with pytest.raises(ValueError, match="'impact' is taken"):
        timeline.add_marker(95.0, "impact")
    ruler = timeline.ruler
    monkeypatch.setattr(QInputDialog, "getText", lambda *_a, **_k: ("anticipation", True))
    at = QPoint(round(ruler.frame_to_x(30.0)), 3)
    qtbot.mouseDClick(ruler, Qt.MouseButton.LeftButton, pos=at)
    assert timeline.markers == {"anticipation": 30.0, "impact": 90.0}
    # drag the marker from frame 30 to frame 40 by its triangle
    qtbot.mousePress(ruler, Qt.MouseButton.LeftButton, pos=at)
    end = QPointF(ruler.frame_to_x(40.0), 3.0)
    qtbot.mouseMove(ruler, end.toPoint())
    qtbot.mouseRelease(ruler, Qt.MouseButton.LeftButton, pos=end.toPoint())
    assert timeline.markers["anticipation"] == 40.0
    assert document.current_frame == 30.0  # the drag moved the marker, not the frame
    timeline.grab().save("/tmp/timeline_markers.png")
    document.set_current_frame(1.0)
    assert timeline.jump_to_marker(1) == "anticipation" and document.current_frame == 40.0
    timeline.next_marker_action.trigger()
    assert document.current_frame == 90.0
    assert timeline.jump_to_marker(1) is None and document.current_frame == 90.0
    timeline.previous_marker_action.trigger()
    assert document.current_frame == 40.0
    timeline.delete_marker_action.trigger()
    assert timeline.markers == {"impact": 90.0}
    with pytest.raises(ValueError, match="no marker 'gone'"):
        timeline.rename_marker("gone", "x")
    stack = document.undo_stack
    assert [stack.text(i) for i in range(stack.count())] == [
        "Add marker F_30",
        "Add marker impact",
        "Rename marker F_30",
        "Move marker anticipation",
        "Delete marker anticipation",
    ], "one undo step per edit; the drag is one step"
    for expected in (
        {"anticipation": 40.0, "impact": 90.0},
        {"anticipation": 30.0, "impact": 90.0},
        {"F_30": 30.0, "impact": 90.0},
        {"F_30": 30.0},
        {},
    ):
        document.undo()
        assert timeline.markers == expected == timeline.ruler._markers
    document.redo()
    assert timeline.markers == {"F_30": 30.0}


def test_the_document_refuses_bad_marker_edits_naming_the_reason_and_adds_no_step():
    document = Document(Scene.load(EXAMPLES / "showcase.json"))
    document.add_marker(10.0, "hit")
    for call, message in (
        (lambda: document.add_marker(12.0, "hit"), "marker name: 'hit' is taken"),
        (lambda: document.add_marker(12.0, "  "), "marker name: expected some text"),
        (lambda: document.add_marker(float("inf")), "marker frame: expected a finite number"),
        (lambda: document.rename_marker("miss", "x"), "marker: no marker 'miss'"),
        (lambda: document.move_marker("hit", float("nan")), "marker frame: expected a finite"),
        (lambda: document.delete_marker("miss"), "marker: no marker 'miss'"),
        (lambda: document.add_marker(2e9, "far"), "marker 'far' frame: 2e\\+09 is outside"),
    ):
        with pytest.raises(ValueError, match=message):
            call()
    assert document.undo_stack.count() == 1
    assert [(m.name, m.frame) for m in document.scene.markers] == [("hit", 10.0)]
    document.add_marker(10.0)
    assert document.add_marker(10.0) == "F_10.2", "a generated name is made unique"
    document.move_marker("hit", 10.0)  # no change: no step
    assert document.undo_stack.count() == 3
