"""Unkeyed scale, bank, fov and custom channels typed in the inspector's Channels section.

Oracles: the document's unkeyed values and tracks, the undo stack, the saved scene (which never
holds an unkeyed value), and the viewport's drawing: what it draws unkeyed is what it draws once
the value is keyed (and a bank of 30° turns the pose by 30° about its forward axis).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction

from app.main_window import MainWindow
from app.pose_edit import PoseEdit
from core.orientation import LOCAL_FORWARD
from core.scene import Camera, Scene, SceneObject
from core.scene_io import save_scene, scene_to_dict
from core.shape import Shape, ShapeKeys
from core.track import Track
from core.transform import Transform


def _flat(value: float) -> Track:
    return Track.from_keys([1.0, 24.0], [value, value])


def _window(main_window, tmp_path) -> MainWindow:
    """The editor on a shape object with flat scale, bank and glow tracks and a camera with a
    flat fov track, the shape selected at frame 12."""
    blob = SceneObject(
        "blob",
        tracks={"scale": _flat(1.0), "bank": _flat(0.0), "glow": _flat(0.25), "y": _flat(0.0)},
        shape=ShapeKeys([1.0], [Shape.circle()]),
        model="shape",
    )
    camera = Camera(
        "cam", tracks={"fov": _flat(40.0)}, parent_offset=Transform(position=[0.0, 1.0, 12.0])
    )
    path = tmp_path / "channels.json"
    save_scene(Scene(frame_range=(1.0, 24.0), objects=[blob], camera=camera), path)
    made = main_window(scene=path)
    made.document.set_selected_object("blob")
    made.document.set_current_frame(12.0)
    return made


def _type(qtbot, field, text: str) -> None:
    field.setFocus()
    field.selectAll()
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, Qt.Key.Key_Return)


def _action(window: MainWindow, name: str) -> QAction:
    return window.findChild(QAction, name)


def _orange(field) -> bool:
    return field.property("unkeyed") is True and "background" in field.styleSheet()


def _drawn_outline(qtbot, viewport) -> np.ndarray:
    def drawn() -> bool:
        viewport.repaint()
        return "blob" in viewport.painter.drawn_shapes

    qtbot.waitUntil(drawn)  # once the first framing is done
    return np.array(viewport.painter.drawn_shapes["blob"])


def test_the_section_shows_scale_bank_and_custom_channels_at_the_frame(
    qtbot, main_window, tmp_path
):
    window = _window(main_window, tmp_path)
    section = window.views["inspector"].channel_section
    assert list(section.fields) == ["scale", "bank", "glow"]
    assert [section.fields[c].value() for c in section.fields] == [1.0, 0.0, 0.25]
    window.document.set_selected_object("cam")
    assert list(section.fields) == ["scale", "bank", "fov"]
    assert section.fields["fov"].value() == 40.0


def test_another_object_with_the_same_channels_keeps_the_fields_and_shows_its_values(
    qtbot, main_window, tmp_path
):
    """Selecting another object whose channels are the same (scale, bank) reuses the fields
    (no rows built again, as adding or duplicating selects one) with its values, its own
    unkeyed state and no message left from the object before."""
    objects = [
        SceneObject("twin", tracks={"bank": _flat(30.0)}),
        SceneObject("other", tracks={"scale": _flat(3.0)}),
        SceneObject("glowing", tracks={"glow": _flat(0.5)}),
    ]
    path = tmp_path / "twins.json"
    save_scene(Scene(frame_range=(1.0, 24.0), objects=objects), path)
    window = main_window(scene=path)
    document = window.document
    document.set_current_frame(12.0)
    section = window.views["inspector"].channel_section
    document.set_selected_object("twin")
    fields = dict(section.fields)
    assert list(fields) == ["scale", "bank"] and fields["bank"].value() == 30.0
    _type(qtbot, fields["bank"], "45")  # auto-key off, a keyed channel: unkeyed, orange
    assert _orange(fields["bank"])
    section.message_label.setText("refused")
    section.message_label.show()
    document.set_selected_object("other")
    assert section.fields == fields  # the same widgets
    assert [f.value() for f in fields.values()] == [3.0, 0.0]
    assert not _orange(fields["bank"]) and not _orange(fields["scale"])
    assert section.message_label.isHidden()
    document.set_selected_object("glowing")
    assert list(section.fields) == ["scale", "bank", "glow"]  # other channels: built anew
    assert section.fields["glow"].value() == 0.5


def test_an_unkeyed_scale_is_orange_drawn_as_keyed_and_keyed_by_insert_key(
    qtbot, main_window, tmp_path
):
    window = _window(main_window, tmp_path)
    document = window.document
    section = window.views["inspector"].channel_section
    viewport = window.views["viewport"]
    saved = scene_to_dict(document.scene)
    before = _drawn_outline(qtbot, viewport)
    _type(qtbot, section.fields["scale"], "2")
    assert document.pending == {("blob", "scale"): 2.0}
    assert document.undo_stack.count() == 0 and scene_to_dict(document.scene) == saved
    assert _orange(section.fields["scale"]) and not _orange(section.fields["bank"])
    unkeyed = _drawn_outline(qtbot, viewport)
    assert viewport.drawn_unkeyed == ("blob",)
    radius = np.linalg.norm(before - before.mean(axis=0), axis=1).mean()
    grown = np.linalg.norm(unkeyed - unkeyed.mean(axis=0), axis=1).mean()
    assert grown > 1.5 * radius  # drawn bigger (twice, but for the perspective)
    window.grab().save("/tmp/unkeyed_scale.png")
    _action(window, "insert_key").trigger()
    assert document.pending == {} and not _orange(section.fields["scale"])
    track = document.scene_object("blob").tracks["scale"]
    assert 12.0 in track.frames and float(track.evaluate(12.0)) == 2.0
    assert document.undo_stack.count() == 1
    np.testing.assert_allclose(_drawn_outline(qtbot, viewport), unkeyed, atol=1e-9)
    assert section.fields["scale"].value() == 2.0


def test_an_unkeyed_bank_turns_the_pose_until_the_frame_changes(qtbot, main_window, tmp_path):
    window = _window(main_window, tmp_path)
    document = window.document
    section = window.views["inspector"].channel_section
    viewport = window.views["viewport"]
    _drawn_outline(qtbot, viewport)
    keyed = viewport.painter.drawn_poses["blob"][1]
    _type(qtbot, section.fields["bank"], "30")
    assert document.pending == {("blob", "bank"): 30.0} and _orange(section.fields["bank"])
    viewport.repaint()
    banked = viewport.painter.drawn_poses["blob"][1]
    angle = 2.0 * math.degrees(
        math.acos(min(1.0, abs(float(np.dot(keyed.as_array(), banked.as_array())))))
    )
    assert angle == pytest.approx(30.0, abs=1e-9)
    forward = np.asarray(LOCAL_FORWARD, dtype=float)
    np.testing.assert_allclose(banked.rotate(forward), keyed.rotate(forward), atol=1e-12)
    document.set_current_frame(13.0)
    assert document.pending == {} and not _orange(section.fields["bank"])
    assert section.fields["bank"].value() == 0.0
    viewport.repaint()
    np.testing.assert_allclose(
        viewport.painter.drawn_poses["blob"][1].as_array(), keyed.as_array(), atol=1e-12
    )


def test_an_unkeyed_fov_zooms_the_camera_view_and_reverting_drops_it(qtbot, main_window, tmp_path):
    window = _window(main_window, tmp_path)
    document = window.document
    document.set_selected_object("cam")
    section = window.views["inspector"].channel_section
    viewport = window.views["viewport"]
    viewport.set_camera_view(True)
    assert viewport.current_view().fov == pytest.approx(40.0)
    outline = _drawn_outline(qtbot, viewport)
    _type(qtbot, section.fields["fov"], "20")
    assert document.pending == {("cam", "fov"): 20.0} and _orange(section.fields["fov"])
    assert viewport.current_view().fov == pytest.approx(20.0)
    zoomed = _drawn_outline(qtbot, viewport)
    ratio = np.ptp(zoomed[:, 0]) / np.ptp(outline[:, 0])
    expected = math.tan(math.radians(20.0)) / math.tan(math.radians(10.0))
    assert ratio == pytest.approx(expected, rel=1e-6)  # a zoom scales the image by tan ratio
    assert document.scene.camera.fov_at(12.0) == 40.0  # the scene holds the keys alone
    document.revert_pending()
    assert document.pending == {} and not _orange(section.fields["fov"])
    assert viewport.current_view().fov == pytest.approx(40.0)
    assert section.fields["fov"].value() == 40.0


def test_with_auto_key_a_typed_channel_is_keyed_at_the_frame(qtbot, main_window, tmp_path):
    window = _window(main_window, tmp_path)
    document = window.document
    section = window.views["inspector"].channel_section
    _action(window, "auto_key").trigger()
    assert document.auto_key
    _type(qtbot, section.fields["glow"], "0.75")
    _type(qtbot, section.fields["bank"], "+=15")
    assert document.pending == {}
    blob = document.scene_object("blob")
    assert float(blob.tracks["glow"].evaluate(12.0)) == 0.75 and 12.0 in blob.tracks["glow"].frames
    assert float(blob.tracks["bank"].evaluate(12.0)) == 15.0
    texts = [document.undo_stack.text(i) for i in range(document.undo_stack.count())]
    assert texts == ["Insert 1 key", "Insert 1 key"]
    assert not _orange(section.fields["glow"]) and section.fields["glow"].value() == 0.75
    document.undo()
    assert section.fields["bank"].value() == 0.0


def test_a_channel_without_keys_gets_one_and_a_bad_value_is_refused(qtbot, main_window, tmp_path):
    window = _window(main_window, tmp_path)
    document = window.document
    document.set_selected_object("cam")
    section = window.views["inspector"].channel_section
    _type(qtbot, section.fields["bank"], "5")  # the camera has no bank track: it gets one
    assert document.pending == {}
    assert document.scene_object("cam").tracks["bank"].values.tolist() == [5.0]
    field = section.fields["scale"]
    _type(qtbot, field, "abc")
    assert field.error and document.undo_stack.count() == 1  # refused visibly, nothing done


def test_a_value_made_unkeyed_elsewhere_shows_orange_in_its_field(qtbot, main_window, tmp_path):
    window = _window(main_window, tmp_path)
    document = window.document
    inspector = window.views["inspector"]
    document.set_channel_value("blob", "scale", 3.0)  # a script, the graph editor, …
    field = inspector.channel_section.fields["scale"]
    assert field.value() == 3.0 and _orange(field)
    edit = PoseEdit(document, "blob", "Move 'blob'")  # the viewport gizmo's drag
    edit.move(np.array([0.0, 1.5, 0.0]))
    assert not edit.commit()
    spin = inspector.channel_spins["y"]
    assert spin.value() == 1.5 and _orange(spin)
    window.grab().save("/tmp/unkeyed_elsewhere.png")
