"""The viewport's gizmo and right-click menu, driven with real mouse and key events.

Oracles: the gizmo math's own inverse (the pointer goes to the image of a known move), the
scene's keys and poses after the drag, the undo stack's count, and pixels of the drawn gizmo.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QApplication

from app import theme
from app.document import Document
from app.views.viewport import Viewport
from core.orientation import FixedOrientation
from core.scene import Scene, SceneObject
from core.track import Track
from tests.app._gui import ring_turn, send_mouse

SIZE = (800, 500)
LEFT = Qt.MouseButton.LeftButton
NONE = Qt.MouseButton.NoButton
NO_KEYS = Qt.KeyboardModifier.NoModifier
CTRL = Qt.KeyboardModifier.ControlModifier


@pytest.fixture
def document():
    scene = Scene(frame_range=(1.0, 24.0), objects=[SceneObject("ball"), SceneObject("box")])
    doc = Document(scene)
    doc.apply_edit("Move 'box'", "box", lambda o: _rest(o, [6.0, 0.0, 0.0]))
    doc.undo_stack.clear()
    doc.set_selected_object("ball")
    return doc


def _rest(o, at):
    from app.pose_edit import moved_rest

    return moved_rest(o, np.asarray(at, dtype=float))


def _show(qtbot, document) -> Viewport:
    viewport = Viewport(document)
    qtbot.addWidget(viewport)
    viewport.resize(*SIZE)
    viewport.show()
    qtbot.waitExposed(viewport)
    qtbot.waitUntil(lambda: viewport.drawn_gizmo is not None)
    return viewport


def _point(xy) -> QPoint:
    return QPoint(round(float(xy[0])), round(float(xy[1])))


def _drag(viewport, start, end, modifiers=NO_KEYS, release=True, steps=4) -> None:
    send_mouse(viewport, QEvent.Type.MouseButtonPress, _point(start), LEFT, LEFT, modifiers)
    for t in np.linspace(0.0, 1.0, steps + 1)[1:]:
        at = np.asarray(start) + t * (np.asarray(end) - np.asarray(start))
        send_mouse(viewport, QEvent.Type.MouseMove, _point(at), NONE, LEFT, modifiers)
    if release:
        send_mouse(viewport, QEvent.Type.MouseButtonRelease, _point(end), LEFT, NONE, modifiers)


def _arrow_drag(viewport, axis: str, amount: float, pivot=(0.0, 0.0, 0.0)):
    """The pixel of a point near the arrow's tip and the pixel the same point shows at once
    moved by amount along the axis (an exact image of the move)."""
    direction = np.eye(3)["xyz".index(axis)]
    at = np.asarray(pivot) + 0.85 * viewport.drawn_gizmo.length * direction
    return _image_of(viewport, at), _image_of(viewport, at + amount * direction)


def _arrow_grip(viewport, axis: str) -> np.ndarray:
    return _arrow_drag(viewport, axis, 0.0)[0]


def _image_of(viewport, point) -> np.ndarray:
    return viewport.project(np.asarray(point, dtype=float))[0]


def test_the_gizmo_is_drawn_over_the_selected_object_in_axis_colours(qtbot, document):
    viewport = _show(qtbot, document)
    shape = viewport.drawn_gizmo
    np.testing.assert_allclose(shape.centre, _image_of(viewport, [0, 0, 0]), atol=1e-6)
    image = viewport.grab().toImage()
    image.save("/tmp/gizmo_viewport.png")
    for axis in "xyz":
        x, y = _point(0.3 * shape.arrows[axis][0] + 0.7 * shape.arrows[axis][1]).toTuple()
        want = QColor(theme.AXIS_COLORS[axis])
        near = [QColor(image.pixel(x + dx, y + dy)) for dx in range(-1, 2) for dy in range(-1, 2)]
        assert any(
            abs(c.red() - want.red()) + abs(c.green() - want.green()) + abs(c.blue() - want.blue())
            < 60
            for c in near
        ), axis
    document.set_selected_object(None)
    viewport.repaint()
    assert viewport.drawn_gizmo is None


def test_dragging_the_y_arrow_with_auto_key_keys_y_at_the_frame_in_one_undo_step(qtbot, document):
    viewport = _show(qtbot, document)
    document.set_auto_key(True)
    document.set_current_frame(12.0)
    _drag(viewport, *_arrow_drag(viewport, "y", 2.0))
    track = document.scene.objects["ball"].tracks["y"]
    assert track.frames.tolist() == [12.0]
    assert float(track.values[0]) == pytest.approx(2.0, abs=0.02)  # a pixel's rounding
    assert set(document.scene.objects["ball"].tracks) == {"y"}
    assert document.undo_stack.count() == 1
    np.testing.assert_allclose(viewport.drawn_poses["ball"][0][[0, 2]], [0, 0], atol=1e-12)


def test_ctrl_snaps_a_move_to_the_grid_step(qtbot, document):
    viewport = _show(qtbot, document)
    document.set_auto_key(True)
    step = viewport._grid_spec()[0]
    _drag(viewport, *_arrow_drag(viewport, "x", 1.3 * step), modifiers=CTRL)
    value = float(document.scene.objects["ball"].tracks["x"].values[0])
    assert value == pytest.approx(step, abs=1e-9)


def test_esc_and_a_right_click_cancel_a_drag(qtbot, document):
    viewport = _show(qtbot, document)
    document.set_auto_key(True)
    grip = _arrow_grip(viewport, "y")
    _drag(viewport, grip, grip + np.array([0, -60]), release=False)
    assert "y" in document.scene.objects["ball"].tracks  # the live step shows
    qtbot.keyClick(viewport, Qt.Key.Key_Escape)
    assert document.scene.objects["ball"].tracks == {} and document.undo_stack.count() == 0
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, _point(grip), LEFT, NONE, NO_KEYS)
    _drag(viewport, grip, grip + np.array([0, -60]), release=False)
    right = Qt.MouseButton.RightButton
    send_mouse(viewport, QEvent.Type.MouseButtonPress, _point(grip), right, right | LEFT, NO_KEYS)
    assert document.scene.objects["ball"].tracks == {} and document.undo_stack.count() == 0
    assert viewport.gizmo_handle is None


def test_a_ring_drag_turns_a_fixed_orientation_and_ctrl_snaps_to_15_degrees(qtbot, document):
    viewport = _show(qtbot, document)
    grip, rotated = ring_turn(viewport.drawn_gizmo, "ry", 40.0)
    _drag(viewport, grip, rotated, modifiers=CTRL, steps=8)
    mode = document.scene.objects["ball"].orientation
    assert isinstance(mode, FixedOrientation)
    # The ring's image is an ellipse: 40° round it on screen is near 40° about y; snapped, 45°.
    assert math.degrees(mode.quaternion.angle) == pytest.approx(45.0, abs=1e-6)
    np.testing.assert_allclose(np.abs(mode.quaternion.axis), [0, 1, 0], atol=1e-9)
    assert document.undo_stack.count() == 1


def test_an_unkeyed_value_is_marked_in_orange_and_goes_at_a_frame_change(qtbot, document):
    document.apply_edit(
        "Key", "ball", lambda o: o.set_track("y", Track.from_keys([1.0, 24.0], [0.0, 0.0]))
    )
    viewport = _show(qtbot, document)
    _drag(viewport, *_arrow_drag(viewport, "y", 1.0))
    assert ("ball", "y") in document.pending
    viewport.repaint()
    assert viewport.drawn_unkeyed == ("ball",)
    np.testing.assert_allclose(viewport.drawn_poses["ball"][0][1], 1.0, atol=0.02)
    viewport.grab().save("/tmp/gizmo_unkeyed.png")
    document.set_current_frame(2.0)
    viewport.repaint()
    assert viewport.drawn_unkeyed == ()


def test_the_right_click_menu_offers_what_applies_there(qtbot, document):
    viewport = _show(qtbot, document)
    box = QPointF(*_image_of(viewport, [6.0, 0, 0]))
    menu = viewport.context_menu(box)
    names = [a.objectName() for a in menu.actions() if a.objectName()]
    assert names[:2] == ["viewport_select", "viewport_add_object"]
    assert not menu.findChild(type(menu.actions()[0]), "viewport_key_unkeyed").isEnabled()
    menu.actions()[0].trigger()
    assert document.selected_object == "box"
    empty = QPointF(*_image_of(viewport, [3.0, 0.0, 4.0]))
    menu = viewport.context_menu(empty)
    assert menu.actions()[0].objectName() == "viewport_add_object"
    next(a for a in menu.actions() if a.objectName() == "viewport_add_object").trigger()
    added = document.selected_object
    assert added not in ("ball", "box")
    np.testing.assert_allclose(document.world_poses()[added][0], [3.0, 0.0, 4.0], atol=1e-9)
    menu = viewport.context_menu(empty)
    next(a for a in menu.actions() if a.objectName() == "viewport_insert_key").trigger()
    assert set(document.scene.objects[added].tracks) == {"x", "y", "z"}
    np.testing.assert_allclose(document.world_poses()[added][0], [3.0, 0.0, 4.0], atol=1e-9)
    QApplication.processEvents()


def test_a_plane_handle_moves_in_its_plane_and_a_path_moves_whole(qtbot, document):
    from core.paths import make_path
    from core.timing import EaseTiming, PathMotion

    path = make_path("linear", [[-2.0, 0, 0], [2.0, 0, 0]])
    document.apply_edit(
        "Path",
        "ball",
        lambda o: _give_path(o, PathMotion(path, EaseTiming("linear", 1.0, 24.0))),
    )
    viewport = _show(qtbot, document)
    before = np.array(document.world_poses()["ball"][0])
    corners = viewport.drawn_gizmo.planes["xz"]
    grip = corners.mean(axis=0)
    # The point of the ground plane under the grip, and where it shows moved by (1, 0, -2).
    from app.views.gizmo import pointer_ray

    o, d = pointer_ray(viewport.current_view(), grip)
    hit = o + ((before[1] - o[1]) / d[1]) * d
    target = _image_of(viewport, hit + np.array([1.0, 0.0, -2.0]))
    _drag(viewport, grip, target)
    moved = np.array(document.scene.objects["ball"].position.path.points)
    np.testing.assert_allclose(moved - path.points, [[1.0, 0, -2.0]] * 2, atol=0.03)
    assert abs(moved[0, 1]) < 1e-12  # in the plane: y never moves
    assert document.undo_stack.count() == 2 and document.undo_stack.text(1) == "Move 'ball'"


def _give_path(o, motion):
    from core.edits import ObjectEdit

    o.position = motion
    return ObjectEdit.make(("path",))


def test_a_ring_drag_on_keyed_orientation_without_auto_key_shows_unkeyed(qtbot, document):
    from core.orientation import KeyedOrientation

    keys = KeyedOrientation([1.0, 24.0], [[1, 0, 0, 0], [1, 0, 0, 0]])
    document.apply_edit("Keys", "ball", lambda o: o.set_orientation(keys))
    viewport = _show(qtbot, document)
    shape = viewport.drawn_gizmo
    assert set(shape.rings) == {"rx", "ry", "rz"}
    line = shape.rings["ry"][:-1]
    arrows = [p for ends in shape.arrows.values() for p in ends]
    grip = max(line, key=lambda p: min(np.hypot(*(p - q)) for q in arrows))
    a = grip - shape.centre
    c, s = math.cos(0.5), math.sin(0.5)
    _drag(viewport, grip, shape.centre + np.array([a[0] * c + a[1] * s, -a[0] * s + a[1] * c]))
    assert set(document.pending_orientations) == {"ball"}
    assert document.scene.objects["ball"].orientation == keys  # the keys are as they were
    assert document.undo_stack.count() == 1  # only the setup
    viewport.repaint()
    assert viewport.drawn_unkeyed == ("ball",)
    menu = viewport.context_menu(QPointF(5, 5))
    next(a for a in menu.actions() if a.objectName() == "viewport_key_unkeyed").trigger()
    mode = document.scene.objects["ball"].orientation
    assert mode.frames.tolist() == [1.0, 24.0]  # frame 1 keyed in place (the key there)
    assert document.pending_orientations == {}
    assert abs(mode.quaternions[0][0]) < 1.0  # turned


def test_a_look_at_object_shows_no_rings(qtbot, document):
    from core.orientation import LookAtOrientation

    document.apply_edit("Look", "ball", lambda o: o.set_orientation(LookAtOrientation("box")))
    viewport = _show(qtbot, document)
    assert viewport.drawn_gizmo.rings == {}
    assert set(viewport.drawn_gizmo.arrows) == {"x", "y", "z"}


def test_an_undo_in_the_middle_of_a_drag_ends_it(qtbot, document):
    viewport = _show(qtbot, document)
    document.set_auto_key(True)
    start, end = _arrow_drag(viewport, "y", 1.0)
    _drag(viewport, start, end, release=False)
    assert "y" in document.scene.objects["ball"].tracks
    document.undo()  # cancels the open edit (nothing on the stack to undo)
    assert document.scene.objects["ball"].tracks == {}
    send_mouse(viewport, QEvent.Type.MouseMove, _point(end + 5), NONE, LEFT, NO_KEYS)
    assert viewport.gizmo_handle is None and document.scene.objects["ball"].tracks == {}
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, _point(end), LEFT, NONE, NO_KEYS)
    assert document.undo_stack.count() == 0


def test_frame_selected_from_the_menu_centres_the_selected_object(qtbot, document):
    viewport = _show(qtbot, document)
    document.set_selected_object("box")
    menu = viewport.context_menu(QPointF(5, 5))
    next(a for a in menu.actions() if a.objectName() == "viewport_frame_selected").trigger()
    np.testing.assert_allclose(viewport.orbit.target, [6.0, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(_image_of(viewport, [6.0, 0, 0]), [400.0, 250.0], atol=1e-6)
