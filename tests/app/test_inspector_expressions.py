"""The inspector's Expression section (issue 11 §2): the active expression channel's text, typed
with live errors (the parser's column and reason in red under the field), applied on Enter as
one undo step when valid and never when not."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt

from app.document import Document
from app.views.inspector import Inspector
from core.scene import Scene, SceneObject
from core.track import Track


def _scene() -> Scene:
    ball = SceneObject(
        "ball",
        tracks={"y": Track.from_keys([1.0, 12.0, 24.0], [0.0, 5.0, 0.0])},
        expressions={"wobble": "0.5*sin(frame/3) + ball.y"},
    )
    drone = SceneObject("drone", expressions={"x": "ball.y * 2", "z": "frame / 10"})
    return Scene(frame_range=(1.0, 48.0), objects=[ball, drone])


@pytest.fixture
def inspector(qtbot):
    document = Document(_scene())
    view = Inspector(document)
    qtbot.addWidget(view)
    view.resize(320, 760)
    view.show()
    qtbot.waitExposed(view)
    return view, document


def _retype(qtbot, view: Inspector, text: str, enter: bool = True) -> None:
    """Select the field's text and type over it, as a user does (Enter applies)."""
    field = view.expression_edit
    field.setFocus()
    field.selectAll()
    qtbot.keyClicks(field, text)
    if enter:
        qtbot.keyClick(field, Qt.Key.Key_Return)


def test_the_section_shows_only_with_an_expression_channel_to_show(inspector):
    view, document = inspector
    assert view.expression_box.isHidden() and view.shown_expression() is None
    document.set_selected_object("ball")
    assert view.expression_box.isVisible()
    assert view.shown_expression() == ("ball", "wobble")
    assert view.expression_edit.text() == "0.5*sin(frame/3) + ball.y"


def test_the_active_channel_is_shown_and_the_combo_picks_another(inspector, qtbot):
    view, document = inspector
    document.set_selected_object("drone")
    combo = view.expression_combo
    assert [combo.itemText(i) for i in range(combo.count())] == ["drone.x", "drone.z"]
    assert view.expression_edit.text() == "ball.y * 2"
    combo.setCurrentIndex(1)
    combo.activated.emit(1)
    assert document.active_channel == ("drone", "z")
    assert view.expression_edit.text() == "frame / 10"
    document.set_active_channel(("ball", "wobble"))  # chosen in the graph editor's list
    assert view.shown_expression() == ("ball", "wobble")
    assert view.expression_edit.text() == "0.5*sin(frame/3) + ball.y"


def test_a_typed_error_shows_its_column_in_red_live_and_is_never_applied(inspector, qtbot):
    view, document = inspector
    document.set_selected_object("drone")
    _retype(qtbot, view, "ball.y * (2 +", enter=False)
    error = view.expression_error
    assert error.isVisible() and error.text().startswith("column ")
    column = int(error.text().split()[1].rstrip(":"))
    assert column == 10  # the parenthesis never closed
    assert "x" in document.scene.objects["drone"].expressions
    assert document.scene.objects["drone"].expressions["x"].text == "ball.y * 2"
    qtbot.keyClick(view.expression_edit, Qt.Key.Key_Return)
    assert document.undo_stack.count() == 0 and error.isVisible()
    _retype(qtbot, view, "__import__('os').system('true')", enter=False)
    assert "column 1" in error.text()
    _retype(qtbot, view, "ball.y * 3", enter=False)
    assert not error.isVisible()  # fixed while typing: the error goes
    assert document.undo_stack.count() == 0  # nothing applied before Enter


def test_enter_applies_a_valid_text_as_one_undo_step(inspector, qtbot):
    view, document = inspector
    document.set_selected_object("drone")
    _retype(qtbot, view, "ball.y * 3 + 1")
    assert document.scene.objects["drone"].expressions["x"].text == "ball.y * 3 + 1"
    assert document.undo_stack.count() == 1
    assert document.undo_stack.text(0) == "Set expression of drone.x"
    frames = np.array([1.0, 6.0, 12.0])
    y = document.track("ball", "y").evaluate(frames)
    np.testing.assert_allclose(document.scene.channels(frames)["drone"]["x"], 3.0 * y + 1.0)
    document.undo()
    assert view.expression_edit.text() == "ball.y * 2"  # the field follows the model
    _retype(qtbot, view, "ball.y * 2")  # the same text: no step
    assert document.undo_stack.count() == 1 and document.undo_stack.index() == 0


def test_what_the_scene_refuses_is_shown_in_red_and_not_applied(inspector, qtbot):
    view, document = inspector
    document.set_selected_object("drone")
    _retype(qtbot, view, "ball.nope + 1")
    assert view.expression_error.isVisible()
    assert view.expression_error.text().startswith("column 1: ball.nope: 'ball' has no channel")
    _retype(qtbot, view, "ball.wobble * 2")
    assert not view.expression_error.isVisible() and document.undo_stack.count() == 1
    document.set_active_channel(("ball", "wobble"))
    _retype(qtbot, view, "drone.x")
    assert "dependency cycle: ball.wobble → drone.x → ball.wobble" in view.expression_error.text()
    assert document.undo_stack.count() == 1
    assert document.scene.objects["ball"].expressions["wobble"].text == "0.5*sin(frame/3) + ball.y"


def test_screenshot_of_the_expression_section(inspector, qtbot):
    view, document = inspector
    document.set_selected_object("drone")
    _retype(qtbot, view, "ball.y * (2 +", enter=False)
    view.grab().save("/tmp/inspector_expression.png")
