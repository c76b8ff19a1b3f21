"""The viewport gizmo's Local orientation (Blender's transform orientations), driven with real
mouse events on a turned object.

Oracles: the object's own axes from its orientation (``Quaternion.rotate`` of the basis), the
world position after the drag (a move along the turned axis and nothing across it), the grid
step for Ctrl, and scipy's Rotation for a local ring's turn.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtWidgets import QApplication
from scipy.spatial.transform import Rotation

from app.document import Document
from app.views.viewport import Viewport
from core.orientation import FixedOrientation
from core.quaternion import Quaternion
from core.scene import Scene, SceneObject
from tests.app._gui import ring_turn, send_mouse

LEFT, NONE = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
NO_KEYS, CTRL = Qt.KeyboardModifier.NoModifier, Qt.KeyboardModifier.ControlModifier
TURN = Quaternion.from_axis_angle([0.0, 0.0, 1.0], math.radians(35.0)) * (
    Quaternion.from_axis_angle([1.0, 0.0, 0.0], math.radians(-25.0))
)


@pytest.fixture
def document() -> Document:
    turned = SceneObject("top", orientation=FixedOrientation(TURN))
    doc = Document(Scene(frame_range=(1.0, 24.0), objects=[turned, SceneObject("other")]))
    doc.set_selected_object("top")
    return doc


def _show(qtbot, document) -> Viewport:
    viewport = Viewport(document)
    qtbot.addWidget(viewport)
    viewport.resize(800, 500)
    viewport.show()
    qtbot.waitExposed(viewport)
    qtbot.waitUntil(lambda: viewport.drawn_gizmo is not None)
    return viewport


def _own_axis(axis: str) -> np.ndarray:
    return np.asarray(TURN.rotate(np.eye(3)["xyz".index(axis)]), dtype=float)


def _image(viewport, point) -> np.ndarray:
    return viewport.project(np.asarray(point, dtype=float))[0]


def _pixel(xy) -> QPoint:
    return QPoint(round(float(xy[0])), round(float(xy[1])))


def _drag(viewport, start, end, modifiers=NO_KEYS, steps=5) -> None:
    send_mouse(viewport, QEvent.Type.MouseButtonPress, _pixel(start), LEFT, LEFT, modifiers)
    for t in np.linspace(0.0, 1.0, steps + 1)[1:]:
        at = np.asarray(start) + t * (np.asarray(end) - np.asarray(start))
        send_mouse(viewport, QEvent.Type.MouseMove, _pixel(at), NONE, LEFT, modifiers)
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, _pixel(end), LEFT, NONE, modifiers)


def _arrow_drag(viewport, direction, amount: float):
    """The pixel near an arrow's tip and the pixel of that point moved by amount along
    direction (the arrow's own): an exact image of the move."""
    at = 0.85 * viewport.drawn_gizmo.length * direction
    return _image(viewport, at), _image(viewport, at + amount * direction)


def _local(qtbot, viewport) -> None:
    qtbot.mouseClick(viewport._local_button, LEFT)
    assert viewport.gizmo_orientation == "local" and viewport.local_axes_action.isChecked()
    viewport.repaint()


def test_the_local_gizmo_is_drawn_along_the_objects_own_axes(qtbot, document):
    viewport = _show(qtbot, document)
    global_tip = viewport.drawn_gizmo.arrows["x"][1]
    np.testing.assert_allclose(global_tip, _image(viewport, [viewport.drawn_gizmo.length, 0, 0]))
    _local(qtbot, viewport)
    shape = viewport.drawn_gizmo
    for axis in "xyz":
        tip = _image(viewport, shape.length * _own_axis(axis))
        np.testing.assert_allclose(shape.arrows[axis][1], tip, atol=1e-6)
    viewport.grab().save("/tmp/gizmo_local.png")
    document.set_selected_object("other")  # the choice stays with the viewport
    document.set_selected_object("top")
    assert viewport.gizmo_orientation == "local"
    menu = viewport.context_menu(QPointF(5.0, 5.0))
    toggle = next(a for a in menu.actions() if a.objectName() == "viewport_local_axes")
    assert toggle.isCheckable() and toggle.isChecked()
    toggle.trigger()
    assert viewport.gizmo_orientation == "global" and not viewport._local_button.isChecked()
    menu.deleteLater()
    with pytest.raises(ValueError, match="orientation: expected one of"):
        viewport.set_gizmo_orientation("view")
    QApplication.processEvents()


def test_a_local_arrow_drag_moves_the_object_along_its_own_turned_axis(qtbot, document):
    viewport = _show(qtbot, document)
    _local(qtbot, viewport)
    direction = _own_axis("x")
    _drag(viewport, *_arrow_drag(viewport, direction, 2.0))
    moved = np.asarray(document.world_poses()["top"][0], dtype=float)
    along = float(moved @ direction)
    assert along == pytest.approx(2.0, abs=0.03)  # a pixel's rounding
    np.testing.assert_allclose(moved, along * direction, atol=1e-9)  # nothing across it
    assert abs(float(moved @ np.array([1.0, 0.0, 0.0]))) < along  # not the world x
    assert document.undo_stack.count() == 1
    document.undo()
    np.testing.assert_allclose(document.world_poses()["top"][0], [0.0, 0.0, 0.0], atol=1e-12)


def test_ctrl_snaps_a_local_move_to_the_grid_step_along_the_axis(qtbot, document):
    viewport = _show(qtbot, document)
    _local(qtbot, viewport)
    step = viewport._grid_spec()[0]
    direction = _own_axis("y")
    _drag(viewport, *_arrow_drag(viewport, direction, 1.3 * step), modifiers=CTRL)
    moved = np.asarray(document.world_poses()["top"][0], dtype=float)
    np.testing.assert_allclose(moved, step * direction, atol=1e-9)


def test_a_local_plane_drag_stays_in_the_objects_own_plane(qtbot, document):
    viewport = _show(qtbot, document)
    _local(qtbot, viewport)
    corners = viewport.drawn_gizmo.planes["xy"]
    start = corners.mean(axis=0)
    _drag(viewport, start, start + np.array([40.0, -25.0]))
    moved = np.asarray(document.world_poses()["top"][0], dtype=float)
    assert np.linalg.norm(moved) > 0.1
    assert float(moved @ _own_axis("z")) == pytest.approx(0.0, abs=1e-9)


def test_a_local_ring_turns_the_object_about_its_own_axis(qtbot, document):
    viewport = _show(qtbot, document)
    _local(qtbot, viewport)
    grip, rotated = ring_turn(viewport.drawn_gizmo, "rz", 30.0)
    _drag(viewport, grip, rotated, modifiers=CTRL, steps=8)
    after = document.scene_object("top").orientation
    assert isinstance(after, FixedOrientation)
    q = after.quaternion
    own_z = _own_axis("z")
    np.testing.assert_allclose(q.rotate([0.0, 0.0, 1.0]), own_z, atol=1e-9)  # its axis stays
    # The turn from before to after, in the world, is about the object's own z.
    world = [np.asarray(q.rotate(e)) for e in np.eye(3)]
    before = [_own_axis(axis) for axis in "xyz"]
    relative, _ = Rotation.align_vectors(np.array(world), np.array(before))
    rotvec = relative.as_rotvec()
    angle = float(np.linalg.norm(rotvec))
    assert math.degrees(angle) == pytest.approx(30.0, abs=1e-6)  # 30° on screen, snapped
    np.testing.assert_allclose(np.abs(rotvec / angle), np.abs(own_z), atol=1e-9)
