"""Expression channels in the graph editor (issue 11 §2): drawn as dashed curves over the visible
range, listed and marked, never picked as keys, skipped by the key tools with a message, and
baked to keys, renamed and deleted from the Channel menu and the channel list."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QAction, QMouseEvent
from PySide6.QtWidgets import QApplication, QInputDialog

from app.document import Document
from app.views.graph_editor import GraphEditor
from app.views.graph_editor.channel_list import EXPRESSION_MARK
from app.views.graph_editor.expression_item import EXPRESSION_DASHES, ExpressionItem
from app.views.graph_editor.normalize import BAND
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import shown_graph_editor

LEFT = Qt.MouseButton.LeftButton
NO_BUTTON = Qt.MouseButton.NoButton
NO_MOD = Qt.KeyboardModifier.NoModifier


def _scene() -> Scene:
    y = Track.from_keys([1.0, 12.0, 24.0, 36.0], [0.0, 5.0, 0.0, 3.0])
    ball = SceneObject(
        "ball",
        tracks={"y": y},
        expressions={"wobble": "0.5*sin(frame/3) + ball.y", "x": "frame / 10"},
    )
    return Scene(frame_range=(1.0, 48.0), objects=[ball])


@pytest.fixture
def editor(qtbot):
    return shown_graph_editor(qtbot, _scene(), "ball")


def _send(editor: GraphEditor, kind, pixel: QPoint, button=LEFT, buttons=LEFT) -> None:
    viewport = editor.plot.viewport()
    event = QMouseEvent(
        kind, QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)), button, buttons, NO_MOD
    )
    QApplication.sendEvent(viewport, event)


def _drag(qtbot, editor: GraphEditor, start: QPoint, end: QPoint, steps: int = 6) -> None:
    _send(editor, QEvent.Type.MouseButtonPress, start)
    for i in range(1, steps + 1):
        qtbot.wait(15)
        _send(editor, QEvent.Type.MouseMove, start + (end - start) * (i / steps), NO_BUTTON)
    qtbot.wait(15)
    _send(editor, QEvent.Type.MouseButtonRelease, end, buttons=NO_BUTTON)


def _rows(editor: GraphEditor) -> list[str]:
    listed = editor.channel_list
    return [listed.topLevelItem(i).text(0) for i in range(listed.topLevelItemCount())]


def _choose(qtbot, editor: GraphEditor, *channels: str) -> None:
    """Click the rows of these channels in the list (Ctrl-click after the first)."""
    listed = editor.channel_list
    for i, channel in enumerate(channels):
        row = listed.row(("ball", channel))
        assert row is not None
        centre = listed.visualItemRect(row).center()
        held = Qt.KeyboardModifier.ControlModifier if i else NO_MOD
        qtbot.mouseClick(listed.viewport(), LEFT, held, centre)
    assert {key[1] for key in listed.chosen()} == set(channels)


def by_hand(frames: np.ndarray, document: Document) -> dict[str, np.ndarray]:
    y = document.track("ball", "y").evaluate(frames)
    return {"wobble": 0.5 * np.sin(frames / 3.0) + y, "x": frames / 10.0}


def test_expression_channels_are_listed_marked_after_the_tracks(editor):
    assert _rows(editor) == ["y", EXPRESSION_MARK + "wobble", EXPRESSION_MARK + "x"]
    listed = editor.channel_list
    assert [listed.is_expression(key) for key in listed.listed()] == [False, True, True]
    row = listed.row(("ball", "wobble"))
    assert row.font(0).italic() and "0.5*sin(frame/3) + ball.y" in row.toolTip(0)
    assert row.data(2, Qt.ItemDataRole.CheckStateRole) is None  # no Lock toggle
    assert listed.keyed() == [("ball", "y")]
    assert editor.expression_tracks() == [("ball", "wobble"), ("ball", "x")]
    assert editor.visible_tracks() == [("ball", "y")]  # the key items: expressions not among them


def test_an_expression_curve_is_sampled_over_the_visible_range_and_drawn_dashed(editor):
    item = editor.expression_item("wobble")
    assert isinstance(item, ExpressionItem) and item.error is None
    frames, values = item.samples
    (lo, hi), _ = editor.view_box.viewRange()
    assert frames[0] == pytest.approx(lo) and frames[-1] == pytest.approx(hi)
    assert frames.size >= 2 * editor.view_box.width() - 1
    np.testing.assert_allclose(values, by_hand(frames, editor.document)["wobble"], atol=1e-12)
    pen = item.pen()
    assert pen.style() == Qt.PenStyle.CustomDashLine and pen.isCosmetic()
    assert tuple(pen.dashPattern()) == EXPRESSION_DASHES
    assert item.colour == editor.channel_list.colour(("ball", "wobble"))
    editor.view_box.setXRange(100.0, 200.0, padding=0.0)
    frames, values = item.samples
    assert frames[0] == pytest.approx(100.0) and frames[-1] == pytest.approx(200.0)
    np.testing.assert_allclose(values, by_hand(frames, editor.document)["wobble"], atol=1e-12)


def test_an_expression_curve_is_drawn_in_its_colour_where_the_model_puts_it(editor):
    editor.set_channel_visible("y", False)
    editor.set_channel_visible("wobble", False)
    QApplication.processEvents()
    image = editor.plot.viewport().grab().toImage()
    colour = editor.expression_item("x").colour
    for frame in (5.0, 20.0, 40.0):
        near = []
        for f in np.linspace(frame - 1.0, frame + 1.0, 41):  # along the model's line: dashes
            pixel = editor.plot.mapFromScene(editor.view_to_scene(f, f / 10.0))
            near += [image.pixelColor(pixel.x(), pixel.y() + dy) for dy in (-1, 0, 1)]
        assert any(
            abs(c.red() - colour.red()) + abs(c.green() - colour.green()) < 80 and c.red() > 120
            for c in near
        ), frame
    far = editor.plot.mapFromScene(editor.view_to_scene(20.0, 4.0))
    assert image.pixelColor(far).red() < 120  # away from the line: background


def test_the_curve_follows_an_edit_of_a_channel_it_reads(editor):
    item = editor.expression_item("wobble")
    before = item.samples[1].copy()
    editor.document.move_keys({("ball", "y"): [1]}, 0.0, 2.0)
    frames, values = item.samples
    np.testing.assert_allclose(values, by_hand(frames, editor.document)["wobble"], atol=1e-12)
    assert np.abs(values - before).max() > 1.0
    editor.document.undo()
    np.testing.assert_allclose(item.samples[1], before, atol=1e-12)


def test_an_expression_that_fails_in_view_draws_nothing_and_keeps_the_reason(editor):
    editor.document.set_expression("ball", "x", "sqrt(frame - 20)")
    item = editor.expression_item("x")
    assert item.samples[0].size == 0
    assert "expected finite values" in item.error
    assert editor.last_message.startswith("Cannot draw ball.x: ")
    editor.grab()  # paints without raising
    editor.view_box.setXRange(30.0, 40.0, padding=0.0)
    np.testing.assert_allclose(item.samples[1], np.sqrt(item.samples[0] - 20.0))


def test_clicks_drags_and_box_select_never_pick_an_expression_curve(qtbot, editor):
    document = editor.document
    for frame in (6.0, 30.0):
        pixel = editor.view_to_widget(frame, frame / 10.0)  # on the x expression curve
        _send(editor, QEvent.Type.MouseButtonPress, pixel)
        _send(editor, QEvent.Type.MouseButtonRelease, pixel, buttons=NO_BUTTON)
        assert document.selected_keys == {}
        _drag(qtbot, editor, pixel, pixel + QPoint(40, -60))
        assert document.undo_stack.count() == 0
    (lo, hi), (bottom, top) = editor.view_box.viewRange()
    start = editor.view_to_widget(lo + 0.5, top - 0.01 * (top - bottom))
    end = editor.view_to_widget(hi - 0.5, bottom + 0.01 * (top - bottom))
    _drag(qtbot, editor, start, end)
    assert set(document.selected_keys) == {("ball", "y")}  # every key in view, no expression


def test_key_tools_skip_expression_rows_with_a_message(qtbot, editor):
    document = editor.document
    document.set_current_frame(30.0)
    _choose(qtbot, editor, "wobble")
    editor.insert_at_current_frame()
    assert document.undo_stack.count() == 0
    assert "Skipped ball.wobble" in editor.last_message
    _choose(qtbot, editor, "wobble", "y")
    editor.insert_at_current_frame()
    assert (
        len(document.track("ball", "y")) == 5
        and "wobble" in document.scene_object("ball").expressions
    )
    _choose(qtbot, editor, "x")
    assert editor.channel_targets() == []
    editor.last_message = ""
    editor.menu_action(editor.extrapolation_menu, "cycle").trigger()
    assert document.undo_stack.count() == 1 and "Skipped ball.x" in editor.last_message
    selected = document.selected_keys
    listed = editor.channel_list
    centre = listed.visualRect(listed.indexFromItem(listed.row(("ball", "x")), 0)).center()
    qtbot.mouseClick(listed.viewport(), LEFT, NO_MOD, centre)  # the double-click's first press
    qtbot.wait(QApplication.doubleClickInterval() + 50)
    qtbot.mouseDClick(listed.viewport(), LEFT, NO_MOD, centre)
    assert "ball.x is an expression channel" in editor.last_message
    assert document.selected_keys == selected


def test_convert_to_keys_asks_the_step_and_is_one_undo_step(qtbot, editor, monkeypatch):
    document = editor.document
    asked = []

    def give(_parent, _title, _label, value, *_rest):
        asked.append(value)
        return 2.0, True

    monkeypatch.setattr(QInputDialog, "getDouble", give)
    _choose(qtbot, editor, "wobble")
    editor.actions_by_name["convert_to_keys"].trigger()
    assert asked == [1.0]  # the default step: a key every frame
    track = document.track("ball", "wobble")
    np.testing.assert_array_equal(track.frames, np.arange(1.0, 48.5, 2.0))
    np.testing.assert_allclose(
        track.values, by_hand(np.asarray(track.frames), document)["wobble"], atol=1e-12
    )
    assert document.undo_stack.text(0) == "Convert ball.wobble to keys"
    assert editor.track_item("wobble") is not None and editor.expression_item("wobble") is None
    assert _rows(editor)[1] == "wobble"
    document.undo()
    assert editor.expression_item("wobble") is not None and editor.track_item("wobble") is None
    _choose(qtbot, editor, "y")
    assert not editor.convert_to_keys(1.0)
    assert "ball.y is not an expression channel" in editor.last_message


def test_rename_and_delete_channel_from_the_channel_list(qtbot, editor, monkeypatch):
    document = editor.document
    document.add_expression_channel("ball", "spin", "frame * 2")
    monkeypatch.setattr(QInputDialog, "getText", lambda *_a, **_k: ("turn", True))
    _choose(qtbot, editor, "spin")
    editor.actions_by_name["rename_channel"].trigger()
    assert "turn" in document.scene_object("ball").expressions
    assert EXPRESSION_MARK + "turn" in _rows(editor)
    _choose(qtbot, editor, "y")
    assert not editor.rename_channel("height")
    assert "built-in channels keep their names" in editor.last_message
    _choose(qtbot, editor, "turn")
    editor.actions_by_name["delete_channel"].trigger()
    assert "turn" not in document.scene_object("ball").channels
    assert document.undo_stack.text(document.undo_stack.index() - 1) == "Delete channel ball.turn"
    document.set_expression("ball", "x", "ball.wobble")
    _choose(qtbot, editor, "wobble")
    assert not editor.delete_channel()
    assert "read by the expression of ball.x" in editor.last_message


def test_add_expression_channel_asks_name_and_text(editor, monkeypatch):
    answers = iter([("glow", True), ("ball.y * 2", True)])
    monkeypatch.setattr(QInputDialog, "getText", lambda *_a, **_k: next(answers))
    editor.actions_by_name["add_expression_channel"].trigger()
    document = editor.document
    assert document.scene_object("ball").expressions["glow"].text == "ball.y * 2"
    assert document.active_channel == ("ball", "glow")
    item = editor.expression_item("glow")
    frames, values = item.samples
    np.testing.assert_allclose(values, 2.0 * document.track("ball", "y").evaluate(frames))
    answers = iter([("glow2", True), ("ball.y *", True)])
    assert not editor.add_expression_channel()
    assert "column 9" in editor.last_message or "ends too early" in editor.last_message


def test_the_window_channel_menu_and_the_list_menu_hold_the_channel_commands(main_window):
    window = main_window(show=False)
    editor = window.views["graph_editor"]
    names = ["add_expression_channel", "convert_to_keys", "rename_channel", "delete_channel"]
    menu_names = [a.objectName() for a in window.channel_menu.actions()]
    assert menu_names[: 1 + len(names)] == ["add_channel", *names]
    for name in names:
        assert window.findChild(QAction, name) is editor.actions_by_name[name]
    context = [a.objectName() for a in editor.channel_context_menu.actions()][:5]
    assert context == ["add_channel", *names]
    editor_menu = [a.objectName() for a in editor.channel_menu.actions()][: len(names)]
    assert editor_menu == names
    window.document.set_selected_object("glider")
    editor.say("Cannot rename: why")
    assert window.statusBar().currentMessage() == "Cannot rename: why"


def test_screenshot_of_expression_curves(editor):
    editor.grab().save("/tmp/graph_expressions.png")


def test_under_normalize_an_expression_curve_is_drawn_in_minus_one_to_one(editor):
    """View ▸ Normalize scales an expression curve as it does a track's (its values over the
    scene's frames to −1…1), Stacked puts it in the band after the tracks' in list order, and
    off draws it as it is; the pixels follow (x = frame / 10: 0.1 at frame 1, 4.8 at 48)."""
    editor.set_channel_visible("y", False)
    editor.set_channel_visible("wobble", False)
    item = editor.expression_item("x")
    editor.set_normalized(True)
    scale, offset = item.value_map
    assert scale * 0.1 + offset == pytest.approx(-1.0) and scale * 4.8 + offset == pytest.approx(
        1.0
    )
    editor.frame_all()
    QApplication.processEvents()
    image = editor.plot.viewport().grab().toImage()
    colour = item.colour
    for frame in (5.0, 24.0, 40.0):
        drawn = scale * frame / 10.0 + offset
        near = []
        for f in np.linspace(frame - 1.0, frame + 1.0, 41):
            pixel = editor.plot.mapFromScene(editor.view_to_scene(f, scale * f / 10.0 + offset))
            near += [image.pixelColor(pixel.x(), pixel.y() + dy) for dy in (-1, 0, 1)]
        assert any(
            abs(c.red() - colour.red()) + abs(c.green() - colour.green()) < 80 and c.red() > 120
            for c in near
        ), (frame, drawn)
    editor.set_channel_visible("y", True)
    editor.set_stacked(True)
    x_map = editor.value_map(("ball", "x"))  # the y track takes band 0, wobble is hidden
    assert item.value_map == (x_map.scale, x_map.offset)
    assert x_map.drawn(0.1) == pytest.approx(-1.0 - BAND) and x_map.drawn(4.8) == pytest.approx(
        1.0 - BAND
    )
    editor.set_stacked(False)
    editor.set_normalized(False)
    assert item.value_map == (1.0, 0.0)
