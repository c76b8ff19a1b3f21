"""The graph editor as an animator uses it: real mouse and key events at on-screen positions."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QMouseEvent
from PySide6.QtWidgets import QApplication, QStyle, QStyleOptionViewItem

from app.document import Document
from app.views.frame_axis import FrameAxis
from app.views.graph_editor import GraphEditor
from app.views.graph_editor.items import key_continuity
from core.scene import Scene, SceneObject
from core.scene_io import scene_to_dict
from core.timing import EaseTiming
from core.track import Track
from tests.app._gui import PaintLog, send_wheel, shown_graph_editor

NO_MOD = Qt.KeyboardModifier.NoModifier
LEFT = Qt.MouseButton.LeftButton
NO_BUTTON = Qt.MouseButton.NoButton


def _scene() -> Scene:
    x = Track.from_keys([1.0, 11.0, 21.0], [0.0, 5.0, 2.0])
    y = Track.from_keys([1.0, 21.0], [-1.0, -1.0], interpolation="linear")
    ball = SceneObject("ball", tracks={"x": x, "y": y})
    return Scene(frame_range=(1.0, 30.0), objects=[ball])


@pytest.fixture
def editor(qtbot):
    document = Document(_scene())
    document.set_selected_object("ball")
    return _shown(qtbot, document)


def _shown(
    qtbot, document: Document, size: tuple[int, int] = (900, 480), settle: bool = False
) -> GraphEditor:
    """A graph editor on the document, shown at ``size``, everything framed; with ``settle``,
    painted and laid out until nothing is left to paint (tests that count paints)."""
    widget = GraphEditor(document)
    qtbot.addWidget(widget)
    widget.resize(*size)
    widget.show()
    qtbot.waitExposed(widget)
    widget.frame_all()
    if settle:
        _settle(widget)
    else:
        QApplication.processEvents()
    return widget


def _pixel(editor: GraphEditor, frame: float, value: float) -> QPoint:
    return editor.view_to_widget(frame, value)


def _view(editor: GraphEditor, pixel: QPoint) -> QPointF:
    return editor.view_box.mapSceneToView(editor.plot.mapToScene(pixel))


def _send(editor, kind, pixel: QPoint, button=LEFT, buttons=LEFT, modifiers=NO_MOD) -> None:
    viewport = editor.plot.viewport()
    local = QPointF(pixel)
    event = QMouseEvent(
        kind, local, QPointF(viewport.mapToGlobal(pixel)), button, buttons, modifiers
    )
    QApplication.sendEvent(viewport, event)


def _drag(qtbot, editor, start: QPoint, end: QPoint, modifiers=NO_MOD, steps=6, release=True):
    """Press at start, move in steps (pyqtgraph drops moves closer than 10 ms), release at end."""
    _send(editor, QEvent.Type.MouseButtonPress, start, modifiers=modifiers)
    for i in range(1, steps + 1):
        qtbot.wait(15)
        p = start + (end - start) * (i / steps)
        _send(editor, QEvent.Type.MouseMove, p, button=Qt.MouseButton.NoButton, modifiers=modifiers)
    if release:
        qtbot.wait(15)
        _send(editor, QEvent.Type.MouseButtonRelease, end, buttons=Qt.MouseButton.NoButton,
              modifiers=modifiers)  # fmt: skip


def _click(qtbot, editor, pixel: QPoint, modifiers=NO_MOD) -> None:
    _send(editor, QEvent.Type.MouseButtonPress, pixel, modifiers=modifiers)
    _send(editor, QEvent.Type.MouseButtonRelease, pixel, buttons=Qt.MouseButton.NoButton,
          modifiers=modifiers)  # fmt: skip
    qtbot.wait(1)


def _double_click(qtbot, editor, pixel: QPoint) -> None:
    _click(qtbot, editor, pixel)
    _send(editor, QEvent.Type.MouseButtonDblClick, pixel)
    _send(editor, QEvent.Type.MouseButtonRelease, pixel, buttons=Qt.MouseButton.NoButton)
    qtbot.wait(1)


def _track(editor, channel="x") -> Track:
    return editor.document.track("ball", channel)


# --- drawing ---------------------------------------------------------------------------------


def test_channel_list_shows_the_selected_objects_tracks_in_axis_colours(editor):
    names = [
        editor.channel_list.topLevelItem(i).text(0)
        for i in range(editor.channel_list.topLevelItemCount())
    ]
    assert names == ["x", "y"]
    assert editor.track_item("x").colour == QColor("#e5484d")
    assert editor.track_item("y").colour == QColor("#46a758")


def test_curve_is_sampled_over_the_visible_range_at_two_samples_per_pixel(editor):
    frames, values = editor.track_item("x").samples
    (x0, x1), _ = editor.view_box.viewRange()
    assert frames[0] == pytest.approx(x0) and frames[-1] == pytest.approx(x1)
    assert frames.size >= 2 * editor.view_box.width() - 1
    np.testing.assert_allclose(values, _track(editor).evaluate(frames))


def test_keys_are_drawn_where_the_model_puts_them_and_selected_keys_in_selection_colour(editor):
    editor.document.set_selected_keys({("ball", "x"): {1}})
    QApplication.processEvents()
    image = editor.plot.viewport().grab().toImage()
    # the grid is drawn faintly over the plot, so compare colours loosely
    key = image.pixelColor(_pixel(editor, 11.0, 5.0))
    assert key.red() > 200 and 130 < key.green() < 200 and key.blue() < 80  # selection orange
    free = image.pixelColor(_pixel(editor, 21.0, 2.0))
    assert free.red() > 170 and abs(free.red() - free.blue()) < 30  # unselected: light grey


# --- dragging keys ---------------------------------------------------------------------------


def test_dragging_a_key_moves_it_snapped_as_one_undo_step_and_undo_restores_exactly(qtbot, editor):
    before = _track(editor).copy()
    start = _pixel(editor, 11.0, 5.0)
    end = _pixel(editor, 15.3, 6.0)
    _drag(qtbot, editor, start, end)
    track = _track(editor)
    expected_dv = _view(editor, end).y() - _view(editor, start).y()
    assert track.frames[1] == 15.0
    assert track.values[1] == pytest.approx(5.0 + expected_dv, abs=1e-12)
    stack = editor.document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Move 1 key"
    stack.undo()
    assert _track(editor) == before
    stack.redo()
    assert _track(editor).frames[1] == 15.0


def test_two_drags_are_two_undo_steps(qtbot, editor):
    _drag(qtbot, editor, _pixel(editor, 11.0, 5.0), _pixel(editor, 13.0, 5.0))
    _drag(qtbot, editor, _pixel(editor, 13.0, 5.0), _pixel(editor, 16.0, 5.0))
    assert editor.document.undo_stack.count() == 2
    assert _track(editor).frames[1] == 16.0


def test_ctrl_drag_is_not_snapped_to_whole_frames(qtbot, editor):
    start = _pixel(editor, 11.0, 5.0)
    end = _pixel(editor, 15.3, 5.0)
    _drag(qtbot, editor, start, end, modifiers=Qt.KeyboardModifier.ControlModifier)
    expected = 11.0 + _view(editor, end).x() - _view(editor, start).x()
    assert _track(editor).frames[1] == pytest.approx(expected, abs=1e-9)
    assert _track(editor).frames[1] != round(_track(editor).frames[1])


def test_shift_drag_locks_to_the_axis_it_starts_along(qtbot, editor):
    start = _pixel(editor, 11.0, 5.0)
    _drag(
        qtbot, editor, start, start + QPoint(90, -20), modifiers=Qt.KeyboardModifier.ShiftModifier
    )
    track = _track(editor)
    assert track.values[1] == 5.0
    assert track.frames[1] > 11.0


def test_dragging_a_selected_key_moves_every_selected_key(qtbot, editor):
    editor.document.set_selected_keys({("ball", "x"): {0, 1}, ("ball", "y"): {1}})
    _drag(qtbot, editor, _pixel(editor, 11.0, 5.0), _pixel(editor, 14.0, 5.0))
    assert list(_track(editor, "x").frames) == [4.0, 14.0, 21.0]
    assert list(_track(editor, "y").frames) == [1.0, 24.0]
    stack = editor.document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Move 3 keys"


def test_esc_cancels_a_drag_and_leaves_no_undo_step(qtbot, editor):
    before = _track(editor).copy()
    start = _pixel(editor, 11.0, 5.0)
    end = _pixel(editor, 17.0, 3.0)
    _drag(qtbot, editor, start, end, release=False)
    assert _track(editor).frames[1] == 17.0
    qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)
    assert _track(editor) == before
    _send(editor, QEvent.Type.MouseMove, end + QPoint(30, 0), button=Qt.MouseButton.NoButton)
    _send(editor, QEvent.Type.MouseButtonRelease, end, buttons=Qt.MouseButton.NoButton)
    assert _track(editor) == before
    assert editor.document.undo_stack.count() == 0


def test_the_frame_line_followed_at_playback_is_the_line_set_from_scratch(qtbot, editor):
    """``follow`` keeps the line's bounds and its label's place (valid for a still view): each
    frame shows what pyqtgraph's ``setValue`` shows, pixel for pixel."""
    line = editor.frame_line
    editor.document.set_current_frame(2.0)
    QApplication.processEvents()
    for frame in (3.0, 4.5, 9.0, 17.0, 18.0, 1.0):  # across the middle of the view and back
        editor.document.set_current_frame(frame)
        QApplication.processEvents()
        followed = (line.value(), QRectF(line.boundingRect()), line.label.toPlainText())
        label_at = line.label.scenePos()
        shown = editor.grab().toImage()
        line.setValue(frame + 1.0)  # pyqtgraph's own way: bounds and label placed again
        line.setValue(frame)
        QApplication.processEvents()
        assert line.pos() == QPointF(frame, 0.0)
        assert (line.value(), line.boundingRect(), line.label.toPlainText()) == followed
        assert line.label.scenePos() == label_at
        assert editor.grab().toImage() == shown, f"frame {frame}"
    assert line.value() == 1.0


def test_dragging_the_current_frame_line_scrubs(qtbot, editor):
    editor.document.set_current_frame(5.0)
    QApplication.processEvents()
    start = _pixel(editor, 5.0, 1.0)
    end = _pixel(editor, 9.2, 1.0)
    _drag(qtbot, editor, start, end)
    assert editor.document.current_frame == 9.0
    assert editor.frame_line.value() == 9.0
    editor.document.set_current_frame(12.0)
    assert editor.frame_line.value() == 12.0
    assert editor.frame_line.label.textItem.toPlainText() == "12"
    assert editor.document.undo_stack.count() == 0


# --- handles ---------------------------------------------------------------------------------


def test_dragging_a_tangent_handle_sets_it_through_the_model(qtbot, editor):
    _click(qtbot, editor, _pixel(editor, 11.0, 5.0))
    assert editor.document.selected_keys == {("ball", "x"): frozenset({1})}
    handle = _track(editor).right_handles[1]
    start = _pixel(editor, *handle)
    end = start + QPoint(10, -40)
    _drag(qtbot, editor, start, end)
    offset = _view(editor, end) - _view(editor, start)
    expected = _scene().objects["ball"].tracks["x"]
    expected.set_handle(1, "right", (handle[0] + offset.x(), handle[1] + offset.y()))
    assert _track(editor) == expected
    assert _track(editor).tangents[1] == "aligned"
    assert editor.document.undo_stack.text(0) == "Move handle"
    editor.document.undo_stack.undo()
    assert _track(editor) == _scene().objects["ball"].tracks["x"]


# --- selection, delete, insert -----------------------------------------------------------------


def test_click_selects_shift_adds_ctrl_toggles_and_empty_click_clears(qtbot, editor):
    document = editor.document
    _click(qtbot, editor, _pixel(editor, 1.0, 0.0))
    assert document.selected_keys == {("ball", "x"): frozenset({0})}
    _click(qtbot, editor, _pixel(editor, 21.0, 2.0), Qt.KeyboardModifier.ShiftModifier)
    assert document.selected_keys == {("ball", "x"): frozenset({0, 2})}
    _click(qtbot, editor, _pixel(editor, 1.0, 0.0), Qt.KeyboardModifier.ControlModifier)
    assert document.selected_keys == {("ball", "x"): frozenset({2})}
    _click(qtbot, editor, _pixel(editor, 16.0, 0.5))
    assert document.selected_keys == {}


def test_box_select_then_delete_removes_the_boxed_keys(qtbot, editor):
    _drag(qtbot, editor, _pixel(editor, 8.0, 5.25), _pixel(editor, 23.0, 1.0))
    assert editor.document.selected_keys == {("ball", "x"): frozenset({1, 2})}
    qtbot.keyClick(editor.plot, Qt.Key.Key_Delete)
    assert list(_track(editor).frames) == [1.0]
    assert editor.document.undo_stack.text(0) == "Delete 2 keys"


def test_locked_and_hidden_channels_cannot_be_picked(qtbot, editor):
    editor.set_channel_locked("x", True)
    assert editor.document.is_locked("ball", "x")  # the lock is the document's
    _click(qtbot, editor, _pixel(editor, 11.0, 5.0))
    assert editor.document.selected_keys == {}
    editor.set_channel_locked("x", False)
    editor.set_channel_visible("x", False)
    assert editor.track_item("x") is None
    _click(qtbot, editor, _pixel(editor, 11.0, 5.0))
    assert editor.document.selected_keys == {}


def test_double_click_on_a_curve_inserts_a_key_on_it(qtbot, editor):
    on_curve = float(_track(editor).evaluate(6.0))
    _double_click(qtbot, editor, _pixel(editor, 6.0, on_curve))
    track = _track(editor)
    assert list(track.frames) == [1.0, 6.0, 11.0, 21.0]
    assert track.values[1] == pytest.approx(on_curve, abs=1e-9)
    assert editor.document.selected_keys == {("ball", "x"): frozenset({1})}
    row = editor.channel_list.topLevelItem(0)
    assert row.text(0) == "x" and row.toolTip(0) == "ball.x: 4 keys"  # the count follows
    editor.document.undo()
    assert row.toolTip(0) == "ball.x: 3 keys"


def test_i_inserts_keys_at_the_current_frame(qtbot, editor):
    editor.document.set_current_frame(16.0)
    qtbot.keyClick(editor.plot, Qt.Key.Key_I)
    assert 16.0 in _track(editor, "x").frames and 16.0 in _track(editor, "y").frames
    assert editor.document.undo_stack.count() == 1
    # the new keys are selected, and are again after an undo and a redo
    document = editor.document
    new = {
        ("ball", channel): frozenset({int(np.flatnonzero(_track(editor, channel).frames == 16)[0])})
        for channel in ("x", "y")
    }
    assert document.selected_keys == new
    document.undo()
    assert document.selected_keys == {}
    document.redo()
    assert document.selected_keys == new
    assert editor.track_item("x").selected == new["ball", "x"]


def test_copy_and_paste_put_keys_at_the_current_frame(qtbot, editor):
    editor.document.set_selected_keys({("ball", "x"): {1, 2}})
    qtbot.keyClick(editor.plot, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    editor.document.set_current_frame(25.0)
    qtbot.keyClick(editor.plot, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    track = _track(editor)
    assert list(track.frames) == [1.0, 11.0, 21.0, 25.0, 35.0]
    assert list(track.values[3:]) == [5.0, 2.0]


# --- menus -----------------------------------------------------------------------------------


# Offscreen Qt cannot raise a popup or grab the keyboard for it; the menu still opens.
POPUP = pytest.mark.qt_log_ignore("This plugin does not support")


@POPUP
def test_t_opens_the_interpolation_menu_and_its_action_sets_the_interpolation(qtbot, editor):
    _click(qtbot, editor, _pixel(editor, 1.0, 0.0))
    qtbot.keyClick(editor.plot, Qt.Key.Key_T)
    menu = editor.interpolation_menu
    assert menu.isVisible()
    action = editor.menu_action(menu, "sine-in-out")
    assert not action.icon().isNull()
    action.trigger()
    menu.hide()
    assert _track(editor).interpolations[0] == "sine-in-out"
    assert editor.document.undo_stack.count() == 1


@POPUP
def test_v_opens_the_tangent_menu_and_its_action_sets_the_mode(qtbot, editor):
    _click(qtbot, editor, _pixel(editor, 11.0, 5.0))
    qtbot.keyClick(editor.plot, Qt.Key.Key_V)
    menu = editor.tangent_menu
    assert menu.isVisible()
    editor.menu_action(menu, "flat").trigger()
    menu.hide()
    track = _track(editor)
    assert track.tangents[1] == "flat"
    assert track.left_handles[1][1] == track.right_handles[1][1] == 5.0


# --- view ------------------------------------------------------------------------------------


def test_home_frames_all_and_f_frames_the_selection(qtbot, editor):
    editor.view_box.setRange(xRange=(500.0, 600.0), yRange=(50.0, 60.0), padding=0)
    qtbot.keyClick(editor.plot, Qt.Key.Key_Home)
    (x0, x1), (y0, y1) = editor.view_box.viewRange()
    assert x0 < 1.0 and x1 > 21.0 and y0 < 0.0 and y1 > 5.0
    editor.document.set_selected_keys({("ball", "x"): {2}})
    qtbot.keyClick(editor.plot, Qt.Key.Key_F)
    (x0, x1), _ = editor.view_box.viewRange()
    assert x0 > 11.0 and x1 < 40.0


def _framed(frames: float) -> float:
    """The frames shown for bounds this wide: 5 % each side, at least one frame."""
    return frames + 2.0 * max(0.05 * frames, 1.0)


def test_home_and_f_frame_the_tracks_bounds_with_a_margin(editor):
    track = _track(editor)
    editor.document.set_selected_keys({("ball", "x"): {1, 2}})
    editor.frame_selection()
    (x0, x1), (y0, y1) = editor.view_box.viewRange()
    (lo_f, lo_v), (hi_f, hi_v) = track.bounds([1, 2])
    assert x0 < lo_f and hi_f < x1 and y0 < lo_v and hi_v < y1
    assert x1 - x0 == pytest.approx(_framed(hi_f - lo_f), rel=1e-6)
    assert y1 - y0 == pytest.approx(1.16 * (hi_v - lo_v), rel=1e-6)  # 8 % each side
    editor.frame_all()
    (x0, x1), (y0, y1) = editor.view_box.viewRange()
    corners = np.concatenate([_track(editor, c).bounds() for c in ("x", "y")])
    (lo_f, lo_v), (hi_f, hi_v) = corners.min(axis=0), corners.max(axis=0)
    assert x1 - x0 == pytest.approx(_framed(hi_f - lo_f), rel=1e-6)
    assert y1 - y0 == pytest.approx(1.16 * (hi_v - lo_v), rel=1e-6)


# --- the shared frame axis -------------------------------------------------------------------


def test_with_a_frame_axis_the_plot_follows_it_and_drives_it(qtbot):
    document = Document(_scene())
    document.set_selected_object("ball")
    axis = FrameAxis(-4.0, 40.0)
    widget = GraphEditor(document, frame_axis=axis)
    qtbot.addWidget(widget)
    widget.resize(900, 480)
    widget.show()
    qtbot.waitExposed(widget)
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert (x0, x1) == pytest.approx((-4.0, 40.0))  # it joins the shared frames
    assert y0 < -1.0 and y1 > 5.0  # and frames the values
    axis.set_range(5.0, 25.0)
    assert widget.view_box.viewRange()[0] == pytest.approx([5.0, 25.0])
    frames, _ = widget.track_item("x").samples
    assert frames[0] == pytest.approx(5.0) and frames[-1] == pytest.approx(25.0)
    send_wheel(widget.plot.viewport(), QPointF(widget.view_to_widget(15.0, 0.0)), 1)
    assert axis.range == pytest.approx(tuple(widget.view_box.viewRange()[0]))
    assert axis.range[1] - axis.range[0] < 20.0  # zoomed in
    qtbot.keyClick(widget.plot, Qt.Key.Key_Home)
    assert axis.range == pytest.approx(tuple(widget.view_box.viewRange()[0]))
    assert axis.range[0] < 1.0 and axis.range[1] > 21.0


# --- continuity badges -------------------------------------------------------------------------


def test_continuity_of_straight_lines_and_a_kink_and_a_step():
    straight = Track.from_keys([0.0, 1.0, 3.0], [0.0, 1.0, 3.0], interpolation="linear")
    assert key_continuity(straight) == ["", "C2", ""]
    kink = Track.from_keys([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], interpolation="linear")
    assert key_continuity(kink) == ["", "C0", ""]
    step = Track.from_keys([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], interpolation="constant")
    assert key_continuity(step) == ["", "none", ""]


def test_aligned_handles_of_unequal_frame_speed_are_g1_and_equal_ones_c1():
    left, right = [[-1.0, 0.0], [0.0, 0.0], [1.0, 1.0]], [[0.0, 0.0], [2.0, 2.0], [1.0, 1.0]]
    frames, values = [-3.0, 1.0, 4.0], [0.0, 1.0, 1.0]
    # handles at thirds of the gaps with one slope: C1; twice the frame reach on the right: G1
    left = [[-4.0, 0.0], [1.0 - 4.0 / 3.0, 1.0 - 4.0 / 3.0], [4.0, 1.0]]
    right = [[-2.0, 0.0], [2.0, 2.0], [5.0, 1.0]]
    c1 = Track.from_keys(frames, values, tangent="free", left=left, right=right)
    assert key_continuity(c1)[1] in ("C1", "C2")
    right[1] = [1.0 + 2.0, 1.0 + 2.0]
    g1 = Track.from_keys(frames, values, tangent="free", left=left, right=right)
    assert key_continuity(g1)[1] == "G1"


def test_badges_are_drawn_next_to_interior_keys(editor):
    assert editor.track_item("x").labels[0] == "" and editor.track_item("x").labels[2] == ""
    assert editor.track_item("x").labels[1] in ("C1", "C2", "G1")


# --- the showcase scene --------------------------------------------------------------------------


def test_screenshot_of_the_showcase_tracks(qtbot):
    document = Document(Scene.load("resources/examples/showcase.json"))
    document.set_selected_object("beacon")
    widget = _shown(qtbot, document, (1000, 500))
    hue = document.track("beacon", "hue")
    document.set_selected_keys({("beacon", "hue"): set(range(len(hue)))})
    QApplication.processEvents()
    image = widget.grab()
    image.save("/tmp/graph_editor_showcase.png")
    assert widget.visible_channels() == list(document.scene_object("beacon").tracks)
    plot = widget.plot.grab().toImage()
    colours = {plot.pixelColor(x, y).name() for x in range(0, plot.width(), 3)
               for y in range(0, plot.height(), 3)}  # fmt: skip
    assert "#ffb224" in colours


# --- several objects -----------------------------------------------------------------------------


def _two_scene() -> Scene:
    scene = _scene()
    cube = SceneObject(
        "cube",
        tracks={
            "x": Track.from_keys([5.0, 25.0], [8.0, 9.0]),
            "bank": Track.from_keys([3.0, 15.0], [-3.0, -2.0], interpolation="linear"),
        },
    )
    scene.add_object(cube)
    return scene


@pytest.fixture
def two(qtbot):
    """The editor with ball (x, y) and cube (x, bank) selected, cube active."""
    document = Document(_two_scene())
    document.set_selected_objects(["ball", "cube"])
    return _shown(qtbot, document)


def _labels(editor) -> list[str]:
    rows = editor.channel_list
    return [rows.topLevelItem(i).text(0) for i in range(rows.topLevelItemCount())]


def _row(editor, obj: str, channel: str):
    rows = editor.channel_list
    for i in range(rows.topLevelItemCount()):
        if rows.topLevelItem(i).data(0, Qt.ItemDataRole.UserRole) == (obj, channel):
            return rows.topLevelItem(i)
    raise KeyError((obj, channel))


def _click_check(qtbot, editor, obj: str, channel: str, column: int) -> None:
    """Click the check box of a channel row's Show (1) or Lock (2) column, as a user does."""
    tree = editor.channel_list
    index = tree.indexFromItem(_row(editor, obj, channel), column)
    option = QStyleOptionViewItem()
    option.initFrom(tree.viewport())
    option.rect = tree.visualRect(index)
    option.features |= QStyleOptionViewItem.ViewItemFeature.HasCheckIndicator
    box = tree.style().subElementRect(QStyle.SubElement.SE_ItemViewItemCheckIndicator, option, tree)
    assert box.isValid() and option.rect.contains(box.center())
    qtbot.mouseClick(tree.viewport(), LEFT, NO_MOD, box.center())


def test_the_channel_list_shows_every_selected_objects_tracks_labelled_by_object(two):
    assert _labels(two) == ["ball.x", "ball.y", "cube.x", "cube.bank"]
    assert two.object_names == ("ball", "cube")
    assert two.visible_tracks() == [("ball", "x"), ("ball", "y"), ("cube", "x"), ("cube", "bank")]
    red, green = QColor("#e5484d"), QColor("#46a758")
    assert two.track_item("x", "ball").colour == red
    assert two.track_item("x", "cube").colour == red  # x is red whichever object it belongs to
    assert two.track_item("y", "ball").colour == green
    assert two.track_item("bank", "cube").colour not in (red, green, QColor("#3e8ef7"))
    assert two.track_item("x") is two.track_item("x", "cube")  # no object: the active one
    assert _row(two, "cube", "bank").toolTip(0) == "cube.bank: 2 keys"


def test_a_single_selected_object_keeps_plain_channel_labels(two):
    two.document.set_selected_object("ball")
    assert _labels(two) == ["x", "y"]
    assert two.object_names == ("ball",)
    two.document.set_selected_objects(["cube", "ball"])
    assert _labels(two) == ["cube.x", "cube.bank", "ball.x", "ball.y"]  # in selection order
    two.document.set_selected_objects([])
    assert _labels(two) == [] and two.object_name is None


def test_keys_of_every_shown_object_are_drawn(two):
    two.document.set_selected_keys({("cube", "x"): {0}})
    QApplication.processEvents()
    image = two.plot.viewport().grab().toImage()
    selected = image.pixelColor(_pixel(two, 5.0, 8.0))
    assert selected.red() > 200 and 130 < selected.green() < 200 and selected.blue() < 80
    plain = image.pixelColor(_pixel(two, 3.0, -3.0))  # cube.bank's first key
    assert plain.red() > 170 and abs(plain.red() - plain.blue()) < 30
    ball = image.pixelColor(_pixel(two, 11.0, 5.0))
    assert ball.red() > 170 and abs(ball.red() - ball.blue()) < 30


def test_clicking_keys_of_two_objects_selects_them_together(qtbot, two):
    document = two.document
    _click(qtbot, two, _pixel(two, 25.0, 9.0))
    assert document.selected_keys == {("cube", "x"): frozenset({1})}
    _click(qtbot, two, _pixel(two, 11.0, 5.0), Qt.KeyboardModifier.ShiftModifier)
    assert document.selected_keys == {
        ("cube", "x"): frozenset({1}),
        ("ball", "x"): frozenset({1}),
    }
    _click(qtbot, two, _pixel(two, 25.0, 9.0), Qt.KeyboardModifier.ControlModifier)
    assert document.selected_keys == {("ball", "x"): frozenset({1})}


def test_dragging_keys_of_two_objects_is_one_undo_step_that_undo_restores(qtbot, two):
    document = two.document
    ball, cube = document.track("ball", "x").copy(), document.track("cube", "bank").copy()
    document.set_selected_keys({("ball", "x"): {1}, ("cube", "bank"): {1}})
    start, end = _pixel(two, 11.0, 5.0), _pixel(two, 14.2, 5.0)
    _drag(qtbot, two, start, end)
    dvalue = _view(two, end).y() - _view(two, start).y()
    assert document.track("ball", "x").frames.tolist() == [1.0, 14.0, 21.0]
    assert document.track("cube", "bank").frames.tolist() == [3.0, 18.0]
    assert document.track("cube", "bank").values[1] == pytest.approx(-2.0 + dvalue, abs=1e-12)
    stack = document.undo_stack
    assert stack.count() == 1 and stack.text(0) == "Move 2 keys"
    stack.undo()
    assert document.track("ball", "x") == ball and document.track("cube", "bank") == cube
    # the curves redraw from the restored tracks
    assert two.track_item("bank", "cube").track.frames.tolist() == [3.0, 15.0]
    stack.redo()
    assert document.track("cube", "bank").frames.tolist() == [3.0, 18.0]


def test_dragging_a_handle_of_the_second_object(qtbot, two):
    document = two.document
    _click(qtbot, two, _pixel(two, 25.0, 9.0))
    handle = document.track("cube", "x").left_handles[1]
    start = _pixel(two, *handle)
    _drag(qtbot, two, start, start + QPoint(0, -30))
    assert document.track("cube", "x").left_handles[1][1] > handle[1]
    assert document.track("ball", "x") == _scene().objects["ball"].tracks["x"]
    assert document.undo_stack.text(0) == "Move handle"


def test_box_select_across_objects_then_delete_is_one_step(qtbot, two):
    document = two.document
    # frames 9..27, values 1.5..9.5: ball.x keys 1 and 2 (11, 5) (21, 2), cube.x key 1 (25, 9)
    _drag(qtbot, two, _pixel(two, 9.0, 9.5), _pixel(two, 27.0, 1.5))
    assert document.selected_keys == {
        ("ball", "x"): frozenset({1, 2}),
        ("cube", "x"): frozenset({1}),
    }
    before = scene_to_dict(document.scene)
    qtbot.keyClick(two.plot, Qt.Key.Key_Delete)
    assert document.track("ball", "x").frames.tolist() == [1.0]
    assert document.track("cube", "x").frames.tolist() == [5.0]
    assert document.undo_stack.count() == 1 and document.undo_stack.text(0) == "Delete 3 keys"
    document.undo()
    assert scene_to_dict(document.scene) == before


def test_show_and_lock_toggles_work_per_object_from_the_channel_list(qtbot, two):
    document = two.document
    _click_check(qtbot, two, "cube", "x", 2)  # lock cube.x, not ball.x
    assert two.is_locked("x", "cube") and not two.is_locked("x", "ball")
    assert _row(two, "cube", "x").checkState(2) == Qt.CheckState.Checked
    _drag(qtbot, two, _pixel(two, 9.0, 9.5), _pixel(two, 27.0, 1.5))
    assert document.selected_keys == {("ball", "x"): frozenset({1, 2})}
    _click(qtbot, two, _pixel(two, 25.0, 9.0))
    assert document.selected_keys == {}
    _click_check(qtbot, two, "ball", "x", 1)  # hide ball.x
    assert two.track_item("x", "ball") is None
    assert two.visible_tracks() == [("ball", "y"), ("cube", "x"), ("cube", "bank")]
    _click(qtbot, two, _pixel(two, 11.0, 5.0))
    assert document.selected_keys == {}
    _click_check(qtbot, two, "ball", "x", 1)  # show it again: back in its place and colour
    assert two.visible_tracks() == [("ball", "x"), ("ball", "y"), ("cube", "x"), ("cube", "bank")]
    assert two.track_item("x", "ball").colour == QColor("#e5484d")
    assert _labels(two) == ["ball.x", "ball.y", "cube.x", "cube.bank"]
    two.set_channel_locked("x", False, "cube")
    _click(qtbot, two, _pixel(two, 25.0, 9.0))
    assert document.selected_keys == {("cube", "x"): frozenset({1})}
    with pytest.raises(ValueError, match="channel"):
        two.set_channel_visible("bank", False, "ball")


def test_a_lock_set_in_the_document_shows_in_the_list_and_dims_the_curve(qtbot, two):
    document = two.document
    document.set_locked("cube", "x", True)  # as another view would
    assert _row(two, "cube", "x").checkState(2) == Qt.CheckState.Checked
    assert two.is_locked("x", "cube") and two.track_item("x", "cube").locked
    keyed = two.track_item("x", "cube").curve_pens()["keyed"].color().alpha()
    assert keyed < 255
    _click(qtbot, two, _pixel(two, 25.0, 9.0))
    assert document.selected_keys == {}
    document.set_selected_keys({("cube", "x"): {1}})
    qtbot.keyClick(two.plot, Qt.Key.Key_Delete)
    assert len(document.track("cube", "x")) == 2 and document.undo_stack.count() == 0
    document.set_locked("cube", "x", False)
    assert _row(two, "cube", "x").checkState(2) == Qt.CheckState.Unchecked
    assert not two.track_item("x", "cube").locked


def test_a_lock_toggled_in_the_list_locks_the_track_in_the_document(qtbot, two):
    _click_check(qtbot, two, "ball", "y", 2)
    assert two.document.locked_tracks == {("ball", "y")}
    _click_check(qtbot, two, "ball", "y", 2)
    assert two.document.locked_tracks == frozenset()


def test_flags_survive_while_the_object_stays_selected(two):
    two.set_channel_visible("bank", False, "cube")
    two.document.set_selected_object("cube")
    assert _labels(two) == ["x", "bank"]
    assert two.track_item("bank") is None  # still hidden, now shown alone
    assert _row(two, "cube", "bank").checkState(1) == Qt.CheckState.Unchecked


def test_double_click_on_the_second_objects_curve_inserts_on_it(qtbot, two):
    on_curve = float(two.document.track("cube", "bank").evaluate(9.0))
    _double_click(qtbot, two, _pixel(two, 9.0, on_curve))
    track = two.document.track("cube", "bank")
    assert track.frames.tolist() == [3.0, 9.0, 15.0]
    assert track.values[1] == pytest.approx(on_curve, abs=1e-9)
    assert two.document.selected_keys == {("cube", "bank"): frozenset({1})}
    assert len(two.document.track("ball", "x")) == 3


def test_i_inserts_on_the_rows_chosen_else_on_the_active_objects_channels(qtbot, two):
    document = two.document
    document.set_current_frame(17.0)
    _row(two, "cube", "bank").setSelected(True)
    _row(two, "ball", "y").setSelected(True)
    qtbot.keyClick(two.plot, Qt.Key.Key_I)
    assert 17.0 in document.track("cube", "bank").frames
    assert 17.0 in document.track("ball", "y").frames
    assert 17.0 not in document.track("ball", "x").frames
    assert document.undo_stack.text(0) == "Insert 2 keys"
    two.channel_list.clearSelection()
    document.set_current_frame(19.0)
    active = document.selected_object
    assert active in ("ball", "cube")
    qtbot.keyClick(two.plot, Qt.Key.Key_I)
    shown = two.visible_tracks()
    for obj, channel in shown:
        assert (19.0 in document.track(obj, channel).frames) == (obj == active)
    count = sum(obj == active for obj, _ in shown)
    assert document.undo_stack.text(1) == f"Insert {count} key" + ("s" if count > 1 else "")


def test_paste_goes_back_to_the_copied_tracks_or_by_channel_name_to_other_objects(qtbot, two):
    document = two.document
    document.set_selected_keys({("ball", "x"): {1}, ("cube", "bank"): {0}})
    qtbot.keyClick(two.plot, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    document.set_current_frame(40.0)
    qtbot.keyClick(two.plot, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    # the earliest copied key (cube.bank at 3) lands at 40, ball.x's (at 11) 8 frames later
    assert document.track("cube", "bank").frames.tolist() == [3.0, 15.0, 40.0]
    assert document.track("ball", "x").frames.tolist() == [1.0, 11.0, 21.0, 48.0]
    assert document.track("cube", "x").frames.tolist() == [5.0, 25.0]
    assert document.undo_stack.text(0) == "Paste 2 keys" and document.undo_stack.count() == 1
    # the pasted keys of both channels are the selection, after an undo and a redo too
    pasted = {("cube", "bank"): frozenset({2}), ("ball", "x"): frozenset({3})}
    assert document.selected_keys == pasted
    document.undo()
    document.redo()
    assert document.selected_keys == pasted
    document.set_selected_keys({("ball", "x"): {0}})
    qtbot.keyClick(two.plot, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    document.set_selected_object("cube")
    document.set_current_frame(30.0)
    qtbot.keyClick(two.plot, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    assert document.track("cube", "x").frames.tolist() == [5.0, 25.0, 30.0]
    assert document.track("cube", "x").values[2] == 0.0


def test_home_frames_the_keys_of_every_shown_object(qtbot, two):
    two.view_box.setRange(xRange=(500.0, 600.0), yRange=(50.0, 60.0), padding=0)
    qtbot.keyClick(two.plot, Qt.Key.Key_Home)
    (x0, x1), (y0, y1) = two.view_box.viewRange()
    assert x0 < 1.0 and x1 > 25.0 and y0 < -3.0 and y1 > 9.0


def test_screenshot_of_two_showcase_objects(qtbot):
    document = Document(Scene.load("resources/examples/showcase.json"))
    document.set_selected_objects(["glider", "propeller"])
    widget = _shown(qtbot, document, (1000, 500))
    document.set_selected_keys({("glider", "wing_flap"): {1}, ("propeller", "z"): {0}})
    QApplication.processEvents()
    widget.grab().save("/tmp/graph_editor_two_objects.png")
    expected = [f"glider.{c}" for c in document.scene_object("glider").tracks]
    expected += [f"propeller.{c}" for c in document.scene_object("propeller").tracks]
    assert _labels(widget) == expected
    assert len(widget.visible_tracks()) == len(expected)
    tree = widget.channel_list
    assert tree.columnWidth(0) >= tree.sizeHintForColumn(0)  # the list widened: nothing elided
    assert tree.width() < widget.width() * 0.45
    plot = widget.plot.grab().toImage()
    pixel = plot.pixelColor(widget.view_to_widget(7.0, 1.0))  # glider.wing_flap's selected key
    assert pixel.red() > 200 and 130 < pixel.green() < 200 and pixel.blue() < 80


def test_the_channel_list_widens_for_object_labels_but_keeps_a_width_the_user_drags(qtbot, two):
    tree = two.channel_list
    assert tree.columnWidth(0) >= tree.sizeHintForColumn(0)  # "cube.bank" is not elided
    from app.views.graph_editor.editor import _LIST_WIDTH

    assert two.splitter.sizes()[0] > _LIST_WIDTH  # wider than it starts
    handle = two.splitter.handle(1)
    centre = handle.rect().center()
    qtbot.mousePress(handle, LEFT, NO_MOD, centre)
    qtbot.mouseMove(handle, centre + QPoint(-60, 0))
    qtbot.mouseRelease(handle, LEFT, NO_MOD, centre + QPoint(-60, 0))
    width = two.splitter.sizes()[0]
    assert width < _LIST_WIDTH
    two.document.set_selected_objects(["cube", "ball"])
    two.resize(950, 480)
    QApplication.processEvents()
    assert two.splitter.sizes()[0] == width


# --- redrawing only what changed -----------------------------------------------------------------


def _glider(qtbot) -> GraphEditor:
    """The editor on the showcase glider: a path, a timing and two tracks (bank, wing_flap)."""
    document = Document(Scene.load("resources/examples/showcase.json"))
    document.set_selected_object("glider")
    return _shown(qtbot, document, settle=True)


def _settle(widget) -> None:
    """Paint once and let the layout follow (the axes size themselves to their labels)."""
    for _ in range(2):
        widget.grab()
        QApplication.processEvents()


def test_a_path_or_timing_edit_neither_resamples_nor_repaints_the_curves(qtbot):
    editor = _glider(qtbot)
    document = editor.document
    items = {key: editor.track_item(key[1]) for key in editor.visible_tracks()}
    samples = {key: item.samples for key, item in items.items()}
    viewport = editor.plot.viewport()
    paints = PaintLog(viewport)
    point = np.array(document.scene.objects["glider"].position.path.points[2])
    document.move_path_point("glider", 2, point + np.array([0.0, 1.5, 0.0]))
    timing = document.scene.objects["glider"].position.timing
    document.set_timing("glider", EaseTiming("sine", timing.start, timing.end))
    QApplication.processEvents()
    assert document.undo_stack.count() == 2
    assert paints.rects(viewport) == []
    for key, item in items.items():
        assert editor.track_item(key[1]) is item
        assert item.samples[0] is samples[key][0] and item.samples[1] is samples[key][1]
        assert item.track is document.track(*key)  # the live track (the edit replaced it)
    document.undo()
    QApplication.processEvents()
    assert paints.rects(viewport) == []


def test_a_key_edit_resamples_and_repaints_only_the_frames_around_the_key(qtbot):
    frames = np.arange(1.0, 201.0)
    ball = SceneObject("ball", tracks={"x": Track.from_keys(frames, np.sin(frames / 9.0))})
    document = Document(Scene(frame_range=(1.0, 200.0), objects=[ball]))
    document.set_selected_object("ball")
    document.set_selected_keys({("ball", "x"): {99}})
    editor = _shown(qtbot, document, settle=True)
    item = editor.track_item("x")
    before_frames, before_values = (a.copy() for a in item.samples)
    viewport = editor.plot.viewport()
    paints = PaintLog(viewport)
    start = _pixel(editor, 100.0, float(np.sin(100.0 / 9.0)))
    _drag(qtbot, editor, start, start + QPoint(0, -30))
    live = document.track("ball", "x")
    assert live.values[99] > np.sin(100.0 / 9.0) + 0.1
    frames_now, values_now = item.samples
    np.testing.assert_array_equal(frames_now, before_frames)
    np.testing.assert_allclose(values_now, live.evaluate(frames_now), atol=1e-12)
    changed = frames_now[values_now != before_values]
    assert changed.min() >= 97.0 and changed.max() <= 103.0  # auto handles reach one key further
    assert item.labels == key_continuity(live)
    rects = paints.rects(viewport)
    assert len(rects) >= 6
    assert max(rect.width() for rect in rects) < viewport.width() / 4
    # an undo is a change like any other: the restored curve, repainted around the key only
    paints.stop()
    paints = PaintLog(viewport)
    document.undo()
    QApplication.processEvents()
    np.testing.assert_allclose(item.samples[1], before_values, atol=1e-12)
    assert item.labels == key_continuity(live)
    rects = paints.rects(viewport)
    assert rects and max(rect.width() for rect in rects) < viewport.width() / 4


def test_an_edit_that_replaces_a_track_draws_the_new_one(editor):
    document = editor.document
    new = Track.from_keys([2.0, 8.0, 14.0, 20.0], [1.0, -2.0, 4.0, 0.0])
    document.apply_edit("Replace track", "ball", lambda obj: obj.set_track("x", new))
    item = editor.track_item("x")
    assert item.track is document.track("ball", "x")
    frames, values = item.samples
    np.testing.assert_allclose(values, new.evaluate(frames), atol=1e-12)
    assert _row(editor, "ball", "x").toolTip(0) == "ball.x: 4 keys"
    document.undo()
    frames, values = editor.track_item("x").samples
    np.testing.assert_allclose(values, _track(editor).evaluate(frames), atol=1e-12)
    assert len(_track(editor)) == 3


def test_a_partial_repaint_draws_what_a_full_repaint_draws(qtbot, editor):
    editor.document.set_selected_keys({("ball", "x"): {1}})
    QApplication.processEvents()
    for offset in (QPoint(0, -40), QPoint(35, 20)):
        track = editor.track_item("x").track
        start = _pixel(editor, float(track.frames[1]), float(track.values[1]))
        _drag(qtbot, editor, start, start + offset, release=False)
        QApplication.processEvents()
        partial = editor.plot.viewport().grab().toImage()
        for key in editor.visible_tracks():
            editor.track_item(key[1], key[0]).update()
        QApplication.processEvents()
        full = editor.plot.viewport().grab().toImage()
        _send(
            editor, QEvent.Type.MouseButtonRelease, start + offset, buttons=Qt.MouseButton.NoButton
        )
        a = np.array(partial.constBits(), dtype=np.int16)
        b = np.array(full.constBits(), dtype=np.int16)
        assert np.abs(a - b).max() <= 4  # the edge column of a repaint may blend a shade apart


def test_an_edit_that_adds_or_removes_a_channel_rebuilds_the_list(editor):
    document = editor.document
    document.insert_key("ball", "z", 5.0)
    assert editor.visible_channels() == ["x", "y", "z"]
    document.undo()
    assert editor.visible_channels() == ["x", "y"]


def test_the_curves_and_grid_are_redrawn_after_the_view_moves(qtbot, editor):
    editor.view_box.setRange(xRange=(5.0, 30.0), yRange=(-3.0, 8.0), padding=0)
    QApplication.processEvents()
    image = editor.plot.viewport().grab().toImage()
    key = image.pixelColor(_pixel(editor, 11.0, 5.0))
    assert key.red() > 170 and abs(key.red() - key.blue()) < 30  # the key where it now is
    frames, _ = editor.track_item("x").samples
    assert frames[0] == pytest.approx(5.0) and frames[-1] == pytest.approx(30.0)
    axis = editor.plot_item.getAxis("bottom")
    assert min(value for _, values in axis.tickValues(5.0, 30.0, 600) for value in values) >= 5.0


# --- extrapolation -------------------------------------------------------------------------------


def _strength(image, pixel: QPoint) -> int:
    """How red the pixels at and just above/below a point are: red minus blue, at most."""
    colours = [image.pixelColor(pixel.x(), pixel.y() + dy) for dy in (-2, -1, 0, 1, 2)]
    return max(c.red() - c.blue() for c in colours)


def test_extrapolated_parts_of_a_curve_are_drawn_dimmed(editor):
    editor.view_box.setRange(xRange=(-15.0, 35.0), yRange=(-2.0, 6.0), padding=0)
    QApplication.processEvents()
    item = editor.track_item("x")
    parts = {part: (frames, pen) for part, frames, _, pen in item.curve_parts()}
    assert list(parts) == ["before", "keyed", "after"]
    assert parts["before"][0][-1] == parts["keyed"][0][0] == 1.0
    assert parts["keyed"][0][-1] == parts["after"][0][0] == 21.0
    keyed = parts["keyed"][1]
    for side in ("before", "after"):
        pen = parts[side][1]
        assert pen.isCosmetic() and pen.widthF() <= 1.0
        assert pen.color().alpha() < 0.5 * keyed.color().alpha()
        assert pen.color().rgb() == keyed.color().rgb()  # the track's colour, dimmed
    image = editor.plot.viewport().grab().toImage()
    before = _strength(image, _pixel(editor, -8.0, 0.0))  # constant extrapolation at 0
    after = _strength(image, _pixel(editor, 28.0, 2.0))  # and at the last key's 2
    inside = _strength(image, _pixel(editor, 16.0, float(_track(editor).evaluate(16.0))))
    assert 20 < before < 0.6 * inside and 20 < after < 0.6 * inside


def test_deleting_every_key_of_a_track_removes_its_channel_in_one_step(qtbot, two):
    document = two.document
    count = len(document.track("cube", "bank"))
    document.set_selected_keys({("cube", "bank"): range(count), ("ball", "x"): {0}})
    qtbot.keyClick(two.plot, Qt.Key.Key_Delete)
    assert "bank" not in document.scene_object("cube").tracks
    assert len(document.track("ball", "x")) == 2
    assert document.undo_stack.count() == 1
    assert ("cube", "bank") not in two.visible_tracks()
    document.undo()
    assert len(document.track("cube", "bank")) == count


def test_the_value_gutter_starts_wide_and_never_narrows(qtbot, editor):
    axis = editor.plot_item.getAxis("left")
    start = axis.width()
    editor.view_box.setRange(yRange=(-0.5, 0.5), padding=0)  # short labels: "0.2"
    editor.grab()
    qtbot.wait(20)
    assert axis.width() == start  # no relayout for labels that fit
    editor.view_box.setRange(yRange=(-123456.5, 123456.5), padding=0)
    editor.grab()
    qtbot.wait(20)
    editor.grab()
    wide = axis.width()
    assert wide > start  # longer labels widen it
    editor.view_box.setRange(yRange=(-0.5, 0.5), padding=0)
    editor.grab()
    qtbot.wait(20)
    editor.grab()
    assert axis.width() == wide  # and it does not narrow again


def test_a_long_tracks_key_dragged_then_undone_and_redone_draws_as_a_fresh_sample(qtbot):
    """A drag on a 2,000-key track recomputes handles, tables and samples next to the key
    alone; after each step, the undo and the redo, the drawn curve is bit for bit what a fresh
    item samples and what evaluating the track gives (no stale piece of the curve)."""
    from app.views.graph_editor.items import TrackItem

    NO_BUTTON = Qt.MouseButton.NoButton
    frames = np.arange(2_000.0)
    original = Track.from_keys(frames, np.sin(frames / 25.0) * 10.0)
    scene = Scene(24.0, (0.0, 1_999.0), [SceneObject("long", tracks={"x": original.copy()})])
    editor = shown_graph_editor(qtbot, scene, "long")
    editor.view_box.setRange(xRange=(900.0, 1_100.0), yRange=(-15.0, 15.0), padding=0.0)
    QApplication.processEvents()
    document = editor.document
    item = editor.track_item("x")

    def drawn_as_fresh() -> None:
        track = document.track("long", "x")
        fresh = TrackItem(track, "#ffffff")
        editor.view_box.addItem(fresh, ignoreBounds=True)
        fresh.resample()
        editor.view_box.removeItem(fresh)
        sampled, values = item.samples
        np.testing.assert_array_equal(sampled, fresh.samples[0])
        np.testing.assert_array_equal(values, fresh.samples[1])
        np.testing.assert_array_equal(values, track.evaluate(sampled))
        rebuilt = Track.from_columns(track.to_columns())  # handles and tables from scratch
        np.testing.assert_array_equal(values, rebuilt.evaluate(sampled))

    start = editor.view_to_widget(1_000.0, float(original.values[1_000]))
    _send(editor, QEvent.Type.MouseButtonPress, start)
    for i in range(1, 6):
        qtbot.wait(15)
        _send(editor, QEvent.Type.MouseMove, start + QPoint(0, -12 * i), button=NO_BUTTON)
        drawn_as_fresh()
    qtbot.wait(15)
    _send(editor, QEvent.Type.MouseButtonRelease, start + QPoint(0, -60), buttons=NO_BUTTON)
    moved = document.track("long", "x").values
    assert moved[1_000] > original.values[1_000] + 1.0
    np.testing.assert_array_equal(np.delete(moved, 1_000), np.delete(original.values, 1_000))
    document.undo()
    QApplication.processEvents()
    assert document.track("long", "x") == original
    drawn_as_fresh()
    document.redo()
    QApplication.processEvents()
    np.testing.assert_array_equal(document.track("long", "x").values, moved)
    drawn_as_fresh()


def test_a_narrow_channel_list_keeps_the_start_of_a_channels_name(qtbot):
    from PySide6.QtGui import QFontMetrics

    document = Document(Scene.load("resources/examples/showcase.json"))
    document.set_selected_object("glider")
    widget = _shown(qtbot, document, (525, 360))  # the graph editor's size at 1024×700
    tree = widget.channel_list
    metrics = QFontMetrics(tree.font())
    room = metrics.horizontalAdvance("wing_flap") * 2 // 3
    shown = metrics.elidedText("wing_flap", tree.textElideMode(), room)
    assert shown != "wing_flap" and shown.startswith("win"), shown  # "win…", not "w…p"
    document.set_selected_objects(["glider", "propeller"])
    QApplication.processEvents()
    # "object.channel" labels keep both ends ("pro…ank"): the object's and the channel's.
    assert tree.textElideMode() == Qt.TextElideMode.ElideMiddle
