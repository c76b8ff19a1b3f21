"""The inspector as a user works with it: numbers for the selection, typed edits are undo steps."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt

from app.document import Document
from app.main_window import EXAMPLE_SCENE
from app.views.inspector import Inspector
from core.scene_io import load_scene
from core.track import INTERPOLATIONS, TANGENT_MODES

BANK = ("glider", "bank")


@pytest.fixture
def inspector(qtbot):
    document = Document(load_scene(EXAMPLE_SCENE))
    view = Inspector(document)
    qtbot.addWidget(view)
    view.resize(320, 760)
    view.show()
    qtbot.waitExposed(view)
    return view, document


def _track(document, key=BANK):
    obj, channel = key
    return document.scene.objects[obj].tracks[channel]


def _type(qtbot, spin, text: str) -> None:
    """Click into a number field, replace its text and press Enter, as a user does."""
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)
    qtbot.keyClick(spin, Qt.Key.Key_Return)


def test_the_selected_object_shows_its_basics(inspector):
    view, document = inspector
    document.set_selected_object("glider")
    glider = document.scene.objects["glider"]
    assert view.name_label.text() == "glider"
    assert view.parent_label.text() == "—"
    assert view.position_label.text() == "path: catmull-rom, 9 points"
    assert view.timing_label.text() == "sine cruise 1:240"
    assert view.orientation_label.text() == "rotation-minimizing"
    assert view.length_label.text() == f"{float(glider.position.length):.4f}"
    document.set_selected_object("propeller")
    assert view.parent_label.text() == "glider"
    assert "scale 0.4" in view.name_label.text()


def test_the_world_position_follows_the_current_frame(inspector):
    view, document = inspector
    document.set_selected_object("glider")
    document.set_current_frame(100.0)
    position, _ = document.scene.evaluate(100.0)["glider"]
    expected = "(" + ", ".join(f"{v:.3f}" for v in position) + ")"
    assert view.world_label.text() == f"{expected}\nat frame 100"


def test_the_camera_shows_its_field_of_view(inspector):
    view, document = inspector
    document.set_selected_object("camera")
    assert view.object_box.title() == "Camera"
    assert f"fov {document.scene.camera.fov:g}°" in view.name_label.text()


def test_without_a_selected_key_the_key_fields_are_disabled(inspector):
    view, _ = inspector
    assert view.shown_key() is None
    assert not view.frame_spin.isEnabled()
    assert not view.interpolation_combo.isEnabled()
    assert "No key selected" in view.key_label.text()


def test_a_selected_key_shows_its_numbers(inspector):
    view, document = inspector
    document.set_selected_keys({BANK: {1}})
    key = _track(document).keys[1]
    assert view.shown_key() == ("glider", "bank", 1)
    assert view.frame_spin.value() == key.frame == 60.0
    assert view.value_spin.value() == key.value == -30.0
    assert view.interpolation_combo.currentText() == key.interpolation
    assert view.tangent_combo.currentText() == key.tangent
    assert view.left_frame_spin.value() == pytest.approx(key.left[0], abs=1e-3)
    assert view.right_value_spin.value() == pytest.approx(key.right[1], abs=1e-4)
    assert view.key_label.text() == "glider.bank · key 2 of 6"


def test_typing_a_frame_moves_the_key_in_one_undo_step(inspector, qtbot):
    view, document = inspector
    document.set_selected_keys({BANK: {1}})
    before = _track(document).copy()
    _type(qtbot, view.frame_spin, "70")
    track = _track(document)
    assert track.frames[1] == 70.0
    assert track.values[1] == -30.0
    assert document.undo_stack.count() == 1
    assert document.undo_stack.undoText() == "Set key frame"
    document.undo()
    assert _track(document) == before
    assert view.frame_spin.value() == 60.0


def test_a_key_typed_past_its_neighbour_stays_selected_and_shown(inspector, qtbot):
    view, document = inspector
    document.set_selected_keys({BANK: {1}})
    _type(qtbot, view.frame_spin, "150")
    track = _track(document)
    assert list(track.frames) == [1.0, 110.0, 150.0, 160.0, 200.0, 240.0]
    assert document.selected_keys == {BANK: frozenset({2})}
    assert view.shown_key() == ("glider", "bank", 2)
    assert view.frame_spin.value() == 150.0 and view.value_spin.value() == -30.0
    # undo puts the key and its selection back; redo selects the moved key, not the one that now
    # sits at its old index
    document.undo()
    assert document.selected_keys == {BANK: frozenset({1})}
    assert view.shown_key() == ("glider", "bank", 1) and view.frame_spin.value() == 60.0
    document.redo()
    assert document.selected_keys == {BANK: frozenset({2})}
    assert view.shown_key() == ("glider", "bank", 2) and view.frame_spin.value() == 150.0


def test_typing_a_value_moves_the_key_and_its_handles(inspector, qtbot):
    view, document = inspector
    document.set_selected_keys({BANK: {1}})
    left_before = _track(document).left_handles[1].copy()
    _type(qtbot, view.value_spin, "-12.5")
    track = _track(document)
    assert track.values[1] == -12.5
    assert track.frames[1] == 60.0
    assert track.left_handles[1][0] == pytest.approx(left_before[0])
    assert view.value_spin.value() == -12.5


def test_typing_a_handle_sets_it_and_the_key_becomes_aligned(inspector, qtbot):
    view, document = inspector
    document.set_selected_keys({BANK: {2}})  # frame 110, auto-clamped
    _type(qtbot, view.right_value_spin, "4")
    track = _track(document)
    assert track.right_handles[2][1] == pytest.approx(4.0)
    assert track.tangents[2] == "aligned"
    key, left, right = (
        np.array([track.frames[2], track.values[2]]),
        track.left_handles[2],
        track.right_handles[2],
    )
    (ax, ay), (bx, by) = right - key, key - left
    cross = ax * by - ay * bx
    assert abs(cross) < 1e-9 * (1 + np.linalg.norm(right - key) * np.linalg.norm(key - left))
    assert view.tangent_combo.currentText() == "aligned"


def test_the_interpolation_menu_sets_every_selected_key(inspector, qtbot):
    view, document = inspector
    document.set_selected_keys({BANK: {1, 2}})
    combo = view.interpolation_combo
    start = INTERPOLATIONS.index(combo.currentText())
    combo.setFocus()
    qtbot.keyClick(combo, Qt.Key.Key_Down)
    chosen = INTERPOLATIONS[start + 1]
    track = _track(document)
    assert track.interpolations[1] == track.interpolations[2] == chosen
    assert track.interpolations[0] == INTERPOLATIONS[start]
    assert document.undo_stack.count() == 1
    assert "3 of 6" not in view.key_label.text() and "2 selected" in view.key_label.text()


def test_the_tangent_menu_sets_the_selected_key(inspector, qtbot):
    view, document = inspector
    document.set_selected_keys({BANK: {3}})
    combo = view.tangent_combo
    combo.setFocus()
    qtbot.keyClick(combo, Qt.Key.Key_End)
    assert _track(document).tangents[3] == TANGENT_MODES[-1]
    assert combo.currentText() == TANGENT_MODES[-1]


def test_an_edit_made_elsewhere_shows_at_once(inspector):
    view, document = inspector
    document.set_selected_keys({BANK: {4}})
    document.apply_edit("Move 1 key", "glider", lambda t: t.move_keys([4], 0.0, 5.0), "bank")
    assert view.value_spin.value() == 25.0
    document.undo()
    assert view.value_spin.value() == 20.0


def test_a_path_drag_updates_the_motion_rows_and_leaves_the_key_box_alone(inspector):
    """Each live step of a path point drag shows the new path length and world place; the key
    box (its shown key's numbers, a refusal message) is left as it is: a path edit changes no
    key."""
    from core.paths import move_point

    view, document = inspector
    document.set_selected_object("glider")
    document.set_current_frame(60.0)
    document.set_selected_keys({BANK: frozenset({0})})
    view.message_label.setText("refused")
    view.message_label.show()
    fields = {spin: spin.text() for spin in view._number_fields()}
    glider = document.scene.objects["glider"]
    points = np.array(glider.position.path.points)
    edit = document.begin_edit("Move path point", "glider")
    for step in (1.0, 2.0, 3.0):
        edit.apply(lambda o, s=step: o.set_path(*move_point(o.position.path, 2, points[2] + s)))
        glider = document.scene.objects["glider"]
        assert view.length_label.text() == f"{float(glider.position.length):.4f}"
        position, _ = document.scene.evaluate(60.0)["glider"]
        assert view.world_label.text().startswith("(" + ", ".join(f"{v:.3f}" for v in position))
        assert view.message_label.isVisible() and view.message_label.text() == "refused"
        assert {spin: spin.text() for spin in view._number_fields()} == fields
    edit.commit()
    assert view.shown_key() == ("glider", "bank", 0)
    document.undo()
    length = float(document.scene.objects["glider"].position.length)
    assert view.length_label.text() == f"{length:.4f}"


def test_the_scrolled_column_keeps_the_height_its_boxes_take_as_the_selection_changes(
    qtbot, main_window, tmp_path
):
    """Two objects of the 100-object crowd whose Object boxes differ by one wrapped line (a
    rotation-minimizing and a Frenet flyer) and whose channel rows keep their fields: once the
    layout requests are through (a few event loops, some 100 ms here under load), the scrolled
    column is exactly as tall as its boxes take at its width, and stays so."""
    from PySide6.QtWidgets import QScrollArea

    from core.scene_io import save_scene
    from tests.benchmarks.editor import build_crowd

    path = tmp_path / "crowd.json"
    save_scene(build_crowd(), path)
    window = main_window(scene=path)
    window.resize(1280, 800)
    inspector = window.views["inspector"]
    qtbot.waitUntil(inspector.isVisible)
    area = inspector.findChild(QScrollArea)
    column = area.widget()
    section = inspector.channel_section

    def fitted() -> bool:
        wanted = max(column.heightForWidth(column.width()), area.viewport().height())
        return column.height() == wanted

    heights = set()
    for name in ("flyer_00", "flyer_07", "flyer_00", "flyer_07"):
        fields = dict(section.fields)
        window.document.set_selected_object(name)
        qtbot.waitUntil(fitted, timeout=5000)
        qtbot.wait(300)
        assert fitted(), name
        if fields:
            assert section.fields == fields  # scale and bank kept their fields
        heights.add(inspector.object_box.height())
    assert len(heights) == 2  # the boxes did differ


def test_the_world_place_follows_an_edit_of_a_parent(inspector):
    """The propeller rides on the glider: moving a point of the glider's path moves it too."""
    view, document = inspector
    document.set_selected_object("propeller")
    document.set_current_frame(60.0)
    points = np.array(document.scene.objects["glider"].position.path.points)
    document.move_path_point("glider", 2, points[2] + 5.0)
    position, _ = document.scene.evaluate(60.0)["propeller"]
    assert view.world_label.text().startswith("(" + ", ".join(f"{v:.3f}" for v in position))
    document.undo()
    position, _ = document.scene.evaluate(60.0)["propeller"]
    assert view.world_label.text().startswith("(" + ", ".join(f"{v:.3f}" for v in position))


@pytest.mark.parametrize(
    "text", ["bird.y * 2", "glider.world.x + 1"], ids=["keyed channel", "world place"]
)
def test_the_world_place_follows_an_edit_of_an_object_its_expression_reads(inspector, text):
    """The beacon's x made an expression reading the bird's keyed y (or the glider's world
    place): editing the bird's keys (or the glider's path) moves the beacon, and its row."""
    view, document = inspector
    document.apply_edit("Expression", "beacon", lambda o: o.remove_track("x"))
    assert document.set_expression("beacon", "x", text)
    document.set_selected_object("beacon")
    document.set_current_frame(30.0)

    def shown() -> bool:
        position, _ = document.scene.evaluate(30.0)["beacon"]
        return view.world_label.text().startswith("(" + ", ".join(f"{v:.3f}" for v in position))

    assert shown()
    before = view.world_label.text()
    if text.startswith("bird"):
        document.apply_edit("Move keys", "bird", lambda t: t.move_keys([0, 1], 0.0, 3.0), "y")
    else:
        points = np.array(document.scene.objects["glider"].position.path.points)
        document.move_path_point("glider", 2, points[2] + 4.0)
    assert view.world_label.text() != before and shown()
    document.undo()
    assert view.world_label.text() == before and shown()
