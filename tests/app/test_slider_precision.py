"""Slider precision: a factor typed while a slider runs (as Blender's numeric input), and Ctrl
for ten times finer travel; through the real plot, its keys and mouse."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.views.graph_editor import GraphEditor
from app.views.graph_editor.sliders import FINE, SLIDER_PIXELS, parse_factor, slider_tool
from tests.app.test_graph_tools import _assert_tracks, _expected, _move, _scene, _start, _tracks

CTRL = Qt.KeyboardModifier.ControlModifier


@pytest.fixture
def editor(qtbot) -> GraphEditor:
    """test_graph_tools' editor: two objects, three tracks, keys to slide."""
    document = Document(_scene())
    document.set_selected_objects(["ball", "cube"], active="ball")
    widget = GraphEditor(document)
    qtbot.addWidget(widget)
    widget.resize(900, 480)
    widget.show()
    qtbot.waitExposed(widget)
    widget.frame_all()
    QApplication.processEvents()
    return widget


def _type(qtbot, editor, text: str) -> None:
    for character in text:
        qtbot.keyClicks(editor.plot, character)


def test_parse_factor_reads_factors_percentages_and_frames():
    breakdown, offset = slider_tool("breakdown"), slider_tool("time_offset")
    assert parse_factor("0.35", breakdown) == 0.35
    assert parse_factor(" 35 % ", breakdown) == pytest.approx(0.35)
    assert parse_factor("-20", offset) == -20.0
    assert parse_factor("1e-1", breakdown) == pytest.approx(0.1)
    with pytest.raises(ValueError, match=r"typed factor: '0\.3\.5' is not a number"):
        parse_factor("0.3.5", breakdown)
    with pytest.raises(ValueError, match="Time Offset takes frames, not a percentage"):
        parse_factor("20%", offset)
    with pytest.raises(ValueError, match="not a finite number"):
        parse_factor("-1e999", breakdown)


def test_a_typed_factor_is_applied_exactly_and_enter_commits_it(qtbot, editor):
    start = _start(qtbot, editor)
    _type(qtbot, editor, "0.35")
    overlay = editor.slider.overlay
    assert editor.slider.typed == "0.35"
    assert overlay.typed_text == "0.35▏ → 35 %" and overlay.text == "35 %"
    _assert_tracks(editor, _expected("breakdown", 0.35))
    _move(editor, start + QPoint(150, 0))  # the mouse does not move a typed factor
    _assert_tracks(editor, _expected("breakdown", 0.35))
    editor.grab().save("/tmp/ge/slider_typed.png")
    qtbot.keyClick(editor.plot, Qt.Key.Key_Return)
    assert not editor.slider.active
    _assert_tracks(editor, _expected("breakdown", 0.35))
    assert editor.document.undo_stack.count() == 1


def test_negative_factors_and_frames_are_typed_with_a_sign(qtbot, editor):
    _start(qtbot, editor, Qt.Key.Key_N)  # blend to neighbour, −1 … 1
    _type(qtbot, editor, "-0.2")
    _assert_tracks(editor, _expected("blend_to_neighbour", -0.2))
    qtbot.keyClick(editor.plot, Qt.Key.Key_Enter)
    editor.document.undo_stack.undo()
    _start(qtbot, editor, Qt.Key.Key_T)  # time offset, in frames: past its ±10 range
    _type(qtbot, editor, "-20")
    assert editor.slider.overlay.typed_text == "-20▏ → -20.0 frames"
    _assert_tracks(editor, _expected("time_offset", -20.0))
    qtbot.keyClick(editor.plot, Qt.Key.Key_Return)
    _assert_tracks(editor, _expected("time_offset", -20.0))


def test_text_that_is_no_factor_is_shown_refused_and_backspace_gives_the_mouse_back(qtbot, editor):
    original = _tracks(editor)
    start = _start(qtbot, editor)
    _type(qtbot, editor, "-")
    assert editor.slider.overlay.typed_text == "-▏ '-' is not a number"
    qtbot.keyClick(editor.plot, Qt.Key.Key_Return)  # refused: the slider keeps running
    assert editor.slider.active
    _assert_tracks(editor, _expected("breakdown", 0.5))  # the start factor still applies
    _type(qtbot, editor, "0.25%")  # after the "-": −0.25 %
    _assert_tracks(editor, _expected("breakdown", -0.0025))
    for _ in "-0.25%":
        qtbot.keyClick(editor.plot, Qt.Key.Key_Backspace)
    assert editor.slider.typed is None
    assert editor.slider.overlay.text == "50 %"  # the factor from before the typing
    _move(editor, start + QPoint(40, 0))  # and the mouse again, from there
    _assert_tracks(editor, _expected("breakdown", 0.5 + 0.1))
    qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)
    _assert_tracks(editor, original)


def test_ctrl_makes_the_travel_ten_times_finer_from_where_the_factor_is(qtbot, editor):
    start = _start(qtbot, editor)
    _move(editor, start + QPoint(100, 0))  # +25 %
    _assert_tracks(editor, _expected("breakdown", 0.75))
    _move(editor, start + QPoint(100, 0), CTRL)  # Ctrl down here: no jump
    _assert_tracks(editor, _expected("breakdown", 0.75))
    _move(editor, start + QPoint(180, 0), CTRL)  # 80 px fine: +2 %
    fine = 0.75 + 80.0 / SLIDER_PIXELS * FINE
    _assert_tracks(editor, _expected("breakdown", fine))
    assert editor.slider.overlay.text == "77 %"
    qtbot.keyRelease(editor.plot, Qt.Key.Key_Control)  # coarse again from here
    _move(editor, start + QPoint(160, 0))
    _assert_tracks(editor, _expected("breakdown", fine - 20.0 / SLIDER_PIXELS))
    qtbot.keyClick(editor.plot, Qt.Key.Key_Return)
    assert editor.document.undo_stack.count() == 1
