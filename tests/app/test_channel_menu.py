"""Issue 10 §1's channel bullet through the window: Channel ▸ Add Channel offers every animatable
attribute (a camera's fov too, keyed at its fov: a keyed zoom), and the channel list's
right-click menu adds, renames, deletes and converts channels, each one undo step."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QContextMenuEvent
from PySide6.QtWidgets import QApplication, QInputDialog


def _action(window, name: str) -> QAction:
    found = window.findChildren(QAction, name)
    assert len(found) == 1, name
    return found[0]


def _click_row(qtbot, editor, key) -> None:
    listed = editor.channel_list
    row = listed.row(key)
    assert row is not None, key
    centre = listed.visualRect(listed.indexFromItem(row, 0)).center()
    qtbot.mouseClick(listed.viewport(), Qt.MouseButton.LeftButton, pos=centre)


def test_add_channel_offers_fov_on_a_camera_keyed_at_its_fov(main_window, monkeypatch):
    window = main_window()
    doc = window.document
    camera = doc.scene.camera
    assert camera is not None
    doc.set_selected_object(camera.name)
    doc.set_current_frame(30.0)
    offered = []

    def pick(_parent, _title, _label, items, *_rest):
        offered.append(list(items))
        return "fov", True

    monkeypatch.setattr(QInputDialog, "getItem", pick)
    pose = doc.world_poses()[camera.name][0].copy()
    _action(window, "add_channel").trigger()
    assert "fov" in offered[0]
    track = camera.tracks["fov"]
    assert list(track.frames) == [30.0] and list(track.values) == [camera.fov]
    np.testing.assert_array_equal(doc.world_poses()[camera.name][0], pose)
    assert "fov" in [c for _, c in window.views["graph_editor"].listed_tracks()]
    doc.set_selected_object("glider")
    _action(window, "add_channel").trigger()
    assert "fov" not in offered[1]  # an object has no fov


# Offscreen Qt cannot raise a popup or grab the keyboard for it; the menu still opens.
@pytest.mark.qt_log_ignore("This plugin does not support")
def test_the_list_right_click_menu_holds_the_channel_commands(main_window, qtbot):
    window = main_window()
    editor = window.views["graph_editor"]
    window.document.set_selected_object("glider")
    QApplication.processEvents()
    menu = editor.channel_context_menu
    listed = editor.channel_list
    row = listed.row(("glider", "wing_flap"))
    centre = listed.visualRect(listed.indexFromItem(row, 0)).center()
    qtbot.mouseClick(listed.viewport(), Qt.MouseButton.RightButton, pos=centre)
    event = QContextMenuEvent(
        QContextMenuEvent.Reason.Mouse, centre, listed.viewport().mapToGlobal(centre)
    )
    QApplication.sendEvent(listed.viewport(), event)
    qtbot.waitUntil(menu.isVisible)
    names = [a.objectName() for a in menu.actions() if a.objectName()]
    assert names[:5] == [
        "add_channel",
        "add_expression_channel",
        "convert_to_keys",
        "rename_channel",
        "delete_channel",
    ]
    assert editor.selected_channel() == ("glider", "wing_flap")
    menu.grab().save("/tmp/channel_context_menu.png")
    menu.hide()


def test_rename_delete_and_convert_from_the_window_channel_menu(main_window, qtbot, monkeypatch):
    window = main_window()
    doc = window.document
    editor = window.views["graph_editor"]
    doc.set_selected_object("glider")
    QApplication.processEvents()
    _click_row(qtbot, editor, ("glider", "wing_flap"))
    monkeypatch.setattr(QInputDialog, "getText", lambda *_a, **_k: ("flap", True))
    _action(window, "rename_channel").trigger()
    glider = doc.scene.objects["glider"]
    assert "flap" in glider.tracks and "wing_flap" not in glider.tracks
    assert (
        doc.undo_stack.text(doc.undo_stack.index() - 1) == "Rename channel glider.wing_flap to flap"
    )
    _click_row(qtbot, editor, ("glider", "bank"))
    _action(window, "rename_channel").trigger()
    assert "built-in channels keep their names" in window.statusBar().currentMessage()
    answers = iter([("lift", True), ("glider.flap * 2", True)])
    monkeypatch.setattr(QInputDialog, "getText", lambda *_a, **_k: next(answers))
    _action(window, "add_expression_channel").trigger()
    assert glider.expressions["lift"].text == "glider.flap * 2"
    assert editor.expression_item("lift", "glider") is not None
    _click_row(qtbot, editor, ("glider", "flap"))
    _action(window, "delete_channel").trigger()
    assert "read by the expression of glider.lift" in window.statusBar().currentMessage()
    assert "flap" in glider.tracks
    _click_row(qtbot, editor, ("glider", "lift"))
    monkeypatch.setattr(QInputDialog, "getDouble", lambda *_a, **_k: (4.0, True))
    count = doc.undo_stack.count()
    _action(window, "convert_to_keys").trigger()
    lift = glider.tracks["lift"]
    np.testing.assert_allclose(
        lift.values, 2.0 * glider.tracks["flap"].evaluate(np.asarray(lift.frames)), atol=1e-12
    )
    assert doc.undo_stack.count() == count + 1
    _click_row(qtbot, editor, ("glider", "lift"))
    _action(window, "delete_channel").trigger()
    assert "lift" not in glider.channels
    window.grab().save("/tmp/channel_window.png")


def test_clicking_an_expression_row_shows_its_text_in_the_inspector(main_window, qtbot):
    window = main_window()
    doc = window.document
    editor, inspector = window.views["graph_editor"], window.views["inspector"]
    doc.set_selected_object("glider")
    doc.add_expression_channel("glider", "lift", "glider.wing_flap * 2")
    doc.add_expression_channel("glider", "drag", "sin(frame / 8)")
    QApplication.processEvents()
    _click_row(qtbot, editor, ("glider", "lift"))
    assert doc.active_channel == ("glider", "lift")
    assert inspector.expression_edit.text() == "glider.wing_flap * 2"
    _click_row(qtbot, editor, ("glider", "drag"))
    assert inspector.shown_expression() == ("glider", "drag")
    assert inspector.expression_edit.text() == "sin(frame / 8)"
    window.docks["inspector"].raise_()
    QApplication.processEvents()
    window.grab().save("/tmp/channel_inspector_window.png")
