"""The graph editor's curve tools as an animator uses them (issue 13 §2): pinning a curve by
dragging it, ghost and buffer curves, the velocity overlay, handle selection and snapping.
Real mouse and key events on the widgets; assertions on the model, against the core tools run
on copies."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, Qt
from PySide6.QtWidgets import QApplication

from app.views.graph_editor import GraphEditor
from core import keytools
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import send_mouse, shown_graph_editor

NO_MOD = Qt.KeyboardModifier.NoModifier
LEFT = Qt.MouseButton.LeftButton
SHIFT = Qt.KeyboardModifier.ShiftModifier
CTRL = Qt.KeyboardModifier.ControlModifier
NO_BUTTON = Qt.MouseButton.NoButton


def _x() -> Track:
    return Track.from_keys([1.0, 11.0, 21.0, 31.0], [0.0, 5.0, 2.0, 3.0])


def _y() -> Track:
    return Track.from_keys([1.0, 16.0, 31.0], [-2.0, 1.0, -1.0])


def _scene() -> Scene:
    ball = SceneObject("ball", tracks={"x": _x(), "y": _y()})
    return Scene(frame_range=(1.0, 31.0), objects=[ball])


@pytest.fixture
def editor(qtbot):
    return shown_graph_editor(qtbot, _scene(), "ball")


def _pixel(editor: GraphEditor, frame: float, value: float) -> QPoint:
    return editor.view_to_widget(frame, value)


def _view(editor: GraphEditor, pixel: QPoint) -> tuple[float, float]:
    point = editor.view_box.mapSceneToView(editor.plot.mapToScene(pixel))
    return float(point.x()), float(point.y())


def _send(editor, kind, pixel: QPoint, button=LEFT, buttons=LEFT, modifiers=NO_MOD) -> None:
    send_mouse(editor.plot.viewport(), kind, pixel, button, buttons, modifiers)


def _press(editor, pixel: QPoint, modifiers=NO_MOD) -> None:
    _send(editor, QEvent.Type.MouseButtonPress, pixel, modifiers=modifiers)


def _move_to(qtbot, editor, pixel: QPoint, modifiers=NO_MOD) -> None:
    qtbot.wait(15)  # pyqtgraph drops moves closer than 10 ms
    _send(editor, QEvent.Type.MouseMove, pixel, button=NO_BUTTON, modifiers=modifiers)


def _release(qtbot, editor, pixel: QPoint, modifiers=NO_MOD) -> None:
    qtbot.wait(15)
    _send(editor, QEvent.Type.MouseButtonRelease, pixel, buttons=NO_BUTTON, modifiers=modifiers)


def _click(qtbot, editor, pixel: QPoint, modifiers=NO_MOD) -> None:
    _press(editor, pixel, modifiers)
    _send(editor, QEvent.Type.MouseButtonRelease, pixel, buttons=NO_BUTTON, modifiers=modifiers)
    qtbot.wait(1)


def _columns(track: Track) -> dict[str, np.ndarray]:
    return {name: np.array(column) for name, column in track.to_columns().items()}


def _assert_bit_identical(track: Track, before: Track) -> None:
    assert track == before
    now, then = _columns(track), _columns(before)
    assert now.keys() == then.keys()
    for name in now:
        assert now[name].tobytes() == then[name].tobytes(), name


# --- pinning the curve -----------------------------------------------------------------------


def _on_curve(editor: GraphEditor, frame: float, channel: str = "x") -> QPoint:
    return _pixel(editor, frame, float(editor.document.track("ball", channel).evaluate(frame)))


def test_dragging_a_curve_between_keys_pins_it_live_and_commits_one_undo_step(qtbot, editor):
    document = editor.document
    start = _on_curve(editor, 6.0)
    pressed = _view(editor, start)
    steps = document.undo_stack.count()
    _press(editor, start)
    for dy in (-10, -25, -40, -60):
        end = start + QPoint(3, dy)
        _move_to(qtbot, editor, end)
        # live: the curve's point at the pressed frame is where the pointer is (in value),
        # the keys stay where they were, and no undo step is made yet
        want = _x().evaluate(pressed[0]) + (_view(editor, end)[1] - pressed[1])
        track = document.track("ball", "x")
        assert track.evaluate(pressed[0]) == pytest.approx(want, abs=1e-9)
        np.testing.assert_array_equal(track.frames, _x().frames)
        np.testing.assert_array_equal(track.values, _x().values)
        assert document.undo_stack.count() == steps
    _release(qtbot, editor, end)
    assert document.undo_stack.count() == steps + 1
    assert document.undo_stack.undoText() == "Pin curve"
    # one pin from the start state, not a pile of steps: the core tool on a fresh copy
    expected = _x()
    keytools.pin_curve(expected, pressed[0], want)
    assert document.track("ball", "x") == expected
    assert document.track("ball", "y") == _y()
    document.undo_stack.undo()
    _assert_bit_identical(document.track("ball", "x"), _x())


def test_esc_during_a_pin_drag_brings_the_curve_back_bit_identical(qtbot, editor):
    document = editor.document
    document.set_selected_keys({("ball", "x"): {2}})
    start = _on_curve(editor, 15.0)
    _press(editor, start)
    _move_to(qtbot, editor, start + QPoint(0, 30))
    _move_to(qtbot, editor, start + QPoint(0, 70))
    assert document.track("ball", "x") != _x()
    qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)
    _assert_bit_identical(document.track("ball", "x"), _x())
    assert document.selected_keys == {("ball", "x"): frozenset({2})}
    _release(qtbot, editor, start + QPoint(0, 70))
    assert document.undo_stack.count() == 0
    _assert_bit_identical(document.track("ball", "x"), _x())


def test_a_pin_keeps_the_keys_and_leaves_far_segments_alone(qtbot, editor):
    document = editor.document
    start = _on_curve(editor, 25.0)  # between keys 2 and 3
    _press(editor, start)
    _move_to(qtbot, editor, start + QPoint(0, -50))
    _release(qtbot, editor, start + QPoint(0, -50))
    track = document.track("ball", "x")
    assert len(track) == 4
    np.testing.assert_array_equal(track.values, _x().values)
    frames = np.linspace(1.0, 11.0, 41)  # the segment touching neither key 2 nor 3
    np.testing.assert_array_equal(track.evaluate(frames), _x().evaluate(frames))


def test_a_press_away_from_every_curve_still_draws_a_box(qtbot, editor):
    document = editor.document
    start = _pixel(editor, 3.0, 5.5)  # far above the curves near frame 3
    end = _pixel(editor, 12.0, 4.0)
    _press(editor, start)
    _move_to(qtbot, editor, start + QPoint(5, 5))
    _move_to(qtbot, editor, end)
    _release(qtbot, editor, end)
    assert document.undo_stack.count() == 0
    assert document.selected_keys == {("ball", "x"): frozenset({1})}


def test_a_linear_segment_is_not_pinned_the_press_draws_a_box(qtbot, editor):
    document = editor.document
    document.set_interpolation({("ball", "x"): {0}}, "linear")
    steps = document.undo_stack.count()
    before = document.track("ball", "x").copy()
    start = _on_curve(editor, 6.0)
    _press(editor, start)
    _move_to(qtbot, editor, start + QPoint(0, -40))
    _release(qtbot, editor, start + QPoint(0, -40))
    assert document.undo_stack.count() == steps
    assert document.track("ball", "x") == before


def test_a_locked_track_is_not_pinned(qtbot, editor):
    editor.set_channel_locked("x", True)
    start = _on_curve(editor, 6.0)
    _press(editor, start)
    _move_to(qtbot, editor, start + QPoint(0, -40))
    _release(qtbot, editor, start + QPoint(0, -40))
    assert editor.document.track("ball", "x") == _x()
    assert editor.document.undo_stack.count() == 0


# --- ghost and buffer curves -------------------------------------------------------------------


def _drag_key(qtbot, editor, frame: float, value: float, dy: int, channel: str = "x") -> None:
    start = _pixel(editor, frame, value)
    _press(editor, start)
    for i in range(1, 5):
        _move_to(qtbot, editor, start + QPoint(0, dy * i // 4))
    _release(qtbot, editor, start + QPoint(0, dy))


def test_ghosts_keep_the_selected_curves_as_they_were_drawn_faint_until_cleared(qtbot, editor):
    document = editor.document
    document.set_selected_keys({("ball", "x"): {1}})
    editor.ghost_action.trigger()
    assert set(editor.copies.ghosts) == {("ball", "x")}  # the curve with selected keys only
    _drag_key(qtbot, editor, 11.0, 5.0, 60)
    assert document.track("ball", "x") != _x()
    ghost = editor.copies.ghosts[("ball", "x")]
    assert ghost == _x()  # the still copy, not the live track
    items, _ = editor.copies.drawn()
    frames, values = items[("ball", "x")].getData()
    np.testing.assert_allclose(values, _x().evaluate(frames))
    assert items[("ball", "x")].opts["pen"].color().alpha() < 255
    editor.grab().save("/tmp/shots/ghost.png")
    assert document.undo_stack.count() == 1  # ghosts are no undo step
    editor.clear_ghosts_action.trigger()
    assert editor.copies.ghosts == {} and editor.copies.drawn()[0] == {}


def test_with_no_key_selected_ghosts_take_every_shown_curve(editor):
    editor.set_channel_visible("y", False)
    editor.ghost_action.trigger()
    assert set(editor.copies.ghosts) == {("ball", "x")}
    editor.set_channel_visible("y", True)
    assert set(editor.copies.drawn()[0]) == {("ball", "x")}


def test_swap_buffer_exchanges_the_curve_and_its_snapshot_as_one_undo_step(qtbot, editor):
    document = editor.document
    document.set_selected_keys({("ball", "x"): {1}})
    editor.snapshot_buffer_action.trigger()
    _drag_key(qtbot, editor, 11.0, 5.0, 60)
    edited = document.track("ball", "x").copy()
    assert edited != _x()
    document.set_selected_keys({("ball", "x"): {1}})
    steps = document.undo_stack.count()
    editor.swap_buffer_action.trigger()
    assert document.undo_stack.count() == steps + 1
    assert document.undo_stack.undoText() == "Swap buffer curves"
    _assert_bit_identical(document.track("ball", "x"), _x())
    assert editor.copies.buffers[("ball", "x")] == edited
    _, buffers = editor.copies.drawn()
    frames, values = buffers[("ball", "x")].getData()
    np.testing.assert_allclose(values, edited.evaluate(frames))
    editor.grab().save("/tmp/shots/buffer.png")
    # undo: the edited curve is back and the buffer holds the snapshot again
    document.undo()
    assert document.track("ball", "x") == edited
    assert editor.copies.buffers[("ball", "x")] == _x()
    document.redo()
    assert document.track("ball", "x") == _x()
    assert editor.copies.buffers[("ball", "x")] == edited
    # swapping again swaps back
    editor.swap_buffer_action.trigger()
    assert document.track("ball", "x") == edited
    assert editor.copies.buffers[("ball", "x")] == _x()
    assert document.track("ball", "y") == _y()


def test_swap_without_a_buffer_or_on_a_locked_curve_does_nothing(editor):
    document = editor.document
    assert not editor.swap_buffers()
    editor.snapshot_buffers()
    editor.set_channel_locked("x", True)
    document.move_keys({("ball", "y"): {1}}, 0.0, 1.0)
    steps = document.undo_stack.count()
    assert editor.swap_buffers()  # y only: x is locked
    assert document.undo_stack.count() == steps + 1
    assert document.track("ball", "y") == _y()
    assert document.track("ball", "x") == _x()


def test_show_buffer_curves_hides_and_shows_them(editor):
    editor.snapshot_buffers()
    assert set(editor.copies.drawn()[1]) == {("ball", "x"), ("ball", "y")}
    editor.show_buffers_action.trigger()
    assert editor.copies.drawn()[1] == {}
    editor.show_buffers_action.trigger()
    assert len(editor.copies.drawn()[1]) == 2


def test_replace_tracks_refuses_what_is_not_a_track(editor):
    with pytest.raises(ValueError, match="not a Track"):
        editor.document.replace_tracks("Swap", {("ball", "x"): "curve"})
    with pytest.raises(ValueError, match="no track"):
        editor.document.replace_tracks("Swap", {("ball", "q"): _x()})


# --- velocity overlay and spacing ticks --------------------------------------------------------


def test_the_velocity_overlay_draws_the_selected_curves_derivative_on_a_right_axis(qtbot, editor):
    document = editor.document
    document.set_selected_keys({("ball", "x"): {1}})
    editor.velocity_action.trigger()
    QApplication.processEvents()
    assert editor.plot_item.getAxis("right").isVisible()
    curves = editor.velocity.curves()
    assert set(curves) == {("ball", "x")}
    frames, speed = curves[("ball", "x")].getData()
    (lo, hi), _ = editor.view_box.viewRange()
    assert frames[0] == pytest.approx(lo) and frames[-1] == pytest.approx(hi)
    np.testing.assert_allclose(speed, _x().evaluate(frames, n=1))
    # the derivative by finite differences of the drawn curve's own values
    inside = (frames > 1.5) & (frames < 30.5)
    h = 1e-4
    track = document.track("ball", "x")
    numeric = (track.evaluate(frames + h) - track.evaluate(frames - h)) / (2 * h)
    np.testing.assert_allclose(speed[inside], numeric[inside], atol=1e-5)
    # the second axis frames the velocity (zero in view), the first keeps the values
    (_, _), (v0, v1) = editor.velocity.box.viewRange()
    assert v0 <= min(0.0, speed.min()) and v1 >= max(0.0, speed.max())
    assert v1 - v0 < 3.0 * (max(0.0, speed.max()) - min(0.0, speed.min()))
    editor.grab().save("/tmp/shots/velocity.png")


def test_the_velocity_follows_a_live_key_drag_and_the_drag_still_works_under_it(qtbot, editor):
    document = editor.document
    document.set_selected_keys({("ball", "x"): {1}})
    editor.velocity_action.trigger()
    QApplication.processEvents()
    start = _pixel(editor, 11.0, 5.0)
    _press(editor, start)
    _move_to(qtbot, editor, start + QPoint(0, 20))
    _move_to(qtbot, editor, start + QPoint(0, 60))
    live = document.track("ball", "x")
    assert live.values[1] < 5.0  # the key drag reached the main plot through the overlay
    frames, speed = editor.velocity.curves()[("ball", "x")].getData()
    np.testing.assert_allclose(speed, live.evaluate(frames, n=1))
    _release(qtbot, editor, start + QPoint(0, 60))
    assert document.undo_stack.count() == 1
    # other curves selected: the overlay follows the selection
    document.set_selected_keys({("ball", "y"): {1}})
    assert set(editor.velocity.curves()) == {("ball", "y")}
    editor.velocity_action.trigger()
    assert editor.velocity.curves() == {}
    assert not editor.plot_item.getAxis("right").isVisible()


def test_spacing_ticks_mark_every_whole_frame_on_the_selected_curves(qtbot, editor):
    editor.document.set_selected_keys({("ball", "x"): {1}, ("ball", "y"): {1}})
    editor.ticks_action.trigger()
    ticks = editor.velocity.ticks()
    assert set(ticks) == {("ball", "x"), ("ball", "y")}
    (lo, hi), _ = editor.view_box.viewRange()
    frames, values = ticks[("ball", "y")].getData()
    np.testing.assert_array_equal(frames, np.arange(np.ceil(lo), np.floor(hi) + 1.0))
    np.testing.assert_allclose(values, _y().evaluate(frames))
    editor.velocity_action.trigger()
    QApplication.processEvents()
    editor.grab().save("/tmp/shots/velocity_ticks.png")
    # zoomed far out, whole frames would be closer than a few pixels: no ticks
    editor.view_box.setXRange(-5000.0, 5000.0, padding=0.0)
    assert editor.velocity.ticks()[("ball", "y")].getData()[0].size == 0


# --- handle selection ------------------------------------------------------------------------


def _handle(editor: GraphEditor, index: int, side: str) -> tuple[float, float]:
    track = editor.document.track("ball", "x")
    point = (track.left_handles if side == "left" else track.right_handles)[index]
    return float(point[0]), float(point[1])


def test_clicking_handles_selects_them_in_the_model_shift_adds(qtbot, editor):
    document = editor.document
    document.set_selected_keys({("ball", "x"): {1, 2}})
    _click(qtbot, editor, _pixel(editor, *_handle(editor, 1, "right")), SHIFT)
    assert document.selected_handles == {("ball", "x"): frozenset({(1, "right")})}
    assert document.selected_keys == {("ball", "x"): frozenset({1, 2})}
    _click(qtbot, editor, _pixel(editor, *_handle(editor, 2, "left")), SHIFT)
    assert document.selected_handles == {("ball", "x"): frozenset({(1, "right"), (2, "left")})}
    # a plain click on a handle: that handle alone, its key still shows both handles
    _click(qtbot, editor, _pixel(editor, *_handle(editor, 2, "left")))
    assert document.selected_keys == {}
    assert document.selected_handles == {("ball", "x"): frozenset({(2, "left")})}
    item = editor.track_item("x")
    assert item.selected_handles == frozenset({(2, "left")})
    assert item.handle_rows().tolist() == [2]
    editor.grab().save("/tmp/shots/handle_selected.png")
    _click(qtbot, editor, _pixel(editor, *_handle(editor, 2, "right")), CTRL)
    assert document.selected_handles == {("ball", "x"): frozenset({(2, "left"), (2, "right")})}
    _click(qtbot, editor, _pixel(editor, 5.0, -1.5))  # empty space clears both
    assert document.selected_keys == {} and document.selected_handles == {}


def test_dragging_a_selected_handle_moves_every_selected_handle_one_undo_step(qtbot, editor):
    document = editor.document
    document.set_selection({("ball", "x"): {1, 2}}, {("ball", "x"): {(1, "right"), (2, "left")}})
    starts = {h: np.array(_handle(editor, *h)) for h in ((1, "right"), (2, "left"))}
    start = _pixel(editor, *_handle(editor, 1, "right"))
    end = start + QPoint(0, 40)
    _press(editor, start)
    for i in range(1, 5):
        _move_to(qtbot, editor, start + QPoint(0, 10 * i))
    _release(qtbot, editor, end)
    offset = np.subtract(_view(editor, end), _view(editor, start))
    expected = _x()
    for (index, side), point in sorted(starts.items()):
        expected.set_handle(index, side, point + offset)
    assert document.track("ball", "x") == expected
    assert document.undo_stack.count() == 1
    assert document.undo_stack.undoText() == "Move 2 handles"
    assert document.selected_handles == {("ball", "x"): frozenset({(1, "right"), (2, "left")})}
    document.undo()
    _assert_bit_identical(document.track("ball", "x"), _x())


def test_pressing_an_unselected_handle_drags_it_alone_and_esc_restores(qtbot, editor):
    document = editor.document
    document.set_selection({("ball", "x"): {1, 2}}, {("ball", "x"): {(1, "right")}})
    start = _pixel(editor, *_handle(editor, 2, "right"))
    _press(editor, start)
    _move_to(qtbot, editor, start + QPoint(0, 20))
    _move_to(qtbot, editor, start + QPoint(0, 40))
    assert document.selected_handles == {("ball", "x"): frozenset({(2, "right")})}
    track = document.track("ball", "x")
    np.testing.assert_array_equal(track.right_handles[1], _x().right_handles[1])
    assert track.right_handles[2, 1] != _x().right_handles[2, 1]
    qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)
    _assert_bit_identical(document.track("ball", "x"), _x())
    assert document.selected_handles == {("ball", "x"): frozenset({(1, "right")})}
    assert document.selected_keys == {("ball", "x"): frozenset({1, 2})}


def test_a_box_selects_the_shown_handles_inside_it_only_with_include_handles(qtbot, editor):
    document = editor.document
    document.set_selected_keys({("ball", "x"): {1}})
    left = _handle(editor, 1, "left")

    def box() -> None:
        # a box around the left handle of key 1 only (its key and right handle outside)
        start = _pixel(editor, left[0] - 0.8, left[1] + 0.3)
        end = _pixel(editor, left[0] + 0.8, left[1] - 0.3)
        _press(editor, start, SHIFT)
        _move_to(qtbot, editor, start + QPoint(4, 4), SHIFT)
        _move_to(qtbot, editor, end, SHIFT)
        _release(qtbot, editor, end, SHIFT)

    box()
    assert document.selected_handles == {}
    editor.include_handles_action.trigger()
    assert editor.box_includes_handles
    box()
    assert document.selected_handles == {("ball", "x"): frozenset({(1, "left")})}
    assert document.selected_keys == {("ball", "x"): frozenset({1})}


# --- snapping ----------------------------------------------------------------------------------


def _drag_key_to(qtbot, editor, frame, value, to_frame, to_value, modifiers=NO_MOD):
    start, end = _pixel(editor, frame, value), _pixel(editor, to_frame, to_value)
    _press(editor, start, modifiers)
    for i in range(1, 5):
        _move_to(qtbot, editor, start + (end - start) * (i / 4), modifiers)
    _release(qtbot, editor, end, modifiers)
    return np.subtract(_view(editor, end), _view(editor, start))


def test_the_snapping_menu_sets_how_a_key_drag_snaps(qtbot, editor):
    document = editor.document
    menu = editor.snapping_menu
    assert editor.snapping == "frame"
    assert editor.menu_action(menu, "frame").isChecked()
    assert menu in [a.menu() for a in editor.key_menu.actions() if a.menu()]

    editor.menu_action(menu, "second").trigger()  # 24 fps: a whole second is frame 0, 24, 48
    assert editor.snapping == "second" and editor.menu_action(menu, "second").isChecked()
    assert not editor.menu_action(menu, "frame").isChecked()
    _drag_key_to(qtbot, editor, 11.0, 5.0, 21.5, 4.6)
    x = document.track("ball", "x")
    assert x.frames[1] == 24.0 or x.frames[2] == 24.0
    document.undo()

    editor.menu_action(menu, "current-frame").trigger()
    document.set_current_frame(7.0)
    _drag_key_to(qtbot, editor, 11.0, 5.0, 14.3, 4.6)
    assert document.track("ball", "x").frames[1] == 7.0
    document.undo()

    editor.menu_action(menu, "nearest-key").trigger()  # y has a key at frame 16
    _drag_key_to(qtbot, editor, 11.0, 5.0, 15.2, 4.6)
    assert document.track("ball", "x").frames[1] == 16.0
    document.undo()

    editor.menu_action(menu, "value-grid").trigger()
    step = editor.value_step()
    offset = _drag_key_to(qtbot, editor, 11.0, 5.0, 12.4, 4.3)
    x = document.track("ball", "x")
    assert x.frames[1] == 12.0
    assert x.values[1] / step == pytest.approx(round(x.values[1] / step), abs=1e-9)
    assert abs(x.values[1] - (5.0 + offset[1])) <= step / 2 + 1e-9
    document.undo()

    editor.menu_action(menu, "none").trigger()
    offset = _drag_key_to(qtbot, editor, 11.0, 5.0, 12.4, 4.3)
    x = document.track("ball", "x")
    assert x.frames[1] == pytest.approx(11.0 + offset[0])
    assert x.values[1] == pytest.approx(5.0 + offset[1])
    document.undo()

    editor.menu_action(menu, "second").trigger()  # Ctrl frees any snapping
    offset = _drag_key_to(qtbot, editor, 11.0, 5.0, 12.4, 4.3, CTRL)
    assert document.track("ball", "x").frames[1] == pytest.approx(11.0 + offset[0])


def test_set_snapping_refuses_an_unknown_mode(editor):
    with pytest.raises(ValueError, match="snapping: expected one of"):
        editor.set_snapping("grid")
    assert editor.snapping == "frame"
