"""The graph editor's key tools as an animator uses them (issue 13 §2): the slider tools driven
by real mouse moves, clicks and keys; the Channel menu's extrapolation and smoothing; the
interpolation, tangent and handle tools over several channels at once. Assertions are on the
model, against the core tools run on copies (or by hand)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PySide6.QtCore import QEvent, QPoint, Qt
from PySide6.QtGui import QCursor
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.views.graph_editor import GraphEditor
from app.views.graph_editor.sliders import SLIDER_PIXELS, SLIDER_TOOLS, SliderSession, slider_tool
from core import keytools
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import send_mouse

NO_MOD = Qt.KeyboardModifier.NoModifier
SHIFT = Qt.KeyboardModifier.ShiftModifier
LEFT = Qt.MouseButton.LeftButton
RIGHT = Qt.MouseButton.RightButton
NO_BUTTON = Qt.MouseButton.NoButton
# Offscreen Qt cannot raise a popup or grab the keyboard for it; the menu still opens.
POPUP = pytest.mark.qt_log_ignore("This plugin does not support")


def _x() -> Track:
    return Track.from_keys([1.0, 6.0, 11.0, 16.0, 21.0], [0.0, 1.0, 4.0, 3.0, 2.0])


def _y() -> Track:
    return Track.from_keys([1.0, 9.0, 21.0], [-1.0, 2.0, -2.0])


def _scene() -> Scene:
    ball = SceneObject("ball", tracks={"x": _x(), "y": _y()})
    cube = SceneObject("cube", tracks={"x": _x()})
    return Scene(frame_range=(1.0, 30.0), objects=[ball, cube])


@pytest.fixture
def editor(qtbot):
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


SELECTED = {("ball", "x"): {1, 2, 3}, ("ball", "y"): {1}, ("cube", "x"): {2}}


def _track(editor: GraphEditor, obj: str = "ball", channel: str = "x") -> Track:
    return editor.document.track(obj, channel)


def _tracks(editor: GraphEditor) -> dict[tuple[str, str], Track]:
    return {key: editor.document.track(*key).copy() for key in SELECTED}


def _expected(tool_name: str, factor: float) -> dict[tuple[str, str], Track]:
    """The tracks the core tool makes of fresh copies at this factor (the oracle)."""
    tool = slider_tool(tool_name)
    tracks = {("ball", "x"): _x(), ("ball", "y"): _y(), ("cube", "x"): _x()}
    for key, rows in SELECTED.items():
        tool.run(tracks[key], sorted(rows), factor)
    return tracks


def _centre(editor: GraphEditor) -> QPoint:
    viewport = editor.plot.viewport()
    return QPoint(viewport.width() // 2, viewport.height() // 2)


def _send(
    editor, kind, pixel: QPoint, button=NO_BUTTON, buttons=NO_BUTTON, modifiers=NO_MOD
) -> None:
    send_mouse(editor.plot.viewport(), kind, pixel, button, buttons, modifiers)


def _move(editor, pixel: QPoint, modifiers=NO_MOD) -> None:
    _send(editor, QEvent.Type.MouseMove, pixel, modifiers=modifiers)


def _click(editor, pixel: QPoint, button=LEFT) -> None:
    _send(editor, QEvent.Type.MouseButtonPress, pixel, button, button)
    _send(editor, QEvent.Type.MouseButtonRelease, pixel, button, NO_BUTTON)


def _start(qtbot, editor, key=Qt.Key.Key_B, modifiers=SHIFT) -> QPoint:
    """Select SELECTED, put the pointer at the plot's centre and press the tool's key."""
    editor.document.set_selected_keys(SELECTED)
    start = _centre(editor)
    QCursor.setPos(editor.plot.viewport().mapToGlobal(start))
    editor.plot.setFocus()
    qtbot.keyClick(editor.plot, key, modifiers)
    assert editor.slider.active
    return start


def _factor(tool_name: str, pixels: float, overshoot: bool = False) -> float:
    tool = slider_tool(tool_name)
    factor = tool.start + pixels / SLIDER_PIXELS * (tool.high - tool.low)
    return factor if overshoot else tool.clamped(factor)


def _assert_tracks(editor: GraphEditor, expected: dict[tuple[str, str], Track]) -> None:
    for key, track in expected.items():
        assert editor.document.track(*key) == track, key


# --- slider tools ------------------------------------------------------------------------------


def test_breakdown_slider_previews_live_and_a_click_commits_one_undo_step(qtbot, editor):
    before = _tracks(editor)
    start = _start(qtbot, editor)
    # the slider opens at 50 %: each selected key halfway between its run's neighbours
    x = _track(editor).values
    assert x[1] == x[2] == x[3] == pytest.approx(0.5 * (0.0 + 2.0))
    assert _track(editor, "cube").values[2] == pytest.approx(0.5 * (1.0 + 3.0))
    for dx in (40, -90, 60):
        _move(editor, start + QPoint(dx, 7))
        _assert_tracks(editor, _expected("breakdown", _factor("breakdown", dx)))
    assert editor.slider.overlay.text == "65 %"  # 50 % + 60 px of 400
    assert editor.document.undo_stack.count() == 0
    _click(editor, start + QPoint(60, 7))
    assert not editor.slider.active and not editor.slider.overlay.isVisible()
    _assert_tracks(editor, _expected("breakdown", 0.65))
    stack = editor.document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Breakdown of 5 keys"
    assert editor.document.selected_keys == {k: frozenset(v) for k, v in SELECTED.items()}
    stack.undo()
    _assert_tracks(editor, before)
    stack.redo()
    _assert_tracks(editor, _expected("breakdown", 0.65))


def test_the_click_that_commits_does_not_reach_the_plot(qtbot, editor):
    start = _start(qtbot, editor)
    _move(editor, start + QPoint(20, 0))
    _click(editor, start + QPoint(20, 0))  # on empty space: a click there would clear
    assert editor.document.selected_keys == {k: frozenset(v) for k, v in SELECTED.items()}


def test_each_live_step_reruns_the_tool_from_the_start_not_from_the_last_step(qtbot, editor):
    start = _start(qtbot, editor, Qt.Key.Key_P)  # push / pull: 1 is neutral
    for dx in range(-150, 160, 10):  # many steps, back and forth
        _move(editor, start + QPoint(dx, 0))
    _move(editor, start + QPoint(-37, 0))
    _assert_tracks(editor, _expected("push_pull", _factor("push_pull", -37)))
    _move(editor, start)  # back to neutral: bit-identical to the start
    _assert_tracks(editor, _expected("push_pull", 1.0))
    _assert_tracks(editor, {("ball", "x"): _x(), ("ball", "y"): _y(), ("cube", "x"): _x()})


@pytest.mark.parametrize("key", ["escape", "right click"])
def test_esc_or_a_right_click_cancels_and_the_tracks_come_back_bit_identical(qtbot, editor, key):
    before = _tracks(editor)
    start = _start(qtbot, editor, Qt.Key.Key_N)
    _move(editor, start + QPoint(120, 0))
    assert _track(editor) != before["ball", "x"]
    if key == "escape":
        qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)
    else:
        _click(editor, start + QPoint(120, 0), RIGHT)
    assert not editor.slider.active and not editor.slider.overlay.isVisible()
    _assert_tracks(editor, before)
    assert editor.document.undo_stack.count() == 0
    _move(editor, start + QPoint(-50, 0))  # the mouse is the plot's again
    _assert_tracks(editor, before)


def test_enter_commits(qtbot, editor):
    start = _start(qtbot, editor, Qt.Key.Key_N)
    _move(editor, start + QPoint(-100, 0))
    qtbot.keyClick(editor.plot, Qt.Key.Key_Return)
    assert not editor.slider.active
    _assert_tracks(editor, _expected("blend_to_neighbour", -0.5))
    assert editor.document.undo_stack.text(0) == "Blend to Neighbour of 5 keys"


def test_digits_set_ten_to_ninety_percent_and_travel_continues_from_there(qtbot, editor):
    start = _start(qtbot, editor)
    for digit, key in ((3, Qt.Key.Key_3), (9, Qt.Key.Key_9), (1, Qt.Key.Key_1)):
        qtbot.keyClick(editor.plot, key)
        _assert_tracks(editor, _expected("breakdown", digit / 10))
        assert editor.slider.overlay.text == f"{digit * 10} %"
    x = _track(editor).values
    assert x[2] == pytest.approx(0.0 + 0.1 * (2.0 - 0.0))  # by hand: 10 % of prev → next
    _move(editor, start + QPoint(80, 0))  # + 20 % from the preset
    _assert_tracks(editor, _expected("breakdown", 0.1 + 0.2))
    qtbot.keyClick(editor.plot, Qt.Key.Key_Enter)
    assert editor.document.undo_stack.count() == 1


def test_shift_overshoots_past_the_range_and_without_it_the_factor_is_clamped(qtbot, editor):
    start = _start(qtbot, editor)
    _move(editor, start + QPoint(400, 0))  # 50 % + 100 %: clamped to 100 %
    _assert_tracks(editor, _expected("breakdown", 1.0))
    assert editor.slider.overlay.text == "100 %"
    _move(editor, start + QPoint(400, 0), SHIFT)
    _assert_tracks(editor, _expected("breakdown", 1.5))
    assert editor.slider.overlay.text == "150 %"
    x = _track(editor).values
    assert x[2] == pytest.approx(0.0 + 1.5 * (2.0 - 0.0))  # past the next neighbour
    qtbot.keyRelease(editor.plot, Qt.Key.Key_Shift)  # letting go of Shift clamps again
    _assert_tracks(editor, _expected("breakdown", 1.0))
    _move(editor, start + QPoint(-400, 0), SHIFT)
    _assert_tracks(editor, _expected("breakdown", -0.5))
    _click(editor, start)
    _assert_tracks(editor, _expected("breakdown", -0.5))


@pytest.mark.parametrize("tool", SLIDER_TOOLS, ids=lambda tool: tool.name)
def test_every_slider_tool_runs_from_its_shortcut_on_every_shown_channel(qtbot, editor, tool):
    key = Qt.Key(ord(tool.shortcut.removeprefix("Shift+")))
    start = _start(qtbot, editor, key)
    _assert_tracks(editor, _expected(tool.name, tool.start))
    _move(editor, start + QPoint(70, 3))
    factor = _factor(tool.name, 70)
    expected = _expected(tool.name, factor)
    _assert_tracks(editor, expected)
    _click(editor, start + QPoint(70, 3))
    _assert_tracks(editor, expected)
    stack = editor.document.undo_stack
    assert stack.count() == 1 and stack.text(0) == f"{tool.label} of 5 keys"
    stack.undo()
    _assert_tracks(editor, {("ball", "x"): _x(), ("ball", "y"): _y(), ("cube", "x"): _x()})


def test_time_offset_shows_frames_and_its_digits_are_frames(qtbot, editor):
    start = _start(qtbot, editor, Qt.Key.Key_T)
    _move(editor, start + QPoint(60, 0))
    assert editor.slider.overlay.text == "3.0 frames"  # 60 px of 400 over −10 … 10
    qtbot.keyClick(editor.plot, Qt.Key.Key_4)
    expected = _x()
    keytools.time_offset(expected, [1, 2, 3], 4.0)
    assert _track(editor) == expected


@POPUP
def test_the_key_menu_and_alt_d_start_a_slider(qtbot, editor):
    editor.document.set_selected_keys(SELECTED)
    blend = editor.menu_action(editor.key_menu, "ease")
    assert blend.text() == "Ease" and "Shift+A" in blend.shortcut().toString()
    QCursor.setPos(editor.plot.viewport().mapToGlobal(_centre(editor)))
    blend.trigger()
    assert editor.slider.active and editor.slider.session.tool.name == "ease"
    qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)
    qtbot.keyClick(editor.plot, Qt.Key.Key_D, Qt.KeyboardModifier.AltModifier)
    assert editor.blend_menu.isVisible()
    editor.menu_action(editor.blend_menu, "scale_average").trigger()
    editor.blend_menu.hide()
    assert editor.slider.session.tool.name == "scale_average"
    _move(editor, _centre(editor) + QPoint(-200, 0))  # 100 % − 100 %: every run at its mean
    qtbot.keyClick(editor.plot, Qt.Key.Key_Return)
    x = _track(editor).values
    assert x[1] == x[2] == x[3] == pytest.approx((1.0 + 4.0 + 3.0) / 3.0)


def test_locked_and_hidden_tracks_are_left_alone(qtbot, editor):
    editor.set_channel_locked("y", True, "ball")
    editor.set_channel_visible("x", False, "cube")
    start = _start(qtbot, editor)
    _move(editor, start + QPoint(100, 0))
    _click(editor, start + QPoint(100, 0))
    assert _track(editor, "ball", "y") == _y()
    assert _track(editor, "cube", "x") == _x()
    expected = _x()
    keytools.breakdown(expected, [1, 2, 3], 0.75)
    assert _track(editor) == expected
    assert editor.document.undo_stack.text(0) == "Breakdown of 3 keys"


def test_focus_leaving_the_plot_commits_the_slider(qtbot, editor):
    start = _start(qtbot, editor)
    _move(editor, start + QPoint(100, 0))
    editor.channel_list.setFocus()
    QApplication.processEvents()
    assert not editor.slider.active and not editor.slider.overlay.isVisible()
    _assert_tracks(editor, _expected("breakdown", 0.75))
    assert editor.document.undo_stack.count() == 1


def test_no_selected_key_starts_no_slider(qtbot, editor):
    editor.plot.setFocus()
    qtbot.keyClick(editor.plot, Qt.Key.Key_B, SHIFT)
    assert not editor.slider.active and not editor.slider.overlay.isVisible()


def test_an_undo_during_the_slider_ends_it_and_keeps_the_start_state(qtbot, editor):
    editor.document.move_keys({("ball", "y"): {2}}, 0.0, 1.0)  # something to undo
    start = _start(qtbot, editor)
    _move(editor, start + QPoint(50, 0))
    editor.document.undo()  # e.g. from the Edit menu: open edits are cancelled first
    assert not editor.slider.active and not editor.slider.overlay.isVisible()
    _assert_tracks(editor, {("ball", "x"): _x(), ("ball", "y"): _y(), ("cube", "x"): _x()})
    _move(editor, start + QPoint(150, 0))
    _assert_tracks(editor, {("ball", "x"): _x(), ("ball", "y"): _y(), ("cube", "x"): _x()})


def test_the_slider_overlay_shows_the_tool_and_its_percent(qtbot, editor):
    start = _start(qtbot, editor)
    _move(editor, start + QPoint(48, 0))
    overlay = editor.slider.overlay
    assert overlay.isVisible() and overlay.text == "62 %"
    image = editor.grab()
    image.save("/tmp/graph_slider_overlay.png")
    picture = overlay.grab().toImage()
    # the marker sits at 62 % of the bar (12 px insets), in the accent colour
    bar = 12 + 0.62 * (overlay.width() - 24)
    colour = picture.pixelColor(int(bar), 30)
    assert colour.blue() > 150 and colour.red() < 150
    _move(editor, start + QPoint(400, 0), SHIFT)
    editor.grab().save("/tmp/graph_slider_overshoot.png")
    assert overlay.text == "150 %"
    qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)


# --- channel menu: extrapolation and smoothing ---------------------------------------------------


@POPUP
def test_shift_e_sets_the_extrapolation_of_the_channels_with_selected_keys(qtbot, editor):
    editor.document.set_selected_keys({("ball", "x"): {1}, ("cube", "x"): {0}})
    editor.plot.setFocus()
    qtbot.keyClick(editor.plot, Qt.Key.Key_E, SHIFT)
    menu = editor.extrapolation_menu
    assert menu.isVisible()
    assert [a.data() for a in menu.actions()] == [
        "constant", "linear", "cycle", "cycle-offset", "oscillate"
    ]  # fmt: skip
    assert editor.menu_action(menu, "constant").isChecked()  # what they share now
    editor.menu_action(menu, "cycle-offset").trigger()
    menu.hide()
    assert _track(editor).extrapolation == ("cycle-offset", "cycle-offset")
    assert _track(editor, "cube").extrapolation == ("cycle-offset", "cycle-offset")
    assert _track(editor, "ball", "y").extrapolation == ("constant", "constant")
    stack = editor.document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Set extrapolation to Cycle with Offset"
    expected = _x()
    expected.set_extrapolation("cycle-offset")
    np.testing.assert_array_equal(
        _track(editor).evaluate(np.arange(-30.0, 60.0)), expected.evaluate(np.arange(-30.0, 60.0))
    )
    stack.undo()
    assert _track(editor) == _x() and _track(editor, "cube") == _x()


def test_the_channel_menu_acts_on_the_rows_chosen_in_the_list(qtbot, editor):
    editor.document.set_selected_keys({("ball", "x"): {1}})
    row = editor.channel_list.row(("ball", "y"))
    editor.channel_list.setCurrentItem(row)
    assert editor.channel_targets() == [("ball", "y")]
    editor.menu_action(editor.channel_menu, "oscillate").trigger()
    assert _track(editor, "ball", "y").extrapolation == ("oscillate", "oscillate")
    assert _track(editor).extrapolation == ("constant", "constant")
    editor.menu_action(editor.channel_menu, "continuous-acceleration").trigger()
    assert _track(editor, "ball", "y").smoothing == "continuous-acceleration"
    assert _track(editor).smoothing == "none"
    stack = editor.document.undo_stack
    assert stack.text(1) == "Set auto-handle smoothing to Continuous Acceleration"
    expected = _y()
    expected.set_smoothing("continuous-acceleration")
    assert _track(editor, "ball", "y").left_handles.tolist() == expected.left_handles.tolist()
    stack.undo()
    assert _track(editor, "ball", "y").smoothing == "none"
    assert _track(editor, "ball", "y").extrapolation == ("oscillate", "oscillate")


def test_with_nothing_chosen_or_selected_the_channel_menu_acts_on_every_shown_channel(editor):
    editor.set_channel_locked("x", True, "cube")
    editor.set_channel_visible("y", False, "ball")
    assert editor.channel_targets() == [("ball", "x")]
    editor.menu_action(editor.channel_menu, "linear").trigger()
    assert _track(editor).extrapolation == ("linear", "linear")
    assert _track(editor, "cube").extrapolation == ("constant", "constant")


@POPUP
def test_right_click_on_a_channel_row_offers_its_channel_menus(qtbot, editor):
    channel_list = editor.channel_list
    row = channel_list.row(("cube", "x"))
    position = channel_list.visualItemRect(row).center()
    channel_list.customContextMenuRequested.emit(position)
    menu = editor.channel_context_menu
    assert menu.isVisible()
    assert channel_list.chosen() == [("cube", "x")]
    editor.menu_action(menu, "cycle").trigger()
    menu.hide()
    assert _track(editor, "cube").extrapolation == ("cycle", "cycle")
    assert _track(editor).extrapolation == ("constant", "constant")


def test_document_channel_settings_are_one_step_and_refuse_bad_input(editor):
    document = editor.document
    keys = [("ball", "x"), ("ball", "y")]
    document.set_extrapolation(keys, "linear", "cycle")
    assert _track(editor).extrapolation == ("linear", "cycle")
    assert document.undo_stack.text(0) == "Set extrapolation to Linear / Cycle"
    document.set_smoothing(keys, "continuous-acceleration")
    assert document.undo_stack.count() == 2
    with pytest.raises(ValueError, match="before: expected one of"):
        document.set_extrapolation(keys, "bounce")
    with pytest.raises(ValueError, match="after: expected one of"):
        document.set_extrapolation(keys, "linear", "loop")
    with pytest.raises(ValueError, match="name: expected one of"):
        document.set_smoothing(keys, "smooth")
    with pytest.raises(ValueError, match="channels: expected"):
        document.set_smoothing("ball", "none")
    with pytest.raises(ValueError, match="no track 'z'"):
        document.set_extrapolation([("ball", "z")], "linear")
    document.set_extrapolation(keys, "linear", "cycle")  # nothing changes: no step
    assert document.undo_stack.count() == 2


# --- interpolation, tangent, handles over every selected key ------------------------------------


@POPUP
def test_interpolation_and_tangent_apply_to_every_selected_key_of_every_channel(qtbot, editor):
    editor.document.set_selected_keys(SELECTED)
    editor.plot.setFocus()
    qtbot.keyClick(editor.plot, Qt.Key.Key_T)
    editor.menu_action(editor.interpolation_menu, "back-out").trigger()
    editor.interpolation_menu.hide()
    qtbot.keyClick(editor.plot, Qt.Key.Key_V)
    editor.menu_action(editor.tangent_menu, "flat").trigger()
    editor.tangent_menu.hide()
    for key, rows in SELECTED.items():
        track = editor.document.track(*key)
        for i in range(len(track)):
            assert (track.interpolations[i] == "back-out") == (i in rows), (key, i)
            assert (track.tangents[i] == "flat") == (i in rows), (key, i)
    stack = editor.document.undo_stack
    assert stack.count() == 2
    assert stack.text(0) == "Set interpolation to Back Out"
    assert stack.text(1) == "Set tangent to Flat"
    stack.undo()
    stack.undo()
    _assert_tracks(editor, {("ball", "x"): _x(), ("ball", "y"): _y(), ("cube", "x"): _x()})


def test_flatten_handles_levels_every_selected_key_in_one_step(editor):
    editor.document.set_selected_keys(SELECTED)
    before = _tracks(editor)
    editor.flatten_action.trigger()
    for key, rows in SELECTED.items():
        track, old = editor.document.track(*key), before[key]
        for i in range(len(track)):
            if i in rows:
                assert track.left_handles[i, 1] == track.values[i] == track.right_handles[i, 1]
                assert track.left_handles[i, 0] == old.left_handles[i, 0]  # reach kept
                assert track.right_handles[i, 0] == old.right_handles[i, 0]
                assert track.tangents[i] == "aligned"
            else:
                assert track.values[i] == old.values[i]
        # level at the key: the curve's slope there is 0 on both sides
        for i in rows:
            frame = float(track.frames[i])
            slopes = track.evaluate(np.array([frame - 1e-6, frame + 1e-6]), n=1)
            np.testing.assert_allclose(slopes, 0.0, atol=1e-6)
    stack = editor.document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Flatten handles of 5 keys"
    stack.undo()
    _assert_tracks(editor, before)


def test_equalize_handles_gives_both_handles_the_mean_reach_along_their_slopes(editor):
    document = editor.document
    document.set_selected_keys(SELECTED)
    document.apply_edit(
        "Skew", "ball", lambda t: t.set_handles(2, left=(9.0, 3.0), right=(15.0, 6.0)), "x"
    )
    before = _tracks(editor)
    editor.equalize_action.trigger()
    track = _track(editor)
    # by hand: reaches 2 and 4 frames → 3 each; slopes (4−3)/2 and (6−4)/4 kept
    np.testing.assert_allclose(track.left_handles[2], (8.0, 4.0 - 3.0 * 0.5))
    np.testing.assert_allclose(track.right_handles[2], (14.0, 4.0 + 3.0 * 0.5))
    assert track.tangents[2] == "free"
    for key, rows in SELECTED.items():
        track = document.track(*key)
        for i in rows:
            reach_left = track.frames[i] - track.left_handles[i, 0]
            reach_right = track.right_handles[i, 0] - track.frames[i]
            assert reach_left == pytest.approx(reach_right)
    assert document.undo_stack.text(1) == "Equalize handles of 5 keys"
    document.undo()
    _assert_tracks(editor, before)


# --- the session, Qt-free: any sequence of steps ends where one step from the start would -------


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    tool=st.sampled_from(SLIDER_TOOLS),
    steps=st.lists(st.floats(-600.0, 600.0), min_size=1, max_size=8),
    digit=st.none() | st.integers(1, 9),
    overshoot=st.booleans(),
)
def test_a_session_ends_where_one_step_from_the_start_would(qtbot, tool, steps, digit, overshoot):
    document = Document(_scene())
    session = SliderSession(document, tool, SELECTED, pointer=0.0)
    for x in steps:
        assert session.point(x, overshoot)
    if digit is not None:
        assert session.preset(digit)
    factor = session.factor
    assert (tool.low <= factor <= tool.high) or overshoot
    expected = _expected(tool.name, factor)
    for key, track in expected.items():
        assert document.track(*key) == track, key
    session.cancel()
    for key, track in {("ball", "x"): _x(), ("ball", "y"): _y(), ("cube", "x"): _x()}.items():
        assert document.track(*key) == track
    assert document.undo_stack.count() == 0 and not session.active


def test_labels_of_the_channel_settings_and_their_refusals():
    from app.describe import extrapolation_label, extrapolation_text, smoothing_label

    assert [extrapolation_label(m) for m in ("constant", "cycle-offset", "oscillate")] == [
        "Constant", "Cycle with Offset", "Oscillate"
    ]  # fmt: skip
    assert extrapolation_text("cycle", "cycle") == "Set extrapolation to Cycle"
    assert smoothing_label("continuous-acceleration") == "Continuous Acceleration"
    with pytest.raises(ValueError, match="mode: expected one of constant"):
        extrapolation_label("loop")
    with pytest.raises(ValueError, match="name: expected one of none"):
        smoothing_label("smooth")
    with pytest.raises(ValueError, match="digit: expected 1 … 9"):
        slider_tool("breakdown").preset(0)
    with pytest.raises(ValueError, match="name: expected one of breakdown"):
        slider_tool("tween")
