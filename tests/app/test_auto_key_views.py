"""Auto-key in the views: the timeline's record toggle and the inspector's place fields.

Oracles: the document's auto-key state and unkeyed values, the scene's tracks and rest place,
the undo stack, and pixels of the record button (red while on).
"""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor

from app import theme
from app.document import Document
from app.views.inspector import Inspector
from app.views.timeline import Timeline
from core.scene import Scene, SceneObject
from core.track import Track


@pytest.fixture
def document():
    y = Track.from_keys([1.0, 24.0], [0.0, 0.0])
    doc = Document(Scene(frame_range=(1.0, 24.0), objects=[SceneObject("ball", tracks={"y": y})]))
    doc.set_selected_object("ball")
    return doc


def _shown(qtbot, widget, size):
    qtbot.addWidget(widget)
    widget.resize(*size)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def _reddish(image) -> int:
    red = QColor(theme.X_COLOR)
    count = 0
    for x in range(image.width()):
        for y in range(image.height()):
            c = QColor(image.pixel(x, y))
            if abs(c.red() - red.red()) + abs(c.green() - red.green()) < 60 and c.blue() < 120:
                count += 1
    return count


def test_the_record_button_toggles_auto_key_and_shows_red_while_on(qtbot, document):
    timeline = _shown(qtbot, Timeline(document), (1000, 70))
    button = timeline.button_for(timeline.auto_key_action)
    off = button.grab().toImage()
    assert _reddish(off) == 0
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert document.auto_key and timeline.auto_key_action.isChecked()
    on = button.grab().toImage()
    assert _reddish(on) > 20
    timeline.grab().save("/tmp/timeline_record_on.png")
    document.set_auto_key(False)  # from elsewhere: the button follows
    assert not timeline.auto_key_action.isChecked()


def _type(qtbot, spin, text: str) -> None:
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)
    qtbot.keyClick(spin, Qt.Key.Key_Return)


def test_a_typed_place_of_a_keyed_axis_stays_unkeyed_in_orange_until_the_frame_changes(
    qtbot, document
):
    inspector = _shown(qtbot, Inspector(document), (320, 700))
    document.set_current_frame(12.0)
    spin = inspector.channel_spins["y"]
    _type(qtbot, spin, "2.5")
    assert document.pending == {("ball", "y"): 2.5}
    assert document.undo_stack.count() == 0
    assert spin.property("unkeyed") is True and "background" in spin.styleSheet()
    assert inspector.channel_spins["x"].property("unkeyed") is False
    np.testing.assert_allclose(document.world_poses()["ball"][0], [0.0, 2.5, 0.0])
    assert inspector.world_label.text().startswith("(0.000, 2.500, 0.000)")
    inspector.grab().save("/tmp/inspector_unkeyed.png")
    document.set_current_frame(13.0)
    assert document.pending == {} and spin.value() == 0.0
    assert spin.property("unkeyed") is False and spin.styleSheet() == ""


def test_a_typed_place_is_keyed_with_auto_key_and_moves_the_rest_place_without_it(qtbot, document):
    inspector = _shown(qtbot, Inspector(document), (320, 700))
    document.set_current_frame(6.0)
    _type(qtbot, inspector.channel_spins["z"], "4")  # no z track, auto-key off: rest place
    ball = document.scene.objects["ball"]
    assert "z" not in ball.tracks and ball.parent_offset.position.tolist() == [0.0, 0.0, 4.0]
    document.set_auto_key(True)
    _type(qtbot, inspector.channel_spins["y"], "1.5")
    assert float(ball.tracks["y"].evaluate(6.0)) == 1.5 and 6.0 in ball.tracks["y"].frames
    texts = [document.undo_stack.text(i) for i in range(document.undo_stack.count())]
    assert texts == ["Set z of 'ball'", "Set y of 'ball'"]
    assert inspector.channel_spins["y"].value() == 1.5
    assert inspector.channel_spins["z"].value() == 4.0


def test_i_keys_an_unkeyed_value_as_it_shows(main_window, tmp_path, qtbot):
    from PySide6.QtGui import QAction

    path = tmp_path / "ball.json"
    y = Track.from_keys([1.0, 24.0], [0.0, 0.0])
    Scene(frame_range=(1.0, 24.0), objects=[SceneObject("ball", tracks={"y": y})]).save(path)
    window = main_window(scene=path)
    document = window.document
    document.set_selected_object("ball")
    document.set_current_frame(12.0)
    _type(qtbot, window.views["inspector"].channel_spins["y"], "3")
    assert document.pending == {("ball", "y"): 3.0}
    window.findChild(QAction, "insert_key").trigger()
    track = document.scene.objects["ball"].tracks["y"]
    assert track.frames.tolist() == [1.0, 12.0, 24.0] and float(track.values[1]) == 3.0
    assert document.pending == {}


def test_i_keys_an_unkeyed_rotation_of_the_active_object(main_window, tmp_path):
    from PySide6.QtGui import QAction

    from app.pose_edit import PoseEdit
    from core.orientation import KeyedOrientation

    path = tmp_path / "top.json"
    keys = KeyedOrientation([1.0, 24.0], [[1, 0, 0, 0], [1, 0, 0, 0]])
    Scene(frame_range=(1.0, 24.0), objects=[SceneObject("top", orientation=keys)]).save(path)
    window = main_window(scene=path)
    document = window.document
    document.set_selected_object("top")
    document.set_current_frame(8.0)
    edit = PoseEdit(document, "top", "Rotate 'top'")  # as a ring drag with auto-key off
    edit.turn([0, 0, 1], 0.4)
    edit.commit()
    assert set(document.pending_orientations) == {"top"}
    window.findChild(QAction, "insert_key").trigger()
    mode = document.scene.objects["top"].orientation
    assert mode.frames.tolist() == [1.0, 8.0, 24.0] and document.pending_orientations == {}
    assert document.undo_stack.text(document.undo_stack.count() - 1) == "Key orientation"
