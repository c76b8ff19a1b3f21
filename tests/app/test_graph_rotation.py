"""Keyed rotation in the graph editor (issue 10 §1): an orientation with keys is listed as three
Euler curves "rotation.x/y/z" (degrees, in the object's order, filtered so they never jump by
360°), its keys dragged there through real mouse events rebuild the stored quaternion (one undo
step), and the key's frame moves on all three curves."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication

from app.document import Document
from app.views.graph_editor import GraphEditor
from core.euler import euler_to_quaternions, quaternions_to_euler
from core.orientation import FixedOrientation, KeyedOrientation
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import shown_graph_editor

LEFT = Qt.MouseButton.LeftButton
NO_BUTTON = Qt.MouseButton.NoButton
NO_MOD = Qt.KeyboardModifier.NoModifier
ANGLES = np.array([[0.0, 0.0, 0.0], [30.0, 20.0, 170.0], [60.0, -10.0, 340.0]])
FRAMES = np.array([1.0, 12.0, 24.0])


def _scene() -> Scene:
    keys = euler_to_quaternions(ANGLES, "xyz")
    spinner = SceneObject(
        "spinner",
        orientation=KeyedOrientation(FRAMES, keys, "slerp"),
        tracks={"y": Track.from_keys([1.0, 24.0], [0.0, 2.0])},
    )
    return Scene(frame_range=(1.0, 30.0), objects=[spinner])


@pytest.fixture
def editor(qtbot):
    return shown_graph_editor(qtbot, _scene(), "spinner")


def _send(editor: GraphEditor, kind, pixel: QPoint, button=LEFT, buttons=LEFT, mods=NO_MOD):
    viewport = editor.plot.viewport()
    event = QMouseEvent(
        kind, QPointF(pixel), QPointF(viewport.mapToGlobal(pixel)), button, buttons, mods
    )
    QApplication.sendEvent(viewport, event)


def _drag(qtbot, editor: GraphEditor, start: QPoint, end: QPoint, steps: int = 6) -> None:
    _send(editor, QEvent.Type.MouseButtonPress, start)
    for i in range(1, steps + 1):
        qtbot.wait(10)
        _send(editor, QEvent.Type.MouseMove, start + (end - start) * (i / steps), NO_BUTTON)
    qtbot.wait(10)
    _send(editor, QEvent.Type.MouseButtonRelease, end, buttons=NO_BUTTON)


def _stored(editor: GraphEditor) -> KeyedOrientation:
    mode = editor.document.scene_object("spinner").orientation
    assert isinstance(mode, KeyedOrientation)
    return mode


def _rotation(q) -> np.ndarray:
    """A quaternion as its rotation matrix (so q and −q compare equal)."""
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)],
            [2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)],
            [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_a_keyed_orientation_is_listed_as_three_filtered_euler_curves(editor):
    rows = [key[1] for key in editor.listed_tracks()]
    assert rows == ["y", "rotation.x", "rotation.y", "rotation.z"]
    assert editor.channel_list.keyed() == [("spinner", "y")]
    z = editor.rotation_item("z")
    assert z is not None
    frames, values = z.samples
    key_frames, key_values = z.keys
    np.testing.assert_array_equal(key_frames, FRAMES)
    # 0 → 170 → 340 reads as one rising curve, not 170 → −20 (a jump of 360°).
    np.testing.assert_allclose(key_values, [0.0, 170.0, 340.0], atol=1e-9)
    assert np.all(np.abs(np.diff(values)) < 30.0)
    for axis in "xy":
        item = editor.rotation_item(axis)
        assert item is not None
        np.testing.assert_allclose(item.keys[1], ANGLES[:, "xyz".index(axis)], atol=1e-9)
    # What is drawn is what plays: the samples are the orientation at the sampled frames.
    angles = np.column_stack([editor.rotation_item(a).samples[1] for a in "xyz"])
    played = _stored(editor).orientations(frames)
    drawn = euler_to_quaternions(angles, "xyz")
    np.testing.assert_allclose(
        [_rotation(q) for q in drawn], [_rotation(q) for q in played], atol=1e-9
    )


def test_dragging_a_rotation_key_rebuilds_its_quaternion_and_undo_restores_it(qtbot, editor):
    document = editor.document
    before = np.array(_stored(editor).quaternions)
    item = editor.rotation_item("x")
    assert item is not None
    start = editor.view_to_widget(12.0, 30.0)
    end = editor.view_to_widget(12.0, 30.0 + 25.0)
    end = QPoint(start.x(), end.y())
    _drag(qtbot, editor, start, end)
    assert document.selected_rotation_key == ("spinner", 1)
    stored = _stored(editor)
    np.testing.assert_array_equal(stored.frames, FRAMES)
    new_x = float(item.keys[1][1])
    assert new_x == pytest.approx(55.0, abs=1.5)  # 25° up, to a pixel
    expected = euler_to_quaternions([new_x, 20.0, 170.0], "xyz")
    np.testing.assert_allclose(_rotation(stored.quaternions[1]), _rotation(expected), atol=1e-9)
    np.testing.assert_array_equal(stored.quaternions[[0, 2]], before[[0, 2]])
    np.testing.assert_allclose(
        quaternions_to_euler(stored.quaternions[1])[1:], [20, 170], atol=1e-9
    )
    assert document.undo_stack.count() == 1
    assert document.undo_stack.undoText() == "Move rotation key"
    document.undo()
    np.testing.assert_array_equal(_stored(editor).quaternions, before)
    np.testing.assert_allclose(editor.rotation_item("x").keys[1], ANGLES[:, 0], atol=1e-9)
    document.redo()
    np.testing.assert_allclose(
        _rotation(_stored(editor).quaternions[1]), _rotation(expected), atol=1e-9
    )


def test_dragging_sideways_moves_the_key_on_all_three_curves(qtbot, editor):
    start = editor.view_to_widget(12.0, 20.0)  # the key on the y curve
    end = editor.view_to_widget(16.0, 20.0)
    _drag(qtbot, editor, start, QPoint(end.x(), start.y()))
    stored = _stored(editor)
    np.testing.assert_array_equal(stored.frames, [1.0, 16.0, 24.0])  # snapped to whole frames
    for axis in "xyz":
        np.testing.assert_array_equal(editor.rotation_item(axis).keys[0], [1.0, 16.0, 24.0])
    np.testing.assert_allclose(
        _rotation(stored.quaternions[1]),
        _rotation(euler_to_quaternions(ANGLES[1], "xyz")),
        atol=1e-9,
    )
    # Past the next key: refused, said, and the key stays where it last could be.
    start = editor.view_to_widget(16.0, 20.0)
    beyond = editor.view_to_widget(27.0, 20.0)
    _drag(qtbot, editor, start, QPoint(beyond.x(), start.y()))
    assert 16.0 <= _stored(editor).frames[1] < 24.0
    assert "between its neighbours" in editor.last_message
    assert editor.document.undo_stack.count() == 2


def test_another_euler_order_reads_the_same_keys_again(editor):
    document = editor.document
    before = np.array(_stored(editor).quaternions)
    document.set_euler_order("spinner", "zyx")
    values = np.column_stack([editor.rotation_item(a).keys[1] for a in "xyz"])
    np.testing.assert_array_equal(_stored(editor).quaternions, before)
    assert document.undo_stack.count() == 0
    np.testing.assert_allclose(
        [_rotation(q) for q in euler_to_quaternions(values, "zyx")],
        [_rotation(q) for q in before],
        atol=1e-9,
    )
    with pytest.raises(ValueError, match="order: expected one of"):
        document.set_euler_order("spinner", "xxy")


def test_rows_follow_the_orientation_mode(editor):
    document = editor.document
    document.apply_edit("Fix", "spinner", lambda o: o.set_orientation(FixedOrientation()))
    assert [key[1] for key in editor.listed_tracks()] == ["y"]
    assert editor.rotation_tracks() == []
    document.undo()
    assert len(editor.rotation_tracks()) == 3
    one_key = KeyedOrientation([5.0], [[1.0, 0.0, 0.0, 0.0]])
    document.apply_edit("Keys", "spinner", lambda o: o.set_orientation(one_key))
    np.testing.assert_array_equal(editor.rotation_item("y").keys[0], [5.0])


def test_a_screenshot_shows_the_three_curves(editor, tmp_path):
    editor.document.set_selected_rotation_key("spinner", 1)
    path = tmp_path / "rotation.png"
    assert editor.grab().save(str(path))
    assert editor.rotation_item("x").selected == 1


# --- the inspector's Rotation key section ---------------------------------------------------------


@pytest.fixture
def both(qtbot, editor):
    from app.views.inspector import Inspector

    inspector = Inspector(editor.document)
    qtbot.addWidget(inspector)
    inspector.resize(320, 700)
    inspector.show()
    qtbot.waitExposed(inspector)
    return editor, inspector


def _type(qtbot, spin, text: str) -> None:
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), text)
    qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Return)


def test_the_inspector_shows_and_takes_the_clicked_keys_euler_angles(qtbot, both, tmp_path):
    editor, inspector = both
    box = inspector.rotation_box
    assert box.isVisible() and box.shown_key is None
    assert not box.angle_spins[0].isEnabled()
    pixel = editor.view_to_widget(12.0, 170.0)  # the key on the z curve
    qtbot.mouseClick(editor.plot.viewport(), LEFT, NO_MOD, pixel)
    assert editor.document.selected_rotation_key == ("spinner", 1)
    assert box.shown_key == ("spinner", 1)
    np.testing.assert_allclose(box.angles(), ANGLES[1], atol=5e-4)
    assert box.frame_spin.value() == 12.0
    before = np.array(_stored(editor).quaternions)
    _type(qtbot, box.angle_spins[1], "-35")
    stored = _stored(editor)
    expected = euler_to_quaternions([30.0, -35.0, 170.0], "xyz")
    np.testing.assert_allclose(_rotation(stored.quaternions[1]), _rotation(expected), atol=1e-6)
    assert editor.document.undo_stack.undoText() == "Set rotation key"
    np.testing.assert_allclose(editor.rotation_item("y").keys[1][1], -35.0, atol=1e-6)
    _type(qtbot, box.frame_spin, "30")  # past the last key: refused, said
    assert "between its neighbours" in box.message_label.text()
    assert box.message_label.isVisibleTo(box)
    np.testing.assert_array_equal(_stored(editor).frames, FRAMES)
    inspector.grab().save(str(tmp_path / "inspector.png"))
    editor.document.undo()
    np.testing.assert_array_equal(_stored(editor).quaternions, before)
    np.testing.assert_allclose(box.angles(), ANGLES[1], atol=5e-4)


def test_the_inspectors_order_is_the_graph_editors(qtbot, both):
    editor, inspector = both
    box = inspector.rotation_box
    editor.document.set_selected_rotation_key("spinner", 2)
    box.order_combo.setCurrentIndex(5)
    box.order_combo.activated.emit(5)
    assert editor.document.euler_order("spinner") == "zyx"
    shown = np.array(box.angles())
    np.testing.assert_allclose(
        _rotation(euler_to_quaternions(shown, "zyx")),
        _rotation(_stored(editor).quaternions[2]),
        atol=1e-5,
    )
    np.testing.assert_allclose([editor.rotation_item(a).keys[1][2] for a in "xyz"], shown,
                               atol=5e-4)  # fmt: skip
    editor.document.set_selected_object(None)
    assert not box.isVisible()


def test_i_on_a_chosen_rotation_row_keys_the_rotation_and_delete_removes_it(qtbot, editor):
    document = editor.document
    before = _stored(editor)
    listed = editor.channel_list
    row = listed.row(("spinner", "rotation.y"))
    qtbot.mouseClick(listed.viewport(), LEFT, NO_MOD, listed.visualItemRect(row).center())
    document.set_current_frame(6.0)
    qtbot.keyClick(editor.plot, Qt.Key.Key_I)
    stored = _stored(editor)
    np.testing.assert_array_equal(stored.frames, [1.0, 6.0, 12.0, 24.0])
    assert document.undo_stack.undoText() == "Insert rotation key"
    assert document.selected_rotation_key == ("spinner", 1)
    assert len(document.track("spinner", "y")) == 2  # the chosen row only
    frames = np.linspace(0.0, 30.0, 61)  # slerp: the new key changes nothing that plays
    np.testing.assert_allclose(
        [_rotation(q) for q in stored.orientations(frames)],
        [_rotation(q) for q in before.orientations(frames)],
        atol=1e-12,
    )
    qtbot.keyClick(editor.plot, Qt.Key.Key_Delete)
    np.testing.assert_array_equal(_stored(editor).frames, FRAMES)
    assert document.undo_stack.undoText() == "Delete rotation key"
    assert document.selected_rotation_key is None
    document.undo()
    np.testing.assert_array_equal(_stored(editor).frames, [1.0, 6.0, 12.0, 24.0])


# --- the Document's rotation key edits ------------------------------------------------------------


def _keys_of(document: Document) -> tuple[list, list]:
    mode = document.scene_object("spinner").orientation
    return list(mode.frames), np.asarray(mode.quaternions).tolist()


@pytest.mark.parametrize(
    "edit",
    [
        lambda d: d.set_rotation_key("spinner", 1, [10.0, 20.0, 30.0], 14.0),
        lambda d: d.insert_rotation_key("spinner", 18.0),
        lambda d: d.delete_rotation_key("spinner", 0),
    ],
    ids=["set_rotation_key", "insert_rotation_key", "delete_rotation_key"],
)
def test_each_rotation_key_edit_is_one_step_that_undo_and_redo_restore(edit):
    document = Document(_scene())
    before = _keys_of(document)
    edit(document)
    after = _keys_of(document)
    assert after != before and document.undo_stack.count() == 1
    for _ in range(2):
        document.undo()
        assert _keys_of(document) == before
        document.redo()
        assert _keys_of(document) == after


def test_rotation_view_state_follows_renames_and_is_checked():
    document = Document(_scene())
    document.set_euler_order("spinner", "yzx")
    document.set_selected_rotation_key("spinner", 2)
    document.rename_object("spinner", "top")
    assert document.euler_order("top") == "yzx"
    assert document.selected_rotation_key == ("top", 2)
    document.delete_rotation_key("top", 2)
    assert document.selected_rotation_key is None
    with pytest.raises(ValueError, match="index: expected 0 ≤ index < 2"):
        document.set_selected_rotation_key("top", 5)
    document.apply_edit("Fix", "top", lambda o: o.set_orientation(FixedOrientation()))
    with pytest.raises(ValueError, match="obj: 'top' has no keyed orientation"):
        document.set_rotation_key("top", 0, [0, 0, 0])
    document.new_scene(_scene())
    assert document.euler_order("spinner") == "xyz"


def test_esc_during_a_rotation_key_drag_puts_the_key_back(qtbot, editor):
    before = np.array(_stored(editor).quaternions)
    start = editor.view_to_widget(24.0, 60.0)  # the last key on the x curve
    end = editor.view_to_widget(20.0, 90.0)
    _send(editor, QEvent.Type.MouseButtonPress, start)
    for i in range(1, 5):
        qtbot.wait(10)
        _send(editor, QEvent.Type.MouseMove, start + (end - start) * (i / 4), NO_BUTTON)
    assert not np.array_equal(_stored(editor).quaternions, before)  # live while dragging
    qtbot.keyClick(editor.plot, Qt.Key.Key_Escape)
    _send(editor, QEvent.Type.MouseButtonRelease, end, buttons=NO_BUTTON)
    np.testing.assert_array_equal(_stored(editor).quaternions, before)
    np.testing.assert_array_equal(_stored(editor).frames, FRAMES)
    assert editor.document.undo_stack.count() == 0


def test_the_channel_menus_euler_order_rereads_the_curves(editor):
    menu = editor.euler_order_menu
    assert menu in [a.menu() for a in editor.channel_menu.actions() if a.menu() is not None]
    menu.aboutToShow.emit()
    checked = [a.text() for a in menu.actions() if a.isChecked()]
    assert checked == ["XYZ"]
    before = np.array(_stored(editor).quaternions)
    old = editor.rotation_item("z").samples[1].copy()
    next(a for a in menu.actions() if a.text() == "YXZ").trigger()
    assert editor.document.euler_order("spinner") == "yxz"
    assert not np.allclose(editor.rotation_item("z").samples[1], old)
    values = np.column_stack([editor.rotation_item(a).keys[1] for a in "xyz"])
    np.testing.assert_allclose(
        [_rotation(q) for q in euler_to_quaternions(values, "yxz")],
        [_rotation(q) for q in before],
        atol=1e-9,
    )
    np.testing.assert_array_equal(_stored(editor).quaternions, before)
    editor.document.set_selected_object(None)
    assert not editor.set_euler_order("xyz")
    assert "no rotation keys" in editor.last_message


def test_a_rotation_row_is_not_renamed_or_deleted_as_a_channel(qtbot, editor):
    listed = editor.channel_list
    row = listed.row(("spinner", "rotation.z"))
    qtbot.mouseClick(listed.viewport(), LEFT, NO_MOD, listed.visualItemRect(row).center())
    assert not editor.delete_channel()
    assert "view of the keyed orientation" in editor.last_message
    assert not editor.rename_channel("spin")
    assert "Cannot rename spinner.rotation.z" in editor.last_message
    assert editor.document.undo_stack.count() == 0
    assert isinstance(editor.document.scene_object("spinner").orientation, KeyedOrientation)


def test_under_normalize_the_rotation_curves_are_drawn_in_minus_one_to_one_and_drag_in_degrees(
    qtbot, editor
):
    """View ▸ Normalize draws each Euler curve scaled to −1…1 as a track's (its keys and the
    curve between), so degrees do not dwarf the normalized tracks; a key dragged there moves by
    the pointer's offset in degrees (the drawn offset over the curve's scale)."""
    item = editor.rotation_item("x")
    editor.set_normalized(True)
    editor.frame_all()
    QApplication.processEvents()
    value_map = editor.value_map(("spinner", "rotation.x"))
    _, degrees = item.samples
    drawn = value_map.drawn(degrees)
    assert drawn.min() == pytest.approx(-1.0) and drawn.max() == pytest.approx(1.0)
    assert item.transform().m22() == pytest.approx(value_map.scale)
    start = editor.view_to_widget(12.0, value_map.drawn(30.0))
    end = editor.view_to_widget(12.0, value_map.drawn(30.0) + 0.25)
    _drag(qtbot, editor, start, QPoint(start.x(), end.y()))
    assert editor.document.selected_rotation_key == ("spinner", 1)
    moved = float(item.keys[1][1])
    step = 0.25 / value_map.scale
    assert moved == pytest.approx(30.0 + step, abs=max(0.06 * step, 0.5))  # to a pixel or two
    editor.set_normalized(False)
    assert item.transform().isIdentity()
