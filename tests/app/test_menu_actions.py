"""The window's named actions (issue 10's contract): each found by ``findChild(QAction, name)``,
in a menu, and doing what its menu item says, checked on the model."""

from __future__ import annotations

import pytest
import shiboken6
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog, QInputDialog, QLineEdit

from app.main_window import MainWindow
from core.scene_io import load_scene

NAMES = (
    "new_scene", "open_scene", "save_scene", "save_scene_as", "undo", "redo", "select_all",
    "select_none", "add_object", "add_camera", "duplicate", "delete_selected", "rename",
    "add_channel", "insert_key", "delete_keys", "auto_key", "frame_all", "frame_selected",
    "play_pause", "shortcuts_help", "normalize",
)  # fmt: skip


def action(window: MainWindow, name: str) -> QAction:
    found = window.findChildren(QAction, name)
    assert len(found) == 1, f"{name}: {len(found)} actions"
    return found[0]


def menu_actions(window: MainWindow) -> set[QAction]:
    out: set[QAction] = set()
    for top in window.menuBar().actions():
        menu = top.menu()
        if menu is not None:
            out.update(menu.actions())
    return out


def test_every_named_action_is_one_action_in_a_menu(main_window):
    window = main_window(show=False)
    in_menus = menu_actions(window)
    for name in NAMES:
        assert action(window, name) in in_menus, name
    assert set(window.views) >= {"graph_editor", "path_view", "outliner", "viewport", "timeline"}


def test_file_actions_make_open_and_save_scenes(main_window, monkeypatch, tmp_path):
    window = main_window(show=False)
    doc = window.document
    action(window, "new_scene").trigger()
    assert list(doc.scene.nodes()) == []
    target = tmp_path / "made.json"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *_a, **_k: (str(target), ""))
    action(window, "add_object").trigger()
    action(window, "save_scene_as").trigger()
    assert list(load_scene(target).objects) == ["object"] and not doc.modified
    action(window, "add_object").trigger()
    action(window, "save_scene").trigger()
    assert list(load_scene(target).objects) == ["object", "object.001"]
    action(window, "new_scene").trigger()
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *_a, **_k: (str(target), ""))
    action(window, "open_scene").trigger()
    assert list(doc.scene.objects) == ["object", "object.001"] and doc.file_path == target


def test_undo_redo_and_ctrl_shift_z(main_window, qtbot):
    window = main_window()
    doc = window.document
    action(window, "add_object").trigger()
    assert "object" in doc.scene.objects
    action(window, "undo").trigger()
    assert "object" not in doc.scene.objects
    action(window, "redo").trigger()
    assert "object" in doc.scene.objects
    action(window, "undo").trigger()
    window.activateWindow()
    qtbot.waitActive(window)
    shift_ctrl = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier
    qtbot.keyClick(window.windowHandle(), Qt.Key.Key_Z, shift_ctrl)
    assert "object" in doc.scene.objects  # Ctrl+Shift+Z redoes


def test_selection_and_object_actions(main_window, monkeypatch, qtbot):
    window = main_window()
    doc = window.document
    action(window, "select_all").trigger()
    assert set(doc.selected_objects) == {n.name for n in doc.scene.nodes()}
    doc.set_selected_keys({("glider", "bank"): [0]})
    action(window, "select_none").trigger()
    assert doc.selected_objects == () and doc.selected_keys == {}
    doc.set_selected_objects(["drone"])
    action(window, "duplicate").trigger()
    assert doc.selected_objects == ("drone.001",)
    action(window, "add_object").trigger()
    assert doc.selected_objects == ("object",)
    asked = []
    monkeypatch.setattr(
        "app.views.outliner.ask_children", lambda _w, names: asked.append(names) or "keep"
    )
    doc.set_selected_objects(["glider"])
    action(window, "delete_selected").trigger()  # the camera looks at it: refused, said
    assert "glider" in doc.scene.objects and asked == [["glider"]]
    assert "'camera' looks at 'glider'" in window.statusBar().currentMessage()
    action(window, "add_camera").trigger()
    assert "has a camera already" in window.statusBar().currentMessage()
    doc.set_selected_objects(["camera"])
    action(window, "delete_selected").trigger()
    assert doc.scene.camera is None
    action(window, "add_camera").trigger()
    assert doc.scene.camera is not None and doc.selected_object == "camera"
    doc.set_selected_objects(["drone.001"])
    action(window, "rename").trigger()
    editors = window.views["outliner"].tree.viewport().findChildren(QLineEdit)
    assert len(editors) == 1
    editors[0].selectAll()
    qtbot.keyClicks(editors[0], "quad")
    qtbot.keyClick(editors[0], Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: not shiboken6.isValid(editors[0]) or not editors[0].isVisible())
    assert "quad" in doc.scene.objects and doc.selected_objects == ("quad",)


def test_channel_and_key_actions(main_window, monkeypatch):
    window = main_window()
    doc = window.document
    doc.set_selected_objects(["drone"])
    doc.set_current_frame(40.0)
    before = doc.world_poses()["drone"][0]
    offered = []

    def pick(_parent, _title, _label, items, *_rest):
        offered.append(list(items))
        return "wobble", True

    monkeypatch.setattr(QInputDialog, "getItem", pick)
    action(window, "add_channel").trigger()
    assert offered == [["x", "y", "z", "scale", "bank"]]
    track = doc.scene.objects["drone"].tracks["wobble"]
    assert list(track.frames) == [40.0] and list(track.values) == [0.0]
    action(window, "add_channel").trigger()  # a second "wobble": refused, said
    assert "'drone' has 'wobble'" in window.statusBar().currentMessage()
    assert window.add_channel("y")
    assert (abs(doc.world_poses()["drone"][0] - before) < 1e-12).all()  # the pose stays
    editor = window.views["graph_editor"]
    count = len(doc.scene.objects["drone"].tracks["y"])
    doc.set_current_frame(60.0)
    action(window, "insert_key").trigger()
    assert len(doc.scene.objects["drone"].tracks["y"]) == count + 1
    doc.set_selected_keys({("drone", "y"): [0]})
    action(window, "delete_keys").trigger()
    assert len(doc.scene.objects["drone"].tracks["y"]) == count
    wobble = len(doc.scene.objects["drone"].tracks["wobble"])
    doc.set_selected_keys({("drone", "wobble"): range(wobble)})
    action(window, "delete_keys").trigger()  # all its keys: the channel goes, one undo step
    assert "wobble" not in doc.scene.objects["drone"].tracks
    assert doc.undo_stack.text(doc.undo_stack.index() - 1) == f"Delete {wobble} keys"
    assert ("drone", "wobble") not in editor._items  # the graph editor dropped its curve
    editor.view_box.setXRange(500.0, 600.0, padding=0.0)
    action(window, "frame_all").trigger()
    assert editor.view_box.viewRange()[0][0] < 60.0
    doc.set_selected_keys({("drone", "y"): [0]})
    editor.view_box.setXRange(500.0, 600.0, padding=0.0)
    action(window, "frame_selected").trigger()
    low, high = editor.view_box.viewRange()[0]
    assert low <= 60.0 <= high


def test_play_pause_toggles_playback(main_window):
    window = main_window()
    playback = window.views["timeline"].playback
    action(window, "play_pause").trigger()
    assert playback.playing
    action(window, "play_pause").trigger()
    assert not playback.playing


def test_the_shortcuts_window_lists_every_shortcut_and_searches(main_window, qtbot):
    window = main_window()
    action(window, "shortcuts_help").trigger()
    shown = window.findChild(type(window.show_shortcuts()), "shortcutsWindow")
    assert shown is not None and shown.isVisible()
    rows = shown.shown_rows()
    commands = {(keys, command) for keys, command, _ in rows}
    assert ("Shift+D", "Duplicate") in commands and ("F2", "Rename") in commands
    assert any(command == "Insert key" and where == "Graph Editor" for _, command, where in rows)
    assert any(keys == "Space" for keys, _, _ in rows)
    for act in window.findChildren(QAction):  # every action with a key is listed
        if not act.shortcut().isEmpty():
            text = act.shortcut().toString()
            assert any(text in keys for keys, _, _ in rows), act.text()
    qtbot.keyClicks(shown.search, "dupl")
    assert [command for _, command, _ in shown.shown_rows()] == ["Duplicate"]
    shown.search.clear()
    qtbot.keyClicks(shown.search, "graph")
    assert shown.shown_rows() and all(w == "Graph Editor" for _, _, w in shown.shown_rows())
    shown.grab().save("/tmp/organise/shortcuts.png")
    shown.close()


@pytest.mark.parametrize("name", ["duplicate", "delete_selected", "rename"])
def test_object_actions_without_a_selection_do_nothing(main_window, name):
    window = main_window(show=False)
    window.document.set_selected_objects([])
    action(window, name).trigger()
    assert window.document.undo_stack.count() == 0


def test_insert_key_keys_a_cycled_channel_inside_its_cycle(main_window):
    window = main_window()
    doc = window.document
    flap = doc.scene.objects["glider"].tracks["wing_flap"]
    assert flap.frame_range == (1.0, 13.0) and flap.extrapolation == ("cycle", "cycle")
    doc.set_selected_objects(["glider"])
    doc.set_current_frame(90.0)
    before = float(flap.evaluate(90.0))
    action(window, "insert_key").trigger()
    flap = doc.scene.objects["glider"].tracks["wing_flap"]
    assert flap.frame_range == (1.0, 13.0)  # not turned into 1–90
    assert 6.0 in set(flap.frames.tolist())  # frame 90 repeats frame 6 of the cycle
    assert float(flap.evaluate(90.0)) == before


def test_duplicate_without_animation_stands_where_the_original_is(main_window):
    window = main_window(show=False)
    doc = window.document
    doc.set_selected_objects(["propeller"])
    doc.set_current_frame(77.0)
    action(window, "duplicate_still").trigger()
    copy = doc.scene.objects["propeller.001"]
    assert copy.tracks == {} and copy.position is None and copy.parent == "glider"
    poses = doc.world_poses()
    assert abs(poses["propeller.001"][0] - poses["propeller"][0]).max() < 1e-9


@pytest.mark.qt_log_ignore("This plugin does not support")  # a real message box, offscreen
def test_the_delete_question_keeps_deletes_or_cancels(main_window, qtbot):
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication, QMessageBox

    from app.views.outliner import ask_children

    window = main_window(show=False)
    answers = []
    for button in ("Keep children", "Delete children", None):

        def answer(button=button):
            box = QApplication.activeModalWidget()
            assert isinstance(box, QMessageBox) and "'glider' has children" in box.text()
            chosen = next(
                (b for b in box.buttons() if b.text() == button),
                box.button(QMessageBox.StandardButton.Cancel),
            )
            chosen.click()

        QTimer.singleShot(0, answer)
        answers.append(ask_children(window, ["glider"]))
    assert answers == ["keep", "delete", None]
