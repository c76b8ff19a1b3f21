"""Issue 10 §5, second test: a bouncing ball made from File → New as an animator would, with the
record toggle (auto-key) and the viewport gizmo, interpolation from the Key menu, a camera added
and aimed at the ball; saved, reopened, and its bake compared.

Oracles: a scene built by hand from the same numbers (keys at 1, 12, 24 on y; quad-in, quad-out;
the camera's place and look-at) must bake the same as the saved file (≤ 1e-9), the reopened file
bakes as the edited scene did, and the camera's forward axis points at the ball at every frame.

The look-at is chosen in the inspector's motion panel (Orientation: Look at, target "ball"),
with the mouse.
"""

from __future__ import annotations

import numpy as np
import pytest
import shiboken6
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog, QLineEdit, QMenu

from app.pose_edit import moved_rest
from core.orientation import LookAtOrientation, world_axes
from core.scene import Camera, Scene, SceneObject
from core.track import Track
from tests.app._gui import choose_in_combo, send_mouse, send_wheel

LEFT = Qt.MouseButton.LeftButton
NONE = Qt.MouseButton.NoButton
CTRL = Qt.KeyboardModifier.ControlModifier


def _action(window, name: str) -> QAction:
    found = window.findChildren(QAction, name)
    assert len(found) == 1, name
    return found[0]


def _pixel(viewport, point) -> np.ndarray:
    return viewport.project(np.asarray(point, dtype=float))[0]


def _gizmo_drag(
    qtbot, window, axis: str, amount: float, check_status: bool = False, escape: bool = False
) -> None:
    """Press near the tip of the selected object's arrow and drag (Ctrl: snapped to the grid)
    to where that point of the arrow shows once moved by amount; release (or press Esc)."""
    viewport = window.views["viewport"]
    viewport.repaint()
    shape = viewport.drawn_gizmo
    assert shape is not None, "no gizmo over the selected object"
    name = window.document.selected_object
    pivot = np.asarray(window.document.world_poses()[name][0])
    direction = np.eye(3)["xyz".index(axis)]
    at = pivot + 0.85 * shape.length * direction
    start, end = _pixel(viewport, at), _pixel(viewport, at + amount * direction)

    def point(xy) -> QPoint:
        return QPoint(round(float(xy[0])), round(float(xy[1])))

    send_mouse(viewport, QEvent.Type.MouseButtonPress, point(start), LEFT, LEFT, CTRL)
    assert viewport.gizmo_handle == axis
    for t in np.linspace(0.0, 1.0, 6)[1:]:
        send_mouse(
            viewport, QEvent.Type.MouseMove, point(start + t * (end - start)), NONE, LEFT, CTRL
        )
    if check_status:  # the modifiers are said while the drag runs
        message = window.statusBar().currentMessage()
        assert "Ctrl held: snapping to grid step" in message and "Esc or right-click" in message
    if escape:
        qtbot.keyClick(viewport, Qt.Key.Key_Escape)
        assert viewport.gizmo_handle is None
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, point(end), LEFT, NONE, CTRL)
    assert window.statusBar().currentMessage() == ""


def _go_to_frame(qtbot, window, frame: int) -> None:
    spin = window.views["timeline"].frame_spin
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, str(frame))
    qtbot.keyClick(spin, Qt.Key.Key_Return)
    assert window.document.current_frame == frame


def _key_menu_interpolation(window, name: str) -> None:
    submenu = next(
        action.menu()
        for action in window.key_menu.actions()
        if isinstance(action.menu(), QMenu) and action.menu().title() == "Interpolation"
    )
    found = submenu.findChildren(QAction, name) or [
        a for sub in submenu.findChildren(QMenu) for a in sub.actions() if a.objectName() == name
    ]
    found[0].trigger()


def _rename(qtbot, window, new: str) -> None:
    _action(window, "rename").trigger()
    tree = window.views["outliner"].tree
    editors = tree.viewport().findChildren(QLineEdit)
    assert len(editors) == 1
    editor = editors[0]
    editor.selectAll()
    qtbot.keyClicks(editor, new)
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: not shiboken6.isValid(editor) or not editor.isVisible())


def _hand_made(step: float) -> Scene:
    """The scene the gestures below must make, written from their numbers."""
    y = Track.from_keys(
        [1.0, 12.0, 24.0],
        [3 * step, 0.0, 3 * step],
        interpolation=["quad-in", "quad-out", "bezier"],
    )
    ball = SceneObject("ball", tracks={"y": y})
    camera = Camera("camera", orientation=LookAtOrientation("ball"))
    scene = Scene(objects=[ball], camera=camera)
    moved_rest(camera, [4 * step, 0.0, 4 * step])
    return scene


@pytest.mark.qt_log_ignore("This plugin does not support")  # the combo lists, offscreen
def test_a_bouncing_ball_made_with_auto_key_and_the_gizmo_saves_and_reopens(
    main_window, qtbot, monkeypatch, tmp_path
):
    window = main_window(scene=None, size=(1280, 800))
    document = window.document
    _action(window, "new_scene").trigger()
    _action(window, "add_object").trigger()
    _rename(qtbot, window, "ball")
    assert document.selected_object == "ball"

    record = _action(window, "auto_key")
    timeline = window.views["timeline"]
    qtbot.mouseClick(timeline.button_for(record), LEFT)
    assert record.isChecked() and document.auto_key

    viewport = window.views["viewport"]
    step = viewport._grid_spec()[0]
    _gizmo_drag(qtbot, window, "y", 3 * step, check_status=True)  # frame 1: up
    _key_menu_interpolation(window, "quad-in")  # the new key is the selected one
    _go_to_frame(qtbot, window, 12)
    _gizmo_drag(qtbot, window, "y", -3 * step)  # down to the ground
    _key_menu_interpolation(window, "quad-out")
    _go_to_frame(qtbot, window, 24)
    _gizmo_drag(qtbot, window, "y", 3 * step)  # up again
    ball = document.scene.objects["ball"]
    assert set(ball.tracks) == {"y"}
    y = ball.tracks["y"]
    assert y.frames.tolist() == [1.0, 12.0, 24.0]
    assert y.values.tolist() == [3 * step, 0.0, 3 * step]
    assert [key.interpolation for key in y.keys][:2] == ["quad-in", "quad-out"]
    texts = [document.undo_stack.text(i) for i in range(document.undo_stack.count())]
    assert texts == [  # one undo step per drag
        "Add object",
        "Rename 'object' to 'ball'",
        "Move 'ball'",
        "Set interpolation to Quad In",
        "Move 'ball'",
        "Set interpolation to Quad Out",
        "Move 'ball'",
    ]

    _action(window, "add_camera").trigger()
    assert document.selected_object == "camera"
    qtbot.mouseClick(timeline.button_for(record), LEFT)  # auto-key off: the camera stays put
    assert not document.auto_key
    send_wheel(viewport, QPointF(viewport.rect().center()), -8)  # zoom out to make room
    steps = document.undo_stack.count()
    _gizmo_drag(qtbot, window, "x", 4 * step, escape=True)  # changed my mind: Esc
    assert document.scene.camera.parent_offset.is_identity
    assert document.undo_stack.count() == steps
    _gizmo_drag(qtbot, window, "x", 4 * step)
    _gizmo_drag(qtbot, window, "z", 4 * step)
    assert document.scene.camera.tracks == {}  # moved its rest place, not keyed
    panel = window.views["inspector"].motion_panel  # the camera is the active object
    choose_in_combo(qtbot, panel.orientation_combo, "look-at")
    choose_in_combo(qtbot, panel.target_combo, "ball")
    assert document.scene.camera.orientation == LookAtOrientation("ball")
    window.grab().save("/tmp/bouncing_ball_window.png")

    frames = np.linspace(1.0, 24.0, 93)
    made = document.scene.bake(frames)
    oracle = _hand_made(step).bake(frames)
    for name in ("ball", "camera"):
        for column in ("position", "orientation"):
            np.testing.assert_allclose(made[name][column], oracle[name][column], atol=1e-9)
    for i in range(frames.size):
        _, _, forward = world_axes(made["camera"]["orientation"][i])
        aim = made["ball"]["position"][i] - made["camera"]["position"][i]
        np.testing.assert_allclose(forward, aim / np.linalg.norm(aim), atol=1e-9)

    target = tmp_path / "bounce.json"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *_a, **_k: (str(target), ""))
    _action(window, "save_scene_as").trigger()
    assert not document.modified
    _action(window, "new_scene").trigger()
    assert list(document.scene.objects) == []
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *_a, **_k: (str(target), ""))
    _action(window, "open_scene").trigger()
    reopened = document.scene.bake(frames)
    for name in ("ball", "camera"):
        for column in ("position", "orientation", "speed"):
            np.testing.assert_allclose(reopened[name][column], made[name][column], atol=1e-9)
