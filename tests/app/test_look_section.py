"""The inspector's Look section through its real widgets: colour, model, size and visibility of
the selected object, the camera's fov and clip; each change one undo step."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt

from app.document import Document
from app.views.inspector import Inspector
from core.scene import Camera, Scene, SceneObject
from core.scene_io import scene_to_dict
from core.track import Track


def _scene() -> Scene:
    ball = SceneObject(
        "ball",
        tracks={
            "y": Track.from_keys([1, 24], [0.0, 3.0]),
            "visible": Track.from_keys([1, 10], [1.0, 0.0]),
        },
    )
    zoom = Track.from_keys([1, 21], [40.0, 20.0], interpolation="linear")
    camera = Camera("cam", fov=35.0, tracks={"fov": zoom, "z": Track.from_keys([1], [10.0])})
    return Scene(frame_range=(1, 24), objects=[ball, SceneObject("crate")], camera=camera)


@pytest.fixture
def look(qtbot):
    document = Document(_scene())
    inspector = Inspector(document)
    qtbot.addWidget(inspector)
    inspector.resize(340, 900)
    inspector.show()
    qtbot.waitExposed(inspector)
    return inspector.look_section, document, inspector


def _texts(document: Document) -> list[str]:
    stack = document.undo_stack
    return [stack.text(i) for i in range(stack.count())]


def _type(qtbot, widget, text: str) -> None:
    widget.setFocus()
    widget.selectAll()
    qtbot.keyClicks(widget, text)
    qtbot.keyClick(widget, Qt.Key.Key_Return)


def test_nothing_selected_disables_the_section(look):
    section, _, _ = look
    assert not section.isEnabled()


def test_the_section_shows_the_selected_objects_look_and_visibility(look):
    section, document, _ = look
    document.set_selected_object("ball")
    assert section.isEnabled()
    assert section.colour_edit.text() == "#8b9bb4"
    assert section.model_combo.currentText() == "dart" and section.size_spin.value() == 1.0
    assert section.visible_label.text() == "shown at frame 1 (its visible channel)"
    document.set_current_frame(12.0)
    assert section.visible_label.text() == "hidden at frame 12 (its visible channel)"
    document.set_selected_object("crate")
    assert section.visible_label.text() == "shown (no visible channel)"
    assert not section.fov_spin.isVisibleTo(section)


def test_colour_model_and_size_are_one_undo_step_each(look, qtbot):
    section, document, _ = look
    document.set_selected_object("ball")
    before = scene_to_dict(document.scene)
    _type(qtbot, section.colour_edit, "#FF8800")
    section.model_combo.setFocus()
    qtbot.keyClick(section.model_combo, Qt.Key.Key_Down)  # dart → box
    _type(qtbot, section.size_spin.lineEdit(), "2.5")
    ball = document.scene.objects["ball"]
    assert (ball.colour, ball.model, ball.size) == ("#ff8800", "box", 2.5)
    assert _texts(document) == ["Set colour", "Set model", "Set size"]
    for _ in range(3):
        document.undo()
    assert scene_to_dict(document.scene) == before
    assert section.colour_edit.text() == "#8b9bb4" and section.model_combo.currentText() == "dart"


def test_a_bad_colour_is_refused_and_said(look, qtbot):
    section, document, _ = look
    document.set_selected_object("ball")
    _type(qtbot, section.colour_edit, "#12")
    assert document.undo_stack.count() == 0
    assert "colour: expected a colour #rrggbb" in section.message_label.text()
    assert section.colour_edit.text() == "#8b9bb4"


def test_the_camera_shows_its_lens_and_edits_fov_and_clip(look, qtbot):
    section, document, _ = look
    document.set_selected_object("cam")
    assert section.fov_spin.isVisibleTo(section) and not section.model_combo.isVisibleTo(section)
    assert section.fov_spin.value() == 35.0
    assert section.zoom_label.text() == "40° at frame 1"
    document.set_current_frame(11.0)
    assert section.zoom_label.text() == "30° at frame 11"
    assert section.far_spin.text() == "none"
    _type(qtbot, section.fov_spin.lineEdit(), "28")
    _type(qtbot, section.near_spin.lineEdit(), "0.5")
    _type(qtbot, section.far_spin.lineEdit(), "300")
    camera = document.scene.camera
    assert (camera.fov, camera.near, camera.far) == (28.0, 0.5, 300.0)
    assert _texts(document) == ["Set fov", "Set clip", "Set clip"]


def test_a_near_beyond_far_is_refused_and_nothing_changes(look, qtbot):
    section, document, _ = look
    document.set_selected_object("cam")
    document.set_camera_clip(0.1, 5.0)
    _type(qtbot, section.near_spin.lineEdit(), "9")
    assert document.scene.camera.near == 0.1 and document.undo_stack.count() == 1
    assert "near, far: expected near < far" in section.message_label.text()
    assert section.near_spin.value() == pytest.approx(0.1)


def test_the_document_refuses_a_bad_look_whole(look):
    _, document, _ = look
    with pytest.raises(ValueError, match="model"):
        document.set_look("ball", colour="#00ff00", model="teapot")
    assert document.scene.objects["ball"].colour == "#8b9bb4"
    assert document.undo_stack.count() == 0


def test_the_look_section_screenshot(look, tmp_path):
    section, document, inspector = look
    document.set_selected_object("cam")
    image = inspector.grab()
    assert image.save(str(tmp_path / "look.png"))
    assert section.isVisible()
